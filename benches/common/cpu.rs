//! On-core time of the calling thread and CPU time of waited-for children, from Linux's
//! `/proc` (no dependency). The machine the benches run on is shared: wall time includes the
//! time other processes held the core, on-core time does not (caches and memory bandwidth
//! are still shared).

use std::time::Duration;

/// Time the calling thread has run on a CPU: the first field of
/// `/proc/thread-self/schedstat`, ns (updated at every scheduler tick and switch, so good
/// to a few ms). `None` where it is not available.
pub fn thread_time() -> Option<Duration> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = text.split_whitespace().next()?.parse().ok()?;
    Some(Duration::from_nanos(ns))
}

/// CPU time (user + system) of this process and of its waited-for children, s, from
/// `/proc/self/stat` fields 14-17 (proc(5)), in clock ticks of 1/100 s (the kernel's
/// `USER_HZ` on every mainstream Linux build).
#[allow(dead_code)]
pub fn process_times() -> Option<(f64, f64)> {
    let text = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The fields after the parenthesised command name start at field 3 (state).
    let rest = text.rsplit_once(')')?.1;
    let fields: Vec<f64> = rest
        .split_whitespace()
        .skip(11)
        .take(4)
        .filter_map(|f| f.parse().ok())
        .collect();
    let [u, s, cu, cs] = fields[..] else {
        return None;
    };
    Some(((u + s) / 100.0, (cu + cs) / 100.0))
}

/// Runs `f` at least `min_calls` times and until the thread has spent `min_time` on-core;
/// returns the on-core time per call (total / calls; the wall time's best call where the
/// on-core clock is missing) and the last result.
#[allow(dead_code)]
pub fn per_call<T>(
    min_calls: usize,
    min_time: Duration,
    mut f: impl FnMut() -> T,
) -> (Duration, T) {
    let cpu0 = thread_time();
    let mut best_wall = Duration::MAX;
    let mut calls = 0u32;
    loop {
        let start = std::time::Instant::now();
        let out = f();
        best_wall = best_wall.min(start.elapsed());
        calls += 1;
        let used = match (cpu0, thread_time()) {
            (Some(a), Some(b)) => Some(b.saturating_sub(a)),
            _ => None,
        };
        let enough = used.unwrap_or(best_wall * calls) >= min_time;
        if calls as usize >= min_calls && enough {
            return (used.map_or(best_wall, |u| u / calls), out);
        }
    }
}
