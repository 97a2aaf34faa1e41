//! `skelc markers` driven as a user runs it: both formats, exit codes.

use std::process::Command;

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/trc");
const REAL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/trc");

fn markers(dir: &str, args: &[&str]) -> (i32, String, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_skelc"))
        .current_dir(dir)
        .arg("markers")
        .args(args)
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    (
        output.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[test]
fn human_output_is_a_table_of_markers_with_gaps_and_zeros() {
    let input = std::fs::read_to_string(format!("{FIXTURES}/mixed_line_ends.trc")).unwrap();
    let (code, stdout, stderr) = markers(FIXTURES, &["mixed_line_ends.trc"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(stderr, "");
    insta::assert_snapshot!(
        "markers_human",
        format!(
            "{}\n---\n{stdout}",
            input.replace('\t', "→").replace('\r', "␍")
        )
    );
}

#[test]
fn json_output_has_the_documented_keys() {
    let (code, stdout, stderr) = markers(FIXTURES, &["mixed_line_ends.trc", "--format", "json"]);
    assert_eq!(code, 0, "{stderr}");
    let value: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(value["file"], "mixed_line_ends.trc");
    assert_eq!(value["markers"], serde_json::json!(["A", "B", "C"]));
    assert_eq!(value["frames"], 3);
    assert_eq!(value["first_frame"], 1);
    assert_eq!(value["last_frame"], 3);
    assert_eq!(value["rate"], 100.0);
    assert_eq!(value["units"], "mm");
    // `missing` counts every gap, whatever its encoding; `zeros`, `empty`
    // and `nan` say how they are written.
    assert_eq!(
        value["missing"],
        serde_json::json!({"A": 2, "B": 3, "C": 1})
    );
    assert_eq!(value["zeros"], serde_json::json!({"A": 2, "B": 0, "C": 0}));
    assert_eq!(value["empty"], serde_json::json!({"A": 0, "B": 2, "C": 1}));
    assert_eq!(value["nan"], serde_json::json!({"A": 0, "B": 1, "C": 0}));
    assert_eq!(value["keep_zeros"], false);
    insta::assert_snapshot!("markers_json", stdout);
    // `--keep-zeros` reads the zeros of `A` as positions.
    let (code, stdout, _) = markers(
        FIXTURES,
        &["mixed_line_ends.trc", "--format", "json", "--keep-zeros"],
    );
    assert_eq!(code, 0);
    let value: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(value["missing"]["A"], 0);
    assert_eq!(value["zeros"]["A"], 2);
    assert_eq!(value["keep_zeros"], true);
}

#[test]
fn json_on_a_real_capture_counts_its_gaps_and_zeros() {
    let (code, stdout, stderr) = markers(
        REAL,
        &["hsorby_test_file_06_2tab_one_space.trc", "--format", "json"],
    );
    assert_eq!(code, 0, "{stderr}");
    let value: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(value["frames"], 1091);
    assert_eq!(value["first_frame"], 0);
    assert_eq!(value["last_frame"], 1090);
    // Marker `ij` is written as 0 0 0 in every frame: a gap in each.
    assert_eq!(value["zeros"]["ij"], 1091);
    assert_eq!(value["missing"]["ij"], 1091);
    let (_, stdout, _) = markers(
        REAL,
        &[
            "osc_dataWithBlanksForMissingMarkers.trc",
            "--format",
            "json",
        ],
    );
    let value: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(value["missing"]["LTH3"], 57);
}

#[test]
fn warnings_go_to_stderr_and_the_summary_still_prints() {
    let (code, stdout, stderr) = markers(FIXTURES, &["header_mismatch.trc"]);
    assert_eq!(code, 0);
    assert!(
        stderr.contains("warning[W0301(trc_header_mismatch)]"),
        "{stderr}"
    );
    assert!(stdout.contains("frames   2 (Frame# 1 to 2)"), "{stdout}");
}

#[test]
fn a_capture_with_errors_exits_1_with_diagnostics_only() {
    let (code, stdout, stderr) = markers(FIXTURES, &["over_long_row.trc"]);
    assert_eq!(code, 1);
    assert_eq!(stdout, "");
    assert!(stderr.contains("error[E0306]"), "{stderr}");
}

#[test]
fn an_unreadable_file_exits_2() {
    let (code, stdout, stderr) = markers(FIXTURES, &["no_such_capture.trc"]);
    assert_eq!(code, 2);
    assert_eq!(stdout, "");
    assert!(
        stderr.contains("cannot read `no_such_capture.trc`: no such file"),
        "{stderr}"
    );
    // The same words as `skelc build --trc` for the same mistakes.
    assert!(
        stderr.contains("help: check the path; a relative path starts at the current directory"),
        "{stderr}"
    );
    let (code, _, stderr) = markers(FIXTURES, &["."]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("`.` is a directory, not a capture"),
        "{stderr}"
    );
    assert!(
        stderr.contains("help: pass a .trc or .c3d file"),
        "{stderr}"
    );
}

/// The keys of the object `key` in pretty-printed JSON, in the order
/// written (a `serde_json::Value` would not keep it).
fn keys_in_order(pretty: &str, key: &str) -> Vec<String> {
    let open = format!("  \"{key}\": {{");
    pretty
        .lines()
        .skip_while(|line| *line != open)
        .skip(1)
        .take_while(|line| line.starts_with("    "))
        .filter_map(|line| {
            let name = line.trim().strip_prefix('"')?;
            Some(name[..name.find('"')?].to_string())
        })
        .collect()
}

#[test]
fn json_counts_per_marker_are_in_the_captures_column_order() {
    let (code, stdout, stderr) = markers(
        REAL,
        &["hsorby_test_file_06_2tab_one_space.trc", "--format", "json"],
    );
    assert_eq!(code, 0, "{stderr}");
    let value: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let markers: Vec<String> = value["markers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap().to_string())
        .collect();
    // The capture's own order is not alphabetical, so sorting would show.
    assert_eq!(&markers[..3], ["gu", "centelbow", "EpL"]);
    assert_eq!(keys_in_order(&stdout, "missing"), markers);
    assert_eq!(keys_in_order(&stdout, "zeros"), markers);
}
