//! The language server, in process: one protocol test per feature, each
//! comparing the server's JSON with the expected JSON (snapshots in
//! `tests/snapshots/lsp__*.snap`, workspace paths written `[DIR]`, the
//! std copies' folder `[STD]`).

#[path = "lsp/harness.rs"]
mod harness;

use harness::{position, Client, PANIC_METHOD};
use serde_json::{json, Value};

/// The protocol position of the `nth` (0-based) `needle` in `text`, plus
/// `shift` bytes.
fn at(text: &str, needle: &str, nth: usize, shift: usize) -> Value {
    let offset = text
        .match_indices(needle)
        .nth(nth)
        .map(|(i, _)| i + shift)
        .unwrap_or_else(|| panic!("`{needle}` #{nth} in the text"));
    let index = skelc::lsp::position::LineIndex::new(text);
    serde_json::to_value(index.position(text, offset)).expect("json")
}

fn doc(client: &Client, name: &str, position: Value) -> Value {
    json!({ "textDocument": { "uri": client.uri(name) }, "position": position })
}

const BASE: &str = "\
markerset lab { LASI RASI LKNE RKNE }

skeleton legs : lab {
    joint root = avg(LASI, RASI) {
        joint left_knee = LKNE
        joint right_knee = RKNE
    }
}
";

const MAIN: &str = "\
use \"base\"

skeleton hero extends legs {
    allow unpaired_joint
    joint left_foot = offset(left_knee, y = -40cm) under left_knee
}
";

/// Markers A, B, C over 4 frames; B is missing in frames 2 and 3.
const CAPTURE: &str = "PathFileType\t4\t(X/Y/Z)\tcapture.trc
DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames
100\t100\t4\t3\tmm\t100\t1\t4
Frame#\tTime\tA\t\t\tB\t\t\tC\t\t
\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3

1\t0.00\t0\t1000\t0\t100\t1000\t0\t50\t500\t0
2\t0.01\t0\t1000\t0\t\t\t\t50\t500\t0
3\t0.02\t0\t1000\t0\t\t\t\t50\t500\t0
4\t0.03\t0\t1000\t0\t100\t1000\t0\t50\t500\t0
";

const ON_CAPTURE: &str = "\
skeleton s {
    joint root = avg(A, B) {
        joint knee = C
    }
}
";

#[test]
fn diagnostics_on_open_and_on_change_as_check_gives_them() {
    let mut client = Client::start(&[], Value::Null);
    let text = "\
markerset lab { A B C }

skeleton s : lab {
    joint root = avg(A, Q) {
        joint knee = Zed
    }
}
";
    client.open("s.skel", text);
    let published = client.diagnostics("s.skel");
    insta::assert_json_snapshot!("diagnostics_on_open", client.redact(&published));
    // Two errors and the warning for the unused marker, mapped.
    let severities: Vec<&Value> = published["diagnostics"]
        .as_array()
        .expect("a list")
        .iter()
        .map(|d| &d["severity"])
        .collect();
    assert_eq!(severities, [&json!(1), &json!(1), &json!(2)]);
    client.change_all("s.skel", 2, &text.replace("Q", "B").replace("Zed", "C"));
    let published = client.diagnostics("s.skel");
    assert_eq!(
        published,
        json!({ "uri": client.uri("s.skel"), "diagnostics": [], "version": 2 })
    );
    client.shutdown();
}

#[test]
fn labels_in_imported_files_are_related_information() {
    let other = "markerset lab { LASI }\n";
    let mut client = Client::start(&[("base.skel", BASE), ("other.skel", other)], Value::Null);
    let text = "use \"base\"\nuse \"other\"\n\nskeleton s extends legs {\n}\n";
    client.open("main.skel", text);
    let published = client.diagnostics("main.skel");
    insta::assert_json_snapshot!("related_information", client.redact(&published));
    client.shutdown();
}

#[test]
fn editing_an_imported_file_rechecks_the_files_that_use_it() {
    let mut client = Client::start(&[("base.skel", BASE)], Value::Null);
    client.open("base.skel", BASE);
    client.open("main.skel", MAIN);
    assert_eq!(client.diagnostics("base.skel")["diagnostics"], json!([]));
    assert_eq!(client.diagnostics("main.skel")["diagnostics"], json!([]));
    // The unsaved edit renames `left_knee` in the base: its user breaks.
    client.change_all("base.skel", 2, &BASE.replace("left_knee", "knee_l"));
    let _ = client.diagnostics("base.skel");
    let main = client.diagnostics("main.skel");
    insta::assert_json_snapshot!("recheck_of_users", client.redact(&main));
    client.shutdown();
}

#[test]
fn document_symbols_nest_the_joint_tree() {
    let mut client = Client::start(&[], Value::Null);
    client.open("base.skel", BASE);
    let symbols = client.result(
        "textDocument/documentSymbol",
        json!({ "textDocument": { "uri": client.uri("base.skel") } }),
    );
    insta::assert_json_snapshot!("document_symbols", symbols);
    client.shutdown();
}

#[test]
fn go_to_definition_of_joints_markers_bases_and_files() {
    let mut client = Client::start(
        &[("base.skel", BASE), ("capture.trc", CAPTURE)],
        json!({ "trc": "capture.trc" }),
    );
    client.open("main.skel", MAIN);
    client.open("base.skel", BASE);
    client.open("s.skel", ON_CAPTURE);
    let std_use = "use \"std/markersets\"\n";
    client.open("std_user.skel", std_use);
    let mut answers = Vec::new();
    for (name, text, needle, nth) in [
        ("main.skel", MAIN, "left_knee", 0), // a joint in a rule, inherited
        ("main.skel", MAIN, "left_knee", 1), // a joint after `under`
        ("main.skel", MAIN, "legs", 0),      // `extends`
        ("main.skel", MAIN, "base", 0),      // `use`
        ("base.skel", BASE, "LKNE", 1),      // a marker, to its set
        ("s.skel", ON_CAPTURE, "B", 0),      // a marker, to the capture's header
        ("std_user.skel", std_use, "std/", 0), // a std file: the binary's copy
    ] {
        let answer = client.result(
            "textDocument/definition",
            doc(&client, name, at(text, needle, nth, 1)),
        );
        answers.push(json!({ "from": format!("{name}: {needle} #{nth}"), "to": answer }));
    }
    insta::assert_json_snapshot!("definition", client.redact(&Value::Array(answers)));
    // The std copy is the binary's text, read-only.
    let copy = skelc::lsp::std_files::path("markersets").expect("a copy");
    assert_eq!(
        std::fs::read_to_string(&copy).expect("readable"),
        skelc::std_skeletons::get("markersets").expect("shipped")
    );
    assert!(std::fs::metadata(&copy)
        .expect("metadata")
        .permissions()
        .readonly());
    client.shutdown();
}

#[test]
fn hover_shows_joints_markers_and_diagnostic_codes() {
    let mut client = Client::start(&[("capture.trc", CAPTURE)], json!({ "trc": "capture.trc" }));
    client.open("s.skel", ON_CAPTURE);
    let _ = client.diagnostics("s.skel");
    let broken = "markerset lab { A }\nskeleton t : lab {\n    joint root = Nope\n}\n";
    client.open("t.skel", broken);
    let misspelt = "markerset lab { LKNE RKNE }\nskeleton u : lab {\n    joint root = LKNEE\n}\n";
    client.open("u.skel", misspelt);
    let mut answers = Vec::new();
    for (name, text, needle) in [
        ("s.skel", ON_CAPTURE, "knee"),
        ("s.skel", ON_CAPTURE, "B"),
        ("t.skel", broken, "Nope"),
        ("u.skel", misspelt, "LKNEE"),
        ("u.skel", misspelt, "RKNE"),
    ] {
        let answer = client.result(
            "textDocument/hover",
            doc(&client, name, at(text, needle, 0, 1)),
        );
        answers.push(json!({ "on": format!("{name}: {needle}"), "hover": answer }));
    }
    // A misspelt marker is said to be unknown, with the one it resembles,
    // never "marker of the set".
    let misspelt_hover = answers[3]["hover"]["contents"]["value"]
        .as_str()
        .unwrap_or("");
    assert!(
        misspelt_hover.contains("**unknown name** `LKNEE`")
            && misspelt_hover.contains("did you mean `LKNE`?")
            && !misspelt_hover.contains("**marker** `LKNEE`"),
        "{misspelt_hover}"
    );
    insta::assert_json_snapshot!("hover", client.redact(&Value::Array(answers)));
    client.shutdown();
}

#[test]
fn completion_of_names_functions_lints_and_units() {
    let mut client = Client::start(
        &[("base.skel", BASE), ("capture.trc", CAPTURE)],
        json!({ "trc": "capture.trc" }),
    );
    let text = "use \"base\"\n\nskeleton hero extends legs {\n    allow \n    joint foot = offset(left_knee, y = -40\n}\n";
    client.open("main.skel", text);
    let no_set = "skeleton s {\n    joint root = \n}\n";
    client.open("s.skel", no_set);
    let labels = |value: &Value| -> Vec<String> {
        value
            .as_array()
            .expect("a list")
            .iter()
            .map(|i| {
                format!(
                    "{} ({})",
                    i["label"].as_str().unwrap_or(""),
                    i["detail"].as_str().unwrap_or("")
                )
            })
            .collect()
    };
    let after_allow = client.result(
        "textDocument/completion",
        doc(&client, "main.skel", at(text, "allow ", 0, 6)),
    );
    let in_rule = client.result(
        "textDocument/completion",
        doc(&client, "main.skel", at(text, "offset(", 0, 7)),
    );
    let after_number = client.result(
        "textDocument/completion",
        doc(&client, "main.skel", at(text, "-40", 0, 3)),
    );
    let capture_markers = client.result(
        "textDocument/completion",
        doc(&client, "s.skel", at(no_set, "= ", 0, 2)),
    );
    let collinear = in_rule
        .as_array()
        .expect("a list")
        .iter()
        .find(|i| i["label"] == "collinear")
        .cloned();
    insta::assert_json_snapshot!(
        "completion",
        json!({
            "after allow": labels(&after_allow),
            "in a rule": labels(&in_rule),
            "after a number": labels(&after_number),
            "without a set": labels(&capture_markers),
            "collinear": collinear,
        })
    );
    client.shutdown();
}

#[test]
fn formatting_is_skelc_fmt_and_refuses_syntax_errors() {
    let mut client = Client::start(&[], Value::Null);
    let messy = "markerset lab {A B}\nskeleton s:lab{joint root=avg(A,B){joint knee=B}}\n";
    client.open("m.skel", messy);
    let edits = client.result(
        "textDocument/formatting",
        json!({
            "textDocument": { "uri": client.uri("m.skel") },
            "options": { "tabSize": 4, "insertSpaces": true },
        }),
    );
    insta::assert_json_snapshot!("formatting", edits);
    client.open("broken.skel", "skeleton s { joint = }\n");
    let none = client.result(
        "textDocument/formatting",
        json!({
            "textDocument": { "uri": client.uri("broken.skel") },
            "options": { "tabSize": 4, "insertSpaces": true },
        }),
    );
    assert_eq!(none, Value::Null);
    client.shutdown();
}

#[test]
fn rename_a_joint_across_the_files_that_use_it() {
    let user = "use \"../base\"\n\nskeleton other extends legs {\n    orient left_knee aim = right_knee\n}\n";
    let unrelated =
        "markerset m { X }\nskeleton left_knee_free : m {\n    joint left_knee = X\n}\n";
    let mut client = Client::start(
        &[
            ("base.skel", BASE),
            ("main.skel", MAIN),
            ("sub/user.skel", user),
            ("unrelated.skel", unrelated),
        ],
        Value::Null,
    );
    client.open("main.skel", MAIN);
    let edit = client.result(
        "textDocument/rename",
        json!({
            "textDocument": { "uri": client.uri("main.skel") },
            "position": at(MAIN, "left_knee", 0, 2),
            "newName": "knee_l",
        }),
    );
    // Sorted by file, for a stable snapshot.
    let mut changes: Vec<(String, Value)> = edit["changes"]
        .as_object()
        .expect("changes")
        .iter()
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    changes.sort_by(|a, b| a.0.cmp(&b.0));
    insta::assert_json_snapshot!("rename", client.redact(&json!(changes)));
    let refused = client.request(
        "textDocument/rename",
        json!({
            "textDocument": { "uri": client.uri("main.skel") },
            "position": at(MAIN, "left_knee", 0, 2),
            "newName": "not a name",
        }),
    );
    assert_eq!(refused.error.map(|e| e.code), Some(-32602));
    client.shutdown();
}

#[test]
fn a_panic_or_a_bad_request_is_answered_and_the_server_goes_on() {
    let mut client = Client::start(&[], Value::Null);
    let panicked = client.request(PANIC_METHOD, Value::Null);
    let error = panicked.error.expect("an error answer");
    assert_eq!(error.code, -32603);
    assert!(
        error.message.contains("failed inside skelc"),
        "{}",
        error.message
    );
    let logged = client.next_notification("window/logMessage");
    assert_eq!(logged["type"], 1);
    let unknown = client.request("textDocument/nonsense", json!({}));
    assert_eq!(unknown.error.map(|e| e.code), Some(-32601));
    let bad = client.request("textDocument/hover", json!({ "textDocument": 3 }));
    assert_eq!(bad.error.map(|e| e.code), Some(-32602));
    // An edit of a document never opened, and a range past its end.
    client.notify("textDocument/didChange", json!({
        "textDocument": { "uri": client.uri("nowhere.skel"), "version": 2 },
        "contentChanges": [{ "range": { "start": position(90, 0), "end": position(91, 4) }, "text": "x" }],
    }));
    client.open("a.skel", "skeleton s {\n}\n");
    let _ = client.diagnostics("a.skel");
    client.notify("textDocument/didChange", json!({
        "textDocument": { "uri": client.uri("a.skel"), "version": 2 },
        "contentChanges": [{ "range": { "start": position(90, 0), "end": position(1, 4) }, "text": "é" }],
    }));
    let published = client.diagnostics("a.skel");
    assert_eq!(published["version"], 2);
    let hover = client.request("textDocument/hover", doc(&client, "a.skel", position(0, 3)));
    assert!(hover.error.is_none());
    client.shutdown();
}

#[test]
fn the_project_file_names_the_capture_and_its_problems_are_diagnostics() {
    let mut client = Client::start(
        &[
            ("capture.trc", CAPTURE),
            ("skelc.toml", "trc = \"capture.trc\"\n"),
            ("bad/skelc.toml", "trc = \"capture.trc\"\nfsp = 30\n"),
        ],
        Value::Null,
    );
    let text = "skeleton s {\n    joint root = avg(A, Missing)\n}\n";
    client.open("s.skel", text);
    let published = client.diagnostics("s.skel");
    client.open("bad/t.skel", "skeleton t {\n    joint root = A\n}\n");
    let broken = client.diagnostics("bad/t.skel");
    insta::assert_json_snapshot!(
        "project_file",
        client.redact(&json!({ "with the capture": published, "a broken project file": broken }))
    );
    client.shutdown();
}

/// A skeleton of the joint-centre language on the capture: parameters
/// (one from the rest pose) and `let`s.
const CENTRES: &str = "\
skeleton c {
    param Width: Length = 20mm
    param Half: Length = dist(A, C) / 2
    let f = frame(origin = A, x = C - A, y = B - A)
    joint root = local(f, x = Half, y = Width) {
        joint knee = f.origin
    }
}
";

/// The hover text at the first `needle` of `text` in `file`.
fn hover_text(client: &mut Client, file: &str, text: &str, needle: &str) -> String {
    // The second `Width` and `Half` are uses; `root` is written once.
    let nth = usize::from(needle != "root");
    let hover = client.result(
        "textDocument/hover",
        doc(client, file, at(text, needle, nth, 0)),
    );
    hover["contents"]["value"]
        .as_str()
        .unwrap_or_default()
        .to_string()
}

#[test]
fn hover_gives_the_value_the_project_file_gives_with_or_without_a_capture() {
    // `Width` from the project's `[params]`; `Half`'s default uses
    // points, so only a capture gives it.
    let mut client = Client::start(
        &[
            ("capture.trc", CAPTURE),
            (
                "posed/skelc.toml",
                "trc = \"../capture.trc\"\n[params]\nWidth = \"35mm\"\n",
            ),
            ("bare/skelc.toml", "[params]\nWidth = \"35mm\"\n"),
            ("plain/skelc.toml", "trc = \"../capture.trc\"\n"),
        ],
        Value::Null,
    );
    client.open("bare/c.skel", CENTRES);
    let _ = client.diagnostics("bare/c.skel");
    let width = hover_text(&mut client, "bare/c.skel", CENTRES, "Width");
    assert!(
        width.contains("\n\nvalue: 35mm ([params] of ") && width.ends_with("bare/skelc.toml)"),
        "{width}"
    );
    let half = hover_text(&mut client, "bare/c.skel", CENTRES, "Half");
    assert!(
        half.ends_with(
            "value: its default, evaluated on the rest pose (no capture to evaluate it on)"
        ),
        "{half}"
    );
    client.open("posed/c.skel", CENTRES);
    let _ = client.diagnostics("posed/c.skel");
    let width = hover_text(&mut client, "posed/c.skel", CENTRES, "Width");
    assert!(
        width.contains("\n\nvalue: 35mm ([params] of ")
            && width.contains("posed/skelc.toml), on the rest pose, frame 1"),
        "{width}"
    );
    // The joint's rest position is the one the project's value gives:
    // `root = local(f, x = Half, y = Width)` moves with `Width`.
    client.open("plain/c.skel", CENTRES);
    let _ = client.diagnostics("plain/c.skel");
    let rest = |hover: &str| {
        hover
            .split("rest pose, ")
            .nth(1)
            .unwrap_or_default()
            .to_string()
    };
    let with_35mm = rest(&hover_text(&mut client, "posed/c.skel", CENTRES, "root"));
    let with_default = rest(&hover_text(&mut client, "plain/c.skel", CENTRES, "root"));
    assert!(with_35mm.starts_with("frame 1"), "{with_35mm}");
    assert!(with_default.starts_with("frame 1"), "{with_default}");
    assert_ne!(with_35mm, with_default);
    client.shutdown();
}

#[test]
fn params_and_lets_complete_hover_with_their_values_and_go_to_their_declarations() {
    let mut client = Client::start(&[("capture.trc", CAPTURE)], json!({ "trc": "capture.trc" }));
    client.open("c.skel", CENTRES);
    let _ = client.diagnostics("c.skel");
    let completion = client.result(
        "textDocument/completion",
        doc(&client, "c.skel", at(CENTRES, "local(", 0, 6)),
    );
    let labels: Vec<String> = completion
        .as_array()
        .expect("a list")
        .iter()
        .map(|i| {
            format!(
                "{} ({})",
                i["label"].as_str().unwrap_or(""),
                i["detail"].as_str().unwrap_or("")
            )
        })
        .collect();
    for expected in [
        "Width (param Width: Length)",
        "Half (param Half: Length)",
        "f (let = frame(origin = A, x = C - A, y = B - A))",
        "chord (chord(MARKER, toward = JOINT, plane = Q, depth = D))",
        "frame (frame(origin = P, A1 = V1, A2 = V2))",
    ] {
        assert!(
            labels.iter().any(|l| l == expected),
            "{expected} in {labels:?}"
        );
    }
    let mut answers = Vec::new();
    for (needle, nth) in [("Half", 1), ("Width", 1), ("f", 1)] {
        let at = at(CENTRES, needle, nth, 0);
        let hover = client.result("textDocument/hover", doc(&client, "c.skel", at.clone()));
        let definition = client.result("textDocument/definition", doc(&client, "c.skel", at));
        answers.push(
            json!({ "on": format!("{needle} #{nth}"), "hover": hover, "definition": definition }),
        );
    }
    insta::assert_json_snapshot!("params_and_lets", client.redact(&Value::Array(answers)));
    // Renaming a parameter renames its declaration and its uses.
    let edit = client.result(
        "textDocument/rename",
        json!({
            "textDocument": { "uri": client.uri("c.skel") },
            "position": at(CENTRES, "Half", 1, 1),
            "newName": "HalfWidth",
        }),
    );
    let edits = edit["changes"][client.uri("c.skel")]
        .as_array()
        .expect("edits of c.skel")
        .clone();
    let mut renamed = CENTRES.to_string();
    let index = skelc::lsp::position::LineIndex::new(CENTRES);
    let mut offsets: Vec<(usize, usize)> = edits
        .iter()
        .map(|e| {
            let offset = |p: &Value| {
                let p: lsp_types::Position = serde_json::from_value(p.clone()).expect("a position");
                index.offset(CENTRES, p)
            };
            (offset(&e["range"]["start"]), offset(&e["range"]["end"]))
        })
        .collect();
    offsets.sort_unstable();
    for (start, end) in offsets.into_iter().rev() {
        renamed.replace_range(start..end, "HalfWidth");
    }
    assert_eq!(renamed, CENTRES.replace("Half", "HalfWidth"));
    client.shutdown();
}
