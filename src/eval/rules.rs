//! Rules compiled for evaluation: marker names replaced by slots (looked
//! up once, not per frame), length literals converted to the capture's
//! unit, and the evaluation of one frame's cells.

use std::collections::HashMap;

use glam::DVec3;

use crate::resolve::ir;
use crate::source::Span;

/// The value of one needed marker in the frame being evaluated.
pub type Cells = [Option<DVec3>];

/// A rule (a Point) with markers as slots.
#[derive(Debug, Clone)]
pub enum Rule {
    /// `slot` is `None` when the capture lacks the marker: it is missing in
    /// every frame (an `else` may still cover it).
    Marker {
        slot: Option<usize>,
        name: String,
        span: Span,
    },
    Joint(usize),
    Avg(Vec<Rule>),
    Collinear {
        a: Box<Rule>,
        b: Box<Rule>,
        at: Height,
        span: Span,
    },
    Lerp {
        a: Box<Rule>,
        b: Box<Rule>,
        t: Number,
    },
    Offset {
        point: Box<Rule>,
        by: [Option<Length>; 3],
    },
    Build([Length; 3]),
    Else {
        first: Box<Rule>,
        fallback: Box<Rule>,
    },
    /// `P + V` or, with `subtract`, `P - V`.
    Translate {
        point: Box<Rule>,
        by: Box<Vector>,
        subtract: bool,
    },
    Origin(Box<FrameRule>),
    Local {
        frame: Box<FrameRule>,
        by: [Option<Length>; 3],
    },
    Chord {
        marker: Box<Rule>,
        toward: Box<Rule>,
        plane: Box<Rule>,
        depth: Length,
        span: Span,
    },
}

#[derive(Debug, Clone)]
pub enum Height {
    Point(Box<Rule>),
    Length(Length),
}

/// A Length, in the capture's unit.
#[derive(Debug, Clone)]
pub enum Length {
    Literal(f64),
    Component(Box<Rule>, usize),
    Negate(Box<Length>),
    Sum {
        a: Box<Length>,
        b: Box<Length>,
        subtract: bool,
    },
    Scale {
        length: Box<Length>,
        by: Number,
        divide: bool,
    },
    Dist(Box<Rule>, Box<Rule>),
    Else {
        first: Box<Length>,
        fallback: Box<Length>,
    },
}

#[derive(Debug, Clone)]
pub enum Number {
    Literal(f64),
    Negate(Box<Number>),
    Binary {
        op: ir::Arith,
        a: Box<Number>,
        b: Box<Number>,
    },
    Ratio(Box<Length>, Box<Length>),
    Function(ir::NumberFunction, Box<Number>),
    Else {
        first: Box<Number>,
        fallback: Box<Number>,
    },
}

/// A Vector or a Direction, in the capture's unit.
#[derive(Debug, Clone)]
pub enum Vector {
    Difference(Box<Rule>, Box<Rule>),
    Negate(Box<Vector>),
    Sum {
        a: Box<Vector>,
        b: Box<Vector>,
        subtract: bool,
    },
    Scale {
        vector: Box<Vector>,
        by: Number,
        divide: bool,
    },
    Along {
        direction: Box<Vector>,
        length: Box<Length>,
    },
    Cross {
        a: Box<Vector>,
        b: Box<Vector>,
        span: Span,
    },
    Axis(Box<FrameRule>, usize),
    Else {
        first: Box<Vector>,
        fallback: Box<Vector>,
    },
}

#[derive(Debug, Clone)]
pub enum FrameRule {
    /// The axes by index (0 x, 1 y, 2 z), the first kept exactly.
    Build {
        origin: Box<Rule>,
        first: (usize, Box<Vector>),
        second: (usize, Box<Vector>),
        span: Span,
    },
    Else {
        first: Box<FrameRule>,
        fallback: Box<FrameRule>,
    },
}

/// A frame's value: its origin and its three unit axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axes {
    pub origin: DVec3,
    pub axes: [DVec3; 3],
}

impl Axes {
    /// The point `along` (x, y, z in the frame's axes) from the origin.
    pub fn at(&self, along: DVec3) -> DVec3 {
        self.origin + along.x * self.axes[0] + along.y * self.axes[1] + along.z * self.axes[2]
    }
}

/// Why a rule could not be evaluated in a frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// These marker uses are missing (every alternative tried).
    Missing(Vec<MissingUse>),
    /// `collinear` whose two points are at (nearly) the same height.
    Degenerate { span: Span, a: DVec3, b: DVec3 },
    /// `frame` whose first axis is zero or whose axes are parallel: the
    /// lengths of the two axis vectors (capture units).
    DegenerateFrame { span: Span, first: f64, second: f64 },
    /// `cross` of parallel vectors: their lengths.
    ParallelCross { span: Span, a: f64, b: f64 },
    /// `chord` whose |depth| is not below the marker's distance to the
    /// joint (capture units).
    ImpossibleChord {
        span: Span,
        depth: f64,
        distance: f64,
    },
    /// `chord` whose plane point lies on the line from the marker to the
    /// joint: its distance from that line.
    DegenerateChord { span: Span, off_line: f64 },
    /// A joint this rule uses could not be evaluated (reported there).
    Upstream,
}

impl Failure {
    /// Where the form that failed is written, for the frame failures.
    pub fn form_span(&self) -> Option<Span> {
        match self {
            Failure::Degenerate { span, .. }
            | Failure::DegenerateFrame { span, .. }
            | Failure::ParallelCross { span, .. }
            | Failure::ImpossibleChord { span, .. }
            | Failure::DegenerateChord { span, .. } => Some(*span),
            Failure::Missing(_) | Failure::Upstream => None,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct MissingUse {
    pub slot: Option<usize>,
    pub name: String,
    pub span: Span,
}

/// How well a frame serves a rule, for choosing the default frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Usable {
    /// A marker the rule needs is missing.
    No,
    /// Usable, but a marker it would use is exactly at the origin.
    AtOrigin,
    Clean,
}

/// Converts IR rules into slot form. A `let` is compiled into each of its
/// uses (resolve bounds what that expands to, E0235), so that evaluating a
/// frame needs no slot per `let`; a parameter becomes its value.
pub struct Compiler<'a> {
    pub slots: &'a HashMap<String, usize>,
    /// Capture units per millimetre.
    pub per_mm: f64,
    pub up: usize,
    pub lets: &'a [ir::Let],
    /// Each parameter's value: millimetres for a Length, the number for a
    /// Number.
    pub params: &'a [f64],
}

impl Compiler<'_> {
    pub fn point(&self, p: &ir::Point) -> Rule {
        match p {
            ir::Point::Marker { name, span } => Rule::Marker {
                slot: self.slots.get(name).copied(),
                name: name.clone(),
                span: *span,
            },
            ir::Point::Joint { joint, .. } => Rule::Joint(joint.index()),
            ir::Point::Avg { points, .. } => {
                Rule::Avg(points.iter().map(|p| self.point(p)).collect())
            }
            ir::Point::Collinear { a, b, at, span } => Rule::Collinear {
                a: Box::new(self.point(a)),
                b: Box::new(self.point(b)),
                at: match at {
                    ir::Height::Point(p) => Height::Point(Box::new(self.point(p))),
                    ir::Height::Length(l) => Height::Length(self.length(l)),
                },
                span: *span,
            },
            ir::Point::Lerp { a, b, t, .. } => Rule::Lerp {
                a: Box::new(self.point(a)),
                b: Box::new(self.point(b)),
                t: self.number(t),
            },
            ir::Point::Offset { point, by, .. } => Rule::Offset {
                point: Box::new(self.point(point)),
                by: by.each_ref().map(|l| l.as_ref().map(|l| self.length(l))),
            },
            ir::Point::Build { coordinates, .. } => {
                Rule::Build(coordinates.each_ref().map(|l| self.length(l)))
            }
            ir::Point::Else {
                first, fallback, ..
            } => Rule::Else {
                first: Box::new(self.point(first)),
                fallback: Box::new(self.point(fallback)),
            },
            ir::Point::Let { id, span } => match self.let_value(*id) {
                Some(ir::Value::Point(p)) => self.point(p),
                _ => self.broken(*span),
            },
            ir::Point::Translate { op, point, by, .. } => Rule::Translate {
                point: Box::new(self.point(point)),
                by: Box::new(self.vector(by)),
                subtract: *op == ir::Arith::Sub,
            },
            ir::Point::Origin { frame, .. } => Rule::Origin(Box::new(self.frame(frame))),
            ir::Point::Local { frame, by, .. } => Rule::Local {
                frame: Box::new(self.frame(frame)),
                by: by.each_ref().map(|l| l.as_ref().map(|l| self.length(l))),
            },
            ir::Point::Chord {
                marker,
                toward,
                plane,
                depth,
                span,
            } => Rule::Chord {
                marker: Box::new(self.point(marker)),
                toward: Box::new(self.point(toward)),
                plane: Box::new(self.point(plane)),
                depth: self.length(depth),
                span: *span,
            },
        }
    }

    fn let_value(&self, id: ir::LetId) -> Option<&ir::Value> {
        self.lets.get(id.index()).map(|l| &l.value)
    }

    /// A point for a `let` of another type: resolve never builds one, so
    /// this only keeps the compiler total (a marker no capture has).
    fn broken(&self, span: Span) -> Rule {
        Rule::Marker {
            slot: None,
            name: String::new(),
            span,
        }
    }

    fn param(&self, id: ir::ParamId) -> f64 {
        self.params.get(id.index()).copied().unwrap_or(f64::NAN)
    }

    pub fn length(&self, l: &ir::Length) -> Length {
        fold_length(self.length_node(l))
    }

    fn length_node(&self, l: &ir::Length) -> Length {
        match l {
            ir::Length::Literal { millimetres, .. } => Length::Literal(millimetres * self.per_mm),
            ir::Length::Component { point, axis, .. } => {
                Length::Component(Box::new(self.point(point)), axis.index())
            }
            ir::Length::Up { point, .. } => Length::Component(Box::new(self.point(point)), self.up),
            ir::Length::Param { param, .. } => Length::Literal(self.param(*param) * self.per_mm),
            ir::Length::Let { id, span } => match self.let_value(*id) {
                Some(ir::Value::Length(l)) => self.length(l),
                _ => Length::Component(Box::new(self.broken(*span)), 0),
            },
            ir::Length::Negate { operand, .. } => Length::Negate(Box::new(self.length(operand))),
            ir::Length::Sum { op, a, b, .. } => Length::Sum {
                a: Box::new(self.length(a)),
                b: Box::new(self.length(b)),
                subtract: *op == ir::Arith::Sub,
            },
            ir::Length::Scale { op, length, by, .. } => Length::Scale {
                length: Box::new(self.length(length)),
                by: self.number(by),
                divide: *op == ir::Arith::Div,
            },
            ir::Length::Dist { a, b, .. } => {
                Length::Dist(Box::new(self.point(a)), Box::new(self.point(b)))
            }
            ir::Length::Else {
                first, fallback, ..
            } => Length::Else {
                first: Box::new(self.length(first)),
                fallback: Box::new(self.length(fallback)),
            },
        }
    }

    pub fn number(&self, n: &ir::Number) -> Number {
        fold_number(self.number_node(n))
    }

    fn number_node(&self, n: &ir::Number) -> Number {
        match n {
            ir::Number::Literal { value, .. } => Number::Literal(*value),
            ir::Number::Param { param, .. } => Number::Literal(self.param(*param)),
            ir::Number::Let { id, span } => match self.let_value(*id) {
                Some(ir::Value::Number(n)) => self.number(n),
                _ => Number::Ratio(
                    Box::new(Length::Component(Box::new(self.broken(*span)), 0)),
                    Box::new(Length::Literal(1.0)),
                ),
            },
            ir::Number::Negate { operand, .. } => Number::Negate(Box::new(self.number(operand))),
            ir::Number::Binary { op, a, b, .. } => Number::Binary {
                op: *op,
                a: Box::new(self.number(a)),
                b: Box::new(self.number(b)),
            },
            ir::Number::Ratio { a, b, .. } => {
                Number::Ratio(Box::new(self.length(a)), Box::new(self.length(b)))
            }
            ir::Number::Function { function, arg, .. } => {
                Number::Function(*function, Box::new(self.number(arg)))
            }
            ir::Number::Else {
                first, fallback, ..
            } => Number::Else {
                first: Box::new(self.number(first)),
                fallback: Box::new(self.number(fallback)),
            },
        }
    }

    pub fn vector(&self, v: &ir::Vector) -> Vector {
        match v {
            ir::Vector::Let { id, span } => match self.let_value(*id) {
                Some(ir::Value::Vector(v) | ir::Value::Direction(v)) => self.vector(v),
                _ => Vector::Difference(Box::new(self.broken(*span)), Box::new(self.broken(*span))),
            },
            ir::Vector::Difference { a, b, .. } => {
                Vector::Difference(Box::new(self.point(a)), Box::new(self.point(b)))
            }
            ir::Vector::Negate { operand, .. } => Vector::Negate(Box::new(self.vector(operand))),
            ir::Vector::Sum { op, a, b, .. } => Vector::Sum {
                a: Box::new(self.vector(a)),
                b: Box::new(self.vector(b)),
                subtract: *op == ir::Arith::Sub,
            },
            ir::Vector::Scale { op, vector, by, .. } => Vector::Scale {
                vector: Box::new(self.vector(vector)),
                by: self.number(by),
                divide: *op == ir::Arith::Div,
            },
            ir::Vector::Along {
                direction, length, ..
            } => Vector::Along {
                direction: Box::new(self.vector(direction)),
                length: Box::new(self.length(length)),
            },
            ir::Vector::Cross { a, b, span } => Vector::Cross {
                a: Box::new(self.vector(a)),
                b: Box::new(self.vector(b)),
                span: *span,
            },
            ir::Vector::Axis { frame, axis, .. } => {
                Vector::Axis(Box::new(self.frame(frame)), axis.index())
            }
            ir::Vector::Else {
                first, fallback, ..
            } => Vector::Else {
                first: Box::new(self.vector(first)),
                fallback: Box::new(self.vector(fallback)),
            },
        }
    }

    pub fn frame(&self, f: &ir::Frame) -> FrameRule {
        match f {
            ir::Frame::Let { id, span } => match self.let_value(*id) {
                Some(ir::Value::Frame(f)) => self.frame(f),
                _ => FrameRule::Build {
                    origin: Box::new(self.broken(*span)),
                    first: (
                        0,
                        Box::new(Vector::Difference(
                            Box::new(self.broken(*span)),
                            Box::new(self.broken(*span)),
                        )),
                    ),
                    second: (
                        1,
                        Box::new(Vector::Difference(
                            Box::new(self.broken(*span)),
                            Box::new(self.broken(*span)),
                        )),
                    ),
                    span: *span,
                },
            },
            ir::Frame::Build {
                origin,
                first,
                second,
                span,
            } => FrameRule::Build {
                origin: Box::new(self.point(origin)),
                first: (first.0.index(), Box::new(self.vector(&first.1))),
                second: (second.0.index(), Box::new(self.vector(&second.1))),
                span: *span,
            },
            ir::Frame::Else {
                first, fallback, ..
            } => FrameRule::Else {
                first: Box::new(self.frame(first)),
                fallback: Box::new(self.frame(fallback)),
            },
        }
    }

    /// A value of any type, compiled (for a parameter's default).
    pub fn value(&self, value: &ir::Value) -> Compiled {
        match value {
            ir::Value::Number(n) => Compiled::Number(self.number(n)),
            ir::Value::Length(l) => Compiled::Length(self.length(l)),
            ir::Value::Point(p) => Compiled::Point(self.point(p)),
            ir::Value::Vector(v) | ir::Value::Direction(v) => Compiled::Vector(self.vector(v)),
            ir::Value::Frame(f) => Compiled::Frame(self.frame(f)),
        }
    }
}

/// A compiled value of any type.
#[derive(Debug, Clone)]
pub enum Compiled {
    Number(Number),
    Length(Length),
    Point(Rule),
    Vector(Vector),
    Frame(FrameRule),
}

impl Compiled {
    /// A point rule that needs exactly the markers this value needs (for
    /// choosing a pose where a default can be evaluated): the value inside
    /// a point built around it.
    pub fn as_point(self) -> Rule {
        let zero = || Length::Literal(0.0);
        match self {
            Compiled::Point(p) => p,
            Compiled::Length(l) => Rule::Build([l, zero(), zero()]),
            Compiled::Number(n) => Rule::Build([
                Length::Scale {
                    length: Box::new(Length::Literal(1.0)),
                    by: n,
                    divide: false,
                },
                zero(),
                zero(),
            ]),
            Compiled::Vector(v) => Rule::Translate {
                point: Box::new(Rule::Build([zero(), zero(), zero()])),
                by: Box::new(v),
                subtract: false,
            },
            Compiled::Frame(f) => Rule::Origin(Box::new(f)),
        }
    }
}

/// `|A.up - B.up|` below this fraction of `|B - A|` makes `collinear`
/// degenerate: the line is (nearly) horizontal, and a tiny height change
/// would throw the point far along it.
pub const DEGENERATE_RATIO: f64 = 1e-6;

/// Evaluates rules against one frame's cells.
/// A Length whose operands are all literals (parameters, constants, `sin`
/// of one), as its value: computed once when the rules are compiled
/// instead of in every frame. Inlined `let`s repeat such formulas in each
/// of their uses (`std/cgm`'s hip regression in both hips); folding
/// bottom-up makes a whole constant subtree one literal. The value is the
/// evaluator's own arithmetic, so it is the one a frame would compute.
fn fold_length(node: Length) -> Length {
    let literal = |l: &Length| matches!(l, Length::Literal(_));
    let constant = match &node {
        Length::Negate(l) => literal(l),
        Length::Sum { a, b, .. } => literal(a) && literal(b),
        Length::Scale { length, by, .. } => literal(length) && matches!(by, Number::Literal(_)),
        _ => false,
    };
    match constant.then(|| Evaluator::CONSTANT.length(&node)) {
        Some(Ok(value)) => Length::Literal(value),
        _ => node,
    }
}

/// [`fold_length`] for a Number.
fn fold_number(node: Number) -> Number {
    let literal = |n: &Number| matches!(n, Number::Literal(_));
    let length = |l: &Length| matches!(l, Length::Literal(_));
    let constant = match &node {
        Number::Negate(n) | Number::Function(_, n) => literal(n),
        Number::Binary { a, b, .. } => literal(a) && literal(b),
        Number::Ratio(a, b) => length(a) && length(b),
        _ => false,
    };
    match constant.then(|| Evaluator::CONSTANT.number(&node)) {
        Some(Ok(value)) => Number::Literal(value),
        _ => node,
    }
}

pub struct Evaluator<'a> {
    pub cells: &'a Cells,
    /// Positions of joints evaluated so far (`None`: not evaluated or
    /// failed).
    pub joints: &'a [Option<DVec3>],
    pub up: usize,
}

/// Two vectors are parallel when their cross product is within this
/// fraction of the product of their lengths (`frame`, `cross`), and a
/// chord's plane point is on the line when its distance from it is within
/// this fraction of its distance from the marker.
pub const PARALLEL_RATIO: f64 = 1e-9;

impl Evaluator<'static> {
    /// An evaluator of expressions that read no capture cell and no joint.
    const CONSTANT: Evaluator<'static> = Evaluator {
        cells: &[],
        joints: &[],
        up: 1,
    };
}

impl Evaluator<'_> {
    pub fn point(&self, rule: &Rule) -> Result<DVec3, Failure> {
        match rule {
            Rule::Marker { slot, name, span } => slot
                .and_then(|s| self.cells.get(s).copied().flatten())
                .ok_or_else(|| {
                    Failure::Missing(vec![MissingUse {
                        slot: *slot,
                        name: name.clone(),
                        span: *span,
                    }])
                }),
            Rule::Joint(j) => self
                .joints
                .get(*j)
                .copied()
                .flatten()
                .ok_or(Failure::Upstream),
            Rule::Avg(points) => {
                let mut missing = Vec::new();
                let mut sum = DVec3::ZERO;
                for p in points {
                    if let Some(v) = keep(self.point(p), &mut missing)? {
                        sum += v;
                    }
                }
                complete(missing)?;
                Ok(sum / points.len().max(1) as f64)
            }
            Rule::Collinear { a, b, at, span } => {
                let mut missing = Vec::new();
                let a = keep(self.point(a), &mut missing)?;
                let b = keep(self.point(b), &mut missing)?;
                let h = match at {
                    Height::Point(p) => self.point(p).map(|p| p[self.up]),
                    Height::Length(l) => self.length(l),
                };
                let h = keep(h, &mut missing)?;
                complete(missing)?;
                let (Some(a), Some(b), Some(h)) = (a, b, h) else {
                    return Err(Failure::Upstream);
                };
                collinear(a, b, h, self.up).ok_or(Failure::Degenerate { span: *span, a, b })
            }
            Rule::Lerp { a, b, t } => {
                let mut missing = Vec::new();
                let a = keep(self.point(a), &mut missing)?;
                let b = keep(self.point(b), &mut missing)?;
                let t = keep(self.number(t), &mut missing)?;
                complete(missing)?;
                let (Some(a), Some(b), Some(t)) = (a, b, t) else {
                    return Err(Failure::Upstream);
                };
                Ok(a + t * (b - a))
            }
            Rule::Offset { point, by } => {
                let mut missing = Vec::new();
                let base = keep(self.point(point), &mut missing)?;
                let shift = self.components(by, &mut missing)?;
                complete(missing)?;
                base.map(|p| p + shift).ok_or(Failure::Upstream)
            }
            Rule::Build(coordinates) => {
                let mut missing = Vec::new();
                let mut out = DVec3::ZERO;
                for (axis, l) in coordinates.iter().enumerate() {
                    out[axis] = keep(self.length(l), &mut missing)?.unwrap_or(0.0);
                }
                complete(missing)?;
                Ok(out)
            }
            Rule::Else { first, fallback } => else_of(self.point(first), || self.point(fallback)),
            Rule::Translate {
                point,
                by,
                subtract,
            } => {
                let (p, v) = both(self.point(point), self.vector(by))?;
                Ok(if *subtract { p - v } else { p + v })
            }
            Rule::Origin(frame) => Ok(self.frame(frame)?.origin),
            Rule::Local { frame, by } => {
                let mut missing = Vec::new();
                let frame = keep(self.frame(frame), &mut missing)?;
                let along = self.components(by, &mut missing)?;
                complete(missing)?;
                Ok(frame.ok_or(Failure::Upstream)?.at(along))
            }
            Rule::Chord {
                marker,
                toward,
                plane,
                depth,
                span,
            } => {
                let mut missing = Vec::new();
                let m = keep(self.point(marker), &mut missing)?;
                let t = keep(self.point(toward), &mut missing)?;
                let q = keep(self.point(plane), &mut missing)?;
                let d = keep(self.length(depth), &mut missing)?;
                complete(missing)?;
                let (Some(m), Some(t), Some(q), Some(d)) = (m, t, q, d) else {
                    return Err(Failure::Upstream);
                };
                chord(m, t, q, d).map_err(|problem| match problem {
                    ChordProblem::Impossible { distance } => Failure::ImpossibleChord {
                        span: *span,
                        depth: d,
                        distance,
                    },
                    ChordProblem::Degenerate { off_line } => Failure::DegenerateChord {
                        span: *span,
                        off_line,
                    },
                })
            }
        }
    }

    /// `offset`'s and `local`'s `x`, `y`, `z` (0 where not given).
    fn components(
        &self,
        by: &[Option<Length>; 3],
        missing: &mut Vec<MissingUse>,
    ) -> Result<DVec3, Failure> {
        let mut out = DVec3::ZERO;
        for (axis, l) in by.iter().enumerate() {
            if let Some(l) = l {
                out[axis] = keep(self.length(l), missing)?.unwrap_or(0.0);
            }
        }
        Ok(out)
    }

    pub fn length(&self, l: &Length) -> Result<f64, Failure> {
        match l {
            Length::Literal(v) => Ok(*v),
            Length::Component(p, axis) => Ok(self.point(p)?[*axis]),
            Length::Negate(l) => Ok(-self.length(l)?),
            Length::Sum { a, b, subtract } => {
                let (a, b) = both(self.length(a), self.length(b))?;
                Ok(if *subtract { a - b } else { a + b })
            }
            Length::Scale { length, by, divide } => {
                let (l, n) = both(self.length(length), self.number(by))?;
                Ok(if *divide { l / n } else { l * n })
            }
            Length::Dist(a, b) => {
                let (a, b) = both(self.point(a), self.point(b))?;
                Ok(a.distance(b))
            }
            Length::Else { first, fallback } => {
                else_of(self.length(first), || self.length(fallback))
            }
        }
    }

    pub fn number(&self, n: &Number) -> Result<f64, Failure> {
        match n {
            Number::Literal(v) => Ok(*v),
            Number::Negate(n) => Ok(-self.number(n)?),
            Number::Binary { op, a, b } => {
                let (a, b) = both(self.number(a), self.number(b))?;
                Ok(match op {
                    ir::Arith::Add => a + b,
                    ir::Arith::Sub => a - b,
                    ir::Arith::Mul => a * b,
                    ir::Arith::Div => a / b,
                })
            }
            Number::Ratio(a, b) => {
                let (a, b) = both(self.length(a), self.length(b))?;
                Ok(a / b)
            }
            Number::Function(function, arg) => {
                let x = self.number(arg)?;
                Ok(match function {
                    ir::NumberFunction::Sin => x.sin(),
                    ir::NumberFunction::Cos => x.cos(),
                    ir::NumberFunction::Sqrt => x.sqrt(),
                })
            }
            Number::Else { first, fallback } => {
                else_of(self.number(first), || self.number(fallback))
            }
        }
    }

    pub fn vector(&self, v: &Vector) -> Result<DVec3, Failure> {
        match v {
            Vector::Difference(a, b) => {
                let (a, b) = both(self.point(a), self.point(b))?;
                Ok(a - b)
            }
            Vector::Negate(v) => Ok(-self.vector(v)?),
            Vector::Sum { a, b, subtract } => {
                let (a, b) = both(self.vector(a), self.vector(b))?;
                Ok(if *subtract { a - b } else { a + b })
            }
            Vector::Scale { vector, by, divide } => {
                let (v, n) = both(self.vector(vector), self.number(by))?;
                Ok(if *divide { v / n } else { v * n })
            }
            Vector::Along { direction, length } => {
                let (d, l) = both(self.vector(direction), self.length(length))?;
                Ok(d * l)
            }
            Vector::Cross { a, b, span } => {
                let (a, b) = both(self.vector(a), self.vector(b))?;
                unit_cross(a, b).ok_or(Failure::ParallelCross {
                    span: *span,
                    a: a.length(),
                    b: b.length(),
                })
            }
            Vector::Axis(frame, axis) => Ok(self.frame(frame)?.axes[*axis]),
            Vector::Else { first, fallback } => {
                else_of(self.vector(first), || self.vector(fallback))
            }
        }
    }

    pub fn frame(&self, f: &FrameRule) -> Result<Axes, Failure> {
        match f {
            FrameRule::Build {
                origin,
                first,
                second,
                span,
            } => {
                let mut missing = Vec::new();
                let o = keep(self.point(origin), &mut missing)?;
                let v1 = keep(self.vector(&first.1), &mut missing)?;
                let v2 = keep(self.vector(&second.1), &mut missing)?;
                complete(missing)?;
                let (Some(origin), Some(v1), Some(v2)) = (o, v1, v2) else {
                    return Err(Failure::Upstream);
                };
                let axes =
                    orthonormal(first.0, v1, second.0, v2).ok_or(Failure::DegenerateFrame {
                        span: *span,
                        first: v1.length(),
                        second: v2.length(),
                    })?;
                Ok(Axes { origin, axes })
            }
            FrameRule::Else { first, fallback } => {
                else_of(self.frame(first), || self.frame(fallback))
            }
        }
    }
}

/// Whether `value` is above `floor`: false when either is NaN, so that a
/// NaN input counts as degenerate.
fn above(value: f64, floor: f64) -> bool {
    value > floor
}

/// The right-handed orthonormal axes whose axis `i1` points exactly along
/// `v1`, whose axis `i2` is `v2` made orthogonal to it, and whose third
/// completes the frame (x = y x z, y = z x x, z = x x y). `None` when `v1`
/// is zero or the two are parallel (within [`PARALLEL_RATIO`]).
pub fn orthonormal(i1: usize, v1: DVec3, i2: usize, v2: DVec3) -> Option<[DVec3; 3]> {
    // Squared, so that only the normalisations take a square root.
    let l1 = v1.length();
    let bound = PARALLEL_RATIO * PARALLEL_RATIO * v1.length_squared() * v2.length_squared();
    if !above(l1, 0.0)
        || !above(v1.cross(v2).length_squared(), bound)
        || i1 == i2
        || i1 > 2
        || i2 > 2
    {
        return None;
    }
    let e1 = v1 / l1;
    let w = v2 - v2.dot(e1) * e1;
    let e2 = w / w.length();
    Some(completed(i1, e1, i2, e2))
}

/// The axes with `e1` as axis `i1`, `e2` as axis `i2` (two different
/// axes, each below 3) and the third completing the right-handed frame.
pub fn completed(i1: usize, e1: DVec3, i2: usize, e2: DVec3) -> [DVec3; 3] {
    let mut axes = [DVec3::ZERO; 3];
    axes[i1 % 3] = e1;
    axes[i2 % 3] = e2;
    let k = (3 - i1 % 3 - i2 % 3) % 3;
    axes[k] = axes[(k + 1) % 3].cross(axes[(k + 2) % 3]);
    axes
}

/// Why a `chord` has no point: the depth is not below the marker's
/// distance to the joint, or the plane point lies on their line (its
/// distance from it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ChordProblem {
    Impossible { distance: f64 },
    Degenerate { off_line: f64 },
}

/// The chord construction of `chord(M, toward = T, plane = Q, depth = D)`:
/// with `v = T - M`, `e = v / |v|`, `w = Q - M` and `n` the unit vector of
/// `w - (w . e) e`, `J = M + (D^2 / |v|) e - D sqrt(1 - D^2 / |v|^2) n`.
pub fn chord(m: DVec3, t: DVec3, q: DVec3, d: f64) -> Result<DVec3, ChordProblem> {
    let v = t - m;
    let distance = v.length();
    if !above(distance, d.abs()) {
        return Err(ChordProblem::Impossible { distance });
    }
    let e = v / distance;
    let w = q - m;
    let off = w - w.dot(e) * e;
    let off_line = off.length();
    if !above(
        off_line * off_line,
        PARALLEL_RATIO * PARALLEL_RATIO * w.length_squared(),
    ) {
        return Err(ChordProblem::Degenerate { off_line });
    }
    let n = off / off_line;
    let ratio = d / distance;
    Ok(m + (d * d / distance) * e - d * (1.0 - ratio * ratio).sqrt() * n)
}

/// The point of the line through `a` and `b` at height `h` along axis
/// `up`; `None` when the line is (nearly) level ([`DEGENERATE_RATIO`]) or
/// a height is NaN.
pub fn collinear(a: DVec3, b: DVec3, h: f64, up: usize) -> Option<DVec3> {
    let rise = b[up] - a[up];
    let level = rise.abs() <= DEGENERATE_RATIO * (b - a).length();
    if level || rise.is_nan() {
        return None;
    }
    let s = (h - a[up]) / rise;
    Some(a + s * (b - a))
}

/// The unit vector of `a x b`; `None` when they are parallel (within
/// [`PARALLEL_RATIO`] of the product of their lengths).
pub fn unit_cross(a: DVec3, b: DVec3) -> Option<DVec3> {
    let c = a.cross(b);
    // Squared: one square root, the normalisation's.
    let bound = PARALLEL_RATIO * PARALLEL_RATIO * a.length_squared() * b.length_squared();
    if !above(c.length_squared(), bound) {
        return None;
    }
    Some(c / c.length())
}

/// `A else B`: B when A misses markers; the missing markers of both when
/// both do.
fn else_of<T>(
    first: Result<T, Failure>,
    fallback: impl FnOnce() -> Result<T, Failure>,
) -> Result<T, Failure> {
    match first {
        Err(Failure::Missing(mut first_missing)) => match fallback() {
            Err(Failure::Missing(more)) => {
                first_missing.extend(more);
                Err(Failure::Missing(first_missing))
            }
            other => other,
        },
        other => other,
    }
}

/// Two operands, with the missing markers of both when they miss some.
fn both<A, B>(a: Result<A, Failure>, b: Result<B, Failure>) -> Result<(A, B), Failure> {
    let mut missing = Vec::new();
    let a = keep(a, &mut missing)?;
    let b = keep(b, &mut missing)?;
    complete(missing)?;
    match (a, b) {
        (Some(a), Some(b)) => Ok((a, b)),
        _ => Err(Failure::Upstream),
    }
}

/// Keeps evaluating the other arguments when one has missing markers, so
/// that one diagnostic names every missing marker; any other failure ends
/// the evaluation.
fn keep<T>(
    result: Result<T, Failure>,
    missing: &mut Vec<MissingUse>,
) -> Result<Option<T>, Failure> {
    match result {
        Ok(v) => Ok(Some(v)),
        Err(Failure::Missing(m)) => {
            missing.extend(m);
            Ok(None)
        }
        Err(other) => Err(other),
    }
}

fn complete(missing: Vec<MissingUse>) -> Result<(), Failure> {
    if missing.is_empty() {
        Ok(())
    } else {
        Err(Failure::Missing(missing))
    }
}

/// Any compiled node, for the walks below.
#[derive(Clone, Copy)]
enum Node<'a> {
    Point(&'a Rule),
    Length(&'a Length),
    Number(&'a Number),
    Vector(&'a Vector),
    Frame(&'a FrameRule),
}

impl<'a> Node<'a> {
    /// The two alternatives of an `else`.
    fn alternatives(self) -> Option<(Node<'a>, Node<'a>)> {
        Some(match self {
            Node::Point(Rule::Else { first, fallback }) => {
                (Node::Point(first), Node::Point(fallback))
            }
            Node::Length(Length::Else { first, fallback }) => {
                (Node::Length(first), Node::Length(fallback))
            }
            Node::Number(Number::Else { first, fallback }) => {
                (Node::Number(first), Node::Number(fallback))
            }
            Node::Vector(Vector::Else { first, fallback }) => {
                (Node::Vector(first), Node::Vector(fallback))
            }
            Node::Frame(FrameRule::Else { first, fallback }) => {
                (Node::Frame(first), Node::Frame(fallback))
            }
            _ => return None,
        })
    }

    /// Calls `f` for each node directly inside this one.
    fn children(self, f: &mut dyn FnMut(Node<'a>)) {
        let lengths = |ls: &'a [Option<Length>; 3], f: &mut dyn FnMut(Node<'a>)| {
            ls.iter().flatten().for_each(|l| f(Node::Length(l)))
        };
        match self {
            Node::Point(rule) => match rule {
                Rule::Marker { .. } | Rule::Joint(_) => {}
                Rule::Avg(points) => points.iter().for_each(|p| f(Node::Point(p))),
                Rule::Collinear { a, b, at, .. } => {
                    f(Node::Point(a));
                    f(Node::Point(b));
                    match at {
                        Height::Point(p) => f(Node::Point(p)),
                        Height::Length(l) => f(Node::Length(l)),
                    }
                }
                Rule::Lerp { a, b, t } => {
                    f(Node::Point(a));
                    f(Node::Point(b));
                    f(Node::Number(t));
                }
                Rule::Offset { point, by } => {
                    f(Node::Point(point));
                    lengths(by, f);
                }
                Rule::Build(coordinates) => coordinates.iter().for_each(|l| f(Node::Length(l))),
                Rule::Else { first, fallback } => {
                    f(Node::Point(first));
                    f(Node::Point(fallback));
                }
                Rule::Translate { point, by, .. } => {
                    f(Node::Point(point));
                    f(Node::Vector(by));
                }
                Rule::Origin(frame) => f(Node::Frame(frame)),
                Rule::Local { frame, by } => {
                    f(Node::Frame(frame));
                    lengths(by, f);
                }
                Rule::Chord {
                    marker,
                    toward,
                    plane,
                    depth,
                    ..
                } => {
                    f(Node::Point(marker));
                    f(Node::Point(toward));
                    f(Node::Point(plane));
                    f(Node::Length(depth));
                }
            },
            Node::Length(length) => match length {
                Length::Literal(_) => {}
                Length::Component(p, _) => f(Node::Point(p)),
                Length::Negate(l) => f(Node::Length(l)),
                Length::Sum { a, b, .. }
                | Length::Else {
                    first: a,
                    fallback: b,
                } => {
                    f(Node::Length(a));
                    f(Node::Length(b));
                }
                Length::Scale { length, by, .. } => {
                    f(Node::Length(length));
                    f(Node::Number(by));
                }
                Length::Dist(a, b) => {
                    f(Node::Point(a));
                    f(Node::Point(b));
                }
            },
            Node::Number(number) => match number {
                Number::Literal(_) => {}
                Number::Negate(n) | Number::Function(_, n) => f(Node::Number(n)),
                Number::Binary { a, b, .. }
                | Number::Else {
                    first: a,
                    fallback: b,
                } => {
                    f(Node::Number(a));
                    f(Node::Number(b));
                }
                Number::Ratio(a, b) => {
                    f(Node::Length(a));
                    f(Node::Length(b));
                }
            },
            Node::Vector(vector) => match vector {
                Vector::Difference(a, b) => {
                    f(Node::Point(a));
                    f(Node::Point(b));
                }
                Vector::Negate(v) => f(Node::Vector(v)),
                Vector::Sum { a, b, .. }
                | Vector::Cross { a, b, .. }
                | Vector::Else {
                    first: a,
                    fallback: b,
                } => {
                    f(Node::Vector(a));
                    f(Node::Vector(b));
                }
                Vector::Scale { vector, by, .. } => {
                    f(Node::Vector(vector));
                    f(Node::Number(by));
                }
                Vector::Along { direction, length } => {
                    f(Node::Vector(direction));
                    f(Node::Length(length));
                }
                Vector::Axis(frame, _) => f(Node::Frame(frame)),
            },
            Node::Frame(frame) => match frame {
                FrameRule::Build {
                    origin,
                    first,
                    second,
                    ..
                } => {
                    f(Node::Point(origin));
                    f(Node::Vector(&first.1));
                    f(Node::Vector(&second.1));
                }
                FrameRule::Else { first, fallback } => {
                    f(Node::Frame(first));
                    f(Node::Frame(fallback));
                }
            },
        }
    }
}

/// Whether the frame serves `rule`, following the alternative evaluation
/// would take. Joints count as usable: their own rules are checked too.
pub fn usable(rule: &Rule, cells: &Cells) -> Usable {
    usable_node(Node::Point(rule), cells)
}

fn usable_node(node: Node<'_>, cells: &Cells) -> Usable {
    if let Node::Point(Rule::Marker { slot, .. }) = node {
        return match slot.and_then(|s| cells.get(s).copied().flatten()) {
            None => Usable::No,
            Some(p) if p == DVec3::ZERO => Usable::AtOrigin,
            Some(_) => Usable::Clean,
        };
    }
    if let Some((first, fallback)) = node.alternatives() {
        return match usable_node(first, cells) {
            Usable::No => usable_node(fallback, cells),
            other => other,
        };
    }
    let mut out = Usable::Clean;
    node.children(&mut |child| out = out.min(usable_node(child, cells)));
    out
}

/// Calls `f` with every marker slot the rule would use in this frame
/// (following the alternative evaluation takes).
pub fn used_slots(rule: &Rule, cells: &Cells, f: &mut dyn FnMut(usize, Span)) {
    used_node_slots(Node::Point(rule), cells, f)
}

fn used_node_slots(node: Node<'_>, cells: &Cells, f: &mut dyn FnMut(usize, Span)) {
    if let Node::Point(Rule::Marker { slot, span, .. }) = node {
        if let Some(s) = slot {
            f(*s, *span);
        }
        return;
    }
    if let Some((first, fallback)) = node.alternatives() {
        if usable_node(first, cells) == Usable::No {
            used_node_slots(fallback, cells, f);
        } else {
            used_node_slots(first, cells, f);
        }
        return;
    }
    node.children(&mut |child| used_node_slots(child, cells, f));
}

/// Whether the rule can be evaluated at all with the capture's marker
/// list; returns the absent marker uses when it cannot. `else` covers the
/// markers of an alternative when another alternative is complete.
pub fn absent_markers(rule: &Rule) -> Vec<MissingUse> {
    let mut out = Vec::new();
    collect_absent(Node::Point(rule), &mut out);
    out
}

/// [`absent_markers`] of a compiled value of any type.
pub fn absent_markers_of(value: &Compiled) -> Vec<MissingUse> {
    let mut out = Vec::new();
    let node = match value {
        Compiled::Number(n) => Node::Number(n),
        Compiled::Length(l) => Node::Length(l),
        Compiled::Point(p) => Node::Point(p),
        Compiled::Vector(v) => Node::Vector(v),
        Compiled::Frame(f) => Node::Frame(f),
    };
    collect_absent(node, &mut out);
    out
}

fn collect_absent(node: Node<'_>, out: &mut Vec<MissingUse>) {
    if let Node::Point(Rule::Marker {
        slot: None,
        name,
        span,
    }) = node
    {
        out.push(MissingUse {
            slot: None,
            name: name.clone(),
            span: *span,
        });
        return;
    }
    if let Some((first, fallback)) = node.alternatives() {
        let mut first_absent = Vec::new();
        collect_absent(first, &mut first_absent);
        if first_absent.is_empty() {
            return;
        }
        let mut fallback_absent = Vec::new();
        collect_absent(fallback, &mut fallback_absent);
        if fallback_absent.is_empty() {
            return;
        }
        out.extend(first_absent);
        out.extend(fallback_absent);
        return;
    }
    node.children(&mut |child| collect_absent(child, out));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_formulas_fold_to_one_literal_and_capture_reads_do_not() {
        // (0.1288 * 940 - 48.56) * cos(0.5): every operand a literal.
        let node = fold_length(Length::Scale {
            length: Box::new(fold_length(Length::Sum {
                a: Box::new(fold_length(Length::Scale {
                    length: Box::new(Length::Literal(940.0)),
                    by: Number::Literal(0.1288),
                    divide: false,
                })),
                b: Box::new(Length::Literal(48.56)),
                subtract: true,
            })),
            by: fold_number(Number::Function(
                ir::NumberFunction::Cos,
                Box::new(Number::Literal(0.5)),
            )),
            divide: false,
        });
        match node {
            Length::Literal(v) => assert_eq!(v, (940.0 * 0.1288 - 48.56) * 0.5f64.cos()),
            other => panic!("not folded: {other:?}"),
        }
        // A coordinate of a joint is read per frame: kept as a tree.
        let node = fold_length(Length::Sum {
            a: Box::new(Length::Component(Box::new(Rule::Joint(0)), 1)),
            b: Box::new(Length::Literal(1.0)),
            subtract: false,
        });
        assert!(matches!(node, Length::Sum { .. }), "{node:?}");
        let ratio = fold_number(Number::Ratio(
            Box::new(Length::Literal(3.0)),
            Box::new(Length::Literal(4.0)),
        ));
        assert!(matches!(ratio, Number::Literal(v) if v == 0.75));
    }
}
