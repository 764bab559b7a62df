//! The statistics the grid and team experiments report: 95 % confidence intervals of a mean, a paired
//! one-sided test, an equivalence test (two one-sided tests, TOST) and the sign test. Normal approximations
//! over trials (the experiments run hundreds to thousands of trials per point), exact binomial for the sign
//! test.

/// A mean over trials with its 95 % confidence interval (normal approximation: mean ± 1.96 · standard error).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeanCi {
    /// The mean.
    pub mean: f64,
    /// The standard error of the mean.
    pub se: f64,
    /// Half the width of the 95 % interval, 1.96 · `se`.
    pub half_width: f64,
}

/// The mean of `xs` with its standard error and 95 % interval (all 0 for no values; `se` 0 for one).
pub fn mean_ci95(xs: &[f64]) -> MeanCi {
    let n = xs.len() as f64;
    if xs.is_empty() {
        return MeanCi {
            mean: 0.0,
            se: 0.0,
            half_width: 0.0,
        };
    }
    let mean = xs.iter().sum::<f64>() / n;
    let var = if xs.len() > 1 {
        xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    let se = (var / n).sqrt();
    MeanCi {
        mean,
        se,
        half_width: 1.96 * se,
    }
}

/// A paired comparison of two methods run on the same trials.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Paired {
    /// Mean of a − b over the pairs, with its 95 % interval.
    pub difference: MeanCi,
    /// One-sided p-value of "a > b" (H0: mean difference ≤ 0), normal approximation.
    pub p_greater: f64,
}

/// Paired test of `a` against `b` (the same trials, in the same order): the mean difference and the
/// one-sided p-value of mean(a − b) > 0. With no spread in the differences, p is 0 when the mean difference
/// is positive and 1 otherwise. Panics when the lengths differ.
pub fn paired(a: &[f64], b: &[f64]) -> Paired {
    assert_eq!(a.len(), b.len(), "paired samples of different lengths");
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let difference = mean_ci95(&d);
    let p_greater = if difference.se > 0.0 {
        1.0 - normal_cdf(difference.mean / difference.se)
    } else if difference.mean > 0.0 {
        0.0
    } else {
        1.0
    };
    Paired {
        difference,
        p_greater,
    }
}

/// Two one-sided tests of equivalence within ±`margin` for a difference estimate `difference` with standard
/// error `se`: H0 is |true difference| ≥ margin. Equivalence is shown at level α when both one-sided
/// p-values are below α, i.e. when the (1 − 2α) interval lies inside (−margin, margin).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tost {
    /// The difference estimate.
    pub difference: f64,
    /// Its standard error.
    pub se: f64,
    /// The equivalence margin.
    pub margin: f64,
    /// p-value of H0: difference ≤ −margin.
    pub p_lower: f64,
    /// p-value of H0: difference ≥ +margin.
    pub p_upper: f64,
}

impl Tost {
    /// The TOST p-value: the larger of the two one-sided ones.
    pub fn p(&self) -> f64 {
        self.p_lower.max(self.p_upper)
    }

    /// True when equivalence within ±margin is shown at level `alpha`.
    pub fn equivalent(&self, alpha: f64) -> bool {
        self.p() < alpha
    }
}

/// TOST for a difference estimate and its standard error (normal approximation).
pub fn tost(difference: f64, se: f64, margin: f64) -> Tost {
    let one_sided = |z: f64| 1.0 - normal_cdf(z);
    let (p_lower, p_upper) = if se > 0.0 {
        (
            one_sided((difference + margin) / se),
            one_sided((margin - difference) / se),
        )
    } else {
        let inside = difference.abs() < margin;
        let p = if inside { 0.0 } else { 1.0 };
        (p, p)
    };
    Tost {
        difference,
        se,
        margin,
        p_lower,
        p_upper,
    }
}

/// TOST for the difference of two success fractions from independent samples: `a` successes of `na`
/// trials against `b` of `nb` (Wald standard error).
pub fn tost_proportions(a: usize, na: usize, b: usize, nb: usize, margin: f64) -> Tost {
    let (pa, pb) = (a as f64 / na as f64, b as f64 / nb as f64);
    let se = (pa * (1.0 - pa) / na as f64 + pb * (1.0 - pb) / nb as f64).sqrt();
    tost(pa - pb, se, margin)
}

/// Two-sided exact sign test: `positive` and `negative` signs (ties left out); the probability under
/// p = 1/2 of a split at least as uneven. 1 when there are no signs.
pub fn sign_test(positive: usize, negative: usize) -> f64 {
    let n = positive + negative;
    if n == 0 {
        return 1.0;
    }
    let k = positive.min(negative);
    // P(X ≤ k) for X ~ Binomial(n, 1/2), summed in log space.
    let ln_half_n = n as f64 * 0.5f64.ln();
    let mut ln_choose = 0.0;
    let mut tail = 0.0;
    for i in 0..=k {
        if i > 0 {
            ln_choose += ((n - i + 1) as f64).ln() - (i as f64).ln();
        }
        tail += (ln_choose + ln_half_n).exp();
    }
    (2.0 * tail).min(1.0)
}

/// The standard normal distribution function Φ(z) (Abramowitz & Stegun 7.1.26 for erf, error below 1.5e-7).
pub fn normal_cdf(z: f64) -> f64 {
    let x = z.abs() / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.327_591_1 * x);
    let poly = t
        * (0.254_829_592
            + t * (-0.284_496_736
                + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
    let erf = 1.0 - poly * (-x * x).exp();
    if z >= 0.0 {
        0.5 * (1.0 + erf)
    } else {
        0.5 * (1.0 - erf)
    }
}

/// The two-sided two-proportion z-test (pooled) of `a` and `b` successes out of `n` trials each: (z, p).
pub fn two_proportion_z_test(a: usize, b: usize, n: usize) -> (f64, f64) {
    let (pa, pb) = (a as f64 / n as f64, b as f64 / n as f64);
    let pooled = (a + b) as f64 / (2 * n) as f64;
    let se = (pooled * (1.0 - pooled) * 2.0 / n as f64).sqrt();
    if se == 0.0 {
        return (0.0, 1.0);
    }
    let z = (pb - pa) / se;
    (z, 2.0 * (1.0 - normal_cdf(z.abs())))
}

/// Holm's step-down adjustment of `p` values (same order as given).
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let mut adjusted = vec![0.0; m];
    let mut running: f64 = 0.0;
    for (rank, &i) in order.iter().enumerate() {
        running = running.max(((m - rank) as f64 * p[i]).min(1.0));
        adjusted[i] = running;
    }
    adjusted
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_cdf_matches_known_values() {
        for (z, p) in [
            (0.0, 0.5),
            (1.96, 0.975_002_105),
            (-1.644_853_627, 0.05),
            (3.0, 0.998_650_102),
        ] {
            assert!(
                (normal_cdf(z) - p).abs() < 1e-6,
                "Φ({z}) = {}",
                normal_cdf(z)
            );
        }
    }

    #[test]
    fn mean_ci_and_paired_test() {
        let ci = mean_ci95(&[1.0, 2.0, 3.0, 4.0]);
        assert!((ci.mean - 2.5).abs() < 1e-12);
        // sd = 1.29099, se = 0.645497.
        assert!((ci.se - 0.645_497).abs() < 1e-5 && (ci.half_width - 1.96 * ci.se).abs() < 1e-12);
        // a exceeds b by 1 in 60 of 100 pairs, equal otherwise: mean 0.6, clearly > 0.
        let a: Vec<f64> = (0..100).map(|i| if i < 60 { 1.0 } else { 0.0 }).collect();
        let b = vec![0.0; 100];
        let t = paired(&a, &b);
        assert!((t.difference.mean - 0.6).abs() < 1e-12 && t.p_greater < 1e-6);
        assert!(paired(&b, &a).p_greater > 0.999);
        // Identical samples: no evidence either way.
        assert_eq!(paired(&a, &a).p_greater, 1.0);
    }

    #[test]
    fn tost_shows_equivalence_only_inside_the_margin() {
        // 1000 trials each, 0.80 vs 0.81: the 90 % interval −0.01 ± 0.029 lies inside ±0.03? Not quite:
        // se = 0.0177, upper end 0.019, lower end −0.039 < −0.03: not shown.
        let t = tost_proportions(800, 1000, 810, 1000, 0.03);
        assert!(!t.equivalent(0.05), "{t:?}");
        // 10 000 trials each, the same rates: se 0.0056, both ends inside ±0.03.
        let t = tost_proportions(8000, 10_000, 8100, 10_000, 0.03);
        assert!(t.equivalent(0.05), "{t:?}");
        // A real gap of 5 points is never equivalent within 3.
        assert!(!tost_proportions(85_000, 100_000, 80_000, 100_000, 0.03).equivalent(0.05));
        // p_lower tests the lower bound: a positive difference makes it small.
        let t = tost(0.0, 0.01, 0.03);
        assert!((t.p_lower - t.p_upper).abs() < 1e-12 && t.p() < 0.01);
    }

    #[test]
    fn sign_test_is_the_exact_binomial_tail() {
        // 8 of 8 the same sign: 2 · 2^-8.
        assert!((sign_test(8, 0) - 2.0 / 256.0).abs() < 1e-12);
        // 6 against 2: 2 · (1 + 8 + 28) / 256.
        assert!((sign_test(2, 6) - 2.0 * 37.0 / 256.0).abs() < 1e-12);
        assert_eq!(sign_test(4, 4), 1.0);
        assert_eq!(sign_test(0, 0), 1.0);
    }

    #[test]
    fn z_test_and_holm_match_known_values() {
        // 500/1000 vs 550/1000: z = 0.05 / sqrt(0.525 * 0.475 * 0.002) = 2.2396, p = 0.0251.
        let (z, p) = two_proportion_z_test(500, 550, 1000);
        assert!((z - 2.2396).abs() < 1e-3, "{z}");
        assert!((p - 0.02512).abs() < 1e-4, "{p}");
        assert_eq!(two_proportion_z_test(0, 0, 10), (0.0, 1.0));
        let adj = holm(&[0.01, 0.04, 0.03]);
        assert!((adj[0] - 0.03).abs() < 1e-12);
        assert!((adj[2] - 0.06).abs() < 1e-12);
        assert!((adj[1] - 0.06).abs() < 1e-12);
    }
}
