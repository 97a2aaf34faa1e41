//! The capture's vertical axis on real captures, through the binary: a
//! Vicon static trial (`pycgm_59993_Frame_Static.c3d`, Z up, the subject
//! with arms out in a T-pose), a Y-up TRC (`nimble_WeirdFormatTests_markers.trc`),
//! `up = auto` in the std skeletons, `--capture-up` and `capture-up` in
//! `skelc.toml` over the skeleton's `up`, and `skelc markers`' line. The
//! hand-written cases of W0405 are in `tests/diagnostics/W0405-*`.

use std::path::{Path, PathBuf};
use std::process::Command;

fn data(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(path)
}

const VICON_STATIC: &str = "c3d/pycgm_59993_Frame_Static.c3d";
const Y_UP_TRC: &str = "trc/nimble_WeirdFormatTests_markers.trc";

/// Runs skelc in `dir`: exit code, stdout, stderr.
fn skelc(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("skelc runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn folder_with(files: &[(&str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("a temporary folder");
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).expect("a file is written");
    }
    dir
}

/// The rest positions of a `--emit json` build, by joint name.
fn positions(json: &str) -> Vec<(String, [f64; 3])> {
    let document: serde_json::Value = serde_json::from_str(json).expect("the output is JSON");
    document["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .map(|j| {
            let p = &j["position"];
            let at = |i: usize| p[i].as_f64().expect("a coordinate");
            (
                j["name"].as_str().expect("a name").to_string(),
                [at(0), at(1), at(2)],
            )
        })
        .collect()
}

fn position(joints: &[(String, [f64; 3])], name: &str) -> [f64; 3] {
    joints
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, p)| *p)
        .unwrap_or_else(|| panic!("no joint `{name}`"))
}

fn capture(path: &str) -> String {
    data(path).display().to_string()
}

/// The head of the built skeleton is above its root in Maya (Y up, cm):
/// more than 40 cm up and within 15 cm across.
fn assert_upright(json: &str) {
    let joints = positions(json);
    let (root, head) = (position(&joints, "root"), position(&joints, "head"));
    assert!(head[1] - root[1] > 40.0, "root {root:?}, head {head:?}");
    assert!(
        (head[0] - root[0]).hypot(head[2] - root[2]) < 15.0,
        "root {root:?}, head {head:?}"
    );
}

#[test]
fn a_vicon_static_trial_stands_upright_with_no_flag() {
    let here = data("");
    let c3d = capture(VICON_STATIC);
    let args = ["build", "std/human", "--skeleton", "human", "--trc", &c3d];
    let (code, json, stderr) = skelc(&here, &[&args[..], &["--emit", "json"]].concat());
    assert_eq!(code, 0, "{stderr}");
    assert!(!stderr.contains("warning"), "{stderr}");
    assert!(
        stderr.contains("skelc: the capture stands along `z` in frame 1 (time 0 s), from `root` up to `head` (`--capture-up AXIS` says otherwise)"),
        "{stderr}"
    );
    assert_upright(&json);
    // The static trial is a T-pose: the wrists are farther apart than the
    // head is above the root, so a measure of the whole body's extent
    // would take the arms for the vertical; the spine does not.
    let joints = positions(&json);
    let (left, right) = (
        position(&joints, "left_wrist"),
        position(&joints, "right_wrist"),
    );
    let (root, head) = (position(&joints, "root"), position(&joints, "head"));
    let span = (left[0] - right[0]).hypot(left[2] - right[2]);
    assert!(span > head[1] - root[1], "span {span}");
    let (code, mel, _) = skelc(&here, &args);
    assert_eq!(code, 0);
    assert!(
        mel.contains("// axes: capture up z, Maya up y: Maya (X, Y, Z) = capture (x, z, -y)"),
        "{mel}"
    );
}

#[test]
fn a_y_up_trc_is_found_y_up() {
    let trc = capture(Y_UP_TRC);
    let (code, json, stderr) = skelc(
        &data(""),
        &[
            "build",
            "std/human",
            "--skeleton",
            "human",
            "--trc",
            &trc,
            "--emit",
            "json",
        ],
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("the capture stands along `y`"), "{stderr}");
    assert!(!stderr.contains("W0405"), "{stderr}");
    assert_upright(&json);
}

#[test]
fn a_batch_finds_each_captures_axis() {
    let out = tempfile::tempdir().expect("a temporary folder");
    let template = out.path().join("{stem}.json").display().to_string();
    let (code, _, stderr) = skelc(
        &data(""),
        &[
            "build",
            "std/human",
            "--skeleton",
            "human",
            "--trc",
            &capture(VICON_STATIC),
            &capture(Y_UP_TRC),
            "--emit",
            "json",
            "-o",
            &template,
        ],
    );
    assert_eq!(code, 0, "{stderr}");
    for stem in [
        "pycgm_59993_Frame_Static",
        "nimble_WeirdFormatTests_markers",
    ] {
        let json = std::fs::read_to_string(out.path().join(format!("{stem}.json")))
            .expect("the batch wrote the output");
        assert_upright(&json);
    }
}

/// `--capture-up` wins over an explicit `up`, and over the project file's
/// `capture-up`, which wins over the skeleton's `up`.
#[test]
fn the_flag_and_the_project_key_win_over_up() {
    let c3d = capture(VICON_STATIC);
    let mine = "use \"std/human\"\nskeleton mine extends human {\n    up = y\n}\n";
    let dir = folder_with(&[("mine.skel", mine)]);
    let check = |extra: &[&str]| {
        let args = [&["check", "mine.skel", "--trc", &c3d][..], extra].concat();
        skelc(dir.path(), &args)
    };
    // An explicit `up = y` stays an assertion, and W0405 says how to fix
    // it without the flag; `collinear_outside` does not pile on.
    let (code, _, stderr) = check(&[]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("W0405(up_axis_mismatch)"), "{stderr}");
    assert!(!stderr.contains("W0407"), "{stderr}");
    assert!(
        stderr.contains("help: the capture stands along `z`: build with `--capture-up z`, or write `capture-up = \"z\"` in `skelc.toml`, or write `up = z` (or `up = auto`) in the skeleton `mine`"),
        "{stderr}"
    );
    let (code, _, stderr) = check(&["--capture-up", "z", "--deny", "warnings"]);
    assert_eq!((code, stderr.as_str()), (0, ""));
    std::fs::write(dir.path().join("skelc.toml"), "capture-up = \"z\"\n").expect("written");
    let (code, _, stderr) = check(&["--deny", "warnings"]);
    assert_eq!((code, stderr.as_str()), (0, ""));
    let (code, _, stderr) = check(&["--capture-up", "y"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("the capture's vertical axis is `y` (`--capture-up y`)"),
        "{stderr}"
    );
    // A build along the flag's axis stands upright too.
    let (code, json, stderr) = skelc(
        dir.path(),
        &["build", "mine.skel", "--trc", &c3d, "--emit", "json"],
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(!stderr.contains("warning"), "{stderr}");
    assert_upright(&json);
}

/// `--capture-up` on the std human: its W0405 proposes the flag and the
/// project key, never an edit of the std file.
#[test]
fn a_std_skeleton_is_never_to_be_edited() {
    let (code, _, stderr) = skelc(
        &data(""),
        &[
            "check",
            "std/human",
            "--trc",
            &capture(VICON_STATIC),
            "--capture-up",
            "y",
        ],
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("help: the capture stands along `z`: build with `--capture-up z`\n"),
        "{stderr}"
    );
    assert!(!stderr.contains("write `up"), "{stderr}");
    assert!(!stderr.contains("W0407"), "{stderr}");
}

/// A Vicon subject imported from its `.vsk` has a one-bone spine
/// (`Pelvis` -> `Thorax`, `Head` beside it): built on its own Z-up static
/// trial with `y` up, W0405 says so instead of letting it lie on its back.
#[test]
fn an_imported_vicon_subject_does_not_lie_on_its_back_silently() {
    let (code, imported, stderr) = skelc(
        &data(""),
        &[
            "import",
            &data("vsk/pycgm_59993_Frame_SM.vsk").display().to_string(),
        ],
    );
    assert_eq!(code, 0, "{stderr}");
    // Whatever `up` the import writes, this checks the skeleton read as
    // Y up.
    let y_up: String = imported
        .lines()
        .filter(|l| !l.trim_start().starts_with("up = "))
        .map(|l| format!("{l}\n"))
        .collect();
    let dir = folder_with(&[("subject.skel", &y_up)]);
    let c3d = capture(VICON_STATIC);
    let (code, _, stderr) = skelc(
        dir.path(),
        &["check", "subject.skel", "--trc", &c3d, "--deny", "warnings"],
    );
    assert_eq!(code, 1, "{stderr}");
    assert!(
        stderr.contains("`Head`, the highest joint above `Pelvis`"),
        "{stderr}"
    );
    assert!(stderr.contains("stands along `z`"), "{stderr}");
    let (code, _, stderr) = skelc(
        dir.path(),
        &[
            "check",
            "subject.skel",
            "--trc",
            &c3d,
            "--deny",
            "warnings",
            "--capture-up",
            "z",
        ],
    );
    assert_eq!((code, stderr.as_str()), (0, ""));
}

#[test]
fn markers_says_which_axis_the_capture_stands_along() {
    let line = |path: &str| {
        let (code, out, stderr) = skelc(&data(""), &["markers", path]);
        assert_eq!(code, 0, "{stderr}");
        out.lines()
            .find(|l| l.starts_with("up "))
            .unwrap_or_else(|| panic!("no up line in {out}"))
            .to_string()
    };
    // The static trial's first frames lack a foot marker.
    assert_eq!(
        line(VICON_STATIC),
        "up       z (the head above the feet in frame 5)"
    );
    assert_eq!(
        line(Y_UP_TRC),
        "up       y (the head above the feet in frame 1)"
    );
    // Lower limbs only: no head to be above the feet.
    assert_eq!(
        line("trc/moct_vicon_generated_static_01.trc"),
        "up       cannot tell (no head and foot markers, by their names)"
    );
}

#[test]
fn up_auto_is_written_back_as_it_is() {
    let text = "skeleton s {\n    up = auto\n\n    joint root = A\n}\n";
    let dir = folder_with(&[("s.skel", text)]);
    let (code, out, stderr) = skelc(dir.path(), &["fmt", "--check", "s.skel"]);
    assert_eq!((code, out.as_str(), stderr.as_str()), (0, "", ""));
    let (code, tree, _) = skelc(dir.path(), &["tree", "s.skel"]);
    assert_eq!(code, 0);
    assert!(
        tree.starts_with("skeleton s (up = auto, 1 joint)"),
        "{tree}"
    );
}
