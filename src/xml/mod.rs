//! The XML front end: the paper's Form A and the `<joint>` Form B, read
//! with roxmltree into the same [`ast::File`](crate::syntax::ast::File) as
//! `.skel`, with spans into the XML.
