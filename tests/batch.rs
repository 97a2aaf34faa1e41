//! Batch builds (`skelc build FILE --trc takes/*.trc -o out/{stem}.mel`)
//! and `skelc check` against several captures, through the real binary, on
//! the real captures of `tests/data` (TRC and C3D): every output of a batch
//! is byte for byte the output of the same capture built alone; a capture
//! that fails leaves no file while the others are written; diagnostics are
//! grouped per capture in command-line order; the machine formats name
//! each diagnostic's capture.

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");

/// Captures `std/human`'s `human` builds from: a TRC of the AddBiomechanics
/// data set and two C3D files (a Vicon Nexus static trial, and the C3D
/// organisation's sample 00).
const HUMAN_TAKES: [&str; 3] = [
    "trc/nimble_WeirdFormatTests_markers.trc",
    "c3d/pycgm_59993_Frame_Static.c3d",
    "c3d/c3dorg_s00_NexGen_test1.c3d",
];

/// A capture of another protocol: `human` lacks most of its markers
/// (E0401), so building it fails.
const FOREIGN_TAKE: &str = "trc/osc_std_walking2_markers.trc";

/// A folder `takes/` holding copies of `files` (named as in `tests/data`,
/// without their folder) and an empty `out/`, so that commands name the
/// captures by short relative paths, as a user would.
fn takes(files: &[&str]) -> (tempfile::TempDir, Vec<String>) {
    let dir = tempfile::tempdir().expect("a temporary directory");
    std::fs::create_dir(dir.path().join("takes")).expect("mkdir takes");
    std::fs::create_dir(dir.path().join("out")).expect("mkdir out");
    let mut names = Vec::new();
    for file in files {
        let name = Path::new(file)
            .file_name()
            .expect("a file name")
            .to_string_lossy()
            .into_owned();
        std::fs::copy(
            Path::new(DATA).join(file),
            dir.path().join("takes").join(&name),
        )
        .expect("copy a capture");
        names.push(format!("takes/{name}"));
    }
    (dir, names)
}

fn skelc(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("the skelc binary runs")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// `takes/walk.trc` -> `walk`.
fn stem(capture: &str) -> String {
    Path::new(capture)
        .file_stem()
        .expect("a stem")
        .to_string_lossy()
        .into_owned()
}

/// The files of `out/`, sorted.
fn outputs(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir.join("out"))
        .expect("out/ exists")
        .map(|e| {
            e.expect("an entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    names.sort();
    names
}

/// Builds every capture in one batch with `options`, then each alone (to
/// stdout, as a single build writes without `-o`), and checks that each
/// output of the batch is the single build's, byte for byte.
fn batch_matches_single_builds(skeleton: &[&str], files: &[&str], options: &[&str], ext: &str) {
    let (dir, captures) = takes(files);
    let template = "out/{stem}.{ext}";
    let mut args: Vec<&str> = vec!["build"];
    args.extend(skeleton);
    args.push("--trc");
    args.extend(captures.iter().map(String::as_str));
    args.extend(options);
    args.extend(["-o", template]);
    let batch = skelc(dir.path(), &args);
    assert_eq!(batch.status.code(), Some(0), "{}", stderr(&batch));
    let expected: Vec<String> = {
        let mut names: Vec<String> = captures
            .iter()
            .map(|c| format!("{}.{ext}", stem(c)))
            .collect();
        names.sort();
        names
    };
    assert_eq!(outputs(dir.path()), expected);
    for capture in &captures {
        let mut args: Vec<&str> = vec!["build"];
        args.extend(skeleton);
        args.extend(["--trc", capture]);
        args.extend(options);
        let single = skelc(dir.path(), &args);
        assert_eq!(single.status.code(), Some(0), "{}", stderr(&single));
        let written = std::fs::read(dir.path().join(format!("out/{}.{ext}", stem(capture))))
            .expect("the batch wrote it");
        assert!(
            written == single.stdout,
            "{capture}: the batch's output differs from the single build's"
        );
        // The single build's messages are the batch's for this capture.
        let alone = stderr(&single);
        let together = stderr(&batch);
        assert!(
            together.contains(&format!("==> {capture} <==\n{alone}")),
            "{capture}: the batch does not show this capture's messages as a single build does:\n{together}"
        );
    }
}

#[test]
fn a_batch_writes_what_each_capture_built_alone_writes() {
    batch_matches_single_builds(
        &["std/human", "--skeleton", "human"],
        &HUMAN_TAKES,
        &[],
        "mel",
    );
}

#[test]
fn a_batch_of_animations_writes_what_each_animation_alone_writes() {
    // Every frame of each take, as BVH and as MEL keys.
    batch_matches_single_builds(
        &["std/human", "--skeleton", "human"],
        &HUMAN_TAKES,
        &["--animate", "--emit", "bvh"],
        "bvh",
    );
    batch_matches_single_builds(
        &["std/pose2sim"],
        &[
            "trc/p2s_Standing_for_Scaling.trc",
            "trc/p2s_BalancingTrial_0-100_filt_butterworth_LSTM.trc",
        ],
        &["--animate", "--emit", "json"],
        "json",
    );
}

#[test]
fn a_failing_capture_writes_nothing_and_the_others_are_written() {
    let (dir, captures) = takes(&[HUMAN_TAKES[0], FOREIGN_TAKE, HUMAN_TAKES[1]]);
    let mut args = vec!["build", "std/human", "--skeleton", "human", "--trc"];
    args.extend(captures.iter().map(String::as_str));
    args.extend(["-o", "out/{skeleton}-{stem}.mel"]);
    let output = skelc(dir.path(), &args);
    let text = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{text}");
    assert_eq!(
        outputs(dir.path()),
        [
            "human-nimble_WeirdFormatTests_markers.mel",
            "human-pycgm_59993_Frame_Static.mel"
        ]
    );
    // Each capture's diagnostics under its heading, in command-line order.
    let headings: Vec<usize> = captures
        .iter()
        .map(|c| {
            text.find(&format!("==> {c} <==\n"))
                .unwrap_or_else(|| panic!("no heading for {c}:\n{text}"))
        })
        .collect();
    assert!(headings.windows(2).all(|w| w[0] < w[1]), "{text}");
    let foreign = &text[headings[1]..headings[2]];
    assert!(foreign.contains("error[E0401]"), "{foreign}");
    assert!(!text[headings[2]..].contains("error[E0401]"), "{text}");
    // The table at the end, one line per capture.
    let table = &text[text.rfind("\ncapture ").expect("a summary table")..];
    insta::assert_snapshot!("failing_capture_table", table);
    // A failed capture replaces no file either: built again into outputs
    // that exist, the good captures' files are new and the failed one's
    // old file is untouched.
    std::fs::write(
        dir.path().join("out/human-osc_std_walking2_markers.mel"),
        "old\n",
    )
    .expect("write");
    let again = skelc(dir.path(), &args);
    assert_eq!(again.status.code(), Some(1));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("out/human-osc_std_walking2_markers.mel"))
            .expect("read"),
        "old\n"
    );
    // No temporary file is left beside the outputs.
    assert!(
        outputs(dir.path())
            .iter()
            .all(|name| !name.ends_with(".tmp")),
        "{:?}",
        outputs(dir.path())
    );
}

#[test]
fn a_machine_format_is_one_document_naming_each_capture() {
    let (dir, captures) = takes(&[HUMAN_TAKES[0], FOREIGN_TAKE]);
    let mut args = vec!["build", "std/human", "--skeleton", "human", "--trc"];
    args.extend(captures.iter().map(String::as_str));
    args.extend(["-o", "out/{stem}.mel", "--format", "json"]);
    let output = skelc(dir.path(), &args);
    assert_eq!(output.status.code(), Some(1));
    let json: Value = serde_json::from_str(&stderr(&output)).expect("stderr is one JSON document");
    let rows = json["captures"].as_array().expect("captures");
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0]["capture"], captures[0].as_str());
    assert_eq!(rows[0]["frames"], 281);
    assert_eq!(rows[0]["errors"], 0);
    assert_eq!(rows[0]["output"], "out/nimble_WeirdFormatTests_markers.mel");
    assert_eq!(rows[1]["capture"], captures[1].as_str());
    assert!(rows[1]["errors"].as_u64().expect("a count") > 0);
    assert!(rows[1]["output"].is_null());
    let diagnostics = json["diagnostics"].as_array().expect("diagnostics");
    assert!(!diagnostics.is_empty());
    for d in diagnostics {
        let capture = d["capture"]
            .as_str()
            .expect("every diagnostic names its capture");
        if d["code"] == "E0401" {
            assert_eq!(capture, captures[1]);
        }
    }
    let errors: u64 = rows.iter().map(|r| r["errors"].as_u64().unwrap_or(0)).sum();
    assert_eq!(json["errors"].as_u64(), Some(errors));
}

#[test]
fn one_capture_with_a_template_writes_the_named_file_and_nothing_else_changes() {
    let (dir, captures) = takes(&[HUMAN_TAKES[0]]);
    let args = [
        "build",
        "std/human",
        "--skeleton",
        "human",
        "--trc",
        &captures[0],
    ];
    let plain = skelc(dir.path(), &args);
    let mut named = args.to_vec();
    named.extend(["-o", "out/{skeleton}.{ext}"]);
    let templated = skelc(dir.path(), &named);
    assert_eq!(templated.status.code(), Some(0));
    // A single build says what it always said: no heading, no table.
    assert_eq!(stderr(&templated), stderr(&plain));
    assert_eq!(
        std::fs::read(dir.path().join("out/human.mel")).expect("written"),
        plain.stdout
    );
}

#[test]
fn check_reports_each_capture_under_its_name() {
    let (dir, captures) = takes(&[HUMAN_TAKES[0], FOREIGN_TAKE, HUMAN_TAKES[1]]);
    let mut args = vec!["check", "std/human"];
    for capture in &captures {
        args.extend(["--trc", capture.as_str()]);
    }
    let output = skelc(dir.path(), &args);
    let text = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{text}");
    // Each capture's problems are those of checking it alone.
    for capture in &captures {
        let alone = skelc(dir.path(), &["check", "std/human", "--trc", capture]);
        let alone = stderr(&alone);
        if alone.is_empty() {
            assert!(!text.contains(&format!("==> {capture} <==")), "{text}");
        } else {
            assert!(
                text.contains(&format!("==> {capture} <==\n{alone}")),
                "{capture}:\n{alone}\nnot in:\n{text}"
            );
        }
    }
    let table = &text[text.rfind("\ncapture ").expect("a summary table")..];
    insta::assert_snapshot!("check_table", table);

    // JSON: the shape of a single check, each capture's diagnostics naming
    // it, and the per-capture summary.
    args.extend(["--format", "json"]);
    let json = skelc(dir.path(), &args);
    assert_eq!(json.status.code(), Some(1));
    let json: Value = serde_json::from_slice(&json.stdout).expect("JSON on stdout");
    let rows = json["captures"].as_array().expect("captures");
    assert_eq!(rows.len(), 3);
    for (row, capture) in rows.iter().zip(&captures) {
        assert_eq!(row["capture"], capture.as_str());
        assert!(row.get("output").is_none(), "check writes no output: {row}");
        let found = json["diagnostics"]
            .as_array()
            .expect("diagnostics")
            .iter()
            .filter(|d| d["capture"] == capture.as_str())
            .count() as u64;
        let counted = row["errors"].as_u64().unwrap_or(0) + row["warnings"].as_u64().unwrap_or(0);
        assert_eq!(found, counted, "{capture}");
    }

    // SARIF: still one run; each result names its capture in its
    // properties, and the run holds the summary.
    let last = args.len() - 1;
    args[last] = "sarif";
    let sarif = skelc(dir.path(), &args);
    let sarif: Value = serde_json::from_slice(&sarif.stdout).expect("SARIF on stdout");
    let runs = sarif["runs"].as_array().expect("runs");
    assert_eq!(runs.len(), 1);
    assert_eq!(
        runs[0]["properties"]["captures"].as_array().map(Vec::len),
        Some(3)
    );
    let results = runs[0]["results"].as_array().expect("results");
    assert!(results
        .iter()
        .any(|r| r["properties"]["capture"] == captures[1].as_str() && r["ruleId"] == "E0401"));
}

#[test]
fn several_captures_accept_the_repeated_flag_and_the_alias() {
    let (dir, captures) = takes(&HUMAN_TAKES[..2]);
    let output = skelc(
        dir.path(),
        &[
            "build",
            "std/human",
            "--skeleton",
            "human",
            "--trc",
            &captures[0],
            "--capture",
            &captures[1],
            "-o",
            "out/{stem}.mel",
        ],
    );
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert_eq!(outputs(dir.path()).len(), 2);
}
