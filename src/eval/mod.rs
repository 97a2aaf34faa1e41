//! The eval stage: a checked [`ir::Skeleton`](crate::resolve::ir::Skeleton)
//! and a capture in, a posed skeleton (the joint tree with positions in
//! Maya's scene units and axes) out.
