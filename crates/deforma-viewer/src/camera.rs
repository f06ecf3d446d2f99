//! The cameras the viewer starts with (and `c` goes back to), chosen to show what happens (the
//! rules and their angles are the library's, [`deforma::view`], which the CLI's pictures use
//! too; the framing is done here with three-d's camera):
//!
//! - a goal net is seen from behind the goal, to one side and above, so that the net is
//!   always between the camera and the ball: the ball never hides the springs' load colours
//!   or the first tears ([`goal_orbit`]);
//! - a sea is seen looking along the crests of its waves, from 40° above, at 20 ball radii
//!   from the beach ball, which the camera then follows: a crest does not stand between the
//!   camera and the ball, and the ball is about 50 pixels across in a 360-pixel-high window
//!   ([`sea_orbit`]).
//!
//! Pure maths (three-d's camera needs no GL context), so it is tested alone.

use deforma::scene::{Scene, SceneKind};
use deforma::waves::Wave;
use deforma::Simulation;
use three_d::{degrees, vec3, Camera, InnerSpace, Vec3, Viewport};

/// The vertical field of view, degrees.
pub const FOV_DEG: f32 = 40.0;

/// A goal net's camera azimuth, degrees around +y from +z (the side the ball comes from):
/// behind the goal, to its right.
pub const GOAL_AZIMUTH: f32 = deforma::view::GOAL_AZIMUTH as f32;
/// A goal net's camera elevation, degrees above the net's centre.
pub const GOAL_ELEVATION: f32 = deforma::view::GOAL_ELEVATION as f32;
/// A sea's camera elevation, degrees above the ball.
pub const SEA_ELEVATION: f32 = deforma::view::SEA_ELEVATION as f32;
/// A sea's camera distance, in beach-ball radii.
pub const SEA_DISTANCE_RADII: f32 = deforma::view::SEA_DISTANCE_RADII as f32;
/// The narrowest scene view (width over height) the goal net is framed for: the scene part of
/// a 640 × 360 window beside the panel's default width.
pub const MIN_ASPECT: f32 = 1.15;

/// A camera orbiting a target, as the CLI's `--camera AZIMUTH,ELEVATION,DISTANCE` reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    /// Degrees around +y, from +z towards +x.
    pub azimuth: f32,
    /// Degrees above the target's horizontal plane.
    pub elevation: f32,
    /// Units from the target.
    pub distance: f32,
    /// The point looked at.
    pub target: Vec3,
}

impl Orbit {
    /// The eye's position.
    pub fn eye(&self) -> Vec3 {
        let (a, e) = (self.azimuth.to_radians(), self.elevation.to_radians());
        self.target + vec3(e.cos() * a.sin(), e.sin(), e.cos() * a.cos()) * self.distance
    }
}

/// A perspective camera for a viewport.
pub fn camera(viewport: Viewport, pos: Vec3, target: Vec3, far: f32) -> Camera {
    Camera::new_perspective(
        viewport,
        pos,
        target,
        vec3(0.0, 1.0, 0.0),
        degrees(FOV_DEG),
        far * 1e-3,
        far,
    )
}

/// A spectrum sea's view: its elevation, degrees.
pub const SPECTRUM_ELEVATION: f32 = deforma::view::SPECTRUM_ELEVATION as f32;
/// A spectrum sea's view: its distance over a report sea's.
pub const SPECTRUM_DISTANCE_FACTOR: f32 = deforma::view::SPECTRUM_DISTANCE_FACTOR as f32;

/// Where the camera starts for a scene and its simulation: eye, target, far plane.
pub fn home(scene: &Scene, sim: &Simulation) -> (Vec3, Vec3, f32) {
    match scene.kind() {
        SceneKind::Goal => {
            let o = goal_orbit(scene);
            (o.eye(), o.target, o.distance * 20.0)
        }
        SceneKind::Sea => {
            let size = scene.sea.as_ref().map_or([4000.0; 2], |c| c.size);
            let waves = sim.sea().map_or(&[][..], |s| &s.waves[..]);
            let ball = sim.frame().ball.map(|b| (b.centre, b.radius));
            let mut o = sea_orbit(size, waves, ball);
            if sim.sea().is_some_and(|s| s.spectrum.is_some()) {
                // A spectrum sea's waves are many and small beside its swell: farther and
                // lower, so that they and the horizon's sky reflection show.
                o.elevation = SPECTRUM_ELEVATION;
                o.distance *= SPECTRUM_DISTANCE_FACTOR;
            }
            let far = (size[0].max(size[1]) as f32 * 4.0).max(o.distance * 20.0);
            (o.eye(), o.target, far)
        }
    }
}

/// Whether every point projects inside `viewport` seen from `o`, `margin` (a fraction of
/// the half-size) from its edges.
fn frames(o: &Orbit, points: &[Vec3], viewport: Viewport, margin: f32) -> bool {
    let cam = camera(viewport, o.eye(), o.target, o.distance * 20.0);
    let (w, h) = (viewport.width as f32, viewport.height as f32);
    points.iter().all(|&p| {
        let toward = (p - cam.position()).dot(cam.view_direction());
        let px = cam.pixel_at_position(p);
        let (x, y) = (px.x - viewport.x as f32, px.y - viewport.y as f32);
        toward > 0.0
            && (x - w / 2.0).abs() <= (1.0 - margin) * w / 2.0
            && (y - h / 2.0).abs() <= (1.0 - margin) * h / 2.0
    })
}

/// A goal net's camera: from behind the goal ([`GOAL_AZIMUTH`], [`GOAL_ELEVATION`]) at the
/// net's centre, at the nearest distance where the net at rest and the ball's start fit a view
/// of aspect [`MIN_ASPECT`] with a margin.
pub fn goal_orbit(scene: &Scene) -> Orbit {
    let points = deforma::view::goal_points(scene);
    let seen: Vec<Vec3> = points
        .iter()
        .map(|p| vec3(p[0] as f32, p[1] as f32, p[2] as f32))
        .collect();
    let orbit = |distance: f64| Orbit {
        azimuth: GOAL_AZIMUTH,
        elevation: GOAL_ELEVATION,
        distance: distance as f32,
        target: vec3(0.0, 0.0, 0.0),
    };
    let viewport = Viewport::new_at_origo((360.0 * MIN_ASPECT) as u32, 360);
    let fits = |d: f64| frames(&orbit(d), &seen, viewport, 0.08);
    orbit(deforma::view::framing_distance(&points, fits))
}

/// The waves' mean direction of travel near `at` (x, z): the library's rule
/// ([`deforma::view::mean_wave_direction`]).
pub fn mean_wave_direction(waves: &[Wave], at: [f64; 2]) -> Option<[f64; 2]> {
    deforma::view::mean_wave_direction(waves, at)
}

/// A sea's camera: looking along the crests (perpendicular to [`mean_wave_direction`], from
/// the +z side), [`SEA_ELEVATION`] above the beach ball, [`SEA_DISTANCE_RADII`] radii from it;
/// with no ball, at the map's centre from further away.
pub fn sea_orbit(size: [f64; 2], waves: &[Wave], ball: Option<([f64; 3], f64)>) -> Orbit {
    let at = ball.map_or([0.0; 2], |(c, _)| [c[0], c[2]]);
    let azimuth = deforma::view::along_crests(waves, at) as f32;
    match ball {
        Some((c, r)) => Orbit {
            azimuth,
            elevation: SEA_ELEVATION,
            distance: SEA_DISTANCE_RADII * r as f32,
            target: vec3(c[0] as f32, c[1] as f32, c[2] as f32),
        },
        None => Orbit {
            azimuth,
            elevation: SEA_ELEVATION,
            distance: 0.4 * size[0].max(size[1]) as f32,
            target: vec3(0.0, 0.0, 0.0),
        },
    }
}

/// Where a ball of `radius` at `centre` is on screen through `camera`: its centre in window
/// pixels (x right, y up, as three-d gives them) and its projected radius in pixels (a point
/// on its silhouette, sideways from the view direction).
pub fn ball_on_screen(camera: &Camera, centre: Vec3, radius: f32) -> (f32, f32, f32) {
    let c = camera.pixel_at_position(centre);
    let side = camera.right_direction().normalize() * radius;
    let e = camera.pixel_at_position(centre + side);
    (c.x, c.y, (e.x - c.x).hypot(e.y - c.y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_orbit_eye_follows_the_cli_convention() {
        let o = Orbit {
            azimuth: 90.0,
            elevation: 0.0,
            distance: 10.0,
            target: vec3(1.0, 2.0, 3.0),
        };
        assert!((o.eye() - vec3(11.0, 2.0, 3.0)).magnitude() < 1e-4);
        let up = Orbit {
            elevation: 90.0,
            ..o
        };
        assert!((up.eye() - vec3(1.0, 12.0, 3.0)).magnitude() < 1e-4);
    }

    #[test]
    fn the_camera_looks_along_the_crests() {
        let w = Wave::gerstner(50.0, 800.0, 300.0, [1.0, 0.0], 0.5);
        let o = sea_orbit([3000.0; 2], &[w], Some(([0.0; 3], 50.0)));
        // Waves along x: crests along z, so the camera looks along z (azimuth 0).
        assert!(o.azimuth.abs() < 1e-4, "{}", o.azimuth);
        let dir = mean_wave_direction(
            &[
                w,
                Wave {
                    direction: [-1.0, 0.0],
                    ..w
                },
            ],
            [0.0; 2],
        );
        assert_eq!(
            dir,
            Some([1.0, 0.0]),
            "opposite directions, the same crests"
        );
    }
}
