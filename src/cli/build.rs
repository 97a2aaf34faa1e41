//! `skelc build`: compile a skeleton and a capture to MEL (or JSON).

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use miette::{miette, IntoDiagnostic, WrapErr};

use super::compile::compile_file;
use super::output::{check_output, write_atomically, Payload};
use super::{LintArgs, Outcome};
use crate::diagnostics::render::Format;
use crate::diagnostics::{codes, Diagnostic, LintLevels};
use crate::emit;
use crate::eval::{self, PoseChoice};
use crate::resolve::ir;
use crate::source::SourceMap;
use crate::syntax::ast::Unit;

#[derive(Debug, Args)]
pub struct BuildArgs {
    /// The skeleton: a .skel or .xml file.
    pub file: PathBuf,
    /// The marker capture (.trc or .c3d, recognised by its content).
    #[arg(long, visible_alias = "capture", value_name = "CAPTURE")]
    pub trc: PathBuf,
    /// The unit of a C3D capture that does not say (no POINT:UNITS).
    #[arg(long = "capture-unit", value_enum, value_name = "UNIT")]
    pub capture_unit: Option<SceneUnit>,
    /// Write the output here (atomically) instead of to stdout.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// The skeleton to build, when the file has several.
    #[arg(long, value_name = "NAME")]
    pub skeleton: Option<String>,
    /// Pose from this frame (the Frame# as written in the capture).
    #[arg(long, value_name = "N", conflicts_with_all = ["time", "mean"], allow_negative_numbers = true)]
    pub frame: Option<i64>,
    /// Pose from the row nearest to this time (seconds).
    #[arg(long, value_name = "T", conflicts_with_all = ["frame", "mean"], allow_negative_numbers = true)]
    pub time: Option<f64>,
    /// Pose from each marker's mean over frames A..B (inclusive).
    #[arg(long, value_name = "A..B", conflicts_with_all = ["frame", "time"])]
    pub mean: Option<String>,
    /// Read an exact (0, 0, 0) marker as a position, not as a gap.
    #[arg(long = "keep-zeros")]
    pub keep_zeros: bool,
    /// What to write.
    #[arg(long, value_enum, default_value = "mel")]
    pub emit: Emit,
    /// Maya's scene unit.
    #[arg(long = "scene-unit", value_enum, default_value = "cm")]
    pub scene_unit: SceneUnit,
    /// Maya's up axis.
    #[arg(long = "maya-up", value_enum, default_value = "y")]
    pub maya_up: MayaUp,
    /// Orient every joint: X toward its first child, Y toward its second
    /// (or the world up), written as each joint's jointOrient.
    #[arg(long, value_enum, value_name = "ORDER", num_args = 0..=1, default_missing_value = "xyz")]
    pub orient: Option<Orient>,
    /// Animate the skeleton with every frame of the capture, or with
    /// frames A..B (Frame#s, inclusive); the pose options choose the rest
    /// pose.
    #[arg(long, value_name = "A..B", num_args = 0..=1, default_missing_value = "")]
    pub animate: Option<String>,
    /// Take the rest pose of `--animate` from this static trial (the pose
    /// options then apply to it); the motion comes from `--trc`.
    /// A .trc or .c3d file, recognised by its content like `--trc`.
    #[arg(
        long = "rest-trc",
        visible_alias = "rest-capture",
        value_name = "CAPTURE",
        requires = "animate"
    )]
    pub rest_trc: Option<PathBuf>,
    /// Maya's frames per second for the keys of `--animate`.
    #[arg(long, value_name = "N", default_value_t = 24, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub fps: u32,
    /// Prefix every joint name (several characters in one scene); `chr:`
    /// puts the joints in the Maya namespace `chr` (nested: `a:b:`).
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
    /// A BVH motion file (with `--animate`).
    Bvh,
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

impl SceneUnit {
    pub(crate) fn unit(self) -> Unit {
        match self {
            SceneUnit::Mm => Unit::Mm,
            SceneUnit::Cm => Unit::Cm,
            SceneUnit::M => Unit::M,
        }
    }
}

/// Parses `--mean A..B`. The error is a usage message.
fn parse_mean(text: &str) -> miette::Result<PoseChoice> {
    let parsed = text
        .split_once("..")
        .and_then(|(a, b)| Some((a.trim().parse::<i64>().ok()?, b.trim().parse::<i64>().ok()?)));
    match parsed {
        Some((first, last)) => Ok(PoseChoice::Mean { first, last }),
        None => Err(miette!(
            help = "write the range as two Frame#s, e.g. `--mean 1..100`",
            "`--mean {}` is not a frame range",
            text.escape_debug()
        )),
    }
}

/// Picks the skeleton to build: the only one, or `--skeleton NAME` (also
/// `skelc tree --skeleton NAME`, so that both say E0223 alike).
pub(super) fn choose_skeleton<'p>(
    program: &'p ir::Program,
    wanted: Option<&str>,
    file: &str,
) -> Result<&'p ir::Skeleton, Diagnostic> {
    let names: Vec<&str> = program.skeletons.iter().map(|s| s.name.as_str()).collect();
    // Called only on a file without errors: no skeleton means none is
    // written (a file of marker sets, an empty file).
    let listed = if names.is_empty() {
        format!("`{file}` defines no skeleton")
    } else {
        format!("`{file}` defines {}", crate::resolve::suggest::list(&names))
    };
    match wanted {
        Some(name) => program
            .skeletons
            .iter()
            .find(|s| s.name == name)
            .ok_or_else(|| {
                let close = crate::resolve::suggest::suggest(
                    name,
                    program.skeletons.iter().map(|s| s.name.as_str()),
                );
                let help = crate::resolve::suggest::did_you_mean(&close)
                    .unwrap_or_else(|| "pass one of those names to `--skeleton`".to_string());
                Diagnostic::new(
                    &codes::SKELETON_CHOICE,
                    format!("there is no skeleton `{name}` in `{file}`"),
                )
                .with_note(listed)
                .with_help(help)
            }),
        None => match program.skeletons.as_slice() {
            [only] => Ok(only),
            [] => Err(Diagnostic::new(
                &codes::SKELETON_CHOICE,
                format!("`{file}` defines no skeleton to build"),
            )
            .with_help("build a file that defines a skeleton (`skeleton NAME : SET { ... }`)")),
            several => Err(Diagnostic::new(
                &codes::SKELETON_CHOICE,
                format!(
                    "`{file}` has {} skeletons: which one to build is unclear",
                    several.len()
                ),
            )
            .with_note(listed)
            .with_help("pass `--skeleton NAME`")),
        },
    }
}

pub fn run(args: BuildArgs) -> miette::Result<Outcome> {
    let pose = match (args.frame, args.time, args.mean.as_deref()) {
        (Some(n), _, _) => PoseChoice::Frame(n),
        (_, Some(t), _) => {
            if !t.is_finite() {
                return Err(miette!(
                    help = "give the time of a row in seconds, e.g. `--time 1.5`",
                    "`--time {t}` is not a time in seconds"
                ));
            }
            PoseChoice::Time(t)
        }
        (_, _, Some(range)) => parse_mean(range)?,
        _ => PoseChoice::FirstComplete,
    };
    let prefix = args.prefix.clone().unwrap_or_default();
    crate::emit::names::check_prefix(&prefix).map_err(|reason| {
        miette!(
            help = "e.g. `--prefix hero_`, or `--prefix chr:` for the Maya namespace `chr`",
            "{reason}"
        )
    })?;
    let levels = args.lints.checked_levels()?;
    let range = args
        .animate
        .as_deref()
        .map(super::animate::Range::parse)
        .transpose()?;
    if args.emit == Emit::Bvh && range.is_none() {
        return Err(miette!(
            help = "add `--animate` (every frame) or `--animate A..B`",
            "`--emit bvh` writes a motion, so it needs `--animate`"
        ));
    }
    // Opened first: a missing capture cannot run (exit 2) whatever the
    // skeleton holds. The first pass reads the rest pose: from the static
    // trial of `--rest-trc` when there is one.
    let rest_path = args.rest_trc.as_ref().unwrap_or(&args.trc);
    let trc = super::inputs::open_capture(rest_path)?;
    let motion_trc = match &args.rest_trc {
        Some(_) => Some(super::inputs::open_capture(&args.trc)?),
        None => None,
    };
    let compiled = compile_file(&args.file, args.rules.as_deref())?;
    if let Some(output) = &args.output {
        let inputs = [&args.file, &args.trc]
            .into_iter()
            .chain(&args.rest_trc)
            .chain(&compiled.inputs);
        check_output(output, inputs)?;
    }
    let mut sources = compiled.sources;
    let mut diagnostics = compiled.diagnostics;
    let file_name = args.file.display().to_string();
    let skeleton = if diagnostics.iter().any(Diagnostic::is_error) {
        None
    } else {
        match choose_skeleton(&compiled.program, args.skeleton.as_deref(), &file_name) {
            Ok(s) => Some(s),
            Err(d) => {
                diagnostics.push(d);
                None
            }
        }
    };
    let Some(skeleton) = skeleton else {
        return finish(&levels, args.format, diagnostics, &sources, None);
    };

    let trc_name = args.trc.display().to_string();
    let rest_name = rest_path.display().to_string();
    // With `--rest-trc`, the movement trial's header is checked first (its
    // own problems, the markers it lacks), then the static trial's markers.
    if let Some(motion_trc) = motion_trc {
        match super::inputs::read_capture_header(
            &trc_name,
            motion_trc,
            &mut sources,
            args.capture_unit,
        ) {
            Ok((reader, warnings)) => {
                diagnostics.extend(
                    warnings
                        .into_iter()
                        .filter(|d| !eval::allowed_by(skeleton, d)),
                );
                diagnostics.extend(eval::check_capture(skeleton, reader.header()));
            }
            Err(errors) => diagnostics.extend(errors),
        }
        if diagnostics.iter().any(Diagnostic::is_error) {
            return finish(&levels, args.format, diagnostics, &sources, None);
        }
    }
    let reader = match super::inputs::read_capture_header(
        &rest_name,
        trc,
        &mut sources,
        args.capture_unit,
    ) {
        Ok((reader, warnings)) => {
            // The capture's lints obey the skeleton's `allow`.
            diagnostics.extend(
                warnings
                    .into_iter()
                    .filter(|d| !eval::allowed_by(skeleton, d)),
            );
            reader.keep_zeros(args.keep_zeros)
        }
        Err(errors) => {
            diagnostics.extend(errors);
            return finish(&levels, args.format, diagnostics, &sources, None);
        }
    };
    let options = eval::Options {
        pose,
        scene_unit: args.scene_unit.unit(),
        maya_up: match args.maya_up {
            MayaUp::Y => eval::MayaUp::Y,
            MayaUp::Z => eval::MayaUp::Z,
        },
    };
    let trc_header = reader.header().clone();
    if args.rest_trc.is_some() {
        if let Some(d) = super::animate::rest_capture_lacks(skeleton, &trc_header, &trc_name) {
            diagnostics.push(d);
            return finish(&levels, args.format, diagnostics, &sources, None);
        }
    }
    let (posed, eval_diagnostics) = eval::evaluate(skeleton, reader, &mut sources, &options);
    diagnostics.extend(eval_diagnostics);
    let Some(mut posed) = posed else {
        return finish(&levels, args.format, diagnostics, &sources, None);
    };
    posed.file_docs = compiled.program.file_docs.clone();
    if args.rest_trc.is_some() {
        // The motion's capture; the rest pose's is named beside it.
        posed.capture_file = trc_name.clone();
    }
    if let eval::Pose::Frame {
        chosen: eval::Chosen::FirstComplete | eval::Chosen::FirstPresent,
        ..
    } = posed.pose
    {
        // Only for people: a program reading a machine format on stderr
        // must find nothing else there (the pose is in the output too).
        if !args.format.is_machine_readable() {
            eprintln!("skelc: using {}", posed.pose.explain());
        }
    }
    let machine = args.format.is_machine_readable();
    let text = if range.is_some() || args.orient.is_some() {
        let (rig, rest, warnings) = super::animate::rest_frames(skeleton, &posed, &trc_header);
        diagnostics.extend(warnings);
        let rest = match rest {
            Ok(rest) => rest,
            Err(errors) => {
                diagnostics.extend(errors);
                return finish(&levels, args.format, diagnostics, &sources, None);
            }
        };
        let animation = emit::animation::Animation {
            rig: &rig,
            rest: &rest,
            rest_capture: args.rest_trc.is_some().then_some(rest_name.as_str()),
            animated: range.is_some(),
            fps: args.fps,
            rate: 0.0,
        };
        let Some(range) = range else {
            // `--orient` alone: the rest frames as jointOrient.
            // The rest frames replace Maya's own `joint -e -oj`
            // orientation: `mel_animated` ignores `orient_xyz`.
            let options = emit::mel::MelOptions {
                prefix: prefix.clone(),
                orient_xyz: false,
            };
            let text = match args.emit {
                Emit::Mel => emit::mel::mel_animated(&posed, &options, &animation),
                Emit::Json | Emit::Bvh => emit::json::json(&posed, &prefix),
            }
            .map_err(|reason| miette!("cannot write the output: {reason}"))?;
            return finish(
                &levels,
                args.format,
                diagnostics,
                &sources,
                Some((Payload::Text(text), args.output.as_deref())),
            );
        };
        // The gaps are reported over the animated frames instead of the
        // frames read to reach the rest pose.
        diagnostics.retain(|d| d.code != &codes::MARKER_GAP);
        let again = super::inputs::open_capture(&args.trc)?;
        let reader = match super::inputs::read_capture_header(
            &trc_name,
            again,
            &mut sources,
            args.capture_unit,
        ) {
            // The header's warnings were reported by the first pass
            // (or, with `--rest-trc`, before it).
            Ok((reader, _)) => reader.keep_zeros(args.keep_zeros),
            Err(errors) => {
                diagnostics.extend(errors);
                return finish(&levels, args.format, diagnostics, &sources, None);
            }
        };
        let animation = emit::animation::Animation {
            rate: crate::capture::FrameSource::header(&reader).data_rate,
            ..animation
        };
        // The output is streamed into a temporary file while the capture
        // is read, and written only if the build succeeds.
        let mut spool = super::output::Spool::new(args.output.as_deref())?;
        let scratch = spool.scratch()?;
        let output = match args.emit {
            Emit::Mel => super::animate::Output::Mel,
            Emit::Bvh => super::animate::Output::Bvh,
            Emit::Json => super::animate::Output::Json,
        };
        let out = std::io::BufWriter::with_capacity(1 << 16, spool.file());
        let mut sink = super::animate::sink(output, &posed, &prefix, &animation, out, scratch)
            .map_err(|reason| miette!("cannot write the output: {reason}"))?;
        let result = super::animate::motion(
            skeleton,
            &rig,
            &rest,
            &posed,
            reader,
            &mut sources,
            range,
            !machine && std::io::IsTerminal::is_terminal(&std::io::stderr()),
            &mut *sink,
        );
        drop(sink);
        for lint in result.capture_lints {
            let known = diagnostics
                .iter()
                .any(|d| d.code == lint.code && d.message == lint.message);
            if !known {
                diagnostics.push(lint);
            }
        }
        diagnostics.extend(result.diagnostics);
        if let Some(reason) = result.failure {
            return Err(miette!("cannot write the output: {reason}"));
        }
        let Some(summary) = result.summary else {
            return finish(&levels, args.format, diagnostics, &sources, None);
        };
        if !machine {
            eprintln!("{}", super::animate::summary(&posed, &summary));
        }
        Payload::Spool(spool)
    } else {
        match args.emit {
            Emit::Mel => emit::mel::mel(
                &posed,
                &emit::mel::MelOptions {
                    prefix,
                    orient_xyz: false,
                },
            ),
            Emit::Json | Emit::Bvh => emit::json::json(&posed, &prefix),
        }
        .map(Payload::Text)
        .map_err(|reason| miette!("cannot write the output: {reason}"))?
    };
    finish(
        &levels,
        args.format,
        diagnostics,
        &sources,
        Some((text, args.output.as_deref())),
    )
}

/// Applies the lint levels, reports in `format` on stderr (stdout carries
/// the MEL or JSON output), and writes the output when nothing failed.
fn finish(
    levels: &LintLevels,
    format: Format,
    diagnostics: Vec<Diagnostic>,
    sources: &SourceMap,
    output: Option<(Payload, Option<&Path>)>,
) -> miette::Result<Outcome> {
    let diagnostics = levels.apply(diagnostics);
    let tally = super::print_diagnostics_on(super::Stream::Stderr, format, &diagnostics, sources);
    if tally.errors > 0 {
        return Ok(Outcome::ProblemsFound);
    }
    match output {
        Some((Payload::Spool(spool), _)) => spool.commit()?,
        Some((Payload::Text(text), Some(path))) => write_atomically(path, text.as_bytes())?,
        Some((Payload::Text(text), None)) => {
            let mut stdout = std::io::stdout().lock();
            stdout
                .write_all(text.as_bytes())
                .and_then(|()| stdout.flush())
                .into_diagnostic()
                .wrap_err("cannot write to stdout")?;
        }
        None => return Ok(Outcome::ProblemsFound),
    }
    Ok(Outcome::Success)
}
