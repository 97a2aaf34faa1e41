//! `skelc build` over several captures (`--trc takes/*.trc -o
//! out/{stem}.mel`): the skeleton is compiled once, then every capture is
//! built on its own by [`build::build_capture`], side by side on all cores
//! (rayon), each into a copy of the skeleton's source map, and written
//! atomically as soon as it is done: an animated MEL, BVH or JSON streams
//! into its own temporary file beside its output while it is built, renamed
//! over the output when the capture succeeds. A capture that fails writes
//! nothing (its temporary file is removed); the others are still written.
//!
//! People see one progress bar for the batch (on a terminal only), then
//! each capture's messages and diagnostics grouped under its name, in the
//! order of the command line (a capture is printed once those before it
//! are), and a table at the end. The machine formats are one document for
//! the whole run, each diagnostic naming its capture.

use std::collections::BTreeMap;
use std::path::PathBuf;

use rayon::prelude::*;

use super::build::{self, Job, Plan};
use super::{Outcome, Stream};
use crate::diagnostics::render::{self, CaptureRow, Format, Group};
use crate::diagnostics::{Diagnostic, LintLevels, Tally};
use crate::source::SourceMap;

/// One capture of the batch, built and (when it succeeded) written.
struct Done {
    capture: String,
    messages: Vec<String>,
    /// After the lint levels.
    diagnostics: Vec<Diagnostic>,
    sources: SourceMap,
    frames: Option<u64>,
    /// The output, when it was written.
    written: Option<PathBuf>,
    /// Why the capture could not be built at all (an output that cannot
    /// be written), as a failure to run.
    failure: Option<miette::Report>,
}

impl Done {
    fn row(&self) -> CaptureRow {
        let tally = Tally::of(&self.diagnostics);
        CaptureRow {
            capture: self.capture.clone(),
            frames: self.frames,
            warnings: tally.warnings,
            errors: tally.errors,
            output: Some(self.written.as_ref().map(|p| p.display().to_string())),
        }
    }
}

/// Builds every job, prints as described in the module's documentation,
/// and returns the outcome: exit 1 when a capture failed, 2 when one could
/// not be built at all (after the others were written).
pub(super) fn run(
    plan: &Plan<'_>,
    levels: &LintLevels,
    file_diagnostics: Vec<Diagnostic>,
    sources: &SourceMap,
    jobs: &[Job<'_>],
) -> miette::Result<Outcome> {
    let format = plan.args.format;
    let people = !format.is_machine_readable();
    // The skeleton's own warnings, once for the whole batch.
    let file_diagnostics = levels.apply(file_diagnostics);
    if people && !file_diagnostics.is_empty() {
        super::print_diagnostics_on(Stream::Stderr, format, &file_diagnostics, sources);
    }
    if Tally::of(&file_diagnostics).errors > 0 {
        // `--deny warnings` made one of them an error: nothing is built.
        if !people {
            super::print_diagnostics_on(Stream::Stderr, format, &file_diagnostics, sources);
        }
        return Ok(Outcome::ProblemsFound);
    }
    let bar = progress_bar(jobs.len() as u64, people && super::stderr_is_terminal());
    let mut rows: Vec<CaptureRow> = Vec::with_capacity(jobs.len());
    // The machine formats print one document at the end.
    let mut kept: Vec<Done> = Vec::new();
    let mut failures: Vec<miette::Report> = Vec::new();
    let mut printed_any = !file_diagnostics.is_empty();
    let (sender, receiver) = std::sync::mpsc::channel::<(usize, Done)>();
    std::thread::scope(|scope| {
        let bar = &bar;
        scope.spawn(move || {
            jobs.par_iter()
                .enumerate()
                .for_each_with(sender, |sender, (index, job)| {
                    let done = build_one(plan, levels, sources, job);
                    bar.inc(1);
                    // The receiver lives until every job has sent.
                    let _ = sender.send((index, done));
                });
        });
        // The captures in command-line order, each as soon as those
        // before it are done.
        let mut waiting: BTreeMap<usize, Done> = BTreeMap::new();
        for (index, done) in receiver {
            waiting.insert(index, done);
            while let Some(mut done) = waiting.remove(&rows.len()) {
                rows.push(done.row());
                if people {
                    bar.suspend(|| print_group(format, &mut done, &mut printed_any));
                    failures.extend(done.failure.take());
                } else {
                    failures.extend(done.failure.take());
                    kept.push(done);
                }
            }
        }
    });
    bar.finish_and_clear();
    if people {
        eprint!("{}", table(&rows));
        eprintln!("{}", closing_line(&rows));
    } else {
        let mut groups = vec![Group {
            capture: None,
            diagnostics: &file_diagnostics,
            sources,
        }];
        groups.extend(kept.iter().map(|done| Group {
            capture: Some(done.capture.as_str()),
            diagnostics: &done.diagnostics,
            sources: &done.sources,
        }));
        eprint!("{}", render::render_groups(format, &groups, &rows, false));
        for failure in &failures {
            eprint!("{}", super::render_report(failure, false));
        }
    }
    if !failures.is_empty() {
        return Err(miette::miette!(
            help = "see the report of each above; the other captures were written",
            "{} of the {} captures could not be built",
            failures.len(),
            rows.len()
        ));
    }
    if rows
        .iter()
        .any(|row| row.errors > 0 || row.output == Some(None))
    {
        return Ok(Outcome::ProblemsFound);
    }
    Ok(Outcome::Success)
}

/// Builds one capture and writes its output unless it has errors.
fn build_one(plan: &Plan<'_>, levels: &LintLevels, sources: &SourceMap, job: &Job<'_>) -> Done {
    let built = build::build_capture(
        plan,
        job.capture,
        job.subject,
        Some(job.output),
        sources.clone(),
    );
    let diagnostics = levels.apply(built.diagnostics);
    let errors = diagnostics.iter().any(Diagnostic::is_error);
    let (written, failure) = match built.output {
        Err(report) => (None, Some(report)),
        Ok(Some(payload)) if !errors => match payload.write(Some(job.output)) {
            Ok(()) => (Some(job.output.to_path_buf()), None),
            Err(report) => (None, Some(report)),
        },
        Ok(_) => (None, None),
    };
    Done {
        capture: job.capture.display().to_string(),
        messages: built.messages,
        diagnostics,
        sources: built.sources,
        frames: built.frames,
        written,
        failure,
    }
}

/// Prints one capture's messages, diagnostics and failure for people,
/// under a heading with its name (`==> takes/walk.trc <==`, as `tail`
/// heads the files it shows), a blank line before it when something was
/// printed above.
fn print_group(format: Format, done: &mut Done, printed_any: &mut bool) {
    let mut text = String::new();
    for message in &done.messages {
        text.push_str(message);
        text.push('\n');
    }
    let colour = super::stderr_is_terminal() && super::colour_allowed();
    text.push_str(&render::render(
        format,
        &done.diagnostics,
        &done.sources,
        colour,
    ));
    if let Some(failure) = &done.failure {
        text.push_str(&super::render_report(failure, colour));
    }
    print_heading(&done.capture, printed_any);
    eprint!("{text}");
}

/// `==> CAPTURE <==` on stderr, after a blank line when something was
/// printed before it.
pub(super) fn print_heading(capture: &str, printed_any: &mut bool) {
    if *printed_any {
        eprintln!();
    }
    eprintln!("==> {capture} <==");
    *printed_any = true;
}

/// The summary table people read at the end of a run over several
/// captures: one line per capture, the numbers right-aligned; the output
/// column only for `build`.
pub(super) fn table(rows: &[CaptureRow]) -> String {
    let with_output = rows.iter().any(|row| row.output.is_some());
    let mut lines: Vec<Vec<String>> = vec![["capture", "frames", "warnings", "errors"]
        .map(String::from)
        .to_vec()];
    if with_output {
        lines[0].push("output".into());
    }
    for row in rows {
        let mut line = vec![
            row.capture.clone(),
            row.frames.map_or_else(|| "-".into(), |n| n.to_string()),
            row.warnings.to_string(),
            row.errors.to_string(),
        ];
        if let Some(output) = &row.output {
            line.push(output.clone().unwrap_or_else(|| "not written".into()));
        }
        lines.push(line);
    }
    let columns = lines[0].len();
    let widths: Vec<usize> = (0..columns)
        .map(|c| {
            lines
                .iter()
                .map(|l| l[c].chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = String::from("\n");
    for line in &lines {
        let cells: Vec<String> = line
            .iter()
            .enumerate()
            .map(|(c, cell)| match c {
                // The capture and the output read left to right; numbers
                // line up on their last digit.
                0 | 4 => format!("{cell:<width$}", width = widths[c]),
                _ => format!("{cell:>width$}", width = widths[c]),
            })
            .collect();
        out.push_str(cells.join("  ").trim_end());
        out.push('\n');
    }
    out
}

/// `skelc: built 3 captures` or `skelc: built 2 of 3 captures; 1 failed`.
fn closing_line(rows: &[CaptureRow]) -> String {
    let built = rows
        .iter()
        .filter(|row| matches!(row.output, Some(Some(_))))
        .count();
    let total = rows.len();
    if built == total {
        format!(
            "skelc: built {}",
            crate::diagnostics::words::count(total as u64, "capture")
        )
    } else {
        format!(
            "skelc: built {built} of {total} captures; {} failed",
            total - built
        )
    }
}

/// One bar for the batch, over its captures; hidden unless `visible` (a
/// person's terminal).
fn progress_bar(captures: u64, visible: bool) -> indicatif::ProgressBar {
    if !visible {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(captures);
    bar.set_style(
        indicatif::ProgressStyle::with_template("skelc: building {bar:40} {pos}/{len} captures")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
    bar
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(capture: &str, frames: Option<u64>, errors: usize, output: Option<&str>) -> CaptureRow {
        CaptureRow {
            capture: capture.into(),
            frames,
            warnings: 2,
            errors,
            output: Some(output.map(String::from)),
        }
    }

    #[test]
    fn the_table_aligns_its_columns_and_says_what_was_not_written() {
        let rows = [
            row("takes/walk.trc", Some(281), 0, Some("out/walk.mel")),
            row("takes/broken.trc", None, 1, None),
        ];
        assert_eq!(
            table(&rows),
            "\n\
             capture           frames  warnings  errors  output\n\
             takes/walk.trc       281         2       0  out/walk.mel\n\
             takes/broken.trc       -         2       1  not written\n"
        );
        assert_eq!(
            closing_line(&rows),
            "skelc: built 1 of 2 captures; 1 failed"
        );
        assert_eq!(closing_line(&rows[..1]), "skelc: built 1 capture");
    }
}
