//! Unit tests of self-collision's pair list, penalty term and projection (`collide.rs`).

use super::*;

/// `n` particles of a net 10 wide, spread 100 apart along x (no two within reach), with the
/// given particles moved to the given places.
fn spread(n: usize, at: &[(usize, [f64; 3])]) -> Vec3s {
    let mut x = Vec3s::zeros(n);
    for p in 0..n {
        x[0][p] = 100.0 * p as f64;
    }
    for &(p, pos) in at {
        for a in 0..3 {
            x[a][p] = pos[a];
        }
    }
    x
}

/// The list is rebuilt when a particle has moved more than the margin (half the thickness)
/// since it was made: exactly the margin keeps it, a NaN or a new thickness rebuilds it. It
/// holds every non-neighbour pair within the search radius, thickness + 2 margin, not only
/// those in contact.
#[test]
fn the_list_is_rebuilt_only_past_the_margin() {
    let mut c = SelfCollision::new(2.0, 50.0, 10, 30);
    assert_eq!(c.search_radius(), 4.0);
    // 0 and 25 (not neighbours) 3.9 apart: listed, not in contact.
    let mut x = spread(30, &[(25, [0.0, 0.0, 3.9])]);
    assert!(c.refresh(&x));
    assert_eq!((c.pairs(), c.rebuilds()), (&[(0, 25)][..], 1));
    let mut f = Vec3s::zeros(31);
    c.add_forces(&x, &Vec3s::zeros(30), 30, &mut f);
    assert_eq!(f, Vec3s::zeros(31));
    assert_eq!(c.energy(&x, 30), 0.0);
    assert!(!c.refresh(&x));
    x[0][7] += 1.0; // exactly the margin
    assert!(!c.refresh(&x));
    x[1][7] += 1e-6; // past it
    assert!(c.refresh(&x));
    assert_eq!(c.rebuilds(), 2);
    x[2][3] = f64::NAN;
    assert!(c.refresh(&x));
    x[2][3] = 0.0;
    assert!(c.refresh(&x));
    assert!(!c.refresh(&x));
    // A new thickness: a new margin and search radius, and a rebuild.
    c.set_thickness(1.5);
    assert_eq!(c.search_radius(), 3.0);
    assert!(c.refresh(&x));
    assert_eq!(c.pairs(), &[]);
    assert_eq!(c.rebuilds(), 5);
    x[0][7] += 0.75;
    assert!(!c.refresh(&x));
    x[0][7] += 1e-6;
    assert!(c.refresh(&x));
}

/// The penalty force k (thickness − l) along the pair's line, equal and opposite, only
/// strictly inside the thickness and not at l = 0; its energy ½ k (thickness − l)²; the row
/// pass gives the prepared forces, nothing before the first `prepare`.
#[test]
fn the_penalty_acts_strictly_inside_the_thickness() {
    let mut c = SelfCollision::new(2.0, 50.0, 10, 30);
    // 0–25 at 1.4 along (2, 3, 6) / 7: 25 at (0.4, 0.6, 1.2); 3–27 exactly at 2.0.
    let x = spread(
        30,
        &[
            (25, [0.4, 0.6, 1.2]),
            (27, [300.0, 2.0, 0.0]),
            (14, [5000.0, 0.0, 0.0]),
            (29, [5000.0, 0.0, 0.0]),
        ],
    );
    c.refresh(&x);
    assert_eq!(c.pairs(), &[(0, 25), (3, 27), (14, 29)]);
    let mut f = Vec3s::zeros(31);
    c.add_forces(&x, &Vec3s::zeros(30), 30, &mut f);
    let push = 50.0 * 0.6; // k (2 − 1.4)
    for (a, u) in [(0, 2.0 / 7.0), (1, 3.0 / 7.0), (2, 6.0 / 7.0)] {
        assert!(
            (f[a][25] - push * u).abs() < 1e-12,
            "axis {a}: {}",
            f[a][25]
        );
        assert_eq!(f[a][0], -f[a][25]);
        assert_eq!(
            (f[a][3], f[a][27], f[a][14], f[a][29]),
            (0.0, 0.0, 0.0, 0.0)
        );
    }
    assert!((c.energy(&x, 30) - 0.5 * 50.0 * 0.36).abs() < 1e-12);
    assert_eq!(c.closest(&x), 0.0);
    // The row pass: nothing before `prepare`, then the same forces row by row.
    let rows = |c: &SelfCollision| {
        let (mut out, mut ball) = (Vec3s::zeros(30), [0.0; 3]);
        for p0 in [0, 10, 20] {
            let row = Row {
                p0,
                x: std::array::from_fn(|a| &x[a][p0..p0 + 10]),
                v: std::array::from_fn(|a| &x[a][p0..p0 + 10]),
                ball: [0.0; 3],
            };
            let [ax, ay, az] = out.split_mut();
            let acc = [
                &mut ax[p0..p0 + 10],
                &mut ay[p0..p0 + 10],
                &mut az[p0..p0 + 10],
            ];
            assert_eq!(c.add_row(&row, acc, &mut ball), 0);
        }
        assert_eq!(ball, [0.0; 3]);
        out
    };
    assert!(c.idle_on(x.split(), [0.0; 3]));
    assert_eq!(rows(&c), Vec3s::zeros(30));
    c.prepare(&x, &Vec3s::zeros(30));
    assert!(!c.idle_on(x.split(), [0.0; 3]));
    let out = rows(&c);
    for a in 0..3 {
        assert_eq!(&out[a][..], &f[a][..30]);
    }
    // 12 neighbours at most, each k: Gershgorin's 2 · 12 k / m.
    assert_eq!(c.rates(0.5), (24.0 * 50.0 / 0.5, 0.0));
    assert_eq!(c.acceleration(), [0.0; 3]);
}

/// The projection parts a pair to the thickness in proportion to the inverse masses and
/// removes their approach velocity (momentum kept), leaves a receding pair's velocities, moves
/// no pinned particle, and parts two particles on top of each other along z.
#[test]
fn the_projection_parts_a_pair_by_its_inverse_masses() {
    let mut c = SelfCollision::new(2.0, 50.0, 10, 30);
    // 0 at the origin (inverse mass 1), 25 above it at 1.5 (inverse mass 3), approaching.
    let mut x = spread(30, &[(25, [0.0, 0.0, 1.5])]);
    let mut v = Vec3s::zeros(30);
    v[2][25] = -4.0;
    let mut inv = vec![1.0; 30];
    inv[25] = 3.0;
    assert_eq!(c.project(&mut x, &mut v, &inv), 1);
    assert_eq!((x[2][0], x[2][25]), (-0.125, 1.875));
    assert_eq!((v[2][0], v[2][25]), (-1.0, -1.0));
    // Momentum (masses 1 and 1/3): −4/3 before and after.
    assert!((v[2][0] + v[2][25] / 3.0 + 4.0 / 3.0).abs() < 1e-15);
    // Now at the thickness: no pair in contact, nothing moves.
    assert_eq!(c.project(&mut x, &mut v, &inv), 0);
    assert_eq!((x[2][0], x[2][25]), (-0.125, 1.875));
    // The same off the axes, along u = (2, 3, 6) / 7: 25 at 1.5 u, approaching along u.
    let u = [2.0 / 7.0, 3.0 / 7.0, 6.0 / 7.0];
    let mut x = spread(30, &[(25, u.map(|c| 1.5 * c))]);
    // 0 at 3 u catching up with 25 at −u: both end at 2 u (momentum 3 − 1/3 = 2 + 2/3).
    let mut v = Vec3s::zeros(30);
    for a in 0..3 {
        v[a][0] = 3.0 * u[a];
        v[a][25] = -u[a];
    }
    let mut inv = vec![1.0; 30];
    inv[25] = 3.0;
    assert_eq!(c.project(&mut x, &mut v, &inv), 1);
    for a in 0..3 {
        assert!((x[a][0] + 0.125 * u[a]).abs() < 1e-15, "axis {a}");
        assert!((x[a][25] - 1.875 * u[a]).abs() < 1e-15, "axis {a}");
        assert!((v[a][0] - 2.0 * u[a]).abs() < 1e-15, "axis {a}");
        assert!((v[a][25] - 2.0 * u[a]).abs() < 1e-15, "axis {a}");
    }
    // Receding: parted, velocities kept.
    let mut x = spread(30, &[(25, [0.0, 0.0, 1.0])]);
    let mut v = Vec3s::zeros(30);
    v[2][25] = 2.0;
    v[2][0] = -1.0;
    let inv = vec![1.0; 30];
    assert_eq!(c.project(&mut x, &mut v, &inv), 1);
    assert_eq!((x[2][0], x[2][25]), (-0.5, 1.5));
    assert_eq!((v[2][0], v[2][25]), (-1.0, 2.0));
    // One pinned: the other takes the whole gap; both pinned: nothing.
    let mut x = spread(30, &[(25, [0.0, 0.0, 1.0])]);
    let mut v = Vec3s::zeros(30);
    let mut inv = vec![1.0; 30];
    inv[0] = 0.0;
    assert_eq!(c.project(&mut x, &mut v, &inv), 1);
    assert_eq!((x[2][0], x[2][25]), (0.0, 2.0));
    let mut x = spread(30, &[(25, [0.0, 0.0, 1.0])]);
    inv[25] = 0.0;
    assert_eq!(c.project(&mut x, &mut v, &inv), 0);
    assert_eq!((x[2][0], x[2][25]), (0.0, 1.0));
    // On top of each other: parted along z, half each.
    let mut x = spread(30, &[(25, [0.0, 0.0, 0.0])]);
    let inv = vec![1.0; 30];
    assert_eq!(c.project(&mut x, &mut v, &inv), 1);
    assert_eq!((x[2][0], x[2][25]), (-1.0, 1.0));
}

/// Pairs that share a particle need several sweeps: three in a row 1 apart (0, 1 and 2 of a
/// net 1 wide would be neighbours; here 0, 25 and 13 of a net 10 wide, which are not), each
/// pushed into the next, end at least 0.998 of the thickness apart, the outer two 2 · 0.998 or
/// more; the first sweep counts the two pairs in contact.
#[test]
fn shared_particles_are_parted_by_repeated_sweeps() {
    let mut c = SelfCollision::new(2.0, 50.0, 10, 30);
    let mut x = spread(30, &[(25, [0.0, 0.0, 1.0]), (13, [0.0, 0.0, 2.0])]);
    let mut v = Vec3s::zeros(30);
    let inv = vec![1.0; 30];
    c.refresh(&x);
    assert_eq!(c.pairs(), &[(0, 13), (0, 25), (13, 25)]);
    assert_eq!(c.project(&mut x, &mut v, &inv), 2);
    let z = |p: usize| x[2][p];
    assert!(z(25) - z(0) >= 0.998 * 2.0, "{} {}", z(0), z(25));
    assert!(z(13) - z(25) >= 0.998 * 2.0, "{} {}", z(25), z(13));
    assert!(c.closest(&x) >= 0.998 * 2.0);
    // The same chain a hundredth the size: the stop is relative to the thickness.
    let mut c = SelfCollision::new(0.02, 50.0, 10, 30);
    let mut x = spread(30, &[(25, [0.0, 0.0, 0.01]), (13, [0.0, 0.0, 0.02])]);
    assert_eq!(c.project(&mut x, &mut v, &inv), 2);
    assert!(c.closest(&x) >= 0.998 * 0.02, "{}", c.closest(&x));
    // The list's closest pair, and ∞ without pairs.
    let far = spread(30, &[]);
    let mut d = SelfCollision::new(2.0, 50.0, 10, 30);
    d.refresh(&far);
    assert_eq!(d.closest(&far), f64::INFINITY);
}

/// No pair is closer than a radius of zero, a negative one or NaN (a negative radius's square
/// is positive: it must not be taken for its size); fewer than two points make no pair.
#[test]
fn no_pair_is_within_a_radius_not_above_zero() {
    let x = spread(30, &[(25, [0.0, 0.0, 0.5])]);
    let mut hash = SpatialHash::default();
    let mut out = vec![(7, 8)];
    for r in [1.0, 0.0, -1.0, f64::NAN] {
        hash.pairs_within(x.split(), r, |_, _| false, &mut out);
        assert_eq!(
            out,
            if r == 1.0 { vec![(0, 25)] } else { vec![] },
            "radius {r}"
        );
    }
    // Exactly at the radius is not closer than it (the hash and brute force alike); two
    // points are a pair.
    let two = spread(2, &[(1, [0.0, 1.0, 0.0])]);
    hash.pairs_within(two.split(), 1.0, |_, _| false, &mut out);
    assert!(out.is_empty());
    assert!(brute_force_pairs(two.split(), 1.0, |_, _| false).is_empty());
    hash.pairs_within(two.split(), 1.0 + 1e-12, |_, _| false, &mut out);
    assert_eq!(out, vec![(0, 1)]);
    assert_eq!(
        brute_force_pairs(two.split(), 1.0 + 1e-12, |_, _| false),
        vec![(0, 1)]
    );
    let one: [&[f64]; 3] = [&[0.0], &[0.0], &[0.0]];
    hash.pairs_within(one, 1.0, |_, _| false, &mut out);
    assert!(out.is_empty());
}
