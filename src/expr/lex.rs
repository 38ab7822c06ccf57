//! Formula text into tokens, each with its column (characters from 1). One pass, linear in
//! the text's length; the linter and the parser read the same tokens.

/// What a token is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// Digits with an optional `.` and exponent (`2`, `.5`, `1.5e-3`, `2E+4`).
    Number,
    /// A name: a variable, a constant or a function.
    Word,
    /// One of [`OPERATORS`].
    Operator(&'static str),
    Open,
    Close,
    Comma,
    /// A character no formula may hold (`%`, `=`, `°` …).
    Unknown,
}

/// A piece of the formula.
#[derive(Debug, Clone, PartialEq)]
pub struct Token<'a> {
    pub kind: Kind,
    /// The token as written.
    pub text: &'a str,
    /// From 1, in characters.
    pub column: usize,
}

/// Operators, longest first so that `<=` is not read as `<` and `=`. `**` is read so that
/// the linter can say to write `^`.
pub const OPERATORS: [&str; 12] = [
    "**", "<=", ">=", "==", "!=", "+", "-", "*", "/", "^", "<", ">",
];

/// The tokens of `text`, in order. Whitespace separates tokens and is dropped.
pub(crate) fn tokenize(text: &str) -> Vec<Token<'_>> {
    // Byte offsets of the characters; the index in this list is the column less one.
    let chars: Vec<(usize, char)> = text.char_indices().collect();
    let byte = |i: usize| chars.get(i).map_or(text.len(), |&(at, _)| at);
    let is = |i: usize, keep: &dyn Fn(char) -> bool| chars.get(i).is_some_and(|&(_, c)| keep(c));
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let (start, c) = chars[i];
        let column = i + 1;
        let mut next = i + 1;
        let kind = if c.is_whitespace() {
            i = next;
            continue;
        } else if c.is_ascii_digit() || c == '.' {
            while is(next, &|c| c.is_ascii_digit() || c == '.') {
                next += 1;
            }
            // An exponent: 1e-3, 2.5E+4; `2e` alone is 2 beside the constant e.
            if is(next, &|c| c == 'e' || c == 'E') {
                let signed = is(next + 1, &|c| c == '+' || c == '-');
                let digits = next + 1 + usize::from(signed);
                if is(digits, &|c| c.is_ascii_digit()) {
                    next = digits;
                    while is(next, &|c| c.is_ascii_digit()) {
                        next += 1;
                    }
                }
            }
            Kind::Number
        } else if c.is_alphabetic() || c == '_' {
            while is(next, &|c| c.is_alphanumeric() || c == '_') {
                next += 1;
            }
            Kind::Word
        } else if c == '(' {
            Kind::Open
        } else if c == ')' {
            Kind::Close
        } else if c == ',' {
            Kind::Comma
        } else if let Some(op) = OPERATORS.iter().find(|op| text[start..].starts_with(*op)) {
            // Operators are ASCII: one character a byte.
            next = i + op.len();
            Kind::Operator(op)
        } else {
            Kind::Unknown
        };
        tokens.push(Token {
            kind,
            text: &text[start..byte(next)],
            column,
        });
        i = next;
    }
    tokens
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(text: &str) -> Vec<&str> {
        tokenize(text).into_iter().map(|t| t.text).collect()
    }

    #[test]
    fn operators_split_where_maths_does() {
        assert_eq!(texts("2*-t"), ["2", "*", "-", "t"]);
        assert_eq!(texts("a--b"), ["a", "-", "-", "b"]);
        assert_eq!(texts("t^-2"), ["t", "^", "-", "2"]);
        assert_eq!(texts("t<=1"), ["t", "<=", "1"]);
        assert_eq!(texts("t**2"), ["t", "**", "2"]);
        assert_eq!(texts("t%2"), ["t", "%", "2"]);
    }

    #[test]
    fn numbers_take_their_exponent() {
        assert_eq!(texts("1e3*t"), ["1e3", "*", "t"]);
        assert_eq!(texts("1.5e-3*t"), ["1.5e-3", "*", "t"]);
        assert_eq!(texts("2.5E+4"), ["2.5E+4"]);
        assert_eq!(texts("2e"), ["2", "e"]);
        assert_eq!(texts("2e-t"), ["2", "e", "-", "t"]);
        assert_eq!(texts(".5"), [".5"]);
    }

    #[test]
    fn columns_count_characters() {
        let tokens = tokenize("θ + 90°");
        let columns: Vec<usize> = tokens.iter().map(|t| t.column).collect();
        assert_eq!(columns, [1, 3, 5, 7]);
        assert_eq!(tokens[3].kind, Kind::Unknown);
    }
}
