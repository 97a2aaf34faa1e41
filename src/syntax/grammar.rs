//! The parser pest derives from `grammar/skel.pest`.

/// The derived parser; its [`Rule`] enum names every grammar rule.
#[derive(pest_derive::Parser)]
#[grammar = "../grammar/skel.pest"]
pub struct SkelParser;
