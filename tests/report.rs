//! Tests of the report layer. The data are synthetic (fabricated numbers): these tests check
//! rendering, file writing and signal handling, not physics.

use std::fs;
use std::path::Path;

use dither_opt::report::data::ReportData;
use dither_opt::report::output::{
    civil_from_days, iso8601_from_unix_seconds, sha256_hex, OutputDir, STAGING_PREFIX,
};
use dither_opt::report::wav::{resample, TARGET_PEAK, WAV_RATE_HZ};
use dither_opt::report::{
    compare, read_report_data, render_figures, write_comparison, write_report, Progress, RunRecord,
};

// Synthetic data, kept beside this file (not a test crate of its own).
#[path = "report/fixtures.rs"]
pub mod fixtures;

use fixtures::{full_data, sine, KNEE};

// ---------------------------------------------------------------------------------------
// Figures

/// (width, height) from a PNG's IHDR chunk (PNG spec, ISO/IEC 15948: signature, then the
/// IHDR chunk with big-endian width and height at bytes 16..24).
fn png_size(png: &[u8]) -> (u32, u32) {
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&png[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&png[16..20]), be(&png[20..24]))
}

/// Fraction of dark pixels (text, axes, lines) in a PNG.
fn dark_fraction(png: &[u8]) -> f64 {
    let decoder = png::Decoder::new(png);
    let mut reader = decoder.read_info().expect("PNG header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG data");
    let px = &buf[..info.buffer_size()];
    let dark = px
        .chunks(3)
        .filter(|c| c.iter().map(|&v| v as u32).sum::<u32>() < 300)
        .count();
    dark as f64 / (px.len() / 3) as f64
}

#[test]
fn every_figure_is_valid_svg_and_png_with_axis_labels() {
    let figures = render_figures(&full_data()).expect("figures");
    let expected: &[(&str, &[&str])] = &[
        (
            "pareto",
            &[
                "peak SPL, unweighted, dB re 20 µPa",
                "total SPL, unweighted, dB re 20 µPa",
                "reactive",
                "knee",
                "no control",
                "wheel patches",
            ],
        ),
        (
            "spectra",
            &[
                "frequency (Hz)",
                "SPL, unweighted (dB re 20 µPa)",
                "one-third-octave",
            ],
        ),
        (
            "time-histories",
            &["time (s)", "velocity (mm/s)", "creepage (-)", "force (kN)"],
        ),
        ("elongation", &["time (s)", "stroke", "(mm)", "limit"]),
        ("sweep-0-V0", &["V0 (V)", "peak SPL", "total SPL"]),
        ("sweep-1-f0", &["f0 (Hz)"]),
        ("convergence", &["evaluations", "hypervolume (dB²)"]),
        (
            "tornado",
            &[
                "change of peak SPL from nominal (dB)",
                "friction coefficient",
            ],
        ),
    ];
    assert_eq!(figures.len(), expected.len());
    for (name, labels) in expected {
        let f = figures
            .iter()
            .find(|f| f.name == *name)
            .unwrap_or_else(|| panic!("figure {name}"));
        let svg = f.svg.trim();
        assert!(svg.starts_with("<svg"), "{name}: SVG start");
        assert!(svg.ends_with("</svg>"), "{name}: SVG end");
        for label in *labels {
            assert!(svg.contains(label), "{name}: SVG lacks `{label}`");
        }
        if *name == "pareto" {
            assert!(svg.contains(&format!("knee ({KNEE})")), "knee marked");
        }
        let (w, h) = png_size(&f.png);
        assert!(
            (600..=2000).contains(&w) && (400..=2000).contains(&h),
            "{name}: {w}x{h}"
        );
        assert!(
            f.png.len() > 20_000,
            "{name}: PNG only {} bytes",
            f.png.len()
        );
        // Text and lines are drawn: a blank or black image fails.
        let dark = dark_fraction(&f.png);
        assert!(dark > 0.003 && dark < 0.5, "{name}: dark fraction {dark}");
    }
}

// ---------------------------------------------------------------------------------------
// Reports

fn staging_left(dir: &Path) -> Vec<String> {
    fs::read_dir(dir)
        .expect("dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(STAGING_PREFIX) || n.contains(".tmp"))
        .collect()
}

#[test]
fn report_is_self_contained_names_designs_and_round_trips() {
    let tmp = tempfile::tempdir().expect("tempdir");
    // DITHER_OPT_KEEP_REPORT=/some/dir keeps the rendered report there, for looking at it.
    let dir = match std::env::var_os("DITHER_OPT_KEEP_REPORT") {
        Some(keep) => Path::new(&keep).to_path_buf(),
        None => tmp.path().join("run"),
    };
    let data = full_data();
    let written = write_report(&dir, &data).expect("report");
    assert!(
        staging_left(&dir).is_empty(),
        "temp files left: {:?}",
        staging_left(&dir)
    );
    for p in &written {
        assert!(p.is_file(), "{} missing", p.display());
    }
    for name in [
        "report.html",
        "report.md",
        "report-data.json",
        "run.json",
        "baseline.wav",
        "rail-stacks-10.wav",
        "pareto.svg",
        "pareto.png",
    ] {
        assert!(dir.join(name).is_file(), "{name} missing");
    }

    let html = fs::read_to_string(dir.join("report.html")).expect("html");
    for bad in [
        "src=\"http",
        "<link",
        "<img",
        "src=",
        "href=\"http",
        "<script",
        "url(",
    ] {
        assert!(!html.contains(bad), "HTML contains `{bad}`");
    }
    assert!(html.matches("<svg").count() >= 8, "plots inlined");
    // Escaped, never raw.
    assert!(html.contains("synthetic &lt;test&gt; &amp; co"));
    assert!(!html.contains("<test>"));

    let md = fs::read_to_string(dir.join("report.md")).expect("md");
    for (role, d) in data.recommended_designs() {
        for text in [&html, &md] {
            assert!(text.contains(role.title()), "role {:?}", role);
            assert!(
                text.contains(&d.name.replace('_', "\\_")),
                "design {}",
                d.name
            );
            assert!(
                text.contains(&format!("{:.1} dB", d.peak_spl_db)),
                "peak of {}",
                d.name
            );
            assert!(
                text.contains(&format!("{:.1} dB", d.total_spl_db)),
                "total of {}",
                d.name
            );
            assert!(text.contains("stack elongation"), "margins of {}", d.name);
        }
    }
    // The knee: peak 85.0 dB vs 118.0 dB baseline.
    assert!(html.contains("85.0 dB (-33.0 dB vs no control)"));
    // A 5 % margin to the elongation limit is flagged.
    assert!(html.contains("is near the stack elongation limit"));
    // The provenance says what stopped the search.
    assert!(md.contains("| search stopped by | convergence: the hypervolume changed"));
    // Every figure the Markdown references exists beside it, every contents link has its heading.
    for part in md.split("](").skip(1) {
        let target = &part[..part.find(')').expect("link end")];
        // The contents links point at headings, which the HTML anchors alike.
        if let Some(anchor) = target.strip_prefix('#') {
            assert!(
                html.contains(&format!("id=\"{anchor}\"")),
                "contents link to no heading: {target}"
            );
        } else {
            assert!(dir.join(target).is_file(), "md references missing {target}");
        }
    }

    // The evaluated designs as CSV: a header and one row per point.
    let csv = fs::read_to_string(dir.join("pareto.csv")).expect("csv");
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("design,actuator,V0 (V),peak_spl_db,total_spl_db,effort,dither_tone_spl_db,peak_spl_without_tone_db,feasible,on_front")
    );
    assert_eq!(lines.count(), data.pareto.len());
    assert_eq!(dither_opt::report::csv::field("a,\"b\""), "\"a,\"\"b\"\"\"");

    // Rebuild from the stored data, without the audio samples: WAVs and gain are kept.
    let stored = read_report_data(&dir).expect("stored data");
    assert!(stored.audio.is_empty());
    let gain = stored
        .audio_summary
        .as_ref()
        .expect("audio summary")
        .gain_per_pa;
    assert_eq!(stored.designs, data.designs);
    assert_eq!(stored.pareto, data.pareto);
    write_report(&dir, &stored).expect("rebuild");
    let html2 = fs::read_to_string(dir.join("report.html")).expect("html");
    assert!(html2.contains(&dither_opt::report::document::fmt_num(gain)));
    assert!(dir.join("baseline.wav").is_file());
    assert!(staging_left(&dir).is_empty());
}

#[test]
fn empty_data_still_renders() {
    let tmp = tempfile::tempdir().expect("tempdir");
    write_report(tmp.path(), &ReportData::default()).expect("report");
    let html = fs::read_to_string(tmp.path().join("report.html")).expect("html");
    assert!(html.contains("No baseline prediction in this run."));
    assert!(html.contains("No Pareto front in this run."));
}

/// A partial or degenerate run (one point, constant or non-finite values, empty series)
/// renders without error.
#[test]
fn degenerate_data_renders() {
    let mut d = full_data();
    d.pareto.truncate(1);
    d.pareto[0].peak_spl_db = f64::NAN;
    d.spectra[0].spl_db.iter_mut().for_each(|v| *v = 90.0);
    d.spectra[1].frequency_hz.clear();
    d.spectra[1].spl_db.clear();
    d.time_histories[0]
        .lateral_force_n
        .iter_mut()
        .for_each(|v| *v = f64::INFINITY);
    d.time_histories[1].time_s.clear();
    d.sweeps[0].values = vec![5.0];
    d.sweeps[0].peak_spl_db = vec![90.0];
    d.sweeps[0].total_spl_db = vec![];
    if let Some(c) = d.convergence.as_mut() {
        c.evaluations.clear();
        c.hypervolume.clear();
    }
    if let Some(s) = d.sensitivity.as_mut() {
        s.rows.clear();
    }
    d.audio[1].pressure_pa.clear();
    let tmp = tempfile::tempdir().expect("tempdir");
    write_report(tmp.path(), &d).expect("degenerate report");
    assert!(staging_left(tmp.path()).is_empty());
}

#[test]
fn compare_puts_both_runs_side_by_side() {
    let a = full_data();
    let mut b = full_data();
    for p in &mut b.pareto {
        p.peak_spl_db -= 2.0;
    }
    b.designs[0].name = "rail stacks-12".into();
    b.recommended[0].design = "rail stacks-12".into();
    let c = compare(&a, "run A", &b, "run B").expect("compare");
    assert!(c.figure.svg.contains("run A") && c.figure.svg.contains("run B"));
    let tmp = tempfile::tempdir().expect("tempdir");
    write_comparison(tmp.path(), &c).expect("write");
    if let Some(keep) = std::env::var_os("DITHER_OPT_KEEP_REPORT") {
        write_comparison(Path::new(&keep), &c).expect("keep");
    }
    let md = fs::read_to_string(tmp.path().join("compare.md")).expect("md");
    assert!(md.contains("rail stacks-10") && md.contains("rail stacks-12"));
    assert!(md.contains("run A: peak SPL") && md.contains("run B: peak SPL"));
    assert!(tmp.path().join("compare-pareto.png").is_file());
}

// ---------------------------------------------------------------------------------------
// Audio

#[test]
fn wav_files_read_back_with_rate_and_common_gain() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let data = full_data();
    write_report(tmp.path(), &data).expect("report");
    let read = |name: &str| {
        let mut r = hound::WavReader::open(tmp.path().join(name)).expect("wav");
        let spec = r.spec();
        assert_eq!(spec.sample_rate, WAV_RATE_HZ);
        assert_eq!(spec.channels, 1);
        assert_eq!(spec.sample_format, hound::SampleFormat::Float);
        assert_eq!(spec.bits_per_sample, 32);
        let s: Vec<f32> = r.samples::<f32>().map(|v| v.expect("sample")).collect();
        s
    };
    let base = read("baseline.wav");
    let knee = read("rail-stacks-10.wav");
    // The fixture's pass-by time, 3.5 s, at 48 kHz (the 0.2 s steady signal looped).
    assert_eq!(base.len(), 168_000);
    let peak = |s: &[f32]| s.iter().fold(0.0f32, |m, v| m.max(v.abs())) as f64;
    // Loudest file at the target peak; the quieter keeps its 1:10 ratio (one common gain).
    assert!(
        (peak(&base) - TARGET_PEAK).abs() < 1e-6,
        "peak {}",
        peak(&base)
    );
    assert!((peak(&knee) / peak(&base) - 0.1).abs() < 1e-3);
    // Faded in and out (no click): the ends are near silence.
    assert!(base[0].abs() < 1e-3 && base[base.len() - 1].abs() < 1e-3);
    let summary = read_report_data(tmp.path())
        .expect("data")
        .audio_summary
        .expect("summary");
    // Resampled baseline peak ≈ 2 Pa, so gain ≈ 0.5 / 2 Pa.
    assert!(
        (summary.gain_per_pa - 0.25).abs() < 0.25 * 0.01,
        "gain {}",
        summary.gain_per_pa
    );
}

/// Band-limited resampling (sampling theorem): tones in the pass band keep their amplitude,
/// tones above the output Nyquist frequency (24 kHz) are removed before they alias. The
/// Blackman window's pass-band ripple is about 0.02 % and its stop band about −74 dB
/// (S. W. Smith, *The Scientist and Engineer's Guide to DSP*, ch. 16); with f_c = 21.6 kHz
/// and 24 zero crossings the transition band is about 19.1-24.1 kHz. Bounds: 0.01 dB in the
/// pass band (up to 19 kHz), −70 dB in the stop band (from 24.1 kHz), leaving room for the
/// finite signal length.
#[test]
fn resampling_keeps_pass_band_and_rejects_aliases() {
    let rate = 100_000.0;
    let out = WAV_RATE_HZ as f64;
    let n = 20_000;
    let gain_db = |f: f64| {
        let y = resample(&sine(n, rate, f, 1.0), rate, out);
        // 0.18 s kept: a whole number of periods of every test tone.
        let y = &y[480..y.len() - 480];
        let rms = (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt();
        20.0 * (rms * 2f64.sqrt()).log10()
    };
    for f in [100.0, 1_000.0, 10_000.0, 19_000.0] {
        let g = gain_db(f);
        assert!(g.abs() < 0.01, "pass band: {f} Hz gain {g} dB");
    }
    for f in [24_100.0, 30_000.0, 45_000.0] {
        let g = gain_db(f);
        assert!(g < -70.0, "stop band: {f} Hz gain {g} dB");
    }
    // Sample by sample against the exact tone at the output instants.
    let y = resample(&sine(n, rate, 1000.0, 1.0), rate, out);
    let exact = sine(y.len(), out, 1000.0, 1.0);
    let err = y[500..y.len() - 500]
        .iter()
        .zip(&exact[500..])
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(err < 1e-3, "pass-band error {err}");
    // Upsampling too: 24 kHz → 48 kHz keeps a 1 kHz tone.
    let up = resample(&sine(4800, 24_000.0, 1000.0, 1.0), 24_000.0, out);
    let amp = up[500..up.len() - 500]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    assert!((amp - 1.0).abs() < 1e-3, "upsampled amplitude {amp}");
}

// ---------------------------------------------------------------------------------------
// Output dir and run record

#[test]
fn failed_run_leaves_nothing_and_earlier_files_survive() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path();
    fs::write(dir.join("report.md"), "earlier run").expect("seed file");
    {
        let mut out = OutputDir::create(dir).expect("create");
        out.write("report.md", b"new, unfinished").expect("write");
        out.write("pareto.svg", b"<svg></svg>").expect("write");
        assert!(out.write("../escape.txt", b"x").is_err());
        assert!(out.write(".hidden", b"x").is_err());
        // Dropped without commit: the run "failed".
    }
    let names: Vec<String> = fs::read_dir(dir)
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["report.md".to_string()]);
    assert_eq!(
        fs::read_to_string(dir.join("report.md")).expect("read"),
        "earlier run"
    );

    let mut out = OutputDir::create(dir).expect("create");
    out.write("report.md", b"new").expect("write");
    let paths = out.commit().expect("commit");
    assert_eq!(paths, vec![dir.join("report.md")]);
    assert_eq!(
        fs::read_to_string(dir.join("report.md")).expect("read"),
        "new"
    );
    assert!(staging_left(dir).is_empty());
}

/// Reference dates: POSIX time (checked with `date -u -d @<secs>`), including the 2000 leap
/// day and the non-leap century year 2100.
#[test]
fn iso8601_matches_reference_dates() {
    assert_eq!(iso8601_from_unix_seconds(0), "1970-01-01T00:00:00Z");
    assert_eq!(
        iso8601_from_unix_seconds(951_782_400),
        "2000-02-29T00:00:00Z"
    );
    assert_eq!(
        iso8601_from_unix_seconds(1_700_000_000),
        "2023-11-14T22:13:20Z"
    );
    assert_eq!(
        iso8601_from_unix_seconds(4_102_444_800),
        "2100-01-01T00:00:00Z"
    );
    assert_eq!(civil_from_days(-1), (1969, 12, 31));
}

/// SHA-256 of "abc": FIPS 180-2, Appendix B.1.
#[test]
fn run_record_fields() {
    let h = sha256_hex(b"abc");
    assert_eq!(
        h,
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
    let (mut r, started) = RunRecord::start(&h, 7);
    r.finish(started);
    assert_eq!(r.tool_version, env!("CARGO_PKG_VERSION"));
    assert_eq!(r.seed, 7);
    assert!(r.threads >= 1);
    assert!(r.wall_time_s >= 0.0);
    assert!(r.start_time_utc.ends_with('Z') && r.start_time_utc.len() == 20);
    let json = serde_json::to_string(&r).expect("json");
    let back: RunRecord = serde_json::from_str(&json).expect("parse");
    assert_eq!(back, r);
}

#[test]
fn quiet_progress_is_hidden() {
    let p = Progress::new(100, true);
    assert!(p.is_hidden());
    p.inc(3);
    p.set_best(&["peak SPL".into(), "total SPL (A)".into()], [85.0, 95.0]);
    assert_eq!(p.position(), 3);
    p.finish("done");
}

/// A robust design's levels are the worst case over its conditions: the report compares them
/// with no control judged the same way (the worst case of no control), not with the nominal
/// no control.
#[test]
fn robust_designs_are_compared_with_the_robust_no_control() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut data = full_data();
    data.robust_baseline = Some(dither_opt::model::RobustFigures {
        statistic: "worst case".into(),
        peak_spl_db: 120.0,
        total_spl_db: 119.0,
        conditions: Vec::new(),
        not_judged: Vec::new(),
    });
    write_report(tmp.path(), &data).expect("report");
    let md = fs::read_to_string(tmp.path().join("report.md")).expect("md");
    // The knee's peak is 85.0 dB: 35 dB below the worst-case 120 dB (33 below the nominal).
    assert!(md.contains("85.0 dB (-35.0 dB vs no control)"), "{md}");
    assert!(!md.contains("85.0 dB (-33.0 dB vs no control)"));
}
