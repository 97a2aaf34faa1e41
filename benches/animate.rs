//! `build --animate` of the std human on a generated capture of 100,000
//! frames x 60 markers, against `skelc markers` on the same file, in the
//! same run (the skelc binary as a process): BVH, MEL, JSON and USD as ratios
//! to `markers`, and the peak memory of each (max RSS of a child process,
//! from `wait4`), also on a capture ten times shorter, to show it does not
//! grow with the frames.
//!
//! The commands run in rounds, each round every command once, so that a
//! machine that slows down for a while slows all of them alike: the table
//! gives each command's best round and the median over the rounds of its
//! ratio to that round's `markers`.
//!
//! The capture is the std human's own walking trial
//! (`examples/std-human/nimble_WeirdFormatTests_markers.trc`, frames 60 to
//! 258, where every marker the human needs is present) played forwards
//! and backwards until it has 100,000 frames, with 60 of its 61 markers
//! (`LLatFoot`, which the human does not use, left out): a real motion at
//! a realistic size, written once into the target's temporary folder.
//!
//! Run: `cargo bench --bench animate`.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

const FRAMES: usize = 100_000;
const SKELC: &str = env!("CARGO_BIN_EXE_skelc");

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples/std-human")
        .join(name)
}

/// Writes the generated capture of `frames` frames to `path` (once).
fn generate(path: &Path, frames: usize) -> std::io::Result<()> {
    if path.exists() {
        return Ok(());
    }
    let source = std::fs::read_to_string(example("nimble_WeirdFormatTests_markers.trc"))?;
    let lines: Vec<&str> = source.lines().collect();
    let names: Vec<&str> = lines[3]
        .split('\t')
        .skip(2)
        .filter(|n| !n.is_empty())
        .collect();
    let dropped = names.iter().position(|n| *n == "LLatFoot");
    let kept: Vec<usize> = (0..names.len()).filter(|&i| Some(i) != dropped).collect();
    // Rows of frames 60..=258 (the data starts on line 7: Frame# 1).
    let rows: Vec<Vec<&str>> = lines[6..]
        .iter()
        .map(|l| l.split('\t').collect::<Vec<_>>())
        .filter(|cells| {
            cells[0]
                .parse::<usize>()
                .is_ok_and(|n| (60..=258).contains(&n))
        })
        .collect();
    let partial = path.with_extension("partial");
    let mut out = BufWriter::with_capacity(1 << 20, File::create(&partial)?);
    let file = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("walk.trc");
    writeln!(out, "PathFileType\t4\t(X/Y/Z)\t{file}")?;
    writeln!(out, "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames")?;
    writeln!(
        out,
        "100.00\t100.00\t{frames}\t{}\tm\t100.00\t1\t{frames}",
        kept.len()
    )?;
    write!(out, "Frame#\tTime")?;
    for &m in &kept {
        write!(out, "\t{}\t\t", names[m])?;
    }
    writeln!(out)?;
    write!(out, "\t")?;
    for k in 1..=kept.len() {
        write!(out, "\tX{k}\tY{k}\tZ{k}")?;
    }
    writeln!(out, "\n")?;
    let period = 2 * (rows.len() - 1);
    for frame in 0..frames {
        // Forwards, then backwards: the motion never jumps.
        let phase = frame % period;
        let row = &rows[if phase < rows.len() {
            phase
        } else {
            period - phase
        }];
        write!(out, "{}\t{:.2}", frame + 1, frame as f64 / 100.0)?;
        for &m in &kept {
            for axis in 0..3 {
                write!(out, "\t{}", row[2 + 3 * m + axis])?;
            }
        }
        writeln!(out)?;
    }
    out.flush()?;
    drop(out);
    std::fs::rename(partial, path)
}

/// The arguments of each measured command on `capture`, writing into
/// `dir`.
fn commands(capture: &Path, dir: &Path) -> Vec<(&'static str, Vec<String>)> {
    let capture = capture.display().to_string();
    let skeleton = example("human.skel").display().to_string();
    let build = |emit: &str| {
        vec![
            "build".to_string(),
            skeleton.clone(),
            "--trc".to_string(),
            capture.clone(),
            "--frame".to_string(),
            "1".to_string(),
            "--animate".to_string(),
            "--emit".to_string(),
            emit.to_string(),
            "-o".to_string(),
            dir.join(format!("walk.{emit}")).display().to_string(),
        ]
    };
    vec![
        ("markers", vec!["markers".to_string(), capture.clone()]),
        ("bvh", build("bvh")),
        ("mel", build("mel")),
        ("json", build("json")),
        ("usda", build("usda")),
    ]
}

/// Runs skelc with `args` (stdout and stderr discarded) and returns its
/// wall time in seconds and its own peak RSS in MB.
// The child is reaped by `wait4` below, which clippy cannot see.
#[allow(clippy::zombie_processes)]
fn run(args: &[String]) -> (f64, f64) {
    let start = Instant::now();
    let child = Command::new(SKELC)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("run skelc");
    let mut status = 0;
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: wait4 only writes into the two values we pass, for our child.
    let waited = unsafe { libc::wait4(child.id() as libc::pid_t, &mut status, 0, &mut usage) };
    let seconds = start.elapsed().as_secs_f64();
    assert!(
        waited > 0 && libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "skelc {args:?} failed"
    );
    (seconds, usage.ru_maxrss as f64 / 1024.0)
}

fn main() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let big = dir.join(format!("animate_bench_{FRAMES}.trc"));
    let small = dir.join(format!("animate_bench_{}.trc", FRAMES / 10));
    generate(&big, FRAMES).expect("generate the bench capture");
    generate(&small, FRAMES / 10).expect("generate the short bench capture");
    let megabytes = std::fs::metadata(&big).expect("bench file").len() as f64 / 1e6;
    println!(
        "capture: {} ({megabytes:.1} MB, {FRAMES} frames x 60 markers)",
        big.display()
    );
    // Warm the page cache.
    run(&commands(&big, &dir)[0].1);
    const ROUNDS: usize = 7;
    let measured = commands(&big, &dir);
    // Per command: its wall time in each round, and its peak RSS.
    let mut times = vec![Vec::new(); measured.len()];
    let mut peaks = vec![0.0f64; measured.len()];
    for _ in 0..ROUNDS {
        for (k, (_, args)) in measured.iter().enumerate() {
            let (t, p) = run(args);
            times[k].push(t);
            peaks[k] = peaks[k].max(p);
        }
    }
    let median = |mut values: Vec<f64>| {
        values.sort_by(f64::total_cmp);
        values[values.len() / 2]
    };
    let best = |values: &[f64]| values.iter().copied().fold(f64::INFINITY, f64::min);
    let markers = best(&times[0]);
    println!(
        "| command | wall (best of {ROUNDS}) | best / best markers | median of the rounds' ratios | peak RSS | output |"
    );
    println!("|---|---|---|---|---|---|");
    for (k, (name, _)) in measured.iter().enumerate() {
        let label = if *name == "markers" {
            "`skelc markers`".to_string()
        } else {
            format!("`build --animate --emit {name}`")
        };
        let ratios: Vec<f64> = times[k].iter().zip(&times[0]).map(|(t, m)| t / m).collect();
        let size = match *name {
            "markers" => String::new(),
            emit => std::fs::metadata(dir.join(format!("walk.{emit}")))
                .map_or(String::new(), |m| format!("{:.1} MB", m.len() as f64 / 1e6)),
        };
        println!(
            "| {label} | {:.3} s | {:.2} | {:.2} | {:.1} MB | {size} |",
            best(&times[k]),
            best(&times[k]) / markers,
            median(ratios),
            peaks[k],
        );
    }
    let small_peaks: Vec<String> = commands(&small, &dir)
        .iter()
        .map(|(name, args)| format!("{name} {:.1} MB", run(args).1))
        .collect();
    println!(
        "peak RSS on {} frames: {}",
        FRAMES / 10,
        small_peaks.join(", ")
    );
    for emit in ["bvh", "mel", "json", "usda"] {
        let _ = std::fs::remove_file(dir.join(format!("walk.{emit}")));
    }
}
