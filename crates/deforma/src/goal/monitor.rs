//! The divergence watch of a goal run: one pass over the state per step, and the checks of
//! [`GoalSim::step`]'s stage 5.

use rayon::prelude::*;

use super::*;
use crate::par::parallel;

/// Particles per chunk of the monitor pass (fixed: sums in a fixed order).
pub(super) const MONITOR_CHUNK: usize = crate::par::CHUNK;

/// One pass over the state: what the divergence check and the stability estimate need. It
/// reads positions and velocities once, as sums a compiler can vectorise; which particle is
/// non-finite or fastest is looked up only when a message needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Monitor {
    /// Some position or velocity is not finite (a sum went non-finite).
    pub(super) nonfinite: bool,
    /// Kinetic energy, net and ball.
    pub(super) kinetic: f64,
    /// Work done by gravity since the last rebase, Σ m g·(x − x_start).
    pub(super) gravity_work: f64,
    /// The work gravity does over the next step at the present velocities, |g · Σ m v| dt:
    /// an integrator whose positions lag its velocities by a step (explicit Euler) shows that
    /// much kinetic energy before the positions show the work (0 where the pass does not
    /// measure Σ v: the fused symplectic sweep, whose positions lead).
    pub(super) gravity_lead: f64,
}

impl Default for Monitor {
    fn default() -> Self {
        Monitor {
            nonfinite: false,
            kinetic: 0.0,
            gravity_work: 0.0,
            gravity_lead: 0.0,
        }
    }
}

/// One chunk's share of a [`Monitor`] pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct MonitorPart {
    /// Σ |v|² over the chunk's net particles.
    pub(super) v2: f64,
    /// Σ x per axis.
    pub(super) sx: [f64; 3],
    /// Σ v per axis (not measured by the fused sweep: zeros there).
    pub(super) sv: [f64; 3],
}

impl Default for MonitorPart {
    fn default() -> Self {
        MonitorPart {
            v2: 0.0,
            sx: [0.0; 3],
            sv: [0.0; 3],
        }
    }
}

impl GoalSim {
    /// One pass over the state (see [`Monitor`]), in fixed chunks summed in order.
    pub(super) fn scan(&mut self) -> Monitor {
        if let Some(p) = self.fused_sums.take() {
            return self.monitor_from(p.v2, p.sx, p.sv);
        }
        let n = self.net.len();
        let (x, v) = (&self.state.x, &self.state.v);
        let chunk = |c: usize, out: &mut MonitorPart| {
            let r = c * MONITOR_CHUNK..((c + 1) * MONITOR_CHUNK).min(n);
            let mut m = MonitorPart::default();
            for a in 0..3 {
                m.sx[a] = x[a][r.clone()].iter().sum();
                m.sv[a] = v[a][r.clone()].iter().sum();
            }
            let (vx, vy, vz) = (&v[0][r.clone()], &v[1][r.clone()], &v[2][r]);
            m.v2 = vx
                .iter()
                .zip(vy)
                .zip(vz)
                .map(|((a, b), c)| a * a + b * b + c * c)
                .sum();
            *out = m;
        };
        let parts = &mut self.monitor_parts;
        if parallel(n) {
            parts
                .par_iter_mut()
                .enumerate()
                .for_each(|(c, o)| chunk(c, o));
        } else {
            parts.iter_mut().enumerate().for_each(|(c, o)| chunk(c, o));
        }
        let (mut v2, mut sx, mut sv) = (0.0, [0.0; 3], [0.0; 3]);
        for p in parts.iter() {
            v2 += p.v2;
            for a in 0..3 {
                sx[a] += p.sx[a];
                sv[a] += p.sv[a];
            }
        }
        self.monitor_from(v2, sx, sv)
    }

    /// The monitor from the net's Σ|v|² and Σx (a pass of [`GoalSim::scan`], or the fused
    /// sweep's own sums) and the ball.
    pub(super) fn monitor_from(&self, v2: f64, sx: [f64; 3], sv: [f64; 3]) -> Monitor {
        let mut total = Monitor::default();
        let (c, vb) = (self.ball_position(), self.ball_velocity());
        let (m, big_m, g) = (
            self.net.node_mass,
            self.ball.mass,
            self.forces.gravity.acceleration,
        );
        total.kinetic =
            0.5 * m * v2 + 0.5 * big_m * (vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2]);
        total.gravity_work = (0..3)
            .map(|a| g[a] * (m * (sx[a] - self.sx_start[a]) + big_m * (c[a] - self.ball_start[a])))
            .sum();
        total.gravity_lead = (0..3)
            .map(|a| g[a] * (m * sv[a] + big_m * vb[a]))
            .sum::<f64>()
            .abs()
            * self.dt;
        // A NaN or infinity anywhere makes its sum non-finite (0 × inf included).
        total.nonfinite = !(v2.is_finite()
            && sx.iter().all(|u| u.is_finite())
            && c.iter().chain(&vb).all(|u| u.is_finite()));
        total
    }

    /// The first particle (the ball last) with a non-finite position or velocity.
    fn first_nonfinite(&self) -> Option<usize> {
        (0..self.state.len()).find(|&p| {
            let (x, v) = (self.state.position(p), self.state.velocity(p));
            !x.iter().chain(&v).all(|u| u.is_finite())
        })
    }

    /// The fastest net particle.
    fn fastest(&self) -> usize {
        let v = &self.state.v;
        (0..self.net.len())
            .max_by(|&a, &b| {
                let s = |p: usize| v[0][p] * v[0][p] + v[1][p] * v[1][p] + v[2][p] * v[2][p];
                s(a).total_cmp(&s(b))
            })
            .unwrap_or(0)
    }

    fn who(&self, p: usize) -> String {
        if p == self.net.len() {
            "the ball".to_string()
        } else {
            format!(
                "particle {p} (i {}, j {})",
                p % self.net.nx,
                p / self.net.nx
            )
        }
    }

    pub(super) fn diverged(&self, what: String) -> SimError {
        SimError::Diverged {
            step: self.steps,
            time: self.time,
            what,
            dt: self.dt,
            integrator: self.integrator.name().to_string(),
        }
    }

    /// How the (sub-)step compares with the integrator's stability limit, for messages.
    fn limit_note(&self, h: f64) -> String {
        if h > self.stability_limit {
            format!(
                "; the (sub-)step {h:e} s is above the estimated stability limit {:.3e} s of {} for this net",
                self.stability_limit,
                self.integrator.name()
            )
        } else {
            String::new()
        }
    }

    /// Stage 5: the checks of [`GoalSim::step`].
    pub(super) fn check(&mut self, h: f64) -> Result<(), SimError> {
        let mon = self.monitor;
        if let Some(p) = mon.nonfinite.then(|| self.first_nonfinite()).flatten() {
            let (x, v) = (self.state.position(p), self.state.velocity(p));
            let (what, value) = if x.iter().all(|u| u.is_finite()) {
                ("velocity", v)
            } else {
                ("position", x)
            };
            return Err(SimError::NonFinite {
                step: self.steps,
                time: self.time,
                what: format!("{} {what}", self.who(p)),
                value: format!("{value:?}"),
                dt: self.dt,
                integrator: self.integrator.name().to_string(),
            });
        }
        let avail = (self.energy0 + mon.gravity_work + mon.gravity_lead + self.extra_work).max(0.0);
        let bound = ENERGY_FACTOR * avail + self.energy_floor;
        if mon.kinetic > bound {
            self.limit();
            let fastest = self.fastest();
            let vmax = self
                .state
                .velocity(fastest)
                .iter()
                .map(|u| u * u)
                .sum::<f64>()
                .sqrt();
            let vlim = (2.0 * bound / self.net.node_mass).sqrt();
            return Err(self.diverged(format!(
                "the kinetic energy {:.4e} exceeds {ENERGY_FACTOR} x the energy the scene ever had \
                 ({:.4e}: {:.4e} at the start plus {:.4e} of work by gravity), which springs, \
                 damping and contacts cannot create; the fastest, {}, moves at {vmax:.4e} units/s \
                 (energy allows at most {vlim:.4e}){}",
                mon.kinetic,
                avail,
                self.energy0,
                mon.gravity_work,
                self.who(fastest),
                self.limit_note(h)
            )));
        }
        let tear_limit =
            ((TEAR_FRACTION * self.initial_springs as f64).ceil() as usize).max(TEAR_MIN);
        if self.tear_sum >= tear_limit && h > self.limit() {
            let window = self.tear_ring.len().min(self.steps as usize) as f64 * self.dt;
            return Err(self.diverged(format!(
                "runaway tearing: {} springs broke in the last {window:.3} s (of {} at the start) \
                 while the (sub-)step {h:e} s is above the estimated stability limit {:.3e} s of \
                 {} for this net, so the tearing is the integrator's instability, not the \
                 physics",
                self.tear_sum,
                self.initial_springs,
                self.stability_limit,
                self.integrator.name()
            )));
        }
        Ok(())
    }
}
