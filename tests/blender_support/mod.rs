//! What the tests that judge skelc's output with outside programs share:
//! running skelc, finding Blender and reading the bone heads its import
//! scripts (`tests/blender/`) report, and the std examples' takes.

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use glam::DVec3;
use serde_json::Value;

pub const SKELC: &str = env!("CARGO_BIN_EXE_skelc");

/// `blender` on PATH, if any.
pub fn blender() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join("blender"))
        .find(|candidate| candidate.is_file())
}

/// Blender, or `None` after saying on stderr that `what` is skipped;
/// a panic instead when `SKELC_REQUIRE_BLENDER=1` (set by `.ci/run` once
/// it has installed Blender).
pub fn blender_or_skip(what: &str) -> Option<PathBuf> {
    let found = blender();
    if found.is_none() {
        if std::env::var("SKELC_REQUIRE_BLENDER").as_deref() == Ok("1") {
            panic!("SKELC_REQUIRE_BLENDER=1 but `blender` is not on PATH");
        }
        eprintln!("skipped: blender not installed ({what})");
    }
    found
}

/// Runs skelc in `dir`; stdout, after asserting success.
pub fn skelc(dir: &Path, args: &[&str]) -> String {
    String::from_utf8(skelc_bytes(dir, args)).expect("UTF-8")
}

/// Runs skelc in `dir`; stdout as bytes, after asserting success.
pub fn skelc_bytes(dir: &Path, args: &[&str]) -> Vec<u8> {
    let out = Command::new(SKELC)
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("skelc runs");
    assert!(
        out.status.success(),
        "skelc {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// The heads a Blender script reports: per "frame" label (a scene frame,
/// or a time), per bone name, in the order reported.
pub type Heads = Vec<(f64, BTreeMap<String, DVec3>)>;

/// Blender runs `tests/blender/SCRIPT` on `file` with the list `frames`
/// (comma-separated) and reports the heads of its bones.
pub fn blender_heads(blender: &Path, script: &str, file: &Path, frames: &str) -> Heads {
    let script = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/blender")
        .join(script);
    let out = Command::new(blender)
        .args(["-b", "--factory-startup", "--python-exit-code", "1"])
        .arg("--python")
        .arg(&script)
        .arg("--")
        .arg(file)
        .arg(frames)
        .output()
        .expect("blender runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "blender failed on {}:\n{stdout}\n{}",
        file.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let mut heads = Heads::new();
    for line in stdout.lines() {
        if let Some(json) = line.strip_prefix("SKELC_HEADS ") {
            let value: Value = serde_json::from_str(json).expect("the script's JSON");
            let bones = value["heads"]
                .as_object()
                .expect("heads")
                .iter()
                .map(|(name, v)| (name.clone(), vec3(v)))
                .collect();
            heads.push((value["frame"].as_f64().expect("frame"), bones));
        }
    }
    assert_eq!(
        heads.len(),
        frames.split(',').count(),
        "blender reported every frame asked:\n{stdout}"
    );
    heads
}

pub fn vec3(v: &Value) -> DVec3 {
    let f = |i: usize| v[i].as_f64().expect("a number");
    DVec3::new(f(0), f(1), f(2))
}

/// The std examples over short ranges of their own captures: (folder,
/// skeleton, capture, rest frame, range).
pub const STD: &[(&str, &str, &str, &str, &str)] = &[
    (
        "std-gait2354",
        "human_gait2354.skel",
        "osm_Gait2354_subject01_walk1.trc",
        "41",
        "41..71",
    ),
    (
        "std-human",
        "human.skel",
        "nimble_WeirdFormatTests_markers.trc",
        "60",
        "100..130",
    ),
    (
        "std-human",
        "one_arm.skel",
        "nimble_WeirdFormatTests_markers.trc",
        "60",
        "100..130",
    ),
    (
        "std-pose2sim",
        "human_pose2sim.skel",
        "p2s_Standing_for_Scaling.trc",
        "1",
        "1..25",
    ),
    (
        "std-rajagopal",
        "human_rajagopal.skel",
        "osm_Rajagopal_motion_capture_walk.trc",
        "41",
        "41..71",
    ),
];

/// The examples' folder.
pub fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples")
}
