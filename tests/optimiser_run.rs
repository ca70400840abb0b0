//! Behaviour of a run: determinism across thread counts, Ctrl-C and resume from a
//! checkpoint, failed evaluations, known linear constraints, seed points, the cache, and
//! the hypervolume against ZDT1's exact value.

use dither_opt::interrupt::Interrupt;
use dither_opt::optimise::test_problems::{self, AnalyticProblem};
use dither_opt::optimise::{
    optimise, Category, CheckpointOptions, Design, EvalState, Evaluation, Evaluator,
    LinearConstraint, PointLabel, RunOptions, RunResult, Settings, StopReason,
};
use dither_opt::pareto::hypervolume;

fn settings(max_evaluations: usize) -> Settings {
    let mut s = Settings::default();
    s.limits.max_evaluations = max_evaluations;
    s
}

fn run<E: Evaluator>(e: &E, max_evaluations: usize) -> RunResult<E::Details> {
    let options = RunOptions {
        settings: settings(max_evaluations),
        ..RunOptions::default()
    };
    optimise(e, options).unwrap_or_else(|err| panic!("{err}"))
}

fn bits<D>(r: &RunResult<D>) -> Vec<(usize, Vec<u64>)> {
    r.evaluations
        .iter()
        .map(|(d, _)| (d.category, d.x.iter().map(|v| v.to_bits()).collect()))
        .collect()
}

#[test]
fn thread_count_does_not_change_the_result() {
    let problem = test_problems::srn();
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap_or_else(|e| panic!("{e}"))
    };
    let one = pool(1).install(|| run(&problem, 200));
    let two = pool(2).install(|| run(&problem, 200));
    assert_eq!(bits(&one), bits(&two));
    assert_eq!(one.front, two.front);
    assert_eq!(one.knee, two.knee);
}

#[test]
fn designs_are_never_evaluated_twice() {
    let r = run(&test_problems::bnh(), 300);
    let mut keys = bits(&r);
    let n = keys.len();
    keys.sort();
    keys.dedup();
    assert_eq!(keys.len(), n);
    assert!(n <= 300);
}

#[test]
fn interrupt_and_resume_equal_an_uninterrupted_run() {
    let problem = test_problems::bnh();
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let checkpoint = CheckpointOptions {
        directory: dir.path().to_path_buf(),
        problem_hash: "bnh-test".to_string(),
    };
    let reference = run(&problem, 150);

    // Ctrl-C after the fifth batch: the run stops cleanly, the checkpoint holds it.
    let stop = Interrupt::new();
    let flag = stop.clone();
    let first = optimise(
        &problem,
        RunOptions {
            settings: settings(150),
            stop: Some(stop.clone()),
            checkpoint: Some(checkpoint.clone()),
            progress: Some(Box::new(move |p| {
                if p.batch >= 5 {
                    flag.request();
                }
            })),
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(first.stop_reason, StopReason::Interrupted);
    assert!(first.evaluations.len() < reference.evaluations.len());

    stop.clear();
    let resumed = optimise(
        &problem,
        RunOptions {
            settings: settings(150),
            stop: Some(stop),
            checkpoint: Some(checkpoint),
            progress: None,
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(bits(&resumed), bits(&reference));
    assert_eq!(resumed.front, reference.front);
    assert_eq!(resumed.stop_reason, reference.stop_reason);
}

/// SRN whose evaluation fails (a "diverged simulation") for x1 > 5, with a known linear
/// constraint x1 + x2 <= 12 and a seed point.
struct Awkward(AnalyticProblem);

impl Evaluator for Awkward {
    type Details = String;
    fn categories(&self) -> Vec<Category> {
        let mut c = self.0.categories();
        c[0].linear_constraints.push(LinearConstraint {
            name: "x1 + x2 <= 12".into(),
            coefficients: vec![1.0, 1.0],
            bound: 12.0,
        });
        c[0].seed_points.push(vec![-2.5, 7.25]);
        c
    }
    fn n_objectives(&self) -> usize {
        2
    }
    fn n_constraints(&self) -> usize {
        2
    }
    fn evaluate(&self, design: &Design) -> Evaluation<String> {
        let e = self.0.evaluate(design);
        let state = if design.x[0] > 5.0 {
            EvalState::Failed("diverged".into())
        } else {
            EvalState::Ok
        };
        Evaluation {
            objectives: e.objectives,
            constraints: e.constraints,
            state,
            details: format!("x = {:?}", design.x),
        }
    }
}

#[test]
fn failures_linear_constraints_and_seeds() {
    let r = run(&Awkward(test_problems::srn()), 200);
    assert!(r
        .evaluations
        .iter()
        .all(|(d, _)| d.x[0] + d.x[1] <= 12.0 + 1e-9));
    assert!(r.evaluations.iter().any(|(d, _)| d.x == vec![-2.5, 7.25]));
    let failed = r
        .labels
        .iter()
        .filter(|l| **l == PointLabel::Failed)
        .count();
    assert!(failed > 0, "the start must hit the failing region");
    for i in &r.front {
        assert!(r.evaluations[*i].0.x[0] <= 5.0);
        assert_eq!(r.labels[*i], PointLabel::Front);
        assert!(r.evaluations[*i].1.details.starts_with("x = "));
    }
    assert!(r.front.len() > 10);
    let knee = r.knee.unwrap_or(usize::MAX);
    assert!(r.front.contains(&knee));
}

/// ZDT1's exact hypervolume against (1.1, 1.1) is 0.1 + 2/3 + 0.11 = 0.876667; a
/// 100-point sampled front gives 0.8714 (CRATES.md), and the sampled value converges to
/// the exact one from below with the gap ~ 1/(2 n) · (mean slope).
#[test]
fn zdt1_hypervolume() {
    let p = test_problems::zdt1();
    let coarse = hypervolume(&p.analytic_front(100), &p.reference_point);
    assert!((coarse - 0.8714).abs() < 5e-4, "{coarse}");
    let fine = hypervolume(&p.analytic_front(100_001), &p.reference_point);
    assert!(
        (fine - test_problems::ZDT1_EXACT_HYPERVOLUME).abs() < 1e-5,
        "{fine}"
    );
    assert!((test_problems::ZDT1_EXACT_HYPERVOLUME - 0.876667).abs() < 1e-6);
}
