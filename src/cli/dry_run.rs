//! `bake --dry-run`: what each planned job would write, as text lines or JSON Lines on
//! stdout, without reading the inputs. A `.gltf` output's `.bin` is named here by the
//! writer's rule (the output's stem + `.bin`), since whether it is written at all depends on
//! the asset.

use std::io::Write;
use std::path::PathBuf;

use gltf_resample::batch::Job;
use gltf_resample::OutputFormat;

/// Prints one line per job: `IN -> OUT` (with the `.bin` it may add), or with `json` one
/// object per job with `"status": "would-write"`.
pub fn list(jobs: &[Job], json: bool) {
    let mut out = std::io::stdout().lock();
    for j in jobs {
        let bin = dry_run_bin(j);
        let line = if json {
            let mut v = serde_json::json!({"input": j.input, "output": j.output,
                                           "status": "would-write"});
            if let (Some((bin, sure)), Some(m)) = (&bin, v.as_object_mut()) {
                let key = if *sure { "bin" } else { "bin_if_external" };
                m.insert(key.into(), serde_json::json!(bin));
            }
            v.to_string()
        } else {
            let extra = match &bin {
                Some((b, true)) => format!(" + {}", b.display()),
                Some((b, false)) => format!(" (+ {} if its buffers are external)", b.display()),
                None => String::new(),
            };
            format!("{} -> {}{extra}", j.input.display(), j.output.display())
        };
        let _ = writeln!(out, "{line}");
    }
}

/// The `.bin` a job's `.gltf` output would get, without reading the input: `(path, true)`
/// with `--format gltf` (written whenever the asset has any binary data), `(path, false)` when
/// a `.gltf` input keeps its format (written only if its buffers are external, which only
/// reading it would tell), `None` for GLB and embedded outputs.
fn dry_run_bin(j: &Job) -> Option<(PathBuf, bool)> {
    let stem = j.output.file_stem()?.to_str()?;
    let bin = j.output.with_file_name(format!("{stem}.bin"));
    match j.format {
        Some(OutputFormat::Gltf) => Some((bin, true)),
        Some(_) => None,
        None if OutputFormat::from_path(&j.input, false).ok() == Some(OutputFormat::Gltf) => {
            Some((bin, false))
        }
        None => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn job(input: &str, output: &str, format: Option<OutputFormat>) -> Job {
        Job {
            input: input.into(),
            output: output.into(),
            format,
            in_place: false,
        }
    }

    #[test]
    fn the_bin_is_certain_with_format_gltf_and_possible_when_a_gltf_keeps_its_format() {
        let bin = |j: &Job| dry_run_bin(j).map(|(p, sure)| (p.display().to_string(), sure));
        let gltf = Some(OutputFormat::Gltf);
        assert_eq!(
            bin(&job("a.glb", "o/a.gltf", gltf)),
            Some(("o/a.bin".into(), true))
        );
        assert_eq!(
            bin(&job("a.gltf", "o/a.gltf", None)),
            Some(("o/a.bin".into(), false))
        );
        assert_eq!(
            bin(&job("a.GLTF", "o/a.GLTF", None)),
            Some(("o/a.bin".into(), false))
        );
        assert_eq!(bin(&job("a.glb", "o/a.glb", None)), None);
        assert_eq!(
            bin(&job("a.gltf", "o/a.gltf", Some(OutputFormat::Embedded))),
            None
        );
        assert_eq!(
            bin(&job("a.gltf", "o/a.glb", Some(OutputFormat::Glb))),
            None
        );
    }
}
