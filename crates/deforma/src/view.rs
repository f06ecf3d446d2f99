//! Where a front end's camera starts, so the viewer and the CLI's pictures show the same
//! moment (graphics-free: angles and distances, each front end frames with its own camera):
//!
//! - a goal net is seen from behind the goal ([`GOAL_AZIMUTH`], [`GOAL_ELEVATION`]), so the
//!   net stands between the camera and the ball and the ball never hides the springs' load
//!   colours or the first tears, at the nearest distance at which the net's corners and the
//!   ball's start fit ([`goal_points`], [`framing_distance`]; each front end projects with its
//!   own camera);
//! - a sea is seen looking along the crests of its waves ([`sea_orbit`]), [`SEA_ELEVATION`]
//!   above the beach ball and [`SEA_DISTANCE_RADII`] radii from it, and follows the ball: no
//!   crest stands between the camera and the ball, which stays about 50 pixels across in a
//!   360-pixel-high picture. A spectrum sea is seen lower and farther
//!   ([`SPECTRUM_ELEVATION`], [`SPECTRUM_DISTANCE_FACTOR`]), so its many small waves and the
//!   horizon's sky show.

use crate::scene::Scene;
use crate::sea::SeaSim;
use crate::waves::{Wave, WaveKind};

/// A goal net's camera azimuth, degrees around +y from +z (the side the ball comes from):
/// behind the goal, to its right.
pub const GOAL_AZIMUTH: f64 = 150.0;
/// A goal net's camera elevation, degrees above the net's centre.
pub const GOAL_ELEVATION: f64 = 20.0;
/// A sea's camera elevation, degrees above the ball.
pub const SEA_ELEVATION: f64 = 40.0;
/// A sea's camera distance, in beach-ball radii.
pub const SEA_DISTANCE_RADII: f64 = 20.0;
/// A spectrum sea's camera elevation, degrees.
pub const SPECTRUM_ELEVATION: f64 = 18.0;
/// A spectrum sea's camera distance over a report sea's.
pub const SPECTRUM_DISTANCE_FACTOR: f64 = 2.5;

/// The points a goal net's default view must show, centred on the net: its four corners and
/// the ball's silhouette (its centre ± its radius along x and y) where the ball starts.
#[must_use]
pub fn goal_points(scene: &Scene) -> [[f64; 3]; 8] {
    let n = scene.net_or_default();
    let hx = (n.nodes[0].max(2) - 1) as f64 * n.spacing[0] * 0.5;
    let hy = (n.nodes[1].max(2) - 1) as f64 * n.spacing[1] * 0.5;
    let b = scene.ball_or_default();
    let (r, d) = (b.radius, b.distance);
    [
        [-hx, -hy, 0.0],
        [hx, -hy, 0.0],
        [-hx, hy, 0.0],
        [hx, hy, 0.0],
        [r, 0.0, d],
        [-r, 0.0, d],
        [0.0, r, d],
        [0.0, -r, d],
    ]
}

/// The nearest camera distance at which `fits(distance)` holds (the front end's projection of
/// `points` inside its picture), by 50 halvings of [1.05, 50] × the points' largest distance
/// from the target (at least 1): `fits` must hold from some distance on, as a camera backing
/// away sees more. The upper end is returned where nothing in the range fits.
#[must_use]
pub fn framing_distance(points: &[[f64; 3]], fits: impl Fn(f64) -> bool) -> f64 {
    let extent = points
        .iter()
        .map(|p| (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt())
        .fold(1.0, f64::max);
    let (mut lo, mut hi) = (extent * 1.05, extent * 50.0);
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if fits(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// A camera orbiting a target: the CLI's `--camera AZIMUTH,ELEVATION,DISTANCE[,TX,TY,TZ]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitHint {
    /// Degrees around +y, from +z towards +x.
    pub azimuth: f64,
    /// Degrees above the target's horizontal plane.
    pub elevation: f64,
    /// Units from the target.
    pub distance: f64,
    /// The point looked at.
    pub target: [f64; 3],
}

/// The waves' mean direction of travel near `at` (x, z): the amplitude-weighted sum of the
/// plane waves' directions and of the radial waves' directions from their epicentres, a
/// direction and its opposite counted as the same crests. `None` when they cancel out (or
/// there are none).
#[must_use]
pub fn mean_wave_direction(waves: &[Wave], at: [f64; 2]) -> Option<[f64; 2]> {
    let mut sum = [0.0f64; 2];
    for w in waves {
        let d = if w.kind == WaveKind::Radial {
            let (dx, dz) = (at[0] - w.epicentre[0], at[1] - w.epicentre[1]);
            let l = dx.hypot(dz);
            if l == 0.0 {
                continue;
            }
            [dx / l, dz / l]
        } else {
            w.unit_direction()
        };
        // Directions and their opposites describe the same crests: add them head to tail.
        let a = w.amplitude.abs();
        if d[0] * sum[0] + d[1] * sum[1] < 0.0 {
            sum = [sum[0] - a * d[0], sum[1] - a * d[1]];
        } else {
            sum = [sum[0] + a * d[0], sum[1] + a * d[1]];
        }
    }
    let l = sum[0].hypot(sum[1]);
    (l > 0.0 && l.is_finite()).then(|| [sum[0] / l, sum[1] / l])
}

/// The azimuth that looks along the crests of `waves` near `at` (perpendicular to
/// [`mean_wave_direction`], of its two senses the one from the +z side); 30° when the waves
/// give no direction.
#[must_use]
pub fn along_crests(waves: &[Wave], at: [f64; 2]) -> f64 {
    match mean_wave_direction(waves, at) {
        Some([dx, dz]) => {
            // The crests run along (-dz, dx); of its two senses, the one towards +z.
            let (cx, cz) = if dx >= 0.0 { (-dz, dx) } else { (dz, -dx) };
            cx.atan2(cz).to_degrees()
        }
        None => 30.0,
    }
}

/// A sea's camera at the start: along the crests at the ball ([`along_crests`]),
/// [`SEA_ELEVATION`] above it and [`SEA_DISTANCE_RADII`] radii away (lower and farther for a
/// spectrum sea); with no ball, over the map's centre from 0.4 of its size.
#[must_use]
pub fn sea_orbit(sim: &SeaSim) -> OrbitHint {
    let ball = sim.ball.as_ref().map(|b| (b.position, b.radius));
    let at = ball.map_or([0.0; 2], |(c, _)| [c[0], c[2]]);
    let size = sim.map.size;
    let mut o = match ball {
        Some((c, r)) => OrbitHint {
            azimuth: along_crests(&sim.waves, at),
            elevation: SEA_ELEVATION,
            distance: SEA_DISTANCE_RADII * r,
            target: c,
        },
        None => OrbitHint {
            azimuth: along_crests(&sim.waves, at),
            elevation: SEA_ELEVATION,
            distance: 0.4 * size[0].max(size[1]),
            target: [0.0; 3],
        },
    };
    if sim.spectrum.is_some() {
        o.elevation = SPECTRUM_ELEVATION;
        o.distance *= SPECTRUM_DISTANCE_FACTOR;
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    #[test]
    fn a_sea_is_seen_along_its_crests() {
        // The directional wave travels along +x: its crests run along z, so the camera looks
        // along z (azimuth 0, from the +z side).
        let s = SeaSim::new(&Scene::builtin("directional-wave").unwrap()).unwrap();
        let d = mean_wave_direction(&s.waves, [0.0, 0.0]).unwrap();
        let o = sea_orbit(&s);
        let a = o.azimuth.to_radians();
        let along = d[0] * a.sin() + d[1] * a.cos();
        assert!(
            along.abs() < 1e-9,
            "looks across the travel: {o:?}, waves along {d:?}"
        );
        assert!(a.cos() >= 0.0, "from the +z side");
        let b = s.ball.as_ref().unwrap();
        assert_eq!(o.target, b.position);
        assert_eq!(o.distance, SEA_DISTANCE_RADII * b.radius);
    }

    #[test]
    fn opposite_waves_are_the_same_crests() {
        let mut s = SeaSim::new(&Scene::builtin("directional-wave").unwrap()).unwrap();
        let w = s.waves[0];
        let mut back = w;
        back.direction = [-w.direction[0], -w.direction[1]];
        s.waves = vec![w, back];
        assert!(mean_wave_direction(&s.waves, [0.0, 0.0]).is_some());
    }

    #[test]
    fn the_framing_distance_is_the_nearest_that_fits() {
        let pts = [[3.0, 4.0, 0.0], [0.0, 0.0, -2.0]]; // extent 5: range [5.25, 250]
        for edge in [5.3, 17.0, 249.0] {
            let d = framing_distance(&pts, |d| d >= edge);
            assert!(
                d >= edge && d - edge < 250.0 * 2f64.powi(-45),
                "{edge}: {d}"
            );
        }
        // Nothing fits: the far end; everything fits: the near end, to the halvings.
        assert_eq!(framing_distance(&pts, |_| false), 250.0);
        assert!((framing_distance(&pts, |_| true) - 5.25).abs() < 1e-9);
    }

    #[test]
    fn a_goal_view_shows_the_nets_corners_and_the_balls_start() {
        let scene = Scene::builtin("goal").unwrap();
        let net = scene.net_or_default();
        let ball = scene.ball_or_default();
        let p = goal_points(&scene);
        let hx = (net.nodes[0] - 1) as f64 * net.spacing[0] / 2.0;
        let hy = (net.nodes[1] - 1) as f64 * net.spacing[1] / 2.0;
        assert_eq!(p[0], [-hx, -hy, 0.0]);
        assert_eq!(p[3], [hx, hy, 0.0]);
        assert_eq!(p[4], [ball.radius, 0.0, ball.distance]);
        assert_eq!(p[7], [0.0, -ball.radius, ball.distance]);
    }
}
