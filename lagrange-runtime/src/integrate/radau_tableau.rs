//! The coefficients of the three-stage Radau IIA method of order 5, as data next to their literature source.
//!
//! Radau IIA is the collocation method at the zeros of the Radau polynomial, c = ((4 − √6)/10, (4 + √6)/10, 1):
//! stiffly accurate (b is the last row of A, so the solution is the last stage) and L-stable (Hairer & Wanner,
//! *Solving Ordinary Differential Equations II*, 2nd ed., Springer 1996, Sec. IV.5, Table 5.6). Its implementation
//! in [`Radau5`](super::Radau5) follows their code `RADAU5` (ibid., Sec. IV.8): the Newton system of the 3·n
//! stage equations is decoupled by the eigenvectors T of A⁻¹ = T Λ T⁻¹ into one real system for the eigenvalue γ̂
//! and one complex system for α ± iβ, and the error is estimated from an embedded formula of order 3 with the
//! weights `error` (ibid., eq. (8.19) and (8.20)). The decimal values of T, T⁻¹, γ̂, α and β are those of `RADAU5`;
//! the tests below check them against A to the last digits.

// The decimals are copied as published, with more digits than an `f64` holds; the compiler rounds each correctly.
#![allow(clippy::excessive_precision)]

/// The coefficients of a three-stage Radau IIA method and of its implementation by eigenvalue decoupling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadauTableau {
    /// The method's usual name.
    pub name: &'static str,
    /// The order of the solution.
    pub order: usize,
    /// The stage coefficients, a full matrix.
    pub a: [[f64; 3]; 3],
    /// The weights of the solution, equal to the last row of `a`.
    pub b: [f64; 3],
    /// The nodes.
    pub c: [f64; 3],
    /// The weights dᵢ of the error estimate (E₁⁻¹ applied to f(t₀, x₀) + Σᵢ dᵢ·zᵢ/h, with E₁ = γ̂/h·I − J).
    pub error: [f64; 3],
    /// The real eigenvalue γ̂ of A⁻¹.
    pub real_eigenvalue: f64,
    /// The complex pair α ± iβ of eigenvalues of A⁻¹, as (α, β).
    pub complex_eigenvalue: (f64, f64),
    /// The transformation T with T⁻¹ A⁻¹ T = [[γ̂, 0, 0], [0, α, −β], [0, β, α]].
    pub transform: [[f64; 3]; 3],
    /// Its inverse T⁻¹.
    pub inverse_transform: [[f64; 3]; 3],
}

/// Radau IIA of order 5 (see the module documentation of `integrate/radau_tableau.rs`); √6 = 2.449489742783178…
pub const RADAU_IIA_5: RadauTableau = RadauTableau {
    name: "Radau IIA 5",
    order: 5,
    a: [
        // (88 − 7√6)/360, (296 − 169√6)/1800, (−2 + 3√6)/225
        [0.196_815_477_223_660_425_868_4, -0.065_535_425_850_198_388_108_52, 0.023_770_974_348_220_152_420_41],
        // (296 + 169√6)/1800, (88 + 7√6)/360, (−2 − 3√6)/225
        [0.394_424_314_739_087_276_997_4, 0.292_073_411_665_228_463_020_5, -0.041_548_752_125_997_930_198_19],
        // (16 − √6)/36, (16 + √6)/36, 1/9
        [0.376_403_062_700_467_275_050_1, 0.512_485_826_188_421_613_838_8, 1.0 / 9.0],
    ],
    b: [0.376_403_062_700_467_275_050_1, 0.512_485_826_188_421_613_838_8, 1.0 / 9.0],
    c: [0.155_051_025_721_682_190_180_3, 0.644_948_974_278_317_809_819_7, 1.0],
    // −(13 + 7√6)/3, (−13 + 7√6)/3, −1/3
    error: [-10.048_809_399_827_415_562_46, 1.382_142_733_160_748_895_794, -1.0 / 3.0],
    real_eigenvalue: 3.637_834_252_744_495_732_208,
    complex_eigenvalue: (2.681_082_873_627_752_133_896, 3.050_430_199_247_410_569_426),
    transform: [
        [9.123_239_487_089_294_279_2e-2, -0.141_255_295_020_954_208_43, -3.002_919_410_514_742_449_2e-2],
        [0.241_717_932_707_107_018_96, 0.204_129_352_293_799_931_99, 0.382_942_112_757_261_937_79],
        [0.966_048_182_615_092_936_19, 1.0, 0.0],
    ],
    inverse_transform: [
        [4.325_579_890_063_155_351_0, 0.339_199_251_815_809_869_54, 0.541_770_539_935_874_871_19],
        [-4.178_718_591_551_904_727_3, -0.327_682_820_761_062_387_08, 0.476_623_554_500_550_451_96],
        [-0.502_872_634_945_786_875_95, 2.571_926_949_855_605_429_2, -0.596_039_204_828_224_924_97],
    ],
};

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    fn matrix(rows: &[[f64; 3]; 3]) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| rows[i][j])
    }

    #[test]
    fn the_coefficients_are_those_of_radau_iia() {
        let s6 = 6f64.sqrt();
        let t = &RADAU_IIA_5;
        let exact = [
            [(88.0 - 7.0 * s6) / 360.0, (296.0 - 169.0 * s6) / 1800.0, (-2.0 + 3.0 * s6) / 225.0],
            [(296.0 + 169.0 * s6) / 1800.0, (88.0 + 7.0 * s6) / 360.0, (-2.0 - 3.0 * s6) / 225.0],
            [(16.0 - s6) / 36.0, (16.0 + s6) / 36.0, 1.0 / 9.0],
        ];
        assert!((matrix(&t.a) - matrix(&exact)).amax() < 1e-16);
        assert_eq!(t.b, t.a[2], "stiffly accurate");
        let c = [(4.0 - s6) / 10.0, (4.0 + s6) / 10.0, 1.0];
        for i in 0..3 {
            assert!((t.c[i] - c[i]).abs() < 1e-16);
            // C(3): Σⱼ aᵢⱼ cⱼ^(k−1) = cᵢᵏ / k.
            for k in 1..=3 {
                let sum: f64 = (0..3).map(|j| t.a[i][j] * t.c[j].powi(k - 1)).sum();
                assert!((sum - t.c[i].powi(k) / f64::from(k)).abs() < 1e-15, "C(3), row {i}, k = {k}");
            }
        }
        // B(5): the quadrature is exact for polynomials of degree 4, and not 5.
        for k in 1..=6 {
            let sum: f64 = (0..3).map(|j| t.b[j] * t.c[j].powi(k - 1)).sum();
            let gap = (sum - 1.0 / f64::from(k)).abs();
            if k <= 5 { assert!(gap < 1e-15, "B(5), k = {k}") } else { assert!(gap > 1e-4) }
        }
    }

    #[test]
    fn the_transformation_diagonalises_the_inverse_of_a() {
        let t = &RADAU_IIA_5;
        let (tr, ti) = (matrix(&t.transform), matrix(&t.inverse_transform));
        assert!((ti * tr - Matrix3::identity()).amax() < 1e-15);
        let inverse = matrix(&t.a).try_inverse().unwrap();
        let (alpha, beta) = t.complex_eigenvalue;
        let lambda = Matrix3::new(t.real_eigenvalue, 0.0, 0.0, 0.0, alpha, -beta, 0.0, beta, alpha);
        assert!((ti * inverse * tr - lambda).amax() < 1e-13, "{}", ti * inverse * tr);
    }

    #[test]
    fn the_error_estimate_is_an_embedded_formula_of_order_3() {
        // With zᵢ = h Σⱼ aᵢⱼ fⱼ, the estimate γ₀ h f₀ + Σᵢ γ₀ dᵢ zᵢ (γ₀ = 1/γ̂) is h times the weights
        // (γ₀, γ₀ Aᵀd) at the nodes (0, c): they must integrate 1, t and t² to zero, so that the difference of two
        // formulas exact for degree 2 is O(h⁴).
        let t = &RADAU_IIA_5;
        let gamma0 = 1.0 / t.real_eigenvalue;
        let weights = matrix(&t.a).transpose() * Vector3::from(t.error) * gamma0;
        let c = Vector3::from(t.c);
        assert!((gamma0 + weights.sum()).abs() < 1e-14);
        assert!(weights.dot(&c).abs() < 1e-14);
        assert!(weights.dot(&c.component_mul(&c)).abs() < 1e-14);
        assert!(weights.dot(&c.map(|v| v.powi(3))).abs() > 1e-3, "not of order 4");
    }
}
