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
//! A skeleton whose head does not parse still has its body read for
//! errors.

pub mod ast;
mod braces;
mod errors;
mod fast;
mod grammar;
mod lexer;
pub mod limits;
mod lower;
mod recover;

use pest::iterators::Pair;
use pest::Parser as _;

use crate::diagnostics::Diagnostic;
use crate::source::{FileId, Span};
use grammar::{Rule, SkelParser};
use lexer::{TokenKind, Tokens};

pub use limits::{MAX_NAME_BYTES, MAX_NESTING, MAX_STRING_BYTES};

/// The `.skel` keywords: names that cannot be written bare (the grammar's
/// `keyword` rule; a test keeps the two equal).
pub const KEYWORDS: &[&str] = &[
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
    "orient",
    "param",
    "let",
];

/// Whether a name can be written without quotes: an identifier that is
/// not a keyword. Anything else is written as a string (`"R.ASIS"`).
pub fn is_plain_name(text: &str) -> bool {
    let mut chars = text.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !KEYWORDS.contains(&text)
}

/// Parses one `.skel` file. Never panics, whatever the text.
///
/// A file nested deeper than [`MAX_NESTING`] is refused before the grammar
/// runs: the tree is empty and the one diagnostic says why.
pub fn parse(file: FileId, text: &str) -> (ast::File, Vec<Diagnostic>) {
    parse_with(file, text, true)
}

/// [`parse`], with the fast path for joint heads on or off.
fn parse_with(file: FileId, text: &str, fast: bool) -> (ast::File, Vec<Diagnostic>) {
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
    let mut parser = Parser::new(file, text, 0);
    parser.fast = fast;
    let (tree, diagnostics, brace_noticed) = parser.file();
    match brace_noticed {
        Some(noticed) => with_missing_brace(file, text, fast, tree, diagnostics, noticed),
        None => (tree, diagnostics),
    }
}

/// After the parser noticed a brace problem at `noticed` (a block still
/// open at the end of the file or at the next item, or a `}` that closes
/// nothing): when the indentation shows where a brace is missing, that
/// diagnostic is replaced by one that points there, and the file is
/// parsed again with the brace written in, so that the tree is the one
/// the author meant and its checks raise no follow-ups. The second parse
/// is kept only when it has fewer errors.
fn with_missing_brace(
    file: FileId,
    text: &str,
    fast: bool,
    tree: ast::File,
    mut diagnostics: Vec<Diagnostic>,
    noticed: Span,
) -> (ast::File, Vec<Diagnostic>) {
    let Some(missing) = braces::locate(text) else {
        return (tree, diagnostics);
    };
    let located = Parser::new(file, text, 0).missing_brace(&missing, noticed);
    let is_noticed = |d: &Diagnostic| {
        d.code.id == crate::diagnostics::codes::SYNTAX_ERROR.id
            && d.labels.iter().any(|l| l.primary && l.span == noticed)
    };
    if let Some(patched) = braces::patched(text, &missing) {
        let mut parser = Parser::new(file, &patched, 0);
        parser.fast = fast;
        let (patched_tree, mut patched_diagnostics, _) = parser.file();
        let errors = |ds: &[Diagnostic]| ds.iter().filter(|d| d.is_error()).count();
        if errors(&patched_diagnostics) < errors(&diagnostics) {
            let at = patched_diagnostics
                .iter()
                .position(|d| primary_span(d).is_some_and(|s| s.start > located_start(&located)))
                .unwrap_or(patched_diagnostics.len());
            patched_diagnostics.insert(at, located);
            return (patched_tree, patched_diagnostics);
        }
    }
    match diagnostics.iter().position(is_noticed) {
        Some(i) => diagnostics[i] = located,
        None => diagnostics.push(located),
    }
    (tree, diagnostics)
}

/// The span of a diagnostic's primary label.
fn primary_span(diagnostic: &Diagnostic) -> Option<Span> {
    diagnostic.labels.iter().find(|l| l.primary).map(|l| l.span)
}

/// Where a diagnostic's primary label starts (0 when it has none).
fn located_start(diagnostic: &Diagnostic) -> u32 {
    primary_span(diagnostic).map_or(0, |s| s.start)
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

/// A span's range relative to the parsed text.
fn span_range(span: Span, base: usize) -> std::ops::Range<usize> {
    let range = span.range();
    range.start.saturating_sub(base)..range.end.saturating_sub(base)
}

/// The most diagnostics of one code reported for one file.
const MAX_REPEATS: usize = 10;

/// Where a skipped, broken piece of text may end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Level {
    Item,
    Statement,
}

/// Where the block of a head that does not parse begins (see
/// [`Parser::broken_head`]).
struct BrokenHead<'t> {
    /// The first word after the keyword, or empty.
    name: &'t str,
    /// What an unclosed-block diagnostic points at: the `{`, or the
    /// keyword when the `{` is missing.
    open: std::ops::Range<usize>,
    /// Where the statements of the block begin.
    body_start: usize,
}

const ITEM_WORDS: &[&str] = &["use", "markerset", "skeleton"];
const STATEMENT_WORDS: &[&str] = &[
    "joint", "up", "allow", "remove", "remap", "orient", "param", "let",
];

/// One entry of a joint's block.
enum Entry {
    Joint(ast::Joint),
    Orient(ast::Orient),
}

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
    /// Whether plain joint heads are read by [`fast`] before the grammar
    /// runs (off only in the tests that compare the two paths).
    fast: bool,
    /// Where the first brace problem was noticed (see [`braces`]).
    brace_noticed: Option<Span>,
}

/// The `//!` lines that lead the first item's comments: only comments
/// found inside its head can be there (the leading ones are the file's
/// docs already), and they move above the head, to the top of the file,
/// where they read as the file's docs. Kept as such, so that the
/// formatted file parses to the same tree.
fn hoisted_file_docs(item: &mut ast::Item, docs: &mut Vec<String>) {
    let comments = match item {
        ast::Item::Use(u) => &mut u.comments,
        ast::Item::MarkerSet(set) => &mut set.comments,
        ast::Item::Skeleton(skeleton) => &mut skeleton.comments,
    };
    let leading = comments
        .iter()
        .take_while(|c| !c.trailing && lower::is_file_doc(&c.text))
        .count();
    docs.extend(
        comments
            .drain(..leading)
            .map(|c| lower::doc_text(&c.text, "//!")),
    );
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
            fast: true,
            brace_noticed: None,
        }
    }

    /// Reads a plain joint head at the current position on the fast path
    /// and moves past it; `None`, having moved nowhere, when the grammar
    /// must read it.
    fn fast_joint_head(&mut self) -> Option<fast::JointHead> {
        if !self.fast {
            return None;
        }
        let head = fast::joint_head(self.file, self.text, self.base, self.pos)?;
        self.pos = head.end;
        self.code_end = Some(head.end);
        Some(head)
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
        let end = self.statement_window_end(start);
        let mut pairs = SkelParser::parse(rule, &text[start..end])?;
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

    /// Where the text given to pest for the statement or item head at
    /// `start` ends: before the next line that starts an item or a
    /// statement, which no head reaches into. pest looks at that line
    /// only to see that it is no `else`, `.`, `(` or `under`, which the end
    /// of the text answers alike; but when a head fails, pest measures
    /// its error's line by walking back from the end of the text it was
    /// given, so handing it the rest of the file made every broken
    /// statement cost the length of the file.
    fn statement_window_end(&self, start: usize) -> usize {
        let text = self.text;
        let mut previous_end = start;
        let mut after_dot = false;
        for token in Tokens::new(text, start).skip(1) {
            let line_start = text[previous_end..token.range.start].contains(['\n', '\r']);
            previous_end = token.range.end;
            if line_start && token.kind == TokenKind::Word {
                let word = &text[token.range.clone()];
                // `P.` then `up` on the next line is the component `.up`;
                // `orient aim = P,` then `up = U` is the orient's up part.
                let continues = after_dot && word == "up";
                if !continues && (ITEM_WORDS.contains(&word) || STATEMENT_WORDS.contains(&word)) {
                    return token.range.start;
                }
            }
            after_dot = matches!(token.kind, TokenKind::Punct('.') | TokenKind::Punct(','));
        }
        text.len()
    }

    /// Reads the whitespace and comments at the current position. (The
    /// splitter finds the same comments as the grammar's `trivia` rule,
    /// and much faster than pest in a debug build on a 50 MB comment.)
    fn trivia(&mut self) -> Vec<ast::Comment> {
        // Plain whitespace (mostly indentation) is skipped before the
        // token splitter runs: on a deeply indented file that was most of
        // the parse time (see docs/performance.md).
        self.pos = lexer::blank_end(self.text.as_bytes(), self.pos, |b| {
            matches!(b, b' ' | b'\t' | b'\n' | b'\r')
        });
        if !self
            .text
            .get(self.pos..)
            .is_some_and(|rest| rest.starts_with('/'))
        {
            return Vec::new();
        }
        let text: &'t str = self.text;
        let mut comments = Vec::new();
        let mut tokens = Tokens::new(text, self.pos);
        loop {
            match tokens.next() {
                Some(token)
                    if matches!(
                        token.kind,
                        TokenKind::LineComment | TokenKind::BlockComment { terminated: true }
                    ) =>
                {
                    let range = token.range;
                    let trailing = self
                        .code_end
                        .is_some_and(|end| !text[end..range.start].contains(['\n', '\r']));
                    comments.push(lower::comment(
                        &text[range.clone()],
                        self.span(range.clone()),
                        trailing,
                    ));
                    self.pos = range.end;
                }
                Some(token) => {
                    self.pos = token.range.start;
                    break;
                }
                None => {
                    self.pos = text.len();
                    break;
                }
            }
        }
        comments
    }

    /// The whole file, item by item; with the place where the parser
    /// first noticed a brace problem, if it did.
    fn file(mut self) -> (ast::File, Vec<Diagnostic>, Option<Span>) {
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
                    if let Some(mut item) = self.item(offset, head, pending) {
                        if file.items.is_empty() {
                            hoisted_file_docs(&mut item, &mut file.docs);
                        }
                        file.items.push(item);
                    }
                }
                Err(error) => {
                    let diagnostic = self.syntax_error(error, start, errors::Context::Item);
                    if self.at_char('}') && self.brace_noticed.is_none() {
                        self.brace_noticed = primary_span(&diagnostic);
                    }
                    self.diagnostics.push(diagnostic);
                    if let Some(item) = self.broken_use(start, std::mem::take(&mut pending)) {
                        file.items.push(ast::Item::Use(item));
                    } else if !self.broken_skeleton_body(start) {
                        self.skip(start, Level::Item);
                    }
                }
            }
            pending = self.trivia();
        }
        crate::diagnostics::limit_repeats(&mut self.diagnostics, MAX_REPEATS);
        (file, self.diagnostics, self.brace_noticed)
    }

    /// After a skeleton head that does not parse (say `skeleton 3d {`),
    /// reads the body anyway, so that the mistakes in its statements are
    /// reported in the same run; the skeleton itself is dropped. The body
    /// starts after the head's `{`, or, when the `{` is missing, at the
    /// first line that starts a statement. Returns false, having consumed
    /// nothing, when `start` is no skeleton head or no body follows.
    fn broken_skeleton_body(&mut self, start: usize) -> bool {
        let Some(head) = self.broken_head(start, "skeleton") else {
            return false;
        };
        self.pos = head.body_start;
        self.code_end = Some(head.body_start);
        let open = self.span(head.open);
        // The body is read for its errors only: a skeleton whose head is
        // broken would give later stages nothing sound to check.
        let _ = self.skeleton_body(head.name, open);
        true
    }

    /// After a joint head that does not parse (say `joint root =
    /// avg(LASI RASI) {`), reads its block anyway, so that the mistakes of
    /// its children are reported in the same run; the joint and its
    /// children are dropped. Returns false, having consumed nothing, when
    /// `start` is no joint head or its line has no `{`: without a `{` the
    /// next joint is a sibling, not a child.
    fn broken_joint_block(&mut self, start: usize) -> bool {
        let Some(head) = self.broken_head(start, "joint") else {
            return false;
        };
        if head.body_start != head.open.end {
            return false;
        }
        self.pos = head.body_start;
        self.code_end = Some(head.body_start);
        let open = self.span(head.open);
        let _ = self.joint_block(head.name, open);
        true
    }

    /// Finds the block of a broken head that starts at `start` with
    /// `keyword`: the head's `{`, or, when it is missing, the first line
    /// that starts a statement (the block then "opens" at the keyword).
    /// `None` when `start` is no such head, or an item or a `}` comes
    /// first.
    fn broken_head(&self, start: usize, keyword: &str) -> Option<BrokenHead<'t>> {
        let text = self.text;
        let mut tokens = Tokens::new(text, start).filter(|t| {
            !matches!(
                t.kind,
                TokenKind::LineComment | TokenKind::BlockComment { .. }
            )
        });
        let first = tokens.next()?;
        if first.kind != TokenKind::Word || text[first.range.clone()] != *keyword {
            return None;
        }
        let mut name = None;
        let mut previous_end = first.range.end;
        loop {
            let token = tokens.next()?;
            let word = &text[token.range.clone()];
            let line_start = text[previous_end..token.range.start].contains(['\n', '\r']);
            previous_end = token.range.end;
            let (open, body_start) = match token.kind {
                TokenKind::Punct('{') => (token.range.clone(), token.range.end),
                TokenKind::Punct('}') => return None,
                TokenKind::Word if line_start && ITEM_WORDS.contains(&word) => return None,
                TokenKind::Word if line_start && STATEMENT_WORDS.contains(&word) => {
                    (first.range.clone(), token.range.start)
                }
                TokenKind::Word if name.is_none() => {
                    name = Some(word);
                    continue;
                }
                _ => continue,
            };
            return Some(BrokenHead {
                name: name.unwrap_or_default(),
                open,
                body_start,
            });
        }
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
        let (mut comments, mut docs) = lower::split_docs(comments);
        let within = self.comments_within(offset, &head);
        lower::hoist_within(&mut comments, &mut docs, within);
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
        self.block(
            errors::Context::Skeleton(name),
            open,
            Rule::statement,
            Parser::statement,
            ast::Statement::Joint,
        )
    }

    /// The children of a joint up to the `}` that closes its block; returns
    /// them, its `orient` statement, the comments before the `}`, and where
    /// the block ends. A second `orient` is reported and dropped.
    fn joint_block(
        &mut self,
        name: &str,
        open: Span,
    ) -> (
        Vec<ast::Joint>,
        Option<Box<ast::Orient>>,
        Vec<ast::Comment>,
        usize,
    ) {
        let (entries, closing, end) = self.block(
            errors::Context::Joint(name),
            open,
            Rule::block_entry,
            Parser::block_entry,
            Entry::Joint,
        );
        let (mut entries, mut closing) = (entries, closing);
        // The formatter prints the `orient` first: a comment trailing its
        // line (the first comments of what follows it) moves above it, so
        // that it stays with the orient.
        for i in 0..entries.len() {
            if !matches!(entries[i], Entry::Orient(_)) {
                continue;
            }
            let next = match entries.get_mut(i + 1) {
                Some(Entry::Joint(joint)) => &mut joint.comments,
                Some(Entry::Orient(o)) => &mut o.comments,
                None => &mut closing,
            };
            let trailing = next.iter().take_while(|c| c.trailing).count();
            let moved: Vec<ast::Comment> = next
                .drain(..trailing)
                .map(|c| ast::Comment {
                    trailing: false,
                    ..c
                })
                .collect();
            if let Some(Entry::Orient(o)) = entries.get_mut(i) {
                o.comments.extend(moved);
            }
        }
        let mut children = Vec::new();
        let mut orient: Option<Box<ast::Orient>> = None;
        for entry in entries {
            match entry {
                Entry::Joint(joint) => children.push(joint),
                Entry::Orient(again) => match &orient {
                    Some(first) => self.diagnostics.push(
                        Diagnostic::new(
                            &crate::diagnostics::codes::DUPLICATE_SETTING,
                            format!("the joint `{name}` has two `orient` statements"),
                        )
                        .with_primary(again.span, "given again here")
                        .with_secondary(first.span, "first given here")
                        .with_help("keep one `orient` per joint; it takes both `aim` and `up`"),
                    ),
                    None => {
                        if let Some(named) = &again.joint {
                            self.diagnostics.push(
                                Diagnostic::new(
                                    &crate::diagnostics::codes::SYNTAX_ERROR,
                                    format!(
                                        "`orient` in the block of `{name}` names the joint `{}`",
                                        named.text
                                    ),
                                )
                                .with_primary(named.span, "no joint name here")
                                .with_note(format!(
                                    "an `orient` in a joint's block orients that joint, `{name}`"
                                ))
                                .with_help(format!(
                                    "remove `{}`, or move the statement into the block of `{}`",
                                    named.text, named.text
                                )),
                            );
                        }
                        orient = Some(Box::new(again));
                    }
                },
            }
        }
        (children, orient, closing, end)
    }

    /// One entry of a joint's block: a child joint or an `orient`.
    fn block_entry(
        &mut self,
        offset: usize,
        entry: Pair<'t, Rule>,
        comments: Vec<ast::Comment>,
    ) -> Option<Entry> {
        let inner = lower::code(entry).next()?;
        match inner.as_rule() {
            Rule::joint_head => self.joint(offset, inner, comments).map(Entry::Joint),
            Rule::orient_stmt => self.orient(offset, inner, comments).map(Entry::Orient),
            _ => None,
        }
    }

    /// An `orient_stmt` pair.
    fn orient(
        &mut self,
        offset: usize,
        pair: Pair<'t, Rule>,
        mut comments: Vec<ast::Comment>,
    ) -> Option<ast::Orient> {
        comments.extend(self.comments_within(offset, &pair));
        let span = self.span(offset + pair.as_span().start()..offset + lower::code_end(&pair));
        let mut orient = ast::Orient {
            comments,
            joint: None,
            aim: None,
            up: None,
            span,
        };
        // Where `aim` and `up` were first given, to report a second one.
        let (mut aim_at, mut up_at): (Option<Span>, Option<Span>) = (None, None);
        for part in lower::code(pair) {
            let rule = part.as_rule();
            match rule {
                Rule::name => orient.joint = Some(self.name(offset, part)),
                Rule::orient_aim | Rule::orient_up => {
                    let (word, first) = match rule {
                        Rule::orient_aim => ("aim", &mut aim_at),
                        _ => ("up", &mut up_at),
                    };
                    let here =
                        self.span(offset + part.as_span().start()..offset + lower::code_end(&part));
                    if let Some(first) = *first {
                        self.diagnostics.push(
                            Diagnostic::new(
                                &crate::diagnostics::codes::DUPLICATE_SETTING,
                                format!("`{word}` is given twice in this `orient`"),
                            )
                            .with_primary(here, "given again here")
                            .with_secondary(first, "first given here")
                            .with_help(format!(
                                "keep one `{word}`: an `orient` takes one `aim` and one `up`"
                            )),
                        );
                        continue;
                    }
                    *first = Some(here);
                    let expr = lower::code(part).find(|p| p.as_rule() == Rule::expr)?;
                    let expr = self.expr(offset, expr, 0).unwrap_or_else(|()| {
                        self.poisoned_rule_in(span_range(span, self.base), false)
                    });
                    if rule == Rule::orient_aim {
                        orient.aim = Some(expr);
                    } else {
                        orient.up = Some(expr);
                    }
                }
                _ => {}
            }
        }
        Some(orient)
    }

    /// The entries of a block up to its `}`: each one read by the fast
    /// path for plain joint heads, or else by the grammar's `rule` and
    /// lowered by `lower`. A broken entry is reported and skipped; a broken
    /// joint head still has its own block read for errors.
    fn block<T>(
        &mut self,
        context: errors::Context<'_>,
        open: Span,
        rule: Rule,
        lower: fn(&mut Self, usize, Pair<'t, Rule>, Vec<ast::Comment>) -> Option<T>,
        from_joint: fn(ast::Joint) -> T,
    ) -> (Vec<T>, Vec<ast::Comment>, usize) {
        let mut entries = Vec::new();
        loop {
            let pending = self.trivia();
            if let Some(end) = self.block_end(context, open) {
                return (entries, pending, end);
            }
            let start = self.pos;
            if let Some(head) = self.fast_joint_head() {
                let joint = self.joint_from_parts(
                    start..head.end,
                    head.name,
                    head.under,
                    Some(Ok(head.rule)),
                    lower::split_docs(pending),
                );
                entries.extend(joint.map(from_joint));
                continue;
            }
            match self.run(rule) {
                Ok((offset, pair)) => entries.extend(lower(self, offset, pair, pending)),
                Err(error) => {
                    let diagnostic = self.syntax_error(error, start, context);
                    self.diagnostics.push(diagnostic);
                    if let Some(joint) = self.broken_joint(start, pending) {
                        entries.push(from_joint(joint));
                    } else if !self.broken_joint_block(start) {
                        self.skip(start, Level::Statement);
                    }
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
            if self.brace_noticed.is_none() {
                self.brace_noticed = primary_span(&diagnostic);
            }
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
        if inner.as_rule() == Rule::orient_stmt {
            let orient = self.orient(offset, inner, comments)?;
            if orient.joint.is_none() {
                self.diagnostics.push(
                    Diagnostic::new(
                        &crate::diagnostics::codes::SYNTAX_ERROR,
                        "`orient` in a skeleton body names no joint",
                    )
                    .with_primary(orient.span, "which joint does this orient?")
                    .with_help(
                        "write `orient JOINT aim = ...`, or move the statement into the joint's block",
                    ),
                );
                return None;
            }
            return Some(ast::Statement::Orient(orient));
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
                    "x" => ast::UpAxis::Axis(ast::Axis::X),
                    "z" => ast::UpAxis::Axis(ast::Axis::Z),
                    "auto" => ast::UpAxis::Auto,
                    _ => ast::UpAxis::Axis(ast::Axis::Y),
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
            Rule::param_stmt => {
                let (comments, docs) = lower::split_docs(comments);
                let name = self.ident(offset, parts.next()?);
                let ty = parts.find(|p| p.as_rule() == Rule::param_type)?;
                let ty_span = self.span(offset + ty.as_span().start()..offset + ty.as_span().end());
                let ty = match ty.as_str() {
                    "Length" => ast::ParamType::Length,
                    _ => ast::ParamType::Number,
                };
                let default = parts.find(|p| p.as_rule() == Rule::expr).map(|expr| {
                    self.expr(offset, expr, 0).unwrap_or_else(|()| {
                        self.poisoned_rule_in(span_range(span, self.base), false)
                    })
                });
                Some(ast::Statement::Param(ast::Param {
                    comments,
                    docs,
                    name,
                    ty,
                    ty_span,
                    default,
                    span,
                }))
            }
            Rule::let_stmt => {
                let (comments, docs) = lower::split_docs(comments);
                let name = self.ident(offset, parts.next()?);
                let expr = parts.find(|p| p.as_rule() == Rule::expr)?;
                let value = self
                    .expr(offset, expr, 0)
                    .unwrap_or_else(|()| self.poisoned_rule_in(span_range(span, self.base), false));
                Some(ast::Statement::Let(ast::Let {
                    comments,
                    docs,
                    name,
                    value,
                    span,
                }))
            }
            Rule::remap_stmt => {
                let name = self.name(offset, parts.next()?);
                let expr = parts.find(|p| p.as_rule() == Rule::expr)?;
                let rule = self
                    .expr(offset, expr, 0)
                    .unwrap_or_else(|()| self.poisoned_rule_in(span_range(span, self.base), false));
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
        let (mut comments, mut docs) = lower::split_docs(comments);
        let within = self.comments_within(offset, &head);
        lower::hoist_within(&mut comments, &mut docs, within);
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
        self.joint_from_parts(
            head_range.start..head_range.end,
            name?,
            under,
            rule,
            (comments, docs),
        )
    }

    /// A joint from the parts of its head (read by the grammar or on the
    /// fast path), its comments and docs, with its block if one follows.
    /// `head` runs from `joint` to the head's last token.
    fn joint_from_parts(
        &mut self,
        head: std::ops::Range<usize>,
        name: ast::Name,
        under: Option<ast::Name>,
        rule: Option<Result<ast::Expr, ()>>,
        (mut comments, mut docs): (Vec<ast::Comment>, Vec<String>),
    ) -> Option<ast::Joint> {
        let (start, mut end) = (head.start, head.end);
        let mut children = Vec::new();
        let mut orient = None;
        let mut closing_comments = Vec::new();
        let mut has_block = false;
        let (saved_pos, saved_code_end) = (self.pos, self.code_end);
        let between = self.trivia();
        if self.at_char('{') {
            let open = self.span(self.pos..self.pos + 1);
            self.pos += 1;
            self.code_end = Some(self.pos);
            // Comments between the rule and `{` move before the joint.
            let between = between.into_iter().map(|c| ast::Comment {
                trailing: false,
                ..c
            });
            lower::hoist_within(&mut comments, &mut docs, between.collect());
            has_block = true;
            (children, orient, closing_comments, end) = self.joint_block(&name.text, open);
        } else {
            // No block: the comments belong to whatever comes next.
            (self.pos, self.code_end) = (saved_pos, saved_code_end);
        }
        let rule = match rule? {
            Ok(rule) => rule,
            // The rule's own mistake (an unknown unit, say) is reported;
            // the joint keeps its place for its children.
            Err(()) => self.poisoned_rule_in(head.clone(), under.is_some()),
        };
        Some(ast::Joint {
            comments,
            docs,
            rule,
            name,
            under,
            children,
            orient,
            closing_comments,
            has_block,
            span: self.span(start..end),
        })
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
        let mut previous_end: Option<usize> = None;
        for token in Tokens::new(text, from) {
            // Whether the token starts its line, from the gap before it
            // (scanning back to the line start for every token would be
            // quadratic on a long line).
            let line_start = match previous_end {
                Some(end) => text[end..token.range.start].contains(['\n', '\r']),
                None => lexer::starts_line(text, token.range.start),
            };
            previous_end = Some(token.range.end);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The grammar's `file` rule is the whole language; the driver above
    /// must accept exactly what it accepts, at least on the fixtures.
    #[test]
    fn the_whole_file_rule_accepts_the_fixtures() {
        for text in [
            include_str!("../../tests/fixtures/syntax/human_and_one_arm.skel"),
            include_str!("../../tests/fixtures/syntax/every_construct.skel"),
            include_str!("../../tests/fixtures/syntax/orient.skel"),
            include_str!("../../tests/fixtures/syntax/joint_centres.skel"),
            include_str!("../../std-skeletons/markersets.skel"),
        ] {
            assert!(SkelParser::parse(Rule::file, text).is_ok());
            assert!(parse(FileId(0), text).1.is_empty());
        }
        assert!(SkelParser::parse(Rule::file, "skeleton s { joint a = }").is_err());
    }

    /// [`KEYWORDS`] is the grammar's `keyword` rule, word for word: each
    /// listed word is a keyword, and a word the grammar refuses as a name
    /// is listed.
    #[test]
    fn the_keyword_list_is_the_grammars() {
        for keyword in KEYWORDS {
            assert!(
                SkelParser::parse(Rule::keyword, keyword).is_ok(),
                "{keyword}"
            );
            assert!(
                SkelParser::parse(Rule::ident, keyword).is_err(),
                "{keyword}"
            );
            assert!(!is_plain_name(keyword));
        }
        let grammar = include_str!("../../grammar/skel.pest");
        let rule = grammar
            .split("keyword    = @{")
            .nth(1)
            .and_then(|rest| rest.split("~ !ident_char").next())
            .unwrap_or_default();
        let words: Vec<&str> = rule.split('"').skip(1).step_by(2).collect();
        assert_eq!(words, KEYWORDS);
        assert!(is_plain_name("LASI") && is_plain_name("_x1") && is_plain_name("upper"));
        assert!(!is_plain_name("R.ASIS") && !is_plain_name("1a") && !is_plain_name(""));
    }
}
