//! Time integrators, in one place: a [`Dynamics`] gives accelerations for a [`State`], and
//! [`step`] advances the state by one `dt` with the chosen [`Integrator`].

use rayon::prelude::*;

use serde::{Deserialize, Serialize};

use crate::check::{num, positive};
use crate::error::SceneError;
use crate::par::parallel;
use crate::Vec3s;

/// Positions and velocities of a set of particles, as flat arrays per axis.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Positions, `x[axis][particle]`.
    pub x: Vec3s,
    /// Velocities, `v[axis][particle]`.
    pub v: Vec3s,
}

impl State {
    /// `n` particles at rest at the origin.
    pub fn zeros(n: usize) -> State {
        State {
            x: zeros3(n),
            v: zeros3(n),
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x[0].len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Position of particle `p`.
    pub fn position(&self, p: usize) -> [f64; 3] {
        [self.x[0][p], self.x[1][p], self.x[2][p]]
    }

    /// Velocity of particle `p`.
    pub fn velocity(&self, p: usize) -> [f64; 3] {
        [self.v[0][p], self.v[1][p], self.v[2][p]]
    }
}

/// Three zeroed arrays of length `n`.
pub fn zeros3(n: usize) -> Vec3s {
    Vec3s::zeros(n)
}

/// Something that can be integrated: it gives the accelerations at a state.
pub trait Dynamics {
    /// Writes the accelerations at state `s` into `a` (overwriting it). Fixed particles get 0.
    fn accelerations(&mut self, s: &State, a: &mut Vec3s);
}

/// Scratch buffers for the integrators, kept apart from the state so a step allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    a: Vec3s,
    stage: Option<Box<Rk4Buffers>>,
}

#[derive(Debug, Clone)]
struct Rk4Buffers {
    tmp: State,
    a: [Vec3s; 4],
    v: [Vec3s; 4],
}

impl Scratch {
    /// Buffers sized for `n` particles.
    pub fn new(n: usize) -> Scratch {
        Scratch {
            a: zeros3(n),
            stage: None,
        }
    }
}

/// `y[i] += s * x[i]` on every axis, in parallel for large arrays.
pub fn axpy(y: &mut Vec3s, s: f64, x: &Vec3s) {
    for (ya, xa) in y.iter_mut().zip(x) {
        if parallel(ya.len()) {
            ya.par_chunks_mut(crate::par::CHUNK)
                .zip(xa.par_chunks(crate::par::CHUNK))
                .for_each(|(yc, xc)| yc.iter_mut().zip(xc).for_each(|(y, x)| *y += s * x));
        } else {
            ya.iter_mut().zip(xa).for_each(|(y, x)| *y += s * x);
        }
    }
}

/// `out[i] = y[i] + s * x[i]` on every axis.
pub fn add_scaled(out: &mut Vec3s, y: &Vec3s, s: f64, x: &Vec3s) {
    for ((oa, ya), xa) in out.iter_mut().zip(y).zip(x) {
        if parallel(oa.len()) {
            oa.par_chunks_mut(crate::par::CHUNK)
                .zip(ya.par_chunks(crate::par::CHUNK))
                .zip(xa.par_chunks(crate::par::CHUNK))
                .for_each(|((oc, yc), xc)| {
                    for ((o, y), x) in oc.iter_mut().zip(yc).zip(xc) {
                        *o = y + s * x;
                    }
                });
        } else {
            for ((o, y), x) in oa.iter_mut().zip(ya).zip(xa) {
                *o = y + s * x;
            }
        }
    }
}

fn copy3(dst: &mut Vec3s, src: &Vec3s) {
    for (d, s) in dst.iter_mut().zip(src) {
        d.copy_from_slice(s);
    }
}

/// Advances `s` by `dt` with an explicit integrator. `ImplicitEuler` is not handled here (it
/// needs the Jacobians of the forces; see `crate::implicit`); passing it is a logic error and
/// falls back to symplectic Euler.
pub fn step(
    integrator: Integrator,
    s: &mut State,
    dt: f64,
    scratch: &mut Scratch,
    dyn_: &mut impl Dynamics,
) {
    let n = s.len();
    if scratch.a[0].len() != n {
        scratch.a = zeros3(n);
    }
    match integrator {
        Integrator::ExplicitEuler => {
            dyn_.accelerations(s, &mut scratch.a);
            axpy(&mut s.x, dt, &s.v);
            axpy(&mut s.v, dt, &scratch.a);
        }
        Integrator::SymplecticEuler | Integrator::ImplicitEuler => {
            dyn_.accelerations(s, &mut scratch.a);
            axpy(&mut s.v, dt, &scratch.a);
            axpy(&mut s.x, dt, &s.v);
        }
        Integrator::Rk4 => {
            let b = scratch.stage.get_or_insert_with(|| {
                Box::new(Rk4Buffers {
                    tmp: State::zeros(n),
                    a: [zeros3(n), zeros3(n), zeros3(n), zeros3(n)],
                    v: [zeros3(n), zeros3(n), zeros3(n), zeros3(n)],
                })
            });
            if b.tmp.len() != n {
                **b = Rk4Buffers {
                    tmp: State::zeros(n),
                    a: [zeros3(n), zeros3(n), zeros3(n), zeros3(n)],
                    v: [zeros3(n), zeros3(n), zeros3(n), zeros3(n)],
                };
            }
            let Rk4Buffers { tmp, a, v } = &mut **b;
            // Stage 1 at s.
            copy3(&mut v[0], &s.v);
            dyn_.accelerations(s, &mut a[0]);
            // Stages 2 and 3 at s + h/2 k, stage 4 at s + h k.
            for (stage, h) in [(1usize, 0.5 * dt), (2, 0.5 * dt), (3, dt)] {
                add_scaled(&mut tmp.x, &s.x, h, &v[stage - 1]);
                add_scaled(&mut tmp.v, &s.v, h, &a[stage - 1]);
                copy3(&mut v[stage], &tmp.v);
                dyn_.accelerations(tmp, &mut a[stage]);
            }
            for k in 0..4 {
                let w = if k == 0 || k == 3 { dt / 6.0 } else { dt / 3.0 };
                axpy(&mut s.x, w, &v[k]);
                axpy(&mut s.v, w, &a[k]);
            }
        }
    }
}

/// Bounds on how stiff and how damped a mass–spring system is at one step, from which
/// [`stable_step`] gives the largest step an explicit integrator can take.
///
/// Linearised about the present state, a mass–spring system is `M ẍ = −K x − D ẋ` with `K`
/// (stiffness) and `D` (damping) symmetric positive semi-definite. In the modes that `M⁻¹K`
/// and `M⁻¹D` share (exactly so for a uniform net with relative damping, where both are
/// multiples of the graph Laplacian), each mode is `ẍ = −ω² x − γ ẋ`, and its eigenvalues
/// are `μ = (−γ ± √(γ² − 4ω²)) / 2`. The fields bound the worst modes:
/// - `omega2 ≥ λ_max(M⁻¹K)` and `gamma ≥ λ_max(M⁻¹D)` by Gershgorin's theorem on
///   `M^{-1/2} K M^{-1/2}`: a row's diagonal plus its off-diagonal magnitudes. For a particle
///   of mass m with springs of stiffness k_s (each 3×3 block has norm ≤ k_s, since the
///   definite part `k (u uᵀ + max(0, 1 − L/l)(I − u uᵀ))` has eigenvalues k and
///   k·max(0, 1 − L/l) ≤ k) that row sum is `2 Σ k_s / m`, the contact spring adding
///   `k_c / m + k_c / √(m M)`; the damping blocks (`kd I` or `kd u uᵀ`) give `2 Σ kd / m`.
/// - `min_damping_ratio ≤ γ/ω²` over the oscillating (under-damped) modes: the quantity that
///   decides explicit Euler (see [`stable_step`]). With relative damping a particle with s
///   springs and a contact spring has row sums `kd s / m` and `(k s + k_c) / m`, whose ratio
///   is smallest at the fewest springs; with axial damping (sideways swing undamped) or
///   `kd = 0` it is 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessBounds {
    /// Upper bound of ω² = λ_max(M⁻¹K), 1/s².
    pub omega2: f64,
    /// Upper bound of γ = λ_max(M⁻¹D), 1/s.
    pub gamma: f64,
    /// Lower bound of γ/ω² over the under-damped modes, s (0: some mode is undamped).
    pub min_damping_ratio: f64,
    /// Time over which explicit Euler's growth of undamped modes is budgeted, s (the run's
    /// duration).
    pub horizon: f64,
}

/// The fraction of the stability limit that `sim.substeps = "auto"` aims at (the bounds are
/// estimates: a margin keeps the step clear of the limit).
pub const AUTO_SAFETY: f64 = 0.9;

/// The most sub-steps `"auto"` chooses per step (the largest fixed count a scene may ask).
pub const MAX_AUTO_SUBSTEPS: u32 = 1_000_000;

/// Energy gain that `"auto"` allows explicit Euler's undamped modes over the horizon: 5 %.
pub const EXPLICIT_EULER_GROWTH: f64 = 1.05;

/// The largest step `h` at which `integrator` stays stable on a system with bounds `b`
/// (without margin; `f64::INFINITY` when nothing limits it). Derivations, per mode
/// `ẍ = −ω² x − γ ẋ` (see [`StiffnessBounds`]):
/// - **symplectic Euler** (`v' = v + h a(x, v)`, `x' = x + h v'`): the step matrix has
///   determinant `1 − hγ` and trace `2 − hγ − h²ω²`; both roots lie in the unit disk
///   (Jury's conditions `|det| ≤ 1`, `|tr| ≤ 1 + det`) iff `h²ω² + 2hγ ≤ 4`, i.e.
///   `h ≤ 4 / (γ + √(γ² + 4ω²))` (for γ = 0 the familiar `h ≤ 2/ω`).
/// - **explicit Euler** (`y' = (1 + hμ) y`): an over-damped mode (μ real, |μ| ≤ γ) needs
///   `h ≤ 2/γ`; an under-damped one has `|1 + hμ|² = 1 − hγ + h²ω²`, ≤ 1 iff `h ≤ γ/ω²`.
///   So `h ≤ min(2/γ_max, min γ/ω²)`. An undamped mode (γ = 0) grows at any h: its energy is
///   multiplied by `1 + h²ω²` per step, `≈ exp(h ω² T)` over a time T; there the bound is
///   the step that keeps that gain below [`EXPLICIT_EULER_GROWTH`] over `horizon`:
///   `h ≤ ln(1.05) / (ω² T)`. The limit is `min(2/γ, max(min γ/ω², that))`.
/// - **RK4**: its stability polynomial `1 + z + z²/2 + z³/6 + z⁴/24` has modulus ≤ 1 on the
///   closed left half-disk of radius 2.5 (checked in this module's tests), and every μ has
///   `|μ| ≤ max(ω, γ)`, so `h ≤ 2.5 / max(ω, γ)`.
/// - **implicit Euler**: unconditionally stable on the linearised system: `INFINITY`.
pub fn stable_step(integrator: Integrator, b: &StiffnessBounds) -> f64 {
    let (w2, g) = (b.omega2.max(0.0), b.gamma.max(0.0));
    match integrator {
        Integrator::ImplicitEuler => f64::INFINITY,
        // w2 and g are ≥ +0 (NaN too becomes 0), so each denominator is ≥ +0 and a bound with
        // nothing to limit it (a denominator of +0) comes out +∞ from the division itself.
        Integrator::SymplecticEuler => 4.0 / (g + (g * g + 4.0 * w2).sqrt()),
        Integrator::Rk4 => 2.5 / w2.sqrt().max(g),
        Integrator::ExplicitEuler => {
            let over = 2.0 / g;
            if w2 <= 0.0 {
                return over;
            }
            let growth = EXPLICIT_EULER_GROWTH.ln() / (w2 * b.horizon.max(f64::MIN_POSITIVE));
            over.min(b.min_damping_ratio.max(growth))
        }
    }
}

/// The sub-step count `sim.substeps = "auto"` takes for a step of `dt`: the fewest that
/// keep each sub-step at or below [`AUTO_SAFETY`] × [`stable_step`], at least 1 and at most
/// [`MAX_AUTO_SUBSTEPS`].
pub fn auto_substeps(integrator: Integrator, dt: f64, b: &StiffnessBounds) -> u32 {
    // h ≥ 0 ([`stable_step`]): +∞ where nothing limits the step.
    let h = AUTO_SAFETY * stable_step(integrator, b);
    if h >= dt {
        return 1;
    }
    if !h.is_normal() {
        // 0 or subnormal (or NaN, which `stable_step` never gives): as many as allowed.
        return MAX_AUTO_SUBSTEPS;
    }
    let k = (dt / h).ceil();
    if k >= MAX_AUTO_SUBSTEPS as f64 {
        MAX_AUTO_SUBSTEPS
    } else {
        (k as u32).max(1)
    }
}

/// The time integrator (`sim.integrator`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// Forward Euler: x += dt v(t), v += dt a(t). First order, gains energy.
    ExplicitEuler,
    /// Semi-implicit (symplectic) Euler: v += dt a(t), x += dt v(t+dt). First order,
    /// keeps energy bounded for conservative forces. The default.
    #[default]
    SymplecticEuler,
    /// Classical fourth-order Runge–Kutta.
    Rk4,
    /// Linearised backward Euler (Baraff & Witkin 1998), solved by conjugate gradients.
    ImplicitEuler,
}

impl Integrator {
    /// All integrators.
    pub const ALL: [Integrator; 4] = [
        Integrator::ExplicitEuler,
        Integrator::SymplecticEuler,
        Integrator::Rk4,
        Integrator::ImplicitEuler,
    ];

    /// The kebab-case name used in scene files.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::ExplicitEuler => "explicit-euler",
            Integrator::SymplecticEuler => "symplectic-euler",
            Integrator::Rk4 => "rk4",
            Integrator::ImplicitEuler => "implicit-euler",
        }
    }
}

/// Number of sub-steps per `sim.dt` step (`sim.substeps`): a count, or `"auto"`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "toml::Value", into = "toml::Value")]
pub enum Substeps {
    /// A fixed count ≥ 1.
    Fixed(u32),
    /// Chosen per step from the stiffest spring, the contact stiffness and the damping so that
    /// an explicit integrator stays below its stability limit.
    Auto,
}

impl Default for Substeps {
    fn default() -> Self {
        Substeps::Fixed(1)
    }
}

impl TryFrom<toml::Value> for Substeps {
    type Error = String;
    fn try_from(v: toml::Value) -> Result<Self, String> {
        match v {
            toml::Value::String(s) if s == "auto" => Ok(Substeps::Auto),
            toml::Value::Integer(n) if (1..=1_000_000).contains(&n) => {
                Ok(Substeps::Fixed(n as u32))
            }
            other => Err(format!(
                "{other} is not a sub-step count: must be an integer in 1..=1000000 or \"auto\""
            )),
        }
    }
}

impl From<Substeps> for toml::Value {
    fn from(s: Substeps) -> toml::Value {
        match s {
            Substeps::Fixed(n) => toml::Value::Integer(n as i64),
            Substeps::Auto => toml::Value::String("auto".into()),
        }
    }
}

/// The float type a goal net's particles are stepped in (`sim.precision`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// Double precision: every result of the report and the tests. The default.
    #[default]
    F64,
    /// Single precision for the fused symplectic sweep: the state rounded to f32 at every
    /// sub-step, springs and update computed in f32 (twice the vector lanes); the force
    /// list's terms, the ball, the tension check and every reading in f64. See the README's
    /// "Precision" section for what it costs.
    F32,
}

impl Precision {
    /// The name used in scene files.
    pub fn name(self) -> &'static str {
        match self {
            Precision::F64 => "f64",
            Precision::F32 => "f32",
        }
    }
}

/// `[sim]`: time stepping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Time step, seconds. Default 0.001.
    pub dt: f64,
    /// Integrator. Default `"symplectic-euler"`.
    pub integrator: Integrator,
    /// Simulated time of a run, seconds. Default 3.
    pub duration: f64,
    /// Sub-steps per step: an integer ≥ 1 or `"auto"`. Default 1.
    pub substeps: Substeps,
    /// Relative residual at which the implicit integrator's conjugate gradients stop.
    /// Default 1e-6.
    pub cg_tolerance: f64,
    /// Iteration cap of the implicit integrator's conjugate gradients. Default 200.
    pub cg_max_iterations: u32,
    /// The float type of the goal net's step: `"f64"` or `"f32"`. Default `"f64"`.
    pub precision: Precision,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            dt: 0.001,
            integrator: Integrator::SymplecticEuler,
            duration: 3.0,
            substeps: Substeps::Fixed(1),
            cg_tolerance: 1e-6,
            cg_max_iterations: 200,
            precision: Precision::F64,
        }
    }
}

/// The most steps one run may take (a guard against a typo such as `sim.dt = 1e-30`).
pub const MAX_STEPS: u64 = 1_000_000_000;

impl SimConfig {
    /// Checks every `[sim]` value against its allowed range.
    pub fn validate(&self) -> Result<(), SceneError> {
        let s = self;
        positive("sim.dt", s.dt)?;
        if !(s.duration.is_finite() && s.duration >= 0.0) {
            return Err(SceneError::invalid(
                "sim.duration",
                s.duration,
                "must be a finite number >= 0",
            ));
        }
        let steps = (s.duration / s.dt).round();
        if s.duration > 0.0 && steps < 1.0 {
            return Err(SceneError::invalid(
                "sim.dt",
                num(s.dt),
                &format!(
                    "longer than twice sim.duration = {}: the run would take no step; use a \
                     sim.dt below {}",
                    num(s.duration),
                    num(2.0 * s.duration)
                ),
            ));
        }
        if steps > MAX_STEPS as f64 {
            return Err(SceneError::invalid(
                "sim.duration",
                num(s.duration),
                &format!(
                    "at sim.dt = {} that is {steps:.3e} steps; a run has at most {MAX_STEPS} steps",
                    num(s.dt)
                ),
            ));
        }
        positive("sim.cg_tolerance", s.cg_tolerance)?;
        if s.cg_max_iterations == 0 {
            return Err(SceneError::invalid(
                "sim.cg_max_iterations",
                0,
                "must be >= 1",
            ));
        }
        if s.precision == Precision::F32 && s.integrator != Integrator::SymplecticEuler {
            return Err(SceneError::invalid(
                "sim.precision",
                "\"f32\"",
                &format!(
                    "f32 is the fused symplectic-Euler sweep's: use sim.integrator = \
                     \"symplectic-euler\" (now \"{}\") or sim.precision = \"f64\"",
                    s.integrator.name()
                ),
            ));
        }
        self.substeps.validate()
    }
}

impl Substeps {
    /// Checks a sub-step count: 1..=1 000 000, or `"auto"`.
    pub fn validate(self) -> Result<(), SceneError> {
        match self {
            Substeps::Fixed(k) if !(1..=MAX_AUTO_SUBSTEPS).contains(&k) => {
                Err(SceneError::invalid(
                    "sim.substeps",
                    k,
                    "must be an integer in 1..=1000000 or \"auto\"",
                ))
            }
            _ => Ok(()),
        }
    }
}

/// The keys of `[sim]` (dotted name, what it is and its unit; the default comes from `Default`, see
/// [`crate::scene::keys`]).
pub const KEYS: &[(&str, &str)] = &[
    ("sim.dt", "time step, s"),
    (
        "sim.integrator",
        "explicit-euler | symplectic-euler | rk4 | implicit-euler",
    ),
    ("sim.duration", "simulated time of a run, s"),
    (
        "sim.substeps",
        "sub-steps per step: integer >= 1 or \"auto\"",
    ),
    ("sim.cg_tolerance", "implicit-euler CG relative residual"),
    ("sim.cg_max_iterations", "implicit-euler CG iteration cap"),
    (
        "sim.precision",
        "f64 | f32: the goal net's state and fused sweep (f32: symplectic-euler, contact springs)",
    ),
];

#[cfg(test)]
mod tests {
    use super::*;

    fn rk4_amplification(re: f64, im: f64) -> f64 {
        // R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 in complex arithmetic.
        let (mut pr, mut pi) = (1.0, 0.0); // z^k / k!
        let (mut sr, mut si) = (1.0, 0.0);
        for k in 1..=4 {
            let (nr, ni) = (pr * re - pi * im, pr * im + pi * re);
            pr = nr / k as f64;
            pi = ni / k as f64;
            sr += pr;
            si += pi;
        }
        (sr * sr + si * si).sqrt()
    }

    #[test]
    fn rk4_is_stable_on_the_half_disk_of_radius_2_5() {
        // |R| is analytic, so its maximum on the closed half-disk is on its boundary: the arc
        // of radius 2.5 and the imaginary segment [−2.5i, 2.5i].
        for k in 0..=2000 {
            let th = std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * k as f64 / 2000.0;
            assert!(rk4_amplification(2.5 * th.cos(), 2.5 * th.sin()) <= 1.0 + 1e-12);
            let y = -2.5 + 5.0 * k as f64 / 2000.0;
            assert!(rk4_amplification(0.0, y) <= 1.0 + 1e-12);
        }
    }

    /// One mode ẍ = −ω² x − γ ẋ stepped with `integrator` for many steps: does it grow?
    fn grows(integrator: Integrator, w2: f64, g: f64, h: f64) -> bool {
        struct Mode(f64, f64);
        impl Dynamics for Mode {
            fn accelerations(&mut self, s: &State, a: &mut Vec3s) {
                a[0][0] = -self.0 * s.x[0][0] - self.1 * s.v[0][0];
            }
        }
        let mut s = State::zeros(1);
        s.x[0][0] = 1.0;
        let mut sc = Scratch::new(1);
        let e = |s: &State| w2 * s.x[0][0].powi(2) + s.v[0][0].powi(2);
        let e0 = e(&s);
        // "Grows": a hundredfold (a stable mode's measured energy only oscillates about its
        // invariant, by far less).
        let mut m = Mode(w2, g);
        for _ in 0..20_000 {
            step(integrator, &mut s, h, &mut sc, &mut m);
        }
        let e1 = e(&s);
        e1.is_nan() || e1 > 100.0 * e0
    }

    #[test]
    fn the_limits_separate_stable_from_unstable_steps() {
        // (ω², γ, whether the bound is exact for explicit Euler). Symplectic Euler's bound is
        // exact (Jury's conditions), explicit Euler's is exact when under-damped (γ/ω²) and
        // when γ ≫ ω (2/γ); RK4's is sufficient only. 0.98 × the limit must not grow,
        // 1.02 × an exact limit must.
        for (w2, g, exact) in [
            (1.0e4, 0.0, true),
            (1.0e4, 50.0, true),
            (1.0e4, 400.0, false),
            (100.0, 4.0e3, true),
        ] {
            let b = StiffnessBounds {
                omega2: w2,
                gamma: g,
                min_damping_ratio: g / w2,
                horizon: 1.0,
            };
            let h = stable_step(Integrator::SymplecticEuler, &b);
            assert!(
                !grows(Integrator::SymplecticEuler, w2, g, 0.98 * h),
                "symplectic {w2} {g} below"
            );
            assert!(
                grows(Integrator::SymplecticEuler, w2, g, 1.02 * h),
                "symplectic {w2} {g} above"
            );
            if g > 0.0 {
                let h = stable_step(Integrator::ExplicitEuler, &b);
                assert!(
                    !grows(Integrator::ExplicitEuler, w2, g, 0.98 * h),
                    "explicit {w2} {g} below"
                );
                if exact {
                    assert!(
                        grows(Integrator::ExplicitEuler, w2, g, 1.02 * h),
                        "explicit {w2} {g} above"
                    );
                }
            }
            assert!(!grows(
                Integrator::Rk4,
                w2,
                g,
                stable_step(Integrator::Rk4, &b)
            ));
        }
    }

    #[test]
    fn auto_substeps_rounds_up_and_caps() {
        let b = StiffnessBounds {
            omega2: 1.0e4,
            gamma: 0.0,
            min_damping_ratio: 0.0,
            horizon: 1.0,
        };
        // Symplectic limit 2/ω = 0.02; with the margin 0.018: dt 0.1 needs 6 sub-steps.
        assert_eq!(auto_substeps(Integrator::SymplecticEuler, 0.1, &b), 6);
        assert_eq!(auto_substeps(Integrator::SymplecticEuler, 0.001, &b), 1);
        assert_eq!(auto_substeps(Integrator::ImplicitEuler, 10.0, &b), 1);
        let tiny = StiffnessBounds { omega2: 1e300, ..b };
        assert_eq!(
            auto_substeps(Integrator::ExplicitEuler, 1.0, &tiny),
            MAX_AUTO_SUBSTEPS
        );
    }

    #[test]
    fn the_names_are_the_scene_file_spellings() {
        // Each name, written into `[sim]`, reads back as the value it names (the bench's JSON
        // and the error messages print these names for users to paste into a scene).
        for p in [Precision::F64, Precision::F32] {
            let sim: SimConfig = toml::from_str(&format!("precision = \"{}\"", p.name())).unwrap();
            assert_eq!(sim.precision, p);
        }
        for i in Integrator::ALL {
            let sim: SimConfig = toml::from_str(&format!("integrator = \"{}\"", i.name())).unwrap();
            assert_eq!(sim.integrator, i);
        }
    }

    #[test]
    fn a_system_with_nothing_stiff_has_no_step_limit() {
        // No stiffness and no damping (a free particle, a net without springs): every
        // integrator's bound is +∞. Explicit Euler with damping only is over-damped: 2/γ.
        let free = StiffnessBounds {
            omega2: 0.0,
            gamma: 0.0,
            min_damping_ratio: 0.0,
            horizon: 1.0,
        };
        for i in Integrator::ALL {
            assert_eq!(stable_step(i, &free), f64::INFINITY, "{}", i.name());
        }
        let damped = StiffnessBounds { gamma: 8.0, ..free };
        assert_eq!(stable_step(Integrator::ExplicitEuler, &damped), 0.25);
        assert_eq!(stable_step(Integrator::Rk4, &damped), 2.5 / 8.0);
        assert_eq!(
            stable_step(Integrator::SymplecticEuler, &damped),
            4.0 / 16.0
        );
    }

    #[test]
    fn a_state_of_no_particles_is_empty() {
        assert!(State::zeros(0).is_empty());
        assert!(!State::zeros(3).is_empty());
        assert_eq!(State::zeros(3).len(), 3);
    }

    /// Independent damped oscillators a = −ω² x − γ v, particle p and axis k with its own ω², γ.
    struct Oscillators;

    fn coefficients(p: usize, k: usize) -> (f64, f64) {
        (
            1.0 + (p % 7) as f64 + 10.0 * k as f64,
            0.1 * (p % 5) as f64 + k as f64,
        )
    }

    impl Dynamics for Oscillators {
        fn accelerations(&mut self, s: &State, a: &mut Vec3s) {
            for (k, ak) in a.iter_mut().enumerate() {
                for (p, ap) in ak.iter_mut().enumerate() {
                    let (w2, g) = coefficients(p, k);
                    *ap = -w2 * s.x[k][p] - g * s.v[k][p];
                }
            }
        }
    }

    /// One step of `integrator` on y = (x, v), y' = A y with A = [[0, 1], [−ω², −γ]], in
    /// closed form: explicit Euler (I + hA) y; symplectic Euler v' = v + h a(x, v),
    /// x' = x + h v'; RK4 (I + hA + (hA)²/2 + (hA)³/6 + (hA)⁴/24) y.
    fn one_step(integrator: Integrator, w2: f64, g: f64, h: f64, y: [f64; 2]) -> [f64; 2] {
        let a = |y: [f64; 2]| [y[1], -w2 * y[0] - g * y[1]];
        match integrator {
            Integrator::ExplicitEuler => {
                let d = a(y);
                [y[0] + h * d[0], y[1] + h * d[1]]
            }
            Integrator::SymplecticEuler | Integrator::ImplicitEuler => {
                let v = y[1] + h * a(y)[1];
                [y[0] + h * v, v]
            }
            Integrator::Rk4 => {
                let (mut term, mut sum) = (y, y);
                for k in 1..=4 {
                    let d = a(term);
                    term = [h * d[0] / k as f64, h * d[1] / k as f64];
                    sum = [sum[0] + term[0], sum[1] + term[1]];
                }
                sum
            }
        }
    }

    #[test]
    fn each_explicit_step_is_its_scheme_in_closed_form() {
        // 10 000 particles (past the parallel threshold) and then 3 (the sequential path, and
        // RK4's buffers remade for the new size), every particle and axis its own oscillator.
        let h = 0.01;
        let mut scratch = Scratch::default();
        for n in [10_000, 3] {
            for integrator in Integrator::ALL {
                let mut s = State::zeros(n);
                for k in 0..3 {
                    for p in 0..n {
                        s.x[k][p] = 1.0 + 0.1 * k as f64 - 0.001 * p as f64;
                        s.v[k][p] = 0.5 - 0.2 * k as f64 + 0.002 * (p % 11) as f64;
                    }
                }
                let before = s.clone();
                step(integrator, &mut s, h, &mut scratch, &mut Oscillators);
                for k in 0..3 {
                    for p in 0..n {
                        let (w2, g) = coefficients(p, k);
                        let want = one_step(integrator, w2, g, h, [before.x[k][p], before.v[k][p]]);
                        // The same operations up to their grouping (RK4's stages sum the
                        // increments in another order): a few ulps of the state.
                        for (got, want) in [s.x[k][p], s.v[k][p]].into_iter().zip(want) {
                            assert!(
                                (got - want).abs() <= 1e-14 * (1.0 + want.abs()),
                                "{} n {n} particle {p} axis {k}: {got} against {want}",
                                integrator.name()
                            );
                        }
                    }
                }
            }
        }
    }

    /// The key a `[sim]` refuses, or None when it is accepted.
    fn refused(sim: SimConfig) -> Option<String> {
        match sim.validate() {
            Ok(()) => None,
            Err(SceneError::Invalid { key, .. }) => Some(key),
            Err(e) => panic!("not an out-of-range error: {e}"),
        }
    }

    #[test]
    fn sim_values_are_checked_at_their_bounds() {
        let ok = SimConfig::default();
        assert_eq!(refused(ok.clone()), None);
        let with = |f: &dyn Fn(&mut SimConfig)| {
            let mut s = ok.clone();
            f(&mut s);
            refused(s)
        };
        let sim = |k: &str| Some(k.to_string());
        assert_eq!(with(&|s| s.dt = 0.0), sim("sim.dt"));
        assert_eq!(with(&|s| s.duration = -1e-9), sim("sim.duration"));
        assert_eq!(with(&|s| s.duration = f64::INFINITY), sim("sim.duration"));
        // A run of one step, and none: sim.duration rounds to a whole number of steps.
        assert_eq!(with(&|s| s.duration = s.dt), None);
        assert_eq!(with(&|s| s.duration = 0.6 * s.dt), None);
        assert_eq!(with(&|s| s.duration = 0.4 * s.dt), sim("sim.dt"));
        assert_eq!(with(&|s| s.duration = 0.0), None);
        // At most MAX_STEPS steps.
        assert_eq!(with(&|s| s.duration = MAX_STEPS as f64 * s.dt), None);
        assert_eq!(
            with(&|s| s.duration = (MAX_STEPS + 1) as f64 * s.dt),
            sim("sim.duration")
        );
        assert_eq!(with(&|s| s.cg_tolerance = 0.0), sim("sim.cg_tolerance"));
        assert_eq!(
            with(&|s| s.cg_max_iterations = 0),
            sim("sim.cg_max_iterations")
        );
        assert_eq!(with(&|s| s.cg_max_iterations = 1), None);
        for i in Integrator::ALL {
            let f32_with = with(&|s| {
                s.precision = Precision::F32;
                s.integrator = i;
            });
            let want = (i != Integrator::SymplecticEuler).then(|| "sim.precision".to_string());
            assert_eq!(f32_with, want, "{}", i.name());
        }
        for (k, accepted) in [(0, false), (1, true), (MAX_AUTO_SUBSTEPS, true)] {
            let got = with(&|s| s.substeps = Substeps::Fixed(k));
            assert_eq!(got.is_none(), accepted, "sim.substeps = {k}");
        }
        assert_eq!(
            with(&|s| s.substeps = Substeps::Fixed(MAX_AUTO_SUBSTEPS + 1)),
            sim("sim.substeps")
        );
        assert_eq!(with(&|s| s.substeps = Substeps::Auto), None);
    }

    #[test]
    fn substeps_read_a_count_or_auto_and_write_back_the_same() {
        let read = |v: toml::Value| Substeps::try_from(v);
        assert_eq!(read(toml::Value::String("auto".into())), Ok(Substeps::Auto));
        for n in [1, 7, MAX_AUTO_SUBSTEPS] {
            let s = read(toml::Value::Integer(n as i64));
            assert_eq!(s, Ok(Substeps::Fixed(n)));
            assert_eq!(
                toml::Value::from(s.unwrap()),
                toml::Value::Integer(n as i64)
            );
        }
        assert_eq!(
            toml::Value::from(Substeps::Auto),
            toml::Value::String("auto".into())
        );
        for bad in [
            toml::Value::Integer(0),
            toml::Value::Integer(MAX_AUTO_SUBSTEPS as i64 + 1),
            toml::Value::String("often".into()),
            toml::Value::Float(2.0),
        ] {
            let err = read(bad.clone()).unwrap_err();
            assert!(
                err.contains(&format!("1..={MAX_AUTO_SUBSTEPS}")) && err.contains("auto"),
                "{bad}: {err}"
            );
        }
    }

    #[test]
    fn explicit_euler_on_undamped_modes_gains_at_most_five_percent_over_the_horizon() {
        // Undamped, explicit Euler multiplies a mode's energy by |1 + i h ω|² = 1 + h²ω² a
        // step: over the horizon T, by (1 + h²ω²)^(T/h). At the bound that is at most
        // EXPLICIT_EULER_GROWTH (and close to it); 10 % longer steps exceed it.
        for (w2, horizon) in [(1.0e4, 2.0), (250.0, 0.5), (4.0e6, 3.0)] {
            let b = StiffnessBounds {
                omega2: w2,
                gamma: 0.0,
                min_damping_ratio: 0.0,
                horizon,
            };
            let gain = |h: f64| (1.0 + h * h * w2).powf(horizon / h);
            let h = stable_step(Integrator::ExplicitEuler, &b);
            assert!(
                gain(h) <= EXPLICIT_EULER_GROWTH,
                "{w2} {horizon}: {}",
                gain(h)
            );
            assert!(gain(h) > 1.0 + 0.99 * (EXPLICIT_EULER_GROWTH - 1.0));
            assert!(gain(1.1 * h) > EXPLICIT_EULER_GROWTH);
        }
    }
}
