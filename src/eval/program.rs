//! The rules of the animate pass as one flat program: every distinct
//! subexpression of every joint's rule is one instruction, run once per
//! frame into a register of its own, for [`LANES`] frames at a time.
//!
//! The rule trees ([`super::rules`]) are what a diagnostic needs (which
//! markers are missing, where each form is written), and inline each
//! `let` into all of its uses. A long take needs only each joint's value:
//! here a `let` used three times (std/cgm's `thorax_frame`), or the same
//! `avg(LASI, RASI)` written in two rules, is computed once per frame, and
//! frames go through one pass over an array instead of a walk of a tree
//! each.
//!
//! The program computes exactly what [`super::rules::Evaluator`] computes,
//! with the same arithmetic in the same order, so the animate pass gives
//! the values of the rest pose's evaluation bit for bit. The geometry
//! helpers are shared, except that `chord` and `frame`, the costly ones,
//! are written again over arrays of lanes (so that two frames share each
//! square root and division instruction); `tests/frame_program.rs` and the
//! fuzz `build` target hold them to the trees' bits. Only the reason of a failure is dropped: a
//! register knows whether a marker is missing (which an `else` covers) or
//! the value failed otherwise (which it does not), not which marker.
//! Both alternatives of an `else` are computed; with no side effects that
//! changes no value.

use std::collections::HashMap;

use glam::DVec3;

use super::rules::{
    collinear, completed, unit_cross, Axes, FrameRule, Height, Length, Number, Rule, Vector,
    PARALLEL_RATIO,
};
use crate::resolve::ir::{Arith, NumberFunction};

/// What a register holds after a frame ran.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
enum State {
    Known,
    /// A marker it uses is missing in this frame: an `else` may cover it.
    Missing,
    /// It cannot be evaluated (a degenerate form, a joint that failed):
    /// no `else` covers it.
    Failed,
}

/// A register of points and vectors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Vec3(u32);

/// A register of Lengths and Numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct Scalar(u32);

/// A register of frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct FrameReg(u32);

/// One instruction: the register it writes is the next one of its type,
/// numbered in order, so a value is written only after its operands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Op {
    /// A joint's value for the rules that use it: failed unless finite.
    Joint(Vec3),
    /// The operands' registers are `avg_operands[start..start + len]`.
    Avg {
        start: u32,
        len: u32,
    },
    Collinear(Vec3, Vec3, Scalar),
    Lerp(Vec3, Vec3, Scalar),
    Offset(Vec3, [Scalar; 3]),
    Build([Scalar; 3]),
    ElseVec3(Vec3, Vec3),
    Translate(Vec3, Vec3, bool),
    Origin(FrameReg),
    Local(FrameReg, [Scalar; 3]),
    Chord(Vec3, Vec3, Vec3, Scalar),
    Difference(Vec3, Vec3),
    NegateVec3(Vec3),
    SumVec3(Vec3, Vec3, bool),
    Scale(Vec3, Scalar, bool),
    Along(Vec3, Scalar),
    Cross(Vec3, Vec3),
    Axis(FrameReg, u8),
    Component(Vec3, u8),
    NegateScalar(Scalar),
    Arith(Arith, Scalar, Scalar),
    Dist(Vec3, Vec3),
    Function(NumberFunction, Scalar),
    ElseScalar(Scalar, Scalar),
    Frame {
        origin: Vec3,
        first: (u8, Vec3),
        second: (u8, Vec3),
    },
    ElseFrame(FrameReg, FrameReg),
}

/// The frames a program runs at once: each instruction over all of them,
/// so that the frames' independent arithmetic overlaps (one frame's square
/// root in flight behind the next's) and each instruction is dispatched
/// once for them all.
pub const LANES: usize = 32;

/// One register: its value and state in each frame (lane) of a run.
#[derive(Debug, Clone)]
struct Lanes<T> {
    states: [State; LANES],
    values: [T; LANES],
}

/// The registers of one type.
#[derive(Debug, Clone)]
struct Registers<T>(Vec<Lanes<T>>);

impl<T> Default for Registers<T> {
    fn default() -> Self {
        Registers(Vec::new())
    }
}

impl<T: Copy + Default> Registers<T> {
    /// A register holding `value` in every lane (a constant, or the
    /// first value of a computed one).
    fn push(&mut self, value: T, state: State) -> u32 {
        self.0.push(Lanes {
            states: [state; LANES],
            values: [value; LANES],
        });
        (self.0.len() - 1) as u32
    }

    #[inline]
    fn get(&self, r: u32, lane: usize) -> (State, T) {
        match self.0.get(r as usize) {
            Some(lanes) if lane < LANES => (lanes.states[lane], lanes.values[lane]),
            _ => (State::Failed, T::default()),
        }
    }

    #[inline]
    fn set(&mut self, r: u32, lane: usize, out: (State, T)) {
        if let Some(lanes) = self.0.get_mut(r as usize) {
            if lane < LANES {
                lanes.states[lane] = out.0;
                lanes.values[lane] = out.1;
            }
        }
    }
}

impl Axes {
    /// The capture's own axes at its origin: what a frame register holds
    /// before its first run.
    pub const IDENTITY: Axes = Axes {
        origin: DVec3::ZERO,
        axes: [DVec3::X, DVec3::Y, DVec3::Z],
    };
}

impl Default for Axes {
    fn default() -> Axes {
        Axes::IDENTITY
    }
}

/// The compiled program and its registers.
#[derive(Debug, Clone, Default)]
pub struct Program {
    code: Vec<Op>,
    /// The register each instruction writes (of its type's file).
    dests: Vec<u32>,
    avg_operands: Vec<Vec3>,
    vec3: Registers<DVec3>,
    scalar: Registers<f64>,
    frame: Registers<Axes>,
    up: usize,
    /// The marker slots: the first registers of points.
    markers: usize,
}

/// Builds a [`Program`] from compiled rules, one instruction per distinct
/// subexpression.
pub struct Builder {
    program: Program,
    seen: HashMap<Op, u32>,
    /// `Avg` operand lists already stored, to share them.
    avgs: HashMap<Vec<Vec3>, (u32, u32)>,
    literals: HashMap<u64, Scalar>,
    /// The register of each joint's value once its rule is compiled.
    joints: Vec<Option<Vec3>>,
    missing: Vec3,
    failed: Vec3,
}

impl Builder {
    /// A builder for a skeleton of `joints` joints on a capture of
    /// `markers` marker slots (the first registers, which
    /// [`Program::set_marker`] fills), standing along axis `up`.
    pub fn new(joints: usize, markers: usize, up: usize) -> Builder {
        let mut program = Program {
            up,
            markers,
            ..Program::default()
        };
        for _ in 0..markers {
            program.vec3.push(DVec3::ZERO, State::Missing);
        }
        let missing = Vec3(program.vec3.push(DVec3::ZERO, State::Missing));
        let failed = Vec3(program.vec3.push(DVec3::ZERO, State::Failed));
        Builder {
            program,
            seen: HashMap::new(),
            avgs: HashMap::new(),
            literals: HashMap::new(),
            joints: vec![None; joints],
            missing,
            failed,
        }
    }

    /// Compiles the rule of joint `joint`, whose value the rules compiled
    /// after it may use, and returns the register of that value. Joints
    /// must come in evaluation order: a rule using a joint not compiled
    /// yet fails, as the evaluator finds such a joint not evaluated.
    pub fn joint(&mut self, joint: usize, rule: &Rule) -> Vec3 {
        let value = self.point(rule);
        let out = self.emit(Op::Joint(value));
        if let Some(slot) = self.joints.get_mut(joint) {
            *slot = Some(Vec3(out));
        }
        Vec3(out)
    }

    pub fn finish(self) -> Program {
        self.program
    }

    /// Appends `op` unless the same instruction exists; its register.
    fn emit(&mut self, op: Op) -> u32 {
        if let Some(&r) = self.seen.get(&op) {
            return r;
        }
        let dest = match op.writes() {
            File::Scalar => self.program.scalar.push(0.0, State::Failed),
            File::Frame => self.program.frame.push(Axes::default(), State::Failed),
            File::Vec3 => self.program.vec3.push(DVec3::ZERO, State::Failed),
        };
        self.program.code.push(op);
        self.program.dests.push(dest);
        self.seen.insert(op, dest);
        dest
    }

    fn vec3(&mut self, op: Op) -> Vec3 {
        Vec3(self.emit(op))
    }

    fn scalar_op(&mut self, op: Op) -> Scalar {
        Scalar(self.emit(op))
    }

    fn literal(&mut self, value: f64) -> Scalar {
        if let Some(&r) = self.literals.get(&value.to_bits()) {
            return r;
        }
        let r = Scalar(self.program.scalar.push(value, State::Known));
        self.literals.insert(value.to_bits(), r);
        r
    }

    pub fn point(&mut self, rule: &Rule) -> Vec3 {
        match rule {
            Rule::Marker { slot: Some(s), .. } if *s < self.program.markers => Vec3(*s as u32),
            Rule::Marker { .. } => self.missing,
            Rule::Joint(j) => self
                .joints
                .get(*j)
                .copied()
                .flatten()
                .unwrap_or(self.failed),
            Rule::Avg(points) => {
                let operands: Vec<Vec3> = points.iter().map(|p| self.point(p)).collect();
                let (start, len) = match self.avgs.get(&operands) {
                    Some(&range) => range,
                    None => {
                        let start = self.program.avg_operands.len() as u32;
                        self.program.avg_operands.extend_from_slice(&operands);
                        let range = (start, operands.len() as u32);
                        self.avgs.insert(operands, range);
                        range
                    }
                };
                self.vec3(Op::Avg { start, len })
            }
            Rule::Collinear { a, b, at, .. } => {
                let (a, b) = (self.point(a), self.point(b));
                let h = match at {
                    Height::Point(p) => {
                        let p = self.point(p);
                        self.scalar_op(Op::Component(p, self.program.up as u8))
                    }
                    Height::Length(l) => self.length(l),
                };
                self.vec3(Op::Collinear(a, b, h))
            }
            Rule::Lerp { a, b, t } => {
                let (a, b, t) = (self.point(a), self.point(b), self.number(t));
                self.vec3(Op::Lerp(a, b, t))
            }
            Rule::Offset { point, by } => {
                let point = self.point(point);
                let by = self.components(by);
                self.vec3(Op::Offset(point, by))
            }
            Rule::Build(coordinates) => {
                let c = [
                    self.length(&coordinates[0]),
                    self.length(&coordinates[1]),
                    self.length(&coordinates[2]),
                ];
                self.vec3(Op::Build(c))
            }
            Rule::Else { first, fallback } => {
                let (a, b) = (self.point(first), self.point(fallback));
                self.vec3(Op::ElseVec3(a, b))
            }
            Rule::Translate {
                point,
                by,
                subtract,
            } => {
                let (p, v) = (self.point(point), self.vector(by));
                self.vec3(Op::Translate(p, v, *subtract))
            }
            Rule::Origin(frame) => {
                let f = self.frame(frame);
                self.vec3(Op::Origin(f))
            }
            Rule::Local { frame, by } => {
                let f = self.frame(frame);
                let by = self.components(by);
                self.vec3(Op::Local(f, by))
            }
            Rule::Chord {
                marker,
                toward,
                plane,
                depth,
                ..
            } => {
                let (m, t, q) = (self.point(marker), self.point(toward), self.point(plane));
                let d = self.length(depth);
                self.vec3(Op::Chord(m, t, q, d))
            }
        }
    }

    /// `offset`'s and `local`'s `x`, `y`, `z`: 0 where not given, as the
    /// evaluator takes them.
    fn components(&mut self, by: &[Option<Length>; 3]) -> [Scalar; 3] {
        let mut out = [Scalar(0); 3];
        for (slot, l) in out.iter_mut().zip(by) {
            *slot = match l {
                Some(l) => self.length(l),
                None => self.literal(0.0),
            };
        }
        out
    }

    fn length(&mut self, l: &Length) -> Scalar {
        match l {
            Length::Literal(v) => self.literal(*v),
            Length::Component(p, axis) => {
                let p = self.point(p);
                self.scalar_op(Op::Component(p, *axis as u8))
            }
            Length::Negate(l) => {
                let l = self.length(l);
                self.scalar_op(Op::NegateScalar(l))
            }
            Length::Sum { a, b, subtract } => {
                let (a, b) = (self.length(a), self.length(b));
                let op = if *subtract { Arith::Sub } else { Arith::Add };
                self.scalar_op(Op::Arith(op, a, b))
            }
            Length::Scale { length, by, divide } => {
                let (l, n) = (self.length(length), self.number(by));
                let op = if *divide { Arith::Div } else { Arith::Mul };
                self.scalar_op(Op::Arith(op, l, n))
            }
            Length::Dist(a, b) => {
                let (a, b) = (self.point(a), self.point(b));
                self.scalar_op(Op::Dist(a, b))
            }
            Length::Else { first, fallback } => {
                let (a, b) = (self.length(first), self.length(fallback));
                self.scalar_op(Op::ElseScalar(a, b))
            }
        }
    }

    fn number(&mut self, n: &Number) -> Scalar {
        match n {
            Number::Literal(v) => self.literal(*v),
            Number::Negate(n) => {
                let n = self.number(n);
                self.scalar_op(Op::NegateScalar(n))
            }
            Number::Binary { op, a, b } => {
                let (a, b) = (self.number(a), self.number(b));
                self.scalar_op(Op::Arith(*op, a, b))
            }
            Number::Ratio(a, b) => {
                let (a, b) = (self.length(a), self.length(b));
                self.scalar_op(Op::Arith(Arith::Div, a, b))
            }
            Number::Function(function, arg) => {
                let x = self.number(arg);
                self.scalar_op(Op::Function(*function, x))
            }
            Number::Else { first, fallback } => {
                let (a, b) = (self.number(first), self.number(fallback));
                self.scalar_op(Op::ElseScalar(a, b))
            }
        }
    }

    fn vector(&mut self, v: &Vector) -> Vec3 {
        match v {
            Vector::Difference(a, b) => {
                let (a, b) = (self.point(a), self.point(b));
                self.vec3(Op::Difference(a, b))
            }
            Vector::Negate(v) => {
                let v = self.vector(v);
                self.vec3(Op::NegateVec3(v))
            }
            Vector::Sum { a, b, subtract } => {
                let (a, b) = (self.vector(a), self.vector(b));
                self.vec3(Op::SumVec3(a, b, *subtract))
            }
            Vector::Scale { vector, by, divide } => {
                let (v, n) = (self.vector(vector), self.number(by));
                self.vec3(Op::Scale(v, n, *divide))
            }
            Vector::Along { direction, length } => {
                let (d, l) = (self.vector(direction), self.length(length));
                self.vec3(Op::Along(d, l))
            }
            Vector::Cross { a, b, .. } => {
                let (a, b) = (self.vector(a), self.vector(b));
                self.vec3(Op::Cross(a, b))
            }
            Vector::Axis(frame, axis) => {
                let f = self.frame(frame);
                self.vec3(Op::Axis(f, *axis as u8))
            }
            Vector::Else { first, fallback } => {
                let (a, b) = (self.vector(first), self.vector(fallback));
                self.vec3(Op::ElseVec3(a, b))
            }
        }
    }

    fn frame(&mut self, f: &FrameRule) -> FrameReg {
        match f {
            FrameRule::Build {
                origin,
                first,
                second,
                ..
            } => {
                let origin = self.point(origin);
                let v1 = self.vector(&first.1);
                let v2 = self.vector(&second.1);
                FrameReg(self.emit(Op::Frame {
                    origin,
                    first: (first.0 as u8, v1),
                    second: (second.0 as u8, v2),
                }))
            }
            FrameRule::Else { first, fallback } => {
                let (a, b) = (self.frame(first), self.frame(fallback));
                FrameReg(self.emit(Op::ElseFrame(a, b)))
            }
        }
    }
}

/// `A else B`: B when A misses a marker; A otherwise (known or failed).
fn else_of<T>(first: (State, T), fallback: (State, T)) -> (State, T) {
    match first.0 {
        State::Missing => fallback,
        _ => first,
    }
}

impl Program {
    /// The position of marker slot `slot` in lane `lane` of the next run
    /// (`None` where missing).
    pub fn set_marker(&mut self, slot: usize, lane: usize, position: Option<DVec3>) {
        if slot < self.markers {
            let out = position.map_or((State::Missing, DVec3::ZERO), |p| (State::Known, p));
            self.vec3.set(slot as u32, lane, out);
        }
    }

    /// Runs every instruction on the first `lanes` lanes (at most
    /// [`LANES`]), whose markers are set.
    pub fn run(&mut self, lanes: usize) {
        let lanes = lanes.min(LANES);
        for i in 0..self.code.len() {
            let (Some(&op), Some(&dest)) = (self.code.get(i), self.dests.get(i)) else {
                break;
            };
            // An instruction's operands are registers made before the one
            // it writes: those of its own type lie below it.
            let dest = dest as usize;
            let (vec3, scalar, frame) = (&mut self.vec3.0, &mut self.scalar.0, &mut self.frame.0);
            let (avg_operands, up) = (&self.avg_operands[..], self.up);
            match op.writes() {
                File::Vec3 => {
                    let at = dest.min(vec3.len());
                    let (below, rest) = vec3.split_at_mut(at);
                    let view = View {
                        vec3: below,
                        scalar,
                        frame,
                        avg_operands,
                        up,
                    };
                    if let Some(out) = rest.first_mut() {
                        view.vec3_op(op, out, lanes);
                    }
                }
                File::Scalar => {
                    let at = dest.min(scalar.len());
                    let (below, rest) = scalar.split_at_mut(at);
                    let view = View {
                        vec3,
                        scalar: below,
                        frame,
                        avg_operands,
                        up,
                    };
                    if let Some(out) = rest.first_mut() {
                        view.scalar_op(op, out, lanes);
                    }
                }
                File::Frame => {
                    let at = dest.min(frame.len());
                    let (below, rest) = frame.split_at_mut(at);
                    let view = View {
                        vec3,
                        scalar,
                        frame: below,
                        avg_operands,
                        up,
                    };
                    if let Some(out) = rest.first_mut() {
                        view.frame_op(op, out, lanes);
                    }
                }
            }
        }
    }

    /// The value of register `r` in lane `lane` after [`Program::run`]:
    /// `None` unless it was evaluated and is finite.
    pub fn value(&self, r: Vec3, lane: usize) -> Option<DVec3> {
        match self.vec3.get(r.0, lane) {
            (State::Known, p) if p.is_finite() => Some(p),
            _ => None,
        }
    }
}

/// The registers an instruction reads: of its own type only those below
/// the one it writes.
struct View<'a> {
    vec3: &'a [Lanes<DVec3>],
    scalar: &'a [Lanes<f64>],
    frame: &'a [Lanes<Axes>],
    avg_operands: &'a [Vec3],
    up: usize,
}

/// Which registers an instruction writes.
enum File {
    Vec3,
    Scalar,
    Frame,
}

impl Op {
    fn writes(self) -> File {
        match self {
            Op::Component(..)
            | Op::NegateScalar(_)
            | Op::Arith(..)
            | Op::Dist(..)
            | Op::Function(..)
            | Op::ElseScalar(..) => File::Scalar,
            Op::Frame { .. } | Op::ElseFrame(..) => File::Frame,
            _ => File::Vec3,
        }
    }
}

/// What a register the program does not have reads as (never met: an
/// operand is always made before its instruction).
static FAILED_VEC3: Lanes<DVec3> = Lanes {
    states: [State::Failed; LANES],
    values: [DVec3::ZERO; LANES],
};
static FAILED_SCALAR: Lanes<f64> = Lanes {
    states: [State::Failed; LANES],
    values: [0.0; LANES],
};
static FAILED_FRAME: Lanes<Axes> = Lanes {
    states: [State::Failed; LANES],
    values: [Axes::IDENTITY; LANES],
};

/// Lane `lane` of a register.
#[inline(always)]
fn at<T: Copy>(register: &Lanes<T>, lane: usize) -> (State, T) {
    (register.states[lane], register.values[lane])
}

/// Writes `value(lane)` into each of the first `lanes` lanes of `out`.
#[inline(always)]
fn fill<T>(out: &mut Lanes<T>, lanes: usize, value: impl Fn(usize) -> (State, T)) {
    for lane in 0..lanes.min(LANES) {
        let (state, v) = value(lane);
        out.states[lane] = state;
        out.values[lane] = v;
    }
}

// The operations that always have a value, lane by lane without a
// branch: the state is the worst of the operands' states, and the value
// is computed whatever they are (a lane that is not known is never read
// as a value).

#[inline(always)]
fn map1<A: Copy, T>(out: &mut Lanes<T>, lanes: usize, a: &Lanes<A>, f: impl Fn(A) -> T) {
    for l in 0..lanes.min(LANES) {
        out.states[l] = a.states[l];
        out.values[l] = f(a.values[l]);
    }
}

#[inline(always)]
fn map2<A: Copy, B: Copy, T>(
    out: &mut Lanes<T>,
    lanes: usize,
    (a, b): (&Lanes<A>, &Lanes<B>),
    f: impl Fn(A, B) -> T,
) {
    for l in 0..lanes.min(LANES) {
        out.states[l] = a.states[l].max(b.states[l]);
        out.values[l] = f(a.values[l], b.values[l]);
    }
}

#[inline(always)]
fn map3<A: Copy, B: Copy, C: Copy, T>(
    out: &mut Lanes<T>,
    lanes: usize,
    (a, b, c): (&Lanes<A>, &Lanes<B>, &Lanes<C>),
    f: impl Fn(A, B, C) -> T,
) {
    for l in 0..lanes.min(LANES) {
        out.states[l] = a.states[l].max(b.states[l]).max(c.states[l]);
        out.values[l] = f(a.values[l], b.values[l], c.values[l]);
    }
}

/// [`map2`] of a value and the three coordinates of `offset` or `local`.
#[inline(always)]
fn map_along<A: Copy, T>(
    out: &mut Lanes<T>,
    lanes: usize,
    a: &Lanes<A>,
    [x, y, z]: [&Lanes<f64>; 3],
    f: impl Fn(A, DVec3) -> T,
) {
    for l in 0..lanes.min(LANES) {
        let state = x.states[l].max(y.states[l]).max(z.states[l]);
        out.states[l] = a.states[l].max(state);
        out.values[l] = f(
            a.values[l],
            DVec3::new(x.values[l], y.values[l], z.values[l]),
        );
    }
}

// Each instruction is one loop over the lanes: the value of each from its
// operands, the worst of their states unless all are known (an `else`
// chooses instead).
impl View<'_> {
    fn v(&self, r: Vec3) -> &Lanes<DVec3> {
        self.vec3.get(r.0 as usize).unwrap_or(&FAILED_VEC3)
    }

    fn s(&self, r: Scalar) -> &Lanes<f64> {
        self.scalar.get(r.0 as usize).unwrap_or(&FAILED_SCALAR)
    }

    fn f(&self, r: FrameReg) -> &Lanes<Axes> {
        self.frame.get(r.0 as usize).unwrap_or(&FAILED_FRAME)
    }

    /// `offset`'s and `local`'s three coordinates, 0 where not given.
    fn components(&self, c: [Scalar; 3]) -> [&Lanes<f64>; 3] {
        c.map(|r| self.s(r))
    }

    fn vec3_op(&self, op: Op, out: &mut Lanes<DVec3>, lanes: usize) {
        match op {
            Op::Joint(r) => {
                let r = self.v(r);
                fill(out, lanes, |l| match at(r, l) {
                    (State::Known, p) if p.is_finite() => (State::Known, p),
                    _ => (State::Failed, DVec3::ZERO),
                })
            }
            Op::Avg { start, len } => {
                let range = start as usize..(start + len) as usize;
                let operands = self.avg_operands.get(range).unwrap_or(&[]);
                let count = operands.len().max(1) as f64;
                // Summed in the operands' order, as the rule trees sum.
                fill(out, lanes, |_| (State::Known, DVec3::ZERO));
                for &r in operands {
                    let r = self.v(r);
                    for l in 0..lanes.min(LANES) {
                        out.states[l] = out.states[l].max(r.states[l]);
                        out.values[l] += r.values[l];
                    }
                }
                for l in 0..lanes.min(LANES) {
                    out.values[l] /= count;
                }
            }
            Op::Collinear(a, b, h) => {
                let (a, b, h) = (self.v(a), self.v(b), self.s(h));
                fill(out, lanes, |l| {
                    known3(at(a, l), at(b, l), at(h, l), |a, b, h| {
                        collinear(a, b, h, self.up)
                    })
                })
            }
            Op::Lerp(a, b, t) => {
                let operands = (self.v(a), self.v(b), self.s(t));
                map3(out, lanes, operands, |a, b, t| a + t * (b - a))
            }
            Op::Offset(p, by) => {
                let (p, by) = (self.v(p), self.components(by));
                map_along(out, lanes, p, by, |p, shift| p + shift)
            }
            Op::Build(c) => {
                let [x, y, z] = self.components(c);
                map3(out, lanes, (x, y, z), DVec3::new)
            }
            Op::ElseVec3(a, b) => {
                let (a, b) = (self.v(a), self.v(b));
                fill(out, lanes, |l| else_of(at(a, l), at(b, l)))
            }
            Op::Translate(p, by, subtract) => {
                let operands = (self.v(p), self.v(by));
                match subtract {
                    true => map2(out, lanes, operands, |p, by| p - by),
                    false => map2(out, lanes, operands, |p, by| p + by),
                }
            }
            Op::Origin(frame) => map1(out, lanes, self.f(frame), |f| f.origin),
            Op::Local(frame, by) => {
                let (frame, by) = (self.f(frame), self.components(by));
                map_along(out, lanes, frame, by, |f, along| f.at(along))
            }
            Op::Chord(m, t, q, d) => {
                let operands = (self.v(m), self.v(t), self.v(q), self.s(d));
                chord_lanes(out, lanes, operands)
            }
            Op::Difference(a, b) => map2(out, lanes, (self.v(a), self.v(b)), |a, b| a - b),
            Op::NegateVec3(a) => map1(out, lanes, self.v(a), |a| -a),
            Op::SumVec3(a, b, subtract) => {
                let operands = (self.v(a), self.v(b));
                match subtract {
                    true => map2(out, lanes, operands, |a, b| a - b),
                    false => map2(out, lanes, operands, |a, b| a + b),
                }
            }
            Op::Scale(a, n, divide) => {
                let operands = (self.v(a), self.s(n));
                match divide {
                    true => map2(out, lanes, operands, |a, n| a / n),
                    false => map2(out, lanes, operands, |a, n| a * n),
                }
            }
            Op::Along(d, length) => map2(out, lanes, (self.v(d), self.s(length)), |d, length| {
                d * length
            }),
            Op::Cross(a, b) => {
                let (a, b) = (self.v(a), self.v(b));
                fill(out, lanes, |l| known2(at(a, l), at(b, l), unit_cross))
            }
            Op::Axis(frame, axis) => {
                let frame = self.f(frame);
                fill(out, lanes, |l| {
                    known1(at(frame, l), |f| f.axes.get(axis as usize).copied())
                })
            }
            _ => fill(out, lanes, |_| (State::Failed, DVec3::ZERO)),
        }
    }

    fn scalar_op(&self, op: Op, out: &mut Lanes<f64>, lanes: usize) {
        match op {
            Op::Component(p, axis) => {
                let p = self.v(p);
                fill(out, lanes, |l| {
                    known1(at(p, l), |p| p.to_array().get(axis as usize).copied())
                })
            }
            Op::NegateScalar(a) => map1(out, lanes, self.s(a), |a| -a),
            Op::Arith(op, a, b) => {
                let operands = (self.s(a), self.s(b));
                match op {
                    Arith::Add => map2(out, lanes, operands, |a, b| a + b),
                    Arith::Sub => map2(out, lanes, operands, |a, b| a - b),
                    Arith::Mul => map2(out, lanes, operands, |a, b| a * b),
                    Arith::Div => map2(out, lanes, operands, |a, b| a / b),
                }
            }
            Op::Dist(a, b) => map2(out, lanes, (self.v(a), self.v(b)), |a, b| a.distance(b)),
            Op::Function(function, x) => {
                let x = self.s(x);
                match function {
                    NumberFunction::Sin => map1(out, lanes, x, f64::sin),
                    NumberFunction::Cos => map1(out, lanes, x, f64::cos),
                    NumberFunction::Sqrt => map1(out, lanes, x, f64::sqrt),
                }
            }
            Op::ElseScalar(a, b) => {
                let (a, b) = (self.s(a), self.s(b));
                fill(out, lanes, |l| else_of(at(a, l), at(b, l)))
            }
            _ => fill(out, lanes, |_| (State::Failed, 0.0)),
        }
    }

    fn frame_op(&self, op: Op, out: &mut Lanes<Axes>, lanes: usize) {
        match op {
            Op::Frame {
                origin,
                first,
                second,
            } => {
                let (origin, v1, v2) = (self.v(origin), self.v(first.1), self.v(second.1));
                let axes = (usize::from(first.0), usize::from(second.0));
                frame_lanes(out, lanes, (origin, v1, v2), axes)
            }
            Op::ElseFrame(a, b) => {
                let (a, b) = (self.f(a), self.f(b));
                fill(out, lanes, |l| else_of(at(a, l), at(b, l)))
            }
            _ => fill(out, lanes, |_| (State::Failed, Axes::IDENTITY)),
        }
    }
}

/// An operation of known operands; failed when `f` finds no value.
fn known1<A, T: Default>(a: (State, A), f: impl FnOnce(A) -> Option<T>) -> (State, T) {
    match a.0 {
        State::Known => f(a.1).map_or((State::Failed, T::default()), |v| (State::Known, v)),
        state => (state, T::default()),
    }
}

fn known2<A, B, T: Default>(
    a: (State, A),
    b: (State, B),
    f: impl FnOnce(A, B) -> Option<T>,
) -> (State, T) {
    known1((a.0.max(b.0), (a.1, b.1)), |(a, b)| f(a, b))
}

fn known3<A, B, C, T: Default>(
    a: (State, A),
    b: (State, B),
    c: (State, C),
    f: impl FnOnce(A, B, C) -> Option<T>,
) -> (State, T) {
    known1((a.0.max(b.0).max(c.0), (a.1, b.1, c.1)), |(a, b, c)| {
        f(a, b, c)
    })
}

/// The components of one register's lanes, an array each, so that the
/// arithmetic over them can work on several frames per instruction.
struct Columns {
    x: [f64; LANES],
    y: [f64; LANES],
    z: [f64; LANES],
}

impl Columns {
    const ZERO: Columns = Columns {
        x: [0.0; LANES],
        y: [0.0; LANES],
        z: [0.0; LANES],
    };

    fn of(register: &Lanes<DVec3>) -> Columns {
        let mut out = Columns::ZERO;
        for (l, v) in register.values.iter().enumerate() {
            out.x[l] = v.x;
            out.y[l] = v.y;
            out.z[l] = v.z;
        }
        out
    }
}

/// `(a.x * b.x + a.y * b.y) + a.z * b.z`, in `DVec3::dot`'s order.
#[inline(always)]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] * b[0]) + (a[1] * b[1]) + (a[2] * b[2])
}

/// [`super::rules::chord`] on every lane: its arithmetic, operation for
/// operation in the same order, over arrays and without a branch, so that
/// the square roots and divisions of two frames go through one
/// instruction; a lane whose chord has no point is failed.
/// `tests/frame_program.rs` holds the two to the same bits.
// The lane loops index several arrays by the lane: a counted loop over
// them is what the compiler turns into instructions on two frames.
#[allow(clippy::needless_range_loop)]
fn chord_lanes(
    out: &mut Lanes<DVec3>,
    lanes: usize,
    (m, t, q, d): (&Lanes<DVec3>, &Lanes<DVec3>, &Lanes<DVec3>, &Lanes<f64>),
) {
    let (mc, tc, qc) = (Columns::of(m), Columns::of(t), Columns::of(q));
    let mut result = Columns::ZERO;
    let mut has_point = [false; LANES];
    for l in 0..LANES {
        let (mx, my, mz) = (mc.x[l], mc.y[l], mc.z[l]);
        let depth = d.values[l];
        let v = [tc.x[l] - mx, tc.y[l] - my, tc.z[l] - mz];
        let distance = dot(v, v).sqrt();
        let e = [v[0] / distance, v[1] / distance, v[2] / distance];
        let w = [qc.x[l] - mx, qc.y[l] - my, qc.z[l] - mz];
        let along = dot(w, e);
        let off = [
            w[0] - along * e[0],
            w[1] - along * e[1],
            w[2] - along * e[2],
        ];
        let off_line = dot(off, off).sqrt();
        has_point[l] = distance > depth.abs()
            && off_line * off_line > PARALLEL_RATIO * PARALLEL_RATIO * dot(w, w);
        let n = [off[0] / off_line, off[1] / off_line, off[2] / off_line];
        let ratio = depth / distance;
        let toward = depth * depth / distance;
        let aside = depth * (1.0 - ratio * ratio).sqrt();
        result.x[l] = (mx + toward * e[0]) - aside * n[0];
        result.y[l] = (my + toward * e[1]) - aside * n[1];
        result.z[l] = (mz + toward * e[2]) - aside * n[2];
    }
    for l in 0..lanes.min(LANES) {
        let state = m.states[l]
            .max(t.states[l])
            .max(q.states[l])
            .max(d.states[l]);
        out.states[l] = match state {
            State::Known if !has_point[l] => State::Failed,
            state => state,
        };
        out.values[l] = DVec3::new(result.x[l], result.y[l], result.z[l]);
    }
}

/// [`super::rules::orthonormal`] on every lane, as [`chord_lanes`] is
/// `chord`: the normalisations over arrays, then each lane's axes
/// completed; a lane whose vectors are zero or parallel is failed.
// The lane loops index several arrays by the lane: a counted loop over
// them is what the compiler turns into instructions on two frames.
#[allow(clippy::needless_range_loop)]
fn frame_lanes(
    out: &mut Lanes<Axes>,
    lanes: usize,
    (origin, v1, v2): (&Lanes<DVec3>, &Lanes<DVec3>, &Lanes<DVec3>),
    (i1, i2): (usize, usize),
) {
    let (a, b) = (Columns::of(v1), Columns::of(v2));
    let mut e1 = Columns::ZERO;
    let mut e2 = Columns::ZERO;
    let mut spans = [false; LANES];
    for l in 0..LANES {
        let v = [a.x[l], a.y[l], a.z[l]];
        let u = [b.x[l], b.y[l], b.z[l]];
        let l1 = dot(v, v).sqrt();
        let bound = PARALLEL_RATIO * PARALLEL_RATIO * dot(v, v) * dot(u, u);
        // `v x u` as `DVec3::cross` writes it.
        let c = [
            v[1] * u[2] - u[1] * v[2],
            v[2] * u[0] - u[2] * v[0],
            v[0] * u[1] - u[0] * v[1],
        ];
        spans[l] = l1 > 0.0 && dot(c, c) > bound;
        let first = [v[0] / l1, v[1] / l1, v[2] / l1];
        let along = dot(u, first);
        let w = [
            u[0] - along * first[0],
            u[1] - along * first[1],
            u[2] - along * first[2],
        ];
        let length = dot(w, w).sqrt();
        e1.x[l] = first[0];
        e1.y[l] = first[1];
        e1.z[l] = first[2];
        e2.x[l] = w[0] / length;
        e2.y[l] = w[1] / length;
        e2.z[l] = w[2] / length;
    }
    let axes_exist = i1 != i2 && i1 <= 2 && i2 <= 2;
    for l in 0..lanes.min(LANES) {
        let state = origin.states[l].max(v1.states[l]).max(v2.states[l]);
        out.states[l] = match state {
            State::Known if !(spans[l] && axes_exist) => State::Failed,
            state => state,
        };
        let first = DVec3::new(e1.x[l], e1.y[l], e1.z[l]);
        let second = DVec3::new(e2.x[l], e2.y[l], e2.z[l]);
        out.values[l] = Axes {
            origin: origin.values[l],
            axes: completed(i1, first, i2, second),
        };
    }
}
