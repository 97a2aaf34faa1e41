//! Hand-written captures for the cases no real file has (names with spaces
//! and `Subject:` prefixes, over-long rows, `\r\r\n`, a truncated last row,
//! an empty file, a header only, ...). Each snapshot shows the input (TABs
//! as `→`, CRs as `␍`, a BOM as `<BOM>`), the frames read and the rendered
//! diagnostics.

use std::io::BufReader;

use skelc::capture::{Frame, GapKind, TrcReader};
use skelc::diagnostics::{render, Diagnostic};
use skelc::source::SourceMap;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/trc/");

struct Read {
    names: Vec<String>,
    frames: Vec<Frame>,
    diagnostics: Vec<Diagnostic>,
    sources: SourceMap,
}

/// Reads a fixture to the end, going on after row errors.
fn read(name: &str) -> Read {
    let bytes = std::fs::read(format!("{DIR}{name}")).unwrap();
    let mut sources = SourceMap::new();
    let mut frames = Vec::new();
    let (names, diagnostics) = match TrcReader::open(name, BufReader::new(&bytes[..]), &mut sources)
    {
        Err(errors) => (Vec::new(), errors),
        Ok((mut reader, mut diagnostics)) => {
            let names = reader
                .header()
                .markers
                .iter()
                .map(|m| m.name.clone())
                .collect();
            let mut frame = Frame::default();
            loop {
                match reader.next_frame(&mut frame, &mut sources) {
                    Ok(true) => frames.push(frame.clone()),
                    Ok(false) => break,
                    Err(d) => diagnostics.push(d),
                }
            }
            diagnostics.extend(reader.finish(&mut sources));
            (names, diagnostics)
        }
    };
    Read {
        names,
        frames,
        diagnostics,
        sources,
    }
}

fn visible(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes)
        .replace('\u{feff}', "<BOM>")
        .replace('\t', "→")
        .replace('\r', "␍")
}

fn snapshot(name: &str) -> Read {
    let result = read(name);
    let input = visible(&std::fs::read(format!("{DIR}{name}")).unwrap());
    let mut out = format!("{input}\n---\nmarkers: {:?}\n", result.names);
    for f in &result.frames {
        let cells: Vec<String> = f
            .positions
            .iter()
            .map(|p| p.map_or("-".into(), |p| format!("({}, {}, {})", p.x, p.y, p.z)))
            .collect();
        out.push_str(&format!(
            "line {}: frame {} at {} s: {}\n",
            f.line,
            f.number,
            f.time,
            cells.join(" ")
        ));
    }
    out.push_str("---\n");
    for d in &result.diagnostics {
        out.push_str(&render::human(d, &result.sources, false));
    }
    insta::assert_snapshot!(name.trim_end_matches(".trc"), out);
    result
}

fn codes(result: &Read) -> Vec<&'static str> {
    result.diagnostics.iter().map(|d| d.code.id).collect()
}

#[test]
fn names_with_spaces_and_subject_prefixes_are_opaque() {
    let r = snapshot("subject_prefixes.trc");
    assert_eq!(r.names, ["Subject01:LASI", "Subject01:RASI", "Left Knee"]);
    assert_eq!(r.frames.len(), 2);
    assert_eq!(
        r.frames[1].positions[2],
        Some(glam::DVec3::new(-7.1, -8.1, -9.1))
    );
    assert!(codes(&r).is_empty());
}

#[test]
fn an_over_long_row_is_an_error_on_its_line_and_the_others_still_read() {
    let r = snapshot("over_long_row.trc");
    assert_eq!(codes(&r), ["E0306"]);
    assert_eq!(
        r.frames.iter().map(|f| f.number).collect::<Vec<_>>(),
        [1, 3]
    );
}

#[test]
fn cr_cr_lf_line_ends_are_stripped() {
    let r = snapshot("cr_cr_lf.trc");
    assert!(codes(&r).is_empty());
    assert_eq!(
        r.frames[1].positions[1],
        Some(glam::DVec3::new(4.0, 5.0, 6.0))
    );
}

#[test]
/// A last row cut in the middle of the line (no line end, fewer cells
/// than the rows before) is a broken transfer: W0315, and the row is not
/// read, so its missing cells are no gaps.
fn a_truncated_last_row_is_a_warning_and_is_not_read() {
    let r = snapshot("truncated_last_row.trc");
    assert_eq!(codes(&r), ["W0315"]);
    assert_eq!(r.frames.len(), 2);
    assert!(r.frames.iter().all(|f| f.gaps.iter().all(Option::is_none)));
}

#[test]
fn an_empty_file_is_not_a_capture() {
    let r = snapshot("empty.trc");
    assert_eq!(codes(&r), ["E0301"]);
}

#[test]
fn a_header_without_rows_is_an_empty_capture() {
    let r = snapshot("header_only.trc");
    assert_eq!(codes(&r), ["E0308"]);
}

#[test]
fn duplicate_marker_names_are_an_error() {
    let r = snapshot("duplicate_marker.trc");
    assert_eq!(codes(&r), ["E0305"]);
}

#[test]
fn unknown_units_are_an_error_on_the_units() {
    let r = snapshot("unknown_units.trc");
    assert_eq!(codes(&r), ["E0304"]);
}

#[test]
fn a_cell_that_is_not_a_number_is_an_error_on_the_cell() {
    let r = snapshot("bad_value.trc");
    assert_eq!(codes(&r), ["E0307"]);
}

#[test]
fn data_after_an_empty_line_and_frames_going_back_are_read_and_warned() {
    let r = snapshot("odd_layout.trc");
    assert_eq!(codes(&r), ["W0302", "W0302", "W0302"]);
    assert_eq!(r.frames.len(), 4);
}

#[test]
fn mixed_line_ends_padding_nan_zeros_and_short_rows() {
    let r = snapshot("mixed_line_ends.trc");
    assert!(codes(&r).is_empty());
    // Exact zeros are gaps, and each gap says how it is written.
    assert_eq!(
        r.frames[0].positions,
        [None, None, Some(glam::DVec3::new(7.0, 8.0, 9.0))]
    );
    assert_eq!(
        r.frames[0].gaps,
        [Some(GapKind::Zeros), Some(GapKind::NaN), None]
    );
    assert_eq!(r.frames[1].gaps, [None, Some(GapKind::Empty), None]);
    assert_eq!(r.frames[2].positions, [None, None, None]);
    assert_eq!(
        r.frames[2].gaps,
        [
            Some(GapKind::Zeros),
            Some(GapKind::Empty),
            Some(GapKind::Empty)
        ]
    );
}

#[test]
fn keep_zeros_reads_exact_zeros_as_positions() {
    let bytes = std::fs::read(format!("{DIR}mixed_line_ends.trc")).unwrap();
    let mut sources = SourceMap::new();
    let (reader, _) = TrcReader::open("m.trc", BufReader::new(&bytes[..]), &mut sources).unwrap();
    let mut reader = reader.keep_zeros(true);
    assert!(reader.keeps_zeros());
    let mut frame = Frame::default();
    assert!(reader.next_frame(&mut frame, &mut sources).unwrap());
    assert_eq!(frame.positions[0], Some(glam::DVec3::ZERO));
    assert_eq!(frame.gaps, [None, Some(GapKind::NaN), None]);
}

#[test]
fn header_counts_that_disagree_are_warnings_and_the_rows_win() {
    let r = snapshot("header_mismatch.trc");
    assert_eq!(codes(&r), ["W0301", "W0301"]);
    assert_eq!(r.names.len(), 2);
}

#[test]
fn a_file_that_does_not_start_with_path_file_type_is_not_a_capture() {
    let r = snapshot("not_a_trc.trc");
    assert_eq!(codes(&r), ["E0301"]);
}

#[test]
fn a_missing_required_key_is_a_header_error() {
    let r = snapshot("missing_key.trc");
    assert_eq!(codes(&r), ["E0303"]);
}

#[test]
fn a_bad_row_far_down_renders_with_its_real_line_number() {
    let mut text = String::from(
        "PathFileType\t4\t(X/Y/Z)\tbig.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t100000\t1\tmm\nFrame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n\n",
    );
    for i in 1..=80_000 {
        text.push_str(&format!("{i}\t0\t1\t2\t3\n"));
    }
    text.push_str("80001\t0\t1\t2\toops\n");
    let mut sources = SourceMap::new();
    let (mut reader, _) = TrcReader::open("big.trc", text.as_bytes(), &mut sources).unwrap();
    let mut frame = Frame::default();
    let error = loop {
        match reader.next_frame(&mut frame, &mut sources) {
            Ok(true) => {}
            Ok(false) => panic!("the bad row was not reported"),
            Err(d) => break d,
        }
    };
    let rendered = render::human(&error, &sources, false);
    assert!(rendered.contains("big.trc:80007:13"), "{rendered}");
    // Only the header and the bad row are kept, never the rows between.
    let kept: usize = (0..sources.len())
        .map(|i| sources.text(skelc::source::FileId(i as u32)).len())
        .sum();
    assert!(kept < 400, "{kept} bytes kept");
}

/// A deterministic byte mutator: no input may make the reader panic.
#[test]
fn mangled_captures_never_panic() {
    let seeds: Vec<Vec<u8>> = [
        "mixed_line_ends.trc",
        "subject_prefixes.trc",
        "odd_layout.trc",
    ]
    .iter()
    .map(|f| std::fs::read(format!("{DIR}{f}")).unwrap())
    .collect();
    let alphabet = b"\t\r\n ,.-+eE0123456789nNaA:#\xEF\xBB\xBF\xFF";
    let mut state = 0x1234_5678_u64;
    let mut next = move |n: usize| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 33) as usize) % n.max(1)
    };
    for round in 0..3000 {
        let mut bytes = seeds[round % seeds.len()].clone();
        for _ in 0..1 + next(8) {
            let at = next(bytes.len() + 1);
            match next(3) {
                0 if at < bytes.len() => {
                    bytes.remove(at);
                }
                1 if at < bytes.len() => bytes[at] = alphabet[next(alphabet.len())],
                _ => bytes.insert(at, alphabet[next(alphabet.len())]),
            }
        }
        let mut sources = SourceMap::new();
        if let Ok((mut reader, _)) = TrcReader::open("m.trc", &bytes[..], &mut sources) {
            let mut frame = Frame::default();
            while let Ok(true) | Err(_) = reader.next_frame(&mut frame, &mut sources) {}
            for d in reader.finish(&mut sources) {
                render::human(&d, &sources, false);
            }
        }
    }
}
