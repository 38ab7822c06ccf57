//! Quantities read off a run: the paper's averaging window and the exact steady rotation.

pub mod basins;
pub mod phase;
pub mod rotation;
pub mod separatrix;
pub mod sweep;
pub mod window;

pub use window::AveragingWindow;
