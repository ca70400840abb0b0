//! Hertz's solution for two elastic bodies touching at a point (Johnson, *Contact Mechanics*,
//! 1985, Sec 4.2 and Eqs 3.64): the contact ellipse, the approach and the contact stiffness.
//!
//! The gap between the undeformed surfaces near the contact point is h = A x^2 + B y^2,
//! with x along rolling (direction 1) and y lateral (direction 2), and half-sums of the
//! principal curvatures A = (1/R_w1 + 1/R_r1)/2, B = (1/R_w2 + 1/R_r2)/2 (principal axes of
//! wheel and rail taken as aligned: the attack angle, a few mrad, is neglected). For a pressure
//! p0 sqrt(1 - x^2/a^2 - y^2/b^2) on an ellipse with major semi-axis a_M along the direction of
//! the *smaller* half-curvature A_s, minor semi-axis b_m, eccentricity e^2 = 1 - (b_m/a_M)^2,
//! Johnson's Eqs 3.64 give
//!
//! ```text
//! A_l / A_s = [ E(e)/(1 - e^2) - K(e) ] / [ K(e) - E(e) ]     (shape: solved for e)
//! a_M^3     = 3 N (K - E) / (2 pi E* A_s e^2)                  (size)
//! delta     = 3 N K(e) / (2 pi a_M E*)                         (approach)
//! k_H       = dN/d(delta) = 3 N / (2 delta)                    (N ~ delta^{3/2})
//! ```
//!
//! with 1/E* = (1 - nu_w^2)/E_w + (1 - nu_r^2)/E_r. So the semi-axis along rolling is the
//! major one when the lateral half-curvature B exceeds the rolling one A. In the case study
//! B = (0 + 1/0.3)/2 = 1.67 1/m exceeds A = (1/0.46 + 0)/2 = 1.09 1/m: the ellipse is longer
//! in the rolling direction, a > b.

use std::f64::consts::PI;

use super::elliptic::{complete_elliptic_with_complement, CompleteElliptic};
use super::ContactError;

/// The principal radii of curvature of wheel and rail at the contact point, m. A radius is
/// positive for a convex surface and negative for a concave one; `f64::INFINITY` means flat
/// in that direction (rail along the track; a conical tread across it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactGeometry {
    /// Wheel rolling radius R_w1 (in the rolling plane), m.
    pub wheel_rolling_radius: f64,
    /// Wheel transverse profile radius R_w2, m (infinite for a conical tread).
    pub wheel_profile_radius: f64,
    /// Rail longitudinal radius R_r1, m (infinite for straight or gently curved track).
    pub rail_longitudinal_radius: f64,
    /// Rail head transverse radius R_r2, m.
    pub rail_head_radius: f64,
}

impl ContactGeometry {
    /// Half-sums of curvatures (A along rolling, B lateral), 1/m.
    pub fn half_curvatures(&self) -> (f64, f64) {
        let a = 0.5 * (self.wheel_rolling_radius.recip() + self.rail_longitudinal_radius.recip());
        let b = 0.5 * (self.wheel_profile_radius.recip() + self.rail_head_radius.recip());
        (a, b)
    }
}

/// Young's modulus and Poisson's ratio of one body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elastic {
    /// Young's modulus E, Pa.
    pub young_modulus: f64,
    /// Poisson's ratio nu, dimensionless.
    pub poisson_ratio: f64,
}

impl Elastic {
    /// Shear modulus G = E / (2 (1 + nu)), Pa.
    pub fn shear_modulus(&self) -> f64 {
        self.young_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }
}

/// Contact modulus E*, with 1/E* = (1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2 (Johnson Eq 4.28), Pa.
pub fn contact_modulus(wheel: Elastic, rail: Elastic) -> f64 {
    let compliance = |m: Elastic| (1.0 - m.poisson_ratio.powi(2)) / m.young_modulus;
    1.0 / (compliance(wheel) + compliance(rail))
}

/// The Hertz contact at one normal load.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HertzPatch {
    /// Semi-axis along rolling (direction 1), a, m.
    pub a: f64,
    /// Semi-axis lateral (direction 2), b, m.
    pub b: f64,
    /// Mutual approach of distant points delta at the static load, m.
    pub approach: f64,
    /// Linearised Hertz stiffness k_H = dN/d(delta) = 3N/(2 delta) at the static load, N/m
    /// (Eq 7).
    pub stiffness: f64,
    /// Static normal force N the patch was computed for, N.
    pub normal_force: f64,
    /// Contact modulus E*, Pa.
    pub contact_modulus: f64,
    /// Maximum contact pressure p0 = 3N/(2 pi a b), Pa.
    pub peak_pressure: f64,
    /// Eccentricity squared e^2 = 1 - (minor/major)^2 of the ellipse.
    pub eccentricity_squared: f64,
}

/// Ratio A_l/A_s of the larger to the smaller half-curvature for an ellipse with
/// t = ln(minor/major) (Johnson Eqs 3.64 divided), from the AGM quantities without
/// cancellation: [E/(1-m) - K] / (K - E) = (1 - S/m) / ((1 - m) S/m), m = 1 - e^{2t}.
fn curvature_ratio(t: f64) -> Result<f64, ContactError> {
    let (el, m1) = elliptic_at(t)?;
    Ok((1.0 - el.s_over_m) / (m1 * el.s_over_m))
}

/// K, E, S/m and 1 - m at t = ln(minor/major).
fn elliptic_at(t: f64) -> Result<(CompleteElliptic, f64), ContactError> {
    let (m, m1) = (-(2.0 * t).exp_m1(), (2.0 * t).exp());
    let el =
        complete_elliptic_with_complement(m, m1).map_err(|e| ContactError::Hertz(e.to_string()))?;
    Ok((el, m1))
}

/// ln(minor/major) of the ellipse whose curvature ratio is `ratio` >= 1, by bisection (the
/// ratio falls monotonically as minor/major rises to 1).
fn log_axis_ratio(ratio: f64) -> Result<f64, ContactError> {
    if !(ratio.is_finite() && ratio >= 1.0) {
        return Err(ContactError::Hertz(format!(
            "curvature ratio {ratio} is not a finite number >= 1"
        )));
    }
    if ratio == 1.0 {
        return Ok(0.0);
    }
    // ln(b/a) in [lo, 0]; b/a = e^-15 ~ 3e-7 gives a curvature ratio ~ 1e12.
    let (mut lo, mut hi) = (-15.0_f64, 0.0_f64);
    if curvature_ratio(lo)? < ratio {
        return Err(ContactError::Hertz(format!(
            "curvature ratio {ratio:e} too large for a Hertz ellipse"
        )));
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if curvature_ratio(mid)? > ratio {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Eccentricity squared e^2 = 1 - (minor/major)^2 of the ellipse whose curvature ratio
/// A_l/A_s is `ratio` >= 1.
pub fn eccentricity_squared(ratio: f64) -> Result<f64, ContactError> {
    Ok(-(2.0 * log_axis_ratio(ratio)?).exp_m1())
}

impl HertzPatch {
    /// Solves the Hertz problem for a geometry, the two materials and the normal force N (N).
    pub fn solve(
        geometry: &ContactGeometry,
        wheel: Elastic,
        rail: Elastic,
        normal_force: f64,
    ) -> Result<Self, ContactError> {
        let (half_a, half_b) = geometry.half_curvatures();
        if !(half_a > 0.0 && half_b > 0.0 && half_a.is_finite() && half_b.is_finite()) {
            return Err(ContactError::Hertz(format!(
                "the surfaces do not make a point contact: half-curvatures A = {half_a} 1/m \
                 (rolling), B = {half_b} 1/m (lateral) must both be positive and finite"
            )));
        }
        if !(normal_force > 0.0 && normal_force.is_finite()) {
            return Err(ContactError::Hertz(format!(
                "normal force {normal_force} N is not positive"
            )));
        }
        let e_star = contact_modulus(wheel, rail);
        let (small, large) = (half_a.min(half_b), half_a.max(half_b));
        let t = log_axis_ratio(large / small)?;
        let (el, m1) = elliptic_at(t)?;
        // (K - E)/e^2 = K S/m
        let major =
            (3.0 * normal_force * el.first * el.s_over_m / (2.0 * PI * e_star * small)).cbrt();
        let minor = major * t.exp();
        let approach = 3.0 * normal_force * el.first / (2.0 * PI * major * e_star);
        // The major axis lies along the direction of the smaller half-curvature.
        let (a, b) = if half_a <= half_b {
            (major, minor)
        } else {
            (minor, major)
        };
        Ok(Self {
            a,
            b,
            approach,
            stiffness: 1.5 * normal_force / approach,
            normal_force,
            contact_modulus: e_star,
            peak_pressure: 1.5 * normal_force / (PI * a * b),
            eccentricity_squared: 1.0 - m1,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // The root find inverts the shape relation over the whole range of curvature ratios,
    // from nearly circular to needle-like ellipses (back-substitution to 1e-9).
    #[test]
    fn eccentricity_inverts_the_curvature_ratio() {
        for ratio in [1.0 + 1e-12, 1.001, 1.53, 3.0, 100.0, 1e4, 1e8] {
            let back = curvature_ratio(log_axis_ratio(ratio).unwrap()).unwrap();
            assert!((back / ratio - 1.0).abs() < 1e-9, "{ratio}: {back}");
        }
        assert!(eccentricity_squared(0.5).is_err());
        assert!(eccentricity_squared(f64::INFINITY).is_err());
    }
}
