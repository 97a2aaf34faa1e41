//! How the imported skeleton's chains stay animatable where the model's
//! geometry alone would not: a segment without markers at the end of a
//! chain is placed beyond its parent (never on it), and a joint whose
//! first child the model puts on the joint itself, or whose second child
//! lies on the line to the first, gets an `orient` that gives both of its
//! axes a direction.

use glam::DVec3;

use super::{comment, frames, geometry, lerp, name, Builder};
use crate::resolve::suggest;
use crate::source::Span;
use crate::syntax::ast;

/// A second child within this angle of the first child's line gives the
/// joint no up direction (skelc's own tolerance, with a margin).
const OFF_LINE: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// Two centres of a model closer than this (mm) are one point.
const COINCIDENT_MM: f64 = 1e-3;

impl Builder<'_> {
    /// The rule of a segment `i` without markers at the end of a chain,
    /// beyond its parent `p` so that the bone has a length, and the words
    /// saying where: along the parent's bone (`lerp` from the grandparent
    /// through the parent) by the model's own offset where the model gives
    /// both bones' lengths, else by half the parent's bone; for a parent
    /// that is a root, the model's offset in the world's axes (else 100 mm
    /// up).
    pub(super) fn beyond(&self, i: usize, p: usize, span: Span) -> (ast::Expr, String) {
        let segments = &self.model.segments;
        let joint = |s: usize| segments[s].joint.as_ref();
        // The segment's centre from its parent's, in the parent's frame.
        let bone = joint(i)
            .and_then(|j| j.in_parent)
            .zip(joint(p).and_then(|j| j.in_child))
            .map(|(end, start)| end - start);
        let Some(g) = segments[p].parent else {
            let (offset, why) = match bone.filter(|b| b.length() > 0.0) {
                Some(bone) => (
                    bone,
                    "offset from its parent as in the model, in the world's axes",
                ),
                None => {
                    let mut up = DVec3::ZERO;
                    up[self.model.up.unwrap_or(ast::Axis::Y).index()] = 100.0;
                    (up, "100 mm above its parent (the model gives no offset)")
                }
            };
            return (
                offset_rule(&self.joint_names[p], offset, span),
                why.to_string(),
            );
        };
        let parent_bone = joint(p)
            .and_then(|j| j.in_parent)
            .zip(joint(g).and_then(|j| j.in_child))
            .map(|(end, start)| (end - start).length());
        self.extrapolates.set(true);
        let (t, why) = match (bone.map(DVec3::length), parent_bone) {
            (Some(length), Some(parent)) if length > 0.0 && parent > 0.0 => (
                1.0 + length / parent,
                format!(
                    "beyond `{}` along its bone from `{}`, by the model's {} mm",
                    segments[p].name,
                    segments[g].name,
                    geometry::millimetres((length * 10.0).round() / 10.0)
                ),
            ),
            _ => (
                1.5,
                format!(
                    "beyond `{}` along its bone from `{}`, by half that bone (the model gives no offset)",
                    segments[p].name, segments[g].name
                ),
            ),
        };
        let t = (t * 1e4).round() / 1e4;
        (
            lerp(&self.joint_names[g], &self.joint_names[p], t, span),
            why,
        )
    }

    /// Whether the model puts segment `k`'s joint on its parent's (a bone
    /// of no length, such as Plug-in Gait's clavicles at the thorax).
    pub(super) fn on_parent(&self, k: usize) -> bool {
        let segments = &self.model.segments;
        let centre = |s: usize| segments[s].joint.as_ref();
        let Some(p) = segments[k].parent else {
            return false;
        };
        match (
            centre(k).and_then(|j| j.in_parent),
            centre(p).and_then(|j| j.in_child),
        ) {
            (Some(child), Some(parent)) => child.distance(parent) < COINCIDENT_MM,
            _ => false,
        }
    }

    /// Where segment `k`'s joint is in its parent's frame, relative to the
    /// parent's own centre, when the model says (for a joint that
    /// translates, at the model's default pose).
    fn offset_in_parent(&self, k: usize) -> Option<DVec3> {
        let segments = &self.model.segments;
        let p = segments[k].parent?;
        let joint = segments[k].joint.as_ref()?;
        let child = joint.in_parent.or(joint.in_parent_default)?;
        let parent = segments[p].joint.as_ref()?.in_child?;
        Some(child - parent)
    }

    /// `orient aim = .., up = ..` where the defaults (the first and the
    /// second child) would leave an axis without direction in the model's
    /// pose: the first child on the joint itself (aimed past it, at the
    /// nearest joints below that are not on their parents), or the second
    /// child on the line of the first (up toward another child, else
    /// toward a marker of the segment off that line).
    pub(super) fn aim_past(&self, i: usize, kids: &[usize], span: Span) -> Option<ast::Orient> {
        let first = *kids.first()?;
        let point = |text: &str| ast::Expr {
            kind: ast::ExprKind::Name(name(text, span)),
            span,
        };
        if self.on_parent(first) {
            let mut past = Vec::new();
            let mut queue: std::collections::VecDeque<usize> = kids.iter().copied().collect();
            while let Some(k) = queue.pop_front() {
                if past.len() == 2 {
                    break;
                }
                if self.on_parent(k) {
                    queue.extend(self.kids[k].iter().copied());
                } else {
                    past.push(k);
                }
            }
            let on: Vec<&str> = kids
                .iter()
                .filter(|&&k| self.on_parent(k))
                .map(|&k| self.model.segments[k].name.as_str())
                .collect();
            return Some(ast::Orient {
                comments: vec![comment(
                    format!(
                        "the model puts {} on this joint: aimed past {}",
                        suggest::list(&on),
                        if on.len() == 1 { "it" } else { "them" }
                    ),
                    span,
                )],
                joint: None,
                aim: Some(point(&self.joint_names[*past.first()?])),
                up: past.get(1).map(|&k| point(&self.joint_names[k])),
                span,
            });
        }
        // The second child on the line of the first: up toward a point off it.
        let aim = self.offset_in_parent(first)?;
        let off_line = |v: DVec3| {
            v.length() > COINCIDENT_MM
                && aim.cross(v).length() > OFF_LINE.sin() * aim.length() * v.length()
        };
        let second = *kids.get(1)?;
        if self.offset_in_parent(second).is_none_or(off_line) {
            return None;
        }
        let centre = self.model.segments[i].joint.as_ref()?.in_child?;
        let up = kids[2..]
            .iter()
            .find(|&&k| self.offset_in_parent(k).is_some_and(off_line))
            .map(|&k| self.joint_names[k].clone())
            .or_else(|| {
                self.model
                    .markers
                    .iter()
                    .filter(|m| self.on_segment[i].contains(&m.name.as_str()))
                    .find(|m| m.position.is_some_and(|p| off_line(p - centre)))
                    .map(|m| m.name.clone())
            })?;
        Some(ast::Orient {
            comments: vec![comment(
                format!(
                    "`{}` is on the line to `{}` in the model: up toward `{up}` instead",
                    self.model.segments[second].name, self.model.segments[first].name
                ),
                span,
            )],
            joint: None,
            aim: None,
            up: Some(point(&up)),
            span,
        })
    }
}

/// `offset(P, x = .., y = .., z = ..)`: joint `base` moved by `by` (mm,
/// the components that are not 0).
fn offset_rule(base: &str, by: DVec3, span: Span) -> ast::Expr {
    let mut args = vec![ast::Arg {
        name: None,
        value: ast::Expr {
            kind: ast::ExprKind::Name(name(base, span)),
            span,
        },
        span,
    }];
    for (axis, value) in ["x", "y", "z"].into_iter().zip(by.to_array()) {
        if geometry::millimetres(value) == "0" {
            continue;
        }
        args.push(ast::Arg {
            name: Some(name(axis, span)),
            value: frames::length(value, span),
            span,
        });
    }
    ast::Expr {
        kind: ast::ExprKind::Call {
            function: name("offset", span),
            args,
        },
        span,
    }
}
