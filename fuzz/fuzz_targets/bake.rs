//! Fuzz target `bake`: bytes → loader → tracks → bake → writer (GLB and .gltf), all in memory.
//!
//! Every input must end in `Ok` or a placed `Error`; a panic, a hang or a huge allocation is a
//! finding. The first byte picks the bake options (ends, overshoot, rotation, linear mode, fps)
//! and whether the bytes are named `.glb` or `.gltf`; the rest is the file. Nothing is written
//! to disk: `encode` builds the output in memory and `write_atomic` is never called. The asset
//! sits in a private temporary folder (holding a copy of the fixtures' `.bin` buffers so that
//! external-buffer seeds get past the loader), so relative URIs resolve there.
#![no_main]

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use gltf_resample::grid::MAX_SOURCE_FPS;
use gltf_resample::io::animation::read_animations;
use gltf_resample::io::source::parse_asset;
use gltf_resample::io::write::{encode, OutputFormat};
use gltf_resample::{bake, BakeOptions, Ends, Fps, LinearMode, Overshoot, RotationMode};
use libfuzzer_sys::fuzz_target;

/// Grids larger than this are legal (the library's limit is 10^8 samples) but would only make
/// the fuzzer slow; such inputs stop after the loader.
const MAX_FUZZ_GRID: f64 = 200_000.0;

/// The private folder the fuzzed asset "lives" in, created once per process.
fn asset_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("gltf-resample-fuzz-{}", std::process::id()));
        let _ = std::fs::create_dir_all(&dir);
        let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures");
        for (from, to) in [("walk.bin", "walk.bin"), ("bad/base.bin", "base.bin")] {
            let _ = std::fs::copy(fixtures.join(from), dir.join(to));
        }
        dir
    })
}

/// Bake options from one byte: 2 bits ends, 1 overshoot, 1 rotation, 1 linear, 2 fps, 1 name.
fn options(b: u8) -> BakeOptions {
    let mut o = BakeOptions::default();
    o.spline.ends = match b & 3 {
        0 => Ends::Reflect,
        1 => Ends::Natural,
        2 => Ends::Zero,
        _ => Ends::Loop,
    };
    if b & 4 != 0 {
        o.spline.overshoot = Overshoot::Allow;
    }
    if b & 8 != 0 {
        o.spline.rotation = RotationMode::Componentwise;
    }
    if b & 16 != 0 {
        o.spline.linear = LinearMode::Keep;
    }
    o.fps = match (b >> 5) & 3 {
        0 => Fps::Rate(30.0),
        1 => Fps::Rate(1.0),
        2 => Fps::Source,
        _ => Fps::Rate(1000.0),
    };
    o
}

fuzz_target!(|data: &[u8]| {
    let Some((&first, rest)) = data.split_first() else {
        return;
    };
    let opts = options(first);
    let dir = asset_dir();
    let name = if first & 128 != 0 {
        "in.glb"
    } else {
        "in.gltf"
    };
    let Ok(asset) = parse_asset(&dir.join(name), rest.to_vec()) else {
        return;
    };
    let Ok((set, _warnings)) = read_animations(&asset) else {
        return;
    };
    // Skip (legal) huge grids: the limits are tested elsewhere, here they would only be slow.
    for anim in &set.animations {
        let (mut t0, mut t1) = (f64::INFINITY, f64::NEG_INFINITY);
        for t in &anim.tracks {
            if let (Some(a), Some(b)) = (t.times.first(), t.times.last()) {
                t0 = t0.min(*a);
                t1 = t1.max(*b);
            }
        }
        // --fps source may pick any rate up to MAX_SOURCE_FPS: bound it by that.
        let fps = match opts.fps {
            Fps::Rate(r) => r,
            Fps::Source => MAX_SOURCE_FPS,
        };
        if t1 >= t0 && (t1 - t0) * fps > MAX_FUZZ_GRID {
            return;
        }
    }
    let Ok(baked) = bake(&set, &opts) else {
        return;
    };
    for (out, format) in [
        ("out.glb", OutputFormat::Glb),
        ("out.gltf", OutputFormat::Gltf),
        ("out.gltf", OutputFormat::Embedded),
    ] {
        let _ = encode(&asset, &baked.animations, &dir.join(out), format);
    }
});
