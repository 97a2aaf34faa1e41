//! The real `skelc` binary: exit codes (0 clean or warnings only, 1 errors
//! or warnings under `--deny warnings`, 2 could not run), lint options,
//! where each format is printed, `explain`, and failures in plain words.

use std::path::Path;
use std::process::{Command, Output};

/// A skeleton with nothing to report.
const CLEAN: &str = "markerset lab { LASI RASI }\n\
                     skeleton s : lab {\n    joint root = avg(LASI, RASI)\n}\n";

/// A capture whose header declares 5 frames but holds 2 rows: a warning
/// (`trc_header_mismatch`) and nothing else.
const CAPTURE_WITH_A_WARNING: &str = "PathFileType\t4\t(X/Y/Z)\tcap.trc\n\
    DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n\
    100\t100\t5\t2\tmm\t100\t1\t5\n\
    Frame#\tTime\tLASI\t\t\tRASI\t\t\n\
    \t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\
    \n\
    1\t0.00\t1\t2\t3\t4\t5\t6\n\
    2\t0.01\t1\t2\t3\t4\t5\t6\n";

/// A directory holding the fixture files every test uses.
fn fixtures() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let write =
        |name: &str, bytes: &[u8]| std::fs::write(dir.path().join(name), bytes).expect("write");
    write("clean.skel", CLEAN.as_bytes());
    write("cap.trc", CAPTURE_WITH_A_WARNING.as_bytes());
    write(
        "latin1.skel",
        b"skeleton s {\n    joint \xe9paule = LSHO\n}\n",
    );
    write("nul.skel", b"skeleton s {\0}\n");
    write(
        "typo.skel",
        b"skeleton s {\n    joint root = avg(LASI, RASII)\n}\n",
    );
    dir
}

fn skelc(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("the skelc binary runs")
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// What a user must never see, even with `RUST_BACKTRACE=1` set.
fn assert_no_rust_internals(output: &Output) {
    let text = format!("{}{}", stdout(output), stderr(output));
    for internal in [
        "panicked",
        "backtrace",
        "stack backtrace",
        "os error",
        "Os {",
        "src/",
    ] {
        assert!(!text.contains(internal), "`{internal}` in:\n{text}");
    }
}

#[test]
fn a_clean_file_exits_0_and_prints_nothing() {
    let dir = fixtures();
    let output = skelc(dir.path(), &["check", "clean.skel"]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert_eq!(stdout(&output), "");
    assert_eq!(stderr(&output), "");
}

#[test]
fn errors_exit_1_with_a_summary() {
    let dir = fixtures();
    let output = skelc(dir.path(), &["check", "latin1.skel", "nul.skel"]);
    assert_eq!(output.status.code(), Some(1));
    let err = stderr(&output);
    assert!(err.contains("error[E0001]"), "{err}");
    assert!(err.contains("error[E0006]"), "{err}");
    assert!(err.ends_with("\n2 errors\n"), "{err}");
    assert_eq!(stdout(&output), "");
    assert_no_rust_internals(&output);
}

#[test]
fn warnings_alone_exit_0_and_exit_1_under_deny_warnings() {
    let dir = fixtures();
    let warned = skelc(dir.path(), &["check", "clean.skel", "--trc", "cap.trc"]);
    assert_eq!(warned.status.code(), Some(0), "{}", stderr(&warned));
    let err = stderr(&warned);
    assert!(err.contains("warning[W0301(trc_header_mismatch)]"), "{err}");
    assert!(err.ends_with("\n1 warning\n"), "{err}");

    let denied = skelc(
        dir.path(),
        &[
            "check",
            "clean.skel",
            "--trc",
            "cap.trc",
            "--deny",
            "warnings",
        ],
    );
    assert_eq!(denied.status.code(), Some(1));
    let err = stderr(&denied);
    assert!(err.contains("error[W0301(trc_header_mismatch)]"), "{err}");
    assert!(err.contains("because of `--deny warnings`"), "{err}");
    assert!(err.ends_with("\n1 error\n"), "{err}");
}

#[test]
fn allow_silences_a_lint_even_under_deny_warnings() {
    let dir = fixtures();
    let output = skelc(
        dir.path(),
        &[
            "check",
            "clean.skel",
            "--trc",
            "cap.trc",
            "--allow",
            "trc_header_mismatch",
            "--deny",
            "warnings",
        ],
    );
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert_eq!(stderr(&output), "");
}

#[test]
fn allowing_an_unknown_lint_cannot_run_and_suggests_the_name() {
    let dir = fixtures();
    let output = skelc(
        dir.path(),
        &["check", "clean.skel", "--allow", "unused_markers"],
    );
    assert_eq!(output.status.code(), Some(2));
    let err = stderr(&output);
    assert!(
        err.contains("there is no lint named `unused_markers`"),
        "{err}"
    );
    assert!(err.contains("help: did you mean `unused_marker`?"), "{err}");
}

#[test]
fn tree_of_a_misspelt_skeleton_is_e0223_and_suggests_the_name() {
    let dir = fixtures();
    let output = skelc(dir.path(), &["tree", "clean.skel", "--skeleton", "S"]);
    // The same E0223 as `skelc build --skeleton S` (exit 1, like build's).
    assert_eq!(output.status.code(), Some(1));
    let err = stderr(&output);
    assert!(
        err.contains("error[E0223]: there is no skeleton `S` in `clean.skel`"),
        "{err}"
    );
    assert!(err.contains("help: did you mean `s`?"), "{err}");
}

/// `build` of a file with several skeletons and no `--skeleton` is what
/// docs/diagnostics.md says: a diagnostic about the file (E0223), exit 1,
/// in every format, and nothing written; `--skeleton` builds one.
#[test]
fn build_of_several_skeletons_without_skeleton_is_e0223_and_exits_1() {
    let dir = fixtures();
    let two = "markerset lab { LASI RASI }\n\
               skeleton left : lab {\n    joint root = avg(LASI, RASI)\n}\n\
               skeleton right : lab {\n    joint root = avg(RASI, LASI)\n}\n";
    std::fs::write(dir.path().join("two.skel"), two).expect("write");
    let build = |extra: &[&str]| {
        let mut args = vec!["build", "two.skel", "--trc", "cap.trc", "-o", "out.mel"];
        args.extend_from_slice(extra);
        skelc(dir.path(), &args)
    };
    let output = build(&[]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    let err = stderr(&output);
    assert!(
        err.contains("error[E0223]: `two.skel` has 2 skeletons: which one to build is unclear"),
        "{err}"
    );
    assert!(err.contains("help: pass `--skeleton NAME`"), "{err}");
    assert!(!dir.path().join("out.mel").exists());
    let output = build(&["--format", "json"]);
    assert_eq!(output.status.code(), Some(1));
    let report: serde_json::Value =
        serde_json::from_str(&stderr(&output)).expect("the JSON report alone");
    let codes: Vec<&str> = report["diagnostics"]
        .as_array()
        .expect("a list")
        .iter()
        .filter_map(|d| d["code"].as_str())
        .collect();
    assert_eq!(codes, ["E0223"]);
    let output = build(&["--skeleton", "right"]);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert!(dir.path().join("out.mel").exists());
}

#[test]
fn machine_formats_go_to_stdout_and_human_ones_to_stderr() {
    let dir = fixtures();
    for format in ["json", "github", "sarif"] {
        let output = skelc(dir.path(), &["check", "latin1.skel", "--format", format]);
        assert_eq!(output.status.code(), Some(1), "{format}");
        assert_eq!(stderr(&output), "", "{format}");
        assert!(stdout(&output).contains("E0001"), "{format}");
    }
    for format in ["human", "short"] {
        let output = skelc(dir.path(), &["check", "latin1.skel", "--format", format]);
        assert_eq!(output.status.code(), Some(1), "{format}");
        assert_eq!(stdout(&output), "", "{format}");
        assert!(stderr(&output).contains("E0001"), "{format}");
    }
    let short = skelc(dir.path(), &["check", "latin1.skel", "--format", "short"]);
    assert_eq!(
        stderr(&short),
        "latin1.skel:2:11: error[E0001]: `latin1.skel` is not valid UTF-8: invalid byte at byte offset 23\n"
    );
}

#[test]
fn json_of_several_files_is_one_object() {
    let dir = fixtures();
    let output = skelc(
        dir.path(),
        &[
            "check",
            "latin1.skel",
            "clean.skel",
            "nul.skel",
            "--format",
            "json",
        ],
    );
    let json: serde_json::Value = serde_json::from_str(&stdout(&output)).expect("one JSON object");
    assert_eq!(json["errors"], 2);
    assert_eq!(json["warnings"], 0);
    assert_eq!(json["diagnostics"][0]["labels"][0]["file"], "latin1.skel");
    assert_eq!(json["diagnostics"][1]["labels"][0]["file"], "nul.skel");
}

#[test]
fn a_missing_file_exits_2_in_plain_words_without_a_backtrace() {
    let dir = fixtures();
    let output = skelc(dir.path(), &["check", "clean.skel", "missing.skel"]);
    assert_eq!(output.status.code(), Some(2));
    let err = stderr(&output);
    assert!(
        err.contains("cannot read `missing.skel`: no such file"),
        "{err}"
    );
    assert!(err.contains("help: check the path"), "{err}");
    assert_eq!(stdout(&output), "");
    assert_no_rust_internals(&output);
}

#[test]
fn a_missing_or_folder_capture_exits_2() {
    let dir = fixtures();
    let missing = skelc(dir.path(), &["check", "clean.skel", "--trc", "none.trc"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(stderr(&missing).contains("cannot read `none.trc`: no such file"));
    assert_no_rust_internals(&missing);
    let folder = skelc(dir.path(), &["check", "clean.skel", "--trc", "."]);
    assert_eq!(folder.status.code(), Some(2));
    assert!(stderr(&folder).contains("is a directory, not a capture"));
}

#[test]
fn build_cannot_run_without_its_capture_whatever_the_skeleton_holds() {
    let dir = fixtures();
    for skeleton in ["clean.skel", "latin1.skel"] {
        let missing = skelc(dir.path(), &["build", skeleton, "--trc", "none.trc"]);
        assert_eq!(missing.status.code(), Some(2), "{skeleton}");
        let err = stderr(&missing);
        assert!(
            err.contains("cannot read `none.trc`: no such file"),
            "{err}"
        );
        assert_no_rust_internals(&missing);
    }
    let folder = skelc(dir.path(), &["build", "clean.skel", "--trc", "."]);
    assert_eq!(folder.status.code(), Some(2));
    assert!(stderr(&folder).contains("`.` is a directory, not a capture"));
    let unknown = skelc(
        dir.path(),
        &["build", "clean.skel", "--trc", "cap.trc", "--allow", "nope"],
    );
    assert_eq!(unknown.status.code(), Some(2));
    assert!(stderr(&unknown).contains("there is no lint named `nope`"));
}

/// `build --emit json --format json` in a pipeline: the skeleton's JSON on
/// stdout (or in `-o`), the diagnostics' JSON on stderr and nothing else.
#[test]
fn build_prints_diagnostics_in_every_format_on_stderr_apart_from_its_output() {
    let dir = fixtures();
    let built = skelc(
        dir.path(),
        &[
            "build",
            "clean.skel",
            "--trc",
            "cap.trc",
            "--emit",
            "json",
            "--format",
            "json",
        ],
    );
    assert_eq!(built.status.code(), Some(0), "{}", stderr(&built));
    let output: serde_json::Value =
        serde_json::from_str(&stdout(&built)).expect("stdout is the skeleton's JSON");
    assert_eq!(output["skeleton"], "s");
    let report: serde_json::Value =
        serde_json::from_str(&stderr(&built)).expect("stderr is the diagnostics' JSON alone");
    assert_eq!(report["errors"], 0);

    let failed = skelc(
        dir.path(),
        &[
            "build",
            "typo.skel",
            "--trc",
            "cap.trc",
            "--emit",
            "json",
            "--format",
            "json",
        ],
    );
    assert_eq!(failed.status.code(), Some(1));
    assert_eq!(stdout(&failed), "");
    let report: serde_json::Value =
        serde_json::from_str(&stderr(&failed)).expect("stderr is the diagnostics' JSON alone");
    assert_eq!(report["errors"], 1);
    assert_eq!(report["diagnostics"][0]["code"], "E0401");
    assert_eq!(report["diagnostics"][0]["labels"][0]["file"], "typo.skel");
    assert_eq!(report["diagnostics"][0]["labels"][1]["file"], "cap.trc");

    let written = skelc(
        dir.path(),
        &[
            "build",
            "clean.skel",
            "--trc",
            "cap.trc",
            "-o",
            "s.mel",
            "--format",
            "sarif",
        ],
    );
    assert_eq!(written.status.code(), Some(0), "{}", stderr(&written));
    assert_eq!(stdout(&written), "");
    let sarif: serde_json::Value =
        serde_json::from_str(&stderr(&written)).expect("stderr is the SARIF log alone");
    assert_eq!(sarif["version"], "2.1.0");
    let mel = std::fs::read_to_string(dir.path().join("s.mel")).expect("the MEL was written");
    assert!(mel.contains("joint"), "{mel}");

    let short = skelc(
        dir.path(),
        &[
            "build",
            "typo.skel",
            "--trc",
            "cap.trc",
            "--format",
            "short",
        ],
    );
    assert_eq!(short.status.code(), Some(1));
    assert_eq!(
        stderr(&short),
        "typo.skel:2:28: error[E0401]: marker `RASII` is not in the capture `cap.trc`\n"
    );
    let github = skelc(
        dir.path(),
        &[
            "build",
            "typo.skel",
            "--trc",
            "cap.trc",
            "--format",
            "github",
        ],
    );
    assert!(
        stderr(&github).starts_with("::error title=skelc (E0401),file=typo.skel,line=2,col=28,"),
        "{}",
        stderr(&github)
    );
}

#[test]
fn build_refuses_to_write_over_its_inputs_and_leaves_them_untouched() {
    let dir = fixtures();
    let before = |name: &str| std::fs::read(dir.path().join(name)).expect("readable input");
    let (skeleton, capture) = (before("clean.skel"), before("cap.trc"));
    for output in ["clean.skel", "./cap.trc"] {
        let refused = skelc(
            dir.path(),
            &["build", "clean.skel", "--trc", "cap.trc", "-o", output],
        );
        assert_eq!(refused.status.code(), Some(2), "{output}");
        let err = stderr(&refused);
        assert!(err.contains("writing it would destroy the input"), "{err}");
        assert!(
            err.contains("help: choose another output path with -o"),
            "{err}"
        );
        assert_eq!(stdout(&refused), "");
        assert_no_rust_internals(&refused);
    }
    assert_eq!(before("clean.skel"), skeleton);
    assert_eq!(before("cap.trc"), capture);
}

#[test]
fn bad_arguments_exit_2() {
    let dir = fixtures();
    for args in [
        &["check"][..],
        &["check", "clean.skel", "--format", "xml"],
        &["check", "clean.skel", "--deny", "errors"],
        &["no-such-command"],
    ] {
        let output = skelc(dir.path(), args);
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        assert!(stderr(&output).contains("error:"), "{args:?}");
        assert_no_rust_internals(&output);
    }
    let folder = skelc(dir.path(), &["check", "."]);
    assert_eq!(folder.status.code(), Some(2));
    assert!(stderr(&folder).contains("is a directory, not a file"));
}

#[test]
fn explain_prints_the_long_form_of_a_code_or_lint() {
    let dir = fixtures();
    let code = skelc(dir.path(), &["explain", "E0206"]);
    assert_eq!(code.status.code(), Some(0));
    let out = stdout(&code);
    assert!(out.starts_with("E0206: a rule names something"), "{out}");
    assert!(out.contains("Fix:"), "{out}");

    let lint = skelc(dir.path(), &["explain", "unused_marker"]);
    assert_eq!(lint.status.code(), Some(0));
    let out = stdout(&lint);
    assert!(out.starts_with("W0001: "), "{out}");
    assert!(out.contains("lint `unused_marker`"), "{out}");

    let lowercase = skelc(dir.path(), &["explain", "e0001"]);
    assert!(stdout(&lowercase).starts_with("E0001: "));
}

#[test]
fn explain_of_an_unknown_code_exits_2_with_help() {
    let dir = fixtures();
    let output = skelc(dir.path(), &["explain", "E9999"]);
    assert_eq!(output.status.code(), Some(2));
    let err = stderr(&output);
    assert!(
        err.contains("`E9999` is not a skelc diagnostic code or name"),
        "{err}"
    );
    assert!(
        err.contains("help: run `skelc explain` without a code"),
        "{err}"
    );
    assert_no_rust_internals(&output);
}

#[test]
fn explain_without_a_code_lists_every_registered_code() {
    let dir = fixtures();
    let output = skelc(dir.path(), &["explain"]);
    assert_eq!(output.status.code(), Some(0));
    let listed = stdout(&output);
    for code in skelc::diagnostics::codes::ALL {
        assert!(listed.contains(code.id), "{} missing", code.id);
    }
}

/// Writes `files` (name, text) into a fresh folder.
fn folder_with(files: &[(&str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("a temporary directory");
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).expect("write");
    }
    dir
}

/// Runs `args`, expecting E0601 (exit 2) and `victim` left as `text`.
fn assert_refused_to_overwrite(dir: &Path, args: &[&str], victim: &str, text: &str) {
    let output = skelc(dir, args);
    let stderr = stderr(&output);
    assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(
        stderr.starts_with(&format!(
            "error[E0601]: the output `{victim}` is the input `"
        )),
        "{args:?}: {stderr}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join(victim)).expect("read"),
        text,
        "{args:?}"
    );
}

#[test]
fn build_refuses_to_write_over_a_file_reached_through_use() {
    let lab = "markerset lab { LASI RASI }\n";
    let dir = folder_with(&[
        ("lab.skel", lab),
        (
            "rig.skel",
            "use \"lab\"\n\nskeleton s : lab {\n    joint root = avg(LASI, RASI)\n}\n",
        ),
        ("cap.trc", CAPTURE_WITH_A_WARNING),
    ]);
    let args = ["build", "rig.skel", "--trc", "cap.trc", "-o", "lab.skel"];
    assert_refused_to_overwrite(dir.path(), &args, "lab.skel", lab);
    // Another output is written.
    let output = skelc(
        dir.path(),
        &["build", "rig.skel", "--trc", "cap.trc", "-o", "rig.mel"],
    );
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert!(dir.path().join("rig.mel").exists());
}

#[test]
fn import_and_build_refuse_to_write_over_the_rules_table() {
    let rules = "skeleton legs {\n    joint pelvis = avg(LASI, RASI)\n}\n";
    let dir = folder_with(&[
        ("rules.skel", rules),
        ("legs.xml", "<pelvis/>\n"),
        ("cap.trc", CAPTURE_WITH_A_WARNING),
    ]);
    let import = [
        "import",
        "legs.xml",
        "--rules",
        "rules.skel:legs",
        "-o",
        "rules.skel",
    ];
    assert_refused_to_overwrite(dir.path(), &import, "rules.skel", rules);
    let build = [
        "build",
        "legs.xml",
        "--trc",
        "cap.trc",
        "--rules",
        "rules.skel",
        "-o",
        "rules.skel",
    ];
    assert_refused_to_overwrite(dir.path(), &build, "rules.skel", rules);
}

#[test]
fn a_time_that_is_not_a_number_cannot_run_and_says_what_to_give() {
    let dir = fixtures();
    let output = skelc(
        dir.path(),
        &["build", "clean.skel", "--trc", "cap.trc", "--time", "nan"],
    );
    let err = stderr(&output);
    assert_eq!(output.status.code(), Some(2), "{err}");
    assert!(
        err.contains("`--time NaN` is not a time in seconds"),
        "{err}"
    );
    assert!(
        err.contains("help: give the time of a row in seconds"),
        "{err}"
    );
    assert_no_rust_internals(&output);
}
