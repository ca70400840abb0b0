//! Non-negative least squares for the residues at fixed poles (clarabel QP).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use super::{basis, FitError, ModalTerm};
use crate::track::receptance::Receptance;

/// Non-negative weighted least squares for the residues of `terms` (clarabel QP).
pub(super) fn nnls_fit(
    data: &Receptance,
    weights: &[f64],
    terms: &[ModalTerm],
) -> Result<Vec<ModalTerm>, FitError> {
    let n = terms.len();
    let rows = 2 * data.frequencies.len();
    // Columns of the real-stacked weighted basis, scaled to unit norm.
    let mut a = vec![vec![0.0; rows]; n];
    let mut b = vec![0.0; rows];
    for (j, (&f, h)) in data.frequencies.iter().zip(&data.values).enumerate() {
        let w = 2.0 * std::f64::consts::PI * f;
        b[2 * j] = weights[j] * h.re;
        b[2 * j + 1] = weights[j] * h.im;
        for (k, t) in terms.iter().enumerate() {
            let z = basis(t, w) * weights[j];
            a[k][2 * j] = z.re;
            a[k][2 * j + 1] = z.im;
        }
    }
    let scale: Vec<f64> = a
        .iter()
        .map(|col| col.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-300))
        .collect();
    for (col, s) in a.iter_mut().zip(&scale) {
        col.iter_mut().for_each(|x| *x /= s);
    }
    // P = A'A (upper triangle, column by column), q = -A'b.
    let mut colptr = Vec::with_capacity(n + 1);
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    colptr.push(0);
    for j in 0..n {
        for i in 0..=j {
            let mut v: f64 = a[i].iter().zip(&a[j]).map(|(x, y)| x * y).sum();
            if i == j {
                v += 1e-10;
            }
            rowval.push(i);
            nzval.push(v);
        }
        colptr.push(rowval.len());
    }
    let p = CscMatrix::new(n, n, colptr, rowval, nzval);
    let q: Vec<f64> = a
        .iter()
        .map(|col| -col.iter().zip(&b).map(|(x, y)| x * y).sum::<f64>())
        .collect();
    // x >= 0 as -x + s = 0, s in the non-negative cone.
    let con = CscMatrix::new(n, n, (0..=n).collect(), (0..n).collect(), vec![-1.0; n]);
    let rhs = vec![0.0; n];
    let cones = [SupportedConeT::NonnegativeConeT(n)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .map_err(|e| FitError::Solver(format!("{e:?}")))?;
    let mut solver = DefaultSolver::new(&p, &q, &con, &rhs, &cones, settings)
        .map_err(|e| FitError::Solver(format!("{e:?}")))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        other => return Err(FitError::Solver(format!("{other:?}"))),
    }
    Ok(terms
        .iter()
        .zip(&solver.solution.x)
        .zip(&scale)
        .map(|((t, &x), s)| ModalTerm {
            residue: (x / s).max(0.0),
            ..*t
        })
        .collect())
}
