//! The report's blocks for one design and for a robust design's conditions (split from
//! [`super::document`], which assembles the whole report).

use super::data::{DesignSummary, LimitKind, ReportData};
use super::document::{change, fmt_db, fmt_num, margin_text, p, variables_text, with_unit, Block};
use crate::actuator::row::RowFigures;

/// A robust design's conditions: the combined figures are the table above.
pub(super) fn robust_blocks(r: &crate::model::RobustFigures, explain: bool, out: &mut Vec<Block>) {
    if explain {
        out.push(p(format!(
            "Robust design: peak and total SPL above are the {} over {} operating conditions; \
         the limits must hold at every one.",
            r.statistic,
            r.conditions.len()
        )));
    }
    let db = |x: Option<f64>| x.map(fmt_db).unwrap_or_else(|| "-".to_string());
    out.push(Block::Table {
        headers: [
            "condition",
            "state",
            "peak SPL",
            "peak at",
            "total SPL",
            "feasible",
        ]
        .map(String::from)
        .to_vec(),
        rows: r
            .conditions
            .iter()
            .map(|c| {
                vec![
                    c.name.clone(),
                    c.state.clone(),
                    db(c.peak_spl_db),
                    c.peak_frequency_hz
                        .map(|f| with_unit(f, "Hz"))
                        .unwrap_or_else(|| "-".to_string()),
                    db(c.total_spl_db),
                    if c.feasible { "yes" } else { "NO" }.to_string(),
                ]
            })
            .collect(),
    });
}

pub(super) fn design_blocks(data: &ReportData, d: &DesignSummary, out: &mut Vec<Block>) {
    let base = data.baseline.as_ref();
    // A robust design's levels are the robust statistic over the conditions: they are
    // compared with no control judged the same way (the nominal figures below, such as the
    // level with the other treatment of the tone, with the nominal no control).
    let (base_peak, base_total) = match (&data.robust_baseline, base) {
        (Some(r), _) => (Some(r.peak_spl_db), Some(r.total_spl_db)),
        (None, b) => (b.map(|b| b.peak_spl_db), b.map(|b| b.total_spl_db)),
    };
    let mut rows = vec![
        vec!["actuator".to_string(), d.actuator.clone()],
        vec!["design variables".to_string(), variables_text(&d.variables)],
        vec!["peak SPL".to_string(), change(d.peak_spl_db, base_peak)],
        vec!["total SPL".to_string(), change(d.total_spl_db, base_total)],
    ];
    if let Some(t) = &d.dither_tone {
        let (now, other) = if t.counted {
            ("counted in the peak and total above", "without it")
        } else {
            ("left out of the peak and total above", "with it")
        };
        let alt = if t.counted {
            &t.without_tone
        } else {
            &t.with_tone
        };
        let put_back = match t.harmonics_put_back {
            0 => String::new(),
            k => format!(
                "; the bins of {k} squeal harmonic{} inside its bands count, tone and all",
                if k == 1 { "" } else { "s" }
            ),
        };
        rows.push(vec![
            "dither tone".to_string(),
            format!(
                "f0 = {}: loudest {} at {} ({now}{put_back})",
                with_unit(t.frequency_hz, "Hz"),
                fmt_db(t.tone_spl_db),
                with_unit(t.tone_peak_frequency_hz, "Hz")
            ),
        ]);
        rows.push(vec![
            format!("peak SPL {other}"),
            format!(
                "{} at {}",
                change(alt.peak_spl_db, base.map(|b| b.peak_spl_db)),
                with_unit(alt.peak_frequency_hz, "Hz")
            ),
        ]);
    }
    if let Some(r) = &d.row {
        rows.push(vec![
            "stack row".to_string(),
            format!(
                "{} stacks {} apart ({} per metre of track); worst stack {} at {} from the contact: {} elongation",
                r.count,
                with_unit(r.spacing, "m"),
                fmt_num(r.stacks_per_metre),
                r.worst_stack + 1,
                with_unit(r.worst_stack_position, "m"),
                with_unit(r.worst_stack_elongation * 1e3, "mm")
            ),
        ]);
    }
    if let Some(e) = &d.effort {
        rows.push(vec![
            format!("effort ({})", e.name),
            with_unit(e.value, &e.unit),
        ]);
    }
    rows.push(vec![
        "feasible".to_string(),
        if d.feasible { "yes" } else { "NO" }.to_string(),
    ]);
    out.push(Block::Table {
        headers: vec!["quantity".to_string(), "value".to_string()],
        rows,
    });
    if let Some(r) = &d.robust {
        robust_blocks(r, true, out);
    }
    if let Some(r) = d.row.as_ref().filter(|r| !r.passing.is_empty()) {
        passing_blocks(r, out);
    }
    if d.margins.is_empty() {
        out.push(p("No limits apply to this design."));
        return;
    }
    out.push(Block::Table {
        headers: ["limit", "value", "limit value", "kind", "margin"]
            .map(String::from)
            .to_vec(),
        rows: d
            .margins
            .iter()
            .map(|m| {
                vec![
                    m.limit.clone(),
                    with_unit(m.value, &m.unit),
                    with_unit(m.limit_value, &m.unit),
                    match m.kind {
                        LimitKind::Upper => "upper",
                        LimitKind::Lower => "lower",
                    }
                    .to_string(),
                    margin_text(m),
                ]
            })
            .collect(),
    });
}

/// The wheel passing a row of stacks: each contact position between two stacks.
fn passing_blocks(r: &RowFigures, out: &mut Vec<Block>) {
    out.push(p(format!(
        "The wheel passes the row: the design was run with the contact at {} positions between \
         two stacks; its peak and total SPL above are the {} over them.",
        r.passing.len(),
        r.passing_statistic.as_deref().unwrap_or("combination")
    )));
    let db = |x: Option<f64>| x.map(fmt_db).unwrap_or_else(|| "-".to_string());
    out.push(Block::Table {
        headers: [
            "contact offset",
            "state",
            "peak SPL",
            "peak at",
            "total SPL",
            "worst stack elongation",
            "feasible",
        ]
        .map(String::from)
        .to_vec(),
        rows: r
            .passing
            .iter()
            .map(|q| {
                vec![
                    with_unit(q.contact_offset, "m"),
                    q.state.clone(),
                    db(q.peak_spl_db),
                    q.peak_frequency_hz
                        .map(|f| with_unit(f, "Hz"))
                        .unwrap_or_else(|| "-".to_string()),
                    db(q.total_spl_db),
                    with_unit(q.worst_stack_elongation * 1e3, "mm"),
                    if q.feasible { "yes" } else { "NO" }.to_string(),
                ]
            })
            .collect(),
    });
}
