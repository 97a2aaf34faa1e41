//! Counts in words, the one way every message says how many: "1 frame",
//! "2 frames", "0 frames", never "1 frames".

/// `n` and the noun, singular for exactly one: `count(1, "frame")` is
/// `1 frame`, `count(3, "frame")` is `3 frames`. The plural adds `s`; for
/// other plurals use [`count_irregular`].
pub fn count(n: impl Count, noun: &str) -> String {
    format!("{n} {}", noun_for(n, noun))
}

/// Like [`count`], with the plural given (`count_irregular(2, "axis",
/// "axes")`).
pub fn count_irregular(n: impl Count, singular: &str, plural: &str) -> String {
    format!("{n} {}", if n.is_one() { singular } else { plural })
}

/// The noun alone, in the number `n` asks for: `noun_for(1, "row")` is
/// `row`, `noun_for(0, "row")` is `rows` (for a count printed elsewhere in
/// the sentence).
pub fn noun_for(n: impl Count, noun: &str) -> String {
    if n.is_one() {
        noun.to_string()
    } else {
        format!("{noun}s")
    }
}

/// A part of a whole, in words: `part_of(29, 30, "frame")` is `29 of the
/// 30 frames`, `part_of(30, 30, "frame")` is `all 30 frames` (two of two: `both frames`), and a whole
/// of one is `the only frame` (never "1 of the 1 frame").
pub fn part_of(part: u64, whole: u64, noun: &str) -> String {
    if whole == 1 && part == 1 {
        format!("the only {noun}")
    } else if whole == 2 && part == 2 {
        format!("both {noun}s")
    } else if part == whole {
        format!("all {}", count(whole, noun))
    } else {
        format!("{part} of the {}", count(whole, noun))
    }
}

/// A time in seconds for people, without the float noise of a rate such
/// as 60 Hz: at most six decimals (a microsecond), trailing zeros dropped.
/// `seconds(0.3)` is `0.3`, `seconds(1.0 / 60.0)` is `0.016667`,
/// `seconds(2.0)` is `2`.
pub fn seconds(t: f64) -> String {
    decimals(t)
}

/// A figure for people: at most six decimals, trailing zeros dropped
/// (`1.5`, `-2`, `0.016667`), as [`seconds`] writes times.
pub fn decimals(t: f64) -> String {
    if !t.is_finite() {
        return t.to_string();
    }
    let text = format!("{t:.6}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    match text {
        "-0" => "0".to_string(),
        other => other.to_string(),
    }
}

/// A distance for people: at most three decimals, trailing zeros dropped
/// (`distance(12.34567)` is `12.346`).
pub fn distance(d: f64) -> String {
    if !d.is_finite() {
        return d.to_string();
    }
    let text = format!("{d:.3}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    match text {
        "-0" => "0".to_string(),
        other => other.to_string(),
    }
}

/// The verb `is` or `are`, agreeing with a count of `n`.
pub fn is_are(n: impl Count) -> &'static str {
    if n.is_one() {
        "is"
    } else {
        "are"
    }
}

/// The verb form agreeing with a count of `n`: `agree(1, "has", "have")`
/// is `has`.
pub fn agree<'a>(n: impl Count, singular: &'a str, plural: &'a str) -> &'a str {
    if n.is_one() {
        singular
    } else {
        plural
    }
}

/// A count of things: any integer type the stages count with.
pub trait Count: Copy + std::fmt::Display {
    /// Whether the count is exactly one (the only singular count).
    fn is_one(self) -> bool;
}

macro_rules! counts {
    ($($t:ty),*) => {$(
        impl Count for $t {
            fn is_one(self) -> bool {
                self == 1
            }
        }
    )*};
}

counts!(u8, u16, u32, u64, usize, i32, i64);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_is_singular_and_every_other_count_plural() {
        assert_eq!(count(1u32, "frame"), "1 frame");
        assert_eq!(count(0u32, "frame"), "0 frames");
        assert_eq!(count(2usize, "marker"), "2 markers");
        assert_eq!(count(-1i64, "frame"), "-1 frames");
        assert_eq!(count_irregular(1u8, "axis", "axes"), "1 axis");
        assert_eq!(count_irregular(3u8, "axis", "axes"), "3 axes");
        assert_eq!(noun_for(1u8, "row"), "row");
        assert_eq!(is_are(1u8), "is");
        assert_eq!(is_are(2u8), "are");
        assert_eq!(agree(1u8, "has", "have"), "has");
        assert_eq!(agree(0u8, "has", "have"), "have");
    }

    #[test]
    fn seconds_drop_float_noise() {
        assert_eq!(seconds(0.3), "0.3");
        assert_eq!(seconds(1.0 / 60.0), "0.016667");
        assert_eq!(seconds(25.0 / 60.0), "0.416667");
        assert_eq!(seconds(2.0), "2");
        assert_eq!(seconds(10.0), "10");
        assert_eq!(seconds(0.0), "0");
        assert_eq!(seconds(-1e-9), "0");
        assert_eq!(seconds(0.01), "0.01");
    }
}
