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
use std::io::{Read, Seek, Write};

use super::animation::{
    angle, io_reason, push_fixed, push_trimmed, Angles, Animation, FrameOut, MotionSink,
};
use super::mel::{coordinate, DECIMALS};
use super::names;
use crate::eval::PosedSkeleton;

/// `--emit bvh`, streamed: the hierarchy is made when the writer is, the
/// frames' lines go to `spill` as they come (BVH says `Frames: N` before
/// them, and N is known only at the end), and [`MotionSink::finish`]
/// writes the hierarchy, the frame count and the spilled lines to `out`.
/// The spill is a temporary file beside the output, given by the driver.
pub struct BvhWriter<W: Write, S: Write> {
    out: W,
    spill: std::io::BufWriter<S>,
    hierarchy: String,
    frame_time: String,
    frames: u64,
    line: String,
}

impl<W: Write, S: Read + Write + Seek> BvhWriter<W, S> {
    /// `Err` (a plain reason) when a name is not a valid joint name or the
    /// rate gives no frame time.
    pub fn new(
        posed: &PosedSkeleton,
        prefix: &str,
        animation: &Animation,
        out: W,
        spill: S,
    ) -> Result<BvhWriter<W, S>, String> {
        let hierarchy = hierarchy(posed, prefix, animation)?;
        let frame_time = 1.0 / animation.rate;
        if !frame_time.is_finite() {
            return Err("the capture's rate gives no frame time".to_string());
        }
        Ok(BvhWriter {
            out,
            spill: std::io::BufWriter::with_capacity(1 << 16, spill),
            hierarchy,
            frame_time: angle(frame_time),
            frames: 0,
            line: String::new(),
        })
    }
}

impl<W: Write, S: Read + Write + Seek> MotionSink for BvhWriter<W, S> {
    fn angles(&self) -> Angles {
        Angles {
            maya: false,
            bvh: true,
        }
    }

    fn frame(&mut self, frame: &FrameOut) -> Result<(), String> {
        let root = frame.positions.first().copied().unwrap_or_default();
        let finite = root.is_finite() && frame.bvh.iter().flatten().all(|v| v.is_finite());
        if !finite {
            return Err(format!(
                "frame {} holds a number that is not finite",
                frame.number
            ));
        }
        let line = &mut self.line;
        line.clear();
        for (k, v) in [root.x, root.y, root.z].into_iter().enumerate() {
            if k > 0 {
                line.push(' ');
            }
            push_fixed(line, v, DECIMALS, false);
        }
        // Channels in the hierarchy's order, which is the joints' order.
        for [x, y, z] in &frame.bvh {
            for v in [z, x, y] {
                line.push(' ');
                push_trimmed(line, *v, 9);
            }
        }
        line.push('\n');
        self.frames += 1;
        self.spill.write_all(line.as_bytes()).map_err(io_reason)
    }

    fn finish(&mut self) -> Result<(), String> {
        let mut head = std::mem::take(&mut self.hierarchy);
        let _ = writeln!(
            head,
            "MOTION\nFrames: {}\nFrame Time: {}",
            self.frames, self.frame_time
        );
        self.out.write_all(head.as_bytes()).map_err(io_reason)?;
        self.spill.flush().map_err(io_reason)?;
        let spill = self.spill.get_mut();
        spill
            .seek(std::io::SeekFrom::Start(0))
            .and_then(|_| std::io::copy(spill, &mut self.out))
            .and_then(|_| self.out.flush())
            .map_err(io_reason)
    }
}

/// The `HIERARCHY` section of `posed`, joint names with `prefix`.
fn hierarchy(posed: &PosedSkeleton, prefix: &str, animation: &Animation) -> Result<String, String> {
    let names = names::joint_names(posed, prefix)?;
    if !animation.animated {
        return Err("a BVH needs an animation (`--animate`)".to_string());
    }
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
    Ok(out)
}
