//! `skelc lsp` judged by an outside client: Microsoft's LSP client library
//! (the npm package `vscode-languageserver-protocol`, which VS Code's own
//! language client is built on) drives a whole session over stdio
//! (tests/lsp/client.mjs). `.ci/run` installs it into
//! `~/.cache/skelc-ci/lsp-client`; where it is absent the test says it
//! skipped, unless `SKELC_REQUIRE_LSP_CLIENT=1`.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn client() -> Option<PathBuf> {
    let cache = std::env::var_os("SKELC_CI_CACHE")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| Path::new(&h).join(".cache/skelc-ci")))?;
    let dir = cache.join("lsp-client");
    dir.join("node_modules/vscode-languageserver-protocol/package.json")
        .is_file()
        .then_some(dir)
}

#[test]
fn microsofts_lsp_client_runs_a_whole_session() {
    let Some(client) = client() else {
        if std::env::var("SKELC_REQUIRE_LSP_CLIENT").as_deref() == Ok("1") {
            panic!(
                "SKELC_REQUIRE_LSP_CLIENT=1 but vscode-languageserver-protocol is not installed"
            );
        }
        eprintln!("skipped: the LSP client library is not installed (run .ci/run to install it)");
        return;
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = Command::new("node")
        .arg(root.join("tests/lsp/client.mjs"))
        .arg(&client)
        .arg(env!("CARGO_BIN_EXE_skelc"))
        .arg(root.join("std-skeletons/human.skel"))
        .output()
        .expect("run node");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "the client failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line = stdout
        .lines()
        .find_map(|l| l.strip_prefix("SKELC_LSP "))
        .expect("the client's summary");
    let summary: Value = serde_json::from_str(line).expect("JSON");

    assert_eq!(summary["initialize"]["name"], "skelc");
    for capability in [
        "completionProvider",
        "definitionProvider",
        "documentFormattingProvider",
        "documentSymbolProvider",
        "hoverProvider",
        "renameProvider",
        "textDocumentSync",
    ] {
        let listed = summary["initialize"]["capabilities"]
            .as_array()
            .expect("a list")
            .iter()
            .any(|c| c == capability);
        assert!(listed, "the server does not offer {capability}");
    }
    // The std human is clean and canonically formatted.
    assert_eq!(summary["opened"], serde_json::json!([]));
    assert_eq!(summary["formatting"], serde_json::json!([]));
    // Broken: errors, each inside the document; repaired: none again.
    let text = std::fs::read_to_string(root.join("std-skeletons/human.skel")).expect("the file");
    let lines = text.lines().count() as u64 + 1;
    let broken = summary["broken"].as_array().expect("a list");
    assert!(!broken.is_empty(), "no diagnostics for the broken text");
    for d in broken {
        assert_eq!(d["severity"], 1, "{d}");
        assert!(
            d["code"].as_str().is_some_and(|c| c.starts_with('E')),
            "{d}"
        );
        for end in ["start", "end"] {
            assert!(
                d["range"][end]["line"].as_u64().expect("a line") < lines,
                "{d}"
            );
        }
    }
    assert_eq!(summary["repaired"], serde_json::json!([]));
    // The outline: the skeleton, its root and the joint tree under it.
    let human = &summary["symbols"][0];
    assert_eq!(human["name"], "human");
    let root_joint = &human["children"][0];
    assert_eq!(root_joint["name"], "root");
    let names: Vec<&str> = root_joint["children"]
        .as_array()
        .expect("children")
        .iter()
        .filter_map(|c| c["name"].as_str())
        .collect();
    assert_eq!(names, ["back1", "left_crotch", "right_crotch"]);
    // Hover on the first joint shows its rule and its resolved parent.
    let hover = summary["hover"].as_str().expect("a hover");
    assert!(hover.contains("**joint** `root` of `human`"), "{hover}");
    assert!(hover.contains("parent: none (the root joint)"), "{hover}");
    assert_eq!(summary["exit"], 0);
}
