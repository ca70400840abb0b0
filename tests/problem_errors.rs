//! Bad input gets one clear message naming the file, the line, the field and what was
//! expected; the CLI exits with code 2 and writes nothing.

use std::process::Command;

use dither_opt::problem::{LoadedProblem, SourceText, CASE_STUDY_TOML};

use crate::problem_edits::{
    assert_error_at, insert_after, line_of, load_edited, message, replace_in_entry, replace_line,
};

#[test]
fn the_case_study_loads() {
    let loaded = LoadedProblem::case_study().expect("the built-in case study is valid");
    assert_eq!(loaded.problem.name, "paper-r220-freight");
    assert_eq!(loaded.hash.len(), 64);
}

#[test]
fn negative_force_names_file_line_field_and_unit() {
    let edit = replace_line("normal_force", "normal_force = -67.8e3");
    let text = edit(CASE_STUDY_TOML);
    let err = load_edited(edit).unwrap_err();
    let msg = message(&err);
    let line = line_of(&text, "normal_force = -67.8e3");
    assert!(msg.starts_with(&format!("edited.toml:{line}:")), "{msg}");
    assert!(msg.contains("operating.normal_force"), "{msg}");
    assert!(
        msg.contains("within [1000, 500000]") && msg.contains(" N"),
        "{msg}"
    );
    assert!(msg.contains("-67800"), "{msg}");
}

#[test]
fn zero_speed_is_rejected_with_its_unit() {
    let err = load_edited(replace_line("speed_kmh", "speed_kmh = 0.0")).unwrap_err();
    let msg = message(&err);
    assert!(
        msg.contains("operating.speed_kmh") && msg.contains("km/h"),
        "{msg}"
    );
}

#[test]
fn nan_and_infinity_are_rejected() {
    for bad in ["nan", "inf"] {
        let err = load_edited(replace_line(
            "normal_force",
            &format!("normal_force = {bad}"),
        ))
        .unwrap_err();
        let msg = message(&err);
        assert!(
            msg.contains("operating.normal_force") && msg.contains("finite"),
            "{msg}"
        );
    }
}

#[test]
fn missing_required_field_names_the_field_and_table() {
    let edit = |t: &str| {
        t.lines()
            .filter(|l| !l.trim_start().starts_with("lateral_creepage"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    let err = load_edited(edit).unwrap_err();
    let msg = message(&err);
    assert!(msg.contains("missing field `lateral_creepage`"), "{msg}");
    assert!(msg.contains("operating"), "{msg}");
    assert!(msg.starts_with("edited.toml:"), "{msg}");
}

#[test]
fn wrong_type_names_the_key_and_line() {
    let edit = replace_line("speed_kmh", "speed_kmh = \"fast\"");
    let text = edit(CASE_STUDY_TOML);
    let line = line_of(&text, "speed_kmh = \"fast\"");
    let err = load_edited(edit).unwrap_err();
    let msg = message(&err);
    assert!(msg.starts_with(&format!("edited.toml:{line}:")), "{msg}");
    assert!(msg.contains("operating.speed_kmh"), "{msg}");
    assert!(msg.contains("expected a number in km/h"), "{msg}");
}

#[test]
fn unknown_key_is_an_error() {
    let edit = replace_line("speed_kmh", "speed_kmh = 45.0\nspeeed = 3");
    let text = edit(CASE_STUDY_TOML);
    let line = line_of(&text, "speeed = 3");
    let err = load_edited(edit).unwrap_err();
    let msg = message(&err);
    assert!(msg.contains("unknown field `speeed`"), "{msg}");
    assert!(msg.starts_with(&format!("edited.toml:{line}:")), "{msg}");
}

#[test]
fn frequency_range_with_min_not_below_max_is_rejected() {
    let edit = replace_line("frequency_hz", "frequency_hz = [20000.0, 1000.0]");
    let err = load_edited(edit).unwrap_err();
    let msg = message(&err);
    assert!(
        msg.contains("design.frequency_hz") && msg.contains("min < max"),
        "{msg}"
    );
}

#[test]
fn too_coarse_time_step_says_the_minimum_sample_rate() {
    let edit = |t: &str| t.replace("[simulation]", "[simulation]\nsample_rate_hz = 50000.0");
    let err = load_edited(edit).unwrap_err();
    let msg = message(&err);
    assert!(msg.contains("simulation.sample_rate_hz"), "{msg}");
    assert!(msg.contains("at least 200000 Hz"), "{msg}");
}

#[test]
fn cli_exits_2_and_writes_nothing_on_bad_input() {
    let dir = tempfile::tempdir().expect("temp dir");
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        CASE_STUDY_TOML.replace("speed_kmh = 45.0", "speed_kmh = -45.0"),
    )
    .expect("write");
    let out = Command::new(env!("CARGO_BIN_EXE_dither-opt"))
        .arg("check")
        .arg(&bad)
        .current_dir(dir.path())
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("bad.toml:") && stderr.contains("operating.speed_kmh"),
        "{stderr}"
    );
    let entries: Vec<_> = std::fs::read_dir(dir.path()).expect("dir").collect();
    assert_eq!(entries.len(), 1, "only the input file remains");
}

#[test]
fn cli_check_prints_the_resolved_case_study() {
    let out = Command::new(env!("CARGO_BIN_EXE_dither-opt"))
        .arg("check")
        .output()
        .expect("run");
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("slip velocity"), "{stdout}");
    assert!(stdout.contains("paper-r220-freight"), "{stdout}");
}

#[test]
fn malformed_modal_file_is_bad_input_with_its_own_line() {
    let dir = tempfile::tempdir().expect("temp dir");
    let example = include_str!("../problems/wheel-modes-example.csv");
    // Break the first mode row's frequency.
    let broken: String = example
        .lines()
        .map(|l| {
            if l.starts_with("113.137,") {
                l.replacen("113.137", "fast", 1)
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let bad_line = broken
        .lines()
        .position(|l| l.starts_with("fast,"))
        .expect("row")
        + 1;
    std::fs::write(dir.path().join("modes.csv"), broken).expect("write csv");
    let problem = CASE_STUDY_TOML.replace("[wheel]", "[wheel]\nmodal_file = \"modes.csv\"");
    let path = dir.path().join("p.toml");
    std::fs::write(&path, problem).expect("write problem");
    let out = Command::new(env!("CARGO_BIN_EXE_dither-opt"))
        .arg("stability")
        .arg(&path)
        .output()
        .expect("run");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains(&format!("modes.csv:{bad_line}:")),
        "{stderr}"
    );
    assert!(stderr.contains("wheel.modal_file"), "{stderr}");
}

#[test]
fn friction_memory_time_is_checked_with_its_unit_and_its_rule_name() {
    let edit = replace_line("memory_time", "memory_time = -1e-3");
    let text = edit(CASE_STUDY_TOML);
    let msg = message(&load_edited(edit).unwrap_err());
    let line = line_of(&text, "memory_time = -1e-3");
    assert!(msg.starts_with(&format!("edited.toml:{line}:")), "{msg}");
    assert!(msg.contains("contact.friction.memory_time"), "{msg}");
    assert!(msg.contains("positive") && msg.contains(" s"), "{msg}");
    let msg = message(
        &load_edited(replace_line("memory_time", "memory_time = \"transit\"")).unwrap_err(),
    );
    assert!(
        msg.contains("memory_time") && msg.contains("contact-transit"),
        "{msg}"
    );
}

#[test]
fn amplitude_range_of_an_actuator_names_the_entry_and_the_unit() {
    // A name that is not in the catalogue (the shipped rail-stack line renamed).
    let edit = replace_line("rail-stack = [", "rail-stak = [0.5, 10.0]");
    let text = edit(CASE_STUDY_TOML);
    let msg = message(&load_edited(edit).unwrap_err());
    let line = line_of(&text, "rail-stak = [0.5, 10.0]");
    assert!(msg.starts_with(&format!("edited.toml:{line}:")), "{msg}");
    assert!(
        msg.contains("design.amplitude_v_by_actuator.rail-stak") && msg.contains("rail-stack"),
        "{msg}"
    );
    // A known name with a range that is not increasing.
    let edit = replace_line("wheel-patches = [", "wheel-patches = [20.0, 5.0]");
    let msg = message(&load_edited(edit).unwrap_err());
    assert!(
        msg.contains("design.amplitude_v_by_actuator.wheel-patches") && msg.contains(" V"),
        "{msg}"
    );
}

#[test]
fn background_with_an_unknown_band_is_refused_at_its_key() {
    let edit = insert_after(
        "[listener.background]",
        "bands_hz = [50.0, 63.0, 1100.0]\nlevels_db = [60.0, 60.0, 60.0]",
    );
    let text = edit(CASE_STUDY_TOML);
    let msg = message(&load_edited(edit).unwrap_err());
    let line = line_of(&text, "bands_hz = [50.0, 63.0, 1100.0]");
    assert!(msg.starts_with(&format!("edited.toml:{line}:")), "{msg}");
    assert!(msg.contains("listener.background.bands_hz"), "{msg}");
    assert!(msg.contains("1100") && msg.contains("nominal"), "{msg}");
}

#[test]
fn background_missing_bands_of_the_analysis_band_is_refused() {
    let edit = insert_after(
        "[listener.background]",
        "bands_hz = [50.0, 63.0]\nlevels_db = [60.0, 60.0]",
    );
    let text = edit(CASE_STUDY_TOML);
    let msg = message(&load_edited(edit).unwrap_err());
    let line = line_of(&text, "bands_hz = [50.0, 63.0]");
    assert!(msg.starts_with(&format!("edited.toml:{line}:")), "{msg}");
    assert!(msg.contains("listener.background.bands_hz"), "{msg}");
    assert!(
        msg.contains("no level for") && msg.contains("80.0"),
        "{msg}"
    );
}

#[test]
fn background_level_in_pascal_is_refused_with_the_unit() {
    let bands: Vec<String> = [
        25.0, 31.5, 40.0, 50.0, 63.0, 80.0, 100.0, 125.0, 160.0, 200.0, 250.0, 315.0, 400.0, 500.0,
        630.0, 800.0, 1000.0, 1250.0, 1600.0, 2000.0, 2500.0, 3150.0, 4000.0, 5000.0, 6300.0,
        8000.0, 10000.0, 12500.0, 16000.0, 20000.0,
    ]
    .iter()
    .map(|f| format!("{f:.1}"))
    .collect();
    let mut levels = vec!["65.0".to_string(); bands.len()];
    levels[16] = "0.02".into();
    let lines = format!(
        "bands_hz = [{}]\nlevels_db = [{}]",
        bands.join(", "),
        levels.join(", ")
    );
    let edit = insert_after("[listener.background]", &lines);
    let text = edit(CASE_STUDY_TOML);
    let msg = message(&load_edited(edit).unwrap_err());
    let line = line_of(&text, "levels_db = [");
    assert!(msg.starts_with(&format!("edited.toml:{line}:")), "{msg}");
    assert!(msg.contains("listener.background.levels_db"), "{msg}");
    assert!(msg.contains("dB re 20 uPa") && msg.contains("Pa"), "{msg}");
}

#[test]
fn receiver_inside_the_wheel_is_refused() {
    let err = load_edited(replace_line("lateral_distance", "lateral_distance = 0.5")).unwrap_err();
    let msg = message(&err);
    assert!(msg.contains("radiation.lateral_distance"), "{msg}");
    assert!(msg.contains("beyond the radiating face"), "{msg}");
}

#[test]
fn pass_by_shorter_than_the_vehicle_is_refused() {
    let err = load_edited(replace_line("span = 60.0", "span = 10.0")).unwrap_err();
    let msg = message(&err);
    assert!(msg.contains("listener.span"), "{msg}");
    assert!(msg.contains("vehicle_length"), "{msg}");
}

#[test]
fn a_range_with_a_third_value_is_refused_at_its_key_with_its_unit() {
    let cases = [
        (
            "decay_velocities = [0.138, 6.9, 7.0]",
            "contact.friction.decay_velocities",
            "m/s",
        ),
        ("band_hz = [50.0, 20000.0, 1.0]", "radiation.band_hz", "Hz"),
        (
            "frequency_hz = [1000.0, 20000.0, 1.0]",
            "design.frequency_hz",
            "Hz",
        ),
        (
            "rail-stack = [1.0, 50.0, 2.0]",
            "design.amplitude_v_by_actuator.rail-stack",
            "V",
        ),
        (
            "speed_kmh = [30.0, 60.0, 70.0]",
            "robust.uncertain.speed_kmh",
            "km/h",
        ),
    ];
    for (line, field, unit) in cases {
        let key = line.split(" = ").next().expect("key");
        let edit = |t: &str| {
            let from = t
                .lines()
                .find(|l| l.starts_with(&format!("{key} = [")))
                .expect("key in the case study");
            t.replacen(from, line, 1)
        };
        let says = format!("expected 2 values [min, max] in {unit}, found 3");
        assert_error_at(edit, line, field, &says);
    }
    let edit = replace_in_entry(1, "voltage_range", "voltage_range = [-200.0, 200.0, 0.0]");
    assert_error_at(
        edit,
        "voltage_range = [-200.0, 200.0, 0.0]",
        "actuators.entry[1].voltage_range",
        "expected 2 values [min, max] in V, found 3",
    );
    let edit = replace_line("frequency_hz = [", "frequency_hz = [1000.0]");
    assert_error_at(
        edit,
        "frequency_hz = [1000.0]",
        "design.frequency_hz",
        "found 1",
    );
}

#[test]
fn errors_in_a_catalogue_entry_name_the_entry_and_the_key() {
    assert_error_at(
        replace_in_entry(0, "length", "length = \"long\""),
        "length = \"long\"",
        "actuators.entry[0].length",
        "expected a number in m, found string \"long\"",
    );
    assert_error_at(
        replace_in_entry(1, "thickness", "thickness = \"thin\""),
        "thickness = \"thin\"",
        "actuators.entry[1].thickness",
        "expected a number in m",
    );
    assert_error_at(
        replace_in_entry(2, "d31", "d31 = true"),
        "d31 = true",
        "actuators.entry[2].material.d31",
        "expected a number in m/V, found boolean `true`",
    );
    assert_error_at(
        replace_in_entry(0, "mechanics", "mechanics = \"rood\""),
        "mechanics = \"rood\"",
        "actuators.entry[0].mechanics",
        "unknown variant `rood`",
    );
    assert_error_at(
        replace_in_entry(1, "kind", "kind = \"wheel_patch\""),
        "kind = \"wheel_patch\"",
        "actuators.entry[1].kind",
        "did you mean `wheel_patches`?",
    );
    assert_error_at(
        replace_in_entry(1, "thickness", "thickness = 0.02\nthicknes = 0.02"),
        "thicknes = 0.02",
        "actuators.entry[1].thicknes",
        "unknown field `thicknes`",
    );
    // A missing key: at the entry's header.
    let entry_1 = |t: &str| {
        let mut headers = t.match_indices("[[actuators.entry]]").map(|(i, _)| i);
        let second = headers.nth(1).expect("two entries");
        let kind = second + t[second..].find("kind = ").expect("kind");
        let end = kind + t[kind..].find('\n').expect("line end") + 1;
        format!("{}{}", &t[..kind], &t[end..])
    };
    let text = entry_1(CASE_STUDY_TOML);
    let header = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.starts_with("[[actuators.entry]]"))
        .nth(1)
        .map(|(i, _)| i + 1)
        .expect("second header");
    let err = load_edited(entry_1).unwrap_err();
    let msg = message(&err);
    assert_eq!(err.field(), Some("actuators.entry[1]"), "{msg}");
    assert!(msg.starts_with(&format!("edited.toml:{header}:")), "{msg}");
    assert!(msg.contains("missing field `kind`"), "{msg}");
    assert_error_at(
        replace_in_entry(
            3,
            "drive",
            "drive = { kind = \"random\", relative_bandwidth = 0.01, components = \"many\" }",
        ),
        "components = \"many\"",
        "actuators.entry[3].drive.components",
        "expected a whole number",
    );
}

#[test]
fn an_unknown_key_in_a_nested_table_names_the_table_and_the_nearest_key() {
    assert_error_at(
        replace_line("rim_thickness", "rim_thicknes = 0.075"),
        "rim_thicknes = 0.075",
        "wheel.geometry.rim_thicknes",
        "did you mean `rim_thickness`?",
    );
    assert_error_at(
        replace_line("cant", "cnat = 0.136"),
        "cnat = 0.136",
        "operating.curve.cnat",
        "unknown field `cnat`",
    );
    assert_error_at(
        insert_after("[simulation.disturbance]", "lateral_impulse_ns = 1.0"),
        "lateral_impulse_ns = 1.0",
        "simulation.disturbance.lateral_impulse_ns",
        "did you mean `lateral_impulse`?",
    );
    let edit = replace_line("speed_kmh", "speed_kmh = 45.0\nsalt = 3");
    let msg = message(&load_edited(edit).unwrap_err());
    assert!(
        msg.contains("operating.salt") && !msg.contains("did you mean"),
        "{msg}"
    );
}

#[test]
fn a_string_for_a_number_says_a_number_and_the_unit_of_the_key() {
    assert_error_at(
        replace_line("band_hz", "band_hz = [\"low\", 20000.0]"),
        "band_hz = [\"low\", 20000.0]",
        "radiation.band_hz[0]",
        "expected a number in Hz, found string \"low\"",
    );
    assert_error_at(
        replace_line("squeal_prominence_db", "squeal_prominence_db = \"20\""),
        "squeal_prominence_db = \"20\"",
        "radiation.squeal_prominence_db",
        "expected a number in dB",
    );
    assert_error_at(
        replace_line("seed", "seed = \"one\""),
        "seed = \"one\"",
        "seed",
        "expected a whole number (0 or more), found string \"one\"",
    );
}

#[test]
fn an_absurd_rim_thickness_is_blamed_on_itself_in_few_digits() {
    let edit = replace_line("rim_thickness", "rim_thickness = 1e300");
    let err = load_edited(edit).unwrap_err();
    let msg = message(&err);
    assert_eq!(err.field(), Some("wheel.geometry.rim_thickness"), "{msg}");
    assert!(msg.ends_with("found 1e300"), "{msg}");
    assert!(msg.contains("(0.315 m)"), "{msg}");
    // Only the hub too large: the message names both keys of the check.
    let msg = message(&load_edited(replace_line("hub_radius", "hub_radius = 0.4")).unwrap_err());
    assert!(
        msg.contains("wheel.geometry.hub_radius") && msg.contains("rim_thickness (0.385 m)"),
        "{msg}"
    );
}

#[test]
fn bytes_that_are_not_utf8_are_located_and_exit_2() {
    let dir = tempfile::tempdir().expect("temp dir");
    let mut bytes = CASE_STUDY_TOML.as_bytes().to_vec();
    let at = CASE_STUDY_TOML.find("seed = 1").expect("seed") + "seed = ".len();
    bytes.splice(at..at, [b'\xff']);
    let path = dir.path().join("latin1.toml");
    std::fs::write(&path, &bytes).expect("write");
    let line = line_of(CASE_STUDY_TOML, "seed = 1");
    let msg = message(&LoadedProblem::load(Some(&path)).unwrap_err());
    assert!(
        msg.contains(&format!("latin1.toml:{line}:8: seed:")),
        "{msg}"
    );
    assert!(msg.contains("not UTF-8 text"), "{msg}");
    let out = Command::new(env!("CARGO_BIN_EXE_dither-opt"))
        .arg("check")
        .arg(&path)
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("not UTF-8 text"), "{stderr}");
    // A data file: located in it, about the key that names it.
    std::fs::write(
        dir.path().join("latin1.csv"),
        b"frequency_hz,vertical_re\n10.0,1\xe9\n",
    )
    .expect("write csv");
    let text = CASE_STUDY_TOML.replace("[track]", "[track]\nreceptance_file = \"latin1.csv\"");
    let loaded = LoadedProblem::from_source(
        SourceText::new("edited.toml", text),
        dir.path().to_path_buf(),
    )
    .expect("the problem itself is valid");
    let err = dither_opt::problem::receptance_file::load(&loaded).unwrap_err();
    let msg = message(&err);
    assert!(
        msg.contains("latin1.csv:2:7: track.receptance_file: not UTF-8 text"),
        "{msg}"
    );
}

#[test]
fn a_receptance_file_error_says_expected_once() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(
        dir.path().join("short.csv"),
        "frequency_hz,vertical_re,vertical_im,lateral_re,lateral_im\n",
    )
    .expect("write csv");
    let text = CASE_STUDY_TOML.replace("[track]", "[track]\nreceptance_file = \"short.csv\"");
    let loaded = LoadedProblem::from_source(
        SourceText::new("edited.toml", text),
        dir.path().to_path_buf(),
    )
    .expect("the problem itself is valid");
    let err = dither_opt::problem::receptance_file::load(&loaded).unwrap_err();
    let msg = message(&err);
    assert!(
        msg.contains("short.csv:") && msg.contains("track.receptance_file"),
        "{msg}"
    );
    assert!(
        msg.contains("expected at least 8 frequencies, found 0"),
        "{msg}"
    );
    assert!(
        !msg.contains("expected expected") && !msg.contains("found line"),
        "{msg}"
    );
}

#[test]
fn a_huge_value_is_refused_without_being_echoed_whole() {
    let huge = "x".repeat(10 << 20);
    let edit = |t: &str| {
        t.replacen(
            "name = \"paper-r220-freight\"",
            &format!("name = \"{huge}\""),
            1,
        )
    };
    let err = load_edited(edit).unwrap_err();
    let msg = message(&err);
    assert_eq!(err.field(), Some("name"), "{}", &msg[..200.min(msg.len())]);
    assert!(
        msg.contains("at most 200 characters") && msg.len() < 300,
        "{msg}"
    );
    let edit = |t: &str| t.replacen("seed = 1", &format!("seed = \"{huge}\""), 1);
    let msg = message(&load_edited(edit).unwrap_err());
    assert!(
        msg.contains("... (10485760 bytes)") && msg.len() < 300,
        "{msg}"
    );
    let edit = |t: &str| t.replacen("seed = 1", &format!("{huge} = 1"), 1);
    let msg = message(&load_edited(edit).unwrap_err());
    assert!(
        msg.contains("unknown field") && msg.len() < 2000,
        "{}",
        msg.len()
    );
}
