//! APT numbers: what counts as one, and how the writer reproduces a field's format.

use std::fmt::Write as _;

/// Why a field is not a usable number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum NumberError {
    /// The field is empty.
    Empty,
    /// The field is not an APT number (a letter in it, two points, ...).
    NotANumber,
    /// The field spells NaN or infinity, or its exponent puts it out of the f64 range.
    NonFinite,
}

/// Parses one APT number: an optional sign, digits with at most one decimal point, and an
/// optional `E` exponent.
///
/// The grammar is checked by hand because `f64::from_str` also takes `inf`, `NaN` and
/// `infinity`, which no CAM system writes and which must be reported, not propagated.
pub(crate) fn parse_number(field: &str) -> Result<f64, NumberError> {
    if field.is_empty() {
        return Err(NumberError::Empty);
    }
    if !is_apt_number(field.as_bytes()) {
        let lower = field.trim_start_matches(['+', '-']).to_ascii_lowercase();
        return Err(if matches!(lower.as_str(), "nan" | "inf" | "infinity") {
            NumberError::NonFinite
        } else {
            NumberError::NotANumber
        });
    }
    match field.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(NumberError::NonFinite),
        Err(_) => Err(NumberError::NotANumber),
    }
}

fn is_apt_number(b: &[u8]) -> bool {
    let mut i = usize::from(matches!(b.first(), Some(b'+' | b'-')));
    let int_start = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let mut digits = i - int_start;
    if i < b.len() && b[i] == b'.' {
        i += 1;
        let frac_start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        digits += i - frac_start;
    }
    if digits == 0 {
        return false;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        i += 1;
        if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
            i += 1;
        }
        let exp_start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i == exp_start {
            return false;
        }
    }
    i == b.len()
}

/// The number of digits after the decimal point of a field as written (before any exponent).
pub(crate) fn decimals(field: &str) -> usize {
    field.find('.').map_or(0, |dot| field[dot + 1..].bytes().take_while(u8::is_ascii_digit).count())
}

/// Writes `value` with `decimals` digits after the point, as NX does: no exponent, and no
/// `-0.000` for a value that rounds to zero.
pub(crate) fn write_fixed(out: &mut String, value: f64, decimals: usize) {
    let start = out.len();
    // Writing to a String cannot fail.
    let _ = write!(out, "{value:.decimals$}");
    if out.as_bytes().get(start) == Some(&b'-')
        && out[start + 1..].bytes().all(|b| b == b'0' || b == b'.')
    {
        out.remove(start);
    }
}

/// Shortens a field for an error message, so a 10 MB line does not become a 10 MB message.
pub(crate) fn shown(field: &str) -> String {
    const MAX: usize = 40;
    match field.char_indices().nth(MAX) {
        None => field.to_owned(),
        Some((cut, _)) => format!("{}...", &field[..cut]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn apt_numbers() {
        for (s, v) in [("1", 1.0), ("-2.5", -2.5), ("+.5", 0.5), ("3.", 3.0), ("1E3", 1000.0)] {
            assert_eq!(parse_number(s), Ok(v), "{s}");
        }
        assert_eq!(parse_number("1.5e-2"), Ok(0.015));
        for s in ["1.2x", ".", "-", "1e", "1..2", "0x10", "1,0", " 1", "1e+"] {
            assert_eq!(parse_number(s), Err(NumberError::NotANumber), "{s}");
        }
        for s in ["NaN", "inf", "-Infinity", "1e999", "-1E400"] {
            assert_eq!(parse_number(s), Err(NumberError::NonFinite), "{s}");
        }
        assert_eq!(parse_number(""), Err(NumberError::Empty));
    }

    #[test]
    fn fixed_format_has_no_negative_zero() {
        let mut s = String::new();
        write_fixed(&mut s, -0.000_000_01, 7);
        s.push(',');
        write_fixed(&mut s, -0.25, 3);
        assert_eq!(s, "0.0000000,-0.250");
        assert_eq!(decimals("-1.2500"), 4);
        assert_eq!(decimals("12"), 0);
        assert_eq!(decimals("1.25E-3"), 2);
    }

    #[test]
    fn long_fields_are_shortened() {
        assert_eq!(shown("abc"), "abc");
        assert_eq!(shown(&"x".repeat(100)).len(), 43);
    }
}
