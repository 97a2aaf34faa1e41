//! Document symbols: marker sets with their markers, skeletons with
//! their joint tree nested as written.

use super::*;

#[allow(deprecated)]
pub(super) fn symbol(
    name: &str,
    detail: Option<String>,
    kind: SymbolKind,
    range: Range,
    selection: Range,
    children: Vec<DocumentSymbol>,
) -> DocumentSymbol {
    DocumentSymbol {
        name: name.to_string(),
        detail,
        kind,
        tags: None,
        deprecated: None,
        range,
        selection_range: selection,
        children: (!children.is_empty()).then_some(children),
    }
}

/// Skeletons, marker sets, and each skeleton's joint tree as written.
pub(super) fn symbols(document: &Document) -> DocumentSymbolResponse {
    let Some(analysis) = analysis_of(document) else {
        return DocumentSymbolResponse::Nested(Vec::new());
    };
    let text = document.text.as_str();
    let index = &document.index;
    let range = |span: Span| index.range(text, span.range());
    fn joint(j: &ast::Joint, text: &str, range: &dyn Fn(Span) -> Range) -> DocumentSymbol {
        let children = j.children.iter().map(|c| joint(c, text, range)).collect();
        let rule = text.get(j.rule.span.range()).map(str::to_string);
        symbol(
            &j.name.text,
            rule,
            SymbolKind::FIELD,
            range(j.span),
            range(j.name.span),
            children,
        )
    }
    let mut out = Vec::new();
    for item in &analysis.ast.items {
        match item {
            ast::Item::Use(_) => {}
            ast::Item::MarkerSet(set) => {
                let markers = set
                    .markers
                    .iter()
                    .map(|m| {
                        let r = range(m.name.span);
                        symbol(&m.name.text, None, SymbolKind::CONSTANT, r, r, Vec::new())
                    })
                    .collect();
                let detail = Some(crate::diagnostics::words::count(
                    set.markers.len(),
                    "marker",
                ));
                out.push(symbol(
                    &set.name.text,
                    detail,
                    SymbolKind::ENUM,
                    range(set.span),
                    range(set.name.span),
                    markers,
                ));
            }
            ast::Item::Skeleton(s) => {
                let joints = s
                    .body
                    .iter()
                    .filter_map(|st| match st {
                        ast::Statement::Joint(j) => Some(joint(j, text, &range)),
                        _ => None,
                    })
                    .collect();
                let mut detail = Vec::new();
                if let Some(set) = &s.markerset {
                    detail.push(format!(": {}", set.text));
                }
                if let Some(base) = &s.extends {
                    detail.push(format!("extends {}", base.text));
                }
                let detail = (!detail.is_empty()).then(|| detail.join(" "));
                out.push(symbol(
                    &s.name.text,
                    detail,
                    SymbolKind::CLASS,
                    range(s.span),
                    range(s.name.span),
                    joints,
                ));
            }
        }
    }
    DocumentSymbolResponse::Nested(out)
}
