//! Nearest-neighbour search over states stored in a flat buffer.
//!
//! The planner's trees own their states (`data`, `dimension` values per state, in insertion
//! order); a [`NearestNeighbors`] structure indexes them by position. Three are provided:
//! [`LinearScan`] (exact, no index, any metric), [`SoaScan`] (a linear scan over a
//! structure-of-arrays copy, vectorised across states) and [`KdTree`] (an incremental point
//! kd-tree for weighted Euclidean metrics, using the vectorised scan while the tree is small). The
//! bench `nearest_neighbour` in `benches/benches/rrt.rs` compares them at RRT tree sizes.

use crate::defaults;
use crate::space::StateSpace;

/// An index over the states of one tree.
pub trait NearestNeighbors: Default + std::fmt::Debug {
    /// Forgets every state (keeps the capacity).
    fn clear(&mut self);

    /// Indexes state `id`, which the caller has just appended to `data`.
    fn insert<S: StateSpace>(&mut self, space: &S, data: &[f64], id: usize);

    /// The index of the state of `data` nearest to `q` (`data` must hold at least one state).
    fn nearest<S: StateSpace>(&mut self, space: &S, data: &[f64], q: &[f64]) -> usize;

    /// What the last query cost, on a structure of `len` states of `dimension` coordinates, in
    /// coordinates compared (the linear scan's: all of them). The deterministic race counts it
    /// on its clock of work, which must track time: in the narrow 6-D problems a search that
    /// had grown large trees scanned them for most of an iteration's time, and a clock without
    /// them left the race waiting milliseconds for it.
    #[inline]
    fn last_query_cost(&self, len: usize, dimension: usize) -> u64 {
        (len as u64).saturating_mul(dimension as u64)
    }

    /// The nearest state and its squared distance to `q` (structures that compute the distance
    /// anyway return theirs, equal to [`StateSpace::distance_squared`] up to rounding).
    #[inline]
    fn nearest_with_distance<S: StateSpace>(
        &mut self,
        space: &S,
        data: &[f64],
        q: &[f64],
    ) -> (usize, f64) {
        let id = self.nearest(space, data, q);
        let d = q.len();
        (id, space.distance_squared(&data[id * d..(id + 1) * d], q))
    }
}

/// Exact nearest neighbour by scanning every state.
#[derive(Debug, Default, Clone)]
pub struct LinearScan;

#[inline]
fn scan<S: StateSpace>(space: &S, data: &[f64], q: &[f64]) -> usize {
    let d = q.len();
    let mut best = f64::INFINITY;
    let mut best_id = 0;
    for (i, s) in data.chunks_exact(d).enumerate() {
        let dist = space.distance_squared(s, q);
        if dist < best {
            best = dist;
            best_id = i;
        }
    }
    best_id
}

impl NearestNeighbors for LinearScan {
    fn clear(&mut self) {}

    #[inline]
    fn insert<S: StateSpace>(&mut self, _space: &S, _data: &[f64], _id: usize) {}

    #[inline]
    fn nearest<S: StateSpace>(&mut self, space: &S, data: &[f64], q: &[f64]) -> usize {
        scan(space, data, q)
    }
}

const NONE: u32 = u32::MAX;

/// Points per block of the structure-of-arrays copy: 4 × f64 is one AVX2 register.
const LANES: usize = 4;

/// A structure-of-arrays copy of the states, in blocks of 4 states (`blocks[b·d + k]` holds
/// coordinate k of states 4b..4b+3, scaled by √wₖ so the weighted metric becomes the plain
/// one), so that a linear scan vectorises across states; the dimension is a const generic for
/// d ≤ 8, which unrolls the coordinate loop. Padding lanes hold +∞ (never nearest).
#[derive(Debug, Default, Clone)]
pub struct SoaScan {
    blocks: Vec<[f64; LANES]>,
    len: usize,
    scale: Vec<f64>,
    unit: bool,
    query: Vec<f64>,
}

#[inline(always)]
fn soa_kernel<const D: usize>(blocks: &[[f64; LANES]], q: &[f64]) -> (usize, f64) {
    let mut qa = [0.0; D];
    qa.copy_from_slice(&q[..D]);
    let mut best = [f64::INFINITY; LANES];
    let mut best_block = [0usize; LANES];
    for (b, rows) in blocks.chunks_exact(D).enumerate() {
        let mut acc = [0.0; LANES];
        for k in 0..D {
            let row = rows[k];
            for lane in 0..LANES {
                let e = row[lane] - qa[k];
                acc[lane] += e * e;
            }
        }
        for lane in 0..LANES {
            let better = acc[lane] < best[lane];
            best[lane] = if better { acc[lane] } else { best[lane] };
            best_block[lane] = if better { b } else { best_block[lane] };
        }
    }
    reduce_lanes(&best, &best_block)
}

#[inline(always)]
fn soa_kernel_dyn(blocks: &[[f64; LANES]], q: &[f64]) -> (usize, f64) {
    let d = q.len();
    let mut best = [f64::INFINITY; LANES];
    let mut best_block = [0usize; LANES];
    for (b, rows) in blocks.chunks_exact(d).enumerate() {
        let mut acc = [0.0; LANES];
        for (row, &x) in rows.iter().zip(q) {
            for lane in 0..LANES {
                let e = row[lane] - x;
                acc[lane] += e * e;
            }
        }
        for lane in 0..LANES {
            if acc[lane] < best[lane] {
                best[lane] = acc[lane];
                best_block[lane] = b;
            }
        }
    }
    reduce_lanes(&best, &best_block)
}

/// The lowest state index among the lanes' minima (ties resolve to the first state, as a plain
/// scan does): the smallest distance, then the smallest index holding it.
#[inline(always)]
fn reduce_lanes(best: &[f64; LANES], best_block: &[usize; LANES]) -> (usize, f64) {
    let dist = best[0].min(best[1]).min(best[2].min(best[3]));
    let mut id = usize::MAX;
    for lane in 0..LANES {
        let cand = best_block[lane] * LANES + lane;
        id = if best[lane] <= dist { id.min(cand) } else { id };
    }
    (if id == usize::MAX { 0 } else { id }, dist)
}

impl SoaScan {
    fn push(&mut self, s: &[f64], w: Option<&[f64]>) {
        let d = s.len();
        if self.len == 0 {
            self.scale.clear();
            match w {
                Some(w) => self.scale.extend(w.iter().map(|x| x.sqrt())),
                None => self.scale.resize(d, 1.0),
            }
            self.unit = self.scale.iter().all(|&x| x.to_bits() == 1f64.to_bits());
            self.query.resize(d, 0.0);
        }
        let (b, lane) = (self.len / LANES, self.len % LANES);
        if lane == 0 {
            self.blocks.resize((b + 1) * d, [f64::INFINITY; LANES]);
        }
        for (k, (&x, &sc)) in s.iter().zip(&self.scale).enumerate() {
            self.blocks[b * d + k][lane] = x * sc;
        }
        self.len += 1;
    }

    /// The nearest state and its squared (weighted) distance.
    #[inline]
    fn nearest_scaled(&mut self, q: &[f64]) -> (usize, f64) {
        let q = if self.unit {
            q
        } else {
            for ((o, &x), &sc) in self.query.iter_mut().zip(q).zip(&self.scale) {
                *o = x * sc;
            }
            &self.query[..]
        };
        soa_scan(&self.blocks, q)
    }
}

/// The scan of [`SoaScan`]: compiled for AVX2 (one instruction per 4 × f64 block) when the
/// CPU has it, else for the default target (two SSE2 instructions). The same IEEE operations
/// in the same order, so the same answer bit for bit (tested).
#[inline]
fn soa_scan(blocks: &[[f64; LANES]], q: &[f64]) -> (usize, f64) {
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the running CPU has AVX2 (checked just above; the check is a cached load).
        return unsafe { soa_scan_avx2(blocks, q) };
    }
    soa_scan_portable(blocks, q)
}

/// [`soa_scan_portable`] compiled for AVX2.
///
/// # Safety
/// The CPU must support AVX2.
#[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
#[target_feature(enable = "avx2")]
unsafe fn soa_scan_avx2(blocks: &[[f64; LANES]], q: &[f64]) -> (usize, f64) {
    soa_scan_portable(blocks, q)
}

/// The nearest block lane, by dimension (the kernels unroll up to 8).
#[inline(always)]
fn soa_scan_portable(blocks: &[[f64; LANES]], q: &[f64]) -> (usize, f64) {
    match q.len() {
        1 => soa_kernel::<1>(blocks, q),
        2 => soa_kernel::<2>(blocks, q),
        3 => soa_kernel::<3>(blocks, q),
        4 => soa_kernel::<4>(blocks, q),
        5 => soa_kernel::<5>(blocks, q),
        6 => soa_kernel::<6>(blocks, q),
        7 => soa_kernel::<7>(blocks, q),
        8 => soa_kernel::<8>(blocks, q),
        _ => soa_kernel_dyn(blocks, q),
    }
}

impl NearestNeighbors for SoaScan {
    fn clear(&mut self) {
        self.blocks.clear();
        self.len = 0;
    }

    #[inline]
    fn insert<S: StateSpace>(&mut self, space: &S, data: &[f64], id: usize) {
        let d = space.dimension();
        self.push(&data[id * d..(id + 1) * d], space.axis_weights());
    }

    #[inline]
    fn nearest<S: StateSpace>(&mut self, space: &S, data: &[f64], q: &[f64]) -> usize {
        self.nearest_with_distance(space, data, q).0
    }

    #[inline]
    fn nearest_with_distance<S: StateSpace>(
        &mut self,
        space: &S,
        data: &[f64],
        q: &[f64],
    ) -> (usize, f64) {
        if space.axis_weights().is_some() && self.len * q.len() == data.len() && self.len > 0 {
            self.nearest_scaled(q)
        } else {
            let id = scan(space, data, q);
            let d = q.len();
            (id, space.distance_squared(&data[id * d..(id + 1) * d], q))
        }
    }
}

/// An incremental point kd-tree (each state is a node splitting on coordinate `depth mod d`),
/// exact for metrics `sqrt(Σ wᵢ Δᵢ²)` ([`StateSpace::axis_weights`]); other metrics, and trees
/// of fewer than [`defaults::KD_LEAF_SCAN`] states, are scanned linearly.
///
/// RRT states arrive in random order, which keeps the tree balanced enough without rebuilding.
/// Queries use an explicit stack kept between calls, so they allocate nothing once warm.
#[derive(Debug, Default, Clone)]
pub struct KdTree {
    soa: SoaScan,
    left: Vec<u32>,
    right: Vec<u32>,
    axis: Vec<u8>,
    stack: Vec<(u32, f64)>,
    /// States the last query compared with the query point (all of them when it scanned).
    compared: usize,
}

impl NearestNeighbors for KdTree {
    fn clear(&mut self) {
        self.soa.clear();
        self.left.clear();
        self.right.clear();
        self.axis.clear();
    }

    fn insert<S: StateSpace>(&mut self, _space: &S, data: &[f64], id: usize) {
        let d = _space.dimension();
        debug_assert_eq!(id, self.left.len());
        if id < defaults::KD_LEAF_SCAN {
            self.soa
                .push(&data[id * d..(id + 1) * d], _space.axis_weights());
        }
        self.left.push(NONE);
        self.right.push(NONE);
        if id == 0 {
            self.axis.push(0);
            return;
        }
        let q = &data[id * d..(id + 1) * d];
        let mut node = 0usize;
        loop {
            let ax = self.axis[node] as usize;
            let go_left = q[ax] < data[node * d + ax];
            let child = if go_left {
                self.left[node]
            } else {
                self.right[node]
            };
            if child == NONE {
                if go_left {
                    self.left[node] = id as u32;
                } else {
                    self.right[node] = id as u32;
                }
                self.axis.push(((ax + 1) % d) as u8);
                return;
            }
            node = child as usize;
        }
    }

    fn last_query_cost(&self, _len: usize, dimension: usize) -> u64 {
        (self.compared as u64).saturating_mul(dimension as u64)
    }

    fn nearest<S: StateSpace>(&mut self, space: &S, data: &[f64], q: &[f64]) -> usize {
        let d = q.len();
        let n = self.left.len();
        self.compared = data.len() / d.max(1);
        let Some(w) = space.axis_weights() else {
            return scan(space, data, q);
        };
        if n != data.len() / d || d > usize::from(u8::MAX) {
            return scan(space, data, q);
        }
        if n <= defaults::KD_LEAF_SCAN {
            return self.soa.nearest_scaled(q).0;
        }
        let mut best = f64::INFINITY;
        let mut best_id = 0usize;
        self.compared = 0;
        self.stack.clear();
        self.stack.push((0, 0.0));
        while let Some((node, bound)) = self.stack.pop() {
            if bound >= best {
                continue;
            }
            self.compared += 1;
            let node = node as usize;
            let p = &data[node * d..(node + 1) * d];
            let dist = space.distance_squared(p, q);
            if dist < best {
                best = dist;
                best_id = node;
            }
            let ax = self.axis[node] as usize;
            let diff = q[ax] - p[ax];
            let (near, far) = if diff < 0.0 {
                (self.left[node], self.right[node])
            } else {
                (self.right[node], self.left[node])
            };
            if far != NONE {
                let b = w[ax] * diff * diff;
                if b < best {
                    self.stack.push((far, bound.max(b)));
                }
            }
            if near != NONE {
                self.stack.push((near, bound));
            }
        }
        best_id
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::RealVectorSpace;
    use rand::{Rng, SeedableRng};

    /// The AVX2 copy of the scan (when the CPU has it; else the test checks the dispatch
    /// alone) finds the same state and distance, bit for bit, as the portable one.
    #[test]
    fn the_avx2_and_portable_scans_agree() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        for d in 1..=10 {
            for blocks_of_four in [1, 3, 17] {
                let blocks: Vec<[f64; LANES]> = (0..blocks_of_four * d)
                    .map(|_| std::array::from_fn(|_| rng.random_range(-1.0..1.0)))
                    .collect();
                let q: Vec<f64> = (0..d).map(|_| rng.random_range(-1.0..1.0)).collect();
                let (i, d2) = soa_scan_portable(&blocks, &q);
                let (j, e2) = soa_scan(&blocks, &q);
                assert_eq!((i, d2.to_bits()), (j, e2.to_bits()), "d = {d}");
                #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
                if std::is_x86_feature_detected!("avx2") {
                    // SAFETY: checked just above.
                    let (k, f2) = unsafe { soa_scan_avx2(&blocks, &q) };
                    assert_eq!((i, d2.to_bits()), (k, f2.to_bits()), "d = {d}");
                }
            }
        }
    }

    #[test]
    fn kd_tree_agrees_with_scan() {
        for d in [1usize, 2, 3, 7] {
            let space = RealVectorSpace::with_weights(
                vec![-1.0; d],
                vec![1.0; d],
                (1..=d).map(|i| i as f64).collect(),
            )
            .unwrap();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(d as u64);
            let mut data = Vec::new();
            let mut kd = KdTree::default();
            let mut soa = SoaScan::default();
            let mut q = vec![0.0; d];
            for id in 0..600 {
                let mut s = vec![0.0; d];
                space.sample_uniform(&mut rng, &mut s);
                if id % 7 == 0 && id > 0 {
                    // duplicates and near-duplicates, as CONNECT produces
                    s.copy_from_slice(&data[(id - 1) * d..id * d]);
                }
                data.extend_from_slice(&s);
                kd.insert(&space, &data, id);
                soa.insert(&space, &data, id);
                for _ in 0..3 {
                    space.sample_uniform(&mut rng, &mut q);
                    if rng.random::<f64>() < 0.1 {
                        q.copy_from_slice(&s);
                    }
                    let a = kd.nearest(&space, &data, &q);
                    let b = LinearScan.nearest(&space, &data, &q);
                    let c = soa.nearest(&space, &data, &q);
                    assert_eq!(
                        c, b,
                        "d={d} id={id}: soa scan and scan pick the same (first) state"
                    );
                    let da = space.distance_squared(&data[a * d..(a + 1) * d], &q);
                    let db = space.distance_squared(&data[b * d..(b + 1) * d], &q);
                    assert!(da <= db, "d={d} id={id}: kd {da} vs scan {db}");
                }
            }
        }
    }
}
