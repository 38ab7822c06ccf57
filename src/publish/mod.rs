//! What happens to an output folder.

pub mod confined;
pub mod csv;
pub mod diff;
pub mod gallery;
pub mod html;
pub mod lock;
pub mod manifest;
pub mod markdown;
pub mod output;
