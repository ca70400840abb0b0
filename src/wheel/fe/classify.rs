//! Classification of computed modes: family from the kinetic-energy split between the
//! displacement components, nodal circles m as the order within (n, family).

use super::assembly::System;
use crate::wheel::ModeFamily;

/// Kinetic-energy fractions (u_r, u_theta, u_z) of an M-normalised vector; they sum to 1
/// because the consistent mass matrix couples only like components.
pub fn energy_fractions(sys: &System, x: &[f64], component_of: &[u8]) -> [f64; 3] {
    let mut parts = [0.0; 3];
    let mut masked = vec![0.0; x.len()];
    for (d, part) in parts.iter_mut().enumerate() {
        for (e, v) in masked.iter_mut().enumerate() {
            *v = if component_of[e] as usize == d {
                x[e]
            } else {
                0.0
            };
        }
        *part = sys.mass.form(&masked, &masked);
    }
    let total: f64 = parts.iter().sum();
    if total > 0.0 {
        parts.iter_mut().for_each(|p| *p /= total);
    }
    parts
}

/// The family of a mode with energy fractions (r, theta, z): the component holding more than
/// half of the kinetic energy, `Other` if none does.
pub fn family(fractions: [f64; 3]) -> ModeFamily {
    let [r, t, z] = fractions;
    if z > 0.5 {
        ModeFamily::Axial
    } else if r > 0.5 {
        ModeFamily::Radial
    } else if t > 0.5 {
        ModeFamily::Circumferential
    } else {
        ModeFamily::Other
    }
}

/// Sets each mode's nodal-circle index m ([`nodal_circles`] of its (n, family)).
pub fn number_nodal_circles(modes: &mut [super::FeMode]) {
    let keys: Vec<_> = modes.iter().map(|m| (m.n, m.family)).collect();
    for (mode, m) in modes.iter_mut().zip(nodal_circles(&keys)) {
        mode.m = m;
    }
}

/// Nodal-circle index m of each mode: 0, 1, 2, ... in ascending frequency within each
/// (n, family) group. `keys[i] = (n, family)`, modes given in ascending frequency per n.
pub fn nodal_circles(keys: &[(u32, ModeFamily)]) -> Vec<u32> {
    let mut count: Vec<((u32, ModeFamily), u32)> = Vec::new();
    keys.iter()
        .map(|key| match count.iter_mut().find(|(k, _)| k == key) {
            Some((_, c)) => {
                *c += 1;
                *c - 1
            }
            None => {
                count.push((*key, 1));
                0
            }
        })
        .collect()
}
