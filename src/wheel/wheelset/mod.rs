//! The wheelset: two built-in wheels on an elastic axle, for the n = 0 and n = 1 harmonics
//! (MODEL.md Sec 4, "Wheelset").
//!
//! A harmonic with n >= 2 puts no net force or moment on the hub ring (the ring's
//! cos(n theta) tractions sum to zero), so it does not move the axle and the wheel's modes
//! on its hub are the wheelset's. For n = 0 the hub ring's net axial force drives the
//! axle's extension; for n = 1 (cos member) its net vertical force and its moment in the
//! vertical plane drive the axle's bending in that plane. The wheel's bore is joined to the
//! axle as a rigid ring at the wheel seat centre: with (u, w, θ) the axle's axial
//! displacement, deflection and section rotation at the seat, a bore node at (r, z) moves
//!
//! ```text
//! n = 0:  U = 0,  W = ±u                          (the seat does not expand)
//! n = 1:  U = w ± θ (z − z_s),  V = −U,  W = ∓θ r  (a rigid ring translated and tilted)
//! ```
//!
//! (upper sign: the outer wheel, whose z runs along +x; lower: the inner wheel, mirrored;
//! z_s the seat centre). These constraints are imposed exactly on the wheels' FE matrices of
//! the harmonic, which are then assembled with the axle's beam matrices ([`axle`]) and
//! solved as one free-free (or, with bearing springs, supported) eigenproblem: the exact
//! limit of a Craig-Bampton reduction that keeps every fixed-interface mode. The modes are
//! mass-normalised over the whole wheelset; their shapes are returned on the outer wheel's
//! mesh, where the contact is. The n = 0 torsion (u_theta) of wheels and axle is left out: it
//! moves neither the contact laterally or vertically nor the faces normally.

pub mod axle;

use std::f64::consts::PI;

use crate::problem::axle::AxleInput;
use crate::wheel::fe::assembly::{assemble, Csr, System};
use crate::wheel::fe::{classify, eigen, FeMode, FeWheel};
use crate::wheel::WheelError;

use axle::{beam_triplets, AxleMesh, BeamMotion};

/// Where a wheel equation goes in the wheelset: its own unknown, or a combination of the
/// axle's seat unknowns (bore nodes), or nothing (a bore DOF held at zero).
#[derive(Debug, Clone)]
enum Target {
    Own(usize),
    Seat(Vec<(usize, f64)>),
}

/// The wheel's bore: its radius and the axial extent of its nodes, m.
#[derive(Debug, Clone, Copy)]
pub struct Bore {
    /// Bore radius (the wheel seat's radius), m.
    pub radius: f64,
    /// Smallest z of a bore node, m.
    pub z_min: f64,
    /// Largest z of a bore node, m.
    pub z_max: f64,
}

impl Bore {
    /// The bore of a mesh: the nodes on its smallest radius.
    pub fn of(wheel: &FeWheel) -> Option<Bore> {
        let nodes = &wheel.mesh.nodes;
        let radius = nodes.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
        let zs = nodes
            .iter()
            .filter(|p| (p[0] - radius).abs() < 1e-9)
            .map(|p| p[1]);
        let (z_min, z_max) = zs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), z| {
            (a.min(z), b.max(z))
        });
        (radius > 0.0 && z_max >= z_min).then_some(Bore {
            radius,
            z_min,
            z_max,
        })
    }

    /// Seat centre in the wheel's z, m.
    pub fn centre(&self) -> f64 {
        0.5 * (self.z_min + self.z_max)
    }
}

/// The wheelset's geometry along the axle: the seat's inner and outer ends and its centre
/// from the track centre, m.
fn seat_positions(axle: &AxleInput, bore: &Bore) -> (f64, f64, f64) {
    let flange_back = 0.5 * axle.back_to_back;
    (
        flange_back + bore.z_min,
        flange_back + bore.z_max,
        flange_back + bore.centre(),
    )
}

/// The axle alone (no wheels) as a free-free beam (or on its bearing springs): natural
/// frequencies up to `top_hz`, Hz, ascending, of its axial (`BeamMotion::Axial`) or bending
/// motion. The seat's extent and diameter come from `bore` and `axle.back_to_back`.
pub fn axle_frequencies(
    axle: &AxleInput,
    bore: &Bore,
    motion: BeamMotion,
    top_hz: f64,
) -> Result<Vec<f64>, WheelError> {
    let (seat_in, seat_out, _) = seat_positions(axle, bore);
    let mesh = AxleMesh::stepped(axle, (seat_in, seat_out), 2.0 * bore.radius, &[]);
    let ndof = motion.per_node() * mesh.x.len();
    let (kt, mt) = beam_triplets(&mesh, axle, motion);
    let sys = system(ndof, kt, mt);
    let pairs = solve(&sys, top_hz)?;
    Ok(pairs.omega2.iter().map(|w2| frequency_hz(*w2)).collect())
}

/// The wheelset's modes of harmonic `n` (0 or 1) up to `top_hz`, shapes on the outer
/// wheel's nodes (`outer`, with any added mass of patches). The inner wheel is the outer
/// one mirrored, without added mass. Rigid-body modes (0 Hz) only with
/// `axle.keep_rigid_body_modes`.
pub fn wheelset_modes(
    outer: &FeWheel,
    axle: &AxleInput,
    n: u32,
    top_hz: f64,
) -> Result<Vec<FeMode>, WheelError> {
    let motion = match n {
        0 => BeamMotion::Axial,
        1 => BeamMotion::Bending,
        _ => {
            return Err(WheelError::Input(format!(
                "the wheelset couples n = 0 and n = 1 only, not n = {n}"
            )))
        }
    };
    let bore = Bore::of(outer).ok_or_else(|| {
        WheelError::Input("the wheel section has no bore to join the axle".into())
    })?;
    let (seat_in, seat_out, seat_centre) = seat_positions(axle, &bore);
    let mesh = AxleMesh::stepped(
        axle,
        (seat_in, seat_out),
        2.0 * bore.radius,
        &[seat_centre, -seat_centre],
    );
    let per_node = motion.per_node();
    let beam_dof = per_node * mesh.x.len();
    let (mut kt, mut mt) = beam_triplets(&mesh, axle, motion);

    // Both wheels' matrices of harmonic n; the n = 0 torsion (every u_theta) left out.
    let nodes = &outer.mesh.nodes;
    let fixed: Vec<bool> = (0..3 * nodes.len())
        .map(|dof| n == 0 && dof % 3 == 1)
        .collect();
    let outer_sys = assemble(&outer.mesh, n, &outer.material, &fixed, &outer.node_mass);
    let inner_sys = assemble(&outer.mesh, n, &outer.material, &fixed, &[]);
    let mut next = beam_dof;
    let mut targets = Vec::with_capacity(2);
    for (sys, side) in [(&outer_sys, 1.0), (&inner_sys, -1.0)] {
        let seat = mesh.node_at(side * seat_centre);
        let mut target = vec![Target::Seat(Vec::new()); sys.ndof];
        for (dof, eq) in sys.equation.iter().enumerate() {
            let Some(e) = *eq else { continue };
            let [r, z] = nodes[dof / 3];
            target[e] = if (r - bore.radius).abs() < 1e-9 {
                Target::Seat(ring(
                    n,
                    dof % 3,
                    r,
                    z - bore.centre(),
                    side,
                    per_node * seat,
                ))
            } else {
                next += 1;
                Target::Own(next - 1)
            };
        }
        for (matrix, out) in [(&sys.stiffness, &mut kt), (&sys.mass, &mut mt)] {
            transform(matrix, &target, out);
        }
        targets.push(target);
    }
    let sys = system(next, kt, mt);
    let pairs = solve(&sys, top_hz)?;

    // Shapes on the outer wheel, in its own equation space (for the energy split) and per
    // node.
    let mut component = vec![0u8; outer_sys.ndof];
    for (dof, eq) in outer_sys.equation.iter().enumerate() {
        if let Some(e) = eq {
            component[*e] = (dof % 3) as u8;
        }
    }
    let mut modes: Vec<FeMode> = Vec::with_capacity(pairs.omega2.len());
    for (w2, x) in pairs.omega2.iter().zip(&pairs.vectors) {
        if frequency_hz(*w2) == 0.0 && !axle.keep_rigid_body_modes {
            continue;
        }
        let local: Vec<f64> = targets[0]
            .iter()
            .map(|t| match t {
                Target::Own(g) => x[*g],
                Target::Seat(terms) => terms.iter().map(|(g, c)| c * x[*g]).sum(),
            })
            .collect();
        let fractions = classify::energy_fractions(&outer_sys, &local, &component);
        let shape = (0..nodes.len())
            .map(|a| [0, 1, 2].map(|d| outer_sys.value(&local, 3 * a + d)))
            .collect();
        modes.push(FeMode {
            n,
            m: 0,
            frequency_hz: frequency_hz(*w2),
            family: classify::family(fractions),
            fractions,
            shape,
        });
    }
    classify::number_nodal_circles(&mut modes);
    Ok(modes)
}

/// The rigid-ring constraint of a bore DOF (component `d`: 0 U, 1 V, 2 W) at radius `r`,
/// axial offset `s` from the seat centre, on the side `side` (+1 outer, −1 inner, mirrored):
/// the axle unknowns (global index, coefficient). `seat` is the seat node's first DOF.
fn ring(n: u32, d: usize, r: f64, s: f64, side: f64, seat: usize) -> Vec<(usize, f64)> {
    let (w, theta) = (seat, seat + 1);
    match (n, d) {
        // n = 0: axial translation with the seat; no radial motion (torsion left out).
        (0, 2) => vec![(seat, side)],
        (0, _) => Vec::new(),
        // n = 1: the ring translated by w and tilted by θ (θ mirrored on the inner wheel).
        (_, 0) => vec![(w, 1.0), (theta, side * s)],
        (_, 1) => vec![(w, -1.0), (theta, -side * s)],
        _ => vec![(theta, -side * r)],
    }
}

/// Appends the triplets of `T^T A T` for the map `target` of A's equations.
fn transform(a: &Csr, target: &[Target], out: &mut Vec<(usize, usize, f64)>) {
    let terms = |t: &Target| -> Vec<(usize, f64)> {
        match t {
            Target::Own(g) => vec![(*g, 1.0)],
            Target::Seat(list) => list.clone(),
        }
    };
    let expanded: Vec<Vec<(usize, f64)>> = target.iter().map(terms).collect();
    for i in 0..a.n {
        for k in a.row_ptr[i]..a.row_ptr[i + 1] {
            let (j, v) = (a.col[k], a.val[k]);
            for &(gi, ci) in &expanded[i] {
                for &(gj, cj) in &expanded[j] {
                    out.push((gi, gj, ci * cj * v));
                }
            }
        }
    }
}

fn system(ndof: usize, kt: Vec<(usize, usize, f64)>, mt: Vec<(usize, usize, f64)>) -> System {
    System {
        ndof,
        equation: (0..ndof).map(Some).collect(),
        stiffness: Csr::from_triplets(ndof, kt),
        mass: Csr::from_triplets(ndof, mt),
    }
}

/// Shift of the shift-invert iteration, Hz: as for the free wheel's n <= 1 (rigid-body
/// modes at 0 Hz, `crate::wheel::fe::FeWheel::harmonic`).
const SHIFT_HZ: f64 = 200.0;

fn solve(sys: &System, top_hz: f64) -> Result<eigen::Eigenpairs, WheelError> {
    let limit = (2.0 * PI * top_hz).powi(2);
    let shift = -(2.0 * PI * SHIFT_HZ).powi(2);
    eigen::lowest_modes(sys, limit, 1, shift)
}

/// Natural frequency of an eigenvalue, Hz; a rigid-body mode's round-off (below 0.2 Hz:
/// 1e-6 of the shift) is exactly 0.
fn frequency_hz(omega2: f64) -> f64 {
    let floor = 1e-6 * (2.0 * PI * SHIFT_HZ).powi(2);
    if omega2 < floor {
        0.0
    } else {
        omega2.sqrt() / (2.0 * PI)
    }
}
