//! An outside reader of `--emit bvh`: Blender (Debian's `blender`
//! package, in background mode) imports the BVH of every std example and
//! of a hand-made case with its own importer, and the head of every bone
//! in every frame it reports matches the JSON `positions` of the same
//! build within 1e-3 scene units.
//!
//! Where `blender` is not on PATH the test says "skipped: blender not
//! installed" on stderr and passes, unless `SKELC_REQUIRE_BLENDER=1`
//! (set by `.ci/run` once it has installed Blender) makes that a failure.

mod eval_support;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use eval_support::trc;
use glam::{DMat3, DVec3};
use serde_json::Value;

const SKELC: &str = env!("CARGO_BIN_EXE_skelc");
const TOLERANCE: f64 = 1e-3;

/// `blender` on PATH, if any.
fn blender() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join("blender"))
        .find(|candidate| candidate.is_file())
}

/// Runs skelc in `dir`; stdout, after asserting success.
fn skelc(dir: &Path, args: &[&str]) -> String {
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
    String::from_utf8(out.stdout).expect("UTF-8")
}

/// The heads Blender reports, per scene frame, per bone name.
type Heads = BTreeMap<i64, BTreeMap<String, DVec3>>;

/// Blender imports `bvh` and reports the heads of scene frames `frames`.
fn blender_heads(blender: &Path, bvh: &Path, frames: &[i64]) -> Heads {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/blender/import_bvh.py");
    let list: Vec<String> = frames.iter().map(i64::to_string).collect();
    let out = Command::new(blender)
        .args(["-b", "--factory-startup", "--python-exit-code", "1"])
        .arg("--python")
        .arg(&script)
        .arg("--")
        .arg(bvh)
        .arg(list.join(","))
        .output()
        .expect("blender runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "blender failed on {}:\n{stdout}\n{}",
        bvh.display(),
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
            heads.insert(value["frame"].as_i64().expect("frame"), bones);
        }
    }
    assert_eq!(
        heads.keys().copied().collect::<Vec<_>>(),
        frames,
        "blender reported every frame asked:\n{stdout}"
    );
    heads
}

fn vec3(v: &Value) -> DVec3 {
    let f = |i: usize| v[i].as_f64().expect("a number");
    DVec3::new(f(0), f(1), f(2))
}

/// Builds `args` as JSON and as BVH in `dir`, has Blender import the BVH
/// and compares every bone head of every frame with the JSON positions;
/// returns the largest difference.
fn check(blender: &Path, dir: &Path, args: &[&str]) -> f64 {
    let out = tempfile::tempdir().expect("temp dir");
    let bvh = out.path().join("take.bvh");
    let mut all = args.to_vec();
    all.extend(["--emit", "json"]);
    let json: Value = serde_json::from_str(&skelc(dir, &all)).expect("JSON");
    let mut all = args.to_vec();
    let bvh_arg = bvh.to_str().expect("UTF-8 path");
    all.extend(["--emit", "bvh", "-o", bvh_arg]);
    skelc(dir, &all);

    let joints: Vec<&str> = json["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .map(|j| j["name"].as_str().expect("name"))
        .collect();
    let frames = json["frames"].as_array().expect("frames");
    assert!(frames.len() >= 2, "{args:?}: a take, not a pose");
    // The BVH's first frame is Blender's scene frame 1.
    let scene_frames: Vec<i64> = (1..=frames.len() as i64).collect();
    let heads = blender_heads(blender, &bvh, &scene_frames);
    let mut worst = 0.0_f64;
    for (t, frame) in frames.iter().enumerate() {
        let bones = &heads[&(t as i64 + 1)];
        // One bone per joint: End Sites make no bone of their own.
        let mut names: Vec<&str> = bones.keys().map(String::as_str).collect();
        let mut expected_names = joints.clone();
        names.sort_unstable();
        expected_names.sort_unstable();
        assert_eq!(names, expected_names, "{args:?}: Blender's bones");
        for (j, name) in joints.iter().enumerate() {
            let expected = vec3(&frame["positions"][j]);
            let got = bones[*name];
            let d = (got - expected).length();
            assert!(
                d < TOLERANCE,
                "{args:?}: capture frame {}, joint `{name}`: Blender {got} != skelc {expected} ({d})",
                frame["frame"]
            );
            worst = worst.max(d);
        }
    }
    eprintln!("blender: {args:?}: largest difference {worst:.3e}");
    worst
}

/// The std examples over short ranges of their own captures: (folder,
/// skeleton, capture, rest frame, range).
const STD: &[(&str, &str, &str, &str, &str)] = &[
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

/// A hand-made body: hips with two children (the chest aims, the knee
/// gives the up), moving through the capture volume while it turns about
/// a tilted axis and the knee bends, so every BVH channel of the take is
/// non-zero somewhere.
const BODY: &str = "skeleton body {\n    joint hips = H {\n        joint chest = C {\n            joint head = N\n        }\n        joint knee = K {\n            joint foot = F\n        }\n    }\n}\n";

fn body_capture() -> String {
    let axis = DVec3::new(0.3, 1.0, 0.2).normalize();
    let rows: Vec<_> = (0..12)
        .map(|i| {
            let t = f64::from(i);
            let turn = DMat3::from_axis_angle(axis, (25.0 * t).to_radians());
            let bend = (8.0 * t).to_radians();
            let hips = DVec3::new(4.0 * t, 90.0 + t.sin(), -3.0 * t);
            let knee = DVec3::new(2.0, -40.0, 1.0);
            let foot = knee + 40.0 * DVec3::new(0.0, -bend.cos(), -bend.sin());
            let points = [
                DVec3::ZERO,
                DVec3::new(1.0, 30.0, 2.0),
                DVec3::new(2.0, 55.0, 4.0),
                knee,
                foot,
            ];
            let cells = points
                .iter()
                .map(|p| {
                    let w = hips + turn * *p;
                    Some([w.x, w.y, w.z])
                })
                .collect();
            (i64::from(i) + 1, 0.01 * t, cells)
        })
        .collect();
    trc("cm", &["H", "C", "N", "K", "F"], &rows)
}

#[test]
fn blender_imports_the_bvh_at_the_json_positions() {
    let Some(blender) = blender() else {
        if std::env::var("SKELC_REQUIRE_BLENDER").as_deref() == Ok("1") {
            panic!("SKELC_REQUIRE_BLENDER=1 but `blender` is not on PATH");
        }
        eprintln!("skipped: blender not installed (the BVH is not checked by Blender's importer)");
        return;
    };
    let started = Instant::now();
    let mut worst = 0.0_f64;
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    for &(dir, skel, capture, rest, range) in STD {
        let dir = examples.join(dir);
        let base = [
            "build",
            skel,
            "--trc",
            capture,
            "--frame",
            rest,
            "--animate",
            range,
        ];
        worst = worst.max(check(&blender, &dir, &base));
    }
    // A Z-up build in metres: other axes and a smaller unit.
    let (dir, skel, capture, rest, range) = STD[1];
    let z_up = [
        "build",
        skel,
        "--trc",
        capture,
        "--frame",
        rest,
        "--animate",
        range,
        "--maya-up",
        "z",
        "--scene-unit",
        "m",
    ];
    worst = worst.max(check(&blender, &examples.join(dir), &z_up));

    let case = tempfile::tempdir().expect("temp dir");
    std::fs::write(case.path().join("s.skel"), BODY).expect("write");
    std::fs::write(case.path().join("c.trc"), body_capture()).expect("write");
    let hand = [
        "build",
        "s.skel",
        "--trc",
        "c.trc",
        "--frame",
        "1",
        "--animate",
    ];
    worst = worst.max(check(&blender, case.path(), &hand));
    eprintln!(
        "blender: {} builds imported, largest |head - position| {worst:.3e} scene units, in {:.1} s",
        STD.len() + 2,
        started.elapsed().as_secs_f64()
    );
}
