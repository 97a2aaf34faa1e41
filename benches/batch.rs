//! A batch build against the same captures built one process at a time:
//! 100 generated captures of 3,000 frames each (10 markers of a walking
//! figure, each capture with its own noise), `skelc build --animate --emit
//! bvh`, with the release binary, in the same run:
//!
//! - the sum of 100 single runs (`skelc build rig.skel --trc take_K.trc -o
//!   single/take_K.bvh`, one after the other);
//! - one batch on one thread (`RAYON_NUM_THREADS=1`: what a batch saves by
//!   compiling the skeleton once and starting one process);
//! - one batch on two threads (`RAYON_NUM_THREADS=2`, the machine's cores).
//!
//! Each figure (wall time, and the CPU time of the processes) is the best
//! of 5 rounds (each round runs all three, so
//! that other load weighs on them alike). The speed-up of the batch is the sum of
//! the single runs over the batch's time. The outputs of the batch are
//! checked to be the single runs', byte for byte.
//!
//! Run: `cargo bench --bench batch`. The captures (about 100 MB) are
//! generated once into the target's temporary folder.

mod common;

use common::Lcg;
use std::fmt::Write as _;
use std::io::{BufWriter, Write as _};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const CAPTURES: usize = 100;
const FRAMES: usize = 3_000;
const RATE: f64 = 100.0;

const MARKERS: [&str; 10] = [
    "LASI", "RASI", "LKNE", "RKNE", "LANK", "RANK", "C7", "LSHO", "RSHO", "HEAD",
];

const RIG: &str = "markerset walker { LASI RASI LKNE RKNE LANK RANK C7 LSHO RSHO HEAD }

skeleton walker : walker {
    joint root = avg(LASI, RASI) {
        joint left_hip = LASI {
            joint left_knee = LKNE {
                joint left_ankle = LANK
            }
        }
        joint right_hip = RASI {
            joint right_knee = RKNE {
                joint right_ankle = RANK
            }
        }
        joint neck = C7 {
            joint head = HEAD
            joint left_shoulder = LSHO
            joint right_shoulder = RSHO
        }
    }
}
";

/// The markers of a figure walking along x (Y up, mm) at time `t`: the
/// legs swing, the body bobs, and every marker jitters by up to 1 mm.
fn pose(t: f64, random: &mut Lcg) -> [[f64; 3]; 10] {
    let phase = 2.0 * std::f64::consts::PI * t;
    let x = 1200.0 * t;
    let bob = 15.0 * (2.0 * phase).sin();
    let swing = 250.0 * phase.sin();
    let lift = 60.0 * phase.cos().max(0.0);
    let mut p = [
        [x, 950.0 + bob, 120.0],                   // LASI
        [x, 950.0 + bob, -120.0],                  // RASI
        [x + swing * 0.5, 520.0 + bob, 110.0],     // LKNE
        [x - swing * 0.5, 520.0 + bob, -110.0],    // RKNE
        [x + swing, 90.0 + lift, 100.0],           // LANK
        [x - swing, 90.0 + (60.0 - lift), -100.0], // RANK
        [x - 40.0, 1450.0 + bob, 0.0],             // C7
        [x, 1400.0 + bob, 190.0],                  // LSHO
        [x, 1400.0 + bob, -190.0],                 // RSHO
        [x + 20.0, 1650.0 + bob, 0.0],             // HEAD
    ];
    for marker in &mut p {
        for c in marker.iter_mut() {
            *c += random.next() - 0.5;
        }
    }
    p
}

fn generate(path: &Path, seed: u64) -> std::io::Result<()> {
    if path.exists() {
        return Ok(());
    }
    let partial = path.with_extension("partial");
    let mut out = BufWriter::new(std::fs::File::create(&partial)?);
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("take.trc");
    writeln!(out, "PathFileType\t4\t(X/Y/Z)\t{name}")?;
    writeln!(out, "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames")?;
    writeln!(
        out,
        "{RATE:.2}\t{RATE:.2}\t{FRAMES}\t{}\tmm\t{RATE:.2}\t1\t{FRAMES}",
        MARKERS.len()
    )?;
    let mut names = String::from("Frame#\tTime");
    let mut axes = String::from("\t");
    for (m, marker) in MARKERS.iter().enumerate() {
        let _ = write!(names, "\t{marker}\t\t");
        let _ = write!(axes, "\tX{0}\tY{0}\tZ{0}", m + 1);
    }
    writeln!(out, "{names}\n{axes}\n")?;
    let mut random = Lcg(seed);
    for frame in 0..FRAMES {
        let t = frame as f64 / RATE;
        write!(out, "{}\t{t:.4}", frame + 1)?;
        for marker in pose(t, &mut random) {
            write!(
                out,
                "\t{:.3}\t{:.3}\t{:.3}",
                marker[0], marker[1], marker[2]
            )?;
        }
        writeln!(out)?;
    }
    out.flush()?;
    drop(out);
    std::fs::rename(partial, path)
}

fn skelc(dir: &Path, args: &[&str], threads: Option<usize>) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_skelc"));
    command.args(args).current_dir(dir);
    if let Some(n) = threads {
        command.env("RAYON_NUM_THREADS", n.to_string());
    }
    let output = command.output().expect("skelc runs");
    assert!(
        output.status.success(),
        "skelc {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&output.stderr)
    );
}

/// Rounds of measurements; the best of each figure is kept.
const ROUNDS: usize = 5;

/// The CPU time (user and system, seconds) of every child process
/// waited for so far.
fn children_cpu() -> f64 {
    // SAFETY: `getrusage` fills the struct it is given and nothing else.
    let usage = unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage);
        usage
    };
    let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 / 1e6;
    seconds(usage.ru_utime) + seconds(usage.ru_stime)
}

/// One run: its wall-clock time and the CPU time of the processes it ran,
/// in seconds.
fn timed(run: impl FnOnce()) -> [f64; 2] {
    let cpu = children_cpu();
    let start = Instant::now();
    run();
    [start.elapsed().as_secs_f64(), children_cpu() - cpu]
}

/// The machine's load average over the last minute (`/proc/loadavg`).
fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|l| l.split_whitespace().next().map(String::from))
        .unwrap_or_else(|| "?".into())
}

fn main() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("batch_bench");
    let takes = dir.join("takes");
    std::fs::create_dir_all(&takes).expect("the bench folder");
    for sub in ["single", "batch"] {
        let _ = std::fs::remove_dir_all(dir.join(sub));
        std::fs::create_dir_all(dir.join(sub)).expect("an output folder");
    }
    std::fs::write(dir.join("rig.skel"), RIG).expect("the skeleton");
    let names: Vec<String> = (0..CAPTURES).map(|k| format!("take_{k:03}")).collect();
    for (k, name) in names.iter().enumerate() {
        generate(&takes.join(format!("{name}.trc")), 0x5EED + k as u64)
            .expect("generate a capture");
    }
    let captures: Vec<String> = names.iter().map(|n| format!("takes/{n}.trc")).collect();
    let megabytes: u64 = captures
        .iter()
        .map(|c| std::fs::metadata(dir.join(c)).map_or(0, |m| m.len()))
        .sum::<u64>()
        / 1_000_000;
    println!(
        "{CAPTURES} captures of {FRAMES} frames x {} markers ({megabytes} MB), build --animate --emit bvh",
        MARKERS.len()
    );

    let singles = || {
        for (capture, name) in captures.iter().zip(&names) {
            let output = format!("single/{name}.bvh");
            skelc(
                &dir,
                &[
                    "build",
                    "rig.skel",
                    "--trc",
                    capture,
                    "--animate",
                    "--emit",
                    "bvh",
                    "-o",
                    &output,
                ],
                None,
            );
        }
    };
    let batch = |threads: usize| {
        let mut args = vec!["build", "rig.skel", "--animate", "--emit", "bvh", "--trc"];
        args.extend(captures.iter().map(String::as_str));
        args.extend(["-o", "batch/{stem}.bvh"]);
        skelc(&dir, &args, Some(threads));
    };
    // Rounds of the three, so that other load on the machine weighs on
    // each figure alike; the best wall time and the least CPU time of each
    // are kept.
    let load_before = load();
    let mut best = [[f64::INFINITY; 2]; 3];
    for _ in 0..ROUNDS {
        let runs = [timed(singles), timed(|| batch(1)), timed(|| batch(2))];
        for (best, run) in best.iter_mut().zip(runs) {
            best[0] = best[0].min(run[0]);
            best[1] = best[1].min(run[1]);
        }
    }
    let [singles, one_thread, two_threads] = best;
    for name in &names {
        let single = std::fs::read(dir.join(format!("single/{name}.bvh"))).expect("single output");
        let batched = std::fs::read(dir.join(format!("batch/{name}.bvh"))).expect("batch output");
        assert!(single == batched, "{name}: the batch's BVH differs");
    }
    println!(
        "load average (1 min) {load_before} before, {} after, on {} cores",
        load(),
        std::thread::available_parallelism().map_or(0, |n| n.get())
    );
    println!("                           wall       CPU");
    let line = |what: &str, [wall, cpu]: [f64; 2]| {
        println!(
            "{what:<26} {wall:7.3} s  {cpu:7.3} s   speed-up {:.2}x (wall), {:.2}x (CPU)",
            singles[0] / wall,
            singles[1] / cpu
        );
    };
    line("sum of the single runs", singles);
    line("batch, 1 thread", one_thread);
    line("batch, 2 threads", two_threads);
    println!(
        "2 threads against 1: {:.2}x (wall)",
        one_thread[0] / two_threads[0]
    );
}
