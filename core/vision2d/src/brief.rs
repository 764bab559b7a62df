//! BRIEF-256 (Calonder et al., ECCV 2010): 256 binary intensity comparisons between point pairs drawn once
//! i.i.d. Gaussian (σ² = S²/25) in an S×S = 48×48 patch of the σ = 2 smoothed image, packed in 32 bytes.

use self::normal::gaussian;
use crate::Error;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The side S of the square patch the tests are drawn in.
pub const PATCH_SIZE: usize = 48;
/// The number of binary tests (descriptor bits).
pub const BRIEF_PAIRS: usize = 256;

/// A 256-bit BRIEF descriptor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct Descriptor(pub [u64; 4]);

impl Descriptor {
    /// The number of differing bits.
    #[inline(always)]
    pub fn hamming(&self, other: &Descriptor) -> u32 {
        (0..4).map(|i| (self.0[i] ^ other.0[i]).count_ones()).sum()
    }
}

/// The 256 test-point pairs, as integer offsets from the keypoint within ±(S/2 − 1).
#[derive(Clone, Debug, PartialEq)]
pub struct BriefPattern {
    pairs: Vec<[(i32, i32); 2]>,
}

mod normal {
    use rand::Rng;

    /// One standard normal draw (Box–Muller), so that no extra distribution crate is needed.
    pub fn gaussian(rng: &mut impl Rng) -> f64 {
        let u1: f64 = 1.0 - rng.gen::<f64>();
        let u2: f64 = rng.gen::<f64>();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

impl BriefPattern {
    /// Draws the pattern from a ChaCha8 generator seeded with `seed`: both points of each pair i.i.d.
    /// N(0, S²/25) per coordinate, rounded and clipped to the patch.
    pub fn new(seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let sigma = PATCH_SIZE as f64 / 5.0;
        let limit = (PATCH_SIZE / 2 - 1) as i32;
        let mut draw = || ((gaussian(&mut rng) * sigma).round() as i32).clamp(-limit, limit);
        let pairs = (0..BRIEF_PAIRS)
            .map(|_| [(draw(), draw()), (draw(), draw())])
            .collect();
        Self { pairs }
    }

    /// The pairs `[(x1, y1), (x2, y2)]` as offsets from the keypoint.
    pub fn pairs(&self) -> &[[(i32, i32); 2]] {
        &self.pairs
    }

    /// The distance from a keypoint to the image edge below which no descriptor can be computed.
    pub fn margin() -> usize {
        PATCH_SIZE / 2
    }
}

/// A borrowed 8-bit gray image: `height` rows of `width` pixels, each row starting `stride` bytes after the
/// previous one (the layout of a continuous or padded OpenCV `Mat` of type `CV_8UC1`).
#[derive(Clone, Copy, Debug)]
pub struct GrayView<'a> {
    data: &'a [u8],
    width: usize,
    height: usize,
    stride: usize,
}

impl<'a> GrayView<'a> {
    /// A view of `data`; fails when `stride < width` or the buffer is shorter than the rows need.
    pub fn new(data: &'a [u8], width: usize, height: usize, stride: usize) -> Result<Self, Error> {
        let needed = if height == 0 {
            0
        } else {
            (height - 1) * stride + width
        };
        if stride < width || data.len() < needed {
            return Err(Error::BufferSize {
                len: data.len(),
                width,
                height,
                stride,
                expected: needed.max(height * width),
            });
        }
        Ok(Self {
            data,
            width,
            height,
            stride,
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> usize {
        self.height
    }

    #[inline(always)]
    fn get(&self, x: usize, y: usize) -> u8 {
        self.data[y * self.stride + x]
    }
}

/// Descriptors for the keypoints (pixel positions) of `smoothed` (the image after Gaussian smoothing with σ ≈ 2)
/// whose patch lies inside the image; returns the indices of the kept keypoints and their descriptors, in the
/// input order.
pub fn describe(
    smoothed: &GrayView,
    keypoints: &[[f32; 2]],
    pattern: &BriefPattern,
) -> (Vec<usize>, Vec<Descriptor>) {
    let margin = BriefPattern::margin() as f32;
    let (w, h) = (smoothed.width() as f32, smoothed.height() as f32);
    let mut kept = Vec::with_capacity(keypoints.len());
    let mut descriptors = Vec::with_capacity(keypoints.len());
    for (k, &[x, y]) in keypoints.iter().enumerate() {
        if x < margin || y < margin || x >= w - margin || y >= h - margin {
            continue;
        }
        let (cx, cy) = (x.round() as i32, y.round() as i32);
        let at = |(dx, dy): (i32, i32)| smoothed.get((cx + dx) as usize, (cy + dy) as usize);
        let mut bits = [0u64; 4];
        for (i, [p, q]) in pattern.pairs.iter().enumerate() {
            if at(*p) < at(*q) {
                bits[i / 64] |= 1 << (i % 64);
            }
        }
        kept.push(k);
        descriptors.push(Descriptor(bits));
    }
    (kept, descriptors)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 100×100 gradient with a bright square, laid out with a padded stride.
    fn padded_image(stride: usize) -> Vec<u8> {
        let mut data = vec![0u8; 100 * stride];
        for y in 0..100 {
            for x in 0..100 {
                let square = (40..60).contains(&x) && (30..55).contains(&y);
                data[y * stride + x] = if square { 250 } else { (x + y) as u8 };
            }
        }
        data
    }

    #[test]
    fn descriptors_ignore_the_stride_and_drop_keypoints_near_the_edge() {
        let pattern = BriefPattern::new(7);
        let tight = padded_image(100);
        let padded = padded_image(128);
        let a = GrayView::new(&tight, 100, 100, 100).unwrap();
        let b = GrayView::new(&padded, 100, 100, 128).unwrap();
        let points = [[50.0, 42.0], [5.0, 50.0], [60.0, 30.0], [99.0, 99.0]];
        let (kept_a, da) = describe(&a, &points, &pattern);
        let (kept_b, db) = describe(&b, &points, &pattern);
        assert_eq!(
            kept_a,
            vec![0, 2],
            "keypoints within 24 px of the edge are dropped"
        );
        assert_eq!((kept_a, da.clone()), (kept_b, db));
        assert_ne!(
            da[0], da[1],
            "different neighbourhoods, different descriptors"
        );
        assert!(da[0].hamming(&da[1]) > 20);
        assert_eq!(da[0].hamming(&da[0]), 0);
    }

    #[test]
    fn the_pattern_is_seeded_and_inside_the_patch() {
        assert_eq!(BriefPattern::new(3), BriefPattern::new(3));
        assert_ne!(BriefPattern::new(3), BriefPattern::new(4));
        let limit = (PATCH_SIZE / 2 - 1) as i32;
        for [p, q] in BriefPattern::new(3).pairs() {
            for (x, y) in [p, q] {
                assert!(x.abs() <= limit && y.abs() <= limit);
            }
        }
    }

    #[test]
    fn short_buffers_are_refused() {
        let data = vec![0u8; 99];
        let err = GrayView::new(&data, 10, 10, 10).unwrap_err();
        assert!(err.to_string().contains("99"), "{err}");
        assert!(
            GrayView::new(&data, 10, 10, 9).is_err(),
            "stride below width"
        );
    }
}
