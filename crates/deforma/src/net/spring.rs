//! The spring law, once: force (with relative or axial damping), elastic tension and the tear
//! test, elastic energy, implicit Euler's Jacobian block, and the load front ends colour by.
//!
//! For a spring a→b with d = x_b − x_a, l = |d|, u = d/l, rest length L, stiffness k and
//! damping kd, the force on a is
//!
//! ```text
//! relative:  k (l − L) u + kd (v_b − v_a)
//! axial:     k (l − L) u + kd ((v_b − v_a)·u) u
//! ```
//!
//! and its negative on b. The loops that apply it to whole rows (the gather kernel in
//! `net/mod.rs`, the fused sweep's portable loop in `net/fused.rs`) call [`SpringLaw::force`];
//! the fused sweep's AVX-512 loop (`net/avx512.rs`) computes the same expression eight f64
//! springs at a time (1/l by a refined reciprocal square root instead of a division: within
//! 3e-16 of it) or sixteen f32 springs (the exact square root and division: the same bits),
//! pinned to it by `net/avx512_tests.rs` and the fused-step test
//! (`fused_step_matches_the_reference_and_is_independent_of_bands`).

use super::real::Real;
use super::DampingMode;

/// The length of a spring's vector d, as the tear test and the energy measure it.
#[inline(always)]
#[must_use]
pub fn length(d: [f64; 3]) -> f64 {
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

/// The parameters every spring of a net shares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringLaw {
    /// Stiffness k.
    pub stiffness: f64,
    /// Damping kd.
    pub damping: f64,
    /// How the damping acts.
    pub mode: DampingMode,
}

impl SpringLaw {
    /// The force on end a of a spring of rest length `rest` with d = x_b − x_a and
    /// dv = v_b − v_a, scaled by `alive` (1 for a whole spring, 0 for a broken one, so row
    /// loops stay branch-free). Written with fused multiply-adds where the target has them.
    #[inline(always)]
    #[must_use]
    pub fn force(&self, d: [f64; 3], dv: [f64; 3], rest: f64, alive: f64) -> [f64; 3] {
        self.force_in(d, dv, rest, alive)
    }

    /// [`SpringLaw::force`] computed in the float type `R` (`sim.precision`): the law's
    /// parameters rounded to `R`, every operation in `R`. For `f64` it is `force` itself.
    #[inline(always)]
    #[must_use]
    pub fn force_in<R: Real>(&self, d: [R; 3], dv: [R; 3], rest: R, alive: R) -> [R; 3] {
        let (k, kd) = (R::of(self.stiffness), R::of(self.damping));
        let fma = R::fma;
        let [dx, dy, dz] = d;
        let l2 = fma(dx, dx, fma(dy, dy, dz * dz));
        let l = l2.sqrt();
        let inv_l = if l > R::ZERO { R::ONE / l } else { R::ZERO };
        // k (l − L) / l = k − k L / l
        let e = fma(-(k * rest), inv_l, k) * alive;
        let [dvx, dvy, dvz] = dv;
        match self.mode {
            DampingMode::Axial => {
                let c = kd * alive * fma(dvx, dx, fma(dvy, dy, dvz * dz)) * inv_l * inv_l;
                [(e + c) * dx, (e + c) * dy, (e + c) * dz]
            }
            DampingMode::Relative => {
                let kdm = kd * alive;
                [
                    fma(e, dx, kdm * dvx),
                    fma(e, dy, kdm * dvy),
                    fma(e, dz, kdm * dvz),
                ]
            }
        }
    }

    /// The same law as [`SpringLaw::force`] for a whole spring, evaluated as `k (l − L) / l`
    /// with plain multiplies: exactly zero for a spring at its rest length, where the fused
    /// form `k − k L / l` leaves a residual of a few ulps. The gather kernel (explicit Euler,
    /// RK4, implicit Euler's right-hand side) uses this one, so a net at rest stays exactly at
    /// rest under those integrators (explicit Euler at high damping amplifies any residual);
    /// the fused sweep keeps the one-rounding form its vector lanes share. The two agree to
    /// rounding (this module's tests).
    #[inline(always)]
    #[must_use]
    pub fn force_exact_at_rest(&self, d: [f64; 3], dv: [f64; 3], rest: f64) -> [f64; 3] {
        let (k, kd) = (self.stiffness, self.damping);
        let [dx, dy, dz] = d;
        let l = length(d);
        let inv_l = if l > 0.0 { 1.0 / l } else { 0.0 };
        let e = k * (l - rest) * inv_l;
        let [dvx, dvy, dvz] = dv;
        match self.mode {
            DampingMode::Axial => {
                let c = kd * (dvx * dx + dvy * dy + dvz * dz) * inv_l * inv_l;
                [(e + c) * dx, (e + c) * dy, (e + c) * dz]
            }
            DampingMode::Relative => [e * dx + kd * dvx, e * dy + kd * dvy, e * dz + kd * dvz],
        }
    }

    /// The elastic tension k (l − L) of a spring of length `l` (negative when compressed).
    #[inline(always)]
    #[must_use]
    pub fn tension(&self, l: f64, rest: f64) -> f64 {
        self.stiffness * (l - rest)
    }

    /// Whether a spring of length `l` tears: its elastic tension exceeds `limit`
    /// (`net.break_force`; `inf` never does).
    #[inline(always)]
    #[must_use]
    pub fn tears(&self, l: f64, rest: f64, limit: f64) -> bool {
        self.tension(l, rest) > limit
    }

    /// The l² above which a spring's elastic tension may exceed `limit`:
    /// k (l − L) > limit ⇔ l² > (L + limit/k)² (for k > 0), a little loose so rounding never
    /// hides a spring that [`SpringLaw::tears`] would break. Infinite when nothing can tear.
    #[must_use]
    pub fn tear_length2(&self, rest: f64, limit: f64) -> f64 {
        let lim = rest + limit / self.stiffness;
        if self.stiffness > 0.0 && lim.is_finite() {
            lim * lim * (1.0 - 1e-9)
        } else {
            f64::INFINITY
        }
    }

    /// Elastic energy ½ k (l − L)².
    #[inline(always)]
    #[must_use]
    pub fn energy(&self, l: f64, rest: f64) -> f64 {
        0.5 * self.stiffness * (l - rest).powi(2)
    }

    /// Implicit Euler's block `h kd P + h² k S` of a spring with d = x_b − x_a, and its
    /// elastic tension, as `[ux, uy, uz, ci, cu, e]`: the block is `ci I + cu u uᵀ`, with
    /// S = t I + (1 − t) u uᵀ, t = max(0, 1 − L/l) (the definite part of the stiffness), P = I
    /// (relative damping) or u uᵀ (axial); `e = k (l − L)` ([`SpringLaw::tension`]), so the
    /// spring's elastic force on end a is `e u` (on b, `−e u`). A spring of length 0 has no
    /// direction: its block is `ci I` only and its force 0.
    #[inline(always)]
    #[must_use]
    pub fn jacobian_block(&self, d: [f64; 3], rest: f64, h: f64) -> [f64; 6] {
        let (k, kd) = (self.stiffness, self.damping);
        let l = length(d);
        let (u, t) = if l > 0.0 {
            // One division: the direction and the stretch both from 1/l.
            let inv_l = 1.0 / l;
            (
                [d[0] * inv_l, d[1] * inv_l, d[2] * inv_l],
                (1.0 - rest * inv_l).max(0.0),
            )
        } else {
            ([0.0; 3], 0.0)
        };
        let (mut ci, mut cu) = (h * h * k * t, h * h * k * (1.0 - t));
        match self.mode {
            DampingMode::Axial => cu += h * kd,
            DampingMode::Relative => ci += h * kd,
        }
        if l == 0.0 {
            cu = 0.0;
        }
        [u[0], u[1], u[2], ci, cu, self.tension(l, rest)]
    }

    /// The load front ends colour a spring by: its elastic tension over `limit` (1 = about to
    /// tear) or, for an unbreakable net (`limit` infinite), its strain over 0.5.
    #[inline]
    #[must_use]
    pub fn load(&self, l: f64, rest: f64, limit: f64) -> f64 {
        if limit.is_finite() && limit > 0.0 {
            self.tension(l, rest) / limit
        } else {
            (l - rest) / (0.5 * rest)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_force_is_hookes_law_plus_damping() {
        let law = SpringLaw {
            stiffness: 100.0,
            damping: 5.0,
            mode: DampingMode::Relative,
        };
        // Stretched from 2 to 3 along x, ends moving apart at 1: 100 · 1 + 5 · 1 = 105 on a.
        let f = law.force([3.0, 0.0, 0.0], [1.0, 0.5, 0.0], 2.0, 1.0);
        assert!((f[0] - 105.0).abs() < 1e-12 && (f[1] - 2.5).abs() < 1e-12 && f[2] == 0.0);
        let axial = SpringLaw {
            mode: DampingMode::Axial,
            ..law
        };
        // Axial damping ignores the sideways relative velocity.
        let f = axial.force([3.0, 0.0, 0.0], [1.0, 0.5, 0.0], 2.0, 1.0);
        assert!((f[0] - 105.0).abs() < 1e-12 && f[1].abs() < 1e-12);
        assert_eq!(
            law.force([3.0, 0.0, 0.0], [1.0, 0.5, 0.0], 2.0, 0.0),
            [0.0; 3]
        );
        // The two evaluations agree to rounding, and the plain one is exact at rest.
        for mode in [DampingMode::Relative, DampingMode::Axial] {
            let law = SpringLaw { mode, ..law };
            for (d, dv) in [
                ([3.0, 0.4, -0.2], [1.0, 0.5, -2.0]),
                ([0.1, 19.7, 1e-3], [-3.0, 0.0, 7.5]),
            ] {
                let (a, b) = (
                    law.force(d, dv, 2.5, 1.0),
                    law.force_exact_at_rest(d, dv, 2.5),
                );
                for c in 0..3 {
                    assert!(
                        (a[c] - b[c]).abs() <= 1e-12 * (1.0 + a[c].abs()),
                        "{mode:?}"
                    );
                }
            }
            let rest = (0.3f64 * 0.3 + 40.0 * 40.0).sqrt();
            assert_eq!(
                law.force_exact_at_rest([0.3, 40.0, 0.0], [0.0; 3], rest),
                [0.0; 3]
            );
        }
        assert!(law.tears(4.0 + 1e-9, 2.0, 200.0) && !law.tears(4.0, 2.0, 200.0));
        assert!((law.energy(3.0, 2.0) - 50.0).abs() < 1e-12);
        assert!((law.energy(5.0, 2.0) - 450.0).abs() < 1e-12);
        assert!((law.load(3.0, 2.0, 200.0) - 0.5).abs() < 1e-12);
        assert!((law.load(3.0, 2.0, f64::INFINITY) - 1.0).abs() < 1e-12);
        // The loose l² bound never hides a tearing spring.
        let l2 = law.tear_length2(3.0, 200.0);
        assert!(
            l2 < 25.0 && l2 > 25.0 * (1.0 - 1e-8),
            "(3 + 200/100)² = 25: {l2}"
        );
    }

    #[test]
    fn the_jacobian_block_is_the_definite_part_of_the_stiffness_plus_the_damping() {
        let (k, kd, h) = (100.0, 5.0, 0.01);
        let rel = SpringLaw {
            stiffness: k,
            damping: kd,
            mode: DampingMode::Relative,
        };
        // Stretched: l = 5 (a 3-4-5 triangle), L = 4, t = 1 − L/l = 0.2.
        let b = rel.jacobian_block([3.0, 4.0, 0.0], 4.0, h);
        let t = 0.2;
        let expect = [
            0.6,
            0.8,
            0.0,
            h * h * k * t + h * kd,
            h * h * k * (1.0 - t),
            k * (5.0 - 4.0),
        ];
        for c in 0..6 {
            assert!((b[c] - expect[c]).abs() < 1e-15, "{c}: {b:?} vs {expect:?}");
        }
        // Compressed: t clamps at 0, the block is h² k u uᵀ (+ damping).
        let b = rel.jacobian_block([3.0, 4.0, 0.0], 10.0, h);
        assert!((b[3] - h * kd).abs() < 1e-15 && (b[4] - h * h * k).abs() < 1e-15);
        // ... and its tension pushes: k (5 − 10).
        assert_eq!(b[5], -500.0);
        // Out of the plane: the unit vector's every component.
        let b = rel.jacobian_block([2.0, 3.0, 6.0], 4.0, h);
        for (c, u) in [2.0 / 7.0, 3.0 / 7.0, 6.0 / 7.0].into_iter().enumerate() {
            assert!((b[c] - u).abs() < 1e-15, "{b:?}");
        }
        // Axial damping goes along u.
        let ax = SpringLaw {
            mode: DampingMode::Axial,
            ..rel
        };
        let b = ax.jacobian_block([3.0, 4.0, 0.0], 4.0, h);
        assert!((b[3] - h * h * k * t).abs() < 1e-15);
        assert!((b[4] - (h * h * k * (1.0 - t) + h * kd)).abs() < 1e-15);
        // Zero length: no direction, the isotropic part only.
        let b = rel.jacobian_block([0.0; 3], 4.0, h);
        assert_eq!(b[..5], [0.0, 0.0, 0.0, h * kd, 0.0]);
        // Its tension is k (0 − L), but with no direction its force e u is 0.
        assert_eq!(b[5], -400.0);
        // The tension and the tear test.
        assert_eq!(rel.tension(5.0, 4.0), 100.0);
        assert_eq!(rel.tension(3.0, 4.0), -100.0);
        assert!(!rel.tears(5.0, 4.0, 100.0) && rel.tears(5.0 + 1e-12, 4.0, 100.0));
        assert!(!rel.tears(1e300, 4.0, f64::INFINITY));
        assert_eq!(rel.tear_length2(4.0, f64::INFINITY), f64::INFINITY);
        let soft = SpringLaw {
            stiffness: 0.0,
            ..rel
        };
        assert_eq!(soft.tear_length2(4.0, 100.0), f64::INFINITY);
        assert_eq!(length([3.0, 4.0, 12.0]), 13.0);
        assert_eq!(
            rel.load(5.0, 4.0, 0.0),
            0.5,
            "a zero limit reads as unbreakable"
        );
        // Coincident ends: no direction, no elastic force; the damping still acts.
        for law in [rel, ax] {
            let f = law.force([0.0; 3], [1.0, 0.0, 0.0], 4.0, 1.0);
            assert!(f.iter().all(|c| c.is_finite()), "{f:?}");
            let g = law.force_exact_at_rest([0.0; 3], [1.0, 0.0, 0.0], 4.0);
            assert!(g.iter().all(|c| c.is_finite()), "{g:?}");
        }
        assert_eq!(
            rel.force([0.0; 3], [1.0, 0.0, 0.0], 4.0, 1.0),
            [kd, 0.0, 0.0]
        );
        assert_eq!(
            rel.force_exact_at_rest([0.0; 3], [1.0, 0.0, 0.0], 4.0),
            [kd, 0.0, 0.0]
        );
    }
}
