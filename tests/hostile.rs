//! The hostile-input table: each row is an input that a broken, foreign or
//! malicious file could hold, and the diagnostic code skelc must answer it
//! with. Large inputs are generated in code. See `docs/robustness.md`.

use std::io::{BufRead, Read};

use skelc::capture::{TrcReader, MAX_LINE_BYTES};
use skelc::diagnostics::Diagnostic;
use skelc::source::SourceMap;

/// A capture header for `markers` markers named `M1`, `M2`, ...
fn trc_header(markers: usize) -> String {
    let mut text = String::from(
        "PathFileType\t4\t(X/Y/Z)\tcap.trc\n\
         DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n",
    );
    text.push_str(&format!(
        "100\t100\t1\t{markers}\tmm\t100\t1\t1\nFrame#\tTime"
    ));
    for i in 1..=markers {
        text.push_str(&format!("\tM{i}\t\t"));
    }
    text.push_str("\n\t");
    for i in 1..=markers {
        text.push_str(&format!("\tX{i}\tY{i}\tZ{i}"));
    }
    text.push('\n');
    text
}

/// Reads a whole capture the way `skelc markers` does and returns every
/// diagnostic with the source map its labels point into.
fn read_trc(input: impl BufRead) -> (Vec<Diagnostic>, SourceMap) {
    let mut sources = SourceMap::new();
    match TrcReader::open("cap.trc", input, &mut sources) {
        Err(problems) => (problems, sources),
        Ok((reader, mut diagnostics)) => {
            let (_, found) = reader.summarize(&mut sources);
            diagnostics.extend(found);
            (diagnostics, sources)
        }
    }
}

/// A reader of `len` bytes of `fill` after `prefix`, made as it is read:
/// a line far longer than memory should hold, without holding it here.
struct Endless {
    prefix: std::io::Cursor<Vec<u8>>,
    fill: u8,
    left: u64,
}

impl Read for Endless {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.prefix.read(buf)?;
        if n > 0 {
            return Ok(n);
        }
        let n = (buf.len() as u64).min(self.left) as usize;
        buf[..n].fill(self.fill);
        self.left -= n as u64;
        Ok(n)
    }
}

fn codes(diagnostics: &[Diagnostic]) -> Vec<&'static str> {
    diagnostics.iter().map(|d| d.code.id).collect()
}

#[test]
fn a_data_row_longer_than_the_line_limit_is_refused_with_e0007() {
    let input = Endless {
        prefix: std::io::Cursor::new(format!("{}1\t0.0\t", trc_header(1)).into_bytes()),
        fill: b'7',
        left: MAX_LINE_BYTES as u64 + 10,
    };
    let (diagnostics, sources) = read_trc(std::io::BufReader::new(input));
    assert_eq!(codes(&diagnostics), ["E0007"]);
    let label = diagnostics[0].primary().expect("a primary label");
    // The label shows the start of line 6 only, not the whole line.
    assert_eq!(
        sources
            .get(label.span.file)
            .line_column(label.span.start as usize),
        (6, 1)
    );
    assert!(sources.slice(label.span).len() <= 80);
    let expected = format!("line 6 of `cap.trc` is {} bytes long", MAX_LINE_BYTES + 16);
    assert!(
        diagnostics[0].message.starts_with(&expected),
        "{}",
        diagnostics[0].message
    );
}

#[test]
fn a_header_line_longer_than_the_line_limit_is_refused_with_e0007() {
    let input = Endless {
        prefix: std::io::Cursor::new(b"PathFileType\t4\t".to_vec()),
        fill: b'x',
        left: MAX_LINE_BYTES as u64,
    };
    let (diagnostics, _) = read_trc(std::io::BufReader::new(input));
    assert_eq!(codes(&diagnostics), ["E0007"]);
    assert!(diagnostics[0].message.starts_with("line 1 of"));
}
