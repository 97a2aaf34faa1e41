//! Rules compiled for evaluation: marker names replaced by slots (looked
//! up once, not per frame), length literals converted to the capture's
//! unit, and the evaluation of one frame's cells.

use std::collections::HashMap;

use glam::DVec3;

use crate::resolve::ir;
use crate::source::Span;

/// The value of one needed marker in the frame being evaluated.
pub type Cells = [Option<DVec3>];

/// A rule with markers as slots.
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
        t: f64,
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
}

#[derive(Debug, Clone)]
pub enum Height {
    Point(Box<Rule>),
    Length(Length),
}

#[derive(Debug, Clone)]
pub enum Length {
    /// In the capture's unit.
    Literal(f64),
    Component(Box<Rule>, usize),
}

/// Why a rule could not be evaluated in a frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// These marker uses are missing (every alternative tried).
    Missing(Vec<MissingUse>),
    /// `collinear` whose two points are at (nearly) the same height.
    Degenerate { span: Span, a: DVec3, b: DVec3 },
    /// A joint this rule uses could not be evaluated (reported there).
    Upstream,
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

/// Converts IR rules into slot form. `slots` maps marker names to slots.
pub struct Compiler<'a> {
    pub slots: &'a HashMap<String, usize>,
    /// Capture units per millimetre.
    pub per_mm: f64,
    pub up: usize,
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
                t: *t,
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
        }
    }

    fn length(&self, l: &ir::Length) -> Length {
        match l {
            ir::Length::Literal { millimetres, .. } => Length::Literal(millimetres * self.per_mm),
            ir::Length::Component { point, axis, .. } => {
                Length::Component(Box::new(self.point(point)), axis.index())
            }
            ir::Length::Up { point, .. } => Length::Component(Box::new(self.point(point)), self.up),
        }
    }
}

/// `|A.up - B.up|` below this fraction of `|B - A|` makes `collinear`
/// degenerate: the line is (nearly) horizontal, and a tiny height change
/// would throw the point far along it.
pub const DEGENERATE_RATIO: f64 = 1e-6;

/// Evaluates rules against one frame's cells.
pub struct Evaluator<'a> {
    pub cells: &'a Cells,
    /// Positions of joints evaluated so far (`None`: not evaluated or
    /// failed).
    pub joints: &'a [Option<DVec3>],
    pub up: usize,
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
                let rise = b[self.up] - a[self.up];
                let level = rise.abs() <= DEGENERATE_RATIO * (b - a).length();
                if level || rise.is_nan() {
                    return Err(Failure::Degenerate { span: *span, a, b });
                }
                let s = (h - a[self.up]) / rise;
                Ok(a + s * (b - a))
            }
            Rule::Lerp { a, b, t } => {
                let mut missing = Vec::new();
                let a = keep(self.point(a), &mut missing)?;
                let b = keep(self.point(b), &mut missing)?;
                complete(missing)?;
                let (Some(a), Some(b)) = (a, b) else {
                    return Err(Failure::Upstream);
                };
                Ok(a + *t * (b - a))
            }
            Rule::Offset { point, by } => {
                let mut missing = Vec::new();
                let base = keep(self.point(point), &mut missing)?;
                let mut shift = DVec3::ZERO;
                for (axis, l) in by.iter().enumerate() {
                    if let Some(l) = l {
                        shift[axis] = keep(self.length(l), &mut missing)?.unwrap_or(0.0);
                    }
                }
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
            Rule::Else { first, fallback } => match self.point(first) {
                Err(Failure::Missing(mut first_missing)) => match self.point(fallback) {
                    Err(Failure::Missing(more)) => {
                        first_missing.extend(more);
                        Err(Failure::Missing(first_missing))
                    }
                    other => other,
                },
                other => other,
            },
        }
    }

    fn length(&self, l: &Length) -> Result<f64, Failure> {
        match l {
            Length::Literal(v) => Ok(*v),
            Length::Component(p, axis) => Ok(self.point(p)?[*axis]),
        }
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

/// Whether the frame serves `rule`, following the alternative evaluation
/// would take. Joints count as usable: their own rules are checked too.
pub fn usable(rule: &Rule, cells: &Cells) -> Usable {
    match rule {
        Rule::Marker { slot, .. } => match slot.and_then(|s| cells.get(s).copied().flatten()) {
            None => Usable::No,
            Some(p) if p == DVec3::ZERO => Usable::AtOrigin,
            Some(_) => Usable::Clean,
        },
        Rule::Joint(_) => Usable::Clean,
        Rule::Avg(points) => points
            .iter()
            .map(|p| usable(p, cells))
            .min()
            .unwrap_or(Usable::Clean),
        Rule::Collinear { a, b, at, .. } => {
            let h = match at {
                Height::Point(p) => usable(p, cells),
                Height::Length(l) => usable_length(l, cells),
            };
            usable(a, cells).min(usable(b, cells)).min(h)
        }
        Rule::Lerp { a, b, .. } => usable(a, cells).min(usable(b, cells)),
        Rule::Offset { point, by } => by
            .iter()
            .flatten()
            .map(|l| usable_length(l, cells))
            .fold(usable(point, cells), Usable::min),
        Rule::Build(coordinates) => coordinates
            .iter()
            .map(|l| usable_length(l, cells))
            .min()
            .unwrap_or(Usable::Clean),
        Rule::Else { first, fallback } => match usable(first, cells) {
            Usable::No => usable(fallback, cells),
            other => other,
        },
    }
}

fn usable_length(l: &Length, cells: &Cells) -> Usable {
    match l {
        Length::Literal(_) => Usable::Clean,
        Length::Component(p, _) => usable(p, cells),
    }
}

/// Calls `f` with every marker slot the rule would use in this frame
/// (following the alternative evaluation takes).
pub fn used_slots(rule: &Rule, cells: &Cells, f: &mut dyn FnMut(usize, Span)) {
    match rule {
        Rule::Marker { slot, span, .. } => {
            if let Some(s) = slot {
                f(*s, *span);
            }
        }
        Rule::Joint(_) => {}
        Rule::Avg(points) => points.iter().for_each(|p| used_slots(p, cells, f)),
        Rule::Collinear { a, b, at, .. } => {
            used_slots(a, cells, f);
            used_slots(b, cells, f);
            match at {
                Height::Point(p) => used_slots(p, cells, f),
                Height::Length(l) => used_length_slots(l, cells, f),
            }
        }
        Rule::Lerp { a, b, .. } => {
            used_slots(a, cells, f);
            used_slots(b, cells, f);
        }
        Rule::Offset { point, by } => {
            used_slots(point, cells, f);
            by.iter()
                .flatten()
                .for_each(|l| used_length_slots(l, cells, f));
        }
        Rule::Build(coordinates) => coordinates
            .iter()
            .for_each(|l| used_length_slots(l, cells, f)),
        Rule::Else { first, fallback } => {
            if usable(first, cells) == Usable::No {
                used_slots(fallback, cells, f);
            } else {
                used_slots(first, cells, f);
            }
        }
    }
}

fn used_length_slots(l: &Length, cells: &Cells, f: &mut dyn FnMut(usize, Span)) {
    if let Length::Component(p, _) = l {
        used_slots(p, cells, f);
    }
}

/// Whether the rule can be evaluated at all with the capture's marker
/// list; returns the absent marker uses when it cannot. `else` covers the
/// markers of an alternative when another alternative is complete.
pub fn absent_markers(rule: &Rule) -> Vec<MissingUse> {
    let mut out = Vec::new();
    collect_absent(rule, &mut out);
    out
}

fn collect_absent(rule: &Rule, out: &mut Vec<MissingUse>) {
    match rule {
        Rule::Marker {
            slot: None,
            name,
            span,
        } => out.push(MissingUse {
            slot: None,
            name: name.clone(),
            span: *span,
        }),
        Rule::Marker { .. } | Rule::Joint(_) => {}
        Rule::Avg(points) => points.iter().for_each(|p| collect_absent(p, out)),
        Rule::Collinear { a, b, at, .. } => {
            collect_absent(a, out);
            collect_absent(b, out);
            match at {
                Height::Point(p) => collect_absent(p, out),
                Height::Length(l) => collect_absent_length(l, out),
            }
        }
        Rule::Lerp { a, b, .. } => {
            collect_absent(a, out);
            collect_absent(b, out);
        }
        Rule::Offset { point, by } => {
            collect_absent(point, out);
            by.iter()
                .flatten()
                .for_each(|l| collect_absent_length(l, out));
        }
        Rule::Build(coordinates) => coordinates
            .iter()
            .for_each(|l| collect_absent_length(l, out)),
        Rule::Else { first, fallback } => {
            let first_absent = absent_markers(first);
            if first_absent.is_empty() {
                return;
            }
            let fallback_absent = absent_markers(fallback);
            if fallback_absent.is_empty() {
                return;
            }
            out.extend(first_absent);
            out.extend(fallback_absent);
        }
    }
}

fn collect_absent_length(l: &Length, out: &mut Vec<MissingUse>) {
    if let Length::Component(p, _) = l {
        collect_absent(p, out);
    }
}
