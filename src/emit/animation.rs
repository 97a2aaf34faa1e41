//! The animated outputs' shared parts: what an emitter gets from the
//! animate stage ([`Animation`]), number formats, and the MEL pieces of
//! an oriented or animated build (guards, jointOrient, curves).

use std::fmt::Write as _;

use super::names::{comment_text, mel_string, mel_variable};
use crate::animate::math::{self, Order};
pub use crate::animate::motion::{Angles, FrameOut};
use crate::animate::rest::Rest;
use crate::animate::Rig;

/// The animate stage's results for an emitter: the rig and rest frames;
/// the motion itself arrives frame by frame through [`MotionSink`].
#[derive(Debug, Clone, Copy)]
pub struct Animation<'a> {
    pub rig: &'a Rig,
    pub rest: &'a Rest,
    /// The static trial the rest pose came from (`--rest-trc`), when it is
    /// not the motion's capture.
    pub rest_capture: Option<&'a str>,
    /// `false` for a static build with `--orient` (jointOrient only).
    pub animated: bool,
    /// Maya's frames per second (`--fps`).
    pub fps: u32,
    /// The capture's `DataRate`.
    pub rate: f64,
}

impl Animation<'_> {
    /// `JO_j` as XYZ Euler degrees (each in (-180, 180], the middle one in
    /// [-90, 90]).
    pub fn joint_orient_degrees(&self, joint: usize) -> [f64; 3] {
        math::euler_near(Order::Xyz, self.rest.joint_orient(self.rig, joint), None)
            .map(f64::to_degrees)
    }

    /// A key time in scene frames: `1 + (time - first time) * fps`, where
    /// `first` is the Time of the first animated frame.
    pub fn key_time(&self, first: f64, time: f64) -> f64 {
        1.0 + (time - first) * f64::from(self.fps)
    }
}

/// The one interface between the streamed motion and an animated output.
///
/// The driver (`cli::animate`) solves the capture frame by frame and
/// calls [`MotionSink::frame`] once per animated frame, in order, with
/// the frame's positions `F_j(t)`, world quaternions and the Euler angles
/// the sink asked for ([`MotionSink::angles`]), then
/// [`MotionSink::finish`] once after the last frame. Nothing else of the
/// motion is kept: a sink that needs all frames before it can write
/// (a frame count in a header, one curve per channel) buffers what it
/// needs itself, on disk when it grows with the frames (see the BVH and
/// MEL writers). An `Err` (a plain reason) stops the stream; the output
/// is then discarded. A sink is given its output writer when it is made,
/// and writes the parts that do not depend on the motion there first.
pub trait MotionSink {
    /// The Euler angles the sink reads in [`FrameOut::maya`] and
    /// [`FrameOut::bvh`] (the others stay empty).
    fn angles(&self) -> Angles;
    /// One animated frame.
    fn frame(&mut self, frame: &FrameOut) -> Result<(), String>;
    /// After the last frame: writes the rest of the output and flushes it.
    fn finish(&mut self) -> Result<(), String>;
}

/// A key that its output cannot hold in order: key `at` is not after the
/// key before it (glTF's float32 seconds, USD's time codes as written).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NotIncreasing {
    /// Frame# and seconds from the first animated frame of the key before,
    /// and of this one.
    pub before: (i64, f64),
    pub at: (i64, f64),
    /// Whether the capture's times themselves do not increase (else only
    /// their written values collide).
    pub in_capture: bool,
}

/// An I/O error of an output as a plain reason.
pub(crate) fn io_reason(error: std::io::Error) -> String {
    error.to_string()
}

/// An angle or quaternion component: 9 decimals (far more than 9
/// significant digits for degrees), trailing zeros dropped, no `-0`.
pub fn angle(value: f64) -> String {
    let mut out = String::new();
    push_trimmed(&mut out, value, 9);
    out
}

/// A key time: 6 decimals, trailing zeros dropped.
pub fn time(value: f64) -> String {
    let mut out = String::new();
    push_trimmed(&mut out, value, 6);
    out
}

/// Appends `value` with `decimals` decimals, trailing zeros (and a bare
/// point) dropped, `-0` written `0`: without a new allocation, since the
/// motion writes millions of numbers.
pub fn push_trimmed(out: &mut String, value: f64, decimals: usize) {
    push_fixed(out, value, decimals, true);
}

/// Appends `value` with exactly `decimals` decimals (`{value:.decimals$}`
/// to the byte, `-0` written without its sign), trailing zeros dropped
/// when `trim`.
///
/// The motion's outputs are millions of these numbers, and `format!` is
/// the largest cost of writing them; this computes the digits from one
/// multiplication where that is provably the correctly rounded result,
/// and falls back to `format!` where it might not be: far from a half
/// (|fraction - 0.5| larger than the product's rounding error), the
/// rounding of the product is the rounding of the exact value.
pub fn push_fixed(out: &mut String, value: f64, decimals: usize, trim: bool) {
    if trim && value == 0.0 {
        // A joint that does not turn: a third of a BVH's angles.
        out.push('0');
        return;
    }
    let mut bytes = [0u8; FIXED_ROOM];
    match write_fixed(&mut bytes, value, decimals, trim) {
        // Only ASCII digits, a point and a sign were written.
        Some(len) => out.push_str(std::str::from_utf8(&bytes[..len]).unwrap_or("0")),
        None => {
            let start = out.len();
            let _ = write!(out, "{value:.decimals$}");
            if trim && out[start..].contains('.') {
                let kept = out.trim_end_matches('0').trim_end_matches('.').len();
                out.truncate(kept);
            }
            let text = &out[start..];
            if text.starts_with('-') && text[1..].bytes().all(|b| b == b'0' || b == b'.') {
                out.remove(start);
            }
        }
    }
}

/// [`push_fixed`] into bytes: the same text without a UTF-8 check of
/// every number (the BVH's lines are millions of them).
pub fn push_fixed_bytes(out: &mut Vec<u8>, value: f64, decimals: usize, trim: bool) {
    if trim && value == 0.0 {
        out.push(b'0');
        return;
    }
    // The digits are written where they stay, into room made at the end
    // of the line and cut back to the number's length.
    let start = out.len();
    out.extend_from_slice(&[0u8; FIXED_ROOM]);
    let room = out
        .get_mut(start..start + FIXED_ROOM)
        .and_then(|room| <&mut [u8; FIXED_ROOM]>::try_from(room).ok());
    match room.and_then(|room| write_fixed(room, value, decimals, trim)) {
        Some(len) => out.truncate(start + len),
        None => {
            out.truncate(start);
            let mut text = String::new();
            push_fixed(&mut text, value, decimals, trim);
            out.extend_from_slice(text.as_bytes());
        }
    }
}

/// The bytes a number of [`write_fixed`] may take: a sign, 16 integer
/// digits (the scaled value is below 2^52), the point and 9 decimals, and
/// room for the nine digits always written.
const FIXED_ROOM: usize = 32;

/// Writes the text of [`push_fixed`] at the start of `out` from one
/// multiplication and returns its length, or `None` where only `format!`
/// is exact: for 0 to 9 decimals, each made apart ([`fixed`]), so that
/// its divisions by `10^decimals` are by a constant (a multiply, not a
/// division instruction).
fn write_fixed(
    out: &mut [u8; FIXED_ROOM],
    value: f64,
    decimals: usize,
    trim: bool,
) -> Option<usize> {
    match decimals {
        0 => fixed::<0>(out, value, trim),
        1 => fixed::<1>(out, value, trim),
        2 => fixed::<2>(out, value, trim),
        3 => fixed::<3>(out, value, trim),
        4 => fixed::<4>(out, value, trim),
        5 => fixed::<5>(out, value, trim),
        6 => fixed::<6>(out, value, trim),
        7 => fixed::<7>(out, value, trim),
        8 => fixed::<8>(out, value, trim),
        9 => fixed::<9>(out, value, trim),
        _ => None,
    }
}

/// [`write_fixed`] with `D` decimals (at most 9).
#[inline(always)]
fn fixed<const D: usize>(out: &mut [u8; FIXED_ROOM], value: f64, trim: bool) -> Option<usize> {
    const SCALES: [f64; 10] = [1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9];
    const POWERS: [u64; 10] = [
        1,
        10,
        100,
        1_000,
        10_000,
        100_000,
        1_000_000,
        10_000_000,
        100_000_000,
        1_000_000_000,
    ];
    let scaled = value.abs() * SCALES[D];
    // Below 2^52 every integer and the fraction are exact.
    if scaled.is_nan() || scaled >= 4.5e15 {
        return None;
    }
    // `as` truncates, which for a non-negative value is `floor` (without a
    // call into libm); both it and the fraction are exact.
    let whole = scaled as u64;
    let fraction = scaled - whole as f64;
    let ulp = f64::from_bits(scaled.to_bits() + 1) - scaled;
    if (fraction - 0.5).abs() <= ulp {
        return None;
    }
    let n = whole + u64::from(fraction > 0.5);
    let (integer, fraction) = (n / POWERS[D], n % POWERS[D]);
    let sign = usize::from(n != 0 && value < 0.0);
    out[0] = b'-';
    let point = if integer < 100 {
        // One or two digits (most angles), without a branch on which: the
        // byte after a single digit is the point's, written below.
        let pair = integer as usize * 2;
        let two = integer >= 10;
        out[sign] = if two { PAIRS[pair] } else { PAIRS[pair + 1] };
        out[sign + 1] = PAIRS[pair + 1];
        sign + 1 + usize::from(two)
    } else {
        let point = sign + integer.ilog10() as usize + 1;
        let (mut integer, mut at) = (integer, point);
        while integer >= 100 {
            let pair = (integer % 100) as usize * 2;
            integer /= 100;
            at -= 2;
            out[at..at + 2].copy_from_slice(&PAIRS[pair..pair + 2]);
        }
        if integer >= 10 {
            let pair = integer as usize * 2;
            out[at - 2..at].copy_from_slice(&PAIRS[pair..pair + 2]);
        } else {
            out[at - 1] = b'0' + integer as u8;
        }
        point
    };
    // The decimals are the first of nine digits (zeros follow them, cut
    // off with the room).
    out[point] = b'.';
    nine_digits(&mut out[point + 1..], fraction * POWERS[9 - D]);
    let kept = if trim {
        D - trailing_zeros(fraction, D)
    } else {
        D
    };
    Some(if kept == 0 { point } else { point + 1 + kept })
}

/// How many of the last of `decimals` digits of `fraction` are zeros (all
/// of them for 0).
#[inline(always)]
fn trailing_zeros(mut fraction: u64, decimals: usize) -> usize {
    if fraction == 0 {
        return decimals;
    }
    // Nine times in ten: the last digit is not.
    if fraction % 10 != 0 {
        return 0;
    }
    let mut zeros = 0;
    for (power, count) in [(100_000_000, 8), (10_000, 4), (100, 2), (10, 1)] {
        if fraction % power == 0 {
            fraction /= power;
            zeros += count;
        }
    }
    zeros
}

/// "00" to "99": digits two at a time.
const PAIRS: &[u8; 200] = b"0001020304050607080910111213141516171819\
    2021222324252627282930313233343536373839\
    4041424344454647484950515253545556575859\
    6061626364656667686970717273747576777879\
    8081828384858687888990919293949596979899";

/// Writes the nine digits of `n` (< 10^9, zeros before it) into the first
/// nine bytes of `out`, without a division: `n / 10^8` as a fixed-point
/// number of 57 fraction bits, whose digits come out two at a time as its
/// fraction is multiplied by 100. The constant is 2^57 / 10^8 rounded up;
/// its error, times n < 10^9, stays under the step of every digit (checked
/// for every n below 10^9 once, and by the tests on a sample).
#[inline(always)]
fn nine_digits(out: &mut [u8], n: u64) {
    const SHIFT: u32 = 57;
    const MASK: u64 = (1 << SHIFT) - 1;
    let Some(out) = out.get_mut(..9) else {
        return;
    };
    let mut y = n * 1_441_151_881;
    out[0] = b'0' + (y >> SHIFT) as u8;
    for at in [1, 3, 5, 7] {
        y = (y & MASK) * 100;
        let pair = (y >> SHIFT) as usize * 2;
        out[at..at + 2].copy_from_slice(&PAIRS[pair..pair + 2]);
    }
}

/// Maya's name of a time unit, for `currentUnit -q -time`.
pub fn maya_time_unit(fps: u32) -> String {
    match fps {
        15 => "game".to_string(),
        24 => "film".to_string(),
        25 => "pal".to_string(),
        30 => "ntsc".to_string(),
        48 => "show".to_string(),
        50 => "palf".to_string(),
        60 => "ntscf".to_string(),
        n => format!("{n}fps"),
    }
}

fn step(out: &mut String, text: &str) {
    let _ = writeln!(out, "    {text}");
}

fn note(out: &mut String, text: &str) {
    step(out, &format!("// {}", comment_text(text)));
}

/// The guards of the angle unit (jointOrient and keys are degrees) and,
/// with a motion, the time unit.
pub fn mel_guards(out: &mut String, animation: &Animation) {
    note(out, "Maya reads the joint orientations and rotation keys in the scene's angle unit: they are in degrees.");
    step(
        out,
        &format!(
            "if (`currentUnit -q -angle` != \"deg\") warning {};",
            mel_string("skelc: this skeleton was written for a scene in degrees, but the open scene's angle unit is not degrees: the joints will turn wrongly (set Preferences > Settings > Working Units > Angular to degrees)")
        ),
    );
    if animation.animated {
        let unit = maya_time_unit(animation.fps);
        let fps = animation.fps;
        note(
            out,
            &format!("The keys are at {fps} frames per second ({unit})."),
        );
        step(
            out,
            &format!(
                "if (`currentUnit -q -time` != {}) warning {};",
                mel_string(&unit),
                mel_string(&format!(
                    "skelc: this animation was written for a scene at {fps} fps ({unit}), but the open scene's time unit is not {unit}: it will play at the wrong speed (set Preferences > Settings > Working Units > Time, or rebuild with --fps)"
                ))
            ),
        );
    }
}

/// `setAttr ($j + ".jointOrient") -type double3 A B C;` for one joint,
/// right after it is made (before its children).
pub fn mel_joint_orient(out: &mut String, animation: &Animation, joint: usize, name: &str) {
    let [a, b, c] = animation.joint_orient_degrees(joint);
    step(
        out,
        &format!(
            "setAttr (${} + \".jointOrient\") -type double3 {} {} {};",
            mel_variable(name),
            angle(a),
            angle(b),
            angle(c)
        ),
    );
}

/// Key pairs per line of a `setAttr ... .ktv` statement.
const KEYS_PER_LINE: usize = 8;

/// The keys of a MEL motion, kept until the end of the stream: Maya's
/// curves hold one channel each with all its keys, while the motion
/// arrives frame by frame.
///
/// The values go to `spill` (a temporary file beside the output, given by
/// the driver) as exact `f64`s in blocks of frames, channel-major within
/// a block; memory holds one block. At the end each curve reads its
/// slice of every block back. Exact binary values, rather than their
/// text, keep the output identical to the byte whatever the spill, and
/// are a third of the text's size; one spill of fixed-size records,
/// rather than a file per channel, stays within a few open files for any
/// number of joints.
pub struct MelCurves<S> {
    spill: S,
    /// Channels: the key time, the root's translate X, Y, Z, then per
    /// joint rotate X, Y, Z.
    channels: usize,
    /// Frames per block.
    block_frames: usize,
    /// The block being filled, channel-major (`channels * block_frames`).
    block: Vec<f64>,
    /// Frames in the block being filled.
    filled: usize,
    /// Frames in every full block written.
    written_blocks: usize,
    frames: usize,
    first_time: Option<f64>,
}

impl<S: std::io::Read + std::io::Write + std::io::Seek> MelCurves<S> {
    pub fn new(joints: usize, spill: S) -> MelCurves<S> {
        let channels = 4 + 3 * joints;
        // About 2 MB of block, and at least 16 frames.
        let block_frames = ((1 << 18) / channels).max(16);
        MelCurves {
            spill,
            channels,
            block_frames,
            block: vec![0.0; channels * block_frames],
            filled: 0,
            written_blocks: 0,
            frames: 0,
            first_time: None,
        }
    }

    /// Keys one frame: the root's position and every joint's Maya
    /// rotation (degrees).
    pub fn push(&mut self, animation: &Animation, frame: &FrameOut) -> Result<(), String> {
        let first = *self.first_time.get_or_insert(frame.time);
        let root = frame.positions.first().copied().unwrap_or_default();
        let time = animation.key_time(first, frame.time);
        let (f, b) = (self.filled, self.block_frames);
        let mut put = |channel: usize, value: f64| -> Result<(), String> {
            if !value.is_finite() {
                return Err("a key of the animation is not a finite number".to_string());
            }
            self.block[channel * b + f] = value;
            Ok(())
        };
        put(0, time)?;
        for axis in 0..3 {
            put(1 + axis, root[axis])?;
        }
        let joints = (self.channels - 4) / 3;
        for (j, rotation) in frame.maya.iter().enumerate().take(joints) {
            for (axis, value) in rotation.iter().enumerate() {
                put(4 + 3 * j + axis, *value)?;
            }
        }
        self.filled += 1;
        self.frames += 1;
        if self.filled == self.block_frames {
            self.spill_block().map_err(io_reason)?;
        }
        Ok(())
    }

    fn spill_block(&mut self) -> std::io::Result<()> {
        let mut bytes = Vec::with_capacity(self.block.len() * 8);
        for v in &self.block {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        self.spill.write_all(&bytes)?;
        self.written_blocks += 1;
        self.filled = 0;
        Ok(())
    }

    /// The keys of `channel` in frames `at..at + len` of block `block`.
    fn read_keys(
        &mut self,
        block: usize,
        channel: usize,
        len: usize,
        into: &mut Vec<f64>,
    ) -> std::io::Result<()> {
        use std::io::SeekFrom;
        into.clear();
        if block == self.written_blocks {
            let b = self.block_frames;
            into.extend_from_slice(&self.block[channel * b..channel * b + len]);
            return Ok(());
        }
        let record = (self.channels * self.block_frames * 8) as u64;
        let offset = block as u64 * record + (channel * self.block_frames * 8) as u64;
        self.spill.seek(SeekFrom::Start(offset))?;
        let mut bytes = vec![0u8; len * 8];
        self.spill.read_exact(&mut bytes)?;
        into.extend(
            bytes
                .chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8]))),
        );
        Ok(())
    }

    /// Writes one animation curve per channel (the root's translation,
    /// every joint's rotation), then the playback range.
    pub fn write<W: std::io::Write>(
        &mut self,
        out: &mut W,
        names: &[String],
    ) -> std::io::Result<()> {
        let n = self.frames;
        let mut text = String::new();
        text.push('\n');
        note(
            &mut text,
            &format!(
                "the motion: {n} keys per channel, Maya's rotate order xyz, world rotation = parent * jointOrient * rotate"
            ),
        );
        out.write_all(text.as_bytes())?;
        let blocks = self.written_blocks + usize::from(self.filled > 0);
        let block_len = |this: &Self, b: usize| {
            if b == this.written_blocks {
                this.filled
            } else {
                this.block_frames
            }
        };
        let (mut times, mut values) = (Vec::new(), Vec::new());
        let mut last = 1.0;
        for channel in 1..self.channels {
            let (joint, attribute, kind, translation) = if channel < 4 {
                (
                    0,
                    ["translateX", "translateY", "translateZ"][channel - 1],
                    "animCurveTL",
                    true,
                )
            } else {
                let j = (channel - 4) / 3;
                (
                    j,
                    ["rotateX", "rotateY", "rotateZ"][(channel - 4) % 3],
                    "animCurveTA",
                    false,
                )
            };
            let Some(name) = names.get(joint) else {
                continue;
            };
            let mut text = String::new();
            let curve = format!("{name}_{attribute}");
            step(&mut text, "{");
            step(
                &mut text,
                &format!(
                    "    string $c = `createNode {kind} -n {}`;",
                    mel_string(&curve)
                ),
            );
            let mut statement = format!(
                "    setAttr -s {n} ($c + \".ktv[0:{}]\")",
                n.saturating_sub(1)
            );
            let mut k = 0;
            for b in 0..blocks {
                let len = block_len(self, b);
                self.read_keys(b, 0, len, &mut times)?;
                self.read_keys(b, channel, len, &mut values)?;
                for (t, v) in times.iter().zip(&values) {
                    if k % KEYS_PER_LINE == 0 && k > 0 {
                        step(&mut text, &statement);
                        statement.clear();
                        statement.push_str("       ");
                        out.write_all(text.as_bytes())?;
                        text.clear();
                    }
                    statement.push(' ');
                    push_trimmed(&mut statement, *t, 6);
                    statement.push(' ');
                    if translation {
                        push_fixed(&mut statement, *v, super::mel::DECIMALS, false);
                    } else {
                        push_trimmed(&mut statement, *v, 9);
                    }
                    last = *t;
                    k += 1;
                }
            }
            statement.push(';');
            step(&mut text, &statement);
            step(
                &mut text,
                &format!(
                    "    connectAttr -f ($c + \".output\") (${} + \".{attribute}\");",
                    mel_variable(name)
                ),
            );
            step(&mut text, "}");
            out.write_all(text.as_bytes())?;
        }
        let mut text = String::new();
        step(
            &mut text,
            &format!("playbackOptions -min 1 -max {};", time(last)),
        );
        out.write_all(text.as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `format!`'s text, with the trimming and `-0` rules of the outputs.
    fn reference(value: f64, decimals: usize, trim: bool) -> String {
        let mut text = format!("{value:.decimals$}");
        if trim && text.contains('.') {
            text = text.trim_end_matches('0').trim_end_matches('.').to_string();
        }
        if text.starts_with('-') && text[1..].bytes().all(|b| b == b'0' || b == b'.') {
            text.remove(0);
        }
        text
    }

    #[test]
    fn nine_digits_are_the_digits() {
        let edges = (0..=9).flat_map(|k| {
            let p = 10u64.pow(k);
            [p.saturating_sub(1), p, p + 1]
        });
        let sample = (0..1_000_000_000u64).step_by(9_973);
        for n in edges.filter(|&n| n < 1_000_000_000).chain(sample) {
            let mut out = [0u8; 9];
            nine_digits(&mut out, n);
            assert_eq!(&out, format!("{n:09}").as_bytes(), "{n}");
        }
    }

    #[test]
    fn fixed_numbers_are_format_to_the_byte() {
        let mut state = 0x5EEDu64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut values = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1e-10,
            -1e-10,
            0.0000005,
            0.0000015,
            0.0000025,
            0.0000000005,
            179.9999999995,
            -180.0,
            1e300,
            -1e300,
            4.5e6,
            1e7,
            123456.789,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
            2.5e-7,
        ];
        for _ in 0..200_000 {
            let scale = [1.0, 10.0, 360.0, 1e4, 1e7][(next() * 5.0) as usize % 5];
            values.push((next() - 0.5) * 2.0 * scale);
        }
        // Exact ties and near-ties of 6 and 9 decimals.
        for k in 0..2000 {
            let k = f64::from(k);
            values.push((k + 0.5) / 1e6);
            values.push(-(k + 0.5) / 1e9);
            values.push(f64::from_bits(((k + 0.5) / 1e6).to_bits() + 1));
        }
        // Around the integer widths written apart (one or two digits, more).
        for edge in [1.0, 10.0, 100.0, 1000.0] {
            for delta in [-1e-3, -1e-10, 0.0, 1e-10, 1e-3] {
                values.push(edge + delta);
                values.push(-(edge + delta));
            }
        }
        for value in values {
            let every = (0..=9).flat_map(|decimals| [(decimals, false), (decimals, true)]);
            for (decimals, trim) in every {
                let mut out = String::from("x");
                push_fixed(&mut out, value, decimals, trim);
                let expected = reference(value, decimals, trim);
                assert_eq!(&out[1..], expected, "{value:e} {decimals} {trim}");
                let mut bytes = b"x".to_vec();
                push_fixed_bytes(&mut bytes, value, decimals, trim);
                assert_eq!(
                    &bytes[1..],
                    expected.as_bytes(),
                    "{value:e} {decimals} {trim}"
                );
            }
        }
    }
}
