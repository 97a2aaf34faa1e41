//! The std skeletons shipped inside the binary (`std-skeletons/*.skel`),
//! loaded with `use "std/NAME"`.

/// Every std file: its name after `std/`, and its text.
pub static FILES: &[(&str, &str)] = &[
    ("human", include_str!("../std-skeletons/human.skel")),
    (
        "markersets",
        include_str!("../std-skeletons/markersets.skel"),
    ),
];

/// The text of `std/NAME`, if skelc ships it.
pub fn get(name: &str) -> Option<&'static str> {
    FILES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
}
