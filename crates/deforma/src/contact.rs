//! Ball ↔ particle contact springs (the report's collision springs): while a particle is closer
//! to the ball's centre than the activation distance, a push-only spring joins them.

use rayon::prelude::*;

use crate::scene::{ContactConfig, ContactMode};
use crate::Vec3s;

/// Particles per chunk of the contact pass. Fixed, so the ball's force is summed in the same
/// order whatever the thread count.
const CHUNK: usize = 4096;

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
        let [fx, fy, fz] = f;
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
        let parts: Vec<([f64; 3], usize)> = if n < crate::net::PARALLEL_THRESHOLD {
            px.chunks_mut(CHUNK)
                .zip(py.chunks_mut(CHUNK))
                .zip(pz.chunks_mut(CHUNK))
                .enumerate()
                .map(|(k, ((a, b), c))| chunk(k * CHUNK, a, b, c))
                .collect()
        } else {
            px.par_chunks_mut(CHUNK)
                .zip(py.par_chunks_mut(CHUNK))
                .zip(pz.par_chunks_mut(CHUNK))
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
}
