//! `skelc build`: compile a skeleton and a capture to MEL (or JSON).

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::{LintArgs, Outcome};
use crate::diagnostics::render::Format;

#[derive(Debug, Args)]
pub struct BuildArgs {
    /// The skeleton: a .skel or .xml file.
    pub file: PathBuf,
    /// The marker capture (.trc).
    #[arg(long, value_name = "CAPTURE")]
    pub trc: PathBuf,
    /// Write the output here (atomically) instead of to stdout.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// The skeleton to build, when the file has several.
    #[arg(long, value_name = "NAME")]
    pub skeleton: Option<String>,
    /// Pose from this frame (the Frame# as written in the capture).
    #[arg(long, value_name = "N", conflicts_with_all = ["time", "mean"])]
    pub frame: Option<i64>,
    /// Pose from the row nearest to this time (seconds).
    #[arg(long, value_name = "T", conflicts_with_all = ["frame", "mean"], allow_negative_numbers = true)]
    pub time: Option<f64>,
    /// Pose from each marker's mean over frames A..B (inclusive).
    #[arg(long, value_name = "A..B", conflicts_with_all = ["frame", "time"])]
    pub mean: Option<String>,
    /// What to write.
    #[arg(long, value_enum, default_value = "mel")]
    pub emit: Emit,
    /// Maya's scene unit.
    #[arg(long = "scene-unit", value_enum, default_value = "cm")]
    pub scene_unit: SceneUnit,
    /// Maya's up axis.
    #[arg(long = "maya-up", value_enum, default_value = "y")]
    pub maya_up: MayaUp,
    /// Orient the joints after building them (`joint -e -oj xyz ...`).
    #[arg(long, value_enum, value_name = "ORDER")]
    pub orient: Option<Orient>,
    /// Prefix every joint name (several characters in one scene).
    #[arg(long, value_name = "P")]
    pub prefix: Option<String>,
    /// A rule table for XML joints without rules: FILE.skel[:SKELETON].
    #[arg(long, value_name = "FILE.skel[:SKELETON]")]
    pub rules: Option<String>,
    #[command(flatten)]
    pub lints: LintArgs,
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value = "human")]
    pub format: Format,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Emit {
    Mel,
    Json,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SceneUnit {
    Mm,
    Cm,
    M,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MayaUp {
    Y,
    Z,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Orient {
    Xyz,
}

pub fn run(args: BuildArgs) -> miette::Result<Outcome> {
    let _ = args;
    Err(miette::miette!("`skelc build` is not available yet"))
}
