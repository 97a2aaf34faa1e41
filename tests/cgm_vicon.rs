//! `std/cgm` against Vicon's own numbers: on every frame of the shared
//! static trial, each joint centre of the Conventional Gait Model, built
//! with the subject's `.vsk`, lies within 0.01 mm of the point Vicon
//! Nexus's Plug-in Gait wrote for it into the same C3D (`PELO`, `LFEP`,
//! ...). Implementing the model's formulas exactly gives about 2e-4 mm:
//! the C3D stores float32.
//!
//! The skeleton is compiled, its parameters gathered from the `.vsk` (by
//! the same code as `--params`) and posed in process, in the capture's own
//! millimetres and axes (scene unit mm, Maya's up the capture's Z: no
//! conversion at all); the Vicon points are read with skelc's own C3D
//! reader, from the same frames.

use std::path::Path;

use skelc::capture::{self, Frame, OpenOptions};
use skelc::cli::params::{read, ParamArgs};
use skelc::eval::frames::{Evaluated, FrameEvaluator};
use skelc::eval::{self, MayaUp, Options, PoseChoice};
use skelc::resolve::ir;
use skelc::source::SourceMap;
use skelc::syntax::ast::Unit;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const STATIC: &str = "tests/data/c3d/pycgm_59993_Frame_Static.c3d";
const SUBJECT: &str = "tests/data/vsk/pycgm_59993_Frame_SM.vsk";
/// The bar of the issue: Vicon's point within 0.01 mm.
const TOLERANCE_MM: f64 = 0.01;

/// Each joint of `cgm` and the point Vicon writes for it.
const VICON: &[(&str, &str)] = &[
    ("pelvis", "PELO"),
    ("left_hip", "LFEP"),
    ("right_hip", "RFEP"),
    ("left_knee", "LFEO"),
    ("right_knee", "RFEO"),
    ("left_ankle", "LTIO"),
    ("right_ankle", "RTIO"),
    ("thorax", "TRXO"),
    ("left_shoulder", "LHUP"),
    ("right_shoulder", "RHUP"),
    ("left_elbow", "LHUO"),
    ("right_elbow", "RHUO"),
    ("left_wrist", "LRAO"),
    ("right_wrist", "RRAO"),
    ("left_hand", "LHNO"),
    ("right_hand", "RHNO"),
];

fn open(sources: &mut SourceMap) -> capture::CaptureReader<std::io::BufReader<std::fs::File>> {
    let file = std::fs::File::open(Path::new(ROOT).join(STATIC)).expect("the vendored trial");
    let (reader, warnings) = capture::open(
        STATIC,
        std::io::BufReader::new(file),
        sources,
        OpenOptions::default(),
    )
    .expect("the trial opens");
    assert!(warnings.is_empty(), "{warnings:?}");
    reader
}

/// The largest distance of each compared joint from its Vicon point over
/// the trial, and the frames compared, for the skeleton `name` of
/// `std/cgm`.
fn errors(name: &str) -> Vec<(&'static str, &'static str, f64, usize)> {
    let compiled =
        skelc::cli::compile::compile_file(Path::new("std/cgm"), None).expect("std/cgm is shipped");
    assert!(
        compiled.diagnostics.is_empty(),
        "{:?}",
        compiled.diagnostics
    );
    let skeleton: &ir::Skeleton = compiled
        .program
        .skeletons
        .iter()
        .find(|s| s.name == name)
        .expect("the skeleton");
    let mut sources = compiled.sources.clone();
    let args = ParamArgs {
        param: Vec::new(),
        params: Some(Path::new(ROOT).join(SUBJECT)),
    };
    let inputs = read(&args, None, &mut sources).expect("the vendored subject");
    assert!(inputs.diagnostics.is_empty(), "{:?}", inputs.diagnostics);
    let gathered = inputs.values(&skeleton.params);
    assert!(
        gathered.diagnostics.is_empty(),
        "{:?}",
        gathered.diagnostics
    );

    // The rest pose (frame 1) settles the parameters' defaults; then every
    // frame is evaluated, in the capture's millimetres and axes.
    let options = Options {
        pose: PoseChoice::Frame(1),
        scene_unit: Unit::Mm,
        maya_up: MayaUp::Z,
        // `up = auto` finds the trial's Z: no rotation into Maya's Z up.
        capture_up: None,
    };
    let (posed, problems) = eval::evaluate(
        skeleton,
        open(&mut sources),
        &mut sources,
        &options,
        &gathered.values,
    );
    let posed = posed.unwrap_or_else(|| panic!("{name} builds: {problems:?}"));
    assert_eq!(posed.space.scale(), 1.0, "no conversion of units");
    let mut reader = open(&mut sources);
    let header = reader.header().clone();
    let mut evaluator = FrameEvaluator::new(skeleton, &[], &header, posed.space, &posed.params);
    let compared: Vec<(&'static str, &'static str, usize, usize)> = VICON
        .iter()
        .filter_map(|&(joint, point)| {
            let index = skeleton.joints.iter().position(|j| j.name == joint)?;
            let column = header
                .marker_index(point)
                .unwrap_or_else(|| panic!("the trial holds `{point}`"));
            Some((joint, point, index, column))
        })
        .collect();
    let mut worst = vec![(0.0f64, 0usize); compared.len()];
    let mut frame = Frame::default();
    let mut out = Evaluated::default();
    let mut frames = 0;
    while reader
        .next_frame(&mut frame, &mut sources)
        .expect("a clean row")
    {
        frames += 1;
        evaluator.evaluate(&frame, &mut out);
        for (k, &(_, _, index, column)) in compared.iter().enumerate() {
            let (Some(ours), Some(vicon)) = (out.joints[index], frame.positions[column]) else {
                continue;
            };
            worst[k].0 = worst[k].0.max(ours.distance(vicon));
            worst[k].1 += 1;
        }
    }
    assert_eq!(frames, 371, "the whole trial is read");
    compared
        .iter()
        .zip(worst)
        .map(|(&(joint, point, _, _), (error, n))| (joint, point, error, n))
        .collect()
}

fn assert_within_tolerance(name: &str, expected_joints: usize) {
    let errors = errors(name);
    assert_eq!(errors.len(), expected_joints, "{name}'s compared joints");
    let mut failed = Vec::new();
    for (joint, point, error, frames) in &errors {
        println!("{name}: {joint:<15} vs {point}: max {error:.6} mm over {frames} frames");
        // Every marker is present in every frame of the static trial.
        assert_eq!(*frames, 371, "{joint} was compared on every frame");
        if *error > TOLERANCE_MM {
            failed.push(format!("{joint} ({point}): {error:.6} mm"));
        }
    }
    assert!(
        failed.is_empty(),
        "farther than {TOLERANCE_MM} mm from Vicon: {failed:?}"
    );
}

#[test]
fn every_joint_of_cgm_is_at_vicons_point_on_every_frame_of_the_static_trial() {
    assert_within_tolerance("cgm", VICON.len());
}

#[test]
fn every_joint_of_cgm_lower_is_at_vicons_point_on_every_frame_of_the_static_trial() {
    // The pelvis, both hips, knees and ankles.
    assert_within_tolerance("cgm_lower", 7);
}
