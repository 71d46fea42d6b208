//! Pictures of animation channels for review: what the keys were, what an engine plays,
//! the smooth curve the bake follows, and the baked samples, per component.
//!
//! - [`channel_svg`] (in `svg.rs`) draws one channel as a standalone SVG.
//! - [`review_html`] (in `html.rs`) puts many channels on one self-contained page.
//! - [`euler`] turns rotations into continuous Euler angles, the way they are drawn.
//!
//! This file holds the chart's input, [`ChannelChart`], and turns it into plain series of
//! `(time, value)` points per component (for rotations: Euler angles in degrees), which
//! the SVG writer only has to place. Everything here is deterministic: the same chart
//! gives the same points, and the same bytes.
//!
//! ```no_run
//! use gltf_resample::plot::{channel_svg, ChannelChart};
//! # fn demo(track: &gltf_resample::Track,
//! #         smooth: &dyn gltf_resample::Curve,
//! #         source: &dyn gltf_resample::Curve,
//! #         times: &[f64], values: &[f32]) {
//! let chart = ChannelChart {
//!     title: "walk / Hips / rotation",
//!     track,
//!     smooth,
//!     source,
//!     baked_times: times,
//!     baked_values: values,
//! };
//! let svg: String = channel_svg(&chart, (800, 300));
//! # }
//! ```

pub mod euler;
mod file;
mod html;
mod svg;

pub use file::{plot_file, plot_files, PlotKind, PlotOptions, Review};
pub use html::{
    review_html, review_page, Figure, ReviewChannel, ReviewGroup, ReviewPage, HTML_CHART_SIZE,
};
pub use svg::{channel_svg, channel_svg_marked, Marker};

use crate::spline::Curve;
use crate::track::{Interpolation, TargetPath, Track};

/// One channel to draw: its name, its keys, and the three curves through them.
///
/// Every series is drawn per component of the track (`track.width` of them), except
/// rotations (`track.is_rotation()`), which are drawn as three continuous Euler angles in
/// degrees (see [`euler`]). Mismatched inputs (a curve of another width, fewer baked values
/// than times) draw what is there and never panic.
#[derive(Clone, Copy)]
pub struct ChannelChart<'a> {
    /// The channel's name, shown as the title, e.g. `walk / Hips / rotation`.
    pub title: &'a str,
    /// The source track: its keys are drawn as dots.
    pub track: &'a Track,
    /// The curve the bake writes: the smooth curve (what `spline::curve` builds), held in a
    /// pointer property's range (`spline::written_curve`).
    pub smooth: &'a dyn Curve,
    /// The source as an engine plays it: straight segments (slerp for rotations) for
    /// LINEAR, held keys for STEP, the stored Hermite for CUBICSPLINE.
    pub source: &'a dyn Curve,
    /// Times of the baked samples, seconds, ascending.
    pub baked_times: &'a [f64],
    /// Baked values, flat: `track.width` per sample, in the order of `baked_times`.
    pub baked_values: &'a [f32],
}

/// A point `[time, value]` of a series.
pub(crate) type Point = [f64; 2];

/// One drawn component (an axis, an Euler angle, a morph weight): its four series.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Component {
    /// Legend name: `x`, `y`, `z`, `w0`, ...
    pub label: String,
    /// The keys (finite ones only).
    pub keys: Vec<Point>,
    /// The source as played, densely sampled.
    pub source: Vec<Point>,
    /// The smooth curve, densely sampled.
    pub smooth: Vec<Point>,
    /// The baked samples.
    pub baked: Vec<Point>,
}

/// A chart's data, ready to be placed: per-component series and the ranges.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ChartData {
    /// The drawn components, in order.
    pub components: Vec<Component>,
    /// Time range `(t0, t1)` of the x axis, `t1 > t0`.
    pub time_range: (f64, f64),
    /// The y axis title: `degrees` for rotations.
    pub y_title: &'static str,
    /// Whether the values are Euler angles from a rotation.
    pub rotation: bool,
    /// The source interpolation, for the legend.
    pub interpolation: Interpolation,
    /// Number of keys in the track.
    pub key_count: usize,
    /// Number of baked samples drawn.
    pub baked_count: usize,
}

/// Most keys whose times are added to the dense sample times (so corners and steps are
/// drawn sharp); past it the dense grid alone is used.
const MAX_KEY_TIMES: usize = 20_000;

impl ChartData {
    /// Sample `chart` into series, with about `dense` evenly spaced points for the two
    /// curves (plus each key time, and a time just before it so STEP jumps stand upright).
    pub(crate) fn from_chart(chart: &ChannelChart<'_>, dense: usize) -> ChartData {
        let track = chart.track;
        let width = track.width;
        let rotation = track.is_rotation();
        let time_range = time_range(track, chart.baked_times);
        let times = dense_times(track, time_range, dense.clamp(2, 100_000));

        let smooth_rows = sample_rows(chart.smooth, &times);
        let source_rows = sample_rows(chart.source, &times);
        let key_rows: Vec<(f64, Option<&[f64]>)> = track
            .times
            .iter()
            .enumerate()
            .map(|(i, &t)| (t, key_value(track, i)))
            .collect();
        let baked_n = chart
            .baked_values
            .len()
            .checked_div(width)
            .map_or(0, |n| n.min(chart.baked_times.len()));
        let baked_rows: Vec<(f64, Vec<f64>)> = (0..baked_n)
            .filter_map(|i| {
                let t = *chart.baked_times.get(i)?;
                let v = chart.baked_values.get(i * width..(i + 1) * width)?;
                Some((t, v.iter().map(|&x| f64::from(x)).collect()))
            })
            .collect();

        let components = if rotation {
            rotation_components(&smooth_rows, &source_rows, &key_rows, &baked_rows)
        } else {
            (0..width)
                .map(|c| Component {
                    label: component_label(&track.path, width, c),
                    keys: column(key_rows.iter().map(|(t, v)| (*t, v.unwrap_or(&[]))), c),
                    source: column(source_rows.iter().map(|(t, v)| (*t, v.as_slice())), c),
                    smooth: column(smooth_rows.iter().map(|(t, v)| (*t, v.as_slice())), c),
                    baked: column(baked_rows.iter().map(|(t, v)| (*t, v.as_slice())), c),
                })
                .collect()
        };
        ChartData {
            components,
            time_range,
            y_title: y_title(&track.path, rotation),
            rotation,
            interpolation: track.interpolation,
            key_count: track.len(),
            baked_count: baked_rows.len(),
        }
    }
}

/// The y axis title for a target.
fn y_title(path: &TargetPath, rotation: bool) -> &'static str {
    if rotation {
        return "degrees";
    }
    match path {
        TargetPath::Translation => "translation",
        TargetPath::Scale => "scale",
        TargetPath::Weights => "weight",
        TargetPath::Rotation | TargetPath::Pointer(_) => "value",
    }
}

/// The legend name of component `c` of a `width`-wide track.
fn component_label(path: &TargetPath, width: usize, c: usize) -> String {
    const XYZW: [&str; 4] = ["x", "y", "z", "w"];
    match path {
        TargetPath::Weights => format!("w{c}"),
        _ if width == 1 => "value".to_string(),
        _ if width <= 4 => XYZW.get(c).map_or_else(|| c.to_string(), |s| s.to_string()),
        _ => c.to_string(),
    }
}

/// The x range: from the first to the last key or baked time. A single time `t` (one key)
/// gets a one-second window starting at `max(0, t - 0.5)` (or `t - 0.5` for negative `t`);
/// no finite time at all gives `(0, 1)`.
pub(crate) fn time_range(track: &Track, baked_times: &[f64]) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for &t in track.times.iter().chain(baked_times.iter()) {
        if t.is_finite() {
            lo = lo.min(t);
            hi = hi.max(t);
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if !span.is_finite() {
        return (0.0, 1.0);
    }
    if span <= 1e-9 * lo.abs().max(1.0) {
        let mut start = lo - 0.5;
        if start < 0.0 && lo >= 0.0 {
            start = 0.0;
        }
        return (start, start + 1.0);
    }
    (lo, hi)
}

/// Evenly spaced times over `range` (`n` of them), plus the key times inside it and, just
/// before each key, a time that shows a STEP jump upright; sorted, without duplicates.
fn dense_times(track: &Track, range: (f64, f64), n: usize) -> Vec<f64> {
    let (t0, t1) = range;
    let span = t1 - t0;
    let mut times: Vec<f64> = (0..n)
        .map(|i| {
            if i + 1 == n {
                t1
            } else {
                t0 + span * (i as f64) / ((n - 1) as f64)
            }
        })
        .collect();
    if track.len() <= MAX_KEY_TIMES {
        let eps = span * 1e-6;
        for &k in &track.times {
            if k.is_finite() && k >= t0 && k <= t1 {
                times.push(k);
                if k - eps > t0 {
                    times.push(k - eps);
                }
            }
        }
    }
    times.sort_by(f64::total_cmp);
    times.dedup();
    times
}

/// Each time with the curve's value there (`curve.width()` numbers).
fn sample_rows(curve: &dyn Curve, times: &[f64]) -> Vec<(f64, Vec<f64>)> {
    let w = curve.width();
    times
        .iter()
        .map(|&t| {
            let mut out = vec![f64::NAN; w];
            curve.sample_clamped(t, &mut out);
            (t, out)
        })
        .collect()
}

/// Key `i`'s value (the value element for CUBICSPLINE), if the track holds it.
fn key_value(track: &Track, i: usize) -> Option<&[f64]> {
    let w = track.width;
    let start = match track.interpolation {
        Interpolation::CubicSpline => i.checked_mul(3)?.checked_add(1)?.checked_mul(w)?,
        _ => i.checked_mul(w)?,
    };
    track.values.get(start..start.checked_add(w)?)
}

/// Component `c` of each row, keeping finite points only.
fn column<'r>(rows: impl Iterator<Item = (f64, &'r [f64])>, c: usize) -> Vec<Point> {
    rows.filter_map(|(t, v)| {
        let y = *v.get(c)?;
        (t.is_finite() && y.is_finite()).then_some([t, y])
    })
    .collect()
}

/// A row as a quaternion, if it has four components.
fn quat(v: &[f64]) -> Option<[f64; 4]> {
    match v.get(0..4)? {
        &[x, y, z, w] => Some([x, y, z, w]),
        _ => None,
    }
}

/// The Euler angles of a rotation's series: the smooth curve made continuous along its
/// dense samples; every other point (keys, source, baked) the equivalent triple nearest
/// the smooth curve at its time, so all four series share one unwrapping.
fn rotation_components(
    smooth_rows: &[(f64, Vec<f64>)],
    source_rows: &[(f64, Vec<f64>)],
    key_rows: &[(f64, Option<&[f64]>)],
    baked_rows: &[(f64, Vec<f64>)],
) -> Vec<Component> {
    let quats: Vec<[f64; 4]> = smooth_rows
        .iter()
        .map(|(_, v)| quat(v).unwrap_or([f64::NAN; 4]))
        .collect();
    let angles = euler::euler_xyz_continuous(&quats, None);
    // The reference: finite smooth samples, ascending in time.
    let reference: Vec<(f64, [f64; 3])> = smooth_rows
        .iter()
        .zip(angles.iter())
        .filter(|((t, _), a)| t.is_finite() && a.iter().all(|x| x.is_finite()))
        .map(|((t, _), a)| (*t, *a))
        .collect();

    let near = |t: f64, v: &[f64]| -> Option<[f64; 3]> {
        let q = quat(v)?;
        let e = match reference_at(&reference, t) {
            Some(h) => euler::quat_to_euler_xyz_near(q, h),
            None => euler::quat_to_euler_xyz(q),
        };
        Some(e)
    };
    let convert = |rows: &mut dyn Iterator<Item = (f64, &[f64])>| -> Vec<(f64, [f64; 3])> {
        rows.filter_map(|(t, v)| Some((t, near(t, v)?))).collect()
    };
    let keys = convert(&mut key_rows.iter().map(|(t, v)| (*t, v.unwrap_or(&[]))));
    let source = convert(&mut source_rows.iter().map(|(t, v)| (*t, v.as_slice())));
    let baked = convert(&mut baked_rows.iter().map(|(t, v)| (*t, v.as_slice())));
    let smooth: Vec<(f64, [f64; 3])> = smooth_rows
        .iter()
        .zip(angles.iter())
        .map(|((t, _), a)| (*t, *a))
        .collect();

    let pick = |series: &[(f64, [f64; 3])], c: usize| -> Vec<Point> {
        series
            .iter()
            .filter_map(|(t, a)| {
                let y = *a.get(c)?;
                (t.is_finite() && y.is_finite()).then_some([*t, y])
            })
            .collect()
    };
    ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(c, label)| Component {
            label: (*label).to_string(),
            keys: pick(&keys, c),
            source: pick(&source, c),
            smooth: pick(&smooth, c),
            baked: pick(&baked, c),
        })
        .collect()
}

/// The reference angles at `t`: linear between the neighbouring samples, held at the ends.
fn reference_at(reference: &[(f64, [f64; 3])], t: f64) -> Option<[f64; 3]> {
    let i = reference.partition_point(|(s, _)| *s < t);
    let after = reference.get(i);
    let before = i.checked_sub(1).and_then(|j| reference.get(j));
    match (before, after) {
        (Some((t0, a)), Some((t1, b))) if t1 > t0 => {
            let u = (t - t0) / (t1 - t0);
            let mut out = *a;
            for (o, (p, q)) in out.iter_mut().zip(a.iter().zip(b.iter())) {
                *o = p + (q - p) * u;
            }
            Some(out)
        }
        (_, Some((_, b))) => Some(*b),
        (Some((_, a)), None) => Some(*a),
        (None, None) => None,
    }
}

/// Text for XML content and attribute values: `& < > " '` escaped, and characters XML 1.0
/// cannot hold (controls other than tab, newline, return; U+FFFE, U+FFFF) replaced by
/// U+FFFD.
pub(crate) fn escape_xml(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(ch),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
pub(crate) mod test_curves {
    //! Hand-made tracks and curves for the plot tests (the real spline module is elsewhere).

    use super::*;

    /// Straight segments between a track's keys (componentwise, renormalized for rotations:
    /// close enough to slerp for a test), held outside the keys; STEP holds each key.
    pub struct Polyline {
        pub times: Vec<f64>,
        pub width: usize,
        pub values: Vec<f64>,
        pub step: bool,
        pub normalize: bool,
    }

    impl Polyline {
        pub fn of(track: &Track) -> Polyline {
            let values = (0..track.len())
                .flat_map(|i| key_value(track, i).unwrap_or(&[]).to_vec())
                .collect();
            Polyline {
                times: track.times.clone(),
                width: track.width,
                values,
                step: track.interpolation == Interpolation::Step,
                normalize: track.is_rotation(),
            }
        }

        fn key(&self, i: usize) -> &[f64] {
            &self.values[i * self.width..(i + 1) * self.width]
        }
    }

    impl Curve for Polyline {
        fn width(&self) -> usize {
            self.width
        }
        fn domain(&self) -> (f64, f64) {
            (self.times[0], self.times[self.times.len() - 1])
        }
        fn sample_clamped(&self, t: f64, out: &mut [f64]) {
            let n = self.times.len();
            let i = self.times.partition_point(|&k| k <= t);
            if i == 0 {
                out.copy_from_slice(self.key(0));
            } else if i >= n || self.step {
                out.copy_from_slice(self.key(i.min(n) - 1));
            } else {
                let (t0, t1) = (self.times[i - 1], self.times[i]);
                let u = (t - t0) / (t1 - t0);
                let (a, b) = (self.key(i - 1), self.key(i));
                for c in 0..self.width {
                    out[c] = a[c] + (b[c] - a[c]) * u;
                }
            }
            if self.normalize {
                let n = out.iter().map(|x| x * x).sum::<f64>().sqrt();
                out.iter_mut().for_each(|x| *x /= n);
            }
        }
        fn sample_grid(&self, times: &[f64], out: &mut [f32]) {
            let mut buf = vec![0.0; self.width];
            for (i, &t) in times.iter().enumerate() {
                self.sample_clamped(t, &mut buf);
                for c in 0..self.width {
                    out[i * self.width + c] = buf[c] as f32;
                }
            }
        }
    }

    /// A smooth stand-in: the polyline with each segment eased (smoothstep), so it differs
    /// visibly from the source but passes through the keys.
    pub struct Eased(pub Polyline);

    impl Curve for Eased {
        fn width(&self) -> usize {
            self.0.width
        }
        fn domain(&self) -> (f64, f64) {
            self.0.domain()
        }
        fn sample_clamped(&self, t: f64, out: &mut [f64]) {
            let p = &self.0;
            let i = p.times.partition_point(|&k| k <= t);
            if i == 0 || i >= p.times.len() {
                return p.sample_clamped(t, out);
            }
            let (t0, t1) = (p.times[i - 1], p.times[i]);
            let u = (t - t0) / (t1 - t0);
            let s = u * u * (3.0 - 2.0 * u);
            p.sample_clamped(t0 + s * (t1 - t0), out);
        }
        fn sample_grid(&self, times: &[f64], out: &mut [f32]) {
            let mut buf = vec![0.0; self.0.width];
            for (i, &t) in times.iter().enumerate() {
                self.sample_clamped(t, &mut buf);
                for c in 0..self.0.width {
                    out[i * self.0.width + c] = buf[c] as f32;
                }
            }
        }
    }

    /// A curve that returns NaN everywhere: bad data must not reach the SVG.
    pub struct Nan(pub usize);

    impl Curve for Nan {
        fn width(&self) -> usize {
            self.0
        }
        fn domain(&self) -> (f64, f64) {
            (0.0, 1.0)
        }
        fn sample_clamped(&self, _t: f64, out: &mut [f64]) {
            out.iter_mut().for_each(|x| *x = f64::NAN);
        }
        fn sample_grid(&self, _times: &[f64], out: &mut [f32]) {
            out.iter_mut().for_each(|x| *x = f32::NAN);
        }
    }

    /// A track with the given keys.
    pub fn track(path: TargetPath, width: usize, times: Vec<f64>, values: Vec<f64>) -> Track {
        Track::keyed(path, Interpolation::Linear, width, times, values)
    }

    /// The baked samples of `curve` at `fps` over its domain.
    pub fn bake(curve: &dyn Curve, fps: f64) -> (Vec<f64>, Vec<f32>) {
        let (t0, t1) = curve.domain();
        let n = ((t1 - t0) * fps).round() as usize + 1;
        let times: Vec<f64> = (0..n).map(|i| (t0 + i as f64 / fps).min(t1)).collect();
        let mut values = vec![0.0f32; n * curve.width()];
        curve.sample_grid(&times, &mut values);
        (times, values)
    }

    /// A vector track: translation with three components and four keys.
    pub fn translation() -> Track {
        track(
            TargetPath::Translation,
            3,
            vec![0.0, 0.5, 1.25, 2.0],
            vec![
                0.0, 1.0, -2.0, //
                0.5, 1.2, -1.0, //
                0.25, 0.8, 0.0, //
                1.0, 1.0, 2.5,
            ],
        )
    }

    /// A rotation track: a spin about z by 540° (in 135° keys) with some x and y wobble.
    pub fn spin() -> Track {
        let mut values = Vec::new();
        let times: Vec<f64> = (0..=4).map(|i| i as f64 * 0.5).collect();
        for i in 0..=4 {
            let z = (i as f64 * 135.0).to_radians() / 2.0;
            let x = (if i % 2 == 0 { 10.0f64 } else { -10.0 }).to_radians() / 2.0;
            // Rz · Rx, x y z w.
            let (sz, cz) = z.sin_cos();
            let (sx, cx) = x.sin_cos();
            values.extend_from_slice(&[cz * sx, sz * sx, sz * cx, cz * cx]);
        }
        track(TargetPath::Rotation, 4, times, values)
    }

    /// Morph weights: five targets, three keys.
    pub fn weights() -> Track {
        track(
            TargetPath::Weights,
            5,
            vec![0.0, 1.0, 3.0],
            vec![
                0.0, 0.2, 1.0, 0.0, 0.5, //
                1.0, 0.4, 0.0, 0.0, 0.5, //
                0.0, 0.6, 0.5, 0.0, 0.5,
            ],
        )
    }
}

#[cfg(test)]
mod tests {
    use super::test_curves::*;
    use super::*;

    fn data(track: &Track) -> ChartData {
        let source = Polyline::of(track);
        let smooth = Eased(Polyline::of(track));
        let (bt, bv) = bake(&smooth, 30.0);
        let chart = ChannelChart {
            title: "t",
            track,
            smooth: &smooth,
            source: &source,
            baked_times: &bt,
            baked_values: &bv,
        };
        ChartData::from_chart(&chart, 100)
    }

    #[test]
    fn vector_track_has_one_component_per_axis() {
        let d = data(&translation());
        assert_eq!(d.components.len(), 3);
        assert_eq!(d.y_title, "translation");
        let labels: Vec<&str> = d.components.iter().map(|c| c.label.as_str()).collect();
        assert_eq!(labels, ["x", "y", "z"]);
        assert_eq!(
            d.components[2].keys,
            [[0.0, -2.0], [0.5, -1.0], [1.25, 0.0], [2.0, 2.5]]
        );
        assert_eq!(d.components[0].baked.len(), 61);
        assert_eq!(d.time_range, (0.0, 2.0));
        // Key times are among the dense times, so the source's corners are exact.
        assert!(d.components[0].source.contains(&[1.25, 0.25]));
    }

    #[test]
    fn rotation_series_share_one_unwrapping() {
        let d = data(&spin());
        assert!(d.rotation);
        assert_eq!(d.y_title, "degrees");
        assert_eq!(d.components.len(), 3);
        let z = &d.components[2];
        // Keys at 0, 135, 270, 405, 540 degrees: unwrapped like the smooth curve.
        let want = [0.0, 135.0, 270.0, 405.0, 540.0];
        for (k, w) in z.keys.iter().zip(want) {
            assert!((k[1] - w).abs() < 1e-9, "{:?}", z.keys);
        }
        for s in [&z.smooth, &z.source, &z.baked] {
            for w in s.windows(2) {
                assert!((w[1][1] - w[0][1]).abs() < 90.0, "{:?} {:?}", w[0], w[1]);
            }
        }
        let last = z.baked.last().map(|p| p[1]).unwrap_or(f64::NAN);
        assert!((last - 540.0).abs() < 1e-3, "{last}");
    }

    #[test]
    fn rotation_through_gimbal_lock_stays_continuous() {
        // Keys 0, 90, 180 degrees about y (plus a little x): y passes the lock at 90.
        let mut values = Vec::new();
        for (deg, x) in [(0.0f64, 0.0f64), (90.0, 5.0), (180.0, 10.0)] {
            let (sy, cy) = (deg.to_radians() / 2.0).sin_cos();
            let (sx, cx) = (x.to_radians() / 2.0).sin_cos();
            // Ry · Rx, x y z w.
            values.extend_from_slice(&[cy * sx, sy * cx, -sy * sx, cy * cx]);
        }
        let t = track(TargetPath::Rotation, 4, vec![0.0, 1.0, 2.0], values);
        let d = data(&t);
        for comp in &d.components {
            for s in [&comp.smooth, &comp.source, &comp.baked] {
                for w in s.windows(2) {
                    assert!(
                        (w[1][1] - w[0][1]).abs() < 20.0,
                        "{} {:?} {:?}",
                        comp.label,
                        w[0],
                        w[1]
                    );
                }
            }
        }
        let y_keys: Vec<f64> = d.components[1].keys.iter().map(|p| p[1]).collect();
        assert_eq!(y_keys.len(), 3);
        for (k, want) in y_keys.iter().zip([0.0, 90.0, 180.0]) {
            assert!((k - want).abs() < 1e-6, "{y_keys:?}");
        }
    }

    #[test]
    fn malformed_inputs_draw_what_is_there() {
        // Values shorter than the keys need, curves of another width, baked values short.
        let mut t = translation();
        t.values.truncate(7);
        let source = Polyline::of(&translation());
        let smooth = Nan(2);
        let chart = ChannelChart {
            title: "bad",
            track: &t,
            smooth: &smooth,
            source: &source,
            baked_times: &[0.0, 1.0, 2.0],
            baked_values: &[1.0, 2.0, 3.0, 4.0],
        };
        let d = ChartData::from_chart(&chart, 50);
        assert_eq!(d.components.len(), 3);
        assert_eq!(d.components[0].keys.len(), 2);
        assert!(d.components.iter().all(|c| c.smooth.is_empty()));
        assert_eq!(d.baked_count, 1);
        let mut r = spin();
        r.values.truncate(5);
        let chart = ChannelChart {
            track: &r,
            smooth: &Nan(4),
            ..chart
        };
        let d = ChartData::from_chart(&chart, 50);
        assert_eq!(d.components.len(), 3);
        assert_eq!(d.components[0].keys.len(), 1);
    }

    #[test]
    fn time_range_handles_one_key_and_nothing() {
        let one = track(TargetPath::Scale, 3, vec![0.0], vec![1.0; 3]);
        assert_eq!(time_range(&one, &[]), (0.0, 1.0));
        let late = track(TargetPath::Scale, 3, vec![2.0], vec![1.0; 3]);
        assert_eq!(time_range(&late, &[2.0]), (1.5, 2.5));
        let none = track(TargetPath::Scale, 3, vec![], vec![]);
        assert_eq!(time_range(&none, &[f64::NAN]), (0.0, 1.0));
    }

    #[test]
    fn escape_xml_escapes_and_drops_what_xml_cannot_hold() {
        assert_eq!(
            escape_xml("a<b & \"c\" 'd'>\u{1}\u{FFFF}é"),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;\u{FFFD}\u{FFFD}é"
        );
    }
}
