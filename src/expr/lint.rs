//! Formula mistakes said in the writer's words, found before the parser sees the text: an
//! empty formula, unbalanced parentheses, `**` for a power, a missing operator between
//! two values, an unknown function or name (with the nearest valid one), a character no
//! formula holds. Columns count characters from 1.

use super::lex::{Kind, Token};

/// The first mistake in the formula of `tokens`, as a sentence naming its column, or `None`. `functions`
/// and `names` are what the formula may call and read.
pub fn lint(
    tokens: &[Token<'_>],
    functions: &[&str],
    names: &[&str],
    available: &str,
) -> Option<String> {
    if tokens.is_empty() {
        return Some("the formula is empty".into());
    }
    if let Some(token) = tokens.iter().find(|t| t.kind == Kind::Unknown) {
        let hint = match token.text {
            "°" => "; write degrees as 90*deg",
            "=" => "; compare with ==",
            _ => " (a formula has + - * / ^, comparisons, parentheses and commas)",
        };
        return Some(format!(
            "`{}` at column {} is not part of a formula{hint}",
            token.text, token.column
        ));
    }
    // Parentheses.
    let mut open: Vec<usize> = Vec::new();
    for token in tokens {
        match token.kind {
            Kind::Open => open.push(token.column),
            Kind::Close if open.pop().is_none() => {
                return Some(format!("the ')' at column {} closes nothing", token.column));
            }
            _ => {}
        }
    }
    if let Some(column) = open.first() {
        return Some(format!("the '(' at column {column} is never closed"));
    }
    for (k, token) in tokens.iter().enumerate() {
        let next = tokens.get(k + 1);
        match &token.kind {
            Kind::Operator("**") => {
                return Some(format!(
                    "use ^ for powers, not ** (column {})",
                    token.column
                ));
            }
            Kind::Word => {
                let word = token.text;
                let called = next.is_some_and(|n| n.kind == Kind::Open);
                let known = if called {
                    functions.contains(&word)
                } else {
                    names.contains(&word) || functions.contains(&word)
                };
                if !known {
                    let (what, pool): (&str, Vec<&str>) = if called {
                        ("function", functions.to_vec())
                    } else {
                        ("name", names.to_vec())
                    };
                    let mut sentence =
                        format!("unknown {what} `{word}` at column {}", token.column);
                    let joint_variable = ["theta", "omega"].iter().any(|prefix| {
                        word.strip_prefix(prefix)
                            .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
                    });
                    if joint_variable && !called {
                        sentence.push_str(&format!(
                            ", a joint the arm does not have (a formula may read {available})"
                        ));
                    } else if let Some(near) = nearest(word, &pool) {
                        sentence.push_str(&format!("; did you mean `{near}`?"));
                    } else if !called {
                        sentence.push_str(&format!(" (a formula may read {available})"));
                    }
                    return Some(sentence);
                }
            }
            _ => {}
        }
        // Two values side by side: `10 sin(t)`, `2t`, `(t)(t)`.
        if let Some(next) = next {
            let ends_value = matches!(token.kind, Kind::Number | Kind::Close)
                || (token.kind == Kind::Word
                    && !(functions.contains(&token.text) && next.kind == Kind::Open));
            let starts_value = matches!(next.kind, Kind::Number | Kind::Word | Kind::Open);
            if ends_value && starts_value {
                return Some(format!(
                    "missing an operator between `{}` and `{}` (column {})",
                    token.text, next.text, next.column
                ));
            }
        }
    }
    None
}

/// The valid name closest to `word`: the same letters in another case, else one within an
/// edit distance of 2 (and less than half its length).
fn nearest<'a>(word: &str, pool: &[&'a str]) -> Option<&'a str> {
    if let Some(same) = pool.iter().find(|p| p.eq_ignore_ascii_case(word)) {
        return Some(same);
    }
    pool.iter()
        .map(|p| (crate::message::edit_distance(word, p), *p))
        .filter(|(d, p)| *d <= 2 && *d * 2 < word.len().max(p.len()))
        .min_by_key(|(d, p)| (*d, *p))
        .map(|(_, p)| p)
}

#[cfg(test)]
mod tests {
    use super::*;

    const FUNCTIONS: [&str; 4] = ["sin", "cos", "exp", "max"];
    const NAMES: [&str; 3] = ["t", "theta1", "pi"];

    fn said(text: &str) -> Option<String> {
        lint(
            &super::super::lex::tokenize(text),
            &FUNCTIONS,
            &NAMES,
            "t, theta1",
        )
    }

    #[test]
    fn mistakes_are_said_in_the_writers_words() {
        assert_eq!(
            said("10*sinn(2*t)").unwrap(),
            "unknown function `sinn` at column 4; did you mean `sin`?"
        );
        assert_eq!(
            said("10*Sin(t)").unwrap(),
            "unknown function `Sin` at column 4; did you mean `sin`?"
        );
        assert_eq!(
            said("10 sin(t)").unwrap(),
            "missing an operator between `10` and `sin` (column 4)"
        );
        assert_eq!(
            said("10*t**2").unwrap(),
            "use ^ for powers, not ** (column 5)"
        );
        assert_eq!(
            said("10*(t").unwrap(),
            "the '(' at column 4 is never closed"
        );
        assert_eq!(said("t)").unwrap(), "the ')' at column 2 closes nothing");
        assert_eq!(said("  ").unwrap(), "the formula is empty");
        assert_eq!(
            said("thet1*2").unwrap(),
            "unknown name `thet1` at column 1; did you mean `theta1`?"
        );
        assert_eq!(
            said("zzz").unwrap(),
            "unknown name `zzz` at column 1 (a formula may read t, theta1)"
        );
        assert_eq!(
            said("90°").unwrap(),
            "`°` at column 3 is not part of a formula; write degrees as 90*deg"
        );
        assert_eq!(
            said("t % 2").unwrap(),
            "`%` at column 3 is not part of a formula (a formula has + - * / ^, comparisons, parentheses and commas)"
        );
        assert_eq!(
            said("2t").unwrap(),
            "missing an operator between `2` and `t` (column 2)"
        );
    }

    #[test]
    fn good_formulas_pass() {
        for text in [
            "10*sin(2*t)",
            "max(t, 1) - 2.5e-3*theta1",
            "pi/2*(t >= 0.5)",
            "-t^2",
            "exp(-t)*cos(t)",
            "1E+3",
            "2*-t",
            "t^-2",
        ] {
            assert_eq!(said(text), None, "{text}");
        }
    }
}
