//! The checked skeleton: names resolved, inheritance applied, types
//! checked, and the joints in an evaluation order. Built only from
//! skeletons without errors; `eval` relies on every invariant below.

use crate::source::Span;
use crate::syntax::ast::Axis;

/// Index of a joint in [`Skeleton::joints`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct JointId(pub u32);

impl JointId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// All skeletons of a file (and what they were built from).
#[derive(Debug, Clone, Default)]
pub struct Program {
    /// The skeletons defined in the root file, in file order. A skeleton
    /// with errors is absent.
    pub skeletons: Vec<Skeleton>,
    /// `//!` lines of the root file.
    pub file_docs: Vec<String>,
}

/// One resolved skeleton.
///
/// Invariants: `joints[0]` is the root; joints are in depth-first
/// pre-order (children in the order written, inherited joints first);
/// every `parent` precedes its children; `eval_order` lists every joint
/// once, each after every joint its rule uses.
#[derive(Debug, Clone)]
pub struct Skeleton {
    pub name: String,
    pub name_span: Span,
    /// `///` lines before the skeleton.
    pub docs: Vec<String>,
    /// The capture's vertical axis (`up = ...`, default `y`); with
    /// `up = auto`, `y` until `eval` finds the axis the rest pose stands
    /// along (see [`Skeleton::standing_along`]).
    pub up: Axis,
    /// `up = auto`: `up` is the default, to be found from the rest pose.
    pub up_auto: bool,
    /// Where `up` was set (in this skeleton or the base it inherits it
    /// from); None when it is the default `y`.
    pub up_span: Option<Span>,
    /// The marker set declared with `: NAME`, if any.
    pub markerset: Option<String>,
    pub joints: Vec<Joint>,
    pub eval_order: Vec<JointId>,
    /// Lints allowed by `allow NAME` in this skeleton or its bases.
    pub allowed_lints: Vec<String>,
    /// The subject parameters (`param NAME: TYPE [= DEFAULT]`), inherited
    /// ones first, each once (a re-declaration in a derived skeleton
    /// replaces the base's default in place).
    pub params: Vec<Param>,
}

impl Skeleton {
    /// This skeleton with `up` the capture's vertical axis as the build
    /// found it (`--capture-up`, the project file, or the axis of `up =
    /// auto`): what every stage after the rest pose evaluates with.
    pub fn standing_along(&self, up: Axis) -> Skeleton {
        Skeleton {
            up,
            up_auto: false,
            ..self.clone()
        }
    }

    pub fn joint(&self, id: JointId) -> &Joint {
        &self.joints[id.index()]
    }

    pub fn root(&self) -> JointId {
        JointId(0)
    }

    /// Every marker name a rule uses, each once, in first-use order.
    pub fn markers_used(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for joint in &self.joints {
            for point in std::iter::once(&joint.rule).chain(joint.orient.points()) {
                point.visit_markers(&mut |name, _| {
                    if !out.contains(&name) {
                        out.push(name);
                    }
                });
            }
        }
        out
    }
}

/// Index of a parameter in [`Skeleton::params`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ParamId(pub u32);

impl ParamId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A subject parameter: `param NAME: Length|Number [= DEFAULT]`. Its value
/// comes from outside the skeleton (`--param`, `--params FILE`, the
/// project file), resolved at the edge into `eval::params::ParamValues`,
/// else from its default.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    pub name: String,
    pub name_span: Span,
    pub ty: ParamType,
    /// The span of the default's expression; `None` when the parameter has
    /// no default (it must then be given a value).
    pub default_span: Option<Span>,
}

/// The type a parameter is declared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ParamType {
    /// In millimetres once given (a value needs its unit on the command
    /// line; Vicon files give millimetres).
    Length,
    /// A plain number; angles are Numbers in radians.
    Number,
}

impl ParamType {
    /// The type as the language writes it.
    pub fn keyword(self) -> &'static str {
        match self {
            ParamType::Length => "Length",
            ParamType::Number => "Number",
        }
    }
}

/// One joint.
#[derive(Debug, Clone)]
pub struct Joint {
    pub name: String,
    pub name_span: Span,
    pub parent: Option<JointId>,
    pub children: Vec<JointId>,
    pub rule: Point,
    /// `///` lines before the joint (or its XML element).
    pub docs: Vec<String>,
    /// Its `orient` statement's points; `None` parts take the defaults
    /// (aim: the first child, up: the second child).
    pub orient: Orient,
}

/// A joint's explicit aim and up points (`orient aim = ..., up = ...`),
/// `None` where the default applies.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Orient {
    pub aim: Option<Point>,
    pub up: Option<Point>,
}

impl Orient {
    /// The explicit points, aim first.
    pub fn points(&self) -> impl Iterator<Item = &Point> {
        self.aim.iter().chain(self.up.iter())
    }
}

/// An expression of type Point.
#[derive(Debug, Clone, PartialEq)]
pub enum Point {
    /// A marker of the capture, by name.
    Marker { name: String, span: Span },
    /// Another joint's position.
    Joint { joint: JointId, span: Span },
    /// `avg(P, P, ...)`: two or more points.
    Avg { points: Vec<Point>, span: Span },
    /// `collinear(A, B, at = H)`.
    Collinear {
        a: Box<Point>,
        b: Box<Point>,
        at: Height,
        span: Span,
    },
    /// `lerp(A, B, T)`.
    Lerp {
        a: Box<Point>,
        b: Box<Point>,
        t: f64,
        span: Span,
    },
    /// `offset(P, x = L, y = L, z = L)`: at least one of the three.
    Offset {
        point: Box<Point>,
        by: [Option<Length>; 3],
        span: Span,
    },
    /// `point(x = L, y = L, z = L)`.
    Build {
        coordinates: [Length; 3],
        span: Span,
    },
    /// `RULE else RULE`.
    Else {
        first: Box<Point>,
        fallback: Box<Point>,
        span: Span,
    },
}

impl Point {
    pub fn span(&self) -> Span {
        match self {
            Point::Marker { span, .. }
            | Point::Joint { span, .. }
            | Point::Avg { span, .. }
            | Point::Collinear { span, .. }
            | Point::Lerp { span, .. }
            | Point::Offset { span, .. }
            | Point::Build { span, .. }
            | Point::Else { span, .. } => *span,
        }
    }

    /// Calls `f` for every marker use in this expression, fallbacks
    /// included.
    pub fn visit_markers<'a>(&'a self, f: &mut dyn FnMut(&'a str, Span)) {
        self.visit(&mut |p| {
            if let Point::Marker { name, span } = p {
                f(name, *span);
            }
        });
    }

    /// Calls `f` for every joint this expression uses, fallbacks included.
    pub fn visit_joints(&self, f: &mut dyn FnMut(JointId, Span)) {
        self.visit(&mut |p| {
            if let Point::Joint { joint, span } = p {
                f(*joint, *span);
            }
        });
    }

    /// Pre-order walk over every Point sub-expression.
    pub fn visit<'a>(&'a self, f: &mut dyn FnMut(&'a Point)) {
        f(self);
        match self {
            Point::Marker { .. } | Point::Joint { .. } => {}
            Point::Avg { points, .. } => points.iter().for_each(|p| p.visit(f)),
            Point::Collinear { a, b, at, .. } => {
                a.visit(f);
                b.visit(f);
                at.visit(f);
            }
            Point::Lerp { a, b, .. } => {
                a.visit(f);
                b.visit(f);
            }
            Point::Offset { point, by, .. } => {
                point.visit(f);
                by.iter().flatten().for_each(|l| l.visit(f));
            }
            Point::Build { coordinates, .. } => coordinates.iter().for_each(|l| l.visit(f)),
            Point::Else {
                first, fallback, ..
            } => {
                first.visit(f);
                fallback.visit(f);
            }
        }
    }
}

/// The height argument of `collinear`.
#[derive(Debug, Clone, PartialEq)]
pub enum Height {
    /// Its coordinate along the skeleton's `up` axis is used.
    Point(Box<Point>),
    Length(Length),
}

impl Height {
    fn visit<'a>(&'a self, f: &mut dyn FnMut(&'a Point)) {
        match self {
            Height::Point(p) => p.visit(f),
            Height::Length(l) => l.visit(f),
        }
    }
}

/// An expression of type Length.
#[derive(Debug, Clone, PartialEq)]
pub enum Length {
    /// A literal, stored in millimetres; `eval` converts it to the
    /// capture's unit.
    Literal { millimetres: f64, span: Span },
    /// `P.x`, `P.y`, `P.z`.
    Component {
        point: Box<Point>,
        axis: Axis,
        span: Span,
    },
    /// `P.up`: along the skeleton's `up`, which `--capture-up` or `up =
    /// auto` may settle only when the skeleton is built on a capture.
    Up { point: Box<Point>, span: Span },
}

impl Length {
    pub fn span(&self) -> Span {
        match self {
            Length::Literal { span, .. }
            | Length::Component { span, .. }
            | Length::Up { span, .. } => *span,
        }
    }

    fn visit<'a>(&'a self, f: &mut dyn FnMut(&'a Point)) {
        if let Length::Component { point, .. } | Length::Up { point, .. } = self {
            point.visit(f);
        }
    }
}
