//! How fast the XML front end reads skeletons, ordinary and hostile.
//!
//! Best of 5 each: the paper's Form A tree (with the std/human rule table)
//! and Form B file; a generated Form B file of 10,000 joints in a wide
//! tree; a Form A file nested 100,000 deep (refused with one E0003) and
//! one 16 MiB file of empty elements (the largest file skelc reads).
//!
//! Run: `cargo bench --bench xml_read`.

use std::time::{Duration, Instant};

use skelc::source::SourceMap;
use skelc::xml::{self, RuleTable};

fn best_of<F: FnMut() -> usize>(runs: usize, mut run: F) -> (Duration, usize) {
    let mut best = Duration::MAX;
    let mut diagnostics = 0;
    for _ in 0..runs {
        let start = Instant::now();
        diagnostics = run();
        best = best.min(start.elapsed());
    }
    (best, diagnostics)
}

fn measure(label: &str, text: &str, table: Option<&RuleTable>, sources: &mut SourceMap) {
    let file = sources.add(label, text);
    let (time, diagnostics) = best_of(5, || xml::parse(file, text, table).1.len());
    let mib = text.len() as f64 / (1024.0 * 1024.0);
    println!(
        "{label:<40} {:>10.3} ms  {:>8.1} MiB/s  ({} bytes, {diagnostics} diagnostics)",
        time.as_secs_f64() * 1e3,
        mib / time.as_secs_f64(),
        text.len()
    );
}

fn main() {
    let mut sources = SourceMap::new();
    let (table, _) = RuleTable::paper_human(&mut sources);
    let form_a = include_str!("../tests/fixtures/xml/paper_form_a.xml");
    let form_b = include_str!("../tests/fixtures/xml/paper_form_b.xml");
    measure(
        "paper Form A (std/human rules)",
        form_a,
        Some(&table),
        &mut sources,
    );
    measure("paper Form B", form_b, None, &mut sources);

    let mut wide = String::from("<skeleton name=\"wide\">\n<joint name=\"root\" marker=\"M\">\n");
    for i in 0..10_000 {
        wide.push_str(&format!(
            "  <joint name=\"j{i}\" avg=\"A{i} B{i}\"><joint name=\"k{i}\" rule=\"lerp(A{i}, B{i}, 0.5)\"/></joint>\n"
        ));
    }
    wide.push_str("</joint>\n</skeleton>\n");
    measure("Form B, 20,000 joints", &wide, None, &mut sources);

    let depth = 100_000;
    let deep = format!("{}{}", "<j>".repeat(depth), "</j>".repeat(depth));
    measure("Form A nested 100,000 deep", &deep, None, &mut sources);

    let flat = format!("<r>{}</r>", "<e/>".repeat(16 * 1024 * 1024 / 4 - 2));
    measure("16 MiB of empty elements", &flat, None, &mut sources);
}
