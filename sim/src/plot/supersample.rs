//! Anti-aliased PNGs: draw at `K` times the size, then average each `K x K` block.
//!
//! `plotters`' bitmap backend anti-aliases only one-pixel lines: wider lines, markers and
//! polygons are filled pixel by pixel, with stair-stepped edges. Rather than write our own
//! anti-aliased primitives, every shape is drawn at `K` times the resolution into an RGB
//! buffer ([`Supersampled`] scales coordinates, stroke widths and radii) and the buffer is
//! reduced by a box filter ([`downsample`]), which gives every edge `K * K + 1` levels of
//! coverage. Text is already anti-aliased by the font rasteriser, so it is laid out at the
//! final size and each of its pixels is drawn as a `K x K` block: after the reduction it is
//! exactly the text a direct drawing gives. The SVG needs none of this: it is vector already.

use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

/// The oversampling factor.
pub(crate) const K: u32 = 3;

/// A backend that presents a `w x h` surface and draws on `inner`, `K` times as large.
pub(crate) struct Supersampled<B> {
    inner: B,
    size: (u32, u32),
}

impl<B: DrawingBackend> Supersampled<B> {
    /// Wraps `inner`, whose size must be `K` times `size` in each direction.
    pub(crate) fn new(inner: B, size: (u32, u32)) -> Self {
        Self { inner, size }
    }
}

/// A style with its stroke width scaled by `K`.
struct Wide<'a, S>(&'a S);

impl<S: BackendStyle> BackendStyle for Wide<'_, S> {
    fn color(&self) -> BackendColor {
        self.0.color()
    }
    fn stroke_width(&self) -> u32 {
        self.0.stroke_width() * K
    }
}

const KI: i32 = K as i32;

/// Centre of a final pixel's block.
fn up((x, y): BackendCoord) -> BackendCoord {
    (x * KI + KI / 2, y * KI + KI / 2)
}

impl<B: DrawingBackend> DrawingBackend for Supersampled<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }
    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.ensure_prepared()
    }
    fn present(&mut self) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.present()
    }
    fn draw_pixel(
        &mut self,
        (x, y): BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        // The bitmap backend fills a rectangle up to, not including, its lower right corner.
        let ul = (x * KI, y * KI);
        let br = (ul.0 + KI, ul.1 + KI);
        self.inner.draw_rect(ul, br, &color, true)
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.draw_line(up(from), up(to), &Wide(style))
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        ul: BackendCoord,
        br: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        if fill {
            // Filled up to, not including, the lower right corner, as the bitmap backend does.
            let (a, b) = ((ul.0 * KI, ul.1 * KI), (br.0 * KI, br.1 * KI));
            self.inner.draw_rect(a, b, style, true)
        } else {
            let (a, b) = (up(ul), up(br));
            let corners = [a, (b.0, a.1), b, (a.0, b.1), a];
            self.inner.draw_path(corners, &Wide(style))
        }
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.draw_path(path.into_iter().map(up), &Wide(style))
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner
            .draw_circle(up(center), radius * K, &Wide(style), fill)
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.fill_polygon(vert.into_iter().map(up), style)
    }
    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        // As `plotters`' default text drawing, with each pixel drawn as a block.
        if style.color().alpha == 0.0 {
            return Ok(());
        }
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
        let (w, h) = self.size;
        let drawn = style.draw(text, (0, 0), |x, y, color| {
            let (x, y) = trans.transform(x + dx - min_x, y + dy - min_y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && x < w as i32 && y >= 0 && y < h as i32 {
                self.draw_pixel((x, y), color)
            } else {
                Ok(())
            }
        });
        drawn.map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?
    }
}

/// Averages each `K x K` block of an RGB buffer of `(w * K) x (h * K)` pixels into a `w x h` one.
pub(crate) fn downsample(big: &[u8], (w, h): (u32, u32)) -> Vec<u8> {
    let (w, h, k) = (w as usize, h as usize, K as usize);
    let big_w = w * k;
    let mut out = vec![0u8; w * h * 3];
    for y in 0..h {
        for x in 0..w {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..k {
                    let row = (y * k + dy) * big_w;
                    for dx in 0..k {
                        sum += u32::from(big[(row + x * k + dx) * 3 + c]);
                    }
                }
                let n = (k * k) as u32;
                out[(y * w + x) * 3 + c] = ((sum + n / 2) / n) as u8;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_block_average_keeps_uniform_colour_and_mixes_edges() {
        let (w, h) = (2u32, 1u32);
        let k = K as usize;
        let mut big = vec![255u8; (w as usize * k) * k * 3];
        // Left final pixel: all black; right one: one sub-pixel of K*K black.
        for y in 0..k {
            for x in 0..k {
                let i = (y * w as usize * k + x) * 3;
                big[i..i + 3].fill(0);
            }
        }
        let i = k * 3;
        big[i..i + 3].fill(0);
        let small = downsample(&big, (w, h));
        assert_eq!(&small[0..3], &[0, 0, 0]);
        let expect = (255.0 * (1.0 - 1.0 / (k * k) as f64)).round() as u8;
        assert_eq!(&small[3..6], &[expect; 3]);
        let _ = h;
    }
}
