//! The wheel's modal accelerations over the analysis window, replayed after the run
//! instead of recorded at every step.
//!
//! Only the last `analysis_window` of a run is radiated, but where a run ends (the early
//! stop) is known only at its end, so recording every step writes one acceleration per mode
//! per step of which most are overwritten (a run of 1.5 s keeps 0.2 s). The wheel's blocks
//! are linear: their state after step k and the forces on them from step k on determine
//! everything they do next. So the run keeps, per step, the three forces on the wheel (the
//! lateral and vertical contact forces and the drive, as its end-of-step values: what the
//! next step's sweep and this step's accelerations take) in a ring a little longer than the
//! window, and every [`SNAPSHOT_STEPS`] steps a copy of the wheel's state (free states,
//! dither inputs, the rotating patches' stepper). At the end the wheel alone is run again
//! from the last copy before the window, on the kept forces, and its accelerations are
//! written as the run would have written them. The replay does the same operations on the
//! same numbers as the run (the same sweep, the same rotation stepper, the same acceleration
//! formula), so the accelerations are bit for bit the recorded ones.

use super::blocks::{Body, BodyState};
use super::SimOutput;
use crate::actuator::RotationStepper;

/// Steps between copies of the wheel's state: the replay runs at most this many steps
/// before the window (0.5 % of a 0.2 s window at 200 kHz), a copy costs about one sweep.
pub(super) const SNAPSHOT_STEPS: usize = 1024;

thread_local! {
    /// A buffer of a finished run's modal accelerations, given back by [`recycle`].
    static SPARE: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Gives the modal-acceleration buffer of a run whose records are no longer needed back to
/// this thread, for its next run to write into. The buffer (tens of MB) is otherwise
/// allocated fresh per run, and the first touch of each of its pages costs more than
/// writing it.
pub fn recycle(output: SimOutput) {
    let buffer = output.modal_accelerations;
    SPARE.with(|s| {
        let mut s = s.borrow_mut();
        if buffer.capacity() > s.capacity() {
            *s = buffer;
        }
    });
}

/// Samples transposed to mode-major at once: a tile of rows that stays in cache while every
/// mode is read out of it.
const TILE: usize = 64;

/// The rotating patch inputs of the wheel: the indices of the stepper's entries the run
/// applies and the blocks they drive.
pub(super) struct Rotating<'a> {
    pub entries: &'a [usize],
    pub blocks: &'a [usize],
}

struct Snapshot {
    step: usize,
    state: BodyState,
    stepper: Option<RotationStepper>,
}

/// The forces and copies a run keeps for the replay.
pub(super) struct WindowReplay {
    /// (lateral, vertical, drive) on the wheel at the end of step k, at `k % forces.len()`.
    forces: Vec<[f64; 3]>,
    snapshots: Vec<Option<Snapshot>>,
    /// Steps whose forces are kept (step 0 is the start).
    last_step: usize,
}

impl WindowReplay {
    /// A replay for a window of `window_len` samples, from the wheel at rest (step 0) with
    /// the forces `start` and the rotation `rotation`.
    pub fn new(
        window_len: usize,
        wheel: &Body,
        start: [f64; 3],
        rotation: Option<&RotationStepper>,
    ) -> Self {
        let mut forces = vec![[0.0; 3]; window_len + SNAPSHOT_STEPS + 1];
        forces[0] = start;
        let slots = window_len / SNAPSHOT_STEPS + 3;
        let mut replay = Self {
            forces,
            snapshots: (0..slots).map(|_| None).collect(),
            last_step: 0,
        };
        replay.snapshot(0, wheel, rotation);
        replay
    }

    /// Keeps the forces at the end of step `step` (1, 2, ..) and, every [`SNAPSHOT_STEPS`]
    /// steps, the wheel's state after it.
    #[inline]
    pub fn push(
        &mut self,
        step: usize,
        forces: [f64; 3],
        wheel: &Body,
        rotation: Option<&RotationStepper>,
    ) {
        let n = self.forces.len();
        self.forces[step % n] = forces;
        self.last_step = step;
        if step.is_multiple_of(SNAPSHOT_STEPS) {
            self.snapshot(step, wheel, rotation);
        }
    }

    fn snapshot(&mut self, step: usize, wheel: &Body, rotation: Option<&RotationStepper>) {
        let slots = self.snapshots.len();
        let slot = &mut self.snapshots[(step / SNAPSHOT_STEPS) % slots];
        let snap = slot.get_or_insert_with(|| Snapshot {
            step,
            state: BodyState::default(),
            stepper: None,
        });
        snap.step = step;
        wheel.save_state(&mut snap.state);
        match (rotation, snap.stepper.as_mut()) {
            (Some(r), Some(s)) => s.clone_from(r),
            (r, _) => snap.stepper = r.cloned(),
        }
    }

    /// The wheel's modal accelerations at the ends of steps `steps + 1 - filled ..= steps`,
    /// mode-major (`[mode * filled + sample]`, `n_modes` modes), from `wheel` (the run's
    /// body: its coefficients; its state is replaced). Steps whose forces were not kept (a
    /// run that broke off inside its last step) stay zero.
    pub fn accelerations(
        &self,
        wheel: &mut Body,
        rotation: Option<Rotating<'_>>,
        n_modes: usize,
        steps: usize,
        filled: usize,
    ) -> Vec<f64> {
        let mut out = SPARE.with(|s| std::mem::take(&mut *s.borrow_mut()));
        out.clear();
        out.resize(n_modes * filled, 0.0);
        let filled = filled.min(steps);
        if filled == 0 {
            return out;
        }
        let first = steps + 1 - filled; // first step of the window
        let last = self.last_step.min(steps);
        if last < first {
            return out;
        }
        let slots = self.snapshots.len();
        let start = (first - 1) / SNAPSHOT_STEPS * SNAPSHOT_STEPS;
        let Some(snap) = self.snapshots[(start / SNAPSHOT_STEPS) % slots]
            .as_ref()
            .filter(|s| s.step == start)
        else {
            return out;
        };
        wheel.restore_state(&snap.state);
        let mut stepper = snap.stepper.clone();
        let stride = wheel.padded_len();
        let mut tile = vec![0.0; stride * TILE];
        let n = self.forces.len();
        for k in start + 1..=last {
            let [fl, fv, u] = self.forces[(k - 1) % n];
            wheel.sweep(fl, fv, u);
            if let (Some(s), Some(r)) = (stepper.as_mut(), rotation.as_ref()) {
                s.step();
                let s = &*s;
                wheel.set_dither_inputs_with(r.blocks, |i| s.gain(r.entries[i]));
            }
            if k < first {
                continue;
            }
            let sample = k - first;
            let row = sample % TILE;
            let [fl, fv, u] = self.forces[k % n];
            wheel.accelerations(fl, fv, u, &mut tile[row * stride..(row + 1) * stride]);
            if row + 1 == TILE || k == last {
                let k0 = sample - row;
                for m in 0..n_modes {
                    let samples = &mut out[m * filled + k0..m * filled + sample + 1];
                    for (r, value) in samples.iter_mut().enumerate() {
                        *value = tile[r * stride + m];
                    }
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use crate::sim::reference::sol_like_system;
    use crate::sim::{simulate, SimSettings};

    /// A small dithered system (8 wheel modes, 2 of them driven, 4 track terms) for 0.04 s
    /// at 200 kHz, without the early stop.
    fn run(analysis_window: f64) -> crate::sim::SimOutput {
        let (mut system, friction) = sol_like_system(8, 4);
        system.wheel[0].dither_input = 0.02;
        system.wheel[3].dither_input = -0.01;
        let settings = SimSettings {
            duration: 0.04,
            analysis_window,
            stop_when_steady: false,
            ..SimSettings::default()
        };
        simulate(&system, &friction, &settings)
    }

    /// The window replayed from a copy of the state inside the run (0.015 s: from step 4096
    /// of 8000) is bit for bit the end of the window replayed from the start (0.04 s: the
    /// whole run), and both are the run's own motion: sum_m lat_m q''_m is the time
    /// derivative of the wheel's contact velocity that the run recorded. The acceleration is
    /// dominated by the 10 kHz dither, whose central difference at 200 kHz falls short by
    /// (omega h)^2 / 6 = 1.6 %: 2.5 % RMS allowed, where one step out of place would be
    /// omega h = 31 %.
    #[test]
    fn replayed_window_is_the_runs_motion() {
        let (long, short) = (run(0.04), run(0.015));
        let (n_long, n_short) = (long.window.len(), short.window.len());
        assert_eq!(
            (n_long, n_short),
            (8_000, 3_000),
            "{} / {}",
            long.state.describe(),
            short.state.describe()
        );
        let modes = 8;
        for m in 0..modes {
            let a = &long.modal_accelerations[m * n_long + n_long - n_short..(m + 1) * n_long];
            let b = &short.modal_accelerations[m * n_short..(m + 1) * n_short];
            assert!(a == b, "mode {m}: replays differ");
        }
        let (system, _) = sol_like_system(8, 4);
        let h = 1.0 / long.sample_rate;
        let v = &long.window.wheel_lateral_velocity;
        let (mut error, mut norm) = (0.0f64, 0.0f64);
        for k in 1..n_long - 1 {
            let replayed: f64 = (0..modes)
                .map(|m| system.wheel[m].lateral * long.modal_accelerations[m * n_long + k])
                .sum();
            let derivative = (v[k + 1] - v[k - 1]) / (2.0 * h);
            error += (replayed - derivative).powi(2);
            norm += derivative.powi(2);
        }
        assert!(norm > 0.0);
        assert!(
            error < 2.5e-2f64.powi(2) * norm,
            "RMS error {:e} of the RMS",
            (error / norm).sqrt()
        );
    }
}
