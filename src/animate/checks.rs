//! The diagnostics of the animate stage: its plain problems and counts,
//! given the joints' spans in the skeleton and the capture's header.

use super::motion::{MotionProblem, MotionSummary, Part};
use super::rest::{Rest, RestProblem};
use super::{Rig, Target};
use crate::capture::TrcHeader;
use crate::diagnostics::{codes, words, Diagnostic};
use crate::resolve::ir;
use crate::source::Span;

/// What the checks need to know beside the problems.
pub struct Context<'a> {
    pub skeleton: &'a ir::Skeleton,
    pub rig: &'a Rig,
    /// The capture of the animation.
    pub header: &'a TrcHeader,
    /// The rest pose in words (`frame 30 (time 0.3 s)`).
    pub rest_pose: &'a str,
    /// The scene unit's suffix (`cm`).
    pub unit: &'a str,
}

impl Context<'_> {
    fn name(&self, joint: usize) -> &str {
        self.skeleton
            .joints
            .get(joint)
            .map_or("?", |j| j.name.as_str())
    }

    fn name_span(&self, joint: usize) -> Option<Span> {
        self.skeleton.joints.get(joint).map(|j| j.name_span)
    }

    fn rule_span(&self, joint: usize) -> Option<Span> {
        self.skeleton.joints.get(joint).map(|j| j.rule.span())
    }

    /// The joint's aim point in words (see [`Context::describe`]).
    fn describe_aim(&self, joint: usize) -> String {
        self.rig
            .aims
            .get(joint)
            .copied()
            .flatten()
            .map(|a| self.describe(joint, a, true))
            .unwrap_or_else(|| "its aim point".to_string())
    }

    /// `its first child \`ankle\``, `its aim point`.
    fn describe(&self, joint: usize, target: Target, aim: bool) -> String {
        match target {
            Target::Joint(t) => {
                let default = if aim {
                    self.skeleton
                        .joints
                        .get(joint)
                        .and_then(|j| j.children.first())
                } else {
                    self.skeleton
                        .joints
                        .get(joint)
                        .and_then(|j| j.children.get(1))
                };
                let which = if aim { "first" } else { "second" };
                if default.map(|c| c.index()) == Some(t) {
                    format!("its {which} child `{}`", self.name(t))
                } else {
                    format!("joint `{}`", self.name(t))
                }
            }
            Target::Point(_) => {
                if aim {
                    "its aim point".to_string()
                } else {
                    "its up point".to_string()
                }
            }
        }
    }

    fn target_span(&self, target: Target) -> Option<Span> {
        match target {
            Target::Joint(t) => self.name_span(t),
            Target::Point(k) => self.rig.points.get(k).map(|p| p.span()),
        }
    }

    /// The capture's columns of the markers `joint`'s rule uses (at most
    /// three), for a label on the capture.
    fn marker_spans(&self, joint: usize) -> Vec<Span> {
        let mut out: Vec<Span> = Vec::new();
        if let Some(j) = self.skeleton.joints.get(joint) {
            j.rule.visit_markers(&mut |name, _| {
                if let Some(m) = self
                    .header
                    .marker_index(name)
                    .and_then(|c| self.header.markers.get(c))
                {
                    if !out.contains(&m.span) && out.len() < 3 {
                        out.push(m.span);
                    }
                }
            });
        }
        out
    }

    fn with_capture(&self, mut d: Diagnostic, joint: usize, label: &str) -> Diagnostic {
        let spans = self.marker_spans(joint);
        if spans.is_empty() {
            return d.with_secondary(self.header.marker_row_span, label.to_string());
        }
        for (i, span) in spans.into_iter().enumerate() {
            d = d.with_secondary(
                span,
                if i == 0 {
                    label.to_string()
                } else {
                    "also used".to_string()
                },
            );
        }
        d
    }
}

/// E0410 (and, for an explicit up point, the same error about the up
/// point) for a rest pose that cannot orient a joint.
pub fn rest_problems(cx: &Context, problems: &[RestProblem]) -> Vec<Diagnostic> {
    problems
        .iter()
        .map(|problem| match *problem {
            RestProblem::AimCoincides { joint, target } => {
                let what = cx.describe(joint, target, true);
                let mut d = Diagnostic::new(
                    &codes::AIM_COINCIDES,
                    format!(
                        "joint `{}` and {what} coincide in the rest pose, {}",
                        cx.name(joint),
                        cx.rest_pose
                    ),
                );
                if let Some(span) = cx.name_span(joint) {
                    d = d.with_primary(span, "no direction from this joint to its aim point");
                }
                if let Some(span) = cx.target_span(target) {
                    d = d.with_secondary(span, "the aim point, at the same position");
                }
                d.with_note("skelc points a joint's X axis at its aim point; closer than 1e-6 scene units there is no direction")
                    .with_help("correct one of the two rules, or choose a rest pose where they differ (`--frame N`)")
            }
            RestProblem::UpOnAimLine { joint, target } => {
                let aim = cx.describe_aim(joint);
                let mut d = Diagnostic::new(
                    &codes::UP_ON_AIM_LINE,
                    format!(
                        "the `orient up` point of joint `{}` lies on the line to {aim} in the rest pose, {}",
                        cx.name(joint),
                        cx.rest_pose
                    ),
                );
                // The `up = ...` as written, else the point it names.
                let written = cx
                    .skeleton
                    .joints
                    .get(joint)
                    .and_then(|j| j.orient.up.as_ref())
                    .map(|p| p.span());
                match written.or_else(|| cx.target_span(target)) {
                    Some(span) => {
                        d = d.with_primary(span, "within 1 degree of the aim line");
                        if let Some(joint_span) = cx.name_span(joint) {
                            d = d.with_secondary(joint_span, "the joint being oriented");
                        }
                    }
                    None => {
                        if let Some(span) = cx.name_span(joint) {
                            d = d.with_primary(span, "its up point gives no up direction");
                        }
                    }
                }
                d.with_note("an up point turns the joint's Y axis toward it, across the bone; on the bone's line it gives no direction")
                    .with_help("choose an up point off the bone, such as a marker on the side of the limb, or a rest pose where it lies off the line (`--frame N`)")
            }
        })
        .collect()
}

/// W0410 for the joints whose default up point lay on the aim line at
/// rest.
pub fn demoted(cx: &Context, rest: &Rest) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for &joint in &rest.demoted {
        let Some(super::Up::Default(target)) = cx.rig.ups.get(joint).copied() else {
            continue;
        };
        let up = cx.describe(joint, target, false);
        let aim = cx.describe_aim(joint);
        let mut d = Diagnostic::new(
            &codes::DEGENERATE_ORIENT,
            format!(
                "joint `{}` orients by swing only: {up} lies on the line to {aim} in the rest pose",
                cx.name(joint)
            ),
        );
        if let Some(span) = cx.name_span(joint) {
            d = d.with_primary(span, "swing only in every frame");
        }
        if let Some(span) = cx.target_span(target) {
            d = d.with_secondary(span, "the up point, within 1 degree of the aim line");
        }
        out.push(
            d.with_note(format!(
                "in {}, so the twist of `{}` about its bone follows its parent's",
                cx.rest_pose,
                cx.name(joint)
            ))
            .with_help("choose a rest pose where the second child lies off the aim line, or `allow degenerate_orient`"),
        );
    }
    out
}

/// E0411 for every joint that no frame can evaluate (and a plain error
/// for an empty range).
pub fn motion_problems(cx: &Context, problems: &[MotionProblem], range: &str) -> Vec<Diagnostic> {
    let file = &cx.header.file_name;
    // One error per cause: a joint that fails only because the joint it
    // aims at (or turns toward) fails on its own rule is left to that one.
    let fails_alone = |t: usize| {
        problems.iter().any(|p| {
            matches!(p, MotionProblem::NeverEvaluable { joint, part: Part::Rule } if *joint == t)
        })
    };
    problems
        .iter()
        .filter(|problem| {
            !matches!(problem, MotionProblem::NeverEvaluable {
                part: Part::Aim(Target::Joint(t)) | Part::Up(Target::Joint(t)),
                ..
            } if fails_alone(*t))
        })
        .map(|problem| match *problem {
            MotionProblem::NoFrames => Diagnostic::new(
                &codes::ANIMATE_RANGE_OUTSIDE,
                format!("the capture `{file}` has no frame in {range}"),
            )
            .with_primary(cx.header.marker_row_span, "no data row follows in that range")
            .with_help("animate a range that holds frames"),
            MotionProblem::NeverEvaluable { joint, part } => {
                let (what, span) = match part {
                    Part::Rule => ("its rule".to_string(), cx.rule_span(joint)),
                    Part::Aim(t) => (cx.describe(joint, t, true), cx.target_span(t)),
                    Part::Up(t) => (cx.describe(joint, t, false), cx.target_span(t)),
                };
                let mut d = Diagnostic::new(
                    &codes::JOINT_NEVER_EVALUABLE,
                    format!(
                        "joint `{}` cannot be evaluated in any frame of {range}",
                        cx.name(joint)
                    ),
                );
                if let Some(span) = cx.name_span(joint) {
                    d = d.with_primary(span, format!("{what} is missing in every frame"));
                }
                if let (Part::Aim(_) | Part::Up(_), Some(span)) = (part, span) {
                    d = d.with_secondary(span, "missing in every frame");
                }
                let target_joint = match part {
                    Part::Rule => Some(joint),
                    Part::Aim(Target::Joint(t)) | Part::Up(Target::Joint(t)) => Some(t),
                    _ => None,
                };
                if let Some(t) = target_joint {
                    d = cx.with_capture(d, t, &format!("missing in every frame of {range}"));
                }
                d.with_help("animate a range where its markers are present (`--animate A..B`), add an `else` fallback, or fill the capture's gaps")
            }
        })
        .collect()
}

/// W0410 (frames that fell back), W0411 (stretched bones).
pub fn motion_lints(
    cx: &Context,
    rest: &Rest,
    motion: &MotionSummary,
    range: &str,
) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let frames = motion.frames;
    for (joint, degenerate) in motion.degenerate.iter().enumerate() {
        let (Some(first), n) = (degenerate.first, degenerate.frames) else {
            continue;
        };
        let mut d = Diagnostic::new(
            &codes::DEGENERATE_ORIENT,
            format!(
                "joint `{}` falls back to swing only in {} of the {} of {range}",
                cx.name(joint),
                n,
                words::count(frames, "frame")
            ),
        );
        if let Some(span) = cx.name_span(joint) {
            d = d.with_primary(span, format!("swing only in {}", words::count(n, "frame")));
        }
        d = cx.with_capture(d, joint, &format!("first in frame {first}"));
        out.push(
            d.with_note("there its up point lies within 1 degree of its aim line (or its aim point on the joint), so its twist follows its parent's")
                .with_help("check the markers of the joint and its children in those frames, or `allow degenerate_orient`"),
        );
    }
    for (joint, stretch) in motion.stretch.iter().enumerate() {
        let (Some((frame, length)), Some(parent)) =
            (stretch.worst, cx.rig.parents.get(joint).copied().flatten())
        else {
            continue;
        };
        let rest_length = rest.offsets.get(joint).map_or(0.0, |o| o.length());
        let unit = cx.unit;
        let mut d = Diagnostic::new(
            &codes::BONE_STRETCH,
            format!(
                "the bone from `{}` to `{}` departs from its rest length by more than 20% in {} of {range}",
                cx.name(parent),
                cx.name(joint),
                words::count(stretch.frames, "frame")
            ),
        );
        if let Some(span) = cx.rule_span(joint) {
            d = d.with_primary(
                span,
                format!("{length:.2} {unit} from its parent in frame {frame}"),
            );
        }
        if let Some(span) = cx.name_span(parent) {
            d = d.with_secondary(span, "the parent");
        }
        d = cx.with_capture(d, joint, &format!("worst in frame {frame}"));
        out.push(
            d.with_note(format!(
                "its rest length is {rest_length:.2} {unit} ({}); the animated skeleton keeps it, so the joint is drawn away from its rule",
                cx.rest_pose
            ))
            .with_help("check the rule and its markers in that frame (a wrong or swapped marker, a wrong unit), or `allow bone_stretch`"),
        );
    }
    out
}

/// The time steps of the animated frames, counted as they are read: the
/// steps that differ from `1 / rate` by more than the written times allow,
/// and the first of them.
///
/// Times are written rounded (OpenSim writes milliseconds: steps of 0.016
/// and 0.017 s at 60 Hz), so a step may differ from `1 / rate` by less
/// than one unit of the last decimal written (each of its two times by
/// less than half of one) and still be regular; and by 1% of the step,
/// for times written as sums of floats. The decimals are those of the
/// most precise time seen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeSteps {
    step: f64,
    previous: Option<(i64, f64)>,
    /// The most decimals a time needed so far (at most [`MAX_DECIMALS`]).
    decimals: u32,
    count: u64,
    first: Option<(i64, i64, f64)>,
}

/// Times with more decimals than this are taken as exact: the 1% rule
/// alone judges them.
const MAX_DECIMALS: u32 = 9;

/// The decimals `time` is written with: the fewest that give it back
/// (to a thousandth of the last one, for the float noise of a parse).
fn decimals_of(time: f64) -> u32 {
    (0..MAX_DECIMALS)
        .find(|&d| {
            let scaled = time * 10f64.powi(d as i32);
            (scaled - scaled.round()).abs() < 1e-3
        })
        .unwrap_or(MAX_DECIMALS)
}

impl TimeSteps {
    pub fn new(rate: f64) -> TimeSteps {
        TimeSteps {
            step: 1.0 / rate,
            previous: None,
            decimals: 0,
            count: 0,
            first: None,
        }
    }

    /// The unit of the times' last decimal: a step of rounded times is
    /// less than this from its true value (0 for times taken as exact).
    fn rounding(&self) -> f64 {
        if self.decimals >= MAX_DECIMALS {
            0.0
        } else {
            10f64.powi(-(self.decimals as i32))
        }
    }

    /// Whether a step `dt` is off `1 / rate` by more than 1% and by as
    /// much as the rounding (a hair less: the float noise of the
    /// subtraction).
    fn irregular(&self, dt: f64) -> bool {
        let off = (dt - self.step).abs();
        off > 0.01 * self.step && off >= self.rounding() * (1.0 - 1e-6)
    }

    /// The next animated frame's Frame# and Time.
    pub fn add(&mut self, number: i64, time: f64) {
        self.decimals = self.decimals.max(decimals_of(time));
        if let Some((previous, before)) = self.previous {
            let dt = time - before;
            if self.irregular(dt) {
                self.count += 1;
                self.first.get_or_insert((previous, number, dt));
            }
        }
        self.previous = Some((number, time));
    }
}

/// W0412: a time step off `1 / rate` by more than 1% and the rounding of
/// the written times (for BVH, which holds one frame time).
pub fn irregular_rate(header: &TrcHeader, steps: &TimeSteps) -> Option<Diagnostic> {
    let step = 1.0 / header.data_rate;
    if !step.is_finite() || step <= 0.0 {
        return None;
    }
    let count = steps.count;
    let first = steps.first;
    let (a, b, dt) = first?;
    Some(
        Diagnostic::new(
            &codes::IRREGULAR_RATE,
            format!(
                "the capture `{}` has irregular time steps, but a BVH holds one frame time",
                header.file_name
            ),
        )
        .with_primary(
            header.data_rate_span,
            format!("the BVH's frame time is 1 / {} s", header.data_rate),
        )
        .with_note(format!(
            "the step from frame {a} to frame {b} is {} s, where 1 / {} is {} s ({} {} so)",
            words::seconds(dt),
            header.data_rate,
            words::seconds(step),
            words::count(count, "step"),
            words::is_are(count)
        ))
        .with_note(if steps.rounding() > 0.0 {
            format!(
                "the times are written to {} s, so the steps of a regular capture are less than {} s off {} s (and this one is more than 1% off)",
                words::seconds(steps.rounding()),
                words::seconds(steps.rounding()),
                words::seconds(step)
            )
        } else {
            "a step more than 1% off 1 / rate is irregular".to_string()
        })
        .with_help("resample the capture to a constant rate, correct its `DataRate`, or `allow irregular_rate`"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steps(rate: f64, times: &[f64]) -> TimeSteps {
        let mut steps = TimeSteps::new(rate);
        for (n, &t) in times.iter().enumerate() {
            steps.add(n as i64 + 1, t);
        }
        steps
    }

    #[test]
    fn times_rounded_to_the_millisecond_are_a_regular_rate() {
        // OpenSim's 60 Hz: 0, 0.017, 0.033, 0.050, ...
        let times: Vec<f64> = (0..120)
            .map(|n| (f64::from(n) / 60.0 * 1000.0).round() / 1000.0)
            .collect();
        let regular = steps(60.0, &times);
        assert_eq!(regular.count, 0, "{regular:?}");
        assert_eq!(regular.rounding(), 0.001);
        // A dropped frame is a step of 0.033 s: irregular.
        let mut dropped = times.clone();
        dropped.remove(50);
        assert_eq!(steps(60.0, &dropped).count, 1);
        // Exact floats are judged by the 1% rule alone.
        let exact: Vec<f64> = (0..10).map(|n| f64::from(n) / 60.0).collect();
        let judged = steps(60.0, &exact);
        assert_eq!((judged.count, judged.rounding()), (0, 0.0));
        // Two decimals at 100 Hz: a step of 0.02 s is a whole unit off.
        assert_eq!(steps(100.0, &[0.0, 0.01, 0.03]).count, 1);
    }
}
