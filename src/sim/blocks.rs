//! The linear blocks of one body (wheel modes or track terms) laid out for the per-step sweep.
//!
//! One array per coefficient (structure of arrays), so that the state update of a sweep is
//! one contiguous element-wise pass the compiler vectorises, and the three contact sums are
//! dot products in [`LANES`] independent partial sums (a scalar sum is one long chain of
//! dependent additions, which bounds a sweep by the adder's latency). The partial sums are
//! added in a fixed order at the end: the result depends on the number of blocks only, never
//! on the thread or the machine. The arrays are padded to a multiple of `LANES` with zero
//! blocks (zero coefficients and shapes: their state stays zero and adds nothing).

use super::discretise::ExactBlock;
use super::system::Oscillator;

/// Partial sums of a dot product (and the padding of the arrays).
const LANES: usize = 4;

/// Step coefficients and contact couplings, one array per coefficient, padded to a multiple
/// of [`LANES`].
#[derive(Debug, Clone, Default)]
struct Coefficients {
    /// Transition matrix Phi, row-major: [q<-q, q<-v, v<-q, v<-v].
    phi: [Vec<f64>; 4],
    /// Response of the free state to the force of the step just finished:
    /// `Phi * gamma_end + gamma_start`.
    carry: [Vec<f64>; 2],
    lateral: Vec<f64>,
    vertical: Vec<f64>,
    dither: Vec<f64>,
    /// What the modal-acceleration record needs besides the above.
    gamma_end: [Vec<f64>; 2],
    omega_squared: Vec<f64>,
    two_zeta_omega: Vec<f64>,
}

/// End-of-step sensitivities of the contact quantities to the end-of-step forces:
/// sums over blocks of shape x gamma_end x shape.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Sensitivities {
    /// d v2 / d F (lateral velocity per lateral modal force), per body.
    pub vel_lat_lat: f64,
    pub vel_lat_vert: f64,
    pub vel_lat_dither: f64,
    pub disp_vert_lat: f64,
    pub disp_vert_vert: f64,
    pub disp_vert_dither: f64,
    pub disp_lat_lat: f64,
    pub disp_lat_vert: f64,
    pub disp_lat_dither: f64,
}

/// Contact sums of the free states after a sweep.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct FreeSums {
    pub lateral_velocity: f64,
    pub vertical_displacement: f64,
    pub lateral_displacement: f64,
}

/// What of a [`Body`] changes over a run: with the coefficients (fixed) it determines the
/// body's future under given forces.
#[derive(Debug, Clone, Default)]
pub(super) struct BodyState {
    displacement: Vec<f64>,
    velocity: Vec<f64>,
    dither: Vec<f64>,
    dithered: bool,
}

/// The blocks of one body, their free states and their contact sensitivities.
#[derive(Debug, Clone)]
pub(super) struct Body {
    k: Coefficients,
    /// Free states q and q'.
    displacement: Vec<f64>,
    velocity: Vec<f64>,
    len: usize,
    /// Whether any block has a dither input (else the drive's term, exactly zero, is
    /// skipped).
    dithered: bool,
    /// Whether the CPU has AVX2 (the sweep then runs in 256-bit vectors).
    avx2: bool,
    /// Sensitivities of the end-of-step contact quantities.
    pub sensitivities: Sensitivities,
}

impl Body {
    /// Discretises the oscillators over `time_step` (s); all states at rest.
    pub fn new(oscillators: &[Oscillator], time_step: f64) -> Self {
        let n = oscillators.len().div_ceil(LANES) * LANES;
        let zeros = || vec![0.0; n];
        let mut k = Coefficients {
            phi: std::array::from_fn(|_| zeros()),
            carry: std::array::from_fn(|_| zeros()),
            lateral: zeros(),
            vertical: zeros(),
            dither: zeros(),
            gamma_end: std::array::from_fn(|_| zeros()),
            omega_squared: zeros(),
            two_zeta_omega: zeros(),
        };
        let mut s = Sensitivities::default();
        for (i, osc) in oscillators.iter().enumerate() {
            let omega = std::f64::consts::TAU * osc.natural_frequency;
            let b = ExactBlock::new(omega, osc.damping_ratio, time_step);
            for (phi, value) in k.phi.iter_mut().zip(b.phi) {
                phi[i] = value;
            }
            k.carry[0][i] =
                b.phi[0] * b.gamma_end[0] + b.phi[1] * b.gamma_end[1] + b.gamma_start[0];
            k.carry[1][i] =
                b.phi[2] * b.gamma_end[0] + b.phi[3] * b.gamma_end[1] + b.gamma_start[1];
            k.lateral[i] = osc.lateral;
            k.vertical[i] = osc.vertical;
            k.dither[i] = osc.dither_input;
            k.gamma_end[0][i] = b.gamma_end[0];
            k.gamma_end[1][i] = b.gamma_end[1];
            k.omega_squared[i] = omega * omega;
            k.two_zeta_omega[i] = 2.0 * osc.damping_ratio * omega;

            let (gq, gv) = (b.gamma_end[0], b.gamma_end[1]);
            let (lat, vert, dith) = (osc.lateral, osc.vertical, osc.dither_input);
            s.vel_lat_lat += lat * gv * lat;
            s.vel_lat_vert += lat * gv * vert;
            s.vel_lat_dither += lat * gv * dith;
            s.disp_vert_lat += vert * gq * lat;
            s.disp_vert_vert += vert * gq * vert;
            s.disp_vert_dither += vert * gq * dith;
            s.disp_lat_lat += lat * gq * lat;
            s.disp_lat_vert += lat * gq * vert;
            s.disp_lat_dither += lat * gq * dith;
        }
        Self {
            k,
            displacement: zeros(),
            velocity: zeros(),
            len: oscillators.len(),
            dithered: oscillators.iter().any(|o| o.dither_input != 0.0),
            avx2: has_avx2(),
            sensitivities: s,
        }
    }

    /// Sets block `j`'s dither input per volt (wheel patches turning with the wheel) and
    /// returns its dither sensitivity factors (lateral x gamma_v, vertical x gamma_q,
    /// lateral x gamma_q), which the caller multiplies by the input; `None` if `j` is not a
    /// block. The body's `sensitivities` are not updated.
    pub fn set_dither(&mut self, j: usize, input: f64) -> Option<[f64; 3]> {
        if j >= self.len {
            return None;
        }
        let k = &mut self.k;
        k.dither[j] = input;
        self.dithered |= input != 0.0;
        Some([
            k.lateral[j] * k.gamma_end[1][j],
            k.vertical[j] * k.gamma_end[0][j],
            k.lateral[j] * k.gamma_end[0][j],
        ])
    }

    /// The dither sensitivity factors of block `j` (those [`Body::set_dither`] returns),
    /// `None` if `j` is not a block.
    pub fn dither_factors(&self, j: usize) -> Option<[f64; 3]> {
        if j >= self.len {
            return None;
        }
        let k = &self.k;
        Some([
            k.lateral[j] * k.gamma_end[1][j],
            k.vertical[j] * k.gamma_end[0][j],
            k.lateral[j] * k.gamma_end[0][j],
        ])
    }

    /// Sets block `blocks[i]`'s dither input to `gain(i)` (every index a block, as
    /// [`Body::dither_factors`] checks), in one pass; the body's `sensitivities` are not
    /// updated.
    #[inline]
    pub fn set_dither_inputs_with(&mut self, blocks: &[usize], gain: impl Fn(usize) -> f64) {
        let dither = &mut self.k.dither[..self.len];
        let mut any = false;
        for (i, &j) in blocks.iter().enumerate() {
            let g = gain(i);
            dither[j] = g;
            any |= g != 0.0;
        }
        self.dithered |= any;
    }

    /// Copies the state that evolves over a run (free states, dither inputs) into `into`.
    pub fn save_state(&self, into: &mut BodyState) {
        into.displacement.clone_from(&self.displacement);
        into.velocity.clone_from(&self.velocity);
        into.dither.clone_from(&self.k.dither);
        into.dithered = self.dithered;
    }

    /// Restores a state saved by [`Body::save_state`] of this body.
    pub fn restore_state(&mut self, from: &BodyState) {
        self.displacement.clone_from(&from.displacement);
        self.velocity.clone_from(&from.velocity);
        self.k.dither.clone_from(&from.dither);
        self.dithered = from.dithered;
    }

    /// The three dither sensitivities (vel_lat, disp_vert, disp_lat) summed in block order
    /// over the current dither inputs.
    pub fn dither_sensitivities(&self) -> [f64; 3] {
        let k = &self.k;
        let mut sums = [0.0; 3];
        for j in 0..self.len {
            let d = k.dither[j];
            sums[0] += k.lateral[j] * k.gamma_end[1][j] * d;
            sums[1] += k.vertical[j] * k.gamma_end[0][j] * d;
            sums[2] += k.lateral[j] * k.gamma_end[0][j] * d;
        }
        sums
    }

    /// Recomputes the dither parts of `sensitivities` from the current dither inputs.
    pub fn refresh_dither_sensitivities(&mut self) {
        let [vel_lat, disp_vert, disp_lat] = self.dither_sensitivities();
        let s = &mut self.sensitivities;
        s.vel_lat_dither = vel_lat;
        s.disp_vert_dither = disp_vert;
        s.disp_lat_dither = disp_lat;
    }

    /// Number of blocks.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Blocks including the padding (the stride of a recorded row).
    pub fn padded_len(&self) -> usize {
        self.velocity.len()
    }

    /// Adds `impulse` (N s) times the lateral shape to every block's velocity.
    pub fn kick_lateral(&mut self, impulse: f64) {
        for (v, lat) in self.velocity.iter_mut().zip(&self.k.lateral) {
            *v += lat * impulse;
        }
    }

    /// Advances every block over a step; returns the free contact sums.
    /// `lateral_force` and `vertical_force` are the dynamic forces on this body over the step
    /// just finished, `drive` the dither drive at its end.
    #[inline]
    pub fn sweep(&mut self, lateral_force: f64, vertical_force: f64, drive: f64) -> FreeSums {
        let forces = [lateral_force, vertical_force, drive];
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is set only where the CPU reports AVX2 (`has_avx2`). The
            // function enables no FMA and reorders nothing, so its results are bit-identical
            // to the portable path's.
            return unsafe { sweep_avx2(self, forces) };
        }
        sweep_portable(self, forces)
    }

    /// Writes the modal accelerations q'' at the end of the step into `row` (one value per
    /// block, [`Body::padded_len`] long), for the forces of the step's end.
    #[inline]
    pub fn accelerations(
        &self,
        lateral_force: f64,
        vertical_force: f64,
        drive: f64,
        row: &mut [f64],
    ) {
        let k = &self.k;
        accelerations(
            [&k.lateral, &k.vertical, &k.dither],
            [lateral_force, vertical_force, drive],
            [
                &k.gamma_end[0],
                &k.gamma_end[1],
                &k.two_zeta_omega,
                &k.omega_squared,
            ],
            [&self.displacement, &self.velocity],
            row,
        );
    }
}

/// Whether the CPU has AVX2 (checked once per body).
fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// [`sweep_portable`] compiled for AVX2 (256-bit vectors; lane-wise adds and multiplies
/// only, so the same numbers).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn sweep_avx2(body: &mut Body, forces: [f64; 3]) -> FreeSums {
    sweep_portable(body, forces)
}

/// The sweep: the state update, then the contact sums of the new free states.
#[inline(always)]
fn sweep_portable(body: &mut Body, forces: [f64; 3]) -> FreeSums {
    let k = &body.k;
    let phi = [&k.phi[0][..], &k.phi[1], &k.phi[2], &k.phi[3]];
    let carry = [&k.carry[0][..], &k.carry[1]];
    if body.dithered {
        advance(
            phi,
            carry,
            [&k.lateral, &k.vertical, &k.dither],
            forces,
            &mut body.displacement,
            &mut body.velocity,
        );
    } else {
        // The drive's term is exactly zero for every block: the same numbers without it.
        advance_undithered(
            phi,
            carry,
            [&k.lateral, &k.vertical],
            [forces[0], forces[1]],
            &mut body.displacement,
            &mut body.velocity,
        );
    }
    contact_sums(&k.lateral, &k.vertical, &body.displacement, &body.velocity)
}

/// [`advance`] for bodies without a dither input.
#[inline(always)]
fn advance_undithered(
    phi: [&[f64]; 4],
    carry: [&[f64]; 2],
    shapes: [&[f64]; 2],
    forces: [f64; 2],
    q: &mut [f64],
    v: &mut [f64],
) {
    let n = q.len();
    let (p0, p1, p2, p3) = (&phi[0][..n], &phi[1][..n], &phi[2][..n], &phi[3][..n]);
    let (c0, c1) = (&carry[0][..n], &carry[1][..n]);
    let (lat, vert) = (&shapes[0][..n], &shapes[1][..n]);
    let v = &mut v[..n];
    let [fl, fv] = forces;
    for i in 0..n {
        let f = lat[i] * fl + vert[i] * fv;
        let qn = p0[i] * q[i] + p1[i] * v[i] + c0[i] * f;
        let vn = p2[i] * q[i] + p3[i] * v[i] + c1[i] * f;
        q[i] = qn;
        v[i] = vn;
    }
}

/// The state update of every block, an element-wise pass over the arrays (slices as
/// arguments, so that the compiler knows they do not overlap and vectorises it).
#[inline(always)]
fn advance(
    phi: [&[f64]; 4],
    carry: [&[f64]; 2],
    shapes: [&[f64]; 3],
    forces: [f64; 3],
    q: &mut [f64],
    v: &mut [f64],
) {
    let n = q.len();
    let (p0, p1, p2, p3) = (&phi[0][..n], &phi[1][..n], &phi[2][..n], &phi[3][..n]);
    let (c0, c1) = (&carry[0][..n], &carry[1][..n]);
    let (lat, vert, dith) = (&shapes[0][..n], &shapes[1][..n], &shapes[2][..n]);
    let v = &mut v[..n];
    let [fl, fv, u] = forces;
    for i in 0..n {
        let f = lat[i] * fl + vert[i] * fv + dith[i] * u;
        let qn = p0[i] * q[i] + p1[i] * v[i] + c0[i] * f;
        let vn = p2[i] * q[i] + p3[i] * v[i] + c1[i] * f;
        q[i] = qn;
        v[i] = vn;
    }
}

/// `q'' = f - 2 zeta omega q' - omega^2 q` of every block at the end of the step, with the
/// end-of-step force's share `gamma_end f` added to the free state.
#[inline(always)]
fn accelerations(
    shapes: [&[f64]; 3],
    forces: [f64; 3],
    record: [&[f64]; 4],
    state: [&[f64]; 2],
    row: &mut [f64],
) {
    let n = row.len();
    let (lat, vert, dith) = (&shapes[0][..n], &shapes[1][..n], &shapes[2][..n]);
    let (g0, g1) = (&record[0][..n], &record[1][..n]);
    let (tzw, w2) = (&record[2][..n], &record[3][..n]);
    let (q, v) = (&state[0][..n], &state[1][..n]);
    let [fl, fv, u] = forces;
    for i in 0..n {
        let f = lat[i] * fl + vert[i] * fv + dith[i] * u;
        let qe = q[i] + g0[i] * f;
        let qd = v[i] + g1[i] * f;
        row[i] = f - tzw[i] * qd - w2[i] * qe;
    }
}

/// The three contact sums `sum lat v`, `sum vert q`, `sum lat q` in one pass, each in
/// [`LANES`] partial sums added in a fixed order.
#[inline(always)]
fn contact_sums(lateral: &[f64], vertical: &[f64], q: &[f64], v: &[f64]) -> FreeSums {
    let mut lat_v = [0.0; LANES];
    let mut vert_q = [0.0; LANES];
    let mut lat_q = [0.0; LANES];
    let lanes = lateral.as_chunks::<LANES>().0.iter();
    let lanes = lanes.zip(vertical.as_chunks::<LANES>().0);
    let lanes = lanes.zip(q.as_chunks::<LANES>().0);
    for (((lat, vert), q), v) in lanes.zip(v.as_chunks::<LANES>().0) {
        for l in 0..LANES {
            lat_v[l] += lat[l] * v[l];
        }
        for l in 0..LANES {
            vert_q[l] += vert[l] * q[l];
        }
        for l in 0..LANES {
            lat_q[l] += lat[l] * q[l];
        }
    }
    let total = |p: [f64; LANES]| (p[0] + p[1]) + (p[2] + p[3]);
    FreeSums {
        lateral_velocity: total(lat_v),
        vertical_displacement: total(vert_q),
        lateral_displacement: total(lat_q),
    }
}
