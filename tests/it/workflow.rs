//! `.github/workflows/render.yml` run here, as GitHub Actions would run it: each job's
//! shell steps in bash with the runner's variables (`GITHUB_ENV`, `GITHUB_STEP_SUMMARY`),
//! the matrix expanded, and the actions it uses played by the test: checkout copies a
//! project, upload and download move folders through an artifact store, and a stand-in `gh`
//! hands out the main branch's artifacts. The build step is skipped: `target/release/armsim`
//! is the binary under test.
//!
//! A main-branch run makes the baseline; a pull request that changes nothing passes the
//! diff job; one that changes a scenario fails it, with the Markdown saying what changed.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use yaml_rust2::{Yaml, YamlLoader};

fn workflow() -> Yaml {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(".github/workflows/render.yml");
    let text = std::fs::read_to_string(path).unwrap();
    YamlLoader::load_from_str(&text).unwrap().remove(0)
}

fn text(yaml: &Yaml) -> &str {
    yaml.as_str()
        .unwrap_or_else(|| panic!("not a string: {yaml:?}"))
}

const SMALL: &str = "duration = 1\nfps = 10\n[[joints]]\nlength = 1\nmass = 1\ntorque = 3\n[[outputs]]\nkind = \"animation\"\nfile = \"a.gif\"\nsize = [120, 100]\n[[outputs]]\nkind = \"phase\"\nfile = \"plane.png\"\nsize = [160, 120]\n";

/// What a run of the workflow sees: the event, its artifact store, and the project checked
/// out.
struct Run {
    event: &'static str,
    project: PathBuf,
    artifacts: PathBuf,
    /// The main branch's artifact store, for the stand-in `gh`.
    main_artifacts: PathBuf,
    bin: PathBuf,
}

/// How a job went: each step's name and exit code, and the step summary written.
struct JobResult {
    steps: Vec<(String, i32)>,
    summary: String,
}

impl JobResult {
    fn code(&self, step: &str) -> i32 {
        self.steps
            .iter()
            .find(|(name, _)| name == step)
            .unwrap_or_else(|| panic!("no step {step} ran: {:?}", self.steps))
            .1
    }
}

/// `${{ … }}` expressions replaced from what the runner knows; any other one fails the test,
/// so the workflow cannot use what this test does not play.
fn expand(text: &str, context: &BTreeMap<String, String>) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(start) = rest.find("${{") {
        out.push_str(&rest[..start]);
        let end = rest[start..].find("}}").expect("closed expression") + start;
        let expression = rest[start + 3..end].trim();
        let value = context
            .get(expression)
            .unwrap_or_else(|| panic!("the test does not know ${{{{ {expression} }}}}"));
        out.push_str(value);
        rest = &rest[end + 2..];
    }
    out.push_str(rest);
    out
}

/// The conditions the workflow uses: `always()`, and `X == 'v'` / `X != 'v'`.
fn condition(expression: &str, context: &BTreeMap<String, String>, failed: bool) -> bool {
    let expression = expression.trim();
    if expression == "always()" {
        return true;
    }
    for (operator, equal) in [("==", true), ("!=", false)] {
        if let Some((left, right)) = expression.split_once(operator) {
            let left = context.get(left.trim()).cloned().unwrap_or_default();
            let right = right.trim().trim_matches('\'');
            return !failed && ((left == right) == equal);
        }
    }
    panic!("the test cannot evaluate `if: {expression}`");
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let name = entry.file_name();
        // upload-artifact@v4 leaves hidden files out by default.
        if name.to_string_lossy().starts_with('.') {
            continue;
        }
        let target = to.join(&name);
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

impl Run {
    fn job(&self, name: &str, matrix: &[(&str, &str)]) -> Option<JobResult> {
        let workflow = workflow();
        let job = &workflow["jobs"][name];
        let work = self.artifacts.with_extension(format!(
            "job-{name}-{}",
            matrix
                .iter()
                .map(|(_, v)| v.replace('/', "-"))
                .collect::<String>()
        ));
        std::fs::create_dir_all(&work).unwrap();
        let env_file = work.join("github-env");
        let summary = work.join("step-summary.md");
        std::fs::write(&env_file, "").unwrap();
        std::fs::write(&summary, "").unwrap();
        let checkout = work.join("checkout");
        let mut context: BTreeMap<String, String> = BTreeMap::new();
        context.insert("github.event_name".into(), self.event.into());
        context.insert("github.token".into(), "token".into());
        context.insert("runner.os".into(), "Linux".into());
        context.insert("hashFiles('Cargo.lock')".into(), "hash".into());
        for (key, value) in matrix {
            context.insert(format!("matrix.{key}"), value.to_string());
        }
        if let Some(condition_text) = job["if"].as_str()
            && !condition(condition_text, &context, false)
        {
            return None;
        }
        let mut steps = Vec::new();
        let mut failed = false;
        for step in job["steps"].as_vec().unwrap() {
            // The job's variables: GITHUB_ENV's lines so far.
            for line in std::fs::read_to_string(&env_file).unwrap().lines() {
                if let Some((key, value)) = line.split_once('=') {
                    context.insert(format!("env.{key}"), value.to_string());
                }
            }
            let run_it = match step["if"].as_str() {
                Some(text) => condition(text, &context, failed),
                None => !failed,
            };
            let name = step["name"]
                .as_str()
                .or(step["uses"].as_str())
                .unwrap()
                .to_string();
            if !run_it {
                continue;
            }
            let code = if let Some(action) = step["uses"].as_str() {
                self.action(action, &step["with"], &checkout, &context)
            } else {
                let script = text(&step["run"]);
                if name == "Build" {
                    assert_eq!(script, "cargo build --release --locked");
                    0
                } else {
                    self.shell(
                        &expand(script, &context),
                        step,
                        &checkout,
                        &context,
                        &env_file,
                        &summary,
                    )
                }
            };
            failed |= code != 0;
            steps.push((name, code));
        }
        Some(JobResult {
            steps,
            summary: std::fs::read_to_string(&summary).unwrap(),
        })
    }

    fn shell(
        &self,
        script: &str,
        step: &Yaml,
        checkout: &Path,
        context: &BTreeMap<String, String>,
        env_file: &Path,
        summary: &Path,
    ) -> i32 {
        let mut command = Command::new("bash");
        // GitHub runs `run:` with `bash -e {0}`.
        command
            .args(["-e", "-c", script])
            .current_dir(checkout)
            .env("GITHUB_ENV", env_file)
            .env("GITHUB_STEP_SUMMARY", summary)
            .env("GITHUB_REPOSITORY", "someone/arms")
            .env("MAIN_ARTIFACTS", &self.main_artifacts)
            .env(
                "PATH",
                format!("{}:{}", self.bin.display(), std::env::var("PATH").unwrap()),
            );
        for (key, value) in context {
            if let Some(name) = key.strip_prefix("env.") {
                command.env(name, value);
            }
        }
        if let Some(env) = step["env"].as_hash() {
            for (key, value) in env {
                command.env(text(key), expand(text(value), context));
            }
        }
        let output = command.output().unwrap();
        eprintln!(
            "step {script:?}: {}\n{}{}",
            output.status,
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        );
        output.status.code().unwrap_or(-1)
    }

    fn action(
        &self,
        action: &str,
        with: &Yaml,
        checkout: &Path,
        context: &BTreeMap<String, String>,
    ) -> i32 {
        let input = |key: &str| match &with[key] {
            Yaml::Boolean(b) => Some(b.to_string()),
            value => value.as_str().map(|v| expand(v, context)),
        };
        match action {
            "actions/checkout@v4" => {
                copy_tree(&self.project, checkout);
                // What the skipped build step would have left.
                let release = checkout.join("target/release");
                std::fs::create_dir_all(&release).unwrap();
                std::os::unix::fs::symlink(
                    assert_cmd::cargo::cargo_bin("armsim"),
                    release.join("armsim"),
                )
                .unwrap();
            }
            "actions/cache@v4" => {
                let key = input("key").unwrap();
                assert!(key.starts_with("cargo-Linux-"), "{key}");
                let paths = input("path").unwrap();
                assert!(paths.lines().any(|l| l.trim() == "target"), "{paths}");
            }
            "actions/upload-artifact@v4" => {
                let name = input("name").unwrap();
                assert!(!name.is_empty());
                let target = self.artifacts.join(&name);
                assert!(!target.exists(), "two artifacts named {name}");
                for path in input("path")
                    .unwrap()
                    .lines()
                    .filter(|l| !l.trim().is_empty())
                {
                    let from = checkout.join(path.trim().trim_end_matches('/'));
                    if from.exists() {
                        copy_tree(&from, &target.join(path.trim().trim_end_matches('/')));
                    }
                }
                // A single path is uploaded as its contents, as upload-artifact does.
                let single: Vec<&str> = with["path"].as_str().unwrap().lines().collect();
                if single.len() == 1 {
                    let inner = target.join(single[0].trim().trim_end_matches('/'));
                    let flat = self.artifacts.join(format!("{name}.flat"));
                    std::fs::rename(&inner, &flat).unwrap();
                    std::fs::remove_dir_all(&target).unwrap();
                    std::fs::rename(&flat, &target).unwrap();
                }
            }
            "actions/download-artifact@v4" => {
                let pattern = input("pattern").unwrap();
                let prefix = pattern.strip_suffix('*').unwrap();
                assert_eq!(input("merge-multiple").as_deref(), Some("true"));
                let path = checkout.join(input("path").unwrap());
                let mut found = 0;
                for entry in std::fs::read_dir(&self.artifacts).unwrap() {
                    let entry = entry.unwrap();
                    if entry.file_name().to_string_lossy().starts_with(prefix) {
                        copy_tree(&entry.path(), &path);
                        found += 1;
                    }
                }
                assert!(found > 0, "no artifact matches {pattern}");
            }
            other => panic!("the test does not play {other}"),
        }
        0
    }

    /// Both shards of the render job, then the diff job.
    fn all(&self) -> (Vec<JobResult>, Option<JobResult>) {
        let workflow = workflow();
        let shards: Vec<String> = workflow["jobs"]["render"]["strategy"]["matrix"]["shard"]
            .as_vec()
            .unwrap()
            .iter()
            .map(|s| text(s).to_string())
            .collect();
        assert_eq!(shards, ["1/2", "2/2"]);
        let renders = shards
            .iter()
            .map(|shard| self.job("render", &[("shard", shard)]).unwrap())
            .collect();
        assert_eq!(
            text(&workflow["jobs"]["diff"]["needs"]),
            "render",
            "the diff waits for every shard"
        );
        (renders, self.job("diff", &[]))
    }
}

/// A stand-in for the GitHub CLI: `gh run list` names the main branch's run, and `gh run
/// download` copies its artifacts (from $MAIN_ARTIFACTS), one folder per artifact.
const GH: &str = r#"#!/usr/bin/env bash
set -e
[ "$GH_TOKEN" = token ] || { echo "gh: no GH_TOKEN" >&2; exit 4; }
case "$1 $2" in
  "run list") [ -d "$MAIN_ARTIFACTS" ] && ls "$MAIN_ARTIFACTS" | grep -q . && echo 1001; exit 0 ;;
  "run download")
    [ "$3" = 1001 ] || { echo "gh: no run $3" >&2; exit 1; }
    while [ $# -gt 0 ]; do [ "$1" = --dir ] && dir=$2; shift; done
    mkdir -p "$dir"; cp -R "$MAIN_ARTIFACTS"/. "$dir"/ ;;
  *) echo "gh: unexpected $*" >&2; exit 2 ;;
esac
"#;

fn project(root: &Path, name: &str, scenarios: &[(&str, String)]) -> PathBuf {
    let project = root.join(format!("project-{name}"));
    std::fs::create_dir_all(project.join("scenarios")).unwrap();
    for (name, text) in scenarios {
        std::fs::write(project.join("scenarios").join(name), text).unwrap();
    }
    project
}

#[test]
fn the_workflow_renders_shards_keeps_them_and_diffs_pull_requests_against_main() {
    let root = tempfile::tempdir().unwrap();
    let bin = root.path().join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    std::fs::write(bin.join("gh"), GH).unwrap();
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(bin.join("gh"), std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    let scenarios: Vec<(&str, String)> = ["a.toml", "b.toml", "c.toml"]
        .iter()
        .map(|n| (*n, SMALL.to_string()))
        .collect();
    let main_artifacts = root.path().join("artifacts-main");

    // A pull request before main ever rendered: nothing to compare with, and that is said.
    let first = Run {
        event: "pull_request",
        project: project(root.path(), "first-pr", &scenarios),
        artifacts: root.path().join("artifacts-first-pr"),
        main_artifacts: main_artifacts.clone(),
        bin: bin.clone(),
    };
    let (_, diff) = first.all();
    let diff = diff.unwrap();
    assert!(
        diff.steps.iter().all(|(_, code)| *code == 0),
        "{:?}",
        diff.steps
    );
    assert!(
        diff.summary.contains("No successful render on main yet"),
        "{}",
        diff.summary
    );
    assert!(!diff.steps.iter().any(|(n, _)| n == "Compare"));

    // Main: both shards render and upload; there is no diff job on a push.
    let main = Run {
        event: "push",
        project: project(root.path(), "main", &scenarios),
        artifacts: main_artifacts.clone(),
        main_artifacts: main_artifacts.clone(),
        bin: bin.clone(),
    };
    let (renders, diff) = main.all();
    assert!(diff.is_none());
    for render in &renders {
        assert!(
            render.steps.iter().all(|(_, code)| *code == 0),
            "{:?}",
            render.steps
        );
        assert!(
            render.summary.starts_with("### armsim render: "),
            "{}",
            render.summary
        );
    }
    for (artifact, manifest) in [
        ("images-1-of-2", "manifest-1-of-2.json"),
        ("images-2-of-2", "manifest-2-of-2.json"),
    ] {
        assert!(
            main_artifacts.join(artifact).join(manifest).is_file(),
            "{artifact}"
        );
    }

    // A pull request that changes nothing: the diff passes, every file identical.
    let same = Run {
        event: "pull_request",
        project: project(root.path(), "pr-same", &scenarios),
        artifacts: root.path().join("artifacts-pr-same"),
        main_artifacts: main_artifacts.clone(),
        bin: bin.clone(),
    };
    let (_, diff) = same.all();
    let diff = diff.unwrap();
    assert_eq!(diff.code("Compare"), 0, "{}", diff.summary);
    assert!(
        diff.summary.contains("no image changed"),
        "{}",
        diff.summary
    );
    assert!(diff.summary.contains("identical 12"), "{}", diff.summary);

    // A pull request that changes b: the diff fails, saying what changed, and the report
    // and the whole gallery are kept.
    let mut changed = scenarios.clone();
    changed[1].1 = SMALL.replace("torque = 3", "torque = 4");
    let pr = Run {
        event: "pull_request",
        project: project(root.path(), "pr-changed", &changed),
        artifacts: root.path().join("artifacts-pr-changed"),
        main_artifacts,
        bin,
    };
    let (_, diff) = pr.all();
    let diff = diff.unwrap();
    assert_eq!(diff.code("Compare"), 1, "{}", diff.summary);
    assert!(
        diff.summary.contains("### armsim diff: images changed"),
        "{}",
        diff.summary
    );
    assert!(
        diff.summary.contains("| **changed** | `b/a.gif` |"),
        "{}",
        diff.summary
    );
    assert!(!diff.summary.contains("`a/a.gif`"), "{}", diff.summary);
    let kept = pr.artifacts.join("diff-report");
    assert!(kept.join("report/report.json").is_file());
    assert!(kept.join("report/images/b/a.gif.diff.png").is_file());
    let gallery = std::fs::read_to_string(kept.join("new/index.html")).unwrap();
    assert_eq!(
        gallery.matches("<section").count(),
        3,
        "one gallery of both shards"
    );
}
