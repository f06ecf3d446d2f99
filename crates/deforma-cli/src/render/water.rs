//! How water looks, in one place for every sea (the report's waves and the spectrum seas): a
//! sky gradient by the elevation of the view ray, the water's Fresnel reflection of that sky
//! (Schlick's approximation, water's F₀ = 0.02), its own deep colour under it, the sun's
//! specular highlight, and foam where the horizontal displacement gathers the surface
//! together: where the Jacobian det ∂(x, z)/∂(x₀, z₀) of the map falls below [`FOAM_START`]
//! (1 is undisturbed; 0 is a fold).

use super::camera::{dot, normalize, Camera};
use super::paint::SUN;
use super::raster::{mix, Canvas, Rgb};

/// The sky at the zenith.
pub const ZENITH: Rgb = [0.20, 0.42, 0.78];
/// The sky at the horizon (a light haze).
pub const HORIZON: Rgb = [0.70, 0.80, 0.92];
/// Water seen straight down, in the shade: what comes up from below the surface.
pub const DEEP: Rgb = [0.015, 0.11, 0.20];
/// Light scattered back near the crests, where the water is thin.
pub const SCATTER: Rgb = [0.05, 0.36, 0.40];
/// Foam.
pub const FOAM: Rgb = [0.93, 0.95, 0.97];
/// Jacobian at which foam starts.
pub const FOAM_START: f64 = 0.55;
/// Jacobian at which the foam is whole.
pub const FOAM_FULL: f64 = 0.15;
/// Water's reflectance at normal incidence ((n − 1) / (n + 1))², n = 1.33.
pub const F0: f64 = 0.02;

/// The sky seen along unit direction `d` (up is +y): the zenith-to-horizon gradient, the
/// sun's glow and disc; below the horizon, the far sea under the haze.
pub fn sky(d: [f64; 3]) -> Rgb {
    let el = d[1];
    let base = if el >= 0.0 {
        let t = (1.0 - el).powi(3) as f32;
        mix(ZENITH, HORIZON, t)
    } else {
        // The far sea: the horizon's haze over deep water.
        let t = (1.0 + el).powi(8) as f32;
        mix(mix(DEEP, SCATTER, 0.3), HORIZON, 0.85 * t)
    };
    let s = dot(d, SUN).max(0.0);
    let glow = (0.25 * s.powi(8) + 2.5 * s.powf(1200.0)) as f32;
    [base[0] + glow, base[1] + 0.95 * glow, base[2] + 0.8 * glow]
}

/// Paints the background: each row of `canvas` the sky along the camera's ray through the
/// row's middle.
pub fn paint_sky(canvas: &mut Canvas, cam: &Camera) {
    let (w, h) = (canvas.width, canvas.height);
    for y in 0..h {
        let d = cam.ray(0.5 * w as f64, y as f64 + 0.5);
        let c = sky(d);
        canvas.fill_row(y, c);
    }
    canvas.clear_depth();
}

/// The foam share (0..1) at Jacobian `j`.
pub fn foam(j: f64) -> f32 {
    (((FOAM_START - j) / (FOAM_START - FOAM_FULL)).clamp(0.0, 1.0)) as f32
}

/// The colour of the water at point `p` with unit normal `n`, seen from `eye_dir` (unit,
/// from `p` towards the eye), `crest` in [0, 1] how high on the waves it lies, `j` the
/// map's Jacobian there.
pub fn water(n: [f64; 3], eye_dir: [f64; 3], crest: f32, j: f64) -> Rgb {
    let n = if dot(n, eye_dir) < 0.0 {
        // The back of a fold: shade it as seen from its front.
        [-n[0], -n[1], -n[2]]
    } else {
        n
    };
    let cos = dot(n, eye_dir).clamp(0.0, 1.0);
    let fresnel = (F0 + (1.0 - F0) * (1.0 - cos).powi(5)) as f32;
    // The mirror direction of the view ray.
    let r = normalize([
        2.0 * cos * n[0] - eye_dir[0],
        2.0 * cos * n[1] - eye_dir[1],
        2.0 * cos * n[2] - eye_dir[2],
    ]);
    let reflected = sky([r[0], r[1].abs(), r[2]]);
    let lambert = dot(n, SUN).max(0.0) as f32;
    let body = mix(DEEP, SCATTER, crest * crest * (0.4 + 0.6 * lambert));
    let mut c = mix(body, reflected, fresnel);
    let f = foam(j);
    if f > 0.0 {
        let lit = 0.55 + 0.45 * lambert;
        c = mix(c, [FOAM[0] * lit, FOAM[1] * lit, FOAM[2] * lit], f);
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grazing_water_mirrors_the_sky_and_steep_views_see_into_it() {
        let up = [0.0, 1.0, 0.0];
        let down_view = water(up, [0.0, 1.0, 0.0], 0.0, 1.0);
        let grazing = water(up, normalize([0.0, 0.02, 1.0]), 0.0, 1.0);
        // Seen from above: dark water (2 % reflected); near the horizon: the bright haze.
        assert!(down_view[2] < 0.25, "{down_view:?}");
        assert!(grazing[0] > 0.6 && grazing[2] > 0.7, "{grazing:?}");
    }

    #[test]
    fn foam_follows_the_jacobian() {
        assert_eq!(foam(1.0), 0.0);
        assert_eq!(foam(FOAM_START), 0.0);
        assert_eq!(foam(FOAM_FULL), 1.0);
        assert_eq!(foam(-0.5), 1.0);
        let calm = water([0.0, 1.0, 0.0], [0.0, 1.0, 0.0], 0.5, 0.9);
        let folded = water([0.0, 1.0, 0.0], [0.0, 1.0, 0.0], 0.5, 0.0);
        assert!(folded[0] > 0.5 && calm[0] < 0.1, "{calm:?} {folded:?}");
    }

    #[test]
    fn the_sky_is_brighter_at_the_horizon_and_towards_the_sun() {
        let zen = sky([0.0, 1.0, 0.0]);
        let hor = sky([1.0, 0.0, 0.0]);
        assert!(hor[0] > zen[0]);
        let sun = sky(SUN);
        assert!(sun[0] > 2.0, "{sun:?}");
    }
}
