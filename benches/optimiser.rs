//! Benchmarks of the optimiser on the shared analytic problems
//! (`dither_opt::optimise::test_problems`): first a table of the search's reach, then
//! (criterion) one step QP, one hypervolume, one full run.
//!
//! The table: per constrained problem, the evaluations after which the feasible front of
//! the evaluations made so far first reaches 98 % of the analytic front's hypervolume
//! (`AnalyticProblem::evaluations_to_fraction`), over seeds 1-10 at default settings with
//! a budget of 5000 evaluations and no convergence stop; median, minimum and maximum over
//! the seeds that reach it, and how many do. Each run stops once it has reached the
//! fraction (the count is taken from the run's own evaluation order, so stopping changes
//! nothing); each on one thread (the counts do not depend on the thread count, the
//! times printed beside them do). Beside it the NSGA-II figures (pymoo 0.6.2, population
//! 50, median of the same seeds, same scoring) and the figures of the search before its
//! basin restarts and `min_decrease` (BENCHMARKS.md).
//!
//! `cargo bench --bench optimiser -- nomatch` prints the table alone (a few seconds).

use std::hint::black_box;

use criterion::Criterion;
use dither_opt::optimise::qp::QuadraticProgram;
use dither_opt::optimise::test_problems::AnalyticProblem;
use dither_opt::optimise::{optimise, test_problems, RunOptions, Settings};
use dither_opt::pareto::hypervolume;

/// Fraction of the analytic hypervolume to reach.
const FRACTION: f64 = 0.98;
/// Evaluation budget of each run.
const BUDGET: usize = 5000;
/// Seeds run.
const SEEDS: std::ops::RangeInclusive<u64> = 1..=10;

/// One problem's figures to compare with.
struct Compared {
    /// The problem's name.
    name: &'static str,
    /// NSGA-II's median evaluations to the fraction (pymoo 0.6.2, population 50, seeds
    /// 1-10; `None`: not measured).
    nsga: Option<usize>,
    /// The search's median / min / max before its basin restarts, over the seeds that
    /// reached the fraction.
    before: [usize; 3],
    /// Seeds that reached it before.
    before_seeds: usize,
}

/// The figures to compare with, per problem.
const COMPARED: [Compared; 5] = [
    Compared {
        name: "BNH",
        nsga: Some(201),
        before: [121, 93, 228],
        before_seeds: 10,
    },
    Compared {
        name: "SRN",
        nsga: Some(474),
        before: [273, 245, 560],
        before_seeds: 10,
    },
    Compared {
        name: "TNK",
        nsga: Some(4472),
        before: [429, 378, 750],
        before_seeds: 10,
    },
    Compared {
        name: "OSY",
        nsga: None,
        before: [670, 441, 720],
        before_seeds: 5,
    },
    Compared {
        name: "CONSTR",
        nsga: Some(1010),
        before: [100, 78, 118],
        before_seeds: 10,
    },
];

/// Evaluations to the fraction of each seed's run (`None`: not within the budget).
fn reach(problem: &AnalyticProblem) -> Vec<Option<usize>> {
    SEEDS
        .map(|seed| {
            problem
                .evaluations_to_reach(seed, BUDGET, FRACTION)
                .ok()
                .flatten()
        })
        .collect()
}

fn figure(v: Option<usize>) -> String {
    v.map_or_else(|| "-".to_string(), |n| n.to_string())
}

/// Median (the mean of the middle two of an even count), minimum and maximum.
fn summary(reached: &[usize]) -> [Option<usize>; 3] {
    let mut v = reached.to_vec();
    v.sort_unstable();
    if v.is_empty() {
        return [None; 3];
    }
    let k = v.len();
    let median = if k % 2 == 1 {
        v[k / 2]
    } else {
        (v[k / 2 - 1] + v[k / 2]).div_ceil(2)
    };
    [Some(median), v.first().copied(), v.last().copied()]
}

fn reach_table() {
    println!(
        "\nEvaluations to {:.0} % of the analytic hypervolume, seeds {}-{}, budget {BUDGET}:",
        100.0 * FRACTION,
        SEEDS.start(),
        SEEDS.end()
    );
    println!("| problem | NSGA-II median | before: median / min / max | seeds | after: median / min / max | seeds | per seed |");
    println!("|---|---:|---:|---:|---:|---:|---|");
    let pool = match rayon::ThreadPoolBuilder::new().num_threads(1).build() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("cannot build a one-thread pool: {e}");
            return;
        }
    };
    for problem in test_problems::constrained_problems() {
        let started = std::time::Instant::now();
        let per_seed = pool.install(|| reach(&problem));
        eprintln!("{}: {:.1} s", problem.name, started.elapsed().as_secs_f64());
        let reached: Vec<usize> = per_seed.iter().flatten().copied().collect();
        let [median, min, max] = summary(&reached);
        let Some(compared) = COMPARED.iter().find(|c| c.name == problem.name) else {
            continue;
        };
        let (nsga, before, before_seeds) = (
            compared.nsga,
            compared.before.map(Some),
            compared.before_seeds,
        );
        println!(
            "| {} | {} | {} / {} / {} | {before_seeds} | {} / {} / {} | {} | {} |",
            problem.name,
            figure(nsga),
            figure(before[0]),
            figure(before[1]),
            figure(before[2]),
            figure(median),
            figure(min),
            figure(max),
            reached.len(),
            per_seed
                .iter()
                .map(|v| figure(*v))
                .collect::<Vec<_>>()
                .join(" ")
        );
    }
    println!();
}

fn step_qp(c: &mut Criterion) {
    // The size of a two-variable step: 2 step variables + 3 elastic slacks, 3 rows.
    let qp = QuadraticProgram {
        hessian: {
            let mut h = vec![0.0; 25];
            h[0] = 2.0;
            h[6] = 1.0;
            h
        },
        linear: vec![-1.0, 0.5, 100.0, 100.0, 10.0],
        rows: vec![
            (vec![1.0, 1.0, -1.0, 0.0, 0.0], 0.1),
            (vec![-1.0, 2.0, 0.0, -1.0, 0.0], 0.0),
            (vec![0.5, -0.3, 0.0, 0.0, -1.0], -0.05),
        ],
        lower: vec![-0.1, -0.1, 0.0, 0.0, 0.0],
        upper: vec![0.1, 0.1, f64::INFINITY, f64::INFINITY, f64::INFINITY],
    };
    c.bench_function("clarabel step QP (5 variables)", |b| {
        b.iter(|| black_box(&qp).solve())
    });
}

fn hypervolume_2d(c: &mut Criterion) {
    let p = test_problems::zdt1();
    let front = p.analytic_front(1000);
    c.bench_function("hypervolume 2-D, 1000 points", |b| {
        b.iter(|| hypervolume(black_box(&front), &p.reference_point))
    });
}

fn full_run(c: &mut Criterion) {
    let problem = test_problems::bnh();
    let mut group = c.benchmark_group("optimise");
    group.sample_size(10);
    group.bench_function("BNH, 500 evaluations", |b| {
        b.iter(|| {
            let options = RunOptions {
                settings: Settings::default(),
                ..RunOptions::default()
            };
            optimise(black_box(&problem), options).map(|r| r.front.len())
        })
    });
    group.finish();
}

fn main() {
    reach_table();
    let mut criterion = Criterion::default().configure_from_args();
    step_qp(&mut criterion);
    hypervolume_2d(&mut criterion);
    full_run(&mut criterion);
    criterion.final_summary();
}
