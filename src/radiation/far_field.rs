//! The far field of the baffled wheel face per mode, in closed form (Eq 14 at a distance).
//!
//! Far from the face (R ≫ the wheel radius a, and R ≫ k a²/2 for the phase), the Rayleigh
//! integral of a face mode with axial acceleration `W(r) cos(n φ) q̈` reduces, with
//! `∫₀^{2π} cos(nφ) e^{i u r cos(φ − φ_r)} dφ = 2π iⁿ Jₙ(u r) cos(n φ_r)`, to
//!
//! ```text
//! p(R ê) = ρ₀ iⁿ cos(n φ_r) F(k sin θ) q̈ e^{−ikR}/R,     F(u) = ∫ W(r) Jₙ(u r) r dr
//! ```
//!
//! (time dependence e^{+iωt}, the convention of the FFT spectra the pass-by uses). θ is the
//! angle of the direction ê from the wheel axis (+y, towards the receiver) and φ_r its
//! azimuth measured like the modes' φ, from the contact point (straight down) towards +x: a
//! mode with n nodal diameters has the directivity `Jₙ(k r sin θ)`, zero on the axis for
//! n ≥ 1 (the null a receiver abreast of the wheel sits in) and largest towards the rim's
//! plane. A sin(nθ) partner (its φ' = −φ in the direction of rotation) has −sin(n φ_r) in
//! place of cos(n φ_r). Behind the baffle (ê_y ≤ 0) the model radiates nothing.
//!
//! F depends on the direction and frequency only through u = k sin θ, so each mode is one
//! table over u (steps of a tenth of 1/a, interpolated by cubic Catmull–Rom splines), built
//! with Gauss–Legendre quadrature over sub-intervals of at most one radian of phase at the
//! top of the band, and Jₙ of every order at once by Miller's downward recurrence.
//!
//! This is the baffled model (one face, in a rigid baffle), selectable beside the unbaffled
//! boundary-element model; the closed form is checked against the discretised Rayleigh
//! integral ([`super::Radiator::transfer`]) far from the face, and the radiation ratio of a
//! rigid piston against 1 − J₁(2ka)/(ka) (tests).

use std::f64::consts::PI;

use num_complex::Complex64;
use rayon::prelude::*;

use super::{Air, ModeFace, RadiationError};
use crate::wheel::PairMember;

/// The cubic (Catmull–Rom) interpolation of `values` between `values[j]` and
/// `values[j + 1]` at fraction `t` (the end points reuse their neighbour): error O(Δu⁴),
/// where linear interpolation's (Δu a)²/8 is amplified where a face's contributions cancel.
fn catmull_rom(values: &[f64], j: usize, t: f64) -> f64 {
    let p0 = values[j.saturating_sub(1)];
    let (p1, p2) = (values[j], values[j + 1]);
    let p3 = values.get(j + 2).copied().unwrap_or(p2);
    let t2 = t * t;
    let t3 = t2 * t;
    0.5 * (2.0 * p1
        + (p2 - p0) * t
        + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2
        + (3.0 * (p1 - p2) + p3 - p0) * t3)
}

/// Table step in u = k sin θ, as a fraction of 1 / (outer radius).
const TABLE_STEP_FRACTION: f64 = 0.1;

/// Gauss–Legendre nodes and weights on [−1, 1], 4 points (exact to degree 7).
const GAUSS4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

/// Bessel functions of the first kind J₀(x) … J_{N}(x), x ≥ 0, written into `out`
/// (`out.len()` = N + 1), by Miller's downward recurrence `J_{k−1} = (2k/x) J_k − J_{k+1}`
/// normalised with `J₀ + 2 Σ J_{2k} = 1` (Abramowitz & Stegun 9.1.27 and 9.1.46; Numerical
/// Recipes Sec 6.5). Relative accuracy ≈ 1e-12 where the values are not tiny.
pub fn bessel_j_orders(x: f64, out: &mut [f64]) {
    let orders = out.len();
    if orders == 0 {
        return;
    }
    out.fill(0.0);
    if x.abs() < 1e-300 {
        out[0] = 1.0;
        return;
    }
    let top = orders.max(x.ceil() as usize) + 20 + (10.0 * (x.max(1.0)).sqrt()) as usize;
    let start = top + top % 2; // even, so the normalisation sum ends on J₀
    let (mut next, mut current) = (0.0f64, 1e-30f64); // J_{k+1}, J_k at k = start
    let mut sum = 0.0;
    for k in (1..=start).rev() {
        if k < orders {
            out[k] = current;
        }
        if k % 2 == 0 {
            sum += 2.0 * current;
        }
        let previous = 2.0 * k as f64 / x * current - next;
        next = current;
        current = previous;
        if current.abs() > 1e250 {
            // Rescale everything kept so far to avoid overflow.
            let s = 1e-250;
            next *= s;
            current *= s;
            sum *= s;
            out.iter_mut().for_each(|v| *v *= s);
        }
    }
    out[0] = current;
    sum += current;
    out.iter_mut().for_each(|v| *v /= sum);
}

/// One mode's table F(u_j) = ∫ W(r) Jₙ(u_j r) r dr, m³/√kg... (the profile's unit times m²).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct ModeTable {
    nodal_diameters: u32,
    member: PairMember,
    values: Vec<f64>,
}

/// Far-field coefficients of the baffled face's modes (module doc): per unit modal
/// acceleration, the pressure far away is `coefficient · e^{−ikR}/R`.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct BaffledFarField {
    air: Air,
    step: f64,
    modes: Vec<ModeTable>,
}

impl BaffledFarField {
    /// Tables for `faces` (their pair `members`; shorter: the rest are cos members) on the
    /// annular face `inner_radius ..= outer_radius` (m) for frequencies up to
    /// `highest_frequency` (Hz).
    pub fn new(
        faces: &[ModeFace],
        members: &[PairMember],
        inner_radius: f64,
        outer_radius: f64,
        air: &Air,
        highest_frequency: f64,
    ) -> Result<Self, RadiationError> {
        if !(inner_radius >= 0.0 && outer_radius > inner_radius && outer_radius.is_finite()) {
            return Err(RadiationError::input(
                "face radii",
                "0 <= inner < outer, m",
                format!("{inner_radius} .. {outer_radius}"),
            ));
        }
        if !(highest_frequency.is_finite() && highest_frequency > 0.0) {
            return Err(RadiationError::input(
                "highest frequency",
                "positive and finite, Hz",
                highest_frequency,
            ));
        }
        let u_max = 2.0 * PI * highest_frequency / air.speed_of_sound;
        let step = TABLE_STEP_FRACTION / outer_radius;
        let entries = (u_max / step).ceil() as usize + 3;
        // Quadrature nodes over the face: sub-intervals of at most one radian of phase at
        // u_max, and no sub-interval across a profile point (the profile's kinks).
        let mut breaks = vec![inner_radius, outer_radius];
        for face in faces {
            breaks.extend(
                face.radii
                    .iter()
                    .copied()
                    .filter(|&r| r > inner_radius && r < outer_radius),
            );
        }
        breaks.sort_by(f64::total_cmp);
        breaks.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        let mut nodes = Vec::new();
        for w in breaks.windows(2) {
            let count = ((w[1] - w[0]) * u_max).ceil().max(1.0) as usize;
            let h = (w[1] - w[0]) / count as f64;
            for s in 0..count {
                let mid = w[0] + (s as f64 + 0.5) * h;
                for (xi, wt) in GAUSS4 {
                    let r = mid + 0.5 * h * xi;
                    nodes.push((r, 0.5 * h * wt * r));
                }
            }
        }
        // The profile of every mode at the nodes, times the weight r dr.
        let mut weighted = Vec::with_capacity(faces.len());
        for (m, face) in faces.iter().enumerate() {
            let mut column = Vec::with_capacity(nodes.len());
            for &(r, w) in &nodes {
                let value = face.profile_at(r).ok_or_else(|| RadiationError::Profile {
                    mode: m,
                    problem: format!(
                        "the profile covers r = {:?} .. {:?} m but the face reaches r = {r} m",
                        face.radii.first(),
                        face.radii.last()
                    ),
                })?;
                column.push(value * w);
            }
            weighted.push(column);
        }
        let max_n = faces.iter().map(|f| f.nodal_diameters).max().unwrap_or(0) as usize;
        // Rows of the table, one per u: every mode's F(u) from one set of Jₙ(u r).
        let rows: Vec<Vec<f64>> = (0..entries)
            .into_par_iter()
            .map(|j| {
                let u = j as f64 * step;
                let mut orders = vec![0.0; max_n + 1];
                let mut row = vec![0.0; faces.len()];
                for (q, &(r, _)) in nodes.iter().enumerate() {
                    bessel_j_orders(u * r, &mut orders);
                    for (m, face) in faces.iter().enumerate() {
                        row[m] += weighted[m][q] * orders[face.nodal_diameters as usize];
                    }
                }
                row
            })
            .collect();
        let modes = faces
            .iter()
            .enumerate()
            .map(|(m, face)| ModeTable {
                nodal_diameters: face.nodal_diameters,
                member: members.get(m).copied().unwrap_or_default(),
                values: rows.iter().map(|row| row[m]).collect(),
            })
            .collect();
        Ok(Self {
            air: *air,
            step,
            modes,
        })
    }
}

impl super::ModalFarField for BaffledFarField {
    fn modes(&self) -> usize {
        self.modes.len()
    }

    /// ρ₀ times the largest |F(u)| of the mode's table.
    fn bound(&self, mode: usize) -> f64 {
        self.modes.get(mode).map_or(0.0, |t| {
            self.air.density * t.values.iter().fold(0.0, |a: f64, v| a.max(v.abs()))
        })
    }

    /// Zero behind the baffle and beyond the table's top frequency.
    fn coefficient(&self, mode: usize, frequency: f64, direction: [f64; 3]) -> Complex64 {
        match self.direction_of(direction) {
            Some((sin_theta, phi)) => self.coefficient_at(mode, frequency, sin_theta, phi),
            None => Complex64::new(0.0, 0.0),
        }
    }

    /// The direction's sin θ and φ_r once for all pairs.
    fn norms_squared(&self, direction: [f64; 3], pairs: &[(usize, f64)], out: &mut Vec<f64>) {
        out.clear();
        match self.direction_of(direction) {
            Some((sin_theta, phi)) => out.extend(
                pairs
                    .iter()
                    .map(|&(m, f)| self.coefficient_at(m, f, sin_theta, phi).norm_sqr()),
            ),
            None => out.extend(pairs.iter().map(|_| 0.0)),
        }
    }
}

impl BaffledFarField {
    /// sin θ and the azimuth φ_r of a unit direction (module doc); `None` behind the baffle.
    pub(crate) fn direction_of(&self, direction: [f64; 3]) -> Option<(f64, f64)> {
        let [ex, ey, ez] = direction;
        (ey > 0.0).then(|| (ex.hypot(ez), ex.atan2(-ez)))
    }

    /// [`super::ModalFarField::coefficient`] at a direction given by its sin θ and φ_r.
    pub(crate) fn coefficient_at(
        &self,
        mode: usize,
        frequency: f64,
        sin_theta: f64,
        phi: f64,
    ) -> Complex64 {
        let Some(table) = self.modes.get(mode) else {
            return Complex64::new(0.0, 0.0);
        };
        let k = 2.0 * PI * frequency / self.air.speed_of_sound;
        let position = k * sin_theta / self.step;
        let j = position.floor() as usize;
        if j + 2 >= table.values.len() {
            return Complex64::new(0.0, 0.0);
        }
        let f = catmull_rom(&table.values, j, position - j as f64);
        let n = table.nodal_diameters;
        let angular = match table.member {
            PairMember::Cos => (n as f64 * phi).cos(),
            PairMember::Sin => -(n as f64 * phi).sin(),
        };
        // iⁿ
        let i_n = match n % 4 {
            0 => Complex64::new(1.0, 0.0),
            1 => Complex64::new(0.0, 1.0),
            2 => Complex64::new(-1.0, 0.0),
            _ => Complex64::new(0.0, -1.0),
        };
        i_n * (self.air.density * angular * f)
    }
}

#[cfg(test)]
mod tests {
    use super::super::ModalFarField;
    use super::*;

    /// Abramowitz & Stegun Table 9.1 (J₀, J₁ at x = 1, 5, 10) and Table 9.2 (J₅(10)), to the
    /// digits tabulated.
    #[test]
    fn miller_recurrence_matches_tabulated_values() {
        let mut j = [0.0; 11];
        bessel_j_orders(1.0, &mut j);
        assert!((j[0] - 0.765_197_686_6).abs() < 1e-9);
        assert!((j[1] - 0.440_050_585_7).abs() < 1e-9);
        bessel_j_orders(5.0, &mut j);
        assert!((j[0] + 0.177_596_771_3).abs() < 1e-9);
        assert!((j[1] + 0.327_579_137_6).abs() < 1e-9);
        bessel_j_orders(10.0, &mut j);
        assert!((j[0] + 0.245_935_764_5).abs() < 1e-9);
        assert!((j[1] - 0.043_472_746_2).abs() < 1e-9);
        assert!((j[5] + 0.234_061_528_2).abs() < 1e-9);
        // Large argument, high order against the asymptotic form is not needed: the sum
        // rule holds to rounding.
        let mut big = [0.0; 41];
        bessel_j_orders(150.0, &mut big);
        // J₀(150) = −0.0145... (A&S 9.2.5 asymptotic, two terms)
        let x: f64 = 150.0;
        let asym =
            (2.0 / (PI * x)).sqrt() * ((x - PI / 4.0).cos() + (x - PI / 4.0).sin() / (8.0 * x));
        assert!((big[0] - asym).abs() < 1e-5, "{} vs {asym}", big[0]);
    }

    /// A rigid baffled piston (n = 0, W = 1): the power from the far field integrated over
    /// the half space, over ρc S ⟨v²⟩, is the piston's radiation ratio 1 − J₁(2ka)/(ka)
    /// (Kinsler et al., Fundamentals of Acoustics, 4th ed., Eq 7.5.9; Morse & Ingard 7.4).
    #[test]
    fn piston_radiation_ratio_from_the_far_field() {
        let a = 0.46;
        let face = ModeFace {
            nodal_diameters: 0,
            radii: vec![0.0, a],
            axial: vec![1.0, 1.0],
        };
        let air = Air::default();
        let field = BaffledFarField::new(&[face], &[], 0.0, a, &air, 4000.0).unwrap();
        let rho_c = air.density * air.speed_of_sound;
        for f in [100.0, 400.0, 1500.0, 3500.0] {
            let omega = 2.0 * PI * f;
            let k = omega / air.speed_of_sound;
            // Unit acceleration amplitude: velocity amplitude 1/ω.
            let v = 1.0 / omega;
            let steps = 4000;
            let mut power = 0.0;
            for s in 0..steps {
                let theta = (s as f64 + 0.5) / steps as f64 * PI / 2.0;
                let dir = [0.0, theta.cos(), -theta.sin()];
                let c = field.coefficient(0, f, dir);
                // Intensity |p|²/(2ρc) at unit distance, times the ring's solid angle.
                power += c.norm_sqr() / (2.0 * rho_c)
                    * 2.0
                    * PI
                    * theta.sin()
                    * (PI / 2.0 / steps as f64);
            }
            let sigma = power / (rho_c * PI * a * a * 0.5 * v * v);
            let mut j = [0.0; 2];
            bessel_j_orders(2.0 * k * a, &mut j);
            let exact = 1.0 - j[1] / (k * a);
            assert!(
                (sigma / exact - 1.0).abs() < 5e-3,
                "f = {f}: sigma {sigma} vs {exact}"
            );
        }
    }
}
