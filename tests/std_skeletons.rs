//! The std skeletons against the real captures of their protocols.
//!
//! Every example in `examples/std-*/` is run through the real binary
//! exactly as its README says. Each run must report no errors and exactly
//! the warnings listed below (each one caused by a real property of the
//! capture), must write the committed `.mel` byte for byte, and its pose
//! (`--emit json`) must be anatomically sane: head above root above ankles,
//! left joints left of the body's midline and right joints right of it,
//! every bone between 1 cm and 1 m, and both arms and both legs within 15%
//! of each other's length. Every std file must also pass
//! `skelc check --deny warnings` with no output at all.
//!
//! The README's animated builds (`--animate ... --emit bvh`) write the
//! committed `.bvh` files the same way, and must give no `degenerate_orient`
//! and no `bone_stretch`; so must every std skeleton animated over the
//! whole of its own capture.
//!
//! After an intended change of the output, regenerate the committed `.mel`
//! and `.bvh` files with `SKELC_BLESS=1 cargo test --test std_skeletons` and review
//! the diff.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SKELC: &str = env!("CARGO_BIN_EXE_skelc");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// One example run: the `.mel` it writes, and every warning the capture
/// causes (`short` format without the location, in report order).
struct Run {
    mel: &'static str,
    /// The std skeleton it builds (through `extends`).
    base: &'static str,
    /// Why each warning is expected is written beside it.
    warnings: &'static [&'static str],
}

struct Example {
    dir: &'static str,
    /// The real capture, as named in `tests/data/trc/`.
    capture: &'static str,
    runs: &'static [Run],
}

const EXAMPLES: &[Example] = &[
    Example {
        dir: "std-human",
        capture: "nimble_WeirdFormatTests_markers.trc",
        runs: &[
            Run {
                mel: "human.mel",
                base: "human",
                warnings: &[
                    // The capture labels its time column `Times`.
                    "warning[W0302]: the capture's time column is labelled `Times` instead of `Time`",
                    // LWRA is written as 0, 0, 0 in frames 1 to 29; frame 60
                    // is clean, and `else LWRB` covers empty cells.
                    "warning[W0402]: marker `LWRA` has gaps in 29 of the 60 frames read from `nimble_WeirdFormatTests_markers.trc`",
                ],
            },
            Run {
                mel: "one_arm.mel",
                base: "one_arm",
                // Without the left arm, LWRA is not needed.
                warnings: &[
                    // The capture labels its time column `Times`.
                    "warning[W0302]: the capture's time column is labelled `Times` instead of `Time`",
                ],
            },
            Run {
                mel: "human.bvh",
                base: "human",
                // LWRA has no gap in 60..110.
                warnings: &[
                    "warning[W0302]: the capture's time column is labelled `Times` instead of `Time`",
                ],
            },
            Run {
                mel: "one_arm.bvh",
                base: "one_arm",
                warnings: &[
                    "warning[W0302]: the capture's time column is labelled `Times` instead of `Time`",
                ],
            },
        ],
    },
    Example {
        dir: "std-gait2354",
        capture: "osm_Gait2354_subject01_walk1.trc",
        runs: &[
            Run {
                mel: "human_gait2354.mel",
                base: "human_gait2354",
                warnings: &[],
            },
            Run {
                mel: "human_gait2354.bvh",
                base: "human_gait2354",
                // Its times are rounded to the millisecond (steps of 16 and
                // 17 ms at 60 Hz): a regular rate, no W0412.
                warnings: &[],
            },
        ],
    },
    Example {
        dir: "std-rajagopal",
        capture: "osm_Rajagopal_motion_capture_walk.trc",
        runs: &[
            Run {
                mel: "human_rajagopal.mel",
                base: "human_rajagopal",
                warnings: &[],
            },
            Run {
                mel: "human_rajagopal.bvh",
                base: "human_rajagopal",
                warnings: &[],
            },
        ],
    },
    Example {
        dir: "std-pose2sim",
        capture: "p2s_Standing_for_Scaling.trc",
        runs: &[
            Run {
                mel: "human_pose2sim.mel",
                base: "human_pose2sim",
                warnings: &[],
            },
            Run {
                mel: "human_pose2sim.bvh",
                base: "human_pose2sim",
                // The motion pass reads the whole capture: its header's
                // frame count is wrong (50 for 25 rows).
                warnings: &["warning[W0301]: the header declares 50 frames but the capture has 25 rows"],
            },
        ],
    },
];

/// The joints of the paper's simple human and their parents: the tree of
/// `std/human`, and of every variant of it for another protocol.
const HUMAN_TREE: &[(&str, Option<&str>)] = &[
    ("root", None),
    ("back1", Some("root")),
    ("back2", Some("back1")),
    ("throat", Some("back2")),
    ("head", Some("throat")),
    ("left_shoulder", Some("throat")),
    ("left_elbow", Some("left_shoulder")),
    ("left_wrist", Some("left_elbow")),
    ("right_shoulder", Some("throat")),
    ("right_elbow", Some("right_shoulder")),
    ("right_wrist", Some("right_elbow")),
    ("left_crotch", Some("root")),
    ("left_knee", Some("left_crotch")),
    ("left_ankle", Some("left_knee")),
    ("left_toe", Some("left_ankle")),
    ("right_crotch", Some("root")),
    ("right_knee", Some("right_crotch")),
    ("right_ankle", Some("right_knee")),
    ("right_toe", Some("right_ankle")),
];

fn example_dir(example: &Example) -> PathBuf {
    Path::new(ROOT).join("examples").join(example.dir)
}

fn skelc(dir: &Path, args: &[String]) -> Output {
    Command::new(SKELC)
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("the skelc binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The `skelc build` command lines of an example's README (`$ skelc ...`
/// in its console block), as arguments.
fn readme_builds(example: &Example) -> Vec<Vec<String>> {
    let readme = std::fs::read_to_string(example_dir(example).join("README.md"))
        .expect("every example has a README.md");
    let builds: Vec<Vec<String>> = readme
        .lines()
        .filter_map(|line| line.trim().strip_prefix("$ skelc "))
        .map(|args| args.split_whitespace().map(str::to_string).collect())
        .collect();
    assert!(
        !builds.is_empty(),
        "{}: README has no skelc command",
        example.dir
    );
    builds
}

/// The value after `-o` in a command line.
fn output_of(args: &[String]) -> &str {
    let at = args
        .iter()
        .position(|a| a == "-o")
        .expect("the README command writes its output with -o");
    &args[at + 1]
}

/// `args` with the `-o FILE` pair removed and `extra` added.
fn without_output(args: &[String], extra: &[&str]) -> Vec<String> {
    let mut out = Vec::new();
    let mut skip = false;
    for arg in args {
        if skip {
            skip = false;
        } else if arg == "-o" {
            skip = true;
        } else {
            out.push(arg.clone());
        }
    }
    out.extend(extra.iter().map(|s| s.to_string()));
    out
}

fn run_for<'a>(example: &'a Example, mel: &str) -> &'a Run {
    example
        .runs
        .iter()
        .find(|r| r.mel == mel)
        .unwrap_or_else(|| {
            panic!(
                "{}: README writes `{mel}`, which the test does not know",
                example.dir
            )
        })
}

/// The warnings of a `--format short` run, without their locations.
fn warnings(stderr: &str) -> Vec<String> {
    stderr
        .lines()
        .filter_map(|line| line.find("warning[").map(|at| line[at..].to_string()))
        .collect()
}

#[test]
fn every_std_file_checks_clean_with_deny_warnings() {
    for (name, _) in skelc::std_skeletons::FILES {
        let file = format!("std-skeletons/{name}.skel");
        let out = skelc(
            Path::new(ROOT),
            &[
                "check".into(),
                file.clone(),
                "--deny".into(),
                "warnings".into(),
            ],
        );
        assert_eq!(
            (out.status.code(), text(&out.stdout), text(&out.stderr)),
            (Some(0), String::new(), String::new()),
            "skelc check {file} --deny warnings"
        );
    }
}

#[test]
fn every_std_file_is_embedded() {
    let mut on_disk: Vec<String> = std::fs::read_dir(Path::new(ROOT).join("std-skeletons"))
        .expect("std-skeletons/ exists")
        .filter_map(|entry| {
            let path = entry.ok()?.path();
            (path.extension()? == "skel").then(|| path.file_stem()?.to_str().map(str::to_string))?
        })
        .collect();
    on_disk.sort();
    let mut embedded: Vec<String> = skelc::std_skeletons::FILES
        .iter()
        .map(|(name, _)| name.to_string())
        .collect();
    embedded.sort();
    assert_eq!(
        on_disk, embedded,
        "src/std_skeletons.rs must list every std-skeletons/*.skel"
    );
    for (name, text) in skelc::std_skeletons::FILES {
        assert_eq!(skelc::std_skeletons::get(name), Some(*text));
    }
}

#[test]
fn example_captures_are_the_real_files_byte_for_byte() {
    for example in EXAMPLES {
        let dir = example_dir(example);
        let copy = std::fs::read(dir.join(example.capture)).expect("the capture is copied in");
        let real = std::fs::read(Path::new(ROOT).join("tests/data/trc").join(example.capture))
            .expect("the real capture exists");
        assert!(
            copy == real,
            "{}: {} differs from the real file",
            example.dir,
            example.capture
        );
        let sources = std::fs::read_to_string(dir.join("SOURCES.md")).expect("SOURCES.md");
        assert!(
            sources.contains(example.capture),
            "{}: SOURCES.md names the capture",
            example.dir
        );
        assert!(
            sources.contains("commit:"),
            "{}: SOURCES.md gives the commit",
            example.dir
        );
    }
}

#[test]
fn examples_build_with_only_the_captures_warnings_and_their_mel_is_current() {
    let bless = std::env::var_os("SKELC_BLESS").is_some();
    let mut stale = Vec::new();
    for example in EXAMPLES {
        let dir = example_dir(example);
        let builds = readme_builds(example);
        assert_eq!(
            builds.len(),
            example.runs.len(),
            "{}: one README command per run",
            example.dir
        );
        for args in &builds {
            assert_eq!(args.first().map(String::as_str), Some("build"));
            let mel = output_of(args);
            let run = run_for(example, mel);
            let out = skelc(&dir, &without_output(args, &["--format", "short"]));
            let stderr = text(&out.stderr);
            assert_eq!(
                out.status.code(),
                Some(0),
                "{}/{mel}: build failed:\n{stderr}",
                example.dir
            );
            assert!(
                !stderr.contains("error"),
                "{}/{mel}: errors:\n{stderr}",
                example.dir
            );
            assert_eq!(
                warnings(&stderr),
                run.warnings,
                "{}/{mel}: the warnings are not those of the capture's real gaps",
                example.dir
            );
            let produced = text(&out.stdout);
            let committed_path = dir.join(mel);
            let committed = std::fs::read_to_string(&committed_path).unwrap_or_default();
            if produced != committed {
                if bless {
                    std::fs::write(&committed_path, &produced).expect("write the blessed .mel");
                } else {
                    stale.push(format!("{}/{mel}", example.dir));
                }
            }
        }
    }
    assert!(
        stale.is_empty(),
        "these committed .mel files differ from what skelc writes (regenerate with \
         SKELC_BLESS=1 and review the diff): {stale:?}"
    );
}

/// The posed joints of one run, in the scene unit, and Maya's up axis.
struct Pose {
    joints: BTreeMap<String, ([f64; 3], Option<String>)>,
    order: Vec<(String, Option<String>)>,
    up: usize,
    /// Centimetres per scene unit.
    cm: f64,
}

impl Pose {
    fn at(&self, name: &str) -> Option<[f64; 3]> {
        self.joints.get(name).map(|(p, _)| *p)
    }

    fn bone(&self, child: &str) -> Option<f64> {
        let (p, parent) = self.joints.get(child)?;
        let q = self.at(parent.as_deref()?)?;
        Some(distance(*p, q) * self.cm)
    }
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

fn pose_of(example: &Example, args: &[String]) -> Pose {
    let out = skelc(
        &example_dir(example),
        &without_output(args, &["--emit", "json"]),
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}: {}",
        example.dir,
        text(&out.stderr)
    );
    let json: serde_json::Value =
        serde_json::from_slice(&out.stdout).expect("--emit json writes JSON");
    let up = match json["up"].as_str() {
        Some("y") => 1,
        Some("z") => 2,
        other => panic!("unexpected up axis {other:?}"),
    };
    let cm = match json["unit"].as_str() {
        Some("mm") => 0.1,
        Some("cm") => 1.0,
        Some("m") => 100.0,
        other => panic!("unexpected unit {other:?}"),
    };
    let mut joints = BTreeMap::new();
    let mut order = Vec::new();
    for joint in json["joints"].as_array().expect("a joints array") {
        let name = joint["name"].as_str().expect("a joint name").to_string();
        let parent = joint["parent"].as_str().map(str::to_string);
        let position = joint["position"].as_array().expect("a position");
        let p = [0, 1, 2].map(|i| position[i].as_f64().expect("a coordinate"));
        order.push((name.clone(), parent.clone()));
        joints.insert(name, (p, parent));
    }
    Pose {
        joints,
        order,
        up,
        cm,
    }
}

/// Checks one pose; returns every failure in words.
fn anatomy_failures(pose: &Pose) -> Vec<String> {
    let mut failures = Vec::new();
    let up = pose.up;
    let height = |name: &str| pose.at(name).map(|p| p[up]);

    // Head above root above both ankles.
    let root = pose.at("root").expect("a root joint");
    if let Some(head) = height("head") {
        if head <= root[up] {
            failures.push(format!(
                "head ({head:.1}) is not above root ({:.1})",
                root[up]
            ));
        }
    }
    for ankle in ["left_ankle", "right_ankle"] {
        if let Some(h) = height(ankle) {
            if h >= root[up] {
                failures.push(format!(
                    "{ankle} ({h:.1}) is not below root ({:.1})",
                    root[up]
                ));
            }
        }
    }

    // The left-right axis: from the right hip to the left hip, level (its
    // up component removed), so that the sagittal plane is vertical and
    // goes through the root.
    let (left_hip, right_hip) = (
        pose.at("left_crotch").expect("a left hip"),
        pose.at("right_crotch").expect("a right hip"),
    );
    let mut lateral = [0, 1, 2].map(|i| left_hip[i] - right_hip[i]);
    lateral[up] = 0.0;
    let length = distance(lateral, [0.0; 3]);
    assert!(length > 0.0, "the hips are on one vertical line");
    let side = |p: [f64; 3]| {
        (0..3)
            .map(|i| (p[i] - root[i]) * lateral[i] / length)
            .sum::<f64>()
    };
    for (name, _) in &pose.order {
        let (expected, word) = if name.starts_with("left_") {
            (1.0, "left")
        } else if name.starts_with("right_") {
            (-1.0, "right")
        } else {
            continue;
        };
        let s = side(pose.at(name).expect("a listed joint")) * pose.cm;
        if s * expected <= 0.0 {
            failures.push(format!(
                "{name} is {s:.1} cm from the midline, not on the {word}"
            ));
        }
    }

    // Every bone between 1 cm and 1 m.
    for (name, parent) in &pose.order {
        if parent.is_some() {
            let length = pose.bone(name).expect("a bone");
            if !(1.0..100.0).contains(&length) {
                failures.push(format!("the bone to {name} is {length:.1} cm long"));
            }
        }
    }

    // Both arms and both legs of similar length (where both exist).
    for limb in [["elbow", "wrist"], ["knee", "ankle"]] {
        let total = |side: &str| -> Option<f64> {
            limb.iter().map(|j| pose.bone(&format!("{side}_{j}"))).sum()
        };
        if let (Some(left), Some(right)) = (total("left"), total("right")) {
            if (left - right).abs() > 0.15 * left.max(right) {
                failures.push(format!(
                    "the {} limbs differ: left {left:.1} cm, right {right:.1} cm",
                    limb[0]
                ));
            }
        }
    }
    failures
}

#[test]
fn every_std_skeleton_poses_an_anatomically_sane_human() {
    let mut failures = Vec::new();
    for example in EXAMPLES {
        // The static builds: an animated one's rest pose is one of them.
        for args in readme_builds(example)
            .into_iter()
            .filter(|a| !a.iter().any(|w| w == "--animate"))
        {
            let mel = output_of(&args).to_string();
            let run = run_for(example, &mel);
            let pose = pose_of(example, &args);
            for failure in anatomy_failures(&pose) {
                failures.push(format!("{}/{mel}: {failure}", example.dir));
            }
            // The same tree as the paper's human, less what a variant removes.
            let expected: Vec<(String, Option<String>)> = HUMAN_TREE
                .iter()
                .filter(|(name, _)| run.base != "one_arm" || !is_left_arm(name))
                .map(|(n, p)| (n.to_string(), p.map(str::to_string)))
                .collect();
            assert_eq!(
                pose.order, expected,
                "{}/{mel}: not the tree of the human",
                example.dir
            );
        }
    }
    assert!(failures.is_empty(), "anatomy:\n{}", failures.join("\n"));
}

fn is_left_arm(name: &str) -> bool {
    matches!(name, "left_shoulder" | "left_elbow" | "left_wrist")
}

#[test]
fn the_sanity_checks_catch_a_broken_pose() {
    // A pose with the legs swapped, a 2 m arm and a head below the root
    // must fail, or the test above would prove nothing.
    let mut pose = Pose {
        joints: BTreeMap::new(),
        order: Vec::new(),
        up: 1,
        cm: 1.0,
    };
    let mut add = |name: &str, parent: Option<&str>, p: [f64; 3]| {
        pose.order.push((name.into(), parent.map(str::to_string)));
        pose.joints
            .insert(name.into(), (p, parent.map(str::to_string)));
    };
    add("root", None, [0.0, 100.0, 0.0]);
    add("head", Some("root"), [0.0, 90.0, 0.0]);
    add("left_crotch", Some("root"), [0.0, 90.0, -10.0]);
    add("right_crotch", Some("root"), [0.0, 90.0, 10.0]);
    add("left_knee", Some("left_crotch"), [0.0, 50.0, 10.0]);
    add("right_knee", Some("right_crotch"), [0.0, 50.0, -10.0]);
    add("left_ankle", Some("left_knee"), [0.0, 10.0, 10.0]);
    add("right_ankle", Some("right_knee"), [0.0, 10.0, 250.0]);
    let failures = anatomy_failures(&pose);
    let all = failures.join("\n");
    assert!(all.contains("head"), "{all}");
    assert!(all.contains("left_knee is"), "{all}");
    assert!(all.contains("right_knee is"), "{all}");
    assert!(all.contains("the bone to right_ankle"), "{all}");
    assert!(all.contains("the knee limbs differ"), "{all}");
}

#[test]
fn unused_marker_applies_to_sets_beside_the_skeleton_not_to_imported_ones() {
    // An imported protocol set lists markers a given skeleton need not use;
    // a set written beside the skeleton is its author's to trim.
    let dir = tempfile::tempdir().expect("a temporary folder");
    let imported = "use \"std/markersets\"\n\
                    skeleton hips : plug_in_gait {\n    joint root = avg(LASI, RASI)\n}\n";
    let beside = "markerset lab { LASI RASI LKNE }\n\
                  skeleton hips : lab {\n    joint root = avg(LASI, RASI)\n}\n";
    std::fs::write(dir.path().join("imported.skel"), imported).expect("write");
    std::fs::write(dir.path().join("beside.skel"), beside).expect("write");
    let check = |file: &str| {
        let out = skelc(
            dir.path(),
            &[
                "check".into(),
                file.into(),
                "--format".into(),
                "short".into(),
            ],
        );
        (out.status.code(), text(&out.stderr))
    };
    assert_eq!(check("imported.skel"), (Some(0), String::new()));
    let (code, stderr) = check("beside.skel");
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        stderr.contains("W0001") && stderr.contains("`LKNE`"),
        "{stderr}"
    );
}

#[test]
fn every_std_skeleton_animates_its_whole_capture_without_degenerate_axes_or_stretch() {
    let mut animated = 0;
    for example in EXAMPLES {
        let dir = example_dir(example);
        for args in readme_builds(example) {
            let Some(at) = args.iter().position(|a| a == "--animate") else {
                continue;
            };
            // Every frame of the capture, not only the README's range.
            let mut args = args.clone();
            if args.get(at + 1).is_some_and(|v| v.contains("..")) {
                args.remove(at + 1);
            }
            let out = skelc(&dir, &without_output(&args, &["--format", "short"]));
            let stderr = text(&out.stderr);
            assert_eq!(out.status.code(), Some(0), "{args:?}:\n{stderr}");
            for lint in ["W0410", "W0411"] {
                assert!(
                    !stderr.contains(lint),
                    "{}: {args:?} gives {lint}:\n{stderr}",
                    example.dir
                );
            }
            assert!(stderr.contains("skelc: animated"), "{stderr}");
            animated += 1;
        }
    }
    // Every std skeleton's example has an animated build.
    assert_eq!(animated, 5);
}
