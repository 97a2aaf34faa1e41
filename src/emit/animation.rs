//! The animated outputs' shared parts: what an emitter gets from the
//! animate stage ([`Animation`]), number formats, and the MEL pieces of
//! an oriented or animated build (guards, jointOrient, curves).

use std::fmt::Write as _;

use super::mel::coordinate;
use super::names::{comment_text, mel_string, mel_variable};
use crate::animate::math::{self, Order};
use crate::animate::motion::{Frames, Motion};
use crate::animate::rest::Rest;
use crate::animate::Rig;

/// The animate stage's results for an emitter.
#[derive(Debug, Clone, Copy)]
pub struct Animation<'a> {
    pub rig: &'a Rig,
    pub rest: &'a Rest,
    /// The static trial the rest pose came from (`--rest-trc`), when it is
    /// not the motion's capture.
    pub rest_capture: Option<&'a str>,
    /// `None` for a static build with `--orient` (jointOrient only).
    pub motion: Option<&'a Motion>,
    /// Maya's frames per second (`--fps`).
    pub fps: u32,
    /// The capture's `DataRate`.
    pub rate: f64,
}

impl Animation<'_> {
    /// The frames with positions, quaternions and Euler angles.
    pub fn frames(&self) -> Option<Frames<'_>> {
        self.motion.map(|m| Frames::new(m, self.rig, self.rest))
    }

    /// `JO_j` as XYZ Euler degrees (each in (-180, 180], the middle one in
    /// [-90, 90]).
    pub fn joint_orient_degrees(&self, joint: usize) -> [f64; 3] {
        math::euler_near(Order::Xyz, self.rest.joint_orient(self.rig, joint), None)
            .map(f64::to_degrees)
    }

    /// A key time in scene frames: `1 + (time - first time) * fps`.
    pub fn key_time(&self, time: f64) -> f64 {
        let first = self
            .motion
            .and_then(|m| m.times.first().copied())
            .unwrap_or(0.0);
        1.0 + (time - first) * f64::from(self.fps)
    }
}

/// An angle or quaternion component: 9 decimals (far more than 9
/// significant digits for degrees), trailing zeros dropped, no `-0`.
pub fn angle(value: f64) -> String {
    let mut out = String::new();
    push_trimmed(&mut out, value, 9);
    out
}

/// A key time: 6 decimals, trailing zeros dropped.
pub fn time(value: f64) -> String {
    let mut out = String::new();
    push_trimmed(&mut out, value, 6);
    out
}

/// Appends `value` with `decimals` decimals, trailing zeros (and a bare
/// point) dropped, `-0` written `0`: without a new allocation, since the
/// motion writes millions of numbers.
pub fn push_trimmed(out: &mut String, value: f64, decimals: usize) {
    let start = out.len();
    let _ = write!(out, "{value:.decimals$}");
    if out[start..].contains('.') {
        let kept = out.trim_end_matches('0').trim_end_matches('.').len();
        out.truncate(kept);
    }
    if &out[start..] == "-0" {
        out.truncate(start);
        out.push('0');
    }
}

/// Maya's name of a time unit, for `currentUnit -q -time`.
pub fn maya_time_unit(fps: u32) -> String {
    match fps {
        15 => "game".to_string(),
        24 => "film".to_string(),
        25 => "pal".to_string(),
        30 => "ntsc".to_string(),
        48 => "show".to_string(),
        50 => "palf".to_string(),
        60 => "ntscf".to_string(),
        n => format!("{n}fps"),
    }
}

fn step(out: &mut String, text: &str) {
    let _ = writeln!(out, "    {text}");
}

fn note(out: &mut String, text: &str) {
    step(out, &format!("// {}", comment_text(text)));
}

/// The guards of the angle unit (jointOrient and keys are degrees) and,
/// with a motion, the time unit.
pub fn mel_guards(out: &mut String, animation: &Animation) {
    note(out, "Maya reads the joint orientations and rotation keys in the scene's angle unit: they are in degrees.");
    step(
        out,
        &format!(
            "if (`currentUnit -q -angle` != \"deg\") warning {};",
            mel_string("skelc: this skeleton was written for a scene in degrees, but the open scene's angle unit is not degrees: the joints will turn wrongly (set Preferences > Settings > Working Units > Angular to degrees)")
        ),
    );
    if animation.motion.is_some() {
        let unit = maya_time_unit(animation.fps);
        let fps = animation.fps;
        note(
            out,
            &format!("The keys are at {fps} frames per second ({unit})."),
        );
        step(
            out,
            &format!(
                "if (`currentUnit -q -time` != {}) warning {};",
                mel_string(&unit),
                mel_string(&format!(
                    "skelc: this animation was written for a scene at {fps} fps ({unit}), but the open scene's time unit is not {unit}: it will play at the wrong speed (set Preferences > Settings > Working Units > Time, or rebuild with --fps)"
                ))
            ),
        );
    }
}

/// `setAttr ($j + ".jointOrient") -type double3 A B C;` for one joint,
/// right after it is made (before its children).
pub fn mel_joint_orient(out: &mut String, animation: &Animation, joint: usize, name: &str) {
    let [a, b, c] = animation.joint_orient_degrees(joint);
    step(
        out,
        &format!(
            "setAttr (${} + \".jointOrient\") -type double3 {} {} {};",
            mel_variable(name),
            angle(a),
            angle(b),
            angle(c)
        ),
    );
}

/// Key pairs per line of a `setAttr ... .ktv` statement.
const KEYS_PER_LINE: usize = 8;

/// One animation curve per channel (the root's translation, every joint's
/// rotation), then the playback range.
pub fn mel_motion(out: &mut String, animation: &Animation, names: &[String]) -> Result<(), String> {
    let Some(frames) = animation.frames().map(|f| f.only(true, false)) else {
        return Ok(());
    };
    let joints = names.len();
    // Per channel: root translate X, Y, Z, then per joint rotate X, Y, Z.
    let mut channels: Vec<Vec<f64>> = vec![Vec::new(); 3 + 3 * joints];
    let mut times: Vec<f64> = Vec::new();
    for frame in frames {
        times.push(animation.key_time(frame.time));
        if let Some(root) = frame.positions.first() {
            for (axis, channel) in channels.iter_mut().take(3).enumerate() {
                channel.push(root[axis]);
            }
        }
        for (j, rotation) in frame.maya.iter().enumerate().take(joints) {
            for (axis, value) in rotation.iter().enumerate() {
                channels[3 + 3 * j + axis].push(*value);
            }
        }
    }
    if channels.iter().flatten().any(|v| !v.is_finite()) || times.iter().any(|t| !t.is_finite()) {
        return Err("a key of the animation is not a finite number".to_string());
    }
    let n = times.len();
    out.push('\n');
    note(
        out,
        &format!(
            "the motion: {n} keys per channel, Maya's rotate order xyz, world rotation = parent * jointOrient * rotate"
        ),
    );
    for (index, values) in channels.iter().enumerate() {
        let (joint, attribute, kind, translation) = if index < 3 {
            (
                0,
                ["translateX", "translateY", "translateZ"][index],
                "animCurveTL",
                true,
            )
        } else {
            let j = (index - 3) / 3;
            (
                j,
                ["rotateX", "rotateY", "rotateZ"][(index - 3) % 3],
                "animCurveTA",
                false,
            )
        };
        let Some(name) = names.get(joint) else {
            continue;
        };
        let curve = format!("{name}_{attribute}");
        step(out, "{");
        step(
            out,
            &format!(
                "    string $c = `createNode {kind} -n {}`;",
                mel_string(&curve)
            ),
        );
        let mut statement = format!(
            "    setAttr -s {n} ($c + \".ktv[0:{}]\")",
            n.saturating_sub(1)
        );
        for (k, (t, v)) in times.iter().zip(values).enumerate() {
            if k % KEYS_PER_LINE == 0 && k > 0 {
                step(out, &statement);
                statement = "       ".to_string();
            }
            let value = if translation {
                coordinate(*v)
            } else {
                angle(*v)
            };
            let _ = write!(statement, " {} {}", time(*t), value);
        }
        statement.push(';');
        step(out, &statement);
        step(
            out,
            &format!(
                "    connectAttr -f ($c + \".output\") (${} + \".{attribute}\");",
                mel_variable(name)
            ),
        );
        step(out, "}");
    }
    let last = times.last().copied().unwrap_or(1.0);
    step(out, &format!("playbackOptions -min 1 -max {};", time(last)));
    Ok(())
}
