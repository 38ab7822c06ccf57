//! Quantities read off a run: the paper's averaging window and the exact steady rotation.

pub mod rotation;
pub mod window;

pub use window::AveragingWindow;
