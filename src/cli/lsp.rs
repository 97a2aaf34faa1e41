//! `skelc lsp`: starts the language server on stdin and stdout (see
//! `src/lsp/` and `docs/lsp.md`).

use clap::Args;
use miette::miette;

use super::Outcome;

#[derive(Debug, Args)]
pub struct LspArgs {
    /// Talk over stdin and stdout (the default and only transport;
    /// editors' clients pass it).
    #[arg(long)]
    pub stdio: bool,
}

pub fn run(_args: LspArgs) -> miette::Result<Outcome> {
    match crate::lsp::run_stdio() {
        Ok(true) => Ok(Outcome::Success),
        // The client exited without asking the server to shut down.
        Ok(false) => Ok(Outcome::ProblemsFound),
        Err(reason) => Err(miette!(
            help = "start `skelc lsp` from an editor's language client, which speaks the Language Server Protocol on its stdin",
            "the language server could not start: {reason}"
        )),
    }
}
