//! Anti-aliased PNGs: draw at `K` times the size, then average each `K x K` block.
//!
//! `plotters`' bitmap backend anti-aliases only one-pixel lines: wider lines, markers and
//! polygons are filled pixel by pixel, with stair-stepped edges, at whole-pixel positions.
//! Rather than write our own anti-aliased primitives, the PNG is drawn into an RGB buffer `K`
//! times as wide and high, with every length and font size scaled by `K` (the drawing code
//! takes a `Scale`), so positions are resolved to `1/K` pixel; [`downsample`] then averages
//! each `K x K` block (a box filter), which gives every edge `K * K + 1` levels of coverage.
//! The cost is `K * K` times the pixels while drawing (about 30 MB for a 900 x 1300 figure at
//! `K = 3`). The SVG needs none of this: it is vector already.

/// The oversampling factor.
pub(crate) const K: u32 = 3;

/// Averages each `K x K` block of an RGB buffer of `(w * K) x (h * K)` pixels into a `w x h` one.
pub(crate) fn downsample(big: &[u8], (w, h): (u32, u32)) -> Vec<u8> {
    let (w, h, k) = (w as usize, h as usize, K as usize);
    let big_w = w * k;
    let n = (k * k) as u32;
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
        let k = K as usize;
        let w = 2usize;
        let mut big = vec![255u8; (w * k) * k * 3];
        // Left final pixel: all black; right one: one sub-pixel of K*K black.
        for y in 0..k {
            for x in 0..k {
                let i = (y * w * k + x) * 3;
                big[i..i + 3].fill(0);
            }
        }
        let i = k * 3;
        big[i..i + 3].fill(0);
        let small = downsample(&big, (w as u32, 1));
        assert_eq!(&small[0..3], &[0, 0, 0]);
        let expect = (255.0 * (1.0 - 1.0 / (k * k) as f64)).round() as u8;
        assert_eq!(&small[3..6], &[expect; 3]);
    }
}
