//! Snapshots of the limit diagnostics whose inputs are too large to keep
//! as case directories in `tests/diagnostics/` (they are generated here).

use std::path::Path;
use std::process::Command;

/// Runs the real binary in `dir` and shows the command, exit code and
/// stderr, as the case harness does.
fn run(dir: &Path, args: &[&str]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("skelc runs");
    format!(
        "$ skelc {}\n--- exit code: {}\n--- stdout\n{}\n--- stderr\n{}",
        args.join(" "),
        output
            .status
            .code()
            .map_or("none".into(), |c| c.to_string()),
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    )
}

#[test]
fn e0002_a_skeleton_file_over_16_mib_is_refused() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    // A sparse file: 16 MiB + 1 byte on the disk's books, no data written.
    let file = std::fs::File::create(dir.path().join("huge.skel")).expect("create");
    file.set_len(skelc::cli::inputs::MAX_SOURCE_BYTES + 1)
        .expect("set_len");
    let shown = run(dir.path(), &["check", "huge.skel"]);
    insta::assert_snapshot!(
        "E0002-file-too-large",
        format!("input: huge.skel, 16 MiB + 1 byte of NUL bytes (a sparse file)\n{shown}")
    );
}

#[test]
fn e0005_an_xml_file_with_over_a_million_nodes_is_refused() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    // Each `<a/>` and each line break between elements is a node.
    let mut xml = String::from("<root>\n");
    for _ in 0..skelc::xml::MAX_NODES / 2 + 1 {
        xml.push_str("<a/>\n");
    }
    xml.push_str("</root>\n");
    std::fs::write(dir.path().join("many.xml"), &xml).expect("write");
    let shown = run(dir.path(), &["check", "many.xml"]);
    insta::assert_snapshot!(
        "E0005-too-many-items",
        format!(
            "input: many.xml, `<root>` holding {} `<a/>` elements, one a line\n{shown}",
            skelc::xml::MAX_NODES / 2 + 1
        )
    );
}

#[test]
fn e0007_a_capture_line_over_16_mib_is_refused() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let mut trc = String::from(
        "PathFileType\t4\t(X/Y/Z)\tlong.trc\n\
         DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n\
         100\t100\t1\t1\tmm\t100\t1\t1\n\
         Frame#\tTime\tLASI\t\t\n\
         \t\tX1\tY1\tZ1\n\
         \n\
         1\t0.0\t1\t2\t",
    );
    // The third cell of the row never ends.
    trc.push_str(&"3".repeat(skelc::capture::MAX_LINE_BYTES + 1));
    trc.push('\n');
    std::fs::write(dir.path().join("long.trc"), &trc).expect("write");
    let shown = run(dir.path(), &["markers", "long.trc"]);
    insta::assert_snapshot!(
        "E0007-line-too-long",
        format!(
            "input: long.trc, a one-marker capture whose first row goes on for {} more digits\n{shown}",
            skelc::capture::MAX_LINE_BYTES + 1
        )
    );
}
