//! The frames of an animation, streamed: rule positions in, one frame at
//! a time; world frames `W_j(t)`, forward kinematics and Euler angles
//! out, one frame at a time.
//!
//! A [`Solver`] takes the rule positions of every animated frame in order
//! and hands each finished frame ([`Solved`]: every joint's world rotation
//! and its position `F_j(t)`) to a consumer as soon as it can. A frame
//! where every joint can be evaluated is finished at once. A frame where
//! some joint cannot (a gap) waits, with the frames after it, until the
//! next frame where every joint can be evaluated: the gap's rotations are
//! interpolated between the frames around it, so only a gap's own frames
//! are ever held (and, at the end of the take, the frames of a gap that
//! never closes, which are held at the last evaluated value). Quaternion
//! sign continuity needs only each joint's previous rotation, the
//! summary ([`MotionSummary`]) only running counts and maxima.
//! [`Poser`] turns a finished frame into Euler angles with continuity,
//! which needs only the previous frame's angles.

use glam::{DMat3, DQuat, DVec3};

use super::math::{self, direction, frame_from, swing, Order};
use super::rest::Rest;
use super::{Rig, Target};

/// Which part of a joint's orientation could not be evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// The joint's own rule.
    Rule,
    /// Its aim point.
    Aim(Target),
    /// Its up point.
    Up(Target),
}

/// What stops an animation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotionProblem {
    /// No frame was recorded.
    NoFrames,
    /// The joint cannot be evaluated in any frame; `part` is what is
    /// missing in the first frame.
    NeverEvaluable { joint: usize, part: Part },
}

/// Per joint: the frames where it fell back to swing only (up point on
/// the aim line) or was carried rigidly (aim point on the joint).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Degenerate {
    pub frames: u64,
    pub first: Option<i64>,
}

/// Per joint: the frames whose rule length departs from the rest length
/// by more than 20% and 1 cm.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stretch {
    pub frames: u64,
    /// The frame where the departure is largest, its rule length.
    pub worst: Option<(i64, f64)>,
}

/// Per joint: the frames interpolated because it could not be evaluated.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Gaps {
    pub frames: u64,
    pub first: Option<i64>,
}

/// The largest `|F_j(t) - P_j(t)|`: its distance, joint and Frame#.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Largest {
    pub distance: f64,
    pub joint: usize,
    pub frame: i64,
}

/// What an animation measured over its frames (the motion itself went to
/// the consumer frame by frame).
#[derive(Debug, Clone, PartialEq)]
pub struct MotionSummary {
    /// The frames solved (and handed to the consumer).
    pub frames: u64,
    /// The Time of the first frame.
    pub first_time: Option<f64>,
    pub degenerate: Vec<Degenerate>,
    pub stretch: Vec<Stretch>,
    pub gaps: Vec<Gaps>,
    pub largest: Option<Largest>,
}

/// One finished frame: what every consumer of the motion reads.
#[derive(Debug, Clone, Copy)]
pub struct Solved<'a> {
    pub number: i64,
    pub time: f64,
    /// Per joint, the world rotation `W_j(t)`, each joint's sign nearest
    /// its previous frame's.
    pub world: &'a [DQuat],
    /// The same rotations as matrices (`DMat3::from_quat` of `world`).
    pub matrices: &'a [DMat3],
    /// Per joint, `F_j(t)`: `F_root = P_root` (interpolated in a gap),
    /// `F_j = F_parent + W_parent O_j`.
    pub positions: &'a [DVec3],
}

/// A joint evaluated in a frame: what a later gap interpolates from.
#[derive(Debug, Clone, Copy)]
struct Evaluation {
    time: f64,
    world: DMat3,
    parent: DMat3,
}

/// The frames waiting for the end of a gap (frame-major arrays).
#[derive(Debug, Default)]
struct Block {
    numbers: Vec<i64>,
    times: Vec<f64>,
    /// One per joint; NaN where the rule cannot be evaluated.
    positions: Vec<DVec3>,
    /// One per [`Rig::points`].
    points: Vec<DVec3>,
}

impl Block {
    fn len(&self) -> usize {
        self.numbers.len()
    }

    fn clear(&mut self) {
        self.numbers.clear();
        self.times.clear();
        self.positions.clear();
        self.points.clear();
    }
}

/// Streams an animation: [`Solver::push`] each frame's rule positions,
/// then [`Solver::finish`]; every finished frame goes to the consumer
/// `out` in order.
#[derive(Debug)]
pub struct Solver<'a> {
    rig: &'a Rig,
    rest: &'a Rest,
    /// One centimetre in scene units (the stretch threshold).
    centimetre: f64,
    block: Block,
    /// Per joint, `R_parent^T R_j` (the root: `R_j`), once.
    carry: Vec<DMat3>,
    /// Per joint, `|O_j|`, once.
    bone_lengths: Vec<f64>,
    /// Per joint, the last frame before the block where it was evaluated:
    /// its Time, `W_j` and `W_parent`. A gap needs its local rotation,
    /// made from these only when a gap comes.
    last_evaluated: Vec<Option<Evaluation>>,
    /// The Time and rule position of the root's last evaluated frame.
    last_root: Option<(f64, DVec3)>,
    /// Per joint, the world quaternion of the previous frame (sign
    /// continuity).
    previous: Vec<Option<DQuat>>,
    /// Per joint, the part missing in its first frame that could not be
    /// evaluated.
    first_missing: Vec<Option<Part>>,
    summary: MotionSummary,
    // Scratch, per block: local rotations, world quaternions, the
    // root's translation, positions of one frame.
    evaluated: Vec<Option<DMat3>>,
    local: Vec<Option<DQuat>>,
    world: Vec<DQuat>,
    matrices: Vec<DMat3>,
    root: Vec<DVec3>,
    rule: Vec<Option<DVec3>>,
    fk: Vec<DVec3>,
}

/// A consumer of finished frames; its error stops the stream.
pub type Consumer<'c> = dyn FnMut(&Solved<'_>) -> Result<(), String> + 'c;

impl<'a> Solver<'a> {
    /// `centimetre` is one centimetre in scene units (for the stretch
    /// threshold).
    pub fn new(rig: &'a Rig, rest: &'a Rest, centimetre: f64) -> Solver<'a> {
        let joints = rig.len();
        let carry = (0..joints)
            .map(|j| match rig.parents[j] {
                Some(p) => rest.frames[p].transpose() * rest.frames[j],
                None => rest.frames[j],
            })
            .collect();
        Solver {
            rig,
            rest,
            centimetre,
            block: Block::default(),
            carry,
            bone_lengths: rest.offsets.iter().map(|o| o.length()).collect(),
            last_evaluated: vec![None; joints],
            last_root: None,
            previous: vec![None; joints],
            first_missing: vec![None; joints],
            summary: MotionSummary {
                frames: 0,
                first_time: None,
                degenerate: vec![Degenerate::default(); joints],
                stretch: vec![Stretch::default(); joints],
                gaps: vec![Gaps::default(); joints],
                largest: None,
            },
            evaluated: Vec::new(),
            local: Vec::new(),
            world: Vec::new(),
            matrices: Vec::new(),
            rule: Vec::new(),
            root: Vec::new(),
            fk: vec![DVec3::ZERO; joints],
        }
    }

    /// Takes one frame: its Frame#, Time, and the rule positions of the
    /// joints and of the rig's points (`None` where not evaluable). The
    /// frames this one finishes go to `out`.
    pub fn push(
        &mut self,
        number: i64,
        time: f64,
        joints: &[Option<DVec3>],
        points: &[Option<DVec3>],
        out: &mut Consumer<'_>,
    ) -> Result<(), String> {
        let missing = DVec3::splat(f64::NAN);
        let rig = self.rig;
        let block = &mut self.block;
        let t = block.len();
        block.numbers.push(number);
        block.times.push(time);
        for j in 0..rig.len() {
            let p = joints.get(j).copied().flatten().filter(|p| p.is_finite());
            block.positions.push(p.unwrap_or(missing));
        }
        for k in 0..rig.points.len() {
            let p = points.get(k).copied().flatten().filter(|p| p.is_finite());
            block.points.push(p.unwrap_or(missing));
        }
        self.summary.first_time.get_or_insert(time);
        // Which joints this frame can evaluate (their parents' rotations
        // aside): a frame where all can closes every gap before it.
        let mut complete = true;
        for j in 0..rig.len() {
            if let Err(part) = self.evaluable(t, j) {
                complete = false;
                self.first_missing[j].get_or_insert(part);
                let gaps = &mut self.summary.gaps[j];
                gaps.frames += 1;
                gaps.first.get_or_insert(number);
            }
        }
        if complete {
            self.solve_block(out)?;
        }
        Ok(())
    }

    /// Finishes the frames still held (a gap that runs to the end of the
    /// take is held at its last value) and returns the summary.
    pub fn finish(
        mut self,
        out: &mut Consumer<'_>,
    ) -> Result<Result<MotionSummary, Vec<MotionProblem>>, String> {
        if self.summary.frames == 0 && self.block.len() == 0 {
            return Ok(Err(vec![MotionProblem::NoFrames]));
        }
        if self.block.len() > 0 {
            // A joint evaluated in no frame: never before the block
            // (nothing was finished, or it would have been evaluated in
            // the frame that finished it) and nowhere in it.
            let problems: Vec<MotionProblem> = (0..self.rig.len())
                .filter(|&j| {
                    self.last_evaluated[j].is_none()
                        && (0..self.block.len()).all(|t| self.evaluable(t, j).is_err())
                })
                .map(|j| MotionProblem::NeverEvaluable {
                    joint: j,
                    part: self.first_missing[j].unwrap_or(Part::Rule),
                })
                .collect();
            if !problems.is_empty() {
                return Ok(Err(problems));
            }
            self.solve_block(out)?;
        }
        Ok(Ok(self.summary))
    }

    fn position(&self, t: usize, j: usize) -> Option<DVec3> {
        let p = self.block.positions[t * self.rig.len() + j];
        p.is_finite().then_some(p)
    }

    fn target(&self, t: usize, target: Target) -> Option<DVec3> {
        match target {
            Target::Joint(j) => self.position(t, j),
            Target::Point(k) => {
                let p = self.block.points[t * self.rig.points.len() + k];
                p.is_finite().then_some(p)
            }
        }
    }

    /// Whether joint `j` can be evaluated in frame `t` of the block (the
    /// same order of checks as [`orient_in_frame`]).
    fn evaluable(&self, t: usize, j: usize) -> Result<(), Part> {
        self.position(t, j).ok_or(Part::Rule)?;
        if let Some(aim) = self.rig.aims[j] {
            self.target(t, aim).ok_or(Part::Aim(aim))?;
            if let Some(up) = self.rest.ups[j] {
                self.target(t, up).ok_or(Part::Up(up))?;
            }
        }
        Ok(())
    }

    /// World frames of every frame of the block, joint by joint, parents
    /// first; gaps interpolated between the frames evaluated around them
    /// (the last before the block, or within it). Then the summary's
    /// measures and the consumer, frame by frame, and the block is
    /// emptied.
    fn solve_block(&mut self, out: &mut Consumer<'_>) -> Result<(), String> {
        let (rig, rest) = (self.rig, self.rest);
        let n = self.block.len();
        let joints = rig.len();
        let mut world = std::mem::take(&mut self.world);
        let mut evaluated = std::mem::take(&mut self.evaluated);
        let mut local = std::mem::take(&mut self.local);
        let mut degenerate = std::mem::take(&mut self.summary.degenerate);
        world.clear();
        world.resize(n * joints, DQuat::IDENTITY);
        let mut matrices = std::mem::take(&mut self.matrices);
        matrices.clear();
        matrices.resize(n * joints, DMat3::IDENTITY);
        for j in 0..joints {
            let parent = rig.parents[j];
            let carry = self.carry[j];
            // `DMat3::from_quat` of the parent's world quaternion, made once.
            let parent_world = |matrices: &[DMat3], t: usize| {
                parent.map_or(DMat3::IDENTITY, |p| matrices[t * joints + p])
            };
            evaluated.clear();
            for t in 0..n {
                let c = parent_world(&matrices, t) * carry;
                let w = match rig.aims[j] {
                    None => self.position(t, j).map(|_| c).ok_or(Part::Rule),
                    Some(aim) => orient_in_frame(
                        c,
                        self.position(t, j),
                        aim,
                        rest.ups[j],
                        |x| self.target(t, x),
                        &mut degenerate[j],
                        self.block.numbers[t],
                    ),
                };
                evaluated.push(w.ok());
            }
            let mut previous = self.previous[j];
            if evaluated.iter().all(Option::is_some) {
                // No gap: each frame's world rotation is its own.
                for (t, w) in evaluated.iter().enumerate() {
                    let q = settle(&mut previous, w.unwrap_or(DMat3::IDENTITY));
                    world[t * joints + j] = q;
                    matrices[t * joints + j] = DMat3::from_quat(q);
                }
            } else {
                // A gap is filled in the parent's frame: local rotations
                // `W_parent^T W_j`, interpolated, carried by the parent.
                let local_of = |e: &Evaluation| math::quat(e.parent.transpose() * e.world);
                local.clear();
                local.extend(evaluated.iter().enumerate().map(|(t, w)| {
                    w.map(|w| math::quat(parent_world(&matrices, t).transpose() * w))
                }));
                let before = self.last_evaluated[j].map(|e| (e.time, local_of(&e)));
                fill(
                    &local,
                    &self.block.times,
                    before,
                    math::slerp,
                    DQuat::IDENTITY,
                    |t, l| {
                        let w = evaluated[t]
                            .unwrap_or_else(|| parent_world(&matrices, t) * DMat3::from_quat(l));
                        let q = settle(&mut previous, w);
                        world[t * joints + j] = q;
                        matrices[t * joints + j] = DMat3::from_quat(q);
                    },
                );
            }
            self.previous[j] = previous;
            if let Some(t) = (0..n).rev().find(|&t| evaluated[t].is_some()) {
                self.last_evaluated[j] = evaluated[t].map(|world| Evaluation {
                    time: self.block.times[t],
                    world,
                    parent: parent_world(&matrices, t),
                });
            }
        }
        self.summary.degenerate = degenerate;
        let mut root = std::mem::take(&mut self.root);
        root.clear();
        let mut rule = std::mem::take(&mut self.rule);
        rule.clear();
        rule.extend((0..n).map(|t| self.position(t, 0)));
        fill(
            &rule,
            &self.block.times,
            self.last_root,
            |a, b, s| a.lerp(b, s),
            DVec3::ZERO,
            |_, p| root.push(p),
        );
        if let Some(t) = (0..n).rev().find(|&t| rule[t].is_some()) {
            self.last_root = rule[t].map(|p| (self.block.times[t], p));
        }
        let mut fk = std::mem::take(&mut self.fk);
        self.rule = rule;
        let mut result = Ok(());
        for t in 0..n {
            let w = &world[t * joints..(t + 1) * joints];
            let m = &matrices[t * joints..(t + 1) * joints];
            for j in 0..joints {
                fk[j] = match rig.parents[j] {
                    None => root[t],
                    Some(p) => fk[p] + m[p] * rest.offsets[j],
                };
            }
            self.measure(t, &fk);
            self.summary.frames += 1;
            result = out(&Solved {
                number: self.block.numbers[t],
                time: self.block.times[t],
                world: w,
                matrices: m,
                positions: &fk,
            });
            if result.is_err() {
                break;
            }
        }
        self.world = world;
        self.matrices = matrices;
        self.evaluated = evaluated;
        self.local = local;
        self.root = root;
        self.fk = fk;
        self.block.clear();
        result
    }

    /// The largest `|F - P|` and the stretched bones, of frame `t` of the
    /// block whose positions are `f`.
    fn measure(&mut self, t: usize, f: &[DVec3]) {
        let rig = self.rig;
        let frame = self.block.numbers[t];
        let summary = &mut self.summary;
        for (j, fj) in f.iter().enumerate() {
            let Some(p) = self
                .block
                .positions
                .get(t * rig.len() + j)
                .copied()
                .filter(|p| p.is_finite())
            else {
                continue;
            };
            let distance = fj.distance(p);
            if summary.largest.is_none_or(|l| distance > l.distance) {
                summary.largest = Some(Largest {
                    distance,
                    joint: j,
                    frame,
                });
            }
            let Some(parent) = rig.parents[j] else {
                continue;
            };
            let pp = self.block.positions[t * rig.len() + parent];
            if !pp.is_finite() {
                continue;
            }
            let length = p.distance(pp);
            let rest_length = self.bone_lengths[j];
            let departure = (length - rest_length).abs();
            if departure > 0.2 * rest_length && departure > self.centimetre {
                let s = &mut summary.stretch[j];
                s.frames += 1;
                if s.worst
                    .is_none_or(|(_, worst)| departure > (worst - rest_length).abs())
                {
                    s.worst = Some((frame, length));
                }
            }
        }
    }
}

/// The unit quaternion of the world rotation `w`, its sign the one nearest
/// the joint's `previous` frame's (which it becomes).
fn settle(previous: &mut Option<DQuat>, w: DMat3) -> DQuat {
    let mut q = math::quat(w);
    if previous.is_some_and(|p| p.dot(q) < 0.0) {
        q = -q;
    }
    *previous = Some(q);
    q
}

/// `W_j(t)` of a joint with an aim, or the part that is missing.
fn orient_in_frame(
    carried: DMat3,
    position: Option<DVec3>,
    aim: Target,
    up: Option<Target>,
    at: impl Fn(Target) -> Option<DVec3>,
    degenerate: &mut Degenerate,
    number: i64,
) -> Result<DMat3, Part> {
    let p = position.ok_or(Part::Rule)?;
    let a = at(aim).ok_or(Part::Aim(aim))?;
    let u = match up {
        Some(t) => Some(at(t).ok_or(Part::Up(t))?),
        None => None,
    };
    let mut fell_back = || {
        degenerate.frames += 1;
        degenerate.first.get_or_insert(number);
    };
    let Some(x) = direction(p, a) else {
        fell_back();
        return Ok(carried);
    };
    Ok(match u {
        Some(u) => match frame_from(x, u - p) {
            Some(w) => w,
            None => {
                fell_back();
                swing(carried, x)
            }
        },
        None => swing(carried, x),
    })
}

/// Fills the frames of a block where `values` is `None` from the nearest
/// evaluated frames before (within the block, else `before`: the last
/// evaluated frame before the block, its Time and value) and after
/// (within the block), mixed by time; held at the ends. Calls `put` with
/// each frame's value, in order.
fn fill<T: Copy>(
    values: &[Option<T>],
    times: &[f64],
    before: Option<(f64, T)>,
    mix: impl Fn(T, T, f64) -> T,
    none: T,
    mut put: impl FnMut(usize, T),
) {
    let n = values.len();
    // The nearest evaluated frame at or after each frame, found going
    // backwards: only needed where a frame is missing.
    let mut next: Vec<Option<usize>> = Vec::new();
    if values.iter().any(Option::is_none) {
        next = vec![None; n];
        let mut after = None;
        for t in (0..n).rev() {
            if values[t].is_some() {
                after = Some(t);
            }
            next[t] = after;
        }
    }
    let mut before = before;
    for t in 0..n {
        let value = match values[t] {
            Some(v) => {
                before = Some((times[t], v));
                v
            }
            None => match (before, next[t].and_then(|b| Some((times[b], values[b]?)))) {
                (Some((ta, va)), Some((tb, vb))) => {
                    let s = if tb > ta {
                        ((times[t] - ta) / (tb - ta)).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    mix(va, vb, s)
                }
                (Some((_, va)), None) => va,
                (None, Some((_, vb))) => vb,
                (None, None) => none,
            },
        };
        put(t, value);
    }
}

/// One frame of the motion as the emitters read it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrameOut {
    pub number: i64,
    pub time: f64,
    /// `F_j(t)`.
    pub positions: Vec<DVec3>,
    /// The world quaternion of `W_j(t)` (each joint's sign nearest its
    /// previous frame's).
    pub orientations: Vec<DQuat>,
    /// Maya's `Rot_j(t) = JO_j^T W_parent^T W_j`, XYZ, degrees (empty
    /// unless asked for, see [`Angles`]).
    pub maya: Vec<[f64; 3]>,
    /// BVH's `D_parent^T D_j`, `D_j = W_j R_j^T`, as [x, y, z] degrees
    /// of the order ZXY (empty unless asked for).
    pub bvh: Vec<[f64; 3]>,
}

/// Which Euler angles a consumer reads (each costs time per frame).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Angles {
    pub maya: bool,
    pub bvh: bool,
}

/// Turns finished frames into [`FrameOut`]s, carrying Euler continuity
/// from one frame to the next.
#[derive(Debug)]
pub struct Poser<'a> {
    rig: &'a Rig,
    maya: Vec<Option<[f64; 3]>>,
    bvh: Vec<Option<[f64; 3]>>,
    /// `JO_j^T` and `R_j^T`, once.
    orient_t: Vec<DMat3>,
    rest_t: Vec<DMat3>,
    angles: Angles,
    /// `D_j = W_j R_j^T` of the frame.
    bvh_world: Vec<DMat3>,
    out: FrameOut,
}

impl<'a> Poser<'a> {
    pub fn new(rig: &'a Rig, rest: &'a Rest, angles: Angles) -> Poser<'a> {
        let joints = rig.len();
        Poser {
            rig,
            maya: vec![None; joints],
            bvh: vec![None; joints],
            orient_t: (0..joints)
                .map(|j| rest.joint_orient(rig, j).transpose())
                .collect(),
            rest_t: rest.frames.iter().map(|r| r.transpose()).collect(),
            angles,
            bvh_world: Vec::with_capacity(joints),
            out: FrameOut::default(),
        }
    }

    /// The next frame's positions, quaternions and the angles asked for.
    pub fn pose(&mut self, frame: &Solved<'_>) -> &FrameOut {
        let joints = self.rig.len();
        let out = &mut self.out;
        out.number = frame.number;
        out.time = frame.time;
        out.positions.clear();
        out.positions.extend_from_slice(frame.positions);
        out.orientations.clear();
        out.orientations.extend_from_slice(frame.world);
        out.maya.clear();
        out.bvh.clear();
        let world = frame.matrices;
        if self.angles.bvh {
            // `D_j`, each needed by the joint and by its children.
            self.bvh_world.clear();
            self.bvh_world
                .extend(world.iter().zip(&self.rest_t).map(|(w, r)| *w * *r));
        }
        for j in 0..joints {
            let parent = self.rig.parents[j];
            let wp = parent.map_or(DMat3::IDENTITY, |p| world[p]);
            if self.angles.maya {
                let rot = self.orient_t[j] * wp.transpose() * world[j];
                let m = math::euler_near(Order::Xyz, rot, self.maya[j]);
                self.maya[j] = Some(m);
                out.maya.push(m.map(f64::to_degrees));
            }
            if self.angles.bvh {
                let channel = match parent {
                    Some(p) => self.bvh_world[p].transpose() * self.bvh_world[j],
                    None => self.bvh_world[j],
                };
                let b = math::euler_near(Order::Zxy, channel, self.bvh[j]);
                self.bvh[j] = Some(b);
                out.bvh.push(b.map(f64::to_degrees));
            }
        }
        &self.out
    }
}
