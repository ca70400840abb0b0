//! Friction-creepage laws mu_2(gamma_2) for the lateral contact force F2 = mu_2 F3 (Eq 8).
//!
//! Every law here is Vermeulen-Johnson's cubic saturation (Eq 10) of the linear Kalker creep
//! force, with the normalised creepage Gamma_2 = G C22 a b gamma_2 / (mu_0 N) (Eq 12),
//!
//! ```text
//! mu_2 = mu_0 (|Gamma| - Gamma^2/3 + |Gamma|^3/27) sign(gamma_2)   for |Gamma| < 3
//! mu_2 = mu_0 sign(gamma_2)                                        for |Gamma| >= 3
//! ```
//!
//! and differs only in the saturation level mu_0 as a function of the slip speed
//! s = |gamma_2 V|: the paper's falling law (Eq 11), Huang's exponential falling law, or a
//! constant. The initial slope c = G C22 a b / N and the speed V are frozen at the operating
//! point inside each law, so mu_2 depends on the creepage alone. All laws are odd in
//! gamma_2, continuous with a continuous slope at gamma_2 = 0 (slope c) and at |Gamma| = 3
//! (the cubic meets mu_0 with zero slope in Gamma). The slope d mu_2 / d gamma_2 is analytic,
//! including the dependence of mu_0 (and so Gamma) on the slip speed.

/// A friction-creepage law: the friction coefficient and its slope as functions of the
/// lateral creepage gamma_2 (dimensionless). Implementations allocate nothing.
pub trait FrictionLaw: Send + Sync {
    /// The friction coefficient mu_2(gamma_2), dimensionless, odd in gamma_2 (Eqs 8, 10).
    #[inline]
    fn coefficient(&self, creepage: f64) -> f64 {
        self.coefficient_and_slope(creepage).0
    }

    /// The slope d mu_2 / d gamma_2, dimensionless, even in gamma_2. Negative slope at the
    /// operating point is the squeal mechanism.
    #[inline]
    fn slope(&self, creepage: f64) -> f64 {
        self.coefficient_and_slope(creepage).1
    }

    /// Both at once (the simulation needs the coefficient every step and the slope for
    /// implicit steps and reports).
    fn coefficient_and_slope(&self, creepage: f64) -> (f64, f64);

    /// The law with its saturation level mu_0 taken at the slip speed `slip_speed` (m/s)
    /// instead of |gamma_2 V| (friction memory, [`super::memory`]): (mu_2, d mu_2 / d gamma_2
    /// at fixed slip speed, d mu_2 / d s at fixed creepage in s/m). At
    /// `slip_speed = |gamma_2 V|` the coefficient is [`FrictionLaw::coefficient`] and
    /// `d/d gamma + V sign(gamma) d/d s` is [`FrictionLaw::slope`].
    fn coefficient_at_slip_speed(&self, creepage: f64, slip_speed: f64) -> (f64, f64, f64);
}

/// The cubic of Vermeulen-Johnson (Eq 10) at |gamma| with initial slope `c` and level `mu0`,
/// below saturation: (|mu_2|, |Gamma_2| (Eq 12), d|mu_2|/d|gamma| at fixed level); `None`
/// where |Gamma_2| >= 3 (mu_2 = mu_0).
#[inline]
fn vermeulen_johnson_cubic(c: f64, abs_creepage: f64, mu0: f64) -> Option<(f64, f64, f64)> {
    let u = c * abs_creepage;
    if u >= 3.0 * mu0 {
        return None;
    }
    let r = u / mu0;
    let one_minus = 1.0 - r / 3.0;
    Some((
        mu0 * r * (1.0 - r / 3.0 + r * r / 27.0),
        r,
        c * one_minus * one_minus,
    ))
}

/// Vermeulen-Johnson (Eq 10) at |gamma| with initial slope `c` and a given level `mu0`:
/// (|mu_2|, d|mu_2|/d|gamma| at fixed level, d|mu_2|/d mu_0 at fixed creepage).
#[inline]
fn vermeulen_johnson_parts(c: f64, abs_creepage: f64, mu0: f64) -> (f64, f64, f64) {
    match vermeulen_johnson_cubic(c, abs_creepage, mu0) {
        None => (mu0, 0.0, 1.0),
        Some((mu, r, per_creepage)) => (mu, per_creepage, r * r * (1.0 / 3.0 - 2.0 * r / 27.0)),
    }
}

/// The odd law at a given slip speed from the level function `level(s) = (mu_0, d mu_0/ds)`.
#[inline]
fn at_slip_speed(
    c: f64,
    creepage: f64,
    slip_speed: f64,
    level: impl Fn(f64) -> (f64, f64),
) -> (f64, f64, f64) {
    let (mu0, dmu0) = level(slip_speed.max(0.0));
    let (mu, per_creepage, per_level) = vermeulen_johnson_parts(c, creepage.abs(), mu0);
    (
        mu.copysign(creepage),
        per_creepage,
        per_level * dmu0 * creepage.signum(),
    )
}

/// Vermeulen-Johnson cubic (Eq 10) at |gamma| = `abs_creepage` with initial slope `c`,
/// saturation level `mu0` and its derivative `dmu0` with respect to |gamma|; returns
/// (|mu_2|, d|mu_2|/d|gamma|).
#[inline]
fn vermeulen_johnson(c: f64, abs_creepage: f64, mu0: f64, dmu0: f64) -> (f64, f64) {
    match vermeulen_johnson_cubic(c, abs_creepage, mu0) {
        None => (mu0, dmu0),
        Some((mu, r, per_creepage)) => (
            mu,
            per_creepage + dmu0 * r * r * (1.0 / 3.0 - 2.0 * r / 27.0),
        ),
    }
}

/// exp(-scale/s) and its derivative in s, with the limits at s -> 0 (both 0) taken
/// explicitly so that the paper's Eq 11 is continuous at zero slip.
#[inline]
fn decay_at(scale: f64, slip_speed: f64) -> (f64, f64) {
    if slip_speed <= 0.0 {
        return (0.0, 0.0);
    }
    let x = scale / slip_speed;
    if x > 700.0 {
        return (0.0, 0.0);
    }
    let e = (-x).exp();
    (e, x * x / scale * e)
}

/// Odd extension of a law given on |gamma|.
#[inline]
fn odd(creepage: f64, law: impl Fn(f64) -> (f64, f64)) -> (f64, f64) {
    let (mu, slope) = law(creepage.abs());
    (mu.copysign(creepage), slope)
}

/// The paper's law: Vermeulen-Johnson (Eq 10) with the falling rolling-friction coefficient
/// mu_0 = mu_stat {1 - 0.5 exp(-v_1/s) - 0.5 exp(-v_2/s)} of the slip speed s = |gamma_2 V|
/// (Eq 11; the paper's v_1 = 0.138 m/s, v_2 = 6.9 m/s).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FallingVermeulenJohnson {
    /// Initial slope c = G C22 a b / N (Eq 12), dimensionless.
    pub initial_slope: f64,
    /// Rolling speed V, m/s.
    pub speed: f64,
    /// Static friction coefficient mu_stat (Eq 13 or given), dimensionless.
    pub mu_static: f64,
    /// Decay velocities (v_1, v_2) of Eq 11, m/s.
    pub decay_velocities: [f64; 2],
}

impl FallingVermeulenJohnson {
    /// mu_0 and d mu_0 / d|gamma| at |gamma| (Eq 11).
    #[inline]
    fn level(&self, abs_creepage: f64) -> (f64, f64) {
        let (mu0, per_slip) = self.level_at_slip_speed(abs_creepage * self.speed);
        (mu0, per_slip * self.speed)
    }

    /// mu_0 and d mu_0 / d s at the slip speed s (Eq 11), m/s.
    #[inline]
    fn level_at_slip_speed(&self, slip_speed: f64) -> (f64, f64) {
        let (e1, d1) = decay_at(self.decay_velocities[0], slip_speed);
        let (e2, d2) = decay_at(self.decay_velocities[1], slip_speed);
        (
            self.mu_static * (1.0 - 0.5 * e1 - 0.5 * e2),
            -0.5 * self.mu_static * (d1 + d2),
        )
    }

    #[inline]
    fn eval(&self, creepage: f64) -> (f64, f64) {
        odd(creepage, |g| {
            let (mu0, dmu0) = self.level(g);
            vermeulen_johnson(self.initial_slope, g, mu0, dmu0)
        })
    }

    #[inline]
    fn eval_at_slip_speed(&self, creepage: f64, slip_speed: f64) -> (f64, f64, f64) {
        at_slip_speed(self.initial_slope, creepage, slip_speed, |s| {
            self.level_at_slip_speed(s)
        })
    }
}

/// Huang's exponential falling law mu_0 = mu_s [(1 - lambda) exp(-kappa |v|) + lambda],
/// v = gamma_2 V (Z. Y. Huang's curve-squeal model, the paper's "Huang et al. 2007"), used as the saturation level of the Vermeulen-Johnson curve so that the law is
/// continuous through zero creepage (the bare exponential jumps from -mu_s to mu_s).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HuangVermeulenJohnson {
    /// Initial slope c = G C22 a b / N (Eq 12), dimensionless.
    pub initial_slope: f64,
    /// Rolling speed V, m/s.
    pub speed: f64,
    /// Static friction coefficient mu_s, dimensionless.
    pub mu_static: f64,
    /// Ratio lambda of the friction at high slip speed to mu_s, dimensionless.
    pub kinetic_ratio: f64,
    /// Decay coefficient kappa, s/m.
    pub decay_coefficient: f64,
}

impl HuangVermeulenJohnson {
    /// mu_0 and d mu_0 / d|gamma| at |gamma|.
    #[inline]
    fn level(&self, abs_creepage: f64) -> (f64, f64) {
        let e = (-self.decay_coefficient * abs_creepage * self.speed).exp();
        let lambda = self.kinetic_ratio;
        (
            self.mu_static * ((1.0 - lambda) * e + lambda),
            -self.mu_static * (1.0 - lambda) * self.decay_coefficient * self.speed * e,
        )
    }

    #[inline]
    fn eval(&self, creepage: f64) -> (f64, f64) {
        odd(creepage, |g| {
            let (mu0, dmu0) = self.level(g);
            vermeulen_johnson(self.initial_slope, g, mu0, dmu0)
        })
    }

    #[inline]
    fn eval_at_slip_speed(&self, creepage: f64, slip_speed: f64) -> (f64, f64, f64) {
        at_slip_speed(self.initial_slope, creepage, slip_speed, |s| {
            let e = (-self.decay_coefficient * s).exp();
            let lambda = self.kinetic_ratio;
            (
                self.mu_static * ((1.0 - lambda) * e + lambda),
                -self.mu_static * (1.0 - lambda) * self.decay_coefficient * e,
            )
        })
    }
}

/// Vermeulen-Johnson with a constant saturation level mu_0 = mu (no falling friction): for
/// comparison, the slope is never negative.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ConstantVermeulenJohnson {
    /// Initial slope c = G C22 a b / N (Eq 12), dimensionless.
    pub initial_slope: f64,
    /// The constant friction coefficient, dimensionless.
    pub mu: f64,
}

impl ConstantVermeulenJohnson {
    #[inline]
    fn eval(&self, creepage: f64) -> (f64, f64) {
        odd(creepage, |g| {
            vermeulen_johnson(self.initial_slope, g, self.mu, 0.0)
        })
    }

    #[inline]
    fn eval_at_slip_speed(&self, creepage: f64, slip_speed: f64) -> (f64, f64, f64) {
        at_slip_speed(self.initial_slope, creepage, slip_speed, |_| (self.mu, 0.0))
    }
}

macro_rules! impl_law {
    ($t:ty) => {
        impl FrictionLaw for $t {
            #[inline]
            fn coefficient_and_slope(&self, creepage: f64) -> (f64, f64) {
                self.eval(creepage)
            }
            #[inline]
            fn coefficient_at_slip_speed(&self, creepage: f64, slip_speed: f64) -> (f64, f64, f64) {
                self.eval_at_slip_speed(creepage, slip_speed)
            }
        }
    };
}

impl_law!(FallingVermeulenJohnson);
impl_law!(HuangVermeulenJohnson);
impl_law!(ConstantVermeulenJohnson);

/// The friction law chosen in the problem file; dispatches by `match` so that the simulation
/// can be generic over `F: FrictionLaw` and pick the concrete type once at the top.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum FrictionModel {
    /// The paper's falling law (Eqs 10-12).
    Falling(FallingVermeulenJohnson),
    /// Huang's exponential falling law in Vermeulen-Johnson form.
    Huang(HuangVermeulenJohnson),
    /// Constant friction with Vermeulen-Johnson saturation.
    Constant(ConstantVermeulenJohnson),
}

impl FrictionModel {
    /// The saturation level mu_0 at creepage gamma_2 (the friction at full slip), dimensionless.
    pub fn saturation_level(&self, creepage: f64) -> f64 {
        let g = creepage.abs();
        match self {
            FrictionModel::Falling(l) => l.level(g).0,
            FrictionModel::Huang(l) => l.level(g).0,
            FrictionModel::Constant(l) => l.mu,
        }
    }

    /// The initial slope c = G C22 a b / N, dimensionless (Eq 12).
    pub fn initial_slope(&self) -> f64 {
        match self {
            FrictionModel::Falling(l) => l.initial_slope,
            FrictionModel::Huang(l) => l.initial_slope,
            FrictionModel::Constant(l) => l.initial_slope,
        }
    }

    /// Short name of the law, as in the problem file.
    pub fn name(&self) -> &'static str {
        match self {
            FrictionModel::Falling(_) => "falling-vermeulen-johnson",
            FrictionModel::Huang(_) => "huang-vermeulen-johnson",
            FrictionModel::Constant(_) => "constant-vermeulen-johnson",
        }
    }
}

impl FrictionLaw for FrictionModel {
    #[inline]
    fn coefficient_and_slope(&self, creepage: f64) -> (f64, f64) {
        match self {
            FrictionModel::Falling(l) => l.eval(creepage),
            FrictionModel::Huang(l) => l.eval(creepage),
            FrictionModel::Constant(l) => l.eval(creepage),
        }
    }
    #[inline]
    fn coefficient_at_slip_speed(&self, creepage: f64, slip_speed: f64) -> (f64, f64, f64) {
        match self {
            FrictionModel::Falling(l) => l.eval_at_slip_speed(creepage, slip_speed),
            FrictionModel::Huang(l) => l.eval_at_slip_speed(creepage, slip_speed),
            FrictionModel::Constant(l) => l.eval_at_slip_speed(creepage, slip_speed),
        }
    }
}
