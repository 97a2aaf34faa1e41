//! Go to definition: joints, markers (their set, or the capture's
//! header), bases, marker sets and `use`d files.

use super::*;

pub(super) fn definition(
    server: &mut Server<'_>,
    uri: &Uri,
    position: Position,
) -> Result<Option<GotoDefinitionResponse>, Failure> {
    let path = file_of(server, uri);
    let capture = server.capture_facts(path.as_deref());
    let Some(context) = context(server, uri) else {
        return Ok(None);
    };
    let world = context.world();
    let root = &context.analysis.ast;
    let offset = context.offset(position);
    let Some(found) = navigate::find(root, offset) else {
        return Ok(None);
    };
    let location = match found {
        Found::JointDef { joint, .. } => context.location(joint.name.span),
        Found::Reference { skeleton, name } => match meaning(&world, root, skeleton, &name.text) {
            Meaning::Joint(_, joint) => context.location(joint.name.span),
            Meaning::Value(_, decl) => context.location(decl.name().span),
            Meaning::Marker(Some(set)) => set
                .markers
                .iter()
                .find(|m| m.name.text == name.text)
                .and_then(|m| context.location(m.name.span)),
            Meaning::Marker(None) => capture
                .as_deref()
                .and_then(|c| capture_column(c, &name.text)),
        },
        Found::MarkerDef { name, .. } => context.location(name.span),
        Found::Extends { name, .. } => world
            .skeleton(&name.text)
            .and_then(|(_, s)| context.location(s.name.span)),
        Found::SetRef { name } => world
            .markerset(&name.text)
            .and_then(|(_, s)| context.location(s.name.span)),
        Found::Use(u) => used_file(context.document, &u.path)
            .and_then(|p| crate::lsp::uri::from_path(&p))
            .map(|uri| Location::new(uri, Range::default())),
        Found::ValueDef { decl, .. } => context.location(decl.name().span),
        Found::Allow(_) | Found::Function(_) => None,
    };
    Ok(location.map(GotoDefinitionResponse::Scalar))
}

/// The column of the capture's header that a rule's `marker` means (as a
/// build matches it: behind a subject's prefix too).
pub(super) fn capture_column(capture: &CaptureFacts, marker: &str) -> Option<Location> {
    let column = capture
        .header
        .markers
        .get(capture.header.marker_index(marker)?)?;
    let mut location = crate::lsp::convert::location(&capture.sources, column.span)?;
    location.uri = crate::lsp::uri::from_path(&capture.path)?;
    Some(location)
}

/// The file `use "PATH"` of the document loads (the binary's copy for
/// `std/`), if it exists.
pub(super) fn used_file(document: &Document, path: &str) -> Option<PathBuf> {
    let name = crate::lsp::convert::loaded_name(&document.name(), path);
    let file = crate::lsp::convert::path_of_name(&name)?;
    file.is_file().then_some(file)
}
