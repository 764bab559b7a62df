//! Colour detection: HSV hue × saturation histograms (OpenCV's conventions: H in 0..180, S in 0..256),
//! Bhattacharyya distance, histogram back-projection and a colour-blob detector.

use crate::image::{GrayImage, RgbImage};

/// Hue bins of a histogram.
pub const HUE_BINS: usize = 30;
/// Saturation bins of a histogram.
pub const SAT_BINS: usize = 32;

/// OpenCV's 8-bit HSV hue (0..180) and saturation (0..=255) of an RGB pixel.
fn hue_saturation(p: [u8; 3]) -> (f32, f32) {
    let (r, g, b) = (p[0] as f32, p[1] as f32, p[2] as f32);
    let v = r.max(g).max(b);
    let delta = v - r.min(g).min(b);
    let s = if v > 0.0 { 255.0 * delta / v } else { 0.0 };
    if delta == 0.0 {
        return (0.0, s);
    }
    let mut h = if v == r {
        60.0 * (g - b) / delta
    } else if v == g {
        120.0 + 60.0 * (b - r) / delta
    } else {
        240.0 + 60.0 * (r - g) / delta
    };
    if h < 0.0 {
        h += 360.0;
    }
    (h / 2.0, s)
}

fn bin_of(p: [u8; 3]) -> usize {
    let (h, s) = hue_saturation(p);
    let hb = ((h * HUE_BINS as f32 / 180.0) as usize).min(HUE_BINS - 1);
    let sb = ((s * SAT_BINS as f32 / 256.0) as usize).min(SAT_BINS - 1);
    hb * SAT_BINS + sb
}

/// A normalised (sums to 1) HUE_BINS × SAT_BINS histogram of hue and saturation.
#[derive(Clone, Debug, PartialEq)]
pub struct HsHistogram {
    bins: Vec<f64>,
}

impl HsHistogram {
    /// The histogram of every pixel of `image`.
    pub fn of_image(image: &RgbImage) -> Self {
        Self::of_pixels(image.pixels().iter().copied())
    }

    /// The histogram of some pixels (all zero bins when there are none).
    pub fn of_pixels(pixels: impl IntoIterator<Item = [u8; 3]>) -> Self {
        let mut bins = vec![0.0; HUE_BINS * SAT_BINS];
        let mut total = 0.0;
        for p in pixels {
            bins[bin_of(p)] += 1.0;
            total += 1.0;
        }
        if total > 0.0 {
            bins.iter_mut().for_each(|b| *b /= total);
        }
        Self { bins }
    }

    /// The bin masses, hue-major (`bins[h * SAT_BINS + s]`).
    pub fn bins(&self) -> &[f64] {
        &self.bins
    }
}

/// The Bhattacharyya distance `sqrt(1 − Σ sqrt(p q))` between two histograms (OpenCV's HISTCMP_BHATTACHARYYA):
/// 0 for identical, 1 for disjoint colour distributions.
pub fn bhattacharyya(a: &HsHistogram, b: &HsHistogram) -> f64 {
    let coefficient: f64 = a
        .bins
        .iter()
        .zip(&b.bins)
        .map(|(p, q)| (p * q).sqrt())
        .sum();
    (1.0 - coefficient).max(0.0).sqrt()
}

/// Swain & Ballard's ratio back-projection: each scene pixel gets `min(model / scene, 1)` of its colour's bin,
/// scaled to 0..=255, so colours frequent in the model and rare elsewhere in the scene light up.
pub fn back_project(scene: &RgbImage, model: &HsHistogram) -> GrayImage {
    let scene_hist = HsHistogram::of_image(scene);
    let ratio: Vec<f32> = model
        .bins
        .iter()
        .zip(&scene_hist.bins)
        .map(|(&m, &s)| {
            if s > 0.0 {
                (m / s).min(1.0) as f32 * 255.0
            } else {
                0.0
            }
        })
        .collect();
    let data = scene.pixels().iter().map(|&p| ratio[bin_of(p)]).collect();
    GrayImage::from_vec(scene.width(), scene.height(), data).expect("one value per pixel")
}

/// Colour-blob detection settings.
#[derive(Clone, Debug, PartialEq)]
pub struct BlobParams {
    /// σ of the Gaussian smoothing of the back-projection.
    pub smoothing_sigma: f64,
    /// Pixels at or above this fraction of the smoothed back-projection's maximum belong to blobs.
    pub threshold: f32,
    /// Blobs with fewer pixels are ignored.
    pub min_area: usize,
}

impl Default for BlobParams {
    fn default() -> Self {
        Self {
            smoothing_sigma: 2.0,
            threshold: 0.5,
            min_area: 20,
        }
    }
}

/// A connected region of the object's colours.
#[derive(Clone, Debug, PartialEq)]
pub struct ColourBlob {
    /// Bounding box `[min x, min y, max x, max y]` (inclusive pixel coordinates).
    pub bbox: [usize; 4],
    /// Mean pixel position.
    pub centroid: [f64; 2],
    /// Number of pixels.
    pub area: usize,
    /// Sum of the smoothed back-projection over the blob (0..=255 per pixel): what the blob is chosen by.
    pub mass: f64,
}

/// The strongest blob of the model's colours in `scene`: back-projection, smoothing, thresholding, then the
/// 8-connected component with the largest back-projection mass; `None` when nothing reaches `min_area`.
pub fn detect_colour_blob(
    scene: &RgbImage,
    model: &HsHistogram,
    params: &BlobParams,
) -> Option<ColourBlob> {
    let projection = back_project(scene, model).gaussian_blur(params.smoothing_sigma);
    let max = projection.pixels().iter().copied().fold(0.0f32, f32::max);
    if max <= 0.0 {
        return None;
    }
    let cut = params.threshold * max;
    let (w, h) = (projection.width(), projection.height());
    let mut seen = vec![false; w * h];
    let mut best: Option<ColourBlob> = None;
    let mut stack = Vec::new();
    for start in 0..w * h {
        if seen[start] || projection.pixels()[start] < cut {
            continue;
        }
        seen[start] = true;
        stack.push(start);
        let (mut bbox, mut sum_x, mut sum_y, mut area, mut mass) =
            ([w, h, 0, 0], 0.0, 0.0, 0usize, 0.0);
        while let Some(i) = stack.pop() {
            let (x, y) = (i % w, i / w);
            bbox = [
                bbox[0].min(x),
                bbox[1].min(y),
                bbox[2].max(x),
                bbox[3].max(y),
            ];
            sum_x += x as f64;
            sum_y += y as f64;
            area += 1;
            mass += projection.pixels()[i] as f64;
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                    if nx < 0 || ny < 0 || nx >= w as i64 || ny >= h as i64 {
                        continue;
                    }
                    let j = ny as usize * w + nx as usize;
                    if !seen[j] && projection.pixels()[j] >= cut {
                        seen[j] = true;
                        stack.push(j);
                    }
                }
            }
        }
        if area >= params.min_area && best.as_ref().is_none_or(|b| mass > b.mass) {
            best = Some(ColourBlob {
                bbox,
                centroid: [sum_x / area as f64, sum_y / area as f64],
                area,
                mass,
            });
        }
    }
    best
}
