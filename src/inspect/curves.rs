//! The curves one channel is measured on, each built at most once: the channel's metrics
//! ([`super::metrics`]) and its loop seam ([`super::seam`]) read the same rotation curve or
//! written vector curve, so a track's spline is built once per inspection, not once per reader.

use std::cell::OnceCell;

use super::written::{written, Written};
use crate::options::SplineOptions;
use crate::spline::{curve, Curve};
use crate::track::Track;

/// A track's curves under one set of spline options, built on first use.
pub struct Curves<'a> {
    track: &'a Track,
    spline: &'a SplineOptions,
    rotation: OnceCell<Option<Box<dyn Curve>>>,
    written: OnceCell<Option<Written>>,
}

impl<'a> Curves<'a> {
    /// The curves of `track` under `spline` (nothing is built yet).
    pub fn new(track: &'a Track, spline: &'a SplineOptions) -> Self {
        Curves {
            track,
            spline,
            rotation: OnceCell::new(),
            written: OnceCell::new(),
        }
    }

    /// The track.
    pub fn track(&self) -> &'a Track {
        self.track
    }

    /// The spline options.
    pub fn spline(&self) -> &'a SplineOptions {
        self.spline
    }

    /// The curve the bake builds ([`curve`]); `None` where it cannot be built.
    pub fn curve(&self) -> Option<&dyn Curve> {
        self.rotation
            .get_or_init(|| curve(self.track, self.spline).ok().map(|(c, _)| c))
            .as_deref()
    }

    /// The curve the bake writes for a vector track ([`written`]).
    pub fn written(&self) -> Option<&Written> {
        self.written
            .get_or_init(|| written(self.track, self.spline))
            .as_ref()
    }
}
