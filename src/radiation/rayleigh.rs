//! The discretised Rayleigh integral (Eq 14): element geometry, per-mode weights, the
//! time-domain filters and the steady-state transfer.

use std::f64::consts::PI;

use super::convolve::ModalFir;
use super::{Air, Complex, FaceMesh, ModeFace, RadiationError, Receiver};
use crate::wheel::PairMember;

/// Points of the Lagrange fractional-delay interpolator.
pub(super) const LAGRANGE_POINTS: usize = 6;

/// Pressure at a receiver from the modal accelerations of the wheel face (Eq 14).
///
/// Built once per wheel and receiver; [`Radiator::pressure`] and [`Radiator::transfer`] only
/// read it, so one radiator can be shared between threads.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Radiator {
    air: Air,
    sample_rate: f64,
    mesh: FaceMesh,
    nodal_diameters: Vec<u32>,
    /// Which member of its pair each mode is: cos(nθ) or sin(nθ) around the face.
    members: Vec<PairMember>,
    /// ρ₀/(2π) · Aᵢ · Wₘ(rᵢ) per mode and ring, mode-major, Pa per (m/s² · √kg) · m.
    ring_weights: Vec<f64>,
    /// Distance from each element centre to the receiver, ring-major, m.
    distances: Vec<f64>,
    fir: ModalFir,
}

impl Radiator {
    /// Builds the radiator with the automatic mesh of [`FaceMesh::automatic`] for
    /// `highest_frequency` (Hz).
    ///
    /// `faces`: one per mode, in the order of the modal accelerations; radii in m; the
    /// receiver in front of the face (y > 0); `sample_rate` of the accelerations and of the
    /// pressure, Hz.
    pub fn new(
        faces: &[ModeFace],
        inner_radius: f64,
        outer_radius: f64,
        receiver: &Receiver,
        air: &Air,
        sample_rate: f64,
        highest_frequency: f64,
    ) -> Result<Self, RadiationError> {
        let max_n = faces.iter().map(|f| f.nodal_diameters).max().unwrap_or(0);
        let mesh = FaceMesh::automatic(inner_radius, outer_radius, air, highest_frequency, max_n)?;
        Self::with_mesh(faces, mesh, receiver, air, sample_rate)
    }

    /// Builds the radiator on a given mesh (every mode a cos(nθ) member).
    pub fn with_mesh(
        faces: &[ModeFace],
        mesh: FaceMesh,
        receiver: &Receiver,
        air: &Air,
        sample_rate: f64,
    ) -> Result<Self, RadiationError> {
        Self::with_mesh_members(faces, &[], mesh, receiver, air, sample_rate)
    }

    /// Builds the radiator on a given mesh, mode m's face being `axial(r) cos(n θ)` or, where
    /// `members[m]` is [`PairMember::Sin`], the partner's `axial(r) sin(n θ)` (a node line
    /// through the contact). `members` shorter than `faces` (e.g. empty): the rest are cos.
    pub fn with_mesh_members(
        faces: &[ModeFace],
        members: &[PairMember],
        mesh: FaceMesh,
        receiver: &Receiver,
        air: &Air,
        sample_rate: f64,
    ) -> Result<Self, RadiationError> {
        check_inputs(receiver, air, sample_rate)?;
        let members: Vec<PairMember> = (0..faces.len())
            .map(|m| members.get(m).copied().unwrap_or_default())
            .collect();
        let rings = mesh.rings();
        let segments = mesh.segments();
        let factor = air.density / (2.0 * PI);

        let mut ring_weights = Vec::with_capacity(faces.len() * rings);
        for (m, face) in faces.iter().enumerate() {
            check_profile(m, face)?;
            for i in 0..rings {
                let r = mesh.ring_radius(i);
                let w = face.profile_at(r).ok_or_else(|| RadiationError::Profile {
                    mode: m,
                    problem: format!(
                        "the profile covers r = {} .. {} m but the face reaches r = {r} m",
                        face.radii[0],
                        face.radii[face.radii.len() - 1]
                    ),
                })?;
                ring_weights.push(factor * mesh.element_area(i) * w);
            }
        }

        let p = receiver.position;
        let mut distances = Vec::with_capacity(mesh.len());
        for i in 0..rings {
            for j in 0..segments {
                let e = mesh.element_centre(i, j);
                let d = [p[0] - e[0], p[1] - e[1], p[2] - e[2]];
                distances.push((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt());
            }
        }

        let nodal_diameters: Vec<u32> = faces.iter().map(|f| f.nodal_diameters).collect();
        let taps = modal_taps(
            &mesh,
            &nodal_diameters,
            &members,
            &ring_weights,
            &distances,
            sample_rate / air.speed_of_sound,
        );
        let fir = ModalFir::new(taps.offset, taps.len, &taps.taps, faces.len())?;
        Ok(Self {
            air: *air,
            sample_rate,
            mesh,
            nodal_diameters,
            members,
            ring_weights,
            distances,
            fir,
        })
    }

    /// Number of modes.
    pub fn modes(&self) -> usize {
        self.nodal_diameters.len()
    }

    /// The mesh used.
    pub fn mesh(&self) -> &FaceMesh {
        &self.mesh
    }

    /// The air used.
    pub fn air(&self) -> &Air {
        &self.air
    }

    /// Sample rate of accelerations and pressure, Hz.
    pub fn sample_rate(&self) -> f64 {
        self.sample_rate
    }

    /// Shortest element-to-receiver distance, m.
    pub fn nearest_distance(&self) -> f64 {
        self.distances.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// Delay of the first arrival, in samples: `pressure` is exactly zero before this
    /// sample when the accelerations start at sample 0 (the Lagrange interpolator reaches
    /// up to two samples before the nearest element's exact delay).
    pub fn first_arrival_sample(&self) -> usize {
        self.fir.offset()
    }

    /// Length of each mode's radiation filter, samples: the spread of the element delays
    /// plus the interpolator.
    pub fn filter_taps(&self) -> usize {
        self.fir.len()
    }

    /// The first sample of `pressure` at which every element's retarded contribution comes
    /// from the accelerations given (the largest delay plus the interpolator's reach):
    /// [`Radiator::first_arrival_sample`] plus [`Radiator::filter_taps`] minus one.
    ///
    /// Between the first arrival and this sample the sum is a start-up transient, not
    /// sound: the nearest elements are heard before the rest of the face, whose
    /// contributions would cancel theirs, has arrived (the accelerations count as zero
    /// before their first sample). For a wheel mode with nodal diameters the transient can
    /// be several times the steady pressure, so whoever takes the pressure as the sound at
    /// the receiver starts here.
    pub fn settled_sample(&self) -> usize {
        self.fir.offset() + self.fir.len() - 1
    }

    /// Pressure at the receiver, Pa (Eq 14).
    ///
    /// `accelerations` are the modal accelerations q̈ₘ, mode-major (mode m's samples at
    /// `accelerations[m * n_samples .. (m + 1) * n_samples]`), at the radiator's sample
    /// rate, taken as zero before the first sample. The result has `n_samples` samples on
    /// the same time grid; it is zero before [`Radiator::first_arrival_sample`] (the sound
    /// has not arrived yet) and a start-up transient before [`Radiator::settled_sample`]
    /// (only part of the face heard). Retardation is a fractional delay by 6-point Lagrange
    /// interpolation per element.
    pub fn pressure(
        &self,
        accelerations: &[f64],
        n_samples: usize,
    ) -> Result<Vec<f64>, RadiationError> {
        let modes = self.modes();
        if accelerations.len() != modes * n_samples {
            return Err(RadiationError::Length {
                modes,
                samples: n_samples,
                found: accelerations.len(),
            });
        }
        self.fir.apply(accelerations, n_samples)
    }

    /// Steady-state pressure per unit modal acceleration amplitude of mode `mode` at
    /// `frequency` (Hz), Pa/(m s⁻² √kg): with q̈ₘ(t) = Re{Q e^{iωt}}, the pressure is
    /// p(t) = Re{H Q e^{iωt}}, H = ρ₀/(2π) Σₑ Aₑ Wₘ(rₑ) cos(n θₑ) e^{−ikRₑ}/Rₑ (sin(n θₑ) for
    /// a partner), exact on the mesh (no interpolation). `None` if `mode` is out of range.
    pub fn transfer(&self, mode: usize, frequency: f64) -> Option<Complex<f64>> {
        if mode >= self.modes() {
            return None;
        }
        let kernel = self.kernel(frequency);
        Some(self.transfer_with(mode, &kernel))
    }

    /// [`Radiator::transfer`] for every mode, in mode order (the propagation terms are
    /// computed once for all modes).
    pub fn transfers(&self, frequency: f64) -> Vec<Complex<f64>> {
        let kernel = self.kernel(frequency);
        (0..self.modes())
            .map(|m| self.transfer_with(m, &kernel))
            .collect()
    }

    /// e^{−ikRₑ}/Rₑ for every element, ring-major.
    fn kernel(&self, frequency: f64) -> Vec<Complex<f64>> {
        let k = 2.0 * PI * frequency / self.air.speed_of_sound;
        self.distances
            .iter()
            .map(|&r| {
                let (s, c) = (k * r).sin_cos();
                Complex::new(c, -s) / r
            })
            .collect()
    }

    fn transfer_with(&self, mode: usize, kernel: &[Complex<f64>]) -> Complex<f64> {
        let (n, member) = (self.nodal_diameters[mode], self.members[mode]);
        let segments = self.mesh.segments();
        let cosines: Vec<f64> = (0..segments)
            .map(|j| angular(n, member, self.mesh.segment_angle(j)))
            .collect();
        let weights = &self.ring_weights[mode * self.mesh.rings()..][..self.mesh.rings()];
        weights
            .iter()
            .zip(kernel.chunks_exact(segments))
            .map(|(&w, row)| {
                row.iter()
                    .zip(&cosines)
                    .map(|(g, &c)| g * c)
                    .sum::<Complex<f64>>()
                    * w
            })
            .sum()
    }
}

fn check_inputs(receiver: &Receiver, air: &Air, sample_rate: f64) -> Result<(), RadiationError> {
    let p = receiver.position;
    if !p.iter().all(|x| x.is_finite()) {
        return Err(RadiationError::input(
            "receiver position",
            "finite coordinates, m",
            format!("{p:?}"),
        ));
    }
    if p[1] <= 0.0 {
        return Err(RadiationError::input(
            "receiver lateral distance from the face (y)",
            "positive (in front of the radiating face), m",
            p[1],
        ));
    }
    if !(air.density.is_finite() && air.density > 0.0) {
        return Err(RadiationError::input(
            "air density",
            "positive, kg/m3",
            air.density,
        ));
    }
    if !(air.speed_of_sound.is_finite() && air.speed_of_sound > 0.0) {
        return Err(RadiationError::input(
            "speed of sound",
            "positive, m/s",
            air.speed_of_sound,
        ));
    }
    if !(sample_rate.is_finite() && sample_rate > 0.0) {
        return Err(RadiationError::input(
            "sample rate",
            "positive, Hz",
            sample_rate,
        ));
    }
    Ok(())
}

fn check_profile(mode: usize, face: &ModeFace) -> Result<(), RadiationError> {
    let fail = |problem: String| Err(RadiationError::Profile { mode, problem });
    if face.radii.is_empty() || face.radii.len() != face.axial.len() {
        return fail(format!(
            "{} radii and {} axial values (need the same, non-zero number)",
            face.radii.len(),
            face.axial.len()
        ));
    }
    if !face.radii.iter().chain(&face.axial).all(|x| x.is_finite()) {
        return fail("non-finite radius or axial value".to_string());
    }
    if face.radii.windows(2).any(|w| w[1] <= w[0]) {
        return fail("radii must be strictly increasing".to_string());
    }
    Ok(())
}

/// Per-mode FIR taps: `taps[m * len + j]` multiplies q̈ₘ delayed by `offset + j` samples.
struct Taps {
    offset: usize,
    len: usize,
    taps: Vec<f64>,
}

/// The angular factor of a mode's face at the mesh angle θ: cos(n θ), or for a partner
/// sin(n θ') with θ' = −θ.
///
/// The wheel's partner is defined as sin(n θ') with θ' measured from the contact in the
/// direction of rotation (`src/actuator/patch.rs`, where the patches' input to it is
/// computed). The mesh's θ runs from the contact towards +x, the rolling direction; a wheel
/// rolling towards +x turns about +y (its front goes down through the contact and back), so
/// the direction of rotation is −θ and the partner's face is −W(r) sin(n θ) here. (Abreast of
/// the wheel, x = 0, the receiver is on the face's mirror plane and every partner's
/// contributions cancel; the sign matters off that plane, relative to the cos member's.)
fn angular(n: u32, member: PairMember, angle: f64) -> f64 {
    let phase = f64::from(n) * angle;
    match member {
        PairMember::Cos => phase.cos(),
        PairMember::Sin => -phase.sin(),
    }
}

/// Gathers every element's weight Aₑ Wₘ cos(n θₑ)/Rₑ (sin for a partner) into the taps
/// around its delay Rₑ fs / c₀ (samples), by Lagrange interpolation over `LAGRANGE_POINTS`
/// samples.
fn modal_taps(
    mesh: &FaceMesh,
    nodal_diameters: &[u32],
    members: &[PairMember],
    ring_weights: &[f64],
    distances: &[f64],
    samples_per_metre: f64,
) -> Taps {
    let half = LAGRANGE_POINTS / 2 - 1;
    let first = |delay: f64| (delay.floor() as usize).saturating_sub(half);
    let (lo, hi) = distances
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), &r| {
            (lo.min(r), hi.max(r))
        });
    let offset = first(lo * samples_per_metre);
    let len = first(hi * samples_per_metre) + LAGRANGE_POINTS - offset;
    let modes = nodal_diameters.len();
    let rings = mesh.rings();
    let segments = mesh.segments();
    let mut taps = vec![0.0; modes * len];
    // cos(n θⱼ) (sin for partners), mode-major.
    let cosines: Vec<f64> = nodal_diameters
        .iter()
        .zip(members)
        .flat_map(|(&n, &member)| {
            (0..segments).map(move |j| angular(n, member, mesh.segment_angle(j)))
        })
        .collect();
    let mut coefficients = [0.0; LAGRANGE_POINTS];
    for i in 0..rings {
        for j in 0..segments {
            let r = distances[i * segments + j];
            let delay = r * samples_per_metre;
            let start = first(delay);
            lagrange(delay - start as f64, &mut coefficients);
            for m in 0..modes {
                let w = ring_weights[m * rings + i] * cosines[m * segments + j] / r;
                let row = &mut taps[m * len + start - offset..][..LAGRANGE_POINTS];
                for (t, c) in row.iter_mut().zip(&coefficients) {
                    *t += w * c;
                }
            }
        }
    }
    Taps { offset, len, taps }
}

/// Lagrange interpolation weights for the value at `x` from samples at 0, 1, ..,
/// `LAGRANGE_POINTS - 1`.
fn lagrange(x: f64, c: &mut [f64; LAGRANGE_POINTS]) {
    for (k, ck) in c.iter_mut().enumerate() {
        let mut v = 1.0;
        for l in 0..LAGRANGE_POINTS {
            if l != k {
                v *= (x - l as f64) / (k as f64 - l as f64);
            }
        }
        *ck = v;
    }
}
