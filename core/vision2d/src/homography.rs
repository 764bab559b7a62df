//! Plane homographies: normalised DLT, seeded RANSAC, projection, convexity, OpenCV's XML matrices.

use crate::Error;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use rand::seq::index::sample;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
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

    /// The inverse mapping; fails when the matrix is singular.
    pub fn inverse(&self) -> Result<Homography, Error> {
        self.0
            .try_inverse()
            .map(Homography)
            .ok_or_else(|| Error::DegenerateHomography("the matrix is singular".into()))
    }

    /// The least-squares homography mapping `src[i]` to `dst[i]` (normalised DLT, Hartley & Zisserman Alg. 4.2)
    /// from at least 4 correspondences; fails for fewer points, collinear configurations or a singular result.
    pub fn estimate(src: &[[f64; 2]], dst: &[[f64; 2]]) -> Result<Homography, Error> {
        if src.len() != dst.len() {
            return Err(Error::InvalidParameter(format!(
                "{} source points but {} destination points",
                src.len(),
                dst.len()
            )));
        }
        if src.len() < 4 {
            return Err(Error::NotEnough {
                what: "correspondences",
                found: src.len(),
                needed: 4,
            });
        }
        let (ts, ns) = normalisation(src)?;
        let (td, nd) = normalisation(dst)?;
        let mut ata = SMatrix::<f64, 9, 9>::zeros();
        for (s, d) in ns.iter().zip(&nd) {
            let (x, y, u, v) = (s[0], s[1], d[0], d[1]);
            let rows = [
                [-x, -y, -1.0, 0.0, 0.0, 0.0, u * x, u * y, u],
                [0.0, 0.0, 0.0, -x, -y, -1.0, v * x, v * y, v],
            ];
            for r in rows {
                let r = SMatrix::<f64, 1, 9>::from_row_slice(&r);
                ata += r.transpose() * r;
            }
        }
        let eigen = ata.symmetric_eigen();
        let (smallest, _) = eigen
            .eigenvalues
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .expect("nine eigenvalues");
        let h = eigen.eigenvectors.column(smallest);
        let hn = Matrix3::from_row_slice(h.as_slice());
        let td_inv = td
            .try_inverse()
            .ok_or_else(|| Error::DegenerateHomography("bad normalisation".into()))?;
        let m = td_inv * hn * ts;
        check_conditioning(&m)?;
        let scale = if m[(2, 2)].abs() > 1e-12 {
            m[(2, 2)]
        } else {
            m.norm()
        };
        Ok(Homography(m / scale))
    }
}

/// Levenberg–Marquardt refinement of `h` minimising the squared reprojection error in the destination image
/// over all pairs (in Hartley-normalised coordinates, so the 8×8 normal equations stay well conditioned);
/// returns `h` unchanged when no step reduces the error.
pub fn refine_reprojection(h: &Homography, src: &[[f64; 2]], dst: &[[f64; 2]]) -> Homography {
    let (Ok((ts, ns)), Ok((td, nd))) = (normalisation(src), normalisation(dst)) else {
        return *h;
    };
    let (Some(ts_inv), Some(td_inv)) = (ts.try_inverse(), td.try_inverse()) else {
        return *h;
    };
    let hn = td * h.0 * ts_inv;
    if hn[(2, 2)].abs() < 1e-12 {
        return *h;
    }
    let hn = hn / hn[(2, 2)];
    let mut params = SVector::<f64, 8>::from_iterator((0..8).map(|i| hn[(i / 3, i % 3)]));
    let to_matrix =
        |p: &SVector<f64, 8>| Matrix3::new(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], 1.0);
    let cost = |p: &SVector<f64, 8>| -> f64 {
        let m = Homography(to_matrix(p));
        ns.iter()
            .zip(&nd)
            .map(|(s, d)| squared_error(&m, *s, *d))
            .sum()
    };
    let mut current = cost(&params);
    let mut lambda = 1e-3;
    for _ in 0..20 {
        let mut jtj = SMatrix::<f64, 8, 8>::zeros();
        let mut jtr = SVector::<f64, 8>::zeros();
        for (s, d) in ns.iter().zip(&nd) {
            let (x, y) = (s[0], s[1]);
            let w = params[6] * x + params[7] * y + 1.0;
            if w.abs() < 1e-12 {
                return *h;
            }
            let u = (params[0] * x + params[1] * y + params[2]) / w;
            let v = (params[3] * x + params[4] * y + params[5]) / w;
            let ju = SVector::<f64, 8>::from_column_slice(&[
                x / w,
                y / w,
                1.0 / w,
                0.0,
                0.0,
                0.0,
                -u * x / w,
                -u * y / w,
            ]);
            let jv = SVector::<f64, 8>::from_column_slice(&[
                0.0,
                0.0,
                0.0,
                x / w,
                y / w,
                1.0 / w,
                -v * x / w,
                -v * y / w,
            ]);
            jtj += ju * ju.transpose() + jv * jv.transpose();
            jtr += ju * (d[0] - u) + jv * (d[1] - v);
        }
        let mut improved = false;
        for _ in 0..10 {
            let mut damped = jtj;
            for i in 0..8 {
                damped[(i, i)] *= 1.0 + lambda;
            }
            let Some(step) = damped.cholesky().map(|c| c.solve(&jtr)) else {
                break;
            };
            let candidate = params + step;
            let c = cost(&candidate);
            if c < current {
                params = candidate;
                current = c;
                lambda = (lambda / 10.0).max(1e-12);
                improved = true;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    let refined = td_inv * to_matrix(&params) * ts;
    if check_conditioning(&refined).is_err() {
        return *h;
    }
    Homography(refined / refined[(2, 2)])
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

/// Hartley normalisation: centroid to the origin, mean distance √2; fails when the points coincide or are
/// collinear.
fn normalisation(points: &[[f64; 2]]) -> Result<(Matrix3<f64>, Vec<[f64; 2]>), Error> {
    let n = points.len() as f64;
    let cx = points.iter().map(|p| p[0]).sum::<f64>() / n;
    let cy = points.iter().map(|p| p[1]).sum::<f64>() / n;
    let mean = points
        .iter()
        .map(|p| ((p[0] - cx).powi(2) + (p[1] - cy).powi(2)).sqrt())
        .sum::<f64>()
        / n;
    if mean < 1e-9 || !mean.is_finite() {
        return Err(Error::DegenerateHomography("all points coincide".into()));
    }
    // Collinear points: the scatter matrix has a (nearly) zero eigenvalue.
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in points {
        let (dx, dy) = ((p[0] - cx) / mean, (p[1] - cy) / mean);
        sxx += dx * dx / n;
        sxy += dx * dy / n;
        syy += dy * dy / n;
    }
    let smallest = 0.5 * (sxx + syy - ((sxx - syy).powi(2) + 4.0 * sxy * sxy).sqrt());
    if smallest < 1e-8 {
        return Err(Error::DegenerateHomography(
            "the points are collinear".into(),
        ));
    }
    let s = std::f64::consts::SQRT_2 / mean;
    let t = Matrix3::new(s, 0.0, -s * cx, 0.0, s, -s * cy, 0.0, 0.0, 1.0);
    Ok((
        t,
        points
            .iter()
            .map(|p| [s * (p[0] - cx), s * (p[1] - cy)])
            .collect(),
    ))
}

/// RANSAC settings.
#[derive(Clone, Debug, PartialEq)]
pub struct RansacParams {
    /// A correspondence is an inlier when its reprojection error is below this (pixels).
    pub threshold: f64,
    /// The most hypotheses drawn.
    pub max_iterations: usize,
    /// Stop once a hypothesis with this probability of having drawn an all-inlier sample is found.
    pub confidence: f64,
    /// Seed of the ChaCha8 generator drawing the samples.
    pub seed: u64,
}

impl Default for RansacParams {
    fn default() -> Self {
        Self {
            threshold: 3.0,
            max_iterations: 2000,
            confidence: 0.995,
            seed: 1,
        }
    }
}

/// The outcome of RANSAC.
#[derive(Clone, Debug, PartialEq)]
pub struct RansacResult {
    /// The homography re-estimated from all inliers.
    pub homography: Homography,
    /// One flag per correspondence: within the threshold of `homography`.
    pub inliers: Vec<bool>,
    /// How many hypotheses were drawn.
    pub iterations: usize,
}

impl RansacResult {
    /// The number of inliers.
    pub fn inlier_count(&self) -> usize {
        self.inliers.iter().filter(|&&b| b).count()
    }
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// A minimal sample is usable when no three of its points are (nearly) collinear in either image and every
/// triangle keeps its orientation (a homography of a visible plane does not mirror it).
fn sample_is_usable(src: &[[f64; 2]; 4], dst: &[[f64; 2]; 4]) -> bool {
    const TRIPLES: [[usize; 3]; 4] = [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]];
    TRIPLES.iter().all(|&[i, j, k]| {
        let a = cross(src[i], src[j], src[k]);
        let b = cross(dst[i], dst[j], dst[k]);
        a.abs() > 1.0 && b.abs() > 1.0 && (a > 0.0) == (b > 0.0)
    })
}

fn squared_error(h: &Homography, s: [f64; 2], d: [f64; 2]) -> f64 {
    match h.project(s) {
        Some(p) => (p[0] - d[0]).powi(2) + (p[1] - d[1]).powi(2),
        None => f64::INFINITY,
    }
}

/// The homography with the most correspondences within `params.threshold` (4-point samples drawn by a seeded
/// ChaCha8 generator, adaptive stopping), re-estimated by least squares (DLT, then Levenberg–Marquardt on the
/// reprojection error) on its inliers until the inlier set is stable; fails with fewer than 4 correspondences or when no usable sample exists.
pub fn ransac_homography(
    src: &[[f64; 2]],
    dst: &[[f64; 2]],
    params: &RansacParams,
) -> Result<RansacResult, Error> {
    if src.len() != dst.len() {
        return Err(Error::InvalidParameter(format!(
            "{} source points but {} destination points",
            src.len(),
            dst.len()
        )));
    }
    let n = src.len();
    if n < 4 {
        return Err(Error::NotEnough {
            what: "matches",
            found: n,
            needed: 4,
        });
    }
    let t2 = params.threshold * params.threshold;
    let count = |h: &Homography| {
        (0..n)
            .filter(|&i| squared_error(h, src[i], dst[i]) < t2)
            .count()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let mut best: Option<(Homography, usize)> = None;
    let mut needed = params.max_iterations;
    let mut iterations = 0;
    while iterations < needed.min(params.max_iterations) {
        iterations += 1;
        let idx = sample(&mut rng, n, 4);
        let s: [[f64; 2]; 4] = std::array::from_fn(|k| src[idx.index(k)]);
        let d: [[f64; 2]; 4] = std::array::from_fn(|k| dst[idx.index(k)]);
        if !sample_is_usable(&s, &d) {
            continue;
        }
        let Ok(h) = Homography::estimate(&s, &d) else {
            continue;
        };
        let inliers = count(&h);
        if best.as_ref().is_none_or(|(_, b)| inliers > *b) {
            best = Some((h, inliers));
            let w = inliers as f64 / n as f64;
            let p_fail = 1.0 - w.powi(4);
            if p_fail <= 1e-12 {
                needed = iterations;
            } else {
                let k = ((1.0 - params.confidence).ln() / p_fail.ln()).ceil();
                needed = if k.is_finite() {
                    k.max(1.0) as usize
                } else {
                    params.max_iterations
                };
            }
        }
    }
    let (mut h, _) = best.ok_or_else(|| {
        Error::DegenerateHomography(format!(
            "no usable 4-point sample among {n} correspondences"
        ))
    })?;
    let mut flags: Vec<bool> = (0..n)
        .map(|i| squared_error(&h, src[i], dst[i]) < t2)
        .collect();
    for _ in 0..5 {
        let (s, d): (Vec<_>, Vec<_>) = (0..n)
            .filter(|&i| flags[i])
            .map(|i| (src[i], dst[i]))
            .unzip();
        let Ok(linear) = Homography::estimate(&s, &d) else {
            break;
        };
        h = refine_reprojection(&linear, &s, &d);
        let refined_flags: Vec<bool> = (0..n)
            .map(|i| squared_error(&h, src[i], dst[i]) < t2)
            .collect();
        let stable = refined_flags == flags;
        flags = refined_flags;
        if stable {
            break;
        }
    }
    Ok(RansacResult {
        homography: h,
        inliers: flags,
        iterations,
    })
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
