//! The LASA handwriting leave-one-out protocol of `shared/peers/lfd/` (issue 10, deliver 7):
//! the fixture format, the held-out reproduction, and the peers' metrics.
//!
//! A shape file has the columns `demo,t,x,y` (mm, s; every demonstration ends at the origin).
//! Each demonstration becomes a robot-free [`Demonstration`] with two frames, `start` (its first
//! point) and `goal` (the origin). For every held-out demonstration k, a skill is learned from
//! the others, resampled to T steps on normalised time, and reproduced in the scene
//! {start = held-out start, goal = (0, 0)}; the reproduction is compared with the held-out
//! demonstration resampled the same way: start error, end error (distance to the goal), RMSE
//! over the T steps, and the mean DTW cost ([`dtw_mean_cost`], as the peers' `run_lasa.py`
//! defines it), plus the wall time of learning and reproduction.

use std::path::Path;
use std::time::{Duration, Instant};

use splice_kinematics::{Scene, SerialChain};

use crate::demo::{Demonstration, SceneObject};
use crate::error::{DemoError, Location};
use crate::reproduce::Space;
use crate::skill::{LearnConfig, Skill, SkillError};

/// The goal of every LASA shape (mm).
pub const GOAL: [f64; 2] = [0.0, 0.0];

/// One demonstration's rows as read: (demo id, times, x, y).
type Rows = (String, Vec<f64>, Vec<f64>, Vec<f64>);

/// Reads a LASA shape file (`demo,t,x,y`) as robot-free demonstrations named `<stem>/<demo>`,
/// each with the objects `start` (its first point) and `goal` (the origin).
///
/// # Errors
/// [`DemoError::Io`], [`DemoError::Csv`], [`DemoError::MissingTimeColumn`] (a header other
/// than `demo,t,x,y`), [`DemoError::RowLength`], [`DemoError::Parse`], and the errors of
/// [`Demonstration::new`] for each demonstration.
pub fn read_shape(path: impl AsRef<Path>) -> Result<Vec<Demonstration>, DemoError> {
    let path = path.as_ref();
    let stem = path
        .file_stem()
        .map_or_else(|| "lasa".into(), |s| s.to_string_lossy().into_owned());
    let text = std::fs::read_to_string(path).map_err(|source| DemoError::Io {
        path: path.to_owned(),
        source,
    })?;
    let mut reader = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let header = reader
        .headers()
        .map_err(|source| DemoError::Csv {
            demo: stem.clone(),
            source,
        })?
        .clone();
    let columns = ["demo", "t", "x", "y"];
    if header.iter().collect::<Vec<_>>() != columns {
        return Err(DemoError::MissingTimeColumn {
            demo: stem,
            found: header.iter().collect::<Vec<_>>().join(","),
        });
    }
    let mut demos: Vec<Rows> = Vec::new();
    for (row, record) in reader.records().enumerate() {
        let line = row as u64 + 2;
        let record = record.map_err(|source| DemoError::Csv {
            demo: stem.clone(),
            source,
        })?;
        if record.len() != columns.len() {
            return Err(DemoError::RowLength {
                demo: stem,
                at: Location::Line(line),
                expected: columns.len(),
                got: record.len(),
            });
        }
        let number = |i: usize| {
            record[i]
                .trim()
                .parse::<f64>()
                .map_err(|_| DemoError::Parse {
                    demo: stem.clone(),
                    at: Location::Line(line),
                    column: columns[i].into(),
                    text: record[i].into(),
                })
        };
        let (t, x, y) = (number(1)?, number(2)?, number(3)?);
        let id = record[0].trim().to_owned();
        match demos.last_mut() {
            Some(d) if d.0 == id => {
                d.1.push(t);
                d.2.push(x);
                d.3.push(y);
            }
            _ => demos.push((id, vec![t], vec![x], vec![y])),
        }
    }
    demos
        .into_iter()
        .map(|(id, t, x, y)| {
            let start = [x[0], y[0]];
            Demonstration::new(
                format!("{stem}/{id}"),
                t,
                vec!["x".into(), "y".into()],
                vec![x, y],
                vec![
                    SceneObject::at("start", &start),
                    SceneObject::at("goal", &GOAL),
                ],
            )
        })
        .collect()
}

/// The mean per-step Euclidean cost along the optimal dynamic-time-warping alignment of two
/// paths (total cost / number of steps on the path), as `run_lasa.py`'s `dtw_mean_cost`: steps
/// (1,1), (1,0), (0,1), ties broken toward the diagonal, then the vertical step. Empty paths
/// give NaN.
pub fn dtw_mean_cost(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    let (n, m) = (a.len(), b.len());
    if n == 0 || m == 0 {
        return f64::NAN;
    }
    let cost = |i: usize, j: usize| {
        a[i].iter()
            .zip(&b[j])
            .map(|(p, q)| (p - q).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let w = m + 1;
    let mut d = vec![f64::INFINITY; (n + 1) * w];
    let mut len = vec![0usize; (n + 1) * w];
    d[0] = 0.0;
    for i in 1..=n {
        for j in 1..=m {
            let (diag, up, left) = (d[(i - 1) * w + j - 1], d[(i - 1) * w + j], d[i * w + j - 1]);
            let (best, l) = if diag <= up && diag <= left {
                (diag, len[(i - 1) * w + j - 1])
            } else if up <= left {
                (up, len[(i - 1) * w + j])
            } else {
                (left, len[i * w + j - 1])
            };
            d[i * w + j] = cost(i - 1, j - 1) + best;
            len[i * w + j] = l + 1;
        }
    }
    d[n * w + m] / len[n * w + m] as f64
}

/// One held-out reproduction's figures (mm, s).
#[derive(Debug, Clone, PartialEq)]
pub struct Held {
    /// The held-out demonstration's source.
    pub demo: String,
    /// Distance of the reproduction's first point from the held-out start.
    pub start_error: f64,
    /// Distance of its last point from the goal.
    pub end_error: f64,
    /// Root mean square of the per-step distances to the held-out demonstration.
    pub rmse: f64,
    /// [`dtw_mean_cost`] against the held-out demonstration.
    pub dtw: f64,
    /// Learning plus reproduction.
    pub time: Duration,
    /// The reproduction (T points).
    pub path: Vec<Vec<f64>>,
}

/// Leave-one-out over `demos`: for each k, learn from the others with `config` and reproduce
/// in `space` from demonstration k's start to [`GOAL`].
///
/// # Errors
/// [`SkillError`] of learning, resampling or reproduction.
pub fn leave_one_out(
    demos: &[Demonstration],
    config: &LearnConfig,
    space: Space,
) -> Result<Vec<Held>, SkillError> {
    (0..demos.len())
        .map(|k| {
            let train: Vec<Demonstration> = demos
                .iter()
                .enumerate()
                .filter(|&(i, _)| i != k)
                .map(|(_, d)| d.clone())
                .collect();
            let held = &demos[k];
            let reference = held.resample(config.steps)?;
            let start: Vec<f64> = reference.channels.iter().map(|c| c[0]).collect();
            let scene = Scene {
                objects: vec![
                    SceneObject::at("start", &start),
                    SceneObject::at("goal", &GOAL),
                ],
                ..Scene::default()
            };
            let began = Instant::now();
            let (skill, _) = Skill::learn(&train, None, config)?;
            let policy = skill.reproduce(None::<&SerialChain>, &scene, &[], space)?;
            let time = began.elapsed();
            let path: Vec<Vec<f64>> = policy.steps.iter().map(|s| s.position.clone()).collect();
            let truth: Vec<Vec<f64>> = (0..reference.steps())
                .map(|i| reference.channels.iter().map(|c| c[i]).collect())
                .collect();
            let dist = |a: &[f64], b: &[f64]| {
                a.iter()
                    .zip(b)
                    .map(|(p, q)| (p - q).powi(2))
                    .sum::<f64>()
                    .sqrt()
            };
            let squares: f64 = path
                .iter()
                .zip(&truth)
                .map(|(p, q)| dist(p, q).powi(2))
                .sum();
            Ok(Held {
                demo: held.source().to_owned(),
                start_error: path.first().map_or(f64::NAN, |p| dist(p, &start)),
                end_error: path.last().map_or(f64::NAN, |p| dist(p, &GOAL)),
                rmse: (squares / path.len().max(1) as f64).sqrt(),
                dtw: dtw_mean_cost(&path, &truth),
                time,
                path,
            })
        })
        .collect()
}

/// The median of `values` (NaN for none), as numpy's (mean of the middle two for an even
/// count).
pub fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// The 90th percentile as the peers' table computes it: the sorted values' entry
/// ⌊0.9·n⌋ (NaN for none).
pub fn p90(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v.get((0.9 * v.len() as f64) as usize)
        .or(v.last())
        .copied()
        .unwrap_or(f64::NAN)
}
