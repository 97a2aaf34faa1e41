//! `skelc build --animate`: hand-computed cases (world frames, Maya
//! rotations and BVH channels in closed form, within 1e-9), and the
//! invariants of every std skeleton animated over its real capture.

#[path = "blender_support/mod.rs"]
mod blender_support;
#[path = "c3d_support/mod.rs"]
mod c3d_support;
mod eval_support;
mod mel_reader;

use std::path::Path;
use std::process::Command;

use blender_support::STD;
use eval_support::trc;
use glam::{DMat3, DQuat, DVec3};
use serde_json::Value;

const SKELC: &str = env!("CARGO_BIN_EXE_skelc");
const TOLERANCE: f64 = 1e-9;

/// Runs skelc in `dir`; (stdout, stderr, exit code).
fn skelc(dir: &Path, args: &[&str]) -> (String, String, i32) {
    let out = Command::new(SKELC)
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("skelc runs");
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        out.status.code().unwrap_or(-1),
    )
}

/// A skeleton and a capture in a temporary folder.
struct Case {
    dir: tempfile::TempDir,
}

impl Case {
    fn new(skel: &str, capture: &str) -> Case {
        let dir = tempfile::tempdir().expect("temp dir");
        std::fs::write(dir.path().join("s.skel"), skel).expect("write");
        std::fs::write(dir.path().join("c.trc"), capture).expect("write");
        Case { dir }
    }

    fn build(&self, extra: &[&str]) -> (String, String) {
        self.build_frames(None, extra)
    }

    /// `--animate RANGE` (every frame when `None`).
    fn build_frames(&self, range: Option<&str>, extra: &[&str]) -> (String, String) {
        let mut args = vec![
            "build",
            "s.skel",
            "--trc",
            "c.trc",
            "--frame",
            "1",
            "--animate",
        ];
        args.extend(range);
        args.extend(extra);
        let (out, err, code) = skelc(self.dir.path(), &args);
        assert_eq!(code, 0, "{err}");
        (out, err)
    }

    fn json(&self) -> (Value, String) {
        let (out, err) = self.build(&["--emit", "json"]);
        (serde_json::from_str(&out).expect("valid JSON"), err)
    }

    fn bvh(&self) -> Vec<Vec<f64>> {
        let (out, _) = self.build(&["--emit", "bvh"]);
        bvh_motion(&out)
    }
}

/// The numbers of each frame line of a BVH's MOTION section.
fn bvh_motion(text: &str) -> Vec<Vec<f64>> {
    let motion = text.split("MOTION\n").nth(1).expect("a MOTION section");
    motion
        .lines()
        .skip(2)
        .map(|l| {
            l.split(' ')
                .map(|v| v.parse::<f64>().expect("a number"))
                .collect()
        })
        .collect()
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

fn vec3(v: &Value) -> DVec3 {
    DVec3::new(f(&v[0]), f(&v[1]), f(&v[2]))
}

fn world(json: &Value, frame: usize, joint: usize) -> DMat3 {
    let q = &json["frames"][frame]["orientations"][joint];
    DMat3::from_quat(DQuat::from_xyzw(f(&q[0]), f(&q[1]), f(&q[2]), f(&q[3])))
}

fn maya(json: &Value, frame: usize, joint: usize) -> [f64; 3] {
    let r = &json["frames"][frame]["rotations"][joint];
    [f(&r[0]), f(&r[1]), f(&r[2])]
}

fn position(json: &Value, frame: usize, joint: usize) -> DVec3 {
    vec3(&json["frames"][frame]["positions"][joint])
}

fn assert_mat(a: DMat3, b: DMat3, what: &str) {
    for c in 0..3 {
        assert!(
            (a.col(c) - b.col(c)).length() < TOLERANCE,
            "{what}: {a:?} != {b:?}"
        );
    }
}

fn assert_angles(a: [f64; 3], b: [f64; 3], what: &str) {
    for i in 0..3 {
        assert!((a[i] - b[i]).abs() < TOLERANCE, "{what}: {a:?} != {b:?}");
    }
}

fn assert_point(a: DVec3, b: DVec3, what: &str) {
    assert!((a - b).length() < TOLERANCE, "{what}: {a} != {b}");
}

/// BVH channels of joint `j` (ZXY) as [x, y, z] degrees; the root has
/// three position channels first.
fn bvh_angles(line: &[f64], j: usize) -> [f64; 3] {
    let at = 3 + 3 * j;
    [line[at + 1], line[at + 2], line[at]]
}

type Cell = Option<[f64; 3]>;

fn p(v: DVec3) -> Cell {
    Some([v.x, v.y, v.z])
}

const ARM: &str = "skeleton arm {\n    joint shoulder = S {\n        joint elbow = E {\n            joint wrist = W\n        }\n    }\n}\n";

/// The arm: shoulder, elbow and wrist along +X at rest; the elbow bends by
/// `theta` degrees about Z.
fn arm_rows(angles: &[(i64, f64, Option<f64>)]) -> String {
    let s = DVec3::new(10.0, 100.0, 5.0);
    let e = s + DVec3::new(30.0, 0.0, 0.0);
    let rows: Vec<(i64, f64, Vec<Cell>)> = angles
        .iter()
        .map(|&(frame, time, theta)| {
            let w = theta.map(|t| {
                let t = t.to_radians();
                e + 30.0 * DVec3::new(t.cos(), t.sin(), 0.0)
            });
            (frame, time, vec![p(s), p(e), w.and_then(p)])
        })
        .collect();
    trc("cm", &["S", "E", "W"], &rows)
}

#[test]
fn two_bone_arm_bends_at_the_elbow() {
    let theta = 60.0_f64;
    let case = Case::new(
        ARM,
        &arm_rows(&[(1, 0.0, Some(0.0)), (2, 0.01, Some(theta))]),
    );
    let (json, stderr) = case.json();
    assert!(stderr.contains("animated 2 frames of 3 joints"), "{stderr}");
    let bend = DMat3::from_rotation_z(theta.to_radians());
    // Rest frames: every joint's X along the arm, Y world up.
    for j in 0..3 {
        let axes = &json["joints"][j]["axes"];
        assert_point(vec3(&axes[0]), DVec3::X, "rest X");
        assert_point(vec3(&axes[1]), DVec3::Y, "rest Y");
    }
    assert_mat(world(&json, 1, 0), DMat3::IDENTITY, "shoulder");
    assert_mat(world(&json, 1, 1), bend, "elbow");
    assert_mat(world(&json, 1, 2), bend, "wrist, rigid with the elbow");
    assert_angles(maya(&json, 1, 0), [0.0; 3], "shoulder rotate");
    assert_angles(maya(&json, 1, 1), [0.0, 0.0, theta], "elbow rotate");
    assert_angles(maya(&json, 1, 2), [0.0; 3], "wrist rotate");
    let e = DVec3::new(40.0, 100.0, 5.0);
    assert_point(
        position(&json, 1, 2),
        e + bend * DVec3::new(30.0, 0.0, 0.0),
        "wrist by forward kinematics",
    );
    let bvh = case.bvh();
    assert_angles(bvh_angles(&bvh[1], 1), [0.0, 0.0, theta], "elbow channels");
    assert_angles(bvh_angles(&bvh[1], 2), [0.0; 3], "wrist channels");
    assert_angles(bvh_angles(&bvh[0], 1), [0.0; 3], "rest channels");
}

#[test]
fn a_gap_in_the_middle_is_interpolated_by_time() {
    // The wrist is missing in frame 3 (time 0.02), between frame 2
    // (time 0.01, 20 degrees) and frame 4 (time 0.04, 80 degrees): a
    // third of the way in time, so 40 degrees.
    let case = Case::new(
        ARM,
        &arm_rows(&[
            (1, 0.0, Some(0.0)),
            (2, 0.01, Some(20.0)),
            (3, 0.02, None),
            (4, 0.04, Some(80.0)),
        ]),
    );
    let (json, _) = case.json();
    let expected = [0.0, 20.0, 40.0, 80.0_f64];
    for (frame, theta) in expected.iter().enumerate() {
        let bend = DMat3::from_rotation_z(theta.to_radians());
        assert_mat(world(&json, frame, 1), bend, "elbow");
        assert_angles(maya(&json, frame, 1), [0.0, 0.0, *theta], "elbow rotate");
    }
    let e = DVec3::new(40.0, 100.0, 5.0);
    assert_point(
        position(&json, 2, 2),
        e + DMat3::from_rotation_z(40f64.to_radians()) * DVec3::new(30.0, 0.0, 0.0),
        "the wrist in the gap",
    );
    let bvh = case.bvh();
    assert_angles(
        bvh_angles(&bvh[2], 1),
        [0.0, 0.0, 40.0],
        "elbow channels in the gap",
    );
}

#[test]
fn a_spine_twists_about_its_own_axis_with_the_default_up() {
    // The chest aims at the neck (first child) and turns Y toward the
    // clavicle (second child), which turns by phi about the spine.
    let skel = "skeleton spine {\n    joint hips = H {\n        joint chest = C {\n            joint neck = N\n            joint clavicle = K\n        }\n    }\n}\n";
    let h = DVec3::new(0.0, 100.0, 0.0);
    let c = h + DVec3::new(0.0, 30.0, 0.0);
    let n = c + DVec3::new(0.0, 20.0, 0.0);
    let phi = 35.0_f64;
    let k = |phi: f64| {
        let r = phi.to_radians();
        c + 15.0 * DVec3::new(r.sin(), 0.0, r.cos())
    };
    let rows = vec![
        (1, 0.0, vec![p(h), p(c), p(n), p(k(0.0))]),
        (2, 0.01, vec![p(h), p(c), p(n), p(k(phi))]),
    ];
    let case = Case::new(skel, &trc("cm", &["H", "C", "N", "K"], &rows));
    let (json, _) = case.json();
    // Rest: X up the spine, Y toward +Z (the clavicle; for the hips, world
    // Z since world up lies on the aim line), Z = X x Y = +X.
    let rest = DMat3::from_cols(DVec3::Y, DVec3::Z, DVec3::X);
    for j in 0..4 {
        let axes = &json["joints"][j]["axes"];
        let r = DMat3::from_cols(vec3(&axes[0]), vec3(&axes[1]), vec3(&axes[2]));
        assert_mat(r, rest, "rest frame");
    }
    let twist = DMat3::from_rotation_y(phi.to_radians());
    assert_mat(world(&json, 1, 0), rest, "hips");
    assert_mat(world(&json, 1, 1), twist * rest, "chest");
    // About the chest's own X axis (the bone): Maya rotateX.
    assert_angles(maya(&json, 1, 1), [phi, 0.0, 0.0], "chest rotate");
    assert_angles(maya(&json, 1, 0), [0.0; 3], "hips rotate");
    // BVH: D = W R^T = Ry(phi), a Y rotation in world axes.
    let bvh = case.bvh();
    assert_angles(bvh_angles(&bvh[1], 1), [0.0, phi, 0.0], "chest channels");
    assert_point(
        position(&json, 1, 3),
        k(phi),
        "clavicle by forward kinematics",
    );
}

#[test]
fn a_spine_twists_about_its_own_axis_with_an_explicit_up() {
    // The chest has one child, so no default up: `orient up = K` turns its
    // Y axis toward the marker K (an expression, not a joint), which turns
    // by phi about the spine. Without it the chest would swing only and
    // keep its parent's twist.
    let skel = "skeleton spine {\n    joint hips = H {\n        joint chest = C {\n            orient up = K\n            joint neck = N\n        }\n    }\n}\n";
    let h = DVec3::new(0.0, 100.0, 0.0);
    let c = h + DVec3::new(0.0, 30.0, 0.0);
    let n = c + DVec3::new(0.0, 20.0, 0.0);
    let phi = 35.0_f64;
    let k = |phi: f64| {
        let r = phi.to_radians();
        c + 15.0 * DVec3::new(r.sin(), 0.0, r.cos())
    };
    let rows = vec![
        (1, 0.0, vec![p(h), p(c), p(n), p(k(0.0))]),
        (2, 0.01, vec![p(h), p(c), p(n), p(k(phi))]),
        (3, 0.02, vec![p(h), p(c), p(n), p(k(-2.0 * phi))]),
    ];
    let case = Case::new(skel, &trc("cm", &["H", "C", "N", "K"], &rows));
    let (json, stderr) = case.json();
    assert!(!stderr.contains("W0410"), "{stderr}");
    // Rest: X up the spine; the chest's Y toward K (+Z); the hips' Y is
    // world Z (world up lies on its aim line); the neck (a leaf) keeps
    // the chest's frame.
    let rest = DMat3::from_cols(DVec3::Y, DVec3::Z, DVec3::X);
    for j in 0..3 {
        let axes = &json["joints"][j]["axes"];
        let r = DMat3::from_cols(vec3(&axes[0]), vec3(&axes[1]), vec3(&axes[2]));
        assert_mat(r, rest, "rest frame");
    }
    let bvh = case.bvh();
    for (frame, angle) in [(1, phi), (2, -2.0 * phi)] {
        let twist = DMat3::from_rotation_y(angle.to_radians());
        assert_mat(world(&json, frame, 0), rest, "hips");
        assert_mat(world(&json, frame, 1), twist * rest, "chest");
        assert_mat(
            world(&json, frame, 2),
            twist * rest,
            "neck, rigid with the chest",
        );
        assert_angles(maya(&json, frame, 1), [angle, 0.0, 0.0], "chest rotate");
        assert_angles(maya(&json, frame, 0), [0.0; 3], "hips rotate");
        assert_angles(maya(&json, frame, 2), [0.0; 3], "neck rotate");
        assert_angles(
            bvh_angles(&bvh[frame], 1),
            [0.0, angle, 0.0],
            "chest channels",
        );
        assert_point(position(&json, frame, 2), n, "neck by forward kinematics");
    }
}

#[test]
fn a_root_turns_around_the_vertical() {
    // The root aims at `nose` (+X) and turns Y toward `crown` (+Y); it
    // turns about Y by 0, 100, 200 and 300 degrees while moving: the
    // rotation keeps growing rather than jumping back by 360.
    let skel = "skeleton turn {\n    joint root = R {\n        joint nose = F\n        joint crown = T\n    }\n}\n";
    let turns = [0.0, 100.0, 200.0, 300.0_f64];
    let rows: Vec<(i64, f64, Vec<Cell>)> = turns
        .iter()
        .enumerate()
        .map(|(i, psi)| {
            let r = DVec3::new(5.0 * i as f64, 100.0, 0.0);
            let a = psi.to_radians();
            (
                i as i64 + 1,
                i as f64 * 0.01,
                vec![
                    p(r),
                    p(r + 30.0 * DVec3::new(a.cos(), 0.0, -a.sin())),
                    p(r + DVec3::new(0.0, 20.0, 0.0)),
                ],
            )
        })
        .collect();
    let case = Case::new(skel, &trc("cm", &["R", "F", "T"], &rows));
    let (json, _) = case.json();
    let bvh = case.bvh();
    for (t, psi) in turns.iter().enumerate() {
        assert_mat(
            world(&json, t, 0),
            DMat3::from_rotation_y(psi.to_radians()),
            "root",
        );
        assert_angles(maya(&json, t, 0), [0.0, *psi, 0.0], "root rotate");
        assert_angles(bvh_angles(&bvh[t], 0), [0.0, *psi, 0.0], "root channels");
        let root = DVec3::new(5.0 * t as f64, 100.0, 0.0);
        assert_point(position(&json, t, 0), root, "root translation");
        assert!((DVec3::new(bvh[t][0], bvh[t][1], bvh[t][2]) - root).length() < 1e-6);
    }
}

#[test]
fn a_straight_leg_falls_back_to_swing_only() {
    // The second child (ankle) lies on the line to the first (knee): no up
    // direction, so swing only, with a warning.
    let skel = "skeleton leg {\n    joint hip = H {\n        joint knee = K\n        joint ankle = A\n    }\n}\n";
    let h = DVec3::new(0.0, 100.0, 0.0);
    let alpha = 25.0_f64;
    let leg = |alpha: f64, length: f64| {
        let a = alpha.to_radians();
        h + length * DVec3::new(0.0, -a.cos(), -a.sin())
    };
    let rows = vec![
        (1, 0.0, vec![p(h), p(leg(0.0, 40.0)), p(leg(0.0, 80.0))]),
        (
            2,
            0.01,
            vec![p(h), p(leg(alpha, 40.0)), p(leg(alpha, 80.0))],
        ),
    ];
    let case = Case::new(skel, &trc("cm", &["H", "K", "A"], &rows));
    let (json, stderr) = case.json();
    assert!(
        stderr.contains("warning[W0410(degenerate_orient)]: joint `hip` orients by swing only"),
        "{stderr}"
    );
    // Rest: X down the leg; the world up lies on that line, so (the root)
    // world Z: Y = +Z, Z = X x Y = -X.
    let rest = DMat3::from_cols(-DVec3::Y, DVec3::Z, -DVec3::X);
    let swing = DMat3::from_rotation_x(alpha.to_radians());
    assert_mat(world(&json, 1, 0), swing * rest, "hip");
    // R^T Rx R turns about R^T X = -Z: Maya rotateZ = -alpha.
    assert_angles(maya(&json, 1, 0), [0.0, 0.0, -alpha], "hip rotate");
    let bvh = case.bvh();
    assert_angles(bvh_angles(&bvh[1], 0), [alpha, 0.0, 0.0], "hip channels");
}

#[test]
fn the_animated_mel_reads_back_to_the_json() {
    let case = Case::new(
        ARM,
        &arm_rows(&[
            (1, 0.0, Some(0.0)),
            (2, 0.01, Some(30.0)),
            (3, 0.02, Some(90.0)),
        ]),
    );
    let (mel, _) = case.build(&["--fps", "30"]);
    let (json, _) = case.json();
    let (joints, animation) =
        mel_reader::read_mel_animation(&mel, &[]).unwrap_or_else(|e| panic!("{e}\n{mel}"));
    assert_eq!(joints.len(), 3);
    assert_eq!(animation.time_unit.as_deref(), Some("ntsc"));
    assert!(animation.angle_guard);
    // Root translation and 3 rotations per joint.
    assert_eq!(animation.curves.len(), 3 + 9);
    let elbow_z = animation
        .curves
        .iter()
        .find(|c| c.joint == "elbow" && c.attribute == "rotateZ")
        .expect("a curve on elbow.rotateZ");
    assert_eq!(elbow_z.kind, "animCurveTA");
    assert_eq!(elbow_z.name, "elbow_rotateZ");
    // Key times: 1 + (time - first) * fps.
    let times: Vec<f64> = elbow_z.keys.iter().map(|k| k.0).collect();
    assert_eq!(times, vec![1.0, 1.3, 1.6]);
    for (t, (_, v)) in elbow_z.keys.iter().enumerate() {
        assert!((v - maya(&json, t, 1)[2]).abs() < 1e-8);
    }
    assert_eq!(animation.playback, Some((1.0, 1.6)));
    // Maya's rule, W = W_parent JO Rot, rebuilds the JSON's world frames.
    let euler = |[x, y, z]: [f64; 3]| {
        DMat3::from_rotation_z(z.to_radians())
            * DMat3::from_rotation_y(y.to_radians())
            * DMat3::from_rotation_x(x.to_radians())
    };
    for t in 0..3 {
        let mut parent = DMat3::IDENTITY;
        for (j, (name, _, _)) in joints.iter().enumerate() {
            let key = |attribute: &str| {
                animation
                    .curves
                    .iter()
                    .find(|c| &c.joint == name && c.attribute == attribute)
                    .map(|c| c.keys[t].1)
                    .expect("a curve")
            };
            let jo = euler(animation.joint_orients[name]);
            let w = parent * jo * euler([key("rotateX"), key("rotateY"), key("rotateZ")]);
            assert_mat_near(w, world(&json, t, j), 1e-8);
            parent = w;
        }
    }
}

fn assert_mat_near(a: DMat3, b: DMat3, tolerance: f64) {
    for c in 0..3 {
        assert!((a.col(c) - b.col(c)).length() < tolerance, "{a:?} != {b:?}");
    }
}

#[test]
fn a_static_orient_build_has_the_joints_of_an_animated_one() {
    let case = Case::new(
        ARM,
        &arm_rows(&[(1, 0.0, Some(10.0)), (2, 0.01, Some(30.0))]),
    );
    let (animated, _) = case.build(&[]);
    let (still, _, code) = skelc(
        case.dir.path(),
        &[
            "build", "s.skel", "--trc", "c.trc", "--frame", "1", "--orient",
        ],
    );
    assert_eq!(code, 0);
    let (joints_a, anim_a) = mel_reader::read_mel_animation(&animated, &[]).expect("reads");
    let (joints_s, anim_s) = mel_reader::read_mel_animation(&still, &[]).expect("reads");
    assert_eq!(joints_a, joints_s);
    assert_eq!(anim_a.joint_orients, anim_s.joint_orients);
    assert!(anim_s.curves.is_empty() && anim_s.time_unit.is_none());
    // And the joints of the static JSON, to the bit.
    let (json, _, _) = skelc(
        case.dir.path(),
        &[
            "build", "s.skel", "--trc", "c.trc", "--frame", "1", "--emit", "json",
        ],
    );
    assert_eq!(
        mel_reader::read_mel(&animated, &[]).expect("reads"),
        mel_reader::read_json(&json)
    );
}

#[test]
fn std_skeletons_animate_their_captures_with_the_invariants() {
    for take in STD {
        let (dir, skel, rest) = (take.folder(), take.skel, take.rest);
        let mut base = take.build();
        base.push("--animate");
        let run = |emit: &str| {
            let mut args = base.to_vec();
            args.extend(["--emit", emit]);
            let (out, err, code) = skelc(&dir, &args);
            assert_eq!(code, 0, "{skel}: {err}");
            out
        };
        let json: Value = serde_json::from_str(&run("json")).expect("JSON");
        let bvh = bvh_motion(&run("bvh"));
        let joints = json["joints"].as_array().expect("joints");
        let frames = json["frames"].as_array().expect("frames");
        assert_eq!(bvh.len(), frames.len());
        let parents: Vec<Option<usize>> = joints
            .iter()
            .map(|j| {
                j["parent"]
                    .as_str()
                    .map(|p| joints.iter().position(|k| k["name"] == p).expect("parent"))
            })
            .collect();
        let rest_number: i64 = rest.parse().expect("number");
        let mut previous: Option<(Vec<[f64; 3]>, &Vec<f64>)> = None;
        for (t, frame) in frames.iter().enumerate() {
            let what = format!("{skel}, frame {}", frame["frame"]);
            let maya_now: Vec<[f64; 3]> = (0..joints.len()).map(|j| maya(&json, t, j)).collect();
            if frame["frame"].as_i64() == Some(rest_number) {
                for (j, r) in maya_now.iter().enumerate() {
                    assert_angles(*r, [0.0; 3], &format!("{what}: rest rotation of joint {j}"));
                    assert_angles(
                        bvh_angles(&bvh[t], j),
                        [0.0; 3],
                        &format!("{what}: rest channels of joint {j}"),
                    );
                }
            }
            for (j, parent) in parents.iter().enumerate() {
                let Some(parent) = *parent else { continue };
                let bone = position(&json, t, j) - position(&json, t, parent);
                let rest_length = vec3(&joints[j]["offset"]).length();
                assert!(
                    (bone.length() - rest_length).abs() < 1e-9,
                    "{what}: bone length of joint {j}"
                );
                // The aimed (first) child lies on its parent's X axis.
                if parents.iter().position(|p| *p == Some(parent)) == Some(j) && rest_length > 0.0 {
                    let x = world(&json, t, parent).x_axis;
                    assert!(
                        bone.normalize().cross(x).length() < 1e-9,
                        "{what}: joint {j} off its parent's X axis"
                    );
                    assert!(bone.dot(x) > 0.0, "{what}: joint {j} behind its parent");
                }
            }
            if let Some((maya_before, bvh_before)) = &previous {
                for j in 0..joints.len() {
                    for i in 0..3 {
                        assert!(
                            (maya_now[j][i] - maya_before[j][i]).abs() <= 90.0,
                            "{what}: Maya channel jumps"
                        );
                    }
                }
                for (a, b) in bvh[t].iter().zip(bvh_before.iter()).skip(3) {
                    assert!((a - b).abs() <= 90.0, "{what}: BVH channel jumps");
                }
            }
            previous = Some((maya_now, &bvh[t]));
        }
    }
}

/// Hostile captures: huge and NaN values, one frame, a rest pose on
/// coincident points, a marker missing everywhere. Clear diagnostics,
/// no panic, no non-finite number in any output.
#[test]
fn hostile_captures_give_diagnostics_and_finite_outputs() {
    type Hostile<'a> = (&'a str, Vec<(i64, f64, Vec<Cell>)>, &'a [&'a str], i32);
    let cases: Vec<Hostile> = vec![
        (
            "huge",
            vec![
                (
                    1,
                    0.0,
                    vec![
                        Some([10.0, 100.0, 5.0]),
                        Some([40.0, 100.0, 5.0]),
                        Some([70.0, 100.0, 5.0]),
                    ],
                ),
                (
                    2,
                    0.01,
                    vec![
                        Some([1e300, -1e300, 1e308]),
                        Some([40.0, 100.0, 5.0]),
                        Some([f64::MAX, 0.0, 1.0]),
                    ],
                ),
                (
                    3,
                    0.02,
                    vec![
                        Some([10.0, 100.0, 5.0]),
                        Some([40.0, 1e-300, 5.0]),
                        Some([70.0, 100.0, 5.0]),
                    ],
                ),
            ],
            &[],
            0,
        ),
        (
            "nan",
            vec![
                (
                    1,
                    0.0,
                    vec![
                        Some([10.0, 100.0, 5.0]),
                        Some([40.0, 100.0, 5.0]),
                        Some([70.0, 100.0, 5.0]),
                    ],
                ),
                (
                    2,
                    0.01,
                    vec![
                        Some([f64::NAN, 1.0, 1.0]),
                        Some([40.0, 100.0, 5.0]),
                        Some([f64::NAN, f64::NAN, f64::NAN]),
                    ],
                ),
            ],
            &[],
            0,
        ),
        (
            "one frame",
            vec![(
                1,
                0.0,
                vec![
                    Some([10.0, 100.0, 5.0]),
                    Some([40.0, 100.0, 5.0]),
                    Some([70.0, 100.0, 5.0]),
                ],
            )],
            &[],
            0,
        ),
        (
            "coincident rest",
            vec![(
                1,
                0.0,
                vec![
                    Some([10.0, 100.0, 5.0]),
                    Some([10.0, 100.0, 5.0]),
                    Some([70.0, 100.0, 5.0]),
                ],
            )],
            &[],
            1,
        ),
        (
            "missing everywhere",
            vec![
                (
                    1,
                    0.0,
                    vec![
                        Some([10.0, 100.0, 5.0]),
                        Some([40.0, 100.0, 5.0]),
                        Some([70.0, 100.0, 5.0]),
                    ],
                ),
                (
                    2,
                    0.01,
                    vec![Some([10.0, 100.0, 5.0]), Some([40.0, 100.0, 5.0]), None],
                ),
            ],
            &["--frame", "1", "--animate", "2..2"],
            1,
        ),
        (
            "range outside",
            vec![(
                1,
                0.0,
                vec![
                    Some([10.0, 100.0, 5.0]),
                    Some([40.0, 100.0, 5.0]),
                    Some([70.0, 100.0, 5.0]),
                ],
            )],
            &["--animate", "0..1"],
            1,
        ),
    ];
    for (what, rows, extra, expected) in cases {
        let case = Case::new(ARM, &trc("cm", &["S", "E", "W"], &rows));
        for emit in ["mel", "json", "bvh"] {
            let mut args = vec!["build", "s.skel", "--trc", "c.trc"];
            if extra.is_empty() {
                args.push("--animate");
            }
            args.extend(extra);
            args.extend(["--emit", emit]);
            let (out, err, code) = skelc(case.dir.path(), &args);
            assert_eq!(code, expected, "{what} {emit}: {err}");
            assert!(
                !err.contains("panicked") && !err.contains("bug"),
                "{what}: {err}"
            );
            let bad = out
                .split(|c: char| c.is_whitespace() || ",[]:;".contains(c))
                .any(|t| {
                    [
                        "nan",
                        "-nan",
                        "inf",
                        "-inf",
                        "infinity",
                        "-infinity",
                        "null",
                    ]
                    .contains(&t.to_lowercase().as_str())
                });
            assert!(
                !bad || out.contains("\"parent\":null") && !out.contains("null,\"position\":[0"),
                "{what} {emit}: {out}"
            );
            assert!(!out.to_lowercase().contains("nan"), "{what} {emit}: {out}");
            if expected == 1 {
                assert!(err.contains("error[E04"), "{what}: {err}");
                assert!(out.is_empty());
            }
        }
    }
}

/// A BVH as read back: per joint its parent and offset, and per frame
/// every joint's world position by the BVH's own rule (root position
/// channels; each joint's rotation `Rz · Rx · Ry` from its ZXY channels,
/// composed down the hierarchy; positions = parent + parent rotation ·
/// offset).
fn bvh_positions(text: &str) -> Vec<Vec<DVec3>> {
    let (hierarchy, _) = text.split_once("MOTION\n").expect("MOTION");
    let mut parents: Vec<Option<usize>> = Vec::new();
    let mut offsets: Vec<DVec3> = Vec::new();
    let mut channels: Vec<usize> = Vec::new();
    // The open blocks: Some(joint) or None for an End Site.
    let mut stack: Vec<Option<usize>> = Vec::new();
    let mut pending_end = false;
    let mut current: Option<usize> = None;
    for line in hierarchy.lines().map(str::trim) {
        let words: Vec<&str> = line.split_whitespace().collect();
        match words.as_slice() {
            ["HIERARCHY"] => {}
            ["ROOT" | "JOINT", _name] => {
                parents.push(stack.iter().rev().flatten().next().copied());
                offsets.push(DVec3::ZERO);
                channels.push(0);
                current = Some(parents.len() - 1);
            }
            ["End", "Site"] => pending_end = true,
            ["{"] => {
                if pending_end {
                    stack.push(None);
                    pending_end = false;
                } else {
                    stack.push(current);
                }
            }
            ["}"] => {
                stack.pop();
            }
            ["OFFSET", x, y, z] => {
                if let Some(Some(j)) = stack.last() {
                    offsets[*j] =
                        DVec3::new(x.parse().unwrap(), y.parse().unwrap(), z.parse().unwrap());
                }
            }
            ["CHANNELS", n, ..] => {
                let j = stack.last().copied().flatten().expect("a joint's channels");
                channels[j] = n.parse().unwrap();
            }
            other => panic!("not BVH: {other:?}"),
        }
    }
    assert!(stack.is_empty(), "unbalanced braces");
    let rz_rx_ry = |z: f64, x: f64, y: f64| {
        DMat3::from_rotation_z(z.to_radians())
            * DMat3::from_rotation_x(x.to_radians())
            * DMat3::from_rotation_y(y.to_radians())
    };
    bvh_motion(text)
        .iter()
        .map(|values| {
            let mut at = 0;
            let mut world = vec![DMat3::IDENTITY; parents.len()];
            let mut position = vec![DVec3::ZERO; parents.len()];
            for j in 0..parents.len() {
                let mut base = DVec3::ZERO;
                if channels[j] == 6 {
                    base = DVec3::new(values[at], values[at + 1], values[at + 2]);
                    at += 3;
                }
                let local = rz_rx_ry(values[at], values[at + 1], values[at + 2]);
                at += 3;
                match parents[j] {
                    Some(p) => {
                        position[j] = position[p] + world[p] * offsets[j];
                        world[j] = world[p] * local;
                    }
                    None => {
                        position[j] = base + offsets[j];
                        world[j] = local;
                    }
                }
            }
            assert_eq!(at, values.len(), "channels per frame");
            position
        })
        .collect()
}

/// The BVH rebuilds the JSON's positions (1e-4 scene units) in every
/// frame of every std example and of a hand case.
#[test]
fn the_bvh_rebuilds_the_json_positions() {
    let mut checked = 0;
    let mut check = |dir: &Path, args: &[&str]| {
        let run = |emit: &str| {
            let mut all = args.to_vec();
            all.extend(["--emit", emit]);
            let (out, err, code) = skelc(dir, &all);
            assert_eq!(code, 0, "{err}");
            out
        };
        let json: Value = serde_json::from_str(&run("json")).expect("JSON");
        let bvh = bvh_positions(&run("bvh"));
        let frames = json["frames"].as_array().expect("frames");
        assert_eq!(bvh.len(), frames.len());
        for (t, positions) in bvh.iter().enumerate() {
            for (j, p) in positions.iter().enumerate() {
                let expected = position(&json, t, j);
                assert!(
                    (*p - expected).length() < 1e-4,
                    "{args:?}: frame {t}, joint {j}: {p} != {expected}"
                );
            }
        }
        checked += 1;
    };
    for take in STD {
        // Every frame, and the same Z up in metres.
        let mut every = take.build();
        every.push("--animate");
        check(&take.folder(), &every);
        every.extend(["--maya-up", "z", "--scene-unit", "m"]);
        check(&take.folder(), &every);
    }
    let case = Case::new(
        ARM,
        &arm_rows(&[
            (1, 0.0, Some(5.0)),
            (2, 0.01, Some(50.0)),
            (3, 0.02, None),
            (4, 0.03, Some(170.0)),
        ]),
    );
    check(
        case.dir.path(),
        &["build", "s.skel", "--trc", "c.trc", "--animate"],
    );
    assert_eq!(checked, 2 * STD.len() + 1);
}

#[test]
fn the_rest_pose_comes_from_a_separate_static_trial() {
    // Two real Pose2Sim captures of the same keypoint protocol: the T-pose
    // for scaling (21 keypoints) and a balancing trial (64 markers, those
    // 21 among them).
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/trc");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/std-pose2sim");
    let standing = data.join("p2s_Standing_for_Scaling.trc");
    let balancing = data.join("p2s_BalancingTrial_0-100_filt_butterworth_LSTM.trc");
    let (standing, balancing) = (standing.to_str().unwrap(), balancing.to_str().unwrap());
    let run = |args: &[&str]| {
        let (out, err, code) = skelc(&dir, args);
        assert!(code == 0, "{args:?}: {err}");
        serde_json::from_str::<Value>(&out).unwrap()
    };
    let animated = run(&[
        "build",
        "human_pose2sim.skel",
        "--trc",
        balancing,
        "--rest-trc",
        standing,
        "--frame",
        "2",
        "--animate",
        "10..19",
        "--emit",
        "json",
    ]);
    assert_eq!(animated["rest"]["frame"], 2);
    assert_eq!(animated["rest"]["trc"], standing);
    // The rest pose is the static trial's frame 2...
    let rest = run(&[
        "build",
        "human_pose2sim.skel",
        "--trc",
        standing,
        "--frame",
        "2",
        "--emit",
        "json",
    ]);
    let joints = rest["joints"].as_array().unwrap();
    assert_eq!(animated["joints"].as_array().unwrap().len(), joints.len());
    // (The static JSON has 6 decimals.)
    for (j, joint) in joints.iter().enumerate() {
        let d = vec3(&animated["joints"][j]["position"]) - vec3(&joint["position"]);
        assert!(
            d.length() < 1e-5,
            "rest position of joint {j} from the static trial"
        );
    }
    // ...and the frames are the movement trial's: the root follows its
    // rule there, frame by frame.
    let frames = animated["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 10);
    for (i, frame) in frames.iter().enumerate() {
        let number = 10 + i as i64;
        assert_eq!(frame["frame"], number);
        let posed = run(&[
            "build",
            "human_pose2sim.skel",
            "--trc",
            balancing,
            "--frame",
            &number.to_string(),
            "--emit",
            "json",
        ]);
        let root = vec3(&posed["joints"][0]["position"]);
        assert!(
            (vec3(&frame["positions"][0]) - root).length() < 1e-5,
            "root in frame {number}"
        );
    }
    // The bone lengths are the static trial's in every frame.
    let length = |p: DVec3, q: DVec3| (p - q).length();
    for frame in frames {
        for (j, joint) in joints.iter().enumerate() {
            let Some(parent) = joint["parent"].as_str() else {
                continue;
            };
            let p = joints.iter().position(|k| k["name"] == parent).unwrap();
            let rest_length = length(
                vec3(&animated["joints"][j]["position"]),
                vec3(&animated["joints"][p]["position"]),
            );
            let moving = length(vec3(&frame["positions"][j]), vec3(&frame["positions"][p]));
            assert!((rest_length - moving).abs() < 1e-5, "bone of joint {j}");
        }
    }
}

#[test]
fn the_rest_trial_may_be_a_c3d_file() {
    // The static trial of the test above, as a float C3D in metres: the
    // same rest pose (to float32 precision) as from its TRC.
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/trc");
    let standing = data.join("p2s_Standing_for_Scaling.trc");
    let balancing = data.join("p2s_BalancingTrial_0-100_filt_butterworth_LSTM.trc");
    let text = std::fs::read_to_string(&standing).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let labels: Vec<&str> = lines[3]
        .split('\t')
        .skip(2)
        .filter(|l| !l.trim().is_empty())
        .collect();
    let frames: Vec<Vec<Option<[f32; 3]>>> = lines[5..]
        .iter()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let cells: Vec<f32> = l.split('\t').skip(2).map(|c| c.parse().unwrap()).collect();
            cells.chunks(3).map(|c| Some([c[0], c[1], c[2]])).collect()
        })
        .collect();
    assert_eq!(frames.len(), 25);
    let mut c3d = c3d_support::C3d::new(&labels, frames);
    c3d.units = Some("m".into());
    c3d.rate = 60.0;
    c3d.label_width = 16;
    let dir = tempfile::tempdir().unwrap();
    let static_c3d = dir.path().join("standing.c3d");
    std::fs::write(&static_c3d, c3d.bytes()).unwrap();
    let skeleton =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/std-pose2sim/human_pose2sim.skel");
    let run = |flag: &str, rest: &Path| {
        let (out, err, code) = skelc(
            dir.path(),
            &[
                "build",
                skeleton.to_str().unwrap(),
                "--trc",
                balancing.to_str().unwrap(),
                flag,
                rest.to_str().unwrap(),
                "--frame",
                "2",
                "--animate",
                "10..12",
                "--emit",
                "json",
            ],
        );
        assert!(code == 0, "{flag} {rest:?}: {err}");
        serde_json::from_str::<Value>(&out).unwrap()
    };
    let from_trc = run("--rest-trc", &standing);
    let from_c3d = run("--rest-capture", &static_c3d);
    assert_eq!(from_c3d["rest"]["trc"], static_c3d.to_str().unwrap());
    let (a, b) = (
        from_trc["joints"].as_array().unwrap(),
        from_c3d["joints"].as_array().unwrap(),
    );
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        let d = vec3(&x["position"]) - vec3(&y["position"]);
        // Centimetres; float32 metres hold about 0.1 micrometre.
        assert!(d.length() < 1e-3, "{} {d:?}", x["name"]);
    }
}

#[test]
fn the_bvh_counts_its_frames_whatever_the_capture_declares() {
    // BVH says `Frames: N` before the frames: skelc writes the capture's
    // declared count there and corrects it when the take held another,
    // shorter or longer in digits.
    let angles: Vec<(i64, f64, Option<f64>)> = (1..=12)
        .map(|i| (i, (i - 1) as f64 * 0.01, Some(5.0 * i as f64)))
        .collect();
    let capture = arm_rows(&angles);
    let declaring = |count: &str| {
        let mut lines: Vec<String> = capture.lines().map(str::to_string).collect();
        let mut cells: Vec<&str> = lines[2].split('\t').collect();
        cells[2] = count;
        lines[2] = cells.join("\t");
        lines.join("\n") + "\n"
    };
    assert_eq!(
        declaring("12"),
        capture,
        "the capture declares its 12 frames"
    );
    let right = Case::new(ARM, &capture).build(&["--emit", "bvh"]).0;
    assert!(
        right.contains("MOTION\nFrames: 12\nFrame Time: 0.01\n"),
        "{right}"
    );
    assert_eq!(bvh_motion(&right).len(), 12);
    for count in ["9", "11", "13", "0", "1000", "123456789"] {
        let case = Case::new(ARM, &declaring(count));
        let (out, _) = case.build(&["--emit", "bvh"]);
        assert_eq!(out, right, "declared {count}");
        case.build(&["--emit", "bvh", "-o", "arm.bvh"]);
        let written = std::fs::read_to_string(case.dir.path().join("arm.bvh")).expect("bvh");
        assert_eq!(written, right, "declared {count}, written to a file");
    }
    // A range's count is its own.
    let (part, _) = Case::new(ARM, &capture).build_frames(Some("3..7"), &["--emit", "bvh"]);
    assert!(part.contains("Frames: 5\n"), "{part}");
    assert_eq!(bvh_motion(&part).len(), 5);
}

/// A sink that keeps each frame's number and refuses `refuse`.
struct Recorder {
    seen: Vec<i64>,
    refuse: Option<i64>,
}

impl skelc::emit::animation::MotionSink for Recorder {
    fn angles(&self) -> skelc::emit::animation::Angles {
        skelc::emit::animation::Angles {
            maya: true,
            bvh: true,
        }
    }

    fn frame(&mut self, frame: &skelc::emit::animation::FrameOut) -> Result<(), String> {
        if Some(frame.number) == self.refuse {
            return Err(format!("frame {} refused", frame.number));
        }
        self.seen.push(frame.number);
        Ok(())
    }

    fn finish(&mut self) -> Result<(), String> {
        Ok(())
    }
}

/// The motion pass in-process, on one worker and on several: every frame
/// reaches the sink once, in order, a gap's frames included; and when the
/// sink refuses a frame, the pass stops with the sink's own reason, the
/// sink having seen every frame before it and none after.
#[test]
fn the_pass_hands_every_frame_on_in_order_and_stops_at_the_sinks_refusal() {
    use skelc::capture::TrcReader;
    use skelc::cli::animate::{motion, rest_frames, Range};
    let mut fixture = eval_support::Fixture::new();
    let skeleton = fixture.skeleton(
        skelc::syntax::ast::Axis::Y,
        vec![
            ("shoulder", None, fixture.m("S")),
            ("elbow", Some(0), fixture.m("E")),
            ("wrist", Some(1), fixture.m("W")),
        ],
    );
    let frames = 5_000i64;
    // The elbow bends slowly; the wrist is a gap in frames 1000 to 1099.
    let angles: Vec<(i64, f64, Option<f64>)> = (1..=frames)
        .map(|n| {
            let theta = (n as f64 * 0.01).sin() * 60.0;
            (
                n,
                (n - 1) as f64 / 100.0,
                (!(1000..1100).contains(&n)).then_some(theta),
            )
        })
        .collect();
    let text = arm_rows(&angles);
    let options = skelc::eval::Options::default();
    let (posed, found) = fixture.run(&skeleton, "arm.trc", &text, &options);
    let posed = posed.unwrap_or_else(|| panic!("the arm is posed: {found:?}"));
    for (refuse, threads) in [
        (None, false),
        (None, true),
        (Some(3000), false),
        (Some(3000), true),
    ] {
        let mut sources = skelc::source::SourceMap::new();
        let (reader, _) = TrcReader::open("arm.trc", text.as_bytes(), &mut sources)
            .unwrap_or_else(|d| panic!("the capture opens: {d:?}"));
        let (rig, rest, _) = rest_frames(&skeleton, &posed, reader.header());
        let rest = rest.unwrap_or_else(|d| panic!("rest frames: {d:?}"));
        let mut sink = Recorder {
            seen: Vec::new(),
            refuse,
        };
        let animated = motion(
            &skeleton,
            &rig,
            &rest,
            &posed,
            reader,
            &mut sources,
            Range::All,
            false,
            threads,
            &mut sink,
        );
        let what = format!("refusing {refuse:?}, threads {threads}");
        match refuse {
            None => {
                assert_eq!(animated.failure, None, "{what}");
                assert_eq!(
                    animated.summary.map(|s| s.frames),
                    Some(frames as u64),
                    "{what}"
                );
                assert_eq!(sink.seen, (1..=frames).collect::<Vec<_>>(), "{what}");
            }
            Some(refused) => {
                assert_eq!(
                    animated.failure,
                    Some(format!("frame {refused} refused")),
                    "{what}"
                );
                assert!(animated.summary.is_none(), "{what}");
                assert_eq!(sink.seen, (1..refused).collect::<Vec<_>>(), "{what}");
            }
        }
    }
}
