//! The solutions: the steady lattice with its wake of horseshoe legs (Katz & Plotkin 2001,
//! §12.3), and time stepping from an impulsive start (§13.12): move the wing, shed the
//! trailing-edge row into the wake, convect the wake with the free stream, solve for the
//! bound circulations with the wake's induced velocity on the right-hand side, and take the
//! loads.
//!
//! Cost: the bound influence matrix of the pair depends only on the flapping angle (the right
//! wing's influence on itself is fixed in its own frame, its image's is not), so it is
//! assembled and LU-factored once per phase of the cycle and reused every cycle; the wake's
//! velocity on the collocation points, each segment evaluated once and its image by the
//! reflected point, is the work of every step; the loads need the velocity on every bound
//! segment and are taken on the averaged cycle only.

use std::collections::VecDeque;

use super::forces::{kutta_joukowski, leading_vortex_2d, peak_lesp};
use super::geometry::{BoundSegment, Lattice};
use super::kernel::{add, cross, dot, scale, sub, Segments, Vec3};
use super::motion::{Kinematics, SpanMotion, SpanPose};
use super::wake::{merged_far_wake, wake_segments, FarGrid};
use super::{PairCase, PairLoad, UvlmResult, UvlmSettings};
use crate::error::Result;
use crate::numerics::linalg::LuFactors;

/// A segment of an influence matrix: end points and the rings it belongs to (Γ[plus] − Γ[minus]).
type Influencer = (Vec3, Vec3, Option<usize>, Option<usize>);

/// The right wing's lattice of the pair at the settings' mesh.
fn lattice(case: &PairCase, s: &UvlmSettings) -> Lattice {
    Lattice::new(
        s.chordwise,
        s.spanwise,
        case.chord_m,
        case.length_m,
        case.root_gap_m,
    )
}

/// The influence matrix A_ij = n_i · v_j(p_i) of unit rings (with the mirror image) at the
/// collocation points `points` with normals `normals`, from segments tied to rings.
fn influence(points: &[Vec3], normals: &[Vec3], segments: &[Influencer], rings: usize) -> Vec<f64> {
    let mut unit = Segments::with_capacity(segments.len());
    for (a, b, _, _) in segments {
        unit.push(*a, *b, 1.0);
    }
    let mut v = vec![[0.0; 3]; segments.len()];
    let mut m = vec![0.0; points.len() * rings];
    for (i, (p, normal)) in points.iter().zip(normals).enumerate() {
        let normal = *normal;
        unit.each_velocity_with_image(*p, &mut v);
        let row = &mut m[i * rings..(i + 1) * rings];
        for ((_, _, plus, minus), vk) in segments.iter().zip(&v) {
            let a = dot(normal, *vk);
            if let Some(r) = plus {
                row[*r] += a;
            }
            if let Some(r) = minus {
                row[*r] -= a;
            }
        }
    }
    m
}

fn net(gamma: &[f64], s: &BoundSegment) -> f64 {
    s.plus.map_or(0.0, |r| gamma[r]) - s.minus.map_or(0.0, |r| gamma[r])
}

fn midpoint(a: Vec3, b: Vec3) -> Vec3 {
    scale(add(a, b), 0.5)
}

/// The pair at rest at θa: the steady lattice, each trailing-edge ring continued by a
/// horseshoe wake along the free stream `steady_wake_chords` long (Katz & Plotkin 2001,
/// §12.3), loads by Kutta–Joukowski with the local velocity on every bound segment.
pub fn steady_pair(case: &PairCase, s: &UvlmSettings) -> Result<UvlmResult> {
    case.validate()?;
    s.validate()?;
    let lat = lattice(case, s);
    let u = case.free_stream();
    let far = scale(u, s.steady_wake_chords * case.chord_m / case.speed_m_s);
    let last = |j: usize| lat.ring(lat.chordwise - 1, j);
    let n = lat.spanwise;
    let mut segs: Vec<Influencer> = lat
        .segments
        .iter()
        .filter(|b| !b.trailing_edge)
        .map(|b| (lat.vertices[b.a], lat.vertices[b.b], b.plus, b.minus))
        .collect();
    let te: Vec<Vec3> = lat.trailing_edge().map(|k| lat.vertices[k]).collect();
    for (j, &t) in te.iter().enumerate() {
        let plus = (j > 0).then(|| last(j - 1));
        let minus = (j < n).then(|| last(j));
        segs.push((t, add(t, far), plus, minus));
    }
    for j in 0..n {
        segs.push((add(te[j + 1], far), add(te[j], far), Some(last(j)), None));
    }
    let normal = [0.0, 0.0, 1.0];
    let normals = vec![normal; lat.rings()];
    let a = influence(&lat.collocation, &normals, &segs, lat.rings());
    let rhs: Vec<f64> = lat.collocation.iter().map(|_| -dot(u, normal)).collect();
    let gamma = LuFactors::new(a, lat.rings(), "the vortex-lattice influence matrix")?.solve(&rhs);
    let mut all = Segments::with_capacity(segs.len());
    let mut loaded = vec![];
    for (k, (a, b, plus, minus)) in segs.iter().enumerate() {
        let g = plus.map_or(0.0, |r| gamma[r]) - minus.map_or(0.0, |r| gamma[r]);
        all.push(*a, *b, g);
        if k < lat.segments.len() - n {
            loaded.push((*a, *b, g));
        }
    }
    let mids: Vec<Vec3> = loaded.iter().map(|(a, b, _)| midpoint(*a, *b)).collect();
    let mut v = vec![[0.0; 3]; mids.len()];
    all.velocities_with_image(&mids, &mut v);
    let v: Vec<Vec3> = v.into_iter().map(|w| add(u, w)).collect();
    let f = kutta_joukowski(case.density_kg_m3, &loaded, &v);
    let unit = leading_vortex_2d(s.chordwise)?;
    let lesp = peak_lesp(&gamma[..n], case.speed_m_s, case.chord_m, unit);
    let (lift, thrust) = pair_loads(case, f);
    let load = PairLoad {
        time_s: 0.0,
        lift_n: lift,
        thrust_n: thrust,
        peak_lesp: lesp,
        wing_power_w: 0.0,
    };
    finite(UvlmResult::new(lift, thrust, vec![load], *s, None))
}

/// The pair's (lift, thrust) (N) from the right wing's force `f` in the body frame: the
/// image doubles x and z and cancels y; lift ⟂ and thrust against the free stream.
fn pair_loads(case: &PairCase, f: Vec3) -> (f64, f64) {
    let (s, c) = (libm::sin(case.theta_a_rad), libm::cos(case.theta_a_rad));
    let (fx, fz) = (2.0 * f[0], 2.0 * f[2]);
    (-s * fx + c * fz, -(c * fx + s * fz))
}

fn finite(r: UvlmResult) -> Result<UvlmResult> {
    crate::error::finite("UVLM lift", r.lift_n)?;
    crate::error::finite("UVLM thrust", r.thrust_n)?;
    Ok(r)
}

/// The pair moving rigidly (`kinematics`): [`moving_pair`].
pub fn rigid_pair(
    case: &PairCase,
    kinematics: &Kinematics,
    s: &UvlmSettings,
) -> Result<UvlmResult> {
    moving_pair(case, kinematics, s)
}

/// The pair in `motion` from an impulsive start at θa: time stepping of Katz & Plotkin
/// (2001, §13.12) with a prescribed wake; lift, thrust and the wing's power averaged over
/// the last of `s.cycles` cycles.
pub fn moving_pair(
    case: &PairCase,
    motion: &dyn SpanMotion,
    s: &UvlmSettings,
) -> Result<UvlmResult> {
    case.validate()?;
    s.validate()?;
    motion.validate()?;
    let mut run = Run::new(case, motion, s)?;
    let (n, total) = (s.steps_per_cycle, s.cycles * s.steps_per_cycle);
    // The answer averages the last cycle's loads at every step; the periodicity check
    // compares the cycle before with it, both sampled every CHECK_STRIDE-th step (a
    // trapezoidal mean of a smooth periodic signal, exact for its harmonics below
    // n / (2 CHECK_STRIDE), at a quarter of the cost of the loads).
    let first_recorded = total - n * s.cycles.min(2);
    let mut before = vec![];
    let mut last = Vec::with_capacity(n);
    for k in 0..total {
        let in_last = k >= total - n;
        let sampled = k >= first_recorded && (k - first_recorded) % CHECK_STRIDE == 0;
        if let Some(load) = run.step(k, in_last || sampled)? {
            if in_last {
                last.push(load);
            } else {
                before.push(load);
            }
        }
    }
    let (lift, thrust) = cycle_mean(&last);
    let change = (!before.is_empty()).then(|| {
        let sampled: Vec<PairLoad> = last.iter().step_by(CHECK_STRIDE).copied().collect();
        let (l1, t1) = cycle_mean(&sampled);
        let (l0, t0) = cycle_mean(&before);
        (l1 - l0).abs().max((t1 - t0).abs()) / crate::numerics::math::hypot(l1, t1)
    });
    finite(UvlmResult::new(lift, thrust, last, *s, change))
}

/// Every how many steps the cycle before the last is sampled for the periodicity check.
const CHECK_STRIDE: usize = 4;

/// The mean (lift, thrust) (N) of one cycle's loads.
fn cycle_mean(loads: &[PairLoad]) -> (f64, f64) {
    let n = loads.len() as f64;
    (
        loads.iter().map(|h| h.lift_n).sum::<f64>() / n,
        loads.iter().map(|h| h.thrust_n).sum::<f64>() / n,
    )
}

/// The state of a time-stepping solution.
struct Run<'a> {
    case: &'a PairCase,
    motion: &'a dyn SpanMotion,
    lat: Lattice,
    dt: f64,
    u: Vec3,
    /// LU of the bound matrix per phase of the cycle (one for a wing that keeps its shape).
    lu: Vec<Option<LuFactors>>,
    gamma: Vec<f64>,
    previous: Vec<f64>,
    /// Wake vertex rows, newest (the trailing edge now) first.
    wake: VecDeque<Vec<Vec3>>,
    /// Wake ring circulations, row by row, newest first.
    wake_gamma: VecDeque<Vec<f64>>,
    max_rows: usize,
    unit_leading: f64,
    /// The near wake's segments of this step.
    segments: Segments,
    near_rows: usize,
    /// The bound segments' midpoints in the wing frame.
    mids: Vec<Vec3>,
    /// The far-wake grid with the weights of the collocation points and of the bound
    /// segments' midpoints.
    far_colloc: FarGrid,
    far_mids: FarGrid,
}

/// The wing placed at one instant: its stations, ring vertices and collocation points in
/// the body frame, each panel's normal and area (m²).
struct Placed {
    pose: SpanPose,
    vertices: Vec<Vec3>,
    colloc: Vec<Vec3>,
    normals: Vec<Vec3>,
    areas: Vec<f64>,
}

impl<'a> Run<'a> {
    fn new(case: &'a PairCase, motion: &'a dyn SpanMotion, s: &'a UvlmSettings) -> Result<Self> {
        let lat = lattice(case, s);
        let phases = if motion.changes_shape() {
            s.steps_per_cycle
        } else {
            1
        };
        let rings = lat.rings();
        let max_rows = ((s.wake_cycles * s.steps_per_cycle as f64).round() as usize).max(1);
        let mids: Vec<Vec3> = lat
            .segments
            .iter()
            .map(|b| midpoint(lat.vertices[b.a], lat.vertices[b.b]))
            .collect();
        let x_max = lat.vertices[lat.vertex(lat.chordwise, 0)][0];
        let (y0, y1) = (case.root_gap_m, case.root_gap_m + case.length_m);
        Ok(Self {
            case,
            motion,
            dt: 1.0 / (motion.frequency_hz() * s.steps_per_cycle as f64),
            u: case.free_stream(),
            lu: (0..phases).map(|_| None).collect(),
            gamma: vec![0.0; rings],
            previous: vec![0.0; rings],
            wake: VecDeque::new(),
            wake_gamma: VecDeque::new(),
            max_rows,
            unit_leading: leading_vortex_2d(s.chordwise)?,
            segments: Segments::with_capacity(0),
            near_rows: s.near_wake_rows,
            far_colloc: FarGrid::new(x_max, y0, y1, &lat.collocation),
            far_mids: FarGrid::new(x_max, y0, y1, &mids),
            mids,
            lat,
        })
    }

    /// The wing at time t (s).
    fn placed(&self, t: f64) -> Result<Placed> {
        let lat = &self.lat;
        let dy = self.case.length_m / lat.spanwise as f64;
        let pose = SpanPose::at(self.motion, self.case.root_gap_m, dy, lat.spanwise, t)?;
        let strips: Vec<(Vec3, f64)> = (0..lat.spanwise).map(|j| pose.strip(j)).collect();
        let chord_step = self.case.chord_m / lat.chordwise as f64;
        let ring_strip = |r: usize| strips[r % lat.spanwise];
        Ok(Placed {
            vertices: lat.vertices.iter().map(|&p| pose.place(p)).collect(),
            colloc: lat.collocation.iter().map(|&p| pose.place(p)).collect(),
            normals: (0..lat.rings()).map(|r| ring_strip(r).0).collect(),
            areas: (0..lat.rings())
                .map(|r| chord_step * ring_strip(r).1)
                .collect(),
            pose,
        })
    }

    /// Shed: the wake moves with the free stream, the trailing edge now heads it, and the
    /// newest ring carries the trailing-edge circulation of the step before; rows past the
    /// kept wake are dropped.
    fn shed(&mut self, k: usize, vertices: &[Vec3]) {
        let lat = &self.lat;
        let drift = scale(self.u, self.dt);
        for row in self.wake.iter_mut() {
            for p in row.iter_mut() {
                *p = add(*p, drift);
            }
        }
        self.wake
            .push_front(lat.trailing_edge().map(|v| vertices[v]).collect());
        if k > 0 {
            let last = lat.ring(lat.chordwise - 1, 0);
            self.wake_gamma
                .push_front(self.gamma[last..last + lat.spanwise].to_vec());
        }
        while self.wake_gamma.len() > self.max_rows {
            self.wake_gamma.pop_back();
            self.wake.pop_back();
        }
    }

    /// One step at t = k dt; the pair's loads if `loads`.
    fn step(&mut self, k: usize, loads: bool) -> Result<Option<PairLoad>> {
        let t = k as f64 * self.dt;
        let w = self.placed(t)?;
        self.shed(k, &w.vertices);
        let far = wake_on_grid(
            &mut self.wake,
            &mut self.wake_gamma,
            self.near_rows,
            self.lat.spanwise,
            &mut self.segments,
            &self.far_colloc,
            &w.pose,
        );
        let mut v_wake = vec![[0.0; 3]; w.colloc.len()];
        self.segments.velocities_with_image(&w.colloc, &mut v_wake);
        if let Some(at_nodes) = &far {
            self.far_colloc.add_interpolated(at_nodes, &mut v_wake);
        }
        let rhs: Vec<f64> = (0..w.colloc.len())
            .map(|c| {
                let motion = w.pose.velocity(self.lat.collocation[c]);
                -dot(add(sub(self.u, motion), v_wake[c]), w.normals[c])
            })
            .collect();
        let phase = k % self.lu.len();
        if self.lu[phase].is_none() {
            let lat = &self.lat;
            let segs: Vec<Influencer> = lat
                .segments
                .iter()
                .map(|b| (w.vertices[b.a], w.vertices[b.b], b.plus, b.minus))
                .collect();
            let a = influence(&w.colloc, &w.normals, &segs, lat.rings());
            self.lu[phase] = Some(LuFactors::new(
                a,
                lat.rings(),
                "the vortex-lattice influence matrix",
            )?);
        }
        let gamma = self.lu[phase]
            .as_ref()
            .map(|lu| lu.solve(&rhs))
            .unwrap_or_default();
        self.previous = std::mem::replace(&mut self.gamma, gamma);
        if !loads {
            return Ok(None);
        }
        let (f, power) = self.loads(&w, far.as_deref());
        let (lift, thrust) = pair_loads(self.case, f);
        let n = self.lat.spanwise;
        Ok(Some(PairLoad {
            time_s: t,
            lift_n: lift,
            thrust_n: thrust,
            peak_lesp: peak_lesp(
                &self.gamma[..n],
                self.case.speed_m_s,
                self.case.chord_m,
                self.unit_leading,
            ),
            wing_power_w: power,
        }))
    }

    /// The right wing's force (N, body frame) and the power it puts into the air (W):
    /// Kutta–Joukowski on each bound segment (the trailing-edge ones net of the newest wake
    /// ring) plus the unsteady term of each panel, ρ (∂Γ/∂t) A n; the power is −Σ F · v
    /// with each force's point moving with the wing.
    fn loads(&self, w: &Placed, far: Option<&[Vec3]>) -> (Vec3, f64) {
        let lat = &self.lat;
        let rho = self.case.density_kg_m3;
        let newest = self.wake_gamma.front();
        // The velocity comes from the bound segments with their own circulations and the
        // wake (whose newest row's leading segment lies on the trailing edge); the force on a
        // trailing-edge segment is on its net circulation, the bound ring's less the
        // newest wake ring's.
        let mut all = self.segments.clone();
        let loaded: Vec<(Vec3, Vec3, f64)> = lat
            .segments
            .iter()
            .map(|b| {
                let (a, e) = (w.vertices[b.a], w.vertices[b.b]);
                let g = net(&self.gamma, b);
                all.push(a, e, g);
                let wake = match (b.trailing_edge, newest) {
                    (true, Some(row)) => b.minus.map_or(0.0, |r| row[r % lat.spanwise]),
                    _ => 0.0,
                };
                (a, e, g + wake)
            })
            .collect();
        let body_mids: Vec<Vec3> = loaded.iter().map(|(a, b, _)| midpoint(*a, *b)).collect();
        let mut v = vec![[0.0; 3]; body_mids.len()];
        all.velocities_with_image(&body_mids, &mut v);
        if let Some(at_nodes) = far {
            self.far_mids.add_interpolated(at_nodes, &mut v);
        }
        let (mut force, mut power) = ([0.0; 3], 0.0);
        for (((a, b, g), induced), mid) in loaded.iter().zip(&v).zip(&self.mids) {
            let wing = w.pose.velocity(*mid);
            let air = add(sub(self.u, wing), *induced);
            let f = scale(cross(air, sub(*b, *a)), rho * g);
            force = add(force, f);
            power -= dot(f, wing);
        }
        for r in 0..lat.rings() {
            let rate = (self.gamma[r] - self.previous[r]) / self.dt;
            let f = scale(w.normals[r], rho * rate * w.areas[r]);
            force = add(force, f);
            power -= dot(f, w.pose.velocity(lat.collocation[r]));
        }
        (force, power)
    }
}

/// The near wake's segments into `segments`, and the far wake's velocity (with its image) at
/// the nodes of `grid` placed by `pose`, if there is a far wake (rows beyond `near`).
fn wake_on_grid(
    wake: &mut VecDeque<Vec<Vec3>>,
    wake_gamma: &mut VecDeque<Vec<f64>>,
    near: usize,
    n: usize,
    segments: &mut Segments,
    grid: &FarGrid,
    pose: &SpanPose,
) -> Option<Vec<Vec3>> {
    let rows = wake.make_contiguous();
    let gamma = wake_gamma.make_contiguous();
    let near = near.min(gamma.len());
    let row_refs: Vec<&[Vec3]> = rows[..=near].iter().map(|r| r.as_slice()).collect();
    let gamma_refs: Vec<&[f64]> = gamma[..near].iter().map(|g| g.as_slice()).collect();
    segments.clear();
    wake_segments(segments, &row_refs, &gamma_refs, n);
    if near == gamma.len() {
        return None;
    }
    let (vr, gr) = merged_far_wake(rows, gamma, near);
    let row_refs: Vec<&[Vec3]> = vr.iter().map(|r| r.as_slice()).collect();
    let gamma_refs: Vec<&[f64]> = gr.iter().map(|g| g.as_slice()).collect();
    let mut far = Segments::with_capacity(row_refs.len() * (2 * n + 1));
    wake_segments(&mut far, &row_refs, &gamma_refs, n);
    let nodes: Vec<Vec3> = grid.nodes.iter().map(|&p| pose.place(p)).collect();
    let mut at = vec![[0.0; 3]; nodes.len()];
    far.velocities_with_image(&nodes, &mut at);
    Some(at)
}
