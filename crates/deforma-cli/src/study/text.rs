//! The study plots' drawing surface: plotters' bitmap backend with its text drawn by us.
//!
//! plotters 0.3.7 lays text out with ab_glyph but places each glyph's outline at the pen
//! position, dropping the glyph's left side bearing (its rasterized bounds' left edge): narrow
//! and wide letters then sit unevenly ("ma x deflection"). [`Plotting`] wraps the bitmap
//! backend and draws text itself, each glyph at pen + kerning + its own bearing, with the same
//! vertical placement, anchors, rotations and layout box as plotters, so nothing else moves.

use ab_glyph::{Font, FontRef, ScaleFont};
use plotters::backend::BitMapBackend;
use plotters::prelude::DrawingBackend;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};

/// A bitmap backend whose text keeps each glyph's side bearing.
pub struct Plotting<'a> {
    inner: BitMapBackend<'a>,
    font: FontRef<'static>,
}

type Error<'a> = DrawingErrorKind<<BitMapBackend<'a> as DrawingBackend>::ErrorType>;

impl<'a> Plotting<'a> {
    /// `inner`, with text in `font` (a TrueType file's bytes).
    pub fn new(inner: BitMapBackend<'a>, font: &'static [u8]) -> Result<Self, String> {
        let font = FontRef::try_from_slice(font).map_err(|_| "the committed font does not load")?;
        Ok(Plotting { inner, font })
    }
}

/// Calls `put(x, y, coverage)` for every pixel of `text` in `font` at `size` pixels, laid out
/// from x = 0 with each glyph at its pen position plus its left side bearing; y as plotters
/// places it (a glyph's top at size / 2 plus its rasterized top relative to the baseline).
pub fn glyph_pixels(font: &FontRef<'_>, size: f32, text: &str, mut put: impl FnMut(i32, i32, f32)) {
    let scaled = font.as_scaled(size);
    let mut pen = 0f32;
    let mut prev = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            pen += scaled.kern(p, id);
        }
        prev = Some(id);
        let glyph = id.with_scale_and_position(size, ab_glyph::point(pen, 0.0));
        if let Some(q) = scaled.outline_glyph(glyph) {
            let rect = q.px_bounds();
            let (x0, y0) = (rect.min.x as i32, (size / 2.0 + rect.min.y) as i32);
            q.draw(|x, y, cov| put(x0 + x as i32, y0 + y as i32, cov));
        }
        pen += scaled.h_advance(id);
    }
}

impl<'a> DrawingBackend for Plotting<'a> {
    type ErrorType = <BitMapBackend<'a> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), Error<'a>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), Error<'a>> {
        self.inner.present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result<(), Error<'a>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), Error<'a>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), Error<'a>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), Error<'a>> {
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), Error<'a>> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), Error<'a>> {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), Error<'a>> {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn draw_text<T: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &T,
        pos: BackendCoord,
    ) -> Result<(), Error<'a>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        // The box, anchors and transform exactly as plotters' own text drawing has them.
        let ((min_x, min_y), (max_x, max_y)) = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (width, height) = (max_x - min_x, max_y - min_y);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -width,
            HPos::Center => -width / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        let trans = style.transform();
        let (w, h) = self.get_size();
        let mut result = Ok(());
        let font = self.font.clone();
        glyph_pixels(&font, style.size() as f32, text, |x, y, cov| {
            let (x, y) = trans.transform(x + dx - min_x, y + dy - min_y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if result.is_ok() && x >= 0 && x < w as i32 && y >= 0 && y < h as i32 {
                let c = BackendColor {
                    alpha: color.alpha * f64::from(cov.clamp(0.0, 1.0)),
                    rgb: color.rgb,
                };
                result = self.inner.draw_pixel((x, y), c);
            }
        });
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

    /// The leftmost and rightmost inked columns of `text` at `size`.
    fn ink(font: &FontRef<'_>, size: f32, text: &str) -> (i32, i32) {
        let (mut lo, mut hi) = (i32::MAX, i32::MIN);
        glyph_pixels(font, size, text, |x, _, c| {
            if c > 0.5 {
                lo = lo.min(x);
                hi = hi.max(x);
            }
        });
        (lo, hi)
    }

    #[test]
    fn each_glyph_keeps_its_side_bearing() {
        // Drawn alone from x = 0, a glyph's ink starts at its left side bearing (some pixels
        // at 40 px for these letters), not at 0 as plotters 0.3.7 draws it.
        let font = FontRef::try_from_slice(FONT).unwrap();
        let scaled = font.as_scaled(40.0);
        for c in ['m', 'a', 'x', 'l', 'T', 'o'] {
            let lsb = scaled.h_side_bearing(scaled.glyph_id(c));
            let (lo, _) = ink(&font, 40.0, &c.to_string());
            assert!(
                (lo as f32 - lsb).abs() <= 1.0,
                "{c}: ink from {lo} px, its bearing {lsb:.1} px"
            );
        }
        // "ma x": the space between a's ink and x's ink is the space's advance plus the
        // bearings, as in the font, and "max" has no gap wider than a letter's bearing pair.
        let (m_lo, _) = ink(&font, 40.0, "m");
        let (lo, _) = ink(&font, 40.0, "max");
        assert_eq!(lo, m_lo, "the text starts where its first glyph's ink does");
        let adv = |c| scaled.h_advance(scaled.glyph_id(c));
        let a_right = ink(&font, 40.0, "ma").1;
        let mut x_left = i32::MAX;
        let x0 = adv('m') + adv('a');
        glyph_pixels(&font, 40.0, "max", |x, _, c| {
            if c > 0.5 && x as f32 >= x0 - 0.5 {
                x_left = x_left.min(x);
            }
        });
        let gap = x_left - a_right;
        let want = scaled.h_side_bearing(scaled.glyph_id('x')) + (x0 - a_right as f32) - 1.0;
        assert!(
            (gap as f32 - want).abs() <= 1.5,
            "gap between a and x: {gap} px, the font's {want:.1}"
        );
    }
}
