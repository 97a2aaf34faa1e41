//! `--emit bvh`: the universal motion file (Blender, MotionBuilder, most
//! engines).
//!
//! `HIERARCHY` with one `ROOT`/`JOINT` per joint (`OFFSET` = the rest
//! position minus the parent's, in world axes and scene units; the root's
//! `OFFSET 0 0 0`), an `End Site` below each leaf (10% of its bone along
//! its rest X axis), then `MOTION`: `Frames: N`, `Frame Time: 1/rate`,
//! and one line per frame: the root's position `F_root(t)`, then each
//! joint's `D_parent^T D_j` (`D_j = W_j R_j^T`, BVH rest orientations
//! being the identity) as Z, X, Y Euler degrees (`Rz · Rx · Ry`).

use std::fmt::Write as _;

use super::animation::{angle, push_trimmed, Animation};
use super::mel::coordinate;
use super::names;
use crate::eval::PosedSkeleton;

/// The BVH text of `posed` animated by `animation`, joint names with
/// `prefix`. `Err` (a plain reason) without a motion, or when a number
/// is not finite.
pub fn bvh(posed: &PosedSkeleton, prefix: &str, animation: &Animation) -> Result<String, String> {
    let names = names::joint_names(posed, prefix)?;
    let Some(frames) = animation.frames().map(|f| f.only(false, true)) else {
        return Err("a BVH needs an animation (`--animate`)".to_string());
    };
    let rest = animation.rest;
    let parents = &animation.rig.parents;
    let mut out = String::from("HIERARCHY\n");
    // Children by joint, in order (joints are in depth-first pre-order).
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); names.len()];
    for (j, parent) in parents.iter().enumerate() {
        if let Some(p) = parent.and_then(|p| children.get_mut(p)) {
            p.push(j);
        }
    }
    let vector = |v: glam::DVec3| {
        format!(
            "{} {} {}",
            coordinate(v.x),
            coordinate(v.y),
            coordinate(v.z)
        )
    };
    // An explicit stack instead of recursion: a deep skeleton must not
    // overflow the stack. `None` closes a joint's block.
    let mut stack: Vec<(Option<usize>, usize)> = vec![(Some(0), 0)];
    while let Some((entry, depth)) = stack.pop() {
        let pad = "\t".repeat(depth);
        let Some(j) = entry else {
            let _ = writeln!(out, "{pad}}}");
            continue;
        };
        let name = names.get(j).ok_or("a joint has no name")?;
        let offset = match parents[j] {
            Some(p) => rest.positions[j] - rest.positions[p],
            None => glam::DVec3::ZERO,
        };
        let keyword = if parents[j].is_none() {
            "ROOT"
        } else {
            "JOINT"
        };
        let _ = writeln!(out, "{pad}{keyword} {name}\n{pad}{{");
        let _ = writeln!(out, "{pad}\tOFFSET {}", vector(offset));
        if parents[j].is_none() {
            let _ = writeln!(
                out,
                "{pad}\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
            );
        } else {
            let _ = writeln!(out, "{pad}\tCHANNELS 3 Zrotation Xrotation Yrotation");
        }
        if children[j].is_empty() {
            let bone = parents[j].map_or(0.0, |p| (rest.positions[j] - rest.positions[p]).length());
            let end = rest.frames[j].x_axis * (0.1 * bone);
            let _ = writeln!(
                out,
                "{pad}\tEnd Site\n{pad}\t{{\n{pad}\t\tOFFSET {}\n{pad}\t}}",
                vector(end)
            );
        }
        stack.push((None, depth));
        for &c in children[j].iter().rev() {
            stack.push((Some(c), depth + 1));
        }
    }
    let count = animation.motion.map_or(0, |m| m.frames());
    let frame_time = 1.0 / animation.rate;
    if !frame_time.is_finite() {
        return Err("the capture's rate gives no frame time".to_string());
    }
    let _ = writeln!(
        out,
        "MOTION\nFrames: {count}\nFrame Time: {}",
        angle(frame_time)
    );
    // Channels in the hierarchy's order, which is the joints' order.
    for frame in frames {
        let mut line = String::new();
        let root = frame.positions.first().copied().unwrap_or_default();
        let _ = write!(line, "{}", vector(root));
        for [x, y, z] in &frame.bvh {
            for v in [z, x, y] {
                line.push(' ');
                push_trimmed(&mut line, *v, 9);
            }
        }
        if line.contains("NaN") || line.contains("inf") {
            return Err(format!(
                "frame {} holds a number that is not finite",
                frame.number
            ));
        }
        out.push_str(&line);
        out.push('\n');
    }
    Ok(out)
}
