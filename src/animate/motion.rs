//! The frames of an animation: rule positions in, world frames `W_j(t)`
//! out, then forward kinematics and Euler angles frame by frame.
//!
//! The rule positions of every animated frame are recorded (gap
//! interpolation needs the frames after a gap), then [`Recorder::finish`]
//! computes each joint's world rotation in every frame, parents first, and
//! keeps only those (one quaternion per joint and frame) and the root's
//! translation. The emitters walk the result with [`Frames`], which
//! computes positions and Euler angles one frame at a time.

use glam::{DMat3, DQuat, DVec3};

use super::math::{self, direction, frame_from, swing, Order};
use super::rest::Rest;
use super::{Rig, Target};

/// Takes the rule positions of the animated frames, in order.
#[derive(Debug)]
pub struct Recorder<'a> {
    rig: &'a Rig,
    rest: &'a Rest,
    numbers: Vec<i64>,
    times: Vec<f64>,
    /// Frame-major, one per joint; NaN where the rule cannot be evaluated.
    positions: Vec<DVec3>,
    /// Frame-major, one per [`Rig::points`].
    points: Vec<DVec3>,
}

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

/// The animation: per frame, every joint's world rotation and the root's
/// translation.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    pub numbers: Vec<i64>,
    pub times: Vec<f64>,
    /// Frame-major, one per joint; each joint's sign nearest its previous
    /// frame's.
    pub world: Vec<DQuat>,
    /// `F_root(t)`.
    pub root: Vec<DVec3>,
    pub joints: usize,
    pub degenerate: Vec<Degenerate>,
    pub stretch: Vec<Stretch>,
    pub gaps: Vec<Gaps>,
    pub largest: Option<Largest>,
}

impl<'a> Recorder<'a> {
    pub fn new(rig: &'a Rig, rest: &'a Rest) -> Recorder<'a> {
        Recorder {
            rig,
            rest,
            numbers: Vec::new(),
            times: Vec::new(),
            positions: Vec::new(),
            points: Vec::new(),
        }
    }

    /// Records one frame: its Frame#, Time, and the rule positions of the
    /// joints and of the rig's points (`None` where not evaluable).
    pub fn push(
        &mut self,
        number: i64,
        time: f64,
        joints: &[Option<DVec3>],
        points: &[Option<DVec3>],
    ) {
        let missing = DVec3::splat(f64::NAN);
        self.numbers.push(number);
        self.times.push(time);
        for j in 0..self.rig.len() {
            let p = joints.get(j).copied().flatten().filter(|p| p.is_finite());
            self.positions.push(p.unwrap_or(missing));
        }
        for k in 0..self.rig.points.len() {
            let p = points.get(k).copied().flatten().filter(|p| p.is_finite());
            self.points.push(p.unwrap_or(missing));
        }
    }

    pub fn frames(&self) -> usize {
        self.numbers.len()
    }

    /// The world frames of every joint in every frame. `centimetre` is one
    /// centimetre in scene units (for the stretch threshold).
    pub fn finish(self, centimetre: f64) -> Result<Motion, Vec<MotionProblem>> {
        let (rig, rest) = (self.rig, self.rest);
        let n = self.numbers.len();
        let joints = rig.len();
        if n == 0 {
            return Err(vec![MotionProblem::NoFrames]);
        }
        let position = |t: usize, j: usize| {
            let p = self.positions[t * joints + j];
            p.is_finite().then_some(p)
        };
        let target = |t: usize, target: Target| match target {
            Target::Joint(j) => position(t, j),
            Target::Point(k) => {
                let p = self.points[t * rig.points.len() + k];
                p.is_finite().then_some(p)
            }
        };
        let mut world = vec![DQuat::IDENTITY; n * joints];
        let mut degenerate = vec![Degenerate::default(); joints];
        let mut gaps = vec![Gaps::default(); joints];
        let mut problems = Vec::new();
        let mut local: Vec<Option<DQuat>> = vec![None; n];
        for j in 0..joints {
            let parent = rig.parents[j];
            // `R_parent^T R_j`: the rest frame carried by the parent.
            let carry = match parent {
                Some(p) => rest.frames[p].transpose() * rest.frames[j],
                None => rest.frames[j],
            };
            let parent_world = |world: &[DQuat], t: usize| {
                parent.map_or(DMat3::IDENTITY, |p| DMat3::from_quat(world[t * joints + p]))
            };
            let mut first_missing = None;
            for (t, slot) in local.iter_mut().enumerate() {
                let wp = parent_world(&world, t);
                let c = wp * carry;
                let evaluated = match rig.aims[j] {
                    None => position(t, j).map(|_| c).ok_or(Part::Rule),
                    Some(aim) => orient_in_frame(
                        c,
                        position(t, j),
                        aim,
                        rest.ups[j],
                        |x| target(t, x),
                        &mut degenerate[j],
                        self.numbers[t],
                    ),
                };
                *slot = match evaluated {
                    Ok(w) => Some(math::quat(wp.transpose() * w)),
                    Err(part) => {
                        first_missing.get_or_insert(part);
                        gaps[j].frames += 1;
                        gaps[j].first.get_or_insert(self.numbers[t]);
                        None
                    }
                };
            }
            if local.iter().all(Option::is_none) {
                problems.push(MotionProblem::NeverEvaluable {
                    joint: j,
                    part: first_missing.unwrap_or(Part::Rule),
                });
                continue;
            }
            let filled = fill_gaps(&local, &self.times);
            let mut previous: Option<DQuat> = None;
            for (t, l) in filled.into_iter().enumerate() {
                let mut q = math::quat(parent_world(&world, t) * DMat3::from_quat(l));
                if previous.is_some_and(|p| p.dot(q) < 0.0) {
                    q = -q;
                }
                previous = Some(q);
                world[t * joints + j] = q;
            }
        }
        if !problems.is_empty() {
            return Err(problems);
        }
        let root_rule: Vec<Option<DVec3>> = (0..n).map(|t| position(t, 0)).collect();
        let root = fill_translation(&root_rule, &self.times);
        let mut motion = Motion {
            numbers: self.numbers.clone(),
            times: self.times.clone(),
            world,
            root,
            joints,
            degenerate,
            stretch: vec![Stretch::default(); joints],
            gaps,
            largest: None,
        };
        self.measure(&mut motion, centimetre);
        Ok(motion)
    }

    /// The largest `|F - P|` and the stretched bones.
    fn measure(&self, motion: &mut Motion, centimetre: f64) {
        let (rig, rest) = (self.rig, self.rest);
        let joints = rig.len();
        let mut f = vec![DVec3::ZERO; joints];
        for t in 0..motion.numbers.len() {
            motion.positions_into(rig, rest, t, &mut f);
            let frame = motion.numbers[t];
            for (j, fj) in f.iter().enumerate() {
                let Some(p) = Some(self.positions[t * joints + j]).filter(|p| p.is_finite()) else {
                    continue;
                };
                let distance = fj.distance(p);
                if motion.largest.is_none_or(|l| distance > l.distance) {
                    motion.largest = Some(Largest {
                        distance,
                        joint: j,
                        frame,
                    });
                }
                let Some(parent) = rig.parents[j] else {
                    continue;
                };
                let pp = self.positions[t * joints + parent];
                if !pp.is_finite() {
                    continue;
                }
                let length = p.distance(pp);
                let rest_length = rest.offsets[j].length();
                let departure = (length - rest_length).abs();
                if departure > 0.2 * rest_length && departure > centimetre {
                    let s = &mut motion.stretch[j];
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

/// The frames of a gap, from the nearest evaluated frames before and after
/// (slerp by time), held at the ends. At least one frame is `Some`.
fn fill_gaps(local: &[Option<DQuat>], times: &[f64]) -> Vec<DQuat> {
    fill(local, times, math::slerp, DQuat::IDENTITY)
}

fn fill_translation(rule: &[Option<DVec3>], times: &[f64]) -> Vec<DVec3> {
    fill(rule, times, |a, b, s| a.lerp(b, s), DVec3::ZERO)
}

fn fill<T: Copy>(
    values: &[Option<T>],
    times: &[f64],
    mix: impl Fn(T, T, f64) -> T,
    none: T,
) -> Vec<T> {
    let n = values.len();
    // The nearest evaluated frame at or after each frame.
    let mut next: Vec<Option<usize>> = vec![None; n];
    let mut after = None;
    for t in (0..n).rev() {
        if values[t].is_some() {
            after = Some(t);
        }
        next[t] = after;
    }
    let mut before: Option<usize> = None;
    let mut out = Vec::with_capacity(n);
    for t in 0..n {
        let value = match (values[t], before, next[t]) {
            (Some(v), _, _) => {
                before = Some(t);
                v
            }
            (None, Some(a), Some(b)) => {
                let (ta, tb) = (times[a], times[b]);
                let s = if tb > ta {
                    ((times[t] - ta) / (tb - ta)).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                match (values[a], values[b]) {
                    (Some(va), Some(vb)) => mix(va, vb, s),
                    _ => none,
                }
            }
            (None, Some(a), None) => values[a].unwrap_or(none),
            (None, None, Some(b)) => values[b].unwrap_or(none),
            (None, None, None) => none,
        };
        out.push(value);
    }
    out
}

impl Motion {
    pub fn frames(&self) -> usize {
        self.numbers.len()
    }

    /// `W_j(t)` as a matrix.
    pub fn world(&self, t: usize, j: usize) -> DMat3 {
        DMat3::from_quat(self.world[t * self.joints + j])
    }

    /// `F_j(t)` of every joint of frame `t`: `F_root = P_root`,
    /// `F_j = F_parent + W_parent O_j`.
    pub fn positions_into(&self, rig: &Rig, rest: &Rest, t: usize, out: &mut [DVec3]) {
        for j in 0..self.joints.min(out.len()) {
            out[j] = match rig.parents[j] {
                None => self.root[t],
                Some(p) => out[p] + self.world(t, p) * rest.offsets[j],
            };
        }
    }
}

/// One frame of a [`Motion`] as the emitters need it.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameOut {
    pub number: i64,
    pub time: f64,
    /// `F_j(t)`.
    pub positions: Vec<DVec3>,
    /// The world quaternion of `W_j(t)`.
    pub orientations: Vec<DQuat>,
    /// Maya's `Rot_j(t) = JO_j^T W_parent^T W_j`, XYZ, degrees (empty
    /// unless asked for, see [`Frames::only`]).
    pub maya: Vec<[f64; 3]>,
    /// BVH's `D_parent^T D_j`, `D_j = W_j R_j^T`, as [x, y, z] degrees
    /// of the order ZXY (empty unless asked for).
    pub bvh: Vec<[f64; 3]>,
}

/// Walks a motion frame by frame, carrying Euler continuity.
pub struct Frames<'a> {
    motion: &'a Motion,
    rig: &'a Rig,
    rest: &'a Rest,
    next: usize,
    maya: Vec<Option<[f64; 3]>>,
    bvh: Vec<Option<[f64; 3]>>,
    /// `JO_j^T` and `R_j^T`, once.
    orient_t: Vec<DMat3>,
    rest_t: Vec<DMat3>,
    want_maya: bool,
    want_bvh: bool,
}

impl<'a> Frames<'a> {
    pub fn new(motion: &'a Motion, rig: &'a Rig, rest: &'a Rest) -> Frames<'a> {
        let joints = motion.joints;
        Frames {
            motion,
            rig,
            rest,
            next: 0,
            maya: vec![None; joints],
            bvh: vec![None; joints],
            orient_t: (0..joints)
                .map(|j| rest.joint_orient(rig, j).transpose())
                .collect(),
            rest_t: rest.frames.iter().map(|r| r.transpose()).collect(),
            want_maya: true,
            want_bvh: true,
        }
    }

    /// Computes only the angles asked for; the others are left empty in
    /// every [`FrameOut`].
    pub fn only(mut self, maya: bool, bvh: bool) -> Frames<'a> {
        self.want_maya = maya;
        self.want_bvh = bvh;
        self
    }
}

impl Iterator for Frames<'_> {
    type Item = FrameOut;

    fn next(&mut self) -> Option<FrameOut> {
        let t = self.next;
        let motion = self.motion;
        if t >= motion.frames() {
            return None;
        }
        self.next += 1;
        let joints = motion.joints;
        let mut positions = vec![DVec3::ZERO; joints];
        motion.positions_into(self.rig, self.rest, t, &mut positions);
        let world: Vec<DMat3> = (0..joints).map(|j| motion.world(t, j)).collect();
        let mut maya = Vec::with_capacity(joints);
        let mut bvh = Vec::with_capacity(joints);
        for j in 0..joints {
            let parent = self.rig.parents[j];
            let wp = parent.map_or(DMat3::IDENTITY, |p| world[p]);
            if self.want_maya {
                let rot = self.orient_t[j] * wp.transpose() * world[j];
                let m = math::euler_near(Order::Xyz, rot, self.maya[j]);
                self.maya[j] = Some(m);
                maya.push(m.map(f64::to_degrees));
            }
            if self.want_bvh {
                let d = |k: usize| world[k] * self.rest_t[k];
                let channel = match parent {
                    Some(p) => d(p).transpose() * d(j),
                    None => d(j),
                };
                let b = math::euler_near(Order::Zxy, channel, self.bvh[j]);
                self.bvh[j] = Some(b);
                bvh.push(b.map(f64::to_degrees));
            }
        }
        Some(FrameOut {
            number: motion.numbers[t],
            time: motion.times[t],
            positions,
            orientations: (0..joints).map(|j| motion.world[t * joints + j]).collect(),
            maya,
            bvh,
        })
    }
}
