//! The report's first screen: the answer of the run in one sentence, what the listener hears
//! with and without it (the headline levels, everything counted), what it asks of the
//! hardware against each limit, how sure it is (conditions quenched, margins), what the
//! model leaves out, and links to the rest.

use super::data::{DesignSummary, ReportData, Warning};
use super::document::{capitalised, fmt_db, h, p, variables_text, with_unit, Block};
use crate::model::listen::ListenerFigures;

/// How far below the background a squeal's level is shown as "no squeal left", dB: 60 dB
/// under the rolling noise is far beyond what masking leaves audible.
const SQUEAL_GONE_DB: f64 = 60.0;

/// Title of the first section.
pub const ANSWER_HEADING: &str = "The answer";

/// The first screen's blocks. `sections` are the headings of the sections after it, for the
/// contents line.
pub fn blocks(data: &ReportData, warnings: &[Warning], sections: &[String]) -> Vec<Block> {
    let mut b = vec![h(2, ANSWER_HEADING)];
    let Some(decision) = &data.decision else {
        b.push(p(
            "This run holds no answer (it was cut short before the designs were chosen, or \
             it was written by a version without one): the sections below hold what it has.",
        ));
        b.push(Block::Contents(sections.to_vec()));
        return b;
    };
    let recommended = decision.recommended.as_deref().and_then(|n| data.design(n));
    b.push(Block::Answer(answer_sentence(data).unwrap_or_default()));
    let shown: Vec<&DesignSummary> = decision
        .recommended
        .iter()
        .chain(&decision.runner_up)
        .chain(&decision.candidates)
        .filter_map(|n| data.design(n))
        .collect();
    b.push(p(match (recommended, decision.runner_up.as_deref()) {
        (Some(_), Some(r)) => format!(
            "Chosen as {}. Beside it, the best design of the other kind of actuator ({r}); {}.",
            decision.basis,
            heard(data)
        ),
        (Some(_), None) => format!(
            "Chosen as {}; the search found no design of another kind of actuator that holds \
             its limits. {}.",
            decision.basis,
            capitalised(heard(data))
        ),
        (None, _) if shown.is_empty() => {
            "The search found no design that holds its limits.".to_string()
        }
        (None, _) => format!(
            "The best design of each kind of actuator, to show how far any came (the most \
             conditions quenched, then the lowest first headline level); {}.",
            heard(data)
        ),
    }));
    b.push(comparison(data, &shown));
    let margins: Vec<String> = data
        .quench_margins
        .iter()
        .filter(|m| shown.iter().any(|d| d.name == m.design))
        .map(|m| m.sentence())
        .collect();
    if !margins.is_empty() {
        b.push(p("Quench margins (the inputs that move a quench valley):"));
        b.push(Block::List(margins));
    }
    if !data.limitations.is_empty() {
        b.push(p("What the model leaves out or fixes by choice:"));
        b.push(Block::List(data.limitations.clone()));
    }
    if let Some(counts) = super::warnings::counts(warnings) {
        b.push(p(format!("Warnings: {counts} (see Warnings).")));
    }
    b.push(Block::Contents(sections.to_vec()));
    b
}

/// What the headline levels count, in words.
fn heard(data: &ReportData) -> &'static str {
    if data.headline_labels[0].starts_with("pass-by") {
        "the levels are what the listener hears over the pass-by, everything counted (wheel, \
         rail, the dither's own tone, the background)"
    } else {
        "the levels are the fixed receiver's (the wheel alone, Eq 14), not a pass-by"
    }
}

/// A change of a level smaller than this is hard to hear, dB (the just-noticeable
/// difference of level for broadband and tonal sounds is about 1 dB).
pub const NOTICEABLE_DB: f64 = 1.0;

/// The answer in one sentence: the design to build with its drive and what the listener
/// gains, or "buy nothing" with no control's levels; `None` without a decision.
pub fn answer_sentence(data: &ReportData) -> Option<String> {
    let decision = data.decision.as_ref()?;
    let (base_first, base_second, over) = no_control_levels(data);
    let labels = &data.headline_labels;
    let recommended = decision.recommended.as_deref().and_then(|n| data.design(n));
    Some(match recommended {
        Some(d) => format!(
            "Build {}: {} — {} {} → {} ({:+.1} dB), {} {} → {} ({:+.1} dB){over}.{}",
            drive_phrase(d),
            d.name,
            labels[0],
            fmt_db(base_first),
            fmt_db(d.peak_spl_db),
            d.peak_spl_db - base_first,
            labels[1],
            fmt_db(base_second),
            fmt_db(d.total_spl_db),
            d.total_spl_db - base_second,
            if d.peak_spl_db - base_first > -NOTICEABLE_DB
                && d.total_spl_db - base_second > -NOTICEABLE_DB
            {
                format!(
                    " Neither level falls by {NOTICEABLE_DB:.0} dB, which a listener can just \
                     tell: weigh that against the hardware."
                )
            } else {
                String::new()
            },
        ),
        None => format!(
            "Buy nothing: no design the search found is quieter than no control ({} {}, {} \
             {}{over}) by more than the front resolution.",
            labels[0],
            fmt_db(base_first),
            labels[1],
            fmt_db(base_second),
        ),
    })
}

/// No control's two headline levels as the designs are compared with them (the robust
/// statistic over the conditions where the run has them) and the phrase that says so.
fn no_control_levels(data: &ReportData) -> (f64, f64, String) {
    match (&data.robust_baseline, &data.baseline) {
        (Some(r), _) => (
            r.peak_spl_db,
            r.total_spl_db,
            format!(", {} over {} conditions", r.statistic, r.conditions.len()),
        ),
        (None, Some(s)) => (s.peak_spl_db, s.total_spl_db, String::new()),
        (None, None) => (f64::NAN, f64::NAN, String::new()),
    }
}

/// "wheel patches with a tracking sine at V0 = 103 V, f0 = 1783 Hz".
fn drive_phrase(d: &DesignSummary) -> String {
    match &d.hardware {
        Some(hw) => format!(
            "{} ({}) with a {} at {}",
            hw.actuator_kind,
            d.actuator,
            hw.drive_kind,
            variables_text(&d.variables)
        ),
        None => format!("{} at {}", d.actuator, variables_text(&d.variables)),
    }
}

/// A design's listener figures, or no control's (`None`).
fn listener_figures<'a>(
    data: &'a ReportData,
    design: Option<&'a DesignSummary>,
) -> Option<&'a ListenerFigures> {
    match design {
        Some(d) => d.listener.as_ref(),
        None => data.baseline.as_ref().and_then(|b| b.listener.as_ref()),
    }
}

/// The table of no control beside the designs shown: the listener's levels, the drive and
/// the hardware against each limit.
fn comparison(data: &ReportData, designs: &[&DesignSummary]) -> Block {
    let (base_first, base_second, over) = no_control_levels(data);
    let labels = &data.headline_labels;
    let mut headers = vec!["".to_string(), "no control".to_string()];
    headers.extend(designs.iter().map(|d| d.name.clone()));
    let dash = || "-".to_string();
    let delta = |v: f64, base: f64| {
        if v.is_finite() && base.is_finite() {
            format!("{} ({:+.1} dB)", fmt_db(v), v - base)
        } else {
            fmt_db(v)
        }
    };
    let nominal = |d: Option<&DesignSummary>| {
        listener_figures(data, d).map_or_else(dash, |l| {
            format!(
                "{} / {}",
                fmt_db(l.passby.l_pafmax_db),
                fmt_db(l.passby.l_paeq_tp_db)
            )
        })
    };
    let over_background = |d: Option<&DesignSummary>| {
        listener_figures(data, d)
            .and_then(|l| l.squeal_over_background_db)
            .map_or_else(dash, |x| {
                // A quenched squeal leaves only the numerical floor of its lines: a level
                // far below anything a listener could tell from silence is said so.
                if x < -SQUEAL_GONE_DB {
                    format!("below -{SQUEAL_GONE_DB:.0} dB (no squeal left)")
                } else {
                    format!("{x:+.1} dB")
                }
            })
    };
    let tone = |d: &DesignSummary| {
        d.listener
            .as_ref()
            .and_then(|l| l.tone.as_ref())
            .map_or_else(dash, |t| {
                let audible = match &t.audibility {
                    Some(a) if a.audible => format!(", audible ({:+.1} dB)", a.audibility_db),
                    Some(_) => ", not audible".to_string(),
                    None => String::new(),
                };
                format!(
                    "{} at {:.0} Hz{audible}",
                    fmt_db(t.level_db),
                    t.frequency_hz
                )
            })
    };
    let quenched = |d: &DesignSummary| d.robust.as_ref().map_or_else(dash, |r| r.quenched_share());
    let on_front = |d: &DesignSummary| {
        match data.pareto.iter().find(|q| q.design == d.name) {
            Some(q) if q.on_front => "yes",
            Some(_) => "no (dominated)",
            None => "-",
        }
        .to_string()
    };
    let hw = |d: &DesignSummary, f: &dyn Fn(&super::data::HardwareFigures) -> String| {
        d.hardware.as_ref().map_or_else(dash, f)
    };
    let of_limit = |value: f64, limit: f64, unit: &str, scale: f64| {
        format!(
            "{} of {} ({:.0} %)",
            with_unit(value * scale, unit),
            with_unit(limit * scale, unit),
            100.0 * value / limit
        )
    };
    type Row<'a> = (String, String, Box<dyn Fn(&DesignSummary) -> String + 'a>);
    let rows: Vec<Row> = vec![
        (
            "actuator, drive".into(),
            dash(),
            Box::new(|d| hw(d, &|h| format!("{}, {}", h.actuator_kind, h.drive_kind))),
        ),
        (
            "design variables".into(),
            dash(),
            Box::new(|d| variables_text(&d.variables)),
        ),
        (
            format!("{}{over}", labels[0]),
            fmt_db(base_first),
            Box::new(move |d| delta(d.peak_spl_db, base_first)),
        ),
        (
            format!("{}{over}", labels[1]),
            fmt_db(base_second),
            Box::new(move |d| delta(d.total_spl_db, base_second)),
        ),
        (
            "at the nominal: L_pAFmax / L_pAeq,Tp".into(),
            nominal(None),
            Box::new(move |d| nominal(Some(d))),
        ),
        (
            "squeal over the background (nominal)".into(),
            over_background(None),
            Box::new(move |d| over_background(Some(d))),
        ),
        (
            "dither tone at the listener (nominal)".into(),
            dash(),
            Box::new(tone),
        ),
        (
            "conditions quenched".into(),
            data.robust_baseline
                .as_ref()
                .map_or_else(dash, |r| format!("0 of {}", r.conditions.len())),
            Box::new(quenched),
        ),
        (
            "drive voltage (allowed range)".into(),
            dash(),
            Box::new(|d| {
                hw(d, &|h| {
                    format!(
                        "{} to {} ({} to {})",
                        with_unit(h.voltage_min_v, "V"),
                        with_unit(h.voltage_peak_v, "V"),
                        with_unit(h.voltage_range_v[0], "V"),
                        with_unit(h.voltage_range_v[1], "V")
                    )
                })
            }),
        ),
        (
            "peak current".into(),
            dash(),
            Box::new(|d| {
                hw(d, &|h| match h.current_limit_a {
                    Some(l) => of_limit(h.peak_current_a, l, "A", 1.0),
                    None => with_unit(h.peak_current_a, "A"),
                })
            }),
        ),
        (
            "reactive power (effort)".into(),
            dash(),
            Box::new(|d| hw(d, &|h| with_unit(h.reactive_power_va, "VA"))),
        ),
        (
            "peak stack elongation (bias offset + stroke)".into(),
            dash(),
            Box::new(|d| {
                hw(d, &|h| match (h.elongation_peak_m, h.elongation_limit_m) {
                    (Some(v), Some(l)) => of_limit(v, l, "mm", 1e3),
                    _ => "-".into(),
                })
            }),
        ),
        (
            "stack self-heating".into(),
            dash(),
            Box::new(|d| {
                hw(
                    d,
                    &|h| match (h.temperature_rise_k, h.temperature_rise_limit_k) {
                        (Some(v), Some(l)) => of_limit(v, l, "K", 1.0),
                        _ => "-".into(),
                    },
                )
            }),
        ),
        (
            "limits held (every condition)".into(),
            dash(),
            Box::new(|d| if d.feasible { "yes" } else { "NO" }.into()),
        ),
        ("on the front".into(), dash(), Box::new(on_front)),
    ];
    Block::Table {
        headers,
        rows: rows
            .iter()
            .map(|(name, base, cell)| {
                let mut row = vec![name.clone(), base.clone()];
                row.extend(designs.iter().map(|d| cell(d)));
                row
            })
            .collect(),
    }
}
