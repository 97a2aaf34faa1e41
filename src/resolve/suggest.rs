//! "Did you mean" suggestions for misspelled names.
//!
//! A case-insensitive exact match wins outright; otherwise the candidates
//! whose normalized Damerau-Levenshtein similarity reaches a threshold are
//! offered, best first, at most two (nickel's and gleam's approach).

/// How similar (0..=1, normalized Damerau-Levenshtein over lowercase text)
/// a candidate must be to be suggested. Low enough for `LKNEE`/`LKNE` and
/// `throt`/`throat`, high enough not to offer `C7` for `T1`.
const THRESHOLD: f64 = 0.65;

/// At most this many names are suggested.
const MAX_SUGGESTIONS: usize = 2;

/// The candidates closest to `name`, best first, at most two.
pub fn suggest<'c>(name: &str, candidates: impl IntoIterator<Item = &'c str>) -> Vec<&'c str> {
    let lower = name.to_lowercase();
    let mut scored: Vec<(f64, &'c str)> = Vec::new();
    for candidate in candidates {
        if candidate == name {
            continue;
        }
        let candidate_lower = candidate.to_lowercase();
        if candidate_lower == lower {
            return vec![candidate];
        }
        // Names of very different lengths cannot reach the threshold; skip
        // them before the quadratic string distance.
        let (a, b) = (lower.chars().count(), candidate_lower.chars().count());
        if (a.abs_diff(b) as f64) > (1.0 - THRESHOLD) * a.max(b) as f64 {
            continue;
        }
        let score = strsim::normalized_damerau_levenshtein(&lower, &candidate_lower);
        if score >= THRESHOLD {
            scored.push((score, candidate));
        }
    }
    scored.sort_by(|x, y| y.0.total_cmp(&x.0).then_with(|| x.1.cmp(y.1)));
    scored.dedup_by(|x, y| x.1 == y.1);
    scored
        .into_iter()
        .take(MAX_SUGGESTIONS)
        .map(|(_, c)| c)
        .collect()
}

/// `did you mean `a`?` or `did you mean `a` or `b`?`, for a help line.
pub fn did_you_mean(suggestions: &[&str]) -> Option<String> {
    match suggestions {
        [] => None,
        [one] => Some(format!("did you mean `{one}`?")),
        [first, second, ..] => Some(format!("did you mean `{first}` or `{second}`?")),
    }
}

/// Names written as a list in backticks: "`a`, `b` and `c`".
pub fn list(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.as_slice() {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn case_insensitive_exact_match_wins() {
        assert_eq!(suggest("lkne", ["LKNE", "lknee", "LANK"]), vec!["LKNE"]);
    }

    #[test]
    fn close_names_are_offered_best_first() {
        assert_eq!(
            suggest("throt", ["head", "throat", "thorax"]),
            vec!["throat"]
        );
        assert_eq!(
            suggest("LKNEE", ["LKNE", "RKNE", "LANK"]),
            vec!["LKNE", "RKNE"]
        );
    }

    #[test]
    fn distant_names_are_not_offered() {
        assert!(suggest("T1", ["C7", "root"]).is_empty());
    }

    #[test]
    fn lists_read_as_prose() {
        assert_eq!(list(&["a", "b", "c"]), "`a`, `b` and `c`");
        assert_eq!(
            did_you_mean(&["a", "b"]).as_deref(),
            Some("did you mean `a` or `b`?")
        );
    }
}
