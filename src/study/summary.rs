//! The merged table of a study: per variant and actuator, the recommended design.
//!
//! The recommended design of an actuator in a variant is its design on the variant's
//! Pareto front with the lowest first headline level (the second breaks a tie), where that
//! level is below no control's (judged as the search judged it: over the conditions of a
//! robust design); otherwise the recommendation is "no control". The report layer reads
//! the variants' results into [`VariantResult`]s and writes the [`StudySummary`].

use serde::{Deserialize, Serialize};

/// The recommendation when no design of an actuator beats no control.
pub const NO_CONTROL: &str = "no control";

/// One design of a variant's front, as the summary needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontDesign {
    /// The actuator (catalogue name).
    pub actuator: String,
    /// Voltage amplitude V0, V.
    pub amplitude_v: f64,
    /// Dither frequency f0, Hz.
    pub frequency_hz: f64,
    /// The two headline levels (combined over the conditions of a robust design), dB.
    pub headline_db: [f64; 2],
    /// Reactive power of the drive, VA.
    pub effort_va: Option<f64>,
    /// Conditions in which it quenches the squeal, and conditions judged (robust designs).
    pub quenched: Option<(usize, usize)>,
}

/// A finished variant's results.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantResult {
    /// The variant's name.
    pub name: String,
    /// SHA-256 of its problem file.
    pub problem_sha256: String,
    /// Names of the two headline levels.
    pub headline_labels: [String; 2],
    /// No control's headline levels as the front is judged against them, dB.
    pub baseline_db: Option<[f64; 2]>,
    /// The actuators the search chose among, in the problem's order, with their kind
    /// (`rail stack, sine`).
    pub actuators: Vec<(String, String)>,
    /// The front.
    pub front: Vec<FrontDesign>,
}

/// A variant that is not in the table, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MissingVariant {
    /// The variant's name.
    pub variant: String,
    /// Its state (`not run`, `unfinished: ...`, or why its results cannot be read).
    pub state: String,
}

/// One row of the table: a variant's recommendation for one actuator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    /// The variant's name.
    pub variant: String,
    /// SHA-256 of its problem file.
    pub problem_sha256: String,
    /// No control's first headline level, dB.
    pub baseline_peak_db: Option<f64>,
    /// No control's second headline level, dB.
    pub baseline_total_db: Option<f64>,
    /// The actuator.
    pub actuator: String,
    /// Its kind and drive (`rail stack, sine`).
    pub kind: String,
    /// `design` or [`NO_CONTROL`].
    pub recommendation: String,
    /// V0 of the design, V.
    pub amplitude_v: Option<f64>,
    /// f0 of the design, Hz.
    pub frequency_hz: Option<f64>,
    /// The design's first headline level, dB.
    pub peak_db: Option<f64>,
    /// The design's second headline level, dB.
    pub total_db: Option<f64>,
    /// No control's first headline level less the design's, dB (0 for no control).
    pub reduction_db: f64,
    /// Reactive power of the drive, VA.
    pub effort_va: Option<f64>,
    /// Conditions in which the design quenches the squeal (robust designs).
    pub quenched: Option<usize>,
    /// Conditions judged (robust designs).
    pub conditions: Option<usize>,
}

/// The merged table of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudySummary {
    /// The study's name.
    pub study: String,
    /// Names of the two headline levels (of the first variant; `mixed` where variants
    /// differ).
    pub headline_labels: [String; 2],
    /// One row per finished variant and actuator, in study order.
    pub rows: Vec<SummaryRow>,
    /// The variants that failed or did not finish, in study order.
    pub missing: Vec<MissingVariant>,
}

/// The recommendation of one actuator in one variant.
fn recommend(v: &VariantResult, actuator: &str, kind: &str) -> SummaryRow {
    let best = v
        .front
        .iter()
        .filter(|d| d.actuator == actuator)
        .filter(|d| d.headline_db.iter().all(|l| l.is_finite()))
        .min_by(|a, b| {
            a.headline_db[0]
                .total_cmp(&b.headline_db[0])
                .then(a.headline_db[1].total_cmp(&b.headline_db[1]))
        })
        .filter(|d| v.baseline_db.is_none_or(|b| d.headline_db[0] < b[0]));
    let mut row = SummaryRow {
        variant: v.name.clone(),
        problem_sha256: v.problem_sha256.clone(),
        baseline_peak_db: v.baseline_db.map(|b| b[0]),
        baseline_total_db: v.baseline_db.map(|b| b[1]),
        actuator: actuator.to_string(),
        kind: kind.to_string(),
        recommendation: NO_CONTROL.to_string(),
        amplitude_v: None,
        frequency_hz: None,
        peak_db: None,
        total_db: None,
        reduction_db: 0.0,
        effort_va: None,
        quenched: None,
        conditions: None,
    };
    if let Some(d) = best {
        row.recommendation = "design".to_string();
        row.amplitude_v = Some(d.amplitude_v);
        row.frequency_hz = Some(d.frequency_hz);
        row.peak_db = Some(d.headline_db[0]);
        row.total_db = Some(d.headline_db[1]);
        row.reduction_db = v.baseline_db.map_or(0.0, |b| b[0] - d.headline_db[0]);
        row.effort_va = d.effort_va;
        row.quenched = d.quenched.map(|q| q.0);
        row.conditions = d.quenched.map(|q| q.1);
    }
    row
}

/// The table of a study: the finished variants' rows and the missing ones, in study order.
pub fn summarise(
    study: &str,
    results: &[VariantResult],
    missing: Vec<MissingVariant>,
) -> StudySummary {
    let mut labels = results
        .first()
        .map(|r| r.headline_labels.clone())
        .unwrap_or_else(|| ["peak SPL".into(), "total SPL".into()]);
    for (i, label) in labels.iter_mut().enumerate() {
        if results.iter().any(|r| r.headline_labels[i] != *label) {
            *label = "mixed".into();
        }
    }
    let rows = results
        .iter()
        .flat_map(|v| {
            v.actuators
                .iter()
                .map(move |(actuator, kind)| recommend(v, actuator, kind))
        })
        .collect();
    StudySummary {
        study: study.to_string(),
        headline_labels: labels,
        rows,
        missing,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn design(actuator: &str, peak: f64) -> FrontDesign {
        FrontDesign {
            actuator: actuator.into(),
            amplitude_v: 10.0,
            frequency_hz: 1000.0,
            headline_db: [peak, peak - 1.0],
            effort_va: Some(5.0),
            quenched: Some((2, 9)),
        }
    }

    #[test]
    fn each_actuator_gets_its_quietest_front_design_or_no_control() {
        let v = VariantResult {
            name: "a".into(),
            problem_sha256: "h".into(),
            headline_labels: ["p".into(), "t".into()],
            baseline_db: Some([80.0, 79.0]),
            actuators: vec![
                ("stack".into(), "rail stack, sine".into()),
                ("patch".into(), "wheel patches, sine".into()),
            ],
            front: vec![
                design("stack", 78.0),
                design("stack", 75.5),
                design("patch", 81.0),
            ],
        };
        let s = summarise("s", std::slice::from_ref(&v), Vec::new());
        assert_eq!(s.rows.len(), 2);
        assert_eq!(s.rows[0].recommendation, "design");
        assert_eq!(s.rows[0].peak_db, Some(75.5));
        assert!((s.rows[0].reduction_db - 4.5).abs() < 1e-12);
        assert_eq!(s.rows[0].quenched, Some(2));
        // Louder than no control: nothing to buy.
        assert_eq!(s.rows[1].recommendation, NO_CONTROL);
        assert_eq!(s.rows[1].reduction_db, 0.0);
        assert_eq!(s.rows[1].amplitude_v, None);
    }
}
