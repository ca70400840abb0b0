//! Discrete rail supports: rail pad, sleeper mass and ballast (paper Table 6).
//!
//! Each support is a pad (k_p + i omega c_p) in series with the sleeper (mass M_s) on the
//! ballast (k_b + i omega c_b). The sleeper's degree of freedom is condensed per frequency, so
//! the rail sees the dynamic stiffness
//!
//! ```text
//! K_s(omega) = k_p* (k_b* - omega² M_s) / (k_p* + k_b* - omega² M_s),  k* = k + i omega c
//! ```
//!
//! The parameters per rail seat are input data ([`VerticalSupport`], [`LateralSupport`],
//! [`SupportDamping`], with paper Table 6 and how its units and damping values are read);
//! here is the stiffness the rail sees.

use nalgebra::Complex;

pub use crate::problem::track::{LateralSupport, SupportDamping, VerticalSupport};

impl SupportDamping {
    /// The angular frequency the damping term is evaluated at, rad/s.
    pub fn damping_omega(&self, omega: f64) -> f64 {
        match self {
            SupportDamping::Viscous => omega,
            SupportDamping::Hysteretic {
                reference_angular_frequency,
            } => *reference_angular_frequency,
        }
    }
}

impl VerticalSupport {
    /// Dynamic stiffness of the support seen by the rail, N/m, at ω (rad/s), with the
    /// damping terms evaluated at `damping_omega` (= ω for viscous damping).
    pub fn dynamic_stiffness(&self, omega: f64, damping_omega: f64) -> Complex<f64> {
        series_support(
            self.pad_stiffness,
            self.pad_damping,
            self.sleeper_mass,
            self.ballast_stiffness,
            self.ballast_damping,
            omega,
            damping_omega,
        )
    }
}

impl LateralSupport {
    /// Lateral dynamic stiffness at the rail foot, N/m, at ω (rad/s), damping terms at
    /// `damping_omega`.
    pub fn dynamic_stiffness(&self, omega: f64, damping_omega: f64) -> Complex<f64> {
        series_support(
            self.pad_stiffness,
            self.pad_damping,
            self.sleeper_mass,
            self.ballast_stiffness,
            self.ballast_damping,
            omega,
            damping_omega,
        )
    }

    /// Roll dynamic stiffness of the pad, N m/rad (the sleeper does not roll).
    pub fn rotational_stiffness(&self, omega: f64) -> Complex<f64> {
        Complex::new(
            self.pad_rotational_stiffness,
            omega * self.pad_rotational_damping,
        )
    }
}

/// Pad in series with sleeper mass on ballast, N/m.
fn series_support(
    kp: f64,
    cp: f64,
    ms: f64,
    kb: f64,
    cb: f64,
    omega: f64,
    damping_omega: f64,
) -> Complex<f64> {
    let pad = Complex::new(kp, damping_omega * cp);
    let below = Complex::new(kb - omega * omega * ms, damping_omega * cb);
    pad * below / (pad + below)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At zero frequency the support is the two springs in series.
    #[test]
    fn static_support_is_springs_in_series() {
        let s = VerticalSupport::paper_table6();
        let k = s.dynamic_stiffness(0.0, 0.0);
        let expected = 350e6 * 50e6 / 400e6;
        assert!((k.re - expected).abs() < 1e-6 * expected && k.im.abs() < 1e-9);
    }
}
