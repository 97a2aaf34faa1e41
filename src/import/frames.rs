//! The `.skel` text of the joints the markers determine
//! ([`centres::placements`]): a `let` frame of three markers for each
//! segment that frames a centre, and the joint as `local(frame, x = .., y
//! = .., z = ..)` in millimetres, with the words that say where the
//! numbers come from.

use std::collections::HashSet;

use super::centres::{Placement, Side};
use super::geometry::millimetres;
use super::{comment, name, Model};
use crate::source::Span;
use crate::syntax::ast;

/// `let NAME = frame(origin = A, x = B - A, y = C - A)`: the frame of
/// three markers of `segment`.
pub fn frame_let(frame: &str, markers: [&str; 3], segment: &str, span: Span) -> ast::Statement {
    let [a, b, c] = markers;
    let minus = |to: &str| binary(ast::BinaryOp::Sub, named(to, span), named(a, span), span);
    let value = call(
        "frame",
        vec![
            (Some("origin"), named(a, span)),
            (Some("x"), minus(b)),
            (Some("y"), minus(c)),
        ],
        span,
    );
    ast::Statement::Let(ast::Let {
        comments: vec![comment(
            format!(
                "the frame of three markers of `{segment}` (those that span the widest triangle)"
            ),
            span,
        )],
        docs: Vec::new(),
        name: name(frame, span),
        value,
        span,
    })
}

/// `local(FRAME, x = .., y = .., z = ..)` in millimetres (every component,
/// so that the rule reads the same for every joint), each plus its
/// multiples of the placement's parameters (`12.5mm - 0.5 * FemurLength`).
pub fn local_rule(frame: &str, placement: &Placement, span: Span) -> ast::Expr {
    let mut args = vec![(None, named(frame, span))];
    for (j, axis) in ["x", "y", "z"].into_iter().enumerate() {
        let mut value = length(placement.local[j], span);
        for (parameter, per) in &placement.per_parameter {
            let factor = per[j];
            let text = millimetres(factor.abs());
            if text == "0" {
                continue;
            }
            let term = if text == "1" {
                named(parameter, span)
            } else {
                binary(
                    ast::BinaryOp::Mul,
                    number(&text, span),
                    named(parameter, span),
                    span,
                )
            };
            let op = if factor < 0.0 {
                ast::BinaryOp::Sub
            } else {
                ast::BinaryOp::Add
            };
            value = binary(op, value, term, span);
        }
        args.push((Some(axis), value));
    }
    call("local", args, span)
}

/// `param NAME: Length` for a parameter the model file names without a
/// value.
pub fn parameter(parameter: &str, span: Span) -> ast::Statement {
    ast::Statement::Param(ast::Param {
        comments: vec![comment(
            format!("`{parameter}` has no value in the model file: give it (`--param {parameter}=...mm`, `--params FILE`)"),
            span,
        )],
        docs: Vec::new(),
        name: name(parameter, span),
        ty: ast::ParamType::Length,
        ty_span: span,
        default: None,
        span,
    })
}

/// What the comment above a framed joint says: the model's joint and why
/// its centre is fixed in the segment whose markers frame it.
pub fn placed_comment(model: &Model, segment: usize, placement: &Placement) -> String {
    let joint = model.segments[segment].joint.as_ref();
    let joint_name = joint_words(model, segment);
    let framing = &model.segments[placement.segment].name;
    let own = &model.segments[segment].name;
    match placement.side {
        Side::Child => {
            let moves = match (
                joint.and_then(|j| j.moves.as_ref()),
                model.segments[segment].parent,
            ) {
                (Some(moves), Some(p)) => {
                    format!("; it moves in `{}` ({moves})", model.segments[p].name)
                }
                _ => String::new(),
            };
            format!(
                "{joint_name}: the origin of its child frame, fixed in `{own}`, from the model's numbers{moves}"
            )
        }
        Side::Parent => {
            let unknown: Vec<String> = placement
                .per_parameter
                .iter()
                .map(|(p, _)| format!("`{p}`"))
                .collect();
            let unknown = match unknown.len() {
                0 => String::new(),
                _ => format!(
                    "; with the parameter {} the file gives no value",
                    unknown.join(" and ")
                ),
            };
            format!(
                "{joint_name}: it only turns, so its centre is fixed in `{framing}` too, from the model's numbers (`{own}` has fewer than three markers){unknown}"
            )
        }
    }
}

/// Why segment `i`'s joint is not framed by markers, for the `// TODO` of
/// its fallback: `framing` counts the usable markers of each segment.
pub fn unframed_reason(model: &Model, i: usize, framing: &[usize]) -> Option<String> {
    let segment = &model.segments[i];
    let joint = segment.joint.as_ref()?;
    let few = |s: usize| match framing[s] {
        0 => format!("`{}` has no markers", model.segments[s].name),
        n => format!(
            "`{}` has {} that cannot frame it",
            model.segments[s].name,
            crate::diagnostics::words::count(n, "marker")
        ),
    };
    let mut why = vec![few(i)];
    match (segment.parent, &joint.moves) {
        (Some(_), Some(moves)) => why.push(format!("its centre moves in its parent ({moves})")),
        (Some(p), None) => why.push(few(p)),
        (None, _) => {}
    }
    Some(format!(
        "{} is not placed by its markers: {}",
        joint_words(model, i),
        why.join(", and ")
    ))
}

/// The model's joint of segment `i` in words: "`hip_r` of the model", or
/// "the model's joint of `LeftUpLeg`" for a joint without a name.
fn joint_words(model: &Model, i: usize) -> String {
    match model.segments[i].joint.as_ref().map(|j| j.name.as_str()) {
        Some(name) if !name.is_empty() => format!("`{name}` of the model"),
        _ => format!("the model's joint of `{}`", model.segments[i].name),
    }
}

/// Every name an expression uses (markers, joints, frames).
pub fn names_in<'e>(expr: &'e ast::Expr, out: &mut HashSet<&'e str>) {
    if let ast::ExprKind::Name(n) = &expr.kind {
        out.insert(n.text.as_str());
    }
    for child in expr.children() {
        names_in(child, out);
    }
}

fn binary(op: ast::BinaryOp, left: ast::Expr, right: ast::Expr, span: Span) -> ast::Expr {
    ast::Expr {
        kind: ast::ExprKind::Binary {
            op,
            op_span: span,
            left: Box::new(left),
            right: Box::new(right),
        },
        span,
    }
}

fn number(text: &str, span: Span) -> ast::Expr {
    ast::Expr {
        kind: ast::ExprKind::Number {
            value: text.parse().unwrap_or_default(),
            text: text.to_string(),
        },
        span,
    }
}

fn named(text: &str, span: Span) -> ast::Expr {
    ast::Expr {
        kind: ast::ExprKind::Name(name(text, span)),
        span,
    }
}

/// A length in millimetres (`12.5mm`), written by [`millimetres`].
pub(super) fn length(value: f64, span: Span) -> ast::Expr {
    let text = millimetres(value);
    ast::Expr {
        kind: ast::ExprKind::Length {
            value: text.parse().unwrap_or(value),
            text,
            unit: ast::Unit::Mm,
        },
        span,
    }
}

fn call(function: &str, args: Vec<(Option<&str>, ast::Expr)>, span: Span) -> ast::Expr {
    ast::Expr {
        kind: ast::ExprKind::Call {
            function: name(function, span),
            args: args
                .into_iter()
                .map(|(n, value)| ast::Arg {
                    name: n.map(|n| name(n, span)),
                    value,
                    span,
                })
                .collect(),
        },
        span,
    }
}
