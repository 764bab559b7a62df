//! Convolutional policies (paper B §3.2): kernel extraction (Eq. 8), default weights (Eq. 9, 9') and policy
//! extension (Eq. 7), evaluated as a convolution of the belief map.

use crate::belief::Belief;
use crate::error::Error;
use crate::grid::SearchGrid;
use crate::policy::{Policy, TabularPolicy};
use rayon::prelude::*;

/// A k×k policy kernel: action weights at offsets (dx, dy) ∈ \[−r, r\]² from a state's cell (k = 2r + 1),
/// with the default weight of the baseline map it came from.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Kernel {
    size: usize,
    /// Row-major, row 0 at dy = −r, column 0 at dx = −r.
    weights: Vec<f64>,
    default_weight: f64,
    baseline_states: usize,
}

impl Kernel {
    /// Eq. 8: adds the k×k window centred on each free state's own cell of that state's layer, and divides each
    /// entry by Ψ, the number of layers whose (border-clipped) window has that entry. With `rotations`, the
    /// kernel is then averaged over its four 90° rotations. Also computes the Eq. 9 default weight.
    pub fn extract(policy: &TabularPolicy, size: usize, rotations: bool) -> Result<Self, Error> {
        if size.is_multiple_of(2) {
            return Err(Error::KernelSizeNotOdd(size));
        }
        let grid = policy.grid();
        let (w, h) = (grid.width(), grid.height());
        if size > w || size > h {
            return Err(Error::KernelTooLarge {
                size,
                width: w,
                height: h,
            });
        }
        let r = (size / 2) as i64;
        let mut sum = vec![0.0; size * size];
        let mut psi = vec![0usize; size * size];
        let (mut total, mut in_windows, mut window_entries) = (0.0, 0.0, 0usize);
        for s in grid.free_cells() {
            let layer = policy.layer(s);
            total += layer.iter().sum::<f64>();
            let (sx, sy) = grid.coords(s);
            for dy in -r..=r {
                for dx in -r..=r {
                    let (x, y) = (sx as i64 + dx, sy as i64 + dy);
                    if x < 0 || y < 0 || x >= w as i64 || y >= h as i64 {
                        continue;
                    }
                    let a = grid.index(x as usize, y as usize);
                    if grid.is_blocked(a) {
                        continue;
                    }
                    let k = ((dy + r) as usize) * size + (dx + r) as usize;
                    sum[k] += layer[a];
                    psi[k] += 1;
                    in_windows += layer[a];
                    window_entries += 1;
                }
            }
        }
        let mut weights: Vec<f64> = sum
            .iter()
            .zip(&psi)
            .map(|(&s, &c)| if c > 0 { s / c as f64 } else { 0.0 })
            .collect();
        if rotations {
            weights = average_rotations(&weights, size);
        }
        let states = grid.free_count();
        let outside_entries = states * states - window_entries;
        // Eq. 9: the mean baseline weight outside the windows (zero when the windows cover everything).
        let default_weight = if outside_entries > 0 {
            ((total - in_windows) / outside_entries as f64).max(0.0)
        } else {
            0.0
        };
        Ok(Kernel {
            size,
            weights,
            default_weight,
            baseline_states: states,
        })
    }

    /// The kernel side k.
    pub fn size(&self) -> usize {
        self.size
    }

    /// The weight at offset (`dx`, `dy`) from the state's cell, |dx|, |dy| ≤ k/2.
    pub fn at(&self, dx: i64, dy: i64) -> f64 {
        let r = (self.size / 2) as i64;
        self.weights[((dy + r) as usize) * self.size + (dx + r) as usize]
    }

    /// The weights, row-major from offset (−r, −r).
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The Eq. 9 default weight w_d of the baseline map.
    pub fn default_weight(&self) -> f64 {
        self.default_weight
    }

    /// The number of states N_B of the baseline map.
    pub fn baseline_states(&self) -> usize {
        self.baseline_states
    }

    /// Eq. 9': the default weight rescaled for a map of `states` states,
    /// ŵ_d = w_d · (N_B − |K|) / (N_L − |K|), so that the share of weight outside the kernel stays that of the
    /// baseline map. Maps no larger than the kernel keep w_d.
    pub fn rescaled_default_weight(&self, states: usize) -> f64 {
        let k = (self.size * self.size) as f64;
        let (nb, nl) = (self.baseline_states as f64, states as f64);
        if nl <= k || nb <= k {
            self.default_weight
        } else {
            self.default_weight * (nb - k) / (nl - k)
        }
    }
}

/// The mean of a square kernel's four 90° rotations.
fn average_rotations(weights: &[f64], size: usize) -> Vec<f64> {
    let mut out = vec![0.0; size * size];
    let mut cur = weights.to_vec();
    for _ in 0..4 {
        for (o, c) in out.iter_mut().zip(&cur) {
            *o += c / 4.0;
        }
        // Rotate by 90°: new[row][col] = old[size − 1 − col][row].
        let mut next = vec![0.0; size * size];
        for row in 0..size {
            for col in 0..size {
                next[row * size + col] = cur[(size - 1 - col) * size + row];
            }
        }
        cur = next;
    }
    out
}

/// The convolutional policy of a (large) map, Eq. 7: the layer of state s is the kernel centred on s's cell
/// (clipped at the border and at obstacles), the rescaled default weight ŵ_d (Eq. 9') on every other free cell,
/// normalised. Stored as the kernel plus one normaliser per cell, never as an N×N matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvPolicy {
    kernel: Kernel,
    default_weight: f64,
    width: usize,
    height: usize,
    blocked: Vec<bool>,
    /// 1 / (sum of state s's layer) per cell, 0 for obstacles.
    inv_norm: Vec<f64>,
}

impl ConvPolicy {
    /// Extends `kernel` to `grid`; fails when the kernel is larger than the map.
    pub fn new(kernel: &Kernel, grid: &SearchGrid) -> Result<Self, Error> {
        let mut policy = ConvPolicy {
            kernel: kernel.clone(),
            default_weight: kernel.rescaled_default_weight(grid.free_count()),
            width: 0,
            height: 0,
            blocked: Vec::new(),
            inv_norm: Vec::new(),
        };
        policy.set_map(grid)?;
        Ok(policy)
    }

    /// Re-extends the kernel to a changed map (obstacles added or removed): one convolution of the free mask.
    /// Fails when the kernel is larger than the map.
    pub fn set_map(&mut self, grid: &SearchGrid) -> Result<(), Error> {
        if self.kernel.size > grid.width() || self.kernel.size > grid.height() {
            return Err(Error::KernelTooLarge {
                size: self.kernel.size,
                width: grid.width(),
                height: grid.height(),
            });
        }
        self.default_weight = self.kernel.rescaled_default_weight(grid.free_count());
        self.width = grid.width();
        self.height = grid.height();
        self.blocked = grid.blocked().to_vec();
        let free: Vec<f64> = self
            .blocked
            .iter()
            .map(|&b| if b { 0.0 } else { 1.0 })
            .collect();
        // Layer sum of s: Σ_{a free in window(s)} (K(a − s) − ŵ_d) + ŵ_d · #free.
        let shifted = self.shifted_kernel();
        let mut sums = vec![0.0; free.len()];
        correlate(
            &free,
            self.width,
            self.height,
            &shifted,
            self.kernel.size,
            false,
            &mut sums,
        );
        let base = self.default_weight * grid.free_count() as f64;
        for (i, inv) in sums.iter_mut().enumerate() {
            let total = base + *inv;
            *inv = if self.blocked[i] || total <= 0.0 {
                0.0
            } else {
                1.0 / total
            };
        }
        self.inv_norm = sums;
        Ok(())
    }

    /// The default weight ŵ_d in use (Eq. 9').
    pub fn default_weight(&self) -> f64 {
        self.default_weight
    }

    /// The kernel.
    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }

    /// The normalised layer of state `s` (its action weights over the map). O(N): for inspection and tests.
    pub fn layer(&self, s: usize) -> Vec<f64> {
        let r = (self.kernel.size / 2) as i64;
        let (sx, sy) = ((s % self.width) as i64, (s / self.width) as i64);
        (0..self.blocked.len())
            .map(|a| {
                if self.blocked[a] {
                    return 0.0;
                }
                let (dx, dy) = ((a % self.width) as i64 - sx, (a / self.width) as i64 - sy);
                let w = if dx.abs() <= r && dy.abs() <= r {
                    self.kernel.at(dx, dy)
                } else {
                    self.default_weight
                };
                w * self.inv_norm[s]
            })
            .collect()
    }

    /// K − ŵ_d, the part of each layer that the convolution adds to the uniform default.
    fn shifted_kernel(&self) -> Vec<f64> {
        self.kernel
            .weights
            .iter()
            .map(|w| w - self.default_weight)
            .collect()
    }
}

impl Policy for ConvPolicy {
    /// score(a) = Σ_s B(s)/Z_s · layer_s(a) = ŵ_d Σ_s B'(s) + Σ_{δ ∈ K} B'(a − δ) (K(δ) − ŵ_d), B' = B/Z:
    /// one correlation of the normalised belief map with the kernel, O(N · k²).
    fn action_weights(&self, belief: &Belief, out: &mut [f64]) {
        let scaled: Vec<f64> = belief
            .probs()
            .iter()
            .zip(&self.inv_norm)
            .map(|(b, z)| b * z)
            .collect();
        let base = self.default_weight * scaled.iter().sum::<f64>();
        let shifted = self.shifted_kernel();
        out.iter_mut().for_each(|o| *o = base);
        correlate(
            &scaled,
            self.width,
            self.height,
            &shifted,
            self.kernel.size,
            true,
            out,
        );
        for (o, &b) in out.iter_mut().zip(&self.blocked) {
            if b || *o < 0.0 {
                *o = 0.0;
            }
        }
    }
}

/// Grids with more cells than this are convolved with their rows spread over threads.
const PARALLEL_CELLS: usize = 1 << 14;

/// out(p) += Σ_δ k(δ) · src(p + σδ) over the offsets δ of the k×k kernel `k` with p + σδ inside the map, where
/// σ = −1 when `reflect` (convolution: the layers of states around an action) and +1 otherwise (correlation:
/// the actions around a state). Row by row, so that an output row stays in cache over all kernel entries.
fn correlate(
    src: &[f64],
    width: usize,
    height: usize,
    kernel: &[f64],
    size: usize,
    reflect: bool,
    out: &mut [f64],
) {
    let r = (size / 2) as i64;
    let sign = if reflect { -1 } else { 1 };
    let row = |y: usize, orow: &mut [f64]| {
        for ky in 0..size {
            let sy = y as i64 + sign * (ky as i64 - r);
            if sy < 0 || sy >= height as i64 {
                continue;
            }
            let srow = &src[sy as usize * width..(sy as usize + 1) * width];
            for kx in 0..size {
                let kw = kernel[ky * size + kx];
                if kw == 0.0 {
                    continue;
                }
                let dx = sign * (kx as i64 - r);
                let x_lo = (-dx).max(0) as usize;
                let x_hi = (width as i64 - dx).min(width as i64);
                if x_hi <= x_lo as i64 {
                    continue;
                }
                let x_hi = x_hi as usize;
                let s0 = (x_lo as i64 + dx) as usize;
                for (o, s) in orow[x_lo..x_hi]
                    .iter_mut()
                    .zip(&srow[s0..s0 + (x_hi - x_lo)])
                {
                    *o += kw * s;
                }
            }
        }
    };
    if width * height > PARALLEL_CELLS {
        out.par_chunks_mut(width)
            .enumerate()
            .for_each(|(y, orow)| row(y, orow));
    } else {
        for (y, orow) in out.chunks_mut(width).enumerate() {
            row(y, orow);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hand-computed 5×5 → 3×3 case: W[s][s] = 1 for every state; W[s][s + (1, 0)] = x_s + 1 where that
    /// cell exists; W[s][s + (−1, −1)] = 0.5 where it exists; and one weight 4 from state (0, 0) to the far
    /// corner (4, 4), outside every window.
    fn hand_policy() -> TabularPolicy {
        let g = SearchGrid::open(5, 5).unwrap();
        let n = 25;
        let mut w = vec![0.0; n * n];
        for s in 0..n {
            let (x, y) = (s % 5, s / 5);
            w[s * n + s] = 1.0;
            if x < 4 {
                w[s * n + s + 1] = x as f64 + 1.0;
            }
            if x >= 1 && y >= 1 {
                w[s * n + s - 6] = 0.5;
            }
        }
        w[24] = 4.0;
        TabularPolicy::new(&g, w).unwrap()
    }

    #[test]
    fn kernel_extraction_on_a_hand_computed_5x5_to_3x3_case() {
        let p = hand_policy();
        // Row sums before normalisation: state (x, y) has 1 + (x + 1 if x < 4) + (0.5 if x, y ≥ 1), plus 4 for
        // state 0. Work with the normalised weights w̃ = w / rowsum.
        let rowsum = |x: usize, y: usize| {
            let mut r = 1.0;
            if x < 4 {
                r += x as f64 + 1.0;
            }
            if x >= 1 && y >= 1 {
                r += 0.5;
            }
            if x == 0 && y == 0 {
                r += 4.0;
            }
            r
        };
        let k = Kernel::extract(&p, 3, false).unwrap();
        // Centre: Ψ = 25 states, each contributes 1 / rowsum.
        let centre: f64 = (0..25).map(|s| 1.0 / rowsum(s % 5, s / 5)).sum::<f64>() / 25.0;
        assert!((k.at(0, 0) - centre).abs() < 1e-12);
        // Offset (+1, 0): Ψ = 20 states with x ≤ 3.
        let right: f64 = (0..25)
            .filter(|s| s % 5 < 4)
            .map(|s| (s % 5 + 1) as f64 / rowsum(s % 5, s / 5))
            .sum::<f64>()
            / 20.0;
        assert!((k.at(1, 0) - right).abs() < 1e-12);
        // Offset (−1, −1): Ψ = 16 states with x, y ≥ 1.
        let diag: f64 = (0..25)
            .filter(|s| s % 5 >= 1 && s / 5 >= 1)
            .map(|s| 0.5 / rowsum(s % 5, s / 5))
            .sum::<f64>()
            / 16.0;
        assert!((k.at(-1, -1) - diag).abs() < 1e-12);
        for (dx, dy) in [(-1, 0), (0, 1), (1, 1), (-1, 1), (0, -1), (1, -1)] {
            assert_eq!(k.at(dx, dy), 0.0);
        }
        // Eq. 9: the only weight outside the windows is 4 / rowsum(0, 0) = 4 / 6; the clipped windows hold
        // 13 × 13 = 169 of the 625 entries.
        let wd = (4.0 / 6.0) / (625.0 - 169.0);
        assert!((k.default_weight() - wd).abs() < 1e-15);
        // Eq. 9' for a 7×7 map: ŵ_d = w_d (25 − 9) / (49 − 9).
        assert!((k.rescaled_default_weight(49) - wd * 16.0 / 40.0).abs() < 1e-15);
        assert!((k.rescaled_default_weight(9) - wd).abs() < 1e-15);
    }

    #[test]
    fn rotation_averaging_makes_the_kernel_symmetric() {
        let k = Kernel::extract(&hand_policy(), 3, true).unwrap();
        let e = k.at(1, 0);
        for (dx, dy) in [(-1, 0), (0, 1), (0, -1)] {
            assert!((k.at(dx, dy) - e).abs() < 1e-12);
        }
        let d = k.at(1, 1);
        assert!(d > 0.0);
        for (dx, dy) in [(-1, -1), (-1, 1), (1, -1)] {
            assert!((k.at(dx, dy) - d).abs() < 1e-12);
        }
    }

    #[test]
    fn kernel_larger_than_the_map_or_even_is_an_error() {
        let p = hand_policy();
        let err = Kernel::extract(&p, 7, false).unwrap_err();
        assert!(
            matches!(err, Error::KernelTooLarge { size: 7, .. }),
            "{err}"
        );
        assert!(err.to_string().contains("larger than the 5x5 map"));
        assert!(matches!(
            Kernel::extract(&p, 4, false),
            Err(Error::KernelSizeNotOdd(4))
        ));
        let k = Kernel::extract(&p, 5, false).unwrap();
        let small = SearchGrid::open(4, 9).unwrap();
        assert!(matches!(
            ConvPolicy::new(&k, &small),
            Err(Error::KernelTooLarge {
                size: 5,
                width: 4,
                height: 9
            })
        ));
    }

    /// The convolution gives the same action weights as the explicit Eq. 7 layers.
    #[test]
    fn convolution_equals_the_materialised_policy() {
        let k = Kernel::extract(&hand_policy(), 3, false).unwrap();
        let mut blocked = vec![false; 8 * 6];
        blocked[3 * 8 + 4] = true;
        blocked[3 * 8 + 5] = true;
        let g = SearchGrid::from_blocked(8, 6, blocked).unwrap();
        let cc = ConvPolicy::new(&k, &g).unwrap();
        assert!((cc.default_weight() - k.rescaled_default_weight(46)).abs() < 1e-15);
        let b = Belief::uniform_plus_gaussian(&g, 10, 1.5, 0.5).unwrap();
        let mut fast = vec![0.0; g.len()];
        cc.action_weights(&b, &mut fast);
        let mut slow = vec![0.0; g.len()];
        for s in g.free_cells() {
            let layer = cc.layer(s);
            assert!((layer.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            for (o, l) in slow.iter_mut().zip(&layer) {
                *o += b.get(s) * l;
            }
        }
        for (f, s) in fast.iter().zip(&slow) {
            assert!((f - s).abs() < 1e-12, "{f} vs {s}");
        }
        assert!((fast.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
}
