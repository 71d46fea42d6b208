//! Pipeline use (issue 4), end to end through the real binary: a temporary tree of fixtures
//! (nested folders, a `.gltf` with its `.bin`, a `.glb`, an embedded `.gltf`, a hidden folder,
//! one broken file) baked with `--out-dir`, `--in-place`, `--format`, `--check`, `--dry-run`,
//! `--json`, `--fail-fast` and `-j`; exit codes, determinism, refusals, the symlink walk and
//! the kill-during-in-place guarantee (via the `GLTF_RESAMPLE_FAULT` hook in `write_atomic`).

use std::collections::BTreeMap;
use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

/// Longest any run may take; a hang (a symlink loop walked forever) fails instead.
const TIMEOUT: Duration = Duration::from_secs(20);

fn fixture(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(rel)
}

/// The outcome of one run of the binary.
struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

impl Run {
    fn describe(&self) -> String {
        format!(
            "exit {:?}\nstdout:\n{}\nstderr:\n{}",
            self.code, self.stdout, self.stderr
        )
    }
}

/// Run the binary in `cwd` with `args` (and extra environment), killed after [`TIMEOUT`].
fn run_env(cwd: &Path, args: &[&str], env: &[(&str, &str)]) -> Run {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_gltf-resample"));
    cmd.current_dir(cwd)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    for (k, v) in env {
        cmd.env(k, v);
    }
    let mut child = cmd.spawn().expect("spawn the binary");
    let mut out = child.stdout.take().expect("stdout");
    let mut err = child.stderr.take().expect("stderr");
    let out_t = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = out.read_to_string(&mut s);
        s
    });
    let err_t = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err.read_to_string(&mut s);
        s
    });
    let started = Instant::now();
    let status = loop {
        if let Some(st) = child.try_wait().expect("wait") {
            break st;
        }
        if started.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("gltf-resample {args:?} did not finish within {TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    Run {
        code: status.code(),
        stdout: out_t.join().unwrap_or_default(),
        stderr: err_t.join().unwrap_or_default(),
    }
}

fn run(cwd: &Path, args: &[&str]) -> Run {
    run_env(cwd, args, &[])
}

fn copy(from: &Path, to: &Path) {
    if let Some(d) = to.parent() {
        std::fs::create_dir_all(d).expect("mkdir");
    }
    std::fs::copy(from, to).unwrap_or_else(|e| panic!("copy {}: {e}", from.display()));
}

/// A temporary folder holding `assets/`:
///
/// ```text
/// assets/chars/walk.gltf + walk.bin     external buffer
/// assets/chars/deep/nested/morph.glb    GLB, two levels down
/// assets/props/cubic.gltf               embedded buffer
/// assets/.hidden/walk.gltf + walk.bin   hidden folder: never walked
/// ```
///
/// plus, with `broken`, `assets/broken/times_decreasing.gltf`.
fn tree(broken: bool) -> tempfile::TempDir {
    let t = tempfile::tempdir().expect("tempdir");
    let a = t.path().join("assets");
    copy(&fixture("walk.gltf"), &a.join("chars/walk.gltf"));
    copy(&fixture("walk.bin"), &a.join("chars/walk.bin"));
    copy(
        &fixture("morph.glb"),
        &a.join("chars/deep/nested/morph.glb"),
    );
    copy(&fixture("cubic.gltf"), &a.join("props/cubic.gltf"));
    copy(&fixture("walk.gltf"), &a.join(".hidden/walk.gltf"));
    copy(&fixture("walk.bin"), &a.join(".hidden/walk.bin"));
    if broken {
        copy(
            &fixture("bad/times_decreasing.gltf"),
            &a.join("broken/times_decreasing.gltf"),
        );
    }
    t
}

/// Every file below `dir` with its bytes, by relative path.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        let Ok(rd) = std::fs::read_dir(dir) else {
            return;
        };
        for e in rd.flatten() {
            let p = e.path();
            let ft = e.file_type().expect("file type");
            if ft.is_dir() {
                walk(root, &p, out);
            } else if ft.is_file() {
                let rel = p.strip_prefix(root).expect("below root").to_path_buf();
                out.insert(rel, std::fs::read(&p).expect("read"));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

fn names(snap: &BTreeMap<PathBuf, Vec<u8>>) -> Vec<String> {
    snap.keys()
        .map(|p| p.to_string_lossy().replace('\\', "/"))
        .collect()
}

fn json_lines(stdout: &str) -> Vec<Value> {
    stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON ({e}): {l}")))
        .collect()
}

#[test]
fn out_dir_mirrors_the_tree_keeping_formats() {
    let t = tree(false);
    let r = run(t.path(), &["bake", "assets", "--out-dir", "out", "-q"]);
    assert_eq!(r.code, Some(0), "{}", r.describe());
    assert_eq!(
        names(&snapshot(&t.path().join("out"))),
        [
            "chars/deep/nested/morph.glb",
            "chars/walk.bin",
            "chars/walk.gltf",
            "props/cubic.gltf"
        ],
        "hidden folder skipped, .bin beside its .gltf, formats kept"
    );
    let out = t.path().join("out");
    let glb = std::fs::read(out.join("chars/deep/nested/morph.glb")).expect("glb");
    assert_eq!(&glb[..4], b"glTF");
    let walk = std::fs::read_to_string(out.join("chars/walk.gltf")).expect("walk");
    assert!(walk.contains("\"walk.bin\""), "the .gltf names its .bin");
    let cubic = std::fs::read_to_string(out.join("props/cubic.gltf")).expect("cubic");
    assert!(cubic.contains("data:application/octet-stream;base64,"));
    // Every output parses with an independent loader.
    for f in [
        "chars/walk.gltf",
        "chars/deep/nested/morph.glb",
        "props/cubic.gltf",
    ] {
        let bytes = std::fs::read(out.join(f)).expect("read");
        let doc = gltf::Gltf::from_slice(&bytes).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(doc.animations().count() > 0, "{f}");
    }
    // Inputs untouched.
    assert_eq!(
        std::fs::read(t.path().join("assets/chars/walk.gltf")).expect("input"),
        std::fs::read(fixture("walk.gltf")).expect("fixture")
    );
}

#[test]
fn format_glb_changes_extensions() {
    let t = tree(false);
    let r = run(
        t.path(),
        &[
            "bake",
            "assets",
            "--out-dir",
            "out",
            "--format",
            "glb",
            "-q",
        ],
    );
    assert_eq!(r.code, Some(0), "{}", r.describe());
    assert_eq!(
        names(&snapshot(&t.path().join("out"))),
        [
            "chars/deep/nested/morph.glb",
            "chars/walk.glb",
            "props/cubic.glb"
        ]
    );
    let r = run(
        t.path(),
        &[
            "bake",
            "assets",
            "--out-dir",
            "out2",
            "--format",
            "gltf",
            "-q",
        ],
    );
    assert_eq!(r.code, Some(0), "{}", r.describe());
    assert_eq!(
        names(&snapshot(&t.path().join("out2"))),
        [
            "chars/deep/nested/morph.bin",
            "chars/deep/nested/morph.gltf",
            "chars/walk.bin",
            "chars/walk.gltf",
            "props/cubic.bin",
            "props/cubic.gltf"
        ]
    );
}

#[test]
fn in_place_replaces_each_input() {
    let t = tree(false);
    let before = snapshot(&t.path().join("assets"));
    let r = run(t.path(), &["bake", "assets", "--in-place", "-q"]);
    assert_eq!(r.code, Some(0), "{}", r.describe());
    let after = snapshot(&t.path().join("assets"));
    assert_eq!(names(&before), names(&after), "no new or leftover files");
    for f in [
        "chars/walk.gltf",
        "chars/walk.bin",
        "chars/deep/nested/morph.glb",
        "props/cubic.gltf",
    ] {
        assert_ne!(before[Path::new(f)], after[Path::new(f)], "{f} replaced");
    }
    for f in [".hidden/walk.gltf", ".hidden/walk.bin"] {
        assert_eq!(before[Path::new(f)], after[Path::new(f)], "{f} untouched");
    }
    // The replaced assets are the same bake an --out-dir gives.
    let t2 = tree(false);
    let r = run(t2.path(), &["bake", "assets", "--out-dir", "out", "-q"]);
    assert_eq!(r.code, Some(0), "{}", r.describe());
    let out = snapshot(&t2.path().join("out"));
    for (k, v) in &out {
        assert_eq!(&after[k], v, "{}", k.display());
    }
}

#[test]
fn no_destination_is_refused_and_nothing_written() {
    let t = tree(false);
    let before = snapshot(t.path());
    for args in [
        &["bake", "assets"][..],
        &["bake", "assets/chars/walk.gltf", "assets/props/cubic.gltf"],
        &["bake", "assets/chars/walk.gltf"],
        &["bake", "assets", "--check"],
        &["bake", "assets", "--dry-run"],
    ] {
        let r = run(t.path(), args);
        assert_eq!(r.code, Some(2), "{args:?}: {}", r.describe());
        assert!(r.stdout.is_empty(), "{args:?}: {}", r.describe());
        let lines: Vec<_> = r.stderr.lines().collect();
        assert_eq!(lines.len(), 1, "{args:?}: one error line: {}", r.describe());
        assert!(lines[0].starts_with("error: "), "{}", r.describe());
    }
    let r = run(t.path(), &["bake", "assets", "-o", "one.glb"]);
    assert_eq!(
        r.code,
        Some(2),
        "-o with a folder of several: {}",
        r.describe()
    );
    assert_eq!(before, snapshot(t.path()), "nothing written");
}

#[test]
fn broken_file_is_reported_and_the_rest_written() {
    let t = tree(true);
    let r = run(t.path(), &["bake", "assets", "--out-dir", "out", "-j", "2"]);
    assert_eq!(r.code, Some(2), "{}", r.describe());
    let errors: Vec<_> = r
        .stderr
        .lines()
        .filter(|l| l.starts_with("error: "))
        .collect();
    assert_eq!(errors.len(), 1, "{}", r.describe());
    // error: FILE: where: what [CODE]
    let rest = errors[0]
        .strip_prefix("error: assets/broken/times_decreasing.gltf: ")
        .unwrap_or_else(|| panic!("names the file: {}", errors[0]));
    let (place, what) = rest.split_once(": ").expect("where: what");
    assert_eq!(place, "/animations/0/samplers/1/input");
    assert!(what.ends_with(" [TIMES_NOT_INCREASING]"), "{what}");
    assert!(what.contains("not strictly increasing"), "{what}");
    assert_eq!(
        names(&snapshot(&t.path().join("out"))),
        [
            "chars/deep/nested/morph.glb",
            "chars/walk.bin",
            "chars/walk.gltf",
            "props/cubic.gltf"
        ]
    );
    // The summary line: files, channels, keys -> samples, bytes in -> out, time.
    let last = r.stderr.lines().last().expect("summary");
    assert!(
        last.starts_with("4 files (1 failed), ")
            && last.contains(" channels, ")
            && last.contains(" keys -> ")
            && last.contains(" samples, ")
            && last.ends_with(" s"),
        "summary: {last}"
    );
}

#[test]
fn fail_fast_stops_at_the_first_error() {
    let t = tree(true);
    // One worker: the plan order is the processing order, and assets/broken/ sorts first.
    let r = run(
        t.path(),
        &[
            "bake",
            "assets",
            "--out-dir",
            "out",
            "--fail-fast",
            "-j",
            "1",
        ],
    );
    assert_eq!(r.code, Some(2), "{}", r.describe());
    assert_eq!(
        r.stderr
            .lines()
            .filter(|l| l.starts_with("error: "))
            .count(),
        1,
        "{}",
        r.describe()
    );
    assert!(
        snapshot(&t.path().join("out")).is_empty(),
        "nothing after the error: {}",
        r.describe()
    );
    assert!(r.stderr.contains("not started"), "{}", r.describe());
}

#[test]
fn json_lines_parse_and_carry_the_fields() {
    let t = tree(true);
    let r = run(t.path(), &["bake", "assets", "--out-dir", "out", "--json"]);
    assert_eq!(r.code, Some(2), "{}", r.describe());
    let lines = json_lines(&r.stdout);
    assert_eq!(lines.len(), 5, "4 files + summary:\n{}", r.stdout);
    let (files, summary) = lines.split_at(4);
    let inputs: Vec<_> = files
        .iter()
        .map(|v| v["input"].as_str().unwrap_or(""))
        .collect();
    assert_eq!(
        inputs,
        [
            "assets/broken/times_decreasing.gltf",
            "assets/chars/deep/nested/morph.glb",
            "assets/chars/walk.gltf",
            "assets/props/cubic.gltf"
        ],
        "plan order"
    );
    let broken = &files[0];
    assert_eq!(broken["status"], "error");
    let errors = broken["errors"].as_array().expect("errors");
    assert_eq!(errors.len(), 1, "{broken}");
    assert_eq!(errors[0]["code"], "TIMES_NOT_INCREASING");
    assert_eq!(errors[0]["severity"], "error");
    assert_eq!(errors[0]["pointer"], "/animations/0/samplers/1/input");
    assert!(errors[0]["message"]
        .as_str()
        .is_some_and(|e| e.contains("strictly increasing") && !e.contains('[')));
    assert_eq!(broken["warnings"], serde_json::json!([]));
    assert_eq!(broken["output"], "out/broken/times_decreasing.gltf");
    for f in &files[1..] {
        assert_eq!(f["status"], "ok", "{f}");
        assert!(f["output"].as_str().is_some_and(|o| o.starts_with("out/")));
        let anims = f["animations"].as_array().expect("animations");
        assert!(!anims.is_empty());
        for a in anims {
            for k in ["index", "name", "channels", "keys", "samples"] {
                assert!(a.get(k).is_some(), "animation field {k}: {a}");
            }
        }
        for k in ["channels", "keys", "samples", "bytes_in", "bytes_out"] {
            assert!(f[k].as_u64().is_some_and(|n| n > 0), "{k}: {f}");
        }
        for k in ["read", "decode", "bake", "encode", "write"] {
            assert!(f["timings_ms"][k].as_f64().is_some(), "timings {k}: {f}");
        }
    }
    let s = &summary[0];
    assert_eq!(s["schema_version"], 2);
    assert_eq!(s["summary"], true);
    assert_eq!(s["files"], 4);
    assert_eq!(s["failed"], 1);
    let sum = |k: &str| files.iter().filter_map(|f| f[k].as_u64()).sum::<u64>();
    for k in ["channels", "keys", "samples", "bytes_in", "bytes_out"] {
        assert_eq!(s[k].as_u64(), Some(sum(k)), "summary {k}");
    }
    assert!(s["seconds"].as_f64().is_some());
    // Errors still go to stderr, but no progress or summary text.
    assert!(
        r.stderr.lines().all(|l| l.starts_with("error: ")),
        "{}",
        r.stderr
    );
}

#[test]
fn check_is_0_after_a_bake_and_1_after_a_change_writing_nothing() {
    let t = tree(false);
    let out = t.path().join("out");
    let r = run(t.path(), &["bake", "assets", "--out-dir", "out", "-q"]);
    assert_eq!(r.code, Some(0), "{}", r.describe());
    let baked = snapshot(t.path());

    let check = &["bake", "assets", "--out-dir", "out", "--check"][..];
    let r = run(t.path(), check);
    assert_eq!(r.code, Some(0), "{}", r.describe());
    assert_eq!(baked, snapshot(t.path()), "--check writes nothing");

    // A source changes (other fps in the same file would do; here a different asset).
    copy(
        &fixture("mixed.gltf"),
        &t.path().join("assets/props/cubic.gltf"),
    );
    let changed = snapshot(t.path());
    let r = run(t.path(), check);
    assert_eq!(r.code, Some(1), "{}", r.describe());
    assert!(
        r.stderr.contains("stale: out/props/cubic.gltf"),
        "{}",
        r.describe()
    );
    assert_eq!(changed, snapshot(t.path()), "--check writes nothing");
    let r = run(
        t.path(),
        &["bake", "assets", "--out-dir", "out", "--check", "--json"],
    );
    assert_eq!(r.code, Some(1), "{}", r.describe());
    let lines = json_lines(&r.stdout);
    let stale: Vec<_> = lines.iter().filter(|v| v["status"] == "stale").collect();
    assert_eq!(stale.len(), 1, "{}", r.stdout);
    assert_eq!(
        stale[0]["differs"],
        serde_json::json!(["out/props/cubic.gltf"])
    );

    // Rebake: fresh again. Then the .bin of a .gltf output goes missing.
    let r = run(t.path(), &["bake", "assets", "--out-dir", "out", "-q"]);
    assert_eq!(r.code, Some(0), "{}", r.describe());
    assert_eq!(run(t.path(), check).code, Some(0));
    std::fs::remove_file(out.join("chars/walk.bin")).expect("rm");
    let r = run(t.path(), check);
    assert_eq!(r.code, Some(1), "{}", r.describe());
    assert!(
        r.stderr.contains("missing: out/chars/walk.bin"),
        "{}",
        r.describe()
    );
    assert!(
        !out.join("chars/walk.bin").exists(),
        "--check writes nothing"
    );

    // A .bin that differs is stale too.
    let r = run(t.path(), &["bake", "assets", "--out-dir", "out", "-q"]);
    assert_eq!(r.code, Some(0), "{}", r.describe());
    let mut bin = std::fs::read(out.join("chars/walk.bin")).expect("bin");
    bin[0] ^= 1;
    std::fs::write(out.join("chars/walk.bin"), &bin).expect("write");
    let r = run(t.path(), check);
    assert_eq!(r.code, Some(1), "{}", r.describe());
    assert!(
        r.stderr.contains("stale: out/chars/walk.bin"),
        "{}",
        r.describe()
    );

    // A missing main output.
    std::fs::remove_file(out.join("chars/deep/nested/morph.glb")).expect("rm");
    let r = run(t.path(), check);
    assert_eq!(r.code, Some(1), "{}", r.describe());
    assert!(r
        .stderr
        .contains("missing: out/chars/deep/nested/morph.glb"));
    assert!(!out.join("chars/deep/nested/morph.glb").exists());
    // Different options make every output stale.
    let r = run(
        t.path(),
        &[
            "bake",
            "assets",
            "--out-dir",
            "out",
            "--check",
            "--fps",
            "24",
            "-q",
        ],
    );
    assert_eq!(r.code, Some(1), "{}", r.describe());
}

#[test]
fn check_with_a_broken_input_is_2() {
    let t = tree(true);
    let r = run(
        t.path(),
        &["bake", "assets", "--out-dir", "out", "--check", "-q"],
    );
    assert_eq!(r.code, Some(2), "{}", r.describe());
    assert!(!t.path().join("out").exists(), "--check writes nothing");
}

#[test]
fn dry_run_lists_and_writes_nothing() {
    let t = tree(false);
    let before = snapshot(t.path());
    let r = run(
        t.path(),
        &["bake", "assets", "--out-dir", "out", "--dry-run"],
    );
    assert_eq!(r.code, Some(0), "{}", r.describe());
    assert_eq!(
        r.stdout.lines().collect::<Vec<_>>(),
        [
            "assets/chars/deep/nested/morph.glb -> out/chars/deep/nested/morph.glb",
            "assets/chars/walk.gltf -> out/chars/walk.gltf (+ out/chars/walk.bin if its buffers are external)",
            "assets/props/cubic.gltf -> out/props/cubic.gltf (+ out/props/cubic.bin if its buffers are external)",
        ]
    );
    let r = run(
        t.path(),
        &[
            "bake",
            "assets",
            "--out-dir",
            "out",
            "--dry-run",
            "--json",
            "--format",
            "gltf",
        ],
    );
    assert_eq!(r.code, Some(0), "{}", r.describe());
    let lines = json_lines(&r.stdout);
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[1]["status"], "would-write");
    assert_eq!(lines[1]["output"], "out/chars/walk.gltf");
    assert_eq!(lines[1]["bin"], "out/chars/walk.bin");
    assert_eq!(before, snapshot(t.path()), "nothing written");
}

#[test]
fn outputs_are_identical_for_any_jobs_and_argument_order() {
    let t = tree(false);
    let base = ["bake", "assets/props", "assets/chars", "--out-dir"];
    let r = run(t.path(), &[&base[..], &["o1", "-j", "1", "-q"]].concat());
    assert_eq!(r.code, Some(0), "{}", r.describe());
    let r = run(t.path(), &[&base[..], &["o2", "-j", "2", "-q"]].concat());
    assert_eq!(r.code, Some(0), "{}", r.describe());
    let r = run(
        t.path(),
        &[
            "bake",
            "assets/chars",
            "assets/props",
            "--out-dir",
            "o3",
            "-j",
            "2",
            "-q",
        ],
    );
    assert_eq!(r.code, Some(0), "{}", r.describe());
    let o1 = snapshot(&t.path().join("o1"));
    assert_eq!(o1.len(), 4, "{:?}", names(&o1));
    assert_eq!(o1, snapshot(&t.path().join("o2")), "-j 1 vs -j 2");
    assert_eq!(o1, snapshot(&t.path().join("o3")), "reversed PATHs");
    // And the JSON per-file lines come in the same (sorted) order either way.
    let a = run(
        t.path(),
        &[
            "bake",
            "assets/props",
            "assets/chars",
            "--out-dir",
            "o4",
            "--json",
        ],
    );
    let b = run(
        t.path(),
        &[
            "bake",
            "assets/chars",
            "assets/props",
            "--out-dir",
            "o5",
            "--json",
        ],
    );
    let order = |r: &Run| -> Vec<String> {
        json_lines(&r.stdout)
            .iter()
            .filter_map(|v| v["input"].as_str().map(String::from))
            .collect()
    };
    assert_eq!(order(&a), order(&b));
}

#[test]
fn two_inputs_mapping_to_one_output_are_refused() {
    let t = tree(false);
    copy(
        &fixture("morph.glb"),
        &t.path().join("assets/chars/walk.glb"),
    );
    let r = run(
        t.path(),
        &["bake", "assets", "--out-dir", "out", "--format", "glb"],
    );
    assert_eq!(r.code, Some(2), "{}", r.describe());
    assert!(
        r.stderr
            .contains("would both be written to out/chars/walk.glb"),
        "{}",
        r.describe()
    );
    assert!(!t.path().join("out").exists(), "nothing written");
}

#[test]
fn out_dir_inside_the_input_tree_is_not_walked() {
    let t = tree(false);
    let args = ["bake", "assets", "--out-dir", "assets/baked", "-q"];
    let r = run(t.path(), &args);
    assert_eq!(r.code, Some(0), "{}", r.describe());
    let first = snapshot(&t.path().join("assets/baked"));
    assert_eq!(first.len(), 4, "{:?}", names(&first));
    // A second run must not find assets/baked/** as inputs (no baked/baked/...).
    let r = run(
        t.path(),
        &["bake", "assets", "--out-dir", "assets/baked", "--json"],
    );
    assert_eq!(r.code, Some(0), "{}", r.describe());
    assert_eq!(
        json_lines(&r.stdout).len(),
        4,
        "3 files + summary: {}",
        r.stdout
    );
    assert_eq!(first, snapshot(&t.path().join("assets/baked")));
}

#[cfg(unix)]
#[test]
fn symlink_loop_does_not_hang() {
    let t = tree(false);
    let a = t.path().join("assets");
    // Two links back up the tree (without loop protection the walk only ends where the OS
    // gives up resolving ~40 links in a path, and two links make that 2^40 folders), and a
    // third link to a folder already walked.
    std::os::unix::fs::symlink(&a, a.join("chars/loop")).expect("symlink");
    std::os::unix::fs::symlink("..", a.join("props/up")).expect("symlink");
    std::os::unix::fs::symlink("../props", a.join("chars/props-again")).expect("symlink");
    let r = run(t.path(), &["bake", "assets", "--out-dir", "out", "--json"]);
    assert_eq!(r.code, Some(0), "{}", r.describe());
    let lines = json_lines(&r.stdout);
    assert_eq!(lines.len(), 4, "each asset once: {}", r.stdout);
}

/// The kill guarantee: the process dies (abort, like `kill -9`) after every temporary file is
/// written and synced but before the first rename. The originals must be intact, byte for
/// byte; the only leftovers are `.NAME.tmp-*` files, safe to delete.
#[test]
fn kill_during_in_place_leaves_the_original_intact() {
    let t = tree(false);
    let before = snapshot(&t.path().join("assets"));
    let r = run_env(
        t.path(),
        &["bake", "assets/chars/walk.gltf", "--in-place", "-q"],
        &[("GLTF_RESAMPLE_FAULT", "abort-before-rename")],
    );
    assert_eq!(r.code, None, "aborted by a signal: {}", r.describe());
    let after = snapshot(&t.path().join("assets"));
    for (k, v) in &before {
        assert_eq!(after.get(k), Some(v), "{} intact", k.display());
    }
    let extra: Vec<_> = after
        .keys()
        .filter(|k| !before.contains_key(*k))
        .map(|k| k.to_string_lossy().into_owned())
        .collect();
    assert!(
        !extra.is_empty(),
        "temporaries were written before the abort"
    );
    for e in &extra {
        let name = e.rsplit('/').next().unwrap_or(e);
        assert!(
            name.starts_with(".walk.gltf.tmp-") || name.starts_with(".walk.bin.tmp-"),
            "leftover {e}"
        );
    }
    // The temporaries are complete: the .gltf one is the real bake, its .bin beside.
    // A later run without the fault succeeds and does not mind the leftovers.
    let r = run(
        t.path(),
        &["bake", "assets/chars/walk.gltf", "--in-place", "-q"],
    );
    assert_eq!(r.code, Some(0), "{}", r.describe());
    let done = snapshot(&t.path().join("assets"));
    assert_ne!(
        done[Path::new("chars/walk.gltf")],
        before[Path::new("chars/walk.gltf")]
    );
    for e in &extra {
        assert!(
            done.contains_key(Path::new(e)),
            "leftovers of other runs are not deleted"
        );
    }
}

/// `--in-place` on a `.gltf` whose buffer is not `NAME.bin` would write a new `NAME.bin`; if
/// that file exists and is not the asset's own buffer, it is refused and nothing is written.
#[test]
fn in_place_does_not_replace_another_assets_bin() {
    let t = tree(false);
    let a = t.path().join("assets/chars");
    // other.gltf reads walk.bin; baking it in place would write other.bin.
    copy(&fixture("walk.gltf"), &a.join("other.gltf"));
    std::fs::write(a.join("other.bin"), b"someone else's data").expect("write");
    let before = snapshot(t.path());
    let r = run(t.path(), &["bake", "assets/chars/other.gltf", "--in-place"]);
    assert_eq!(r.code, Some(2), "{}", r.describe());
    assert!(r.stderr.contains("does not read"), "{}", r.describe());
    assert_eq!(before, snapshot(t.path()), "nothing written");
}

/// A `.glb` can read an external buffer too: `other.glb` reads `walk.bin`, which baking
/// `walk.gltf` in place rewrites. Refused like two `.gltf`s; the `.glb` alone bakes in place
/// (its output holds its buffers, so `walk.bin` is not touched).
#[test]
fn in_place_refuses_a_bin_a_glb_reads_too() {
    let t = tree(false);
    let a = t.path().join("assets/chars");
    let json = std::fs::read(fixture("walk.gltf")).expect("read walk.gltf");
    let doc: Value = serde_json::from_slice(&json).expect("walk.gltf is JSON");
    assert_eq!(doc["buffers"][0]["uri"], "walk.bin", "the fixture changed");
    let glb = gltf_resample::io::glb::build(&serde_json::to_vec(&doc).expect("json"), None);
    std::fs::write(a.join("other.glb"), glb).expect("write other.glb");
    let before = snapshot(t.path());
    let r = run(t.path(), &["bake", "assets/chars", "--in-place"]);
    assert_eq!(r.code, Some(2), "{}", r.describe());
    assert!(r.stderr.contains("reads it too"), "{}", r.describe());
    assert!(r.stderr.contains("other.glb"), "{}", r.describe());
    assert_eq!(before, snapshot(t.path()), "nothing written");

    let bin = std::fs::read(a.join("walk.bin")).expect("read walk.bin");
    let r = run(
        t.path(),
        &["bake", "assets/chars/other.glb", "--in-place", "-q"],
    );
    assert_eq!(r.code, Some(0), "{}", r.describe());
    assert_eq!(std::fs::read(a.join("walk.bin")).expect("read"), bin);
}

/// Two assets sharing one `.bin`: baking `walk.gltf` in place rewrites `walk.bin`, which
/// `other.gltf` reads too. The batch is refused before anything is written.
#[test]
fn in_place_refuses_a_bin_shared_by_two_inputs() {
    let t = tree(false);
    let a = t.path().join("assets/chars");
    copy(&fixture("walk.gltf"), &a.join("other.gltf"));
    let before = snapshot(t.path());
    let r = run(t.path(), &["bake", "assets/chars", "--in-place"]);
    assert_eq!(r.code, Some(2), "{}", r.describe());
    assert!(r.stderr.contains("reads it too"), "{}", r.describe());
    assert_eq!(before, snapshot(t.path()), "nothing written");
    // With --out-dir the same tree is fine: each output gets its own .bin.
    let r = run(
        t.path(),
        &["bake", "assets/chars", "--out-dir", "out", "-q"],
    );
    assert_eq!(r.code, Some(0), "{}", r.describe());
    assert!(t.path().join("out/other.bin").is_file());
    assert!(t.path().join("out/walk.bin").is_file());
}
