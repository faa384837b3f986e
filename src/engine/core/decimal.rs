//! Decimal text to `f64`, for every number read from text (form fields,
//! links, kept settings, CSV cells): exactly what `str::parse::<f64>`
//! gives, the same grammar (an optional sign, then digits with an optional
//! `.` and exponent, or `inf`, `infinity`, `nan` in any case) and the same
//! correctly rounded value, read by serde_json's float parser
//! (`float_roundtrip`), which the model and session files need anyway.
//!
//! Why not `str::parse`: it would be a second correctly rounded float
//! parser in the page's wasm, with a table of 128-bit powers of five
//! (10.4 KB that do not compress): 12 KB gzip for the same values
//! (docs/performance.md, "Room for issues 27-28"). The tests hold this one
//! to `str::parse` bit for bit, refusals included.

/// `text` as `str::parse::<f64>` reads it, `None` where that refuses it.
pub fn parse_f64(text: &str) -> Option<f64> {
    let (negative, body) = match text.as_bytes().first() {
        Some(b'-') => (true, &text[1..]),
        Some(b'+') => (false, &text[1..]),
        _ => (false, text),
    };
    let magnitude = magnitude(body)?;
    // Rounding to nearest is symmetric: the negation of the rounded
    // magnitude is the rounded negative number (and -0 and -NaN keep
    // their sign bit, as `str::parse` gives them).
    Some(if negative { -magnitude } else { magnitude })
}

/// An unsigned number's value.
fn magnitude(body: &str) -> Option<f64> {
    if body.eq_ignore_ascii_case("inf") || body.eq_ignore_ascii_case("infinity") {
        return Some(f64::INFINITY);
    }
    if body.eq_ignore_ascii_case("nan") {
        return Some(f64::NAN);
    }
    let (mantissa, exponent) = match body.find(['e', 'E']) {
        Some(i) => (&body[..i], Some(&body[i + 1..])),
        None => (body, None),
    };
    let (whole, fraction) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let digits = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
    if whole.len() + fraction.len() == 0 || !digits(whole) || !digits(fraction) {
        return None;
    }
    if let Some(e) = exponent {
        let e = e.strip_prefix(['+', '-']).unwrap_or(e);
        if e.is_empty() || !digits(e) {
            return None;
        }
    }
    // The same number in JSON's grammar: no leading zeros, a digit before
    // a point and one after it (or no point).
    let whole = whole.trim_start_matches('0');
    let mut json = String::with_capacity(body.len() + 1);
    json.push_str(if whole.is_empty() { "0" } else { whole });
    if !fraction.is_empty() {
        json.push('.');
        json.push_str(fraction);
    }
    if let Some(e) = exponent {
        json.push('e');
        json.push_str(e);
    }
    // The text is a JSON number: serde_json refuses one only when it is
    // too large for an f64 (it reads a too-small one as 0), where
    // `str::parse` gives infinity.
    Some(serde_json::from_str::<f64>(&json).unwrap_or(f64::INFINITY))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Both readings as bits (NaN included), or both refusals.
    fn same(text: &str) {
        let want = text.parse::<f64>().ok().map(f64::to_bits);
        assert_eq!(parse_f64(text).map(f64::to_bits), want, "'{text}'");
    }

    #[test]
    fn reads_what_str_parse_reads() {
        for text in [
            "0",
            "-0",
            "+0",
            "00",
            "007.50",
            "1",
            "-1",
            "+1.5",
            ".5",
            "-.5",
            "5.",
            "5.e3",
            "1e5",
            "1E5",
            "1e+5",
            "1e-5",
            "1e0005",
            "2.5e-3",
            "0.1",
            "0.30000000000000004",
            "123456789012345678901234567890",
            "18446744073709551615",
            "18446744073709551616",
            "9007199254740993",
            "2.2250738585072011e-308",
            "2.2250738585072012e-308",
            "4.9406564584124654e-324",
            "2.4703282292062327e-324",
            "2.4703282292062328e-324",
            "1.7976931348623157e308",
            "1.7976931348623158e308",
            "1.7976931348623159e308",
            "1e308",
            "1e309",
            "-1e400",
            "1e-400",
            "-1e-400",
            "0e999999",
            "1e99999999999999999999",
            "1e-99999999999999999999",
            "inf",
            "-inf",
            "+Infinity",
            "INF",
            "nan",
            "-NaN",
            "NAN",
        ] {
            same(text);
        }
    }

    #[test]
    fn refuses_what_str_parse_refuses() {
        for text in [
            "",
            "+",
            "-",
            ".",
            "-.",
            "e5",
            ".e5",
            "1e",
            "1e+",
            "1e-",
            "1.2.3",
            "1e5.5",
            "--1",
            "+-1",
            " 1",
            "1 ",
            "1_000",
            "0x10",
            "1,5",
            "infinit",
            "infinityy",
            "nana",
            "in f",
            "1f",
            "١",
            "1e١",
            "∞",
        ] {
            same(text);
        }
    }

    proptest! {
        #[test]
        fn numbers_read_bit_for_bit(text in "[+-]?[0-9]{0,22}(\\.[0-9]{0,22})?([eE][+-]?[0-9]{1,4})?") {
            same(&text);
        }

        #[test]
        fn long_mantissas_read_bit_for_bit(text in "[0-9]{1,40}\\.[0-9]{20,80}(e-?[0-9]{1,3})?") {
            same(&text);
        }

        #[test]
        fn any_text_reads_or_is_refused_alike(text in "[0-9eE.+\\-a-zA-Z ]{0,12}") {
            same(&text);
        }

        #[test]
        fn shortest_texts_of_any_f64_read_back(bits in any::<u64>()) {
            let v = f64::from_bits(bits);
            same(&format!("{v}"));
            same(&format!("{v:e}"));
        }
    }
}
