//! Every lab's capture files read out of the box: subject prefixes
//! (`Justin:LFHD`), repeated C3D labels whose copy is a gap in every
//! frame, a C3D whose last parameter pointer is garbage, captures cut in
//! the middle of a frame, rounded time columns, and what `check --trc`
//! says beside `build --animate`. Real files from `tests/data/`, and C3D
//! files written here by `c3d_support`.

mod c3d_support;

use std::path::Path;

use c3d_support::{C3d, Proc};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const CMU: &str = "tests/data/c3d/nimble_cmu_dribble_shoot_basketball.c3d";

/// Runs skelc in `dir`: stdout, stderr, exit code.
fn skelc_in(dir: &Path, args: &[&str]) -> (String, String, i32) {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_skelc"))
        .current_dir(dir)
        .args(args)
        .env("NO_COLOR", "1")
        .output()
        .expect("run skelc");
    (
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
        output.status.code().unwrap_or(-1),
    )
}

fn skelc(args: &[&str]) -> (String, String, i32) {
    skelc_in(Path::new(ROOT), args)
}

/// How many diagnostics of `code` a human rendering holds.
fn count(stderr: &str, code: &str) -> usize {
    stderr.matches(&format!("[{code}")).count()
}

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

/// Each joint's name and position in a `--emit json` document.
fn joints(document: &serde_json::Value) -> Vec<(String, [f64; 3])> {
    document["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .map(|j| {
            let p = &j["position"];
            let at = |i: usize| p[i].as_f64().expect("a coordinate");
            (
                j["name"].as_str().expect("a name").to_string(),
                [at(0), at(1), at(2)],
            )
        })
        .collect()
}

// ---- subject prefixes -------------------------------------------------------

/// Every label of the CMU database's C3D is `Justin:` and a Plug-in Gait
/// name: std human builds on it, the prefix stripped for matching, and
/// the first line on stderr says which subject it used.
#[test]
fn the_cmu_c3d_builds_std_human_with_its_one_subject() {
    let (out, err, code) = skelc(&[
        "build",
        "std/human",
        "--skeleton",
        "human",
        "--trc",
        CMU,
        "--emit",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.starts_with(&format!(
            "skelc: using subject `Justin` of `{CMU}`: its labels `Justin:NAME` are the markers `NAME`\n"
        )),
        "{err}"
    );
    assert_eq!(count(&err, "E0407") + count(&err, "E0401"), 0, "{err}");
    let joints = joints(&json(&out));
    assert_eq!(joints.len(), 19);
    assert!(joints.iter().all(|(_, p)| p.iter().all(|v| v.is_finite())));
    // The head is the mean of the four head markers, read under their
    // prefix: about 1.6 m above the feet in a standing frame (std human's
    // `up = auto` finds the take's Z up; Maya's is Y).
    let height = |name: &str| {
        joints
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, p)| p[1])
            .expect(name)
    };
    assert!(height("head") - height("left_toe") > 120.0, "{joints:?}");

    // `markers` keeps the labels whole and lists the subject.
    let (out, err, code) = skelc(&["markers", "--format", "json", CMU]);
    assert_eq!(code, 0, "{err}");
    let doc = json(&out);
    assert_eq!(doc["subjects"], serde_json::json!(["Justin"]));
    assert_eq!(doc["markers"][0], "Justin:LFHD");
    let (table, _, _) = skelc(&["markers", CMU]);
    assert!(table.contains("\nsubjects Justin\n"), "{table}");
}

/// `skelc import MODEL --trc CAPTURE` matches the model's markers as a
/// build does: the Vicon subject's Plug-in Gait markers are found behind
/// the CMU capture's `Justin:` prefix.
#[test]
fn import_against_a_prefixed_capture_uses_the_same_matching() {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = format!("{ROOT}/tests/data/vsk/pycgm_59993_Frame_SM.vsk");
    let capture = format!("{ROOT}/{CMU}");
    let skel = dir.path().join("subject.skel");
    let (_, err, code) = skelc_in(
        dir.path(),
        &[
            "import",
            &model,
            "--trc",
            &capture,
            "-o",
            skel.to_str().expect("utf-8"),
        ],
    );
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&skel).expect("the imported skeleton");
    // The head markers are in the capture (as `Justin:LFHD` ...), so the
    // head's rule uses them, and W0313 does not call them absent.
    assert!(text.contains("LFHD"), "{text}");
    let absent = err
        .lines()
        .find(|l| l.contains("W0313"))
        .unwrap_or_default()
        .to_string();
    assert!(!absent.contains("LFHD"), "{err}");
    // And the imported skeleton builds on that capture (its `.vsk` gives
    // the static parameters its import declares).
    let (_, err, code) = skelc_in(
        dir.path(),
        &[
            "build",
            "subject.skel",
            "--trc",
            &capture,
            "--params",
            &model,
            "--emit",
            "json",
        ],
    );
    assert_eq!(code, 0, "{err}");
}

/// A take of two subjects: Anna near the origin, Ben a metre along x.
fn duet() -> C3d {
    let labels = [
        "Anna:LASI",
        "Anna:RASI",
        "Anna:LFHD",
        "Ben:LASI",
        "Ben:RASI",
        "Ben:LFHD",
    ];
    let frames = (0..4)
        .map(|f| {
            let f = f as f32;
            [0.0f32, 1000.0]
                .iter()
                .flat_map(|&x| {
                    [
                        Some([x - 100.0 + f, 0.0, 1000.0]),
                        Some([x + 100.0 + f, 0.0, 1000.0]),
                        Some([x + f, 0.0, 1700.0]),
                    ]
                })
                .collect()
        })
        .collect();
    let mut c3d = C3d::new(&labels, frames);
    c3d.label_width = 12;
    c3d
}

const DUO: &str = "skeleton duo {\n    up = z\n    joint root = avg(LASI, RASI) {\n        joint head = LFHD\n    }\n}\n";

/// Several subjects need `--subject`: an error listing them without it,
/// did-you-mean on a misspelt one; with it, the subject's markers; a rule
/// naming another subject's label in full still reads that label.
#[test]
fn a_two_subject_capture_needs_a_subject_and_builds_each() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("duet.c3d"), duet().bytes()).expect("write");
    std::fs::write(dir.path().join("duo.skel"), DUO).expect("write");
    let run = |args: &[&str]| skelc_in(dir.path(), args);

    let (out, _, _) = run(&["markers", "duet.c3d"]);
    assert!(out.contains("\nsubjects Anna, Ben\n"), "{out}");

    let (_, err, code) = run(&["check", "duo.skel", "--trc", "duet.c3d"]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(count(&err, "E0315"), 1, "{err}");
    assert!(err.contains("holds 2 subjects (`Anna` and `Ben`)"), "{err}");
    assert_eq!(count(&err, "E0401"), 0, "{err}");
    let (_, err, code) = run(&["build", "duo.skel", "--trc", "duet.c3d"]);
    assert_eq!((code, count(&err, "E0315")), (1, 1), "{err}");

    let (_, err, code) = run(&["check", "duo.skel", "--trc", "duet.c3d", "--subject", "Bne"]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(count(&err, "E0316"), 1, "{err}");
    assert!(err.contains("did you mean `Ben`?"), "{err}");

    let (_, err, code) = run(&["check", "duo.skel", "--trc", "duet.c3d", "--subject", "Ben"]);
    assert_eq!(code, 0, "{err}");
    let build = |subject: &str| {
        let (out, err, code) = run(&[
            "build",
            "duo.skel",
            "--trc",
            "duet.c3d",
            "--subject",
            subject,
            "--emit",
            "json",
        ]);
        assert_eq!(code, 0, "{err}");
        assert!(
            err.starts_with(&format!("skelc: using subject `{subject}`")),
            "{err}"
        );
        joints(&json(&out))
    };
    let (anna, ben) = (build("Anna"), build("Ben"));
    // The capture is in mm, the scene in cm: Ben stands 100 cm along x.
    assert!(
        (ben[0].1[0] - anna[0].1[0] - 100.0).abs() < 1e-6,
        "{anna:?} {ben:?}"
    );

    // A rule naming a label in full reads it whatever the subject.
    let full = DUO.replace("joint head = LFHD", "joint head = \"Anna:LFHD\"");
    std::fs::write(dir.path().join("full.skel"), full).expect("write");
    let (out, err, code) = run(&[
        "build",
        "full.skel",
        "--trc",
        "duet.c3d",
        "--subject",
        "Ben",
        "--emit",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let mixed = joints(&json(&out));
    assert_eq!(mixed[1].1, anna[1].1);
    assert_eq!(mixed[0].1, ben[0].1);
}

/// A batch over one capture with `--subject A --subject B` builds one
/// skeleton per subject, named by `{subject}`, each in its own namespace
/// under `--prefix`; without `{subject}` the outputs would collide (E0610).
#[test]
fn a_batch_builds_one_skeleton_per_subject() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("duet.c3d"), duet().bytes()).expect("write");
    std::fs::write(dir.path().join("duo.skel"), DUO).expect("write");
    std::fs::create_dir(dir.path().join("out")).expect("mkdir");
    let run = |args: &[&str]| skelc_in(dir.path(), args);
    let (_, err, code) = run(&[
        "build",
        "duo.skel",
        "--trc",
        "duet.c3d",
        "--subject",
        "Anna",
        "--subject",
        "Ben",
        "--emit",
        "json",
        "-o",
        "out/{stem}.json",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("E0610"), "{err}");
    assert!(err.contains("out/{stem}-{subject}.json"), "{err}");

    let (_, err, code) = run(&[
        "build",
        "duo.skel",
        "--trc",
        "duet.c3d",
        "--subject",
        "Anna",
        "--subject",
        "Ben",
        "--emit",
        "json",
        "--prefix",
        "chr:",
        "-o",
        "out/{stem}-{subject}.json",
    ]);
    assert_eq!(code, 0, "{err}");
    for (subject, x) in [("Anna", 0.0), ("Ben", 100.0)] {
        let text = std::fs::read_to_string(dir.path().join(format!("out/duet-{subject}.json")))
            .expect("one output per subject");
        let joints = joints(&json(&text));
        assert_eq!(joints[0].0, format!("chr:{subject}:root"));
        assert!((joints[0].1[0] - x).abs() < 1e-6, "{joints:?}");
    }
}

// ---- repeated labels ------------------------------------------------------

/// A Motion Analysis file of the C3D.org samples labels RANK, RKNE, LANK
/// and LKNE twice, the second copies a gap in every frame: those copies
/// are dropped for matching (a note on W0311 says so), and a rule using
/// the label reads the copy with data.
#[test]
fn a_repeated_label_whose_copy_is_always_a_gap_is_not_ambiguous() {
    let labels = [
        "RANK", "RKNE", "LANK", "LKNE", "RASI", "RANK", "RKNE", "LANK", "LKNE",
    ];
    let frames: Vec<Vec<Option<[f32; 3]>>> = (0..5)
        .map(|f| {
            (0..labels.len())
                .map(|p| (p < 5).then_some([100.0 * p as f32 + f as f32, 50.0, 400.0]))
                .collect()
        })
        .collect();
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("ma.c3d"), C3d::new(&labels, frames).bytes()).expect("write");
    let skel = "skeleton legs {\n    up = z\n    joint pelvis = RASI {\n        joint knee = RKNE {\n            joint ankle = RANK\n        }\n    }\n}\n";
    std::fs::write(dir.path().join("legs.skel"), skel).expect("write");
    let (out, err, code) = skelc_in(dir.path(), &["markers", "ma.c3d"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(count(&err, "W0311"), 4, "{err}");
    assert!(
        err.contains(
            "= note: point 6 is a gap in every frame, so rules leave it out: `RANK` is point 1"
        ),
        "{err}"
    );
    // `markers` still lists every point, by its key.
    assert!(out.contains("\nRANK#6 "), "{out}");
    let (out, err, code) = skelc_in(
        dir.path(),
        &["build", "legs.skel", "--trc", "ma.c3d", "--emit", "json"],
    );
    assert_eq!(code, 0, "{err}");
    assert_eq!(count(&err, "E0314"), 0, "{err}");
    let joints = joints(&json(&out));
    // RANK is point 1: x = 0 mm in frame 1.
    assert!((joints[2].1[0]).abs() < 1e-9, "{joints:?}");
}

/// Two copies with data are ambiguous (E0314), and its help names them
/// `LABEL#N`, which rules may write to pick one.
#[test]
fn a_repeated_label_with_data_twice_is_named_by_its_point() {
    let labels = ["c7", "RASI", "c7"];
    let frames: Vec<Vec<Option<[f32; 3]>>> = (0..3)
        .map(|f| {
            (0..3)
                .map(|p| Some([100.0 * p as f32 + f as f32, 50.0, 400.0 + p as f32]))
                .collect()
        })
        .collect();
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(
        dir.path().join("bts.c3d"),
        C3d::new(&labels, frames).bytes(),
    )
    .expect("write");
    let skel = |marker: &str| {
        format!("skeleton neck {{\n    up = z\n    joint root = RASI {{\n        joint neck = {marker}\n    }}\n}}\n")
    };
    std::fs::write(dir.path().join("a.skel"), skel("c7")).expect("write");
    let (_, err, code) = skelc_in(dir.path(), &["check", "a.skel", "--trc", "bts.c3d"]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(count(&err, "E0314"), 1, "{err}");
    assert!(err.contains("\"c7#1\" or \"c7#3\""), "{err}");
    std::fs::write(dir.path().join("b.skel"), skel("\"c7#3\"")).expect("write");
    let (out, err, code) = skelc_in(
        dir.path(),
        &["build", "b.skel", "--trc", "bts.c3d", "--emit", "json"],
    );
    assert_eq!(code, 0, "{err}");
    let joints = joints(&json(&out));
    // Point 3: 200 mm along x in frame 1.
    assert!((joints[1].1[0] - 20.0).abs() < 1e-6, "{joints:?}");
}

// ---- a garbage last pointer -------------------------------------------------

/// A MIPS integer file whose last record (POINT:LABELS) ends well inside
/// the section, the rest zeros, and whose pointer points far past the
/// section's end: read, with W0314 naming the pointer's byte.
#[test]
fn a_garbage_last_parameter_pointer_is_a_warning() {
    let mut c3d = C3d::new(
        &["LASI", "RASI", "LFHD"],
        vec![vec![Some([1.0, 2.0, 3.0]); 3]; 4],
    );
    c3d.processor = Proc::Mips;
    c3d.scale = 0.5;
    let mut bytes = c3d.bytes();
    let labels = bytes
        .windows(6)
        .position(|w| w == b"LABELS")
        .expect("the last record");
    bytes[labels + 6..labels + 8].copy_from_slice(&0x6f00u16.to_be_bytes());
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("sgi.c3d"), bytes).expect("write");
    let (out, err, code) = skelc_in(dir.path(), &["markers", "--format", "json", "sgi.c3d"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(count(&err, "W0314"), 1, "{err}");
    assert!(err.contains(&format!("(byte {})", labels + 6)), "{err}");
    let doc = json(&out);
    assert_eq!(doc["markers"], serde_json::json!(["LASI", "RASI", "LFHD"]));
    assert_eq!(
        (doc["frames"].as_u64(), doc["processor"].as_str()),
        (Some(4), Some("MIPS"))
    );
}

// ---- captures cut short -----------------------------------------------------

/// A C3D cut inside its data holds whole frames: `--animate A..B` over
/// them builds, with one W0315 naming the last whole frame, and gives the
/// rest pose `--frame` gives.
#[test]
fn a_cut_c3d_animates_its_whole_frames_with_one_warning() {
    let dir = tempfile::tempdir().expect("temp dir");
    let bytes = std::fs::read(format!("{ROOT}/{CMU}")).expect("the CMU take");
    // 7680 bytes of header and parameters, 328 bytes a frame: 281 whole
    // frames (187 to 467) and a piece of frame 468.
    std::fs::write(dir.path().join("cut.c3d"), &bytes[..100_000]).expect("write");
    let run = |args: &[&str]| skelc_in(dir.path(), args);
    let common = [
        "build",
        "std/human",
        "--skeleton",
        "human",
        "--trc",
        "cut.c3d",
        "--emit",
        "json",
    ];
    let with = |extra: &[&str]| {
        let mut args = common.to_vec();
        args.extend(extra);
        let (out, err, code) = run(&args);
        assert_eq!(code, 0, "{extra:?}: {err}");
        (json(&out), err)
    };
    let (animated, err) = with(&["--animate", "200..467"]);
    assert_eq!(count(&err, "W0315"), 1, "{err}");
    assert!(err.contains("frame 467 is the last whole frame"), "{err}");
    assert_eq!(count(&err, "E0311"), 0, "{err}");
    let (whole, err) = with(&["--animate"]);
    assert_eq!(count(&err, "W0315"), 1, "{err}");
    let frames = whole["frames"].as_array().map(Vec::len);
    assert_eq!(frames, Some(281));
    assert_eq!(animated["rest"].as_i64(), Some(187));
    let (still, _) = with(&["--frame", "187"]);
    let rest: Vec<(String, [f64; 3])> = joints(&still);
    let animated_rest = joints(&animated);
    for ((a, p), (b, q)) in rest.iter().zip(&animated_rest) {
        assert_eq!(a, b);
        for i in 0..3 {
            assert!((p[i] - q[i]).abs() < 1e-6, "{a}: {p:?} {q:?}");
        }
    }
}

/// A TRC whose last row is cut in the middle of a line: one W0315 saying
/// so (no W0301 sending the user to re-export `NumFrames`), and the cut
/// row's empty cells are no gaps: `markers` counts what the rows before it
/// hold.
#[test]
fn a_trc_cut_mid_row_is_a_warning_and_its_cells_are_no_gaps() {
    let text = std::fs::read_to_string(format!("{ROOT}/examples/human/capture.trc"))
        .expect("the example capture");
    let lines: Vec<&str> = text.lines().collect();
    let dir = tempfile::tempdir().expect("temp dir");
    // The first 200 rows (the header is 5 lines and one blank), whole.
    let whole_rows = lines[..206].join("\n") + "\n";
    let next = lines[206];
    let cut = format!("{whole_rows}{}", &next[..next.len() / 3]);
    std::fs::write(dir.path().join("whole.trc"), &whole_rows).expect("write");
    std::fs::write(dir.path().join("cut.trc"), &cut).expect("write");
    let markers = |name: &str| {
        let (out, err, code) = skelc_in(dir.path(), &["markers", "--format", "json", name]);
        assert_eq!(code, 0, "{err}");
        (json(&out), err)
    };
    let (cut_doc, err) = markers("cut.trc");
    assert_eq!(count(&err, "W0315"), 1, "{err}");
    assert_eq!(count(&err, "W0301"), 0, "{err}");
    assert!(
        err.contains("ends in the middle of its last row (line 207)"),
        "{err}"
    );
    assert!(!err.contains("re-export"), "{err}");
    let (whole_doc, _) = markers("whole.trc");
    assert_eq!(cut_doc["frames"], whole_doc["frames"]);
    assert_eq!(cut_doc["missing"], whole_doc["missing"]);
    // A file whose last row is whole but has no final newline is read as
    // usual, that row included.
    let unterminated = whole_rows.trim_end_matches('\n');
    std::fs::write(dir.path().join("no-newline.trc"), unterminated).expect("write");
    let (doc, err) = markers("no-newline.trc");
    assert_eq!(count(&err, "W0315"), 0, "{err}");
    assert_eq!(doc["frames"], whole_doc["frames"]);
}

// ---- rounded time columns --------------------------------------------------

/// OpenSim's reference TRC (Motion Analysis EVaRT, 60 Hz) writes its times
/// to the millisecond: steps of 0.016 and 0.017 s are a regular rate, so a
/// BVH from it has no W0412.
#[test]
fn rounded_times_of_a_regular_capture_are_not_an_irregular_rate() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (_, err, code) = skelc_in(
        dir.path(),
        &[
            "build",
            "std/opensim_gait",
            "--trc",
            &format!("{ROOT}/tests/data/trc/osm_Gait2354_subject01_walk1.trc"),
            "--animate",
            "--emit",
            "bvh",
            "-o",
            "walk.bvh",
        ],
    );
    assert_eq!(code, 0, "{err}");
    assert_eq!(count(&err, "W0412"), 0, "{err}");
}

// ---- check --trc beside build --animate -------------------------------------

/// The warning codes of a human rendering, each once, sorted.
fn codes_of(stderr: &str) -> Vec<String> {
    let mut codes: Vec<String> = stderr
        .lines()
        .filter_map(|l| l.strip_prefix("warning["))
        .filter_map(|l| l.split(['(', ']']).next())
        .map(str::to_string)
        .collect();
    codes.sort();
    codes.dedup();
    codes
}

/// `docs/build.md`: `check --trc` reports every warning `build --animate`
/// (for a BVH, the most checked output) gives that is not about the chosen
/// frame (W0401 and W0403 are): the motion's W0410, W0411 and W0412 too.
#[test]
fn check_trc_warns_of_what_build_animate_warns_of() {
    let cases = Path::new(ROOT).join("tests/diagnostics");
    let mut runs = 0;
    for case in [
        "W0410-degenerate-orient-frames",
        "W0411-bone-stretch",
        "W0412-irregular-rate",
    ] {
        let dir = cases.join(case);
        let (_, built, code) = skelc_in(
            &dir,
            &[
                "build",
                "h.skel",
                "--trc",
                "cap.trc",
                "--animate",
                "--emit",
                "bvh",
            ],
        );
        assert_eq!(code, 0, "{case}: {built}");
        let (_, checked, _) = skelc_in(&dir, &["check", "h.skel", "--trc", "cap.trc"]);
        let frame_bound = ["W0401", "W0403"];
        let expected: Vec<String> = codes_of(&built)
            .into_iter()
            .filter(|c| !frame_bound.contains(&c.as_str()))
            .collect();
        assert!(!expected.is_empty(), "{case}: {built}");
        assert_eq!(
            codes_of(&checked),
            expected,
            "{case}:\n{built}\n---\n{checked}"
        );
        runs += 1;
    }
    assert_eq!(runs, 3);
    // And on a real walk, where there is nothing of the kind to report,
    // neither warns of the motion.
    let walk = "examples/std-human/nimble_WeirdFormatTests_markers.trc";
    let (_, checked, _) = skelc(&["check", "std/human", "--trc", walk]);
    for code in ["W0410", "W0411", "W0412"] {
        assert_eq!(count(&checked, code), 0, "{checked}");
    }
}
