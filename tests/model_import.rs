//! `skelc import` of Vicon `.vsk`/`.vst` and OpenSim `.osim` models, run as
//! the real binary on every model vendored in `tests/data/vsk/` and
//! `tests/data/osim/`: each imports (snapshot of the `.skel`), the output is
//! canonically formatted and passes `skelc check` with no error, and where
//! a capture of the same protocol is in the repository it builds.

mod c3d_support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn skelc(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("skelc runs")
}

fn data(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(relative)
}

/// Imports `model` into a temporary folder; returns the folder, the
/// `.skel` path and its text, after checking it formats and checks clean.
fn import(model: &str) -> (tempfile::TempDir, PathBuf, String) {
    import_with(model, &[])
}

/// Like [`import`], with more arguments for `skelc import` (`--trc`).
fn import_with(model: &str, extra: &[&str]) -> (tempfile::TempDir, PathBuf, String) {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let stem = Path::new(model)
        .file_stem()
        .unwrap()
        .to_string_lossy()
        .to_string();
    let skel = dir.path().join(format!("{stem}.skel"));
    let source = data(model);
    let mut args = vec![
        "import",
        source.to_str().unwrap(),
        "-o",
        skel.to_str().unwrap(),
    ];
    args.extend(extra);
    let output = skelc(&args, dir.path());
    assert!(
        output.status.success(),
        "import {model}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = std::fs::read_to_string(&skel).expect("the .skel is written");
    let check = skelc(&["check", skel.to_str().unwrap()], dir.path());
    let stderr = String::from_utf8_lossy(&check.stderr);
    assert!(check.status.success(), "check {model}: {stderr}");
    assert!(!stderr.contains("error"), "check {model}: {stderr}");
    let fmt = skelc(&["fmt", "--check", skel.to_str().unwrap()], dir.path());
    assert!(
        fmt.status.success(),
        "the imported {model} is not canonically formatted: {}",
        String::from_utf8_lossy(&fmt.stdout)
    );
    (dir, skel, text)
}

/// A Vicon model's import declares the subject's static parameters: the
/// shared subject's `.vsk` gives them (a template's measurements too).
fn subject_params(skel: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(skel).unwrap_or_default();
    if text.contains("allow unused_param") {
        let subject = data("vsk/pycgm_59993_Frame_SM.vsk");
        vec!["--params".to_string(), subject.display().to_string()]
    } else {
        Vec::new()
    }
}

fn builds(skel: &Path, capture: &str, dir: &Path) -> String {
    let mel = dir.join("out.mel");
    let capture = data(capture);
    let mut args = vec![
        "build".to_string(),
        skel.display().to_string(),
        "--trc".to_string(),
        capture.display().to_string(),
        "-o".to_string(),
        mel.display().to_string(),
    ];
    args.extend(subject_params(skel));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let output = skelc(&args, dir);
    assert!(
        output.status.success(),
        "build {}: {}",
        skel.display(),
        String::from_utf8_lossy(&output.stderr)
    );
    std::fs::read_to_string(mel).expect("the MEL is written")
}

#[test]
fn vicon_nexus_1_subject_imports_and_builds_on_its_static_trial() {
    let (dir, skel, text) = import("vsk/pycgm_59993_Frame_SM.vsk");
    insta::assert_snapshot!(text);
    let mel = builds(&skel, "c3d/pycgm_59993_Frame_Static.c3d", dir.path());
    assert!(mel.contains("\"Pelvis\""), "{mel}");
}

#[test]
fn vicon_nexus_2_template_takes_segments_from_its_targets() {
    let (_dir, _skel, text) = import("vsk/pycgm2_LowerLimb_CGM1_KADmed.vst");
    // Markers carry no SEGMENT in 3.2 files: the TargetSet attaches them,
    // and gives their positions (parameters of the file).
    assert!(
        text.contains("let Root_frame = frame(origin = LASI, x = RASI - LASI, y = LPSI - LASI)"),
        "{text}"
    );
    assert!(text.contains("joint Root = local(Root_frame, "), "{text}");
    assert!(
        text.contains("// optional (STATUS \"constraint\")"),
        "{text}"
    );
    insta::assert_snapshot!(text);
}

#[test]
fn vicon_blade_skeleton_imports() {
    let (_dir, _skel, text) = import("vsk/nimble_Nick01.vsk");
    insta::assert_snapshot!(text);
}

#[test]
fn opensim_4_model_imports_and_builds_on_its_capture() {
    let (dir, skel, text) = import("osim/osm_arm26.osim");
    assert!(text.contains("joint base = r_acromion {"), "{text}");
    insta::assert_snapshot!(text);
    let mel = builds(&skel, "trc/osm_arm26_elbow_flex.trc", dir.path());
    assert!(mel.contains("r_ulna_radius_hand"), "{mel}");
}

#[test]
fn opensim_3_model_imports_with_its_nested_joints() {
    let (_dir, _skel, text) = import("osim/osc_subject01_v30000.osim");
    // 3.x nests each joint in its child body: the tree comes from
    // `parent_body`, the markers' segments from `body`.
    assert!(
        text.contains("let pelvis_frame = frame(origin = \"R.ASIS\", x = \"L.ASIS\" - \"R.ASIS\", y = \"V.Sacral\" - \"R.ASIS\")"),
        "{text}"
    );
    assert!(
        text.contains("joint pelvis = local(pelvis_frame, "),
        "{text}"
    );
    insta::assert_snapshot!(text);
}

/// OpenSim's gait workflow takes the medial knee and ankle markers off
/// after the static trial: the model has them, the walking trial not.
/// Imported against the walking trial, every frame uses only the markers
/// it has, the markers left out are named, and the skeleton builds on it.
#[test]
fn opensim_3_model_imported_against_its_walking_trial_builds_on_it() {
    let walk = data("trc/osm_Gait2354_subject01_walk1.trc");
    let walk = walk.to_str().unwrap();
    let (dir, skel, text) = import_with("osim/osc_subject01_v30000.osim", &["--trc", walk]);
    assert!(
        text.contains(
            "let femur_r_frame = frame(origin = \"R.Thigh.Upper\", x = \"R.Thigh.Front\" - \"R.Thigh.Upper\", y = \"R.Thigh.Rear\" - \"R.Thigh.Upper\")"
        ),
        "{text}"
    );
    assert!(
        text.contains("// `R.Knee.Lat` and `R.Knee.Med` of `femur_r` are not in the capture `osm_Gait2354_subject01_walk1.trc`: left out of the rule"),
        "{text}"
    );
    insta::assert_snapshot!(text);
    let mel = builds(&skel, "trc/osm_Gait2354_subject01_walk1.trc", dir.path());
    assert!(mel.contains("\"tibia_l\""), "{mel}");
    // The whole capture checks: no marker a rule needs is absent.
    let check = skelc(
        &["check", skel.to_str().unwrap(), "--capture", walk],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&check.stderr);
    assert!(check.status.success(), "{stderr}");
    assert!(!stderr.contains("error"), "{stderr}");
}

/// Without `--trc` the same model does not build on the walking trial:
/// the test above is not vacuous.
#[test]
fn the_full_opensim_3_model_lacks_markers_of_the_walking_trial() {
    let (dir, skel, _) = import("osim/osc_subject01_v30000.osim");
    let walk = data("trc/osm_Gait2354_subject01_walk1.trc");
    let output = skelc(
        &[
            "build",
            skel.to_str().unwrap(),
            "--trc",
            walk.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert_eq!(output.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&output.stderr);
    // The frames of the thighs use both knee markers, the right shank's
    // frame one ankle marker, the left's both.
    assert_eq!(stderr.matches("error[E0401]").count(), 7, "{stderr}");
}

/// Every vendored model imports and checks (the tests above, through
/// `import`), a two-sided complete one with `--deny warnings`, and every
/// one with a capture of its protocol in `tests/data/` builds and animates
/// on it, imported against it (`--trc`), with no joint on its first child
/// (E0410) and no orientation left undefined (`degenerate_orient`). A
/// model vendored later must be added here.
#[test]
fn every_vendored_model_with_a_capture_of_its_protocol_builds_on_it() {
    // (model, capture, two-sided and complete)
    let table: &[(&str, Option<&str>, bool)] = &[
        // The same subject's static trial (Nexus 1.8.5).
        (
            "vsk/pycgm_59993_Frame_SM.vsk",
            Some("c3d/pycgm_59993_Frame_Static.c3d"),
            true,
        ),
        // CGM1 is Plug-in Gait's lower body; the static trial above has
        // its markers, not the knee alignment devices (KAD) and medial
        // markers of the KADmed variant, which are left out.
        (
            "vsk/pycgm2_LowerLimb_CGM1_KADmed.vst",
            Some("c3d/pycgm_59993_Frame_Static.c3d"),
            true,
        ),
        // A Vicon Blade 53-marker set (ARIEL, LFSH, LIEL, LMWT, ...): no
        // capture of it is public in the shared data. The CMU take of
        // the same repository is another set and its labels carry the
        // prefix `Justin:`, so importing against it is E0529 (see
        // `tests/diagnostics/E0529-*` and the test below).
        ("vsk/nimble_Nick01.vsk", None, true),
        // One arm: `allow unpaired_joint`.
        (
            "osim/osm_arm26.osim",
            Some("trc/osm_arm26_elbow_flex.trc"),
            false,
        ),
        // The walking trial lacks the 8 medial markers of the static one
        // (which is not public with it).
        (
            "osim/osc_subject01_v30000.osim",
            Some("trc/osm_Gait2354_subject01_walk1.trc"),
            true,
        ),
    ];
    let mut vendored: Vec<String> = ["vsk", "osim"]
        .iter()
        .flat_map(|folder| {
            std::fs::read_dir(data(folder))
                .expect("the model folder")
                .map(move |e| {
                    format!(
                        "{folder}/{}",
                        e.expect("entry").file_name().to_string_lossy()
                    )
                })
        })
        .collect();
    vendored.sort();
    let mut listed: Vec<String> = table.iter().map(|(m, _, _)| m.to_string()).collect();
    listed.sort();
    assert_eq!(vendored, listed, "every vendored model is in the table");
    for &(model, capture, complete) in table {
        let (dir, skel, _) = import(model);
        if complete {
            let check = skelc(
                &["check", skel.to_str().unwrap(), "--deny", "warnings"],
                dir.path(),
            );
            assert!(
                check.status.success(),
                "check --deny warnings {model}: {}",
                String::from_utf8_lossy(&check.stderr)
            );
        }
        let Some(capture) = capture else {
            continue;
        };
        let path = data(capture);
        let (dir, skel, text) = import_with(model, &["--trc", path.to_str().unwrap()]);
        assert!(text.contains("joint "), "{model}: {text}");
        builds(&skel, capture, dir.path());
        animates(&skel, capture, dir.path());
    }
}

/// `build --animate` on the capture: no joint coincides with its first
/// child and every orientation is defined.
fn animates(skel: &Path, capture: &str, dir: &Path) {
    let mel = dir.join("animated.mel");
    let capture = data(capture);
    let mut args = vec![
        "build".to_string(),
        skel.display().to_string(),
        "--trc".to_string(),
        capture.display().to_string(),
        "--animate".to_string(),
        "-o".to_string(),
        mel.display().to_string(),
    ];
    args.extend(subject_params(skel));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let output = skelc(&args, dir);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        output.status.success(),
        "build --animate {}: {stderr}",
        skel.display()
    );
    for problem in ["E0410", "degenerate_orient"] {
        assert!(
            !stderr.contains(problem),
            "build --animate {}: {stderr}",
            skel.display()
        );
    }
}

/// Every label of the CMU take is `Justin:` and a marker name: the
/// model's markers are found behind the subject's prefix, as a build finds
/// a rule's (a capture of another protocol is E0529, shown by its case in
/// `tests/diagnostics/`).
#[test]
fn a_prefixed_capture_is_matched_behind_its_subject() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let model = data("vsk/nimble_Nick01.vsk");
    let capture = data("c3d/nimble_cmu_dribble_shoot_basketball.c3d");
    let output = skelc(
        &[
            "import",
            model.to_str().unwrap(),
            "--capture",
            capture.to_str().unwrap(),
            "-o",
            "nick.skel",
        ],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("E0529"), "{stderr}");
    // The markers Nick's model has and the take lacks are named, the
    // shared ones are not.
    assert!(stderr.contains("warning[W0313"), "{stderr}");
    let skel = std::fs::read_to_string(dir.path().join("nick.skel")).expect("written");
    assert!(skel.contains("LFHD"), "{skel}");
}

/// A label the C3D capture gives two points is left out like an absent
/// one (a rule using it would be E0314), and named as such.
#[test]
fn a_label_the_capture_repeats_is_left_out_of_the_rules() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let model = r#"<KinematicModel><Skeleton><Segment NAME="Pelvis"/></Skeleton>
<MarkerSet><Markers>
  <Marker NAME="LASI" SEGMENT="Pelvis"/><Marker NAME="RASI" SEGMENT="Pelvis"/><Marker NAME="SACR" SEGMENT="Pelvis"/>
</Markers></MarkerSet></KinematicModel>
"#;
    std::fs::write(dir.path().join("pelvis.vsk"), model).expect("write");
    let frames = (0..3)
        .map(|f| {
            (0..4)
                .map(|m| Some([m as f32 * 100.0, 900.0 + f as f32, 10.0]))
                .collect()
        })
        .collect();
    let c3d = c3d_support::C3d::new(&["LASI", "SACR", "RASI", "SACR"], frames);
    // Named `.dat`: the capture is recognised by its content.
    std::fs::write(dir.path().join("take.dat"), c3d.bytes()).expect("write");
    let output = skelc(
        &[
            "import",
            "pelvis.vsk",
            "--trc",
            "take.dat",
            "-o",
            "pelvis.skel",
        ],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(stderr.contains("warning[W0313"), "{stderr}");
    assert!(stderr.contains("two points of the capture"), "{stderr}");
    let text = std::fs::read_to_string(dir.path().join("pelvis.skel")).expect("written");
    assert!(text.contains("joint Pelvis = avg(LASI, RASI)"), "{text}");
    assert!(
        text.contains("// `SACR` of `Pelvis` is the label of two points of the capture `take.dat`: left out of the rule"),
        "{text}"
    );
    let build = skelc(
        &["build", "pelvis.skel", "--capture", "take.dat"],
        dir.path(),
    );
    assert!(
        build.status.success(),
        "{}",
        String::from_utf8_lossy(&build.stderr)
    );
}

#[test]
fn a_model_is_recognised_by_its_root_element_not_its_extension() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let model = std::fs::read(data("osim/osm_arm26.osim")).expect("read");
    std::fs::write(dir.path().join("arm.model"), model).expect("write");
    let output = skelc(&["import", "arm.model"], dir.path());
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.contains("skeleton arm : arm_markers {"), "{stdout}");
}

#[test]
fn invalid_and_clashing_names_become_unique_maya_names() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let model = r#"<KinematicModel><Skeleton>
  <Segment NAME="Left Leg"><Segment NAME="2nd"/><Segment NAME="Left-Leg"/></Segment>
</Skeleton><MarkerSet><Markers>
  <Marker NAME="LKNE" SEGMENT="Left Leg"/><Marker NAME="Left_Leg_2" SEGMENT="2nd" STATUS="optional"/>
</Markers></MarkerSet></KinematicModel>
"#;
    std::fs::write(dir.path().join("names.vsk"), model).expect("write");
    let output = skelc(&["import", "names.vsk", "-o", "names.skel"], dir.path());
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = std::fs::read_to_string(dir.path().join("names.skel")).expect("written");
    let check = skelc(&["check", "names.skel"], dir.path());
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    insta::assert_snapshot!(format!("{model}\n---\n{text}"));
}

/// Every model cut short at many places, and with bytes of its elements
/// swapped out, is read without a panic: an error is reported, or a tree
/// that the formatter prints (and the formatter's text parses back).
#[test]
fn damaged_models_are_diagnostics_never_panics() {
    for model in [
        "vsk/pycgm_59993_Frame_SM.vsk",
        "vsk/pycgm2_LowerLimb_CGM1_KADmed.vst",
        "vsk/nimble_Nick01.vsk",
        "osim/osm_arm26.osim",
        "osim/osc_subject01_v30000.osim",
    ] {
        let text = std::fs::read_to_string(data(model)).expect("a UTF-8 model");
        let mut variants: Vec<String> = (1..60)
            .map(|i| text.len() * i / 60)
            .filter(|&cut| text.is_char_boundary(cut))
            .map(|cut| text[..cut].to_string())
            .collect();
        for (from, to) in [
            ("SEGMENT=\"", "SEGMENT=\"x"),
            ("NAME=\"", "NOME=\""),
            ("<Segment ", "<Segmant "),
            ("<body>", "<body>x"),
            ("<socket_parent>", "<socket_parent>x"),
            ("<socket_child_frame>", "<socket_child_frame>/bodyset/"),
            ("<Marker ", "<Marker name=\"\" NAME=\"\" "),
        ] {
            variants.push(text.replacen(from, to, 1));
            variants.push(text.replace(from, to));
        }
        for variant in variants {
            let mut sources = skelc::source::SourceMap::new();
            let file = sources.add(model, variant.clone());
            let (ast, diagnostics) = skelc::import::parse(file, &variant, "model");
            match ast {
                Some(ast) => {
                    assert!(!diagnostics.iter().any(|d| d.is_error()), "{model}");
                    let skel = skelc::format::format_file(&ast);
                    let again = sources.add("again.skel", skel.clone());
                    let (_, errors) = skelc::syntax::parse(again, &skel);
                    assert!(
                        errors.is_empty(),
                        "{model}: the import does not parse:\n{skel}"
                    );
                }
                None => assert!(
                    diagnostics.iter().any(|d| d.is_error()),
                    "{model}: nothing read and no error"
                ),
            }
        }
    }
}

/// A chain of segments without markers between two with markers: each
/// sits halfway between its parent and the segment with markers below,
/// and the rules form no cycle (the file checks).
#[test]
fn segments_without_markers_sit_between_their_parent_and_the_markers_below() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let model = r#"<KinematicModel><Skeleton>
  <Segment NAME="A"><Segment NAME="B"><Segment NAME="C"><Segment NAME="D"/></Segment></Segment></Segment>
</Skeleton><MarkerSet><Markers>
  <Marker NAME="M1" SEGMENT="A"/><Marker NAME="M2" SEGMENT="D"/>
</Markers></MarkerSet></KinematicModel>
"#;
    std::fs::write(dir.path().join("chain.vsk"), model).expect("write");
    let output = skelc(&["import", "chain.vsk", "-o", "chain.skel"], dir.path());
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = std::fs::read_to_string(dir.path().join("chain.skel")).expect("written");
    assert!(text.contains("joint B = lerp(A, D, 0.5) {"), "{text}");
    assert!(text.contains("joint C = lerp(B, D, 0.5) {"), "{text}");
    let check = skelc(&["check", "chain.skel"], dir.path());
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
}
