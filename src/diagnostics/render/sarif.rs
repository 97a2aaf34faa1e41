//! `--format sarif`: SARIF 2.1.0 (the OASIS Static Analysis Results
//! Interchange Format), which GitHub code scanning and other tools import.
//!
//! One run; `tool.driver.rules` holds every code the run reports, in
//! registry order, with the registry's summary and explanation; each result
//! points at its rule by id and index. The primary label is the result's
//! location, secondary labels are its related locations. Columns count
//! Unicode code points (`columnKind`), like every other format of skelc.

use std::borrow::Cow;

use serde::Serialize;

use super::{CaptureRow, Group, RepositoryLabel};
use crate::diagnostics::{codes, Code, Diagnostic, Label, Severity};
use crate::source::SourceMap;

/// The JSON schema of SARIF 2.1.0, as OASIS publishes it.
pub const SCHEMA: &str =
    "https://docs.oasis-open.org/sarif/sarif/v2.1.0/errata01/os/schemas/sarif-schema-2.1.0.json";

/// Where people learn about skelc (`tool.driver.informationUri`, which
/// the SARIF Multitool warns about when absent): the `homepage` of
/// Cargo.toml, the one place the project's address is written.
pub const INFORMATION_URI: &str = env!("CARGO_PKG_HOMEPAGE");

// The SARIF objects skelc writes, with the property names of the standard
// (section numbers of SARIF 2.1.0 in the comments).

/// §3.13 sarifLog.
#[derive(Serialize)]
struct Log<'a> {
    #[serde(rename = "$schema")]
    schema: &'static str,
    version: &'static str,
    runs: [Run<'a>; 1],
}

/// §3.14 run.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Run<'a> {
    tool: Tool,
    column_kind: &'static str,
    results: Vec<SarifResult<'a>>,
    /// §3.8 property bag: in a run over several captures, `captures`.
    #[serde(skip_serializing_if = "Option::is_none")]
    properties: Option<RunProperties<'a>>,
}

/// The run's properties of a run over several captures.
#[derive(Serialize)]
struct RunProperties<'a> {
    captures: &'a [CaptureRow],
}

/// The result's properties of a run over several captures.
#[derive(Serialize)]
struct ResultProperties<'a> {
    capture: &'a str,
}

/// §3.18 tool.
#[derive(Serialize)]
struct Tool {
    driver: Driver,
}

/// §3.19 toolComponent.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Driver {
    name: &'static str,
    information_uri: &'static str,
    version: &'static str,
    rules: Vec<Rule>,
}

/// §3.49 reportingDescriptor.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Rule {
    id: &'static str,
    name: &'static str,
    short_description: Text<&'static str>,
    full_description: Text<&'static str>,
    default_configuration: Configuration,
    help: Text<&'static str>,
}

/// §3.50 reportingConfiguration.
#[derive(Serialize)]
struct Configuration {
    level: &'static str,
}

/// §3.11 message (and multiformatMessageString): plain text only.
#[derive(Serialize)]
struct Text<T> {
    text: T,
}

/// §3.27 result.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct SarifResult<'a> {
    rule_id: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    rule_index: Option<usize>,
    level: &'static str,
    message: Text<String>,
    locations: Vec<SarifLocation<'a>>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    related_locations: Vec<SarifLocation<'a>>,
    /// §3.8 property bag: the capture the result was found against.
    #[serde(skip_serializing_if = "Option::is_none")]
    properties: Option<ResultProperties<'a>>,
}

/// §3.28 location.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct SarifLocation<'a> {
    #[serde(skip_serializing_if = "Option::is_none")]
    id: Option<usize>,
    physical_location: PhysicalLocation,
    #[serde(skip_serializing_if = "Option::is_none")]
    message: Option<Text<Cow<'a, str>>>,
}

/// §3.29 physicalLocation.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct PhysicalLocation {
    artifact_location: ArtifactLocation,
    region: Region,
}

/// §3.4 artifactLocation.
#[derive(Serialize)]
struct ArtifactLocation {
    uri: String,
}

/// §3.30 region: 1-based; `endColumn` is one past the last character.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Region {
    start_line: usize,
    start_column: usize,
    end_line: usize,
    end_column: usize,
}

/// Renders every diagnostic as one SARIF 2.1.0 log, followed by a newline.
pub fn sarif(diagnostics: &[Diagnostic], sources: &SourceMap) -> String {
    let group = Group {
        capture: None,
        diagnostics,
        sources,
    };
    sarif_groups(&[group], None)
}

/// [`sarif`] over the groups of a run over several captures: still one
/// run, each result naming its capture in its properties, and the run the
/// per-capture summary in its own.
pub fn sarif_groups(groups: &[Group<'_>], captures: Option<&[CaptureRow]>) -> String {
    let rules: Vec<&'static Code> = codes::ALL
        .iter()
        .copied()
        .filter(|code| {
            groups
                .iter()
                .flat_map(|g| g.diagnostics)
                .any(|d| d.code.id == code.id)
        })
        .collect();
    let results = groups
        .iter()
        .flat_map(|group| {
            group.diagnostics.iter().map(|d| SarifResult {
                properties: group.capture.map(|capture| ResultProperties { capture }),
                ..result(d, &rules, group.sources)
            })
        })
        .collect();
    let log = Log {
        schema: SCHEMA,
        version: "2.1.0",
        runs: [Run {
            tool: Tool {
                driver: Driver {
                    name: "skelc",
                    information_uri: INFORMATION_URI,
                    version: env!("CARGO_PKG_VERSION"),
                    rules: rules.iter().map(|code| rule(code)).collect(),
                },
            },
            column_kind: "unicodeCodePoints",
            results,
            properties: captures.map(|captures| RunProperties { captures }),
        }],
    };
    // Serializing plain structs of strings and numbers cannot fail.
    let mut out = serde_json::to_string_pretty(&log).unwrap_or_default();
    out.push('\n');
    out
}

fn level(severity: Severity) -> &'static str {
    match severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    }
}

fn rule(code: &'static Code) -> Rule {
    // The first paragraph of the explanation says what the code means; the
    // whole explanation (example and fix included) is the rule's help.
    let first_paragraph = code
        .explanation
        .split("\n\n")
        .next()
        .unwrap_or(code.explanation);
    Rule {
        id: code.id,
        name: code.name,
        short_description: Text { text: code.summary },
        full_description: Text {
            text: first_paragraph,
        },
        default_configuration: Configuration {
            level: level(code.severity),
        },
        help: Text {
            text: code.explanation,
        },
    }
}

fn result<'a>(diagnostic: &'a Diagnostic, rules: &[&Code], sources: &SourceMap) -> SarifResult<'a> {
    // Labels in std files point at the `use` of them, their real place
    // said in the message (`RepositoryLabel`).
    let placed: Vec<(&'a Label, RepositoryLabel)> = diagnostic
        .labels
        .iter()
        .filter_map(|label| Some((label, RepositoryLabel::of(label, sources)?)))
        .collect();
    let mut text = diagnostic.message.clone();
    let std_notes = placed.iter().filter_map(|(label, at)| at.std_note(label));
    for note in std_notes.chain(diagnostic.notes.iter().cloned()) {
        text.push_str("\nnote: ");
        text.push_str(&note);
    }
    if let Some(help) = &diagnostic.help {
        text.push_str("\nhelp: ");
        text.push_str(help);
    }
    let place = |(label, at): &(&'a Label, RepositoryLabel)| location(label, at);
    SarifResult {
        rule_id: diagnostic.code.id,
        rule_index: rules.iter().position(|code| code.id == diagnostic.code.id),
        level: level(diagnostic.severity),
        message: Text { text },
        locations: placed
            .iter()
            .filter(|(l, _)| l.primary)
            .take(1)
            .filter_map(place)
            .collect(),
        related_locations: placed
            .iter()
            .filter(|(l, _)| !l.primary)
            .filter_map(place)
            .enumerate()
            .map(|(id, related)| SarifLocation {
                id: Some(id),
                ..related
            })
            .collect(),
        properties: None,
    }
}

/// The SARIF location of a label, at its repository place (`None`: at no
/// file); a label moved from a std file says its real place first.
fn location<'a>(label: &'a Label, at: &RepositoryLabel) -> Option<SarifLocation<'a>> {
    let location = at.location?;
    let message = match at.std_note(label) {
        Some(note) => Some(Cow::Owned(note)),
        None => (!label.message.is_empty()).then_some(Cow::Borrowed(label.message.as_str())),
    };
    Some(SarifLocation {
        id: None,
        physical_location: PhysicalLocation {
            artifact_location: ArtifactLocation {
                uri: file_uri(location.file),
            },
            region: Region {
                start_line: location.start.line,
                start_column: location.start.column,
                end_line: location.end.line,
                end_column: location.end.column,
            },
        },
        message: message.map(|text| Text { text }),
    })
}

/// A file name as a URI reference: relative names stay relative (code
/// scanning resolves them against the repository), absolute paths become
/// `file:` URIs; anything outside the unreserved characters is
/// percent-encoded.
pub fn file_uri(name: &str) -> String {
    let path = name.replace('\\', "/");
    let bytes = path.as_bytes();
    let windows_drive =
        bytes.len() >= 3 && bytes[0].is_ascii_alphabetic() && bytes[1] == b':' && bytes[2] == b'/';
    if windows_drive {
        format!("file:///{}:{}", &path[..1], encode_path(&path[2..]))
    } else if path.starts_with('/') {
        format!("file://{}", encode_path(&path))
    } else {
        encode_path(&path)
    }
}

fn encode_path(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    for byte in path.bytes() {
        if byte.is_ascii_alphanumeric() || b"-._~/".contains(&byte) {
            out.push(byte as char);
        } else {
            out.push_str(&format!("%{byte:02X}"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::file_uri;

    #[test]
    fn file_names_become_uri_references() {
        assert_eq!(file_uri("rigs/human.skel"), "rigs/human.skel");
        assert_eq!(file_uri("my rig:v2.skel"), "my%20rig%3Av2.skel");
        assert_eq!(file_uri("/home/a/h.skel"), "file:///home/a/h.skel");
        assert_eq!(file_uri("C:\\rigs\\h.skel"), "file:///C:/rigs/h.skel");
        assert_eq!(file_uri("é.skel"), "%C3%A9.skel");
    }
}
