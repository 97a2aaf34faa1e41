//! The server's byte stream: `Content-Length` framed JSON-RPC over any
//! reader and writer (stdin and stdout for `skelc lsp`).
//!
//! `lsp_server`'s own stdio transport stops reading at the first message
//! that is not valid JSON; this one answers it as JSON-RPC says (a parse
//! error, `-32700`, or an invalid request, `-32600`, with a `null` id)
//! and reads on, so that bad input never ends the session.

use std::io::{BufRead, Read, Write};
use std::thread;

use crossbeam_channel::{select, unbounded, Receiver, Sender};
use lsp_server::{Connection, Message};

/// The largest message body read (a `.skel` file is at most 16 MB; its
/// JSON escaping can make it larger).
const MAX_BODY_BYTES: usize = 64 * 1024 * 1024;

/// The threads that move bytes; [`Transport::join`] waits for the writer
/// to send every message the server sent.
pub struct Transport {
    writer: thread::JoinHandle<()>,
}

impl Transport {
    pub fn join(self) {
        let _ = self.writer.join();
    }
}

/// A connection over `input` and `output`, and its threads.
pub fn connect<R, W>(input: R, output: W) -> (Connection, Transport)
where
    R: BufRead + Send + 'static,
    W: Write + Send + 'static,
{
    let (to_server, from_client) = unbounded::<Message>();
    let (to_client, from_server) = unbounded::<Message>();
    let (raw_out, raw_in) = unbounded::<String>();
    thread::Builder::new()
        .name("skelc-lsp-reader".into())
        .spawn(move || read_loop(input, to_server, raw_out))
        .ok();
    let writer = thread::Builder::new()
        .name("skelc-lsp-writer".into())
        .spawn(move || write_loop(output, from_server, raw_in))
        .unwrap_or_else(|_| thread::spawn(|| ()));
    (
        Connection {
            sender: to_client,
            receiver: from_client,
        },
        Transport { writer },
    )
}

fn read_loop<R: BufRead>(mut input: R, to_server: Sender<Message>, raw: Sender<String>) {
    loop {
        let body = match read_frame(&mut input) {
            Frame::End => return,
            Frame::Skipped(why) => {
                eprintln!("skelc lsp: skipped a message: {why}");
                continue;
            }
            Frame::Body(body) => body,
        };
        match parse(&body) {
            Ok(message) => {
                let exit = matches!(&message, Message::Notification(n) if n.method == "exit");
                if to_server.send(message).is_err() || exit {
                    return;
                }
            }
            Err(answer) => {
                eprintln!("skelc lsp: answered a malformed message with an error");
                if raw.send(answer).is_err() {
                    return;
                }
            }
        }
    }
}

enum Frame {
    Body(Vec<u8>),
    Skipped(String),
    End,
}

/// Reads the headers and body of one message.
fn read_frame<R: BufRead>(input: &mut R) -> Frame {
    let mut length: Option<usize> = None;
    let mut bad_header = None;
    let mut saw_header = false;
    loop {
        let mut line = Vec::new();
        match input.read_until(b'\n', &mut line) {
            Ok(0) | Err(_) => return Frame::End,
            Ok(_) => {}
        }
        let text = String::from_utf8_lossy(&line);
        let text = text.trim_end_matches(['\r', '\n']);
        if text.is_empty() {
            if saw_header {
                break;
            }
            continue;
        }
        saw_header = true;
        match text.split_once(':') {
            Some((name, value)) if name.trim().eq_ignore_ascii_case("content-length") => {
                match value.trim().parse::<usize>() {
                    Ok(n) => length = Some(n),
                    Err(_) => bad_header = Some(format!("bad Content-Length `{}`", value.trim())),
                }
            }
            Some(_) => {}
            None => bad_header = Some(format!("malformed header line `{text}`")),
        }
    }
    let Some(length) = length else {
        return Frame::Skipped(bad_header.unwrap_or_else(|| "no Content-Length header".into()));
    };
    if length > MAX_BODY_BYTES {
        // Drain it so the next frame starts where it should.
        let _ = std::io::copy(
            &mut input.by_ref().take(length as u64),
            &mut std::io::sink(),
        );
        return Frame::Skipped(format!("a body of {length} bytes is too large"));
    }
    let mut body = vec![0; length];
    if input.read_exact(&mut body).is_err() {
        return Frame::End;
    }
    Frame::Body(body)
}

/// A message, or the error response that answers a malformed one.
fn parse(body: &[u8]) -> Result<Message, String> {
    let value: serde_json::Value = match serde_json::from_slice(body) {
        Ok(value) => value,
        Err(e) => {
            return Err(error_response(
                serde_json::Value::Null,
                -32700,
                &format!("parse error: {e}"),
            ))
        }
    };
    let id = value.get("id").cloned().unwrap_or(serde_json::Value::Null);
    let shaped = value.is_object()
        && (value.get("method").is_some_and(|m| m.is_string())
            || value.get("result").is_some()
            || value.get("error").is_some());
    if !shaped {
        return Err(error_response(
            id,
            -32600,
            "invalid request: not a JSON-RPC message",
        ));
    }
    serde_json::from_value::<Message>(value)
        .map_err(|e| error_response(id, -32600, &format!("invalid request: {e}")))
}

fn error_response(id: serde_json::Value, code: i32, message: &str) -> String {
    // JSON-RPC's id of an answer to an unreadable request is null.
    let id = match id {
        serde_json::Value::Number(_) | serde_json::Value::String(_) => id,
        _ => serde_json::Value::Null,
    };
    serde_json::json!({
        "jsonrpc": "2.0",
        "id": id,
        "error": { "code": code, "message": message },
    })
    .to_string()
}

fn write_loop<W: Write>(mut output: W, messages: Receiver<Message>, raw: Receiver<String>) {
    loop {
        let written = select! {
            recv(messages) -> message => match message {
                Ok(message) => message.write(&mut output),
                Err(_) => return,
            },
            recv(raw) -> text => match text {
                Ok(text) => write!(output, "Content-Length: {}\r\n\r\n{text}", text.len())
                    .and_then(|()| output.flush()),
                Err(_) => continue,
            },
        };
        if written.is_err() {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn malformed_bodies_are_answered_and_reading_goes_on() {
        assert!(parse(b"{\"jsonrpc\":").unwrap_err().contains("-32700"));
        assert!(parse(b"[1, 2]").unwrap_err().contains("-32600"));
        let answer = parse(b"{\"jsonrpc\":\"2.0\",\"id\":7}").unwrap_err();
        assert!(answer.contains("\"id\":7"), "{answer}");
        let ok = parse(br#"{"jsonrpc":"2.0","id":1,"method":"shutdown"}"#);
        assert!(matches!(ok, Ok(Message::Request(_))));
        let mut input: &[u8] = b"Content-Length: 2\r\n\r\n{}Content-Length: x\r\n\r\n";
        assert!(matches!(read_frame(&mut input), Frame::Body(b) if b == b"{}"));
        assert!(matches!(read_frame(&mut input), Frame::Skipped(_)));
        assert!(matches!(read_frame(&mut input), Frame::End));
    }
}
