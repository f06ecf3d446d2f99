//! A perspective camera orbiting a target point.
//!
//! `--camera AZIMUTH,ELEVATION,DISTANCE[,TX,TY,TZ]`: the eye sits `DISTANCE` units from the
//! target (the origin unless given), `ELEVATION` degrees above the horizontal xz plane and
//! `AZIMUTH` degrees around +y measured from +z towards +x:
//! `eye = target + DISTANCE (cos e sin a, sin e, cos e cos a)`. It looks at the target with +y up
//! and a vertical field of view of [`FOV_Y_DEG`] degrees.

/// Vertical field of view, degrees.
pub const FOV_Y_DEG: f64 = 40.0;

/// Nothing nearer than this (units) to the eye is drawn.
pub const NEAR: f64 = 1.0;

/// Where the camera is, as the user gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    /// Degrees around +y, from +z towards +x.
    pub azimuth: f64,
    /// Degrees above the horizontal plane (−89 … 89).
    pub elevation: f64,
    /// Eye to target, units (> 0).
    pub distance: f64,
    /// The point looked at.
    pub target: [f64; 3],
}

impl Orbit {
    /// Parses `AZIMUTH,ELEVATION,DISTANCE` or `AZIMUTH,ELEVATION,DISTANCE,TX,TY,TZ`.
    pub fn parse(s: &str) -> Result<Orbit, String> {
        let nums: Result<Vec<f64>, _> = s.split(',').map(|p| p.trim().parse::<f64>()).collect();
        let bad = |why: &str| {
            format!(
                "--camera {s}: {why}; expected AZIMUTH,ELEVATION,DISTANCE[,TX,TY,TZ] (degrees, degrees, units > 0, \
                 elevation within -89..89), e.g. --camera 30,20,1300"
            )
        };
        let nums = nums.map_err(|_| bad("not a list of numbers"))?;
        if nums.len() != 3 && nums.len() != 6 {
            return Err(bad(&format!("{} numbers given", nums.len())));
        }
        if nums.iter().any(|v| !v.is_finite()) {
            return Err(bad("every number must be finite"));
        }
        if nums[2] <= 0.0 {
            return Err(bad("the distance must be > 0"));
        }
        if nums[1].abs() > 89.0 {
            return Err(bad("the elevation must be within -89..89 degrees"));
        }
        let target = if nums.len() == 6 {
            [nums[3], nums[4], nums[5]]
        } else {
            [0.0; 3]
        };
        Ok(Orbit {
            azimuth: nums[0],
            elevation: nums[1],
            distance: nums[2],
            target,
        })
    }

    /// The eye position.
    pub fn eye(&self) -> [f64; 3] {
        let (a, e) = (self.azimuth.to_radians(), self.elevation.to_radians());
        let t = self.target;
        [
            t[0] + self.distance * e.cos() * a.sin(),
            t[1] + self.distance * e.sin(),
            t[2] + self.distance * e.cos() * a.cos(),
        ]
    }
}

/// A camera ready to project points onto an image of a given size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub eye: [f64; 3],
    /// Unit vectors of the view: right, up, forward (towards the target).
    pub right: [f64; 3],
    /// Up on the screen.
    pub up: [f64; 3],
    /// Into the screen.
    pub forward: [f64; 3],
    /// Focal length in pixels.
    pub focal: f64,
    /// Image centre, pixels.
    pub centre: [f64; 2],
}

/// A projected point: pixel position (x right, y down) and distance along the view direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projected {
    /// Pixel x.
    pub x: f64,
    /// Pixel y.
    pub y: f64,
    /// View depth, units (> [`NEAR`]).
    pub depth: f64,
}

impl Camera {
    /// The camera of an orbit for an image of `width × height` pixels.
    pub fn new(orbit: &Orbit, width: usize, height: usize) -> Camera {
        let eye = orbit.eye();
        let forward = normalize(sub(orbit.target, eye));
        let right = normalize(cross(forward, [0.0, 1.0, 0.0]));
        let up = cross(right, forward);
        let focal = 0.5 * height as f64 / (0.5 * FOV_Y_DEG.to_radians()).tan();
        Camera {
            eye,
            right,
            up,
            forward,
            focal,
            centre: [0.5 * width as f64, 0.5 * height as f64],
        }
    }

    /// Where `p` lands on the image; `None` if it is not in front of the near plane.
    pub fn project(&self, p: [f64; 3]) -> Option<Projected> {
        let v = sub(p, self.eye);
        let depth = dot(v, self.forward);
        if depth <= NEAR {
            return None;
        }
        Some(Projected {
            x: self.centre[0] + self.focal * dot(v, self.right) / depth,
            y: self.centre[1] - self.focal * dot(v, self.up) / depth,
            depth,
        })
    }

    /// The unit direction of the view ray through image point (x, y).
    pub fn ray(&self, x: f64, y: f64) -> [f64; 3] {
        let (u, v) = (x - self.centre[0], self.centre[1] - y);
        normalize([
            self.focal * self.forward[0] + u * self.right[0] + v * self.up[0],
            self.focal * self.forward[1] + u * self.right[1] + v * self.up[1],
            self.focal * self.forward[2] + u * self.right[2] + v * self.up[2],
        ])
    }

    /// The direction from `p` to the eye, unit length.
    pub fn towards_eye(&self, p: [f64; 3]) -> [f64; 3] {
        normalize(sub(self.eye, p))
    }
}

/// a − b.
pub fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// a · b.
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// a × b.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// a / |a| (a itself if it is zero).
pub fn normalize(a: [f64; 3]) -> [f64; 3] {
    let l = dot(a, a).sqrt();
    if l > 0.0 {
        [a[0] / l, a[1] / l, a[2] / l]
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_projects_to_the_centre_and_up_is_up() {
        let o = Orbit::parse("30,20,1000").unwrap();
        let cam = Camera::new(&o, 640, 360);
        let c = cam.project([0.0; 3]).unwrap();
        assert!((c.x - 320.0).abs() < 1e-9 && (c.y - 180.0).abs() < 1e-9);
        assert!((c.depth - 1000.0).abs() < 1e-9);
        let above = cam.project([0.0, 100.0, 0.0]).unwrap();
        assert!(above.y < c.y);
        // Azimuth 90° puts the eye on +x: a point at +z is then on the left.
        let side = Camera::new(&Orbit::parse("90,0,1000").unwrap(), 640, 360);
        assert!(side.project([0.0, 0.0, 100.0]).unwrap().x < 320.0);
    }

    #[test]
    fn bad_cameras_are_refused() {
        for s in ["1,2", "a,b,c", "0,0,0", "0,95,10", "0,0,inf", "1,2,3,4"] {
            assert!(Orbit::parse(s).is_err(), "{s}");
        }
        assert_eq!(Orbit::parse("0,0,5,1,2,3").unwrap().target, [1.0, 2.0, 3.0]);
    }
}
