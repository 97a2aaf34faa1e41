//! Recovery after a syntax error: what a broken statement still says.
//!
//! A joint whose head does not parse (`joint root = avg(LASI RASI) {`)
//! keeps its place in the tree: its name, a rule marked broken
//! ([`ast::ExprKind::Error`], holding the names the broken text mentions)
//! and its block. So its children are still parsed and checked, and no
//! later stage reports a follow-up of the one mistake (a skeleton "with no
//! joints", markers "used by no joint", a `remap` of a joint that "does not
//! exist"). A `use` whose path is not quoted keeps its path.

use std::ops::Range;

use super::lexer::{Token, TokenKind, Tokens};
use super::{ast, lower, Level, Parser, ITEM_WORDS, KEYWORDS, STATEMENT_WORDS};

impl<'t> Parser<'t> {
    /// The code tokens from `from` (comments skipped), each with whether
    /// it starts its line.
    fn code_tokens(&self, from: usize) -> impl Iterator<Item = (Token, bool)> + 't {
        let text: &'t str = self.text;
        let mut previous_end: Option<usize> = None;
        Tokens::new(text, from).filter_map(move |token| {
            let line_start = match previous_end {
                Some(end) => text[end..token.range.start].contains(['\n', '\r']),
                None => super::lexer::starts_line(text, token.range.start),
            };
            previous_end = Some(token.range.end);
            match token.kind {
                TokenKind::LineComment | TokenKind::BlockComment { .. } => None,
                _ => Some((token, line_start)),
            }
        })
    }

    /// After a joint head at `start` that does not parse (reported), the
    /// joint as far as it can be read, with its block when the head opens
    /// one; the parser then stands after the joint. `None`, having
    /// consumed nothing, when `start` is no `joint` or no name follows it.
    pub(super) fn broken_joint(
        &mut self,
        start: usize,
        pending: Vec<ast::Comment>,
    ) -> Option<ast::Joint> {
        let mut tokens = self.code_tokens(start);
        let (first, _) = tokens.next()?;
        if first.kind != TokenKind::Word || &self.text[first.range.clone()] != "joint" {
            return None;
        }
        // The head: every token up to the `{` of its block, or else up to
        // a `}` or a line that starts an item or a statement.
        let mut head: Vec<Token> = Vec::new();
        let mut open: Option<Token> = None;
        for (token, line_start) in tokens {
            let word = &self.text[token.range.clone()];
            match token.kind {
                TokenKind::Punct('{') => {
                    open = Some(token);
                    break;
                }
                TokenKind::Punct('}') => break,
                TokenKind::Word
                    if line_start
                        && (ITEM_WORDS.contains(&word) || STATEMENT_WORDS.contains(&word)) =>
                {
                    break
                }
                _ => head.push(token),
            }
        }
        let (name, rest) = self.broken_joint_name(&head)?;
        let (rule_tokens, under) = self.split_under(rest);
        let rule_at = head
            .iter()
            .find(|t| t.kind == TokenKind::Punct('='))
            .map_or(name.span.range().end - self.base, |t| t.range.end);
        let rule = self.poisoned_rule(rule_tokens, rule_at);
        let (comments, docs) = lower::split_docs(pending);
        let head_end = head.last().map_or(first.range.end, |t| t.range.end);
        let mut joint = ast::Joint {
            comments,
            docs,
            name,
            rule,
            under,
            children: Vec::new(),
            orient: None,
            closing_comments: Vec::new(),
            has_block: false,
            span: self.span(start..head_end),
        };
        match open {
            Some(open) => {
                self.pos = open.range.end;
                self.code_end = Some(self.pos);
                let open_span = self.span(open.range);
                let name = joint.name.text.clone();
                let (children, orient, closing, end) = self.joint_block(&name, open_span);
                joint.children = children;
                joint.orient = orient;
                joint.closing_comments = closing;
                joint.has_block = true;
                joint.span = self.span(start..end);
            }
            None => self.skip(start, Level::Statement),
        }
        Some(joint)
    }

    /// The name of a broken joint head (the tokens after `joint`) and the
    /// tokens after it: a name followed by `=`, or the text glued together
    /// before `=` (`left-knee`, `2knee`), or else the first word.
    fn broken_joint_name<'h>(&self, head: &'h [Token]) -> Option<(ast::Name, &'h [Token])> {
        let first = head.first()?;
        let eq = head.iter().position(|t| t.kind == TokenKind::Punct('='));
        if eq == Some(0) {
            return None;
        }
        let mut end = 1;
        while end < eq.unwrap_or(1) && head[end].range.start == head[end - 1].range.end {
            end += 1;
        }
        let range = first.range.start..head[end - 1].range.end;
        let raw = &self.text[range.clone()];
        let (text, quoted) = match first.kind {
            TokenKind::String { terminated: true } if end == 1 => {
                let inside = &raw[1..raw.len() - 1];
                (
                    lower::unescape(inside).unwrap_or_else(|_| inside.to_string()),
                    true,
                )
            }
            TokenKind::Word | TokenKind::Number => (raw.to_string(), false),
            _ if end > 1 => (raw.to_string(), false),
            _ => return None,
        };
        let rest_from = match eq {
            Some(eq) if eq >= end => eq + 1,
            _ => end,
        };
        let name = ast::Name {
            text,
            span: self.span(range),
            quoted,
        };
        Some((name, head.get(rest_from..).unwrap_or_default()))
    }

    /// Splits `under PARENT` off the end of a broken rule's tokens, so that
    /// a joint attached below an inherited one stays there.
    fn split_under<'h>(&self, tokens: &'h [Token]) -> (&'h [Token], Option<ast::Name>) {
        let under = tokens
            .iter()
            .rposition(|t| t.kind == TokenKind::Word && &self.text[t.range.clone()] == "under");
        let Some(at) = under else {
            return (tokens, None);
        };
        let parent = tokens.get(at + 1).and_then(|t| self.name_token(t));
        match parent {
            Some(parent) => (&tokens[..at], Some(parent)),
            None => (tokens, None),
        }
    }

    /// A word or a whole string token as a name.
    fn name_token(&self, token: &Token) -> Option<ast::Name> {
        let raw = &self.text[token.range.clone()];
        match token.kind {
            TokenKind::Word if !KEYWORDS.contains(&raw) => Some(ast::Name {
                text: raw.to_string(),
                span: self.span(token.range.clone()),
                quoted: false,
            }),
            TokenKind::String { terminated: true } => {
                let inside = &raw[1..raw.len() - 1];
                Some(ast::Name {
                    text: lower::unescape(inside).ok()?,
                    span: self.span(token.range.clone()),
                    quoted: true,
                })
            }
            _ => None,
        }
    }

    /// A rule marked broken, spanning `tokens` (or empty at `at`), with the
    /// names they mention: words and strings that are no function name
    /// (before `(`), argument name (before `=`) or coordinate (after `.`).
    pub(super) fn poisoned_rule(&self, tokens: &[Token], at: usize) -> ast::Expr {
        let mut names = Vec::new();
        for (i, token) in tokens.iter().enumerate() {
            let next = tokens.get(i + 1).map(|t| t.kind);
            let after_dot = i > 0 && tokens[i - 1].kind == TokenKind::Punct('.');
            if after_dot || matches!(next, Some(TokenKind::Punct('(' | '='))) {
                continue;
            }
            names.extend(self.name_token(token));
        }
        let range: Range<usize> = match (tokens.first(), tokens.last()) {
            (Some(first), Some(last)) => first.range.start..last.range.end,
            _ => at..at,
        };
        ast::Expr {
            kind: ast::ExprKind::Error { names },
            span: self.span(range),
        }
    }

    /// The rule of a joint head that parsed but whose rule could not be
    /// lowered (an unknown unit, a number out of range; reported): the
    /// tokens after the head's `=`, up to `end`, marked broken.
    pub(super) fn poisoned_rule_in(&self, head: Range<usize>, under: bool) -> ast::Expr {
        let tokens: Vec<Token> = self
            .code_tokens(head.start)
            .map(|(t, _)| t)
            .take_while(|t| t.range.end <= head.end)
            .skip_while(|t| t.kind != TokenKind::Punct('='))
            .skip(1)
            .collect();
        let tokens = match under {
            true => self.split_under(&tokens).0,
            false => &tokens[..],
        };
        self.poisoned_rule(tokens, head.end)
    }

    /// A `use` whose path is not a string (`use std/markersets`,
    /// reported): the path as written, glued up to the first space, so
    /// that what it defines is still found. `None`, having consumed
    /// nothing, when `start` is no such `use`.
    pub(super) fn broken_use(
        &mut self,
        start: usize,
        comments: Vec<ast::Comment>,
    ) -> Option<ast::Use> {
        let path = self.unquoted_path(start)?;
        let text = self.text;
        self.pos = path.end;
        self.code_end = Some(path.end);
        Some(ast::Use {
            comments,
            path: text[path.clone()].to_string(),
            path_span: self.span(path.clone()),
            span: self.span(start..path.end),
        })
    }

    /// The range of the unquoted path of a `use` at `start`: the tokens
    /// glued together after `use` on its line.
    pub(super) fn unquoted_path(&self, start: usize) -> Option<Range<usize>> {
        let mut tokens = self.code_tokens(start);
        let (first, _) = tokens.next()?;
        if first.kind != TokenKind::Word || &self.text[first.range.clone()] != "use" {
            return None;
        }
        let (path_start, line_start) = tokens.next()?;
        if line_start || matches!(path_start.kind, TokenKind::String { .. }) {
            return None;
        }
        let mut end = path_start.range.end;
        for (token, _) in tokens {
            if token.range.start != end || matches!(token.kind, TokenKind::Punct('{' | '}')) {
                break;
            }
            end = token.range.end;
        }
        Some(path_start.range.start..end)
    }
}
