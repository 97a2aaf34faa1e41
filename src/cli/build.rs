//! `skelc build`: compile a skeleton and a capture to MEL (or JSON).

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use miette::miette;

use super::compile::compile_file_in;
use super::output::{check_output, Payload};
use super::template::{self, Template};
use super::{batch, LintArgs, Outcome};
use crate::capture::TrcHeader;
use crate::diagnostics::render::Format;
use crate::diagnostics::{codes, Diagnostic, LintLevels};
use crate::emit;
use crate::eval::{self, PoseChoice};
use crate::resolve::ir;
use crate::source::SourceMap;
use crate::syntax::ast::Unit;

#[derive(Debug, Args)]
pub struct BuildArgs {
    /// The skeleton: a .skel or .xml file.
    pub file: PathBuf,
    /// The marker captures (.trc or .c3d, recognised by their content):
    /// several (`--trc takes/*.trc`, or `--trc` again) build one output per
    /// capture, named by the template of `-o` (`out/{stem}.mel`); without
    /// it, `trc` of skelc.toml.
    #[arg(long, visible_alias = "capture", value_name = "CAPTURE", num_args = 1..)]
    pub trc: Vec<PathBuf>,
    /// The unit of a C3D capture that does not say (no POINT:UNITS).
    #[arg(long = "capture-unit", value_enum, value_name = "UNIT")]
    pub capture_unit: Option<SceneUnit>,
    /// Write the output here (atomically) instead of to stdout; a template
    /// with `{stem}` (the capture's name), `{skeleton}` and `{ext}` names one
    /// output per capture.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// The skeleton to build, when the file has several.
    #[arg(long, value_name = "NAME")]
    pub skeleton: Option<String>,
    /// The subject to build from a capture whose labels are
    /// `SUBJECT:MARKER` of several subjects; given again (`--subject A
    /// --subject B`), one skeleton per subject, named by `{subject}` in
    /// `-o`.
    #[arg(long, value_name = "NAME")]
    pub subject: Vec<String>,
    /// Pose from this frame (the Frame# as written in the capture).
    #[arg(long, value_name = "N", conflicts_with_all = ["time", "mean"], allow_negative_numbers = true)]
    pub frame: Option<i64>,
    /// Pose from the row nearest to this time (seconds).
    #[arg(long, value_name = "T", conflicts_with_all = ["frame", "mean"], allow_negative_numbers = true)]
    pub time: Option<f64>,
    /// Pose from each marker's mean over frames A..B (inclusive).
    #[arg(long, value_name = "A..B", conflicts_with_all = ["frame", "time"])]
    pub mean: Option<String>,
    /// Read an exact (0, 0, 0) marker as a position, not as a gap.
    #[arg(long = "keep-zeros", overrides_with = "no_keep_zeros")]
    pub keep_zeros: bool,
    /// Read an exact (0, 0, 0) marker as a gap even when skelc.toml says
    /// `keep-zeros = true`.
    #[arg(long = "no-keep-zeros", overrides_with = "keep_zeros")]
    pub no_keep_zeros: bool,
    /// What to write.
    #[arg(long, value_enum, default_value = "mel")]
    pub emit: Emit,
    /// Maya's scene unit [default: cm, or `scene-unit` of skelc.toml].
    #[arg(long = "scene-unit", value_enum)]
    pub scene_unit: Option<SceneUnit>,
    /// Maya's up axis [default: y, or `maya-up` of skelc.toml].
    #[arg(long = "maya-up", value_enum)]
    pub maya_up: Option<MayaUp>,
    /// The capture's vertical axis, over the skeleton's `up` [default: the
    /// skeleton's `up`, or `capture-up` of skelc.toml].
    #[arg(long = "capture-up", value_enum, value_name = "AXIS")]
    pub capture_up: Option<CaptureAxis>,
    /// Orient every joint: X toward its first child, Y toward its second
    /// (or the world up), written as each joint's jointOrient.
    #[arg(long, value_enum, value_name = "ORDER", num_args = 0..=1, default_missing_value = "xyz")]
    pub orient: Option<Orient>,
    /// Animate the skeleton with every frame of the capture, or with
    /// frames A..B (Frame#s, inclusive); the pose options choose the rest
    /// pose.
    #[arg(long, value_name = "A..B", num_args = 0..=1, default_missing_value = "")]
    pub animate: Option<String>,
    /// Take the rest pose of `--animate` from this static trial (the pose
    /// options then apply to it); the motion comes from `--trc`.
    #[arg(
        long = "rest-trc",
        visible_alias = "rest-capture",
        value_name = "CAPTURE",
        requires = "animate"
    )]
    pub rest_trc: Option<PathBuf>,
    /// Maya's frames per second for the keys of `--animate` [default: 24,
    /// or `fps` of skelc.toml].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub fps: Option<u32>,
    /// Each bone's rest length with `--animate`: the rest pose's, or the
    /// median over the animated frames (for markerless captures, whose
    /// static frames are noisy); the rest directions are the rest pose's.
    #[arg(
        long = "rest-lengths",
        value_enum,
        value_name = "FROM",
        requires = "animate"
    )]
    pub rest_lengths: Option<RestLengths>,
    /// Prefix every joint name (several characters in one scene); `chr:`
    /// puts the joints in the Maya namespace `chr` (nested: `a:b:`).
    #[arg(long, value_name = "P")]
    pub prefix: Option<String>,
    /// A rule table for XML joints without rules: FILE.skel[:SKELETON].
    #[arg(long, value_name = "FILE.skel[:SKELETON]")]
    pub rules: Option<String>,
    #[command(flatten)]
    pub place: super::place::PlaceArgs,
    #[command(flatten)]
    pub picture: super::picture::PictureArgs,
    #[command(flatten)]
    pub params: super::params::ParamArgs,
    #[command(flatten)]
    pub lints: LintArgs,
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value = "human")]
    pub format: Format,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Emit {
    Mel,
    Json,
    /// A BVH motion file (with `--animate`).
    Bvh,
    /// glTF 2.0: `.glb` binary when `-o` names one, else JSON (`.gltf`).
    Gltf,
    /// glTF 2.0, binary (`.glb`).
    Glb,
    /// A picture of the pose (with `--animate`, a strip of poses).
    Svg,
    /// OpenUSD text (UsdSkel): the skeleton and, with `--animate`, its
    /// motion.
    Usda,
}

impl Emit {
    /// The extension of the files it writes: `{ext}` of an `-o` template.
    pub fn extension(self) -> &'static str {
        match self {
            Emit::Mel => "mel",
            Emit::Json => "json",
            Emit::Bvh => "bvh",
            Emit::Gltf => "gltf",
            Emit::Glb => "glb",
            Emit::Svg => "svg",
            Emit::Usda => "usda",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SceneUnit {
    Mm,
    Cm,
    M,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MayaUp {
    Y,
    Z,
}

/// Where the rest pose's bone lengths come from (`--rest-lengths`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RestLengths {
    /// The rest pose's own.
    Pose,
    /// Each bone's median rule length over the animated frames.
    Median,
}

/// An axis of the capture (`--capture-up`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CaptureAxis {
    X,
    Y,
    Z,
}

impl CaptureAxis {
    pub(crate) fn axis(self) -> crate::syntax::ast::Axis {
        use crate::syntax::ast::Axis;
        match self {
            CaptureAxis::X => Axis::X,
            CaptureAxis::Y => Axis::Y,
            CaptureAxis::Z => Axis::Z,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Orient {
    Xyz,
}

impl SceneUnit {
    pub(crate) fn unit(self) -> Unit {
        match self {
            SceneUnit::Mm => Unit::Mm,
            SceneUnit::Cm => Unit::Cm,
            SceneUnit::M => Unit::M,
        }
    }
}

/// Parses `--mean A..B`. The error is a usage message.
fn parse_mean(text: &str) -> miette::Result<PoseChoice> {
    let parsed = text
        .split_once("..")
        .and_then(|(a, b)| Some((a.trim().parse::<i64>().ok()?, b.trim().parse::<i64>().ok()?)));
    match parsed {
        Some((first, last)) => Ok(PoseChoice::Mean { first, last }),
        None => Err(miette!(
            help = "write the range as two Frame#s, e.g. `--mean 1..100`",
            "`--mean {}` is not a frame range",
            text.escape_debug()
        )),
    }
}

/// Picks the skeleton to build: the only one, or `--skeleton NAME` (also
/// `skelc tree --skeleton NAME`, so that both say E0223 alike).
pub(super) fn choose_skeleton<'p>(
    program: &'p ir::Program,
    wanted: Option<&str>,
    file: &str,
) -> Result<&'p ir::Skeleton, Diagnostic> {
    let names: Vec<&str> = program.skeletons.iter().map(|s| s.name.as_str()).collect();
    // Called only on a file without errors: no skeleton means none is
    // written (a file of marker sets, an empty file).
    let listed = if names.is_empty() {
        format!("`{file}` defines no skeleton")
    } else {
        format!("`{file}` defines {}", crate::resolve::suggest::list(&names))
    };
    match wanted {
        Some(name) => program
            .skeletons
            .iter()
            .find(|s| s.name == name)
            .ok_or_else(|| {
                let close = crate::resolve::suggest::suggest(
                    name,
                    program.skeletons.iter().map(|s| s.name.as_str()),
                );
                let help = crate::resolve::suggest::did_you_mean(&close)
                    .unwrap_or_else(|| "pass one of those names to `--skeleton`".to_string());
                Diagnostic::new(
                    &codes::SKELETON_CHOICE,
                    format!("there is no skeleton `{name}` in `{file}`"),
                )
                .with_note(listed)
                .with_help(help)
            }),
        None => match program.skeletons.as_slice() {
            [only] => Ok(only),
            [] => Err(Diagnostic::new(
                &codes::SKELETON_CHOICE,
                format!("`{file}` defines no skeleton to build"),
            )
            .with_help("build a file that defines a skeleton (`skeleton NAME : SET { ... }`)")),
            several => Err(Diagnostic::new(
                &codes::SKELETON_CHOICE,
                format!(
                    "`{file}` has {} skeletons: which one to build is unclear",
                    several.len()
                ),
            )
            .with_note(listed)
            .with_help("pass `--skeleton NAME`")),
        },
    }
}

pub fn run(args: BuildArgs) -> miette::Result<Outcome> {
    let pose = match (args.frame, args.time, args.mean.as_deref()) {
        (Some(n), _, _) => PoseChoice::Frame(n),
        (_, Some(t), _) => {
            if !t.is_finite() {
                return Err(miette!(
                    help = "give the time of a row in seconds, e.g. `--time 1.5`",
                    "`--time {t}` is not a time in seconds"
                ));
            }
            PoseChoice::Time(t)
        }
        (_, _, Some(range)) => parse_mean(range)?,
        _ => PoseChoice::FirstComplete,
    };
    let prefix = args.prefix.clone().unwrap_or_default();
    for subject in args.subject.iter().map(Some).chain([None]) {
        crate::emit::names::check_prefix(&prefix_for(
            &prefix,
            &args.subject,
            subject.map(String::as_str),
        ))
        .map_err(|reason| {
            miette!(
                help = "e.g. `--prefix hero_`, or `--prefix chr:` for the Maya namespace `chr`",
                "{reason}"
            )
        })?;
    }
    let levels = args.lints.checked_levels()?;
    // The project file (skelc.toml) fills in what the flags leave out.
    let mut sources = SourceMap::new();
    let project = match super::project::for_file(&args.file, &mut sources) {
        Ok(project) => project,
        Err(problems) => return finish(&levels, args.format, problems, &sources, None),
    };
    let settings = super::project::BuildSettings::merge(&args, levels, project.as_ref())?;
    let levels = settings.levels.clone();
    let range = args
        .animate
        .as_deref()
        .map(super::animate::Range::parse)
        .transpose()?;
    args.picture
        .check(args.emit == Emit::Svg, range.is_some())?;
    super::place::check(&args.place, settings.maya_up)?;
    if args.emit == Emit::Bvh && range.is_none() {
        return Err(miette!(
            help = "add `--animate` (every frame) or `--animate A..B`",
            "`--emit bvh` writes a motion, so it needs `--animate`"
        ));
    }
    let gltf_form = match args.emit {
        Emit::Gltf | Emit::Glb => Some(super::gltf::form(
            args.emit == Emit::Glb,
            args.output.as_deref(),
        )?),
        _ => None,
    };
    if args.emit == Emit::Usda {
        super::usd::check_name(args.output.as_deref())?;
    }
    // The outputs' names, before anything is read: a wrong template or two
    // captures that would write the same file stop the run here.
    let template = args.output.as_deref().map(Template::parse).transpose()?;
    let ext = args.emit.extension();
    template::plan_outputs(
        template.as_ref(),
        &settings.trc,
        &args.subject,
        args.skeleton.as_deref(),
        ext,
    )?;
    // Opened first: a missing capture cannot run (exit 2) whatever the
    // skeleton holds. Each capture opens its files again when it is built.
    for capture in args.rest_trc.iter().chain(&settings.trc) {
        super::inputs::open_capture(capture)?;
    }
    let mut compiled = compile_file_in(&args.file, args.rules.as_deref(), sources)?;
    let mut diagnostics = std::mem::take(&mut compiled.diagnostics);
    let file_name = args.file.display().to_string();
    let skeleton = if diagnostics.iter().any(Diagnostic::is_error) {
        None
    } else {
        match choose_skeleton(&compiled.program, args.skeleton.as_deref(), &file_name) {
            Ok(s) => Some(s),
            Err(d) => {
                diagnostics.push(d);
                None
            }
        }
    };
    let skeleton_name = skeleton.map(|s| s.name.as_str());
    let outputs = template::plan_outputs(
        template.as_ref(),
        &settings.trc,
        &args.subject,
        skeleton_name,
        ext,
    )?;
    let takes = template::takes(&settings.trc, &args.subject);
    // An output named after a skeleton that could not be chosen is not
    // checked: the skeleton's problems are reported instead.
    let named = skeleton.is_some() || !template.as_ref().is_some_and(Template::names_skeleton);
    for output in outputs.iter().flatten().filter(|_| named) {
        let inputs = settings
            .trc
            .iter()
            .chain([&args.file])
            .chain(&args.rest_trc)
            .chain(&compiled.inputs);
        check_output(output, inputs)?;
    }
    let Some(skeleton) = skeleton else {
        return finish(&levels, args.format, diagnostics, &compiled.sources, None);
    };
    let params = {
        let inputs = super::params::read(&args.params, project.as_ref(), &mut compiled.sources)?;
        let gathered = inputs.values(&skeleton.params);
        diagnostics.extend(inputs.diagnostics.iter().cloned());
        diagnostics.extend(inputs.unknown_flags([skeleton]));
        diagnostics.extend(gathered.diagnostics);
        if diagnostics.iter().any(Diagnostic::is_error) {
            return finish(&levels, args.format, diagnostics, &compiled.sources, None);
        }
        if let Some(note) = gathered
            .unmeasured
            .filter(|_| !args.format.is_machine_readable())
        {
            eprintln!("{note}");
        }
        gathered.values
    };
    let plan = Plan {
        args: &args,
        skeleton,
        file_docs: &compiled.program.file_docs,
        pose,
        prefix,
        range,
        settings: &settings,
        gltf_form,
        progress: takes.len() == 1
            && !args.format.is_machine_readable()
            && std::io::IsTerminal::is_terminal(&std::io::stderr()),
        // A batch on several cores keeps them busy with its captures; a
        // capture's own threads would only share the cores with them.
        motion_threads: takes.len() == 1 || rayon::current_num_threads() < 2,
        params,
    };
    match (takes.as_slice(), outputs.as_slice()) {
        ([(capture, subject)], [path]) => {
            let built = build_capture(&plan, capture, *subject, path.as_deref(), compiled.sources);
            for message in &built.messages {
                eprintln!("{message}");
            }
            let bytes = built.output?;
            diagnostics.extend(built.diagnostics);
            finish(
                &levels,
                args.format,
                diagnostics,
                &built.sources,
                bytes.map(|bytes| (bytes, path.as_deref())),
            )
        }
        _ => {
            let jobs: Vec<Job<'_>> = takes
                .iter()
                .zip(&outputs)
                .filter_map(|(&(capture, subject), output)| {
                    Some(Job {
                        capture,
                        subject,
                        output: output.as_deref()?,
                    })
                })
                .collect();
            batch::run(&plan, &levels, diagnostics, &compiled.sources, &jobs)
        }
    }
}

/// One capture of a batch (and its subject, with `--subject`) and where
/// its output goes.
pub(super) struct Job<'a> {
    pub capture: &'a Path,
    pub subject: Option<&'a str>,
    pub output: &'a Path,
}

/// The joints' prefix of a build of `subject`: `--prefix` as given, or,
/// when several subjects are built, the prefix and the subject as a Maya
/// namespace of its own (`--prefix chr:` gives `chr:Anna:`), so that the
/// skeletons can share a scene.
fn prefix_for(prefix: &str, subjects: &[String], subject: Option<&str>) -> String {
    match subject {
        Some(subject) if subjects.len() > 1 && !prefix.is_empty() => {
            format!("{prefix}{subject}:")
        }
        _ => prefix.to_string(),
    }
}

/// What every capture of a build shares: the command line, the skeleton
/// (parsed and resolved once) and the options read from the arguments.
#[derive(Clone)]
pub(super) struct Plan<'a> {
    pub args: &'a BuildArgs,
    pub skeleton: &'a ir::Skeleton,
    pub file_docs: &'a [String],
    pub pose: PoseChoice,
    pub prefix: String,
    pub range: Option<super::animate::Range>,
    /// The flags merged with the project file's settings.
    pub settings: &'a super::project::BuildSettings,
    /// Which glTF form `--emit gltf|glb` writes.
    pub gltf_form: Option<crate::emit::gltf::Form>,
    /// Whether `--animate` may draw its own progress bar (one capture, on
    /// a terminal; a batch has one bar for all its captures).
    pub progress: bool,
    /// Whether `--animate` runs its pass on threads of its own (see
    /// `animate::motion`).
    pub motion_threads: bool,
    /// The skeleton's parameter values from the flags and files
    /// (`cli::params`).
    pub params: crate::eval::params::ParamValues,
}

/// One capture built.
pub(super) struct Built {
    /// Lines for people (`skelc: using frame 30 ...`), printed before the
    /// diagnostics; none in the machine formats.
    pub messages: Vec<String>,
    /// The problems of the capture and of the skeleton against it, before
    /// the lint levels.
    pub diagnostics: Vec<Diagnostic>,
    /// The skeleton's files and what the capture added.
    pub sources: SourceMap,
    /// The frames of the capture (the animated ones with `--animate`), when
    /// its header could be read.
    pub frames: Option<u64>,
    /// The output, `None` when a problem stopped the build; `Err` when the
    /// build could not run (an output that cannot be made). An animated
    /// MEL, BVH or JSON is a [`Payload::Spool`]: streamed into a temporary
    /// file beside the output (`None`: for stdout), which only
    /// [`Payload::write`] puts in place and dropping it removes.
    pub output: miette::Result<Option<Payload>>,
}

/// Builds one capture against the plan's skeleton: the capture's checks,
/// the pose, the animation when asked, and the output (bytes, or a
/// temporary file streamed beside `output`). Nothing is printed, and
/// nothing written where it would be seen, so that captures can be built
/// side by side.
pub(super) fn build_capture(
    plan: &Plan<'_>,
    capture: &Path,
    subject: Option<&str>,
    output: Option<&Path>,
    sources: SourceMap,
) -> Built {
    let mut built = Built {
        messages: Vec::new(),
        diagnostics: Vec::new(),
        sources,
        frames: None,
        output: Ok(None),
    };
    let plan = Plan {
        prefix: prefix_for(&plan.prefix, &plan.args.subject, subject),
        ..plan.clone()
    };
    built.output = build_into(&plan, capture, subject, output, &mut built);
    built
}

/// The steps of [`build_capture`]; `Ok(None)` when a problem (in
/// `built.diagnostics`) stopped the build.
fn build_into(
    plan: &Plan<'_>,
    capture: &Path,
    subject: Option<&str>,
    output: Option<&Path>,
    built: &mut Built,
) -> miette::Result<Option<Payload>> {
    let args = plan.args;
    let skeleton = plan.skeleton;
    let diagnostics = &mut built.diagnostics;
    let sources = &mut built.sources;
    // The first pass reads the rest pose: from the static trial of
    // `--rest-trc` when there is one.
    let rest_path = args.rest_trc.as_deref().unwrap_or(capture);
    let trc = super::inputs::open_capture(rest_path)?;
    let motion_trc = match &args.rest_trc {
        Some(_) => Some(super::inputs::open_capture(capture)?),
        None => None,
    };
    let settings = plan.settings;
    let trc_name = capture.display().to_string();
    let rest_name = rest_path.display().to_string();
    // With `--rest-trc`, the movement trial's header is checked first (its
    // own problems, the markers it lacks), then the static trial's markers.
    let mut motion_header = None;
    if let Some(motion_trc) = motion_trc {
        match super::inputs::read_capture_header(
            &trc_name,
            motion_trc,
            sources,
            args.capture_unit,
            subject,
        ) {
            Ok((reader, warnings)) => {
                built.frames = reader.header().declared_frames;
                diagnostics.extend(
                    warnings
                        .into_iter()
                        .filter(|d| !eval::allowed_by(skeleton, d)),
                );
                diagnostics.extend(eval::check_capture(skeleton, reader.header(), &plan.params));
                motion_header = Some(reader.header().clone());
            }
            Err(errors) => diagnostics.extend(errors),
        }
        if diagnostics.iter().any(Diagnostic::is_error) {
            return Ok(None);
        }
    }
    let machine = args.format.is_machine_readable();
    let reader = match super::inputs::read_capture_header(
        &rest_name,
        trc,
        sources,
        args.capture_unit,
        subject,
    ) {
        Ok((reader, warnings)) => {
            if args.rest_trc.is_none() {
                built.frames = reader.header().declared_frames;
            }
            if let (Some(subject), false) = (&reader.header().subject, machine) {
                built.messages.push(format!(
                        "skelc: using subject `{subject}` of `{rest_name}`: its labels `{subject}:NAME` are the markers `NAME`"
                    ));
            }
            // The capture's lints obey the skeleton's `allow`.
            diagnostics.extend(
                warnings
                    .into_iter()
                    .filter(|d| !eval::allowed_by(skeleton, d)),
            );
            reader.keep_zeros(settings.keep_zeros)
        }
        Err(errors) => {
            diagnostics.extend(errors);
            return Ok(None);
        }
    };
    let options = eval::Options {
        pose: plan.pose,
        scene_unit: settings.scene_unit,
        maya_up: settings.maya_up,
        capture_up: settings.capture_up,
    };
    let trc_header = reader.header().clone();
    if args.rest_trc.is_some() {
        if let Some(d) = super::animate::rest_capture_lacks(skeleton, &trc_header, &trc_name) {
            diagnostics.push(d);
            return Ok(None);
        }
    }
    let (posed, eval_diagnostics) =
        eval::evaluate(skeleton, reader, sources, &options, &plan.params);
    diagnostics.extend(eval_diagnostics);
    let Some(mut posed) = posed else {
        return Ok(None);
    };
    posed.file_docs = plan.file_docs.to_vec();
    if super::place::asked(&args.place) {
        if let Err(d) = super::place::place(&args.place, skeleton, &mut posed) {
            diagnostics.push(d);
            return Ok(None);
        }
    }
    if args.rest_trc.is_some() {
        // The motion's capture; the rest pose's is named beside it.
        posed.capture_file = trc_name.clone();
    }
    if let eval::Pose::Frame {
        chosen: eval::Chosen::FirstComplete | eval::Chosen::FirstPresent,
        ..
    } = posed.pose
    {
        // Only for people: a program reading a machine format on stderr
        // must find nothing else there (the pose is in the output too).
        if !machine {
            built
                .messages
                .push(format!("skelc: using {}", posed.pose.explain()));
        }
    }
    if let (Some(found), false) = (&posed.found_up, machine) {
        built
            .messages
            .push(format!("skelc: {}", found.explain(&posed.pose)));
    }

    let picture = super::picture::Capture {
        path: capture,
        unit: args.capture_unit,
        keep_zeros: settings.keep_zeros,
        subject,
    };
    // glTF and USD always hold the rest frames.
    let rest_frames = plan.gltf_form.is_some() || args.emit == Emit::Usda;
    if plan.range.is_none() && args.orient.is_none() && !rest_frames {
        return emit_static(plan, &posed, picture, diagnostics).map(|b| Some(Payload::Bytes(b)));
    }
    if let (Some(range), Some(RestLengths::Median)) = (plan.range, args.rest_lengths) {
        let again = super::inputs::open_capture(capture)?;
        // The motion pass reports the header's problems.
        let mut scratch = SourceMap::new();
        if let Ok((reader, _)) = super::inputs::read_capture_header(
            &trc_name,
            again,
            &mut scratch,
            args.capture_unit,
            subject,
        ) {
            let reader = reader.keep_zeros(settings.keep_zeros);
            super::animate::median_rest_lengths(skeleton, &mut posed, reader, range);
        }
    }
    let (rig, rest, warnings) = super::animate::rest_frames(skeleton, &posed, &trc_header);
    diagnostics.extend(warnings);
    let rest = match rest {
        Ok(rest) => rest,
        Err(errors) => {
            diagnostics.extend(errors);
            return Ok(None);
        }
    };
    let header = motion_header.as_ref().unwrap_or(&trc_header);
    let animation = emit::animation::Animation {
        rig: &rig,
        rest: &rest,
        rest_capture: args.rest_trc.is_some().then_some(rest_name.as_str()),
        animated: plan.range.is_some(),
        fps: settings.fps,
        rate: header.data_rate,
    };
    let Some(range) = plan.range else {
        // `--orient` (or glTF) without a motion.
        return emit_oriented(plan, &posed, &animation, header, picture, diagnostics)
            .map(|bytes| bytes.map(Payload::Bytes));
    };
    // The gaps are reported over the animated frames instead of the frames
    // read to reach the rest pose.
    diagnostics.retain(|d| d.code != &codes::MARKER_GAP);
    let again = super::inputs::open_capture(capture)?;
    let reader = match super::inputs::read_capture_header(
        &trc_name,
        again,
        sources,
        args.capture_unit,
        subject,
    ) {
        // The header's warnings were reported by the first pass (or, with
        // `--rest-trc`, before it).
        Ok((reader, _)) => reader.keep_zeros(settings.keep_zeros),
        Err(errors) => {
            diagnostics.extend(errors);
            return Ok(None);
        }
    };
    let animation = emit::animation::Animation {
        rate: reader.header().data_rate,
        ..animation
    };
    // The motion goes frame by frame to the output's sink: streamed into a
    // temporary file (MEL, BVH, JSON), or collected compactly for an
    // output that needs every frame before it can write (glTF's keys, a
    // strip's drawn poses).
    // The frames the capture says the animated range holds (BVH writes the
    // count before them).
    let declared = match range {
        super::animate::Range::All => reader.header().declared_frames,
        super::animate::Range::Frames { first, last } => u64::try_from(last - first + 1).ok(),
    };
    let mut sink = Sink::new(plan, &posed, &animation, output, declared)?;
    let result = super::animate::motion(
        skeleton,
        &rig,
        &rest,
        &posed,
        reader,
        sources,
        range,
        plan.progress,
        plan.motion_threads,
        sink.as_dyn(),
    );
    for lint in result.capture_lints {
        let known = diagnostics
            .iter()
            .any(|d| d.code == lint.code && d.message == lint.message);
        if !known {
            diagnostics.push(lint);
        }
    }
    diagnostics.extend(result.diagnostics);
    if let Some(reason) = result.failure {
        return Err(miette!("cannot write the output: {reason}"));
    }
    let Some(summary) = result.summary else {
        return Ok(None);
    };
    built.frames = Some(summary.frames);
    let payload = match sink {
        Sink::Stream(writer, spool) => {
            drop(writer);
            Payload::Spool(spool)
        }
        Sink::Gltf(keys, form) => {
            let Some(bytes) = super::gltf::build(
                skeleton,
                &posed,
                &plan.prefix,
                &animation,
                Some(keys.into_keys()),
                header,
                form,
                diagnostics,
            )
            .map_err(|reason| miette!("cannot write the output: {reason}"))?
            else {
                return Ok(None);
            };
            Payload::Bytes(bytes)
        }
        Sink::Usd(writer, spool) => {
            if let Some(problem) = writer.not_increasing() {
                diagnostics.push(super::animate::times_not_increasing(
                    header,
                    &problem,
                    super::animate::KeyKind::UsdTimeCodes,
                ));
                return Ok(None);
            }
            drop(writer);
            Payload::Spool(spool)
        }
        Sink::Strip(strip) => {
            let poses = strip.into_poses()?;
            let (text, warnings) =
                super::picture::strip(&plan.args.picture, skeleton, &posed, poses, picture)?;
            diagnostics.extend(warnings);
            Payload::Bytes(text.into_bytes())
        }
    };
    if !machine {
        built
            .messages
            .push(super::animate::summary(&posed, &summary));
    }
    Ok(Some(payload))
}

/// Where an animated build's motion goes.
enum Sink<'a> {
    /// MEL, BVH or JSON, written as the frames come into the spool's
    /// temporary file (the writer borrows the spool's file).
    Stream(
        Box<dyn emit::animation::MotionSink + Send + 'a>,
        super::output::Spool,
    ),
    /// glTF's float32 keys, and the form to write.
    Gltf(emit::gltf::KeySink<'a>, emit::gltf::Form),
    /// A USD layer, written as the frames come into the spool's temporary
    /// file (its translations through a second one), which can refuse the
    /// capture's times.
    Usd(
        Box<emit::usd::UsdWriter<super::output::WriteBack, std::fs::File>>,
        super::output::Spool,
    ),
    /// The drawn poses of an SVG strip.
    Strip(super::picture::StripSink),
}

impl<'a> Sink<'a> {
    fn new(
        plan: &Plan<'_>,
        posed: &eval::PosedSkeleton,
        animation: &emit::animation::Animation<'a>,
        output: Option<&Path>,
        declared: Option<u64>,
    ) -> miette::Result<Sink<'a>> {
        let stream = match (plan.args.emit, plan.gltf_form) {
            (Emit::Gltf | Emit::Glb, Some(form)) => {
                return Ok(Sink::Gltf(
                    emit::gltf::KeySink::new(animation, emit::gltf::Space::of(posed)),
                    form,
                ));
            }
            (Emit::Svg, _) => {
                return Ok(Sink::Strip(super::picture::StripSink::new(
                    posed.joints.len(),
                    plan.args.picture.every,
                )?));
            }
            (Emit::Usda, _) => {
                let spool = super::output::Spool::new(output)?;
                let writer = emit::usd::UsdWriter::new(
                    posed,
                    &plan.prefix,
                    animation,
                    spool.file()?,
                    spool.scratch()?,
                )
                .map_err(|reason| miette!("cannot write the output: {reason}"))?;
                return Ok(Sink::Usd(Box::new(writer), spool));
            }
            (Emit::Mel, _) => super::animate::Output::Mel,
            (Emit::Bvh, _) => super::animate::Output::Bvh,
            (Emit::Json | Emit::Gltf | Emit::Glb, _) => super::animate::Output::Json,
        };
        let spool = super::output::Spool::new(output)?;
        let scratch = spool.scratch()?;
        let writer = super::animate::sink(
            stream,
            posed,
            &plan.prefix,
            animation,
            spool.file()?,
            scratch,
            declared,
        )
        .map_err(|reason| miette!("cannot write the output: {reason}"))?;
        Ok(Sink::Stream(writer, spool))
    }

    fn as_dyn(&mut self) -> &mut (dyn emit::animation::MotionSink + Send) {
        match self {
            Sink::Stream(writer, _) => &mut **writer,
            Sink::Gltf(keys, _) => keys,
            Sink::Usd(writer, _) => &mut **writer,
            Sink::Strip(strip) => strip,
        }
    }
}

/// The output of a build without `--animate` or `--orient`.
fn emit_static(
    plan: &Plan<'_>,
    posed: &eval::PosedSkeleton,
    capture: super::picture::Capture<'_>,
    diagnostics: &mut Vec<Diagnostic>,
) -> miette::Result<Vec<u8>> {
    let prefix = plan.prefix.clone();
    match plan.args.emit {
        Emit::Mel => emit::mel::mel(
            posed,
            &emit::mel::MelOptions {
                prefix,
                orient_xyz: false,
            },
        ),
        Emit::Json | Emit::Bvh | Emit::Gltf | Emit::Glb | Emit::Usda => {
            emit::json::json(posed, &prefix)
        }
        Emit::Svg => {
            let (text, warnings) =
                super::picture::still(&plan.args.picture, plan.skeleton, posed, capture)?;
            diagnostics.extend(warnings);
            Ok(text)
        }
    }
    .map(String::into_bytes)
    .map_err(|reason| miette!("cannot write the output: {reason}"))
}

/// The output of a build with rest frames but no motion (`--orient`, a
/// static glTF); `None` when a problem (in `diagnostics`) stopped it.
fn emit_oriented(
    plan: &Plan<'_>,
    posed: &eval::PosedSkeleton,
    animation: &emit::animation::Animation<'_>,
    header: &TrcHeader,
    capture: super::picture::Capture<'_>,
    diagnostics: &mut Vec<Diagnostic>,
) -> miette::Result<Option<Vec<u8>>> {
    let prefix = &plan.prefix;
    // The rest frames replace Maya's own `joint -e -oj` orientation:
    // `mel_animated` writes jointOrient and ignores `orient_xyz`.
    let options = emit::mel::MelOptions {
        prefix: prefix.clone(),
        orient_xyz: false,
    };
    let skeleton = plan.skeleton;
    match (plan.args.emit, plan.gltf_form) {
        (Emit::Gltf | Emit::Glb, Some(form)) => {
            return super::gltf::build(
                skeleton,
                posed,
                prefix,
                animation,
                None,
                header,
                form,
                diagnostics,
            )
            .map_err(|reason| miette!("cannot write the output: {reason}"));
        }
        (Emit::Svg, _) => super::picture::still(&plan.args.picture, skeleton, posed, capture).map(
            |(text, warnings)| {
                diagnostics.extend(warnings);
                text
            },
        ),
        (Emit::Mel, _) => wrap(emit::mel::mel_animated(posed, &options, animation)),
        (Emit::Usda, _) => wrap(emit::usd::usda(posed, prefix, animation)),
        (Emit::Json | Emit::Bvh | Emit::Gltf | Emit::Glb, _) => {
            wrap(emit::json::json(posed, prefix))
        }
    }
    .map(|text| Some(text.into_bytes()))
}

/// An emitter's failure (an output too large, a name it cannot write) as
/// the build's error.
fn wrap(text: Result<String, String>) -> miette::Result<String> {
    text.map_err(|reason| miette!("cannot write the output: {reason}"))
}

/// Applies the lint levels, reports in `format` on stderr (stdout carries
/// the MEL or JSON output), and writes the output when nothing failed.
fn finish(
    levels: &LintLevels,
    format: Format,
    diagnostics: Vec<Diagnostic>,
    sources: &SourceMap,
    output: Option<(Payload, Option<&Path>)>,
) -> miette::Result<Outcome> {
    let diagnostics = levels.apply(diagnostics);
    let tally = super::print_diagnostics_on(super::Stream::Stderr, format, &diagnostics, sources);
    if tally.errors > 0 {
        return Ok(Outcome::ProblemsFound);
    }
    match output {
        Some((payload, path)) => payload.write(path)?,
        None => return Ok(Outcome::ProblemsFound),
    }
    Ok(Outcome::Success)
}
