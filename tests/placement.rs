//! `--place origin` and `--face DIRECTION` on the std human over its whole
//! capture (`tests/data/trc/nimble_WeirdFormatTests_markers.trc`, 281
//! frames): the root over the origin at rest, the lowest joint at height
//! 0, the facing within 1 degree of +Z, every frame the same rigid motion
//! of the unplaced build (so bone lengths are unchanged), and the
//! placement written in the MEL and JSON headers.

use std::path::Path;
use std::process::Command;

use glam::{DQuat, DVec3};
use serde_json::Value;

const CAPTURE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/trc/nimble_WeirdFormatTests_markers.trc"
);

fn skelc(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")))
        .env("NO_COLOR", "1")
        .output()
        .expect("skelc runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn animated(extra: &[&str]) -> Value {
    let base = [
        "build",
        "std/human",
        "--skeleton",
        "human",
        "--trc",
        CAPTURE,
        "--animate",
        "--emit",
        "json",
    ];
    let (code, json, stderr) = skelc(&[&base[..], extra].concat());
    assert_eq!(code, 0, "{stderr}");
    serde_json::from_str(&json).expect("the output is JSON")
}

fn v3(value: &Value) -> DVec3 {
    let at = |i: usize| value[i].as_f64().expect("a number");
    DVec3::new(at(0), at(1), at(2))
}

fn names(document: &Value) -> Vec<String> {
    document["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .map(|j| j["name"].as_str().expect("a name").to_string())
        .collect()
}

fn rest(document: &Value) -> Vec<DVec3> {
    document["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .map(|j| v3(&j["position"]))
        .collect()
}

fn frames(document: &Value) -> Vec<Vec<DVec3>> {
    document["frames"]
        .as_array()
        .expect("frames")
        .iter()
        .map(|f| {
            f["positions"]
                .as_array()
                .expect("positions")
                .iter()
                .map(v3)
                .collect()
        })
        .collect()
}

/// The way the rest pose faces: left x up, its left the mean level
/// direction from the right hip and shoulder to the left ones.
fn facing(names: &[String], rest: &[DVec3]) -> DVec3 {
    let at = |name: &str| rest[names.iter().position(|n| n == name).expect("a joint")];
    let mut left = DVec3::ZERO;
    for (l, r) in [
        ("left_crotch", "right_crotch"),
        ("left_shoulder", "right_shoulder"),
    ] {
        let across = at(l) - at(r);
        left += DVec3::new(across.x, 0.0, across.z).normalize();
    }
    left.normalize().cross(DVec3::Y)
}

#[test]
fn place_origin_and_face_z_move_every_frame_alike() {
    let plain = animated(&[]);
    let placed = animated(&["--place", "origin", "--face", "+z"]);
    let names = names(&placed);
    let rest_placed = rest(&placed);

    // The root over the origin, the lowest joint on the floor.
    let root = rest_placed[0];
    assert!(root.x.abs() < 1e-6 && root.z.abs() < 1e-6, "root at {root}");
    let lowest = rest_placed
        .iter()
        .map(|p| p.y)
        .fold(f64::INFINITY, f64::min);
    assert!(lowest.abs() < 1e-6, "the lowest joint at {lowest}");
    // Facing +Z within 1 degree; the unplaced build faced elsewhere.
    let faces = facing(&names, &rest_placed);
    assert!(
        faces.angle_between(DVec3::Z).to_degrees() < 1.0,
        "faces {faces}"
    );
    let before = facing(&names, &rest(&plain));
    assert!(
        before.angle_between(DVec3::Z).to_degrees() > 5.0,
        "faced {before}"
    );

    // The placement in the header is the motion that takes every frame of
    // the plain build onto the placed one.
    let turn = placed["placement"]["turn"].as_f64().expect("the turn");
    let offset = v3(&placed["placement"]["offset"]);
    assert!(plain.get("placement").is_none());
    let motion = |p: DVec3| DQuat::from_rotation_y(turn.to_radians()) * p + offset;
    for (a, b) in rest(&plain).iter().zip(&rest_placed) {
        assert!(motion(*a).distance(*b) < 1e-6, "{a} -> {b}");
    }
    let (plain_frames, placed_frames) = (frames(&plain), frames(&placed));
    assert_eq!(plain_frames.len(), 281);
    assert_eq!(plain_frames.len(), placed_frames.len());
    let parents: Vec<Option<usize>> = placed["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .map(|j| {
            j["parent"]
                .as_str()
                .and_then(|p| names.iter().position(|n| n == p))
        })
        .collect();
    for (a, b) in plain_frames.iter().zip(&placed_frames) {
        for (j, (pa, pb)) in a.iter().zip(b).enumerate() {
            assert!(motion(*pa).distance(*pb) < 1e-6, "joint {j}: {pa} -> {pb}");
            // Bone lengths unchanged.
            if let Some(parent) = parents[j] {
                let (la, lb) = (pa.distance(a[parent]), pb.distance(b[parent]));
                assert!((la - lb).abs() < 1e-6, "joint {j}: {la} and {lb}");
            }
        }
    }
}

#[test]
fn the_mel_header_says_where_the_character_was_placed() {
    let (code, mel, stderr) = skelc(&[
        "build",
        "std/human",
        "--skeleton",
        "human",
        "--trc",
        CAPTURE,
        "--place",
        "origin",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let line = mel
        .lines()
        .find(|l| l.starts_with("// placed: "))
        .unwrap_or_else(|| panic!("{mel}"));
    assert!(
        line.starts_with("// placed: turned 0 degrees about Y, then moved by ("),
        "{line}"
    );
    assert!(line.ends_with(") cm"), "{line}");
}

#[test]
fn face_refuses_the_vertical_and_a_skeleton_without_sides() {
    let (code, _, stderr) = skelc(&[
        "build",
        "std/human",
        "--skeleton",
        "human",
        "--trc",
        CAPTURE,
        "--face",
        "+y",
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("`--face +y` is along Maya's up axis"),
        "{stderr}"
    );
    let dir = tempfile::tempdir().expect("a temporary folder");
    let trunk = dir.path().join("trunk.skel");
    std::fs::write(
        &trunk,
        "skeleton trunk {\n    joint root = avg(LASI, RASI) {\n        joint head = avg(LFHD, RFHD)\n    }\n}\n",
    )
    .expect("written");
    let trunk = trunk.display().to_string();
    let (code, _, stderr) = skelc(&["build", &trunk, "--trc", CAPTURE, "--face", "+z"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("E0440"), "{stderr}");
}

/// An arm whose bones change length through the take (mm): from the root
/// at (0, 1000, 0), the elbow 300, 310, 290, 400 and 305 away, the hand
/// 250, 260, 240, 255 and 500 from the elbow, in frames 1 to 5.
const ARM_TRC: &str = "PathFileType\t4\t(X/Y/Z)\tarm.trc
DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames
100\t100\t5\t3\tmm\t100\t1\t5
Frame#\tTime\tA\t\t\tB\t\t\tC\t\t
\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3
1\t0\t0\t1000\t0\t0\t1300\t0\t0\t1550\t0
2\t0.01\t0\t1000\t0\t310\t1000\t0\t310\t1260\t0
3\t0.02\t0\t1000\t0\t0\t1290\t0\t0\t1290\t240
4\t0.03\t0\t1000\t0\t0\t1400\t0\t0\t1655\t0
5\t0.04\t0\t1000\t0\t0\t1305\t0\t0\t1805\t0
";

const ARM: &str = "skeleton arm {
    joint root = A {
        joint elbow = B {
            joint hand = C
        }
    }
}
";

/// `--rest-lengths median` against the medians worked out by hand: over
/// frames 1..5, 305 mm and 255 mm; over 1..4 (an even count: the mean of
/// the middle two), 305 mm and 252.5 mm. The rest directions stay frame
/// 1's (straight up), the root stays where it was.
#[test]
fn rest_lengths_median_takes_each_bones_median_over_the_animated_frames() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::write(dir.path().join("arm.trc"), ARM_TRC).expect("written");
    std::fs::write(dir.path().join("arm.skel"), ARM).expect("written");
    let skeleton = dir.path().join("arm.skel").display().to_string();
    let capture = dir.path().join("arm.trc").display().to_string();
    let build = |extra: &[&str]| {
        let base = ["build", &skeleton, "--trc", &capture, "--emit", "json"];
        let (code, json, stderr) = skelc(&[&base[..], extra].concat());
        assert_eq!(code, 0, "{stderr}");
        let document: Value = serde_json::from_str(&json).expect("JSON");
        rest(&document)
    };
    let at = |y: f64| DVec3::new(0.0, y, 0.0);
    let close = |a: &[DVec3], b: &[DVec3]| a.iter().zip(b).all(|(a, b)| a.distance(*b) < 1e-9);
    let pose = build(&["--animate", "--rest-lengths", "pose"]);
    assert!(close(&pose, &[at(100.0), at(130.0), at(155.0)]), "{pose:?}");
    let all = build(&["--animate", "--rest-lengths", "median"]);
    assert!(close(&all, &[at(100.0), at(130.5), at(156.0)]), "{all:?}");
    let even = build(&["--animate", "1..4", "--rest-lengths", "median"]);
    assert!(
        close(&even, &[at(100.0), at(130.5), at(155.75)]),
        "{even:?}"
    );
    let (code, _, stderr) = skelc(&[
        "build",
        &skeleton,
        "--trc",
        &capture,
        "--rest-lengths",
        "median",
    ]);
    assert_eq!(code, 2, "{stderr}");
}

#[test]
fn the_gltf_asset_holds_the_placement_as_the_json_does() {
    let args = |emit: &'static str| {
        [
            "build",
            "std/human",
            "--skeleton",
            "human",
            "--trc",
            CAPTURE,
            "--place",
            "origin",
            "--face",
            "+z",
            "--emit",
            emit,
        ]
    };
    let (code, gltf, stderr) = skelc(&args("gltf"));
    assert_eq!(code, 0, "{stderr}");
    let gltf: Value = serde_json::from_str(&gltf).expect("the glTF is JSON");
    let (code, json, stderr) = skelc(&args("json"));
    assert_eq!(code, 0, "{stderr}");
    let json: Value = serde_json::from_str(&json).expect("JSON");
    let placement = &gltf["asset"]["extras"]["skelc"]["placement"];
    assert!(placement["turn"].is_number(), "{gltf}");
    assert_eq!(placement, &json["placement"]);
    // Without a placement the asset has no extras.
    let (code, plain, _) = skelc(&[
        "build",
        "std/human",
        "--skeleton",
        "human",
        "--trc",
        CAPTURE,
        "--emit",
        "gltf",
    ]);
    assert_eq!(code, 0);
    let plain: Value = serde_json::from_str(&plain).expect("JSON");
    assert!(plain["asset"].get("extras").is_none(), "{plain}");
}
