//! Rules written back in `.skel` syntax, for `skelc tree` and messages.

use super::ir::{Height, Length, Point, Skeleton};

/// The rule of a joint in `.skel` syntax. Lengths are written in
/// millimetres (the IR keeps no unit), `.up` as written.
pub fn rule(skeleton: &Skeleton, point: &Point) -> String {
    let mut out = String::new();
    write_point(skeleton, point, &mut out);
    out
}

fn write_point(skeleton: &Skeleton, point: &Point, out: &mut String) {
    match point {
        Point::Marker { name, .. } => write_name(name, out),
        Point::Joint { joint, .. } => {
            let name = skeleton
                .joints
                .get(joint.index())
                .map_or("?", |j| j.name.as_str());
            out.push_str(name);
        }
        Point::Avg { points, .. } => {
            out.push_str("avg(");
            for (i, p) in points.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write_point(skeleton, p, out);
            }
            out.push(')');
        }
        Point::Collinear { a, b, at, .. } => {
            out.push_str("collinear(");
            write_point(skeleton, a, out);
            out.push_str(", ");
            write_point(skeleton, b, out);
            out.push_str(", at = ");
            match at {
                Height::Point(p) => write_point(skeleton, p, out),
                Height::Length(l) => write_length(skeleton, l, out),
            }
            out.push(')');
        }
        Point::Lerp { a, b, t, .. } => {
            out.push_str("lerp(");
            write_point(skeleton, a, out);
            out.push_str(", ");
            write_point(skeleton, b, out);
            out.push_str(&format!(", {t})"));
        }
        Point::Offset { point, by, .. } => {
            out.push_str("offset(");
            write_point(skeleton, point, out);
            for (axis, length) in ["x", "y", "z"].iter().zip(by) {
                if let Some(length) = length {
                    out.push_str(&format!(", {axis} = "));
                    write_length(skeleton, length, out);
                }
            }
            out.push(')');
        }
        Point::Build { coordinates, .. } => {
            out.push_str("point(");
            for (i, (axis, length)) in ["x", "y", "z"].iter().zip(coordinates).enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                out.push_str(&format!("{axis} = "));
                write_length(skeleton, length, out);
            }
            out.push(')');
        }
        Point::Else {
            first, fallback, ..
        } => {
            write_point(skeleton, first, out);
            out.push_str(" else ");
            write_point(skeleton, fallback, out);
        }
    }
}

fn write_length(skeleton: &Skeleton, length: &Length, out: &mut String) {
    match length {
        Length::Literal { millimetres, .. } => out.push_str(&format!("{millimetres}mm")),
        Length::Component { point, .. } | Length::Up { point, .. } => {
            let axis = match length {
                Length::Component { axis, .. } => axis.letter(),
                _ => "up",
            };
            let needs_parens = !matches!(**point, Point::Marker { .. } | Point::Joint { .. });
            if needs_parens {
                out.push('(');
            }
            write_point(skeleton, point, out);
            if needs_parens {
                out.push(')');
            }
            out.push('.');
            out.push_str(axis);
        }
    }
}

/// A marker name: bare when it is an identifier, else a quoted string.
fn write_name(name: &str, out: &mut String) {
    let mut chars = name.chars();
    let identifier = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if identifier {
        out.push_str(name);
    } else {
        out.push('"');
        for c in name.chars() {
            if c == '"' || c == '\\' {
                out.push('\\');
            }
            out.push(c);
        }
        out.push('"');
    }
}
