//! Formula mistakes said in the writer's words, found before the parser sees the text: an
//! empty formula, unbalanced parentheses, `**` for a power, a missing operator between
//! two values, an unknown function or name (with the nearest valid one). Columns count
//! characters from 1.

/// The first mistake in `text`, as a sentence naming its column, or `None`. `functions`
/// and `names` are what the formula may call and read.
pub fn lint(text: &str, functions: &[&str], names: &[&str], available: &str) -> Option<String> {
    if text.trim().is_empty() {
        return Some("the formula is empty".into());
    }
    let tokens = tokenize(text);
    // Parentheses.
    let mut open: Vec<usize> = Vec::new();
    for token in &tokens {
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
            Kind::Operator(op) if op == "**" => {
                return Some(format!(
                    "use ^ for powers, not ** (column {})",
                    token.column
                ));
            }
            Kind::Word(word) => {
                let called = next.is_some_and(|n| n.kind == Kind::Open);
                let known = if called {
                    functions.contains(&word.as_str())
                } else {
                    names.contains(&word.as_str()) || functions.contains(&word.as_str())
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
            let ends_value = matches!(token.kind, Kind::Number(_) | Kind::Close)
                || matches!(&token.kind, Kind::Word(w) if !(functions.contains(&w.as_str()) && next.kind == Kind::Open));
            let starts_value = matches!(next.kind, Kind::Number(_) | Kind::Word(_) | Kind::Open);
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

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    Number(String),
    Word(String),
    Operator(String),
    Open,
    Close,
    Comma,
}

#[derive(Debug, Clone)]
struct Token {
    kind: Kind,
    text: String,
    /// From 1, in characters.
    column: usize,
}

fn tokenize(text: &str) -> Vec<Token> {
    let chars: Vec<char> = text.chars().collect();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let column = i + 1;
        let take = |i: &mut usize, keep: &dyn Fn(char) -> bool| {
            let start = *i;
            while *i < chars.len() && keep(chars[*i]) {
                *i += 1;
            }
            chars[start..*i].iter().collect::<String>()
        };
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            let mut number = take(&mut i, &|c| c.is_ascii_digit() || c == '.');
            // An exponent: 1e-3, 2.5E+4.
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let digits_at =
                    if i + 1 < chars.len() && (chars[i + 1] == '-' || chars[i + 1] == '+') {
                        i + 2
                    } else {
                        i + 1
                    };
                if digits_at < chars.len() && chars[digits_at].is_ascii_digit() {
                    let start = i;
                    i = digits_at;
                    take(&mut i, &|c| c.is_ascii_digit());
                    number.extend(chars[start..i].iter());
                }
            }
            tokens.push(Token {
                kind: Kind::Number(number.clone()),
                text: number,
                column,
            });
        } else if c.is_alphabetic() || c == '_' {
            let word = take(&mut i, &|c| c.is_alphanumeric() || c == '_');
            tokens.push(Token {
                kind: Kind::Word(word.clone()),
                text: word,
                column,
            });
        } else if c == '(' || c == ')' || c == ',' {
            i += 1;
            tokens.push(Token {
                kind: match c {
                    '(' => Kind::Open,
                    ')' => Kind::Close,
                    _ => Kind::Comma,
                },
                text: c.to_string(),
                column,
            });
        } else {
            let op = take(&mut i, &|c| "+-*/^<>=!%&|".contains(c));
            let op = if op.is_empty() {
                i += 1;
                c.to_string()
            } else {
                op
            };
            tokens.push(Token {
                kind: Kind::Operator(op.clone()),
                text: op,
                column,
            });
        }
    }
    tokens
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
        lint(text, &FUNCTIONS, &NAMES, "t, theta1")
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
        ] {
            assert_eq!(said(text), None, "{text}");
        }
    }
}
