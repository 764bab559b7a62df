//! ProbLog 2.3.0's result table: keys right-aligned to the longest, `:`, a tab, then the value as
//! `%.8g` left-aligned in 10 columns; rows sorted by the key's text.

/// Formats `(atom text, probability)` rows exactly as `problog FILE.pl` prints them (with the
/// trailing newline `print` adds; empty when there are no queries).
pub fn format_results(rows: &[(String, f64)]) -> String {
    let mut sorted: Vec<&(String, f64)> = rows.iter().collect();
    sorted.sort_by(|a, b| a.0.cmp(&b.0));
    sorted.dedup_by(|a, b| a.0 == b.0);
    let width = sorted
        .iter()
        .map(|r| r.0.chars().count())
        .max()
        .unwrap_or(0);
    let mut out = String::new();
    for (key, p) in sorted {
        let pad = width - key.chars().count();
        out.push_str(&" ".repeat(pad));
        out.push_str(key);
        out.push_str(":\t");
        out.push_str(&format!("{:<10}", format_g8(*p)));
        out.push('\n');
    }
    if out.is_empty() {
        out.push('\n');
    }
    out
}

/// C's `%.8g`.
pub fn format_g8(x: f64) -> String {
    format_g(x, 8)
}

/// C's `%.{prec}g`: `prec` significant digits, trailing zeros removed, exponent form outside
/// [1e-4, 10^prec).
pub fn format_g(x: f64, prec: usize) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if x == 0.0 {
        return if x.is_sign_negative() {
            "-0".into()
        } else {
            "0".into()
        };
    }
    let sci = format!("{:.*e}", prec - 1, x);
    let (mant, exp) = sci.split_once('e').expect("exponent");
    let exp: i32 = exp.parse().expect("exponent");
    if exp < -4 || exp >= prec as i32 {
        let mant = strip_zeros(mant);
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{mant}e{sign}{:02}", exp.abs())
    } else {
        let decimals = (prec as i32 - 1 - exp).max(0) as usize;
        strip_zeros(&format!("{:.*}", decimals, x)).to_string()
    }
}

fn strip_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_g() {
        assert_eq!(format_g8(0.576184490123), "0.57618449");
        assert_eq!(format_g8(1.0), "1");
        assert_eq!(format_g8(0.0), "0");
        assert_eq!(format_g8(0.75), "0.75");
        assert_eq!(format_g8(1.23456789e-7), "1.2345679e-07");
        assert_eq!(format_g8(0.00012345), "0.00012345");
        assert_eq!(format_g8(0.999999999), "1");
    }

    #[test]
    fn table_layout() {
        let rows = vec![
            ("is_in(coke,table)".to_string(), 0.57618449),
            ("a".to_string(), 1.0),
        ];
        assert_eq!(
            format_results(&rows),
            "                a:\t1         \nis_in(coke,table):\t0.57618449\n"
        );
    }
}
