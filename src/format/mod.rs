//! The canonical printer of [`ast::File`](crate::syntax::ast::File):
//! `skelc fmt`, and the output of `skelc import`.
//!
//! The layout: 4-space indents, one statement per line, a joint's children
//! in a `{ }` block, a marker set's markers on the lines the author gave
//! them (a line longer than [`WIDTH`] columns is wrapped), one blank line
//! after the file's docs (unless `use` lines follow them) and between
//! items (consecutive `use` lines stay together) and before the first joint
//! that follows settings. Comments stay where they were: a comment that trailed code on its line still does. Names are quoted only
//! when they are not identifiers; numbers are printed as written.
//!
//! Formatting is idempotent, and parsing the output gives the tree that was
//! printed, layout aside ([`ast::File::without_layout`]).

use crate::syntax::{ast, is_plain_name};

/// The column past which a line of markers is wrapped.
pub const WIDTH: usize = 80;

const INDENT: &str = "    ";

/// Prints a file in the canonical layout.
pub fn format_file(file: &ast::File) -> String {
    let mut printer = Printer::default();
    for doc in &file.docs {
        printer.doc_line(0, "//!", doc);
    }
    let mut previous: Option<&ast::Item> = None;
    for item in &file.items {
        let together = matches!(
            (previous, item),
            (Some(ast::Item::Use(_)), ast::Item::Use(_))
        );
        // The file's docs stand apart from the first item, like items do,
        // except the `use` lines of the header, which read as part of it
        // (as in the language reference's example).
        let blank = match previous {
            Some(_) => !together,
            None => !file.docs.is_empty() && !matches!(item, ast::Item::Use(_)),
        };
        match item {
            ast::Item::Use(u) => {
                printer.comments(&u.comments, 0, blank);
                printer.line(0, &format!("use {}", quote(&u.path)));
            }
            ast::Item::MarkerSet(set) => printer.markerset(set, blank),
            ast::Item::Skeleton(skeleton) => printer.skeleton(skeleton, blank),
        }
        previous = Some(item);
    }
    printer.comments(
        &file.trailing_comments,
        0,
        !(file.items.is_empty() && file.docs.is_empty())
            && file.trailing_comments.iter().any(|c| !c.trailing),
    );
    printer.out
}

#[derive(Default)]
struct Printer {
    out: String,
}

impl Printer {
    fn line(&mut self, indent: usize, text: &str) {
        for _ in 0..indent {
            self.out.push_str(INDENT);
        }
        self.out.push_str(text);
        self.out.push('\n');
    }

    fn blank_line(&mut self) {
        if !self.out.is_empty() && !self.out.ends_with("\n\n") {
            self.out.push('\n');
        }
    }

    fn doc_line(&mut self, indent: usize, marker: &str, text: &str) {
        if text.is_empty() {
            self.line(indent, marker);
        } else {
            self.line(indent, &format!("{marker} {text}"));
        }
    }

    /// Puts a comment at the end of the last line printed.
    fn append(&mut self, text: &str) {
        if self.out.ends_with('\n') {
            self.out.pop();
            self.out.push(' ');
        }
        self.out.push_str(text);
        self.out.push('\n');
    }

    /// The comments before something: those that trailed the previous
    /// line go back there, then the blank line if one is wanted, then the
    /// others on lines of their own.
    fn comments(&mut self, comments: &[ast::Comment], indent: usize, blank: bool) {
        let trailing = comments.iter().take_while(|c| c.trailing).count();
        for comment in &comments[..trailing] {
            self.append(&comment.text);
        }
        if blank {
            self.blank_line();
        }
        for comment in &comments[trailing..] {
            if comment.trailing {
                self.append(&comment.text);
            } else {
                self.line(indent, &comment.text);
            }
        }
    }

    fn docs(&mut self, docs: &[String], indent: usize) {
        for doc in docs {
            self.doc_line(indent, "///", doc);
        }
    }

    fn markerset(&mut self, set: &ast::MarkerSet, blank: bool) {
        self.comments(&set.comments, 0, blank);
        self.docs(&set.docs, 0);
        let head = format!("markerset {}", name(&set.name));
        if set.markers.is_empty() && set.closing_comments.is_empty() {
            self.line(0, &format!("{head} {{}}"));
            return;
        }
        self.line(0, &format!("{head} {{"));
        // The line being filled, without its indent. The author's lines
        // are kept (they group markers by body part or side); only a line
        // longer than [`WIDTH`] is wrapped.
        let mut current = String::new();
        for marker in &set.markers {
            if marker.starts_line || !marker.comments.is_empty() {
                if !current.is_empty() {
                    self.line(1, &std::mem::take(&mut current));
                }
                self.comments(&marker.comments, 1, false);
            }
            let text = name(&marker.name);
            if !current.is_empty() && INDENT.len() + current.len() + 1 + text.len() > WIDTH {
                self.line(1, &std::mem::take(&mut current));
            }
            if !current.is_empty() {
                current.push(' ');
            }
            current.push_str(&text);
        }
        if !current.is_empty() {
            self.line(1, &current);
        }
        self.comments(&set.closing_comments, 1, false);
        self.line(0, "}");
    }

    fn skeleton(&mut self, skeleton: &ast::Skeleton, blank: bool) {
        self.comments(&skeleton.comments, 0, blank);
        self.docs(&skeleton.docs, 0);
        let mut head = format!("skeleton {}", name(&skeleton.name));
        if let Some(set) = &skeleton.markerset {
            head.push_str(&format!(" : {}", name(set)));
        }
        if let Some(base) = &skeleton.extends {
            head.push_str(&format!(" extends {}", name(base)));
        }
        if skeleton.body.is_empty() && skeleton.closing_comments.is_empty() {
            self.line(0, &format!("{head} {{}}"));
            return;
        }
        self.line(0, &format!("{head} {{"));
        let mut previous: Option<&ast::Statement> = None;
        for statement in &skeleton.body {
            // Settings stand apart from the joint tree that follows them.
            let blank = matches!(statement, ast::Statement::Joint(_))
                && previous.is_some_and(|p| !matches!(p, ast::Statement::Joint(_)));
            self.statement(statement, blank);
            previous = Some(statement);
        }
        self.comments(&skeleton.closing_comments, 1, false);
        self.line(0, "}");
    }

    fn statement(&mut self, statement: &ast::Statement, blank: bool) {
        match statement {
            ast::Statement::Up { comments, axis, .. } => {
                self.comments(comments, 1, blank);
                self.line(1, &format!("up = {}", axis.word()));
            }
            ast::Statement::Allow { comments, lint, .. } => {
                self.comments(comments, 1, blank);
                self.line(1, &format!("allow {}", lint.text));
            }
            ast::Statement::Remove {
                comments, name: n, ..
            } => {
                self.comments(comments, 1, blank);
                self.line(1, &format!("remove {}", name(n)));
            }
            ast::Statement::Remap {
                comments,
                name: n,
                rule,
                ..
            } => {
                self.comments(comments, 1, blank);
                self.line(1, &format!("remap {} = {}", name(n), expr(rule)));
            }
            ast::Statement::Joint(joint) => self.joint(joint, 1, blank),
            ast::Statement::Orient(o) => self.orient(o, 1, blank),
            ast::Statement::Param(param) => {
                self.comments(&param.comments, 1, blank);
                self.docs(&param.docs, 1);
                let mut line = format!("param {}: {}", param.name.text, param.ty.keyword());
                if let Some(default) = &param.default {
                    line.push_str(&format!(" = {}", expr(default)));
                }
                self.line(1, &line);
            }
            ast::Statement::Let(binding) => {
                self.comments(&binding.comments, 1, blank);
                self.docs(&binding.docs, 1);
                self.line(
                    1,
                    &format!("let {} = {}", binding.name.text, expr(&binding.value)),
                );
            }
        }
    }

    fn orient(&mut self, orient: &ast::Orient, indent: usize, blank: bool) {
        self.comments(&orient.comments, indent, blank);
        self.line(indent, &orient_line(orient));
    }

    fn joint(&mut self, joint: &ast::Joint, indent: usize, blank: bool) {
        self.comments(&joint.comments, indent, blank);
        self.docs(&joint.docs, indent);
        let mut head = format!("joint {} = {}", name(&joint.name), expr(&joint.rule));
        if let Some(parent) = &joint.under {
            head.push_str(&format!(" under {}", name(parent)));
        }
        let block = joint.has_block
            || !joint.children.is_empty()
            || !joint.closing_comments.is_empty()
            || joint.orient.is_some();
        if !block {
            self.line(indent, &head);
        } else if joint.children.is_empty()
            && joint.closing_comments.is_empty()
            && joint.orient.is_none()
        {
            self.line(indent, &format!("{head} {{}}"));
        } else {
            self.line(indent, &format!("{head} {{"));
            // The orientation first, wherever the block had it: it is
            // about the joint, the children follow.
            if let Some(orient) = &joint.orient {
                self.orient(orient, indent + 1, false);
            }
            for child in &joint.children {
                self.joint(child, indent + 1, false);
            }
            self.comments(&joint.closing_comments, indent + 1, false);
            self.line(indent, "}");
        }
    }
}

/// `orient [NAME] aim = POINT, up = POINT` on one line.
pub fn orient_line(orient: &ast::Orient) -> String {
    let mut line = "orient".to_string();
    if let Some(joint) = &orient.joint {
        line.push(' ');
        line.push_str(&name(joint));
    }
    let parts: Vec<String> = [("aim", &orient.aim), ("up", &orient.up)]
        .into_iter()
        .filter_map(|(word, point)| point.as_ref().map(|p| format!("{word} = {}", expr(p))))
        .collect();
    line.push(' ');
    line.push_str(&parts.join(", "));
    line
}

/// A rule on one line, with the parentheses that were written. Where an
/// operand binds looser than its place needs (a tree built by a program,
/// not parsed), parentheses are added, so that the text reads back as the
/// same expression.
pub fn expr(expr: &ast::Expr) -> String {
    use ast::Precedence;
    match &expr.kind {
        ast::ExprKind::Name(n) => name(n),
        ast::ExprKind::Number { text, .. } => text.clone(),
        ast::ExprKind::Length { text, unit, .. } => format!("{text}{}", unit.suffix()),
        ast::ExprKind::Degrees { text, .. } => format!("{text}deg"),
        ast::ExprKind::Call { function, args } => {
            let args: Vec<String> = args
                .iter()
                .map(|arg| match &arg.name {
                    Some(n) => format!("{} = {}", n.text, self::expr(&arg.value)),
                    None => self::expr(&arg.value),
                })
                .collect();
            format!("{}({})", function.text, args.join(", "))
        }
        ast::ExprKind::Component {
            point, component, ..
        } => format!(
            "{}.{}",
            operand(point, Precedence::POSTFIX),
            component.word()
        ),
        ast::ExprKind::Else { first, fallback } => format!(
            "{} else {}",
            operand(first, Precedence::SUM),
            self::expr(fallback)
        ),
        ast::ExprKind::Binary {
            op, left, right, ..
        } => format!(
            "{} {} {}",
            operand(left, op.precedence()),
            op.symbol(),
            operand(right, op.precedence() + 1)
        ),
        ast::ExprKind::Negate { operand: inner } => {
            let text = operand(inner, Precedence::NEGATE);
            // `-3` would read back as the literal, not as a negation.
            if text.starts_with(|c: char| c.is_ascii_digit()) {
                format!("- {text}")
            } else {
                format!("-{text}")
            }
        }
        ast::ExprKind::Paren { inner } => format!("({})", self::expr(inner)),
        // Never printed: a file with syntax errors is not formatted. Kept
        // total with a comment that says what stood there.
        ast::ExprKind::Error { .. } => "/* a rule with syntax errors */".to_string(),
    }
}

/// An operand printed where at least `needed` binding strength is wanted,
/// in parentheses when it binds looser.
fn operand(inner: &ast::Expr, needed: u8) -> String {
    if inner.precedence() < needed {
        format!("({})", expr(inner))
    } else {
        expr(inner)
    }
}

/// A name, quoted only when it must be.
pub fn name(name: &ast::Name) -> String {
    if is_plain_name(&name.text) {
        name.text.clone()
    } else {
        quote(&name.text)
    }
}

/// A string literal with the escapes the grammar reads back.
pub fn quote(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
