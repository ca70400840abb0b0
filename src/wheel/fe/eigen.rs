//! The generalised eigenproblem K x = omega^2 M x of one harmonic, by shift-invert subspace
//! iteration (Bathe, *Finite Element Procedures*, 1996, Sec 11.6).
//!
//! faer 0.24 has no symmetric-definite generalised eigensolver. K - sigma M (sigma < 0, so the
//! matrix is positive definite even with rigid-body modes) is factored once with faer's
//! sparse Cholesky; each iteration solves (K - sigma M) Y = M X for a block of q vectors,
//! M-orthonormalises Y (Gram-Schmidt) and projects K on it (Rayleigh-Ritz), so the small
//! problem is a standard symmetric one. The block grows until every eigenvalue below the
//! limit has converged. (For small systems the dense route - Cholesky of M, L^-1 K L^-T,
//! symmetric eigen, x = L^-T y - is the reference of the unit test.)

use faer::linalg::matmul::matmul;
use faer::linalg::solvers::SolveCore;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Accum, Conj, Mat, MatMut, MatRef, Par, Side};
use nalgebra::{DMatrix, SymmetricEigen};

use super::assembly::System;
use crate::wheel::WheelError;

/// Relative change of an eigenvalue between iterations below which it has converged.
const TOLERANCE: f64 = 1e-8;
/// Iterations allowed per block size.
const MAX_ITERATIONS: usize = 400;

/// Eigenpairs: omega^2 (rad^2/s^2, ascending) and M-orthonormal vectors (equation space).
#[derive(Debug, Clone)]
pub struct Eigenpairs {
    /// Squared circular natural frequencies, rad^2/s^2.
    pub omega2: Vec<f64>,
    /// Mass-normalised eigenvectors, one per eigenvalue.
    pub vectors: Vec<Vec<f64>>,
}

/// Deterministic pseudo-random start vectors (a 64-bit LCG; no RNG state is needed).
fn start_column(seed: u64, out: &mut [f64]) {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    for x in out {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        *x = ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
    }
}

/// All eigenpairs with omega^2 <= `limit` (rad^2/s^2), at least `min_count` of them if the
/// system has that many. `shift` (rad^2/s^2, negative) makes K - shift M definite.
pub fn lowest_modes(
    sys: &System,
    limit: f64,
    min_count: usize,
    shift: f64,
) -> Result<Eigenpairs, WheelError> {
    let n = sys.ndof;
    if n == 0 {
        return Ok(Eigenpairs {
            omega2: Vec::new(),
            vectors: Vec::new(),
        });
    }
    let mut trip = Vec::with_capacity(sys.stiffness.val.len() / 2 + n);
    for (a, shifted) in [(&sys.stiffness, 1.0), (&sys.mass, -shift)] {
        for i in 0..n {
            for k in a.row_ptr[i]..a.row_ptr[i + 1] {
                let j = a.col[k];
                if j >= i {
                    trip.push(Triplet::new(i, j, shifted * a.val[k]));
                }
            }
        }
    }
    let matrix = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &trip)
        .map_err(|e| WheelError::Solver(format!("sparse assembly: {e:?}")))?;
    let llt = matrix
        .sp_cholesky(Side::Upper)
        .map_err(|e| WheelError::Solver(format!("K - sigma M is not definite: {e:?}")))?;

    // Start with a block of a useful size: growing it restarts part of the convergence.
    let mut wanted = min_count.max(6).min(n);
    let mut x: Vec<f64> = Vec::new();
    let mut last: Vec<f64> = Vec::new();
    loop {
        let mut q = (2 * wanted + 8).min(n);
        let requested = q;
        let have = x.len() / n;
        x.resize(q * n, 0.0);
        for c in have..q {
            start_column(c as u64 + 1, &mut x[c * n..(c + 1) * n]);
        }
        let mut y = vec![0.0; q * n];
        let mut mx = vec![0.0; q * n];
        let mut my = vec![0.0; q * n];
        let mut converged = false;
        for _ in 0..MAX_ITERATIONS {
            for c in 0..q {
                sys.mass
                    .mul(&x[c * n..(c + 1) * n], &mut mx[c * n..(c + 1) * n]);
            }
            y.copy_from_slice(&mx);
            llt.solve_in_place_with_conj(
                Conj::No,
                MatMut::from_column_major_slice_mut(&mut y, n, q),
            );
            // Scale each column of Y to unit M-norm (and M X alike, so that
            // Y^T (K - sigma M) Y = Y^T M X still holds for the scaled columns).
            for c in 0..q {
                let (yc, myc) = (&mut y[c * n..(c + 1) * n], &mut my[c * n..(c + 1) * n]);
                sys.mass.mul(yc, myc);
                let norm = dot(yc, myc).sqrt();
                if norm > 0.0 {
                    yc.iter_mut().for_each(|v| *v /= norm);
                    myc.iter_mut().for_each(|v| *v /= norm);
                    mx[c * n..(c + 1) * n].iter_mut().for_each(|v| *v /= norm);
                }
            }
            // Projected matrices A_r = Y^T M X (accurate for the low modes, unlike Y^T K Y,
            // which loses the digits of omega^2 against the largest stiffness), symmetrised,
            // and M_r = Y^T M Y; then X = Y Z (M-orthonormal Ritz vectors). These products
            // are q^2 n each, the iteration's largest cost beside the solves: faer's blocked
            // kernels, sequential so that the modes do not depend on the thread count.
            let yv = MatRef::from_column_major_slice(&y, n, q);
            let mut g = Mat::<f64>::zeros(q, q);
            matmul(
                g.as_mut(),
                Accum::Replace,
                yv.transpose(),
                MatRef::from_column_major_slice(&mx, n, q),
                1.0,
                Par::Seq,
            );
            let ar = DMatrix::<f64>::from_fn(q, q, |i, j| 0.5 * (g[(i, j)] + g[(j, i)]));
            matmul(
                g.as_mut(),
                Accum::Replace,
                yv.transpose(),
                MatRef::from_column_major_slice(&my, n, q),
                1.0,
                Par::Seq,
            );
            let mr = DMatrix::<f64>::from_fn(q, q, |i, j| 0.5 * (g[(i, j)] + g[(j, i)]));
            let (values, z) = ritz(&ar, &mr);
            let k = values.len();
            // If the block lost rank (a spectrum with a wide gap above the lowest modes
            // leaves no independent content for the other columns), it shrinks to the k
            // independent directions.
            matmul(
                MatMut::from_column_major_slice_mut(&mut x[..k * n], n, k),
                Accum::Replace,
                yv,
                MatRef::from_column_major_slice(z.as_slice(), q, k),
                1.0,
                Par::Seq,
            );
            if k < q {
                q = k;
                for buffer in [&mut x, &mut y, &mut mx, &mut my] {
                    buffer.truncate(q * n);
                }
                wanted = wanted.min(q);
            }
            let omega2: Vec<f64> = values.iter().map(|v| v + shift).collect();
            let check = wanted.min(q);
            if k >= check
                && last.len() >= check
                && (0..check)
                    .all(|i| (omega2[i] - last[i]).abs() <= TOLERANCE * (omega2[i].abs() - shift))
            {
                converged = true;
                last = omega2;
                break;
            }
            last = omega2;
        }
        if !converged {
            return Err(WheelError::Solver(format!(
                "subspace iteration did not converge in {MAX_ITERATIONS} iterations \
                 (block of {q} vectors, {n} DOF)"
            )));
        }
        let below = last[..wanted].iter().filter(|&&w| w <= limit).count();
        if q < requested && below == wanted && wanted < n {
            return Err(WheelError::Solver(format!(
                "the block lost rank ({q} of {requested} vectors independent) before reaching \
                 the frequency limit; modes may be missing ({n} DOF)"
            )));
        }
        if below < wanted || wanted >= n || q < requested {
            let keep = below.max(min_count.min(wanted));
            return Ok(Eigenpairs {
                omega2: last[..keep].to_vec(),
                vectors: (0..keep).map(|c| x[c * n..(c + 1) * n].to_vec()).collect(),
            });
        }
        wanted = (2 * wanted).min(n);
        last.clear();
    }
}

/// Rayleigh-Ritz on the projected pencil (A_r, M_r): ascending Ritz values of A_r z = mu M_r z
/// and M_r-orthonormal z (q x k). M_r is reduced by its own eigen-decomposition, dropping
/// directions below 1e-13 of its largest eigenvalue (the numerical rank: columns that
/// collapsed onto others), so
/// k <= q.
fn ritz(ar: &DMatrix<f64>, mr: &DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
    let q = ar.nrows();
    let me = SymmetricEigen::new(mr.clone());
    let top = me.eigenvalues.iter().fold(0.0f64, |a, &v| a.max(v));
    let kept: Vec<usize> = (0..q)
        .filter(|&i| me.eigenvalues[i] > 1e-13 * top)
        .collect();
    let k = kept.len();
    let mut t = DMatrix::<f64>::zeros(q, k);
    for (c, &i) in kept.iter().enumerate() {
        let scale = 1.0 / me.eigenvalues[i].sqrt();
        t.set_column(c, &(me.eigenvectors.column(i) * scale));
    }
    let c = t.transpose() * ar * &t;
    let c = (&c + c.transpose()) * 0.5;
    let eig = SymmetricEigen::new(c);
    let mut order: Vec<usize> = (0..k).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let mut z = DMatrix::<f64>::zeros(q, k);
    for (c, &i) in order.iter().enumerate() {
        z.set_column(c, &(&t * eig.eigenvectors.column(i)));
    }
    (order.iter().map(|&i| eig.eigenvalues[i]).collect(), z)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Solves A z = mu M z for small dense symmetric A and definite M (Cholesky reduction);
/// ascending mu, M-orthonormal columns of z. The dense reference for small systems.
#[cfg(test)]
fn reduced_eigen(
    a: &DMatrix<f64>,
    m: &DMatrix<f64>,
) -> Result<(Vec<f64>, DMatrix<f64>), WheelError> {
    let chol = m.clone().cholesky().ok_or_else(|| {
        WheelError::Solver("projected mass is not definite (block rank lost)".into())
    })?;
    let l = chol.l();
    let linv = l
        .clone()
        .try_inverse()
        .ok_or_else(|| WheelError::Solver("projected mass factor is singular".into()))?;
    let c = &linv * a * linv.transpose();
    let c = (&c + c.transpose()) * 0.5;
    let eig = SymmetricEigen::new(c);
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let q = a.nrows();
    let mut z = DMatrix::<f64>::zeros(q, q);
    let lt_inv = linv.transpose();
    for (c, &k) in order.iter().enumerate() {
        let col = &lt_inv * eig.eigenvectors.column(k);
        z.set_column(c, &col);
    }
    Ok((order.iter().map(|&k| eig.eigenvalues[k]).collect(), z))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wheel::fe::assembly::assemble;
    use crate::wheel::fe::{Material, Mesh, Rect};

    /// Every eigenvalue below the limit, against a dense reduction of the same small system
    /// (Cholesky of M, symmetric eigen of L^-1 K L^-T): no mode may be missed.
    #[test]
    fn subspace_iteration_finds_every_mode_below_the_limit() {
        let rect = Rect {
            r_min: 0.1,
            r_max: 0.3,
            z_min: 0.0,
            z_max: 0.05,
        };
        let mesh = Mesh::structured(&[rect], [0.05, 0.025], &[], &[]);
        let material = Material {
            young_modulus: 2.1e11,
            poisson_ratio: 0.3,
            density: 7850.0,
        };
        let fixed = vec![false; 3 * mesh.nodes.len()];
        let sys = assemble(&mesh, 2, &material, &fixed, &[]);
        let n = sys.ndof;
        let dense = |a: &super::super::assembly::Csr| {
            let mut d = DMatrix::<f64>::zeros(n, n);
            for i in 0..n {
                for k in a.row_ptr[i]..a.row_ptr[i + 1] {
                    d[(i, a.col[k])] = a.val[k];
                }
            }
            d
        };
        let (k, m) = (dense(&sys.stiffness), dense(&sys.mass));
        let (reference, _) = reduced_eigen(&k, &m).expect("dense");
        let limit = reference[11] * 1.0001;
        let found = lowest_modes(&sys, limit, 1, -1e3).expect("subspace");
        assert_eq!(found.omega2.len(), 12);
        for (a, b) in found.omega2.iter().zip(&reference) {
            assert!((a - b).abs() <= 1e-8 * b.abs().max(1.0), "{a} vs {b}");
        }
        // M-orthonormal vectors.
        for (i, x) in found.vectors.iter().enumerate() {
            assert!((sys.mass.form(x, x) - 1.0).abs() < 1e-8);
            if i > 0 {
                assert!(sys.mass.form(x, &found.vectors[0]).abs() < 1e-8);
            }
        }
    }
}
