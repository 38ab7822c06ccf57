//! A unified diff of two texts (`diff -u`'s format, 3 lines of context), for the
//! `scenario.toml` copies two renders kept: what the input changed.
//!
//! Lines are matched by `similar`'s Myers diff (a shortest edit script, O((n+m)·d) time);
//! the hunks are written here so that the text reads as GNU `diff -u`'s. The search for
//! the shortest script stops at a deadline ([`search_until`]: [`SEARCH`] or the
//! `--timeout`, whichever comes first), and `similar` then finishes with a longer but
//! still exact script, so that two scenario copies of 80 000 changed lines are a diff in
//! a second, not in minutes.

use similar::{Algorithm, ChangeTag, DiffOp};

/// Lines of context around each change.
const CONTEXT: usize = 3;

/// The longest a search for the shortest line diff may take.
pub const SEARCH: std::time::Duration = std::time::Duration::from_secs(1);

/// When the search for the shortest line diffs of a comparison starting now stops: after
/// [`SEARCH`], or at `cancel`'s deadline if that comes first.
pub fn search_until(cancel: crate::deadline::Cancel) -> std::time::Instant {
    let budget = std::time::Instant::now() + SEARCH;
    cancel
        .deadline()
        .map_or(budget, |deadline| deadline.at.min(budget))
}

/// The unified diff of `old` to `new`, headed `--- {old_name}` / `+++ {new_name}`; `None`
/// when the texts have the same lines. The shortest diff is searched for until `until`.
pub fn unified(
    old: &str,
    new: &str,
    old_name: &str,
    new_name: &str,
    until: std::time::Instant,
) -> Option<String> {
    let a: Vec<&str> = old.lines().collect();
    let b: Vec<&str> = new.lines().collect();
    let operations = similar::capture_diff_slices_deadline(Algorithm::Myers, &a, &b, Some(until));
    if operations
        .iter()
        .all(|operation| matches!(operation, DiffOp::Equal { .. }))
    {
        return None;
    }
    let mut out = format!("--- {old_name}\n+++ {new_name}\n");
    // Changes no more than 2 × CONTEXT same lines apart share a hunk.
    for hunk in similar::group_diff_ops(operations, CONTEXT) {
        let (Some(first), Some(last)) = (hunk.first(), hunk.last()) else {
            continue;
        };
        let old_lines = first.old_range().start..last.old_range().end;
        let new_lines = first.new_range().start..last.new_range().end;
        out.push_str(&format!(
            "@@ -{} +{} @@\n",
            range(old_lines),
            range(new_lines)
        ));
        // Within a replacement, removals come before additions.
        for change in hunk
            .iter()
            .flat_map(|operation| operation.iter_changes(&a, &b))
        {
            let sign = match change.tag() {
                ChangeTag::Equal => ' ',
                ChangeTag::Delete => '-',
                ChangeTag::Insert => '+',
            };
            out.push_str(&format!("{sign}{}\n", change.value()));
        }
    }
    Some(out)
}

/// A hunk header's range of 0-based `lines` as `diff -u` writes it: `first,count` with
/// 1-based `first`, `first` alone for one line, and an empty range naming the line before.
fn range(lines: std::ops::Range<usize>) -> String {
    let count = lines.len();
    let first = if count == 0 {
        lines.start
    } else {
        lines.start + 1
    };
    if count == 1 {
        format!("{first}")
    } else {
        format!("{first},{count}")
    }
}
/// The two scenario copies at `path`, line by line.
pub(super) fn compare_copies(
    path: &str,
    bytes: [&[u8]; 2],
    until: std::time::Instant,
) -> super::Detail {
    // No scenario is longer (check refuses it); a copy that is was not written by armsim,
    // and diffing it line by line could take minutes and gigabytes.
    let most = crate::scenario::MAX_FILE_BYTES;
    if bytes.iter().any(|b| b.len() as u64 > most) {
        return super::Detail::Text {
            reason: format!(
                "the scenario changed (a copy over {} MiB: not compared line by line)",
                most >> 20
            ),
            unified: None,
        };
    }
    let text = |bytes: &[u8]| String::from_utf8_lossy(bytes).into_owned();
    let name = |side: &str| format!("{side}/{path}");
    let unified = unified(
        &text(bytes[0]),
        &text(bytes[1]),
        &name("baseline"),
        &name("new"),
        until,
    );
    let reason = if unified.is_some() {
        "the scenario changed".into()
    } else {
        "the scenario's lines are the same, its bytes not (line endings?)".into()
    };
    super::Detail::Text { reason, unified }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn later() -> std::time::Instant {
        std::time::Instant::now() + SEARCH
    }

    #[test]
    fn a_search_cut_short_still_gives_an_exact_diff() {
        // Issue 29 item 4: 80 000 changed lines took 140 s. With no time to search, the
        // script is longer than the shortest but still turns old into new.
        let old: String = (0..80_000).map(|i| format!("a{i} = {i}\n")).collect();
        let new: String = (0..80_000).map(|i| format!("a{i} = {}\n", i + 1)).collect();
        let diff = unified(&old, &new, "a", "b", std::time::Instant::now()).unwrap();
        let (mut rebuilt, mut removed) = (Vec::new(), Vec::new());
        for line in diff.lines().skip(2).filter(|l| !l.starts_with("@@")) {
            match line.split_at(1) {
                ("+" | " ", rest) => rebuilt.push(rest),
                ("-", rest) => removed.push(rest),
                _ => panic!("{line}"),
            }
        }
        assert_eq!(rebuilt, new.lines().collect::<Vec<_>>());
        assert_eq!(removed.len(), 80_000);
    }

    #[test]
    fn one_changed_line_reads_as_diff_u_writes_it() {
        let old = "a\nb\nc\nd\ntorque = 4.0\ne\nf\ng\nh\n";
        let new = "a\nb\nc\nd\ntorque = 4.5\ne\nf\ng\nh\n";
        // The hunk GNU diff -u prints for these two files.
        let expected = "--- old\n+++ new\n@@ -2,7 +2,7 @@\n b\n c\n d\n-torque = 4.0\n\
                        +torque = 4.5\n e\n f\n g\n";
        assert_eq!(
            unified(old, new, "old", "new", later()).as_deref(),
            Some(expected)
        );
        assert_eq!(unified(old, old, "old", "new", later()), None);
    }

    #[test]
    fn far_apart_changes_make_two_hunks_and_insertions_name_the_line_before() {
        let old: String = (1..=20).map(|i| format!("{i}\n")).collect();
        let new: String = (1..=20)
            .map(|i| match i {
                2 => "two\n".to_string(),
                15 => "15\nnew\n".to_string(),
                i => format!("{i}\n"),
            })
            .collect();
        let diff = unified(&old, &new, "a", "b", later()).unwrap();
        assert_eq!(diff.matches("@@ ").count(), 2, "{diff}");
        assert!(
            diff.contains("@@ -1,5 +1,5 @@\n 1\n-2\n+two\n 3\n"),
            "{diff}"
        );
        assert!(
            diff.contains("@@ -13,6 +13,7 @@\n 13\n 14\n 15\n+new\n 16\n"),
            "{diff}"
        );
        // Everything added to an empty file: GNU diff writes -0,0.
        let all = unified("", "x\ny\n", "a", "b", later()).unwrap();
        assert!(all.contains("@@ -0,0 +1,2 @@\n+x\n+y\n"), "{all}");
    }
}
