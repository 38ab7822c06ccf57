//! The Checker: one field at a time, every error naming its field. The rooms that check
//! parts of a scenario (`joints.rs`, `check.rs`) add methods to it.

use std::path::Path;

use super::warning::Notes;
use super::{ScenarioError, constant};

/// Turns raw values into checked ones, one field at a time.
pub(super) struct Checker<'a, E: Fn(String, String) -> ScenarioError> {
    pub(super) path: &'a Path,
    pub(super) errors: E,
    /// Warnings noted along the way (`warning.rs`).
    pub(super) notes: Notes,
}

impl<E: Fn(String, String) -> ScenarioError> Checker<'_, E> {
    pub(super) fn fail<T>(
        &self,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Result<T, ScenarioError> {
        Err((self.errors)(field.into(), message.into()))
    }

    pub(super) fn finite(&self, field: &str, value: f64) -> Result<f64, ScenarioError> {
        if value.is_finite() {
            Ok(value)
        } else {
            self.fail(field, format!("must be a finite number (got {value})"))
        }
    }

    /// A number or constant formula (`"90*deg"`); 0 when left out.
    pub(super) fn constant(
        &self,
        field: &str,
        value: Option<&constant::Constant>,
    ) -> Result<f64, ScenarioError> {
        match value {
            None => Ok(0.0),
            Some(value) => value.value().or_else(|message| self.fail(field, message)),
        }
    }

    pub(super) fn positive(&self, field: &str, value: f64) -> Result<f64, ScenarioError> {
        if self.finite(field, value)? > 0.0 {
            Ok(value)
        } else {
            self.fail(field, format!("must be > 0 (got {value})"))
        }
    }

    pub(super) fn non_negative(&self, field: &str, value: f64) -> Result<f64, ScenarioError> {
        if self.finite(field, value)? >= 0.0 {
            Ok(value)
        } else {
            self.fail(field, format!("must be >= 0 (got {value})"))
        }
    }
}
