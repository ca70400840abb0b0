//! A request to stop a long job early, shared by every phase of it.
//!
//! The command line makes the request from its Ctrl-C handler; every phase of a run (the
//! search, the sweeps, the sensitivity study, the quench margins) checks it at its safe
//! points, between evaluations, and ends there: an evaluation is never cut in half, and
//! what a phase completed stays intact. The requests are counted, so that the caller can
//! give a second Ctrl-C its own meaning (abort at once).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// A shared stop request: clones share one flag. The default is a flag with no request.
#[derive(Debug, Clone, Default)]
pub struct Interrupt {
    requests: Arc<AtomicUsize>,
}

impl Interrupt {
    /// A flag with no request made.
    pub fn new() -> Self {
        Self::default()
    }

    /// Makes a request; returns how many have been made, this one included.
    pub fn request(&self) -> usize {
        self.requests.fetch_add(1, Ordering::SeqCst) + 1
    }

    /// Whether a request was made: what a phase checks at each safe point.
    pub fn is_requested(&self) -> bool {
        self.requests() > 0
    }

    /// How many requests were made.
    pub fn requests(&self) -> usize {
        self.requests.load(Ordering::SeqCst)
    }

    /// Withdraws every request (a job resumed in the same process starts clear).
    pub fn clear(&self) {
        self.requests.store(0, Ordering::SeqCst);
    }
}

/// The error of a phase that stopped at a safe point on an [`Interrupt`]: its partial
/// results were dropped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("interrupted")]
pub struct Interrupted;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clones_share_the_request_and_count_it() {
        let a = Interrupt::new();
        let b = a.clone();
        assert!(!b.is_requested());
        assert_eq!(a.request(), 1);
        assert!(b.is_requested());
        assert_eq!(b.request(), 2);
        assert_eq!(a.requests(), 2);
        b.clear();
        assert!(!a.is_requested());
    }
}
