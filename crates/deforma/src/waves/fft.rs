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
//! real fields in each (the inverse FFT of â + i b̂ is a + i b when a and b are real). The
//! 2-D FFTs (rustfft's 1-D FFTs along z, then along x) take two passes over memory, each
//! split over rows in parallel ([`SpectralField::synthesize`]): the spectra of a row and of
//! its partner row −k (one e^{iωt} for both: ĥ(−k) = conj ĥ(k)) made and transformed along z
//! while in cache; then, per block of rows of constant z, the columns gathered, transformed
//! along x and turned into the nodes' positions, normals and Jacobian. The phases' sin and
//! cos are `waves::trig`'s (inlined and branch-free, within 4e-16 of the standard library's), and
//! the intermediate spectra move with `waves::stream`'s cache hints. The same values as
//! the direct sum of the modes, to rounding (tested).

use std::f64::consts::TAU;
use std::sync::Arc;

use rayon::prelude::*;
use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

use super::preset::SplitMix64;
use super::spectrum::{dispersion, Spectrum};
use super::wave::normal_from_partials;
use super::{stream, trig};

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
    /// The largest ω.
    omega_max: f64,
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

/// z σ with σ = (−1)^(mx + mz), the sign that moves the grid's origin to −L / 2 (σ is its own
/// inverse, so it also takes σ back out).
fn origin_signed(z: Complex64, mx: i64, mz: i64) -> Complex64 {
    if mx.rem_euclid(2) == mz.rem_euclid(2) {
        z
    } else {
        -z
    }
}

/// Σ |ĥ(k, 0)|² = Σ |h₀(k) + conj h₀(−k)|² over the grid.
fn energy_of(h0: &[Complex64], h0m: &[Complex64]) -> f64 {
    h0.iter().zip(h0m).map(|(a, b)| (a + b).norm_sqr()).sum()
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
                let k = kx[ix].hypot(kz[iz]);
                let w = dispersion(k, spectrum.gravity, spectrum.depth);
                h0[p] = origin_signed(raw[p], mx, mz);
                h0m[p] = origin_signed(raw[q].conj(), mx, mz);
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
        let energy = energy_of(&h0, &h0m);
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
            omega_max: omega.iter().fold(0.0, |a: f64, &b| a.max(b)),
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
        // A cos θ = 2 Re(h₀ e^{iθ}) with h₀ = A / 2.
        let half = Complex64::new(0.5 * amplitude, 0.0);
        self.h0[p] = origin_signed(half, mx, mz);
        self.h0m[q] = origin_signed(half, mx, mz);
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
        self.energy = energy_of(&self.h0, &self.h0m);
        self
    }

    /// ĥ(k, t) at grid index `[ix, iz]` (without the origin's sign σ), and ω there.
    pub fn coefficient(&self, ix: usize, iz: usize, t: f64) -> (Complex64, f64) {
        let p = ix * self.n[1] + iz;
        let (s, c) = (self.omega[p] * t).sin_cos();
        let h = self.h0[p] * Complex64::new(c, -s) + self.h0m[p] * Complex64::new(c, s);
        // h₀ and h₀₋ hold σ; ĥ is without it (the Nyquist rows have neither).
        let h = match (mode_number(ix, self.n[0]), mode_number(iz, self.n[1])) {
            (Some(a), Some(b)) => origin_signed(h, a, b),
            _ => h,
        };
        (h, self.omega[p])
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
    /// The packed spectra after the pass along z, the `used` fields (4 with the choppy
    /// displacement, 2 without) of each node side by side: index `(ix * Nz + iz) * used + f`.
    spec: Vec<Complex64>,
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

/// How many rows of the spectrum ahead pass 2's gather prefetches (measured: 4 to 8 alike,
/// 16 slower).
const PREFETCH: usize = 8;

/// The packed fields a sea's synthesis computes: all four with the choppy displacement, the
/// first two (η, ηx; ηz) without.
fn fields_used(sea: &SpectralSea) -> usize {
    if sea.choppiness != 0.0 {
        FIELDS
    } else {
        2
    }
}

/// Packed fields per FFT row.
const FIELDS: usize = 4;

/// Output rows (constant z) per task of the pass along x: the task's columns of the four
/// fields (`ZBLOCK × 4 × Nx` values, 512 KiB at Nx = 1024) stay in the core's cache from the
/// gather through the FFT to the positions and normals.
const ZBLOCK: usize = 8;

/// The four packed fields' spectra of one mode, from its ĥ, k and λ:
/// (η, ηx), (ηz, Dx), (Dz, Dxx), (Dzz, Dxz), each pair â + i b̂ (see the module's docs).
#[inline(always)]
fn packed(h: Complex64, kx: f64, kz: f64, lam: f64) -> [Complex64; FIELDS] {
    let k = (kx * kx + kz * kz).sqrt();
    let ik = |f: f64| Complex64::new(-f * h.im, f * h.re); // i f h
                                                           // (η, ηx): h + i (i kx h) = (1 − kx) h
    let a = h * (1.0 - kx);
    let kk = if k > 0.0 { lam / k } else { 0.0 };
    // (ηz, Dx): i kz h + i (i λ kx / k h)
    let b = ik(kz) - h * (kk * kx);
    // (Dz, Dxx): i λ kz / k h + i (−λ kx² / k h)
    let c = ik(kk * kz) + ik(-kk * kx * kx);
    // (Dzz, Dxz): −λ kz² / k h + i (−λ kx kz / k h)
    let d = h * (-kk * kz * kz) + ik(-kk * kx * kz);
    [a, b, c, d]
}

impl SpectralField {
    /// Plans the FFTs of `sea`.
    pub fn new(sea: Arc<SpectralSea>) -> SpectralField {
        let [nx, nz] = sea.n;
        let mut planner = FftPlanner::new();
        let plan_x = planner.plan_fft_inverse(nx);
        let plan_z = planner.plan_fft_inverse(nz);
        let used = fields_used(&sea);
        SpectralField {
            sea,
            plan_x,
            plan_z,
            spec: vec![Complex64::new(0.0, 0.0); used * nx * nz],
        }
    }

    /// The fields at time t onto the map's arrays (the last row and column repeat the first,
    /// one period on: the tile closes). Returns the lowest and highest height.
    ///
    /// Two passes over memory: (1) for each row ix of the spectrum together with its
    /// partner −ix, ĥ(k, t) (one e^{iωt} per pair of modes k, −k: ĥ(−k) = conj ĥ(k)), the
    /// packed fields and their FFTs along z, while the rows are in cache; (2) for each block
    /// of `ZBLOCK` (8) rows of constant z, the columns gathered (the transpose), their FFTs
    /// along x, and the nodes' positions, normals and Jacobian.
    pub fn synthesize(&mut self, t: f64, out: FieldOut<'_>) -> (f64, f64) {
        let used = fields_used(&self.sea);
        self.spectra_along_z(t, used);
        self.along_x_to_nodes(used, out)
    }

    /// Pass 1: the packed spectra at t and their FFTs along z, into `spec` interleaved
    /// (index `(ix * Nz + iz) * used + f`) so that pass 2 reads a whole cache line per node.
    /// Each step is a loop over a row that vectorises: ĥ of the row, the fields of the row
    /// and of its partner row, the FFTs, the interleaving.
    fn spectra_along_z(&mut self, t: f64, used: usize) {
        let sea = &*self.sea;
        let [nx, nz] = sea.n;
        let w = used * nz;
        let plan = &self.plan_z;
        let scratch = plan.get_inplace_scratch_len();
        let zero = Complex64::new(0.0, 0.0);
        // Every phase ωt within the fast sin/cos's domain (t below 1e5 / ω_max: hours of
        // simulated time for any sea), else the standard library's.
        let fast = fast_trig_covers(sea.omega_max, t);
        let finish = |local: &mut [Complex64], row: &mut [Complex64], s: &mut [Complex64]| {
            plan.process_with_scratch(local, s);
            stream::interleave(local, row, nz, used);
        };
        let new_task = || Pass1 {
            local: vec![zero; 2 * w],
            h: [(); 4].map(|_| vec![0.0; nz]),
            fft: vec![zero; scratch],
        };
        // Row ix and its partner (Nx − ix) % Nx: mode (ix, iz) and mode −k at
        // ((Nx − ix) % Nx, (Nz − iz) % Nz) share one ĥ: ĥ(−k) = conj ĥ(k), and
        // kz((Nz − iz) % Nz) = −kz(iz). Row 0 is its own partner (computed whole); the
        // Nyquist row (ix = Nx / 2, Nx even) holds no mode and stays zero.
        let (lower, upper) = self.spec.split_at_mut(nx.div_ceil(2) * w);
        let (row0, lower) = lower.split_at_mut(w);
        rayon::join(
            || {
                let mut task = new_task();
                let [hr, hi, _, _] = &mut task.h;
                h_row(sea, 0, t, fast, hr, hi);
                let la = &mut task.local[..w];
                fields_row(hr, hi, sea.kx[0], &sea.kz, sea.choppiness, used, la);
                finish(la, row0, &mut task.fft);
            },
            || {
                lower
                    .par_chunks_mut(w)
                    .zip(upper.par_rchunks_mut(w))
                    .enumerate()
                    .with_min_len(4)
                    .for_each_init(new_task, |task, (i, (a, b))| {
                        let ix = i + 1;
                        let (kx, lam) = (sea.kx[ix], sea.choppiness);
                        let [hr, hi, br, bi] = &mut task.h;
                        h_row(sea, ix * nz, t, fast, hr, hi);
                        // The partner row's ĥ: conj ĥ at (Nz − jz) % Nz.
                        br[0] = hr[0];
                        bi[0] = -hi[0];
                        for (((r, i), &hr), &hi) in br[1..]
                            .iter_mut()
                            .zip(&mut bi[1..])
                            .zip(hr[1..].iter().rev())
                            .zip(hi[1..].iter().rev())
                        {
                            *r = hr;
                            *i = -hi;
                        }
                        let (la, lb) = task.local.split_at_mut(w);
                        fields_row(hr, hi, kx, &sea.kz, lam, used, la);
                        fields_row(br, bi, -kx, &sea.kz, lam, used, lb);
                        finish(la, a, &mut task.fft);
                        finish(lb, b, &mut task.fft);
                    });
            },
        );
    }

    /// Pass 2: per block of rows of constant z, the columns of `spec` gathered, their FFTs
    /// along x, and the nodes on the (Nx + 1) × (Nz + 1) closed tile.
    fn along_x_to_nodes(&self, used: usize, out: FieldOut<'_>) -> (f64, f64) {
        let sea = &*self.sea;
        let [nx, nz] = sea.n;
        let chop = used == 4;
        let (mx, mz) = (nx + 1, nz + 1);
        let [lx, lz] = sea.size;
        let (dx, dz) = (lx / nx as f64, lz / nz as f64);
        let spec = &self.spec;
        let plan = &self.plan_x;
        let scratch = plan.get_inplace_scratch_len();
        let stride = gather_stride(nx);
        let [px, py, pz] = out.pos;
        let [qx, qy, qz] = out.normal;
        let block =
            |(buf, s): &mut (Vec<Complex64>, Vec<Complex64>),
             (b, ((((((px, py), pz), qx), qy), qz), jj)): OutBlock<'_>| {
                let k0 = b * ZBLOCK;
                let nb = px.len() / mx;
                // buf[(f * nb + r) * stride + ix] = field f at (ix, z of row k0 + r); the closing
                // row k = Nz is row 0 again.
                let zs: [usize; ZBLOCK] = std::array::from_fn(|r| (k0 + r) % nz);
                for (ix, row) in spec.chunks_exact(used * nz).enumerate() {
                    // The rows a few ix on (a thousand strided runs: the hardware does not).
                    prefetch_gather(spec, ix, zs[0], nb, used, nz);
                    for (r, &z) in zs[..nb].iter().enumerate() {
                        for (f, v) in row[z * used..(z + 1) * used].iter().enumerate() {
                            buf[(f * nb + r) * stride + ix] = *v;
                        }
                    }
                }
                for row in buf.chunks_exact_mut(stride).take(used * nb) {
                    plan.process_with_scratch(&mut row[..nx], s);
                }
                let g = &*buf;
                let mut lo = f64::INFINITY;
                let mut hi = f64::NEG_INFINITY;
                for r in 0..nb {
                    let z = -0.5 * lz + (k0 + r) as f64 * dz;
                    let at = |f: usize, i: usize| g[(f * nb + r) * stride + i];
                    for i in 0..mx {
                        let o = r * mx + i;
                        let x = -0.5 * lx + i as f64 * dx;
                        let i = if i == nx { 0 } else { i }; // the closing column
                        let (h, v) = (at(0, i), at(1, i));
                        let (eta, ex, ez) = (h.re, h.im, v.re);
                        let (ddx, ddz, dxx, dzz, dxz) = if chop {
                            let (c, d) = (at(2, i), at(3, i));
                            (v.im, c.re, c.im, d.re, d.im)
                        } else {
                            (0.0, 0.0, 0.0, 0.0, 0.0)
                        };
                        px[o] = x + ddx;
                        py[o] = eta;
                        pz[o] = z + ddz;
                        lo = lo.min(eta);
                        hi = hi.max(eta);
                        // ∂P/∂x = (1 + Dxx, ηx, Dxz), ∂P/∂z = (Dxz, ηz, 1 + Dzz); n = ∂P/∂z × ∂P/∂x.
                        let (a, c) = (1.0 + dxx, 1.0 + dzz);
                        [qx[o], qy[o], qz[o]] = normal_from_partials([a, ex, dxz], [dxz, ez, c]);
                        jj[o] = a * c - dxz * dxz;
                    }
                }
                (lo, hi)
            };
        let join = |a: (f64, f64), b: (f64, f64)| (a.0.min(b.0), a.1.max(b.1));
        let rows = ZBLOCK * mx;
        let zero = Complex64::new(0.0, 0.0);
        px[..mx * mz]
            .par_chunks_mut(rows)
            .zip(py.par_chunks_mut(rows))
            .zip(pz.par_chunks_mut(rows))
            .zip(qx.par_chunks_mut(rows))
            .zip(qy.par_chunks_mut(rows))
            .zip(qz.par_chunks_mut(rows))
            .zip(out.jacobian.par_chunks_mut(rows))
            .enumerate()
            .map_init(
                || (vec![zero; FIELDS * ZBLOCK * stride], vec![zero; scratch]),
                block,
            )
            .reduce(|| (f64::INFINITY, f64::NEG_INFINITY), join)
    }
}

/// Whether every phase ω t up to ω_max |t| is inside the fast sin/cos's domain
/// ([`trig::FAST_LIMIT`]). Just past it the fast reduction's error (the rounding of q · P1,
/// about ulp(ω t)) is of the size of the phase's own rounding, which every result at that t
/// carries either way; far past it (ω t ≳ 1e15) the reduced argument leaves the series'
/// interval and the results are wrong, so the standard library's sin/cos is used.
#[inline]
fn fast_trig_covers(omega_max: f64, t: f64) -> bool {
    omega_max * t.abs() <= trig::FAST_LIMIT
}

/// The length of a gathered row in pass 2: one cache line longer than Nx, so that at a
/// power-of-two Nx the column writes of a gather do not all fall in one set of the L1 cache
/// (a layout for speed: the rows are read only to Nx).
#[inline]
fn gather_stride(nx: usize) -> usize {
    nx + 4
}

/// Asks the cache for the fields pass 2's gather will read `PREFETCH` rows after row `ix`:
/// `nb` nodes from node `z0` on (a hint: it changes no value).
#[inline(always)]
fn prefetch_gather(spec: &[Complex64], ix: usize, z0: usize, nb: usize, used: usize, nz: usize) {
    let ahead = (ix + PREFETCH) * used * nz + z0 * used;
    stream::prefetch(spec, ahead, ahead + nb * used);
}

/// One task's working rows in pass 1.
struct Pass1 {
    /// The fields of a row and of its partner, field-major (`f * Nz + iz`).
    local: Vec<Complex64>,
    /// ĥ's real and imaginary parts along the row, then along the partner row.
    h: [Vec<f64>; 4],
    /// The FFT's scratch.
    fft: Vec<Complex64>,
}

/// ĥ(k, t) along the row of the spectrum that starts at grid index `p0`, into `hr`, `hi`.
#[inline(always)]
fn h_row(sea: &SpectralSea, p0: usize, t: f64, fast: bool, hr: &mut [f64], hi: &mut [f64]) {
    let n = hr.len();
    let (om, h0, hm) = (
        &sea.omega[p0..p0 + n],
        &sea.h0[p0..p0 + n],
        &sea.h0m[p0..p0 + n],
    );
    if fast {
        h_row_with(trig::sin_cos, t, (om, h0, hm), hr, hi);
    } else {
        h_row_with(f64::sin_cos, t, (om, h0, hm), hr, hi);
    }
}

/// [`h_row`] with the sin/cos `sc` (generic, so it is inlined into the loop).
#[inline(always)]
fn h_row_with(
    sc: impl Fn(f64) -> (f64, f64),
    t: f64,
    (om, h0, hm): (&[f64], &[Complex64], &[Complex64]),
    hr: &mut [f64],
    hi: &mut [f64],
) {
    for ((((r, i), &w), a), b) in hr.iter_mut().zip(hi).zip(om).zip(h0).zip(hm) {
        let (s, c) = sc(w * t);
        // h = h0 (c − i s) + hm (c + i s)
        *r = (a.re + b.re) * c + (a.im - b.im) * s;
        *i = (a.im + b.im) * c - (a.re - b.re) * s;
    }
}

/// The packed fields of one row of modes (ĥ in `hr`, `hi`, wavenumbers kx and `kz`) into
/// `local`, field-major.
#[inline(always)]
fn fields_row(
    hr: &[f64],
    hi: &[f64],
    kx: f64,
    kz: &[f64],
    lam: f64,
    used: usize,
    local: &mut [Complex64],
) {
    let n = hr.len();
    let (f01, f23) = local.split_at_mut(2 * n);
    let (f0, f1) = f01.split_at_mut(n);
    let modes = hr.iter().zip(hi).zip(kz);
    if used == FIELDS {
        let (f2, f3) = f23.split_at_mut(n);
        for ((((a, b), c), d), ((&r, &i), &kz)) in f0.iter_mut().zip(f1).zip(f2).zip(f3).zip(modes)
        {
            [*a, *b, *c, *d] = packed(Complex64::new(r, i), kx, kz, lam);
        }
    } else {
        for ((a, b), ((&r, &i), &kz)) in f0.iter_mut().zip(f1).zip(modes) {
            let [pa, pb, _, _] = packed(Complex64::new(r, i), kx, kz, lam);
            (*a, *b) = (pa, pb);
        }
    }
}

type OutBlock<'a> = (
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

#[cfg(test)]
#[path = "fft_tests.rs"]
mod tests;
