//! Ball ↔ particle contact springs (the report's collision springs): while a particle is closer
//! to the ball's centre than the activation distance, a push-only spring joins them.
//! With `contact.mode = "swept"`, [`Contact::sweep`] also tests the ball's sphere against every
//! particle over the whole step (continuous collision), so that no speed tunnels through.

use rayon::prelude::*;

use crate::integrate::State;
use crate::term::{ForceTerm, PointBlocks, Row};
use serde::{Deserialize, Serialize};

use crate::check::non_negative;
use crate::error::SceneError;
use crate::Vec3s;

use crate::par::{parallel, CHUNK};

/// Contact-spring parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// Stiffness of each contact spring.
    pub stiffness: f64,
    /// Centre-to-particle distance below which a spring exists, units.
    pub activation_distance: f64,
    /// Rest length; the spring only pushes (acts while shorter than this).
    pub rest_length: f64,
    /// Springs only, or springs plus a swept test.
    pub mode: ContactMode,
}

impl Contact {
    /// From a (validated) `[contact]` section.
    pub fn new(c: &ContactConfig) -> Contact {
        Contact {
            stiffness: c.stiffness,
            activation_distance: c.activation_distance,
            rest_length: c.rest_length,
            mode: c.mode,
        }
    }

    /// Force on a particle at offset `d = x_particle − centre` from the ball's centre, at
    /// distance `l = |d|`, and whether a contact spring exists there.
    #[inline]
    pub fn force(&self, d: [f64; 3], l: f64) -> Option<[f64; 3]> {
        if l >= self.activation_distance {
            return None;
        }
        if l >= self.rest_length || l <= 0.0 {
            return Some([0.0; 3]);
        }
        let s = self.stiffness * (self.rest_length - l) / l;
        Some([s * d[0], s * d[1], s * d[2]])
    }

    /// Adds the contact forces between the ball (particle `n`, the last one) and particles
    /// `0..n` at positions `x` to `f`, the ball's reaction included (third law). Returns the
    /// number of contact springs that exist.
    pub fn add_forces(&self, x: &Vec3s, n: usize, f: &mut Vec3s) -> usize {
        let c = [x[0][n], x[1][n], x[2][n]];
        let [fx, fy, fz] = f.split_mut();
        let chunk = |base: usize, rx: &mut [f64], ry: &mut [f64], rz: &mut [f64]| {
            let mut ball = [0.0f64; 3];
            let mut count = 0usize;
            let r2 = self.activation_distance * self.activation_distance;
            for t in 0..rx.len() {
                let p = base + t;
                let d = [x[0][p] - c[0], x[1][p] - c[1], x[2][p] - c[2]];
                let l2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if l2 >= r2 {
                    continue;
                }
                if let Some(fp) = self.force(d, l2.sqrt()) {
                    count += 1;
                    rx[t] += fp[0];
                    ry[t] += fp[1];
                    rz[t] += fp[2];
                    ball[0] -= fp[0];
                    ball[1] -= fp[1];
                    ball[2] -= fp[2];
                }
            }
            (ball, count)
        };
        let (px, py, pz) = (&mut fx[..n], &mut fy[..n], &mut fz[..n]);
        let parts: Vec<([f64; 3], usize)> = if parallel(n) {
            px.par_chunks_mut(CHUNK)
                .zip(py.par_chunks_mut(CHUNK))
                .zip(pz.par_chunks_mut(CHUNK))
                .enumerate()
                .map(|(k, ((a, b), c))| chunk(k * CHUNK, a, b, c))
                .collect()
        } else {
            px.chunks_mut(CHUNK)
                .zip(py.chunks_mut(CHUNK))
                .zip(pz.chunks_mut(CHUNK))
                .enumerate()
                .map(|(k, ((a, b), c))| chunk(k * CHUNK, a, b, c))
                .collect()
        };
        let mut count = 0;
        for (b, k) in parts {
            fx[n] += b[0];
            fy[n] += b[1];
            fz[n] += b[2];
            count += k;
        }
        count
    }

    /// The swept test of `contact.mode = "swept"`: over a step of `h` that took the particles
    /// from `x0` to `s.x` (ball last, particle `n`), each particle's path relative to the ball's
    /// centre is taken as a straight segment, `d(t) = d0 + t Δ` for t in [0, 1], and the first
    /// t with `|d(t)| = radius` (the sphere's surface) is its time of impact; a particle that
    /// starts inside the sphere and approaches is hit at t = 0. Hits are resolved in order of
    /// time (ties by index: deterministic), each with a perfectly inelastic normal impulse
    /// (restitution 0: the particle is left moving with the ball's surface, as a net catches a
    /// ball) when the two approach along the normal `n` at impact:
    ///
    /// `J = −(v_p − v_c)·n / (1/m_p + 1/M)`, `v_p += J n / m_p`, `v_c −= J n / M`,
    ///
    /// equal and opposite, so the momentum of ball + net is kept exactly (a pinned particle,
    /// `1/m_p = 0`, is an immovable obstacle: the ball alone takes the impulse). Each velocity
    /// change also moves its body over the rest of the step (`(1 − t) h Δv`), so the ball's
    /// position at a later impact accounts for earlier ones. Returns the number of impulses.
    ///
    /// Between steps the particles move with the ball's surface, so none gets past it unless
    /// the net itself opens (springs stretch or break) to let the sphere through.
    pub fn sweep(
        &self,
        radius: f64,
        x0: &Vec3s,
        s: &mut State,
        inv_mass: &[f64],
        h: f64,
        scratch: &mut SweepScratch,
    ) -> usize {
        let n = s.len() - 1;
        if scratch.hit_t.len() != n {
            scratch.hit_t = vec![f64::INFINITY; n];
        }
        let c0 = [x0[0][n], x0[1][n], x0[2][n]];
        let dc = [s.x[0][n] - c0[0], s.x[1][n] - c0[1], s.x[2][n] - c0[2]];
        let r2 = radius * radius;
        let x1 = &s.x;
        let time = |(p, t): (usize, &mut f64)| {
            *t = f64::INFINITY;
            let d0 = [x0[0][p] - c0[0], x0[1][p] - c0[1], x0[2][p] - c0[2]];
            let dd = [
                x1[0][p] - x0[0][p] - dc[0],
                x1[1][p] - x0[1][p] - dc[1],
                x1[2][p] - x0[2][p] - dc[2],
            ];
            let b = d0[0] * dd[0] + d0[1] * dd[1] + d0[2] * dd[2];
            if b.is_nan() || b >= 0.0 {
                return; // not approaching (or no relative motion)
            }
            let c = d0[0] * d0[0] + d0[1] * d0[1] + d0[2] * d0[2] - r2;
            if c <= 0.0 {
                *t = 0.0;
                return;
            }
            let a = dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2];
            // A path that misses the sphere has disc < 0: its root is NaN, and NaN ≤ 1 is false.
            let disc = b * b - a * c;
            let th = (-b - disc.sqrt()) / a;
            if th <= 1.0 {
                *t = th.max(0.0);
            }
        };
        if parallel(n) {
            scratch.hit_t.par_iter_mut().enumerate().for_each(time);
        } else {
            scratch.hit_t.iter_mut().enumerate().for_each(time);
        }
        scratch.hits.clear();
        for (p, &t) in scratch.hit_t.iter().enumerate() {
            if t.is_finite() {
                scratch.hits.push((t, p));
            }
        }
        if scratch.hits.is_empty() {
            return 0;
        }
        scratch
            .hits
            .sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let wc = inv_mass[n];
        // The ball's position along its (updated) path: at fraction `tc`, moving `uc` per unit t.
        let (mut tc, mut cpos, mut uc) = (0.0, c0, dc);
        let mut impulses = 0;
        for &(t, p) in &scratch.hits {
            for ax in 0..3 {
                cpos[ax] += (t - tc) * uc[ax];
            }
            tc = t;
            let xp = [
                x0[0][p] + t * (s.x[0][p] - x0[0][p]),
                x0[1][p] + t * (s.x[1][p] - x0[1][p]),
                x0[2][p] + t * (s.x[2][p] - x0[2][p]),
            ];
            let d = [xp[0] - cpos[0], xp[1] - cpos[1], xp[2] - cpos[2]];
            // At the centre (l = 0) the normal is 0/0: NaN, and so is vn below, which skips it.
            let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            let nn = [d[0] / l, d[1] / l, d[2] / l];
            let vn = (0..3)
                .map(|ax| (s.v[ax][p] - s.v[ax][n]) * nn[ax])
                .sum::<f64>();
            let wp = inv_mass[p];
            if vn.is_nan() || vn >= 0.0 || wp + wc <= 0.0 {
                continue;
            }
            let j = -vn / (wp + wc);
            impulses += 1;
            for ax in 0..3 {
                let (dvp, dvc) = (wp * j * nn[ax], -wc * j * nn[ax]);
                s.v[ax][p] += dvp;
                s.v[ax][n] += dvc;
                s.x[ax][p] += (1.0 - t) * h * dvp;
                s.x[ax][n] += (1.0 - t) * h * dvc;
                uc[ax] += h * dvc;
            }
        }
        impulses
    }
}

/// Whether any of the points `x` (per axis) lies strictly closer to `c` than `√r2`: a
/// branch-free pass (it vectorises) that lets a row far from the ball skip the spring pass.
#[inline(always)]
fn any_within(x: [&[f64]; 3], c: [f64; 3], r2: f64) -> bool {
    let [xs, ys, zs] = x;
    let mut near = false;
    for i in 0..xs.len() {
        let dx = xs[i] - c[0];
        let dy = ys[i] - c[1];
        let dz = zs[i] - c[2];
        near |= dx * dx + dy * dy + dz * dz < r2;
    }
    near
}

/// The contact springs as a term of the force list: the one law ([`Contact::force`]) read by
/// every integrator path.
impl ForceTerm for Contact {
    fn acceleration(&self) -> [f64; 3] {
        [0.0; 3]
    }

    fn add_forces(&self, x: &Vec3s, _v: &Vec3s, n: usize, f: &mut Vec3s) -> usize {
        Contact::add_forces(self, x, n, f)
    }

    #[inline(always)]
    fn add_row(&self, row: &Row<'_>, acc: [&mut [f64]; 3], ball_force: &mut [f64; 3]) -> usize {
        // A cheap distance pass first; the spring pass only where needed.
        let ball = row.ball;
        let r2 = self.activation_distance * self.activation_distance;
        let [rx, ry, rz] = row.x;
        let nx = rx.len();
        let mut contacts = 0;
        if any_within(row.x, ball, r2) {
            for i in 0..nx {
                let d = [rx[i] - ball[0], ry[i] - ball[1], rz[i] - ball[2]];
                let l2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if l2 >= r2 {
                    continue;
                }
                if let Some(fc) = self.force(d, l2.sqrt()) {
                    contacts += 1;
                    acc[0][i] += fc[0];
                    acc[1][i] += fc[1];
                    acc[2][i] += fc[2];
                    for a in 0..3 {
                        ball_force[a] -= fc[a];
                    }
                }
            }
        }
        contacts
    }

    /// When no particle is within the activation distance (the rows' own first pass, over
    /// the whole net at once).
    fn idle_on(&self, x: [&[f64]; 3], ball: [f64; 3]) -> bool {
        !any_within(x, ball, self.activation_distance * self.activation_distance)
    }

    /// `h² k_c u uᵀ` while a push-only contact spring acts (the definite part of its
    /// stiffness: see [`crate::implicit`]), joining the particle and the ball.
    fn add_blocks(&self, x: &Vec3s, n: usize, h: f64, blocks: &mut PointBlocks) {
        let c = [x[0][n], x[1][n], x[2][n]];
        let kc = h * h * self.stiffness;
        let fill = |(p, o): (usize, &mut [f64; 5])| {
            let d = [x[0][p] - c[0], x[1][p] - c[1], x[2][p] - c[2]];
            let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            if l < self.activation_distance && l < self.rest_length && l > 0.0 {
                PointBlocks::add(o, [d[0] / l, d[1] / l, d[2] / l], 0.0, kc);
            }
        };
        let b = &mut blocks.to_ball[..n];
        if parallel(n) {
            b.par_iter_mut().enumerate().for_each(fill);
        } else {
            b.iter_mut().enumerate().for_each(fill);
        }
    }

    fn prepare(&mut self, _: &Vec3s, _: &Vec3s) {}

    /// None: the contact springs' pull on the ball is their reactions, summed row by row.
    fn add_ball(&self, _: &Vec3s, _: &Vec3s, _: usize, _: &mut [f64; 3]) {}

    /// `k_c / m` on a particle's row (the ball's row and the cross terms are
    /// [`crate::goal::GoalSim::stiffness_bounds`]'s, which knows the ball's mass).
    fn rates(&self, m: f64) -> (f64, f64) {
        (self.stiffness / m, 0.0)
    }

    /// `½ k_c (r − l)²` over the contact springs that push.
    fn energy(&self, x: &Vec3s, n: usize) -> f64 {
        let c = [x[0][n], x[1][n], x[2][n]];
        let (k, r) = (self.stiffness, self.rest_length);
        (0..n)
            .map(|p| {
                let d = [x[0][p] - c[0], x[1][p] - c[1], x[2][p] - c[2]];
                let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if l < self.activation_distance {
                    0.5 * k * (r - l).max(0.0).powi(2) // a stretched spring pushes nothing
                } else {
                    0.0
                }
            })
            .sum()
    }
}

/// The bound of swept contact: [`Contact::sweep`] resolves each particle's first hit in a
/// (sub-)step with one impulse along the normal at impact, and carries the particle on a
/// straight line for the rest of it. That holds the net while the ball travels at most its
/// radius per (sub-)step; past that a particle struck off-centre slides round the sphere
/// within one step and the ball gets ahead of it. This checks `|velocity| · h ≤ radius`,
/// naming `ball.velocity` and the remedy.
pub fn check_swept_travel(velocity: [f64; 3], h: f64, radius: f64) -> Result<(), SceneError> {
    let speed = (velocity[0].powi(2) + velocity[1].powi(2) + velocity[2].powi(2)).sqrt();
    if speed * h <= radius {
        return Ok(());
    }
    Err(SceneError::invalid(
        "ball.velocity",
        format!("{velocity:?}"),
        &format!(
            "contact.mode = \"swept\" holds the net while the ball travels at most its radius \
             ({}) per step; at {speed:e} units/s a step of {h:e} s travels {:e}: use sim.dt or \
             sim.substeps so that speed × dt / substeps <= {} (speeds up to {:e} units/s at this \
             step)",
            crate::check::num(radius),
            speed * h,
            crate::check::num(radius),
            radius / h
        ),
    ))
}

/// Buffers of [`Contact::sweep`], kept between steps.
#[derive(Debug, Clone, Default)]
pub struct SweepScratch {
    hit_t: Vec<f64>,
    hits: Vec<(f64, usize)>,
}

/// How the ball meets the net (`contact.mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ContactMode {
    /// The report's contact springs, evaluated at the step's positions (the default; a fast
    /// ball can tunnel through).
    #[default]
    Springs,
    /// Contact springs plus a swept ball-versus-particle test over the whole step, so that no
    /// speed tunnels through a net whose holes are smaller than the ball.
    Swept,
}

/// `[contact]`: the ball–net contact springs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactConfig {
    /// Stiffness of a contact spring. Default 500.
    pub stiffness: f64,
    /// Ball-centre-to-particle distance below which a contact spring exists, units.
    /// Default 51.
    pub activation_distance: f64,
    /// Rest length of a contact spring, units; it only pushes. Default 51.
    pub rest_length: f64,
    /// `"springs"` (the report's, default) or `"swept"` (no tunnelling).
    pub mode: ContactMode,
}

impl Default for ContactConfig {
    fn default() -> Self {
        ContactConfig {
            stiffness: 500.0,
            activation_distance: 51.0,
            rest_length: 51.0,
            mode: ContactMode::Springs,
        }
    }
}

impl ContactConfig {
    /// Checks every `[contact]` value against its allowed range.
    pub fn validate(&self) -> Result<(), SceneError> {
        let c = self;
        non_negative("contact.stiffness", c.stiffness)?;
        non_negative("contact.activation_distance", c.activation_distance)?;
        non_negative("contact.rest_length", c.rest_length)?;
        Ok(())
    }
}

/// The keys of `[contact]` (dotted name, what it is and its unit; the default comes from `Default`, see
/// [`crate::scene::keys`]).
pub const KEYS: &[(&str, &str)] = &[
    ("contact.stiffness", "contact spring stiffness"),
    (
        "contact.activation_distance",
        "contact spring exists below this distance",
    ),
    (
        "contact.rest_length",
        "contact spring rest length; it only pushes",
    ),
    ("contact.mode", "springs | swept"),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::term::ForceTerm;

    fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }

    fn axpy(a: [f64; 3], s: f64, b: [f64; 3]) -> [f64; 3] {
        [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
    }

    /// The first t in [0, 1] with |d0 + t w| = r (the relative path meeting the sphere), from
    /// the quadratic |w|² t² + 2 (d0·w) t + |d0|² − r² = 0.
    fn impact_time(d0: [f64; 3], w: [f64; 3], r: f64) -> f64 {
        let (a, b, c) = (dot(w, w), dot(d0, w), dot(d0, d0) - r * r);
        (-b - (b * b - a * c).sqrt()) / a
    }

    /// A state of `ps` particles then the ball: positions at the step's start `x0`, and after
    /// a step of `h` at the given velocities (x1 = x0 + h v, as the integrator leaves them).
    fn stepped(x0: &[[f64; 3]], v: &[[f64; 3]], h: f64) -> (Vec3s, State) {
        let n = x0.len();
        let mut start = crate::integrate::zeros3(n);
        let mut s = State::zeros(n);
        for p in 0..n {
            for ax in 0..3 {
                start[ax][p] = x0[p][ax];
                s.v[ax][p] = v[p][ax];
                s.x[ax][p] = x0[p][ax] + h * v[p][ax];
            }
        }
        (start, s)
    }

    /// The tests' contact: k_c = 300, rest length 6, the given activation distance.
    fn k300_rest6(activation_distance: f64) -> Contact {
        Contact::new(&ContactConfig {
            stiffness: 300.0,
            activation_distance,
            rest_length: 6.0,
            ..ContactConfig::default()
        })
    }

    fn close(a: [f64; 3], b: [f64; 3], tol: f64, what: &str) {
        for ax in 0..3 {
            assert!((a[ax] - b[ax]).abs() <= tol, "{what}: {a:?} against {b:?}");
        }
    }

    /// One moving particle struck off-centre by the moving ball, in 3-D: the impact comes at
    /// the time the two straight paths put them one radius apart, and the impulse is the
    /// perfectly inelastic one along the normal there — equal and opposite (momentum kept),
    /// leaving no relative normal velocity — with each body moved by its velocity change over
    /// the rest of the step.
    #[test]
    fn a_swept_hit_is_the_inelastic_normal_impulse_at_the_time_of_impact() {
        let (r, h) = (2.0, 0.1);
        let (xp, vp) = ([0.3, -0.4, 0.2], [1.0, 2.0, -0.5]);
        let (xc, vc) = ([0.9, 0.5, 4.0], [-1.5, -0.5, -30.0]);
        let (wp, wc) = (4.0, 0.5);
        let (x0, mut s) = stepped(&[xp, xc], &[vp, vc], h);
        let contact = Contact::new(&ContactConfig::default());
        let hits = contact.sweep(r, &x0, &mut s, &[wp, wc], h, &mut SweepScratch::default());
        assert_eq!(hits, 1);
        // The relative path d(t) = (xp − xc) + t h (vp − vc).
        let t = impact_time(sub(xp, xc), [0, 1, 2].map(|a| h * (vp[a] - vc[a])), r);
        assert!(t > 0.05 && t < 0.95, "the hit is inside the step: {t}");
        let (pt, ct) = (axpy(xp, t * h, vp), axpy(xc, t * h, vc));
        let nrm = sub(pt, ct).map(|c| c / r);
        let vn = dot(sub(vp, vc), nrm);
        assert!(vn < 0.0, "they approach");
        let j = -vn / (wp + wc);
        let (vp1, vc1) = (axpy(vp, wp * j, nrm), axpy(vc, -wc * j, nrm));
        close(s.velocity(0), vp1, 1e-12, "particle velocity");
        close(s.velocity(1), vc1, 1e-12, "ball velocity");
        assert!(dot(sub(s.velocity(0), s.velocity(1)), nrm).abs() < 1e-12);
        let momentum = |a: [f64; 3], b: [f64; 3]| [0, 1, 2].map(|k| a[k] / wp + b[k] / wc);
        close(
            momentum(s.velocity(0), s.velocity(1)),
            momentum(vp, vc),
            1e-12,
            "momentum",
        );
        let rest = (1.0 - t) * h;
        close(
            s.position(0),
            axpy(axpy(xp, h, vp), rest, sub(vp1, vp)),
            1e-12,
            "particle position",
        );
        close(
            s.position(1),
            axpy(axpy(xc, h, vc), rest, sub(vc1, vc)),
            1e-12,
            "ball position",
        );
    }

    /// Two particles hit in one step: the second impact's normal is taken where the ball is at
    /// that time, on its path as the first impulse changed it, and both impulses keep momentum.
    #[test]
    fn a_second_hit_in_a_step_meets_the_ball_slowed_by_the_first() {
        let (r, h) = (1.0, 0.05);
        let (xa, xb) = ([0.1, 0.0, 0.0], [0.6, 0.5, -0.6]);
        let (xc, vc) = ([0.0, 0.0, 1.8], [0.0, 0.0, -40.0]);
        let (wa, wb, wc) = (10.0, 3.0, 1.0);
        let (x0, mut s) = stepped(&[xa, xb, xc], &[[0.0; 3], [0.0; 3], vc], h);
        let contact = Contact::new(&ContactConfig::default());
        let hits = contact.sweep(
            r,
            &x0,
            &mut s,
            &[wa, wb, wc],
            h,
            &mut SweepScratch::default(),
        );
        assert_eq!(hits, 2);
        // The times from the straight paths; a is struck first.
        let w = vc.map(|c| -h * c);
        let (ta, tb) = (
            impact_time(sub(xa, xc), w, r),
            impact_time(sub(xb, xc), w, r),
        );
        assert!(0.0 < ta && ta < tb && tb < 1.0, "{ta} {tb}");
        // First impulse, at the ball's straight-path position.
        let na = sub(xa, axpy(xc, ta * h, vc)).map(|c| c / r);
        let ja = dot(vc, na) / (wa + wc);
        let vc1 = axpy(vc, -wc * ja, na);
        // The ball then goes on at vc1: where it is at tb.
        let cb = axpy(axpy(xc, ta * h, vc), (tb - ta) * h, vc1);
        let d = sub(xb, cb);
        let nb = d.map(|c| c / dot(d, d).sqrt());
        let jb = dot(vc1, nb) / (wb + wc);
        let vc2 = axpy(vc1, -wc * jb, nb);
        close(s.velocity(0), na.map(|c| wa * ja * c), 1e-12, "particle a");
        close(s.velocity(1), nb.map(|c| wb * jb * c), 1e-12, "particle b");
        close(s.velocity(2), vc2, 1e-12, "ball");
        // Momentum: the ball's alone before, shared after.
        let p: [f64; 3] = [0, 1, 2].map(|k| s.v[k][0] / wa + s.v[k][1] / wb + s.v[k][2] / wc);
        close(p, vc.map(|c| c / wc), 1e-12, "momentum");
    }

    /// The contact force at a general 3-D offset is `k_c (r − l) u` (u = d / l), pushing the
    /// particle out; a spring past its rest length but inside the activation distance exists
    /// and pushes nothing; none beyond the activation distance. Its rate bound is `k_c / m`.
    #[test]
    fn the_contact_force_is_k_c_times_the_compression_along_the_offset() {
        let contact = k300_rest6(8.0);
        let d = [2.0, -3.0, 6.0]; // l = 7 > rest: exists, pushes nothing
        assert_eq!(contact.force(d, 7.0), Some([0.0; 3]));
        // l = 4.5; no component is ±1, where × and ÷ by it would agree.
        let d = [1.5, -3.0, 3.0];
        let f = contact.force(d, 4.5).expect("a spring at 4.5 < 8");
        let want = d.map(|c| 300.0 * (6.0 - 4.5) * c / 4.5);
        close(f, want, 1e-12, "force");
        assert_eq!(contact.force([0.0, 0.0, 9.0], 9.0), None);
        assert_eq!(contact.rates(0.1), (3000.0, 0.0));
    }

    /// The swept mode's bound: the ball may travel up to its radius a step, not more.
    #[test]
    fn the_swept_bound_is_one_radius_a_step() {
        let (h, r) = (0.01, 1.0);
        assert!(
            check_swept_travel([0.0, 60.0, -80.0], h, r).is_ok(),
            "exactly r"
        );
        assert!(check_swept_travel([0.0, 0.0, -99.0], h, r).is_ok());
        // The speed is the length of all three components.
        assert!(check_swept_travel([50.0, 50.0, 60.0], h, r).is_ok(), "92.7");
        assert!(check_swept_travel([60.0, 70.0, 60.0], h, r).is_err(), "110");
        let e = check_swept_travel([0.0, 0.0, -101.0], h, r).unwrap_err();
        assert!(e.to_string().contains("ball.velocity"), "{e}");
    }

    /// In the implicit system a contact spring has a block only while it pushes: closer than
    /// both the activation distance and its rest length, and not at the centre. Here the ball
    /// is off the origin; particles at 3 (pushing, along (2, −2, 1) / 3), exactly at the rest
    /// length 6 (a spring that pushes nothing), 7 (stretched), 9 (no spring) and 0 (no
    /// direction); then, with the activation distance 5 below the rest length, one exactly at 5.
    #[test]
    fn a_contact_block_only_while_the_spring_pushes() {
        let h = 0.01;
        let c = [1.0, -2.0, 0.5];
        let at = |o: [f64; 3]| [c[0] + o[0], c[1] + o[1], c[2] + o[2]];
        let blocks_of = |activation_distance: f64, offsets: &[[f64; 3]]| {
            let contact = k300_rest6(activation_distance);
            let mut x0: Vec<[f64; 3]> = offsets.iter().map(|&o| at(o)).collect();
            x0.push(c);
            let (x0, _) = stepped(&x0, &vec![[0.0; 3]; x0.len()], h);
            let n = offsets.len();
            let mut blocks = PointBlocks::default();
            blocks.clear(n + 1);
            contact.add_blocks(&x0, n, h, &mut blocks);
            assert!(blocks.to_ground.iter().all(|g| *g == [0.0; 5]));
            blocks.to_ball
        };
        let b = blocks_of(
            8.0,
            &[
                [2.0, -2.0, 1.0],
                [0.0, 6.0, 0.0],
                [0.0, -7.0, 0.0],
                [0.0, 0.0, -9.0],
                [0.0; 3],
            ],
        );
        let u = [2.0 / 3.0, -2.0 / 3.0, 1.0 / 3.0];
        close([b[0][0], b[0][1], b[0][2]], u, 1e-15, "direction");
        assert_eq!(b[0][3], 0.0, "no isotropic part");
        assert!(
            (b[0][4] - h * h * 300.0).abs() < 1e-15,
            "h² k_c: {:?}",
            b[0]
        );
        for p in 1..6 {
            assert_eq!(b[p], [0.0; 5], "particle {p}");
        }
        let b = blocks_of(5.0, &[[3.0, 0.0, -4.0], [0.0, 4.0, 0.0]]);
        assert_eq!(b[0], [0.0; 5], "at the activation distance: no spring");
        assert!(b[1][4] > 0.0, "within both: {:?}", b[1]);
    }

    /// The row pass's gate: true exactly when some point is strictly within `√r2` of the
    /// centre, whatever the signs and sizes of the offsets (each below chosen so that a
    /// squared term taken as a sum, a quotient, a difference or a product would be wrong).
    #[test]
    fn any_within_is_strictly_within_the_distance() {
        let c = [10.0, -4.0, 2.0];
        let near = |offsets: &[[f64; 3]], r2: f64| {
            let pts: Vec<[f64; 3]> = offsets
                .iter()
                .map(|o| [c[0] + o[0], c[1] + o[1], c[2] + o[2]])
                .collect();
            let axis = |a: usize| pts.iter().map(|p| p[a]).collect::<Vec<f64>>();
            let (xs, ys, zs) = (axis(0), axis(1), axis(2));
            any_within([&xs, &ys, &zs], c, r2)
        };
        assert!(near(&[[0.5, 0.5, 0.5]], 1.0), "0.75 < 1");
        assert!(near(&[[-0.5, 0.5, -0.5]], 1.0), "0.75 < 1");
        assert!(near(&[[2.0, 2.0, 0.1]], 9.0), "8.01 < 9");
        assert!(!near(&[[0.0, 3.0, 0.0]], 9.0), "exactly at the distance");
        assert!(!near(&[[2.0, 2.0, 0.0]], 1.0), "8 > 1");
        assert!(!near(&[[0.0, 2.0, 2.0]], 1.0), "8 > 1");
        assert!(!near(&[[2.0, 0.0, 2.0]], 1.0), "8 > 1");
        assert!(!near(&[[5.0, 0.0, 0.0], [0.0, 0.0, -5.0]], 4.0), "all far");
        assert!(
            near(&[[5.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, -0.2, 0.0]], 4.0),
            "two near"
        );
        assert!(near(&[[0.1, 0.0, 0.0], [0.0, 0.0, -0.2]], 4.0), "all near");
        assert!(!near(&[], 4.0), "no points");
    }

    /// The contact as a term of the force list is the contact law: no uniform acceleration;
    /// `add_forces` the contact's own (forces and count); a row's pass gives each particle
    /// the force of its offset and the ball their reactions, and counts the springs; the
    /// energy is ½ k_c (r − l)² over the springs that push; the rate bound k_c / m.
    #[test]
    fn the_contact_term_is_the_contact_law() {
        let contact = k300_rest6(8.0);
        let term: &dyn ForceTerm = &contact;
        assert_eq!(term.acceleration(), [0.0; 3]);
        let c = [1.0, -2.0, 0.5];
        // Offsets: pushing at 3 and at 4.5, a stretched spring at 7, none at 9.
        let offsets = [
            [2.0, -2.0, 1.0],
            [1.5, -3.0, 3.0],
            [0.0, 7.0, 0.0],
            [0.0, 0.0, -9.0],
        ];
        let n = offsets.len();
        let mut pts: Vec<[f64; 3]> = offsets
            .iter()
            .map(|o| [0, 1, 2].map(|a| c[a] + o[a]))
            .collect();
        pts.push(c);
        let (x, _) = stepped(&pts, &vec![[0.0; 3]; n + 1], 0.0);
        let v = crate::integrate::zeros3(n + 1);
        let mut f_term = crate::integrate::zeros3(n + 1);
        let mut f_law = crate::integrate::zeros3(n + 1);
        assert_eq!(term.add_forces(&x, &v, n, &mut f_term), 3);
        assert_eq!(contact.add_forces(&x, n, &mut f_law), 3);
        assert_eq!(f_term, f_law);
        // The row pass over the four particles, with forces already there added to.
        let mut acc = [vec![0.5; n], vec![0.0; n], vec![0.0; n]];
        let mut ball = [0.0, 1.0, 0.0];
        let row = Row {
            p0: 0,
            x: [&x[0][..n], &x[1][..n], &x[2][..n]],
            v: [&v[0][..n], &v[1][..n], &v[2][..n]],
            ball: c,
        };
        let [ax_, ay_, az_] = &mut acc;
        assert_eq!(term.add_row(&row, [ax_, ay_, az_], &mut ball), 3);
        let mut reaction = [0.0, 1.0, 0.0];
        for (p, o) in offsets.iter().enumerate() {
            let l = (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]).sqrt();
            let want = contact.force(*o, l).unwrap_or([0.0; 3]);
            let had = [0.5, 0.0, 0.0];
            close(
                [acc[0][p], acc[1][p], acc[2][p]],
                [0, 1, 2].map(|a| had[a] + want[a]),
                1e-12,
                "row force",
            );
            for a in 0..3 {
                reaction[a] -= want[a];
            }
        }
        close(ball, reaction, 1e-12, "the ball's reaction");
        // The same row, far from the ball: nothing.
        let mut acc2 = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let mut ball2 = [0.0; 3];
        let far = Row {
            ball: [100.0, 0.0, 0.0],
            ..row
        };
        let [a2, b2, c2] = &mut acc2;
        assert_eq!(term.add_row(&far, [a2, b2, c2], &mut ball2), 0);
        assert!(acc2.iter().all(|a| a.iter().all(|&f| f == 0.0)) && ball2 == [0.0; 3]);
        let e = term.energy(&x, n);
        let want = 0.5 * 300.0 * ((6.0f64 - 3.0).powi(2) + (6.0f64 - 4.5).powi(2));
        assert!((e - want).abs() < 1e-9, "energy {e} against {want}");
        assert_eq!(term.rates(2.0), (150.0, 0.0));
        // With the activation distance (5) below the rest length: a particle exactly at 5 has
        // no spring, one at 4 pushes with ½ k_c (6 − 4)².
        let short = k300_rest6(5.0);
        let mut x = crate::integrate::zeros3(3);
        x[1][0] = 5.0;
        x[2][1] = -4.0;
        assert_eq!(ForceTerm::energy(&short, &x, 2), 0.5 * 300.0 * 4.0);
    }

    /// On a net big enough to run in parallel chunks, and on a small one, each particle gets
    /// the force of its own offset from the ball (`Contact::force`), the ball the sum of their
    /// reactions, and the count is the number of springs that exist.
    #[test]
    fn add_forces_is_each_particles_own_force_and_the_ball_their_reaction() {
        let contact = k300_rest6(8.0);
        // Below the parallel threshold in one chunk and in two, and above it in three.
        for n in [9, CHUNK + 300, crate::par::PARALLEL_THRESHOLD + CHUNK + 5] {
            // Particles on a wavy line through the ball, 0.003 apart, so that the chunk
            // boundaries (4096 apart) fall inside the activation sphere.
            let mut x = crate::integrate::zeros3(n + 1);
            let centre = [0.5 * n as f64 * 0.003, 0.25, -0.5];
            for p in 0..n {
                let t = p as f64 * 0.003;
                x[0][p] = t;
                x[1][p] = 0.5 * (t - centre[0]).sin();
                x[2][p] = 0.0;
            }
            for ax in 0..3 {
                x[ax][n] = centre[ax];
            }
            let mut f = crate::integrate::zeros3(n + 1);
            f[2][3] = 1.5; // forces already there are added to
            let count = contact.add_forces(&x, n, &mut f);
            let (mut want_count, mut ball) = (0, [0.0; 3]);
            for p in 0..n {
                let d = [0, 1, 2].map(|ax| x[ax][p] - centre[ax]);
                let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                let want = match contact.force(d, l) {
                    Some(fp) => {
                        want_count += 1;
                        fp
                    }
                    None => [0.0; 3],
                };
                let had = if p == 3 { [0.0, 0.0, 1.5] } else { [0.0; 3] };
                for ax in 0..3 {
                    ball[ax] -= want[ax];
                    assert_eq!(
                        f[ax][p],
                        had[ax] + want[ax],
                        "particle {p} axis {ax}, n {n}"
                    );
                }
            }
            assert!(
                want_count >= n.min(5000),
                "the ball touches the net: {want_count}"
            );
            assert_eq!(count, want_count, "n {n}");
            let fb = [f[0][n], f[1][n], f[2][n]];
            close(fb, ball, 1e-9 * want_count as f64, "the ball's reaction");
        }
    }

    /// The swept test is a test of the path: a particle that moves away from the sphere over
    /// the step (outside it, or inside it) is not struck, even where its velocity at the
    /// step's end points at the ball (as an explicit or RK4 step can leave it); one whose
    /// path passes the sphere by is not struck either.
    #[test]
    fn a_particle_moving_away_over_the_step_is_not_struck() {
        let contact = Contact::new(&ContactConfig::default());
        let (r, h) = (1.0, 0.01);
        // Outside at 2, inside at 0.5, and passing the sphere 1.5 from its centre; ball last.
        let x0 = [[0.0, 0.0, 2.0], [0.5, 0.0, 0.0], [-3.0, 1.5, 0.0], [0.0; 3]];
        let v = [
            [0.0, 0.0, 10.0],
            [10.0, 0.0, 0.0],
            [600.0, 0.0, 0.0],
            [0.0; 3],
        ];
        let (start, mut s) = stepped(&x0, &v, h);
        // The end-of-step velocities point at the ball: only the paths recede.
        s.v[2][0] = -10.0;
        s.v[0][1] = -10.0;
        s.v[1][2] = -10.0;
        let inv_mass = [1.0, 1.0, 1.0, 0.1];
        let before = s.clone();
        let mut scratch = SweepScratch::default();
        assert_eq!(
            contact.sweep(r, &start, &mut s, &inv_mass, h, &mut scratch),
            0
        );
        assert_eq!(s, before);
    }

    /// A pinned particle (inverse mass 0) is an immovable obstacle: the ball that runs into it
    /// takes the whole impulse (its normal velocity goes to the particle's, 0), and is moved
    /// back over the rest of the step to touch it. Were the ball pinned too, nothing moves (no
    /// impulse, no NaN from 0/0).
    #[test]
    fn a_pinned_particle_stops_the_ball_alone() {
        let contact = Contact::new(&ContactConfig::default());
        let (r, h) = (1.0, 0.01);
        // The ball at the origin moving +z at 150 meets the particle at z = 2 at t = 2/3.
        let (start, mut s) = stepped(
            &[[0.0, 0.0, 2.0], [0.0; 3]],
            &[[0.0; 3], [0.0, 0.0, 150.0]],
            h,
        );
        let mut scratch = SweepScratch::default();
        let mut hit = s.clone();
        assert_eq!(
            contact.sweep(r, &start, &mut hit, &[0.0, 0.5], h, &mut scratch),
            1
        );
        assert_eq!([hit.v[2][0], hit.x[2][0]], [0.0, 2.0], "the particle stays");
        assert!(
            hit.v[2][1].abs() < 1e-12,
            "the ball stopped: {}",
            hit.v[2][1]
        );
        // 1.5 over the step, less (1 − 2/3) h 150 = 0.5 given back: touching at z = 1.
        assert!(
            (hit.x[2][1] - 1.0).abs() < 1e-12,
            "the ball at {}",
            hit.x[2][1]
        );
        let before = s.clone();
        assert_eq!(
            contact.sweep(r, &start, &mut s, &[0.0, 0.0], h, &mut scratch),
            0
        );
        assert_eq!(s, before, "both pinned");
    }

    /// Restitution 0 never pulls: a particle whose path meets the sphere but whose velocity at
    /// the step's end already points away from the ball (a spring turned it within the step,
    /// as an explicit or RK4 step can leave it) gets no impulse.
    #[test]
    fn a_hit_whose_end_velocity_recedes_gets_no_impulse() {
        let contact = Contact::new(&ContactConfig::default());
        let (r, h) = (1.0, 0.01);
        let (start, mut s) = stepped(
            &[[0.0, 0.0, 2.0], [0.0; 3]],
            &[[0.0, 0.0, -150.0], [0.0; 3]],
            h,
        );
        s.v[2][0] = 10.0;
        let before = s.clone();
        let mut scratch = SweepScratch::default();
        assert_eq!(
            contact.sweep(r, &start, &mut s, &[1.0, 0.5], h, &mut scratch),
            0
        );
        assert_eq!(s, before);
    }

    /// Each `[contact]` number must be finite and >= 0, and the error names the key.
    #[test]
    fn contact_values_out_of_range_are_refused_by_name() {
        assert!(ContactConfig::default().validate().is_ok());
        let zero = ContactConfig {
            stiffness: 0.0,
            activation_distance: 0.0,
            rest_length: 0.0,
            ..ContactConfig::default()
        };
        assert!(zero.validate().is_ok(), "0 is allowed");
        for (key, bad) in [
            (
                "contact.stiffness",
                ContactConfig {
                    stiffness: -1.0,
                    ..ContactConfig::default()
                },
            ),
            (
                "contact.activation_distance",
                ContactConfig {
                    activation_distance: f64::NAN,
                    ..ContactConfig::default()
                },
            ),
            (
                "contact.rest_length",
                ContactConfig {
                    rest_length: -0.5,
                    ..ContactConfig::default()
                },
            ),
        ] {
            let e = bad.validate().unwrap_err().to_string();
            assert!(e.contains(key), "{key}: {e}");
        }
    }
}
