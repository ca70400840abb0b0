//! Inputs a run would refuse are refused by `check` and by the loader, before any work: the
//! data files a problem names, problems too large for the machine (`[limits]`), physically
//! absurd values, and bad command-line arguments. Each is exit code 2 with the file, the line
//! where there is one, and the key.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use dither_opt::problem::{LoadedProblem, ProblemError, SourceText, CASE_STUDY_TOML};

fn problems_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("problems")
}

/// The case study with `old` replaced by `new` (once; `old` must be present).
fn edited(old: &str, new: &str) -> String {
    assert!(
        CASE_STUDY_TOML.contains(old),
        "no {old:?} in the case study"
    );
    CASE_STUDY_TOML.replacen(old, new, 1)
}

/// The case study's first line starting with `key` replaced by `line`.
fn with_line(key: &str, line: &str) -> String {
    let mut found = false;
    let out: Vec<&str> = CASE_STUDY_TOML
        .lines()
        .map(|l| {
            if !found && l.trim_start().starts_with(key) {
                found = true;
                line
            } else {
                l
            }
        })
        .collect();
    assert!(found, "no line starting with {key:?}");
    out.join("\n")
}

fn load(text: &str) -> Result<LoadedProblem, ProblemError> {
    LoadedProblem::from_source(SourceText::new("edited.toml", text), problems_dir())
}

fn refused(text: &str) -> ProblemError {
    match load(text) {
        Ok(_) => panic!("accepted"),
        Err(e) => e,
    }
}

fn dither_opt(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dither-opt"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("the binary runs")
}

/// `check` on a problem text written beside data files in `dir`: exit code and stderr.
fn check_in(dir: &Path, text: &str) -> (Option<i32>, String) {
    std::fs::write(dir.join("p.toml"), text).expect("write problem");
    let out = dither_opt(&["check", "p.toml"], dir);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const EXAMPLE_MODES: &str = include_str!("../problems/wheel-modes-example.csv");

fn with_modal_file(name: &str) -> String {
    edited(
        "# modal_file = \"wheel-modes-example.csv\"",
        &format!("modal_file = \"{name}\""),
    )
}

fn with_receptance_file(name: &str) -> String {
    edited(
        "[track]\n",
        &format!("[track]\nreceptance_file = \"{name}\"\n"),
    )
}

/// A receptance file of 12 frequencies, 50 Hz to 4.3 kHz, lateral only; `cell` gives the
/// real and imaginary parts of row i.
fn receptance_csv(cell: impl Fn(usize) -> (String, String)) -> String {
    let mut s = String::from("frequency_hz,lateral_re,lateral_im\n");
    for i in 0..12 {
        let (re, im) = cell(i);
        s += &format!("{},{re},{im}\n", 50.0 * 1.5f64.powi(i as i32));
    }
    s
}

#[test]
fn check_reads_and_refuses_every_bad_modal_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let no_face: String = EXAMPLE_MODES
        .lines()
        .take_while(|l| !l.starts_with("radius_m"))
        .map(|l| format!("{l}\n"))
        .collect();
    let nan = EXAMPLE_MODES.replacen("348.158,", "nan,", 1);
    let nan_line = EXAMPLE_MODES
        .lines()
        .position(|l| l.starts_with("348.158,"))
        .expect("the (2,0) row")
        + 1;
    let ragged = EXAMPLE_MODES.replacen("966.225,3,0,axial,", "966.225,3,0,", 1);
    std::fs::write(d.join("ok.csv"), EXAMPLE_MODES).expect("write");
    std::fs::write(d.join("empty.csv"), "").expect("write");
    std::fs::write(d.join("no-face.csv"), no_face).expect("write");
    std::fs::write(d.join("nan.csv"), nan).expect("write");
    std::fs::write(d.join("ragged.csv"), ragged).expect("write");
    std::fs::create_dir(d.join("folder.csv")).expect("mkdir");

    let (code, err) = check_in(d, &with_modal_file("ok.csv"));
    assert_eq!(code, Some(0), "{err}");
    for (file, says) in [
        ("missing.csv", "missing.csv"),
        ("folder.csv", "folder.csv"),
        ("empty.csv", "empty.csv:1"),
        ("no-face.csv", "face block"),
        ("nan.csv", &format!("nan.csv:{nan_line}:") as &str),
        ("ragged.csv", "ragged.csv:"),
    ] {
        assert_check_refuses(d, &with_modal_file(file), "wheel.modal_file", says);
    }
}

/// `check` of `text` in `dir` exits 2 naming the key and saying `says`.
fn assert_check_refuses(dir: &Path, text: &str, key: &str, says: &str) {
    let (code, err) = check_in(dir, text);
    assert_eq!(code, Some(2), "{says}: {err}");
    assert!(err.contains(says), "{says}: {err}");
    assert!(err.contains(key), "{says}: {err}");
}

#[test]
fn check_reads_and_refuses_every_bad_receptance_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let files = [
        (
            "ok.csv",
            receptance_csv(|i| (format!("{}", -1e-9 / (1.0 + i as f64)), "-3e-10".into())),
        ),
        ("zero.csv", receptance_csv(|_| ("0".into(), "0".into()))),
        (
            "nan.csv",
            receptance_csv(|i| {
                (
                    if i == 3 { "nan".into() } else { "-1e-9".into() },
                    "0".into(),
                )
            }),
        ),
        ("empty.csv", String::new()),
    ];
    for (name, text) in &files {
        std::fs::write(d.join(name), text).expect("write");
    }
    let ok = receptance_csv(|_| ("-1e-9".into(), "-1e-10".into()));
    let lines: Vec<&str> = ok.lines().collect();
    // File line 7 repeats line 6's frequency; line 8 loses a column.
    let mut non_monotone = lines.clone();
    let repeated = format!("{},-1e-9,-1e-10", lines[5].split(',').next().expect("f"));
    non_monotone[6] = &repeated;
    std::fs::write(d.join("non-monotone.csv"), non_monotone.join("\n")).expect("write");
    let mut ragged = lines.clone();
    ragged[7] = "500,-1e-9";
    std::fs::write(d.join("ragged.csv"), ragged.join("\n")).expect("write");
    std::fs::create_dir(d.join("folder.csv")).expect("mkdir");

    let (code, err) = check_in(d, &with_receptance_file("ok.csv"));
    assert_eq!(code, Some(0), "{err}");
    for (file, says) in [
        ("missing.csv", "missing.csv"),
        ("folder.csv", "folder.csv"),
        ("empty.csv", "empty.csv:1"),
        ("zero.csv", "zero.csv:1"),
        ("nan.csv", "nan.csv:5:"),
        ("non-monotone.csv", "non-monotone.csv:7:"),
        ("ragged.csv", "ragged.csv:8:"),
    ] {
        let text = with_receptance_file(file);
        assert_check_refuses(d, &text, "track.receptance_file", says);
    }
}

/// The estimates are the closed forms of the inputs: the case study's 1.5 s at 200 kHz is
/// 3e5 steps, its 0.2 s window 4e4 samples.
#[test]
fn the_case_study_is_within_its_limits_by_the_stated_estimates() {
    let loaded = LoadedProblem::case_study().expect("valid");
    let demands = dither_opt::problem::limits::demands(&loaded.problem);
    let of = |key: &str| {
        demands
            .iter()
            .find(|d| d.limit_key == key)
            .unwrap_or_else(|| panic!("no {key}"))
    };
    assert_eq!(of("steps_per_simulation").estimate, 1.5 * 200e3);
    assert_eq!(of("analysis_samples").estimate, 0.2 * 200e3);
    // Rim 135 x 75, flange 28 x 22, web 25 x (385 - 145), hub 175 x 45 (mm), over 10 mm^2.
    let area = 0.135 * 0.075 + 0.028 * 0.022 + 0.025 * 0.240 + 0.175 * 0.045;
    assert!((of("wheel_fe_elements").estimate - area / 1e-4).abs() < 1e-6);
    assert_eq!(of("rail_fe_length").estimate, 2.0 * 20.0 * 0.6);
    assert!(demands.iter().all(|d| d.within()));
}

#[test]
fn problems_too_large_for_the_machine_are_refused_at_the_key_that_makes_them_large() {
    let cases = [
        (
            with_line("duration", "duration = 1e9"),
            "simulation.duration",
            "steps_per_simulation",
        ),
        (
            edited("[simulation]\n", "[simulation]\nsample_rate_hz = 1e15\n"),
            "simulation.sample_rate_hz",
            "steps_per_simulation",
        ),
        (
            with_line("element_size", "element_size = 1e-9"),
            "wheel.mesh.element_size",
            "wheel_fe_elements",
        ),
        (
            with_line("distance_from_contact", "distance_from_contact = 1e6"),
            "actuators.entry[0].distance_from_contact",
            "rail_fe_length",
        ),
        (
            edited(
                "angles = { count = 4, first_deg = 0.0 }  # deg from the contact, direction of \
                 rotation\npolarities = [1.0, -1.0, 1.0, -1.0]",
                "angles = { count = 100, first_deg = 0.0 }",
            ),
            "actuators.entry[1].angles",
            "patches_per_set",
        ),
    ];
    for (text, field, limit) in cases {
        let err = refused(&text);
        assert_eq!(err.field(), Some(field), "{err}");
        let msg = err.to_string();
        assert!(msg.starts_with("edited.toml:"), "{msg}");
        assert!(msg.contains(limit), "{msg}");
    }
}

#[test]
fn a_raised_limit_admits_the_larger_problem() {
    let long = with_line("duration", "duration = 200.0");
    assert_eq!(refused(&long).field(), Some("simulation.duration"));
    let raised = format!("{long}\n[limits]\nsteps_per_simulation = 1e8\n");
    load(&raised).expect("a raised limit admits 4e7 steps");
}

#[test]
fn physically_absurd_values_are_refused_at_their_key() {
    let cases = [
        (
            with_line("n2_and_above", "n2_and_above = 0.0"),
            "wheel.damping.n2_and_above",
        ),
        (
            with_line("speed_kmh", "speed_kmh = 1e-6"),
            "operating.speed_kmh",
        ),
        (
            with_line("speed_kmh", "speed_kmh = 1e308"),
            "operating.speed_kmh",
        ),
        (
            with_line("normal_force", "normal_force = 1e-3"),
            "operating.normal_force",
        ),
        (
            with_line("normal_force", "normal_force = 1e12"),
            "operating.normal_force",
        ),
        (
            with_line("lowest_nodal_diameters", "lowest_nodal_diameters = 100"),
            "wheel.lowest_nodal_diameters",
        ),
        (
            with_line(
                "outer_radius = 0.385        # m, assumed",
                "outer_radius = 0.6",
            ),
            "actuators.entry[1].outer_radius",
        ),
        (
            with_line(
                "inner_radius = 0.222        # m, = outer",
                "inner_radius = 0.05",
            ),
            "actuators.entry[1].inner_radius",
        ),
        (
            with_line(
                "sleeper_mass = 162.0        # kg, T6 M_s (per",
                "sleeper_mass = 0.0",
            ),
            "track.vertical.sleeper_mass",
        ),
        (
            CASE_STUDY_TOML[..CASE_STUDY_TOML
                .find("[[actuators.entry]]")
                .expect("entries")]
                .to_string(),
            "actuators.entry",
        ),
        // Every design is simulated once per passing position: the count is bounded.
        (
            edited(
                "distance_from_contact = 0.0",
                "passing_positions = 100000\ndistance_from_contact = 0.0",
            ),
            "actuators.entry[0].passing_positions",
        ),
        (
            edited("components = 32", "components = 1000000"),
            "actuators.entry[3].drive.components",
        ),
    ];
    for (text, field) in cases {
        let err = refused(&text);
        assert_eq!(err.field(), Some(field), "{err}");
    }
    // A support with neither pad nor ballast damping, in either direction.
    let undamped = ["pad_damping = 87.5e3", "ballast_damping = 50e3"]
        .iter()
        .fold(CASE_STUDY_TOML.to_string(), |t, key| {
            let line = t
                .lines()
                .find(|l| l.starts_with(key))
                .expect("key")
                .to_string();
            let name = key.split(' ').next().expect("name");
            t.replacen(&line, &format!("{name} = 0.0"), 1)
        });
    assert_eq!(
        refused(&undamped).field(),
        Some("track.vertical.pad_damping")
    );
}

#[test]
fn an_imported_wheel_without_a_mode_in_the_band_is_refused_by_check() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    std::fs::write(d.join("modes.csv"), EXAMPLE_MODES).expect("write");
    // The example file's modes have at most 4 nodal diameters.
    let text = with_modal_file("modes.csv").replacen(
        "lowest_nodal_diameters = 2",
        "lowest_nodal_diameters = 5",
        1,
    );
    let (code, err) = check_in(d, &text);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("wheel.lowest_nodal_diameters"), "{err}");
    assert!(err.contains("no such mode"), "{err}");
}

#[test]
fn bad_simulate_arguments_exit_2_before_the_model_is_built() {
    let dir = tempfile::tempdir().expect("tempdir");
    for args in [
        &["simulate", "--actuator", "rail-stak"][..],
        &["simulate", "--actuator", "rail-stack", "--frequency", "-1"][..],
        &["simulate", "--actuator", "rail-stack", "--amplitude", "nan"][..],
    ] {
        let started = std::time::Instant::now();
        let out = dither_opt(args, dir.path());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("--"), "{args:?}: {err}");
        // The case study's model build is 20-30 s of CPU; a refusal is immediate.
        assert!(started.elapsed().as_secs_f64() < 5.0, "{args:?}");
        assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 0);
    }
}

/// `dither-opt check | head -1`: a reader that goes away ends the output quietly (exit 0,
/// no panic), as for any Unix filter.
#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    for args in [&["check"][..], &["check", "--json"][..], &["contact"][..]] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_dither-opt"))
            .args(args)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("the binary runs");
        // Closing the read end before the first write: every write then fails with EPIPE.
        drop(child.stdout.take());
        let out = child.wait_with_output().expect("waits");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
    }
}
