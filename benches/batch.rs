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
//! Each figure is the best of 3. The speed-up of the batch is the sum of
//! the single runs over the batch's time. The outputs of the batch are
//! checked to be the single runs', byte for byte.
//!
//! Run: `cargo bench --bench batch`. The captures (about 100 MB) are
//! generated once into the target's temporary folder.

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

/// A deterministic generator (64-bit LCG), seeded per capture.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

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

/// Best of 3 wall-clock runs, in seconds.
fn best_of_3(mut run: impl FnMut()) -> f64 {
    (0..3)
        .map(|_| {
            let start = Instant::now();
            run();
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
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

    let singles = best_of_3(|| {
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
    });
    let batch = |threads: usize| {
        let mut args = vec!["build", "rig.skel", "--animate", "--emit", "bvh", "--trc"];
        args.extend(captures.iter().map(String::as_str));
        args.extend(["-o", "batch/{stem}.bvh"]);
        best_of_3(|| skelc(&dir, &args, Some(threads)))
    };
    let one_thread = batch(1);
    let two_threads = batch(2);
    for name in &names {
        let single = std::fs::read(dir.join(format!("single/{name}.bvh"))).expect("single output");
        let batched = std::fs::read(dir.join(format!("batch/{name}.bvh"))).expect("batch output");
        assert!(single == batched, "{name}: the batch's BVH differs");
    }
    println!("sum of {CAPTURES} single runs:  {singles:7.3} s");
    println!(
        "batch, 1 thread:           {one_thread:7.3} s  ({:.2}x the single runs)",
        singles / one_thread
    );
    println!(
        "batch, 2 threads:          {two_threads:7.3} s  ({:.2}x the single runs, {:.2}x one thread)",
        singles / two_threads,
        one_thread / two_threads
    );
}
