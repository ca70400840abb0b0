//! Regression tests of the optimiser on constrained bi-objective problems with analytic
//! Pareto fronts (Deb 2001, *Multi-Objective Optimization using Evolutionary
//! Algorithms*, Sec 14.1; definitions, Pareto sets and reference points in
//! `dither_opt::optimise::test_problems`). Within 500 evaluations (default settings,
//! seed 1) the hypervolume of the reported front must reach a fraction of the analytic
//! front's (computed from 20 001 samples per piece of the analytic Pareto set), and no
//! reported point may violate a constraint (`g <= 0` exactly).
//!
//! Target 98 %, measured (seed 1): BNH 99.75, SRN 99.16, TNK 98.54, OSY 99.47,
//! CONSTR 99.76 %. TNK (disconnected, wavy front) and OSY (six variables, concave first
//! objective, non-convex g6: several basins) have the thinnest margins; OSY's basins are
//! found at every seed by the basin restarts (`every_seed_reaches_98_percent`). The
//! default `min_radius` (5e-3) was chosen on these problems. For comparison, pymoo 0.6.2
//! NSGA-II (population 50, 500 evaluations, median of seeds 1-10, same reference points)
//! reaches BNH 98.8, SRN 97.3, TNK 85.1, OSY 35.3, CONSTR 96.1 %.

use dither_opt::optimise::test_problems::{self, AnalyticProblem};
use dither_opt::optimise::{optimise, RunOptions};
use dither_opt::pareto::hypervolume;

fn check(problem: AnalyticProblem, floor: f64) {
    let exact = problem.analytic_hypervolume();
    let result = optimise(&problem, RunOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let front: Vec<Vec<f64>> = result
        .front
        .iter()
        .map(|i| result.evaluations[*i].1.objectives.clone())
        .collect();
    for i in &result.front {
        let (design, e) = &result.evaluations[*i];
        assert!(
            e.constraints.iter().all(|g| *g <= 0.0),
            "{}: front point {:?} violates {:?}",
            problem.name,
            design.x,
            e.constraints
        );
    }
    let hv = hypervolume(&front, &problem.reference_point);
    eprintln!(
        "{}: {} evaluations, {} front points, HV {hv:.6} / analytic {exact:.6} = {:.4} ({:?})",
        problem.name,
        result.evaluations.len(),
        front.len(),
        hv / exact,
        result.stop_reason
    );
    assert!(result.evaluations.len() <= 500);
    assert!(
        hv >= floor * exact,
        "{}: HV ratio {}",
        problem.name,
        hv / exact
    );
}

#[test]
fn bnh() {
    check(test_problems::bnh(), 0.98);
}

/// The reported front must also reach the two arcs beyond the usual reference set
/// (x1 = -2.5): f1 down to 10.1 (g2 active) and f2 below -212.7 (g1 active).
#[test]
fn srn() {
    check(test_problems::srn(), 0.98);
    let p = test_problems::srn();
    let r = optimise(&p, RunOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let f1_min = r
        .front
        .iter()
        .map(|i| r.evaluations[*i].1.objectives[0])
        .fold(f64::INFINITY, f64::min);
    let f2_min = r
        .front
        .iter()
        .map(|i| r.evaluations[*i].1.objectives[1])
        .fold(f64::INFINITY, f64::min);
    assert!(f1_min < 10.2, "f1 min {f1_min}");
    assert!(f2_min < -213.0, "f2 min {f2_min}");
}

#[test]
fn tnk() {
    check(test_problems::tnk(), 0.98);
}

#[test]
fn osy() {
    check(test_problems::osy(), 0.98);
}

#[test]
fn constr() {
    check(test_problems::constr(), 0.98);
}

/// Evaluations after which each seed of `seeds` first reaches `floor` of the analytic
/// hypervolume (default settings, a budget of `budget` evaluations, no convergence stop;
/// a run stops once it has reached the floor, which changes no count). Panics, with every
/// seed's figure, if a seed misses it.
fn evaluations_to_floor(
    problem: &AnalyticProblem,
    seeds: std::ops::RangeInclusive<u64>,
    budget: usize,
    floor: f64,
) -> Vec<usize> {
    let reached: Vec<Option<usize>> = seeds
        .map(|seed| {
            problem
                .evaluations_to_reach(seed, budget, floor)
                .unwrap_or_else(|e| panic!("{e}"))
        })
        .collect();
    eprintln!(
        "{}: evaluations to {floor} of the analytic HV per seed: {reached:?}",
        problem.name
    );
    assert!(
        reached.iter().all(Option::is_some),
        "{}: a seed misses {floor} within {budget} evaluations: {reached:?}",
        problem.name
    );
    let mut counts: Vec<usize> = reached.into_iter().flatten().collect();
    counts.sort_unstable();
    counts
}

/// The median of sorted counts (the upper middle one of an even number).
fn median(sorted: &[usize]) -> usize {
    sorted[sorted.len() / 2]
}

/// Every seed 1-10 of every constrained problem reaches 98 % of the analytic
/// hypervolume, and the median in at most half the evaluations NSGA-II needs (pymoo
/// 0.6.2, population 50, median of seeds 1-10, same scoring: BNH 201, SRN 474, TNK 4472,
/// CONSTR 1010). Measured (median / max over seeds 1-10): BNH 91 / 124, SRN 222 / 318,
/// TNK 366 / 471, CONSTR 79 / 104; OSY 396 / 1303 (without the basin restarts 5 of the
/// 10 seeds stayed at 84.4 % for 5000 evaluations). Budgets: about twice the worst seed.
#[test]
fn every_seed_reaches_98_percent() {
    let cases = [
        (test_problems::bnh(), 300, 100),
        (test_problems::srn(), 700, 237),
        (test_problems::tnk(), 1000, 2236),
        (test_problems::osy(), 2500, 2500),
        (test_problems::constr(), 300, 505),
    ];
    for (problem, budget, median_limit) in cases {
        let counts = evaluations_to_floor(&problem, 1..=10, budget, 0.98);
        let m = median(&counts);
        assert!(
            m <= median_limit,
            "{}: median {m} evaluations to 98 %, limit {median_limit}",
            problem.name
        );
    }
}
