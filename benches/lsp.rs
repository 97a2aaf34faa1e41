//! How soon the language server publishes diagnostics after a change.
//!
//! For the generated skeletons of the `check` benchmark (1,000 joints as
//! `skelc fmt` lays them out, and the 10,000-joint files of both
//! layouts), an in-process server (`Connection::memory()`) gets a small
//! edit (a comment line added or removed at the end) and the time until
//! its `publishDiagnostics` for that version arrives is measured: the
//! median of several runs, with no debounce (the check alone), and for
//! the 1,000-joint file also with the server's default debounce, which is
//! what an editor sees. Beside it, the baseline in the same run: what
//! `skelc check FILE` does, in process (read, parse, resolve, render).
//!
//! Run with `cargo bench --bench lsp`. Targets (issue 11): 50 ms for 1,000
//! joints, 150 ms for 10,000 (medians). Figures go to `docs/performance.md`.

use std::path::Path;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use lsp_server::{Connection, Message, Notification, Request, RequestId};
use serde_json::{json, Value};
use skelc::diagnostics::render::{render, Format};

#[path = "common/skeleton.rs"]
mod skeleton;
use skeleton::{generate, Layout};

const RUNS: usize = 15;

fn median(mut times: Vec<Duration>) -> Duration {
    times.sort();
    times[times.len() / 2]
}

fn ms(d: Duration) -> String {
    format!("{:.1} ms", d.as_secs_f64() * 1000.0)
}

struct Server {
    client: Connection,
    thread: JoinHandle<Result<bool, String>>,
}

fn start(debounce: Duration) -> Server {
    let (server, client) = Connection::memory();
    let thread = std::thread::spawn(move || {
        let options = skelc::lsp::Options {
            debounce,
            ..skelc::lsp::Options::default()
        };
        skelc::lsp::serve(&server, options)
    });
    let init = Request::new(
        RequestId::from(1),
        "initialize".into(),
        json!({ "capabilities": {} }),
    );
    client.sender.send(Message::Request(init)).expect("send");
    loop {
        if let Ok(Message::Response(_)) = client.receiver.recv() {
            break;
        }
    }
    notify(&client, "initialized", json!({}));
    Server { client, thread }
}

fn notify(client: &Connection, method: &str, params: Value) {
    client
        .sender
        .send(Message::Notification(Notification::new(
            method.into(),
            params,
        )))
        .expect("send");
}

/// Waits for the diagnostics of `version`; returns how many there were.
fn published(client: &Connection, version: i32) -> usize {
    loop {
        match client.receiver.recv().expect("the server runs") {
            Message::Notification(n)
                if n.method == "textDocument/publishDiagnostics"
                    && n.params["version"] == version =>
            {
                return n.params["diagnostics"].as_array().map_or(0, Vec::len);
            }
            _ => {}
        }
    }
}

/// The median time from a change to its diagnostics.
fn change_latency(path: &Path, text: &str, debounce: Duration) -> Duration {
    let server = start(debounce);
    let uri = skelc::lsp::uri::from_path(path).expect("a uri");
    let uri = uri.as_str();
    notify(
        &server.client,
        "textDocument/didOpen",
        json!({
            "textDocument": { "uri": uri, "languageId": "skel", "version": 1, "text": text }
        }),
    );
    assert_eq!(
        published(&server.client, 1),
        0,
        "the generated file checks clean"
    );
    let end = text.lines().count() as u32;
    let mut times = Vec::new();
    for run in 0..RUNS {
        let version = run as i32 + 2;
        // Odd runs add a comment line at the end, even runs remove it.
        let change = if run % 2 == 0 {
            json!({ "range": { "start": { "line": end, "character": 0 }, "end": { "line": end, "character": 0 } }, "text": "// edited\n" })
        } else {
            json!({ "range": { "start": { "line": end, "character": 0 }, "end": { "line": end + 1, "character": 0 } }, "text": "" })
        };
        let start = Instant::now();
        notify(
            &server.client,
            "textDocument/didChange",
            json!({
                "textDocument": { "uri": uri, "version": version },
                "contentChanges": [change],
            }),
        );
        let found = published(&server.client, version);
        times.push(start.elapsed());
        assert_eq!(found, 0);
    }
    let shutdown = Request::new(RequestId::from(2), "shutdown".into(), Value::Null);
    server
        .client
        .sender
        .send(Message::Request(shutdown))
        .expect("send");
    notify(&server.client, "exit", Value::Null);
    let _ = server.thread.join();
    median(times)
}

/// The median time of `skelc check FILE`'s work, in process.
fn check_baseline(path: &Path) -> Duration {
    let times = (0..RUNS)
        .map(|_| {
            let start = Instant::now();
            let compiled = skelc::cli::compile::compile_file(path, None).expect("readable");
            let text = render(
                Format::Human,
                &compiled.diagnostics,
                &compiled.sources,
                false,
            );
            let elapsed = start.elapsed();
            assert!(text.is_empty(), "{text}");
            elapsed
        })
        .collect();
    median(times)
}

fn main() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let cases = [
        (1_000, "formatted", Layout::Formatted),
        (10_000, "compact", Layout::Compact),
        (10_000, "formatted", Layout::Formatted),
    ];
    let default_debounce = skelc::lsp::Options::default().debounce;
    for (joints, layout_name, layout) in cases {
        let text = generate(joints, layout);
        let path = dir.join(format!("lsp_{layout_name}_{joints}.skel"));
        std::fs::write(&path, &text).expect("write the generated skeleton");
        let lsp = change_latency(&path, &text, Duration::ZERO);
        let check = check_baseline(&path);
        println!(
            "{layout_name}, {joints} joints ({:.2} MB): change -> diagnostics {} (median of {RUNS}), in-process `check` {}, ratio {:.2}",
            text.len() as f64 / 1e6,
            ms(lsp),
            ms(check),
            lsp.as_secs_f64() / check.as_secs_f64().max(1e-9)
        );
        if joints == 1_000 {
            let debounced = change_latency(&path, &text, default_debounce);
            println!(
                "{layout_name}, {joints} joints, with the default {} debounce: change -> diagnostics {}",
                ms(default_debounce),
                ms(debounced)
            );
        }
    }
}
