//! Rules printed back in `.skel` syntax from the IR, for the comment on
//! each joint in the MEL and for `skelc tree`. Lengths are printed in
//! millimetres, `.up` as the axis it resolved to, and joints by name, so
//! a skeleton imported from XML prints the same as its `.skel` form.

use crate::resolve::ir::{Height, Length, Point, Skeleton};

const KEYWORDS: &[&str] = &[
    "use",
    "skeleton",
    "markerset",
    "joint",
    "extends",
    "remove",
    "remap",
    "under",
    "up",
    "allow",
    "else",
];

/// The rule `point` of a joint of `skeleton` in `.skel` syntax.
pub fn rule_text(point: &Point, skeleton: &Skeleton) -> String {
    let mut out = String::new();
    write_point(point, skeleton, &mut out);
    out
}

fn write_point(point: &Point, skeleton: &Skeleton, out: &mut String) {
    match point {
        Point::Marker { name, .. } => write_name(name, out),
        Point::Joint { joint, .. } => match skeleton.joints.get(joint.index()) {
            Some(j) => out.push_str(&j.name),
            None => out.push_str("?"),
        },
        Point::Avg { points, .. } => {
            out.push_str("avg(");
            for (i, p) in points.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write_point(p, skeleton, out);
            }
            out.push(')');
        }
        Point::Collinear { a, b, at, .. } => {
            out.push_str("collinear(");
            write_point(a, skeleton, out);
            out.push_str(", ");
            write_point(b, skeleton, out);
            out.push_str(", at = ");
            match at {
                Height::Point(p) => write_point(p, skeleton, out),
                Height::Length(l) => write_length(l, skeleton, out),
            }
            out.push(')');
        }
        Point::Lerp { a, b, t, .. } => {
            out.push_str("lerp(");
            write_point(a, skeleton, out);
            out.push_str(", ");
            write_point(b, skeleton, out);
            out.push_str(&format!(", {})", number(*t)));
        }
        Point::Offset { point, by, .. } => {
            out.push_str("offset(");
            write_point(point, skeleton, out);
            for (axis, l) in ["x", "y", "z"].iter().zip(by) {
                if let Some(l) = l {
                    out.push_str(&format!(", {axis} = "));
                    write_length(l, skeleton, out);
                }
            }
            out.push(')');
        }
        Point::Build { coordinates, .. } => {
            out.push_str("point(");
            for (i, (axis, l)) in ["x", "y", "z"].iter().zip(coordinates).enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                out.push_str(&format!("{axis} = "));
                write_length(l, skeleton, out);
            }
            out.push(')');
        }
        Point::Else {
            first, fallback, ..
        } => {
            write_point(first, skeleton, out);
            out.push_str(" else ");
            write_point(fallback, skeleton, out);
        }
    }
}

fn write_length(length: &Length, skeleton: &Skeleton, out: &mut String) {
    match length {
        Length::Literal { millimetres, .. } => out.push_str(&format!("{}mm", number(*millimetres))),
        Length::Component { point, axis, .. } => {
            write_point(point, skeleton, out);
            out.push('.');
            out.push_str(axis.letter());
        }
    }
}

/// A marker name as an identifier when it is one, else as a string.
fn write_name(name: &str, out: &mut String) {
    let mut chars = name.chars();
    let identifier = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !KEYWORDS.contains(&name);
    if identifier {
        out.push_str(name);
        return;
    }
    out.push('"');
    for c in name.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c => out.push(c),
        }
    }
    out.push('"');
}

/// The shortest text that reads back as the same number (`0.15`, `-20`).
fn number(value: f64) -> String {
    if value == 0.0 {
        "0".to_string()
    } else {
        format!("{value}")
    }
}
