//! Subject parameter files: the measurements a gait lab keeps for a
//! subject (leg length, knee width, ...), read for `--params FILE` and the
//! project file's `params = "FILE"`.
//!
//! Two formats, recognised by content: a Vicon subject file (`.vsk`, XML:
//! every `Parameters/StaticParameter` and `Parameters/Parameter` element's
//! `NAME` and `VALUE`; `QUANTITY="length"` values are millimetres,
//! `"angle"` radians, which is how skelc takes them) and a Vicon Nexus `.mp`
//! file (one `$NAME = VALUE` a line, millimetres and radians). The reader
//! is pure, a function of the text; every entry keeps its spans, so that a
//! problem with a value the skeleton uses is labelled in the file. Which
//! entries matter is the skeleton's business: [`Entry::number`] is called
//! only for the parameters it declares.

use crate::diagnostics::{codes, Diagnostic};
use crate::source::{FileId, Span};
use crate::syntax::ast;

/// The largest magnitude a parameter may have: 1 km in millimetres, far
/// beyond any subject measurement, small enough that no sum or product of
/// a few of them overflows.
pub const MAX_MAGNITUDE: f64 = 1.0e6;

/// One value a parameter file gives.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    pub name: String,
    pub name_span: Span,
    /// The value as written (trimmed); `None` when the file gives none (a
    /// `StaticParameter` without `VALUE`).
    pub text: Option<String>,
    /// The value's text, else the entry's element or line.
    pub value_span: Span,
}

impl Entry {
    /// The value as a number (millimetres or radians, as the file gives
    /// it); a diagnostic labelled in the file when it is not a number, or
    /// not a finite one within [`MAX_MAGNITUDE`].
    pub fn number(&self) -> Result<f64, Diagnostic> {
        let Some(text) = &self.text else {
            return Err(Diagnostic::new(
                &codes::PARAM_NOT_A_NUMBER,
                format!("the parameter `{}` has no value in this file", self.name),
            )
            .with_primary(self.value_span, "no `VALUE`")
            .with_help(format!(
                "give it its measurement, e.g. `VALUE=\"100\"`, or remove `{}` from the file",
                self.name
            )));
        };
        match number(text) {
            Ok(value) => Ok(value),
            Err(NumberProblem::NotANumber) => Err(Diagnostic::new(
                &codes::PARAM_NOT_A_NUMBER,
                format!(
                    "the value of `{}` is not a number: `{}`",
                    self.name,
                    text.escape_debug()
                ),
            )
            .with_primary(self.value_span, "not a number")
            .with_help("write the measurement as a plain number, in millimetres or radians")),
            Err(NumberProblem::OutOfRange) => {
                Err(out_of_range(&self.name, text).with_primary(self.value_span, "out of range"))
            }
        }
    }
}

/// Why a value's text is not an acceptable parameter value (a plain
/// error: the caller knows where it is written).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NumberProblem {
    NotANumber,
    /// Not finite, or larger than [`MAX_MAGNITUDE`].
    OutOfRange,
}

/// A parameter value's text as a number: a decimal number, finite and
/// within [`MAX_MAGNITUDE`] (Rust's `inf` and `NaN` spellings are numbers,
/// but out of range).
pub fn number(text: &str) -> Result<f64, NumberProblem> {
    let value: f64 = text.trim().parse().map_err(|_| NumberProblem::NotANumber)?;
    if value.is_finite() && value.abs() <= MAX_MAGNITUDE {
        Ok(value)
    } else {
        Err(NumberProblem::OutOfRange)
    }
}

/// E0718 without its label: the caller labels the value where it is
/// written (a file, the project file), or gives none (the command line).
pub fn out_of_range(name: &str, text: &str) -> Diagnostic {
    Diagnostic::new(
        &codes::PARAM_OUT_OF_RANGE,
        format!(
            "the value of `{name}` is out of range: `{}`",
            text.escape_debug()
        ),
    )
    .with_note(format!(
        "a parameter is a finite number of at most {MAX_MAGNITUDE:e} (millimetres for a Length)"
    ))
    .with_help("check the measurement: it is far beyond any subject's")
}

/// Reads a parameter file: a Vicon `.vsk` when the text is XML, else a
/// Nexus `.mp`. The entries in file order, with the file's problems (a
/// file with errors still gives the entries it could read).
pub fn read(file: FileId, text: &str) -> (Vec<Entry>, Vec<Diagnostic>) {
    let body = text.strip_prefix('\u{feff}').unwrap_or(text);
    if body.trim_start().starts_with('<') {
        read_vsk(file, text)
    } else {
        read_mp(file, text)
    }
}

/// A Vicon subject file's `StaticParameter` and `Parameter` elements.
fn read_vsk(file: FileId, text: &str) -> (Vec<Entry>, Vec<Diagnostic>) {
    let document = match crate::xml::document(file, text) {
        Ok(document) => document,
        Err(diagnostic) => return (Vec::new(), vec![diagnostic]),
    };
    let root = document.root_element();
    let mut diagnostics = Vec::new();
    if root.tag_name().name() != "KinematicModel" {
        diagnostics.push(
            Diagnostic::new(
                &codes::PARAMS_FILE_MALFORMED,
                format!(
                    "the root element `{}` is not a Vicon subject",
                    root.tag_name().name()
                ),
            )
            .with_primary(super::element_span(file, root), "root element")
            .with_help(
                "pass a Vicon subject file (`.vsk`, root element `KinematicModel`) or a Nexus `.mp` file",
            ),
        );
        return (Vec::new(), diagnostics);
    }
    let mut entries = Vec::new();
    let elements = super::children(root, "Parameters")
        .flat_map(|p| p.children().filter(roxmltree::Node::is_element))
        .filter(|e| matches!(e.tag_name().name(), "StaticParameter" | "Parameter"));
    for element in elements {
        let Some(name) = element
            .attribute("NAME")
            .map(str::trim)
            .filter(|n| !n.is_empty())
        else {
            diagnostics.push(super::nameless(file, element, "parameter", "NAME"));
            continue;
        };
        entries.push(Entry {
            name: name.to_string(),
            name_span: super::attribute_span(file, element, "NAME"),
            text: element.attribute("VALUE").map(|v| v.trim().to_string()),
            value_span: super::attribute_span(file, element, "VALUE"),
        });
    }
    (entries, diagnostics)
}

/// A Nexus `.mp` file: `$NAME = VALUE` lines. Blank lines and BodyLanguage
/// comments on a line of their own (`{* ... *}`) are skipped.
fn read_mp(file: FileId, text: &str) -> (Vec<Entry>, Vec<Diagnostic>) {
    let mut entries = Vec::new();
    let mut diagnostics = Vec::new();
    let mut offset = 0;
    for raw in text.split_inclusive('\n') {
        let start = offset;
        offset += raw.len();
        let line = raw.trim_end_matches(['\n', '\r']);
        let lead = line.len() - line.trim_start().len();
        let trimmed = line.trim();
        if trimmed.is_empty()
            || trimmed == "\u{feff}"
            || (trimmed.starts_with("{*") && trimmed.ends_with("*}"))
        {
            continue;
        }
        let at = |from: usize, len: usize| Span::new(file, start + from..start + from + len);
        match mp_line(trimmed) {
            Some((name, name_at, value, value_at)) => entries.push(Entry {
                name: name.to_string(),
                name_span: at(lead + name_at, name.len()),
                text: Some(value.to_string()),
                value_span: at(lead + value_at, value.len()),
            }),
            None => diagnostics.push(
                Diagnostic::new(
                    &codes::PARAMS_FILE_MALFORMED,
                    "this line of the `.mp` file is not `$NAME = VALUE`",
                )
                .with_primary(at(lead, trimmed.len()), "not `$NAME = VALUE`")
                .with_help(
                    "write each parameter on a line of its own, e.g. `$LeftLegLength = 940`",
                ),
            ),
        }
    }
    crate::diagnostics::limit_repeats(&mut diagnostics, 10);
    (entries, diagnostics)
}

/// A `$NAME = VALUE` line, trimmed: the name and the value with their
/// offsets in the line. The name is a plain name (letters, digits, `_`).
fn mp_line(line: &str) -> Option<(&str, usize, &str, usize)> {
    let rest = line.strip_prefix('$')?;
    let (name, value) = rest.split_once('=')?;
    let name_lead = name.len() - name.trim_start().len();
    let name = name.trim();
    let plain = name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    let value_lead = value.len() - value.trim_start().len();
    let value_at = line.len() - value.len() + value_lead;
    let value = value.trim();
    (plain && !value.is_empty()).then_some((name, 1 + name_lead, value, value_at))
}

/// A Vicon subject's `StaticParameter`, for `skelc import` of a `.vsk`:
/// it becomes a `param` line of the starter skeleton.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticParameter {
    pub name: String,
    /// The `NAME` attribute's value.
    pub span: Span,
    /// `QUANTITY="length"`: a Length; any other quantity a Number.
    pub length: bool,
    /// `EXPRESSION`, as written, and the offset of its text in the file.
    pub expression: Option<(String, usize)>,
    /// `VALUE`, as written.
    pub value: Option<String>,
    /// `PRIOR` (a template's starting value), as written.
    pub prior: Option<String>,
}

/// The `StaticParameter`s of a `KinematicModel`'s `Parameters`, in file
/// order (nameless ones are skipped: the parameters are not needed for the
/// segment tree).
pub fn static_parameters(file: FileId, root: roxmltree::Node) -> Vec<StaticParameter> {
    super::children(root, "Parameters")
        .flat_map(|p| super::children(p, "StaticParameter").collect::<Vec<_>>())
        .filter_map(|element| {
            let name = element.attribute("NAME")?.trim();
            if name.is_empty() {
                return None;
            }
            let expression = element
                .attribute_node("EXPRESSION")
                .map(|a| (a.value().to_string(), a.range_value().start));
            Some(StaticParameter {
                name: name.to_string(),
                span: super::attribute_span(file, element, "NAME"),
                length: element.attribute("QUANTITY") == Some("length"),
                expression,
                value: element.attribute("VALUE").map(|v| v.trim().to_string()),
                prior: element.attribute("PRIOR").map(|v| v.trim().to_string()),
            })
        })
        .collect()
}

/// The `param` statements of a subject's static parameters: each with
/// Vicon's `EXPRESSION` as its default where it translates into the
/// language (its bare numbers that are lengths get `mm`), else without a
/// default and with a comment saying why. `taken` are the names the
/// skeleton already uses (markers, joints): a parameter of such a name is
/// left out, since a name is one thing in a skeleton (so is one that is not
/// a plain name).
pub fn statements(
    file: FileId,
    parameters: &[StaticParameter],
    taken: &std::collections::HashSet<String>,
) -> Vec<ast::Statement> {
    let types: std::collections::HashMap<&str, Ty> = parameters
        .iter()
        .map(|p| {
            (
                p.name.as_str(),
                if p.length { Ty::Length } else { Ty::Number },
            )
        })
        .collect();
    let allow = ast::Statement::Allow {
        comments: vec![ast::Comment {
            text: "// The subject's measurements, for the rules you write: none is used yet."
                .into(),
            span: Span::new(file, 0..0),
            trailing: false,
        }],
        lint: ast::Name {
            text: "unused_param".into(),
            span: Span::new(file, 0..0),
            quoted: false,
        },
        span: Span::new(file, 0..0),
    };
    let params = parameters
        .iter()
        .filter(|p| crate::syntax::is_plain_name(&p.name) && !taken.contains(&p.name))
        .map(|p| {
            let wanted = if p.length { Ty::Length } else { Ty::Number };
            let translated = p.expression.as_ref().map(|(text, offset)| {
                crate::syntax::parse_expr(file, text, *offset)
                    .ok()
                    .and_then(|mut expr| {
                        let ty = typed(&mut expr, &types)?;
                        match (ty, wanted) {
                            (Ty::Bare, Ty::Length) => {
                                to_length(&mut expr);
                                Some(expr)
                            }
                            (Ty::Bare, Ty::Number) => Some(expr),
                            (ty, wanted) if ty == wanted => Some(expr),
                            _ => None,
                        }
                    })
            });
            let unit = if p.length { " mm" } else { "" };
            let value = match (&p.value, &p.prior) {
                (Some(value), _) => format!("the file's value: {value}{unit}"),
                (None, Some(prior)) => {
                    format!("no value in the file, Vicon's prior: {prior}{unit}")
                }
                (None, None) => "no value in the file".to_string(),
            };
            let (default, why) = match (translated, &p.expression) {
                (Some(Some(expr)), _) => (Some(expr), None),
                (_, Some((text, _))) => (
                    None,
                    Some(format!(
                        "Vicon's expression `{}` does not translate; {value}",
                        text.trim()
                    )),
                ),
                (_, None) => (
                    None,
                    Some(format!("{value} (give it with `--params FILE`)")),
                ),
            };
            ast::Statement::Param(ast::Param {
                comments: why
                    .map(|text| ast::Comment {
                        text: format!("// {text}"),
                        span: p.span,
                        trailing: false,
                    })
                    .into_iter()
                    .collect(),
                docs: Vec::new(),
                name: ast::Name {
                    text: p.name.clone(),
                    span: p.span,
                    quoted: false,
                },
                ty: if p.length {
                    ast::ParamType::Length
                } else {
                    ast::ParamType::Number
                },
                ty_span: p.span,
                default,
                span: p.span,
            })
        });
    let mut statements: Vec<ast::Statement> = params.collect();
    if !statements.is_empty() {
        statements.insert(0, allow);
    }
    statements
}

/// The type of a Vicon expression's value, as far as it can be told
/// without units: a bare number literal may be a Length or a Number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ty {
    Length,
    Number,
    /// Only number literals: a Length or a Number, as its place needs.
    Bare,
}

/// Types a Vicon expression, giving the bare numbers added to a Length
/// their unit (`48.56` in `0.1288 * LeftLegLength - 48.56` is `48.56mm`).
/// `None` when it does not translate: a name that is no parameter, a
/// function other than `sin`, `cos`, `sqrt`, or a type error.
fn typed(expr: &mut ast::Expr, types: &std::collections::HashMap<&str, Ty>) -> Option<Ty> {
    use ast::{BinaryOp, ExprKind};
    match &mut expr.kind {
        ExprKind::Number { .. } => Some(Ty::Bare),
        ExprKind::Name(name) if !name.quoted => types.get(name.text.as_str()).copied(),
        ExprKind::Paren { inner } => typed(inner, types),
        ExprKind::Negate { operand } => typed(operand, types),
        ExprKind::Call { function, args }
            if matches!(function.text.as_str(), "sin" | "cos" | "sqrt")
                && args.len() == 1
                && args[0].name.is_none() =>
        {
            match typed(&mut args[0].value, types)? {
                Ty::Length => None,
                _ => Some(Ty::Number),
            }
        }
        ExprKind::Binary {
            op, left, right, ..
        } => {
            let (l, r) = (typed(left, types)?, typed(right, types)?);
            match op {
                BinaryOp::Add | BinaryOp::Sub => match (l, r) {
                    (Ty::Length, Ty::Bare) => {
                        to_length(right);
                        Some(Ty::Length)
                    }
                    (Ty::Bare, Ty::Length) => {
                        to_length(left);
                        Some(Ty::Length)
                    }
                    (Ty::Bare, other) | (other, Ty::Bare) => Some(other),
                    (l, r) if l == r => Some(l),
                    _ => None,
                },
                BinaryOp::Mul => match (l, r) {
                    (Ty::Length, Ty::Length) => None,
                    (Ty::Length, _) | (_, Ty::Length) => Some(Ty::Length),
                    (Ty::Bare, Ty::Bare) => Some(Ty::Bare),
                    _ => Some(Ty::Number),
                },
                BinaryOp::Div => match (l, r) {
                    (Ty::Length, Ty::Length) => Some(Ty::Number),
                    (Ty::Length, _) => Some(Ty::Length),
                    (_, Ty::Length) => None,
                    (Ty::Bare, Ty::Bare) => Some(Ty::Bare),
                    _ => Some(Ty::Number),
                },
            }
        }
        _ => None,
    }
}

/// Turns an expression of bare numbers into a Length in millimetres: the
/// numbers that carry its dimension get `mm` (both sides of a sum, the
/// left factor of a product or quotient).
fn to_length(expr: &mut ast::Expr) {
    use ast::{BinaryOp, ExprKind};
    match &mut expr.kind {
        ExprKind::Number { value, text } => {
            expr.kind = ExprKind::Length {
                value: *value,
                text: std::mem::take(text),
                unit: ast::Unit::Mm,
            }
        }
        ExprKind::Paren { inner } => to_length(inner),
        ExprKind::Negate { operand } => to_length(operand),
        ExprKind::Binary {
            op, left, right, ..
        } => {
            to_length(left);
            if matches!(op, BinaryOp::Add | BinaryOp::Sub) {
                to_length(right);
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::SourceMap;

    fn read_text(text: &str) -> (SourceMap, Vec<Entry>, Vec<Diagnostic>) {
        let mut sources = SourceMap::new();
        let file = sources.add("subject.mp", text);
        let (entries, diagnostics) = read(file, sources.text(file));
        (sources, entries, diagnostics)
    }

    #[test]
    fn an_mp_file_gives_each_line_name_and_value_with_their_spans() {
        let text =
            "{* Nexus subject *}\r\n$LeftLegLength = 940\r\n\r\n  $Theta=0.5  \n$Bodymass = 65\n";
        let (sources, entries, diagnostics) = read_text(text);
        assert_eq!(diagnostics, vec![]);
        let names: Vec<&str> = entries.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(names, ["LeftLegLength", "Theta", "Bodymass"]);
        assert_eq!(sources.slice(entries[0].name_span), "LeftLegLength");
        assert_eq!(sources.slice(entries[0].value_span), "940");
        assert_eq!(sources.slice(entries[1].name_span), "Theta");
        assert_eq!(sources.slice(entries[1].value_span), "0.5");
        assert_eq!(entries[0].number(), Ok(940.0));
        assert_eq!(entries[1].number(), Ok(0.5));
    }

    #[test]
    fn an_mp_line_that_is_not_name_equals_value_is_labelled() {
        let (sources, entries, diagnostics) = read_text("$A = 1\nLeftLegLength 940\n$ = 3\n$B =\n");
        assert_eq!(entries.len(), 1);
        let labelled: Vec<&str> = diagnostics
            .iter()
            .map(|d| {
                assert_eq!(d.code.id, "E0716");
                sources.slice(d.primary().expect("a label").span)
            })
            .collect();
        assert_eq!(labelled, ["LeftLegLength 940", "$ = 3", "$B ="]);
    }

    #[test]
    fn values_that_are_not_numbers_or_out_of_range_are_refused_where_written() {
        let (sources, entries, _) =
            read_text("$A = tall\n$B = 1e400\n$C = NaN\n$D = -2e6\n$E = -1e6\n");
        let codes: Vec<(&str, &str)> = entries[..4]
            .iter()
            .map(|e| {
                let d = e.number().expect_err("refused");
                (d.code.id, sources.slice(d.primary().expect("a label").span))
            })
            .collect();
        assert_eq!(
            codes,
            [
                ("E0717", "tall"),
                ("E0718", "1e400"),
                ("E0718", "NaN"),
                ("E0718", "-2e6")
            ]
        );
        assert_eq!(entries[4].number(), Ok(-1e6));
    }

    #[test]
    fn a_vsk_gives_its_static_and_fitted_parameters() {
        let text = r#"<?xml version="1.0"?>
<KinematicModel MODEL="PlugInGait">
  <Parameters>
    <StaticParameter NAME="LeftLegLength" QUANTITY="length" VALUE="800"/>
    <StaticParameter NAME="Theta" QUANTITY="angle" VALUE=" 0.500000178813934 "/>
    <StaticParameter NAME="MeanLegLength" EXPRESSION="( LeftLegLength + RightLegLength ) / 2"/>
    <Parameter NAME="HEADy" PRIOR="100" VALUE="63.3759994506836"/>
    <StaticParameter VALUE="3"/>
  </Parameters>
</KinematicModel>"#;
        let mut sources = SourceMap::new();
        let file = sources.add("subject.vsk", text);
        let (entries, diagnostics) = read(file, sources.text(file));
        let names: Vec<&str> = entries.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(names, ["LeftLegLength", "Theta", "MeanLegLength", "HEADy"]);
        assert_eq!(entries[1].number(), Ok(0.500000178813934));
        assert_eq!(entries[3].number(), Ok(63.3759994506836));
        assert_eq!(sources.slice(entries[0].value_span), "800");
        let missing = entries[2].number().expect_err("no VALUE");
        assert_eq!(missing.code.id, "E0717");
        assert_eq!(diagnostics.len(), 1, "the nameless parameter");
    }

    #[test]
    fn vicon_expressions_become_defaults_with_units_where_they_translate() {
        let text = r#"<KinematicModel><Parameters>
<StaticParameter NAME="LeftLegLength" QUANTITY="length" VALUE="800"/>
<StaticParameter NAME="Theta" QUANTITY="angle" VALUE="0.5"/>
<StaticParameter NAME="C" QUANTITY="length" EXPRESSION="( LeftLegLength * 0.115 ) - 15.3" VALUE="0"/>
<StaticParameter NAME="HJCy" QUANTITY="length" EXPRESSION="( 200 / 2 ) - ( C * sin( Theta ) )" VALUE="0"/>
<StaticParameter NAME="RKNEy" QUANTITY="length" EXPRESSION="-LeftLegLength / 2" VALUE="0"/>
<StaticParameter NAME="Ratio" QUANTITY="scalar" EXPRESSION="C / LeftLegLength" VALUE="0"/>
<StaticParameter NAME="Area" QUANTITY="length" EXPRESSION="LeftLegLength * C" VALUE="0"/>
<StaticParameter NAME="Other" QUANTITY="length" EXPRESSION="Missing + 1" VALUE="3"/>
</Parameters></KinematicModel>"#;
        let mut sources = SourceMap::new();
        let file = sources.add("subject.vsk", text);
        let document = crate::xml::document(file, text).expect("XML");
        let parameters = static_parameters(file, document.root_element());
        let statements = statements(file, &parameters, &Default::default());
        let skeleton = ast::Skeleton {
            comments: Vec::new(),
            docs: Vec::new(),
            name: ast::Name {
                text: "s".into(),
                span: Span::new(file, 0..0),
                quoted: false,
            },
            markerset: None,
            extends: None,
            body: statements,
            closing_comments: Vec::new(),
            span: Span::new(file, 0..0),
        };
        let printed = crate::format::format_file(&ast::File {
            file,
            docs: Vec::new(),
            items: vec![ast::Item::Skeleton(skeleton)],
            trailing_comments: Vec::new(),
        });
        let lines: Vec<&str> = printed.lines().map(str::trim).collect();
        for expected in [
            "allow unused_param",
            "param C: Length = (LeftLegLength * 0.115) - 15.3mm",
            "param HJCy: Length = (200mm / 2) - (C * sin(Theta))",
            "param RKNEy: Length = -LeftLegLength / 2",
            "param Ratio: Number = C / LeftLegLength",
            "// the file's value: 800 mm (give it with `--params FILE`)",
            "// Vicon's expression `LeftLegLength * C` does not translate; the file's value: 0 mm",
            "param Area: Length",
            "// Vicon's expression `Missing + 1` does not translate; the file's value: 3 mm",
        ] {
            assert!(lines.contains(&expected), "{expected}\n{printed}");
        }
    }

    #[test]
    fn xml_that_is_not_a_vicon_subject_is_refused() {
        let mut sources = SourceMap::new();
        let file = sources.add("model.osim", "<OpenSimDocument/>");
        let (entries, diagnostics) = read(file, sources.text(file));
        assert!(entries.is_empty());
        assert_eq!(diagnostics[0].code.id, "E0716");
        let broken = sources.add("broken.vsk", "<KinematicModel><Parameters>");
        let (_, diagnostics) = read(broken, sources.text(broken));
        assert_eq!(diagnostics[0].code.id, "E0501");
    }
}
