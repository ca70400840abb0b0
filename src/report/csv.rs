//! CSV tables for other tools: the evaluated designs (`pareto.csv`) and the optimiser's
//! every evaluation (`evaluations.csv`). RFC 4180 quoting. A figure an evaluation does not
//! have (it failed) is an empty cell, never `NaN` or `inf`; the state column says why.

use super::data::ParetoPoint;
use crate::model::DesignOutcome;
use crate::optimise::{EvalState, RunResult};

/// Quote a field if it holds a comma, a quote or a line break (RFC 4180).
pub fn field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// Every evaluated design, one row each: design, actuator, one column per design variable
/// (`name (unit)`, in order of first appearance; empty where a design lacks it), peak and
/// total SPL (dB re 20 µPa), effort, the dither tone's level and the peak SPL without it
/// (dB re 20 µPa; empty without dither), feasible, on_front. Numbers keep full precision.
pub fn pareto_csv(points: &[ParetoPoint]) -> String {
    let mut vars: Vec<(String, String)> = Vec::new();
    for p in points {
        for q in &p.variables {
            if !vars.iter().any(|(n, u)| *n == q.name && *u == q.unit) {
                vars.push((q.name.clone(), q.unit.clone()));
            }
        }
    }
    let mut header = vec!["design".to_string(), "actuator".to_string()];
    header.extend(vars.iter().map(|(n, u)| {
        if u.is_empty() {
            n.clone()
        } else {
            format!("{n} ({u})")
        }
    }));
    header.extend(
        [
            "peak_spl_db",
            "total_spl_db",
            "effort",
            "dither_tone_spl_db",
            "peak_spl_without_tone_db",
            "feasible",
            "on_front",
        ]
        .map(String::from),
    );
    let mut out = String::new();
    let line = |cells: Vec<String>| {
        let cells: Vec<String> = cells.iter().map(|c| field(c)).collect();
        cells.join(",") + "\n"
    };
    out.push_str(&line(header));
    for p in points {
        let mut row = vec![p.design.clone(), p.actuator.clone()];
        for (n, u) in &vars {
            let v = p.variables.iter().find(|q| q.name == *n && q.unit == *u);
            row.push(v.map(|q| q.value.to_string()).unwrap_or_default());
        }
        row.push(p.peak_spl_db.to_string());
        row.push(p.total_spl_db.to_string());
        row.push(p.effort.map(|e| e.to_string()).unwrap_or_default());
        for v in [p.dither_tone_spl_db, p.peak_spl_without_tone_db] {
            row.push(v.map(|x| x.to_string()).unwrap_or_default());
        }
        row.push(p.feasible.to_string());
        row.push(p.on_front.to_string());
        out.push_str(&line(row));
    }
    out
}

/// A number with full precision, or an empty cell where there is none (not finite).
pub fn number(v: f64) -> String {
    if v.is_finite() {
        v.to_string()
    } else {
        String::new()
    }
}

/// Every evaluation of the search, one row each in the order made: index, actuator, the
/// design variables (V, Hz, relative bandwidth), the state (`completed`, or why the
/// evaluation failed: diverged, non-physical, ...), the two headline levels (dB re 20 µPa,
/// empty for a failed evaluation), feasibility, the optimiser's label and, for a robust
/// design, the conditions in which it quenches the squeal (`k/n`).
pub fn evaluations_csv(result: &RunResult<DesignOutcome>) -> String {
    let mut s = String::from(
        "index,actuator,amplitude_v,frequency_hz,relative_bandwidth,state,peak_spl_db,total_spl_db,feasible,label,quenched_conditions\n",
    );
    for (i, ((_, e), label)) in result.evaluations.iter().zip(&result.labels).enumerate() {
        let d = &e.details;
        // "q/n"; "q/j of n" for a design judged at j conditions of n only.
        let quenched = d.robust.as_ref().map_or(String::new(), |r| {
            let (q, j) = (r.quenched_count(), r.conditions.len());
            if r.complete() {
                format!("{q}/{j}")
            } else {
                format!("{q}/{j} of {}", r.condition_count())
            }
        });
        // The judgement's reason where it failed (a robust design names the condition).
        let state = match &e.state {
            EvalState::Failed(why) => why.clone(),
            EvalState::Ok => d.state.describe(),
        };
        let level = |k: usize| e.objectives.get(k).map_or(String::new(), |v| number(*v));
        let cells = [
            i.to_string(),
            field(&d.actuator),
            number(d.design.amplitude),
            number(d.design.frequency),
            d.design.relative_bandwidth.map_or(String::new(), number),
            field(&state),
            level(0),
            level(1),
            e.is_feasible().to_string(),
            format!("{label:?}"),
            quenched,
        ];
        s += &cells.join(",");
        s.push('\n');
    }
    s
}
