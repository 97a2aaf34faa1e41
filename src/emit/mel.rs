//! MEL for Maya: a script that builds the joint tree, deterministic and
//! independent of the scene's selection.
//!
//! Shape: a header comment block (generator, inputs, skeleton, pose, units,
//! axes), then a `{ }` block holding the guard (a run-time `warning` when
//! the open scene's linear unit is not the one the positions were written
//! in), `undoInfo -openChunk` (so that one undo removes the whole build),
//! the namespaces of a `--prefix chr:` (created when missing), then, per
//! joint in depth-first order, a comment with its rule and doc lines, the
//! selection of its parent
//! (`select -r $PARENT;`, or `select -cl;` for the root) and
//! ``string $NAME = `joint -n "NAME" -p X Y Z`;`` with the absolute world
//! position. Each parent is selected through the name Maya returned when it
//! made the joint, never by the name asked for: in a scene that already has
//! a node `root`, Maya calls the new joint `root1`, and `select -r "root"`
//! would parent to the old node. The block ends by clearing the selection
//! and `undoInfo -closeChunk`. Joint names are checked Maya names (and,
//! with each namespace `:` written `_`, valid MEL variable names);
//! everything else from the inputs reaches the output only inside
//! comments, through [`names::comment_text`].

use std::fmt::Write as _;

use super::animation::{self, Angles, Animation, FrameOut, MotionSink};
use super::names::{self, comment_text, mel_string, mel_variable};
use crate::eval::{MayaUp, PosedSkeleton};

/// Choices of the MEL output beyond the posed skeleton.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MelOptions {
    /// Prefixed to every joint name (`--prefix`): Maya namespaces
    /// (`chr:`), then a valid start of a Maya name, either possibly
    /// empty.
    pub prefix: String,
    /// `--orient xyz`: orient the joints after building them.
    pub orient_xyz: bool,
}

/// Digits after the point of every coordinate: a micrometre in centimetres,
/// far below capture noise, and the same text always reads back as the
/// same number.
pub const DECIMALS: usize = 6;

/// The indentation of the commands inside the script's block.
const INDENT: &str = "    ";

/// A coordinate as MEL and JSON print it: fixed precision, no `-0`.
pub fn coordinate(value: f64) -> String {
    let mut text = String::new();
    animation::push_fixed(&mut text, value, DECIMALS, false);
    text
}

/// The MEL script for `posed`. `Err` (a plain reason) when a name would
/// not be a valid Maya name or a position is not finite; the eval stage
/// and the resolver rule both out, so this is a last guard.
pub fn mel(posed: &PosedSkeleton, options: &MelOptions) -> Result<String, String> {
    let (mut head, tail) = script(posed, options, None)?;
    head.push_str(&tail);
    Ok(head)
}

/// The MEL script for `posed` with its rest frames written as each
/// joint's jointOrient, without keys (`skelc build --orient`).
/// `options.orient_xyz` is ignored: the jointOrient values are the
/// orientation.
pub fn mel_animated(
    posed: &PosedSkeleton,
    options: &MelOptions,
    animation: &Animation,
) -> Result<String, String> {
    let (mut head, tail) = script(posed, options, Some(animation))?;
    head.push_str(&tail);
    Ok(head)
}

/// `skelc build --animate --emit mel`, streamed: the script of
/// [`mel_animated`] with one animation curve per channel before its end.
/// The joints are written to `out` when it is made; the keys go to
/// `spill` (see [`animation::MelCurves`]) and become curves at
/// [`MotionSink::finish`].
pub struct MelWriter<'a, W: std::io::Write, S> {
    out: W,
    curves: animation::MelCurves<S>,
    names: Vec<String>,
    tail: String,
    animation: Animation<'a>,
}

impl<'a, W: std::io::Write, S: std::io::Read + std::io::Write + std::io::Seek> MelWriter<'a, W, S> {
    /// Writes the script up to the motion to `out`. `Err` as for [`mel`].
    pub fn new(
        posed: &PosedSkeleton,
        options: &MelOptions,
        animation: &Animation<'a>,
        mut out: W,
        spill: S,
    ) -> Result<MelWriter<'a, W, S>, String> {
        let (head, tail) = script(posed, options, Some(animation))?;
        out.write_all(head.as_bytes())
            .map_err(animation::io_reason)?;
        Ok(MelWriter {
            out,
            curves: animation::MelCurves::new(posed.joints.len(), spill),
            names: names::joint_names(posed, &options.prefix)?,
            tail,
            animation: *animation,
        })
    }
}

impl<W: std::io::Write, S: std::io::Read + std::io::Write + std::io::Seek> MotionSink
    for MelWriter<'_, W, S>
{
    fn angles(&self) -> Angles {
        Angles {
            maya: true,
            bvh: false,
        }
    }

    fn frame(&mut self, frame: &FrameOut) -> Result<(), String> {
        self.curves.push(&self.animation, frame)
    }

    fn finish(&mut self) -> Result<(), String> {
        self.curves
            .write(&mut self.out, &self.names)
            .and_then(|()| self.out.write_all(self.tail.as_bytes()))
            .and_then(|()| self.out.flush())
            .map_err(animation::io_reason)
    }
}

/// The script in two parts: up to the motion (the joints), and after it.
fn script(
    posed: &PosedSkeleton,
    options: &MelOptions,
    animation: Option<&Animation>,
) -> Result<(String, String), String> {
    let names_out = names::joint_names(posed, &options.prefix)?;
    let prefix = names::parse_prefix(&options.prefix)?;
    let mut out = String::new();
    let space = &posed.space;
    let line = |out: &mut String, text: &str| {
        let _ = writeln!(out, "// {}", comment_text(text));
    };
    line(
        &mut out,
        &format!(
            "Generated by skelc {}: do not edit, rebuild with `skelc build`.",
            env!("CARGO_PKG_VERSION")
        ),
    );
    line(&mut out, &format!("skeleton: {}", posed.name));
    line(&mut out, &format!("skeleton file: {}", posed.skeleton_file));
    line(&mut out, &format!("capture: {}", posed.capture_file));
    if let Some(rest) = animation.and_then(|a| a.rest_capture) {
        line(&mut out, &format!("rest pose capture: {rest}"));
    }
    line(&mut out, &format!("pose: {}", posed.pose.explain()));
    for param in posed.params_used() {
        line(
            &mut out,
            &format!(
                "param {} = {} ({})",
                param.name,
                param.value_text(),
                param.source_text()
            ),
        );
    }
    line(&mut out, &format!("units: {}", space.describe_units()));
    line(
        &mut out,
        &format!(
            "axes: capture up {}, Maya up {}: {}",
            space.capture_up.letter(),
            space.maya_up.letter(),
            space.describe_rotation()
        ),
    );
    if let Some(placed) = space.describe_placement() {
        line(&mut out, &format!("placed: {placed}"));
    }
    if !options.prefix.is_empty() {
        line(&mut out, &format!("prefix: {}", options.prefix));
    }
    for doc in posed.file_docs.iter().chain(&posed.docs) {
        line(&mut out, doc);
    }
    // A block, so that the variables holding the joints are local to this
    // script and cannot clash with the session's own.
    out.push_str("\n{\n");
    let step = |out: &mut String, text: &str| {
        let _ = writeln!(out, "{INDENT}{text}");
    };
    let note = |out: &mut String, text: &str| step(out, &format!("// {}", comment_text(text)));
    let unit = space.scene_unit.suffix();
    note(
        &mut out,
        &format!("Maya reads these positions in the scene's linear unit: they are in {unit}."),
    );
    step(
        &mut out,
        &format!(
            "if (`currentUnit -q -linear` != {}) warning {};",
            mel_string(unit),
            mel_string(&format!(
                "skelc: this skeleton was written for a scene in {unit}, but the open scene's linear unit is not {unit}: the joints will be the wrong size (set Preferences > Settings > Working Units > Linear to {unit}, or rebuild with --scene-unit)"
            ))
        ),
    );
    if let Some(animation) = animation {
        animation::mel_guards(&mut out, animation);
    }
    note(&mut out, "One undo removes the whole build.");
    step(&mut out, "undoInfo -openChunk;");
    for (path, name, parent) in prefix.namespace_paths() {
        let add = match parent {
            Some(parent) => format!(
                "namespace -add {} -parent {}",
                mel_string(name),
                mel_string(&parent)
            ),
            None => format!("namespace -add {}", mel_string(name)),
        };
        step(
            &mut out,
            &format!("if (!`namespace -exists {}`) {add};", mel_string(&path)),
        );
    }
    for (index, (joint, name)) in posed.joints.iter().zip(&names_out).enumerate() {
        out.push('\n');
        note(&mut out, &format!("joint {} = {}", joint.name, joint.rule));
        for doc in &joint.docs {
            note(&mut out, doc);
        }
        match joint.parent.and_then(|p| names_out.get(p)) {
            Some(parent) => step(&mut out, &format!("select -r ${};", mel_variable(parent))),
            None => step(&mut out, "select -cl;"),
        }
        let p = joint.position;
        step(
            &mut out,
            &format!(
                "string ${} = `joint -n {} -p {} {} {}`;",
                mel_variable(name),
                mel_string(name),
                coordinate(p.x),
                coordinate(p.y),
                coordinate(p.z)
            ),
        );
        if let Some(animation) = animation {
            animation::mel_joint_orient(&mut out, animation, index, name);
        }
    }
    // The motion's curves go here (`MelWriter`).
    let head = std::mem::take(&mut out);
    if animation.is_none() && options.orient_xyz {
        if let Some(root) = names_out.first() {
            let up = match space.maya_up {
                MayaUp::Y => "yup",
                MayaUp::Z => "zup",
            };
            out.push('\n');
            note(&mut out, "orient every joint: X down the bone, Y (or Z) up");
            step(&mut out, &format!("select -r ${};", mel_variable(root)));
            step(&mut out, &format!("joint -e -oj xyz -sao {up} -ch -zso;"));
        }
    }
    out.push('\n');
    step(&mut out, "select -cl;");
    step(&mut out, "undoInfo -closeChunk;");
    out.push_str("}\n");
    Ok((head, out))
}
