//! The case study's model build, cold and from the model cache, side by side with another
//! binary (the revision before).
//!
//! `cargo bench --bench model_build` (about two minutes on 2 cores). Each measurement runs
//! the binary's `simulate` on the built-in case study (the model build and one baseline
//! evaluation of about 0.4 s CPU), as a user's command does:
//!
//! 1. cold: `--no-cache`, the whole build;
//! 2. cached: the same command a second time with the cache in a temporary folder (the
//!    first call fills it);
//!
//! for this revision's binary and, where `DITHER_OPT_BEFORE` names one, for that binary
//! (built from the revision before: `git worktree add ../before <rev>` and
//! `cargo build --release` there). The runs are alternated (this, before, this, before) and
//! the best of each kept, so both see the same machine load; wall time and the child's CPU
//! time (user + system) are printed with their ratio. The two binaries' outputs are
//! compared: a difference is printed.
//!
//! Not a criterion benchmark: one sample takes tens of seconds, and the figure wanted is a
//! ratio.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

#[path = "common/cpu.rs"]
mod cpu;

/// Alternating rounds.
const ROUNDS: usize = 2;

/// Wall and CPU time (s) of one `simulate` and its standard output.
fn simulate(binary: &Path, cache: Option<&Path>, out: &Path) -> Option<(f64, f64, String)> {
    let mut command = Command::new(binary);
    command.args(["simulate", "--quiet", "--out"]).arg(out);
    match cache {
        Some(dir) => command.env("DITHER_OPT_CACHE_DIR", dir),
        None => command.arg("--no-cache"),
    };
    let cpu0 = cpu::process_times().map_or(f64::NAN, |c| c.1);
    let start = Instant::now();
    let output = command.output().ok()?;
    let wall = start.elapsed().as_secs_f64();
    let cpu = cpu::process_times().map_or(f64::NAN, |c| c.1) - cpu0;
    if !output.status.success() {
        eprintln!(
            "{} failed: {}",
            binary.display(),
            String::from_utf8_lossy(&output.stderr)
        );
        return None;
    }
    Some((
        wall,
        cpu,
        String::from_utf8_lossy(&output.stdout).into_owned(),
    ))
}

#[derive(Default)]
struct Best {
    cold: [f64; 2],
    cached: [f64; 2],
    output: String,
}

fn keep(best: &mut [f64; 2], (wall, cpu): (f64, f64)) {
    if best[0] == 0.0 || wall < best[0] {
        best[0] = wall;
    }
    if best[1] == 0.0 || cpu < best[1] {
        best[1] = cpu;
    }
}

fn measure(binary: &Path, scratch: &Path, best: &mut Best) -> Option<()> {
    let out = scratch.join("out");
    let (w, c, text) = simulate(binary, None, &out)?;
    keep(&mut best.cold, (w, c));
    let cache = scratch.join("cache");
    let _ = std::fs::remove_dir_all(&cache);
    simulate(binary, Some(&cache), &out)?;
    let (w, c, _) = simulate(binary, Some(&cache), &out)?;
    keep(&mut best.cached, (w, c));
    best.output = text;
    Some(())
}

fn main() {
    let this = PathBuf::from(env!("CARGO_BIN_EXE_dither-opt"));
    let before = std::env::var_os("DITHER_OPT_BEFORE").map(PathBuf::from);
    let scratch = std::env::temp_dir().join(format!("dither-opt-bench-{}", std::process::id()));
    let mut now = Best::default();
    let mut then = Best::default();
    for _ in 0..ROUNDS {
        if measure(&this, &scratch.join("this"), &mut now).is_none() {
            return;
        }
        if let Some(b) = &before {
            if measure(b, &scratch.join("before"), &mut then).is_none() {
                return;
            }
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
    println!("case-study `simulate` (model build + one baseline evaluation), best of {ROUNDS}:");
    println!("| binary | cold wall, s | cold CPU, s | cached wall, s | cached CPU, s |");
    println!("|---|---:|---:|---:|---:|");
    let row = |name: &str, b: &Best| {
        println!(
            "| {name} | {:.2} | {:.2} | {:.2} | {:.2} |",
            b.cold[0], b.cold[1], b.cached[0], b.cached[1]
        );
    };
    row("this revision", &now);
    if let Some(b) = &before {
        row(&b.display().to_string(), &then);
        println!(
            "cold build, this / before: wall {:.2}, CPU {:.2}; cached / before's cold: wall {:.3}",
            now.cold[0] / then.cold[0],
            now.cold[1] / then.cold[1],
            now.cached[0] / then.cold[0],
        );
        if now.output != then.output {
            println!("the two binaries print different results:");
            for (a, b) in now.output.lines().zip(then.output.lines()) {
                if a != b {
                    println!("  this:   {a}\n  before: {b}");
                }
            }
        }
    }
}
