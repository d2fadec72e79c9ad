//! Demonstrations: recorded channels over time plus the start poses of the objects in the scene.
//!
//! A [`Demonstration`] is validated once, on construction (in memory with [`Demonstration::new`]
//! or from a file with [`Demonstration::read`]), so everything downstream can rely on: at least 2
//! samples, strictly increasing finite times, finite values, one value per channel per sample,
//! unique channel and object names. [`validate_set`] adds the checks across demonstrations that
//! learning needs (same channels in the same order, same objects).
//!
//! Values are stored per channel over time (`channel(c)[k]` is channel `c` at time `times()[k]`)
//! because learning fits one GP per channel with time as the input: each channel is then one
//! contiguous slice.
//!
//! The submodules: [`io`] reads and writes the CSV format of the design (with objects in a sidecar
//! JSON or in `obj.<name>.x/.y/.z` columns), [`resample`] puts demonstrations on a normalised time
//! grid of T steps, and [`align`] warps them onto a reference by dynamic time warping first.
//!
//! # Examples
//! ```
//! use splice_lfd::demo::{Demonstration, SceneObject};
//!
//! let demo = Demonstration::new(
//!     "demo1",
//!     vec![0.0, 0.5, 1.0],
//!     vec!["x".into(), "y".into()],
//!     vec![vec![0.0, 0.1, 0.3], vec![1.0, 0.9, 0.6]],
//!     vec![SceneObject::at("cup", &[0.3, 0.5])],
//! )?;
//! assert_eq!(demo.channel(1), &[1.0, 0.9, 0.6]);
//! assert!((demo.duration() - 1.0).abs() < 1e-15);
//! # Ok::<(), splice_lfd::DemoError>(())
//! ```

pub mod align;
pub mod io;
pub mod resample;

use std::collections::HashSet;

use crate::error::{DemoError, Location, Result};

pub use align::{Alignment, DtwParams, Warp};
pub use io::{ObjectStorage, read_set};
pub use resample::{Prepared, Resampled, prepare};

/// An object's start pose in one demonstration: the scene format's object
/// ([`splice_kinematics::scene::SceneObject`]: name, position of any dimension, optional
/// `rotation_rpy` or `quaternion_xyzw`), so a scene's objects can be copied into a sidecar and
/// back unchanged.
pub use splice_kinematics::scene::SceneObject;

/// One validated demonstration (see the module docs for the invariants).
#[derive(Debug, Clone, PartialEq)]
pub struct Demonstration {
    source: String,
    times: Vec<f64>,
    channel_names: Vec<String>,
    channels: Vec<Vec<f64>>,
    objects: Vec<SceneObject>,
}

impl Demonstration {
    /// A demonstration from data in memory; `channels[c][k]` is channel `c` at `times[k]`.
    /// `source` names it in error messages (a file name, or any label).
    ///
    /// # Errors
    /// [`DemoError::TooFewSamples`], [`DemoError::NoChannels`], [`DemoError::ChannelCount`],
    /// [`DemoError::ChannelLength`], [`DemoError::ReservedName`], [`DemoError::DuplicateChannel`],
    /// [`DemoError::NonFinite`] and [`DemoError::TimeNotIncreasing`] (at a
    /// [`Location::Sample`]), [`DemoError::DuplicateObject`], [`DemoError::BadObject`].
    pub fn new(
        source: impl Into<String>,
        times: Vec<f64>,
        channel_names: Vec<String>,
        channels: Vec<Vec<f64>>,
        objects: Vec<SceneObject>,
    ) -> Result<Self> {
        let demo = Self {
            source: source.into(),
            times,
            channel_names,
            channels,
            objects,
        };
        demo.validate(&Location::Sample)?;
        Ok(demo)
    }

    /// Checks the invariants; `locate` turns a sample index into what the message should say.
    pub(crate) fn validate(&self, locate: &dyn Fn(usize) -> Location) -> Result<()> {
        let demo = || self.source.clone();
        if self.channel_names.len() != self.channels.len() {
            return Err(DemoError::ChannelCount {
                demo: demo(),
                names: self.channel_names.len(),
                channels: self.channels.len(),
            });
        }
        if self.channel_names.is_empty() {
            return Err(DemoError::NoChannels { demo: demo() });
        }
        let mut seen = HashSet::new();
        for name in &self.channel_names {
            if reserved(name) {
                return Err(DemoError::ReservedName {
                    demo: demo(),
                    what: "channel",
                    name: name.clone(),
                });
            }
            if !seen.insert(name.as_str()) {
                return Err(DemoError::DuplicateChannel {
                    demo: demo(),
                    name: name.clone(),
                });
            }
        }
        let n = self.times.len();
        if n < 2 {
            return Err(DemoError::TooFewSamples {
                demo: demo(),
                got: n,
            });
        }
        for (name, values) in self.channel_names.iter().zip(&self.channels) {
            if values.len() != n {
                return Err(DemoError::ChannelLength {
                    demo: demo(),
                    channel: name.clone(),
                    expected: n,
                    got: values.len(),
                });
            }
        }
        for k in 0..n {
            let t = self.times[k];
            if !t.is_finite() {
                return Err(DemoError::NonFinite {
                    demo: demo(),
                    at: locate(k),
                    column: "t".into(),
                    value: t,
                });
            }
            if k > 0 && t <= self.times[k - 1] {
                return Err(DemoError::TimeNotIncreasing {
                    demo: demo(),
                    at: locate(k),
                    previous: self.times[k - 1],
                    time: t,
                });
            }
            for (name, values) in self.channel_names.iter().zip(&self.channels) {
                if !values[k].is_finite() {
                    return Err(DemoError::NonFinite {
                        demo: demo(),
                        at: locate(k),
                        column: name.clone(),
                        value: values[k],
                    });
                }
            }
        }
        // Finite times can still span more than f64 holds; normalising by it would give NaN.
        let duration = self.duration();
        if !duration.is_finite() {
            return Err(DemoError::NonFinite {
                demo: demo(),
                at: locate(n - 1),
                column: "t (duration)".into(),
                value: duration,
            });
        }
        validate_objects(&self.source, &self.objects)
    }

    /// The name given on construction (the file for a demonstration read from disk).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Sample times (seconds), strictly increasing.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Number of samples (≥ 2).
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Always false: a demonstration has at least 2 samples.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// `t_last − t_first` (> 0), kept so a reproduction can be re-timed to the demonstrated speed.
    pub fn duration(&self) -> f64 {
        self.times[self.times.len() - 1] - self.times[0]
    }

    /// Channel names, in column order.
    pub fn channel_names(&self) -> &[String] {
        &self.channel_names
    }

    /// All channels, each over time.
    pub fn channels(&self) -> &[Vec<f64>] {
        &self.channels
    }

    /// Channel `c` over time.
    ///
    /// # Panics
    /// If `c` is not a channel index.
    pub fn channel(&self, c: usize) -> &[f64] {
        &self.channels[c]
    }

    /// The object start poses, in file order.
    pub fn objects(&self) -> &[SceneObject] {
        &self.objects
    }

    /// The object with this name, if any.
    pub fn object(&self, name: &str) -> Option<&SceneObject> {
        self.objects.iter().find(|o| o.name == name)
    }

    /// Normalised time of each sample, s = (t − t₀)/duration ∈ [0, 1].
    pub fn normalised_times(&self) -> Vec<f64> {
        let t0 = self.times[0];
        let d = self.duration();
        let last = self.times.len() - 1;
        self.times
            .iter()
            .enumerate()
            .map(|(k, t)| if k == last { 1.0 } else { (t - t0) / d })
            .collect()
    }

    /// The same demonstration under another source name (for messages).
    pub fn with_source(mut self, source: impl Into<String>) -> Self {
        self.source = source.into();
        self
    }
}

/// `t`, empty names and the `obj.` prefix are reserved by the CSV format; surrounding whitespace
/// would not survive a round trip (the reader trims fields).
fn reserved(name: &str) -> bool {
    name.is_empty() || name == "t" || name.starts_with("obj.") || name.trim() != name
}

fn validate_objects(source: &str, objects: &[SceneObject]) -> Result<()> {
    let mut seen = HashSet::new();
    for o in objects {
        let bad = |reason: String| DemoError::BadObject {
            demo: source.to_owned(),
            object: o.name.clone(),
            reason,
        };
        if o.name.is_empty() || o.name.trim() != o.name {
            return Err(DemoError::ReservedName {
                demo: source.to_owned(),
                what: "object",
                name: o.name.clone(),
            });
        }
        if !seen.insert(o.name.as_str()) {
            return Err(DemoError::DuplicateObject {
                demo: source.to_owned(),
                name: o.name.clone(),
            });
        }
        if o.position.is_empty() {
            return Err(bad("empty position".into()));
        }
        if o.position.iter().any(|v| !v.is_finite()) {
            return Err(bad("position entry not finite".into()));
        }
        // The scene format's own rule: an orientation needs a 3-D position and must be one
        // valid rotation (not both forms, finite, a unit quaternion).
        let orientation = o.orientation();
        if orientation.is_given() && o.position.len() != 3 {
            return Err(bad("an orientation needs a 3-D position".into()));
        }
        orientation.rotation().map_err(bad)?;
    }
    Ok(())
}

/// Checks that a set of demonstrations can be learned from together: all have the first one's
/// channels in the same order, and all have the same objects (by name) with positions of the
/// same dimension.
///
/// # Errors
/// [`DemoError::NoDemonstrations`]; [`DemoError::ChannelsDiffer`] naming the demonstration;
/// [`DemoError::MissingObject`] naming the demonstration that lacks the object and one that has
/// it; [`DemoError::ObjectDimension`].
///
/// # Examples
/// ```
/// use splice_lfd::demo::{validate_set, Demonstration, SceneObject};
/// use splice_lfd::DemoError;
///
/// let make = |name: &str, objects: Vec<SceneObject>| {
///     Demonstration::new(name, vec![0.0, 1.0], vec!["x".into()], vec![vec![0.0, 1.0]], objects)
/// };
/// let a = make("a.csv", vec![SceneObject::at("cup", &[0.0]), SceneObject::at("bowl", &[1.0])])?;
/// let b = make("b.csv", vec![SceneObject::at("cup", &[0.5])])?;
/// match validate_set(&[a, b]) {
///     Err(DemoError::MissingObject { demo, object, .. }) => {
///         assert_eq!((demo.as_str(), object.as_str()), ("b.csv", "bowl"));
///     }
///     other => panic!("unexpected {other:?}"),
/// }
/// # Ok::<(), DemoError>(())
/// ```
pub fn validate_set(demos: &[Demonstration]) -> Result<()> {
    let first = demos.first().ok_or(DemoError::NoDemonstrations)?;
    for d in &demos[1..] {
        if d.channel_names != first.channel_names {
            return Err(DemoError::ChannelsDiffer {
                demo: d.source.clone(),
                reference: first.source.clone(),
                expected: first.channel_names.clone(),
                got: d.channel_names.clone(),
            });
        }
    }
    // Every object of any demonstration must be in every demonstration, with one dimension.
    for owner in demos {
        for o in &owner.objects {
            for d in demos {
                match d.object(&o.name) {
                    None => {
                        return Err(DemoError::MissingObject {
                            demo: d.source.clone(),
                            object: o.name.clone(),
                            present_in: owner.source.clone(),
                        });
                    }
                    Some(other) if other.position.len() != o.position.len() => {
                        return Err(DemoError::ObjectDimension {
                            demo: d.source.clone(),
                            object: o.name.clone(),
                            reference: owner.source.clone(),
                            expected: o.position.len(),
                            got: other.position.len(),
                        });
                    }
                    Some(_) => {}
                }
            }
        }
    }
    Ok(())
}
