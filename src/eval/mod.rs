//! The eval stage: a checked [`ir::Skeleton`](crate::resolve::ir::Skeleton)
//! and a capture in, a posed skeleton (the joint tree with positions in
//! Maya's scene units and axes) out.
//!
//! Rules are compiled once (marker names become slots into the needed
//! markers, length literals become capture units), the pose is chosen in
//! one streaming pass over the capture ([`pose`]), then every joint is
//! evaluated in the skeleton's `eval_order` with `glam::DVec3` in the
//! capture's own units and axes, and only then converted to Maya's scene
//! unit and up axis ([`SceneSpace`]).

pub mod frames;
pub mod params;
mod pose;
pub mod program;
mod protocols;
pub mod rules;
pub mod sanity;
mod space;

use crate::capture::FrameSource;
use std::collections::HashMap;

use glam::DVec3;

pub use sanity::CaptureUp;
pub use space::{MayaUp, Placement, SceneMap, SceneSpace};

use crate::capture::{CaptureSummary, GapKind, MarkerGaps, TrcHeader};
use crate::diagnostics::{codes, words, Diagnostic};
use crate::resolve::{ir, suggest};
use crate::source::{SourceMap, Span};
use crate::syntax::ast::{Axis, Unit};
use params::ParamValues;
use rules::{Compiler, Evaluator, Failure, MissingUse, Rule};

/// Which pose of the capture to build the skeleton in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PoseChoice {
    /// The first frame in which every needed marker is present (and, if
    /// any frame has that, none is at exactly (0, 0, 0)).
    FirstComplete,
    /// `--frame N`: the Frame# as written in the capture.
    Frame(i64),
    /// `--time T`: the row whose Time is nearest to T seconds.
    Time(f64),
    /// `--mean A..B`: each marker's mean over frames A to B (inclusive),
    /// skipping the frames where it is missing.
    Mean { first: i64, last: i64 },
}

/// What the eval stage needs besides the skeleton and the capture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    pub pose: PoseChoice,
    /// Maya's scene unit (centimetres unless the scene says otherwise).
    pub scene_unit: Unit,
    pub maya_up: MayaUp,
    /// The capture's vertical axis, when the command line or the project
    /// file says it: it wins over the skeleton's `up`.
    pub capture_up: Option<CaptureUp>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            pose: PoseChoice::FirstComplete,
            scene_unit: Unit::Cm,
            maya_up: MayaUp::Y,
            capture_up: None,
        }
    }
}

/// What `up = auto` found in the rest pose.
#[derive(Debug, Clone, PartialEq)]
pub enum FoundUp {
    /// The pose stands along `axis`: from the joint `from` (the root) up
    /// to the joint `to`.
    Along {
        axis: Axis,
        from: String,
        to: String,
    },
    /// The pose does not say (no spine, or one upside down): the default
    /// `y` is kept; `why` in words.
    CannotTell { why: String },
}

impl FoundUp {
    /// The finding in words, with the flag that overrides it, for the
    /// build's line on stderr.
    pub fn explain(&self, pose: &Pose) -> String {
        match self {
            FoundUp::Along { axis, from, to } => format!(
                "the capture stands along `{}` in {}, from `{from}` up to `{to}` (`--capture-up AXIS` says otherwise)",
                axis.letter(),
                pose.describe()
            ),
            FoundUp::CannotTell { why } => format!(
                "cannot tell which axis the capture stands along ({why}), so its vertical is `y`; `--capture-up AXIS` says it"
            ),
        }
    }
}

/// The pose the skeleton was built in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pose {
    Frame {
        number: i64,
        time: f64,
        chosen: Chosen,
    },
    Mean {
        first: i64,
        last: i64,
        frames: u64,
    },
}

/// Why this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Chosen {
    /// `--frame N`.
    Requested,
    /// `--time T`: the row nearest to T.
    NearestTo(f64),
    /// The default: the first frame with every needed marker present and
    /// none at exactly (0, 0, 0).
    FirstComplete,
    /// The default when every frame has a needed marker at (0, 0, 0): the
    /// first frame with every needed marker present.
    FirstPresent,
}

impl Pose {
    /// The pose in words: `frame 30 (time 0.3 s)`, `the mean of frames 1..100`.
    pub fn describe(&self) -> String {
        match self {
            Pose::Frame { number, time, .. } => {
                format!("frame {number} (time {} s)", words::seconds(*time))
            }
            Pose::Mean { first, last, .. } => format!("the mean of frames {first}..{last}"),
        }
    }

    /// The pose in words, with why it was chosen (for the MEL header and
    /// the CLI's note on stderr).
    pub fn explain(&self) -> String {
        match self {
            Pose::Frame { chosen, .. } => {
                let why = match chosen {
                    Chosen::Requested => "as requested with --frame".to_string(),
                    Chosen::NearestTo(t) => format!("the row nearest to --time {t}"),
                    Chosen::FirstComplete => "the first frame with every needed marker".to_string(),
                    Chosen::FirstPresent => {
                        "the first frame with every needed marker present (every frame has one at 0, 0, 0)"
                            .to_string()
                    }
                };
                format!("{}, {why}", self.describe())
            }
            Pose::Mean { frames, .. } => {
                format!(
                    "{} ({}, gaps skipped)",
                    self.describe(),
                    words::count(*frames, "frame")
                )
            }
        }
    }
}

/// The evaluated skeleton, ready for an emitter.
#[derive(Debug, Clone, PartialEq)]
pub struct PosedSkeleton {
    pub name: String,
    /// The display names of the inputs.
    pub skeleton_file: String,
    pub capture_file: String,
    /// `//!` lines of the skeleton's file, and `///` lines of the skeleton.
    pub file_docs: Vec<String>,
    pub docs: Vec<String>,
    /// In depth-first pre-order, the root first, as in the IR.
    pub joints: Vec<PosedJoint>,
    pub pose: Pose,
    pub space: SceneSpace,
    /// The parameter values used, one per `ir::Skeleton::params`.
    pub params: Vec<params::UsedParam>,
    /// What `up = auto` found (None when the skeleton gives its axis, or
    /// the build was told it).
    pub found_up: Option<FoundUp>,
}

impl PosedSkeleton {
    /// The parameters whose values the build used, for the output
    /// headers: [`PosedSkeleton::params`] less those that nothing needed
    /// and nothing gave a value ([`ir::Skeleton::needed_params`]: a
    /// removed limb's measurement), whose value is NaN because it was
    /// never evaluated (a given value or an evaluated default is finite:
    /// E0718 and E0406 refuse the others).
    pub fn params_used(&self) -> impl Iterator<Item = &params::UsedParam> {
        self.params.iter().filter(|p| !p.value.is_nan())
    }

    /// Moves the pose by `placement` (`--place`, `--face`), and keeps it in
    /// [`PosedSkeleton::space`], so that every frame evaluated in this
    /// space (`frames::FrameEvaluator`) is placed alike.
    pub fn place(&mut self, placement: Placement) {
        let up = self.space.maya_up;
        for joint in &mut self.joints {
            joint.position = placement.apply(joint.position, up);
            for point in joint.orient.iter_mut().flatten() {
                *point = placement.apply(*point, up);
            }
        }
        self.space.placement = placement;
    }
}

/// One joint with its position.
#[derive(Debug, Clone, PartialEq)]
pub struct PosedJoint {
    pub name: String,
    /// Index into [`PosedSkeleton::joints`]; `None` for the root.
    pub parent: Option<usize>,
    /// Absolute, in Maya's scene unit and axes; always finite.
    pub position: DVec3,
    /// `///` lines of the joint.
    pub docs: Vec<String>,
    /// The joint's rule in `.skel` syntax (lengths in mm).
    pub rule: String,
    /// Where its explicit `orient` aim and up points are in this pose, in
    /// the scene unit and axes (`None` where it has none, or the point
    /// cannot be evaluated here).
    pub orient: [Option<DVec3>; 2],
}

/// The needed markers that the capture has, each with a slot.
struct Needed<'a> {
    /// Per slot: the marker name, its capture column and its first use.
    markers: Vec<(&'a str, usize, Span)>,
    /// Per slot: the use a gap warning labels, and where it sits with
    /// respect to `else`: the first use of the most exposed kind (a rule
    /// without `else` before one whose `else` does not cover it, before a
    /// covered one), since that is where a gap breaks a frame.
    contexts: Vec<(ElseContext, Span)>,
    slots: HashMap<String, usize>,
}

/// Where a marker use sits in its joint's rule, for the help of a gap
/// warning (which must not suggest an `else` to a rule that has one).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum ElseContext {
    /// The use is in an alternative that an `else` fallback follows: the
    /// fallback already takes over where the marker is missing.
    Covered,
    /// The rule has an `else`, but none covers this use (it is in the last
    /// alternative, or outside the `else`).
    Uncovered,
    /// The rule has no `else`.
    NoElse,
}

/// An expression that may use markers: a rule or `orient` point, or a
/// `let` value or parameter default.
#[derive(Clone, Copy)]
enum Root<'a> {
    Point(&'a ir::Point),
    Value(&'a ir::Value),
}

impl<'a> Root<'a> {
    fn visit(self, f: &mut dyn FnMut(&'a ir::Point)) {
        match self {
            Root::Point(p) => p.visit(f),
            Root::Value(v) => v.visit_points(f),
        }
    }
}

/// The [`ElseContext`] of the marker use at `target` in `rule`: covered
/// when the use lies inside the first alternative of an `else` (an
/// alternative's text contains its uses, and never its fallback's).
fn else_context(rule: Root<'_>, target: Span) -> ElseContext {
    let mut has_else = false;
    let mut covered = false;
    rule.visit(&mut |p| {
        if let ir::Point::Else { first, .. } = p {
            has_else = true;
            let alternative = first.span();
            covered |= alternative.file == target.file
                && alternative.start <= target.start
                && target.end <= alternative.end;
        }
    });
    match (has_else, covered) {
        (false, _) => ElseContext::NoElse,
        (true, true) => ElseContext::Covered,
        (true, false) => ElseContext::Uncovered,
    }
}

impl<'a> Needed<'a> {
    /// The markers of the rules, the `orient` points, the `let`s, and the
    /// defaults of the parameters not `given`.
    fn new(skeleton: &'a ir::Skeleton, header: &TrcHeader, given: &ParamValues) -> Needed<'a> {
        let mut markers: Vec<(&str, usize, Span)> = Vec::new();
        let mut contexts: Vec<(ElseContext, Span)> = Vec::new();
        let mut slots: HashMap<String, usize> = HashMap::new();
        let mut add = |value: Root<'a>| {
            value.visit(&mut |p| {
                let ir::Point::Marker { name, span } = p else {
                    return;
                };
                let span = *span;
                if let Some(&slot) = slots.get(name.as_str()) {
                    let here = else_context(value, span);
                    if let Some(kept) = contexts.get_mut(slot) {
                        if here > kept.0 {
                            *kept = (here, span);
                        }
                    }
                    return;
                }
                if let Some(column) = header.marker_index(name) {
                    slots.insert(name.to_string(), markers.len());
                    markers.push((name, column, span));
                    contexts.push((else_context(value, span), span));
                }
            });
        };
        // An `orient` point's markers are needed like a rule's: the rest
        // pose must have them.
        skeleton
            .joints
            .iter()
            .flat_map(|j| std::iter::once(&j.rule).chain(j.orient.points()))
            .for_each(|p| add(Root::Point(p)));
        skeleton
            .lets
            .iter()
            .for_each(|l| add(Root::Value(&l.value)));
        let needed_params = skeleton.needed_params();
        for (i, param) in skeleton.params.iter().enumerate() {
            if given.0.get(i).is_some_and(Option::is_some) || !needed_params[i] {
                continue;
            }
            if let Some(default) = &param.default {
                add(Root::Value(default));
            }
        }
        Needed {
            markers,
            contexts,
            slots,
        }
    }

    fn compiler<'c>(
        &'c self,
        skeleton: &'c ir::Skeleton,
        unit: Unit,
        params: &'c [f64],
    ) -> Compiler<'c> {
        compiler(skeleton, &self.slots, unit, params)
    }

    fn compile(&self, skeleton: &ir::Skeleton, unit: Unit, params: &[f64]) -> Vec<Rule> {
        let compiler = self.compiler(skeleton, unit, params);
        skeleton
            .joints
            .iter()
            .map(|j| compiler.point(&j.rule))
            .collect()
    }
}

/// The compiler of `skeleton`'s expressions for a capture in `unit`.
fn compiler<'c>(
    skeleton: &'c ir::Skeleton,
    slots: &'c HashMap<String, usize>,
    unit: Unit,
    params: &'c [f64],
) -> Compiler<'c> {
    Compiler {
        slots,
        per_mm: 1.0 / unit.in_mm(),
        up: skeleton.up.index(),
        lets: &skeleton.lets,
        params,
    }
}

/// The most uses of an absent marker labelled in its `E0401`: the
/// renderer's cost grows with the labels on a line, and a rule using one
/// marker thousands of times would take seconds to show.
const MAX_USES_LABELLED: usize = 10;

/// Whether `skeleton` allows the lint of `diagnostic` (`allow NAME` in the
/// skeleton or its bases). Errors are never allowed.
pub fn allowed_by(skeleton: &ir::Skeleton, diagnostic: &Diagnostic) -> bool {
    !diagnostic.is_error()
        && diagnostic
            .code
            .lint
            .is_some_and(|l| skeleton.allowed_lints.iter().any(|a| a == l.name))
}

/// Below this share of the skeleton's markers in the capture, the capture
/// is taken to be of another protocol: one E0407 instead of one E0401 per
/// absent marker (the cause is the capture, not each rule).
const FOREIGN_SHARE: f64 = 0.25;

/// The checks that need only the capture's header (and the parameters'
/// values): every marker the skeleton needs (outside an `else`
/// alternative that covers it) is in the capture, the capture is of the
/// skeleton's protocol at all, no joint of a skeleton without a marker set
/// shadows a marker of the capture, and every parameter the joints need
/// has a value (E0424). Used by `skelc build` and `skelc check --trc`;
/// lints the skeleton allows are left out.
pub fn check_capture(
    skeleton: &ir::Skeleton,
    header: &TrcHeader,
    params: &ParamValues,
) -> Vec<Diagnostic> {
    let absent = absent_markers_given(skeleton, header, params);
    let absent_names: Vec<&str> = absent.iter().map(|(name, _)| name.as_str()).collect();
    let unchosen = header.unchosen_subject(&absent_names);
    let mut out = match (unchosen, foreign_capture(skeleton, header, absent.len())) {
        // Every subject has the markers: the cause is the missing choice.
        (Some(d), _) => vec![d],
        (None, Some(d)) => vec![d],
        (None, None) => absent
            .iter()
            .map(|(name, spans)| marker_not_in_capture(name, spans, header))
            .collect(),
    };
    out.extend(shadowed_markers(skeleton, header));
    out.extend(ambiguous_markers(
        &Needed::new(skeleton, header, params),
        header,
    ));
    out.extend(params_without_value(skeleton, params));
    out.retain(|d| !allowed_by(skeleton, d));
    out
}

/// The markers the skeleton's rules, `orient` points, `let`s and
/// parameter defaults need (no `else` covering them) that the capture of
/// `header` lacks, each with its uses.
pub fn absent_markers(skeleton: &ir::Skeleton, header: &TrcHeader) -> Vec<(String, Vec<Span>)> {
    absent_markers_given(
        skeleton,
        header,
        &ParamValues::defaults(skeleton.params.len()),
    )
}

/// [`absent_markers`], leaving out the defaults of the parameters given.
fn absent_markers_given(
    skeleton: &ir::Skeleton,
    header: &TrcHeader,
    given: &ParamValues,
) -> Vec<(String, Vec<Span>)> {
    let needed = Needed::new(skeleton, header, given);
    // Only the markers matter here: the parameters' values do not.
    let placeholders = vec![0.0; skeleton.params.len()];
    let compiler = needed.compiler(skeleton, header.units, &placeholders);
    let rules = skeleton.joints.iter().map(|j| &j.rule);
    let orient_points = skeleton.joints.iter().flat_map(|j| j.orient.points());
    let mut values: Vec<rules::Compiled> = rules
        .chain(orient_points)
        .map(|p| rules::Compiled::Point(compiler.point(p)))
        .collect();
    let needed_params = skeleton.needed_params();
    for (i, param) in skeleton.params.iter().enumerate() {
        if given.0.get(i).is_some_and(Option::is_some) || !needed_params[i] {
            continue;
        }
        values.extend(param.default.as_ref().map(|d| compiler.value(d)));
    }
    // One entry per absent marker, with its uses.
    let mut absent: Vec<(String, Vec<Span>)> = Vec::new();
    let mut index: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    for value in &values {
        for MissingUse { name, span, .. } in rules::absent_markers_of(value) {
            match index.get(&name) {
                Some(&i) => {
                    if let Some((_, spans)) = absent.get_mut(i) {
                        spans.push(span);
                    }
                }
                None => {
                    index.insert(name.clone(), absent.len());
                    absent.push((name, vec![span]));
                }
            }
        }
    }
    absent
}

/// A needed marker whose name the capture gives to two points (a C3D file
/// may repeat labels; the reader only warns): the rule cannot say which
/// point it means. One error per name, at its first use, naming both.
fn ambiguous_markers(needed: &Needed, header: &TrcHeader) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for &(name, column, span) in &needed.markers {
        let Some(other) = header.columns_named(name).get(1).copied() else {
            continue;
        };
        let mut d = Diagnostic::new(
            &codes::AMBIGUOUS_C3D_LABEL,
            format!(
                "marker `{name}` is two points of the capture `{}` (points {} and {})",
                header.file_name,
                column + 1,
                other + 1
            ),
        )
        .with_primary(span, "this marker could be either point");
        for index in [column, other] {
            if let Some(marker) = header.markers.get(index) {
                d = d.with_secondary(marker.span, format!("`{name}` (point {})", index + 1));
            }
        }
        let key = |index: usize| format!("\"{name}#{}\"", index + 1);
        out.push(
            d.with_note("the capture labels both points the same; skelc cannot tell which one the rule means")
                .with_help(format!(
                    "name the point in the rule by its number, as `skelc markers` lists repeated labels: {} or {}; or rename one of them in the capture (POINT:LABELS)",
                    key(column),
                    key(other)
                )),
        );
    }
    out
}

fn marker_not_in_capture(name: &str, spans: &[Span], header: &TrcHeader) -> Diagnostic {
    let mut d = Diagnostic::new(
        &codes::MARKER_NOT_IN_CAPTURE,
        format!(
            "marker `{name}` is not in the capture `{}`",
            header.file_name
        ),
    );
    for (i, span) in spans.iter().take(MAX_USES_LABELLED).enumerate() {
        d = if i == 0 {
            d.with_primary(*span, "not a marker of the capture")
        } else {
            d.with_secondary(*span, "also used here")
        };
    }
    if spans.len() > MAX_USES_LABELLED {
        d = d.with_note(format!(
            "`{name}` is used {} more {}; only the first {MAX_USES_LABELLED} uses are shown",
            spans.len() - MAX_USES_LABELLED,
            words::noun_for(spans.len() - MAX_USES_LABELLED, "time")
        ));
    }
    d = d
        .with_secondary(header.marker_row_span, "the capture's markers")
        .with_note(format!(
            "`{}` has {}",
            header.file_name,
            words::count(header.markers.len(), "marker")
        ));
    let close = suggest::suggest(name, header.rule_names());
    d.with_help(suggest::did_you_mean(&close).unwrap_or_else(|| {
        "correct the marker name, add an `else` fallback, or use a capture of the right protocol"
            .to_string()
    }))
}

/// E0407: the capture shares none, or almost none, of the skeleton's
/// markers (under [`FOREIGN_SHARE`]), and at least two needed markers are
/// absent: one error for the one cause.
fn foreign_capture(
    skeleton: &ir::Skeleton,
    header: &TrcHeader,
    absent_needed: usize,
) -> Option<Diagnostic> {
    let used = skeleton.markers_used();
    let shared: Vec<&str> = used
        .iter()
        .copied()
        .filter(|m| header.marker_index(m).is_some())
        .collect();
    if absent_needed < 2 || shared.len() as f64 >= FOREIGN_SHARE * used.len() as f64 {
        return None;
    }
    let file = &header.file_name;
    let total = used.len();
    let message = match shared.len() {
        0 => format!(
            "the capture `{file}` has none of the {total} markers skeleton `{}` uses",
            skeleton.name
        ),
        n => format!(
            "the capture `{file}` has only {n} of the {total} markers skeleton `{}` uses",
            skeleton.name
        ),
    };
    let mut d = Diagnostic::new(&codes::FOREIGN_CAPTURE, message)
        .with_primary(
            skeleton.name_span,
            "this skeleton's rules need markers the capture does not have",
        )
        .with_secondary(header.marker_row_span, "the capture's markers");
    let absent: Vec<&str> = used
        .iter()
        .copied()
        .filter(|m| header.marker_index(m).is_none())
        .collect();
    const LISTED: usize = 8;
    let listed: Vec<&str> = absent.iter().copied().take(LISTED).collect();
    let more = absent.len().saturating_sub(LISTED);
    let lacks = if more > 0 {
        let quoted: Vec<String> = listed.iter().map(|m| format!("`{m}`")).collect();
        format!("{} and {more} more", quoted.join(", "))
    } else {
        suggest::list(&listed)
    };
    d = d.with_note(format!("the capture lacks {lacks}"));
    if let Some(set) = &skeleton.markerset {
        d = d.with_note(format!(
            "the skeleton's markers are those of the set `{set}`"
        ));
    }
    let protocol = protocols::best_match(header.markers.iter().map(|m| m.name.as_str()))
        .filter(|p| skeleton.markerset.as_deref() != Some(p.set) && p.shared > shared.len());
    match protocol {
        Some(p) => {
            d = d.with_note(format!(
                "the capture's names look like those of the std marker set `{}` (`use \"std/markersets\"`): it has {} of its {} markers",
                p.set, p.shared, p.size
            ));
            let help = match p.skeleton {
                Some((file, name)) => format!(
                    "use a capture of the skeleton's marker protocol, or a skeleton for `{}`, such as `{name}` of `use \"std/{file}\"`",
                    p.set
                ),
                None => format!(
                    "use a capture of the skeleton's marker protocol, or a skeleton on the marker set `{}`",
                    p.set
                ),
            };
            Some(d.with_help(help))
        }
        None => Some(d.with_help(
            "use a capture of the skeleton's marker protocol, or rename the markers in the rules to the capture's",
        )),
    }
}

/// W0404: in a skeleton without a marker set, a name in a rule means the
/// joint when a joint has it, so a joint named like a capture marker hides
/// that marker from every rule.
fn shadowed_markers(skeleton: &ir::Skeleton, header: &TrcHeader) -> Vec<Diagnostic> {
    if skeleton.markerset.is_some() {
        // With a set, a name that is both is E0207 (a joint) or E0233 (a
        // `let` or parameter) already.
        return Vec::new();
    }
    let mut out = Vec::new();
    for joint in &skeleton.joints {
        let Some(column) = header.marker_index(&joint.name) else {
            continue;
        };
        let mut d = Diagnostic::new(
            &codes::JOINT_SHADOWS_MARKER,
            format!(
                "joint `{}` has the name of a marker of the capture `{}`",
                joint.name, header.file_name
            ),
        )
        .with_primary(joint.name_span, "this joint's name is also a marker's");
        if let Some(marker) = header.markers.get(column) {
            d = d.with_secondary(marker.span, "the capture's marker of that name");
        }
        out.push(
            d.with_note(format!(
                "the skeleton has no marker set, so `{}` in a rule means the joint, never the marker",
                joint.name
            ))
            .with_help(
                "rename the joint (joints are usually named in words, e.g. `left_knee`), or give the skeleton a marker set (`skeleton NAME : SET`)",
            ),
        );
    }
    // A `let` or parameter named like a capture marker hides it from every
    // rule: names share one scope (E0233, as with a marker set).
    let values = skeleton
        .lets
        .iter()
        .map(|l| ("`let`", &l.name, l.name_span))
        .chain(
            skeleton
                .params
                .iter()
                .map(|p| ("parameter", &p.name, p.name_span)),
        );
    for (what, name, span) in values {
        let Some(column) = header.marker_index(name) else {
            continue;
        };
        let mut d = Diagnostic::new(
            &codes::NAME_CLASH,
            format!(
                "`{name}` is both a {what} and a marker of the capture `{}`",
                header.file_name
            ),
        )
        .with_primary(span, format!("the {what}"));
        if let Some(marker) = header.markers.get(column) {
            d = d.with_secondary(marker.span, "the capture's marker of that name");
        }
        out.push(d.with_help(
            "joints, `let`s, parameters and markers share one scope: rename the one of the skeleton",
        ));
    }
    out
}

/// The gap warnings (W0402) of `skeleton`'s needed markers over a whole
/// capture, from a [`CaptureSummary`] of every frame: what `skelc check
/// --trc` reports without choosing a frame. Lints the skeleton allows are
/// left out.
pub fn check_gaps(
    skeleton: &ir::Skeleton,
    header: &TrcHeader,
    summary: &CaptureSummary,
) -> Vec<Diagnostic> {
    gap_warnings(skeleton, header, summary, "")
}

/// [`check_gaps`] over the frames `summary` counted; `read` says which
/// frames those are (`"animated"`: the frames of `build --animate`, "10 of
/// the 100 frames animated from `x.trc`"), or is empty for all of them.
pub fn gap_warnings(
    skeleton: &ir::Skeleton,
    header: &TrcHeader,
    summary: &CaptureSummary,
    read: &str,
) -> Vec<Diagnostic> {
    let needed = Needed::new(
        skeleton,
        header,
        &ParamValues::defaults(skeleton.params.len()),
    );
    let gaps: Vec<MarkerGaps> = needed
        .markers
        .iter()
        .map(|m| summary.gaps.get(m.1).cloned().unwrap_or_default())
        .collect();
    let mut out = gap_lints(&needed, &gaps, summary.frames, header, read);
    out.retain(|d| !allowed_by(skeleton, d));
    out
}

/// Evaluates `skeleton` on the capture behind `reader`: chooses the pose,
/// evaluates every rule, converts to Maya's scene unit and axes. Returns
/// the posed skeleton unless an error was found, and every diagnostic
/// (errors, and the runtime lints not allowed by the skeleton).
pub fn evaluate<R: FrameSource>(
    skeleton: &ir::Skeleton,
    reader: R,
    sources: &mut SourceMap,
    options: &Options,
    params: &ParamValues,
) -> (Option<PosedSkeleton>, Vec<Diagnostic>) {
    match options.capture_up {
        Some(given) => evaluate_standing(
            &skeleton.standing_along(given.axis),
            reader,
            sources,
            options,
            params,
        ),
        None => evaluate_standing(skeleton, reader, sources, options, params),
    }
}

/// `up = auto`: the axis the rest pose stands along, from the root up its
/// spine ([`sanity::spine`]). The joints that give it (the root, the head)
/// seldom depend on `up`, so the pose evaluated with the default `y` says.
fn find_up(skeleton: &ir::Skeleton, positions: &[Option<DVec3>]) -> FoundUp {
    let Some(spine) = sanity::spine(skeleton, positions) else {
        return FoundUp::CannotTell {
            why: "the skeleton has no spine from its root, or it has no length in this pose"
                .to_string(),
        };
    };
    let from = skeleton.joint(skeleton.root()).name.clone();
    let to = skeleton.joint(spine.end).name.clone();
    match spine.stands_along() {
        (axis, true) => FoundUp::Along { axis, from, to },
        (axis, false) => FoundUp::CannotTell {
            why: format!(
                "from `{from}` to `{to}` the pose runs down `{}`",
                axis.letter()
            ),
        },
    }
}

/// [`evaluate`] once the vertical axis is the skeleton's `up` (or is to
/// be found, for `up = auto`).
fn evaluate_standing<R: FrameSource>(
    skeleton: &ir::Skeleton,
    reader: R,
    sources: &mut SourceMap,
    options: &Options,
    params: &ParamValues,
) -> (Option<PosedSkeleton>, Vec<Diagnostic>) {
    let header = reader.header().clone();
    let mut diagnostics = check_capture(skeleton, &header, params);
    if diagnostics.iter().any(Diagnostic::is_error) {
        return (None, diagnostics);
    }
    let needed = Needed::new(skeleton, &header, params);
    let unit = header.units;
    // The given values; a default is NaN until it is evaluated on the
    // pose (choosing the pose needs only the markers).
    let mut values: Vec<f64> = (0..skeleton.params.len())
        .map(|i| given(params, i).map_or(f64::NAN, |g| g.value))
        .collect();
    // A complete frame has the markers of the `orient` points and of the
    // defaults to evaluate too.
    let mut complete = needed.compile(skeleton, unit, &values);
    {
        let compiler = needed.compiler(skeleton, unit, &values);
        complete.extend(
            skeleton
                .joints
                .iter()
                .flat_map(|j| j.orient.points())
                .map(|p| compiler.point(p)),
        );
        let needed_params = skeleton.needed_params();
        for (i, param) in skeleton.params.iter().enumerate() {
            if given(params, i).is_none() && needed_params[i] {
                complete.extend(param.default.as_ref().map(|d| compiler.value(d).as_point()));
            }
        }
    }
    let mut scan = pose::Scan::new(reader, needed.markers.iter().map(|m| m.1).collect());
    let picked = pose::choose(
        &mut scan,
        &options.pose,
        &complete,
        &header,
        skeleton.name_span,
        sources,
    );
    let mut picked = match picked {
        Ok(picked) => picked,
        Err(mut errors) => {
            for d in &mut errors {
                if d.code == &codes::NO_COMPLETE_FRAME {
                    add_gap_notes(d, &needed, &scan.gaps, scan.frames_read);
                }
            }
            diagnostics.extend(errors);
            return (None, diagnostics);
        }
    };

    let found_up = skeleton.up_auto.then(|| {
        // The spine's direction, from the joints on the pose as the
        // skeleton stands (its defaults on a scratch copy).
        let mut scratch = values.clone();
        let (positions, _) = in_order(
            skeleton,
            &needed,
            unit,
            &picked,
            params,
            &mut scratch,
            &mut Vec::new(),
        );
        find_up(skeleton, &positions)
    });
    let standing;
    let skeleton = match &found_up {
        Some(FoundUp::Along { axis, .. }) if *axis != skeleton.up => {
            standing = skeleton.standing_along(*axis);
            &standing
        }
        _ => skeleton,
    };
    let up = skeleton.up.index();
    let (positions, mut failures) = in_order(
        skeleton,
        &needed,
        unit,
        &picked,
        params,
        &mut values,
        &mut diagnostics,
    );
    let rules = needed.compile(skeleton, unit, &values);
    // The `orient` points must be evaluable in the rest pose too: a missing
    // marker there is the joint's E0402, like one of its rule.
    let orient_compiler = needed.compiler(skeleton, unit, &values);
    if failures.is_empty() {
        for (index, joint) in skeleton.joints.iter().enumerate() {
            for point in joint.orient.points() {
                let evaluator = Evaluator {
                    cells: &picked.cells,
                    joints: &positions,
                    up,
                };
                match evaluator.point(&orient_compiler.point(point)) {
                    Ok(_) | Err(Failure::Upstream) => {}
                    Err(failure) => {
                        failures.push((Subject::Joint(ir::JointId(index as u32)), failure))
                    }
                }
            }
        }
    }
    if !failures.is_empty() {
        // The nearest frames where the missing markers are present.
        let missing_slots: Vec<usize> = failures
            .iter()
            .filter_map(|(_, f)| match f {
                Failure::Missing(uses) => Some(uses.iter().filter_map(|u| u.slot)),
                _ => None,
            })
            .flatten()
            .collect();
        if matches!(picked.pose, Pose::Frame { .. }) && !missing_slots.is_empty() {
            if let Err(d) = scan.find_after(&mut picked, &missing_slots, sources) {
                diagnostics.push(d);
            }
        }
        for (subject, failure) in failures {
            diagnostics.push(failure_diagnostic(
                skeleton, subject, failure, &picked, &header,
            ));
        }
        return (None, diagnostics);
    }
    if diagnostics.iter().any(Diagnostic::is_error) {
        return (None, diagnostics);
    }

    let space = SceneSpace {
        capture_unit: header.units,
        scene_unit: options.scene_unit,
        capture_up: skeleton.up,
        maya_up: options.maya_up,
        placement: Placement::default(),
    };
    let mut joints = Vec::with_capacity(skeleton.joints.len());
    let mut lints = Vec::new();
    for (index, joint) in skeleton.joints.iter().enumerate() {
        let Some(position) = positions.get(index).copied().flatten() else {
            continue;
        };
        let orient_point = |point: &Option<ir::Point>| {
            let evaluator = Evaluator {
                cells: &picked.cells,
                joints: &positions,
                up,
            };
            let p = evaluator
                .point(&orient_compiler.point(point.as_ref()?))
                .ok()?;
            Some(space.to_scene(p)).filter(|p| p.is_finite())
        };
        let orient = [
            orient_point(&joint.orient.aim),
            orient_point(&joint.orient.up),
        ];
        let scene = space.to_scene(position);
        if !scene.is_finite() {
            diagnostics.push(
                Diagnostic::new(
                    &codes::NON_FINITE_RESULT,
                    format!(
                        "joint `{}` evaluates to a position that is not a finite number in {}",
                        joint.name,
                        picked.pose.describe()
                    ),
                )
                .with_primary(joint.rule.span(), "this rule gives NaN or infinity")
                .with_help("check the capture's values for the markers of this rule in that frame"),
            );
            continue;
        }
        if let Some(parent) = joint.parent {
            let parent_position = positions.get(parent.index()).copied().flatten();
            if parent_position
                .is_some_and(|pp| pp.distance(position) <= f64::EPSILON * pp.length().max(1.0))
            {
                let parent_joint = skeleton.joint(parent);
                lints.push(
                    Diagnostic::new(
                        &codes::ZERO_LENGTH_BONE,
                        format!(
                            "joint `{}` sits exactly on its parent `{}` in {}",
                            joint.name,
                            parent_joint.name,
                            picked.pose.describe()
                        ),
                    )
                    .with_primary(joint.name_span, "at the same position as its parent")
                    .with_secondary(parent_joint.name_span, "the parent")
                    .with_note(
                        "a bone of length zero has no direction, so Maya cannot orient the joint",
                    )
                    .with_help("change one of the two rules, or `allow zero_length_bone`"),
                );
            }
        }
        joints.push(PosedJoint {
            name: joint.name.clone(),
            parent: joint.parent.map(|p| p.index()),
            position: scene,
            docs: joint.docs.clone(),
            rule: crate::resolve::print::rule(skeleton, &joint.rule),
            orient,
        });
    }
    if diagnostics.iter().any(Diagnostic::is_error) {
        return (None, diagnostics);
    }

    lints.extend(gap_lints(
        &needed,
        &scan.gaps,
        scan.frames_read,
        &header,
        "read",
    ));
    lints.extend(origin_lints(&rules, &needed, &picked));
    let facts = SanityFacts {
        capture_up: options.capture_up,
        editable: crate::std_skeletons::std_name(sources.name(skeleton.name_span.file)).is_none(),
    };
    lints.extend(pose_sanity(
        skeleton, &needed, &header, &picked, &positions, &values, &facts,
    ));
    if let Some(finish) = scan.finish.take() {
        // The capture's own lints (W0301, W0302) obey the skeleton's
        // `allow` too: they are reported for this build of it.
        lints.extend(finish);
    }
    lints.retain(|d| !allowed_by(skeleton, d));
    diagnostics.extend(lints);

    let posed = PosedSkeleton {
        name: skeleton.name.clone(),
        skeleton_file: sources.name(skeleton.name_span.file).to_string(),
        capture_file: header.file_name.clone(),
        file_docs: Vec::new(),
        docs: skeleton.docs.clone(),
        joints,
        pose: picked.pose,
        space,
        params: params::used(skeleton, params, &values),
        found_up,
    };
    (Some(posed), diagnostics)
}

/// The joints and the parameter defaults of `skeleton` on the pose, in
/// dependency order: a default is evaluated once, here (into `values`,
/// millimetres or numbers), before the joints that use it; a `let` is
/// compiled into its uses. Returns the joints' positions (`None` where a
/// rule failed) and the failures.
fn in_order(
    skeleton: &ir::Skeleton,
    needed: &Needed,
    unit: Unit,
    picked: &pose::Picked,
    params: &ParamValues,
    values: &mut [f64],
    diagnostics: &mut Vec<Diagnostic>,
) -> (Vec<Option<DVec3>>, Vec<(Subject, Failure)>) {
    let up = skeleton.up.index();
    let per_mm = 1.0 / unit.in_mm();
    let mut positions: Vec<Option<DVec3>> = vec![None; skeleton.joints.len()];
    let mut failures: Vec<(Subject, Failure)> = Vec::new();
    // A default nothing needs is left unevaluated (NaN): it may use what
    // the capture lacks, a removed limb's markers.
    let needed_params = skeleton.needed_params();
    for step in &skeleton.order {
        let compiler = needed.compiler(skeleton, unit, values);
        let evaluator = Evaluator {
            cells: &picked.cells,
            joints: &positions,
            up,
        };
        match *step {
            ir::Step::Let(_) => {}
            ir::Step::Param(id) => {
                let i = id.index();
                let Some(default) = skeleton.params.get(i).and_then(|p| p.default.as_ref()) else {
                    continue;
                };
                if given(params, i).is_some() || !needed_params[i] {
                    continue;
                }
                let value = match compiler.value(default) {
                    rules::Compiled::Length(l) => evaluator.length(&l).map(|v| v / per_mm),
                    rules::Compiled::Number(n) => evaluator.number(&n),
                    _ => Err(Failure::Upstream),
                };
                match value {
                    Ok(v) if v.is_finite() => values[i] = v,
                    Ok(_) => diagnostics.push(non_finite_default(skeleton, id, picked)),
                    Err(Failure::Upstream) => {}
                    Err(failure) => failures.push((Subject::Param(id), failure)),
                }
            }
            ir::Step::Joint(id) => {
                let Some(joint) = skeleton.joints.get(id.index()) else {
                    continue;
                };
                match evaluator.point(&compiler.point(&joint.rule)) {
                    Ok(p) => {
                        if let Some(slot) = positions.get_mut(id.index()) {
                            *slot = Some(p);
                        }
                    }
                    Err(Failure::Upstream) => {}
                    Err(failure) => failures.push((Subject::Joint(id), failure)),
                }
            }
        }
    }
    (positions, failures)
}

/// What the pose sanity lints know of the build besides the pose.
struct SanityFacts {
    capture_up: Option<CaptureUp>,
    editable: bool,
}

/// The pose sanity lints ([`sanity`]) of the evaluated pose.
fn pose_sanity(
    skeleton: &ir::Skeleton,
    needed: &Needed,
    header: &TrcHeader,
    picked: &pose::Picked,
    positions: &[Option<DVec3>],
    values: &[f64],
    build: &SanityFacts,
) -> Vec<Diagnostic> {
    let Some(evaluated) = positions.iter().copied().collect::<Option<Vec<DVec3>>>() else {
        return Vec::new();
    };
    let up = skeleton.up.index();
    let compiler = needed.compiler(skeleton, header.units, values);
    let point = |p: &ir::Point| {
        let evaluator = Evaluator {
            cells: &picked.cells,
            joints: positions,
            up,
        };
        evaluator.point(&compiler.point(p)).ok()
    };
    let pose = picked.pose.describe();
    let facts = sanity::PoseFacts {
        skeleton,
        capture_up: build.capture_up,
        editable: build.editable,
        positions: &evaluated,
        unit: header.units,
        units_span: header.units_span,
        capture: &header.file_name,
        pose: &pose,
    };
    sanity::pose_lints(&facts, &point)
}

/// The pose sanity lints of `skeleton` on the first complete frame of the
/// capture behind `reader` (what `build` warns about with its default
/// pose), and the errors of that frame's evaluation that would stop the
/// build (a degenerate `frame`, an impossible `chord`, ...), for `skelc
/// check --trc`. The capture's and the header's problems, and the other
/// lints of that evaluation, are left to the whole-capture checks.
pub fn first_frame_sanity<R: FrameSource>(
    skeleton: &ir::Skeleton,
    reader: R,
    sources: &mut SourceMap,
    capture_up: Option<CaptureUp>,
    params: &ParamValues,
) -> Vec<Diagnostic> {
    let options = Options {
        capture_up,
        ..Options::default()
    };
    let (_, diagnostics) = evaluate(skeleton, reader, sources, &options, params);
    diagnostics
        .into_iter()
        .filter(|d| sanity::CODES.contains(&d.code) || FRAME_FAILURES.contains(&d.code))
        .collect()
}

/// The errors of one capture frame's evaluation (not of the capture's
/// header, which the checks before it report): on `build`'s default pose
/// they stop the build, so `check --trc` reports them too.
const FRAME_FAILURES: [&codes::Code; 6] = [
    &codes::DEGENERATE_COLLINEAR,
    &codes::NON_FINITE_RESULT,
    &codes::DEGENERATE_FRAME,
    &codes::PARALLEL_CROSS,
    &codes::IMPOSSIBLE_CHORD,
    &codes::DEGENERATE_CHORD,
];

fn marker_list(names: &[&str]) -> String {
    format!(
        "{} {}",
        words::noun_for(names.len(), "marker"),
        suggest::list(names)
    )
}

/// What could not be evaluated: a joint's rule, or a parameter's default.
#[derive(Debug, Clone, Copy)]
enum Subject {
    Joint(ir::JointId),
    Param(ir::ParamId),
}

impl Subject {
    /// `joint `knee``, `the default of parameter `LegLength``.
    fn describe(self, skeleton: &ir::Skeleton) -> String {
        match self {
            Subject::Joint(id) => format!("joint `{}`", skeleton.joint(id).name),
            Subject::Param(id) => format!(
                "the default of parameter `{}`",
                skeleton
                    .params
                    .get(id.index())
                    .map_or("?", |p| p.name.as_str())
            ),
        }
    }

    /// Where its expression is written.
    fn span(self, skeleton: &ir::Skeleton) -> Span {
        match self {
            Subject::Joint(id) => skeleton.joint(id).rule.span(),
            Subject::Param(id) => skeleton
                .params
                .get(id.index())
                .and_then(|p| p.default_span)
                .unwrap_or(skeleton.name_span),
        }
    }

    /// Whether its expression has an `else` on points.
    fn has_else(self, skeleton: &ir::Skeleton) -> bool {
        let mut has_else = false;
        let mut find = |p: &ir::Point| has_else |= matches!(p, ir::Point::Else { .. });
        match self {
            Subject::Joint(id) => skeleton.joint(id).rule.visit(&mut find),
            Subject::Param(id) => {
                if let Some(d) = skeleton
                    .params
                    .get(id.index())
                    .and_then(|p| p.default.as_ref())
                {
                    d.visit_points(&mut find);
                }
            }
        }
        has_else
    }
}

/// E0424 for each parameter the joints need that has neither a value nor
/// a default.
fn params_without_value(skeleton: &ir::Skeleton, params: &ParamValues) -> Vec<Diagnostic> {
    let needed = skeleton.needed_params();
    skeleton
        .params
        .iter()
        .enumerate()
        .filter(|(i, p)| needed[*i] && p.default.is_none() && given(params, *i).is_none())
        .map(|(_, p)| {
            let example = match p.ty {
                ir::ParamType::Length => "940mm",
                ir::ParamType::Number => "0.5",
            };
            Diagnostic::new(
                &codes::PARAM_WITHOUT_VALUE,
                format!("the parameter `{}` of `{}` has no value", p.name, skeleton.name),
            )
            .with_primary(p.name_span, format!("a {} with no default", p.ty.keyword()))
            .with_note("a parameter takes its value from `--param NAME=VALUE`, `--params FILE` (a Vicon `.vsk` or a Nexus `.mp`), or the project file's `[params]` table or `params = \"FILE\"`, else from its default")
            .with_help(format!(
                "give it a value, e.g. `--param {}={example}`, or a default: `param {}: {} = {example}`",
                p.name,
                p.name,
                p.ty.keyword()
            ))
        })
        .collect()
}

/// The value given from outside the skeleton for parameter `i`.
fn given(params: &ParamValues, i: usize) -> Option<&params::GivenParam> {
    params.0.get(i).and_then(Option::as_ref)
}

/// E0406 for a parameter default that is not a finite number on the pose.
fn non_finite_default(
    skeleton: &ir::Skeleton,
    id: ir::ParamId,
    picked: &pose::Picked,
) -> Diagnostic {
    let subject = Subject::Param(id);
    Diagnostic::new(
        &codes::NON_FINITE_RESULT,
        format!(
            "{} is not a finite number in {}",
            subject.describe(skeleton),
            picked.pose.describe()
        ),
    )
    .with_primary(subject.span(skeleton), "this gives NaN or infinity")
    .with_help("check the default for a division by zero or the square root of a negative number")
}

fn failure_diagnostic(
    skeleton: &ir::Skeleton,
    subject: Subject,
    failure: Failure,
    picked: &pose::Picked,
    header: &TrcHeader,
) -> Diagnostic {
    let who = subject.describe(skeleton);
    let pose = picked.pose.describe();
    let unit = header.units.suffix();
    match failure {
        Failure::Missing(uses) => {
            let mut names: Vec<&str> = Vec::new();
            for u in &uses {
                if !names.contains(&u.name.as_str()) {
                    names.push(&u.name);
                }
            }
            let where_missing = match picked.pose {
                Pose::Frame { .. } => format!("missing in {pose}"),
                Pose::Mean { first, last, .. } => {
                    format!("missing in every frame of {first}..{last}")
                }
            };
            let verb = words::is_are(names.len());
            let mut d = Diagnostic::new(
                &codes::MARKER_MISSING_IN_FRAME,
                format!(
                    "{who} needs {}, which {verb} {where_missing}",
                    marker_list(&names)
                ),
            );
            let mut zeros = false;
            for (i, u) in uses.iter().enumerate() {
                let gap = u.slot.and_then(|s| picked.gaps.get(s).copied().flatten());
                zeros |= gap == Some(GapKind::Zeros);
                let label = match gap {
                    Some(kind) => format!("{where_missing}, written as {}", kind.describe()),
                    None => where_missing.clone(),
                };
                d = if i == 0 {
                    d.with_primary(u.span, label)
                } else {
                    d.with_secondary(u.span, label)
                };
            }
            if zeros {
                d = d.with_note(ZEROS_NOTE);
            }
            let mut seen: Vec<&str> = Vec::new();
            for u in &uses {
                if seen.contains(&u.name.as_str()) {
                    continue;
                }
                seen.push(&u.name);
                let Some(slot) = u.slot else {
                    d = d.with_note(format!(
                        "`{}` is not in the capture `{}`",
                        u.name, header.file_name
                    ));
                    continue;
                };
                if let Pose::Frame { .. } = picked.pose {
                    let before = picked.before.get(slot).copied().flatten();
                    let after = picked.after.get(slot).copied().flatten();
                    let note = match (before, after) {
                        (Some(b), Some(a)) => format!(
                            "`{}` is present in frame {b} (the nearest before) and frame {a} (the nearest after)",
                            u.name
                        ),
                        (Some(b), None) => format!(
                            "`{}` is present last in frame {b}, and in no frame after",
                            u.name
                        ),
                        (None, Some(a)) => format!(
                            "`{}` is present first in frame {a}, and in no frame before",
                            u.name
                        ),
                        (None, None) => format!("`{}` is present in no frame of the capture", u.name),
                    };
                    d = d.with_note(note);
                }
            }
            d.with_help(if subject.has_else(skeleton) {
                "choose a frame where the markers are present (`--frame N`), end the rule's `else` chain with an alternative that does not need them, or pose from `--mean A..B`"
            } else {
                "choose a frame where the markers are present (`--frame N`), add an `else` fallback, or pose from `--mean A..B`"
            })
        }
        Failure::Degenerate { span, a, b } => {
            let up = skeleton.up.letter();
            Diagnostic::new(
                &codes::DEGENERATE_COLLINEAR,
                format!("the `collinear` rule of {who} is degenerate in {pose}"),
            )
            .with_primary(span, format!("its two points are at the same height ({up} = {}{unit})", a[skeleton.up.index()]))
            .with_note(format!(
                "the line runs from ({}, {}, {}) to ({}, {}, {}) {unit}, level along `{up}`: no single point of it has the height asked for",
                a.x, a.y, a.z, b.x, b.y, b.z
            ))
            .with_help("base `collinear` on points at different heights, or choose another frame")
        }
        Failure::DegenerateFrame { span, first, second } => Diagnostic::new(
            &codes::DEGENERATE_FRAME,
            format!("the `frame` of {who} is degenerate in {pose}"),
        )
        .with_primary(
            span,
            if first > 0.0 {
                "its two axes are parallel".to_string()
            } else {
                "its first axis has no length".to_string()
            },
        )
        .with_note(format!(
            "the first axis vector is {}{unit} long and the second {}{unit}; they must be apart and not on one line",
            words::distance(first),
            words::distance(second)
        ))
        .with_help("check the markers that define the axes in that frame (they coincide or lie on one line), or choose another frame"),
        Failure::ParallelCross { span, a, b } => Diagnostic::new(
            &codes::PARALLEL_CROSS,
            format!("the `cross` of {who} has parallel vectors in {pose}"),
        )
        .with_primary(span, "its two vectors are parallel, so their cross product has no direction")
        .with_note(format!(
            "the vectors are {}{unit} and {}{unit} long",
            words::distance(a),
            words::distance(b)
        ))
        .with_help("build the vectors from markers that are not on one line, or choose another frame"),
        Failure::ImpossibleChord {
            span,
            depth,
            distance,
        } => Diagnostic::new(
            &codes::IMPOSSIBLE_CHORD,
            format!("the `chord` of {who} has no solution in {pose}"),
        )
        .with_primary(
            span,
            format!(
                "the depth {}{unit} is not shorter than the marker's distance to the joint, {}{unit}",
                words::distance(depth.abs()),
                words::distance(distance)
            ),
        )
        .with_note("the chord puts the joint centre at the depth from the marker, at a right angle to the joint it aims toward: that needs the depth to be shorter than the distance")
        .with_help("check the depth (a subject measurement) and the markers in that frame, or choose another frame"),
        Failure::DegenerateChord { span, off_line } => Diagnostic::new(
            &codes::DEGENERATE_CHORD,
            format!("the plane point of the `chord` of {who} lies on the line from the marker to the joint in {pose}"),
        )
        .with_primary(span, format!(
            "its plane point is {}{unit} from that line: the three points give no plane",
            words::distance(off_line)
        ))
        .with_help("use a plane point off the line from the marker to the joint (a wand marker), or choose another frame"),
        Failure::Upstream => Diagnostic::new(
            &codes::NON_FINITE_RESULT,
            format!("{who} could not be evaluated"),
        )
        .with_primary(subject.span(skeleton), "this rule"),
    }
}

/// What a note on a gap written as zeros says.
const ZEROS_NOTE: &str =
    "skelc reads an exact (0, 0, 0) as a gap (`--keep-zeros` reads it as a position)";

fn add_gap_notes(d: &mut Diagnostic, needed: &Needed, gaps: &[MarkerGaps], frames_read: u64) {
    let mut worst: Vec<(u64, &str, &MarkerGaps)> = needed
        .markers
        .iter()
        .zip(gaps)
        .filter(|(_, g)| g.frames() > 0)
        .map(|((name, _, _), g)| (g.frames(), *name, g))
        .collect();
    worst.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(b.1)));
    for (frames, name, g) in worst.into_iter().take(3) {
        d.notes.push(format!(
            "`{name}` is missing in {} (written as {})",
            words::part_of(frames, frames_read, "frame"),
            g.describe_encodings()
        ));
    }
}

/// W0402 for every needed marker with gaps in `frames` frames; `read` is
/// empty for the whole capture, or the participle naming the frames
/// counted: "29 of the 30 frames read from `x.trc`" (the frames up to the
/// pose), "animated from" (not "of `x.trc` read").
fn gap_lints(
    needed: &Needed,
    gaps: &[MarkerGaps],
    frames: u64,
    header: &TrcHeader,
    read: &str,
) -> Vec<Diagnostic> {
    let file = header.file_name.as_str();
    let mut out = Vec::new();
    for (((name, column, _), g), (context, span)) in
        needed.markers.iter().zip(gaps).zip(&needed.contexts)
    {
        let count = g.frames();
        if count == 0 {
            continue;
        }
        let mut d = Diagnostic::new(
            &codes::MARKER_GAP,
            format!(
                "marker `{name}` has gaps in {} {} `{file}`",
                words::part_of(count, frames, "frame"),
                match read.trim() {
                    "" => "of".to_string(),
                    participle => format!("{participle} from"),
                }
            ),
        )
        .with_primary(
            *span,
            format!("missing in {}", words::count(count, "frame")),
        );
        if let Some(m) = header.markers.get(*column) {
            d = d.with_secondary(m.span, "this marker of the capture");
        }
        let zeros = if g.zeros > 0 {
            format!("; {ZEROS_NOTE}")
        } else {
            String::new()
        };
        d = d
            .with_note(format!("the gaps lie in {}", g.describe_runs()))
            .with_note(format!(
                "they are written as {}{zeros}",
                g.describe_encodings()
            ));
        let help = match context {
            ElseContext::NoElse => "fill the gaps in the capture, or add an `else` fallback",
            ElseContext::Covered => {
                "none needed if the rule's `else` fallback is right in those frames; otherwise fill the gaps in the capture"
            }
            ElseContext::Uncovered => {
                "fill the gaps in the capture, or end the rule's `else` chain with an alternative that does not need this marker"
            }
        };
        out.push(d.with_help(help));
    }
    out
}

/// W0403: with `--keep-zeros` (otherwise such cells are gaps), a needed
/// marker used at exactly (0, 0, 0) in the chosen frame.
fn origin_lints(rules: &[Rule], needed: &Needed, picked: &pose::Picked) -> Vec<Diagnostic> {
    let Pose::Frame { .. } = picked.pose else {
        return Vec::new();
    };
    let mut reported: Vec<usize> = Vec::new();
    let mut out = Vec::new();
    for rule in rules {
        rules::used_slots(rule, &picked.cells, &mut |slot, span| {
            if reported.contains(&slot)
                || picked.cells.get(slot).copied().flatten() != Some(DVec3::ZERO)
            {
                return;
            }
            reported.push(slot);
            let name = needed.markers.get(slot).map_or("?", |m| m.0);
            out.push(
                Diagnostic::new(
                    &codes::MARKER_AT_ORIGIN,
                    format!(
                        "marker `{name}` is exactly at (0, 0, 0) in {}",
                        picked.pose.describe()
                    ),
                )
                .with_primary(span, "used here as a position at the origin")
                .with_note("`--keep-zeros` reads an exact (0, 0, 0) as a position, not as a gap")
                .with_help("if the capture writes its gaps as zeros, build without `--keep-zeros`, or choose another frame"),
            );
        });
    }
    out
}
