//! Making text from input files safe in MEL (names, comments, strings),
//! in XML (the SVG's text and attributes) and in USD's text format (prim
//! and joint names, strings).

use crate::eval::PosedSkeleton;

/// Whether `name` is a valid Maya node name: a letter or `_`, then
/// letters, digits and `_` (ASCII only).
pub fn is_maya_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// A checked `--prefix`: Maya namespaces (`chr:`, nested `a:b:`), then a
/// plain start of every joint name (`hero_`), either part possibly empty.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Prefix<'a> {
    /// The namespaces, outermost first (`["a", "b"]` for `a:b:`).
    pub namespaces: Vec<&'a str>,
    /// What follows the last `:`, put before every joint name.
    pub plain: &'a str,
}

impl Prefix<'_> {
    /// Each namespace, outermost first, as (its path, its own name, its
    /// parent's path): `a:b:` gives `("a", "a", None)` and
    /// `("a:b", "b", Some("a"))`. Paths are relative to the scene's current
    /// namespace, as the joints' names are.
    pub fn namespace_paths(&self) -> Vec<(String, &str, Option<String>)> {
        let mut out: Vec<(String, &str, Option<String>)> = Vec::new();
        for namespace in &self.namespaces {
            let parent = out.last().map(|(path, _, _)| path.clone());
            let path = match &parent {
                Some(parent) => format!("{parent}:{namespace}"),
                None => namespace.to_string(),
            };
            out.push((path, namespace, parent));
        }
        out
    }
}

/// Checks a `--prefix` and splits it into namespaces and a plain part:
/// every namespace (each part before a `:`) must be a valid Maya name, and
/// the part after the last `:`, prefixed to a valid joint name, must give
/// one, so it must itself be one. The error is a plain reason.
pub fn parse_prefix(prefix: &str) -> Result<Prefix<'_>, String> {
    let mut parts: Vec<&str> = prefix.split(':').collect();
    let plain = parts.pop().unwrap_or_default();
    for (index, namespace) in parts.iter().enumerate() {
        if namespace.is_empty() {
            let position = if index == 0 {
                "it starts with `:`".to_string()
            } else {
                "it has an empty namespace between two `:`".to_string()
            };
            return Err(format!(
                "the prefix `{}` is not a valid Maya namespace: {position}",
                prefix.escape_debug()
            ));
        }
        if !is_maya_name(namespace) {
            return Err(format!(
                "the prefix `{}` is not a valid Maya namespace: `{}` is not a Maya name (letters, digits and `_`, starting with a letter or `_`)",
                prefix.escape_debug(),
                namespace.escape_debug()
            ));
        }
    }
    if !plain.is_empty() && !is_maya_name(plain) {
        let what = if parts.is_empty() {
            format!("the prefix `{}`", prefix.escape_debug())
        } else {
            format!(
                "`{}`, after the namespace of the prefix `{}`,",
                plain.escape_debug(),
                prefix.escape_debug()
            )
        };
        return Err(format!(
            "{what} is not a valid start of a Maya name: use letters, digits and `_`, starting with a letter or `_`"
        ));
    }
    Ok(Prefix {
        namespaces: parts,
        plain,
    })
}

/// Checks a `--prefix` (see [`parse_prefix`]).
pub fn check_prefix(prefix: &str) -> Result<(), String> {
    parse_prefix(prefix).map(|_| ())
}

/// The MEL variable that holds the joint named `name` (a checked output
/// name): the name with each namespace `:` written `_`. With one prefix for
/// every joint, distinct joint names keep distinct variables.
pub fn mel_variable(name: &str) -> String {
    name.replace(':', "_")
}

/// The output names of `posed`'s joints (`prefix` + name), in joint
/// order, after the last guard both emitters share: the prefix, every
/// name and every position are checked. `Err` is a plain reason.
pub fn joint_names(posed: &PosedSkeleton, prefix: &str) -> Result<Vec<String>, String> {
    let parsed = parse_prefix(prefix)?;
    posed
        .joints
        .iter()
        .map(|joint| {
            let name = format!("{prefix}{}", joint.name);
            if !is_maya_name(&format!("{}{}", parsed.plain, joint.name)) {
                Err(format!(
                    "`{}` is not a valid Maya name",
                    name.escape_debug()
                ))
            } else if !joint.position.is_finite() {
                Err(format!("the position of joint `{name}` is not finite"))
            } else {
                Ok(name)
            }
        })
        .collect()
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

/// Text from an input made safe as XML character data or inside a quoted
/// attribute value: `&`, `<`, `>`, `"` and `'` become references, and the
/// characters XML 1.0 cannot hold at all (control characters but tab and
/// line breaks, lone surrogates cannot occur in a `str`, U+FFFE, U+FFFF)
/// become U+FFFD, so that no name or file name can end an element or an
/// attribute, or make the document ill-formed.
pub fn xml_text(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Kept as references: a parser would fold them into spaces
            // inside an attribute value.
            '\t' => out.push_str("&#9;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            c if c.is_control() && (c as u32) < 0x20 => out.push('\u{fffd}'),
            '\u{fffe}' | '\u{ffff}' => out.push('\u{fffd}'),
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

/// Whether `name` is a USD identifier, as prim names and the parts of a
/// joint path must be: an ASCII letter or `_`, then letters, digits and
/// `_` (USD also takes Unicode identifiers; skelc writes ASCII ones, which
/// every reader of every version takes).
pub fn is_usd_identifier(name: &str) -> bool {
    is_maya_name(name)
}

/// A USD identifier made from `name`: every character that cannot be in
/// one becomes `_`, and a name that starts with a digit (or is empty) gets
/// a `_` in front. The original name is kept beside it in the file where
/// they differ.
pub fn usd_identifier(name: &str) -> String {
    let mut out: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if !out.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        out.insert(0, '_');
    }
    out
}

/// A string of USD's text format (`.usda`): quoted, with `"` and `\`
/// escaped and every control character written as an escape (`\n`,
/// `\x1b`; U+FFFD for those above ASCII), so that no input can end the
/// string or the line it is on.
/// `multiline` writes a triple-quoted string whose line breaks are kept
/// (a layer's `doc`); it cannot hold `"""`, since every `"` is escaped.
pub fn usd_string(text: &str, multiline: bool) -> String {
    let quote = if multiline { "\"\"\"" } else { "\"" };
    let mut out = String::with_capacity(text.len() + 6);
    out.push_str(quote);
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' if multiline => out.push('\n'),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            // Two hex digits: the reader takes at most two after `\x`. A
            // byte above 0x7f would not be UTF-8 once read.
            c if c.is_control() && (c as u32) < 0x80 => {
                out.push_str(&format!("\\x{:02x}", c as u32));
            }
            c if c.is_control() => out.push('\u{fffd}'),
            c => out.push(c),
        }
    }
    out.push_str(quote);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xml_text_escapes_markup_and_drops_what_xml_cannot_hold() {
        assert_eq!(
            xml_text("a<b>&\"c'</text><script>"),
            "a&lt;b&gt;&amp;&quot;c&apos;&lt;/text&gt;&lt;script&gt;"
        );
        assert_eq!(
            xml_text("x\u{0}y\u{1b}z\u{ffff}"),
            "x\u{fffd}y\u{fffd}z\u{fffd}"
        );
        assert_eq!(xml_text("a\tb\nc"), "a&#9;b&#10;c");
        assert_eq!(xml_text("genou_gauche_é"), "genou_gauche_é");
    }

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
    fn a_prefix_may_name_maya_namespaces() {
        let chr = parse_prefix("chr:").expect("a namespace");
        assert_eq!((chr.namespaces, chr.plain), (vec!["chr"], ""));
        let nested = parse_prefix("a:b:hero_").expect("nested namespaces");
        assert_eq!(
            (nested.namespaces.clone(), nested.plain),
            (vec!["a", "b"], "hero_")
        );
        assert_eq!(
            nested.namespace_paths(),
            [
                ("a".to_string(), "a", None),
                ("a:b".to_string(), "b", Some("a".to_string()))
            ]
        );
        let plain = parse_prefix("hero_").expect("plain");
        assert!(plain.namespaces.is_empty());
        for (bad, reason) in [
            ("a::", "empty namespace between two `:`"),
            (":a:", "it starts with `:`"),
            ("1a:", "`1a` is not a Maya name"),
            ("a b:", "`a b` is not a Maya name"),
            (
                "chr:1",
                "`1`, after the namespace of the prefix `chr:1`, is not",
            ),
        ] {
            let error = parse_prefix(bad).expect_err(bad);
            assert!(error.contains(reason), "{bad}: {error}");
        }
        assert_eq!(mel_variable("a:b:root"), "a_b_root");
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

    #[test]
    fn usd_names_and_strings_are_safe() {
        assert!(is_usd_identifier("left_knee"));
        assert!(!is_usd_identifier("chr:root"));
        assert_eq!(usd_identifier("chr:root"), "chr_root");
        assert_eq!(usd_identifier("2j"), "_2j");
        assert_eq!(usd_identifier(""), "_");
        assert_eq!(usd_identifier("kné"), "kn_");
        assert_eq!(
            usd_string("a\"b\\c\nd\u{1b}e", false),
            "\"a\\\"b\\\\c\\nd\\x1be\""
        );
        assert_eq!(usd_string("a\nb\"", true), "\"\"\"a\nb\\\"\"\"\"");
        assert!(!usd_string("x\"\"\"y", true)[3..]
            .trim_end_matches('"')
            .contains("\"\"\""));
    }
}
