//! How long the static check of a large skeleton takes, and how it grows.
//!
//! Generates skeletons of 10,000 and 20,000 joints (limbs of nested chains
//! below a spine, every rule form, joints using other joints, depth far
//! below 256), and times, best of several runs:
//!
//! - in process: parsing the text plus resolving it, and resolving a
//!   syntax tree built directly (so the figure exists even while the
//!   parser is not merged);
//! - the built `skelc check` binary on the written files, when it exists
//!   and its `check` command runs.
//!
//! Run with `cargo bench --bench check`. Prints the figures and the
//! 20k/10k ratio (2.0 is linear).

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use skelc::resolve::{self, NoFiles};
use skelc::source::{FileId, SourceMap, Span};
use skelc::syntax::ast::*;

const RUNS: usize = 7;

/// Writes one call argument.
type ArgWriter = Box<dyn FnOnce(&mut Writer) -> Arg>;
const MARKERS: usize = 200;

/// Writes `.skel` text and the matching syntax tree at once.
struct Writer {
    file: FileId,
    text: String,
}

impl Writer {
    fn token(&mut self, token: &str) -> Span {
        let start = self.text.len();
        self.text.push_str(token);
        Span::new(self.file, start..self.text.len())
    }

    fn name(&mut self, name: &str) -> Name {
        Name {
            text: name.into(),
            span: self.token(name),
            quoted: false,
        }
    }

    fn n(&mut self, name: &str) -> Expr {
        let name = self.name(name);
        Expr {
            span: name.span,
            kind: ExprKind::Name(name),
        }
    }

    fn call(&mut self, function: &str, args: Vec<ArgWriter>) -> Expr {
        let function = self.name(function);
        self.token("(");
        let mut out = Vec::new();
        for (i, arg) in args.into_iter().enumerate() {
            if i > 0 {
                self.token(", ");
            }
            out.push(arg(self));
        }
        let close = self.token(")");
        Expr {
            span: function.span.to(close),
            kind: ExprKind::Call {
                function,
                args: out,
            },
        }
    }
}

fn pos(f: impl FnOnce(&mut Writer) -> Expr + 'static) -> ArgWriter {
    Box::new(move |w| {
        let value = f(w);
        Arg {
            name: None,
            span: value.span,
            value,
        }
    })
}

fn named(name: &'static str, f: impl FnOnce(&mut Writer) -> Expr + 'static) -> ArgWriter {
    Box::new(move |w| {
        let n = w.name(name);
        w.token(" = ");
        let value = f(w);
        Arg {
            span: n.span.to(value.span),
            name: Some(n),
            value,
        }
    })
}

fn marker(i: usize) -> String {
    format!("M{}", i % MARKERS)
}

fn joint_name(i: usize) -> String {
    if i == 0 {
        "root".into()
    } else {
        format!("j{i}")
    }
}

/// The rule of joint `i` (whose parent is `parent`): every rule form, and
/// uses of earlier joints so the dependency graph is not trivial.
fn rule(w: &mut Writer, i: usize, parent: usize) -> Expr {
    let (m1, m2, m3) = (marker(i), marker(i * 7 + 3), marker(i * 13 + 5));
    let (p, earlier) = (joint_name(parent), joint_name(i / 2));
    match i % 7 {
        0 => w.n(&m1),
        1 => w.call(
            "avg",
            vec![
                pos(move |w| w.n(&m1)),
                pos(move |w| w.n(&m2)),
                pos(move |w| w.n(&m3)),
            ],
        ),
        2 => w.call(
            "lerp",
            vec![
                pos(move |w| w.n(&p)),
                pos(move |w| w.n(&m1)),
                pos(|w| {
                    let span = w.token("0.3");
                    Expr {
                        span,
                        kind: ExprKind::Number {
                            value: 0.3,
                            text: "0.3".into(),
                        },
                    }
                }),
            ],
        ),
        3 => w.call(
            "offset",
            vec![
                pos(move |w| w.n(&p)),
                named("y", |w| {
                    let span = w.token("-20mm");
                    Expr {
                        span,
                        kind: ExprKind::Length {
                            value: -20.0,
                            text: "-20".into(),
                            unit: Unit::Mm,
                        },
                    }
                }),
            ],
        ),
        4 => w.call(
            "collinear",
            vec![
                pos(|w| w.n("root")),
                pos(move |w| w.n(&earlier)),
                named("at", move |w| {
                    let point = w.n(&m1);
                    w.token(".");
                    let component_span = w.token("up");
                    Expr {
                        span: point.span.to(component_span),
                        kind: ExprKind::Component {
                            point: Box::new(point),
                            component: Component::Up,
                            component_span,
                        },
                    }
                }),
            ],
        ),
        5 => w.call(
            "point",
            vec![
                named("x", move |w| {
                    let point = w.n(&p);
                    w.token(".");
                    let component_span = w.token("x");
                    Expr {
                        span: point.span.to(component_span),
                        kind: ExprKind::Component {
                            point: Box::new(point),
                            component: Component::Axis(Axis::X),
                            component_span,
                        },
                    }
                }),
                named("y", move |w| {
                    let point = w.n(&m2);
                    w.token(".");
                    let component_span = w.token("y");
                    Expr {
                        span: point.span.to(component_span),
                        kind: ExprKind::Component {
                            point: Box::new(point),
                            component: Component::Axis(Axis::Y),
                            component_span,
                        },
                    }
                }),
                named("z", |w| {
                    let span = w.token("5cm");
                    Expr {
                        span,
                        kind: ExprKind::Length {
                            value: 5.0,
                            text: "5".into(),
                            unit: Unit::Cm,
                        },
                    }
                }),
            ],
        ),
        _ => {
            let first = w.call(
                "avg",
                vec![pos(move |w| w.n(&m1)), pos(move |w| w.n(&earlier))],
            );
            w.token(" else ");
            let fallback = w.n(&m2);
            Expr {
                span: first.span.to(fallback.span),
                kind: ExprKind::Else {
                    first: Box::new(first),
                    fallback: Box::new(fallback),
                },
            }
        }
    }
}

/// Limbs of 40-joint chains hang below earlier joints; depth stays small.
fn parent_of(i: usize) -> usize {
    if i % 40 == 1 {
        i / 40
    } else {
        i - 1
    }
}

fn write_joint(w: &mut Writer, i: usize, children: &[Vec<usize>], depth: usize) -> Joint {
    let indent = "    ".repeat(depth + 1);
    let keyword = w.token(&format!("{indent}joint "));
    let name = w.name(&joint_name(i));
    w.token(" = ");
    let rule = rule(w, i, if i == 0 { 0 } else { parent_of(i) });
    let mut nested = Vec::new();
    let kids = children.get(i).map(Vec::as_slice).unwrap_or(&[]);
    if !kids.is_empty() {
        w.token(" {\n");
        for &child in kids {
            nested.push(write_joint(w, child, children, depth + 1));
        }
        w.token(&format!("{indent}}}"));
    }
    w.token("\n");
    Joint {
        comments: vec![],
        docs: vec![],
        span: keyword.to(rule.span),
        name,
        rule,
        under: None,
        has_block: !nested.is_empty(),
        children: nested,
        closing_comments: vec![],
    }
}

/// A skeleton of `joints` joints on a marker set of 200 markers.
fn generate(joints: usize, file: FileId) -> (String, File) {
    let mut w = Writer {
        file,
        text: String::new(),
    };
    w.token("markerset gen {");
    let mut entries = Vec::new();
    for m in 0..MARKERS {
        w.token(" ");
        entries.push(MarkerEntry {
            comments: vec![],
            name: w.name(&format!("M{m}")),
            starts_line: false,
        });
    }
    w.token(" }\n\n");
    let set_name = Name {
        text: "gen".into(),
        span: Span::new(file, 10..13),
        quoted: false,
    };
    let set = MarkerSet {
        comments: vec![],
        docs: vec![],
        span: set_name.span,
        name: set_name,
        markers: entries,
        closing_comments: vec![],
    };
    w.token("skeleton ");
    let name = w.name("generated");
    w.token(" : ");
    let markerset = w.name("gen");
    w.token(" {\n    allow unpaired_joint\n");
    let allow = Statement::Allow {
        comments: vec![],
        lint: Name {
            text: "unpaired_joint".into(),
            span: Span::new(file, 0..0),
            quoted: false,
        },
        span: Span::new(file, 0..0),
    };
    let mut children = vec![Vec::new(); joints];
    for i in 1..joints {
        children[parent_of(i)].push(i);
    }
    let root = write_joint(&mut w, 0, &children, 0);
    w.token("}\n");
    let skeleton = Skeleton {
        comments: vec![],
        docs: vec![],
        span: name.span,
        name,
        markerset: Some(markerset),
        extends: None,
        body: vec![allow, Statement::Joint(root)],
        closing_comments: vec![],
    };
    let file = File {
        file,
        docs: vec![],
        items: vec![Item::MarkerSet(set), Item::Skeleton(skeleton)],
        trailing_comments: vec![],
    };
    (w.text, file)
}

fn best(mut run: impl FnMut() -> Option<Duration>) -> Option<Duration> {
    (0..RUNS)
        .map(|_| run())
        .collect::<Option<Vec<_>>>()?
        .into_iter()
        .min()
}

fn ms(d: Duration) -> String {
    format!("{:.2} ms", d.as_secs_f64() * 1000.0)
}

fn main() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let binary = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/release/skelc");
    let mut report = String::new();
    let mut figures: Vec<(usize, Duration, Option<Duration>, Option<Duration>)> = Vec::new();
    for joints in [10_000, 20_000] {
        let mut sources = SourceMap::new();
        let id = sources.add("generated.skel", String::new());
        let (text, tree) = generate(joints, id);
        let path = dir.join(format!("generated_{joints}.skel"));
        std::fs::write(&path, &text).expect("write the generated skeleton");

        // Resolution alone, on the tree built directly.
        let resolve_only = best(|| {
            let mut sources = SourceMap::new();
            sources.add("generated.skel", text.clone());
            let start = Instant::now();
            let (program, diagnostics) = resolve::resolve(&tree, &mut sources, &mut NoFiles);
            let elapsed = start.elapsed();
            assert!(
                diagnostics.iter().all(|d| !d.is_error()),
                "{}",
                diagnostics
                    .iter()
                    .map(|d| d.message.clone())
                    .collect::<Vec<_>>()
                    .join("\n")
            );
            assert_eq!(
                program.skeletons.first().map(|s| s.joints.len()),
                Some(joints)
            );
            Some(elapsed)
        });

        // Parse + resolve, when the parser reads the text.
        let parse_and_resolve = best(|| {
            let mut sources = SourceMap::new();
            let file = sources.add("generated.skel", text.clone());
            let start = Instant::now();
            let (ast, _) = skelc::syntax::parse(file, &text);
            let (program, _) = resolve::resolve(&ast, &mut sources, &mut NoFiles);
            let elapsed = start.elapsed();
            (program.skeletons.first().map(|s| s.joints.len()) == Some(joints)).then_some(elapsed)
        });

        // The binary, when it is built and `check` works.
        let binary_check = binary
            .exists()
            .then(|| {
                best(|| {
                    let start = Instant::now();
                    let status = std::process::Command::new(&binary)
                        .arg("check")
                        .arg(&path)
                        .output()
                        .ok()?;
                    let elapsed = start.elapsed();
                    status.status.success().then_some(elapsed)
                })
            })
            .flatten();
        figures.push((
            joints,
            resolve_only.unwrap_or_default(),
            parse_and_resolve,
            binary_check,
        ));
    }
    for (joints, resolve_only, parse_and_resolve, binary_check) in &figures {
        let _ = writeln!(
            report,
            "{joints} joints: resolve {}, parse+resolve {}, `skelc check` {}",
            ms(*resolve_only),
            parse_and_resolve.map_or("n/a (the parser does not read the text yet)".into(), ms),
            binary_check.map_or(
                "n/a (build with `cargo build --release`; needs a working `check`)".into(),
                ms
            )
        );
    }
    if let [(_, r10, p10, b10), (_, r20, p20, b20)] = figures.as_slice() {
        let ratio = |a: Duration, b: Duration| b.as_secs_f64() / a.as_secs_f64().max(1e-9);
        let _ = writeln!(report, "20k/10k ratio: resolve {:.2}", ratio(*r10, *r20));
        if let (Some(a), Some(b)) = (p10, p20) {
            let _ = writeln!(report, "20k/10k ratio: parse+resolve {:.2}", ratio(*a, *b));
        }
        if let (Some(a), Some(b)) = (b10, b20) {
            let _ = writeln!(report, "20k/10k ratio: skelc check {:.2}", ratio(*a, *b));
        }
    }
    print!("{report}");
}
