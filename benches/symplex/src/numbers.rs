//! The numbers of the folded variant, shared by `build.rs` (symplex's derivation and lagrange's declarations) and
//! the tests: distinct masses and lengths, so that no two terms of M fold into one.

/// Gravity of the folded variant, 9.81, in hundredths.
pub const GRAVITY_HUNDREDTHS: i64 = 981;

/// Mass `i` (1-based) of the folded variant in hundredths: 1.10, 1.20, … so that no two masses are equal.
#[must_use]
pub fn mass_hundredths(i: usize) -> i64 {
    100 + 10 * i as i64
}

/// Length `i` (1-based) of the folded variant in hundredths: 0.95, 0.90, …
#[must_use]
pub fn length_hundredths(i: usize) -> i64 {
    100 - 5 * i as i64
}
