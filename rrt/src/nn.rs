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

/// A structure-of-arrays copy of the states, in blocks of 4 states (`blocks[b·d + k]`
/// holds coordinate k of states 4b..4b+3), so that a linear scan vectorises across states.
/// Padding lanes hold +∞ (never nearest).
#[derive(Debug, Default, Clone)]
pub struct SoaScan {
    blocks: Vec<[f64; LANES]>,
    len: usize,
}

impl SoaScan {
    fn push(&mut self, s: &[f64]) {
        let d = s.len();
        let (b, lane) = (self.len / LANES, self.len % LANES);
        if lane == 0 {
            self.blocks.resize((b + 1) * d, [f64::INFINITY; LANES]);
        }
        for (k, &x) in s.iter().enumerate() {
            self.blocks[b * d + k][lane] = x;
        }
        self.len += 1;
    }

    #[inline]
    fn nearest_weighted(&self, w: &[f64], q: &[f64]) -> usize {
        let d = q.len();
        let mut best = [f64::INFINITY; LANES];
        let mut best_id = [0usize; LANES];
        for (b, rows) in self.blocks.chunks_exact(d).enumerate() {
            let mut acc = [0.0; LANES];
            for ((row, &x), &wk) in rows.iter().zip(q).zip(w) {
                for lane in 0..LANES {
                    let e = row[lane] - x;
                    acc[lane] += wk * e * e;
                }
            }
            for lane in 0..LANES {
                if acc[lane] < best[lane] {
                    best[lane] = acc[lane];
                    best_id[lane] = b * LANES + lane;
                }
            }
        }
        let mut id = best_id[0];
        let mut dist = best[0];
        for lane in 1..LANES {
            if best[lane] < dist || (best[lane] <= dist && best_id[lane] < id) {
                dist = best[lane];
                id = best_id[lane];
            }
        }
        id
    }
}

impl NearestNeighbors for SoaScan {
    fn clear(&mut self) {
        self.blocks.clear();
        self.len = 0;
    }

    #[inline]
    fn insert<S: StateSpace>(&mut self, _space: &S, data: &[f64], id: usize) {
        let d = data.len() / (id + 1);
        self.push(&data[id * d..(id + 1) * d]);
    }

    #[inline]
    fn nearest<S: StateSpace>(&mut self, space: &S, data: &[f64], q: &[f64]) -> usize {
        match space.axis_weights() {
            Some(w) if self.len * q.len() == data.len() => self.nearest_weighted(w, q),
            _ => scan(space, data, q),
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
            self.soa.push(&data[id * d..(id + 1) * d]);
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

    fn nearest<S: StateSpace>(&mut self, space: &S, data: &[f64], q: &[f64]) -> usize {
        let d = q.len();
        let n = self.left.len();
        let Some(w) = space.axis_weights() else {
            return scan(space, data, q);
        };
        if n != data.len() / d || d > usize::from(u8::MAX) {
            return scan(space, data, q);
        }
        if n <= defaults::KD_LEAF_SCAN {
            return self.soa.nearest_weighted(w, q);
        }
        let mut best = f64::INFINITY;
        let mut best_id = 0usize;
        self.stack.clear();
        self.stack.push((0, 0.0));
        while let Some((node, bound)) = self.stack.pop() {
            if bound >= best {
                continue;
            }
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
