//! What the search accepts from its evaluator: categories it can search, and evaluations
//! with the promised number of finite values.

use crate::optimise::evaluation::{Category, EvalState, Evaluation};
use crate::optimise::OptimiseError;

/// Every category has variables with finite bounds, lower < upper, and linear constraints
/// with one coefficient per variable.
pub(super) fn validate_categories(categories: &[Category]) -> Result<(), OptimiseError> {
    if categories.is_empty() {
        return Err(OptimiseError::Setup(
            "the evaluator offers no categories".into(),
        ));
    }
    for cat in categories {
        if cat.variables.is_empty() {
            return Err(OptimiseError::Setup(format!(
                "category {:?} has no variables",
                cat.name
            )));
        }
        for v in &cat.variables {
            if !(v.lower.is_finite() && v.upper.is_finite() && v.lower < v.upper) {
                return Err(OptimiseError::Setup(format!(
                    "variable {:?} of {:?} needs finite bounds with lower < upper, found [{}, {}]",
                    v.name, cat.name, v.lower, v.upper
                )));
            }
        }
        for lc in &cat.linear_constraints {
            if lc.coefficients.len() != cat.variables.len() {
                return Err(OptimiseError::Setup(format!(
                    "linear constraint {:?} of {:?} has {} coefficients for {} variables",
                    lc.name,
                    cat.name,
                    lc.coefficients.len(),
                    cat.variables.len()
                )));
            }
        }
    }
    Ok(())
}

/// An `Ok` evaluation with the wrong number of values, or non-finite ones, becomes a
/// failure: the optimiser never models garbage.
pub(super) fn checked<D>(mut e: Evaluation<D>, n_obj: usize, n_con: usize) -> Evaluation<D> {
    if matches!(e.state, EvalState::Ok) {
        if e.objectives.len() != n_obj || e.constraints.len() != n_con {
            e.state = EvalState::Failed(format!(
                "returned {} objectives and {} constraints, expected {n_obj} and {n_con}",
                e.objectives.len(),
                e.constraints.len()
            ));
        } else if !e.is_ok() {
            e.state = EvalState::Failed("returned a non-finite value".to_string());
        }
    }
    e
}
