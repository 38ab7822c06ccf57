//! Formula mistakes said in the writer's words, found before the parser sees the text: an
//! empty formula, unbalanced parentheses, `**` for a power, a missing operator between
//! two values, an unknown function or name (with the nearest valid one), a character no
//! formula holds, degrees written `90°` or `90 deg`. Columns count characters from 1.
//!
//! Every such mistake is found, not only the first: each comes with the edits that mend
//! its tokens (`**` read as `^`, an unknown name as 1, an unknown function as one taking as
//! many values, a missing operator put in, a stray `)` dropped), so the parser can then
//! look for what else is wrong in the mended formula without echoes of the first.

use super::lex::{Kind, Token};

/// Words that mean degrees after a number (`90 deg`, `90degrees`); a formula says `90*deg`.
const DEGREE_WORDS: [&str; 4] = ["deg", "degs", "degree", "degrees"];

/// One mistake of a formula, and how to mend its tokens so that the rest of the formula can
/// still be checked without the mistake echoing into more.
#[derive(Debug, Clone, PartialEq)]
pub struct Mistake<'a> {
    /// The mistake as a sentence naming its column.
    pub reason: String,
    /// What the parser sees instead; empty when nothing more can be checked.
    pub edits: Vec<Edit<'a>>,
}

/// A change to the tokens of a formula, by the index of the token it is at.
#[derive(Debug, Clone, PartialEq)]
pub enum Edit<'a> {
    /// The token becomes one of this kind and text (an operator keeps the text written,
    /// for later messages to quote).
    Replace(usize, Kind, &'a str),
    /// The token is dropped.
    Remove(usize),
    /// A token of this kind and text goes before this index (the length: at the end).
    Insert(usize, Kind, &'a str),
}

/// The first mistake in the formula of `tokens`, as a sentence naming its column, or `None`. `functions`
/// and `names` are what the formula may call and read.
pub fn lint(
    tokens: &[Token<'_>],
    functions: &[&str],
    names: &[&str],
    available: &str,
) -> Option<String> {
    mistakes(tokens, functions, names, available)
        .into_iter()
        .next()
        .map(|m| m.reason)
}

/// Every mistake in the formula of `tokens`, in the order of their columns within each
/// check (characters, parentheses, then words and operators), each with the edits that
/// mend it. The edits of different mistakes touch different tokens, so applying them all
/// ([`mend`]) gives a formula with none of these mistakes: what is still wrong with it is
/// independent of them.
pub fn mistakes<'a>(
    tokens: &[Token<'a>],
    functions: &[&str],
    names: &[&str],
    available: &str,
) -> Vec<Mistake<'a>> {
    if tokens.is_empty() {
        return vec![Mistake {
            reason: "the formula is empty".into(),
            edits: Vec::new(),
        }];
    }
    let mut found = stray_characters(tokens);
    found.extend(parentheses(tokens));
    found.extend(words_and_operators(tokens, functions, names, available));
    found
}

/// Whether the token at `k` is a function's name: a `(` follows it.
fn called(tokens: &[Token<'_>], k: usize) -> bool {
    tokens.get(k + 1).is_some_and(|n| n.kind == Kind::Open)
}

/// Whether the token at `k` ends a value: a number, a `)` or a name not called.
fn ends_value(tokens: &[Token<'_>], k: usize) -> bool {
    tokens.get(k).is_some_and(|t| {
        matches!(t.kind, Kind::Number | Kind::Close) || (t.kind == Kind::Word && !called(tokens, k))
    })
}

/// Whether the token at `k` starts a value: a number, a word or a `(`.
fn starts_value(tokens: &[Token<'_>], k: usize) -> bool {
    tokens
        .get(k)
        .is_some_and(|t| matches!(t.kind, Kind::Number | Kind::Word | Kind::Open))
}

/// Characters no formula holds (`°`, `=`, anything unknown), each read as `*` between two
/// values and dropped anywhere else.
fn stray_characters<'a>(tokens: &[Token<'a>]) -> Vec<Mistake<'a>> {
    let mut found = Vec::new();
    for (k, token) in tokens.iter().enumerate() {
        if token.kind != Kind::Unknown {
            continue;
        }
        let previous = k.checked_sub(1).and_then(|p| tokens.get(p));
        let hint = match (token.text, previous) {
            ("°", Some(number)) if number.kind == Kind::Number => {
                format!("; write degrees as {}*deg", number.text)
            }
            ("°", _) => "; write degrees as 90*deg".into(),
            ("=", _) => "; compare with ==".into(),
            _ => " (a formula has + - * / ^, comparisons, parentheses and commas)".into(),
        };
        // Between two values it stands for an operator; anywhere else it is dropped.
        let between = k > 0 && ends_value(tokens, k - 1) && starts_value(tokens, k + 1);
        let edit = if between {
            Edit::Replace(k, Kind::Operator("*"), token.text)
        } else {
            Edit::Remove(k)
        };
        found.push(Mistake {
            reason: format!(
                "`{}` at column {} is not part of a formula{hint}",
                token.text, token.column
            ),
            edits: vec![edit],
        });
    }
    found
}

/// A `)` that closes nothing (dropped), then each `(` never closed (closed at the end).
fn parentheses<'a>(tokens: &[Token<'a>]) -> Vec<Mistake<'a>> {
    let mut found = Vec::new();
    let mut open: Vec<usize> = Vec::new();
    for (k, token) in tokens.iter().enumerate() {
        match token.kind {
            Kind::Open => open.push(k),
            Kind::Close if open.pop().is_none() => found.push(Mistake {
                reason: format!("the ')' at column {} closes nothing", token.column),
                edits: vec![Edit::Remove(k)],
            }),
            _ => {}
        }
    }
    for &k in &open {
        found.push(Mistake {
            reason: format!("the '(' at column {} is never closed", tokens[k].column),
            edits: vec![Edit::Insert(tokens.len(), Kind::Close, ")")],
        });
    }
    found
}

/// Left to right: degrees after a number (`90 deg`), `**` for a power, unknown functions
/// and names, and a missing operator between two values.
fn words_and_operators<'a>(
    tokens: &[Token<'a>],
    functions: &[&str],
    names: &[&str],
    available: &str,
) -> Vec<Mistake<'a>> {
    let mut found = Vec::new();
    let commas = commas_within(tokens);
    let mut skip = None;
    for (k, token) in tokens.iter().enumerate() {
        if skip == Some(k) {
            continue;
        }
        let next = tokens.get(k + 1);
        // `90 deg`, `90degrees`: one mistake, not an unknown name and a missing operator.
        if token.kind == Kind::Number
            && let Some(word) = next
            && word.kind == Kind::Word
            && DEGREE_WORDS.contains(&word.text)
            && !called(tokens, k + 1)
        {
            let mut edits = vec![Edit::Insert(k + 1, Kind::Operator("*"), "*")];
            if word.text != "deg" {
                edits.push(Edit::Replace(k + 1, Kind::Word, "deg"));
            }
            let space = if word.column == token.column + token.text.chars().count() {
                ""
            } else {
                " "
            };
            found.push(Mistake {
                reason: format!(
                    "`{}{space}{}` at column {}: write degrees as {}*deg",
                    token.text, word.text, token.column, token.text
                ),
                edits,
            });
            skip = Some(k + 1);
            continue;
        }
        match &token.kind {
            Kind::Operator("**") => found.push(Mistake {
                reason: format!("use ^ for powers, not ** (column {})", token.column),
                edits: vec![Edit::Replace(k, Kind::Operator("^"), token.text)],
            }),
            Kind::Word => {
                let word = token.text;
                let is_called = called(tokens, k);
                let known = if is_called {
                    functions.contains(&word)
                } else {
                    names.contains(&word) || functions.contains(&word)
                };
                if !known {
                    found.push(Mistake {
                        reason: unknown_word(
                            word,
                            token.column,
                            is_called,
                            functions,
                            names,
                            available,
                        ),
                        edits: vec![if is_called {
                            Edit::Replace(k, Kind::Word, stand_in_function(commas[k + 1]))
                        } else {
                            Edit::Replace(k, Kind::Number, "1")
                        }],
                    });
                }
            }
            _ => {}
        }
        // Two values side by side: `10 sin(t)`, `2t`, `(t)(t)`.
        if let Some(next) = next
            && ends_value(tokens, k)
            && starts_value(tokens, k + 1)
        {
            found.push(Mistake {
                reason: format!(
                    "missing an operator between `{}` and `{}` (column {})",
                    token.text, next.text, next.column
                ),
                edits: vec![Edit::Insert(k + 1, Kind::Operator("*"), "*")],
            });
        }
    }
    found
}

/// "unknown function `sinn` at column 4; did you mean `sin`?", or of a name.
fn unknown_word(
    word: &str,
    column: usize,
    called: bool,
    functions: &[&str],
    names: &[&str],
    available: &str,
) -> String {
    let (what, pool) = if called {
        ("function", functions)
    } else {
        ("name", names)
    };
    let mut sentence = format!("unknown {what} `{word}` at column {column}");
    let joint_variable = ["theta", "omega"].iter().any(|prefix| {
        word.strip_prefix(prefix)
            .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
    });
    if joint_variable && !called {
        sentence.push_str(&format!(
            ", a joint the arm does not have (a formula may read {available})"
        ));
    } else if let Some(near) = nearest(word, pool) {
        sentence.push_str(&format!("; did you mean `{near}`?"));
    } else if !called {
        sentence.push_str(&format!(" (a formula may read {available})"));
    }
    sentence
}

/// For each token that is a `(`, how many top-level commas its parentheses hold (0 for
/// any other token): one pass, so that finding every unknown function stays linear.
fn commas_within(tokens: &[Token<'_>]) -> Vec<usize> {
    let mut commas = vec![0; tokens.len()];
    let mut open: Vec<usize> = Vec::new();
    for (k, token) in tokens.iter().enumerate() {
        match token.kind {
            Kind::Open => open.push(k),
            Kind::Close => {
                open.pop();
            }
            Kind::Comma => {
                if let Some(&at) = open.last() {
                    commas[at] += 1;
                }
            }
            _ => {}
        }
    }
    commas
}

/// A known function taking as many values as a call with `commas` top-level commas
/// passes, to stand in for an unknown one: `abs` for one value (or none), `max` for more.
fn stand_in_function(commas: usize) -> &'static str {
    if commas == 0 { "abs" } else { "max" }
}

/// `tokens` with the edits of `mistakes` made: what the parser reads to find the problems
/// that remain. An inserted token takes the column of the token it goes before.
pub fn mend<'a>(tokens: &[Token<'a>], mistakes: &[Mistake<'a>]) -> Vec<Token<'a>> {
    let mut replaced: Vec<Option<Token<'a>>> = tokens.iter().cloned().map(Some).collect();
    let mut inserted: Vec<Vec<Token<'a>>> = vec![Vec::new(); tokens.len() + 1];
    let end_column = tokens
        .last()
        .map_or(1, |t| t.column + t.text.chars().count());
    for edit in mistakes.iter().flat_map(|m| &m.edits) {
        match *edit {
            Edit::Replace(k, kind, text) => {
                if let Some(Some(token)) = replaced.get_mut(k) {
                    token.kind = kind;
                    token.text = text;
                }
            }
            Edit::Remove(k) => {
                if let Some(slot) = replaced.get_mut(k) {
                    *slot = None;
                }
            }
            Edit::Insert(k, kind, text) => {
                let column = tokens.get(k).map_or(end_column, |t| t.column);
                if let Some(list) = inserted.get_mut(k) {
                    list.push(Token { kind, text, column });
                }
            }
        }
    }
    let mut mended = Vec::with_capacity(tokens.len() + 4);
    for (k, token) in replaced.into_iter().enumerate() {
        mended.append(&mut inserted[k]);
        mended.extend(token);
    }
    mended.append(&mut inserted[tokens.len()]);
    mended
}

/// The valid name closest to `word`: the same letters in another case, else one within a
/// Levenshtein distance of 2 (and less than half its length).
fn nearest<'a>(word: &str, pool: &[&'a str]) -> Option<&'a str> {
    if let Some(same) = pool.iter().find(|p| p.eq_ignore_ascii_case(word)) {
        return Some(same);
    }
    pool.iter()
        .map(|p| (strsim::levenshtein(word, p), *p))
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
    fn suggestions_count_a_swap_of_two_letters_as_two_edits() {
        // Levenshtein, not optimal string alignment: `cso` is 2 edits from `cos`, too far
        // for a 3-letter word, where a transposition-counting distance would make it 1.
        assert_eq!(nearest("cso", &FUNCTIONS), None);
        assert_eq!(strsim::levenshtein("cso", "cos"), 2);
        assert_eq!(nearest("sinn", &FUNCTIONS), Some("sin"));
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

    fn all(text: &str) -> Vec<String> {
        mistakes(
            &super::super::lex::tokenize(text),
            &FUNCTIONS,
            &NAMES,
            "t, theta1",
        )
        .into_iter()
        .map(|m| m.reason)
        .collect()
    }

    fn mended(text: &str) -> String {
        let tokens = super::super::lex::tokenize(text);
        let found = mistakes(&tokens, &FUNCTIONS, &NAMES, "t, theta1");
        mend(&tokens, &found)
            .iter()
            .map(|t| match t.kind {
                Kind::Operator(op) => op,
                _ => t.text,
            })
            .collect::<Vec<_>>()
            .join(" ")
    }

    #[test]
    fn independent_mistakes_are_all_found_and_none_twice() {
        assert_eq!(
            all("12*sinn(2*t) + 3*t**2"),
            [
                "unknown function `sinn` at column 4; did you mean `sin`?",
                "use ^ for powers, not ** (column 19)"
            ]
        );
        // An unknown function is not also a value missing an operator before its `(`.
        assert_eq!(all("foo(t) + 1").len(), 1);
        // `90 deg` is one mistake, not a missing operator and an unknown name.
        assert_eq!(
            all("90 degrees + 2t"),
            [
                "`90 degrees` at column 1: write degrees as 90*deg",
                "missing an operator between `2` and `t` (column 15)"
            ]
        );
        assert_eq!(
            all("45°"),
            ["`°` at column 3 is not part of a formula; write degrees as 45*deg"]
        );
        assert_eq!(
            all("((t"),
            [
                "the '(' at column 1 is never closed",
                "the '(' at column 2 is never closed"
            ]
        );
        assert_eq!(all("10*sin(2*t)"), Vec::<String>::new());
    }

    #[test]
    fn mended_formulas_read_without_the_mistakes() {
        assert_eq!(
            mended("12*sinn(2*t) + 3*t**2"),
            "12 * abs ( 2 * t ) + 3 * t ^ 2"
        );
        assert_eq!(mended("hypt(t, 1) + zz"), "max ( t , 1 ) + 1");
        assert_eq!(mended("90deg"), "90 * deg");
        assert_eq!(mended("90 degrees"), "90 * deg");
        assert_eq!(mended("t % 2"), "t * 2");
        assert_eq!(mended("90° + t"), "90 + t");
        assert_eq!(mended("t) + (t"), "t + ( t )");
        assert_eq!(mended("2t"), "2 * t");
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
