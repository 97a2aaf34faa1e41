//! `skelc tree`: the resolved joint tree.

use std::path::PathBuf;

use clap::Args;

use super::Outcome;

#[derive(Debug, Args)]
pub struct TreeArgs {
    /// The skeleton file (.skel or .xml).
    pub file: PathBuf,
    /// The skeleton to show, when the file has several.
    #[arg(long, value_name = "NAME")]
    pub skeleton: Option<String>,
}

pub fn run(args: TreeArgs) -> miette::Result<Outcome> {
    let _ = args;
    Err(miette::miette!("`skelc tree` is not available yet"))
}
