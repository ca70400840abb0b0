//! Sound radiation from the wheel face (Eq 14, MODEL.md Sec 8).
//!
//! The pressure at a receiver P is the Rayleigh integral of the face's axial acceleration,
//! evaluated at the retarded time (Eq 14):
//!
//! ```text
//! p(P, t) = ρ₀/(2π) ∫ ẅ₂(r, θ, t − R/c₀) / R dA  ≈  ρ₀/(2π) Σₑ (Aₑ/Rₑ) aₑ(t − Rₑ/c₀)
//! ```
//!
//! **Baffled-plane assumption.** The factor ρ₀/(2π) (twice the free-field monopole factor
//! ρ₀/(4π)) is exact for a plane surface set in an infinite rigid baffle: the face radiates
//! into the half space in front of it and the back face and the rim are ignored. A real wheel
//! is an unbaffled plate; where the acoustic wavelength exceeds the wheel size the flow round
//! the rim cancels part of the radiation (dipole short-circuit), so below roughly
//! c₀/(2π a) ≈ 120 Hz for a 920 mm wheel this model overestimates the pressure. At the squeal
//! frequencies (250 Hz – 5 kHz, ka ≈ 2 – 40) the baffled model is the standard engineering
//! approximation, and it is the one the paper uses (Eq 14).
//!
//! The face acceleration is a modal superposition,
//! `a(r, θ, t) = Σₘ Wₘ(r) cos(nₘ θ) q̈ₘ(t)`, with `Wₘ` the mode's axial face profile per
//! unit modal coordinate ([`ModeFace`]) and θ measured from the contact point (the bottom of
//! the wheel). A sin(nθ) partner of a pair, kept where wheel patches excite it, has the face
//! `Wₘ(r) sin(nₘ θ')` with θ' in the direction of rotation, = −θ
//! ([`Radiator::with_mesh_members`]); abreast of the wheel its contributions cancel by
//! symmetry. The face is split into rings × angular segments ([`FaceMesh`]), each element
//! smaller than a sixth of the wavelength at the highest frequency analysed.
//!
//! Coordinates (metres, origin at the wheel centre on the radiating face): x along the track
//! (rolling direction), y along the wheel axis, positive from the face towards the receiver,
//! z vertical up. The face lies in the plane y = 0; an element at radius r and angle θ sits at
//! (r sin θ, 0, −r cos θ), so θ = 0 is the contact point below the centre.
//!
//! Directivity matters at the standard receiver: 7.5 m from the track and abreast of the
//! wheel, the receiver is only ≈ 9° off the wheel axis, and a mode with n ≥ 1 nodal
//! diameters radiates nothing exactly on the axis (its cos(nθ) contributions cancel, for any
//! axisymmetric radiator, baffled or not). For the (2,0) mode at 365 Hz with a rim velocity
//! of 1 mm/s the model gives ≈ 24 dB abreast of the wheel, 35 dB at 2.5 m and 43 dB at 5 m
//! along the track (58.6 dB for a rigid axial motion of the face): the along-track offset
//! (`[radiation] along_track_offset`) changes squeal levels by 20 dB.
//!
//! Two evaluations share the same elements:
//! - [`Radiator::pressure`], the time series: per mode, the element weights are gathered into
//!   one finite impulse response whose taps carry each element's retardation as a fractional
//!   delay by 6-point Lagrange interpolation (exact for delays that fall on a sample; the
//!   complex response error of the delay is below 2e-5 at a sixteenth of the sample rate and
//!   below 3e-4 at a tenth, the problem's least sample rate); the filters are applied by FFT
//!   overlap-save, summed over modes in the frequency domain.
//! - [`Radiator::transfer`], the steady state: the exact complex pressure per unit modal
//!   acceleration amplitude at one frequency (no interpolation), for tests and stability
//!   reports.

pub mod bem;
mod convolve;
pub mod far_field;
mod from_input;
mod mesh;
pub mod passby;
pub mod rail;
mod rayleigh;
pub mod wheel_bem;

pub use far_field::BaffledFarField;
pub use mesh::FaceMesh;
pub use rayleigh::Radiator;

/// Complex numbers of the steady-state transfer functions (re-exported from `realfft`).
pub use realfft::num_complex::Complex;

/// The far field of a wheel's modes: per unit modal acceleration, the pressure far away in
/// the direction ê is `coefficient · e^{−ikR}/R` (time dependence e^{+iωt}). Two models:
/// the baffled face in closed form ([`BaffledFarField`]) and the unbaffled wheel by
/// boundary elements.
pub trait ModalFarField: std::fmt::Debug + Send + Sync {
    /// Number of modes, in the order of the modal accelerations.
    fn modes(&self) -> usize;
    /// An upper bound of |coefficient| of mode `mode` over every direction and frequency of
    /// the model, Pa m per (m/s² √kg): it decides which modes and bins a pass-by can skip.
    fn bound(&self, mode: usize) -> f64;
    /// The far-field coefficient of mode `mode` at `frequency` (Hz) in the unit direction
    /// `direction` (wheel-centre coordinates: x along the track, y along the axis towards the
    /// receiver's side, z up), Pa m per (m/s² √kg).
    fn coefficient(&self, mode: usize, frequency: f64, direction: [f64; 3]) -> Complex<f64>;
    /// |coefficient|² of every (mode, frequency) of `pairs` in one `direction`, into `out`
    /// (cleared first), (Pa m per (m/s² √kg))². A model overrides it to do the direction's
    /// own work once; the values must equal `coefficient(m, f, direction).norm_sqr()`.
    fn norms_squared(&self, direction: [f64; 3], pairs: &[(usize, f64)], out: &mut Vec<f64>) {
        out.clear();
        out.extend(
            pairs
                .iter()
                .map(|&(m, f)| self.coefficient(m, f, direction).norm_sqr()),
        );
    }
}

/// A built wheel far field: one of the two models of [`ModalFarField`], as a value that can
/// be cloned, compared and stored (the model-build cache keeps it).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub enum WheelFarField {
    /// The baffled face in closed form.
    Baffled(BaffledFarField),
    /// The unbaffled wheel by boundary elements, the baffled face above their top.
    Bem(wheel_bem::WheelBemFarField),
}

impl WheelFarField {
    fn model(&self) -> &dyn ModalFarField {
        match self {
            Self::Baffled(f) => f,
            Self::Bem(f) => f,
        }
    }
}

impl ModalFarField for WheelFarField {
    fn modes(&self) -> usize {
        self.model().modes()
    }

    fn bound(&self, mode: usize) -> f64 {
        self.model().bound(mode)
    }

    fn coefficient(&self, mode: usize, frequency: f64, direction: [f64; 3]) -> Complex<f64> {
        self.model().coefficient(mode, frequency, direction)
    }

    fn norms_squared(&self, direction: [f64; 3], pairs: &[(usize, f64)], out: &mut Vec<f64>) {
        self.model().norms_squared(direction, pairs, out)
    }
}

/// The propagation medium.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Air {
    /// Density ρ₀, kg/m³. Default 1.21 kg/m³ (air at 20 °C, MODEL.md Sec 8).
    pub density: f64,
    /// Speed of sound c₀, m/s. Default 343 m/s (air at 20 °C, MODEL.md Sec 8).
    pub speed_of_sound: f64,
}

impl Default for Air {
    fn default() -> Self {
        Self {
            density: 1.21,
            speed_of_sound: 343.0,
        }
    }
}

/// The receiver (microphone) position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Receiver {
    /// Position relative to the wheel centre on the radiating face, m: x along the track,
    /// y along the wheel axis (lateral, positive away from the face towards the receiver),
    /// z vertical up. Must have y > 0 (in front of the face).
    pub position: [f64; 3],
}

/// One mode's axial motion of the radiating face.
///
/// The axial displacement per unit modal coordinate is `axial(r) · cos(n θ)`, θ measured from
/// the contact point (the mode's antinode is at the contact). `axial` is interpolated
/// linearly in radius between the given points.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeFace {
    /// Number of nodal diameters n.
    pub nodal_diameters: u32,
    /// Radii of the profile points, m, strictly increasing; they must cover the radiating
    /// face (checked at the element centres).
    pub radii: Vec<f64>,
    /// Axial displacement of the face at each radius per unit (mass-normalised) modal
    /// coordinate, 1/√kg; positive along +y, towards the receiver.
    pub axial: Vec<f64>,
}

impl ModeFace {
    /// The profile W(r) at radius `r` by linear interpolation (`None` outside the profile).
    pub fn profile_at(&self, r: f64) -> Option<f64> {
        let first = *self.radii.first()?;
        let last = *self.radii.last()?;
        let slack = 1e-9 * last.abs().max(1.0);
        if r < first - slack || r > last + slack {
            return None;
        }
        if self.radii.len() == 1 {
            return self.axial.first().copied();
        }
        let r = r.clamp(first, last);
        let i = self
            .radii
            .partition_point(|&x| x <= r)
            .clamp(1, self.radii.len() - 1);
        let (r0, r1) = (self.radii[i - 1], self.radii[i]);
        let (w0, w1) = (self.axial[i - 1], self.axial[i]);
        Some(w0 + (w1 - w0) * (r - r0) / (r1 - r0))
    }
}

/// Errors of the radiation model.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum RadiationError {
    /// A geometric or physical input is out of range.
    #[error("radiation: {what} must be {expected}, found {found}")]
    Input {
        /// The quantity.
        what: String,
        /// What is acceptable, with the unit.
        expected: String,
        /// The value given.
        found: String,
    },
    /// A mode's face profile is malformed or does not cover the face.
    #[error("radiation: mode {mode}: {problem}")]
    Profile {
        /// Index of the mode in the list given.
        mode: usize,
        /// What is wrong.
        problem: String,
    },
    /// The modal accelerations do not have the length `modes × samples`.
    #[error("radiation: {found} acceleration samples for {modes} modes x {samples} samples")]
    Length {
        /// Number of modes of the radiator.
        modes: usize,
        /// Samples per mode requested.
        samples: usize,
        /// Length of the slice given.
        found: usize,
    },
    /// The FFT library refused a buffer (an internal inconsistency).
    #[error("radiation: FFT failed: {0}")]
    Fft(String),
}

impl RadiationError {
    pub(crate) fn input(what: &str, expected: &str, found: impl std::fmt::Display) -> Self {
        Self::Input {
            what: what.to_string(),
            expected: expected.to_string(),
            found: found.to_string(),
        }
    }
}
