//! `[track.vertical]`, `[track.lateral]`, `[track] support_damping`: the discrete rail
//! supports, pad, sleeper mass and ballast (paper Table 6).
//!
//! Table 6 gives the values per rail seat (one pad, the half sleeper under one rail, the
//! ballast under that half): 162 kg is consistent with half of a ~320 kg monobloc concrete
//! sleeper, and the pad values are typical single-pad values. The paper's units row reads "KN.s/m" and "KN.m"; these are
//! kN s/m and kN m/rad, so C_p = 87.5 kN s/m = 87.5e3 N s/m and K_pr = 654 kN m/rad.
//!
//! Every damping value of Table 6 is C = η K / (1000 rad/s) with the loss factors of
//! Vincent & Thompson (1995): η = 0.25 for the pads (87.5e3 = 0.25 x 350e6 / 1000, likewise
//! 12.5e3 and 163.5), 1.0 for the vertical and 0.6 for the lateral ballast. The paper uses
//! them as viscous dashpots (the default, [`SupportDamping::Viscous`]), which makes the pads
//! far more damped than the hysteretic original above ~160 Hz; [`SupportDamping::Hysteretic`]
//! recovers the constant loss factor (the damping term uses the reference frequency instead
//! of ω).
//!
//! Schema only: the supports' dynamic stiffness (MODEL.md Sec 5) is the track's.

use serde::{Deserialize, Serialize};

/// How the damping values act.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SupportDamping {
    /// Viscous dashpots, force c v (the paper's model). Default.
    #[default]
    Viscous,
    /// Hysteretic: k (1 + i η) with η = c ω_ref / k, ω_ref in rad/s (1000 rad/s for Table 6).
    Hysteretic {
        /// Reference angular frequency ω_ref, rad/s.
        reference_angular_frequency: f64,
    },
}

/// Vertical support parameters per rail seat (paper Table 6, row 2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VerticalSupport {
    /// Pad stiffness K_p, N/m. Paper Table 6: 350 MN/m.
    pub pad_stiffness: f64,
    /// Pad damping C_p, N s/m. Paper Table 6: 87.5 kN s/m.
    pub pad_damping: f64,
    /// Sleeper mass per rail seat M_s, kg. Paper Table 6: 162 kg.
    pub sleeper_mass: f64,
    /// Ballast stiffness K_b, N/m. Paper Table 6: 50 MN/m.
    pub ballast_stiffness: f64,
    /// Ballast damping C_b, N s/m. Paper Table 6: 50 kN s/m.
    pub ballast_damping: f64,
}

impl VerticalSupport {
    /// Paper Table 6, row 2 (vertical).
    pub fn paper_table6() -> Self {
        Self {
            pad_stiffness: 350e6,
            pad_damping: 87.5e3,
            sleeper_mass: 162.0,
            ballast_stiffness: 50e6,
            ballast_damping: 50e3,
        }
    }
}

/// Lateral support parameters per rail seat (paper Table 6, row 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LateralSupport {
    /// Lateral pad stiffness K_p, N/m. Paper Table 6: 50 MN/m.
    pub pad_stiffness: f64,
    /// Lateral pad damping C_p, N s/m. Paper Table 6: 12.5 kN s/m.
    pub pad_damping: f64,
    /// Rotational (roll) pad stiffness K_pr about the rail axis, N m/rad. Paper Table 6:
    /// 654 kN m/rad (= 350 MN/m x b²/12 with the 150 mm foot width b).
    pub pad_rotational_stiffness: f64,
    /// Rotational pad damping C_pr, N m s/rad. Paper Table 6: 163.5 N m s.
    pub pad_rotational_damping: f64,
    /// Sleeper mass per rail seat M_s, kg. Paper Table 6: 162 kg.
    pub sleeper_mass: f64,
    /// Lateral ballast stiffness K_b, N/m. Paper Table 6: 80 MN/m.
    pub ballast_stiffness: f64,
    /// Lateral ballast damping C_b, N s/m. Paper Table 6: 48 kN s/m.
    pub ballast_damping: f64,
}

impl LateralSupport {
    /// Paper Table 6, row 1 (lateral).
    pub fn paper_table6() -> Self {
        Self {
            pad_stiffness: 50e6,
            pad_damping: 12.5e3,
            pad_rotational_stiffness: 654e3,
            pad_rotational_damping: 163.5,
            sleeper_mass: 162.0,
            ballast_stiffness: 80e6,
            ballast_damping: 48e3,
        }
    }
}
