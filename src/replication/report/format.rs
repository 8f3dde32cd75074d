//! How numbers are printed in the book's fragments: once, here.

use piezowing_core::headline::{HeadlineValue, ValueKind};
use piezowing_core::quantities::Quantity;

/// Significant digits of every reported number.
pub const DIGITS: usize = 4;

/// A number with [`DIGITS`] significant digits, plain notation where readable; `-0` is `0`.
pub fn fmt_sig(x: f64) -> String {
    if !x.is_finite() {
        return "n/a".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i32;
    let s = if (-3..6).contains(&mag) {
        let decimals = (DIGITS as i32 - 1 - mag).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.prec$e}", prec = DIGITS - 1)
    };
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// A number with [`DIGITS`] significant digits and its trailing zeros dropped (`40`, `2.17`,
/// `0.2811`): for inputs and the paper's quoted values, which are typed that way.
pub fn fmt_plain(x: f64) -> String {
    let s = fmt_sig(x);
    if s.contains('.') && !s.contains('e') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A signed percentage with one decimal (`+3.9%`).
pub fn fmt_percent(fraction: f64) -> String {
    if !fraction.is_finite() {
        return "n/a".into();
    }
    let s = format!("{:+.1}%", 100.0 * fraction);
    if s == "-0.0%" {
        "+0.0%".into()
    } else {
        s
    }
}

/// Markdown table: a header row and rows of cells.
pub fn markdown_table(header: &[&str], rows: &[Vec<String>]) -> String {
    // A literal `|` in a cell (|σ|/ω, max|φ'|) would end the cell.
    let cells = |r: &mut dyn Iterator<Item = &str>| {
        r.map(|c| c.replace('|', "\\|"))
            .collect::<Vec<_>>()
            .join(" | ")
    };
    let mut s = format!(
        "| {} |\n|{}\n",
        cells(&mut header.iter().copied()),
        "---|".repeat(header.len())
    );
    for r in rows {
        s.push_str(&format!(
            "| {} |\n",
            cells(&mut r.iter().map(String::as_str))
        ));
    }
    s
}

/// A headline value as the book shows it.
pub fn shown(v: &HeadlineValue) -> String {
    match (v.value, v.kind) {
        (None, _) if matches!(v.quantity, Quantity::Payload(..)) => {
            "not reported (the thrust is negative)".into()
        }
        (None, _) => "none in range".into(),
        (Some(x), ValueKind::SweepEnd) => format!("{} (sweep end)", fmt_sig(x)),
        (Some(x), _) => fmt_sig(x),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pipe_in_a_cell_is_escaped() {
        let t = markdown_table(&["a|b", "c"], &[vec!["|x|".into(), "y".into()]]);
        assert_eq!(t, "| a\\|b | c |\n|---|---|\n| \\|x\\| | y |\n");
    }

    #[test]
    fn significant_digits_and_no_negative_zero() {
        assert_eq!(fmt_sig(24.0), "24.00");
        assert_eq!(fmt_sig(0.01103), "0.01103");
        assert_eq!(fmt_sig(1.2e-7), "1.200e-7");
        assert_eq!(fmt_sig(-0.00001), "-1.000e-5");
        assert_eq!(fmt_sig(-1e-9 * 0.0), "0");
        assert_eq!(fmt_percent(-0.00001), "+0.0%");
        assert_eq!(fmt_plain(40.0), "40");
        assert_eq!(fmt_plain(2.17), "2.17");
        assert_eq!(fmt_plain(0.28114), "0.2811");
        assert_eq!(fmt_plain(1.2e-7), "1.200e-7");
        assert_eq!(fmt_percent(-0.039), "-3.9%");
    }
}
