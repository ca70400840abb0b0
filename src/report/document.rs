//! The report's content as a list of blocks (headings, paragraphs, tables, figures, lists),
//! built once from [`ReportData`] and rendered by both the HTML and the Markdown writer, so
//! the two reports always say the same thing. Text here is plain (unescaped): each renderer
//! escapes it for its format.

use super::data::{ReportData, Warning};
use super::design_blocks::{design_blocks, robust_blocks};
use super::plots::Figure;

pub use super::warnings::NEAR_LIMIT_FRACTION;

/// Unstable eigenvalues listed in the report (the fastest-growing ones).
pub const SHOWN_EIGENVALUES: usize = 15;

/// One block of the report.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// A heading (level 1 = title, 2 = section, 3 = subsection).
    Heading {
        /// Level 1-3.
        level: u8,
        /// Text.
        text: String,
    },
    /// A paragraph of plain text.
    Paragraph(String),
    /// A table with a header row.
    Table {
        /// Column titles.
        headers: Vec<String>,
        /// Rows of cells.
        rows: Vec<Vec<String>>,
    },
    /// A figure, by name (see [`Figure::name`]).
    Figure {
        /// Figure name (file stem).
        name: String,
        /// Caption.
        title: String,
    },
    /// A bulleted list.
    List(Vec<String>),
    /// The run's answer, set apart from the text around it (the first screen).
    Answer(String),
    /// Links to the report's sections, by their heading text (see [`anchor`]).
    Contents(Vec<String>),
}

/// The anchor of a heading: lower case, runs of anything but letters and digits turned into
/// one `-` (as GitHub's Markdown anchors, for the headings this report uses).
pub fn anchor(heading: &str) -> String {
    let mut out = String::new();
    for c in heading.chars().flat_map(char::to_lowercase) {
        if c.is_alphanumeric() {
            out.push(c);
        } else if !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
    }
    out.trim_end_matches('-').to_string()
}

/// A report: title and blocks.
#[derive(Debug, Clone, PartialEq)]
pub struct Document {
    /// Title.
    pub title: String,
    /// Content.
    pub blocks: Vec<Block>,
}

/// Format a number with about four significant digits (scientific outside 1e-3..1e6).
pub fn fmt_num(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let a = v.abs();
    if !(1e-3..1e6).contains(&a) {
        return format!("{v:.3e}");
    }
    let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// Format a level in dB with one decimal; `-` where there is none (a failed evaluation's
/// NaN).
pub fn fmt_db(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.1} dB")
    } else {
        "-".to_string()
    }
}

pub(super) fn with_unit(value: f64, unit: &str) -> String {
    if unit.is_empty() {
        fmt_num(value)
    } else {
        format!("{} {unit}", fmt_num(value))
    }
}

/// A margin as `0.4 µm (5.0 %)`, or without the percentage for a zero limit.
pub fn margin_text(m: &super::data::LimitMargin) -> String {
    match m.relative_margin() {
        Some(r) => format!("{} ({:.1} %)", with_unit(m.margin(), &m.unit), 100.0 * r),
        None => with_unit(m.margin(), &m.unit),
    }
}

/// The design variables as `V0 = 10 V, f0 = 10000 Hz`.
pub fn variables_text(vars: &[super::data::Quantity]) -> String {
    if vars.is_empty() {
        return "-".to_string();
    }
    vars.iter()
        .map(|q| format!("{} = {}", q.name, with_unit(q.value, &q.unit)))
        .collect::<Vec<_>>()
        .join(", ")
}

pub use super::warnings::all_warnings;

fn figure_block(figures: &[Figure], name: &str) -> Option<Block> {
    figures
        .iter()
        .find(|f| f.name == name)
        .map(|f| Block::Figure {
            name: f.name.clone(),
            title: f.title.clone(),
        })
}

pub(super) fn h(level: u8, text: &str) -> Block {
    Block::Heading {
        level,
        text: text.to_string(),
    }
}

/// `text` with its first letter in upper case.
pub(super) fn capitalised(text: &str) -> String {
    let mut c = text.chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}

pub(super) fn p(text: impl Into<String>) -> Block {
    Block::Paragraph(text.into())
}

pub(super) fn missing(what: &str) -> Block {
    p(format!("No {what} in this run."))
}

pub(super) fn change(value: f64, baseline: Option<f64>) -> String {
    match baseline {
        Some(b) => format!("{} ({:+.1} dB vs no control)", fmt_db(value), value - b),
        None => fmt_db(value),
    }
}

/// Build the report document. `figures` are the rendered plots (only those present are
/// referenced); `warnings` usually comes from [`all_warnings`].
pub fn build(data: &ReportData, figures: &[Figure], warnings: &[Warning]) -> Document {
    let mut b = Vec::new();

    b.push(h(2, "Problem summary"));
    if data.inputs.is_empty() {
        b.push(missing("resolved inputs"));
    } else {
        b.push(Block::Table {
            headers: ["key", "value", "unit", "source"]
                .map(String::from)
                .to_vec(),
            rows: data
                .inputs
                .iter()
                .map(|r| {
                    vec![
                        r.key.clone(),
                        r.value.clone(),
                        r.unit.clone(),
                        r.source.clone(),
                    ]
                })
                .collect(),
        });
    }

    b.push(h(2, "Squeal prediction without control"));
    match &data.baseline {
        Some(s) => {
            let mode = s
                .mode
                .map(|m| format!("({}, {})", m.n, m.m))
                .unwrap_or_else(|| "not identified".to_string());
            b.push(Block::Table {
                headers: vec!["quantity".to_string(), "value".to_string()],
                rows: vec![
                    vec![
                        "squeal frequency".to_string(),
                        with_unit(s.frequency_hz, "Hz"),
                    ],
                    vec!["mode (n, m)".to_string(), mode],
                    vec![data.headline_labels[0].clone(), fmt_db(s.peak_spl_db)],
                    vec![data.headline_labels[1].clone(), fmt_db(s.total_spl_db)],
                ],
            });
            if let Some(l) = &s.listener {
                super::design_blocks::listener_blocks(l, None, &mut b);
            }
            if let Some(r) = &data.robust_baseline {
                b.push(p(format!(
                    "No control at every operating condition of the robust design ({} of \
                     these is what the designs below are compared with):",
                    r.statistic
                )));
                robust_blocks(r, false, &mut b);
            }
            b.push(h(3, "Unstable eigenvalues"));
            if s.unstable_eigenvalues.is_empty() {
                b.push(p(
                    "No unstable eigenvalue (the linearised system is stable).",
                ));
            } else {
                b.push(p(
                    "Each eigenvalue belongs to the wheel mode with the largest share of its \
                     motion, or to the track when the wheel's share is below one half.",
                ));
                b.push(Block::Table {
                    headers: [
                        "belongs to",
                        "wheel share",
                        "real part σ (1/s)",
                        "frequency (Hz)",
                    ]
                    .map(String::from)
                    .to_vec(),
                    rows: s
                        .unstable_eigenvalues
                        .iter()
                        .take(SHOWN_EIGENVALUES)
                        .map(|e| {
                            let mode = e
                                .mode
                                .map(|m| format!("({}, {})", m.n, m.m))
                                .unwrap_or_else(|| "-".to_string());
                            vec![
                                if e.wheel_share < 0.5 {
                                    format!("track (its wheel part: {mode})")
                                } else {
                                    mode
                                },
                                format!("{:.0} %", 100.0 * e.wheel_share),
                                fmt_num(e.real_per_s),
                                fmt_num(e.frequency_hz),
                            ]
                        })
                        .collect(),
                });
                let more = s
                    .unstable_eigenvalues
                    .len()
                    .saturating_sub(SHOWN_EIGENVALUES);
                if more > 0 {
                    b.push(p(format!(
                        "... and {more} more unstable eigenvalues (`dither-opt stability --all` \
                         lists every eigenvalue)."
                    )));
                }
            }
        }
        None => b.push(missing("baseline prediction")),
    }

    b.push(h(2, "Recommended designs"));
    let recommended = data.recommended_designs();
    if recommended.is_empty() {
        b.push(missing("recommended design"));
        // Say why: with everything counted, no control is as good as any design found.
        if let Some(r) = &data.robust_baseline {
            let worst = r
                .conditions
                .iter()
                .max_by(|a, b| {
                    a.peak_spl_db
                        .unwrap_or(f64::NEG_INFINITY)
                        .total_cmp(&b.peak_spl_db.unwrap_or(f64::NEG_INFINITY))
                })
                .map_or(String::new(), |c| {
                    format!(", its loudest condition {} ({})", c.name, c.inputs)
                });
            b.push(p(format!(
                "No design the search evaluated is quieter than no control by more than the \
                 front resolution in either headline level, judged as the search judged them: \
                 the {} over {} conditions (no control {} / {}{worst}). \
                 The designs that quench the squeal in the most conditions are listed under \
                 Sensitivity.",
                r.statistic,
                r.conditions.len(),
                fmt_db(r.peak_spl_db),
                fmt_db(r.total_spl_db),
            )));
        }
    }
    for (role, d) in recommended {
        b.push(h(3, &format!("{}: {}", role.title(), d.name)));
        design_blocks(data, d, &mut b);
    }
    if let Some(decision) = &data.decision {
        let others = decision
            .runner_up
            .iter()
            .map(|n| ("runner-up of the other actuator", n));
        let candidates = decision.candidates.iter().map(|n| ("best of its kind", n));
        for (what, name) in others.chain(candidates) {
            if data.recommended.iter().any(|r| &r.design == name) {
                continue;
            }
            if let Some(d) = data.design(name) {
                b.push(h(3, &format!("{what}: {}", d.name)));
                design_blocks(data, d, &mut b);
            }
        }
    }
    for name in ["spectra", "time-histories", "elongation"] {
        if let Some(f) = figure_block(figures, name) {
            b.push(f);
        }
    }

    b.push(h(2, "Pareto front"));
    if let Some(f) = figure_block(figures, "pareto") {
        b.push(f);
        b.push(p(
            "Filled dots: the front (feasible, non-dominated); hollow: feasible but dominated; \
             faint: infeasible. Cross: no control. Ring: the knee.",
        ));
    }
    let mut front: Vec<_> = data
        .pareto
        .iter()
        .filter(|q| q.feasible && q.on_front)
        .collect();
    front.sort_by(|a, c| a.peak_spl_db.total_cmp(&c.peak_spl_db));
    if front.is_empty() {
        b.push(missing("Pareto front"));
    } else {
        b.push(Block::Table {
            headers: vec![
                "design".to_string(),
                "actuator".to_string(),
                "variables".to_string(),
                data.headline_labels[0].clone(),
                data.headline_labels[1].clone(),
                "effort".to_string(),
            ],
            rows: front
                .iter()
                .map(|q| {
                    vec![
                        q.design.clone(),
                        q.actuator.clone(),
                        variables_text(&q.variables),
                        fmt_db(q.peak_spl_db),
                        fmt_db(q.total_spl_db),
                        q.effort.map(fmt_num).unwrap_or_else(|| "-".to_string()),
                    ]
                })
                .collect(),
        });
    }

    b.push(h(2, "Sweeps"));
    if data.sweeps.is_empty() {
        b.push(missing("sweep"));
    }
    for (i, s) in data.sweeps.iter().enumerate() {
        if let Some(f) = figures
            .iter()
            .find(|f| f.name.starts_with(&format!("sweep-{i}-")))
        {
            b.push(figure_block(figures, &f.name).unwrap_or_else(|| missing("figure")));
        }
        b.push(Block::Table {
            headers: vec![
                format!("{} ({})", s.parameter, s.unit),
                data.headline_labels[0].clone(),
                data.headline_labels[1].clone(),
            ],
            rows: s
                .values
                .iter()
                .zip(s.peak_spl_db.iter().zip(&s.total_spl_db))
                .map(|(v, (pk, tot))| vec![fmt_num(*v), fmt_db(*pk), fmt_db(*tot)])
                .collect(),
        });
    }

    b.push(h(2, "Sensitivity"));
    match &data.sensitivity {
        _ if data.sensitivity_study.is_some() => {
            if let Some(record) = &data.sensitivity_study {
                b.extend(super::sensitivity::blocks(record, figures));
            }
        }
        Some(s) => {
            if let Some(f) = figure_block(figures, "tornado") {
                b.push(f);
            }
            b.push(Block::Table {
                headers: vec![
                    "parameter".into(),
                    "low".into(),
                    "high".into(),
                    format!("{} at low ({})", s.objective, s.unit),
                    format!("{} at high ({})", s.objective, s.unit),
                ],
                rows: s
                    .rows
                    .iter()
                    .map(|r| {
                        vec![
                            r.parameter.clone(),
                            with_unit(r.low_value, &r.unit),
                            with_unit(r.high_value, &r.unit),
                            fmt_num(r.objective_at_low),
                            fmt_num(r.objective_at_high),
                        ]
                    })
                    .collect(),
            });
        }
        None => b.push(missing("sensitivity table")),
    }
    if !data.quench_ranking.is_empty() {
        b.push(h(3, "Designs that quench in the most conditions"));
        b.push(p(
            "Every evaluated design, on the front or not, by the number of conditions in \
             which it quenches the squeal (its own peak at the fixed receiver at least the \
             squeal detector's margin below no control's at the same condition); the levels \
             are the headline's, combined over the conditions as the search combined them, \
             and at the nominal.",
        ));
        let labels = &data.headline_labels;
        let db2 = |x: [f64; 2]| format!("{} / {}", fmt_db(x[0]), fmt_db(x[1]));
        b.push(Block::Table {
            headers: vec![
                "design".into(),
                "variables".into(),
                "quenched in".into(),
                format!("combined {} / {}", labels[0], labels[1]),
                "at the nominal".into(),
                "limits held".into(),
            ],
            rows: data
                .quench_ranking
                .iter()
                .map(|q| {
                    vec![
                        q.design.clone(),
                        variables_text(&q.variables),
                        format!("{} of {}", q.quenched, q.conditions),
                        db2(q.combined),
                        q.nominal.map_or("-".into(), db2),
                        if q.feasible { "yes" } else { "NO" }.into(),
                    ]
                })
                .collect(),
        });
    }
    if !data.quench_margins.is_empty() {
        b.push(h(3, "Quench margins"));
        b.push(p(
            "Each input scanned over its range on an even grid (the nominal added), the \
             others at the problem's values: the contiguous range around the nominal in which \
             the design quenches the squeal (its own peak at the fixed receiver at least the \
             squeal detector's margin below no control's at the same value; the range's edges \
             lie within one grid step outside the ends given).",
        ));
        b.push(Block::List(
            data.quench_margins.iter().map(|m| m.sentence()).collect(),
        ));
    }

    b.push(h(2, "Optimiser convergence"));
    match figure_block(figures, "convergence") {
        Some(f) => b.push(f),
        None => b.push(missing("convergence history")),
    }

    super::audio_block::audio_blocks(data, &mut b);

    b.push(h(2, "Provenance"));
    match &data.provenance {
        Some(pv) => {
            let r = &pv.run;
            let opt = |v: Option<u64>| v.map(|v| v.to_string()).unwrap_or_else(|| "-".into());
            b.push(Block::Table {
                headers: vec!["item".to_string(), "value".to_string()],
                rows: vec![
                    vec!["evaluation budget".into(), opt(pv.evaluation_budget)],
                    vec!["evaluations".into(), opt(pv.evaluations)],
                    vec![
                        "search stopped by".into(),
                        pv.stop_reason.clone().unwrap_or_else(|| "-".into()),
                    ],
                    vec![
                        "sensitivity evaluations".into(),
                        data.sensitivity_study.as_ref().map_or("-".into(), |s| {
                            format!("{} ({:.1} s)", s.study.evaluations, s.wall_time_s)
                        }),
                    ],
                    vec!["seed".into(), r.seed.to_string()],
                    vec!["start (UTC)".into(), r.start_time_utc.clone()],
                    vec!["wall time".into(), format!("{:.1} s", r.wall_time_s)],
                    vec!["threads".into(), r.threads.to_string()],
                    vec!["phases".into(), r.phases_summary()],
                    vec!["dither-opt version".into(), r.tool_version.clone()],
                    vec!["problem file SHA-256".into(), r.problem_sha256.clone()],
                    vec!["command line".into(), r.command_line.join(" ")],
                ],
            });
        }
        None => b.push(missing("provenance record")),
    }

    b.push(h(2, "Warnings"));
    b.extend(super::warnings::blocks(warnings));

    // Figures not placed above are appended so nothing rendered is lost.
    let placed: Vec<String> = b
        .iter()
        .filter_map(|x| match x {
            Block::Figure { name, .. } => Some(name.clone()),
            _ => None,
        })
        .collect();
    for f in figures {
        if !placed.contains(&f.name) {
            b.push(Block::Figure {
                name: f.name.clone(),
                title: f.title.clone(),
            });
        }
    }

    let sections: Vec<String> = b
        .iter()
        .filter_map(|x| match x {
            Block::Heading { level: 2, text } => Some(text.clone()),
            _ => None,
        })
        .collect();
    let mut blocks = super::first_screen::blocks(data, warnings, &sections);
    blocks.append(&mut b);
    let b = blocks;

    let name = if data.problem_name.is_empty() {
        "unnamed problem"
    } else {
        &data.problem_name
    };
    Document {
        title: format!("dither-opt report: {name}"),
        blocks: b,
    }
}
