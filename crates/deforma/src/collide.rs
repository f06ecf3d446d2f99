//! Self-collision of the net (`net.self_collision`, `net.thickness`): a spatial hash that finds
//! the close pairs of particles ([`SpatialHash`]), and [`SelfCollision`], a force term (a
//! push-only penalty spring between each pair closer than the thickness) with a projection
//! stage that [`crate::goal::GoalSim::step`] runs after each sub-step.
//!
//! Pairs are the particles not joined by a spring of any layout at rest: not in each other's
//! 8-neighbourhood on the grid, nor two apart along a grid axis (the bend neighbours), so the
//! rule is the same whatever `net.layout` is ([`neighbours`]).
//!
//! # The pair list
//! The hash (cell size = the search radius `thickness + 2 margin`, Ten Minute Physics' dense
//! hash: a table of `2n` cells filled by a counting sort) lists every pair closer than the
//! search radius. The list is kept while no particle has moved more than `margin` from where
//! it was when the list was made: a pair not in the list was at least `thickness + 2 margin`
//! apart then, so it is still at least `thickness` apart. [`SelfCollision::refresh`] checks
//! the displacements and rebuilds the list when one is exceeded.
//!
//! # The projection
//! A penalty spring alone cannot guarantee a distance (a fast particle goes through it in one
//! step), so after each sub-step [`SelfCollision::project`] moves each pair closer than the
//! thickness apart along the line between them, in proportion to their inverse masses, until
//! they are at the thickness, and removes the velocity with which they approach each other
//! (an inelastic contact, as in Ten Minute Physics' cloth self-collision). The pairs are
//! visited in list order (sorted), a few Gauss–Seidel sweeps until every pair is within 0.2 %
//! of the thickness: the result does not depend on the thread count.

use crate::term::{ForceTerm, PointBlocks, Row};
use crate::Vec3s;

/// Whether grid nodes `p` and `q` of a net `nx` wide are joined by a spring of some layout at
/// rest: the 8-neighbourhood, and two apart along i or j.
#[inline]
#[must_use]
pub fn neighbours(p: usize, q: usize, nx: usize) -> bool {
    let (ip, jp) = ((p % nx) as isize, (p / nx) as isize);
    let (iq, jq) = ((q % nx) as isize, (q / nx) as isize);
    let (di, dj) = ((ip - iq).abs(), (jp - jq).abs());
    (di <= 1 && dj <= 1) || (di == 2 && dj == 0) || (di == 0 && dj == 2)
}

/// The smallest rest distance between two non-neighbouring nodes of a grid spaced `[sx, sy]`
/// (offsets (2, 1), (1, 2), (3, 0) and (0, 3)): the thickness must stay below it, or the net
/// at rest would already be in contact with itself.
#[must_use]
pub fn closest_non_neighbours(spacing: [f64; 2]) -> f64 {
    let [sx, sy] = spacing;
    [(2.0 * sx).hypot(sy), sx.hypot(2.0 * sy), 3.0 * sx, 3.0 * sy]
        .into_iter()
        .fold(f64::INFINITY, f64::min)
}

/// A dense spatial hash of points (Ten Minute Physics, "spatial hashing"): cells of a given
/// size hashed into a table of twice as many slots as points, filled by a counting sort.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SpatialHash {
    start: Vec<u32>,
    entries: Vec<u32>,
    cell: Vec<[i64; 3]>,
}

impl SpatialHash {
    #[inline]
    fn slot(c: [i64; 3], size: usize) -> usize {
        let h = (c[0].wrapping_mul(92_837_111))
            ^ (c[1].wrapping_mul(689_287_499))
            ^ (c[2].wrapping_mul(283_923_481));
        (h.unsigned_abs() % size as u64) as usize
    }

    /// Every pair `(p, q)`, `p < q`, of the points `x` closer than `radius` (strictly) for
    /// which `skip(p, q)` is false, sorted, written to `out` (cleared first). A non-finite
    /// point is put in the cell of the origin: it is then far from every finite point, and
    /// a non-finite distance is never below the radius.
    pub fn pairs_within(
        &mut self,
        x: [&[f64]; 3],
        radius: f64,
        skip: impl Fn(usize, usize) -> bool,
        out: &mut Vec<(u32, u32)>,
    ) {
        out.clear();
        let n = x[0].len();
        if radius.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return;
        }
        let size = table_size(n);
        let inv = 1.0 / radius;
        self.cell.clear();
        self.cell.extend((0..n).map(|p| {
            std::array::from_fn(|a| {
                let c = (x[a][p] * inv).floor();
                if c.is_finite() {
                    c as i64
                } else {
                    0
                }
            })
        }));
        self.start.clear();
        self.start.resize(size + 1, 0);
        for c in &self.cell {
            self.start[Self::slot(*c, size)] += 1;
        }
        let mut sum = 0;
        for s in self.start.iter_mut() {
            sum += *s;
            *s = sum;
        }
        self.entries.clear();
        self.entries.resize(n, 0);
        for p in (0..n).rev() {
            let s = Self::slot(self.cell[p], size);
            self.start[s] -= 1;
            self.entries[self.start[s] as usize] = p as u32;
        }
        let r2 = radius * radius;
        for p in 0..n {
            let c = self.cell[p];
            for dz in -1..=1i64 {
                for dy in -1..=1i64 {
                    for dx in -1..=1i64 {
                        let s = Self::slot(offset_cell(c, [dx, dy, dz]), size);
                        for &q in &self.entries[self.start[s] as usize..self.start[s + 1] as usize]
                        {
                            let q = q as usize;
                            if q <= p || skip(p, q) {
                                continue;
                            }
                            let d2 = (0..3).map(|a| (x[a][q] - x[a][p]).powi(2)).sum::<f64>();
                            if d2 < r2 {
                                out.push((p as u32, q as u32));
                            }
                        }
                    }
                }
            }
        }
        // Two neighbouring cells may share a slot: the same pair can be met twice.
        out.sort_unstable();
        out.dedup();
    }
}

/// The search by brute force: every pair closer than `radius`, sorted (the reference the
/// hash is tested against).
#[must_use]
pub fn brute_force_pairs(
    x: [&[f64]; 3],
    radius: f64,
    skip: impl Fn(usize, usize) -> bool,
) -> Vec<(u32, u32)> {
    let n = x[0].len();
    let mut out = Vec::new();
    for p in 0..n {
        for q in p + 1..n {
            let d2 = (0..3).map(|a| (x[a][q] - x[a][p]).powi(2)).sum::<f64>();
            if d2 < radius * radius && !skip(p, q) {
                out.push((p as u32, q as u32));
            }
        }
    }
    out
}

/// Self-collision of a net `nx` wide: the penalty term and the projection (see the module
/// documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct SelfCollision {
    /// The distance non-neighbouring particles keep, units.
    pub thickness: f64,
    /// Stiffness of the penalty spring, force per unit of overlap.
    pub stiffness: f64,
    nx: usize,
    n: usize,
    /// How far a particle may move before the pair list is rebuilt, units.
    margin: f64,
    /// The pairs closer than `thickness + 2 margin` when the list was made.
    pairs: Vec<(u32, u32)>,
    /// Where the particles were then (`None`: no list yet).
    at_build: Option<Vec<[f64; 3]>>,
    /// Times the list was rebuilt.
    rebuilds: u64,
    hash: SpatialHash,
    /// Each particle's penalty force at the last [`ForceTerm::prepare`].
    prepared: Vec<[f64; 3]>,
}

/// Gauss–Seidel sweeps of the projection at most.
pub const PROJECTION_SWEEPS: usize = 50;

impl SelfCollision {
    /// Self-collision of the `n` particles of a net `nx` wide, keeping them `thickness`
    /// apart with penalty springs of `stiffness`.
    #[must_use]
    pub fn new(thickness: f64, stiffness: f64, nx: usize, n: usize) -> SelfCollision {
        SelfCollision {
            thickness,
            stiffness,
            nx,
            n,
            margin: 0.5 * thickness,
            pairs: Vec::new(),
            at_build: None,
            rebuilds: 0,
            hash: SpatialHash::default(),
            prepared: Vec::new(),
        }
    }

    /// Sets the thickness (a live edit): the margin follows and the list is rebuilt at the next
    /// [`SelfCollision::refresh`].
    pub fn set_thickness(&mut self, thickness: f64) {
        self.thickness = thickness;
        self.margin = 0.5 * thickness;
        self.at_build = None;
    }

    /// The pairs of the present list (closer than `thickness + 2 margin` when it was made).
    #[must_use]
    pub fn pairs(&self) -> &[(u32, u32)] {
        &self.pairs
    }

    /// How many times the pair list has been built.
    #[must_use]
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// The search radius of the hash: `thickness + 2 margin`.
    #[must_use]
    pub fn search_radius(&self) -> f64 {
        self.thickness + 2.0 * self.margin
    }

    /// Rebuilds the pair list if some particle has moved more than the margin since it was
    /// made (or there is none yet). Returns whether it was rebuilt.
    pub fn refresh(&mut self, x: &Vec3s) -> bool {
        let n = self.n;
        if let Some(at) = &self.at_build {
            let m2 = self.margin * self.margin;
            let moved = (0..n).any(|p| {
                let d2 = (0..3).map(|a| (x[a][p] - at[p][a]).powi(2)).sum::<f64>();
                // A NaN is "moved": the watch stops the run, the list is never trusted.
                d2.is_nan() || d2 > m2
            });
            if !moved {
                return false;
            }
        }
        let nx = self.nx;
        let radius = self.search_radius();
        let xs: [&[f64]; 3] = std::array::from_fn(|a| &x[a][..n]);
        let mut pairs = std::mem::take(&mut self.pairs);
        self.hash
            .pairs_within(xs, radius, |p, q| neighbours(p, q, nx), &mut pairs);
        self.pairs = pairs;
        let mut at = self.at_build.take().unwrap_or_default();
        at.clear();
        at.extend((0..n).map(|p| [x[0][p], x[1][p], x[2][p]]));
        self.at_build = Some(at);
        self.rebuilds += 1;
        true
    }

    /// The penalty force on `q` from `p` (the opposite on `p`), and the overlap, when the two
    /// are closer than the thickness.
    #[inline]
    fn pair_force(&self, xp: [f64; 3], xq: [f64; 3]) -> Option<([f64; 3], f64)> {
        let d: [f64; 3] = std::array::from_fn(|a| xq[a] - xp[a]);
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if l.is_nan() || l >= self.thickness || l == 0.0 {
            return None;
        }
        let s = self.stiffness * (self.thickness - l) / l;
        Some(([d[0] * s, d[1] * s, d[2] * s], self.thickness - l))
    }

    /// Calls `add(p, f)` with the penalty force on each particle of each pair in contact.
    fn each_force(&self, x: &Vec3s, mut add: impl FnMut(usize, [f64; 3])) {
        for &(p, q) in &self.pairs {
            let (p, q) = (p as usize, q as usize);
            let xp = [x[0][p], x[1][p], x[2][p]];
            let xq = [x[0][q], x[1][q], x[2][q]];
            if let Some((f, _)) = self.pair_force(xp, xq) {
                add(q, f);
                add(p, [-f[0], -f[1], -f[2]]);
            }
        }
    }

    /// The projection stage (see the module documentation) at the end of a sub-step:
    /// separates the pairs closer than the thickness and removes their approach velocity.
    /// Particles of inverse mass 0 (pinned) do not move. Returns the pairs it separated in its
    /// first sweep (those in contact).
    pub fn project(&mut self, x: &mut Vec3s, v: &mut Vec3s, inv_mass: &[f64]) -> usize {
        self.refresh(x);
        let t = self.thickness;
        let mut touching = 0;
        for sweep in 0..PROJECTION_SWEEPS {
            let mut worst = 0.0f64;
            for &(p, q) in &self.pairs {
                let (p, q) = (p as usize, q as usize);
                let (wp, wq) = (inv_mass[p], inv_mass[q]);
                let w = wp + wq;
                if w == 0.0 {
                    continue;
                }
                let d: [f64; 3] = std::array::from_fn(|a| x[a][q] - x[a][p]);
                let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if l.is_nan() || l >= t {
                    continue;
                }
                // On top of each other: part them across the net's rest plane.
                let (u, gap) = if l == 0.0 {
                    ([0.0, 0.0, 1.0], t)
                } else {
                    ([d[0] / l, d[1] / l, d[2] / l], t - l)
                };
                worst = worst.max(gap);
                if sweep == 0 {
                    touching += 1;
                }
                let c = gap / w;
                let vn: f64 = (0..3).map(|a| (v[a][q] - v[a][p]) * u[a]).sum();
                let dv = (vn / w).min(0.0); // only an approach is removed
                for a in 0..3 {
                    x[a][p] -= wp * c * u[a];
                    x[a][q] += wq * c * u[a];
                    v[a][p] += wp * dv * u[a];
                    v[a][q] -= wq * dv * u[a];
                }
            }
            if worst <= 0.002 * t {
                break;
            }
        }
        touching
    }

    /// The smallest distance between two non-neighbouring particles of the list (∞ if none).
    #[must_use]
    pub fn closest(&self, x: &Vec3s) -> f64 {
        self.pairs
            .iter()
            .map(|&(p, q)| {
                let (p, q) = (p as usize, q as usize);
                (0..3)
                    .map(|a| (x[a][q] - x[a][p]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .fold(f64::INFINITY, f64::min)
    }
}

impl ForceTerm for SelfCollision {
    fn acceleration(&self) -> [f64; 3] {
        [0.0; 3]
    }

    fn add_forces(&self, x: &Vec3s, _: &Vec3s, _: usize, f: &mut Vec3s) -> usize {
        self.each_force(x, |p, s| {
            for a in 0..3 {
                f[a][p] += s[a];
            }
        });
        0
    }

    fn add_row(&self, row: &Row<'_>, acc: [&mut [f64]; 3], _: &mut [f64; 3]) -> usize {
        if self.prepared.is_empty() {
            return 0;
        }
        let [ax, ay, az] = acc;
        let len = ax.len();
        for (i, f) in self.prepared[row.p0..row.p0 + len].iter().enumerate() {
            ax[i] += f[0];
            ay[i] += f[1];
            az[i] += f[2];
        }
        0
    }

    /// Only before the first sweep has prepared its forces.
    fn idle_on(&self, _: [&[f64]; 3], _: [f64; 3]) -> bool {
        self.prepared.is_empty()
    }

    /// None: a pair's block joins two particles of the net, which [`PointBlocks`] (blocks to
    /// the ball and to fixed points) cannot hold, and a block to a fixed point would hold the
    /// pair in place instead of apart. Implicit Euler takes the penalty explicitly; the
    /// projection keeps the distance whatever the step.
    fn add_blocks(&self, _: &Vec3s, _: usize, _: f64, _: &mut PointBlocks) {}

    /// The penalty springs' elastic energy, ½ k (thickness − l)² per pair in contact.
    fn energy(&self, x: &Vec3s, _: usize) -> f64 {
        let mut e = 0.0;
        for &(p, q) in &self.pairs {
            let (p, q) = (p as usize, q as usize);
            if let Some((_, o)) =
                self.pair_force([x[0][p], x[1][p], x[2][p]], [x[0][q], x[1][q], x[2][q]])
            {
                e += 0.5 * self.stiffness * o * o;
            }
        }
        e
    }

    /// A particle kept the thickness from its others touches at most 12 of them (the kissing
    /// number), each a spring of `stiffness`: Gershgorin's row `2 · 12 k / m`.
    fn rates(&self, m: f64) -> (f64, f64) {
        (24.0 * self.stiffness / m, 0.0)
    }

    fn add_ball(&self, _: &Vec3s, _: &Vec3s, _: usize, _: &mut [f64; 3]) {}

    fn prepare(&mut self, x: &Vec3s, _: &Vec3s) {
        let mut out = std::mem::take(&mut self.prepared);
        out.clear();
        out.resize(self.n, [0.0; 3]);
        self.each_force(x, |p, s| {
            for a in 0..3 {
                out[p][a] += s[a];
            }
        });
        self.prepared = out;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbours_are_the_springs_of_every_layout() {
        let nx = 10;
        let p = 5 * nx + 5;
        let yes = [
            (1, 0),
            (0, 1),
            (1, 1),
            (1, -1),
            (2, 0),
            (0, 2),
            (-2, 0),
            (0, -2),
        ];
        for (di, dj) in yes {
            let q = ((5 + dj) * nx as isize + 5 + di) as usize;
            assert!(neighbours(p, q, nx), "({di}, {dj})");
        }
        for (di, dj) in [(2, 1), (1, 2), (3, 0), (0, 3), (2, 2), (-2, 1)] {
            let q = ((5 + dj) * nx as isize + 5 + di) as usize;
            assert!(!neighbours(p, q, nx), "({di}, {dj})");
        }
        assert_eq!(closest_non_neighbours([40.0, 20.0]), 40f64.hypot(40.0));
        assert_eq!(closest_non_neighbours([10.0, 10.0]), 20f64.hypot(10.0));
    }

    #[test]
    fn a_pair_in_contact_is_pushed_apart_and_stores_its_overlap() {
        let mut c = SelfCollision::new(2.0, 50.0, 10, 30);
        let mut x = Vec3s::zeros(30);
        // Particles 0 and 25 (i 5, j 2: not neighbours), 1.5 apart along z.
        x[0][25] = 0.0;
        x[2][25] = 1.5;
        for p in 1..30 {
            if p != 25 {
                x[0][p] = 100.0 * p as f64;
            }
        }
        c.refresh(&x);
        assert_eq!(c.pairs(), &[(0, 25)]);
        let v = Vec3s::zeros(30);
        let mut f = Vec3s::zeros(30);
        c.add_forces(&x, &v, 30, &mut f);
        assert_eq!((f[2][25], f[2][0]), (25.0, -25.0));
        assert!((c.energy(&x, 30) - 0.5 * 50.0 * 0.25).abs() < 1e-12);
        let mut v = v;
        v[2][25] = -3.0;
        let inv = vec![1.0; 30];
        assert_eq!(c.project(&mut x, &mut v, &inv), 1);
        assert!((x[2][25] - x[2][0] - 2.0).abs() < 1e-12);
        // The approach is removed, shared by the equal masses; momentum is kept.
        assert!((v[2][25] + 1.5).abs() < 1e-12 && (v[2][0] + 1.5).abs() < 1e-12);
    }
}

/// The hash's table: twice as many slots as points (fewer shared slots; any size finds the
/// same pairs, every candidate being checked by its distance).
fn table_size(n: usize) -> usize {
    2 * n
}

/// Cell `c` moved by `d` (the search visits d over −1..=1 on each axis, so c − d would visit
/// the same 27 cells).
fn offset_cell(c: [i64; 3], d: [i64; 3]) -> [i64; 3] {
    [c[0] + d[0], c[1] + d[1], c[2] + d[2]]
}

#[cfg(test)]
#[path = "collide_tests.rs"]
mod pair_tests;
