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
    joints: Vec<JointEntry>,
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
    names::check_prefix(prefix)?;
    let name_of = |i: usize| posed.joints.get(i).map(|j| format!("{prefix}{}", j.name));
    let mut joints = Vec::with_capacity(posed.joints.len());
    for joint in &posed.joints {
        let name = format!("{prefix}{}", joint.name);
        if !names::is_maya_name(&name) {
            return Err(format!(
                "`{}` is not a valid Maya name",
                name.escape_debug()
            ));
        }
        let p = joint.position;
        let mut position = [0.0; 3];
        for (out, v) in position.iter_mut().zip([p.x, p.y, p.z]) {
            *out = coordinate(v)
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("the position of joint `{name}` is not finite"))?;
        }
        joints.push(JointEntry {
            name,
            parent: joint.parent.and_then(name_of),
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
        joints,
    };
    let mut text = serde_json::to_string_pretty(&document).map_err(|e| e.to_string())?;
    text.push('\n');
    Ok(text)
}
