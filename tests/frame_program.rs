//! The animate pass evaluates the rules as one flat program
//! (`skelc::eval::program`), each distinct subexpression once per frame;
//! the rest pose and every diagnostic use the rule trees
//! (`skelc::eval::rules::Evaluator`). These tests hold the two to the same
//! values, bit for bit, frame by frame: on a skeleton that uses every form
//! of the language, and on std skeletons over real captures, with markers
//! taken out of frames at random (so that `else` falls back and rules
//! fail) and markers moved onto others (so that frames, crosses, chords
//! and `collinear` degenerate).

mod eval_support;

use std::path::Path;

use glam::DVec3;
use skelc::capture::{self, Frame, FrameSource, OpenOptions, TrcReader};
use skelc::eval::frames::{Evaluated, FrameEvaluator};
use skelc::eval::params::ParamValues;
use skelc::eval::{self, MayaUp, Options, PoseChoice, PosedSkeleton};
use skelc::resolve::{self, ir, NoFiles};
use skelc::source::SourceMap;
use skelc::syntax::{self, ast::Unit};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Every form: each point, length, number, vector and frame form, `else`
/// of each type, lets used more than once, parameters.
const EVERY_FORM: &str = r#"
skeleton every_form {
    up = y
    param W: Length = 40mm
    param k: Number = 0.25
    let mid = avg(A, B)
    let f = frame(origin = mid, x = B - A, y = (C - A) else (D - A))
    let g = frame(origin = C, z = D - C, x = cross(A - C, B - C)) else frame(origin = A, y = B - A, z = E - A)
    let half = (dist(A, B) else dist(C, D)) / 2
    let n = (half / W) else k
    joint root = mid {
        joint level = collinear(A, B, at = C)
        joint raised = collinear(root, D, at = 10mm + C.up)
        joint mixed = lerp(A, E, n * sin(0.3) + cos(k) - sqrt(2) / 2)
        joint moved = offset(C, x = -half, z = W * 2)
        joint built = point(x = A.x, y = B.up, z = -C.z / 3)
        joint in_f = local(f, x = W, y = -half, z = 5mm)
        joint in_g = local(g, y = W) {
            joint knee = chord(D, toward = in_g, plane = E, depth = W)
        }
        joint back = chord(E, toward = root, plane = A, depth = -(W / 2))
        joint sum = root + cross(f.x, g.z) * W - (A - B) / 3 + f.y * half
        joint origin = g.origin + -(f.z) * half
        joint spare = F else E else avg(A, C)
        joint far = mid + (B - A) * (n else 2) / 4 - 0.5 * (D - C)
    }
}
"#;

const MARKERS: [&str; 6] = ["A", "B", "C", "D", "E", "F"];

/// A small deterministic generator (xorshift), so that a failure repeats.
struct Random(u64);

impl Random {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// What the comparison met: frames, and joint values known and not.
#[derive(Debug, Default)]
struct Seen {
    frames: usize,
    known: usize,
    failed: usize,
}

/// Compares the program with the rule trees on every frame of `reader`,
/// after `disturb` changed the frame. The extra points are the joints'
/// rules again and their `orient` points.
fn compare<R: FrameSource>(
    skeleton: &ir::Skeleton,
    posed: &PosedSkeleton,
    mut reader: R,
    sources: &mut SourceMap,
    mut disturb: impl FnMut(&mut Frame),
) -> Seen {
    let header = reader.header().clone();
    let points = eval_support::rules_and_orient_points(skeleton);
    let mut evaluator = FrameEvaluator::new(skeleton, &points, &header, posed.space, &posed.params);
    let mut frames = Vec::new();
    let mut frame = Frame::default();
    while reader.next_frame(&mut frame, sources).expect("a clean row") {
        disturb(&mut frame);
        frames.push(frame.clone());
    }
    // One frame at a time, as a single frame is evaluated, and all at
    // once, as the pass evaluates a batch: many runs of the program's
    // lanes, and a last one that is not full. Every seventh frame is not
    // wanted and keeps what its `Evaluated` held.
    let untouched = Evaluated {
        joints: vec![Some(DVec3::splat(-1.0))],
        points: Vec::new(),
    };
    let mut together = vec![untouched.clone(); frames.len()];
    let wanted = |f: &Frame| f.number % 7 != 0;
    evaluator.evaluate_frames(&frames, &mut together, wanted);
    let mut seen = Seen::default();
    let mut out = Evaluated::default();
    for (frame, batched) in frames.iter().zip(&together) {
        evaluator.evaluate(frame, &mut out);
        let expected = eval_support::by_rule_trees(
            skeleton,
            &points,
            &header,
            &evaluator,
            posed.space,
            &posed.params,
            frame,
        );
        assert_eq!(
            eval_support::bits(&out.joints),
            eval_support::bits(&expected.joints),
            "joints of frame {}",
            frame.number
        );
        assert_eq!(
            eval_support::bits(&out.points),
            eval_support::bits(&expected.points),
            "points of frame {}",
            frame.number
        );
        if wanted(frame) {
            assert_eq!(
                eval_support::bits(&batched.joints),
                eval_support::bits(&expected.joints),
                "batched {}",
                frame.number
            );
            assert_eq!(
                eval_support::bits(&batched.points),
                eval_support::bits(&expected.points),
                "batched {}",
                frame.number
            );
        } else {
            assert_eq!(batched, &untouched, "frame {} is not wanted", frame.number);
        }
        seen.frames += 1;
        seen.known += out.joints.iter().flatten().count();
        seen.failed += out.joints.iter().filter(|p| p.is_none()).count();
    }
    assert!(frames.len() > 2 * skelc::eval::program::LANES);
    seen
}

/// Takes each needed marker out of the frame with probability `gap`, and
/// with probability `collapse` moves it onto another marker.
fn disturber(seed: u64, gap: f64, collapse: f64) -> impl FnMut(&mut Frame) {
    let mut random = Random(seed);
    move |frame: &mut Frame| {
        let n = frame.positions.len();
        for i in 0..n {
            let roll = random.unit();
            if roll < gap {
                frame.positions[i] = None;
            } else if roll < gap + collapse {
                let other = (random.next() % n as u64) as usize;
                frame.positions[i] = frame.positions[other];
            }
        }
    }
}

#[test]
fn every_form_gives_the_rule_trees_values_bit_for_bit_with_gaps_and_degenerate_frames() {
    let mut sources = SourceMap::new();
    let file = sources.add("every_form.skel", EVERY_FORM);
    let (ast, syntax_errors) = syntax::parse(file, EVERY_FORM);
    assert!(syntax_errors.is_empty(), "{syntax_errors:?}");
    let (program, diagnostics) = resolve::resolve(&ast, &mut sources, &mut NoFiles);
    assert!(!diagnostics.iter().any(|d| d.is_error()), "{diagnostics:?}");
    let skeleton = &program.skeletons[0];
    // 400 frames of markers spread over a metre; frame 1 is the rest pose.
    let mut random = Random(0x5eed);
    let rows: Vec<eval_support::Row> = (1..=400)
        .map(|i| {
            let cells = MARKERS
                .iter()
                .map(|_| Some([0, 1, 2].map(|_| (random.unit() * 1000.0 - 500.0).round() / 4.0)))
                .collect();
            (i, (i - 1) as f64 / 100.0, cells)
        })
        .collect();
    let trc = eval_support::trc("mm", &MARKERS, &rows);
    let open = |sources: &mut SourceMap| {
        TrcReader::open("every_form.trc", std::io::Cursor::new(trc.clone()), sources)
            .expect("the capture opens")
            .0
    };
    let options = Options {
        pose: PoseChoice::Frame(1),
        scene_unit: Unit::Cm,
        maya_up: MayaUp::Z,
        capture_up: None,
    };
    let params = ParamValues::defaults(skeleton.params.len());
    let reader = open(&mut sources);
    let (posed, problems) = eval::evaluate(skeleton, reader, &mut sources, &options, &params);
    let posed = posed.unwrap_or_else(|| panic!("the rest pose builds: {problems:?}"));
    for (seed, gap, collapse) in [(1, 0.0, 0.0), (2, 0.2, 0.0), (3, 0.1, 0.15), (4, 0.4, 0.2)] {
        let seen = compare(
            skeleton,
            &posed,
            open(&mut sources),
            &mut sources,
            disturber(seed, gap, collapse),
        );
        assert_eq!(seen.frames, 400);
        assert!(seen.known > 0, "seed {seed}: {seen:?}");
        if gap > 0.0 {
            assert!(seen.failed > 0, "seed {seed} fails some joints: {seen:?}");
        }
    }
}

/// `std/NAME`'s skeleton `skeleton` built on the first complete frame of the
/// capture that `open` opens.
fn std_skeleton<R: FrameSource>(
    name: &str,
    skeleton: &str,
    params: impl Fn(&ir::Skeleton, &mut SourceMap) -> ParamValues,
    open: impl Fn(&mut SourceMap) -> R,
    seeds: &[(u64, f64, f64)],
) {
    let compiled = skelc::cli::compile::compile_file(Path::new(name), None).expect("shipped");
    let skeleton: &ir::Skeleton = compiled
        .program
        .skeletons
        .iter()
        .find(|s| s.name == skeleton)
        .expect("the skeleton");
    let mut sources = compiled.sources.clone();
    let values = params(skeleton, &mut sources);
    let options = Options {
        pose: PoseChoice::FirstComplete,
        scene_unit: Unit::Cm,
        maya_up: MayaUp::Y,
        capture_up: None,
    };
    let (posed, problems) = eval::evaluate(
        skeleton,
        open(&mut sources),
        &mut sources,
        &options,
        &values,
    );
    let posed = posed.unwrap_or_else(|| panic!("{name} builds: {problems:?}"));
    for &(seed, gap, collapse) in seeds {
        let seen = compare(
            skeleton,
            &posed,
            open(&mut sources),
            &mut sources,
            disturber(seed, gap, collapse),
        );
        assert!(seen.frames > 100, "{seen:?}");
        assert!(seen.known > 0, "{name}, seed {seed}: {seen:?}");
        if gap > 0.0 {
            assert!(seen.failed > 0, "{name}, seed {seed}: {seen:?}");
        }
    }
}

/// Opens the capture at `path` (from the repository's root) each time it
/// is called.
fn opener(
    path: &'static str,
) -> impl Fn(&mut SourceMap) -> capture::CaptureReader<std::io::BufReader<std::fs::File>> {
    move |sources: &mut SourceMap| {
        let file = std::fs::File::open(Path::new(ROOT).join(path)).expect("the capture");
        capture::open(
            path,
            std::io::BufReader::new(file),
            sources,
            OpenOptions::default(),
        )
        .expect("the trial opens")
        .0
    }
}

#[test]
fn std_cgm_gives_the_rule_trees_values_on_the_vicon_trial_with_gaps() {
    let open = opener("tests/data/c3d/pycgm_59993_Frame_Static.c3d");
    let params = |skeleton: &ir::Skeleton, sources: &mut SourceMap| {
        let args = skelc::cli::params::ParamArgs {
            param: Vec::new(),
            params: Some(Path::new(ROOT).join("tests/data/vsk/pycgm_59993_Frame_SM.vsk")),
        };
        let inputs = skelc::cli::params::read(&args, None, sources).expect("the subject");
        inputs.values(&skeleton.params).values
    };
    let seeds = [(7, 0.0, 0.0), (8, 0.05, 0.0), (9, 0.03, 0.03)];
    std_skeleton("std/cgm", "cgm", params, open, &seeds);
}

#[test]
fn std_human_gives_the_rule_trees_values_on_its_walking_trial_with_gaps() {
    let open = opener("examples/std-human/nimble_WeirdFormatTests_markers.trc");
    let params =
        |skeleton: &ir::Skeleton, _: &mut SourceMap| ParamValues::defaults(skeleton.params.len());
    let seeds = [(11, 0.0, 0.0), (12, 0.05, 0.0), (13, 0.02, 0.02)];
    std_skeleton("std/human", "human", params, open, &seeds);
}
