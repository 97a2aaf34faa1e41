//! A marker at exactly (0, 0, 0) is a gap everywhere (pose choice, `else`,
//! `--mean`, `check --trc`) unless `--keep-zeros`, shown on the real
//! captures that write their gaps so: `nimble_WeirdFormatTests_markers.trc`
//! (in `examples/std-human/`), and `cali_rain_day_xyz_HOLISTIC.trc` and
//! `hsorby_test_file_06_2tab_one_space.trc` (in `tests/data/trc/`).

use std::collections::HashMap;
use std::path::Path;
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const NIMBLE: &str = "examples/std-human/nimble_WeirdFormatTests_markers.trc";
const CALI: &str = "tests/data/trc/cali_rain_day_xyz_HOLISTIC.trc";
const HSORBY: &str = "tests/data/trc/hsorby_test_file_06_2tab_one_space.trc";
const HUMAN: &str = "std-skeletons/human.skel";
const FORMS: &str = "tests/fixtures/zeros/zero_gap_rules.skel";

type V = [f64; 3];

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

fn skelc(args: &[&str]) -> Run {
    let output = Command::new(env!("CARGO_BIN_EXE_skelc"))
        .current_dir(ROOT)
        .args(args)
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    Run {
        code: output.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
}

/// Builds and returns the joints' positions (scene cm) by name.
fn build(file: &str, skeleton: &str, trc: &str, pose: &[&str]) -> HashMap<String, V> {
    let mut args = vec![
        "build",
        file,
        "--skeleton",
        skeleton,
        "--trc",
        trc,
        "--emit",
        "json",
    ];
    args.extend_from_slice(pose);
    let run = skelc(&args);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let value: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    value["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| {
            let p = j["position"].as_array().unwrap();
            let v = [0, 1, 2].map(|i| p[i].as_f64().unwrap());
            (j["name"].as_str().unwrap().to_string(), v)
        })
        .collect()
}

/// The raw cells of a capture: per Frame#, per marker name, the triple as
/// written (`None` where a cell is empty or NaN).
struct Raw {
    rows: Vec<(i64, HashMap<String, Option<V>>)>,
}

impl Raw {
    fn read(path: &str) -> Raw {
        let text = std::fs::read_to_string(Path::new(ROOT).join(path)).unwrap();
        let lines: Vec<&str> = text.lines().map(|l| l.trim_end_matches('\r')).collect();
        let names: Vec<&str> = lines[3]
            .split('\t')
            .skip(2)
            .map(str::trim)
            .filter(|n| !n.is_empty())
            .collect();
        let mut rows = Vec::new();
        for line in &lines[5..] {
            let cells: Vec<&str> = line.split('\t').map(str::trim).collect();
            let Some(number) = cells.first().and_then(|c| c.parse::<i64>().ok()) else {
                continue;
            };
            let mut markers = HashMap::new();
            for (k, name) in names.iter().enumerate() {
                let xyz: Option<Vec<f64>> = (0..3)
                    .map(|a| cells.get(2 + 3 * k + a).and_then(|c| c.parse::<f64>().ok()))
                    .map(|v| v.filter(|v| !v.is_nan()))
                    .collect();
                markers.insert(name.to_string(), xyz.map(|v| [v[0], v[1], v[2]]));
            }
            rows.push((number, markers));
        }
        Raw { rows }
    }

    fn at(&self, frame: i64, marker: &str) -> Option<V> {
        let (_, row) = self.rows.iter().find(|(n, _)| *n == frame).unwrap();
        row[marker]
    }

    /// The marker in metres, scaled to the scene's centimetres.
    fn cm(&self, frame: i64, marker: &str) -> V {
        let v = self.at(frame, marker).unwrap();
        assert_ne!(v, [0.0; 3], "{marker} is a gap in frame {frame}");
        v.map(|c| c * 100.0)
    }

    fn is_zero(&self, frame: i64, marker: &str) -> bool {
        self.at(frame, marker) == Some([0.0; 3])
    }
}

fn add(a: V, b: V) -> V {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn scale(a: V, s: f64) -> V {
    a.map(|c| c * s)
}
fn lerp(a: V, b: V, t: f64) -> V {
    add(a, scale(add(b, scale(a, -1.0)), t))
}
fn avg(points: &[V]) -> V {
    scale(
        points.iter().fold([0.0; 3], |s, p| add(s, *p)),
        1.0 / points.len() as f64,
    )
}

#[track_caller]
fn close(got: V, want: V) {
    for i in 0..3 {
        assert!(
            (got[i] - want[i]).abs() < 1e-6 * want[i].abs().max(1.0),
            "got {got:?}, want {want:?}"
        );
    }
}

#[test]
fn frame_270_back1_falls_back_instead_of_landing_on_the_floor() {
    let raw = Raw::read(NIMBLE);
    assert!(raw.is_zero(270, "T10"));
    let joints = build(HUMAN, "human", NIMBLE, &["--frame", "270"]);
    // `else lerp(root, throat, 0.52)`: where T10 lies, a metre above the floor.
    close(
        joints["back1"],
        lerp(joints["root"], joints["throat"], 0.52),
    );
    assert!(joints["back1"][1] > 100.0, "{:?}", joints["back1"]);
    // Without the fallback it is the missing-marker error, saying how the
    // gap is written.
    let run = skelc(&[
        "build",
        "tests/fixtures/zeros/human_variants.skel",
        "--skeleton",
        "strict",
        "--trc",
        NIMBLE,
        "--frame",
        "270",
    ]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(
        run.stderr
            .contains("error[E0402]: joint `back1` needs marker `T10`"),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains("written as 0, 0, 0"), "{}", run.stderr);
    assert_eq!(run.stdout, "");
}

#[test]
fn frame_281_root_uses_sacr_where_lpsi_is_zero() {
    let raw = Raw::read(NIMBLE);
    assert!(raw.is_zero(281, "LPSI"));
    let joints = build(HUMAN, "human", NIMBLE, &["--frame", "281"]);
    let front = avg(&[raw.cm(281, "LASI"), raw.cm(281, "RASI")]);
    close(joints["root"], avg(&[front, raw.cm(281, "SACR")]));
    // The pelvis height of frame 60, not 25 cm lower.
    let at_60 = build(HUMAN, "human", NIMBLE, &["--frame", "60"]);
    assert!((joints["root"][1] - at_60["root"][1]).abs() < 5.0);
}

#[test]
fn frame_1_left_wrist_is_lwrb_not_half_of_it() {
    let raw = Raw::read(NIMBLE);
    assert!(raw.is_zero(1, "LWRA"));
    let joints = build(HUMAN, "human", NIMBLE, &["--frame", "1"]);
    close(joints["left_wrist"], raw.cm(1, "LWRB"));
}

#[test]
fn every_rule_form_and_else_chain_skips_zero_gaps() {
    let raw = Raw::read(NIMBLE);
    for m in ["LPSI", "T10", "RBAK"] {
        assert!(raw.is_zero(281, m), "{m}");
    }
    let c = |m: &str| raw.cm(281, m);
    let j = build(FORMS, "forms", NIMBLE, &["--frame", "281"]);
    close(j["direct"], c("SACR"));
    close(j["averaged"], c("RPSI"));
    close(j["chain"], c("C7"));
    let (a, b, h) = (c("LASI"), c("LKNE"), c("STRN")[1]);
    close(j["across"], lerp(a, b, (h - a[1]) / (b[1] - a[1])));
    close(j["across_length"], c("LKNE"));
    close(j["lerped"], lerp(c("LASI"), c("RASI"), 0.25));
    close(j["shifted"], add(c("SACR"), [0.0, 10.0, 0.0]));
    close(j["built"], [c("SACR")[0], c("C7")[1], c("C7")[2]]);
    close(j["nested"], avg(&[c("SACR"), c("RPSI")]));
    close(j["wrist"], avg(&[c("LWRA"), c("LWRB")]));
    // At frame 1 the first alternatives hold, except the wrist's.
    let c = |m: &str| raw.cm(1, m);
    let j = build(FORMS, "forms", NIMBLE, &["--frame", "1"]);
    close(j["direct"], c("LPSI"));
    close(j["chain"], c("LPSI"));
    close(j["lerped"], lerp(c("LPSI"), c("RPSI"), 0.25));
    close(j["wrist"], c("LWRB"));
}

#[test]
fn without_fallbacks_every_form_is_e0402_unless_zeros_are_kept() {
    let run = skelc(&[
        "build",
        FORMS,
        "--skeleton",
        "strict",
        "--trc",
        NIMBLE,
        "--frame",
        "281",
    ]);
    assert_eq!(run.code, 1);
    assert_eq!(
        run.stderr.matches("error[E0402]").count(),
        7,
        "{}",
        run.stderr
    );
    assert!(
        run.stderr.matches("written as 0, 0, 0").count() >= 7,
        "{}",
        run.stderr
    );
    // `--keep-zeros` reads them as positions (the old behaviour), warned.
    let run = skelc(&[
        "build",
        FORMS,
        "--skeleton",
        "strict",
        "--trc",
        NIMBLE,
        "--frame",
        "281",
        "--keep-zeros",
        "--emit",
        "json",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stderr
            .contains("warning[W0403(marker_at_origin)]: marker `LPSI`"),
        "{}",
        run.stderr
    );
}

#[test]
fn the_mean_skips_zero_gaps() {
    let raw = Raw::read(NIMBLE);
    let frames: Vec<i64> = (270..=281).filter(|&f| !raw.is_zero(f, "LPSI")).collect();
    assert!(!frames.is_empty() && frames.len() < 12);
    let want = avg(&frames
        .iter()
        .map(|&f| raw.cm(f, "LPSI"))
        .collect::<Vec<_>>());
    let j = build(FORMS, "forms", NIMBLE, &["--mean", "270..281"]);
    close(j["direct"], want);
}

#[test]
fn the_default_pose_skips_frames_with_zero_gaps() {
    // `strict` has no fallbacks: its default frame is the first where
    // none of its markers is written as zeros (LPSI from 279, T10 from 268
    // and RBAK from 259 are, so that frame is early in the capture).
    let raw = Raw::read(NIMBLE);
    let needed = ["LASI", "RASI", "LPSI", "RPSI", "LKNE", "T10", "C7", "RBAK"];
    let first = raw
        .rows
        .iter()
        .map(|(n, _)| *n)
        .find(|&n| needed.iter().all(|m| !raw.is_zero(n, m)))
        .unwrap();
    let j = build(FORMS, "strict", NIMBLE, &[]);
    close(j["direct"], raw.cm(first, "LPSI"));
    close(j["back"], raw.cm(first, "RBAK"));
    // The fallbacks of `forms` make frame 1 usable: its wrist is LWRB.
    let j = build(FORMS, "forms", NIMBLE, &[]);
    close(j["wrist"], raw.cm(1, "LWRB"));
}

#[test]
fn hsorby_ij_is_a_gap_in_every_frame() {
    let arm = build(
        "tests/fixtures/zeros/hsorby_zero_marker.skel",
        "arm",
        HSORBY,
        &[],
    );
    // mm to cm: `gu` alone, not the mean with the origin.
    let raw = Raw::read(HSORBY);
    let first = raw.rows[0].0;
    close(
        arm["shoulder"],
        raw.at(first, "gu").unwrap().map(|c| c / 10.0),
    );
    let run = skelc(&[
        "build",
        "tests/fixtures/zeros/hsorby_zero_marker.skel",
        "--skeleton",
        "needs_ij",
        "--trc",
        HSORBY,
    ]);
    assert_eq!(run.code, 1);
    assert!(run.stderr.contains("error[E0405]"), "{}", run.stderr);
    assert!(
        run.stderr
            .contains("`ij` is missing in all 1091 frames (written as 0, 0, 0)"),
        "{}",
        run.stderr
    );
    let run = skelc(&[
        "build",
        "tests/fixtures/zeros/hsorby_zero_marker.skel",
        "--skeleton",
        "needs_ij",
        "--trc",
        HSORBY,
        "--keep-zeros",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stderr.contains("W0403"), "{}", run.stderr);
    // `check --trc` reports `ij`'s gaps for both skeletons, and none with
    // `--keep-zeros`.
    let check = |extra: &[&str]| {
        let mut args = vec![
            "check",
            "tests/fixtures/zeros/hsorby_zero_marker.skel",
            "--trc",
            HSORBY,
        ];
        args.extend_from_slice(extra);
        skelc(&args)
    };
    let run = check(&[]);
    assert_eq!(
        run.stderr
            .matches("warning[W0402(marker_gap)]: marker `ij` has gaps in all 1091 frames")
            .count(),
        2,
        "{}",
        run.stderr
    );
    let run = check(&["--keep-zeros", "--deny", "warnings"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(!run.stderr.contains("W0402"), "{}", run.stderr);
}

#[test]
fn cali_zero_gaps_fall_back_and_check_reports_them_all() {
    let raw = Raw::read(CALI);
    let frame = raw
        .rows
        .iter()
        .map(|(n, _)| *n)
        .find(|&n| raw.is_zero(n, "right_foot_index") && !raw.is_zero(n, "right_heel"))
        .expect("a frame with right_foot_index written as zeros");
    let f = frame.to_string();
    let j = build(
        "tests/fixtures/zeros/cali_holistic.skel",
        "holistic",
        CALI,
        &["--frame", &f],
    );
    close(j["foot_r"], j["heel_r"]);
    // Where both are zeros, the chain goes on to the ankle.
    if let Some(both) = raw.rows.iter().map(|(n, _)| *n).find(|&n| {
        raw.is_zero(n, "right_foot_index")
            && raw.is_zero(n, "right_heel")
            && !raw.is_zero(n, "right_ankle")
    }) {
        let f = both.to_string();
        let j = build(
            "tests/fixtures/zeros/cali_holistic.skel",
            "holistic",
            CALI,
            &["--frame", &f],
        );
        close(j["foot_r"], j["ankle_r"]);
    }
    let run = skelc(&[
        "check",
        "tests/fixtures/zeros/cali_holistic.skel",
        "--trc",
        CALI,
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stderr
            .contains("warning[W0404(joint_shadows_marker)]: joint `nose`"),
        "{}",
        run.stderr
    );
    assert!(
        run.stderr
            .contains("marker `right_foot_index` has gaps in 13 of the 133 frames"),
        "{}",
        run.stderr
    );
    let denied = skelc(&[
        "check",
        "tests/fixtures/zeros/cali_holistic.skel",
        "--trc",
        CALI,
        "--deny",
        "warnings",
    ]);
    assert_eq!(denied.code, 1);
}

#[test]
fn check_trc_reports_every_needed_marker_with_gaps_over_the_whole_capture() {
    let run = skelc(&["check", HUMAN, "--trc", NIMBLE]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    for (marker, range) in [
        ("LPSI", "frames 279 to 281"),
        ("T10", "frames 268 to 281"),
        ("LWRA", "frames 1 to 29"),
    ] {
        let at = run
            .stderr
            .find(&format!("marker `{marker}` has gaps"))
            .unwrap_or_else(|| panic!("{marker}: {}", run.stderr));
        let rest = &run.stderr[at..];
        let block = &rest[..rest.find("\n\n").unwrap_or(rest.len())];
        assert!(block.contains(range), "{block}");
        assert!(block.contains("written as 0, 0, 0"), "{block}");
    }
    // RBAK has gaps too, but the human does not use it.
    assert!(!run.stderr.contains("marker `RBAK`"), "{}", run.stderr);
}

#[test]
fn check_deny_warnings_fails_whenever_build_warns_for_a_reason_not_about_the_frame() {
    // The warnings that depend on the chosen frame (`check --trc` computes
    // the pose lints W0405-W0407 on the first complete frame only).
    let frame_dependent = ["W0401", "W0403", "W0405", "W0406", "W0407"];
    let checked = skelc(&[
        "check", HUMAN, "--trc", NIMBLE, "--deny", "warnings", "--format", "short",
    ]);
    for pose in [
        &["--frame", "1"][..],
        &["--frame", "60"],
        &["--frame", "270"],
        &["--frame", "281"],
        &[],
    ] {
        let mut args = vec![
            "build",
            HUMAN,
            "--skeleton",
            "human",
            "--trc",
            NIMBLE,
            "--format",
            "short",
        ];
        args.extend_from_slice(pose);
        let built = skelc(&args);
        let codes: Vec<&str> = built
            .stderr
            .lines()
            .filter_map(|l| l.split("warning[").nth(1))
            .map(|rest| &rest[..5])
            .filter(|c| !frame_dependent.contains(c))
            .collect();
        if !codes.is_empty() {
            assert_eq!(
                checked.code, 1,
                "build {pose:?} warns {codes:?}; check: {}",
                checked.stderr
            );
            for code in codes {
                assert!(
                    checked.stderr.contains(code),
                    "{code} in check: {}",
                    checked.stderr
                );
            }
        }
    }
}

#[test]
fn a_skeletons_allow_silences_the_capture_lints() {
    let built = skelc(&[
        "build",
        "tests/fixtures/zeros/human_variants.skel",
        "--skeleton",
        "quiet",
        "--trc",
        NIMBLE,
        "--frame",
        "60",
        "--emit",
        "json",
    ]);
    assert_eq!(built.code, 0, "{}", built.stderr);
    assert!(!built.stderr.contains("W0302"), "{}", built.stderr);
    let loud = skelc(&[
        "build",
        HUMAN,
        "--skeleton",
        "human",
        "--trc",
        NIMBLE,
        "--frame",
        "60",
        "--emit",
        "json",
    ]);
    assert!(loud.stderr.contains("W0302"), "{}", loud.stderr);
    // In `check`, a capture lint is dropped when every skeleton checked
    // against the capture allows it: `strict` does not.
    let checked = skelc(&[
        "check",
        "tests/fixtures/zeros/human_variants.skel",
        "--trc",
        NIMBLE,
    ]);
    assert!(checked.stderr.contains("W0302"), "{}", checked.stderr);
}

#[test]
fn markers_reports_gaps_whatever_the_encoding() {
    let run = skelc(&["markers", NIMBLE, "--format", "json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let v: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(v["missing"]["LWRA"], 29);
    assert_eq!(v["zeros"]["LWRA"], 29);
    assert_eq!(v["empty"]["LWRA"], 0);
    let run = skelc(&["markers", NIMBLE, "--format", "json", "--keep-zeros"]);
    let v: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(v["missing"]["LWRA"], 0);
    assert_eq!(v["zeros"]["LWRA"], 29);
}
