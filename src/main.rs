//! The `skelc` binary: everything is in the library's `cli` module.

use std::process::ExitCode;

fn main() -> ExitCode {
    skelc::cli::install_panic_hook();
    skelc::cli::main()
}
