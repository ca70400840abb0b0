//! The unit of each key of the problem file, for messages of the parse stage: a value of the
//! wrong type or a range of the wrong length is reported with the unit its key is in
//! ("expected a number in Hz"). The checks of physical sense name their units themselves.
//!
//! A key's unit follows from its name's suffix where it has one (`_hz`, `_kmh`, `_db`, ...),
//! else from the table below; keys without a unit (counts, names, switches) are in neither.

/// Units by key-name suffix.
const SUFFIXES: &[(&str, &str)] = &[
    ("_hz", "Hz"),
    ("_kmh", "km/h"),
    ("_db", "dB"),
    ("_deg", "degrees"),
    ("_v", "V"),
    ("_s", "s"),
    ("_m", "m"),
    ("_t", "t"),
    ("_factor", "(factor)"),
];

/// Units of keys whose name has no unit suffix, by key name (the same name has the same
/// unit in every table of the schema).
const KEYS: &[(&str, &str)] = &[
    ("air_density", "kg/m^3"),
    ("along_track_offset", "m"),
    ("amplitude_v_by_actuator", "V"),
    ("analysis_window", "s"),
    ("ballast_damping", "N s/m"),
    ("ballast_stiffness", "N/m"),
    ("bandwidth_range", "(relative)"),
    ("bias", "V"),
    ("bond_shear_modulus", "Pa"),
    ("bond_thickness", "m"),
    ("bore_radius", "m"),
    ("cant", "m"),
    ("capacitance", "F"),
    ("centroid_height", "m"),
    ("contact_offset", "m"),
    ("d31", "m/V"),
    ("d33", "m/V"),
    ("decay_coefficient", "s/m"),
    ("decay_velocities", "m/s"),
    ("density", "kg/m^3"),
    ("depolarisation_field", "V/m"),
    ("diameter", "m"),
    ("distance_from_contact", "m"),
    ("duration", "s"),
    ("element_size", "m"),
    ("flange_height", "m"),
    ("flange_width", "m"),
    ("free_stroke", "m"),
    ("heat_transfer_coefficient", "W/(m^2 K)"),
    ("hub_length", "m"),
    ("hub_position", "m"),
    ("hub_radius", "m"),
    ("inner_radius", "m"),
    ("lateral_distance", "m"),
    ("lateral_impulse", "N s"),
    ("layer_thickness", "m"),
    ("length", "m"),
    ("max_blocked_stress", "Pa"),
    ("max_current", "A"),
    ("max_elongation", "m"),
    ("max_field", "V/m"),
    ("max_temperature_rise", "K"),
    ("memory_time", "s"),
    ("mount_stiffness", "N/m"),
    ("normal_force", "N"),
    ("outer_radius", "m"),
    ("pad_damping", "N s/m"),
    ("pad_stiffness", "N/m"),
    ("r_max", "m"),
    ("r_min", "m"),
    ("radius", "m"),
    ("rail_head_above_ground", "m"),
    ("rail_head_radius", "m"),
    ("rail_shear_strength", "Pa"),
    ("rail_young_modulus", "Pa"),
    ("receiver_distance", "m"),
    ("receiver_height", "m"),
    ("rim_thickness", "m"),
    ("rim_width", "m"),
    ("rms_force", "N"),
    ("rolling_radius", "m"),
    ("s11", "m^2/N"),
    ("s33", "m^2/N"),
    ("sleeper_mass", "kg"),
    ("sleeper_spacing", "m"),
    ("spacing", "m"),
    ("span", "m"),
    ("speed_of_sound", "m/s"),
    ("stiffness", "N/m"),
    ("thickness", "m"),
    ("time_step", "s"),
    ("tracking_error", "(relative)"),
    ("vehicle_length", "m"),
    ("voltage_range", "V"),
    ("web_position", "m"),
    ("web_thickness", "m"),
    ("wheel_frequency_shift", "(relative)"),
    ("wheel_from_front", "m"),
    ("wheel_lateral_position", "m"),
    ("wheel_shear_strength", "Pa"),
    ("wheel_young_modulus", "Pa"),
    ("width_back", "m"),
    ("width_front", "m"),
    ("young_modulus", "Pa"),
    ("z_max", "m"),
    ("z_min", "m"),
];

/// The unit of the key at a dotted path (`radiation.band_hz[0]`: Hz), if it has one. A key
/// without a unit of its own takes its table's (`design.amplitude_v_by_actuator.rail-stack`:
/// V).
pub fn unit_of(path: &str) -> Option<&'static str> {
    let mut keys = path.rsplit('.').map(|k| k.split('[').next().unwrap_or(k));
    let leaf = keys.next()?;
    key_unit(leaf).or_else(|| keys.next().and_then(key_unit))
}

fn key_unit(key: &str) -> Option<&'static str> {
    if let Some((_, unit)) = KEYS.iter().find(|(k, _)| *k == key) {
        return Some(unit);
    }
    SUFFIXES
        .iter()
        .find(|(suffix, _)| key.len() > suffix.len() && key.ends_with(suffix))
        .map(|(_, unit)| *unit)
}

/// `text` followed by the unit of the key at `path`: ` in Hz`, or ` (factor)` for a
/// dimensionless kind; nothing where the key has no unit.
pub fn with_unit(text: &str, path: &str) -> String {
    match unit_of(path) {
        Some(unit) if unit.starts_with('(') => format!("{text} {unit}"),
        Some(unit) => format!("{text} in {unit}"),
        None => text.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_come_from_the_suffix_the_table_or_the_parent_table() {
        assert_eq!(unit_of("radiation.band_hz[0]"), Some("Hz"));
        assert_eq!(unit_of("operating.speed_kmh"), Some("km/h"));
        assert_eq!(unit_of("contact.friction.decay_velocities"), Some("m/s"));
        assert_eq!(unit_of("wheel.geometry.rim_thickness"), Some("m"));
        assert_eq!(
            unit_of("design.amplitude_v_by_actuator.rail-stack"),
            Some("V")
        );
        assert_eq!(
            unit_of("robust.uncertain.memory_time_factor"),
            Some("(factor)")
        );
        assert_eq!(unit_of("seed"), None);
        assert_eq!(unit_of("actuators.entry[1].count"), None);
        assert_eq!(with_unit("a number", "radiation.band_hz"), "a number in Hz");
        assert_eq!(
            with_unit("a number", "robust.uncertain.tracking_error"),
            "a number (relative)"
        );
    }
}
