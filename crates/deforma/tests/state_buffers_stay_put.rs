//! What the Python package's zero-copy views rely on: `Vec3s` is one axis-major buffer
//! (`v[a][i]` is `as_slice()[a * len + i]`), and no integrator ever reallocates or swaps the
//! state's buffers (nor the sea's height map), so a view of them stays valid and live.

use deforma::scene::Integrator;
use deforma::{Scene, Simulation, Vec3s};

#[test]
fn vec3s_is_one_axis_major_buffer() {
    let n = 7;
    let mut v = Vec3s::zeros(n);
    assert_eq!((v.len(), v.as_slice().len()), (n, 3 * n));
    for a in 0..3 {
        for i in 0..n {
            v[a][i] = (100 * a + i) as f64;
        }
    }
    for a in 0..3 {
        assert_eq!(v[a].len(), n);
        for i in 0..n {
            assert_eq!(v.as_slice()[a * n + i], (100 * a + i) as f64);
        }
    }
    let [x, y, z] = v.split_mut();
    x[1] = -1.0;
    y[2] = -2.0;
    z[3] = -3.0;
    assert_eq!((v[0][1], v[1][2], v[2][3]), (-1.0, -2.0, -3.0));
    assert_eq!(v.get(3), [3.0, 103.0, -3.0]);
    let w = Vec3s::from_axes([vec![1.0, 2.0], vec![3.0, 4.0], vec![5.0, 6.0]]);
    assert_eq!(w.as_slice(), &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    let axes: Vec<&[f64]> = w.iter().collect();
    assert_eq!(
        axes,
        vec![&[1.0, 2.0][..], &[3.0, 4.0][..], &[5.0, 6.0][..]]
    );
    // An empty set still has three (empty) axes.
    assert_eq!(Vec3s::zeros(0).iter().count(), 3);
}

#[test]
fn stepping_never_moves_the_state_buffers() {
    for integrator in Integrator::ALL {
        let scene = Scene::from_toml_with(
            Scene::builtin_text("goal").unwrap(),
            &[
                format!("sim.integrator=\"{}\"", integrator.name()),
                "net.nodes=[12,10]".to_string(),
            ],
        )
        .unwrap();
        let mut sim = Simulation::new(&scene).unwrap();
        let g = sim.goal().unwrap();
        let (px, pv) = (
            g.state().x.as_slice().as_ptr(),
            g.state().v.as_slice().as_ptr(),
        );
        let before = g.state().x.clone();
        for _ in 0..300 {
            sim.step().unwrap();
        }
        let g = sim.goal().unwrap();
        assert_eq!(g.state().x.as_slice().as_ptr(), px, "{}", integrator.name());
        assert_eq!(g.state().v.as_slice().as_ptr(), pv, "{}", integrator.name());
        // ... and the buffer seen there is the live state: the ball moved in it.
        let b = g.ball_index();
        assert_ne!(before[2][b], g.state().x[2][b], "{}", integrator.name());
        assert_eq!(
            g.state().x.as_slice()[2 * g.state().len() + b],
            g.ball_position()[2]
        );
    }
}

#[test]
fn stepping_never_moves_the_height_map() {
    let mut sim = Simulation::new(&Scene::builtin("rough-sea").unwrap()).unwrap();
    let p = sim.sea().unwrap().map.pos[1].as_ptr();
    let h0 = sim.sea().unwrap().map.pos[1][5];
    for _ in 0..20 {
        sim.step().unwrap();
    }
    let map = &sim.sea().unwrap().map;
    assert_eq!(map.pos[1].as_ptr(), p);
    assert_ne!(map.pos[1][5], h0, "the waves moved the surface");
}
