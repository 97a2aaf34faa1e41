//! Resolution and checking, from `.skel` text.
//!
//! Each test parses small files with the real parser, resolves them with a
//! loader over a map of strings (so imports need no file system), and
//! snapshots the rendered diagnostics together with the input. Every code
//! the resolver emits has a test here; `tests/diagnostics/E02*` and
//! `W000*` drive the same codes through the binary.

use std::collections::BTreeSet;

use skelc::diagnostics::render::human;
use skelc::diagnostics::Diagnostic;
use skelc::resolve::{self, ir, Loaded, Loader};
use skelc::source::SourceMap;

/// Imports served from a list of (path, text).
struct MapLoader<'f>(&'f [(&'f str, &'f str)]);

impl Loader for MapLoader<'_> {
    fn load(&mut self, _from: &str, path: &str) -> Result<Loaded, String> {
        self.0
            .iter()
            .find(|(name, _)| *name == path)
            .map(|(name, text)| Loaded {
                name: name.to_string(),
                key: name.to_string(),
                text: text.to_string(),
            })
            .ok_or_else(|| "no such file".to_string())
    }
}

/// The outcome of checking the first of `files`; the others are what its
/// `use` items may load.
struct Checked {
    program: ir::Program,
    diagnostics: Vec<Diagnostic>,
    sources: SourceMap,
    input: String,
}

impl Checked {
    fn codes(&self) -> BTreeSet<&'static str> {
        self.diagnostics.iter().map(|d| d.code.id).collect()
    }

    fn count(&self, code: &str) -> usize {
        self.diagnostics
            .iter()
            .filter(|d| d.code.id == code)
            .count()
    }

    fn rendered(&self) -> String {
        self.diagnostics
            .iter()
            .map(|d| human(d, &self.sources, false))
            .collect()
    }

    /// The input and the rendered diagnostics, for a snapshot.
    fn shown(&self) -> String {
        format!("{}\n---\n{}", self.input, self.rendered())
    }
}

fn check_files(files: &[(&str, &str)]) -> Checked {
    let (root_name, root_text) = files[0];
    let mut sources = SourceMap::new();
    let id = sources.add(root_name, root_text);
    let (tree, mut diagnostics) = skelc::syntax::parse(id, root_text);
    assert!(
        diagnostics.is_empty(),
        "the test input must parse: {diagnostics:?}"
    );
    let (program, resolved) = resolve::resolve(&tree, &mut sources, &mut MapLoader(files));
    diagnostics.extend(resolved);
    let input = if files.len() == 1 {
        root_text.to_string()
    } else {
        files
            .iter()
            .map(|(name, text)| format!("// ---- {name}\n{text}"))
            .collect()
    };
    Checked {
        program,
        diagnostics,
        sources,
        input,
    }
}

fn check(text: &str) -> Checked {
    check_files(&with_lab(text))
}

/// Checks `files`, asserts that exactly the codes `expected` are reported,
/// and snapshots the input with the rendered output under `name`.
fn case_files(name: &str, files: &[(&str, &str)], expected: &[&str]) -> Checked {
    let checked = check_files(files);
    let expected: BTreeSet<&str> = expected.iter().copied().collect();
    assert_eq!(checked.codes(), expected, "{}", checked.rendered());
    insta::assert_snapshot!(name, checked.shown());
    checked
}

fn case(name: &str, text: &str, expected: &[&str]) -> Checked {
    case_files(name, &with_lab(text), expected)
}

/// The file `text`, and `lab.skel` when it imports that.
fn with_lab(text: &str) -> Vec<(&str, &str)> {
    let mut files = vec![("test.skel", text)];
    if text.contains("use \"lab.skel\"") {
        files.push(("lab.skel", LAB));
    }
    files
}

/// A small marker set. The tests import it from `lab.skel`, so that a
/// skeleton using only some of its markers draws no `unused_marker`
/// (which applies to sets in the skeleton's own file) into every snapshot.
const LAB: &str = "markerset lab { LASI RASI LKNE RKNE T10 C7 }\n";

fn lab(body: &str) -> String {
    format!("use \"lab.skel\"\n\n{body}")
}

/// The base skeleton that the inheritance tests extend.
const BASE: &str = r#"use "lab.skel"

skeleton base : lab {
    joint root = avg(LASI, RASI) {
        joint spine = collinear(root, neck, at = T10) {
            joint neck = C7
        }
        joint left_knee = LKNE
        joint right_knee = RKNE
    }
}
"#;

fn derived(body: &str) -> String {
    format!("{BASE}\n{body}")
}

// ---- the five-mistakes run --------------------------------------------

#[test]
fn five_independent_mistakes_are_all_reported_in_one_run() {
    let checked = case(
        "five_mistakes",
        r#"use "lab.skel"

skeleton walker : lab {
    up = y
    allow unusd_marker
    joint root = avg(LASI, RASI) {
        joint spine = collinear(root, neck, at = 1.5) {
            joint neck = offset(spine, y = 20mm)
        }
        joint left_knee = LKNEE
        joint right_knee = lerp(RASI, RKNE)
    }
}
"#,
        // unknown lint, Number for a height, a rule cycle, a misspelled
        // marker, and a `lerp` without its fraction.
        &["E0225", "E0210", "E0208", "E0206", "E0209"],
    );
    assert_eq!(checked.diagnostics.len(), 5, "{}", checked.rendered());
    assert!(checked.program.skeletons.is_empty());
}

// ---- imports ----------------------------------------------------------

#[test]
fn e0201_missing_imports_point_at_the_use() {
    case(
        "E0201_unresolved_import",
        "use \"sets.skel\"\nuse \"std/humen\"\n\nskeleton s { joint root = LASI }\n",
        &["E0201"],
    );
}

#[test]
fn e0202_an_import_cycle_through_two_files_is_drawn_as_a_chain() {
    let checked = case_files(
        "E0202_import_cycle",
        &[
            (
                "a.skel",
                "use \"b.skel\"\n\nskeleton a : lab { joint root = avg(LASI, RASI) }\n",
            ),
            ("b.skel", "use \"a.skel\"\n\nmarkerset lab { LASI RASI }\n"),
        ],
        &["E0202"],
    );
    let cycle = &checked.diagnostics[0];
    assert!(cycle.message.ends_with("a.skel -> b.skel -> a.skel"));
    assert_eq!(cycle.labels.len(), 2, "one label on each `use`");
}

#[test]
fn imported_items_are_visible_transitively() {
    // main imports rig, which imports sets: main sees the set of sets.skel.
    let checked = check_files(&[
        (
            "main.skel",
            "use \"rig.skel\"\n\nskeleton mine extends rig { remap root = avg(LASI, RASI) }\n",
        ),
        (
            "rig.skel",
            "use \"sets.skel\"\n\nskeleton rig : lab { joint root = LASI }\n",
        ),
        ("sets.skel", "markerset lab { LASI RASI }\n"),
    ]);
    assert!(checked.diagnostics.is_empty(), "{}", checked.rendered());
    let mine = &checked.program.skeletons[0];
    assert_eq!(mine.markerset.as_deref(), Some("lab"));
    assert!(checked.sources.find("sets.skel").is_some());
}

#[test]
fn std_marker_sets_and_skeletons_are_imported() {
    let checked = check(
        r#"use "std/markersets"

skeleton legs : plug_in_gait {
    joint root = avg(LASI, RASI) {
        joint left_knee = LKNE
        joint right_knee = RKNE
    }
}
"#,
    );
    // The std set lists many markers `legs` does not use; an imported
    // protocol set is not the skeleton author's to trim (no W0001).
    assert!(checked.diagnostics.is_empty(), "{}", checked.rendered());
    assert_eq!(
        checked.program.skeletons[0].markerset.as_deref(),
        Some("plug_in_gait")
    );

    let checked = check(
        "use \"std/human\"\n\nskeleton lefty extends human {\n    allow unpaired_joint\n    remove right_shoulder\n}\n",
    );
    assert!(checked.diagnostics.is_empty(), "{}", checked.rendered());
    let lefty = &checked.program.skeletons[0];
    assert_eq!(lefty.name, "lefty");
    assert!(lefty.joints.iter().all(|j| j.name != "right_wrist"));
    assert!(lefty.joints.iter().any(|j| j.name == "left_wrist"));
    assert_eq!(lefty.joints[0].name, "root");
}

// ---- names of items -----------------------------------------------------

#[test]
fn e0203_unknown_marker_set_suggests_a_close_one() {
    case(
        "E0203_unknown_markerset",
        &lab("skeleton s : labb { joint root = LASI }\n"),
        &["E0203"],
    );
}

#[test]
fn e0204_unknown_base_skeleton() {
    case(
        "E0204_unknown_base",
        &derived("skeleton mine extends bsae { remove left_knee }\n"),
        &["E0204"],
    );
}

#[test]
fn e0222_duplicate_items_also_across_imports() {
    case(
        "E0222_duplicate_item",
        "markerset lab { LASI RASI }\nmarkerset lab { RASI }\n\nskeleton s : lab { joint root = avg(LASI, RASI) }\nskeleton s : lab { joint hips = avg(RASI, LASI) }\n",
        &["E0222"],
    );
    let checked = case_files(
        "E0222_duplicate_item_imported",
        &[
            (
                "main.skel",
                "use \"sets.skel\"\n\nmarkerset lab { LASI }\n\nskeleton s : lab { joint root = LASI }\n",
            ),
            ("sets.skel", "markerset lab { LASI RASI }\n"),
        ],
        &["E0222"],
    );
    assert!(checked.rendered().contains("sets.skel"));
}

#[test]
fn e0226_a_marker_listed_twice() {
    case(
        "E0226_duplicate_marker",
        "markerset lab { LASI RASI LASI }\n\nskeleton s : lab { joint root = avg(LASI, RASI) }\n",
        &["E0226"],
    );
}

#[test]
fn e0228_skeletons_extending_each_other() {
    case(
        "E0228_inheritance_cycle",
        "skeleton a extends b { joint x = M1 }\nskeleton b extends c { joint y = M2 }\nskeleton c extends a { joint z = M3 }\n",
        &["E0228"],
    );
}

// ---- joints -------------------------------------------------------------

#[test]
fn e0205_duplicate_joint_in_one_skeleton_and_across_inheritance() {
    case(
        "E0205_duplicate_joint",
        &lab("skeleton s : lab {\n    joint root = avg(LASI, RASI) {\n        joint knee = LKNE\n        joint knee = RKNE\n    }\n}\n"),
        &["E0205"],
    );
    let checked = case(
        "E0205_duplicate_joint_inherited",
        &derived("skeleton mine extends base {\n    joint left_knee = LASI under root\n}\n"),
        &["E0205"],
    );
    // Both places labelled: the base's joint and the derived one.
    assert_eq!(checked.diagnostics[0].labels.len(), 2);
}

#[test]
fn e0215_no_root_and_e0216_several_roots() {
    case("E0215_no_root", "skeleton empty { }\n", &["E0215"]);
    case(
        "E0215_no_root_all_removed",
        &derived("skeleton nothing extends base { remove root }\n"),
        &["E0215"],
    );
    case(
        "E0216_multiple_roots",
        &lab("skeleton s : lab {\n    joint root = avg(LASI, RASI)\n    joint hips = LASI\n    joint neck = C7\n}\n"),
        &["E0216"],
    );
}

#[test]
fn e0217_a_quoted_joint_name_that_maya_cannot_take() {
    case(
        "E0217_invalid_maya_name",
        &lab("skeleton s : lab {\n    joint root = avg(LASI, RASI) {\n        joint \"left.knee\" = LKNE\n    }\n}\n"),
        &["E0217"],
    );
}

#[test]
fn e0218_a_joint_named_like_a_maya_camera() {
    case(
        "E0218_reserved_maya_name",
        &lab("skeleton s : lab {\n    joint root = avg(LASI, RASI) {\n        joint persp = C7\n    }\n}\n"),
        &["E0218"],
    );
}

#[test]
fn e0207_a_joint_named_like_a_marker() {
    case(
        "E0207_ambiguous_name",
        &lab("skeleton s : lab {\n    joint root = avg(LASI, RASI) {\n        joint T10 = C7\n    }\n}\n"),
        &["E0207"],
    );
}

/// The ambiguous name used in rules is reported once, at the joint: not
/// again as a cycle through the joint, nor as an unused marker.
#[test]
fn e0207_a_joint_named_like_a_marker_and_used_is_one_report() {
    let checked = case(
        "E0207_ambiguous_name_used",
        "markerset m { LASI RASI LKNE }\n\nskeleton s : m {\n    joint root = avg(LASI, RASI) {\n        joint LKNE = LKNE {\n            joint shin = lerp(LKNE, root, 0.5)\n        }\n    }\n}\n",
        &["E0207"],
    );
    assert_eq!(checked.rendered().matches("error[").count(), 1);
}

#[test]
fn e0227_up_set_twice() {
    case(
        "E0227_duplicate_setting",
        &lab("skeleton s : lab {\n    up = y\n    up = z\n    joint root = avg(LASI, RASI)\n}\n"),
        &["E0227"],
    );
}

// ---- names in rules -------------------------------------------------------

#[test]
fn e0206_did_you_mean_over_joints_and_markers() {
    let checked = case(
        "E0206_unknown_name",
        &lab("skeleton s : lab {\n    joint root = avg(LASI, RASI) {\n        joint throat = C7 {\n            joint head = offset(throt, y = 20cm)\n        }\n        joint left_knee = LKNEE\n        joint right_knee = RKNE\n    }\n}\n"),
        &["E0206"],
    );
    let helps: Vec<String> = checked
        .diagnostics
        .iter()
        .flat_map(|d| d.help.clone())
        .collect();
    assert_eq!(
        helps,
        ["did you mean `throat`?", "did you mean `LKNE`?"],
        "a joint, then a marker"
    );
}

#[test]
fn e0221_a_marker_the_set_does_not_list() {
    case(
        "E0221_marker_not_in_set",
        &lab("skeleton s : lab {\n    joint root = avg(LASI, RASI) {\n        joint head = avg(LFHD, RFHD, LBHD)\n    }\n}\n"),
        &["E0221"],
    );
}

#[test]
fn without_a_marker_set_every_other_name_is_a_marker() {
    let checked =
        check("skeleton s { joint root = avg(LASI, \"R.ASIS\") { joint head = LFHD } }\n");
    assert!(checked.diagnostics.is_empty(), "{}", checked.rendered());
}

#[test]
fn e0208_a_rule_cycle_is_drawn_as_a_chain() {
    let checked = case(
        "E0208_rule_cycle",
        &lab("skeleton s : lab {\n    joint root = avg(LASI, RASI) {\n        joint back1 = collinear(root, throat, at = T10) {\n            joint throat = lerp(back1, neck, 0.5) {\n                joint neck = avg(throat, C7)\n            }\n        }\n    }\n}\n"),
        &["E0208"],
    );
    assert!(checked.diagnostics[0]
        .message
        .ends_with("back1 -> throat -> back1"));
}

// ---- calls and types ------------------------------------------------------

#[test]
fn e0209_wrong_number_of_arguments() {
    case(
        "E0209_wrong_arity",
        &lab("skeleton s : lab {\n    joint root = avg(LASI) {\n        joint a = lerp(LASI, RASI)\n        joint b = collinear(root, at = T10)\n        joint c = offset(root, LASI, y = 1cm)\n    }\n}\n"),
        &["E0209"],
    );
}

#[test]
fn e0210_expected_and_found_types() {
    let checked = case(
        "E0210_type_mismatch",
        &lab("skeleton s : lab {\n    joint root = avg(LASI, RASI) {\n        joint a = offset(root, y = 20)\n        joint b = avg(LASI, 20mm)\n        joint c = lerp(LASI, RASI, LKNE)\n    }\n}\n"),
        &["E0210"],
    );
    let messages: Vec<&str> = checked
        .diagnostics
        .iter()
        .map(|d| d.message.as_str())
        .collect();
    assert_eq!(
        messages,
        [
            "expected a Length, found a Number",
            "expected a Point, found a Length",
            "expected a Number, found a Point",
        ]
    );
}

#[test]
fn e0211_unknown_e0212_duplicate_and_e0213_missing_arguments() {
    case(
        "E0211_unknown_argument",
        &lab("skeleton s : lab {\n    joint root = avg(LASI, RASI) {\n        joint a = collinear(root, C7, height = T10)\n    }\n}\n"),
        &["E0211", "E0213"],
    );
    case(
        "E0212_duplicate_argument",
        &lab("skeleton s : lab {\n    joint root = avg(LASI, RASI) {\n        joint a = offset(root, y = 1cm, y = 2cm)\n    }\n}\n"),
        &["E0212"],
    );
    case(
        "E0213_missing_argument",
        &lab("skeleton s : lab {\n    joint root = avg(LASI, RASI) {\n        joint a = collinear(root, C7)\n        joint b = point(x = root.x, y = C7.y)\n        joint c = offset(root)\n    }\n}\n"),
        &["E0213"],
    );
}

#[test]
fn e0214_unknown_function() {
    case(
        "E0214_unknown_function",
        &lab("skeleton s : lab {\n    joint root = avg(LASI, RASI) {\n        joint a = lerpp(LASI, RASI, 0.5)\n        joint b = mean(LASI, RASI)\n    }\n}\n"),
        &["E0214"],
    );
}

// ---- inheritance edits ----------------------------------------------------

#[test]
fn e0219_remove_remap_and_under_naming_no_joint() {
    let checked = case(
        "E0219_unknown_edit_target",
        &derived("skeleton mine extends base {\n    remove left_kne\n    remap nek = C7\n    joint hip = LASI under rooot\n}\n"),
        &["E0219"],
    );
    assert_eq!(checked.count("E0219"), 3);
    let checked = case(
        "E0219_edit_of_a_removed_joint",
        &derived("skeleton mine extends base {\n    remove spine\n    remap neck = C7\n}\n"),
        &["E0219"],
    );
    assert!(checked.rendered().contains("removed here"));
}

#[test]
fn e0220_a_removed_joint_still_used() {
    case(
        "E0220_removed_joint_used",
        &derived("skeleton mine extends base {\n    remove neck\n}\n"),
        &["E0220"],
    );
}

#[test]
fn e0224_edits_in_a_skeleton_without_base() {
    case(
        "E0224_edit_without_base",
        &lab("skeleton s : lab {\n    remove knee\n    joint root = avg(LASI, RASI)\n    remap root = LASI\n}\n"),
        &["E0224"],
    );
}

#[test]
fn e0229_under_inside_a_block() {
    case(
        "E0229_under_in_block",
        &derived("skeleton mine extends base {\n    joint hip = LASI under root {\n        joint thigh = lerp(hip, LKNE, 0.3) under hip\n    }\n}\n"),
        &["E0229"],
    );
}

#[test]
fn e0230_a_joint_remapped_twice_is_an_error_not_last_wins() {
    let checked = case(
        "E0230_duplicate_remap",
        &derived(
            "skeleton mine extends base {\n    remap neck = avg(C7, T10)\n    remap neck = C7\n}\n",
        ),
        &["E0230"],
    );
    let d = &checked.diagnostics[0];
    assert_eq!(d.labels.len(), 2, "both `remap`s are labelled");
    assert!(checked.program.skeletons.iter().all(|s| s.name != "mine"));
}

#[test]
fn remove_remap_and_under_apply_in_tree_order() {
    let checked = check(&derived(
        "skeleton mine extends base {\n    remove left_knee\n    remap neck = avg(C7, T10)\n    joint hip = lerp(root, RKNE, 0.2) under root\n    allow unpaired_joint\n}\n",
    ));
    assert!(checked.diagnostics.is_empty(), "{}", checked.rendered());
    let mine = checked
        .program
        .skeletons
        .iter()
        .find(|s| s.name == "mine")
        .expect("`mine` resolves");
    let printed: Vec<String> = mine
        .joints
        .iter()
        .map(|j| format!("{} = {}", j.name, resolve::print::rule(mine, &j.rule)))
        .collect();
    assert_eq!(
        printed,
        [
            "root = avg(LASI, RASI)",
            "spine = collinear(root, neck, at = T10)",
            "neck = avg(C7, T10)",
            "right_knee = RKNE",
            "hip = lerp(root, RKNE, 0.2)",
        ]
    );
    let order: Vec<&str> = mine
        .eval_order
        .iter()
        .map(|&id| mine.joint(id).name.as_str())
        .collect();
    assert_eq!(order, ["root", "neck", "spine", "right_knee", "hip"]);
}

// ---- allow and lints ------------------------------------------------------

#[test]
fn e0225_unknown_lint() {
    case(
        "E0225_unknown_lint",
        &lab("skeleton s : lab {\n    allow unpaired_joints\n    allow no_such_lint\n    joint root = avg(LASI, RASI, LKNE, RKNE, T10, C7)\n}\n"),
        &["E0225"],
    );
}

#[test]
fn w0001_unused_markers_of_a_set_in_the_same_file() {
    case(
        "W0001_unused_marker",
        &format!("{LAB}\nskeleton s : lab {{\n    joint root = avg(LASI, RASI)\n}}\n"),
        &["W0001"],
    );
}

#[test]
fn w0001_not_for_an_imported_set() {
    let checked = check_files(&[
        (
            "main.skel",
            "use \"sets.skel\"\n\nskeleton s : lab { joint root = avg(LASI, RASI) }\n",
        ),
        ("sets.skel", "markerset lab { LASI RASI LKNE RKNE }\n"),
    ]);
    assert!(checked.diagnostics.is_empty(), "{}", checked.rendered());
}

#[test]
fn w0002_each_naming_pattern() {
    let checked = case(
        "W0002_unpaired_joint",
        "skeleton s {\n    joint root = M0 {\n        joint left_knee = M1\n        joint r_hip = M2\n        joint LeftArm = M3\n        joint RShoulder = M4\n        joint LEFT_FOOT = M5\n        joint L_toe = M6\n        joint left_elbow = M7\n        joint right_elbow = M8\n    }\n}\n",
        &["W0002"],
    );
    let partners: Vec<&str> = checked
        .diagnostics
        .iter()
        .filter_map(|d| d.message.rsplit('`').nth(1))
        .collect();
    assert_eq!(
        partners,
        [
            "right_knee",
            "l_hip",
            "RightArm",
            "LShoulder",
            "RIGHT_FOOT",
            "R_toe"
        ]
    );
}

#[test]
fn w0003_lerp_fraction_outside_zero_to_one() {
    case(
        "W0003_lerp_fraction",
        &lab("skeleton s : lab {\n    joint root = avg(LASI, RASI, LKNE, RKNE, T10) {\n        joint a = lerp(root, C7, 1.5)\n        joint b = lerp(root, C7, -0.1)\n        joint c = lerp(root, C7, 1)\n    }\n}\n"),
        &["W0003"],
    );
}

#[test]
fn allow_silences_a_lint_for_the_skeleton_and_what_extends_it() {
    // The set is in the same file, so without `allow` W0001 would fire.
    let text = format!("{LAB}\nskeleton s : lab {{\n    allow unused_marker\n    allow lerp_fraction\n    joint root = avg(LASI, RASI) {{\n        joint a = lerp(root, C7, 1.5)\n    }}\n}}\n\nskeleton t extends s {{\n    joint left_arm = C7 under root\n}}\n");
    let checked = check(&text);
    // `t` inherits both `allow`s; only its unpaired joint is reported.
    assert_eq!(
        checked.codes(),
        BTreeSet::from(["W0002"]),
        "{}",
        checked.rendered()
    );
    let s = &checked.program.skeletons[0];
    assert_eq!(s.allowed_lints, ["unused_marker", "lerp_fraction"]);
}

#[test]
fn warnings_alone_still_build_the_ir() {
    let checked = check(&format!(
        "{LAB}\nskeleton s : lab {{ joint root = avg(LASI, RASI) }}\n"
    ));
    assert_eq!(checked.codes(), BTreeSet::from(["W0001"]));
    assert_eq!(checked.program.skeletons.len(), 1);
}

// ---- orient -------------------------------------------------------------

/// The orient of joint `name` in the first skeleton named `skeleton`.
fn orient_of<'p>(program: &'p ir::Program, skeleton: &str, name: &str) -> &'p ir::Orient {
    let s = program
        .skeletons
        .iter()
        .find(|s| s.name == skeleton)
        .expect("skeleton resolved");
    &s.joints
        .iter()
        .find(|j| j.name == name)
        .expect("joint")
        .orient
}

#[test]
fn e0413_an_orient_aiming_at_or_turning_toward_its_own_joint() {
    let checked = case(
        "E0413_orient_at_itself",
        &lab("skeleton s : lab {\n    joint root = avg(LASI, RASI) {\n        orient aim = root\n        joint knee = LKNE {\n            orient aim = RKNE, up = knee\n        }\n    }\n}\n"),
        &["E0413"],
    );
    assert_eq!(checked.count("E0413"), 2);
    assert!(checked.rendered().contains("turns toward itself"));
}

#[test]
fn orient_points_are_checked_like_rules() {
    // An unknown name with did-you-mean, a type mismatch, a removed joint.
    let checked = case(
        "orient_points_checked_like_rules",
        &derived("skeleton mine extends base {\n    remove left_knee\n    remove right_knee\n    orient root aim = avg(LASI, RAS), up = 20mm\n    orient spine up = right_knee\n}\n"),
        &["E0206", "E0210", "E0220"],
    );
    assert!(
        checked.rendered().contains("`RASI`"),
        "{}",
        checked.rendered()
    );
}

#[test]
fn a_marker_named_only_in_an_orient_counts_as_used() {
    let text = "markerset own { LASI RASI LKNE LTIB }\n\nskeleton s : own {\n    joint root = avg(LASI, RASI) {\n        joint knee = LKNE {\n            orient aim = LTIB\n        }\n    }\n}\n";
    let checked = check_files(&[("test.skel", text)]);
    assert!(checked.codes().is_empty(), "{}", checked.rendered());
    let without = text.replace("            orient aim = LTIB\n", "");
    let checked = check_files(&[("test.skel", &without)]);
    assert!(checked.codes().contains("W0001"), "{}", checked.rendered());
}

#[test]
fn orient_is_carried_through_extends_remap_and_remove() {
    let text = derived("skeleton oriented extends base {\n    orient spine aim = C7, up = LKNE\n}\n\nskeleton remapped extends oriented {\n    remap spine = avg(LASI, C7)\n    remove left_knee\n    remove right_knee\n}\n\nskeleton again extends remapped {\n    orient spine up = RKNE\n}\n");
    let checked = check_files(&with_lab(&text));
    assert!(checked.codes().is_empty(), "{}", checked.rendered());
    let program = &checked.program;
    assert_eq!(orient_of(program, "base", "spine"), &ir::Orient::default());
    let given = orient_of(program, "oriented", "spine").clone();
    assert!(matches!(&given.aim, Some(ir::Point::Marker { name, .. }) if name == "C7"));
    assert!(matches!(&given.up, Some(ir::Point::Marker { name, .. }) if name == "LKNE"));
    // `remap` keeps the base's orient; `remove` of another joint too.
    assert_eq!(orient_of(program, "remapped", "spine"), &given);
    // A new `orient` replaces the inherited one whole: no aim now.
    let again = orient_of(program, "again", "spine");
    assert!(again.aim.is_none());
    assert!(matches!(&again.up, Some(ir::Point::Marker { name, .. }) if name == "RKNE"));
}
