//! `skelc build --emit svg`: every picture is SVG that usvg parses (and
//! valid against the SVG 1.1 DTD, checked by `xmllint` where installed), the pictures rasterise with resvg
//! (text in the DejaVu Sans shipped in `tests/data/fonts/`, loaded
//! explicitly, no system fonts) with the bones inside the picture and the
//! left side drawn in its colour on the right of the midline in the front
//! view, whichever way the character faces in the lab; input names are
//! escaped; and `docs/pictures/` holds today's pictures of the std
//! skeletons (`SKELC_BLESS=1` rewrites them).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use resvg::tiny_skia;
use resvg::usvg;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const FONT: &str = "tests/data/fonts/DejaVuSans-subset.ttf";

/// The colours of the sides, as `skelc::emit::svg` draws them.
const LEFT: [u8; 3] = [0xd5, 0x5e, 0x00];
const RIGHT: [u8; 3] = [0x00, 0x72, 0xb2];

fn skelc(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(cwd)
        .env("NO_COLOR", "1")
        .output()
        .expect("skelc runs")
}

/// The SVG a build prints on stdout; panics unless it exits 0.
fn picture(cwd: &Path, args: &[&str]) -> String {
    let out = skelc(cwd, args);
    assert!(
        out.status.success(),
        "skelc {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("the SVG is UTF-8")
}

fn options() -> usvg::Options<'static> {
    let mut options = usvg::Options::default();
    let font = std::fs::read(Path::new(ROOT).join(FONT)).expect("the test font");
    let fonts = options.fontdb_mut();
    fonts.load_font_data(font);
    fonts.set_sans_serif_family("DejaVu Sans");
    options
}

/// The SVG 1.1 DTD of Debian's `w3c-sgml-lib` package.
const SVG11_DTD: &str = "/usr/share/xml/w3c-sgml-lib/schema/dtd/REC-SVG11-20110816/svg11.dtd";

/// Parses the SVG (usvg refuses what is not well-formed XML or not SVG),
/// and validates it against the SVG 1.1 DTD with xmllint where the
/// machine has both (`.ci/run` installs them and sets
/// `SKELC_REQUIRE_XMLLINT=1`, which makes their absence a failure).
fn parse(svg: &str) -> usvg::Tree {
    assert!(svg.starts_with(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\""
    ));
    let required = std::env::var_os("SKELC_REQUIRE_XMLLINT").is_some_and(|v| v == "1");
    let dtd = Path::new(SVG11_DTD).is_file();
    let spawned = Command::new("xmllint")
        .args(["--noout", "--nonet", "--dtdvalid", SVG11_DTD, "-"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn();
    match (spawned, dtd) {
        (Ok(mut child), true) => {
            use std::io::Write as _;
            child
                .stdin
                .take()
                .expect("a stdin")
                .write_all(svg.as_bytes())
                .expect("xmllint reads");
            let out = child.wait_with_output().expect("xmllint runs");
            assert!(
                out.status.success(),
                "xmllint: not valid SVG 1.1: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        (spawned, _) => {
            if let Ok(mut child) = spawned {
                let _ = child.kill();
                let _ = child.wait();
            }
            assert!(
                !required,
                "SKELC_REQUIRE_XMLLINT=1, but xmllint or the SVG 1.1 DTD ({SVG11_DTD}) is missing"
            );
        }
    }
    usvg::Tree::from_str(svg, &options()).expect("usvg parses the picture")
}

fn render(tree: &usvg::Tree, name: &str) -> tiny_skia::Pixmap {
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).expect("a pixmap");
    resvg::render(tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    // For a person to look at: target/tmp/svg/NAME.png.
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("svg");
    let _ = std::fs::create_dir_all(&dir);
    let _ = pixmap.save_png(dir.join(format!("{name}.png")));
    pixmap
}

fn bounds(tree: &usvg::Tree, id: &str) -> tiny_skia::Rect {
    tree.node_by_id(id)
        .unwrap_or_else(|| panic!("no node `{id}`"))
        .abs_stroke_bounding_box()
        .unwrap_or_else(|| panic!("`{id}` has no size"))
}

/// Pixels of `colour` (within a small distance, for antialiased edges)
/// inside `area`, counted left and right of the line x = `midline`.
fn count_sides(
    pixmap: &tiny_skia::Pixmap,
    area: tiny_skia::Rect,
    colour: [u8; 3],
    midline: f32,
) -> (usize, usize) {
    let (mut left, mut right) = (0, 0);
    let width = pixmap.width() as usize;
    for (index, pixel) in pixmap.pixels().iter().enumerate() {
        let (x, y) = ((index % width) as f32 + 0.5, (index / width) as f32 + 0.5);
        if !(area.left() <= x && x <= area.right() && area.top() <= y && y <= area.bottom()) {
            continue;
        }
        let c = pixel.demultiply();
        let near = [c.red(), c.green(), c.blue()]
            .iter()
            .zip(colour)
            .all(|(a, b)| a.abs_diff(b) <= 12)
            && c.alpha() > 240;
        if near {
            if x < midline {
                left += 1;
            } else {
                right += 1;
            }
        }
    }
    (left, right)
}

/// Checks the front view of pose `pose` in a rendered picture: bones and
/// joints inside the view's frame and the picture, the left side's colour
/// right of the midline, the right side's left of it: `ratio` times more
/// of each side's pixels on its own side than on the other (a walking
/// subject's foot may cross the midline).
fn check_front_view(
    tree: &usvg::Tree,
    pixmap: &tiny_skia::Pixmap,
    pose: usize,
    ratio: usize,
    what: &str,
) {
    let frame = bounds(tree, &format!("front-{pose}-frame"));
    let canvas =
        tiny_skia::Rect::from_xywh(0.0, 0.0, pixmap.width() as f32, pixmap.height() as f32)
            .expect("a canvas");
    for group in ["bones", "joints"] {
        let b = bounds(tree, &format!("front-{pose}-{group}"));
        for (inner, outer, name) in [(b, frame, "its view"), (b, canvas, "the picture")] {
            assert!(
                inner.left() >= outer.left()
                    && inner.right() <= outer.right()
                    && inner.top() >= outer.top()
                    && inner.bottom() <= outer.bottom(),
                "{what}: the {group} ({inner:?}) lie outside {name} ({outer:?})"
            );
        }
    }
    let midline = bounds(tree, &format!("front-{pose}-midline"));
    let x = (midline.left() + midline.right()) / 2.0;
    let (left_of, right_of) = count_sides(pixmap, frame, LEFT, x);
    assert!(
        right_of > 200 && left_of * ratio < right_of,
        "{what}: the left side's colour is drawn {left_of} px left and {right_of} px right of the midline"
    );
    let (left_of, right_of) = count_sides(pixmap, frame, RIGHT, x);
    assert!(
        left_of > 200 && right_of * ratio < left_of,
        "{what}: the right side's colour is drawn {left_of} px left and {right_of} px right of the midline"
    );
}

/// The std skeletons on their captures, as their examples build them:
/// (example folder, skeleton file, capture, pose options).
const STD: [(&str, &str, &str, &[&str]); 5] = [
    (
        "std-human",
        "human.skel",
        "nimble_WeirdFormatTests_markers.trc",
        &["--frame", "60"],
    ),
    (
        "std-human",
        "one_arm.skel",
        "nimble_WeirdFormatTests_markers.trc",
        &["--frame", "60"],
    ),
    (
        "std-gait2354",
        "human_gait2354.skel",
        "osm_Gait2354_subject01_walk1.trc",
        &["--frame", "41"],
    ),
    (
        "std-rajagopal",
        "human_rajagopal.skel",
        "osm_Rajagopal_motion_capture_walk.trc",
        &["--frame", "41"],
    ),
    (
        "std-pose2sim",
        "human_pose2sim.skel",
        "p2s_Standing_for_Scaling.trc",
        &["--mean", "1..25"],
    ),
];

fn std_args<'a>(
    file: &'a str,
    capture: &'a str,
    pose: &[&'a str],
    extra: &[&'a str],
) -> Vec<&'a str> {
    let mut args = vec!["build", file, "--trc", capture];
    args.extend_from_slice(pose);
    args.extend_from_slice(&["--emit", "svg"]);
    args.extend_from_slice(extra);
    args
}

/// Every std skeleton's picture, in every layout, parses, renders, is the
/// same twice, and has the left side on the right in the front view.
#[test]
fn std_pictures_are_svg_with_the_left_side_on_the_right() {
    for (folder, file, capture, pose) in STD {
        let cwd = Path::new(ROOT).join("examples").join(folder);
        for (layout, extra) in [
            ("plain", &[][..]),
            ("labels-top", &["--labels", "--views", "front,side,top"][..]),
            ("z-up-metres", &["--maya-up", "z", "--scene-unit", "m"][..]),
        ] {
            let args = std_args(file, capture, pose, extra);
            let svg = picture(&cwd, &args);
            assert_eq!(svg, picture(&cwd, &args), "{file}: not deterministic");
            let tree = parse(&svg);
            let name = format!("{}-{layout}", file.trim_end_matches(".skel"));
            let pixmap = render(&tree, &name);
            check_front_view(&tree, &pixmap, 1, 20, &name);
            // The caption's text was drawn with the shipped font.
            match tree.node_by_id("caption") {
                Some(usvg::Node::Text(text)) => {
                    assert!(
                        text.flattened()
                            .abs_bounding_box()
                            .map_or(0.0, |r| r.width())
                            > 100.0,
                        "{name}"
                    )
                }
                other => panic!("{name}: the caption is {other:?}"),
            }
            assert!(svg.contains(capture) && svg.contains(file));
            let full = layout == "labels-top";
            assert_eq!(svg.contains("-labels\""), full, "{name}");
            assert_eq!(svg.contains("id=\"top-1\""), full, "{name}");
            let unit = if layout == "z-up-metres" {
                " m</text>"
            } else {
                " cm</text>"
            };
            assert!(svg.contains(unit), "{name}: the scale bar is not in{unit}");
        }
    }
}

/// The std human's strip, in its example's folder: six poses.
const HUMAN_STRIP: &[&str] = &[
    "build",
    "human.skel",
    "--trc",
    "nimble_WeirdFormatTests_markers.trc",
    "--frame",
    "60",
    "--animate",
    "60..110",
    "--every",
    "10",
    "--emit",
    "svg",
];

/// A strip of the animated human: six poses, each with its front view
/// right way round, and the markers of each frame.
#[test]
fn a_strip_draws_every_nth_frame() {
    let cwd = Path::new(ROOT).join("examples/std-human");
    let svg = picture(&cwd, HUMAN_STRIP);
    let tree = parse(&svg);
    let pixmap = render(&tree, "human-strip");
    for pose in 1..=6 {
        check_front_view(&tree, &pixmap, pose, 2, &format!("strip pose {pose}"));
        assert!(tree.node_by_id(&format!("side-{pose}")).is_some());
    }
    assert!(tree.node_by_id("front-7").is_none());
    for frame in [60, 70, 80, 90, 100, 110] {
        assert!(svg.contains(&format!("frame {frame}<")), "frame {frame}");
    }
    assert!(svg.contains("frames 60 to 110, every 10 frames (6 poses)"));
    // Each frame's own markers: the head marker moves with the walk.
    let first_lfhd = marker_cross(&svg, "front-1", "LFHD");
    let last_lfhd = marker_cross(&svg, "front-6", "LFHD");
    assert_ne!(first_lfhd, last_lfhd);
}

/// The `d` of marker `name`'s cross in the view `id`.
fn marker_cross(svg: &str, id: &str, name: &str) -> String {
    let start = svg
        .find(&format!("<g id=\"{id}-markers\""))
        .expect("the markers");
    let view = &svg[start..];
    let end = view.find("</g>").expect("their end");
    view[..end]
        .lines()
        .find(|l| l.contains(&format!("<title>{name}</title>")))
        .unwrap_or_else(|| panic!("no marker {name} in {id}"))
        .to_string()
}

/// A small upright character facing +Z (its left on +X) in a Y-up
/// capture, turned by `turns` quarter turns about the vertical: the
/// picture is the same whichever way it faces in the lab.
fn turned_capture(turns: u32, file: &str, extra_marker: &str) -> String {
    // (marker, x, y, z): pelvis, chest, head; hips, knees, hands.
    let body = [
        ("PELV", 0.0, 1000.0, 0.0),
        ("CHST", 0.0, 1400.0, 0.0),
        ("HEAD", 0.0, 1700.0, 0.0),
        ("LHIP", 100.0, 950.0, 0.0),
        ("RHIP", -100.0, 950.0, 0.0),
        ("LKNE", 120.0, 500.0, 40.0),
        ("RKNE", -120.0, 500.0, 40.0),
        ("LHND", 600.0, 1400.0, 0.0),
        ("RHND", -600.0, 1400.0, 0.0),
    ];
    let turn = |x: f64, z: f64| {
        let (mut x, mut z) = (x, z);
        for _ in 0..turns {
            (x, z) = (z, -x);
        }
        (x, z)
    };
    let mut header = format!(
        "PathFileType\t4\t(X/Y/Z)\t{}\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n100\t100\t1\t{}\tmm\t100\t1\t1\nFrame#\tTime",
        file,
        body.len() + 1
    );
    let mut axes = String::from("\n\t");
    let mut row = String::from("\n1\t0");
    for (i, (name, x, y, z)) in body.iter().enumerate() {
        let (x, z) = turn(*x, *z);
        header.push_str(&format!("\t{name}\t\t"));
        axes.push_str(&format!("\tX{n}\tY{n}\tZ{n}", n = i + 1));
        row.push_str(&format!("\t{x}\t{y}\t{z}"));
    }
    // One more marker, with a name that is markup, used by no rule.
    header.push_str(&format!("\t{extra_marker}\t\t"));
    axes.push_str(&format!("\tX{n}\tY{n}\tZ{n}", n = body.len() + 1));
    row.push_str("\t0\t1200\t0");
    format!("{header}{axes}{row}\n")
}

const SMALL: &str = "skeleton small {
    joint root = PELV {
        joint chest = CHST {
            joint head = HEAD
            joint left_hand = LHND
            joint right_hand = RHND
        }
        joint left_hip = LHIP { joint left_knee = LKNE }
        joint right_hip = RHIP { joint right_knee = RKNE }
    }
}
";

fn sandbox(files: &[(&str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("a temporary folder");
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).expect("writes");
    }
    dir
}

#[test]
fn the_front_view_is_the_characters_whichever_way_it_faces() {
    let mut pictures = Vec::new();
    for turns in 0..4 {
        let trc = turned_capture(turns, "cap.trc", "STICK");
        let dir = sandbox(&[("small.skel", SMALL), ("cap.trc", &trc)]);
        let svg = picture(
            dir.path(),
            &["build", "small.skel", "--trc", "cap.trc", "--emit", "svg"],
        );
        let tree = parse(&svg);
        let pixmap = render(&tree, &format!("small-turned-{turns}"));
        check_front_view(&tree, &pixmap, 1, 20, &format!("{turns} quarter turns"));
        pictures.push(svg);
    }
    // The same picture, to the rounding of the last digit.
    let shape = |svg: &str| {
        svg.split(|c: char| !c.is_ascii_digit())
            .filter(|n| !n.is_empty())
            .count()
    };
    for svg in &pictures[1..] {
        assert_eq!(shape(svg), shape(&pictures[0]));
    }
}

/// Names from the inputs (a capture's file name, a marker's name) are
/// escaped: the picture stays well-formed and shows them as text.
#[test]
fn names_from_the_inputs_are_escaped() {
    let file = "cap&<b>'\".trc";
    let marker = "M<&>\"x'</title><script>";
    let trc = turned_capture(0, file, marker);
    let dir = sandbox(&[("small.skel", SMALL), (file, &trc)]);
    let svg = picture(
        dir.path(),
        &[
            "build",
            "small.skel",
            "--trc",
            file,
            "--emit",
            "svg",
            "--labels",
        ],
    );
    let tree = parse(&svg);
    assert!(svg.contains("cap&amp;&lt;b&gt;&apos;&quot;.trc"));
    assert!(svg.contains("<title>M&lt;&amp;&gt;&quot;x&apos;&lt;/title&gt;&lt;script&gt;</title>"));
    assert!(!svg.contains("<script"));
    assert!(!svg.contains("<b>"));
    match tree.node_by_id("caption") {
        Some(usvg::Node::Text(text)) => {
            let words: String = text.chunks().iter().map(|c| c.text()).collect();
            assert!(words.contains(file), "{words}");
        }
        other => panic!("the caption is {other:?}"),
    }
}

#[test]
fn the_pictures_options_need_a_picture_and_a_strip_its_animation() {
    let cwd = Path::new(ROOT).join("examples/std-human");
    let base = [
        "build",
        "human.skel",
        "--trc",
        "nimble_WeirdFormatTests_markers.trc",
    ];
    let cases: [(&[&str], &str); 4] = [
        (
            &["--labels"],
            "`--labels` is an option of the picture, `--emit svg`",
        ),
        (
            &["--views", "top"],
            "`--views` is an option of the picture, `--emit svg`",
        ),
        (
            &["--emit", "svg", "--every", "3"],
            "`--every` chooses the poses of an animated picture, so it needs `--animate`",
        ),
        (
            &["--emit", "svg", "--animate", "--every", "1"],
            "a strip of every 1 of 281 frames would draw 281 poses, and a picture holds at most 60",
        ),
    ];
    for (extra, message) in cases {
        let args: Vec<&str> = base.iter().chain(extra).copied().collect();
        let out = skelc(&cwd, &args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert!(out.stdout.is_empty());
    }
}

// ---- docs/pictures/ ------------------------------------------------------------

/// The pictures `docs/pictures.md` shows: (file in docs/pictures/, example
/// folder, build arguments), the same commands the page shows with `-o`.
fn doc_pictures() -> Vec<(&'static str, &'static str, Vec<&'static str>)> {
    let mut out = Vec::new();
    for (folder, file, capture, pose) in STD {
        let name: &'static str = match file {
            "human.skel" => "human.svg",
            "one_arm.skel" => "one_arm.svg",
            "human_gait2354.skel" => "human_gait2354.svg",
            "human_rajagopal.skel" => "human_rajagopal.svg",
            _ => "human_pose2sim.svg",
        };
        let extra: &[&str] = if file == "human.skel" {
            &["--labels", "--views", "front,side,top"]
        } else {
            &[]
        };
        out.push((name, folder, std_args(file, capture, pose, extra)));
    }
    out.push(("human_strip.svg", "std-human", HUMAN_STRIP.to_vec()));
    out
}

#[test]
fn docs_pictures_are_up_to_date() {
    let bless = std::env::var_os("SKELC_BLESS").is_some_and(|v| v == "1");
    let dir = PathBuf::from(ROOT).join("docs/pictures");
    let page = std::fs::read_to_string(Path::new(ROOT).join("docs/pictures.md"))
        .expect("docs/pictures.md");
    let mut stale = Vec::new();
    for (name, folder, args) in doc_pictures() {
        let cwd = Path::new(ROOT).join("examples").join(folder);
        let svg = picture(&cwd, &args);
        parse(&svg);
        // The page shows the picture and the command that draws it.
        assert!(
            page.contains(&format!("](pictures/{name})")),
            "the page does not show {name}"
        );
        let command = format!("$ skelc {} -o {name}", args.join(" "));
        assert!(
            page.contains(&command),
            "the page does not show `{command}`"
        );
        let path = dir.join(name);
        if std::fs::read_to_string(&path).ok().as_deref() != Some(svg.as_str()) {
            if bless {
                std::fs::create_dir_all(&dir).expect("docs/pictures/");
                std::fs::write(&path, &svg).expect("writes the picture");
            } else {
                stale.push(name);
            }
        }
    }
    assert!(
        stale.is_empty(),
        "docs/pictures/ is stale: {stale:?}; run `SKELC_BLESS=1 cargo test --test svg` and review the pictures"
    );
}
