//! The emit stage: a posed skeleton in, text out (MEL for Maya, JSON for
//! pipelines).
