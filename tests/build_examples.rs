//! The examples build, through the real binary, into exactly the MEL and
//! JSON committed beside them; the MEL rebuilds the JSON tree.

mod mel_reader;

use std::path::Path;
use std::process::Command;

use mel_reader::{read_json, read_mel};

fn build(args: &[&str]) -> (String, String, i32) {
    let output = Command::new(env!("CARGO_BIN_EXE_skelc"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .arg("build")
        .args(args)
        .output()
        .expect("run skelc");
    (
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
        output.status.code().unwrap_or(-1),
    )
}

const HUMAN: [&str; 3] = [
    "examples/human/human.skel",
    "--trc",
    "examples/human/capture.trc",
];

fn committed(path: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(path))
        .unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn human_mel_is_current() {
    let (mel, stderr, code) = build(&HUMAN);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains(
            "skelc: using frame 30 (time 0.3 s), the first frame with every needed marker"
        ),
        "{stderr}"
    );
    assert_eq!(
        mel,
        committed("examples/human/human.mel"),
        "rebuild examples/human/human.mel"
    );
    insta::assert_snapshot!("human_mel", mel);
}

#[test]
fn human_json_is_current() {
    let mut args = HUMAN.to_vec();
    args.extend(["--emit", "json"]);
    let (json, stderr, code) = build(&args);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        json,
        committed("examples/human/human.json"),
        "rebuild examples/human/human.json"
    );
    insta::assert_snapshot!("human_json", json);
}

/// The MEL read back (the reader of `tests/mel_reader`) is exactly
/// the JSON tree: names, parents, positions to the bit.
#[test]
fn human_mel_reads_back_to_the_json_tree() {
    for extra in [
        &[][..],
        &["--prefix", "hero_", "--orient", "xyz"],
        &["--maya-up", "z", "--scene-unit", "mm"],
        &["--mean", "30..250"],
        &["--prefix", "chr:body:", "--scene-unit", "m"],
    ] {
        let mut args = HUMAN.to_vec();
        args.extend(extra);
        let (mel, stderr, code) = build(&args);
        assert_eq!(code, 0, "{stderr}");
        args.extend(["--emit", "json"]);
        let (json, _, _) = build(&args);
        let expected = read_json(&json);
        let read = read_mel(&mel, &[]).unwrap_or_else(|e| panic!("{e}\n{mel}"));
        assert_eq!(read, expected, "{extra:?}");
    }
}

#[test]
fn output_file_is_written_and_inputs_are_refused() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("human.mel");
    let mut args: Vec<&str> = HUMAN.to_vec();
    let out_text = out.display().to_string();
    args.extend(["-o", &out_text]);
    let (stdout, stderr, code) = build(&args);
    assert_eq!((code, stdout.as_str()), (0, ""), "{stderr}");
    assert_eq!(
        std::fs::read_to_string(&out).expect("written"),
        committed("examples/human/human.mel")
    );
    let mut args: Vec<&str> = HUMAN.to_vec();
    args.extend(["-o", "examples/human/capture.trc"]);
    let (_, stderr, code) = build(&args);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("E0601"), "{stderr}");
}
