//! The height map: an nx × nz grid of rest points in the xz plane, displaced in place each step
//! by the sum of the waves, with the analytic normals of the displaced surface.
//!
//! Speed: on a regular grid the phase of a directional or Gerstner wave is a sum
//! θ(i, k) = W D̂x x_i + (W D̂z z_k + φ t), so sin θ and cos θ come from two small tables (per
//! column, fixed; per row, refilled each update) by the angle-sum identities: four multiplies
//! per wave and point, no trigonometry. Radial waves are evaluated directly. Rows are updated
//! in parallel above [`PARALLEL_THRESHOLD`] points; an update allocates nothing unless the list
//! of waves changed since the last one.

use std::sync::Arc;

use rayon::prelude::*;

use super::fft::{FieldOut, SpectralField, SpectralSea};
use super::wave::{unit_or_up, Wave};

/// Points at and above which [`HeightMap::update`] splits the rows over threads.
pub const PARALLEL_THRESHOLD: usize = 16_384;

/// Whether an update of a map of nx × nz points runs its rows in parallel: at least
/// [`PARALLEL_THRESHOLD`] points. Each point is computed on its own from the same tables and
/// the height range is a min and a max, so this decides the speed alone, never a bit.
fn parallel_rows(nx: usize, nz: usize) -> bool {
    nx * nz >= PARALLEL_THRESHOLD
}

/// A grid of `nx × nz` points over `size`, centred on the origin, displaced by waves.
#[derive(Debug, Clone)]
pub struct HeightMap {
    /// Points along x.
    pub nx: usize,
    /// Points along z.
    pub nz: usize,
    /// Extent `[x, z]`, units.
    pub size: [f64; 2],
    /// Displaced positions, point `p = k * nx + i` (i along x, k along z).
    pub pos: [Vec<f64>; 3],
    /// Unit normals of the displaced surface, same indexing.
    pub normal: [Vec<f64>; 3],
    /// det(∂(x, z)/∂(x₀, z₀)): the Jacobian of the horizontal displacement, same indexing (1
    /// where nothing moves sideways; below 1 where the surface gathers towards a crest, ≤ 0
    /// where it folds over).
    pub jacobian: Vec<f64>,
    plan: Plan,
    /// A spectrum sea's FFT synthesis, when the map is one's.
    spectral: Option<Box<SpectralField>>,
}

/// Per-wave constants of a directional or Gerstner wave, for the inner loop.
#[derive(Debug, Clone, Copy, Default)]
struct Separable {
    a: f64,
    qa_dx: f64,
    qa_dz: f64,
    aw_dx: f64,
    aw_dz: f64,
    qaw_xx: f64,
    qaw_xz: f64,
    qaw_zz: f64,
    w_dz: f64,
    phi: f64,
}

/// The tables an update reads, built for one list of waves.
#[derive(Debug, Clone, Default)]
struct Plan {
    waves: Vec<Wave>,
    sep: Vec<Separable>,
    radial: Vec<Wave>,
    /// `col_sin[w * nx + i]`, `col_cos[w * nx + i]` = sin, cos of W D̂x x_i (wave-major, so
    /// that the inner loop over points reads them contiguously).
    col_sin: Vec<f64>,
    col_cos: Vec<f64>,
    /// `row[k * nsep + w]` = (sin, cos) of W D̂z z_k + φ t.
    row: Vec<[f64; 2]>,
    built: bool,
}

impl HeightMap {
    /// A flat map (all points at rest, normals up). Panics if `nx` or `nz` is below 2.
    pub fn new(nx: usize, nz: usize, size: [f64; 2]) -> HeightMap {
        assert!(
            nx >= 2 && nz >= 2,
            "a height map needs at least 2 x 2 points"
        );
        let n = nx * nz;
        let mut map = HeightMap {
            nx,
            nz,
            size,
            pos: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            normal: [vec![0.0; n], vec![1.0; n], vec![0.0; n]],
            jacobian: vec![1.0; n],
            plan: Plan::default(),
            spectral: None,
        };
        for k in 0..nz {
            for i in 0..nx {
                let [x, z] = map.rest_point(i, k);
                map.pos[0][k * nx + i] = x;
                map.pos[2][k * nx + i] = z;
            }
        }
        map
    }

    /// The map of a spectrum sea: its FFT grid of `Nx × Nz` samples over one period, closed
    /// into a tile of `(Nx + 1) × (Nz + 1)` points (the last row and column repeat the first,
    /// one period on), displaced by [`HeightMap::update`] through the FFTs.
    pub fn spectral(sea: Arc<SpectralSea>) -> HeightMap {
        let [nx, nz] = sea.n;
        let mut map = HeightMap::new(nx + 1, nz + 1, sea.size);
        map.spectral = Some(Box::new(SpectralField::new(sea)));
        map
    }

    /// Whether the tables were built, and for these waves (else the update rebuilds them).
    fn plan_is_for(&self, waves: &[Wave]) -> bool {
        self.plan.built && self.plan.waves.as_slice() == waves
    }

    /// The spectrum sea this map synthesises, if it is one's.
    pub fn spectral_sea(&self) -> Option<&Arc<SpectralSea>> {
        self.spectral.as_ref().map(|f| &f.sea)
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.nx * self.nz
    }

    /// Whether the map has no points (never, for a map from [`HeightMap::new`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Grid spacing `[dx, dz]`, units.
    pub fn spacing(&self) -> [f64; 2] {
        [
            self.size[0] / (self.nx - 1) as f64,
            self.size[1] / (self.nz - 1) as f64,
        ]
    }

    /// The rest position (x, z) of grid point (i, k).
    pub fn rest_point(&self, i: usize, k: usize) -> [f64; 2] {
        let [dx, dz] = self.spacing();
        [
            -0.5 * self.size[0] + i as f64 * dx,
            -0.5 * self.size[1] + k as f64 * dz,
        ]
    }

    /// The displaced position of point `p`.
    pub fn position(&self, p: usize) -> [f64; 3] {
        [self.pos[0][p], self.pos[1][p], self.pos[2][p]]
    }

    /// The triangles of the surface, two per grid cell, as point indices, counter-clockwise
    /// seen from above (+y): `[p00, p01, p10]` and `[p10, p01, p11]`.
    pub fn triangles(&self) -> impl Iterator<Item = [usize; 3]> + '_ {
        let nx = self.nx;
        (0..self.nz - 1).flat_map(move |k| {
            (0..nx - 1).flat_map(move |i| {
                let p00 = k * nx + i;
                let (p10, p01, p11) = (p00 + 1, p00 + nx, p00 + nx + 1);
                [[p00, p01, p10], [p10, p01, p11]]
            })
        })
    }

    /// Number of triangles, 2 (nx − 1)(nz − 1).
    pub fn triangle_count(&self) -> usize {
        2 * (self.nx - 1) * (self.nz - 1)
    }

    fn build_plan(&mut self, waves: &[Wave]) {
        let (nx, nz) = (self.nx, self.nz);
        let plan = &mut self.plan;
        plan.waves.clear();
        plan.waves.extend_from_slice(waves);
        plan.sep.clear();
        plan.radial.clear();
        let mut sep_waves = Vec::new();
        for w in waves {
            if !w.is_plane() {
                plan.radial.push(*w);
                continue;
            }
            let d = w.unit_direction();
            let (a, wn, q) = (w.amplitude, w.wavenumber(), w.effective_steepness());
            plan.sep.push(Separable {
                a,
                qa_dx: q * a * d[0],
                qa_dz: q * a * d[1],
                aw_dx: a * wn * d[0],
                aw_dz: a * wn * d[1],
                qaw_xx: q * a * wn * d[0] * d[0],
                qaw_xz: q * a * wn * d[0] * d[1],
                qaw_zz: q * a * wn * d[1] * d[1],
                w_dz: wn * d[1],
                phi: w.phase_rate(),
            });
            sep_waves.push((wn * d[0], *w));
        }
        let ns = plan.sep.len();
        plan.col_sin.clear();
        plan.col_sin.resize(nx * ns, 0.0);
        plan.col_cos.clear();
        plan.col_cos.resize(nx * ns, 1.0);
        let dx = self.size[0] / (nx - 1) as f64;
        for i in 0..nx {
            let x = -0.5 * self.size[0] + i as f64 * dx;
            for (w, (wdx, _)) in sep_waves.iter().enumerate() {
                let (s, c) = (wdx * x).sin_cos();
                plan.col_sin[w * nx + i] = s;
                plan.col_cos[w * nx + i] = c;
            }
        }
        plan.row.clear();
        plan.row.resize(nz * ns, [0.0, 1.0]);
        plan.built = true;
    }

    /// Displaces every point by the sum of `waves` at time `t` and recomputes the normals, in
    /// place. Returns the lowest and highest displaced height. Allocates only when `waves`
    /// differs from the list of the previous update.
    ///
    /// A spectrum sea's map ([`HeightMap::spectral`]) is displaced by its FFTs instead, and
    /// `waves` must be empty (a scene has a spectrum or waves, not both).
    pub fn update(&mut self, waves: &[Wave], t: f64) -> (f64, f64) {
        if let Some(field) = &mut self.spectral {
            assert!(
                waves.is_empty(),
                "a spectrum sea's height map sums no list of waves"
            );
            return field.synthesize(
                t,
                FieldOut {
                    pos: &mut self.pos,
                    normal: &mut self.normal,
                    jacobian: &mut self.jacobian,
                },
            );
        }
        if !self.plan_is_for(waves) {
            self.build_plan(waves);
        }
        let (nx, nz) = (self.nx, self.nz);
        let [dx, dz] = self.spacing();
        let (x0, z0) = (-0.5 * self.size[0], -0.5 * self.size[1]);
        let plan = &mut self.plan;
        let ns = plan.sep.len();
        for k in 0..nz {
            let z = z0 + k as f64 * dz;
            for (w, c) in plan.sep.iter().enumerate() {
                let (s, co) = (c.w_dz * z + c.phi * t).sin_cos();
                plan.row[k * ns + w] = [s, co];
            }
        }
        let plan = &self.plan;
        let [px, py, pz] = &mut self.pos;
        let [qx, qy, qz] = &mut self.normal;
        let jac = &mut self.jacobian;
        let row_job = |(k, ((((((px, py), pz), qx), qy), qz), jj)): RowItem<'_>| {
            let z = z0 + k as f64 * dz;
            let rows = RowOut {
                px,
                py,
                pz,
                qx,
                qy,
                qz,
                jj,
            };
            fill_row(plan, k, z, x0, dx, t, rows)
        };
        let join = |a: (f64, f64), b: (f64, f64)| (a.0.min(b.0), a.1.max(b.1));
        let empty = (f64::INFINITY, f64::NEG_INFINITY);
        if parallel_rows(nx, nz) {
            px.par_chunks_mut(nx)
                .zip(py.par_chunks_mut(nx))
                .zip(pz.par_chunks_mut(nx))
                .zip(qx.par_chunks_mut(nx))
                .zip(qy.par_chunks_mut(nx))
                .zip(qz.par_chunks_mut(nx))
                .zip(jac.par_chunks_mut(nx))
                .enumerate()
                .map(row_job)
                .reduce(|| empty, join)
        } else {
            px.chunks_mut(nx)
                .zip(py.chunks_mut(nx))
                .zip(pz.chunks_mut(nx))
                .zip(qx.chunks_mut(nx))
                .zip(qy.chunks_mut(nx))
                .zip(qz.chunks_mut(nx))
                .zip(jac.chunks_mut(nx))
                .enumerate()
                .map(row_job)
                .fold(empty, join)
        }
    }
}

/// One row of the six output arrays, as the zipped chunk iterators give it.
type RowItem<'a> = (
    usize,
    (
        (
            (
                (
                    ((&'a mut [f64], &'a mut [f64]), &'a mut [f64]),
                    &'a mut [f64],
                ),
                &'a mut [f64],
            ),
            &'a mut [f64],
        ),
        &'a mut [f64],
    ),
);

struct RowOut<'a> {
    px: &'a mut [f64],
    py: &'a mut [f64],
    pz: &'a mut [f64],
    qx: &'a mut [f64],
    qy: &'a mut [f64],
    qz: &'a mut [f64],
    jj: &'a mut [f64],
}

/// Points per block of the row kernel: the accumulators of a block live on the stack.
const BLOCK: usize = 64;

/// Fills row k (rest z) of the map; returns the row's lowest and highest height. The row is
/// done in blocks of [`BLOCK`] points; for each wave, the inner loop over the block's points
/// is branch-free straight-line arithmetic on contiguous arrays, which the compiler vectorises.
fn fill_row(
    plan: &Plan,
    k: usize,
    z: f64,
    x0: f64,
    dx: f64,
    t: f64,
    out: RowOut<'_>,
) -> (f64, f64) {
    let ns = plan.sep.len();
    let nx = out.px.len();
    let row = &plan.row[k * ns..(k + 1) * ns];
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut i0 = 0;
    while i0 < nx {
        let n = BLOCK.min(nx - i0);
        // ox, oy, oz: displacement; gx, gz: height slopes; jxx, jxz, jzz: horizontal Jacobian.
        let mut ox = [0.0f64; BLOCK];
        let mut oy = [0.0f64; BLOCK];
        let mut oz = [0.0f64; BLOCK];
        let mut gx = [0.0f64; BLOCK];
        let mut gz = [0.0f64; BLOCK];
        let mut jxx = [0.0f64; BLOCK];
        let mut jxz = [0.0f64; BLOCK];
        let mut jzz = [0.0f64; BLOCK];
        for (w, (c, b)) in plan.sep.iter().zip(row).enumerate() {
            let cs = &plan.col_sin[w * nx + i0..w * nx + i0 + n];
            let cc = &plan.col_cos[w * nx + i0..w * nx + i0 + n];
            let (sb, cb) = (b[0], b[1]);
            for j in 0..n {
                // sin(α + β), cos(α + β)
                let s = cs[j] * cb + cc[j] * sb;
                let co = cc[j] * cb - cs[j] * sb;
                oy[j] += c.a * s;
                ox[j] += c.qa_dx * co;
                oz[j] += c.qa_dz * co;
                gx[j] += c.aw_dx * co;
                gz[j] += c.aw_dz * co;
                jxx[j] += c.qaw_xx * s;
                jxz[j] += c.qaw_xz * s;
                jzz[j] += c.qaw_zz * s;
            }
        }
        for j in 0..n {
            let x = x0 + (i0 + j) as f64 * dx;
            for w in &plan.radial {
                let (rx, rz) = (x - w.epicentre[0], z - w.epicentre[1]);
                let r = rx.hypot(rz);
                let wn = w.wavenumber();
                let (s, co) = (wn * r + w.phase_rate() * t).sin_cos();
                oy[j] += w.amplitude * s;
                if r > 0.0 {
                    let g = w.amplitude * wn * co / r;
                    gx[j] += g * rx;
                    gz[j] += g * rz;
                }
            }
            let i = i0 + j;
            out.px[i] = x + ox[j];
            out.py[i] = oy[j];
            out.pz[i] = z + oz[j];
            lo = lo.min(oy[j]);
            hi = hi.max(oy[j]);
            // ∂P/∂x = (1 − jxx, gx, −jxz), ∂P/∂z = (−jxz, gz, 1 − jzz); n = ∂P/∂z × ∂P/∂x.
            let (a, b, c) = (1.0 - jxx[j], jxz[j], 1.0 - jzz[j]);
            let nx_ = -gz[j] * b - c * gx[j];
            let ny_ = c * a - b * b;
            out.jj[i] = ny_;
            let nz_ = -b * gx[j] - gz[j] * a;
            [out.qx[i], out.qy[i], out.qz[i]] = unit_or_up([nx_, ny_, nz_]);
        }
        i0 += n;
    }
    (lo, hi)
}
