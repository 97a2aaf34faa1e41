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

/// A std example's take: its folder, skeleton and capture, the rest
/// frame its README builds from, and a short range of it to animate.
pub struct Take {
    pub dir: &'static str,
    pub skel: &'static str,
    pub capture: &'static str,
    pub rest: &'static str,
    pub range: &'static str,
}

impl Take {
    /// The example's folder.
    pub fn folder(&self) -> PathBuf {
        examples().join(self.dir)
    }

    /// `build SKEL --trc CAPTURE --frame REST`.
    pub fn build(&self) -> Vec<&'static str> {
        vec![
            "build",
            self.skel,
            "--trc",
            self.capture,
            "--frame",
            self.rest,
        ]
    }

    /// The same, `--animate RANGE`.
    pub fn animated(&self) -> Vec<&'static str> {
        let mut args = self.build();
        args.extend(["--animate", self.range]);
        args
    }
}

/// Every std example.
pub const STD: &[Take] = &[
    Take {
        dir: "std-gait2354",
        skel: "human_gait2354.skel",
        capture: "osm_Gait2354_subject01_walk1.trc",
        rest: "41",
        range: "41..71",
    },
    Take {
        dir: "std-human",
        skel: "human.skel",
        capture: "nimble_WeirdFormatTests_markers.trc",
        rest: "60",
        range: "100..130",
    },
    Take {
        dir: "std-human",
        skel: "one_arm.skel",
        capture: "nimble_WeirdFormatTests_markers.trc",
        rest: "60",
        range: "100..130",
    },
    Take {
        dir: "std-pose2sim",
        skel: "human_pose2sim.skel",
        capture: "p2s_Standing_for_Scaling.trc",
        rest: "1",
        range: "1..25",
    },
    Take {
        dir: "std-rajagopal",
        skel: "human_rajagopal.skel",
        capture: "osm_Rajagopal_motion_capture_walk.trc",
        rest: "41",
        range: "41..71",
    },
    // The Conventional Gait Model at Vicon's joint centres, on the static
    // trial of its subject (whose `.vsk` the folder's `skelc.toml` names):
    // Z up, and the only take whose joints are inside the body.
    Take {
        dir: "std-cgm",
        skel: "cgm.skel",
        capture: "pycgm_59993_Frame_Static.c3d",
        rest: "1",
        range: "1..100",
    },
];

/// The examples' folder.
pub fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples")
}
