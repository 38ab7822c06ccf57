//! Hints and suggestions for the slips people make in scenario files: the closest
//! expected name for a misspelt one, and the TOML layout mistakes behind a confusing error.

/// The top-level fields of a scenario file.
pub(super) const TOP_LEVEL: [&str; 10] = [
    "title", "model", "gravity", "duration", "fps", "solver", "joints", "outputs", "compare",
    "variants",
];

/// A hint for the TOML layout slips people make: a top-level field written after a
/// `[[joints]]` header (TOML reads it as part of that joint), or `[outputs]` with single
/// brackets (one table where a list of tables is wanted).
pub(super) fn layout_hint(field: &str, message: &str) -> String {
    if let Some(name) = message
        .strip_prefix("unknown field `")
        .and_then(|rest| rest.split_once('`'))
        .map(|(name, _)| name)
    {
        let table = field.split('.').next().unwrap_or_default();
        let in_array = ["joints[", "outputs[", "variants["]
            .iter()
            .any(|prefix| table.starts_with(prefix));
        if in_array
            && TOP_LEVEL.contains(&name)
            && !field.contains(".motor")
            && !field.contains(".controller")
        {
            let header = table.split('[').next().unwrap_or_default();
            return format!(
                "; `{name}` belongs at the top of the file, before the first [[{header}]] \
                 (after it, TOML reads it as part of {table})"
            );
        }
    }
    for list in ["joints", "outputs", "variants"] {
        if field == list && message.contains("expected a sequence") {
            return format!("; write [[{list}]] with double brackets, one table per entry");
        }
    }
    String::new()
}

/// serde's "unknown field `mas`, expected one of `length`, `mass`, …" (or "unknown
/// variant"), with the closest expected name suggested when one is near.
pub(super) fn with_suggestion(message: &str) -> String {
    let Some((head, expected)) = message.split_once(", expected ") else {
        return message.to_string();
    };
    let unknown = head
        .strip_prefix("unknown field `")
        .or_else(|| head.strip_prefix("unknown variant `"))
        .and_then(|rest| rest.strip_suffix('`'));
    let Some(unknown) = unknown else {
        return message.to_string();
    };
    let candidates = expected.split('`').skip(1).step_by(2);
    let best = candidates
        .map(|candidate| {
            (
                crate::message::edit_distance(&unknown.to_lowercase(), candidate),
                candidate,
            )
        })
        .min_by_key(|(distance, _)| *distance);
    match best {
        Some((distance, candidate)) if distance <= 2.max(unknown.len() / 3) => {
            format!("{message}; did you mean `{candidate}`?")
        }
        _ => message.to_string(),
    }
}

/// `line L, column C` of a byte span in `text`, or empty when there is none.
pub(super) fn location(text: &str, span: Option<std::ops::Range<usize>>) -> String {
    let Some(span) = span else {
        return String::new();
    };
    let before = &text[..span.start.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    format!("line {line}, column {column}")
}
