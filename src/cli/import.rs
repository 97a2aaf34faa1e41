//! `skelc import`: translate an XML skeleton into .skel.

use std::path::PathBuf;

use clap::Args;

use super::Outcome;

#[derive(Debug, Args)]
pub struct ImportArgs {
    /// The XML skeleton file.
    pub file: PathBuf,
    /// Write the .skel here (atomically) instead of to stdout.
    #[arg(short = 'o', long = "output", value_name = "FILE.skel")]
    pub output: Option<PathBuf>,
    /// A rule table for joints without rules: FILE.skel[:SKELETON].
    #[arg(long, value_name = "FILE.skel[:SKELETON]")]
    pub rules: Option<String>,
}

pub fn run(args: ImportArgs) -> miette::Result<Outcome> {
    let _ = args;
    Err(miette::miette!("`skelc import` is not available yet"))
}
