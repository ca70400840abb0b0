//! The geometry of a pass-by: the vehicle moving past a microphone at the track side.
//!
//! The squealing wheel moves along the track (+x) at the speed V; the microphone stands at
//! x = 0, `receiver_lateral` from the radiating face's plane and `receiver_height` above the
//! wheel centre. The squeal is taken as steady along the curve: the pass-by moves the
//! receiver relative to the source, not the source's strength. For each reception time t
//! the wheel's position is the one at the emission time τ, the earlier root of
//! c (t − τ) = |r_mic − x_s(τ)| for x_s = V τ (straight, uniform motion):
//!
//! ```text
//! τ = [c² t − √(c⁴ t² − (c² − V²)(c² t² − d²))] / (c² − V²),    d² = lateral² + height²
//! ```
//!
//! The wave from there reaches the microphone from the direction ê, Doppler-shifted by
//! D = 1 / (1 − M cos ψ) (M = V/c, ψ between the motion and ê) and amplified by D², the far
//! field of a moving compact source (Dowling & Ffowcs Williams, Sound and Sources of Sound,
//! 1983, Sec 9.2). The ground is a plane `ground_below_centre` below the wheel centre; its
//! reflection is the same source heard at the microphone's image below that plane (an
//! image receiver: the direction the wave leaves the wheel is then the reflected ray's),
//! with the plane-wave reflection coefficient of [`Ground`].
//!
//! The rail is at rest: its vibration moves with the contact (x = V τ as well) but
//! radiates at the source frequency without Doppler shift.

use std::f64::consts::PI;

use num_complex::Complex64;

use super::{Air, RadiationError};

/// The ground between the track and the microphone.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Ground {
    /// No ground: free field.
    None,
    /// A rigid plane (reflection coefficient 1): the upper bound of the reflection.
    Rigid,
    /// A porous ground of the given flow resistivity (Pa s/m²), locally reacting, with the
    /// Delany–Bazley impedance (Delany & Bazley, Appl. Acoust. 3, 1970) and the plane-wave
    /// reflection coefficient (Z cos θ − ρc)/(Z cos θ + ρc), θ from the normal.
    Porous {
        /// Flow resistivity σ, Pa s/m² (grass 1e5 – 3e5, ballast 1e4 – 3e4).
        flow_resistivity: f64,
    },
}

impl Ground {
    /// Plane-wave reflection coefficient at `frequency` (Hz) for a ray at grazing angle
    /// `grazing` (rad, from the ground plane), in the e^{+iωt} convention.
    pub fn reflection(&self, frequency: f64, grazing: f64, air: &Air) -> Complex64 {
        match *self {
            Ground::None => Complex64::new(0.0, 0.0),
            Ground::Rigid => Complex64::new(1.0, 0.0),
            Ground::Porous { flow_resistivity } => {
                let rho_c = air.density * air.speed_of_sound;
                let x = air.density * frequency / flow_resistivity;
                // Delany–Bazley in SI form (Z = ρc [1 + 0.0571 X^-0.754 − i 0.087 X^-0.732],
                // X = ρ f / σ, for e^{+iωt}; Delany & Bazley 1970, as restated by Attenborough
                // et al., Predicting Outdoor Sound, 2007, Eq 5.9).
                let z = Complex64::new(
                    rho_c * (1.0 + 0.0571 * x.powf(-0.754)),
                    -rho_c * 0.087 * x.powf(-0.732),
                );
                let cos_normal = grazing.sin();
                (z * cos_normal - rho_c) / (z * cos_normal + rho_c)
            }
        }
    }
}

/// Where the microphone is and how the vehicle passes it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PassByGeometry {
    /// Vehicle speed V, m/s.
    pub speed: f64,
    /// The air.
    pub air: Air,
    /// Microphone distance from the radiating wheel face's plane, m (along the wheel axis).
    pub receiver_lateral: f64,
    /// Microphone height above the wheel centre, m (negative: below it).
    pub receiver_height: f64,
    /// Distance of the ground plane below the wheel centre, m.
    pub ground_below_centre: f64,
    /// The ground.
    pub ground: Ground,
    /// Microphone distance from the rail's axis, lateral, m.
    pub rail_lateral: f64,
    /// Microphone height above the rail's axis, m.
    pub rail_height: f64,
    /// The wheel is followed from `span` metres before the microphone to `span` after, m.
    pub span: f64,
    /// Step between reception times, s.
    pub time_step: f64,
}

/// One ray from the wheel to the microphone (direct or by the ground).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Ray {
    /// Unit direction the wave leaves the wheel in, wheel-centre coordinates.
    pub direction: [f64; 3],
    /// Path length, m.
    pub distance: f64,
    /// Doppler factor D = 1 / (1 − M cos ψ).
    pub doppler: f64,
    /// Grazing angle at the ground (for the reflected ray), rad.
    pub grazing: f64,
}

/// One reception instant of the pass-by.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Instant {
    /// Reception time, s (0: the wheel emitting abreast of the microphone arrives about
    /// d/c later).
    pub time: f64,
    /// The wheel's (and the contact's) position along the track at emission, m
    /// (microphone at 0).
    pub source_position: f64,
    /// The direct ray.
    pub direct: Ray,
    /// The ray reflected by the ground (present unless the ground is [`Ground::None`]).
    pub reflected: Option<Ray>,
}

impl PassByGeometry {
    /// Checks the geometry: positive speed below the speed of sound, a microphone in front
    /// of the face and above the ground, a positive span and time step.
    pub fn check(&self) -> Result<(), RadiationError> {
        let c = self.air.speed_of_sound;
        if !(self.speed > 0.0 && self.speed < 0.5 * c) {
            return Err(RadiationError::input(
                "pass-by speed",
                "positive and below half the speed of sound, m/s",
                self.speed,
            ));
        }
        if !(self.receiver_lateral > 0.0 && self.receiver_lateral.is_finite()) {
            return Err(RadiationError::input(
                "microphone distance from the wheel face",
                "positive, m",
                self.receiver_lateral,
            ));
        }
        if !(self.receiver_height > -self.ground_below_centre && self.receiver_height.is_finite()) {
            return Err(RadiationError::input(
                "microphone height",
                "above the ground, m",
                self.receiver_height,
            ));
        }
        if !(self.span > 0.0 && self.span.is_finite() && self.time_step > 0.0) {
            return Err(RadiationError::input(
                "pass-by span and time step",
                "positive, m and s",
                format!("{} m, {} s", self.span, self.time_step),
            ));
        }
        Ok(())
    }

    /// Emission time τ of the wave received at `time` from a source at x = V τ, s.
    fn emission_time(&self, time: f64, d2: f64) -> f64 {
        let c2 = self.air.speed_of_sound.powi(2);
        let v2 = self.speed.powi(2);
        let disc = c2 * c2 * time * time - (c2 - v2) * (c2 * time * time - d2);
        (c2 * time - disc.max(0.0).sqrt()) / (c2 - v2)
    }

    fn ray(&self, source_x: f64, height: f64) -> Ray {
        let d = [-source_x, self.receiver_lateral, height];
        let distance = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let direction = [d[0] / distance, d[1] / distance, d[2] / distance];
        let mach = self.speed / self.air.speed_of_sound;
        Ray {
            direction,
            distance,
            doppler: 1.0 / (1.0 - mach * direction[0]),
            grazing: (-direction[2]).asin().abs(),
        }
    }

    /// The reception instants, every `time_step` while the wheel is within `span` of the
    /// microphone (at emission).
    pub fn instants(&self) -> Vec<Instant> {
        let d2 = self.receiver_lateral.powi(2) + self.receiver_height.powi(2);
        let t_end = self.span / self.speed;
        let count = (2.0 * t_end / self.time_step).floor() as usize + 1;
        let image_height = -(2.0 * self.ground_below_centre + self.receiver_height);
        (0..count)
            .map(|k| {
                let time = -t_end + k as f64 * self.time_step;
                let tau = self.emission_time(time, d2);
                let x = self.speed * tau;
                let direct = self.ray(x, self.receiver_height);
                let reflected = (self.ground != Ground::None).then(|| self.ray(x, image_height));
                Instant {
                    time,
                    source_position: x,
                    direct,
                    reflected,
                }
            })
            .collect()
    }

    /// e^{−ikR}/R times the convective amplification D² of a ray at source frequency
    /// `frequency` (Hz).
    pub fn propagation(&self, ray: &Ray, frequency: f64) -> Complex64 {
        let k = 2.0 * PI * frequency / self.air.speed_of_sound;
        Complex64::from_polar(ray.doppler * ray.doppler / ray.distance, -k * ray.distance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geometry() -> PassByGeometry {
        PassByGeometry {
            speed: 12.5,
            air: Air::default(),
            receiver_lateral: 6.75,
            receiver_height: 1.04,
            ground_below_centre: 0.96,
            ground: Ground::Rigid,
            rail_lateral: 6.75,
            rail_height: 1.5,
            span: 40.0,
            time_step: 0.025,
        }
    }

    /// The emission time solves c (t − τ) = |r − V τ x̂| (the retarded-time condition).
    #[test]
    fn emission_satisfies_the_retarded_time_condition() {
        let g = geometry();
        for i in g.instants() {
            let r = i.direct.distance;
            let tau = i.source_position / g.speed;
            let residual = g.air.speed_of_sound * (i.time - tau) - r;
            assert!(residual.abs() < 1e-9, "{residual}");
        }
    }

    /// Approaching, the frequency rises by 1/(1 − M) far away; receding it falls by
    /// 1/(1 + M) (the Doppler shift of a source in uniform motion).
    #[test]
    fn doppler_factor_tends_to_the_far_limits() {
        let mut g = geometry();
        g.span = 5000.0;
        g.time_step = 1.0;
        let instants = g.instants();
        let mach = g.speed / g.air.speed_of_sound;
        let first = instants.first().unwrap().direct.doppler;
        let last = instants.last().unwrap().direct.doppler;
        assert!((first - 1.0 / (1.0 - mach)).abs() < 1e-5, "{first}");
        assert!((last - 1.0 / (1.0 + mach)).abs() < 1e-5, "{last}");
    }

    /// A locally reacting ground tends to a rigid one at normal incidence as the flow
    /// resistivity grows, and reflects −1 at grazing incidence (the plane-wave coefficient).
    #[test]
    fn porous_ground_limits() {
        let air = Air::default();
        let hard = Ground::Porous {
            flow_resistivity: 1e12,
        };
        let r = hard.reflection(500.0, PI / 2.0, &air);
        assert!((r - Complex64::new(1.0, 0.0)).norm() < 1e-3, "{r}");
        let soft = Ground::Porous {
            flow_resistivity: 2e5,
        };
        let r = soft.reflection(500.0, 0.0, &air);
        assert!((r + Complex64::new(1.0, 0.0)).norm() < 1e-9, "{r}");
    }
}
