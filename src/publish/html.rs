//! What the gallery and the diff report share: escaping, relative links, sizes, numbers, and
//! one inline style sheet (the pages fetch nothing and run no script).

/// `text` safe inside HTML text and attribute values.
pub fn escape(text: &str) -> String {
    let mut escaped = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => escaped.push_str("&amp;"),
            '<' => escaped.push_str("&lt;"),
            '>' => escaped.push_str("&gt;"),
            '"' => escaped.push_str("&quot;"),
            '\'' => escaped.push_str("&#39;"),
            c => escaped.push(c),
        }
    }
    escaped
}

/// An HTML id (and radio-group name) for `name` after `prefix`, one per name: letters,
/// digits, `.`, `_`, `-` and `/` are kept, every other character is written `~hex~`, so
/// `a-b.png`, `a/b.png` and `a b.png` get three ids (they got one, and one section's
/// buttons switched another's pictures) and no id holds a space.
pub fn id(prefix: &str, name: &str) -> String {
    let mut out = String::from(prefix);
    for c in name.chars() {
        if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-' | '/') {
            out.push(c);
        } else {
            out.push_str(&format!("~{:x}~", u32::from(c)));
        }
    }
    out
}

/// A `/`-separated relative path as a URL path: every byte but unreserved ones and `/`
/// percent-encoded, so names with spaces, `#`, `?` or non-ASCII letters still link from
/// `file://` and from an artifact viewer.
pub fn href(path: &str) -> String {
    let mut url = String::with_capacity(path.len());
    for byte in path.bytes() {
        if byte.is_ascii_alphanumeric() || b"-._~/".contains(&byte) {
            url.push(byte as char);
        } else {
            url.push_str(&format!("%{byte:02X}"));
        }
    }
    url
}

/// A byte count for people: `812 B`, `4.2 kB`, `31 kB`, `1.6 MB` (powers of 1000).
pub fn size(bytes: u64) -> String {
    const UNITS: [&str; 4] = ["kB", "MB", "GB", "TB"];
    if bytes < 1000 {
        return format!("{bytes} B");
    }
    let mut value = bytes as f64 / 1000.0;
    let mut unit = 0;
    while value >= 999.5 && unit + 1 < UNITS.len() {
        value /= 1000.0;
        unit += 1;
    }
    if value < 9.95 {
        format!("{value:.1} {}", UNITS[unit])
    } else {
        format!("{value:.0} {}", UNITS[unit])
    }
}

/// `value` to 4 significant digits, plain below 10⁶ and above 10⁻³, with a Unicode minus.
pub fn number(value: f64) -> String {
    if !value.is_finite() {
        return format!("{value}");
    }
    if value == 0.0 {
        return "0".into();
    }
    let magnitude = value.abs().log10().floor() as i32;
    let text = if (-3..6).contains(&magnitude) {
        let decimals = (3 - magnitude).max(0) as usize;
        format!("{value:.decimals$}")
    } else {
        format!("{value:.3e}")
    };
    let text = if text.starts_with('-') && text[1..].chars().all(|c| c == '0' || c == '.') {
        text[1..].to_string()
    } else {
        text
    };
    text.replacen('-', "\u{2212}", 1)
}

/// A page's start, up to and including its `<h1>`: the inline style sheet and `title`.
pub fn head(title: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{0}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{0}</h1>\n",
        escape(title)
    )
}

/// A page's end.
pub(crate) const FOOT: &str = "</body>\n</html>\n";

/// The style sheet of every page, inline.
pub(crate) const STYLE: &str = "
body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;margin:0 auto;max-width:2400px;
padding:1rem 1.5rem;color:#1a1a1a;background:#fff;line-height:1.4}
h1{font-size:1.5rem;margin:.5rem 0}
h2{font-size:1.2rem;margin:0 0 .3rem}
section{border-top:1px solid #ddd;padding:1rem 0}
code{font-family:ui-monospace,Menlo,Consolas,monospace;font-size:.9em}
.meta{color:#555;margin:.2rem 0 .6rem}
table{border-collapse:collapse;margin:.4rem 0}
th,td{border:1px solid #ddd;padding:.2rem .6rem;text-align:left;vertical-align:top}
th{background:#f5f5f5}
td.num{text-align:right;font-variant-numeric:tabular-nums}
.images{display:grid;grid-template-columns:repeat(auto-fill,minmax(min(100%,640px),1fr));gap:1rem;align-items:start}
.images>figure.wide{grid-column:1/-1}
figure{margin:0;max-width:100%}
figure img,figure video{max-width:100%;height:auto;border:1px solid #eee;display:block}
figcaption{font-size:.85rem;color:#555;margin-top:.2rem}
nav ul{columns:3 16rem;padding-left:1.2rem}
.keys{display:flex;flex-wrap:wrap;gap:.3rem 1.2rem;margin:.3rem 0 .8rem;padding:0;list-style:none}
.keys li{font-variant-numeric:tabular-nums}.keys b{font-weight:600;color:#555}
.swap>input{position:absolute;opacity:0}
.swap>label{display:inline-block;padding:.15rem .7rem;margin:0 .3rem .5rem 0;border:1px solid #bbb;border-radius:4px;cursor:pointer}
.swap>input:checked+label{background:#1a1a1a;color:#fff;border-color:#1a1a1a}
.swap>input:focus-visible+label{outline:2px solid #1f5fa8}
.swap>.pictures>figure{display:none}
.show-baseline:checked~.pictures>figure.baseline,.show-new:checked~.pictures>figure.new,.show-difference:checked~.pictures>figure.difference{display:block}
.show-side-by-side:checked~.pictures{display:flex;flex-wrap:wrap;gap:1rem;align-items:flex-start}
.show-side-by-side:checked~.pictures>figure{display:block;flex:0 0 calc(50% - .5rem);min-width:0}
.show-side-by-side:checked~.pictures>figure.difference{flex-basis:100%}
pre.unified{background:#f8f8f8;border:1px solid #ddd;padding:.5rem;overflow-x:auto}
pre.unified .add{color:#116611;background:#e6ffec}pre.unified .del{color:#b00020;background:#ffebe9}
pre.unified .hunk{color:#6a4fa0}pre.unified .file{color:#555}
.layout{font-weight:600}
details.identical-rows>summary{cursor:pointer;color:#2a7a2a}
.identical{color:#2a7a2a}.within-tolerance{color:#6a6a00}
.changed,.missing{color:#b00020;font-weight:600}.added{color:#1f5fa8}
";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_one_per_name_and_hold_no_space() {
        let ids: Vec<String> = ["a-b.png", "a/b.png", "a b.png", "a~20~b.png", "é.png"]
            .iter()
            .map(|name| id("artifact-", name))
            .collect();
        assert_eq!(ids[0], "artifact-a-b.png");
        assert_eq!(ids[1], "artifact-a/b.png");
        assert_eq!(ids[2], "artifact-a~20~b.png");
        assert_eq!(ids[3], "artifact-a~7e~20~7e~b.png");
        assert_eq!(ids[4], "artifact-~e9~.png");
        let distinct: std::collections::HashSet<_> = ids.iter().collect();
        assert_eq!(distinct.len(), ids.len());
        assert!(ids.iter().all(|id| !id.contains(char::is_whitespace)));
    }

    #[test]
    fn text_and_links_are_escaped() {
        assert_eq!(
            escape("<b>\"A&B\"</b>'"),
            "&lt;b&gt;&quot;A&amp;B&quot;&lt;/b&gt;&#39;"
        );
        assert_eq!(href("a b/θ#1?.png"), "a%20b/%CE%B8%231%3F.png");
        assert_eq!(href("damped_driven/arm.gif"), "damped_driven/arm.gif");
    }

    #[test]
    fn sizes_and_numbers_read_as_people_write_them() {
        assert_eq!(size(812), "812 B");
        assert_eq!(size(4_210), "4.2 kB");
        assert_eq!(size(31_400), "31 kB");
        assert_eq!(size(999_600), "1.0 MB");
        assert_eq!(size(1_600_000), "1.6 MB");
        assert_eq!(number(3.9699724), "3.970");
        assert_eq!(number(-0.00001), "\u{2212}1.000e-5");
        assert_eq!(number(17.66115), "17.66");
        assert_eq!(number(-2.5), "\u{2212}2.500");
        assert_eq!(number(123456.0), "123456");
        assert_eq!(number(0.0), "0");
    }
}
