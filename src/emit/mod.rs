//! The emit stage: a posed skeleton in, text out (MEL for Maya, JSON for
//! pipelines, BVH for motion, glTF for engines, OpenUSD for studio
//! pipelines, SVG pictures).
//!
//! Everything taken from an input file (names, doc comments, file names)
//! passes through [`names`] before it reaches the output, so that no input
//! can close a MEL string or comment and run a command.

pub mod animation;
pub mod bvh;
pub mod gltf;
pub mod json;
pub mod mel;
pub mod names;
pub mod svg;
pub mod usd;
