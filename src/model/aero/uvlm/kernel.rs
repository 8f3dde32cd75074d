//! The Biot–Savart kernel: the velocity a straight vortex segment induces (Katz & Plotkin
//! 2001, §10.4.5, Eq. 10.115), summed over many segments held in contiguous arrays, and the
//! mirror image of the wing pair (the left wing is the right one reflected in the plane
//! y = 0, so the flow is symmetric: v(p) = v_R(p) + S v_R(S p), S = diag(1, −1, 1)).

/// A point or vector in the body frame (m or m/s): x downstream along the root chord, y out
/// along the right wing, z up.
pub type Vec3 = [f64; 3];

/// Points on (or within `CORE_FRACTION` of a segment's length from) a segment's line get no
/// velocity from it: the line's own singular self-induction is excluded (the usual cut-off
/// of vortex-lattice codes, Katz & Plotkin 2001, §10.4.5).
pub const CORE_FRACTION: f64 = 1e-6;

/// Segments per block of [`Segments`]: the lanes the segment loop computes side by side.
const LANES: usize = 4;

/// [`LANES`] segments, field by field: a start, b − a, the cut-off of |r1 × r2|²,
/// (CORE_FRACTION |b − a|²)², and Γ. Unused lanes hold a zero segment, which induces
/// nothing (its cross product is zero, never above its zero cut-off).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Block {
    ax: [f64; LANES],
    ay: [f64; LANES],
    az: [f64; LANES],
    dx: [f64; LANES],
    dy: [f64; LANES],
    dz: [f64; LANES],
    cut: [f64; LANES],
    gamma: [f64; LANES],
}

impl Block {
    /// Each lane's velocity at `p` times 4π (Katz & Plotkin 2001, Eq. 10.115), in the form
    /// with one division: (r1 × r2) Γ (|r1| + |r2|) / (|r1||r2| (|r1||r2| + r1·r2)).
    #[inline(always)]
    fn velocities(&self, p: Vec3) -> [[f64; LANES]; 3] {
        // Every step is one operation on all lanes, so that each becomes vector
        // instructions.
        let r1x = lanes(|l| p[0] - self.ax[l]);
        let r1y = lanes(|l| p[1] - self.ay[l]);
        let r1z = lanes(|l| p[2] - self.az[l]);
        let r2x = lanes(|l| r1x[l] - self.dx[l]);
        let r2y = lanes(|l| r1y[l] - self.dy[l]);
        let r2z = lanes(|l| r1z[l] - self.dz[l]);
        let cx = lanes(|l| r1y[l] * r2z[l] - r1z[l] * r2y[l]);
        let cy = lanes(|l| r1z[l] * r2x[l] - r1x[l] * r2z[l]);
        let cz = lanes(|l| r1x[l] * r2y[l] - r1y[l] * r2x[l]);
        let n1 = lanes(|l| (r1x[l] * r1x[l] + r1y[l] * r1y[l] + r1z[l] * r1z[l]).sqrt());
        let n2 = lanes(|l| (r2x[l] * r2x[l] + r2y[l] * r2y[l] + r2z[l] * r2z[l]).sqrt());
        let dot12 = lanes(|l| r1x[l] * r2x[l] + r1y[l] * r2y[l] + r1z[l] * r2z[l]);
        let den = lanes(|l| n1[l] * n2[l] * (n1[l] * n2[l] + dot12[l]));
        let f = lanes(|l| self.gamma[l] * (n1[l] + n2[l]) / den[l]);
        // A select, not a branch: the discarded lane may hold a NaN (a point on the
        // segment's line, or a zero segment).
        let c2 = lanes(|l| cx[l] * cx[l] + cy[l] * cy[l] + cz[l] * cz[l]);
        let f = lanes(|l| if c2[l] > self.cut[l] { f[l] } else { 0.0 });
        [
            lanes(|l| f[l] * cx[l]),
            lanes(|l| f[l] * cy[l]),
            lanes(|l| f[l] * cz[l]),
        ]
    }

    /// Lane `l`'s velocity at `p` (m/s), 0 on its line: the influence-coefficient form
    /// Γ/(4π) (r1 × r2)/|r1 × r2|² d · (r1/|r1| − r2/|r2|) (Katz & Plotkin 2001, Eq. 10.115).
    fn lane_velocity(&self, l: usize, p: Vec3) -> Vec3 {
        let r1 = [p[0] - self.ax[l], p[1] - self.ay[l], p[2] - self.az[l]];
        let d = [self.dx[l], self.dy[l], self.dz[l]];
        let r2 = sub(r1, d);
        let c = cross(r1, r2);
        let c2 = dot(c, c);
        if c2 <= self.cut[l] {
            return [0.0; 3];
        }
        let along = dot(d, r1) / dot(r1, r1).sqrt() - dot(d, r2) / dot(r2, r2).sqrt();
        scale(c, 0.25 / std::f64::consts::PI * self.gamma[l] * along / c2)
    }
}

/// One value per lane.
#[inline(always)]
fn lanes(f: impl Fn(usize) -> f64) -> [f64; LANES] {
    std::array::from_fn(f)
}

/// Straight vortex segments a → b with circulation Γ (m²/s), in blocks of [`LANES`]
/// stored field by field, so that the sum over segments runs several at a time (a single
/// running sum cannot be vectorised without reordering it; [`LANES`] partial sums can).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Segments {
    blocks: Vec<Block>,
    len: usize,
}

impl Segments {
    /// No segments, room for `n`.
    pub fn with_capacity(n: usize) -> Self {
        Self {
            blocks: Vec::with_capacity(n.div_ceil(LANES)),
            len: 0,
        }
    }

    /// Add the segment a → b with circulation Γ (right-hand rule along a → b).
    pub fn push(&mut self, a: Vec3, b: Vec3, gamma: f64) {
        let d = sub(b, a);
        let l2 = dot(d, d);
        let lane = self.len % LANES;
        if lane == 0 {
            self.blocks.push(Block::default());
        }
        let block = self.blocks.last_mut().expect("a block was just pushed");
        block.ax[lane] = a[0];
        block.ay[lane] = a[1];
        block.az[lane] = a[2];
        block.dx[lane] = d[0];
        block.dy[lane] = d[1];
        block.dz[lane] = d[2];
        block.cut[lane] = (CORE_FRACTION * l2) * (CORE_FRACTION * l2);
        block.gamma[lane] = gamma;
        self.len += 1;
    }

    pub fn clear(&mut self) {
        self.blocks.clear();
        self.len = 0;
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Set one circulation (a fresh unit set for influence coefficients).
    pub fn set_gamma(&mut self, k: usize, gamma: f64) {
        assert!(k < self.len, "segment {k} of {}", self.len);
        self.blocks[k / LANES].gamma[k % LANES] = gamma;
    }

    /// The velocity (m/s) the segments induce at `p`: Biot–Savart of each straight segment,
    /// v = Γ/(4π) (r1 × r2) (|r1| + |r2|) / (|r1||r2| (|r1||r2| + r1·r2)), r1 = p − a,
    /// r2 = p − b (Katz & Plotkin 2001, Eq. 10.115, in the form with one division).
    pub fn velocity_at(&self, p: Vec3) -> Vec3 {
        let (v, _) = self.velocity_pair(p, p);
        v
    }

    /// The velocities at two points in one pass over the segments (a point and its mirror),
    /// in [`LANES`] partial sums added up at the end.
    fn velocity_pair(&self, p: Vec3, q: Vec3) -> (Vec3, Vec3) {
        let mut acc = [[0.0f64; LANES]; 6];
        for block in &self.blocks {
            let (u, v) = (block.velocities(p), block.velocities(q));
            for l in 0..LANES {
                for c in 0..3 {
                    acc[c][l] += u[c][l];
                    acc[c + 3][l] += v[c][l];
                }
            }
        }
        let s = 0.25 / std::f64::consts::PI;
        let total = |c: usize| s * acc[c].iter().sum::<f64>();
        (
            [total(0), total(1), total(2)],
            [total(3), total(4), total(5)],
        )
    }

    /// The velocity at `p` of each segment with its mirror image, into `out` (one per
    /// segment): the columns of an influence matrix.
    pub fn each_velocity_with_image(&self, p: Vec3, out: &mut [Vec3]) {
        let q = reflect(p);
        for (k, o) in out.iter_mut().enumerate().take(self.len) {
            let (block, l) = (&self.blocks[k / LANES], k % LANES);
            *o = add(
                block.lane_velocity(l, p),
                reflect(block.lane_velocity(l, q)),
            );
        }
    }

    /// The velocity at `p` of the segments and of their mirror image in y = 0.
    pub fn velocity_with_image(&self, p: Vec3) -> Vec3 {
        let (direct, image) = self.velocity_pair(p, reflect(p));
        add(direct, reflect(image))
    }

    /// [`Self::velocity_with_image`] at every point, into `out`; on two or more threads
    /// where the work is large and the target has threads (not on wasm32).
    pub fn velocities_with_image(&self, points: &[Vec3], out: &mut [Vec3]) {
        let work = points.len() * self.len();
        let threads = thread_count(work);
        if threads <= 1 {
            for (o, p) in out.iter_mut().zip(points) {
                *o = self.velocity_with_image(*p);
            }
            return;
        }
        parallel_velocities(self, points, out, threads);
    }
}

/// Segment–point pairs below which one thread is faster than starting more.
const PARALLEL_WORK: usize = 40_000;

#[cfg(not(target_arch = "wasm32"))]
fn thread_count(work: usize) -> usize {
    if work < PARALLEL_WORK {
        return 1;
    }
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
        .min(8)
}

#[cfg(target_arch = "wasm32")]
fn thread_count(_work: usize) -> usize {
    1
}

#[cfg(not(target_arch = "wasm32"))]
fn parallel_velocities(seg: &Segments, points: &[Vec3], out: &mut [Vec3], threads: usize) {
    let chunk = points.len().div_ceil(threads);
    std::thread::scope(|s| {
        for (o, p) in out.chunks_mut(chunk).zip(points.chunks(chunk)) {
            s.spawn(move || {
                for (o, p) in o.iter_mut().zip(p) {
                    *o = seg.velocity_with_image(*p);
                }
            });
        }
    });
}

#[cfg(target_arch = "wasm32")]
fn parallel_velocities(seg: &Segments, points: &[Vec3], out: &mut [Vec3], _threads: usize) {
    for (o, p) in out.iter_mut().zip(points) {
        *o = seg.velocity_with_image(*p);
    }
}

/// The reflection in the root plane y = 0.
pub fn reflect(p: Vec3) -> Vec3 {
    [p[0], -p[1], p[2]]
}

pub fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn scale(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_segment_induces_the_infinite_line_velocity_and_nothing_on_its_line() {
        // Γ/(2π d) of an infinite line, tangential (right-hand rule about +y).
        let mut s = Segments::with_capacity(1);
        s.push([0.0, -1e4, 0.0], [0.0, 1e4, 0.0], 2.0);
        let v = s.velocity_at([0.0, 0.0, 0.5]);
        let expected = 2.0 / (2.0 * std::f64::consts::PI * 0.5);
        assert!((v[0] - expected).abs() < 1e-7 * expected, "{v:?}");
        assert!(v[1].abs() < 1e-12 && v[2].abs() < 1e-12);
        assert_eq!(s.velocity_at([0.0, 3.0, 0.0]), [0.0, 0.0, 0.0]);
        assert_eq!(s.velocity_at([0.0, 1e4, 0.0]), [0.0, 0.0, 0.0]);
    }

    #[test]
    fn the_image_doubles_the_normal_velocity_on_the_symmetry_plane() {
        let mut s = Segments::with_capacity(1);
        s.push([0.0, 0.2, 0.0], [0.0, 1.2, 0.0], 1.0);
        let p = [0.3, 0.0, 0.0];
        let v = s.velocity_at(p);
        let both = s.velocity_with_image(p);
        assert!((both[2] - 2.0 * v[2]).abs() < 1e-15 && both[1].abs() < 1e-15);
        let points = vec![p; 3000];
        let mut out = vec![[0.0; 3]; 3000];
        let mut many = Segments::with_capacity(100);
        for _ in 0..100 {
            many.push([0.0, 0.2, 0.0], [0.0, 1.2, 0.0], 0.01);
        }
        many.velocities_with_image(&points, &mut out);
        assert!(out
            .iter()
            .all(|o| (o[2] - both[2]).abs() < 1e-12 * both[2].abs()));
    }
}
