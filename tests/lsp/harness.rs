#![allow(dead_code)]
//! An in-process client for the language server: `Connection::memory()`,
//! the handshake, requests with their answers, and the notifications the
//! server sends meanwhile.

use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::thread::JoinHandle;
use std::time::Duration;

use lsp_server::{Connection, Message, Notification, Request, RequestId, ResponseError};
use serde_json::{json, Value};

/// A response, its result or its error.
#[derive(Debug)]
pub struct Answer {
    pub result: Option<Value>,
    pub error: Option<ResponseError>,
}

pub struct Client {
    pub connection: Connection,
    server: Option<JoinHandle<Result<bool, String>>>,
    next_id: i32,
    /// Notifications received while waiting for something else.
    pub pending: VecDeque<Notification>,
    /// The workspace folder (a temporary directory) and its URI.
    pub dir: tempfile::TempDir,
}

/// The method whose request the test server panics in.
pub const PANIC_METHOD: &str = "skelc/testPanic";

const WAIT: Duration = Duration::from_secs(30);

impl Client {
    /// A server with these `initializationOptions`, files written into a
    /// fresh workspace folder first.
    pub fn start(files: &[(&str, &str)], options: Value) -> Client {
        let dir = tempfile::tempdir().expect("a temporary folder");
        for (name, text) in files {
            let path = dir.path().join(name);
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent).expect("a folder");
            }
            std::fs::write(path, text).expect("write a file");
        }
        let (server_side, client_side) = Connection::memory();
        let server = std::thread::spawn(move || {
            let options = skelc::lsp::Options {
                debounce: Duration::ZERO,
                panic_on: Some(PANIC_METHOD.into()),
            };
            skelc::lsp::serve(&server_side, options)
        });
        let mut client = Client {
            connection: client_side,
            server: Some(server),
            next_id: 0,
            pending: VecDeque::new(),
            dir,
        };
        let root = client.uri("");
        let answer = client.request(
            "initialize",
            json!({
                "processId": null,
                "rootUri": root,
                "workspaceFolders": [{ "uri": root, "name": "workspace" }],
                "capabilities": {},
                "initializationOptions": options,
            }),
        );
        assert!(answer.error.is_none(), "{answer:?}");
        client.notify("initialized", json!({}));
        client
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// The `file:` URI of a file of the workspace (`""`: the folder).
    pub fn uri(&self, name: &str) -> String {
        let path = if name.is_empty() {
            self.dir.path().to_path_buf()
        } else {
            self.path(name)
        };
        skelc::lsp::uri::from_path(&path)
            .expect("a uri")
            .as_str()
            .to_string()
    }

    pub fn notify(&self, method: &str, params: Value) {
        self.connection
            .sender
            .send(Message::Notification(Notification::new(
                method.into(),
                params,
            )))
            .expect("the server is running");
    }

    pub fn request(&mut self, method: &str, params: Value) -> Answer {
        self.next_id += 1;
        let id = RequestId::from(self.next_id);
        self.connection
            .sender
            .send(Message::Request(Request::new(
                id.clone(),
                method.into(),
                params,
            )))
            .expect("the server is running");
        loop {
            match self.connection.receiver.recv_timeout(WAIT) {
                Ok(Message::Response(response)) if response.id == id => {
                    return match response.response_result {
                        Ok(result) => Answer {
                            result: Some(result),
                            error: None,
                        },
                        Err(error) => Answer {
                            result: None,
                            error: Some(error),
                        },
                    }
                }
                Ok(Message::Notification(n)) => self.pending.push_back(n),
                Ok(other) => panic!("unexpected message {other:?}"),
                Err(e) => panic!("no answer to `{method}`: {e}"),
            }
        }
    }

    /// The result of a request that must succeed.
    pub fn result(&mut self, method: &str, params: Value) -> Value {
        let response = self.request(method, params);
        assert!(response.error.is_none(), "{method}: {:?}", response.error);
        response.result.unwrap_or(Value::Null)
    }

    pub fn open(&self, name: &str, text: &str) {
        self.notify(
            "textDocument/didOpen",
            json!({ "textDocument": {
                "uri": self.uri(name), "languageId": "skel", "version": 1, "text": text,
            }}),
        );
    }

    /// Replaces the whole text of a document.
    pub fn change_all(&self, name: &str, version: i32, text: &str) {
        self.notify(
            "textDocument/didChange",
            json!({
                "textDocument": { "uri": self.uri(name), "version": version },
                "contentChanges": [{ "text": text }],
            }),
        );
    }

    /// The next notification of `method`.
    pub fn next_notification(&mut self, method: &str) -> Value {
        if let Some(i) = self.pending.iter().position(|n| n.method == method) {
            return self.pending.remove(i).map(|n| n.params).unwrap_or_default();
        }
        loop {
            match self.connection.receiver.recv_timeout(WAIT) {
                Ok(Message::Notification(n)) if n.method == method => return n.params,
                Ok(Message::Notification(n)) => self.pending.push_back(n),
                Ok(other) => panic!("unexpected message {other:?}"),
                Err(e) => panic!("no `{method}`: {e}"),
            }
        }
    }

    /// The next diagnostics published for `name`.
    pub fn diagnostics(&mut self, name: &str) -> Value {
        let uri = self.uri(name);
        if let Some(i) = self
            .pending
            .iter()
            .position(|n| n.method == "textDocument/publishDiagnostics" && n.params["uri"] == uri)
        {
            return self.pending.remove(i).map(|n| n.params).unwrap_or_default();
        }
        loop {
            let params = self.next_notification("textDocument/publishDiagnostics");
            if params["uri"] == uri {
                return params;
            }
        }
    }

    /// The JSON with the workspace's URI and path written `[DIR]` and the
    /// std copies' folder `[STD]`, so that expected JSON is stable.
    pub fn redact(&self, value: &Value) -> Value {
        let mut text = value.to_string();
        text = text.replace(&self.uri(""), "file://[DIR]");
        text = text.replace(&self.dir.path().display().to_string(), "[DIR]");
        if let Some(std) = skelc::lsp::std_files::path("human") {
            let folder = std.parent().unwrap_or(Path::new("/")).to_path_buf();
            let uri = skelc::lsp::uri::from_path(&folder).expect("a uri");
            text = text.replace(uri.as_str(), "file://[STD]");
        }
        serde_json::from_str(&text).expect("still JSON")
    }

    /// Shuts the server down and waits for it to end.
    pub fn shutdown(mut self) {
        let answer = self.request("shutdown", Value::Null);
        assert!(answer.error.is_none());
        self.notify("exit", Value::Null);
        let server = self.server.take().expect("running");
        assert_eq!(server.join().expect("no panic"), Ok(true));
    }
}

pub fn position(line: u32, character: u32) -> Value {
    json!({ "line": line, "character": character })
}
