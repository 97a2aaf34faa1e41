//! The requests: document symbols, go to definition, hover, completion,
//! formatting and rename. Each reads the document's [`Analysis`] (the
//! library's stages' output) and never parses or resolves on its own.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use lsp_server::ErrorCode;
use lsp_types::request::{
    Completion, DocumentSymbolRequest, Formatting, GotoDefinition, HoverRequest, Rename,
    Request as _,
};
use lsp_types::{
    CompletionItem, CompletionItemKind, CompletionParams, CompletionResponse,
    DocumentFormattingParams, DocumentSymbol, DocumentSymbolParams, DocumentSymbolResponse,
    GotoDefinitionParams, GotoDefinitionResponse, Hover, HoverContents, HoverParams,
    InsertTextFormat, Location, MarkupContent, MarkupKind, Position, Range, RenameParams,
    SymbolKind, TextEdit, Uri, WorkspaceEdit,
};
use serde::de::DeserializeOwned;
use serde_json::Value;

use super::analysis::{Analysis, CaptureFacts};
use super::navigate::{self, Found, World};
use super::position::LineIndex;
use super::server::{Document, Server};
use crate::source::Span;
use crate::syntax::ast;

/// An error answer: its code and message.
pub type Failure = (ErrorCode, String);

fn params<P: DeserializeOwned>(value: Value) -> Result<P, Failure> {
    serde_json::from_value(value)
        .map_err(|e| (ErrorCode::InvalidParams, format!("invalid params: {e}")))
}

fn json<T: serde::Serialize>(value: T) -> Result<Value, Failure> {
    serde_json::to_value(value).map_err(|e| (ErrorCode::InternalError, e.to_string()))
}

/// Answers one request.
pub fn dispatch(server: &mut Server<'_>, method: &str, value: Value) -> Result<Value, Failure> {
    match method {
        DocumentSymbolRequest::METHOD => {
            let p: DocumentSymbolParams = params(value)?;
            json(document(server, &p.text_document.uri)?.map(symbols))
        }
        GotoDefinition::METHOD => {
            let p: GotoDefinitionParams = params(value)?;
            let at = p.text_document_position_params;
            json(definition(server, &at.text_document.uri, at.position)?)
        }
        HoverRequest::METHOD => {
            let p: HoverParams = params(value)?;
            let at = p.text_document_position_params;
            json(hover(server, &at.text_document.uri, at.position)?)
        }
        Completion::METHOD => {
            let p: CompletionParams = params(value)?;
            let at = p.text_document_position;
            json(completion(server, &at.text_document.uri, at.position)?)
        }
        Formatting::METHOD => {
            let p: DocumentFormattingParams = params(value)?;
            json(document(server, &p.text_document.uri)?.and_then(format))
        }
        Rename::METHOD => {
            let p: RenameParams = params(value)?;
            let at = p.text_document_position;
            json(rename(
                server,
                &at.text_document.uri,
                at.position,
                &p.new_name,
            )?)
        }
        other => Err((
            ErrorCode::MethodNotFound,
            format!("skelc lsp does not answer `{other}`"),
        )),
    }
}

/// The open document, checked; `None` for a document the editor never
/// opened.
fn document<'s>(server: &'s mut Server<'_>, uri: &Uri) -> Result<Option<&'s Document>, Failure> {
    Ok(server.fresh(uri))
}

fn analysis_of(document: &Document) -> Option<&Analysis> {
    document.analysis.as_ref()
}

// ---- document symbols ------------------------------------------------------

#[allow(deprecated)]
fn symbol(
    name: &str,
    detail: Option<String>,
    kind: SymbolKind,
    range: Range,
    selection: Range,
    children: Vec<DocumentSymbol>,
) -> DocumentSymbol {
    DocumentSymbol {
        name: name.to_string(),
        detail,
        kind,
        tags: None,
        deprecated: None,
        range,
        selection_range: selection,
        children: (!children.is_empty()).then_some(children),
    }
}

/// Skeletons, marker sets, and each skeleton's joint tree as written.
fn symbols(document: &Document) -> DocumentSymbolResponse {
    let Some(analysis) = analysis_of(document) else {
        return DocumentSymbolResponse::Nested(Vec::new());
    };
    let text = document.text.as_str();
    let index = &document.index;
    let range = |span: Span| index.range(text, span.range());
    fn joint(j: &ast::Joint, text: &str, range: &dyn Fn(Span) -> Range) -> DocumentSymbol {
        let children = j.children.iter().map(|c| joint(c, text, range)).collect();
        let rule = text.get(j.rule.span.range()).map(str::to_string);
        symbol(
            &j.name.text,
            rule,
            SymbolKind::FIELD,
            range(j.span),
            range(j.name.span),
            children,
        )
    }
    let mut out = Vec::new();
    for item in &analysis.ast.items {
        match item {
            ast::Item::Use(_) => {}
            ast::Item::MarkerSet(set) => {
                let markers = set
                    .markers
                    .iter()
                    .map(|m| {
                        let r = range(m.name.span);
                        symbol(&m.name.text, None, SymbolKind::CONSTANT, r, r, Vec::new())
                    })
                    .collect();
                let detail = Some(crate::diagnostics::words::count(
                    set.markers.len(),
                    "marker",
                ));
                out.push(symbol(
                    &set.name.text,
                    detail,
                    SymbolKind::ENUM,
                    range(set.span),
                    range(set.name.span),
                    markers,
                ));
            }
            ast::Item::Skeleton(s) => {
                let joints = s
                    .body
                    .iter()
                    .filter_map(|st| match st {
                        ast::Statement::Joint(j) => Some(joint(j, text, &range)),
                        _ => None,
                    })
                    .collect();
                let mut detail = Vec::new();
                if let Some(set) = &s.markerset {
                    detail.push(format!(": {}", set.text));
                }
                if let Some(base) = &s.extends {
                    detail.push(format!("extends {}", base.text));
                }
                let detail = (!detail.is_empty()).then(|| detail.join(" "));
                out.push(symbol(
                    &s.name.text,
                    detail,
                    SymbolKind::CLASS,
                    range(s.span),
                    range(s.name.span),
                    joints,
                ));
            }
        }
    }
    DocumentSymbolResponse::Nested(out)
}

// ---- what is where ---------------------------------------------------------

/// A document's analysis with the trees of its imports, for lookups.
struct Context<'d> {
    document: &'d Document,
    analysis: &'d Analysis,
    imported: Vec<ast::File>,
}

impl<'d> Context<'d> {
    fn new(document: &'d Document) -> Option<Context<'d>> {
        let analysis = analysis_of(document)?;
        Some(Context {
            document,
            analysis,
            imported: analysis.imported_trees(),
        })
    }

    fn world(&self) -> World<'_> {
        World {
            files: std::iter::once(&self.analysis.ast)
                .chain(self.imported.iter())
                .collect(),
        }
    }

    fn offset(&self, position: Position) -> usize {
        self.document.index.offset(&self.document.text, position)
    }

    /// A span of the root or an imported file as a location.
    fn location(&self, span: Span) -> Option<Location> {
        if span.file == self.analysis.root {
            let range = self.document.index.range(&self.document.text, span.range());
            return Some(Location::new(self.document.uri.clone(), range));
        }
        super::convert::location(&self.analysis.sources, span)
    }

    /// The text of any span of the analysis.
    fn slice(&self, span: Span) -> &str {
        self.analysis.sources.slice(span)
    }
}

/// What a name used in a skeleton refers to.
enum Meaning<'a> {
    Joint(&'a ast::Skeleton, &'a ast::Joint),
    Marker(Option<&'a ast::MarkerSet>),
}

fn meaning<'a>(
    world: &World<'a>,
    root: &'a ast::File,
    skeleton: &'a ast::Skeleton,
    name: &str,
) -> Meaning<'a> {
    match world.joint(root, skeleton, name) {
        Some((_, owner, joint)) => Meaning::Joint(owner, joint),
        None => Meaning::Marker(world.set_of(root, skeleton).map(|(_, set)| set)),
    }
}

// ---- go to definition ------------------------------------------------------

fn definition(
    server: &mut Server<'_>,
    uri: &Uri,
    position: Position,
) -> Result<Option<GotoDefinitionResponse>, Failure> {
    let path = server
        .documents
        .by_uri
        .get(uri.as_str())
        .and_then(|d| d.path.clone());
    let capture = server.capture_facts(path.as_deref());
    let Some(document) = server.fresh(uri) else {
        return Ok(None);
    };
    let Some(context) = Context::new(document) else {
        return Ok(None);
    };
    let world = context.world();
    let root = &context.analysis.ast;
    let offset = context.offset(position);
    let Some(found) = navigate::find(root, offset) else {
        return Ok(None);
    };
    let location = match found {
        Found::JointDef { joint, .. } => context.location(joint.name.span),
        Found::Reference { skeleton, name } => match meaning(&world, root, skeleton, &name.text) {
            Meaning::Joint(_, joint) => context.location(joint.name.span),
            Meaning::Marker(Some(set)) => set
                .markers
                .iter()
                .find(|m| m.name.text == name.text)
                .and_then(|m| context.location(m.name.span)),
            Meaning::Marker(None) => capture
                .as_deref()
                .and_then(|c| capture_column(c, &name.text)),
        },
        Found::MarkerDef { name, .. } => context.location(name.span),
        Found::Extends { name, .. } => world
            .skeleton(&name.text)
            .and_then(|(_, s)| context.location(s.name.span)),
        Found::SetRef { name } => world
            .markerset(&name.text)
            .and_then(|(_, s)| context.location(s.name.span)),
        Found::Use(u) => used_file(context.document, &u.path)
            .and_then(|p| super::uri::from_path(&p))
            .map(|uri| Location::new(uri, Range::default())),
        Found::Allow(_) | Found::Function(_) => None,
    };
    Ok(location.map(GotoDefinitionResponse::Scalar))
}

/// The column of the capture's header that names `marker`.
fn capture_column(capture: &CaptureFacts, marker: &str) -> Option<Location> {
    let column = capture.header.markers.iter().find(|m| m.name == marker)?;
    let mut location = super::convert::location(&capture.sources, column.span)?;
    location.uri = super::uri::from_path(&capture.path)?;
    Some(location)
}

/// The file `use "PATH"` of the document loads (the binary's copy for
/// `std/`), if it exists.
fn used_file(document: &Document, path: &str) -> Option<PathBuf> {
    let name = super::convert::loaded_name(&document.name(), path);
    let file = super::convert::path_of_name(&name)?;
    file.is_file().then_some(file)
}

// ---- hover -----------------------------------------------------------------

fn markdown(value: String, range: Option<Range>) -> Hover {
    Hover {
        contents: HoverContents::Markup(MarkupContent {
            kind: MarkupKind::Markdown,
            value,
        }),
        range,
    }
}

fn hover(server: &mut Server<'_>, uri: &Uri, position: Position) -> Result<Option<Hover>, Failure> {
    let path = server
        .documents
        .by_uri
        .get(uri.as_str())
        .and_then(|d| d.path.clone());
    let capture = server.capture_facts(path.as_deref());
    let (settings, _) = super::project::settings_for(
        path.as_deref(),
        &server.client,
        &mut crate::source::SourceMap::new(),
    );
    let (capture_path, keep_zeros) = (settings.capture, settings.keep_zeros);
    let Some(document) = server.fresh(uri) else {
        return Ok(None);
    };
    let Some(context) = Context::new(document) else {
        return Ok(None);
    };
    let offset = context.offset(position);
    let mut sections = diagnostic_explanations(&context, offset);
    let world = context.world();
    let root = &context.analysis.ast;
    let mut range = None;
    if let Some(found) = navigate::find(root, offset) {
        let about = match found {
            Found::JointDef { skeleton, joint } => {
                range = context.location(joint.name.span).map(|l| l.range);
                Some(joint_hover(
                    &context,
                    &world,
                    skeleton,
                    joint,
                    capture_path.as_deref(),
                    keep_zeros,
                ))
            }
            Found::Reference { skeleton, name } => {
                range = context.location(name.span).map(|l| l.range);
                match meaning(&world, root, skeleton, &name.text) {
                    Meaning::Joint(owner, joint) => Some(joint_hover(
                        &context,
                        &world,
                        owner,
                        joint,
                        capture_path.as_deref(),
                        keep_zeros,
                    )),
                    Meaning::Marker(set) => Some(marker_hover(&name.text, set, capture.as_deref())),
                }
            }
            Found::MarkerDef { set, name } => {
                range = context.location(name.span).map(|l| l.range);
                Some(marker_hover(&name.text, Some(set), capture.as_deref()))
            }
            Found::Allow(lint) => crate::diagnostics::codes::lint_named(&lint.text).map(code_text),
            Found::Function(name) => crate::resolve::SIGNATURES
                .iter()
                .find(|(f, _)| *f == name.text)
                .map(|(_, signature)| format!("```skel\n{signature}\n```")),
            Found::Extends { name, .. } => Some(format!("**skeleton** `{}`", name.text)),
            Found::SetRef { name } => world.markerset(&name.text).map(|(_, set)| {
                format!(
                    "**marker set** `{}`: {}",
                    set.name.text,
                    crate::diagnostics::words::count(set.markers.len(), "marker")
                )
            }),
            Found::Use(u) => Some(format!("imports `{}`", u.path)),
        };
        sections.extend(about);
    }
    if sections.is_empty() {
        return Ok(None);
    }
    Ok(Some(markdown(sections.join("\n\n---\n\n"), range)))
}

fn code_text(code: &crate::diagnostics::Code) -> String {
    format!(
        "**{}** `{}`: {}\n\n{}",
        code.id, code.name, code.summary, code.explanation
    )
}

/// The explanations of the codes of the diagnostics at `offset`.
fn diagnostic_explanations(context: &Context<'_>, offset: usize) -> Vec<String> {
    let mut codes: Vec<&crate::diagnostics::Code> = Vec::new();
    for d in &context.analysis.diagnostics {
        let Some(label) = d.primary() else { continue };
        let here = label.span.file == context.analysis.root
            && (label.span.start as usize) <= offset
            && offset <= label.span.end as usize;
        if here && !codes.iter().any(|c| c.id == d.code.id) {
            codes.push(d.code);
        }
    }
    codes.into_iter().map(code_text).collect()
}

fn joint_hover(
    context: &Context<'_>,
    world: &World<'_>,
    skeleton: &ast::Skeleton,
    joint: &ast::Joint,
    capture: Option<&Path>,
    keep_zeros: bool,
) -> String {
    let mut out = format!(
        "**joint** `{}` of `{}`\n\n```skel\njoint {} = {}\n```",
        joint.name.text,
        skeleton.name.text,
        joint.name.text,
        context.slice(joint.rule.span)
    );
    for doc in &joint.docs {
        out.push_str(&format!("\n\n{}", doc.trim()));
    }
    // The resolved skeleton, when the document's skeleton resolved
    // (inherited joints are shown as the derived skeleton has them).
    let here = World::skeleton_at(&context.analysis.ast, joint.span.start as usize)
        .filter(|_| joint.span.file == context.analysis.root)
        .map(|s| s.name.text.as_str())
        .unwrap_or(skeleton.name.text.as_str());
    let _ = world;
    let resolved = context
        .analysis
        .program
        .skeletons
        .iter()
        .find(|s| s.name == here)
        .or_else(|| {
            context
                .analysis
                .program
                .skeletons
                .iter()
                .find(|s| s.joints.iter().any(|j| j.name == joint.name.text))
        });
    let Some(ir) = resolved else {
        out.push_str("\n\nparent, orient and pose: the skeleton has errors, so it is not resolved");
        return out;
    };
    let Some(index) = ir.joints.iter().position(|j| j.name == joint.name.text) else {
        return out;
    };
    let resolved_joint = &ir.joints[index];
    match resolved_joint.parent {
        Some(parent) => out.push_str(&format!("\n\nparent: `{}`", ir.joint(parent).name)),
        None => out.push_str("\n\nparent: none (the root joint)"),
    }
    let point = |p: &Option<crate::resolve::ir::Point>, default: &str| match p {
        Some(p) => format!("`{}`", context.slice(p.span())),
        None => default.to_string(),
    };
    out.push_str(&format!(
        "\n\norient: aim = {}, up = {}",
        point(&resolved_joint.orient.aim, "the first child (default)"),
        point(&resolved_joint.orient.up, "the second child (default)")
    ));
    if let Some(capture) = capture {
        out.push_str(&rest_position(ir, index, capture, keep_zeros));
    }
    out
}

/// The joint's position in the rest pose `skelc build` uses by default.
fn rest_position(
    ir: &crate::resolve::ir::Skeleton,
    index: usize,
    capture: &Path,
    keep_zeros: bool,
) -> String {
    let mut sources = crate::source::SourceMap::new();
    let Ok(file) = crate::cli::inputs::open_capture(capture) else {
        return String::new();
    };
    let name = capture.display().to_string();
    let Ok((reader, _)) = crate::cli::inputs::read_capture_header(&name, file, &mut sources, None)
    else {
        return String::new();
    };
    let reader = reader.keep_zeros(keep_zeros);
    let options = crate::eval::Options::default();
    let (posed, _) = crate::eval::evaluate(ir, reader, &mut sources, &options);
    let Some(posed) = posed else {
        return "\n\nrest pose: cannot be evaluated on the capture (see its diagnostics)".into();
    };
    let Some(joint) = posed.joints.get(index) else {
        return String::new();
    };
    let p = joint.position;
    format!(
        "\n\nrest pose, {}: ({:.2}, {:.2}, {:.2}) {} in Maya's axes",
        posed.pose.describe(),
        p.x,
        p.y,
        p.z,
        options.scene_unit.suffix()
    )
}

fn marker_hover(
    name: &str,
    set: Option<&ast::MarkerSet>,
    capture: Option<&CaptureFacts>,
) -> String {
    let mut out = match set {
        Some(set) => format!("**marker** `{name}` of the set `{}`", set.name.text),
        None => format!("**marker** `{name}` (the skeleton has no marker set)"),
    };
    if let Some(capture) = capture {
        let file = capture.path.display();
        match capture.header.marker_index(name) {
            Some(i) => {
                let frames = capture.summary.frames;
                let missing = capture.summary.missing.get(i).copied().unwrap_or(0);
                out.push_str(&format!(
                    "\n\ncapture `{file}`: column {} of {}; present in {} of {}",
                    i + 1,
                    capture.header.markers.len(),
                    frames.saturating_sub(missing),
                    crate::diagnostics::words::count(frames, "frame")
                ));
                match capture.summary.gaps.get(i).filter(|g| g.frames() > 0) {
                    Some(gaps) => out.push_str(&format!(
                        "; gaps: {} ({})",
                        gaps.describe_runs(),
                        gaps.describe_encodings()
                    )),
                    None => out.push_str("; no gaps"),
                }
            }
            None => out.push_str(&format!("\n\ncapture `{file}`: no such marker")),
        }
    }
    out
}

// ---- completion ------------------------------------------------------------

fn item(label: &str, kind: CompletionItemKind, detail: Option<String>) -> CompletionItem {
    CompletionItem {
        label: label.to_string(),
        kind: Some(kind),
        detail,
        ..CompletionItem::default()
    }
}

fn completion(
    server: &mut Server<'_>,
    uri: &Uri,
    position: Position,
) -> Result<Option<CompletionResponse>, Failure> {
    let path = server
        .documents
        .by_uri
        .get(uri.as_str())
        .and_then(|d| d.path.clone());
    let capture = server.capture_facts(path.as_deref());
    let Some(document) = server.fresh(uri) else {
        return Ok(None);
    };
    let Some(context) = Context::new(document) else {
        return Ok(None);
    };
    let offset = context.offset(position);
    let text = document.text.as_str();
    let line_start = text[..offset].rfind(['\n', '\r']).map_or(0, |i| i + 1);
    let before = &text[line_start..offset];
    let words: Vec<&str> = before.split_whitespace().collect();
    let partial = !before.ends_with(char::is_whitespace);
    // The word before the one being typed (or the last word, after a space).
    let keyword = match (partial, words.len()) {
        (true, n) if n >= 2 => Some(words[n - 2]),
        (false, n) if n >= 1 => Some(words[n - 1]),
        _ => None,
    };
    let world = context.world();
    let mut items = Vec::new();
    if let Some(number) = trailing_number(before) {
        for unit in [ast::Unit::Mm, ast::Unit::Cm, ast::Unit::M] {
            let mut i = item(
                unit.suffix(),
                CompletionItemKind::UNIT,
                Some(format!("{number}{}", unit.suffix())),
            );
            i.filter_text = Some(format!("{number}{}", unit.suffix()));
            items.push(i);
        }
        return Ok(Some(CompletionResponse::Array(items)));
    }
    match keyword {
        Some("allow") => {
            for code in crate::diagnostics::codes::ALL {
                if let Some(lint) = code.lint {
                    items.push(item(
                        lint.name,
                        CompletionItemKind::VALUE,
                        Some(format!("{}: {}", code.id, code.summary)),
                    ));
                }
            }
            return Ok(Some(CompletionResponse::Array(items)));
        }
        Some("extends") => {
            for file in &world.files {
                for s in file.skeletons() {
                    items.push(item(&s.name.text, CompletionItemKind::CLASS, None));
                }
            }
            return Ok(Some(CompletionResponse::Array(items)));
        }
        _ => {}
    }
    let root = &context.analysis.ast;
    let Some(skeleton) = World::skeleton_at(root, offset) else {
        return Ok(Some(CompletionResponse::Array(items)));
    };
    for joint in world.joints(root, skeleton) {
        let rule = context.slice(joint.rule.span).to_string();
        items.push(item(
            &joint.name.text,
            CompletionItemKind::FIELD,
            Some(format!("joint = {rule}")),
        ));
    }
    match world.set_of(root, skeleton) {
        Some((_, set)) => {
            for marker in &set.markers {
                items.push(item(
                    &marker.name.text,
                    CompletionItemKind::CONSTANT,
                    Some(format!("marker of `{}`", set.name.text)),
                ));
            }
        }
        None => {
            for column in capture.iter().flat_map(|c| &c.header.markers) {
                items.push(item(
                    &column.name,
                    CompletionItemKind::CONSTANT,
                    Some("marker of the capture".into()),
                ));
            }
        }
    }
    for (function, signature) in crate::resolve::SIGNATURES {
        let mut i = item(
            function,
            CompletionItemKind::FUNCTION,
            Some(signature.to_string()),
        );
        i.insert_text = Some(snippet(signature));
        i.insert_text_format = Some(InsertTextFormat::SNIPPET);
        items.push(i);
    }
    Ok(Some(CompletionResponse::Array(items)))
}

/// `collinear(A, B, at = H)` as a snippet with a tab stop per argument.
fn snippet(signature: &str) -> String {
    let Some((name, args)) = signature.split_once('(') else {
        return signature.to_string();
    };
    let args = args.trim_end_matches(')');
    let stops: Vec<String> = args
        .split(", ")
        .enumerate()
        .map(|(i, arg)| match arg.split_once(" = ") {
            Some((key, value)) => format!("{key} = ${{{}:{value}}}", i + 1),
            None if arg == "..." => arg.to_string(),
            None => format!("${{{}:{arg}}}", i + 1),
        })
        .collect();
    format!("{name}({})", stops.join(", "))
}

/// The number the text before the cursor ends with (`-20`, `0.5`), when
/// the cursor stands right after it.
fn trailing_number(before: &str) -> Option<&str> {
    let start = before
        .char_indices()
        .rev()
        .take_while(|(_, c)| c.is_ascii_digit() || *c == '.' || *c == '-')
        .last()
        .map(|(i, _)| i)?;
    let number = &before[start..];
    let word_before = before[..start].chars().next_back();
    let digits = number.chars().any(|c| c.is_ascii_digit())
        && number.ends_with(|c: char| c.is_ascii_digit());
    let standalone = word_before.is_none_or(|c| !(c.is_alphanumeric() || c == '_' || c == '"'));
    (digits && standalone).then_some(number)
}

// ---- formatting ------------------------------------------------------------

/// The whole document in `skelc fmt`'s layout; `None` when it has syntax
/// errors (never formatted, as with `skelc fmt`) or is already formatted.
fn format(document: &Document) -> Option<Vec<TextEdit>> {
    let analysis = analysis_of(document)?;
    if super::is_xml_name(&document.name()) {
        return None;
    }
    let root = analysis.root;
    let syntax_error = analysis.diagnostics.iter().any(|d| {
        d.is_error()
            && d.code.id.starts_with("E01")
            && d.primary().is_some_and(|l| l.span.file == root)
    });
    if syntax_error {
        return None;
    }
    let formatted = crate::format::format_file(&analysis.ast);
    if formatted == document.text {
        return Some(Vec::new());
    }
    let end = document.index.position(&document.text, document.text.len());
    Some(vec![TextEdit::new(
        Range::new(Position::new(0, 0), end),
        formatted,
    )])
}

// ---- rename ----------------------------------------------------------------

// `WorkspaceEdit::changes` is keyed by `Uri`, whose parsed form clippy
// takes for interior mutability; its hash and equality are of the text.
#[allow(clippy::mutable_key_type)]
fn rename(
    server: &mut Server<'_>,
    uri: &Uri,
    position: Position,
    new_name: &str,
) -> Result<Option<WorkspaceEdit>, Failure> {
    if !crate::syntax::is_plain_name(new_name) {
        return Err((
            ErrorCode::InvalidParams,
            format!("`{new_name}` cannot be a joint name: a joint name is an identifier that is not a keyword"),
        ));
    }
    let Some(document) = server.fresh(uri) else {
        return Ok(None);
    };
    let Some(context) = Context::new(document) else {
        return Ok(None);
    };
    let world = context.world();
    let root = &context.analysis.ast;
    let offset = context.offset(position);
    let (owner, joint) = match navigate::find(root, offset) {
        Some(Found::JointDef { skeleton, joint }) => (skeleton, joint),
        Some(Found::Reference { skeleton, name }) => {
            match meaning(&world, root, skeleton, &name.text) {
                Meaning::Joint(owner, joint) => (owner, joint),
                Meaning::Marker(_) => {
                    return Err((
                        ErrorCode::InvalidParams,
                        format!(
                            "`{}` is a marker, not a joint: markers are named by the capture",
                            name.text
                        ),
                    ))
                }
            }
        }
        _ => return Ok(None),
    };
    let old = joint.name.text.clone();
    let owner_name = owner.name.text.clone();
    let defining_file = context.analysis.sources.name(joint.span.file).to_string();
    if defining_file.starts_with("std/") {
        return Err((
            ErrorCode::InvalidParams,
            format!("`{old}` is a joint of `{defining_file}`, which ships with skelc and cannot be renamed"),
        ));
    }
    let defining_key = canonical(&defining_file);
    drop(world);
    drop(context);
    // Every skeleton file of the workspace that is the defining file or
    // reaches it through `use`.
    let mut changes: HashMap<Uri, Vec<TextEdit>> = HashMap::new();
    for (file_uri, text, analysis) in workspace_files(server) {
        let root_key = canonical(analysis.sources.name(analysis.root));
        let reaches = root_key == defining_key || analysis.loaded.contains(&defining_key);
        if !reaches {
            continue;
        }
        let imported = analysis.imported_trees();
        let world = World {
            files: std::iter::once(&analysis.ast)
                .chain(imported.iter())
                .collect(),
        };
        let index = LineIndex::new(&text);
        let mut edits: Vec<Range> = Vec::new();
        let root = &analysis.ast;
        for skeleton in root.skeletons() {
            let chain = world.chain(root, skeleton);
            if !chain.iter().any(|(_, s)| s.name.text == owner_name) {
                continue;
            }
            for j in navigate::own_joints(skeleton) {
                if j.name.text == old && skeleton.name.text == owner_name {
                    edits.push(index.range(&text, j.name.span.range()));
                }
            }
            for name in navigate::references(skeleton) {
                if name.text != old {
                    continue;
                }
                let means_it = world
                    .joint(root, skeleton, &old)
                    .is_some_and(|(_, s, _)| s.name.text == owner_name);
                if means_it {
                    edits.push(index.range(&text, name.span.range()));
                }
            }
        }
        edits.dedup();
        if !edits.is_empty() {
            changes.entry(file_uri).or_default().extend(
                edits
                    .into_iter()
                    .map(|r| TextEdit::new(r, new_name.to_string())),
            );
        }
    }
    Ok(Some(WorkspaceEdit {
        changes: Some(changes),
        ..WorkspaceEdit::default()
    }))
}

/// A file's canonical path (its name when it is not on disk).
fn canonical(name: &str) -> PathBuf {
    std::fs::canonicalize(name).unwrap_or_else(|_| PathBuf::from(name))
}

/// The `.skel` files of the workspace folders (at most this many).
const MAX_WORKSPACE_FILES: usize = 2_000;

/// Every skeleton file to consider for a rename, open or on disk, with
/// its text and its check (without the capture).
fn workspace_files(server: &mut Server<'_>) -> Vec<(Uri, String, Analysis)> {
    let mut paths: Vec<PathBuf> = Vec::new();
    for root in server.roots.clone() {
        collect_skel_files(&root, 0, &mut paths);
    }
    let mut out = Vec::new();
    let open: Vec<String> = server.documents.by_uri.keys().cloned().collect();
    for key in open {
        let Some(uri) = server.documents.by_uri.get(&key).map(|d| d.uri.clone()) else {
            continue;
        };
        server.fresh(&uri);
        if let Some(document) = server.documents.by_uri.get(&key) {
            if let Some(path) = &document.path {
                paths.retain(|p| p != path);
            }
            let analysis =
                super::analysis::analyze(&document.name(), &document.text, &server.documents, None);
            out.push((document.uri.clone(), document.text.clone(), analysis));
        }
    }
    for path in paths {
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        let Some(uri) = super::uri::from_path(&path) else {
            continue;
        };
        let analysis =
            super::analysis::analyze(&path.display().to_string(), &text, &server.documents, None);
        out.push((uri, text, analysis));
    }
    out
}

fn collect_skel_files(dir: &Path, depth: usize, out: &mut Vec<PathBuf>) {
    if depth > 8 || out.len() >= MAX_WORKSPACE_FILES {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for path in entries {
        let hidden = path
            .file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.starts_with('.') || n == "target" || n == "node_modules");
        if hidden {
            continue;
        }
        if path.is_dir() {
            collect_skel_files(&path, depth + 1, out);
        } else if path.extension().is_some_and(|e| e == "skel") && out.len() < MAX_WORKSPACE_FILES {
            out.push(path);
        }
    }
}
