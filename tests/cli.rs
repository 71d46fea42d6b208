//! The command line as a user meets it: clap's refusals whole (the tip, the possible values,
//! the usage line, exit 2) next to our own one-line errors, help in sections with every value
//! of every choice explained, the completion scripts and the manual pages, and `--shard K/N`
//! splitting a batch into disjoint shares that together are the whole batch.

mod common;

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(common::bin())
        .args(args)
        .output()
        .expect("run gltf-resample")
}

fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or(-1)
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn fixture(name: &str) -> String {
    common::fixtures_dir()
        .join(name)
        .to_string_lossy()
        .into_owned()
}

#[test]
fn a_misspelt_flag_gets_clap_s_tip_and_usage_and_exit_2() {
    let o = run(&["bake", "--ouput", "x.glb", "in.gltf"]);
    assert_eq!(code(&o), 2);
    assert!(o.stdout.is_empty());
    let e = stderr(&o);
    assert!(
        e.starts_with("error: unexpected argument '--ouput' found"),
        "{e}"
    );
    assert!(
        e.contains("tip: a similar argument exists: '--output'"),
        "{e}"
    );
    assert!(e.contains("Usage: gltf-resample bake"), "{e}");
}

#[test]
fn a_bad_value_lists_the_possible_values() {
    let o = run(&["bake", "--ends", "lop", "in.gltf"]);
    assert_eq!(code(&o), 2);
    let e = stderr(&o);
    assert!(e.contains("invalid value 'lop' for '--ends <ENDS>'"), "{e}");
    assert!(
        e.contains("[possible values: reflect, natural, zero, loop]"),
        "{e}"
    );
    assert!(e.contains("tip: a similar value exists: 'loop'"), "{e}");
}

#[test]
fn a_missing_argument_shows_the_usage_and_exits_2() {
    let o = run(&["inspect"]);
    assert_eq!(code(&o), 2);
    let e = stderr(&o);
    assert!(e.contains("<PATH>..."), "{e}");
    assert!(e.contains("Usage: gltf-resample inspect"), "{e}");
}

#[test]
fn help_and_version_go_to_stdout_with_exit_0() {
    for args in [
        &["--help"][..],
        &["-h"],
        &["bake", "--help"],
        &["help", "plot"],
    ] {
        let o = run(args);
        assert_eq!(code(&o), 0, "{args:?}");
        assert!(stdout(&o).contains("Usage: gltf-resample"), "{args:?}");
        assert!(o.stderr.is_empty(), "{args:?}");
    }
    let o = run(&["--version"]);
    assert_eq!(code(&o), 0);
    assert_eq!(
        stdout(&o),
        format!("gltf-resample {}\n", env!("CARGO_PKG_VERSION"))
    );
}

#[test]
fn our_own_errors_keep_their_one_line_form() {
    let o = run(&["bake", "--fps", "0", "in.gltf"]);
    assert_eq!(code(&o), 2);
    assert_eq!(
        stderr(&o),
        "error: --fps 0 is outside (0, 1000] [INVALID_OPTION]\n"
    );
    let missing = fixture("no-such-file.gltf");
    let o = run(&["bake", &missing, "-o", "x.glb"]);
    assert_eq!(code(&o), 2);
    let e = stderr(&o);
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(
        e.starts_with("error: ") && e.contains("no-such-file.gltf"),
        "{e}"
    );
}

/// The lines of `text` from the heading `name:` to the next blank-line-separated heading.
fn section<'a>(text: &'a str, name: &str) -> Vec<&'a str> {
    let mut lines = text.lines().skip_while(|l| *l != format!("{name}:"));
    lines.next();
    lines
        .take_while(|l| l.is_empty() || l.starts_with(' '))
        .collect()
}

#[test]
fn bake_help_groups_its_options_and_ends_with_examples() {
    let text = stdout(&run(&["bake", "-h"]));
    let expect: [(&str, &[&str]); 4] = [
        (
            "Output",
            &["--output", "--out-dir", "--in-place", "--format", "--embed"],
        ),
        (
            "Batch",
            &["--check", "--dry-run", "--fail-fast", "--jobs", "--shard"],
        ),
        (
            "Curve",
            &["--ends", "--overshoot", "--rotation", "--linear", "--fps"],
        ),
        ("Report", &["--json", "--timings", "--quiet"]),
    ];
    for (heading, flags) in expect {
        let lines = section(&text, heading).join("\n");
        for flag in flags {
            assert!(
                lines.contains(&format!("{flag} ")) || lines.contains(&format!("{flag}\n")),
                "{flag} under {heading}:\n{text}"
            );
        }
    }
    let examples = section(&text, "Examples");
    assert!(
        examples
            .iter()
            .filter(|l| l.contains("gltf-resample bake"))
            .count()
            >= 3,
        "{text}"
    );
    for sub in ["inspect", "plot"] {
        let text = stdout(&run(&[sub, "-h"]));
        for heading in ["Channels", "Curve", "Report", "Examples"] {
            assert!(
                !section(&text, heading).is_empty(),
                "{sub} {heading}:\n{text}"
            );
        }
    }
}

#[test]
fn short_help_is_one_line_per_option_and_long_help_explains_every_value() {
    let short = stdout(&run(&["bake", "-h"]));
    let long = stdout(&run(&["bake", "--help"]));
    assert!(short.len() < long.len(), "{short}\n---\n{long}");
    assert!(!short.contains("Possible values:") && long.contains("Possible values:"));
    // A second paragraph of an option's doc is for --help only.
    assert!(!short.contains("Hidden folders") && long.contains("Hidden folders"));
    assert!(short.contains("Print help (see more with '--help')"));
    // -h names the values on the option's line; --help gives each its own line and meaning.
    let flat = short.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        flat.contains("[possible values: reflect, natural, zero, loop]"),
        "{short}"
    );
    let choices: [(&str, &[&str]); 5] = [
        ("--ends", &["reflect", "natural", "zero", "loop"]),
        ("--overshoot", &["clamp", "allow"]),
        ("--rotation", &["log", "componentwise"]),
        ("--linear", &["smooth", "keep"]),
        ("--format", &["glb", "gltf", "embedded"]),
    ];
    for (flag, values) in choices {
        let at = long.find(&format!("      {flag} <")).expect(flag);
        let block: Vec<&str> = long[at..]
            .lines()
            .skip_while(|l| !l.contains("Possible values:"))
            .skip(1)
            .take(values.len())
            .collect();
        for (line, value) in block.iter().zip(values) {
            let text = line
                .trim_start()
                .strip_prefix(&format!("- {value}:"))
                .unwrap_or_else(|| panic!("{flag} {value}: {line}"));
            assert!(
                text.trim().len() > 20,
                "{flag} {value} is explained: {line}"
            );
        }
        assert_eq!(block.len(), values.len(), "{flag}");
    }
}

#[test]
fn every_shell_gets_a_completion_script_naming_the_commands_and_flags() {
    for shell in ["bash", "zsh", "fish", "powershell", "elvish"] {
        let o = run(&["completions", shell]);
        assert_eq!(code(&o), 0, "{shell}: {}", stderr(&o));
        let script = stdout(&o);
        assert!(script.len() > 4000, "{shell}: {} bytes", script.len());
        for word in [
            "bake",
            "inspect",
            "plot",
            "completions",
            "man",
            "fps",
            "shard",
            "out-dir",
        ] {
            assert!(script.contains(word), "{shell} names {word}");
        }
        // Where the shell's generator offers values, a choice's values are offered.
        if ["bash", "zsh", "fish"].contains(&shell) {
            assert!(script.contains("componentwise"), "{shell}");
        }
    }
    let bash = stdout(&run(&["completions", "bash"]));
    assert!(bash.contains("--fps"));
    assert!(bash.contains("complete -F"), "bash registers its function");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("gltf-resample.bash");
    std::fs::write(&path, &bash).unwrap();
    match Command::new("bash").arg("-n").arg(&path).output() {
        Ok(o) => assert!(o.status.success(), "bash -n: {}", stderr(&o)),
        Err(e) => common::skip_note(&format!("bash not found ({e}): syntax check skipped")),
    }
    let o = run(&["completions", "tcsh"]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("[possible values: bash, elvish, fish, powershell, zsh]"));
}

#[test]
fn the_manual_pages_are_roff_with_every_subcommand_and_option() {
    let o = run(&["man"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let page = stdout(&o);
    assert!(page.contains(".TH gltf-resample 1"), "{page}");
    for sub in ["bake", "inspect", "plot", "completions", "man"] {
        assert!(
            page.contains(&format!("gltf\\-resample\\-{sub}(1)")),
            "{sub} listed:\n{page}"
        );
        let o = run(&["man", sub]);
        assert_eq!(code(&o), 0, "{sub}");
        let sub_page = stdout(&o);
        assert!(
            sub_page.contains(&format!(".TH gltf-resample-{sub} 1")),
            "{sub_page}"
        );
        assert!(sub_page.contains(".SH SYNOPSIS"), "{sub}");
        groff_accepts(&sub_page, sub);
    }
    groff_accepts(&page, "gltf-resample");
    let bake = stdout(&run(&["man", "bake"]));
    for part in [
        ".SH OUTPUT",
        ".SH BATCH",
        ".SH CURVE",
        ".SH REPORT",
        "\\-\\-fps",
        "reflect",
    ] {
        assert!(bake.contains(part), "{part}:\n{bake}");
    }
}

/// groff formats `page` as a manual page without a warning (skipped where groff is absent).
fn groff_accepts(page: &str, name: &str) {
    use std::io::Write;
    let child = Command::new("groff")
        .args(["-man", "-Tutf8", "-z", "-ww"])
        .stdin(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn();
    let mut child = match child {
        Ok(c) => c,
        Err(e) => {
            return common::skip_note(&format!("groff not found ({e}): {name} not formatted"))
        }
    };
    child
        .stdin
        .take()
        .unwrap()
        .write_all(page.as_bytes())
        .unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(
        o.status.success() && o.stderr.is_empty(),
        "groff on {name}: {}",
        stderr(&o)
    );
}

/// Empty `.glb` files at `names` under `dir` (a dry run reads none of them).
fn many_assets(dir: &Path, names: impl IntoIterator<Item = String>) {
    for name in names {
        let p = dir.join(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, b"").unwrap();
    }
}

fn asset_names(range: std::ops::Range<usize>) -> Vec<String> {
    range
        .map(|i| format!("set{}/sub{}/asset-{i}.glb", i % 5, i % 3))
        .collect()
}

/// The inputs a dry run of `bake DIR --out-dir OUT` would bake, with `extra` arguments.
fn dry_run_inputs(dir: &Path, extra: &[&str]) -> BTreeSet<String> {
    let out = dir.join("out");
    let mut args = vec![
        "bake",
        dir.to_str().unwrap(),
        "--out-dir",
        out.to_str().unwrap(),
        "--dry-run",
        "--json",
    ];
    args.extend_from_slice(extra);
    let o = run(&args);
    assert_eq!(code(&o), 0, "{args:?}: {}", stderr(&o));
    stdout(&o)
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            v["input"].as_str().unwrap().to_string()
        })
        .collect()
}

#[test]
fn shards_of_a_folder_are_disjoint_and_together_the_whole_batch() {
    let dir = tempfile::tempdir().unwrap();
    many_assets(dir.path(), asset_names(0..120));
    let all = dry_run_inputs(dir.path(), &[]);
    assert_eq!(all.len(), 120);
    let mut share_of: BTreeMap<u32, BTreeMap<String, u32>> = BTreeMap::new();
    for n in 1..=8u32 {
        let mut union = BTreeSet::new();
        for k in 1..=n {
            let spec = format!("{k}/{n}");
            let share = dry_run_inputs(dir.path(), &["--shard", &spec]);
            // With 120 files no share of 8 or fewer is empty (a hash that ignored its
            // input would put everything in one).
            assert!(!share.is_empty(), "{spec}");
            for f in &share {
                assert!(union.insert(f.clone()), "{f} in two shares of {n}");
                share_of.entry(n).or_default().insert(f.clone(), k);
            }
        }
        assert_eq!(union, all, "the {n} shares are the whole batch");
    }
    // The same spec gives the same share every time.
    assert_eq!(
        dry_run_inputs(dir.path(), &["--shard", "3/7"]),
        dry_run_inputs(dir.path(), &["--shard", "3/7"])
    );

    // Adding files moves none of the others.
    many_assets(dir.path(), asset_names(120..130));
    for n in 1..=8u32 {
        for k in 1..=n {
            let share = dry_run_inputs(dir.path(), &["--shard", &format!("{k}/{n}")]);
            for (f, was) in &share_of[&n] {
                assert_eq!(share.contains(f), *was == k, "{f} stays in {was}/{n}");
            }
        }
    }
}

#[test]
fn a_shard_is_keyed_by_the_path_under_its_path_argument() {
    // The same tree under two roots: each file falls in the same share under either.
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    many_assets(a.path(), asset_names(0..40));
    many_assets(&b.path().join("deeper/root"), asset_names(0..40));
    let rel = |root: &Path, set: BTreeSet<String>| -> BTreeSet<String> {
        set.iter()
            .map(|f| {
                Path::new(f)
                    .strip_prefix(root)
                    .unwrap()
                    .to_string_lossy()
                    .into_owned()
            })
            .collect()
    };
    let deeper = b.path().join("deeper/root");
    for spec in ["1/3", "2/3", "3/3"] {
        let x = rel(a.path(), dry_run_inputs(a.path(), &["--shard", spec]));
        let y = rel(&deeper, dry_run_inputs(&deeper, &["--shard", spec]));
        assert_eq!(x, y, "{spec}");
    }
}

#[test]
fn bad_shard_specs_are_refused_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    for (spec, says) in [
        ("0/4", "K in K/N must be 1 to 4, not 0"),
        ("5/4", "K in K/N must be 1 to 4, not 5"),
        ("1/0", "N in K/N must be at least 1"),
        ("2", "expected K/N"),
        ("x/2", "K in K/N must be a whole number"),
    ] {
        for sub in [&["bake", d, "--out-dir", d][..], &["inspect", d]] {
            let mut args = sub.to_vec();
            args.extend(["--shard", spec]);
            let o = run(&args);
            assert_eq!(code(&o), 2, "{args:?}");
            let e = stderr(&o);
            assert!(
                e.contains(&format!("invalid value '{spec}' for '--shard <K/N>'"))
                    && e.contains(says),
                "{spec}: {e}"
            );
            assert!(o.stdout.is_empty());
        }
    }
    let o = run(&[
        "bake",
        &fixture("walk.gltf"),
        "-o",
        "x.glb",
        "--shard",
        "1/2",
    ]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("--shard splits a batch"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn sharded_bakes_and_checks_cover_the_batch_once() {
    let (tree, out) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let fixtures = common::fixtures_dir();
    for (from, to) in [
        ("walk.gltf", "a/walk.gltf"),
        ("walk.bin", "a/walk.bin"),
        ("walk.gltf", "b/c/walk.gltf"),
        ("walk.bin", "b/c/walk.bin"),
        ("cubic.gltf", "cubic.gltf"),
        ("mixed.gltf", "b/mixed.gltf"),
        ("morph.glb", "morph.glb"),
        ("morph.glb", "a/morph.glb"),
    ] {
        let to = tree.path().join(to);
        std::fs::create_dir_all(to.parent().unwrap()).unwrap();
        std::fs::copy(fixtures.join(from), to).unwrap();
    }
    let (src, dst) = (tree.path().to_str().unwrap(), out.path().to_str().unwrap());
    // Two machines bake their shares into one folder...
    for spec in ["1/2", "2/2"] {
        let o = run(&["bake", src, "--out-dir", dst, "--shard", spec, "-q"]);
        assert_eq!(code(&o), 0, "{spec}: {}", stderr(&o));
    }
    // ...which is then exactly what one unsharded bake checks as up to date.
    let o = run(&["bake", src, "--out-dir", dst, "--check", "--json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    // And each shard's check sees only its own files.
    let mut checked = BTreeSet::new();
    for spec in ["1/2", "2/2"] {
        let o = run(&[
            "bake",
            src,
            "--out-dir",
            dst,
            "--check",
            "--json",
            "--shard",
            spec,
        ]);
        assert_eq!(code(&o), 0, "{spec}: {}", stderr(&o));
        for l in stdout(&o).lines() {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            if let Some(input) = v["input"].as_str() {
                assert_eq!(v["status"], "up-to-date", "{l}");
                assert!(checked.insert(input.to_string()), "{input} checked twice");
            }
        }
    }
    let whole = dry_run_inputs_of(src, dst);
    assert_eq!(whole.len(), 6);
    assert_eq!(checked, whole);
}

fn dry_run_inputs_of(src: &str, dst: &str) -> BTreeSet<String> {
    let o = run(&["bake", src, "--out-dir", dst, "--dry-run", "--json"]);
    stdout(&o)
        .lines()
        .map(|l| {
            serde_json::from_str::<serde_json::Value>(l).unwrap()["input"]
                .as_str()
                .unwrap()
                .to_string()
        })
        .collect()
}

#[test]
fn inspect_shards_its_files_into_disjoint_shares() {
    let files: Vec<String> = ["walk.gltf", "cubic.gltf", "mixed.gltf", "morph.glb"]
        .iter()
        .map(|f| fixture(f))
        .collect();
    for n in 1..=4u32 {
        let mut union = BTreeSet::new();
        for k in 1..=n {
            let spec = format!("{k}/{n}");
            let mut args = vec!["inspect", "--json", "--shard", &spec];
            args.extend(files.iter().map(String::as_str));
            let o = run(&args);
            assert_eq!(code(&o), 0, "{spec}: {}", stderr(&o));
            let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
            for f in doc["files"].as_array().unwrap() {
                let name = f["file"].as_str().unwrap().to_string();
                assert!(union.insert(name.clone()), "{name} in two shares of {n}");
            }
        }
        let all: BTreeSet<String> = files.iter().cloned().collect();
        assert_eq!(union, all, "the {n} shares are all the files");
    }
}
