//! The XML front end on its own: the tree it builds (names, rules, spans
//! into the XML) and every diagnostic it reports, rendered with its input.

use skelc::diagnostics::{render, Diagnostic};
use skelc::source::SourceMap;
use skelc::syntax::ast;
use skelc::xml::{self, RuleTable};

/// Which rule table a case reads with.
#[derive(Clone, Copy)]
enum Table {
    None,
    PaperHuman,
}

struct Read {
    sources: SourceMap,
    ast: ast::File,
    diagnostics: Vec<Diagnostic>,
}

fn read(name: &str, input: &str, table: Table) -> Read {
    let mut sources = SourceMap::new();
    let file = sources.add(name, input);
    let table = match table {
        Table::None => None,
        Table::PaperHuman => Some(RuleTable::paper_human(&mut sources).0),
    };
    let (ast, diagnostics) = xml::parse(file, input, table.as_ref());
    Read {
        sources,
        ast,
        diagnostics,
    }
}

fn rendered(read: &Read) -> String {
    read.diagnostics
        .iter()
        .map(|d| render::human(d, &read.sources, false))
        .collect()
}

/// The input and what skelc says about it, for a snapshot.
fn diagnose(input: &str, table: Table) -> String {
    let read = read("skeleton.xml", input, table);
    assert!(
        !read.diagnostics.is_empty(),
        "expected a diagnostic for:\n{input}"
    );
    format!("{input}\n---\n{}", rendered(&read))
}

fn skeleton(file: &ast::File) -> &ast::Skeleton {
    file.skeletons().next().expect("a skeleton")
}

fn root_joint(file: &ast::File) -> &ast::Joint {
    skeleton(file)
        .body
        .iter()
        .find_map(|s| match s {
            ast::Statement::Joint(j) => Some(j),
            _ => None,
        })
        .expect("a root joint")
}

fn find<'a>(joint: &'a ast::Joint, name: &str) -> Option<&'a ast::Joint> {
    if joint.name.text == name {
        return Some(joint);
    }
    joint.children.iter().find_map(|c| find(c, name))
}

fn names_of_args(expr: &ast::Expr) -> Vec<&ast::Name> {
    match &expr.kind {
        ast::ExprKind::Call { args, .. } => args
            .iter()
            .filter_map(|a| match &a.value.kind {
                ast::ExprKind::Name(n) => Some(n),
                _ => None,
            })
            .collect(),
        _ => Vec::new(),
    }
}

const PAPER_FORM_B: &str = include_str!("fixtures/xml/paper_form_b.xml");
const PAPER_FORM_A: &str = include_str!("fixtures/xml/paper_form_a.xml");

// ---- the tree -------------------------------------------------------------

#[test]
fn form_b_names_are_spanned_at_their_place_in_the_attribute() {
    let read = read("paper_form_b.xml", PAPER_FORM_B, Table::None);
    let root = root_joint(&read.ast);
    let head = find(root, "head").expect("head");
    assert_eq!(read.sources.slice(head.name.span), "head");
    let markers: Vec<(&str, &str)> = names_of_args(&head.rule)
        .into_iter()
        .map(|n| (n.text.as_str(), read.sources.slice(n.span)))
        .collect();
    assert_eq!(
        markers,
        vec![
            ("LFHD", "LFHD"),
            ("RFHD", "RFHD"),
            ("LBHD", "LBHD"),
            ("RBHD", "RBHD")
        ]
    );
    // Each span is the name's own place: the four are at different offsets.
    let starts: Vec<u32> = names_of_args(&head.rule)
        .iter()
        .map(|n| n.span.start)
        .collect();
    assert!(starts.windows(2).all(|w| w[0] + 5 == w[1]), "{starts:?}");
    let knee = find(root, "left_knee").expect("left_knee");
    match &knee.rule.kind {
        ast::ExprKind::Name(name) => {
            assert_eq!(name.text, "LKNE");
            assert_eq!(read.sources.slice(name.span), "LKNE");
        }
        other => panic!("expected a marker, got {other:?}"),
    }
}

#[test]
fn form_b_reads_the_skeleton_attributes_and_uses() {
    let read = read("paper_form_b.xml", PAPER_FORM_B, Table::None);
    let uses: Vec<&str> = read
        .ast
        .items
        .iter()
        .filter_map(|i| match i {
            ast::Item::Use(u) => Some(u.path.as_str()),
            _ => None,
        })
        .collect();
    assert_eq!(uses, vec!["std/markersets"]);
    let skeleton = skeleton(&read.ast);
    assert_eq!(skeleton.name.text, "human");
    assert_eq!(
        skeleton.markerset.as_ref().map(|m| m.text.as_str()),
        Some("plug_in_gait")
    );
    assert!(skeleton.body.iter().any(|s| matches!(
        s,
        ast::Statement::Up {
            axis: ast::UpAxis::Axis(ast::Axis::Y),
            ..
        }
    )));
}

#[test]
fn xml_comments_become_comments_of_the_next_joint() {
    let read = read("paper_form_b.xml", PAPER_FORM_B, Table::None);
    let crotch = find(root_joint(&read.ast), "left_crotch").expect("left_crotch");
    let texts: Vec<&str> = crotch.comments.iter().map(|c| c.text.as_str()).collect();
    assert_eq!(
        texts,
        vec!["// The hips sit 15% of the way from the pelvis markers to the knees."]
    );
}

#[test]
fn form_a_takes_its_rules_and_settings_from_the_paper_human() {
    let read = read("paper_form_a.xml", PAPER_FORM_A, Table::PaperHuman);
    assert_eq!(rendered(&read), "");
    let skeleton = skeleton(&read.ast);
    assert_eq!(skeleton.name.text, "human");
    assert_eq!(
        skeleton.markerset.as_ref().map(|m| m.text.as_str()),
        Some("plug_in_gait")
    );
    let root = root_joint(&read.ast);
    // The joint names and their spans are the XML's.
    assert_eq!(read.sources.slice(root.name.span), "root");
    assert_eq!(read.sources.name(root.name.span.file), "paper_form_a.xml");
    let knee = find(root, "left_knee").expect("left_knee");
    assert_eq!(read.sources.slice(knee.name.span), "left_knee");
    // The rule is std/human's, spanned in std/human.
    assert_eq!(read.sources.name(knee.rule.span.file), "std/human");
    assert_eq!(read.sources.slice(knee.rule.span), "LKNE");
    let back1 = find(root, "back1").expect("back1");
    assert_eq!(
        read.sources.slice(back1.rule.span),
        "collinear(root, throat, at = T10) else lerp(root, throat, 0.52)"
    );
}

#[test]
fn attribute_rules_win_over_the_rule_table() {
    let input = include_str!("fixtures/xml/form_a_overrides.xml");
    let read = read("form_a_overrides.xml", input, Table::PaperHuman);
    assert_eq!(rendered(&read), "");
    let root = root_joint(&read.ast);
    let throat = find(root, "throat").expect("throat");
    assert_eq!(
        read.sources.name(throat.rule.span.file),
        "form_a_overrides.xml"
    );
    assert_eq!(read.sources.slice(throat.rule.span), "LSHO RSHO");
    let head = find(root, "head").expect("head");
    assert_eq!(
        read.sources.slice(head.rule.span),
        "avg(LFHD, RFHD) else avg(LBHD, RBHD)"
    );
}

#[test]
fn rule_attributes_with_entities_map_back_to_the_raw_text() {
    let input = "<skeleton name=\"s\">\n  <joint name=\"root\" rule=\"avg(&quot;R.ASIS&quot;, LASI)\"/>\n</skeleton>\n";
    let read = read("s.xml", input, Table::None);
    assert_eq!(rendered(&read), "");
    let root = root_joint(&read.ast);
    let names = names_of_args(&root.rule);
    assert_eq!(names[0].text, "R.ASIS");
    assert_eq!(read.sources.slice(names[0].span), "&quot;R.ASIS&quot;");
    assert_eq!(read.sources.slice(names[1].span), "LASI");
}

#[test]
fn a_hundred_thousand_nested_elements_give_one_diagnostic() {
    let depth = 100_000;
    let input = format!("{}{}", "<j>".repeat(depth), "</j>".repeat(depth));
    let read = read("deep.xml", &input, Table::None);
    let codes: Vec<&str> = read.diagnostics.iter().map(|d| d.code.id).collect();
    // Every joint of the kept levels lacks a rule; the nesting is reported once.
    assert_eq!(codes.iter().filter(|c| **c == "E0003").count(), 1);
    assert!(codes.iter().all(|c| *c == "E0003" || *c == "E0504"));
}

#[test]
fn a_file_for_another_rule_table_is_one_error_and_a_typo_is_one_per_element() {
    let codes = |input: &str| -> Vec<&'static str> {
        read("a.xml", input, Table::PaperHuman)
            .diagnostics
            .iter()
            .map(|d| d.code.id)
            .collect()
    };
    // Not one element names a joint of `std/human`: one E0509, no E0504.
    let foreign = "<pelvis><femur_l><tibia_l/></femur_l><femur_r/></pelvis>";
    assert_eq!(codes(foreign), ["E0509"]);
    let read_foreign = read("a.xml", foreign, Table::PaperHuman);
    assert!(read_foreign.diagnostics[0]
        .message
        .starts_with("no element of this file is a joint of the rule table"));
    // The paper's names with one typo: that element's own E0504.
    let typo = "<root><left_crotch><left_knee><left_ankel/></left_knee></left_crotch></root>";
    assert_eq!(codes(typo), ["E0504"]);
    // Elements with rule attributes need no table.
    assert_eq!(
        codes("<pelvis avg=\"LASI RASI\"><hip marker=\"LKNE\"/></pelvis>"),
        Vec::<&str>::new()
    );
}

// ---- diagnostics ----------------------------------------------------------

#[test]
fn malformed_mismatched_close_tag() {
    insta::assert_snapshot!(diagnose("<root>\n  <back1>\n</root>\n", Table::None));
}

#[test]
fn malformed_unclosed_root() {
    insta::assert_snapshot!(diagnose("<root>\n  <back1 marker=\"T10\"/>\n", Table::None));
}

#[test]
fn malformed_bare_ampersand() {
    insta::assert_snapshot!(diagnose(
        "<skeleton name=\"arms & legs\">\n</skeleton>\n",
        Table::None
    ));
}

#[test]
fn malformed_duplicate_attribute() {
    insta::assert_snapshot!(diagnose(
        "<root marker=\"SACR\" marker=\"LPSI\"/>\n",
        Table::None
    ));
}

#[test]
fn malformed_empty_file() {
    insta::assert_snapshot!(diagnose("<!-- nothing here -->\n", Table::None));
}

#[test]
fn dtd_billion_laughs_is_refused() {
    insta::assert_snapshot!(diagnose(
        r#"<?xml version="1.0"?>
<!DOCTYPE lolz [
  <!ENTITY lol "lol">
  <!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
  <!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">
]>
<root marker="&lol3;"/>
"#,
        Table::None
    ));
}

#[test]
fn dtd_external_entity_is_refused() {
    insta::assert_snapshot!(diagnose(
        r#"<!DOCTYPE root [ <!ENTITY secret SYSTEM "file:///etc/passwd"> ]>
<root marker="&secret;"/>
"#,
        Table::None
    ));
}

#[test]
fn unknown_element_close_to_joint() {
    insta::assert_snapshot!(diagnose(
        "<skeleton name=\"legs\">\n  <jiont name=\"root\" marker=\"SACR\"/>\n</skeleton>\n",
        Table::None
    ));
}

#[test]
fn unknown_element_is_looked_through() {
    insta::assert_snapshot!(diagnose(
        "<skeleton name=\"legs\">\n  <joint name=\"root\" marker=\"SACR\">\n    <group>\n      <joint name=\"knee\" marker=\"LKNE\"/>\n    </group>\n  </joint>\n</skeleton>\n",
        Table::None
    ));
}

#[test]
fn unknown_attribute_with_suggestion() {
    insta::assert_snapshot!(diagnose(
        "<root marke=\"SACR\">\n  <knee marker=\"LKNE\"/>\n</root>\n",
        Table::None
    ));
}

#[test]
fn joint_without_rule_and_no_table() {
    insta::assert_snapshot!(diagnose(
        "<root marker=\"SACR\">\n  <tail/>\n</root>\n",
        Table::None
    ));
}

#[test]
fn joint_without_rule_in_the_paper_table() {
    insta::assert_snapshot!(diagnose(
        "<root>\n  <back1>\n    <tail/>\n  </back1>\n</root>\n",
        Table::PaperHuman
    ));
}

#[test]
fn conflicting_rule_attributes() {
    insta::assert_snapshot!(diagnose(
        "<root marker=\"SACR\">\n  <throat marker=\"CLAV\" avg=\"LSHO RSHO\"/>\n</root>\n",
        Table::None
    ));
}

#[test]
fn at_without_collinear() {
    insta::assert_snapshot!(diagnose(
        "<root marker=\"SACR\">\n  <back1 marker=\"T10\" at=\"STRN\"/>\n</root>\n",
        Table::None
    ));
}

#[test]
fn missing_names_in_form_b() {
    insta::assert_snapshot!(diagnose(
        "<skeleton>\n  <use/>\n  <joint marker=\"SACR\"/>\n</skeleton>\n",
        Table::None
    ));
}

#[test]
fn invalid_attribute_values() {
    insta::assert_snapshot!(diagnose(
        "<skeleton name=\"legs\" up=\"vertical\">\n  <joint name=\"root\" marker=\"  \"/>\n</skeleton>\n",
        Table::None
    ));
}

#[test]
fn stray_text() {
    insta::assert_snapshot!(diagnose(
        "<skeleton name=\"legs\">\n  <joint name=\"root\">SACR</joint>\n</skeleton>\n",
        Table::None
    ));
}

#[test]
fn name_too_long() {
    let long = "L".repeat(300);
    insta::assert_snapshot!(diagnose(
        &format!("<root avg=\"LASI {long}\"/>\n"),
        Table::None
    ));
}

#[test]
fn syntax_error_inside_a_rule_attribute_is_underlined_in_the_xml() {
    insta::assert_snapshot!(diagnose(
        "<skeleton name=\"s\">\n  <joint name=\"root\" rule=\"avg(&quot;R.ASIS&quot; LASI)\"/>\n</skeleton>\n",
        Table::None
    ));
}

#[test]
fn nesting_too_deep() {
    // 300 levels, one per line, so that the label points at line 257.
    let depth = 300;
    let mut input = String::new();
    for level in 0..depth {
        input.push_str(&format!("<j{level} marker=\"M\">\n"));
    }
    for level in (0..depth).rev() {
        input.push_str(&format!("</j{level}>"));
    }
    let read = read("deep.xml", &input, Table::None);
    insta::assert_snapshot!(format!(
        "(300 elements `<j0>` ... `<j299>`, one per line, each with `marker=\"M\"`)\n---\n{}",
        rendered(&read)
    ));
}

#[test]
fn every_prefix_and_single_byte_change_of_a_fixture_reads_without_panicking() {
    // Truncations and byte swaps reach every error path of the reader:
    // unclosed tags, broken entities, cut attribute values.
    for input in [PAPER_FORM_A, PAPER_FORM_B] {
        let mut sources = SourceMap::new();
        let table = RuleTable::paper_human(&mut sources).0;
        for end in (0..=input.len()).filter(|i| input.is_char_boundary(*i)) {
            let text = &input[..end];
            let file = sources.add("cut.xml", text);
            let _ = xml::parse(file, text, Some(&table));
        }
        for (i, _) in input.char_indices().step_by(7) {
            for replacement in ["<", ">", "&", "\"", "/", "=", " "] {
                let mut text = input.to_string();
                text.replace_range(i..i + 1, replacement);
                let file = sources.add("changed.xml", text.clone());
                let (_, diagnostics) = xml::parse(file, &text, Some(&table));
                for diagnostic in &diagnostics {
                    let _ = render::human(diagnostic, &sources, false);
                }
            }
        }
    }
}

#[test]
fn comments_before_a_use_keep_their_place_in_the_order_written() {
    // At the top of the skeleton they introduce it; further down they stay
    // for the next statement. Either way they stay below the file's own
    // leading comments, as written.
    let input = "<!-- the lab's skeleton -->\n<skeleton name=\"human\">\n  <!-- with the lab's marker sets -->\n  <use href=\"std/markersets\"/>\n  <joint name=\"root\" rule=\"avg(LASI, RASI)\"/>\n  <!-- the pelvis markers -->\n  <use href=\"lab/pelvis\"/>\n  <joint name=\"knee\" marker=\"LKNE\"/>\n</skeleton>\n";
    let read = read("skeleton.xml", input, Table::None);
    assert!(read.diagnostics.is_empty());
    assert_eq!(
        skelc::format::format_file(&read.ast),
        "use \"std/markersets\"\nuse \"lab/pelvis\"\n\n// the lab's skeleton\n// with the lab's marker sets\nskeleton human {\n    joint root = avg(LASI, RASI)\n    // the pelvis markers\n    joint knee = LKNE\n}\n"
    );
}
