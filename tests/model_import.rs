//! `skelc import` of Vicon `.vsk`/`.vst` and OpenSim `.osim` models, run as
//! the real binary on every model vendored in `tests/data/vsk/` and
//! `tests/data/osim/`: each imports (snapshot of the `.skel`), the output is
//! canonically formatted and passes `skelc check` with no error, and where
//! a capture of the same protocol is in the repository it builds.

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
    let dir = tempfile::tempdir().expect("a temporary folder");
    let stem = Path::new(model)
        .file_stem()
        .unwrap()
        .to_string_lossy()
        .to_string();
    let skel = dir.path().join(format!("{stem}.skel"));
    let source = data(model);
    let output = skelc(
        &[
            "import",
            source.to_str().unwrap(),
            "-o",
            skel.to_str().unwrap(),
        ],
        dir.path(),
    );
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

fn builds(skel: &Path, capture: &str, dir: &Path) -> String {
    let mel = dir.join("out.mel");
    let capture = data(capture);
    let output = skelc(
        &[
            "build",
            skel.to_str().unwrap(),
            "--trc",
            capture.to_str().unwrap(),
            "-o",
            mel.to_str().unwrap(),
        ],
        dir,
    );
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
    // Markers carry no SEGMENT in 3.2 files: the TargetSet attaches them.
    assert!(
        text.contains("joint Root = avg(LASI, RASI, LPSI, RPSI)"),
        "{text}"
    );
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
        text.contains("joint pelvis = avg(\"R.ASIS\", \"L.ASIS\", \"V.Sacral\") {"),
        "{text}"
    );
    insta::assert_snapshot!(text);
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
