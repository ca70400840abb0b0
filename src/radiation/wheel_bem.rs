//! The far field of the real, unbaffled wheel per mode, by axisymmetric boundary elements
//! ([`super::bem`]): both faces, the tread, the flange and the bore radiate, and the flow
//! round the rim short-circuits the two faces where the wavelength exceeds the wheel.
//!
//! # Mapping to the boundary-element problem
//!
//! The wheel-centre coordinates of the pass-by are x along the track, y along the wheel axis
//! towards the field side (the receiver's side) and z up; a mode's angle φ is measured from
//! the contact point (straight down, −z) towards +x. The boundary-element body is the
//! cross-section's outer boundary ([`WheelBoundary`]) revolved about its z axis, with
//!
//! ```text
//! BEM z  = wheel y  = FE z − face_z        (the field-side face plane at the origin, as in
//!                                           the baffled model)
//! polar angle θ = acos(e_y),   azimuth φ_r = atan2(e_x, −e_z)
//! ```
//!
//! (the BEM's (x, y, z) ↔ the wheel's (−z, x, y) is a mirror image; the cos(nφ) problem is
//! symmetric under it, so the far field is the same). A mode with the FE displacement
//! (U_r, U_z)(r, z) cos(nφ) per unit modal coordinate moves with the velocity of that shape
//! per unit modal velocity q̇ and radiates `F(θ) cos(nφ) e^{−ikR}/R` per unit q̇
//! ([`BemOperator::far_field`]); with q̈ = iω q̇ (time dependence e^{+iωt}) the coefficient per
//! unit modal acceleration is
//!
//! ```text
//! coefficient = F(θ) / (iω) · cos(nφ_r)         (cos member)
//! coefficient = F(θ) / (iω) · (−sin(nφ_r))      (sin partner: φ' = −φ, as BaffledFarField)
//! ```
//!
//! # Tables and interpolation
//!
//! For every n present, one operator per grid frequency, all modes of that n solved at once
//! (one factorisation, one right-hand side per mode; a sin partner reuses its cos member's
//! solution), operators in parallel (rayon) and collected in a fixed order, so the tables do
//! not depend on the thread count. Per mode the table holds F(f_j, θ_k) per unit modal
//! velocity on `polar_points` angles 0..180° and a logarithmic frequency grid
//!
//! ```text
//! f_lo(n) = max(50 Hz, ½ · lowest natural frequency of order n),  f_hi = max_frequency_hz,
//! f_j = f_lo (f_hi/f_lo)^{j/J},  J = ⌈per_octave · log₂(f_hi/f_lo)⌉,
//! ```
//!
//! interpolated linearly in log f and in θ (complex values). Why this grid: the modes of
//! order n respond resonantly at and above their natural frequencies; an octave below the
//! lowest of them the response is stiffness-controlled and the table's low-frequency law
//! takes over; 50 Hz is the bottom of the analysis band. Below f_lo the coefficient per unit
//! acceleration follows the power law (f/f_lo)^p with the directivity of f_lo: the far field
//! of an order-n source of finite size falls as (ka)^n per unit acceleration when its normal
//! velocity has a net n-th moment (in-plane, radial motion of tread and bore) and as
//! (ka)^{n+1} when the moment cancels (axial motion of the two faces: a dipole of order n),
//! so p is fitted to the far-field power at the two lowest grid points, W ∝ f^{2p}, and
//! clamped to [n, n + 1]. The ratio to the baffled model is not used there: the baffled
//! model is zero behind the face, the unbaffled field is not.
//!
//! Above `max_frequency_hz` (default 5 kHz: the 920 mm wheel's ka > 40, where the field-side
//! face dominates the field in front of the wheel and the operators become expensive) the
//! coefficient is the baffled face model's ([`BaffledFarField`], given at construction).
//! Modes of an order n whose lowest natural frequency lies above `max_frequency_hz` have no
//! table: they radiate below it only as forced, non-resonant response, and use the baffled
//! model throughout.
//!
//! # The boundary polyline
//!
//! Every polyline node is an element node of the BEM, and the FE boundary (corner and
//! mid-side nodes, 5 mm apart on the 10 mm mesh) would give about 280 elements where the
//! acoustics needs about 150. The boundary is therefore resampled per frequency: each
//! straight side of the section is cut into equal pieces no longer than
//! min(λ / `elements_per_wavelength`, two FE edges), the corners kept, and the displacement at
//! each new node is the FE field itself (the element's quadratic interpolation along the
//! edge), so the BEM's linear velocity between nodes samples the exact FE surface motion.
//! Two FE edges (20 mm on the 10 mm mesh) are ≥ 10 points per web bending wavelength of the
//! modes below 5 kHz. The BEM then refines further for the thin web (2 elements per
//! thickness by default, [`WheelBemSettings::elements_per_thickness`]). A section that touches the axis
//! (a solid disc) becomes an axis-to-axis curve.
//!
//! # Far field
//!
//! The far field of every mode on the polar grid is evaluated from the BEM solution with the
//! closed form of [`super::bem`] (Jacobi–Anger), `F(θ) = (iⁿ/2) ∫_Γ e^{ikz' cos θ} [iωρ V_ν
//! J_n(a) + ik P (ν_z cos θ J_n(a) − i ν_r sin θ J_n'(a))] r' ds`, a = k r' sin θ, 3 Gauss
//! points per element as in the BEM; the row of each angle is built once and applied to
//! every mode (the same numbers as [`BemOperator::far_field`], tested to 1e-10).

use std::collections::BTreeMap;
use std::f64::consts::PI;

use num_complex::Complex64;
use rayon::prelude::*;

use super::bem::{BemError, BemOperator, BemSettings, Element, Profile};
use super::far_field::bessel_j_orders;
use super::{Air, BaffledFarField, ModalFarField, RadiationError};
use crate::wheel::boundary::WheelBoundary;
use crate::wheel::{PairMember, WheelMode};

/// Lowest grid frequency of any order, Hz: the bottom of the analysis band.
const LOWEST_GRID_HZ: f64 = 50.0;

/// The grid of order n starts at this fraction of its lowest natural frequency (an octave
/// below it).
const LOWER_LIMIT_FRACTION: f64 = 0.5;

/// The resampled polyline's pieces are at most this many FE boundary edges long (module doc).
const MAX_PIECE_EDGES: f64 = 2.0;

/// Gauss–Legendre points and weights on [−1, 1], 3 points (the BEM's far-field rule).
const GAUSS3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

/// Settings of the boundary-element far field.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WheelBemSettings {
    /// Top of the boundary-element tables, Hz; above it the baffled face model is used.
    /// Default 5000 Hz: there ka ≈ 42 for the 920 mm wheel (flange tip 0.488 m), the
    /// field-side face dominates the field in front of the wheel, and the operators' cost
    /// grows with f².
    pub max_frequency_hz: f64,
    /// Grid frequencies per octave. Default 3 (third octaves).
    pub per_octave: usize,
    /// Polar angles of the tables, evenly from 0 to 180°. Default 37 (5° steps).
    pub polar_points: usize,
    /// Boundary elements per acoustic wavelength ([`BemSettings::elements_per_wavelength`]).
    /// Default 8 (the BEM's default: power identity within ≈ 2 % on a wheel section).
    pub elements_per_wavelength: f64,
    /// Boundary elements across the local thickness of the section
    /// ([`BemSettings::elements_per_thickness`]). Default 2 (the BEM's own default is 4):
    /// on the case-study section (25 mm web) 4 per thickness takes 184 elements at 0.2–1 kHz
    /// where the acoustics needs 73, and costs 3–6 times as much per operator, for a
    /// radiation ratio of the (2,0) shape that differs by 0.3–0.7 % (σ = 1.1875 with 2,
    /// 1.1914 with 4 at 1 kHz; 1.3325 and 1.3273 at 2.5 kHz).
    pub elements_per_thickness: Option<f64>,
}

impl Default for WheelBemSettings {
    fn default() -> Self {
        Self {
            max_frequency_hz: 5000.0,
            per_octave: 3,
            polar_points: 37,
            elements_per_wavelength: 8.0,
            elements_per_thickness: Some(2.0),
        }
    }
}

/// One mode's table.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct ModeTable {
    /// Grid frequencies, Hz, increasing.
    frequencies: Vec<f64>,
    /// F(f_j, θ_k) per unit modal velocity, Pa m s/(m √kg), at `j * polar + k`.
    values: Vec<Complex64>,
    /// Surface power `½ c_n Re ∫ P V_ν* dS` per unit modal velocity amplitude at each grid
    /// frequency, W s²/(kg m²).
    power_surface: Vec<f64>,
    /// The same from the far field, `c_n/(2ρc) ∫ |F|² sin θ dθ`.
    power_far_field: Vec<f64>,
    /// Exponent p of the per-acceleration coefficient below the grid, ∝ f^p.
    low_exponent: f64,
    /// Upper bound of |coefficient| over the table's range and below it.
    bound: f64,
}

/// One mode of the model.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct ModeEntry {
    nodal_diameters: u32,
    member: PairMember,
    /// Index into the tables (`None`: baffled model at every frequency).
    table: Option<usize>,
}

/// Far-field coefficients of the unbaffled wheel's modes by boundary elements below
/// `max_frequency_hz`, the baffled face model above it (module doc): per unit modal
/// acceleration, the pressure far away is `coefficient · e^{−ikR}/R`.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct WheelBemFarField {
    air: Air,
    settings: WheelBemSettings,
    modes: Vec<ModeEntry>,
    tables: Vec<ModeTable>,
    fallback: BaffledFarField,
}

/// The straight-sided resampled boundary at one frequency: nodes (r, z) with z from the
/// face plane, and for each node the FE position along the loop (edge, local coordinate).
struct Resampled {
    nodes: Vec<[f64; 2]>,
    at: Vec<(usize, f64)>,
    /// Whether the curve runs from the axis to the axis (a section touching r = 0).
    axis_to_axis: bool,
}

/// The boundary's loop resampled into straight pieces no longer than `max_piece` (m).
fn resample(boundary: &WheelBoundary, max_piece: f64) -> Resampled {
    let n = boundary.nodes.len();
    let edges = boundary.edges();
    let corner = |k: usize| boundary.nodes[(2 * k) % n];
    let direction = |k: usize| {
        let (a, b) = (corner(k), corner(k + 1));
        let l = (b[0] - a[0]).hypot(b[1] - a[1]);
        [(b[0] - a[0]) / l, (b[1] - a[1]) / l]
    };
    let turns = |k: usize| {
        // Corner k is a vertex of the section if the edges before and after it are not
        // collinear.
        let (d0, d1) = (direction((k + edges - 1) % edges), direction(k));
        (d0[0] * d1[1] - d0[1] * d1[0]).abs() > 1e-9 || d0[0] * d1[0] + d0[1] * d1[1] < 0.0
    };
    // Start the walk on a vertex, so that every run of collinear edges is whole.
    let first = (0..edges).find(|&k| turns(k)).unwrap_or(0);
    let mut nodes = Vec::new();
    let mut at = Vec::new();
    let mut k = first;
    loop {
        // One straight run: edges k .. end (exclusive), the last one ending on a vertex.
        let mut run = vec![k];
        let mut next = (k + 1) % edges;
        while next != first && !turns(next) {
            run.push(next);
            next = (next + 1) % edges;
        }
        let lengths: Vec<f64> = run
            .iter()
            .map(|&e| {
                let (a, b) = (corner(e), corner(e + 1));
                (b[0] - a[0]).hypot(b[1] - a[1])
            })
            .collect();
        let total: f64 = lengths.iter().sum();
        let pieces = ((total / max_piece) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
        for p in 0..pieces {
            // Arc position of the piece's start along the run, located on its FE edge.
            let mut s = total * p as f64 / pieces as f64;
            let mut e = 0;
            while e + 1 < run.len() && s > lengths[e] * (1.0 - 1e-12) {
                s -= lengths[e];
                e += 1;
            }
            let xi = (2.0 * s / lengths[e] - 1.0).clamp(-1.0, 1.0);
            let (a, b) = (corner(run[e]), corner(run[e] + 1));
            let t = 0.5 * (1.0 + xi);
            nodes.push([
                a[0] + t * (b[0] - a[0]),
                a[1] + t * (b[1] - a[1]) - boundary.face_z,
            ]);
            at.push((run[e], xi));
        }
        k = next;
        if k == first {
            break;
        }
    }
    // A section on the axis: drop the nodes on r = 0 except the two ends of that side, and
    // start the curve at the end of the axis side (axis-to-axis, the body on the left).
    let scale = nodes.iter().map(|p| p[0].abs()).fold(0.0, f64::max);
    let on_axis: Vec<bool> = nodes.iter().map(|p| p[0] <= 1e-9 * scale).collect();
    let count = nodes.len();
    if let Some(last_axis) = (0..count).find(|&i| on_axis[i] && !on_axis[(i + 1) % count]) {
        let mut order = vec![last_axis];
        let mut i = (last_axis + 1) % count;
        while !on_axis[i] {
            order.push(i);
            i = (i + 1) % count;
        }
        order.push(i);
        return Resampled {
            nodes: order.iter().map(|&i| nodes[i]).collect(),
            at: order.iter().map(|&i| at[i]).collect(),
            axis_to_axis: true,
        };
    }
    Resampled {
        nodes,
        at,
        axis_to_axis: false,
    }
}

/// A mode's displacement (U_r, U_z) at a resampled point: the quadratic FE interpolation of
/// the edge's corner, mid-side and corner values, shape functions ξ(ξ−1)/2, 1 − ξ², ξ(ξ+1)/2.
fn shape_at(shape: &[[f64; 2]], (edge, xi): (usize, f64)) -> [f64; 2] {
    let n = shape.len();
    let (a, m, b) = (
        shape[2 * edge],
        shape[2 * edge + 1],
        shape[(2 * edge + 2) % n],
    );
    let (na, nm, nb) = (0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0));
    [
        na * a[0] + nm * m[0] + nb * b[0],
        na * a[1] + nm * m[1] + nb * b[1],
    ]
}

/// iⁿ.
fn i_pow(n: u32) -> Complex64 {
    match n % 4 {
        0 => Complex64::new(1.0, 0.0),
        1 => Complex64::new(0.0, 1.0),
        2 => Complex64::new(-1.0, 0.0),
        _ => Complex64::new(0.0, -1.0),
    }
}

/// The far-field row at polar angle θ: F = Σ_e (p_e P_e + a_e Va_e + b_e Vb_e) with Va, Vb the
/// element's end normal velocities (the closed form of the module doc).
struct FarRow {
    p: Vec<Complex64>,
    a: Vec<Complex64>,
    b: Vec<Complex64>,
}

impl FarRow {
    fn new(k: f64, order: u32, omega_rho: f64, elements: &[Element], theta: f64) -> FarRow {
        let (sin_t, mu) = (theta.sin().max(0.0), theta.cos());
        let i = Complex64::new(0.0, 1.0);
        let prefactor = 0.5 * i_pow(order);
        let n = order as usize;
        let mut j = vec![0.0; n + 2];
        let mut row = FarRow {
            p: Vec::with_capacity(elements.len()),
            a: Vec::with_capacity(elements.len()),
            b: Vec::with_capacity(elements.len()),
        };
        for e in elements {
            let (mut cp, mut ca, mut cb) = (
                Complex64::default(),
                Complex64::default(),
                Complex64::default(),
            );
            for (u, w) in GAUSS3 {
                let t = 0.5 * (1.0 + u);
                let r = e.start[0] + t * (e.end[0] - e.start[0]);
                let z = e.start[1] + t * (e.end[1] - e.start[1]);
                bessel_j_orders(k * r * sin_t, &mut j);
                let jn = j[n];
                let djn = if n == 0 {
                    -j[1]
                } else {
                    0.5 * (j[n - 1] - j[n + 1])
                };
                let weight = 0.5 * w * e.length * r;
                let phase = Complex64::from_polar(weight, k * z * mu);
                let velocity = phase * (i * omega_rho * jn);
                cp += phase * (i * k) * (e.normal[1] * mu * jn - i * e.normal[0] * sin_t * djn);
                ca += velocity * (1.0 - t);
                cb += velocity * t;
            }
            row.p.push(prefactor * cp);
            row.a.push(prefactor * ca);
            row.b.push(prefactor * cb);
        }
        row
    }

    fn apply(&self, pressure: &[Complex64], velocity: &[[Complex64; 2]]) -> Complex64 {
        let mut sum = Complex64::default();
        for e in 0..self.p.len() {
            sum +=
                self.p[e] * pressure[e] + self.a[e] * velocity[e][0] + self.b[e] * velocity[e][1];
        }
        sum
    }
}

/// One operator's results: per right-hand side the far field on the polar grid and the
/// surface and far-field powers.
type JobResult = Vec<(Vec<Complex64>, f64, f64)>;

impl WheelBemFarField {
    /// Tables for `modes` (the wheel's modes, in order; their n, pair member and natural
    /// frequency) from their shapes on `boundary` (`boundary.shapes[m]` for mode m), in `air`,
    /// with `fallback` the baffled model of the same modes (used above
    /// `settings.max_frequency_hz` and for the orders without a table).
    pub fn new(
        boundary: &WheelBoundary,
        modes: &[WheelMode],
        air: &Air,
        settings: &WheelBemSettings,
        fallback: BaffledFarField,
    ) -> Result<Self, RadiationError> {
        let s = settings;
        if !(s.max_frequency_hz.is_finite() && s.max_frequency_hz > LOWEST_GRID_HZ) {
            return Err(RadiationError::input(
                "boundary-element top frequency",
                "finite and above 50 Hz",
                s.max_frequency_hz,
            ));
        }
        if s.per_octave == 0 {
            return Err(RadiationError::input(
                "grid points per octave",
                "at least 1",
                0,
            ));
        }
        if s.polar_points < 2 {
            return Err(RadiationError::input(
                "polar points",
                "at least 2",
                s.polar_points,
            ));
        }
        if !(s.elements_per_wavelength >= 1.0 && s.elements_per_wavelength.is_finite()) {
            return Err(RadiationError::input(
                "elements per wavelength",
                "finite and at least 1",
                s.elements_per_wavelength,
            ));
        }
        if boundary.shapes.len() != modes.len() {
            return Err(RadiationError::input(
                "boundary shapes",
                &format!("one per mode ({})", modes.len()),
                boundary.shapes.len(),
            ));
        }
        if fallback.modes() != modes.len() {
            return Err(RadiationError::input(
                "modes of the baffled fallback",
                &format!("one per mode ({})", modes.len()),
                fallback.modes(),
            ));
        }
        if boundary.nodes.len() < 6 || !boundary.nodes.len().is_multiple_of(2) {
            return Err(RadiationError::input(
                "boundary nodes",
                "an even number (corner and mid-side alternating), at least 6",
                boundary.nodes.len(),
            ));
        }
        if let Some(m) = boundary
            .shapes
            .iter()
            .position(|shape| shape.len() != boundary.nodes.len())
        {
            return Err(RadiationError::Profile {
                mode: m,
                problem: format!(
                    "{} boundary displacements for {} boundary nodes",
                    boundary.shapes[m].len(),
                    boundary.nodes.len()
                ),
            });
        }
        // Orders with a table and their modes; a sin partner shares its cos member's shape
        // and solution (right-hand side).
        let mut orders: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
        for (m, mode) in modes.iter().enumerate() {
            orders.entry(mode.nodal_diameters).or_default().push(m);
        }
        let mut grids: Vec<(u32, Vec<f64>, Vec<usize>)> = Vec::new();
        let mut source_of = vec![usize::MAX; modes.len()];
        for (&n, members) in &orders {
            let lowest = members
                .iter()
                .map(|&m| modes[m].natural_frequency)
                .fold(f64::INFINITY, f64::min);
            if lowest.is_nan() || lowest > s.max_frequency_hz {
                continue;
            }
            let f_lo = (LOWER_LIMIT_FRACTION * lowest)
                .max(LOWEST_GRID_HZ)
                .min(s.max_frequency_hz / 2f64.powf(1.0 / s.per_octave as f64));
            let steps = (s.per_octave as f64 * (s.max_frequency_hz / f_lo).log2())
                .ceil()
                .max(1.0) as usize;
            let grid: Vec<f64> = (0..=steps)
                .map(|j| f_lo * (s.max_frequency_hz / f_lo).powf(j as f64 / steps as f64))
                .collect();
            let mut sources: Vec<usize> = Vec::new();
            for &m in members {
                let shared = (modes[m].member == PairMember::Sin)
                    .then(|| {
                        sources.iter().copied().find(|&c| {
                            modes[c].member == PairMember::Cos
                                && boundary.shapes[c] == boundary.shapes[m]
                        })
                    })
                    .flatten();
                source_of[m] = match shared {
                    Some(c) => c,
                    None => {
                        sources.push(m);
                        m
                    }
                };
            }
            grids.push((n, grid, sources));
        }
        let bem_settings = BemSettings {
            elements_per_wavelength: s.elements_per_wavelength,
            elements_per_thickness: s.elements_per_thickness,
            air: super::bem::Air {
                density: air.density,
                sound_speed: air.speed_of_sound,
            },
            ..BemSettings::default()
        };
        let longest_edge = (0..boundary.edges())
            .map(|k| {
                let n = boundary.nodes.len();
                let (a, b) = (boundary.nodes[2 * k], boundary.nodes[(2 * k + 2) % n]);
                (b[0] - a[0]).hypot(b[1] - a[1])
            })
            .fold(0.0, f64::max);
        let thetas: Vec<f64> = (0..s.polar_points)
            .map(|k| PI * k as f64 / (s.polar_points - 1) as f64)
            .collect();
        // Every (order, frequency) operator, in a fixed order.
        let jobs: Vec<(usize, usize)> = grids
            .iter()
            .enumerate()
            .flat_map(|(g, (_, grid, _))| (0..grid.len()).map(move |j| (g, j)))
            .collect();
        let results: Vec<Result<JobResult, (usize, BemError)>> = jobs
            .par_iter()
            .map(|&(g, j)| {
                let (n, grid, sources) = &grids[g];
                let f = grid[j];
                let wavelength = air.speed_of_sound / f;
                let piece =
                    (wavelength / s.elements_per_wavelength).min(MAX_PIECE_EDGES * longest_edge);
                solve_order(
                    boundary,
                    &resample(boundary, piece),
                    *n,
                    f,
                    sources,
                    &thetas,
                    &bem_settings,
                )
                .map_err(|e| (sources[0], e))
            })
            .collect();
        let mut per_job = Vec::with_capacity(results.len());
        for (r, &(g, j)) in results.into_iter().zip(&jobs) {
            per_job.push(r.map_err(|(mode, e)| RadiationError::Profile {
                mode,
                problem: format!(
                    "boundary elements at n = {}, {:.1} Hz: {e}",
                    grids[g].0, grids[g].1[j]
                ),
            })?);
        }
        // Tables of the modes that own a solution, in mode order.
        let mut tables = Vec::new();
        let mut table_of = vec![None; modes.len()];
        let mut offset = 0;
        for (n, grid, sources) in &grids {
            for (q, &m) in sources.iter().enumerate() {
                let mut values = Vec::with_capacity(grid.len() * thetas.len());
                let mut power_surface = Vec::with_capacity(grid.len());
                let mut power_far_field = Vec::with_capacity(grid.len());
                for j in 0..grid.len() {
                    let (far, ws, wf) = &per_job[offset + j][q];
                    values.extend_from_slice(far);
                    power_surface.push(*ws);
                    power_far_field.push(*wf);
                }
                table_of[m] = Some(tables.len());
                tables.push(table(
                    *n,
                    grid,
                    values,
                    power_surface,
                    power_far_field,
                    thetas.len(),
                ));
            }
            offset += grid.len();
        }
        let entries = modes
            .iter()
            .enumerate()
            .map(|(m, mode)| ModeEntry {
                nodal_diameters: mode.nodal_diameters,
                member: mode.member,
                table: if source_of[m] == usize::MAX {
                    None
                } else {
                    table_of[source_of[m]]
                },
            })
            .collect();
        Ok(Self {
            air: *air,
            settings: *settings,
            modes: entries,
            tables,
            fallback,
        })
    }

    /// The air of the tables.
    pub fn air(&self) -> &Air {
        &self.air
    }

    /// The settings the tables were built with.
    pub fn settings(&self) -> &WheelBemSettings {
        &self.settings
    }

    /// The grid frequencies (Hz) of mode `mode`'s table; empty if the mode uses the baffled
    /// model throughout.
    pub fn grid(&self, mode: usize) -> &[f64] {
        self.table(mode).map_or(&[], |t| &t.frequencies)
    }

    /// The radiated power of mode `mode` per unit modal velocity amplitude at each grid
    /// frequency, from the boundary-element surface solution `½ c_n Re ∫ P V_ν* r' ds`
    /// (W per (m/s · √kg)², i.e. W s²/(kg m²)); empty without a table.
    pub fn surface_power(&self, mode: usize) -> &[f64] {
        self.table(mode).map_or(&[], |t| &t.power_surface)
    }

    /// The same power from the BEM's far field, `c_n/(2ρc) ∫ |F|² sin θ dθ`; it differs from
    /// [`WheelBemFarField::surface_power`] by the discretisation error (≈ 2 % at 8 elements
    /// per wavelength on a wheel section).
    pub fn far_field_power(&self, mode: usize) -> &[f64] {
        self.table(mode).map_or(&[], |t| &t.power_far_field)
    }

    /// Exponent p of the coefficient per unit acceleration below the grid, ∝ (f/f_lo)^p
    /// (module doc); `None` without a table.
    pub fn low_frequency_exponent(&self, mode: usize) -> Option<f64> {
        self.table(mode).map(|t| t.low_exponent)
    }

    /// Number of (order, frequency) operators the tables took.
    pub fn operators(&self) -> usize {
        let mut seen: Vec<(u32, usize)> = Vec::new();
        for e in &self.modes {
            if let Some(t) = e.table {
                let key = (e.nodal_diameters, self.tables[t].frequencies.len());
                if !seen.contains(&key) {
                    seen.push(key);
                }
            }
        }
        seen.iter().map(|&(_, count)| count).sum()
    }

    fn table(&self, mode: usize) -> Option<&ModeTable> {
        self.modes
            .get(mode)
            .and_then(|e| e.table)
            .map(|t| &self.tables[t])
    }

    /// F per unit modal velocity of table `t` at `frequency` (Hz, within or below the grid)
    /// and polar angle `theta` (rad), interpolated linearly in log f and in θ.
    fn interpolate(&self, t: &ModeTable, frequency: f64, theta: f64) -> Complex64 {
        let polar = self.settings.polar_points;
        let position = (theta / PI).clamp(0.0, 1.0) * (polar - 1) as f64;
        let k = (position.floor() as usize).min(polar - 2);
        let u = position - k as f64;
        let at = |j: usize| {
            let row = &t.values[j * polar..(j + 1) * polar];
            row[k] * (1.0 - u) + row[k + 1] * u
        };
        let grid = &t.frequencies;
        if frequency <= grid[0] || grid.len() == 1 {
            // Below the grid: per unit acceleration ∝ f^p, so per unit velocity ∝ f^{p+1}.
            return at(0) * (frequency / grid[0]).powf(t.low_exponent + 1.0);
        }
        let j = (grid.partition_point(|&g| g <= frequency) - 1).min(grid.len() - 2);
        let s = (frequency / grid[j]).ln() / (grid[j + 1] / grid[j]).ln();
        at(j) * (1.0 - s) + at(j + 1) * s
    }
}

/// Solves one (order, frequency) operator for every source mode of that order.
fn solve_order(
    boundary: &WheelBoundary,
    curve: &Resampled,
    n: u32,
    f: f64,
    sources: &[usize],
    thetas: &[f64],
    settings: &BemSettings,
) -> Result<JobResult, BemError> {
    let profile = if curve.axis_to_axis {
        Profile::axis_to_axis(&curve.nodes)?
    } else {
        Profile::closed_loop(&curve.nodes)?
    };
    let operator = BemOperator::new(&profile, n, f, settings)?;
    let omega = 2.0 * PI * f;
    let rows: Vec<FarRow> = thetas
        .iter()
        .map(|&theta| {
            FarRow::new(
                operator.wavenumber(),
                n,
                omega * settings.air.density,
                operator.elements(),
                theta,
            )
        })
        .collect();
    sources
        .iter()
        .map(|&m| {
            // Velocity per unit modal velocity: the displacement shape.
            let velocity: Vec<[Complex64; 2]> = curve
                .at
                .iter()
                .map(|&at| {
                    let [u, w] = shape_at(&boundary.shapes[m], at);
                    [Complex64::new(u, 0.0), Complex64::new(w, 0.0)]
                })
                .collect();
            let solution = operator.solve(&velocity)?;
            let far = rows
                .iter()
                .map(|row| row.apply(&solution.surface_pressure, &solution.normal_velocity))
                .collect();
            Ok((far, solution.power_surface, solution.power_far_field))
        })
        .collect()
}

/// A mode's table from its per-frequency results: the low-frequency exponent (fitted to the
/// far-field power at the two lowest grid points, clamped to [n, n + 1]) and the bound.
fn table(
    n: u32,
    grid: &[f64],
    values: Vec<Complex64>,
    power_surface: Vec<f64>,
    power_far_field: Vec<f64>,
    polar: usize,
) -> ModeTable {
    let (lo, hi) = (n as f64, n as f64 + 1.0);
    let low_exponent = if grid.len() >= 2 {
        // Per unit acceleration W_a = W_v / ω², W_a ∝ f^{2p}.
        let w0 = power_far_field[0] / grid[0].powi(2);
        let w1 = power_far_field[1] / grid[1].powi(2);
        let p = 0.5 * (w1 / w0).ln() / (grid[1] / grid[0]).ln();
        if p.is_finite() {
            p.clamp(lo, hi)
        } else {
            lo
        }
    } else {
        lo
    };
    // Between f_j and f_{j+1} the interpolated |F| is at most the larger end value (a convex
    // combination), and 1/ω at most 1/ω_j; below the grid (f/f_lo)^p ≤ 1.
    let largest = |j: usize| {
        values[j * polar..(j + 1) * polar]
            .iter()
            .fold(0.0f64, |a, v| a.max(v.norm()))
    };
    let mut bound = largest(0) / (2.0 * PI * grid[0]);
    for (j, pair) in grid.windows(2).enumerate() {
        bound = bound.max(largest(j).max(largest(j + 1)) / (2.0 * PI * pair[0]));
    }
    ModeTable {
        frequencies: grid.to_vec(),
        values,
        power_surface,
        power_far_field,
        low_exponent,
        bound,
    }
}

impl ModalFarField for WheelBemFarField {
    fn modes(&self) -> usize {
        self.modes.len()
    }

    /// The larger of the table's bound (module doc) and the baffled fallback's.
    fn bound(&self, mode: usize) -> f64 {
        let table = self.table(mode).map_or(0.0, |t| t.bound);
        table.max(self.fallback.bound(mode))
    }

    /// Boundary elements up to the table's top, the baffled model above it (and for the
    /// orders without a table); zero for a non-positive frequency.
    fn coefficient(&self, mode: usize, frequency: f64, direction: [f64; 3]) -> Complex64 {
        let Some(entry) = self.modes.get(mode) else {
            return Complex64::new(0.0, 0.0);
        };
        let Some(t) = entry.table.map(|t| &self.tables[t]) else {
            return self.fallback.coefficient(mode, frequency, direction);
        };
        if frequency > self.settings.max_frequency_hz {
            return self.fallback.coefficient(mode, frequency, direction);
        }
        if frequency.is_nan() || frequency <= 0.0 {
            return Complex64::new(0.0, 0.0);
        }
        match Self::direction_of(direction) {
            Some((theta, phi)) => self.coefficient_at(entry, t, frequency, theta, phi),
            None => Complex64::new(0.0, 0.0),
        }
    }

    /// The direction's θ and φ (and the fallback's sin θ and φ_r) once for all pairs.
    fn norms_squared(&self, direction: [f64; 3], pairs: &[(usize, f64)], out: &mut Vec<f64>) {
        out.clear();
        let angles = Self::direction_of(direction);
        let fallback = self.fallback.direction_of(direction);
        out.extend(pairs.iter().map(|&(mode, frequency)| {
            let Some(entry) = self.modes.get(mode) else {
                return 0.0;
            };
            let table = entry.table.map(|t| &self.tables[t]);
            match table {
                Some(t) if frequency <= self.settings.max_frequency_hz => {
                    if frequency.is_nan() || frequency <= 0.0 {
                        return 0.0;
                    }
                    angles.map_or(0.0, |(theta, phi)| {
                        self.coefficient_at(entry, t, frequency, theta, phi)
                            .norm_sqr()
                    })
                }
                _ => fallback.map_or(0.0, |(sin_theta, phi)| {
                    self.fallback
                        .coefficient_at(mode, frequency, sin_theta, phi)
                        .norm_sqr()
                }),
            }
        }));
    }
}

impl WheelBemFarField {
    /// The polar angle θ from the wheel axis and the azimuth φ of a direction; `None` for a
    /// zero or undefined one.
    fn direction_of(direction: [f64; 3]) -> Option<(f64, f64)> {
        let [ex, ey, ez] = direction;
        let norm = (ex * ex + ey * ey + ez * ez).sqrt();
        if norm.is_nan() || norm <= 0.0 {
            return None;
        }
        Some(((ey / norm).clamp(-1.0, 1.0).acos(), ex.atan2(-ez)))
    }

    /// The tabulated coefficient of a mode at a direction given by θ and φ.
    fn coefficient_at(
        &self,
        entry: &ModeEntry,
        t: &ModeTable,
        frequency: f64,
        theta: f64,
        phi: f64,
    ) -> Complex64 {
        let n = entry.nodal_diameters as f64;
        let angular = match entry.member {
            PairMember::Cos => (n * phi).cos(),
            PairMember::Sin => -(n * phi).sin(),
        };
        let omega = 2.0 * PI * frequency;
        // Per unit acceleration: F / (iω) = −i F / ω.
        self.interpolate(t, frequency, theta) * Complex64::new(0.0, -angular / omega)
    }
}

#[cfg(test)]
mod tests;
