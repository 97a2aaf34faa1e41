//! `build --mean` over the whole generated capture (100,000 frames x 60
//! markers, shared with `trc_read` through `common`), against reading the
//! capture alone, in the same run, best of 3 each; and the peak memory of
//! both (a child process each, max RSS from `getrusage`), also on a
//! capture ten times shorter, to show it does not grow with the frames.
//!
//! The skeleton is built in code (every rule form over the 60 markers),
//! so the figure is the eval stage's, not the front end's.
//!
//! Run: `cargo bench --bench build`.

mod common;

use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::{best_of_3, FRAMES, MARKERS};
use skelc::capture::{Frame, TrcReader};
use skelc::eval::{self, MayaUp, Options, PoseChoice};
use skelc::resolve::ir::{Height, Joint, JointId, Length, Point, Skeleton};
use skelc::source::{SourceMap, Span};
use skelc::syntax::ast::{Axis, Unit};

const READ_BUFFER_BYTES: usize = 256 * 1024;

fn skeleton(sources: &mut SourceMap) -> Skeleton {
    let span = Span::new(sources.add("bench.skel", " "), 0..1);
    let m = |i: usize| Point::Marker {
        name: format!("M{:02}", i % MARKERS),
        span,
    };
    let j = |i: u32| Point::Joint {
        joint: JointId(i),
        span,
    };
    let mut rules = vec![Point::Avg {
        points: (0..4).map(m).collect(),
        span,
    }];
    // A chain of 30 joints cycling through the rule forms and every marker.
    for k in 1..30usize {
        let rule = match k % 5 {
            0 => Point::Avg {
                points: vec![m(2 * k), m(2 * k + 1)],
                span,
            },
            1 => Point::Collinear {
                a: Box::new(j(0)),
                b: Box::new(m(2 * k)),
                at: Height::Point(Box::new(m(2 * k + 1))),
                span,
            },
            2 => Point::Lerp {
                a: Box::new(m(2 * k)),
                b: Box::new(m(2 * k + 1)),
                t: skelc::resolve::ir::Number::Literal { value: 0.15, span },
                span,
            },
            3 => Point::Offset {
                point: Box::new(m(2 * k)),
                by: [
                    Some(Length::Literal {
                        millimetres: 10.0,
                        span,
                    }),
                    None,
                    None,
                ],
                span,
            },
            _ => Point::Else {
                first: Box::new(m(2 * k)),
                fallback: Box::new(m(2 * k + 1)),
                span,
            },
        };
        rules.push(rule);
    }
    let n = rules.len();
    let joints = rules
        .into_iter()
        .enumerate()
        .map(|(i, rule)| Joint {
            name: format!("j{i}"),
            name_span: span,
            parent: (i > 0).then(|| JointId(i as u32 - 1)),
            children: if i + 1 < n {
                vec![JointId(i as u32 + 1)]
            } else {
                vec![]
            },
            rule,
            docs: Vec::new(),
            orient: Default::default(),
        })
        .collect();
    Skeleton {
        name: "bench".into(),
        name_span: span,
        docs: Vec::new(),
        up: Axis::Y,
        up_auto: false,
        up_span: None,
        markerset: None,
        joints,
        eval_order: (0..n as u32).map(JointId).collect(),
        order: (0..n as u32)
            .map(|j| skelc::resolve::ir::Step::Joint(JointId(j)))
            .collect(),
        allowed_lints: Vec::new(),
        params: Vec::new(),
        lets: Vec::new(),
    }
}

fn open(path: &Path, sources: &mut SourceMap) -> TrcReader<BufReader<File>> {
    let input = BufReader::with_capacity(READ_BUFFER_BYTES, File::open(path).expect("bench file"));
    TrcReader::open("bench.trc", input, sources)
        .expect("bench header")
        .0
}

/// `build --mean 1..N` in process: the eval stage over the reader.
fn build_mean(path: &Path, frames: usize) -> f64 {
    let mut sources = SourceMap::new();
    let skeleton = skeleton(&mut sources);
    let reader = open(path, &mut sources);
    let options = Options {
        pose: PoseChoice::Mean {
            first: 1,
            last: frames as i64,
        },
        scene_unit: Unit::Cm,
        maya_up: MayaUp::Y,
        capture_up: None,
    };
    let params = eval::params::ParamValues::defaults(skeleton.params.len());
    let (posed, diagnostics) = eval::evaluate(&skeleton, reader, &mut sources, &options, &params);
    let posed = posed.unwrap_or_else(|| panic!("the bench build failed: {diagnostics:?}"));
    let text = skelc::emit::mel::mel(&posed, &Default::default()).expect("mel");
    text.len() as f64 + posed.joints.iter().map(|j| j.position.x).sum::<f64>()
}

/// Reading alone: every row through the reader, nothing else.
fn read_only(path: &Path) -> f64 {
    let mut sources = SourceMap::new();
    let mut reader = open(path, &mut sources);
    let mut frame = Frame::default();
    let mut sum = 0.0;
    while reader
        .next_frame(&mut frame, &mut sources)
        .expect("bench row")
    {
        sum += frame.time;
    }
    sum
}

/// Runs this benchmark binary as a child doing one task, and returns that
/// child's own peak RSS in MB (`wait4` reports each child's usage alone).
// The child is reaped by `wait4` below, which clippy cannot see.
#[allow(clippy::zombie_processes)]
fn child_peak_mb(task: &str, path: &Path, frames: usize) -> f64 {
    let child = Command::new(std::env::current_exe().expect("bench binary"))
        .args(["--child", task])
        .arg(path)
        .arg(frames.to_string())
        .spawn()
        .expect("run the child");
    let mut status = 0;
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: wait4 only writes into the two values we pass, for our child.
    let waited = unsafe { libc::wait4(child.id() as libc::pid_t, &mut status, 0, &mut usage) };
    assert!(
        waited > 0 && libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "the child {task} failed"
    );
    usage.ru_maxrss as f64 / 1024.0
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let [_, flag, task, path, frames] = args.as_slice() {
        if flag == "--child" {
            let frames: usize = frames.parse().expect("frames");
            let path = PathBuf::from(path);
            std::hint::black_box(match task.as_str() {
                "build" => build_mean(&path, frames),
                _ => read_only(&path),
            });
            return;
        }
    }
    let (big, small, _) = common::prepare_captures();

    // Warm the page cache.
    read_only(&big);
    let read = best_of_3(|| read_only(&big));
    let build = best_of_3(|| build_mean(&big, FRAMES));
    println!("read the capture alone:       {read:.3} s");
    println!("build --mean 1..{FRAMES}:     {build:.3} s");
    println!("ratio build / read:           {:.3}", build / read);

    let read_small = child_peak_mb("read", &small, FRAMES / 10);
    let build_small = child_peak_mb("build", &small, FRAMES / 10);
    let read_big = child_peak_mb("read", &big, FRAMES);
    let build_big = child_peak_mb("build", &big, FRAMES);
    println!(
        "peak RSS: read {read_small:.1} MB, build {build_small:.1} MB on {} frames; read {read_big:.1} MB, build {build_big:.1} MB on {FRAMES} frames",
        FRAMES / 10
    );
}
