//! A fast path for the statement nearly every line of a skeleton is: a
//! well-formed joint head (`joint NAME = RULE [under NAME]`).
//!
//! pest spends about 850 instructions per byte on such a head (implicit
//! whitespace and comment attempts at every token, rule bookkeeping, pairs;
//! see docs/performance.md). This reader builds the same tree directly from
//! the bytes, but only for heads it is sure of: at anything outside the
//! plain case (a comment inside the head, an escape in a string, a keyword
//! where a name belongs, an unknown unit, a deeply nested rule, any error
//! at all) it gives up, consuming nothing, and the grammar runs as before.
//! So `grammar/skel.pest` still decides what is valid, and every error
//! message and every recovery comes from it; tests check that both paths
//! build the same tree and the same diagnostics.
//!
//! What it accepts is the grammar's `joint_head` read as PEG reads it:
//! tokens separated by `" " | "\t" | NEWLINE`, ordered choice, greedy
//! repetition and the `!kw_else` / `!dot` / `!lparen` guards. Arithmetic
//! (an operator after a value, a `(` or a unary `-` before one) is left to
//! the grammar.

use std::ops::Range;

use super::{ast, lexer};
use super::{KEYWORDS, MAX_NAME_BYTES};
use crate::source::{FileId, Span};

/// How many alternatives, components and calls one rule may hold on the
/// fast path. The nesting depth the lowering checks against
/// [`super::MAX_NESTING`] never exceeds this count, so a rule within it is
/// never too deep; a longer rule goes to the grammar (which also reports
/// the limit).
const BUDGET: usize = 64;

/// A joint head read on the fast path.
pub(super) struct JointHead {
    pub name: ast::Name,
    pub rule: ast::Expr,
    pub under: Option<ast::Name>,
    /// Where the head's last token ends (relative to the text).
    pub end: usize,
}

/// Reads a joint head at `start` (after the trivia before it), or `None`
/// when the grammar must decide. `base` is added to every span.
pub(super) fn joint_head(file: FileId, text: &str, base: usize, start: usize) -> Option<JointHead> {
    let mut reader = Reader {
        text,
        bytes: text.as_bytes(),
        file,
        base,
        pos: start,
        end: start,
        budget: BUDGET,
    };
    reader.joint_head()
}

struct Reader<'t> {
    text: &'t str,
    bytes: &'t [u8],
    file: FileId,
    base: usize,
    /// Where reading goes on.
    pos: usize,
    /// Where the last token consumed ends.
    end: usize,
    /// What is left of [`BUDGET`].
    budget: usize,
}

fn is_ident_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

fn is_ident_start(b: u8) -> bool {
    b.is_ascii_alphabetic() || b == b'_'
}

impl<'t> Reader<'t> {
    fn span(&self, range: Range<usize>) -> Span {
        Span::new(self.file, self.base + range.start..self.base + range.end)
    }

    fn byte(&self, at: usize) -> Option<u8> {
        self.bytes.get(at).copied()
    }

    /// The run of identifier characters at `at` (empty when none starts
    /// there).
    fn word(&self, at: usize) -> &'t str {
        let text: &'t str = self.text;
        let len = self
            .bytes
            .get(at..)
            .unwrap_or_default()
            .iter()
            .take_while(|&&b| is_ident_byte(b))
            .count();
        text.get(at..at + len).unwrap_or_default()
    }

    /// Where the next code starts after the whitespace and comments at
    /// `pos` (what pest skips between two tokens), and whether a comment
    /// was crossed. `None` for an unterminated block comment.
    fn next_code(&self) -> Option<(usize, bool)> {
        let mut i = self.pos;
        let mut comment = false;
        loop {
            match (self.byte(i), self.byte(i + 1)) {
                (Some(b' ' | b'\t' | b'\n' | b'\r'), _) => {
                    i = lexer::blank_end(self.bytes, i, |b| {
                        matches!(b, b' ' | b'\t' | b'\n' | b'\r')
                    });
                }
                (Some(b'/'), Some(b'/')) => {
                    comment = true;
                    i += self.bytes[i..]
                        .iter()
                        .position(|&b| b == b'\n' || b == b'\r')
                        .unwrap_or(self.bytes.len() - i);
                }
                (Some(b'/'), Some(b'*')) => {
                    comment = true;
                    i = i + 2 + self.text.get(i + 2..)?.find("*/")? + 2;
                }
                _ => return Some((i, comment)),
            }
        }
    }

    /// Moves to the next token, which is part of the head: gives up when
    /// a comment stands before it (the tree would have to carry it).
    fn advance(&mut self) -> Option<usize> {
        match self.next_code()? {
            (at, false) => {
                self.pos = at;
                Some(at)
            }
            (_, true) => None,
        }
    }

    /// Consumes `range` as a token.
    fn take(&mut self, range: &Range<usize>) {
        self.pos = range.end;
        self.end = range.end;
    }

    fn spend(&mut self) -> Option<()> {
        self.budget = self.budget.checked_sub(1)?;
        Some(())
    }

    fn joint_head(&mut self) -> Option<JointHead> {
        let keyword = self.pos..self.pos + self.word(self.pos).len();
        if &self.text[keyword.clone()] != "joint" {
            return None;
        }
        self.take(&keyword);
        self.advance()?;
        let name = self.name()?;
        let at = self.advance()?;
        if self.byte(at) != Some(b'=') {
            return None;
        }
        self.take(&(at..at + 1));
        self.advance()?;
        let rule = self.expr()?;
        let mut under = None;
        let (at, comment) = self.next_code()?;
        if self.word(at) == "under" {
            if comment {
                return None;
            }
            self.take(&(at..at + "under".len()));
            self.advance()?;
            // Without a name after it, `under` is not part of the head;
            // the grammar knows what to say about it.
            under = Some(self.name()?);
        }
        Some(JointHead {
            name,
            rule,
            under,
            end: self.end,
        })
    }

    /// An identifier that is not a keyword, at `pos`.
    fn ident(&mut self) -> Option<ast::Name> {
        let at = self.pos;
        let word = self.word(at);
        if !self.byte(at).is_some_and(is_ident_start)
            || KEYWORDS.contains(&word)
            || word.len() > MAX_NAME_BYTES
        {
            return None;
        }
        let range = at..at + word.len();
        self.take(&range);
        Some(ast::Name {
            text: word.to_string(),
            span: self.span(range),
            quoted: false,
        })
    }

    /// An identifier, or a string without escapes.
    fn name(&mut self) -> Option<ast::Name> {
        if self.byte(self.pos) != Some(b'"') {
            return self.ident();
        }
        let start = self.pos;
        let inner = start + 1;
        let len = self.bytes[inner..]
            .iter()
            .position(|&b| matches!(b, b'"' | b'\\' | b'\n' | b'\r'))?;
        if self.byte(inner + len) != Some(b'"') || len > MAX_NAME_BYTES {
            return None;
        }
        let range = start..inner + len + 1;
        self.take(&range);
        Some(ast::Name {
            text: self.text.get(inner..inner + len)?.to_string(),
            span: self.span(range),
            quoted: true,
        })
    }

    /// `expr = { alternative ~ (kw_else ~ alternative)* ~ !kw_else }`,
    /// folded from the right as the lowering does.
    fn expr(&mut self) -> Option<ast::Expr> {
        let first = self.alternative()?;
        // Most rules have one alternative: no list for them.
        let mut alternatives = Vec::new();
        loop {
            let (at, comment) = self.next_code()?;
            if self.word(at) != "else" {
                break;
            }
            if comment {
                return None;
            }
            self.take(&(at..at + "else".len()));
            self.advance()?;
            alternatives.push(self.alternative()?);
        }
        if alternatives.is_empty() {
            return Some(first);
        }
        alternatives.insert(0, first);
        ast::Expr::else_chain(alternatives)
    }

    /// `alternative = { primary ~ (dot ~ component)* ~ !dot }`.
    fn alternative(&mut self) -> Option<ast::Expr> {
        self.spend()?;
        let mut expr = self.primary()?;
        loop {
            let (at, comment) = self.next_code()?;
            // An operator after the value: the grammar reads arithmetic.
            if matches!(self.byte(at), Some(b'+' | b'-' | b'*' | b'/')) {
                return None;
            }
            if self.byte(at) != Some(b'.') {
                return Some(expr);
            }
            if comment {
                return None;
            }
            self.take(&(at..at + 1));
            let at = self.advance()?;
            let component = ast::Component::from_word(self.word(at))?;
            self.spend()?;
            let range = at..at + self.word(at).len();
            self.take(&range);
            let component_span = self.span(range);
            expr = ast::Expr {
                span: expr.span.to(component_span),
                kind: ast::ExprKind::Component {
                    point: Box::new(expr),
                    component,
                    component_span,
                },
            };
        }
    }

    /// `primary = _{ call | number_lit | name ~ !lparen }`.
    fn primary(&mut self) -> Option<ast::Expr> {
        let at = self.pos;
        match self.byte(at)? {
            b'-' | b'0'..=b'9' => return self.number(),
            b'"' => {}
            b if is_ident_start(b) => {}
            _ => return None,
        }
        let name = self.name()?;
        let (next, comment) = self.next_code()?;
        if self.byte(next) != Some(b'(') {
            return Some(ast::Expr {
                span: name.span,
                kind: ast::ExprKind::Name(name),
            });
        }
        // A string before `(` is no call and no name: an error.
        if comment || name.quoted {
            return None;
        }
        self.call(name, next)
    }

    /// `call = { ident ~ lparen ~ (arg ~ (comma ~ arg)* ~ comma?)? ~ rparen }`
    /// from its `(` on.
    fn call(&mut self, function: ast::Name, open: usize) -> Option<ast::Expr> {
        self.spend()?;
        self.take(&(open..open + 1));
        let mut args = Vec::new();
        let mut at = self.advance()?;
        while self.byte(at) != Some(b')') {
            args.push(self.arg()?);
            at = self.advance()?;
            match self.byte(at) {
                Some(b',') => {
                    self.take(&(at..at + 1));
                    at = self.advance()?;
                }
                Some(b')') => {}
                _ => return None,
            }
        }
        self.take(&(at..at + 1));
        let span = function.span.to(self.span(open..at + 1));
        Some(ast::Expr {
            span,
            kind: ast::ExprKind::Call { function, args },
        })
    }

    /// `arg = { (ident ~ eq)? ~ expr }`.
    fn arg(&mut self) -> Option<ast::Arg> {
        let start = self.pos;
        let word = self.word(start);
        let mut name = None;
        if self.byte(start).is_some_and(is_ident_start) && !KEYWORDS.contains(&word) {
            let saved = (self.pos, self.end);
            let ident = self.ident()?;
            match self.next_code()? {
                (at, false) if self.byte(at) == Some(b'=') => {
                    self.take(&(at..at + 1));
                    self.advance()?;
                    name = Some(ident);
                }
                (at, true) if self.byte(at) == Some(b'=') => return None,
                // Not named: the identifier starts the value.
                _ => (self.pos, self.end) = saved,
            }
        }
        let value = self.expr()?;
        Some(ast::Arg {
            span: self.span(start..self.end),
            name,
            value,
        })
    }

    /// `number_lit = ${ number ~ unit_suffix? }`, for a finite number with
    /// a known unit (the others are reported by the lowering).
    fn number(&mut self) -> Option<ast::Expr> {
        let start = self.pos;
        let digits = |from: usize| {
            self.bytes
                .get(from..)
                .unwrap_or_default()
                .iter()
                .take_while(|b| b.is_ascii_digit())
                .count()
        };
        let mut i = start + usize::from(self.byte(start) == Some(b'-'));
        let whole = digits(i);
        if whole == 0 {
            return None;
        }
        i += whole;
        if self.byte(i) == Some(b'.') && digits(i + 1) > 0 {
            i += 1 + digits(i + 1);
        }
        if matches!(self.byte(i), Some(b'e' | b'E')) {
            let sign = usize::from(matches!(self.byte(i + 1), Some(b'+' | b'-')));
            let exponent = digits(i + 1 + sign);
            if exponent > 0 {
                i += 1 + sign + exponent;
            }
        }
        let number_end = i;
        let unit = if self.byte(i).is_some_and(is_ident_start) {
            self.word(i)
        } else {
            ""
        };
        let text = self.text.get(start..number_end)?.to_string();
        let value = text.parse::<f64>().ok().filter(|v| v.is_finite())?;
        let range = start..number_end + unit.len();
        self.take(&range);
        let span = self.span(range);
        let kind = match unit {
            "" => ast::ExprKind::Number { value, text },
            "deg" => ast::ExprKind::Degrees { value, text },
            "mm" => ast::ExprKind::Length {
                value,
                text,
                unit: ast::Unit::Mm,
            },
            "cm" => ast::ExprKind::Length {
                value,
                text,
                unit: ast::Unit::Cm,
            },
            "m" => ast::ExprKind::Length {
                value,
                text,
                unit: ast::Unit::M,
            },
            _ => return None,
        };
        Some(ast::Expr { kind, span })
    }
}

#[cfg(test)]
mod tests {
    use super::super::parse_with;
    use super::*;

    /// Parses `text` with and without the fast path; both must give the
    /// same tree and the same diagnostics.
    fn same_either_way(text: &str) {
        let fast = parse_with(FileId(0), text, true);
        let grammar = parse_with(FileId(0), text, false);
        assert_eq!(fast.0, grammar.0, "tree of:\n{text}");
        assert_eq!(fast.1, grammar.1, "diagnostics of:\n{text}");
    }

    /// Heads the fast path reads itself.
    const PLAIN: &[&str] = &[
        "joint a = LKNE",
        "joint a=b",
        "joint a = avg(M1, M2, M3)",
        "joint a = lerp(p, m, 0.3)",
        "joint a = offset(p, y = -20mm)",
        "joint a = collinear(root, e, at = M1.up)",
        "joint a = point(x = p.x, y = M2.y, z = 5cm)",
        "joint a = avg(M1, e) else M2",
        "joint a = x else y else z.x",
        "joint \"R.ASIS\" = \"L.KNE\" under b",
        "joint a = \"Hüfte\"",
        "joint a = f(a,)",
        "joint a = f()",
        "joint a = f (x)",
        "joint a = 1e5",
        "joint a = -3.5e-2m",
        "joint a = 2E+3cm",
        "joint a = 3.x",
        "joint a = 1.5.x",
        "joint a = b\n  .\n  x",
        "joint a = b\r\n.x",
        "joint a = b\tunder\tc",
        "joint upper = elsewhere",
        "joint a = b elsewhere",
        "joint a = 3 mm",
        "joint a = b // the knee",
        "joint a = b under c /* c */",
        "joint a = b é",
        "joint a = b\u{c}",
        "joint a = b;",
        "joint a = b\u{feff}.x",
        "joint a = f.origin",
        "joint a = lerp(a, b, 30deg)",
    ];

    /// Heads the fast path leaves to the grammar.
    const LEFT_TO_THE_GRAMMAR: &[&str] = &[
        "joint a = b under",
        "joint a = b under {",
        "joint a = b under under",
        "joint a = b /* c */ under d",
        "joint a = f(/* c */ x)",
        "joint a = f(x // c\n)",
        "joint a = b // c\n.x",
        "joint a = b\n// c\nelse d",
        "joint a = \"a\\\"b\"",
        "joint a = \"ab",
        "joint a = 3km",
        "joint a = 3MM",
        "joint a = 1e999",
        "joint a = 1e+",
        "joint a = -x",
        "joint a = .5",
        "joint a = b.",
        "joint a = b.xy",
        "joint a = b.w",
        "joint a = b else",
        "joint a = b else else c",
        "joint a = up",
        "joint a = f(up = 1)",
        "joint a = f(x == 1)",
        "joint a = f(x = y = z)",
        "joint a = f(a b)",
        "joint a = f(a, , b)",
        "joint a = f(,)",
        "joint a = f(a",
        "joint a = \"s\"(x)",
        "joint a = /* c */ b",
        "joint joint = x",
        "joint a b",
        "joint a =",
        "joint = b",
        "joint a = b /* open",
        "joint a = b + c",
        "joint a = b - 3mm",
        "joint a = b -3mm",
        "joint a = f(b * 2)",
        "joint a = (b)",
        "joint a = (b else c).x",
        "joint a = - b",
        "joint a = b / c",
        "joint a = b /",
    ];

    fn contexts(head: &str) -> Vec<String> {
        vec![
            format!("skeleton s {{\n    {head}\n}}\n"),
            format!("skeleton s {{\n    {head}\n    joint z = q\n}}\n"),
            format!("skeleton s {{\n    /// docs\n    {head} {{\n        joint c = M\n    }}\n}}\n"),
            format!(
                "skeleton s {{\n    joint r = M {{\n        // before\n        {head}\n        joint z = q under r\n    }}\n}}\n"
            ),
            format!("skeleton s {{ {head} }}"),
        ]
    }

    #[test]
    fn both_paths_agree_on_every_head() {
        for head in PLAIN.iter().chain(LEFT_TO_THE_GRAMMAR) {
            for text in contexts(head) {
                same_either_way(&text);
            }
        }
        let deep = format!("joint a = {}x{}", "f(".repeat(70), ")".repeat(70));
        let long_else = format!("joint a = {}b", "a else ".repeat(300));
        let long_name = format!("joint {} = b", "n".repeat(MAX_NAME_BYTES + 1));
        for head in [deep, long_else, long_name] {
            for text in contexts(&head) {
                same_either_way(&text);
            }
        }
    }

    /// The agreement above is only worth something if the fast path does
    /// read the plain heads, and gives up on the others.
    #[test]
    fn the_fast_path_reads_plain_heads_only() {
        for head in PLAIN {
            assert!(joint_head(FileId(0), head, 0, 0).is_some(), "{head}");
        }
        for head in LEFT_TO_THE_GRAMMAR {
            assert!(joint_head(FileId(0), head, 0, 0).is_none(), "{head}");
        }
    }

    #[test]
    fn both_paths_agree_on_the_fixtures_and_real_skeletons() {
        let root = env!("CARGO_MANIFEST_DIR");
        let mut files = Vec::new();
        for dir in ["tests/fixtures/syntax", "std-skeletons"] {
            let entries = std::fs::read_dir(format!("{root}/{dir}"))
                .into_iter()
                .flatten();
            files.extend(entries.flatten().map(|e| e.path()));
        }
        let cases = std::fs::read_dir(format!("{root}/tests/diagnostics"))
            .into_iter()
            .flatten();
        for case in cases.flatten() {
            let entries = std::fs::read_dir(case.path()).into_iter().flatten();
            files.extend(entries.flatten().map(|e| e.path()));
        }
        let mut checked = 0;
        for path in files {
            if path.extension().is_some_and(|e| e == "skel") {
                if let Ok(text) = std::fs::read_to_string(&path) {
                    same_either_way(&text);
                    checked += 1;
                }
            }
        }
        assert!(checked > 20, "only {checked} files found");
    }
}
