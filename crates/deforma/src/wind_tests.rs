//! Unit tests of the wind on a net (`wind.rs`): the gust, each particle's share of its faces,
//! the row calls, the power, and implicit Euler's damping blocks and the explicit rate bound
//! against finite differences of the force.

use super::*;

const RHO: f64 = 1.2e-6;

fn cfg(velocity: [f64; 3], drag: f64, lift: f64) -> WindConfig {
    WindConfig {
        velocity,
        drag,
        lift,
        air_density: RHO,
        ..WindConfig::default()
    }
}

/// A net of `nx × ny` particles spaced [30, 20] in the x–y plane, bent out of it (a different
/// height for every particle), moving at velocities that differ per particle.
fn bent_moving_net(nx: usize, ny: usize) -> (Vec3s, Vec3s) {
    let n = nx * ny;
    let x = Vec3s::from_axes([
        (0..n).map(|p| 30.0 * (p % nx) as f64).collect(),
        (0..n).map(|p| 20.0 * (p / nx) as f64).collect(),
        (0..n)
            .map(|p| 6.0 * ((p * 7 % 5) as f64 - 2.0 + 0.3 * (p / nx) as f64))
            .collect(),
    ]);
    let v = Vec3s::from_axes([
        (0..n).map(|p| 40.0 - 9.0 * p as f64).collect(),
        (0..n).map(|p| 5.0 * (p % 3) as f64).collect(),
        (0..n).map(|p| -30.0 + 11.0 * (p % 4) as f64).collect(),
    ]);
    (x, v)
}

fn at3(x: &Vec3s, p: usize) -> [f64; 3] {
    [x[0][p], x[1][p], x[2][p]]
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// The air's velocity is `velocity · (1 + amplitude · sin(2π t / period))`.
#[test]
fn the_gust_scales_the_air_by_one_plus_a_sine() {
    let mut c = cfg([100.0, -20.0, 300.0], 1.0, 0.0);
    c.gust_amplitude = 0.5;
    c.gust_period = 2.0;
    let mut w = Wind::new(&c, 2, 2, [1.0, 1.0]);
    for (t, s) in [
        (0.0, 1.0),
        (0.5, 1.5),
        (1.5, 0.5),
        (2.0 / 12.0, 1.25),
        (4.0, 1.0),
    ] {
        w.set_time(t);
        let air = w.air();
        for a in 0..3 {
            assert!(
                close(air[a], c.velocity[a] * s, 1e-13 * 300.0),
                "t {t}: {air:?}"
            );
        }
    }
}

/// Each particle feels a third of the force of every triangle it is a corner of, the two
/// triangles of cell (i, j) being (i, j) (i+1, j) (i+1, j+1) and (i, j) (i+1, j+1) (i, j+1);
/// `add_forces` and the row calls (`prepare`, then `add_row` for each row of the net at its
/// offset) give it alike.
#[test]
fn each_particle_takes_a_third_of_each_of_its_triangles() {
    let (nx, ny) = (4, 3);
    let n = nx * ny;
    let (x, v) = bent_moving_net(nx, ny);
    let mut w = Wind::new(&cfg([200.0, -50.0, 400.0], 1.2, 0.7), nx, ny, [30.0, 20.0]);
    let air = w.air();
    let mut want = vec![[0.0f64; 3]; n];
    let mut scale = 0.0f64;
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let p = |i: usize, j: usize| j * nx + i;
            for t in [
                [p(i, j), p(i + 1, j), p(i + 1, j + 1)],
                [p(i, j), p(i + 1, j + 1), p(i, j + 1)],
            ] {
                let f = w.face_force(air, t.map(|q| at3(&x, q)), t.map(|q| at3(&v, q)));
                for q in t {
                    for a in 0..3 {
                        want[q][a] += f[a] / 3.0;
                        scale = scale.max(f[a].abs());
                    }
                }
            }
        }
    }
    assert!(scale > 0.0);
    let mut f = Vec3s::zeros(n + 1);
    assert_eq!(w.add_forces(&x, &v, n, &mut f), 0);
    w.prepare(&x, &v);
    let mut rows = Vec3s::zeros(n);
    for j in 0..ny {
        let p0 = j * nx;
        let row = Row {
            p0,
            x: std::array::from_fn(|a| &x[a][p0..p0 + nx]),
            v: std::array::from_fn(|a| &v[a][p0..p0 + nx]),
            ball: [0.0; 3],
        };
        let mut ball = [0.0; 3];
        let [ax, ay, az] = rows.split_mut();
        let acc = [
            &mut ax[p0..p0 + nx],
            &mut ay[p0..p0 + nx],
            &mut az[p0..p0 + nx],
        ];
        assert_eq!(w.add_row(&row, acc, &mut ball), 0);
        assert_eq!(ball, [0.0; 3]);
    }
    for p in 0..n {
        for a in 0..3 {
            assert!(close(f[a][p], want[p][a], 1e-12 * scale), "particle {p}");
            assert_eq!(rows[a][p], f[a][p], "particle {p}: the rows and add_forces");
        }
    }
    // The ball feels none.
    assert_eq!(at3(&f, n), [0.0; 3]);
    // The power of the prepared forces is Σ f · v.
    let power: f64 = (0..n)
        .map(|p| (0..3).map(|a| f[a][p] * v[a][p]).sum::<f64>())
        .sum();
    assert!(close(w.power(&v), power, 1e-12 * power.abs()));
    assert!(power != 0.0);
    // Prepared at rest (`None`): the forces of the net standing still, whose power differs.
    let mut g = Vec3s::zeros(n + 1);
    w.add_forces(&x, &Vec3s::zeros(n), n, &mut g);
    w.prepare_at(&x, None);
    let still: f64 = (0..n)
        .map(|p| (0..3).map(|a| g[a][p] * v[a][p]).sum::<f64>())
        .sum();
    assert!(close(w.power(&v), still, 1e-12 * still.abs()));
    assert!((still - power).abs() > 1e-3 * power.abs());
}

/// The unit normal (2, 3, 6) / 7 and two unit vectors across it, e1 × e2 = n.
fn tilted_frame() -> [[f64; 3]; 3] {
    let n = [2.0 / 7.0, 3.0 / 7.0, 6.0 / 7.0];
    let r = 13f64.sqrt();
    let e1 = [3.0 / r, -2.0 / r, 0.0];
    let e2 = cross(n, e1);
    [n, e1, e2]
}

/// A flat net of nx × ny spaced [30, 20] along e1 and e2 (normal n).
fn tilted_net(nx: usize, ny: usize) -> Vec3s {
    let [_, e1, e2] = tilted_frame();
    let n = nx * ny;
    Vec3s::from_axes(std::array::from_fn(|a| {
        (0..n)
            .map(|p| 30.0 * (p % nx) as f64 * e1[a] + 20.0 * (p / nx) as f64 * e2[a])
            .collect()
    }))
}

/// The force on every particle of a net moving as one at velocity `s` n.
fn normal_force(w: &Wind, x: &Vec3s, s: f64) -> Vec3s {
    let [n, _, _] = tilted_frame();
    let np = x[0].len();
    let v = Vec3s::from_axes(std::array::from_fn(|a| vec![s * n[a]; np]));
    let mut f = Vec3s::zeros(np + 1);
    w.add_forces(x, &v, np, &mut f);
    f
}

/// Implicit Euler's damping block of each particle is h · D n̂ n̂ᵀ along the net's normal, D the
/// rate at which its force falls as the whole net moves along the normal: with no lift,
/// −∂F/∂v · n̂ by central differences. D = Σ over its triangles of ½ ρ A C_D |w| (1 + c²) / 3
/// (a corner of one or two triangles, an edge of three, an inner particle of six). The net is
/// tilted (n̂ = (2, 3, 6) / 7), the air at c = 0.8 to it.
#[test]
fn the_damping_blocks_are_the_force_s_rate_along_the_normal() {
    let (nx, ny, h) = (4, 3, 1e-3);
    let n = nx * ny;
    let x = tilted_net(nx, ny);
    let [nh, e1, _] = tilted_frame();
    let air: [f64; 3] = std::array::from_fn(|a| 500.0 * (0.8 * nh[a] + 0.6 * e1[a]));
    let (cd, area) = (1.2, 0.5 * 30.0 * 20.0);
    let w = Wind::new(&cfg(air, cd, 0.0), nx, ny, [30.0, 20.0]);
    let mut blocks = PointBlocks::default();
    blocks.clear(n);
    w.add_blocks(&x, n, h, &mut blocks);
    let per_triangle = 0.5 * RHO * area * cd * 500.0 * (1.0 + 0.64) / 3.0;
    let ds = 1e-2;
    let (up, down) = (normal_force(&w, &x, ds), normal_force(&w, &x, -ds));
    for p in 0..n {
        let (i, j) = (p % nx, p / nx);
        // Triangles at (i, j): 2 of its own cell's, (i−1, j−1)'s 2, (i−1, j)'s first,
        // (i, j−1)'s second: 6 inside; the net's edges cut some.
        let has = |ci: isize, cj: isize| {
            ci >= 0 && cj >= 0 && (ci as usize) < nx - 1 && (cj as usize) < ny - 1
        };
        let (ii, jj) = (i as isize, j as isize);
        let count = 2 * has(ii, jj) as u32
            + 2 * has(ii - 1, jj - 1) as u32
            + has(ii - 1, jj) as u32
            + has(ii, jj - 1) as u32;
        let b = blocks.to_ground[p];
        let d = count as f64 * per_triangle;
        assert!(close(b[4], h * d, 1e-12 * h * d), "particle {p}: {b:?}");
        assert_eq!(b[3], 0.0);
        for a in 0..3 {
            assert!(close(b[a], nh[a], 1e-12), "particle {p}: {b:?}");
        }
        let rate = -(0..3)
            .map(|a| (up[a][p] - down[a][p]) / (2.0 * ds) * nh[a])
            .sum::<f64>();
        assert!(close(rate, d, 1e-6 * d), "particle {p}: {rate} vs {d}");
        assert_eq!(blocks.to_ball[p], [0.0; 5]);
    }
    // No air, no drag or no air density: no blocks.
    for c in [
        cfg([0.0; 3], cd, 0.0),
        cfg(air, 0.0, 0.5),
        WindConfig {
            air_density: 0.0,
            ..cfg(air, cd, 0.0)
        },
    ] {
        let mut blocks = PointBlocks::default();
        blocks.clear(n);
        Wind::new(&c, nx, ny, [30.0, 20.0]).add_blocks(&x, n, h, &mut blocks);
        assert!(blocks.to_ground.iter().all(|b| *b == [0.0; 5]), "{c:?}");
    }
}

/// A cell folded flat over its diagonal (node (0, 1) laid on node (1, 0)): its two triangles
/// face opposite ways, so the diagonal's ends, in both, have a mean normal of zero and get no
/// block (not a NaN one); the other two corners, each in one triangle, keep theirs.
#[test]
fn a_corner_whose_normals_cancel_gets_no_block() {
    let (nx, ny) = (2, 2);
    let mut x = tilted_net(nx, ny);
    for a in 0..3 {
        x[a][2] = x[a][1];
    }
    let w = Wind::new(&cfg([0.0, 0.0, 500.0], 1.2, 0.0), nx, ny, [30.0, 20.0]);
    let mut blocks = PointBlocks::default();
    blocks.clear(4);
    w.add_blocks(&x, 4, 1e-3, &mut blocks);
    assert_eq!(blocks.to_ground[0], [0.0; 5]);
    assert_eq!(blocks.to_ground[3], [0.0; 5]);
    for p in [1, 2] {
        let b = blocks.to_ground[p];
        assert!(b.iter().all(|c| c.is_finite()) && b[4] > 0.0, "{p}: {b:?}");
    }
}

/// The explicit damping rate: `rates(m) = (0, bound / m)` with the bound
/// `2 · ½ ρ A (2 C_D + 5 C_L) |v| (1 + gust)` on the rest triangle's area: the row sum of an
/// inner particle's −∂F/∂v (six triangles, a third of each one's force, which moves with the
/// mean of its three corners). Measured as the rate of its force with the whole net moving
/// along the normal at the gust's peak: equal to the bound facing the wind with no lift, below
/// it with lift and at 45°.
#[test]
fn the_rate_bound_holds_the_measured_rate() {
    let (nx, ny) = (4, 3);
    let x = tilted_net(nx, ny);
    let [nh, e1, _] = tilted_frame();
    let inner = nx + 1;
    let facing = nh.map(|c| 500.0 * c);
    let aslant: [f64; 3] = std::array::from_fn(|a| 500.0 * (0.8 * nh[a] + 0.6 * e1[a]));
    for (air, lift) in [(facing, 0.0), (facing, 0.8), (aslant, 0.8)] {
        let mut c = cfg(air, 1.2, lift);
        c.gust_amplitude = 0.25;
        c.gust_period = 4.0;
        let mut w = Wind::new(&c, nx, ny, [30.0, 20.0]);
        let bound = 2.0 * 0.5 * RHO * 300.0 * (2.0 * 1.2 + 5.0 * lift) * 500.0 * 1.25;
        assert_eq!(w.rates(0.5).0, 0.0);
        assert!(close(w.rates(0.5).1, bound / 0.5, 1e-12 * bound));
        w.set_time(1.0); // the gust's peak
        let ds = 1e-2;
        let (up, down) = (normal_force(&w, &x, ds), normal_force(&w, &x, -ds));
        let rate = (0..3)
            .map(|a| ((up[a][inner] - down[a][inner]) / (2.0 * ds)).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(
            rate > 0.0 && rate <= bound * (1.0 + 1e-6),
            "{air:?} {lift}: {rate} vs {bound}"
        );
        if lift == 0.0 {
            assert!(close(rate, bound, 1e-6 * bound), "{rate} vs {bound}");
        }
    }
}

/// `config` gives back what `new` and `set_config` took.
#[test]
fn the_config_is_kept() {
    let mut c = cfg([1.0, 2.0, 3.0], 0.4, 0.6);
    c.gust_amplitude = 0.3;
    c.gust_period = 7.0;
    let mut w = Wind::new(&c, 3, 3, [1.0, 1.0]);
    assert_eq!(w.config(), c);
    let d = WindConfig {
        velocity: [-4.0, 5.0, -6.0],
        drag: 2.0,
        lift: 0.1,
        air_density: 3e-3,
        gust_amplitude: 0.9,
        gust_period: 0.5,
    };
    w.set_time(2.0);
    w.set_config(&d);
    assert_eq!(w.config(), d);
    assert_eq!(w.time, 2.0);
    assert!(!w.idle_on([&[], &[], &[]], [0.0; 3]));
    assert_eq!(w.acceleration(), [0.0; 3]);
    let x = tilted_net(3, 3);
    assert_eq!(w.energy(&x, 9), 0.0);
}

/// The face normal's cross product, right-handed and on every component: (1, 2, 3) × (4, 5, 6)
/// = (−3, 6, −3), x × y = z; the plate tests' faces lie along the axes, where half its terms
/// are zero.
#[test]
fn the_cross_product_is_right_handed() {
    assert_eq!(cross([1.0, 2.0, 3.0], [4.0, 5.0, 6.0]), [-3.0, 6.0, -3.0]);
    assert_eq!(cross([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]), [0.0, 0.0, 1.0]);
    assert_eq!(dot([1.0, 2.0, 3.0], [4.0, -5.0, 6.0]), 12.0);
    assert_eq!(sub([1.0, 2.0, 3.0], [4.0, -5.0, 6.0]), [-3.0, 7.0, -3.0]);
}
