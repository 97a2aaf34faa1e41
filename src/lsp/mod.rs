//! `skelc lsp`: the language server, an edge of its own beside `cli`.
//!
//! It speaks the Language Server Protocol on stdin and stdout with the
//! `lsp-server` and `lsp-types` crates, synchronously, and runs the
//! library's stages as `skelc check` does: `syntax` (or `xml`), `resolve`
//! with a loader over the editor's open documents, the capture checks,
//! the lint levels, then [`convert`] turns the diagnostics into the
//! protocol's. Navigation reads the same syntax trees; formatting is the
//! `format` stage. See `docs/lsp.md`.
//!
//! Like `cli`, this edge reads files (imports, the capture, the
//! workspace's files for a rename) and writes the std files' read-only
//! copies ([`std_files`]); nothing below it does.

pub mod analysis;
pub mod convert;
mod features;
pub mod navigate;
pub mod position;
pub mod project;
mod server;
pub mod std_files;
pub mod transport;
pub mod uri;

pub use server::{serve, Options};

/// Whether a document is an XML skeleton (by its name's extension).
pub fn is_xml_name(name: &str) -> bool {
    crate::cli::compile::is_xml(std::path::Path::new(name))
}

/// Runs the server on stdin and stdout until the client exits. `Ok(true)`
/// when the client shut it down before exiting.
pub fn run_stdio() -> Result<bool, String> {
    // A panic inside a request is caught and answered (see `server`); the
    // CLI's hook, which ends the process, is replaced by one that logs.
    std::panic::set_hook(Box::new(|info| {
        let location = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!(
            "skelc lsp: a request panicked{location}; this is a bug in skelc, please report it"
        );
    }));
    let input = std::io::BufReader::new(std::io::stdin());
    let (connection, transport) = transport::connect(input, std::io::stdout());
    let result = serve(&connection, Options::default());
    drop(connection);
    transport.join();
    result
}
