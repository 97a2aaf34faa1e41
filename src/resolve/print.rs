//! Rules written back in `.skel` syntax, for `skelc tree` and messages.

use super::ir::{
    Arith, Frame, Height, Length, Number, NumberFunction, Point, Skeleton, Value, Vector,
};

/// The rule of a joint in `.skel` syntax. Lengths are written in
/// millimetres (the IR keeps no unit), `.up` as written.
pub fn rule(skeleton: &Skeleton, point: &Point) -> String {
    let mut out = String::new();
    write_alternatives(skeleton, point, &mut out);
    out
}

/// `A else B else C` without parentheses, as a whole rule is written;
/// inside another form an `else` is parenthesised ([`write_point`]), so
/// that `x = O - (SACR else avg(LPSI, RPSI))` keeps its meaning.
fn write_alternatives(skeleton: &Skeleton, point: &Point, out: &mut String) {
    match point {
        Point::Else {
            first, fallback, ..
        } => {
            write_point(skeleton, first, out);
            out.push_str(" else ");
            write_alternatives(skeleton, fallback, out);
        }
        _ => write_point(skeleton, point, out),
    }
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
            out.push_str(", ");
            write_number(skeleton, t, out);
            out.push(')');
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
        Point::Else { .. } => {
            out.push('(');
            write_alternatives(skeleton, point, out);
            out.push(')');
        }
        Point::Let { id, .. } => write_let(skeleton, id.index(), out),
        Point::Translate { op, point, by, .. } => {
            out.push('(');
            write_point(skeleton, point, out);
            out.push_str(if *op == Arith::Sub { " - " } else { " + " });
            write_vector(skeleton, by, out);
            out.push(')');
        }
        Point::Origin { frame, .. } => {
            write_frame(skeleton, frame, out);
            out.push_str(".origin");
        }
        Point::Local { frame, by, .. } => {
            out.push_str("local(");
            write_frame(skeleton, frame, out);
            for (axis, length) in ["x", "y", "z"].iter().zip(by) {
                if let Some(length) = length {
                    out.push_str(&format!(", {axis} = "));
                    write_length(skeleton, length, out);
                }
            }
            out.push(')');
        }
        Point::Chord {
            marker,
            toward,
            plane,
            depth,
            ..
        } => {
            out.push_str("chord(");
            write_point(skeleton, marker, out);
            out.push_str(", toward = ");
            write_point(skeleton, toward, out);
            out.push_str(", plane = ");
            write_point(skeleton, plane, out);
            out.push_str(", depth = ");
            write_length(skeleton, depth, out);
            out.push(')');
        }
    }
}

/// A value of any type in `.skel` syntax (a `let`'s value, a default).
pub fn value(skeleton: &Skeleton, value: &Value) -> String {
    let mut out = String::new();
    match value {
        Value::Number(n) => write_number(skeleton, n, &mut out),
        Value::Length(l) => write_length(skeleton, l, &mut out),
        Value::Point(p) => write_alternatives(skeleton, p, &mut out),
        Value::Vector(v) | Value::Direction(v) => write_vector(skeleton, v, &mut out),
        Value::Frame(f) => write_frame(skeleton, f, &mut out),
    }
    out
}

fn write_let(skeleton: &Skeleton, index: usize, out: &mut String) {
    out.push_str(skeleton.lets.get(index).map_or("?", |l| l.name.as_str()));
}

fn write_param(skeleton: &Skeleton, index: usize, out: &mut String) {
    out.push_str(skeleton.params.get(index).map_or("?", |p| p.name.as_str()));
}

fn symbol(op: Arith) -> &'static str {
    match op {
        Arith::Add => " + ",
        Arith::Sub => " - ",
        Arith::Mul => " * ",
        Arith::Div => " / ",
    }
}

/// `(A op B)`: every operation in parentheses, so that the text reads
/// back as the same tree whatever the precedence.
fn write_binary(
    out: &mut String,
    op: Arith,
    a: impl FnOnce(&mut String),
    b: impl FnOnce(&mut String),
) {
    out.push('(');
    a(out);
    out.push_str(symbol(op));
    b(out);
    out.push(')');
}

fn write_number(skeleton: &Skeleton, number: &Number, out: &mut String) {
    match number {
        Number::Literal { value, .. } => out.push_str(&format!("{value}")),
        Number::Param { param, .. } => write_param(skeleton, param.index(), out),
        Number::Let { id, .. } => write_let(skeleton, id.index(), out),
        Number::Negate { operand, .. } => {
            out.push_str("-(");
            write_number(skeleton, operand, out);
            out.push(')');
        }
        Number::Binary { op, a, b, .. } => write_binary(
            out,
            *op,
            |out| write_number(skeleton, a, out),
            |out| write_number(skeleton, b, out),
        ),
        Number::Ratio { a, b, .. } => write_binary(
            out,
            Arith::Div,
            |out| write_length(skeleton, a, out),
            |out| write_length(skeleton, b, out),
        ),
        Number::Function { function, arg, .. } => {
            out.push_str(match function {
                NumberFunction::Sin => "sin(",
                NumberFunction::Cos => "cos(",
                NumberFunction::Sqrt => "sqrt(",
            });
            write_number(skeleton, arg, out);
            out.push(')');
        }
        Number::Else {
            first, fallback, ..
        } => {
            out.push('(');
            write_number(skeleton, first, out);
            out.push_str(" else ");
            write_number(skeleton, fallback, out);
            out.push(')');
        }
    }
}

fn write_vector(skeleton: &Skeleton, vector: &Vector, out: &mut String) {
    match vector {
        Vector::Let { id, .. } => write_let(skeleton, id.index(), out),
        Vector::Difference { a, b, .. } => {
            out.push('(');
            write_point(skeleton, a, out);
            out.push_str(" - ");
            write_point(skeleton, b, out);
            out.push(')');
        }
        Vector::Negate { operand, .. } => {
            out.push_str("-(");
            write_vector(skeleton, operand, out);
            out.push(')');
        }
        Vector::Sum { op, a, b, .. } => write_binary(
            out,
            *op,
            |out| write_vector(skeleton, a, out),
            |out| write_vector(skeleton, b, out),
        ),
        Vector::Scale { op, vector, by, .. } => write_binary(
            out,
            *op,
            |out| write_vector(skeleton, vector, out),
            |out| write_number(skeleton, by, out),
        ),
        Vector::Along {
            direction, length, ..
        } => write_binary(
            out,
            Arith::Mul,
            |out| write_vector(skeleton, direction, out),
            |out| write_length(skeleton, length, out),
        ),
        Vector::Cross { a, b, .. } => {
            out.push_str("cross(");
            write_vector(skeleton, a, out);
            out.push_str(", ");
            write_vector(skeleton, b, out);
            out.push(')');
        }
        Vector::Axis { frame, axis, .. } => {
            write_frame(skeleton, frame, out);
            out.push('.');
            out.push_str(axis.letter());
        }
        Vector::Else {
            first, fallback, ..
        } => {
            out.push('(');
            write_vector(skeleton, first, out);
            out.push_str(" else ");
            write_vector(skeleton, fallback, out);
            out.push(')');
        }
    }
}

fn write_frame(skeleton: &Skeleton, frame: &Frame, out: &mut String) {
    match frame {
        Frame::Let { id, .. } => write_let(skeleton, id.index(), out),
        Frame::Build {
            origin,
            first,
            second,
            ..
        } => {
            out.push_str("frame(origin = ");
            write_point(skeleton, origin, out);
            for (axis, vector) in [first, second] {
                out.push_str(&format!(", {} = ", axis.letter()));
                write_vector(skeleton, vector, out);
            }
            out.push(')');
        }
        Frame::Else {
            first, fallback, ..
        } => {
            out.push('(');
            write_frame(skeleton, first, out);
            out.push_str(" else ");
            write_frame(skeleton, fallback, out);
            out.push(')');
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
        Length::Param { param, .. } => write_param(skeleton, param.index(), out),
        Length::Let { id, .. } => write_let(skeleton, id.index(), out),
        Length::Negate { operand, .. } => {
            out.push_str("-(");
            write_length(skeleton, operand, out);
            out.push(')');
        }
        Length::Sum { op, a, b, .. } => write_binary(
            out,
            *op,
            |out| write_length(skeleton, a, out),
            |out| write_length(skeleton, b, out),
        ),
        Length::Scale { op, length, by, .. } => write_binary(
            out,
            *op,
            |out| write_length(skeleton, length, out),
            |out| write_number(skeleton, by, out),
        ),
        Length::Dist { a, b, .. } => {
            out.push_str("dist(");
            write_point(skeleton, a, out);
            out.push_str(", ");
            write_point(skeleton, b, out);
            out.push(')');
        }
        Length::Else {
            first, fallback, ..
        } => {
            out.push('(');
            write_length(skeleton, first, out);
            out.push_str(" else ");
            write_length(skeleton, fallback, out);
            out.push(')');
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
