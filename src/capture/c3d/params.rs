//! The bytes of a C3D file: the processor's number formats, the header
//! block, and the parameter section's chain of group and parameter records.
//!
//! These helpers know nothing of spans: they return plain errors with the
//! byte offset, and `c3d::open` turns them into diagnostics.

/// The processor type in byte 4 of the parameter section: it decides the
/// byte order of every word and the float format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Processor {
    /// 84: little-endian words, IEEE floats.
    Intel,
    /// 85: little-endian words, VAX F floats (words swapped, another
    /// exponent bias).
    Dec,
    /// 86: big-endian words, IEEE floats.
    Mips,
}

impl Processor {
    pub fn from_byte(byte: u8) -> Option<Processor> {
        match byte {
            84 => Some(Processor::Intel),
            85 => Some(Processor::Dec),
            86 => Some(Processor::Mips),
            _ => None,
        }
    }

    /// `Intel`, `DEC`, `MIPS`: the names the C3D documentation uses.
    pub fn name(self) -> &'static str {
        match self {
            Processor::Intel => "Intel",
            Processor::Dec => "DEC",
            Processor::Mips => "MIPS",
        }
    }

    pub fn i16(self, b: [u8; 2]) -> i16 {
        match self {
            Processor::Mips => i16::from_be_bytes(b),
            _ => i16::from_le_bytes(b),
        }
    }

    pub fn u16(self, b: [u8; 2]) -> u16 {
        self.i16(b) as u16
    }

    pub fn f32(self, b: [u8; 4]) -> f64 {
        match self {
            Processor::Intel => f64::from(f32::from_le_bytes(b)),
            Processor::Mips => f64::from(f32::from_be_bytes(b)),
            Processor::Dec => dec_float(b),
        }
    }

    /// The 16-bit word at `offset` of `bytes`, `None` past the end.
    pub fn word_at(self, bytes: &[u8], offset: usize) -> Option<i16> {
        let b = bytes.get(offset..offset.checked_add(2)?)?;
        Some(self.i16([b[0], b[1]]))
    }

    /// The float at `offset` of `bytes`, `None` past the end.
    pub fn float_at(self, bytes: &[u8], offset: usize) -> Option<f64> {
        let b = bytes.get(offset..offset.checked_add(4)?)?;
        Some(self.f32([b[0], b[1], b[2], b[3]]))
    }
}

/// A VAX F float as the DEC processor stores it: two little-endian 16-bit
/// words, the high one first; sign, 8-bit exponent with bias 128 and a
/// 23-bit fraction after a hidden `0.1`. Decoded exactly into an f64.
pub fn dec_float(b: [u8; 4]) -> f64 {
    let high = u32::from(u16::from_le_bytes([b[0], b[1]]));
    let low = u32::from(u16::from_le_bytes([b[2], b[3]]));
    let bits = (high << 16) | low;
    let exponent = ((bits >> 23) & 0xff) as i32;
    if exponent == 0 {
        // Zero (a set sign bit with a zero exponent is a VAX "reserved
        // operand"; read as zero rather than fail).
        return 0.0;
    }
    let fraction = f64::from(bits & 0x7f_ffff) / f64::from(1u32 << 23);
    let magnitude = (0.5 + fraction / 2.0) * 2f64.powi(exponent - 128);
    if bits >> 31 == 1 {
        -magnitude
    } else {
        magnitude
    }
}

/// What the header block (the first 512 bytes) says, in the processor's
/// byte order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeaderBlock {
    /// Byte 1: the 1-based block of the parameter section.
    pub parameter_block: u8,
    /// Word 2: points per frame.
    pub points: u16,
    /// Word 3: analog samples per frame (channels x samples per frame).
    pub analog_words: u16,
    /// Words 4 and 5: the first and last frame.
    pub first_frame: u16,
    pub last_frame: u16,
    /// Words 7-8: the scale (negative: float storage).
    pub scale: f64,
    /// Word 9: the 1-based block of the data section.
    pub data_start: u16,
    /// Words 11-12: the frame rate.
    pub rate: f64,
}

impl HeaderBlock {
    /// Reads the header block; `block` holds 512 bytes.
    pub fn parse(block: &[u8], processor: Processor) -> HeaderBlock {
        let word = |n: usize| processor.word_at(block, 2 * (n - 1)).unwrap_or(0) as u16;
        let float = |n: usize| processor.float_at(block, 2 * (n - 1)).unwrap_or(0.0);
        HeaderBlock {
            parameter_block: block.first().copied().unwrap_or(0),
            points: word(2),
            analog_words: word(3),
            first_frame: word(4),
            last_frame: word(5),
            scale: float(7),
            data_start: word(9),
            rate: float(11),
        }
    }
}

/// The element type of a parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Char,
    Byte,
    Int,
    Float,
}

impl Kind {
    fn from_byte(b: i8) -> Option<Kind> {
        match b {
            -1 => Some(Kind::Char),
            1 => Some(Kind::Byte),
            2 => Some(Kind::Int),
            4 => Some(Kind::Float),
            _ => None,
        }
    }

    pub fn size(self) -> usize {
        match self {
            Kind::Char | Kind::Byte => 1,
            Kind::Int => 2,
            Kind::Float => 4,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Kind::Char => "text",
            Kind::Byte => "a byte",
            Kind::Int => "an integer",
            Kind::Float => "a float",
        }
    }
}

/// One parameter record.
#[derive(Debug, Clone)]
pub struct Parameter {
    /// The group's id (positive), matching a [`Group`].
    pub group: u8,
    pub name: String,
    pub kind: Kind,
    pub dims: Vec<usize>,
    /// Byte range of the values in the parameter section.
    pub data: std::ops::Range<usize>,
    /// Byte offset of the record in the file.
    pub offset: u64,
}

#[derive(Debug, Clone)]
pub struct Group {
    pub id: u8,
    pub name: String,
}

/// The parameter section, parsed: its bytes (at most 255 blocks) and its
/// records.
#[derive(Debug, Clone)]
pub struct Parameters {
    pub bytes: Vec<u8>,
    pub processor: Processor,
    pub groups: Vec<Group>,
    pub parameters: Vec<Parameter>,
    /// A record's pointer to the next that points past the section's end,
    /// where the chain was taken to end.
    pub stray_pointer: Option<StrayPointer>,
}

/// A pointer to the next record that points past the parameter section's
/// end: the chain ends at its record (which fitted), with a warning.
#[derive(Debug, Clone, PartialEq)]
pub struct StrayPointer {
    /// Byte offset of the pointer in the file.
    pub offset: u64,
    /// The record it ends (`POINT:LABELS`).
    pub record: String,
    /// Where it points, and where the section ends (byte offsets).
    pub target: u64,
    pub section_end: u64,
}

/// A damaged record: where and what.
#[derive(Debug, Clone, PartialEq)]
pub struct Damage {
    /// Byte offset in the file.
    pub offset: u64,
    pub what: String,
}

/// The most records read from one parameter section: 255 blocks of
/// 512 bytes hold fewer than 32,640 records of the smallest size (4 bytes
/// each); the limit stops a chain of pointers that loops.
const MAX_RECORDS: usize = 40_000;

impl Parameters {
    /// Parses the records of a parameter section (`bytes` starts with its
    /// 4-byte header). The chain ends at a record with a zero-length name,
    /// a zero pointer, the end of the section, or a pointer past it (kept
    /// in [`Parameters::stray_pointer`]). Only a record whose own bytes run
    /// past the section, or a pointer that goes backwards, is damage.
    pub fn parse(bytes: Vec<u8>, offset: u64, processor: Processor) -> Result<Parameters, Damage> {
        let mut groups = Vec::new();
        let mut parameters = Vec::new();
        let len = bytes.len();
        let at = |pos: usize| offset + pos as u64;
        let mut pos = 4usize;
        let mut stray_pointer = None;
        for _ in 0..MAX_RECORDS {
            if pos + 2 > len {
                break;
            }
            let name_len = usize::from((bytes[pos] as i8).unsigned_abs());
            let id = bytes[pos + 1] as i8;
            if name_len == 0 || id == 0 {
                break;
            }
            let name_end = pos + 2 + name_len;
            let pointer_end = name_end + 2;
            let Some(name_bytes) = bytes.get(pos + 2..name_end) else {
                return Err(Damage {
                    offset: at(pos),
                    what: "a record's name runs past the end of the parameter section".into(),
                });
            };
            let name = String::from_utf8_lossy(name_bytes).trim().to_string();
            let Some(next) = processor.word_at(&bytes, name_end) else {
                return Err(Damage {
                    offset: at(pos),
                    what: format!("the record `{name}` runs past the end of the parameter section"),
                });
            };
            if id < 0 {
                groups.push(Group {
                    id: id.unsigned_abs(),
                    name,
                });
            } else {
                let header_end = pointer_end + 2;
                let (Some(&kind_byte), Some(&dim_count)) =
                    (bytes.get(pointer_end), bytes.get(pointer_end + 1))
                else {
                    return Err(Damage {
                        offset: at(pos),
                        what: format!(
                            "the parameter `{name}` runs past the end of the parameter section"
                        ),
                    });
                };
                let Some(kind) = Kind::from_byte(kind_byte as i8) else {
                    return Err(Damage {
                        offset: at(pointer_end),
                        what: format!(
                            "the parameter `{name}` has the element size {}, not -1, 1, 2 or 4",
                            kind_byte as i8
                        ),
                    });
                };
                let dims_end = header_end + usize::from(dim_count);
                let Some(dim_bytes) = bytes.get(header_end..dims_end) else {
                    return Err(Damage {
                        offset: at(pos),
                        what: format!(
                            "the dimensions of `{name}` run past the end of the parameter section"
                        ),
                    });
                };
                let dims: Vec<usize> = dim_bytes.iter().map(|&d| usize::from(d)).collect();
                // At most 255 dimensions of at most 255: checked, since the
                // product is bounded by the section's size only once read.
                let count = dims
                    .iter()
                    .try_fold(1usize, |n, &d| n.checked_mul(d))
                    .unwrap_or(usize::MAX);
                let size = count.saturating_mul(kind.size());
                let data_end = dims_end.saturating_add(size);
                if data_end > len {
                    return Err(Damage {
                        offset: at(pos),
                        what: format!(
                            "the values of `{name}` ({size} bytes) run past the end of the parameter section at byte {}",
                            at(len)
                        ),
                    });
                }
                parameters.push(Parameter {
                    group: id.unsigned_abs(),
                    name,
                    kind,
                    dims,
                    data: dims_end..data_end,
                    offset: at(pos),
                });
            }
            if next == 0 {
                break;
            }
            if next < 0 {
                return Err(Damage {
                    offset: at(name_end),
                    what: format!(
                        "the pointer to the record after `{}` goes backwards ({next})",
                        record_name(&groups, &parameters)
                    ),
                });
            }
            let new = name_end + next as usize;
            if new >= len {
                // The last record of some writers points just past the
                // section. A pointer further out ends the chain too, as
                // py-c3d and ezc3d read it (a MIPS writer leaves garbage in
                // the last record's pointer): the record itself fitted, so
                // only the reader's word on it is owed.
                if new > len + 512 {
                    stray_pointer = Some(StrayPointer {
                        offset: at(name_end),
                        record: record_name(&groups, &parameters),
                        target: at(new),
                        section_end: at(len),
                    });
                }
                break;
            }
            pos = new;
        }
        Ok(Parameters {
            bytes,
            processor,
            groups,
            parameters,
            stray_pointer,
        })
    }

    /// A parameter by group and name, compared without case.
    pub fn get(&self, group: &str, name: &str) -> Option<&Parameter> {
        let ids: Vec<u8> = self
            .groups
            .iter()
            .filter(|g| g.name.eq_ignore_ascii_case(group))
            .map(|g| g.id)
            .collect();
        self.parameters
            .iter()
            .find(|p| ids.contains(&p.group) && p.name.eq_ignore_ascii_case(name))
    }

    fn values(&self, p: &Parameter) -> &[u8] {
        self.bytes.get(p.data.clone()).unwrap_or(&[])
    }

    /// The `index`-th value of a numeric parameter as a number (integers
    /// are read unsigned when `unsigned`).
    pub fn number(&self, p: &Parameter, index: usize, unsigned: bool) -> Option<f64> {
        let values = self.values(p);
        match p.kind {
            Kind::Byte => values.get(index).map(|&b| f64::from(b)),
            Kind::Int => {
                let w = self.processor.word_at(values, 2 * index)?;
                Some(if unsigned {
                    f64::from(w as u16)
                } else {
                    f64::from(w)
                })
            }
            Kind::Float => self.processor.float_at(values, 4 * index),
            Kind::Char => None,
        }
    }

    /// The strings of a text parameter: its first dimension is the width,
    /// the rest the count (a one-dimensional one is a single string).
    /// Trimmed of spaces and NULs.
    pub fn strings(&self, p: &Parameter) -> Vec<String> {
        if p.kind != Kind::Char {
            return Vec::new();
        }
        let values = self.values(p);
        let width = p.dims.first().copied().unwrap_or(values.len()).max(1);
        if p.dims.len() <= 1 {
            return vec![trim(values)];
        }
        values.chunks(width).map(trim).collect()
    }
}

fn trim(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes)
        .trim_matches(|c: char| c == ' ' || c == '\0')
        .to_string()
}

fn record_name(groups: &[Group], parameters: &[Parameter]) -> String {
    let group = |id: u8| {
        groups
            .iter()
            .find(|g| g.id == id)
            .map_or("?", |g| g.name.as_str())
    };
    match (groups.last(), parameters.last()) {
        (_, Some(p)) => format!("{}:{}", group(p.group), p.name),
        (Some(g), None) => g.name.clone(),
        (None, None) => "?".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dec_floats_decode_exactly() {
        // 1.0 in VAX F: exponent 129, fraction 0: high word 0x4080.
        assert_eq!(dec_float([0x80, 0x40, 0, 0]), 1.0);
        assert_eq!(dec_float([0x80, 0xc0, 0, 0]), -1.0);
        assert_eq!(dec_float([0, 0, 0, 0]), 0.0);
        // 50.0 = 0.78125 * 2^6: exponent 134, fraction 0.5625 -> 0x4348.
        assert_eq!(dec_float([0x48, 0x43, 0, 0]), 50.0);
    }
}
