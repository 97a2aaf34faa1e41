//! `--emit usda`: the skeleton and its motion as OpenUSD's text format,
//! in the `UsdSkel` schema that Maya (mayaUSD), Houdini (Solaris),
//! Omniverse and studio pipelines read.
//!
//! The layer's metadata: `defaultPrim` (the `SkelRoot`), `upAxis` (Maya's
//! up), `metersPerUnit` (the scene unit), and with a motion
//! `timeCodesPerSecond` and `framesPerSecond` (`--fps`), `startTimeCode`
//! 1 and `endTimeCode` (the last key); the provenance in `doc` and in
//! `customLayerData` (`skelc`: generator, skeleton, files, pose, units,
//! axes, prefix). Then one `SkelRoot`, named after the skeleton (with the
//! prefix), holding a `Skeleton` whose `joints` are the joints' paths
//! (parents before children), `bindTransforms` the rest world matrices
//! `[R_j | P⁰_j]` and `restTransforms` the local ones `[JO_j | O_j]` (the
//! root: `[R_root | P⁰_root]`), the rest frames of the MEL's jointOrient
//! and of the glTF nodes, and `jointNames` skelc's names of the joints. A
//! joint name that is not a USD identifier (a `--prefix` with a Maya
//! namespace, `chr:root`) is written as one in the paths (`chr_root`) and
//! its own name kept in the skeleton's `customData` (`skelcJointNames`).
//!
//! With a motion, a `SkelAnimation` child bound by `skel:animationSource`:
//! per key, at the MEL's key time `1 + (t - t0) * fps`, `rotations` holds
//! each joint's rotation relative to its parent, `W_parent(t)^T W_j(t)`
//! (quatf, each joint's keys in one hemisphere), `translations` the
//! root's position `F_root(t)` and every other joint's constant offset
//! `O_j`; `scales` are 1.
//!
//! USD's matrices act on row vectors: a rotation `R` (columns X, Y, Z)
//! with a translation `t` is written as the rows X, Y, Z and t.
//!
//! Streamed: the rotations are written to the output as the frames come,
//! the translations to a spill (a temporary file beside the output) that
//! is copied after them at the end; `endTimeCode`, which comes before
//! every sample, is written as room of spaces, filled in at the end.

use std::fmt::Write as _;
use std::io::{Read, Seek, SeekFrom, Write};

use glam::{DMat3, DQuat, DVec3};

use super::animation::{
    io_reason, push_trimmed, time, Angles, Animation, FrameOut, MotionSink, NotIncreasing,
};
use super::bvh::Rewritable;
use super::names::{self, usd_identifier, usd_string};
use crate::eval::{MayaUp, PosedSkeleton};

/// Decimals of a rotation's components (and of the rest matrices'
/// axes), and of a position.
const ROTATION_DECIMALS: usize = 9;
const POSITION_DECIMALS: usize = 6;

/// The name of the `Skeleton` prim inside the `SkelRoot`, and of the
/// `SkelAnimation` inside it.
const SKELETON_PRIM: &str = "Skeleton";
const ANIMATION_PRIM: &str = "Animation";

/// Bytes kept for `endTimeCode`'s value: the longest shortest form of a
/// double in exponent notation (`-1.2345678901234567e-308`).
const END_ROOM: usize = 24;

/// The static layer (`--emit usda` without `--animate`): the skeleton at
/// rest. `Err` (a plain reason) when a name cannot be written or a number
/// is not finite.
pub fn usda(posed: &PosedSkeleton, prefix: &str, animation: &Animation) -> Result<String, String> {
    let layer = Layer::new(posed, prefix, animation, false)?;
    let mut text = layer.head;
    text.push_str(&layer.tail);
    Ok(text)
}

/// The parts of a layer around its time samples.
struct Layer {
    /// Up to the first rotation sample (for a static layer, up to the end
    /// of the skeleton).
    head: String,
    /// Where the room of `endTimeCode` starts in `head`.
    end_room: Option<usize>,
    /// Between the rotations' samples and the translations'.
    middle: String,
    /// After the translations' samples: the closing of the prims.
    tail: String,
}

impl Layer {
    /// The layer of `posed` with the rest frames of `animation`, with the
    /// opening of its motion when `motion`.
    fn new(
        posed: &PosedSkeleton,
        prefix: &str,
        animation: &Animation,
        motion: bool,
    ) -> Result<Layer, String> {
        let names = names::joint_names(posed, prefix)?;
        let parents = &animation.rig.parents;
        if parents.len() != names.len() || animation.rest.frames.len() != names.len() {
            return Err("the rest frames do not match the joints".to_string());
        }
        let paths = joint_paths(&names, parents);
        let root_name = usd_identifier(&format!("{prefix}{}", posed.name));
        let mut out = String::from("#usda 1.0\n");
        let end_room = metadata(&mut out, posed, prefix, animation, &root_name, motion);
        let _ = writeln!(out, "def SkelRoot {}\n{{", usd_string(&root_name, false));
        skeleton(&mut out, animation, &names, &paths)?;
        if !motion {
            return Ok(Layer {
                head: out,
                end_room,
                middle: String::new(),
                tail: "    }\n}\n".to_string(),
            });
        }
        let _ = writeln!(
            out,
            "        rel skel:animationSource = </{root_name}/{SKELETON_PRIM}/{ANIMATION_PRIM}>\n"
        );
        let _ = writeln!(
            out,
            "        def SkelAnimation \"{ANIMATION_PRIM}\"\n        {{"
        );
        token_array(&mut out, "            uniform token[] joints", &paths);
        let ones = vec!["(1, 1, 1)".to_string(); names.len()];
        value_array(&mut out, "            half3[] scales", &ones);
        out.push_str("            quatf[] rotations.timeSamples = {\n");
        Ok(Layer {
            head: out,
            end_room,
            middle: "            }\n            float3[] translations.timeSamples = {\n"
                .to_string(),
            tail: "            }\n        }\n    }\n}\n".to_string(),
        })
    }
}

/// The layer's metadata, `( ... )`; with a `motion`, where the room of
/// `endTimeCode` starts in `out`.
fn metadata(
    out: &mut String,
    posed: &PosedSkeleton,
    prefix: &str,
    animation: &Animation,
    root_name: &str,
    motion: bool,
) -> Option<usize> {
    out.push_str("(\n");
    provenance(out, posed, prefix, animation);
    let _ = writeln!(out, "    defaultPrim = {}", usd_string(root_name, false));
    let _ = writeln!(
        out,
        "    doc = {}",
        usd_string(&doc(posed, animation), true)
    );
    let mut end_room = None;
    if motion {
        out.push_str("    endTimeCode = ");
        end_room = Some(out.len());
        out.push_str(&" ".repeat(END_ROOM));
        out.push('\n');
        let _ = writeln!(out, "    framesPerSecond = {}", animation.fps);
    }
    let metres = posed.space.scene_unit.in_mm() / 1000.0;
    let _ = writeln!(out, "    metersPerUnit = {metres}");
    if motion {
        out.push_str("    startTimeCode = 1\n");
        let _ = writeln!(out, "    timeCodesPerSecond = {}", animation.fps);
    }
    let up = match posed.space.maya_up {
        MayaUp::Y => "Y",
        MayaUp::Z => "Z",
    };
    let _ = writeln!(out, "    upAxis = \"{up}\"\n)\n");
    end_room
}

/// The `Skeleton` prim up to its end: the renamed joints, `joints`,
/// `jointNames`, `bindTransforms` and `restTransforms`.
fn skeleton(
    out: &mut String,
    animation: &Animation,
    names: &[String],
    paths: &[String],
) -> Result<(), String> {
    let _ = writeln!(
        out,
        "    def Skeleton \"{SKELETON_PRIM}\" (\n        prepend apiSchemas = [\"SkelBindingAPI\"]"
    );
    let renamed: Vec<(&str, &String)> = paths
        .iter()
        .zip(names)
        .map(|(path, name)| (path.rsplit('/').next().unwrap_or(path), name))
        .filter(|(own, name)| own != name)
        .collect();
    if !renamed.is_empty() {
        out.push_str("        customData = {\n            dictionary skelcJointNames = {\n");
        for (own, name) in renamed {
            let _ = writeln!(
                out,
                "                string {} = {}",
                usd_string(own, false),
                usd_string(name, false)
            );
        }
        out.push_str("            }\n        }\n");
    }
    out.push_str("    )\n    {\n");
    token_array(out, "        uniform token[] joints", paths);
    // The schema's own names for applications that need one unique name
    // per joint: skelc's, as the MEL names the joints.
    token_array(out, "        uniform token[] jointNames", names);
    let (rig, rest) = (animation.rig, animation.rest);
    let mut bind = Vec::with_capacity(names.len());
    let mut local = Vec::with_capacity(names.len());
    for (j, name) in names.iter().enumerate() {
        let (rotation, translation) = match rig.parents[j] {
            Some(_) => (rest.joint_orient(rig, j), rest.offsets[j]),
            None => (rest.frames[j], rest.positions[j]),
        };
        let (Some(world), Some(own)) = (
            matrix(rest.frames[j], rest.positions[j]),
            matrix(rotation, translation),
        ) else {
            return Err(format!(
                "a number of the rest of joint `{name}` is not finite"
            ));
        };
        bind.push(world);
        local.push(own);
    }
    value_array(out, "        uniform matrix4d[] bindTransforms", &bind);
    value_array(out, "        uniform matrix4d[] restTransforms", &local);
    Ok(())
}

/// Each joint's path in the skeleton (`root/pelvis/left_hip`), its own
/// part a USD identifier made from its name, unique among its siblings.
fn joint_paths(names: &[String], parents: &[Option<usize>]) -> Vec<String> {
    let mut taken = std::collections::HashSet::new();
    let mut paths: Vec<String> = Vec::with_capacity(names.len());
    for (j, name) in names.iter().enumerate() {
        let base = usd_identifier(name);
        let mut own = base.clone();
        let mut n = 1;
        while !taken.insert((parents[j], own.clone())) {
            n += 1;
            own = format!("{base}_{n}");
        }
        let path = match parents[j].and_then(|p| paths.get(p)) {
            Some(parent) => format!("{parent}/{own}"),
            None => own,
        };
        paths.push(path);
    }
    paths
}

/// `customLayerData`: the provenance as values a pipeline can read.
fn provenance(out: &mut String, posed: &PosedSkeleton, prefix: &str, animation: &Animation) {
    let space = &posed.space;
    let mut entries = vec![
        (
            "axes",
            format!(
                "capture up {}, Maya up {}: {}",
                space.capture_up.letter(),
                space.maya_up.letter(),
                space.describe_rotation()
            ),
        ),
        ("capture", posed.capture_file.clone()),
        ("generator", format!("skelc {}", env!("CARGO_PKG_VERSION"))),
        ("pose", posed.pose.explain()),
    ];
    if let Some(placed) = space.describe_placement() {
        entries.insert(3, ("placement", placed));
    }
    if !prefix.is_empty() {
        entries.push(("prefix", prefix.to_string()));
    }
    if let Some(rest) = animation.rest_capture {
        entries.push(("restCapture", rest.to_string()));
    }
    entries.push(("skeleton", posed.name.clone()));
    entries.push(("skeletonFile", posed.skeleton_file.clone()));
    entries.push(("units", space.describe_units()));
    out.push_str("    customLayerData = {\n        dictionary skelc = {\n");
    for (key, value) in entries {
        let _ = writeln!(
            out,
            "            string {key} = {}",
            usd_string(&value, false)
        );
    }
    // The subject parameters the joints were built with, each as the
    // language writes its value and where it came from (a parameter's
    // name is a `.skel` identifier, so it is a valid key).
    if posed.params_used().next().is_some() {
        out.push_str("            dictionary params = {\n");
        for param in posed.params_used() {
            let _ = writeln!(
                out,
                "                string {} = {}",
                param.name,
                usd_string(
                    &format!("{} ({})", param.value_text(), param.source_text()),
                    false
                )
            );
        }
        out.push_str("            }\n");
    }
    out.push_str("        }\n    }\n");
}

/// The layer's `doc`: what the MEL's header comment says.
fn doc(posed: &PosedSkeleton, animation: &Animation) -> String {
    let space = &posed.space;
    let mut lines = vec![
        format!(
            "Generated by skelc {}: do not edit, rebuild with `skelc build`.",
            env!("CARGO_PKG_VERSION")
        ),
        format!("skeleton: {}", posed.name),
        format!("skeleton file: {}", posed.skeleton_file),
        format!("capture: {}", posed.capture_file),
    ];
    if let Some(rest) = animation.rest_capture {
        lines.push(format!("rest pose capture: {rest}"));
    }
    lines.push(format!("pose: {}", posed.pose.explain()));
    for param in posed.params_used() {
        lines.push(format!(
            "param {} = {} ({})",
            param.name,
            param.value_text(),
            param.source_text()
        ));
    }
    lines.push(format!("units: {}", space.describe_units()));
    if let Some(placed) = space.describe_placement() {
        lines.push(format!("placed: {placed}"));
    }
    lines.extend(posed.file_docs.iter().chain(&posed.docs).cloned());
    lines.join("\n")
}

/// `NAME = [` one quoted token a line `]`.
fn token_array(out: &mut String, name: &str, tokens: &[String]) {
    let quoted: Vec<String> = tokens.iter().map(|t| usd_string(t, false)).collect();
    value_array(out, name, &quoted);
}

/// `NAME = [` one value a line `]`, indented below the name.
fn value_array(out: &mut String, name: &str, values: &[String]) {
    let indent: String = name.chars().take_while(|c| *c == ' ').collect();
    let _ = write!(out, "{name} = [");
    for (k, value) in values.iter().enumerate() {
        let comma = if k + 1 < values.len() { "," } else { "" };
        let _ = write!(out, "\n{indent}    {value}{comma}");
    }
    if !values.is_empty() {
        let _ = write!(out, "\n{indent}");
    }
    out.push_str("]\n");
}

/// A rigid transform as USD's `matrix4d` text (rows X, Y, Z, t), or
/// `None` when a number is not finite.
fn matrix(rotation: DMat3, translation: DVec3) -> Option<String> {
    let finite = rotation.is_finite() && translation.is_finite();
    let mut text = String::from("( ");
    for (row, (v, decimals)) in [
        (rotation.x_axis, ROTATION_DECIMALS),
        (rotation.y_axis, ROTATION_DECIMALS),
        (rotation.z_axis, ROTATION_DECIMALS),
        (translation, POSITION_DECIMALS),
    ]
    .into_iter()
    .enumerate()
    {
        text.push('(');
        for c in [v.x, v.y, v.z] {
            push_trimmed(&mut text, c, decimals);
            text.push_str(", ");
        }
        text.push_str(if row == 3 { "1)" } else { "0), " });
    }
    text.push_str(" )");
    finite.then_some(text)
}

/// `--animate --emit usda`, streamed: the layer up to the rotations'
/// samples is written when the writer is made, each frame's rotations to
/// `out` and its translations to `spill` as it comes, and at
/// [`MotionSink::finish`] the translations after the rotations, the end of
/// the layer, and `endTimeCode` into its room.
///
/// A key time that does not come after the one before (as written, at 6
/// decimals) stops the samples: [`UsdWriter::not_increasing`] says where,
/// for the caller's diagnostic.
pub struct UsdWriter<W: Rewritable, S: Read + Write + Seek> {
    out: std::io::BufWriter<W>,
    spill: std::io::BufWriter<S>,
    layer: Layer,
    parents: Vec<Option<usize>>,
    /// Per joint with a parent, the text of its constant translation.
    offsets: Vec<Option<String>>,
    fps: u32,
    previous: Vec<Option<DQuat>>,
    /// The first key's Time, and the last key written: its Frame#, its
    /// seconds from the first, and its time code as read back.
    first_time: Option<f64>,
    last: Option<(i64, f64, f64)>,
    not_increasing: Option<NotIncreasing>,
    line: String,
}

impl<W: Rewritable, S: Read + Write + Seek> UsdWriter<W, S> {
    /// Writes the layer up to the motion to `out`. `Err` as for [`usda`],
    /// or when the head cannot be written.
    pub fn new(
        posed: &PosedSkeleton,
        prefix: &str,
        animation: &Animation,
        out: W,
        spill: S,
    ) -> Result<UsdWriter<W, S>, String> {
        if !animation.animated {
            return Err("a USD motion needs an animation (`--animate`)".to_string());
        }
        let layer = Layer::new(posed, prefix, animation, true)?;
        let mut out = std::io::BufWriter::with_capacity(1 << 16, out);
        out.write_all(layer.head.as_bytes()).map_err(io_reason)?;
        let rest = animation.rest;
        let offsets = animation
            .rig
            .parents
            .iter()
            .zip(&rest.offsets)
            .map(|(parent, offset)| parent.map(|_| vector(*offset)))
            .collect();
        let joints = animation.rig.parents.len();
        Ok(UsdWriter {
            out,
            spill: std::io::BufWriter::with_capacity(1 << 16, spill),
            layer,
            parents: animation.rig.parents.clone(),
            offsets,
            fps: animation.fps,
            previous: vec![None; joints],
            first_time: None,
            last: None,
            not_increasing: None,
            line: String::new(),
        })
    }

    /// The first key that did not come after the one before, if any: the
    /// layer is then not valid.
    pub fn not_increasing(&self) -> Option<NotIncreasing> {
        self.not_increasing
    }

    /// Writes the rest of the layer and fills in `endTimeCode`.
    fn close(&mut self) -> std::io::Result<()> {
        self.out.write_all(self.layer.middle.as_bytes())?;
        self.spill.flush()?;
        let spill = self.spill.get_mut();
        spill.seek(SeekFrom::Start(0))?;
        std::io::copy(spill, &mut self.out)?;
        self.out.write_all(self.layer.tail.as_bytes())?;
        self.out.flush()?;
        if let Some(at) = self.layer.end_room {
            let end = self.last.map_or(1.0, |(_, _, code)| code);
            let mut text = time(end);
            if text.len() > END_ROOM {
                text = format!("{end:e}");
            }
            let out = self.out.get_mut();
            let length = out.seek(SeekFrom::End(0))?;
            out.seek(SeekFrom::Start(at as u64))?;
            out.write_all(text.as_bytes())?;
            out.seek(SeekFrom::Start(length))?;
            out.flush()?;
        }
        Ok(())
    }
}

/// `(x, y, z)` of a position.
fn vector(v: DVec3) -> String {
    let mut text = String::from("(");
    push_vector(&mut text, v);
    text.push(')');
    text
}

fn push_vector(text: &mut String, v: DVec3) {
    push_trimmed(text, v.x, POSITION_DECIMALS);
    text.push_str(", ");
    push_trimmed(text, v.y, POSITION_DECIMALS);
    text.push_str(", ");
    push_trimmed(text, v.z, POSITION_DECIMALS);
}

impl<W: Rewritable, S: Read + Write + Seek> MotionSink for UsdWriter<W, S> {
    fn angles(&self) -> Angles {
        Angles::default()
    }

    fn frame(&mut self, frame: &FrameOut) -> Result<(), String> {
        if self.not_increasing.is_some() {
            return Ok(());
        }
        let first = *self.first_time.get_or_insert(frame.time);
        let seconds = frame.time - first;
        let key = time(1.0 + seconds * f64::from(self.fps));
        // The time code as USD reads it back.
        let code = key.parse::<f64>().unwrap_or(f64::NAN);
        let finite = code.is_finite()
            && frame.positions.iter().all(|p| p.is_finite())
            && frame.orientations.iter().all(|q| q.is_finite());
        if !finite {
            return Err(format!(
                "frame {} holds a number that is not finite",
                frame.number
            ));
        }
        if let Some((number, before, last_code)) = self.last {
            if code <= last_code {
                self.not_increasing = Some(NotIncreasing {
                    before: (number, before),
                    at: (frame.number, seconds),
                    in_capture: seconds <= before,
                });
                return Ok(());
            }
        }
        self.last = Some((frame.number, seconds, code));

        let line = &mut self.line;
        line.clear();
        let _ = write!(line, "                {key}: [");
        let world = |k: usize| frame.orientations.get(k).copied().unwrap_or_default();
        for (j, parent) in self.parents.iter().enumerate() {
            let local = match parent {
                Some(p) => world(*p).conjugate() * world(j),
                None => world(j),
            };
            let q = match self.previous[j] {
                Some(previous) if previous.dot(local) < 0.0 => -local,
                _ => local,
            };
            self.previous[j] = Some(q);
            if j > 0 {
                line.push_str(", ");
            }
            line.push('(');
            for (k, c) in [q.w, q.x, q.y, q.z].into_iter().enumerate() {
                if k > 0 {
                    line.push_str(", ");
                }
                push_trimmed(line, c, ROTATION_DECIMALS);
            }
            line.push(')');
        }
        line.push_str("],\n");
        self.out.write_all(line.as_bytes()).map_err(io_reason)?;

        line.clear();
        let _ = write!(line, "                {key}: [");
        for (j, offset) in self.offsets.iter().enumerate() {
            if j > 0 {
                line.push_str(", ");
            }
            match offset {
                Some(text) => line.push_str(text),
                None => {
                    line.push('(');
                    push_vector(line, frame.positions.get(j).copied().unwrap_or_default());
                    line.push(')');
                }
            }
        }
        line.push_str("],\n");
        self.spill.write_all(line.as_bytes()).map_err(io_reason)
    }

    fn finish(&mut self) -> Result<(), String> {
        self.close().map_err(io_reason)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matrices_are_rows_x_y_z_and_the_translation() {
        let rotation = DMat3::from_cols(DVec3::Y, -DVec3::X, DVec3::Z);
        let text = matrix(rotation, DVec3::new(1.5, -2.0, 0.25)).expect("finite");
        assert_eq!(
            text,
            "( (0, 1, 0, 0), (-1, 0, 0, 0), (0, 0, 1, 0), (1.5, -2, 0.25, 1) )"
        );
        assert_eq!(matrix(rotation, DVec3::NAN), None);
    }

    use crate::animate::rest::Rest;
    use crate::animate::{Rig, Up};
    use crate::eval::{Chosen, Pose, PosedJoint, SceneSpace};
    use crate::syntax::ast::{Axis, Unit};

    /// A two-joint arm along X, standing still.
    fn arm() -> (PosedSkeleton, Rig, Rest) {
        let joint = |name: &str, parent, x| PosedJoint {
            name: name.to_string(),
            parent,
            position: DVec3::new(x, 0.0, 0.0),
            docs: Vec::new(),
            rule: String::new(),
            orient: [None, None],
        };
        let posed = PosedSkeleton {
            name: "arm".to_string(),
            skeleton_file: "arm.skel".to_string(),
            capture_file: "arm.trc".to_string(),
            file_docs: Vec::new(),
            docs: vec!["a \"\"\" doc\u{1b}".to_string()],
            joints: vec![joint("shoulder", None, 0.0), joint("elbow", Some(0), 10.0)],
            pose: Pose::Frame {
                number: 1,
                time: 0.0,
                chosen: Chosen::Requested,
            },
            space: SceneSpace {
                capture_unit: Unit::Cm,
                scene_unit: Unit::Cm,
                capture_up: Axis::Y,
                maya_up: MayaUp::Y,
                placement: Default::default(),
            },
            params: Vec::new(),
            found_up: None,
        };
        let rig = Rig {
            parents: vec![None, Some(0)],
            aims: vec![None, None],
            ups: vec![Up::None, Up::None],
            points: Vec::new(),
        };
        let rest = Rest {
            positions: vec![DVec3::ZERO, DVec3::X * 10.0],
            frames: vec![DMat3::IDENTITY; 2],
            offsets: vec![DVec3::ZERO, DVec3::X * 10.0],
            ups: vec![None, None],
            demoted: Vec::new(),
        };
        (posed, rig, rest)
    }

    /// The layer of the arm keyed at `times` (seconds) at 24 fps, and
    /// where its keys stopped increasing.
    fn keyed(times: &[f64]) -> (String, Option<NotIncreasing>) {
        let (posed, rig, rest) = arm();
        let animation = Animation {
            rig: &rig,
            rest: &rest,
            rest_capture: None,
            animated: true,
            fps: 24,
            rate: 100.0,
        };
        let mut out = std::io::Cursor::new(Vec::new());
        let spill = std::io::Cursor::new(Vec::new());
        let mut writer = UsdWriter::new(&posed, "", &animation, &mut out, spill).expect("a writer");
        for (k, time) in times.iter().enumerate() {
            let frame = FrameOut {
                number: k as i64 + 1,
                time: *time,
                positions: vec![DVec3::ZERO, DVec3::X * 10.0],
                // The child's world rotation flips sign: the same rotation.
                orientations: vec![
                    DQuat::IDENTITY,
                    if k % 2 == 0 {
                        DQuat::IDENTITY
                    } else {
                        -DQuat::IDENTITY
                    },
                ],
                maya: Vec::new(),
                bvh: Vec::new(),
            };
            writer.frame(&frame).expect("taken");
        }
        writer.finish().expect("finished");
        let problem = writer.not_increasing();
        drop(writer);
        (String::from_utf8(out.into_inner()).expect("UTF-8"), problem)
    }

    #[test]
    fn the_end_time_code_fills_its_room_and_keys_keep_one_hemisphere() {
        let (text, problem) = keyed(&[0.5, 0.51, 0.52]);
        assert_eq!(problem, None);
        let end = text
            .lines()
            .find(|l| l.contains("endTimeCode"))
            .expect("endTimeCode");
        assert_eq!(end.trim_end(), "    endTimeCode = 1.48");
        assert_eq!(end.len(), "    endTimeCode = ".len() + END_ROOM);
        assert!(
            text.contains("1.24: [(1, 0, 0, 0), (1, 0, 0, 0)],"),
            "{text}"
        );
        assert!(!text.contains("(-1, "), "one hemisphere: {text}");
        assert!(text.contains("doc = \"\"\"Generated by skelc"));
        assert!(text.contains("a \\\"\\\"\\\" doc\\x1b\"\"\""), "{text}");
        // A take of 1e30 seconds: the end in exponent form, in its room.
        let (text, _) = keyed(&[0.0, 1e30]);
        let end = text
            .lines()
            .find(|l| l.contains("endTimeCode"))
            .expect("endTimeCode");
        assert!(end.trim_end().ends_with("e31"), "{end}");
        assert_eq!(end.len(), "    endTimeCode = ".len() + END_ROOM);
    }

    #[test]
    fn keys_that_do_not_increase_as_written_stop_the_samples() {
        let (_, back) = keyed(&[0.0, 0.02, 0.01, 0.03]);
        let back = back.expect("time goes back");
        assert!(back.in_capture);
        assert_eq!((back.before.0, back.at.0), (2, 3));
        // 1e-8 s apart: the same time code at 6 decimals.
        let (_, same) = keyed(&[0.0, 1e-8]);
        let same = same.expect("the same time code");
        assert!(!same.in_capture);
    }

    #[test]
    fn joint_paths_are_identifiers_unique_among_siblings() {
        let names = ["chr:root", "chr:a", "chr_a", "chr:b"].map(String::from);
        let parents = [None, Some(0), Some(0), Some(1)];
        assert_eq!(
            joint_paths(&names, &parents),
            [
                "chr_root",
                "chr_root/chr_a",
                "chr_root/chr_a_2",
                "chr_root/chr_a/chr_b"
            ]
        );
    }
}
