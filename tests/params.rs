//! Subject parameters through the real binary: where each value comes
//! from (`--param` over `--params FILE` over the project file over the
//! default), the `.vsk`'s 0 ("not measured"), and that a single build and
//! a batch say so once. The values are read back from the JSON header
//! (`params`: value and source) and from the joint they move.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

const SKELC: &str = env!("CARGO_BIN_EXE_skelc");

/// A folder with a project, a skeleton whose joint `knee` lies `Drop`
/// below `LASI` (so the value shows in its position), and the examples'
/// human capture (metres, Y up).
struct Folder {
    dir: tempfile::TempDir,
}

impl Folder {
    fn new(toml: Option<&str>) -> Folder {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let top = dir.path();
        std::fs::create_dir(top.join(".git")).expect("a repository top");
        let capture = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/human/capture.trc");
        std::fs::copy(capture, top.join("capture.trc")).expect("copy the capture");
        std::fs::copy(top.join("capture.trc"), top.join("second.trc")).expect("copy");
        std::fs::write(
            top.join("legs.skel"),
            "skeleton legs {\n    up = y\n    param Drop: Length\n    param Spread: Length = 100mm\n    joint root = avg(LASI, RASI) {\n        joint knee = local(frame(origin = LASI, y = LASI - RASI, x = LKNE - LASI), x = Drop, y = Spread)\n    }\n}\n",
        )
        .expect("write the skeleton");
        std::fs::write(
            top.join("subject.mp"),
            "$Drop = 200\n$Spread = 0\n$Other = 3\n",
        )
        .expect("write the .mp");
        std::fs::write(top.join("other.mp"), "$Drop = 300\n").expect("write");
        if let Some(toml) = toml {
            std::fs::write(top.join("skelc.toml"), toml).expect("write the project file");
        }
        Folder { dir }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// `build legs.skel --trc capture.trc --emit json` with `extra`: the
    /// JSON and stderr, after asserting success.
    fn build(&self, extra: &[&str]) -> (Value, String) {
        let mut args = vec![
            "build",
            "legs.skel",
            "--trc",
            "capture.trc",
            "--frame",
            "1",
            "--emit",
            "json",
            "--scene-unit",
            "mm",
        ];
        args.extend(extra);
        let out = Command::new(SKELC)
            .args(&args)
            .current_dir(self.dir.path())
            .env("NO_COLOR", "1")
            .output()
            .expect("skelc runs");
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        assert!(out.status.success(), "{args:?}: {stderr}");
        (
            serde_json::from_slice(&out.stdout).expect("the JSON"),
            stderr,
        )
    }
}

/// The value and source the JSON header gives for `name`.
fn param(json: &Value, name: &str) -> (f64, String) {
    let entry = json["params"]
        .as_array()
        .expect("params")
        .iter()
        .find(|p| p["name"] == name)
        .unwrap_or_else(|| panic!("{name} in {json}"));
    (
        entry["value"].as_f64().expect("a value"),
        entry["source"].as_str().expect("a source").to_string(),
    )
}

#[test]
fn the_flag_wins_over_the_file_the_file_over_the_project_the_project_over_nothing() {
    let folder = Folder::new(Some("[params]\nDrop = \"40cm\"\n"));
    let (json, _) = folder.build(&[]);
    assert_eq!(
        param(&json, "Drop"),
        (400.0, "[params] of skelc.toml".into())
    );
    let (json, _) = folder.build(&["--params", "subject.mp"]);
    assert_eq!(param(&json, "Drop"), (200.0, "--params subject.mp".into()));
    let (json, _) = folder.build(&["--params", "subject.mp", "--param", "Drop=0.25m"]);
    assert_eq!(param(&json, "Drop"), (250.0, "--param".into()));
    // The project file's own parameter file, relative to its folder.
    let from_file = Folder::new(Some("params = \"other.mp\"\n"));
    let (json, _) = from_file.build(&[]);
    assert_eq!(param(&json, "Drop").0, 300.0);
    assert!(param(&json, "Drop").1.contains("other.mp"), "{json}");
    let (json, _) = from_file.build(&["--params", "subject.mp"]);
    assert_eq!(param(&json, "Drop").0, 200.0);
}

#[test]
fn the_value_moves_the_joint_that_uses_it() {
    let folder = Folder::new(None);
    let knee = |json: &Value| -> Vec<f64> {
        let joint = json["joints"]
            .as_array()
            .expect("joints")
            .iter()
            .find(|j| j["name"] == "knee")
            .expect("the knee")
            .clone();
        joint["position"]
            .as_array()
            .expect("a position")
            .iter()
            .map(|v| v.as_f64().expect("a number"))
            .collect()
    };
    let root = |json: &Value| -> Vec<f64> {
        json["joints"][0]["position"]
            .as_array()
            .expect("a position")
            .iter()
            .map(|v| v.as_f64().expect("a number"))
            .collect()
    };
    let (near, _) = folder.build(&["--param", "Drop=100mm", "--param", "Spread=0mm"]);
    let (far, _) = folder.build(&["--param", "Drop=300mm", "--param", "Spread=0mm"]);
    let distance = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt()
    };
    // Both knees lie on one line from LASI, 200 mm apart; the root stays.
    assert!((distance(&knee(&near), &knee(&far)) - 200.0).abs() < 1e-3);
    assert_eq!(root(&near), root(&far));
}

#[test]
fn a_files_zero_is_not_measured_and_the_build_says_so_once() {
    let folder = Folder::new(None);
    let (json, stderr) = folder.build(&["--params", "subject.mp"]);
    // `Spread` has a default: the file's 0 leaves it.
    assert_eq!(param(&json, "Spread"), (100.0, "default".into()));
    let note = "skelc: note: the parameter file gives 0 (Vicon's \"not measured\") for `Spread`: its default applies";
    assert_eq!(stderr.matches(note).count(), 1, "{stderr}");
    // A batch of two captures says it once too.
    std::fs::create_dir(folder.path("out")).expect("mkdir");
    let out = Command::new(SKELC)
        .args([
            "build",
            "legs.skel",
            "--trc",
            "capture.trc",
            "second.trc",
            "--params",
            "subject.mp",
            "-o",
            "out/{stem}.mel",
        ])
        .current_dir(folder.dir.path())
        .env("NO_COLOR", "1")
        .output()
        .expect("skelc runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert_eq!(stderr.matches(note).count(), 1, "{stderr}");
    assert!(folder.path("out/capture.mel").is_file() && folder.path("out/second.mel").is_file());
}

#[test]
fn cgm_lower_needs_only_the_legs_measurements() {
    // A lab that measured the legs only: the arms' parameters (no
    // defaults) belong to joints `cgm_lower` removes.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let static_trial = root.join("tests/data/c3d/pycgm_59993_Frame_Static.c3d");
    let legs = [
        "LeftLegLength=940mm",
        "RightLegLength=940mm",
        "LeftKneeWidth=105mm",
        "RightKneeWidth=105mm",
        "LeftAnkleWidth=70mm",
        "RightAnkleWidth=70mm",
    ];
    let run = |skeleton: &str| {
        let mut command = Command::new(SKELC);
        command.args(["build", "std/cgm", "--skeleton", skeleton, "--trc"]);
        command.arg(&static_trial);
        for value in legs {
            command.args(["--param", value]);
        }
        command
            .args(["--emit", "json"])
            .output()
            .expect("skelc runs")
    };
    let lower = run("cgm_lower");
    assert!(
        lower.status.success(),
        "{}",
        String::from_utf8_lossy(&lower.stderr)
    );
    let json: Value = serde_json::from_slice(&lower.stdout).expect("JSON");
    let names: Vec<&str> = json["params"]
        .as_array()
        .expect("params")
        .iter()
        .filter_map(|p| p["name"].as_str())
        .collect();
    assert!(names.contains(&"LeftKneeWidth"), "{names:?}");
    assert!(!names.iter().any(|n| n.contains("Elbow")), "{names:?}");
    // The full body still needs the arms' measurements, and says which.
    let full = run("cgm");
    assert_eq!(full.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&full.stderr);
    assert!(
        stderr.contains("the parameter `LeftElbowWidth` of `cgm` has no value"),
        "{stderr}"
    );
}

/// A measurement with no value is E0424 where the skeleton is evaluated
/// (`check --trc`), and no problem for `check` alone, which evaluates
/// nothing: a skeleton of subject measurements lints clean in CI.
#[test]
fn check_asks_for_a_value_only_when_it_evaluates_on_a_capture() {
    let folder = Folder::new(None);
    let check = |args: &[&str]| {
        let out = Command::new(SKELC)
            .arg("check")
            .args(args)
            .current_dir(folder.path("."))
            .env("NO_COLOR", "1")
            .output()
            .expect("skelc runs");
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (code, stderr) = check(&["legs.skel", "--deny", "warnings"]);
    assert_eq!(code, Some(0), "{stderr}");
    let (code, stderr) = check(&["legs.skel", "--trc", "capture.trc"]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains("E0424") && stderr.contains("Drop"),
        "{stderr}"
    );
    let (code, stderr) = check(&["legs.skel", "--trc", "capture.trc", "--param", "Drop=200mm"]);
    assert_eq!(code, Some(0), "{stderr}");
}

/// `check --trc` reports what stops `build` on its default pose (the
/// first complete frame): here a frame whose first axis is zero there.
#[test]
fn check_reports_the_frame_failures_that_stop_the_build() {
    let folder = Folder::new(None);
    std::fs::write(
        folder.path("flat.skel"),
        "skeleton flat {\n    up = y\n    joint root = avg(LASI, RASI) {\n        joint knee = local(frame(origin = LASI, y = LASI - LASI, x = LKNE - LASI), x = 10mm)\n    }\n}\n",
    )
    .expect("write the skeleton");
    let run = |command: &str| {
        let out = Command::new(SKELC)
            .args([command, "flat.skel", "--trc", "capture.trc"])
            .args(if command == "build" {
                &["-o", "flat.mel"][..]
            } else {
                &[][..]
            })
            .current_dir(folder.path("."))
            .env("NO_COLOR", "1")
            .output()
            .expect("skelc runs");
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    for command in ["build", "check"] {
        let (code, stderr) = run(command);
        assert_eq!(code, Some(1), "{command}: {stderr}");
        assert!(
            stderr.contains("error[E0420]: the `frame` of joint `knee` is degenerate in frame 1"),
            "{command}: {stderr}"
        );
    }
}
