//! One data row: frame number, time, then X Y Z per marker.
//!
//! This is the hot path of a 190 MB capture, so it works on the line's
//! bytes in place: each cell is parsed straight from the line with
//! `fast-float2` (measured faster than `str::parse` in
//! `benches/trc_read.rs`), and only cells that do not parse cleanly up to
//! their TAB (padding, empties, `NaN`, junk) take the slower path that
//! finds the field's end and trims it.
//!
//! A consumer that needs only some markers (a build needs the skeleton's)
//! has the others checked but not converted: a plain decimal is only
//! scanned, which costs a fraction of its conversion, and anything else
//! takes the full path, so a row is refused exactly as it would be read
//! whole.

use std::ops::Range;

use glam::DVec3;

use super::{Frame, GapKind};

/// Why a row could not be read. Byte ranges are into the line.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum RowProblem {
    /// Non-empty cells beyond the last marker's columns.
    TooLong { values: usize, extra: Range<usize> },
    /// A cell that is not a number (`column` is the 0-based TAB field).
    BadCell { column: usize, range: Range<usize> },
}

/// What one cell holds.
enum Cell {
    Value(f64),
    /// Empty or blank.
    Missing(Range<usize>),
    /// `NaN` in any case.
    NaN(Range<usize>),
    /// The row ended before this cell: missing too.
    Absent,
    Bad(Range<usize>),
}

struct Cursor<'a> {
    line: &'a [u8],
    /// Start of the next field; meaningless once `done`.
    pos: usize,
    done: bool,
}

fn trim(line: &[u8], range: Range<usize>) -> Range<usize> {
    let field = line.get(range.clone()).unwrap_or(b"");
    let start = field.iter().position(|b| !b.is_ascii_whitespace());
    match start {
        None => range.start..range.start,
        Some(s) => {
            let e = field
                .iter()
                .rposition(|b| !b.is_ascii_whitespace())
                .map_or(s, |e| e + 1);
            range.start + s..range.start + e
        }
    }
}

impl<'a> Cursor<'a> {
    /// The byte range of the next field (untrimmed), advancing past it.
    fn next_field(&mut self) -> Option<Range<usize>> {
        if self.done {
            return None;
        }
        let rest = self.line.get(self.pos..).unwrap_or(b"");
        let start = self.pos;
        match memchr::memchr(b'\t', rest) {
            Some(i) => {
                self.pos += i + 1;
                Some(start..start + i)
            }
            None => {
                self.done = true;
                Some(start..self.line.len())
            }
        }
    }

    /// Passes over the next cell as [`Cursor::next_value`] would read it,
    /// without converting it: `Err` with its range where it is not a
    /// number. Only a plain decimal (`-12.345`) is scanned; anything else
    /// is read.
    #[inline]
    fn skip_value(&mut self) -> Result<(), Range<usize>> {
        if let Some(used) = self.line.get(self.pos..).and_then(plain_decimal) {
            match self.line.get(self.pos + used) {
                None => {
                    self.done = true;
                    return Ok(());
                }
                Some(b'\t') => {
                    self.pos += used + 1;
                    return Ok(());
                }
                Some(_) => {}
            }
        }
        match self.next_value() {
            Cell::Bad(range) => Err(range),
            _ => Ok(()),
        }
    }

    #[inline]
    fn next_value(&mut self) -> Cell {
        if self.done {
            return Cell::Absent;
        }
        let start = self.pos;
        let rest = self.line.get(start..).unwrap_or(b"");
        if let Ok((value, used)) = fast_float2::parse_partial::<f64, _>(rest) {
            let clean_end = match rest.get(used) {
                None => {
                    self.done = true;
                    true
                }
                Some(b'\t') => {
                    self.pos += used + 1;
                    true
                }
                Some(_) => false,
            };
            if clean_end {
                return classify(value, start..start + used);
            }
        }
        let Some(field) = self.next_field() else {
            return Cell::Absent;
        };
        let trimmed = trim(self.line, field);
        if trimmed.is_empty() {
            return Cell::Missing(trimmed);
        }
        let text = self.line.get(trimmed.clone()).unwrap_or(b"");
        match fast_float2::parse::<f64, _>(text) {
            Ok(value) => classify(value, trimmed),
            Err(_) => Cell::Bad(trimmed),
        }
    }
}

/// The length of the plain decimal at the start of `text`: an optional
/// `-`, 1 to 64 digits, then optionally `.` and at least one digit; `None`
/// when `text` does not start with one. Such a number is finite (64 digits
/// are far below `f64::MAX`), so `fast-float2` reads it as a value.
#[inline]
fn plain_decimal(text: &[u8]) -> Option<usize> {
    let start = usize::from(text.first() == Some(&b'-'));
    let digits = |from: usize| {
        text.get(from..)
            .unwrap_or(b"")
            .iter()
            .take_while(|b| b.is_ascii_digit())
            .count()
    };
    let whole = digits(start);
    if whole == 0 || whole > 64 {
        return None;
    }
    let end = start + whole;
    if text.get(end) != Some(&b'.') {
        return Some(end);
    }
    match digits(end + 1) {
        0 => None,
        fraction => Some(end + 1 + fraction),
    }
}

#[inline]
fn classify(value: f64, range: Range<usize>) -> Cell {
    if value.is_finite() {
        Cell::Value(value)
    } else if value.is_nan() {
        Cell::NaN(range)
    } else {
        Cell::Bad(range)
    }
}

fn parse_frame_number(text: &[u8]) -> Option<i64> {
    let text = std::str::from_utf8(text).ok()?;
    text.parse::<i64>().ok().or_else(|| {
        // Some writers print the frame number as a float (`12.0`).
        text.parse::<f64>()
            .ok()
            .filter(|v| v.fract() == 0.0 && v.abs() < 9.0e15)
            .map(|v| v as i64)
    })
}

/// Parses `line` (line end removed) into `frame`, reusing its buffers.
/// An exact (0, 0, 0) triple is a gap unless `keep_zeros` is set. With
/// `read`, only the markers it marks are converted; the others' cells are
/// checked, and they are left `None` with no gap.
pub(crate) fn parse_row(
    line: &[u8],
    markers: usize,
    keep_zeros: bool,
    read: Option<&[bool]>,
    frame: &mut Frame,
) -> Result<(), RowProblem> {
    let mut cursor = Cursor {
        line,
        pos: 0,
        done: false,
    };
    let number_field = cursor.next_field().unwrap_or(0..0);
    let number_range = trim(line, number_field);
    frame.number = line
        .get(number_range.clone())
        .and_then(parse_frame_number)
        .ok_or(RowProblem::BadCell {
            column: 0,
            range: number_range,
        })?;
    frame.time = match cursor.next_value() {
        Cell::Value(time) => time,
        Cell::Missing(range) | Cell::NaN(range) | Cell::Bad(range) => {
            return Err(RowProblem::BadCell { column: 1, range })
        }
        Cell::Absent => {
            return Err(RowProblem::BadCell {
                column: 1,
                range: line.len()..line.len(),
            })
        }
    };
    frame.positions.clear();
    frame.positions.reserve(markers);
    frame.gaps.clear();
    frame.gaps.reserve(markers);
    for marker in 0..markers {
        if read.is_some_and(|read| !read.get(marker).copied().unwrap_or(false)) {
            for axis in 0..3 {
                cursor.skip_value().map_err(|range| RowProblem::BadCell {
                    column: 2 + 3 * marker + axis,
                    range,
                })?;
            }
            frame.positions.push(None);
            frame.gaps.push(None);
            continue;
        }
        let mut xyz = [0.0; 3];
        // The encoding of a gap: an empty cell wins over NaN, since a row
        // cut short or a blank cell is the stronger sign of no data.
        let mut gap = None;
        for (axis, slot) in xyz.iter_mut().enumerate() {
            match cursor.next_value() {
                Cell::Value(v) => *slot = v,
                Cell::Missing(_) | Cell::Absent => gap = Some(GapKind::Empty),
                Cell::NaN(_) => {
                    gap.get_or_insert(GapKind::NaN);
                }
                Cell::Bad(range) => {
                    return Err(RowProblem::BadCell {
                        column: 2 + 3 * marker + axis,
                        range,
                    })
                }
            }
        }
        if gap.is_none() && !keep_zeros && xyz == [0.0; 3] {
            gap = Some(GapKind::Zeros);
        }
        frame
            .positions
            .push(gap.is_none().then(|| DVec3::from_array(xyz)));
        frame.gaps.push(gap);
    }
    if cursor.done {
        return Ok(());
    }
    // Trailing TABs and blank padding are normal; anything else is data
    // the marker row does not account for.
    let rest_start = cursor.pos;
    let rest = line.get(rest_start..).unwrap_or(b"");
    let Some(last) = rest.iter().rposition(|b| !b.is_ascii_whitespace()) else {
        return Ok(());
    };
    let first = rest
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(0);
    let extra_fields = memchr::memchr_iter(b'\t', &rest[..=last]).count() + 1;
    Err(RowProblem::TooLong {
        values: 2 + 3 * markers + extra_fields,
        extra: rest_start + first..rest_start + last + 1,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(line: &str, markers: usize) -> Result<Frame, RowProblem> {
        let mut frame = Frame::default();
        parse_row(line.as_bytes(), markers, false, None, &mut frame).map(|()| frame)
    }

    #[test]
    fn cells_parse_with_padding_exponents_and_nan_in_any_case() {
        let frame = row("7\t  0.23\t-2.73E-01\t 5 \t6\tnAn\t1\t2\t\t\t", 3).unwrap();
        assert_eq!(frame.number, 7);
        assert_eq!(frame.time, 0.23);
        assert_eq!(
            frame.positions,
            vec![Some(DVec3::new(-0.273, 5.0, 6.0)), None, None]
        );
    }

    #[test]
    fn each_gap_says_how_it_is_written_and_zeros_are_gaps_unless_kept() {
        let line = "1\t0\t0\t0.0\t-0\tNaN\t1\t2\t\tnan\t3\t4\t5\t6";
        let frame = row(line, 5).unwrap();
        assert_eq!(
            frame.gaps,
            vec![
                Some(GapKind::Zeros),
                Some(GapKind::NaN),
                Some(GapKind::Empty),
                None,
                Some(GapKind::Empty)
            ]
        );
        assert_eq!(frame.positions[3], Some(DVec3::new(4.0, 5.0, 6.0)));
        assert_eq!(frame.positions[0], None);
        let mut kept = Frame::default();
        parse_row(line.as_bytes(), 5, true, None, &mut kept).unwrap();
        assert_eq!(kept.positions[0], Some(DVec3::ZERO));
        assert_eq!(kept.gaps[0], None);
        // A marker with one zero coordinate is a position.
        assert_eq!(row("1\t0\t0\t0\t1", 1).unwrap().gaps, vec![None]);
    }

    #[test]
    fn a_short_row_leaves_the_rest_missing() {
        let frame = row("1\t0.5\t1\t2\t3\t4", 3).unwrap();
        assert_eq!(
            frame.positions,
            vec![Some(DVec3::new(1.0, 2.0, 3.0)), None, None]
        );
        let frame = row("1\t0.5", 2).unwrap();
        assert_eq!(frame.positions, vec![None, None]);
    }

    #[test]
    fn an_over_long_row_names_its_extra_values() {
        let line = "1\t0\t1\t2\t3\t4\t5\t";
        assert_eq!(
            row(line, 1),
            Err(RowProblem::TooLong {
                values: 7,
                extra: 10..13
            })
        );
        // Trailing TABs and a trailing `TAB space` cell are padding.
        assert!(row("1\t0\t1\t2\t3\t\t\t \t", 1).is_ok());
    }

    #[test]
    fn junk_and_infinity_are_bad_cells() {
        assert_eq!(
            row("1\t0\t1\t2x\t3", 1),
            Err(RowProblem::BadCell {
                column: 3,
                range: 6..8
            })
        );
        assert!(matches!(
            row("1\t0\tinf\t2\t3", 1),
            Err(RowProblem::BadCell { column: 2, .. })
        ));
        assert!(matches!(
            row("x\t0\t1\t2\t3", 1),
            Err(RowProblem::BadCell { column: 0, .. })
        ));
        assert!(matches!(
            row("1\t\t1\t2\t3", 1),
            Err(RowProblem::BadCell { column: 1, .. })
        ));
    }

    #[test]
    fn unread_markers_are_left_empty_but_their_cells_still_checked() {
        let read = [true, false, true];
        let mut frame = Frame::default();
        let line = b"1\t0\t1\t2\t3\t-4.5\t5\t6\t7\t8\t9";
        parse_row(line, 3, false, Some(&read), &mut frame).unwrap();
        assert_eq!(
            frame.positions,
            vec![
                Some(DVec3::new(1.0, 2.0, 3.0)),
                None,
                Some(DVec3::new(7.0, 8.0, 9.0))
            ]
        );
        assert_eq!(frame.gaps, vec![None, None, None]);
        // Each cell text in the unread marker's middle column, and at the
        // row's end: refused exactly as a whole read refuses it, with the
        // same column and range.
        let long = format!("{}.5", "9".repeat(400));
        let cells = [
            "5",
            "-5",
            "12.345",
            "-0.000",
            "007",
            " 5 ",
            "\t",
            "",
            "NaN",
            "nan",
            "1e3",
            "-2.73E-01",
            "-",
            ".",
            "-.",
            "1.",
            ".5",
            "-.5",
            "1.2.3",
            "--1",
            "1-2",
            "+5",
            "inf",
            "-inf",
            "0x10",
            "1,5",
            "5x",
            "1 2",
            "\u{0}",
            &long,
        ];
        for cell in cells {
            for rest in ["\t6\t7\t8\t9", ""] {
                let line = format!("1\t0\t1\t2\t3\t4\t{cell}{rest}");
                let mut whole = Frame::default();
                let expected = parse_row(line.as_bytes(), 3, false, None, &mut whole);
                let mut some = Frame::default();
                let got = parse_row(line.as_bytes(), 3, false, Some(&read), &mut some);
                assert_eq!(got, expected, "{cell:?} then {rest:?}");
                if got.is_ok() {
                    assert_eq!(some.positions[0], whole.positions[0], "{cell:?}");
                    assert_eq!(some.positions[2], whole.positions[2], "{cell:?}");
                    assert_eq!(some.gaps[2], whole.gaps[2], "{cell:?}");
                }
            }
        }
        // Extra values after the last marker are refused whatever is read.
        let over = b"1\t0\t1\t2\t3\t4\t5\t6\t7\t8\t9\t10";
        assert!(matches!(
            parse_row(over, 3, false, Some(&[false, false, false]), &mut frame),
            Err(RowProblem::TooLong { values: 12, .. })
        ));
    }

    #[test]
    fn frame_numbers_may_be_written_as_floats_and_be_negative() {
        assert_eq!(row("12.0\t-0.5", 0).unwrap().number, 12);
        assert_eq!(row("-3\t-0.5", 0).unwrap().time, -0.5);
    }
}
