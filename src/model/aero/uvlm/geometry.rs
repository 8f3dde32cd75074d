//! The lattice of one flat rectangular wing (the right one of the pair): ring vortices with
//! their leading segment on the panel's quarter chord and the collocation point at its three
//! quarter chord, the last ring's trailing segment a quarter panel behind the trailing edge
//! (Katz & Plotkin 2001, §12.3 and §13.12), in the wing's own frame ([`super::motion`]
//! places it in the body frame).

use super::kernel::Vec3;

/// The right wing's lattice in its own frame (z = 0): `chordwise` × `spanwise` panels of
/// equal size, root at y = `root_gap_m`.
#[derive(Debug, Clone, PartialEq)]
pub struct Lattice {
    pub chordwise: usize,
    pub spanwise: usize,
    pub chord_m: f64,
    pub length_m: f64,
    /// Ring vertices, (chordwise + 1) × (spanwise + 1), row-major (chordwise index outer).
    pub vertices: Vec<Vec3>,
    /// Collocation points, chordwise × spanwise, row-major (as the rings).
    pub collocation: Vec<Vec3>,
    /// Panel area (m²), the same for every panel.
    pub panel_area_m2: f64,
    /// The bound segments, each shared by at most two rings.
    pub segments: Vec<BoundSegment>,
}

/// A straight bound segment between two ring vertices: its net circulation is
/// Γ[plus] − Γ[minus] (absent rings count zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundSegment {
    pub a: usize,
    pub b: usize,
    pub plus: Option<usize>,
    pub minus: Option<usize>,
    /// Whether this is a trailing-edge segment (the last rings' trailing side), which the
    /// first wake row's leading segment overlies.
    pub trailing_edge: bool,
}

impl Lattice {
    /// The lattice of a `chord_m` × `length_m` flat plate (m), root at y = `root_gap_m`.
    pub fn new(
        chordwise: usize,
        spanwise: usize,
        chord_m: f64,
        length_m: f64,
        root_gap_m: f64,
    ) -> Self {
        let (m, n) = (chordwise, spanwise);
        let dc = chord_m / m as f64;
        let db = length_m / n as f64;
        let y = |j: usize| root_gap_m + db * j as f64;
        let mut vertices = Vec::with_capacity((m + 1) * (n + 1));
        for i in 0..=m {
            for j in 0..=n {
                vertices.push([dc * (i as f64 + 0.25), y(j), 0.0]);
            }
        }
        let mut collocation = Vec::with_capacity(m * n);
        for i in 0..m {
            for j in 0..n {
                collocation.push([dc * (i as f64 + 0.75), y(j) + 0.5 * db, 0.0]);
            }
        }
        Self {
            chordwise: m,
            spanwise: n,
            chord_m,
            length_m,
            vertices,
            collocation,
            panel_area_m2: dc * db,
            segments: bound_segments(m, n),
        }
    }

    /// Rings (= panels).
    pub fn rings(&self) -> usize {
        self.chordwise * self.spanwise
    }

    /// The index of ring (i chordwise, j spanwise).
    pub fn ring(&self, i: usize, j: usize) -> usize {
        i * self.spanwise + j
    }

    /// The index of vertex (i, j).
    pub fn vertex(&self, i: usize, j: usize) -> usize {
        i * (self.spanwise + 1) + j
    }

    /// The trailing-edge vertex row (the last ring row's trailing side).
    pub fn trailing_edge(&self) -> impl Iterator<Item = usize> + '_ {
        (0..=self.spanwise).map(|j| self.vertex(self.chordwise, j))
    }
}

/// The shared segments of an m × n ring lattice: spanwise ones on each vertex row, chordwise
/// ones on each vertex column. Ring (i, j) runs (i, j) → (i, j+1) → (i+1, j+1) → (i+1, j):
/// positive Γ then lifts (the leading segment points along +y) with the normal +z.
fn bound_segments(m: usize, n: usize) -> Vec<BoundSegment> {
    let ring = |i: usize, j: usize| i * n + j;
    let vertex = |i: usize, j: usize| i * (n + 1) + j;
    let mut out = Vec::with_capacity((m + 1) * n + m * (n + 1));
    for i in 0..=m {
        for j in 0..n {
            out.push(BoundSegment {
                a: vertex(i, j),
                b: vertex(i, j + 1),
                plus: (i < m).then(|| ring(i, j)),
                minus: (i > 0).then(|| ring(i - 1, j)),
                trailing_edge: i == m,
            });
        }
    }
    for j in 0..=n {
        for i in 0..m {
            out.push(BoundSegment {
                a: vertex(i, j),
                b: vertex(i + 1, j),
                plus: (j > 0).then(|| ring(i, j - 1)),
                minus: (j < n).then(|| ring(i, j)),
                trailing_edge: false,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_ring_side_is_one_shared_segment_with_the_right_sign() {
        let l = Lattice::new(3, 4, 0.01, 0.04, 0.0);
        assert_eq!(l.segments.len(), 4 * 4 + 3 * 5);
        // Each ring has four sides: twice +1 (leading, outer) and twice −1.
        let mut count = vec![(0, 0); l.rings()];
        for s in &l.segments {
            if let Some(r) = s.plus {
                count[r].0 += 1;
            }
            if let Some(r) = s.minus {
                count[r].1 += 1;
            }
        }
        assert!(count.iter().all(|&c| c == (2, 2)), "{count:?}");
        assert_eq!(l.segments.iter().filter(|s| s.trailing_edge).count(), 4);
        let te = l.vertices[l.vertex(3, 0)][0];
        assert!((te - 0.01 * (1.0 + 0.25 / 3.0)).abs() < 1e-15);
    }
}
