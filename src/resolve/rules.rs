//! Rules: names resolved to joints or markers, function calls checked for
//! arity, named arguments and types (Point, Length, Number), and the result
//! built as an [`ir::Point`].

use std::collections::HashMap;

use super::ir::{Height, JointId, Length, Point};
use super::suggest;
use super::MarkerSetInfo;
use crate::diagnostics::{codes, words, Diagnostic};
use crate::source::Span;
use crate::syntax::ast::{self, Component, ExprKind};

/// Rules nested deeper than this are refused rather than walked, so that a
/// generated `a else b else ...` of thousands of links cannot overflow the
/// stack of any later stage.
pub const MAX_RULE_DEPTH: usize = 128;

/// The rule functions, for "did you mean".
const FUNCTIONS: [&str; 5] = ["avg", "collinear", "lerp", "offset", "point"];

/// Each rule function with its arguments as the language reference
/// writes them (for an editor's completion and hover).
pub const SIGNATURES: [(&str, &str); 5] = [
    ("avg", "avg(P, P, ...)"),
    ("collinear", "collinear(A, B, at = H)"),
    ("lerp", "lerp(A, B, T)"),
    ("offset", "offset(P, x = L, y = L, z = L)"),
    ("point", "point(x = L, y = L, z = L)"),
];

/// What a name may refer to while the rules of one skeleton are checked.
pub struct Names<'n> {
    /// Live joints of the skeleton, by name.
    pub joints: &'n HashMap<&'n str, usize>,
    /// Joints removed by `remove`, with the span of the `remove` that
    /// dropped them and the joint it names.
    pub removed: &'n HashMap<&'n str, (Span, &'n str)>,
    /// The skeleton's marker set, if it declares one.
    pub set: Option<&'n MarkerSetInfo<'n>>,
}

/// The three types of rule values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Type {
    Point,
    Length,
    Number,
}

impl Type {
    fn with_article(self) -> &'static str {
        match self {
            Type::Point => "a Point",
            Type::Length => "a Length",
            Type::Number => "a Number",
        }
    }
}

enum Value {
    Point(Point),
    Length(Length),
    Number(f64),
}

impl Value {
    fn ty(&self) -> Type {
        match self {
            Value::Point(_) => Type::Point,
            Value::Length(_) => Type::Length,
            Value::Number(_) => Type::Number,
        }
    }
}

/// Checks the rules of one skeleton, one joint at a time.
pub struct Checker<'n, 'd> {
    names: Names<'n>,
    errors: &'d mut Vec<Diagnostic>,
    lints: &'d mut Vec<Diagnostic>,
    /// Every marker some rule uses (for `unused_marker`).
    pub markers_used: std::collections::HashSet<String>,
    /// Each "did you mean" scans all names; after this many the checker
    /// stops suggesting, so a file full of unknown names stays linear.
    suggestion_budget: usize,
    /// The joints the rule being checked uses.
    refs: Vec<(usize, Span)>,
    /// The joint whose rule is being checked: never suggested inside its
    /// own rule (the fix would be a rule cycle).
    own: String,
}

impl<'n, 'd> Checker<'n, 'd> {
    pub fn new(
        names: Names<'n>,
        errors: &'d mut Vec<Diagnostic>,
        lints: &'d mut Vec<Diagnostic>,
    ) -> Self {
        Checker {
            names,
            errors,
            lints,
            markers_used: Default::default(),
            suggestion_budget: 200,
            refs: Vec::new(),
            own: String::new(),
        }
    }

    /// Checks one joint's rule; returns the rule (None when it has
    /// errors) and the joints it uses, each with the span of the use.
    pub fn rule(&mut self, own: &str, rule: &ast::Expr) -> (Option<Point>, Vec<(usize, Span)>) {
        self.refs.clear();
        own.clone_into(&mut self.own);
        let point = self.point(rule, 0);
        (point, std::mem::take(&mut self.refs))
    }

    fn point(&mut self, expr: &ast::Expr, depth: usize) -> Option<Point> {
        match self.value(expr, depth)? {
            Value::Point(p) => Some(p),
            other => {
                self.mismatch(expr, "a Point", other.ty());
                None
            }
        }
    }

    fn length(&mut self, expr: &ast::Expr, depth: usize) -> Option<Length> {
        match self.value(expr, depth)? {
            Value::Length(l) => Some(l),
            other => {
                self.mismatch(expr, "a Length", other.ty());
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
                .with_help("split the rule over several joints"),
            );
            return None;
        }
        let depth = depth + 1;
        match &expr.kind {
            ExprKind::Name(name) => self.name(name).map(Value::Point),
            ExprKind::Number { value, .. } => Some(Value::Number(*value)),
            ExprKind::Length { value, unit, .. } => Some(Value::Length(Length::Literal {
                millimetres: value * unit.in_mm(),
                span: expr.span,
            })),
            ExprKind::Component {
                point, component, ..
            } => {
                let point = Box::new(self.point(point, depth)?);
                let span = expr.span;
                Some(Value::Length(match component {
                    Component::Axis(axis) => Length::Component {
                        point,
                        axis: *axis,
                        span,
                    },
                    Component::Up => Length::Up { point, span },
                }))
            }
            ExprKind::Else { first, fallback } => {
                let first = self.point(first, depth);
                let fallback = self.point(fallback, depth);
                Some(Value::Point(Point::Else {
                    first: Box::new(first?),
                    fallback: Box::new(fallback?),
                    span: expr.span,
                }))
            }
            ExprKind::Call { function, args } => self
                .call(expr.span, function, args, depth)
                .map(Value::Point),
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
            self.refs.push((joint, name.span));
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
            // The suggested markers are most likely the ones meant: they
            // are not reported unused as well (one cause, one message).
            for marker in &close {
                if set.markers.contains_key(marker.as_str()) {
                    self.markers_used.insert(marker.clone());
                }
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
        let joints = self.names.joints.keys().copied().filter(|j| *j != own);
        let markers = self
            .names
            .set
            .into_iter()
            .flat_map(|set| set.markers.keys().copied());
        let mut candidates: Vec<&str> = joints.chain(markers).collect();
        // Hash maps iterate in no fixed order; sort so suggestions are
        // deterministic.
        candidates.sort_unstable();
        suggest::suggest(text, candidates)
            .into_iter()
            .map(String::from)
            .collect()
    }

    fn mismatch(&mut self, expr: &ast::Expr, expected: &str, found: Type) {
        let mut d = Diagnostic::new(
            &codes::TYPE_MISMATCH,
            format!("expected {expected}, found {}", found.with_article()),
        )
        .with_primary(expr.span, format!("this is {}", found.with_article()));
        let help = match (&expr.kind, found) {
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
                if named.iter().all(Option::is_none) {
                    self.errors.push(
                        Diagnostic::new(
                            &codes::MISSING_ARGUMENT,
                            "`offset` needs at least one of the arguments `x`, `y` and `z`",
                        )
                        .with_primary(span, "moves the point along no axis")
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
                let point = point?;
                ok.then(|| Point::Offset {
                    point: Box::new(point),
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
                    suggest::suggest(other, FUNCTIONS)
                };
                let help = suggest::did_you_mean(&close).unwrap_or_else(|| {
                    format!("the rule functions are {}", suggest::list(&FUNCTIONS))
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
            Value::Number(_) => {
                self.mismatch(expr, "a Point or a Length", Type::Number);
                None
            }
        }
    }

    /// `lerp`'s fraction: a Number, warned about outside [0, 1].
    fn fraction(&mut self, expr: &ast::Expr, depth: usize) -> Option<f64> {
        match self.value(expr, depth)? {
            Value::Number(t) => {
                // A literal that overflowed was already reported by the
                // parser (E0102); one diagnostic per root cause.
                if t.is_finite() && !(0.0..=1.0).contains(&t) {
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
            other => {
                self.mismatch(expr, "a Number", other.ty());
                None
            }
        }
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
        let signature = match function.text.as_str() {
            "collinear" => "collinear(A, B, at = H)",
            "lerp" => "lerp(A, B, T)",
            _ => "offset(P, x = L, y = L, z = L)",
        };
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
