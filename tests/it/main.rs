//! The integration tests, one binary: each file below is a module (one concern each), so a
//! cold build links one test executable instead of one per file.

mod common;

mod angles;
mod apng;
mod basins;
mod basins_refined;
mod bounded;
mod browser;
mod ci;
mod cli;
mod colour;
mod details;
mod drives;
mod escape;
mod explain;
mod faults;
mod figures;
mod formulas;
mod italic;
mod kill;
mod layout;
mod legends;
mod limits;
mod links;
mod mp4;
mod panels;
mod pdf_text;
mod physics;
mod properties;
#[cfg(feature = "mp4")] // Its MP4 step needs the encoder.
mod quickstart;
mod reliability;
mod render;
mod rigid;
mod separatrices;
mod set;
mod shipped;
mod sizes;
mod snapping;
mod stops;
mod strobe;
mod sweep;
mod urdf;
mod words;
mod workflow;
mod wrong_start;
