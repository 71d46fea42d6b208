//! The options that shape a bake, shared by `bake`, `inspect` and `plot`.

/// End conditions of a Catmull-Rom track (SPLINES.md "End tangents").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Ends {
    /// A phantom key mirrored through the end key: `m_0 = S_0`.
    #[default]
    Reflect,
    /// Zero second derivative at the ends.
    Natural,
    /// Zero tangent: ease in and out.
    Zero,
    /// Cyclic track: the ends use the interior formula across the seam.
    Loop,
}

/// Whether tangents are limited so a segment never leaves its keys' range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Overshoot {
    /// Monotone segments (auto-clamped handles).
    #[default]
    Clamp,
    /// Plain Catmull-Rom tangents.
    Allow,
}

/// How rotation tracks are smoothed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RotationMode {
    /// Spherical Catmull-Rom (log/exp rates, spherical Bézier segments).
    #[default]
    Log,
    /// The vector rules on x y z w, then normalize.
    Componentwise,
}

/// What to do with LINEAR source samplers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LinearMode {
    /// Smooth the sparse keys with Catmull-Rom.
    #[default]
    Smooth,
    /// Resample the straight segments (lerp; slerp for rotations).
    Keep,
}

/// The curve a track becomes: everything the spline module needs to know.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SplineOptions {
    /// End conditions.
    pub ends: Ends,
    /// Tangent clamping.
    pub overshoot: Overshoot,
    /// Rotation smoothing.
    pub rotation: RotationMode,
    /// LINEAR source handling.
    pub linear: LinearMode,
}

/// Options of a bake: the curve, the grid, the parallelism.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BakeOptions {
    /// The curve each track becomes.
    pub spline: SplineOptions,
    /// Samples per second of the grid, in (0, 1000].
    pub fps: f64,
}

impl Default for BakeOptions {
    fn default() -> Self {
        BakeOptions {
            spline: SplineOptions::default(),
            fps: 30.0,
        }
    }
}
