//! The pose sanity lints: warnings about a posed skeleton that evaluated
//! without errors but is probably not what the capture holds.
//!
//! - `up_axis_mismatch` (W0405): the pose does not stand along the
//!   capture's vertical axis (the skeleton's `up`, or `--capture-up`).
//! - `implausible_scale` (W0406): the skeleton is implausibly small or
//!   large in the capture's declared unit.
//! - `collinear_outside` (W0407): a `collinear` point lies outside the
//!   segment between its two points by more than the segment's length
//!   (not reported beside W0405, which explains it: heights are measured
//!   along the wrong axis).
//!
//! [`spine`] is also the measure `up = auto` finds the vertical with.
//!
//! [`pose_lints`] is a pure function of the resolved skeleton and its
//! joint positions (in the capture's units and axes), so that `build` (on
//! the built pose) and `check --trc` (on the first complete frame) give
//! the same warnings. The thresholds are the constants below; the code
//! registry's explanations state them for users.

use glam::DVec3;

use crate::diagnostics::{codes, Diagnostic};
use crate::resolve::{ir, lints, print};
use crate::source::Span;
use crate::syntax::ast::{Axis, Unit};

/// The smallest plausible character, in metres (the longest side of the
/// box around its joints).
pub const MIN_SIZE_M: f64 = 0.3;
/// The largest plausible character, in metres.
pub const MAX_SIZE_M: f64 = 3.0;
/// The size a suggested unit should come closest to: a standing adult.
pub const TYPICAL_SIZE_M: f64 = 1.7;
/// `up_axis_mismatch` fires when the spine (root to its end) is more than
/// this many degrees away from the `up` axis.
pub const MAX_TILT_DEGREES: f64 = 60.0;
/// The fewest joints a skeleton needs for its size to say something about
/// the character (two bones); smaller ones are not checked for scale.
pub const MIN_JOINTS_FOR_SIZE: usize = 3;
/// The fewest bones from the root to the spine's end for the spine to say
/// which way is up; shorter spines are not checked.
pub const MIN_SPINE_BONES: usize = 2;
/// A spine shorter than this fraction of the skeleton's size says nothing
/// about which way is up.
pub const MIN_SPINE_FRACTION: f64 = 0.1;
/// `collinear_outside` fires when the point is more than this many
/// segment lengths outside the segment.
pub const MAX_OUTSIDE_SEGMENTS: f64 = 1.0;

/// The codes of this module's lints.
pub static CODES: [&codes::Code; 3] = [
    &codes::UP_AXIS_MISMATCH,
    &codes::IMPLAUSIBLE_SCALE,
    &codes::COLLINEAR_OUTSIDE,
];

/// The capture's vertical axis said outside the skeleton, which wins over
/// its `up`: `--capture-up AXIS`, or `capture-up = "AXIS"` in the project
/// file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaptureUp {
    pub axis: Axis,
    /// The value of `capture-up` in the project file; None for the flag.
    pub key: Option<Span>,
}

impl CaptureUp {
    /// Where it was said, in words: `--capture-up z`.
    pub fn describe(&self) -> String {
        match self.key {
            Some(_) => format!("`capture-up = \"{}\"` in `skelc.toml`", self.axis.letter()),
            None => format!("`--capture-up {}`", self.axis.letter()),
        }
    }
}

/// What the lints look at: a skeleton in one pose.
pub struct PoseFacts<'a> {
    /// The skeleton, its `up` the vertical axis the pose was evaluated with.
    pub skeleton: &'a ir::Skeleton,
    /// Set when that axis came from `--capture-up` or the project file.
    pub capture_up: Option<CaptureUp>,
    /// Whether the skeleton's file is the user's (not a std file), so that
    /// a help may propose an edit of its `up`.
    pub editable: bool,
    /// Every joint's position, in the order of `skeleton.joints`, in the
    /// capture's units and axes.
    pub positions: &'a [DVec3],
    /// The capture's declared unit, and where its header says it.
    pub unit: Unit,
    pub units_span: Span,
    /// The capture's display name.
    pub capture: &'a str,
    /// The pose in words (`frame 1 (time 0.01 s)`).
    pub pose: &'a str,
}

/// Evaluates a sub-expression of a rule in the same pose (markers from the
/// pose's cells, joints from `PoseFacts::positions`); None when it cannot
/// be evaluated there.
pub type PointIn<'a> = dyn Fn(&ir::Point) -> Option<DVec3> + 'a;

/// Every pose sanity lint of the skeleton in this pose (before `allow`).
pub fn pose_lints(facts: &PoseFacts<'_>, point: &PointIn<'_>) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    out.extend(implausible_scale(facts));
    let collinears = collinear_outside(facts, point);
    match up_axis_mismatch(facts) {
        // A wrong vertical puts `collinear` heights on the wrong axis: one
        // diagnostic for the one cause, naming the rules it threw off.
        Some(mut mismatch) => {
            if !collinears.is_empty() && !super::allowed_by(facts.skeleton, &mismatch) {
                let joints: Vec<&str> = collinears.iter().map(|(j, _)| j.as_str()).collect();
                mismatch = mismatch.with_note(format!(
                    "`collinear` measures heights along `{}` too, which puts {} outside {}",
                    facts.skeleton.up.letter(),
                    crate::resolve::suggest::list(&joints),
                    if joints.len() == 1 {
                        "its segment"
                    } else {
                        "their segments"
                    }
                ));
                out.push(mismatch);
            } else {
                out.push(mismatch);
                out.extend(collinears.into_iter().map(|(_, d)| d));
            }
        }
        None => out.extend(collinears.into_iter().map(|(_, d)| d)),
    }
    out
}

/// The longest side of the box around every joint, in the capture's unit.
pub fn size(positions: &[DVec3]) -> f64 {
    let Some(first) = positions.first() else {
        return 0.0;
    };
    let (low, high) = positions
        .iter()
        .fold((*first, *first), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    (high - low).max_element()
}

/// A length for a message: three significant digits, no trailing zeros.
fn amount(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    let digits = (2 - value.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{value:.digits$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

fn implausible_scale(facts: &PoseFacts<'_>) -> Option<Diagnostic> {
    let size = size(facts.positions);
    if facts.positions.len() < MIN_JOINTS_FOR_SIZE || !(size.is_finite() && size > 0.0) {
        return None;
    }
    let metres = |unit: Unit| size * unit.in_mm() / 1000.0;
    let plausible = |m: f64| (MIN_SIZE_M..=MAX_SIZE_M).contains(&m);
    if plausible(metres(facts.unit)) {
        return None;
    }
    let declared = facts.unit.suffix();
    let skeleton = facts.skeleton;
    let fits = [Unit::Mm, Unit::Cm, Unit::M]
        .into_iter()
        .filter(|u| plausible(metres(*u)))
        .min_by(|a, b| {
            let off = |u: Unit| (metres(u) / TYPICAL_SIZE_M).ln().abs();
            off(*a).total_cmp(&off(*b))
        });
    let too = if metres(facts.unit) < MIN_SIZE_M {
        "too small"
    } else {
        "too large"
    };
    let d = Diagnostic::new(
        &codes::IMPLAUSIBLE_SCALE,
        format!(
            "the skeleton `{}` measures {} {declared} across in {} of `{}`: {too} for a character in the capture's unit `{declared}`",
            skeleton.name,
            amount(size),
            facts.pose,
            facts.capture
        ),
    )
    .with_primary(facts.units_span, format!("the capture declares `{declared}`"))
    .with_secondary(
        skeleton.name_span,
        format!("`{}` measures {} {declared} across", skeleton.name, amount(size)),
    )
    .with_note(format!(
        "skelc expects a character between {MIN_SIZE_M} m and {MAX_SIZE_M} m across (the longest side of the box around its joints)"
    ));
    Some(match fits {
        Some(unit) => d.with_help(format!(
            "the values look like {}: if they are, write `{}` as the capture's `Units` (the skeleton would measure {} m); or `allow implausible_scale`",
            unit_words(unit),
            unit.suffix(),
            amount(metres(unit))
        )),
        None => d.with_help(
            "no unit of mm, cm or m gives a plausible size: check the capture's values and its `Units`, or `allow implausible_scale`",
        ),
    })
}

fn unit_words(unit: Unit) -> &'static str {
    match unit {
        Unit::Mm => "millimetres",
        Unit::Cm => "centimetres",
        Unit::M => "metres",
    }
}

/// The end of the skeleton's spine: from the root, the unsided child
/// (its name has no left or right side, see [`lints::partner`]) with the
/// most joints below it (the first written on a tie), and so on until a
/// joint has no unsided child. Returns the end and how many bones lead to
/// it; None when the root has no unsided child.
pub fn spine_end(skeleton: &ir::Skeleton) -> Option<(ir::JointId, usize)> {
    // Joints are in pre-order, every parent before its children, so one
    // pass from the end adds each subtree into its parent.
    let mut sizes = vec![1usize; skeleton.joints.len()];
    for (index, joint) in skeleton.joints.iter().enumerate().rev() {
        if let Some(parent) = joint.parent {
            let own = sizes.get(index).copied().unwrap_or(1);
            if let Some(p) = sizes.get_mut(parent.index()) {
                *p += own;
            }
        }
    }
    let mut at = skeleton.root();
    let mut bones = 0;
    loop {
        let joint = skeleton.joints.get(at.index())?;
        let mut best: Option<(usize, ir::JointId)> = None;
        for &child in &joint.children {
            let Some(c) = skeleton.joints.get(child.index()) else {
                continue;
            };
            if lints::partner(&c.name).is_some() {
                continue;
            }
            let size = sizes.get(child.index()).copied().unwrap_or(1);
            if best.is_none_or(|(s, _)| size > s) {
                best = Some((size, child));
            }
        }
        match best {
            Some((_, child)) => {
                at = child;
                bones += 1;
            }
            None if bones == 0 => return None,
            None => return Some((at, bones)),
        }
    }
}

/// What a pose says about which way is up: the direction from the root
/// to the end of the spine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spine {
    pub end: ir::JointId,
    /// From the root to `end`, in the capture's units and axes.
    pub rise: DVec3,
    /// `end` is the end of a spine of [`MIN_SPINE_BONES`] or more bones;
    /// otherwise it is the highest joint above the root (see [`spine`]).
    pub long: bool,
}

impl Spine {
    /// The axis the spine runs closest to, and whether it runs up it (the
    /// head above the root) rather than down.
    pub fn stands_along(&self) -> (Axis, bool) {
        closest_axis(self.rise)
    }
}

/// The axis a direction runs closest to, and whether it runs up it.
pub fn closest_axis(direction: DVec3) -> (Axis, bool) {
    let closest = [Axis::X, Axis::Y, Axis::Z]
        .into_iter()
        .max_by(|a, b| {
            direction[a.index()]
                .abs()
                .total_cmp(&direction[b.index()].abs())
        })
        .unwrap_or(Axis::Y);
    (closest, direction[closest.index()] > 0.0)
}

/// A capture's markers that say which way is up without a skeleton, by
/// their names (after a `SUBJECT:` prefix, any case): the head (`*FHD`,
/// `*BHD`, `C7`, `Nose`, names with `head`) above the feet (names with
/// `toe`, `heel` or `ankle`, `*HEE`, `*ANK`). Column indices.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MarkerEnds {
    pub head: Vec<usize>,
    pub feet: Vec<usize>,
}

impl MarkerEnds {
    pub fn of<'n>(names: impl IntoIterator<Item = &'n str>) -> MarkerEnds {
        let mut ends = MarkerEnds::default();
        for (index, name) in names.into_iter().enumerate() {
            let base = name.rsplit(':').next().unwrap_or(name).to_ascii_lowercase();
            let head = base.contains("head")
                || base.ends_with("fhd")
                || base.ends_with("bhd")
                || base == "c7"
                || base == "nose";
            let foot = ["toe", "heel", "ankle"].iter().any(|w| base.contains(w))
                || base.ends_with("hee")
                || base.ends_with("ank");
            if head {
                ends.head.push(index);
            } else if foot {
                ends.feet.push(index);
            }
        }
        ends
    }

    /// Whether the names give both ends.
    pub fn any(&self) -> bool {
        !self.head.is_empty() && !self.feet.is_empty()
    }

    /// From the feet's mean to the head's in a frame where every one of
    /// them is present; None otherwise.
    pub fn rise(&self, positions: &[Option<DVec3>]) -> Option<DVec3> {
        let mean = |markers: &[usize]| -> Option<DVec3> {
            let mut sum = DVec3::ZERO;
            for &m in markers {
                sum += positions.get(m).copied().flatten()?;
            }
            Some(sum / markers.len().max(1) as f64)
        };
        let rise = mean(&self.head)? - mean(&self.feet)?;
        (rise.is_finite() && rise.length() > 0.0).then_some(rise)
    }
}

/// The spine of the skeleton in this pose: from the root to the end of
/// [`spine_end`]; when that spine has fewer than [`MIN_SPINE_BONES`] bones
/// and the skeleton has limbs on both sides (an imported Vicon subject:
/// `Pelvis` -> `Thorax`, with `Head` beside it), to the highest joint
/// above the root instead: the unsided one farthest from it (sided joints
/// are left out, so that arms in a T-pose do not mislead it; a skeleton
/// without both sides may be a leg or an arm, whose far end says nothing
/// about up; nor does one with a single unsided joint besides the root).
/// None when there is none, when a joint it needs has no
/// position, or when the spine is shorter than [`MIN_SPINE_FRACTION`] of
/// the skeleton's size and so says nothing.
pub fn spine(skeleton: &ir::Skeleton, positions: &[Option<DVec3>]) -> Option<Spine> {
    let at = |id: ir::JointId| positions.get(id.index()).copied().flatten();
    let root = at(skeleton.root())?;
    let (end, bones) = spine_end(skeleton)?;
    let sides = |side: lints::Side| {
        skeleton
            .joints
            .iter()
            .any(|j| lints::side(&j.name) == Some(side))
    };
    let (end, long) = if bones >= MIN_SPINE_BONES {
        (end, true)
    } else if !(sides(lints::Side::Left) && sides(lints::Side::Right)) {
        return None;
    } else {
        let unsided: Vec<ir::JointId> = (1..skeleton.joints.len())
            .map(|i| ir::JointId(i as u32))
            .filter(|&id| lints::partner(&skeleton.joint(id).name).is_none())
            .collect();
        // One unsided joint besides the root may be anything (a hand, a
        // tail); a trunk has two or more (the thorax and the head).
        if unsided.len() < 2 {
            return None;
        }
        let highest = unsided
            .into_iter()
            .filter_map(|id| Some((id, at(id)?.distance(root))))
            .max_by(|a, b| a.1.total_cmp(&b.1))?;
        (highest.0, false)
    };
    let rise = at(end)? - root;
    let known: Vec<DVec3> = positions.iter().copied().flatten().collect();
    let length = rise.length();
    (length.is_finite() && length > MIN_SPINE_FRACTION * size(&known)).then_some(Spine {
        end,
        rise,
        long,
    })
}

fn up_axis_mismatch(facts: &PoseFacts<'_>) -> Option<Diagnostic> {
    let skeleton = facts.skeleton;
    let positions: Vec<Option<DVec3>> = facts.positions.iter().copied().map(Some).collect();
    let spine = spine(skeleton, &positions)?;
    let rise = spine.rise;
    let up = skeleton.up;
    if rise[up.index()] / rise.length() >= MAX_TILT_DEGREES.to_radians().cos() {
        return None;
    }
    let (closest, upward) = spine.stands_along();
    if !(upward || spine.long) {
        // The highest joint of a one-bone spine below the root is no head.
        return None;
    }
    let suggested = if upward {
        closest.letter().to_string()
    } else {
        format!("-{}", closest.letter())
    };
    let unit = facts.unit.suffix();
    let end_name = &skeleton.joint(spine.end).name;
    let root_name = &skeleton.joint(skeleton.root()).name;
    let mut d = Diagnostic::new(
        &codes::UP_AXIS_MISMATCH,
        match facts.capture_up {
            Some(given) => format!(
                "the capture's vertical axis is `{}` ({}), but the pose of the skeleton `{}` in {} of `{}` stands along `{suggested}`",
                up.letter(),
                given.describe(),
                skeleton.name,
                facts.pose,
                facts.capture
            ),
            // `up = auto` that found no axis (the pose is upside down):
            // the default `y` was kept.
            None if skeleton.up_auto => format!(
                "the skeleton `{}` has `up = auto`, but its pose in {} of `{}` stands along `{suggested}`, so it kept `{}`",
                skeleton.name,
                facts.pose,
                facts.capture,
                up.letter()
            ),
            None => format!(
                "the skeleton `{}` has `up = {}`, but its pose in {} of `{}` stands along `{suggested}`",
                skeleton.name,
                up.letter(),
                facts.pose,
                facts.capture
            ),
        },
    );
    d = match (facts.capture_up, skeleton.up_span) {
        (Some(CaptureUp { key: Some(key), .. }), _) => d.with_primary(
            key,
            format!("`capture-up = \"{}\"` is set here", up.letter()),
        ),
        (Some(CaptureUp { key: None, .. }), _) => d.with_primary(
            skeleton.name_span,
            format!("built with `--capture-up {}`", up.letter()),
        ),
        (None, Some(span)) if skeleton.up_auto => d.with_primary(span, "`up = auto` is set here"),
        (None, Some(span)) => d.with_primary(span, format!("`up = {}` is set here", up.letter())),
        (None, None) => d.with_primary(
            skeleton.name_span,
            format!("`{}` sets no `up`, so it is `y`", skeleton.name),
        ),
    };
    let end_words = if spine.long {
        format!("`{end_name}`, the end of the spine from `{root_name}`")
    } else {
        format!("`{end_name}`, the highest joint above `{root_name}`")
    };
    d = d
        .with_secondary(skeleton.joint(spine.end).name_span, end_words)
        .with_note(format!(
            "from `{root_name}` to `{end_name}` the pose moves {} along x, {} along y and {} along z ({unit})",
            amount(rise.x),
            amount(rise.y),
            amount(rise.z)
        ));
    Some(if upward {
        // The flag and the project key say the lab's axis without an edit
        // of a file the user may not own (a std skeleton).
        let say = match facts.capture_up {
            Some(CaptureUp { key: Some(_), .. }) => {
                format!("write `capture-up = \"{suggested}\"` in `skelc.toml`")
            }
            Some(CaptureUp { key: None, .. }) => format!("build with `--capture-up {suggested}`"),
            None => format!(
                "build with `--capture-up {suggested}`, or write `capture-up = \"{suggested}\"` in `skelc.toml`"
            ),
        };
        let edit = if facts.editable && facts.capture_up.is_none() {
            format!(
                ", or write `up = {suggested}` (or `up = auto`) in the skeleton `{}`",
                skeleton.name
            )
        } else {
            String::new()
        };
        d.with_help(format!(
            "the capture stands along `{suggested}`: {say}{edit}"
        ))
    } else {
        d.with_help(format!(
            "`up` takes a positive axis, and the pose is upside down along `{}`: re-export the capture with a positive vertical axis, or `allow up_axis_mismatch` for a character that is not upright",
            closest.letter()
        ))
    })
}

/// The `collinear` sub-expressions that a joint's evaluation used, found
/// through every form that holds a point (`let`s followed to their
/// values); an `else` of points counts the alternative the evaluation
/// took (the first that can be evaluated). An `else` of vectors or frames
/// is not followed: which alternative it took needs their values, and a
/// `collinear` inside one is rare.
struct Collinears<'r, 'p> {
    lets: &'r [ir::Let],
    point: &'p PointIn<'p>,
    out: Vec<&'r ir::Point>,
}

impl<'r> Collinears<'r, '_> {
    fn point(&mut self, rule: &'r ir::Point) {
        match rule {
            ir::Point::Marker { .. } | ir::Point::Joint { .. } | ir::Point::Build { .. } => {}
            ir::Point::Let { id, .. } => self.let_value(*id),
            ir::Point::Avg { points, .. } => points.iter().for_each(|p| self.point(p)),
            ir::Point::Collinear { a, b, at, .. } => {
                self.out.push(rule);
                self.point(a);
                self.point(b);
                if let ir::Height::Point(h) = at {
                    self.point(h);
                }
            }
            ir::Point::Lerp { a, b, .. } => {
                self.point(a);
                self.point(b);
            }
            ir::Point::Offset { point, .. } => self.point(point),
            ir::Point::Else {
                first, fallback, ..
            } => {
                if (self.point)(first).is_some() {
                    self.point(first);
                } else {
                    self.point(fallback);
                }
            }
            ir::Point::Translate { point, by, .. } => {
                self.point(point);
                self.vector(by);
            }
            ir::Point::Origin { frame, .. } | ir::Point::Local { frame, .. } => self.frame(frame),
            ir::Point::Chord {
                marker,
                toward,
                plane,
                ..
            } => {
                self.point(marker);
                self.point(toward);
                self.point(plane);
            }
        }
    }

    fn vector(&mut self, vector: &'r ir::Vector) {
        match vector {
            ir::Vector::Let { id, .. } => self.let_value(*id),
            ir::Vector::Difference { a, b, .. } => {
                self.point(a);
                self.point(b);
            }
            ir::Vector::Negate { operand: v, .. }
            | ir::Vector::Scale { vector: v, .. }
            | ir::Vector::Along { direction: v, .. } => self.vector(v),
            ir::Vector::Sum { a, b, .. } | ir::Vector::Cross { a, b, .. } => {
                self.vector(a);
                self.vector(b);
            }
            ir::Vector::Axis { frame, .. } => self.frame(frame),
            ir::Vector::Else { .. } => {}
        }
    }

    fn frame(&mut self, frame: &'r ir::Frame) {
        match frame {
            ir::Frame::Let { id, .. } => self.let_value(*id),
            ir::Frame::Build {
                origin,
                first,
                second,
                ..
            } => {
                self.point(origin);
                self.vector(&first.1);
                self.vector(&second.1);
            }
            ir::Frame::Else { .. } => {}
        }
    }

    fn let_value(&mut self, id: ir::LetId) {
        match self.lets.get(id.index()).map(|l| &l.value) {
            Some(ir::Value::Point(p)) => self.point(p),
            Some(ir::Value::Vector(v) | ir::Value::Direction(v)) => self.vector(v),
            Some(ir::Value::Frame(f)) => self.frame(f),
            _ => {}
        }
    }
}

/// The `collinear_outside` warnings, each with its joint's name.
fn collinear_outside(facts: &PoseFacts<'_>, point: &PointIn<'_>) -> Vec<(String, Diagnostic)> {
    let skeleton = facts.skeleton;
    let up = skeleton.up.index();
    let per_mm = 1.0 / facts.unit.in_mm();
    let height = |h: &ir::Height| -> Option<f64> {
        match h {
            ir::Height::Point(p) => point(p).map(|p| p[up]),
            ir::Height::Length(ir::Length::Literal { millimetres, .. }) => {
                Some(millimetres * per_mm)
            }
            ir::Height::Length(ir::Length::Component { point: p, axis, .. }) => {
                point(p).map(|p| p[axis.index()])
            }
            ir::Height::Length(ir::Length::Up { point: p, .. }) => point(p).map(|p| p[up]),
            ir::Height::Length(_) => None,
        }
    };
    let mut out = Vec::new();
    // A `let` used by several joints is one rule: one warning, for the
    // first joint that uses it.
    let mut reported = Vec::new();
    for joint in &skeleton.joints {
        let mut found = Collinears {
            lets: &skeleton.lets,
            point,
            out: Vec::new(),
        };
        found.point(&joint.rule);
        for rule in found.out {
            let ir::Point::Collinear { a, b, at, span } = rule else {
                continue;
            };
            if reported.contains(span) {
                continue;
            }
            let (Some(pa), Some(pb), Some(h)) = (point(a), point(b), height(at)) else {
                continue;
            };
            let rise = pb[up] - pa[up];
            let s = (h - pa[up]) / rise;
            if !s.is_finite() {
                continue;
            }
            let (outside, beyond) = if s < 0.0 {
                (-s, a.as_ref())
            } else {
                (s - 1.0, b.as_ref())
            };
            if outside <= MAX_OUTSIDE_SEGMENTS {
                continue;
            }
            reported.push(*span);
            out.push((
                joint.name.clone(),
                collinear_diagnostic(
                    facts,
                    joint,
                    *span,
                    [a, b].map(|p| print::rule(skeleton, p)),
                    print::rule(skeleton, beyond),
                    outside,
                    [pa[up], pb[up], h],
                ),
            ));
        }
    }
    out
}

fn collinear_diagnostic(
    facts: &PoseFacts<'_>,
    joint: &ir::Joint,
    span: Span,
    [a, b]: [String; 2],
    beyond: String,
    outside: f64,
    [ha, hb, h]: [f64; 3],
) -> Diagnostic {
    let up = facts.skeleton.up.letter();
    let unit = facts.unit.suffix();
    Diagnostic::new(
        &codes::COLLINEAR_OUTSIDE,
        format!(
            "the `collinear` rule of joint `{}` puts it outside the segment from `{a}` to `{b}` in {}, by {} times the segment's length",
            joint.name,
            facts.pose,
            amount(outside)
        ),
    )
    .with_primary(span, format!("{} segment lengths beyond `{beyond}`", amount(outside)))
    .with_note(format!(
        "along `{up}`, `{a}` is at {}{unit} and `{b}` at {}{unit}, and the height asked for is {}{unit}",
        amount(ha),
        amount(hb),
        amount(h)
    ))
    .with_help(
        "base the rule on the two points the joint lies between, with a height between theirs, or `allow collinear_outside`",
    )
}

#[cfg(test)]
mod tests {
    use glam::DVec3;

    use super::*;
    use crate::resolve::ir::{Joint, JointId, Point, Skeleton};
    use crate::source::FileId;

    fn span() -> Span {
        Span::new(FileId(0), 0..0)
    }

    fn marker(name: &str) -> Point {
        Point::Marker {
            name: name.into(),
            span: span(),
        }
    }

    fn joint_point(index: u32) -> Point {
        Point::Joint {
            joint: JointId(index),
            span: span(),
        }
    }

    /// A skeleton from (name, parent, rule), joints in pre-order.
    fn skeleton(up: Axis, joints: &[(&str, Option<u32>, Point)]) -> Skeleton {
        let mut built: Vec<Joint> = joints
            .iter()
            .map(|(name, parent, rule)| Joint {
                name: (*name).into(),
                name_span: span(),
                parent: parent.map(JointId),
                children: Vec::new(),
                rule: rule.clone(),
                docs: Vec::new(),
                orient: Default::default(),
            })
            .collect();
        for i in 0..built.len() {
            if let Some(p) = built[i].parent {
                built[p.index()].children.push(JointId(i as u32));
            }
        }
        Skeleton {
            name: "s".into(),
            name_span: span(),
            docs: Vec::new(),
            up,
            up_auto: false,
            up_span: None,
            markerset: None,
            eval_order: (0..built.len() as u32).map(JointId).collect(),
            order: (0..built.len() as u32)
                .map(|j| crate::resolve::ir::Step::Joint(JointId(j)))
                .collect(),
            joints: built,
            allowed_lints: Vec::new(),
            params: Vec::new(),
            lets: Vec::new(),
        }
    }

    /// A human-like tree: the spine root -> back -> neck -> head, with
    /// sided legs and arms that are not on it.
    fn human(up: Axis) -> Skeleton {
        skeleton(
            up,
            &[
                ("root", None, marker("A")),
                ("back", Some(0), marker("A")),
                ("neck", Some(1), marker("A")),
                ("head", Some(2), marker("A")),
                ("left_arm", Some(2), marker("A")),
                ("left_hand", Some(4), marker("A")),
                ("right_arm", Some(2), marker("A")),
                ("left_leg", Some(0), marker("A")),
                ("right_leg", Some(0), marker("A")),
            ],
        )
    }

    fn lints_of(skeleton: &Skeleton, positions: &[DVec3], unit: Unit) -> Vec<&'static str> {
        let facts = PoseFacts {
            skeleton,
            capture_up: None,
            editable: true,
            positions,
            unit,
            units_span: span(),
            capture: "c.trc",
            pose: "frame 1",
        };
        let point = |p: &ir::Point| match p {
            Point::Joint { joint, .. } => positions.get(joint.index()).copied(),
            Point::Marker { name, .. } => match name.as_str() {
                "LOW" => Some(DVec3::new(0.0, 0.0, 0.0)),
                "MID" => Some(DVec3::new(0.0, 0.5, 0.0)),
                "HIGH" => Some(DVec3::new(0.0, 1.0, 0.0)),
                _ => None,
            },
            _ => None,
        };
        pose_lints(&facts, &point)
            .iter()
            .map(|d| d.code.name)
            .collect()
    }

    /// A standing human, in metres, with `up` along `axis`.
    fn standing(axis: usize) -> Vec<DVec3> {
        let at = |side: f64, height: f64| {
            let mut p = DVec3::new(side, 0.0, 0.0);
            p[axis] = height;
            if axis == 0 {
                p.y = side;
            }
            p
        };
        vec![
            at(0.0, 1.0),
            at(0.0, 1.2),
            at(0.0, 1.5),
            at(0.0, 1.7),
            at(-0.2, 1.45),
            at(-0.3, 1.1),
            at(0.2, 1.45),
            at(-0.1, 0.1),
            at(0.1, 0.1),
        ]
    }

    #[test]
    fn the_spine_ends_at_the_head() {
        let s = human(Axis::Y);
        assert_eq!(spine_end(&s), Some((JointId(3), 3)));
        let legs_only = skeleton(
            Axis::Y,
            &[
                ("root", None, marker("A")),
                ("left_leg", Some(0), marker("A")),
                ("right_leg", Some(0), marker("A")),
            ],
        );
        assert_eq!(spine_end(&legs_only), None);
    }

    #[test]
    fn a_standing_human_is_clean() {
        assert!(lints_of(&human(Axis::Y), &standing(1), Unit::M).is_empty());
        assert!(lints_of(&human(Axis::Z), &standing(2), Unit::M).is_empty());
    }

    #[test]
    fn a_spine_along_another_axis_is_a_mismatch() {
        assert_eq!(
            lints_of(&human(Axis::Y), &standing(2), Unit::M),
            ["up_axis_mismatch"]
        );
        assert_eq!(
            lints_of(&human(Axis::Z), &standing(0), Unit::M),
            ["up_axis_mismatch"]
        );
    }

    /// 60 degrees from `up` is the limit: a spine leaning 55 degrees is
    /// accepted, one leaning 65 degrees is not.
    #[test]
    fn leaning_spines_up_to_sixty_degrees_are_accepted() {
        for (degrees, expected) in [(55.0_f64, 0), (65.0, 1)] {
            let mut positions = standing(1);
            let (sin, cos) = degrees.to_radians().sin_cos();
            for (i, height) in [(1, 0.2), (2, 0.5), (3, 0.7)] {
                positions[i] = positions[0] + DVec3::new(0.0, cos, sin) * height;
            }
            let found = lints_of(&human(Axis::Y), &positions, Unit::M);
            assert_eq!(found.len(), expected, "{degrees}: {found:?}");
        }
    }

    #[test]
    fn sizes_outside_the_plausible_range_are_implausible() {
        let metres = standing(1);
        assert_eq!(
            lints_of(&human(Axis::Y), &metres, Unit::Mm),
            ["implausible_scale"]
        );
        let millimetres: Vec<DVec3> = metres.iter().map(|p| *p * 1000.0).collect();
        assert_eq!(
            lints_of(&human(Axis::Y), &millimetres, Unit::M),
            ["implausible_scale"]
        );
        assert!(lints_of(&human(Axis::Y), &millimetres, Unit::Mm).is_empty());
        let centimetres: Vec<DVec3> = metres.iter().map(|p| *p * 100.0).collect();
        assert!(lints_of(&human(Axis::Y), &centimetres, Unit::Cm).is_empty());
        // 0.3 m and 3 m are the limits, inclusive.
        for (scale, expected) in [(0.29, 1), (0.3, 0), (3.0, 0), (3.1, 1)] {
            let scaled: Vec<DVec3> = metres.iter().map(|p| *p * scale / 1.6).collect();
            let found = lints_of(&human(Axis::Y), &scaled, Unit::M);
            assert_eq!(found.len(), expected, "{scale} m: {found:?}");
        }
    }

    /// `collinear(LOW, HIGH, at = H)` on a unit segment: fires only more
    /// than one segment length outside, below or above.
    #[test]
    fn collinear_points_more_than_a_segment_outside_are_flagged() {
        for (h, expected) in [(0.5, 0), (-0.9, 0), (-1.1, 1), (1.9, 0), (2.1, 1)] {
            let rule = Point::Collinear {
                a: Box::new(marker("LOW")),
                b: Box::new(marker("HIGH")),
                at: ir::Height::Length(ir::Length::Literal {
                    millimetres: h * 1000.0,
                    span: span(),
                }),
                span: span(),
            };
            let mut s = human(Axis::Y);
            s.joints[1].rule = rule;
            let found = lints_of(&s, &standing(1), Unit::M);
            assert_eq!(found.len(), expected, "at = {h}: {found:?}");
        }
    }

    /// A `collinear` inside the joint-centre forms is checked too: under
    /// `P + V`, in a frame's origin under `local`, and in a `let` that two
    /// joints use (one warning, for the first).
    #[test]
    fn a_collinear_inside_other_forms_and_lets_is_checked_once() {
        let outside = |file: u32| Point::Collinear {
            a: Box::new(marker("LOW")),
            b: Box::new(marker("HIGH")),
            at: ir::Height::Length(ir::Length::Literal {
                millimetres: 3000.0,
                span: span(),
            }),
            span: Span::new(FileId(file), 0..1),
        };
        let vector = || ir::Vector::Difference {
            a: Box::new(marker("HIGH")),
            b: Box::new(marker("MID")),
            span: span(),
        };
        let translate = |point: Point| Point::Translate {
            op: ir::Arith::Add,
            point: Box::new(point),
            by: Box::new(vector()),
            span: span(),
        };
        let framed = |origin: Point| Point::Local {
            frame: Box::new(ir::Frame::Build {
                origin: Box::new(origin),
                first: (Axis::X, Box::new(vector())),
                second: (Axis::Z, Box::new(vector())),
                span: span(),
            }),
            by: [None, None, None],
            span: span(),
        };
        let mut s = human(Axis::Y);
        s.joints[1].rule = translate(outside(1));
        assert_eq!(lints_of(&s, &standing(1), Unit::M), ["collinear_outside"]);
        s.joints[1].rule = framed(outside(1));
        assert_eq!(lints_of(&s, &standing(1), Unit::M), ["collinear_outside"]);
        // A point `let` with the rule, used by two joints.
        s.lets.push(ir::Let {
            name: "high".into(),
            name_span: span(),
            value: ir::Value::Point(outside(1)),
        });
        let the_let = || Point::Let {
            id: ir::LetId(0),
            span: span(),
        };
        s.joints[1].rule = translate(the_let());
        s.joints[2].rule = the_let();
        assert_eq!(lints_of(&s, &standing(1), Unit::M), ["collinear_outside"]);
        // Two rules of their own: two warnings.
        s.joints[2].rule = outside(2);
        assert_eq!(
            lints_of(&s, &standing(1), Unit::M),
            ["collinear_outside", "collinear_outside"]
        );
    }

    /// Only the `else` alternative that was used is checked.
    #[test]
    fn an_unused_fallback_is_not_checked() {
        let outside = Point::Collinear {
            a: Box::new(marker("LOW")),
            b: Box::new(marker("HIGH")),
            at: ir::Height::Point(Box::new(joint_point(3))),
            span: span(),
        };
        let mut s = human(Axis::Y);
        s.joints[1].rule = Point::Else {
            first: Box::new(marker("MID")),
            fallback: Box::new(outside.clone()),
            span: span(),
        };
        // The head is at 1.7: inside one segment length above HIGH.
        assert!(lints_of(&s, &standing(1), Unit::M).is_empty());
        let mut positions = standing(1);
        positions[3].y = 2.5;
        s.joints[1].rule = Point::Else {
            first: Box::new(marker("MISSING")),
            fallback: Box::new(outside),
            span: span(),
        };
        assert_eq!(lints_of(&s, &positions, Unit::M), ["collinear_outside"]);
    }

    #[test]
    fn amounts_have_three_significant_digits() {
        assert_eq!(amount(1.6), "1.6");
        assert_eq!(amount(0.0016), "0.0016");
        assert_eq!(amount(1700.0), "1700");
        assert_eq!(amount(1.23456), "1.23");
        assert_eq!(amount(-0.051234), "-0.0512");
        assert_eq!(amount(0.0), "0");
    }
}
