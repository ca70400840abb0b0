//! The rail as a Timoshenko beam on discrete supports, solved in the frequency domain.
//!
//! **Elements.** Two-node Timoshenko elements with linear interpolation of displacement and
//! section rotation, one-point (reduced) integration of the shear energy (no shear locking)
//! and consistent mass. Per unit length the energies are
//! `½ EI θ'² + ½ κGA (w' − θ)²` and `½ ρA ẇ² + ½ ρI θ̇²`; the steel's loss factor η makes
//! the stiffness K (1 + iη). The element length gives at least `elements_per_wavelength`
//! elements per shortest free wave at the top frequency (Timoshenko bending, both branches,
//! and for the lateral model St Venant torsion).
//!
//! **Vertical** (nodal DOF w, θ): bending about I_y; supports act on w.
//!
//! **Lateral** (nodal DOF u, ψ, φ): lateral bending about I_z of the shear-centre line
//! (displacement u, rotation ψ) coupled with St Venant torsion φ (rigid cross-section,
//! warping neglected). The centroid sits d = h_c − h_sc above the shear centre, so the
//! kinetic energy is `½ ρA (u̇ + d φ̇)² + ½ ρ I_c φ̇²` (I_c polar about the centroid). The
//! lateral pad acts at the underside of the foot, `u_foot = u − h_sc φ`; the roll pad
//! stiffness K_pr acts on φ; the contact force acts at the running surface,
//! `u_head = u + (h − h_sc) φ`. This is the simplest model that gives the paper's rotational
//! pad (Table 6) its role: at the head, roll on the pad is as compliant as lateral
//! translation. Cross-section deformation (web bending, the paper's three-beam model,
//! important above about 1.5-2 kHz) is not modelled.
//!
//! **Solution.** Vertical and lateral are independent (the section is taken as symmetric
//! about its vertical axis; the small coupling through the contact angle is neglected).
//! Nodes are kept at every support and mid-span (key nodes, L/2 apart); the mesh inside each
//! half bay is condensed per frequency (exact static condensation, i.e. Gaussian elimination
//! ordered along the rail). `near_bays` bays either side of the contact are kept as key
//! nodes; beyond them each side is a chain of `2^doublings` further bays condensed by cyclic
//! doubling with a free far end (256 bays = 154 m by default: at the rail's least decay rate
//! (~0.1-0.3 dB/m near the pinned-pinned frequency) the echo from the far end is down by more
//! than 30 dB). Solving the key-node chain (block Thomas) gives the response at every key
//! node to a unit force at the contact.

use nalgebra::Complex;

use super::blocks::{Block, NodeVector, TridiagonalWorkspace, TwoPort};
use super::section::{RailMaterial, RailSection};
use super::supports::{LateralSupport, SupportDamping, VerticalSupport};
use super::TrackError;
pub use crate::problem::track::ContactPosition;
use crate::problem::track::TrackInput;

/// Per frequency, the row-major point matrix of several loads at the contact
/// ([`RailFe::solve_loads`]).
pub type PointMatrices = Vec<Vec<Complex<f64>>>;

/// Mesh and extent of the FE model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MeshSettings {
    /// Least number of elements per shortest free wavelength at the top frequency.
    /// Default 40 ([`crate::problem::track::TrackFeSettings::elements_per_wavelength`]).
    pub elements_per_wavelength: f64,
    /// Bays either side of the contact kept explicitly (their key nodes are output).
    pub near_bays: usize,
    /// Each side continues with 2^doublings bays (condensed).
    pub doublings: usize,
}

impl Default for MeshSettings {
    fn default() -> Self {
        Self {
            elements_per_wavelength: 40.0,
            near_bays: 20,
            doublings: 8,
        }
    }
}

/// Which direction of the rail is modelled, with its supports.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Direction {
    /// Vertical bending on vertical supports.
    Vertical(VerticalSupport),
    /// Lateral bending and torsion on lateral and roll supports.
    Lateral(LateralSupport),
}

/// A rail FE model for one direction.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct RailFe {
    /// Rail cross-section.
    pub section: RailSection,
    /// Rail steel.
    pub material: RailMaterial,
    /// Direction and supports.
    pub direction: Direction,
    /// Sleeper spacing L, m.
    pub sleeper_spacing: f64,
    /// Contact position.
    pub contact: ContactPosition,
    /// Mesh and extent.
    pub mesh: MeshSettings,
    /// Elements per half bay (derived from the top frequency).
    pub elements_per_half_bay: usize,
    /// Smear the supports into a continuous foundation (support stiffness / L per metre):
    /// the beam-on-Winkler-foundation check (tests only; the track is discretely supported).
    pub smeared: bool,
    /// How the support damping acts (viscous by default, as in the paper).
    pub damping: SupportDamping,
}

/// Response of the rail to a unit force at the contact, at the key nodes on one side.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct FeResponse {
    /// Frequencies, Hz.
    pub frequencies: Vec<f64>,
    /// Distances of the key nodes from the contact, m (0, L/2, L, ...).
    pub distances: Vec<f64>,
    /// `values[i][j]`: receptance at distance `distances[j]` at `frequencies[i]`, m/N (the
    /// vertical displacement, or the lateral displacement of the running surface).
    pub values: Vec<Vec<Complex<f64>>>,
}

impl FeResponse {
    /// Point receptance at the contact over frequency, m/N.
    pub fn point(&self) -> Vec<Complex<f64>> {
        self.values.iter().map(|row| row[0]).collect()
    }

    /// Transfer receptance from the contact to the key node nearest `distance` (m, either
    /// side: the model is symmetric), with the distance actually used.
    pub fn transfer(&self, distance: f64) -> (f64, Vec<Complex<f64>>) {
        let j = crate::numerics::nearest_index(&self.distances, distance.abs());
        (
            self.distances[j],
            self.values.iter().map(|row| row[j]).collect(),
        )
    }
}

/// Largest real free wavenumber of a Timoshenko beam at `omega`, rad/m: the larger root k²
/// of `k⁴ − ω²(ρ/E + ρ/κG) k² + ρ²ω⁴/(EκG) − ρAω²/(EI) = 0` (Timoshenko 1921).
pub fn timoshenko_wavenumber(
    material: &RailMaterial,
    area: f64,
    second_moment: f64,
    shear_coefficient: f64,
    omega: f64,
) -> f64 {
    let rho = material.density;
    let e = material.young_modulus;
    let kg = shear_coefficient * material.shear_modulus();
    let w2 = omega * omega;
    let b = w2 * (rho / e + rho / kg);
    let c = rho * rho * w2 * w2 / (e * kg) - rho * area * w2 / (e * second_moment);
    ((b + (b * b - 4.0 * c).max(0.0).sqrt()) / 2.0).sqrt()
}

/// First pinned-pinned frequency of a span L of Timoshenko beam, Hz: the lower root ω² of
/// the dispersion relation with k = π/L (simply supported span; Timoshenko 1921; for rails
/// Thompson 2009 Sec 3.4). The rail's pinned-pinned resonance lies close to this value.
pub fn pinned_pinned_frequency(
    material: &RailMaterial,
    area: f64,
    second_moment: f64,
    shear_coefficient: f64,
    span: f64,
) -> f64 {
    let rho = material.density;
    let e = material.young_modulus;
    let kg = shear_coefficient * material.shear_modulus();
    let k = std::f64::consts::PI / span;
    let a = rho * rho * second_moment / kg;
    let b = -(rho * area + rho * second_moment * k * k + rho * e * second_moment * k * k / kg);
    let c = e * second_moment * k.powi(4);
    let w2 = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    w2.sqrt() / (2.0 * std::f64::consts::PI)
}

impl RailFe {
    /// A model meshed for frequencies up to `top_frequency_hz`.
    pub fn new(
        section: RailSection,
        material: RailMaterial,
        direction: Direction,
        sleeper_spacing: f64,
        contact: ContactPosition,
        mesh: MeshSettings,
        top_frequency_hz: f64,
    ) -> Self {
        let omega = 2.0 * std::f64::consts::PI * top_frequency_hz;
        let mut k = match direction {
            Direction::Vertical(_) => timoshenko_wavenumber(
                &material,
                section.area,
                section.second_moment_vertical,
                section.shear_coefficient_vertical,
                omega,
            ),
            Direction::Lateral(_) => timoshenko_wavenumber(
                &material,
                section.area,
                section.second_moment_lateral,
                section.shear_coefficient_lateral,
                omega,
            ),
        };
        if let Direction::Lateral(_) = direction {
            let torsion = omega
                * (material.density * section.polar_moment_about_shear_centre()
                    / (material.shear_modulus() * section.torsion_constant))
                    .sqrt();
            k = k.max(torsion);
        }
        let wavelength = 2.0 * std::f64::consts::PI / k;
        let per_half = (0.5 * sleeper_spacing * mesh.elements_per_wavelength / wavelength).ceil();
        let elements_per_half_bay = (per_half as usize).clamp(4, 4000);
        Self {
            section,
            material,
            direction,
            sleeper_spacing,
            contact,
            mesh,
            elements_per_half_bay,
            smeared: false,
            damping: SupportDamping::Viscous,
        }
    }

    /// The FE of one direction of the `[track]` input, meshed for `top_frequency_hz`: its
    /// rail section (an unknown built-in name is an error), steel, sleeper spacing, contact
    /// position, mesh settings and support damping.
    pub fn from_input(
        input: &TrackInput,
        direction: Direction,
        top_frequency_hz: f64,
    ) -> Result<RailFe, TrackError> {
        let mut fe = RailFe::new(
            RailSection::from_input(input)?,
            input.material,
            direction,
            input.sleeper_spacing,
            input.contact_position,
            MeshSettings {
                elements_per_wavelength: input.model.elements_per_wavelength,
                near_bays: input.model.near_bays,
                doublings: input.model.doublings,
            },
            top_frequency_hz,
        );
        fe.damping = input.support_damping;
        Ok(fe)
    }

    /// Element length, m.
    pub fn element_length(&self) -> f64 {
        0.5 * self.sleeper_spacing / self.elements_per_half_bay as f64
    }

    /// Transfer receptance from the contact to the key node (whole or half bay from the
    /// contact) nearest `distance` (m) along the rail, at `frequencies` (Hz): the distance
    /// used and the receptance (m/N). For a rail actuator away from the contact.
    pub fn transfer_receptance(
        &self,
        frequencies: &[f64],
        distance: f64,
    ) -> Result<(f64, super::Receptance), TrackError> {
        let response = self.solve(frequencies)?;
        let (used, values) = response.transfer(distance);
        Ok((
            used,
            super::Receptance {
                frequencies: frequencies.to_vec(),
                values,
            },
        ))
    }

    /// Receptances at the key nodes for a unit force at the contact, at `frequencies` (Hz).
    pub fn solve(&self, frequencies: &[f64]) -> Result<FeResponse, TrackError> {
        match self.direction {
            Direction::Vertical(s) => self.solve_generic::<2>(frequencies, |omega| {
                let mut b = Block::<2>::zeros();
                b[(0, 0)] = s.dynamic_stiffness(omega, self.damping.damping_omega(omega));
                b
            }),
            Direction::Lateral(s) => {
                let hsc = self.section.shear_centre_height;
                self.solve_generic::<3>(frequencies, |omega| {
                    let wd = self.damping.damping_omega(omega);
                    let k = s.dynamic_stiffness(omega, wd);
                    let a = [1.0, 0.0, -hsc];
                    let mut b = Block::<3>::zeros();
                    for i in 0..3 {
                        for j in 0..3 {
                            b[(i, j)] = k * (a[i] * a[j]);
                        }
                    }
                    b[(2, 2)] += s.rotational_stiffness(wd);
                    b
                })
            }
        }
    }

    /// The support's dynamic stiffness block at `omega` (rad/s), as [`RailFe::solve`] uses it
    /// (the pad on the foot and the roll pad for the lateral model).
    pub(super) fn support_block<const N: usize>(&self, omega: f64) -> Block<N> {
        let wd = self.damping.damping_omega(omega);
        let mut b = Block::<N>::zeros();
        match self.direction {
            Direction::Vertical(s) => b[(0, 0)] = s.dynamic_stiffness(omega, wd),
            Direction::Lateral(s) if N == 3 => {
                let k = s.dynamic_stiffness(omega, wd);
                let a = [1.0, 0.0, -self.section.shear_centre_height];
                for i in 0..3 {
                    for j in 0..3 {
                        b[(i, j)] = k * (a[i] * a[j]);
                    }
                }
                b[(2, 2)] += s.rotational_stiffness(wd);
            }
            Direction::Lateral(_) => {}
        }
        b
    }

    /// The load (and output) vector of a force at the running surface.
    pub(super) fn load_vector<const N: usize>(&self) -> NodeVector<N> {
        let mut v = NodeVector::<N>::zeros();
        v[0] = Complex::new(1.0, 0.0);
        if N == 3 {
            v[2] = Complex::new(self.section.height - self.section.shear_centre_height, 0.0);
        }
        v
    }

    /// Real stiffness and mass blocks of one element, `[aa, ab, ba, bb]`.
    fn element_blocks<const N: usize>(&self) -> ([Block<N>; 4], [Block<N>; 4]) {
        self.element_blocks_of_length::<N>(self.element_length())
    }

    /// Real stiffness and mass blocks of one element of length `h` (m), `[aa, ab, ba, bb]`
    /// (for meshes whose segments are not half bays: [`super::transfer`]).
    pub(super) fn element_blocks_of_length<const N: usize>(
        &self,
        h: f64,
    ) -> ([Block<N>; 4], [Block<N>; 4]) {
        let m = &self.material;
        let s = &self.section;
        let (i_bend, kappa) = if N == 2 {
            (s.second_moment_vertical, s.shear_coefficient_vertical)
        } else {
            (s.second_moment_lateral, s.shear_coefficient_lateral)
        };
        let ei = m.young_modulus * i_bend;
        let kga = kappa * m.shear_modulus() * s.area;
        let n2 = 2 * N;
        let mut kk = vec![vec![0.0; n2]; n2];
        let mut mm = vec![vec![0.0; n2]; n2];
        // DOF indices: w/u = 0, theta/psi = 1, phi = 2 (lateral), second node + N.
        let (w1, t1, w2, t2) = (0, 1, N, N + 1);
        kk[t1][t1] += ei / h;
        kk[t2][t2] += ei / h;
        kk[t1][t2] -= ei / h;
        kk[t2][t1] -= ei / h;
        let bvec = [(w1, -1.0 / h), (t1, -0.5), (w2, 1.0 / h), (t2, -0.5)];
        for &(i, bi) in &bvec {
            for &(j, bj) in &bvec {
                kk[i][j] += kga * h * bi * bj;
            }
        }
        let consistent = |mm: &mut Vec<Vec<f64>>, i1: usize, j1: usize, value: f64| {
            let (i2, j2) = (i1 + N, j1 + N);
            let f = value * h / 6.0;
            mm[i1][j1] += 2.0 * f;
            mm[i2][j2] += 2.0 * f;
            mm[i1][j2] += f;
            mm[i2][j1] += f;
        };
        let rho = m.density;
        consistent(&mut mm, 0, 0, rho * s.area);
        consistent(&mut mm, 1, 1, rho * i_bend);
        if N == 3 {
            let gj = m.shear_modulus() * s.torsion_constant;
            let (p1, p2) = (2, N + 2);
            kk[p1][p1] += gj / h;
            kk[p2][p2] += gj / h;
            kk[p1][p2] -= gj / h;
            kk[p2][p1] -= gj / h;
            let d = s.centroid_height - s.shear_centre_height;
            consistent(&mut mm, 0, 2, rho * s.area * d);
            consistent(&mut mm, 2, 0, rho * s.area * d);
            consistent(&mut mm, 2, 2, rho * s.polar_moment_about_shear_centre());
        }
        let split = |full: &Vec<Vec<f64>>| {
            let mut out = [Block::<N>::zeros(); 4];
            for i in 0..N {
                for j in 0..N {
                    out[0][(i, j)] = Complex::new(full[i][j], 0.0);
                    out[1][(i, j)] = Complex::new(full[i][j + N], 0.0);
                    out[2][(i, j)] = Complex::new(full[i + N][j], 0.0);
                    out[3][(i, j)] = Complex::new(full[i + N][j + N], 0.0);
                }
            }
            out
        };
        (split(&kk), split(&mm))
    }

    fn solve_generic<const N: usize>(
        &self,
        frequencies: &[f64],
        support: impl Fn(f64) -> Block<N>,
    ) -> Result<FeResponse, TrackError> {
        let load = self.load_vector::<N>();
        self.solve_loads(frequencies, support, &[load])
            .map(|(response, _)| response)
    }

    /// The key-node response to the first of `loads` (each a load vector at the contact node,
    /// also its output vector), and, when there are several, the point matrix
    /// `P_ij = loads[i] · K⁻¹ loads[j]` at the contact per frequency (row-major, one solve
    /// per load; reciprocity makes it symmetric, which [`super::cross`] checks).
    pub(super) fn solve_loads<const N: usize>(
        &self,
        frequencies: &[f64],
        support: impl Fn(f64) -> Block<N>,
        loads: &[NodeVector<N>],
    ) -> Result<(FeResponse, PointMatrices), TrackError> {
        let (kb, mb) = self.element_blocks::<N>();
        let load = loads[0];
        let parity = match self.contact {
            ContactPosition::Midspan => 1,
            ContactPosition::AboveSleeper | ContactPosition::BayAverage => 0,
        };
        // Key nodes j = -m..=m, index j + m; supports where j + parity is even; the end
        // nodes are supports.
        let m = 2 * self.mesh.near_bays.max(1) + parity;
        let nodes = 2 * m + 1;
        let is_support = |index: usize| (index + parity).is_multiple_of(2);
        let mut ws = TridiagonalWorkspace::<N>::new(nodes);
        let stiff = Complex::new(1.0, self.material.loss_factor);
        let mut values = Vec::with_capacity(frequencies.len());
        let mut points = Vec::new();
        for &f in frequencies {
            let omega = 2.0 * std::f64::consts::PI * f;
            let singular = |_| TrackError::Singular { frequency_hz: f };
            let w2 = omega * omega;
            let ks = support(omega);
            let mut el = TwoPort::<N> {
                a: kb[0] * stiff - mb[0] * Complex::new(w2, 0.0),
                b: kb[1] * stiff - mb[1] * Complex::new(w2, 0.0),
                c: kb[2] * stiff - mb[2] * Complex::new(w2, 0.0),
                d: kb[3] * stiff - mb[3] * Complex::new(w2, 0.0),
            };
            if self.smeared {
                // Consistent foundation matrix (h/6) [2 1; 1 2] per DOF pair.
                let per_length = ks / Complex::new(self.sleeper_spacing, 0.0);
                let h = Complex::new(self.element_length(), 0.0);
                let third = per_length * h / Complex::new(3.0, 0.0);
                let sixth = per_length * h / Complex::new(6.0, 0.0);
                el.a += third;
                el.d += third;
                el.b += sixth;
                el.c += sixth;
            }
            let ks = if self.smeared {
                Block::<N>::zeros()
            } else {
                ks
            };
            let half = el.chain(self.elements_per_half_bay).map_err(singular)?;
            let bay = half.then(&half, &Block::<N>::zeros()).map_err(singular)?;
            let (k_left, k_right) = bay
                .end_stiffnesses(&ks, self.mesh.doublings)
                .map_err(singular)?;
            let diag = |i: usize| {
                let mut dblk = if i == 0 { k_left } else { half.d };
                dblk += if i == nodes - 1 { k_right } else { half.a };
                // Key node index i corresponds to j = i - m; supports at j + parity even.
                if is_support(i + m) {
                    dblk += ks;
                }
                dblk
            };
            ws.solve(diag, &half.b, &half.c, m, &load)
                .map_err(singular)?;
            let row: Vec<Complex<f64>> = (m..nodes).map(|i| load.dot(&ws.x[i])).collect();
            values.push(row);
            if loads.len() > 1 {
                let mut matrix = vec![Complex::new(0.0, 0.0); loads.len() * loads.len()];
                for (j, lj) in loads.iter().enumerate() {
                    if j > 0 {
                        ws.solve(diag, &half.b, &half.c, m, lj).map_err(singular)?;
                    }
                    for (i, li) in loads.iter().enumerate() {
                        matrix[i * loads.len() + j] = li.dot(&ws.x[m]);
                    }
                }
                points.push(matrix);
            }
        }
        let distances = (0..=m)
            .map(|j| j as f64 * 0.5 * self.sleeper_spacing)
            .collect();
        Ok((
            FeResponse {
                frequencies: frequencies.to_vec(),
                distances,
                values,
            },
            points,
        ))
    }
}
