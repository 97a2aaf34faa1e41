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
//! Each is checked twice: the centre rebuilt here from the importer's
//! placement, with the frame made as the `.skel` form `frame(origin = A, x
//! = B - A, y = C - A)` defines it (independently of the importer's
//! geometry), and the joint of the skeleton that `skelc import` writes and
//! `skelc build` builds on the markers.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use glam::DVec3;
use skelc::import::centres::{placements, Placement};
use skelc::import::geometry::Transform;
use skelc::import::{maya_name, read, Model};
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

fn skelc(args: &[&str], dir: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

/// `skelc import MODEL`, then `skelc build --frame N` of the result on
/// `trc` for each of its `frames`: each joint's position per frame (its
/// rule's point, not a rigid skeleton's), in millimetres and the capture's
/// axes (`maya_up` is the capture's up axis, so that nothing is turned).
/// `extra` are more arguments for the import, then after a `--` for the
/// build.
fn built_joints(
    model: &Path,
    trc: &Path,
    frames: usize,
    maya_up: &str,
    dir: &Path,
    extra: &[&str],
) -> HashMap<String, Vec<DVec3>> {
    let skel = dir.join("imported.skel");
    let path = |p: &Path| p.to_str().unwrap().to_string();
    let (model_path, skel_path) = (path(model), path(&skel));
    let mut import = vec!["import", model_path.as_str(), "-o", skel_path.as_str()];
    import.extend(extra.iter().take_while(|a| **a != "--").copied());
    let import = skelc(&import, dir);
    assert!(
        import.status.success(),
        "{}",
        String::from_utf8_lossy(&import.stderr)
    );
    let mut build_extra: Vec<&str> = extra
        .iter()
        .skip_while(|a| **a != "--")
        .skip(1)
        .copied()
        .collect();
    let subject = subject_params(&skel);
    build_extra.extend(subject.iter().map(String::as_str));
    built_frames(&skel, trc, frames, maya_up, dir, &build_extra)
}

/// A Vicon model's import declares the subject's static parameters
/// (`allow unused_param` above them): the shared subject's `.vsk` gives
/// them, for a template too.
fn subject_params(skel: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(skel).unwrap_or_default();
    if text.contains("allow unused_param") {
        let subject =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/vsk/pycgm_59993_Frame_SM.vsk");
        vec!["--params".to_string(), subject.display().to_string()]
    } else {
        Vec::new()
    }
}

/// `skelc build --frame N` of `skel` on `trc` for each of its `frames`, as
/// [`built_joints`].
fn built_frames(
    skel: &Path,
    trc: &Path,
    frames: usize,
    maya_up: &str,
    dir: &Path,
    extra: &[&str],
) -> HashMap<String, Vec<DVec3>> {
    let json = dir.join("built.json");
    let path = |p: &Path| p.to_str().unwrap().to_string();
    let (skel_path, trc_path, json_path) = (path(skel), path(trc), path(&json));
    let mut joints: HashMap<String, Vec<DVec3>> = HashMap::new();
    for frame in 1..=frames {
        let frame = frame.to_string();
        let mut build = vec![
            "build",
            &skel_path,
            "--trc",
            &trc_path,
            "--frame",
            &frame,
            "--emit",
            "json",
            "--scene-unit",
            "mm",
            "--maya-up",
            maya_up,
            "-o",
            &json_path,
        ];
        build.extend(extra);
        let build = skelc(&build, dir);
        assert!(
            build.status.success(),
            "build {}: {}\n{}",
            skel.display(),
            String::from_utf8_lossy(&build.stderr),
            std::fs::read_to_string(skel).unwrap()
        );
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        for joint in json["joints"].as_array().unwrap() {
            let p: Vec<f64> = joint["position"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            joints
                .entry(joint["name"].as_str().unwrap().to_string())
                .or_default()
                .push(DVec3::new(p[0], p[1], p[2]));
        }
    }
    joints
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
    // The vendored models, and a hand-written leg with a patella moved by
    // translation coordinates (OpenSim 4's CustomJoint functions).
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/import/patella.osim");
    for path in models("osim", &["osim"]).into_iter().chain([fixture]) {
        let model = model(&path);
        let (trc, json) = judge(&python, &path, out.path(), 20);
        let frames = trc_markers(&trc);
        let centres = judge_centres(&json);
        let placed = placements(&model, &|_| true);
        let built = built_joints(&path, &trc, frames.len(), "y", out.path(), &[]);
        let mut checked = Vec::new();
        for (segment, placement) in model.segments.iter().zip(&placed) {
            let Some(placement) = placement else {
                continue;
            };
            let joint = &segment.joint.as_ref().unwrap().name;
            let truth = &centres[joint];
            let skeleton = &built[&maya_name(&segment.name)];
            assert_eq!(truth.len(), frames.len());
            assert_eq!(skeleton.len(), frames.len());
            for (frame, (markers, expected)) in frames.iter().zip(truth).enumerate() {
                let got = rebuilt(&model, placement, &|name| markers[name]);
                for (what, got) in [("rebuilt", got), ("built", skeleton[frame])] {
                    let off = (got - *expected).length();
                    assert!(
                        off <= TOLERANCE_MM,
                        "{}: joint `{joint}` {what} off by {off} mm in frame {}",
                        path.display(),
                        frame + 1
                    );
                }
            }
            checked.push(joint.as_str());
        }
        // A segment no marker places whose joint translates starts where
        // the model's default pose (frame 1) puts it.
        let starts = skelc::import::centres::at_default_pose(&model, &|_| true, &placed);
        for (segment, start) in model.segments.iter().zip(&starts) {
            if start.is_none() {
                continue;
            }
            let joint = &segment.joint.as_ref().unwrap().name;
            let off = (built[&maya_name(&segment.name)][0] - centres[joint][0]).length();
            assert!(
                off <= TOLERANCE_MM,
                "{}: `{joint}` starts {off} mm off the default pose",
                path.display()
            );
        }
        eprintln!(
            "{}: {} of {} joint centres framed by markers and on OpenSim's within {TOLERANCE_MM} mm in {} poses: {}",
            path.file_name().unwrap().to_string_lossy(),
            checked.len(),
            centres.len(),
            frames.len(),
            checked.join(", ")
        );
        // Against a capture without the knee markers (as OpenSim's walking
        // trials are), the frames are drawn from the markers it has, and
        // the joints they place are still OpenSim's.
        let knee = |name: &str| name.contains("Knee");
        if model.markers.iter().any(|m| knee(&m.name)) {
            let partial: Vec<HashMap<&str, DVec3>> = frames
                .iter()
                .map(|f| {
                    f.iter()
                        .filter(|(n, _)| !knee(n))
                        .map(|(n, p)| (n.as_str(), *p))
                        .collect()
                })
                .collect();
            let capture = out.path().join("without_knees.trc");
            write_trc(&capture, &partial);
            let capture_arg = capture.to_str().unwrap().to_string();
            let built = built_joints(
                &path,
                &capture,
                frames.len(),
                "y",
                out.path(),
                &["--trc", &capture_arg],
            );
            let placed = placements(&model, &|m| !knee(&m.name));
            let mut framed = 0;
            for (segment, placement) in model.segments.iter().zip(&placed) {
                let Some(placement) = placement else {
                    continue;
                };
                assert!(placement
                    .markers
                    .iter()
                    .all(|&m| !knee(&model.markers[m].name)));
                let joint = &segment.joint.as_ref().unwrap().name;
                for (frame, expected) in centres[joint].iter().enumerate() {
                    let off = (built[&maya_name(&segment.name)][frame] - *expected).length();
                    assert!(
                        off <= TOLERANCE_MM,
                        "{}: `{joint}` off by {off} mm without the knee markers",
                        path.display()
                    );
                }
                framed += 1;
            }
            assert!(framed > 0);
        }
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
        let dir = tempfile::tempdir().unwrap();
        let trc = dir.path().join("rest.trc");
        write_trc(&trc, &[markers.clone(), markers.clone()]);
        let built = built_joints(&path, &trc, 1, "z", dir.path(), &[]);
        // The imported skeleton animates on its rest pose: no joint on its
        // first child (E0410), no axis without direction.
        let skel = dir.path().join("imported.skel");
        let mel = dir.path().join("animated.mel");
        let mut args = vec![
            "build".to_string(),
            skel.display().to_string(),
            "--trc".to_string(),
            trc.display().to_string(),
            "--animate".to_string(),
            "-o".to_string(),
            mel.display().to_string(),
        ];
        args.extend(subject_params(&skel));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let animate = skelc(&args, dir.path());
        let stderr = String::from_utf8_lossy(&animate.stderr);
        assert!(animate.status.success(), "{}: {stderr}", path.display());
        for problem in ["E0410", "degenerate_orient"] {
            assert!(!stderr.contains(problem), "{}: {stderr}", path.display());
        }
        let mut checked = 0;
        for (i, placement) in placed.iter().enumerate() {
            let Some(placement) = placement else {
                continue;
            };
            let segment = &model.segments[i];
            let joint = segment.joint.as_ref().unwrap();
            let expected = world[i].unwrap().apply(joint.in_child.unwrap());
            let got = rebuilt(&model, placement, &|name| markers[name]);
            let skeleton = built[&maya_name(&segment.name)][0];
            for (what, got) in [("rebuilt", got), ("built", skeleton)] {
                let off = (got - expected).length();
                assert!(
                    off <= TOLERANCE_MM,
                    "{}: joint `{}` of `{}` {what} off by {off} mm",
                    path.display(),
                    joint.name,
                    segment.name
                );
            }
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

/// A TRC of `frames` (marker positions in mm, by name).
fn write_trc(path: &Path, frames: &[HashMap<&str, DVec3>]) {
    let mut names: Vec<&str> = frames[0].keys().copied().collect();
    names.sort();
    let mut text = String::from("PathFileType\t4\t(X/Y/Z)\tcapture.trc\n");
    text.push_str("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n");
    text.push_str(&format!(
        "100\t100\t{}\t{}\tmm\t100\t1\t{}\n",
        frames.len(),
        names.len(),
        frames.len()
    ));
    let columns: Vec<String> = names.iter().map(|n| format!("{n}\t\t")).collect();
    text.push_str(&format!("Frame#\tTime\t{}\n", columns.concat().trim_end()));
    let axes: Vec<String> = (1..=names.len())
        .map(|i| format!("X{i}\tY{i}\tZ{i}"))
        .collect();
    text.push_str(&format!("\t\t{}\n\n", axes.join("\t")));
    for (i, frame) in frames.iter().enumerate() {
        let cells: Vec<String> = names
            .iter()
            .map(|n| {
                let p = frame[n];
                format!("{:.10}\t{:.10}\t{:.10}", p.x, p.y, p.z)
            })
            .collect();
        text.push_str(&format!(
            "{}\t{:.2}\t{}\n",
            i + 1,
            i as f64 / 100.0,
            cells.join("\t")
        ));
    }
    std::fs::write(path, text).unwrap();
}

/// A Vicon subject of three segments: the hip a ball at `PRE-POSITION`,
/// the knee a hinge `FemurLength` below it, with the given parameter
/// element (or none).
fn leg(parameter: &str) -> String {
    format!(
        r#"<KinematicModel MODEL="test" VERSION="2.5">
  <Parameters>{parameter}</Parameters>
  <Skeleton>
    <Segment NAME="Pelvis">
      <JointFree NAME="World_Pelvis"/>
      <Segment NAME="LeftFemur">
        <JointBall NAME="Pelvis_LeftFemur" PRE-POSITION="-60 80 -80"/>
        <Segment NAME="LeftTibia">
          <JointHinge NAME="LeftFemur_LeftTibia" AXIS="0 1 0" PRE-POSITION="0 10 -FemurLength"/>
        </Segment>
      </Segment>
    </Segment>
  </Skeleton>
  <MarkerSet><Markers>
    <Marker NAME="LASI" SEGMENT="Pelvis" POSITION="0 110 0"/>
    <Marker NAME="RASI" SEGMENT="Pelvis" POSITION="0 -110 0"/>
    <Marker NAME="SACR" SEGMENT="Pelvis" POSITION="-160 0 20"/>
    <Marker NAME="LTHI" SEGMENT="LeftFemur" POSITION="0 70 -250"/>
    <Marker NAME="LKNE" SEGMENT="LeftFemur" POSITION="0 60 -430"/>
    <Marker NAME="LKAX" SEGMENT="LeftFemur" POSITION="-40 0 -400"/>
  </Markers></MarkerSet>
</KinematicModel>
"#
    )
}

#[test]
fn a_position_naming_a_parameter_without_a_value_becomes_a_param() {
    let dir = tempfile::tempdir().unwrap();
    let valued = dir.path().join("valued.vsk");
    let template = dir.path().join("template.vst");
    std::fs::write(
        &valued,
        leg(r#"<Parameter NAME="FemurLength" VALUE="430"/>"#),
    )
    .unwrap();
    std::fs::write(
        &template,
        leg(r#"<StaticParameter NAME="FemurLength" QUANTITY="length"/>"#),
    )
    .unwrap();
    let text = |path: &Path| {
        let output = skelc(&["import", path.to_str().unwrap()], dir.path());
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        String::from_utf8(output.stdout).unwrap()
    };
    let template_text = text(&template);
    assert!(
        template_text.contains("param FemurLength: Length"),
        "{template_text}"
    );
    assert!(template_text.contains("FemurLength)"), "{template_text}");
    assert!(!text(&valued).contains("param "));
    // Given the value, the template's skeleton is the subject's.
    let model = model(&valued);
    let world = rest_pose(&model);
    let markers: HashMap<&str, DVec3> = model
        .markers
        .iter()
        .map(|m| {
            let s = model
                .segments
                .iter()
                .position(|s| Some(&s.name) == m.segment.as_ref().map(|(n, _)| n))
                .unwrap();
            (
                m.name.as_str(),
                world[s].unwrap().apply(m.position.unwrap()),
            )
        })
        .collect();
    let trc = dir.path().join("rest.trc");
    write_trc(&trc, &[markers.clone(), markers]);
    let subject = built_joints(&valued, &trc, 1, "z", dir.path(), &[]);
    // The template's skeleton, given the measurement as a lab would.
    let measured_skel = dir.path().join("measured.skel");
    std::fs::write(
        &measured_skel,
        template_text.replace(
            "param FemurLength: Length\n",
            "param FemurLength: Length = 430mm\n",
        ),
    )
    .unwrap();
    let measured = built_frames(&measured_skel, &trc, 1, "z", dir.path(), &[]);
    let knee = world[2].unwrap().apply(DVec3::ZERO);
    for joints in [&subject, &measured] {
        assert!((joints["LeftTibia"][0] - knee).length() <= TOLERANCE_MM);
    }
}

/// OpenSim's leg models (Leg39) hang the patella on the tibia beside the
/// talus, moved by translation coordinates: the chain's next segment (the
/// talus, with the foot below it) comes first, so that the tibia aims down
/// the leg, not at the kneecap; the patella, which no marker places, starts
/// where the model's default pose puts it, in front of the knee; and the
/// ankle, a `CustomJoint` whose translations are OpenSim 4's constant 0,
/// only turns, so the tibia's markers place it.
#[test]
fn a_side_branch_never_leads_the_chain() {
    let dir = tempfile::tempdir().unwrap();
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/import/patella.osim");
    let skel = dir.path().join("leg.skel");
    let output = skelc(
        &[
            "import",
            model.to_str().unwrap(),
            "-o",
            skel.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = std::fs::read_to_string(&skel).unwrap();
    let talus = text.find("joint talus_r = local(tibia_r_frame, ").unwrap();
    let patella = text
        .find("joint patella_r = local(tibia_r_frame, ")
        .unwrap();
    assert!(talus < patella, "{text}");
    assert!(
        text.contains("`ankle_r` of the model: it only turns"),
        "{text}"
    );
    assert!(
        text.contains("where the model puts `patella_r` in its default pose"),
        "{text}"
    );
    // One leg: the skeleton says so, and checks without a warning.
    assert!(text.contains("allow unpaired_joint"), "{text}");
    let check = skelc(
        &["check", skel.to_str().unwrap(), "--deny", "warnings"],
        dir.path(),
    );
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    // The patella sits where the model's default pose puts it: 49.6 mm in
    // front of and 22.7 mm below the knee, in the tibia's frame.
    let model = self::model(&model);
    let placed =
        skelc::import::centres::at_default_pose(&model, &|_| true, &placements(&model, &|_| true));
    let patella = model
        .segments
        .iter()
        .position(|s| s.name == "patella_r")
        .unwrap();
    let placement = placed[patella].as_ref().unwrap();
    let position = |name: &str| {
        model
            .markers
            .iter()
            .find(|m| m.name == name)
            .unwrap()
            .position
            .unwrap()
    };
    let [a, b, c] = placement.markers.map(|m| position(&model.markers[m].name));
    let at = rebuild(a, b, c, placement.local);
    assert!((at - DVec3::new(49.6, -22.7, 0.0)).length() < 1e-6, "{at}");
}
