//! Mass–spring nets on a grid: layouts as spring families (an offset each), spring and damping
//! forces, and tearing. Particle state lives in the simulator ([`crate::goal::GoalSim`]); the
//! net holds the topology, the rest shape and the parameters.

use rayon::prelude::*;

#[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
mod avx512;
mod config;
mod flat;
mod fused;
mod kernel;
mod lanes;
pub mod real;
pub mod spring;
mod sweep;
mod update;
pub use config::{check_break_force, DampingMode, Layout, NetConfig, Pinned, KEYS};
pub use fused::FusedScratch;
pub use sweep::FusedReport;

use crate::Vec3s;

use crate::par::parallel;
pub use crate::par::PARALLEL_THRESHOLD;

/// Which kind of spring a family is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpringKind {
    /// Nearest neighbours along an axis.
    Structural,
    /// Nearest diagonal neighbours.
    Shear,
    /// Second neighbours along an axis.
    Bend,
}

/// A spring family: every spring from grid node (i, j) to (i + di, j + dj), with one rest length.
/// Which springs of the family are still whole is one bit per source node.
#[derive(Debug, Clone)]
pub struct SpringFamily {
    /// Offset along i, never negative: the sweeps rely on it (stored ends from column 0).
    pub di: isize,
    /// Offset along j.
    pub dj: isize,
    /// Rest length, units.
    pub rest_length: f64,
    /// Structural, shear or bend.
    pub kind: SpringKind,
    /// Alive bits, row-aligned: row j uses words `[j*wpr, (j+1)*wpr)`; bit i is the spring
    /// from (i, j). Bits of springs whose far end is off the grid are always clear.
    alive: Vec<u64>,
    /// Words per row.
    wpr: usize,
    /// Whether a spring from each source row was cut (a row with none takes the fast path).
    row_cut: Vec<bool>,
}

impl SpringFamily {
    /// Whether the spring from node (i, j) is whole.
    #[inline]
    pub fn is_alive(&self, i: usize, j: usize) -> bool {
        (self.alive[j * self.wpr + (i >> 6)] >> (i & 63)) & 1 == 1
    }

    /// Whether no spring from row j was cut: then exactly those with a far end on the grid
    /// are alive.
    #[inline]
    pub(crate) fn row_intact(&self, j: usize) -> bool {
        !self.row_cut[j]
    }

    /// Live springs in this family.
    pub fn live_count(&self) -> usize {
        self.alive.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// Breaks the spring from node (i, j).
    pub fn cut(&mut self, i: usize, j: usize) {
        if self.is_alive(i, j) {
            self.alive[j * self.wpr + (i >> 6)] &= !(1u64 << (i & 63));
            self.row_cut[j] = true;
        }
    }
}

/// The number of springs of a layout on an nx × ny grid (docs/SPEC.md's closed formulas).
pub fn spring_count(layout: Layout, nx: usize, ny: usize) -> usize {
    let mut n = 0;
    if layout.has_structural() {
        n += (nx - 1) * ny + nx * (ny - 1);
    }
    if layout.has_shear() {
        n += 2 * (nx - 1) * (ny - 1);
    }
    if layout.has_bend() {
        n += nx.saturating_sub(2) * ny + nx * ny.saturating_sub(2);
    }
    n
}

/// A rectangular mass–spring net. Grid index i runs along +x, j along +y, node (i, j) is
/// particle `j * nx + i`; the rest shape lies in the plane z = 0, centred on the origin.
#[derive(Debug, Clone)]
pub struct Net {
    /// Particles along x.
    pub nx: usize,
    /// Particles along y.
    pub ny: usize,
    /// Rest spacing along x and y, units.
    pub spacing: [f64; 2],
    /// Spring stiffness k.
    pub stiffness: f64,
    /// Spring damping kd.
    pub damping: f64,
    /// How damping acts.
    pub damping_mode: DampingMode,
    /// Elastic tension past which a spring breaks (`inf`: never).
    pub break_force: f64,
    /// Mass of one particle.
    pub node_mass: f64,
    /// The layout the families came from.
    pub layout: Layout,
    /// Whether each particle is pinned.
    pub pinned: Vec<bool>,
    /// The spring families.
    pub families: Vec<SpringFamily>,
}

impl Net {
    /// Builds the net of a (validated) `[net]` section.
    pub fn new(cfg: &NetConfig) -> Net {
        let (nx, ny) = (cfg.nodes[0] as usize, cfg.nodes[1] as usize);
        let [sx, sy] = cfg.spacing;
        let mut offsets: Vec<(isize, isize, f64, SpringKind)> = Vec::new();
        if cfg.layout.has_structural() {
            offsets.push((1, 0, sx, SpringKind::Structural));
            offsets.push((0, 1, sy, SpringKind::Structural));
        }
        if cfg.layout.has_shear() {
            let h = sx.hypot(sy);
            offsets.push((1, 1, h, SpringKind::Shear));
            offsets.push((1, -1, h, SpringKind::Shear));
        }
        if cfg.layout.has_bend() {
            offsets.push((2, 0, 2.0 * sx, SpringKind::Bend));
            offsets.push((0, 2, 2.0 * sy, SpringKind::Bend));
        }
        let wpr = nx.div_ceil(64);
        let families = offsets
            .into_iter()
            .map(|(di, dj, rest_length, kind)| {
                let mut alive = vec![0u64; wpr * ny];
                for j in 0..ny {
                    let jq = j as isize + dj;
                    if jq < 0 || jq >= ny as isize {
                        continue;
                    }
                    for i in 0..nx {
                        let iq = i as isize + di;
                        if iq >= 0 && iq < nx as isize {
                            alive[j * wpr + (i >> 6)] |= 1u64 << (i & 63);
                        }
                    }
                }
                SpringFamily {
                    di,
                    dj,
                    rest_length,
                    kind,
                    alive,
                    wpr,
                    row_cut: vec![false; ny],
                }
            })
            .collect();
        let mut pinned = vec![false; nx * ny];
        for j in 0..ny {
            for i in 0..nx {
                pinned[j * nx + i] = cfg.pinned.contains(i, j, nx, ny);
            }
        }
        Net {
            nx,
            ny,
            spacing: cfg.spacing,
            stiffness: cfg.stiffness,
            damping: cfg.damping,
            damping_mode: cfg.damping_mode,
            break_force: cfg.break_force,
            node_mass: cfg.node_mass,
            layout: cfg.layout,
            pinned,
            families,
        }
    }

    /// The spring law every spring of the net follows ([`spring::SpringLaw`]).
    #[must_use]
    pub fn law(&self) -> spring::SpringLaw {
        spring::SpringLaw {
            stiffness: self.stiffness,
            damping: self.damping,
            mode: self.damping_mode,
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// Whether the net has no particles (never, for a validated scene).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Rest position of node (i, j).
    pub fn rest_position(&self, i: usize, j: usize) -> [f64; 3] {
        [
            (i as f64 - (self.nx - 1) as f64 * 0.5) * self.spacing[0],
            (j as f64 - (self.ny - 1) as f64 * 0.5) * self.spacing[1],
            0.0,
        ]
    }

    /// Rest positions of every particle, as three arrays.
    pub fn rest_positions(&self) -> Vec3s {
        let n = self.len();
        let mut r = Vec3s::zeros(n);
        for j in 0..self.ny {
            for i in 0..self.nx {
                let p = self.rest_position(i, j);
                for a in 0..3 {
                    r[a][j * self.nx + i] = p[a];
                }
            }
        }
        r
    }

    /// Springs still whole.
    pub fn live_springs(&self) -> usize {
        self.families.iter().map(SpringFamily::live_count).sum()
    }

    /// Calls `f(a, b, family)` for every live spring, particle indices a < b not implied.
    pub fn for_each_spring(&self, mut f: impl FnMut(usize, usize, &SpringFamily)) {
        for fam in &self.families {
            for j in 0..self.ny {
                for i in 0..self.nx {
                    if fam.is_alive(i, j) {
                        let b = (j as isize + fam.dj) as usize * self.nx
                            + (i as isize + fam.di) as usize;
                        f(j * self.nx + i, b, fam);
                    }
                }
            }
        }
    }

    /// Particles torn off the net: those of every connected piece (particles joined by live
    /// springs) that holds no pinned particle — a lone particle that lost every spring, a
    /// patch torn out, or the whole net torn off its pins. A net with nothing pinned counts
    /// the pieces apart from its largest one.
    pub fn detached(&self) -> usize {
        let n = self.len();
        let mut parent: Vec<u32> = (0..n as u32).collect();
        fn root(parent: &mut [u32], mut p: u32) -> u32 {
            while parent[p as usize] != p {
                let g = parent[parent[p as usize] as usize];
                parent[p as usize] = g;
                p = g;
            }
            p
        }
        self.for_each_spring(|a, b, _| {
            let (ra, rb) = (root(&mut parent, a as u32), root(&mut parent, b as u32));
            if ra != rb {
                parent[ra.max(rb) as usize] = ra.min(rb);
            }
        });
        let mut size = vec![0usize; n];
        let mut held = vec![false; n];
        for p in 0..n {
            let r = root(&mut parent, p as u32) as usize;
            size[r] += 1;
            held[r] |= self.pinned[p];
        }
        // Only roots have a size; the others add 0.
        let free: usize = (0..n).filter(|&r| !held[r]).map(|r| size[r]).sum();
        if self.pinned.iter().any(|&p| p) {
            free
        } else {
            free - size.iter().copied().max().unwrap_or(0)
        }
    }

    /// The number of live springs at each particle, into `deg` (resized to `len()`).
    pub fn degrees_into(&self, deg: &mut Vec<u32>) {
        deg.clear();
        deg.resize(self.len(), 0);
        self.for_each_spring(|a, b, _| {
            deg[a] += 1;
            deg[b] += 1;
        });
    }

    /// Adds the spring and damping forces at state (x, v) to `f` (first `len()` entries of
    /// each array). Each particle gathers from its neighbours, so rows are independent and the
    /// result is the same whatever the thread count.
    pub fn add_spring_forces(&self, x: &Vec3s, v: &Vec3s, f: &mut Vec3s) {
        let n = self.len();
        let nx = self.nx;
        let [fx, fy, fz] = f.split_mut();
        let (fx, fy, fz) = (&mut fx[..n], &mut fy[..n], &mut fz[..n]);
        let row = |j: usize, rx: &mut [f64], ry: &mut [f64], rz: &mut [f64]| {
            for fam in &self.families {
                self.gather_row(fam, j, true, x, v, rx, ry, rz);
                self.gather_row(fam, j, false, x, v, rx, ry, rz);
            }
        };
        if parallel(n) {
            fx.par_chunks_mut(nx)
                .zip(fy.par_chunks_mut(nx))
                .zip(fz.par_chunks_mut(nx))
                .enumerate()
                .for_each(|(j, ((rx, ry), rz))| row(j, rx, ry, rz));
        } else {
            for (j, ((rx, ry), rz)) in fx
                .chunks_mut(nx)
                .zip(fy.chunks_mut(nx))
                .zip(fz.chunks_mut(nx))
                .enumerate()
            {
                row(j, rx, ry, rz);
            }
        }
    }

    /// Adds to row j's forces the springs of `fam` that join row j to its neighbours: as the
    /// source (`forward`) or as the far end.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn gather_row(
        &self,
        fam: &SpringFamily,
        j: usize,
        forward: bool,
        x: &Vec3s,
        v: &Vec3s,
        rx: &mut [f64],
        ry: &mut [f64],
        rz: &mut [f64],
    ) {
        let (nx, ny) = (self.nx as isize, self.ny as isize);
        let (di, dj) = if forward {
            (fam.di, fam.dj)
        } else {
            (-fam.di, -fam.dj)
        };
        let jq = j as isize + dj;
        if jq < 0 || jq >= ny {
            return;
        }
        let i0 = (-di).max(0) as usize;
        let i1 = (nx - di).min(nx) as usize;
        if i0 >= i1 {
            return;
        }
        let len = i1 - i0;
        let p0 = j * self.nx + i0;
        let q0 = (jq * nx + i0 as isize + di) as usize;
        // The spring's alive bit sits at its source node.
        let (src_j, src_i0) = if forward {
            (j, i0)
        } else {
            (jq as usize, (i0 as isize + di) as usize)
        };
        let words = &fam.alive[src_j * fam.wpr..(src_j + 1) * fam.wpr];
        let (law, rest) = (self.law(), fam.rest_length);
        let (xp, yp, zp) = (
            &x[0][p0..p0 + len],
            &x[1][p0..p0 + len],
            &x[2][p0..p0 + len],
        );
        let (xq, yq, zq) = (
            &x[0][q0..q0 + len],
            &x[1][q0..q0 + len],
            &x[2][q0..q0 + len],
        );
        let (vxp, vyp, vzp) = (
            &v[0][p0..p0 + len],
            &v[1][p0..p0 + len],
            &v[2][p0..p0 + len],
        );
        let (vxq, vyq, vzq) = (
            &v[0][q0..q0 + len],
            &v[1][q0..q0 + len],
            &v[2][q0..q0 + len],
        );
        let (rx, ry, rz) = (&mut rx[i0..i1], &mut ry[i0..i1], &mut rz[i0..i1]);
        for t in 0..len {
            let si = src_i0 + t;
            if (words[si >> 6] >> (si & 63)) & 1 == 0 {
                continue;
            }
            let d = [xq[t] - xp[t], yq[t] - yp[t], zq[t] - zp[t]];
            let dv = [vxq[t] - vxp[t], vyq[t] - vyp[t], vzq[t] - vzp[t]];
            let f = law.force_exact_at_rest(d, dv, rest);
            rx[t] += f[0];
            ry[t] += f[1];
            rz[t] += f[2];
        }
    }

    /// Tearing, step one: the live springs whose elastic tension k (l − L) at positions `x`
    /// exceeds the break force, as (family index, source particle).
    pub fn over_limit(&self, x: &Vec3s) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        if !self.break_force.is_finite() {
            return out;
        }
        let (nx, ny, law, limit) = (self.nx, self.ny, self.law(), self.break_force);
        for (fi, fam) in self.families.iter().enumerate() {
            let (di, dj, rest, wpr) = (fam.di, fam.dj, fam.rest_length, fam.wpr);
            // The far end's offset in the particle index. Bits of springs whose far end is off
            // the grid are always clear, so every bit set has both ends on it.
            let step = dj * nx as isize + di;
            let row = |j: usize| -> Vec<(usize, usize)> {
                let mut cut = Vec::new();
                for (w, &word) in fam.alive[j * wpr..(j + 1) * wpr].iter().enumerate() {
                    let mut bits = word;
                    while bits != 0 {
                        let b = bits.trailing_zeros() as usize;
                        bits &= bits - 1;
                        let i = w * 64 + b;
                        let p = j * nx + i;
                        let q = (p as isize + step) as usize;
                        let d = [x[0][q] - x[0][p], x[1][q] - x[1][p], x[2][q] - x[2][p]];
                        if law.tears(spring::length(d), rest, limit) {
                            cut.push((fi, p));
                        }
                    }
                }
                cut
            };
            if parallel(self.len()) {
                let rows: Vec<Vec<(usize, usize)>> = (0..ny).into_par_iter().map(row).collect();
                out.extend(rows.into_iter().flatten());
            } else {
                for j in 0..ny {
                    out.extend(row(j));
                }
            }
        }
        out
    }

    /// Tearing, step two: removes the marked springs (see [`Net::over_limit`]). Returns how
    /// many were live.
    pub fn cut_marked(&mut self, marks: &[(usize, usize)]) -> usize {
        let mut n = 0;
        for &(f, p) in marks {
            let (i, j) = (p % self.nx, p / self.nx);
            let fam = &mut self.families[f];
            if fam.is_alive(i, j) {
                fam.cut(i, j);
                n += 1;
            }
        }
        n
    }
}

#[cfg(test)]
mod tests;
