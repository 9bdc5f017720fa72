//! Coherent orientation of a triangle list.
//!
//! Two faces sharing an edge `{a, b}` are coherently oriented when they traverse it in opposite
//! directions (`a → b` in one, `b → a` in the other). Only **manifold edges**, used by exactly two
//! faces that each have three distinct vertices, link faces here; edges with more faces are left
//! alone (they stay non-manifold). Per connected component of that adjacency a breadth-first walk
//! from the component's first face (in file order) decides for every face whether it must be
//! reversed. If some edge then still joins two faces in the same direction, the component is not
//! orientable (a Möbius strip) and none of its faces is flipped. Otherwise, of the two coherent
//! orientations the one that flips fewer faces is kept (ties keep the first face's).
//!
//! Edges are found by sorting directed edge keys (no hash map), so the result is deterministic.

/// For every face, whether reversing it makes the mesh coherent; `None` when no face needs it.
pub(super) fn coherent_flips(num_vertices: usize, faces: &[[u32; 3]]) -> Option<Vec<bool>> {
    let _ = num_vertices;
    let nf = faces.len();
    let ok = |f: &[u32; 3]| f[0] != f[1] && f[1] != f[2] && f[0] != f[2];
    // (undirected key, face, forward?) for every edge of every proper face.
    let mut half: Vec<(u64, u32)> = Vec::with_capacity(3 * nf);
    for (fi, f) in faces.iter().enumerate() {
        if !ok(f) {
            continue;
        }
        for k in 0..3 {
            let (a, b) = (f[k], f[(k + 1) % 3]);
            let (lo, hi, fwd) = if a < b { (a, b, 1) } else { (b, a, 0) };
            half.push((
                (u64::from(lo) << 32) | u64::from(hi),
                ((fi as u32) << 1) | fwd,
            ));
        }
    }
    half.sort_unstable();
    // Adjacency over manifold edges: (neighbour, same_direction).
    let mut pairs: Vec<(u32, u32, bool)> = Vec::new();
    let mut i = 0;
    let mut any_same = false;
    while i < half.len() {
        let mut j = i + 1;
        while j < half.len() && half[j].0 == half[i].0 {
            j += 1;
        }
        if j - i == 2 {
            let (f1, d1) = (half[i].1 >> 1, half[i].1 & 1);
            let (f2, d2) = (half[i + 1].1 >> 1, half[i + 1].1 & 1);
            if f1 != f2 {
                pairs.push((f1, f2, d1 == d2));
                any_same |= d1 == d2;
            }
        }
        i = j;
    }
    if !any_same {
        return None;
    }
    drop(half);
    // CSR adjacency.
    let mut offsets = vec![0u32; nf + 1];
    for &(a, b, _) in &pairs {
        offsets[a as usize + 1] += 1;
        offsets[b as usize + 1] += 1;
    }
    for f in 0..nf {
        offsets[f + 1] += offsets[f];
    }
    let mut fill = offsets.clone();
    let mut adj = vec![(0u32, false); offsets[nf] as usize];
    for &(a, b, same) in &pairs {
        adj[fill[a as usize] as usize] = (b, same);
        fill[a as usize] += 1;
        adj[fill[b as usize] as usize] = (a, same);
        fill[b as usize] += 1;
    }
    drop(pairs);
    const UNSEEN: u8 = 2;
    let mut state = vec![UNSEEN; nf]; // 0 keep, 1 flip
    let mut flips = vec![false; nf];
    let mut queue: Vec<u32> = Vec::new();
    let mut any = false;
    for seed in 0..nf {
        if state[seed] != UNSEEN {
            continue;
        }
        queue.clear();
        queue.push(seed as u32);
        state[seed] = 0;
        let mut head = 0;
        let mut orientable = true;
        while head < queue.len() {
            let f = queue[head] as usize;
            head += 1;
            for &(g, same) in &adj[offsets[f] as usize..offsets[f + 1] as usize] {
                // Same direction: g must differ from f in flip state; opposite: equal.
                let want = state[f] ^ u8::from(same);
                if state[g as usize] == UNSEEN {
                    state[g as usize] = want;
                    queue.push(g);
                } else if state[g as usize] != want {
                    orientable = false;
                }
            }
        }
        if !orientable {
            continue;
        }
        let flipped = queue.iter().filter(|&&f| state[f as usize] == 1).count();
        let invert = 2 * flipped > queue.len();
        for &f in &queue {
            let flip = (state[f as usize] == 1) != invert;
            flips[f as usize] = flip;
            any |= flip;
        }
    }
    any.then_some(flips)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flips_the_odd_face_of_a_tetrahedron() {
        let mut f = vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
        assert!(coherent_flips(4, &f).is_none());
        f[2] = [1, 3, 2];
        let flips = coherent_flips(4, &f).unwrap();
        assert_eq!(flips, vec![false, false, true, false]);
        // If the first face is the odd one, the majority still wins.
        let g = vec![[0, 1, 2], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
        assert_eq!(
            coherent_flips(4, &g).unwrap(),
            vec![true, false, false, false]
        );
    }

    #[test]
    fn mobius_strip_is_left_alone() {
        // Bottom vertices 0..n, top n..2n, quads (b_i, b_i+1, t_i+1, t_i), the last one twisted.
        let n = 8u32;
        let mut faces = Vec::new();
        for i in 0..n - 1 {
            faces.push([i, i + 1, n + i + 1]);
            faces.push([i, n + i + 1, n + i]);
        }
        faces.push([n - 1, n, 0]);
        faces.push([n - 1, 0, 2 * n - 1]);
        assert!(coherent_flips(2 * n as usize, &faces).is_none());
        faces[3] = [faces[3][0], faces[3][2], faces[3][1]];
        assert!(coherent_flips(2 * n as usize, &faces).is_none());
    }
}
