//! The VS Code extension in `editors/vscode/`: its manifest and language
//! configuration parse and name files that exist, its TextMate grammar
//! knows every keyword and rule function of the language, and the grammar
//! gives the scopes its fixtures (`editors/vscode/tests/*.skel`) assert,
//! checked by `vscode-tmgrammar-test` (from the npm registry).
//!
//! The tool is looked for at `$SKELC_TMGRAMMAR_TEST`, then where `.ci/run`
//! installs it (`~/.cache/skelc-ci/tmgrammar`, or under
//! `$SKELC_CI_CACHE`), then on `PATH`. Without it the run is skipped with a
//! note, unless `SKELC_REQUIRE_TMGRAMMAR=1` (set by `.ci/run`), which makes
//! a missing tool a failure.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn extension() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("editors/vscode")
}

fn json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A path of the manifest (`./syntaxes/...`) names a file of the extension.
fn assert_file(relative: &Value, what: &str) -> PathBuf {
    let relative = relative
        .as_str()
        .unwrap_or_else(|| panic!("{what} is a path"));
    let path = extension().join(relative);
    assert!(
        path.is_file(),
        "{what} `{relative}` is not a file of the extension"
    );
    path
}

fn fixtures() -> Vec<PathBuf> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(extension().join("tests"))
        .expect("editors/vscode/tests exists")
        .map(|e| e.expect("a readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "skel"))
        .collect();
    found.sort();
    assert!(!found.is_empty(), "no fixtures in editors/vscode/tests");
    found
}

#[test]
fn the_manifest_and_language_configuration_parse_and_name_existing_files() {
    let manifest = json(&extension().join("package.json"));
    assert_file(&manifest["main"], "`main`");
    let language = &manifest["contributes"]["languages"][0];
    assert_eq!(language["id"], "skel");
    assert!(language["extensions"]
        .as_array()
        .is_some_and(|e| e.iter().any(|x| x == ".skel")));
    let configuration = json(&assert_file(
        &language["configuration"],
        "the language configuration",
    ));
    let grammar_entry = &manifest["contributes"]["grammars"][0];
    assert_eq!(grammar_entry["language"], "skel");
    let grammar = json(&assert_file(&grammar_entry["path"], "the grammar"));
    assert_eq!(grammar["scopeName"], grammar_entry["scopeName"]);
    assert_eq!(grammar["scopeName"], "source.skel");
    let properties = &manifest["contributes"]["configuration"]["properties"];
    assert_eq!(properties["skelc.path"]["type"], "string");
    assert_eq!(properties["skelc.path"]["default"], "skelc");
    assert!(manifest["dependencies"]["vscode-languageclient"].is_string());
    assert!(manifest["activationEvents"]
        .as_array()
        .is_some_and(|events| events.iter().any(|e| e == "onLanguage:skel")));
    // Every command the manifest contributes is one the client registers.
    let client = std::fs::read_to_string(extension().join("extension.js")).expect("extension.js");
    for command in manifest["contributes"]["commands"]
        .as_array()
        .expect("commands")
    {
        let id = command["command"].as_str().expect("a command id");
        assert!(
            client.contains(&format!("\"{id}\"")),
            "extension.js does not register `{id}`"
        );
    }
    assert!(client.contains("\"lsp\""), "the client starts `skelc lsp`");
    assert!(client.contains("\"skelc\")") && client.contains(".get(\"path\")"));

    // The language's comments and brackets.
    assert_eq!(configuration["comments"]["lineComment"], "//");
    assert_eq!(
        configuration["comments"]["blockComment"],
        serde_json::json!(["/*", "*/"])
    );
    let brackets = configuration["brackets"].to_string();
    assert!(
        brackets.contains("[\"{\",\"}\"]") && brackets.contains("[\"(\",\")\"]"),
        "{brackets}"
    );
    for key in ["autoClosingPairs", "surroundingPairs", "indentationRules"] {
        assert!(
            !configuration[key].is_null(),
            "language-configuration.json has no `{key}`"
        );
    }
}

/// Every `#name` the grammar includes is a rule of its repository (the
/// regexes themselves are Oniguruma's, which `vscode-tmgrammar-test`
/// compiles when it runs the fixtures).
#[test]
fn the_grammar_includes_only_rules_it_defines() {
    let grammar = json(&extension().join("syntaxes/skel.tmLanguage.json"));
    let repository = grammar["repository"].as_object().expect("a repository");
    fn walk(value: &Value, found: &mut Vec<String>) {
        match value {
            Value::Object(map) => {
                for (key, inner) in map {
                    if key == "include" {
                        found.push(inner.as_str().expect("include is a string").to_string());
                    }
                    walk(inner, found);
                }
            }
            Value::Array(items) => items.iter().for_each(|i| walk(i, found)),
            _ => {}
        }
    }
    let mut includes = Vec::new();
    walk(&grammar, &mut includes);
    assert!(!includes.is_empty());
    for include in includes {
        let name = include
            .strip_prefix('#')
            .expect("includes are local (`#name`)");
        assert!(
            repository.contains_key(name),
            "`{include}` is not in the repository"
        );
    }
}

/// The words `grammar/skel.pest` defines as keyword tokens (`kw_use`, ...).
fn pest_keywords() -> Vec<String> {
    let pest =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("grammar/skel.pest"))
            .expect("the pest grammar");
    pest.lines()
        .filter_map(|line| {
            let rest = line.trim_start().strip_prefix("kw_")?;
            let (_, definition) = rest.split_once("@{")?;
            let word = definition.split('"').nth(1)?;
            Some(word.to_string())
        })
        .collect()
}

/// The scope each keyword has in the fixtures, so that a keyword added to
/// the language must be added to the grammar and its fixtures too.
const KEYWORD_SCOPES: &[(&str, &str)] = &[
    ("use", "keyword.control.import.skel"),
    ("skeleton", "storage.type.skeleton.skel"),
    ("markerset", "storage.type.markerset.skel"),
    ("joint", "storage.type.joint.skel"),
    ("extends", "keyword.other.extends.skel"),
    ("remove", "keyword.other.remove.skel"),
    ("remap", "keyword.other.remap.skel"),
    ("under", "keyword.other.under.skel"),
    ("up", "keyword.other.up.skel"),
    ("allow", "keyword.other.allow.skel"),
    ("else", "keyword.control.else.skel"),
    ("orient", "keyword.other.orient.skel"),
    ("aim", "keyword.other.aim.skel"),
    ("param", "storage.type.param.skel"),
    ("let", "storage.type.let.skel"),
];

/// Other constructs of `docs/language.md` and the scope the fixtures
/// assert for them.
const CONSTRUCT_SCOPES: &[&str] = &[
    "comment.line.double-slash.skel",
    "comment.block.skel",
    "comment.line.documentation.skel",
    "comment.line.documentation.inner.skel",
    "string.quoted.double.skel",
    "constant.character.escape.skel",
    "invalid.illegal.escape.skel",
    "constant.numeric.skel",
    "keyword.other.unit.skel",
    "invalid.illegal.unit.skel",
    "variable.other.property.component.skel",
    "constant.language.axis.skel",
    "constant.other.lint.skel",
    "entity.name.type.skeleton.skel",
    "entity.name.type.markerset.skel",
    "entity.other.inherited-class.skel",
    "entity.name.function.joint.skel",
    "variable.other.joint.skel",
    "variable.other.marker.skel",
    "variable.parameter.skel",
    "support.function.rule.skel",
    "variable.function.skel",
    "punctuation.section.block.begin.skel",
    "punctuation.section.parens.begin.skel",
    "punctuation.separator.comma.skel",
    "punctuation.separator.colon.skel",
    "keyword.operator.assignment.skel",
    "keyword.operator.arithmetic.skel",
    "support.type.skel",
    "variable.other.constant.param.skel",
    "variable.other.constant.let.skel",
];

#[test]
fn the_fixtures_cover_every_keyword_function_and_construct() {
    let keywords = pest_keywords();
    assert!(keywords.len() >= 13, "{keywords:?}");
    let mut listed: Vec<&str> = KEYWORD_SCOPES.iter().map(|(k, _)| *k).collect();
    listed.sort();
    let mut expected: Vec<&str> = keywords.iter().map(String::as_str).collect();
    expected.sort();
    assert_eq!(
        listed, expected,
        "KEYWORD_SCOPES must list the keywords of grammar/skel.pest"
    );

    let all: String = fixtures()
        .iter()
        .map(|p| std::fs::read_to_string(p).expect("a fixture"))
        .collect();
    for (word, scope) in KEYWORD_SCOPES {
        assert!(all.contains(word), "no fixture uses `{word}`");
        assert!(
            all.contains(&format!(" {scope}")),
            "no fixture asserts `{scope}` (`{word}`)"
        );
    }
    for scope in CONSTRUCT_SCOPES {
        assert!(
            all.contains(&format!(" {scope}")),
            "no fixture asserts `{scope}`"
        );
    }

    // The functions the resolver knows, from its own table.
    let rules =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/resolve/rules.rs"))
            .expect("the resolver's rules");
    let table = rules
        .split("pub const SIGNATURES")
        .nth(1)
        .and_then(|rest| rest.split("];").next())
        .expect("the table of functions");
    // Each entry is ("name", "signature"): every other string is a name.
    let functions: Vec<&str> = table.split('"').skip(1).step_by(4).collect();
    assert_eq!(functions.len(), 13, "{table}");
    let grammar = std::fs::read_to_string(extension().join("syntaxes/skel.tmLanguage.json"))
        .expect("the grammar");
    for function in functions {
        assert!(
            grammar.contains(function),
            "the grammar does not know `{function}`"
        );
        assert!(
            all.contains(&format!("{function}(")),
            "no fixture calls `{function}`"
        );
    }
    for unit in ["mm", "cm", "m"] {
        let length = all.as_bytes().windows(unit.len() + 2).any(|w| {
            w[0].is_ascii_digit()
                && &w[1..=unit.len()] == unit.as_bytes()
                && !w[unit.len() + 1].is_ascii_alphanumeric()
        });
        assert!(length, "no fixture has a length in `{unit}`");
    }
}

/// The fixtures are real `.skel`: every line parses (their assertions are
/// comments), except `invalid.skel`, which shows mistakes on purpose.
#[test]
fn the_fixtures_are_skel_that_parses() {
    for path in fixtures() {
        let text = std::fs::read_to_string(&path).expect("a fixture");
        assert!(
            text.starts_with("// SYNTAX TEST \"source.skel\""),
            "{}: a fixture starts with its SYNTAX TEST line",
            path.display()
        );
        let mut sources = skelc::source::SourceMap::new();
        let file = sources.add(path.display().to_string(), text.clone());
        let (_, diagnostics) = skelc::syntax::parse(file, &text);
        if path.file_name().is_some_and(|n| n == "invalid.skel") {
            assert!(
                diagnostics.len() >= 4,
                "{}: {diagnostics:?}",
                path.display()
            );
        } else {
            assert!(
                diagnostics.is_empty(),
                "{}: {diagnostics:?}",
                path.display()
            );
        }
    }
}

fn tmgrammar_test() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("SKELC_TMGRAMMAR_TEST") {
        return Some(PathBuf::from(path));
    }
    let cache = std::env::var_os("SKELC_CI_CACHE")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache/skelc-ci")));
    if let Some(cache) = cache {
        let installed = cache.join("tmgrammar/node_modules/.bin/vscode-tmgrammar-test");
        if installed.is_file() {
            return Some(installed);
        }
    }
    let on_path = Command::new("vscode-tmgrammar-test")
        .arg("--version")
        .output();
    on_path
        .is_ok_and(|o| o.status.success())
        .then(|| PathBuf::from("vscode-tmgrammar-test"))
}

/// Runs the tool on `cases` (a glob, or a path) in the extension's folder.
fn run_tool(tool: &Path, cases: &str) -> (bool, String) {
    let output = Command::new(tool)
        .args(["--compact", cases])
        .current_dir(extension())
        .output()
        .unwrap_or_else(|e| panic!("`{}` does not run: {e}", tool.display()));
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    (output.status.success(), text)
}

#[test]
fn the_grammar_gives_every_scope_its_fixtures_assert() {
    let Some(tool) = tmgrammar_test() else {
        assert!(
            std::env::var("SKELC_REQUIRE_TMGRAMMAR").as_deref() != Ok("1"),
            "SKELC_REQUIRE_TMGRAMMAR=1 but vscode-tmgrammar-test is not installed \
             (`.ci/run` installs it into ~/.cache/skelc-ci/tmgrammar)"
        );
        eprintln!("note: vscode-tmgrammar-test not found; the grammar's fixtures were not run");
        return;
    };
    let (passed, text) = run_tool(&tool, "tests/*.skel");
    assert!(passed, "vscode-tmgrammar-test failed:\n{text}");
    for fixture in fixtures() {
        let name = fixture
            .file_name()
            .expect("a name")
            .to_string_lossy()
            .into_owned();
        assert!(
            text.contains(&name),
            "the tool did not run `{name}`:\n{text}"
        );
    }

    // The tool does fail on a scope the grammar does not give.
    let dir = tempfile::tempdir().expect("a temporary folder");
    let wrong = dir.path().join("wrong.skel");
    std::fs::write(
        &wrong,
        "// SYNTAX TEST \"source.skel\" \"a wrong assertion\"\nskeleton s {\n// <-------- keyword.control.import.skel\n}\n",
    )
    .expect("write");
    let (passed, text) = run_tool(&tool, &wrong.display().to_string());
    assert!(
        !passed && text.contains("keyword.control.import.skel"),
        "{text}"
    );
}

/// The client's logic (`extension.js`) with stand-ins for VS Code and
/// `vscode-languageclient`: it starts `skelc lsp` with the binary of
/// `skelc.path` and restarts it when that changes
/// (`editors/vscode/tests/client.test.js`). Needs Node, which the grammar
/// tool needs too: required under the same `SKELC_REQUIRE_TMGRAMMAR=1`.
#[test]
fn the_client_starts_skelc_lsp_with_the_configured_binary() {
    let output = match Command::new("node")
        .arg("tests/client.test.js")
        .current_dir(extension())
        .output()
    {
        Ok(output) => output,
        Err(e) => {
            assert!(
                std::env::var("SKELC_REQUIRE_TMGRAMMAR").as_deref() != Ok("1"),
                "SKELC_REQUIRE_TMGRAMMAR=1 but `node` does not run: {e}"
            );
            eprintln!("note: node not found; the client test was not run");
            return;
        }
    };
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success() && stdout.contains("client.test.js: ok"),
        "{stdout}{}",
        String::from_utf8_lossy(&output.stderr)
    );
}
