//! User-facing error lines stay one line, whatever they quote, and short: a number is
//! written in at most 17 digits and a quoted name is cut ([`brief`]).

use std::borrow::Cow;

/// `text` with line breaks and other control characters escaped (`\n`, `\u{7}`, …), so an
/// error that quotes a file's contents or a file name is still one line.
pub fn one_line(text: &str) -> Cow<'_, str> {
    if !text.chars().any(char::is_control) {
        return Cow::Borrowed(text);
    }
    Cow::Owned(
        text.chars()
            .map(|c| {
                if c.is_control() {
                    c.escape_default().collect()
                } else {
                    c.to_string()
                }
            })
            .collect(),
    )
}

/// The longest word [`brief`] leaves whole, characters.
const LONGEST_WORD: usize = 80;

/// `text` one line ([`one_line`]) and short: a number written with more than 17 digits
/// (Rust writes 1e300 as 301 of them) is written as `1e300`, and any other word longer than
/// 80 characters (a 1 MB field name, quoted back) is cut to its first 60 and its length.
/// Words are what lies between spaces, less the brackets, quotes and commas around them.
pub fn brief(text: &str) -> String {
    let text = one_line(text);
    let mut out = String::with_capacity(text.len().min(4096));
    for (k, word) in text.split(' ').enumerate() {
        if k > 0 {
            out.push(' ');
        }
        let edge = |c: char| "()[]{}`\"',;:".contains(c);
        let core = word.trim_matches(edge);
        if core.chars().count() <= 17 || core.is_empty() {
            out.push_str(word);
            continue;
        }
        let start = word.find(core).unwrap_or(0);
        let (before, after) = (&word[..start], &word[start + core.len()..]);
        let shortened = match core.parse::<f64>() {
            Ok(v) if v.is_finite() && core.bytes().filter(u8::is_ascii_digit).count() > 17 => {
                format!("{v:e}")
            }
            _ if core.chars().count() > LONGEST_WORD => {
                let head: String = core.chars().take(60).collect();
                format!("{head}… ({} characters)", core.chars().count())
            }
            _ => core.to_string(),
        };
        out.push_str(before);
        out.push_str(&shortened);
        out.push_str(after);
    }
    out
}

/// "1 problem", "2 problems", "0 scenario files".
pub fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_numbers_and_names_are_written_short() {
        let huge = format!("got [{}, 1]", -1e300);
        assert_eq!(brief(&huge), "got [-1e300, 1]");
        assert_eq!(brief("x = 0.1 and 123456789"), "x = 0.1 and 123456789");
        assert_eq!(brief("3000000000000000038552928087 frames"), "3e27 frames");
        let name = "x".repeat(1_000_000);
        let line = brief(&format!("{name}: unknown field `{name}`, expected `a`"));
        assert!(line.len() < 300, "{line}");
        assert!(
            line.contains("(1000000 characters)`, expected `a`"),
            "{line}"
        );
        assert_eq!(brief("a\nb"), "a\\nb");
    }

    #[test]
    fn control_characters_are_escaped_and_the_rest_kept() {
        assert_eq!(one_line("plain θ text"), "plain θ text");
        assert_eq!(one_line("a\nb\r\tc\u{7}"), "a\\nb\\r\\tc\\u{7}");
    }
}
