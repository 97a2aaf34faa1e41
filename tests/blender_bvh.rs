//! An outside reader of `--emit bvh`: Blender (Debian's `blender`
//! package, in background mode) imports the BVH of every std example and
//! of a hand-made case with its own importer, and the head of every bone
//! in every frame it reports matches the JSON `positions` of the same
//! build within 1e-3 scene units.
//!
//! Where `blender` is not on PATH the test says "skipped: blender not
//! installed" on stderr and passes, unless `SKELC_REQUIRE_BLENDER=1`
//! (set by `.ci/run` once it has installed Blender) makes that a failure.

mod blender_support;
mod eval_support;

use std::path::Path;
use std::time::Instant;

use blender_support::{blender_heads, blender_or_skip, skelc, vec3, STD};
use eval_support::trc;
use glam::{DMat3, DVec3};
use serde_json::Value;

const TOLERANCE: f64 = 1e-3;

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
    let scene_frames: Vec<String> = (1..=frames.len()).map(|f| f.to_string()).collect();
    let heads = blender_heads(blender, "import_bvh.py", &bvh, &scene_frames.join(","));
    let mut worst = 0.0_f64;
    for (t, frame) in frames.iter().enumerate() {
        let (scene_frame, bones) = &heads[t];
        assert_eq!(*scene_frame, t as f64 + 1.0, "blender's frames in order");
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
    let Some(blender) = blender_or_skip("the BVH is not checked by Blender's importer") else {
        return;
    };
    let started = Instant::now();
    let mut worst = 0.0_f64;
    for take in STD {
        worst = worst.max(check(&blender, &take.folder(), &take.animated()));
    }
    // A Z-up build in metres: other axes and a smaller unit.
    let mut z_up = STD[1].animated();
    z_up.extend(["--maya-up", "z", "--scene-unit", "m"]);
    worst = worst.max(check(&blender, &STD[1].folder(), &z_up));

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
