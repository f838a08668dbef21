//! The sine and cosine of four lanes at once with libm's `sincos` bits: its argument reduction and kernels written on
//! [`Lanes`], the operations of each lane those libm makes on that lane, in the same order.
//!
//! libm's `sincos` (the port of musl's, from FreeBSD's `s_sin.c`) branches on the size of |x|: below 2⁻²⁷·√2 it
//! returns (x, 1); up to π/4 it evaluates its kernels on x; up to 9π/4 it subtracts n·π/2 in two parts for an n
//! its thresholds give (`rem_pio2`'s special cases); up to 2²⁰·π/2 it rounds x·2/π to n and subtracts the same two
//! parts, then a second and third round where the first cancelled (the result more than 2¹⁶ times smaller than x);
//! beyond, Payne-Hanek. The special cases and the first round are the same operations, r = x − n·PIO2_1,
//! w = n·PIO2_1T, y₀ = r − w, y₁ = (r − y₀) − w (n·PIO2_1 is exact, and the special cases' constants n·PIO2_1T
//! round as the product does). So the lanes compute that reduction and both kernels for every lane, and a lane in
//! one of the rarer cases (the special cases' cancellation points near π/2, π, 3π/2 and 2π, a second round, |x|
//! beyond 2²⁰·π/2, ±∞ and NaN) is computed again by libm itself.

use crate::lanes::mask::LANES;
use crate::lanes::math::Lanes;

/// The high part of π/2 (33 bits, so that n·PIO2_1 is exact).
const PIO2_1: f64 = f64::from_bits(0x3ff9_21fb_5440_0000);
/// π/2 − PIO2_1.
const PIO2_1T: f64 = f64::from_bits(0x3dd0_b461_1a62_6331);
/// 2/π.
const INV_PIO2: f64 = f64::from_bits(0x3fe4_5f30_6dc9_c883);
/// 1.5 · 2⁵², whose addition rounds to an integer.
const TO_INT: f64 = 1.5 / f64::EPSILON;

// The kernels' polynomial coefficients, libm's (`k_sin.rs`, `k_cos.rs`), by their bits.
const S1: f64 = f64::from_bits(0xbfc5_5555_5555_5549);
const S2: f64 = f64::from_bits(0x3f81_1111_1110_f8a6);
const S3: f64 = f64::from_bits(0xbf2a_01a0_19c1_61d5);
const S4: f64 = f64::from_bits(0x3ec7_1de3_57b1_fe7d);
const S5: f64 = f64::from_bits(0xbe5a_e5e6_8a2b_9ceb);
const S6: f64 = f64::from_bits(0x3de5_d93a_5acf_d57c);
const C1: f64 = f64::from_bits(0x3fa5_5555_5555_554c);
const C2: f64 = f64::from_bits(0xbf56_c16c_16c1_5177);
const C3: f64 = f64::from_bits(0x3efa_01a0_19cb_1590);
const C4: f64 = f64::from_bits(0xbe92_7e4f_809c_52ad);
const C5: f64 = f64::from_bits(0x3e21_ee9e_bdb4_b1c4);
const C6: f64 = f64::from_bits(0xbda8_fae9_be88_38d4);

/// How libm's `sincos` treats one lane.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Case {
    /// |x| < 2⁻²⁷·√2: (x, 1).
    Tiny,
    /// |x| ≤ π/4: the kernels on x.
    Kernel,
    /// The first round of the reduction with this n, then the kernels on (y₀, y₁).
    Reduced(i32),
    /// The first round of the medium reduction, if it did not cancel; else libm.
    Medium,
    /// libm itself.
    Libm,
}

/// The case of `x` by its high word, as `sincos` and `rem_pio2` branch.
fn case(x: f64) -> Case {
    let ix = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
    let sign = if x.to_bits() >> 63 == 1 { -1 } else { 1 };
    match ix {
        _ if ix < 0x3e46_a09e => Case::Tiny,
        _ if ix <= 0x3fe9_21fb => Case::Kernel,
        _ if ix <= 0x400f_6a7a => {
            if ix & 0xfffff == 0x921fb {
                Case::Libm
            } else if ix <= 0x4002_d97c {
                Case::Reduced(sign)
            } else {
                Case::Reduced(2 * sign)
            }
        }
        _ if ix <= 0x401c_463b => {
            if ix == 0x4012_d97c || ix == 0x4019_21fb {
                Case::Libm
            } else if ix <= 0x4015_fdbc {
                Case::Reduced(3 * sign)
            } else {
                Case::Reduced(4 * sign)
            }
        }
        _ if ix < 0x4139_21fb => Case::Medium,
        _ => Case::Libm,
    }
}

/// `libm::sincos` of each lane, bit for bit (see the [module](self) documentation).
#[inline(always)]
#[must_use]
pub(crate) fn sin_cos<L: Lanes>(x: L) -> (L, L) {
    let xs = x.to_array();
    let cases = xs.map(case);
    let mut n: [i32; LANES] = [0; LANES];
    let mut libm = [false; LANES];
    let mut medium = false;
    for l in 0..LANES {
        match cases[l] {
            Case::Reduced(k) => n[l] = k,
            Case::Medium => {
                // rint(x · 2/π) as `rem_pio2` rounds it.
                n[l] = ((xs[l] * INV_PIO2 + TO_INT) - TO_INT) as i32;
                medium = true;
            }
            Case::Libm => libm[l] = true,
            Case::Tiny | Case::Kernel => {}
        }
    }
    let f_n = L::from_array(n.map(f64::from));
    let r = x - f_n * PIO2_1;
    let w = f_n * PIO2_1T;
    let y0 = r - w;
    let y1 = (r - y0) - w;
    if medium {
        // The first round cancelled: `rem_pio2` goes on with a second round, which libm makes.
        let y0s = y0.to_array();
        for l in 0..LANES {
            let (ex, ey) = ((xs[l].to_bits() >> 52) as i32 & 0x7ff, (y0s[l].to_bits() >> 52) as i32 & 0x7ff);
            if cases[l] == Case::Medium && ex - ey > 16 {
                libm[l] = true;
            }
        }
    }
    // The kernels: on x (y = 0) where |x| ≤ π/4, on the reduced (y₀, y₁) elsewhere.
    let kernel = L::from_array(cases.map(|c| if matches!(c, Case::Tiny | Case::Kernel) { 1.0 } else { 0.0 }));
    let half = L::splat(0.5);
    let (a, b) = (kernel.select_gt(half, x, y0), kernel.select_gt(half, L::splat(0.0), y1));
    let z = a * a;
    let w = z * z;
    let r = (z * (z * S4 + S3) + S2) + z * w * (z * S6 + S5);
    let v = z * a;
    // `S2 + z * (…)` in libm's order: addition is commutative in IEEE arithmetic, bit for bit.
    let sin_small = a + v * (z * r + S1);
    let sin_reduced = a - ((z * (b * 0.5 - v * r) - b) - v * S1);
    let s = kernel.select_gt(half, sin_small, sin_reduced);
    let rc = z * (z * (z * C3 + C2) + C1) + w * w * (z * (z * C6 + C5) + C4);
    let hz = z * 0.5;
    let one_minus = L::splat(1.0) - hz;
    let c = one_minus + (((L::splat(1.0) - one_minus) - hz) + (z * rc - a * b));
    // The quadrant n mod 4: (s, c), (c, −s), (−s, −c), (−c, s); the tiny lanes are (x, 1).
    let odd = L::from_array(n.map(|k| f64::from(k & 1)));
    let sin_sign = L::from_array(n.map(|k| if k & 2 == 0 { 1.0 } else { -1.0 }));
    let cos_sign = L::from_array(n.map(|k| if (k + 1) & 2 == 0 { 1.0 } else { -1.0 }));
    let (mut sin, mut cos) = (odd.select_gt(half, c, s) * sin_sign, odd.select_gt(half, s, c) * cos_sign);
    let tiny = L::from_array(cases.map(|c| if c == Case::Tiny { 1.0 } else { 0.0 }));
    if cases.contains(&Case::Tiny) {
        sin = tiny.select_gt(half, x, sin);
        cos = tiny.select_gt(half, L::splat(1.0), cos);
    }
    if libm.contains(&true) {
        let (mut s, mut c) = (sin.to_array(), cos.to_array());
        for l in 0..LANES {
            if libm[l] {
                (s[l], c[l]) = libm::sincos(xs[l]);
            }
        }
        (sin, cos) = (L::from_array(s), L::from_array(c));
    }
    (sin, cos)
}

/// `sin_cos` of the lanes `L` against `libm::sincos` on every value of `values`, bit for bit, four per call in the
/// order given and again shuffled, so that every case meets every other in one call.
#[cfg(test)]
pub(crate) fn check_against_libm<L: Lanes>(values: &[f64]) {
    let mut shuffled = values.to_vec();
    let mut state = 1u64;
    for i in (1..shuffled.len()).rev() {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        shuffled.swap(i, (state >> 33) as usize % (i + 1));
    }
    for group in values.chunks(LANES).chain(shuffled.chunks(LANES)) {
        let x: [f64; LANES] = core::array::from_fn(|l| group[l % group.len()]);
        let (s, c) = sin_cos(std::hint::black_box(L::from_array(x)));
        let (s, c) = (s.to_array(), c.to_array());
        for l in 0..LANES {
            let (es, ec) = libm::sincos(std::hint::black_box(x[l]));
            assert_eq!((s[l].to_bits(), c[l].to_bits()), (es.to_bits(), ec.to_bits()), "sincos({:e}) of {x:?}", x[l]);
        }
    }
}

/// The values the lane `sincos` is tested at: every threshold of libm's branches and its neighbours, multiples of
/// π/2 and their neighbours (the cancellations), the edges (zeros, subnormals, infinities, NaN), and a spread of
/// magnitudes from 10⁻³⁰⁰ to 10³⁰⁰, densest where the angles of mechanical systems are.
#[cfg(test)]
pub(crate) fn test_values() -> Vec<f64> {
    let mut values = vec![0.0, -0.0, 5e-324, -5e-324, 2.2e-308, f64::MIN_POSITIVE, f64::INFINITY, f64::NEG_INFINITY];
    values.extend([f64::NAN, f64::MAX, f64::MIN, 1e-8, 1e-9, 1.5e-8]);
    let high_words = [
        0x3e46_a09e_u32,
        0x3fe9_21fb,
        0x4002_d97c,
        0x400f_6a7a,
        0x3ff9_21fb,
        0x4009_21fb,
        0x4012_d97c,
        0x4015_fdbc,
        0x4019_21fb,
        0x401c_463b,
        0x4139_21fb,
    ];
    for &h in &high_words {
        for dh in [-1i64, 0, 1] {
            for low in [0u32, 1, 0x5444_2d18, 0xffff_ffff] {
                let bits = ((i64::from(h) + dh) as u64) << 32 | u64::from(low);
                values.extend([f64::from_bits(bits), -f64::from_bits(bits)]);
            }
        }
    }
    for k in -64i32..=64 {
        let m = f64::from(k) * core::f64::consts::FRAC_PI_2;
        for d in -3i64..=3 {
            values.push(f64::from_bits((m.to_bits() as i64 + d) as u64));
        }
        for e in [1e-12, 1e-9, 1e-6, 2.4e-5, 1e-4] {
            values.extend([m + e, m - e]);
        }
    }
    let mut state = 7u64;
    let mut next = || {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..40_000 {
        values.push((next() * 2.0 - 1.0) * 8.0);
    }
    for _ in 0..20_000 {
        let magnitude = 10f64.powf(next() * 600.0 - 300.0);
        values.push(if next() < 0.5 { magnitude } else { -magnitude });
    }
    for _ in 0..20_000 {
        values.push((next() * 2.0 - 1.0) * 2e6);
    }
    values
}

#[cfg(test)]
mod tests {
    use super::{check_against_libm, test_values};
    use crate::lanes::F64x4;

    /// The portable lanes' `sincos` against libm's on every test value.
    #[test]
    fn the_portable_lanes_sin_cos_is_libms_bit_for_bit() {
        check_against_libm::<F64x4>(&test_values());
    }
}
