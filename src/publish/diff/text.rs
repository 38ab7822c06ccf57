//! A unified diff of two texts (`diff -u`'s format, 3 lines of context), for the
//! `scenario.toml` copies two renders kept: what the input changed.
//!
//! Lines are matched by `similar`'s Myers diff (a shortest edit script, O((n+m)·d) time,
//! no size cap); the hunks are written here so that the text reads as GNU `diff -u`'s.

use similar::{Algorithm, ChangeTag, DiffOp};

/// Lines of context around each change.
const CONTEXT: usize = 3;

/// The unified diff of `old` to `new`, headed `--- {old_name}` / `+++ {new_name}`; `None`
/// when the texts have the same lines.
pub fn unified(old: &str, new: &str, old_name: &str, new_name: &str) -> Option<String> {
    let a: Vec<&str> = old.lines().collect();
    let b: Vec<&str> = new.lines().collect();
    let operations = similar::capture_diff_slices(Algorithm::Myers, &a, &b);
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
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_changed_line_reads_as_diff_u_writes_it() {
        let old = "a\nb\nc\nd\ntorque = 4.0\ne\nf\ng\nh\n";
        let new = "a\nb\nc\nd\ntorque = 4.5\ne\nf\ng\nh\n";
        // The hunk GNU diff -u prints for these two files.
        let expected = "--- old\n+++ new\n@@ -2,7 +2,7 @@\n b\n c\n d\n-torque = 4.0\n\
                        +torque = 4.5\n e\n f\n g\n";
        assert_eq!(unified(old, new, "old", "new").as_deref(), Some(expected));
        assert_eq!(unified(old, old, "old", "new"), None);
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
        let diff = unified(&old, &new, "a", "b").unwrap();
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
        let all = unified("", "x\ny\n", "a", "b").unwrap();
        assert!(all.contains("@@ -0,0 +1,2 @@\n+x\n+y\n"), "{all}");
    }
}
