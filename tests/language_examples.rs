//! The complete example of the language reference (the design's example,
//! copied into `docs/language.md` and into `tests/fixtures/syntax/`) parses
//! and checks clean, warnings denied.

use std::path::Path;
use std::process::Command;

const FIXTURE: &str = "tests/fixtures/syntax/human_and_one_arm.skel";

/// The ```skel blocks of a Markdown text (the info string may go on after
/// `skel`, as in ```` ```skel file=NAME ````).
fn skel_blocks(markdown: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in markdown.lines() {
        match (&mut current, line.trim_end()) {
            (None, fence) if fence == "```skel" || fence.starts_with("```skel ") => {
                current = Some(String::new())
            }
            (Some(block), "```") => {
                blocks.push(std::mem::take(block));
                current = None;
            }
            (Some(block), text) => {
                block.push_str(text);
                block.push('\n');
            }
            (None, _) => {}
        }
    }
    blocks
}

#[test]
fn the_copy_is_the_example_of_the_language_reference() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let reference = root.join("docs/language.md");
    let markdown = std::fs::read_to_string(&reference).expect("docs/language.md exists");
    let blocks = skel_blocks(&markdown);
    // The first example is the complete one; the later ones show one form
    // each (checked by tests/docs.rs like every `skel` block).
    assert!(
        !blocks.is_empty(),
        "docs/language.md has a complete example"
    );
    let copy = std::fs::read_to_string(root.join(FIXTURE)).expect("the copy exists");
    assert_eq!(blocks[0], copy);
}

fn skelc(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .output()
        .expect("skelc runs")
}

#[test]
fn the_example_checks_clean_with_warnings_denied() {
    let output = skelc(&["check", FIXTURE, "--deny", "warnings"]);
    assert_eq!(
        String::from_utf8_lossy(&output.stderr),
        "",
        "no diagnostics expected"
    );
    assert_eq!(output.status.code(), Some(0));
}

#[test]
fn the_example_builds_its_tree() {
    let output = skelc(&["tree", FIXTURE, "--skeleton", "one_arm"]);
    assert_eq!(output.status.code(), Some(0));
    let tree = String::from_utf8_lossy(&output.stdout);
    // The one-armed variant keeps the right arm and loses the left one.
    assert!(tree.contains("right_wrist"), "{tree}");
    assert!(!tree.contains("left_shoulder"), "{tree}");
    assert!(!tree.contains("left_wrist"), "{tree}");
}
