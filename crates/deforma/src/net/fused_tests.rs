//! Tests of the fused sweeps (`fused.rs`, `flat.rs`): against the gather kernel, across band
//! cuts and between the two sweeps, bit for bit.

use super::*;
use crate::contact::{Contact, ContactConfig};
use crate::net::{Layout, NetConfig, Pinned};

pub(super) fn list(contact: &Contact, g: [f64; 3]) -> crate::forces::ForceList {
    crate::forces::ForceList {
        gravity: crate::forces::Gravity { acceleration: g },
        contact: contact.clone(),
        extra: Vec::new(),
    }
}

/// A small deterministic generator for test states.
pub(super) struct Lcg(pub(super) u64);
impl Lcg {
    pub(super) fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

pub(super) type Setup = (Net, Vec3s, Vec3s, Vec<f64>, Contact, [f64; 3]);

fn setup(mode: DampingMode, cut: bool) -> Setup {
    setup_net([37, 29], Layout::StructuralShearBend, mode, cut)
}

pub(super) fn setup_net(nodes: [u32; 2], layout: Layout, mode: DampingMode, cut: bool) -> Setup {
    let cfg = NetConfig {
        nodes,
        spacing: [2.0, 1.5],
        layout,
        pinned: Pinned::Corners,
        damping_mode: mode,
        break_force: 30.0,
        ..NetConfig::default()
    };
    let mut net = Net::new(&cfg);
    let mut rng = Lcg(7);
    let mut x = net.rest_positions();
    let mut v = crate::integrate::zeros3(net.len());
    for a in 0..3 {
        for p in 0..net.len() {
            x[a][p] += 0.3 * rng.next();
            v[a][p] = rng.next();
        }
    }
    // Break a scattered set of springs so the masked paths run (without: every row takes
    // the fast path, AVX-512 where the build has it).
    if cut {
        for f in 0..net.families.len() {
            for p in (f * 7..net.len()).step_by(53) {
                net.families[f].cut(p % net.nx, p / net.nx);
            }
        }
    }
    let inv_mass: Vec<f64> = net
        .pinned
        .iter()
        .map(|&p| if p { 0.0 } else { 10.0 })
        .collect();
    let contact = Contact::new(&ContactConfig {
        activation_distance: 6.0,
        rest_length: 6.0,
        ..ContactConfig::default()
    });
    (net, x, v, inv_mass, contact, [1.0, 0.5, 3.0])
}

#[test]
fn fused_step_matches_the_reference_and_is_independent_of_bands() {
    for (mode, cut, wide) in [
        (DampingMode::Relative, true, false),
        (DampingMode::Axial, true, false),
        (DampingMode::Relative, false, false),
        (DampingMode::Relative, true, true),
    ] {
        // Wide: more than 64 columns (two words of alive bits a row), and springs torn in
        // every family (a lower limit).
        let (mut net, x, v, w, contact, ball) = if wide {
            setup_net([70, 12], Layout::StructuralShearBend, mode, cut)
        } else {
            setup(mode, cut)
        };
        if wide {
            net.break_force = 12.0;
        }
        let n = net.len();
        let (dt, g) = (1e-3, [0.0, -9.81, 0.0]);
        // Reference: the gather kernel plus the contact pass, then symplectic Euler.
        let mut xb = crate::integrate::zeros3(n + 1);
        for a in 0..3 {
            xb[a][..n].copy_from_slice(&x[a]);
            xb[a][n] = ball[a];
        }
        let mut f = crate::integrate::zeros3(n + 1);
        net.add_spring_forces(&x, &v, &mut f);
        let contacts = contact.add_forces(&xb, n, &mut f);
        assert!(contacts > 0, "the test should exercise contacts");
        let mut results = Vec::new();
        // 0: the default scratch, which takes the flat sweep for this small net (`flat.rs`)
        // and must give the banded sweep's bits.
        for rows in [29, 0, 1, 2, 5, 8] {
            let (mut xo, mut vo) = (x.clone(), v.clone());
            let mut sc = if rows == 0 {
                FusedScratch::default()
            } else {
                FusedScratch::with_band_rows(rows)
            };
            let rep = net.fused_symplectic_step(
                &mut xo,
                &mut vo,
                &w,
                &list(&contact, g),
                ball,
                dt,
                &mut sc,
            );
            assert_eq!(rep.contacts, contacts);
            assert!(rep.finite);
            for a in 0..3 {
                assert!((rep.ball_force[a] - f[a][n]).abs() < 1e-9 * (1.0 + f[a][n].abs()));
                for p in 0..n {
                    let acc = if w[p] > 0.0 {
                        f[a][p] * w[p] + g[a]
                    } else {
                        0.0
                    };
                    let vn = v[a][p] + dt * acc;
                    assert!(
                        (vo[a][p] - vn).abs() < 1e-12 * (1.0 + vn.abs()),
                        "{mode:?} axis {a} particle {p}"
                    );
                    assert!((xo[a][p] - (x[a][p] + dt * vn)).abs() < 1e-12 * (1.0 + x[a][p].abs()));
                }
            }
            let mut over = rep.over_limit.clone();
            over.sort();
            let mut expect = net.over_limit(&x);
            expect.sort();
            assert!(!expect.is_empty());
            if wide {
                let families: std::collections::BTreeSet<usize> =
                    expect.iter().map(|&(f, _)| f).collect();
                assert_eq!(
                    families.len(),
                    net.families.len(),
                    "over the limit in every family"
                );
            }
            assert_eq!(over, expect, "{rows} rows per band");
            // The watch's sums: Σ|v|² and Σx of the new state.
            let v2: f64 = (0..n)
                .map(|p| (0..3).map(|a| vo[a][p].powi(2)).sum::<f64>())
                .sum();
            assert!(
                (rep.v2 - v2).abs() < 1e-12 * v2,
                "{rows} rows: {} {v2}",
                rep.v2
            );
            for a in 0..3 {
                let sx: f64 = xo[a][..n].iter().sum();
                let scale: f64 = xo[a][..n].iter().map(|x| x.abs()).sum();
                assert!(
                    (rep.sx[a] - sx).abs() < 1e-12 * scale,
                    "{rows} rows, axis {a}"
                );
            }
            let sums = [rep.v2, rep.sx[0], rep.sx[1], rep.sx[2]];
            let bits: Vec<u64> = xo
                .iter()
                .chain(&vo)
                .flat_map(|a| a.iter().map(|x| x.to_bits()))
                .chain(rep.ball_force.iter().chain(&sums).map(|x| x.to_bits()))
                .chain(
                    rep.over_limit
                        .iter()
                        .flat_map(|&(f, p)| [f as u64, p as u64]),
                )
                .collect();
            results.push(bits);
        }
        for r in &results[1..] {
            assert!(*r == results[0], "the band height changed the result");
        }
    }
}

#[test]
fn non_finite_input_is_reported() {
    let (net, x, v, w, contact, ball) = setup(DampingMode::Relative, true);
    // A NaN position, an infinite velocity, a finite velocity whose square overflows (the
    // positions stay finite: only Σ|v|² can tell); the default scratch (the flat sweep for
    // this net) and the banded one.
    for (axis, p, bad) in [(1, 100, f64::NAN), (0, 500, f64::INFINITY), (2, 300, 1e160)] {
        for banded in [false, true] {
            let (mut xo, mut vo) = (x.clone(), v.clone());
            if axis == 1 {
                xo[axis][p] = bad;
            } else {
                vo[axis][p] = bad;
            }
            let mut sc = if banded {
                FusedScratch::with_band_rows(5)
            } else {
                FusedScratch::default()
            };
            let rep = net.fused_symplectic_step(
                &mut xo,
                &mut vo,
                &w,
                &list(&contact, [0.0; 3]),
                ball,
                1e-3,
                &mut sc,
            );
            assert!(!rep.finite, "{bad} at {p}, banded {banded}");
        }
    }
    // And a finite state is finite.
    let (mut xo, mut vo) = (x.clone(), v.clone());
    let rep = net.fused_symplectic_step(
        &mut xo,
        &mut vo,
        &w,
        &list(&contact, [0.0; 3]),
        ball,
        1e-3,
        &mut FusedScratch::default(),
    );
    assert!(rep.finite);
}

/// The bits of one fused step: new positions and velocities, the report's sums, its springs
/// over the limit and its contact count.
fn step_bits(s: &Setup, sc: &mut FusedScratch) -> Vec<u64> {
    let (net, x, v, w, contact, ball) = s;
    let (mut xo, mut vo) = (x.clone(), v.clone());
    let rep = net.fused_symplectic_step(
        &mut xo,
        &mut vo,
        w,
        &list(contact, [0.0, -9.81, 0.0]),
        *ball,
        1e-3,
        sc,
    );
    xo.iter()
        .chain(&vo)
        .flat_map(|a| a.iter().map(|x| x.to_bits()))
        .chain([rep.v2, rep.sx[0], rep.sx[1], rep.sx[2]].map(f64::to_bits))
        .chain(rep.ball_force.map(f64::to_bits))
        .chain(
            rep.over_limit
                .iter()
                .flat_map(|&(f, p)| [f as u64, p as u64]),
        )
        .chain([rep.contacts as u64, rep.finite as u64])
        .collect()
}

/// One default scratch carried from net to net (another shape, another layout, nets too
/// narrow for the flat sweep, a family broken in every row) gives each net the banded
/// sweep's bits.
#[test]
fn one_scratch_serves_nets_of_any_shape_and_size() {
    let ssb = Layout::StructuralShearBend;
    let mut nets = vec![
        setup_net([37, 29], ssb, DampingMode::Relative, true),
        setup_net([37, 29], Layout::Structural, DampingMode::Relative, true),
        // As many families as the last, and as many nodes, other offsets.
        setup_net([37, 29], Layout::Shear, DampingMode::Relative, true),
        setup_net([20, 29], ssb, DampingMode::Axial, true),
        setup_net([37, 20], ssb, DampingMode::Relative, false),
        setup_net([3, 4], ssb, DampingMode::Relative, false),
        setup_net([2, 6], ssb, DampingMode::Relative, false),
        setup_net([2, 2], ssb, DampingMode::Relative, false),
        setup_net([2, 3], Layout::Shear, DampingMode::Axial, false),
        setup_net([80, 60], Layout::Shear, DampingMode::Relative, true),
    ];
    // A family with a broken spring in every row (its rows all take the masked loop).
    let mut every_row = setup_net([20, 20], ssb, DampingMode::Relative, false);
    for j in 0..20 {
        every_row.0.families[0].cut(j % 19, j);
    }
    assert!(every_row.0.families[0].row_cut.iter().all(|&b| b));
    nets.push(every_row);
    // Families only along rows (the net's family list is public): no spring points up.
    let mut rows_only = setup_net([20, 20], ssb, DampingMode::Relative, false);
    rows_only.0.families.retain(|f| f.dj == 0);
    nets.push(rows_only);
    // A state that is not finite at the ends of rows, where the flat loop's wrap-around pairs
    // are: the same NaNs and infinities as the banded sweep, no more.
    let mut bad = setup_net([20, 20], ssb, DampingMode::Relative, false);
    bad.1[0][3 * 20] = f64::NAN;
    bad.2[1][7 * 20 + 19] = f64::INFINITY;
    bad.1[2][12 * 20 + 1] = f64::NEG_INFINITY;
    nets.push(bad);
    // Every particle free, the corners too (particle 0 and the last one have a force that
    // counts).
    let mut free = setup_net([21, 19], ssb, DampingMode::Relative, true);
    free.3.iter_mut().for_each(|w| *w = 10.0);
    nets.push(free);
    // Each net with the ball near it (the force list's row pass runs) and far from it (the
    // flat sweep sums and updates each axis in one pass).
    let far: Vec<Setup> = nets
        .iter()
        .map(|s| {
            let mut s = s.clone();
            s.5 = [1e9, 0.0, 0.0];
            s
        })
        .collect();
    nets.extend(far);
    let mut shared = FusedScratch::default();
    for s in &nets {
        let banded = step_bits(s, &mut FusedScratch::with_band_rows(s.0.ny));
        assert!(
            step_bits(s, &mut shared) == banded,
            "{} x {} {:?}, ball at {:?}",
            s.0.nx,
            s.0.ny,
            s.0.layout,
            s.5
        );
    }
}

/// A scratch with a fixed band height carried from net to net refits its bands whenever any
/// of the three things it keeps changes: the width alone (same rows a band, same number of
/// bands), the number of bands alone, the rows a band alone (a net shorter than the band).
/// Each net gets a fresh scratch's bits.
#[test]
fn a_banded_scratch_refits_when_width_bands_or_band_height_change() {
    let ssb = Layout::StructuralShearBend;
    let mut shared = FusedScratch::with_band_rows(4);
    // Wider (the old, narrower buffers would not serve), narrower, fewer bands, shorter.
    for nodes in [
        [20, 29],
        [37, 29],
        [20, 29],
        [20, 13],
        [20, 3],
        [20, 2],
        [37, 29],
    ] {
        let s = setup_net(nodes, ssb, DampingMode::Relative, true);
        let mut sc = FusedScratch::with_band_rows(4);
        let fresh = step_bits(&s, &mut sc);
        // with_band_rows takes the banded sweep at that height (or the net's, if shorter),
        // whatever the net's size: the band-cut tests compare what they say they compare.
        let rows = 4.min(s.0.ny);
        assert_eq!(
            (sc.band_rows, sc.bands.len()),
            (rows, s.0.ny.div_ceil(rows))
        );
        assert!(sc.flat.force.is_empty(), "{nodes:?} took the flat sweep");
        assert!(step_bits(&s, &mut shared) == fresh, "{nodes:?}");
    }
    // The default scratch on two threads: 100 × 100 takes 2 bands of 50 rows, 100 × 127 two
    // of 64; with the first's height kept, the second's last rows would be in no band.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    pool.install(|| {
        let mut shared = FusedScratch::default();
        for nodes in [[100, 100], [100, 127]] {
            let s = setup_net(nodes, ssb, DampingMode::Relative, false);
            let fresh = step_bits(&s, &mut FusedScratch::with_band_rows(s.0.ny));
            assert!(step_bits(&s, &mut shared) == fresh, "{nodes:?}");
            assert_eq!(shared.bands.len(), 2, "{nodes:?}");
        }
    });
}

/// The report's net takes the flat sweep and a net over its limit the banded one; the flat
/// sweep's buffers are made once and kept (a step allocates nothing).
#[test]
fn small_nets_take_the_flat_sweep_and_keep_its_buffers() {
    let ssb = Layout::StructuralShearBend;
    let report = setup_net([20, 20], Layout::Structural, DampingMode::Relative, false);
    let mut sc = FusedScratch::default();
    step_bits(&report, &mut sc);
    assert!(
        !sc.flat.force.is_empty(),
        "20 x 20 should take the flat sweep"
    );
    let kept = |sc: &FusedScratch| {
        [
            sc.flat.force[0][0].as_ptr(),
            sc.flat.valid[0].as_ptr(),
            sc.flat.acc[0].as_ptr(),
        ]
    };
    // Its masks: 1 exactly where the family's spring from particle t has its far end on the
    // grid (the flat loop's other pairs are the wrap-around ones).
    let masks_are_right = |sc: &FusedScratch, nx: usize| {
        for (u, up) in sc.ups.iter().enumerate() {
            for (t, &m) in sc.flat.valid[u].iter().enumerate() {
                let far = (t % nx) as isize + up.di;
                let want = if (0..nx as isize).contains(&far) {
                    1.0
                } else {
                    0.0
                };
                assert_eq!(m, want, "family {u} spring {t}");
            }
        }
    };
    masks_are_right(&sc, 20);
    let before = kept(&sc);
    step_bits(&report, &mut sc);
    assert_eq!(kept(&sc), before, "the flat sweep's buffers were made anew");
    // Another net of the same size and as many families, other offsets: the buffers are made
    // for it (its validity masks, not the last net's).
    let structural = setup_net([37, 29], Layout::Structural, DampingMode::Relative, false);
    let shear = setup_net([37, 29], Layout::Shear, DampingMode::Relative, false);
    let mut sc = FusedScratch::default();
    step_bits(&structural, &mut sc);
    step_bits(&shear, &mut sc);
    let mut fresh = FusedScratch::default();
    step_bits(&shear, &mut fresh);
    assert!(sc.flat.valid == fresh.flat.valid, "stale masks");
    // 4096 particles are the limit; one row more is over it.
    let at = setup_net([64, 64], ssb, DampingMode::Relative, false);
    let mut sc = FusedScratch::default();
    step_bits(&at, &mut sc);
    assert!(!sc.flat.force.is_empty(), "64 x 64 is within the limit");
    masks_are_right(&sc, 64);
    for nodes in [[64, 65], [80, 60], [2, 2100]] {
        let over = setup_net(nodes, ssb, DampingMode::Relative, false);
        let mut sc = FusedScratch::default();
        step_bits(&over, &mut sc);
        assert!(sc.flat.force.is_empty(), "{nodes:?} is over the limit");
    }
}

/// The flat loop's tension pre-check counts real springs only: a net in its rest shape flags no
/// family (its wrap-around pairs, each as long as a row, would: 38 against a tear length of
/// 2.3 here), and a spring stretched past the limit flags its own family and no other, whatever
/// the damping mode (AVX-512's loop and the portable one).
#[test]
fn the_flat_pre_check_ignores_the_wrap_around_pairs() {
    for mode in [DampingMode::Relative, DampingMode::Axial] {
        let (net, _, _, w, contact, ball) = setup_net([20, 20], Layout::Structural, mode, false);
        let x = net.rest_positions();
        let v = crate::integrate::zeros3(net.len());
        let mut sc = FusedScratch::default();
        let mut s = (net, x, v, w, contact, ball);
        step_bits(&s, &mut sc);
        assert_eq!(sc.flat.over, [false, false], "{mode:?} at rest");
        // Particle (5, 7) 1.0 to the right: its spring to (6, 7), from 2.0 to 1.0 long, is
        // squeezed, the one from (4, 7) stretched to 3.0 (tension 100 against the limit 30);
        // its vertical springs tilt, 1.5 to 1.80 long (30.3: over the limit too). Moved up
        // instead, by 0.9: the vertical spring below it is 2.4 long, those in its row 2.19.
        let p = 7 * 20 + 5;
        s.1[0][p] += 1.0;
        step_bits(&s, &mut sc);
        assert_eq!(sc.flat.over, [true, true], "{mode:?} moved right");
        s.1[0][p] -= 1.0;
        s.1[1][p] += 0.9;
        step_bits(&s, &mut sc);
        assert_eq!(sc.ups[1].dj, 1, "the second family is the vertical one");
        assert_eq!(sc.flat.over, [false, true], "{mode:?} moved up");
    }
}

/// A term that counts the sweep's row calls and says it is idle or not as told.
struct Counting {
    idle: bool,
    rows: std::sync::atomic::AtomicUsize,
}

impl crate::term::ForceTerm for Counting {
    fn acceleration(&self) -> [f64; 3] {
        [0.0, -9.81, 0.0]
    }
    fn add_forces(&self, _: &Vec3s, _: &Vec3s, _: usize, _: &mut Vec3s) -> usize {
        0
    }
    fn add_row(&self, _: &crate::term::Row<'_>, _: [&mut [f64]; 3], _: &mut [f64; 3]) -> usize {
        self.rows.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        0
    }
    fn idle_on(&self, _: [&[f64]; 3], _: [f64; 3]) -> bool {
        self.idle
    }
    fn add_blocks(&self, _: &Vec3s, _: usize, _: f64, _: &mut crate::term::PointBlocks) {}
    fn energy(&self, _: &Vec3s, _: usize) -> f64 {
        0.0
    }
    fn rates(&self, _: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
    fn add_ball(&self, _: &Vec3s, _: &Vec3s, _: usize, _: &mut [f64; 3]) {}
    fn prepare(&mut self, _: &Vec3s, _: &Vec3s) {}
}

/// The flat sweep leaves the force list's row calls out where the list says it is idle on the
/// whole net, and calls it once a row where not; the banded sweep calls it once a row always.
#[test]
fn the_flat_sweep_asks_an_idle_list_nothing() {
    let (net, x, v, w, _, ball) =
        setup_net([20, 20], Layout::Structural, DampingMode::Relative, false);
    // In f32 the list is asked of the positions in f64.
    let narrow = |s: &Vec3s| {
        let mut o = Vec3s::<f32>::zeroed(s.len());
        for (d, s) in o.iter_mut().zip(s.iter()) {
            for (d, &s) in d.iter_mut().zip(s) {
                *d = s as f32;
            }
        }
        o
    };
    let w32: Vec<f32> = w.iter().map(|&m| m as f32).collect();
    // (idle, banded, row calls)
    for (idle, banded, calls) in [(true, false, 0), (false, false, 20), (true, true, 20)] {
        for f32 in [false, true] {
            let term = Counting {
                idle,
                rows: Default::default(),
            };
            if f32 {
                let mut sc = if banded {
                    FusedScratch::<f32>::with_band_rows(20)
                } else {
                    FusedScratch::default()
                };
                let (mut xo, mut vo) = (narrow(&x), narrow(&v));
                net.fused_symplectic_step_f32(
                    &mut xo, &mut vo, &w32, &term, ball, 1e-3, &mut sc, None,
                );
            } else {
                let mut sc = if banded {
                    FusedScratch::with_band_rows(20)
                } else {
                    FusedScratch::default()
                };
                let (mut xo, mut vo) = (x.clone(), v.clone());
                net.fused_symplectic_step(&mut xo, &mut vo, &w, &term, ball, 1e-3, &mut sc);
            }
            assert_eq!(
                term.rows.into_inner(),
                calls,
                "idle {idle}, banded {banded}, f32 {f32}"
            );
        }
    }
}
