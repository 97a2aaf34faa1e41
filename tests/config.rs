//! `skelc.toml` through the real binary: `check` and `build` find it by
//! walking up from the checked file, use its settings, and every flag on
//! the command line wins over the file. (The file's own problems, one
//! diagnostic case per code, are in `tests/diagnostics/E07*`.)

use std::path::{Path, PathBuf};
use std::process::Command;

const LEGS: &str = "skeleton legs {
    joint root = avg(LASI, RASI) {
        joint left_knee = LKNE
        joint right_knee = RKNE
        joint hand = LWRA
    }
}
";

/// A skeleton with a joint that has no mirror partner (W0002).
const ONE_WRIST: &str = "skeleton arm {
    joint root = avg(LASI, RASI) {
        joint left_wrist = LWRA
    }
}
";

/// A project: a repository top (`.git`) holding the capture of
/// `examples/human` as `takes/capture.trc`, a copy of it whose `LKNE` is
/// named `XKNE` as `takes/other.trc`, and `rigs/legs.skel`.
struct Project {
    dir: tempfile::TempDir,
}

impl Project {
    fn new(toml: Option<&str>) -> Project {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let top = dir.path();
        std::fs::create_dir_all(top.join(".git")).expect("mkdir");
        std::fs::create_dir_all(top.join("takes")).expect("mkdir");
        std::fs::create_dir_all(top.join("rigs")).expect("mkdir");
        let capture = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/human/capture.trc"),
        )
        .expect("the example capture");
        std::fs::write(top.join("takes/capture.trc"), &capture).expect("write");
        std::fs::write(
            top.join("takes/other.trc"),
            capture.replacen("\tLKNE\t", "\tXKNE\t", 1),
        )
        .expect("write");
        std::fs::write(top.join("rigs/legs.skel"), LEGS).expect("write");
        if let Some(toml) = toml {
            std::fs::write(top.join("skelc.toml"), toml).expect("write");
        }
        Project { dir }
    }

    fn path(&self) -> PathBuf {
        self.dir.path().to_path_buf()
    }

    /// Runs skelc in the project's top folder: (exit code, stdout, stderr).
    fn run(&self, args: &[&str]) -> (i32, String, String) {
        let output = Command::new(env!("CARGO_BIN_EXE_skelc"))
            .args(args)
            .current_dir(self.dir.path())
            .env("NO_COLOR", "1")
            .output()
            .expect("skelc runs");
        (
            output.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&output.stdout).into_owned(),
            String::from_utf8_lossy(&output.stderr).into_owned(),
        )
    }
}

#[test]
fn check_uses_the_capture_of_the_project_file_found_above_the_skeleton() {
    let bare = Project::new(None);
    let (code, _, stderr) = bare.run(&["check", "rigs/legs.skel"]);
    assert_eq!(
        (code, stderr.as_str()),
        (0, ""),
        "no capture: nothing to say"
    );

    let project = Project::new(Some("trc = \"takes/capture.trc\"\n"));
    let (code, _, stderr) = project.run(&["check", "rigs/legs.skel"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("takes/capture.trc"), "{stderr}");
    assert!(stderr.contains("W0302(trc_odd_layout)"), "{stderr}");
    assert!(stderr.contains("W0402(marker_gap)"), "{stderr}");

    // From inside the folder of the skeleton, the same file is found.
    let output = Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(["check", "legs.skel"])
        .current_dir(project.path().join("rigs"))
        .output()
        .expect("skelc runs");
    assert!(String::from_utf8_lossy(&output.stderr).contains("W0402(marker_gap)"));
}

#[test]
fn a_capture_on_the_command_line_wins_over_the_project_files() {
    let project = Project::new(Some("trc = \"takes/other.trc\"\n"));
    let (code, _, stderr) = project.run(&["check", "rigs/legs.skel"]);
    assert_eq!(code, 1, "the file's capture lacks LKNE: {stderr}");
    assert!(stderr.contains("`LKNE`"), "{stderr}");
    let (code, _, stderr) = project.run(&["check", "rigs/legs.skel", "--trc", "takes/capture.trc"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(!stderr.contains("other.trc"), "{stderr}");

    let (code, mel, stderr) = project.run(&["build", "rigs/legs.skel"]);
    assert_eq!((code, mel.as_str()), (1, ""), "{stderr}");
    let (code, mel, stderr) =
        project.run(&["build", "rigs/legs.skel", "--trc", "takes/capture.trc"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(mel.contains("// capture: takes/capture.trc\n"), "{mel}");
}

#[test]
fn allow_and_deny_of_the_file_add_to_the_command_lines() {
    let denied = Project::new(Some("trc = \"takes/capture.trc\"\ndeny = [\"warnings\"]\n"));
    let (code, _, stderr) = denied.run(&["check", "rigs/legs.skel"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(
        stderr.contains(
            "this warning is an error because of `deny = [\"warnings\"]` in `skelc.toml`"
        ),
        "{stderr}"
    );
    // `--allow` on the command line and `allow` in the file together.
    let (code, _, stderr) = denied.run(&[
        "check",
        "rigs/legs.skel",
        "--allow",
        "marker_gap",
        "--allow",
        "trc_odd_layout",
        // The hand hangs from the root: it stretches over the take, as
        // `build --animate` would warn and so `check --trc` does.
        "--allow",
        "bone_stretch",
    ]);
    assert_eq!((code, stderr.as_str()), (0, ""));

    let allowed = Project::new(Some(
        "trc = \"takes/capture.trc\"\nallow = [\"trc_odd_layout\"]\n",
    ));
    let (code, _, stderr) = allowed.run(&["check", "rigs/legs.skel"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        !stderr.contains("trc_odd_layout") && stderr.contains("marker_gap"),
        "{stderr}"
    );
    let (code, _, stderr) = allowed.run(&["check", "rigs/legs.skel", "--deny", "warnings"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("because of `--deny warnings`"), "{stderr}");
}

#[test]
fn keep_zeros_of_the_file_and_of_the_flag() {
    let project = Project::new(Some("trc = \"takes/capture.trc\"\nkeep-zeros = true\n"));
    let (code, _, stderr) = project.run(&["check", "rigs/legs.skel"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        !stderr.contains("marker_gap"),
        "zeros are positions: {stderr}"
    );
    let off = Project::new(Some("trc = \"takes/capture.trc\"\nkeep-zeros = false\n"));
    let (_, _, stderr) = off.run(&["check", "rigs/legs.skel", "--keep-zeros"]);
    assert!(!stderr.contains("marker_gap"), "the flag wins: {stderr}");
    let (_, _, stderr) = off.run(&["check", "rigs/legs.skel"]);
    assert!(stderr.contains("marker_gap"), "{stderr}");
    let (_, _, stderr) = project.run(&["check", "rigs/legs.skel", "--no-keep-zeros"]);
    assert!(
        stderr.contains("marker_gap"),
        "`--no-keep-zeros` wins: {stderr}"
    );
    let (_, _, stderr) =
        project.run(&["check", "rigs/legs.skel", "--no-keep-zeros", "--keep-zeros"]);
    assert!(
        !stderr.contains("marker_gap"),
        "the last flag wins: {stderr}"
    );
    let (code, _, stderr) = project.run(&["build", "rigs/legs.skel", "--no-keep-zeros"]);
    assert!(code == 0 && stderr.contains("marker_gap"), "{stderr}");
    let (code, _, stderr) = project.run(&["build", "rigs/legs.skel"]);
    assert!(
        code == 0 && !stderr.contains("marker_gap"),
        "zeros kept: {stderr}"
    );
}

#[test]
fn build_takes_units_axes_and_fps_from_the_file_unless_flags_say_otherwise() {
    let project = Project::new(Some(
        "trc = \"takes/capture.trc\"\nscene-unit = \"m\"\nmaya-up = \"z\"\nfps = 30\n",
    ));
    let (code, mel, stderr) = project.run(&["build", "rigs/legs.skel"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(mel.contains("// units: capture m, Maya scene m"), "{mel}");
    assert!(mel.contains("Maya up z"), "{mel}");

    let (code, mel, stderr) = project.run(&[
        "build",
        "rigs/legs.skel",
        "--scene-unit",
        "mm",
        "--maya-up",
        "y",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(mel.contains("Maya scene mm"), "{mel}");
    assert!(mel.contains("Maya up y"), "{mel}");

    let (code, mel, stderr) = project.run(&["build", "rigs/legs.skel", "--animate", "30..32"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(mel.contains("ntsc"), "30 fps is Maya's ntsc: {mel}");
    let (code, mel, stderr) = project.run(&[
        "build",
        "rigs/legs.skel",
        "--animate",
        "30..32",
        "--fps",
        "24",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(mel.contains("film") && !mel.contains("ntsc"), "{mel}");
}

#[test]
fn build_without_a_capture_anywhere_cannot_run() {
    let project = Project::new(None);
    let (code, _, stderr) = project.run(&["build", "rigs/legs.skel"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("`skelc build` needs a capture"), "{stderr}");
    assert!(stderr.contains("skelc.toml"), "{stderr}");
}

#[test]
fn a_broken_project_file_stops_build_and_is_reported_by_check() {
    let project = Project::new(Some("trc = \"takes/capture.trc\"\nfps = \"fast\"\n"));
    let (code, mel, stderr) = project.run(&["build", "rigs/legs.skel"]);
    assert_eq!((code, mel.as_str()), (1, ""), "{stderr}");
    assert!(stderr.contains("error[E0703]"), "{stderr}");
    let (code, _, stderr) = project.run(&["check", "rigs/legs.skel", "--format", "short"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("skelc.toml:2:7: error[E0703]"), "{stderr}");
}

#[test]
fn files_of_two_projects_are_checked_each_with_its_own_file() {
    let project = Project::new(Some("trc = \"takes/capture.trc\"\n"));
    let other = project.path().join("other");
    std::fs::create_dir_all(&other).expect("mkdir");
    std::fs::write(other.join("skelc.toml"), "deny = [\"warnings\"]\n").expect("write");
    std::fs::write(other.join("legs.skel"), ONE_WRIST).expect("write");
    std::fs::write(project.path().join("rigs/legs.skel"), ONE_WRIST).expect("write");
    let (code, _, stderr) = project.run(&[
        "check",
        "rigs/legs.skel",
        "other/legs.skel",
        "--format",
        "short",
    ]);
    // `left_wrist` has no partner in both files: a warning under the top
    // project file, an error under `other/skelc.toml`'s `deny`; only the
    // top one's capture is read.
    assert_eq!(code, 1, "{stderr}");
    let lines: Vec<&str> = stderr.lines().filter(|l| l.contains("W0002")).collect();
    assert_eq!(lines.len(), 2, "{stderr}");
    assert!(
        lines[0].starts_with("rigs/legs.skel:") && lines[0].contains("warning[W0002"),
        "{stderr}"
    );
    assert!(
        lines[1].starts_with("other/legs.skel:") && lines[1].contains("error[W0002"),
        "{stderr}"
    );
    assert_eq!(stderr.matches("W0402").count(), 1, "{stderr}");
}
