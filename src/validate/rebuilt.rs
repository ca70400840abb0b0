//! `validate`'s rows for physics the case study leaves out, each a rebuilt model beside the
//! problem file's own: the wheel modes with fewer than two nodal diameters, on the fixed hub
//! (what `lowest_nodal_diameters = 2` leaves out) and as the free wheelset's modes
//! (`[wheel.axle]`, [`crate::wheel::wheelset`]); and the vertical-lateral coupling at the
//! contact (`[track] contact_offset`, `[contact] contact_angle_deg`).

use rayon::prelude::*;

use super::contact::{squeal_band, squeal_text, stability_text};
use crate::model::{DesignOutcome, DesignPoint, Model};
use crate::problem::axle::AxleInput;
use crate::report::validation::ValidationRow;
use crate::sim::stability::StabilityReport;

/// A change of the problem file a row compares.
#[derive(Debug, Clone, Copy)]
enum Change {
    /// Every wheel mode from n = 0 up, on the fixed hub or, with `true`, on the default axle.
    LowModes { wheelset: bool },
    /// The contact `offset` m to the field side of the rail head's centreline, its normal
    /// tilted by `angle_deg`.
    Coupling { offset: f64, angle_deg: f64 },
}

/// The model of the problem with `change`; the message where it cannot be built (the row
/// then says so).
fn rebuilt(model: &Model, change: Change) -> Result<Model, String> {
    let mut loaded = model.loaded.clone();
    let p = &mut loaded.problem;
    match change {
        Change::LowModes { wheelset } => {
            p.wheel.lowest_nodal_diameters = 0;
            p.wheel.axle = wheelset.then(AxleInput::default);
        }
        Change::Coupling { offset, angle_deg } => {
            p.track.contact_offset = offset;
            p.contact.contact_angle_deg = angle_deg;
        }
    }
    Model::build_reusing(&loaded, model).map_err(|e| e.to_string())
}

/// The rows: the problem file's model (its `outcomes` of `designs` and its `stability`,
/// which the paper's rows computed), then each change: the linearised system, the baseline
/// and the paper's two designs (`designs`: the baseline first).
pub(super) fn rows(
    model: &Model,
    designs: &[DesignPoint],
    outcomes: &[&DesignOutcome],
    stability: &StabilityReport,
) -> Vec<ValidationRow> {
    let changes: [(&str, &str, Change, &str); 4] = [
        (
            "Wheel modes: n >= 0 on the fixed hub",
            "Squicciarini's two-contact wheelset (cited); no wheelset frequencies given",
            Change::LowModes { wheelset: false },
            "the hub held fixed: the n = 0, 1 modes load a rigid axle",
        ),
        (
            "Wheel modes: n >= 0 as the free wheelset's modes (default [wheel.axle])",
            "Squicciarini's two-contact wheelset (cited); no wheelset frequencies given",
            Change::LowModes { wheelset: true },
            "one contact (the outer wheel); axle torsion, rigid-body motion, suspension and \
             the second contact left out",
        ),
        (
            "Vertical-lateral coupling: contact 10 mm to the field side, normal level",
            "lateral dynamics only (no cross receptance, no contact angle)",
            Change::Coupling {
                offset: 0.010,
                angle_deg: 0.0,
            },
            "the rail's cross receptance from the vertical force's roll moment \
             (src/track/cross.rs), fitted as a passive 2x2 model",
        ),
        (
            "Vertical-lateral coupling: contact 10 mm to the field side, normal tilted 1.4 deg \
             (a low rail's running band, 1:40 cone)",
            "lateral dynamics only (no cross receptance, no contact angle)",
            Change::Coupling {
                offset: 0.010,
                angle_deg: 1.4,
            },
            "the cross receptance and the contact frame rotated by the contact angle \
             (src/model/coupling.rs): mode coupling can drive squeal as well as falling \
             friction",
        ),
    ];
    let variants: Vec<Result<Model, String>> = changes
        .par_iter()
        .map(|(_, _, change, _)| rebuilt(model, *change))
        .collect();
    let built: Vec<(usize, &Model)> = variants
        .iter()
        .enumerate()
        .filter_map(|(i, v)| v.as_ref().ok().map(|m| (i, m)))
        .collect();
    let models: Vec<&Model> = built.iter().map(|(_, m)| *m).collect();
    let evaluated = super::evaluate_variants(&models, designs);
    let lowest = model.loaded.problem.wheel.lowest_nodal_diameters;
    let text = |m: &Model, s: &StabilityReport, o: &[&DesignOutcome]| {
        format!(
            "{} wheel modes, {} track oscillators. Linearised: {}. Loudest line without the \
             dither's tone: baseline {}; rail 10 V 10 kHz {}; wheel 10 V 10 kHz {}",
            m.wheel.modes.len(),
            crate::model::track_oscillators(&m.track, 0.0).len(),
            stability_text(m, s),
            squeal_text(o[0], None),
            squeal_text(o[1], squeal_band(o[0])),
            squeal_text(o[2], squeal_band(o[0])),
        )
    };
    let mut rows = vec![ValidationRow {
        item: format!(
            "The problem file's model: wheel modes n >= {lowest}, lateral dynamics at the contact"
        ),
        paper: "n >= 2 modes of the wheel; the wheelset FE gives (2,0) at 365 Hz (Sec 6)".into(),
        tool: text(model, stability, outcomes),
        verdict: "the case study's model".into(),
        reason: "the problem file's choices: on a fixed hub the n = 0, 1 modes are not the \
                 wheelset's; the paper gives no contact position on the rail head"
            .into(),
    }];
    for (i, (item, paper, _, reason)) in changes.iter().enumerate() {
        let tool = match built.iter().position(|(j, _)| *j == i) {
            Some(v) => {
                let (outcomes, stability) = &evaluated[v];
                text(built[v].1, stability, &outcomes.iter().collect::<Vec<_>>())
            }
            None => format!(
                "not built: {}",
                variants[i].as_ref().err().map_or("", String::as_str)
            ),
        };
        rows.push(ValidationRow {
            item: (*item).into(),
            paper: (*paper).into(),
            tool,
            verdict: "option, for comparison".into(),
            reason: (*reason).into(),
        });
    }
    rows
}
