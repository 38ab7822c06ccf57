//! The functions a formula may call and the constants it may read.

use std::f64::consts::{E, PI, TAU};

/// How a function combines its arguments.
#[derive(Debug, Clone, Copy)]
pub enum Function {
    /// One argument: `sin(x)`.
    Unary(fn(f64) -> f64),
    /// Exactly two: `atan2(y, x)`.
    Binary(fn(f64, f64) -> f64),
    /// Two or more, folded from the left: `min(a, b, c)` is `min(min(a, b), c)`.
    Fold(fn(f64, f64) -> f64),
}

/// Functions by name. `log` is the natural logarithm, as in Python's `math.log` and numpy.
pub(crate) const FUNCTIONS: [(&str, Function); 30] = [
    ("abs", Function::Unary(f64::abs)),
    ("signum", Function::Unary(f64::signum)),
    ("sin", Function::Unary(f64::sin)),
    ("cos", Function::Unary(f64::cos)),
    ("tan", Function::Unary(f64::tan)),
    ("asin", Function::Unary(f64::asin)),
    ("acos", Function::Unary(f64::acos)),
    ("atan", Function::Unary(f64::atan)),
    ("sinh", Function::Unary(f64::sinh)),
    ("cosh", Function::Unary(f64::cosh)),
    ("tanh", Function::Unary(f64::tanh)),
    ("asinh", Function::Unary(f64::asinh)),
    ("acosh", Function::Unary(f64::acosh)),
    ("atanh", Function::Unary(f64::atanh)),
    ("floor", Function::Unary(f64::floor)),
    ("round", Function::Unary(f64::round)),
    ("ceil", Function::Unary(f64::ceil)),
    ("trunc", Function::Unary(f64::trunc)),
    ("fract", Function::Unary(f64::fract)),
    ("exp", Function::Unary(f64::exp)),
    ("sqrt", Function::Unary(f64::sqrt)),
    ("cbrt", Function::Unary(f64::cbrt)),
    ("ln", Function::Unary(f64::ln)),
    ("log", Function::Unary(f64::ln)),
    ("log2", Function::Unary(f64::log2)),
    ("log10", Function::Unary(f64::log10)),
    ("atan2", Function::Binary(f64::atan2)),
    ("min", Function::Fold(f64::min)),
    ("max", Function::Fold(f64::max)),
    ("hypot", Function::Fold(f64::hypot)),
];

/// Constants by name; `deg` is one degree in radians, so `45*deg` is π/4.
pub(crate) const CONSTANTS: [(&str, f64); 7] = [
    ("pi", PI),
    ("PI", PI),
    ("tau", TAU),
    ("TAU", TAU),
    ("e", E),
    ("E", E),
    ("deg", PI / 180.0),
];

/// The function called `name`.
pub fn function(name: &str) -> Option<Function> {
    FUNCTIONS.iter().find(|(n, _)| *n == name).map(|(_, f)| *f)
}

/// The constant called `name`.
pub fn constant(name: &str) -> Option<f64> {
    CONSTANTS.iter().find(|(n, _)| *n == name).map(|(_, v)| *v)
}

/// The functions' names.
pub(crate) fn function_names() -> Vec<&'static str> {
    FUNCTIONS.iter().map(|(n, _)| *n).collect()
}

/// The constants' names.
pub(crate) fn constant_names() -> Vec<&'static str> {
    CONSTANTS.iter().map(|(n, _)| *n).collect()
}
