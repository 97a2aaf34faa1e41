//! The syntax tree of a `.skel` file, exactly as written (no names
//! resolved, no types checked). The XML front end produces the same tree.
//!
//! Every node keeps its span. Comments are kept as trivia on the node they
//! precede so that the formatter can print them back; doc comments (`///`,
//! `//!`) are kept as `docs` because they also reach the MEL output.

use crate::source::{FileId, Span};

/// A whole file.
#[derive(Debug, Clone, PartialEq)]
pub struct File {
    pub file: FileId,
    /// `//!` lines at the top of the file, without the `//!` marker.
    pub docs: Vec<String>,
    pub items: Vec<Item>,
    /// Comments after the last item.
    pub trailing_comments: Vec<Comment>,
}

/// A `//` or `/* */` comment, with its text including the delimiters.
#[derive(Debug, Clone, PartialEq)]
pub struct Comment {
    pub text: String,
    pub span: Span,
    /// True when the comment stands on the same line as the code before it
    /// (`joint a = LASI // left hip`).
    pub trailing: bool,
}

/// A name as written: an identifier or, for marker names that are not
/// identifiers, a string (`"R.ASIS"`). Both name the same marker.
#[derive(Debug, Clone, PartialEq)]
pub struct Name {
    /// The name without quotes and with escapes resolved.
    pub text: String,
    pub span: Span,
    pub quoted: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    Use(Use),
    MarkerSet(MarkerSet),
    Skeleton(Skeleton),
}

impl Item {
    pub fn span(&self) -> Span {
        match self {
            Item::Use(u) => u.span,
            Item::MarkerSet(m) => m.span,
            Item::Skeleton(s) => s.span,
        }
    }
}

/// `use "PATH"`.
#[derive(Debug, Clone, PartialEq)]
pub struct Use {
    pub comments: Vec<Comment>,
    /// The path as written, without quotes.
    pub path: String,
    pub path_span: Span,
    pub span: Span,
}

/// `markerset NAME { MARKER ... }`.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerSet {
    pub comments: Vec<Comment>,
    pub docs: Vec<String>,
    pub name: Name,
    pub markers: Vec<MarkerEntry>,
    /// Comments before the closing `}`.
    pub closing_comments: Vec<Comment>,
    pub span: Span,
}

/// One marker of a marker set, with the comments before it.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerEntry {
    pub comments: Vec<Comment>,
    pub name: Name,
    /// Whether a line break comes before the marker in the source. Authors
    /// group markers by line (one body part or side a line); the formatter
    /// keeps those lines. False in trees not read from `.skel` text.
    pub starts_line: bool,
}

/// `skeleton NAME [: MARKERSET] [extends BASE] { BODY }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Skeleton {
    pub comments: Vec<Comment>,
    pub docs: Vec<String>,
    pub name: Name,
    pub markerset: Option<Name>,
    pub extends: Option<Name>,
    pub body: Vec<Statement>,
    pub closing_comments: Vec<Comment>,
    pub span: Span,
}

/// One statement of a skeleton body.
#[derive(Debug, Clone, PartialEq)]
pub enum Statement {
    /// `up = x | y | z | auto`.
    Up {
        comments: Vec<Comment>,
        axis: UpAxis,
        axis_span: Span,
        span: Span,
    },
    /// `allow LINT_NAME`.
    Allow {
        comments: Vec<Comment>,
        lint: Name,
        span: Span,
    },
    /// `joint NAME = RULE [under PARENT] [{ ... }]`.
    Joint(Joint),
    /// `remove NAME`.
    Remove {
        comments: Vec<Comment>,
        name: Name,
        span: Span,
    },
    /// `remap NAME = RULE`.
    Remap {
        comments: Vec<Comment>,
        name: Name,
        rule: Expr,
        span: Span,
    },
    /// `orient NAME aim = POINT, up = POINT`: the orientation of an
    /// inherited joint (`joint` is always `Some` here).
    Orient(Orient),
    /// `param NAME: Length|Number [= DEFAULT]`.
    Param(Param),
    /// `let NAME = VALUE`.
    Let(Let),
}

/// `param NAME: Length|Number [= DEFAULT]`: a subject measurement, given
/// from outside the skeleton or by its default.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    pub comments: Vec<Comment>,
    /// `///` lines before it.
    pub docs: Vec<String>,
    pub name: Name,
    pub ty: ParamType,
    pub ty_span: Span,
    pub default: Option<Expr>,
    pub span: Span,
}

/// The type a `param` is declared with, as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ParamType {
    Length,
    Number,
}

impl ParamType {
    pub fn keyword(self) -> &'static str {
        match self {
            ParamType::Length => "Length",
            ParamType::Number => "Number",
        }
    }
}

/// `let NAME = VALUE`: a named value of any type; no joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Let {
    pub comments: Vec<Comment>,
    /// `///` lines before it.
    pub docs: Vec<String>,
    pub name: Name,
    pub value: Expr,
    pub span: Span,
}

/// `orient [NAME] aim = POINT, up = POINT` (either part optional): which
/// point a joint's X axis aims at and which its Y axis turns toward.
#[derive(Debug, Clone, PartialEq)]
pub struct Orient {
    pub comments: Vec<Comment>,
    /// The joint it orients, at skeleton level; `None` in a joint's block
    /// (the block's joint).
    pub joint: Option<Name>,
    pub aim: Option<Expr>,
    pub up: Option<Expr>,
    pub span: Span,
}

impl Statement {
    pub fn span(&self) -> Span {
        match self {
            Statement::Up { span, .. }
            | Statement::Allow { span, .. }
            | Statement::Remove { span, .. }
            | Statement::Remap { span, .. } => *span,
            Statement::Joint(j) => j.span,
            Statement::Orient(o) => o.span,
            Statement::Param(p) => p.span,
            Statement::Let(l) => l.span,
        }
    }
}

/// A joint and its children.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub comments: Vec<Comment>,
    /// `///` lines before the joint, without the `///` marker.
    pub docs: Vec<String>,
    pub name: Name,
    pub rule: Expr,
    /// `under PARENT`: attach below an inherited joint.
    pub under: Option<Name>,
    pub children: Vec<Joint>,
    /// The `orient` statement of its block, before or after the children
    /// (the formatter prints it first).
    pub orient: Option<Box<Orient>>,
    /// Comments before the closing `}` of the children block.
    pub closing_comments: Vec<Comment>,
    /// Whether the joint was written with a `{ }` block (even an empty one).
    pub has_block: bool,
    pub span: Span,
}

/// The capture's vertical axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }

    pub fn letter(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
        }
    }
}

/// What `up = ...` says: an axis, or `auto` (the axis the rest pose
/// stands along, found when the skeleton is built on a capture).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum UpAxis {
    Axis(Axis),
    Auto,
}

impl UpAxis {
    /// The word written after `up =`.
    pub fn word(self) -> &'static str {
        match self {
            UpAxis::Axis(axis) => axis.letter(),
            UpAxis::Auto => "auto",
        }
    }
}

/// A length unit suffix.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Unit {
    Mm,
    Cm,
    M,
}

impl Unit {
    /// How many millimetres one unit is.
    pub fn in_mm(self) -> f64 {
        match self {
            Unit::Mm => 1.0,
            Unit::Cm => 10.0,
            Unit::M => 1000.0,
        }
    }

    pub fn suffix(self) -> &'static str {
        match self {
            Unit::Mm => "mm",
            Unit::Cm => "cm",
            Unit::M => "m",
        }
    }
}

/// A rule expression.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    /// A marker or joint name (which one is decided by `resolve`).
    Name(Name),
    /// A bare number: `0.15`, `-3`, `1e-3`. `text` is the literal as
    /// written, kept for the formatter.
    Number { value: f64, text: String },
    /// A number with a unit: `-20mm`. `text` is the number part as written.
    Length {
        value: f64,
        text: String,
        unit: Unit,
    },
    /// `FUNCTION(ARG, ..., NAME = ARG, ...)`.
    Call { function: Name, args: Vec<Arg> },
    /// `P.x`, `P.y`, `P.z`, `P.up`.
    Component {
        point: Box<Expr>,
        component: Component,
        component_span: Span,
    },
    /// `RULE else RULE`.
    Else {
        first: Box<Expr>,
        fallback: Box<Expr>,
    },
    /// A number with the suffix `deg`: an angle, a Number in radians once
    /// resolved. `value` is in degrees as written.
    Degrees { value: f64, text: String },
    /// `A + B`, `A - B`, `A * B`, `A / B`.
    Binary {
        op: BinaryOp,
        op_span: Span,
        left: Box<Expr>,
        right: Box<Expr>,
    },
    /// `-A` (a `-` right before a digit is part of the number instead).
    Negate { operand: Box<Expr> },
    /// `(A)`: kept, so that `fmt` prints the parentheses that were written.
    Paren { inner: Box<Expr> },
    /// A rule that did not parse; the syntax error is reported. The joint
    /// keeps its place in the tree so that its children are still
    /// checked, and no later stage reports anything about this rule (its
    /// skeleton never reaches the IR). `names` are the names the broken
    /// text mentions, so that the markers it uses do not read as unused.
    Error { names: Vec<Name> },
}

impl ExprKind {
    /// Whether this is a rule that did not parse ([`ExprKind::Error`]).
    pub fn is_error(&self) -> bool {
        matches!(self, ExprKind::Error { .. })
    }
}

/// A binary operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BinaryOp {
    Add,
    Sub,
    Mul,
    Div,
}

impl BinaryOp {
    pub fn symbol(self) -> &'static str {
        match self {
            BinaryOp::Add => "+",
            BinaryOp::Sub => "-",
            BinaryOp::Mul => "*",
            BinaryOp::Div => "/",
        }
    }

    /// How tightly the operator binds: `*` and `/` tighter than `+`, `-`.
    pub fn precedence(self) -> u8 {
        match self {
            BinaryOp::Add | BinaryOp::Sub => Precedence::SUM,
            BinaryOp::Mul | BinaryOp::Div => Precedence::PRODUCT,
        }
    }
}

/// The binding strength of each form, loosest first; the formatter puts
/// parentheses around an operand that binds looser than its place needs.
pub struct Precedence;

impl Precedence {
    pub const ELSE: u8 = 0;
    pub const SUM: u8 = 1;
    pub const PRODUCT: u8 = 2;
    pub const NEGATE: u8 = 3;
    pub const POSTFIX: u8 = 4;
    pub const ATOM: u8 = 5;
}

impl Expr {
    /// How tightly this expression binds (see [`Precedence`]).
    pub fn precedence(&self) -> u8 {
        match &self.kind {
            ExprKind::Else { .. } => Precedence::ELSE,
            ExprKind::Binary { op, .. } => op.precedence(),
            ExprKind::Negate { .. } => Precedence::NEGATE,
            ExprKind::Component { .. } => Precedence::POSTFIX,
            _ => Precedence::ATOM,
        }
    }

    /// The expressions directly inside this one, in source order (call
    /// arguments' values included).
    pub fn children(&self) -> Vec<&Expr> {
        match &self.kind {
            ExprKind::Name(_)
            | ExprKind::Number { .. }
            | ExprKind::Length { .. }
            | ExprKind::Degrees { .. }
            | ExprKind::Error { .. } => Vec::new(),
            ExprKind::Call { args, .. } => args.iter().map(|a| &a.value).collect(),
            ExprKind::Component { point, .. } => vec![point],
            ExprKind::Else { first, fallback } => vec![first, fallback],
            ExprKind::Binary { left, right, .. } => vec![left, right],
            ExprKind::Negate { operand } => vec![operand],
            ExprKind::Paren { inner } => vec![inner],
        }
    }

    /// [`Expr::children`], mutably.
    pub fn children_mut(&mut self) -> Vec<&mut Expr> {
        match &mut self.kind {
            ExprKind::Name(_)
            | ExprKind::Number { .. }
            | ExprKind::Length { .. }
            | ExprKind::Degrees { .. }
            | ExprKind::Error { .. } => Vec::new(),
            ExprKind::Call { args, .. } => args.iter_mut().map(|a| &mut a.value).collect(),
            ExprKind::Component { point, .. } => vec![point],
            ExprKind::Else { first, fallback } => vec![first, fallback],
            ExprKind::Binary { left, right, .. } => vec![left, right],
            ExprKind::Negate { operand } => vec![operand],
            ExprKind::Paren { inner } => vec![inner],
        }
    }

    /// `A else B else C` from its alternatives in order (right-associative:
    /// `A else (B else C)`); `None` for no alternatives.
    pub fn else_chain(alternatives: Vec<Expr>) -> Option<Expr> {
        let mut rest = alternatives.into_iter().rev();
        let mut expr = rest.next()?;
        for first in rest {
            expr = Expr {
                span: first.span.to(expr.span),
                kind: ExprKind::Else {
                    first: Box::new(first),
                    fallback: Box::new(expr),
                },
            };
        }
        Some(expr)
    }
}

/// A call argument, positional or named.
#[derive(Debug, Clone, PartialEq)]
pub struct Arg {
    pub name: Option<Name>,
    pub value: Expr,
    pub span: Span,
}

/// Which coordinate `P.COMPONENT` takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Component {
    Axis(Axis),
    /// `.up`: the skeleton's `up` axis.
    Up,
    /// `F.origin`: a frame's origin.
    Origin,
}

impl Component {
    /// The component as written after the `.`.
    pub fn word(self) -> &'static str {
        match self {
            Component::Axis(axis) => axis.letter(),
            Component::Up => "up",
            Component::Origin => "origin",
        }
    }

    /// The component of a word (`x`, `y`, `z`, `up`, `origin`).
    pub fn from_word(word: &str) -> Option<Component> {
        Some(match word {
            "x" => Component::Axis(Axis::X),
            "y" => Component::Axis(Axis::Y),
            "z" => Component::Axis(Axis::Z),
            "up" => Component::Up,
            "origin" => Component::Origin,
            _ => return None,
        })
    }
}

impl File {
    /// The skeletons of the file, in order.
    pub fn skeletons(&self) -> impl Iterator<Item = &Skeleton> {
        self.items.iter().filter_map(|item| match item {
            Item::Skeleton(s) => Some(s),
            _ => None,
        })
    }

    /// The tree without its layout: every span set to the empty span at
    /// the start of the file, and names quoted exactly where the formatter
    /// quotes them. Two files that differ only in layout (whitespace,
    /// quoting, line ends) give equal results; the formatter's tests compare
    /// trees this way.
    pub fn without_layout(&self) -> File {
        let mut file = self.clone();
        let zero = Span {
            file: self.file,
            start: 0,
            end: 0,
        };
        let name = |n: &mut Name| {
            n.span = zero;
            n.quoted = !super::is_plain_name(&n.text);
        };
        let comments = |cs: &mut Vec<Comment>| cs.iter_mut().for_each(|c| c.span = zero);
        fn expr(e: &mut Expr, zero: Span) {
            e.span = zero;
            let name = |n: &mut Name| {
                n.span = zero;
                n.quoted = !super::is_plain_name(&n.text);
            };
            match &mut e.kind {
                ExprKind::Name(n) => name(n),
                ExprKind::Call { function, args } => {
                    name(function);
                    for arg in args.iter_mut() {
                        arg.span = zero;
                        if let Some(n) = &mut arg.name {
                            name(n);
                        }
                    }
                }
                ExprKind::Component { component_span, .. } => *component_span = zero,
                ExprKind::Binary { op_span, .. } => *op_span = zero,
                ExprKind::Error { names } => names.iter_mut().for_each(name),
                _ => {}
            }
            for child in e.children_mut() {
                expr(child, zero);
            }
        }
        fn orient(o: &mut Orient, zero: Span) {
            o.span = zero;
            o.comments.iter_mut().for_each(|c| c.span = zero);
            if let Some(n) = &mut o.joint {
                n.span = zero;
                n.quoted = !super::is_plain_name(&n.text);
            }
            for e in o.aim.iter_mut().chain(o.up.iter_mut()) {
                expr(e, zero);
            }
        }
        fn joint(j: &mut Joint, zero: Span) {
            j.span = zero;
            j.comments.iter_mut().for_each(|c| c.span = zero);
            j.closing_comments.iter_mut().for_each(|c| c.span = zero);
            for n in std::iter::once(&mut j.name).chain(j.under.as_mut()) {
                n.span = zero;
                n.quoted = !super::is_plain_name(&n.text);
            }
            expr(&mut j.rule, zero);
            if let Some(o) = &mut j.orient {
                orient(o, zero);
            }
            // Printing a block without children as `{}` keeps `has_block`.
            for child in &mut j.children {
                joint(child, zero);
            }
        }
        comments(&mut file.trailing_comments);
        for item in &mut file.items {
            match item {
                Item::Use(u) => {
                    comments(&mut u.comments);
                    u.path_span = zero;
                    u.span = zero;
                }
                Item::MarkerSet(m) => {
                    comments(&mut m.comments);
                    comments(&mut m.closing_comments);
                    name(&mut m.name);
                    m.span = zero;
                    for marker in &mut m.markers {
                        comments(&mut marker.comments);
                        name(&mut marker.name);
                        marker.starts_line = false;
                    }
                }
                Item::Skeleton(s) => {
                    comments(&mut s.comments);
                    comments(&mut s.closing_comments);
                    name(&mut s.name);
                    s.markerset.iter_mut().for_each(name);
                    s.extends.iter_mut().for_each(name);
                    s.span = zero;
                    for statement in &mut s.body {
                        match statement {
                            Statement::Up {
                                comments: cs,
                                axis_span,
                                span,
                                ..
                            } => {
                                comments(cs);
                                *axis_span = zero;
                                *span = zero;
                            }
                            Statement::Allow {
                                comments: cs,
                                lint,
                                span,
                            }
                            | Statement::Remove {
                                comments: cs,
                                name: lint,
                                span,
                            } => {
                                comments(cs);
                                name(lint);
                                *span = zero;
                            }
                            Statement::Remap {
                                comments: cs,
                                name: n,
                                rule,
                                span,
                            } => {
                                comments(cs);
                                name(n);
                                expr(rule, zero);
                                *span = zero;
                            }
                            Statement::Joint(j) => joint(j, zero),
                            Statement::Orient(o) => orient(o, zero),
                            Statement::Param(p) => {
                                comments(&mut p.comments);
                                name(&mut p.name);
                                p.ty_span = zero;
                                p.span = zero;
                                if let Some(default) = &mut p.default {
                                    expr(default, zero);
                                }
                            }
                            Statement::Let(l) => {
                                comments(&mut l.comments);
                                name(&mut l.name);
                                l.span = zero;
                                expr(&mut l.value, zero);
                            }
                        }
                    }
                }
            }
        }
        file
    }
}
