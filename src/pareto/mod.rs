//! Pareto analysis of a set of evaluated designs (all objectives minimised): the
//! non-dominated archive, the exact hypervolume indicator and the knee design.
//!
//! A point `a` dominates `b` when `a_i <= b_i` for every objective and `a_i < b_i` for at
//! least one. The front of a set is its subset that no member dominates; at a resolution
//! ([`resolution`]) designs closer than it share one front place.

pub mod archive;
pub mod hypervolume;
pub mod knee;
pub mod resolution;

pub use archive::{dominates, non_dominated, ParetoArchive};
pub use hypervolume::hypervolume;
pub use knee::knee_index;
pub use resolution::{as_good_within_resolution, resolved_front, Resolution};
