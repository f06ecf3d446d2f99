//! The float type a goal net's fused sweep stores and computes its particles in
//! (`sim.precision`): `f64`, the default, or `f32`, half the bytes a particle and twice the
//! lanes a vector. What every precision shares is written once, generic over [`Real`]: the
//! spring law ([`super::spring::SpringLaw::force_in`]), the row kernel, both sweeps and the
//! update; `f64` instantiates them to the bits they had before the trait existed.

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

use crate::term::{ForceTerm, Row};

/// A float the fused sweep works in: `f64` or `f32`.
pub trait Real:
    Copy
    + Default
    + Debug
    + PartialOrd
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// The name `sim.precision` gives it.
    const NAME: &'static str;
    /// The nearest value of this type (exact for `f64`).
    fn of(x: f64) -> Self;
    /// As an `f64` (exact for both).
    fn wide(self) -> f64;
    /// The square root, correctly rounded.
    fn sqrt(self) -> Self;
    /// `a * b + c`, fused into one rounding where the CPU has FMA (the build's target
    /// features decide, so a binary gives the same bits at any thread count), two otherwise.
    fn fma(a: Self, b: Self, c: Self) -> Self;
    /// The kernel's pre-check bound on l² in this precision, from the exact bound `lim2`
    /// ([`super::spring::SpringLaw::tear_length2`]): loose enough that the rounding of an l²
    /// computed in this type never hides a spring over the limit (the caller then measures
    /// each flagged spring in f64). `f64`: `lim2` itself; `f32`: `lim2 (1 − 1e-5)`, against an
    /// error of at most a few units of 6e-8 in l², and at most `f32::MAX` where `lim2` is finite
    /// (an l² past f32's range is then infinite, and flagged).
    fn tear_bound(lim2: f64) -> Self;

    /// The force list's row pass ([`ForceTerm::add_row`], which reads and writes f64) on a
    /// row of this type: the row's particles `p0..p0 + x[0].len()`, their forces added into
    /// `acc`; returns the contacts. `f64` calls it directly; `f32` through `buf`, the row in
    /// f64 (the terms computed in f64 from the f32 state, then rounded once as they are added).
    #[allow(clippy::too_many_arguments)]
    fn add_row<T: ForceTerm>(
        terms: &T,
        p0: usize,
        x: [&[Self]; 3],
        v: [&[Self]; 3],
        ball: [f64; 3],
        acc: [&mut [Self]; 3],
        ball_force: &mut [f64; 3],
        buf: &mut RowBuf,
    ) -> usize;

    /// [`ForceTerm::idle_on`] for the whole net in this type: `f64` asks the terms; `f32`
    /// asks them of the positions in f64 (in `buf`), as its rows reach the terms through an
    /// f64 copy ([`Real::add_row`], which then adds only +0s).
    fn idle<T: ForceTerm>(terms: &T, x: [&[Self]; 3], ball: [f64; 3], buf: &mut RowBuf) -> bool;
}

/// A row in f64 for [`Real::add_row`] in another precision (empty for f64), kept between rows.
#[derive(Debug, Clone, Default)]
pub struct RowBuf {
    x: [Vec<f64>; 3],
    v: [Vec<f64>; 3],
    acc: [Vec<f64>; 3],
}

impl Real for f64 {
    const ZERO: f64 = 0.0;
    const ONE: f64 = 1.0;
    const NAME: &'static str = "f64";
    #[inline(always)]
    fn of(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn wide(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn fma(a: f64, b: f64, c: f64) -> f64 {
        if cfg!(target_feature = "fma") {
            a.mul_add(b, c)
        } else {
            a * b + c
        }
    }
    #[inline(always)]
    fn tear_bound(lim2: f64) -> f64 {
        lim2
    }
    #[inline(always)]
    fn add_row<T: ForceTerm>(
        terms: &T,
        p0: usize,
        x: [&[f64]; 3],
        v: [&[f64]; 3],
        ball: [f64; 3],
        acc: [&mut [f64]; 3],
        ball_force: &mut [f64; 3],
        _: &mut RowBuf,
    ) -> usize {
        terms.add_row(&Row { p0, x, v, ball }, acc, ball_force)
    }
    #[inline(always)]
    fn idle<T: ForceTerm>(terms: &T, x: [&[f64]; 3], ball: [f64; 3], _: &mut RowBuf) -> bool {
        terms.idle_on(x, ball)
    }
}

impl Real for f32 {
    const ZERO: f32 = 0.0;
    const ONE: f32 = 1.0;
    const NAME: &'static str = "f32";
    #[inline(always)]
    fn of(x: f64) -> f32 {
        x as f32
    }
    #[inline(always)]
    fn wide(self) -> f64 {
        f64::from(self)
    }
    #[inline(always)]
    fn sqrt(self) -> f32 {
        f32::sqrt(self)
    }
    #[inline(always)]
    fn fma(a: f32, b: f32, c: f32) -> f32 {
        if cfg!(target_feature = "fma") {
            a.mul_add(b, c)
        } else {
            a * b + c
        }
    }
    #[inline(always)]
    fn tear_bound(lim2: f64) -> f32 {
        // A finite bound past f32's range stays finite (f32::MAX), so an l² that overflows
        // to infinity is flagged; only an infinite limit flags nothing.
        let b = (lim2 * (1.0 - 1e-5)) as f32;
        if lim2.is_finite() {
            b.min(f32::MAX)
        } else {
            b
        }
    }
    #[inline(always)]
    fn add_row<T: ForceTerm>(
        terms: &T,
        p0: usize,
        x: [&[f32]; 3],
        v: [&[f32]; 3],
        ball: [f64; 3],
        acc: [&mut [f32]; 3],
        ball_force: &mut [f64; 3],
        buf: &mut RowBuf,
    ) -> usize {
        let n = x[0].len();
        for a in 0..3 {
            for (dst, src) in [(&mut buf.x[a], x[a]), (&mut buf.v[a], v[a])] {
                dst.clear();
                dst.extend(src.iter().map(|&s| f64::from(s)));
            }
            buf.acc[a].clear();
            buf.acc[a].resize(n, 0.0);
        }
        let [bx, by, bz] = &buf.x;
        let [bvx, bvy, bvz] = &buf.v;
        let [ax, ay, az] = &mut buf.acc;
        let row = Row {
            p0,
            x: [bx, by, bz],
            v: [bvx, bvy, bvz],
            ball,
        };
        let contacts = terms.add_row(&row, [ax, ay, az], ball_force);
        for (dst, src) in acc.into_iter().zip(&buf.acc) {
            for (d, &s) in dst.iter_mut().zip(src) {
                *d += s as f32;
            }
        }
        contacts
    }
    fn idle<T: ForceTerm>(terms: &T, x: [&[f32]; 3], ball: [f64; 3], buf: &mut RowBuf) -> bool {
        for (dst, src) in buf.x.iter_mut().zip(x) {
            dst.clear();
            dst.extend(src.iter().map(|&s| f64::from(s)));
        }
        let [bx, by, bz] = &buf.x;
        terms.idle_on([bx, by, bz], ball)
    }
}

/// Sum of eight lanes in a fixed tree order.
#[inline(always)]
pub(super) fn lane_sum(l: &[f64; 8]) -> f64 {
    ((l[0] + l[1]) + (l[2] + l[3])) + ((l[4] + l[5]) + (l[6] + l[7]))
}
