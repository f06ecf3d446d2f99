//! The net's grid against its documented shape: the rest positions (a grid of the spacing in
//! the plane z = 0, centred on the origin) and emptiness.

use super::*;

fn net(nodes: [u32; 2], spacing: [f64; 2]) -> Net {
    Net::new(&NetConfig {
        nodes,
        spacing,
        ..NetConfig::default()
    })
}

#[test]
fn the_rest_shape_is_a_grid_of_the_spacing_centred_on_the_origin() {
    for (nodes, spacing) in [
        ([2, 2], [1.5, 0.75]),
        ([7, 4], [40.0, 20.0]),
        ([3, 10], [0.3, 2.5]),
    ] {
        let net = net(nodes, spacing);
        let (nx, ny) = (net.nx, net.ny);
        let r = net.rest_positions();
        for j in 0..ny {
            for i in 0..nx {
                let p = j * nx + i;
                let want = [
                    spacing[0] * (2.0 * i as f64 + 1.0 - nx as f64) / 2.0,
                    spacing[1] * (2.0 * j as f64 + 1.0 - ny as f64) / 2.0,
                    0.0,
                ];
                let got = net.rest_position(i, j);
                for a in 0..3 {
                    assert!(
                        (got[a] - want[a]).abs() < 1e-12,
                        "{nodes:?} ({i}, {j}) axis {a}"
                    );
                    assert_eq!(r[a][p], got[a]);
                }
            }
        }
        // Centred: the positions sum to zero on each axis; the corners are ± half the extent.
        for a in 0..3 {
            assert!(r[a].iter().sum::<f64>().abs() < 1e-9, "{nodes:?} axis {a}");
        }
        let far = net.rest_position(nx - 1, ny - 1);
        assert!((far[0] - spacing[0] * (nx - 1) as f64 / 2.0).abs() < 1e-12);
        assert!((far[1] - spacing[1] * (ny - 1) as f64 / 2.0).abs() < 1e-12);
    }
}

#[test]
fn a_net_is_empty_only_without_particles() {
    assert!(!net([2, 2], [1.0, 1.0]).is_empty());
    assert_eq!(net([3, 5], [1.0, 1.0]).len(), 15);
    let none = net([0, 4], [1.0, 1.0]);
    assert!(none.is_empty());
    assert_eq!(none.live_springs(), 0);
}

/// The springs at particle (i, j) by brute force: for each family, a spring from (i, j) to
/// (i + di, j + dj) and one from (i − di, j − dj) to it, each where both ends are on the grid
/// and the spring is whole.
fn degree_by_hand(net: &Net, i: usize, j: usize) -> u32 {
    let on = |a: isize, b: isize| a >= 0 && b >= 0 && a < net.nx as isize && b < net.ny as isize;
    let (i, j) = (i as isize, j as isize);
    let mut d = 0;
    for fam in &net.families {
        if on(i + fam.di, j + fam.dj) && fam.is_alive(i as usize, j as usize) {
            d += 1;
        }
        let (si, sj) = (i - fam.di, j - fam.dj);
        if on(si, sj) && fam.is_alive(si as usize, sj as usize) {
            d += 1;
        }
    }
    d
}

#[test]
fn each_particle_s_degree_is_the_springs_that_reach_it() {
    for layout in Layout::ALL {
        let mut net = Net::new(&NetConfig {
            nodes: [7, 5],
            layout,
            ..NetConfig::default()
        });
        let mut deg = vec![99; 3];
        net.degrees_into(&mut deg);
        assert_eq!(deg.len(), net.len());
        // An interior particle of the full layout has 12: 4 structural, 4 shear, 4 bend.
        let full = [
            (layout.has_structural(), 4),
            (layout.has_shear(), 4),
            (layout.has_bend(), 4),
        ];
        let interior: u32 = full.iter().filter(|f| f.0).map(|f| f.1).sum();
        assert_eq!(deg[2 * 7 + 3], interior, "{layout:?}");
        // Cut springs in every family, then every particle against the brute count.
        for f in 0..net.families.len() {
            net.families[f].cut(2, 1);
            net.families[f].cut(f % 5, 3);
        }
        net.degrees_into(&mut deg);
        for j in 0..5 {
            for i in 0..7 {
                assert_eq!(
                    deg[j * 7 + i],
                    degree_by_hand(&net, i, j),
                    "{layout:?} ({i}, {j})"
                );
            }
        }
        assert_eq!(deg.iter().sum::<u32>() as usize, 2 * net.live_springs());
    }
}
