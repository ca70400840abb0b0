//! A piezo stack as a distributed axial rod (wave model of the rail stack, paper Eqs 19-22).
//!
//! [`crate::actuator::stack`] treats the stack as a massless spring K_A. Table 7's stack
//! (244 mm long) has its first axial resonance within the dither band, so this module models
//! it as a uniform rod 0 <= x <= L with complex modulus E* = E (1 + i eta), time convention
//! e^{+i omega t} (so eta > 0 is passive: stress leads strain). The base (x = 0) sits on a
//! mount of stiffness k_m (`None` = rigid, u(0) = 0); the head (x = L) moves with the rail,
//! u(L) = y. Positive y and positive voltage both lengthen the stack, as in `stack.rs`.
//!
//! ```text
//! N(x) = E* A (u' - S_p),  S_p = n_p d33 V / L          (uniform free strain)
//! u(x) = a cos kx + b sin(kx)/k,  k^2 = omega^2 rho / E*
//! base:  N(0) = k_m u(0)   (rigid: u(0) = 0)
//! force of the stack on the rail, +x:  F = -N(L) = -K_h(omega) y + G(omega) K_A n_p d33 V
//! ```
//!
//! with K_A = E A / L (real E). The basis sin(kx)/k (not sin kx) keeps omega = 0 regular, and
//! the 2x2 system for (a, b) is solved directly (Cramer) rather than through closed forms, so
//! that the mount, the loss and the free-head case share one code path; the closed forms
//! (K_h = K_A kL cot kL, ...) are in the tests. With a rigid base G = E*/E = 1 + i eta: the
//! blocked force of a lossy rod carries the loss of E*, and is 1 only for eta = 0.
//!
//! Electrical/thermal helpers and datasheet consistency checks are plain functions below.

use std::f64::consts::PI;

use num_complex::Complex64;

/// |det| below this fraction of the product of the row norms is treated as singular.
const SINGULAR_FRACTION: f64 = 1e-13;
/// Number of segments over which |N(x)| is sampled in [`StackRod::max_axial_stress`].
const STRESS_SEGMENTS: usize = 512;

/// A piezo multilayer stack as a uniform distributed rod with a (possibly) compliant mount.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StackRod {
    /// Active length L, m.
    pub length: f64,
    /// Cross-section A, m^2.
    pub area: f64,
    /// Effective Young's modulus E (real part), Pa.
    pub modulus: f64,
    /// Density rho, kg/m^3.
    pub density: f64,
    /// Structural loss factor eta (E* = E (1 + i eta)), dimensionless.
    pub loss_factor: f64,
    /// Base mount stiffness k_m, N/m; `None` (or +infinity) = rigid base.
    pub mount_stiffness: Option<f64>,
}

/// Boundary condition imposed at the head.
#[derive(Clone, Copy)]
enum Head {
    /// u(L) = y.
    Displacement(Complex64),
    /// N(L) = 0.
    Free,
}

/// Solved field: u(x) = a cos kx + (b/L) sin(kx)/k.
struct Field {
    a: Complex64,
    b: Complex64,
    k2: Complex64,
    strain_free: Complex64,
}

/// sin(z)/z, regular at 0 (series below |z| = 1e-4, where its error is ~|z|^6/5040).
fn sinc(z: Complex64) -> Complex64 {
    if z.norm() < 1e-4 {
        let z2 = z * z;
        Complex64::new(1.0, 0.0) - z2 / 6.0 + z2 * z2 / 120.0
    } else {
        z.sin() / z
    }
}

impl StackRod {
    /// Rod whose modulus reproduces a datasheet stiffness: E = K_A L / A (the effective
    /// modulus, which includes glue layers, electrodes and preload hardware).
    pub fn from_datasheet_stiffness(
        length: f64,
        area: f64,
        stiffness: f64,
        density: f64,
        loss_factor: f64,
        mount_stiffness: Option<f64>,
    ) -> Self {
        Self {
            length,
            area,
            modulus: stiffness * length / area,
            density,
            loss_factor,
            mount_stiffness,
        }
    }

    /// The finite mount stiffness, or `None` for a rigid base (also for k_m = +infinity).
    fn mount(&self) -> Option<f64> {
        self.mount_stiffness.filter(|k| k.is_finite())
    }

    /// K_A = E A / L, the static stiffness of the rod alone (real modulus), N/m.
    pub fn rod_stiffness(&self) -> f64 {
        self.modulus * self.area / self.length
    }

    /// Static head stiffness: rod and mount in series, K_A k_m / (K_A + k_m), N/m.
    pub fn static_stiffness(&self) -> f64 {
        let ka = self.rod_stiffness();
        match self.mount() {
            None => ka,
            // Written as 1/(1/K_A + 1/k_m) so that k_m = 0 gives 0, not 0/0.
            Some(km) => 1.0 / (1.0 / ka + 1.0 / km),
        }
    }

    /// Rod mass m = rho A L, kg.
    pub fn mass(&self) -> f64 {
        self.density * self.area * self.length
    }

    /// Effective head mass m_eff of the low-frequency expansion Re K_h ~ K - omega^2 m_eff, kg.
    ///
    /// m_eff = rho A \int phi^2 dx over the static deflection shape phi (head = 1):
    /// phi = alpha + (1 - alpha) x / L with alpha = u(0)/y = K_A / (K_A + k_m), so
    /// m_eff = m (1 + alpha + alpha^2) / 3: m/3 on a rigid base, m on a very soft mount.
    pub fn effective_mass(&self) -> f64 {
        let alpha = match self.mount() {
            None => 0.0,
            Some(km) => 1.0 / (1.0 + km / self.rod_stiffness()),
        };
        self.mass() * (1.0 + alpha + alpha * alpha) / 3.0
    }

    /// Bar wave speed c = sqrt(E / rho), m/s.
    pub fn wave_speed(&self) -> f64 {
        (self.modulus / self.density).sqrt()
    }

    /// First fixed-free (rigid base, head free) resonance c / (4 L), Hz; ignores the mount.
    pub fn quarter_wave_frequency(&self) -> f64 {
        self.wave_speed() / (4.0 * self.length)
    }

    /// E* A, N.
    fn complex_axial_rigidity(&self) -> Complex64 {
        Complex64::new(self.modulus, self.modulus * self.loss_factor) * self.area
    }

    /// Solves the 2x2 system for head condition `head` and free stroke n_p d33 V = `stroke`.
    ///
    /// Unknowns (a, b) with b scaled by L so the head rows are dimensionless. At an exact
    /// singularity (a lossless resonance of the opposite boundary condition) the determinant
    /// is floored at 1e-13 times the product of the row norms, so results stay finite (of the
    /// order of 1e13 K_A) rather than inf/NaN; with eta > 0 the floor is never reached.
    fn solve(&self, frequency_hz: f64, head: Head, stroke: Complex64) -> Field {
        let l = self.length;
        let omega = 2.0 * PI * frequency_hz;
        let ea = self.complex_axial_rigidity();
        let k2 = Complex64::new(omega * omega * self.density, 0.0) / (ea / self.area);
        let kl = k2.sqrt() * l; // cos and sinc are even in k: the branch does not matter
        let (cos_kl, sinc_kl) = (kl.cos(), sinc(kl));
        let strain_free = stroke / l;
        let zero = Complex64::new(0.0, 0.0);
        let one = Complex64::new(1.0, 0.0);
        // Base row: rigid u(0) = 0, or N(0) = k_m u(0): -k_m a + (E*A/L) b = E*A S_p.
        let (r1, rhs1) = match self.mount() {
            None => ([one, zero], zero),
            Some(km) => ([Complex64::new(-km, 0.0), ea / l], ea * strain_free),
        };
        // Head row: u(L) = a cos kL + b sinc kL = y, or N(L) = 0: -a (kL)^2 sinc kL + b cos kL
        // = S_p L.
        let (r2, rhs2) = match head {
            Head::Displacement(y) => ([cos_kl, sinc_kl], y),
            Head::Free => ([-(kl * kl) * sinc_kl, cos_kl], stroke),
        };
        let mut det = r1[0] * r2[1] - r1[1] * r2[0];
        let norm = |r: &[Complex64; 2]| (r[0].norm_sqr() + r[1].norm_sqr()).sqrt();
        let floor = SINGULAR_FRACTION * norm(&r1) * norm(&r2);
        if det.norm() < floor {
            let phase = if det.norm() > 0.0 {
                det / det.norm()
            } else {
                one
            };
            det = phase * floor;
        }
        Field {
            a: (rhs1 * r2[1] - r1[1] * rhs2) / det,
            b: (r1[0] * rhs2 - rhs1 * r2[0]) / det,
            k2,
            strain_free,
        }
    }

    /// Axial force N(x) of a solved field, N.
    fn axial_force(&self, f: &Field, x: f64) -> Complex64 {
        let kx = f.k2.sqrt() * x;
        let strain = -f.a * f.k2 * x * sinc(kx) + f.b * kx.cos() / self.length;
        self.complex_axial_rigidity() * (strain - f.strain_free)
    }

    /// Head dynamic stiffness K_h(omega) = N(L) / y at zero voltage, N/m (complex).
    ///
    /// Passive for eta >= 0: Im K_h >= 0 (e^{+i omega t}). At frequency 0 it is the static
    /// stiffness times (1 + i eta) (the mount is lossless).
    pub fn head_dynamic_stiffness(&self, frequency_hz: f64) -> Complex64 {
        let one = Complex64::new(1.0, 0.0);
        let f = self.solve(
            frequency_hz,
            Head::Displacement(one),
            Complex64::new(0.0, 0.0),
        );
        self.axial_force(&f, self.length)
    }

    /// Drive factor G(omega): blocked force (y = 0) on the rail over K_A n_p d33 V.
    ///
    /// Rigid base: G = 1 + i eta at all frequencies; with a mount G(0) = k_m / (K_A + k_m).
    pub fn drive_factor(&self, frequency_hz: f64) -> Complex64 {
        let unit = Complex64::new(1.0, 0.0); // n_p d33 V = 1 m
        let f = self.solve(
            frequency_hz,
            Head::Displacement(Complex64::new(0.0, 0.0)),
            unit,
        );
        -self.axial_force(&f, self.length) / self.rod_stiffness()
    }

    /// Head displacement per volt with no force on the head, H = G K_A n_p d33 / K_h, m/V.
    ///
    /// Solved directly with N(L) = 0 (so it stays finite where K_h = 0 for eta > 0).
    /// `stroke_per_volt` is n_p d33, m/V.
    pub fn free_head_displacement_per_volt(
        &self,
        frequency_hz: f64,
        stroke_per_volt: f64,
    ) -> Complex64 {
        let f = self.solve(
            frequency_hz,
            Head::Free,
            Complex64::new(stroke_per_volt, 0.0),
        );
        self.head_displacement(&f)
    }

    /// u(L) of a solved field, m.
    fn head_displacement(&self, f: &Field) -> Complex64 {
        let kl = f.k2.sqrt() * self.length;
        f.a * kl.cos() + f.b * sinc(kl)
    }

    /// Largest axial stress magnitude max_x |N(x)| / A, Pa, for a head displacement phasor y
    /// (m) and free stroke phasor n_p d33 V (m).
    ///
    /// |N(x)| is sampled at 513 equally spaced points including both ends (no closed form is
    /// used: with complex k the maximum of |N| has none worth the trouble). Between samples the
    /// relative underestimate is at most about (|k| L / 512)^2 / 8, i.e. < 1e-4 for kL < 15.
    pub fn max_axial_stress(
        &self,
        frequency_hz: f64,
        head_displacement: Complex64,
        free_stroke: Complex64,
    ) -> f64 {
        let f = self.solve(
            frequency_hz,
            Head::Displacement(head_displacement),
            free_stroke,
        );
        (0..=STRESS_SEGMENTS)
            .map(|i| self.length * i as f64 / STRESS_SEGMENTS as f64)
            .map(|x| self.axial_force(&f, x).norm())
            .fold(0.0, f64::max)
            / self.area
    }
}

/// A typical natural-convection coefficient for a stack in still air, W/m^2/K.
///
/// Çengel's table of ranges (McGraw-Hill, "Convection Heat Transfer" notes) gives 2-25
/// W/m^2/K for free convection of gases; 10 is an assumption within it, on the low
/// (conservative: hotter) side of the 10-30 usually quoted for actuators.
pub const NATURAL_CONVECTION_COEFFICIENT: f64 = 10.0;

/// Dielectric loss power omega C V0^2 tan_delta / 2 of a sine of amplitude V0, W: the
/// reactive power ([`super::drive::reactive_power`]) times tan delta. A DC bias adds none (no
/// current).
pub fn dielectric_loss_power(frequency_hz: f64, capacitance: f64, v0: f64, tan_delta: f64) -> f64 {
    super::drive::reactive_power(capacitance, v0, frequency_hz) * tan_delta
}

/// Lateral (cylindrical) surface pi D L of a stack, m^2.
///
/// The end faces are left out on purpose: one sits on the mount, the other on the rail, so
/// they exchange heat by conduction, not convection; leaving them out is conservative.
pub fn lateral_surface(diameter: f64, length: f64) -> f64 {
    PI * diameter * length
}

/// Steady temperature rise dT = P / (h S), K, for loss power P (W), heat-transfer coefficient h
/// (W/m^2/K) and cooled surface S (m^2). Infinite if h S <= 0 and P > 0 (no cooling).
pub fn temperature_rise(power: f64, heat_transfer_coefficient: f64, surface: f64) -> f64 {
    let hs = heat_transfer_coefficient * surface;
    if hs > 0.0 {
        power / hs
    } else if power > 0.0 {
        f64::INFINITY
    } else {
        0.0
    }
}

/// Stack data for [`consistency_findings`] (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StackDatasheet {
    /// Free stroke per volt n_p d33 as used by the model, m/V.
    pub stroke_per_volt: f64,
    /// Maximum drive voltage V_max, V.
    pub max_voltage: f64,
    /// Active length L, m.
    pub length: f64,
    /// Cross-section A, m^2.
    pub area: f64,
    /// Stiffness K_A, N/m.
    pub stiffness: f64,
    /// Piezoelectric coefficient d33, m/V.
    pub d33: f64,
    /// Layer thickness, m, if known (check (c) is skipped otherwise).
    pub layer_thickness: Option<f64>,
    /// Datasheet maximum elongation, m, if given (check (d) is skipped otherwise).
    pub max_elongation: Option<f64>,
}

/// Material limits for [`consistency_findings`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialLimits {
    /// Largest free strain, dimensionless (default 0.15 %, typical PZT multilayer stacks
    /// reach 0.10-0.15 %).
    pub max_strain: f64,
    /// Largest blocked stress K_A stroke / A, Pa (default 30 MPa, a typical datasheet value).
    pub max_blocked_stress: f64,
}

impl Default for MaterialLimits {
    fn default() -> Self {
        Self {
            max_strain: 1.5e-3,
            max_blocked_stress: 30e6,
        }
    }
}

/// Which consistency check a [`Finding`] comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FindingKind {
    /// (a) free strain at V_max above the material limit.
    Strain,
    /// (b) blocked stress above the material limit.
    BlockedStress,
    /// (c) stroke per volt differs from (L / layer thickness) d33 by more than 10 %.
    StrokeVsLayers,
    /// (d) the datasheet maximum elongation exceeds the free stroke at V_max.
    UnreachableElongation,
}

/// One finding of [`consistency_findings`]: a kind and a message with the numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// The check that fired.
    pub kind: FindingKind,
    /// Plain-text explanation with values and units (the caller adds the location).
    pub message: String,
}

/// Checks a stack's data against each other and against material limits; empty if consistent.
pub fn consistency_findings(s: &StackDatasheet, limits: &MaterialLimits) -> Vec<Finding> {
    let mut out = Vec::new();
    let mut push = |kind, message| out.push(Finding { kind, message });
    let (v_max, stroke) = (s.max_voltage, s.stroke_per_volt * s.max_voltage);
    let (stroke_mm, l_mm) = (stroke * 1e3, s.length * 1e3);
    let strain_pct = 100.0 * stroke / s.length;
    let limit_pct = 100.0 * limits.max_strain;
    if strain_pct > limit_pct {
        push(
            FindingKind::Strain,
            format!(
                "free strain at V_max = {v_max} V is {strain_pct:.3} % ({stroke_mm:.4} mm over \
             L = {l_mm:.1} mm), above the {limit_pct:.3} % limit"
            ),
        );
    }
    let (force_kn, stress_mpa) = (
        1e-3 * s.stiffness * stroke,
        1e-6 * s.stiffness * stroke / s.area,
    );
    let limit_mpa = 1e-6 * limits.max_blocked_stress;
    if stress_mpa > limit_mpa {
        push(
            FindingKind::BlockedStress,
            format!(
            "blocked stress K_A stroke / A = {stress_mpa:.1} MPa (blocked force {force_kn:.2} kN \
             on {:.1} mm^2) is above the {limit_mpa:.1} MPa limit", s.area * 1e6),
        );
    }
    if let Some(t) = s.layer_thickness.filter(|t| *t > 0.0) {
        // L / t need not be an integer (end caps, inactive layers): it is not rounded.
        let (layers, per_volt) = (s.length / t, s.stroke_per_volt);
        let from_layers = layers * s.d33;
        if (per_volt - from_layers).abs() > 0.1 * from_layers.abs() {
            push(
                FindingKind::StrokeVsLayers,
                format!(
                "stroke per volt {per_volt:.4e} m/V differs by more than 10 % from (L / t) d33 = \
                 {layers:.0} x {:.3e} m/V = {from_layers:.4e} m/V (ratio {:.3})",
                s.d33, per_volt / from_layers),
            );
        }
    }
    // Relative slack 1e-9 so that equal values in different floating-point spellings pass.
    if let Some(e) = s.max_elongation.filter(|e| *e > stroke * (1.0 + 1e-9)) {
        push(
            FindingKind::UnreachableElongation,
            format!(
            "datasheet maximum elongation {:.4} mm exceeds the free stroke {stroke_mm:.4} mm at \
             V_max = {v_max} V: the stack cannot reach it", e * 1e3),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Table 7 stack: L = 0.244 m, D = 0.025 m, K_A = 54 N/um, rho = 7800 (E = K_A L / A).
    fn table7(loss_factor: f64, mount: Option<f64>) -> StackRod {
        let area = PI * 0.025_f64.powi(2) / 4.0;
        StackRod::from_datasheet_stiffness(0.244, area, 54e6, 7800.0, loss_factor, mount)
    }

    fn kl(rod: &StackRod, f: f64) -> f64 {
        2.0 * PI * f * rod.length / rod.wave_speed()
    }

    #[test]
    fn quarter_wave_zero_of_head_stiffness() {
        // Fixed-free rod: K_h = K_A kL cot kL vanishes at kL = pi/2, f = c / (4L). The shift
        // due to eta = 1e-4 is O(eta^2), far below the 1e-3 tolerance.
        let rod = table7(1e-4, None);
        let f1 = rod.quarter_wave_frequency();
        let (mut lo, mut hi) = (0.5 * f1, 1.5 * f1); // the pole kL = pi is at 2 f1
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if rod.head_dynamic_stiffness(mid).re > 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        assert_relative_eq!(0.5 * (lo + hi), f1, max_relative = 1e-3);
        // |K_h| minimum by golden section on the same bracket.
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut a, mut b) = (0.5 * f1, 1.5 * f1);
        for _ in 0..80 {
            let (c, d) = (b - g * (b - a), a + g * (b - a));
            if rod.head_dynamic_stiffness(c).norm() < rod.head_dynamic_stiffness(d).norm() {
                b = d
            } else {
                a = c
            }
        }
        assert_relative_eq!(0.5 * (a + b), f1, max_relative = 1e-3);
    }

    #[test]
    fn effective_mass_low_frequency() {
        // Rigid base: kL cot kL = 1 - (kL)^2/3 - (kL)^4/45, so (K_A - Re K_h)/omega^2 = m/3 up
        // to a relative (kL)^2/15 ~ 2e-5 at f1/100. With a mount: Rayleigh shape, see
        // `effective_mass`; the next term is again O((kL)^2).
        for mount in [None, Some(54e6), Some(10.0 * 54e6)] {
            let rod = table7(0.0, mount);
            let f = rod.quarter_wave_frequency() / 100.0;
            let w = 2.0 * PI * f;
            let m = (rod.static_stiffness() - rod.head_dynamic_stiffness(f).re) / (w * w);
            assert_relative_eq!(m, rod.effective_mass(), max_relative = 1e-3);
        }
        assert_relative_eq!(
            table7(0.0, None).effective_mass(),
            table7(0.0, None).mass() / 3.0
        );
    }

    #[test]
    fn rigid_lossless_matches_kl_cot_kl() {
        // Fixed-free rod closed form (e.g. Graff, Wave Motion in Elastic Solids, Sec 2.1).
        let rod = table7(0.0, None);
        let ka = rod.rod_stiffness();
        for f in [1.0, 300.0, 1500.0, 2500.0, 5000.0, 12000.0] {
            let x = kl(&rod, f);
            let k = rod.head_dynamic_stiffness(f);
            assert_relative_eq!(k.re, ka * x / x.tan(), max_relative = 1e-9);
            assert!(k.im.abs() < 1e-9 * k.re.abs());
        }
        let k0 = rod.head_dynamic_stiffness(0.0);
        assert_relative_eq!(k0.re, ka, max_relative = 1e-14);
        assert_eq!(k0.im, 0.0);
    }

    #[test]
    fn mount_matches_series_spring_closed_form() {
        // Spring k_m in series with the rod (transfer matrix of a bar):
        // K_h = EA k (k_m cos kL - EA k sin kL) / (EA k cos kL + k_m sin kL).
        let km = 30e6;
        let rod = table7(0.0, Some(km));
        let ea = rod.modulus * rod.area;
        for f in [50.0, 900.0, 2200.0, 7000.0] {
            let x = kl(&rod, f);
            let k = x / rod.length;
            let exact =
                ea * k * (km * x.cos() - ea * k * x.sin()) / (ea * k * x.cos() + km * x.sin());
            assert_relative_eq!(rod.head_dynamic_stiffness(f).re, exact, max_relative = 1e-9);
        }
    }

    #[test]
    fn drive_factor_rigid_and_mounted() {
        // Rigid base: a = 0 and the blocked force is E* A S_p, so G = E*/E exactly.
        for f in [0.0, 10.0, 1900.0, 3800.0, 15000.0] {
            assert_relative_eq!(
                table7(0.0, None).drive_factor(f).re,
                1.0,
                max_relative = 1e-12
            );
            let g = table7(0.02, None).drive_factor(f);
            assert_relative_eq!(g.re, 1.0, max_relative = 1e-12);
            assert_relative_eq!(g.im, 0.02, max_relative = 1e-9);
        }
        // Mount: static series stiffness and G(0) = k_m / (K_A + k_m) (springs in series).
        let km = 20e6;
        let rod = table7(0.0, Some(km));
        let ka = rod.rod_stiffness();
        assert_relative_eq!(
            rod.static_stiffness(),
            ka * km / (ka + km),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            rod.head_dynamic_stiffness(0.0).re,
            ka * km / (ka + km),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            rod.drive_factor(0.0).re,
            km / (ka + km),
            max_relative = 1e-12
        );
        // k_m -> infinity recovers the rigid base (error ~ K_A / k_m).
        let (stiff, rigid) = (table7(0.01, Some(1e6 * ka)), table7(0.01, None));
        for f in [0.0, 500.0, 3000.0] {
            let (a, b) = (
                stiff.head_dynamic_stiffness(f),
                rigid.head_dynamic_stiffness(f),
            );
            assert!((a - b).norm() < 1e-5 * b.norm());
            assert!((stiff.drive_factor(f) - rigid.drive_factor(f)).norm() < 1e-5);
        }
        assert_eq!(table7(0.0, Some(f64::INFINITY)).static_stiffness(), ka);
    }

    #[test]
    fn table7_free_stroke_and_blocked_force() {
        // Quasi-static limits (Eq 21): free stroke n_p d33 V, blocked force K_A n_p d33 V.
        let rod = table7(0.0, None);
        let free = rod.free_head_displacement_per_volt(1.0, 3e-5) * 100.0;
        assert_relative_eq!(free.norm(), 3e-3, max_relative = 1e-6);
        let blocked = rod.drive_factor(1.0) * rod.rod_stiffness() * 3e-3;
        assert_relative_eq!(blocked.norm(), 162e3, max_relative = 1e-6);
        // Direct free-head solve agrees with H = G K_A d / K_h, also with loss and mount.
        for r in [table7(0.02, None), table7(0.02, Some(40e6))] {
            for f in [0.0, 700.0, 2500.0] {
                let h = r.free_head_displacement_per_volt(f, 1e-6);
                let via =
                    r.drive_factor(f) * r.rod_stiffness() * 1e-6 / r.head_dynamic_stiffness(f);
                assert!((h - via).norm() < 1e-9 * h.norm());
            }
        }
        // Blocked stress 162 kN / A = 330 MPa.
        let s = rod.max_axial_stress(0.0, Complex64::new(0.0, 0.0), Complex64::new(3e-3, 0.0));
        assert_relative_eq!(s, 162e3 / rod.area, max_relative = 1e-12);
    }

    #[test]
    fn stress_of_free_head_rod() {
        // Rigid base, free head, lossless: N(x) = EA S_p (cos kx / cos kL - 1), largest at x = 0.
        let rod = table7(0.0, None);
        let f = rod.quarter_wave_frequency() / 2.0; // kL = pi/4
        let stroke = Complex64::new(1e-4, 0.0);
        let y = rod.free_head_displacement_per_volt(f, 1.0) * stroke;
        let s = rod.max_axial_stress(f, y, stroke);
        let exact = rod.modulus * 1e-4 / rod.length * (1.0 / (PI / 4.0).cos() - 1.0);
        assert_relative_eq!(s, exact, max_relative = 1e-9);
        // Static free expansion carries no stress.
        assert!(rod.max_axial_stress(0.0, stroke, stroke) < 1e-9 * rod.modulus * 1e-4 / rod.length);
    }

    #[test]
    fn singular_points_stay_finite() {
        // Lossless blocked-head resonance kL = pi (f = 2 f1): K_h has a pole; free stroke at the
        // quarter wave has one. Both must be finite, large and not NaN.
        let rod = table7(0.0, None);
        let f1 = rod.quarter_wave_frequency();
        let k = rod.head_dynamic_stiffness(2.0 * f1);
        assert!(k.re.is_finite() && k.im.is_finite() && k.norm() > 1e6 * rod.rod_stiffness());
        let h = rod.free_head_displacement_per_volt(f1, 1e-6);
        assert!(h.re.is_finite() && h.im.is_finite() && h.norm() > 1e3 * 1e-6);
        let free_free = StackRod {
            mount_stiffness: Some(0.0),
            ..rod
        };
        assert!(free_free
            .free_head_displacement_per_volt(0.0, 1e-6)
            .re
            .is_finite());
    }

    #[test]
    fn head_is_passive() {
        // e^{+i omega t}: power into the stack (omega/2) Im(K_h) |y|^2 >= 0, so the dynamic
        // compliance 1/K_h of a passive element has Im(1/K_h) <= 0; strict for eta > 0.
        for rod in [table7(0.02, None), table7(0.02, Some(30e6))] {
            for i in 0..=2000 {
                let f = 10.0 * 2000f64.powf(i as f64 / 2000.0); // 10 Hz .. 20 kHz
                assert!((1.0 / rod.head_dynamic_stiffness(f)).im < 0.0, "f = {f}");
            }
        }
    }

    #[test]
    fn electrical_and_thermal_arithmetic() {
        // C = 10 uF, V0 = 50 V, 1 kHz, tan delta = 0.02, D = 25 mm, L = 244 mm, h = 10:
        // I = 2 pi 1e3 1e-5 50 = pi A; Q = pi 50 / 2 = 25 pi VA; P = 0.02 Q = pi / 2 W;
        // S = pi 0.025 0.244 m^2, so dT = (pi / 2) / (10 pi 0.0061) = 1 / 0.122 = 8.197 K.
        let (f, c, v0) = (1000.0, 10e-6, 50.0);
        let sine = crate::actuator::Drive::Sine(crate::actuator::DriveSignal {
            bias: 0.0,
            amplitude: v0,
            frequency: f,
        });
        assert_relative_eq!(sine.peak_current(c), PI, max_relative = 1e-12);
        assert_relative_eq!(
            crate::actuator::drive::reactive_power(c, v0, f),
            25.0 * PI,
            max_relative = 1e-12
        );
        let p = dielectric_loss_power(f, c, v0, 0.02);
        assert_relative_eq!(p, 0.5 * PI, max_relative = 1e-12);
        let s = lateral_surface(0.025, 0.244);
        assert_relative_eq!(s, PI * 0.0061, max_relative = 1e-12);
        let dt = temperature_rise(p, NATURAL_CONVECTION_COEFFICIENT, s);
        assert_relative_eq!(dt, 1.0 / 0.122, max_relative = 1e-12);
        assert_eq!(temperature_rise(1.0, 0.0, s), f64::INFINITY);
    }

    fn datasheet(stroke_per_volt: f64) -> StackDatasheet {
        StackDatasheet {
            stroke_per_volt,
            max_voltage: 100.0,
            length: 0.244,
            area: PI * 0.025_f64.powi(2) / 4.0,
            stiffness: 54e6,
            d33: 500e-12,
            layer_thickness: Some(1e-4),
            max_elongation: Some(3e-3),
        }
    }

    #[test]
    fn consistency_checks_table7() {
        let lim = MaterialLimits::default();
        // Literal Table 7: 3 mm at 100 V -> strain 1.23 %, blocked stress 330 MPa, and 24.6x
        // the layer estimate; the 3 mm elongation is then reachable.
        let kinds: Vec<_> = consistency_findings(&datasheet(3e-5), &lim)
            .iter()
            .map(|f| f.kind)
            .collect();
        use FindingKind::*;
        assert_eq!(kinds, vec![Strain, BlockedStress, StrokeVsLayers]);
        // Layer estimate (244 mm / 0.1 mm) 500 pm/V: 0.122 mm, 0.05 %, 13.4 MPa: only (d).
        let found = consistency_findings(&datasheet(0.244 / 1e-4 * 500e-12), &lim);
        assert_eq!(found.len(), 1);
        assert_eq!(found[0].kind, UnreachableElongation);
        assert!(
            found[0].message.contains("0.1220 mm"),
            "{}",
            found[0].message
        );
    }
}
