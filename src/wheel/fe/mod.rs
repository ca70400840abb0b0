//! Built-in modal solver for an axisymmetric wheel (MODEL.md Sec 4).
//!
//! The cross-section (a union of rectangles in the (r, z) half-plane) is meshed with 8-node
//! axisymmetric solid elements carrying a circumferential harmonic cos(n theta) /
//! sin(n theta) with 3 DOF per node (u_r, u_theta, u_z). Each harmonic n = 0..N is an
//! independent generalised eigenproblem K x = omega^2 M x (see [`eigen`]); its modes are
//! mass-normalised over the whole wheel. Only the symmetric set (u_r, u_z ~ cos(n theta)) is
//! solved: its modes have an antinode of the lateral and vertical displacement at theta = 0,
//! where the contact is; each sin partner (same frequency, node at the contact) is not
//! solved: where patches excite it, it is added from its cos member
//! ([`crate::wheel::WheelModel::with_partners`]).
//! Rotation (gyroscopic and centrifugal effects) is neglected.

pub mod assembly;
pub mod classify;
pub mod eigen;
pub mod element;
pub mod mesh;

pub use element::Material;
pub use mesh::{Mesh, Rect};

use std::f64::consts::PI;

use rayon::prelude::*;

use crate::wheel::{ModeFamily, WheelError};

/// How the bore of the hub is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HubBoundary {
    /// Every node on the bore radius fixed (wheel pressed on a rigid axle).
    Fixed,
    /// No constraint (free wheel, as in a free-free modal test).
    Free,
}

/// A meshed wheel ready to be solved.
#[derive(Debug, Clone)]
pub struct FeWheel {
    /// The mesh.
    pub mesh: Mesh,
    /// The material.
    pub material: Material,
    /// Bore condition.
    pub hub: HubBoundary,
    /// Lumped added mass per unit angle (kg/rad) on nodes, e.g. smeared piezo patches.
    pub node_mass: Vec<(usize, f64)>,
}

/// One computed mode: harmonic, frequency, family and nodal displacement amplitudes.
#[derive(Debug, Clone)]
pub struct FeMode {
    /// Nodal diameters n.
    pub n: u32,
    /// Nodal circles m (order within (n, family)).
    pub m: u32,
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Family from the kinetic-energy split.
    pub family: ModeFamily,
    /// Kinetic-energy fractions (u_r, u_theta, u_z).
    pub fractions: [f64; 3],
    /// Per node (U, V, W) at theta = 0 for U, W (and theta = pi/2n for V), 1/sqrt(kg).
    pub shape: Vec<[f64; 3]>,
}

impl FeWheel {
    /// DOF fixed for harmonic n: the bore (if fixed) and the axis conditions of a solid disc
    /// (u_r = u_theta = 0 for n = 0, u_z = 0 for n = 1, all for n >= 2).
    fn fixed(&self, n: u32) -> Vec<bool> {
        let nodes = &self.mesh.nodes;
        let mut fixed = vec![false; 3 * nodes.len()];
        let r_min = nodes.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
        for (a, p) in nodes.iter().enumerate() {
            if p[0] < 1e-9 {
                let dofs: &[usize] = match n {
                    0 => &[0, 1],
                    1 => &[2],
                    _ => &[0, 1, 2],
                };
                dofs.iter().for_each(|&d| fixed[3 * a + d] = true);
            } else if self.hub == HubBoundary::Fixed && (p[0] - r_min).abs() < 1e-9 {
                (0..3).for_each(|d| fixed[3 * a + d] = true);
            }
        }
        fixed
    }

    /// Modes of harmonic `n` up to `top_hz` (at least `min_count`).
    pub fn harmonic(
        &self,
        n: u32,
        top_hz: f64,
        min_count: usize,
    ) -> Result<Vec<FeMode>, WheelError> {
        let fixed = self.fixed(n);
        let sys = assembly::assemble(&self.mesh, n, &self.material, &fixed, &self.node_mass);
        let mut component = vec![0u8; sys.ndof];
        for (dof, eq) in sys.equation.iter().enumerate() {
            if let Some(e) = eq {
                component[*e] = (dof % 3) as u8;
            }
        }
        let limit = (2.0 * PI * top_hz).powi(2);
        // The shift makes K - shift M definite. A free wheel's n = 0, 1 harmonics have
        // rigid-body modes at omega = 0: shift-invert amplifies them by 1/|shift| against
        // 1/omega^2, and with |shift| of a 10 Hz mode a random start block collapses onto
        // them before the elastic modes up to the band top separate (the block loses rank);
        // a 200 Hz shift keeps the amplification within the iteration's dynamic range.
        let shift_hz: f64 = if self.hub == HubBoundary::Free && n <= 1 {
            200.0
        } else {
            10.0
        };
        let shift = -(2.0 * PI * shift_hz).powi(2);
        let pairs = eigen::lowest_modes(&sys, limit, min_count, shift)?;
        let mut modes: Vec<FeMode> = Vec::with_capacity(pairs.omega2.len());
        for (w2, x) in pairs.omega2.iter().zip(&pairs.vectors) {
            let fractions = classify::energy_fractions(&sys, x, &component);
            let shape = (0..self.mesh.nodes.len())
                .map(|a| [0, 1, 2].map(|d| sys.value(x, 3 * a + d)))
                .collect();
            modes.push(FeMode {
                n,
                m: 0,
                frequency_hz: w2.max(0.0).sqrt() / (2.0 * PI),
                family: classify::family(fractions),
                fractions,
                shape,
            });
        }
        classify::number_nodal_circles(&mut modes);
        Ok(modes)
    }

    /// Modes of every harmonic n = 0..=max_harmonic up to `top_hz`; stops at the first
    /// harmonic (n >= 2) with no mode below `top_hz` (frequencies rise with n). Harmonics are
    /// independent and solved in parallel, a batch of one per thread at a time.
    pub fn solve(&self, top_hz: f64, max_harmonic: u32) -> Result<Vec<FeMode>, WheelError> {
        self.solve_from(0, top_hz, max_harmonic)
    }

    /// As [`FeWheel::solve`], from harmonic `first` on (e.g. 2, where the wheelset supplies
    /// n = 0, 1).
    pub fn solve_from(
        &self,
        first: u32,
        top_hz: f64,
        max_harmonic: u32,
    ) -> Result<Vec<FeMode>, WheelError> {
        let batch = rayon::current_num_threads().max(1) as u32;
        let mut all = Vec::new();
        let mut start = first;
        'batches: while start <= max_harmonic {
            let end = (start + batch - 1).min(max_harmonic);
            let solved: Vec<Result<Vec<FeMode>, WheelError>> = (start..=end)
                .into_par_iter()
                .map(|n| self.harmonic(n, top_hz, 1))
                .collect();
            for (n, modes) in (start..=end).zip(solved) {
                let below: Vec<FeMode> = modes?
                    .into_iter()
                    .filter(|m| m.frequency_hz <= top_hz)
                    .collect();
                if below.is_empty() && n >= 2 {
                    break 'batches;
                }
                all.extend(below);
            }
            start = end + 1;
        }
        all.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
        Ok(all)
    }
}
