//! How long the static check of a large skeleton takes, and how it grows.
//!
//! Generates skeletons of 10,000 and 20,000 joints (limbs of 40-joint
//! chains below earlier joints, every rule form, joints using other joints,
//! depth far below the parser's limits) and times, best of several runs:
//!
//! - in process: parsing the text, resolving the tree, and both together;
//! - the release `skelc check FILE` binary, as process wall time (start,
//!   read, parse, resolve, render, exit).
//!
//! Also `skelc check std/cgm`, the std file of the joint-centre language
//! (target: under 20 ms).
//!
//! Run with `cargo bench --bench check`. Prints the figures and the 20k/10k
//! ratios (2.0 is linear). The target (issue 2): `skelc check` under 100 ms
//! for 10,000 joints, growing no worse than linearly. Figures go to
//! `docs/performance.md`.
//!
//! Each size is generated in two layouts (see [`Layout`]): fully indented,
//! as `skelc fmt` writes it, and with indentation capped at eight levels.
//!
//! `SKELC_BENCH_WRITE_ONLY=DIR` only writes the generated files
//! (`compact_10000.skel`, `formatted_20000.skel`, ...) into DIR, for profiling the binary on them (e.g.
//! under `valgrind --tool=callgrind`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use skelc::resolve::{self, NoFiles};
use skelc::source::SourceMap;

/// Runs per figure; the best is kept, since other load only adds time.
const RUNS: usize = 9;
const SIZES: [usize; 2] = [10_000, 20_000];

#[path = "common/skeleton.rs"]
mod skeleton;
use skeleton::{generate, Layout};

fn best(mut run: impl FnMut() -> Duration) -> Duration {
    (0..RUNS).map(|_| run()).min().unwrap_or_default()
}

fn ms(d: Duration) -> String {
    format!("{:.2} ms", d.as_secs_f64() * 1000.0)
}

fn ratio(small: Duration, large: Duration) -> f64 {
    large.as_secs_f64() / small.as_secs_f64().max(1e-9)
}

struct Figures {
    joints: usize,
    parse: Duration,
    resolve: Duration,
    parse_and_resolve: Duration,
    binary: Duration,
}

fn measure(joints: usize, text: &str, path: &Path, binary: &Path) -> Figures {
    let parse = best(|| {
        let mut sources = SourceMap::new();
        let file = sources.add("generated.skel", text);
        let start = Instant::now();
        let (tree, diagnostics) = skelc::syntax::parse(file, text);
        let elapsed = start.elapsed();
        assert!(diagnostics.is_empty(), "the generated text parses");
        drop(tree);
        elapsed
    });
    let resolve = best(|| {
        let mut sources = SourceMap::new();
        let file = sources.add("generated.skel", text);
        let (tree, _) = skelc::syntax::parse(file, text);
        let start = Instant::now();
        let (program, _) = resolve::resolve(&tree, &mut sources, &mut NoFiles);
        let elapsed = start.elapsed();
        assert_eq!(
            program.skeletons.first().map(|s| s.joints.len()),
            Some(joints)
        );
        elapsed
    });
    let parse_and_resolve = best(|| {
        let mut sources = SourceMap::new();
        let file = sources.add("generated.skel", text);
        let start = Instant::now();
        let (tree, _) = skelc::syntax::parse(file, text);
        let (program, diagnostics) = resolve::resolve(&tree, &mut sources, &mut NoFiles);
        let elapsed = start.elapsed();
        assert!(
            diagnostics.is_empty(),
            "{}",
            diagnostics
                .iter()
                .map(|d| d.message.clone())
                .collect::<Vec<_>>()
                .join("\n")
        );
        assert_eq!(program.skeletons.len(), 1);
        elapsed
    });
    let binary = best(|| {
        let start = Instant::now();
        let output = Command::new(binary)
            .arg("check")
            .arg(path)
            .output()
            .expect("run skelc");
        let elapsed = start.elapsed();
        assert!(
            output.status.success(),
            "skelc check failed: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        elapsed
    });
    Figures {
        joints,
        parse,
        resolve,
        parse_and_resolve,
        binary,
    }
}

fn main() {
    let layouts = [
        ("compact", Layout::Compact),
        ("formatted", Layout::Formatted),
    ];
    if let Some(dir) = std::env::var_os("SKELC_BENCH_WRITE_ONLY") {
        for (layout_name, layout) in layouts {
            for joints in SIZES {
                let path = PathBuf::from(&dir).join(format!("{layout_name}_{joints}.skel"));
                std::fs::write(&path, generate(joints, layout))
                    .expect("write the generated skeleton");
                println!("wrote {}", path.display());
            }
        }
        return;
    }
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let binary = PathBuf::from(env!("CARGO_BIN_EXE_skelc"));
    let mut report = String::new();
    for (layout_name, layout) in layouts {
        let mut figures = Vec::new();
        for joints in SIZES {
            let text = generate(joints, layout);
            let path = dir.join(format!("{layout_name}_{joints}.skel"));
            std::fs::write(&path, &text).expect("write the generated skeleton");
            let f = measure(joints, &text, &path, &binary);
            let _ = writeln!(
                report,
                "{layout_name}, {} joints ({:.1} MB): parse {}, resolve {}, parse+resolve {}, `skelc check` {}",
                f.joints,
                text.len() as f64 / 1e6,
                ms(f.parse),
                ms(f.resolve),
                ms(f.parse_and_resolve),
                ms(f.binary)
            );
            figures.push(f);
        }
        if let [small, large] = figures.as_slice() {
            let _ = writeln!(
                report,
                "{layout_name}, 20k/10k ratio: parse {:.2}, resolve {:.2}, parse+resolve {:.2}, `skelc check` {:.2}",
                ratio(small.parse, large.parse),
                ratio(small.resolve, large.resolve),
                ratio(small.parse_and_resolve, large.parse_and_resolve),
                ratio(small.binary, large.binary)
            );
        }
    }
    // The std Conventional Gait Model: a small file, but every form of the
    // joint-centre language (`param`, `let`, `frame`, `local`, `chord`).
    let cgm = best(|| {
        let start = Instant::now();
        let output = Command::new(&binary)
            .args(["check", "std/cgm"])
            .output()
            .expect("run skelc");
        let elapsed = start.elapsed();
        assert!(
            output.status.success(),
            "skelc check std/cgm failed: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        elapsed
    });
    let _ = writeln!(report, "`skelc check std/cgm`: {}", ms(cgm));
    print!("{report}");
}
