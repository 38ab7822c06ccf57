//! armsim simulates planar robot arms from first principles (after *Robotic Arm Dynamics
//! Simulation — A First Principles Analysis*) and renders what they do.
//!
//! Data flows one way:
//!
//! ```text
//! scenario (TOML) ──► model (equations of motion) ──► ode (DOP853 / RK45 / RK4)
//!     ──► trajectory (frames at t_k = k/fps by dense output) ──► simulate (frames, summary)
//!     ──► draw (plotters charts and f64 data onto one scene of paths and glyph outlines)
//!     ──► encode (tiny-skia pixels → PNG / GIF; the same scene → SVG / PDF)
//!     ──► render (a scenario's outputs, batches) ──► csv / output (atomic files) ──► cli
//! ```

pub mod analysis;
pub mod arm;
pub mod cli;
pub mod deadline;
pub mod draw;
pub mod drive;
pub mod encode;
pub mod expr;
pub mod message;
pub mod model;
pub mod names;
pub mod ode;
pub mod publish;
pub mod render;
pub mod scenario;
pub mod simulate;
pub mod trajectory;
