//! `dither-opt run` on the case study (small budget) writes every output: the report names
//! every recommended design with its figures, each figure is a valid SVG and PNG of sensible
//! size, the HTML references no external file, and `dither-opt report` rebuilds it.
//!
//! The plumbing needs designs on the front. With the shipped pass-by headline over the
//! scenario set no design is quieter than no control, so the run here judges at the fixed
//! receiver with the squeal's levels, where quenched designs are far quieter: the same
//! outputs, other figures in them. One scenario instead of eight and the baffled wheel's
//! far field keep it cheap; the scenario bookkeeping is the same.

use std::process::Command;

/// The case study judged at the fixed receiver on the squeal's levels, written to `dir`.
fn fixed_receiver_problem(dir: &std::path::Path) -> std::path::PathBuf {
    let text = dither_opt::problem::CASE_STUDY_TOML
        .replacen("headline = \"pass-by\"", "headline = \"fixed-receiver\"", 1)
        .replacen("dither_tone = \"counted\"", "dither_tone = \"excluded\"", 1)
        .replacen("scenarios = 8 ", "scenarios = 1 ", 1)
        .replacen(
            "wheel_radiation = \"bem\"",
            "wheel_radiation = \"baffled\"",
            1,
        );
    let path = dir.join("fixed-receiver.toml");
    std::fs::write(&path, text).expect("problem written");
    path
}

#[test]
fn run_writes_the_report_and_report_rebuilds_it() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("run");
    let problem = fixed_receiver_problem(dir.path());
    let status = Command::new(env!("CARGO_BIN_EXE_dither-opt"))
        .arg("run")
        .arg(&problem)
        .args(["--quiet", "--budget", "12", "--no-sweeps"])
        // One factor keeps the sensitivity study cheap: 3 x (1 + designs) evaluations. The
        // quench margins (tests/run_reliability.rs runs them) are left out: here they would
        // be 40 % of the run.
        .args([
            "--sensitivity-factors",
            "mu_static",
            "--no-margins",
            "--out",
        ])
        .arg(&out)
        .status()
        .expect("run");
    assert!(status.success());
    for name in [
        "run.json",
        "evaluations.csv",
        "pareto.json",
        "pareto.csv",
        "report.html",
        "report.md",
        "report-data.json",
        "baseline.wav",
        "sensitivity.csv",
        "tornado.svg",
        "tornado.png",
    ] {
        assert!(out.join(name).is_file(), "{name} missing");
    }
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).expect("run.json"))
            .expect("json");
    assert_eq!(run["problem_sha256"].as_str().map(str::len), Some(64));
    assert!(run["tool_version"].is_string() && run["seed"].is_u64());
    // Every phase that ran records its wall time; the margins were not asked for.
    for phase in run["phases"].as_array().expect("phases") {
        let ran = phase["state"] == "done" && phase["phase"] != "report";
        assert_eq!(phase["wall_time_s"].is_f64(), ran, "{phase}");
        if phase["phase"] == "margins" {
            assert_eq!(phase["state"], "not_requested");
        }
    }

    let html = std::fs::read_to_string(out.join("report.html")).expect("html");
    for forbidden in ["src=\"http", "<link", "<img", "<script", "url("] {
        assert!(
            !html.contains(forbidden),
            "report.html references an external file: {forbidden}"
        );
    }
    let data: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report-data.json")).expect("data"))
            .expect("json");
    let designs = data["designs"].as_array().expect("designs");
    assert!(!designs.is_empty(), "at least one recommended design");
    let md = std::fs::read_to_string(out.join("report.md")).expect("md");
    for d in designs {
        let name = d["name"].as_str().expect("name");
        assert!(
            html.contains(name) && md.contains(name),
            "{name} not named in the report"
        );
        let peak = d["peak_spl_db"].as_f64().expect("peak");
        assert!(
            md.contains(&format!("{peak:.1}")),
            "{name}: peak {peak:.1} dB not in report.md"
        );
    }
    // The sensitivity study: one factor, the baseline and every recommended design.
    let study = &data["sensitivity_study"]["study"];
    assert_eq!(study["rows"].as_array().map(Vec::len), Some(1));
    assert_eq!(study["rows"][0]["factor"]["key"], "mu_static");
    assert_eq!(
        study["subjects"].as_array().map(Vec::len),
        Some(designs.len() + 1)
    );
    assert_eq!(
        study["evaluations"].as_u64(),
        Some(3 * (designs.len() as u64 + 1))
    );
    // (Markdown escapes the underscore.)
    for (text, key) in [(&md, "mu\\_static"), (&html, "mu_static")] {
        assert!(text.contains("Sensitivity") && text.contains(key));
        assert!(text.contains("Flags"), "the flags subsection");
    }
    assert!(md.contains("](tornado.svg)"), "tornado in report.md");
    assert!(
        html.contains("id=\"fig-tornado\""),
        "tornado in report.html"
    );
    let mut figures = 0;
    for entry in std::fs::read_dir(&out).expect("dir") {
        let path = entry.expect("entry").path();
        let bytes = std::fs::read(&path).expect("read");
        match path.extension().and_then(|e| e.to_str()) {
            Some("svg") => {
                let text = String::from_utf8_lossy(&bytes);
                assert!(
                    text.trim_start().starts_with("<svg") && text.trim_end().ends_with("</svg>"),
                    "{path:?}"
                );
                assert!(bytes.len() > 2_000, "{path:?} is too small");
                figures += 1;
            }
            Some("png") => {
                assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{path:?}");
                assert!(bytes.len() > 10_000, "{path:?} is too small");
            }
            _ => {}
        }
    }
    assert!(figures >= 4, "only {figures} figures");

    std::fs::remove_file(out.join("report.html")).expect("remove");
    std::fs::remove_file(out.join("tornado.svg")).expect("remove");
    let status = Command::new(env!("CARGO_BIN_EXE_dither-opt"))
        .arg("report")
        .arg(&out)
        .status()
        .expect("report");
    assert!(status.success());
    assert!(out.join("report.html").is_file(), "report rebuilt");
    assert!(
        out.join("tornado.svg").is_file(),
        "tornado rebuilt from report-data.json"
    );

    // `sensitivity --designs` studies the run's recommended designs again (JSON on stdout).
    let output = Command::new(env!("CARGO_BIN_EXE_dither-opt"))
        .arg("sensitivity")
        .arg(&problem)
        .args(["--quiet", "--json", "--factors", "receiver_height"])
        .arg("--designs")
        .arg(&out)
        .output()
        .expect("sensitivity");
    assert!(output.status.success());
    let printed: serde_json::Value = serde_json::from_slice(&output.stdout).expect("json");
    let subjects = printed["study"]["subjects"].as_array().expect("subjects");
    assert_eq!(subjects.len(), designs.len() + 1);
    for (s, d) in subjects.iter().skip(1).zip(designs) {
        assert_eq!(s["label"], d["name"]);
    }
    assert_eq!(
        printed["study"]["rows"][0]["factor"]["key"],
        "receiver_height"
    );
}
