//! Completion: joint and marker names, rule functions with their
//! arguments, lint names after `allow`, units after a number.

use super::*;

pub(super) fn item(
    label: &str,
    kind: CompletionItemKind,
    detail: Option<String>,
) -> CompletionItem {
    CompletionItem {
        label: label.to_string(),
        kind: Some(kind),
        detail,
        ..CompletionItem::default()
    }
}

pub(super) fn completion(
    server: &mut Server<'_>,
    uri: &Uri,
    position: Position,
) -> Result<Option<CompletionResponse>, Failure> {
    let path = file_of(server, uri);
    let capture = server.capture_facts(path.as_deref());
    let Some(context) = context(server, uri) else {
        return Ok(None);
    };
    let offset = context.offset(position);
    let text = context.document.text.as_str();
    let line_start = text[..offset].rfind(['\n', '\r']).map_or(0, |i| i + 1);
    let before = &text[line_start..offset];
    let words: Vec<&str> = before.split_whitespace().collect();
    let partial = !before.ends_with(char::is_whitespace);
    // The word before the one being typed (or the last word, after a space).
    let keyword = match (partial, words.len()) {
        (true, n) if n >= 2 => Some(words[n - 2]),
        (false, n) if n >= 1 => Some(words[n - 1]),
        _ => None,
    };
    let world = context.world();
    let mut items = Vec::new();
    if let Some(number) = trailing_number(before) {
        for unit in [ast::Unit::Mm, ast::Unit::Cm, ast::Unit::M] {
            let mut i = item(
                unit.suffix(),
                CompletionItemKind::UNIT,
                Some(format!("{number}{}", unit.suffix())),
            );
            i.filter_text = Some(format!("{number}{}", unit.suffix()));
            items.push(i);
        }
        return Ok(Some(CompletionResponse::Array(items)));
    }
    match keyword {
        Some("allow") => {
            for code in crate::diagnostics::codes::ALL {
                if let Some(lint) = code.lint {
                    items.push(item(
                        lint.name,
                        CompletionItemKind::VALUE,
                        Some(format!("{}: {}", code.id, code.summary)),
                    ));
                }
            }
            return Ok(Some(CompletionResponse::Array(items)));
        }
        Some("extends") => {
            for file in &world.files {
                for s in file.skeletons() {
                    items.push(item(&s.name.text, CompletionItemKind::CLASS, None));
                }
            }
            return Ok(Some(CompletionResponse::Array(items)));
        }
        _ => {}
    }
    let root = &context.analysis.ast;
    let Some(skeleton) = World::skeleton_at(root, offset) else {
        return Ok(Some(CompletionResponse::Array(items)));
    };
    for joint in world.joints(root, skeleton) {
        let rule = context.slice(joint.rule.span).to_string();
        items.push(item(
            &joint.name.text,
            CompletionItemKind::FIELD,
            Some(format!("joint = {rule}")),
        ));
    }
    for decl in world.values(root, skeleton) {
        let (kind, detail) = match decl {
            navigate::Declaration::Param(p) => (
                CompletionItemKind::VARIABLE,
                format!("param {}: {}", p.name.text, p.ty.keyword()),
            ),
            navigate::Declaration::Let(l) => (
                CompletionItemKind::VARIABLE,
                format!("let = {}", context.slice(l.value.span)),
            ),
        };
        items.push(item(&decl.name().text, kind, Some(detail)));
    }
    match world.set_of(root, skeleton) {
        Some((_, set)) => {
            for marker in &set.markers {
                items.push(item(
                    &marker.name.text,
                    CompletionItemKind::CONSTANT,
                    Some(format!("marker of `{}`", set.name.text)),
                ));
            }
        }
        None => {
            // The names rules give the markers: without the subject's
            // prefix (`LFHD` of `Justin:LFHD`).
            for name in capture.iter().flat_map(|c| c.header.rule_names()) {
                items.push(item(
                    name,
                    CompletionItemKind::CONSTANT,
                    Some("marker of the capture".into()),
                ));
            }
        }
    }
    for (function, signature) in crate::resolve::SIGNATURES {
        let mut i = item(
            function,
            CompletionItemKind::FUNCTION,
            Some(signature.to_string()),
        );
        i.insert_text = Some(snippet(signature));
        i.insert_text_format = Some(InsertTextFormat::SNIPPET);
        items.push(i);
    }
    Ok(Some(CompletionResponse::Array(items)))
}

/// `collinear(A, B, at = H)` as a snippet with a tab stop per argument.
pub(super) fn snippet(signature: &str) -> String {
    let Some((name, args)) = signature.split_once('(') else {
        return signature.to_string();
    };
    let args = args.trim_end_matches(')');
    let stops: Vec<String> = args
        .split(", ")
        .enumerate()
        .map(|(i, arg)| match arg.split_once(" = ") {
            Some((key, value)) => format!("{key} = ${{{}:{value}}}", i + 1),
            None if arg == "..." => arg.to_string(),
            None => format!("${{{}:{arg}}}", i + 1),
        })
        .collect();
    format!("{name}({})", stops.join(", "))
}

/// The number the text before the cursor ends with (`-20`, `0.5`), when
/// the cursor stands right after it.
pub(super) fn trailing_number(before: &str) -> Option<&str> {
    let start = before
        .char_indices()
        .rev()
        .take_while(|(_, c)| c.is_ascii_digit() || *c == '.' || *c == '-')
        .last()
        .map(|(i, _)| i)?;
    let number = &before[start..];
    let word_before = before[..start].chars().next_back();
    let digits = number.chars().any(|c| c.is_ascii_digit())
        && number.ends_with(|c: char| c.is_ascii_digit());
    let standalone = word_before.is_none_or(|c| !(c.is_alphanumeric() || c == '_' || c == '"'));
    (digits && standalone).then_some(number)
}
