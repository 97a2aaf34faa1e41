//! `--emit json`: the posed tree for pipelines and tests.
//!
//! ```json
//! {"skeleton": "human", "frame": 30, "unit": "cm", "up": "y",
//!  "joints": [{"name": "root", "parent": null, "position": [x, y, z]}, ...]}
//! ```
//!
//! Joints in depth-first order, the root first. `frame` is the Frame# of
//! the pose, or `{"mean": [A, B]}` for `--mean A..B`. `unit` is Maya's
//! scene unit and `up` Maya's up axis. Positions are rounded exactly as
//! the MEL prints them, so both describe the same skeleton to the bit.

use serde::Serialize;

use super::mel::coordinate;
use super::names;
use crate::eval::{Pose, PosedSkeleton};

#[derive(Serialize)]
struct Document<'a> {
    skeleton: &'a str,
    frame: FrameField,
    unit: &'static str,
    up: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    placement: Option<PlacementField>,
    /// The parameter values used (absent for a skeleton without any).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    params: Vec<ParamEntry>,
    joints: Vec<JointEntry>,
}

/// A parameter's value: `{"name": "LeftLegLength", "type": "Length",
/// "value": 940.0, "unit": "mm", "source": "default"}` (no unit for a
/// Number).
#[derive(Serialize)]
struct ParamEntry {
    name: String,
    #[serde(rename = "type")]
    ty: &'static str,
    value: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
    source: String,
}

fn param_entries(posed: &PosedSkeleton) -> Vec<ParamEntry> {
    posed
        .params_used()
        .map(|p| ParamEntry {
            name: p.name.clone(),
            ty: p.ty.keyword(),
            value: p.value,
            unit: (p.ty == crate::resolve::ir::ParamType::Length).then_some("mm"),
            source: p.source_text(),
        })
        .collect()
}

/// `placement`, with `--place` or `--face`: the turn about Maya's up axis
/// (degrees) and then the move (scene units) applied to every position.
#[derive(Serialize)]
pub(crate) struct PlacementField {
    turn: f64,
    offset: [f64; 3],
}

impl PlacementField {
    pub(crate) fn of(posed: &PosedSkeleton) -> Option<PlacementField> {
        let p = posed.space.placement;
        (!p.is_identity()).then(|| PlacementField {
            turn: p.turn_degrees,
            offset: p.offset.to_array(),
        })
    }
}

#[derive(Serialize)]
#[serde(untagged)]
enum FrameField {
    Number(i64),
    Mean { mean: [i64; 2] },
}

#[derive(Serialize)]
struct JointEntry {
    name: String,
    parent: Option<String>,
    position: [f64; 3],
}

/// The JSON document for `posed`, joint names with `prefix`. `Err` as for
/// [`super::mel::mel`].
pub fn json(posed: &PosedSkeleton, prefix: &str) -> Result<String, String> {
    let names = names::joint_names(posed, prefix)?;
    let mut joints = Vec::with_capacity(posed.joints.len());
    for (joint, name) in posed.joints.iter().zip(&names) {
        let p = joint.position;
        // Read back from the MEL's text, so that both give the same numbers.
        let mut position = [0.0; 3];
        for (out, v) in position.iter_mut().zip([p.x, p.y, p.z]) {
            *out = coordinate(v)
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("the position of joint `{name}` is not finite"))?;
        }
        joints.push(JointEntry {
            name: name.clone(),
            parent: joint.parent.and_then(|p| names.get(p).cloned()),
            position,
        });
    }
    let document = Document {
        skeleton: &posed.name,
        frame: match posed.pose {
            Pose::Frame { number, .. } => FrameField::Number(number),
            Pose::Mean { first, last, .. } => FrameField::Mean {
                mean: [first, last],
            },
        },
        unit: posed.space.scene_unit.suffix(),
        up: posed.space.maya_up.letter(),
        placement: PlacementField::of(posed),
        params: param_entries(posed),
        joints,
    };
    let mut text = serde_json::to_string_pretty(&document).map_err(|e| e.to_string())?;
    text.push('\n');
    Ok(text)
}

/// The animated document (`--animate --emit json`):
///
/// ```json
/// {"skeleton": "human", "unit": "cm", "up": "y", "rate": 100.0, "fps": 24,
///  "rest": 30,
///  "joints": [{"name": "root", "parent": null, "position": [x, y, z],
///              "axes": [[xx, xy, xz], [yx, yy, yz], [zx, zy, zz]],
///              "joint_orient": [a, b, c], "offset": [x, y, z]}, ...],
///  "frames": [{"frame": 1, "time": 0.0,
///              "positions": [[x, y, z], ...],
///              "orientations": [[qx, qy, qz, qw], ...],
///              "rotations": [[rx, ry, rz], ...]}, ...]}
/// ```
///
/// `rest` is the rest Frame# or `{"mean": [A, B]}`; `position` the rest
/// position, `axes` the rest frame's X, Y, Z axes; per frame, `positions`
/// are `F_j(t)`, `orientations` the world quaternions (w last) and
/// `rotations` Maya's rotate values in degrees. Numbers are written in
/// full (shortest round-trip form).
///
/// Streamed: the document up to its frames is written when the writer is
/// made, each frame as it comes, and the closing brackets at
/// [`MotionSink::finish`].
pub struct JsonWriter<W: std::io::Write> {
    out: W,
    frames: u64,
    text: String,
}

impl<W: std::io::Write> JsonWriter<W> {
    /// Writes the document up to its frames to `out`. `Err` as for
    /// [`json`], or when a number of the rest frames is not finite.
    pub fn new(
        posed: &PosedSkeleton,
        prefix: &str,
        animation: &super::animation::Animation,
        mut out: W,
    ) -> Result<JsonWriter<W>, String> {
        let head = animation_head(posed, prefix, animation)?;
        out.write_all(head.as_bytes())
            .map_err(super::animation::io_reason)?;
        Ok(JsonWriter {
            out,
            frames: 0,
            text: String::new(),
        })
    }
}

impl<W: std::io::Write> super::animation::MotionSink for JsonWriter<W> {
    fn angles(&self) -> super::animation::Angles {
        super::animation::Angles {
            maya: true,
            bvh: false,
        }
    }

    fn frame(&mut self, frame: &super::animation::FrameOut) -> Result<(), String> {
        let v3 = |v: &glam::DVec3| [v.x, v.y, v.z];
        let entry = AnimatedFrame {
            frame: frame.number,
            time: frame.time,
            positions: frame.positions.iter().map(v3).collect(),
            orientations: frame
                .orientations
                .iter()
                .map(|q| [q.x, q.y, q.z, q.w])
                .collect(),
            rotations: frame.maya.clone(),
        };
        let frame_finite = entry
            .positions
            .iter()
            .flatten()
            .chain(entry.orientations.iter().flatten())
            .chain(entry.rotations.iter().flatten())
            .all(|v| v.is_finite())
            && entry.time.is_finite();
        if !frame_finite {
            return Err(format!("a number of frame {} is not finite", entry.frame));
        }
        self.text.clear();
        if self.frames > 0 {
            self.text.push(',');
        }
        self.frames += 1;
        // Writing into a String cannot fail but for a bug in serde_json.
        let json = serde_json::to_string(&entry).map_err(|e| e.to_string())?;
        self.text.push_str(&json);
        self.out
            .write_all(self.text.as_bytes())
            .map_err(super::animation::io_reason)
    }

    fn finish(&mut self) -> Result<(), String> {
        self.out
            .write_all(b"]}\n")
            .and_then(|()| self.out.flush())
            .map_err(super::animation::io_reason)
    }
}

/// The animated document up to the `[` of its frames.
fn animation_head(
    posed: &PosedSkeleton,
    prefix: &str,
    animation: &super::animation::Animation,
) -> Result<String, String> {
    let names = names::joint_names(posed, prefix)?;
    let rest = animation.rest;
    let v3 = |v: glam::DVec3| [v.x, v.y, v.z];
    let mut joints = Vec::with_capacity(names.len());
    for (j, name) in names.iter().enumerate() {
        let r = rest.frames[j];
        joints.push(AnimatedJoint {
            name: name.clone(),
            parent: animation.rig.parents[j].and_then(|p| names.get(p).cloned()),
            position: v3(rest.positions[j]),
            axes: [v3(r.x_axis), v3(r.y_axis), v3(r.z_axis)],
            joint_orient: animation.joint_orient_degrees(j),
            offset: v3(rest.offsets[j]),
        });
    }
    let document = AnimatedDocument {
        skeleton: &posed.name,
        unit: posed.space.scene_unit.suffix(),
        up: posed.space.maya_up.letter(),
        placement: PlacementField::of(posed),
        rate: animation.rate,
        fps: animation.fps,
        rest: match (posed.pose, animation.rest_capture) {
            (Pose::Frame { number, .. }, None) => RestField::Frame(FrameField::Number(number)),
            (Pose::Mean { first, last, .. }, None) => RestField::Frame(FrameField::Mean {
                mean: [first, last],
            }),
            (Pose::Frame { number, .. }, Some(trc)) => RestField::FrameOf {
                frame: number,
                trc: trc.to_string(),
            },
            (Pose::Mean { first, last, .. }, Some(trc)) => RestField::MeanOf {
                mean: [first, last],
                trc: trc.to_string(),
            },
        },
        params: param_entries(posed),
        joints,
        frames: Vec::new(),
    };
    let finite = |values: &mut dyn Iterator<Item = f64>| {
        let mut all = true;
        for v in values {
            all &= v.is_finite();
        }
        all
    };
    let joints_finite = document.joints.iter().all(|j| {
        finite(
            &mut j
                .position
                .iter()
                .chain(j.axes.iter().flatten())
                .chain(&j.joint_orient)
                .chain(&j.offset)
                .copied(),
        )
    });
    if !(joints_finite && document.rate.is_finite()) {
        return Err("a number of the animation is not finite".to_string());
    }
    // The document without its frames ends in `"frames":[]}`; the frames
    // are written into the text one by one, never all held as values.
    let head = serde_json::to_string(&document).map_err(|e| e.to_string())?;
    let mut text = head
        .strip_suffix("[]}")
        .ok_or("the JSON document does not end with its frames")?
        .to_string();
    text.push('[');
    Ok(text)
}

#[derive(Serialize)]
struct AnimatedDocument<'a> {
    skeleton: &'a str,
    unit: &'static str,
    up: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    placement: Option<PlacementField>,
    rate: f64,
    fps: u32,
    rest: RestField,
    /// The parameter values used (absent for a skeleton without any).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    params: Vec<ParamEntry>,
    joints: Vec<AnimatedJoint>,
    frames: Vec<AnimatedFrame>,
}

/// `rest`: the rest Frame# or `{"mean": [A, B]}`, and with `--rest-trc`
/// `{"frame": N, "trc": NAME}` or `{"mean": [A, B], "trc": NAME}`.
#[derive(Serialize)]
#[serde(untagged)]
enum RestField {
    Frame(FrameField),
    FrameOf { frame: i64, trc: String },
    MeanOf { mean: [i64; 2], trc: String },
}

#[derive(Serialize)]
struct AnimatedJoint {
    name: String,
    parent: Option<String>,
    position: [f64; 3],
    axes: [[f64; 3]; 3],
    joint_orient: [f64; 3],
    offset: [f64; 3],
}

#[derive(Serialize)]
struct AnimatedFrame {
    frame: i64,
    time: f64,
    positions: Vec<[f64; 3]>,
    orientations: Vec<[f64; 4]>,
    rotations: Vec<[f64; 3]>,
}
