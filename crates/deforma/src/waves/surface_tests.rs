//! Tests of the height query's search (`surface.rs`): Newton's method and its safeguards, and
//! the restart from a grid of starts where the surface folds. The surfaces here are made for
//! the purpose: each lands its rest points where the test says, reports the Jacobian the test
//! says (the true one, or one that misleads the way a curved surface's does far from its
//! solution), and counts its evaluations, so every path of the search is pinned by where it
//! looks and how often. Their numbers are dyadic, so every residual is exact.

use super::*;
use std::cell::RefCell;

/// The query point used throughout (not the origin, and x ≠ z, so a start built from the wrong
/// coordinate lands elsewhere).
const X: f64 = 8.0;
const Z: f64 = -4.0;

/// A rigid shift: every rest point p lands at p + c, so the one rest point of (x, z) is
/// (x, z) − c, and the residual of the first start (x, z) is c. It reports the Jacobian `j`
/// (the true one is I) and counts its evaluations.
struct Shift {
    c: [f64; 2],
    j: [[f64; 2]; 2],
    evaluations: RefCell<u32>,
    partials: RefCell<u32>,
}

impl Shift {
    fn new(c: [f64; 2], j: [[f64; 2]; 2]) -> Self {
        Shift {
            c,
            j,
            evaluations: RefCell::new(0),
            partials: RefCell::new(0),
        }
    }
    fn counts(&self) -> (u32, u32) {
        (*self.evaluations.borrow(), *self.partials.borrow())
    }
}

impl Surface for Shift {
    fn displacement(&self, _x: f64, _z: f64, _t: f64) -> [f64; 3] {
        *self.evaluations.borrow_mut() += 1;
        [self.c[0], 0.0, self.c[1]]
    }
    fn velocity(&self, _x: f64, _z: f64, _t: f64) -> [f64; 3] {
        [0.0; 3]
    }
    fn partials(&self, _x: f64, _z: f64, _t: f64) -> ([f64; 3], [f64; 3]) {
        *self.partials.borrow_mut() += 1;
        let j = self.j;
        ([j[0][0], 0.0, j[1][0]], [j[0][1], 0.0, j[1][1]])
    }
    fn amplitude_sum(&self) -> f64 {
        0.0
    }
    fn reach(&self) -> f64 {
        1.0
    }
    fn has_horizontal(&self) -> bool {
        true
    }
}

const I: [[f64; 2]; 2] = [[1.0, 0.0], [0.0, 1.0]];

/// The query of a shift surface: it lands exactly on (x, z) − c, converged.
fn query(s: &Shift) -> RestPoint {
    let r = find_rest_point(s, X, Z, 0.0);
    assert_eq!(r.rest, [X - s.c[0], Z - s.c[1]], "{r:?}");
    assert_eq!(r.residual, 0.0);
    assert!(r.converged);
    r
}

/// With the true Jacobian, one Newton step solves a linear problem exactly: one iteration, two
/// evaluations (the start and the step), one Jacobian, no restart.
#[test]
fn newton_solves_a_linear_landing_in_one_step() {
    let s = Shift::new([0.75, -0.5], I);
    assert_eq!(query(&s).iterations, 1);
    assert_eq!(s.counts(), (2, 1));
}

/// Where the Jacobian is singular (|det| ≤ 1e-12) the step is the fixed-point step −r, which
/// here is exact: one iteration, two evaluations, at det = 0 and at det = 1e-12 exactly. Just
/// above 1e-12 the Newton step is taken instead, overshoots by 1e12, and every halving fails.
#[test]
fn a_singular_jacobian_takes_the_fixed_point_step() {
    for j in [[[1.0, 1.0], [1.0, 1.0]], [[1e-12, 0.0], [0.0, 1.0]]] {
        let s = Shift::new([0.75, -0.5], j);
        assert_eq!(query(&s).iterations, 1, "{j:?}");
        assert_eq!(s.counts(), (2, 1), "{j:?}");
    }
    let s = Shift::new([0.75, -0.5], [[2e-12, 0.0], [0.0, 1.0]]);
    query(&s);
    assert_eq!(s.counts(), (14, 1), "the Newton step, 12 halvings, then −r");
}

/// A Jacobian a quarter of the true one makes the Newton step four times too long: the step
/// is halved while it does not reduce the residual (−4r gives 3|r|, −2r gives |r|: equal, not
/// less), and −r lands. One iteration, four evaluations.
#[test]
fn an_overlong_step_is_halved_until_it_descends() {
    let s = Shift::new([0.75, -0.5], [[0.25, 0.0], [0.0, 0.25]]);
    assert_eq!(query(&s).iterations, 1);
    assert_eq!(s.counts(), (4, 1));
}

/// A Jacobian of the wrong sign points the Newton step uphill: all twelve halvings raise the
/// residual, and the iteration falls back to the fixed-point step (exact here). One iteration,
/// 1 + 12 + 1 evaluations.
#[test]
fn no_descent_falls_back_to_the_fixed_point_step() {
    let s = Shift::new([0.75, -0.5], [[-1.0, 0.0], [0.0, -1.0]]);
    assert_eq!(query(&s).iterations, 1);
    assert_eq!(s.counts(), (14, 1));
}

/// A residual equal to the tolerance is converged (no iteration); twice it is not. At the
/// origin with Σ A = 0 the tolerance is 1e-11 exactly.
#[test]
fn a_residual_at_the_tolerance_is_converged() {
    let s = Shift::new([1e-11, 0.0], I);
    let r = find_rest_point(&s, 0.0, 0.0, 0.0);
    assert_eq!(r.tolerance, 1e-11);
    assert_eq!((r.iterations, r.residual, r.converged), (0, 1e-11, true));
    assert_eq!(r.rest, [0.0, 0.0]);
    assert_eq!(s.counts(), (1, 0));
    let s = Shift::new([2e-11, 0.0], I);
    let r = find_rest_point(&s, 0.0, 0.0, 0.0);
    assert_eq!((r.iterations, r.converged), (1, true));
}

/// A folded surface made of cells: the square of half-side `reach` = 4 about (X, Z) is cut into
/// the 9 × 9 cells of unit side centred on the search's starts, and a rest point p in cell
/// (a, b) (a along x) lands at (X + ρ_ab, Z): a rest point where ρ_ab = 0, nowhere near one
/// otherwise (its residual is ρ_ab wherever the iteration moves in the cell: the surface is
/// flat there, its true Jacobian 0). Outside the square the residual is 1. `height` is each
/// cell's height. It records where it is evaluated.
struct Cells {
    rho: [[f64; 9]; 9],
    height: [[f64; 9]; 9],
    trace: RefCell<Vec<[f64; 2]>>,
}

/// ρ of a cell that is not a rest point: 2⁻²⁰ (far above the tolerance 1e-11·(1 + 8) and far
/// below a cell's side, so 64 fixed-point steps stay in their cell).
const RHO: f64 = 1.0 / (1u64 << 20) as f64;

impl Cells {
    fn new(rho: f64) -> Self {
        Cells {
            rho: [[rho; 9]; 9],
            height: [[0.0; 9]; 9],
            trace: RefCell::new(Vec::new()),
        }
    }
    fn cell(p: [f64; 2]) -> Option<(usize, usize)> {
        let a = (p[0] - (X - 4.0)).round();
        let b = (p[1] - (Z - 4.0)).round();
        ((0.0..=8.0).contains(&a) && (0.0..=8.0).contains(&b)).then_some((a as usize, b as usize))
    }
    /// The start at the centre of cell (a, b).
    fn start(a: usize, b: usize) -> [f64; 2] {
        [X - 4.0 + a as f64, Z - 4.0 + b as f64]
    }
    /// How many evaluations were exactly at the start of cell (a, b).
    fn at_start(&self, a: usize, b: usize) -> usize {
        let s = Self::start(a, b);
        self.trace.borrow().iter().filter(|&&p| p == s).count()
    }
}

impl Surface for Cells {
    fn displacement(&self, x: f64, z: f64, _t: f64) -> [f64; 3] {
        self.trace.borrow_mut().push([x, z]);
        let (rho, h) = match Self::cell([x, z]) {
            Some((a, b)) => (self.rho[a][b], self.height[a][b]),
            None => (1.0, 0.0),
        };
        [X - x + rho, h, Z - z]
    }
    fn velocity(&self, _x: f64, _z: f64, _t: f64) -> [f64; 3] {
        [0.0; 3]
    }
    fn partials(&self, _x: f64, _z: f64, _t: f64) -> ([f64; 3], [f64; 3]) {
        ([0.0; 3], [0.0; 3])
    }
    fn amplitude_sum(&self) -> f64 {
        0.0
    }
    fn reach(&self) -> f64 {
        4.0
    }
    fn has_horizontal(&self) -> bool {
        true
    }
}

/// Evaluations of one Newton run that never converges: the start, then each of the 64
/// iterations' 12 halvings (a flat cell: none descends) and its fixed-point step.
const UNCONVERGED: usize = 1 + MAX_ITERATIONS as usize * 13;

/// Where the first Newton run fails, the search restarts from each of the 9 × 9 starts
/// (x ± reach·{0, ¼, …, 1}) and keeps the highest converged rest point, the first found of
/// equally high ones; the iterations are the sum over every run.
#[test]
fn a_fold_is_searched_from_every_start_and_the_highest_sheet_kept() {
    let mut s = Cells::new(3.0 * RHO);
    s.rho[4][4] = 2.0 * RHO; // the query's own cell: the first run fails
                             // Rest points, in grid order: (1,1) low, (3,2), (3,6) and (5,0) equally highest (the
                             // first found: (3,2)), (7,7) lower.
    let sheets = [
        (1, 1, 1.0),
        (3, 2, 5.0),
        (3, 6, 5.0),
        (5, 0, 5.0),
        (7, 7, 2.0),
    ];
    for (a, b, h) in sheets {
        s.rho[a][b] = 0.0;
        s.height[a][b] = h;
    }
    s.rho[8][8] = RHO; // after them, an unconverged start of lower residual than the first's
    let r = find_rest_point(&s, X, Z, 0.0);
    assert!(r.converged, "{r:?}");
    assert_eq!(r.rest, Cells::start(3, 2), "{r:?}");
    assert_eq!(r.residual, 0.0);
    // 77 runs of 64 iterations (the first and the 76 unconverged starts); rest points: none.
    assert_eq!(r.iterations, 77 * MAX_ITERATIONS);
    // Every start looked at exactly once (a converged one once more for its height; the
    // query's own twice: as the first start and as the grid's centre).
    for a in 0..9 {
        for b in 0..9 {
            let want = if (a, b) == (4, 4) || s.rho[a][b] == 0.0 {
                2
            } else {
                1
            };
            assert_eq!(s.at_start(a, b), want, "start ({a}, {b})");
        }
    }
    assert_eq!(s.trace.borrow().len(), 77 * UNCONVERGED + 5 * 2);
}

/// Where no start converges, the result is the unconverged run of least residual (the first of
/// equals), not converged, its iterations every run's.
#[test]
fn with_no_sheet_found_the_least_residual_is_returned() {
    let mut s = Cells::new(3.0 * RHO);
    s.rho[4][4] = 2.0 * RHO;
    s.rho[0][3] = 4.0 * RHO;
    s.rho[2][6] = RHO; // the least, first in grid order
    s.rho[6][2] = RHO; // as little, later
    let r = find_rest_point(&s, X, Z, 0.0);
    assert!(!r.converged);
    assert_eq!(r.residual, RHO);
    assert_eq!(Cells::cell(r.rest), Some((2, 6)), "{r:?}");
    assert_eq!(r.iterations, 82 * MAX_ITERATIONS);
    assert_eq!(s.trace.borrow().len(), 82 * UNCONVERGED);
    // The first run's residual is kept when no start does better.
    let mut s = Cells::new(3.0 * RHO);
    s.rho[4][4] = 2.0 * RHO;
    let r = find_rest_point(&s, X, Z, 0.0);
    assert_eq!((r.residual, r.converged), (2.0 * RHO, false));
    assert_eq!(Cells::cell(r.rest), Some((4, 4)));
}
