//! A receptance sampled over frequency: the plain data an imported receptance file is read
//! into and the rail FE produces. What is done with it (the grounded spring of a stack, the
//! band a fit sees, levels and phases) is the track's.

use nalgebra::Complex;

/// A receptance sampled over frequency.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Receptance {
    /// Frequencies, Hz, strictly increasing.
    pub frequencies: Vec<f64>,
    /// Complex receptance (displacement / force), m/N, one per frequency.
    pub values: Vec<Complex<f64>>,
}
