//! Every real C3D file in `tests/data/c3d/` read end to end against the
//! reading of the reference reader py-c3d 0.6.0 beside it
//! (`NAME.ref.json`): labels, frames, rate, units, processor, storage,
//! missing counts and two sampled points.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use serde_json::Value;
use skelc::capture::{self, CaptureReader, Frame, GapKind, OpenOptions};
use skelc::source::SourceMap;
use skelc::syntax::ast::Unit;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/c3d/");

fn references() -> Vec<(String, Value)> {
    let mut found: Vec<(String, Value)> = std::fs::read_dir(DIR)
        .expect("tests/data/c3d")
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.to_string_lossy().ends_with(".ref.json"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).expect("read ref");
            let value: Value = serde_json::from_str(&text).expect("ref json");
            (value["file"].as_str().expect("file").to_string(), value)
        })
        .collect();
    found.sort_by(|a, b| a.0.cmp(&b.0));
    found
}

#[test]
fn the_corpus_is_all_there() {
    assert_eq!(references().len(), 10);
}

#[test]
fn every_real_file_reads_as_the_reference_reader_reads_it() {
    for (name, r) in references() {
        let path = Path::new(DIR).join(&name);
        let mut sources = SourceMap::new();
        let input = BufReader::new(File::open(&path).expect("open"));
        let (reader, warnings) = capture::open(&name, input, &mut sources, OpenOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e:?}"));
        let CaptureReader::C3d(mut reader) = reader else {
            panic!("{name} was not recognised as C3D");
        };
        let header = reader.header().clone();
        let info = header.c3d.clone().expect("c3d info");
        let labels: Vec<String> = r["labels"]
            .as_array()
            .expect("labels")
            .iter()
            .map(|l| l.as_str().expect("label").to_string())
            .collect();
        let names: Vec<String> = header.markers.iter().map(|m| m.name.clone()).collect();
        assert_eq!(names, labels, "{name}: labels");
        assert_eq!(info.points as u64, r["points"].as_u64().unwrap(), "{name}");
        assert_eq!(
            info.labels_in_file as u64,
            r["labels_in_file"].as_u64().unwrap(),
            "{name}"
        );
        assert_eq!(
            info.processor.name(),
            r["processor"].as_str().unwrap(),
            "{name}"
        );
        assert_eq!(
            info.storage.name(),
            r["storage"].as_str().unwrap(),
            "{name}"
        );
        assert!(
            (info.scale - r["scale"].as_f64().unwrap()).abs() < 1e-9,
            "{name}: scale {}",
            info.scale
        );
        assert_eq!(header.data_rate, r["rate"].as_f64().unwrap(), "{name}");
        assert_eq!(info.frames, r["frames"].as_u64().unwrap(), "{name}");
        assert_eq!(
            info.first_frame,
            r["first_frame"].as_i64().unwrap(),
            "{name}"
        );
        match r["units"].as_str() {
            Some(u) => {
                assert_eq!(header.units.suffix(), u, "{name}");
                assert!(!info.units_assumed, "{name}");
            }
            None => {
                assert_eq!(header.units, Unit::Mm, "{name}");
                assert!(info.units_assumed);
                assert!(
                    warnings.iter().any(|w| w.code.id == "W0310"),
                    "{name}: {warnings:?}"
                );
            }
        }
        let has_duplicates = {
            let mut sorted = labels.clone();
            sorted.sort();
            sorted.windows(2).any(|w| w[0] == w[1])
        };
        assert_eq!(
            warnings.iter().any(|w| w.code.id == "W0311"),
            has_duplicates,
            "{name}"
        );

        let counts = |key: &str| -> Vec<u64> {
            r[key]
                .as_array()
                .expect(key)
                .iter()
                .map(|v| v.as_u64().unwrap())
                .collect()
        };
        let residual_expected = counts("missing");
        let zeros_expected = counts("zero_xyz_valid");
        let mut residual = vec![0u64; labels.len()];
        let mut zeros = vec![0u64; labels.len()];
        let mut frame = Frame::default();
        let mut frames = 0u64;
        let samples = [&r["sample"], &r["sample_mid"]];
        let mut sampled = 0;
        while reader.next_frame(&mut frame, &mut sources).expect("frame") {
            frames += 1;
            assert_eq!(frame.number, info.first_frame + frames as i64 - 1);
            for (i, gap) in frame.gaps.iter().enumerate() {
                match gap {
                    Some(GapKind::Residual) => residual[i] += 1,
                    Some(GapKind::Zeros) => zeros[i] += 1,
                    Some(other) => panic!("{name}: gap {other:?}"),
                    None => {}
                }
            }
            for s in samples {
                if s["frame"].as_i64() != Some(frame.number) {
                    continue;
                }
                sampled += 1;
                let index = s["index"].as_u64().unwrap() as usize;
                assert_eq!(names[index], s["label"].as_str().unwrap());
                let xyz: Vec<f64> = s["xyz"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect();
                let res = s["residual"].as_f64().unwrap();
                match frame.positions[index] {
                    Some(p) => {
                        assert!(res >= 0.0, "{name}: a gap read as data");
                        for (got, want) in p.to_array().iter().zip(&xyz) {
                            assert!((got - want).abs() < 1e-3, "{name}: {p:?} vs {xyz:?}");
                        }
                    }
                    None => assert!(
                        res < 0.0 || xyz == [0.0, 0.0, 0.0],
                        "{name}: sample read as a gap"
                    ),
                }
            }
        }
        assert_eq!(frames, info.frames, "{name}");
        assert_eq!(sampled, 2, "{name}: both samples seen");
        assert_eq!(residual, residual_expected, "{name}: negative residuals");
        assert_eq!(
            zeros, zeros_expected,
            "{name}: (0, 0, 0) with a valid residual"
        );
        assert!(reader.finish(&mut sources).is_empty(), "{name}");
    }
}

/// `skelc markers --format json` on a real C3D: the TRC keys, then the
/// processor and the storage.
#[test]
fn markers_json_has_the_trc_keys_and_the_c3d_facts() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(["markers", "--format", "json"])
        .arg(Path::new(DIR).join("c3dorg_s01_Eb015vr.c3d"))
        .output()
        .expect("run skelc");
    assert_eq!(out.status.code(), Some(0));
    let v: Value = serde_json::from_slice(&out.stdout).expect("json");
    // The keys in the order written (a `Value` would sort them).
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let keys: Vec<&str> = text
        .lines()
        .filter_map(|l| l.strip_prefix("  \""))
        .filter_map(|l| l.split('"').next())
        .collect();
    assert_eq!(
        keys,
        [
            "file",
            "markers",
            "frames",
            "first_frame",
            "last_frame",
            "rate",
            "units",
            "missing",
            "zeros",
            "first_time",
            "last_time",
            "empty",
            "nan",
            "keep_zeros",
            "processor",
            "storage"
        ]
    );
    assert_eq!(v["processor"], "DEC");
    assert_eq!(v["storage"], "float");
    assert_eq!(v["frames"], 450);
    assert_eq!(v["missing"]["PV2"], 59);
}

/// The per-marker objects of `skelc markers --format json` of every real
/// C3D have one key per point, even where labels repeat (two of the
/// files): `markers[i]` keys point i's counts, which are the reference
/// reader's. A repeated label is `LABEL#N` from its second point on.
#[test]
fn markers_json_keys_every_point_once_even_when_labels_repeat() {
    let mut repeated = 0;
    for (name, r) in references() {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_skelc"))
            .args(["markers", "--format", "json", "--keep-zeros"])
            .arg(Path::new(DIR).join(&name))
            .output()
            .expect("run skelc");
        assert_eq!(out.status.code(), Some(0), "{name}");
        let v: Value = serde_json::from_slice(&out.stdout).expect("json");
        let labels = r["labels"].as_array().expect("labels");
        let keys: Vec<&str> = v["markers"]
            .as_array()
            .expect("markers")
            .iter()
            .map(|k| k.as_str().expect("a key"))
            .collect();
        assert_eq!(keys.len(), labels.len(), "{name}");
        let mut seen = std::collections::HashSet::new();
        for (i, (key, label)) in keys.iter().zip(labels).enumerate() {
            let label = label.as_str().expect("label");
            assert!(seen.insert(*key), "{name}: `{key}` twice");
            if *key != label {
                assert_eq!(*key, format!("{label}#{}", i + 1), "{name}");
                repeated += 1;
            }
            for (field, reference) in [("missing", "missing"), ("zeros", "zero_xyz_valid")] {
                assert_eq!(
                    v[field][key],
                    r[reference][i],
                    "{name}: {field} of `{key}` (point {})",
                    i + 1
                );
            }
        }
        // A `Value` keeps one entry per distinct key: as many as points.
        for field in ["missing", "zeros", "empty", "nan"] {
            let object = v[field].as_object().expect("an object");
            assert_eq!(object.len(), labels.len(), "{name}: {field}");
        }
    }
    // c3dorg_s16_giant (`100000` ten times, `100001` twice) and
    // c3dorg_s28_dynamic (eight labels twice).
    assert_eq!(repeated, 9 + 1 + 8);
}

/// The human table of a BTS file that repeats eight labels names each
/// point as the JSON keys do.
#[test]
fn markers_table_names_repeated_labels_by_their_point() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(["markers"])
        .arg(Path::new(DIR).join("c3dorg_s28_dynamic.C3D"))
        .env("NO_COLOR", "1")
        .output()
        .expect("run skelc");
    assert_eq!(out.status.code(), Some(0));
    let stdout = String::from_utf8_lossy(&out.stdout).replace(DIR, "tests/data/c3d/");
    insta::assert_snapshot!(stdout);
}
