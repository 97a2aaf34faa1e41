//! The documentation is tested: every command shown in `README.md`,
//! `ARCHITECTURE.md`, `docs/*.md` and `examples/*/README.md` runs here
//! against the real binary, and its output is compared with the output the
//! page shows, so the examples are always today's output.
//!
//! What a page may hold (the rules are also in `docs/testing.md`):
//!
//! - ```` ```console ```` blocks: `$ skelc ARGS` lines (or `$ cargo run
//!   [FLAGS] -- ARGS`, run as `skelc ARGS`; a line ending in `\` goes on
//!   on the next), each followed by what it prints, stdout and stderr
//!   together, in the order they were written. A `? N` line right after the
//!   command says it exits with N (no such line: it exits 0). In the
//!   output, a line `...` stands for any number of lines and `[..]` for
//!   any text within a line. `> FILE` and `2> FILE` redirect a stream
//!   (`/dev/null` too); `# ...` ends the command as a comment; a word with
//!   `*` is expanded against the files present. `$ cat FILE` shows a file.
//!   `cwd=PATH` after `console` runs the block in PATH, relative to the
//!   sandbox's top (the repository's top folder): `cwd=.`.
//! - ```` ```skel ```` and ```` ```xml ```` blocks: each is checked with
//!   `skelc check --deny warnings`, which must print nothing and exit 0.
//!   `expect=warnings` (`skelc check` exits 0 with diagnostics) or
//!   `expect=errors` (exit 1) after the language says the block shows a
//!   problem on purpose; `expect=none` that it is a sketch not meant to be
//!   checked alone (a console block then shows what it does).
//!   `file=PATH` names the file, which is written into the page's sandbox
//!   before the blocks that follow it run.
//! - ```` ```toml ```` blocks with `file=PATH` (a project file,
//!   `skelc.toml`) are written into the sandbox like `skel` ones; the
//!   commands after them read and check them.
//! - ```` ```yaml ```` blocks (CI jobs): each `run: skelc ...` step runs
//!   and must exit 0 or 1 (skelc could run), output unchecked.
//! - ```` ```rust ```` blocks: every code line is a line of a function
//!   below that is compiled and run (`trc_api_example`).
//! - ```` ```sh ```` blocks (and `shell`, `bash`, `zsh`, unmarked ones)
//!   may not hold `skelc` or `cargo run` commands: a command of skelc shown
//!   without its output could go stale. A synopsis (`skelc build FILE
//!   [OPTIONS]`) goes in a ```` ```text ```` block, which is not run.
//!
//! Each page runs in a sandbox of its own: a temporary folder holding a
//! copy of the repository's `examples/`. Root pages run at the sandbox's
//! top; `examples/NAME/README.md` runs in its copy of `examples/NAME/`.
//! The sandbox's absolute path never reaches a page: it is written
//! `[SANDBOX]`, and the repository's path `[ROOT]`.
//!
//! `SKELC_BLESS=1 cargo test --test docs` rewrites every output that
//! differs with what skelc prints today (keeping as many leading and
//! trailing lines as the page showed around a `...`), and the exit codes.
//! Review the diff before committing it.

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

// ---- reading a page --------------------------------------------------------

/// One fenced block of a page.
struct Block {
    /// The first word of the info string (`console`, `skel`, ...).
    language: String,
    /// The `key=value` words after it.
    attributes: Vec<(String, String)>,
    /// The line after the opening fence (0-based index into the page's lines).
    first_line: usize,
    /// The closing fence's index.
    end_line: usize,
}

impl Block {
    fn attribute(&self, key: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }
}

fn blocks(lines: &[String]) -> Vec<Block> {
    let mut found = Vec::new();
    let mut index = 0;
    while index < lines.len() {
        let Some(info) = lines[index].strip_prefix("```") else {
            index += 1;
            continue;
        };
        let mut words = info.split_whitespace();
        let language = words.next().unwrap_or("").to_string();
        let attributes = words
            .map(|word| match word.split_once('=') {
                Some((key, value)) => (key.to_string(), value.to_string()),
                None => (word.to_string(), String::new()),
            })
            .collect();
        let first_line = index + 1;
        let mut end_line = first_line;
        while end_line < lines.len() && lines[end_line].trim_end() != "```" {
            end_line += 1;
        }
        found.push(Block {
            language,
            attributes,
            first_line,
            end_line,
        });
        index = end_line + 1;
    }
    found
}

/// One `$ command` of a console block, with what the page says it prints.
struct Shown {
    /// The command's text, continuation lines joined.
    command: String,
    /// The page's line of the `$` (0-based).
    line: usize,
    /// The exit code the page shows (`? N`), 0 when it shows none.
    code: i32,
    /// Whether the page has a `? N` line for it.
    has_code_line: bool,
    /// The expected output lines.
    output: Vec<String>,
    /// The page lines the `? N` line and the output occupy
    /// (`output_start..output_end`), to rewrite them when blessing.
    output_start: usize,
    output_end: usize,
}

fn console_commands(page: &str, lines: &[String], block: &Block) -> Vec<Shown> {
    let mut shown = Vec::new();
    let mut index = block.first_line;
    while index < block.end_line {
        let Some(first) = lines[index].strip_prefix("$ ") else {
            panic!(
                "{page}:{}: a console block starts with a `$ ` command",
                index + 1
            );
        };
        let line = index;
        let mut command = first.to_string();
        while command.ends_with('\\') && index + 1 < block.end_line {
            command.pop();
            index += 1;
            command.push(' ');
            command.push_str(lines[index].trim_start());
        }
        index += 1;
        let output_start = index;
        let mut code = 0;
        let mut has_code_line = false;
        if index < block.end_line {
            if let Some(rest) = lines[index].strip_prefix("? ") {
                code = rest.trim().parse().unwrap_or_else(|_| {
                    panic!("{page}:{}: `? N` needs an exit code number", index + 1)
                });
                has_code_line = true;
                index += 1;
            }
        }
        let mut output = Vec::new();
        while index < block.end_line && !lines[index].starts_with("$ ") {
            output.push(lines[index].trim_end().to_string());
            index += 1;
        }
        shown.push(Shown {
            command,
            line,
            code,
            has_code_line,
            output,
            output_start,
            output_end: index,
        });
    }
    shown
}

// ---- running a command -----------------------------------------------------

/// Shell-like words: whitespace separates, quotes group, `#` starts a comment.
fn words(command: &str) -> Vec<String> {
    let mut words = Vec::new();
    let mut current = String::new();
    let mut in_word = false;
    let mut chars = command.chars();
    while let Some(c) = chars.next() {
        match c {
            '\'' => {
                in_word = true;
                for q in chars.by_ref() {
                    if q == '\'' {
                        break;
                    }
                    current.push(q);
                }
            }
            '"' => {
                in_word = true;
                while let Some(q) = chars.next() {
                    match q {
                        '"' => break,
                        '\\' => current.extend(chars.next()),
                        _ => current.push(q),
                    }
                }
            }
            '#' if !in_word => break,
            c if c.is_whitespace() => {
                if in_word {
                    words.push(std::mem::take(&mut current));
                    in_word = false;
                }
            }
            c => {
                in_word = true;
                current.push(c);
            }
        }
    }
    if in_word {
        words.push(current);
    }
    words
}

/// `dir/*.skel` against the files present, sorted; other words unchanged.
fn expand(word: &str, cwd: &Path) -> Vec<String> {
    if !word.contains('*') {
        return vec![word.to_string()];
    }
    let (dir, pattern) = match word.rsplit_once('/') {
        Some((dir, pattern)) => (Some(dir), pattern),
        None => (None, word),
    };
    let folder = cwd.join(dir.unwrap_or("."));
    let mut matches: Vec<String> = fs::read_dir(&folder)
        .map(|entries| {
            entries
                .filter_map(|entry| entry.ok())
                .map(|entry| entry.file_name().to_string_lossy().into_owned())
                .filter(|name| glob_match(pattern, name))
                .map(|name| match dir {
                    Some(dir) => format!("{dir}/{name}"),
                    None => name,
                })
                .collect()
        })
        .unwrap_or_default();
    matches.sort();
    if matches.is_empty() {
        // As a shell does without `nullglob`: the word stays.
        matches.push(word.to_string());
    }
    matches
}

fn glob_match(pattern: &str, name: &str) -> bool {
    match pattern.split_once('*') {
        None => pattern == name,
        Some((head, tail)) => {
            name.starts_with(head)
                && (0..=name.len() - head.len()).any(|skip| {
                    name.is_char_boundary(head.len() + skip)
                        && glob_match(tail, &name[head.len() + skip..])
                })
        }
    }
}

/// What a command printed (both streams, as written) and its exit code.
struct Ran {
    output: String,
    code: i32,
}

fn run(command: &str, cwd: &Path, sandbox: &Path) -> Ran {
    let mut args = Vec::new();
    let mut stdout_to: Option<String> = None;
    let mut stderr_to: Option<String> = None;
    let mut pending: Option<u8> = None;
    for word in words(command) {
        if let Some(stream) = pending.take() {
            if stream == 1 {
                stdout_to = Some(word);
            } else {
                stderr_to = Some(word);
            }
            continue;
        }
        if let Some(target) = word.strip_prefix("2>") {
            if target.is_empty() {
                pending = Some(2);
            } else {
                stderr_to = Some(target.to_string());
            }
        } else if let Some(target) = word.strip_prefix('>') {
            if target.is_empty() {
                pending = Some(1);
            } else {
                stdout_to = Some(target.to_string());
            }
        } else {
            args.extend(expand(&word, cwd));
        }
    }
    let program = args.first().cloned().unwrap_or_default();
    let args: Vec<String> = match program.as_str() {
        "skelc" => args[1..].to_vec(),
        "cargo" if args.get(1).map(String::as_str) == Some("run") => {
            let separator = args.iter().position(|a| a == "--").unwrap_or_else(|| {
                panic!("`{command}`: `cargo run` needs `--` before skelc's arguments")
            });
            args[separator + 1..].to_vec()
        }
        "cat" => {
            let mut output = String::new();
            for file in &args[1..] {
                output.push_str(
                    &fs::read_to_string(cwd.join(file))
                        .unwrap_or_else(|e| panic!("`{command}`: cannot read {file}: {e}")),
                );
            }
            return Ran { output, code: 0 };
        }
        _ => panic!("`{command}`: a console block runs only `skelc`, `cargo run -- ...` and `cat`"),
    };

    // Both streams into one file, so that their lines keep the order in
    // which skelc wrote them.
    let capture = sandbox.join(".output");
    let file = fs::File::create(&capture).expect("the sandbox is writable");
    let stream_to = |target: &Option<String>| -> Stdio {
        match target.as_deref() {
            None => Stdio::from(file.try_clone().expect("the output file can be shared")),
            Some("/dev/null") => Stdio::null(),
            Some(path) => {
                Stdio::from(fs::File::create(cwd.join(path)).expect("the target is writable"))
            }
        }
    };
    let status = Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(&args)
        .current_dir(cwd)
        .env("NO_COLOR", "1")
        .env_remove("CLICOLOR_FORCE")
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::null())
        .stdout(stream_to(&stdout_to))
        .stderr(stream_to(&stderr_to))
        .status()
        .expect("skelc runs");
    drop(file);
    let output = fs::read_to_string(&capture).expect("the output is text");
    Ran {
        output: normalize(&output, sandbox),
        code: status.code().unwrap_or(-1),
    }
}

/// The output as a page shows it: no absolute paths, no trailing spaces.
fn normalize(output: &str, sandbox: &Path) -> String {
    let sandbox = sandbox.to_string_lossy();
    let canonical = fs::canonicalize(&*sandbox)
        .map(|p| p.to_string_lossy().into_owned())
        .unwrap_or_else(|_| sandbox.to_string());
    output
        .replace(&canonical, "[SANDBOX]")
        .replace(&*sandbox, "[SANDBOX]")
        .replace(ROOT, "[ROOT]")
        .lines()
        .map(str::trim_end)
        .collect::<Vec<_>>()
        .join("\n")
}

// ---- comparing -------------------------------------------------------------

/// `expected` (with `...` lines and `[..]` within lines) matches `actual`.
fn lines_match(expected: &[String], actual: &[&str]) -> bool {
    match expected.split_first() {
        None => actual.is_empty(),
        Some((first, rest)) if first == "..." => {
            (0..=actual.len()).any(|skip| lines_match(rest, &actual[skip..]))
        }
        Some((first, rest)) => match actual.split_first() {
            Some((line, others)) => line_matches(first, line) && lines_match(rest, others),
            None => false,
        },
    }
}

fn line_matches(expected: &str, actual: &str) -> bool {
    match expected.split_once("[..]") {
        None => expected == actual,
        Some((head, tail)) => {
            actual.starts_with(head)
                && (head.len()..=actual.len())
                    .any(|at| actual.is_char_boundary(at) && line_matches(tail, &actual[at..]))
        }
    }
}

/// The output to write when blessing: today's output, elided as the page
/// elided it around one `...`. The kept head ends at today's line that
/// matches the page's last line before the `...` (the kept tail starts at
/// the one matching its first line after it), so an example keeps showing
/// the same part of a long output when lines before it come or go; when
/// that line is gone, as many lines as the page showed are kept.
fn blessed(expected: &[String], actual: &[&str]) -> Vec<String> {
    let all = || actual.iter().map(|s| s.to_string()).collect();
    let Some(first) = expected.iter().position(|l| l == "...") else {
        return all();
    };
    let last = expected.iter().rposition(|l| l == "...").unwrap_or(first);
    let head_end = match expected[..first].last() {
        Some(anchor) => actual
            .iter()
            .position(|line| line_matches(anchor, line))
            .map_or(first, |at| at + 1),
        None => 0,
    };
    let tail_start = match expected.get(last + 1) {
        Some(anchor) => actual
            .iter()
            .rposition(|line| line_matches(anchor, line))
            .unwrap_or(actual.len().saturating_sub(expected.len() - last - 1)),
        None => actual.len(),
    };
    if head_end >= tail_start {
        return all();
    }
    let mut lines: Vec<String> = actual[..head_end].iter().map(|s| s.to_string()).collect();
    lines.push("...".to_string());
    lines.extend(actual[tail_start..].iter().map(|s| s.to_string()));
    lines
}

// ---- a page ----------------------------------------------------------------

fn copy_dir(from: &Path, to: &Path) {
    fs::create_dir_all(to).expect("the sandbox is writable");
    for entry in fs::read_dir(from).expect("the folder is readable") {
        let entry = entry.expect("the entry is readable");
        let target = to.join(entry.file_name());
        if entry.file_type().expect("a file type").is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            fs::copy(entry.path(), &target).expect("the file copies");
        }
    }
}

/// Runs one page; returns its failures (empty when it is up to date) and,
/// when blessing, rewrites it.
fn check_page(relative: &str, bless: bool) -> Vec<String> {
    let path = Path::new(ROOT).join(relative);
    let text = fs::read_to_string(&path).expect("the page is readable");
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let sandbox_dir = tempfile::tempdir().expect("a temporary folder");
    let sandbox = sandbox_dir.path();
    copy_dir(&Path::new(ROOT).join("examples"), &sandbox.join("examples"));
    let cwd: PathBuf = match relative.strip_prefix("examples/") {
        Some(rest) => sandbox.join("examples").join(
            Path::new(rest)
                .parent()
                .expect("an example page is in a folder"),
        ),
        None => sandbox.to_path_buf(),
    };

    let mut failures = Vec::new();
    // Rewrites when blessing: (start, end, new lines), applied bottom-up.
    let mut rewrites: Vec<(usize, usize, Vec<String>)> = Vec::new();
    let mut numbered = 0;
    for block in blocks(&lines) {
        let place = format!("{relative}:{}", block.first_line);
        match block.language.as_str() {
            "console" => {
                let cwd = match block.attribute("cwd") {
                    Some(dir) => sandbox.join(dir),
                    None => cwd.clone(),
                };
                for shown in console_commands(relative, &lines, &block) {
                    let ran = run(&shown.command, &cwd, sandbox);
                    let actual: Vec<&str> = if ran.output.is_empty() {
                        Vec::new()
                    } else {
                        ran.output.lines().collect()
                    };
                    if ran.code == shown.code && lines_match(&shown.output, &actual) {
                        continue;
                    }
                    if bless {
                        let mut new = Vec::new();
                        if ran.code != 0 {
                            new.push(format!("? {}", ran.code));
                        }
                        new.extend(blessed(&shown.output, &actual));
                        rewrites.push((shown.output_start, shown.output_end, new));
                        continue;
                    }
                    let mut failure = String::new();
                    let _ = writeln!(
                        failure,
                        "{relative}:{}: `$ {}`",
                        shown.line + 1,
                        shown.command
                    );
                    if ran.code != shown.code {
                        let _ = writeln!(
                            failure,
                            "  exit code {} (the page shows {}{})",
                            ran.code,
                            shown.code,
                            if shown.has_code_line {
                                ""
                            } else {
                                ": no `? N` line"
                            }
                        );
                    }
                    let _ = writeln!(failure, "  the page shows:");
                    for line in &shown.output {
                        let _ = writeln!(failure, "    | {line}");
                    }
                    let _ = writeln!(failure, "  skelc prints:");
                    for line in &actual {
                        let _ = writeln!(failure, "    | {line}");
                    }
                    failures.push(failure);
                }
            }
            "skel" | "xml" => {
                let content: String = lines[block.first_line..block.end_line]
                    .iter()
                    .map(|line| format!("{line}\n"))
                    .collect();
                let expect = block.attribute("expect").unwrap_or("clean");
                let file = match block.attribute("file") {
                    Some(file) => file.to_string(),
                    None => {
                        numbered += 1;
                        format!(".block{numbered}.{}", block.language)
                    }
                };
                let target = cwd.join(&file);
                if let Some(parent) = target.parent() {
                    fs::create_dir_all(parent).expect("the sandbox is writable");
                }
                fs::write(&target, &content).expect("the sandbox is writable");
                if expect == "none" {
                    continue;
                }
                // Warnings are asked for as warnings; otherwise they are denied.
                let deny = if expect == "warnings" {
                    ""
                } else {
                    " --deny warnings"
                };
                let ran = run(&format!("skelc check '{file}'{deny}"), &cwd, sandbox);
                let fine = match expect {
                    "clean" => ran.code == 0 && ran.output.is_empty(),
                    "warnings" => ran.code == 0 && !ran.output.is_empty(),
                    "errors" => ran.code == 1,
                    other => {
                        panic!("{place}: `expect={other}`: use clean, warnings, errors or none")
                    }
                };
                if !fine {
                    failures.push(format!(
                        "{place}: the {} block (`{file}`) should check {expect}, \
                         but `skelc check{deny}` exits {} and prints:\n{}\n",
                        block.language, ran.code, ran.output
                    ));
                }
            }
            "toml" => {
                // A project file (`skelc.toml`) shown with `file=PATH` is
                // written into the sandbox for the blocks that follow; it
                // is checked by the commands that read it.
                if let Some(file) = block.attribute("file") {
                    let content: String = lines[block.first_line..block.end_line]
                        .iter()
                        .map(|line| format!("{line}\n"))
                        .collect();
                    let target = cwd.join(file);
                    if let Some(parent) = target.parent() {
                        fs::create_dir_all(parent).expect("the sandbox is writable");
                    }
                    fs::write(&target, &content).expect("the sandbox is writable");
                }
            }
            "sh" | "shell" | "bash" | "zsh" | "" => {
                for (offset, line) in lines[block.first_line..block.end_line].iter().enumerate() {
                    let line = line.trim_start().trim_start_matches("$ ");
                    if line.starts_with("skelc ") || line.starts_with("cargo run") {
                        failures.push(format!(
                            "{relative}:{}: `{line}` is shown in a ```{} block: show it in a \
                             ```console block with its output, so that it is tested\n",
                            block.first_line + offset + 1,
                            block.language
                        ));
                    }
                }
            }
            "yaml" | "yml" => {
                // A CI job's `run: skelc ...` steps have no output to show,
                // but they must still be commands skelc runs (exit 0 or 1,
                // never 2 for a bad argument, never a crash), on the files
                // the page defined.
                for (offset, line) in lines[block.first_line..block.end_line].iter().enumerate() {
                    let step = line.trim_start().trim_start_matches("- ");
                    let Some(command) = step.strip_prefix("run: ") else {
                        continue;
                    };
                    if !command.trim_start().starts_with("skelc ") {
                        continue;
                    }
                    let ran = run(command, &cwd, sandbox);
                    if ran.code != 0 && ran.code != 1 {
                        failures.push(format!(
                            "{relative}:{}: the CI step `{}` exits {}:\n{}\n",
                            block.first_line + offset + 1,
                            command.trim(),
                            ran.code,
                            ran.output
                        ));
                    }
                }
            }
            _ => {}
        }
    }

    if bless && !rewrites.is_empty() {
        rewrites.sort_by_key(|(start, _, _)| std::cmp::Reverse(*start));
        for (start, end, new) in rewrites {
            lines.splice(start..end, new);
        }
        let mut text = lines.join("\n");
        text.push('\n');
        fs::write(&path, text).expect("the page is writable");
        eprintln!("blessed {relative}");
    }
    failures
}

/// Every page the harness reads, relative to the repository.
fn pages() -> Vec<String> {
    let mut pages = vec!["README.md".to_string(), "ARCHITECTURE.md".to_string()];
    for folder in ["docs", "examples"] {
        let mut found: Vec<String> = Vec::new();
        for entry in fs::read_dir(Path::new(ROOT).join(folder)).expect("the folder exists") {
            let entry = entry.expect("the entry is readable");
            let name = entry.file_name().to_string_lossy().into_owned();
            if folder == "docs" && name.ends_with(".md") {
                found.push(format!("docs/{name}"));
            } else if folder == "examples" && entry.path().join("README.md").is_file() {
                found.push(format!("examples/{name}/README.md"));
            }
        }
        found.sort();
        pages.extend(found);
    }
    pages
}

#[test]
fn every_command_shown_in_the_docs_prints_what_the_page_shows() {
    let bless = std::env::var_os("SKELC_BLESS").is_some_and(|v| !v.is_empty() && v != "0");
    let failures: Vec<String> = pages()
        .iter()
        .flat_map(|page| check_page(page, bless))
        .collect();
    assert!(
        failures.is_empty(),
        "{} example(s) in the docs are out of date:\n\n{}\n\
         If skelc's output changed on purpose, rewrite the pages with\n\
         `SKELC_BLESS=1 cargo test --test docs` and review the diff.",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn the_readme_lists_every_page_of_the_docs_and_nothing_outside() {
    let readme = fs::read_to_string(Path::new(ROOT).join("README.md")).expect("README.md");
    let section = readme
        .split("## Documentation")
        .nth(1)
        .expect("README.md has a Documentation section");
    let section = section.split("\n## ").next().unwrap_or(section);
    for page in pages().iter().filter(|p| p.starts_with("docs/")) {
        assert!(
            section.contains(&format!("`{page}`")),
            "README.md's Documentation list does not name `{page}`"
        );
    }
    // Every file it names is in the repository.
    for named in section.split('`').skip(1).step_by(2) {
        if named.ends_with(".md") {
            assert!(
                Path::new(ROOT).join(named).is_file(),
                "README.md's Documentation list names `{named}`, which is not in the repository"
            );
        }
    }
}

#[test]
fn no_page_points_outside_the_repository() {
    // The folder beside a clone that no page may name (written in two
    // parts so that this test itself reads nothing outside the repository).
    let beside = concat!("../", "shared");
    let mut pages = pages();
    pages.push("tests/data/SOURCES.md".to_string());
    for page in pages {
        let text = fs::read_to_string(Path::new(ROOT).join(&page)).expect("the page is readable");
        for (number, line) in text.lines().enumerate() {
            assert!(
                !line.contains(beside) && !line.contains("](../../"),
                "{page}:{}: points outside the repository: {line}",
                number + 1
            );
        }
    }
}

// ---- the harness itself ----------------------------------------------------

#[test]
fn wildcards_match_lines_and_text_within_a_line() {
    let expected: Vec<String> = ["a", "...", "c [..] e"].map(String::from).to_vec();
    assert!(lines_match(&expected, &["a", "b", "b", "c d e"]));
    assert!(lines_match(&expected, &["a", "c  e"]));
    assert!(!lines_match(&expected, &["a", "c d f"]));
    assert!(!lines_match(&expected, &["b", "c d e"]));
    assert!(!lines_match(&["a".to_string()], &["a", "b"]));
}

#[test]
fn blessing_keeps_the_elision_of_the_page() {
    let expected: Vec<String> = ["head", "...", "tail"].map(String::from).to_vec();
    assert_eq!(
        blessed(&expected, &["1", "2", "3", "4"]),
        ["1", "...", "4"].map(String::from).to_vec()
    );
    assert_eq!(
        blessed(&expected, &["1", "2"]),
        ["1", "2"].map(String::from).to_vec()
    );
    // The head and tail follow their lines when lines come before them.
    assert_eq!(
        blessed(&expected, &["new", "head", "a", "tail", "b"]),
        ["new", "head", "...", "tail", "b"]
            .map(String::from)
            .to_vec()
    );
}

#[test]
fn commands_are_split_as_a_shell_splits_them() {
    assert_eq!(
        words(r#"skelc check "a b.skel" 'c' --x # a comment"#),
        ["skelc", "check", "a b.skel", "c", "--x"]
    );
    assert!(glob_match("*.skel", "legs.skel"));
    assert!(!glob_match("*.skel", "legs.xml"));
}

#[test]
fn a_console_block_reads_commands_codes_and_outputs() {
    let page: Vec<String> = [
        "```console",
        "$ skelc check a.skel \\",
        "    --deny warnings",
        "? 1",
        "error",
        "$ skelc check b.skel",
        "```",
    ]
    .map(String::from)
    .to_vec();
    let found = blocks(&page);
    assert_eq!(found.len(), 1);
    let shown = console_commands("test.md", &page, &found[0]);
    assert_eq!(shown.len(), 2);
    assert_eq!(shown[0].command, "skelc check a.skel  --deny warnings");
    assert_eq!(shown[0].code, 1);
    assert_eq!(shown[0].output, ["error"]);
    assert_eq!(shown[1].code, 0);
    assert!(shown[1].output.is_empty());
}

// ---- the Rust examples -----------------------------------------------------

/// Either error of the capture API, so that the example below can use `?`
/// on both as the page does.
#[derive(Debug)]
#[allow(dead_code)] // read only through `Debug` when the example fails
enum CaptureProblem {
    Open(Vec<skelc::diagnostics::Diagnostic>),
    Row(skelc::diagnostics::Diagnostic),
}

impl From<Vec<skelc::diagnostics::Diagnostic>> for CaptureProblem {
    fn from(diagnostics: Vec<skelc::diagnostics::Diagnostic>) -> Self {
        CaptureProblem::Open(diagnostics)
    }
}

impl From<skelc::diagnostics::Diagnostic> for CaptureProblem {
    fn from(diagnostic: skelc::diagnostics::Diagnostic) -> Self {
        CaptureProblem::Row(diagnostic)
    }
}

/// The API example of `docs/trc.md`, line for line (the test below keeps
/// the page's block and this code the same), run on a real capture.
fn trc_api_example(file: fs::File) -> Result<(usize, usize, usize), CaptureProblem> {
    use skelc::capture::{Frame, TrcReader};
    use std::io::BufReader;
    let mut sources = skelc::source::SourceMap::default();
    let mut rows = 0;
    // ---- the page's block starts here
    let (mut reader, warnings) = TrcReader::open("walk.trc", BufReader::new(file), &mut sources)?;
    let header = reader.header(); // rate, units, markers (names + spans), declared counts
    let mut frame = Frame::default(); // reused: no allocation per row
    let markers = header.markers.len();
    while reader.next_frame(&mut frame, &mut sources)? {
        // frame.number (Frame# as written), frame.time, frame.line,
        // frame.positions[k]: Option<DVec3> in the capture's units
        assert_eq!(frame.positions.len(), markers);
        rows += 1;
    }
    let more = reader.finish(&mut sources); // whole-file warnings (and E0308 for no rows)
                                            // ---- and ends here
    Ok((rows, markers, warnings.len() + more.len()))
}

#[test]
fn the_trc_api_example_runs_on_a_real_capture() {
    let file = fs::File::open(Path::new(ROOT).join("examples/human/capture.trc"))
        .expect("the example capture exists");
    let (rows, markers, _) = trc_api_example(file).expect("the capture reads");
    assert_eq!((rows, markers), (281, 61));
}

/// The API example of `docs/c3d.md`, line for line, run on a real C3D.
fn c3d_api_example(file: fs::File) -> Result<usize, CaptureProblem> {
    use skelc::capture::{self, Frame, OpenOptions};
    use std::io::BufReader;
    let mut sources = skelc::source::SourceMap::default();
    let mut frames = 0;
    // ---- the page's block starts here
    let (mut reader, warnings) = capture::open(
        "walk.c3d",
        BufReader::new(file),
        &mut sources,
        OpenOptions::default(),
    )?;
    let mut frame = Frame::default();
    while reader.next_frame(&mut frame, &mut sources)? {
        /* frame.positions, frame.gaps */
        frames += 1;
    }
    // ---- and ends here
    assert!(warnings.is_empty());
    Ok(frames)
}

#[test]
fn the_c3d_api_example_runs_on_a_real_capture() {
    let file = fs::File::open(Path::new(ROOT).join("tests/data/c3d/c3dorg_s01_Eb015sr.c3d"))
        .expect("the C3D capture exists");
    assert_eq!(c3d_api_example(file).expect("the capture reads"), 450);
}

#[test]
fn every_rust_block_of_the_docs_is_code_this_file_compiles() {
    let this_file = include_str!("docs.rs");
    // Compared with runs of spaces collapsed: rustfmt aligns comments its way.
    let collapse = |line: &str| line.split_whitespace().collect::<Vec<_>>().join(" ");
    let code: Vec<String> = this_file.lines().map(collapse).collect();
    for page in pages() {
        let text = fs::read_to_string(Path::new(ROOT).join(&page)).expect("the page is readable");
        let lines: Vec<String> = text.lines().map(str::to_string).collect();
        for block in blocks(&lines).iter().filter(|b| b.language == "rust") {
            for (offset, line) in lines[block.first_line..block.end_line].iter().enumerate() {
                let line = collapse(line);
                let is_code = !line.is_empty() && !line.starts_with("//") && line != "}";
                assert!(
                    !is_code || code.contains(&line),
                    "{page}:{}: `{line}` is not in the compiled copy of the example in \
                     tests/docs.rs: change both together",
                    block.first_line + offset + 1
                );
            }
        }
    }
}
