//! The bad-input contract of the `gltf-resample` binary: every malformed or hostile input in
//! `fixtures/bad/` (made by `examples/make_bad_fixtures.rs`), and every usage error, ends in
//! exit code 2 and ONE line `error: FILE: where: what [CODE]` on stderr (`warning:` lines may come
//! first), never a panic, a hang, a huge allocation or a read outside the asset's folder, and
//! leaves nothing in the output folder (no output, no temporary file).
//!
//! Each input runs the real binary under a 10 s timeout and, on Unix, a 1 GiB address-space
//! limit (`ulimit -v`), so an unbounded allocation or loop fails the test instead of the machine.
//!
//! The expected place (a JSON Pointer, or the container position), diagnostic code and
//! message keyword of every fixture live in ONE table, [`CASES`] (the `cases!` invocation
//! below): adjust it there when the loader's wording settles. A keyword is a `|`-separated
//! list of alternatives matched case-insensitively; a place is matched exactly (an empty
//! place checks the file name only); the code must close the line as `[CODE]`.

use std::collections::BTreeMap;
use std::ffi::OsString;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[path = "../examples/make_bad_fixtures.rs"]
#[allow(dead_code)]
mod make_bad_fixtures;

/// How long one run of the binary may take.
const TIMEOUT: Duration = Duration::from_secs(10);
/// Address-space limit of one run, in KiB (Unix): far below what a count of 2^31 would need.
const MEMORY_LIMIT_KIB: u64 = 1 << 20;

/// How a fixture is put in place before the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Setup {
    /// Run the checked-in file where it is.
    AsIs,
    /// Copy it into a temporary folder next to `link.bin`, a symlink to a valid buffer outside
    /// that folder.
    SymlinkOutside,
}

/// One bad fixture and what its error line must contain.
#[derive(Debug)]
struct Case {
    /// Path under `fixtures/bad/`.
    file: &'static str,
    /// Substring of the error line naming where the fault is (after the file name).
    place: &'static str,
    /// The diagnostic code that closes the line.
    code: &'static str,
    /// Alternatives (`a|b`), one of which the line must contain, case-insensitively.
    keyword: &'static str,
    /// Output file name inside the (empty) output folder.
    out: &'static str,
    /// Extra arguments after `-o OUT`.
    args: &'static [&'static str],
    setup: Setup,
}

/// The table: `test_name: "file", "place", "CODE", "keyword" [, out = "x.gltf"] [, args = [..]] [, setup = X];`
/// becomes one row of [`CASES`] and one `#[test]`.
macro_rules! cases {
    ($($test:ident: $file:literal, $place:literal, $code:literal, $keyword:literal
       $(, out = $out:literal)? $(, args = [$($arg:literal),*])? $(, setup = $setup:ident)?;)*) => {
        const CASES: &[Case] = &[$(Case {
            file: $file,
            place: $place,
            code: $code,
            keyword: $keyword,
            out: cases!(@out $($out)?),
            args: &[$($($arg),*)?],
            setup: cases!(@setup $($setup)?),
        }),*];
        $(#[test]
        fn $test() {
            check_case($file);
        })*
    };
    (@out) => { "out.glb" };
    (@out $o:literal) => { $o };
    (@setup) => { Setup::AsIs };
    (@setup $s:ident) => { Setup::$s };
}

cases! {
    // ---- Container ----
    empty_file: "empty.gltf", "", "EMPTY_FILE", "empty|JSON|EOF", out = "out.gltf";
    not_json: "not_json.gltf", "", "JSON_SYNTAX", "JSON|UTF-8|utf8";
    truncated_json: "truncated.gltf", "", "JSON_SYNTAX", "JSON|EOF|line";
    glb_bad_magic: "glb_bad_magic.glb", "GLB", "GLB_BAD_MAGIC", "magic", out = "out.gltf";
    glb_version1: "glb_version1.glb", "GLB", "GLB_BAD_VERSION", "version";
    glb_length_too_long: "glb_length_too_long.glb", "GLB", "GLB_LENGTH_MISMATCH", "length";
    glb_length_too_short: "glb_length_too_short.glb", "GLB", "GLB_LENGTH_MISMATCH", "length";
    glb_chunk_past_end: "glb_chunk_past_end.glb", "GLB", "GLB_CHUNK_TRUNCATED", "past|beyond|exceed|end|length";
    glb_no_json_chunk: "glb_no_json_chunk.glb", "GLB", "GLB_FIRST_CHUNK_NOT_JSON", "JSON";
    glb_bin_short: "glb_bin_short.glb", "/buffers/0", "GLB_BIN_TOO_SHORT", "BIN|byteLength|short";
    // ---- Buffers ----
    buffer_bytelength_too_big: "buffer_bytelength_too_big.gltf", "/buffers/0", "BUFFER_TOO_SHORT", "byteLength|short|bytes";
    buffer_bytelength_too_big_file: "buffer_bytelength_too_big_file.gltf", "/buffers/0", "BUFFER_FILE_UNREADABLE", "byteLength|short|bytes";
    buffer_bad_base64: "buffer_bad_base64.gltf", "/buffers/0/uri", "BUFFER_URI_INVALID", "base64";
    buffer_uri_http: "buffer_uri_http.gltf", "/buffers/0/uri", "BUFFER_URI_INVALID", "http|scheme";
    buffer_uri_file_scheme: "buffer_uri_file_scheme.gltf", "/buffers/0/uri", "BUFFER_URI_INVALID", "file:|scheme";
    buffer_uri_absolute: "buffer_uri_absolute.gltf", "/buffers/0/uri", "BUFFER_URI_INVALID", "absolute|outside", out = "out.gltf";
    buffer_dotdot: "escape/buffer_dotdot.gltf", "/buffers/0/uri", "BUFFER_URI_INVALID", "outside|leave|escape|folder";
    buffer_dotdot_encoded: "escape/buffer_dotdot_encoded.gltf", "/buffers/0/uri", "BUFFER_URI_INVALID", "outside|leave|escape|folder";
    buffer_dotdot_nested: "escape/buffer_dotdot_nested.gltf", "/buffers/0/uri", "BUFFER_URI_INVALID", "outside|leave|escape|folder";
    buffer_symlink_outside: "buffer_symlink.gltf", "/buffers/0/uri", "BUFFER_URI_INVALID", "outside|leave|escape|folder|symlink", setup = SymlinkOutside;
    buffer_missing_bin: "buffer_missing_bin.gltf", "/buffers/0/uri", "BUFFER_FILE_MISSING", "no such|not found|does not exist|cannot";
    // ---- Buffer views and accessors ----
    view_offset_past_buffer: "view_offset_past_buffer.gltf", "/bufferViews/4", "BUFFER_VIEW_OUT_OF_BOUNDS", "past|beyond|exceed|outside|end|fit";
    view_length_past_buffer: "view_length_past_buffer.gltf", "/bufferViews/4", "BUFFER_VIEW_OUT_OF_BOUNDS", "past|beyond|exceed|outside|end|fit";
    view_offset_overflow: "view_offset_overflow.gltf", "/bufferViews/4", "BUFFER_VIEW_OUT_OF_BOUNDS", "past|beyond|exceed|outside|end|fit|overflow";
    accessor_misaligned: "accessor_misaligned.gltf", "/accessors/4", "ACCESSOR_MISALIGNED", "align|multiple";
    accessor_bytestride_animation: "accessor_bytestride_animation.gltf", "/bufferViews/4", "ANIMATION_DATA_STRIDED", "stride";
    accessor_count_huge: "accessor_count_huge.gltf", "/accessors/3", "ACCESSOR_OUT_OF_BOUNDS", "count|fit|large|limit|exceed", out = "out.gltf";
    accessor_count_huge_sparse: "accessor_count_huge_sparse.gltf", "/accessors/3", "ACCESSOR_TOO_LARGE", "count|large|limit|too many|exceed";
    sparse_indices_out_of_range: "sparse_indices_out_of_range.gltf", "/accessors/10", "SPARSE_INDEX_OUT_OF_RANGE", "sparse|indices|index|range";
    sparse_indices_not_increasing: "sparse_indices_not_increasing.gltf", "/accessors/10", "SPARSE_INDICES_NOT_INCREASING", "increasing|order";
    translation_vec4: "translation_vec4.gltf", "/animations/0/samplers/0/output", "OUTPUT_TYPE_MISMATCH", "VEC3|VEC4";
    rotation_unsigned_int: "rotation_unsigned_int.gltf", "/animations/0/samplers/1/output", "OUTPUT_TYPE_MISMATCH", "componentType|UNSIGNED_INT|5125";
    times_not_float: "times_not_float.gltf", "/animations/0/samplers/0/input", "INPUT_NOT_SCALAR_FLOAT", "FLOAT|componentType";
    sampler_input_missing: "sampler_input_missing.gltf", "/animations/0/samplers/0/input", "INDEX_OUT_OF_RANGE", "99|accessor";
    // ---- Animation ----
    times_decreasing: "times_decreasing.gltf", "/animations/0/samplers/1/input", "TIMES_NOT_INCREASING", "increasing";
    times_repeated: "times_repeated.gltf", "/animations/0/samplers/1/input", "TIMES_NOT_INCREASING", "increasing";
    times_negative: "times_negative.gltf", "/animations/0/samplers/2/input", "TIME_NEGATIVE", "negative|< 0|before 0";
    times_nan: "times_nan.gltf", "/animations/0/samplers/3/input", "TIME_NOT_FINITE", "NaN|finite";
    value_infinite: "value_infinite.gltf", "/animations/0/samplers/0/output", "VALUE_NOT_FINITE", "finite|inf";
    output_count_mismatch: "output_count_mismatch.gltf", "/animations/0/samplers/0", "OUTPUT_COUNT_MISMATCH", "count";
    output_count_cubic: "output_count_cubic.gltf", "/animations/0/samplers/1", "OUTPUT_COUNT_MISMATCH", "count";
    output_count_weights: "output_count_weights.gltf", "/animations/0/samplers/3", "OUTPUT_COUNT_MISMATCH", "count|morph|targets|weights";
    cubic_one_key: "cubic_one_key.gltf", "/animations/0/samplers/0", "CUBIC_TOO_FEW_KEYS", "two|2 keys|at least|one key";
    rotation_zero_quaternion: "rotation_zero_quaternion.gltf", "/animations/0/samplers/1/output", "ROTATION_KEY_ZERO", "zero|quaternion|normaliz|length";
    channel_node_missing: "channel_node_missing.gltf", "/animations/0/channels/0/target/node", "INDEX_OUT_OF_RANGE", "node|exist|range";
    channel_sampler_missing: "channel_sampler_missing.gltf", "/animations/0/channels/1/sampler", "INDEX_OUT_OF_RANGE", "sampler|exist|range";
    weights_no_morph_targets: "weights_no_morph_targets.gltf", "/animations/0/channels/3", "WEIGHTS_WITHOUT_TARGETS", "morph|targets|mesh";
    channel_duplicate_target: "channel_duplicate_target.gltf", "/animations/0/channels/4", "DUPLICATE_TARGET", "same|twice|duplicate|more than once|already";
    interpolation_unknown: "interpolation_unknown.gltf", "/animations/0/samplers/2/interpolation", "UNKNOWN_INTERPOLATION", "QUADRATIC|interpolation|unknown";
    keys_denormal_apart: "keys_denormal_apart.gltf", "/animations/0/samplers/0", "CURVE_NOT_FINITE", "not finite", args = ["--overshoot", "allow"];
    // ---- KHR_animation_pointer ----
    pointer_material_missing: "pointer_material_missing.gltf", "/animations/0/channels/0/target/extensions/KHR_animation_pointer/pointer", "POINTER_UNRESOLVED", "/materials/99, but /materials has 1 items";
    pointer_extension_missing: "pointer_extension_missing.gltf", "/animations/0/channels/0/target/extensions/KHR_animation_pointer/pointer", "POINTER_UNRESOLVED", "needs /materials/0/extensions, which is not in the document";
    pointer_light_missing: "pointer_light_missing.gltf", "/animations/0/channels/0/target/extensions/KHR_animation_pointer/pointer", "POINTER_UNRESOLVED", "lights/0, but /extensions/KHR_lights_punctual/lights has 0 items";
    pointer_property_undefined: "pointer_property_undefined.gltf", "/animations/0/channels/0/target/extensions/KHR_animation_pointer/pointer", "POINTER_UNRESOLVED", "no default value";
    // ---- Required extensions ----
    ext_meshopt_required: "ext_meshopt_required.gltf", "/extensionsRequired", "EXTENSION_UNSUPPORTED", "EXT_meshopt_compression";
    ext_unknown_required: "ext_unknown_required.gltf", "/extensionsRequired", "EXTENSION_REQUIRED_UNKNOWN", "EXT_totally_unknown";
    // ---- Limits ----
    huge_time_range: "huge_time_range.gltf", "/animations/0", "TOO_MANY_SAMPLES", "samples|limit|grid", out = "out.gltf", args = ["--fps", "1000"];
    huge_baked_bytes: "huge_baked_bytes.gltf", "/animations", "TOO_MANY_SAMPLES", "bytes|4 GiB|limit", out = "out.gltf", args = ["--fps", "1000"];
}

/// The valid controls: each must bake (they prove every bad file has one thing wrong).
const CONTROLS: &[&str] = &[
    "ok_base.gltf",
    "ok_base.glb",
    "ok_external.gltf",
    "ok_sparse.gltf",
];

fn fixtures_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/bad")
}

fn fixture(name: &str) -> PathBuf {
    fixtures_dir().join(name)
}

/// The outcome of one run of the binary.
struct Run {
    /// Exit code (`None`: killed by a signal, e.g. an abort on a failed allocation).
    code: Option<i32>,
    stdout: String,
    stderr: String,
    elapsed: Duration,
    timed_out: bool,
    /// The command line, for failure messages.
    shown: String,
}

impl Run {
    fn describe(&self) -> String {
        let why = if self.timed_out {
            " (timed out, killed)"
        } else if self.code.is_none() {
            " (killed by a signal: an allocation over the memory cap aborts)"
        } else {
            ""
        };
        format!(
            "command: {}\nexit: {:?}{why}\nelapsed: {:.2?}\nstdout:\n{}\nstderr:\n{}",
            self.shown, self.code, self.elapsed, self.stdout, self.stderr
        )
    }
}

/// Run the binary with `args` under [`TIMEOUT`] and (on Unix) [`MEMORY_LIMIT_KIB`].
fn run_bin(args: &[OsString]) -> Run {
    let bin = env!("CARGO_BIN_EXE_gltf-resample");
    let shown = std::iter::once(bin.to_string())
        .chain(args.iter().map(|a| a.to_string_lossy().into_owned()))
        .collect::<Vec<_>>()
        .join(" ");
    let mut cmd = if cfg!(unix) {
        // `ulimit -v` caps the address space; `exec` keeps the exit code the binary's own.
        let mut c = Command::new("/bin/sh");
        c.arg("-c")
            .arg(format!(
                "ulimit -v {MEMORY_LIMIT_KIB} || exit 97; exec \"$0\" \"$@\""
            ))
            .arg(bin)
            .args(args);
        c
    } else {
        let mut c = Command::new(bin);
        c.args(args);
        c
    };
    // Bound the reservations that scale with the machine (threads, malloc arenas), so the
    // address-space limit measures the input, not the core count.
    cmd.env("RAYON_NUM_THREADS", "2")
        .env("MALLOC_ARENA_MAX", "2")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let started = Instant::now();
    let mut child = cmd.spawn().expect("spawn the binary");
    let mut out_pipe = child.stdout.take().expect("piped stdout");
    let mut err_pipe = child.stderr.take().expect("piped stderr");
    let out_reader = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = out_pipe.read_to_end(&mut s);
        s
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = err_pipe.read_to_end(&mut s);
        s
    });
    let mut timed_out = false;
    let status = loop {
        if let Some(st) = child.try_wait().expect("wait for the binary") {
            break st;
        }
        if started.elapsed() > TIMEOUT {
            timed_out = true;
            let _ = child.kill();
            break child.wait().expect("wait for the killed binary");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let elapsed = started.elapsed();
    let stdout = String::from_utf8_lossy(&out_reader.join().unwrap_or_default()).into_owned();
    let stderr = String::from_utf8_lossy(&err_reader.join().unwrap_or_default()).into_owned();
    assert_ne!(
        status.code(),
        Some(97),
        "`ulimit -v` failed in /bin/sh:\n{stderr}"
    );
    Run {
        code: status.code(),
        stdout,
        stderr,
        elapsed,
        timed_out,
        shown,
    }
}

/// Every file under `dir` with its bytes (directories as `None`), relative paths as keys.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Option<Vec<u8>>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<PathBuf, Option<Vec<u8>>>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            let rel = p.strip_prefix(root).unwrap_or(&p).to_path_buf();
            let meta = std::fs::symlink_metadata(&p).expect("stat");
            if meta.is_dir() {
                out.insert(rel, None);
                walk(root, &p, out);
            } else {
                out.insert(rel, Some(std::fs::read(&p).unwrap_or_default()));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// The error line of a refused run: exit 2, no panic, in time, and stderr is `warning:`
/// lines then exactly one line starting with `error: `. Returns that line.
fn assert_refused(run: &Run) -> String {
    let ctx = run.describe();
    assert!(
        !run.timed_out,
        "the run did not finish in {TIMEOUT:?}\n{ctx}"
    );
    assert!(
        !run.stderr.contains("panicked"),
        "the binary panicked\n{ctx}"
    );
    assert_eq!(run.code, Some(2), "exit code must be 2\n{ctx}");
    let lines: Vec<&str> = run
        .stderr
        .lines()
        .skip_while(|l| l.starts_with("warning:"))
        .collect();
    assert_eq!(
        lines.len(),
        1,
        "stderr must be exactly one error line (after any warning: lines)\n{ctx}"
    );
    let line = lines[0];
    assert!(
        line.starts_with("error: "),
        "the line must start with `error: `\n{ctx}"
    );
    line.to_string()
}

/// Whether `line` contains one of the `|`-separated `alternatives`, ignoring case.
fn has_keyword(line: &str, alternatives: &str) -> bool {
    let l = line.to_lowercase();
    alternatives
        .split('|')
        .any(|k| l.contains(&k.to_lowercase()))
}

/// Copy `name` from the fixtures into `dir` under `as_name`.
fn copy_fixture(name: &str, dir: &Path, as_name: &str) -> PathBuf {
    let to = dir.join(as_name);
    std::fs::copy(fixture(name), &to).expect("copy fixture");
    to
}

#[cfg(unix)]
fn symlink_file(target: &Path, link: &Path) {
    std::os::unix::fs::symlink(target, link).expect("create symlink");
}

#[cfg(windows)]
fn symlink_file(target: &Path, link: &Path) {
    std::os::windows::fs::symlink_file(target, link).expect("create symlink");
}

/// The input path of `case`, set up under `scratch` if needed.
fn prepare(case: &Case, scratch: &Path) -> PathBuf {
    match case.setup {
        Setup::AsIs => fixture(case.file),
        Setup::SymlinkOutside => {
            let asset = scratch.join("asset");
            let outside = scratch.join("outside");
            std::fs::create_dir_all(&asset).expect("mkdir");
            std::fs::create_dir_all(&outside).expect("mkdir");
            let target = copy_fixture("base.bin", &outside, "base.bin");
            symlink_file(&target, &asset.join("link.bin"));
            copy_fixture(case.file, &asset, case.file)
        }
    }
}

/// Run one row of [`CASES`] and check everything the contract promises.
fn check_case(file: &str) {
    let case = CASES
        .iter()
        .find(|c| c.file == file)
        .expect("the case is in the table");
    let scratch = tempfile::tempdir().expect("tempdir");
    let input = prepare(case, scratch.path());
    let out_dir = tempfile::tempdir().expect("tempdir");
    let out = out_dir.path().join(case.out);
    let mut args: Vec<OsString> = vec!["bake".into(), input.into(), "-o".into(), out.into()];
    args.extend(case.args.iter().map(OsString::from));
    let run = run_bin(&args);
    let line = assert_refused(&run);
    let ctx = run.describe();
    let name = Path::new(case.file)
        .file_name()
        .and_then(|n| n.to_str())
        .expect("file name");
    let after_name = line
        .find(&format!("{name}: "))
        .map(|i| &line[i + name.len() + 2..]);
    let Some(rest) = after_name else {
        panic!("the error line must name the file `{name}: `\n{ctx}");
    };
    assert!(
        rest.contains(case.place),
        "after the file name, the line must name the place `{}`\n{ctx}",
        case.place
    );
    assert!(
        line.ends_with(&format!(" [{}]", case.code)),
        "the line must end with the code [{}]\n{ctx}",
        case.code
    );
    assert!(
        has_keyword(rest, case.keyword),
        "the message must say one of `{}`\n{ctx}",
        case.keyword
    );
    let left = snapshot(out_dir.path());
    assert!(
        left.is_empty(),
        "nothing may be written to the output folder, found {:?}\n{ctx}",
        left.keys().collect::<Vec<_>>()
    );
}

/// `--reduce` has a limit of its own, per track (its working memory per sample): the file the
/// table refuses at 1000 fps is under the bake's limits at 60 fps but over `--reduce`'s, and
/// is refused before any work, naming the animation.
#[test]
fn reduce_refuses_a_track_over_its_limit() {
    let out_dir = tempfile::tempdir().expect("tempdir");
    let out = out_dir.path().join("out.gltf");
    let mut args: Vec<OsString> = vec!["bake".into(), fixture("huge_baked_bytes.gltf").into()];
    args.extend(["-o".into(), out.into_os_string()]);
    args.extend(["--reduce", "--fps", "60"].map(OsString::from));
    let run = run_bin(&args);
    let line = assert_refused(&run);
    assert!(
        line.contains("huge_baked_bytes.gltf: /animations/0: --reduce at 60 fps")
            && line.contains("over its limit of 4194304")
            && line.ends_with(" [TOO_MANY_SAMPLES]"),
        "{line}"
    );
    assert!(snapshot(out_dir.path()).is_empty(), "{}", run.describe());
}

// ---------------------------------------------------------------------------------------
// The harness itself: the table, the fixtures and the README agree (these pass today).

/// Every file under `fixtures/bad/` (relative, `/`-separated).
fn checked_in_files() -> Vec<String> {
    snapshot(&fixtures_dir())
        .into_iter()
        .filter(|(_, bytes)| bytes.is_some())
        .map(|(p, _)| p.to_string_lossy().replace('\\', "/"))
        .collect()
}

#[test]
fn table_covers_every_bad_fixture_once() {
    let mut in_table: Vec<&str> = CASES.iter().map(|c| c.file).collect();
    in_table.sort_unstable();
    let before = in_table.len();
    in_table.dedup();
    assert_eq!(before, in_table.len(), "a fixture is in the table twice");
    let support = ["README.md", ".gitattributes", "base.bin"];
    let mut bad: Vec<String> = checked_in_files()
        .into_iter()
        .filter(|f| !support.contains(&f.as_str()) && !CONTROLS.contains(&f.as_str()))
        .collect();
    bad.sort_unstable();
    assert_eq!(
        bad, in_table,
        "fixtures/bad/ and the CASES table must list the same files"
    );
    for c in CONTROLS {
        assert!(fixture(c).is_file(), "control {c} is missing");
    }
}

#[test]
fn fixtures_are_what_the_generator_writes() {
    let dir = tempfile::tempdir().expect("tempdir");
    make_bad_fixtures::write_all(dir.path()).expect("generate");
    let fresh = snapshot(dir.path());
    let checked_in = snapshot(&fixtures_dir());
    let names = |m: &BTreeMap<PathBuf, Option<Vec<u8>>>| m.keys().cloned().collect::<Vec<_>>();
    assert_eq!(
        names(&fresh),
        names(&checked_in),
        "run `cargo run --example make_bad_fixtures` (and remove stale files)"
    );
    for (path, bytes) in &fresh {
        assert!(
            checked_in.get(path) == Some(bytes),
            "{} differs from the generator's output: run `cargo run --example make_bad_fixtures`",
            path.display()
        );
    }
    // Deterministic: a second run gives the same bytes.
    let again = tempfile::tempdir().expect("tempdir");
    make_bad_fixtures::write_all(again.path()).expect("generate");
    assert!(
        snapshot(again.path()) == fresh,
        "the generator is not deterministic"
    );
}

#[test]
fn readme_lists_every_fixture() {
    let readme = std::fs::read_to_string(fixture("README.md")).expect("README.md");
    for f in checked_in_files() {
        if f != "README.md" && f != ".gitattributes" {
            assert!(
                readme.contains(&format!("`{f}`")),
                "README.md does not list {f}"
            );
        }
    }
}

#[test]
fn fixtures_are_small() {
    for (path, bytes) in snapshot(&fixtures_dir()) {
        if let Some(b) = bytes {
            assert!(
                b.len() < 16 * 1024,
                "{} is {} bytes",
                path.display(),
                b.len()
            );
        }
    }
}

/// The buffer of a control, as an independent reader sees it.
fn control_buffer(doc: &gltf::Gltf, dir: &Path) -> Vec<u8> {
    use base64::Engine;
    let buffer = doc.buffers().next().expect("one buffer");
    match buffer.source() {
        gltf::buffer::Source::Bin => doc.blob.clone().expect("GLB BIN chunk"),
        gltf::buffer::Source::Uri(uri) => match uri.split_once(";base64,") {
            Some((_, data)) => base64::engine::general_purpose::STANDARD
                .decode(data)
                .expect("base64"),
            None => std::fs::read(dir.join(uri)).expect("buffer file"),
        },
    }
}

/// The controls are valid glTF with the animation the generator meant, read by the `gltf`
/// crate: the bad files differ from them in one place only, so this pins what "valid" is.
#[test]
fn controls_are_valid_gltf_read_independently() {
    use gltf::animation::util::ReadOutputs;
    for name in CONTROLS {
        let bytes = std::fs::read(fixture(name)).expect("read control");
        let doc = gltf::Gltf::from_slice(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        let bin = control_buffer(&doc, &fixtures_dir());
        let anim = doc.animations().next().expect("one animation");
        let mut seen = Vec::new();
        for ch in anim.channels() {
            let r = ch.reader(|_| Some(&bin[..]));
            let times: Vec<f32> = r.read_inputs().expect("inputs").collect();
            assert_eq!(times, [0.0, 0.5, 1.0], "{name}");
            let n = match r.read_outputs().expect("outputs") {
                ReadOutputs::Translations(it) => it.count(),
                ReadOutputs::Rotations(it) => it.into_f32().count(),
                ReadOutputs::Scales(it) => it.count(),
                ReadOutputs::MorphTargetWeights(it) => it.into_f32().count(),
            };
            seen.push((ch.target().property(), n));
        }
        use gltf::animation::Property::*;
        assert_eq!(
            seen,
            [
                (Translation, 3),
                (Rotation, 3),
                (Scale, 3),
                (MorphTargetWeights, 6)
            ],
            "{name}"
        );
        let mesh = doc.meshes().next().expect("mesh");
        let prim = mesh.primitives().next().expect("primitive");
        assert_eq!(prim.morph_targets().count(), 2, "{name}");
    }
}

// ---------------------------------------------------------------------------------------
// The controls bake (they fail until the loader, spline and writer land).

#[test]
fn controls_bake() {
    for name in CONTROLS {
        let out_dir = tempfile::tempdir().expect("tempdir");
        let out = out_dir.path().join("out.glb");
        let run = run_bin(&[
            "bake".into(),
            fixture(name).into(),
            "-o".into(),
            out.clone().into(),
        ]);
        let ctx = run.describe();
        assert!(!run.timed_out && !run.stderr.contains("panicked"), "{ctx}");
        assert_eq!(run.code, Some(0), "{name} must bake\n{ctx}");
        assert!(out.is_file(), "{name}: no output\n{ctx}");
        let left: Vec<_> = snapshot(out_dir.path()).into_keys().collect();
        assert_eq!(
            left,
            [PathBuf::from("out.glb")],
            "only the output is left\n{ctx}"
        );
    }
}

/// The symlink case's harness, with `link.bin` a plain file instead: it must bake, so the
/// symlink is the only fault of `buffer_symlink_outside`.
#[test]
fn symlink_fixture_with_a_plain_file_bakes() {
    let scratch = tempfile::tempdir().expect("tempdir");
    copy_fixture("base.bin", scratch.path(), "link.bin");
    let input = copy_fixture("buffer_symlink.gltf", scratch.path(), "buffer_symlink.gltf");
    let out_dir = tempfile::tempdir().expect("tempdir");
    let out = out_dir.path().join("out.glb");
    let run = run_bin(&["bake".into(), input.into(), "-o".into(), out.clone().into()]);
    assert_eq!(run.code, Some(0), "{}", run.describe());
    assert!(out.is_file(), "{}", run.describe());
}

// ---------------------------------------------------------------------------------------
// Usage errors: exit 2, one error line, nothing written.

/// What a usage case puts in the scratch folder before the run.
#[derive(Debug, Clone, Copy)]
enum Pre {
    Nothing,
    /// An empty directory of this name.
    Dir(&'static str),
    /// A copy of this fixture under this name.
    Copy(&'static str, &'static str),
}

/// Placeholders in usage arguments: `{in}` / `{in2}` the valid controls, `{tmp}` the scratch
/// folder (the only place anything could be written).
fn expand(arg: &str, tmp: &Path) -> OsString {
    let s = arg
        .replace("{in2}", &fixture("ok_base.glb").to_string_lossy())
        .replace("{in}", &fixture("ok_base.gltf").to_string_lossy())
        .replace("{tmp}", &tmp.to_string_lossy());
    OsString::from(s)
}

fn check_usage(args: &[&str], pre: Pre, code: &str, keyword: &str) {
    let tmp = tempfile::tempdir().expect("tempdir");
    match pre {
        Pre::Nothing => {}
        Pre::Dir(d) => std::fs::create_dir(tmp.path().join(d)).expect("mkdir"),
        Pre::Copy(from, to) => {
            copy_fixture(from, tmp.path(), to);
        }
    }
    let before = snapshot(tmp.path());
    let args: Vec<OsString> = args.iter().map(|a| expand(a, tmp.path())).collect();
    let run = run_bin(&args);
    let line = assert_refused(&run);
    let ctx = run.describe();
    assert!(
        has_keyword(&line, keyword),
        "the message must say one of `{keyword}`\n{ctx}"
    );
    assert!(
        line.ends_with(&format!(" [{code}]")),
        "the line must end with the code [{code}]\n{ctx}"
    );
    assert!(
        snapshot(tmp.path()) == before,
        "the scratch folder changed (something was written or removed)\n{ctx}"
    );
}

macro_rules! usage {
    ($($test:ident: [$($arg:literal),*], $pre:expr, $code:literal, $keyword:literal;)*) => {
        $(#[test]
        fn $test() {
            check_usage(&[$($arg),*], $pre, $code, $keyword);
        })*
    };
}

usage! {
    usage_fps_zero: ["bake", "{in}", "-o", "{tmp}/out.glb", "--fps", "0"], Pre::Nothing, "INVALID_OPTION", "fps";
    usage_fps_over_1000: ["bake", "{in}", "-o", "{tmp}/out.glb", "--fps", "1001"], Pre::Nothing, "INVALID_OPTION", "fps";
    usage_fps_nan: ["bake", "{in}", "-o", "{tmp}/out.glb", "--fps", "nan"], Pre::Nothing, "INVALID_OPTION", "fps";
    usage_fps_infinite: ["bake", "{in}", "-o", "{tmp}/out.glb", "--fps", "inf"], Pre::Nothing, "INVALID_OPTION", "fps";
    // --out-dir, not -o: the check must not depend on how an output name is parsed.
    usage_jobs_zero: ["bake", "{in}", "--out-dir", "{tmp}/baked", "-j", "0"], Pre::Nothing, "INVALID_OPTION", "jobs";
    usage_embed_with_glb_output: ["bake", "{in}", "-o", "{tmp}/out.glb", "--embed"], Pre::Nothing, "OPTION_CONFLICT", "embed";
    usage_two_inputs_with_o: ["bake", "{in}", "{in2}", "-o", "{tmp}/out.glb"], Pre::Nothing, "OPTION_CONFLICT", "-o";
    usage_no_destination: ["bake", "{in}"], Pre::Nothing, "MISSING_OPTION", "destination";
    usage_output_is_a_directory: ["bake", "{in}", "-o", "{tmp}/outdir"], Pre::Dir("outdir"), "INVALID_OUTPUT_NAME", "director|.glb|.gltf";
    usage_output_is_a_directory_named_glb: ["bake", "{in}", "-o", "{tmp}/out.glb"], Pre::Dir("out.glb"), "IO_ERROR", "director";
    usage_output_is_the_input: ["bake", "{tmp}/in.gltf", "-o", "{tmp}/in.gltf"], Pre::Copy("ok_base.gltf", "in.gltf"), "OUTPUT_OVERWRITES_INPUT", "input";
    usage_output_is_the_input_spelled_differently: ["bake", "{tmp}/in.gltf", "-o", "{tmp}/./in.gltf"], Pre::Copy("ok_base.gltf", "in.gltf"), "OUTPUT_OVERWRITES_INPUT", "input";
    usage_output_is_the_input_glb: ["bake", "{tmp}/in.glb", "-o", "{tmp}/in.glb"], Pre::Copy("ok_base.glb", "in.glb"), "OUTPUT_OVERWRITES_INPUT", "input";
}

#[cfg(unix)]
fn mkfifo(path: &Path) {
    let made = Command::new("mkfifo")
        .arg(path)
        .status()
        .expect("run mkfifo");
    assert!(made.success(), "mkfifo {} failed", path.display());
}

/// The message of a refused FIFO: it is not a regular file.
const NOT_REGULAR: &str = "regular|not a file|fifo|pipe|special";

/// A FIFO named like an asset in a folder being walked: reading it would wait forever for a
/// writer. It must be refused (not a regular file) within the timeout, and the batch must
/// still end in one error line and exit 2.
#[cfg(unix)]
#[test]
fn fifo_asset_in_a_walked_folder_is_refused_not_waited_on() {
    let scratch = tempfile::tempdir().expect("tempdir");
    let assets = scratch.path().join("assets");
    std::fs::create_dir(&assets).expect("mkdir");
    mkfifo(&assets.join("pipe.gltf"));
    let out_dir = scratch.path().join("baked");
    let run = run_bin(&[
        "bake".into(),
        assets.into(),
        "--out-dir".into(),
        out_dir.clone().into(),
    ]);
    let line = assert_refused(&run);
    let ctx = run.describe();
    assert!(
        line.contains("pipe.gltf: "),
        "the line must name the file\n{ctx}"
    );
    assert!(
        has_keyword(&line, NOT_REGULAR),
        "the message must say it is not a regular file\n{ctx}"
    );
    assert!(
        snapshot(&out_dir).is_empty(),
        "nothing may be written\n{ctx}"
    );
}

/// A buffer URI naming a FIFO next to the asset: refused at `buffers[0].uri`, not waited on.
#[cfg(unix)]
#[test]
fn fifo_buffer_is_refused_not_waited_on() {
    let scratch = tempfile::tempdir().expect("tempdir");
    let input = copy_fixture("buffer_symlink.gltf", scratch.path(), "fifo_buffer.gltf");
    mkfifo(&scratch.path().join("link.bin"));
    let out_dir = tempfile::tempdir().expect("tempdir");
    let out = out_dir.path().join("out.glb");
    let run = run_bin(&["bake".into(), input.into(), "-o".into(), out.into()]);
    let line = assert_refused(&run);
    let ctx = run.describe();
    assert!(
        line.contains("fifo_buffer.gltf: /buffers/0/uri: ")
            && line.ends_with(" [BUFFER_FILE_UNREADABLE]"),
        "the line must name the file, /buffers/0/uri and the code\n{ctx}"
    );
    assert!(
        has_keyword(&line, NOT_REGULAR),
        "the message must say it is not a regular file\n{ctx}"
    );
    assert!(
        snapshot(out_dir.path()).is_empty(),
        "nothing may be written\n{ctx}"
    );
}
