//! The diagnostic codes cannot drift: docs/diagnostics.md lists the code table of
//! `src/error/code.rs` (every code, its severity and meaning, in table order), every code in
//! the table is raised somewhere in `src/`, and no error in `src/` falls back to the generic
//! `INVALID_INPUT` (`Error::input`, kept for code that has not chosen its code yet).

use std::path::{Path, PathBuf};

use gltf_resample::error::{Code, Severity};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The table of docs/diagnostics.md as the code table renders it.
fn expected_table() -> String {
    let mut s = String::from("| code | severity | meaning |\n|---|---|---|\n");
    for &c in Code::ALL {
        let severity = match c.class().severity() {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        s.push_str(&format!(
            "| `{}` | {severity} | {} |\n",
            c.name(),
            c.meaning()
        ));
    }
    s
}

#[test]
fn the_code_list_gives_every_code_with_its_severity_and_meaning() {
    let doc = std::fs::read_to_string(root().join("docs/diagnostics.md"))
        .expect("read docs/diagnostics.md");
    let start = doc
        .find("| code | severity | meaning |\n")
        .expect("docs/diagnostics.md has the table of codes");
    let end = doc[start..]
        .find("\n\n")
        .map_or(doc.len(), |e| start + e + 1);
    let got = &doc[start..end];
    let want = expected_table();
    assert!(
        got == want,
        "docs/diagnostics.md's table of codes differs from src/error/code.rs; replace it with:\n\n{want}"
    );
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("read src").flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

fn sources() -> Vec<(String, String)> {
    let mut files = Vec::new();
    rust_files(&root().join("src"), &mut files);
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let rel = p
                .strip_prefix(root())
                .expect("under the root")
                .to_string_lossy()
                .replace('\\', "/");
            (rel, std::fs::read_to_string(&p).expect("read source"))
        })
        .collect()
}

#[test]
fn every_code_is_raised_somewhere() {
    let all: String = sources()
        .into_iter()
        .filter(|(rel, _)| rel != "src/error/code.rs")
        .map(|(_, text)| text)
        .collect();
    for &c in Code::ALL {
        let variant = format!("Code::{c:?}");
        // The generic code is what `Error::input` gives, `IoError` what `Error::io` gives.
        let used = all.contains(&format!("{variant},"))
            || all.contains(&format!("{variant})"))
            || all.contains(&format!("{variant} "));
        assert!(
            used,
            "{} ({variant}) is in the table but never raised",
            c.name()
        );
    }
}

/// Where `Error::input` (code `INVALID_INPUT`) may appear: its definition and tests.
const GENERIC_ALLOWED: &[&str] = &["src/error.rs"];

#[test]
fn no_error_falls_back_to_the_generic_code() {
    for (rel, text) in sources() {
        if GENERIC_ALLOWED.contains(&rel.as_str()) {
            continue;
        }
        for (n, line) in text.lines().enumerate() {
            assert!(
                !line.contains("Error::input("),
                "{rel}:{}: give this error its code (Error::new(Code::..., place, message)): {line}",
                n + 1
            );
        }
    }
}
