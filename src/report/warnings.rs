//! The report's warnings: gathered from the run, the sensitivity study and the designs'
//! margins, grouped by severity and kind, and counted, so that one kind of finding repeated
//! for every design and input is one line, not twenty.

use super::data::{ReportData, Severity, Warning, WarningKind};
use super::document::{capitalised, margin_text, p, with_unit, Block};

/// Designs whose relative margin to a limit is below this fraction are flagged "near a limit"
/// (a violated limit is flagged whatever its scale).
pub const NEAR_LIMIT_FRACTION: f64 = 0.10;

/// Kinds listed as one counted line with a pointer to their table instead of one line each.
const SUMMARISED: [(WarningKind, &str); 1] = [(
    WarningKind::Flip,
    "see the Sensitivity section's Flags for each",
)];

/// The run's warnings, the sensitivity study's flags (as [`WarningKind::Flip`]), and one
/// per design margin that is violated or below [`NEAR_LIMIT_FRACTION`].
pub fn all_warnings(data: &ReportData) -> Vec<Warning> {
    let mut out = data.warnings.clone();
    // A recommendation that flips within a plausible input range must be seen.
    if let Some(s) = &data.sensitivity_study {
        out.extend(s.study.flags().into_iter().map(|message| Warning {
            kind: WarningKind::Flip,
            message,
        }));
    }
    for d in &data.designs {
        for m in d.margins.iter().map(|m| m.for_display()) {
            let violated = m.margin() < 0.0;
            let near = m.relative_margin().is_some_and(|r| r < NEAR_LIMIT_FRACTION);
            if violated || near {
                let (kind, what) = if violated {
                    (WarningKind::LimitViolated, "violates")
                } else {
                    (WarningKind::NearLimit, "is near")
                };
                out.push(Warning {
                    kind,
                    message: format!(
                        "design {} {what} the {} limit: {} against {} (margin {})",
                        d.name,
                        m.limit,
                        with_unit(m.value, &m.unit),
                        with_unit(m.limit_value, &m.unit),
                        margin_text(&m)
                    ),
                });
            }
        }
    }
    out
}

/// "2 serious, 1 caution, 3 notes"; `None` without warnings.
pub fn counts(warnings: &[Warning]) -> Option<String> {
    let parts: Vec<String> = [Severity::Serious, Severity::Caution, Severity::Note]
        .iter()
        .filter_map(|&s| {
            let n = warnings.iter().filter(|w| w.kind.severity() == s).count();
            (n > 0).then(|| {
                let word = match (s, n) {
                    (Severity::Note, 1) => "note",
                    (Severity::Note, _) => "notes",
                    (Severity::Caution, 1) => "caution",
                    (Severity::Caution, _) => "cautions",
                    (Severity::Serious, _) => "serious",
                };
                format!("{n} {word}")
            })
        })
        .collect();
    (!parts.is_empty()).then(|| parts.join(", "))
}

/// The Warnings section's blocks: the counts, what the severities mean, then one list per
/// severity (most severe first), each kind in [`SUMMARISED`] as one counted line.
pub fn blocks(warnings: &[Warning]) -> Vec<Block> {
    let Some(total) = counts(warnings) else {
        return vec![p("None.")];
    };
    let mut out = vec![p(format!(
        "{total}. Serious: a figure of the answer is wrong or incomplete as it stands (a limit \
         violated, a run cut short). Caution: the answer may not hold (near a limit, a \
         recommendation that flips within an input's plausible range, a table extrapolated, \
         data that contradict each other, a design that gains nothing). Note: a stated \
         choice or calibration."
    ))];
    for severity in [Severity::Serious, Severity::Caution, Severity::Note] {
        let of: Vec<&Warning> = warnings
            .iter()
            .filter(|w| w.kind.severity() == severity)
            .collect();
        if of.is_empty() {
            continue;
        }
        let mut items = Vec::new();
        for (kind, pointer) in SUMMARISED {
            let n = of.iter().filter(|w| w.kind == kind).count();
            if n > 0 {
                items.push(format!(
                    "[{}] {n} {}: {pointer}",
                    kind.word(),
                    plural(kind, n)
                ));
            }
        }
        items.extend(
            of.iter()
                .filter(|w| !SUMMARISED.iter().any(|(k, _)| *k == w.kind))
                .map(|w| format!("[{}] {}", w.kind.word(), w.message)),
        );
        out.push(p(format!("{}:", capitalised(severity.word()))));
        out.push(Block::List(items));
    }
    out
}

fn plural(kind: WarningKind, n: usize) -> &'static str {
    match (kind, n) {
        (WarningKind::Flip, 1) => "flag of the sensitivity study",
        (WarningKind::Flip, _) => "flags of the sensitivity study",
        _ => "findings",
    }
}
