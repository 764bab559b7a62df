//! FAST-9 corners (Rosten & Drummond 2006) with non-maximum suppression, keeping the strongest.

use crate::image::GrayImage;

/// A corner: integer pixel position and its FAST score.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Keypoint {
    /// Column.
    pub x: f32,
    /// Row.
    pub y: f32,
    /// The largest threshold at which this pixel is still a FAST-9 corner.
    pub score: f32,
}

/// The Bresenham circle of radius 3, clockwise from the top.
const CIRCLE: [(isize, isize); 16] = [
    (0, -3),
    (1, -3),
    (2, -2),
    (3, -1),
    (3, 0),
    (3, 1),
    (2, 2),
    (1, 3),
    (0, 3),
    (-1, 3),
    (-2, 2),
    (-3, 1),
    (-3, 0),
    (-3, -1),
    (-2, -2),
    (-1, -3),
];

/// The FAST-9 score at an interior pixel: the largest `t` such that 9 contiguous circle pixels are all brighter
/// than `centre + t` or all darker than `centre − t` (0 when the compass test already fails at `threshold`).
fn score_at(image: &GrayImage, x: usize, y: usize, threshold: f32) -> f32 {
    let w = image.width() as isize;
    let data = image.pixels();
    let centre_index = y as isize * w + x as isize;
    let centre = data[centre_index as usize];
    let ring: [f32; 16] =
        std::array::from_fn(|i| data[(centre_index + CIRCLE[i].1 * w + CIRCLE[i].0) as usize]);
    // Any 9-arc covers two neighbouring compass points (0, 4, 8, 12).
    let bright = [0, 4, 8, 12]
        .iter()
        .filter(|&&i| ring[i] > centre + threshold)
        .count();
    let dark = [0, 4, 8, 12]
        .iter()
        .filter(|&&i| ring[i] < centre - threshold)
        .count();
    if bright < 2 && dark < 2 {
        return 0.0;
    }
    let mut best = 0.0f32;
    for start in 0..16 {
        let (mut brighter, mut darker) = (f32::INFINITY, f32::INFINITY);
        for j in 0..9 {
            let d = ring[(start + j) % 16] - centre;
            brighter = brighter.min(d);
            darker = darker.min(-d);
        }
        best = best.max(brighter).max(darker);
    }
    best
}

/// FAST-9 corners with intensity threshold `threshold`, at least `border` pixels (and never less than 3) from the
/// image edge, after 3×3 non-maximum suppression of the score, strongest first, at most `max_keypoints`.
pub fn detect_fast(
    image: &GrayImage,
    threshold: f32,
    max_keypoints: usize,
    border: usize,
) -> Vec<Keypoint> {
    let (w, h) = (image.width(), image.height());
    let border = border.max(3);
    if w <= 2 * border || h <= 2 * border {
        return Vec::new();
    }
    let mut scores = vec![0.0f32; w * h];
    for y in border..h - border {
        for x in border..w - border {
            let s = score_at(image, x, y, threshold);
            if s > threshold {
                scores[y * w + x] = s;
            }
        }
    }
    let mut corners = Vec::new();
    for y in border..h - border {
        for x in border..w - border {
            let s = scores[y * w + x];
            if s <= 0.0 {
                continue;
            }
            // Ties go to the first pixel in raster order, so plateaus keep exactly one corner.
            let is_max = (-1isize..=1).all(|dy| {
                (-1isize..=1).all(|dx| {
                    let (xx, yy) = ((x as isize + dx) as usize, (y as isize + dy) as usize);
                    let other = scores[yy * w + xx];
                    let before = (dy, dx) < (0, 0);
                    (dx == 0 && dy == 0) || other < s || (other == s && !before)
                })
            });
            if is_max {
                corners.push(Keypoint {
                    x: x as f32,
                    y: y as f32,
                    score: s,
                });
            }
        }
    }
    corners.sort_by(|a, b| {
        b.score
            .total_cmp(&a.score)
            .then(a.y.total_cmp(&b.y))
            .then(a.x.total_cmp(&b.x))
    });
    corners.truncate(max_keypoints);
    corners
}
