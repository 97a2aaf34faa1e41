//! The same diagnostics rendered in all five formats, each snapshotted with
//! the fixture inputs, plus structural checks of the machine formats: the
//! JSON schema of `docs/diagnostics.md`, the required parts of SARIF 2.1.0,
//! and escaping of hostile text.
//!
//! The diagnostics are built here over fixture texts rather than produced
//! by the stages, so that the renderers are tested on their own.

use std::path::Path;

use serde_json::Value;
use skelc::diagnostics::render::{render, Format};
use skelc::diagnostics::{codes, Diagnostic};
use skelc::source::{FileId, SourceMap, Span};

const RIG: &str = r#"markerset lab { LASI RASI LKNE LANK RTOE }

skeleton legs : lab {
    joint root = avg(LASI, RASI) {
        joint left_knee = LKNEE {
            joint left_ankle = LANK
        }
    }
}
"#;

/// Lines 4 and 5 of a capture, stored as a snippet the way the capture
/// reader keeps the header of a large file.
const CAPTURE_HEADER: &str =
    "Frame#\tTime\tLASI\t\t\tRASI\t\t\tLKNE\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3\n";

const ALL_FORMATS: [Format; 5] = [
    Format::Human,
    Format::Short,
    Format::Json,
    Format::Github,
    Format::Sarif,
];

/// The span of the `nth` (0-based) occurrence of `needle` in `text`.
fn find(file: FileId, text: &str, needle: &str, nth: usize) -> Span {
    let start = text
        .match_indices(needle)
        .nth(nth)
        .unwrap_or_else(|| panic!("`{needle}` occurs {} times", nth + 1))
        .0;
    Span::new(file, start..start + needle.len())
}

/// An error with a secondary label, a note and a help; a warning; and an
/// error whose labels lie in two files (one a snippet of a capture).
fn fixtures() -> (SourceMap, Vec<Diagnostic>) {
    let mut sources = SourceMap::new();
    let rig = sources.add("rigs/legs.skel", RIG);
    let capture = sources.add_snippet("walk.trc", CAPTURE_HEADER, 3);
    let diagnostics = vec![
        Diagnostic::new(
            &codes::UNKNOWN_NAME,
            "`LKNEE` is neither a joint of `legs` nor a marker of `lab`",
        )
        .with_primary(find(rig, RIG, "LKNEE", 0), "not a joint or marker")
        .with_secondary(find(rig, RIG, "lab", 0), "the marker set of `legs`")
        .with_note("rules may name the skeleton's joints and the markers of its set")
        .with_help("did you mean `LKNE`?"),
        Diagnostic::new(
            &codes::UNUSED_MARKER,
            "marker `RTOE` is used by no joint of `legs`",
        )
        .with_primary(find(rig, RIG, "RTOE", 0), "used by no rule"),
        Diagnostic::new(
            &codes::MARKER_NOT_IN_CAPTURE,
            "marker `LANK` is not in the capture `walk.trc`",
        )
        .with_primary(find(rig, RIG, "LANK", 1), "needed here")
        .with_secondary(
            find(capture, CAPTURE_HEADER, "LASI\t\t\tRASI\t\t\tLKNE", 0),
            "the capture's markers",
        )
        .with_help("check the marker name, or use another capture"),
    ];
    (sources, diagnostics)
}

fn render_all(format: Format) -> String {
    let (sources, diagnostics) = fixtures();
    render(format, &diagnostics, &sources, false)
}

#[test]
fn every_format_renders_the_same_fixtures() {
    for format in ALL_FORMATS {
        let name = format!("{format:?}").to_lowercase();
        let shown = format!(
            "--- rigs/legs.skel\n{RIG}--- walk.trc (lines 4-5)\n{CAPTURE_HEADER}---\n{}",
            render_all(format)
        );
        insta::assert_snapshot!(name, shown);
    }
}

fn keys(value: &Value) -> Vec<&str> {
    let mut keys: Vec<&str> = value
        .as_object()
        .unwrap_or_else(|| panic!("not an object: {value}"))
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    keys
}

#[test]
fn json_has_exactly_the_documented_shape() {
    let json: Value = serde_json::from_str(&render_all(Format::Json)).expect("valid JSON");
    assert_eq!(keys(&json), ["diagnostics", "errors", "warnings"]);
    assert_eq!(json["errors"], 2);
    assert_eq!(json["warnings"], 1);
    let diagnostics = json["diagnostics"].as_array().expect("an array");
    assert_eq!(diagnostics.len(), 3);
    for d in diagnostics {
        assert_eq!(
            keys(d),
            ["code", "help", "labels", "message", "notes", "severity"]
        );
        assert!(matches!(d["severity"].as_str(), Some("error" | "warning")));
        assert!(d["help"].is_null() || d["help"].is_string());
        assert!(d["notes"]
            .as_array()
            .expect("notes array")
            .iter()
            .all(Value::is_string));
        for label in d["labels"].as_array().expect("labels array") {
            assert_eq!(keys(label), ["end", "file", "message", "primary", "start"]);
            for position in [&label["start"], &label["end"]] {
                assert_eq!(keys(position), ["column", "line"]);
                assert!(position["line"].as_u64().expect("a number") >= 1);
                assert!(position["column"].as_u64().expect("a number") >= 1);
            }
            assert!(label["primary"].is_boolean());
        }
    }
    // The warning has no help: `help` is present and null.
    assert!(diagnostics[1]["help"].is_null());
    // Lines of a snippet are those of the original file: the marker row is
    // line 4 of the capture.
    assert_eq!(diagnostics[2]["labels"][1]["file"], "walk.trc");
    assert_eq!(diagnostics[2]["labels"][1]["start"]["line"], 4);
    assert_eq!(diagnostics[2]["labels"][1]["start"]["column"], 13);
}

/// Checks what SARIF 2.1.0 requires of the parts skelc writes, and what
/// GitHub code scanning needs to show a result.
fn check_sarif_structure(log: &Value) {
    assert_eq!(log["version"], "2.1.0");
    assert!(log["$schema"]
        .as_str()
        .is_some_and(|s| s.contains("sarif-schema-2.1.0")));
    let runs = log["runs"].as_array().expect("runs is an array");
    assert_eq!(runs.len(), 1);
    let run = &runs[0];
    let driver = &run["tool"]["driver"];
    assert_eq!(driver["name"], "skelc");
    assert_eq!(driver["version"], env!("CARGO_PKG_VERSION"));
    // Optional in SARIF 2.1.0, but the SARIF Multitool warns without it
    // (SARIF2005); it must be an absolute URI.
    let information = driver["informationUri"].as_str().expect("informationUri");
    assert_eq!(information, skelc::diagnostics::render::INFORMATION_URI);
    assert!(information.starts_with("https://"));
    let rules = driver["rules"].as_array().expect("rules is an array");
    for rule in rules {
        let id = rule["id"].as_str().expect("rule id is a string");
        let code = codes::lookup(id).expect("rule ids are registered codes");
        assert_eq!(rule["name"], code.name);
        assert!(rule["shortDescription"]["text"].is_string());
        assert!(rule["fullDescription"]["text"].is_string());
        assert!(rule["help"]["text"].is_string());
        assert!(matches!(
            rule["defaultConfiguration"]["level"].as_str(),
            Some("error" | "warning" | "note" | "none")
        ));
    }
    for result in run["results"].as_array().expect("results is an array") {
        let rule_id = result["ruleId"].as_str().expect("ruleId is a string");
        let index = result["ruleIndex"].as_u64().expect("ruleIndex is a number") as usize;
        assert_eq!(rules[index]["id"], rule_id, "ruleIndex points at the rule");
        assert!(matches!(
            result["level"].as_str(),
            Some("error" | "warning" | "note" | "none")
        ));
        assert!(result["message"]["text"].is_string());
        let locations = result["locations"].as_array().expect("locations array");
        assert_eq!(locations.len(), 1);
        let related = result["relatedLocations"]
            .as_array()
            .map_or(&[][..], Vec::as_slice);
        for location in locations.iter().chain(related) {
            let physical = &location["physicalLocation"];
            assert!(physical["artifactLocation"]["uri"].is_string());
            let region = &physical["region"];
            let start_line = region["startLine"].as_u64().expect("startLine");
            let start_column = region["startColumn"].as_u64().expect("startColumn");
            let end_line = region["endLine"].as_u64().expect("endLine");
            let end_column = region["endColumn"].as_u64().expect("endColumn");
            assert!(start_line >= 1 && start_column >= 1);
            assert!((end_line, end_column) >= (start_line, start_column));
        }
        for (i, location) in related.iter().enumerate() {
            assert_eq!(location["id"], i, "related locations have distinct ids");
        }
    }
}

#[test]
fn sarif_has_the_required_structure() {
    let log: Value = serde_json::from_str(&render_all(Format::Sarif)).expect("valid JSON");
    check_sarif_structure(&log);
    let results = log["runs"][0]["results"].as_array().expect("results");
    assert_eq!(results.len(), 3);
    let rule_ids: Vec<&str> = log["runs"][0]["tool"]["driver"]["rules"]
        .as_array()
        .expect("rules")
        .iter()
        .map(|r| r["id"].as_str().expect("id"))
        .collect();
    assert_eq!(rule_ids, ["E0206", "E0401", "W0001"]);
    assert_eq!(
        results[2]["relatedLocations"][0]["physicalLocation"]["region"]["startLine"],
        4
    );
}

#[test]
fn sarif_of_a_clean_run_has_no_results_and_no_rules() {
    let log: Value =
        serde_json::from_str(&render(Format::Sarif, &[], &SourceMap::new(), false)).expect("JSON");
    check_sarif_structure(&log);
    assert_eq!(log["runs"][0]["results"], serde_json::json!([]));
    assert_eq!(
        log["runs"][0]["tool"]["driver"]["rules"],
        serde_json::json!([])
    );
}

#[test]
fn clean_runs_print_nothing_for_people() {
    let sources = SourceMap::new();
    for format in [Format::Human, Format::Short, Format::Github] {
        assert_eq!(render(format, &[], &sources, false), "", "{format:?}");
    }
}

/// A message, file name and label full of characters each format must
/// escape.
fn hostile() -> (SourceMap, Diagnostic) {
    let mut sources = SourceMap::new();
    let text = "joint \"a\" = b\n";
    let file = sources.add("dir,x/we:ird%.skel", text);
    let message = "name `a\"b` has 100% of \"quotes\"\nand ::error title=fake::line breaks\r";
    let diagnostic = Diagnostic::new(&codes::UNKNOWN_NAME, message)
        .with_primary(find(file, text, "\"a\"", 0), "label with \"quotes\" and \\")
        .with_note("note with , and : and %0A");
    (sources, diagnostic)
}

#[test]
fn json_and_sarif_keep_hostile_text_intact() {
    let (sources, diagnostic) = hostile();
    let diagnostics = [diagnostic.clone()];
    let json: Value =
        serde_json::from_str(&render(Format::Json, &diagnostics, &sources, false)).expect("JSON");
    assert_eq!(
        json["diagnostics"][0]["message"],
        diagnostic.message.as_str()
    );
    assert_eq!(
        json["diagnostics"][0]["labels"][0]["file"],
        "dir,x/we:ird%.skel"
    );
    assert_eq!(
        json["diagnostics"][0]["labels"][0]["message"],
        diagnostic.labels[0].message.as_str()
    );
    assert_eq!(
        json["diagnostics"][0]["notes"][0],
        "note with , and : and %0A"
    );

    let sarif: Value =
        serde_json::from_str(&render(Format::Sarif, &diagnostics, &sources, false)).expect("JSON");
    check_sarif_structure(&sarif);
    let result = &sarif["runs"][0]["results"][0];
    let text = result["message"]["text"].as_str().expect("text");
    assert!(text.starts_with(&diagnostic.message), "{text}");
    assert_eq!(
        result["locations"][0]["physicalLocation"]["artifactLocation"]["uri"],
        "dir%2Cx/we%3Aird%25.skel"
    );
}

#[test]
fn github_annotations_escape_hostile_text() {
    let (sources, diagnostic) = hostile();
    let out = render(Format::Github, &[diagnostic], &sources, false);
    assert_eq!(out.lines().count(), 1, "one annotation, one line: {out}");
    assert_eq!(
        out,
        "::error title=skelc (E0206),file=dir%2Cx/we%3Aird%25.skel,line=1,col=7,endLine=1,endColumn=10\
         ::name `a\"b` has 100%25 of \"quotes\"%0Aand ::error title=fake::line breaks%0D\
         %0Anote: note with , and : and %250A\n"
    );
}

#[test]
fn short_output_keeps_each_diagnostic_on_one_line() {
    let (sources, diagnostic) = hostile();
    let out = render(Format::Short, &[diagnostic], &sources, false);
    assert_eq!(out.lines().count(), 1, "{out}");
    assert!(
        out.starts_with("dir,x/we:ird%.skel:1:7: error[E0206]: name `a\"b`"),
        "{out}"
    );
}

/// A TRC header line is often 700 to 1,500 columns long; no format prints
/// one whole. `human` shows windows of about 120 columns around the labels
/// (`diagnostics::render::window`); the others print positions, never the
/// line, and every format shortens long quotes of the input in messages
/// (`diagnostics::render::quote`). The captures are the long-header
/// diagnostics cases.
#[test]
fn no_format_prints_a_whole_long_header_line() {
    let cases = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/diagnostics");
    for case in [
        "E0305-long-header-start",
        "E0305-long-header-middle",
        "E0305-long-header-end",
        "E0305-long-header-far-apart",
        "E0305-long-header-non-ascii",
        "W0301-long-marker-row",
        "E0304-long-units-token",
    ] {
        let bytes = std::fs::read(cases.join(case).join("take.trc")).expect("the case's capture");
        let mut sources = SourceMap::new();
        let diagnostics =
            match skelc::capture::TrcReader::open("take.trc", &bytes[..], &mut sources) {
                Ok((_, warnings)) => warnings,
                Err(errors) => errors,
            };
        assert!(!diagnostics.is_empty(), "{case}: no diagnostic");
        let text = String::from_utf8_lossy(&bytes);
        let long: Vec<&str> = text.lines().take(5).filter(|l| l.len() > 1_000).collect();
        assert!(!long.is_empty(), "{case}: no long header line");
        // Any 160 characters of a long line in a row would be more than
        // the window (120 columns, a little more with the ellipses).
        let mut pieces: Vec<&str> = Vec::new();
        for line in &long {
            let starts: Vec<usize> = line.char_indices().map(|(i, _)| i).collect();
            pieces.extend(
                starts
                    .iter()
                    .zip(starts.iter().skip(160))
                    .map(|(&from, &to)| &line[from..to]),
            );
        }
        for format in ALL_FORMATS {
            let out = render(format, &diagnostics, &sources, false);
            let shown = pieces.iter().find(|piece| out.contains(*piece));
            assert!(shown.is_none(), "{case}, {format:?} prints {shown:?}");
            if format == Format::Human {
                for line in out.lines() {
                    let width = line.chars().count();
                    assert!(width <= 200, "{case}: a line of {width} characters");
                }
            }
        }
    }
}

/// A user's rig built on the std human, and a warning whose label lies in
/// `std/human` (a rule's marker) with a secondary label in
/// `std/markersets` (which `std/human` uses in turn).
fn std_fixtures(with_user_file: bool) -> (SourceMap, Vec<Diagnostic>, usize, usize) {
    let mut sources = SourceMap::new();
    if with_user_file {
        sources.add(
            "rigs/walker.skel",
            "use \"std/human\"\n\nskeleton walker extends human {}\n",
        );
    }
    let human_text = skelc::std_skeletons::get("human").expect("shipped");
    let sets_text = skelc::std_skeletons::get("markersets").expect("shipped");
    let human = sources.add("std/human", human_text);
    let sets = sources.add("std/markersets", sets_text);
    let marker = find(human, human_text, "LPSI", 0);
    let set = find(sets, sets_text, "plug_in_gait", 0);
    let line_of = |text: &str, span: Span| text[..span.start as usize].matches('\n').count() + 1;
    let diagnostics = vec![Diagnostic::new(
        &codes::MARKER_GAP,
        "marker `LPSI` has gaps in 3 of the 281 frames of `walk.trc`",
    )
    .with_primary(marker, "missing in 3 frames")
    .with_secondary(set, "the marker set")];
    (
        sources,
        diagnostics,
        line_of(human_text, marker),
        line_of(sets_text, set),
    )
}

/// GitHub and SARIF annotations are read against the user's repository,
/// which holds no `std/...` file: a label in one points at the `use` that
/// brings it in (directly or through another std file), and the message
/// names the std file and line; with no file of the user's, at no file.
#[test]
fn github_and_sarif_never_point_at_std_files() {
    let (sources, diagnostics, human_line, sets_line) = std_fixtures(true);
    let github = render(Format::Github, &diagnostics, &sources, false);
    assert!(!github.contains("file=std"), "{github}");
    assert!(
        github.contains("file=rigs/walker.skel,line=1,col=5,endLine=1,endColumn=16::"),
        "{github}"
    );
    let std_place = format!("in `std/human` (shipped inside skelc) at line {human_line}, column");
    assert!(github.contains(&std_place), "{github}");

    let log: Value = serde_json::from_str(&render(Format::Sarif, &diagnostics, &sources, false))
        .expect("valid JSON");
    check_sarif_structure(&log);
    let result = &log["runs"][0]["results"][0];
    let text = result["message"]["text"].as_str().expect("a message");
    assert!(text.contains(&std_place), "{text}");
    let primary = &result["locations"][0];
    assert_eq!(
        primary["physicalLocation"]["artifactLocation"]["uri"],
        "rigs/walker.skel"
    );
    assert_eq!(primary["physicalLocation"]["region"]["startColumn"], 5);
    assert_eq!(primary["physicalLocation"]["region"]["endColumn"], 16);
    let related = &result["relatedLocations"][0];
    assert_eq!(
        related["physicalLocation"]["artifactLocation"]["uri"],
        "rigs/walker.skel"
    );
    let related_text = related["message"]["text"].as_str().expect("a message");
    assert!(
        related_text.starts_with(&format!(
            "in `std/markersets` (shipped inside skelc) at line {sets_line}, column"
        )) && related_text.ends_with(": the marker set"),
        "{related_text}"
    );
    // JSON, for programs rather than repositories, keeps the real place.
    let json = render(Format::Json, &diagnostics, &sources, false);
    assert!(json.contains("\"file\": \"std/human\""), "{json}");

    let (sources, diagnostics, human_line, _) = std_fixtures(false);
    let github = render(Format::Github, &diagnostics, &sources, false);
    assert!(
        github.starts_with("::warning title=skelc (W0402)::marker `LPSI`"),
        "{github}"
    );
    assert!(
        github.contains(&format!(
            "in `std/human` (shipped inside skelc) at line {human_line}"
        )),
        "{github}"
    );
    let log: Value = serde_json::from_str(&render(Format::Sarif, &diagnostics, &sources, false))
        .expect("valid JSON");
    let result = &log["runs"][0]["results"][0];
    assert_eq!(result["locations"], serde_json::json!([]));
    assert!(result.get("relatedLocations").is_none(), "{result}");
}
