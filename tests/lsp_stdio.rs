//! `skelc lsp` as an editor starts it: the built binary on stdin and
//! stdout, framed JSON-RPC, from the handshake to a clean exit; and
//! malformed messages answered without ending the session.

use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

use serde_json::{json, Value};

struct Session {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
}

impl Session {
    fn start() -> Session {
        let mut child = Command::new(env!("CARGO_BIN_EXE_skelc"))
            .args(["lsp", "--stdio"])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("start skelc lsp");
        let stdin = child.stdin.take().expect("stdin");
        let stdout = BufReader::new(child.stdout.take().expect("stdout"));
        Session {
            child,
            stdin,
            stdout,
        }
    }

    fn send_raw(&mut self, body: &str) {
        write!(self.stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).expect("write");
        self.stdin.flush().expect("flush");
    }

    fn send(&mut self, message: Value) {
        self.send_raw(&message.to_string());
    }

    fn receive(&mut self) -> Value {
        let mut length = 0;
        loop {
            let mut line = String::new();
            assert!(
                self.stdout.read_line(&mut line).expect("read") > 0,
                "the server closed stdout"
            );
            let line = line.trim_end();
            if line.is_empty() {
                break;
            }
            if let Some(n) = line.strip_prefix("Content-Length: ") {
                length = n.parse().expect("a length");
            }
        }
        let mut body = vec![0; length];
        self.stdout.read_exact(&mut body).expect("a body");
        serde_json::from_slice(&body).expect("JSON")
    }

    /// The next message that is not a log message.
    fn next(&mut self) -> Value {
        loop {
            let message = self.receive();
            if message["method"] != "window/logMessage" {
                return message;
            }
        }
    }
}

#[test]
fn a_session_over_stdio_from_initialize_to_exit() {
    let dir = tempfile::tempdir().expect("a folder");
    let uri = skelc::lsp::uri::from_path(&dir.path().join("two.skel")).expect("a uri");
    let mut session = Session::start();
    session.send(
        json!({"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"capabilities": {}}}),
    );
    let answer = session.next();
    assert_eq!(answer["id"], 1);
    assert_eq!(answer["result"]["serverInfo"]["name"], "skelc");
    session.send(json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}));
    let broken = "markerset m { A }\nskeleton s : m {\n    joint root = avg(A, Q) {\n        joint knee = Zed\n    }\n}\n";
    session.send(json!({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {
        "textDocument": {"uri": uri.as_str(), "languageId": "skel", "version": 1, "text": broken}}}));
    let published = session.next();
    assert_eq!(published["method"], "textDocument/publishDiagnostics");
    let codes: Vec<&Value> = published["params"]["diagnostics"]
        .as_array()
        .expect("a list")
        .iter()
        .map(|d| &d["code"])
        .collect();
    assert_eq!(codes, [&json!("E0221"), &json!("E0221")]);
    let clean = broken.replace("Q", "A").replace("Zed", "A");
    session.send(
        json!({"jsonrpc": "2.0", "method": "textDocument/didChange", "params": {
        "textDocument": {"uri": uri.as_str(), "version": 2},
        "contentChanges": [{"text": clean}]}}),
    );
    let published = session.next();
    assert_eq!(published["params"]["version"], 2);
    assert_eq!(published["params"]["diagnostics"], json!([]));
    session.send(json!({"jsonrpc": "2.0", "id": 2, "method": "shutdown"}));
    assert_eq!(
        session.next(),
        json!({"jsonrpc": "2.0", "id": 2, "result": null})
    );
    session.send(json!({"jsonrpc": "2.0", "method": "exit"}));
    let status = session.child.wait().expect("the server exits");
    assert_eq!(status.code(), Some(0));
}

#[test]
fn malformed_json_rpc_is_answered_per_the_protocol_and_the_session_goes_on() {
    let mut session = Session::start();
    session.send_raw("{\"jsonrpc\": \"2.0\", \"id\": 1, \"method\": ");
    let parse_error = session.next();
    assert_eq!(parse_error["jsonrpc"], "2.0");
    assert_eq!(
        (
            parse_error["id"].clone(),
            parse_error["error"]["code"].clone()
        ),
        (Value::Null, json!(-32700))
    );
    session.send_raw("[1, 2, 3]");
    let invalid = session.next();
    assert_eq!(
        (invalid["id"].clone(), invalid["error"]["code"].clone()),
        (Value::Null, json!(-32600))
    );
    session.send(
        json!({"jsonrpc": "2.0", "id": 1, "method": "initialize", "params": {"capabilities": {}}}),
    );
    assert_eq!(session.next()["id"], 1);
    session.send(json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}));
    session.send(json!({"jsonrpc": "2.0", "method": "exit"}));
    // Exit without shutdown: exit code 1, as the protocol says.
    assert_eq!(session.child.wait().expect("exits").code(), Some(1));
}
