//! Receptances: frequency grids, the grounded-spring modification (Eq 21) and the decay rate
//! along the rail.

use nalgebra::Complex;

pub use crate::numerics::Receptance;

impl Receptance {
    /// The point receptance with a spring of `stiffness` (N/m) from the same point to
    /// ground: `H / (1 + k H)`. This is a piezo stack fixed at one end (Eq 21, its stiffness
    /// K_A of Eq 20) acting at the point where H is taken.
    pub fn with_grounded_spring(&self, stiffness: f64) -> Receptance {
        let k = Complex::new(stiffness, 0.0);
        Receptance {
            frequencies: self.frequencies.clone(),
            values: self
                .values
                .iter()
                .map(|h| h / (Complex::new(1.0, 0.0) + k * h))
                .collect(),
        }
    }

    /// The receptance with a grounded element of dynamic stiffness `stiffness(f)` (N/m,
    /// complex, e^{+i omega t}) at the same point: h / (1 + K(f) h). A real constant K is
    /// [`Receptance::with_grounded_spring`].
    pub fn with_grounded_impedance(&self, stiffness: impl Fn(f64) -> Complex<f64>) -> Receptance {
        Receptance {
            frequencies: self.frequencies.clone(),
            values: self
                .frequencies
                .iter()
                .zip(&self.values)
                .map(|(&f, h)| h / (Complex::new(1.0, 0.0) + stiffness(f) * h))
                .collect(),
        }
    }

    /// Magnitudes, dB re 1 m/N.
    pub fn magnitude_db(&self) -> Vec<f64> {
        self.values
            .iter()
            .map(|h| 20.0 * h.norm().log10())
            .collect()
    }

    /// Phases, degrees.
    pub fn phase_deg(&self) -> Vec<f64> {
        self.values.iter().map(|h| h.arg().to_degrees()).collect()
    }

    /// The points with `low <= f <= high` (Hz).
    pub fn restricted(&self, low: f64, high: f64) -> Receptance {
        let keep: Vec<usize> = (0..self.frequencies.len())
            .filter(|&i| self.frequencies[i] >= low && self.frequencies[i] <= high)
            .collect();
        Receptance {
            frequencies: keep.iter().map(|&i| self.frequencies[i]).collect(),
            values: keep.iter().map(|&i| self.values[i]).collect(),
        }
    }
}

/// `n` (>= 2) log-spaced frequencies from `low` to `high` (Hz), both included.
pub fn log_grid(low: f64, high: f64, n: usize) -> Vec<f64> {
    let n = n.max(2);
    let (a, b) = (low.ln(), high.ln());
    (0..n)
        .map(|i| (a + (b - a) * i as f64 / (n - 1) as f64).exp())
        .collect()
}

/// Track decay rate, dB/m, from transfer receptances at `distances` (m, starting at 0 with
/// the point receptance, equally spaced), after EN 15461:
/// `Δ = 4.343 / Σ |H(x_n)/H(0)|² Δx_n` (trapezoidal weights). The sum is closed by the tail
/// of an exponential decay fitted between the last position and the one a quarter of the
/// length before it (positions are whole and half bays, so this averages over bays).
pub fn decay_rate(distances: &[f64], values: &[Complex<f64>]) -> f64 {
    let n = distances.len().min(values.len());
    if n < 3 {
        return f64::NAN;
    }
    let h0 = values[0].norm_sqr();
    let mut sum = 0.0;
    for j in 0..n - 1 {
        let dx = distances[j + 1] - distances[j];
        sum += 0.5 * dx * (values[j].norm_sqr() + values[j + 1].norm_sqr()) / h0;
    }
    let last = n - 1;
    let back = (last - last / 4).min(last - 1);
    let span = distances[last] - distances[back];
    let ratio = values[last].norm_sqr() / values[back].norm_sqr();
    // |H|² ~ exp(-2 alpha x): tail integral |H_last|² / (2 alpha).
    if ratio < 1.0 && span > 0.0 {
        let two_alpha = -ratio.ln() / span;
        sum += values[last].norm_sqr() / h0 / two_alpha;
    }
    4.343 / sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A spring k on a mass-less point of receptance 1/k0 gives 1/(k0 + k) (springs in
    /// parallel).
    #[test]
    fn grounded_spring_adds_stiffness() {
        let r = Receptance {
            frequencies: vec![1.0],
            values: vec![Complex::new(1.0 / 2e6, 0.0)],
        };
        let s = r.with_grounded_spring(3e6);
        assert!((s.values[0].re - 1.0 / 5e6).abs() < 1e-18);
    }

    /// A wave decaying at exactly 2 dB/m is measured as 2 dB/m (the formula's definition).
    #[test]
    fn decay_of_pure_exponential() {
        let x: Vec<f64> = (0..41).map(|i| i as f64 * 0.3).collect();
        let alpha = 2.0 / 8.686;
        let v: Vec<Complex<f64>> = x
            .iter()
            .map(|&x| Complex::new((-alpha * x).exp(), 0.0))
            .collect();
        let d = decay_rate(&x, &v);
        assert!((d - 2.0).abs() < 0.02, "{d}");
    }
}
