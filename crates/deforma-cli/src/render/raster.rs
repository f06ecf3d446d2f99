//! A small software rasterizer: a colour buffer and an inverse-depth buffer, depth-tested
//! Gouraud triangles, lines drawn as thin screen-space quads, and a box-filter downsample that
//! turns a supersampled canvas into the final anti-aliased image.

/// A linear RGB colour, each channel in [0, 1].
pub type Rgb = [f32; 3];

/// A vertex on the screen: pixel coordinates (x right, y down), inverse view depth `w` (1 /
/// distance along the view direction: larger is nearer, and it is affine in screen space, so it
/// interpolates exactly), and a colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScreenVertex {
    /// Pixel x, right.
    pub x: f32,
    /// Pixel y, down.
    pub y: f32,
    /// 1 / view depth.
    pub w: f32,
    /// Colour.
    pub c: Rgb,
}

/// A canvas being drawn: colour and inverse depth per pixel.
pub struct Canvas {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    color: Vec<Rgb>,
    depth: Vec<f32>,
}

impl Canvas {
    /// A canvas of `width × height`, black, with nothing drawn.
    pub fn new(width: usize, height: usize) -> Canvas {
        Canvas {
            width,
            height,
            color: vec![[0.0; 3]; width * height],
            depth: vec![0.0; width * height],
        }
    }

    /// Clears depth and fills the colour with a vertical gradient from `top` to `bottom`.
    pub fn clear_gradient(&mut self, top: Rgb, bottom: Rgb) {
        let h = self.height.max(2) as f32 - 1.0;
        for (y, row) in self.color.chunks_mut(self.width).enumerate() {
            let t = y as f32 / h;
            let c = mix(top, bottom, t);
            row.fill(c);
        }
        self.depth.fill(0.0);
    }

    /// Fills row `y` with colour `c` (depth untouched).
    pub fn fill_row(&mut self, y: usize, c: Rgb) {
        let w = self.width;
        self.color[y * w..(y + 1) * w].fill(c);
    }

    /// Clears the depth buffer: nothing drawn yet.
    pub fn clear_depth(&mut self) {
        self.depth.fill(0.0);
    }

    /// The colour at pixel (x, y).
    #[cfg(test)]
    pub fn pixel(&self, x: usize, y: usize) -> Rgb {
        self.color[y * self.width + x]
    }

    /// Fills a triangle, depth-tested, with its vertex colours interpolated (Gouraud).
    /// Either winding is drawn. Pixel centres are sampled at (x + ½, y + ½).
    pub fn triangle(&mut self, a: ScreenVertex, b: ScreenVertex, c: ScreenVertex) {
        let area = edge(a.x, a.y, b.x, b.y, c.x, c.y);
        if !area.is_finite() || area.abs() < 1e-8 {
            return;
        }
        let inv = 1.0 / area;
        let min_x = a.x.min(b.x).min(c.x).floor().max(0.0) as i64;
        let max_x = (a.x.max(b.x).max(c.x).ceil() as i64).min(self.width as i64 - 1);
        let min_y = a.y.min(b.y).min(c.y).floor().max(0.0) as i64;
        let max_y = (a.y.max(b.y).max(c.y).ceil() as i64).min(self.height as i64 - 1);
        if min_x > max_x || min_y > max_y {
            return;
        }
        // Barycentric weights, normalised by the signed area so either winding works, are
        // affine in the pixel position: l = gx * x + gy * y + c, stepped by gx along a row.
        let coeff = |p: &ScreenVertex, q: &ScreenVertex| {
            // edge(p, q, x, y) = (q.x - p.x)(y - p.y) - (q.y - p.y)(x - p.x)
            let gx = -(q.y - p.y) * inv;
            let gy = (q.x - p.x) * inv;
            (gx, gy, -(gx * p.x + gy * p.y))
        };
        let (g0x, g0y, c0) = coeff(&b, &c);
        let (g1x, g1y, c1) = coeff(&c, &a);
        for y in min_y..=max_y {
            let py = y as f32 + 0.5;
            let row = y as usize * self.width;
            let px0 = min_x as f32 + 0.5;
            let mut l0 = g0x * px0 + g0y * py + c0;
            let mut l1 = g1x * px0 + g1y * py + c1;
            for x in min_x..=max_x {
                let l2 = 1.0 - l0 - l1;
                if l0 >= 0.0 && l1 >= 0.0 && l2 >= 0.0 {
                    let w = l0 * a.w + l1 * b.w + l2 * c.w;
                    let i = row + x as usize;
                    if w > self.depth[i] {
                        self.depth[i] = w;
                        self.color[i] = [
                            l0 * a.c[0] + l1 * b.c[0] + l2 * c.c[0],
                            l0 * a.c[1] + l1 * b.c[1] + l2 * c.c[1],
                            l0 * a.c[2] + l1 * b.c[2] + l2 * c.c[2],
                        ];
                    }
                }
                l0 += g0x;
                l1 += g1x;
            }
        }
    }

    /// Draws a line `width` pixels wide from `a` to `b`, depth-tested, with `a`'s colour.
    /// It walks the line's major axis one pixel at a time and fills, at each step, the run of
    /// pixels across it whose centres lie within half the width of the line (so the cost is
    /// its length times its width, whatever its direction), its ends extended by half the
    /// width so joints close. Inverse depth is interpolated along it; `bias` (a fraction)
    /// pulls it towards the viewer so that it wins over a surface it lies on.
    pub fn line(&mut self, a: ScreenVertex, b: ScreenVertex, width: f32, bias: f32) {
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        if !(dx.is_finite() && dy.is_finite()) {
            return;
        }
        let h = 0.5 * width;
        let steep = dy.abs() > dx.abs();
        // Work in (u, v): u the major axis, v the minor one.
        let (au, av, bu, bv) = if steep {
            (a.y, a.x, b.y, b.x)
        } else {
            (a.x, a.y, b.x, b.y)
        };
        let (a, b, au, av, bu, bv) = if au <= bu {
            (a, b, au, av, bu, bv)
        } else {
            (b, a, bu, bv, au, av)
        };
        let du = bu - au;
        let slope = if du > 1e-6 { (bv - av) / du } else { 0.0 };
        // Half the run across the major axis: h / cos of the line's angle to it.
        let half = h * (1.0 + slope * slope).sqrt();
        let (umax, vmax) = if steep {
            (self.height, self.width)
        } else {
            (self.width, self.height)
        };
        let u0 = ((au - h).floor().max(0.0)) as i64;
        let u1 = ((bu + h).ceil() as i64).min(umax as i64 - 1);
        let lift = 1.0 + bias;
        for u in u0..=u1 {
            let pu = u as f32 + 0.5;
            let t = if du > 1e-6 {
                ((pu - au) / du).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let vc = av + (pu - au) * slope;
            let w = (a.w + (b.w - a.w) * t) * lift;
            let v0 = ((vc - half - 0.5).ceil().max(0.0)) as i64;
            let v1 = ((vc + half - 0.5).floor() as i64).min(vmax as i64 - 1);
            for v in v0..=v1 {
                let (x, y) = if steep { (v, u) } else { (u, v) };
                let i = y as usize * self.width + x as usize;
                if w > self.depth[i] {
                    self.depth[i] = w;
                    self.color[i] = a.c;
                }
            }
        }
    }

    /// A filled disc of `radius` pixels around `v`, depth-tested at `v`'s depth.
    pub fn disc(&mut self, v: ScreenVertex, radius: f32, bias: f32) {
        let w = v.w * (1.0 + bias);
        let min_x = (v.x - radius).floor().max(0.0) as i64;
        let max_x = ((v.x + radius).ceil() as i64).min(self.width as i64 - 1);
        let min_y = (v.y - radius).floor().max(0.0) as i64;
        let max_y = ((v.y + radius).ceil() as i64).min(self.height as i64 - 1);
        for y in min_y..=max_y {
            for x in min_x..=max_x {
                let (px, py) = (x as f32 + 0.5 - v.x, y as f32 + 0.5 - v.y);
                if px * px + py * py <= radius * radius {
                    let i = y as usize * self.width + x as usize;
                    if w > self.depth[i] {
                        self.depth[i] = w;
                        self.color[i] = v.c;
                    }
                }
            }
        }
    }

    /// The canvas averaged over `factor × factor` blocks (supersampling anti-aliasing), as an
    /// 8-bit image. The canvas's size must be a multiple of `factor`.
    pub fn downsample(&self, factor: usize) -> Image {
        let (w, h) = (self.width / factor, self.height / factor);
        let mut rgb = vec![0u8; w * h * 3];
        let norm = 1.0 / (factor * factor) as f32;
        for y in 0..h {
            for x in 0..w {
                let mut s = [0.0f32; 3];
                for sy in 0..factor {
                    let row = (y * factor + sy) * self.width + x * factor;
                    for c in &self.color[row..row + factor] {
                        s[0] += c[0];
                        s[1] += c[1];
                        s[2] += c[2];
                    }
                }
                let o = (y * w + x) * 3;
                for (dst, v) in rgb[o..o + 3].iter_mut().zip(s) {
                    *dst = to_byte(v * norm);
                }
            }
        }
        Image {
            width: w,
            height: h,
            rgb,
        }
    }
}

/// An 8-bit RGB image, rows top-down.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Interleaved R, G, B bytes, `width * height * 3` of them.
    pub rgb: Vec<u8>,
}

impl Image {
    /// The colour at pixel (x, y).
    #[cfg(test)]
    pub fn get(&self, x: usize, y: usize) -> [u8; 3] {
        let o = (y * self.width + x) * 3;
        [self.rgb[o], self.rgb[o + 1], self.rgb[o + 2]]
    }

    /// Sets pixel (x, y) if it is inside the image.
    pub fn put(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            let o = (y as usize * self.width + x as usize) * 3;
            self.rgb[o..o + 3].copy_from_slice(&c);
        }
    }

    /// Blends a rectangle towards `c` by `alpha` (a translucent box behind a caption).
    pub fn shade_rect(
        &mut self,
        x0: usize,
        y0: usize,
        x1: usize,
        y1: usize,
        c: [u8; 3],
        alpha: f32,
    ) {
        for y in y0..y1.min(self.height) {
            for x in x0..x1.min(self.width) {
                let o = (y * self.width + x) * 3;
                for (dst, &ck) in self.rgb[o..o + 3].iter_mut().zip(&c) {
                    let v = *dst as f32 * (1.0 - alpha) + ck as f32 * alpha;
                    *dst = v.round().clamp(0.0, 255.0) as u8;
                }
            }
        }
    }
}

/// Linear interpolation between two colours.
pub fn mix(a: Rgb, b: Rgb, t: f32) -> Rgb {
    [
        a[0] + (b[0] - a[0]) * t,
        a[1] + (b[1] - a[1]) * t,
        a[2] + (b[2] - a[2]) * t,
    ]
}

/// A colour scaled by `s`.
pub fn scale(a: Rgb, s: f32) -> Rgb {
    [a[0] * s, a[1] * s, a[2] * s]
}

fn to_byte(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Twice the signed area of (a, b, p): positive when p is left of a→b in a y-down frame.
#[inline]
fn edge(ax: f32, ay: f32, bx: f32, by: f32, px: f32, py: f32) -> f32 {
    (bx - ax) * (py - ay) - (by - ay) * (px - ax)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f32, y: f32, w: f32, c: Rgb) -> ScreenVertex {
        ScreenVertex { x, y, w, c }
    }

    #[test]
    fn triangle_covers_its_inside_and_not_its_outside() {
        let mut cv = Canvas::new(20, 20);
        cv.clear_gradient([0.0; 3], [0.0; 3]);
        cv.triangle(
            v(2.0, 2.0, 1.0, [1.0, 0.0, 0.0]),
            v(18.0, 2.0, 1.0, [1.0, 0.0, 0.0]),
            v(2.0, 18.0, 1.0, [1.0, 0.0, 0.0]),
        );
        assert_eq!(cv.pixel(4, 4), [1.0, 0.0, 0.0]);
        assert_eq!(cv.pixel(17, 17), [0.0, 0.0, 0.0]);
    }

    #[test]
    fn nearer_triangle_wins_whatever_the_order() {
        for order in [false, true] {
            let mut cv = Canvas::new(10, 10);
            cv.clear_gradient([0.0; 3], [0.0; 3]);
            let near = [
                v(0.0, 0.0, 2.0, [0.0, 1.0, 0.0]),
                v(10.0, 0.0, 2.0, [0.0, 1.0, 0.0]),
                v(0.0, 10.0, 2.0, [0.0, 1.0, 0.0]),
            ];
            let far = [
                v(0.0, 0.0, 1.0, [0.0, 0.0, 1.0]),
                v(10.0, 0.0, 1.0, [0.0, 0.0, 1.0]),
                v(0.0, 10.0, 1.0, [0.0, 0.0, 1.0]),
            ];
            let (first, second) = if order { (near, far) } else { (far, near) };
            cv.triangle(first[0], first[1], first[2]);
            cv.triangle(second[0], second[1], second[2]);
            assert_eq!(cv.pixel(2, 2), [0.0, 1.0, 0.0]);
        }
    }

    #[test]
    fn gouraud_interpolates_colours() {
        let mut cv = Canvas::new(100, 4);
        cv.clear_gradient([0.0; 3], [0.0; 3]);
        let (a, b) = ([0.0, 0.0, 0.0], [1.0, 1.0, 1.0]);
        cv.triangle(
            v(0.0, 0.0, 1.0, a),
            v(100.0, 0.0, 1.0, b),
            v(100.0, 40.0, 1.0, b),
        );
        cv.triangle(
            v(0.0, 0.0, 1.0, a),
            v(100.0, 40.0, 1.0, b),
            v(0.0, 40.0, 1.0, a),
        );
        let mid = cv.pixel(49, 1)[0];
        assert!((mid - 0.495).abs() < 0.01, "{mid}");
    }

    #[test]
    fn lines_cover_their_width_in_every_direction() {
        for (a, b) in [
            ((2.0, 10.0), (18.0, 10.0)),
            ((10.0, 2.0), (10.0, 18.0)),
            ((3.0, 3.0), (17.0, 17.0)),
        ] {
            let mut cv = Canvas::new(20, 20);
            cv.clear_gradient([0.0; 3], [0.0; 3]);
            cv.line(
                v(a.0, a.1, 1.0, [1.0; 3]),
                v(b.0, b.1, 1.0, [1.0; 3]),
                2.0,
                0.0,
            );
            let lit = cv.color.iter().filter(|c| c[0] > 0.0).count() as f32;
            // About length × width pixels (the ends add half a width each).
            let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
            assert!(
                (lit - 2.0 * (len + 2.0)).abs() < 0.2 * lit,
                "{lit} for length {len}"
            );
            assert_eq!(cv.pixel(10, 10), [1.0; 3]);
            assert_eq!(cv.pixel(1, 18), [0.0; 3]);
        }
    }

    #[test]
    fn downsample_averages_blocks() {
        let mut cv = Canvas::new(4, 2);
        cv.clear_gradient([0.0; 3], [0.0; 3]);
        cv.disc(v(0.5, 0.5, 1.0, [1.0, 1.0, 1.0]), 0.1, 0.0);
        let img = cv.downsample(2);
        assert_eq!((img.width, img.height), (2, 1));
        assert_eq!(img.get(0, 0), [64, 64, 64]);
        assert_eq!(img.get(1, 0), [0, 0, 0]);
    }
}
