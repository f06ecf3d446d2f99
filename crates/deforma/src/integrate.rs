//! Time integrators, in one place: a [`Dynamics`] gives accelerations for a [`State`], and
//! [`step`] advances the state by one `dt` with the chosen [`Integrator`].

use rayon::prelude::*;

use crate::scene::Integrator;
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
    [vec![0.0; n], vec![0.0; n], vec![0.0; n]]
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
        if ya.len() < crate::net::PARALLEL_THRESHOLD {
            ya.iter_mut().zip(xa).for_each(|(y, x)| *y += s * x);
        } else {
            ya.par_chunks_mut(4096)
                .zip(xa.par_chunks(4096))
                .for_each(|(yc, xc)| yc.iter_mut().zip(xc).for_each(|(y, x)| *y += s * x));
        }
    }
}

/// `out[i] = y[i] + s * x[i]` on every axis.
pub fn add_scaled(out: &mut Vec3s, y: &Vec3s, s: f64, x: &Vec3s) {
    for ((oa, ya), xa) in out.iter_mut().zip(y).zip(x) {
        if oa.len() < crate::net::PARALLEL_THRESHOLD {
            for ((o, y), x) in oa.iter_mut().zip(ya).zip(xa) {
                *o = y + s * x;
            }
        } else {
            oa.par_chunks_mut(4096)
                .zip(ya.par_chunks(4096))
                .zip(xa.par_chunks(4096))
                .for_each(|((oc, yc), xc)| {
                    for ((o, y), x) in oc.iter_mut().zip(yc).zip(xc) {
                        *o = y + s * x;
                    }
                });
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
