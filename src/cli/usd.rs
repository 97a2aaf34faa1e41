//! `skelc build --emit usda`: the output's name, checked before any work
//! (E0811); the layer itself comes from `emit::usd`, and its time codes'
//! diagnostic (E0810) from `cli::animate::times_not_increasing`.

use std::path::Path;

use miette::miette;

/// Refuses a layer named `.usdc` or `.usdz` (E0811): readers choose USD's
/// binary format or a package by those extensions, and would fail on
/// text. `.usda`, `.usd` (whose readers look at the content) and any other
/// name are fine.
pub fn check_name(output: Option<&Path>) -> miette::Result<()> {
    let Some(output) = output else {
        return Ok(());
    };
    let extension = output
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let what = match extension.as_deref() {
        Some("usdc") => "USD's binary format (`.usdc`)",
        Some("usdz") => "a USD package (`.usdz`)",
        _ => return Ok(()),
    };
    Err(miette!(
        code = "E0811",
        help = format!(
            "name the file `{}` (or `.usd`)",
            output.with_extension("usda").display()
        ),
        "`--emit usda` writes USD's text format, but `{}` names {what}",
        output.display()
    ))
}
