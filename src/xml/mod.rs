//! The XML front end: the paper's Form A and the `<joint>` Form B, read
//! with roxmltree into the same [`ast::File`](crate::syntax::ast::File) as
//! `.skel`, with spans into the XML.
//!
//! - **Form A** (the paper's): element names are joint names and nesting is
//!   parenthood. The root element is the root joint.
//! - **Form B**: `<skeleton name= markerset= up=>` holding `<use href=>` and
//!   nested `<joint name=...>` elements.
//!
//! In both forms a joint element may carry its rule as `marker="M"`,
//! `avg="M1 M2 ..."`, `collinear="A B" at="H"` or `rule="EXPR"`. A joint
//! without one takes the rule of the same-named joint of a [`RuleTable`].
//!
//! The AST is self-contained: for Form A it repeats the table's `use` items,
//! marker set, `up` and `allow` settings, so that it resolves like the
//! `.skel` file `skelc import` writes from it. Rules copied from the table
//! keep their spans in the table's file.
//!
//! Hostile input is bounded: DTDs are refused (so no entity is ever
//! expanded or fetched), elements nest at most [`MAX_DEPTH`] deep, a file
//! holds at most [`MAX_NODES`] XML nodes and names are at most
//! [`MAX_NAME_BYTES`] long.

mod values;

use std::collections::HashMap;
use std::ops::Range;

use crate::diagnostics::{codes, Diagnostic};
use crate::resolve::suggest;
use crate::source::{FileId, SourceMap, Span};
use crate::syntax::{self, ast};
use values::AttributeText;

/// How deeply elements may nest (the root element is depth 1).
pub const MAX_DEPTH: usize = 256;

/// What the children of a Form B `<skeleton>` add up to.
struct FormBParts {
    /// How many statements the root's attributes made (`up`): a
    /// statement beyond them means the skeleton's children have begun.
    settings: usize,
    /// The comments above `skeleton`.
    leading: Vec<ast::Comment>,
    /// Comments waiting for the next statement.
    pending: Vec<ast::Comment>,
    uses: Vec<ast::Use>,
    body: Vec<ast::Statement>,
}

/// How many XML nodes (elements, texts, comments) a file may hold.
pub const MAX_NODES: u32 = 1_000_000;

/// The longest joint, marker or skeleton name accepted, in bytes: the
/// same limit as `.skel` names, from the same constant.
pub use crate::syntax::MAX_NAME_BYTES;

/// The attributes that give a joint its rule.
const RULE_ATTRIBUTES: [&str; 4] = ["marker", "avg", "collinear", "rule"];

/// Every attribute a joint element takes in Form A (Form B adds `name`).
const JOINT_ATTRIBUTES: [&str; 5] = ["marker", "avg", "collinear", "at", "rule"];

const RULE_HELP: &str =
    "add `marker=\"...\"`, `avg=\"...\"`, `collinear=\"A B\" at=\"H\"` or `rule=\"...\"`";

/// Where joints without a rule attribute take their rules from: the
/// same-named joints of one skeleton of a `.skel` file (`--rules
/// FILE.skel[:SKELETON]`, by default `std/human`).
#[derive(Debug, Clone)]
pub struct RuleTable {
    /// The file the table was read from, as shown to users.
    source_name: String,
    /// The table file's `use` items.
    uses: Vec<ast::Use>,
    /// The table's marker set item, when the table file defines it itself.
    markerset_item: Option<ast::MarkerSet>,
    skeleton_name: String,
    markerset: Option<ast::Name>,
    /// `up` and `allow` statements of the skeleton and its bases.
    settings: Vec<ast::Statement>,
    /// The rule of every joint of the skeleton (inherited ones and
    /// `remap`s applied).
    rules: HashMap<String, ast::Expr>,
    /// The `orient` of every joint of the skeleton that has one (in its
    /// block or, for an inherited joint, at skeleton level), as a block
    /// statement: a joint that takes its rule from the table takes its
    /// orientation too, as a derived `.skel` skeleton would.
    orients: HashMap<String, ast::Orient>,
}

/// Why a `--rules` argument names no usable rule table.
#[derive(Debug, Clone)]
pub struct TableError {
    /// The problem, in plain words.
    pub reason: String,
    /// A fix, when one is known (the closest skeleton name).
    pub help: Option<String>,
}

impl RuleTable {
    /// Builds the table from skeleton `skeleton` of a parsed `.skel` file
    /// named `source_name`, or from its only skeleton when `skeleton` is
    /// `None`. The error names the problem in plain words (the CLI reports
    /// it as a bad `--rules` argument), with a did-you-mean for a
    /// misspelt skeleton name.
    pub fn new(
        file: &ast::File,
        source_name: &str,
        skeleton: Option<&str>,
    ) -> Result<RuleTable, TableError> {
        let skeletons: Vec<&ast::Skeleton> = file.skeletons().collect();
        let names: Vec<&str> = skeletons.iter().map(|s| s.name.text.as_str()).collect();
        let listed = || crate::resolve::suggest::list(&names);
        let plain = |reason: String| TableError { reason, help: None };
        let chosen = match skeleton {
            Some(name) => skeletons
                .iter()
                .find(|s| s.name.text == name)
                .copied()
                .ok_or_else(|| match skeletons.len() {
                    0 => plain(format!("`{source_name}` defines no skeleton")),
                    _ => TableError {
                        reason: format!(
                            "`{source_name}` has no skeleton `{name}`; it defines {}",
                            listed()
                        ),
                        help: crate::resolve::suggest::suggest(name, names.iter().copied())
                            .first()
                            .map(|close| format!("did you mean `--rules {source_name}:{close}`?")),
                    },
                })?,
            None => match skeletons.as_slice() {
                [only] => *only,
                [] => return Err(plain(format!("`{source_name}` defines no skeleton"))),
                _ => {
                    return Err(plain(format!(
                        "`{source_name}` defines several skeletons ({}); name one with `{source_name}:SKELETON`",
                        listed()
                    )))
                }
            },
        };
        // The skeleton and its bases in this file, the deepest base first,
        // so that each skeleton's joints override its base's.
        let mut chain = vec![chosen];
        while let Some(base) = chain.last().and_then(|s| s.extends.as_ref()) {
            match skeletons.iter().find(|s| s.name.text == base.text) {
                Some(found) if !chain.iter().any(|c| c.name.text == found.name.text) => {
                    chain.push(found)
                }
                _ => break,
            }
        }
        chain.reverse();
        let mut rules = HashMap::new();
        let mut orients = HashMap::new();
        let mut settings = Vec::new();
        let mut markerset = None;
        for skeleton in &chain {
            if skeleton.markerset.is_some() {
                markerset = skeleton.markerset.clone();
            }
            for statement in &skeleton.body {
                match statement {
                    ast::Statement::Joint(joint) => collect_rules(joint, &mut rules, &mut orients),
                    ast::Statement::Remap { name, rule, .. } => {
                        rules.insert(name.text.clone(), rule.clone());
                    }
                    // `orient NAME ...` for an inherited joint.
                    ast::Statement::Orient(orient) => {
                        if let Some(joint) = &orient.joint {
                            orients.insert(
                                joint.text.clone(),
                                ast::Orient {
                                    comments: Vec::new(),
                                    joint: None,
                                    ..orient.clone()
                                },
                            );
                        }
                    }
                    ast::Statement::Up { .. } => {
                        settings.retain(|s| !matches!(s, ast::Statement::Up { .. }));
                        settings.push(without_comments(statement));
                    }
                    ast::Statement::Allow { lint, .. } => {
                        let known = settings.iter().any(|s| {
                            matches!(s, ast::Statement::Allow { lint: l, .. } if l.text == lint.text)
                        });
                        if !known {
                            settings.push(without_comments(statement));
                        }
                    }
                    ast::Statement::Remove { .. } => {}
                    // The rules may use the skeleton's parameters and
                    // named values: they come along, a derived skeleton's
                    // declaration replacing its base's.
                    ast::Statement::Param(ast::Param { name, .. })
                    | ast::Statement::Let(ast::Let { name, .. }) => {
                        settings.retain(|s| match s {
                            ast::Statement::Param(p) => p.name.text != name.text,
                            ast::Statement::Let(l) => l.name.text != name.text,
                            _ => true,
                        });
                        settings.push(without_comments(statement));
                    }
                }
            }
        }
        let markerset_item = markerset.as_ref().and_then(|wanted| {
            file.items.iter().find_map(|item| match item {
                ast::Item::MarkerSet(set) if set.name.text == wanted.text => Some(set.clone()),
                _ => None,
            })
        });
        let uses = file
            .items
            .iter()
            .filter_map(|item| match item {
                ast::Item::Use(u) => Some(ast::Use {
                    comments: Vec::new(),
                    ..u.clone()
                }),
                _ => None,
            })
            .collect();
        Ok(RuleTable {
            source_name: source_name.to_string(),
            uses,
            markerset_item,
            skeleton_name: chosen.name.text.clone(),
            markerset,
            settings,
            rules,
            orients,
        })
    }

    /// The paper's human mapping, `skeleton human` of `std/human`: the
    /// table used when no `--rules` is given. Adds `std/human` to
    /// `sources` (once) so that copied rules render.
    pub fn paper_human(sources: &mut SourceMap) -> (RuleTable, Vec<Diagnostic>) {
        const NAME: &str = "std/human";
        let text = crate::std_skeletons::get("human").unwrap_or_default();
        let file = match sources.find(NAME) {
            Some(id) => id,
            None => sources.add(NAME, text),
        };
        let (ast, diagnostics) = crate::syntax::parse(file, text);
        let table = RuleTable::new(&ast, NAME, Some("human")).unwrap_or_else(|_| RuleTable {
            source_name: NAME.to_string(),
            uses: Vec::new(),
            markerset_item: None,
            skeleton_name: "human".to_string(),
            markerset: None,
            settings: Vec::new(),
            rules: HashMap::new(),
            orients: HashMap::new(),
        });
        (table, diagnostics)
    }

    /// The name of the skeleton the rules come from.
    pub fn skeleton_name(&self) -> &str {
        &self.skeleton_name
    }

    /// The rule of the table's joint `joint`, if it has one.
    pub fn rule(&self, joint: &str) -> Option<&ast::Expr> {
        self.rules.get(joint)
    }

    /// The table's `orient` of `joint`, if it has one.
    pub fn orient(&self, joint: &str) -> Option<&ast::Orient> {
        self.orients.get(joint)
    }
}

fn collect_rules(
    joint: &ast::Joint,
    rules: &mut HashMap<String, ast::Expr>,
    orients: &mut HashMap<String, ast::Orient>,
) {
    rules.insert(joint.name.text.clone(), joint.rule.clone());
    if let Some(orient) = &joint.orient {
        orients.insert(
            joint.name.text.clone(),
            ast::Orient {
                comments: Vec::new(),
                ..(**orient).clone()
            },
        );
    }
    for child in &joint.children {
        collect_rules(child, rules, orients);
    }
}

fn without_comments(statement: &ast::Statement) -> ast::Statement {
    let mut statement = statement.clone();
    match &mut statement {
        ast::Statement::Up { comments, .. }
        | ast::Statement::Allow { comments, .. }
        | ast::Statement::Remove { comments, .. }
        | ast::Statement::Remap { comments, .. } => comments.clear(),
        ast::Statement::Joint(joint) => joint.comments.clear(),
        ast::Statement::Orient(orient) => orient.comments.clear(),
        ast::Statement::Param(param) => param.comments.clear(),
        ast::Statement::Let(binding) => binding.comments.clear(),
    }
    statement
}

/// Reads an XML skeleton file. `rules` supplies the rules of joints that
/// have no rule attribute. Never panics, whatever the text: every problem
/// is a diagnostic, and the tree holds whatever could be read.
pub fn parse(file: FileId, text: &str, rules: Option<&RuleTable>) -> (ast::File, Vec<Diagnostic>) {
    let mut reader = Reader {
        file,
        text,
        rules,
        diagnostics: Vec::new(),
        too_deep_reported: false,
        table_mismatch_reported: false,
        element_names: Default::default(),
    };
    let ast = reader.read();
    (ast, reader.diagnostics)
}

/// Parses `text` as XML under the front end's rules (no DTD, so no entity
/// is expanded or fetched; at most [`MAX_NODES`] nodes), for the other XML
/// readers (`src/import/`): a problem is the same diagnostic as here.
pub fn document(file: FileId, text: &str) -> Result<roxmltree::Document<'_>, Diagnostic> {
    let reader = Reader {
        file,
        text,
        rules: None,
        diagnostics: Vec::new(),
        too_deep_reported: false,
        table_mismatch_reported: false,
        element_names: Default::default(),
    };
    roxmltree::Document::parse_with_options(text, parsing_options())
        .map_err(|error| reader.xml_error(&error))
}

/// The front end's rules for roxmltree: no DTD, so no entity is expanded
/// or fetched; at most [`MAX_NODES`] nodes.
pub fn parsing_options<'input>() -> roxmltree::ParsingOptions<'input> {
    roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: MAX_NODES,
        ..roxmltree::ParsingOptions::default()
    }
}

struct Reader<'t> {
    file: FileId,
    text: &'t str,
    rules: Option<&'t RuleTable>,
    diagnostics: Vec<Diagnostic>,
    too_deep_reported: bool,
    /// Set when no element (or almost none) of a Form A file names a
    /// joint of the rule table (reported once, E0509): the joints without
    /// a rule are then not reported one by one (E0504).
    table_mismatch_reported: bool,
    /// The element names of a Form A file (for suggestions).
    element_names: std::collections::HashSet<String>,
}

type Node<'a, 'input> = roxmltree::Node<'a, 'input>;

impl<'t> Reader<'t> {
    fn span(&self, range: Range<usize>) -> Span {
        Span::new(self.file, range)
    }

    fn empty_file(&self) -> ast::File {
        ast::File {
            file: self.file,
            docs: Vec::new(),
            items: Vec::new(),
            trailing_comments: Vec::new(),
        }
    }

    fn read(&mut self) -> ast::File {
        let document = match roxmltree::Document::parse_with_options(self.text, parsing_options()) {
            Ok(document) => document,
            Err(error) => {
                let diagnostic = self.xml_error(&error);
                self.diagnostics.push(diagnostic);
                return self.empty_file();
            }
        };
        let root = document.root_element();
        let mut ast = self.empty_file();
        // Comments before the root element introduce the skeleton.
        let mut leading = Vec::new();
        let mut after_root = false;
        for node in document.root().children() {
            if node.is_comment() {
                let comments = self.comments(node);
                if after_root {
                    ast.trailing_comments.extend(comments);
                } else {
                    leading.extend(comments);
                }
            } else if node.is_element() {
                after_root = true;
            }
        }
        if root.tag_name().name() == "skeleton" && root.tag_name().namespace().is_none() {
            self.form_b(root, leading, &mut ast);
        } else {
            self.form_a(root, leading, &mut ast);
        }
        ast
    }

    /// The paper's form: the root element is the root joint.
    fn form_a(&mut self, root: Node, leading: Vec<ast::Comment>, ast: &mut ast::File) {
        let mut body = Vec::new();
        let mut markerset = None;
        let name_span = self.span(self.tag_name_range(root));
        let skeleton_name = match self.rules {
            Some(table) => {
                ast.items
                    .extend(table.uses.iter().cloned().map(ast::Item::Use));
                if let Some(set) = &table.markerset_item {
                    ast.items.push(ast::Item::MarkerSet(set.clone()));
                }
                markerset = table.markerset.clone();
                body.extend(table.settings.iter().cloned());
                table.skeleton_name.clone()
            }
            None => root.tag_name().name().to_string(),
        };
        if let Some(table) = self.rules {
            self.check_table_matches(root, table);
        }
        if let Some(joint) = self.joint(root, 1, Form::A) {
            body.push(ast::Statement::Joint(joint));
        }
        ast.items.push(ast::Item::Skeleton(ast::Skeleton {
            comments: leading,
            docs: Vec::new(),
            name: ast::Name {
                text: skeleton_name,
                span: name_span,
                quoted: false,
            },
            markerset,
            extends: None,
            body,
            closing_comments: Vec::new(),
            span: self.span(root.range()),
        }));
    }

    /// One cause, one message: when no element of a Form A file (or
    /// almost none) names a joint of the rule table and several elements
    /// need a rule from it,
    /// the table is the wrong one (or `--rules` was forgotten). That is
    /// one E0509, not one E0504 per element.
    fn check_table_matches(&mut self, root: Node, table: &RuleTable) {
        let elements = || {
            root.descendants()
                .filter(|n| n.is_element())
                .take(MAX_NODES as usize)
        };
        self.element_names = elements()
            .map(|n| n.tag_name().name().to_string())
            .collect();
        let matching = elements()
            .filter(|n| table.rules.contains_key(n.tag_name().name()))
            .count();
        let needing: Vec<Node> = elements()
            .filter(|n| !table.rules.contains_key(n.tag_name().name()))
            .filter(|n| {
                !n.attributes()
                    .any(|a| RULE_ATTRIBUTES.contains(&a.name()) && a.namespace().is_none())
                    && !n
                        .children()
                        .any(|c| c.is_text() && c.text().is_some_and(|t| !t.trim().is_empty()))
            })
            .collect();
        // None, or almost none (a `<root>` that the table happens to
        // have): the file was written for another table.
        if needing.len() < 2 || matching * 4 > needing.len() {
            return;
        }
        self.table_mismatch_reported = true;
        // Each name once, at its first element.
        let mut seen = std::collections::HashSet::new();
        let first_of_each: Vec<Node> = needing
            .iter()
            .copied()
            .filter(|n| seen.insert(n.tag_name().name()))
            .collect();
        let shown: Vec<String> = first_of_each
            .iter()
            .take(3)
            .map(|n| format!("`{}`", n.tag_name().name()))
            .collect();
        let shown_names: Vec<&str> = first_of_each
            .iter()
            .take(3)
            .map(|n| n.tag_name().name())
            .collect();
        let more = match first_of_each.len() - shown.len() {
            0 => String::new(),
            1 => " and 1 more".to_string(),
            n => format!(" and {n} more"),
        };
        let mut diagnostic = Diagnostic::new(
            &codes::RULE_TABLE_MISMATCH,
            match matching {
                0 => format!(
                    "no element of this file is a joint of the rule table, skeleton `{}` of `{}`",
                    table.skeleton_name, table.source_name
                ),
                n => format!(
                    "only {n} element{} of this file {} a joint of the rule table, skeleton `{}` of `{}`",
                    if n == 1 { "" } else { "s" },
                    if n == 1 { "is" } else { "are" },
                    table.skeleton_name, table.source_name
                ),
            },
        );
        for (i, node) in first_of_each.iter().take(3).enumerate() {
            let span = self.span(self.tag_name_range(*node));
            diagnostic = if i == 0 {
                diagnostic.with_primary(span, "no joint of this name in the rule table")
            } else {
                diagnostic.with_secondary(span, "nor of this one")
            };
        }
        self.diagnostics.push(
            diagnostic
                .with_note(format!(
                    "{} elements have no rule attribute and take their rules from the table, which has none of their names: {}{more}",
                    needing.len(),
                    if more.is_empty() {
                        crate::resolve::suggest::list(&shown_names)
                    } else {
                        shown.join(", ")
                    }
                ))
                .with_help(
                    "pass the `.skel` file whose skeleton has these joint names: `--rules FILE.skel[:SKELETON]`",
                ),
        );
    }

    /// `<skeleton name= markerset= up=>` with `<use>` and `<joint>` inside.
    fn form_b(&mut self, root: Node, leading: Vec<ast::Comment>, ast: &mut ast::File) {
        let tag = self.span(self.tag_name_range(root));
        let mut name = None;
        let mut markerset = None;
        let mut body = Vec::new();
        for attribute in root.attributes() {
            let value = self.attribute_value(&attribute);
            match attribute.name() {
                "name" => name = self.whole_name(&attribute, &value, "skeleton"),
                "markerset" => markerset = self.whole_name(&attribute, &value, "marker set"),
                "up" => {
                    let axis = match value.text.trim() {
                        "x" => Some(ast::UpAxis::Axis(ast::Axis::X)),
                        "y" => Some(ast::UpAxis::Axis(ast::Axis::Y)),
                        "z" => Some(ast::UpAxis::Axis(ast::Axis::Z)),
                        "auto" => Some(ast::UpAxis::Auto),
                        _ => None,
                    };
                    let span = self.span(attribute.range_value());
                    match axis {
                        Some(axis) => body.push(ast::Statement::Up {
                            comments: Vec::new(),
                            axis,
                            axis_span: span,
                            span: self.span(attribute.range()),
                        }),
                        None => self.diagnostics.push(
                            Diagnostic::new(
                                &codes::INVALID_XML_ATTRIBUTE_VALUE,
                                format!("`{}` is not an axis", value.text),
                            )
                            .with_primary(span, "expected `x`, `y`, `z` or `auto`")
                            .with_help("write `up=\"y\"` when the capture's vertical axis is Y"),
                        ),
                    }
                }
                other => self.unknown_attribute(&attribute, other, &["name", "markerset", "up"]),
            }
        }
        let name = name.unwrap_or_else(|| {
            self.diagnostics.push(
                Diagnostic::new(
                    &codes::MISSING_XML_ATTRIBUTE,
                    "`<skeleton>` has no `name` attribute",
                )
                .with_primary(tag, "this skeleton needs a name")
                .with_help("add `name=\"...\"`, e.g. `<skeleton name=\"human\">`"),
            );
            ast::Name {
                text: String::new(),
                span: tag,
                quoted: false,
            }
        });
        let mut parts = FormBParts {
            settings: body.len(),
            leading,
            pending: Vec::new(),
            uses: Vec::new(),
            body,
        };
        self.form_b_children(root, 1, &mut parts);
        ast.items.extend(parts.uses.into_iter().map(ast::Item::Use));
        ast.items.push(ast::Item::Skeleton(ast::Skeleton {
            comments: parts.leading,
            docs: Vec::new(),
            name,
            markerset,
            extends: None,
            body: parts.body,
            closing_comments: parts.pending,
            span: self.span(root.range()),
        }));
    }

    /// The children of `<skeleton>` (and of unknown elements inside it,
    /// which are reported and then looked through).
    fn form_b_children(&mut self, parent: Node, depth: usize, parts: &mut FormBParts) {
        for node in parent.children() {
            if node.is_comment() {
                parts.pending.extend(self.comments(node));
                continue;
            }
            if node.is_text() {
                self.stray_text(node);
                continue;
            }
            if !node.is_element() || !self.depth_ok(node, depth + 1) {
                continue;
            }
            match node.tag_name().name() {
                "joint" => {
                    if let Some(mut joint) = self.joint(node, depth + 1, Form::B) {
                        joint.comments = std::mem::take(&mut parts.pending);
                        parts.body.push(ast::Statement::Joint(joint));
                    }
                }
                // A `use` moves above the skeleton, and its comments must
                // not move above the file's own leading comments: at the
                // top of the skeleton they introduce the skeleton, further
                // down they stay for the next statement.
                "use" => {
                    if parts.body.len() == parts.settings {
                        parts.leading.append(&mut parts.pending);
                    }
                    parts.uses.extend(self.use_item(node));
                }
                "allow" => {
                    if let Some(mut statement) = self.allow(node) {
                        if let ast::Statement::Allow { comments, .. } = &mut statement {
                            *comments = std::mem::take(&mut parts.pending);
                        }
                        parts.body.push(statement);
                    }
                }
                other => {
                    self.unknown_element(node, other, &["joint", "use", "allow"]);
                    self.form_b_children(node, depth + 1, parts);
                }
            }
        }
    }

    /// `<allow lint="NAME"/>`: `allow NAME`.
    fn allow(&mut self, node: Node) -> Option<ast::Statement> {
        let mut lint = None;
        for attribute in node.attributes() {
            match attribute.name() {
                "lint" => {
                    let value = self.attribute_value(&attribute);
                    lint = self.whole_name(&attribute, &value, "lint");
                }
                other => self.unknown_attribute(&attribute, other, &["lint"]),
            }
        }
        self.no_content(node);
        let tag = self.span(self.tag_name_range(node));
        match lint {
            Some(lint) => Some(ast::Statement::Allow {
                comments: Vec::new(),
                lint,
                span: self.span(node.range()),
            }),
            None => {
                if !node.attributes().any(|a| a.name() == "lint") {
                    self.diagnostics.push(
                        Diagnostic::new(
                            &codes::MISSING_XML_ATTRIBUTE,
                            "`<allow>` has no `lint` attribute",
                        )
                        .with_primary(tag, "this `<allow>` names no lint")
                        .with_help("add the lint to allow, e.g. `<allow lint=\"unused_marker\"/>`"),
                    );
                }
                None
            }
        }
    }

    /// Reports elements and text inside an element that takes none.
    fn no_content(&mut self, node: Node) {
        for child in node.children() {
            if child.is_element() {
                self.unknown_element(child, child.tag_name().name(), &[]);
            } else if child.is_text() {
                self.stray_text(child);
            }
        }
    }

    fn use_item(&mut self, node: Node) -> Option<ast::Use> {
        let mut item = None;
        for attribute in node.attributes() {
            match attribute.name() {
                "href" => {
                    let value = self.attribute_value(&attribute);
                    item = Some(ast::Use {
                        comments: Vec::new(),
                        path: value.text.trim().to_string(),
                        path_span: self.span(attribute.range_value()),
                        span: self.span(node.range()),
                    });
                }
                other => self.unknown_attribute(&attribute, other, &["href"]),
            }
        }
        self.no_content(node);
        if item.is_none() {
            self.diagnostics.push(
                Diagnostic::new(
                    &codes::MISSING_XML_ATTRIBUTE,
                    "`<use>` has no `href` attribute",
                )
                .with_primary(
                    self.span(self.tag_name_range(node)),
                    "this `<use>` names no file",
                )
                .with_help("add the file to import, e.g. `<use href=\"std/markersets\"/>`"),
            );
        }
        item
    }

    /// A joint element and its subtree. `None` only when the element has
    /// no name at all (Form B without `name`); that is reported.
    fn joint(&mut self, node: Node, depth: usize, form: Form) -> Option<ast::Joint> {
        let tag_range = self.tag_name_range(node);
        let name = match form {
            Form::A => {
                let text = node.tag_name().name().to_string();
                let span = self.span(tag_range.clone());
                self.check_name_length(&text, span, "joint");
                ast::Name {
                    quoted: !syntax::is_plain_name(&text),
                    text,
                    span,
                }
            }
            Form::B => {
                let found = node.attributes().find(|a| a.name() == "name");
                match found {
                    Some(attribute) => {
                        let value = self.attribute_value(&attribute);
                        self.whole_name(&attribute, &value, "joint")?
                    }
                    None => {
                        self.diagnostics.push(
                            Diagnostic::new(
                                &codes::MISSING_XML_ATTRIBUTE,
                                "`<joint>` has no `name` attribute",
                            )
                            .with_primary(self.span(tag_range.clone()), "this joint needs a name")
                            .with_help("add `name=\"...\"`, e.g. `<joint name=\"left_knee\" marker=\"LKNE\"/>`"),
                        );
                        return None;
                    }
                }
            }
        };
        let rule = self.joint_rule(node, &name, form);
        let own_orient = match form {
            Form::A => None,
            Form::B => self.orient(node),
        };
        // A joint that takes its rule from the table takes the table's
        // `orient` too (its own `aim`/`up` attributes win): the table's
        // rules and orientations were written together.
        let rule_from_table = !node
            .attributes()
            .any(|a| RULE_ATTRIBUTES.contains(&a.name()) && a.namespace().is_none());
        let orient = own_orient
            .or_else(|| {
                rule_from_table
                    .then(|| self.rules.and_then(|t| t.orient(&name.text)).cloned())
                    .flatten()
            })
            .map(Box::new);
        let mut children = Vec::new();
        let mut pending = Vec::new();
        self.joint_children(node, depth, form, &mut pending, &mut children);
        Some(ast::Joint {
            comments: Vec::new(),
            docs: Vec::new(),
            name,
            rule,
            under: None,
            has_block: !children.is_empty() || orient.is_some(),
            orient,
            children,
            closing_comments: pending,
            span: self.span(node.range()),
        })
    }

    /// A Form B joint's `aim` and `up` attributes (rule expressions, like
    /// `at`) as its `orient` statement.
    fn orient(&mut self, node: Node) -> Option<ast::Orient> {
        let mut orient = ast::Orient {
            comments: Vec::new(),
            joint: None,
            aim: None,
            up: None,
            span: self.span(node.range()),
        };
        let mut first: Option<Span> = None;
        for attribute in node.attributes() {
            let part = match attribute.name() {
                "aim" => &mut orient.aim,
                "up" => &mut orient.up,
                _ => continue,
            };
            let value = self.attribute_value(&attribute);
            *part = Some(self.expression(&attribute, &value));
            let span = self.span(attribute.range());
            first = Some(first.map_or(span, |f: Span| f.to(span)));
        }
        orient.span = first?;
        Some(orient)
    }

    fn joint_children(
        &mut self,
        node: Node,
        depth: usize,
        form: Form,
        pending: &mut Vec<ast::Comment>,
        children: &mut Vec<ast::Joint>,
    ) {
        for child in node.children() {
            if child.is_comment() {
                pending.extend(self.comments(child));
                continue;
            }
            if child.is_text() {
                self.stray_text(child);
                continue;
            }
            if !child.is_element() || !self.depth_ok(child, depth + 1) {
                continue;
            }
            match form {
                Form::A => {
                    if let Some(mut joint) = self.joint(child, depth + 1, form) {
                        joint.comments = std::mem::take(pending);
                        children.push(joint);
                    }
                }
                Form::B if child.tag_name().name() == "joint" => {
                    if let Some(mut joint) = self.joint(child, depth + 1, form) {
                        joint.comments = std::mem::take(pending);
                        children.push(joint);
                    }
                }
                Form::B => {
                    self.unknown_element(child, child.tag_name().name(), &["joint"]);
                    self.joint_children(child, depth + 1, form, pending, children);
                }
            }
        }
    }

    /// The joint's rule: from its attributes, else from the rule table,
    /// else a reported error and a placeholder that no later stage
    /// complains about (the joint still exists, so rules naming it resolve).
    fn joint_rule(&mut self, node: Node, name: &ast::Name, form: Form) -> ast::Expr {
        let known: &[&str] = match form {
            Form::A => &JOINT_ATTRIBUTES,
            Form::B => &[
                "name",
                "marker",
                "avg",
                "collinear",
                "at",
                "rule",
                "aim",
                "up",
            ],
        };
        let mut rule_attribute: Option<roxmltree::Attribute> = None;
        let mut at = None;
        // A misspelt attribute or text inside the element is most likely
        // the intended rule: that is the one problem to report.
        let mut likely_meant_a_rule = node
            .children()
            .any(|c| c.is_text() && c.text().is_some_and(|t| !t.trim().is_empty()));
        for attribute in node.attributes() {
            let attribute_name = attribute.name();
            if !known.contains(&attribute_name) || attribute.namespace().is_some() {
                self.unknown_attribute(&attribute, attribute_name, known);
                likely_meant_a_rule = true;
                continue;
            }
            if attribute_name == "at" {
                at = Some(attribute);
            } else if RULE_ATTRIBUTES.contains(&attribute_name) {
                match &rule_attribute {
                    Some(first) => self.diagnostics.push(
                        Diagnostic::new(
                            &codes::CONFLICTING_XML_RULES,
                            format!("joint `{}` has more than one rule", name.text),
                        )
                        .with_primary(self.span(attribute.range()), "second rule here")
                        .with_secondary(self.span(first.range()), "first rule here")
                        .with_note("a joint's position comes from exactly one rule")
                        .with_help(format!("remove `{attribute_name}` or `{}`", first.name())),
                    ),
                    None => rule_attribute = Some(attribute),
                }
            }
        }
        let is_collinear = rule_attribute.is_some_and(|a| a.name() == "collinear");
        if let (Some(at), false) = (at, is_collinear) {
            self.diagnostics.push(
                Diagnostic::new(
                    &codes::UNKNOWN_XML_ATTRIBUTE,
                    "`at` is used only together with `collinear`",
                )
                .with_primary(self.span(at.range_qname()), "`at` without `collinear`")
                .with_help("add `collinear=\"A B\"` (the line the joint lies on) or remove `at`"),
            );
        }
        if let Some(attribute) = rule_attribute {
            let value = self.attribute_value(&attribute);
            return self.rule_from_attribute(&attribute, &value, at.filter(|_| is_collinear));
        }
        if let Some(rule) = self.rules.and_then(|t| t.rule(&name.text)) {
            return rule.clone();
        }
        if likely_meant_a_rule || self.table_mismatch_reported {
            return placeholder_rule(name.span);
        }
        let mut diagnostic = Diagnostic::new(
            &codes::JOINT_WITHOUT_RULE,
            format!("joint `{}` has no rule", name.text),
        )
        .with_primary(name.span, "no rule for this joint");
        let mut help = RULE_HELP.to_string();
        if let Some(table) = self.rules {
            diagnostic = diagnostic.with_note(format!(
                "the rule table, skeleton `{}` of `{}`, has no joint `{}`",
                table.skeleton_name, table.source_name, name.text
            ));
            // A Form A element is named like the table's joint it takes
            // its rule from: a misspelt name is the likely mistake.
            if form == Form::A {
                // Not a name the file already has: the fix would be a
                // duplicate joint.
                let mut joints: Vec<&str> = table
                    .rules
                    .keys()
                    .map(String::as_str)
                    .filter(|j| !self.element_names.contains(*j))
                    .collect();
                joints.sort_unstable();
                let close = suggest::suggest(&name.text, joints);
                if let Some(did_you_mean) = suggest::did_you_mean(&close) {
                    help = did_you_mean;
                }
            }
        }
        diagnostic = diagnostic.with_help(help);
        self.diagnostics.push(diagnostic);
        placeholder_rule(name.span)
    }

    fn rule_from_attribute(
        &mut self,
        attribute: &roxmltree::Attribute,
        value: &AttributeText,
        at: Option<roxmltree::Attribute>,
    ) -> ast::Expr {
        let value_span = self.span(attribute.range_value());
        let function = |reader: &Self, text: &str| ast::Name {
            text: text.to_string(),
            span: reader.span(attribute.range_qname()),
            quoted: false,
        };
        match attribute.name() {
            "marker" => match self.whole_name(attribute, value, "marker") {
                Some(marker) => ast::Expr {
                    span: marker.span,
                    kind: ast::ExprKind::Name(marker),
                },
                None => placeholder_rule(value_span),
            },
            "avg" => ast::Expr {
                kind: ast::ExprKind::Call {
                    function: function(self, "avg"),
                    args: self.name_args("avg", value),
                },
                span: value_span,
            },
            "collinear" => {
                let mut args = self.name_args("collinear", value);
                if let Some(at) = at {
                    let at_value = self.attribute_value(&at);
                    let point = self.expression(&at, &at_value);
                    args.push(ast::Arg {
                        name: Some(ast::Name {
                            text: "at".into(),
                            span: self.span(at.range_qname()),
                            quoted: false,
                        }),
                        value: point,
                        span: self.span(at.range()),
                    });
                }
                ast::Expr {
                    kind: ast::ExprKind::Call {
                        function: function(self, "collinear"),
                        args,
                    },
                    span: value_span,
                }
            }
            _ => self.expression(attribute, value),
        }
    }

    /// The whitespace-separated names of an `avg` or `collinear` value, as
    /// positional arguments spanned at their places in the attribute.
    ///
    /// Names separated by commas (`avg="C7, CLAV"`, as in `.skel`) are
    /// reported once and read as if separated by spaces, so that the
    /// names themselves are not reported as unknown.
    fn name_args(&mut self, attribute: &str, value: &AttributeText) -> Vec<ast::Arg> {
        if let Some(comma) = value.text.find(',') {
            let fixed: Vec<&str> = value
                .text
                .split(|c: char| c == ',' || c.is_whitespace())
                .filter(|w| !w.is_empty())
                .collect();
            self.diagnostics.push(
                Diagnostic::new(
                    &codes::INVALID_XML_ATTRIBUTE_VALUE,
                    format!("the names in `{attribute}` are separated by spaces, not commas"),
                )
                .with_primary(
                    self.span(value.file_range(comma..comma + 1)),
                    "a comma between names",
                )
                .with_help(format!("write `{attribute}=\"{}\"`", fixed.join(" "))),
            );
        }
        let mut args = Vec::new();
        let pieces = value.words().into_iter().flat_map(|(word, range)| {
            let mut at = range.start;
            word.split(',')
                .map(move |piece| {
                    let piece_range = at..at + piece.len();
                    at += piece.len() + 1;
                    (piece, piece_range)
                })
                .filter(|(piece, _)| !piece.is_empty())
                .collect::<Vec<_>>()
        });
        for (word, range) in pieces {
            let span = self.span(value.file_range(range));
            self.check_name_length(word, span, "marker");
            let name = ast::Name {
                text: word.to_string(),
                span,
                quoted: !syntax::is_plain_name(word),
            };
            args.push(ast::Arg {
                name: None,
                value: ast::Expr {
                    kind: ast::ExprKind::Name(name),
                    span,
                },
                span,
            });
        }
        args
    }

    /// A rule expression written in an attribute, parsed with the `.skel`
    /// expression grammar; its spans (and those of its diagnostics) are
    /// mapped from the decoded value back into the file.
    fn expression(&mut self, attribute: &roxmltree::Attribute, value: &AttributeText) -> ast::Expr {
        let map = |span: Span| -> Span {
            if span.file == self.file {
                Span::new(self.file, value.file_range(span.range()))
            } else {
                span
            }
        };
        match crate::syntax::parse_expr(self.file, &value.text, 0) {
            Ok(mut expr) => {
                map_expr_spans(&mut expr, &map);
                expr
            }
            Err(diagnostics) => {
                let value_span = self.span(attribute.range_value());
                if diagnostics.is_empty() {
                    self.diagnostics.push(
                        Diagnostic::new(
                            &codes::SYNTAX_ERROR,
                            format!("`{}` is not a rule", value.text),
                        )
                        .with_primary(value_span, "expected a rule expression")
                        .with_help("write a rule as in `.skel`, e.g. `avg(LASI, RASI)`"),
                    );
                }
                for mut diagnostic in diagnostics {
                    for label in &mut diagnostic.labels {
                        label.span = map(label.span);
                    }
                    self.diagnostics.push(diagnostic);
                }
                placeholder_rule(value_span)
            }
        }
    }

    /// A whole attribute value taken as one name (`name`, `marker`,
    /// `markerset`); `None` (reported) when it is empty.
    fn whole_name(
        &mut self,
        attribute: &roxmltree::Attribute,
        value: &AttributeText,
        what: &str,
    ) -> Option<ast::Name> {
        let trimmed = value.text.trim();
        let start = value.text.len() - value.text.trim_start().len();
        let range = value.file_range(start..start + trimmed.len());
        let span = self.span(range);
        if trimmed.is_empty() {
            self.diagnostics.push(
                Diagnostic::new(
                    &codes::INVALID_XML_ATTRIBUTE_VALUE,
                    format!("`{}` is empty", attribute.name()),
                )
                .with_primary(
                    self.span(attribute.range()),
                    format!("expected a {what} name"),
                )
                .with_help(format!("write the {what} name between the quotes")),
            );
            return None;
        }
        self.check_name_length(trimmed, span, what);
        Some(ast::Name {
            text: trimmed.to_string(),
            span,
            quoted: !syntax::is_plain_name(trimmed),
        })
    }

    fn attribute_value(&self, attribute: &roxmltree::Attribute) -> AttributeText {
        let range = attribute.range_value();
        self.text
            .get(range.clone())
            .and_then(|raw| AttributeText::decode(raw, range.start))
            .filter(|decoded| decoded.text == attribute.value())
            // Not expected (roxmltree decoded it differently): every
            // position then maps to the whole value.
            .unwrap_or_else(|| AttributeText::opaque(attribute.value(), range))
    }

    fn check_name_length(&mut self, name: &str, span: Span, what: &str) {
        if name.len() > MAX_NAME_BYTES {
            self.diagnostics.push(crate::syntax::limits::too_long(
                &format!("{what} name"),
                name.len(),
                MAX_NAME_BYTES,
                span,
            ));
        }
    }

    fn depth_ok(&mut self, node: Node, depth: usize) -> bool {
        if depth <= MAX_DEPTH {
            return true;
        }
        if !self.too_deep_reported {
            self.too_deep_reported = true;
            self.diagnostics.push(
                Diagnostic::new(
                    &codes::NESTING_TOO_DEEP,
                    format!("elements are nested more than {MAX_DEPTH} deep"),
                )
                .with_primary(
                    self.span(self.tag_name_range(node)),
                    format!("element at depth {depth}"),
                )
                .with_note("real skeletons are a few dozen joints deep; this element and everything inside it are skipped")
                .with_help("flatten the hierarchy, or check the program that wrote this file"),
            );
        }
        false
    }

    fn unknown_attribute(&mut self, attribute: &roxmltree::Attribute, name: &str, known: &[&str]) {
        let list = crate::resolve::suggest::list(known);
        let mut diagnostic = Diagnostic::new(
            &codes::UNKNOWN_XML_ATTRIBUTE,
            format!("unknown attribute `{name}`"),
        )
        .with_primary(
            self.span(attribute.range_qname()),
            "not an attribute skelc knows",
        )
        .with_note(format!("this element takes {list}"));
        if let Some(close) = closest(name, known) {
            diagnostic = diagnostic.with_help(format!("did you mean `{close}`?"));
        }
        self.diagnostics.push(diagnostic);
    }

    fn unknown_element(&mut self, node: Node, name: &str, known: &[&str]) {
        let mut diagnostic = Diagnostic::new(
            &codes::UNKNOWN_XML_ELEMENT,
            format!("unknown element `<{name}>`"),
        )
        .with_primary(
            self.span(self.tag_name_range(node)),
            "not part of a skeleton file",
        );
        diagnostic = match (closest(name, known), known.is_empty()) {
            (Some(close), _) => diagnostic.with_help(format!("did you mean `<{close}>`?")),
            (None, true) => diagnostic.with_help("this element takes no elements inside it"),
            (None, false) => diagnostic.with_note(format!(
                "only {} can stand here; the elements inside this one are still read",
                known
                    .iter()
                    .map(|k| format!("`<{k}>`"))
                    .collect::<Vec<_>>()
                    .join(" and ")
            )),
        };
        self.diagnostics.push(diagnostic);
    }

    fn stray_text(&mut self, node: Node) {
        let Some(text) = node.text() else { return };
        if text.trim().is_empty() {
            return;
        }
        let range = node.range();
        let raw = self.text.get(range.clone()).unwrap_or("");
        let start = range.start + (raw.len() - raw.trim_start().len());
        let end = range.start + raw.trim_end().len();
        self.diagnostics.push(
            Diagnostic::new(
                &codes::UNKNOWN_XML_ELEMENT,
                format!(
                    "unexpected text `{}` in a skeleton file",
                    shorten(text.trim())
                ),
            )
            .with_primary(
                self.span(start..end.max(start)),
                "text is not part of a skeleton",
            )
            .with_help("joints are elements: put a rule in an attribute, e.g. `marker=\"LKNE\"`"),
        );
    }

    /// An XML comment as `//` line comments (one per non-empty line).
    fn comments(&self, node: Node) -> Vec<ast::Comment> {
        let span = self.span(node.range());
        node.text()
            .unwrap_or("")
            .lines()
            .map(str::trim)
            .filter(|line| !line.is_empty())
            .map(|line| ast::Comment {
                text: format!("// {line}"),
                span,
                trailing: false,
            })
            .collect()
    }

    /// The byte range of an element's name in its start tag.
    fn tag_name_range(&self, node: Node) -> Range<usize> {
        let start = node.range().start + 1;
        let rest = self.text.get(start..).unwrap_or("");
        let length = rest
            .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
            .unwrap_or(rest.len());
        start..start + length
    }

    /// roxmltree's error as a diagnostic at its place in the file.
    fn xml_error(&self, error: &roxmltree::Error) -> Diagnostic {
        use roxmltree::Error as E;
        let end = self.text.len();
        let at = |pos: roxmltree::TextPos| self.offset_of(pos);
        let here = |offset: usize| -> Span {
            let width = self
                .text
                .get(offset..)
                .and_then(|rest| rest.chars().next())
                .map_or(0, char::len_utf8);
            self.span(offset..offset + width)
        };
        let malformed = |message: String, offset: usize, label: &str| {
            Diagnostic::new(&codes::MALFORMED_XML, message).with_primary(here(offset), label)
        };
        // A label over `width` bytes from `offset`, when the text there is
        // what the error names.
        let over = |message: String, offset: usize, expected: &str, label: &str| {
            let span = if self
                .text
                .get(offset..)
                .is_some_and(|t| t.starts_with(expected))
            {
                self.span(offset..offset + expected.len())
            } else {
                here(offset)
            };
            Diagnostic::new(&codes::MALFORMED_XML, message).with_primary(span, label)
        };
        match error {
            E::DtdDetected => {
                let start = self.text.find("<!DOCTYPE").unwrap_or(0);
                let width = if self.text.get(start..).is_some_and(|t| t.starts_with("<!DOCTYPE")) {
                    "<!DOCTYPE".len()
                } else {
                    0
                };
                Diagnostic::new(
                    &codes::XML_DTD_REFUSED,
                    "skeleton files may not have a document type declaration",
                )
                .with_primary(self.span(start..start + width), "DTD here")
                .with_note("skelc never reads DTDs or expands entities, so a file cannot grow without bound or read other files")
                .with_help("remove the `<!DOCTYPE ...>` declaration")
            }
            E::NodesLimitReached => Diagnostic::new(
                &codes::TOO_MANY_ITEMS,
                format!("the file holds more than {MAX_NODES} XML nodes"),
            )
            .with_primary(self.span(0..0), "in this file")
            .with_help("check that this is the skeleton file you meant to pass"),
            E::AttributesLimitReached | E::NamespacesLimitReached => Diagnostic::new(
                &codes::TOO_MANY_ITEMS,
                "the file holds more XML attributes or namespaces than skelc accepts",
            )
            .with_primary(self.span(0..0), "in this file")
            .with_help("check that this is the skeleton file you meant to pass"),
            E::NoRootNode => malformed("the file holds no XML element".into(), end, "no element")
                .with_help("a skeleton file is `<skeleton name=\"...\">...</skeleton>` or the root joint's element"),
            E::UnclosedRootNode => malformed(
                "the XML ends before the root element is closed".into(),
                end,
                "expected a closing tag before here",
            )
            .with_help("close every element: `<knee>...</knee>` or `<knee/>`"),
            E::UnexpectedEndOfStream => malformed(
                "the XML ends in the middle of a tag".into(),
                end,
                "the file ends here",
            )
            .with_help("complete the tag, e.g. with `>` or `/>`"),
            E::UnexpectedCloseTag(expected, actual, pos) => over(
                format!("closing tag `</{actual}>` does not match the open element `<{expected}>`"),
                at(*pos),
                &format!("</{actual}"),
                &format!("expected `</{expected}>`"),
            )
            .with_help(format!("close `<{expected}>` before closing `<{actual}>`")),
            E::DuplicatedAttribute(name, pos) => over(
                format!("attribute `{name}` is given twice"),
                at(*pos),
                name,
                "given again here",
            )
            .with_help("remove one of them"),
            E::UnknownEntityReference(name, pos) => malformed(
                format!("unknown entity `&{name};`"),
                at(*pos),
                "not an XML entity",
            )
            .with_help("the entities are `&lt;`, `&gt;`, `&amp;`, `&apos;` and `&quot;`"),
            E::MalformedEntityReference(pos) => malformed(
                "`&` does not start an entity".into(),
                at(*pos),
                "bare `&`",
            )
            .with_help("write `&amp;` for `&`"),
            E::EntityReferenceLoop(pos) | E::UnexpectedEntityCloseTag(pos) => malformed(
                "entities are not allowed to expand like this".into(),
                at(*pos),
                "here",
            ),
            E::InvalidAttributeValue(pos) => malformed(
                "an attribute value contains `<`".into(),
                at(*pos),
                "`<` inside a value",
            )
            .with_help("write `&lt;` for `<`"),
            E::InvalidName(pos) => malformed(
                "this is not a valid XML name".into(),
                at(*pos),
                "invalid name",
            )
            .with_help("element and attribute names start with a letter or `_`"),
            E::NonXmlChar(c, pos) => malformed(
                format!("the character U+{:04X} is not allowed in XML", u32::from(*c)),
                at(*pos),
                "not allowed",
            ),
            E::InvalidChar(expected, actual, pos) => malformed(
                format!(
                    "expected `{}`, found `{}`",
                    char::from(*expected),
                    printable(*actual)
                ),
                at(*pos),
                &format!("expected `{}` here", char::from(*expected)),
            ),
            E::InvalidChar2(expected, actual, pos) => malformed(
                format!("expected {expected}, found `{}`", printable(*actual)),
                at(*pos),
                &format!("expected {expected} here"),
            ),
            E::InvalidString(expected, pos) => malformed(
                format!("expected `{expected}`"),
                at(*pos),
                &format!("expected `{expected}` here"),
            ),
            E::InvalidComment(pos) => malformed(
                "a comment contains `--` or ends with `-`".into(),
                at(*pos),
                "in this comment",
            )
            .with_help("XML comments may not contain `--`"),
            E::InvalidCharacterData(pos) => malformed(
                "`]]>` is not allowed in text".into(),
                at(*pos),
                "here",
            ),
            E::UnknownNamespace(prefix, pos) => malformed(
                format!("unknown namespace prefix `{prefix}`"),
                at(*pos),
                "undeclared prefix",
            )
            .with_help("skeleton files need no namespaces: remove the prefix"),
            E::UnexpectedDeclaration(pos) => malformed(
                "the `<?xml ...?>` declaration must come first and only once".into(),
                at(*pos),
                "misplaced declaration",
            ),
            other => malformed(
                "the XML is not well-formed".into(),
                at(other.pos()),
                "the XML parser stopped here",
            ),
        }
    }

    /// The byte offset of roxmltree's 1-based row and column (columns count
    /// characters).
    fn offset_of(&self, pos: roxmltree::TextPos) -> usize {
        let mut line_start = 0;
        for _ in 1..pos.row {
            match self.text.get(line_start..).and_then(|rest| rest.find('\n')) {
                Some(newline) => line_start += newline + 1,
                None => return self.text.len(),
            }
        }
        let line = self.text.get(line_start..).unwrap_or("");
        let column = (pos.col as usize).saturating_sub(1);
        line_start
            + line
                .char_indices()
                .nth(column)
                .map_or(line.len(), |(i, _)| i)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Form {
    A,
    B,
}

/// The rule given to a joint whose own rule could not be read (which is
/// reported): a rule marked broken, which no later stage reports again,
/// while the joint keeps its place (rules naming it still resolve).
fn placeholder_rule(span: Span) -> ast::Expr {
    ast::Expr {
        kind: ast::ExprKind::Error { names: Vec::new() },
        span,
    }
}

/// Applies `map` to every span of an expression.
fn map_expr_spans(expr: &mut ast::Expr, map: &dyn Fn(Span) -> Span) {
    expr.span = map(expr.span);
    match &mut expr.kind {
        ast::ExprKind::Name(name) => name.span = map(name.span),
        ast::ExprKind::Call { function, args } => {
            function.span = map(function.span);
            for arg in args {
                arg.span = map(arg.span);
                if let Some(name) = &mut arg.name {
                    name.span = map(name.span);
                }
            }
        }
        ast::ExprKind::Component { component_span, .. } => *component_span = map(*component_span),
        ast::ExprKind::Binary { op_span, .. } => *op_span = map(*op_span),
        ast::ExprKind::Error { names } => {
            for name in names {
                name.span = map(name.span);
            }
        }
        _ => {}
    }
    for child in expr.children_mut() {
        map_expr_spans(child, map);
    }
}

/// The closest known name, for "did you mean".
fn closest<'k>(name: &str, known: &[&'k str]) -> Option<&'k str> {
    if let Some(exact) = known.iter().find(|k| k.eq_ignore_ascii_case(name)) {
        return Some(exact);
    }
    known
        .iter()
        .map(|k| (strsim::normalized_damerau_levenshtein(name, k), *k))
        .filter(|(score, _)| *score >= 0.6)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, k)| k)
}

fn printable(byte: u8) -> String {
    match byte {
        b' '..=b'~' => char::from(byte).to_string(),
        other => format!("\\x{other:02x}"),
    }
}

fn shorten(text: &str) -> String {
    match text.char_indices().nth(30) {
        Some((i, _)) => format!("{}...", &text[..i]),
        None => text.to_string(),
    }
}
