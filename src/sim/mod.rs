//! The squeal simulation: the coupled wheel/track/contact system in the time domain
//! (paper Sec 3, Fig 3) and its linear stability.
//!
//! The integrator is apart from the physical components: it sees oscillators with their
//! mass-normalised shapes at the contact ([`Oscillator`]), the operating point and normal law
//! ([`ContactState`]), a friction law (generic, [`crate::contact::FrictionLaw`]) and the
//! dither drive ([`DitherDrive`]). The `model` layer builds these from the problem.

mod blocks;
mod contact_solve;
mod discretise;
mod drive;
mod integrate;
mod outcome;
pub mod reference;
mod replay;
mod settings;
pub mod stability;
mod steady;
mod system;

pub use discretise::ExactBlock;
pub use integrate::{simulate, simulate_with};
pub use outcome::{ContactSeries, RunState, SimOutput};
pub use replay::recycle;
pub use settings::SimSettings;
pub use system::{ContactState, CoupledSystem, DitherDrive, DriveTone, NormalContact, Oscillator};
