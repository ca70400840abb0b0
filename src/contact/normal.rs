//! Normal contact force from the change of compression (Eq 7).
//!
//! With dw = w3_wheel - w3_rail the change of compression from the static state (m, positive
//! when the bodies are pressed together harder):
//!
//! - linear (Eq 7): F3 = N + k_H dw, stiffness k_H;
//! - nonlinear Hertz: F3 = N ((delta0 + dw)/delta0)^{3/2}, stiffness (3N/(2 delta0)) sqrt(..).
//!
//! When the law would give F3 <= 0 the bodies separate: the force is 0, the stiffness 0 and
//! `in_contact` is false. The caller must count and report these steps; the force is never
//! clipped silently.

/// Which normal law the simulation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum NormalLaw {
    /// Linearised Hertz spring about the static load (Eq 7, the paper's choice).
    Linear,
    /// The nonlinear Hertz law F3 ~ delta^{3/2}.
    Hertz,
}

/// The normal force at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalForce {
    /// Normal force F3 >= 0, N.
    pub force: f64,
    /// Tangent stiffness dF3/d(dw), N/m (0 when separated).
    pub stiffness: f64,
    /// False when the law would give F3 <= 0 (loss of contact).
    pub in_contact: bool,
}

/// The normal spring of the contact, frozen at the static load.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NormalContact {
    /// The law.
    pub law: NormalLaw,
    /// Static normal force N, N.
    pub static_force: f64,
    /// Linearised Hertz stiffness k_H = 3N/(2 delta0), N/m.
    pub stiffness: f64,
    /// Static approach delta0, m.
    pub approach: f64,
}

impl NormalContact {
    /// F3, its stiffness and whether the bodies touch, at compression change `dw` (m).
    #[inline]
    pub fn evaluate(&self, compression_change: f64) -> NormalForce {
        let separated = NormalForce {
            force: 0.0,
            stiffness: 0.0,
            in_contact: false,
        };
        match self.law {
            NormalLaw::Linear => {
                let force = self.static_force + self.stiffness * compression_change;
                if force > 0.0 {
                    NormalForce {
                        force,
                        stiffness: self.stiffness,
                        in_contact: true,
                    }
                } else {
                    separated
                }
            }
            NormalLaw::Hertz => {
                let ratio = (self.approach + compression_change) / self.approach;
                if ratio > 0.0 {
                    let root = ratio.sqrt();
                    NormalForce {
                        force: self.static_force * ratio * root,
                        stiffness: self.stiffness * root,
                        in_contact: true,
                    }
                } else {
                    separated
                }
            }
        }
    }
}
