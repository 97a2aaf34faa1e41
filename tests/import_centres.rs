//! Where `skelc import` puts each joint, judged by the models' own
//! kinematics.
//!
//! - OpenSim: `tests/opensim/judge.py`, run by the `opensim` package from
//!   the Python registry, poses every vendored `.osim` in its default pose
//!   and in random poses, writes the markers OpenSim computes in ground to
//!   a TRC and the joint centres (the origin of each joint's child frame)
//!   to JSON. Every joint centre that the import frames by three markers,
//!   rebuilt on the TRC's markers, lies on OpenSim's within 0.001 mm. The
//!   package is looked for in `$SKELC_OPENSIM_PYTHON`, else in the virtual
//!   environment `.ci/run` makes (`~/.cache/skelc-ci/venv`); without it
//!   the test says it skipped, unless `SKELC_REQUIRE_OPENSIM=1`.
//! - Vicon: each vendored `.vsk`/`.vst` in its rest pose (every joint at
//!   its template's mean), composed down the segment tree here; every
//!   framed centre rebuilt on the rest pose's markers lies on its
//!   forward-kinematics position within 0.001 mm.
//!
//! The frame is rebuilt here as the `.skel` form `frame(origin = A, x = B -
//! A, y = C - A)` defines it, independently of the importer's geometry.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use glam::DVec3;
use skelc::import::centres::{placements, Placement};
use skelc::import::geometry::Transform;
use skelc::import::{read, Model};
use skelc::source::FileId;

/// Every centre the markers determine, within this of the model's (mm).
const TOLERANCE_MM: f64 = 0.001;

fn data(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(path)
}

fn model(path: &Path) -> Model {
    let text = std::fs::read_to_string(path).unwrap();
    let (model, diagnostics) = read(FileId(0), &text);
    assert!(
        diagnostics.iter().all(|d| !d.is_error()),
        "{}: {diagnostics:?}",
        path.display()
    );
    model.unwrap()
}

/// `frame(origin = a, x = b - a, y = c - a)` and `local(frame, x, y, z)`.
fn rebuild(a: DVec3, b: DVec3, c: DVec3, local: DVec3) -> DVec3 {
    let x = (b - a).normalize();
    let v = c - a;
    let y = (v - v.dot(x) * x).normalize();
    let z = x.cross(y);
    a + local.x * x + local.y * y + local.z * z
}

/// The placement rebuilt on markers given by name.
fn rebuilt(model: &Model, placement: &Placement, markers: &dyn Fn(&str) -> DVec3) -> DVec3 {
    let [a, b, c] = placement.markers.map(|m| markers(&model.markers[m].name));
    rebuild(a, b, c, placement.local)
}

fn models(folder: &str, extensions: &[&str]) -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(data(folder))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.extension()
                .is_some_and(|e| extensions.iter().any(|x| e == *x))
        })
        .collect();
    paths.sort();
    assert!(!paths.is_empty(), "no models in tests/data/{folder}");
    paths
}

/// The Python that has the `opensim` package, or `None` (after saying so)
/// when there is none and it is not required.
fn opensim_python() -> Option<PathBuf> {
    let cache = std::env::var_os("SKELC_CI_CACHE")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| Path::new(&h).join(".cache/skelc-ci")));
    let candidates = std::env::var_os("SKELC_OPENSIM_PYTHON")
        .map(PathBuf::from)
        .into_iter()
        .chain(cache.map(|c| c.join("venv/bin/python")));
    for python in candidates {
        let works = Command::new(&python)
            .args(["-c", "import opensim"])
            .output()
            .is_ok_and(|o| o.status.success());
        if works {
            return Some(python);
        }
    }
    if std::env::var("SKELC_REQUIRE_OPENSIM").as_deref() == Ok("1") {
        panic!("SKELC_REQUIRE_OPENSIM=1 but no Python with the `opensim` package was found");
    }
    eprintln!(
        "skipped: no Python with the `opensim` package (pip install opensim in ~/.cache/skelc-ci/venv, as .ci/run does)"
    );
    None
}

/// The markers of a TRC written by the judge: per frame, by name.
fn trc_markers(path: &Path) -> Vec<HashMap<String, DVec3>> {
    let text = std::fs::read_to_string(path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let names: Vec<&str> = lines[3]
        .split('\t')
        .skip(2)
        .filter(|n| !n.is_empty())
        .collect();
    lines[6..]
        .iter()
        .filter(|l| !l.trim().is_empty())
        .map(|line| {
            let cells: Vec<f64> = line
                .split('\t')
                .skip(2)
                .map(|c| c.parse().unwrap())
                .collect();
            names
                .iter()
                .enumerate()
                .map(|(i, n)| {
                    (
                        n.to_string(),
                        DVec3::new(cells[3 * i], cells[3 * i + 1], cells[3 * i + 2]),
                    )
                })
                .collect()
        })
        .collect()
}

/// OpenSim's joint centres in ground, per joint and frame (mm).
fn judge_centres(path: &Path) -> HashMap<String, Vec<DVec3>> {
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    json["centres"]
        .as_object()
        .unwrap()
        .iter()
        .map(|(name, frames)| {
            let frames = frames
                .as_array()
                .unwrap()
                .iter()
                .map(|p| {
                    let p: Vec<f64> = p
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|v| v.as_f64().unwrap())
                        .collect();
                    DVec3::new(p[0], p[1], p[2])
                })
                .collect();
            (name.clone(), frames)
        })
        .collect()
}

/// Runs the judge on `model` with `poses` random poses.
fn judge(python: &Path, model: &Path, out: &Path, poses: usize) -> (PathBuf, PathBuf) {
    let stem = model.file_stem().unwrap().to_string_lossy().to_string();
    let trc = out.join(format!("{stem}.trc"));
    let json = out.join(format!("{stem}.json"));
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/opensim/judge.py");
    let run = Command::new(python)
        .current_dir(out)
        .arg(&script)
        .args([model.as_os_str(), trc.as_os_str(), json.as_os_str()])
        .args([poses.to_string(), "2126".to_string()])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "the judge failed on {}: {}",
        model.display(),
        String::from_utf8_lossy(&run.stderr)
    );
    (trc, json)
}

#[test]
fn opensim_places_every_framed_joint_centre_where_the_import_does() {
    let Some(python) = opensim_python() else {
        return;
    };
    let out = tempfile::tempdir().unwrap();
    for path in models("osim", &["osim"]) {
        let model = model(&path);
        let (trc, json) = judge(&python, &path, out.path(), 20);
        let frames = trc_markers(&trc);
        let centres = judge_centres(&json);
        let placed = placements(&model, &|_| true);
        let mut checked = Vec::new();
        for (segment, placement) in model.segments.iter().zip(&placed) {
            let Some(placement) = placement else {
                continue;
            };
            let joint = &segment.joint.as_ref().unwrap().name;
            let truth = &centres[joint];
            assert_eq!(truth.len(), frames.len());
            for (frame, (markers, expected)) in frames.iter().zip(truth).enumerate() {
                let got = rebuilt(&model, placement, &|name| markers[name]);
                let off = (got - *expected).length();
                assert!(
                    off <= TOLERANCE_MM,
                    "{}: joint `{joint}` off by {off} mm in frame {}",
                    path.display(),
                    frame + 1
                );
            }
            checked.push(joint.as_str());
        }
        eprintln!(
            "{}: {} of {} joint centres framed by markers and on OpenSim's within {TOLERANCE_MM} mm in {} poses: {}",
            path.file_name().unwrap().to_string_lossy(),
            checked.len(),
            centres.len(),
            frames.len(),
            checked.join(", ")
        );
        // Every model with a segment of three markers frames a centre.
        assert!(
            !checked.is_empty()
                || model.segments.iter().all(|s| {
                    model
                        .markers
                        .iter()
                        .filter(|m| m.segment.as_ref().is_some_and(|(n, _)| *n == s.name))
                        .count()
                        < 3
                }),
            "{}: no centre framed",
            path.display()
        );
    }
}

/// Each segment's frame in the world at the model's rest pose, composed
/// down the tree from the roots (`None` where the model does not say).
fn rest_pose(model: &Model) -> Vec<Option<Transform>> {
    let mut world: Vec<Option<Transform>> = vec![None; model.segments.len()];
    // Parents come before their children in a Vicon file's nesting order.
    for (i, segment) in model.segments.iter().enumerate() {
        let rest = segment.joint.as_ref().and_then(|j| j.rest);
        world[i] = match segment.parent {
            None => rest,
            Some(p) => world[p].zip(rest).map(|(parent, rest)| parent.then(&rest)),
        };
    }
    world
}

#[test]
fn a_vicon_rest_pose_puts_every_framed_joint_on_its_forward_kinematics_position() {
    for path in models("vsk", &["vsk", "vst"]) {
        let model = model(&path);
        let world = rest_pose(&model);
        let markers: HashMap<&str, DVec3> = model
            .markers
            .iter()
            .filter_map(|m| {
                let (segment, _) = m.segment.as_ref()?;
                let s = model.segments.iter().position(|s| &s.name == segment)?;
                Some((m.name.as_str(), world[s]?.apply(m.position?)))
            })
            .collect();
        let placed = placements(&model, &|_| true);
        let mut checked = 0;
        for (i, placement) in placed.iter().enumerate() {
            let Some(placement) = placement else {
                continue;
            };
            let segment = &model.segments[i];
            let joint = segment.joint.as_ref().unwrap();
            let expected = world[i].unwrap().apply(joint.in_child.unwrap());
            let got = rebuilt(&model, placement, &|name| markers[name]);
            let off = (got - expected).length();
            assert!(
                off <= TOLERANCE_MM,
                "{}: joint `{}` of `{}` off by {off} mm",
                path.display(),
                joint.name,
                segment.name
            );
            checked += 1;
        }
        eprintln!(
            "{}: {checked} of {} joints framed by markers, on their rest-pose position",
            path.file_name().unwrap().to_string_lossy(),
            model.segments.len()
        );
        assert!(checked > 0, "{}: no joint framed", path.display());
    }
}
