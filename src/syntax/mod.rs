//! The `.skel` front end: text in, [`ast::File`] plus diagnostics out.
//!
//! The grammar is `grammar/skel.pest`, the single source of syntax. Parsing
//! never fails: a file with syntax errors still yields the items that
//! parsed, so later stages can report their problems in the same run.
//!
//! How: the parser runs the grammar one item head or statement at a time
//! and matches the braces of skeleton bodies and joint blocks itself. When
//! a statement does not parse, the error is reported and parsing resumes at
//! the next line that starts a statement (or at the `}` that closes the
//! block), so every broken statement of a file is reported in one run.

pub mod ast;
mod errors;
mod grammar;
mod lexer;
pub mod limits;
mod lower;

use pest::iterators::Pair;
use pest::Parser as _;

use crate::diagnostics::Diagnostic;
use crate::source::{FileId, Span};
use grammar::{Rule, SkelParser};
use lexer::{TokenKind, Tokens};

pub use limits::{MAX_NAME_BYTES, MAX_NESTING};

/// Parses one `.skel` file. Never panics, whatever the text.
///
/// A file nested deeper than [`MAX_NESTING`] is refused before the grammar
/// runs: the tree is empty and the one diagnostic says why.
pub fn parse(file: FileId, text: &str) -> (ast::File, Vec<Diagnostic>) {
    if let Err(diagnostic) = limits::check_nesting(file, text, 0) {
        return (
            ast::File {
                file,
                docs: Vec::new(),
                items: Vec::new(),
                trailing_comments: Vec::new(),
            },
            vec![diagnostic],
        );
    }
    Parser::new(file, text, 0).file()
}

/// Parses a lone rule expression, as found in an XML `rule="..."`
/// attribute. `offset` is the byte offset of `text` within the file, so
/// that spans point into the file. Comments in the rule are dropped.
pub fn parse_expr(file: FileId, text: &str, offset: usize) -> Result<ast::Expr, Vec<Diagnostic>> {
    limits::check_nesting(file, text, offset).map_err(|d| vec![d])?;
    let mut parser = Parser::new(file, text, offset);
    let expr = match SkelParser::parse(Rule::expr_only, text) {
        Ok(mut pairs) => pairs
            .next()
            .and_then(|only| lower::code(only).find(|p| p.as_rule() == Rule::expr))
            .and_then(|expr| parser.expr(0, expr, 0).ok()),
        Err(error) => {
            let diagnostic = parser.syntax_error(error, 0, errors::Context::Rule);
            parser.diagnostics.push(diagnostic);
            None
        }
    };
    match expr {
        Some(expr) if parser.diagnostics.is_empty() => Ok(expr),
        _ => Err(parser.diagnostics),
    }
}

/// Where a skipped, broken piece of text may end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Level {
    Item,
    Statement,
}

const ITEM_WORDS: &[&str] = &["use", "markerset", "skeleton"];
const STATEMENT_WORDS: &[&str] = &["joint", "up", "allow", "remove", "remap"];

/// The state of one parse: where it is, and what it has reported.
struct Parser<'t> {
    file: FileId,
    text: &'t str,
    /// Added to every span (the rule's offset inside an XML file).
    base: usize,
    pos: usize,
    /// The end of the last code token consumed, to tell whether a comment
    /// trails code on its line.
    code_end: Option<usize>,
    diagnostics: Vec<Diagnostic>,
    /// Set once an unterminated `/*` has been reported: it ate the rest of
    /// the file, so the blocks it left open are not reported again.
    swallowed_to_end: std::cell::Cell<bool>,
}

impl<'t> Parser<'t> {
    fn new(file: FileId, text: &'t str, base: usize) -> Parser<'t> {
        Parser {
            file,
            text,
            base,
            pos: 0,
            code_end: None,
            diagnostics: Vec::new(),
            swallowed_to_end: std::cell::Cell::new(false),
        }
    }

    fn span(&self, range: std::ops::Range<usize>) -> Span {
        Span::new(self.file, self.base + range.start..self.base + range.end)
    }

    fn at_end(&self) -> bool {
        self.pos >= self.text.len()
    }

    fn at_char(&self, c: char) -> bool {
        self.text[self.pos..].starts_with(c)
    }

    /// Runs one grammar rule at the current position and, on success,
    /// moves past what it matched. The pair's positions are relative to the
    /// returned offset.
    #[allow(clippy::result_large_err)]
    fn run(&mut self, rule: Rule) -> Result<(usize, Pair<'t, Rule>), pest::error::Error<Rule>> {
        let start = self.pos;
        let text: &'t str = self.text;
        let mut pairs = SkelParser::parse(rule, &text[start..])?;
        match pairs.next() {
            Some(pair) => {
                // pest skips trivia before an optional part even when the
                // part is absent, so the pair may end after comments that
                // belong to what follows: resume after its last code token.
                self.pos = start + lower::code_end(&pair);
                self.code_end = Some(self.pos);
                Ok((start, pair))
            }
            // A rule always yields its own pair; this arm only keeps the
            // parser total.
            None => Err(pest::error::Error::new_from_pos(
                pest::error::ErrorVariant::ParsingError {
                    positives: vec![rule],
                    negatives: Vec::new(),
                },
                pest::Position::from_start(&text[start..]),
            )),
        }
    }

    /// Reads the whitespace and comments at the current position.
    fn trivia(&mut self) -> Vec<ast::Comment> {
        let start = self.pos;
        let text: &'t str = self.text;
        let Ok(mut pairs) = SkelParser::parse(Rule::trivia, &text[start..]) else {
            return Vec::new();
        };
        let Some(trivia) = pairs.next() else {
            return Vec::new();
        };
        self.pos = start + trivia.as_span().end();
        trivia
            .into_inner()
            .map(|comment| {
                let range = start + comment.as_span().start()..start + comment.as_span().end();
                let trailing = self
                    .code_end
                    .is_some_and(|end| !text[end..range.start].contains(['\n', '\r']));
                lower::comment(comment.as_str(), self.span(range), trailing)
            })
            .collect()
    }

    /// The whole file, item by item.
    fn file(mut self) -> (ast::File, Vec<Diagnostic>) {
        if self.text.starts_with('\u{feff}') {
            self.pos = '\u{feff}'.len_utf8();
        }
        let mut file = ast::File {
            file: self.file,
            docs: Vec::new(),
            items: Vec::new(),
            trailing_comments: Vec::new(),
        };
        let mut pending = self.trivia();
        let file_docs = pending
            .iter()
            .take_while(|c| lower::is_file_doc(&c.text))
            .count();
        file.docs = pending
            .drain(..file_docs)
            .map(|c| lower::doc_text(&c.text, "//!"))
            .collect();
        loop {
            if self.at_end() {
                file.trailing_comments = pending;
                break;
            }
            let start = self.pos;
            match self.run(Rule::item_head) {
                Ok((offset, head)) => {
                    if let Some(item) = self.item(offset, head, pending) {
                        file.items.push(item);
                    }
                }
                Err(error) => {
                    let diagnostic = self.syntax_error(error, start, errors::Context::Item);
                    self.diagnostics.push(diagnostic);
                    self.skip(start, Level::Item);
                }
            }
            pending = self.trivia();
        }
        (file, self.diagnostics)
    }

    /// One item, from its parsed head (a whole `use` or `markerset`, or a
    /// skeleton up to its `{`).
    fn item(
        &mut self,
        offset: usize,
        head: Pair<'t, Rule>,
        comments: Vec<ast::Comment>,
    ) -> Option<ast::Item> {
        let inner = lower::code(head).next()?;
        match inner.as_rule() {
            Rule::use_item => Some(ast::Item::Use(self.use_item(offset, inner, comments))),
            Rule::markerset_item => Some(ast::Item::MarkerSet(
                self.markerset(offset, inner, comments),
            )),
            Rule::skeleton_head => {
                Some(ast::Item::Skeleton(self.skeleton(offset, inner, comments)))
            }
            _ => None,
        }
    }

    fn skeleton(
        &mut self,
        offset: usize,
        head: Pair<'t, Rule>,
        comments: Vec<ast::Comment>,
    ) -> ast::Skeleton {
        let (mut comments, docs) = lower::split_docs(comments);
        comments.extend(self.comments_within(offset, &head));
        let head_start = offset + head.as_span().start();
        let mut names = Vec::new();
        let mut open = head_start..head_start;
        let mut after = Rule::kw_skeleton;
        let mut markerset = None;
        let mut extends = None;
        for part in lower::code(head) {
            match part.as_rule() {
                Rule::name => {
                    let name = self.name(offset, part);
                    match after {
                        Rule::colon => markerset = Some(name),
                        Rule::kw_extends => extends = Some(name),
                        _ => names.push(name),
                    }
                }
                Rule::lbrace => {
                    open = offset + part.as_span().start()..offset + part.as_span().end()
                }
                rule => after = rule,
            }
        }
        let name = names.into_iter().next().unwrap_or_else(|| ast::Name {
            text: String::new(),
            span: self.span(head_start..head_start),
            quoted: false,
        });
        let open = self.span(open);
        let (body, closing_comments, end) = self.skeleton_body(&name.text, open);
        ast::Skeleton {
            comments,
            docs,
            name,
            markerset,
            extends,
            body,
            closing_comments,
            span: self.span(head_start..end),
        }
    }

    /// Statements up to the `}` that closes a skeleton; returns them, the
    /// comments before the `}`, and where the skeleton ends.
    fn skeleton_body(
        &mut self,
        name: &str,
        open: Span,
    ) -> (Vec<ast::Statement>, Vec<ast::Comment>, usize) {
        let mut body = Vec::new();
        loop {
            let pending = self.trivia();
            if let Some(end) = self.block_end(errors::Context::Skeleton(name), open) {
                return (body, pending, end);
            }
            let start = self.pos;
            match self.run(Rule::statement) {
                Ok((offset, statement)) => {
                    if let Some(statement) = self.statement(offset, statement, pending) {
                        body.push(statement);
                    }
                }
                Err(error) => {
                    let diagnostic =
                        self.syntax_error(error, start, errors::Context::Skeleton(name));
                    self.diagnostics.push(diagnostic);
                    self.skip(start, Level::Statement);
                }
            }
        }
    }

    /// At the end of a block: consumes its `}` and returns where the block
    /// ends. At the end of the file, or at a line that starts a new item
    /// (a forgotten `}`), reports the unclosed block and returns without
    /// consuming anything.
    fn block_end(&mut self, context: errors::Context<'_>, open: Span) -> Option<usize> {
        if self.at_char('}') {
            self.pos += 1;
            self.code_end = Some(self.pos);
            return Some(self.pos);
        }
        let next_item = Tokens::new(self.text, self.pos).next().filter(|t| {
            t.kind == TokenKind::Word
                && ITEM_WORDS.contains(&&self.text[t.range.clone()])
                && lexer::starts_line(self.text, t.range.start)
        });
        if self.at_end() && self.swallowed_to_end.get() {
            return Some(self.pos);
        }
        if self.at_end() || next_item.is_some() {
            let diagnostic = self.unclosed_block(context, open);
            self.diagnostics.push(diagnostic);
            return Some(self.code_end.unwrap_or(self.pos));
        }
        None
    }

    fn statement(
        &mut self,
        offset: usize,
        statement: Pair<'t, Rule>,
        comments: Vec<ast::Comment>,
    ) -> Option<ast::Statement> {
        let inner = lower::code(statement).next()?;
        if inner.as_rule() == Rule::joint_head {
            return self
                .joint(offset, inner, comments)
                .map(ast::Statement::Joint);
        }
        let mut comments = comments;
        comments.extend(self.comments_within(offset, &inner));
        let span = self.span(offset + inner.as_span().start()..offset + lower::code_end(&inner));
        let rule = inner.as_rule();
        let mut parts = lower::code(inner);
        let _keyword = parts.next();
        match rule {
            Rule::up_stmt => {
                let axis = parts.find(|p| p.as_rule() == Rule::axis)?;
                let axis_span =
                    self.span(offset + axis.as_span().start()..offset + axis.as_span().end());
                let axis = match axis.as_str() {
                    "x" => ast::Axis::X,
                    "z" => ast::Axis::Z,
                    _ => ast::Axis::Y,
                };
                Some(ast::Statement::Up {
                    comments,
                    axis,
                    axis_span,
                    span,
                })
            }
            Rule::allow_stmt => {
                let lint = self.ident(offset, parts.next()?);
                Some(ast::Statement::Allow {
                    comments,
                    lint,
                    span,
                })
            }
            Rule::remove_stmt => {
                let name = self.name(offset, parts.next()?);
                Some(ast::Statement::Remove {
                    comments,
                    name,
                    span,
                })
            }
            Rule::remap_stmt => {
                let name = self.name(offset, parts.next()?);
                let expr = parts.find(|p| p.as_rule() == Rule::expr)?;
                let rule = self.expr(offset, expr, 0).ok()?;
                Some(ast::Statement::Remap {
                    comments,
                    name,
                    rule,
                    span,
                })
            }
            _ => None,
        }
    }

    /// A joint from its parsed head, with its block if one follows. A
    /// joint whose rule could not be read is dropped (its block is still
    /// read, so that errors in it are reported).
    fn joint(
        &mut self,
        offset: usize,
        head: Pair<'t, Rule>,
        comments: Vec<ast::Comment>,
    ) -> Option<ast::Joint> {
        let (mut comments, docs) = lower::split_docs(comments);
        comments.extend(self.comments_within(offset, &head));
        let head_range = offset + head.as_span().start()..offset + lower::code_end(&head);
        let mut name = None;
        let mut under = None;
        let mut rule = None;
        for part in lower::code(head) {
            match part.as_rule() {
                Rule::name if name.is_none() => name = Some(self.name(offset, part)),
                Rule::name => under = Some(self.name(offset, part)),
                Rule::expr => rule = Some(self.expr(offset, part, 0)),
                _ => {}
            }
        }
        let name = name?;
        let mut end = head_range.end;
        let mut children = Vec::new();
        let mut closing_comments = Vec::new();
        let mut has_block = false;
        let (saved_pos, saved_code_end) = (self.pos, self.code_end);
        let between = self.trivia();
        if self.at_char('{') {
            let open = self.span(self.pos..self.pos + 1);
            self.pos += 1;
            self.code_end = Some(self.pos);
            // Comments between the rule and `{` move before the joint.
            comments.extend(between.into_iter().map(|c| ast::Comment {
                trailing: false,
                ..c
            }));
            has_block = true;
            (children, closing_comments, end) = self.joint_block(&name.text, open);
        } else {
            // No block: the comments belong to whatever comes next.
            (self.pos, self.code_end) = (saved_pos, saved_code_end);
        }
        Some(ast::Joint {
            comments,
            docs,
            rule: rule?.ok()?,
            name,
            under,
            children,
            closing_comments,
            has_block,
            span: self.span(head_range.start..end),
        })
    }

    fn joint_block(
        &mut self,
        name: &str,
        open: Span,
    ) -> (Vec<ast::Joint>, Vec<ast::Comment>, usize) {
        let mut children = Vec::new();
        loop {
            let pending = self.trivia();
            if let Some(end) = self.block_end(errors::Context::Joint(name), open) {
                return (children, pending, end);
            }
            let start = self.pos;
            match self.run(Rule::joint_head) {
                Ok((offset, head)) => {
                    if let Some(joint) = self.joint(offset, head, pending) {
                        children.push(joint);
                    }
                }
                Err(error) => {
                    let diagnostic = self.syntax_error(error, start, errors::Context::Joint(name));
                    self.diagnostics.push(diagnostic);
                    self.skip(start, Level::Statement);
                }
            }
        }
    }

    /// Skips a broken item or statement that starts at `from`: up to the
    /// next line that starts an item (or statement) outside any braces the
    /// broken text opened, or up to a `}` that closes the enclosing block.
    /// Comments on the lines just before the resumption point are kept for
    /// what follows. Always moves past at least one token.
    fn skip(&mut self, from: usize, level: Level) {
        let text = self.text;
        let mut depth = 0usize;
        let mut resume_at_comment: Option<usize> = None;
        let mut first = true;
        for token in Tokens::new(text, from) {
            let line_start = lexer::starts_line(text, token.range.start);
            if matches!(
                token.kind,
                TokenKind::LineComment | TokenKind::BlockComment { .. }
            ) {
                if line_start && !first && resume_at_comment.is_none() {
                    resume_at_comment = Some(token.range.start);
                }
                first = false;
                continue;
            }
            if !first {
                let word = &text[token.range.clone()];
                // A line that starts an item ends any broken text, even
                // inside braces it left open.
                let stops = match token.kind {
                    TokenKind::Punct('}') => depth == 0 && level == Level::Statement,
                    TokenKind::Word if line_start => {
                        ITEM_WORDS.contains(&word)
                            || (depth == 0
                                && level == Level::Statement
                                && STATEMENT_WORDS.contains(&word))
                    }
                    _ => false,
                };
                if stops {
                    self.pos = resume_at_comment.unwrap_or(token.range.start);
                    return;
                }
            }
            first = false;
            resume_at_comment = None;
            match token.kind {
                TokenKind::Punct('{') => depth += 1,
                TokenKind::Punct('}') => depth = depth.saturating_sub(1),
                _ => {}
            }
            self.code_end = Some(token.range.end);
        }
        self.pos = text.len();
    }
}
