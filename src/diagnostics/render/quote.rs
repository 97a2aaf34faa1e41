//! Long quotes in messages. A message quotes the input between backticks
//! (`` the capture's units `mmm` ``), and the input may hold a token of a
//! thousand characters: a TRC header line without TABs, a 16 MB cell, a
//! name far over the limit. Every format shows such a quote as its first
//! and last characters with `...` between, so that no message carries a
//! whole capture line; the label still points at the exact text.

use std::borrow::Cow;

use crate::diagnostics::Diagnostic;

/// Quotes longer than this many characters are shortened.
pub const MAX_QUOTE: usize = 80;
/// What a shortened quote keeps of its start and of its end.
const KEEP_START: usize = 50;
const KEEP_END: usize = 20;

/// `diagnostics` with every long quote shortened, borrowed as they are
/// when none has one (the usual case).
pub fn shorten_quotes(diagnostics: &[Diagnostic]) -> Cow<'_, [Diagnostic]> {
    let long = |text: &str| shorten(text).is_some();
    let any = diagnostics.iter().any(|d| {
        long(&d.message)
            || d.labels.iter().any(|l| long(&l.message))
            || d.notes.iter().any(|n| long(n))
            || d.help.as_deref().is_some_and(long)
    });
    if !any {
        return Cow::Borrowed(diagnostics);
    }
    let fix = |text: &mut String| {
        if let Some(short) = shorten(text) {
            *text = short;
        }
    };
    let mut owned = diagnostics.to_vec();
    for d in &mut owned {
        fix(&mut d.message);
        d.labels.iter_mut().for_each(|l| fix(&mut l.message));
        d.notes.iter_mut().for_each(fix);
        if let Some(help) = &mut d.help {
            fix(help);
        }
    }
    Cow::Owned(owned)
}

/// `text` with its long quotes shortened; `None` when it has none. The
/// pieces between a pair of backticks are the quotes (an unpaired last
/// backtick quotes nothing).
fn shorten(text: &str) -> Option<String> {
    let pieces: Vec<&str> = text.split('`').collect();
    let paired = |i: usize| i % 2 == 1 && i + 1 < pieces.len();
    let too_long = |piece: &str| piece.len() > MAX_QUOTE && piece.chars().count() > MAX_QUOTE;
    if !(0..pieces.len()).any(|i| paired(i) && too_long(pieces[i])) {
        return None;
    }
    let shortened: Vec<Cow<str>> = pieces
        .iter()
        .enumerate()
        .map(|(i, piece)| {
            if paired(i) && too_long(piece) {
                let start: String = piece.chars().take(KEEP_START).collect();
                let end: Vec<char> = piece.chars().rev().take(KEEP_END).collect();
                let end: String = end.into_iter().rev().collect();
                Cow::Owned(format!("{start}...{end}"))
            } else {
                Cow::Borrowed(*piece)
            }
        })
        .collect();
    Some(shortened.join("`"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_quotes_stay() {
        assert_eq!(shorten("unknown name `LKNEE`"), None);
        assert_eq!(shorten("a ` alone and a very long tail"), None);
    }

    #[test]
    fn a_long_quote_keeps_its_ends() {
        let token = format!("mm{}é", "Q".repeat(1400));
        let out = shorten(&format!(
            "the capture's units `{token}` are not a length unit"
        ))
        .unwrap_or_default();
        assert!(out.starts_with("the capture's units `mmQQQ"), "{out}");
        assert!(out.ends_with("QQQé` are not a length unit"), "{out}");
        assert!(out.contains("..."));
        assert!(out.chars().count() < 120, "{out}");
    }
}
