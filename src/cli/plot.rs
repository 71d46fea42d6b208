//! `gltf-resample plot`: one channel's SVG or the HTML review page of every channel, drawn by
//! the library and written atomically; the `--size` flag's parsing.

use std::process::ExitCode;

use gltf_resample::io::write::{write_atomic, Content, Encoded};
use gltf_resample::plot::{plot_file, PlotKind, PlotOptions};
use gltf_resample::Error;

use super::args::PlotArgs;
use super::inspect::inspect_options;

/// `--size WIDTHxHEIGHT` (`x` or `X`), each side 64 to 10000 pixels.
fn parse_size(s: &str) -> Result<(u32, u32), Error> {
    let bad = || Error::usage(format!("--size {s}: expected WIDTHxHEIGHT, e.g. 900x360"));
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (u32, u32) = (
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    );
    if !(64..=10_000).contains(&w) || !(64..=10_000).contains(&h) {
        return Err(Error::usage(format!(
            "--size {s}: each side must be 64..10000 pixels"
        )));
    }
    Ok((w, h))
}

/// `plot`: one SVG or one HTML page, written atomically.
pub fn plot_command(args: &PlotArgs) -> Result<ExitCode, Error> {
    let opts = inspect_options(&args.curve, &args.tolerance)?;
    let filter = args.filter.filter();
    let (kind, out) = match (&args.output, &args.html) {
        (Some(o), _) => {
            if args.filter.channel.is_none() {
                return Err(Error::usage(
                    "an SVG shows one channel: give --channel SELECTOR (or use --html)",
                ));
            }
            let (width, height) = parse_size(&args.size)?;
            (PlotKind::Svg(width, height), o)
        }
        (None, Some(h)) => (PlotKind::Html, h),
        (None, None) => return Err(Error::usage("give -o OUT.svg or --html OUT.html")),
    };
    let options = PlotOptions::default()
        .with_inspect(opts)
        .with_filter(filter)
        .with_kind(kind);
    let text = plot_file(&args.file, &options)?;
    let encoded = Encoded {
        files: vec![(out.clone(), Content::from(text.into_bytes()))],
        warnings: Vec::new(),
    };
    write_atomic(&encoded)?;
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn size_is_width_x_height_within_the_limits() {
        assert_eq!(parse_size("900x360").ok(), Some((900, 360)));
        assert_eq!(parse_size(" 64 X 10000 ").ok(), Some((64, 10_000)));
        for bad in ["900", "x360", "900x", "ax360", "-900x360"] {
            let e = parse_size(bad).unwrap_err().to_string();
            assert!(
                e.ends_with("expected WIDTHxHEIGHT, e.g. 900x360"),
                "{bad}: {e}"
            );
        }
        for small in ["63x360", "900x10001"] {
            let e = parse_size(small).unwrap_err().to_string();
            assert!(
                e.ends_with("each side must be 64..10000 pixels"),
                "{small}: {e}"
            );
        }
    }
}
