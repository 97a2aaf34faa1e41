//! `skelc check`: every static check (and the capture checks with --trc).
//!
//! Diagnostics of all files are rendered together, in one format: the
//! machine formats (json, github, sarif) on stdout for the program reading
//! them, human and short on stderr like every other message to people.

use std::path::{Path, PathBuf};

use clap::Args;
use miette::miette;

use super::{LintArgs, Outcome};
use crate::diagnostics::render::{self, CaptureRow, Format, Group};
use crate::diagnostics::{Diagnostic, Tally};
use crate::eval::params::ParamValues;
use crate::resolve::ir;
use crate::source::SourceMap;

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The files to check (.skel or .xml).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Also check against these captures (.trc or .c3d, recognised by
    /// their content): `--trc a.trc --trc b.c3d`, or `--trc takes/*.trc`;
    /// with several, each capture's problems are reported under its name.
    /// Wins over `trc` in skelc.toml.
    #[arg(long, visible_alias = "capture", value_name = "CAPTURE", num_args = 1..)]
    pub trc: Vec<PathBuf>,
    /// The unit of a C3D capture that does not say (no POINT:UNITS).
    #[arg(long = "capture-unit", value_enum, value_name = "UNIT")]
    pub capture_unit: Option<super::build::SceneUnit>,
    /// The capture's vertical axis, over the skeleton's `up` [default: the
    /// skeleton's `up`, or `capture-up` of skelc.toml].
    #[arg(long = "capture-up", value_enum, value_name = "AXIS")]
    pub capture_up: Option<super::build::CaptureAxis>,
    /// The subject to check against, in a capture whose labels are
    /// `SUBJECT:MARKER` of several subjects.
    #[arg(long, value_name = "NAME")]
    pub subject: Option<String>,
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value = "human")]
    pub format: Format,
    /// With --trc: read an exact (0, 0, 0) marker as a position, not as a gap.
    #[arg(long = "keep-zeros", overrides_with = "no_keep_zeros")]
    pub keep_zeros: bool,
    /// Read an exact (0, 0, 0) marker as a gap even when skelc.toml says
    /// `keep-zeros = true`.
    #[arg(long = "no-keep-zeros", overrides_with = "keep_zeros")]
    pub no_keep_zeros: bool,
    /// A rule table for XML joints without rules: FILE.skel[:SKELETON].
    #[arg(long, value_name = "FILE.skel[:SKELETON]")]
    pub rules: Option<String>,
    #[command(flatten)]
    pub params: super::params::ParamArgs,
    #[command(flatten)]
    pub lints: LintArgs,
}

pub fn run(args: CheckArgs) -> miette::Result<Outcome> {
    let command_line = args.lints.checked_levels()?;
    let mut sources = SourceMap::new();
    let mut diagnostics = Vec::new();
    // Each capture's problems, with the lint levels of the files checked
    // against it already applied.
    let mut checked: Vec<(String, Vec<Diagnostic>, Option<u64>)> = Vec::new();
    // Files under different project files are checked with each one's
    // settings; the flags win over every file.
    for group in super::project::group(&args.files, &mut sources) {
        diagnostics.extend(group.problems);
        let project = group.project.as_ref();
        let levels = match project {
            Some(project) => project.merge_levels(command_line.clone()),
            None => command_line.clone(),
        };
        let mut found = Vec::new();
        let mut programs = Vec::new();
        for path in group.files {
            let (_, _, program, problems) =
                super::compile::compile_into(path, args.rules.as_deref(), &mut sources)?;
            found.extend(problems);
            programs.push(program);
        }
        let resolved = !found.iter().any(Diagnostic::is_error);
        let (param_values, problems) =
            super::params::for_programs(&args.params, project, &programs, resolved, &mut sources)?;
        found.extend(problems);
        let captures = match (&args.trc[..], project.and_then(|p| p.trc.clone())) {
            ([], Some(trc)) => vec![trc],
            (given, _) => given.to_vec(),
        };
        let keep_zeros = super::project::keep_zeros(args.keep_zeros, args.no_keep_zeros, project);
        let capture_up = super::project::capture_up(args.capture_up, project);
        for trc in &captures {
            let reading = Reading {
                keep_zeros,
                unit: args.capture_unit,
                capture_up,
                subject: args.subject.as_deref(),
            };
            let (mut problems, frames) =
                check_capture(trc, &reading, &programs, &param_values, &mut sources)?;
            if !problems.iter().any(Diagnostic::is_error) {
                problems.extend(motion_checks(
                    trc,
                    &reading,
                    &programs,
                    &param_values,
                    &mut sources,
                )?);
            }
            checked.push((trc.display().to_string(), levels.apply(problems), frames));
        }
        diagnostics.extend(levels.apply(found));
    }
    if args.trc.len() > 1 {
        return Ok(report_per_capture(
            args.format,
            diagnostics,
            checked,
            &sources,
        ));
    }
    diagnostics.extend(checked.into_iter().flat_map(|(_, found, _)| found));
    let tally = super::print_diagnostics(args.format, &diagnostics, &sources);
    Ok(outcome(tally))
}

/// Reports a check against several captures: the files' own problems,
/// then each capture's under its name (`==> walk.trc <==`) and a table, for
/// people; one document whose diagnostics name their capture, for
/// programs.
fn report_per_capture(
    format: Format,
    file_diagnostics: Vec<Diagnostic>,
    checked: Vec<(String, Vec<Diagnostic>, Option<u64>)>,
    sources: &SourceMap,
) -> Outcome {
    let rows: Vec<CaptureRow> = checked
        .iter()
        .map(|(name, found, frames)| {
            let tally = Tally::of(found);
            CaptureRow {
                capture: name.clone(),
                frames: *frames,
                warnings: tally.warnings,
                errors: tally.errors,
                output: None,
            }
        })
        .collect();
    let mut tally = Tally::of(&file_diagnostics);
    for row in &rows {
        tally.errors += row.errors;
        tally.warnings += row.warnings;
    }
    if format.is_machine_readable() {
        let mut groups = vec![Group {
            capture: None,
            diagnostics: &file_diagnostics,
            sources,
        }];
        groups.extend(checked.iter().map(|(name, found, _)| Group {
            capture: Some(name.as_str()),
            diagnostics: found,
            sources,
        }));
        print!("{}", render::render_groups(format, &groups, &rows, false));
        return outcome(tally);
    }
    let mut printed_any = false;
    if !file_diagnostics.is_empty() {
        super::print_diagnostics(format, &file_diagnostics, sources);
        printed_any = true;
    }
    for (name, found, _) in &checked {
        if found.is_empty() {
            continue;
        }
        super::batch::print_heading(name, &mut printed_any);
        super::print_diagnostics(format, found, sources);
    }
    eprint!("{}", super::batch::table(&rows));
    let failed = rows.iter().filter(|row| row.errors > 0).count();
    let checked = crate::diagnostics::words::count(rows.len() as u64, "capture");
    match failed {
        0 => eprintln!("skelc: checked {checked}"),
        1 => eprintln!("skelc: checked {checked}; 1 has errors"),
        n => eprintln!("skelc: checked {checked}; {n} have errors"),
    }
    outcome(tally)
}

/// Exit 1 when errors remain after the lint levels were applied.
fn outcome(tally: Tally) -> Outcome {
    if tally.errors > 0 {
        Outcome::ProblemsFound
    } else {
        Outcome::Success
    }
}

/// Reads the whole capture (one row at a time) and returns its problems
/// and those of the skeletons against it: everything `skelc build` would
/// report that does not depend on a chosen frame.
/// Also returns the capture's frames (rows read), when its header could be
/// read. The language server runs it too, for the project's capture.
pub(crate) fn check_capture(
    path: &Path,
    reading: &Reading,
    programs: &[ir::Program],
    params: &[Vec<ParamValues>],
    sources: &mut SourceMap,
) -> miette::Result<(Vec<Diagnostic>, Option<u64>)> {
    let name = path.display().to_string();
    let file = super::inputs::open_capture(path)?;
    let (reader, mut diagnostics) = match super::inputs::read_capture_header(
        &name,
        file,
        sources,
        reading.unit,
        reading.subject,
    ) {
        Ok(opened) => opened,
        Err(problems) if problems.is_empty() => {
            // The reader always explains why it could not read a header;
            // this keeps the run honest if it ever does not.
            return Err(miette!(
                help = "check that the file is a TRC capture",
                "cannot read the header of the capture `{name}`"
            ));
        }
        Err(problems) => return Ok((problems, None)),
    };
    let header = reader.header().clone();
    let (summary, rows) = reader.keep_zeros(reading.keep_zeros).summarize(sources);
    diagnostics.extend(rows);
    // The capture's own lints (W0301, W0302) are reported once, for every
    // skeleton checked against it: silenced when each of them allows it.
    let skeletons: Vec<&ir::Skeleton> = programs.iter().flat_map(|p| &p.skeletons).collect();
    if !skeletons.is_empty() {
        diagnostics.retain(|d| !skeletons.iter().all(|s| crate::eval::allowed_by(s, d)));
    }
    diagnostics.extend(capture_checks(&header, &summary, programs, params, sources));
    diagnostics.extend(pose_checks(path, reading, programs, params, sources)?);
    Ok((diagnostics, Some(summary.frames)))
}

/// How a capture is read for its checks: the flags and project keys that
/// `build` reads it with too.
pub(crate) struct Reading<'a> {
    pub keep_zeros: bool,
    pub unit: Option<super::build::SceneUnit>,
    pub capture_up: Option<crate::eval::CaptureUp>,
    /// `--subject`: the subject of a capture of several.
    pub subject: Option<&'a str>,
}

/// Every resolved skeleton of `programs` with its parameters' values:
/// `params` holds one list per program, one entry per skeleton (as
/// `cli::params::for_programs` gathers them); every default where it has
/// none.
fn with_params<'p>(
    programs: &'p [ir::Program],
    params: &'p [Vec<ParamValues>],
) -> impl Iterator<Item = (&'p ir::Skeleton, std::borrow::Cow<'p, ParamValues>)> {
    programs.iter().enumerate().flat_map(move |(p, program)| {
        program
            .skeletons
            .iter()
            .enumerate()
            .map(move |(k, skeleton)| {
                let given = params.get(p).and_then(|values| values.get(k));
                let values = match given {
                    Some(values) => std::borrow::Cow::Borrowed(values),
                    None => std::borrow::Cow::Owned(ParamValues::defaults(skeleton.params.len())),
                };
                (skeleton, values)
            })
    })
}

/// A diagnostic's code and primary place (file name and byte range).
type Place = (&'static str, Option<(String, u32, u32)>);

/// The pose sanity lints of every resolved skeleton on its first complete
/// frame: the pose `skelc build` uses by default. Each skeleton reads the
/// capture again, from its start to that frame. A cause shared by
/// several skeletons of the run (an inherited rule or `up`, the capture's
/// unit) gives its warning once: compared by code and primary place (by
/// file name, as in [`capture_checks`]).
fn pose_checks(
    path: &Path,
    reading: &Reading,
    programs: &[ir::Program],
    params: &[Vec<ParamValues>],
    sources: &mut SourceMap,
) -> miette::Result<Vec<Diagnostic>> {
    let name = path.display().to_string();
    let mut seen: Vec<Place> = Vec::new();
    let mut found = Vec::new();
    for (skeleton, params) in with_params(programs, params) {
        let file = super::inputs::open_capture(path)?;
        // The header's problems were reported by the first reading.
        let Ok((reader, _)) =
            super::inputs::read_capture_header(&name, file, sources, reading.unit, reading.subject)
        else {
            continue;
        };
        let reader = reader.keep_zeros(reading.keep_zeros);
        for diagnostic in
            crate::eval::first_frame_sanity(skeleton, reader, sources, reading.capture_up, &params)
        {
            // One cause, one warning: the key is the code and the primary
            // place (`up = y` of a base that two skeletons inherit, the
            // capture's `Units`), not the message, which names the
            // skeleton.
            let primary = diagnostic.primary().map(|l| {
                (
                    sources.name(l.span.file).to_string(),
                    l.span.start,
                    l.span.end,
                )
            });
            let key = (diagnostic.code.id, primary);
            if !seen.contains(&key) {
                seen.push(key);
                found.push(diagnostic);
            }
        }
    }
    Ok(found)
}

/// The lints of `build --animate` over the whole capture that no single
/// frame shows: W0410 `degenerate_orient` and W0411 `bone_stretch` (from
/// `build`'s default rest pose, the first complete frame) and W0412
/// `irregular_rate` (which a BVH would have), for every skeleton. Each skeleton's motion is solved as
/// `build --animate` solves it, into a sink that keeps nothing. The
/// command line runs them; the language server leaves them out (a whole
/// motion on every edit). A warning that several skeletons share (the
/// capture's rate) is given once.
fn motion_checks(
    path: &Path,
    reading: &Reading,
    programs: &[ir::Program],
    params: &[Vec<ParamValues>],
    sources: &mut SourceMap,
) -> miette::Result<Vec<Diagnostic>> {
    use crate::diagnostics::codes;
    let name = path.display().to_string();
    let mut found: Vec<Diagnostic> = Vec::new();
    for (skeleton, params) in with_params(programs, params) {
        // The capture's own problems were reported by the first reading,
        // and the rest pose's by the pose checks.
        let read = |sources: &mut SourceMap| -> miette::Result<Option<_>> {
            let file = super::inputs::open_capture(path)?;
            Ok(super::inputs::read_capture_header(
                &name,
                file,
                sources,
                reading.unit,
                reading.subject,
            )
            .ok()
            .map(|(reader, _)| reader.keep_zeros(reading.keep_zeros)))
        };
        let Some(reader) = read(sources)? else {
            continue;
        };
        let header = reader.header().clone();
        let options = crate::eval::Options {
            capture_up: reading.capture_up,
            ..Default::default()
        };
        let (posed, _) = crate::eval::evaluate(skeleton, reader, sources, &options, &params);
        let Some(posed) = posed else {
            continue;
        };
        let (rig, rest, _) = super::animate::rest_frames(skeleton, &posed, &header);
        let (Ok(rest), Some(reader)) = (rest, read(sources)?) else {
            continue;
        };
        let animated = super::animate::motion(
            skeleton,
            &rig,
            &rest,
            &posed,
            reader,
            sources,
            super::animate::Range::All,
            false,
            true,
            &mut Discard,
        );
        for d in animated.diagnostics {
            let wanted = [
                &codes::DEGENERATE_ORIENT,
                &codes::BONE_STRETCH,
                &codes::IRREGULAR_RATE,
            ]
            .contains(&d.code);
            if wanted
                && !found
                    .iter()
                    .any(|f| f.code == d.code && f.message == d.message)
            {
                found.push(d);
            }
        }
    }
    Ok(found)
}

/// The motion sink of [`motion_checks`]: it asks for BVH's angles (so
/// that the motion's BVH-only lint is made) and keeps nothing.
struct Discard;

impl crate::emit::animation::MotionSink for Discard {
    fn angles(&self) -> crate::animate::motion::Angles {
        crate::animate::motion::Angles {
            maya: false,
            bvh: true,
        }
    }
    fn frame(&mut self, _: &crate::animate::motion::FrameOut) -> Result<(), String> {
        Ok(())
    }
    fn finish(&mut self) -> Result<(), String> {
        Ok(())
    }
}

/// The problems of every resolved skeleton of `programs` against the
/// capture described by `header` and `summary` (the checks `skelc build`
/// makes before evaluating, and the gaps of every needed marker over the
/// whole capture).
///
/// Skeletons that inherit a rule (`hero extends arms`, `arms` checked too)
/// would report the same problem at the same place once each: it is
/// reported once. "The same place" is compared by file name, since a file
/// checked and also loaded by another's `use` is in the map twice.
fn capture_checks(
    header: &crate::capture::TrcHeader,
    summary: &crate::capture::CaptureSummary,
    programs: &[ir::Program],
    params: &[Vec<ParamValues>],
    sources: &SourceMap,
) -> Vec<Diagnostic> {
    let place = |d: &Diagnostic| {
        let labels: Vec<(&str, u32, u32, String)> = d
            .labels
            .iter()
            .map(|l| {
                let name = sources.name(l.span.file);
                (name, l.span.start, l.span.end, l.message.clone())
            })
            .collect();
        (d.code.id, d.message.clone(), labels)
    };
    let mut seen = Vec::new();
    let mut found = Vec::new();
    for (skeleton, params) in with_params(programs, params) {
        let mut found_here = crate::eval::check_capture(skeleton, header, &params);
        // Against a capture of another protocol (E0407), the gaps of the
        // few markers it shares are noise beside the one cause.
        let foreign = found_here
            .iter()
            .any(|d| d.code == &crate::diagnostics::codes::FOREIGN_CAPTURE);
        if !foreign {
            found_here.extend(crate::eval::check_gaps(skeleton, header, summary));
        }
        for diagnostic in found_here {
            let key = place(&diagnostic);
            if !seen.contains(&key) {
                seen.push(key);
                found.push(diagnostic);
            }
        }
    }
    found
}
