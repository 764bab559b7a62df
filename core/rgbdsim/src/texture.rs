//! The objects' printed surfaces, drawn in code (so the repository holds no image files and their licence is
//! ours): a cereal box front and a soda can label. Both are deterministic and rich in corners and edges, so
//! that feature detectors have something to find.

use serde::{Deserialize, Serialize};

/// An RGB image, row-major from the top-left corner.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// `3 * width * height` bytes, R, G, B per pixel.
    pub rgb: Vec<u8>,
}

impl Image {
    /// An image filled with one colour.
    pub fn filled(width: usize, height: usize, colour: [u8; 3]) -> Image {
        Image {
            width,
            height,
            rgb: colour.repeat(width * height),
        }
    }

    /// The pixel nearest to texture coordinates `(s, t)` in [0, 1]² (s rightwards, t downwards).
    pub fn sample(&self, s: f64, t: f64) -> [u8; 3] {
        let x = ((s * self.width as f64) as usize).min(self.width - 1);
        let y = ((t * self.height as f64) as usize).min(self.height - 1);
        let i = 3 * (y * self.width + x);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    fn set(&mut self, x: i64, y: i64, colour: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            let i = 3 * (y as usize * self.width + x as usize);
            self.rgb[i..i + 3].copy_from_slice(&colour);
        }
    }

    fn rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, colour: [u8; 3]) {
        for y in y0..y1 {
            for x in x0..x1 {
                self.set(x, y, colour);
            }
        }
    }

    /// Fills the points where `inside(x, y)` holds, over the whole image.
    fn shape(&mut self, colour: [u8; 3], inside: impl Fn(f64, f64) -> bool) {
        for y in 0..self.height as i64 {
            for x in 0..self.width as i64 {
                if inside(x as f64 + 0.5, y as f64 + 0.5) {
                    self.set(x, y, colour);
                }
            }
        }
    }

    /// Writes `text` in the block font, its top-left corner at (x, y), each font pixel `scale` pixels wide.
    fn text(&mut self, text: &str, x: i64, y: i64, scale: i64, colour: [u8; 3]) {
        for (k, c) in text.chars().enumerate() {
            let rows = glyph(c);
            let left = x + k as i64 * 6 * scale;
            for (r, bits) in rows.iter().enumerate() {
                for col in 0..5 {
                    if bits & (0b10000 >> col) != 0 {
                        let (px, py) = (left + col * scale, y + r as i64 * scale);
                        self.rect(px, py, px + scale, py + scale, colour);
                    }
                }
            }
        }
    }
}

/// The printed surfaces a world file can name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Texture {
    /// A cereal box front: a red banner with "CORN FLAKES", a blue bowl of flakes, a green footer.
    CerealFront,
    /// A soda can label: red with a white wave and "COLA" twice around the can.
    SodaLabel,
}

impl Texture {
    /// Draws the texture.
    pub fn image(self) -> Image {
        match self {
            Texture::CerealFront => cereal_front(),
            Texture::SodaLabel => soda_label(),
        }
    }
}

const WHITE: [u8; 3] = [250, 250, 245];
const RED: [u8; 3] = [200, 20, 30];

fn cereal_front() -> Image {
    let (w, h) = (128usize, 192usize);
    let mut img = Image::filled(w, h, [240, 175, 30]);
    img.rect(0, 0, w as i64, 44, RED);
    img.text("CORN", 16, 4, 4, WHITE);
    img.text("FLAKES", 28, 34 - 2, 1, WHITE);
    // A sun behind the bowl, with rays.
    img.shape([255, 220, 90], |x, y| (x - 64.0).hypot(y - 95.0) < 30.0);
    for k in 0..12 {
        let a = k as f64 * std::f64::consts::TAU / 12.0;
        img.shape([250, 130, 20], move |x, y| {
            let (dx, dy) = (x - 64.0, y - 95.0);
            let r = dx.hypot(dy);
            let off = (dy * a.cos() - dx * a.sin()).abs();
            (34.0..50.0).contains(&r) && off < 2.5 && dx * a.cos() + dy * a.sin() > 0.0
        });
    }
    // The bowl: the lower half of an ellipse, and flakes heaped above its rim.
    img.shape([30, 70, 170], |x, y| {
        y >= 118.0 && ((x - 64.0) / 48.0).powi(2) + ((y - 118.0) / 30.0).powi(2) < 1.0
    });
    img.rect(14, 116, 114, 121, WHITE);
    let mut seed = 12345u32;
    for _ in 0..40 {
        seed = seed.wrapping_mul(1_103_515_245).wrapping_add(12345);
        let fx = 22.0 + ((seed >> 8) % 84) as f64;
        seed = seed.wrapping_mul(1_103_515_245).wrapping_add(12345);
        let fy = 104.0 + ((seed >> 8) % 12) as f64;
        let shade = if seed & 1 == 0 {
            [230, 150, 40]
        } else {
            [200, 120, 30]
        };
        img.shape(shade, move |x, y| {
            ((x - fx) / 5.0).powi(2) + ((y - fy) / 3.0).powi(2) < 1.0
        });
    }
    img.rect(0, 160, w as i64, h as i64, [30, 130, 60]);
    img.text("CEREAL", 28, 170, 2, WHITE);
    img
}

fn soda_label() -> Image {
    let (w, h) = (256usize, 96usize);
    let mut img = Image::filled(w, h, RED);
    img.shape(WHITE, |x, y| {
        let mid = 62.0 + 10.0 * (x * std::f64::consts::TAU / 128.0).sin();
        (y - mid).abs() < 5.0
    });
    img.text("COLA", 8, 18, 5, WHITE);
    img.text("COLA", 136, 18, 5, WHITE);
    img.rect(0, 0, w as i64, 5, [90, 10, 15]);
    img.rect(0, h as i64 - 5, w as i64, h as i64, [90, 10, 15]);
    img
}

/// 5×7 block glyphs (bit 4 is the leftmost column) for the letters the textures use; a space otherwise.
fn glyph(c: char) -> [u8; 7] {
    match c {
        'A' => [0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11],
        'C' => [0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E],
        'E' => [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F],
        'F' => [0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10],
        'K' => [0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11],
        'L' => [0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F],
        'N' => [0x11, 0x19, 0x15, 0x13, 0x11, 0x11, 0x11],
        'O' => [0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E],
        'R' => [0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11],
        'S' => [0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E],
        _ => [0; 7],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn textures_are_deterministic_and_varied() {
        for t in [Texture::CerealFront, Texture::SodaLabel] {
            let a = t.image();
            assert_eq!(a, t.image(), "{t:?} differs between draws");
            assert_eq!(a.rgb.len(), 3 * a.width * a.height);
            let mut colours: Vec<[u8; 3]> = a.rgb.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
            colours.sort();
            colours.dedup();
            assert!(
                colours.len() >= 3,
                "{t:?} has only {} colours",
                colours.len()
            );
        }
        let label = Texture::SodaLabel.image();
        assert_eq!(label.sample(0.5, 0.01), [90, 10, 15], "the dark rim");
        assert_eq!(label.sample(0.99, 0.4), RED);
    }
}
