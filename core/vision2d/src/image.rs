//! Gray and colour images, decoding (PNG, JPEG), Gaussian smoothing, affine warps and line drawing.

use crate::Error;
use std::path::Path;

/// A row-major image of pixels `P`.
#[derive(Clone, Debug, PartialEq)]
pub struct Image<P> {
    width: usize,
    height: usize,
    data: Vec<P>,
}

/// A gray image with intensities in 0..=255 stored as `f32`.
pub type GrayImage = Image<f32>;

/// An 8-bit RGB image.
pub type RgbImage = Image<[u8; 3]>;

fn decode(path: &Path) -> Result<image::DynamicImage, Error> {
    let read_error = |message: String| Error::ReadImage {
        path: path.to_path_buf(),
        message,
    };
    image::io::Reader::open(path)
        .map_err(|e| read_error(e.to_string()))?
        .with_guessed_format()
        .map_err(|e| read_error(e.to_string()))?
        .decode()
        .map_err(|e| read_error(e.to_string()))
}

/// Reads a PNG or JPEG file as a gray image (colour is converted with OpenCV's weights 0.299, 0.587, 0.114).
pub fn load_gray(path: impl AsRef<Path>) -> Result<GrayImage, Error> {
    Ok(load_rgb(path)?.to_gray())
}

/// Reads a PNG or JPEG file as an RGB image (gray files are expanded to three equal channels).
pub fn load_rgb(path: impl AsRef<Path>) -> Result<RgbImage, Error> {
    let rgb = decode(path.as_ref())?.into_rgb8();
    let (width, height) = (rgb.width() as usize, rgb.height() as usize);
    let data = rgb.pixels().map(|p| p.0).collect();
    Ok(RgbImage {
        width,
        height,
        data,
    })
}

impl<P: Copy> Image<P> {
    /// An image from row-major pixels; fails when `data.len() != width * height`.
    pub fn from_vec(width: usize, height: usize, data: Vec<P>) -> Result<Self, Error> {
        if data.len() != width * height {
            return Err(Error::BufferSize {
                len: data.len(),
                width,
                height,
                expected: width * height,
            });
        }
        Ok(Self {
            width,
            height,
            data,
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

    /// The row-major pixels.
    pub fn pixels(&self) -> &[P] {
        &self.data
    }

    /// The pixel at column `x`, row `y` (panics outside the image, like slice indexing).
    #[inline]
    pub fn get(&self, x: usize, y: usize) -> P {
        self.data[y * self.width + x]
    }
}

impl GrayImage {
    /// Bilinear interpolation at a real position; `None` outside the image.
    pub fn sample(&self, x: f64, y: f64) -> Option<f32> {
        if self.width == 0 || self.height == 0 || !(x.is_finite() && y.is_finite()) {
            return None;
        }
        if x < 0.0 || y < 0.0 || x > (self.width - 1) as f64 || y > (self.height - 1) as f64 {
            return None;
        }
        let (x0, y0) = (x.floor() as usize, y.floor() as usize);
        let (x1, y1) = ((x0 + 1).min(self.width - 1), (y0 + 1).min(self.height - 1));
        let (fx, fy) = ((x - x0 as f64) as f32, (y - y0 as f64) as f32);
        let top = self.get(x0, y0) * (1.0 - fx) + self.get(x1, y0) * fx;
        let bottom = self.get(x0, y1) * (1.0 - fx) + self.get(x1, y1) * fx;
        Some(top * (1.0 - fy) + bottom * fy)
    }

    /// The mean intensity (0 for an empty image).
    pub fn mean(&self) -> f32 {
        if self.data.is_empty() {
            return 0.0;
        }
        (self.data.iter().map(|&v| v as f64).sum::<f64>() / self.data.len() as f64) as f32
    }

    /// Separable Gaussian smoothing with standard deviation `sigma` (kernel radius ⌈3σ⌉, borders replicated);
    /// `sigma <= 0` returns a copy.
    pub fn gaussian_blur(&self, sigma: f64) -> GrayImage {
        if sigma <= 0.0 || self.data.is_empty() {
            return self.clone();
        }
        let radius = (3.0 * sigma).ceil() as isize;
        let mut kernel: Vec<f32> = (-radius..=radius)
            .map(|i| (-(i * i) as f64 / (2.0 * sigma * sigma)).exp() as f32)
            .collect();
        let total: f32 = kernel.iter().sum();
        kernel.iter_mut().for_each(|k| *k /= total);
        let (w, h) = (self.width as isize, self.height as isize);
        let mut rows = vec![0.0f32; self.data.len()];
        for y in 0..h {
            let row = &self.data[(y * w) as usize..((y + 1) * w) as usize];
            for x in 0..w {
                let mut acc = 0.0;
                for (k, &weight) in kernel.iter().enumerate() {
                    let xx = (x + k as isize - radius).clamp(0, w - 1);
                    acc += weight * row[xx as usize];
                }
                rows[(y * w + x) as usize] = acc;
            }
        }
        let mut out = vec![0.0f32; self.data.len()];
        for y in 0..h {
            for (k, &weight) in kernel.iter().enumerate() {
                let yy = (y + k as isize - radius).clamp(0, h - 1);
                let src = &rows[(yy * w) as usize..((yy + 1) * w) as usize];
                let dst = &mut out[(y * w) as usize..((y + 1) * w) as usize];
                for (d, &s) in dst.iter_mut().zip(src) {
                    *d += weight * s;
                }
            }
        }
        GrayImage {
            width: self.width,
            height: self.height,
            data: out,
        }
    }

    /// A `width`×`height` image whose pixel `q` is this image at `inverse(q)` (bilinear), or `fill` where that
    /// falls outside; `inverse` maps output coordinates to input coordinates.
    pub fn warp(
        &self,
        width: usize,
        height: usize,
        fill: f32,
        inverse: impl Fn(f64, f64) -> (f64, f64),
    ) -> GrayImage {
        let mut data = Vec::with_capacity(width * height);
        for y in 0..height {
            for x in 0..width {
                let (sx, sy) = inverse(x as f64, y as f64);
                data.push(self.sample(sx, sy).unwrap_or(fill));
            }
        }
        GrayImage {
            width,
            height,
            data,
        }
    }

    /// This image as RGB (three equal channels), e.g. to draw on.
    pub fn to_rgb(&self) -> RgbImage {
        let data = self
            .data
            .iter()
            .map(|&v| [v.round().clamp(0.0, 255.0) as u8; 3])
            .collect();
        RgbImage {
            width: self.width,
            height: self.height,
            data,
        }
    }
}

impl RgbImage {
    /// The gray version (OpenCV's weights 0.299 R + 0.587 G + 0.114 B).
    pub fn to_gray(&self) -> GrayImage {
        let data = self
            .data
            .iter()
            .map(|p| 0.299 * p[0] as f32 + 0.587 * p[1] as f32 + 0.114 * p[2] as f32)
            .collect();
        GrayImage {
            width: self.width,
            height: self.height,
            data,
        }
    }

    /// Sets one pixel; positions outside the image are ignored.
    pub fn put(&mut self, x: i64, y: i64, colour: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            self.data[y as usize * self.width + x as usize] = colour;
        }
    }

    /// Draws a line `thickness` pixels wide from `a` to `b` (clipped to the image).
    pub fn draw_line(&mut self, a: [f64; 2], b: [f64; 2], colour: [u8; 3], thickness: usize) {
        let steps =
            ((b[0] - a[0]).abs().max((b[1] - a[1]).abs()).ceil() as usize).clamp(1, 100_000);
        let half = thickness as i64 / 2;
        for i in 0..=steps {
            let t = i as f64 / steps as f64;
            let (x, y) = (
                (a[0] + t * (b[0] - a[0])).round() as i64,
                (a[1] + t * (b[1] - a[1])).round() as i64,
            );
            for dy in -half..=half {
                for dx in -half..=half {
                    self.put(x + dx, y + dy, colour);
                }
            }
        }
    }

    /// Draws a closed polygon through `corners`.
    pub fn draw_polygon(&mut self, corners: &[[f64; 2]], colour: [u8; 3], thickness: usize) {
        for (i, &a) in corners.iter().enumerate() {
            self.draw_line(a, corners[(i + 1) % corners.len()], colour, thickness);
        }
    }

    /// Draws a small cross centred at `at`.
    pub fn draw_cross(&mut self, at: [f64; 2], colour: [u8; 3]) {
        self.draw_line([at[0] - 2.0, at[1]], [at[0] + 2.0, at[1]], colour, 1);
        self.draw_line([at[0], at[1] - 2.0], [at[0], at[1] + 2.0], colour, 1);
    }

    /// Writes the image as a PNG file.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        let path = path.as_ref();
        let bytes: Vec<u8> = self.data.iter().flatten().copied().collect();
        image::save_buffer_with_format(
            path,
            &bytes,
            self.width as u32,
            self.height as u32,
            image::ColorType::Rgb8,
            image::ImageFormat::Png,
        )
        .map_err(|e| Error::WriteImage {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }
}
