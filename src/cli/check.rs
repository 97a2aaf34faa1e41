//! `skelc check`: every static check (and the capture checks with --trc).

use std::path::PathBuf;

use clap::Args;

use super::{LintArgs, Outcome};
use crate::diagnostics::render::Format;

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The files to check (.skel or .xml).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Also check against this capture.
    #[arg(long, value_name = "CAPTURE")]
    pub trc: Option<PathBuf>,
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value = "human")]
    pub format: Format,
    /// A rule table for XML joints without rules: FILE.skel[:SKELETON].
    #[arg(long, value_name = "FILE.skel[:SKELETON]")]
    pub rules: Option<String>,
    #[command(flatten)]
    pub lints: LintArgs,
}

pub fn run(args: CheckArgs) -> miette::Result<Outcome> {
    let _ = args;
    Err(miette::miette!("`skelc check` is not available yet"))
}
