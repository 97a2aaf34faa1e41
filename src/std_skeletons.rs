//! The std skeletons shipped inside the binary (`std-skeletons/*.skel`),
//! loaded with `use "std/NAME"`.

/// Every std file: its name after `std/`, and its text.
pub static FILES: &[(&str, &str)] = &[
    ("human", include_str!("../std-skeletons/human.skel")),
    (
        "markersets",
        include_str!("../std-skeletons/markersets.skel"),
    ),
    (
        "opensim_gait",
        include_str!("../std-skeletons/opensim_gait.skel"),
    ),
    ("pose2sim", include_str!("../std-skeletons/pose2sim.skel")),
    ("rajagopal", include_str!("../std-skeletons/rajagopal.skel")),
];

/// The name after `std/` of a std file named `std/NAME` (or
/// `std/NAME.skel`), as a path or as a source's name; None for any other.
pub fn std_name(source: &str) -> Option<&'static str> {
    let name = source.strip_prefix("std/")?;
    let name = name.strip_suffix(".skel").unwrap_or(name);
    FILES.iter().map(|(n, _)| *n).find(|n| *n == name)
}

/// The text of `std/NAME`, if skelc ships it.
pub fn get(name: &str) -> Option<&'static str> {
    FILES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
}
