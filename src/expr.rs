//! Torque (and later target) expressions: a number, or a formula of named variables such as
//! `t`, parsed once when a scenario loads and evaluated cheaply in the right-hand side.
//!
//! Formulas are parsed by [`exmex`] (MIT/Apache) with its float operators (`+ - * / ^`,
//! `sin cos tan exp ln sqrt abs min max atan2 …`) plus comparisons `< <= > >= == !=` that
//! give 1.0 or 0.0, so a switch reads `10*(t < 5)`, and the constant `pi`.

use exmex::{BinOp, Express, FlatEx, FloatOpsFactory, MakeOperators, Operator};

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
    /// A mistake found before parsing, said in the writer's words with its column.
    #[error("\"{text}\": {reason}")]
    Mistake { text: String, reason: String },
    /// The formula is a constant that is not a finite number.
    #[error("\"{text}\" evaluates to {value}, not a finite number")]
    NotFinite { text: String, value: f64 },
}

/// exmex's float operators plus comparisons and `pi`.
#[derive(Clone, Debug)]
pub struct ArmOps;

/// Comparisons bind more loosely than `+` (exmex's priority 0), as in C.
const COMPARISON_PRIORITY: i64 = -1;

fn comparison(repr: &'static str, apply: fn(f64, f64) -> f64) -> Operator<'static, f64> {
    Operator::make_bin(
        repr,
        BinOp {
            apply,
            prio: COMPARISON_PRIORITY,
            is_commutative: false,
        },
    )
}

fn truth(value: bool) -> f64 {
    if value { 1.0 } else { 0.0 }
}

impl MakeOperators<f64> for ArmOps {
    fn make<'a>() -> Vec<Operator<'a, f64>> {
        let mut operators = FloatOpsFactory::<f64>::make();
        operators.extend([
            comparison("<=", |a, b| truth(a <= b)),
            comparison(">=", |a, b| truth(a >= b)),
            comparison("==", |a, b| truth(a == b)),
            comparison("!=", |a, b| truth(a != b)),
            comparison("<", |a, b| truth(a < b)),
            comparison(">", |a, b| truth(a > b)),
            Operator::make_constant("pi", std::f64::consts::PI),
            // Degrees: `45*deg` is π/4.
            Operator::make_constant("deg", std::f64::consts::PI / 180.0),
        ]);
        operators
    }
}

type Formula = FlatEx<f64, ArmOps>;

/// A scalar given as a number or as a formula of the variables named when it was parsed.
#[derive(Debug, Clone)]
pub struct Expression {
    kind: Kind,
}

#[derive(Debug, Clone)]
enum Kind {
    Constant(f64),
    Formula {
        formula: Box<Formula>,
        /// For each of exmex's variables (in its alphabetical order), the index of its value
        /// in the context slice given to [`Expression::eval`].
        slots: Vec<usize>,
    },
}

/// The most variables one formula reads; values are gathered on the stack.
const MAX_VARIABLES: usize = 16;

/// The functions a formula may call and the constants it may read, by name.
fn vocabulary() -> (&'static [&'static str], &'static [&'static str]) {
    type Names = (Vec<&'static str>, Vec<&'static str>);
    static NAMES: std::sync::OnceLock<Names> = std::sync::OnceLock::new();
    let (functions, constants) = NAMES.get_or_init(|| {
        let mut functions = Vec::new();
        let mut constants = Vec::new();
        for op in ArmOps::make() {
            let name = op.repr();
            if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                || !name.starts_with(|c: char| c.is_ascii_alphabetic())
            {
                continue;
            }
            if op.constant().is_some() {
                constants.push(name);
            } else {
                functions.push(name);
            }
        }
        (functions, constants)
    });
    (functions, constants)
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
    pub fn parse_described(
        text: &str,
        variables: &[&str],
        available: &str,
    ) -> Result<Self, ExprError> {
        let (functions, constants) = vocabulary();
        let names: Vec<&str> = variables.iter().chain(constants).copied().collect();
        if let Some(reason) = crate::expr_lint::lint(text, functions, &names, available) {
            return Err(ExprError::Mistake {
                text: text.to_string(),
                reason,
            });
        }
        // What the checks above let through and the parser still refuses.
        let formula = Formula::parse(text).map_err(|_| ExprError::Syntax {
            text: text.to_string(),
            reason: "it is not a formula armsim can read (operators: + - * / ^ and comparisons)"
                .into(),
        })?;
        let mut slots = Vec::with_capacity(formula.var_names().len());
        for name in formula.var_names() {
            match variables.iter().position(|v| v == name) {
                Some(slot) => slots.push(slot),
                None => {
                    return Err(ExprError::UnknownName {
                        text: text.to_string(),
                        name: name.clone(),
                        available: variables.join(", "),
                    });
                }
            }
        }
        if slots.len() > MAX_VARIABLES {
            return Err(ExprError::Syntax {
                text: text.to_string(),
                reason: format!("more than {MAX_VARIABLES} distinct variables"),
            });
        }
        if slots.is_empty() {
            let value = formula.eval(&[]).map_err(|e| ExprError::Syntax {
                text: text.to_string(),
                reason: e.msg().to_string(),
            })?;
            if !value.is_finite() {
                return Err(ExprError::NotFinite {
                    text: text.to_string(),
                    value,
                });
            }
            return Ok(Self::constant(value));
        }
        Ok(Self {
            kind: Kind::Formula {
                formula: Box::new(formula),
                slots,
            },
        })
    }

    /// The value, given the variables' values in the order they were named to
    /// [`parse`](Self::parse). A formula that cannot be evaluated gives NaN, which the
    /// integrator reports as a non-finite state.
    #[inline]
    pub fn eval(&self, context: &[f64]) -> f64 {
        match &self.kind {
            Kind::Constant(value) => *value,
            Kind::Formula { formula, slots } => {
                let mut values = [0.0; MAX_VARIABLES];
                for (value, &slot) in values.iter_mut().zip(slots) {
                    *value = context.get(slot).copied().unwrap_or(f64::NAN);
                }
                formula.eval(&values[..slots.len()]).unwrap_or(f64::NAN)
            }
        }
    }

    /// Whether the formula reads a variable after the first (for torques: anything but `t`).
    pub fn reads_beyond_time(&self) -> bool {
        match &self.kind {
            Kind::Constant(_) => false,
            Kind::Formula { slots, .. } => slots.iter().any(|&slot| slot > 0),
        }
    }

    /// Whether the formula reads `t` (the first variable).
    pub fn reads_time(&self) -> bool {
        match &self.kind {
            Kind::Constant(_) => false,
            Kind::Formula { slots, .. } => slots.contains(&0),
        }
    }

    /// The constant value, if the expression has no variables.
    pub fn as_constant(&self) -> Option<f64> {
        match self.kind {
            Kind::Constant(value) => Some(value),
            Kind::Formula { .. } => None,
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
        // What the checks let through and the parser refuses, without its vocabulary.
        let refused = Expression::parse("t+*t", &["t"]).unwrap_err().to_string();
        assert!(
            refused.contains("not a formula armsim can read"),
            "{refused}"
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
