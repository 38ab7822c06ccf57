//! Analysis: takes a checked [`Scenario`](crate::scenario::Scenario) (its model and
//! solver) and gives quantities read off runs of it, for the figures to draw: the paper's
//! averaging window ([`window`]) and the exact steady rotation ([`rotation`]), which a
//! simulation's summary uses; phase portraits ([`phase`]) with their separatrices
//! ([`separatrix`]), basin maps ([`basins`]) and parameter sweeps ([`sweep`]). Nothing here
//! draws or writes files; a failed run is a [`RunError`](crate::trajectory::RunError).

pub mod basins;
pub mod phase;
pub mod rotation;
pub mod separatrix;
pub mod sweep;
pub mod window;

pub use window::AveragingWindow;
