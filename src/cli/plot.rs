//! `gltf-resample plot`: one channel's SVG or the HTML review page of every channel of the
//! files and folders given (walked as `bake` walks them; a file that cannot be read is
//! reported and left out), drawn by the library and written atomically, or to stdout for
//! `-`; the `--size` flag's parsing.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use gltf_resample::error::{Code, Error};
use gltf_resample::io::write::{write_atomic, Content, Encoded};
use gltf_resample::plot::{plot_file, plot_files, PlotKind, PlotOptions};

use super::args::PlotArgs;
use super::inspect::{inspect_options, is_stdout, walk};
use super::{print_error, EXIT_ERROR};

/// `--size WIDTHxHEIGHT` (`x` or `X`), each side 64 to 10000 pixels.
fn parse_size(s: &str) -> Result<(u32, u32), Error> {
    let bad = || {
        Error::usage(
            Code::InvalidOption,
            format!("--size {s}: expected WIDTHxHEIGHT, e.g. 900x360"),
        )
    };
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (u32, u32) = (
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    );
    if !(64..=10_000).contains(&w) || !(64..=10_000).contains(&h) {
        return Err(Error::usage(
            Code::InvalidOption,
            format!("--size {s}: each side must be 64..10000 pixels"),
        ));
    }
    Ok((w, h))
}

/// `plot`: one SVG or one HTML page, written atomically, or to stdout for `-`.
pub fn plot_command(args: &PlotArgs) -> Result<ExitCode, Error> {
    let opts = inspect_options(&args.curve, &args.tolerance)?;
    let filter = args.filter.filter();
    let mut options = PlotOptions::default()
        .with_inspect(opts)
        .with_filter(filter);
    let (text, out, failed) = match (&args.output, &args.html) {
        (Some(o), _) => {
            if args.filter.channel.is_none() {
                return Err(Error::usage(
                    Code::MissingOption,
                    "an SVG shows one channel: give --channel SELECTOR (or use --html)",
                ));
            }
            let (width, height) = parse_size(args.size.as_deref().unwrap_or("900x360"))?;
            let file = match args.inputs.as_slice() {
                [one] => one,
                _ => {
                    return Err(Error::usage(
                        Code::OptionConflict,
                        "-o draws one channel of one file; use --html for several files",
                    ))
                }
            };
            options = options.with_kind(PlotKind::Svg(width, height));
            (plot_file(file, &options)?, o, false)
        }
        (None, Some(h)) => {
            if let Some(size) = &args.size {
                options = options.with_size(parse_size(size)?);
            }
            // Every file found is drawn or reported, as `bake` and `inspect` do: an
            // unreadable one (or a PATH that cannot be walked) is an error line, the page
            // holds the rest and names it, and the exit code is 2.
            let mut files = Vec::new();
            let mut errors = Vec::new();
            for found in walk(&args.inputs, None) {
                match found {
                    Ok(f) => files.push(f),
                    Err((path, e)) => errors.push(e.in_file(&path)),
                }
            }
            if files.is_empty() && errors.is_empty() {
                return Err(Error::usage(
                    Code::NoInput,
                    "no .gltf or .glb file found in the PATHs given",
                ));
            }
            let review = plot_files(&files, &options.with_kind(PlotKind::Html));
            errors.extend(review.errors);
            for e in &errors {
                print_error(e);
            }
            match review.page {
                Some(page) => (page, h, !errors.is_empty()),
                None => return Ok(ExitCode::from(EXIT_ERROR)),
            }
        }
        (None, None) => {
            return Err(Error::usage(
                Code::MissingOption,
                "give -o OUT.svg or --html OUT.html",
            ))
        }
    };
    let done = if failed {
        ExitCode::from(EXIT_ERROR)
    } else {
        ExitCode::SUCCESS
    };
    if is_stdout(out) {
        let mut stdout = std::io::stdout().lock();
        return match stdout
            .write_all(text.as_bytes())
            .and_then(|()| stdout.flush())
        {
            // A reader that stops early (`| head`) is not an error of ours.
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(done),
            Err(e) => Err(Error::io(Path::new("-"), &e)),
            Ok(()) => Ok(done),
        };
    }
    let encoded = Encoded {
        files: vec![(out.clone(), Content::from(text.into_bytes()))],
        warnings: Vec::new(),
    };
    write_atomic(&encoded)?;
    Ok(done)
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
                e.ends_with("expected WIDTHxHEIGHT, e.g. 900x360 [INVALID_OPTION]"),
                "{bad}: {e}"
            );
        }
        for small in ["63x360", "900x10001"] {
            let e = parse_size(small).unwrap_err().to_string();
            assert!(
                e.ends_with("each side must be 64..10000 pixels [INVALID_OPTION]"),
                "{small}: {e}"
            );
        }
    }
}
