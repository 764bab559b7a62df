//! Plane homographies as the detector and its benchmark see them: projection of points and of an object's
//! corners, convexity of the projected quadrilateral, the corner error against a known homography, the share of
//! matches a known homography explains, and OpenCV's FileStorage XML matrices (the Oxford `H1to3p.xml`).
//! Estimation is OpenCV's (`findHomography`, in `ffi/vision2d-cv`).

use crate::Error;
use nalgebra::{Matrix3, Vector3};
use std::path::Path;

/// A 3×3 homography mapping points of one image plane to another (`[x', y', w]ᵀ = H [x, y, 1]ᵀ`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Homography(pub Matrix3<f64>);

impl Homography {
    /// A homography from its nine entries, row by row.
    pub fn from_row_major(m: [f64; 9]) -> Self {
        Self(Matrix3::from_row_slice(&m))
    }

    /// The nine entries row by row, scaled so that the last is 1 (unless it is 0).
    pub fn to_row_major(&self) -> [f64; 9] {
        let scale = if self.0[(2, 2)].abs() > 1e-12 {
            self.0[(2, 2)]
        } else {
            1.0
        };
        std::array::from_fn(|i| self.0[(i / 3, i % 3)] / scale)
    }

    /// Maps a point; `None` when it maps to infinity.
    pub fn project(&self, p: [f64; 2]) -> Option<[f64; 2]> {
        let v = self.0 * Vector3::new(p[0], p[1], 1.0);
        if v.z.abs() < 1e-12 {
            return None;
        }
        Some([v.x / v.z, v.y / v.z])
    }

    /// The corners (top-left, top-right, bottom-right, bottom-left) of a `width`×`height` image under this
    /// homography; `None` when one maps to infinity.
    pub fn corners(&self, width: f64, height: f64) -> Option<[[f64; 2]; 4]> {
        let c = [[0.0, 0.0], [width, 0.0], [width, height], [0.0, height]];
        Some([
            self.project(c[0])?,
            self.project(c[1])?,
            self.project(c[2])?,
            self.project(c[3])?,
        ])
    }
}

/// The largest distance between the corners of a `width`×`height` image under `estimate` and under `truth`
/// (pixels); `None` when a corner maps to infinity.
pub fn corner_error(
    estimate: &Homography,
    truth: &Homography,
    width: f64,
    height: f64,
) -> Option<f64> {
    let (a, b) = (
        estimate.corners(width, height)?,
        truth.corners(width, height)?,
    );
    Some(
        a.iter()
            .zip(&b)
            .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]))
            .fold(0.0, f64::max),
    )
}

/// Fails when a matrix is not finite or (relative to its size) nearly singular.
fn check_conditioning(m: &Matrix3<f64>) -> Result<(), Error> {
    if !m.iter().all(|v| v.is_finite()) {
        return Err(Error::DegenerateHomography("non-finite entries".into()));
    }
    let norm = m.norm();
    if norm == 0.0 || (m.determinant() / norm.powi(3)).abs() < 1e-10 {
        return Err(Error::DegenerateHomography(
            "the matrix is (nearly) singular".into(),
        ));
    }
    Ok(())
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

fn squared_error(h: &Homography, s: [f64; 2], d: [f64; 2]) -> f64 {
    match h.project(s) {
        Some(p) => (p[0] - d[0]).powi(2) + (p[1] - d[1]).powi(2),
        None => f64::INFINITY,
    }
}

/// The fraction of point pairs `(a, b)` with `truth(a)` within `pixels` of `b` (0 for no pairs).
pub fn fraction_within(pairs: &[([f64; 2], [f64; 2])], truth: &Homography, pixels: f64) -> f64 {
    if pairs.is_empty() {
        return 0.0;
    }
    let good = pairs
        .iter()
        .filter(|(a, b)| squared_error(truth, *a, *b) < pixels * pixels)
        .count();
    good as f64 / pairs.len() as f64
}

/// Whether four points, in order, form a strictly convex quadrilateral (either orientation).
pub fn is_convex_quad(corners: &[[f64; 2]; 4]) -> bool {
    let signs: Vec<f64> = (0..4)
        .map(|i| cross(corners[i], corners[(i + 1) % 4], corners[(i + 2) % 4]))
        .collect();
    signs.iter().all(|&c| c > 1e-9) || signs.iter().all(|&c| c < -1e-9)
}

/// The area of a simple polygon (shoelace formula, pixels²).
pub fn polygon_area(corners: &[[f64; 2]]) -> f64 {
    let n = corners.len();
    (0..n)
        .map(|i| {
            let (a, b) = (corners[i], corners[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        .abs()
        / 2.0
}

/// Reads the first 3×3 matrix of an OpenCV FileStorage XML file (e.g. the Oxford `H1to3p.xml`): the numbers
/// between `<data>` and `</data>`, with a `<rows>`/`<cols>` check when present.
pub fn read_opencv_homography(path: impl AsRef<Path>) -> Result<Homography, Error> {
    let path = path.as_ref();
    let err = |line: Option<usize>, message: String| Error::ParseHomography {
        path: match line {
            Some(l) => format!("{}:{l}", path.display()),
            None => path.display().to_string(),
        },
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|e| err(None, format!("cannot read: {e}")))?;
    let line_of = |offset: usize| text[..offset].matches('\n').count() + 1;
    for tag in ["rows", "cols"] {
        let open = format!("<{tag}>");
        if let Some(start) = text.find(&open) {
            let rest = &text[start + open.len()..];
            let value = rest.split('<').next().unwrap_or("").trim();
            if value != "3" {
                return Err(err(
                    Some(line_of(start)),
                    format!("<{tag}> is {value:?}, a homography needs 3"),
                ));
            }
        }
    }
    let start = text
        .find("<data>")
        .ok_or_else(|| err(None, "no <data> element".into()))?
        + "<data>".len();
    let end = text[start..]
        .find("</data>")
        .ok_or_else(|| err(Some(line_of(start)), "<data> is not closed".into()))?;
    let first_line = line_of(start);
    let mut values = Vec::with_capacity(9);
    for (i, line) in text[start..start + end].lines().enumerate() {
        for token in line.split_whitespace() {
            let v: f64 = token
                .parse()
                .map_err(|_| err(Some(first_line + i), format!("{token:?} is not a number")))?;
            values.push(v);
        }
    }
    if values.len() != 9 {
        return Err(err(
            Some(line_of(start)),
            format!(
                "<data> holds {} numbers, a 3x3 matrix needs 9",
                values.len()
            ),
        ));
    }
    let h = Homography::from_row_major(values.try_into().expect("nine values"));
    check_conditioning(&h.0).map_err(|e| err(None, e.to_string()))?;
    Ok(h)
}
