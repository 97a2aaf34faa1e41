//! The canonical printer of [`ast::File`](crate::syntax::ast::File):
//! `skelc fmt`, and the output of `skelc import`.
