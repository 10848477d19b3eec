//! Number formatting as C++ iostreams print a `double` by default (`%g`, 6 significant
//! digits), so that printed solver results read exactly like RAI's.

/// Formats `v` like `std::cout << v` with default flags: 6 significant digits, trailing
/// zeros dropped, scientific notation (`1e-05`, `1.23457e+06`) when the decimal exponent
/// is below -4 or at least 6; `inf`, `-inf`, `nan`.
///
/// ```
/// use ry_optim::format_g;
/// assert_eq!(format_g(0.00180398), "0.00180398");
/// assert_eq!(format_g(0.000824), "0.000824");
/// assert_eq!(format_g(1e-5), "1e-05");
/// assert_eq!(format_g(1234567.0), "1.23457e+06");
/// assert_eq!(format_g(0.0), "0");
/// assert_eq!(format_g(100.0), "100");
/// ```
#[must_use]
pub fn format_g(v: f64) -> String {
    format_g_precision(v, 6)
}

/// [`format_g`] with `precision` significant digits (`std::setprecision`).
#[must_use]
pub fn format_g_precision(v: f64, precision: usize) -> String {
    if v.is_nan() {
        return if v.is_sign_negative() {
            "-nan".into()
        } else {
            "nan".into()
        };
    }
    if v.is_infinite() {
        return if v < 0.0 { "-inf".into() } else { "inf".into() };
    }
    if v == 0.0 {
        return if v.is_sign_negative() {
            "-0".into()
        } else {
            "0".into()
        };
    }
    let p = precision.max(1);
    // Rounding to p significant digits first decides the exponent (9.999995 -> 10).
    let sci = format!("{:.*e}", p - 1, v);
    let (mantissa, exp) = match sci.split_once('e') {
        Some((m, e)) => (m.to_string(), e.parse::<i32>().unwrap_or(0)),
        None => (sci.clone(), 0),
    };
    let p_i32 = i32::try_from(p).unwrap_or(i32::MAX);
    if exp < -4 || exp >= p_i32 {
        let m = strip_zeros(&mantissa);
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{m}e{sign}{:02}", exp.unsigned_abs())
    } else {
        let decimals = usize::try_from(p_i32 - 1 - exp).unwrap_or(0);
        strip_zeros(&format!("{v:.decimals$}"))
    }
}

fn strip_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_iostream() {
        assert_eq!(format_g(0.519167), "0.519167");
        assert_eq!(format_g(0.00675523), "0.00675523");
        assert_eq!(format_g(-0.20278), "-0.20278");
        assert_eq!(format_g(1.0), "1");
        assert_eq!(format_g(0.0001), "0.0001");
        assert_eq!(format_g(0.00001234567), "1.23457e-05");
        assert_eq!(format_g(999999.4), "999999");
        assert_eq!(format_g(999999.6), "1e+06");
        assert_eq!(format_g(1.5e-4), "0.00015");
        assert_eq!(format_g(1e100), "1e+100");
        assert_eq!(format_g(-3.0), "-3");
        assert_eq!(format_g(f64::INFINITY), "inf");
        assert_eq!(format_g(123.456789), "123.457");
        assert_eq!(format_g(0.1 + 0.2), "0.3");
    }
}
