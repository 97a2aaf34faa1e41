//! The session: the handshake, the documents the editor has open, the
//! debounced checks, and the dispatch of requests to [`super::features`].
//!
//! Synchronous: one thread reads messages and answers them in order.
//! After a change, a document is checked once no change has come for
//! [`Options::debounce`]; a request about a document waiting for its check
//! checks it first, so answers always describe the text as it is.

use std::collections::{HashMap, HashSet};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crossbeam_channel::RecvTimeoutError;
use lsp_server::{Connection, ErrorCode, Message, Notification, Request, RequestId, Response};
use lsp_types::{
    notification::Notification as _, request::Request as _, CompletionOptions,
    DidChangeTextDocumentParams, DidCloseTextDocumentParams, DidOpenTextDocumentParams,
    HoverProviderCapability, InitializeParams, MessageType, OneOf, PublishDiagnosticsParams,
    ServerCapabilities, ServerInfo, TextDocumentSyncCapability, TextDocumentSyncKind, Uri,
};

use super::analysis::{self, Analysis, CaptureFacts, OpenFiles};
use super::position::LineIndex;
use super::project::{self, ClientOptions};

/// How the server behaves (the defaults are `skelc lsp`'s).
#[derive(Debug, Clone)]
pub struct Options {
    /// How long after the last change a document is checked.
    pub debounce: Duration,
    /// For the tests of the server's recovery: a request of this method
    /// panics inside its handler.
    #[doc(hidden)]
    pub panic_on: Option<String>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            debounce: Duration::from_millis(25),
            panic_on: None,
        }
    }
}

/// One open document.
pub struct Document {
    pub uri: Uri,
    /// Its path, for a `file:` URI.
    pub path: Option<PathBuf>,
    pub text: String,
    pub version: i32,
    pub index: LineIndex,
    /// The check of the current text (`None` while one is due).
    pub analysis: Option<Analysis>,
}

impl Document {
    /// The name the document has in diagnostics and for `use` paths.
    pub fn name(&self) -> String {
        match &self.path {
            Some(path) => path.display().to_string(),
            None => self.uri.as_str().to_string(),
        }
    }
}

/// The documents, by URI.
#[derive(Default)]
pub struct Documents {
    pub by_uri: HashMap<String, Document>,
}

impl OpenFiles for Documents {
    fn text_of(&self, path: &Path) -> Option<String> {
        self.by_uri
            .values()
            .find(|d| d.path.as_deref() == Some(path))
            .map(|d| d.text.clone())
    }
}

/// The server's state.
pub struct Server<'c> {
    connection: &'c Connection,
    options: Options,
    pub client: ClientOptions,
    /// The workspace folders (for rename across files).
    pub roots: Vec<PathBuf>,
    pub documents: Documents,
    /// Documents waiting for their check, and when it is due.
    due: HashMap<String, Instant>,
    shutdown: bool,
    /// The capture read for hover and completion, with its file's length
    /// and modification time when it was read.
    capture: Option<(
        PathBuf,
        u64,
        Option<std::time::SystemTime>,
        std::rc::Rc<CaptureFacts>,
    )>,
    /// The last capture failure shown to the user, to show each once.
    shown_failure: Option<String>,
}

/// Runs a session on `connection` until the client says `exit` or the
/// connection closes: the handshake, then every message. `Ok(true)` when
/// the client shut the server down first (exit code 0), `Ok(false)` when
/// it did not (exit code 1, as the protocol says).
pub fn serve(connection: &Connection, options: Options) -> Result<bool, String> {
    let (id, params) = connection
        .initialize_start()
        .map_err(|e| format!("no initialize request: {e}"))?;
    let params: InitializeParams = serde_json::from_value(params).unwrap_or_default();
    let roots = workspace_roots(&params);
    let client = ClientOptions::from_json(
        params.initialization_options.as_ref(),
        roots.first().map(PathBuf::as_path),
    );
    let result = serde_json::json!({
        "capabilities": capabilities(),
        "serverInfo": ServerInfo {
            name: "skelc".into(),
            version: Some(env!("CARGO_PKG_VERSION").into()),
        },
    });
    connection
        .initialize_finish(id, result)
        .map_err(|e| format!("the handshake failed: {e}"))?;
    let mut server = Server {
        connection,
        options,
        client,
        roots,
        documents: Documents::default(),
        due: HashMap::new(),
        shutdown: false,
        capture: None,
        shown_failure: None,
    };
    server.run()
}

fn workspace_roots(params: &InitializeParams) -> Vec<PathBuf> {
    let mut roots: Vec<PathBuf> = params
        .workspace_folders
        .iter()
        .flatten()
        .filter_map(|f| super::uri::to_path(&f.uri))
        .collect();
    #[allow(deprecated)]
    if roots.is_empty() {
        roots.extend(params.root_uri.as_ref().and_then(super::uri::to_path));
    }
    roots
}

fn capabilities() -> ServerCapabilities {
    ServerCapabilities {
        text_document_sync: Some(TextDocumentSyncCapability::Kind(
            TextDocumentSyncKind::INCREMENTAL,
        )),
        document_symbol_provider: Some(OneOf::Left(true)),
        definition_provider: Some(OneOf::Left(true)),
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        completion_provider: Some(CompletionOptions {
            trigger_characters: Some(vec![" ".into(), "(".into(), ",".into()]),
            ..CompletionOptions::default()
        }),
        document_formatting_provider: Some(OneOf::Left(true)),
        rename_provider: Some(OneOf::Left(true)),
        ..ServerCapabilities::default()
    }
}

impl Server<'_> {
    fn run(&mut self) -> Result<bool, String> {
        loop {
            let next = self.due.values().min().copied();
            let message = match next {
                Some(when) => match self.connection.receiver.recv_deadline(when) {
                    Ok(message) => message,
                    Err(RecvTimeoutError::Timeout) => {
                        self.check_due(Instant::now());
                        continue;
                    }
                    Err(RecvTimeoutError::Disconnected) => return Ok(self.shutdown),
                },
                None => match self.connection.receiver.recv() {
                    Ok(message) => message,
                    Err(_) => return Ok(self.shutdown),
                },
            };
            match message {
                Message::Request(request) => self.request(request),
                Message::Notification(notification) => {
                    if notification.method == lsp_types::notification::Exit::METHOD {
                        return Ok(self.shutdown);
                    }
                    let _ = self.guarded(&notification.method.clone(), |server| {
                        server.notification(notification)
                    });
                }
                Message::Response(_) => {}
            }
        }
    }

    /// Runs `f`, catching a panic: it is logged and `Err` says what
    /// failed; the session goes on.
    fn guarded<T>(&mut self, what: &str, f: impl FnOnce(&mut Self) -> T) -> Result<T, String> {
        match catch_unwind(AssertUnwindSafe(|| f(self))) {
            Ok(value) => Ok(value),
            Err(payload) => {
                let reason = payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "no message".into());
                let message =
                    format!("skelc lsp: `{what}` failed inside skelc (a bug in skelc): {reason}");
                self.log(MessageType::ERROR, &message);
                Err(message)
            }
        }
    }

    fn send(&self, message: Message) {
        // A closed connection ends the loop at the next receive.
        let _ = self.connection.sender.send(message);
    }

    pub fn notify<N: lsp_types::notification::Notification>(&self, params: N::Params) {
        self.send(Message::Notification(Notification::new(
            N::METHOD.to_string(),
            params,
        )));
    }

    pub fn log(&self, typ: MessageType, message: &str) {
        self.notify::<lsp_types::notification::LogMessage>(lsp_types::LogMessageParams {
            typ,
            message: message.to_string(),
        });
    }

    fn request(&mut self, request: Request) {
        let id = request.id.clone();
        if request.method == lsp_types::request::Shutdown::METHOD {
            self.shutdown = true;
            self.send(Message::Response(Response::new_ok(id, ())));
            return;
        }
        if self.shutdown {
            self.respond_error(id, ErrorCode::InvalidRequest, "the server is shutting down");
            return;
        }
        let method = request.method.clone();
        let answer = self.guarded(&method, |server| {
            if server.options.panic_on.as_deref() == Some(request.method.as_str()) {
                panic!("the test's planned panic in `{}`", request.method);
            }
            super::features::dispatch(server, &request.method, request.params)
        });
        match answer {
            Ok(Ok(value)) => self.send(Message::Response(Response::new_ok(id, value))),
            Ok(Err((code, message))) => self.respond_error(id, code, &message),
            Err(message) => self.respond_error(id, ErrorCode::InternalError, &message),
        }
    }

    fn respond_error(&self, id: RequestId, code: ErrorCode, message: &str) {
        self.send(Message::Response(Response::new_err(
            id,
            code as i32,
            message.to_string(),
        )));
    }

    fn notification(&mut self, notification: Notification) {
        use lsp_types::notification::{
            DidChangeTextDocument, DidCloseTextDocument, DidOpenTextDocument,
        };
        let params = notification.params;
        match notification.method.as_str() {
            DidOpenTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<DidOpenTextDocumentParams>(params) {
                    self.open(p);
                }
            }
            DidChangeTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<DidChangeTextDocumentParams>(params) {
                    self.change(p);
                }
            }
            DidCloseTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<DidCloseTextDocumentParams>(params) {
                    self.close(p);
                }
            }
            _ => {}
        }
    }

    fn open(&mut self, params: DidOpenTextDocumentParams) {
        let item = params.text_document;
        let key = item.uri.as_str().to_string();
        let document = Document {
            path: super::uri::to_path(&item.uri),
            index: LineIndex::new(&item.text),
            uri: item.uri,
            text: item.text,
            version: item.version,
            analysis: None,
        };
        self.documents.by_uri.insert(key.clone(), document);
        self.check(&key);
    }

    fn change(&mut self, params: DidChangeTextDocumentParams) {
        let key = params.text_document.uri.as_str().to_string();
        let Some(document) = self.documents.by_uri.get_mut(&key) else {
            return;
        };
        for change in params.content_changes {
            match change.range {
                Some(range) => {
                    let bytes = document.index.bytes(&document.text, range);
                    document.text.replace_range(bytes, &change.text);
                }
                None => document.text = change.text,
            }
            document.index = LineIndex::new(&document.text);
        }
        document.version = params.text_document.version;
        document.analysis = None;
        self.due.insert(key, Instant::now() + self.options.debounce);
    }

    fn close(&mut self, params: DidCloseTextDocumentParams) {
        let key = params.text_document.uri.as_str().to_string();
        self.due.remove(&key);
        if let Some(document) = self.documents.by_uri.remove(&key) {
            self.publish(document.uri, Vec::new(), None);
            // Files that use it read it from the disk again.
            if let Some(path) = document.path {
                self.check_dependents(&path, &HashSet::new());
            }
        }
    }

    /// Checks every document whose check is due by `now`.
    fn check_due(&mut self, now: Instant) {
        let due: Vec<String> = self
            .due
            .iter()
            .filter(|(_, when)| **when <= now)
            .map(|(key, _)| key.clone())
            .collect();
        for key in due {
            let _ = self.guarded("check", |server| server.check(&key));
        }
    }

    /// Makes sure the document's analysis is of its current text.
    pub fn fresh(&mut self, uri: &Uri) -> Option<&Document> {
        let key = uri.as_str().to_string();
        if self.documents.by_uri.get(&key)?.analysis.is_none() {
            self.check(&key);
        }
        self.documents.by_uri.get(&key)
    }

    /// Checks one document, publishes its diagnostics, then re-checks the
    /// open documents that use it.
    fn check(&mut self, key: &str) {
        self.due.remove(key);
        let mut checked = HashSet::new();
        checked.insert(key.to_string());
        self.check_one(key);
        let path = self.documents.by_uri.get(key).and_then(|d| d.path.clone());
        if let Some(path) = path {
            self.check_dependents(&path, &checked);
        }
    }

    fn check_one(&mut self, key: &str) {
        let Some(document) = self.documents.by_uri.get(key) else {
            return;
        };
        let analysis = analysis::analyze(
            &document.name(),
            &document.text,
            &self.documents,
            Some(&self.client),
        );
        let diagnostics = super::convert::diagnostics(&analysis, &document.index);
        let (uri, version) = (document.uri.clone(), document.version);
        if let Some(failure) = &analysis.capture_failure {
            if self.shown_failure.as_ref() != Some(failure) {
                self.shown_failure = Some(failure.clone());
                self.notify::<lsp_types::notification::ShowMessage>(lsp_types::ShowMessageParams {
                    typ: MessageType::WARNING,
                    message: format!("skelc: the project's capture cannot be read: {failure}"),
                });
            }
        }
        if let Some(document) = self.documents.by_uri.get_mut(key) {
            document.analysis = Some(analysis);
        }
        self.publish(uri, diagnostics, Some(version));
    }

    /// Re-checks the open documents that import `path` (directly or not).
    fn check_dependents(&mut self, path: &Path, checked: &HashSet<String>) {
        let canonical = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        let dependents: Vec<String> = self
            .documents
            .by_uri
            .iter()
            .filter(|(key, _)| !checked.contains(*key))
            .filter(|(_, d)| {
                d.analysis
                    .as_ref()
                    .is_none_or(|a| a.loaded.iter().any(|l| l == &canonical || l == path))
            })
            .map(|(key, _)| key.clone())
            .collect();
        for key in dependents {
            self.due.remove(&key);
            self.check_one(&key);
        }
    }

    fn publish(&self, uri: Uri, diagnostics: Vec<lsp_types::Diagnostic>, version: Option<i32>) {
        self.notify::<lsp_types::notification::PublishDiagnostics>(PublishDiagnosticsParams {
            uri,
            diagnostics,
            version,
        });
    }

    /// The project's capture, read (or re-read when it changed on disk).
    pub fn capture_facts(&mut self, path: Option<&Path>) -> Option<std::rc::Rc<CaptureFacts>> {
        let (settings, _) =
            project::settings_for(path, &self.client, &mut crate::source::SourceMap::new());
        let capture = settings.capture?;
        let metadata = std::fs::metadata(&capture).ok()?;
        let stamp = (metadata.len(), metadata.modified().ok());
        if let Some((cached, len, modified, facts)) = &self.capture {
            if cached == &capture && (*len, *modified) == stamp {
                return Some(facts.clone());
            }
        }
        let facts = std::rc::Rc::new(analysis::read_capture(&capture, settings.keep_zeros)?);
        self.capture = Some((capture, stamp.0, stamp.1, facts.clone()));
        Some(facts)
    }
}
