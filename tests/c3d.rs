//! C3D files written in the test (`c3d_support`): every processor and
//! storage, the header fallbacks, labels, analog data, damaged files cut
//! or broken at every section, and a C3D written from a TRC giving the
//! same `build` output as the TRC.

mod c3d_support;

use std::io::Cursor;

use c3d_support::{C3d, Proc};
use skelc::capture::{self, CaptureReader, Frame, GapKind, OpenOptions};
use skelc::diagnostics::{render, Diagnostic};
use skelc::source::SourceMap;

type Opened = Result<(CaptureReader<Cursor<Vec<u8>>>, Vec<Diagnostic>), Vec<Diagnostic>>;

fn open(name: &str, bytes: Vec<u8>, sources: &mut SourceMap) -> Opened {
    capture::open(name, Cursor::new(bytes), sources, OpenOptions::default())
}

/// Every frame, or the first error.
fn read_all(
    reader: &mut CaptureReader<Cursor<Vec<u8>>>,
    sources: &mut SourceMap,
) -> Result<Vec<Frame>, Diagnostic> {
    let mut frames = Vec::new();
    let mut frame = Frame::default();
    while reader.next_frame(&mut frame, sources)? {
        frames.push(frame.clone());
    }
    Ok(frames)
}

/// Every label inside its file, and the diagnostics render.
fn check_labels(diagnostics: &[Diagnostic], sources: &SourceMap) {
    for d in diagnostics {
        for l in &d.labels {
            assert!(
                l.span.end as usize <= sources.text(l.span.file).len(),
                "{d:?}"
            );
        }
    }
    let text = render::render(render::Format::Short, diagnostics, sources, false);
    assert!(!text.is_empty() || diagnostics.is_empty());
}

fn sample(points: usize, frames: usize) -> Vec<Vec<Option<[f32; 3]>>> {
    (0..frames)
        .map(|f| {
            (0..points)
                .map(|p| {
                    if (f + p) % 7 == 3 {
                        None
                    } else {
                        Some([
                            100.0 + p as f32 * 10.5 + f as f32,
                            -200.25 + f as f32 * 0.5,
                            900.0 - p as f32,
                        ])
                    }
                })
                .collect()
        })
        .collect()
}

#[test]
fn every_processor_and_storage_reads_back() {
    let labels = ["LASI", "RASI", "Subject01:LKNE", "r should"];
    for processor in [Proc::Intel, Proc::Dec, Proc::Mips] {
        for scale in [-0.5f32, 0.25] {
            let mut c3d = C3d::new(&labels, sample(4, 12));
            c3d.processor = processor;
            c3d.scale = scale;
            c3d.rate = 120.0;
            c3d.first_frame = 40;
            c3d.analog_words = 6;
            c3d.label_width = 16;
            let mut sources = SourceMap::new();
            let (mut reader, warnings) =
                open("take.c3d", c3d.bytes(), &mut sources).expect("opens");
            assert!(warnings.is_empty(), "{warnings:?}");
            let header = reader.header().clone();
            let info = header.c3d.clone().expect("C3D");
            let what = format!("{processor:?} {scale}");
            assert_eq!(header.data_rate, 120.0, "{what}");
            let names: Vec<&str> = header.markers.iter().map(|m| m.name.as_str()).collect();
            assert_eq!(names, labels, "{what}");
            assert_eq!(
                info.storage.name(),
                if scale < 0.0 { "float" } else { "integer" }
            );
            let frames = read_all(&mut reader, &mut sources).expect("frames");
            assert_eq!(frames.len(), 12, "{what}");
            for (f, frame) in frames.iter().enumerate() {
                assert_eq!(frame.number, 40 + f as i64);
                assert!((frame.time - f as f64 / 120.0).abs() < 1e-12);
                for (p, want) in c3d.frames[f].iter().enumerate() {
                    match (frame.positions[p], want) {
                        (Some(got), Some(want)) => {
                            for (g, w) in got.to_array().iter().zip(want) {
                                let tolerance = if scale < 0.0 { 0.0 } else { 0.125 };
                                assert!(
                                    (g - f64::from(*w)).abs() <= tolerance,
                                    "{what}: {got:?} {want:?}"
                                );
                            }
                        }
                        (None, None) => assert_eq!(frame.gaps[p], Some(GapKind::Residual)),
                        other => panic!("{what}: frame {f} point {p}: {other:?}"),
                    }
                }
            }
        }
    }
}

#[test]
fn a_c3d_is_recognised_by_its_content_not_its_name() {
    let c3d = C3d::new(&["A"], sample(1, 2));
    for name in ["take.trc", "take", "take.C3D"] {
        let mut sources = SourceMap::new();
        let (reader, _) = open(name, c3d.bytes(), &mut sources).expect("opens");
        assert!(matches!(reader, CaptureReader::C3d(_)), "{name}");
    }
    let mut sources = SourceMap::new();
    let trc = b"PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t1\t1\tmm\nFrame#\tTime\tA\n\t\tX1\tY1\tZ1\n1\t0\t1\t2\t3\n";
    let (reader, _) = open("x.trc", trc.to_vec(), &mut sources).expect("TRC opens");
    assert!(matches!(reader, CaptureReader::Trc(_)));
    let png = b"\x89PNG\r\n\x1a\n0000".to_vec();
    let errors = open("take.c3d", png, &mut sources).err().expect("refused");
    assert_eq!(errors[0].code.id, "E0310");
    assert!(
        errors[0].message.contains("a PNG image"),
        "{}",
        errors[0].message
    );
}

#[test]
fn missing_point_parameters_fall_back_on_the_header() {
    let mut c3d = C3d::new(&["A", "B"], sample(2, 5));
    c3d.header_only = true;
    c3d.units = None;
    c3d.rate = 50.0;
    c3d.analog_words = 3;
    let mut sources = SourceMap::new();
    let (mut reader, warnings) = open("bts.c3d", c3d.bytes(), &mut sources).expect("opens");
    assert_eq!(reader.header().data_rate, 50.0);
    let codes: Vec<&str> = warnings.iter().map(|w| w.code.id).collect();
    assert_eq!(codes, ["W0310"]);
    check_labels(&warnings, &sources);
    let frames = read_all(&mut reader, &mut sources).expect("frames");
    assert_eq!(frames.len(), 5);
    assert_eq!(frames[0].positions[0].map(|p| p.x), Some(100.0));

    // --capture-unit gives the unit, and there is nothing to warn about.
    let options = OpenOptions {
        unit: Some(skelc::syntax::ast::Unit::M),
    };
    let (reader, warnings) =
        capture::open("bts.c3d", Cursor::new(c3d.bytes()), &mut sources, options).expect("opens");
    assert!(warnings.is_empty());
    assert_eq!(reader.header().units, skelc::syntax::ast::Unit::M);
}

#[test]
fn more_than_255_labels_continue_in_labels2_and_used_decides() {
    let labels: Vec<String> = (0..300).map(|i| format!("M{i}")).collect();
    let refs: Vec<&str> = labels.iter().map(|s| s.as_str()).collect();
    let c3d = C3d::new(&refs, sample(300, 2));
    let mut sources = SourceMap::new();
    let (reader, warnings) = open("many.c3d", c3d.bytes(), &mut sources).expect("opens");
    assert!(warnings.is_empty(), "{warnings:?}");
    let names: Vec<&str> = reader
        .header()
        .markers
        .iter()
        .map(|m| m.name.as_str())
        .collect();
    assert_eq!(names, refs);
    assert!(sources
        .text(reader.header().header_file)
        .contains("POINT:LABELS2[45] = \"M299\" (point 300)"));
}

/// More frames than the header's 16-bit words hold: the last frame comes
/// from TRIAL:ACTUAL_END_FIELD (two words).
#[test]
fn frames_past_65535_come_from_trial() {
    let frames: Vec<Vec<Option<[f32; 3]>>> = (0..70_000)
        .map(|f| vec![Some([f as f32, 1.0, 2.0])])
        .collect();
    let mut c3d = C3d::new(&["A"], frames);
    c3d.first_frame = 10;
    let mut sources = SourceMap::new();
    let (mut reader, _) = open("long.c3d", c3d.bytes(), &mut sources).expect("opens");
    assert_eq!(reader.header().c3d.as_ref().map(|c| c.frames), Some(70_000));
    let mut frame = Frame::default();
    let mut last = None;
    while reader.next_frame(&mut frame, &mut sources).expect("frame") {
        last = Some((frame.number, frame.positions[0].map(|p| p.x)));
    }
    assert_eq!(last, Some((70_009, Some(69_999.0))));
}

#[test]
fn empty_and_repeated_labels_are_warnings_and_the_file_is_read() {
    let c3d = C3d::new(&["c7", "", "c7", "sacrum", "  "], sample(5, 3));
    let mut sources = SourceMap::new();
    let (mut reader, warnings) = open("bts.c3d", c3d.bytes(), &mut sources).expect("opens");
    let codes: Vec<&str> = warnings.iter().map(|w| w.code.id).collect();
    assert_eq!(codes, ["W0312", "W0311"]);
    check_labels(&warnings, &sources);
    let names: Vec<&str> = reader
        .header()
        .markers
        .iter()
        .map(|m| m.name.as_str())
        .collect();
    assert_eq!(names, ["c7", "point 2", "c7", "sacrum", "point 5"]);
    assert_eq!(
        read_all(&mut reader, &mut sources).expect("frames").len(),
        3
    );
}

/// Cut the file at every section boundary and inside each section: always
/// an error with the byte offset (or the frames before the cut), never a
/// panic.
/// A file cut before its first whole frame is an error with the byte
/// offset; one cut later holds its whole frames, read, and the cut is one
/// warning (W0315) naming the last whole frame.
#[test]
fn a_truncated_file_is_an_error_or_its_whole_frames_with_a_warning() {
    let mut c3d = C3d::new(&["A", "B", "C"], sample(3, 4));
    c3d.analog_words = 2;
    let bytes = c3d.bytes();
    let (parameters, data, end) = c3d.layout();
    let frame = (end - data) / 4;
    let cuts = [
        0,
        1,
        2,
        100,
        parameters - 1,
        parameters,
        parameters + 3,
        parameters + 4,
        data - 1,
        data,
        data + 1,
        data + frame,
        data + frame + 7,
        end - 1,
    ];
    for cut in cuts {
        let mut sources = SourceMap::new();
        let name = "cut.c3d";
        match open(name, bytes[..cut].to_vec(), &mut sources) {
            Err(errors) => {
                check_labels(&errors, &sources);
                let message = &errors[0].message;
                assert!(
                    ["E0311", "E0310", "E0312"].contains(&errors[0].code.id),
                    "cut at {cut}: {message}"
                );
                if errors[0].code.id == "E0311" {
                    assert!(
                        message.contains(&format!("byte {cut}")),
                        "cut at {cut}: {message}"
                    );
                }
            }
            Ok((mut reader, _)) => {
                assert!(cut >= data, "cut at {cut} opened");
                let whole = (cut - data) / frame;
                let problem = if whole == 0 {
                    let error = read_all(&mut reader, &mut sources).expect_err("no whole frame");
                    assert_eq!(error.code.id, "E0311");
                    assert_eq!(reader.rows_read(), 0, "cut at {cut}");
                    error
                } else {
                    let frames = read_all(&mut reader, &mut sources).expect("whole frames");
                    assert_eq!(frames.len(), whole, "cut at {cut}");
                    let warnings = reader.finish(&mut sources);
                    assert_eq!(warnings.len(), 1, "cut at {cut}: {warnings:?}");
                    assert_eq!(warnings[0].code.id, "W0315");
                    assert!(
                        warnings[0]
                            .message
                            .ends_with(&format!("frame {whole} is the last whole frame")),
                        "{}",
                        warnings[0].message
                    );
                    warnings[0].clone()
                };
                assert!(
                    problem.message.contains(&format!("ends at byte {cut}")),
                    "{}",
                    problem.message
                );
                check_labels(&[problem], &sources);
            }
        }
    }
}

/// The bytes of `c3d` with the last parameter record's pointer (that of
/// POINT:LABELS, the writer's last) made garbage pointing far past the
/// section, as a MIPS/SGI writer of the C3D.org samples leaves it.
fn garbage_last_pointer(c3d: &C3d) -> Vec<u8> {
    let bytes = c3d.bytes();
    let labels = bytes
        .windows(6)
        .position(|w| w == b"LABELS")
        .expect("a LABELS record");
    let garbage = match c3d.processor {
        Proc::Mips => 0x3a7fu16.to_be_bytes(),
        _ => 0x3a7fu16.to_le_bytes(),
    };
    patched(&bytes, labels + 6, &garbage)
}

fn patched(bytes: &[u8], at: usize, with: &[u8]) -> Vec<u8> {
    let mut b = bytes.to_vec();
    b[at..at + with.len()].copy_from_slice(with);
    b
}

#[test]
fn bad_pointers_and_huge_counts_are_errors_not_panics() {
    let c3d = C3d::new(&["A", "B"], sample(2, 3));
    let bytes = c3d.bytes();
    // The first record is the POINT group: [5, -1, "POINT", next (2 bytes)].
    let group_pointer = 512 + 4 + 2 + 5;
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "pointer backwards",
            patched(&bytes, group_pointer, &(-40i16).to_le_bytes()),
            "E0312",
        ),
        ("no processor", patched(&bytes, 512 + 3, &[7]), "E0310"),
        (
            "parameters before the header ends",
            patched(&bytes, 0, &[1]),
            "E0310",
        ),
        (
            "parameters past the end",
            patched(&bytes, 0, &[30]),
            "E0311",
        ),
        (
            "255 parameter blocks",
            patched(&patched(&bytes, 512 + 2, &[255]), 16, &300u16.to_le_bytes()),
            "E0311",
        ),
        (
            "data inside the parameters",
            {
                let mut plain = c3d.clone();
                plain.header_only = true;
                patched(&plain.bytes(), 16, &2u16.to_le_bytes())
            },
            "E0312",
        ),
        (
            "a dimension past the section",
            {
                // USED follows the group record (10 bytes): [4, 1, "USED",
                // next, type, ndims, ...]; one dimension of 255 integers runs
                // past the 512-byte section.
                let used = 512 + 4 + 10;
                patched(&bytes, used + 2 + 4 + 2 + 1, &[1, 255])
            },
            "E0312",
        ),
    ];
    for (what, input, code) in cases {
        let mut sources = SourceMap::new();
        let errors = open("bad.c3d", input, &mut sources)
            .err()
            .unwrap_or_else(|| panic!("{what} opened"));
        assert_eq!(errors[0].code.id, code, "{what}: {}", errors[0].message);
        assert!(
            errors[0].message.contains("byte"),
            "{what}: {}",
            errors[0].message
        );
        check_labels(&errors, &sources);
    }

    // A pointer far past the section ends the chain there with a warning
    // (W0314): the first group's, and every parameter after it is left
    // out, so the header's fallbacks serve.
    let far = patched(&bytes, group_pointer, &(30000i16).to_le_bytes());
    let mut sources = SourceMap::new();
    let (_, warnings) = open("far.c3d", far, &mut sources).expect("opens");
    assert_eq!(warnings[0].code.id, "W0314", "{warnings:?}");
    assert!(warnings[0]
        .message
        .contains(&format!("(byte {group_pointer})")));
    check_labels(&warnings, &sources);

    // A frame count far above the data: the frames there are read, then
    // the cut is a warning; nothing is sized by the count.
    let mut huge = C3d::new(&["A"], sample(1, 2));
    huge.header_only = true;
    let mut bytes = huge.bytes();
    bytes[8..10].copy_from_slice(&65000u16.to_le_bytes());
    let mut sources = SourceMap::new();
    let (mut reader, _) = open("huge.c3d", bytes, &mut sources).expect("opens");
    let frames = read_all(&mut reader, &mut sources).expect("the whole frames");
    // The writer pads the data to a block: 512 bytes hold 32 frames.
    assert_eq!(frames.len(), 32);
    let warnings = reader.finish(&mut sources);
    assert_eq!(warnings[0].code.id, "W0315");
    assert!(
        warnings[0].notes[0].contains("declares 65000 frames"),
        "{:?}",
        warnings[0].notes
    );
}

/// A float POINT:USED (found by the fuzzer: 2e12 points made the reader
/// ask for 33 TB) is an error, and so is one that is not a count.
#[test]
fn a_point_count_no_c3d_can_hold_is_an_error() {
    for used in [2e12f32, -3.0, f32::NAN, 65536.0] {
        let mut c3d = C3d::new(&["A"], sample(1, 2));
        c3d.used_float = Some(used);
        let mut sources = SourceMap::new();
        let errors = open("used.c3d", c3d.bytes(), &mut sources)
            .err()
            .unwrap_or_else(|| panic!("{used} opened"));
        assert_eq!(errors[0].code.id, "E0313", "{used}: {}", errors[0].message);
        assert!(errors[0].message.contains("POINT:USED"));
        check_labels(&errors, &sources);
    }
    // A float count that is a count is read.
    let mut c3d = C3d::new(&["A", "B"], sample(2, 2));
    c3d.used_float = Some(2.0);
    let mut sources = SourceMap::new();
    let (reader, _) = open("used.c3d", c3d.bytes(), &mut sources).expect("opens");
    assert_eq!(reader.header().markers.len(), 2);
}

/// Random damage to a valid file never panics, and every label stays in
/// its file.
#[test]
fn random_damage_never_panics() {
    let mut c3d = C3d::new(&["LASI", "RASI", "LKNE"], sample(3, 6));
    c3d.analog_words = 4;
    let bytes = c3d.bytes();
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for _ in 0..3000 {
        let mut input = bytes.clone();
        for _ in 0..1 + next() % 6 {
            let at = (next() as usize) % input.len();
            input[at] = next() as u8;
        }
        if next() % 4 == 0 {
            let len = (next() as usize) % input.len();
            input.truncate(len);
        }
        let mut sources = SourceMap::new();
        match open("fuzz.c3d", input, &mut sources) {
            Ok((reader, warnings)) => {
                check_labels(&warnings, &sources);
                let (_, found) = reader.summarize(&mut sources);
                check_labels(&found, &sources);
            }
            Err(errors) => {
                assert!(!errors.is_empty());
                check_labels(&errors, &sources);
            }
        }
    }
}

// ---- the same take as TRC and as C3D ---------------------------------------

fn skelc(args: &[&str]) -> (String, String, i32) {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_skelc"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("run skelc");
    (
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
        output.status.code().unwrap_or(-1),
    )
}

/// The numbers of a JSON document, in order.
fn numbers(value: &serde_json::Value, out: &mut Vec<f64>) {
    match value {
        serde_json::Value::Number(n) => out.push(n.as_f64().unwrap_or(f64::NAN)),
        serde_json::Value::Array(a) => a.iter().for_each(|v| numbers(v, out)),
        serde_json::Value::Object(o) => o.values().for_each(|v| numbers(v, out)),
        _ => {}
    }
}

/// `examples/human/capture.trc` rounded to f32 (what a float C3D holds),
/// written once as TRC and once as C3D: `skelc build` gives the same
/// skeleton from both, within 1e-6.
#[test]
fn a_c3d_written_from_a_trc_builds_the_same_skeleton() {
    let root = env!("CARGO_MANIFEST_DIR");
    let trc = std::fs::read(format!("{root}/examples/human/capture.trc")).expect("capture");
    let mut sources = SourceMap::new();
    let (mut reader, _) = open("capture.trc", trc, &mut sources).expect("TRC");
    let header = reader.header().clone();
    let frames = read_all(&mut reader, &mut sources).expect("rows");
    let rounded: Vec<Vec<Option<[f32; 3]>>> = frames
        .iter()
        .map(|f| {
            f.positions
                .iter()
                .map(|p| p.map(|p| [p.x as f32, p.y as f32, p.z as f32]))
                .collect()
        })
        .collect();
    let names: Vec<&str> = header.markers.iter().map(|m| m.name.as_str()).collect();
    let rate = header.data_rate;

    let dir = tempfile::tempdir().expect("temp dir");
    let mut text = String::from("PathFileType\t4\t(X/Y/Z)\tround.trc\n");
    text.push_str("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n");
    text.push_str(&format!(
        "{rate}\t{rate}\t{}\t{}\t{}\n",
        rounded.len(),
        names.len(),
        header.units.suffix()
    ));
    text.push_str("Frame#\tTime");
    for n in &names {
        text.push_str(&format!("\t{n}\t\t"));
    }
    text.push_str("\n\t");
    for i in 1..=names.len() {
        text.push_str(&format!("\tX{i}\tY{i}\tZ{i}"));
    }
    text.push_str("\n\n");
    for (f, frame) in rounded.iter().enumerate() {
        text.push_str(&format!("{}\t{}", f + 1, f as f64 / rate));
        for p in frame {
            match p {
                Some([x, y, z]) => text.push_str(&format!(
                    "\t{}\t{}\t{}",
                    f64::from(*x),
                    f64::from(*y),
                    f64::from(*z)
                )),
                None => text.push_str("\t\t\t"),
            }
        }
        text.push('\n');
    }
    let trc_path = dir.path().join("round.trc");
    std::fs::write(&trc_path, text).expect("write trc");
    let mut c3d = C3d::new(&names, rounded);
    c3d.rate = rate as f32;
    c3d.units = Some(header.units.suffix().to_string());
    c3d.label_width = 4;
    c3d.analog_words = 8;
    let c3d_path = dir.path().join("round.c3d");
    std::fs::write(&c3d_path, c3d.bytes()).expect("write c3d");

    let skel = format!("{root}/examples/human/human.skel");
    let build = |capture: &std::path::Path, flag: &str, extra: &[&str]| {
        let capture = capture.display().to_string();
        let mut args = vec![
            "build",
            skel.as_str(),
            flag,
            capture.as_str(),
            "--emit",
            "json",
        ];
        args.extend(extra);
        let (out, err, code) = skelc(&args);
        assert_eq!(code, 0, "{err}");
        let value: serde_json::Value = serde_json::from_str(&out).expect("json");
        let mut found = Vec::new();
        numbers(&value, &mut found);
        found
    };
    for extra in [
        &[][..],
        &["--mean", "30..250"],
        &["--frame", "100"],
        &["--animate", "30..60"],
    ] {
        let from_trc = build(&trc_path, "--trc", extra);
        let from_c3d = build(&c3d_path, "--capture", extra);
        assert_eq!(from_trc.len(), from_c3d.len());
        assert!(from_trc.len() > 30);
        for (a, b) in from_trc.iter().zip(&from_c3d) {
            assert!((a - b).abs() <= 1e-6, "{extra:?}: {a} vs {b}");
        }
    }
}

// ---- the inputs of the diagnostic cases ------------------------------------

/// The C3D inputs of the `tests/diagnostics/` cases (and of a fuzz
/// regression), made here so that
/// they can be checked and remade: `SKELC_WRITE_CASES=1 cargo test --test
/// c3d case_inputs` writes them.
fn case_inputs() -> Vec<(&'static str, Vec<u8>)> {
    let frames = |points: usize, n: usize| sample(points, n);
    let base = |labels: &[&str]| {
        let mut c = C3d::new(labels, frames(labels.len(), 3));
        c.label_width = 4;
        c
    };
    let mut cases = Vec::new();
    let good = base(&["LASI", "RASI"]);
    cases.push((
        "E0310-not-a-c3d/take.c3d",
        patched(&good.bytes(), 512 + 3, &[7]),
    ));
    let (_, data, _) = good.layout();
    let mut cut = good.bytes();
    cut[8..10].copy_from_slice(&10u16.to_le_bytes());
    // Inside the first frame: no whole frame to read.
    cut.truncate(data + 10);
    cases.push(("E0311-truncated-c3d/take.c3d", cut));
    let mut cut = good.bytes();
    cut[8..10].copy_from_slice(&10u16.to_le_bytes());
    cut.truncate(data + 3 * 32 + 10);
    cases.push(("W0315-capture-cut-short-c3d/take.c3d", cut));
    cases.push((
        "W0314-c3d-pointer-past-section/take.c3d",
        garbage_last_pointer(&good),
    ));
    let group_pointer = 512 + 4 + 2 + 5;
    cases.push((
        "E0312-corrupt-c3d/take.c3d",
        patched(&good.bytes(), group_pointer, &(-40i16).to_le_bytes()),
    ));
    let mut no_rate = base(&["LASI", "RASI"]);
    no_rate.rate = 0.0;
    cases.push(("E0313-bad-c3d-parameter/take.c3d", no_rate.bytes()));
    let mut twice = base(&["LASI", "RASI", "c7", "c7"]);
    // No gaps: the case shows the one error.
    for frame in &mut twice.frames {
        for (p, point) in frame.iter_mut().enumerate() {
            point.get_or_insert([10.0 * p as f32, 20.0, 900.0]);
        }
    }
    cases.push(("E0314-ambiguous-c3d-label/take.c3d", twice.bytes()));
    let mut no_units = base(&["LASI", "RASI"]);
    no_units.units = None;
    no_units.header_only = true;
    cases.push(("W0310-c3d-units-assumed/take.c3d", no_units.bytes()));
    let repeated = base(&["c7", "RASI", "c7", "T10", "c7", "T10"]);
    cases.push(("W0311-c3d-duplicate-label/take.c3d", repeated.bytes()));
    // Motion Analysis: the second RANK and RKNE a gap in every frame.
    let mut gap_copies = base(&["RANK", "RKNE", "LASI", "RANK", "RKNE"]);
    for frame in &mut gap_copies.frames {
        for (p, point) in frame.iter_mut().enumerate() {
            *point = (p < 3).then_some([10.0 * p as f32, 20.0, 400.0]);
        }
    }
    cases.push((
        "W0311-c3d-duplicate-label-gap-copy/take.c3d",
        gap_copies.bytes(),
    ));
    cases.push(("E0401-marker-not-in-c3d/take.c3d", good.bytes()));
    let blank = base(&["LASI", "", "RASI", ""]);
    cases.push(("W0312-c3d-empty-label/take.c3d", blank.bytes()));
    // A fuzz finding, kept for `tests/fuzz.rs` to replay.
    let mut huge = base(&["A"]);
    huge.used_float = Some(2e12);
    cases.push((
        "../fuzz/regressions/c3d/point-count-of-2e12.c3d",
        huge.bytes(),
    ));
    cases
}

#[test]
fn case_inputs_are_current() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/diagnostics");
    let write = std::env::var_os("SKELC_WRITE_CASES").is_some();
    for (path, bytes) in case_inputs() {
        let path = root.join(path);
        if write {
            std::fs::create_dir_all(path.parent().expect("dir")).expect("mkdir");
            std::fs::write(&path, &bytes).expect("write");
        }
        let committed = std::fs::read(&path).unwrap_or_default();
        assert!(
            committed == bytes,
            "{} is stale: SKELC_WRITE_CASES=1 cargo test --test c3d case_inputs",
            path.display()
        );
    }
}

/// `skelc markers --format json` keys each point once: a repeated label
/// is `LABEL#N` (N its point), and again `#N` when the capture already
/// has a label spelt like that key.
#[test]
fn markers_json_keys_are_unique_whatever_the_labels() {
    let dir = tempfile::tempdir().expect("temp dir");
    let c3d = C3d::new(&["A", "B", "A", "A#3", "A"], sample(5, 2));
    let path = dir.path().join("take.c3d");
    std::fs::write(&path, c3d.bytes()).expect("write");
    let (out, err, code) = skelc(&["markers", "--format", "json", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(
        v["markers"],
        serde_json::json!(["A", "B", "A#3#3", "A#3", "A#5"])
    );
    assert_eq!(v["missing"].as_object().expect("object").len(), 5);
}

/// Every command that takes a capture reads a C3D by its content, named
/// `.dat` or `.trc` as well, under `--trc` and its alias `--capture`
/// (`--rest-trc` and `--rest-capture` for the static trial of
/// `--animate`): `markers`, `import --trc`, `check`, `build`.
#[test]
fn a_c3d_named_dat_or_trc_is_read_as_c3d_by_every_command() {
    let root = env!("CARGO_MANIFEST_DIR");
    let dir = tempfile::tempdir().expect("temp dir");
    let real = std::fs::read(format!(
        "{root}/tests/data/c3d/pycgm_59993_Frame_Static.c3d"
    ))
    .expect("the static trial");
    std::fs::write(dir.path().join("static.dat"), &real).expect("write");
    std::fs::write(dir.path().join("static.trc"), &real).expect("write");
    let run = |args: &[&str]| {
        let output = std::process::Command::new(env!("CARGO_BIN_EXE_skelc"))
            .current_dir(dir.path())
            .args(args)
            .env("NO_COLOR", "1")
            .output()
            .expect("run skelc");
        let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
        assert_eq!(output.status.code(), Some(0), "{args:?}: {stderr}");
        assert!(!stderr.contains("error"), "{args:?}: {stderr}");
        String::from_utf8_lossy(&output.stdout).into_owned()
    };
    for name in ["static.dat", "static.trc"] {
        let table = run(&["markers", name]);
        assert!(
            table.contains("format   C3D, Intel processor, float data"),
            "{table}"
        );
    }
    let model = format!("{root}/tests/data/vsk/pycgm_59993_Frame_SM.vsk");
    run(&[
        "import",
        &model,
        "--capture",
        "static.dat",
        "-o",
        "subject.skel",
    ]);
    run(&["import", &model, "--trc", "static.trc", "-o", "again.skel"]);
    // The import declares the subject's parameters: its `.vsk` gives them.
    for flag in ["--trc", "--capture"] {
        for name in ["static.dat", "static.trc"] {
            run(&["check", "subject.skel", flag, name]);
            let json = run(&[
                "build",
                "subject.skel",
                flag,
                name,
                "--params",
                &model,
                "--emit",
                "json",
            ]);
            assert!(json.contains("\"Pelvis\""), "{json}");
        }
    }
    for flag in ["--rest-trc", "--rest-capture"] {
        let mel = run(&[
            "build",
            "subject.skel",
            "--capture",
            "static.trc",
            "--params",
            &model,
            "--animate",
            "1..20",
            flag,
            "static.dat",
        ]);
        assert!(mel.contains("20 keys per channel"), "{flag}");
    }
}
