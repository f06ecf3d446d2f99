//! Tests of the sweeps in f32 (`sim.precision = "f32"`): the row kernel against the spring law
//! in f32 evaluated one spring at a time, the f32 step against the f64 step to f32's rounding,
//! every band cut and the flat sweep to the same bits, and the tension pre-check that never
//! hides a spring over the limit.

use super::tests::{list, setup_net, Lcg};
use super::*;
use crate::contact::Contact;
use crate::net::kernel::{spring_row, SpringRow};
use crate::net::spring::SpringLaw;
use crate::net::Layout;
use crate::par::parallel;

/// f32's unit roundoff, 2⁻²⁴.
const U32: f64 = 5.960464477539063e-8;

fn narrow(v: &Vec3s) -> Vec3s<f32> {
    let mut o = Vec3s::<f32>::zeroed(v.len());
    for (d, s) in o.iter_mut().zip(v.iter()) {
        for (d, &s) in d.iter_mut().zip(s) {
            *d = s as f32;
        }
    }
    o
}

fn widen(v: &Vec3s<f32>) -> Vec3s {
    Vec3s::from_axes(std::array::from_fn(|a| {
        v[a].iter().map(|&s| f64::from(s)).collect()
    }))
}

/// The fused tests' 37 × 29 structural-shear-bend net (the flat sweep's size), displaced and
/// moving, with a scattered set of springs cut; its state rounded to f32 (so both precisions
/// start alike).
fn setup(mode: DampingMode) -> (Net, Vec3s, Vec3s, Vec<f64>, Contact) {
    setup_nodes(mode, [37, 29])
}

fn setup_nodes(mode: DampingMode, nodes: [u32; 2]) -> (Net, Vec3s, Vec3s, Vec<f64>, Contact) {
    let (net, x, v, w, contact, _) = setup_net(nodes, Layout::StructuralShearBend, mode, true);
    (net, widen(&narrow(&x)), widen(&narrow(&v)), w, contact)
}

/// The force list of the tests: the contact springs and gravity along −y.
fn terms(contact: &Contact) -> crate::forces::ForceList {
    list(contact, [0.0, -9.81, 0.0])
}

#[test]
fn the_f32_row_kernel_is_the_f32_law_spring_by_spring() {
    let mut rng = Lcg(3);
    let n = 203; // not a multiple of any vector width: the loop's tail runs too
    let col =
        |rng: &mut Lcg, s: f64| -> Vec<f32> { (0..n).map(|_| (s * rng.next()) as f32).collect() };
    let xp: [Vec<f32>; 3] = std::array::from_fn(|_| col(&mut rng, 3.0));
    let xq: [Vec<f32>; 3] = std::array::from_fn(|_| col(&mut rng, 3.0));
    let vp: [Vec<f32>; 3] = std::array::from_fn(|_| col(&mut rng, 2.0));
    let vq: [Vec<f32>; 3] = std::array::from_fn(|_| col(&mut rng, 2.0));
    let mask: Vec<f32> = (0..n).map(|t| if t % 5 == 3 { 0.0 } else { 1.0 }).collect();
    for mode in [DampingMode::Relative, DampingMode::Axial] {
        let law = SpringLaw {
            stiffness: 70.0,
            damping: 0.9,
            mode,
        };
        let row = SpringRow {
            xp: std::array::from_fn(|a| &xp[a][..]),
            xq: std::array::from_fn(|a| &xq[a][..]),
            vp: std::array::from_fn(|a| &vp[a][..]),
            vq: std::array::from_fn(|a| &vq[a][..]),
            mask: &mask,
            law,
            rest: 1.7,
            limit: f64::INFINITY,
        };
        let mut out: [Vec<f32>; 3] = std::array::from_fn(|_| vec![f32::NAN; n]);
        {
            let [a, b, c] = &mut out;
            let sink = crate::net::kernel::Put([&mut a[..], &mut b[..], &mut c[..]]);
            match mode {
                DampingMode::Relative => spring_row::<f32, true, false, _>(&row, sink),
                DampingMode::Axial => spring_row::<f32, true, true, _>(&row, sink),
            };
        }
        for t in 0..n {
            let d = std::array::from_fn(|a| xq[a][t] - xp[a][t]);
            let dv = std::array::from_fn(|a| vq[a][t] - vp[a][t]);
            let f = law.force_in::<f32>(d, dv, 1.7, mask[t]);
            let f64_law = law.force(d.map(f64::from), dv.map(f64::from), 1.7, f64::from(mask[t]));
            // The scale of the force's terms: |k (l − L)| + k L and kd |dv| (2 for axial).
            let l = d.iter().map(|&c| f64::from(c).powi(2)).sum::<f64>().sqrt();
            let dvn = dv.iter().map(|&c| f64::from(c).powi(2)).sum::<f64>().sqrt();
            let scale = 70.0 * (l + 1.7) + 2.0 * 0.9 * dvn;
            for a in 0..3 {
                assert_eq!(out[a][t].to_bits(), f[a].to_bits(), "{mode:?} spring {t}");
                // And the f32 law is the f64 one to f32's rounding: a few dozen roundings of
                // at most u each, on terms of the size `scale`.
                let err = (f64::from(f[a]) - f64_law[a]).abs();
                assert!(
                    err <= 32.0 * U32 * scale,
                    "{mode:?} {t} {a}: {err:e} / {scale}"
                );
            }
        }
    }
}

#[test]
fn the_f32_pre_check_never_hides_a_spring_over_the_limit() {
    // Springs whose f64 length puts their tension a hair over or under the limit, in every
    // direction: each one the exact test tears must be flagged by the kernel's f32 l² test.
    let mut rng = Lcg(5);
    let law = SpringLaw {
        stiffness: 500.0,
        damping: 0.0,
        mode: DampingMode::Relative,
    };
    let (rest, limit) = (1.3, 40.0);
    let n = 4000;
    let mut xq: [Vec<f32>; 3] = std::array::from_fn(|_| vec![0.0; n]);
    let tears: Vec<bool> = (0..n)
        .map(|t| {
            let dir = [rng.next(), rng.next(), rng.next() + 2.0];
            let norm = dir.iter().map(|c| c * c).sum::<f64>().sqrt();
            let l = (rest + limit / law.stiffness) * (1.0 + 3e-7 * rng.next());
            for a in 0..3 {
                xq[a][t] = (dir[a] / norm * l) as f32;
            }
            let d = std::array::from_fn(|a| f64::from(xq[a][t]));
            law.tears(crate::net::spring::length(d), rest, limit)
        })
        .collect();
    assert!(tears.iter().any(|&b| b) && tears.iter().any(|&b| !b));
    for t in 0..n {
        // One spring a call: the flag is the row's.
        let q = [&xq[0][t..=t], &xq[1][t..=t], &xq[2][t..=t]];
        let over = pre_check(law, rest, limit, q, &[true]);
        assert!(
            over || !tears[t],
            "spring {t} tears but the f32 pre-check missed it"
        );
    }
}

#[test]
fn the_f32_step_is_the_f64_step_to_f32_rounding_and_the_same_bits_for_any_cut() {
    // The ball near the net (the force list's row pass runs) and far from it (the flat sweep
    // sums and updates each axis in one pass).
    let (near, far) = ([1.0, 0.5, 3.0], [1e9, 0.0, 0.0]);
    for (mode, ball) in [
        (DampingMode::Relative, near),
        (DampingMode::Axial, near),
        (DampingMode::Relative, far),
        (DampingMode::Axial, far),
    ] {
        let (net, x, v, w, contact) = setup(mode);
        let n = net.len();
        let dt = 1e-3;
        let terms = terms(&contact);
        let (mut x64, mut v64) = (x.clone(), v.clone());
        let rep64 = net.fused_symplectic_step(
            &mut x64,
            &mut v64,
            &w,
            &terms,
            ball,
            dt,
            &mut FusedScratch::default(),
        );
        let w32: Vec<f32> = w.iter().map(|&m| m as f32).collect();
        let mut results = Vec::new();
        // 0: the default scratch (the flat sweep).
        for rows in [0, 29, 1, 2, 5, 8] {
            let (mut xs, mut vs) = (narrow(&x), narrow(&v));
            let mut sc = if rows == 0 {
                FusedScratch::<f32>::default()
            } else {
                FusedScratch::with_band_rows(rows)
            };
            // The write-back into an f64 state with one more particle (the ball's slot,
            // which it must leave alone); every other cut without it.
            let with_back = rows % 2 == 0;
            let sentinel = |s: &Vec3s| {
                Vec3s::from_axes(std::array::from_fn(|a| {
                    let mut c = s[a].to_vec();
                    c.push(12345.0);
                    c
                }))
            };
            let (mut xb, mut vb) = (sentinel(&x), sentinel(&v));
            let back = with_back.then_some((&mut xb, &mut vb));
            let rep = net
                .fused_symplectic_step_f32(&mut xs, &mut vs, &w32, &terms, ball, dt, &mut sc, back);
            if with_back {
                let (xw, vw) = (widen(&xs), widen(&vs));
                for a in 0..3 {
                    assert_eq!(&xb[a][..n], &xw[a][..], "{rows} rows: written-back x");
                    assert_eq!(&vb[a][..n], &vw[a][..], "{rows} rows: written-back v");
                    assert_eq!((xb[a][n], vb[a][n]), (12345.0, 12345.0));
                }
            } else {
                assert_eq!((xb, vb), (sentinel(&x), sentinel(&v)));
            }
            assert!(rep.finite);
            // The watch's sums of the new state, taken in f64.
            let (xw, vw) = (widen(&xs), widen(&vs));
            let v2: f64 = (0..n)
                .map(|p| (0..3).map(|a| vw[a][p].powi(2)).sum::<f64>())
                .sum();
            assert!(
                (rep.v2 - v2).abs() <= 1e-12 * v2,
                "{rows} rows: Σ|v|² {} against {v2}",
                rep.v2
            );
            for a in 0..3 {
                let sx: f64 = xw[a].iter().sum();
                let scale: f64 = xw[a].iter().map(|x| x.abs()).sum();
                assert!(
                    (rep.sx[a] - sx).abs() <= 1e-12 * scale,
                    "{rows} rows: Σx[{a}]"
                );
            }
            assert_eq!(rep.contacts, rep64.contacts);
            // Tearing is decided in f64 from the same (f32) positions: the same springs.
            assert_eq!(rep.over_limit, rep64.over_limit, "{mode:?} {rows}");
            assert!(!rep.over_limit.is_empty());
            let (xw, vw) = (widen(&xs), widen(&vs));
            for a in 0..3 {
                for p in 0..n {
                    // v: an f32 force (≤ 32 u of its terms' size, k (l + L) ≤ 100 · 5 per
                    // spring with the default k = 100, 12 springs) times dt w, plus the rounding
                    // of v itself; x: one more rounding of x + dt v.
                    let dv = (vw[a][p] - v64[a][p]).abs();
                    let fscale = 12.0 * 100.0 * 5.0;
                    assert!(
                        dv <= 32.0 * U32 * fscale * dt * w[p] + 2.0 * U32 * v64[a][p].abs(),
                        "{mode:?} v[{a}][{p}]: {dv:e}"
                    );
                    let dx = (xw[a][p] - x64[a][p]).abs();
                    assert!(
                        dx <= dt * dv + 2.0 * U32 * x64[a][p].abs(),
                        "{mode:?} x[{a}][{p}]: {dx:e}"
                    );
                }
            }
            let bits: Vec<u32> = xs
                .iter()
                .chain(&vs)
                .flat_map(|a| a.iter().map(|x| x.to_bits()))
                .collect();
            let sums: Vec<u64> = [rep.v2, rep.sx[0], rep.sx[1], rep.sx[2]]
                .iter()
                .chain(&rep.ball_force)
                .map(|s| s.to_bits())
                .collect();
            results.push((bits, sums));
        }
        for r in &results[1..] {
            assert!(
                *r == results[0],
                "{mode:?}: the band height changed the f32 result"
            );
        }
    }
}

/// The kernel's pre-check (whether the row loop flags a spring possibly over the limit) for
/// springs from the origin to `xq`, at rest, in `R`; `alive` false: a broken spring (mask 0).
fn pre_check<R: crate::net::lanes::Lanes>(
    law: SpringLaw,
    rest: f64,
    limit: f64,
    xq: [&[R]; 3],
    alive: &[bool],
) -> bool {
    let n = alive.len();
    let z = vec![R::ZERO; n];
    let mask: Vec<R> = alive
        .iter()
        .map(|&a| if a { R::ONE } else { R::ZERO })
        .collect();
    let row = SpringRow {
        xp: [&z[..], &z[..], &z[..]],
        xq,
        vp: [&z[..], &z[..], &z[..]],
        vq: [&z[..], &z[..], &z[..]],
        mask: &mask,
        law,
        rest,
        limit,
    };
    let mut f: [Vec<R>; 3] = std::array::from_fn(|_| vec![R::ZERO; n]);
    let [a, b, c] = &mut f;
    let sink = crate::net::kernel::Put([&mut a[..], &mut b[..], &mut c[..]]);
    let portable = spring_row::<R, true, false, _>(&row, sink);
    // And the loop the sweeps take for such a row (the AVX-512 one where the build has it):
    // the same flag.
    let [a, b, c] = &mut f;
    let sink = crate::net::kernel::Put([&mut a[..], &mut b[..], &mut c[..]]);
    let intact = alive.iter().all(|&a| a);
    assert_eq!(
        R::put(&row, intact, false, sink),
        portable,
        "the sweeps' loop's flag"
    );
    portable
}

/// [`pre_check`] of springs along x of the given lengths.
fn flagged<R: crate::net::lanes::Lanes>(
    law: SpringLaw,
    rest: f64,
    limit: f64,
    lengths: &[f64],
) -> bool {
    flagged_alive::<R>(law, rest, limit, lengths, &vec![true; lengths.len()])
}

/// The same with some springs broken (`alive` false: mask 0).
fn flagged_alive<R: crate::net::lanes::Lanes>(
    law: SpringLaw,
    rest: f64,
    limit: f64,
    lengths: &[f64],
    alive: &[bool],
) -> bool {
    let q: Vec<R> = lengths.iter().map(|&l| R::of(l)).collect();
    let z = vec![R::ZERO; q.len()];
    pre_check(law, rest, limit, [&q, &z, &z], alive)
}

#[test]
fn the_pre_check_flags_only_springs_near_the_limit_in_either_precision() {
    // The pre-check exists so that a net under its break force takes no exact test: springs
    // clearly under the limit (and at rest, or compressed) are not flagged, one over it is.
    // The limit length here is 1.3 + 40 / 500 = 1.38.
    let law = SpringLaw {
        stiffness: 500.0,
        damping: 0.0,
        mode: DampingMode::Relative,
    };
    let (rest, limit) = (1.3, 40.0);
    let lim = rest + limit / law.stiffness;
    let under: Vec<f64> = (0..64)
        .map(|t| 0.5 + (lim * (1.0 - 1e-4) - 0.5) * t as f64 / 63.0)
        .collect();
    assert!(!flagged::<f64>(law, rest, limit, &under));
    assert!(!flagged::<f32>(law, rest, limit, &under));
    let mut over = under.clone();
    over[37] = lim * (1.0 + 1e-6);
    assert!(flagged::<f64>(law, rest, limit, &over));
    assert!(flagged::<f32>(law, rest, limit, &over));
    // A broken spring (mask 0) past the limit is not flagged: it can tear no more.
    let mut alive = vec![true; over.len()];
    alive[37] = false;
    assert!(!flagged_alive::<f64>(law, rest, limit, &over, &alive));
    assert!(!flagged_alive::<f32>(law, rest, limit, &over, &alive));
    // An infinite break force flags nothing, however long the spring; a finite one past f32's
    // range (l² of the limit 1e46) still flags a spring longer than it (l² infinite in f32).
    let long = vec![1e30; 8];
    assert!(!flagged::<f64>(law, rest, f64::INFINITY, &long));
    assert!(!flagged::<f32>(law, rest, f64::INFINITY, &long));
    let past = vec![2e23; 8];
    assert!(flagged::<f64>(law, rest, 1e25, &past));
    assert!(flagged::<f32>(law, rest, 1e25, &past));
}

#[test]
fn the_parallel_banded_sweep_writes_the_f32_state_back_exactly() {
    // 130 × 70: past the flat sweep's size and the parallel threshold, so the bands run on
    // the pool, each writing its own rows back; 520 × 510, past the size whose write-back
    // streams past the caches.
    for nodes in [[130, 70], [520, 510]] {
        writes_back_exactly(nodes);
    }
    assert!(
        !super::streams_back(false, 1 << 20),
        "no write-back, nothing to stream"
    );
}

fn writes_back_exactly(nodes: [u32; 2]) {
    let (net, x, v, w, contact) = setup_nodes(DampingMode::Relative, nodes);
    assert!(parallel(net.len()));
    assert_eq!(
        super::streams_back(true, net.len()),
        nodes[0] > 500,
        "the sizes either side of the streaming threshold"
    );
    let n = net.len();
    let w32: Vec<f32> = w.iter().map(|&m| m as f32).collect();
    let terms = terms(&contact);
    let pool = |k| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(k)
            .build()
            .unwrap()
    };
    let run = |with_back: bool| {
        let (mut xs, mut vs) = (narrow(&x), narrow(&v));
        let (mut xb, mut vb) = (x.clone(), v.clone());
        let mut sc = FusedScratch::<f32>::default();
        let back = with_back.then_some((&mut xb, &mut vb));
        net.fused_symplectic_step_f32(
            &mut xs, &mut vs, &w32, &terms, [0.0; 3], 1e-3, &mut sc, back,
        );
        (xs, vs, xb, vb)
    };
    let (xs, vs, xb, vb) = pool(2).install(|| run(true));
    let (xw, vw) = (widen(&xs), widen(&vs));
    for a in 0..3 {
        assert_eq!(&xb[a][..n], &xw[a][..], "x axis {a}");
        assert_eq!(&vb[a][..n], &vw[a][..], "v axis {a}");
    }
    // And the write-back changes nothing of the f32 step itself.
    let (xs2, vs2, ..) = pool(2).install(|| run(false));
    assert_eq!((xs, vs), (xs2, vs2));
}
