//! Seeded narrow-passage C-space problems of any dimension, in the shared file format.
//!
//! The shared problems have narrow passages in 2, 6 and 7 dimensions only, and a planner tuned
//! on them can hide a loss elsewhere (two racing workers were slower than one on a 4-D narrow
//! passage). [`narrow_shell`] builds the shared narrow construction for any d ≥ 3, with the
//! details drawn from a seed, so the planners can be compared on a whole family.
//!
//! **The construction** (`../shared/problems/README.md`'s `cspace_6d_narrow`, generalised):
//! the box `[-1, 1]^d` minus one big hypersphere at the origin of radius `√(d − 1) − δ`. A
//! k-face centre of the box lies at distance `√(d − k)` from the origin, so every vertex
//! (k = 0) is free, the edge midpoints (k = 1) are pinched to a clearance of δ, and the facet
//! centres (k = d − 1, at distance 1) are inside the sphere. Free space is a thin layer near
//! the box boundary, around the vertices; neighbouring vertices are joined only through the
//! pinched edges (and, where `√(d − 2) > √(d − 1) − δ`, through 2-faces). The start is a vertex
//! pulled in to `0.95`, the goal the same vertex with `flips` coordinates flipped, so a path
//! crosses at least `flips` narrow passages. Besides the big sphere, `d` small spheres
//! (radius in `[0.05, 0.15]`) are dropped near random vertices (never covering the start or
//! the goal), so the rooms around the vertices differ from seed to seed.
//!
//! Drawn from the seed (ChaCha8, stream d): δ in `[DELTA_MIN, DELTA_MAX]`, capped so that the
//! big sphere blocks the straight start → goal segment (the problem is never one motion), the
//! start vertex, which
//! coordinates flip, and the small spheres. Numbers are rounded to 6 decimals before anything
//! is derived from them: the written values are the problem. Nothing here checks that a path
//! exists (the small spheres could close a passage); `examples/gen_narrow.rs` solves every
//! problem before writing it.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{PlanError, Result};
use crate::format::ValiditySamples;
use crate::format::{Bounds, FORMAT, FORMAT_VERSION, ProblemFile, ProblemKind, Sphere};
use crate::validity::ValidityChecker;

/// Smallest clearance δ at an edge midpoint (the shared 6-D narrow problem's). Narrower
/// passages make the 7-D problems need millions of iterations (δ = 0.23: 4.7·10⁶ for one seed),
/// too slow to compare over many seeds.
pub const DELTA_MIN: f64 = 0.25;
/// Largest clearance δ at an edge midpoint (wider, and the 3-D problems are barely narrow).
pub const DELTA_MAX: f64 = 0.40;
/// Motion resolution of the generated problems (fraction of the extent, as the shared ones).
pub const RESOLUTION: f64 = 0.01;
/// How far in from the box the start and goal vertices are pulled.
pub const CORNER: f64 = 0.95;

/// Rounds to the 6 decimals the files are written with.
fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// The narrow-shell problem of dimension `d` (3 ≤ d ≤ 64) for `seed`, with `flips` coordinates
/// between start and goal (1 ≤ flips ≤ d), named `cspace_{d}d_narrow_shell_s{seed}`. It has
/// every field a reader needs, a Monte Carlo free-fraction estimate (20 000 samples), the
/// straight-line flag and 200 labelled validity samples; no reference solution (the generator
/// example adds one after solving).
///
/// # Errors
/// [`PlanError::InvalidParameter`] for a dimension or a flip count out of range, or so few
/// flips that no clearance in `[DELTA_MIN, DELTA_MAX]` blocks the straight line (1 flip).
pub fn narrow_shell(d: usize, flips: usize, seed: u64) -> Result<ProblemFile> {
    if !(3..=64).contains(&d) {
        return Err(PlanError::InvalidParameter {
            name: "dimension",
            value: d as f64,
            reason: "a narrow shell needs 3 to 64 dimensions",
        });
    }
    if !(1..=d).contains(&flips) {
        return Err(PlanError::InvalidParameter {
            name: "flips",
            value: flips as f64,
            reason: "between 1 and the dimension coordinates flip from start to goal",
        });
    }
    // The segment start → goal is closest to the origin at its midpoint, at 0.95·√(d − flips):
    // δ stays below what keeps the big sphere across it, so the straight line is never free.
    let blocking = ((d - 1) as f64).sqrt() - CORNER * ((d - flips) as f64).sqrt() - 0.01;
    let delta_max = DELTA_MAX.min(blocking);
    if delta_max < DELTA_MIN {
        return Err(PlanError::InvalidParameter {
            name: "flips",
            value: flips as f64,
            reason: "too few flips: no clearance in [DELTA_MIN, DELTA_MAX] blocks the straight line",
        });
    }
    // Stream d: the problems of one seed in different dimensions draw independently.
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(d as u64);
    let delta = round6(rng.random_range(DELTA_MIN..=delta_max));
    let radius = round6(((d - 1) as f64).sqrt() - delta);
    let signs: Vec<f64> = (0..d)
        .map(|_| if rng.random::<bool>() { 1.0 } else { -1.0 })
        .collect();
    let start: Vec<f64> = signs.iter().map(|s| s * CORNER).collect();
    // `flips` distinct coordinates, by a partial Fisher–Yates shuffle.
    let mut coords: Vec<usize> = (0..d).collect();
    for i in 0..flips {
        let j = rng.random_range(i..d);
        coords.swap(i, j);
    }
    let mut goal = start.clone();
    for &c in &coords[..flips] {
        goal[c] = -goal[c];
    }
    let mut obstacles = vec![Sphere {
        center: vec![0.0; d],
        radius,
    }];
    let far = |c: &[f64], r: f64, q: &[f64]| {
        c.iter().zip(q).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() > (r + 0.05) * (r + 0.05)
    };
    while obstacles.len() < d + 1 {
        // Near a random vertex, inside the box.
        let center: Vec<f64> = (0..d)
            .map(|_| {
                let s = if rng.random::<bool>() { 1.0 } else { -1.0 };
                round6(s * rng.random_range(0.55..=0.95))
            })
            .collect();
        let r = round6(rng.random_range(0.05..=0.15));
        if far(&center, r, &start) && far(&center, r, &goal) {
            obstacles.push(Sphere { center, radius: r });
        }
    }
    let lower = vec![-1.0; d];
    let upper = vec![1.0; d];
    let extent = (4.0 * d as f64).sqrt();
    let mut file = ProblemFile {
        format: FORMAT.to_string(),
        format_version: FORMAT_VERSION,
        name: format!("cspace_{d}d_narrow_shell_s{seed}"),
        kind: ProblemKind::Cspace,
        level: Some("narrow".to_string()),
        description: Some(format!(
            "Narrow shell (splice_rrt::generate::narrow_shell): one big sphere at the origin, \
             r = sqrt(d-1) - delta = {radius} (delta = {delta}), so free space is a thin layer \
             near the box boundary whose vertices are joined through edges pinched to clearance \
             delta at their midpoints; {d} small spheres near random vertices. Start: a vertex \
             at {CORNER}; goal: {flips} of its coordinates flipped."
        )),
        dimension: d,
        bounds: Bounds { lower, upper },
        obstacles,
        workspace_obstacles: None,
        scene: None,
        robot_radius: None,
        start,
        goal,
        resolution: RESOLUTION,
        extent: Some(round6(extent)),
        max_step: Some(round6(RESOLUTION * extent)),
        validity: None,
        motion_rule_note: None,
        robot: None,
        fk_reference: None,
        generator: Some(serde_json::json!({
            "script": "rrt/examples/gen_narrow.rs (splice_rrt::generate::narrow_shell)",
            "seed": seed,
            "params": { "dimension": d, "flips": flips, "delta": delta, "radius": radius },
        })),
        free_fraction_estimate: None,
        validity_samples: None,
        straight_line_valid: None,
        reference_solution: None,
    };
    let problem = file.cspace_problem()?;
    let world = problem.checker();
    let mut q = vec![0.0; d];
    let mut free = 0usize;
    for _ in 0..20_000 {
        q.iter_mut().for_each(|x| *x = rng.random_range(-1.0..=1.0));
        free += usize::from(world.is_valid(&q));
    }
    file.free_fraction_estimate = Some(round6(free as f64 / 20_000.0));
    let mut stats = crate::motion::CheckStats::default();
    file.straight_line_valid = Some(problem.check_motion(
        problem.start(),
        problem.goal(),
        &mut vec![0.0; d],
        &mut stats,
    ));
    // 100 uniform samples and 100 at (1 ± 1e-3) · radius from a random obstacle's centre.
    let mut configs = Vec::with_capacity(200);
    for _ in 0..100 {
        configs.push(
            (0..d)
                .map(|_| round6(rng.random_range(-1.0..=1.0)))
                .collect(),
        );
    }
    for _ in 0..100 {
        let o = &file.obstacles[rng.random_range(0..file.obstacles.len())];
        let dir: Vec<f64> = (0..d).map(|_| rng.random_range(-1.0..=1.0)).collect();
        let norm = dir.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-12);
        let scale = if rng.random::<bool>() {
            1.0 + 1e-3
        } else {
            1.0 - 1e-3
        } * o.radius;
        configs.push(
            o.center
                .iter()
                .zip(&dir)
                .map(|(c, u)| round6((c + u / norm * scale).clamp(-1.0, 1.0)))
                .collect::<Vec<f64>>(),
        );
    }
    let valid = configs.iter().map(|c| world.is_valid(c)).collect();
    file.validity_samples = Some(ValiditySamples {
        distribution: "100 uniform in the box + 100 at (1 +- 1e-3) * radius from a random \
                       obstacle's centre, clipped to the box"
            .to_string(),
        configs,
        valid,
        valid_without_obstacles: None,
    });
    Ok(file)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_problem_and_ends_are_valid() {
        for d in 3..=7 {
            let a = narrow_shell(d, 2, 5).unwrap();
            assert_eq!(a, narrow_shell(d, 2, 5).unwrap());
            assert_ne!(a, narrow_shell(d, 2, 6).unwrap());
            // Building the problem checks that start and goal are valid.
            a.cspace_problem().unwrap();
            assert_eq!(a.obstacles.len(), d + 1);
            let flipped = a
                .start
                .iter()
                .zip(&a.goal)
                .filter(|(s, g)| s.to_bits() != g.to_bits())
                .count();
            assert_eq!(flipped, 2);
            assert_eq!(a.straight_line_valid, Some(false));
            // The edge midpoint next to the start is free, with clearance delta.
            let delta = ((d - 1) as f64).sqrt() - a.obstacles[0].radius;
            assert!((DELTA_MIN - 1e-6..=DELTA_MAX + 1e-6).contains(&delta));
        }
    }

    #[test]
    fn out_of_range_parameters_are_errors() {
        assert!(narrow_shell(2, 1, 0).is_err());
        assert!(narrow_shell(65, 1, 0).is_err());
        assert!(narrow_shell(4, 0, 0).is_err());
        assert!(narrow_shell(4, 5, 0).is_err());
        // One flip: the segment passes 0.95·√(d − 1) from the centre, outside any sphere here.
        assert!(narrow_shell(5, 1, 0).is_err());
    }
}
