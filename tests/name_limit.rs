//! One name limit (E0004) for `.skel` and XML: both front ends accept a
//! name of exactly `MAX_NAME_BYTES` bytes and refuse one byte more, in
//! every place a name is written, with the same message.

use skelc::diagnostics::Diagnostic;
use skelc::source::SourceMap;
use skelc::syntax::MAX_NAME_BYTES;

fn skel(text: &str) -> Vec<Diagnostic> {
    let mut sources = SourceMap::new();
    let file = sources.add("a.skel", text);
    skelc::syntax::parse(file, text).1
}

fn xml(text: &str) -> Vec<Diagnostic> {
    let mut sources = SourceMap::new();
    let file = sources.add("a.xml", text);
    skelc::xml::parse(file, text, None).1
}

/// The E0004 messages of `diagnostics`.
fn too_long(diagnostics: &[Diagnostic]) -> Vec<String> {
    diagnostics
        .iter()
        .filter(|d| d.code.id == "E0004")
        .map(|d| d.message.clone())
        .collect()
}

#[test]
fn both_front_ends_share_one_constant() {
    assert_eq!(skelc::xml::MAX_NAME_BYTES, MAX_NAME_BYTES);
    assert_eq!(MAX_NAME_BYTES, 256);
}

#[test]
fn a_name_at_the_limit_is_accepted_and_one_byte_more_refused_everywhere() {
    let longest = "n".repeat(MAX_NAME_BYTES);
    let over = "n".repeat(MAX_NAME_BYTES + 1);
    let expected = format!(
        "a name of {} bytes is longer than the {MAX_NAME_BYTES} bytes skelc accepts",
        MAX_NAME_BYTES + 1
    );
    let skel_cases = |name: &str| {
        [
            format!("skeleton s {{\n    joint {name} = LASI\n}}\n"),
            format!("skeleton s {{\n    joint root = \"{name}\"\n}}\n"),
            format!("skeleton {name} {{\n    joint root = LASI\n}}\n"),
        ]
    };
    for text in skel_cases(&longest) {
        assert_eq!(too_long(&skel(&text)), Vec::<String>::new(), "{text}");
    }
    for text in skel_cases(&over) {
        assert_eq!(
            too_long(&skel(&text)),
            std::slice::from_ref(&expected),
            "{text}"
        );
    }
    let xml_cases = |name: &str| {
        [
            (format!("<skeleton name=\"s\"><joint name=\"{name}\" marker=\"LASI\"/></skeleton>"), "joint name"),
            (format!("<skeleton name=\"s\"><joint name=\"root\" marker=\"{name}\"/></skeleton>"), "marker name"),
            (format!("<skeleton name=\"{name}\"><joint name=\"root\" marker=\"LASI\"/></skeleton>"), "skeleton name"),
            (format!("<skeleton name=\"s\"><joint name=\"root\" rule=\"avg({name}, LASI)\"/></skeleton>"), "name"),
        ]
    };
    for (text, _) in xml_cases(&longest) {
        assert_eq!(too_long(&xml(&text)), Vec::<String>::new(), "{text}");
    }
    for (text, what) in xml_cases(&over) {
        let found = too_long(&xml(&text));
        assert_eq!(
            found,
            [format!(
                "a {what} of {} bytes is longer than the {MAX_NAME_BYTES} bytes skelc accepts",
                MAX_NAME_BYTES + 1
            )],
            "{text}"
        );
    }
}
