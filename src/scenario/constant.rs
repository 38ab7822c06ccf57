//! Fields that hold one number — an angle, a rate, a range end — written as a number in
//! rad (rad/s), or as a constant formula in quotes with `pi` and `deg` (= π/180):
//! `angle = "90*deg"`, `theta = ["-180*deg", "180*deg"]`.

use serde::{Deserialize, Deserializer};

use crate::expr::Expression;

/// A number, or a formula that must come out constant.
#[derive(Debug, Clone, PartialEq)]
pub enum Constant {
    Number(f64),
    Formula(String),
}

impl<'de> Deserialize<'de> for Constant {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        match toml::Value::deserialize(deserializer)? {
            toml::Value::Integer(i) => Ok(Constant::Number(i as f64)),
            toml::Value::Float(x) => Ok(Constant::Number(x)),
            toml::Value::String(text) => Ok(Constant::Formula(text)),
            other => Err(serde::de::Error::custom(format!(
                "must be a number, or a constant formula in quotes such as \"90*deg\" (got a {})",
                other.type_str()
            ))),
        }
    }
}

/// Names a constant must not read: time and the state.
fn state_names() -> Vec<String> {
    let mut names = vec!["t".to_string()];
    for i in 1..=32 {
        names.push(format!("theta{i}"));
        names.push(format!("omega{i}"));
    }
    names
}

impl Constant {
    /// The value, or why there is none.
    pub fn value(&self) -> Result<f64, String> {
        let value = match self {
            Constant::Number(x) => *x,
            Constant::Formula(text) => {
                let names = state_names();
                let names: Vec<&str> = names.iter().map(String::as_str).collect();
                let expression = Expression::parse_described(
                    text,
                    &names,
                    "pi, deg (a constant: no t, no state)",
                )
                .map_err(|e| e.to_string())?;
                match expression.as_constant() {
                    Some(value) => value,
                    None => {
                        return Err(format!(
                            "needs a constant, but \"{text}\" reads t or the state"
                        ));
                    }
                }
            }
        };
        if value.is_finite() {
            Ok(value)
        } else {
            Err(format!("must be a finite number (got {value})"))
        }
    }
}
