//! Shared helpers for the integration tests (`mod common;`): running the pinned Khronos
//! glTF-Validator (`tests/validator/validate.mjs`), locating the shared corpus and the
//! project's fixtures, the built binary, and comparing validator reports before/after a bake.
//!
//! Skips vs. failures: when the validator or the shared corpus is missing, the helpers print a
//! skip note and report "not available" — except under `CI=true`, where they panic, because CI
//! must actually run these checks.
#![allow(dead_code)] // each test binary uses a different subset of these helpers

pub mod gltf_io;

use std::collections::HashMap;
use std::fmt;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

/// One validator message (error or warning).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Issue {
    /// Validator issue code, e.g. `ACCESSOR_MIN_MISMATCH`.
    pub code: String,
    /// JSON pointer into the document (`/accessors/3/min`), `@N` for a byte offset in a GLB
    /// header, or `None` when the validator gives neither.
    pub pointer: Option<String>,
    pub message: String,
}

impl fmt::Display for Issue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} at {}: {}",
            self.code,
            self.pointer.as_deref().unwrap_or("-"),
            self.message
        )
    }
}

/// The validator's verdict on one file.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Report {
    /// The path as given to [`validate`].
    pub file: PathBuf,
    pub errors: Vec<Issue>,
    pub warnings: Vec<Issue>,
    pub infos: u64,
    pub hints: u64,
}

impl Report {
    /// No errors and no warnings.
    pub fn is_clean(&self) -> bool {
        self.errors.is_empty() && self.warnings.is_empty()
    }

    /// Errors then warnings.
    pub fn issues(&self) -> impl Iterator<Item = &Issue> {
        self.errors.iter().chain(self.warnings.iter())
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{}: {} errors, {} warnings, {} infos, {} hints",
            self.file.display(),
            self.errors.len(),
            self.warnings.len(),
            self.infos,
            self.hints
        )?;
        for (kind, list) in [("error", &self.errors), ("warning", &self.warnings)] {
            for i in list {
                writeln!(f, "  {kind}: {i}")?;
            }
        }
        Ok(())
    }
}

/// Prints a skip note straight to stderr, past the test harness's output capture, so a
/// skipped check is visible in a normal `cargo test` run.
pub fn skip_note(msg: &str) {
    let line = format!("note: skipping: {msg}\n");
    let _ = std::io::stderr().lock().write_all(line.as_bytes());
}

/// True when `CI=true` (or `CI=1`) is set: missing prerequisites are failures there.
pub fn in_ci() -> bool {
    matches!(
        std::env::var("CI")
            .as_deref()
            .map(str::to_ascii_lowercase)
            .as_deref(),
        Ok("true") | Ok("1")
    )
}

fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `tests/validator/validate.mjs`, absolute.
pub fn validator_script() -> PathBuf {
    manifest_dir().join("tests/validator/validate.mjs")
}

/// The `gltf-resample` binary cargo built for these tests.
pub fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_gltf-resample"))
}

/// The checked-in fixtures (`fixtures/`), made by `cargo run --example make_fixtures`.
pub fn fixtures_dir() -> PathBuf {
    manifest_dir().join("fixtures")
}

fn node_works() -> bool {
    Command::new("node")
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// Whether the validator can run: `node` on PATH and `tests/validator/node_modules` installed
/// (`npm ci --prefix tests/validator`, which `scripts/test` does). When it can't: prints a
/// skip note and returns false, or panics under CI.
pub fn validator_available() -> bool {
    let module = manifest_dir().join("tests/validator/node_modules/gltf-validator/package.json");
    let problem = if !module.is_file() {
        Some(format!(
            "{} is missing; run `npm ci --prefix tests/validator` (scripts/test does)",
            module.display()
        ))
    } else if !node_works() {
        Some("`node` is not on PATH".to_string())
    } else {
        None
    };
    match problem {
        None => true,
        Some(why) if in_ci() => panic!("glTF-Validator unavailable under CI=true: {why}"),
        Some(why) => {
            skip_note(&format!("glTF-Validator checks: {why}"));
            false
        }
    }
}

/// `CARGO_MANIFEST_DIR/../shared/corpus` if it exists. Otherwise prints nothing and returns
/// `None` (the caller prints its skip note, e.g. with [`skip_note`]) — but panics under CI, where it must be present.
pub fn corpus_dir() -> Option<PathBuf> {
    let dir = manifest_dir().join("../shared/corpus");
    if dir.is_dir() {
        return Some(dir);
    }
    if in_ci() {
        panic!(
            "shared corpus not found at {} (CI=true: CI must run the corpus tests)",
            dir.display()
        );
    }
    None
}

/// The corpus's `.gltf` files, sorted by name (empty when the corpus is absent outside CI).
pub fn corpus_files() -> Vec<PathBuf> {
    let Some(dir) = corpus_dir() else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "gltf" || x == "glb"))
        .collect();
    files.sort();
    files
}

fn parse_issues(v: &Value, key: &str, line: &str) -> Vec<Issue> {
    let list = v
        .get(key)
        .and_then(Value::as_array)
        .unwrap_or_else(|| panic!("validator line has no `{key}` array: {line}"));
    list.iter()
        .map(|i| Issue {
            code: i
                .get("code")
                .and_then(Value::as_str)
                .unwrap_or_else(|| panic!("issue without code in: {line}"))
                .to_string(),
            pointer: i.get("pointer").and_then(Value::as_str).map(str::to_string),
            message: i
                .get("message")
                .and_then(Value::as_str)
                .unwrap_or_default()
                .to_string(),
        })
        .collect()
}

/// Parses one line of `validate.mjs` output.
pub fn parse_report(line: &str) -> Report {
    let v: Value = serde_json::from_str(line)
        .unwrap_or_else(|e| panic!("validator printed a non-JSON line ({e}): {line}"));
    Report {
        file: PathBuf::from(
            v.get("file")
                .and_then(Value::as_str)
                .unwrap_or_else(|| panic!("validator line has no `file`: {line}")),
        ),
        errors: parse_issues(&v, "errors", line),
        warnings: parse_issues(&v, "warnings", line),
        infos: v.get("infos").and_then(Value::as_u64).unwrap_or(0),
        hints: v.get("hints").and_then(Value::as_u64).unwrap_or(0),
    }
}

/// Validates `paths` in one `node` process; one report per path, in order. Panics if the
/// validator can't run or couldn't validate a file (check [`validator_available`] first).
pub fn validate(paths: &[&Path]) -> Vec<Report> {
    if paths.is_empty() {
        return Vec::new();
    }
    let out = Command::new("node")
        .arg(validator_script())
        .args(paths)
        .output()
        .unwrap_or_else(|e| panic!("running node {}: {e}", validator_script().display()));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "validate.mjs failed ({}) on {paths:?}\nstderr:\n{stderr}\nstdout:\n{stdout}",
        out.status
    );
    let reports: Vec<Report> = stdout
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(parse_report)
        .collect();
    assert_eq!(
        reports.len(),
        paths.len(),
        "validate.mjs printed {} reports for {} files\nstdout:\n{stdout}\nstderr:\n{stderr}",
        reports.len(),
        paths.len()
    );
    reports
        .into_iter()
        .zip(paths)
        .map(|(mut r, p)| {
            r.file = p.to_path_buf();
            r
        })
        .collect()
}

/// Validates one file.
pub fn validate_one(path: &Path) -> Report {
    validate(&[path]).pop().expect("one report")
}

/// Issues (errors or warnings) in `output` that `input` did not have, compared by code and
/// count: for each code that occurs k more times in `output`, k of its output issues —
/// preferring those whose pointer the input did not have for that code, since pointers into
/// renumbered animation accessors legitimately change.
pub fn new_findings(input: &Report, output: &Report) -> Vec<Issue> {
    let mut before: HashMap<&str, Vec<Option<&str>>> = HashMap::new();
    for i in input.issues() {
        before
            .entry(i.code.as_str())
            .or_default()
            .push(i.pointer.as_deref());
    }
    let mut by_code: Vec<(&str, Vec<&Issue>)> = Vec::new();
    for i in output.issues() {
        match by_code.iter_mut().find(|(c, _)| *c == i.code) {
            Some((_, v)) => v.push(i),
            None => by_code.push((i.code.as_str(), vec![i])),
        }
    }
    let mut found = Vec::new();
    for (code, issues) in by_code {
        let old = before.get(code).map(Vec::as_slice).unwrap_or(&[]);
        let excess = issues.len().saturating_sub(old.len());
        if excess == 0 {
            continue;
        }
        let (fresh, seen): (Vec<&Issue>, Vec<&Issue>) = issues
            .into_iter()
            .partition(|i| !old.contains(&i.pointer.as_deref()));
        found.extend(fresh.into_iter().chain(seen).take(excess).cloned());
    }
    found
}

/// Panics listing every issue unless `report` has no errors and no warnings.
pub fn assert_clean(report: &Report) {
    assert!(report.is_clean(), "validator found problems:\n{report}");
}

/// Panics listing the new issues unless `output` has none that `input` lacked.
pub fn assert_no_new_findings(input: &Report, output: &Report) {
    let new = new_findings(input, output);
    if !new.is_empty() {
        let list: Vec<String> = new.iter().map(|i| format!("  {i}")).collect();
        panic!(
            "{} has validator issues that {} did not:\n{}",
            output.file.display(),
            input.file.display(),
            list.join("\n")
        );
    }
}

/// Every asset the bake tests run over: the corpus (when present) and the project's fixtures.
pub fn bake_inputs() -> Vec<PathBuf> {
    let mut v = corpus_files();
    if v.is_empty() {
        skip_note("shared corpus absent: baking only fixtures/");
    }
    for name in [
        "walk.gltf",
        "morph.glb",
        "cubic.gltf",
        "mixed.gltf",
        "pointers.gltf",
    ] {
        v.push(fixtures_dir().join(name));
    }
    v
}

/// Run `gltf-resample bake INPUT -o OUTPUT -q EXTRA...` and require success without a panic.
pub fn bake_ok(input: &Path, output: &Path, extra: &[&str]) {
    let out = Command::new(bin())
        .arg("bake")
        .arg(input)
        .arg("-o")
        .arg(output)
        .arg("-q")
        .args(extra)
        .output()
        .expect("run gltf-resample");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "bake {} -> {} failed:\n{stderr}",
        input.display(),
        output.display()
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}
