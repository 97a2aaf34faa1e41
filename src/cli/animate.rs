//! `skelc build --animate` and `--orient`: drives the animate stage from
//! the posed skeleton (the rest pose) and a second streaming pass over the
//! capture, whose rule positions the eval stage computes frame by frame.

use std::sync::atomic::{AtomicBool, Ordering};

use miette::miette;

use crate::animate::checks::{self, Context};
use crate::animate::motion::{MotionSummary, Poser, Solved, Solver};
use crate::animate::rest::{self, Rest};
use crate::animate::stages;
use crate::animate::write_behind::SolvedBatch;
use crate::animate::{Orient, Rig};
use crate::capture::{Frame, FrameBatch, FrameSource};
use crate::diagnostics::{codes, words, Diagnostic};
use crate::emit;
use crate::emit::animation::{Animation, MotionSink};
use crate::eval::frames::{Evaluated, FrameEvaluator};
use crate::eval::{self, MayaUp, PosedSkeleton};
use crate::resolve::ir;
use crate::source::SourceMap;

/// `--animate` or `--animate A..B`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Range {
    All,
    Frames { first: i64, last: i64 },
}

impl Range {
    /// Parses the value of `--animate` (empty: every frame). The error is
    /// a usage message.
    pub fn parse(text: &str) -> miette::Result<Range> {
        if text.trim().is_empty() {
            return Ok(Range::All);
        }
        let parsed = text.split_once("..").and_then(|(a, b)| {
            Some((a.trim().parse::<i64>().ok()?, b.trim().parse::<i64>().ok()?))
        });
        match parsed {
            Some((first, last)) if first <= last => Ok(Range::Frames { first, last }),
            Some((first, last)) => Err(miette!(
                help = format!("write the first frame first, e.g. `--animate {last}..{first}`"),
                "`--animate {}` ends before it starts",
                text.escape_debug()
            )),
            None => Err(miette!(
                help = "write the range as two Frame#s, e.g. `--animate 1..100`, or `--animate` alone for every frame",
                "`--animate {}` is not a frame range",
                text.escape_debug()
            )),
        }
    }

    fn contains(self, number: i64) -> bool {
        match self {
            Range::All => true,
            Range::Frames { first, last } => (first..=last).contains(&number),
        }
    }

    /// `the capture`, `frames 10..20`.
    fn describe(self) -> String {
        match self {
            Range::All => "the capture".to_string(),
            Range::Frames { first, last } => format!("frames {first}..{last}"),
        }
    }
}

/// The rig with the default orientation of every joint, and its rest
/// frames from the posed skeleton. `Err` holds E0410 (and the other rest
/// errors); the warnings (W0410) are returned beside.
pub fn rest_frames(
    skeleton: &ir::Skeleton,
    posed: &PosedSkeleton,
    header: &crate::capture::TrcHeader,
) -> (Rig, Result<Rest, Vec<Diagnostic>>, Vec<Diagnostic>) {
    // Each joint's `orient` (its defaults where it has none).
    let orients: Vec<Orient> = skeleton.joints.iter().map(|j| j.orient.clone()).collect();
    let rig = Rig::new(skeleton, &orients);
    let positions: Vec<glam::DVec3> = posed.joints.iter().map(|j| j.position).collect();
    // The rest positions of `rig.points`, in the order `Rig::new` made
    // them: per joint, its aim then its up, when not a plain joint.
    let mut point_positions = Vec::with_capacity(rig.points.len());
    for (joint, posed_joint) in skeleton.joints.iter().zip(&posed.joints) {
        for (point, at) in [&joint.orient.aim, &joint.orient.up]
            .into_iter()
            .zip(posed_joint.orient)
        {
            if point
                .as_ref()
                .is_some_and(|p| !matches!(p, ir::Point::Joint { .. }))
            {
                // A point the rest pose cannot evaluate gives no
                // direction: reported as the rest problem it causes.
                point_positions.push(at.unwrap_or(glam::DVec3::NAN));
            }
        }
    }
    let world_up = match posed.space.maya_up {
        MayaUp::Y => glam::DVec3::Y,
        MayaUp::Z => glam::DVec3::Z,
    };
    let rest_pose = posed.pose.describe();
    let unit = posed.space.scene_unit.suffix();
    let cx = Context {
        skeleton,
        rig: &rig,
        header,
        rest_pose: &rest_pose,
        unit,
    };
    let result = rest::rest(&rig, &positions, &point_positions, world_up);
    let (result, warnings) = match result {
        Ok(rest) => {
            let warnings = checks::demoted(&cx, &rest);
            (Ok(rest), warnings)
        }
        Err(problems) => (Err(checks::rest_problems(&cx, &problems)), Vec::new()),
    };
    let warnings = warnings
        .into_iter()
        .filter(|d| !eval::allowed_by(skeleton, d))
        .collect();
    (rig, result, warnings)
}

/// The animated outputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Output {
    Mel,
    Bvh,
    Json,
}

/// The streaming writer of `output` for `posed` animated by `animation`,
/// writing to `out`, with `spill` for what it must hold until the end
/// (the MEL's keys; the BVH's frames when the capture's declared count,
/// `declared`, is not the take's). `Err` is the emitter's plain reason.
pub fn sink<'a, W, S>(
    output: Output,
    posed: &PosedSkeleton,
    prefix: &str,
    animation: &Animation<'a>,
    out: W,
    spill: S,
    declared: Option<u64>,
) -> Result<Box<dyn MotionSink + Send + 'a>, String>
where
    W: emit::bvh::Rewritable + Send + 'a,
    S: std::io::Read + std::io::Write + std::io::Seek + Send + 'a,
{
    let buffered = |out| std::io::BufWriter::with_capacity(1 << 16, out);
    Ok(match output {
        Output::Mel => {
            let options = emit::mel::MelOptions {
                prefix: prefix.to_string(),
                orient_xyz: false,
            };
            Box::new(emit::mel::MelWriter::new(
                posed,
                &options,
                animation,
                buffered(out),
                spill,
            )?)
        }
        Output::Bvh => Box::new(emit::bvh::BvhWriter::new(
            posed, prefix, animation, out, spill, declared,
        )?),
        Output::Json => Box::new(emit::json::JsonWriter::new(
            posed,
            prefix,
            animation,
            buffered(out),
        )?),
    })
}

/// What the motion pass gives.
pub struct Animated {
    /// What the motion measured, when it could be solved (and was handed
    /// to the sink, which was finished).
    pub summary: Option<MotionSummary>,
    pub diagnostics: Vec<Diagnostic>,
    /// The capture's lints of the whole file (W0301, W0302), some of which
    /// the rest pose's pass may have reported already.
    pub capture_lints: Vec<Diagnostic>,
    /// The sink's reason when it refused the motion (an emitter's last
    /// guard, or a write that failed): the output is lost.
    pub failure: Option<String>,
}

/// Why the solver stops handing frames on once the writer has failed (the
/// writer's own reason is the one reported).
const STOPPED: &str = "the output stopped taking frames";

/// `--rest-lengths median`: gives every bone of the rest pose its median
/// rule length over the frames of `range` of the capture behind `reader`
/// (its direction kept, and each joint's `orient` points moved with it, so
/// that the rest frames keep their axes). The motion pass reports the
/// capture's problems; this reading says nothing.
pub fn median_rest_lengths<R: FrameSource>(
    skeleton: &ir::Skeleton,
    posed: &mut PosedSkeleton,
    mut reader: R,
    range: Range,
) {
    let header = reader.header().clone();
    // The values the rest pose used: a default is evaluated once, there.
    let mut evaluator = FrameEvaluator::new(skeleton, &[], &header, posed.space, &posed.params);
    reader.read_only(evaluator.markers());
    let parents: Vec<Option<usize>> = posed.joints.iter().map(|j| j.parent).collect();
    let mut lengths = rest::BoneLengths::new(&parents);
    let mut frame = Frame::default();
    let mut evaluated = Evaluated::default();
    let mut scratch = SourceMap::new();
    while let Ok(true) = reader.next_frame(&mut frame, &mut scratch) {
        if range.contains(frame.number) {
            evaluator.evaluate(&frame, &mut evaluated);
            lengths.add(&evaluated.joints);
        }
    }
    let positions: Vec<glam::DVec3> = posed.joints.iter().map(|j| j.position).collect();
    let moved = rest::with_lengths(&positions, &parents, &lengths.medians());
    for ((joint, old), new) in posed.joints.iter_mut().zip(&positions).zip(moved) {
        let shift = new - *old;
        joint.position = new;
        for point in joint.orient.iter_mut().flatten() {
            *point += shift;
        }
    }
}

/// The solver's consumer: each solved frame goes into `batch`, on its way
/// to the writer, unless the writer has `stopped`.
fn keep<'b>(
    batch: &'b mut SolvedBatch,
    stopped: &'b AtomicBool,
) -> impl FnMut(&Solved<'_>) -> Result<(), String> + 'b {
    move |frame| {
        if stopped.load(Ordering::Relaxed) {
            return Err(STOPPED.to_string());
        }
        batch.push(frame);
        Ok(())
    }
}

/// Streams the capture behind `reader`, evaluates every frame of `range`,
/// solves the motion frame by frame and hands each frame to `sink`, whose
/// `finish` is called when the motion is complete and the pass found no
/// error. Memory stays flat whatever the number of frames: only a gap's
/// frames are held (see [`Solver`]). With `threads`, the pass's stages
/// share two workers (three with three cores); without, they take turns on
/// this thread (a batch runs its captures side by side instead).
#[allow(clippy::too_many_arguments)]
pub fn motion<R: FrameSource + Send>(
    skeleton: &ir::Skeleton,
    rig: &Rig,
    rest: &Rest,
    posed: &PosedSkeleton,
    mut reader: R,
    sources: &mut SourceMap,
    range: Range,
    progress: bool,
    threads: bool,
    sink: &mut (dyn MotionSink + Send),
) -> Animated {
    let header = reader.header().clone();
    // The values the rest pose used: a default is evaluated once, there.
    let mut evaluator =
        FrameEvaluator::new(skeleton, &rig.points, &header, posed.space, &posed.params);
    // The gaps counted below, and their warnings, are of these markers only.
    reader.read_only(evaluator.markers());
    let centimetre = 10.0 / posed.space.scene_unit.in_mm();
    let mut solver = Some(Solver::new(rig, rest, centimetre));
    let mut failure: Option<String> = None;
    let mut diagnostics = Vec::new();
    let mut seen: Option<(i64, i64, f64, f64)> = None;
    // The gaps of the animated frames, for W0402 over the range.
    let mut gaps = crate::capture::CaptureSummary::new(header.markers.len());
    let mut steps = checks::TimeSteps::new(header.data_rate);
    let mut rows = 0u64;
    let bar = progress.then(|| progress_bar(header.declared_frames));
    let angles = sink.angles();
    let mut poser = Poser::new(rig, rest, angles);
    // The writer's first error; after it the solver refuses every frame.
    let mut written: Result<(), String> = Ok(());
    let writer_stopped = AtomicBool::new(false);
    let mut finished = None;
    // Three stages: the capture is parsed and the rules evaluated on its
    // frames; the frames are solved; their angles and the output's text
    // are made. Whichever worker is free takes the next stage; more
    // workers than stages would only wait.
    let workers = match threads {
        true => std::thread::available_parallelism().map_or(2, |n| n.get().clamp(2, 3)),
        false => 1,
    };
    stages::run(
        workers,
        |batch: &mut FrameBatch<Evaluated>| {
            batch.fill(&mut reader, sources, |frames: &[Frame], evaluated| {
                for frame in frames.iter().filter(|f| range.contains(f.number)) {
                    gaps.add(frame);
                    steps.add(frame.number, frame.time);
                }
                evaluator.evaluate_frames(frames, evaluated, |f| range.contains(f.number));
            })
        },
        |read: Option<&mut FrameBatch<Evaluated>>, out: &mut SolvedBatch| {
            out.clear();
            let mut consume = keep(out, &writer_stopped);
            let Some(read) = read else {
                // After the last frame.
                if let Some(outside) = range_outside(range, seen, &header, rows) {
                    diagnostics.push(outside);
                }
                // The frames held for a gap are finished only when nothing
                // stops the motion.
                if failure.is_none() && !diagnostics.iter().any(Diagnostic::is_error) {
                    finished = solver.take().map(|solver| solver.finish(&mut consume));
                }
                return;
            };
            read.for_each(|read| {
                let (frame, evaluated) = match read {
                    Ok(read) => read,
                    Err(d) => {
                        // A malformed row is the capture's error; reading goes
                        // on so that every such row is reported.
                        diagnostics.push(d);
                        return;
                    }
                };
                if let Some(bar) = &bar {
                    if rows % 256 == 0 {
                        bar.set_position(rows);
                    }
                }
                rows += 1;
                seen = Some(match seen {
                    None => (frame.number, frame.number, frame.time, frame.time),
                    Some((a, b, ta, tb)) => (
                        a.min(frame.number),
                        b.max(frame.number),
                        ta.min(frame.time),
                        tb.max(frame.time),
                    ),
                });
                // After a refusal the frames are still read, for the capture's
                // diagnostics, but no longer solved.
                let solver = solver.as_mut().filter(|_| failure.is_none());
                if let Some(solver) = solver.filter(|_| range.contains(frame.number)) {
                    if let Err(reason) = solver.push(
                        frame.number,
                        frame.time,
                        &evaluated.joints,
                        &evaluated.points,
                        &mut consume,
                    ) {
                        failure = Some(reason);
                    }
                }
            });
        },
        |out: &mut SolvedBatch| {
            if writer_stopped.load(Ordering::Relaxed) {
                return;
            }
            for frame in out.frames() {
                if let Err(reason) = sink.frame(poser.pose(&frame)) {
                    writer_stopped.store(true, Ordering::Relaxed);
                    written = Err(reason);
                    return;
                }
            }
        },
    );
    let finish_warnings = reader.finish(sources);
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    // The capture's own lints over the whole file (the first pass may
    // have stopped at the rest pose); the caller drops those it already
    // reported.
    let capture_lints: Vec<Diagnostic> = finish_warnings
        .into_iter()
        .filter(|d| !eval::allowed_by(skeleton, d))
        .collect();
    // The writer's own reason comes first: the solver's is only that the
    // writer stopped.
    let failure = written.err().or(failure);
    if diagnostics.iter().any(Diagnostic::is_error) || failure.is_some() {
        return Animated {
            summary: None,
            diagnostics,
            capture_lints,
            failure,
        };
    }
    let rest_pose = posed.pose.describe();
    let unit = posed.space.scene_unit.suffix();
    let cx = Context {
        skeleton,
        rig,
        header: &header,
        rest_pose: &rest_pose,
        unit,
    };
    let described = range.describe();
    // `check_gaps` leaves out what the skeleton allows.
    let mut lints = eval::gap_warnings(skeleton, &header, &gaps, "animated");
    let mut failure = None;
    let summary = match finished {
        None => None,
        Some(Err(reason)) => {
            failure = Some(reason);
            None
        }
        Some(Ok(Ok(summary))) => {
            lints.extend(checks::motion_lints(&cx, rest, &summary, &described));
            if angles.bvh {
                lints.extend(checks::irregular_rate(&header, &steps));
            }
            Some(summary)
        }
        Some(Ok(Err(problems))) => {
            diagnostics.extend(checks::motion_problems(&cx, &problems, &described));
            None
        }
    };
    if summary.is_some() {
        if let Err(reason) = sink.finish() {
            failure = Some(reason);
        }
    }
    lints.retain(|d| !eval::allowed_by(skeleton, d));
    diagnostics.extend(lints);
    Animated {
        summary,
        diagnostics,
        capture_lints,
        failure,
    }
}

/// E0412: `--animate A..B` outside the frames the capture holds (`seen`:
/// the first and last Frame# and Time of its `rows` rows).
fn range_outside(
    range: Range,
    seen: Option<(i64, i64, f64, f64)>,
    header: &crate::capture::TrcHeader,
    rows: u64,
) -> Option<Diagnostic> {
    let (Range::Frames { first, last }, Some((a, b, ta, tb))) = (range, seen) else {
        return None;
    };
    if first >= a && last <= b {
        return None;
    }
    let d = Diagnostic::new(
        &codes::ANIMATE_RANGE_OUTSIDE,
        format!(
            "`--animate {first}..{last}` lies outside the capture `{}`",
            header.file_name
        ),
    );
    let d = match header.declared_frames_span {
        Some(span) => d.with_primary(span, "the capture's frame count"),
        None => d.with_primary(header.marker_row_span, "the capture's markers"),
    };
    Some(
        d.with_note(format!(
            "`{}` holds frames {a} to {b} (times {ta} s to {tb} s, {})",
            header.file_name,
            words::count(rows, "row")
        ))
        .with_help(format!(
            "give a range within {a}..{b}, or `--animate` alone for every frame"
        )),
    )
}

/// A bar over the capture's declared frames (a counter without them), on
/// stderr.
fn progress_bar(frames: Option<u64>) -> indicatif::ProgressBar {
    let bar = match frames {
        Some(n) => indicatif::ProgressBar::new(n),
        None => indicatif::ProgressBar::new_spinner(),
    };
    let style = match frames {
        Some(_) => {
            indicatif::ProgressStyle::with_template("skelc: animating {bar:40} {pos}/{len} frames")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        }
        None => indicatif::ProgressStyle::with_template("skelc: animating {spinner} {pos} frames")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
    };
    bar.set_style(style);
    bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
    bar
}

/// The one summary line after an animated build.
pub fn summary(posed: &PosedSkeleton, motion: &MotionSummary) -> String {
    let unit = posed.space.scene_unit.suffix();
    let frames = words::count(motion.frames, "frame");
    let joints = words::count(posed.joints.len() as u64, "joint");
    match motion.largest {
        Some(l) => format!(
            "skelc: animated {frames} of {joints}; the skeleton is at most {:.3} {unit} from its rules (joint `{}`, frame {})",
            l.distance,
            posed.joints.get(l.joint).map_or("?", |j| j.name.as_str()),
            l.frame
        ),
        None => format!("skelc: animated {frames} of {joints}"),
    }
}

/// E0415: the static trial of `--rest-trc` lacks markers the skeleton's
/// rules or `orient` points need (the movement trial `motion` has them:
/// it was checked first).
pub fn rest_capture_lacks(
    skeleton: &ir::Skeleton,
    rest: &crate::capture::TrcHeader,
    motion: &str,
) -> Option<Diagnostic> {
    /// The uses labelled, at most.
    const LABELLED: usize = 6;
    let absent = eval::absent_markers(skeleton, rest);
    if absent.is_empty() {
        return None;
    }
    let names: Vec<String> = absent.iter().map(|(n, _)| format!("`{n}`")).collect();
    let listed = match names.as_slice() {
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
        [] => String::new(),
    };
    let mut d = Diagnostic::new(
        &codes::REST_CAPTURE_LACKS_MARKERS,
        format!(
            "the rest capture `{}` lacks {} the skeleton needs: {listed}",
            rest.file_name,
            words::count(absent.len(), "marker")
        ),
    )
    .with_primary(rest.marker_row_span, "the rest capture's markers");
    for (name, spans) in absent.iter().take(LABELLED) {
        if let Some(&span) = spans.first() {
            d = d.with_secondary(span, format!("`{name}` is used here"));
        }
    }
    Some(
        d.with_note(format!(
            "`--rest-trc` gives the rest pose, `--trc` (`{motion}`, which has them) the motion: both need every marker"
        ))
        .with_help(format!(
            "use a static trial of the same marker protocol, or drop `--rest-trc` to take the rest pose from `{motion}` (`--frame N`)"
        )),
    )
}

/// Which keys of an animated output must come in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyKind {
    /// glTF's key times: seconds as float32 (E0803).
    GltfKeyTimes,
    /// USD's time codes: `1 + (t - t0) * fps` at 6 decimals (E0810).
    UsdTimeCodes,
}

/// E0803 or E0810: the keys of the animated output do not increase at
/// `problem.at` (`header` is the motion's capture).
pub fn times_not_increasing(
    header: &crate::capture::TrcHeader,
    problem: &emit::animation::NotIncreasing,
    kind: KeyKind,
) -> Diagnostic {
    let (code, keys, label, same) = match kind {
        KeyKind::GltfKeyTimes => (
            &codes::KEY_TIMES_NOT_INCREASING,
            "glTF key times",
            "glTF keys each frame at its `Time`, not at this rate",
            "the same float32 time",
        ),
        KeyKind::UsdTimeCodes => (
            &codes::TIME_CODES_NOT_INCREASING,
            "USD time codes",
            "USD keys each frame at a time code from its `Time`, not from this rate",
            "the same time code at 6 decimals",
        ),
    };
    let (a, ta) = problem.before;
    let (b, tb) = problem.at;
    let note = if problem.in_capture {
        format!(
            "frame {b} is at {tb} s from the first animated frame, frame {a} before it at {ta} s"
        )
    } else {
        format!(
            "frame {a} at {ta} s and frame {b} at {tb} s from the first animated frame are {same}"
        )
    };
    Diagnostic::new(
        code,
        format!(
            "the times of the capture `{}` do not increase at frame {b}, but {keys} must",
            header.file_name
        ),
    )
    .with_primary(header.data_rate_span, label)
    .with_note(note)
    .with_help(format!(
        "correct the capture's time column, or animate a range without frame {b} (`--animate A..B`)"
    ))
}
