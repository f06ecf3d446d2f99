//! The viewer's pacing: real time times the speed factor, in whole steps, with stalls not
//! caught up.

use deforma_viewer::sim::Pacer;

#[test]
fn one_wall_second_at_real_time_is_one_simulated_second() {
    let mut p = Pacer::default();
    let dt = 0.001;
    // 60 frames of 1/60 s: the owed time is carried between frames, so the total is exact to
    // within the one step still owed (floating-point sums of 1/60 may leave 999.99… steps).
    let steps: u64 = (0..60).map(|_| p.due(1000.0 / 60.0, dt)).sum();
    assert!((999..=1000).contains(&steps), "{steps}");
}

#[test]
fn slow_motion_scales_the_steps() {
    let mut p = Pacer::default();
    p.speed = 0.1;
    let steps: u64 = (0..60).map(|_| p.due(1000.0 / 60.0, 0.001)).sum();
    assert!((99..=100).contains(&steps), "{steps}");
}

#[test]
fn a_stall_is_not_caught_up_and_forget_drops_owed_time() {
    let mut p = Pacer::default();
    // A 5 s stall counts as 100 ms.
    assert_eq!(p.due(5000.0, 0.001), 100);
    assert_eq!(p.due(0.5, 0.001), 0);
    p.forget();
    assert_eq!(
        p.due(0.6, 0.001),
        0,
        "the 0.5 ms owed before forget() is gone"
    );
    assert_eq!(p.due(0.5, 0.001), 1);
}
