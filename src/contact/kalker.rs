//! Kalker's creepage coefficients of the linear theory of rolling contact for an elliptic
//! contact (Kalker, *Three-dimensional elastic bodies in rolling contact*, Kluwer 1990,
//! Table E3; first published in Kalker's thesis, Delft 1967).
//!
//! Linear creep forces: F1 = -G a b C11 nu_1, F2 = -G a b (C22 nu_2 + sqrt(ab) C23 phi),
//! M3 = G (ab)^{3/2} (C23 nu_2 - sqrt(ab) C33 phi). The paper's Eq 12 uses C22 only.
//!
//! The table is given at g = a/b = 0.1, ..., 1 (a <= b) and g = b/a = 1, ..., 0.1 (a >= b) for
//! nu = 0, 0.25, 0.5. Here it is interpolated by a monotone piecewise cubic (Fritsch-Carlson,
//! "PCHIP") in ln(a/b) over the 19 distinct knots, which reproduces every table value and
//! never overshoots between knots (monotone where the table is, no new extrema), then in
//! Poisson's ratio by the parabola through nu = 0, 0.25, 0.5 in 1/C (the coefficients grow
//! like 1/(1 - nu) at small a/b, C11 -> pi^2/(4(1 - nu)), which 1/C follows nearly linearly;
//! the same choice as Vollebregt's CONTACT, routine `linrol`). Outside 0.1 <= a/b <= 10 the
//! end interval is extended as a power law in a/b and the result is flagged.

/// Kalker's coefficients at one a/b and nu.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct KalkerCoefficients {
    /// C11, longitudinal creepage, dimensionless.
    pub c11: f64,
    /// C22, lateral creepage (Eq 12), dimensionless.
    pub c22: f64,
    /// C23 = -C32, lateral force from spin / moment from lateral creepage, dimensionless.
    pub c23: f64,
    /// C33, spin moment from spin, dimensionless.
    pub c33: f64,
    /// True when a/b lies outside Kalker's table (0.1..10) and the values are extrapolated.
    pub extrapolated: bool,
}

/// Number of knots in ln(a/b): a/b = 0.1..0.9, 1, 1/0.9..1/0.1.
const KNOTS: usize = 19;

/// Kalker 1990 Table E3, rows in increasing a/b: first a/b = 0.1 ... 0.9 (a < b), then
/// b/a = 1.0, 0.9, ..., 0.1 (a >= b). Each row: [C11; C22; C23; C33] x [nu = 0, 0.25, 0.5].
///
/// C11, C22, C23 were checked against a second transcription of Table E3 (the data statement
/// of CONTACT's `linrol`); there C23(a/b = 0.8, nu = 0.25) reads 1.15, a misprint for 1.25
/// (the column runs 1.14, 1.25, 1.36). The C33 column is Kalker's 1990 Table E3 as recalled,
/// not cross-checked against a
/// second copy here (it is not used by the paper's model, which needs C22 only).
// 3.14 in the table is Kalker's C22, not pi.
#[allow(clippy::approx_constant)]
#[rustfmt::skip]
const TABLE: [[[f64; 3]; 4]; KNOTS] = [
    // a/b = 0.1
    [[2.51, 3.31, 4.85], [2.51, 2.52, 2.53], [0.334, 0.473, 0.731], [6.42, 8.28, 11.7]],
    [[2.59, 3.37, 4.81], [2.59, 2.63, 2.66], [0.483, 0.603, 0.809], [3.46, 4.27, 5.66]],
    [[2.68, 3.44, 4.80], [2.68, 2.75, 2.81], [0.607, 0.715, 0.889], [2.49, 2.96, 3.72]],
    [[2.78, 3.53, 4.82], [2.78, 2.88, 2.98], [0.720, 0.823, 0.977], [2.02, 2.32, 2.77]],
    [[2.88, 3.62, 4.83], [2.88, 3.01, 3.14], [0.827, 0.929, 1.07], [1.74, 1.93, 2.22]],
    [[2.98, 3.72, 4.91], [2.98, 3.14, 3.31], [0.930, 1.03, 1.18], [1.56, 1.68, 1.86]],
    [[3.09, 3.81, 4.97], [3.09, 3.28, 3.48], [1.03, 1.14, 1.29], [1.43, 1.50, 1.60]],
    [[3.19, 3.91, 5.05], [3.19, 3.41, 3.65], [1.13, 1.25, 1.40], [1.34, 1.37, 1.42]],
    [[3.29, 4.01, 5.12], [3.29, 3.54, 3.82], [1.23, 1.36, 1.51], [1.27, 1.27, 1.27]],
    // a/b = 1
    [[3.40, 4.12, 5.20], [3.40, 3.67, 3.98], [1.33, 1.47, 1.63], [1.21, 1.19, 1.16]],
    // b/a = 0.9
    [[3.51, 4.22, 5.30], [3.51, 3.81, 4.16], [1.44, 1.59, 1.77], [1.16, 1.11, 1.06]],
    [[3.65, 4.36, 5.42], [3.65, 3.99, 4.39], [1.58, 1.75, 1.94], [1.10, 1.04, 0.954]],
    [[3.82, 4.54, 5.58], [3.82, 4.21, 4.67], [1.76, 1.95, 2.18], [1.05, 0.965, 0.852]],
    [[4.06, 4.78, 5.80], [4.06, 4.50, 5.04], [2.01, 2.23, 2.50], [1.01, 0.892, 0.751]],
    [[4.37, 5.10, 6.11], [4.37, 4.90, 5.56], [2.35, 2.62, 2.96], [0.958, 0.819, 0.650]],
    [[4.84, 5.57, 6.57], [4.84, 5.48, 6.31], [2.88, 3.24, 3.70], [0.912, 0.747, 0.549]],
    [[5.57, 6.34, 7.34], [5.57, 6.40, 7.51], [3.79, 4.32, 5.01], [0.868, 0.674, 0.446]],
    [[6.96, 7.78, 8.82], [6.96, 8.14, 9.79], [5.72, 6.63, 7.89], [0.828, 0.601, 0.341]],
    // b/a = 0.1
    [[10.7, 11.7, 12.9], [10.7, 12.8, 16.0], [12.2, 14.6, 18.0], [0.795, 0.526, 0.228]],
];

/// The Poisson's ratios of the table's columns.
pub const TABLE_POISSON: [f64; 3] = [0.0, 0.25, 0.5];

/// The a/b of knot `i` of the table (0.1 ... 10).
pub fn table_ratio(i: usize) -> f64 {
    if i < 10 {
        0.1 * (i + 1) as f64
    } else {
        1.0 / (0.1 * (KNOTS - i) as f64)
    }
}

/// The tabulated value (no interpolation) of coefficient `coef` (0: C11, 1: C22, 2: C23,
/// 3: C33) at knot `i` and Poisson column `j`: for tests and reports.
pub fn table_value(i: usize, coef: usize, j: usize) -> f64 {
    TABLE[i][coef][j]
}

/// Number of knots of the table in a/b.
pub const fn table_len() -> usize {
    KNOTS
}

/// Fritsch-Carlson derivative at every knot of (x, y), preserving monotonicity.
fn pchip_slopes(x: &[f64; KNOTS], y: &[f64; KNOTS]) -> [f64; KNOTS] {
    let mut h = [0.0; KNOTS - 1];
    let mut delta = [0.0; KNOTS - 1];
    for k in 0..KNOTS - 1 {
        h[k] = x[k + 1] - x[k];
        delta[k] = (y[k + 1] - y[k]) / h[k];
    }
    let mut d = [0.0; KNOTS];
    for k in 1..KNOTS - 1 {
        if delta[k - 1] * delta[k] > 0.0 {
            // weighted harmonic mean (Fritsch & Butland 1984)
            let w1 = 2.0 * h[k] + h[k - 1];
            let w2 = h[k] + 2.0 * h[k - 1];
            d[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k]);
        }
    }
    // One-sided three-point ends, limited to keep the end intervals monotone.
    let end = |h0: f64, h1: f64, d0: f64, d1: f64| {
        let s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if s * d0 <= 0.0 {
            0.0
        } else if d0 * d1 <= 0.0 && s.abs() > 3.0 * d0.abs() {
            3.0 * d0
        } else {
            s
        }
    };
    d[0] = end(h[0], h[1], delta[0], delta[1]);
    d[KNOTS - 1] = end(
        h[KNOTS - 2],
        h[KNOTS - 3],
        delta[KNOTS - 2],
        delta[KNOTS - 3],
    );
    d
}

fn knots_ln() -> [f64; KNOTS] {
    let mut x = [0.0; KNOTS];
    for (i, xi) in x.iter_mut().enumerate() {
        *xi = table_ratio(i).ln();
    }
    x
}

/// One coefficient in one Poisson column at t = ln(a/b), within or beyond the table.
fn column_value(coef: usize, j: usize, t: f64) -> f64 {
    let x = knots_ln();
    let mut y = [0.0; KNOTS];
    for (i, yi) in y.iter_mut().enumerate() {
        *yi = TABLE[i][coef][j];
    }
    if t <= x[0] || t >= x[KNOTS - 1] {
        // Power law through the two end knots: ln C linear in ln(a/b).
        let (i0, i1) = if t <= x[0] {
            (0, 1)
        } else {
            (KNOTS - 2, KNOTS - 1)
        };
        let slope = (y[i1].ln() - y[i0].ln()) / (x[i1] - x[i0]);
        let anchor = if t <= x[0] { i0 } else { i1 };
        return (y[anchor].ln() + slope * (t - x[anchor])).exp();
    }
    let d = pchip_slopes(&x, &y);
    let k = x.partition_point(|&xi| xi <= t).clamp(1, KNOTS - 1) - 1;
    let h = x[k + 1] - x[k];
    let s = (t - x[k]) / h;
    let (h00, h10, h01, h11) = (
        (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s),
        s * (1.0 - s) * (1.0 - s),
        s * s * (3.0 - 2.0 * s),
        s * s * (s - 1.0),
    );
    h00 * y[k] + h10 * h * d[k] + h01 * y[k + 1] + h11 * h * d[k + 1]
}

/// Parabola in nu through the three columns, applied to 1/C.
fn in_poisson(values: [f64; 3], nu: f64) -> f64 {
    let [n0, n1, n2] = TABLE_POISSON;
    let l0 = (nu - n1) * (nu - n2) / ((n0 - n1) * (n0 - n2));
    let l1 = (nu - n0) * (nu - n2) / ((n1 - n0) * (n1 - n2));
    let l2 = (nu - n0) * (nu - n1) / ((n2 - n0) * (n2 - n1));
    1.0 / (l0 / values[0] + l1 / values[1] + l2 / values[2])
}

/// Kalker's coefficients at semi-axis ratio `a_over_b` (a along rolling) and Poisson's ratio
/// `poisson_ratio` (0..0.5). Not for the hot loop: evaluate once per contact.
pub fn coefficients(a_over_b: f64, poisson_ratio: f64) -> KalkerCoefficients {
    let t = a_over_b.ln();
    let x = knots_ln();
    let extrapolated = !(x[0] - 1e-12..=x[KNOTS - 1] + 1e-12).contains(&t);
    let value = |coef: usize| {
        let cols = [
            column_value(coef, 0, t),
            column_value(coef, 1, t),
            column_value(coef, 2, t),
        ];
        in_poisson(cols, poisson_ratio)
    };
    KalkerCoefficients {
        c11: value(0),
        c22: value(1),
        c23: value(2),
        c33: value(3),
        extrapolated,
    }
}
