//! `dither-opt simulate`: one design (or the baseline) in the time domain, with its metrics.

use std::path::PathBuf;

use dither_opt::model::{DesignOutcome, DesignPoint};
use dither_opt::report::output::{default_output_dir, OutputDir, RunRecord};
use dither_opt::run::simulated::{self, Simulated};

use super::{failure, load, CliError};

/// Arguments of `simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Problem file (default: the built-in case study).
    pub problem: Option<PathBuf>,
    /// Catalogue entry to drive (default: none, the no-control baseline).
    #[arg(long)]
    pub actuator: Option<String>,
    /// AC voltage amplitude V0, V.
    #[arg(long, default_value_t = 10.0)]
    pub amplitude: f64,
    /// Dither frequency f0, Hz.
    #[arg(long, default_value_t = 10_000.0)]
    pub frequency: f64,
    /// Print the outcome as JSON.
    #[arg(long)]
    pub json: bool,
    /// Output directory (default: results/<problem name>/simulate/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write the time series at the integrator's full rate (default: the analysis window
    /// thinned to at most 4000 points).
    #[arg(long)]
    pub full: bool,
    /// Also judge the baseline and the design over the problem's `[robust]` conditions and
    /// scenarios, as the search does, and print each condition's figures.
    #[arg(long)]
    pub scenarios: bool,
}

/// The contact signals of a run as CSV (time, wheel velocity, creepage, forces, rail
/// displacement and velocity, AC drive), every `step`-th sample.
fn series_csv(sim: &Simulated, full: bool) -> String {
    let w = &sim.output.window;
    let step = if full {
        1
    } else {
        w.len().div_ceil(4000).max(1)
    };
    let mut s = String::from(
        "time_s,wheel_lateral_velocity_m_per_s,lateral_creepage,lateral_force_n,normal_force_n,rail_lateral_displacement_m,rail_lateral_velocity_m_per_s,drive_v\n",
    );
    for i in (0..w.len()).step_by(step) {
        s += &format!(
            "{},{},{},{},{},{},{},{}\n",
            w.time[i],
            w.wheel_lateral_velocity[i],
            w.creepage[i],
            w.lateral_force[i],
            w.normal_force[i],
            w.rail_lateral_displacement[i],
            w.rail_lateral_velocity[i],
            w.voltage[i]
        );
    }
    s
}

fn describe(o: &DesignOutcome) -> String {
    let mut s = format!("{}: {}", o.actuator, o.state.describe());
    if let Some(m) = &o.metrics {
        s += &format!(
            "\n  peak SPL {:.1} dB at {:.1} Hz (mode {:?}), total {:.1} dB / {:.1} dB(A), squeal: {}",
            m.peak_spl_db, m.peak_frequency_hz, o.peak_mode, m.total_spl_db, m.total_spl_dba, m.squeal
        );
        if let Some(t) = &m.dither_tone {
            let (w, wo) = (&t.with_tone, &t.without_tone);
            s += &format!(
                "\n  dither tone (f0 = {:.0} Hz and harmonics) {:.1} dB at {:.0} Hz ({}); without it: peak {:.1} dB at {:.1} Hz, total {:.1} dB / {:.1} dB(A); with it: peak {:.1} dB, total {:.1} dB / {:.1} dB(A)",
                t.frequency_hz,
                t.tone_spl_db,
                t.tone_peak_frequency_hz,
                if t.counted { "counted in the figures above" } else { "excluded from the figures above" },
                wo.peak_spl_db, wo.peak_frequency_hz, wo.total_spl_db, wo.total_spl_dba,
                w.peak_spl_db, w.total_spl_db, w.total_spl_dba
            );
        }
    }
    let st = &o.steady;
    s += &format!(
        "\n  wheel lateral velocity amplitude {:.3e} m/s, creepage [{:.4e}, {:.4e}], F2 [{:.0}, {:.0}] N, F3 [{:.0}, {:.0}] N, dither slip velocity {:.3e} m/s",
        st.wheel_velocity_amplitude,
        st.creepage_range[0],
        st.creepage_range[1],
        st.lateral_force_range[0],
        st.lateral_force_range[1],
        st.normal_force_range[0],
        st.normal_force_range[1],
        st.dither_velocity_amplitude
    );
    if let Some(r) = &o.row {
        s += &format!(
            "\n  stack row: {} stacks, {} m apart ({:.2} per metre); worst stack {} at {:+.2} m: {:.3} mm",
            r.count,
            r.spacing,
            r.stacks_per_metre,
            r.worst_stack + 1,
            r.worst_stack_position,
            r.worst_stack_elongation * 1e3
        );
        for q in &r.passing {
            s += &format!(
                "\n    contact at {:+.2} m: peak {}, total {}, worst stack {:.3} mm, feasible {}",
                q.contact_offset,
                q.peak_spl_db.map_or("-".into(), |x| format!("{x:.1} dB")),
                q.total_spl_db.map_or("-".into(), |x| format!("{x:.1} dB")),
                q.worst_stack_elongation * 1e3,
                q.feasible
            );
        }
    }
    if let Some(l) = &o.limits {
        s += &format!(
            "\n  limits: feasible {}, worst margin {:.3}, dither/sliding velocity {:.3}",
            l.feasible, l.worst_margin, l.dither_velocity_ratio
        );
    }
    s
}

/// Runs `simulate`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let loaded = load(args.problem.as_ref())?;
    // The command line is checked before the model is built (half a minute of work).
    if let Some(name) = &args.actuator {
        if !loaded.problem.actuators.contains(name) {
            return Err(CliError::BadInput(format!(
                "--actuator: expected a catalogue entry of {} ({:?}), found {name:?}",
                loaded.source.name.display(),
                loaded.problem.actuators.names()
            )));
        }
    }
    if !(args.amplitude.is_finite() && args.amplitude >= 0.0) {
        return Err(CliError::BadInput(format!(
            "--amplitude: expected a voltage amplitude V0 >= 0 in V, found {}",
            args.amplitude
        )));
    }
    if !(args.frequency.is_finite() && args.frequency > 0.0) {
        return Err(CliError::BadInput(format!(
            "--frequency: expected a positive dither frequency f0 in Hz, found {}",
            args.frequency
        )));
    }
    let model = super::build_model(&loaded)?;
    let (record_start, started) = RunRecord::start(&loaded.hash, loaded.problem.seed);
    let mut record = record_start;
    let run = |label: &str, design: DesignPoint| Simulated::of(&model, label, &design);
    let baseline_run = run("baseline", DesignPoint::BASELINE);
    let design_run = match &args.actuator {
        Some(name) => {
            let (index, _) = model.actuator(name).ok_or_else(|| {
                CliError::Failure(format!(
                    "no actuator {name:?} in the catalogue ({:?})",
                    loaded.problem.actuators.names()
                ))
            })?;
            let label = format!("{name}-{}V-{}Hz", args.amplitude, args.frequency);
            Some(run(
                &label,
                DesignPoint {
                    actuator: Some(index),
                    amplitude: args.amplitude,
                    frequency: args.frequency,
                    relative_bandwidth: None,
                },
            ))
        }
        None => None,
    };
    // Over the robust conditions, as the search judges a design.
    let judged: Vec<(String, dither_opt::model::RobustFigures)> = if args.scenarios {
        let problem = dither_opt::model::DesignProblem::robust(&model).map_err(failure)?;
        std::iter::once(&baseline_run)
            .chain(design_run.as_ref())
            .filter_map(|sim| {
                let e = problem.judge_at_every_condition(&sim.outcome.design);
                e.details.robust.map(|r| (sim.label.clone(), r))
            })
            .collect()
    } else {
        Vec::new()
    };
    record.finish(started);
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| default_output_dir(&loaded.problem.name).join("simulate"));
    let mut out = OutputDir::create(&dir).map_err(failure)?;
    let runs: Vec<&Simulated> = std::iter::once(&baseline_run)
        .chain(design_run.as_ref())
        .collect();
    let mut signals = Vec::new();
    for sim in &runs {
        let stem = dither_opt::report::output::safe_file_stem(&sim.label);
        out.write(
            &format!("{stem}-timeseries.csv"),
            series_csv(sim, args.full).as_bytes(),
        )
        .map_err(failure)?;
        if let Some(spec) = simulated::spectrum_series(&model, sim) {
            let mut csv = String::from("frequency_hz,spl_db\n");
            for (f, l) in spec.frequency_hz.iter().zip(&spec.spl_db) {
                csv += &format!("{f},{l}\n");
            }
            out.write(&format!("{stem}-spectrum.csv"), csv.as_bytes())
                .map_err(failure)?;
            let mut thirds = String::from("centre_hz,spl_db\n");
            for b in &spec.third_octave {
                thirds += &format!("{},{}\n", b.centre_hz, b.spl_db);
            }
            out.write(&format!("{stem}-thirds.csv"), thirds.as_bytes())
                .map_err(failure)?;
        }
        if !sim.pressure.is_empty() {
            signals.push(simulated::pressure_signal(sim));
        }
    }
    if !signals.is_empty() {
        let audio = dither_opt::report::wav::encode_wavs(&signals).map_err(failure)?;
        for (name, bytes) in &audio.files {
            out.write(name, bytes).map_err(failure)?;
        }
    }
    let baseline = baseline_run.outcome.clone();
    let design = design_run.as_ref().map(|d| d.outcome.clone());
    out.write_json(
        "summary.json",
        &super::with_provenance(
            &loaded,
            serde_json::json!({ "baseline": baseline, "design": design, "conditions": judged }),
        ),
    )
    .map_err(failure)?;
    out.write_json("run.json", &record).map_err(failure)?;
    out.commit().map_err(failure)?;
    if args.json {
        let value =
            serde_json::json!({ "baseline": baseline, "design": design, "conditions": judged });
        super::print_json(&value)?;
        return Ok(());
    }
    say!("{}", describe(&baseline));
    if let Some(d) = &design {
        say!("{}", describe(d));
        if let (Some(b), Some(m)) = (&baseline.metrics, &d.metrics) {
            say!(
                "  reduction: peak {:.1} dB, total {:.1} dB, total(A) {:.1} dB",
                b.peak_spl_db - m.peak_spl_db,
                b.total_spl_db - m.total_spl_db,
                b.total_spl_dba - m.total_spl_dba
            );
        }
    }
    for (label, r) in &judged {
        say!(
            "{label} over {} conditions: {} {:.1} dB / {:.1} dB; {}",
            r.conditions.len(),
            r.statistic,
            r.peak_spl_db,
            r.total_spl_db,
            dither_opt::report::quench_share(r)
        );
        for c in &r.conditions {
            let level = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.1}"));
            say!(
                "  {:<12} {:>6} {:>6} dB  {:<9} {}",
                c.name,
                level(c.peak_spl_db),
                level(c.total_spl_db),
                match c.squeals {
                    Some(true) => "squeals",
                    Some(false) => "quenched",
                    None => c.state.as_str(),
                },
                c.inputs
            );
        }
    }
    Ok(())
}
