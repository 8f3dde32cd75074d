//! The elementary functions of the model, from one implementation on every target.
//!
//! The standard library's `f64::sin` and its kin call the platform's C library natively
//! (glibc on Linux) and a Rust port of musl's libm on `wasm32-unknown-unknown`. Both are
//! accurate to about one unit in the last place, but they differ in the last bit now and then,
//! and a last-bit difference grows where the model is ill-conditioned: a multiple-scales branch
//! next to its fold, the relative disagreement of two nearly equal amplitudes, a time
//! integration whose step control takes another branch. The book's explorer runs this crate as
//! WebAssembly and shows the command line's numbers, so the model calls the functions here,
//! which are the `libm` crate's on every target. With IEEE-754 arithmetic (+, −, ×, ÷ and √ are
//! correctly rounded, and Rust never fuses a multiply and an add unless told to), the native and
//! the WebAssembly builds then compute the same doubles, bit for bit.
//!
//! Arguments and results as the standard library's methods of the same name (angles in rad).
//!
//! # References
//! The `libm` crate (<https://github.com/rust-lang/compiler-builtins>, `libm/`), a port of
//! musl's libm, itself from FreeBSD's msun.

/// sin x.
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// cos x.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// (sin x, cos x): the same bits as [`sin`] and [`cos`] apart (the `libm` kernels and argument
/// reduction are shared; a test checks it), for one argument reduction instead of two.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// tan x.
#[inline]
pub fn tan(x: f64) -> f64 {
    libm::tan(x)
}

/// e^x.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// The natural logarithm ln x.
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// log₁₀ x.
#[inline]
pub fn log10(x: f64) -> f64 {
    libm::log10(x)
}

/// log₂ x.
#[inline]
pub fn log2(x: f64) -> f64 {
    libm::log2(x)
}

/// x^y.
#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// sinh x.
#[inline]
pub fn sinh(x: f64) -> f64 {
    libm::sinh(x)
}

/// cosh x.
#[inline]
pub fn cosh(x: f64) -> f64 {
    libm::cosh(x)
}

/// tanh x.
#[inline]
pub fn tanh(x: f64) -> f64 {
    libm::tanh(x)
}

/// atan x (rad).
#[inline]
pub fn atan(x: f64) -> f64 {
    libm::atan(x)
}

/// The angle of the point (x, y), atan2(y, x) (rad), as `y.atan2(x)`.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// asin x (rad).
#[inline]
pub fn asin(x: f64) -> f64 {
    libm::asin(x)
}

/// acos x (rad).
#[inline]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

/// The cube root ∛x.
#[inline]
pub fn cbrt(x: f64) -> f64 {
    libm::cbrt(x)
}

/// √(x² + y²) without overflow, as `x.hypot(y)`.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The model computes sin and cos of one argument with `sin_cos` where it used `sin` and
    /// `cos` apart, and relies on the same bits: tiny arguments (each function's own threshold),
    /// the range without reduction, each quadrant of the reduction and large arguments.
    #[test]
    fn sin_cos_is_sin_and_cos_bit_for_bit() {
        let mut x = 1e-12;
        let mut checked = 0;
        while x < 1e6 {
            for v in [x, -x, x * (1.0 + 1e-9), std::f64::consts::FRAC_PI_4 * x] {
                let (s, c) = sin_cos(v);
                assert_eq!(s.to_bits(), sin(v).to_bits(), "sin {v:e}");
                assert_eq!(c.to_bits(), cos(v).to_bits(), "cos {v:e}");
                checked += 1;
            }
            x *= 1.0137;
        }
        assert!(checked > 10_000);
    }

    /// The functions agree with the standard library's to a few units in the last place (they
    /// are not required to be equal: that is the point of this module).
    #[test]
    fn the_functions_are_the_usual_ones() {
        let close =
            |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs()).max(1e-300);
        for &x in &[0.3, 1.7, -2.2, 10.0, 123.456] {
            assert!(close(sin(x), x.sin()) && close(cos(x), x.cos()), "{x}");
            assert_eq!(sin_cos(x), (sin(x), cos(x)));
            assert!(close(exp(x.min(5.0)), x.min(5.0).exp()), "{x}");
            assert!(close(sinh(x), x.sinh()) && close(cosh(x), x.cosh()), "{x}");
            assert!(
                close(atan(x), x.atan()) && close(atan2(x, 0.7), x.atan2(0.7)),
                "{x}"
            );
            assert!(
                close(cbrt(x), x.cbrt()) && close(hypot(x, 0.7), x.hypot(0.7)),
                "{x}"
            );
        }
        for &x in &[0.3, 1.7, 10.0, 123.456] {
            assert!(close(ln(x), x.ln()) && close(log10(x), x.log10()) && close(log2(x), x.log2()));
            assert!(close(powf(x, 2.58), x.powf(2.58)) && close(powf(x, -0.2), x.powf(-0.2)));
        }
        for &x in &[-0.9, 0.0, 0.4] {
            assert!(
                close(acos(x), x.acos()) && close(asin(x), x.asin()) && close(tanh(x), x.tanh())
            );
        }
    }
}
