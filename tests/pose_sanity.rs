//! The pose sanity lints (W0405-W0407) on a real capture, through the
//! binary: a Z-up walking capture (`tests/data/trc/osc_std_walking2_markers.trc`,
//! in mm) warns `up_axis_mismatch` for a skeleton with the default
//! `up = y`, in `build` and in `check --trc`, and nothing with `up = z`.
//! The hand-written cases, one per lint firing and allowed, are in
//! `tests/diagnostics/W040[5-7]-*`.

use std::path::{Path, PathBuf};
use std::process::Command;

const CAPTURE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/trc/osc_std_walking2_markers.trc"
);

/// The walker's trunk on the capture's Plug-in Gait-like markers.
fn walker(settings: &str) -> String {
    format!(
        "skeleton walker {{
    {settings}
    joint root = avg(LASI, RASI, LPSI, RPSI) {{
        joint back = collinear(root, neck, at = T10) {{
            joint neck = C7 {{
                joint head = avg(LFHD, RFHD, LBHD, RBHD)
            }}
        }}
        joint left_knee = LLFC
        joint right_knee = RLFC
    }}
}}
"
    )
}

fn write_skeleton(name: &str, text: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("pose_sanity");
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("the skeleton is written");
    path
}

/// The pose sanity warnings of a run (`--format short`), without their
/// locations.
fn sanity_warnings(args: &[&str]) -> Vec<String> {
    let output = Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .args(["--format", "short"])
        .env("NO_COLOR", "1")
        .output()
        .expect("skelc runs");
    let stderr = String::from_utf8_lossy(&output.stderr).to_string();
    assert!(!stderr.contains("error["), "{args:?} failed:\n{stderr}");
    stderr
        .lines()
        .filter_map(|line| line.find("warning[W040").map(|at| line[at..].to_string()))
        .filter(|w| ["W0405", "W0406", "W0407"].iter().any(|c| w.contains(c)))
        .collect()
}

#[test]
fn a_z_up_capture_with_the_default_up_is_a_mismatch_in_build_and_check() {
    let skeleton = write_skeleton("default_up.skel", &walker(""));
    let skeleton = skeleton.to_str().expect("a UTF-8 path");
    let out = write_skeleton("default_up.mel", "");
    let out = out.to_str().expect("a UTF-8 path");
    for args in [
        vec!["build", skeleton, "--trc", CAPTURE, "-o", out],
        vec!["check", skeleton, "--trc", CAPTURE],
    ] {
        let warnings = sanity_warnings(&args);
        assert_eq!(warnings.len(), 1, "{args:?}: {warnings:?}");
        assert!(
            warnings[0].starts_with("warning[W0405]: the skeleton `walker` has `up = y`")
                && warnings[0].ends_with("stands along `z`"),
            "{args:?}: {warnings:?}"
        );
    }
}

#[test]
fn the_same_capture_with_up_z_is_clean() {
    let skeleton = write_skeleton("up_z.skel", &walker("up = z"));
    let skeleton = skeleton.to_str().expect("a UTF-8 path");
    let out = write_skeleton("up_z.mel", "");
    let out = out.to_str().expect("a UTF-8 path");
    for args in [
        vec!["build", skeleton, "--trc", CAPTURE, "-o", out],
        vec!["check", skeleton, "--trc", CAPTURE],
    ] {
        assert_eq!(sanity_warnings(&args), Vec::<String>::new(), "{args:?}");
    }
}
