//! `skelc build --emit svg`: the picture's options, the capture's markers
//! of the drawn frames (one more streaming pass, which stops after the
//! last frame it needs), the strip's poses, and `picture_facing_unknown`.

use std::path::Path;

use clap::{Args, ValueEnum};
use glam::DVec3;
use miette::miette;

use super::build::SceneUnit;
use crate::capture::Frame;
use crate::diagnostics::{codes, Diagnostic};
use crate::emit::animation::{Angles, FrameOut, MotionSink};
use crate::emit::svg::{self, NoFacing, Picture, Pose, View};
use crate::eval::{self, PosedSkeleton, SceneSpace};
use crate::resolve::ir;
use crate::source::SourceMap;

/// The most poses a strip draws.
pub const MAX_STRIP_POSES: usize = 60;
/// The poses of a strip without `--every`, at most.
pub const DEFAULT_STRIP_POSES: usize = 10;

/// The options of `--emit svg`.
#[derive(Debug, Clone, Default, Args)]
pub struct PictureArgs {
    /// The views of `--emit svg`, in order [default: front,side].
    #[arg(long, value_enum, value_delimiter = ',', value_name = "VIEW,...")]
    pub views: Option<Vec<ViewArg>>,
    /// Write the joints' names in the picture of `--emit svg`.
    #[arg(long)]
    pub labels: bool,
    /// With `--animate --emit svg`: a pose of the strip every N frames [default: at most 10 poses].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub every: Option<u64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ViewArg {
    Front,
    Side,
    Top,
}

/// Where the markers come from: the capture as `build` read it.
#[derive(Debug, Clone, Copy)]
pub struct Capture<'a> {
    pub path: &'a Path,
    pub unit: Option<SceneUnit>,
    pub keep_zeros: bool,
    /// The subject built (`--subject`).
    pub subject: Option<&'a str>,
}

impl PictureArgs {
    /// Refuses the picture's options without a picture (`svg`), and
    /// `--every` without an animation.
    pub fn check(&self, svg: bool, animated: bool) -> miette::Result<()> {
        let given = [
            ("--views", self.views.is_some()),
            ("--labels", self.labels),
            ("--every", self.every.is_some()),
        ];
        if let (false, Some((flag, _))) = (svg, given.iter().find(|(_, on)| *on)) {
            return Err(miette!(
                help = "add `--emit svg`, or leave the option out",
                "`{flag}` is an option of the picture, `--emit svg`"
            ));
        }
        if self.every.is_some() && !animated {
            return Err(miette!(
                help = "add `--animate A..B` for a strip of poses, or leave `--every` out for the picture of one pose",
                "`--every` chooses the poses of an animated picture, so it needs `--animate`"
            ));
        }
        Ok(())
    }

    fn views(&self) -> Vec<View> {
        let mut views: Vec<View> = Vec::new();
        let asked = self
            .views
            .clone()
            .unwrap_or_else(|| vec![ViewArg::Front, ViewArg::Side]);
        for view in asked {
            let view = match view {
                ViewArg::Front => View::Front,
                ViewArg::Side => View::Side,
                ViewArg::Top => View::Top,
            };
            // `--views front,front` draws it once.
            if !views.contains(&view) {
                views.push(view);
            }
        }
        views
    }
}

/// The picture of the built pose, and `picture_facing_unknown` when the
/// pose cannot tell which way the character faces.
pub fn still(
    args: &PictureArgs,
    skeleton: &ir::Skeleton,
    posed: &PosedSkeleton,
    capture: Capture,
) -> miette::Result<(String, Vec<Diagnostic>)> {
    let (axes, facing) = svg::axes(posed);
    let wanted = match posed.pose {
        eval::Pose::Frame { number, .. } => Wanted::Frames(vec![number]),
        eval::Pose::Mean { first, last, .. } => Wanted::Mean { first, last },
    };
    let markers = markers(capture, posed.space, &wanted)?
        .pop()
        .unwrap_or_default();
    let label = match posed.pose {
        eval::Pose::Frame { number, .. } => format!("frame {number}"),
        eval::Pose::Mean { first, last, .. } => format!("the mean of frames {first}..{last}"),
    };
    let picture = Picture {
        posed,
        caption: posed.pose.describe(),
        poses: vec![Pose {
            label,
            joints: posed.joints.iter().map(|j| j.position).collect(),
            markers,
        }],
        axes,
        views: args.views(),
        labels: args.labels,
        strip: false,
    };
    let text = svg::svg(&picture).map_err(|reason| miette!("cannot write the output: {reason}"))?;
    Ok((text, facing_warning(skeleton, posed, facing)))
}

/// The strip of an animated build: the poses a [`StripSink`] kept
/// (`frames`, one every `every` frames), drawn in the rest pose's views.
pub fn strip(
    args: &PictureArgs,
    skeleton: &ir::Skeleton,
    posed: &PosedSkeleton,
    (frames, every): (Vec<StripPose>, u64),
    capture: Capture,
) -> miette::Result<(String, Vec<Diagnostic>)> {
    let (axes, facing) = svg::axes(posed);
    let numbers: Vec<i64> = frames.iter().map(|(n, _)| *n).collect();
    let mut markers = markers(capture, posed.space, &Wanted::Frames(numbers.clone()))?;
    markers.resize(frames.len(), Vec::new());
    let poses = frames
        .into_iter()
        .zip(markers)
        .map(|((number, joints), markers)| Pose {
            label: format!("frame {number}"),
            joints,
            markers,
        })
        .collect::<Vec<_>>();
    let caption = match (numbers.first(), numbers.last()) {
        (Some(first), Some(last)) => format!(
            "frames {first} to {last}, every {} ({}), rest pose {}",
            crate::diagnostics::words::count(every, "frame"),
            crate::diagnostics::words::count(poses.len() as u64, "pose"),
            posed.pose.describe()
        ),
        _ => posed.pose.describe(),
    };
    let picture = Picture {
        posed,
        caption,
        poses,
        axes,
        views: args.views(),
        labels: args.labels,
        strip: true,
    };
    let text = svg::svg(&picture).map_err(|reason| miette!("cannot write the output: {reason}"))?;
    Ok((text, facing_warning(skeleton, posed, facing)))
}

/// A pose of the strip: its Frame# and the animated skeleton's joints.
pub type StripPose = (i64, Vec<DVec3>);

/// The strip's frames, taken from the streamed motion: every `every`-th
/// frame from the first (by default, the frames spread over at most
/// [`DEFAULT_STRIP_POSES`]), each with the animated skeleton's joint
/// positions `F_j(t)`.
///
/// With `--every N` only the drawn frames are kept. Without it the step
/// depends on the number of frames, known only at the end: each frame's
/// positions are spilled to a temporary file (fixed-size records) and
/// the drawn ones read back, so memory does not grow with the frames.
pub struct StripSink {
    every: Option<u64>,
    joints: usize,
    /// The frames received.
    count: u64,
    /// With `every`: the drawn frames so far (at most [`MAX_STRIP_POSES`]).
    kept: Vec<StripPose>,
    /// Without `every`: every frame's Frame# and positions.
    spill: Option<std::io::BufWriter<std::fs::File>>,
}

impl StripSink {
    /// A sink for a skeleton of `joints` joints and `--every`.
    pub fn new(joints: usize, every: Option<u64>) -> miette::Result<StripSink> {
        let spill = match every {
            Some(_) => None,
            None => Some(std::io::BufWriter::new(tempfile::tempfile().map_err(
                |e| {
                    miette!(
                        help = "check that the temporary folder (TMPDIR) can be written to",
                        "cannot create a temporary file for the picture: {}",
                        super::inputs::plain_io_error(&e)
                    )
                },
            )?)),
        };
        Ok(StripSink {
            every,
            joints,
            count: 0,
            kept: Vec::new(),
            spill,
        })
    }

    /// The bytes of one spilled frame.
    fn record(&self) -> u64 {
        8 + 24 * self.joints as u64
    }

    /// The drawn frames and the step; refuses a strip of more than
    /// [`MAX_STRIP_POSES`] poses.
    pub fn into_poses(self) -> miette::Result<(Vec<StripPose>, u64)> {
        use std::io::{Read, Seek, SeekFrom};
        let count = self.count;
        if count == 0 {
            return Ok((Vec::new(), 1));
        }
        let every = self
            .every
            .unwrap_or_else(|| count.div_ceil(DEFAULT_STRIP_POSES as u64).max(1));
        let poses = count.div_ceil(every) as usize;
        if poses > MAX_STRIP_POSES {
            let enough = count.div_ceil(MAX_STRIP_POSES as u64);
            return Err(miette!(
                help = format!(
                    "pass `--every {enough}` or more, or a shorter `--animate A..B`"
                ),
                "a strip of every {every} of {count} frames would draw {poses} poses, and a picture holds at most {MAX_STRIP_POSES}"
            ));
        }
        let record = self.record();
        let Some(spill) = self.spill else {
            return Ok((self.kept, every));
        };
        let unreadable = |e: std::io::Error| {
            miette!(
                "cannot read back the picture's temporary file: {}",
                super::inputs::plain_io_error(&e)
            )
        };
        let mut file = spill.into_inner().map_err(|e| unreadable(e.into_error()))?;
        let mut bytes = vec![0u8; record as usize];
        let mut frames = Vec::with_capacity(poses);
        for t in (0..count).step_by(every as usize) {
            file.seek(SeekFrom::Start(t * record))
                .and_then(|_| file.read_exact(&mut bytes))
                .map_err(unreadable)?;
            let number = |i: usize| -> [u8; 8] { bytes[i..i + 8].try_into().unwrap_or_default() };
            let value = |i: usize| f64::from_le_bytes(number(i));
            let joints = (0..self.joints)
                .map(|j| {
                    let at = 8 + 24 * j;
                    DVec3::new(value(at), value(at + 8), value(at + 16))
                })
                .collect();
            frames.push((i64::from_le_bytes(number(0)), joints));
        }
        Ok((frames, every))
    }
}

impl MotionSink for StripSink {
    fn angles(&self) -> Angles {
        Angles::default()
    }

    fn frame(&mut self, frame: &FrameOut) -> Result<(), String> {
        use std::io::Write;
        let t = self.count;
        let joints = self.joints;
        self.count += 1;
        match (&mut self.spill, self.every) {
            (Some(spill), _) => {
                let mut write = || -> std::io::Result<()> {
                    spill.write_all(&frame.number.to_le_bytes())?;
                    let positions = frame.positions.iter().copied();
                    for p in positions.chain(std::iter::repeat(DVec3::ZERO)).take(joints) {
                        for v in [p.x, p.y, p.z] {
                            spill.write_all(&v.to_le_bytes())?;
                        }
                    }
                    Ok(())
                };
                write().map_err(crate::emit::animation::io_reason)
            }
            (None, Some(every)) => {
                if t % every == 0 && self.kept.len() < MAX_STRIP_POSES {
                    self.kept.push((frame.number, frame.positions.clone()));
                }
                Ok(())
            }
            (None, None) => Ok(()),
        }
    }

    fn finish(&mut self) -> Result<(), String> {
        use std::io::Write;
        match &mut self.spill {
            Some(spill) => spill.flush().map_err(crate::emit::animation::io_reason),
            None => Ok(()),
        }
    }
}

/// Which frames' markers to draw.
enum Wanted {
    /// These Frame#s, in this order.
    Frames(Vec<i64>),
    /// Each marker's mean over frames A..B (where it is present).
    Mean { first: i64, last: i64 },
}

/// The capture's markers present in each wanted frame (one list per
/// frame, in `Wanted::Frames` order; one list for a mean), in scene units
/// and axes. The capture was read by the build already, so its problems
/// were reported there: a row that does not read is skipped here.
fn markers(
    capture: Capture,
    space: SceneSpace,
    wanted: &Wanted,
) -> miette::Result<Vec<Vec<(String, DVec3)>>> {
    let file = super::inputs::open_capture(capture.path)?;
    // The build's own source map holds what it reports; this pass reports
    // nothing.
    let mut scratch = SourceMap::default();
    let name = capture.path.display().to_string();
    let Ok((reader, _)) = super::inputs::read_capture_header(
        &name,
        file,
        &mut scratch,
        capture.unit,
        capture.subject,
    ) else {
        return Ok(Vec::new());
    };
    let mut reader = reader.keep_zeros(capture.keep_zeros);
    let names: Vec<String> = reader
        .header()
        .markers
        .iter()
        .map(|m| m.name.clone())
        .collect();
    let present = |frame: &Frame| -> Vec<(String, DVec3)> {
        names
            .iter()
            .zip(&frame.positions)
            .filter_map(|(n, p)| Some((n.clone(), space.to_scene((*p)?))))
            .filter(|(_, p)| p.is_finite())
            .collect()
    };
    let mut frame = Frame::default();
    match wanted {
        Wanted::Frames(numbers) => {
            let mut found: Vec<Option<Vec<(String, DVec3)>>> = vec![None; numbers.len()];
            let mut missing = numbers.len();
            while missing > 0 {
                match reader.next_frame(&mut frame, &mut scratch) {
                    Ok(true) => {}
                    Ok(false) => break,
                    Err(_) => continue,
                }
                for (slot, number) in found.iter_mut().zip(numbers) {
                    if slot.is_none() && *number == frame.number {
                        *slot = Some(present(&frame));
                        missing -= 1;
                    }
                }
            }
            Ok(found.into_iter().map(Option::unwrap_or_default).collect())
        }
        Wanted::Mean { first, last } => {
            let mut sums = vec![(DVec3::ZERO, 0u64); names.len()];
            loop {
                match reader.next_frame(&mut frame, &mut scratch) {
                    Ok(true) => {}
                    Ok(false) => break,
                    Err(_) => continue,
                }
                if !(*first..=*last).contains(&frame.number) {
                    continue;
                }
                for (sum, p) in sums.iter_mut().zip(&frame.positions) {
                    if let Some(p) = p {
                        sum.0 += *p;
                        sum.1 += 1;
                    }
                }
            }
            let mean = names
                .iter()
                .zip(sums)
                .filter(|(_, (_, n))| *n > 0)
                .map(|(name, (sum, n))| (name.clone(), space.to_scene(sum / n as f64)))
                .filter(|(_, p)| p.is_finite())
                .collect();
            Ok(vec![mean])
        }
    }
}

/// `picture_facing_unknown` (W0805), unless the skeleton allows it.
fn facing_warning(
    skeleton: &ir::Skeleton,
    posed: &PosedSkeleton,
    facing: Option<NoFacing>,
) -> Vec<Diagnostic> {
    let Some(why) = facing else {
        return Vec::new();
    };
    let front = match posed.space.maya_up {
        eval::MayaUp::Y => "+Z",
        eval::MayaUp::Z => "-Y",
    };
    let name = &posed.name;
    let d = match why {
        NoFacing::NoPairs => Diagnostic::new(
            &codes::PICTURE_FACING_UNKNOWN,
            format!(
                "the picture of `{name}` cannot tell which way it faces: no joint with a side has its mirror partner"
            ),
        )
        .with_primary(skeleton.name_span, "no pair of left and right joints in this skeleton")
        .with_help(
            "name mirror joints by a side convention (`left_knee` and `right_knee`, `knee_l` and `knee_r`, `LeftKnee` and `RightKnee`), or `allow picture_facing_unknown`",
        ),
        NoFacing::NoLevelDirection => Diagnostic::new(
            &codes::PICTURE_FACING_UNKNOWN,
            format!(
                "the picture of `{name}` cannot tell which way it faces in {}: its left and right joints are not side by side",
                posed.pose.describe()
            ),
        )
        .with_primary(skeleton.name_span, "its mirror joints give no level left-right direction")
        .with_note("each left joint is straight above or below its right partner, or the pairs point opposite ways")
        .with_help("draw another pose (`--frame N`), or `allow picture_facing_unknown`"),
    };
    let d = d.with_note(format!(
        "the views use the scene's axes instead: +X is the character's left and {front} its front"
    ));
    if eval::allowed_by(skeleton, &d) {
        Vec::new()
    } else {
        vec![d]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(number: i64) -> FrameOut {
        let x = number as f64;
        FrameOut {
            number,
            time: x / 100.0,
            positions: vec![
                DVec3::new(x, -x, 0.1 * x),
                DVec3::new(1.0 / (x + 1.0), 2.0, 3.0),
            ],
            orientations: Vec::new(),
            maya: Vec::new(),
            bvh: Vec::new(),
        }
    }

    fn strip(every: Option<u64>, frames: i64) -> miette::Result<(Vec<StripPose>, u64)> {
        let mut sink = StripSink::new(2, every)?;
        for number in 10..10 + frames {
            sink.frame(&frame(number)).map_err(|r| miette!("{r}"))?;
        }
        sink.finish().map_err(|r| miette!("{r}"))?;
        sink.into_poses()
    }

    /// The spilled frames read back exactly (without `--every`), and the
    /// kept ones (with it), at the same step from the first frame.
    #[test]
    fn a_strip_keeps_every_nth_frame_exactly() {
        let (spilled, every) = strip(None, 25).expect("a strip");
        assert_eq!(every, 3);
        let numbers: Vec<i64> = spilled.iter().map(|(n, _)| *n).collect();
        assert_eq!(numbers, vec![10, 13, 16, 19, 22, 25, 28, 31, 34]);
        for (number, joints) in &spilled {
            assert_eq!(joints, &frame(*number).positions);
        }
        let (kept, every) = strip(Some(3), 25).expect("a strip");
        assert_eq!(every, 3);
        assert_eq!(kept, spilled);
        assert_eq!(strip(None, 0).expect("empty"), (Vec::new(), 1));
    }

    #[test]
    fn a_strip_of_more_than_sixty_poses_is_refused_with_the_step_that_fits() {
        let error = strip(Some(1), 61).expect_err("too many");
        assert!(error.to_string().contains("would draw 61 poses"), "{error}");
        assert!(strip(Some(1), 60).is_ok());
    }
}
