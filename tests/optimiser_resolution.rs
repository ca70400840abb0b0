//! The optimiser's front at an objective resolution (epsilon-box dominance, Laumanns,
//! Thiele, Deb & Zitzler 2002, Theorem 1, with the box-edge pass of
//! `src/pareto/resolution.rs`): on BNH (Deb 2001 Sec 14.1.1, front from (0, 50) to
//! (136, 4)) with boxes of 5 units, the reported front approximates every feasible
//! evaluation: each is within two box widths of a reported point in both objectives (one
//! for the box front, one more for the box-edge pass), no reported point dominates another,
//! and there is at most one point per box. Its size is bounded both ways: mutually
//! non-dominated boxes have distinct f2 box numbers, at most 50/5 + 1 = 11 on this front;
//! and a point covers at most four box widths of the front's f2 extent (46), so at least 3
//! are needed.

use dither_opt::optimise::test_problems::{self, AnalyticProblem};
use dither_opt::optimise::{
    optimise, Category, Design, Evaluation, Evaluator, PointLabel, RunOptions,
};
use dither_opt::pareto::{dominates, Resolution};

const BOX: f64 = 5.0;

struct Coarse(AnalyticProblem);

impl Evaluator for Coarse {
    type Details = ();
    fn categories(&self) -> Vec<Category> {
        self.0.categories()
    }
    fn n_objectives(&self) -> usize {
        self.0.n_objectives()
    }
    fn n_constraints(&self) -> usize {
        self.0.n_constraints()
    }
    fn evaluate(&self, design: &Design) -> Evaluation<()> {
        self.0.evaluate(design)
    }
    fn objective_resolutions(&self) -> Vec<Resolution> {
        vec![Resolution::Absolute(BOX); 2]
    }
}

#[test]
fn the_front_at_a_resolution_approximates_every_feasible_evaluation() {
    let mut options = RunOptions::default();
    options.settings.limits.max_evaluations = 200;
    let coarse = optimise(&Coarse(test_problems::bnh()), options).expect("BNH runs");
    let exact = {
        let mut options = RunOptions::default();
        options.settings.limits.max_evaluations = 200;
        optimise(&test_problems::bnh(), options).expect("BNH runs")
    };
    let objectives = |i: &usize| coarse.evaluations[*i].1.objectives.clone();
    let front: Vec<Vec<f64>> = coarse.front.iter().map(objectives).collect();
    assert!(
        (3..=11).contains(&front.len()),
        "{} front points",
        front.len()
    );
    assert!(
        front.len() < exact.front.len(),
        "coarse {} vs exact {}",
        front.len(),
        exact.front.len()
    );
    for (design, e) in coarse.evaluations.iter().filter(|(_, e)| e.is_feasible()) {
        assert!(
            front.iter().any(|q| q
                .iter()
                .zip(&e.objectives)
                .all(|(a, b)| *a <= b + 2.0 * BOX)),
            "{:?} at {:?} is not within two boxes of the front",
            e.objectives,
            design.x
        );
    }
    for a in &front {
        assert!(!front.iter().any(|b| dominates(b, a)));
    }
    let boxes: Vec<Vec<i64>> = front
        .iter()
        .map(|p| p.iter().map(|v| (v / BOX).floor() as i64).collect())
        .collect();
    for (k, b) in boxes.iter().enumerate() {
        assert!(!boxes[..k].contains(b), "two front points in box {b:?}");
    }
    let labelled = coarse
        .labels
        .iter()
        .filter(|l| **l == PointLabel::Front)
        .count();
    assert_eq!(labelled, front.len());
}
