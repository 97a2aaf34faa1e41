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
    /// The named values (`let NAME = VALUE`), inherited ones first.
    pub lets: Vec<Let>,
    /// Every joint, `let` and parameter once, each after everything its
    /// rule, value or default uses (`eval_order` is its joints in the same
    /// order).
    pub order: Vec<Step>,
}

/// One entry of [`Skeleton::order`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Step {
    Joint(JointId),
    Let(LetId),
    Param(ParamId),
}

/// Index of a named value in [`Skeleton::lets`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LetId(pub u32);

impl LetId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// `let NAME = VALUE`: a named value; no joint is made for it.
#[derive(Debug, Clone, PartialEq)]
pub struct Let {
    pub name: String,
    pub name_span: Span,
    pub value: Value,
}

/// A typed value of the language.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Number(Number),
    Length(Length),
    Point(Point),
    Vector(Vector),
    /// A unit vector (`cross`, a frame's axes); a Vector where one is
    /// expected.
    Direction(Vector),
    Frame(Frame),
}

impl Value {
    /// The type's name with its article, for messages: `a Length`.
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Number(_) => "a Number",
            Value::Length(_) => "a Length",
            Value::Point(_) => "a Point",
            Value::Vector(_) => "a Vector",
            Value::Direction(_) => "a Direction",
            Value::Frame(_) => "a Frame",
        }
    }

    /// Calls `f` for every Point sub-expression (see [`Point::visit`]).
    pub fn visit_points<'a>(&'a self, f: &mut dyn FnMut(&'a Point)) {
        self.visit_nodes(&mut |node| {
            if let Node::Point(p) = node {
                f(p)
            }
        });
    }

    /// Every sub-expression, of every type, in pre-order: the one walk
    /// that the visits of points, `let`s and parameters filter.
    fn visit_nodes<'a>(&'a self, f: &mut dyn FnMut(Node<'a>)) {
        match self {
            Value::Number(n) => n.visit_nodes(f),
            Value::Length(l) => l.visit_nodes(f),
            Value::Point(p) => p.visit_nodes(f),
            Value::Vector(v) | Value::Direction(v) => v.visit_nodes(f),
            Value::Frame(frame) => frame.visit_nodes(f),
        }
    }

    /// Calls `f` for every `let` this value uses directly.
    pub fn visit_lets(&self, f: &mut dyn FnMut(LetId)) {
        self.visit_leaves(&mut |leaf| {
            if let Leaf::Let(id) = leaf {
                f(id)
            }
        });
    }

    /// Calls `f` for every parameter this value uses directly.
    pub fn visit_params(&self, f: &mut dyn FnMut(ParamId)) {
        self.visit_leaves(&mut |leaf| {
            if let Leaf::Param(id) = leaf {
                f(id)
            }
        });
    }

    fn visit_leaves(&self, f: &mut dyn FnMut(Leaf)) {
        self.visit_nodes(&mut |node| node.leaf().into_iter().for_each(&mut *f));
    }
}

/// A `let` or parameter use, for [`Value::visit_lets`].
#[derive(Debug, Clone, Copy)]
enum Leaf {
    Let(LetId),
    Param(ParamId),
}

/// One sub-expression of the typed IR, for the one walk over it.
#[derive(Clone, Copy)]
enum Node<'a> {
    Number(&'a Number),
    Length(&'a Length),
    Point(&'a Point),
    Vector(&'a Vector),
    Frame(&'a Frame),
}

impl Node<'_> {
    /// The `let` or parameter this node names, if it is such a leaf.
    fn leaf(self) -> Option<Leaf> {
        match self {
            Node::Number(Number::Let { id, .. })
            | Node::Length(Length::Let { id, .. })
            | Node::Point(Point::Let { id, .. })
            | Node::Vector(Vector::Let { id, .. })
            | Node::Frame(Frame::Let { id, .. }) => Some(Leaf::Let(*id)),
            Node::Number(Number::Param { param, .. })
            | Node::Length(Length::Param { param, .. }) => Some(Leaf::Param(*param)),
            _ => None,
        }
    }
}

/// `+`, `-`, `*`, `/` of two Numbers; `+` and `-` of Lengths and Vectors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Arith {
    Add,
    Sub,
    Mul,
    Div,
}

/// The functions of a Number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NumberFunction {
    Sin,
    Cos,
    Sqrt,
}

/// An expression of type Number.
#[derive(Debug, Clone, PartialEq)]
pub enum Number {
    Literal {
        value: f64,
        span: Span,
    },
    Param {
        param: ParamId,
        span: Span,
    },
    Let {
        id: LetId,
        span: Span,
    },
    Negate {
        operand: Box<Number>,
        span: Span,
    },
    Binary {
        op: Arith,
        a: Box<Number>,
        b: Box<Number>,
        span: Span,
    },
    /// `L / L`.
    Ratio {
        a: Box<Length>,
        b: Box<Length>,
        span: Span,
    },
    Function {
        function: NumberFunction,
        arg: Box<Number>,
        span: Span,
    },
    Else {
        first: Box<Number>,
        fallback: Box<Number>,
        span: Span,
    },
}

impl Number {
    pub fn span(&self) -> Span {
        match self {
            Number::Literal { span, .. }
            | Number::Param { span, .. }
            | Number::Let { span, .. }
            | Number::Negate { span, .. }
            | Number::Binary { span, .. }
            | Number::Ratio { span, .. }
            | Number::Function { span, .. }
            | Number::Else { span, .. } => *span,
        }
    }

    /// The value of a literal (`lerp`'s fraction lint looks at it).
    pub fn literal(&self) -> Option<f64> {
        match self {
            Number::Literal { value, .. } => Some(*value),
            _ => None,
        }
    }

    fn visit_nodes<'a>(&'a self, f: &mut dyn FnMut(Node<'a>)) {
        f(Node::Number(self));
        match self {
            Number::Literal { .. } | Number::Param { .. } | Number::Let { .. } => {}
            Number::Negate { operand, .. } => operand.visit_nodes(f),
            Number::Binary { a, b, .. }
            | Number::Else {
                first: a,
                fallback: b,
                ..
            } => {
                a.visit_nodes(f);
                b.visit_nodes(f);
            }
            Number::Ratio { a, b, .. } => {
                a.visit_nodes(f);
                b.visit_nodes(f);
            }
            Number::Function { arg, .. } => arg.visit_nodes(f),
        }
    }
}

/// An expression of type Vector (a displacement in the capture's unit) or
/// Direction (a unit vector).
#[derive(Debug, Clone, PartialEq)]
pub enum Vector {
    Let {
        id: LetId,
        span: Span,
    },
    /// `A - B` of two Points.
    Difference {
        a: Box<Point>,
        b: Box<Point>,
        span: Span,
    },
    Negate {
        operand: Box<Vector>,
        span: Span,
    },
    /// `V + V`, `V - V` (`op` is `Add` or `Sub`).
    Sum {
        op: Arith,
        a: Box<Vector>,
        b: Box<Vector>,
        span: Span,
    },
    /// `V * N`, `N * V`, `V / N` (`op` is `Mul` or `Div`).
    Scale {
        op: Arith,
        vector: Box<Vector>,
        by: Box<Number>,
        span: Span,
    },
    /// `D * L`, `L * D`.
    Along {
        direction: Box<Vector>,
        length: Box<Length>,
        span: Span,
    },
    /// `cross(U, V)`: the unit vector along U x V.
    Cross {
        a: Box<Vector>,
        b: Box<Vector>,
        span: Span,
    },
    /// `F.x`, `F.y`, `F.z`.
    Axis {
        frame: Box<Frame>,
        axis: Axis,
        span: Span,
    },
    Else {
        first: Box<Vector>,
        fallback: Box<Vector>,
        span: Span,
    },
}

impl Vector {
    pub fn span(&self) -> Span {
        match self {
            Vector::Let { span, .. }
            | Vector::Difference { span, .. }
            | Vector::Negate { span, .. }
            | Vector::Sum { span, .. }
            | Vector::Scale { span, .. }
            | Vector::Along { span, .. }
            | Vector::Cross { span, .. }
            | Vector::Axis { span, .. }
            | Vector::Else { span, .. } => *span,
        }
    }

    fn visit_nodes<'a>(&'a self, f: &mut dyn FnMut(Node<'a>)) {
        f(Node::Vector(self));
        match self {
            Vector::Let { .. } => {}
            Vector::Difference { a, b, .. } => {
                a.visit_nodes(f);
                b.visit_nodes(f);
            }
            Vector::Negate { operand, .. } => operand.visit_nodes(f),
            Vector::Sum { a, b, .. }
            | Vector::Cross { a, b, .. }
            | Vector::Else {
                first: a,
                fallback: b,
                ..
            } => {
                a.visit_nodes(f);
                b.visit_nodes(f);
            }
            Vector::Scale { vector, by, .. } => {
                vector.visit_nodes(f);
                by.visit_nodes(f);
            }
            Vector::Along {
                direction, length, ..
            } => {
                direction.visit_nodes(f);
                length.visit_nodes(f);
            }
            Vector::Axis { frame, .. } => frame.visit_nodes(f),
        }
    }
}

/// An expression of type Frame: a right-handed orthonormal frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Frame {
    Let {
        id: LetId,
        span: Span,
    },
    /// `frame(origin = P, A1 = V1, A2 = V2)`: the first axis exactly along
    /// V1, the second V2 made orthogonal to it, the third completing the
    /// right-handed frame.
    Build {
        origin: Box<Point>,
        first: (Axis, Box<Vector>),
        second: (Axis, Box<Vector>),
        span: Span,
    },
    Else {
        first: Box<Frame>,
        fallback: Box<Frame>,
        span: Span,
    },
}

impl Frame {
    pub fn span(&self) -> Span {
        match self {
            Frame::Let { span, .. } | Frame::Build { span, .. } | Frame::Else { span, .. } => *span,
        }
    }

    fn visit_nodes<'a>(&'a self, f: &mut dyn FnMut(Node<'a>)) {
        f(Node::Frame(self));
        match self {
            Frame::Let { .. } => {}
            Frame::Build {
                origin,
                first,
                second,
                ..
            } => {
                origin.visit_nodes(f);
                first.1.visit_nodes(f);
                second.1.visit_nodes(f);
            }
            Frame::Else {
                first, fallback, ..
            } => {
                first.visit_nodes(f);
                fallback.visit_nodes(f);
            }
        }
    }
}

impl Skeleton {
    /// Which parameters the joints need (`true` at a parameter's index):
    /// those their rules and `orient` points use, directly or through
    /// `let`s and the defaults of other needed parameters. A parameter
    /// that nothing needs (a removed limb's measurement, in a derived
    /// skeleton such as `std/cgm`'s `cgm_lower`) need not be given a value.
    pub fn needed_params(&self) -> Vec<bool> {
        let mut needed = vec![false; self.params.len()];
        let mut lets_seen = vec![false; self.lets.len()];
        let mut pending: Vec<Leaf> = Vec::new();
        for joint in &self.joints {
            for point in std::iter::once(&joint.rule).chain(joint.orient.points()) {
                point.visit_leaves(&mut |leaf| pending.push(leaf));
            }
        }
        while let Some(leaf) = pending.pop() {
            match leaf {
                Leaf::Let(id) => {
                    if !std::mem::replace(&mut lets_seen[id.index()], true) {
                        self.lets[id.index()]
                            .value
                            .visit_leaves(&mut |leaf| pending.push(leaf));
                    }
                }
                Leaf::Param(id) => {
                    if !std::mem::replace(&mut needed[id.index()], true) {
                        if let Some(default) = &self.params[id.index()].default {
                            default.visit_leaves(&mut |leaf| pending.push(leaf));
                        }
                    }
                }
            }
        }
        needed
    }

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

    /// Every marker name a rule, `orient` point, `let` or parameter
    /// default uses, each once, in first-use order.
    pub fn markers_used(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        self.visit_markers(&mut |name, _| {
            if !out.contains(&name) {
                out.push(name);
            }
        });
        out
    }

    /// Calls `f` for every marker use of the skeleton's rules, `orient`
    /// points, `let` values and parameter defaults.
    pub fn visit_markers<'a>(&'a self, f: &mut dyn FnMut(&'a str, Span)) {
        let mut each = |p: &'a Point| {
            if let Point::Marker { name, span } = p {
                f(name, *span);
            }
        };
        for joint in &self.joints {
            for point in std::iter::once(&joint.rule).chain(joint.orient.points()) {
                point.visit(&mut each);
            }
        }
        for value in self.lets.iter().map(|l| &l.value) {
            value.visit_points(&mut each);
        }
        for value in self.params.iter().filter_map(|p| p.default.as_ref()) {
            value.visit_points(&mut each);
        }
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
    /// The default, typed like the parameter (a `Value::Length` or a
    /// `Value::Number`).
    pub default: Option<Value>,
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
        t: Number,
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
    /// A `let` of type Point.
    Let { id: LetId, span: Span },
    /// `P + V`, `P - V` (`op` is `Add` or `Sub`).
    Translate {
        op: Arith,
        point: Box<Point>,
        by: Box<Vector>,
        span: Span,
    },
    /// `F.origin`.
    Origin { frame: Box<Frame>, span: Span },
    /// `local(F, x = L, y = L, z = L)`: at least one of the three.
    Local {
        frame: Box<Frame>,
        by: [Option<Length>; 3],
        span: Span,
    },
    /// `chord(MARKER, toward = JOINT, plane = Q, depth = D)`.
    Chord {
        marker: Box<Point>,
        toward: Box<Point>,
        plane: Box<Point>,
        depth: Length,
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
            | Point::Else { span, .. }
            | Point::Let { span, .. }
            | Point::Translate { span, .. }
            | Point::Origin { span, .. }
            | Point::Local { span, .. }
            | Point::Chord { span, .. } => *span,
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

    /// Pre-order walk over every Point sub-expression, through the
    /// Lengths, Numbers, Vectors and Frames inside it (not into `let`s).
    pub fn visit<'a>(&'a self, f: &mut dyn FnMut(&'a Point)) {
        self.visit_nodes(&mut |node| {
            if let Node::Point(p) = node {
                f(p)
            }
        });
    }

    fn visit_leaves(&self, f: &mut dyn FnMut(Leaf)) {
        self.visit_nodes(&mut |node| node.leaf().into_iter().for_each(&mut *f));
    }

    fn visit_nodes<'a>(&'a self, f: &mut dyn FnMut(Node<'a>)) {
        f(Node::Point(self));
        match self {
            Point::Marker { .. } | Point::Joint { .. } | Point::Let { .. } => {}
            Point::Avg { points, .. } => points.iter().for_each(|p| p.visit_nodes(f)),
            Point::Collinear { a, b, at, .. } => {
                a.visit_nodes(f);
                b.visit_nodes(f);
                at.visit_nodes(f);
            }
            Point::Lerp { a, b, t, .. } => {
                a.visit_nodes(f);
                b.visit_nodes(f);
                t.visit_nodes(f);
            }
            Point::Offset { point, by, .. } => {
                point.visit_nodes(f);
                by.iter().flatten().for_each(|l| l.visit_nodes(f));
            }
            Point::Build { coordinates, .. } => coordinates.iter().for_each(|l| l.visit_nodes(f)),
            Point::Else {
                first, fallback, ..
            } => {
                first.visit_nodes(f);
                fallback.visit_nodes(f);
            }
            Point::Translate { point, by, .. } => {
                point.visit_nodes(f);
                by.visit_nodes(f);
            }
            Point::Origin { frame, .. } => frame.visit_nodes(f),
            Point::Local { frame, by, .. } => {
                frame.visit_nodes(f);
                by.iter().flatten().for_each(|l| l.visit_nodes(f));
            }
            Point::Chord {
                marker,
                toward,
                plane,
                depth,
                ..
            } => {
                marker.visit_nodes(f);
                toward.visit_nodes(f);
                plane.visit_nodes(f);
                depth.visit_nodes(f);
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
    fn visit_nodes<'a>(&'a self, f: &mut dyn FnMut(Node<'a>)) {
        match self {
            Height::Point(p) => p.visit_nodes(f),
            Height::Length(l) => l.visit_nodes(f),
        }
    }
}

/// An expression of type Length.
#[derive(Debug, Clone, PartialEq)]
pub enum Length {
    /// A literal, stored in millimetres; `eval` converts it to the
    /// capture's unit.
    Literal {
        millimetres: f64,
        span: Span,
    },
    /// `P.x`, `P.y`, `P.z`.
    Component {
        point: Box<Point>,
        axis: Axis,
        span: Span,
    },
    /// `P.up`: along the skeleton's `up`, which `--capture-up` or `up =
    /// auto` may settle only when the skeleton is built on a capture.
    Up {
        point: Box<Point>,
        span: Span,
    },
    /// A parameter of type Length (its value in millimetres).
    Param {
        param: ParamId,
        span: Span,
    },
    Let {
        id: LetId,
        span: Span,
    },
    Negate {
        operand: Box<Length>,
        span: Span,
    },
    /// `L + L`, `L - L` (`op` is `Add` or `Sub`).
    Sum {
        op: Arith,
        a: Box<Length>,
        b: Box<Length>,
        span: Span,
    },
    /// `L * N`, `N * L`, `L / N` (`op` is `Mul` or `Div`).
    Scale {
        op: Arith,
        length: Box<Length>,
        by: Box<Number>,
        span: Span,
    },
    /// `dist(A, B)`.
    Dist {
        a: Box<Point>,
        b: Box<Point>,
        span: Span,
    },
    Else {
        first: Box<Length>,
        fallback: Box<Length>,
        span: Span,
    },
}

impl Length {
    pub fn span(&self) -> Span {
        match self {
            Length::Literal { span, .. }
            | Length::Component { span, .. }
            | Length::Up { span, .. }
            | Length::Param { span, .. }
            | Length::Let { span, .. }
            | Length::Negate { span, .. }
            | Length::Sum { span, .. }
            | Length::Scale { span, .. }
            | Length::Dist { span, .. }
            | Length::Else { span, .. } => *span,
        }
    }

    fn visit_nodes<'a>(&'a self, f: &mut dyn FnMut(Node<'a>)) {
        f(Node::Length(self));
        match self {
            Length::Literal { .. } | Length::Param { .. } | Length::Let { .. } => {}
            Length::Component { point, .. } | Length::Up { point, .. } => point.visit_nodes(f),
            Length::Negate { operand, .. } => operand.visit_nodes(f),
            Length::Sum { a, b, .. }
            | Length::Else {
                first: a,
                fallback: b,
                ..
            } => {
                a.visit_nodes(f);
                b.visit_nodes(f);
            }
            Length::Scale { length, by, .. } => {
                length.visit_nodes(f);
                by.visit_nodes(f);
            }
            Length::Dist { a, b, .. } => {
                a.visit_nodes(f);
                b.visit_nodes(f);
            }
        }
    }
}
