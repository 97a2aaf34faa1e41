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
    angle, io_reason, push_fixed_bytes, Angles, Animation, FrameOut, MotionSink,
};
use super::mel::{coordinate, DECIMALS};
use super::names;
use crate::eval::PosedSkeleton;

/// An output a BVH is written into and can correct in place: `Frames: N`
/// comes before the frames, so it is written from the count the capture
/// declares, and rewritten at the end in the rare take that held another.
pub trait Rewritable: Read + Write + Seek {
    /// Cuts the output to `len` bytes (never longer than it is).
    fn truncate_to(&mut self, len: u64) -> std::io::Result<()>;
}

impl Rewritable for std::fs::File {
    fn truncate_to(&mut self, len: u64) -> std::io::Result<()> {
        self.set_len(len)
    }
}

impl Rewritable for std::io::Cursor<Vec<u8>> {
    fn truncate_to(&mut self, len: u64) -> std::io::Result<()> {
        let len = usize::try_from(len).unwrap_or(usize::MAX);
        self.get_mut().truncate(len);
        Ok(())
    }
}

impl<T: Rewritable + ?Sized> Rewritable for &mut T {
    fn truncate_to(&mut self, len: u64) -> std::io::Result<()> {
        (**self).truncate_to(len)
    }
}

/// `--emit bvh`, streamed: the hierarchy and `Frames: N` (N the frames the
/// capture declares) are written when the writer is made, each frame's
/// line as it comes, all into `out`. When the take held another number of
/// frames, [`MotionSink::finish`] rewrites the head with the true count,
/// moving the frames through `spill` (a temporary file beside the output,
/// given by the driver); otherwise `spill` is never touched.
pub struct BvhWriter<W: Rewritable, S: Write> {
    out: std::io::BufWriter<W>,
    spill: S,
    hierarchy: String,
    frame_time: String,
    /// The count written in the head, and the head's length in bytes.
    declared: u64,
    head_len: u64,
    frames: u64,
    line: Vec<u8>,
}

impl<W: Rewritable, S: Read + Write + Seek> BvhWriter<W, S> {
    /// `declared` is the number of frames the capture says the take holds.
    /// `Err` (a plain reason) when a name is not a valid joint name, the
    /// rate gives no frame time, or the head cannot be written.
    pub fn new(
        posed: &PosedSkeleton,
        prefix: &str,
        animation: &Animation,
        out: W,
        spill: S,
        declared: Option<u64>,
    ) -> Result<BvhWriter<W, S>, String> {
        let hierarchy = hierarchy(posed, prefix, animation)?;
        let frame_time = 1.0 / animation.rate;
        if !frame_time.is_finite() {
            return Err("the capture's rate gives no frame time".to_string());
        }
        let mut writer = BvhWriter {
            out: std::io::BufWriter::with_capacity(1 << 16, out),
            spill,
            hierarchy,
            frame_time: angle(frame_time),
            declared: declared.unwrap_or(0),
            head_len: 0,
            frames: 0,
            line: Vec::new(),
        };
        let head = writer.head(writer.declared);
        writer.head_len = head.len() as u64;
        writer.out.write_all(head.as_bytes()).map_err(io_reason)?;
        Ok(writer)
    }

    /// The hierarchy, `MOTION`, `Frames: frames` and the frame time.
    fn head(&self, frames: u64) -> String {
        let mut head = self.hierarchy.clone();
        let _ = writeln!(
            head,
            "MOTION\nFrames: {frames}\nFrame Time: {}",
            self.frame_time
        );
        head
    }

    /// Writes the head with the true count in front of the frames already
    /// written, through the spill.
    fn rewrite_head(&mut self) -> std::io::Result<()> {
        use std::io::SeekFrom;
        let head = self.head(self.frames);
        let out = self.out.get_mut();
        out.seek(SeekFrom::Start(self.head_len))?;
        self.spill.seek(SeekFrom::Start(0))?;
        std::io::copy(out, &mut self.spill)?;
        self.spill.flush()?;
        out.seek(SeekFrom::Start(0))?;
        out.write_all(head.as_bytes())?;
        self.spill.seek(SeekFrom::Start(0))?;
        std::io::copy(&mut self.spill, out)?;
        let end = out.stream_position()?;
        out.truncate_to(end)?;
        out.flush()
    }
}

impl<W: Rewritable, S: Read + Write + Seek> MotionSink for BvhWriter<W, S> {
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
                line.push(b' ');
            }
            push_fixed_bytes(line, v, DECIMALS, false);
        }
        // Channels in the hierarchy's order, which is the joints' order.
        for [x, y, z] in &frame.bvh {
            for v in [z, x, y] {
                line.push(b' ');
                push_fixed_bytes(line, *v, 9, true);
            }
        }
        line.push(b'\n');
        self.frames += 1;
        self.out.write_all(line).map_err(io_reason)
    }

    fn finish(&mut self) -> Result<(), String> {
        self.out.flush().map_err(io_reason)?;
        if self.frames != self.declared {
            self.rewrite_head().map_err(io_reason)?;
        }
        Ok(())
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
            let tenth = parents[j].map_or(0.0, |p| {
                scaled_length(rest.positions[j] - rest.positions[p], 0.1)
            });
            let end = rest.frames[j].x_axis * tenth;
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

/// `factor * |v|` without overflow (`factor <= 1`): a bone of finite
/// coordinates near `f64::MAX` has a finite tenth of its length, whose
/// square is not finite.
fn scaled_length(v: glam::DVec3, factor: f64) -> f64 {
    let plain = factor * v.length();
    let largest = v.abs().max_element();
    if plain.is_finite() || !largest.is_finite() || largest == 0.0 {
        return plain;
    }
    factor * largest * (v / largest).length()
}
