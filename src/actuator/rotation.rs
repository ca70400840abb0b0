//! Wheel patches that turn with the wheel: the sin(n theta) partner modes they excite and the
//! time-varying modal input of rotating patches (paper Eq 16, MODEL.md Sec 4, 7).
//!
//! The squealing standing wave is fixed relative to the contact (wheel rotation is otherwise
//! neglected, `src/wheel/mod.rs`), so a mode pair is cos(n theta) / sin(n theta) in a frame
//! that does not turn, theta from the contact in the direction of rotation. Patch i, at
//! theta_i at t = 0, sits at theta_i + Omega t (Omega = V / r0, [`super::patch::angular_speed`]).
//! With R = K_a [W'(r_outer) - W'(r_inner)] the radial factor, a = R sum_i p_i cos(n theta_i)
//! and b = R sum_i p_i sin(n theta_i) the frozen gains ([`PatchSet::pair_gains`]), the inputs
//! per volt are (angle-sum identities, phi = n Omega t)
//!
//! ```text
//! cos member:  R sum_i p_i cos(n (theta_i + Omega t)) = a cos(phi) - b sin(phi)
//! sin partner: R sum_i p_i sin(n (theta_i + Omega t)) = b cos(phi) + a sin(phi)
//! ```
//!
//! so a^2 + b^2, the pair's total input, does not change while each member's input swings at
//! n Omega. Frozen (t = 0), the inputs are a and b.
//!
//! **Which partners are kept** ([`partners_excited`]): the partner of a kept mode with n >= 1
//! is added to the wheel's modal set when the pair is driven at all (its circumferential
//! factors sum_i p_i cos / sin(n theta_i) are not both round-off, i.e. below
//! [`ROUND_OFF_FRACTION`] times the number of patches: evenly spaced patches leave 1e-16 on
//! the orders they cancel) and the partner's largest input per volt exceeds
//! [`PARTNER_GAIN_FRACTION`] of the largest input per volt of any mode of the set: with
//! rotation its input swings up to sqrt(a^2 + b^2), frozen it is |b|. The fraction (1e-3,
//! -60 dB in force) drops the partners far below the driven modes. Without a patch set no
//! partner is added and the modal set is the plain wheel's.
//!
//! **In the simulation** ([`RotationStepper`]) each driven mode's input is
//! c cos(n Omega t) + s sin(n Omega t) with constants c, s computed once; the phasors
//! e^{i n Omega t}, one per harmonic n, advance by a complex multiplication per step and are
//! reset to their exact values every [`RESYNC_STEPS`] steps, so the gains are those of the
//! formula to about 1e-13 at every sample (no piecewise-constant approximation).

use super::PatchSet;
use crate::wheel::{PairMember, WheelModel};

/// Fraction of the set's largest modal input per volt above which a partner is kept.
pub const PARTNER_GAIN_FRACTION: f64 = 1e-3;

/// Circumferential factor, per patch, below which a pair counts as not driven (round-off:
/// sum p_i sin(n theta_i) = 1e-16 for evenly spaced patches). Such a mode gets no partner
/// and is not rotated; it keeps its frozen input, as small.
pub const ROUND_OFF_FRACTION: f64 = 1e-9;

/// Steps between exact resets of the rotation phasors: the recurrence loses about two ulps
/// per step, so 1024 steps keep the phasor within about 5e-13 of cos / sin.
pub const RESYNC_STEPS: u64 = 1024;

impl PatchSet {
    /// The frozen (t = 0) inputs per volt (a, b) of the set on the cos(n theta) member and on
    /// the sin(n theta) partner of a pair with face slope `slope_at(r)` = W'(r) (Eq 16), in
    /// the unit of [`PatchSet::modal_force_per_volt`].
    pub fn pair_gains(&self, nodal_diameters: u32, slope_at: impl Fn(f64) -> f64) -> [f64; 2] {
        let radial = self.radial_factor(slope_at);
        [
            radial * self.circumferential_factor(nodal_diameters, 0.0),
            radial * self.circumferential_factor_partner(nodal_diameters, 0.0),
        ]
    }

    /// Whether the set drives a pair of order n at all: its circumferential factors are not
    /// both round-off (see [`ROUND_OFF_FRACTION`]).
    pub fn drives_order(&self, nodal_diameters: u32) -> bool {
        let c = self.circumferential_factor(nodal_diameters, 0.0);
        let s = self.circumferential_factor_partner(nodal_diameters, 0.0);
        c.hypot(s) > ROUND_OFF_FRACTION * self.patches.len() as f64
    }
}

/// Whether each mode's partner is excited by the patches (see the module doc): `gains[k]`
/// are the frozen (a, b) of mode k with `nodal_diameters[k]`, `driven[k]` whether the set
/// drives its order at all ([`PatchSet::drives_order`]), `rotating` whether the patches turn
/// in the simulation.
pub fn partners_excited(
    gains: &[[f64; 2]],
    driven: &[bool],
    nodal_diameters: &[u32],
    rotating: bool,
) -> Vec<bool> {
    let peak = |&[a, b]: &[f64; 2]| if rotating { a.hypot(b) } else { b.abs() };
    let largest = gains
        .iter()
        .zip(driven)
        .filter(|(_, &d)| d)
        .map(|(&[a, b], _)| {
            if rotating {
                a.hypot(b)
            } else {
                a.abs().max(b.abs())
            }
        })
        .fold(0.0, f64::max);
    gains
        .iter()
        .zip(driven)
        .zip(nodal_diameters)
        .map(|((g, &d), &n)| {
            d && n >= 1 && largest > 0.0 && peak(g) > PARTNER_GAIN_FRACTION * largest
        })
        .collect()
}

/// One mode's rotating input per volt: `cos * cos(n Omega t) + sin * sin(n Omega t)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RotatingInput {
    /// Index of the mode in the wheel's modal set.
    pub mode: usize,
    /// Nodal diameters n of the mode.
    pub nodal_diameters: u32,
    /// Coefficient of cos(n Omega t): the input at t = 0, per volt.
    pub cos: f64,
    /// Coefficient of sin(n Omega t), per volt.
    pub sin: f64,
}

/// The rotating patch inputs of a wheel's modal set.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PatchRotation {
    /// Angular speed of the wheel Omega, rad/s (V / r0).
    pub angular_speed: f64,
    /// The driven modes (every mode whose order the set drives, [`PatchSet::drives_order`],
    /// with a non-zero input).
    pub inputs: Vec<RotatingInput>,
}

impl PatchRotation {
    /// The rotating inputs of `set` on the modes of `wheel` (cos members and the partners it
    /// holds), at angular speed `angular_speed` (rad/s).
    pub fn new(set: &PatchSet, wheel: &WheelModel, angular_speed: f64) -> PatchRotation {
        let gains: Vec<[f64; 2]> = wheel
            .modes
            .iter()
            .map(|m| set.pair_gains(m.nodal_diameters, |r| m.face.slope_at(r)))
            .collect();
        let inputs = wheel
            .modes
            .iter()
            .zip(&gains)
            .enumerate()
            .filter(|(_, (m, &[a, b]))| {
                set.drives_order(m.nodal_diameters) && (a != 0.0 || b != 0.0)
            })
            .map(|(k, (m, &[a, b]))| {
                let (cos, sin) = match m.member {
                    PairMember::Cos => (a, -b),
                    PairMember::Sin => (b, a),
                };
                RotatingInput {
                    mode: k,
                    nodal_diameters: m.nodal_diameters,
                    cos,
                    sin,
                }
            })
            .collect();
        PatchRotation {
            angular_speed,
            inputs,
        }
    }

    /// Input per volt of entry `k` at time `time` (s), from the closed form.
    pub fn gain(&self, k: usize, time: f64) -> f64 {
        let i = &self.inputs[k];
        let (s, c) = (f64::from(i.nodal_diameters) * self.angular_speed * time).sin_cos();
        i.cos * c + i.sin * s
    }

    /// The stepper that gives every input at t = 0, h, 2h, .. (`time_step` h in s).
    pub fn stepper(&self, time_step: f64) -> RotationStepper {
        let n = self.inputs.len();
        let mut stepper = RotationStepper {
            mode: Vec::with_capacity(n),
            cos: Vec::with_capacity(n),
            sin: Vec::with_capacity(n),
            order: Vec::with_capacity(n),
            rate: Vec::new(),
            phasor_cos: Vec::new(),
            phasor_sin: Vec::new(),
            step_cos: Vec::new(),
            step_sin: Vec::new(),
            time_step,
            steps: 0,
        };
        for i in &self.inputs {
            let rate = f64::from(i.nodal_diameters) * self.angular_speed;
            let order = match stepper.rate.iter().position(|&r| r == rate) {
                Some(order) => order,
                None => {
                    let (s, c) = (rate * time_step).sin_cos();
                    stepper.rate.push(rate);
                    stepper.phasor_cos.push(1.0);
                    stepper.phasor_sin.push(0.0);
                    stepper.step_cos.push(c);
                    stepper.step_sin.push(s);
                    stepper.rate.len() - 1
                }
            };
            stepper.mode.push(i.mode);
            stepper.cos.push(i.cos);
            stepper.sin.push(i.sin);
            stepper.order.push(order);
        }
        stepper
    }
}

/// Steps the rotating inputs along the integrator's time grid without allocating.
///
/// One phasor e^{i n Omega t} per order n the set drives advances by a complex
/// multiplication per step and is reset from `sin_cos(n Omega t)` every [`RESYNC_STEPS`]
/// steps (the closed form's recurrence); each entry's input is its two constants times its
/// order's phasor.
#[derive(Debug, Clone)]
pub struct RotationStepper {
    /// Wheel mode of each entry.
    mode: Vec<usize>,
    /// Input per volt on cos(n Omega t) and on sin(n Omega t) of each entry.
    cos: Vec<f64>,
    sin: Vec<f64>,
    /// Index of each entry's order into the per-order vectors below.
    order: Vec<usize>,
    /// n Omega of each order, rad/s.
    rate: Vec<f64>,
    /// e^{i n Omega t} of each order at the current step: cos and sin parts.
    phasor_cos: Vec<f64>,
    phasor_sin: Vec<f64>,
    /// e^{i n Omega h} of each order.
    step_cos: Vec<f64>,
    step_sin: Vec<f64>,
    time_step: f64,
    steps: u64,
}

impl RotationStepper {
    /// Calls `apply(mode, input per volt)` for every driven mode at the current time.
    #[inline]
    pub fn current(&self, mut apply: impl FnMut(usize, f64)) {
        for (e, &mode) in self.mode.iter().enumerate() {
            apply(mode, self.gain(e));
        }
    }

    /// Moves one step on and calls `apply(mode, input per volt)` for every driven mode.
    #[inline]
    pub fn advance(&mut self, apply: impl FnMut(usize, f64)) {
        self.step();
        self.current(apply);
    }

    /// Moves one step on: the phasors advance, and [`RotationStepper::gain`] gives the
    /// inputs at the new time.
    #[inline]
    pub fn step(&mut self) {
        self.steps += 1;
        if self.steps.is_multiple_of(RESYNC_STEPS) {
            let t = self.steps as f64 * self.time_step;
            for (o, &rate) in self.rate.iter().enumerate() {
                let (s, c) = (rate * t).sin_cos();
                self.phasor_cos[o] = c;
                self.phasor_sin[o] = s;
            }
        } else {
            let (cr, sr) = (&self.step_cos, &self.step_sin);
            let (pc, ps) = (&mut self.phasor_cos, &mut self.phasor_sin);
            for o in 0..cr.len() {
                let (c, s) = (pc[o], ps[o]);
                pc[o] = c * cr[o] - s * sr[o];
                ps[o] = s * cr[o] + c * sr[o];
            }
        }
    }

    /// Input per volt of entry `e` at the current step.
    #[inline]
    pub fn gain(&self, e: usize) -> f64 {
        let o = self.order[e];
        self.cos[e] * self.phasor_cos[o] + self.sin[e] * self.phasor_sin[o]
    }

    /// The sums `sum_e w_e g_e(t)` over `entries` of three weights each (`weights[i]` for
    /// entry `entries[i]`), prepared to be taken order by order ([`OrderSums`]).
    pub fn order_sums(&self, entries: &[usize], weights: &[[f64; 3]]) -> OrderSums {
        let mut orders: Vec<Option<OrderSum>> = vec![None; self.rate.len()];
        for (&e, w) in entries.iter().zip(weights) {
            let o = orders[self.order[e]].get_or_insert(OrderSum {
                order: self.order[e],
                cos: [0.0; 3],
                sin: [0.0; 3],
            });
            for (c, &weight) in w.iter().enumerate() {
                o.cos[c] += weight * self.cos[e];
                o.sin[c] += weight * self.sin[e];
            }
        }
        OrderSums {
            orders: orders.into_iter().flatten().collect(),
        }
    }

    /// `base` plus the weighted sums of the inputs at the current step (see
    /// [`RotationStepper::order_sums`]).
    #[inline]
    pub fn weighted_sums(&self, sums: &OrderSums, base: [f64; 3]) -> [f64; 3] {
        let [mut a, mut b, mut c] = base;
        for o in &sums.orders {
            let (pc, ps) = (self.phasor_cos[o.order], self.phasor_sin[o.order]);
            a += o.cos[0] * pc + o.sin[0] * ps;
            b += o.cos[1] * pc + o.sin[1] * ps;
            c += o.cos[2] * pc + o.sin[2] * ps;
        }
        [a, b, c]
    }

    /// The wheel mode of each entry, in entry order.
    pub fn entry_modes(&self) -> &[usize] {
        &self.mode
    }

    /// Calls `mark(mode)` for every driven mode.
    pub fn modes(&self, mut mark: impl FnMut(usize)) {
        self.mode.iter().for_each(|&m| mark(m));
    }

    /// Time of the current step, s.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.time_step
    }
}

/// Weighted sums of the rotating inputs, gathered by order n.
///
/// A sum `sum_e w_e g_e(t)` over entries whose inputs are
/// `g_e = c_e cos(n_e Omega t) + s_e sin(n_e Omega t)` is
/// `sum_n C_n cos(n Omega t) + S_n sin(n Omega t)` with `C_n = sum_{e in n} w_e c_e`,
/// `S_n = sum_{e in n} w_e s_e` computed once: a few terms per step (one per order the set
/// drives) instead of one per driven mode.
#[derive(Debug, Clone)]
pub struct OrderSums {
    orders: Vec<OrderSum>,
}

#[derive(Debug, Clone)]
struct OrderSum {
    /// Index of the order in the stepper.
    order: usize,
    /// C_n and S_n of each of the three weights.
    cos: [f64; 3],
    sin: [f64; 3],
}

impl OrderSums {
    /// Number of orders.
    pub fn len(&self) -> usize {
        self.orders.len()
    }

    /// Whether no entry was summed.
    pub fn is_empty(&self) -> bool {
        self.orders.is_empty()
    }
}

/// A wheel fitted with a patch set: its modal set (with the excited partners), each mode's
/// frozen input per volt, and the rotating inputs when the patches turn.
#[derive(Debug, Clone)]
pub struct PatchedWheel {
    /// The modes: the wheel's, each excited partner right after its cos member.
    pub wheel: WheelModel,
    /// Input per volt of each mode at t = 0 (frozen: the only one), in modal-force units.
    pub input_per_volt: Vec<f64>,
    /// The rotating inputs (`None`: patches frozen at their t = 0 angles).
    pub rotation: Option<PatchRotation>,
}

impl PatchedWheel {
    /// Fits `set` to `wheel` (which already carries the patches' mass, if the solver could
    /// add it). `angular_speed`: Omega = V / r0 in rad/s if the patches rotate in the
    /// simulation, `None` to freeze them.
    pub fn new(set: &PatchSet, wheel: &WheelModel, angular_speed: Option<f64>) -> PatchedWheel {
        let gains: Vec<[f64; 2]> = wheel
            .modes
            .iter()
            .map(|m| set.pair_gains(m.nodal_diameters, |r| m.face.slope_at(r)))
            .collect();
        let orders: Vec<u32> = wheel.modes.iter().map(|m| m.nodal_diameters).collect();
        let driven: Vec<bool> = orders.iter().map(|&n| set.drives_order(n)).collect();
        let keep = partners_excited(&gains, &driven, &orders, angular_speed.is_some());
        let wheel = wheel.with_partners(|k, m| keep[k] && m.member == PairMember::Cos);
        let input_per_volt = wheel
            .modes
            .iter()
            .map(|m| {
                let [a, b] = set.pair_gains(m.nodal_diameters, |r| m.face.slope_at(r));
                match m.member {
                    PairMember::Cos => a,
                    PairMember::Sin => b,
                }
            })
            .collect();
        let rotation = angular_speed.map(|omega| PatchRotation::new(set, &wheel, omega));
        PatchedWheel {
            wheel,
            input_per_volt,
            rotation,
        }
    }
}
