//! Non-negative reals with an extended exponent: `m · 2^e`, `m ∈ [0.5, 1)`. Products of thousands
//! of probabilities neither underflow nor lose relative precision (f64's 53-bit mantissa is kept).

/// A non-negative number `m · 2^e`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ext {
    m: f64,
    e: i64,
}

impl Ext {
    /// Zero.
    pub const ZERO: Ext = Ext { m: 0.0, e: 0 };
    /// One.
    pub const ONE: Ext = Ext { m: 0.5, e: 1 };

    /// From a non-negative finite float.
    pub fn from_f64(x: f64) -> Ext {
        Ext { m: x, e: 0 }.normalized()
    }

    fn normalized(self) -> Ext {
        let mut m = self.m;
        let mut e = self.e;
        if m == 0.0 || !m.is_finite() {
            return Ext { m, e: 0 };
        }
        let mut bits = m.to_bits();
        let mut exp = ((bits >> 52) & 0x7ff) as i64;
        if exp == 0 {
            m *= 18446744073709551616.0; // 2^64: lift subnormals
            e -= 64;
            bits = m.to_bits();
            exp = ((bits >> 52) & 0x7ff) as i64;
        }
        let mant = f64::from_bits((bits & !(0x7ffu64 << 52)) | (1022u64 << 52));
        Ext {
            m: mant,
            e: e + exp - 1022,
        }
    }

    /// Whether this is exactly zero.
    pub fn is_zero(self) -> bool {
        self.m == 0.0
    }

    /// Sum.
    pub fn plus(self, o: Ext) -> Ext {
        if self.m == 0.0 {
            return o;
        }
        if o.m == 0.0 {
            return self;
        }
        let (big, small) = if self.e >= o.e { (self, o) } else { (o, self) };
        let d = small.e - big.e;
        if d < -1100 {
            return big;
        }
        Ext {
            m: big.m + small.m * pow2(d),
            e: big.e,
        }
        .normalized()
    }

    /// Product.
    pub fn times(self, o: Ext) -> Ext {
        if self.m == 0.0 || o.m == 0.0 {
            return Ext::ZERO;
        }
        Ext {
            m: self.m * o.m,
            e: self.e + o.e,
        }
        .normalized()
    }

    /// `self / o` as a float (the ratio of two counts: a conditional probability).
    pub fn ratio(self, o: Ext) -> f64 {
        if self.m == 0.0 {
            return 0.0;
        }
        (self.m / o.m) * pow2(self.e - o.e)
    }

    /// The value as a float (may underflow to 0).
    pub fn to_f64(self) -> f64 {
        self.m * pow2(self.e)
    }

    /// Natural logarithm.
    pub fn ln(self) -> f64 {
        self.m.ln() + self.e as f64 * std::f64::consts::LN_2
    }
}

fn pow2(e: i64) -> f64 {
    if e < -1074 {
        0.0
    } else if e > 1023 {
        f64::INFINITY
    } else if e < -1022 {
        f64::from_bits(1u64 << (e + 1074))
    } else {
        f64::from_bits(((e + 1023) as u64) << 52)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiny_products_keep_precision() {
        let p = Ext::from_f64(0.3);
        let mut acc = Ext::ONE;
        for _ in 0..2000 {
            acc = acc.times(p);
        }
        let expected = 2000.0 * 0.3f64.ln();
        assert!((acc.ln() - expected).abs() < 1e-9 * expected.abs());
        let twice = acc.plus(acc);
        assert!((twice.ratio(acc) - 2.0).abs() < 1e-15);
        assert_eq!(Ext::from_f64(0.25).plus(Ext::from_f64(0.5)).to_f64(), 0.75);
        assert_eq!(
            Ext::from_f64(5e-324).times(Ext::from_f64(2.0)).to_f64(),
            1e-323
        );
    }
}
