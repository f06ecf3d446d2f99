//! The spectrum sea (Tessendorf 2001): one random realisation of a sea-state spectrum on the
//! wavenumbers of a periodic grid ([`SpectralSea`]), summed on the height map by 2-D inverse
//! FFTs ([`SpectralField`]) and, at single points for the ball, by direct summation of its
//! strongest modes.
//!
//! The grid has N = `sea.resolution` samples over one period `sea.size` on each axis; mode
//! (mx, mz), |m| < N / 2, has k = 2π (mx / Lx, mz / Lz). Its initial amplitude is
//! h₀(k) = ξ √(F(k) Δkx Δkz / 2), ξ = (g₁ + i g₂) / √2 with g₁, g₂ standard normal draws from
//! `sea.seed`, and at time t
//!
//! ĥ(k, t) = h₀(k) e^{−iωt} + conj(h₀(−k)) e^{iωt},  ω = ω(|k|) (exactly, for any t),
//!
//! so ĥ(−k) = conj ĥ(k) and the field is real: η(x) = Σ ĥ e^{ik·x} =
//! Σ_k 2|h₀(k)| cos(k·x − ωt + arg h₀(k)), each k a wave travelling along k̂. E\[η²\] = Σ F(k) Δkx Δkz = m₀. The choppy
//! displacement is D = Σ i λ k̂ ĥ e^{ik·x} (λ = `sea.choppiness`; each mode's
//! −λ k̂ A sin θ, Gerstner's), the slopes Σ i k ĥ e^{ik·x}, and the horizontal Jacobian's
//! entries Σ −λ kᵢ kⱼ / k ĥ e^{ik·x}. The mode at k = 0 and the Nyquist modes (m = −N / 2,
//! which have no partner −k on the grid) are zero.
//!
//! The eight real fields (η, ηx, ηz, Dx, Dz, Dxx, Dzz, Dxz) go through four complex FFTs, two
//! real fields in each (the inverse FFT of â + i b̂ is a + i b when a and b are real). Each 2-D
//! FFT is a pass of 1-D FFTs along z, a blocked transpose and a pass along x, both passes split
//! over rows in parallel (rustfft).

use std::f64::consts::TAU;
use std::sync::Arc;

use rayon::prelude::*;
use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

use super::preset::SplitMix64;
use super::spectrum::{dispersion, Spectrum};

/// Most modes a point query sums: the strongest (see [`SpectralSea::point_modes`]); a grid
/// with fewer modes has all of them summed.
pub const MAX_POINT_MODES: usize = 4096;

/// One mode as a point query sums it: η = A cos θ, D = −λ k̂ A sin θ, θ = k·x − ωt + φ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// Wavenumber vector `[kx, kz]`, rad/unit.
    pub k: [f64; 2],
    /// ω, rad/s.
    pub omega: f64,
    /// Amplitude A = 2 |h₀(k)|, units.
    pub amplitude: f64,
    /// Phase φ = arg h₀(k), rad.
    pub phase: f64,
    /// λ k̂ A, units.
    pub chop: [f64; 2],
}

/// One realisation of a spectrum on a periodic grid.
#[derive(Debug, Clone)]
pub struct SpectralSea {
    /// The spectrum.
    pub spectrum: Spectrum,
    /// FFT samples `[Nx, Nz]` over one period.
    pub n: [usize; 2],
    /// The period `[Lx, Lz]`, units; the grid starts at −L / 2.
    pub size: [f64; 2],
    /// λ, the choppy displacement's factor.
    pub choppiness: f64,
    /// m₀ = Σ F(k) Δkx Δkz over the grid's modes: the target variance of η, units².
    pub m0: f64,
    /// Σ |ĥ|² of the realisation at t = 0 (η's spatial variance on the grid).
    pub energy: f64,
    /// Per grid index `ix * Nz + iz`: σ h₀(k), σ conj(h₀(−k)), ω; σ = (−1)^(mx + mz) moves
    /// the grid's origin to −L / 2.
    h0: Vec<Complex64>,
    h0m: Vec<Complex64>,
    omega: Vec<f64>,
    kx: Vec<f64>,
    kz: Vec<f64>,
    /// The strongest modes, strongest first, for point queries.
    pub point_modes: Vec<Mode>,
    /// The variance share of the modes left out of `point_modes`.
    pub point_dropped: f64,
    amp_sum: f64,
    reach: f64,
}

/// The signed mode number of index i of an n-point FFT, or None for the Nyquist index.
fn mode_number(i: usize, n: usize) -> Option<i64> {
    if 2 * i < n {
        Some(i as i64)
    } else if 2 * i == n {
        None
    } else {
        Some(i as i64 - n as i64)
    }
}

/// A standard normal draw (Box–Muller on two uniforms).
fn normal(rng: &mut SplitMix64) -> f64 {
    let u1 = 1.0 - rng.next_f64(); // (0, 1]
    let u2 = rng.next_f64();
    (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
}

impl SpectralSea {
    /// Draws the realisation of `spectrum` with `seed` on an `n` grid over `size`.
    pub fn new(
        spectrum: Spectrum,
        n: [usize; 2],
        size: [f64; 2],
        choppiness: f64,
        seed: u64,
    ) -> SpectralSea {
        let [nx, nz] = n;
        let dk = [TAU / size[0], TAU / size[1]];
        let kx: Vec<f64> = (0..nx)
            .map(|i| mode_number(i, nx).map_or(0.0, |m| m as f64 * dk[0]))
            .collect();
        let kz: Vec<f64> = (0..nz)
            .map(|i| mode_number(i, nz).map_or(0.0, |m| m as f64 * dk[1]))
            .collect();
        // h₀ in natural draw order (iz outer, ix inner), two normals per index.
        let mut rng = SplitMix64::new(seed);
        let mut raw = vec![Complex64::new(0.0, 0.0); nx * nz];
        let mut m0 = 0.0;
        for iz in 0..nz {
            for ix in 0..nx {
                let (g1, g2) = (normal(&mut rng), normal(&mut rng));
                let (Some(_), Some(_)) = (mode_number(ix, nx), mode_number(iz, nz)) else {
                    continue;
                };
                let f = spectrum.density(kx[ix], kz[iz]) * dk[0] * dk[1];
                m0 += f;
                let scale = (0.5 * f).sqrt() * std::f64::consts::FRAC_1_SQRT_2;
                raw[ix * nz + iz] = Complex64::new(g1 * scale, g2 * scale);
            }
        }
        let mut h0 = vec![Complex64::new(0.0, 0.0); nx * nz];
        let mut h0m = h0.clone();
        let mut omega = vec![0.0; nx * nz];
        let mut modes = Vec::new();
        for ix in 0..nx {
            for iz in 0..nz {
                let (Some(mx), Some(mz)) = (mode_number(ix, nx), mode_number(iz, nz)) else {
                    continue;
                };
                let p = ix * nz + iz;
                let q = ((nx - ix) % nx) * nz + (nz - iz) % nz;
                let sigma = if (mx + mz).rem_euclid(2) == 0 {
                    1.0
                } else {
                    -1.0
                };
                let k = kx[ix].hypot(kz[iz]);
                let w = dispersion(k, spectrum.gravity, spectrum.depth);
                h0[p] = raw[p] * sigma;
                h0m[p] = raw[q].conj() * sigma;
                omega[p] = w;
                if raw[p].norm_sqr() > 0.0 {
                    let a = 2.0 * raw[p].norm();
                    let khat = [kx[ix] / k, kz[iz] / k];
                    modes.push(Mode {
                        k: [kx[ix], kz[iz]],
                        omega: w,
                        amplitude: a,
                        phase: raw[p].arg(),
                        chop: [choppiness * khat[0] * a, choppiness * khat[1] * a],
                    });
                }
            }
        }
        // Σ |ĥ(k, 0)|² = Σ |h₀(k) + conj h₀(−k)|².
        let energy: f64 = h0.iter().zip(&h0m).map(|(a, b)| (a + b).norm_sqr()).sum();
        modes.sort_by(|a, b| b.amplitude.total_cmp(&a.amplitude));
        let total: f64 = modes.iter().map(|m| m.amplitude * m.amplitude).sum();
        modes.truncate(MAX_POINT_MODES);
        let kept: f64 = modes.iter().map(|m| m.amplitude * m.amplitude).sum();
        let point_dropped = if total > 0.0 {
            ((total - kept) / total).max(0.0)
        } else {
            0.0
        };
        let amp_sum = modes.iter().map(|m| m.amplitude).sum();
        SpectralSea {
            spectrum,
            n,
            size,
            choppiness,
            m0,
            energy,
            h0,
            h0m,
            omega,
            kx,
            kz,
            point_modes: modes,
            point_dropped,
            amp_sum,
            reach: choppiness * amp_sum,
        }
    }

    /// Keeps only mode (mx, mz) (and its partner −k, which makes the field real), with
    /// amplitude `amplitude` and phase 0: a single travelling wave A cos(k·x − ωt), for tests of
    /// the synthesis and the dispersion. `mx`, `mz` must be below N / 2 in size.
    pub fn single_mode(mut self, mx: i64, mz: i64, amplitude: f64) -> SpectralSea {
        let [nx, nz] = self.n;
        for v in self.h0.iter_mut().chain(self.h0m.iter_mut()) {
            *v = Complex64::new(0.0, 0.0);
        }
        let ix = mx.rem_euclid(nx as i64) as usize;
        let iz = mz.rem_euclid(nz as i64) as usize;
        let p = ix * nz + iz;
        let q = ((nx - ix) % nx) * nz + (nz - iz) % nz;
        let sigma = if (mx + mz).rem_euclid(2) == 0 {
            1.0
        } else {
            -1.0
        };
        // A cos θ = 2 Re(h₀ e^{iθ}) with h₀ = A / 2.
        self.h0[p] = Complex64::new(0.5 * amplitude * sigma, 0.0);
        self.h0m[q] = Complex64::new(0.5 * amplitude * sigma, 0.0);
        let k = [self.kx[ix], self.kz[iz]];
        let kn = k[0].hypot(k[1]);
        self.point_modes = vec![Mode {
            k,
            omega: self.omega[p],
            amplitude,
            phase: 0.0,
            chop: [
                self.choppiness * k[0] / kn * amplitude,
                self.choppiness * k[1] / kn * amplitude,
            ],
        }];
        self.point_dropped = 0.0;
        self.amp_sum = amplitude;
        self.reach = self.choppiness * amplitude;
        self.energy = self
            .h0
            .iter()
            .zip(&self.h0m)
            .map(|(a, b)| (a + b).norm_sqr())
            .sum();
        self
    }

    /// ĥ(k, t) at grid index `[ix, iz]` (without the origin's sign σ), and ω there.
    pub fn coefficient(&self, ix: usize, iz: usize, t: f64) -> (Complex64, f64) {
        let p = ix * self.n[1] + iz;
        let (s, c) = (self.omega[p] * t).sin_cos();
        let h = self.h0[p] * Complex64::new(c, -s) + self.h0m[p] * Complex64::new(c, s);
        let sigma = match (mode_number(ix, self.n[0]), mode_number(iz, self.n[1])) {
            (Some(a), Some(b)) if (a + b).rem_euclid(2) != 0 => -1.0,
            _ => 1.0,
        };
        (h * sigma, self.omega[p])
    }

    /// The wavenumber `[kx, kz]` of grid index `[ix, iz]`.
    pub fn wavenumber(&self, ix: usize, iz: usize) -> [f64; 2] {
        [self.kx[ix], self.kz[iz]]
    }

    /// Σ A over the point modes.
    pub fn amplitude_sum(&self) -> f64 {
        self.amp_sum
    }

    /// λ Σ A over the point modes: a bound on the horizontal displacement.
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// Σ λ k A over the point modes: the choppy analogue of Gerstner's Σ Q A W (the surface
    /// may fold where it exceeds 1).
    pub fn steepness_sum(&self) -> f64 {
        self.point_modes
            .iter()
            .map(|m| m.chop[0].hypot(m.chop[1]) * m.k[0].hypot(m.k[1]))
            .sum()
    }

    /// The displacement of rest point (x, z) at t, summed over the point modes.
    pub fn displacement(&self, x: f64, z: f64, t: f64) -> [f64; 3] {
        let mut d = [0.0; 3];
        for m in &self.point_modes {
            let (s, c) = (m.k[0] * x + m.k[1] * z - m.omega * t + m.phase).sin_cos();
            d[0] -= m.chop[0] * s;
            d[1] += m.amplitude * c;
            d[2] -= m.chop[1] * s;
        }
        d
    }

    /// Its time derivative.
    pub fn velocity(&self, x: f64, z: f64, t: f64) -> [f64; 3] {
        let mut v = [0.0; 3];
        for m in &self.point_modes {
            let (s, c) = (m.k[0] * x + m.k[1] * z - m.omega * t + m.phase).sin_cos();
            v[0] += m.chop[0] * m.omega * c;
            v[1] += m.amplitude * m.omega * s;
            v[2] += m.chop[1] * m.omega * c;
        }
        v
    }

    /// Adds the modes' share of ∂P/∂x and ∂P/∂z.
    pub fn add_partials(&self, x: f64, z: f64, t: f64, dx: &mut [f64; 3], dz: &mut [f64; 3]) {
        for m in &self.point_modes {
            let (s, c) = (m.k[0] * x + m.k[1] * z - m.omega * t + m.phase).sin_cos();
            let [kx, kz] = m.k;
            dx[0] -= m.chop[0] * kx * c;
            dx[1] -= m.amplitude * kx * s;
            dx[2] -= m.chop[1] * kx * c;
            dz[0] -= m.chop[0] * kz * c;
            dz[1] -= m.amplitude * kz * s;
            dz[2] -= m.chop[1] * kz * c;
        }
    }
}

/// The FFT synthesis of a [`SpectralSea`] onto a height map: plans and working buffers.
#[derive(Clone)]
pub struct SpectralField {
    /// The realisation.
    pub sea: Arc<SpectralSea>,
    plan_x: Arc<dyn Fft<f64>>,
    plan_z: Arc<dyn Fft<f64>>,
    /// Spectra, index `ix * Nz + iz`.
    spec: [Vec<Complex64>; 4],
    /// Fields, index `iz * Nx + ix` (after the transpose).
    grid: [Vec<Complex64>; 4],
}

impl std::fmt::Debug for SpectralField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpectralField")
            .field("n", &self.sea.n)
            .field("size", &self.sea.size)
            .finish_non_exhaustive()
    }
}

/// The outputs of a synthesis: the height map's arrays, `(Nx + 1) × (Nz + 1)` points.
pub struct FieldOut<'a> {
    /// Displaced positions.
    pub pos: &'a mut [Vec<f64>; 3],
    /// Unit normals.
    pub normal: &'a mut [Vec<f64>; 3],
    /// det of the horizontal map's Jacobian.
    pub jacobian: &'a mut Vec<f64>,
}

/// Rows of the transpose per task.
const TBLOCK: usize = 8;

impl SpectralField {
    /// Plans the FFTs of `sea`.
    pub fn new(sea: Arc<SpectralSea>) -> SpectralField {
        let [nx, nz] = sea.n;
        let mut planner = FftPlanner::new();
        let plan_x = planner.plan_fft_inverse(nx);
        let plan_z = planner.plan_fft_inverse(nz);
        let zero = Complex64::new(0.0, 0.0);
        let buf = || vec![zero; nx * nz];
        SpectralField {
            sea,
            plan_x,
            plan_z,
            spec: [buf(), buf(), buf(), buf()],
            grid: [buf(), buf(), buf(), buf()],
        }
    }

    /// The fields at time t onto the map's arrays (the last row and column repeat the first,
    /// one period on: the tile closes). Returns the lowest and highest height.
    pub fn synthesize(&mut self, t: f64, out: FieldOut<'_>) -> (f64, f64) {
        let sea = &*self.sea;
        let [nx, nz] = sea.n;
        let lam = sea.choppiness;
        let chop = lam != 0.0;
        let used = if chop { 4 } else { 2 };
        // 1. The spectra at t, one e^{iωt} per mode.
        {
            let [s0, s1, s2, s3] = &mut self.spec;
            let fill = |(ix, (((a, b), c), d)): (usize, SpecRow<'_>)| {
                let kx = sea.kx[ix];
                for iz in 0..nz {
                    let p = ix * nz + iz;
                    let (s, co) = (sea.omega[p] * t).sin_cos();
                    let h0 = sea.h0[p];
                    let hm = sea.h0m[p];
                    // h = h0 (co − i s) + hm (co + i s)
                    let h = Complex64::new(
                        (h0.re + hm.re) * co + (h0.im - hm.im) * s,
                        (h0.im + hm.im) * co - (h0.re - hm.re) * s,
                    );
                    let kz = sea.kz[iz];
                    let k = kx.hypot(kz);
                    let ik = |f: f64| Complex64::new(-f * h.im, f * h.re); // i f h
                                                                           // (η, ηx): h + i (i kx h) = (1 − kx) h
                    a[iz] = h * (1.0 - kx);
                    // (ηz, Dx): i kz h + i (i λ kx / k h)
                    let (dxk, dzk) = if k > 0.0 {
                        (lam * kx / k, lam * kz / k)
                    } else {
                        (0.0, 0.0)
                    };
                    b[iz] = ik(kz) - h * dxk;
                    if chop {
                        // (Dz, Dxx): i λ kz / k h + i (−λ kx² / k h)
                        let kk = if k > 0.0 { lam / k } else { 0.0 };
                        c[iz] = ik(dzk) + ik(-kk * kx * kx);
                        // (Dzz, Dxz): −λ kz² / k h + i (−λ kx kz / k h)
                        d[iz] = h * (-kk * kz * kz) + ik(-kk * kx * kz);
                    }
                }
            };
            s0.par_chunks_mut(nz)
                .zip(s1.par_chunks_mut(nz))
                .zip(s2.par_chunks_mut(nz))
                .zip(s3.par_chunks_mut(nz))
                .enumerate()
                .with_min_len(8)
                .for_each(fill);
        }
        // 2. The 2-D inverse FFTs: along z, transpose, along x.
        for b in 0..used {
            fft_rows(&self.plan_z, &mut self.spec[b], nz);
            transpose(&self.spec[b], &mut self.grid[b], nx, nz);
            fft_rows(&self.plan_x, &mut self.grid[b], nx);
        }
        // 3. Positions, normals, Jacobian, on the (Nx + 1) × (Nz + 1) closed tile.
        let g = &self.grid;
        let (mx, mz) = (nx + 1, nz + 1);
        let [lx, lz] = sea.size;
        let (dx, dz) = (lx / nx as f64, lz / nz as f64);
        let [px, py, pz] = out.pos;
        let [qx, qy, qz] = out.normal;
        let row = |(k, ((((((px, py), pz), qx), qy), qz), jj)): OutRow<'_>| {
            let zs = k % nz;
            let z = -0.5 * lz + k as f64 * dz;
            let mut lo = f64::INFINITY;
            let mut hi = f64::NEG_INFINITY;
            for i in 0..mx {
                let p = zs * nx + i % nx;
                let x = -0.5 * lx + i as f64 * dx;
                let (eta, ex) = (g[0][p].re, g[0][p].im);
                let (ez, ddx) = (g[1][p].re, if chop { g[1][p].im } else { 0.0 });
                let (ddz, dxx, dzz, dxz) = if chop {
                    (g[2][p].re, g[2][p].im, g[3][p].re, g[3][p].im)
                } else {
                    (0.0, 0.0, 0.0, 0.0)
                };
                px[i] = x + ddx;
                py[i] = eta;
                pz[i] = z + ddz;
                lo = lo.min(eta);
                hi = hi.max(eta);
                // ∂P/∂x = (1 + Dxx, ηx, Dxz), ∂P/∂z = (Dxz, ηz, 1 + Dzz); n = ∂P/∂z × ∂P/∂x.
                let (a, c) = (1.0 + dxx, 1.0 + dzz);
                let n = [ez * dxz - c * ex, c * a - dxz * dxz, dxz * ex - ez * a];
                let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                if l > 0.0 && l.is_finite() {
                    qx[i] = n[0] / l;
                    qy[i] = n[1] / l;
                    qz[i] = n[2] / l;
                } else {
                    qx[i] = 0.0;
                    qy[i] = 1.0;
                    qz[i] = 0.0;
                }
                jj[i] = a * c - dxz * dxz;
            }
            (lo, hi)
        };
        let join = |a: (f64, f64), b: (f64, f64)| (a.0.min(b.0), a.1.max(b.1));
        px.par_chunks_mut(mx)
            .zip(py.par_chunks_mut(mx))
            .zip(pz.par_chunks_mut(mx))
            .zip(qx.par_chunks_mut(mx))
            .zip(qy.par_chunks_mut(mx))
            .zip(qz.par_chunks_mut(mx))
            .zip(out.jacobian.par_chunks_mut(mx))
            .take(mz)
            .enumerate()
            .with_min_len(4)
            .map(row)
            .reduce(|| (f64::INFINITY, f64::NEG_INFINITY), join)
    }
}

type SpecRow<'a> = (
    (
        (&'a mut [Complex64], &'a mut [Complex64]),
        &'a mut [Complex64],
    ),
    &'a mut [Complex64],
);

type OutRow<'a> = (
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

/// 1-D FFTs of every row of `len` of `buf`, rows in parallel.
fn fft_rows(plan: &Arc<dyn Fft<f64>>, buf: &mut [Complex64], len: usize) {
    let scratch = plan.get_inplace_scratch_len();
    buf.par_chunks_mut(len * TBLOCK).for_each_init(
        || vec![Complex64::new(0.0, 0.0); scratch],
        |s, rows| plan.process_with_scratch(rows, s),
    );
}

/// `dst[z * nx + x] = src[x * nz + z]`, in blocks of [`TBLOCK`] rows of `dst` per task.
fn transpose(src: &[Complex64], dst: &mut [Complex64], nx: usize, nz: usize) {
    dst.par_chunks_mut(nx * TBLOCK)
        .enumerate()
        .for_each(|(b, rows)| {
            let z0 = b * TBLOCK;
            let nrows = rows.len() / nx;
            for x in 0..nx {
                let col = &src[x * nz + z0..x * nz + z0 + nrows];
                for (r, v) in col.iter().enumerate() {
                    rows[r * nx + x] = *v;
                }
            }
        });
}
