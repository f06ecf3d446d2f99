//! `[wind]`: air blowing on the net, as a term of the force list ([`Wind`]).
//!
//! Each grid cell of the net is two triangles, `(i, j) (i+1, j) (i+1, j+1)` and
//! `(i, j) (i+1, j+1) (i, j+1)`. A triangle of area `A` and unit normal `n̂`, whose corners
//! move at the mean velocity `v_f`, sees the air at `w = v_air(t) − v_f` and feels
//!
//! ```text
//! F = ½ ρ A |w|² [ C_D c n̂  +  C_L (c n̂ − c² ŵ) ],     c = n̂ · ŵ,
//! ```
//!
//! a third on each corner: the drag `C_D` along the normal (a plate facing the wind, `|c| = 1`,
//! feels `½ ρ C_D A |w|²` along `w`; edge on, nothing) and the lift `C_L` across the flow
//! (`(c n̂ − c² ŵ) · ŵ = 0`; it peaks at 45° and vanishes facing the wind and edge on). Both are
//! two-sided: `F` is the same for `n̂` and `−n̂`. It is Bullet's two-sided lift–drag aero
//! model (`btSoftBody::eAeroModel::F_TwoSidedLiftDrag`) with the drag taken along the normal
//! instead of along `w`, as the issue asks; see docs/model.md for the units.
//!
//! The gust scales the air's velocity: `v_air(t) = velocity · (1 + gust_amplitude ·
//! sin(2π t / gust_period))`; the simulator sets `t` at the start of each sub-step.
//!
//! The force on a particle depends on its neighbours' positions (other rows of the fused
//! sweep), so [`ForceTerm::prepare`] computes every particle's force once, from the state at
//! the sweep's start; [`ForceTerm::add_forces`] computes them afresh at the state it is given.
//! Both loop over the cells in one fixed order, so the result is the same bits at any thread
//! count. Wind stores no energy; it does work, which the divergence watch adds to the energy
//! the scene had (see [`crate::goal::GoalSim::step`]).

use serde::{Deserialize, Serialize};

use crate::check::{finite_vec, non_negative, positive};
use crate::error::SceneError;
use crate::term::{ForceTerm, PointBlocks, Row};
use crate::Vec3s;

/// `[wind]`: the air's velocity and the coefficients of the force on the net's faces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WindConfig {
    /// The air's velocity `[x, y, z]`, units/s. Default `[0, 0, 0]`.
    pub velocity: [f64; 3],
    /// Drag coefficient C_D (along a face's normal). Default 1 (a flat plate's is about 1.2).
    pub drag: f64,
    /// Lift coefficient C_L (across the flow). Default 0.
    pub lift: f64,
    /// Density of the air, mass per cubic unit. Default 1.2e-6 (1.2 kg/m³ in kilograms per
    /// cubic centimetre, the units of the built-in scenes).
    pub air_density: f64,
    /// Relative amplitude of the gust: the air's velocity is scaled by
    /// `1 + gust_amplitude · sin(2π t / gust_period)`. Default 0 (a steady wind).
    pub gust_amplitude: f64,
    /// Period of the gust, s. Default 1.
    pub gust_period: f64,
}

impl Default for WindConfig {
    fn default() -> Self {
        WindConfig {
            velocity: [0.0; 3],
            drag: 1.0,
            lift: 0.0,
            air_density: 1.2e-6,
            gust_amplitude: 0.0,
            gust_period: 1.0,
        }
    }
}

impl WindConfig {
    /// Checks every `[wind]` value against its allowed range.
    pub fn validate(&self) -> Result<(), SceneError> {
        finite_vec("wind.velocity", &self.velocity)?;
        non_negative("wind.drag", self.drag)?;
        non_negative("wind.lift", self.lift)?;
        non_negative("wind.air_density", self.air_density)?;
        non_negative("wind.gust_amplitude", self.gust_amplitude)?;
        positive("wind.gust_period", self.gust_period)?;
        Ok(())
    }
}

/// The keys of `[wind]` (dotted name, what it is and its unit).
pub const KEYS: &[(&str, &str)] = &[
    ("wind.velocity", "the air's velocity [x, y, z], units/s"),
    (
        "wind.drag",
        "drag coefficient C_D, along a face's normal, >= 0",
    ),
    ("wind.lift", "lift coefficient C_L, across the flow, >= 0"),
    (
        "wind.air_density",
        "density of the air, mass per cubic unit",
    ),
    (
        "wind.gust_amplitude",
        "gust: the velocity is scaled by 1 + amplitude sin(2 pi t / period), >= 0",
    ),
    ("wind.gust_period", "period of the gust, s, > 0"),
];

#[inline]
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline]
fn at(x: &Vec3s, p: usize) -> [f64; 3] {
    [x[0][p], x[1][p], x[2][p]]
}

/// The wind on a net of `nx × ny` particles (a force term: see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Wind {
    /// The air's velocity, units/s (before the gust).
    pub velocity: [f64; 3],
    /// Drag coefficient C_D.
    pub drag: f64,
    /// Lift coefficient C_L.
    pub lift: f64,
    /// Air density ρ.
    pub air_density: f64,
    /// Relative amplitude of the gust.
    pub gust_amplitude: f64,
    /// Period of the gust, s.
    pub gust_period: f64,
    nx: usize,
    ny: usize,
    /// Rest area of a triangle (half a cell), for the damping rate.
    rest_area: f64,
    /// The time the air's velocity is taken at, s ([`Wind::set_time`]).
    time: f64,
    /// Each particle's force at the state of the last [`ForceTerm::prepare`].
    prepared: Vec<[f64; 3]>,
}

impl Wind {
    /// The wind of `cfg` on a net of `nx × ny` particles spaced `spacing` at rest.
    #[must_use]
    pub fn new(cfg: &WindConfig, nx: usize, ny: usize, spacing: [f64; 2]) -> Wind {
        Wind {
            velocity: cfg.velocity,
            drag: cfg.drag,
            lift: cfg.lift,
            air_density: cfg.air_density,
            gust_amplitude: cfg.gust_amplitude,
            gust_period: cfg.gust_period,
            nx,
            ny,
            rest_area: 0.5 * spacing[0] * spacing[1],
            time: 0.0,
            prepared: Vec::new(),
        }
    }

    /// Takes the parameters of `cfg` (a live edit; the net and the time are kept).
    pub fn set_config(&mut self, cfg: &WindConfig) {
        self.velocity = cfg.velocity;
        self.drag = cfg.drag;
        self.lift = cfg.lift;
        self.air_density = cfg.air_density;
        self.gust_amplitude = cfg.gust_amplitude;
        self.gust_period = cfg.gust_period;
    }

    /// The parameters as a `[wind]` section.
    #[must_use]
    pub fn config(&self) -> WindConfig {
        WindConfig {
            velocity: self.velocity,
            drag: self.drag,
            lift: self.lift,
            air_density: self.air_density,
            gust_amplitude: self.gust_amplitude,
            gust_period: self.gust_period,
        }
    }

    /// Sets the time the gust is evaluated at, s.
    pub fn set_time(&mut self, t: f64) {
        self.time = t;
    }

    /// The air's velocity at the present time, gust included, units/s.
    #[must_use]
    pub fn air(&self) -> [f64; 3] {
        let s = 1.0
            + self.gust_amplitude * (std::f64::consts::TAU * self.time / self.gust_period).sin();
        [
            self.velocity[0] * s,
            self.velocity[1] * s,
            self.velocity[2] * s,
        ]
    }

    /// The force on a triangle with corners at `x` moving at `v`, in air moving at `air`
    /// (the formula of the module documentation), and its area. A degenerate triangle or one
    /// at rest in the air feels none.
    #[must_use]
    pub fn face_force(&self, air: [f64; 3], x: [[f64; 3]; 3], v: [[f64; 3]; 3]) -> [f64; 3] {
        let n = cross(sub(x[1], x[0]), sub(x[2], x[0]));
        let nn = dot(n, n).sqrt();
        let vf: [f64; 3] = std::array::from_fn(|a| (v[0][a] + v[1][a] + v[2][a]) / 3.0);
        let w = sub(air, vf);
        let wl = dot(w, w).sqrt();
        if nn == 0.0 || wl == 0.0 {
            return [0.0; 3];
        }
        let nh = [n[0] / nn, n[1] / nn, n[2] / nn];
        let wn = dot(nh, w);
        // ½ ρ A, with A = |n| / 2.
        let k = 0.25 * self.air_density * nn;
        let along_n = k * (self.drag + self.lift) * wl * wn;
        let along_w = k * self.lift * wn * wn / wl;
        std::array::from_fn(|a| along_n * nh[a] - along_w * w[a])
    }

    /// The corners of the two triangles of cell (i, j), by particle index.
    #[inline]
    fn triangles(&self, i: usize, j: usize) -> [[usize; 3]; 2] {
        let p00 = j * self.nx + i;
        let (p10, p01) = (p00 + 1, p00 + self.nx);
        let p11 = p01 + 1;
        [[p00, p10, p11], [p00, p11, p01]]
    }

    /// Calls `add(p, f)` with each particle's share of each triangle's force, cells in order
    /// (at velocities `v`, or with the net at rest for `None`).
    fn each_share(&self, x: &Vec3s, v: Option<&Vec3s>, mut add: impl FnMut(usize, [f64; 3])) {
        let vel = |p: usize| v.map_or([0.0; 3], |v| at(v, p));
        let air = self.air();
        for j in 0..self.ny.saturating_sub(1) {
            for i in 0..self.nx.saturating_sub(1) {
                for t in self.triangles(i, j) {
                    let f = self.face_force(
                        air,
                        [at(x, t[0]), at(x, t[1]), at(x, t[2])],
                        [vel(t[0]), vel(t[1]), vel(t[2])],
                    );
                    let third = [f[0] / 3.0, f[1] / 3.0, f[2] / 3.0];
                    for p in t {
                        add(p, third);
                    }
                }
            }
        }
    }

    /// The power the prepared forces deliver at velocities `v`, Σ f_p · v_p (the divergence
    /// watch's account of the wind's work).
    #[must_use]
    pub fn power(&self, v: &Vec3s) -> f64 {
        self.prepared
            .iter()
            .enumerate()
            .map(|(p, f)| f[0] * v[0][p] + f[1] * v[1][p] + f[2] * v[2][p])
            .sum()
    }

    /// Force per unit of speed on one particle at most, at the peak wind over a net at rest:
    /// six triangles, a third of each one's (the row sum: a third of the force, from the three
    /// corners' velocities), `|∂F/∂w| ≤ ½ ρ A (2 C_D + 5 C_L) |w|`.
    fn damping_bound(&self) -> f64 {
        let speed = dot(self.velocity, self.velocity).sqrt() * (1.0 + self.gust_amplitude);
        6.0 / 3.0
            * 0.5
            * self.air_density
            * self.rest_area
            * (2.0 * self.drag + 5.0 * self.lift)
            * speed
    }
}

impl ForceTerm for Wind {
    fn acceleration(&self) -> [f64; 3] {
        [0.0; 3]
    }

    fn add_forces(&self, x: &Vec3s, v: &Vec3s, _n: usize, f: &mut Vec3s) -> usize {
        self.each_share(x, Some(v), |p, s| {
            for a in 0..3 {
                f[a][p] += s[a];
            }
        });
        0
    }

    fn add_row(&self, row: &Row<'_>, acc: [&mut [f64]; 3], _: &mut [f64; 3]) -> usize {
        let [ax, ay, az] = acc;
        let len = ax.len();
        for (i, f) in self.prepared[row.p0..row.p0 + len].iter().enumerate() {
            ax[i] += f[0];
            ay[i] += f[1];
            az[i] += f[2];
        }
        0
    }

    /// Never: the wind's forces reach every face.
    fn idle_on(&self, _: [&[f64]; 3], _: [f64; 3]) -> bool {
        false
    }

    /// The damping part of the drag along the normal, linearised at a net at rest (implicit
    /// Euler's right-hand side evaluates the forces at v = 0, see [`ForceTerm::add_forces`]):
    /// with `w` the air's velocity, `∂F/∂v_f` along `n̂` is `−½ ρ C_D A |w| (1 + c²)`. A corner
    /// feels a third of the face's force and the face moves at the mean of its corners, so the
    /// exact blocks join the three corners (a ninth each); [`PointBlocks`] holds a particle's
    /// own block only, so each corner takes the row sum, a third (lumped: exact when the face
    /// moves as one, the mode the wind damps), as the block `h D u uᵀ` along its mean normal
    /// `u`. The rest of the Jacobian (the lift's, the normal's turn with the positions) is left
    /// out: it is not symmetric, and the matrix must stay definite.
    fn add_blocks(&self, x: &Vec3s, n: usize, h: f64, blocks: &mut PointBlocks) {
        let air = self.air();
        let wl = dot(air, air).sqrt();
        if wl == 0.0 {
            return; // still air: c would be 0/0 (no drag or no density: every coefficient 0)
        }
        let mut normal = vec![[0.0f64; 3]; n];
        let mut coef = vec![0.0f64; n];
        for j in 0..self.ny.saturating_sub(1) {
            for i in 0..self.nx.saturating_sub(1) {
                for t in self.triangles(i, j) {
                    let nv = cross(sub(at(x, t[1]), at(x, t[0])), sub(at(x, t[2]), at(x, t[0])));
                    let nn = dot(nv, nv).sqrt();
                    if nn == 0.0 {
                        continue;
                    }
                    let c = dot(nv, air) / (nn * wl);
                    let d = 0.25 * self.air_density * nn * self.drag * wl * (1.0 + c * c) / 3.0;
                    for p in t {
                        coef[p] += d;
                        for a in 0..3 {
                            normal[p][a] += 0.5 * nv[a];
                        }
                    }
                }
            }
        }
        for p in 0..n {
            let u = normal[p];
            let l = dot(u, u).sqrt();
            // (A zero coefficient adds nothing: `PointBlocks::add` skips cu = 0.)
            if l > 0.0 {
                PointBlocks::add(
                    &mut blocks.to_ground[p],
                    [u[0] / l, u[1] / l, u[2] / l],
                    0.0,
                    h * coef[p],
                );
            }
        }
    }

    /// None: the wind stores no energy (its work is counted apart, see the module docs).
    fn energy(&self, _: &Vec3s, _: usize) -> f64 {
        0.0
    }

    /// No stiffness; a damping rate of at most `Wind::damping_bound` / m (at the peak wind,
    /// rest areas).
    fn rates(&self, m: f64) -> (f64, f64) {
        (0.0, self.damping_bound() / m)
    }

    /// The air does not blow on the ball.
    fn add_ball(&self, _: &Vec3s, _: &Vec3s, _: usize, _: &mut [f64; 3]) {}

    fn prepare(&mut self, x: &Vec3s, v: &Vec3s) {
        self.prepare_at(x, Some(v));
    }
}

impl Wind {
    /// [`ForceTerm::prepare`] at velocities `v`, or with the net at rest for `None` (the
    /// force implicit Euler's right-hand side takes, whose power bounds the wind's work in
    /// an implicit step: see [`crate::goal::GoalSim::step`]).
    pub fn prepare_at(&mut self, x: &Vec3s, v: Option<&Vec3s>) {
        let n = self.nx * self.ny;
        let mut out = std::mem::take(&mut self.prepared);
        out.clear();
        out.resize(n, [0.0; 3]);
        self.each_share(x, v, |p, s| {
            for a in 0..3 {
                out[p][a] += s[a];
            }
        });
        self.prepared = out;
    }
}

#[cfg(test)]
#[path = "wind_tests.rs"]
mod tests;
