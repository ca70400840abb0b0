//! A built model at changed operating or uncertain inputs, for the sensitivity study and the
//! robust design option: the wheel and track finite elements and the fit are
//! reused, only what the changed inputs enter is rebuilt (the contact, the radiator, the
//! modal damping).

use super::{radiator_for, Model, ModelError};
use crate::contact::Contact;
pub use crate::problem::robust::Variation;
use crate::wheel::WheelModel;

impl Model {
    /// This model with the inputs of `variation` changed. Values are checked as the problem
    /// file's are (a negative speed is an error, not a silent clamp).
    pub fn varied(&self, variation: &Variation) -> Result<Model, ModelError> {
        let mut model = self.clone();
        // Its components are no longer what its inputs build.
        model.keys = super::BuildKeys::default();
        let p = &mut model.loaded.problem;
        if let Some(speed) = variation.speed_kmh {
            p.operating.speed_kmh = speed;
        }
        if let Some(force) = variation.normal_force {
            p.operating.normal_force = force;
        }
        if let Some(creepage) = variation.lateral_creepage {
            p.operating.lateral_creepage = creepage;
        }
        if let Some(mu) = variation.mu_static {
            // Given directly, mu_stat replaces Eq 13 (the file may give either, not both).
            p.contact.friction.mu_static = Some(mu);
            p.contact.friction.rail_shear_strength = None;
            p.contact.friction.wheel_shear_strength = None;
        } else if let Some(factor) = variation.shear_strength_factor {
            let friction = &mut p.contact.friction;
            friction.rail_shear_strength = friction.rail_shear_strength.map(|t| t * factor);
            friction.wheel_shear_strength = friction.wheel_shear_strength.map(|t| t * factor);
        }
        if let Some(distance) = variation.receiver_distance {
            p.radiation.lateral_distance = distance;
        }
        if let Some(height) = variation.receiver_height {
            p.radiation.receiver_height = height;
        }
        let mut check = crate::problem::Validator::default();
        check.section("robust", |v| variation.validate(v));
        let violations = check.into_violations().into_iter().chain(p.validate());
        if let Some(first) = violations.into_iter().next() {
            return Err(ModelError::Problem(self.loaded.invalid(first)));
        }
        let p = &model.loaded.problem;
        model.contact = Contact::build(
            &p.contact,
            p.operating.normal_force,
            p.operating.speed(),
            p.wheel.rolling_radius,
        )?;
        if let Some(factor) = variation.wheel_damping_factor {
            // Checked with the variation above (a positive, finite factor).
            scale_damping(&mut model.wheel, factor);
            for actuator in &mut model.actuators {
                scale_damping(&mut actuator.wheel, factor);
            }
        }
        if let Some(shift) = variation.wheel_frequency_shift {
            // Checked with the problem's values above (a shift above -1).
            let factor = 1.0 + shift;
            scale_frequencies(&mut model.wheel, factor);
            for actuator in &mut model.actuators {
                scale_frequencies(&mut actuator.wheel, factor);
            }
            model.tracking_factor *= factor;
        }
        if let Some(error) = variation.tracking_error {
            model.tracking_factor *= 1.0 + error;
        }
        if let Some(factor) = variation.memory_time_factor {
            model.contact.friction_memory = model.contact.friction_memory.map(|tau| tau * factor);
        }
        if variation.receiver_distance.is_some() || variation.receiver_height.is_some() {
            let rate = model.settings.sample_rate;
            model.radiator = radiator_for(&model.loaded, &model.wheel, rate)?;
            for i in 0..model.actuators.len() {
                let radiator = radiator_for(&model.loaded, &model.actuators[i].wheel, rate)?;
                model.actuators[i].radiator = radiator;
            }
        }
        // The pass-by depends on the speed (its instants, its passage time) and on where the
        // microphone stands.
        if variation.speed_kmh.is_some()
            || variation.receiver_distance.is_some()
            || variation.receiver_height.is_some()
        {
            model.listener = super::listen::Listener::build(
                &model.loaded.problem,
                Some(&model.track),
                model.wheel.rolling_radius,
            )?;
        }
        Ok(model)
    }
}

/// Every mode's natural frequency times `factor`, the mode shapes kept (a uniform change of
/// the wheel's stiffness over its mass: temperature through Young's modulus).
fn scale_frequencies(wheel: &mut WheelModel, factor: f64) {
    for mode in &mut wheel.modes {
        mode.natural_frequency *= factor;
    }
}

fn scale_damping(wheel: &mut WheelModel, factor: f64) {
    for mode in &mut wheel.modes {
        mode.damping_ratio *= factor;
    }
}
