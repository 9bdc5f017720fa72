//! A bounding-volume hierarchy for exact nearest-primitive queries.
//!
//! # Method
//! Top-down median split: a node's primitives are divided at the median of their box centres
//! along the longest axis of the centres' extent (`select_nth_unstable`, deterministic), down to
//! leaves of at most [`LEAF_SIZE`] primitives. Nodes are stored in depth-first order (the left
//! child follows its parent), each with its axis-aligned box. A query keeps the best squared
//! distance found so far (optionally seeded by the caller with any upper bound, e.g. the distance
//! to a primitive known to be close) and visits the nearer child first, pruning every node whose
//! box is not nearer than the best: the answer is the exact minimum over all primitives.
//!
//! # Conventions
//! Distances are squared Euclidean distances in the mesh's units. The hierarchy depends only on
//! the primitives (not on threads), and the minimum of exactly computed distances does not
//! depend on the order of the visit, so answers are deterministic.

use glam::DVec3;

/// Maximum number of primitives in a leaf.
pub const LEAF_SIZE: usize = 4;

#[derive(Debug, Clone, Copy)]
struct Node {
    lo: DVec3,
    hi: DVec3,
    /// Leaf: first primitive slot; inner node: index of the right child.
    index: u32,
    /// Number of primitives of a leaf; 0 for an inner node.
    count: u32,
}

/// The hierarchy over `n` primitives given by their boxes; primitives are referred to by their
/// original index.
#[derive(Debug, Clone, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// Original primitive indices in leaf order.
    order: Vec<u32>,
}

/// Squared distance from `p` to the box `[lo, hi]` (0 inside).
#[inline]
pub fn box_distance2(p: DVec3, lo: DVec3, hi: DVec3) -> f64 {
    let d = (lo - p).max(p - hi).max(DVec3::ZERO);
    d.length_squared()
}

impl Bvh {
    /// Builds the hierarchy over primitives with boxes `boxes[i] = (lo, hi)`.
    pub fn new(boxes: &[(DVec3, DVec3)]) -> Self {
        let mut order: Vec<u32> = (0..boxes.len() as u32).collect();
        let centres: Vec<DVec3> = boxes.iter().map(|(lo, hi)| (*lo + *hi) * 0.5).collect();
        let nodes = if boxes.is_empty() {
            Vec::new()
        } else {
            build_parallel(&mut order, 0, boxes, &centres)
        };
        Bvh { nodes, order }
    }

    /// Number of primitives.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// Whether there are no primitives.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// Original primitive indices in leaf order: slot `s` holds primitive `order()[s]`. Storing
    /// primitive data in this order keeps a leaf's primitives together in memory.
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// Least squared distance from `p` over all primitives, where `dist2(s, p)` is the squared
    /// distance to the primitive in slot `s` (see [`Bvh::order`]); `bound` is an upper bound known in advance (e.g. `f64::INFINITY`,
    /// or a distance already computed to one of the primitives). Returns `bound` when no
    /// primitive is nearer (and `f64::INFINITY` for an empty hierarchy without a bound).
    pub fn nearest(&self, p: DVec3, bound: f64, dist2: impl Fn(usize, DVec3) -> f64) -> f64 {
        let mut best = bound;
        if self.nodes.is_empty() {
            return best;
        }
        let root = &self.nodes[0];
        let d0 = box_distance2(p, root.lo, root.hi);
        if d0 >= best {
            return best;
        }
        let mut stack: [(u32, f64); 64] = [(0, 0.0); 64];
        let mut top = 0usize;
        stack[top] = (0, d0);
        top += 1;
        while top > 0 {
            top -= 1;
            let (ni, d) = stack[top];
            if d >= best {
                continue;
            }
            let node = &self.nodes[ni as usize];
            if node.count > 0 {
                let s = node.index as usize;
                for slot in s..s + node.count as usize {
                    let dp = dist2(slot, p);
                    if dp < best {
                        best = dp;
                    }
                }
                continue;
            }
            let (l, r) = (ni + 1, node.index);
            let (nl, nr) = (&self.nodes[l as usize], &self.nodes[r as usize]);
            let dl = box_distance2(p, nl.lo, nl.hi);
            let dr = box_distance2(p, nr.lo, nr.hi);
            // push the farther child first so that the nearer one is visited next
            let (first, second) = if dl <= dr {
                ((r, dr), (l, dl))
            } else {
                ((l, dl), (r, dr))
            };
            if first.1 < best {
                stack[top] = first;
                top += 1;
            }
            if second.1 < best {
                stack[top] = second;
                top += 1;
            }
        }
        best
    }
}

/// Subtrees with more primitives than this are built by two threads (`rayon::join`).
const PARALLEL_BUILD: usize = 1 << 16;

/// Bounds of the primitives' boxes and of their centres.
fn bounds(order: &[u32], boxes: &[(DVec3, DVec3)], centres: &[DVec3]) -> [DVec3; 4] {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    let (mut clo, mut chi) = (lo, hi);
    for &i in order {
        let (a, b) = boxes[i as usize];
        lo = lo.min(a);
        hi = hi.max(b);
        let c = centres[i as usize];
        clo = clo.min(c);
        chi = chi.max(c);
    }
    [lo, hi, clo, chi]
}

/// Sorts `order` so that its first half has the smaller centres along the longest axis.
fn split(order: &mut [u32], clo: DVec3, chi: DVec3, centres: &[DVec3]) -> usize {
    let ext = chi - clo;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mid = order.len() / 2;
    order.select_nth_unstable_by(mid, |&a, &b| {
        centres[a as usize][axis]
            .total_cmp(&centres[b as usize][axis])
            .then(a.cmp(&b))
    });
    mid
}

/// Builds the subtree over `order` (slots from `offset`) as its own node list (node indices
/// relative to the list). The result is the same as the sequential build's: the two halves of a
/// large node are built on two threads and concatenated.
fn build_parallel(
    order: &mut [u32],
    offset: usize,
    boxes: &[(DVec3, DVec3)],
    centres: &[DVec3],
) -> Vec<Node> {
    if order.len() <= PARALLEL_BUILD {
        let mut nodes = Vec::with_capacity(2 * order.len() / LEAF_SIZE + 1);
        build(&mut nodes, order, offset, boxes, centres);
        return nodes;
    }
    let [lo, hi, clo, chi] = bounds(order, boxes, centres);
    let mid = split(order, clo, chi, centres);
    let (left, right) = order.split_at_mut(mid);
    let (l, r) = rayon::join(
        || build_parallel(left, offset, boxes, centres),
        || build_parallel(right, offset + mid, boxes, centres),
    );
    let mut nodes = Vec::with_capacity(1 + l.len() + r.len());
    let right_start = 1 + l.len();
    nodes.push(Node {
        lo,
        hi,
        index: right_start as u32,
        count: 0,
    });
    let shift = |mut n: Node, by: usize| {
        if n.count == 0 {
            n.index += by as u32;
        }
        n
    };
    nodes.extend(l.into_iter().map(|n| shift(n, 1)));
    nodes.extend(r.into_iter().map(|n| shift(n, right_start)));
    nodes
}

/// Builds the subtree over `order[..]` (slots starting at `offset`) into `nodes`, with node
/// indices relative to the start of `nodes`; returns its node index.
fn build(
    nodes: &mut Vec<Node>,
    order: &mut [u32],
    offset: usize,
    boxes: &[(DVec3, DVec3)],
    centres: &[DVec3],
) -> usize {
    let [lo, hi, clo, chi] = bounds(order, boxes, centres);
    let me = nodes.len();
    nodes.push(Node {
        lo,
        hi,
        index: offset as u32,
        count: order.len() as u32,
    });
    if order.len() <= LEAF_SIZE {
        return me;
    }
    let mid = split(order, clo, chi, centres);
    let (left, right) = order.split_at_mut(mid);
    build(nodes, left, offset, boxes, centres);
    let r = build(nodes, right, offset + mid, boxes, centres);
    nodes[me].index = r as u32;
    nodes[me].count = 0;
    me
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::StableRng;

    #[test]
    fn nearest_point_equals_brute_force() {
        let mut rng = StableRng::new(3);
        let pts: Vec<DVec3> = (0..500)
            .map(|_| DVec3::new(rng.uniform(), rng.uniform(), rng.uniform()))
            .collect();
        let bvh = Bvh::new(&pts.iter().map(|&p| (p, p)).collect::<Vec<_>>());
        let pts: Vec<DVec3> = bvh.order().iter().map(|&i| pts[i as usize]).collect();
        assert_eq!(bvh.len(), 500);
        for _ in 0..200 {
            let q = DVec3::new(
                rng.range(-0.5, 1.5),
                rng.range(-0.5, 1.5),
                rng.range(-0.5, 1.5),
            );
            let got = bvh.nearest(q, f64::INFINITY, |i, p| (pts[i] - p).length_squared());
            let bf = pts
                .iter()
                .map(|p| (*p - q).length_squared())
                .fold(f64::INFINITY, f64::min);
            assert_eq!(got, bf);
            // a loose bound changes nothing; a bound below the answer is returned as is
            assert_eq!(
                bvh.nearest(q, bf * 4.0 + 1e-9, |i, p| (pts[i] - p).length_squared()),
                bf
            );
            assert_eq!(
                bvh.nearest(q, bf * 0.5, |i, p| (pts[i] - p).length_squared()),
                bf * 0.5
            );
        }
        // many identical points still split into small leaves
        let same = vec![(DVec3::ONE, DVec3::ONE); 100];
        let b = Bvh::new(&same);
        assert_eq!(
            b.nearest(DVec3::ZERO, f64::INFINITY, |_, p| (DVec3::ONE - p)
                .length_squared()),
            3.0
        );
        assert_eq!(
            Bvh::new(&[]).nearest(DVec3::ZERO, f64::INFINITY, |_, _| 0.0),
            f64::INFINITY
        );
    }
}
