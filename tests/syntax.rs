//! The `.skel` parser: the examples of the language reference parse to the
//! expected tree, and every syntax error reads in plain words.

use skelc::diagnostics::render;
use skelc::source::SourceMap;
use skelc::syntax::{self, ast};

fn parse(name: &str, text: &str) -> (ast::File, Vec<skelc::diagnostics::Diagnostic>, SourceMap) {
    let mut sources = SourceMap::new();
    let id = sources.add(name, text);
    let (file, diagnostics) = syntax::parse(id, text);
    (file, diagnostics, sources)
}

fn fixture(name: &str) -> String {
    let path = format!(
        "{}/tests/fixtures/syntax/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"))
}

fn skeletons(file: &ast::File) -> Vec<&ast::Skeleton> {
    file.skeletons().collect()
}

fn joints(skeleton: &ast::Skeleton) -> Vec<&ast::Joint> {
    fn walk<'a>(joint: &'a ast::Joint, out: &mut Vec<&'a ast::Joint>) {
        out.push(joint);
        for child in &joint.children {
            walk(child, out);
        }
    }
    let mut out = Vec::new();
    for statement in &skeleton.body {
        if let ast::Statement::Joint(j) = statement {
            walk(j, &mut out);
        }
    }
    out
}

/// Renders every diagnostic after the input, for snapshots.
fn rendered(text: &str) -> String {
    let (_, diagnostics, sources) = parse("bad.skel", text);
    let mut out = format!("{text}\n---\n");
    for d in &diagnostics {
        out.push_str(&render::human(d, &sources, false));
    }
    out
}

#[test]
fn the_example_of_the_language_reference_parses_to_its_tree() {
    let text = fixture("human_and_one_arm.skel");
    let (file, diagnostics, sources) = parse("human_and_one_arm.skel", &text);
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    assert_eq!(
        file.docs,
        vec!["The simple human of the paper, on the Vicon Plug-in Gait marker set."]
    );
    let ast::Item::Use(use_item) = &file.items[0] else {
        panic!("the first item is not a use: {:?}", file.items[0]);
    };
    assert_eq!(use_item.path, "std/markersets");
    assert_eq!(sources.slice(use_item.path_span), "\"std/markersets\"");

    let all = skeletons(&file);
    let [human, one_arm] = all.as_slice() else {
        panic!("expected two skeletons, got {}", all.len());
    };
    assert_eq!(human.name.text, "human");
    assert_eq!(
        human.markerset.as_ref().map(|m| m.text.as_str()),
        Some("plug_in_gait")
    );
    assert!(matches!(
        human.body[0],
        ast::Statement::Up {
            axis: ast::UpAxis::Axis(ast::Axis::Y),
            ..
        }
    ));
    let names: Vec<&str> = joints(human).iter().map(|j| j.name.text.as_str()).collect();
    assert_eq!(names.len(), 19);
    assert_eq!(&names[..4], &["root", "back1", "back2", "throat"]);
    assert_eq!(names.last(), Some(&"right_toe"));

    let back1 = joints(human)[1];
    assert_eq!(
        sources.slice(back1.rule.span),
        "collinear(root, throat, at = T10)"
    );
    let ast::ExprKind::Call { function, args } = &back1.rule.kind else {
        panic!("back1's rule is not a call: {:?}", back1.rule);
    };
    assert_eq!(function.text, "collinear");
    assert_eq!(args.len(), 3);
    assert_eq!(args[2].name.as_ref().map(|n| n.text.as_str()), Some("at"));
    assert!(matches!(&args[2].value.kind, ast::ExprKind::Name(n) if n.text == "T10"));

    let crotch = joints(human)
        .into_iter()
        .find(|j| j.name.text == "left_crotch")
        .unwrap();
    let ast::ExprKind::Call { args, .. } = &crotch.rule.kind else {
        panic!("left_crotch's rule is not a call");
    };
    assert!(
        matches!(&args[2].value.kind, ast::ExprKind::Number { value, text } if *value == 0.15 && text == "0.15")
    );
    let head = joints(human)
        .into_iter()
        .find(|j| j.name.text == "head")
        .unwrap();
    assert!(!head.has_block && head.children.is_empty());
    assert_eq!(
        sources.slice(head.span),
        "joint head = avg(LFHD, RFHD, LBHD, RBHD)"
    );

    assert_eq!(
        one_arm.extends.as_ref().map(|b| b.text.as_str()),
        Some("human")
    );
    assert_eq!(
        one_arm.docs,
        vec!["The one-armed character of the paper's figure 7: a variant, not a copy."]
    );
    assert!(
        matches!(&one_arm.body[0], ast::Statement::Allow { lint, .. } if lint.text == "unpaired_joint")
    );
    assert!(
        matches!(&one_arm.body[1], ast::Statement::Remove { name, .. } if name.text == "left_shoulder")
    );
}

#[test]
fn orient_statements_parse_in_blocks_and_at_skeleton_level() {
    let text = fixture("orient.skel");
    let (file, diagnostics, _) = parse("orient.skel", &text);
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let skeletons: Vec<&ast::Skeleton> = file.skeletons().collect();
    let ast::Statement::Joint(hip) = &skeletons[0].body[0] else {
        panic!("no hip")
    };
    let hip_orient = hip.orient.as_ref().expect("hip orient");
    assert!(hip_orient.joint.is_none() && hip_orient.aim.is_none());
    assert!(matches!(
        hip_orient.up.as_ref().map(|e| &e.kind),
        Some(ast::ExprKind::Call { function, .. }) if function.text == "offset"
    ));
    // After its children, and with `up` on the next line.
    let knee = &hip.children[0];
    let knee_orient = knee.orient.as_ref().expect("knee orient");
    assert_eq!(knee.children.len(), 1);
    assert!(matches!(
        knee_orient.aim.as_ref().map(|e| &e.kind),
        Some(ast::ExprKind::Name(n)) if n.text == "ankle"
    ));
    assert!(matches!(
        knee_orient.up.as_ref().map(|e| &e.kind),
        Some(ast::ExprKind::Name(n)) if n.text == "LTIB"
    ));
    // At skeleton level, with the joint's name (`aim` is one here).
    let named: Vec<(&str, bool, bool)> = skeletons[1]
        .body
        .iter()
        .filter_map(|s| match s {
            ast::Statement::Orient(o) => Some((
                o.joint.as_ref().map_or("", |n| n.text.as_str()),
                o.aim.is_some(),
                o.up.is_some(),
            )),
            _ => None,
        })
        .collect();
    assert_eq!(
        named,
        vec![
            ("ankle", true, false),
            ("knee", false, true),
            ("hip", true, true)
        ]
    );
}

/// `aim` and `up` may come in either order; a part given twice is E0227 at
/// the second, which is dropped (not a syntax error at its `,`).
#[test]
fn orient_parts_come_in_either_order_and_a_repeated_one_is_reported() {
    let text = "skeleton s {\n    joint root = A {\n        orient up = C, aim = B, aim = D\n        joint knee = B\n    }\n}\n";
    let (file, diagnostics, sources) = parse("o.skel", text);
    let found: Vec<(&str, &str, String)> = diagnostics
        .iter()
        .map(|d| {
            let primary = d.primary().expect("a primary label");
            (
                d.code.id,
                d.message.as_str(),
                sources.slice(primary.span).to_string(),
            )
        })
        .collect();
    assert_eq!(
        found,
        [(
            "E0227",
            "`aim` is given twice in this `orient`",
            "aim = D".to_string()
        )]
    );
    let skeleton = file.skeletons().next().expect("a skeleton");
    let ast::Statement::Joint(root) = &skeleton.body[0] else {
        panic!("no root")
    };
    let orient = root.orient.as_ref().expect("the orient is kept");
    assert!(matches!(
        orient.aim.as_ref().map(|e| &e.kind),
        Some(ast::ExprKind::Name(n)) if n.text == "B"
    ));
    assert!(matches!(
        orient.up.as_ref().map(|e| &e.kind),
        Some(ast::ExprKind::Name(n)) if n.text == "C"
    ));
}

#[test]
fn every_construct_parses_to_its_tree() {
    let text = fixture("every_construct.skel");
    let (file, diagnostics, sources) = parse("every_construct.skel", &text);
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    assert_eq!(file.docs.len(), 2);
    let ast::Item::Use(local) = &file.items[1] else {
        panic!("no second use")
    };
    assert_eq!(local.path, "shared/sets.skel");

    let ast::Item::MarkerSet(lab) = &file.items[2] else {
        panic!("no marker set")
    };
    assert_eq!(
        lab.docs,
        vec!["Markers of a capture whose names are not identifiers."]
    );
    // The trailing comment of the `use` line comes before the marker set.
    assert_eq!(lab.comments[0].text, "// a local import");
    assert!(lab.comments[0].trailing);
    let markers: Vec<&str> = lab.markers.iter().map(|m| m.name.text.as_str()).collect();
    assert_eq!(
        markers,
        [
            "R.ASIS",
            "L.ASIS",
            "Subject01:LKNE",
            "r-knee",
            "tab\there \"quoted\" é",
            "LFHD",
            "RFHD"
        ]
    );
    assert!(lab.markers[0].name.quoted && !lab.markers[5].name.quoted);
    assert_eq!(lab.markers[2].comments[0].text, "// hips");
    assert!(lab.markers[2].comments[0].trailing);
    assert_eq!(lab.markers[5].comments[0].text, "/* the head */");
    assert!(!lab.markers[5].comments[0].trailing);
    assert_eq!(lab.closing_comments[0].text, "// end of the set");

    let all = skeletons(&file);
    let human = all[0];
    assert_eq!(
        human.comments[0].text,
        "/* A block comment\n   over two lines. */"
    );
    assert_eq!(human.docs, vec!["A skeleton with every rule form."]);
    assert!(matches!(
        human.body[0],
        ast::Statement::Up {
            axis: ast::UpAxis::Axis(ast::Axis::Z),
            ..
        }
    ));
    assert_eq!(
        human.closing_comments[0].text,
        "// before the closing brace"
    );

    let joints = joints(human);
    let root = joints[0];
    assert_eq!(root.docs.len(), 1);
    // `a else b else c` is `a else (b else c)`.
    let ast::ExprKind::Else { first, fallback } = &root.rule.kind else {
        panic!("root's rule is not an else: {:?}", root.rule);
    };
    assert_eq!(sources.slice(first.span), "avg(\"R.ASIS\", \"L.ASIS\")");
    assert_eq!(
        sources.slice(fallback.span),
        "SACR else point(x = 0mm, y = 0mm, z = 1m)"
    );
    assert!(matches!(&fallback.kind, ast::ExprKind::Else { .. }));

    let head = joints.iter().find(|j| j.name.text == "head").unwrap();
    let ast::ExprKind::Call { args, .. } = &head.rule.kind else {
        panic!()
    };
    assert!(matches!(
        &args[1].value.kind,
        ast::ExprKind::Length { value, text, unit: ast::Unit::Mm } if *value == -20.0 && text == "-20"
    ));
    let spine = joints.iter().find(|j| j.name.text == "spine").unwrap();
    // A comment at the end of the last child's line stays before the `}`.
    assert_eq!(spine.closing_comments[0].text, "// trailing comment");
    assert!(spine.closing_comments[0].trailing);
    assert_eq!(
        sources.slice(head.span),
        "joint head = offset(LFHD, x = -20mm, z = 2m)"
    );

    let knee = joints.iter().find(|j| j.name.text == "knee").unwrap();
    let ast::ExprKind::Call { args, .. } = &knee.rule.kind else {
        panic!()
    };
    assert!(matches!(&args[2].value.kind, ast::ExprKind::Number { value, .. } if *value == 1e-3));

    let level = joints.iter().find(|j| j.name.text == "level").unwrap();
    assert!(level.has_block && level.children.is_empty());
    let ast::ExprKind::Call { args, .. } = &level.rule.kind else {
        panic!()
    };
    assert!(matches!(
        &args[1].value.kind,
        ast::ExprKind::Component { component: ast::Component::Up, point, .. }
            if matches!(&point.kind, ast::ExprKind::Name(n) if n.text == "head")
    ));

    let variant = all[1];
    assert!(matches!(&variant.body[1], ast::Statement::Remap { name, .. } if name.text == "mid"));
    let ast::Statement::Joint(tail) = &variant.body[2] else {
        panic!()
    };
    assert_eq!(tail.under.as_ref().map(|u| u.text.as_str()), Some("root"));
    assert_eq!(tail.children[0].name.text, "tip");
    assert_eq!(file.trailing_comments[0].text, "// after the last item");
}

#[test]
fn a_byte_order_mark_and_crlf_line_ends_are_accepted() {
    let text = fixture("human_and_one_arm.skel");
    let windows = format!("\u{feff}{}", text.replace('\n', "\r\n"));
    let (file, diagnostics, _) = parse("windows.skel", &windows);
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    assert_eq!(joints(skeletons(&file)[0]).len(), 19);
    assert_eq!(
        file.docs[0],
        "The simple human of the paper, on the Vicon Plug-in Gait marker set."
    );
}

#[test]
fn function_names_are_not_keywords() {
    let (file, diagnostics, _) = parse(
        "names.skel",
        "skeleton s { joint avg = point(x = 1mm, y = 2mm, z = 3mm) joint lerp = avg }",
    );
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let names: Vec<&str> = joints(skeletons(&file)[0])
        .iter()
        .map(|j| j.name.text.as_str())
        .collect();
    assert_eq!(names, ["avg", "lerp"]);
}

#[test]
fn a_rule_in_an_xml_attribute_has_spans_into_the_xml_file() {
    let xml = r#"<joint name="knee" rule="lerp(LKNE, LANK, 0.5)"/>"#;
    let offset = xml.find("lerp").unwrap();
    let rule = &xml[offset..offset + "lerp(LKNE, LANK, 0.5)".len()];
    let mut sources = SourceMap::new();
    let id = sources.add("h.xml", xml);
    let expr = syntax::parse_expr(id, rule, offset).expect("the rule parses");
    assert_eq!(sources.slice(expr.span), "lerp(LKNE, LANK, 0.5)");
    let ast::ExprKind::Call { args, .. } = &expr.kind else {
        panic!()
    };
    assert_eq!(sources.slice(args[1].value.span), "LANK");

    let bad = "avg(LKNE,";
    let errors = syntax::parse_expr(id, bad, offset).expect_err("the rule is broken");
    assert_eq!(errors.len(), 1);
    let label = errors[0].primary().unwrap();
    assert_eq!(label.span.start as usize, offset + bad.len());
}

#[test]
fn three_independent_errors_are_three_diagnostics_and_the_rest_parses() {
    let text = "\
skeleton s {
    joint root = avg(LASI, RASI) {
        joint knee = {
        }
        joint ankle = LANK
        joint toe = LTOE,
    }
    up = w
    allow unused_marker
}
";
    let (file, diagnostics, _) = parse("three.skel", text);
    assert_eq!(diagnostics.len(), 3, "{diagnostics:#?}");
    let names: Vec<&str> = joints(skeletons(&file)[0])
        .iter()
        .map(|j| j.name.text.as_str())
        .collect();
    // `knee`, whose rule is missing, keeps its place with a rule marked
    // broken, so that nothing later reports it again.
    assert_eq!(names, ["root", "knee", "ankle", "toe"]);
    let broken: Vec<bool> = joints(skeletons(&file)[0])
        .iter()
        .map(|j| j.rule.kind.is_error())
        .collect();
    assert_eq!(broken, [false, true, false, false]);
    assert!(matches!(
        skeletons(&file)[0].body.last(),
        Some(ast::Statement::Allow { .. })
    ));
}

#[test]
fn a_broken_skeleton_head_drops_the_skeleton_but_not_the_next_one() {
    let text = "skeleton 3d {\n    joint root = LASI\n}\nskeleton b { joint root = LASI }\n";
    let (file, diagnostics, _) = parse("head.skel", text);
    assert_eq!(diagnostics.len(), 1, "{diagnostics:#?}");
    let names: Vec<&str> = skeletons(&file)
        .iter()
        .map(|s| s.name.text.as_str())
        .collect();
    assert_eq!(names, ["b"]);
}

#[test]
fn errors_in_several_items_are_each_reported() {
    let text = "\
markerset a { LASI RASI
skeleton b : a { joint root = }
skeleton c { joint root = LASI }
";
    let (file, diagnostics, _) = parse("items.skel", text);
    assert_eq!(diagnostics.len(), 2, "{diagnostics:#?}");
    let names: Vec<&str> = skeletons(&file)
        .iter()
        .map(|s| s.name.text.as_str())
        .collect();
    assert_eq!(names, ["b", "c"]);
}

macro_rules! syntax_snapshots {
    ($($name:ident: $input:expr;)*) => {
        $(
            #[test]
            fn $name() {
                insta::assert_snapshot!(stringify!($name), rendered($input));
            }
        )*
    };
}

syntax_snapshots! {
    missing_rule_after_eq: "skeleton s {\n    joint knee = }\n";
    unclosed_joint_block: "skeleton s {\n    joint root = LASI {\n        joint knee = LKNE {\n";
    unclosed_skeleton_before_next_item: "skeleton a {\n    joint root = LASI\n\nskeleton b {\n    joint root = LASI\n}\n";
    unterminated_string: "skeleton s {\n    joint root = \"R.ASIS\n}\n";
    unterminated_comment: "skeleton s {\n    joint root = LASI /* left hip\n}\n";
    unknown_escape: "markerset m { \"R\\qASIS\" }\n";
    keyword_as_name: "markerset m { LASI up }\n";
    semicolon: "skeleton s {\n    joint root = LASI;\n}\n";
    statement_in_joint_block: "skeleton s extends base {\n    joint root = LASI {\n        remove knee\n    }\n}\n";
    joint_outside_skeleton: "joint root = LASI\n";
    missing_joint_keyword: "skeleton s {\n    root = LASI\n}\n";
    bad_axis: "skeleton s {\n    up = w\n}\n";
    missing_comma: "skeleton s {\n    joint root = avg(LASI RASI)\n}\n";
    unclosed_call: "skeleton s {\n    joint root = avg(LASI, RASI\n}\n";
    bad_component: "skeleton s {\n    joint root = point(x = LASI.w, y = 0mm, z = 0mm)\n}\n";
    dotted_marker_without_quotes: "skeleton s {\n    joint root = R.ASIS\n}\n";
    missing_name_after_skeleton: "skeleton {\n}\n";
    missing_marker_set_name: "skeleton s : {\n}\n";
    missing_use_path: "use std/markersets\n";
    missing_else_fallback: "skeleton s {\n    joint root = LASI else\n}\n";
    leading_point_number: "skeleton s {\n    joint root = lerp(LASI, RASI, .5)\n}\n";
    stray_closing_brace: "skeleton s {\n    joint root = LASI\n}\n}\n";
    bad_unicode_escape: "markerset m { \"\\u{110000}\" }\n";
    non_ascii_character: "skeleton s {\n    joint rôot = LASI\n}\n";
    number_too_large: "skeleton s {\n    joint root = lerp(LASI, RASI, 1e999)\n}\n";
    unknown_unit: "skeleton s {\n    joint root = offset(LASI, x = 3km, y = 2MM)\n}\n";
    broken_skeleton_head_still_reads_the_body: "skeleton 3d : {\n    joint root = LASI {\n        joint knee = \n    }\n    up = w\n    allow unused_marker\n}\n\nskeleton ok {\n    joint a = LASI,\n}\n";
    skeleton_head_without_brace_reads_the_body: "skeleton s : m\n    joint root = LASI {\n        joint knee = \n    }\n}\n\nskeleton t { joint x = }\n";
    nameless_unclosed_skeleton: "skeleton {\n    joint root = LASI {\n        joint knee = LKNE\n    }\n";
    broken_joint_head_still_reads_the_block: "skeleton s {\n    joint root = avg(LASI RASI) {\n        joint spine = LASI {\n            joint head =\n        }\n        up = w\n    }\n    joint other = LASI\n}\n";
    broken_joint_head_without_brace_skips_to_the_sibling: "skeleton s {\n    joint root = LASI {\n        joint knee = avg(LKNE RKNE)\n        joint ankle =\n    }\n}\n";
}

fn codes_of(text: &str) -> Vec<&'static str> {
    let (_, diagnostics, _) = parse("limits.skel", text);
    diagnostics.iter().map(|d| d.code.id).collect()
}

#[test]
fn nesting_deeper_than_the_limit_is_refused_before_parsing() {
    let deep_blocks = format!("skeleton s {{\n{}", "joint a = b {\n".repeat(100_000));
    assert_eq!(codes_of(&deep_blocks), ["E0003"]);
    let deep_calls = format!("skeleton s {{ joint a = {} }}", "avg(".repeat(100_000));
    assert_eq!(codes_of(&deep_calls), ["E0003"]);
    // The label is on the first brace over the limit.
    let (_, diagnostics, sources) = parse("deep.skel", &deep_blocks);
    let label = diagnostics[0].primary().unwrap();
    assert_eq!(sources.slice(label.span), "{");
    assert_eq!(
        sources
            .get(label.span.file)
            .line_column(label.span.start as usize)
            .0,
        257
    );
}

#[test]
fn nesting_at_the_limit_parses() {
    let depth = skelc::syntax::MAX_NESTING;
    let calls = format!(
        "skeleton s {{ joint a = {}b{} }}",
        "avg(".repeat(depth - 1),
        ")".repeat(depth - 1)
    );
    assert_eq!(codes_of(&calls), Vec::<&str>::new());
}

#[test]
fn long_else_and_component_chains_are_refused_without_recursion() {
    let elses = format!("skeleton s {{ joint a = {}b }}", "b else ".repeat(10_000));
    assert_eq!(codes_of(&elses), ["E0003"]);
    let components = format!("skeleton s {{ joint a = b{} }}", ".x".repeat(10_000));
    assert_eq!(codes_of(&components), ["E0003"]);
}

#[test]
fn a_fifty_megabyte_line_gives_a_diagnostic() {
    let name = "a".repeat(50 * 1024 * 1024);
    let long_name = format!("skeleton s {{ joint root = {name} }}");
    assert_eq!(codes_of(&long_name), ["E0004"]);
    let comment = format!("skeleton s {{ joint root = LASI }} // {name}");
    assert_eq!(codes_of(&comment), Vec::<&str>::new());
}

// ---- recovery that keeps the tree -----------------------------------------

/// The parent of each joint, by name, in tree order.
fn parents(skeleton: &ast::Skeleton) -> Vec<(String, Option<String>)> {
    fn walk(joint: &ast::Joint, parent: Option<&str>, out: &mut Vec<(String, Option<String>)>) {
        out.push((joint.name.text.clone(), parent.map(String::from)));
        for child in &joint.children {
            walk(child, Some(&joint.name.text), out);
        }
    }
    let mut out = Vec::new();
    for statement in &skeleton.body {
        if let ast::Statement::Joint(joint) = statement {
            walk(joint, None, &mut out);
        }
    }
    out
}

fn pairs(list: &[(&str, Option<&str>)]) -> Vec<(String, Option<String>)> {
    list.iter()
        .map(|(a, b)| (a.to_string(), b.map(String::from)))
        .collect()
}

#[test]
fn a_joint_whose_head_does_not_parse_keeps_its_name_place_and_children() {
    let text = "\
skeleton s {
    joint root = avg(LASI RASI) {
        joint left-knee = LKNE {
            joint ankle = LANK
        }
    }
}
";
    let (file, diagnostics, _) = parse("broken.skel", text);
    assert_eq!(diagnostics.len(), 2, "{diagnostics:#?}");
    let skeleton = skeletons(&file)[0];
    assert_eq!(
        parents(skeleton),
        pairs(&[
            ("root", None),
            ("left-knee", Some("root")),
            ("ankle", Some("left-knee")),
        ])
    );
    let all = joints(skeleton);
    // The broken rule keeps the names it mentions, for the unused-marker lint.
    match &all[0].rule.kind {
        ast::ExprKind::Error { names } => {
            let names: Vec<&str> = names.iter().map(|n| n.text.as_str()).collect();
            assert_eq!(names, ["LASI", "RASI"]);
        }
        other => panic!("expected a broken rule, found {other:?}"),
    }
    assert!(all[1].rule.kind.is_error());
    assert!(!all[2].rule.kind.is_error());
}

#[test]
fn an_unquoted_use_path_is_kept() {
    let (file, diagnostics, _) = parse("use.skel", "use std/markersets\n");
    assert_eq!(diagnostics.len(), 1);
    match file.items.as_slice() {
        [ast::Item::Use(u)] => assert_eq!(u.path, "std/markersets"),
        other => panic!("expected one `use`, found {other:?}"),
    }
}

#[test]
fn a_missing_brace_found_by_indentation_gives_the_tree_the_author_meant() {
    let missing_open = "\
skeleton s {
    joint root = LASI {
        joint knee = LKNE
            joint ankle = LANK
        }
        joint hip = RASI
    }
}
";
    let missing_close = "\
skeleton s {
    joint root = LASI {
        joint knee = LKNE {
            joint ankle = LANK
        joint hip = RASI
    }
}
";
    let meant = pairs(&[
        ("root", None),
        ("knee", Some("root")),
        ("ankle", Some("knee")),
        ("hip", Some("root")),
    ]);
    for text in [missing_open, missing_close] {
        let (file, diagnostics, _) = parse("braces.skel", text);
        assert_eq!(diagnostics.len(), 1, "{diagnostics:#?}");
        assert_eq!(parents(skeletons(&file)[0]), meant, "{text}");
    }
}

#[test]
fn a_head_continued_on_the_next_line_still_parses() {
    let text = "skeleton s {\n    joint a = offset(LASI,\n        y = LASI.\n        up)\n    joint b = avg(LASI,\n        RASI)\n        under a\n}\n";
    let (_, diagnostics, _) = parse("lines.skel", text);
    assert!(diagnostics.is_empty(), "{diagnostics:#?}");
}

// ---- the joint-centre language: `param`, `let`, arithmetic -------------------

/// An expression with every node in parentheses, to show the tree's shape:
/// `(a + (b * c))`; `-x` is `(neg x)`, `(x)` written is `[x]`.
fn shape(expr: &ast::Expr) -> String {
    match &expr.kind {
        ast::ExprKind::Name(n) => n.text.clone(),
        ast::ExprKind::Number { text, .. } => text.clone(),
        ast::ExprKind::Length { text, unit, .. } => format!("{text}{}", unit.suffix()),
        ast::ExprKind::Degrees { value, .. } => format!("{value}deg"),
        ast::ExprKind::Call { function, args } => {
            let args: Vec<String> = args
                .iter()
                .map(|a| match &a.name {
                    Some(n) => format!("{}={}", n.text, shape(&a.value)),
                    None => shape(&a.value),
                })
                .collect();
            format!("{}({})", function.text, args.join(","))
        }
        ast::ExprKind::Component {
            point, component, ..
        } => format!("{}.{}", shape(point), component.word()),
        ast::ExprKind::Else { first, fallback } => {
            format!("({} else {})", shape(first), shape(fallback))
        }
        ast::ExprKind::Binary {
            op, left, right, ..
        } => format!("({} {} {})", shape(left), op.symbol(), shape(right)),
        ast::ExprKind::Negate { operand } => format!("(neg {})", shape(operand)),
        ast::ExprKind::Paren { inner } => format!("[{}]", shape(inner)),
        ast::ExprKind::Error { .. } => "ERROR".to_string(),
    }
}

/// The shape of a lone rule.
fn rule_shape(rule: &str) -> String {
    let text = format!("skeleton s {{\n    joint a = {rule}\n}}\n");
    let (file, diagnostics, _) = parse("rule.skel", &text);
    assert!(diagnostics.is_empty(), "{rule}: {diagnostics:?}");
    shape(&joints(skeletons(&file)[0])[0].rule)
}

#[test]
fn products_bind_tighter_than_sums_and_both_fold_left() {
    assert_eq!(rule_shape("a + b * c"), "(a + (b * c))");
    assert_eq!(rule_shape("a * b + c"), "((a * b) + c)");
    assert_eq!(rule_shape("a - b - c"), "((a - b) - c)");
    assert_eq!(rule_shape("a / b / c"), "((a / b) / c)");
    assert_eq!(rule_shape("a - b * c / d + e"), "((a - ((b * c) / d)) + e)");
    assert_eq!(rule_shape("(a + b) * c"), "([(a + b)] * c)");
    // `else` binds loosest of all.
    assert_eq!(rule_shape("a + b else c * d"), "((a + b) else (c * d))");
}

#[test]
fn unary_minus_binds_tightest_and_a_minus_after_an_operand_is_binary() {
    assert_eq!(rule_shape("-a * b"), "((neg a) * b)");
    assert_eq!(rule_shape("- x"), "(neg x)");
    assert_eq!(rule_shape("--x"), "(neg (neg x))");
    // Components bind tighter still: `-P.x` is `-(P.x)`.
    assert_eq!(rule_shape("-P.x"), "(neg P.x)");
    // A rigger's subtractions, however they are spaced.
    assert_eq!(rule_shape("LASI - RASI"), "(LASI - RASI)");
    assert_eq!(rule_shape("LASI-RASI"), "(LASI - RASI)");
    assert_eq!(rule_shape("a -3"), "(a - 3)");
    assert_eq!(rule_shape("a-3mm"), "(a - 3mm)");
    assert_eq!(rule_shape("a - -3"), "(a - -3)");
    // A `-` before a digit where an operand starts is the number's sign.
    assert_eq!(rule_shape("f(-3)"), "f(-3)");
    assert_eq!(rule_shape("offset(p, y = -20mm)"), "offset(p,y=-20mm)");
    assert_eq!(rule_shape("-3 * a"), "(-3 * a)");
    assert_eq!(rule_shape("- 3"), "(neg 3)");
}

#[test]
fn degrees_origin_and_parenthesised_fallbacks_parse() {
    assert_eq!(rule_shape("lerp(a, b, 28.6deg)"), "lerp(a,b,28.6deg)");
    assert_eq!(rule_shape("-90deg"), "-90deg");
    assert_eq!(rule_shape("f.origin"), "f.origin");
    assert_eq!(
        rule_shape("frame(origin = a, y = b - a, x = c - a).origin"),
        "frame(origin=a,y=(b - a),x=(c - a)).origin"
    );
    assert_eq!(rule_shape("(a else b).x"), "[(a else b)].x");
    assert_eq!(rule_shape("avg((a else b), c)"), "avg([(a else b)],c)");
    assert_eq!(
        rule_shape("(SACR else avg(LPSI, RPSI)) + v"),
        "([(SACR else avg(LPSI,RPSI))] + v)"
    );
    assert_eq!(
        rule_shape("a else (b - c) else d"),
        "(a else ([(b - c)] else d))"
    );
}

#[test]
fn params_and_lets_are_statements_of_the_skeleton_body() {
    let text = "skeleton s {\n    /// measured\n    param LegLength: Length\n    param Theta: Number = 28.6deg\n    let half = LegLength / 2\n    joint a = M\n}\n";
    let (file, diagnostics, sources) = parse("p.skel", text);
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let body = &skeletons(&file)[0].body;
    let ast::Statement::Param(leg) = &body[0] else {
        panic!("{:?}", body[0])
    };
    assert_eq!(leg.name.text, "LegLength");
    assert_eq!(leg.ty, ast::ParamType::Length);
    assert_eq!(sources.slice(leg.ty_span), "Length");
    assert_eq!(leg.docs, ["measured"]);
    assert!(leg.default.is_none());
    let ast::Statement::Param(theta) = &body[1] else {
        panic!("{:?}", body[1])
    };
    assert_eq!(theta.ty, ast::ParamType::Number);
    assert_eq!(
        theta.default.as_ref().map(shape).as_deref(),
        Some("28.6deg")
    );
    let ast::Statement::Let(half) = &body[2] else {
        panic!("{:?}", body[2])
    };
    assert_eq!(half.name.text, "half");
    assert_eq!(shape(&half.value), "(LegLength / 2)");
    assert_eq!(sources.slice(half.span), "let half = LegLength / 2");
    assert!(matches!(body[3], ast::Statement::Joint(_)));
    // `param` and `let` are keywords now: a marker so named is a string.
    assert!(!syntax::is_plain_name("param") && !syntax::is_plain_name("let"));
}

#[test]
fn broken_params_lets_and_operators_are_reported_in_words() {
    insta::assert_snapshot!(
        "joint_centre_syntax_errors",
        rendered(
            "skeleton s {\n    param Leg: Angle\n    let = 3\n    joint a = b +\n    joint c = (d\n    joint e = f * * g\n    joint h = M {\n        let x = 1\n    }\n}\n"
        )
    );
}

#[test]
fn a_hundred_thousand_deep_expression_is_refused_without_recursion() {
    let parens = format!(
        "skeleton s {{ joint a = {}b{} }}",
        "(".repeat(100_000),
        ")".repeat(100_000)
    );
    assert_eq!(codes_of(&parens), ["E0003"]);
    let minus = format!("skeleton s {{ joint a = {}b }}", "- ".repeat(100_000));
    assert_eq!(codes_of(&minus), ["E0003"]);
    let sum = format!("skeleton s {{ joint a = b{} }}", " + b".repeat(100_000));
    assert_eq!(codes_of(&sum), ["E0003"]);
    let deep = skelc::syntax::MAX_NESTING;
    let at_limit = format!(
        "skeleton s {{ joint a = {}b{} }}",
        "(".repeat(deep - 1),
        ")".repeat(deep - 1)
    );
    assert_eq!(codes_of(&at_limit), Vec::<&str>::new());
}
