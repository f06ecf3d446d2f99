//! The surface a sea presents to its ball and to point queries ([`Surface`]: the displacement,
//! velocity and tangents of the rest point (x, z) at time t), the sea that sums a list of waves
//! and a spectrum ([`Sea`]), and the height query that finds the rest point landing under a
//! given (x, z), for any surface.

use super::fft::SpectralSea;
use super::wave::{normal_from_partials, partials, sum_displacement, sum_velocity, Wave};

/// What the height query and the ball read of a sea: its displacement field as a function of
/// the rest point (x, z) and the time t.
pub trait Surface {
    /// The displacement (dx, dy, dz) of rest point (x, z) at time t.
    fn displacement(&self, x: f64, z: f64, t: f64) -> [f64; 3];
    /// Its time derivative: the water's velocity at the displaced point.
    fn velocity(&self, x: f64, z: f64, t: f64) -> [f64; 3];
    /// ∂P/∂x and ∂P/∂z of the displaced point P.
    fn partials(&self, x: f64, z: f64, t: f64) -> ([f64; 3], [f64; 3]);
    /// Σ of the amplitudes (scales the height query's tolerance).
    fn amplitude_sum(&self) -> f64;
    /// A bound on the horizontal displacement |h| (where the height query searches a fold).
    fn reach(&self) -> f64;
    /// Whether anything moves horizontally (if not, the rest point is the query point).
    fn has_horizontal(&self) -> bool;
}

impl Surface for [Wave] {
    fn displacement(&self, x: f64, z: f64, t: f64) -> [f64; 3] {
        sum_displacement(self, x, z, t)
    }
    fn velocity(&self, x: f64, z: f64, t: f64) -> [f64; 3] {
        sum_velocity(self, x, z, t)
    }
    fn partials(&self, x: f64, z: f64, t: f64) -> ([f64; 3], [f64; 3]) {
        partials(self, x, z, t)
    }
    fn amplitude_sum(&self) -> f64 {
        self.iter().map(|w| w.amplitude).sum()
    }
    fn reach(&self) -> f64 {
        self.iter()
            .map(|w| w.effective_steepness() * w.amplitude)
            .sum()
    }
    fn has_horizontal(&self) -> bool {
        self.iter()
            .any(|w| w.effective_steepness() != 0.0 && w.amplitude != 0.0)
    }
}

impl<const N: usize> Surface for [Wave; N] {
    fn displacement(&self, x: f64, z: f64, t: f64) -> [f64; 3] {
        self[..].displacement(x, z, t)
    }
    fn velocity(&self, x: f64, z: f64, t: f64) -> [f64; 3] {
        self[..].velocity(x, z, t)
    }
    fn partials(&self, x: f64, z: f64, t: f64) -> ([f64; 3], [f64; 3]) {
        self[..].partials(x, z, t)
    }
    fn amplitude_sum(&self) -> f64 {
        self[..].amplitude_sum()
    }
    fn reach(&self) -> f64 {
        self[..].reach()
    }
    fn has_horizontal(&self) -> bool {
        self[..].has_horizontal()
    }
}

impl Surface for Vec<Wave> {
    fn displacement(&self, x: f64, z: f64, t: f64) -> [f64; 3] {
        self[..].displacement(x, z, t)
    }
    fn velocity(&self, x: f64, z: f64, t: f64) -> [f64; 3] {
        self[..].velocity(x, z, t)
    }
    fn partials(&self, x: f64, z: f64, t: f64) -> ([f64; 3], [f64; 3]) {
        self[..].partials(x, z, t)
    }
    fn amplitude_sum(&self) -> f64 {
        self[..].amplitude_sum()
    }
    fn reach(&self) -> f64 {
        self[..].reach()
    }
    fn has_horizontal(&self) -> bool {
        self[..].has_horizontal()
    }
}

/// A sea's whole surface: its list of waves, and its spectrum's modes when it has one (a
/// scene gives one or the other; the sum is defined for both).
#[derive(Debug, Clone, Copy)]
pub struct Sea<'a> {
    /// The waves.
    pub waves: &'a [Wave],
    /// The spectrum's realisation, if any.
    pub spectrum: Option<&'a SpectralSea>,
}

impl Surface for Sea<'_> {
    fn displacement(&self, x: f64, z: f64, t: f64) -> [f64; 3] {
        let mut d = self.waves.displacement(x, z, t);
        if let Some(s) = self.spectrum {
            let e = s.displacement(x, z, t);
            for a in 0..3 {
                d[a] += e[a];
            }
        }
        d
    }
    fn velocity(&self, x: f64, z: f64, t: f64) -> [f64; 3] {
        let mut d = self.waves.velocity(x, z, t);
        if let Some(s) = self.spectrum {
            let e = s.velocity(x, z, t);
            for a in 0..3 {
                d[a] += e[a];
            }
        }
        d
    }
    fn partials(&self, x: f64, z: f64, t: f64) -> ([f64; 3], [f64; 3]) {
        let (mut dx, mut dz) = self.waves.partials(x, z, t);
        if let Some(s) = self.spectrum {
            s.add_partials(x, z, t, &mut dx, &mut dz);
        }
        (dx, dz)
    }
    fn amplitude_sum(&self) -> f64 {
        match self.spectrum {
            Some(s) => self.waves.amplitude_sum() + s.amplitude_sum(),
            None => self.waves.amplitude_sum(),
        }
    }
    fn reach(&self) -> f64 {
        match self.spectrum {
            Some(s) => self.waves.reach() + s.reach(),
            None => self.waves.reach(),
        }
    }
    fn has_horizontal(&self) -> bool {
        self.waves.has_horizontal() || self.spectrum.is_some_and(|s| s.reach() > 0.0)
    }
}

/// Iteration cap of [`find_rest_point`].
pub const MAX_ITERATIONS: u32 = 64;

/// What [`find_rest_point`] found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestPoint {
    /// The rest point (x, z) found.
    pub rest: [f64; 2],
    /// Horizontal distance between where that rest point lands and the query's (x, z), units.
    pub residual: f64,
    /// The tolerance it was held to, units.
    pub tolerance: f64,
    /// Iterations taken.
    pub iterations: u32,
    /// Whether `residual <= tolerance`.
    pub converged: bool,
}

/// Finds the rest point p whose displaced position lands at (x, z) at time t: solves
/// p + h(p) = (x, z), h the summed horizontal displacement (only Gerstner waves have one), by
/// Newton's method on the analytic 2 × 2 Jacobian I + ∂h/∂p, with step halving, falling back to
/// the fixed-point step p ← (x, z) − h(p) where the Jacobian is singular. It stops when the
/// residual |p + h(p) − (x, z)| is within `1e-11 · (1 + max(|x|, |z|) + Σ A_i)` units (a few hundred times the rounding
/// error of the residual itself), or after
/// [`MAX_ITERATIONS`] iterations.
///
/// When it converges: let K = Σ Q_i A_i W_i ([`super::wave::steepness_sum`]). Each wave's ∂h/∂p is
/// −Q A W sin θ D̂ D̂ᵀ, of norm at most Q A W, so h is K-Lipschitz. If K < 1 the map
/// p ↦ (x, z) − h(p) is a contraction: the rest point exists, is unique, and the fixed-point
/// iteration alone converges from any start at rate K, while the Jacobian's eigenvalues stay
/// ≥ 1 − K > 0, so every Newton step is defined and the iteration converges quadratically near
/// the solution (typically in 3–6 iterations). This covers a single Gerstner wave of any
/// steepness in [0, 1] with A W < 1 (the report's seas: A W ≤ 0.63) and the presets, which
/// keep K ≤ `sea.steepness` ≤ 1. At K = 1 a single wave's crest is a cusp where the Jacobian
/// is singular; the iteration still converges there, more slowly. If K > 1 the surface may
/// fold over itself and several rest points may land on (x, z). If the iteration from (x, z)
/// fails there, it is restarted from a 9 × 9 grid of points over the square of half-side
/// Σ Q_i A_i about (x, z) (where every solution lies, since |h| ≤ Σ Q_i A_i) and the highest
/// of the rest points found is returned (the sheet seen from above; of equally high ones, the
/// first found, the starts taken row by row from (x − reach, z − reach), z fastest);
/// `converged` says whether any was found. If none was, the unconverged result of least
/// residual is returned (again the first of equals, the query's own start first).
pub fn find_rest_point<S: Surface + ?Sized>(waves: &S, x: f64, z: f64, t: f64) -> RestPoint {
    let amp: f64 = waves.amplitude_sum();
    let tolerance = 1e-11 * (1.0 + x.abs().max(z.abs()) + amp);
    if !waves.has_horizontal() {
        return RestPoint {
            rest: [x, z],
            residual: 0.0,
            tolerance,
            iterations: 0,
            converged: true,
        };
    }
    let first = newton(waves, x, z, t, [x, z], tolerance);
    if first.converged {
        return first;
    }
    // A fold (K > 1): the solution lies within Σ Q_i A_i of (x, z); search that square from a
    // grid of starts and keep the highest sheet found (the one seen from above).
    let reach: f64 = waves.reach();
    let mut best = first;
    let mut best_height = f64::NEG_INFINITY;
    let mut iterations = first.iterations;
    const GRID: usize = 9;
    for a in 0..GRID {
        for b in 0..GRID {
            let u = |i: usize| 2.0 * i as f64 / (GRID - 1) as f64 - 1.0;
            let start = [x + reach * u(a), z + reach * u(b)];
            let r = newton(waves, x, z, t, start, tolerance);
            iterations += r.iterations;
            // best_height stays −∞ until a start converges, and a converged residual
            // (≤ tolerance) is below every unconverged one: so the first converged start
            // replaces an unconverged best, and no unconverged start replaces a converged one.
            if r.converged {
                let h = waves.displacement(r.rest[0], r.rest[1], t)[1];
                if h > best_height {
                    best = r;
                    best_height = h;
                }
            } else if r.residual < best.residual {
                best = r;
            }
        }
    }
    RestPoint { iterations, ..best }
}

/// Newton's method with step halving from `start` (see [`find_rest_point`]).
fn newton<S: Surface + ?Sized>(
    waves: &S,
    x: f64,
    z: f64,
    t: f64,
    start: [f64; 2],
    tolerance: f64,
) -> RestPoint {
    let residual_at = |p: [f64; 2]| -> [f64; 2] {
        let d = waves.displacement(p[0], p[1], t);
        [p[0] + d[0] - x, p[1] + d[2] - z]
    };
    let norm = |r: [f64; 2]| r[0].hypot(r[1]);
    let mut p = start;
    let mut r = residual_at(p);
    let mut rn = norm(r);
    let mut iterations = 0;
    while rn > tolerance && iterations < MAX_ITERATIONS {
        iterations += 1;
        let (dx, dz) = waves.partials(p[0], p[1], t);
        // J = [[∂Px/∂x, ∂Px/∂z], [∂Pz/∂x, ∂Pz/∂z]]
        let (j00, j01, j10, j11) = (dx[0], dz[0], dx[2], dz[2]);
        let det = j00 * j11 - j01 * j10;
        let mut step = if det.abs() > 1e-12 {
            [
                -(j11 * r[0] - j01 * r[1]) / det,
                -(-j10 * r[0] + j00 * r[1]) / det,
            ]
        } else {
            [-r[0], -r[1]]
        };
        let mut accepted = false;
        for _ in 0..12 {
            let q = [p[0] + step[0], p[1] + step[1]];
            let rq = residual_at(q);
            let qn = norm(rq);
            if qn < rn {
                p = q;
                r = rq;
                rn = qn;
                accepted = true;
                break;
            }
            step = [step[0] * 0.5, step[1] * 0.5];
        }
        if !accepted {
            // Newton found no descent: the plain fixed-point step.
            p = [p[0] - r[0], p[1] - r[1]];
            r = residual_at(p);
            rn = norm(r);
        }
    }
    RestPoint {
        rest: p,
        residual: rn,
        tolerance,
        iterations,
        converged: rn <= tolerance,
    }
}

/// The displaced surface above (x, z) at time t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceSample {
    /// The rest point that lands there, and how well it was found.
    pub rest: RestPoint,
    /// The displaced point of that rest point: (≈ x, height, ≈ z).
    pub point: [f64; 3],
    /// The unit normal of the displaced surface there.
    pub normal: [f64; 3],
    /// The velocity of the water at that surface point, units/s.
    pub velocity: [f64; 3],
}

/// The surface above (x, z) at time t: the rest point that lands there ([`find_rest_point`]),
/// its displaced point, the analytic normal and the water's velocity.
pub fn sample_surface<S: Surface + ?Sized>(waves: &S, x: f64, z: f64, t: f64) -> SurfaceSample {
    let rest = find_rest_point(waves, x, z, t);
    let [px, pz] = rest.rest;
    let d = waves.displacement(px, pz, t);
    let (dx, dz) = waves.partials(px, pz, t);
    SurfaceSample {
        rest,
        point: [px + d[0], d[1], pz + d[2]],
        normal: normal_from_partials(dx, dz),
        velocity: waves.velocity(px, pz, t),
    }
}

/// The height of the displaced surface above (x, z) at time t (the height of the rest point
/// that lands there, not the height evaluated at (x, z)).
pub fn surface_height<S: Surface + ?Sized>(waves: &S, x: f64, z: f64, t: f64) -> f64 {
    let rest = find_rest_point(waves, x, z, t);
    waves.displacement(rest.rest[0], rest.rest[1], t)[1]
}

#[cfg(test)]
#[path = "surface_tests.rs"]
mod query_tests;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::waves::{Spectrum, SpectrumKind};

    fn waves() -> [Wave; 3] {
        [
            Wave::directional(30.0, 700.0, 200.0, [1.0, 2.0]),
            Wave::radial(20.0, 300.0, -150.0, [400.0, -250.0]),
            Wave::gerstner(50.0, 900.0, 350.0, [-1.0, 0.5], 0.8),
        ]
    }

    /// A list of waves as a slice, an array, a `Vec` or a `Sea` without a spectrum is one
    /// surface: the sums of the waves' displacement, velocity and tangents, Σ A, Σ Q A, and
    /// horizontal motion only from a Gerstner wave with Q ≠ 0 and A ≠ 0.
    #[test]
    fn every_form_of_a_wave_list_is_the_same_surface() {
        let list = waves();
        let v = list.to_vec();
        let sea = Sea {
            waves: &list,
            spectrum: None,
        };
        fn check<S: Surface + ?Sized>(s: &S, list: &[Wave]) {
            let (x, z, t) = (123.0, -45.0, 2.5);
            assert_eq!(s.displacement(x, z, t), sum_displacement(list, x, z, t));
            assert_eq!(s.velocity(x, z, t), sum_velocity(list, x, z, t));
            assert_eq!(s.partials(x, z, t), partials(list, x, z, t));
            assert_eq!(s.amplitude_sum(), 100.0);
            assert_eq!(s.reach(), 0.8 * 50.0);
            assert!(s.has_horizontal());
        }
        check(&list[..], &list);
        check(&list, &list);
        check(&v, &list);
        check(&sea, &list);
        // The three kinds give three different answers (so each is summed, none dropped).
        let d = sum_displacement(&list, 123.0, -45.0, 2.5);
        assert!(list.iter().all(|w| {
            let one = sum_displacement(std::slice::from_ref(w), 123.0, -45.0, 2.5);
            one != d && one != [0.0; 3]
        }));
        let flat = [
            Wave::directional(30.0, 700.0, 200.0, [1.0, 2.0]),
            Wave::gerstner(0.0, 900.0, 350.0, [-1.0, 0.5], 0.8),
            Wave::gerstner(50.0, 900.0, 350.0, [-1.0, 0.5], 0.0),
        ];
        let fv = flat.to_vec();
        let fsea = Sea {
            waves: &flat,
            spectrum: None,
        };
        fn still<S: Surface + ?Sized>(s: &S) {
            assert!(!s.has_horizontal());
            assert_eq!(s.reach(), 0.0);
        }
        still(&flat[..]);
        still(&flat);
        still(&fv);
        still(&fsea);
    }

    /// A sea with a spectrum adds the spectrum's displacement, velocity, tangents, amplitude
    /// and reach to its waves'; it moves horizontally when either does.
    #[test]
    fn a_sea_adds_its_spectrum() {
        let spectrum = Spectrum::new(
            SpectrumKind::Jonswap,
            981.0,
            1000.0,
            [1.0, 0.0],
            1e7,
            None,
            10.0,
        );
        let s = SpectralSea::new(spectrum, [16, 16], [4000.0, 4000.0], 0.7, 3);
        let list = waves();
        let (x, z, t) = (10.0, 20.0, 1.5);
        let sea = Sea {
            waves: &list,
            spectrum: Some(&s),
        };
        let (w, e) = (sum_displacement(&list, x, z, t), s.displacement(x, z, t));
        assert_eq!(
            sea.displacement(x, z, t),
            std::array::from_fn(|a| w[a] + e[a])
        );
        let (w, e) = (sum_velocity(&list, x, z, t), s.velocity(x, z, t));
        assert_eq!(sea.velocity(x, z, t), std::array::from_fn(|a| w[a] + e[a]));
        let (mut dx, mut dz) = partials(&list, x, z, t);
        s.add_partials(x, z, t, &mut dx, &mut dz);
        assert_eq!(sea.partials(x, z, t), (dx, dz));
        assert_eq!(sea.amplitude_sum(), 100.0 + s.amplitude_sum());
        assert_eq!(sea.reach(), 40.0 + s.reach());
        assert!(s.reach() > 0.0 && s.amplitude_sum() > 0.0);
        // No waves that move sideways: the spectrum's choppiness alone moves it, and a
        // spectrum without choppiness does not.
        let still = [Wave::directional(30.0, 700.0, 200.0, [1.0, 2.0])];
        let with = |s| Sea {
            waves: &still,
            spectrum: Some(s),
        };
        assert!(with(&s).has_horizontal());
        let calm = SpectralSea::new(spectrum, [16, 16], [4000.0, 4000.0], 0.0, 3);
        assert!(!with(&calm).has_horizontal());
    }
}
