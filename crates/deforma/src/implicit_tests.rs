//! The implicit step's pieces against references built apart from them: the product A p
//! against A written out block by block, the preconditioner against A's diagonal, the
//! assembly's forces against the net's kernel, a step against b by hand and A v1 = b to the
//! tolerance (momentum kept without pins), CG's stop and cap, buffers reused across nets, a
//! system not positive definite, and the chunked reductions and passes.

use super::*;
use crate::contact::{Contact, ContactConfig};
use crate::forces::{ForceList, Gravity};
use crate::net::{Layout, NetConfig, Pinned};

/// A net with every family, broken springs, pinned corners and contact springs pushing on
/// the ball (whose row sums them all), bent so that no two springs share a direction, and
/// wider than the preconditioner's pieces of 64 columns: the net, positions (the ball
/// last), inverse masses and force list.
fn bent_net() -> (Net, Vec3s, Vec<f64>, ForceList) {
    let cfg = NetConfig {
        nodes: [67, 5],
        spacing: [2.0, 1.5],
        layout: Layout::StructuralShearBend,
        pinned: Pinned::Corners,
        ..NetConfig::default()
    };
    let mut net = Net::new(&cfg);
    for (f, (i, j)) in [
        (0, (2, 3)),
        (3, (4, 2)),
        (4, (1, 1)),
        (5, (6, 0)),
        (2, (65, 1)),
    ] {
        net.families[f].cut(i, j);
    }
    let n = net.len();
    let rest = net.rest_positions();
    let mut x = zeros3(n + 1);
    for a in 0..3 {
        for p in 0..n {
            x[a][p] = rest[a][p] + 0.2 * ((p * (a + 3)) as f64).sin();
        }
    }
    x[2][n] = 1.0;
    let inv_mass = inverse_masses(&net);
    let forces = ForceList {
        gravity: Gravity {
            acceleration: [0.0, -9.81, 0.0],
        },
        contact: Contact::new(&ContactConfig {
            activation_distance: 6.0,
            rest_length: 6.0,
            ..ContactConfig::default()
        }),
        extra: Vec::new(),
    };
    (net, x, inv_mass, forces)
}

/// Inverse masses of `net`'s particles (0 where pinned, 10 elsewhere), then the ball's, 2.
fn inverse_masses(net: &Net) -> Vec<f64> {
    let mut w: Vec<f64> = net
        .pinned
        .iter()
        .map(|&p| if p { 0.0 } else { 10.0 })
        .collect();
    w.push(2.0);
    w
}

/// The implicit system of [`bent_net`]'s pieces, CG to 1e-10.
fn system<'a>(net: &'a Net, forces: &'a ForceList, inv_mass: &'a [f64]) -> ImplicitSystem<'a> {
    ImplicitSystem {
        net,
        forces,
        inv_mass,
        tolerance: 1e-10,
        max_iterations: 100,
    }
}

/// The Jacobi preconditioner is 1 / diag(A), each diagonal entry measured independently
/// as e_iᵀ A e_i through the product, on [`bent_net`].
#[test]
fn the_preconditioner_is_the_inverse_diagonal_of_the_product() {
    let (net, x, inv_mass, forces) = bent_net();
    let n = net.len();
    let sys = system(&net, &forces, &inv_mass);
    let mut ie = ImplicitEuler::new(n + 1);
    ie.prepare(&sys, &x, 1e-2);
    assert!(!ie.active.is_empty(), "the test should make contact blocks");
    for a in 0..=n {
        for ax in 0..3 {
            let mut e = zeros3(n + 1);
            e[ax][a] = 1.0;
            ie.apply(&sys, &e);
            let diag = ie.q[ax][a];
            let want = if inv_mass[a] == 0.0 { 0.0 } else { 1.0 / diag };
            let got = ie.inv_diag[ax][a];
            assert!(
                (got - want).abs() <= 1e-12 * want.abs(),
                "particle {a} axis {ax}: {got} against 1 / {diag}"
            );
        }
    }
}

/// The assembly's spring forces (`b` before the step adds the rest) are the net's own
/// force kernel's elastic forces, particle by particle, to the rounding of the two ways
/// of writing them (`k (l − L) u` against `(k − k L / l) d`: a few units in the last place
/// of each spring's force), and the ball's entry is 0.
#[test]
fn the_assembly_gives_the_elastic_spring_forces() {
    let (net, x, inv_mass, forces) = bent_net();
    let n = net.len();
    let sys = system(&net, &forces, &inv_mass);
    let mut ie = ImplicitEuler::new(n + 1);
    ie.prepare(&sys, &x, 1e-2);
    let mut want = zeros3(n + 1);
    net.add_spring_forces(&x, &zeros3(n + 1), &mut want);
    // Every particle's sum is bounded by the sum of every spring's |tension|.
    let law = net.law();
    let mut scale = 0.0;
    net.for_each_spring(|a, b, fam| {
        let d = [0, 1, 2].map(|k| x[k][b] - x[k][a]);
        scale += law
            .tension(crate::net::spring::length(d), fam.rest_length)
            .abs();
    });
    assert!(scale > 1.0, "the net should be stretched: {scale}");
    let tol = 64.0 * f64::EPSILON * scale;
    for ax in 0..3 {
        for a in 0..n {
            let (got, w) = (ie.b[ax][a], want[ax][a]);
            assert!(
                (got - w).abs() <= tol,
                "particle {a} axis {ax}: {got} against the kernel's {w} (tolerance {tol})"
            );
        }
        assert_eq!(ie.b[ax][n], 0.0, "the ball's entry");
    }
}

/// A with every block written out: M, each live spring's `B (p_a − p_b)` in row a and its
/// opposite in row b (B from the law's block at `x`), each contact block between a particle
/// and the ball, each block to a fixed point; rows of pinned bodies (inverse mass 0, the
/// ball too) 0.
fn product_by_hand(
    net: &Net,
    forces: &ForceList,
    inv_mass: &[f64],
    x: &Vec3s,
    h: f64,
    p: &Vec3s,
) -> Vec3s {
    let n = net.len();
    let at = |v: &Vec3s, i: usize| [v[0][i], v[1][i], v[2][i]];
    let times = |b: &[f64], w: [f64; 3]| -> [f64; 3] {
        let s = b[4] * (b[0] * w[0] + b[1] * w[1] + b[2] * w[2]);
        std::array::from_fn(|k| b[3] * w[k] + s * b[k])
    };
    let mut q = zeros3(n + 1);
    for i in 0..=n {
        let m = if inv_mass[i] > 0.0 {
            1.0 / inv_mass[i]
        } else {
            0.0
        };
        for k in 0..3 {
            q[k][i] = m * p[k][i];
        }
    }
    let law = net.law();
    net.for_each_spring(|a, b, fam| {
        let (xa, xb) = (at(x, a), at(x, b));
        let blk = law.jacobian_block(std::array::from_fn(|k| xb[k] - xa[k]), fam.rest_length, h);
        let (pa, pb) = (at(p, a), at(p, b));
        let bw = times(&blk, std::array::from_fn(|k| pa[k] - pb[k]));
        for k in 0..3 {
            q[k][a] += bw[k];
            q[k][b] -= bw[k];
        }
    });
    let mut points = PointBlocks::default();
    points.clear(n + 1);
    forces.add_blocks(x, n, h, &mut points);
    let pball = at(p, n);
    for a in 0..n {
        let pa = at(p, a);
        let bw = times(
            &points.to_ball[a],
            std::array::from_fn(|k| pa[k] - pball[k]),
        );
        let gw = times(&points.to_ground[a], pa);
        for k in 0..3 {
            q[k][a] += bw[k] + gw[k];
            q[k][n] -= bw[k];
        }
    }
    let gw = times(&points.to_ground[n], pball);
    for k in 0..3 {
        q[k][n] += gw[k];
    }
    for i in 0..=n {
        if inv_mass[i] == 0.0 {
            for qk in q.iter_mut() {
                qk[i] = 0.0;
            }
        }
    }
    q
}

/// [`bent_net`] with an anchor holding five particles (one of them pinned, two with no
/// contact block) and the ball to fixed points: blocks to the ground beside the contact
/// blocks.
fn anchored(mut forces: ForceList, n: usize) -> ForceList {
    forces
        .extra
        .push(crate::forces::Extra::Anchor(crate::forces::Anchor {
            // 1 and 333 far from the ball (no contact block), 0 pinned.
            particles: vec![70, 1, 0, 333, 140, n],
            targets: vec![[0.0; 3]; 6],
            stiffness: 40.0,
            damping: 3.0,
        }));
    forces
}

fn norm(v: &Vec3s) -> f64 {
    v.iter().flatten().map(|a| a * a).sum::<f64>().sqrt()
}

/// `apply` is A p with A written out block by block, on a vector with every entry set, with
/// the ball free and with the ball held fixed (its row, like a pinned particle's, is 0).
#[test]
fn the_product_is_the_mass_plus_every_block() {
    let (net, x, mut inv_mass, forces) = bent_net();
    let n = net.len();
    let forces = anchored(forces, n);
    let h = 1e-2;
    let mut p = zeros3(n + 1);
    for k in 0..3 {
        for i in 0..=n {
            p[k][i] = ((i * 7 + k * 3) as f64).cos();
        }
    }
    for ball_fixed in [false, true] {
        if ball_fixed {
            inv_mass[n] = 0.0;
        }
        let sys = system(&net, &forces, &inv_mass);
        let mut ie = ImplicitEuler::new(n + 1);
        ie.prepare(&sys, &x, h);
        // The particles `apply` visits for their point blocks: exactly those with one
        // (contact or anchor), ascending.
        let mut points = PointBlocks::default();
        points.clear(n + 1);
        forces.add_blocks(&x, n, h, &mut points);
        let with_block: Vec<usize> = (0..n)
            .filter(|&a| points.to_ball[a] != [0.0; 5] || points.to_ground[a] != [0.0; 5])
            .collect();
        assert!(with_block.len() > 3 && with_block.contains(&1) && with_block.contains(&333));
        assert_eq!(ie.active, with_block);
        ie.apply(&sys, &p);
        let want = product_by_hand(&net, &forces, &inv_mass, &x, h, &p);
        let tol = 1e-13 * norm(&want);
        for k in 0..3 {
            for i in 0..=n {
                assert!(
                    (ie.q[k][i] - want[k][i]).abs() <= tol,
                    "ball fixed {ball_fixed}, particle {i} axis {k}: {} against {}",
                    ie.q[k][i],
                    want[k][i]
                );
            }
        }
    }
}

/// One step: b is M v0 + h (the forces without damping: springs, contact, the anchor's
/// pull, gravity) on the free bodies; v1 solves A v1 = b to CG's tolerance, the report's
/// residual being the true one; x1 = x0 + h v1; and with nothing pinned or anchored the
/// momentum changes by gravity's impulse alone, to the residual's sum.
#[test]
fn a_step_solves_the_system_and_keeps_momentum() {
    let (net, x, pinned_inv_mass, forces) = bent_net();
    let n = net.len();
    let h = 1e-2;
    for (pinned, ball_fixed) in [(true, false), (false, false), (true, true)] {
        let mut inv_mass = if pinned {
            pinned_inv_mass.clone()
        } else {
            vec![10.0; n + 1]
        };
        if ball_fixed {
            inv_mass[n] = 0.0;
        }
        let forces = if pinned {
            anchored(forces.clone(), n)
        } else {
            forces.clone()
        };
        let sys = system(&net, &forces, &inv_mass);
        let mut s = State {
            x: x.clone(),
            v: zeros3(n + 1),
        };
        for k in 0..3 {
            for i in 0..=n {
                if inv_mass[i] > 0.0 {
                    s.v[k][i] = 0.3 * ((i * 5 + k) as f64).sin();
                }
            }
        }
        let (x0, v0) = (s.x.clone(), s.v.clone());
        let mut ie = ImplicitEuler::new(n + 1);
        let report = ie.step(&sys, &mut s, h);
        // b by hand.
        let mut f = zeros3(n + 1);
        net.add_spring_forces(&x0, &zeros3(n + 1), &mut f);
        let contacts = forces.add_forces(&x0, &zeros3(n + 1), n, &mut f);
        assert!(contacts > 0);
        assert_eq!(report.contacts, contacts);
        let g = forces.acceleration();
        let mut want_b = zeros3(n + 1);
        for k in 0..3 {
            for i in 0..=n {
                if inv_mass[i] > 0.0 {
                    let m = 1.0 / inv_mass[i];
                    want_b[k][i] = m * v0[k][i] + h * (f[k][i] + m * g[k]);
                }
            }
        }
        let tol = 1e-13 * norm(&want_b);
        for k in 0..3 {
            for i in 0..=n {
                assert!(
                    (ie.b[k][i] - want_b[k][i]).abs() <= tol,
                    "b at {i} axis {k}"
                );
            }
        }
        // The residual, before and after (ie keeps the step's blocks at x0).
        let residual = |ie: &mut ImplicitEuler, v: &Vec3s| {
            ie.apply(&sys, v);
            let mut r = zeros3(n + 1);
            for k in 0..3 {
                for i in 0..=n {
                    r[k][i] = ie.b[k][i] - ie.q[k][i];
                }
            }
            r
        };
        let r0 = norm(&residual(&mut ie, &v0));
        let r1 = residual(&mut ie, &s.v);
        let rel = norm(&r1) / r0;
        assert!(report.converged && report.iterations > 1, "{report:?}");
        assert!(report.relative_residual <= 1e-10, "{report:?}");
        assert!(
            (rel - report.relative_residual).abs() <= 1e-12,
            "true residual {rel} against the report's {}",
            report.relative_residual
        );
        for k in 0..3 {
            for i in 0..=n {
                let want = x0[k][i] + h * s.v[k][i];
                assert!((s.x[k][i] - want).abs() <= 1e-15 * want.abs().max(1.0));
                if inv_mass[i] == 0.0 {
                    assert_eq!(s.v[k][i], 0.0, "a pinned particle stays");
                }
            }
        }
        if !pinned {
            let total_mass = 0.1 * (n + 1) as f64;
            for k in 0..3 {
                let dp: f64 = (0..=n).map(|i| 0.1 * (s.v[k][i] - v0[k][i])).sum();
                let rsum: f64 = r1[k].iter().sum::<f64>().abs();
                let want = h * total_mass * g[k];
                assert!(
                    (dp - want).abs() <= rsum + 1e-12,
                    "axis {k}: momentum change {dp} against gravity's {want} (residual sum {rsum})"
                );
            }
        }
    }
}

/// Where v0 already solves the system (a net at rest at its rest shape, nothing pushing,
/// no gravity), CG takes no iteration and nothing moves.
#[test]
fn a_system_solved_at_the_start_takes_no_iteration() {
    let (net, _, inv_mass, mut forces) = bent_net();
    let n = net.len();
    forces.gravity.acceleration = [0.0; 3];
    let rest = net.rest_positions();
    let mut x = zeros3(n + 1);
    for k in 0..3 {
        x[k][..n].copy_from_slice(&rest[k]);
    }
    x[2][n] = 100.0; // the ball far away
    let sys = system(&net, &forces, &inv_mass);
    let mut s = State {
        x: x.clone(),
        v: zeros3(n + 1),
    };
    let report = ImplicitEuler::new(n + 1).step(&sys, &mut s, 1e-2);
    assert_eq!(
        report,
        CgReport {
            iterations: 0,
            relative_residual: 0.0,
            converged: true,
            contacts: 0
        }
    );
    assert_eq!(s.x, x);
}

/// A step of [`bent_net`] (the velocities `scale` times a fixed pattern on the free
/// bodies) with CG capped at `cap` iterations: the report and the first residual's norm.
fn capped_step(scale: f64, cap: u32) -> (CgReport, f64) {
    let (net, x, inv_mass, forces) = bent_net();
    let n = net.len();
    let mut sys = system(&net, &forces, &inv_mass);
    sys.max_iterations = cap;
    let mut s = State {
        x,
        v: zeros3(n + 1),
    };
    for k in 0..3 {
        for i in 0..=n {
            if inv_mass[i] > 0.0 {
                s.v[k][i] = scale * ((i * 5 + k) as f64).sin();
            }
        }
    }
    let v0 = s.v.clone();
    let mut ie = ImplicitEuler::new(n + 1);
    let report = ie.step(&sys, &mut s, 1e-2);
    ie.apply(&sys, &v0);
    let r0 = (0..3)
        .flat_map(|k| (0..=n).map(move |i| (k, i)))
        .map(|(k, i)| (ie.b[k][i] - ie.q[k][i]).powi(2))
        .sum::<f64>()
        .sqrt();
    (report, r0)
}

/// CG stops at the first iteration whose residual is below the tolerance times the first
/// one (with that first residual far from 1, where a tolerance applied any other way would
/// stop elsewhere): one iteration fewer is not converged; and it keeps its cap.
#[test]
fn cg_stops_at_the_first_iteration_below_the_tolerance_or_at_its_cap() {
    for scale in [30.0, 3e-3] {
        let (full, r0) = capped_step(scale, 100);
        assert!(!(0.1..=10.0).contains(&r0), "r0 = {r0}");
        assert!(
            full.converged && full.relative_residual <= 1e-10,
            "{full:?}"
        );
        let k = full.iterations;
        let (short, _) = capped_step(scale, k - 1);
        assert_eq!(short.iterations, k - 1);
        assert!(
            !short.converged && short.relative_residual > 1e-10,
            "{short:?}"
        );
    }
    let (three, _) = capped_step(1.0, 3);
    assert_eq!((three.iterations, three.converged), (3, false));
}

/// One integrator stepping a net, then smaller nets with the same families, then the first
/// again, gives each the bits a fresh integrator gives it (its buffers follow the net).
#[test]
fn one_integrator_steps_nets_of_other_sizes() {
    let small = |nodes: [u32; 2]| {
        Net::new(&NetConfig {
            nodes,
            layout: Layout::StructuralShearBend,
            pinned: Pinned::Corners,
            ..NetConfig::default()
        })
    };
    let (big, x_big, inv_big, forces) = bent_net();
    let nets = [small([30, 4]), small([12, 9])];
    let mut shared = ImplicitEuler::new(1);
    for net in [&big, &nets[0], &nets[1], &big] {
        let n = net.len();
        let (x, inv_mass) = if n == big.len() {
            (x_big.clone(), inv_big.clone())
        } else {
            let rest = net.rest_positions();
            let mut x = zeros3(n + 1);
            for k in 0..3 {
                for i in 0..n {
                    x[k][i] = rest[k][i] * 1.1 + 0.05 * ((i + k) as f64).sin();
                }
            }
            x[2][n] = 1.0;
            (x, inverse_masses(net))
        };
        let sys = system(net, &forces, &inv_mass);
        let start = State {
            x,
            v: zeros3(n + 1),
        };
        let (mut a, mut b) = (start.clone(), start);
        let ra = shared.step(&sys, &mut a, 1e-2);
        let rb = ImplicitEuler::new(n + 1).step(&sys, &mut b, 1e-2);
        assert_eq!(ra, rb);
        assert!(ra.iterations > 0);
        assert_eq!((a.x, a.v), (b.x, b.v), "{n} particles");
    }
}

/// A system that is not positive definite (a negative damping, which the scene's checks
/// refuse) stops CG at its first non-positive curvature: before the cap, not converged,
/// the velocities finite (going on would divide by it).
#[test]
fn a_system_not_positive_definite_stops_cg_at_once() {
    let (_, x, inv_mass, forces) = bent_net();
    let net = Net::new(&NetConfig {
        nodes: [67, 5],
        spacing: [2.0, 1.5],
        layout: Layout::StructuralShearBend,
        pinned: Pinned::Corners,
        damping: -1e3,
        ..NetConfig::default()
    });
    let n = net.len();
    let sys = system(&net, &forces, &inv_mass);
    let mut s = State {
        x,
        v: zeros3(n + 1),
    };
    s.v[1][100] = 1.0;
    let report = ImplicitEuler::new(n + 1).step(&sys, &mut s, 1e-2);
    assert!(
        report.iterations < sys.max_iterations && !report.converged,
        "{report:?}"
    );
    assert!(s.v.iter().flatten().all(|v| v.is_finite()));
}

/// Vectors of `len` entries, every one set, none alike.
fn pattern(len: usize, seed: usize) -> Vec3s {
    let mut v = zeros3(len);
    for k in 0..3 {
        for i in 0..len {
            v[k][i] = (((i + 1) * (k + 2) + seed) as f64 * 0.618).sin();
        }
    }
    v
}

/// The reductions, the fused CG update and the element-wise passes on vectors of one
/// chunk, of three (serial) and of four (parallel, past the threshold): the dot product is
/// Σ u·w to rounding, `cg_update` is `v += α p`, `r −= α q`, `z = D⁻¹ r` entry by entry with
/// r·r and r·z, and `u − w`, `D⁻¹ u`, `z + β p` are themselves at every entry.
#[test]
fn the_reductions_and_the_cg_update_cover_every_chunk() {
    for len in [
        CHUNK - 5,
        2 * CHUNK + 37,
        crate::par::PARALLEL_THRESHOLD + CHUNK / 2,
    ] {
        let (u, w) = (pattern(len, 1), pattern(len, 7));
        let want: f64 = (0..3)
            .map(|k| (0..len).map(|i| u[k][i] * w[k][i]).sum::<f64>())
            .sum();
        let scale: f64 = (0..3)
            .map(|k| (0..len).map(|i| (u[k][i] * w[k][i]).abs()).sum::<f64>())
            .sum();
        let mut partials = vec![0.0; len.div_ceil(CHUNK)];
        let got = dot(&u, &w, &mut partials);
        assert!(
            (got - want).abs() <= 1e-13 * scale,
            "{len}: {got} vs {want}"
        );

        let (p, q, d) = (pattern(len, 2), pattern(len, 3), pattern(len, 4));
        let (mut v, mut r, mut z) = (pattern(len, 5), pattern(len, 6), zeros3(len));
        let (v0, r_before) = (v.clone(), r.clone());
        let alpha = 0.37;
        let mut partials2 = Vec::new();
        let (rr, rz) = cg_update(
            [&mut v, &mut r, &mut z],
            [&p, &q, &d],
            alpha,
            &mut partials2,
        );
        let (mut want_rr, mut want_rz) = (0.0, 0.0);
        for k in 0..3 {
            for i in 0..len {
                assert_eq!(v[k][i], v0[k][i] + alpha * p[k][i], "v at {i}");
                let ri = r_before[k][i] + -alpha * q[k][i];
                assert_eq!(r[k][i], ri, "r at {i}");
                assert_eq!(z[k][i], d[k][i] * ri, "z at {i}");
                want_rr += ri * ri;
                want_rz += ri * z[k][i];
            }
        }
        assert!((rr - want_rr).abs() <= 1e-13 * want_rr, "{len}: r·r");
        let rz_scale: f64 = (0..3)
            .map(|k| (0..len).map(|i| (r[k][i] * z[k][i]).abs()).sum::<f64>())
            .sum();
        assert!((rz - want_rz).abs() <= 1e-13 * rz_scale, "{len}: r·z");

        // The element-wise passes, entry by entry.
        let (mut diff, mut pre, mut next) = (zeros3(len), zeros3(len), p.clone());
        sub_into(&mut diff, &u, &w);
        precondition(&mut pre, &d, &u);
        xpby3(&mut next, &q, 0.6);
        for k in 0..3 {
            for i in 0..len {
                assert_eq!(diff[k][i], u[k][i] - w[k][i], "{len}: u − w at {i}");
                assert_eq!(pre[k][i], d[k][i] * u[k][i], "{len}: D⁻¹ u at {i}");
                assert_eq!(next[k][i], q[k][i] + 0.6 * p[k][i], "{len}: q + β p at {i}");
            }
        }
    }
}
