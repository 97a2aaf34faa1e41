//! Every real capture in `tests/data/trc/` read end to end:
//! marker count, names, frame count and sampled values, the expectations
//! taken from each file's text (a naive split of the row on TABs, checked
//! by hand), plus the warnings each file deserves.

use std::fs::File;
use std::io::{BufReader, Read};

use skelc::capture::{Frame, TrcReader};
use skelc::diagnostics::render;
use skelc::source::SourceMap;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/trc/");

struct Real {
    file: &'static str,
    markers: usize,
    first: &'static str,
    last: &'static str,
    frames: u64,
    /// A row in the middle of the data: its 1-based line and Frame#.
    line: usize,
    frame: i64,
    /// Marker name and its X, Y, Z cells as written in that row (`None`
    /// where the file leaves the marker empty or NaN).
    samples: &'static [(&'static str, Option<[&'static str; 3]>)],
}

const REAL: &[Real] = &[
    Real {
        file: "cali_rain_day_xyz_HOLISTIC.trc",
        markers: 75,
        first: "left_ankle",
        last: "right_wrist_pose",
        frames: 133,
        line: 73,
        frame: 75,
        samples: &[
            (
                "left_ankle",
                Some([
                    "-0.7787983529778479",
                    "-0.0614791809623726",
                    "1.3309012246956138",
                ]),
            ),
            (
                "mouth_right",
                Some([
                    "0.3882742056649474",
                    "-0.1273303423940519",
                    "1.55774759089271",
                ]),
            ),
        ],
    },
    Real {
        file: "hsorby_test_file_05.trc",
        markers: 8,
        first: "PEL_MO",
        last: "HED_MP",
        frames: 4,
        line: 9,
        frame: 230,
        samples: &[
            ("PEL_MO", Some(["240.20100", "-1033.96997", "951.64099"])),
            ("HED_MO", None),
        ],
    },
    Real {
        file: "hsorby_test_file_06_2tab_one_space.trc",
        markers: 9,
        first: "gu",
        last: "ai",
        frames: 1091,
        line: 551,
        frame: 545,
        samples: &[
            ("gu", Some(["-83.486", "57.404", "120.726"])),
            ("centijc7", Some(["-46.816", "31.938", "-8.669"])),
        ],
    },
    Real {
        file: "moct_vicon_generated_static_01.trc",
        markers: 28,
        first: "L_ASIS",
        last: "L_Toe_Lat",
        frames: 400,
        line: 206,
        frame: 200,
        samples: &[
            ("L_ASIS", Some(["-1219.079", "1000.2997", "-1908.6731"])),
            (
                "L_Shank_Rear",
                Some(["-1414.4371", "290.76475", "-1808.0984"]),
            ),
        ],
    },
    Real {
        file: "nimble_LaiArnoldSubject6_walking1.trc",
        markers: 51,
        first: "r_knee",
        last: "L_HJC_reg",
        frames: 143,
        line: 78,
        frame: 72,
        samples: &[
            ("r_knee", Some(["654.07073", "461.18141", "-71.84053"])),
            ("L_thigh4", Some(["877.25311", "632.12768", "-371.58920"])),
        ],
    },
    Real {
        file: "nimble_OpenCapUnfiltered_walking2.trc",
        markers: 51,
        first: "C7",
        last: "r_toe",
        frames: 136,
        line: 75,
        frame: 69,
        samples: &[
            ("C7", Some(["0.597923", "1.54235", "-0.29847"])),
            ("R_HJC", None),
        ],
    },
    Real {
        file: "nimble_WeirdFormatTests_markers.trc",
        markers: 61,
        first: "LFHD",
        last: "LWRA",
        frames: 281,
        line: 147,
        frame: 141,
        samples: &[
            ("LFHD", Some(["0.27027", "1.6015", "-0.30409"])),
            ("LASI", Some(["0.16005", "1.0056", "-0.31891"])),
        ],
    },
    Real {
        file: "osc_dataWithBlanksForMissingMarkers.trc",
        markers: 40,
        first: "LTH3",
        last: "RKJC",
        frames: 464,
        line: 239,
        frame: 233,
        samples: &[
            ("LTH3", Some(["3030.14160", "448.87830", "642.86469"])),
            ("LMT1", None),
        ],
    },
    Real {
        file: "osc_dataWithEformat.trc",
        markers: 14,
        first: "RFAsuperior",
        last: "RFAulna",
        frames: 5,
        line: 8,
        frame: 3,
        samples: &[
            ("RFAsuperior", Some(["-2.73E-01", "7.45E-02", "-1.57E+00"])),
            ("C7", Some(["1.05E-01", "3.35E-01", "-1.76E+00"])),
        ],
    },
    Real {
        file: "osc_dataWithNaNsOfDifferentCases.trc",
        markers: 14,
        first: "toe",
        last: "lASIS",
        frames: 5,
        line: 8,
        frame: 3,
        samples: &[
            ("toe", Some(["175.819695", "-333.810091", "33.154368"])),
            ("medKnee", Some(["169.680580", "61.808940", "231.423259"])),
        ],
    },
    Real {
        file: "osc_std_walking2_markers.trc",
        markers: 44,
        first: "RTH1",
        last: "RKJC",
        frames: 126,
        line: 70,
        frame: 64,
        samples: &[
            ("RTH1", Some(["177.95", "352.49", "903.44"])),
            ("RASI", Some(["212.79", "420.62", "1053.3"])),
        ],
    },
    Real {
        file: "osm_Gait2354_subject01_walk1.trc",
        markers: 41,
        first: "R.ASIS",
        last: "Top.Head",
        frames: 151,
        line: 82,
        frame: 76,
        samples: &[
            ("R.ASIS", Some(["588.907170", "1051.901120", "176.095110"])),
            (
                "L.Midfoot.Sup",
                Some(["942.395450", "128.584300", "-14.682410"]),
            ),
        ],
    },
    Real {
        file: "osm_Rajagopal_motion_capture_run.trc",
        markers: 42,
        first: "LPSI",
        last: "LASI",
        frames: 510,
        line: 262,
        frame: 278,
        samples: &[
            ("LPSI", Some(["848.059310", "1114.179340", "-432.454948"])),
            ("RUA1", Some(["825.664746", "1467.232384", "-159.101133"])),
        ],
    },
    Real {
        file: "osm_Rajagopal_motion_capture_walk.trc",
        markers: 41,
        first: "R.Shoulder",
        last: "L.Toe",
        frames: 238,
        line: 126,
        frame: 120,
        samples: &[
            ("R.Shoulder", Some(["844.182", "1528.640", "-104.566"])),
            ("R.Knee", Some(["1026.634", "552.840", "-96.298"])),
        ],
    },
    Real {
        file: "osm_arm26_elbow_flex.trc",
        markers: 3,
        first: "r_acromion",
        last: "r_radius_styloid",
        frames: 121,
        line: 67,
        frame: 61,
        samples: &[
            (
                "r_acromion",
                Some(["-13.01630051", "839.54369949", "169.5436995"]),
            ),
            (
                "r_humerus_epicondyle",
                Some(["-12.53037089", "502.6146291", "200.0146291"]),
            ),
        ],
    },
    Real {
        file: "p2s_BalancingTrial_0-100_filt_butterworth_LSTM.trc",
        markers: 64,
        first: "RHip",
        last: "L_mwrist_study",
        frames: 100,
        line: 57,
        frame: 51,
        samples: &[
            ("RHip", Some(["-0.2269102", "0.9687519", "-1.0180764"])),
            (
                "L_knee_study",
                Some(["-0.0020818", "0.4713009", "-0.8863800"]),
            ),
        ],
    },
    Real {
        file: "p2s_Standing_for_Scaling.trc",
        markers: 21,
        first: "RHip",
        last: "LWrist",
        frames: 25,
        line: 18,
        frame: 13,
        samples: &[
            (
                "RHip",
                Some([
                    "0.07765187123395625",
                    "0.8971223857463981",
                    "-0.9678580072367707",
                ]),
            ),
            (
                "LSmallToe",
                Some([
                    "-0.24709767808745725",
                    "0.015797702833312388",
                    "-1.0278294359970155",
                ]),
            ),
        ],
    },
];

/// The warning codes each file is expected to produce.
fn expected_codes(file: &str) -> Vec<&'static str> {
    match file {
        // 132 declared, 133 rows; 50 declared, 25 rows.
        "cali_rain_day_xyz_HOLISTIC.trc" | "p2s_Standing_for_Scaling.trc" => vec!["W0301"],
        // `Times` instead of `Time`.
        "nimble_WeirdFormatTests_markers.trc" => vec!["W0302"],
        _ => vec![],
    }
}

#[test]
fn every_real_capture_reads_with_its_names_frames_and_values() {
    let on_disk = std::fs::read_dir(DIR)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".trc"))
        .count();
    // Every file but the comma-separated one is in the table (that one has
    // its own test below).
    assert_eq!(
        REAL.len() + 1,
        on_disk,
        "a real capture is missing from the table"
    );
    for real in REAL {
        let path = format!("{DIR}{}", real.file);
        let mut sources = SourceMap::new();
        let input = BufReader::new(File::open(&path).unwrap());
        let (mut reader, mut diagnostics) = match TrcReader::open(real.file, input, &mut sources) {
            Ok(opened) => opened,
            Err(errors) => panic!(
                "{}: {}",
                real.file,
                render::human(&errors[0], &sources, false)
            ),
        };
        let header = reader.header().clone();
        assert_eq!(header.markers.len(), real.markers, "{}", real.file);
        assert_eq!(header.markers[0].name, real.first, "{}", real.file);
        assert_eq!(
            header.markers[real.markers - 1].name,
            real.last,
            "{}",
            real.file
        );
        // The span of each name holds the name.
        for marker in &header.markers {
            assert_eq!(sources.slice(marker.span), marker.name, "{}", real.file);
        }
        let mut frame = Frame::default();
        let mut sampled = false;
        while reader
            .next_frame(&mut frame, &mut sources)
            .unwrap_or_else(|d| panic!("{}", render::human(&d, &sources, false)))
        {
            assert_eq!(frame.positions.len(), real.markers, "{}", real.file);
            if frame.line == real.line {
                sampled = true;
                assert_eq!(frame.number, real.frame, "{}", real.file);
                for (name, cells) in real.samples {
                    let index = header.marker_index(name).unwrap();
                    let expected = cells.map(|c| {
                        glam::DVec3::new(
                            c[0].parse().unwrap(),
                            c[1].parse().unwrap(),
                            c[2].parse().unwrap(),
                        )
                    });
                    assert_eq!(
                        frame.positions[index], expected,
                        "{} line {} marker {name}",
                        real.file, real.line
                    );
                }
            }
        }
        assert!(
            sampled,
            "{}: line {} was not read as a frame",
            real.file, real.line
        );
        assert_eq!(reader.rows_read(), real.frames, "{}", real.file);
        diagnostics.extend(reader.finish(&mut sources));
        let codes: Vec<_> = diagnostics.iter().map(|d| d.code.id).collect();
        assert_eq!(codes, expected_codes(real.file), "{}", real.file);
    }
}

#[test]
fn the_comma_separated_capture_is_refused_with_its_own_diagnostic() {
    let file = "pyomeca_markers_commas.trc";
    let mut sources = SourceMap::new();
    let input = BufReader::new(File::open(format!("{DIR}{file}")).unwrap());
    let errors = TrcReader::open(file, input, &mut sources).err().unwrap();
    assert_eq!(errors.len(), 1);
    assert_eq!(errors[0].code.id, "E0302");
    // The rendered error quotes the file's first line, which is its input.
    let rendered = render::human(&errors[0], &sources, false);
    insta::assert_snapshot!("comma_separated", rendered);
}

/// Counts the bytes a reader hands out.
struct Counting<R> {
    inner: R,
    bytes: std::rc::Rc<std::cell::Cell<usize>>,
}

impl<R: Read> Read for Counting<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.bytes.set(self.bytes.get() + n);
        Ok(n)
    }
}

#[test]
fn picking_the_first_frame_does_not_read_the_rest_of_the_file() {
    let path = format!("{DIR}osm_Rajagopal_motion_capture_run.trc");
    let size = std::fs::metadata(&path).unwrap().len() as usize;
    let bytes = std::rc::Rc::new(std::cell::Cell::new(0));
    let input = BufReader::with_capacity(
        8192,
        Counting {
            inner: File::open(&path).unwrap(),
            bytes: bytes.clone(),
        },
    );
    let mut sources = SourceMap::new();
    let (mut reader, _) = TrcReader::open("run.trc", input, &mut sources).unwrap();
    let mut frame = Frame::default();
    assert!(reader.next_frame(&mut frame, &mut sources).unwrap());
    assert_eq!(frame.number, 23);
    assert!(
        bytes.get() <= 16 * 1024,
        "read {} of {size} bytes for one frame",
        bytes.get()
    );
    // Stopping early gives no whole-file warnings.
    assert!(reader.finish(&mut sources).is_empty());
}
