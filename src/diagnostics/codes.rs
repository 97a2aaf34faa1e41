//! The registry of every diagnostic code, in one place and sorted.
//!
//! `E` codes are errors, `W` codes are warnings (lints, which have a name
//! that `allow NAME`, `--allow NAME` and `--deny warnings` refer to).
//! `skelc explain CODE`, the SARIF rules and `docs/diagnostics.md` all come
//! from this table. Ranges by stage: E00xx input text and limits, E01xx
//! syntax, E02xx resolution and checking, E03xx capture, E04xx evaluation,
//! E05xx XML, E06xx output, E07xx the project file, E08xx glTF, SVG and
//! USD output; W00xx static lints, W03xx capture lints, W04xx runtime lints,
//! W05xx XML lints, W06xx batch lints, W08xx glTF and SVG lints.

use super::Severity;

/// One registered diagnostic code.
#[derive(Debug, PartialEq, Eq)]
pub struct Code {
    /// `E0201`, `W0001`, ...
    pub id: &'static str,
    /// A stable snake_case name; for lints it is the name `allow` takes.
    pub name: &'static str,
    pub severity: Severity,
    /// Set on warnings that can be allowed by name.
    pub lint: Option<Lint>,
    /// One line: what the problem is.
    pub summary: &'static str,
    /// The long explanation `skelc explain` prints: what it means, why it
    /// matters, an example, and the fix.
    pub explanation: &'static str,
}

/// Marks a code as an allowable lint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Lint {
    pub name: &'static str,
}

macro_rules! registry {
    ($( $konst:ident = $id:literal $name:literal $kind:ident, $summary:literal, $explanation:expr; )*) => {
        $(
            #[doc = $summary]
            pub static $konst: Code = Code {
                id: $id,
                name: $name,
                severity: registry!(@severity $kind),
                lint: registry!(@lint $kind $name),
                summary: $summary,
                explanation: $explanation,
            };
        )*
        /// Every code, sorted by id.
        pub static ALL: &[&Code] = &[ $( &$konst ),* ];
    };
    (@severity error) => { Severity::Error };
    (@severity lint) => { Severity::Warning };
    (@severity warning) => { Severity::Warning };
    (@lint error $name:literal) => { None };
    (@lint warning $name:literal) => { None };
    (@lint lint $name:literal) => { Some(Lint { name: $name }) };
}

/// Looks a code up by id (`E0201`, case-insensitive) or by name
/// (`unknown_name`).
pub fn lookup(query: &str) -> Option<&'static Code> {
    ALL.iter()
        .copied()
        .find(|c| c.id.eq_ignore_ascii_case(query) || c.name == query)
}

/// Looks a lint up by its name.
pub fn lint_named(name: &str) -> Option<&'static Code> {
    ALL.iter()
        .copied()
        .find(|c| c.lint.is_some_and(|l| l.name == name))
}

registry! {
    // ---- E00xx: input text and limits ------------------------------------
    INVALID_UTF8 = "E0001" "invalid_utf8" error,
        "the file is not valid UTF-8",
        "The file contains bytes that are not valid UTF-8. skelc reads `.skel`, `.xml` and `.trc` files as UTF-8 text (ASCII is valid UTF-8).\n\nThe diagnostic gives the byte offset of the first invalid byte. Files saved by some Windows tools are in Windows-1252 or UTF-16. (In an OpenSim model, such bytes in free text only, such as `<publications>`, are read as Windows-1252 with the warning W0530.)\n\nFix: re-save the file as UTF-8.";
    FILE_TOO_LARGE = "E0002" "file_too_large" error,
        "the file is larger than skelc accepts for its kind",
        "skelc refuses `.skel` and `.xml` files above a fixed size limit so that a wrong or hostile input cannot exhaust memory. Captures (`.trc`) are streamed and have no such limit.\n\nFix: check that the right file was passed; skeleton definitions are small.";
    NESTING_TOO_DEEP = "E0003" "nesting_too_deep" error,
        "joint blocks or XML elements are nested too deeply",
        "skelc limits how deeply joint blocks (in `.skel`), elements (in XML) and calls inside one rule may nest. Real skeletons are a few dozen levels deep at most; a much deeper file is almost certainly generated wrongly or hostile, and walking it could overflow the stack.\n\nExample: a generator that opened a block per frame instead of per joint:\n\n    joint a = LASI { joint a = LASI { joint a = LASI { ...\n\nFix: flatten the hierarchy, split a deeply nested rule over several joints, or check the generator that wrote the file.";
    NAME_TOO_LONG = "E0004" "name_too_long" error,
        "a name is longer than skelc accepts",
        "Joint, marker and skeleton names are limited in length. Maya itself handles long names badly, and a name of many kilobytes is a sign of a broken file.\n\nFix: use a shorter name.";
    TOO_MANY_ITEMS = "E0005" "too_many_items" error,
        "the file declares more joints, markers or items than skelc accepts",
        "skelc limits the number of nodes in an XML file and of markers a capture header names, so that a hostile input cannot exhaust memory. The limits are far above any real skeleton or capture; the message gives the limit.\n\nExample: a `.trc` whose marker line repeats the same names over and over after a broken export.\n\nFix: check that the right file was passed, and re-export it from the tool that wrote it.";
    NUL_BYTE = "E0006" "nul_byte" error,
        "the file contains a NUL byte",
        "A NUL byte (0x00) never belongs in a text file; it usually means the file is binary, UTF-16 encoded, or corrupted.\n\nFix: re-save the file as UTF-8 text.";
    LINE_TOO_LONG = "E0007" "line_too_long" error,
        "a line is longer than skelc reads",
        "skelc reads captures line by line and keeps at most 16 MiB of one line (a row of the most markers a capture may name is about 6 MB). A longer line is a file that is not a TRC (a binary file, a capture whose line ends were lost) or a hostile one, and keeping it would let one line take memory without bound.\n\nExample: a 1 GB file with no line end.\n\nFix: check that the file is a TRC capture with one frame per line; re-export it if its line ends were lost.";

    // ---- E01xx: syntax -----------------------------------------------------
    SYNTAX_ERROR = "E0101" "syntax_error" error,
        "the text does not follow the `.skel` grammar",
        "The parser expected something else at this place. The message says what was expected and what was found.\n\nExample:\n\n    joint knee = {\n\nFix: write the missing piece (here a rule after `=`, such as `LKNE`).";
    INVALID_NUMBER = "E0102" "invalid_number" error,
        "a number literal is out of range",
        "A number in a `.skel` file must be finite: `1e999` overflows to infinity and is refused.\n\nFix: write the number in range.";
    UNKNOWN_UNIT = "E0103" "unknown_unit" error,
        "a length has a unit skelc does not know",
        "Lengths take the suffix `mm`, `cm` or `m` (`-20mm`, `1.5cm`).\n\nFix: use one of those units.";

    // ---- E02xx: resolution and checking -----------------------------------
    UNRESOLVED_IMPORT = "E0201" "unresolved_import" error,
        "a `use` names a file that does not exist",
        "`use \"std/NAME\"` loads a skeleton file shipped inside skelc (`std/cgm`, `std/human`, `std/markersets`, `std/opensim_gait`, `std/pose2sim`, `std/rajagopal`); any other path is relative to the importing file. The named file could not be found or read, and what it would define is missing for the rest of the file.\n\nExample:\n\n    use \"std/marker_sets\"\n\nFix: correct the path (here `std/markersets`; skelc suggests close std names), or create the file beside the importing one.";
    IMPORT_CYCLE = "E0202" "import_cycle" error,
        "files import each other in a cycle",
        "A file imports itself through a chain of `use` items (`a.skel -> b.skel -> a.skel`); the chain is drawn in the message, with a label on every `use` in it. Imports must form a tree, so that each file's definitions come from one place.\n\nExample: `a.skel` has `use \"b.skel\"` and `b.skel` has `use \"a.skel\"`.\n\nFix: move the shared definitions into a third file that both import.";
    UNKNOWN_MARKERSET = "E0203" "unknown_markerset" error,
        "a skeleton names a marker set that is not defined",
        "`skeleton NAME : SET` requires a `markerset SET` in this file or in a file it imports (imports are transitive). Without the set, the skeleton's rules cannot be checked against the capture protocol.\n\nExample:\n\n    skeleton s : vicon { joint root = avg(LASI, RASI) }\n\nFix: define `markerset vicon { ... }`, import the file that defines it (`use \"std/markersets\"` for `plug_in_gait`), or correct the name.";
    UNKNOWN_BASE = "E0204" "unknown_base_skeleton" error,
        "a skeleton extends a skeleton that is not defined",
        "`skeleton NAME extends BASE` requires a skeleton BASE in this file or in a file it imports (imports are transitive). Nothing can be inherited from a skeleton that does not exist.\n\nExample:\n\n    skeleton mine extends humn { remove left_hand }\n\nFix: define or import BASE (`use \"std/human\"` for `human`), or correct the name.";
    DUPLICATE_JOINT = "E0205" "duplicate_joint" error,
        "two joints have the same name",
        "Joint names must be unique within a skeleton, inherited joints included, because rules and Maya address joints by name. The labels show where the name was first defined and where it was defined again.\n\nExample:\n\n    joint knee = LKNE\n    joint knee = RKNE\n\nFix: rename one of them (`left_knee`, `right_knee`); to change an inherited joint's rule, use `remap`.";
    UNKNOWN_NAME = "E0206" "unknown_name" error,
        "a rule names something that is neither a joint nor a marker",
        "In a skeleton with a marker set, every name in a rule must be a joint of the skeleton or a marker of the set; anything else cannot be placed.\n\nExample:\n\n    skeleton s : plug_in_gait { joint root = avg(LASI, RAIS) }\n\nFix: correct the spelling (skelc suggests close names, here `RASI`), or add the marker to the set.";
    AMBIGUOUS_NAME = "E0207" "ambiguous_name" error,
        "a name is both a joint and a marker",
        "A rule names something that is both a joint of the skeleton and a marker of its set, so it cannot tell whether it means the joint's position or the marker's.\n\nExample:\n\n    markerset m { LKNE }\n    skeleton s : m { joint LKNE = LKNE }\n\nFix: rename the joint (joints are usually named in words, `left_knee`).";
    RULE_CYCLE = "E0208" "rule_cycle" error,
        "joint rules depend on each other in a cycle",
        "A joint's rule uses another joint's position, which uses ... the first joint again; no order of evaluation exists. The cycle is drawn as a chain (`back1 -> throat -> back1`).\n\nExample:\n\n    joint back1 = lerp(root, throat, 0.5)\n    joint throat = lerp(back1, C7, 0.5)\n\nFix: base one of the joints on markers only.\n\nThe shortest cycle is a joint whose rule names the joint itself: in a skeleton without a marker set, `joint LKNE = LKNE` reads the joint `LKNE`, not the marker, since a name in a rule means the joint of that name when there is one. Fix: give the joint another name (`joint lkne = LKNE`).";
    WRONG_ARITY = "E0209" "wrong_arity" error,
        "a rule function has the wrong number of arguments",
        "Each rule function takes a fixed number of arguments: `avg` two or more points, `collinear(A, B, at = H)`, `lerp(A, B, T)`, `offset(P, x = L, y = L, z = L)`, `point(x = L, y = L, z = L)`.\n\nFix: pass the arguments the function takes.";
    TYPE_MISMATCH = "E0210" "type_mismatch" error,
        "an argument has the wrong type",
        "Rules have three types: Point (markers, joints, rule functions), Length (`-20mm`, `P.y`) and Number (`0.15`). The message says which was expected and which was found.\n\nExample:\n\n    joint hip = offset(LASI, x = 20)\n\nFix: pass a value of the expected type, e.g. add a unit to a Number where a Length is needed (`x = 20mm`).";
    UNKNOWN_ARGUMENT = "E0211" "unknown_argument" error,
        "a named argument is not one the function takes",
        "Named arguments: `collinear` takes `at`, `offset` and `point` take `x`, `y`, `z`.\n\nFix: correct the argument name.";
    DUPLICATE_ARGUMENT = "E0212" "duplicate_argument" error,
        "a named argument is given twice",
        "Each named argument may be given once.\n\nFix: remove one of them.";
    MISSING_ARGUMENT = "E0213" "missing_argument" error,
        "a required argument is missing",
        "`collinear` needs `at = H`; `point` needs all of `x`, `y` and `z`; `offset` needs at least one of them.\n\nFix: add the argument.";
    UNKNOWN_FUNCTION = "E0214" "unknown_function" error,
        "a rule calls a function that does not exist",
        "The rule functions are `avg`, `collinear`, `lerp`, `offset` and `point`.\n\nFix: use one of them.";
    NO_ROOT = "E0215" "no_root" error,
        "the skeleton has no root joint",
        "A skeleton needs exactly one top-level joint, the root of the tree.\n\nFix: add a joint.";
    MULTIPLE_ROOTS = "E0216" "multiple_roots" error,
        "the skeleton has more than one root joint",
        "A skeleton needs exactly one top-level joint; Maya builds one tree per skeleton.\n\nFix: nest the other top-level joints under the root.";
    INVALID_MAYA_NAME = "E0217" "invalid_maya_name" error,
        "a name is not a valid Maya node name",
        "Maya node names start with a letter or `_` and hold only letters, digits and `_`.\n\nFix: rename the joint.";
    RESERVED_MAYA_NAME = "E0218" "reserved_maya_name" error,
        "a joint name clashes with a node every Maya scene has",
        "Every Maya scene has the cameras `persp`, `top`, `front`, `side` and their shapes; a joint of that name would be renamed by Maya.\n\nFix: rename the joint.";
    UNKNOWN_EDIT_TARGET = "E0219" "unknown_edit_target" error,
        "`remove`, `remap` or `under` names a joint that does not exist",
        "In a skeleton that extends another, `remove`, `remap` and `under` must name a joint the base has.\n\nExample:\n\n    skeleton mine extends human { remove left_hnad }\n\nFix: correct the name (skelc suggests close joint names of the base).";
    REMOVED_JOINT_USED = "E0220" "removed_joint_used" error,
        "a removed joint is still used by a rule",
        "`remove NAME` drops the joint and its subtree, but a remaining joint's rule still refers to one of the removed joints.\n\nFix: `remap` the remaining joint to a rule that does not use it, or do not remove it.";
    MARKER_NOT_IN_SET = "E0221" "marker_not_in_set" error,
        "a rule uses a marker that its skeleton's marker set does not list",
        "A skeleton declared with `: MARKERSET` may use only that set's markers.\n\nFix: add the marker to the set, or correct the name.";
    DUPLICATE_ITEM = "E0222" "duplicate_item" error,
        "two skeletons or marker sets have the same name",
        "Skeleton and marker set names must be unique across a file and everything it imports, transitively: there is one namespace per kind, so a name defined twice is refused rather than one definition silently shadowing the other.\n\nExample: a file defines `skeleton human` and also has `use \"std/human\"`.\n\nFix: rename one of them (`skeleton my_human extends human`).";
    SKELETON_CHOICE = "E0223" "skeleton_choice" error,
        "the skeleton to build is unclear",
        "`skelc build` builds one skeleton: a file with several needs `--skeleton NAME`, and the name must exist.\n\nFix: pass `--skeleton` with one of the listed names.";
    EDIT_WITHOUT_BASE = "E0224" "edit_without_base" error,
        "`remove`, `remap` or `under` in a skeleton that extends nothing",
        "`remove`, `remap` and `under` edit an inherited skeleton and only make sense after `extends BASE`.\n\nExample:\n\n    skeleton s : plug_in_gait {\n        joint root = avg(LASI, RASI)\n        remove root\n    }\n\nFix: add `extends BASE`, or write the joint directly.";
    UNKNOWN_LINT = "E0225" "unknown_lint" error,
        "`allow` names a lint that does not exist",
        "`allow NAME` and `--allow NAME` take a lint name such as `unused_marker`.\n\nFix: use one of the names listed by `skelc explain`.";
    DUPLICATE_MARKER = "E0226" "duplicate_marker" error,
        "a marker set lists the same marker twice",
        "Each marker appears once in a set.\n\nFix: remove the repeated name.";
    DUPLICATE_SETTING = "E0227" "duplicate_setting" error,
        "a skeleton sets `up` twice",
        "`up` may be given once per skeleton; with two, one would silently win.\n\nExample:\n\n    up = y\n    up = z\n\nFix: remove one of them.";
    INHERITANCE_CYCLE = "E0228" "inheritance_cycle" error,
        "skeletons extend each other in a cycle",
        "A skeleton extends itself through a chain of `extends` (`a extends b`, `b extends a`), so there is no base to start from. The chain is drawn in the message.\n\nFix: break the chain: one of the skeletons must define its joints itself.";
    UNDER_IN_BLOCK = "E0229" "under_in_block" error,
        "`under` on a joint that is inside another joint's block",
        "`joint NAME = RULE under PARENT` attaches a top-level joint of a derived skeleton below an inherited joint. A joint written inside a block already has that block's joint as its parent, so `under` there contradicts the nesting.\n\nExample:\n\n    joint left_hand = LWRA under left_wrist {\n        joint left_thumb = LFIN under left_hand\n    }\n\nFix: remove `under ...` from the nested joint, or move it out of the block.";
    DUPLICATE_REMAP = "E0230" "duplicate_remap" error,
        "a joint is remapped twice",
        "A skeleton that extends another gives an inherited joint a new rule with `remap NAME = RULE`, once. Two `remap`s of the same joint leave the reader guessing which rule the joint gets, so skelc refuses them rather than letting one silently win.\n\nExample:\n\n    skeleton mine extends human {\n        remap head = avg(LFHD, RFHD)\n        remap head = avg(LBHD, RBHD)\n    }\n\nFix: keep one `remap` for the joint; for a rule to use when a marker is missing, write `remap head = avg(LFHD, RFHD) else avg(LBHD, RBHD)`.";
    OPERAND_TYPES = "E0231" "operand_types" error,
        "an operator's operands have types that do not go together",
        "Each operator takes operands of certain types (docs/language.md, \"Types and operators\"): a Point minus a Point is a Vector, a Point plus a Vector is a Point, a Direction times a Length is a Vector, a Length divided by a Length is a Number, and so on. A Point plus a Point, a Length times a Length, and the like have no meaning; the message names both operands' types, and `else` needs both alternatives of one type.\n\nExample:\n\n    let middle = LASI + RASI\n\nFix: for the midpoint write `avg(LASI, RASI)`; to move a point, add a Vector (`P + (B - A)`, `P + 10mm * F.x`).";
    FRAME_AXES = "E0232" "frame_axes" error,
        "`frame` is given a third axis, or fewer than two",
        "`frame(origin = P, A1 = V1, A2 = V2)` builds a right-handed orthonormal frame from two of the axes `x`, `y` and `z`: the first points exactly along V1, the second is V2 made orthogonal to it, and the third completes the frame. A third axis would contradict the first two; with one axis the frame is not determined. (An axis given twice is E0212.)\n\nExample:\n\n    frame(origin = O, x = A - O, y = B - O, z = C - O)\n\nFix: give exactly two different axes; their order is their meaning (the first is kept exactly), and `skelc fmt` never reorders them.";
    NAME_CLASH = "E0233" "name_clash" error,
        "a name is both a joint, a `let`, a parameter or a marker",
        "Joints, `let`s, parameters and the marker set's markers share one scope in a skeleton: a name in a rule must mean one thing. The diagnostic labels both declarations.\n\nExample:\n\n    param knee: Length = 50mm\n    joint knee = LKNE\n\nFix: rename one of them (joints in words, `left_knee`; parameters under their lab's names, `KneeWidth`).";
    PARAM_TYPE_CHANGED = "E0234" "param_type_changed" error,
        "a derived skeleton declares an inherited parameter with another type",
        "A skeleton that `extends` another inherits its parameters and may declare one again, with the same type, to change its default. Declaring it with another type would change what every inherited rule using it means.\n\nExample:\n\n    skeleton base { param Width: Length = 80mm ... }\n    skeleton mine extends base { param Width: Number = 2 }\n\nFix: keep the base's type (`param Width: Length = 90mm`), or use a new name.";
    LET_TOO_LARGE = "E0235" "let_too_large" error,
        "a rule expands to too large an expression through its `let`s",
        "Each use of a `let` evaluates its value, so a chain of `let`s that each use the one before several times multiplies: `let b = a + a`, `let c = b + b`, ... doubles with every link. skelc refuses a rule whose `let`s expand beyond its limit (of nodes or of nesting), rather than run out of memory or stack.\n\nFix: simplify the chain (a generated file?), or give intermediate results to joints.";

    // ---- E03xx: capture (TRC) ---------------------------------------------
    NOT_A_TRC = "E0301" "not_a_trc" error,
        "the file is not a TRC or C3D capture",
        "A TRC file starts with `PathFileType`, then the header keys, the marker names and the data rows; a C3D file starts with its header block (the number of its parameter block, then the byte 0x50). skelc recognises a capture by its content: this file is neither.\n\nFix: pass a `.trc` or `.c3d` marker capture.";
    COMMA_SEPARATED_TRC = "E0302" "comma_separated_trc" error,
        "the TRC file is comma-separated",
        "TRC files are TAB-separated. This one was re-saved as CSV (every delimiter is a comma), which skelc does not read, because the marker columns cannot be recovered reliably.\n\nFix: export the capture again as TRC from the original tool, or replace the commas with TABs.";
    BAD_TRC_HEADER = "E0303" "bad_trc_header" error,
        "the TRC header is missing a key or has an unreadable value",
        "Lines 2 and 3 of a TRC hold the keys (`DataRate ... Units ...`) and their values. `DataRate`, `NumMarkers` and `Units` are required.\n\nFix: repair the header.";
    UNKNOWN_TRC_UNITS = "E0304" "unknown_trc_units" error,
        "the TRC declares units skelc does not know",
        "`Units` must be `mm`, `cm` or `m`.\n\nFix: correct the header.";
    DUPLICATE_TRC_MARKER = "E0305" "duplicate_trc_marker" error,
        "two markers of the capture have the same name",
        "Rules refer to markers by name, so a duplicated name would silently lose one of the markers.\n\nFix: rename one of the markers in the capture.";
    TRC_ROW_TOO_LONG = "E0306" "trc_row_too_long" error,
        "a data row has more values than the capture has markers",
        "Each row holds the frame number, the time and three values per marker. Extra values are never shifted into other markers.\n\nFix: repair the row, or the marker list.";
    BAD_TRC_VALUE = "E0307" "bad_trc_value" error,
        "a cell of the capture is not a number",
        "Cells hold decimal numbers, or are empty or `NaN` for a missing marker.\n\nFix: repair the cell.";
    EMPTY_CAPTURE = "E0308" "empty_capture" error,
        "the capture has no data rows",
        "The header was read but no frame follows it.\n\nFix: pass a capture that holds frames.";

    NOT_A_C3D = "E0310" "not_a_c3d" error,
        "the file is not a C3D capture",
        "A C3D file starts with a 512-byte header block whose first byte points at the parameter section (block 2 in nearly every file) and whose second byte is `0x50`; the fourth byte of the parameter section is the processor type: 84 (Intel), 85 (DEC) or 86 (MIPS). skelc recognises a C3D by these bytes, whatever the file's extension, and reads anything else as TRC text. A file named `.c3d` that fails the test, or a file that is something else altogether (a PNG image, a gzip archive), is refused here.\n\nFix: pass the C3D file the capture system wrote (not a compressed or converted copy), or a `.trc` export.";
    TRUNCATED_C3D = "E0311" "truncated_c3d" error,
        "the C3D file ends too early",
        "The file ends inside a section its own header promises: the header block, a parameter block, the gap before the data section, or a frame. The message gives the byte offset where the file ends and what should have been there. A frame count larger than the data is reported at the first frame that is not there; the frames before it are read.\n\nFix: copy the file again from the capture system (an interrupted transfer is the usual cause), or export it again.";
    CORRUPT_C3D = "E0312" "corrupt_c3d" error,
        "the C3D parameter section is damaged",
        "The parameter section is a chain of group and parameter records, each with a pointer to the next. A pointer that goes backwards or past the end of the section, a record whose data runs past the section, or a data section that starts inside the parameters means the file is damaged (or not a C3D at all). The message gives the byte offset of the bad record.\n\nFix: export the capture again.";
    BAD_C3D_PARAMETER = "E0313" "bad_c3d_parameter" error,
        "a C3D parameter has an impossible value",
        "A parameter skelc needs (such as `POINT:RATE`, `POINT:SCALE`, `POINT:USED` or `POINT:DATA_START`) has the wrong type or a value no capture can have: a rate that is zero or negative, an integer scale of zero, a first frame after the last one.\n\nFix: correct the parameter with a C3D editor (Mokka, the C3D.org editor) or export the capture again.";
    AMBIGUOUS_C3D_LABEL = "E0314" "ambiguous_c3d_label" error,
        "a rule uses a label the C3D capture has twice",
        "C3D files often repeat a label (placeholder points, the raw and the processed copy of a marker). skelc reads such files and warns (W0311), but a rule that uses a repeated label cannot know which of the points it means, so it is an error naming both points.\n\nExample: a BTS file whose POINT:LABELS holds `c7` as point 19 and again as point 23, and a rule `joint neck = c7`.\n\nFix: rename one of the points in the capture (POINT:LABELS), or use another marker in the rule.";

    SEVERAL_SUBJECTS = "E0315" "several_subjects" error,
        "the capture holds several subjects and none was chosen",
        "Vicon Nexus labels a subject's markers `SUBJECT:MARKER` (`Justin:LFHD`). When every prefixed label has the same prefix, skelc strips it for matching and says which subject it used. A capture whose labels carry several prefixes holds several subjects in one take, and a build or check that needs markers must be told which one the skeleton is: the error lists the subjects.\n\nExample: a take of two actors, labelled `Anna:LFHD` ... and `Ben:LFHD` ...\n\nFix: pass `--subject NAME` (`skelc markers` lists the subjects); a batch over one capture with `--subject A --subject B` builds one skeleton per subject.";
    UNKNOWN_SUBJECT = "E0316" "unknown_subject" error,
        "`--subject` names a subject the capture does not hold",
        "`--subject NAME` picks the markers labelled `NAME:MARKER`; the capture has no label with that prefix. The error lists the subjects it has, with the closest one when the name looks misspelt (subject names are compared exactly, case included).\n\nFix: pass one of the subjects `skelc markers` lists.";

    // ---- E04xx: evaluation --------------------------------------------------
    MARKER_NOT_IN_CAPTURE = "E0401" "marker_not_in_capture" error,
        "the skeleton needs a marker that the capture does not have",
        "Every marker a rule uses (outside an `else` fallback that covers it) must be in the capture's marker list.\n\nFix: correct the marker name, use `else` to fall back, or use a capture of the right protocol.";
    MARKER_MISSING_IN_FRAME = "E0402" "marker_missing_in_frame" error,
        "a needed marker is missing in the chosen frame",
        "The marker is missing in the chosen frame (its cells are empty or NaN, or all three are exactly 0, which skelc reads as a gap unless `--keep-zeros` is given), and no `else` alternative of the rule has all its markers there. The label says how the gap is written.\n\nExample: `joint back1 = collinear(root, throat, at = T10)` at `--frame 270` of a capture whose T10 is `0 0 0` there.\n\nFix: choose a frame where it is present (the message lists the nearest), add an `else` fallback (or end the rule's `else` chain with one that does not need the marker), or use `--mean`.";
    FRAME_OUT_OF_RANGE = "E0403" "frame_out_of_range" error,
        "the chosen frame or time is not in the capture",
        "`--frame N` takes a Frame# as written in the file; `--time T` and `--mean A..B` must lie within the capture.\n\nFix: choose a value within the range the message names.";
    DEGENERATE_COLLINEAR = "E0404" "degenerate_collinear" error,
        "a `collinear` rule's two points are at the same height",
        "`collinear(A, B, at = H)` finds the point on line A-B at height H; when A and B are at the same height the line is horizontal and there is no such single point.\n\nFix: choose points at different heights, or another frame.";
    NO_COMPLETE_FRAME = "E0405" "no_complete_frame" error,
        "no frame has every marker the skeleton needs",
        "Without `--frame`, `--time` or `--mean`, skelc uses the first frame where every needed marker is present; no such frame exists.\n\nFix: add `else` fallbacks, or use `--mean A..B`.";
    NON_FINITE_RESULT = "E0406" "non_finite_result" error,
        "a joint position is not a finite number",
        "Evaluating a rule produced NaN or infinity (from extreme values in the capture), which must never reach Maya.\n\nFix: check the capture values in that frame.";
    FOREIGN_CAPTURE = "E0407" "foreign_capture" error,
        "the capture has none, or almost none, of the skeleton's markers",
        "The skeleton's rules use markers of which the capture has fewer than a quarter (and at least two needed markers are absent): the capture is of another marker protocol, or the skeleton is the wrong one for it. This one error replaces the E0401 each absent marker would get. When the capture's names match a std marker set (`use \"std/markersets\"`) better, the message names the set and a std skeleton built on it.\n\nExample: `std/human` (Plug-in Gait) on an OpenSim gait2354 capture.\n\nFix: use a capture of the skeleton's marker protocol, or a skeleton for the capture's (such as the std skeleton the message names).";
    AIM_COINCIDES = "E0410" "aim_coincides" error,
        "a joint and its aim point coincide in the rest pose",
        "To orient a joint, skelc points its local X axis from the joint to its aim point (by default its first child). In the rest pose (the pose `build` picks: `--frame`, `--time`, `--mean` or the first complete frame) the two are closer than 1e-6 scene units, so there is no direction to aim at and the joint's axes, its jointOrient and every rotation of an animation would be arbitrary.\n\nExample:\n\n    joint knee = LKNE { joint ankle = LKNE }\n\nFix: correct one of the two rules, or choose a rest pose where they differ (`--frame N`).";
    JOINT_NEVER_EVALUABLE = "E0411" "joint_never_evaluable" error,
        "a joint cannot be evaluated in any frame of the animation",
        "`--animate` needs every joint's rule, and the points it orients toward (its first and second child by default), in at least one frame of the animated range: the frames where one is missing are interpolated from the nearest frames where it is present, and held at the ends. This joint has no such frame, so nothing can be interpolated.\n\nFix: animate a range where the markers are present (`--animate A..B`), add an `else` fallback to the rule, or fill the capture's gaps.";
    ANIMATE_RANGE_OUTSIDE = "E0412" "animate_range_outside" error,
        "the `--animate` range lies outside the capture",
        "`--animate A..B` animates the frames whose Frame# lies from A to B (inclusive). Both ends must be frames of the capture; the note gives the frames it holds.\n\nExample: `--animate 1..500` on a capture of frames 1 to 281.\n\nFix: give a range within the capture, or `--animate` alone for every frame.";
    ORIENT_AT_ITSELF = "E0413" "orient_at_itself" error,
        "a joint's `orient` aims at, or turns toward, the joint itself",
        "`orient aim = POINT, up = POINT` says which point a joint's X axis aims at and which its Y axis turns toward. Both directions start at the joint, so neither point may be the joint itself: there would be no direction at all.\n\nExample:\n\n    joint knee = LKNE {\n        orient aim = knee\n        joint ankle = LANK\n    }\n\nFix: name another point (a child joint, a marker, `avg(...)`), or leave the part out to take the default (aim: the first child; up: the second child).";
    UP_ON_AIM_LINE = "E0414" "up_on_aim_line" error,
        "an explicit up point lies on the aim line in the rest pose",
        "A joint's explicit up point (`orient up = POINT`) turns its Y axis toward it, made perpendicular to the X axis (the aim). When the up point lies within 1 degree of the line from the joint to its aim point in the rest pose, it gives no direction across the bone, so the joint's twist is arbitrary. Unlike the default up point (the second child), which then falls back to swing only with a `degenerate_orient` warning, an up point you wrote is an error: it does not do what it says.\n\nFix: choose an up point off the bone (a marker on the side of the limb, such as `LTIB` for the knee), or a rest pose where it lies off the line (`--frame N`).";
    REST_CAPTURE_LACKS_MARKERS = "E0415" "rest_capture_lacks_markers" error,
        "the rest capture lacks markers the skeleton needs",
        "`--rest-trc FILE` takes the rest pose (bone lengths, joint axes) from a separate static trial, and `--trc` gives the motion. Every marker the skeleton's rules and `orient` points use must be in both captures; the static trial lacks the ones listed.\n\nFix: use a static trial of the same marker protocol, or drop `--rest-trc` to take the rest pose from the movement trial (`--frame N`).";
    DEGENERATE_FRAME = "E0420" "degenerate_frame" error,
        "a `frame`'s axes are zero or parallel in the selected frame",
        "`frame(origin = P, A1 = V1, A2 = V2)` needs V1 to have a length and V2 to point away from V1's line: it is degenerate when V1 is zero or V1 and V2 are parallel (their cross product within 1e-9 of the product of their lengths). In the selected capture frame the markers that define the axes coincide or lie on one line; the message names the axes and their lengths. In `--animate` such frames are a gap of the joints that use the frame, like a degenerate `collinear`.\n\nFix: choose another frame (`--frame N`), check the markers, or define the axes from markers that are apart.";
    PARALLEL_CROSS = "E0421" "parallel_cross" error,
        "`cross` of two parallel vectors in the selected frame",
        "`cross(U, V)` is the unit vector along U x V, which has no direction when U and V are parallel or one is zero (the cross product within 1e-9 of the product of their lengths). In the selected capture frame the markers behind U and V lie on one line. In `--animate` such frames are a gap of the joints that use it.\n\nFix: choose another frame, or build the vectors from markers that are not on one line.";
    IMPOSSIBLE_CHORD = "E0422" "impossible_chord" error,
        "a `chord`'s depth is not shorter than the distance to the joint",
        "`chord(MARKER, toward = JOINT, plane = Q, depth = D)` places the joint centre at distance |D| from the marker, where the lines to the marker and to JOINT meet at a right angle. That needs |D| < |JOINT - MARKER|: in the selected capture frame the marker is closer to the joint than the depth. The message gives both distances. In `--animate` such frames are a gap of the joint.\n\nFix: check the depth (a subject measurement such as KneeWidth / 2 + the marker radius) and the marker placement, or choose another frame.";
    DEGENERATE_CHORD = "E0423" "degenerate_chord" error,
        "a `chord`'s plane point lies on the line from the marker to the joint",
        "`chord(MARKER, toward = JOINT, plane = Q, depth = D)` works in the plane of MARKER, JOINT and Q; when Q lies on the line MARKER-JOINT there is no plane, and the side of the chord is undefined. In `--animate` such frames are a gap of the joint.\n\nFix: use a plane point off that line (a thigh or tibia wand marker), or choose another frame.";
    PARAM_WITHOUT_VALUE = "E0424" "param_without_value" error,
        "a parameter has no value",
        "A `param` without a default that the joints need (through their rules, `let`s or other parameters' defaults) must be given a value from outside the skeleton; one that only removed joints needed (the arms' measurements in `std/cgm`'s `cgm_lower`) needs none. The ways to give one: `--param NAME=VALUE` on the command line (a Length with its unit, `--param LeftLegLength=940mm`), `--params FILE` (a Vicon `.vsk` or a Nexus `.mp`), or the project file's `[params]` table or `params = \"FILE\"`.\n\nFix: give the value one of those ways, or give the parameter a default (`param MarkerDiameter: Length = 14mm`).";
    CANNOT_FACE = "E0440" "cannot_face" error,
        "`--face` cannot tell which way the character faces",
        "`--face +z` turns the character about the vertical so that it faces +Z, in the rest pose and every frame alike. Which way it faces now comes from its left and right joints, as the pictures of `--emit svg` find it: the mean level direction from each right joint to its left partner (the tops of the sided chains, hips and shoulders, when there are such pairs) is its left, and its front is left x up (Maya's convention: a character facing +Z has its left on +X).\n\nA skeleton without a mirror pair (`left_knee` and `right_knee`, `knee_l` and `knee_r`, `LeftKnee` and `RightKnee`), or whose pairs are stacked one above the other in the rest pose, does not say which way it faces.\n\nFix: name mirror joints by a side convention; for a pose where the pairs are not side by side, take the rest pose from a standing frame (`--frame N`); or build without `--face`.";

    // ---- E05xx: XML ---------------------------------------------------------
    MALFORMED_XML = "E0501" "malformed_xml" error,
        "the XML is not well-formed",
        "The XML parser stopped at this place: a tag is not closed, a closing tag does not match, an attribute is given twice, a `&` does not start an entity, and so on. The message says what was expected.\n\nExample:\n\n    <root><back1></root>\n\nFix: repair the XML (here close `<back1>` with `</back1>` or write `<back1/>`).";
    UNKNOWN_XML_ELEMENT = "E0502" "unknown_xml_element" error,
        "an XML element is not part of a skeleton file",
        "A Form B skeleton file (`<skeleton>` root) holds `<use>`, `<allow>` and `<joint>` elements, and nothing else; text between elements is not part of a skeleton either. (In Form A every element is a joint, so this error does not arise there except for stray text.) The elements inside an unknown element are still read.\n\nExample:\n\n    <skeleton name=\"human\"><bone name=\"root\" marker=\"SACR\"/></skeleton>\n\nFix: rename the element (`<joint>`) or remove it.";
    UNKNOWN_XML_ATTRIBUTE = "E0503" "unknown_xml_attribute" error,
        "an XML attribute is not one skelc knows",
        "Joint elements take `marker`, `avg`, `collinear` (with `at`) and `rule`, and in Form B also `name`; `<skeleton>` takes `name`, `markerset` and `up`; `<use>` takes `href`; `<allow>` takes `lint`. `at` only makes sense next to `collinear`.\n\nExample:\n\n    <left_knee marke=\"LKNE\"/>\n\nFix: correct the attribute name (skelc suggests a close one) or remove it.";
    JOINT_WITHOUT_RULE = "E0504" "joint_without_rule" error,
        "a joint has no rule",
        "Every joint needs a rule that places it. In XML it comes from the joint's attributes or, for a joint without any, from the same-named joint of a rule table (`--rules FILE.skel[:SKELETON]`; by default the paper's `human` skeleton of `std/human`, whose joint names are the paper's).\n\nExample:\n\n    <root><tail/></root>\n\nFix: add `marker=\"...\"`, `avg=\"...\"`, `collinear=\"A B\" at=\"H\"` or `rule=\"...\"` to the element, or pass a rule table that has the joint.";
    XML_DTD_REFUSED = "E0505" "xml_dtd_refused" error,
        "the XML has a document type declaration",
        "skelc does not process DTDs or entities, so that no file can expand entities without bound (\"billion laughs\") or make skelc read other files or URLs (external entities). Any `<!DOCTYPE` is refused, even an empty one.\n\nFix: remove the `<!DOCTYPE ...>`; skeleton files need none.";
    MISSING_XML_ATTRIBUTE = "E0506" "missing_xml_attribute" error,
        "an XML element lacks an attribute it needs",
        "In Form B, `<skeleton>` and `<joint>` need `name`, `<use>` needs `href` and `<allow>` needs `lint`.\n\nExample:\n\n    <joint marker=\"LKNE\"/>\n\nFix: add the attribute, e.g. `<joint name=\"left_knee\" marker=\"LKNE\"/>`.";
    CONFLICTING_XML_RULES = "E0507" "conflicting_xml_rules" error,
        "a joint element has more than one rule attribute",
        "`marker`, `avg`, `collinear` and `rule` each give the joint its whole rule, so a joint takes only one of them. skelc uses the first and reports the others.\n\nExample:\n\n    <throat marker=\"CLAV\" avg=\"LSHO RSHO\"/>\n\nFix: keep one; for a fallback write `rule=\"avg(LSHO, RSHO) else CLAV\"`.";
    INVALID_XML_ATTRIBUTE_VALUE = "E0508" "invalid_xml_attribute_value" error,
        "an XML attribute value is not valid",
        "A name attribute (`name`, `marker`, `markerset`) must not be empty, `up` takes `x`, `y` or `z`, and the names of `avg` and `collinear` are separated by spaces (`avg=\"C7 CLAV\"`), not commas.\n\nExample:\n\n    <skeleton name=\"human\" up=\"vertical\">\n\nFix: write a valid value, e.g. `up=\"y\"`.";

    RULE_TABLE_MISMATCH = "E0509" "rule_table_mismatch" error,
        "no element of a Form A file is a joint of the rule table",
        "In Form A every element is a joint, and an element without a rule attribute takes the rule of the same-named joint of the rule table (`--rules FILE.skel[:SKELETON]`; by default the paper's `human` skeleton of `std/human`). When not one element names a joint of the table, the file was written for another table: skelc reports that once instead of one E0504 per element.\n\nExample: `skelc check lab.xml` on a file whose elements are `<pelvis>`, `<femur_l>`, ... without `--rules`.\n\nFix: pass the `.skel` file whose skeleton has these joint names (`--rules lab_rules.skel:lab`), or give the elements rule attributes.";

    NOT_A_MODEL = "E0520" "not_a_model" error,
        "the file is not a Vicon or OpenSim model",
        "`skelc import` reads XML skeletons, Vicon subject and template files (`.vsk`, `.vst`: root element `KinematicModel`) and OpenSim models (`.osim`: root element `OpenSimDocument`). The format is recognised by the root element; a file whose extension says `.vsk` or `.osim` but whose root element is something else is refused.\n\nExample: `skelc import subject.vsk` on a file whose root element is `<Model>`.\n\nFix: pass the subject's `.vsk`/`.vst` or the model's `.osim` file.";
    MODEL_ELEMENT_MISSING = "E0521" "model_element_missing" error,
        "a model file lacks an element it needs",
        "A Vicon `KinematicModel` needs a `Skeleton` (the segment tree) and a `MarkerSet`; an OpenSim document needs a `Model` with a `BodySet` and a `MarkerSet`. Without them there is no skeleton to write.\n\nExample: a `.vsk` whose `<Skeleton>` was deleted.\n\nFix: export the file again from Nexus or OpenSim.";
    MODEL_MARKER_ON_UNKNOWN_SEGMENT = "E0522" "model_marker_on_unknown_segment" error,
        "a marker is attached to a segment or body that the model does not have",
        "Every marker of a Vicon subject names its `SEGMENT` (on the `Marker` or on its `TargetLocalPointToWorldPoint`), and every marker of an OpenSim model names its body (`socket_parent_frame` in 4.x, `body` in 3.x). The joint the marker places is the joint of that segment, so the segment must be in the segment tree (`Skeleton`) or the `BodySet`.\n\nExample:\n\n    <Marker NAME=\"LKNE\" SEGMENT=\"LeftFemr\"/>\n\nFix: correct the segment name (skelc suggests a close one) or add the segment.";
    MODEL_UNKNOWN_PARENT = "E0523" "model_unknown_parent" error,
        "a joint of an OpenSim model names a body that the model does not have",
        "An OpenSim joint connects a parent frame to a child frame: in 4.x its `socket_parent_frame` and `socket_child_frame` name a body (`/bodyset/femur_r`), the ground, or one of the joint's own `PhysicalOffsetFrame`s whose `socket_parent` names a body; in 3.x the joint inside a `Body` names its `parent_body`. A name that is none of these leaves the body tree without its parent.\n\nExample:\n\n    <parent_body>pelvs</parent_body>\n\nFix: correct the body name (skelc suggests a close one).";
    MODEL_BODY_CYCLE = "E0524" "model_body_cycle" error,
        "the bodies of a model form a loop or have two parents",
        "The joints of a model must make a tree: each body has at most one parent joint and following parents always reaches the ground. A body with two parent joints (a closed kinematic loop) or a loop of bodies has no place in a skeleton, which is a tree.\n\nFix: remove the extra joint (skelc keeps the first one it reads); a loop closed by a constraint belongs in a `ConstraintSet`, not the `JointSet`.";
    MODEL_NAME_MISSING = "E0525" "model_name_missing" error,
        "a segment, body or marker of a model has no name",
        "Segments and markers of a Vicon file carry their name in `NAME`; bodies and markers of an OpenSim model in `name`. A nameless one cannot become a joint or a marker of the `.skel`.\n\nExample:\n\n    <Marker SEGMENT=\"Head\"/>\n\nFix: give it its name.";
    MODEL_DUPLICATE_MARKER = "E0526" "model_duplicate_marker" error,
        "a marker is defined twice in a model",
        "A marker name stands for one column of the capture, so a model defines it once. Two definitions with the same name would make a marker set that lists it twice.\n\nFix: rename or remove one of them.";
    MODEL_WITHOUT_MARKERS = "E0527" "model_without_markers" error,
        "a model has no markers",
        "`skelc import` places each joint from the markers attached to its segment. A model without markers (an empty `MarkerSet`, as in some OpenSim models) gives no rule for any joint.\n\nExample: `<MarkerSet><objects /></MarkerSet>`.\n\nFix: import a model with its marker set (OpenSim's scaled model of the subject, or the Vicon `.vsk` of the labelled subject).";
    MODEL_NESTING_TOO_DEEP = "E0528" "model_nesting_too_deep" error,
        "the segment tree of a model is too deep",
        "skelc accepts segment trees up to 256 levels deep, like the joints of `.skel` and XML skeletons; a deeper tree is almost certainly a broken or hostile file.\n\nFix: check that this is the model you meant to import.";
    CAPTURE_SHARES_NO_MODEL_MARKER = "E0529" "capture_shares_no_model_marker" error,
        "the capture a model is imported against has none of its markers",
        "`skelc import MODEL --trc CAPTURE` draws every joint's rule from the model's markers that the capture has. When the capture has none of them, it is a capture of another marker protocol (or of another subject whose labels carry the subject's prefix, `Justin:LFHD`), and there is nothing to build the skeleton from. Nothing is written.\n\nExample:\n\n    skelc import Nick01.vsk --trc cmu_dribble.c3d\n\nwhere the capture's labels are `Justin:LFHD`, `Justin:RFHD`, ... and the model's `ARIEL`, `LFHD`, ...\n\nFix: import against a capture of the model's protocol, or import without `--trc` and edit the rules.";

    // ---- E06xx: output ------------------------------------------------------
    OUTPUT_IS_INPUT = "E0601" "output_is_input" error,
        "the output file is one of the input files",
        "The output path names one of the command's input files. Writing the output there would destroy the input, so skelc refuses and writes nothing.\n\nExample:\n\n    skelc import lab.xml -o lab.xml\n\nFix: choose another output path.";
    OUTPUT_IS_FOLDER = "E0602" "output_is_folder" error,
        "the output path names a folder",
        "`-o` names a folder that exists. skelc writes one file, and does not guess a file name inside the folder, so it refuses before doing any work and writes nothing.\n\nExample:\n\n    skelc build human.skel --trc walk.trc -o out/\n\nFix: name the file, e.g. `-o out/human.mel`.";
    OUTPUT_FOLDER_MISSING = "E0603" "output_folder_missing" error,
        "the folder of the output path does not exist",
        "The output is written into a folder that does not exist (or whose name is taken by a file). skelc does not create folders; the message names the first folder of the path that is missing. It refuses before doing any work and writes nothing.\n\nExample:\n\n    skelc build human.skel --trc walk.trc -o rigs/human.mel\n\nwhere there is no folder `rigs`.\n\nFix: create the folder (`mkdir -p rigs`), or correct the path.";
    BATCH_OUTPUT_NOT_A_TEMPLATE = "E0610" "batch_output_not_a_template" error,
        "several captures are built into one output",
        "`skelc build` with several captures (`--trc takes/*.trc`) writes one output per capture, named by the template of `-o`: `{stem}` is the capture's file name without its extension, `{skeleton}` the skeleton's name, `{ext}` the extension of what `--emit` writes. Without `-o`, or with an `-o` that has no `{stem}`, every capture would be written to the same place, so skelc refuses before reading anything.\n\nExample:\n\n    skelc build rig.skel --trc takes/*.trc -o rig.mel\n\nFix: name the outputs by the capture, e.g. `-o out/{stem}.mel`.";
    BATCH_OUTPUT_COLLISION = "E0611" "batch_output_collision" error,
        "two captures of a batch would be written to the same output",
        "The template of `-o` gives two captures the same output: two captures with the same file name in different folders (`a/walk.trc` and `b/walk.trc` with `-o out/{stem}.mel`), or a capture given twice. One output would replace the other, so skelc refuses before reading anything.\n\nFix: rename one of the captures, give each capture once, or build them in two runs with different `-o` folders.";
    OUTPUT_UNKNOWN_PLACEHOLDER = "E0612" "output_unknown_placeholder" error,
        "the output template names an unknown placeholder",
        "The `-o` value of `skelc build` may hold the placeholders `{stem}` (the capture's file name without its extension), `{skeleton}` (the skeleton's name) and `{ext}` (the extension of what `--emit` writes: `mel`, `json`, `bvh`). Any other name in braces is refused before anything is read, with the closest placeholder when there is one.\n\nExample:\n\n    skelc build rig.skel --trc takes/*.trc -o out/{name}.mel\n\nFix: use one of the placeholders, or write a literal brace as `{{` or `}}`.";
    OUTPUT_TEMPLATE_MALFORMED = "E0613" "output_template_malformed" error,
        "the output template has a brace that opens or closes nothing",
        "In the `-o` value of `skelc build`, `{` opens a placeholder that `}` closes. A `{` that is never closed, a `}` that closes nothing, or empty braces `{}` are refused before anything is read.\n\nExample:\n\n    skelc build rig.skel --trc takes/*.trc -o out/{stem.mel\n\nFix: close the placeholder (`{stem}`), or write a literal brace as `{{` or `}}`.";

    // ---- E07xx: the project file (skelc.toml) ------------------------------
    CONFIG_SYNTAX = "E0701" "config_syntax" error,
        "the project file is not valid TOML",
        "`skelc.toml` (the project file, found by walking up from the checked file's folder) could not be read as TOML: an unclosed string, a missing `=`, a key written twice. Its settings are not used; `check` still checks the files without them.\n\nExample:\n\n    trc = \"takes/calibration.trc\n\nFix: write each setting as `key = value` (`docs/config.md` lists the keys).";
    UNKNOWN_CONFIG_KEY = "E0702" "unknown_config_key" error,
        "the project file has a key skelc does not know",
        "A key of `skelc.toml` is not one skelc reads. A misspelt key would otherwise be ignored silently, and its setting lost; the keys are `trc`, `allow`, `deny`, `scene-unit`, `maya-up`, `capture-up`, `fps`, `keep-zeros` and `params` (written with `-`, like the command-line flags).\n\nExample:\n\n    keep_zeros = true\n\nFix: correct the key (the help names the closest one), or remove it.";
    CONFIG_WRONG_TYPE = "E0703" "config_wrong_type" error,
        "a value in the project file has the wrong type",
        "A key of `skelc.toml` holds a value of another type than it takes: `trc`, `scene-unit` and `maya-up` take strings, `allow` and `deny` lists of strings, `fps` a whole number, `keep-zeros` `true` or `false`, `params` a string (a subject file) or a table (`[params]`).\n\nExample:\n\n    deny = \"warnings\"\n\nFix: write the value in the type the key takes, here the list `deny = [\"warnings\"]`.";
    INVALID_CONFIG_VALUE = "E0704" "invalid_config_value" error,
        "a value in the project file is not one the key accepts",
        "A key of `skelc.toml` has a value of the right type that it does not accept: a scene unit other than `mm`, `cm`, `m`; an up axis other than `y`, `z`; an `fps` that is not a whole number from 1 to 100000; a `deny` entry other than `warnings`; an empty `trc`.\n\nExample:\n\n    scene-unit = \"km\"\n\nFix: use one of the values the help lists.";
    CONFIG_CAPTURE_MISSING = "E0705" "config_capture_missing" error,
        "the capture named in the project file does not exist",
        "`trc` in `skelc.toml` names a capture that is not there (or a folder). Paths in the project file are relative to the folder that holds it, not to the current folder or the checked file.\n\nExample: `rigs/skelc.toml` holding `trc = \"takes/calibration.trc\"` names `rigs/takes/calibration.trc`.\n\nFix: correct the path, or remove `trc` and pass `--trc CAPTURE`.";
    CONFIG_UNKNOWN_LINT = "E0706" "config_unknown_lint" error,
        "`allow` in the project file names no lint",
        "An entry of `allow` in `skelc.toml` is not the name of a lint, so it would silence nothing. Lint names are the snake_case names in the brackets of a warning (`warning[W0001(unused_marker)]`); `skelc explain CODE` shows them too.\n\nExample:\n\n    allow = [\"unused_markers\"]\n\nFix: correct the name (the help names the closest lint).";
    UNREADABLE_CONFIG = "E0707" "unreadable_config" error,
        "the project file cannot be read as text",
        "`skelc.toml` was found but could not be read: it is not UTF-8 text, it is larger than 1 MiB, or the system refused to read it. Its settings are not used.\n\nFix: save the file as UTF-8 text (ASCII is UTF-8), check its permissions, or remove it.";
    PARAMS_FILE_MALFORMED = "E0716" "params_file_malformed" error,
        "a parameter file cannot be read as a Vicon subject or a Nexus `.mp` file",
        "`--params FILE` and the project file's `params = \"FILE\"` read a subject's measurements from a Vicon subject file (`.vsk`: XML whose root element is `KinematicModel`, the values in `Parameters/StaticParameter` and `Parameters/Parameter`) or a Vicon Nexus `.mp` file (one `$NAME = VALUE` a line). This file is neither, or a line of the `.mp` file is not of that form. The label shows where.\n\nExample (an `.mp` file):\n\n    LeftLegLength 940\n\nFix: write the line as `$LeftLegLength = 940`, or pass the subject's `.vsk`.";
    PARAM_NOT_A_NUMBER = "E0717" "param_not_a_number" error,
        "a parameter's value is not a number",
        "A parameter the skeleton declares (`param NAME: Length` or `: Number`) is given a value that is not a number: in a `.vsk` or `.mp` file, in the project file's `[params]` table, or on the command line (`--param NAME=VALUE`). Entries for parameters the skeleton does not declare are not read, so only a value the build would use is reported.\n\nExample (`--param LeftLegLength=tall`):\n\n    error[E0717]: the value of `LeftLegLength` is not a number: `tall`\n\nFix: write the measurement as a number (with its unit on the command line and in `[params]`: `940mm`).";
    PARAM_OUT_OF_RANGE = "E0718" "param_out_of_range" error,
        "a parameter's value is not finite or far too large",
        "A parameter's value is infinite, not a number (`NaN`), or larger in magnitude than 1e6 (a kilometre, for a Length in millimetres). No subject measurement is that large, and such a value would only turn every joint that uses it into nonsense or overflow.\n\nExample (a `.vsk`):\n\n    <StaticParameter NAME=\"LeftLegLength\" VALUE=\"1e400\"/>\n\nFix: correct the measurement.";
    UNKNOWN_PARAM = "E0719" "unknown_param" error,
        "`--param` names a parameter the skeleton does not declare",
        "`--param NAME=VALUE` gives a value to the parameter NAME, and the skeleton declares no parameter of that name. A misspelt name would otherwise leave the parameter at its default, unnoticed. (Entries of a `.vsk`, a `.mp` file or the project file's `[params]` that the skeleton does not declare are ignored: a subject file holds many values a skeleton does not use.)\n\nExample:\n\n    skelc build std/cgm --skeleton cgm --param LeftLegLenght=940mm ...\n\nFix: correct the name (the help names the closest parameter); `skelc tree` lists the skeleton's parameters.";
    PARAM_UNIT = "E0720" "param_unit" error,
        "a parameter's value has no unit, or one its type does not take",
        "A Length parameter takes a length with its unit (`940mm`, `94cm`, `0.94m`), on the command line and in the project file's `[params]` table, so that a value in the wrong unit cannot pass for millimetres. A Number takes a plain number, or an angle in degrees (`28.6deg`), which skelc turns into radians. (Vicon files give millimetres and radians, and need no unit.)\n\nExample:\n\n    skelc build std/cgm --skeleton cgm --param LeftLegLength=940 ...\n\nFix: add the unit, here `--param LeftLegLength=940mm`.";
    CONFIG_PARAMS_FILE_MISSING = "E0721" "config_params_file_missing" error,
        "the parameter file named in the project file does not exist",
        "`params = \"FILE\"` in `skelc.toml` names a subject file (`.vsk` or `.mp`) that is not there (or a folder). Paths in the project file are relative to the folder that holds it.\n\nExample: `rigs/skelc.toml` holding `params = \"subjects/59993.vsk\"` names `rigs/subjects/59993.vsk`.\n\nFix: correct the path, or remove `params` and pass `--params FILE`.";
    // ---- E08xx: glTF output -------------------------------------------------
    GLB_TO_TERMINAL = "E0801" "glb_to_terminal" error,
        "a binary glTF would be written to a terminal",
        "`--emit glb` writes the binary form of glTF, and without `-o` it goes to stdout. When stdout is a terminal, the bytes would only garble it, so skelc refuses before doing any work and writes nothing. Redirected to a file or a pipe, stdout is fine.\n\nExample:\n\n    skelc build human.skel --trc walk.trc --animate --emit glb\n\nFix: name the file (`-o walk.glb`), redirect stdout (`> walk.glb`), or write the text form (`--emit gltf`).";
    GLB_NAMED_GLTF = "E0802" "glb_named_gltf" error,
        "a binary glTF would be written to a `.gltf` file",
        "`--emit glb` writes the binary form of glTF, but the output's name ends in `.gltf`, the extension of the text form: readers choose the parser by the extension, and would fail on it. skelc refuses before doing any work. (`--emit gltf` chooses the form by the extension: `-o take.glb` writes binary, any other name text.)\n\nExample:\n\n    skelc build human.skel --trc walk.trc --emit glb -o walk.gltf\n\nFix: name the file `walk.glb`, or write `--emit gltf`.";
    KEY_TIMES_NOT_INCREASING = "E0803" "key_times_not_increasing" error,
        "the key times of a glTF animation do not increase",
        "glTF keys each frame at its time in seconds from the first animated frame, written as a 32-bit float, and requires every key to come strictly after the one before. In this capture the `Time` of a frame is not after the frame before's (time going backwards or repeating: a take stitched from several, a writer's bug), or two times are so close, so far from the first frame, that float32 cannot tell them apart (about 1 in 16 million of the time from the start).\n\nExample: a TRC whose rows 120 and 121 both have `Time` 1.19.\n\nFix: correct or resample the capture's time column, or animate a range without the problem (`--animate A..B`).";
    // ---- E081x: USD output --------------------------------------------------
    TIME_CODES_NOT_INCREASING = "E0810" "time_codes_not_increasing" error,
        "the time codes of a USD animation do not increase",
        "`--emit usda` keys each frame at the time code `1 + (t - t0) x fps`, where `t` is the frame's `Time` and `t0` the first animated frame's (the MEL's key times), written with 6 decimals, and USD's time samples must each come strictly after the one before. In this capture the `Time` of a frame is not after the frame before's (time going backwards or repeating: a take stitched from several, a writer's bug), or two frames are so close that their time codes are the same at 6 decimals.\n\nExample: a TRC whose rows 120 and 121 both have `Time` 1.19.\n\nFix: correct or resample the capture's time column, or animate a range without the problem (`--animate A..B`).";
    USDA_NAMED_BINARY = "E0811" "usda_named_binary" error,
        "a USD text layer would be written to a `.usdc` or `.usdz` file",
        "`--emit usda` writes USD's text format, but the output's name ends in `.usdc` (USD's binary format) or `.usdz` (a zipped package): USD chooses the reader by the extension, and would fail on text. skelc refuses before doing any work. `.usda` is the text format's own extension; `.usd` holds either, and readers look at the content.\n\nExample:\n\n    skelc build human.skel --trc walk.trc --animate --emit usda -o walk.usdc\n\nFix: name the file `walk.usda` (or `walk.usd`); convert it to binary with USD's own tools when a binary layer is wanted (`usdcat walk.usda -o walk.usdc`, or `Sdf.Layer.FindOrOpen(\"walk.usda\").Export(\"walk.usdc\")` in Python).";

    // ---- W00xx: static lints ------------------------------------------------
    UNUSED_MARKER = "W0001" "unused_marker" lint,
        "a marker of the set is used by no joint",
        "The skeleton's marker set lists a marker that no rule uses. Often a typo in a rule, or a set copied from another protocol. Only a marker set defined in the same file as the skeleton is checked: an imported set, such as `plug_in_gait` from `use \"std/markersets\"`, describes a whole capture protocol, and a skeleton may rightly use only part of it.\n\nExample:\n\n    markerset lab { LASI RASI LKNE }\n    skeleton s : lab { joint root = avg(LASI, RASI) }\n\nFix: use the marker, remove it from the set, or `allow unused_marker`.";
    UNPAIRED_JOINT = "W0002" "unpaired_joint" lint,
        "a left or right joint has no mirror partner",
        "A sided joint has no partner on the other side. The sides riggers write are recognised: `left_`/`right_`, `l_`/`r_`, `L_`/`R_` before the name; `_l`/`_r`, `_L`/`_R`, `_left`/`_right` after it; `left`/`right` and `Left`/`Right` as a camelCase word at either end (`leftFoot`, `LeftArm`, `footLeft`); and one capital side letter before a capitalized word (`LKnee`, `RShoulder`). A side is a whole word: `lower_back`, `rib`, `Lumbar`, `Leftover` and marker-like names (`LASI`) are not sided.\n\nUsually a forgotten or misspelled joint. In a skeleton that `extends` another, a `remove` that drops one side of a pair gives one warning on the `remove`, naming the skeleton and the joints it left unpaired (the base's joints as secondary labels); an inherited joint that was already unpaired in the base is the base's warning.\n\nExample:\n\n    skeleton pirate extends biped { remove right_hip }\n\nFix: add the partner, remove the other side too, or `allow unpaired_joint` for a deliberately asymmetric character.";
    LERP_FRACTION = "W0003" "lerp_fraction" lint,
        "a `lerp` fraction is outside [0, 1]",
        "`lerp(A, B, T)` with T outside [0, 1] extrapolates beyond A or B, which is rarely intended.\n\nFix: use a fraction between 0 and 1, or `allow lerp_fraction`.";
    UNUSED_LET = "W0004" "unused_let" lint,
        "a `let` that nothing uses",
        "A `let` names a value for rules, other `let`s and parameter defaults; one that none of them uses is most likely left over or misspelt where it was meant to be used.\n\nFix: use it, remove it, or `allow unused_let`.";
    UNUSED_PARAM = "W0005" "unused_param" lint,
        "a parameter that nothing uses",
        "A `param` is a subject measurement for rules, `let`s and other parameters' defaults; one that none of them uses asks the lab for a measurement that changes nothing.\n\nFix: use it, remove it, or `allow unused_param`.";

    // ---- W03xx: capture lints ----------------------------------------------
    TRC_HEADER_MISMATCH = "W0301" "trc_header_mismatch" lint,
        "the TRC header disagrees with the data",
        "A header count (`NumFrames`, `NumMarkers`) disagrees with what the file holds. The rows and names win.\n\nFix: none needed; re-export the capture to fix the header.";
    TRC_ODD_LAYOUT = "W0302" "trc_odd_layout" lint,
        "the TRC layout deviates from the usual form",
        "Something in the file's layout is unusual (a `Times` label, frame numbers that repeat or go back, time going backwards, data after an empty line). skelc reads it, but check the capture.\n\nFix: none needed if the data is right.";

    C3D_UNITS_ASSUMED = "W0310" "c3d_units_assumed" lint,
        "the C3D capture does not say its units",
        "POINT:UNITS is absent (SIMI and BTS writers omit it) or holds a unit skelc does not know, so skelc reads the coordinates as millimetres, the C3D default. If the capture is in metres or centimetres, the built skeleton is 1000 or 10 times too small.\n\nFix: pass `--capture-unit m` (or `cm`, `mm`) to say what the capture's unit is, or `allow c3d_units_assumed` once checked.";
    C3D_DUPLICATE_LABEL = "W0311" "c3d_duplicate_label" lint,
        "two points of the C3D capture have the same label",
        "Real C3D files often repeat labels (placeholder points, raw and processed copies). skelc reads every point, but a label that is repeated cannot be used by a rule (E0314 when one is).\n\nFix: none needed unless a rule uses the label; rename one point in POINT:LABELS to use it.";
    C3D_EMPTY_LABEL = "W0312" "c3d_empty_label" lint,
        "a point of the C3D capture has no label",
        "A point's entry in POINT:LABELS is blank (unnamed force-plate outputs, placeholders), or POINT:LABELS holds fewer labels than POINT:USED says there are points. skelc names such a point `point N` (its 1-based index); no rule can use it.\n\nFix: none needed; label the point in the capture to use it.";
    MODEL_MARKERS_NOT_IN_CAPTURE = "W0313" "model_markers_not_in_capture" lint,
        "markers of an imported model are not usable in the capture",
        "`skelc import MODEL --trc CAPTURE` draws every joint's rule only from the model's markers that the capture has, once. A marker the capture lacks (the medial knee and ankle markers of a gait protocol are taken off after the static trial) or labels two points is left out of every rule; the `.skel` names it in a comment above its joint and in the marker set. A segment left with none of its markers is placed like a segment without markers (halfway between its parent and the segment below it, or at its parent).\n\nExample: an OpenSim gait model imported against its walking trial, which has `R.Thigh.Upper`, `R.Thigh.Front` and `R.Thigh.Rear` but not `R.Knee.Lat` and `R.Knee.Med`: `joint femur_r = avg(\"R.Thigh.Upper\", \"R.Thigh.Front\", \"R.Thigh.Rear\")`.\n\nFix: none needed; import against a trial that has every marker (the static trial) to use them all.";

    C3D_POINTER_PAST_SECTION = "W0314" "c3d_pointer_past_section" lint,
        "a C3D parameter record points past the end of the parameter section",
        "Each record of the parameter section holds a pointer to the next one. Some writers (an SGI/MIPS integer file of the C3D.org samples) leave garbage in the last record's pointer: the record and its data lie well inside the section, the rest of the section is zeros, and the pointer points past the section's end. skelc reads the chain up to that record, as py-c3d and ezc3d do, and says at which byte the pointer is. Only a record whose own bytes do not fit in the section is damage (E0312).\n\nFix: none needed if the capture reads as expected (`skelc markers`); a C3D editor that rewrites the file repairs the pointer.";
    CAPTURE_CUT_SHORT = "W0315" "capture_cut_short" lint,
        "the capture ends in the middle of a frame",
        "The file stops inside a frame: a C3D whose data section ends inside a frame, or a TRC whose last row stops in the middle of a line (no line end, fewer cells than the other rows). A broken or interrupted transfer is the usual cause. skelc reads the whole frames before the cut and says which frame is the last whole one; the cut frame is not read, and its missing cells are not counted as marker gaps.\n\nFix: copy the file again from the capture system; the whole frames can be used as they are (`--frame`, `--animate A..B`).";

    // ---- W04xx: runtime lints ----------------------------------------------
    ZERO_LENGTH_BONE = "W0401" "zero_length_bone" lint,
        "a joint sits exactly on its parent",
        "The joint's position equals its parent's in the chosen frame, so the bone between them has no length and Maya cannot orient it.\n\nFix: change one of the rules.";
    MARKER_GAP = "W0402" "marker_gap" lint,
        "a needed marker has gaps in the capture",
        "A marker a rule needs is missing in some frames. The chosen frame is fine, but other frames would fail. Every encoding of a gap counts: empty cells, NaN, and an exact (0, 0, 0) triple (which several writers use for gaps; `--keep-zeros` reads it as data instead). The notes list the frames (runs of consecutive rows) and how the gaps are written, so one warning covers every gap of a marker whatever its encoding. `skelc build` reports the gaps in the frames it read to reach the pose (with `--animate`, in the animated frames instead, which it interpolates over); `skelc check --trc` reads the whole capture and reports them all.\n\nFix: fill the gaps in the capture, or add an `else` fallback (for a rule that has one, end its `else` chain with an alternative that does not need the marker).";
    MARKER_AT_ORIGIN = "W0403" "marker_at_origin" lint,
        "a marker is exactly at the origin",
        "With `--keep-zeros`, an exact (0, 0, 0) triple is read as a position, and a marker the chosen frame uses sits there. Without `--keep-zeros` such a triple is a gap (reported with W0402, `marker_gap`), so this warning only appears when zeros are kept: a marker at exactly the origin is almost always a gap written as zeros by the exporting tool.\n\nFix: build without `--keep-zeros` if the capture writes its gaps as zeros, or choose another frame.";
    JOINT_SHADOWS_MARKER = "W0404" "joint_shadows_marker" lint,
        "a joint has the name of a capture marker",
        "In a skeleton without a marker set, a name in a rule means the joint when a joint has that name, and the capture's marker otherwise. A joint named like a marker of the capture therefore hides that marker from every rule, silently. (With a marker set, a name that is both is error E0207.)\n\nExample:\n\n    skeleton s { joint LKNE = avg(LASI, RASI) { joint shin = LKNE } }\n\nbuilt on a capture with a marker `LKNE`: `shin` is placed on the joint, not on the marker.\n\nFix: rename the joint (joints are usually named in words, `left_knee`), or give the skeleton a marker set (`skeleton s : plug_in_gait`) so that names are checked; or `allow joint_shadows_marker`.";
    UP_AXIS_MISMATCH = "W0405" "up_axis_mismatch" lint,
        "the skeleton's `up` axis disagrees with the pose",
        "The pose the skeleton was built in (with `check --trc`, the first complete frame) does not stand along the capture's vertical axis: the skeleton's `up` (`y` unless `up = ...` says otherwise), or the axis `--capture-up` or `capture-up` in `skelc.toml` gives.\n\nskelc follows the skeleton's spine: from the root, the joint below it that is not sided (not `left_*`, `r_*`, `LeftArm`, ...) with the most joints below it, and so on down to a joint with no unsided child, normally the head. When the direction from the root to that joint is more than 60 degrees away from `up`, the lint fires and names the axis that direction is closest to; `-z` means the head is below the root along `z`. A spine of fewer than two bones in a skeleton with left and right joints (a Vicon subject imported with `skelc import`) is judged from the root toward the highest joint instead: the unsided joint farthest from the root. Other spines of fewer than two bones, and spines whose end is closer to the root than a tenth of the skeleton's size, are not checked. When `collinear` rules land outside their segments because of the wrong axis, a note names them instead of a `collinear_outside` warning each.\n\nExample: a Z-up capture (most lab systems, OpenSim after rotation) with a skeleton that keeps the default `up = y`: the spine lies along `z`, and `collinear` heights, `.up` and Maya's axes all come out wrong.\n\nFix: say the capture's axis with `--capture-up z` (the suggested axis) or `capture-up = \"z\"` in `skelc.toml`, which leave the skeleton's file alone (a std skeleton cannot be edited); in your own skeleton, `up = z` or `up = auto` (the axis the rest pose stands along) does it too. When the suggestion is a negative axis, the capture is upside down along it, which `up` cannot express: re-export the capture with a positive vertical axis. A character that is not upright in that pose (lying, crawling): `allow up_axis_mismatch`.";
    IMPLAUSIBLE_SCALE = "W0406" "implausible_scale" lint,
        "the skeleton's size is implausible in the capture's unit",
        "The skeleton's size in the pose it was built in (with `check --trc`, the first complete frame), read in the unit the capture declares (`Units` in its header), is outside 0.3 m to 3 m. The size is the longest side of the box around every joint: a standing human's height, a T-pose's arm span. Skeletons of fewer than three joints are not checked.\n\nA capture whose header says `mm` but whose values are metres gives a character 1.7 mm tall; one that says `m` but holds millimetres, one 1.7 km tall. The message names the unit (`mm`, `cm` or `m`) that would give a plausible size, the one closest to a typical 1.7 m.\n\nExample: a TRC exported with `Units mm` whose LASI is at `0.12 0.95 0.31`.\n\nFix: correct the `Units` value in the capture's header (line 3) to the unit of its values, and re-export it if the tool that wrote it is wrong. For a very small or very large character: `allow implausible_scale`.";
    COLLINEAR_OUTSIDE = "W0407" "collinear_outside" lint,
        "a `collinear` point lies far outside its segment",
        "`collinear(A, B, at = H)` puts the joint on the line through A and B, at height H. In the pose the skeleton was built in (with `check --trc`, the first complete frame), that point lies outside the segment from A to B by more than the segment's length: H is not between the heights of A and B, and more than A-to-B's own height difference away from the nearer one. That is almost always a rule on the wrong points (a marker of another body part, a joint of the other side), not an extrapolation meant on purpose.\n\nExample:\n\n    joint back1 = collinear(throat, head, at = LASI)\n\ntakes the neck's line (throat to head) where the trunk's (root to throat) was meant: extended down to the height of the pelvis, it ends about two and a half neck lengths below the throat, in front of or behind the body.\n\nFix: base the rule on the two points the joint lies between, with a height between theirs; or `allow collinear_outside`.";
    DEGENERATE_ORIENT = "W0410" "degenerate_orient" lint,
        "a joint fell back to swing-only orientation",
        "A joint with an up point (by default its second child) turns its local Y axis toward it. When the up point lies within 1 degree of the aim line (the line from the joint to its aim point, by default its first child), it says nothing about the twist about the bone, so skelc turns the joint by the shortest swing that aims it, carrying its twist from its parent (\"swing only\"). In the rest pose that holds for every frame; in a frame of an animation, for that frame. A joint whose aim point coincides with it in a frame is carried rigidly by its parent there; those frames count too.\n\nThe twist of the joint about its bone is then not measured, so a spine twisting about its own axis, for example, looks stiff.\n\nFix: choose a rest pose where the second child lies off the aim line, or `allow degenerate_orient` when the twist does not matter (a straight leg whose knee and ankle are children of the hip).";
    BONE_STRETCH = "W0411" "bone_stretch" lint,
        "a bone's rule length departs far from its rest length",
        "An animated skeleton keeps every bone at its length in the rest pose. In some frames the distance between the joint's rule and its parent's departs from that length by more than 20% and more than 1 cm, so the moving joint is drawn far from where its rule puts it. Usual causes: a rule on a marker of another body part, two markers swapped in part of the take, a marker jumping (a mislabelled marker in the capture), or a capture unit that is wrong.\n\nThe message names the frame where the departure is largest.\n\nFix: check the rule and its markers in that frame; or `allow bone_stretch`.";
    IRREGULAR_RATE = "W0412" "irregular_rate" lint,
        "the capture's time steps are irregular, and a BVH holds one frame time",
        "A BVH file says one `Frame Time` for all its frames (1 / the capture's `DataRate`). In this capture at least one step of the `Time` column is more than 1% off that frame time (dropped frames, a capture stitched from several takes, a wrong `DataRate`), so the BVH plays those frames at the wrong times. MEL and JSON keep each frame's own time.\n\nFix: resample the capture to a constant rate, correct its `DataRate`, or `allow irregular_rate`.";
    UNUSED_ORIENT_UP = "W0413" "unused_orient_up" lint,
        "an `orient up` on a joint without an aim point is not used",
        "A joint's up point turns its Y axis toward it about its X axis, which points at its aim point. A leaf (a joint without children) has no default aim, so without `orient aim = ...` it has no X axis of its own: it keeps its parent's axes and turns with it, and its `up` says nothing.\n\nExample:\n\n    joint ankle = LANK {\n        orient up = LTOE\n    }\n\nFix: give the joint an aim too (`orient aim = LTOE, up = LHEE`), or remove the `up`; `allow unused_orient_up` to keep it.";

    // ---- W05xx: XML lints ---------------------------------------------------
    WINDOWS_1252_TEXT = "W0530" "windows_1252_text" lint,
        "an OpenSim model's free text holds bytes that are not UTF-8, read as Windows-1252",
        "An `.osim` file is UTF-8, but editors and lab tools on Windows often write its free text in Windows-1252, where `é` is the one byte 0xE9. Where such a byte lies in free text, which no joint, body or marker is read from (the text of `<credits>` and `<publications>`, and comments), skelc reads it as its Windows-1252 character and imports the model. Anywhere else (a name, a number, a tag) the file is refused as not UTF-8 (E0001).\n\nExample:\n\n    <publications>Ren\\xE9 Descartes</publications>\n\nFix: re-save the model as UTF-8; or `allow windows_1252_text`.";

    // ---- W08xx: glTF lints --------------------------------------------------
    KEY_TIME_PRECISION = "W0801" "key_time_precision" lint,
        "float32 moves some glTF key times by more than 1% of a frame step",
        "glTF writes key times as 32-bit floats, which hold about 7 significant digits: the further a key is from the first animated frame, the coarser its time. In this take some keys move by more than 1% of the step to their neighbour, so the animation plays those frames slightly early or late (a long take at a high rate: at 100 Hz, after about 28 minutes; at 1000 Hz, after about 3).\n\nFix: animate a shorter range (`--animate A..B`), several takes as several files; or `allow key_time_precision` when the jitter does not matter.";
    PICTURE_FACING_UNKNOWN = "W0805" "picture_facing_unknown" lint,
        "the picture cannot tell which way the character faces",
        "`--emit svg` draws the character's own views: its left is the mean level direction from each right joint to its mirror partner on the left (sides as `unpaired_joint` reads them: `left_knee`/`right_knee`, `knee_l`/`knee_r`, `LeftKnee`/`RightKnee`, ...), its front is left x up, and the front view looks at its front, so that its left side is on the right of the picture. Here that direction is unknown: no sided joint has its partner, or in the drawn pose every left joint is straight above or below its partner (or the pairs point opposite ways). The picture then uses the scene's axes (+X the character's left, +Z its front in a Y-up scene, -Y in a Z-up scene) (without pairs, every joint also has the colour of joints without a side).\n\nExample:\n\n    skeleton spine { joint root = SACR { joint chest = CLAV { joint head = LFHD } } }\n\nFix: name mirror joints by a side convention, draw another pose (`--frame N`), or `allow picture_facing_unknown` for a character without sides.";
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registry_is_sorted_and_unique() {
        for pair in ALL.windows(2) {
            assert!(
                pair[0].id < pair[1].id,
                "{} before {}",
                pair[0].id,
                pair[1].id
            );
        }
        let mut names: Vec<_> = ALL.iter().map(|c| c.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), ALL.len());
    }

    /// Every explanation ends in a fix, and the one for E0201 lists the
    /// std files skelc really ships.
    #[test]
    fn explanations_say_the_fix_and_name_the_std_files() {
        for code in ALL {
            assert!(code.explanation.contains("Fix:"), "{}", code.id);
        }
        for (name, _) in crate::std_skeletons::FILES {
            let listed = format!("`std/{name}`");
            assert!(UNRESOLVED_IMPORT.explanation.contains(&listed), "{listed}");
        }
    }

    #[test]
    fn errors_are_e_and_warnings_are_w() {
        for code in ALL {
            let expected = if code.id.starts_with('E') {
                Severity::Error
            } else {
                Severity::Warning
            };
            assert_eq!(code.severity, expected, "{}", code.id);
        }
    }
}
