//! `inspect` and `plot` as a person uses them: the summary says what it checked (no gates,
//! and the channels that need more than --fps), the CSV and Markdown formats read back, a
//! folder walked like `bake` walks it, the table fitted to a width, the loop seams and their
//! gate, and the review page's header, table of contents and markers found with a real XML
//! parser.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value;

fn run(args: &[&str]) -> Output {
    Command::new(common::bin())
        .args(args)
        .output()
        .expect("run gltf-resample")
}

fn fixture(name: &str) -> String {
    common::fixtures_dir()
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or(-1)
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).expect("utf-8 stdout")
}

fn json(args: &[&str]) -> Value {
    let mut a = vec!["inspect", "--json"];
    a.extend_from_slice(args);
    let o = run(&a);
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}: {}", stdout(&o)))
}

/// The walk fixture's root translation needs 57 fps for 0.001: over 30 fps.
#[test]
fn without_gates_the_summary_says_so_and_counts_the_channels_that_need_more_than_30_fps() {
    let o = run(&["inspect", &fixture("walk.gltf"), "--width", "0"]);
    assert_eq!(code(&o), 0, "no gate, nothing to fail");
    let text = stdout(&o);
    assert!(!text.contains("all within thresholds"), "{text}");
    // One finding a line: the gates, the channels over their tolerance, the remedy.
    assert!(
        text.contains(
            "\nno gates set\n1 translation channel needs more than 30 fps for 0.001 m \
             (worst: walk / root translation, 57 fps)\nremedy: bake with --reduce (within the \
             tolerance at every time), or with --fps 57 (what the worst channel needs), or a \
             looser --tolerance\n"
        ),
        "{text}"
    );
    // Per row: only that channel is flagged.
    let flagged: Vec<&str> = text
        .lines()
        .filter(|l| l.contains("needs 57 fps"))
        .collect();
    assert_eq!(flagged.len(), 1, "{text}");
    assert!(flagged[0].contains("root") && flagged[0].contains("translation"));

    // The same counts in JSON, and each channel's flag is its bake error against its
    // tolerance.
    let v = json(&[&fixture("walk.gltf")]);
    let f = &v["files"][0];
    assert_eq!(f["gates_set"], false);
    assert_eq!(f["over_tolerance"]["count"], 1);
    assert_eq!(f["over_tolerance"]["by_kind"]["translation"]["count"], 1);
    assert_eq!(
        f["over_tolerance"]["by_kind"]["translation"]["worst"]["min_fps"],
        57
    );
    assert_eq!(v["summary"]["over_tolerance"], 1);
    assert_eq!(v["summary"]["gates_set"], false);
    for c in f["channels"].as_array().unwrap() {
        let over =
            c["bake"]["max_error"].as_f64().unwrap() > c["bake"]["tolerance"].as_f64().unwrap();
        assert_eq!(c["over_tolerance"], over, "{c}");
    }
    assert_eq!(f["clips"][0]["over_tolerance"], 1);

    // At 61 fps every channel is within its tolerance; with a gate the summary names it.
    let o = run(&["inspect", &fixture("walk.gltf"), "--fps", "61"]);
    assert!(
        stdout(&o).contains("\nno gates set\nevery channel is within its tolerance at 61 fps\n"),
        "{}",
        stdout(&o)
    );
    let o = run(&["inspect", &fixture("walk.gltf"), "--max-bake-error", "1"]);
    assert_eq!(code(&o), 0);
    assert!(stdout(&o).contains("\nall within the gates\n1 translation channel needs"));
}

/// With a tolerance of its own, the remedy names `--reduce` with every kind's tolerance, and
/// that flag, pasted into `bake`, bakes (that a `--reduce` bake stays within its tolerance is
/// `tests/reduce.rs`'s).
#[test]
fn the_remedy_names_a_reduce_flag_that_bakes_within_the_tolerance() {
    let tol = "translation=0.0005";
    let o = run(&[
        "inspect",
        &fixture("walk.gltf"),
        "--width",
        "0",
        "--tolerance",
        tol,
    ]);
    let text = stdout(&o);
    let line = text
        .lines()
        .find(|l| l.starts_with("remedy: "))
        .unwrap_or_else(|| panic!("{text}"));
    let spec = "translation=0.0005,rotation=0.1,scale=0.001,weights=0.001,other=0.001";
    assert!(
        line.starts_with(&format!(
            "remedy: bake with --reduce {spec} (within the tolerance"
        )),
        "{line}"
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("walk.gltf");
    let o = run(&[
        "bake",
        &fixture("walk.gltf"),
        "-o",
        out.to_str().unwrap(),
        "--reduce",
        spec,
        "-q",
    ]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.exists());
}

/// A minimal RFC 4180 reader: fields split on commas outside quotes, `""` an escaped quote.
fn parse_csv(text: &str) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for line in text.lines() {
        let mut row = Vec::new();
        let mut field = String::new();
        let mut quoted = false;
        let mut chars = line.chars().peekable();
        while let Some(c) = chars.next() {
            match (c, quoted) {
                ('"', true) if chars.peek() == Some(&'"') => {
                    field.push('"');
                    chars.next();
                }
                ('"', _) => quoted = !quoted,
                (',', false) => row.push(std::mem::take(&mut field)),
                (c, _) => field.push(c),
            }
        }
        row.push(field);
        rows.push(row);
    }
    rows
}

#[test]
fn csv_reads_back_as_one_table_with_the_json_s_figures() {
    let (walk, cubic) = (fixture("walk.gltf"), fixture("cubic.gltf"));
    let o = run(&["inspect", "--format", "csv", &walk, &cubic]);
    assert_eq!(code(&o), 0);
    let rows = parse_csv(&stdout(&o));
    let header = &rows[0];
    assert_eq!(header[0], "file");
    assert_eq!(rows.len(), 1 + 5 + 5);
    for r in &rows {
        assert_eq!(r.len(), header.len(), "{r:?}");
    }
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let v = json(&[&walk, &cubic]);
    let channels: Vec<(&Value, &Value)> = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|f| {
            f["channels"]
                .as_array()
                .unwrap()
                .iter()
                .map(move |c| (f, c))
        })
        .collect();
    for (row, (f, c)) in rows[1..].iter().zip(&channels) {
        assert_eq!(row[col("file")], f["file"].as_str().unwrap());
        assert_eq!(row[col("path")], c["path"].as_str().unwrap());
        assert_eq!(row[col("keys")], c["keys"].to_string());
        if c["bake"].is_null() {
            assert_eq!(row[col("bake_error")], "");
            continue;
        }
        let e: f64 = row[col("bake_error")].parse().unwrap();
        let want = c["bake"]["max_error"].as_f64().unwrap();
        assert!((e - want).abs() <= 1e-12 * want.abs(), "{e} vs {want}");
        assert_eq!(row[col("min_fps")], c["bake"]["min_fps"].to_string());
        assert_eq!(row[col("over_tolerance")], c["over_tolerance"].to_string());
        if c["kind"] == "rotation" {
            let a: f64 = row[col("angle_from_first_deg")].parse().unwrap();
            assert!((a - c["angle_from_first"].as_f64().unwrap()).abs() < 1e-12);
        }
    }
}

/// The cells of a Markdown table row: split on `|` not escaped by a backslash.
fn md_cells(line: &str) -> Vec<String> {
    let inner = line.trim().trim_start_matches('|').trim_end_matches('|');
    let mut cells = Vec::new();
    let mut cell = String::new();
    let mut chars = inner.chars();
    while let Some(c) = chars.next() {
        match c {
            '\\' => {
                if let Some(n) = chars.next() {
                    cell.push(n);
                }
            }
            '|' => cells.push(std::mem::take(&mut cell).trim().to_string()),
            c => cell.push(c),
        }
    }
    cells.push(cell.trim().to_string());
    cells
}

#[test]
fn markdown_reads_back_as_tables_with_the_json_s_figures() {
    let walk = fixture("walk.gltf");
    let o = run(&["inspect", "--format", "md", &walk]);
    assert_eq!(code(&o), 0);
    let text = stdout(&o);
    assert!(text.starts_with("### "), "{text}");
    let tables: Vec<Vec<Vec<String>>> = text
        .split("\n\n")
        .filter(|b| b.starts_with('|'))
        .map(|b| b.lines().map(md_cells).collect())
        .collect();
    assert_eq!(tables.len(), 2, "channels and animations:\n{text}");
    let channels = &tables[0];
    let header = &channels[0];
    assert!(
        channels[1].iter().all(|c| c.starts_with("---")),
        "separator row"
    );
    assert_eq!(channels.len(), 2 + 5);
    for r in channels {
        assert_eq!(r.len(), header.len(), "{r:?}");
    }
    let fps = header.iter().position(|h| h == "MIN FPS").unwrap();
    let target = header.iter().position(|h| h == "TARGET").unwrap();
    let v = json(&[&walk]);
    for (row, c) in channels[2..]
        .iter()
        .zip(v["files"][0]["channels"].as_array().unwrap())
    {
        assert_eq!(row[fps], c["bake"]["min_fps"].to_string());
        assert_eq!(row[target], c["node_name"].as_str().unwrap());
    }
    let clips = &tables[1];
    assert_eq!(clips[0][0], "ANIMATION");
    assert_eq!(clips[2][0], "walk");
    assert_eq!(clips[2][1], "2.5");
    assert!(
        text.contains("**Checked:**\n\n- no gates set\n- 1 translation channel"),
        "{text}"
    );
}

fn copy(from: &Path, to: &Path) {
    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
    std::fs::copy(from, to).unwrap();
}

#[test]
fn a_folder_is_walked_like_bake_walks_it() {
    let dir = tempfile::tempdir().unwrap();
    let fx = common::fixtures_dir();
    copy(&fx.join("walk.gltf"), &dir.path().join("chars/walk.gltf"));
    copy(&fx.join("walk.bin"), &dir.path().join("chars/walk.bin"));
    copy(&fx.join("cubic.gltf"), &dir.path().join("cubic.gltf"));
    copy(
        &fx.join("cubic.gltf"),
        &dir.path().join(".hidden/cubic.gltf"),
    );
    std::fs::write(dir.path().join("notes.txt"), "not an asset").unwrap();
    let d = dir.path().to_str().unwrap();
    let v = json(&[d]);
    let files: Vec<String> = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["file"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(
        files,
        vec![
            dir.path().join("chars/walk.gltf").display().to_string(),
            dir.path().join("cubic.gltf").display().to_string(),
        ],
        "sorted, hidden folders and other files skipped"
    );
    assert_eq!(v["summary"]["files"], 2);
    // The table: a report per file and the totals.
    let o = run(&["inspect", d]);
    assert_eq!(code(&o), 0);
    let text = stdout(&o);
    assert_eq!(text.lines().filter(|l| l.starts_with("== ")).count(), 2);
    assert!(
        text.contains("2 files (0 unreadable); no gates set; 4 channels over"),
        "{text}"
    );
    // The review page of the folder, on stdout: both files' channels.
    let o = run(&["plot", d, "--html", "-"]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
    let html = stdout(&o);
    let doc = parse_html(&html);
    assert_eq!(
        doc.descendants()
            .filter(|n| n.has_tag_name("section"))
            .count(),
        10
    );
    assert_eq!(
        doc.descendants().filter(|n| n.has_tag_name("h2")).count(),
        2
    );
    assert!(!Path::new("-").exists(), "`-` is stdout, not a file");
}

#[test]
fn a_folder_with_a_broken_file_is_drawn_and_the_file_reported() {
    // As `bake` and `inspect` do: the unreadable file is an error line and exit 2, the rest
    // is still drawn, and the page names what it leaves out.
    let dir = tempfile::tempdir().unwrap();
    let fx = common::fixtures_dir();
    copy(&fx.join("walk.gltf"), &dir.path().join("walk.gltf"));
    copy(&fx.join("walk.bin"), &dir.path().join("walk.bin"));
    std::fs::write(dir.path().join("broken.gltf"), "{ not json").unwrap();
    let d = dir.path().to_str().unwrap();
    let page = dir.path().join("review.html");
    let o = run(&["plot", d, "--html", page.to_str().unwrap()]);
    assert_eq!(code(&o), 2);
    let stderr = String::from_utf8_lossy(&o.stderr);
    let broken = dir.path().join("broken.gltf").display().to_string();
    assert_eq!(
        stderr.lines().filter(|l| l.starts_with("error: ")).count(),
        1,
        "{stderr}"
    );
    assert!(stderr.contains(&format!("error: {broken}: ")), "{stderr}");
    let html = std::fs::read_to_string(&page).expect("the page is written");
    let doc = parse_html(&html);
    let listed: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("ul") && n.attribute("class") == Some("not-drawn"))
        .flat_map(|n| n.children().filter(|c| c.has_tag_name("li")))
        .map(|li| li.text().unwrap_or_default().to_string())
        .collect();
    assert_eq!(listed.len(), 1, "{listed:?}");
    assert!(listed[0].starts_with(&format!("{broken}: ")), "{listed:?}");
    // walk.gltf's 5 channels are all there.
    let charts = doc
        .descendants()
        .filter(|n| n.has_tag_name("section") && n.attribute("class") == Some("channel"))
        .count();
    assert_eq!(charts, 5);
    // Nothing readable: no page, exit 2.
    std::fs::remove_file(dir.path().join("walk.gltf")).unwrap();
    std::fs::remove_file(&page).unwrap();
    let o = run(&["plot", d, "--html", page.to_str().unwrap()]);
    assert_eq!(code(&o), 2);
    assert!(!page.exists(), "no page when nothing can be drawn");
}

#[test]
fn a_reader_that_stops_early_is_not_an_error() {
    // `plot --html - | head`: the closed pipe ends the write quietly, as `inspect`'s does.
    use std::io::Read;
    use std::process::Stdio;
    let mut child = Command::new(common::bin())
        .args(["plot", &fixture("walk.gltf"), "--html", "-"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run gltf-resample");
    let mut first = [0u8; 16];
    child
        .stdout
        .take()
        .expect("stdout")
        .read_exact(&mut first)
        .expect("the page starts");
    // The read end is dropped here, before the page (155 kB, more than a pipe holds) is
    // all written.
    let o = child.wait_with_output().expect("wait");
    assert_eq!(&first, b"<!DOCTYPE html>\n");
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn parse_html(html: &str) -> roxmltree::Document<'_> {
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    roxmltree::Document::parse_with_options(html, opts).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_review_page_has_its_options_contents_marks_and_size() {
    let walk = fixture("walk.gltf");
    let o = run(&[
        "plot", &walk, "--html", "-", "--size", "500x200", "--fps", "24",
    ]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
    let html = stdout(&o);
    let doc = parse_html(&html);
    let svg_ns = "http://www.w3.org/2000/svg";
    // The options in the header.
    let header = doc
        .descendants()
        .find(|n| n.has_tag_name("header"))
        .unwrap();
    let options: Vec<(String, String)> = header
        .descendants()
        .filter(|n| n.has_tag_name("tr"))
        .map(|tr| {
            let text = |tag: &str| {
                tr.children()
                    .find(|c| c.has_tag_name(tag))
                    .and_then(|c| c.text())
                    .unwrap_or("")
                    .to_string()
            };
            (text("th"), text("td"))
        })
        .collect();
    assert!(
        options.contains(&("fps".into(), "24".into())),
        "{options:?}"
    );
    assert!(options.contains(&("ends".into(), "reflect".into())));
    // The contents: one link per chart, to its section, with its worst figure.
    let v = json(&[&walk, "--fps", "24"]);
    let channels = v["files"][0]["channels"].as_array().unwrap();
    let nav = doc.descendants().find(|n| n.has_tag_name("nav")).unwrap();
    let links: Vec<_> = nav.descendants().filter(|n| n.has_tag_name("a")).collect();
    assert_eq!(links.len(), channels.len());
    let sections: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("section"))
        .collect();
    for (i, (a, c)) in links.iter().zip(channels).enumerate() {
        let href = a.attribute("href").unwrap();
        assert_eq!(href, format!("#channel-{i}"));
        let target = sections
            .iter()
            .find(|s| s.attribute("id") == Some(&href[1..]))
            .expect("the link's target");
        assert_eq!(target.attribute("title"), a.text());
        let row = a.ancestors().find(|n| n.has_tag_name("tr")).unwrap();
        let figure = row
            .children()
            .filter(|n| n.has_tag_name("td"))
            .nth(1)
            .unwrap();
        let min_fps = c["bake"]["min_fps"].to_string();
        assert!(
            figure
                .text()
                .unwrap()
                .contains(&format!("needs {min_fps} fps")),
            "{:?}",
            figure.text()
        );
        // Over the tolerance: the contents line and the chart's two cells are marked.
        let over = c["over_tolerance"] == true;
        assert_eq!(row.attribute("class") == Some("over"), over, "{c}");
        let marked: Vec<&str> = target
            .descendants()
            .filter(|n| n.has_tag_name("td") && n.attribute("class") == Some("over"))
            .filter_map(|td| td.prev_sibling_element().and_then(|th| th.text()))
            .collect();
        if over {
            assert_eq!(marked, vec!["BAKE ERR u", "MIN FPS"]);
        } else {
            assert!(marked.is_empty(), "{marked:?}");
        }
        // The chart: at the asked size, its worst bake error's time marked.
        let svg = target
            .descendants()
            .find(|n| n.has_tag_name((svg_ns, "svg")))
            .unwrap();
        assert_eq!(svg.attribute("width"), Some("500.00"));
        let marker = svg
            .descendants()
            .find(|n| n.attribute("class") == Some("marker"))
            .expect("a marker");
        let t: f64 = marker.attribute("data-time").unwrap().parse().unwrap();
        let at = c["bake"]["at_time"].as_f64().unwrap();
        assert!((t - at).abs() < 1e-12, "{t} vs {at}");
        assert!(marker
            .descendants()
            .any(|n| n.has_tag_name((svg_ns, "line"))));
    }
    // A legend closes the page.
    assert!(doc
        .descendants()
        .any(|n| n.has_tag_name("dt") && n.text() == Some("MIN FPS")));
}

#[test]
fn plot_o_dash_writes_the_svg_to_stdout() {
    let o = run(&[
        "plot",
        &fixture("walk.gltf"),
        "-o",
        "-",
        "--channel",
        "mid/rotation",
    ]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
    let text = stdout(&o);
    assert!(text.starts_with("<svg"), "{text}");
    roxmltree::Document::parse(&text).unwrap();
}

#[test]
fn a_cyclic_clip_shows_its_seams_and_max_seam_gates_them() {
    let cubic = fixture("cubic.gltf");
    let v = json(&[&cubic]);
    let f = &v["files"][0];
    assert_eq!(f["clips"][0]["name"], "cubic");
    assert_eq!(
        f["clips"][0]["cyclic"], true,
        "its scale and rotation end where they start"
    );
    assert_eq!(f["seams_shown"], true);
    let smooth_t = f["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["node_name"] == "smooth" && c["path"] == "translation")
        .unwrap();
    let jump = smooth_t["seam"]["value_jump"].as_f64().unwrap();
    assert!((jump - 1.118).abs() < 1e-3, "{jump}");
    let o = run(&["inspect", &cubic, "--width", "0"]);
    let text = stdout(&o);
    assert!(text.lines().nth(1).unwrap().contains("SEAM u"), "{text}");
    // Not cyclic, not --ends loop: no seam columns; --ends loop shows them.
    let walk = fixture("walk.gltf");
    let text = stdout(&run(&["inspect", &walk, "--width", "0"]));
    assert!(!text.contains("SEAM u"), "{text}");
    let text = stdout(&run(&["inspect", &walk, "--width", "0", "--ends", "loop"]));
    assert!(text.contains("SEAM u"), "{text}");
    // The gate: exit 1, the row marked, the summary says it.
    let o = run(&[
        "inspect",
        &cubic,
        "--max-seam",
        "translation=1",
        "--width",
        "0",
    ]);
    assert_eq!(code(&o), 1);
    let text = stdout(&o);
    let marked: Vec<&str> = text
        .lines()
        .filter(|l| l.contains("EXCEEDS seam"))
        .collect();
    assert_eq!(marked.len(), 1, "only the 1.118 translation seam:\n{text}");
    assert!(text.contains("\n1 channel exceeds the gates\n"), "{text}");
    let o = run(&["inspect", &cubic, "--max-seam", "translation=2"]);
    assert_eq!(code(&o), 0);
}

#[test]
fn the_table_fits_the_width_and_json_keeps_names_whole() {
    let Some(corpus) = common::corpus_dir() else {
        common::skip_note("the shared corpus is not here");
        return;
    };
    let f = corpus.join("BlenderIO_24_animation_pointer.gltf");
    let f = f.to_str().unwrap();
    let wide = stdout(&run(&["inspect", f, "--width", "0"]));
    let widest = wide
        .lines()
        .skip(1)
        .take_while(|l| !l.is_empty())
        .map(|l| l.chars().count())
        .max()
        .unwrap();
    assert!(widest > 100, "the natural table is {widest} wide");
    let text = stdout(&run(&["inspect", f, "--width", "100"]));
    let table: Vec<&str> = text.lines().skip(1).take_while(|l| !l.is_empty()).collect();
    for l in &table {
        assert!(l.chars().count() <= 100, "{} > 100: {l}", l.chars().count());
    }
    assert!(
        table.iter().any(|l| l.contains('…')),
        "names shortened:\n{text}"
    );
    let v = json(&[f]);
    let whole = v["files"][0]["channels"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|c| c["pointer"].as_str())
        .map(|p| p.chars().count())
        .max()
        .unwrap();
    assert!(whole > 20, "pointers whole in JSON");
}

#[test]
fn explain_says_what_every_column_means() {
    let o = run(&["inspect", "--explain"]);
    assert_eq!(code(&o), 0);
    let text = stdout(&o);
    let header = stdout(&run(&["inspect", &fixture("cubic.gltf"), "--width", "0"]))
        .lines()
        .nth(1)
        .unwrap()
        .to_string();
    for col in header.split("  ").map(str::trim).filter(|c| !c.is_empty()) {
        assert!(
            text.lines().any(|l| l.trim_start().starts_with(col)),
            "{col} not explained:\n{text}"
        );
    }
}

/// Each animation's bytes by the `gltf` crate: the accessors its samplers use, once each, at
/// `count ×` the crate's element size (indexed by animation).
fn oracle_bytes_each(path: &Path) -> Vec<u64> {
    let bytes = std::fs::read(path).expect("read");
    let g = gltf::Gltf::from_slice_without_validation(&bytes).expect("gltf parses");
    let accessors: Vec<_> = g.accessors().collect();
    g.animations()
        .map(|a| {
            let used: std::collections::BTreeSet<usize> = a
                .samplers()
                .flat_map(|s| [s.input().index(), s.output().index()])
                .collect();
            used.iter()
                .map(|&i| (accessors[i].count() * accessors[i].size()) as u64)
                .sum()
        })
        .collect()
}

/// The animation rows' BYTES and BAKED BYTES are what `bake` reports and writes: per
/// animation, the input's and the baked output's accessors counted by an independent reader,
/// and over a file the same total as `bake`'s `animation_bytes_in`/`_out` where no accessor
/// is shared between animations.
#[test]
fn each_animation_s_bytes_before_and_after_are_what_bake_writes() {
    let dir = tempfile::tempdir().unwrap();
    let mut checked = 0;
    for input in common::bake_inputs() {
        let text = std::fs::read(&input).unwrap();
        // The gltf crate cannot represent KHR_animation_pointer channels.
        if text.windows(9).any(|w| w == b"\"pointer\"") {
            continue;
        }
        let args: &[&str] = if input.ends_with("Fox.gltf") {
            &["--fps", "source"]
        } else {
            &[]
        };
        let output = dir.path().join("out.glb");
        let mut bake = vec!["bake", input.to_str().unwrap(), "-o"];
        bake.extend([output.to_str().unwrap(), "--json"]);
        bake.extend_from_slice(args);
        let o = run(&bake);
        assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
        let line: Value = serde_json::from_str(stdout(&o).lines().next().unwrap()).unwrap();
        let mut a = vec![input.to_str().unwrap()];
        a.extend_from_slice(args);
        let v = json(&a);
        let (before, after) = (oracle_bytes_each(&input), oracle_bytes_each(&output));
        let clips = v["files"][0]["clips"].as_array().unwrap();
        let what = input.display();
        for c in clips {
            let i = c["animation"].as_u64().unwrap() as usize;
            assert_eq!(
                c["bytes_in"].as_u64(),
                before.get(i).copied(),
                "{what} #{i}"
            );
            assert_eq!(
                c["bytes_out"].as_u64(),
                after.get(i).copied(),
                "{what} #{i}"
            );
        }
        if clips.len() == before.len() && before.iter().sum::<u64>() == line["animation_bytes_in"] {
            let sum = |k: &str| clips.iter().map(|c| c[k].as_u64().unwrap()).sum::<u64>();
            assert_eq!(sum("bytes_in"), line["animation_bytes_in"], "{what}");
            assert_eq!(sum("bytes_out"), line["animation_bytes_out"], "{what}");
        }
        checked += 1;
    }
    assert!(checked >= 4, "{checked} files checked");
    // The table shows them in kB, beside the other animation figures.
    let text = stdout(&run(&["inspect", &fixture("walk.gltf"), "--width", "0"]));
    let header = text
        .lines()
        .find(|l| l.starts_with("ANIMATION"))
        .unwrap_or_else(|| panic!("{text}"));
    assert!(header.ends_with("BYTES  BAKED BYTES"), "{header}");
}

/// The bake error does not always fall as the rate rises: where a channel is over its
/// tolerance at --fps but a lower rate is within it, the row says so instead of "needs".
#[test]
fn a_channel_within_at_a_lower_rate_is_flagged_over_at_the_rate_measured() {
    let Some(corpus) = common::corpus_dir() else {
        common::skip_note("the shared corpus is not here");
        return;
    };
    let fox = corpus.join("Fox.gltf");
    let v = json(&[fox.to_str().unwrap()]);
    let odd: Vec<&Value> = v["files"][0]["channels"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["over_tolerance"] == true && c["bake"]["min_fps"].as_u64() <= Some(30))
        .collect();
    assert!(
        !odd.is_empty(),
        "Fox has such a channel (Survey / b_Neck_04)"
    );
    let text = stdout(&run(&["inspect", fox.to_str().unwrap(), "--width", "0"]));
    for c in odd {
        let flag = format!("over at 30 fps ({} fps is within)", c["bake"]["min_fps"]);
        let node = c["node_name"].as_str().unwrap();
        assert!(
            text.lines().any(|l| l.contains(node) && l.contains(&flag)),
            "{node}: {flag}\n{text}"
        );
    }
}

/// Every line of the table report fits the width asked for: the rows, the animation rows,
/// the header line and the summary (wrapped), on the widest corpus file at 80 and 120.
#[test]
fn every_line_fits_80_and_120_columns() {
    let Some(corpus) = common::corpus_dir() else {
        common::skip_note("the shared corpus is not here");
        return;
    };
    for name in [
        "BlenderIO_24_animation_pointer.gltf",
        "Fox.gltf",
        "InterpolationTest.gltf",
    ] {
        let f = corpus.join(name);
        for w in [80, 120] {
            let o = run(&["inspect", f.to_str().unwrap(), "--width", &w.to_string()]);
            let text = stdout(&o);
            for l in text.lines() {
                // A single word longer than the line (a long pointer) may stand alone.
                let one_word = !l.trim().contains(' ');
                assert!(
                    l.chars().count() <= w || one_word,
                    "{name} at {w}: {} columns: {l}",
                    l.chars().count()
                );
            }
        }
    }
}
