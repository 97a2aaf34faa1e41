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
mod completion;
mod definition;
mod format;
mod hover;
mod rename;
mod symbols;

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
            json(document(server, &p.text_document.uri)?.map(symbols::symbols))
        }
        GotoDefinition::METHOD => {
            let p: GotoDefinitionParams = params(value)?;
            let at = p.text_document_position_params;
            json(definition::definition(
                server,
                &at.text_document.uri,
                at.position,
            )?)
        }
        HoverRequest::METHOD => {
            let p: HoverParams = params(value)?;
            let at = p.text_document_position_params;
            json(hover::hover(server, &at.text_document.uri, at.position)?)
        }
        Completion::METHOD => {
            let p: CompletionParams = params(value)?;
            let at = p.text_document_position;
            json(completion::completion(
                server,
                &at.text_document.uri,
                at.position,
            )?)
        }
        Formatting::METHOD => {
            let p: DocumentFormattingParams = params(value)?;
            json(document(server, &p.text_document.uri)?.and_then(format::format))
        }
        Rename::METHOD => {
            let p: RenameParams = params(value)?;
            let at = p.text_document_position;
            json(rename::rename(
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

/// The file behind an open document (`None` for an unsaved one).
fn file_of(server: &Server<'_>, uri: &Uri) -> Option<PathBuf> {
    server
        .documents
        .by_uri
        .get(uri.as_str())
        .and_then(|d| d.path.clone())
}

/// The open document behind `uri`, checked, with its imports' trees;
/// `None` for a document the editor never opened or that has no analysis.
fn context<'s>(server: &'s mut Server<'_>, uri: &Uri) -> Option<Context<'s>> {
    server.fresh(uri).and_then(Context::new)
}

fn analysis_of(document: &Document) -> Option<&Analysis> {
    document.analysis.as_ref()
}

// ---- what is where ----------------------------------------------------------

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
    Value(&'a ast::Skeleton, navigate::Declaration<'a>),
    Marker(Option<&'a ast::MarkerSet>),
}

fn meaning<'a>(
    world: &World<'a>,
    root: &'a ast::File,
    skeleton: &'a ast::Skeleton,
    name: &str,
) -> Meaning<'a> {
    // A name is a joint, else a `let` or parameter, else a marker (the
    // resolver's order).
    if let Some((_, owner, joint)) = world.joint(root, skeleton, name) {
        return Meaning::Joint(owner, joint);
    }
    if let Some((owner, decl)) = world.value(root, skeleton, name) {
        return Meaning::Value(owner, decl);
    }
    Meaning::Marker(world.set_of(root, skeleton).map(|(_, set)| set))
}
