//! armsim simulates planar robot arms from first principles (after *Robotic Arm Dynamics
//! Simulation — A First Principles Analysis*) and renders what they do.
//!
//! Data flows one way, and `src/` is laid out along it:
//!
//! ```text
//! scenario/ (TOML → checked Scenario; formulas by expr/)
//!     ──► physics: arm/ (geometry) · drive/ (torques: formulas, motors, controllers,
//!                  friction) · model/ (equations of motion) · ode/ (DOP853 / RK45 / RK4,
//!                  dense output) · trajectory (states at t_k = k/fps) · simulate (frames,
//!                  summary) · env/ (tasks and vectorised environments for learning to
//!                  control an arm: the Python package's gymnasium environments)
//!     ──► analysis/ (phase portraits, separatrices, basins, sweeps, rotations, windows)
//!     ──► draw/ (plotters charts and f64 data onto one scene of paths and glyph outlines)
//!     ──► encode/ (tiny-skia pixels → PNG / GIF; the same scene → SVG / PDF)
//!     ──► render/ (one small room per output kind, a short dispatcher, batches, shards)
//!     ──► publish/ (atomic files, manifest, locks, CSV, gallery, Markdown, HTML; diff/)
//!     ──► cli/ (clap arguments → options → library calls; exit codes)
//! ```
//!
//! Imports run the other way, each module using only those below it in this list (checked
//! by `tests/it/layout.rs`, which also refuses any circle between files): `message`,
//! `deadline`, `names`, `numbers`, `geometry` (small helpers every stage may use: one-line
//! messages, the time limit, the names inside an output folder, numbers as a figure prints
//! them, rectangles and the rounding to device pixels),
//! `expr`, `arm`, `drive`, `ode`, `trajectory`,
//! `model`, `scenario` (it builds the models it names), `analysis`, `simulate`, `env`, `publish`,
//! `draw`, `encode`, `render`, `cli`.
//!
//! As a library, armsim draws without an output folder: [`draw_frame`] gives the arm at a
//! time as an [`Rgba`] image, [`animation_frames`] an animation's frames in order, and
//! [`draw_still`] any still output as a [`Figure`] that gives its PNG, SVG or PDF bytes and
//! its warnings. [`render::render_scenario`] draws through them and writes the files, the
//! manifest entries and the data files into a folder.
//!
//! ```
//! use std::path::Path;
//! let text = "duration = 1\n[[joints]]\nlength = 1\nmass = 1\nangle = 1\n\
//!     [[outputs]]\nkind = \"phase\"\nfile = \"phase.svg\"\n";
//! let scenario = armsim::scenario::Scenario::parse(text, Path::new("x.toml")).unwrap();
//! let figure = armsim::draw_still(&scenario, &scenario.outputs[0]).unwrap();
//! let svg = figure.bytes().unwrap();
//! assert!(svg.starts_with(b"<svg"));
//! ```

pub mod analysis;
pub mod arm;
pub mod cli;
pub mod deadline;
pub mod draw;
pub mod drive;
pub mod encode;
pub mod env;
pub mod expr;
pub mod geometry;
pub mod message;
pub mod model;
pub mod names;
pub mod numbers;
pub mod ode;
mod polyline;
pub mod publish;
pub mod render;
pub mod scenario;
pub mod simulate;
pub mod trajectory;

pub use render::api::{ArmPainter, animation_frames, draw_frame, draw_still};
pub use render::figure::Figure;
pub use render::{RenderError, Rgba};
