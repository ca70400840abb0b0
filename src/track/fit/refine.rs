//! Pole relocation: all natural frequencies, damping ratios and residues of the kept terms
//! refined together by Levenberg-Marquardt (Levenberg 1944, Marquardt 1963) on the complex
//! logarithm of the fit ratio, `ln(H_fit / H) = ln|H_fit / H| + i arg(H_fit / H)`: its real
//! part is the magnitude error (dB / 8.686), its imaginary part the phase error (rad), so the
//! least-squares problem is the one the accuracy criterion (dB) asks about, with the phase
//! kept as well. The weights are updated between passes after Lawson (1961): points with a
//! large error gain weight, which drives the least-squares fit towards the minimax one.
//!
//! The parameters are `ln r_k`, `ln ω_k`, `ln ζ_k`: r_k = e^{ln r_k} > 0 whatever the step,
//! and the frequencies and damping ratios are clamped to a box (`ζ_k >= ζ_min > 0`,
//! `ω_k` within the candidate range), so every iterate is passive and stable by construction.
//!
//! A term resonating inside the data's band may not dissipate more than the data does
//! there. Every term adds `−Im H_k(ω) = r_k 2ζ_kω_kω / |D_k|² >= 0` to the fit's `−Im H`, so
//! a term whose peak `r_k / (2ζ_kω_k²)` exceeds [`DISSIPATION_FACTOR`] times the data's
//! largest `−Im H` over its half-power band makes the fit's `−Im H` exceed the data's there
//! by as much: a resonance the data does not have. The log-error objective barely sees it
//! where the data is nearly real (a lightly damped term near its resonance changes the phase
//! by a few degrees at most), so without the cap a flat, nearly real receptance (a stiff
//! support) was fitted with lightly damped terms just below the band top: a flat compliance
//! up to the band top needs a pole well above it, and the terms within
//! `highest_pole_multiple` of the top rise towards their resonance (Foster: a lossless
//! receptance rises with frequency), which only narrow terms below the top can offset.

use nalgebra::{Complex, DMatrix, DVector};

use super::{ModalTerm, PassiveModel};
use crate::track::receptance::Receptance;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Largest weight a point may gain over its emphasis weight in the reweighting passes.
const MAX_WEIGHT_GAIN: f64 = 30.0;

/// Weight of the phase error (rad) against the magnitude error (neper).
const PHASE_WEIGHT: f64 = 1.0;

/// The box of the refined poles.
#[derive(Debug, Clone, Copy)]
pub(super) struct PoleBounds {
    /// Lowest and highest natural frequency, Hz.
    pub frequency_hz: [f64; 2],
    /// Lowest and highest damping ratio, dimensionless, lowest > 0.
    pub damping_ratio: [f64; 2],
    /// Largest peak mobility `r_k / (2 ζ_k ω_k)` of any one term, s/kg: terms near or above
    /// the band top are constrained by the receptance on one side only, and without this cap
    /// the relocation parks a lightly damped term with a large residue at the highest
    /// frequency allowed (a resonance hundreds of times the track's mobility, the source of
    /// spurious squeal eigenvalues there). First for terms in the band, second for terms
    /// above its top.
    pub peak_mobility: [f64; 2],
    /// The band top, Hz: terms above it take the second mobility cap.
    pub band_top_hz: f64,
    /// Whether terms inside the data's band are held under the dissipation cap
    /// ([`DISSIPATION_FACTOR`]).
    pub cap_dissipation: bool,
}

/// Largest peak `−Im H` of one term inside the data's band over the data's largest `−Im H`
/// within the term's half-power band (the same factor as the peak-mobility cap's).
const DISSIPATION_FACTOR: f64 = 2.0;

/// The feasible set in the log parameters: a box on `ln ω_k`, `ln ζ_k`, the half-space
/// `ln r_k − ln ζ_k − ln ω_k <= ln(2 Y_max)` (the peak-mobility cap) and, for terms inside the
/// data's band, `ln r_k − ln(2ζ_k) − 2 ln ω_k <= ln(c G(ω_k, ζ_k))` (the dissipation cap, c =
/// [`DISSIPATION_FACTOR`], G the data's largest `−Im H` over the half-power band).
#[derive(Debug, Clone)]
struct Feasible {
    lo: [f64; 2],
    hi: [f64; 2],
    ln_two_mobility: [f64; 2],
    ln_band_top: f64,
    /// `ln ω_j` of the data, increasing.
    ln_omega: Vec<f64>,
    /// `−Im H` of the data at each point, m/N; empty without the dissipation cap.
    dissipation: Vec<f64>,
}

impl Feasible {
    fn new(bounds: &PoleBounds, data: &Receptance) -> Self {
        Self {
            ln_omega: data.frequencies.iter().map(|f| (TWO_PI * f).ln()).collect(),
            dissipation: if bounds.cap_dissipation {
                data.values.iter().map(|h| -h.im).collect()
            } else {
                Vec::new()
            },
            lo: [
                (TWO_PI * bounds.frequency_hz[0]).ln(),
                bounds.damping_ratio[0].ln(),
            ],
            hi: [
                (TWO_PI * bounds.frequency_hz[1]).ln(),
                bounds.damping_ratio[1].ln(),
            ],
            ln_two_mobility: bounds.peak_mobility.map(|y| (2.0 * y).ln()),
            ln_band_top: (TWO_PI * bounds.band_top_hz).ln(),
        }
    }

    /// Projects `x` into the set: frequencies and damping ratios clamped to the box, then a
    /// term above the dissipation or the mobility cap gets more damping (both peaks fall as
    /// 1/ζ, and the half-power band widens), and a smaller residue if the damping is at its
    /// top.
    fn project(&self, x: &mut DVector<f64>) {
        for k in 0..x.len() / 3 {
            x[3 * k + 1] = x[3 * k + 1].clamp(self.lo[0], self.hi[0]);
            x[3 * k + 2] = x[3 * k + 2].clamp(self.lo[1], self.hi[1]);
            let excess = self.dissipation_excess(x, k);
            if excess > 0.0 {
                let raise = excess.min(self.hi[1] - x[3 * k + 2]);
                x[3 * k + 2] += raise;
                x[3 * k] -= excess - raise;
            }
            let excess = self.excess(x, k);
            if excess > 0.0 {
                let raise = excess.min(self.hi[1] - x[3 * k + 2]);
                x[3 * k + 2] += raise;
                x[3 * k] -= excess - raise;
            }
        }
    }

    /// `ln(r_k / (2 ζ_k ω_k)) − ln(cap)`: positive above the cap.
    fn excess(&self, x: &DVector<f64>, k: usize) -> f64 {
        let cap = if x[3 * k + 1] > self.ln_band_top {
            self.ln_two_mobility[1]
        } else {
            self.ln_two_mobility[0]
        };
        x[3 * k] - x[3 * k + 2] - x[3 * k + 1] - cap
    }

    /// `ln(r_k / (2 ζ_k ω_k²)) − ln(c G)` for a term inside the data's band (positive above
    /// the cap), where G is the data's largest `−Im H` over the points within the term's
    /// half-power band `|ln(ω/ω_k)| <= ζ_k` and the two points either side of ω_k (the grid
    /// may be coarser than a narrow band); −∞ for a term outside the band or without the
    /// cap. A band where the data dissipates nothing admits no term (G floored at the
    /// smallest positive number).
    fn dissipation_excess(&self, x: &DVector<f64>, k: usize) -> f64 {
        let (ln_w, zeta) = (x[3 * k + 1], x[3 * k + 2].exp());
        let n = self.dissipation.len();
        if n < 2 || ln_w < self.ln_omega[0] || ln_w > self.ln_omega[n - 1] {
            return f64::NEG_INFINITY;
        }
        let above = self.ln_omega.partition_point(|&l| l < ln_w).clamp(1, n - 1);
        let start = self.ln_omega.partition_point(|&l| l < ln_w - zeta);
        let end = self.ln_omega.partition_point(|&l| l <= ln_w + zeta);
        let widest = start.min(above - 1)..end.max(above + 1);
        let largest = self.dissipation[widest]
            .iter()
            .fold(0.0f64, |a, &b| a.max(b))
            .max(f64::MIN_POSITIVE);
        x[3 * k] - (2.0 * zeta).ln() - 2.0 * ln_w - (DISSIPATION_FACTOR * largest).ln()
    }

    /// True when parameter `i` sits on a bound that its descent direction `-g` leaves.
    fn holds(&self, x: &DVector<f64>, i: usize, g: f64) -> bool {
        let k = i / 3;
        let on_cap = self.excess(x, k) >= -1e-12 || self.dissipation_excess(x, k) >= -1e-12;
        match i % 3 {
            // Raising r_k (g < 0) pushes into the cap.
            0 => on_cap && g < 0.0,
            1 => (x[i] <= self.lo[0] && g > 0.0) || (x[i] >= self.hi[0] && g < 0.0),
            _ => (x[i] <= self.lo[1] && g > 0.0) || (x[i] >= self.hi[1] && g < 0.0),
        }
    }
}

/// True when a term of `terms` inside the band of `data` has a peak `−Im H` above
/// [`DISSIPATION_FACTOR`] times the data's largest over its half-power band: a resonance the
/// data does not have.
pub(super) fn invents_resonance(
    terms: &[ModalTerm],
    data: &Receptance,
    bounds: PoleBounds,
) -> bool {
    let feasible = Feasible::new(
        &PoleBounds {
            cap_dissipation: true,
            ..bounds
        },
        data,
    );
    let mut x = DVector::zeros(3 * terms.len());
    for (k, t) in terms.iter().enumerate() {
        x[3 * k] = t.residue.max(f64::MIN_POSITIVE).ln();
        x[3 * k + 1] = (TWO_PI * t.natural_frequency).ln();
        x[3 * k + 2] = t.damping_ratio.ln();
    }
    (0..terms.len()).any(|k| feasible.dissipation_excess(&x, k) > DISSIPATION_TOLERANCE)
}

/// Excess (neper) of the dissipation cap above which a result counts as inventing a
/// resonance: a projected term meets the cap to round-off, not exactly.
const DISSIPATION_TOLERANCE: f64 = 1e-9;

/// How hard to refine.
#[derive(Debug, Clone, Copy)]
pub(super) struct RefineEffort {
    /// Lawson reweighting passes (1: plain weighted least squares).
    pub passes: usize,
    /// Levenberg-Marquardt iterations per pass.
    pub iterations: usize,
}

/// Largest weighted magnitude error `max_j c_j |ln|H_fit/H||` over the points (c_j: the
/// emphasis weights), the figure of merit of the refinement.
pub(super) fn weighted_max_log_error(terms: &[ModalTerm], data: &Receptance, c: &[f64]) -> f64 {
    let model = PassiveModel {
        terms: terms.to_vec(),
    };
    data.frequencies
        .iter()
        .zip(&data.values)
        .zip(c)
        .map(|((&f, h), c)| c * (model.receptance(f).norm() / h.norm()).ln().abs())
        .fold(0.0, f64::max)
}

/// Refines `terms` against `data` with per-point emphasis weights `c` (dimensionless) towards
/// a largest weighted magnitude error of `target` (neper); between passes, up to
/// `max_order` in all, new terms are inserted where the fit falls short by more than the
/// target (a lightly damped oscillator at each such local deficit: the narrow peaks of the
/// periodic track that the fixed candidates missed). Returns the iterate of the smallest
/// [`weighted_max_log_error`] seen (the input projected into the feasible set if none is
/// better).
pub(super) fn refine(
    terms: &[ModalTerm],
    data: &Receptance,
    c: &[f64],
    bounds: PoleBounds,
    effort: RefineEffort,
    target: f64,
    max_order: usize,
) -> Vec<ModalTerm> {
    let feasible = Feasible::new(&bounds, data);
    let mut x = parameters(terms, &feasible);
    let omega: Vec<f64> = data.frequencies.iter().map(|f| TWO_PI * f).collect();
    // The start projected into the feasible set: the result keeps the caps even when no
    // pass improves on the start.
    let mut best = terms_of(&x);
    let mut best_error = weighted_max_log_error(&best, data, c);
    let mut s: Vec<f64> = c.to_vec();
    let mut stalled = 0;
    for _ in 0..effort.passes.max(1) {
        levenberg_marquardt(
            &mut x,
            &omega,
            &data.values,
            &s,
            &feasible,
            effort.iterations,
        );
        let current = terms_of(&x);
        let error = weighted_max_log_error(&current, data, c);
        if x.len() / 3 >= max_order && error > (1.0 - STALL) * best_error {
            stalled += 1;
        } else {
            stalled = 0;
        }
        if error < best_error {
            best_error = error;
            best = current.clone();
        }
        if best_error <= target || stalled >= PATIENCE {
            break;
        }
        // Signed weighted magnitude errors (negative: the fit is low).
        let model = PassiveModel { terms: current };
        let errors: Vec<f64> = data
            .frequencies
            .iter()
            .zip(&data.values)
            .zip(c)
            .map(|((&f, h), ci)| ci * (model.receptance(f).norm() / h.norm()).ln())
            .collect();
        // Lawson-type update towards the target: the weight of every point whose weighted
        // magnitude error exceeds the target is multiplied by the excess ratio, up to
        // MAX_WEIGHT_GAIN times its emphasis weight.
        for ((si, &ci), e) in s.iter_mut().zip(c).zip(&errors) {
            if e.abs() > target {
                *si = (*si * e.abs() / target).min(MAX_WEIGHT_GAIN * ci);
            }
        }
        // New terms at the deepest local deficits, the deepest first.
        let mut deficits: Vec<(f64, usize)> = (0..errors.len())
            .filter(|&j| {
                errors[j] < -target
                    && (j == 0 || errors[j] <= errors[j - 1])
                    && (j + 1 == errors.len() || errors[j] <= errors[j + 1])
            })
            .map(|j| (errors[j], j))
            .collect();
        deficits.sort_by(|a, b| a.0.total_cmp(&b.0));
        let room = max_order.saturating_sub(x.len() / 3);
        let mut added: Vec<ModalTerm> = Vec::new();
        for &(e, j) in deficits.iter().take(room) {
            let (f, h) = (data.frequencies[j], data.values[j]);
            let wk = TWO_PI * f;
            // At resonance |r / (2ζω_k²)| fills the deficit |H| (e^{|e|} − 1).
            added.push(ModalTerm {
                natural_frequency: f,
                damping_ratio: INSERTED_DAMPING_RATIO,
                residue: 2.0 * INSERTED_DAMPING_RATIO * wk * wk * h.norm() * ((-e).exp() - 1.0),
            });
        }
        if !added.is_empty() {
            let mut all = terms_of(&x);
            all.extend(added);
            x = parameters(&all, &feasible);
        }
    }
    best
}

/// Relative fall of the largest error below which a pass at full order counts as stalled.
const STALL: f64 = 2e-3;
/// Stalled passes in a row that end the relocation.
const PATIENCE: usize = 5;

/// Damping ratio of an inserted term (of the order of the rail's: loss factor 0.02).
const INSERTED_DAMPING_RATIO: f64 = 0.01;

/// `[ln r_k, ln ω_k, ln ζ_k]` per term, projected into the feasible set.
fn parameters(terms: &[ModalTerm], feasible: &Feasible) -> DVector<f64> {
    let mut x = DVector::zeros(3 * terms.len());
    for (k, t) in terms.iter().enumerate() {
        x[3 * k] = t.residue.max(f64::MIN_POSITIVE).ln();
        x[3 * k + 1] = (TWO_PI * t.natural_frequency).ln();
        x[3 * k + 2] = t.damping_ratio.ln();
    }
    feasible.project(&mut x);
    x
}

/// Levenberg-Marquardt with Marquardt's diagonal scaling on the weighted log residuals,
/// projected on the box of frequencies and damping ratios, `iterations` at most.
fn levenberg_marquardt(
    x: &mut DVector<f64>,
    omega: &[f64],
    target: &[Complex<f64>],
    s: &[f64],
    feasible: &Feasible,
    iterations: usize,
) {
    let n = x.len() / 3;
    let mut work = Workspace::new(omega.len(), n);
    let mut lambda = 1e-3;
    let mut cost = work.evaluate(x, omega, target, s, true);
    for _ in 0..iterations {
        let mut a = work.normal.clone();
        let mut g = work.gradient.clone();
        // Active set: a parameter on a bound that its descent direction leaves is held
        // there for this step.
        for i in 0..3 * n {
            if feasible.holds(x, i, g[i]) {
                a.row_mut(i).fill(0.0);
                a.column_mut(i).fill(0.0);
                a[(i, i)] = 1.0;
                g[i] = 0.0;
            }
        }
        let mut improved = false;
        // Marquardt's damping: raise λ until a step lowers the cost.
        for _ in 0..12 {
            let mut m = a.clone();
            for i in 0..3 * n {
                m[(i, i)] += lambda * a[(i, i)].max(1e-12);
            }
            let Some(chol) = m.cholesky() else {
                lambda *= 4.0;
                continue;
            };
            let mut trial = &*x - chol.solve(&g);
            feasible.project(&mut trial);
            let trial_cost = work.evaluate(&trial, omega, target, s, false);
            if trial_cost < cost {
                let relative = (cost - trial_cost) / cost;
                *x = trial;
                cost = trial_cost;
                lambda = (lambda / 3.0).max(1e-9);
                improved = relative > 1e-6;
                break;
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
        work.evaluate(x, omega, target, s, true);
    }
}

fn terms_of(x: &DVector<f64>) -> Vec<ModalTerm> {
    (0..x.len() / 3)
        .map(|k| ModalTerm {
            natural_frequency: x[3 * k + 1].exp() / TWO_PI,
            damping_ratio: x[3 * k + 2].exp(),
            residue: x[3 * k].exp(),
        })
        .collect()
}

/// Residuals, Jacobian and normal equations, reused across iterations.
struct Workspace {
    res: DVector<f64>,
    jac: DMatrix<f64>,
    jac_t: DMatrix<f64>,
    /// `Jᵀ J`.
    normal: DMatrix<f64>,
    /// `Jᵀ res`.
    gradient: DVector<f64>,
    /// `(r_k, ω_k, ζ_k)` of the point evaluated.
    terms: Vec<(f64, f64, f64)>,
    /// `1 / D_k(ω_j)` for the current point.
    bases: Vec<Complex<f64>>,
}

impl Workspace {
    fn new(points: usize, terms: usize) -> Self {
        Self {
            res: DVector::zeros(2 * points),
            jac: DMatrix::zeros(2 * points, 3 * terms),
            jac_t: DMatrix::zeros(3 * terms, 2 * points),
            normal: DMatrix::zeros(3 * terms, 3 * terms),
            gradient: DVector::zeros(3 * terms),
            terms: vec![(0.0, 0.0, 0.0); terms],
            bases: vec![Complex::new(0.0, 0.0); terms],
        }
    }

    /// Fills the residuals `s_j ln(H_fit/H)` (real, imaginary) and, with `jacobian`, their
    /// derivatives and the normal equations; returns the cost Σ res².
    fn evaluate(
        &mut self,
        x: &DVector<f64>,
        omega: &[f64],
        target: &[Complex<f64>],
        s: &[f64],
        jacobian: bool,
    ) -> f64 {
        for (k, t) in self.terms.iter_mut().enumerate() {
            *t = (x[3 * k].exp(), x[3 * k + 1].exp(), x[3 * k + 2].exp());
        }
        for (j, &w) in omega.iter().enumerate() {
            let mut h = Complex::new(0.0, 0.0);
            for (b, &(r, wk, zeta)) in self.bases.iter_mut().zip(&self.terms) {
                *b = Complex::new(1.0, 0.0) / Complex::new(wk * wk - w * w, 2.0 * zeta * wk * w);
                h += r * *b;
            }
            let z = (h / target[j]).ln();
            self.res[2 * j] = s[j] * z.re;
            self.res[2 * j + 1] = s[j] * PHASE_WEIGHT * z.im;
            if jacobian {
                let scale = Complex::new(s[j], 0.0) / h;
                for (k, (b, &(r, wk, zeta))) in self.bases.iter().zip(&self.terms).enumerate() {
                    // H_k = r b, b = 1/D, D = ω_k² − ω² + 2iζω_kω: d(ln H)/dp = (dH_k/dp) / H.
                    let d_ln_r = r * b * scale;
                    let rb2 = -r * b * b * scale;
                    let d_ln_w = rb2 * Complex::new(2.0 * wk * wk, 2.0 * zeta * wk * w);
                    let d_ln_zeta = rb2 * Complex::new(0.0, 2.0 * zeta * wk * w);
                    for (i, d) in [d_ln_r, d_ln_w, d_ln_zeta].into_iter().enumerate() {
                        self.jac[(2 * j, 3 * k + i)] = d.re;
                        self.jac[(2 * j + 1, 3 * k + i)] = PHASE_WEIGHT * d.im;
                    }
                }
            }
        }
        if jacobian {
            self.jac.transpose_to(&mut self.jac_t);
            self.jac_t.mul_to(&self.jac, &mut self.normal);
            self.jac_t.mul_to(&self.res, &mut self.gradient);
        }
        self.res.norm_squared()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn three_terms() -> Vec<ModalTerm> {
        [
            (300.0, 0.2, 40.0),
            (1100.0, 0.01, 2.0),
            (4000.0, 0.05, 30.0),
        ]
        .iter()
        .map(|&(f, z, r)| ModalTerm {
            natural_frequency: f,
            damping_ratio: z,
            residue: r,
        })
        .collect()
    }

    fn sampled(model: &PassiveModel) -> Receptance {
        let frequencies = crate::track::receptance::log_grid(100.0, 10_000.0, 200);
        let values = frequencies.iter().map(|&f| model.receptance(f)).collect();
        Receptance {
            frequencies,
            values,
        }
    }

    /// The analytic Jacobian of the log residuals equals central finite differences
    /// (step 1e-6 in the log parameters: truncation ~1e-12, round-off ~1e-10).
    #[test]
    fn jacobian_matches_finite_differences() {
        let truth = PassiveModel {
            terms: three_terms(),
        };
        let data = sampled(&truth);
        let omega: Vec<f64> = data.frequencies.iter().map(|f| TWO_PI * f).collect();
        let s = vec![1.0; omega.len()];
        let mut trial = three_terms();
        trial[1].natural_frequency *= 1.03;
        trial[2].damping_ratio *= 1.5;
        let x = DVector::from_iterator(
            9,
            trial.iter().flat_map(|t| {
                [
                    t.residue.ln(),
                    (TWO_PI * t.natural_frequency).ln(),
                    t.damping_ratio.ln(),
                ]
            }),
        );
        let mut work = Workspace::new(omega.len(), 3);
        work.evaluate(&x, &omega, &data.values, &s, true);
        let jac = work.jac.clone();
        let h = 1e-6;
        for i in 0..9 {
            let (mut up, mut down) = (x.clone(), x.clone());
            up[i] += h;
            down[i] -= h;
            work.evaluate(&up, &omega, &data.values, &s, false);
            let r_up = work.res.clone();
            work.evaluate(&down, &omega, &data.values, &s, false);
            let fd = (r_up - &work.res) / (2.0 * h);
            let err = (fd - jac.column(i)).amax();
            assert!(
                err < 1e-6 * jac.column(i).amax().max(1.0),
                "column {i}: {err}"
            );
        }
    }

    /// A passive model's own receptance, from poles moved by 5 % and damping ratios by 50 %,
    /// is refitted to within 0.01 dB (the exact answer is in the feasible set).
    #[test]
    fn relocation_recovers_a_passive_model() {
        let truth = PassiveModel {
            terms: three_terms(),
        };
        let data = sampled(&truth);
        let mut start = three_terms();
        start[0].natural_frequency *= 0.95;
        start[1].natural_frequency *= 1.05;
        start[1].damping_ratio *= 1.5;
        start[2].residue *= 0.7;
        let c = vec![1.0; data.frequencies.len()];
        let bounds = PoleBounds {
            frequency_hz: [50.0, 12_000.0],
            damping_ratio: [1e-3, 2.0],
            peak_mobility: [1.0, 1.0],
            band_top_hz: 10_000.0,
            cap_dissipation: true,
        };
        let effort = RefineEffort {
            passes: 3,
            iterations: 100,
        };
        let fitted = refine(&start, &data, &c, bounds, effort, 1e-4, 3);
        let error_db = weighted_max_log_error(&fitted, &data, &c) * 20.0 / std::f64::consts::LN_10;
        assert!(error_db < 0.01, "{error_db} dB");
        assert!(fitted
            .iter()
            .all(|t| t.residue > 0.0 && t.damping_ratio >= 1e-3));
    }
}
