//! `--emit gltf` and `--emit glb` judged from outside:
//!
//! - read back with the `gltf` crate (an independent reader: GLB
//!   container, data URI, accessors), every joint's world position
//!   rebuilt from the nodes and the animation's keys matches the JSON
//!   `positions` of the same build (in metres, Y up) within 1e-5 m, in
//!   every key of every std example, static and animated, Y and Z up;
//! - the Khronos glTF Validator (npm `gltf-validator`, through
//!   `tests/gltf/validate.mjs`) reports no error and no warning on every
//!   std skeleton's static and animated output, in both forms. Where the
//!   validator is not installed (`.ci/run` installs it into
//!   `~/.cache/skelc-ci/gltf-validator`) the test says it skipped, unless
//!   `SKELC_REQUIRE_GLTF_VALIDATOR=1`;
//! - where Blender is on PATH, its glTF importer places every bone's head
//!   at the JSON position (1e-4 m), the way `tests/blender_bvh.rs` checks
//!   the BVH.

mod blender_support;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use base64::Engine as _;
use blender_support::{blender_heads, blender_or_skip, skelc, skelc_bytes, vec3, STD};
use glam::{DMat4, DQuat, DVec3};
use serde_json::Value;

const TOLERANCE: f64 = 1e-5;

/// An asset read back: the document and its one buffer's bytes.
struct Asset {
    document: gltf::Document,
    buffer: Vec<u8>,
}

fn read(bytes: &[u8]) -> Asset {
    let gltf::Gltf { document, blob } = gltf::Gltf::from_slice(bytes).expect("a valid glTF");
    let buffers: Vec<gltf::Buffer> = document.buffers().collect();
    assert_eq!(buffers.len(), 1, "one buffer");
    let buffer = match buffers[0].source() {
        gltf::buffer::Source::Bin => blob.expect("a GLB's BIN chunk"),
        gltf::buffer::Source::Uri(uri) => {
            let data = uri
                .strip_prefix("data:application/octet-stream;base64,")
                .expect("an embedded buffer");
            base64::engine::general_purpose::STANDARD
                .decode(data)
                .expect("base64")
        }
    };
    assert_eq!(buffer.len(), buffers[0].length(), "the buffer's byteLength");
    Asset { document, buffer }
}

/// The scene's space: metres per scene unit, Z up or not.
#[derive(Clone, Copy)]
struct Scene {
    metres: f64,
    z_up: bool,
}

impl Scene {
    fn of(args: &[&str]) -> Scene {
        let after = |flag: &str| args.iter().position(|a| *a == flag).map(|i| args[i + 1]);
        Scene {
            metres: match after("--scene-unit") {
                Some("mm") => 0.001,
                Some("m") => 1.0,
                _ => 0.01,
            },
            z_up: after("--maya-up") == Some("z"),
        }
    }

    /// A scene position in glTF's metres, Y up.
    fn gltf(self, p: DVec3) -> DVec3 {
        let p = p * self.metres;
        if self.z_up {
            DVec3::new(p.x, p.z, -p.y)
        } else {
            p
        }
    }
}

/// The world positions of every joint (by node) for key `key` of the
/// animation, or the rest pose for `None`.
fn world_positions(asset: &Asset, key: Option<usize>) -> Vec<(String, DVec3)> {
    let nodes: Vec<gltf::Node> = asset.document.nodes().collect();
    let mut local: Vec<(DVec3, DQuat)> = nodes
        .iter()
        .map(|n| {
            let (t, r, s) = n.transform().decomposed();
            assert_eq!(s, [1.0, 1.0, 1.0], "no scale");
            (
                DVec3::from(t.map(f64::from)),
                DQuat::from_array(r.map(f64::from)),
            )
        })
        .collect();
    if let Some(key) = key {
        let animation = asset.document.animations().next().expect("an animation");
        for channel in animation.channels() {
            let reader = channel.reader(|_| Some(&asset.buffer));
            let node = channel.target().node().index();
            match reader.read_outputs().expect("outputs") {
                gltf::animation::util::ReadOutputs::Rotations(r) => {
                    let q = r.into_f32().nth(key).expect("a key");
                    local[node].1 = DQuat::from_array(q.map(f64::from));
                }
                gltf::animation::util::ReadOutputs::Translations(mut t) => {
                    local[node].0 = DVec3::from(t.nth(key).expect("a key").map(f64::from));
                }
                _ => panic!("only rotations and translations"),
            }
        }
    }
    let mut world = vec![DMat4::IDENTITY; nodes.len()];
    let scene = asset.document.default_scene().expect("a scene");
    let mut stack: Vec<(gltf::Node, DMat4)> = scene.nodes().map(|n| (n, DMat4::IDENTITY)).collect();
    while let Some((node, parent)) = stack.pop() {
        let (t, r) = local[node.index()];
        let m = parent * DMat4::from_rotation_translation(r, t);
        world[node.index()] = m;
        stack.extend(node.children().map(|c| (c, m)));
    }
    nodes
        .iter()
        .map(|n| {
            (
                n.name().expect("a name").to_string(),
                world[n.index()].w_axis.truncate(),
            )
        })
        .collect()
}

/// Builds `args` with `--emit FORM` into `dir`'s temporary file (or stdout)
/// and reads it back.
fn build(dir: &Path, args: &[&str], emit: &str, output: Option<&Path>) -> Vec<u8> {
    let mut all = args.to_vec();
    all.extend(["--emit", emit]);
    match output {
        Some(path) => {
            let path = path.to_str().expect("UTF-8 path");
            all.extend(["-o", path]);
            skelc(dir, &all);
            std::fs::read(path).expect("the output")
        }
        None => skelc_bytes(dir, &all),
    }
}

/// Every check of one asset against the JSON of the same build; the
/// largest position difference.
fn check_against_json(asset: &Asset, json: &Value, scene: Scene, what: &str) -> f64 {
    let joints = json["joints"].as_array().expect("joints");
    let names: Vec<&str> = joints
        .iter()
        .map(|j| j["name"].as_str().expect("name"))
        .collect();
    let nodes: Vec<String> = asset
        .document
        .nodes()
        .map(|n| n.name().expect("a name").to_string())
        .collect();
    assert_eq!(nodes, names, "{what}: one node per joint, in order");

    // The skin: every joint, its inverse bind matrix undoing the rest
    // world matrix.
    let skin = asset.document.skins().next().expect("a skin");
    let skin_joints: Vec<usize> = skin.joints().map(|n| n.index()).collect();
    assert_eq!(skin_joints, (0..names.len()).collect::<Vec<_>>(), "{what}");
    let matrices: Vec<[[f32; 4]; 4]> = skin
        .reader(|_| Some(&asset.buffer))
        .read_inverse_bind_matrices()
        .expect("inverseBindMatrices")
        .collect();
    let rest = world_positions(asset, None);
    let rest_world = rest_world_matrices(asset);
    for (j, m) in matrices.iter().enumerate() {
        let ibm = DMat4::from_cols_array_2d(&m.map(|c| c.map(f64::from)));
        let product = ibm * rest_world[j];
        assert!(
            product.abs_diff_eq(DMat4::IDENTITY, 1e-5),
            "{what}: joint {}: inverse bind matrix * rest world = {product}",
            names[j]
        );
    }

    let mut worst = 0.0_f64;
    let mut compare = |got: &[(String, DVec3)], expected: &dyn Fn(usize) -> DVec3, frame: &str| {
        for (j, (name, p)) in got.iter().enumerate() {
            let e = scene.gltf(expected(j));
            let d = (*p - e).length();
            assert!(
                d < TOLERANCE,
                "{what}, {frame}, joint `{name}`: glTF {p} != JSON {e} ({d} m)"
            );
            worst = worst.max(d);
        }
    };
    let Some(frames) = json["frames"].as_array() else {
        // A static build: the rest pose is the JSON's pose.
        compare(&rest, &|j| vec3(&joints[j]["position"]), "the rest pose");
        assert_eq!(
            asset.document.animations().count(),
            0,
            "{what}: no animation"
        );
        return worst;
    };
    compare(&rest, &|j| vec3(&joints[j]["position"]), "the rest pose");
    let animation = asset.document.animations().next().expect("an animation");
    let channels: Vec<_> = animation.channels().collect();
    assert_eq!(
        channels.len(),
        names.len() + 1,
        "{what}: a rotation per joint and the root's translation"
    );
    let first = frames[0]["time"].as_f64().expect("time");
    for channel in &channels {
        assert_eq!(
            channel.sampler().interpolation(),
            gltf::animation::Interpolation::Linear
        );
        let reader = channel.reader(|_| Some(&asset.buffer));
        let times: Vec<f32> = reader.read_inputs().expect("inputs").collect();
        assert_eq!(times.len(), frames.len(), "{what}: a key per frame");
        for (t, frame) in times.iter().zip(frames) {
            let expected = (frame["time"].as_f64().expect("time") - first) as f32;
            assert_eq!(*t, expected, "{what}: key time of frame {}", frame["frame"]);
        }
        if let Some(gltf::animation::util::ReadOutputs::Rotations(r)) = reader.read_outputs() {
            let qs: Vec<[f32; 4]> = r.into_f32().collect();
            for pair in qs.windows(2) {
                let q = |v: [f32; 4]| DQuat::from_array(v.map(f64::from));
                assert!((q(pair[1]).length() - 1.0).abs() < 1e-6, "{what}: unit");
                assert!(q(pair[0]).dot(q(pair[1])) >= 0.0, "{what}: one hemisphere");
            }
        }
    }
    for (k, frame) in frames.iter().enumerate() {
        let got = world_positions(asset, Some(k));
        let label = format!("frame {}", frame["frame"]);
        compare(&got, &|j| vec3(&frame["positions"][j]), &label);
    }
    worst
}

/// The rest world matrix of every node (scene root first, parents before
/// children, as skelc writes them).
fn rest_world_matrices(asset: &Asset) -> Vec<DMat4> {
    let nodes: Vec<gltf::Node> = asset.document.nodes().collect();
    let mut world = vec![DMat4::IDENTITY; nodes.len()];
    let scene = asset.document.default_scene().expect("a scene");
    let mut stack: Vec<(gltf::Node, DMat4)> = scene.nodes().map(|n| (n, DMat4::IDENTITY)).collect();
    while let Some((node, parent)) = stack.pop() {
        let m = parent
            * DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        world[node.index()] = m;
        stack.extend(node.children().map(|c| (c, m)));
    }
    world
}

/// The builds every test checks: per std example, static and animated;
/// one in metres and Z up, one in millimetres.
fn builds() -> Vec<(PathBuf, Vec<&'static str>)> {
    let mut out = Vec::new();
    for take in STD {
        out.push((take.folder(), take.build()));
        out.push((take.folder(), take.animated()));
    }
    let take = &STD[1];
    let mut z_up = take.animated();
    z_up.extend(["--maya-up", "z", "--scene-unit", "m"]);
    out.push((take.folder(), z_up));
    let mut mm = take.animated();
    mm.extend(["--scene-unit", "mm"]);
    out.push((take.folder(), mm));
    out
}

#[test]
fn read_back_joint_positions_match_the_json_positions() {
    let temp = tempfile::tempdir().expect("temp dir");
    let mut worst = 0.0_f64;
    let mut assets = 0;
    for (dir, args) in builds() {
        let json: Value = serde_json::from_slice(&build(&dir, &args, "json", None)).expect("JSON");
        let scene = Scene::of(&args);
        // The text form on stdout, the binary form to a file, and
        // `--emit gltf -o x.glb`, which the extension makes binary.
        let text = build(&dir, &args, "gltf", None);
        assert!(text.starts_with(b"{"), "{args:?}: JSON on stdout");
        let glb_path = temp.path().join("take.glb");
        let binary = build(&dir, &args, "glb", Some(&glb_path));
        assert_eq!(&binary[..4], b"glTF", "{args:?}: a GLB");
        let by_extension = build(&dir, &args, "gltf", Some(&glb_path));
        assert_eq!(by_extension, binary, "{args:?}: `-o x.glb` writes the GLB");
        for (form, bytes) in [("gltf", &text), ("glb", &binary)] {
            let what = format!("{args:?} --emit {form}");
            worst = worst.max(check_against_json(&read(bytes), &json, scene, &what));
            assets += 1;
        }
    }
    eprintln!("gltf: {assets} assets read back, largest |glTF - JSON| {worst:.3e} m");
}

/// The validator's folder (npm's prefix), when it is installed.
fn validator() -> Option<PathBuf> {
    let cache = std::env::var_os("SKELC_CI_CACHE")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| Path::new(&h).join(".cache/skelc-ci")))?;
    let dir = cache.join("gltf-validator");
    dir.join("node_modules/gltf-validator/package.json")
        .is_file()
        .then_some(dir)
}

#[test]
fn the_khronos_validator_finds_no_error_and_no_warning() {
    let Some(validator) = validator() else {
        if std::env::var("SKELC_REQUIRE_GLTF_VALIDATOR").as_deref() == Ok("1") {
            panic!("SKELC_REQUIRE_GLTF_VALIDATOR=1 but the glTF Validator is not installed");
        }
        eprintln!(
            "skipped: the Khronos glTF Validator is not installed (run .ci/run to install it)"
        );
        return;
    };
    let temp = tempfile::tempdir().expect("temp dir");
    let mut files = Vec::new();
    for (n, (dir, args)) in builds().into_iter().enumerate() {
        for (emit, ext) in [("gltf", "gltf"), ("glb", "glb")] {
            let path = temp.path().join(format!("{n}-{}.{ext}", args[1]));
            build(&dir, &args, emit, Some(&path));
            files.push((path, format!("{args:?} --emit {emit}")));
        }
    }
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltf/validate.mjs");
    let out = Command::new("node")
        .arg(&script)
        .arg(&validator)
        .args(files.iter().map(|(p, _)| p))
        .output()
        .expect("node runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "the validator failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let reports: BTreeMap<String, Value> = stdout
        .lines()
        .filter_map(|l| l.strip_prefix("SKELC_GLTF "))
        .map(|j| {
            let v: Value = serde_json::from_str(j).expect("the script's JSON");
            (v["file"].as_str().expect("file").to_string(), v)
        })
        .collect();
    for (path, what) in &files {
        let report = &reports[path.to_str().expect("UTF-8")];
        assert_eq!(report["errors"], 0, "{what}: {}", report["issues"]);
        assert_eq!(report["warnings"], 0, "{what}: {}", report["issues"]);
    }
    eprintln!(
        "gltf-validator: {} files, no error and no warning",
        files.len()
    );
}

#[test]
fn blender_imports_the_gltf_at_the_json_positions() {
    let Some(blender) = blender_or_skip("the glTF is not checked by Blender's importer") else {
        return;
    };
    let temp = tempfile::tempdir().expect("temp dir");
    let mut worst = 0.0_f64;
    let animated: Vec<_> = builds()
        .into_iter()
        .filter(|(_, args)| args.contains(&"--animate"))
        .collect();
    for (n, (dir, args)) in animated.iter().enumerate() {
        let json: Value = serde_json::from_slice(&build(dir, args, "json", None)).expect("JSON");
        let path = temp.path().join(format!("{n}.glb"));
        build(dir, args, "glb", Some(&path));
        let scene = Scene::of(args);
        let frames = json["frames"].as_array().expect("frames");
        let first = frames[0]["time"].as_f64().expect("time");
        let times: Vec<String> = frames
            .iter()
            .map(|f| format!("{}", f["time"].as_f64().expect("time") - first))
            .collect();
        let heads = blender_heads(&blender, "import_gltf.py", &path, &times.join(","));
        for (frame, (_, bones)) in frames.iter().zip(&heads) {
            for (j, joint) in json["joints"]
                .as_array()
                .expect("joints")
                .iter()
                .enumerate()
            {
                let name = joint["name"].as_str().expect("name");
                let got = bones
                    .get(name)
                    .unwrap_or_else(|| panic!("{args:?}: no bone `{name}`"));
                let expected = scene.gltf(vec3(&frame["positions"][j]));
                let d = (*got - expected).length();
                assert!(
                    d < 1e-4,
                    "{args:?}: frame {}, joint `{name}`: Blender {got} != skelc {expected} ({d} m)",
                    frame["frame"]
                );
                worst = worst.max(d);
            }
        }
    }
    eprintln!(
        "blender: {} glTF takes imported, largest |head - position| {worst:.3e} m",
        animated.len()
    );
}
