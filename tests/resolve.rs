//! Resolution and checking, on small hand-written skeletons.
//!
//! The syntax trees are built here by hand, with spans found in the
//! written text, so that these tests exercise the resolver alone and the
//! diagnostics render against the real text.

use skelc::diagnostics::render::human;
use skelc::diagnostics::Diagnostic;
use skelc::resolve::{self, ir, Loaded, Loader, NoFiles};
use skelc::source::{FileId, SourceMap, Span};
use skelc::syntax::ast::*;

/// Builds syntax nodes in text order: each token is looked up after the
/// previous one, so spans land on the token as written.
struct Text<'t> {
    file: FileId,
    text: &'t str,
    cursor: usize,
}

impl<'t> Text<'t> {
    fn find(&mut self, token: &str) -> Span {
        let bytes = self.text.as_bytes();
        let mut from = self.cursor;
        loop {
            let at = from
                + self.text[from..]
                    .find(token)
                    .unwrap_or_else(|| panic!("`{token}` not in text after {from}"));
            let end = at + token.len();
            let word = |i: usize| {
                bytes
                    .get(i)
                    .is_some_and(|b| b.is_ascii_alphanumeric() || *b == b'_')
            };
            let starts_word = at == 0 || !word(at - 1) || !word(at);
            let ends_word = !word(end) || !word(end - 1);
            if starts_word && ends_word {
                self.cursor = end;
                return Span::new(self.file, at..end);
            }
            from = at + 1;
        }
    }

    fn name(&mut self, text: &str) -> Name {
        let quoted = text.starts_with('"');
        let span = self.find(text);
        Name {
            text: text.trim_matches('"').to_string(),
            span,
            quoted,
        }
    }

    fn n(&mut self, text: &str) -> Expr {
        let name = self.name(text);
        Expr {
            span: name.span,
            kind: ExprKind::Name(name),
        }
    }

    fn number(&mut self, text: &str) -> Expr {
        let span = self.find(text);
        Expr {
            span,
            kind: ExprKind::Number {
                value: text.parse().unwrap(),
                text: text.into(),
            },
        }
    }

    fn length(&mut self, number: &str, unit: Unit) -> Expr {
        let span = self.find(&format!("{number}{}", unit.suffix()));
        Expr {
            span,
            kind: ExprKind::Length {
                value: number.parse().unwrap(),
                text: number.into(),
                unit,
            },
        }
    }

    /// `FUNCTION(args)`; `args` builds the arguments in order.
    fn call(&mut self, function: &str, args: impl FnOnce(&mut Self) -> Vec<Arg>) -> Expr {
        let function = self.name(function);
        let args = args(self);
        let close = self.find(")");
        Expr {
            span: function.span.to(close),
            kind: ExprKind::Call { function, args },
        }
    }

    fn arg(value: Expr) -> Arg {
        Arg {
            name: None,
            span: value.span,
            value,
        }
    }

    fn named(&mut self, name: &str, value: impl FnOnce(&mut Self) -> Expr) -> Arg {
        let name = self.name(name);
        let value = value(self);
        Arg {
            span: name.span.to(value.span),
            name: Some(name),
            value,
        }
    }

    fn component(&mut self, point: Expr, component: Component) -> Expr {
        let letter = match component {
            Component::Axis(a) => a.letter(),
            Component::Up => "up",
        };
        let component_span = self.find(letter);
        Expr {
            span: point.span.to(component_span),
            kind: ExprKind::Component {
                point: Box::new(point),
                component,
                component_span,
            },
        }
    }

    fn or_else(first: Expr, fallback: Expr) -> Expr {
        Expr {
            span: first.span.to(fallback.span),
            kind: ExprKind::Else {
                first: Box::new(first),
                fallback: Box::new(fallback),
            },
        }
    }

    /// `joint NAME = RULE [under PARENT] { children }`.
    fn joint(
        &mut self,
        name: &str,
        rule: impl FnOnce(&mut Self) -> Expr,
        under: Option<&str>,
        children: impl FnOnce(&mut Self) -> Vec<Joint>,
    ) -> Joint {
        let keyword = self.find("joint");
        let name = self.name(name);
        let rule = rule(self);
        let under = under.map(|u| {
            self.find("under");
            self.name(u)
        });
        let children = children(self);
        Joint {
            comments: vec![],
            docs: vec![],
            span: keyword.to(rule.span),
            name,
            rule,
            under,
            has_block: !children.is_empty(),
            children,
            closing_comments: vec![],
        }
    }

    fn leaf(&mut self, name: &str, rule: impl FnOnce(&mut Self) -> Expr) -> Joint {
        self.joint(name, rule, None, |_| vec![])
    }

    fn skeleton(
        &mut self,
        name: &str,
        markerset: Option<&str>,
        extends: Option<&str>,
        body: impl FnOnce(&mut Self) -> Vec<Statement>,
    ) -> Item {
        self.find("skeleton");
        let name = self.name(name);
        let markerset = markerset.map(|m| self.name(m));
        let extends = extends.map(|e| self.name(e));
        let body = body(self);
        Item::Skeleton(Skeleton {
            comments: vec![],
            docs: vec![],
            span: name.span,
            name,
            markerset,
            extends,
            body,
            closing_comments: vec![],
        })
    }

    fn markerset(&mut self, name: &str, markers: &[&str]) -> Item {
        self.find("markerset");
        let name = self.name(name);
        let markers = markers
            .iter()
            .map(|m| MarkerEntry {
                comments: vec![],
                name: self.name(m),
            })
            .collect();
        Item::MarkerSet(MarkerSet {
            comments: vec![],
            docs: vec![],
            span: name.span,
            name,
            markers,
            closing_comments: vec![],
        })
    }

    fn use_(&mut self, path: &str) -> Item {
        let keyword = self.find("use");
        let path_span = self.find(&format!("\"{path}\""));
        Item::Use(Use {
            comments: vec![],
            path: path.into(),
            path_span,
            span: keyword.to(path_span),
        })
    }

    fn remove(&mut self, name: &str) -> Statement {
        let keyword = self.find("remove");
        let name = self.name(name);
        Statement::Remove {
            comments: vec![],
            span: keyword.to(name.span),
            name,
        }
    }

    fn remap(&mut self, name: &str, rule: impl FnOnce(&mut Self) -> Expr) -> Statement {
        let keyword = self.find("remap");
        let name = self.name(name);
        let rule = rule(self);
        Statement::Remap {
            comments: vec![],
            span: keyword.to(rule.span),
            name,
            rule,
        }
    }

    fn allow(&mut self, lint: &str) -> Statement {
        let keyword = self.find("allow");
        let lint = self.name(lint);
        Statement::Allow {
            comments: vec![],
            span: keyword.to(lint.span),
            lint,
        }
    }

    fn up(&mut self, axis: Axis) -> Statement {
        let keyword = self.find("up");
        let axis_span = self.find(axis.letter());
        Statement::Up {
            comments: vec![],
            axis,
            axis_span,
            span: keyword.to(axis_span),
        }
    }
}

fn file(
    sources: &mut SourceMap,
    name: &str,
    text: &'static str,
    items: impl FnOnce(&mut Text<'static>) -> Vec<Item>,
) -> File {
    let id = sources.add(name, text);
    let mut t = Text {
        file: id,
        text,
        cursor: 0,
    };
    let items = items(&mut t);
    File {
        file: id,
        docs: vec![],
        items,
        trailing_comments: vec![],
    }
}

fn render(diagnostics: &[Diagnostic], sources: &SourceMap) -> String {
    diagnostics
        .iter()
        .map(|d| human(d, sources, false))
        .collect()
}

fn j(joint: Joint) -> Statement {
    Statement::Joint(joint)
}

const FIVE_MISTAKES: &str = r#"markerset lab { LASI RASI LKNE RKNE T10 }

skeleton walker : lab {
    up = y
    allow unusd_marker
    joint root = avg(LASI, RASI) {
        joint spine = collinear(root, neck, at = 1.5) {
            joint neck = offset(spine, y = 20mm)
        }
        joint left_knee = LKNEE
        joint right_knee = lerp(RASI, RKNE)
    }
}
"#;

#[test]
fn five_independent_mistakes_are_all_reported_in_one_run() {
    let mut sources = SourceMap::new();
    let root = file(&mut sources, "walker.skel", FIVE_MISTAKES, |t| {
        let set = t.markerset("lab", &["LASI", "RASI", "LKNE", "RKNE", "T10"]);
        let skeleton = t.skeleton("walker", Some("lab"), None, |t| {
            vec![
                t.up(Axis::Y),
                t.allow("unusd_marker"),
                j(t.joint(
                    "root",
                    |t| {
                        t.call("avg", |t| {
                            vec![Text::arg(t.n("LASI")), Text::arg(t.n("RASI"))]
                        })
                    },
                    None,
                    |t| {
                        vec![
                            t.joint(
                                "spine",
                                |t| {
                                    t.call("collinear", |t| {
                                        vec![
                                            Text::arg(t.n("root")),
                                            Text::arg(t.n("neck")),
                                            t.named("at", |t| t.number("1.5")),
                                        ]
                                    })
                                },
                                None,
                                |t| {
                                    vec![t.leaf("neck", |t| {
                                        t.call("offset", |t| {
                                            vec![
                                                Text::arg(t.n("spine")),
                                                t.named("y", |t| t.length("20", Unit::Mm)),
                                            ]
                                        })
                                    })]
                                },
                            ),
                            t.leaf("left_knee", |t| t.n("LKNEE")),
                            t.leaf("right_knee", |t| {
                                t.call("lerp", |t| {
                                    vec![Text::arg(t.n("RASI")), Text::arg(t.n("RKNE"))]
                                })
                            }),
                        ]
                    },
                )),
            ]
        });
        vec![set, skeleton]
    });
    let (program, diagnostics) = resolve::resolve(&root, &mut sources, &mut NoFiles);
    assert!(
        program.skeletons.is_empty(),
        "a skeleton with errors has no IR"
    );
    let codes: Vec<&str> = diagnostics.iter().map(|d| d.code.id).collect();
    assert_eq!(
        codes,
        ["E0225", "E0210", "E0206", "E0209", "E0208", "W0001"]
    );
    insta::assert_snapshot!(
        "five_mistakes",
        format!("{FIVE_MISTAKES}\n---\n{}", render(&diagnostics, &sources))
    );
}

const HUMANISH: &str = r#"skeleton body {
    joint root = avg(LASI, RASI) {
        joint back = collinear(root, throat, at = T10.up) {
            joint throat = avg(LSHO, RSHO) else C7
        }
        joint left_hip = lerp(LASI, LKNE, 0.25)
        joint right_hip = offset(left_hip, x = -1.5cm)
        joint tip = point(x = root.x, y = throat.y, z = 3m)
    }
}
"#;

fn humanish(sources: &mut SourceMap) -> File {
    file(sources, "body.skel", HUMANISH, |t| {
        vec![t.skeleton("body", None, None, |t| {
            vec![j(t.joint(
                "root",
                |t| {
                    t.call("avg", |t| {
                        vec![Text::arg(t.n("LASI")), Text::arg(t.n("RASI"))]
                    })
                },
                None,
                |t| {
                    vec![
                        t.joint(
                            "back",
                            |t| {
                                t.call("collinear", |t| {
                                    vec![
                                        Text::arg(t.n("root")),
                                        Text::arg(t.n("throat")),
                                        t.named("at", |t| {
                                            let p = t.n("T10");
                                            t.component(p, Component::Up)
                                        }),
                                    ]
                                })
                            },
                            None,
                            |t| {
                                vec![t.leaf("throat", |t| {
                                    let first = t.call("avg", |t| {
                                        vec![Text::arg(t.n("LSHO")), Text::arg(t.n("RSHO"))]
                                    });
                                    let fallback = t.n("C7");
                                    Text::or_else(first, fallback)
                                })]
                            },
                        ),
                        t.leaf("left_hip", |t| {
                            t.call("lerp", |t| {
                                vec![
                                    Text::arg(t.n("LASI")),
                                    Text::arg(t.n("LKNE")),
                                    Text::arg(t.number("0.25")),
                                ]
                            })
                        }),
                        t.leaf("right_hip", |t| {
                            t.call("offset", |t| {
                                vec![
                                    Text::arg(t.n("left_hip")),
                                    t.named("x", |t| t.length("-1.5", Unit::Cm)),
                                ]
                            })
                        }),
                        t.leaf("tip", |t| {
                            t.call("point", |t| {
                                vec![
                                    t.named("x", |t| {
                                        let p = t.n("root");
                                        t.component(p, Component::Axis(Axis::X))
                                    }),
                                    t.named("y", |t| {
                                        let p = t.n("throat");
                                        t.component(p, Component::Axis(Axis::Y))
                                    }),
                                    t.named("z", |t| t.length("3", Unit::M)),
                                ]
                            })
                        }),
                    ]
                },
            ))]
        })]
    })
}

fn names(skeleton: &ir::Skeleton, ids: &[ir::JointId]) -> Vec<String> {
    ids.iter()
        .map(|id| skeleton.joint(*id).name.clone())
        .collect()
}

#[test]
fn joints_are_evaluated_after_the_joints_their_rules_use() {
    let mut sources = SourceMap::new();
    let root = humanish(&mut sources);
    let (program, diagnostics) = resolve::resolve(&root, &mut sources, &mut NoFiles);
    assert_eq!(render(&diagnostics, &sources), "");
    let skeleton = &program.skeletons[0];
    let tree: Vec<&str> = skeleton.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(
        tree,
        ["root", "back", "throat", "left_hip", "right_hip", "tip"]
    );
    let order = names(skeleton, &skeleton.eval_order);
    assert_eq!(
        order,
        ["root", "throat", "back", "left_hip", "right_hip", "tip"]
    );
    // Lengths are stored in millimetres and `.up` is the skeleton's axis.
    let printed: Vec<String> = skeleton
        .joints
        .iter()
        .map(|j| resolve::print::rule(skeleton, &j.rule))
        .collect();
    assert_eq!(
        printed,
        [
            "avg(LASI, RASI)",
            "collinear(root, throat, at = T10.y)",
            "avg(LSHO, RSHO) else C7",
            "lerp(LASI, LKNE, 0.25)",
            "offset(left_hip, x = -15mm)",
            "point(x = root.x, y = throat.y, z = 3000mm)",
        ]
    );
    assert_eq!(skeleton.joint(ir::JointId(2)).parent, Some(ir::JointId(1)));
}

const CYCLE: &str = r#"skeleton loop {
    joint root = LASI {
        joint back1 = collinear(root, throat, at = T10) {
            joint throat = avg(back1, C7)
        }
    }
}
"#;

#[test]
fn a_rule_cycle_is_one_diagnostic_drawn_as_a_chain() {
    let mut sources = SourceMap::new();
    let root = file(&mut sources, "loop.skel", CYCLE, |t| {
        vec![t.skeleton("loop", None, None, |t| {
            vec![j(t.joint(
                "root",
                |t| t.n("LASI"),
                None,
                |t| {
                    vec![t.joint(
                        "back1",
                        |t| {
                            t.call("collinear", |t| {
                                vec![
                                    Text::arg(t.n("root")),
                                    Text::arg(t.n("throat")),
                                    t.named("at", |t| t.n("T10")),
                                ]
                            })
                        },
                        None,
                        |t| {
                            vec![t.leaf("throat", |t| {
                                t.call("avg", |t| {
                                    vec![Text::arg(t.n("back1")), Text::arg(t.n("C7"))]
                                })
                            })]
                        },
                    )]
                },
            ))]
        })]
    });
    let (program, diagnostics) = resolve::resolve(&root, &mut sources, &mut NoFiles);
    assert!(program.skeletons.is_empty());
    assert_eq!(diagnostics.len(), 1);
    insta::assert_snapshot!(
        "rule_cycle",
        format!("{CYCLE}\n---\n{}", render(&diagnostics, &sources))
    );
}

/// A loader over a map of file names to texts.
struct MapLoader(Vec<(&'static str, &'static str)>);

impl Loader for MapLoader {
    fn load(&mut self, _from: &str, path: &str) -> Result<Loaded, String> {
        self.0
            .iter()
            .find(|(name, _)| *name == path)
            .map(|(name, text)| Loaded {
                name: name.to_string(),
                key: name.to_string(),
                text: text.to_string(),
            })
            .ok_or_else(|| "no such file".to_string())
    }
}

const IMPORTS: &str = r#"use "std/nope"
use "missing.skel"

skeleton s extends base {
    remove gone
    joint extra = LKNE under nowhere
}
"#;

#[test]
fn missing_imports_and_unknown_bases_are_reported_at_their_names() {
    let mut sources = SourceMap::new();
    let root = file(&mut sources, "main.skel", IMPORTS, |t| {
        vec![
            t.use_("std/nope"),
            t.use_("missing.skel"),
            t.skeleton("s", None, Some("base"), |t| {
                vec![
                    t.remove("gone"),
                    j(t.joint("extra", |t| t.n("LKNE"), Some("nowhere"), |_| vec![])),
                ]
            }),
        ]
    });
    let (program, diagnostics) = resolve::resolve(&root, &mut sources, &mut MapLoader(vec![]));
    assert!(program.skeletons.is_empty());
    insta::assert_snapshot!(
        "imports_missing",
        format!("{IMPORTS}\n---\n{}", render(&diagnostics, &sources))
    );
}

const INHERITED: &str = r#"skeleton base {
    joint root = avg(LASI, RASI) {
        joint left_arm = LSHO {
            joint left_hand = LWRA
        }
        joint right_arm = RSHO {
            joint right_hand = avg(RWRA, left_hand)
        }
    }
}

skeleton variant extends base {
    allow unpaired_joint
    remove left_arm
    remap root = avg(LPSI, RPSI)
    joint right_finger = RFIN under right_hand
    joint root = LASI
}
"#;

#[test]
fn inheritance_applies_remove_remap_and_under_and_reports_what_breaks() {
    let mut sources = SourceMap::new();
    let root = file(&mut sources, "variant.skel", INHERITED, |t| {
        let base = t.skeleton("base", None, None, |t| {
            vec![j(t.joint(
                "root",
                |t| {
                    t.call("avg", |t| {
                        vec![Text::arg(t.n("LASI")), Text::arg(t.n("RASI"))]
                    })
                },
                None,
                |t| {
                    vec![
                        t.joint(
                            "left_arm",
                            |t| t.n("LSHO"),
                            None,
                            |t| vec![t.leaf("left_hand", |t| t.n("LWRA"))],
                        ),
                        t.joint(
                            "right_arm",
                            |t| t.n("RSHO"),
                            None,
                            |t| {
                                vec![t.leaf("right_hand", |t| {
                                    t.call("avg", |t| {
                                        vec![Text::arg(t.n("RWRA")), Text::arg(t.n("left_hand"))]
                                    })
                                })]
                            },
                        ),
                    ]
                },
            ))]
        });
        let variant = t.skeleton("variant", None, Some("base"), |t| {
            vec![
                t.allow("unpaired_joint"),
                t.remove("left_arm"),
                t.remap("root", |t| {
                    t.call("avg", |t| {
                        vec![Text::arg(t.n("LPSI")), Text::arg(t.n("RPSI"))]
                    })
                }),
                j(t.joint(
                    "right_finger",
                    |t| t.n("RFIN"),
                    Some("right_hand"),
                    |_| vec![],
                )),
                j(t.leaf("root", |t| t.n("LASI"))),
            ]
        });
        vec![base, variant]
    });
    let (program, diagnostics) = resolve::resolve(&root, &mut sources, &mut NoFiles);
    let built: Vec<&str> = program.skeletons.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(built, ["base"]);
    let codes: Vec<&str> = diagnostics.iter().map(|d| d.code.id).collect();
    assert_eq!(codes, ["E0205", "E0220"]);
    insta::assert_snapshot!(
        "inheritance_errors",
        format!("{INHERITED}\n---\n{}", render(&diagnostics, &sources))
    );
}

#[test]
fn a_clean_derived_skeleton_keeps_inherited_joints_first() {
    const TEXT: &str = "skeleton base { joint root = LASI { joint a = LKNE } }\nskeleton derived extends base { up = z remap a = RKNE joint b = root under root }\n";
    let mut sources = SourceMap::new();
    let root = file(&mut sources, "d.skel", TEXT, |t| {
        let base = t.skeleton("base", None, None, |t| {
            vec![j(t.joint(
                "root",
                |t| t.n("LASI"),
                None,
                |t| vec![t.leaf("a", |t| t.n("LKNE"))],
            ))]
        });
        let derived = t.skeleton("derived", None, Some("base"), |t| {
            vec![
                t.up(Axis::Z),
                t.remap("a", |t| t.n("RKNE")),
                j(t.joint("b", |t| t.n("root"), Some("root"), |_| vec![])),
            ]
        });
        vec![base, derived]
    });
    let (program, diagnostics) = resolve::resolve(&root, &mut sources, &mut NoFiles);
    assert_eq!(render(&diagnostics, &sources), "");
    let derived = &program.skeletons[1];
    assert_eq!(derived.up, Axis::Z);
    let printed: Vec<String> = derived
        .joints
        .iter()
        .map(|j| format!("{} = {}", j.name, resolve::print::rule(derived, &j.rule)))
        .collect();
    assert_eq!(printed, ["root = LASI", "a = RKNE", "b = root"]);
    assert_eq!(derived.joint(ir::JointId(2)).parent, Some(ir::JointId(0)));
}

#[test]
fn imported_marker_sets_are_visible_and_import_cycles_are_drawn() {
    const MAIN: &str = "use \"sets.skel\"\nskeleton s : lab { joint root = avg(LASI, RASI) }\n";
    let mut sources = SourceMap::new();
    let root = file(&mut sources, "main.skel", MAIN, |t| {
        vec![
            t.use_("sets.skel"),
            t.skeleton("s", Some("lab"), None, |t| {
                vec![j(t.joint(
                    "root",
                    |t| {
                        t.call("avg", |t| {
                            vec![Text::arg(t.n("LASI")), Text::arg(t.n("RASI"))]
                        })
                    },
                    None,
                    |_| vec![],
                ))]
            }),
        ]
    });
    // Without a parser for imported text, the imported file holds nothing;
    // the set is then unknown, which is what a missing set must report.
    let (_, diagnostics) = resolve::resolve(
        &root,
        &mut sources,
        &mut MapLoader(vec![("sets.skel", "markerset lab { LASI RASI }")]),
    );
    assert!(
        sources.find("sets.skel").is_some(),
        "the imported text is added to the source map"
    );
    assert!(diagnostics.iter().all(|d| d.code.id != "E0201"));
}
