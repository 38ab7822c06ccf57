//! Torque (and target) formulas: a number, or a formula of named variables such as `t`,
//! parsed once when a scenario loads and evaluated cheaply in the right-hand side.
//!
//! A formula has `+ - * / ^` with the precedence of maths (`-t^2` is −(t²), `2^3^2` is 2⁹),
//! comparisons `< <= > >= == !=` that give 1.0 or 0.0 and bind more loosely than
//! arithmetic (so a switch reads `10*(t < 5)`), numbers in scientific notation (`1.5e-3`),
//! the functions and constants of [`vocabulary`], and parentheses.
//!
//! The parser is written here rather than taken from a crate: exmex 0.21, used before, read
//! `sin(t+1+1)` as `t + sin(2)` and `-t^2` as `(-t)^2`, refused `1e3`, and took quadratic
//! time; evalexpr ≥ 12 is AGPL. Text goes [`lex`] → [`lint`] (mistakes in the writer's
//! words) → [`compile`] (a postfix [`program`] with constants folded).

pub mod compile;
pub mod lex;
pub mod lint;
pub mod program;
pub mod vocabulary;

use program::Program;

/// Why a formula was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExprError {
    /// The text does not parse.
    #[error("cannot parse \"{text}\": {reason}")]
    Syntax { text: String, reason: String },
    /// The formula names a variable that is not available.
    #[error("unknown name '{name}' in \"{text}\" (available: {available})")]
    UnknownName {
        text: String,
        name: String,
        available: String,
    },
    /// A mistake said in the writer's words with its column.
    #[error("\"{text}\": {reason}")]
    Mistake { text: String, reason: String },
    /// The formula is a constant that is not a finite number.
    #[error("\"{text}\" evaluates to {value}, not a finite number")]
    NotFinite { text: String, value: f64 },
}

/// A scalar given as a number or as a formula of the variables named when it was parsed.
#[derive(Debug, Clone)]
pub struct Expression {
    kind: Kind,
}

#[derive(Debug, Clone)]
enum Kind {
    Constant(f64),
    /// Reads the context by the variables' indices in the list given to
    /// [`Expression::parse`].
    Formula(Box<Program>),
}

impl Expression {
    /// A constant.
    pub fn constant(value: f64) -> Self {
        Self {
            kind: Kind::Constant(value),
        }
    }

    /// Parses `text`, which may read the variables in `variables` (their values are passed to
    /// [`eval`](Self::eval) in the same order). A formula without variables is folded into a
    /// constant.
    pub fn parse(text: &str, variables: &[&str]) -> Result<Self, ExprError> {
        Self::parse_described(text, variables, &variables.join(", "))
    }

    /// [`parse`](Self::parse), with `available` describing the variables in errors.
    pub(crate) fn parse_described(
        text: &str,
        variables: &[&str],
        available: &str,
    ) -> Result<Self, ExprError> {
        let functions = vocabulary::function_names();
        let names: Vec<&str> = variables
            .iter()
            .copied()
            .chain(vocabulary::constant_names())
            .collect();
        let mistake = |reason| ExprError::Mistake {
            text: text.to_string(),
            reason,
        };
        let tokens = lex::tokenize(text);
        let found = lint::mistakes(&tokens, &functions, &names, available);
        let mut reasons: Vec<String> = found.iter().map(|m| m.reason.clone()).collect();
        let mendable = found.iter().all(|m| !m.edits.is_empty());
        // The parser reads the formula with the linter's mistakes mended, so that what it
        // still finds is a problem of its own (a missing value, a chained comparison, a
        // call with the wrong count), not an echo of one already said.
        let compiled = if mendable {
            compile::compile(&lint::mend(&tokens, &found), variables)
        } else {
            Err(String::new())
        };
        if let Err(reason) = &compiled
            && !reason.is_empty()
            && !reasons.contains(reason)
        {
            reasons.push(reason.clone());
        }
        let program = match compiled {
            Ok(program) if reasons.is_empty() => program,
            _ => return Err(mistake(joined(reasons))),
        };
        if let Some(value) = program.as_constant() {
            if !value.is_finite() {
                return Err(ExprError::NotFinite {
                    text: text.to_string(),
                    value,
                });
            }
            return Ok(Self::constant(value));
        }
        Ok(Self {
            kind: Kind::Formula(Box::new(program)),
        })
    }

    /// The value, given the variables' values in the order they were named to
    /// [`parse`](Self::parse). A formula that cannot be evaluated gives NaN, which the
    /// integrator reports as a non-finite state.
    #[inline]
    pub fn eval(&self, context: &[f64]) -> f64 {
        match &self.kind {
            Kind::Constant(value) => *value,
            Kind::Formula(program) => program.eval(context),
        }
    }

    /// The indices of the variables the formula reads, each once, in order.
    pub(crate) fn variables(&self) -> Vec<usize> {
        let mut read: Vec<usize> = match &self.kind {
            Kind::Constant(_) => Vec::new(),
            Kind::Formula(program) => program.variables().collect(),
        };
        read.sort_unstable();
        read.dedup();
        read
    }

    /// Whether the formula reads a variable after the first (for torques: anything but `t`).
    pub(crate) fn reads_beyond_time(&self) -> bool {
        match &self.kind {
            Kind::Constant(_) => false,
            Kind::Formula(program) => program.variables().any(|index| index > 0),
        }
    }

    /// Whether the formula reads `t` (the first variable).
    pub(crate) fn reads_time(&self) -> bool {
        match &self.kind {
            Kind::Constant(_) => false,
            Kind::Formula(program) => program.variables().any(|index| index == 0),
        }
    }

    /// The constant value, if the expression has no variables.
    pub fn as_constant(&self) -> Option<f64> {
        match self.kind {
            Kind::Constant(value) => Some(value),
            Kind::Formula(_) => None,
        }
    }
}

/// The most problems of one formula its error lists; the rest are counted.
pub const MAX_LISTED: usize = 10;

/// One problem as it is; several numbered on one line: "2 problems: (1) … (2) …", the
/// first [`MAX_LISTED`] of them, then "… and N more".
fn joined(mut reasons: Vec<String>) -> String {
    match reasons.len() {
        0 => "cannot be read".into(),
        1 => reasons.remove(0),
        n => {
            let mut listed: Vec<String> = reasons
                .iter()
                .take(MAX_LISTED)
                .enumerate()
                .map(|(i, reason)| format!("({}) {reason}", i + 1))
                .collect();
            if n > MAX_LISTED {
                listed.push(format!("… and {} more", n - MAX_LISTED));
            }
            format!("{n} problems: {}", listed.join(" "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(text: &str, t: f64) -> f64 {
        Expression::parse(text, &["t"]).unwrap().eval(&[t])
    }

    #[test]
    fn formulas_of_time() {
        assert_eq!(at("100*t", 0.25), 25.0);
        assert!((at("50*sin(2*t)", 0.3) - 50.0 * (0.6f64).sin()).abs() < 1e-12);
        assert_eq!(at("2^3", 0.0), 8.0);
        assert!((at("pi", 0.0) - std::f64::consts::PI).abs() < 1e-15);
    }

    #[test]
    fn comparisons_switch_and_bind_loosely() {
        assert_eq!(at("10*(t < 5)", 4.9), 10.0);
        assert_eq!(at("10*(t < 5)", 5.0), 0.0);
        assert_eq!(at("t + 1 < 3", 1.5), 1.0);
        assert_eq!(at("t + 1 < 3", 2.5), 0.0);
        assert_eq!(at("(t >= 1) * (t <= 2)", 1.5), 1.0);
        assert_eq!(at("(t >= 1) * (t <= 2)", 2.5), 0.0);
        assert_eq!(at("t == 2", 2.0), 1.0);
        assert_eq!(at("t != 2", 2.0), 0.0);
    }

    #[test]
    fn constants_fold() {
        let e = Expression::parse("3*4", &["t"]).unwrap();
        assert_eq!(e.as_constant(), Some(12.0));
    }

    #[test]
    fn unknown_names_and_syntax_errors_are_refused() {
        assert_eq!(
            Expression::parse("100*x", &["t"]).unwrap_err().to_string(),
            "\"100*x\": unknown name `x` at column 5 (a formula may read t)"
        );
        assert_eq!(
            Expression::parse("100*(t", &["t"]).unwrap_err().to_string(),
            "\"100*(t\": the '(' at column 5 is never closed"
        );
        assert_eq!(
            Expression::parse("t+*t", &["t"]).unwrap_err().to_string(),
            "\"t+*t\": a value is missing before `*` at column 3"
        );
        assert_eq!(
            Expression::parse("1 < t < 2", &["t"])
                .unwrap_err()
                .to_string(),
            "\"1 < t < 2\": comparisons do not chain (`<` at column 3, `<` at column 7): \
             write (a < t)*(t < b) for a < t < b"
        );
        assert_eq!(
            Expression::parse("min(t)", &["t"]).unwrap_err().to_string(),
            "\"min(t)\": min() at column 1 takes 2 or more values, not 1"
        );
        assert_eq!(
            Expression::parse("sin + 1", &["t"])
                .unwrap_err()
                .to_string(),
            "\"sin + 1\": `sin` at column 1 is a function: write sin(…)"
        );
        assert_eq!(
            Expression::parse("1.2.3*t", &["t"])
                .unwrap_err()
                .to_string(),
            "\"1.2.3*t\": `1.2.3` at column 1 is not a number"
        );
        assert_eq!(
            Expression::parse("t-", &["t"]).unwrap_err().to_string(),
            "\"t-\": the formula ends after `-` (column 2) where a value should follow"
        );
        assert!(matches!(
            Expression::parse("1/0", &["t"]),
            Err(ExprError::NotFinite { .. })
        ));
    }

    #[test]
    fn variables_map_to_context_slots() {
        let e = Expression::parse("b - a", &["a", "b"]).unwrap();
        assert_eq!(e.eval(&[1.0, 5.0]), 4.0);
        let e = Expression::parse("a - b", &["b", "a"]).unwrap();
        assert_eq!(e.eval(&[1.0, 5.0]), 4.0);
    }
}
