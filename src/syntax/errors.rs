//! pest's errors in a rigger's words: what was expected (from one table of
//! grammar rules to words), what was found (the whole token), and a help
//! line where the fix is known.

use super::grammar::Rule;
use super::lexer::{self, Token, TokenKind};
use super::{braces, Parser, KEYWORDS, STATEMENT_WORDS};
use crate::diagnostics::{codes, Diagnostic};
use crate::source::Span;

/// What the parser was reading when the error happened.
#[derive(Debug, Clone, Copy)]
pub(super) enum Context<'a> {
    /// Between items, at the top of a file.
    Item,
    /// In the body of the skeleton of this name.
    Skeleton(&'a str),
    /// In the block of the joint of this name.
    Joint(&'a str),
    /// A lone rule (an XML attribute).
    Rule,
}

/// The one table from grammar rules to words. Every rule is listed, so a
/// new rule cannot reach a user as a rule name.
fn words(rule: Rule) -> &'static str {
    match rule {
        Rule::file | Rule::item_head => "an item (`use`, `markerset` or `skeleton`)",
        Rule::use_item => "`use`",
        Rule::markerset_item => "`markerset`",
        Rule::skeleton_item | Rule::skeleton_head => "`skeleton`",
        Rule::statement | Rule::statement_tree => {
            "a statement (`joint`, `up`, `allow`, `remove` or `remap`)"
        }
        Rule::joint_tree | Rule::joint_head | Rule::block_entry => "a joint",
        Rule::orient_stmt | Rule::kw_orient => "`orient`",
        Rule::orient_aim | Rule::kw_aim => "`aim`",
        Rule::orient_parts => "`aim` or `up`",
        Rule::orient_up => "`up`",
        Rule::up_stmt => "`up`",
        Rule::allow_stmt => "`allow`",
        Rule::remove_stmt => "`remove`",
        Rule::remap_stmt => "`remap`",
        Rule::param_stmt | Rule::kw_param => "`param`",
        Rule::param_type => "a type (`Length` or `Number`)",
        Rule::let_stmt | Rule::kw_let => "`let`",
        Rule::expr_only
        | Rule::expr
        | Rule::alternative
        | Rule::operator
        | Rule::paren
        | Rule::arg
        | Rule::call
        | Rule::primary => "a rule",
        Rule::component => "a coordinate (`x`, `y`, `z` or `up`)",
        Rule::plus => "`+`",
        Rule::minus | Rule::negate => "`-`",
        Rule::star => "`*`",
        Rule::slash => "`/`",
        Rule::axis => "an axis (`x`, `y`, `z` or `auto`)",
        Rule::name | Rule::ident | Rule::ident_char | Rule::keyword => "a name",
        Rule::string | Rule::string_inner | Rule::string_char | Rule::escape => "a string",
        Rule::number_lit | Rule::number => "a number",
        Rule::unit_suffix => "a unit (`mm`, `cm` or `m`)",
        Rule::kw_use => "`use`",
        Rule::kw_skeleton => "`skeleton`",
        Rule::kw_markerset => "`markerset`",
        Rule::kw_joint => "`joint`",
        Rule::kw_extends => "`extends`",
        Rule::kw_remove => "`remove`",
        Rule::kw_remap => "`remap`",
        Rule::kw_under => "`under`",
        Rule::kw_up => "`up`",
        Rule::kw_allow => "`allow`",
        Rule::kw_else => "`else`",
        Rule::eq => "`=`",
        Rule::colon => "`:`",
        Rule::comma => "`,`",
        Rule::dot => "`.`",
        Rule::lbrace => "`{`",
        Rule::rbrace => "`}`",
        Rule::lparen => "`(`",
        Rule::rparen => "`)`",
        Rule::line_comment
        | Rule::block_comment
        | Rule::trivia
        | Rule::COMMENT
        | Rule::WHITESPACE => "a comment",
        Rule::EOI => "the end of the rule",
    }
}

/// `a`, `a or b`, `a, b or c`.
fn one_of(items: &[&str]) -> String {
    match items {
        [] => "something else".to_string(),
        [one] => one.to_string(),
        [rest @ .., last] => format!("{} or {last}", rest.join(", ")),
    }
}

/// A token as the user wrote it, shortened when long.
fn quoted(text: &str) -> String {
    const LONG: usize = 40;
    match text.char_indices().nth(LONG) {
        Some((cut, _)) => format!("`{}…`", &text[..cut]),
        None => format!("`{text}`"),
    }
}

impl Parser<'_> {
    /// A block whose `}` never came: at the end of the file, or at a line
    /// that starts the next item.
    pub(super) fn unclosed_block(&self, context: Context<'_>, open: Span) -> Diagnostic {
        let what = match context {
            Context::Joint(name) => format!("the joint block of `{name}`"),
            // A head so broken that it has no name.
            Context::Skeleton("") => "the skeleton".to_string(),
            Context::Skeleton(name) => format!("skeleton `{name}`"),
            Context::Item | Context::Rule => "the block".to_string(),
        };
        let token = lexer::Tokens::new(self.text, self.pos).next();
        let (found, range) = match &token {
            Some(t) => (self.describe(t), t.range.clone()),
            None => (
                "the end of the file".to_string(),
                self.text.len()..self.text.len(),
            ),
        };
        Diagnostic::new(
            &codes::SYNTAX_ERROR,
            format!("expected `}}` to close {what}, found {found}"),
        )
        .with_primary(self.span(range.clone()), "expected `}`")
        .with_secondary(open, format!("{what} opens here"))
        .with_help(if range.start >= self.text.len() {
            format!("add `}}` at the end of the file to close {what}")
        } else {
            format!("add `}}` before this line to close {what}")
        })
    }

    /// A brace the indentation shows missing (see [`braces`]), labelled
    /// where it is missing, at the block's opening line and where the
    /// parser noticed.
    pub(super) fn missing_brace(&self, missing: &braces::Missing, noticed: Span) -> Diagnostic {
        let text = self.text;
        // Lines end with `\n`, `\r\n` or a lone `\r`.
        let line_of = |pos: usize| {
            let before = &text[..pos];
            before.matches('\n').count() + before.matches('\r').count()
                - before.matches("\r\n").count()
                + 1
        };
        let here = |at: usize| self.span(at..at);
        match missing {
            braces::Missing::Close { at, open, line } => {
                let what = self.block_name(open.start);
                let d = Diagnostic::new(
                    &codes::SYNTAX_ERROR,
                    format!("{what} is not closed: its `}}` is missing"),
                )
                .with_primary(here(*at), format!("expected `}}` here, to close {what}"))
                .with_secondary(self.span(open.clone()), format!("{what} opens here"))
                .with_secondary(
                    self.span(line.clone()),
                    format!("this line is indented as if {what} had ended"),
                );
                let d = if noticed.start as usize >= text.len() {
                    d.with_secondary(
                        noticed,
                        "so the last block is still open at the end of the file",
                    )
                } else if noticed == self.span(line.clone()) {
                    d
                } else {
                    d.with_secondary(noticed, "the parser noticed only here")
                };
                d.with_help(format!(
                    "add `}}` after line {}, indented like line {}",
                    line_of(*at),
                    line_of(open.start)
                ))
            }
            braces::Missing::Open {
                at,
                head,
                child,
                close,
            } => {
                let name = lexer::Tokens::new(text, head.end)
                    .next()
                    .map_or("", |t| &text[t.range]);
                let head_text = text[head.start..*at].trim();
                Diagnostic::new(
                    &codes::SYNTAX_ERROR,
                    format!("the joint `{name}` has children but no `{{` to open its block"),
                )
                .with_primary(here(*at), "expected `{` here")
                .with_secondary(
                    self.span(child.clone()),
                    format!("this line is indented as a child of `{name}`"),
                )
                .with_secondary(
                    self.span(close.clone()),
                    format!("this `}}` is indented to close the block of `{name}`"),
                )
                .with_secondary(noticed, "so this `}` closes no block")
                .with_help(format!(
                    "add `{{` at the end of line {}: `{head_text} {{`",
                    line_of(*at)
                ))
            }
        }
    }

    /// How the block whose `{` is at `brace` reads in a message: from the
    /// words that open its line.
    fn block_name(&self, brace: usize) -> String {
        let text = self.text;
        let line_start = text[..brace].rfind(['\n', '\r']).map_or(0, |i| i + 1);
        let mut words = lexer::Tokens::new(text, line_start)
            .take_while(|t| t.range.end <= brace)
            .map(|t| &text[t.range]);
        match (words.next(), words.next()) {
            (Some("joint"), Some(name)) => format!("the joint block of `{name}`"),
            (Some("skeleton"), Some(name)) => format!("skeleton `{name}`"),
            (Some("markerset"), Some(name)) => format!("marker set `{name}`"),
            _ => "the block".to_string(),
        }
    }

    /// Turns a pest error of a piece that started at `start` into a
    /// diagnostic.
    pub(super) fn syntax_error(
        &self,
        error: pest::error::Error<Rule>,
        start: usize,
        context: Context<'_>,
    ) -> Diagnostic {
        let relative = match error.location {
            pest::error::InputLocation::Pos(p) => p,
            pest::error::InputLocation::Span((s, _)) => s,
        };
        let pos = (start + relative).min(self.text.len());
        let positives = match &error.variant {
            pest::error::ErrorVariant::ParsingError { positives, .. } => positives.clone(),
            pest::error::ErrorVariant::CustomError { .. } => Vec::new(),
        };
        let token = lexer::token_at(self.text, start, pos);
        if let Some(special) = token.as_ref().and_then(|t| self.bad_token(t)) {
            return special;
        }
        let (found, found_range) = match &token {
            Some(t) => (self.describe(t), t.range.clone()),
            None => (
                "the end of the file".to_string(),
                self.text.len()..self.text.len(),
            ),
        };
        let found_text = token
            .as_ref()
            .map(|t| &self.text[t.range.clone()])
            .unwrap_or("");
        let mut expected: Vec<&str> = Vec::new();
        for rule in positives {
            let word = words(rule);
            if word == "a comment" {
                continue;
            }
            if !expected.contains(&word) {
                expected.push(word);
            }
        }
        let at_statement_start = token.as_ref().is_some_and(|t| t.range.start == start);
        if at_statement_start {
            // `orient` is rarer than a joint and already in the docs; the
            // list at the start of a statement stays the common words.
            expected.retain(|w| *w != "`orient`");
        }
        if at_statement_start && matches!(context, Context::Skeleton(_) | Context::Joint(_)) {
            expected.push("`}`");
        }
        if at_statement_start {
            if let Context::Joint(_) = context {
                expected.retain(|w| *w != "a joint" && *w != "`joint`");
                expected.insert(0, "`joint`");
            }
        }
        // Inside a call's arguments the other continuations (`=` of a
        // named argument, `(` of a call) are noise next to `,` and `)`.
        if expected.contains(&"`,`") && expected.contains(&"`)`") {
            expected.retain(|w| *w == "`,`" || *w == "`)`");
        }
        let previous = lexer::Tokens::new(self.text, start)
            .take_while(|t| t.range.end <= pos)
            .filter(|t| {
                !matches!(
                    t.kind,
                    TokenKind::LineComment | TokenKind::BlockComment { .. }
                )
            })
            .last();
        let after = match &previous {
            Some(p) if !at_statement_start => {
                format!(" after {}", quoted(&self.text[p.range.clone()]))
            }
            _ => String::new(),
        };
        let expected_words = one_of(&expected);
        let mut diagnostic = Diagnostic::new(
            &codes::SYNTAX_ERROR,
            format!("expected {expected_words}{after}, found {found}"),
        )
        .with_primary(
            self.span(found_range.clone()),
            format!("expected {expected_words}"),
        );
        let previous_text = previous.as_ref().map(|p| &self.text[p.range.clone()]);
        let next_is_digit = self
            .text
            .get(found_range.end..)
            .is_some_and(|rest| rest.starts_with(|c: char| c.is_ascii_digit()));
        let specific = previous
            .as_ref()
            .and_then(|p| self.specific_help(start, p, token.as_ref(), &expected));
        if let Some(help) = specific {
            diagnostic = diagnostic.with_help(help);
        } else if let Some(help) = self.help(
            context,
            &expected,
            found_text,
            previous_text,
            at_statement_start,
            next_is_digit,
        ) {
            diagnostic = diagnostic.with_help(help);
        }
        diagnostic
    }

    /// How the found token reads in a message.
    fn describe(&self, token: &Token) -> String {
        let text = &self.text[token.range.clone()];
        match token.kind {
            TokenKind::Word if KEYWORDS.contains(&text) => format!("the keyword `{text}`"),
            TokenKind::String { .. } => format!("the string {}", quoted(text)),
            TokenKind::LineComment | TokenKind::BlockComment { .. } => "a comment".to_string(),
            _ => quoted(text),
        }
    }

    /// Tokens that are broken in themselves, whatever was expected:
    /// unterminated strings and comments, unknown escapes.
    fn bad_token(&self, token: &Token) -> Option<Diagnostic> {
        let text = &self.text[token.range.clone()];
        match token.kind {
            TokenKind::String { terminated: false } => Some(
                Diagnostic::new(&codes::SYNTAX_ERROR, "unterminated string")
                    .with_primary(
                        self.span(token.range.clone()),
                        "this string has no closing `\"`",
                    )
                    .with_help(
                        "close the string with `\"` on the same line; strings cannot span lines",
                    ),
            ),
            TokenKind::BlockComment { terminated: false } => {
                self.swallowed_to_end.set(true);
                let open = token.range.start..token.range.start + 2;
                Some(
                    Diagnostic::new(&codes::SYNTAX_ERROR, "unterminated comment")
                        .with_primary(self.span(open), "this comment is never closed")
                        .with_help("close the comment with `*/`"),
                )
            }
            TokenKind::String { terminated: true } => {
                let (at, escape) = first_bad_escape(text)?;
                let range = token.range.start + at..token.range.start + at + escape.len();
                Some(
                    Diagnostic::new(
                        &codes::SYNTAX_ERROR,
                        format!("unknown escape `{escape}` in a string"),
                    )
                    .with_primary(self.span(range), "unknown escape")
                    .with_help("the escapes are `\\\"`, `\\\\`, `\\n`, `\\t` and `\\u{...}`; write `\\\\` for a backslash"),
                )
            }
            _ => None,
        }
    }

    /// Help lines for mistakes whose fix is exact, so that the fix,
    /// applied, parses: an unquoted `use` path, an axis in capitals, a
    /// joint name that is not an identifier, a space before a unit.
    /// `previous` is the last token before the error, `found` the token
    /// at it.
    fn specific_help(
        &self,
        start: usize,
        previous: &Token,
        found: Option<&Token>,
        expected: &[&str],
    ) -> Option<String> {
        let text = self.text;
        let previous_text = &text[previous.range.clone()];
        let found_token = found?;
        let found_text = &text[found_token.range.clone()];
        let glued = found_token.range.start == previous.range.end;
        if previous_text == "use" && expected.contains(&"a string") {
            let path = self.unquoted_path(start)?;
            return Some(format!(
                "write the path as a string: `use \"{}\"`",
                &text[path]
            ));
        }
        if previous_text == "="
            && expected.contains(&"an axis (`x`, `y`, `z` or `auto`)")
            && ["X", "Y", "Z", "AUTO", "Auto"].contains(&found_text)
        {
            return Some(format!(
                "axes are written in lowercase: `up = {}`",
                found_text.to_ascii_lowercase()
            ));
        }
        let in_joint_head = text[start..].starts_with("joint");
        let name_start = if previous_text == "joint" {
            Some(found_token.range.start)
        } else if in_joint_head && glued && expected == ["`=`"] {
            Some(previous.range.start)
        } else {
            None
        };
        if let Some(name_start) = name_start.filter(|_| in_joint_head) {
            let written = &text[name_start..self.glued_end(name_start)];
            if let Some(fixed) = identifier_for(written) {
                let rule = if written.starts_with(|c: char| c.is_ascii_digit()) {
                    "joint names start with a letter or `_`"
                } else if !written.is_ascii() {
                    "joint names hold only ASCII letters, digits and `_`, as Maya node names do"
                } else {
                    "joint names hold only letters, digits and `_`"
                };
                return Some(format!("{rule}: write `joint {fixed}`"));
            }
        }
        // `joint knee LKNE`: the `=` is missing.
        if expected == ["`=`"] && in_joint_head && !glued {
            let head_start = text[start..].find("joint").map_or(start, |i| start + i);
            let line_end = text[found_token.range.start..]
                .find(['\n', '\r'])
                .map_or(text.len(), |i| found_token.range.start + i);
            let name = text[head_start + "joint".len()..previous.range.end].trim();
            let rule = text[found_token.range.start..line_end].trim();
            if !name.is_empty() && !rule.is_empty() && !rule.starts_with(['=', '{', '}']) {
                return Some(format!(
                    "write `=` between the joint's name and its rule: `joint {name} = {rule}`"
                ));
            }
        }
        // A call whose `)` never came: the next line was reached.
        if expected.contains(&"`)`")
            && text[previous.range.end..found_token.range.start].contains(['\n', '\r'])
        {
            let line = text[..previous.range.end].matches('\n').count() + 1;
            let open: usize = lexer::Tokens::new(text, start)
                .take_while(|t| t.range.end <= previous.range.end)
                .fold(0isize, |depth, t| match t.kind {
                    TokenKind::Punct('(') => depth + 1,
                    TokenKind::Punct(')') => depth - 1,
                    _ => depth,
                })
                .max(1)
                .unsigned_abs();
            let (what, parens) = if open == 1 {
                ("the call", ")".to_string())
            } else {
                ("the calls", ")".repeat(open))
            };
            return Some(format!(
                "close {what} with `{parens}` at the end of line {line}, after {}",
                quoted(previous_text)
            ));
        }
        if previous.kind == TokenKind::Number
            && !glued
            && ["mm", "cm", "m"].contains(&found_text)
            && previous_text
                .bytes()
                .all(|b| b.is_ascii_digit() || b"-.eE+".contains(&b))
        {
            return Some(format!(
                "write the unit right after the number, with no space: `{previous_text}{found_text}`"
            ));
        }
        None
    }

    /// Where the run of tokens glued together (no space between) from
    /// `from` ends, on one line.
    fn glued_end(&self, from: usize) -> usize {
        let mut end = from;
        for token in lexer::Tokens::new(self.text, from) {
            let stop = token.range.start != end && end != from
                || matches!(
                    token.kind,
                    TokenKind::Punct('=' | '{' | '}' | '(' | ')' | ',')
                        | TokenKind::LineComment
                        | TokenKind::BlockComment { .. }
                );
            if stop {
                break;
            }
            end = token.range.end;
        }
        end
    }

    /// A help line, where the fix is known.
    fn help(
        &self,
        context: Context<'_>,
        expected: &[&str],
        found: &str,
        previous: Option<&str>,
        at_statement_start: bool,
        next_is_digit: bool,
    ) -> Option<String> {
        let expects = |w: &str| expected.contains(&w);
        if found == ";" {
            return Some("statements need no `;`: remove it".into());
        }
        if found == "," && at_statement_start {
            return Some("statements are not separated by `,`: remove it".into());
        }
        if at_statement_start {
            match context {
                Context::Joint(_)
                    if ["up", "allow", "remove", "remap", "param", "let"].contains(&found) =>
                {
                    return Some(format!(
                        "`{found}` belongs in the skeleton body, not in a joint block"
                    ))
                }
                Context::Item if STATEMENT_WORDS.contains(&found) => {
                    return Some(format!(
                        "`{found}` belongs in the body of a skeleton: `skeleton NAME {{ ... }}`"
                    ))
                }
                Context::Skeleton(_) | Context::Joint(_) if !KEYWORDS.contains(&found) => {
                    if let Some(c) = found.chars().next() {
                        if c.is_ascii_alphabetic() || c == '_' {
                            return Some(format!("a joint is written `joint {found} = RULE`"));
                        }
                    }
                }
                _ => {}
            }
        }
        if let Some(operator) = previous.filter(|p| ["+", "-", "*", "/"].contains(p)) {
            if STATEMENT_WORDS.contains(&found) {
                return Some(format!(
                    "`{operator}` needs a value after it: finish the rule, e.g. `a {operator} b`"
                ));
            }
        }
        if expects("a name") && KEYWORDS.contains(&found) {
            return Some(format!(
                "`{found}` is a keyword; to use it as a marker name, write it as a string: `\"{found}\"`"
            ));
        }
        if expects("a rule") && previous == Some("=") && (found == "}" || found.is_empty()) {
            return Some(
                "write the joint's rule, e.g. a marker such as `LKNE` or `avg(LASI, RASI)`".into(),
            );
        }
        if expects("a coordinate (`x`, `y`, `z` or `up`)") && previous == Some(".") {
            return Some(
                "a marker name with dots is written as a string, such as `\"R.ASIS\"`; after a point `.` a coordinate follows, such as `LASI.y`".into(),
            );
        }
        if expected == ["`,`", "`)`"]
            && found.starts_with(|c: char| c.is_ascii_alphanumeric() || c == '"')
        {
            return Some("separate the arguments with `,`".into());
        }
        if found.starts_with(|c: char| !c.is_ascii()) {
            return Some(
                "names hold only ASCII letters, digits and `_`; write a marker name with other characters as a string, such as `\"Hüfte\"`".into(),
            );
        }
        if found == "." && next_is_digit {
            return Some("write a digit before the point, such as `0.5`".into());
        }
        if (found.contains('.') || found.contains(':') || found.contains('-'))
            && (expects("a name") || expects("a rule"))
        {
            return Some(
                "a marker name with dots, colons or dashes is written as a string, such as `\"R.ASIS\"`".into(),
            );
        }
        None
    }
}

/// A name written for a joint, made an identifier: `left-knee` ->
/// `left_knee`, `2knee` -> `knee2`. `None` when it already is one, or
/// when nothing of it is a letter.
fn identifier_for(written: &str) -> Option<String> {
    if super::is_plain_name(written) || !written.chars().any(|c| c.is_ascii_alphabetic()) {
        return None;
    }
    let mut out: String = written
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    // Leading digits move to the end, as riggers number joints
    // (`2knee` -> `knee2`).
    let digits = out.len() - out.trim_start_matches(|c: char| c.is_ascii_digit()).len();
    if digits > 0 {
        let (number, rest) = out.split_at(digits);
        out = format!("{}{number}", rest.trim_start_matches('_'));
    }
    let out = out.trim_matches('_').to_string();
    (super::is_plain_name(&out)).then_some(out)
}

/// The first escape in a string token (quotes included) that is not one
/// of `\"`, `\\`, `\n`, `\t`, `\u{HEX}`: its byte offset and text.
fn first_bad_escape(token: &str) -> Option<(usize, String)> {
    let bytes = token.as_bytes();
    let mut i = 1;
    while i + 1 < bytes.len() {
        if bytes[i] != b'\\' {
            i += 1;
            continue;
        }
        let rest = &token[i + 1..];
        let len = match rest.chars().next() {
            Some('"' | '\\' | 'n' | 't') => {
                i += 2;
                continue;
            }
            Some('u') => {
                let digits = rest
                    .strip_prefix("u{")
                    .and_then(|r| r.find('}').map(|end| &r[..end]));
                match digits {
                    Some(d)
                        if (1..=6).contains(&d.len())
                            && d.chars().all(|c| c.is_ascii_hexdigit()) =>
                    {
                        i += 3 + d.len() + 1;
                        continue;
                    }
                    _ => 2,
                }
            }
            Some(c) => 1 + c.len_utf8(),
            None => 1,
        };
        return Some((i, token.get(i..i + len).unwrap_or("\\").to_string()));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_escapes_are_found_and_good_ones_pass() {
        assert_eq!(first_bad_escape(r#""a\qb""#), Some((2, r"\q".to_string())));
        assert_eq!(first_bad_escape(r#""\u{e9}\n\t\"\\""#), None);
        assert_eq!(
            first_bad_escape(r#""\u{zz}""#),
            Some((1, r"\u".to_string()))
        );
    }

    #[test]
    fn joint_names_are_made_identifiers() {
        assert_eq!(identifier_for("left-knee").as_deref(), Some("left_knee"));
        assert_eq!(identifier_for("2knee").as_deref(), Some("knee2"));
        assert_eq!(identifier_for("R.ASIS").as_deref(), Some("R_ASIS"));
        assert_eq!(identifier_for("knee"), None);
        assert_eq!(identifier_for("2"), None);
    }

    #[test]
    fn lists_read_as_sentences() {
        assert_eq!(one_of(&["`=`"]), "`=`");
        assert_eq!(one_of(&["a", "b", "c"]), "a, b or c");
    }

    #[test]
    fn long_tokens_are_shortened() {
        assert_eq!(quoted(&"a".repeat(50)), format!("`{}…`", "a".repeat(40)));
    }
}
