//! A model built beside the case study (`Model::build_reusing`) against the same model built
//! in full (`Model::build`), for the variants `validate` builds and a contact change.
//!
//! `cargo bench --bench model_reuse` (about three minutes on 2 cores). The case study is
//! built once; then each variant is built in full and beside it, alternated, best of two,
//! in this process: CPU time of the process (every rayon thread, user + system) and wall
//! time. The two builds of a variant are compared (Debug prints every float exactly): a
//! difference is printed. "The revision before" is the full build: it is what every build
//! of a variant cost before the reuse.

use std::time::Instant;

use dither_opt::model::Model;
use dither_opt::problem::LoadedProblem;

#[path = "common/cpu.rs"]
mod cpu;

/// Alternating rounds.
const ROUNDS: usize = 2;

/// A change of the case study, named.
type Variant = (&'static str, fn(&mut dither_opt::problem::Problem));

/// Wall and process CPU time (s) of `build` and its model.
fn timed(build: impl FnOnce() -> Model) -> (f64, f64, Model) {
    let cpu0 = cpu::process_times().map_or(f64::NAN, |c| c.0);
    let start = Instant::now();
    let model = build();
    let wall = start.elapsed().as_secs_f64();
    (
        wall,
        cpu::process_times().map_or(f64::NAN, |c| c.0) - cpu0,
        model,
    )
}

fn main() {
    let base = Model::build(&LoadedProblem::load(None).expect("the case study loads"))
        .expect("the case study builds");
    let variants: [Variant; 3] = [
        ("contact: rail shear strength -5 %", |p| {
            let f = &mut p.contact.friction;
            f.rail_shear_strength = f.rail_shear_strength.map(|t| 0.95 * t);
        }),
        ("track: contact 10 mm to the field side", |p| {
            p.track.contact_offset = 0.010;
        }),
        ("wheel: n >= 0 on the fixed hub", |p| {
            p.wheel.lowest_nodal_diameters = 0;
        }),
    ];
    println!("case-study variants built in full and beside the case study, best of {ROUNDS}:");
    println!("| variant | full wall, s | full CPU, s | beside wall, s | beside CPU, s | CPU beside / full |");
    println!("|---|---:|---:|---:|---:|---:|");
    for (name, change) in variants {
        let mut loaded = base.loaded.clone();
        change(&mut loaded.problem);
        let mut full = [f64::INFINITY; 2];
        let mut beside = [f64::INFINITY; 2];
        for _ in 0..ROUNDS {
            let (w, c, a) = timed(|| Model::build(&loaded).expect("builds"));
            full = [full[0].min(w), full[1].min(c)];
            let (w, c, b) = timed(|| Model::build_reusing(&loaded, &base).expect("builds"));
            beside = [beside[0].min(w), beside[1].min(c)];
            if format!("{a:?}") != format!("{b:?}") {
                println!("{name}: the model built beside differs from the full build");
            }
        }
        println!(
            "| {name} | {:.2} | {:.2} | {:.2} | {:.2} | {:.3} |",
            full[0],
            full[1],
            beside[0],
            beside[1],
            beside[1] / full[1]
        );
    }
}
