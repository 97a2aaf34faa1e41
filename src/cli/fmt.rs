//! `skelc fmt`: canonical formatting of .skel files.

use std::path::PathBuf;

use clap::Args;

use super::Outcome;

#[derive(Debug, Args)]
pub struct FmtArgs {
    /// The .skel files to format in place.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// List the files that are not formatted and exit 1; change nothing.
    #[arg(long)]
    pub check: bool,
    /// Show the changes formatting would make; change nothing.
    #[arg(long)]
    pub diff: bool,
}

pub fn run(args: FmtArgs) -> miette::Result<Outcome> {
    let _ = args;
    Err(miette::miette!("`skelc fmt` is not available yet"))
}
