//! From pest's pairs to the [`ast`] tree: names unescaped, numbers read,
//! comments kept, and the limits on names, numbers and nesting applied.

use pest::iterators::Pair;

use super::grammar::Rule;
use super::{ast, Parser, MAX_NAME_BYTES, MAX_NESTING};
use crate::diagnostics::{codes, Diagnostic};
use crate::source::Span;

/// The children of a pair that are code, not comments.
pub(super) fn code<'t>(pair: Pair<'t, Rule>) -> impl Iterator<Item = Pair<'t, Rule>> {
    pair.into_inner().filter(|p| !is_comment(p.as_rule()))
}

/// Where the last code token inside a pair ends (relative, like the pair).
pub(super) fn code_end(pair: &Pair<'_, Rule>) -> usize {
    // Atomic tokens hold no trivia, but their closing quote is no pair.
    if matches!(pair.as_rule(), Rule::string | Rule::number_lit) {
        return pair.as_span().end();
    }
    // From the back: `last()` would walk every child, and this runs for
    // the span of every node (see docs/performance.md).
    match pair
        .clone()
        .into_inner()
        .rev()
        .find(|p| !is_comment(p.as_rule()))
    {
        Some(last) => code_end(&last),
        None => pair.as_span().end(),
    }
}

fn is_comment(rule: Rule) -> bool {
    rule == Rule::COMMENT
}

/// A comment as the tree keeps it: line ends normalised to `\n`, so that a
/// CRLF file and its formatted form have the same tree.
pub(super) fn comment(text: &str, span: Span, trailing: bool) -> ast::Comment {
    ast::Comment {
        text: text.replace("\r\n", "\n"),
        span,
        trailing,
    }
}

/// `///` but not `////` (four slashes are an ordinary comment, as in Rust).
fn is_doc(text: &str) -> bool {
    text.starts_with("///") && !text.starts_with("////")
}

pub(super) fn is_file_doc(text: &str) -> bool {
    text.starts_with("//!")
}

/// The text of a doc line without its marker and the one space after it.
pub(super) fn doc_text(text: &str, marker: &str) -> String {
    let rest = text.strip_prefix(marker).unwrap_or(text);
    rest.strip_prefix(' ')
        .unwrap_or(rest)
        .trim_end()
        .to_string()
}

/// Splits the comments before a joint, skeleton or marker set into plain
/// comments and its docs: the `///` lines on their own lines right before
/// it. Earlier `///` lines, cut off by an ordinary comment, stay comments.
pub(super) fn split_docs(mut comments: Vec<ast::Comment>) -> (Vec<ast::Comment>, Vec<String>) {
    let docs = comments
        .iter()
        .rev()
        .take_while(|c| is_doc(&c.text) && !c.trailing)
        .count();
    let docs = comments
        .split_off(comments.len() - docs)
        .into_iter()
        .map(|c| doc_text(&c.text, "///"))
        .collect();
    (comments, docs)
}

/// Adds the comments found inside a joint's or skeleton's head (see
/// [`Parser::comments_within`]), or between a joint's rule and its `{`, to
/// the ones before it. They move before the head, right above it, so a `///` among them reads as a doc line there:
/// it is kept as one now, after the docs already found, so that the
/// formatted file parses to the same tree.
pub(super) fn hoist_within(
    comments: &mut Vec<ast::Comment>,
    docs: &mut Vec<String>,
    within: Vec<ast::Comment>,
) {
    for comment in within {
        if is_doc(&comment.text) {
            docs.push(doc_text(&comment.text, "///"));
        } else {
            comments.push(comment);
        }
    }
}

/// Whether a rule is a primary of an operand (not an operator, a unary
/// minus or a component).
fn is_primary(rule: Rule) -> bool {
    !matches!(
        rule,
        Rule::plus | Rule::minus | Rule::star | Rule::slash | Rule::negate | Rule::component
    )
}

/// One piece of an `alternative`'s flat list.
enum Item {
    Value(ast::Expr),
    Operator(ast::BinaryOp, Span),
    Negate(Span),
    Component(ast::Component, Span),
}

/// Builds the tree of an `alternative` from its flat list: components
/// first, then unary minus, then `*` and `/`, then `+` and `-` (both fold
/// from the left). `None` for a list the grammar cannot produce.
#[inline(never)]
fn fold_operators(items: Vec<Item>) -> Option<ast::Expr> {
    // The operands with the operator before each (none for the first).
    let mut operands: Vec<(Option<(ast::BinaryOp, Span)>, ast::Expr)> = Vec::new();
    let mut operator = None;
    let mut negates: Vec<Span> = Vec::new();
    let mut current: Option<ast::Expr> = None;
    for item in items {
        match item {
            Item::Operator(op, span) => {
                let value = negated(current.take()?, &mut negates);
                operands.push((operator.replace((op, span)), value));
            }
            Item::Negate(span) => negates.push(span),
            Item::Component(component, component_span) => {
                let inner = current.take()?;
                current = Some(ast::Expr {
                    span: inner.span.to(component_span),
                    kind: ast::ExprKind::Component {
                        point: Box::new(inner),
                        component,
                        component_span,
                    },
                });
            }
            Item::Value(value) => current = Some(value),
        }
    }
    let value = negated(current?, &mut negates);
    operands.push((operator, value));
    let mut terms: Vec<(Option<(ast::BinaryOp, Span)>, ast::Expr)> = Vec::new();
    for (operator, operand) in operands {
        match (operator, terms.pop()) {
            (Some((op @ (ast::BinaryOp::Mul | ast::BinaryOp::Div), op_span)), Some(last)) => {
                terms.push((last.0, binary(op, op_span, last.1, operand)));
            }
            (operator, last) => {
                terms.extend(last);
                terms.push((operator, operand));
            }
        }
    }
    let mut terms = terms.into_iter();
    let (_, mut expr) = terms.next()?;
    for (operator, operand) in terms {
        let (op, op_span) = operator?;
        expr = binary(op, op_span, expr, operand);
    }
    Some(expr)
}

/// `left OP right`.
fn binary(op: ast::BinaryOp, op_span: Span, left: ast::Expr, right: ast::Expr) -> ast::Expr {
    ast::Expr {
        span: left.span.to(right.span),
        kind: ast::ExprKind::Binary {
            op,
            op_span,
            left: Box::new(left),
            right: Box::new(right),
        },
    }
}

/// An operand with the unary minuses written before it (`--x` is
/// `-(-x)`); `negates` is emptied.
fn negated(mut expr: ast::Expr, negates: &mut Vec<Span>) -> ast::Expr {
    while let Some(start) = negates.pop() {
        expr = ast::Expr {
            span: start.to(expr.span),
            kind: ast::ExprKind::Negate {
                operand: Box::new(expr),
            },
        };
    }
    expr
}

/// Resolves the escapes of a string's inside (the grammar has checked
/// them); a `\u{...}` that is not a character is reported.
pub(super) fn unescape(raw: &str) -> Result<String, String> {
    let mut out = String::with_capacity(raw.len());
    let mut chars = raw.chars();
    while let Some(c) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        match chars.next() {
            Some('n') => out.push('\n'),
            Some('t') => out.push('\t'),
            Some('u') => {
                let hex: String = chars.by_ref().skip(1).take_while(|&c| c != '}').collect();
                match u32::from_str_radix(&hex, 16).ok().and_then(char::from_u32) {
                    Some(c) => out.push(c),
                    None => return Err(format!("\\u{{{hex}}}")),
                }
            }
            Some(other) => out.push(other),
            None => {}
        }
    }
    Ok(out)
}

impl<'t> Parser<'t> {
    fn pair_span(&self, offset: usize, pair: &Pair<'t, Rule>) -> Span {
        self.span(offset + pair.as_span().start()..offset + code_end(pair))
    }

    /// The comments anywhere inside a parsed piece (say, between the
    /// arguments of a call). The tree has no place for them there, so they
    /// move before the statement, on their own lines.
    pub(super) fn comments_within(
        &self,
        offset: usize,
        pair: &Pair<'t, Rule>,
    ) -> Vec<ast::Comment> {
        let end = code_end(pair);
        pair.clone()
            .into_inner()
            .flatten()
            .filter(|p| is_comment(p.as_rule()) && p.as_span().start() < end)
            .map(|p| comment(p.as_str(), self.pair_span(offset, &p), false))
            .collect()
    }

    fn check_name_length(&mut self, name: &ast::Name) {
        if name.text.len() > MAX_NAME_BYTES {
            self.diagnostics.push(super::limits::too_long(
                "name",
                name.text.len(),
                MAX_NAME_BYTES,
                name.span,
            ));
        }
    }

    /// A `name` pair: an identifier or a string.
    pub(super) fn name(&mut self, offset: usize, pair: Pair<'t, Rule>) -> ast::Name {
        let span = self.pair_span(offset, &pair);
        let inner = code(pair).next();
        let name = match inner {
            Some(string) if string.as_rule() == Rule::string => ast::Name {
                text: self.string(offset, string),
                span,
                quoted: true,
            },
            Some(ident) => ast::Name {
                text: ident.as_str().to_string(),
                span,
                quoted: false,
            },
            None => ast::Name {
                text: String::new(),
                span,
                quoted: false,
            },
        };
        self.check_name_length(&name);
        name
    }

    /// An `ident` pair.
    pub(super) fn ident(&mut self, offset: usize, pair: Pair<'t, Rule>) -> ast::Name {
        let name = ast::Name {
            text: pair.as_str().to_string(),
            span: self.pair_span(offset, &pair),
            quoted: false,
        };
        self.check_name_length(&name);
        name
    }

    /// The text of a `string` pair, escapes resolved.
    fn string(&mut self, offset: usize, pair: Pair<'t, Rule>) -> String {
        let span = self.pair_span(offset, &pair);
        let raw = pair
            .into_inner()
            .next()
            .map(|inner| inner.as_str())
            .unwrap_or("");
        match unescape(raw) {
            Ok(text) => text,
            Err(escape) => {
                self.diagnostics.push(
                    Diagnostic::new(
                        &codes::SYNTAX_ERROR,
                        format!("`{escape}` is not a character"),
                    )
                    .with_primary(span, "in this string")
                    .with_help("a `\\u{...}` escape takes the hexadecimal number of a Unicode character, such as `\\u{e9}` for `é`"),
                );
                raw.to_string()
            }
        }
    }

    pub(super) fn use_item(
        &mut self,
        offset: usize,
        pair: Pair<'t, Rule>,
        mut comments: Vec<ast::Comment>,
    ) -> ast::Use {
        comments.extend(self.comments_within(offset, &pair));
        let span = self.pair_span(offset, &pair);
        let mut path = String::new();
        let mut path_span = span;
        for part in code(pair) {
            if part.as_rule() == Rule::string {
                path_span = self.pair_span(offset, &part);
                path = self.string(offset, part);
            }
        }
        ast::Use {
            comments,
            path,
            path_span,
            span,
        }
    }

    pub(super) fn markerset(
        &mut self,
        offset: usize,
        pair: Pair<'t, Rule>,
        comments: Vec<ast::Comment>,
    ) -> ast::MarkerSet {
        let (mut comments, docs) = split_docs(comments);
        let span = self.pair_span(offset, &pair);
        let text = self.text;
        let mut name = None;
        let mut markers = Vec::new();
        let mut pending = Vec::new();
        let mut opened = false;
        let mut previous_end = offset + pair.as_span().start();
        // The end of the last token, comments included: a marker starts a
        // line when a line break separates it from whatever came before.
        let mut token_end = previous_end;
        for part in pair.into_inner() {
            let part_span = self.pair_span(offset, &part);
            let start = offset + part.as_span().start();
            let end = offset + part.as_span().end();
            let rule = part.as_rule();
            match rule {
                Rule::COMMENT => {
                    let trailing = !text[previous_end..start].contains(['\n', '\r']);
                    let comment = comment(part.as_str(), part_span, trailing);
                    if opened {
                        pending.push(comment);
                    } else {
                        comments.push(ast::Comment {
                            trailing: false,
                            ..comment
                        });
                    }
                }
                Rule::lbrace => opened = true,
                Rule::name if !opened => name = Some(self.name(offset, part)),
                Rule::name => {
                    let marker = self.name(offset, part);
                    markers.push(ast::MarkerEntry {
                        comments: std::mem::take(&mut pending),
                        name: marker,
                        starts_line: text[token_end..start].contains(['\n', '\r']),
                    });
                }
                _ => {}
            }
            if !is_comment(rule) {
                previous_end = end;
            }
            token_end = end;
        }
        ast::MarkerSet {
            comments,
            docs,
            name: name.unwrap_or(ast::Name {
                text: String::new(),
                span,
                quoted: false,
            }),
            markers,
            closing_comments: pending,
            span,
        }
    }

    /// Reports an expression nested deeper than the limit; `Err` drops it.
    fn too_deep<T>(&mut self, span: Span) -> Result<T, ()> {
        self.diagnostics.push(
            Diagnostic::new(
                &codes::NESTING_TOO_DEEP,
                format!("this rule is nested more than {MAX_NESTING} levels deep"),
            )
            .with_primary(span, "too deep from here on")
            .with_note(format!(
                "calls, `else` alternatives and `.x` components count together; skelc accepts {MAX_NESTING} levels"
            ))
            .with_help("split the rule, e.g. move part of it into a joint of its own"),
        );
        Err(())
    }

    /// An `expr` pair: alternatives joined by `else`, folded from the right
    /// (`a else b else c` is `a else (b else c)`). `depth` counts nesting
    /// so far; the tree never gets deeper than [`MAX_NESTING`].
    pub(super) fn expr(
        &mut self,
        offset: usize,
        pair: Pair<'t, Rule>,
        depth: usize,
    ) -> Result<ast::Expr, ()> {
        let alternatives: Vec<Pair<'t, Rule>> = code(pair)
            .filter(|p| p.as_rule() == Rule::alternative)
            .collect();
        if depth + alternatives.len() > MAX_NESTING + 1 {
            let span = alternatives
                .get(MAX_NESTING.saturating_sub(depth))
                .map(|p| self.pair_span(offset, p));
            return self.too_deep(span.unwrap_or(self.span(0..0)));
        }
        let depth = depth + alternatives.len() - 1;
        let mut lowered = Vec::with_capacity(alternatives.len());
        for alternative in alternatives {
            lowered.push(self.alternative(offset, alternative, depth)?);
        }
        ast::Expr::else_chain(lowered).ok_or(())
    }

    /// An `alternative`: operands (each unary minuses, a primary and its
    /// `.x` components) joined by operators, in one flat list. `*` and `/`
    /// bind tighter than `+` and `-`; both fold from the left.
    fn alternative(
        &mut self,
        offset: usize,
        pair: Pair<'t, Rule>,
        depth: usize,
    ) -> Result<ast::Expr, ()> {
        let parts: Vec<Pair<'t, Rule>> = code(pair).filter(|p| p.as_rule() != Rule::dot).collect();
        // Every operator, unary minus and component is one level of the
        // tree at most.
        let levels = parts.iter().filter(|p| !is_primary(p.as_rule())).count();
        if depth + levels > MAX_NESTING {
            let span = parts
                .iter()
                .filter(|p| !is_primary(p.as_rule()))
                .nth(MAX_NESTING.saturating_sub(depth))
                .map(|p| self.pair_span(offset, p));
            return self.too_deep(span.unwrap_or(self.span(0..0)));
        }
        let depth = depth + levels;
        // This frame stays small: nested rules recurse through it.
        let mut items = Vec::with_capacity(parts.len());
        for part in parts {
            let part_span = self.pair_span(offset, &part);
            items.push(match part.as_rule() {
                Rule::plus => Item::Operator(ast::BinaryOp::Add, part_span),
                Rule::minus => Item::Operator(ast::BinaryOp::Sub, part_span),
                Rule::star => Item::Operator(ast::BinaryOp::Mul, part_span),
                Rule::slash => Item::Operator(ast::BinaryOp::Div, part_span),
                Rule::negate => Item::Negate(part_span),
                Rule::component => Item::Component(
                    ast::Component::from_word(part.as_str()).ok_or(())?,
                    part_span,
                ),
                _ => Item::Value(self.primary(offset, part, depth)?),
            });
        }
        fold_operators(items).ok_or(())
    }

    fn primary(
        &mut self,
        offset: usize,
        pair: Pair<'t, Rule>,
        depth: usize,
    ) -> Result<ast::Expr, ()> {
        let span = self.pair_span(offset, &pair);
        let kind = match pair.as_rule() {
            Rule::name => ast::ExprKind::Name(self.name(offset, pair)),
            Rule::number_lit => self.number(offset, pair)?,
            Rule::paren => {
                if depth >= MAX_NESTING {
                    return self.too_deep(span);
                }
                let inner = code(pair).find(|p| p.as_rule() == Rule::expr).ok_or(())?;
                ast::ExprKind::Paren {
                    inner: Box::new(self.expr(offset, inner, depth + 1)?),
                }
            }
            Rule::call => {
                if depth >= MAX_NESTING {
                    return self.too_deep(span);
                }
                let mut parts = code(pair);
                let function = self.ident(offset, parts.next().ok_or(())?);
                let mut args = Vec::new();
                for arg in parts.filter(|p| p.as_rule() == Rule::arg) {
                    let arg_span = self.pair_span(offset, &arg);
                    let mut name = None;
                    let mut value = None;
                    for part in code(arg) {
                        match part.as_rule() {
                            Rule::ident => name = Some(self.ident(offset, part)),
                            Rule::expr => value = Some(self.expr(offset, part, depth + 1)?),
                            _ => {}
                        }
                    }
                    args.push(ast::Arg {
                        name,
                        value: value.ok_or(())?,
                        span: arg_span,
                    });
                }
                ast::ExprKind::Call { function, args }
            }
            _ => return Err(()),
        };
        Ok(ast::Expr { kind, span })
    }

    /// A `number_lit` pair: a Number, or a Length when a unit follows.
    fn number(&mut self, offset: usize, pair: Pair<'t, Rule>) -> Result<ast::ExprKind, ()> {
        let span = self.pair_span(offset, &pair);
        let literal = pair.as_str().to_string();
        let mut parts = code(pair);
        let number = parts.next().ok_or(())?;
        let text = number.as_str().to_string();
        let value = text.parse::<f64>().map_err(|_| ())?;
        if !value.is_finite() {
            self.diagnostics.push(
                Diagnostic::new(
                    &codes::INVALID_NUMBER,
                    format!("the number `{literal}` is too large"),
                )
                .with_primary(span, "this overflows to infinity")
                .with_help("write a number between -1.7e308 and 1.7e308"),
            );
        }
        let Some(suffix) = parts.next() else {
            return Ok(ast::ExprKind::Number { value, text });
        };
        let unit = match suffix.as_str() {
            "deg" => return Ok(ast::ExprKind::Degrees { value, text }),
            "mm" => ast::Unit::Mm,
            "cm" => ast::Unit::Cm,
            "m" => ast::Unit::M,
            other => {
                let suffix_span = self.pair_span(offset, &suffix);
                let lower = other.to_ascii_lowercase();
                let help = if ["mm", "cm", "m"].contains(&lower.as_str()) {
                    format!("units are written in lowercase: `{text}{lower}`")
                } else {
                    "lengths take the unit `mm`, `cm` or `m`, such as `-20mm`; angles take `deg`"
                        .to_string()
                };
                self.diagnostics.push(
                    Diagnostic::new(
                        &codes::UNKNOWN_UNIT,
                        format!("`{other}` is not a unit skelc knows"),
                    )
                    .with_primary(suffix_span, "unknown unit")
                    .with_help(help),
                );
                // Kept as millimetres so that the joint stays and no
                // second error follows from a missing joint.
                ast::Unit::Mm
            }
        };
        Ok(ast::ExprKind::Length { value, text, unit })
    }
}
