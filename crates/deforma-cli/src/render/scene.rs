//! What a picture shows: a [`Frame`] drawn in world space (the sea surface, the net, the ball,
//! whichever the frame has), and the caption's lines.

use deforma::sim::NetFrame;
use deforma::waves::HeightMap;
use deforma::{Frame, Simulation};
use rayon::prelude::*;

use super::paint::{tension_colour, Painter};
use super::raster::Rgb;
use super::water;

/// Pinned particles.
pub const PINNED: Rgb = [1.0, 0.55, 0.12];

/// Draws `frame` on the painter's canvas, lines `lw` canvas pixels wide: the sky over a sea
/// (the view rays' own), a night over a net; then the sea surface, the net (on a floor grid)
/// and the ball.
pub fn draw(p: &mut Painter, frame: &Frame<'_>, lw: f32) {
    if frame.sea.is_some() {
        water::paint_sky(&mut p.canvas, &p.cam);
    } else {
        p.canvas
            .clear_gradient([0.10, 0.12, 0.17], [0.20, 0.23, 0.29]);
    }
    if let Some(map) = frame.sea {
        sea(p, map);
    }
    if let Some(n) = &frame.net {
        net(p, n, lw);
    }
    if let Some(b) = &frame.ball {
        p.beach_ball(b.centre, b.radius, b.rotation);
    }
}

/// The net's floor grid, its live springs coloured by their load, its pinned particles.
fn net(p: &mut Painter, frame: &NetFrame<'_>, lw: f32) {
    let net = frame.net;
    let pos = |i: usize| frame.position(i);
    // A floor grid under the net, for depth.
    let floor = net.rest_position(0, 0)[1] - 0.5 * net.spacing[1];
    let half = 1.6 * (net.rest_position(net.nx - 1, 0)[0]).abs().max(200.0);
    let step = nice_step(half / 8.0);
    let n = (half / step).ceil() as i64;
    // The grid's edge lines bound it: it spans ±n steps.
    let half = n as f64 * step;
    let grid = [0.26, 0.29, 0.35];
    for k in -n..=n {
        let c = k as f64 * step;
        p.line([c, floor, -half], [c, floor, half], grid, lw * 0.7);
        p.line([-half, floor, c], [half, floor, c], grid, lw * 0.7);
    }
    // Springs, coloured by their load: tension relative to the break force (or strain relative
    // to 50 % when springs cannot break).
    frame.for_each_spring(|a, b, load| {
        p.line(pos(a), pos(b), tension_colour(load), lw);
    });
    for (i, &pinned) in net.pinned.iter().enumerate() {
        if pinned {
            p.marker(pos(i), PINNED, lw * 1.4);
        }
    }
}

/// The lowest and highest point of the surface.
fn height_range(map: &HeightMap) -> (f64, f64) {
    let n = map.nx * map.nz;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &y in &map.pos[1][..n] {
        lo = lo.min(y);
        hi = hi.max(y);
    }
    (lo, hi)
}

/// The sea surface as water ([`water::water`]: the sky's Fresnel reflection over the water's
/// own colour, the sun's highlight, foam where the map's Jacobian is low), per vertex.
fn sea(p: &mut Painter, map: &HeightMap) {
    let n = map.nx * map.nz;
    let (lo, hi) = height_range(map);
    let span = (hi - lo).max(1e-9);
    let shading = &*p;
    let colours: Vec<Rgb> = (0..n)
        .into_par_iter()
        .map(|k| {
            let q = map.position(k);
            let nn = [map.normal[0][k], map.normal[1][k], map.normal[2][k]];
            let crest = ((q[1] - lo) / span) as f32;
            water::water(nn, shading.cam.towards_eye(q), crest, map.jacobian[k])
        })
        .collect();
    for tri in map.triangles() {
        p.triangle(tri.map(|k| map.position(k)), tri.map(|k| colours[k]));
    }
}

/// The caption of a picture of `frame` of a run of `scene_name`: the time and what is drawn,
/// then the key figures (for a goal run, some of them the simulation's: `sim`).
pub fn caption_lines(scene_name: &str, frame: &Frame<'_>, sim: &Simulation) -> Vec<String> {
    let speed = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let mut lines = Vec::new();
    if let (Some(net), Some(g)) = (&frame.net, sim.goal()) {
        let b = frame.ball.expect("a goal frame has its ball");
        lines.push(format!(
            "{scene_name}  t = {:.3} s  {} {}x{}",
            frame.time,
            net.net.layout.name(),
            net.net.nx,
            net.net.ny,
        ));
        lines.push(format!(
            "ball z {:.1} speed {:.1}  contacts {}  broken {}/{}  defl {:.1}",
            b.centre[2],
            speed(b.velocity),
            net.contacts,
            net.broken,
            g.initial_springs(),
            g.deflection()
        ));
    }
    if let (Some(map), Some(s)) = (frame.sea, sim.sea()) {
        let waves = s.waves.len();
        if let Some(sp) = &s.spectrum {
            lines.push(format!(
                "{scene_name}  t = {:.3} s  {} Hs {:.0} on {}x{}",
                frame.time,
                sp.spectrum.kind.name(),
                4.0 * sp.m0.sqrt(),
                sp.n[0],
                sp.n[1],
            ));
        } else {
            lines.push(format!(
                "{scene_name}  t = {:.3} s  {} wave{} on {}x{}",
                frame.time,
                waves,
                if waves == 1 { "" } else { "s" },
                map.nx,
                map.nz,
            ));
        }
        let (lo, hi) = height_range(map);
        let mut second = format!("height {:.1} .. {:.1}", lo, hi);
        if let Some(b) = &frame.ball {
            second.push_str(&format!(
                "  ball y {:.1} speed {:.1}",
                b.centre[1],
                speed(b.velocity)
            ));
        }
        lines.push(second);
    }
    lines
}

/// 1, 2 or 5 times a power of ten, at least `x`.
fn nice_step(x: f64) -> f64 {
    let p = 10f64.powf(x.max(1e-9).log10().floor());
    for m in [1.0, 2.0, 5.0, 10.0] {
        if m * p >= x {
            return m * p;
        }
    }
    10.0 * p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(73.0), 100.0);
        assert_eq!(nice_step(12.0), 20.0);
        assert_eq!(nice_step(5.0), 5.0);
    }

    #[test]
    fn goal_tilt_is_a_unit_quaternion() {
        let n: f64 = deforma::sim::GOAL_BALL_TILT.iter().map(|v| v * v).sum();
        assert!((n - 1.0).abs() < 1e-3, "{n}");
    }
}
