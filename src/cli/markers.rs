//! `skelc markers`: what a capture holds.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::Outcome;

#[derive(Debug, Args)]
pub struct MarkersArgs {
    /// The capture (.trc).
    pub capture: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value = "human")]
    pub format: MarkersFormat,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MarkersFormat {
    Human,
    Json,
}

pub fn run(args: MarkersArgs) -> miette::Result<Outcome> {
    let _ = args;
    Err(miette::miette!("`skelc markers` is not available yet"))
}
