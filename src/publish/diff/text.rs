//! A unified diff of two texts (`diff -u`'s format, 3 lines of context), for the
//! `scenario.toml` copies two renders kept: what the input changed.
//!
//! Lines are matched by a longest common subsequence, after the common start and end are
//! taken off; scenario files are small, and a middle larger than [`MAX_CELLS`] is shown
//! as removed then added (a correct diff, only not the shortest). Written here rather than
//! taken from a crate: forty lines, and no new dependency.

/// The most cells (lines of one middle × lines of the other) the LCS table may have.
pub const MAX_CELLS: usize = 4_000_000;

/// Lines of context around each change.
const CONTEXT: usize = 3;

/// One line of the edit script.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Edit {
    Same,
    Removed,
    Added,
}

/// The unified diff of `old` to `new`, headed `--- {old_name}` / `+++ {new_name}`; `None`
/// when the texts have the same lines.
pub fn unified(old: &str, new: &str, old_name: &str, new_name: &str) -> Option<String> {
    let a: Vec<&str> = old.lines().collect();
    let b: Vec<&str> = new.lines().collect();
    let script = edits(&a, &b);
    if script.iter().all(|e| *e == Edit::Same) {
        return None;
    }
    let mut out = format!("--- {old_name}\n+++ {new_name}\n");
    // Positions in `a` and `b` before each step of the script.
    let mut at = Vec::with_capacity(script.len() + 1);
    let (mut i, mut j) = (0, 0);
    for e in &script {
        at.push((i, j));
        match e {
            Edit::Same => (i, j) = (i + 1, j + 1),
            Edit::Removed => i += 1,
            Edit::Added => j += 1,
        }
    }
    at.push((i, j));
    let changed: Vec<usize> = (0..script.len())
        .filter(|&k| script[k] != Edit::Same)
        .collect();
    let mut k = 0;
    while k < changed.len() {
        // A hunk: changes no more than 2 × CONTEXT same lines apart, with context round.
        let start = changed[k].saturating_sub(CONTEXT);
        let mut last = changed[k];
        while k + 1 < changed.len() && changed[k + 1] - last <= 2 * CONTEXT + 1 {
            k += 1;
            last = changed[k];
        }
        let end = (last + 1 + CONTEXT).min(script.len());
        let (a0, b0) = at[start];
        let (a1, b1) = at[end];
        let range = |from: usize, to: usize| {
            let n = to - from;
            // As `diff -u` writes it: an empty range names the line before it.
            let first = if n == 0 { from } else { from + 1 };
            if n == 1 {
                format!("{first}")
            } else {
                format!("{first},{n}")
            }
        };
        out.push_str(&format!("@@ -{} +{} @@\n", range(a0, a1), range(b0, b1)));
        for step in start..end {
            let (i, j) = at[step];
            match script[step] {
                Edit::Same => out.push_str(&format!(" {}\n", a[i])),
                Edit::Removed => out.push_str(&format!("-{}\n", a[i])),
                Edit::Added => out.push_str(&format!("+{}\n", b[j])),
            }
        }
        k += 1;
    }
    Some(out)
}

/// The edit script from `a` to `b`: removals before additions within a change.
fn edits(a: &[&str], b: &[&str]) -> Vec<Edit> {
    let prefix = a.iter().zip(b).take_while(|(x, y)| x == y).count();
    let suffix = a[prefix..]
        .iter()
        .rev()
        .zip(b[prefix..].iter().rev())
        .take_while(|(x, y)| x == y)
        .count();
    let (ma, mb) = (&a[prefix..a.len() - suffix], &b[prefix..b.len() - suffix]);
    let mut script = vec![Edit::Same; prefix];
    if ma.len().saturating_mul(mb.len()) > MAX_CELLS {
        script.extend(std::iter::repeat_n(Edit::Removed, ma.len()));
        script.extend(std::iter::repeat_n(Edit::Added, mb.len()));
    } else {
        // lcs[i][j]: the longest common subsequence of ma[i..] and mb[j..].
        let width = mb.len() + 1;
        let mut lcs = vec![0u32; (ma.len() + 1) * width];
        for i in (0..ma.len()).rev() {
            for j in (0..mb.len()).rev() {
                lcs[i * width + j] = if ma[i] == mb[j] {
                    lcs[(i + 1) * width + j + 1] + 1
                } else {
                    lcs[(i + 1) * width + j].max(lcs[i * width + j + 1])
                };
            }
        }
        let (mut i, mut j) = (0, 0);
        while i < ma.len() || j < mb.len() {
            if i < ma.len() && j < mb.len() && ma[i] == mb[j] {
                script.push(Edit::Same);
                (i, j) = (i + 1, j + 1);
            } else if i < ma.len()
                && (j == mb.len() || lcs[(i + 1) * width + j] >= lcs[i * width + j + 1])
            {
                script.push(Edit::Removed);
                i += 1;
            } else {
                script.push(Edit::Added);
                j += 1;
            }
        }
    }
    script.extend(std::iter::repeat_n(Edit::Same, suffix));
    script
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
