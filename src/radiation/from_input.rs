//! The radiation components built from the problem's `[radiation]` section: the receiver in
//! wheel-centre coordinates, the air, the face mesh and the radiator (Eq 14, MODEL.md Sec 8).

use super::{Air, FaceMesh, ModeFace, RadiationError, Radiator, Receiver};
use crate::problem::radiation::RadiationInput;
use crate::wheel::PairMember;

impl Receiver {
    /// The receiver of `input` in wheel-centre coordinates (x along the track, y lateral
    /// from the radiating face towards the receiver, z up), for a wheel whose centre is
    /// `rolling_radius` (m) above the rail head.
    pub fn from_input(input: &RadiationInput, rolling_radius: f64) -> Receiver {
        Receiver {
            position: [
                input.along_track_offset,
                input.lateral_distance - input.wheel_lateral_position,
                input.receiver_height - rolling_radius,
            ],
        }
    }
}

impl Air {
    /// The air of `input`.
    pub fn from_input(input: &RadiationInput) -> Air {
        Air {
            density: input.air_density,
            speed_of_sound: input.speed_of_sound,
        }
    }
}

impl FaceMesh {
    /// The face mesh of `input` for an annular face `inner_radius ..= outer_radius` (m)
    /// and modes up to `max_nodal_diameters`: automatic for the band top (`band_hz[1]`),
    /// with `rings` and `segments` taken from the file where given.
    pub fn from_input(
        input: &RadiationInput,
        inner_radius: f64,
        outer_radius: f64,
        max_nodal_diameters: u32,
    ) -> Result<FaceMesh, RadiationError> {
        let auto = FaceMesh::automatic(
            inner_radius,
            outer_radius,
            &Air::from_input(input),
            input.band_hz[1],
            max_nodal_diameters,
        )?;
        FaceMesh::new(
            inner_radius,
            outer_radius,
            input.rings.unwrap_or(auto.rings()),
            input.segments.unwrap_or(auto.segments()),
        )
    }
}

impl Radiator {
    /// The radiator of `input` for the wheel's face modes (`faces`, in the order of the
    /// modal accelerations, with each mode's pair member: `members[m]` = sin is the
    /// partner's face W(r) sin(n theta); shorter than `faces`: the rest are cos members),
    /// its radiating face `inner_radius ..= outer_radius` (m), its `rolling_radius` (m)
    /// and the simulation's `sample_rate` (Hz).
    pub fn from_input(
        input: &RadiationInput,
        faces: &[ModeFace],
        members: &[PairMember],
        [inner_radius, outer_radius]: [f64; 2],
        rolling_radius: f64,
        sample_rate: f64,
    ) -> Result<Radiator, RadiationError> {
        let max_n = faces.iter().map(|f| f.nodal_diameters).max().unwrap_or(0);
        let mesh = FaceMesh::from_input(input, inner_radius, outer_radius, max_n)?;
        Radiator::with_mesh_members(
            faces,
            members,
            mesh,
            &Receiver::from_input(input, rolling_radius),
            &Air::from_input(input),
            sample_rate,
        )
    }
}
