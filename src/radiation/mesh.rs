//! The surface elements of the radiating face: rings by radius times angular segments.

use std::f64::consts::PI;

use super::{Air, RadiationError};

/// Elements per wavelength at the highest frequency: every element edge is below λ/6.
pub const ELEMENTS_PER_WAVELENGTH: f64 = 6.0;

/// Fewest rings of an automatic mesh (keeps the radial profile resolved at low frequencies).
const MIN_RINGS: usize = 8;

/// Fewest angular segments of an automatic mesh.
const MIN_SEGMENTS: usize = 16;

/// Angular segments per nodal diameter of the highest mode order, at least (so that
/// cos(n θ) is sampled 8 times per period).
const SEGMENTS_PER_NODAL_DIAMETER: usize = 8;

/// An annular face `inner_radius ≤ r ≤ outer_radius` split into `rings` equal radial steps
/// and `segments` equal angular steps. Element (i, j) has its centre at the mid radius of
/// ring i and the angle θⱼ = (j + ½) 2π/segments from the contact point, and the exact area
/// of its annular sector.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FaceMesh {
    inner_radius: f64,
    outer_radius: f64,
    rings: usize,
    segments: usize,
}

impl FaceMesh {
    /// A mesh with the given numbers of rings and segments. Radii in m, `0 ≤ inner < outer`.
    pub fn new(
        inner_radius: f64,
        outer_radius: f64,
        rings: usize,
        segments: usize,
    ) -> Result<Self, RadiationError> {
        if !(inner_radius.is_finite() && inner_radius >= 0.0) {
            return Err(RadiationError::input(
                "inner_radius",
                "a finite radius >= 0 m",
                inner_radius,
            ));
        }
        if !(outer_radius.is_finite() && outer_radius > inner_radius) {
            return Err(RadiationError::input(
                "outer_radius",
                "a finite radius above the inner radius, m",
                outer_radius,
            ));
        }
        if rings == 0 {
            return Err(RadiationError::input("rings", "at least 1", rings));
        }
        if segments == 0 {
            return Err(RadiationError::input("segments", "at least 1", segments));
        }
        Ok(Self {
            inner_radius,
            outer_radius,
            rings,
            segments,
        })
    }

    /// The largest element edge allowed at `highest_frequency` (Hz): λ/6, m.
    pub fn element_size_limit(air: &Air, highest_frequency: f64) -> f64 {
        air.speed_of_sound / (ELEMENTS_PER_WAVELENGTH * highest_frequency)
    }

    /// The coarsest mesh whose element edges (radial step, and arc length at the outer
    /// radius) are all below λ/6 at `highest_frequency` (Hz), with at least 8 rings, 16
    /// segments and 8 segments per nodal diameter of the highest mode order
    /// `max_nodal_diameters`.
    pub fn automatic(
        inner_radius: f64,
        outer_radius: f64,
        air: &Air,
        highest_frequency: f64,
        max_nodal_diameters: u32,
    ) -> Result<Self, RadiationError> {
        if !(highest_frequency.is_finite() && highest_frequency > 0.0) {
            return Err(RadiationError::input(
                "highest_frequency",
                "a positive frequency, Hz",
                highest_frequency,
            ));
        }
        if !(air.speed_of_sound.is_finite() && air.speed_of_sound > 0.0) {
            return Err(RadiationError::input(
                "speed_of_sound",
                "a positive speed, m/s",
                air.speed_of_sound,
            ));
        }
        // Validate the radii before using them in sizes.
        Self::new(inner_radius, outer_radius, 1, 1)?;
        let h = Self::element_size_limit(air, highest_frequency);
        // floor + 1 makes every edge strictly below h, also when the span is a multiple of h.
        let rings = (((outer_radius - inner_radius) / h) * (1.0 + 1e-12)).floor() as usize + 1;
        let arc = 2.0 * PI * outer_radius / h;
        let segments = (arc * (1.0 + 1e-12)).floor() as usize + 1;
        let by_order = SEGMENTS_PER_NODAL_DIAMETER * (max_nodal_diameters as usize + 1);
        Self::new(
            inner_radius,
            outer_radius,
            rings.max(MIN_RINGS),
            segments.max(MIN_SEGMENTS).max(by_order),
        )
    }

    /// Inner radius, m.
    pub fn inner_radius(&self) -> f64 {
        self.inner_radius
    }

    /// Outer radius, m.
    pub fn outer_radius(&self) -> f64 {
        self.outer_radius
    }

    /// Number of rings.
    pub fn rings(&self) -> usize {
        self.rings
    }

    /// Number of angular segments.
    pub fn segments(&self) -> usize {
        self.segments
    }

    /// Number of elements, rings × segments.
    pub fn len(&self) -> usize {
        self.rings * self.segments
    }

    /// Whether the mesh has no elements (never, for a mesh built by `new`).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Radial step, m.
    pub fn radial_step(&self) -> f64 {
        (self.outer_radius - self.inner_radius) / self.rings as f64
    }

    /// The longest element edge: the radial step or the outer arc, m.
    pub fn largest_element_size(&self) -> f64 {
        let arc = 2.0 * PI * self.outer_radius / self.segments as f64;
        self.radial_step().max(arc)
    }

    /// Mid radius of ring `i`, m.
    pub fn ring_radius(&self, i: usize) -> f64 {
        self.inner_radius + (i as f64 + 0.5) * self.radial_step()
    }

    /// Area of one element of ring `i` (an annular sector), m².
    pub fn element_area(&self, i: usize) -> f64 {
        let r0 = self.inner_radius + i as f64 * self.radial_step();
        let r1 = r0 + self.radial_step();
        PI * (r1 * r1 - r0 * r0) / self.segments as f64
    }

    /// Angle of the centre of segment `j` from the contact point, rad.
    pub fn segment_angle(&self, j: usize) -> f64 {
        (j as f64 + 0.5) * 2.0 * PI / self.segments as f64
    }

    /// Position of the centre of element (i, j), m, in wheel coordinates (x, y, z) with the
    /// face in y = 0 and θ = 0 pointing down to the contact.
    pub fn element_centre(&self, i: usize, j: usize) -> [f64; 3] {
        let r = self.ring_radius(i);
        let (s, c) = self.segment_angle(j).sin_cos();
        [r * s, 0.0, -r * c]
    }
}
