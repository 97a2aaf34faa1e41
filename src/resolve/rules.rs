//! The one type checker of the language: names resolved to joints,
//! markers, `let`s and parameters; operators and function calls checked
//! for arity, named arguments and types (Number, Length, Point, Vector,
//! Direction, Frame); the result built as typed [`ir`] values.

use std::collections::HashMap;

use super::ir::{
    Arith, Frame, Height, JointId, Length, LetId, Number, NumberFunction, ParamId, ParamType,
    Point, Value, Vector,
};
use super::suggest;
use super::MarkerSetInfo;
use crate::diagnostics::{codes, words, Diagnostic};
use crate::source::Span;
use crate::syntax::ast::{self, Axis, BinaryOp, Component, ExprKind};

/// Rules nested deeper than this are refused rather than walked, so that a
/// generated `a else b else ...` of thousands of links cannot overflow the
/// stack of any later stage.
pub const MAX_RULE_DEPTH: usize = 128;

/// Each function with its arguments as the language reference writes
/// them (for "did you mean", an editor's completion and hover).
pub const SIGNATURES: [(&str, &str); 13] = [
    ("avg", "avg(P, P, ...)"),
    (
        "chord",
        "chord(MARKER, toward = JOINT, plane = Q, depth = D)",
    ),
    ("collinear", "collinear(A, B, at = H)"),
    ("cos", "cos(N)"),
    ("cross", "cross(U, V)"),
    ("dist", "dist(A, B)"),
    ("frame", "frame(origin = P, A1 = V1, A2 = V2)"),
    ("lerp", "lerp(A, B, T)"),
    ("local", "local(F, x = L, y = L, z = L)"),
    ("offset", "offset(P, x = L, y = L, z = L)"),
    ("point", "point(x = L, y = L, z = L)"),
    ("sin", "sin(N)"),
    ("sqrt", "sqrt(N)"),
];

/// The function names, for "did you mean".
fn functions() -> impl Iterator<Item = &'static str> + Clone {
    SIGNATURES.iter().map(|(name, _)| *name)
}

/// The signature of a function, as the reference writes it.
fn signature(function: &str) -> &'static str {
    SIGNATURES
        .iter()
        .find(|(name, _)| *name == function)
        .map_or("", |(_, signature)| signature)
}

/// What a name may refer to while the rules of one skeleton are checked.
pub struct Names<'n> {
    /// Live joints of the skeleton, by name.
    pub joints: &'n HashMap<&'n str, usize>,
    /// Joints removed by `remove`, with the span of the `remove` that
    /// dropped them and the joint it names.
    pub removed: &'n HashMap<&'n str, (Span, &'n str)>,
    /// The skeleton's marker set, if it declares one.
    pub set: Option<&'n MarkerSetInfo<'n>>,
    /// The `let`s, by name.
    pub lets: &'n HashMap<&'n str, usize>,
    /// The parameters, by name, with their types.
    pub params: &'n HashMap<&'n str, (usize, ParamType)>,
}

/// The types of the language.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    Point,
    Length,
    Number,
    Vector,
    Direction,
    Frame,
}

impl Type {
    pub fn with_article(self) -> &'static str {
        match self {
            Type::Point => "a Point",
            Type::Length => "a Length",
            Type::Number => "a Number",
            Type::Vector => "a Vector",
            Type::Direction => "a Direction",
            Type::Frame => "a Frame",
        }
    }

    /// The type of a value.
    pub fn of(value: &Value) -> Type {
        match value {
            Value::Point(_) => Type::Point,
            Value::Length(_) => Type::Length,
            Value::Number(_) => Type::Number,
            Value::Vector(_) => Type::Vector,
            Value::Direction(_) => Type::Direction,
            Value::Frame(_) => Type::Frame,
        }
    }
}

/// What a rule, `let` value or parameter default uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Ref {
    Joint(usize),
    Let(usize),
    Param(usize),
}

/// Checks the rules of one skeleton, one joint at a time.
pub struct Checker<'n, 'd> {
    names: Names<'n>,
    errors: &'d mut Vec<Diagnostic>,
    lints: &'d mut Vec<Diagnostic>,
    /// Every marker some rule uses (for `unused_marker`).
    pub markers_used: std::collections::HashSet<String>,
    /// The `let`s and parameters a "did you mean" proposed: most likely
    /// the ones meant, so not reported unused as well.
    pub suggested: std::collections::HashSet<Ref>,
    /// The type of each `let` checked so far (`None`: not yet, or its
    /// value has errors); `let`s are checked in dependency order.
    pub let_types: Vec<Option<Type>>,
    /// Each "did you mean" scans all names; after this many the checker
    /// stops suggesting, so a file full of unknown names stays linear.
    suggestion_budget: usize,
    /// What the expression being checked uses.
    refs: Vec<(Ref, Span)>,
    /// The joint, `let` or parameter whose expression is being checked:
    /// never suggested inside it (the fix would be a cycle).
    own: String,
}

impl<'n, 'd> Checker<'n, 'd> {
    pub fn new(
        names: Names<'n>,
        errors: &'d mut Vec<Diagnostic>,
        lints: &'d mut Vec<Diagnostic>,
    ) -> Self {
        let lets = names.lets.len();
        Checker {
            names,
            errors,
            lints,
            markers_used: Default::default(),
            suggested: Default::default(),
            let_types: vec![None; lets],
            suggestion_budget: 200,
            refs: Vec::new(),
            own: String::new(),
        }
    }

    /// Checks one joint's rule; returns the rule (None when it has
    /// errors) and what it uses, each with the span of the use.
    pub fn rule(&mut self, own: &str, rule: &ast::Expr) -> (Option<Point>, Vec<(Ref, Span)>) {
        self.refs.clear();
        own.clone_into(&mut self.own);
        let point = self.point(rule, 0);
        (point, std::mem::take(&mut self.refs))
    }

    /// Checks a `let`'s value, of any type.
    pub fn let_value(&mut self, own: &str, value: &ast::Expr) -> (Option<Value>, Vec<(Ref, Span)>) {
        self.refs.clear();
        own.clone_into(&mut self.own);
        let value = self.value(value, 0);
        (value, std::mem::take(&mut self.refs))
    }

    /// Checks a parameter's default against the parameter's type.
    pub fn param_default(
        &mut self,
        own: &str,
        ty: ParamType,
        default: &ast::Expr,
    ) -> (Option<Value>, Vec<(Ref, Span)>) {
        self.refs.clear();
        own.clone_into(&mut self.own);
        let value = match ty {
            ParamType::Length => self.length(default, 0).map(Value::Length),
            ParamType::Number => self.number(default, 0).map(Value::Number),
        };
        (value, std::mem::take(&mut self.refs))
    }

    fn point(&mut self, expr: &ast::Expr, depth: usize) -> Option<Point> {
        match self.value(expr, depth)? {
            Value::Point(p) => Some(p),
            other => {
                self.mismatch(expr, "a Point", Type::of(&other));
                None
            }
        }
    }

    fn length(&mut self, expr: &ast::Expr, depth: usize) -> Option<Length> {
        match self.value(expr, depth)? {
            Value::Length(l) => Some(l),
            other => {
                self.mismatch(expr, "a Length", Type::of(&other));
                None
            }
        }
    }

    fn number(&mut self, expr: &ast::Expr, depth: usize) -> Option<Number> {
        match self.value(expr, depth)? {
            Value::Number(n) => Some(n),
            other => {
                self.mismatch(expr, "a Number", Type::of(&other));
                None
            }
        }
    }

    /// A Vector or a Direction.
    fn vector(&mut self, expr: &ast::Expr, depth: usize) -> Option<Vector> {
        match self.value(expr, depth)? {
            Value::Vector(v) | Value::Direction(v) => Some(v),
            other => {
                self.mismatch(expr, "a Vector", Type::of(&other));
                None
            }
        }
    }

    fn frame(&mut self, expr: &ast::Expr, depth: usize) -> Option<Frame> {
        match self.value(expr, depth)? {
            Value::Frame(f) => Some(f),
            other => {
                self.mismatch(expr, "a Frame", Type::of(&other));
                None
            }
        }
    }

    fn value(&mut self, expr: &ast::Expr, depth: usize) -> Option<Value> {
        if depth > MAX_RULE_DEPTH {
            self.errors.push(
                Diagnostic::new(
                    &codes::NESTING_TOO_DEEP,
                    format!("this rule is nested more than {MAX_RULE_DEPTH} levels deep"),
                )
                .with_primary(expr.span, "nested too deeply")
                .with_help("split the rule over several joints or `let`s"),
            );
            return None;
        }
        let depth = depth + 1;
        let span = expr.span;
        match &expr.kind {
            ExprKind::Name(name) => self.named(name),
            ExprKind::Number { value, .. } => Some(Value::Number(Number::Literal {
                value: *value,
                span,
            })),
            ExprKind::Degrees { value, .. } => Some(Value::Number(Number::Literal {
                value: value.to_radians(),
                span,
            })),
            ExprKind::Length { value, unit, .. } => Some(Value::Length(Length::Literal {
                millimetres: value * unit.in_mm(),
                span,
            })),
            ExprKind::Component {
                point,
                component,
                component_span,
            } => self.component(point, *component, *component_span, span, depth),
            ExprKind::Else { first, fallback } => self.fallback(first, fallback, span, depth),
            ExprKind::Paren { inner } => self.value(inner, depth),
            ExprKind::Negate { operand } => self.negate(operand, span, depth),
            ExprKind::Binary {
                op,
                op_span,
                left,
                right,
            } => self.binary(*op, *op_span, left, right, span, depth),
            ExprKind::Call { function, args } => self.call(span, function, args, depth),
            ExprKind::Error { names } => {
                // Reported by the parser; nothing more is said about it.
                // The markers it mentions count as used.
                for name in names {
                    let text = name.text.as_str();
                    let marker = match self.names.set {
                        Some(set) => set.markers.contains_key(text),
                        None => !self.names.joints.contains_key(text),
                    };
                    if marker {
                        self.markers_used.insert(name.text.clone());
                    }
                }
                None
            }
        }
    }

    /// A name: a joint, a `let`, a parameter, or else a marker.
    fn named(&mut self, name: &ast::Name) -> Option<Value> {
        let text = name.text.as_str();
        let span = name.span;
        if !self.names.joints.contains_key(text) {
            if let Some(&id) = self.names.lets.get(text) {
                self.refs.push((Ref::Let(id), span));
                // A `let` whose value has errors (reported there) or that
                // is in a cycle (reported as one) says nothing more here.
                let ty = self.let_types.get(id).copied().flatten()?;
                let id = LetId(id as u32);
                return Some(match ty {
                    Type::Point => Value::Point(Point::Let { id, span }),
                    Type::Length => Value::Length(Length::Let { id, span }),
                    Type::Number => Value::Number(Number::Let { id, span }),
                    Type::Vector => Value::Vector(Vector::Let { id, span }),
                    Type::Direction => Value::Direction(Vector::Let { id, span }),
                    Type::Frame => Value::Frame(Frame::Let { id, span }),
                });
            }
            if let Some(&(id, ty)) = self.names.params.get(text) {
                self.refs.push((Ref::Param(id), span));
                let param = ParamId(id as u32);
                return Some(match ty {
                    ParamType::Length => Value::Length(Length::Param { param, span }),
                    ParamType::Number => Value::Number(Number::Param { param, span }),
                });
            }
        }
        self.name(name).map(Value::Point)
    }

    /// `P.x`, `P.up`, `F.origin`, `F.x`.
    fn component(
        &mut self,
        inner: &ast::Expr,
        component: Component,
        component_span: Span,
        span: Span,
        depth: usize,
    ) -> Option<Value> {
        let value = self.value(inner, depth)?;
        let axis = match component {
            Component::Axis(axis) => Some(axis),
            // Settled by eval (`--capture-up`, `up = auto`); a frame has
            // no `.up`.
            Component::Up => Some(Axis::Y),
            Component::Origin => None,
        };
        match (value, axis) {
            (Value::Point(point), Some(_)) if component == Component::Up => {
                Some(Value::Length(Length::Up {
                    point: Box::new(point),
                    span,
                }))
            }
            (Value::Point(point), Some(axis)) => Some(Value::Length(Length::Component {
                point: Box::new(point),
                axis,
                span,
            })),
            (Value::Frame(frame), None) => Some(Value::Point(Point::Origin {
                frame: Box::new(frame),
                span,
            })),
            (Value::Frame(frame), Some(axis)) if component != Component::Up => {
                Some(Value::Direction(Vector::Axis {
                    frame: Box::new(frame),
                    axis,
                    span,
                }))
            }
            (value, _) => {
                let ty = Type::of(&value);
                let word = component.word();
                let mut d = Diagnostic::new(
                    &codes::TYPE_MISMATCH,
                    format!("{} has no `.{word}`", ty.with_article()),
                )
                .with_primary(
                    component_span,
                    format!("`.{word}` of {}", ty.with_article()),
                )
                .with_secondary(inner.span, format!("this is {}", ty.with_article()));
                d = d.with_help(match ty {
                    Type::Frame => "a frame has `.origin` (a Point) and the axes `.x`, `.y` and `.z` (Directions)".to_string(),
                    Type::Point => "a point has the coordinates `.x`, `.y`, `.z` and `.up` (Lengths)".to_string(),
                    _ => "coordinates belong to Points (`P.x`), axes and origins to Frames (`F.x`, `F.origin`)".to_string(),
                });
                self.errors.push(d);
                None
            }
        }
    }

    /// `(A else B)`: both alternatives of one type.
    fn fallback(
        &mut self,
        first: &ast::Expr,
        fallback: &ast::Expr,
        span: Span,
        depth: usize,
    ) -> Option<Value> {
        let a = self.value(first, depth);
        let b = self.value(fallback, depth);
        let (a, b) = (a?, b?);
        Some(match (a, b) {
            (Value::Point(first), Value::Point(fallback)) => Value::Point(Point::Else {
                first: Box::new(first),
                fallback: Box::new(fallback),
                span,
            }),
            (Value::Length(first), Value::Length(fallback)) => Value::Length(Length::Else {
                first: Box::new(first),
                fallback: Box::new(fallback),
                span,
            }),
            (Value::Number(first), Value::Number(fallback)) => Value::Number(Number::Else {
                first: Box::new(first),
                fallback: Box::new(fallback),
                span,
            }),
            (Value::Direction(first), Value::Direction(fallback)) => {
                Value::Direction(Vector::Else {
                    first: Box::new(first),
                    fallback: Box::new(fallback),
                    span,
                })
            }
            (
                Value::Vector(first) | Value::Direction(first),
                Value::Vector(fallback) | Value::Direction(fallback),
            ) => Value::Vector(Vector::Else {
                first: Box::new(first),
                fallback: Box::new(fallback),
                span,
            }),
            (Value::Frame(first), Value::Frame(fallback)) => Value::Frame(Frame::Else {
                first: Box::new(first),
                fallback: Box::new(fallback),
                span,
            }),
            (a, b) => {
                let (ta, tb) = (Type::of(&a), Type::of(&b));
                self.errors.push(
                    Diagnostic::new(
                        &codes::OPERAND_TYPES,
                        format!(
                            "the alternatives of `else` are {} and {}",
                            ta.with_article(),
                            tb.with_article()
                        ),
                    )
                    .with_primary(fallback.span, format!("this is {}", tb.with_article()))
                    .with_secondary(first.span, format!("this is {}", ta.with_article()))
                    .with_help("both alternatives of `else` must be of one type: the first one that can be evaluated is used"),
                );
                return None;
            }
        })
    }

    /// `-A`.
    fn negate(&mut self, operand: &ast::Expr, span: Span, depth: usize) -> Option<Value> {
        Some(match self.value(operand, depth)? {
            Value::Number(n) => Value::Number(Number::Negate {
                operand: Box::new(n),
                span,
            }),
            Value::Length(l) => Value::Length(Length::Negate {
                operand: Box::new(l),
                span,
            }),
            Value::Vector(v) => Value::Vector(Vector::Negate {
                operand: Box::new(v),
                span,
            }),
            Value::Direction(v) => Value::Direction(Vector::Negate {
                operand: Box::new(v),
                span,
            }),
            other => {
                let ty = Type::of(&other);
                self.errors.push(
                    Diagnostic::new(
                        &codes::OPERAND_TYPES,
                        format!("cannot negate {}", ty.with_article()),
                    )
                    .with_primary(span, format!("`-` of {}", ty.with_article()))
                    .with_secondary(operand.span, format!("this is {}", ty.with_article()))
                    .with_help(
                        "`-` takes a Number, a Length or a Vector; for the vector from B to A, write `A - B`",
                    ),
                );
                return None;
            }
        })
    }

    /// `A + B`, `A - B`, `A * B`, `A / B`, by the table of the language
    /// reference.
    fn binary(
        &mut self,
        op: BinaryOp,
        op_span: Span,
        left: &ast::Expr,
        right: &ast::Expr,
        span: Span,
        depth: usize,
    ) -> Option<Value> {
        let a = self.value(left, depth);
        let b = self.value(right, depth);
        let (a, b) = (a?, b?);
        let arith = match op {
            BinaryOp::Add => Arith::Add,
            BinaryOp::Sub => Arith::Sub,
            BinaryOp::Mul => Arith::Mul,
            BinaryOp::Div => Arith::Div,
        };
        let sum = matches!(op, BinaryOp::Add | BinaryOp::Sub);
        let (ta, tb) = (Type::of(&a), Type::of(&b));
        let value = match (a, b) {
            (Value::Number(a), Value::Number(b)) => Value::Number(Number::Binary {
                op: arith,
                a: Box::new(a),
                b: Box::new(b),
                span,
            }),
            (Value::Length(a), Value::Length(b)) if sum => Value::Length(Length::Sum {
                op: arith,
                a: Box::new(a),
                b: Box::new(b),
                span,
            }),
            (Value::Length(a), Value::Length(b)) if op == BinaryOp::Div => {
                Value::Number(Number::Ratio {
                    a: Box::new(a),
                    b: Box::new(b),
                    span,
                })
            }
            (Value::Length(length), Value::Number(by)) if !sum => Value::Length(Length::Scale {
                op: arith,
                length: Box::new(length),
                by: Box::new(by),
                span,
            }),
            (Value::Number(by), Value::Length(length)) if op == BinaryOp::Mul => {
                Value::Length(Length::Scale {
                    op: arith,
                    length: Box::new(length),
                    by: Box::new(by),
                    span,
                })
            }
            (Value::Point(a), Value::Point(b)) if op == BinaryOp::Sub => {
                Value::Vector(Vector::Difference {
                    a: Box::new(a),
                    b: Box::new(b),
                    span,
                })
            }
            (Value::Point(point), Value::Vector(by) | Value::Direction(by)) if sum => {
                Value::Point(Point::Translate {
                    op: arith,
                    point: Box::new(point),
                    by: Box::new(by),
                    span,
                })
            }
            (Value::Vector(a) | Value::Direction(a), Value::Vector(b) | Value::Direction(b))
                if sum =>
            {
                Value::Vector(Vector::Sum {
                    op: arith,
                    a: Box::new(a),
                    b: Box::new(b),
                    span,
                })
            }
            (Value::Vector(vector) | Value::Direction(vector), Value::Number(by)) if !sum => {
                Value::Vector(Vector::Scale {
                    op: arith,
                    vector: Box::new(vector),
                    by: Box::new(by),
                    span,
                })
            }
            (Value::Number(by), Value::Vector(vector) | Value::Direction(vector))
                if op == BinaryOp::Mul =>
            {
                Value::Vector(Vector::Scale {
                    op: arith,
                    vector: Box::new(vector),
                    by: Box::new(by),
                    span,
                })
            }
            (Value::Direction(direction), Value::Length(length))
            | (Value::Length(length), Value::Direction(direction))
                if op == BinaryOp::Mul =>
            {
                Value::Vector(Vector::Along {
                    direction: Box::new(direction),
                    length: Box::new(length),
                    span,
                })
            }
            _ => {
                self.operand_types(op, op_span, (left, ta), (right, tb));
                return None;
            }
        };
        Some(value)
    }

    /// E0231: an operator whose operands' types do not go together.
    fn operand_types(
        &mut self,
        op: BinaryOp,
        op_span: Span,
        (left, ta): (&ast::Expr, Type),
        (right, tb): (&ast::Expr, Type),
    ) {
        let (a, b) = (ta.with_article(), tb.with_article());
        let message = match op {
            BinaryOp::Add => format!("cannot add {b} to {a}"),
            BinaryOp::Sub => format!("cannot subtract {b} from {a}"),
            BinaryOp::Mul => format!("cannot multiply {a} by {b}"),
            BinaryOp::Div => format!("cannot divide {a} by {b}"),
        };
        let help = match (op, ta, tb) {
            (BinaryOp::Add, Type::Point, Type::Point) => {
                "a Point minus a Point is a Vector, and a Point plus a Vector is a Point: for the midpoint write `avg(A, B)`, to move a point write `P + (B - A)`"
            }
            (BinaryOp::Mul, Type::Length, Type::Length) => {
                "a Length times a Length is an area, which no rule needs: multiply a Length by a Number"
            }
            (BinaryOp::Mul, Type::Vector, Type::Length) | (BinaryOp::Mul, Type::Length, Type::Vector) => {
                "only a Direction (a unit vector: `cross(...)`, `F.x`) times a Length is a Vector; multiply a Vector by a Number"
            }
            (_, Type::Number, Type::Length) | (_, Type::Length, Type::Number) if matches!(op, BinaryOp::Add | BinaryOp::Sub) => {
                "a Number has no unit: give it one (`15mm`), or multiply the Length by it"
            }
            (_, Type::Frame, _) | (_, _, Type::Frame) => {
                "a Frame takes no arithmetic: use its `.origin` (a Point) or its axes `.x`, `.y`, `.z` (Directions)"
            }
            _ => "the operators and their types are listed in the language reference (docs/language.md, \"Types and operators\")",
        };
        let misspelt = self.misspelt(left, ta).or_else(|| self.misspelt(right, tb));
        let help = misspelt.as_deref().unwrap_or(help);
        self.errors.push(
            Diagnostic::new(&codes::OPERAND_TYPES, message)
                .with_primary(op_span, format!("`{}` of {a} and {b}", op.symbol()))
                .with_secondary(left.span, format!("this is {a}"))
                .with_secondary(right.span, format!("this is {b}"))
                .with_help(help),
        );
    }

    /// A name in a rule: a joint of the skeleton, or else a marker.
    fn name(&mut self, name: &ast::Name) -> Option<Point> {
        let text = name.text.as_str();
        if let Some(&joint) = self.names.joints.get(text) {
            // A joint named like a marker of the set is E0207, reported
            // at the joint: what the name means here is unknown, so it
            // makes neither a dependency (a cycle through it would be a
            // second report) nor leaves the marker unused.
            if self
                .names
                .set
                .is_some_and(|set| set.markers.contains_key(text))
            {
                self.markers_used.insert(name.text.clone());
                return None;
            }
            self.refs.push((Ref::Joint(joint), name.span));
            return Some(Point::Joint {
                joint: JointId(joint as u32),
                span: name.span,
            });
        }
        let in_set = self
            .names
            .set
            .is_none_or(|set| set.markers.contains_key(text));
        if let (Some(&(removed_at, removed_with)), false) = (
            self.names.removed.get(text),
            self.names
                .set
                .is_some_and(|set| set.markers.contains_key(text)),
        ) {
            self.errors.push(
                Diagnostic::new(
                    &codes::REMOVED_JOINT_USED,
                    format!("the removed joint `{text}` is still used by a rule"),
                )
                .with_primary(name.span, format!("`{text}` is used here"))
                .with_secondary(
                    removed_at,
                    if removed_with == text {
                        format!("`{text}` is removed here")
                    } else {
                        format!("`{text}` is removed here, with `{removed_with}`")
                    },
                )
                .with_help(format!(
                    "`remap` this joint to a rule without `{text}`, or do not remove `{text}`"
                )),
            );
            return None;
        }
        if in_set {
            self.markers_used.insert(name.text.clone());
            return Some(Point::Marker {
                name: name.text.clone(),
                span: name.span,
            });
        }
        let set = self.names.set?;
        let close = self.suggest_name(text);
        if close.is_empty() {
            self.errors.push(
                Diagnostic::new(
                    &codes::MARKER_NOT_IN_SET,
                    format!(
                        "`{text}` is neither a joint nor a marker of the set `{}`",
                        set.name.text
                    ),
                )
                .with_primary(name.span, "not a joint, and not in the marker set")
                .with_secondary(set.name.span, format!("the marker set `{}`", set.name.text))
                .with_help(format!(
                    "add `{text}` to `markerset {}`, or correct the name",
                    set.name.text
                )),
            );
        } else {
            // The suggested markers, `let`s and parameters are most likely
            // the ones meant: they are not reported unused as well (one
            // cause, one message).
            for marker in &close {
                if set.markers.contains_key(marker.as_str()) {
                    self.markers_used.insert(marker.clone());
                }
                self.suggested
                    .extend(self.names.lets.get(marker.as_str()).map(|&i| Ref::Let(i)));
                self.suggested.extend(
                    self.names
                        .params
                        .get(marker.as_str())
                        .map(|&(i, _)| Ref::Param(i)),
                );
            }
            let mut d = Diagnostic::new(&codes::UNKNOWN_NAME, format!("unknown name `{text}`"))
                .with_primary(
                    name.span,
                    "not a joint of this skeleton or a marker of its set",
                );
            let close: Vec<&str> = close.iter().map(String::as_str).collect();
            if let Some(help) = suggest::did_you_mean(&close) {
                d = d.with_help(help);
            }
            self.errors.push(d);
        }
        None
    }

    fn suggest_name(&mut self, text: &str) -> Vec<String> {
        if self.suggestion_budget == 0 {
            return Vec::new();
        }
        self.suggestion_budget -= 1;
        let own = self.own.as_str();
        let joints = self.names.joints.keys().copied();
        let lets = self.names.lets.keys().copied();
        let params = self.names.params.keys().copied();
        let markers = self
            .names
            .set
            .into_iter()
            .flat_map(|set| set.markers.keys().copied());
        let mut candidates: Vec<&str> = joints
            .chain(lets)
            .chain(params)
            .filter(|j| *j != own)
            .chain(markers)
            .collect();
        // Hash maps iterate in no fixed order; sort so suggestions are
        // deterministic.
        candidates.sort_unstable();
        suggest::suggest(text, candidates)
            .into_iter()
            .map(String::from)
            .collect()
    }

    /// A misspelt `let` or parameter reads as a marker (a Point): "did you
    /// mean" its name, which then counts as used (one cause, one message).
    fn misspelt(&mut self, expr: &ast::Expr, found: Type) -> Option<String> {
        let ExprKind::Name(name) = &expr.kind else {
            return None;
        };
        if found != Type::Point || self.names.joints.contains_key(name.text.as_str()) {
            return None;
        }
        let mut candidates: Vec<&str> = self
            .names
            .lets
            .keys()
            .chain(self.names.params.keys())
            .copied()
            .collect();
        candidates.sort_unstable();
        let close = suggest::suggest(&name.text, candidates);
        for c in &close {
            self.suggested
                .extend(self.names.lets.get(c).map(|&i| Ref::Let(i)));
            self.suggested
                .extend(self.names.params.get(c).map(|&(i, _)| Ref::Param(i)));
        }
        suggest::did_you_mean(&close)
            .map(|help| format!("`{}` is taken as a marker; {help}", name.text))
    }

    fn mismatch(&mut self, expr: &ast::Expr, expected: &str, found: Type) {
        let mut d = Diagnostic::new(
            &codes::TYPE_MISMATCH,
            format!("expected {expected}, found {}", found.with_article()),
        )
        .with_primary(expr.span, format!("this is {}", found.with_article()));
        let misspelt = self.misspelt(expr, found);
        let help = match (&expr.kind, found) {
            _ if misspelt.is_some() => misspelt,
            // A fraction with a unit: without it, the number must still be
            // a fraction, or the fix would only trade this error for the
            // `lerp_fraction` warning.
            (ExprKind::Length { text, value, .. }, Type::Length) if expected == "a Number" => {
                Some(if (0.0..=1.0).contains(value) {
                    format!("a fraction has no unit: `{text}`")
                } else {
                    "the third argument of `lerp` is a fraction of the way from the first point to the second (0 is the first, 1 the second, `0.5` halfway), not a distance; to move a point by a distance, use `offset(P, y = ...)`".to_string()
                })
            }
            // `collinear`'s height given as a bare number: a rigger who
            // writes `at = 0.5` most likely means halfway (which is
            // `lerp`), or a height in metres; a larger number is most
            // likely millimetres.
            (ExprKind::Number { text, value }, Type::Number) if expected == "a Point or a Length" => {
                Some(if (0.0..=1.0).contains(value) {
                    format!("`at` is a height, not a fraction: write a length such as `{text}m`; for the point {text} of the way from the first point to the second, write `lerp(A, B, {text})`")
                } else if value.abs() < 3.0 {
                    format!("add a unit: `{text}m`")
                } else {
                    format!("add a unit: `{text}mm`")
                })
            }
            (ExprKind::Number { text, .. }, Type::Number) if expected.contains("Length") => {
                Some(format!("add a unit: `{text}mm`"))
            }
            (_, Type::Length) if expected == "a Point" => Some(
                "a Length is one coordinate; build a point with `point(x = ..., y = ..., z = ...)` or move one with `offset(...)`".to_string(),
            ),
            (_, Type::Point) if expected.contains("Length") => {
                Some("take one coordinate of the point, e.g. `P.up` or `P.y`".to_string())
            }
            (_, Type::Point) if expected == "a Number" => {
                Some("a fraction is a plain number such as `0.5`".to_string())
            }
            (_, Type::Number) if expected == "a Point" => {
                Some("a Point is a marker, a joint or a rule function such as `avg(...)`".to_string())
            }
            _ => None,
        };
        if let Some(help) = help {
            d = d.with_help(help);
        }
        self.errors.push(d);
    }

    fn call(
        &mut self,
        span: Span,
        function: &ast::Name,
        args: &[ast::Arg],
        depth: usize,
    ) -> Option<Value> {
        match function.text.as_str() {
            "frame" => self
                .frame_call(span, function, args, depth)
                .map(Value::Frame),
            "local" => {
                let (positional, named) = self.arguments(function, args, &["x", "y", "z"], depth);
                let base =
                    self.exact_positional(span, function, &positional, 1, "one frame", depth);
                let frame = base
                    .and_then(|e| e.first().copied())
                    .and_then(|e| self.frame(e, depth));
                let by = self.components(span, function, &named, depth)?;
                Some(Value::Point(Point::Local {
                    frame: Box::new(frame?),
                    by,
                    span,
                }))
            }
            "chord" => {
                let (positional, named) =
                    self.arguments(function, args, &["toward", "plane", "depth"], depth);
                let base =
                    self.exact_positional(span, function, &positional, 1, "one marker", depth);
                let marker = base
                    .and_then(|e| e.first().copied())
                    .and_then(|e| self.point(e, depth));
                let missing: Vec<&str> = ["toward", "plane", "depth"]
                    .into_iter()
                    .zip(named.iter())
                    .filter(|(_, e)| e.is_none())
                    .map(|(n, _)| n)
                    .collect();
                if !missing.is_empty() {
                    self.missing(
                        span,
                        function,
                        &missing,
                        "the joint it aims toward, a point of its plane and the depth",
                    );
                }
                let toward = named[0].and_then(|e| self.point(e, depth));
                let plane = named[1].and_then(|e| self.point(e, depth));
                let depth_length = named[2].and_then(|e| self.length(e, depth));
                Some(Value::Point(Point::Chord {
                    marker: Box::new(marker?),
                    toward: Box::new(toward?),
                    plane: Box::new(plane?),
                    depth: depth_length?,
                    span,
                }))
            }
            "cross" => {
                let (positional, _) = self.arguments(function, args, &[], depth);
                let parts =
                    self.exact_positional(span, function, &positional, 2, "two vectors", depth)?;
                let a = parts.first().and_then(|e| self.vector(e, depth));
                let b = parts.get(1).and_then(|e| self.vector(e, depth));
                Some(Value::Direction(Vector::Cross {
                    a: Box::new(a?),
                    b: Box::new(b?),
                    span,
                }))
            }
            "dist" => {
                let (positional, _) = self.arguments(function, args, &[], depth);
                let parts =
                    self.exact_positional(span, function, &positional, 2, "two points", depth)?;
                let a = parts.first().and_then(|e| self.point(e, depth));
                let b = parts.get(1).and_then(|e| self.point(e, depth));
                Some(Value::Length(Length::Dist {
                    a: Box::new(a?),
                    b: Box::new(b?),
                    span,
                }))
            }
            name @ ("sin" | "cos" | "sqrt") => {
                let (positional, _) = self.arguments(function, args, &[], depth);
                let parts =
                    self.exact_positional(span, function, &positional, 1, "one number", depth)?;
                let arg = parts.first().and_then(|e| self.number(e, depth))?;
                let function = match name {
                    "sin" => NumberFunction::Sin,
                    "cos" => NumberFunction::Cos,
                    _ => NumberFunction::Sqrt,
                };
                Some(Value::Number(Number::Function {
                    function,
                    arg: Box::new(arg),
                    span,
                }))
            }
            _ => self
                .point_call(span, function, args, depth)
                .map(Value::Point),
        }
    }

    /// The named `x`, `y`, `z` Lengths of `offset` and `local`: at least
    /// one. `None` when one is missing or has errors.
    fn components(
        &mut self,
        span: Span,
        function: &ast::Name,
        named: &[Option<&ast::Expr>],
        depth: usize,
    ) -> Option<[Option<Length>; 3]> {
        if named.iter().all(Option::is_none) {
            let moves = if function.text == "local" {
                "names no distance along the frame's axes"
            } else {
                "moves the point along no axis"
            };
            self.errors.push(
                Diagnostic::new(
                    &codes::MISSING_ARGUMENT,
                    format!(
                        "`{}` needs at least one of the arguments `x`, `y` and `z`",
                        function.text
                    ),
                )
                .with_primary(span, moves)
                .with_help("add the distance to move by, e.g. `y = -20mm`"),
            );
            return None;
        }
        let mut by: [Option<Length>; 3] = [None, None, None];
        let mut ok = true;
        for (slot, expr) in by.iter_mut().zip(named.iter()) {
            if let Some(expr) = expr {
                *slot = self.length(expr, depth);
                ok &= slot.is_some();
            }
        }
        ok.then_some(by)
    }

    /// `frame(origin = P, A1 = V1, A2 = V2)`: two different axes, in the
    /// order written (the first is kept exactly).
    fn frame_call(
        &mut self,
        span: Span,
        function: &ast::Name,
        args: &[ast::Arg],
        depth: usize,
    ) -> Option<Frame> {
        let (positional, named) = self.arguments(function, args, &["origin", "x", "y", "z"], depth);
        if let Some(first) = positional.first() {
            self.errors.push(
                Diagnostic::new(
                    &codes::WRONG_ARITY,
                    format!(
                        "`frame` takes only named arguments, found {}",
                        words::count(positional.len(), "positional argument")
                    ),
                )
                .with_primary(first.span, "unexpected argument")
                .with_help(
                    "write `frame(origin = P, x = V1, y = V2)`, with two of `x`, `y` and `z`",
                ),
            );
            for expr in &positional {
                let _ = self.value(expr, depth);
            }
        }
        // The axes in the order written (a repeated one was reported by
        // `arguments`; its first use counts).
        let mut axes: Vec<(Axis, &ast::Arg)> = Vec::new();
        let mut repeated = false;
        for arg in args {
            let axis = match arg.name.as_ref().map(|n| n.text.as_str()) {
                Some("x") => Axis::X,
                Some("y") => Axis::Y,
                Some("z") => Axis::Z,
                _ => continue,
            };
            if axes.iter().any(|(a, _)| *a == axis) {
                repeated = true;
            } else {
                axes.push((axis, arg));
            }
        }
        let origin = match named[0] {
            Some(expr) => self.point(expr, depth),
            None => {
                self.missing(
                    span,
                    function,
                    &["origin"],
                    "the frame's origin: `origin = P`",
                );
                None
            }
        };
        let vectors: Vec<Option<Vector>> = axes
            .iter()
            .map(|(_, arg)| self.vector(&arg.value, depth))
            .collect();
        match axes.as_slice() {
            [_, _] => {}
            // E0212 said it: one message for the one mistake.
            _ if repeated => return None,
            [_, _, third, ..] => {
                let name = third.1.name.as_ref().map_or(third.1.span, |n| n.span);
                self.errors.push(
                    Diagnostic::new(
                        &codes::FRAME_AXES,
                        "`frame` takes two axes, found three",
                    )
                    .with_primary(name, "a third axis")
                    .with_note("the third axis follows from the first two: it completes a right-handed frame")
                    .with_help(format!(
                        "remove `{} = ...`",
                        third.0.letter()
                    )),
                );
                return None;
            }
            found => {
                let given: Vec<&str> = found.iter().map(|(a, _)| a.letter()).collect();
                self.errors.push(
                    Diagnostic::new(
                        &codes::FRAME_AXES,
                        format!(
                            "`frame` takes two axes, found {}",
                            words::count_irregular(found.len(), "axis", "axes")
                        ),
                    )
                    .with_primary(span, if given.is_empty() { "no axis given".to_string() } else { format!("only `{}` given", given.join("")) })
                    .with_note("the first axis is kept exactly, the second is made orthogonal to it, the third completes the right-handed frame")
                    .with_help("give two different axes out of `x`, `y` and `z`, e.g. `frame(origin = P, y = A - B, x = C - P)`"),
                );
                return None;
            }
        }
        let mut vectors = vectors.into_iter();
        let (first, second) = (vectors.next().flatten(), vectors.next().flatten());
        Some(Frame::Build {
            origin: Box::new(origin?),
            first: (axes[0].0, Box::new(first?)),
            second: (axes[1].0, Box::new(second?)),
            span,
        })
    }

    fn point_call(
        &mut self,
        span: Span,
        function: &ast::Name,
        args: &[ast::Arg],
        depth: usize,
    ) -> Option<Point> {
        match function.text.as_str() {
            "avg" => {
                let (positional, _) = self.arguments(function, args, &[], depth);
                if positional.len() < 2 {
                    self.errors.push(
                        Diagnostic::new(
                            &codes::WRONG_ARITY,
                            format!("`avg` takes two or more points, found {}", positional.len()),
                        )
                        .with_primary(span, "needs at least two points")
                        .with_help("a joint on one marker is written as the marker's name alone"),
                    );
                }
                let points: Vec<Option<Point>> =
                    positional.iter().map(|e| self.point(e, depth)).collect();
                let points: Option<Vec<Point>> = points.into_iter().collect();
                let points = points?;
                (points.len() >= 2).then_some(Point::Avg { points, span })
            }
            "collinear" => {
                let (positional, named) = self.arguments(function, args, &["at"], depth);
                let ends =
                    self.exact_positional(span, function, &positional, 2, "two points", depth);
                let at = match named.first().copied().flatten() {
                    Some(expr) => self.height(expr, depth),
                    None => {
                        self.missing(
                            span,
                            function,
                            &["at"],
                            "the height: `at = MARKER` or `at = 120cm`",
                        );
                        None
                    }
                };
                let a = ends
                    .and_then(|e| e.first().copied())
                    .and_then(|e| self.point(e, depth));
                let b = ends
                    .and_then(|e| e.get(1).copied())
                    .and_then(|e| self.point(e, depth));
                Some(Point::Collinear {
                    a: Box::new(a?),
                    b: Box::new(b?),
                    at: at?,
                    span,
                })
            }
            "lerp" => {
                let (positional, _) = self.arguments(function, args, &[], depth);
                let parts = self.exact_positional(
                    span,
                    function,
                    &positional,
                    3,
                    "two points and a fraction",
                    depth,
                );
                let parts = parts?;
                let a = parts.first().and_then(|e| self.point(e, depth));
                let b = parts.get(1).and_then(|e| self.point(e, depth));
                let t = parts.get(2).and_then(|e| self.fraction(e, depth));
                Some(Point::Lerp {
                    a: Box::new(a?),
                    b: Box::new(b?),
                    t: t?,
                    span,
                })
            }
            "offset" => {
                let (positional, named) = self.arguments(function, args, &["x", "y", "z"], depth);
                let base =
                    self.exact_positional(span, function, &positional, 1, "one point", depth);
                let point = base
                    .and_then(|e| e.first().copied())
                    .and_then(|e| self.point(e, depth));
                let by = self.components(span, function, &named, depth)?;
                Some(Point::Offset {
                    point: Box::new(point?),
                    by,
                    span,
                })
            }
            "point" => {
                let (positional, named) = self.arguments(function, args, &["x", "y", "z"], depth);
                if let Some(first) = positional.first() {
                    self.errors.push(
                        Diagnostic::new(
                            &codes::WRONG_ARITY,
                            format!(
                                "`point` takes only named coordinates, found {}",
                                words::count(positional.len(), "positional argument")
                            ),
                        )
                        .with_primary(first.span, "unexpected argument")
                        .with_help("write `point(x = ..., y = ..., z = ...)`"),
                    );
                }
                let missing: Vec<&str> = ["x", "y", "z"]
                    .into_iter()
                    .zip(named.iter())
                    .filter(|(_, e)| e.is_none())
                    .map(|(n, _)| n)
                    .collect();
                if !missing.is_empty() {
                    self.missing(span, function, &missing, "all three coordinates");
                }
                let coordinates: Vec<Option<Length>> = named
                    .iter()
                    .map(|e| e.and_then(|e| self.length(e, depth)))
                    .collect();
                if !missing.is_empty() || !positional.is_empty() {
                    return None;
                }
                let [x, y, z] = <[Option<Length>; 3]>::try_from(coordinates).ok()?;
                Some(Point::Build {
                    coordinates: [x?, y?, z?],
                    span,
                })
            }
            other => {
                // Still check the arguments, so their own mistakes show up.
                for arg in args {
                    let _ = self.value(&arg.value, depth);
                }
                let close = if other.len() > 64 {
                    Vec::new()
                } else {
                    suggest::suggest(other, functions())
                };
                let help = suggest::did_you_mean(&close).unwrap_or_else(|| {
                    format!(
                        "the rule functions are {}",
                        suggest::list(&functions().collect::<Vec<_>>())
                    )
                });
                self.errors.push(
                    Diagnostic::new(
                        &codes::UNKNOWN_FUNCTION,
                        format!("unknown rule function `{other}`"),
                    )
                    .with_primary(function.span, "not a rule function")
                    .with_help(help),
                );
                None
            }
        }
    }

    /// `collinear`'s height: a Point (its up coordinate) or a Length.
    fn height(&mut self, expr: &ast::Expr, depth: usize) -> Option<Height> {
        match self.value(expr, depth)? {
            Value::Point(p) => Some(Height::Point(Box::new(p))),
            Value::Length(l) => Some(Height::Length(l)),
            other => {
                self.mismatch(expr, "a Point or a Length", Type::of(&other));
                None
            }
        }
    }

    /// `lerp`'s fraction: a Number; a literal is warned about outside
    /// [0, 1].
    fn fraction(&mut self, expr: &ast::Expr, depth: usize) -> Option<Number> {
        let t = self.number(expr, depth)?;
        // A literal that overflowed was already reported by the parser
        // (E0102); one diagnostic per root cause.
        if let Some(t) = t
            .literal()
            .filter(|t| t.is_finite() && !(0.0..=1.0).contains(t))
        {
            self.lints.push(
                Diagnostic::new(
                    &codes::LERP_FRACTION,
                    format!("the `lerp` fraction {t} is outside [0, 1]"),
                )
                .with_primary(expr.span, "extrapolates beyond the two points")
                .with_note("`lerp(A, B, T)` is `A + T * (B - A)`: 0 is A, 1 is B")
                .with_help("use a fraction between 0 and 1, or `allow lerp_fraction`"),
            );
        }
        Some(t)
    }

    /// Splits a call's arguments into positional ones and the named ones
    /// the function takes (in the order of `allowed`), reporting unknown
    /// and repeated names.
    fn arguments<'e>(
        &mut self,
        function: &ast::Name,
        args: &'e [ast::Arg],
        allowed: &[&str],
        depth: usize,
    ) -> (Vec<&'e ast::Expr>, Vec<Option<&'e ast::Expr>>) {
        let mut positional = Vec::new();
        let mut named: Vec<Option<&'e ast::Expr>> = vec![None; allowed.len()];
        let mut first_span: Vec<Option<Span>> = vec![None; allowed.len()];
        // One E0212 per argument name and call: a name given thousands of
        // times would otherwise show the call's line thousands of times.
        let mut repeated = vec![false; allowed.len()];
        for arg in args {
            let Some(name) = &arg.name else {
                positional.push(&arg.value);
                continue;
            };
            let Some(slot) = allowed.iter().position(|a| *a == name.text) else {
                let close = suggest::suggest(&name.text, allowed.iter().copied());
                let help = suggest::did_you_mean(&close).unwrap_or_else(|| {
                    if allowed.is_empty() {
                        format!("`{}` takes its arguments without names", function.text)
                    } else {
                        format!("`{}` takes {}", function.text, suggest::list(allowed))
                    }
                });
                self.errors.push(
                    Diagnostic::new(
                        &codes::UNKNOWN_ARGUMENT,
                        format!("`{}` has no argument named `{}`", function.text, name.text),
                    )
                    .with_primary(name.span, "unknown argument")
                    .with_help(help),
                );
                let _ = self.value(&arg.value, depth);
                continue;
            };
            if let Some(first) = first_span.get(slot).copied().flatten() {
                if repeated.get(slot).copied().unwrap_or(true) {
                    continue;
                }
                if let Some(r) = repeated.get_mut(slot) {
                    *r = true;
                }
                self.errors.push(
                    Diagnostic::new(
                        &codes::DUPLICATE_ARGUMENT,
                        format!("the argument `{}` is given twice", name.text),
                    )
                    .with_primary(name.span, "given again here")
                    .with_secondary(first, "first given here")
                    .with_help("remove one of them"),
                );
                continue;
            }
            if let (Some(s), Some(n)) = (first_span.get_mut(slot), named.get_mut(slot)) {
                *s = Some(name.span);
                *n = Some(&arg.value);
            }
        }
        (positional, named)
    }

    /// Checks that exactly `count` positional arguments were given.
    fn exact_positional<'e>(
        &mut self,
        span: Span,
        function: &ast::Name,
        positional: &'e [&'e ast::Expr],
        count: usize,
        what: &str,
        depth: usize,
    ) -> Option<&'e [&'e ast::Expr]> {
        if positional.len() == count {
            return Some(positional);
        }
        let mut d = Diagnostic::new(
            &codes::WRONG_ARITY,
            format!(
                "`{}` takes {what}, found {}",
                function.text,
                words::count(positional.len(), "argument")
            ),
        );
        d = match positional.get(count) {
            Some(extra) => d.with_primary(extra.span, "unexpected argument"),
            None => d.with_primary(span, format!("expected {what}")),
        };
        let signature = signature(&function.text);
        self.errors
            .push(d.with_help(format!("write `{signature}`")));
        // Still check what was given, so its mistakes show up too.
        for expr in positional {
            let _ = self.value(expr, depth);
        }
        None
    }

    fn missing(&mut self, span: Span, function: &ast::Name, names: &[&str], what: &str) {
        let assignments: Vec<String> = names.iter().map(|n| format!("{n} = ...")).collect();
        let assignments: Vec<&str> = assignments.iter().map(String::as_str).collect();
        self.errors.push(
            Diagnostic::new(
                &codes::MISSING_ARGUMENT,
                format!(
                    "`{}` is missing {}",
                    function.text,
                    if names.len() == 1 {
                        format!("the argument `{}`", names.join(""))
                    } else {
                        format!("the arguments {}", suggest::list(names))
                    }
                ),
            )
            .with_primary(span, format!("needs {what}"))
            .with_help(format!("add {}", suggest::list(&assignments))),
        );
    }
}
