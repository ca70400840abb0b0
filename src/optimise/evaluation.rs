//! The interface between the optimiser and whatever it optimises: a design goes in, its
//! objectives (minimised), constraint values (`g <= 0` is feasible) and a state come out.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::pareto::Resolution;

/// One design: a category (catalogue entry index) and its continuous variables, in the
/// units and order of [`Category::variables`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// Index into [`Evaluator::categories`].
    pub category: usize,
    /// Values of the category's continuous variables.
    pub x: Vec<f64>,
}

/// Whether an evaluation produced usable values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum EvalState {
    /// Objectives and constraints are valid.
    Ok,
    /// The evaluation failed or is non-physical (diverged simulation, ...): the optimiser
    /// scores the design as infeasible and goes on.
    Failed(String),
}

/// The result of evaluating one design.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Evaluation<D> {
    /// Objective values, all minimised (length [`Evaluator::n_objectives`]).
    pub objectives: Vec<f64>,
    /// Constraint values, `g <= 0` feasible (length [`Evaluator::n_constraints`]).
    pub constraints: Vec<f64>,
    /// Whether the values are usable.
    pub state: EvalState,
    /// The full evaluation (metrics, limits, ...), kept for every design.
    pub details: D,
}

impl<D> Evaluation<D> {
    /// Whether the state is [`EvalState::Ok`] and every value finite.
    pub fn is_ok(&self) -> bool {
        matches!(self.state, EvalState::Ok)
            && self.objectives.iter().all(|v| v.is_finite())
            && self.constraints.iter().all(|v| v.is_finite())
    }

    /// Largest constraint value clipped at zero (0 for a feasible design); infinite for a
    /// failed one.
    pub fn violation(&self) -> f64 {
        if !self.is_ok() {
            return f64::INFINITY;
        }
        self.constraints.iter().fold(0.0, |acc, g| acc.max(*g))
    }

    /// Whether the design is usable and satisfies every constraint exactly (`g <= 0`, no
    /// tolerance).
    pub fn is_feasible(&self) -> bool {
        self.violation() <= 0.0
    }
}

/// One continuous design variable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Variable {
    /// Name, with the unit (`amplitude_v`).
    pub name: String,
    /// Lower bound, in the variable's unit.
    pub lower: f64,
    /// Upper bound, in the variable's unit (> lower).
    pub upper: f64,
}

/// An exactly known linear constraint `Σ coefficients_i x_i <= bound` on a category's
/// variables (e.g. bias + amplitude <= 100 V), honoured exactly by every step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearConstraint {
    /// What it expresses, for messages.
    pub name: String,
    /// One coefficient per variable.
    pub coefficients: Vec<f64>,
    /// Right-hand side, in the unit of the combination.
    pub bound: f64,
}

/// One value of the categorical choice (a catalogue entry) and its continuous space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Category {
    /// Name (the catalogue entry's).
    pub name: String,
    /// The continuous variables and their bounds.
    pub variables: Vec<Variable>,
    /// Exactly known linear constraints.
    pub linear_constraints: Vec<LinearConstraint>,
    /// Designs the evaluator knows to be worth evaluating (e.g. natural frequencies in the
    /// dither band: narrow valleys a space-filling design misses); clipped to the bounds.
    pub seed_points: Vec<Vec<f64>>,
}

impl Category {
    /// A category with bounds only.
    pub fn with_bounds(name: &str, bounds: &[(&str, f64, f64)]) -> Self {
        Self {
            name: name.to_string(),
            variables: bounds
                .iter()
                .map(|(n, lower, upper)| Variable {
                    name: n.to_string(),
                    lower: *lower,
                    upper: *upper,
                })
                .collect(),
            linear_constraints: Vec::new(),
            seed_points: Vec::new(),
        }
    }

    /// Number of continuous variables.
    pub fn dimension(&self) -> usize {
        self.variables.len()
    }

    /// Maps unit-cube coordinates to the variables' units.
    pub fn from_unit(&self, u: &[f64]) -> Vec<f64> {
        self.variables
            .iter()
            .zip(u)
            .map(|(v, ui)| v.lower + ui.clamp(0.0, 1.0) * (v.upper - v.lower))
            .collect()
    }

    /// Maps variables to unit-cube coordinates (clipped to the bounds).
    pub fn to_unit(&self, x: &[f64]) -> Vec<f64> {
        self.variables
            .iter()
            .zip(x)
            .map(|(v, xi)| ((xi - v.lower) / (v.upper - v.lower)).clamp(0.0, 1.0))
            .collect()
    }

    /// Whether `x` satisfies the bounds and the known linear constraints (with a relative
    /// tolerance `tol` on the linear ones).
    pub fn admits(&self, x: &[f64], tol: f64) -> bool {
        let in_bounds = self
            .variables
            .iter()
            .zip(x)
            .all(|(v, xi)| (v.lower..=v.upper).contains(xi));
        in_bounds
            && self.linear_constraints.iter().all(|c| {
                let lhs: f64 = c.coefficients.iter().zip(x).map(|(a, xi)| a * xi).sum();
                lhs <= c.bound + tol * (1.0 + c.bound.abs())
            })
    }
}

/// What the optimiser optimises. `evaluate` is called from several threads at once and
/// must be a pure function of the design (the same design, the same result).
pub trait Evaluator: Sync {
    /// The full evaluation kept for every design (metrics, limits); serialised into
    /// checkpoints and results.
    type Details: Clone + Send + Sync + Serialize + DeserializeOwned;

    /// The categorical choices and their continuous spaces.
    fn categories(&self) -> Vec<Category>;

    /// Number of objectives (all minimised).
    fn n_objectives(&self) -> usize;

    /// Number of constraint values (`g <= 0` feasible).
    fn n_constraints(&self) -> usize;

    /// Evaluates one design. Failures are a [`EvalState::Failed`] state, not a panic.
    fn evaluate(&self, design: &Design) -> Evaluation<Self::Details>;

    /// The smallest difference of each objective that counts: designs closer than it share
    /// one front place ([`crate::pareto::resolution`]). Default: none (every difference
    /// counts, the plain Pareto front).
    fn objective_resolutions(&self) -> Vec<Resolution> {
        Vec::new()
    }
}
