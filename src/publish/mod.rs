//! Publish: what happens to an output folder. Takes bytes and manifest entries from
//! [`crate::render`] and gives files on disk: every write atomic (temporary file, then
//! rename; SHA-256 as it goes, [`output`]), writes, deletes and reads that follow no link
//! out of the folder ([`confined`]), the manifests ([`manifest`]), the advisory locks that
//! let renders share a folder ([`lock`]), CSV text ([`csv`]), the gallery page
//! ([`gallery`], with [`html`]), Markdown summaries ([`markdown`]), and two folders
//! compared ([`diff`]). It knows nothing of physics or drawing.

pub mod confined;
pub mod csv;
pub mod diff;
pub mod gallery;
pub mod html;
pub mod lock;
pub mod manifest;
pub mod markdown;
pub mod output;
