//! BRIEF-256 (Calonder et al., ECCV 2010): 256 binary intensity comparisons between point pairs drawn once
//! i.i.d. Gaussian (σ² = S²/25) in an S×S = 48×48 patch of the σ = 2 smoothed image, packed in 32 bytes.

use self::normal::gaussian;
use crate::fast::Keypoint;
use crate::image::GrayImage;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The side S of the square patch the tests are drawn in.
pub const PATCH_SIZE: usize = 48;
/// The number of binary tests (descriptor bits).
pub const BRIEF_PAIRS: usize = 256;

/// A 256-bit BRIEF descriptor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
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

/// Descriptors for the keypoints of `smoothed` (the image after Gaussian smoothing with σ ≈ 2) whose patch lies
/// inside the image; returns the kept keypoints and their descriptors, in the input order.
pub fn describe(
    smoothed: &GrayImage,
    keypoints: &[Keypoint],
    pattern: &BriefPattern,
) -> (Vec<Keypoint>, Vec<Descriptor>) {
    let margin = BriefPattern::margin() as f32;
    let (w, h) = (smoothed.width() as f32, smoothed.height() as f32);
    let mut kept = Vec::with_capacity(keypoints.len());
    let mut descriptors = Vec::with_capacity(keypoints.len());
    for kp in keypoints {
        if kp.x < margin || kp.y < margin || kp.x >= w - margin || kp.y >= h - margin {
            continue;
        }
        let (cx, cy) = (kp.x.round() as i32, kp.y.round() as i32);
        let at = |(dx, dy): (i32, i32)| smoothed.get((cx + dx) as usize, (cy + dy) as usize);
        let mut bits = [0u64; 4];
        for (i, [p, q]) in pattern.pairs.iter().enumerate() {
            if at(*p) < at(*q) {
                bits[i / 64] |= 1 << (i % 64);
            }
        }
        kept.push(*kp);
        descriptors.push(Descriptor(bits));
    }
    (kept, descriptors)
}
