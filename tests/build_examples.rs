//! The examples build, through the real binary, into exactly the MEL and
//! JSON committed beside them; the MEL rebuilds the JSON tree.

use std::path::Path;
use std::process::Command;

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

/// The MEL read back (a reader of the `select`/`joint` subset) is exactly
/// the JSON tree: names, parents, positions to the bit.
#[test]
fn human_mel_reads_back_to_the_json_tree() {
    for extra in [
        &[][..],
        &["--prefix", "hero_", "--orient", "xyz"],
        &["--maya-up", "z", "--scene-unit", "mm"],
        &["--mean", "30..250"],
    ] {
        let mut args = HUMAN.to_vec();
        args.extend(extra);
        let (mel, stderr, code) = build(&args);
        assert_eq!(code, 0, "{stderr}");
        args.extend(["--emit", "json"]);
        let (json, _, _) = build(&args);
        let value: serde_json::Value = serde_json::from_str(&json).expect("json");
        let expected: Vec<(String, Option<String>, Vec<f64>)> = value["joints"]
            .as_array()
            .expect("joints")
            .iter()
            .map(|j| {
                (
                    j["name"].as_str().expect("name").to_string(),
                    j["parent"].as_str().map(str::to_string),
                    j["position"]
                        .as_array()
                        .expect("position")
                        .iter()
                        .map(|v| v.as_f64().expect("number"))
                        .collect(),
                )
            })
            .collect();
        let mut selected: Option<String> = None;
        let mut read = Vec::new();
        for line in mel.lines() {
            if line.is_empty() || line.starts_with("// ") {
                continue;
            }
            let words: Vec<&str> = line.split(' ').collect();
            match words.as_slice() {
                ["select", "-cl;"] => selected = None,
                ["select", "-r", name] => {
                    selected = Some(name.trim_end_matches(';').trim_matches('"').to_string())
                }
                ["joint", "-n", name, "-p", x, y, z] => {
                    let name = name.trim_matches('"').to_string();
                    let p =
                        [x, y, &z.trim_end_matches(';')].map(|v| v.parse::<f64>().expect("number"));
                    read.push((name.clone(), selected.clone(), p.to_vec()));
                    selected = Some(name);
                }
                ["joint", "-e", "-oj", "xyz", "-sao", "yup" | "zup", "-ch", "-zso;"] => {}
                _ => panic!("unexpected MEL line {line:?}"),
            }
        }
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
