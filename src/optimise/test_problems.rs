//! Analytic multi-objective test problems with known Pareto fronts, shared by the tests
//! and the benches. Definitions: Deb, *Multi-Objective Optimization using Evolutionary
//! Algorithms* (Wiley 2001), Sec 14.1 (constrained problems BNH, SRN, TNK, OSY, CONSTR)
//! and Zitzler, Deb & Thiele 2000 (ZDT1). Constraints are written `g <= 0`.
//!
//! Each problem carries a parametrisation of its Pareto-optimal set. The analytic front is
//! that set mapped through the objectives, filtered by the constraints (tolerance 1e-9,
//! boundary curves are sampled on the boundary) and by non-dominance; its hypervolume is
//! computed from a fine sampling (the exact hypervolume of a sampled monotone front is a
//! lower bound that converges as 1/samples; 20 001 samples per piece bring it within
//! 1e-4 relative of the continuous front's).
//!
//! Reference points: the nadir of the analytic front plus about a tenth of its range in
//! each objective (rounded up), a common convention (e.g. ZDT1's (1.1, 1.1)).

use std::sync::Mutex;

use super::evaluation::{Category, Design, EvalState, Evaluation, Evaluator};
use crate::interrupt::Interrupt;
use crate::pareto::{dominates, hypervolume, non_dominated};

/// Objectives and constraint values of a point.
pub type ProblemFunction = fn(&[f64]) -> (Vec<f64>, Vec<f64>);

/// A parametrisation of (a superset of) the Pareto-optimal set: `samples` points per piece.
pub type ParetoSetSampler = fn(usize) -> Vec<Vec<f64>>;

/// An analytic test problem.
#[derive(Debug, Clone)]
pub struct AnalyticProblem {
    /// Short name (Deb 2001's).
    pub name: &'static str,
    /// Variable bounds.
    pub bounds: Vec<(f64, f64)>,
    /// Number of constraints.
    pub n_constraints: usize,
    /// The problem.
    pub function: ProblemFunction,
    /// The Pareto-optimal set.
    pub pareto_set: ParetoSetSampler,
    /// Hypervolume reference point.
    pub reference_point: Vec<f64>,
}

impl AnalyticProblem {
    /// The analytic front from `samples` points per piece of the Pareto set.
    pub fn analytic_front(&self, samples: usize) -> Vec<Vec<f64>> {
        let pts: Vec<Vec<f64>> = (self.pareto_set)(samples)
            .into_iter()
            .filter_map(|x| {
                let (f, g) = (self.function)(&x);
                let inside = self
                    .bounds
                    .iter()
                    .zip(&x)
                    .all(|((l, u), v)| *l <= *v && v <= u);
                (inside && g.iter().all(|gi| *gi <= 1e-9)).then_some(f)
            })
            .collect();
        let keep = non_dominated(&pts);
        keep.into_iter().map(|i| pts[i].clone()).collect()
    }

    /// Hypervolume of the analytic front (20 001 samples per piece) against
    /// [`Self::reference_point`].
    pub fn analytic_hypervolume(&self) -> f64 {
        hypervolume(&self.analytic_front(20_001), &self.reference_point)
    }

    /// The number of evaluations after which the feasible front of the evaluations made so
    /// far (in the order made) first reaches `fraction` of `exact` (the analytic
    /// hypervolume) against [`Self::reference_point`]; `None` if it never does.
    pub fn evaluations_to_fraction<D>(
        &self,
        evaluations: &[(Design, Evaluation<D>)],
        exact: f64,
        fraction: f64,
    ) -> Option<usize> {
        let mut front: Vec<Vec<f64>> = Vec::new();
        for (k, (_, e)) in evaluations.iter().enumerate() {
            if !e.is_feasible() {
                continue;
            }
            let p = &e.objectives;
            if front.iter().any(|q| q == p || dominates(q, p)) {
                continue;
            }
            front.retain(|q| !dominates(p, q));
            front.push(p.clone());
            if hypervolume(&front, &self.reference_point) >= fraction * exact {
                return Some(k + 1);
            }
        }
        None
    }

    /// The number of evaluations after which a search of seed `seed` (default settings, a
    /// budget of `budget` evaluations, no convergence stop) first reaches `fraction` of the
    /// analytic hypervolume; `None` if it does not within the budget. The search stops once
    /// it has reached it ([`StopAtFraction`]), which changes no count.
    pub fn evaluations_to_reach(
        &self,
        seed: u64,
        budget: usize,
        fraction: f64,
    ) -> Result<Option<usize>, super::OptimiseError> {
        let exact = self.analytic_hypervolume();
        let mut settings = super::Settings {
            limits: super::StopLimits {
                max_evaluations: budget,
                convergence_window: 0,
                ..super::StopLimits::default()
            },
            ..super::Settings::default()
        };
        settings.search.seed = seed;
        let evaluator = StopAtFraction::new(self.clone(), fraction * exact);
        let options = super::RunOptions {
            settings,
            stop: Some(evaluator.stop()),
            ..super::RunOptions::default()
        };
        let result = super::optimise(&evaluator, options)?;
        Ok(self.evaluations_to_fraction(&result.evaluations, exact, fraction))
    }
}

impl Evaluator for AnalyticProblem {
    type Details = ();

    fn categories(&self) -> Vec<Category> {
        let names: Vec<String> = (1..=self.bounds.len()).map(|i| format!("x{i}")).collect();
        let bounds: Vec<(&str, f64, f64)> = names
            .iter()
            .zip(&self.bounds)
            .map(|(n, (l, u))| (n.as_str(), *l, *u))
            .collect();
        vec![Category::with_bounds(self.name, &bounds)]
    }

    fn n_objectives(&self) -> usize {
        (self.function)(&self.bounds.iter().map(|b| b.0).collect::<Vec<_>>())
            .0
            .len()
    }

    fn n_constraints(&self) -> usize {
        self.n_constraints
    }

    fn evaluate(&self, design: &Design) -> Evaluation<()> {
        let (objectives, constraints) = (self.function)(&design.x);
        Evaluation {
            objectives,
            constraints,
            state: EvalState::Ok,
            details: (),
        }
    }
}

/// An analytic problem that requests a stop (through [`Self::stop`], to be handed to
/// [`crate::optimise::RunOptions::stop`]) once the feasible front of the evaluations it has
/// made reaches a hypervolume against the problem's reference point: a run that has
/// reached a target need not spend the rest of its budget. The evaluations under way
/// when it does are completed, so a count taken afterwards with
/// [`AnalyticProblem::evaluations_to_fraction`] is the one the full run would give.
#[derive(Debug)]
pub struct StopAtFraction {
    problem: AnalyticProblem,
    target: f64,
    front: Mutex<Vec<Vec<f64>>>,
    stop: Interrupt,
}

impl StopAtFraction {
    /// `problem`, stopping once its front's hypervolume reaches `target`.
    pub fn new(problem: AnalyticProblem, target: f64) -> Self {
        Self {
            problem,
            target,
            front: Mutex::new(Vec::new()),
            stop: Interrupt::new(),
        }
    }

    /// The stop flag it sets.
    pub fn stop(&self) -> Interrupt {
        self.stop.clone()
    }
}

impl Evaluator for StopAtFraction {
    type Details = ();

    fn categories(&self) -> Vec<Category> {
        self.problem.categories()
    }

    fn n_objectives(&self) -> usize {
        self.problem.n_objectives()
    }

    fn n_constraints(&self) -> usize {
        self.problem.n_constraints()
    }

    fn evaluate(&self, design: &Design) -> Evaluation<()> {
        let e = self.problem.evaluate(design);
        if e.is_feasible() {
            if let Ok(mut front) = self.front.lock() {
                let p = &e.objectives;
                if !front.iter().any(|q| q == p || dominates(q, p)) {
                    front.retain(|q| !dominates(p, q));
                    front.push(p.clone());
                    if hypervolume(&front, &self.problem.reference_point) >= self.target {
                        self.stop.request();
                    }
                }
            }
        }
        e
    }
}

fn lerp(a: f64, b: f64, k: usize, n: usize) -> f64 {
    a + (b - a) * k as f64 / (n.max(2) - 1) as f64
}

/// BNH (Binh & Korn 1997; Deb 2001 Sec 14.1.1). Pareto set: `x1 = x2 ∈ [0, 3]`, then
/// `x1 ∈ [3, 5], x2 = 3`; front from (0, 50) to (136, 4).
pub fn bnh() -> AnalyticProblem {
    fn f(x: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let (a, b) = (x[0], x[1]);
        (
            vec![
                4.0 * a * a + 4.0 * b * b,
                (a - 5.0).powi(2) + (b - 5.0).powi(2),
            ],
            vec![
                (a - 5.0).powi(2) + b * b - 25.0,
                7.7 - (a - 8.0).powi(2) - (b + 3.0).powi(2),
            ],
        )
    }
    fn set(n: usize) -> Vec<Vec<f64>> {
        let mut v: Vec<Vec<f64>> = (0..n).map(|k| vec![lerp(0.0, 3.0, k, n); 2]).collect();
        v.extend((0..n).map(|k| vec![lerp(3.0, 5.0, k, n), 3.0]));
        v
    }
    AnalyticProblem {
        name: "BNH",
        bounds: vec![(0.0, 5.0), (0.0, 3.0)],
        n_constraints: 2,
        function: f,
        pareto_set: set,
        reference_point: vec![150.0, 55.0],
    }
}

/// SRN (Srinivas & Deb 1994, after Chankong & Haimes 1983; Deb 2001 Sec 14.1.2). The
/// usual Pareto set `x1 = -2.5, x2 ∈ [2.5, 14.79]` is only the middle of the front: on
/// `g2` active (`x1 = 3 x2 - 10`, `x2 ∈ [2.5, 3.7]`) it extends to f = (10.1, 2.61), the
/// projection of f1's minimiser (2, 1) onto `g2 = 0`; on `g1` active (`|x| = 15`) it
/// extends to f ≈ (222.97, -217.74). All three pieces are sampled (the non-dominated
/// filter trims the circle arc).
pub fn srn() -> AnalyticProblem {
    fn f(x: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let (a, b) = (x[0], x[1]);
        (
            vec![
                2.0 + (a - 2.0).powi(2) + (b - 1.0).powi(2),
                9.0 * a - (b - 1.0).powi(2),
            ],
            vec![a * a + b * b - 225.0, a - 3.0 * b + 10.0],
        )
    }
    fn set(n: usize) -> Vec<Vec<f64>> {
        let top = (225.0f64 - 6.25).sqrt();
        let mut v: Vec<Vec<f64>> = (0..n)
            .map(|k| {
                let s = lerp(2.5, 3.7, k, n);
                vec![3.0 * s - 10.0, s]
            })
            .collect();
        v.extend((0..n).map(|k| vec![-2.5, lerp(2.5, top, k, n)]));
        let theta0 = top.atan2(-2.5);
        v.extend((0..n).map(|k| {
            let t = lerp(theta0, std::f64::consts::PI, k, n);
            let r = 15.0 * (1.0 - 1e-15);
            vec![r * t.cos(), r * t.sin()]
        }));
        v
    }
    AnalyticProblem {
        name: "SRN",
        bounds: vec![(-20.0, 20.0), (-20.0, 20.0)],
        n_constraints: 2,
        function: f,
        pareto_set: set,
        reference_point: vec![245.0, 25.0],
    }
}

/// TNK (Tanaka et al. 1995; Deb 2001 Sec 14.1.3): `f = x`; the front is the non-dominated
/// part of the wavy boundary `|x|² = 1 + 0.1 cos(16 atan(x1/x2))` inside the circle `g2`;
/// disconnected, from about (0.042, 1.038) to (1.038, 0.042).
pub fn tnk() -> AnalyticProblem {
    fn f(x: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let (a, b) = (x[0], x[1]);
        (
            vec![a, b],
            vec![
                -a * a - b * b + 1.0 + 0.1 * (16.0 * a.atan2(b)).cos(),
                (a - 0.5).powi(2) + (b - 0.5).powi(2) - 0.5,
            ],
        )
    }
    fn set(n: usize) -> Vec<Vec<f64>> {
        let n = 10 * n;
        (0..n)
            .map(|k| {
                let psi = lerp(0.0, std::f64::consts::FRAC_PI_2, k, n);
                let r = (1.0 + 0.1 * (16.0 * psi).cos()).sqrt() * (1.0 + 1e-12);
                vec![r * psi.sin(), r * psi.cos()]
            })
            .collect()
    }
    AnalyticProblem {
        name: "TNK",
        bounds: vec![(0.0, std::f64::consts::PI), (0.0, std::f64::consts::PI)],
        n_constraints: 2,
        function: f,
        pareto_set: set,
        reference_point: vec![1.14, 1.14],
    }
}

/// OSY (Osyczka & Kundu 1995; Deb 2001 Sec 14.1.4), six variables, six constraints. The
/// Pareto set has five pieces, all with `x4 = x6 = 0` (Deb 2001, Table 36): AB and BC
/// (`x1 = 5, x2 = 1, x5 = 5` resp. `1`, `x3 ∈ [1, 5]`), CD (`x1 ∈ [4.056, 5],
/// x2 = (x1 - 2)/3, x3 = x5 = 1`), DE (`x1 = 0, x2 = 2, x3 ∈ [1, 3.732], x5 = 1`), EF
/// (`x1 ∈ [0, 1], x2 = 2 - x1, x3 = x5 = 1`); front from (-274, 76) to (-42, 4).
pub fn osy() -> AnalyticProblem {
    fn f(x: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let f1 = -(25.0 * (x[0] - 2.0).powi(2)
            + (x[1] - 2.0).powi(2)
            + (x[2] - 1.0).powi(2)
            + (x[3] - 4.0).powi(2)
            + (x[4] - 1.0).powi(2));
        let f2 = x.iter().map(|v| v * v).sum();
        (
            vec![f1, f2],
            vec![
                2.0 - x[0] - x[1],
                x[0] + x[1] - 6.0,
                x[1] - x[0] - 2.0,
                x[0] - 3.0 * x[1] - 2.0,
                (x[2] - 3.0).powi(2) + x[3] - 4.0,
                4.0 - (x[4] - 3.0).powi(2) - x[5],
            ],
        )
    }
    fn set(n: usize) -> Vec<Vec<f64>> {
        let mut v = Vec::new();
        for k in 0..n {
            let t = lerp(0.0, 1.0, k, n);
            v.push(vec![5.0, 1.0, 1.0 + 4.0 * t, 0.0, 5.0, 0.0]);
            v.push(vec![5.0, 1.0, 1.0 + 4.0 * t, 0.0, 1.0, 0.0]);
            let x1 = 4.056 + 0.944 * t;
            v.push(vec![x1, (x1 - 2.0) / 3.0, 1.0, 0.0, 1.0, 0.0]);
            v.push(vec![0.0, 2.0, 1.0 + 2.732 * t, 0.0, 1.0, 0.0]);
            v.push(vec![t, 2.0 - t, 1.0, 0.0, 1.0, 0.0]);
        }
        v
    }
    AnalyticProblem {
        name: "OSY",
        bounds: vec![
            (0.0, 10.0),
            (0.0, 10.0),
            (1.0, 5.0),
            (0.0, 6.0),
            (1.0, 5.0),
            (0.0, 10.0),
        ],
        n_constraints: 6,
        function: f,
        pareto_set: set,
        reference_point: vec![-18.8, 83.2],
    }
}

/// CONSTR (Deb 2001 Sec 14.1.5): front `x2 = 6 - 9 x1` for `x1 ∈ [7/18, 2/3]` (g1
/// active), then `x2 = 0` for `x1 ∈ [2/3, 1]`; from (7/18, 9) to (1, 1).
pub fn constr() -> AnalyticProblem {
    fn f(x: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let (a, b) = (x[0], x[1]);
        (
            vec![a, (1.0 + b) / a],
            vec![6.0 - b - 9.0 * a, 1.0 + b - 9.0 * a],
        )
    }
    fn set(n: usize) -> Vec<Vec<f64>> {
        let mut v: Vec<Vec<f64>> = (0..n)
            .map(|k| {
                let a = lerp(7.0 / 18.0, 2.0 / 3.0, k, n);
                vec![a, (6.0 - 9.0 * a).max(0.0) + 1e-12]
            })
            .collect();
        v.extend((0..n).map(|k| vec![lerp(2.0 / 3.0, 1.0, k, n), 0.0]));
        v
    }
    AnalyticProblem {
        name: "CONSTR",
        bounds: vec![(0.1, 1.0), (0.0, 5.0)],
        n_constraints: 2,
        function: f,
        pareto_set: set,
        reference_point: vec![1.07, 9.8],
    }
}

/// ZDT1 with 30 variables (Zitzler, Deb & Thiele 2000), unconstrained: front
/// `f2 = 1 - √f1`, `f1 ∈ [0, 1]` (all `x_i = 0` for `i >= 2`); exact hypervolume
/// [`ZDT1_EXACT_HYPERVOLUME`] against (1.1, 1.1).
pub fn zdt1() -> AnalyticProblem {
    fn f(x: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = x.len();
        let g = 1.0 + 9.0 * x[1..].iter().sum::<f64>() / (n - 1).max(1) as f64;
        (vec![x[0], g * (1.0 - (x[0] / g).sqrt())], vec![])
    }
    fn set(n: usize) -> Vec<Vec<f64>> {
        (0..n)
            .map(|k| {
                let mut x = vec![0.0; ZDT1_SET_DIMENSION];
                x[0] = lerp(0.0, 1.0, k, n);
                x
            })
            .collect()
    }
    AnalyticProblem {
        name: "ZDT1",
        bounds: vec![(0.0, 1.0); ZDT1_SET_DIMENSION],
        n_constraints: 0,
        function: f,
        pareto_set: set,
        reference_point: vec![1.1, 1.1],
    }
}

/// Dimension of [`zdt1`] (Zitzler, Deb & Thiele 2000 use 30).
pub const ZDT1_SET_DIMENSION: usize = 30;

/// Exact hypervolume of ZDT1's front against (1.1, 1.1): `∫₀¹ (1.1 - (1 - √f)) df + 0.1 ·
/// 1.1 = 0.1 + 2/3 + 0.11`.
pub const ZDT1_EXACT_HYPERVOLUME: f64 = 0.1 + 2.0 / 3.0 + 0.11;

/// The constrained problems of the regression tests.
pub fn constrained_problems() -> Vec<AnalyticProblem> {
    vec![bnh(), srn(), tnk(), osy(), constr()]
}
