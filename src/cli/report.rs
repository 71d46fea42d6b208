//! How a bake run is reported as it goes: the progress bar on a terminal, each file's
//! warnings, timings and status line on stderr (or its JSON line on stdout), and the closing
//! summary (a text line, or the JSON summary object).

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::time::Duration;

use gltf_resample::batch::{Freshness, Outcome, Summary};
use gltf_resample::process::human_bytes;
use indicatif::{ProgressBar, ProgressStyle};

use super::args::BakeArgs;

/// The progress bar of a run of `planned` files: drawn on a terminal's stderr when more than
/// one file is planned and neither `--quiet` nor `--json` is given, hidden otherwise.
pub fn progress_bar(args: &BakeArgs, planned: usize) -> ProgressBar {
    let show_bar = !args.quiet && !args.json && std::io::stderr().is_terminal() && planned > 1;
    if show_bar {
        let b = ProgressBar::new(planned as u64);
        if let Ok(style) =
            ProgressStyle::with_template("{bar:30} {pos}/{len} files {elapsed} {wide_msg}")
        {
            b.set_style(style);
        }
        b
    } else {
        ProgressBar::hidden()
    }
}

/// Prints outcomes as they arrive: text lines on stderr, or JSON Lines on stdout.
pub struct Reporter<'a> {
    /// The flags that choose what is printed.
    pub args: &'a BakeArgs,
    /// The progress bar, hidden when not shown.
    pub bar: &'a ProgressBar,
}

impl Reporter<'_> {
    /// Print a line to stderr without tearing the progress bar.
    fn err_line(&self, line: &str) {
        if self.bar.is_hidden() {
            let _ = writeln!(std::io::stderr(), "{line}");
        } else {
            self.bar.println(line);
        }
    }

    /// One finished file: its warnings, timings and errors on stderr, then its JSON line, or
    /// its status line (missing, stale, up to date, or the bake summary).
    pub fn file(&self, o: &Outcome) {
        self.bar.inc(1);
        let input = o.job.input.display();
        match &o.result {
            Ok(r) => {
                for w in &r.warnings {
                    self.err_line(&format!("warning: {input}: {w}"));
                }
                if self.args.timings {
                    let t = &r.timings;
                    self.err_line(&format!(
                        "timings: {input}: read {}, decode {}, bake {}, encode {}, write {}",
                        ms(t.read),
                        ms(t.decode),
                        ms(t.bake),
                        ms(t.encode),
                        ms(t.write)
                    ));
                }
            }
            Err(e) => self.err_line(&format!("error: {e}")),
        }
        if self.args.json {
            let _ = writeln!(std::io::stdout().lock(), "{}", o.to_json());
            return;
        }
        match &o.freshness {
            Some(Freshness::Missing(p)) => {
                self.err_line(&format!("missing: {}", join_paths(p)));
            }
            Some(Freshness::Stale(p)) => self.err_line(&format!("stale: {}", join_paths(p))),
            Some(Freshness::UpToDate) if !self.args.quiet => {
                self.err_line(&format!("up to date: {}", o.job.output.display()));
            }
            _ => {
                if let (Ok(r), false) = (&o.result, self.args.quiet) {
                    self.err_line(&r.summary());
                }
            }
        }
    }

    /// The run's summary: a JSON object, or with more than one file planned a text line.
    pub fn summary(&self, s: &Summary, planned: usize) {
        if self.args.json {
            let mut v = serde_json::json!({
                "schema_version": gltf_resample::batch::SCHEMA_VERSION,
                "summary": true,
                "files": s.files,
                "planned": planned,
                "failed": s.failed,
                "not_up_to_date": s.not_fresh,
                "channels": s.channels,
                "keys": s.keys,
                "samples": s.samples,
                "bytes_in": s.bytes_in,
                "bytes_out": s.bytes_out,
                "animation_bytes_in": s.animation_bytes_in,
                "animation_bytes_out": s.animation_bytes_out,
                "seconds": s.elapsed.as_secs_f64(),
            });
            if let (Some(k), Some(m)) = (s.samples_kept, v.as_object_mut()) {
                m.insert("samples_kept".into(), serde_json::json!(k));
            }
            let _ = writeln!(std::io::stdout().lock(), "{v}");
            return;
        }
        if self.args.quiet || planned <= 1 {
            return;
        }
        let failed = if s.failed > 0 {
            format!(" ({} failed)", s.failed)
        } else {
            String::new()
        };
        let skipped = planned.saturating_sub(s.files);
        let skipped = if skipped > 0 {
            format!(" ({skipped} not started)")
        } else {
            String::new()
        };
        let kept = s
            .samples_kept
            .map(|k| format!(", {k} kept by --reduce"))
            .unwrap_or_default();
        self.err_line(&format!(
            "{} files{failed}{skipped}, {} channels, {} keys -> {} samples{kept}, {} -> {} \
             (animation data {} -> {}), {:.2} s",
            s.files,
            s.channels,
            s.keys,
            s.samples,
            human_bytes(s.bytes_in),
            human_bytes(s.bytes_out),
            human_bytes(s.animation_bytes_in),
            human_bytes(s.animation_bytes_out),
            s.elapsed.as_secs_f64()
        ));
    }
}

fn join_paths(p: &[PathBuf]) -> String {
    p.iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

fn ms(d: Duration) -> String {
    format!("{:.1} ms", d.as_secs_f64() * 1000.0)
}
