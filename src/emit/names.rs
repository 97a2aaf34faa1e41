//! Making text from input files safe in MEL: names, comments, strings.

/// Whether `name` is a valid Maya node name: a letter or `_`, then
/// letters, digits and `_` (ASCII only).
pub fn is_maya_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Checks a `--prefix`: prefixed to a valid joint name it must give a
/// valid Maya name, so it must itself be one. The error is a plain reason.
pub fn check_prefix(prefix: &str) -> Result<(), String> {
    if prefix.is_empty() || is_maya_name(prefix) {
        Ok(())
    } else {
        Err(format!(
            "the prefix `{}` is not a valid start of a Maya name: use letters, digits and `_`, starting with a letter or `_`",
            prefix.escape_debug()
        ))
    }
}

/// Text from an input made safe inside a `//` comment: line breaks and
/// other control characters become visible escapes (`\n`), and `*/` and
/// `/*` are broken up, so that the comment ends exactly where skelc ends
/// it.
pub fn comment_text(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push(' '),
            // Unicode line and paragraph separators end lines in some
            // editors and parsers too.
            c if c.is_control() || c == '\u{2028}' || c == '\u{2029}' => {
                out.push_str(&format!("\\u{{{:x}}}", c as u32));
            }
            '/' if out.ends_with('*') => out.push_str(" /"),
            '*' if out.ends_with('/') => out.push_str(" *"),
            c => out.push(c),
        }
    }
    out
}

/// A MEL string literal: quoted, with `"` and `\` escaped and line breaks
/// written as escapes.
pub fn mel_string(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => out.push('?'),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maya_names() {
        assert!(is_maya_name("left_knee"));
        assert!(is_maya_name("_j2"));
        assert!(!is_maya_name("2j"));
        assert!(!is_maya_name(""));
        assert!(!is_maya_name("a b"));
        assert!(!is_maya_name("a\"b"));
        assert!(!is_maya_name("kné"));
        assert!(check_prefix("hero_").is_ok());
        assert!(check_prefix("").is_ok());
        assert!(check_prefix("1_").is_err());
        assert!(check_prefix("a;b").is_err());
    }

    #[test]
    fn comments_cannot_be_closed_or_broken() {
        let hostile = "ok */ select -all; delete; /* \n select -all;\r\u{2028}x";
        let safe = comment_text(hostile);
        assert!(!safe.contains("*/"));
        assert!(!safe.contains("/*"));
        assert!(!safe.chars().any(|c| c.is_control() || c == '\u{2028}'));
        assert_eq!(comment_text("a/*/b"), "a/ * /b");
        assert_eq!(comment_text("**//"), "** //");
    }

    #[test]
    fn strings_are_escaped() {
        assert_eq!(
            mel_string("a\"; delete; \"\\"),
            "\"a\\\"; delete; \\\"\\\\\""
        );
        assert_eq!(mel_string("x\ny"), "\"x\\ny\"");
    }
}
