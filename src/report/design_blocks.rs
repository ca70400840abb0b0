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
    out.push(p(quench_share(r)));
    let db = |x: Option<f64>| x.map(fmt_db).unwrap_or_else(|| "-".to_string());
    out.push(Block::Table {
        headers: [
            "condition",
            "changed inputs",
            "state",
            "squeal",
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
                    if c.inputs.is_empty() {
                        "(the problem's own)".to_string()
                    } else {
                        c.inputs.clone()
                    },
                    c.state.clone(),
                    match c.squeals {
                        Some(true) => "squeals",
                        Some(false) => "quenched",
                        None => "-",
                    }
                    .to_string(),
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

/// "Quenched in k of n conditions (...)": the share of the conditions in which the design
/// quenches the squeal ([`crate::model::DesignOutcome::squeals_against`] no control there),
/// and where it does not.
pub fn quench_share(r: &crate::model::RobustFigures) -> String {
    if !r.complete() {
        // Stopped once no better than no control: the share of the judged ones only.
        return format!(
            "Quenched in {} of the {} conditions judged; not judged (already no better than \
             no control at those): {}.",
            r.quenched_count(),
            r.conditions.len(),
            r.not_judged.join(", ")
        );
    }
    let n = r.conditions.len();
    let quenched = r.quenched_count();
    let squealing: Vec<&str> = r
        .conditions
        .iter()
        .filter(|c| c.squeals != Some(false))
        .map(|c| c.name.as_str())
        .collect();
    if squealing.is_empty() {
        format!("Quenched in every one of the {n} conditions.")
    } else {
        format!(
            "Quenched in {quenched} of {n} conditions ({:.0} %); squeals (or does not run) in: {}.",
            100.0 * quenched as f64 / n.max(1) as f64,
            squealing.join(", ")
        )
    }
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
        vec![
            data.headline_labels[0].clone(),
            change(d.peak_spl_db, base_peak),
        ],
        vec![
            data.headline_labels[1].clone(),
            change(d.total_spl_db, base_total),
        ],
    ];
    let pass_by = d.listener.is_some() && data.headline_labels[0].starts_with("pass-by");
    if let (Some(t), true) = (&d.dither_tone, pass_by) {
        rows.push(vec![
            "dither tone at the fixed receiver (wheel only, Eq 14)".to_string(),
            format!(
                "f0 = {}: loudest {} at {}; the squeal there without it {} at {}",
                with_unit(t.frequency_hz, "Hz"),
                fmt_db(t.tone_spl_db),
                with_unit(t.tone_peak_frequency_hz, "Hz"),
                fmt_db(t.without_tone.peak_spl_db),
                with_unit(t.without_tone.peak_frequency_hz, "Hz")
            ),
        ]);
    }
    if let (Some(t), false) = (&d.dither_tone, pass_by) {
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
    if let Some(l) = &d.listener {
        listener_blocks(l, base.and_then(|b| b.listener.as_ref()), out);
    }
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
                let m = &m.for_display();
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
/// What the listener hears of a design (or of no control): each source's A-weighted level at
/// the pass-by maximum and over the pass-by time, beside no control's, and the dither tone's
/// audibility.
pub(super) fn listener_blocks(
    l: &crate::model::listen::ListenerFigures,
    base: Option<&crate::model::listen::ListenerFigures>,
    out: &mut Vec<Block>,
) {
    let level = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.1}"));
    let mut headers = vec![
        "source".to_string(),
        "at L_pAFmax, dB(A)".to_string(),
        "L_pAeq,Tp, dB(A)".to_string(),
    ];
    if base.is_some() {
        headers.push("no control: at L_pAFmax".to_string());
        headers.push("no control: L_pAeq,Tp".to_string());
    }
    type Pick = fn(&crate::model::listen::SourceLevels) -> Option<f64>;
    let sources: [(&str, Pick); 5] = [
        ("wheel: squeal and the rest", |s| s.wheel_dba),
        ("wheel: dither tone", |s| s.wheel_tone_dba),
        ("rail: squeal and the rest", |s| s.rail_dba),
        ("rail: dither tone", |s| s.rail_tone_dba),
        ("background (rolling noise)", |s| s.background_dba),
    ];
    let rows = sources
        .iter()
        .map(|(name, pick)| {
            let mut row = vec![
                name.to_string(),
                level(pick(&l.at_max)),
                level(pick(&l.over_passby)),
            ];
            if let Some(b) = base {
                row.push(level(pick(&b.at_max)));
                row.push(level(pick(&b.over_passby)));
            }
            row
        })
        .collect();
    out.push(Block::Paragraph(format!(
        "What the listener hears over the pass-by: L_pAFmax {:.1} dB, L_pAeq,Tp {:.1} dB, TEL \
         {:.1} dB (T_p = {:.2} s); the squeal (wheel and rail, without the dither tone) is {} \
         the background.",
        l.passby.l_pafmax_db,
        l.passby.l_paeq_tp_db,
        l.passby.tel_db,
        l.passby.passby_time_s,
        l.squeal_over_background_db
            .map_or("heard without".to_string(), |d| if d >= 0.0 {
                format!("{d:.1} dB above")
            } else {
                format!("{:.1} dB below", -d)
            })
    )));
    out.push(Block::Table { headers, rows });
    if let Some(t) = &l.tone {
        out.push(Block::Paragraph(match &t.audibility {
            Some(a) => format!(
                "Dither tone at the maximum: {:.1} dB at {:.0} Hz, audibility {:.1} dB over the \
                 masking noise of its critical band (ISO/PAS 20065), tone adjustment K_t {:.0} \
                 dB{}.",
                t.level_db,
                t.frequency_hz,
                a.audibility_db,
                a.adjustment_db,
                if a.audible { "" } else { " (not audible)" }
            ),
            None => format!(
                "Dither tone at the maximum: {:.1} dB at {:.0} Hz.",
                t.level_db, t.frequency_hz
            ),
        }));
    }
}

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
