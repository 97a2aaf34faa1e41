//! A small C3D writer for the tests: Intel, DEC or MIPS; float or scaled
//! integer storage; POINT parameters that can be left out, analog words
//! after the points. It writes what the C3D documentation describes and
//! nothing more, so that the reader is checked against the format and not
//! against itself (the real files in `tests/data/c3d/` check the rest).
#![allow(dead_code)]

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Proc {
    Intel,
    Dec,
    Mips,
}

#[derive(Debug, Clone)]
pub struct C3d {
    pub processor: Proc,
    /// Negative: float storage; positive: integers times the scale.
    pub scale: f32,
    pub rate: f32,
    pub first_frame: u16,
    pub labels: Vec<String>,
    /// `None`: no POINT:UNITS parameter.
    pub units: Option<String>,
    /// Per frame, per point: `None` is written with residual -1.
    pub frames: Vec<Vec<Option<[f32; 3]>>>,
    /// Analog samples after the points of each frame.
    pub analog_words: u16,
    /// Leave POINT:SCALE, RATE and DATA_START out (the header serves).
    pub header_only: bool,
    /// Pad the labels to this width.
    pub label_width: usize,
    /// Write POINT:USED as this float instead of the label count (a
    /// hostile file).
    pub used_float: Option<f32>,
}

impl C3d {
    pub fn new(labels: &[&str], frames: Vec<Vec<Option<[f32; 3]>>>) -> C3d {
        C3d {
            processor: Proc::Intel,
            scale: -0.1,
            rate: 100.0,
            first_frame: 1,
            labels: labels.iter().map(|s| s.to_string()).collect(),
            units: Some("mm".into()),
            frames,
            analog_words: 0,
            header_only: false,
            label_width: 8,
            used_float: None,
        }
    }

    fn i16(&self, v: i16) -> [u8; 2] {
        match self.processor {
            Proc::Mips => v.to_be_bytes(),
            _ => v.to_le_bytes(),
        }
    }

    fn f32(&self, v: f32) -> [u8; 4] {
        match self.processor {
            Proc::Intel => v.to_le_bytes(),
            Proc::Mips => v.to_be_bytes(),
            Proc::Dec => {
                if v == 0.0 {
                    return [0; 4];
                }
                // VAX F: the IEEE bits of 4v, high word first, each word
                // little-endian.
                let bits = (v * 4.0).to_bits();
                let high = ((bits >> 16) as u16).to_le_bytes();
                let low = (bits as u16).to_le_bytes();
                [high[0], high[1], low[0], low[1]]
            }
        }
    }

    /// The parameter section's records (without the 4-byte block header).
    fn parameters(&self, data_start: u16, frames: u32) -> Vec<u8> {
        let mut records: Vec<Vec<u8>> = Vec::new();
        let group = |name: &str, id: i8| {
            let mut r = vec![name.len() as u8, (-id) as u8];
            r.extend(name.as_bytes());
            r.extend(self.i16(3));
            r.push(0);
            r
        };
        let param_in = |group: u8, name: &str, kind: i8, dims: &[u8], data: Vec<u8>| {
            let mut r = vec![name.len() as u8, group];
            r.extend(name.as_bytes());
            let rest = 1 + 1 + dims.len() + data.len() + 1;
            r.extend(self.i16((2 + rest) as i16));
            r.push(kind as u8);
            r.push(dims.len() as u8);
            r.extend(dims);
            r.extend(data);
            r.push(0);
            r
        };
        let param =
            |name: &str, kind: i8, dims: &[u8], data: Vec<u8>| param_in(1, name, kind, dims, data);
        records.push(group("POINT", 1));
        let points = self.labels.len() as i16;
        match self.used_float {
            Some(v) => records.push(param("USED", 4, &[], self.f32(v).to_vec())),
            None => records.push(param("USED", 2, &[], self.i16(points).to_vec())),
        }
        records.push(param(
            "FRAMES",
            2,
            &[],
            self.i16(frames.min(65535) as u16 as i16).to_vec(),
        ));
        if self.last_frame(frames) > 65535 {
            // The header cannot hold the last frame: TRIAL's two words do.
            records.push(group("TRIAL", 2));
            let field =
                |v: u32| [self.i16(v as u16 as i16), self.i16((v >> 16) as u16 as i16)].concat();
            records.push(param_in(
                2,
                "ACTUAL_START_FIELD",
                2,
                &[2],
                field(u32::from(self.first_frame)),
            ));
            records.push(param_in(
                2,
                "ACTUAL_END_FIELD",
                2,
                &[2],
                field(self.last_frame(frames)),
            ));
        }
        if !self.header_only {
            records.push(param("SCALE", 4, &[], self.f32(self.scale).to_vec()));
            records.push(param("RATE", 4, &[], self.f32(self.rate).to_vec()));
            records.push(param(
                "DATA_START",
                2,
                &[],
                self.i16(data_start as i16).to_vec(),
            ));
        }
        if let Some(units) = &self.units {
            records.push(param(
                "UNITS",
                -1,
                &[units.len() as u8],
                units.as_bytes().to_vec(),
            ));
        }
        for (n, chunk) in self.labels.chunks(255).enumerate() {
            let name = if n == 0 {
                "LABELS".to_string()
            } else {
                format!("LABELS{}", n + 1)
            };
            let width = self.label_width;
            let mut data = Vec::new();
            for label in chunk {
                let mut b = label.as_bytes().to_vec();
                b.resize(width.max(b.len()), b' ');
                b.truncate(width);
                data.extend(b);
            }
            records.push(param(&name, -1, &[width as u8, chunk.len() as u8], data));
        }
        // The last record's pointer is 0.
        if let Some(last) = records.last_mut() {
            let name_len = last[0] as usize;
            let at = 2 + name_len;
            let zero = self.i16(0);
            last[at] = zero[0];
            last[at + 1] = zero[1];
        }
        records.concat()
    }

    fn last_frame(&self, frames: u32) -> u32 {
        (u32::from(self.first_frame) + frames).saturating_sub(1)
    }

    /// Blocks of the parameter section.
    fn parameter_blocks(&self) -> usize {
        (4 + self.parameters(0, self.frames.len() as u32).len())
            .div_ceil(512)
            .max(1)
    }

    /// The file's bytes.
    pub fn bytes(&self) -> Vec<u8> {
        let mut out = self.head(self.frames.len() as u32);
        for frame in &self.frames {
            self.write_frame(frame, &mut out);
        }
        // The data section ends on a block boundary, as writers do.
        let len = out.len().div_ceil(512) * 512;
        out.resize(len, 0);
        out
    }

    /// The header block and the parameter section of a file of `frames`
    /// frames; the frames follow (`write_frame`).
    pub fn head(&self, frames: u32) -> Vec<u8> {
        let blocks = (4 + self.parameters(0, frames).len()).div_ceil(512).max(1);
        let data_start = (2 + blocks) as u16;
        let mut out = vec![0u8; 512];
        out[0] = 2;
        out[1] = 0x50;
        let words: [(usize, i16); 6] = [
            (2, self.labels.len() as i16),
            (3, self.analog_words as i16),
            (4, self.first_frame as i16),
            (5, self.last_frame(frames).min(65535) as u16 as i16),
            (9, data_start as i16),
            (10, if self.analog_words > 0 { 1 } else { 0 }),
        ];
        for (word, value) in words {
            let at = 2 * (word - 1);
            out[at..at + 2].copy_from_slice(&self.i16(value));
        }
        out[12..16].copy_from_slice(&self.f32(self.scale));
        out[20..24].copy_from_slice(&self.f32(self.rate));
        let processor = match self.processor {
            Proc::Intel => 84,
            Proc::Dec => 85,
            Proc::Mips => 86,
        };
        let mut section = vec![1u8, 0x50, blocks as u8, processor];
        section.extend(self.parameters(data_start, frames));
        section.resize(blocks * 512, 0);
        out.extend(section);
        out
    }

    /// Appends one frame's bytes.
    pub fn write_frame(&self, frame: &[Option<[f32; 3]>], out: &mut Vec<u8>) {
        {
            for point in frame {
                match (point, self.scale < 0.0) {
                    (Some(p), true) => {
                        for v in p {
                            out.extend(self.f32(*v));
                        }
                        out.extend(self.f32(0.0));
                    }
                    (None, true) => {
                        for _ in 0..3 {
                            out.extend(self.f32(0.0));
                        }
                        out.extend(self.f32(-1.0));
                    }
                    (Some(p), false) => {
                        for v in p {
                            out.extend(self.i16((v / self.scale).round() as i16));
                        }
                        out.extend(self.i16(0));
                    }
                    (None, false) => {
                        for _ in 0..3 {
                            out.extend(self.i16(0));
                        }
                        out.extend(self.i16(-1));
                    }
                }
            }
            for a in 0..self.analog_words {
                if self.scale < 0.0 {
                    out.extend(self.f32(f32::from(a) * 1.5 - 7.0));
                } else {
                    out.extend(self.i16(a as i16 * 3 - 7));
                }
            }
        }
    }

    /// Byte offsets of the sections: parameters, data, end of the frames.
    pub fn layout(&self) -> (usize, usize, usize) {
        let data = 1 + self.parameter_blocks();
        let word = if self.scale < 0.0 { 4 } else { 2 };
        let frame = (4 * self.labels.len() + usize::from(self.analog_words)) * word;
        (512, data * 512, data * 512 + frame * self.frames.len())
    }
}
