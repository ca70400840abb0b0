//! The robust search of the case study with and without `[robust] stop_once_no_better`:
//! simulations, wall time and CPU time of the same budget, and whether the two searches
//! leave the same front once no control's shadow is dropped (as `dither-opt run` does).
//!
//! `cargo bench --bench robust_stop` (about three minutes on 2 cores). The model and the
//! conditions' models are built once, outside the timing; each search runs by library
//! calls as `dither-opt run` makes them (`DesignProblem::robust`, `optimise::optimise`) in
//! a rayon pool of 2 threads, `BUDGET` designs (the start's Latin hypercubes and seeds:
//! the trust regions begin after 314). Off and on alternate, best of `ROUNDS`.
//!
//! Not a criterion benchmark: one sample takes a minute, and the figure wanted is a ratio.

use std::time::Instant;

use dither_opt::model::{DesignPoint, DesignProblem, Model};
use dither_opt::optimise::{optimise, Evaluator, RunOptions, Settings};
use dither_opt::problem::LoadedProblem;

#[path = "common/cpu.rs"]
mod cpu;

/// Designs of each search.
const BUDGET: usize = 48;
/// Alternating rounds of (off, on).
const ROUNDS: usize = 2;

/// One search's figures.
struct Figures {
    wall_s: f64,
    cpu_s: f64,
    /// Simulations of the designs (judged conditions), no control's left out.
    simulations: usize,
    /// Designs stopped once no better than no control.
    stopped: usize,
    /// The front after no control's shadow is dropped, as (category, V0, f0).
    front: Vec<(usize, f64, f64)>,
}

fn search(model: &Model, loaded: &LoadedProblem, stop: bool) -> Option<Figures> {
    let mut model = model.clone();
    model.loaded.problem.robust.stop_once_no_better = stop;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .ok()?;
    let problem = pool.install(|| DesignProblem::robust(&model)).ok()?;
    // No control at every condition and the seed frequencies, outside the timing.
    let no_control = pool.install(|| problem.judge(&DesignPoint::BASELINE));
    let _ = problem.categories();
    let mut settings = Settings::from_input(&loaded.problem.design.optimiser, loaded.problem.seed);
    settings.limits.max_evaluations = BUDGET;
    let options = RunOptions {
        settings,
        ..RunOptions::default()
    };
    let cpu0 = cpu::process_times().map_or(f64::NAN, |c| c.0);
    let start = Instant::now();
    let mut result = pool.install(|| optimise(&problem, options)).ok()?;
    let wall_s = start.elapsed().as_secs_f64();
    let cpu_s = cpu::process_times().map_or(f64::NAN, |c| c.0) - cpu0;
    result.drop_dominated_by_reference(&no_control.objectives, &problem.objective_resolutions());
    let robust = |i: usize| result.evaluations[i].1.details.robust.as_ref();
    let simulations = (0..result.evaluations.len())
        .filter_map(robust)
        .map(|r| r.conditions.len())
        .sum();
    let stopped = (0..result.evaluations.len())
        .filter_map(robust)
        .filter(|r| !r.complete())
        .count();
    let front = result
        .front
        .iter()
        .map(|&i| {
            let d = &result.evaluations[i].0;
            (d.category, d.x[0], d.x[1])
        })
        .collect();
    Some(Figures {
        wall_s,
        cpu_s,
        simulations,
        stopped,
        front,
    })
}

fn main() {
    let loaded = match LoadedProblem::case_study() {
        Ok(l) => l,
        Err(e) => {
            eprintln!("case study does not load: {e}");
            return;
        }
    };
    let model = match Model::build(&loaded) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("case study does not build: {e}");
            return;
        }
    };
    let mut runs: [Vec<Figures>; 2] = [Vec::new(), Vec::new()];
    for _ in 0..ROUNDS {
        for (slot, stop) in [false, true].into_iter().enumerate() {
            match search(&model, &loaded, stop) {
                Some(f) => runs[slot].push(f),
                None => eprintln!("the search (stop_once_no_better = {stop}) did not run"),
            }
        }
    }
    println!(
        "case study, {BUDGET} designs, 2 threads; best of {ROUNDS} (all wall times in brackets)"
    );
    println!("| stop_once_no_better | simulations | stopped designs | wall, s | CPU, s | front |");
    println!("|---|---:|---:|---:|---:|---:|");
    let mut best_wall = [f64::NAN; 2];
    for (slot, name) in ["false", "true"].into_iter().enumerate() {
        let Some(best) = runs[slot]
            .iter()
            .min_by(|a, b| a.wall_s.total_cmp(&b.wall_s))
        else {
            continue;
        };
        best_wall[slot] = best.wall_s;
        let all: Vec<String> = runs[slot]
            .iter()
            .map(|f| format!("{:.1}", f.wall_s))
            .collect();
        println!(
            "| {name} | {} | {} | {:.1} ({}) | {:.1} | {} designs |",
            best.simulations,
            best.stopped,
            best.wall_s,
            all.join(", "),
            best.cpu_s,
            best.front.len()
        );
    }
    println!("wall time on / off: {:.2}", best_wall[1] / best_wall[0]);
    if let (Some(off), Some(on)) = (runs[0].first(), runs[1].first()) {
        println!(
            "fronts after no control's shadow is dropped: {}",
            if off.front == on.front {
                "the same designs"
            } else {
                "DIFFERENT"
            }
        );
    }
}
