//! Planar n-link pendulum chains by recursive Newton-Euler: an independent numeric oracle and baseline.
//!
//! [`PlanarChain`] computes the dynamics of a chain of point masses from the physics of its links, not from a
//! Lagrangian, so that it can check generated code and serve as the hand-written baseline it is benchmarked against.
//! Nothing here allocates: every buffer is a fixed-size array or an `SVector` on the stack.
//!
//! # The model and its derivation
//!
//! Link k (k = 1..N) has length l_k and carries a point mass m_k at its end; the joints are revolute and the
//! coordinates are ABSOLUTE angles: q_k is the angle of link k from the downward vertical, whatever the angles of
//! the links before it. Gravity g points along −y. Write
//!
//! ```text
//! u_k = ( sin q_k, −cos q_k)    the direction of link k,
//! n_k = ( cos q_k,  sin q_k)    = ∂u_k/∂q_k, its normal; ∂n_k/∂q_k = −u_k,
//! p_k = Σ_{j≤k} l_j u_j         the position of mass k (the base joint is at the origin).
//! ```
//!
//! **Kinematics.** Only link j depends on q_j, and a change of q_j moves every mass beyond joint j by the same
//! displacement, so ∂p_k/∂q_j = l_j n_j for j ≤ k and 0 for j > k. Differentiating p_k in time,
//!
//! ```text
//! v_k = v_{k−1} + l_k q̇_k n_k,
//! a_k = a_{k−1} + l_k (q̈_k n_k − q̇_k² u_k)          (outward sweep, a_0 = 0).
//! ```
//!
//! **Newton.** The net force mass k needs to follow a_k against gravity is F_k = m_k (a_k + g ŷ). The links are
//! massless, so link k transmits to its inner joint everything beyond it:
//!
//! ```text
//! f_k = F_k + f_{k+1}                                (inward sweep, f_{N+1} = 0).
//! ```
//!
//! **Generalized forces.** By the principle of virtual work the generalized force conjugate to q_j is the work of
//! the required forces under the virtual displacement δp_k = (∂p_k/∂q_j) δq_j, which moves exactly the masses
//! k ≥ j, each by l_j n_j δq_j:
//!
//! ```text
//! Q_j = Σ_k F_k · ∂p_k/∂q_j = l_j n_j · Σ_{k≥j} F_k = l_j n_j · f_j.
//! ```
//!
//! Geometrically Q_j = (l_j u_j) × f_j (the z component), the moment about joint j of the force transmitted by
//! link j. This is what the Lagrangian L = T − V with T = Σ ½ m_k |v_k|² and V = Σ m_k g y_k gives for these
//! coordinates: since ∂v_k/∂q̇_j = ∂p_k/∂q_j and d/dt(∂p_k/∂q_j) = ∂v_k/∂q_j,
//! d/dt ∂T/∂q̇_j − ∂T/∂q_j = Σ_k m_k a_k · ∂p_k/∂q_j, and ∂V/∂q_j = Σ_k m_k g ŷ · ∂p_k/∂q_j; their sum is Q_j.
//! So [`PlanarChain::inverse_dynamics`] returns Q = M(q) q̈ + C(q, q̇) q̇ + g(q) in absolute angles, the vector
//! a `lagrangian!` declaration of the same chain in absolute angles produces.
//!
//! **Q is not the joint torque.** The actuator at joint j (between links j−1 and j) turns the relative angle
//! θ_j = q_j − q_{j−1}; since q_k = Σ_{i≤k} θ_i, its torque is τ_j = Σ_{k≥j} Q_k, and conversely
//! Q_j = τ_j − τ_{j+1} (τ_{N+1} = 0): the actuator of joint j+1 pushes link j back with its reaction.
//!
//! **Mass matrix.** The terms of Q linear in q̈ give M_jk = Σ_i m_i (∂p_i/∂q_j)·(∂p_i/∂q_k) =
//! l_j l_k cos(q_j − q_k) Σ_{i≥max(j,k)} m_i, because n_j · n_k = cos(q_j − q_k). The suffix sum Σ_{i≥j} m_i is the
//! composite body beyond joint j, the composite-rigid-body idea reduced to this chain; with the suffix sums, M costs
//! O(N²), and the recursive Newton-Euler inverse dynamics O(N).

use nalgebra::{SMatrix, SVector};

use lagrange_runtime::error::DynamicsError;
use lagrange_runtime::linalg;
use lagrange_runtime::scalar::Real;

/// A planar chain of `N` massless links with point masses at their ends, in absolute angles from the downward
/// vertical (see the [module documentation](self) for the model and its derivation).
///
/// The base joint is at the origin, link k points along (sin q_k, −cos q_k) and gravity `g` points along −y.
///
/// ```
/// use lagrange_test_support::PlanarChain;
/// use nalgebra::Vector2;
///
/// let chain = PlanarChain::new([1.0, 0.5], [1.0, 0.8], 9.81);
/// let (q, qd) = (Vector2::new(0.3, -0.2), Vector2::new(0.1, 0.4));
/// let qdd = chain.forward_dynamics(&q, &qd, &Vector2::zeros()).unwrap();
/// assert!(chain.inverse_dynamics(&q, &qd, &qdd).norm() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanarChain<T: Real, const N: usize> {
    /// The point masses m_k at the ends of the links, from the base out.
    pub masses: [T; N],
    /// The link lengths l_k, from the base out.
    pub lengths: [T; N],
    /// The gravitational acceleration, along −y.
    pub g: T,
}

/// The sine and cosine of every angle, computed once per evaluation and shared by the sweeps.
struct Trig<T, const N: usize> {
    sin: [T; N],
    cos: [T; N],
}

impl<T: Real, const N: usize> Trig<T, N> {
    fn new(q: &SVector<T, N>) -> Self {
        let mut sin = [T::zero(); N];
        let mut cos = [T::zero(); N];
        for k in 0..N {
            (sin[k], cos[k]) = q[k].sin_cos();
        }
        Self { sin, cos }
    }
}

impl<T: Real, const N: usize> PlanarChain<T, N> {
    /// The chain with point masses `masses`, link lengths `lengths` and gravity `g`, all from the base out.
    #[must_use]
    pub const fn new(masses: [T; N], lengths: [T; N], g: T) -> Self {
        Self { masses, lengths, g }
    }

    /// Inverse dynamics by the recursive Newton-Euler algorithm, in O(N): the generalized forces
    /// Q = M(q) q̈ + C(q, q̇) q̇ + g(q) conjugate to the absolute angles that produce the accelerations `qdd`.
    ///
    /// Q is not the vector of joint torques: the torque of the actuator at joint j is Σ_{k≥j} Q_k (see the
    /// [module documentation](self)).
    #[must_use]
    pub fn inverse_dynamics(&self, q: &SVector<T, N>, qd: &SVector<T, N>, qdd: &SVector<T, N>) -> SVector<T, N> {
        self.rnea(&Trig::new(q), qd, Some(qdd))
    }

    /// The bias force b = C(q, q̇) q̇ + g(q): the inverse dynamics with q̈ = 0.
    #[must_use]
    pub fn bias(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, N> {
        self.rnea(&Trig::new(q), qd, None)
    }

    /// The generalized gravity force g(q) = ∂V/∂q: the inverse dynamics with q̇ = q̈ = 0.
    #[must_use]
    pub fn gravity(&self, q: &SVector<T, N>) -> SVector<T, N> {
        self.rnea(&Trig::new(q), &SVector::zeros(), None)
    }

    /// The mass matrix M_jk = l_j l_k cos(q_j − q_k) Σ_{i≥max(j,k)} m_i, from suffix sums of the masses in O(N²).
    #[must_use]
    pub fn mass_matrix(&self, q: &SVector<T, N>) -> SMatrix<T, N, N> {
        let mut m = self.mass_matrix_lower(&Trig::new(q));
        m.fill_upper_triangle_with_lower_triangle();
        m
    }

    /// The mass matrix and the bias force C(q, q̇) q̇ + g(q) from one evaluation of the sines and cosines.
    #[must_use]
    pub fn mass_matrix_and_bias(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> (SMatrix<T, N, N>, SVector<T, N>) {
        let trig = Trig::new(q);
        let mut m = self.mass_matrix_lower(&trig);
        m.fill_upper_triangle_with_lower_triangle();
        (m, self.rnea(&trig, qd, None))
    }

    /// Forward dynamics: solves M(q) q̈ = τ − C(q, q̇) q̇ − g(q) for q̈, with `tau` the generalized forces conjugate
    /// to the absolute angles (not joint torques; see [`inverse_dynamics`](Self::inverse_dynamics)).
    ///
    /// This is the recursive Newton-Euler + Cholesky path: the sines and cosines are computed once and shared by the
    /// lower triangle of M (O(N²)) and the bias (O(N)), then [`linalg::cholesky_solve`] solves on the stack. It
    /// checks its arguments and its result as the generated [`Lagrangian::forward_dynamics`] does, so the two do the
    /// same work.
    ///
    /// # Errors
    /// [`DynamicsError::NonFiniteInput`] when an argument is not finite,
    /// [`DynamicsError::MassMatrixNotPositiveDefinite`] when M(q) is singular (a zero mass or length), with an empty
    /// coordinate name, and [`DynamicsError::NonFiniteOutput`] when the result overflows.
    ///
    /// [`Lagrangian::forward_dynamics`]: lagrange_runtime::Lagrangian::forward_dynamics
    pub fn forward_dynamics(
        &self,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        tau: &SVector<T, N>,
    ) -> Result<SVector<T, N>, DynamicsError> {
        linalg::check_finite("q", q)?;
        linalg::check_finite("qd", qd)?;
        linalg::check_finite("tau", tau)?;
        let trig = Trig::new(q);
        // `cholesky_solve` reads the lower triangle only, so the upper one is left at zero.
        let m = self.mass_matrix_lower(&trig);
        let bias = self.rnea(&trig, qd, None);
        let qdd = linalg::cholesky_solve(&m, &(tau - bias)).map_err(|e| e.into_error(&[]))?;
        linalg::check_output(&qdd)?;
        Ok(qdd)
    }

    /// The kinetic energy T = Σ ½ m_k |v_k|², with the velocities v_k of the masses from the outward sweep.
    #[must_use]
    pub fn kinetic_energy(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> T {
        let two = T::one() + T::one();
        let (mut vx, mut vy) = (T::zero(), T::zero());
        let mut energy = T::zero();
        for k in 0..N {
            let (s, c) = q[k].sin_cos();
            let w = self.lengths[k] * qd[k];
            vx += w * c;
            vy += w * s;
            energy += self.masses[k] * (vx * vx + vy * vy);
        }
        energy / two
    }

    /// The potential energy V = Σ m_k g y_k, with y_k = −Σ_{j≤k} l_j cos q_j the height of mass k.
    #[must_use]
    pub fn potential_energy(&self, q: &SVector<T, N>) -> T {
        let mut y = T::zero();
        let mut energy = T::zero();
        for k in 0..N {
            y -= self.lengths[k] * q[k].cos();
            energy += self.masses[k] * y;
        }
        energy * self.g
    }

    /// The recursive Newton-Euler sweeps; `qdd = None` means q̈ = 0 and skips its terms.
    fn rnea(&self, trig: &Trig<T, N>, qd: &SVector<T, N>, qdd: Option<&SVector<T, N>>) -> SVector<T, N> {
        // Outward: the accelerations a_k of the masses, kept as the forces F_k = m_k (a_k + g ŷ) they need.
        let mut fx = [T::zero(); N];
        let mut fy = [T::zero(); N];
        let (mut ax, mut ay) = (T::zero(), T::zero());
        for k in 0..N {
            let (s, c, l) = (trig.sin[k], trig.cos[k], self.lengths[k]);
            // a_k − a_{k−1} = l_k (q̈_k n_k − q̇_k² u_k) with n_k = (c, s) and u_k = (s, −c).
            let w2 = qd[k] * qd[k];
            match qdd {
                Some(qdd) => {
                    ax += l * (qdd[k] * c - w2 * s);
                    ay += l * (qdd[k] * s + w2 * c);
                }
                None => {
                    ax -= l * w2 * s;
                    ay += l * w2 * c;
                }
            }
            fx[k] = self.masses[k] * ax;
            fy[k] = self.masses[k] * (ay + self.g);
        }
        // Inward: the force f_k = F_k + f_{k+1} transmitted by link k, and Q_k = l_k n_k · f_k.
        let mut out = SVector::zeros();
        let (mut tx, mut ty) = (T::zero(), T::zero());
        for k in (0..N).rev() {
            tx += fx[k];
            ty += fy[k];
            out[k] = self.lengths[k] * (trig.cos[k] * tx + trig.sin[k] * ty);
        }
        out
    }

    /// The lower triangle of M (the upper one is zero): M_jk = S_j (w_j · w_k) for k ≤ j, with w_j = l_j n_j and
    /// S_j = Σ_{i≥j} m_i the suffix sum of the masses.
    fn mass_matrix_lower(&self, trig: &Trig<T, N>) -> SMatrix<T, N, N> {
        let mut wx = [T::zero(); N];
        let mut wy = [T::zero(); N];
        for j in 0..N {
            wx[j] = self.lengths[j] * trig.cos[j];
            wy[j] = self.lengths[j] * trig.sin[j];
        }
        let mut m = SMatrix::zeros();
        let mut suffix = T::zero();
        for j in (0..N).rev() {
            suffix += self.masses[j];
            let (sx, sy) = (suffix * wx[j], suffix * wy[j]);
            for k in 0..=j {
                m[(j, k)] = sx * wx[k] + sy * wy[k];
            }
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    /// SplitMix64 (Steele, Lea & Flood 2014): a tiny deterministic generator for random states.
    struct SplitMix64(u64);

    impl SplitMix64 {
        fn next_u64(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }

        /// A uniform sample of [lo, hi).
        fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
        }

        fn vector<const N: usize>(&mut self, lo: f64, hi: f64) -> SVector<f64, N> {
            SVector::from_fn(|_, _| self.uniform(lo, hi))
        }

        fn chain<const N: usize>(&mut self) -> PlanarChain<f64, N> {
            PlanarChain::new(
                core::array::from_fn(|_| self.uniform(0.2, 2.0)),
                core::array::from_fn(|_| self.uniform(0.3, 1.5)),
                self.uniform(1.0, 10.0),
            )
        }
    }

    /// The textbook double pendulum in absolute angles: M, C q̇ and g in closed form.
    fn double_pendulum(
        [m1, m2]: [f64; 2],
        [l1, l2]: [f64; 2],
        g: f64,
        q: &Vector2<f64>,
        qd: &Vector2<f64>,
    ) -> (Matrix2<f64>, Vector2<f64>, Vector2<f64>) {
        let (s12, c12) = (q[0] - q[1]).sin_cos();
        let m12 = m2 * l1 * l2 * c12;
        let mass = Matrix2::new((m1 + m2) * l1 * l1, m12, m12, m2 * l2 * l2);
        let coriolis = Vector2::new(m2 * l1 * l2 * s12 * qd[1] * qd[1], -m2 * l1 * l2 * s12 * qd[0] * qd[0]);
        let gravity = Vector2::new((m1 + m2) * g * l1 * q[0].sin(), m2 * g * l2 * q[1].sin());
        (mass, coriolis, gravity)
    }

    #[test]
    fn matches_the_closed_form_double_pendulum() {
        let mut rng = SplitMix64(1);
        for _ in 0..200 {
            let chain = rng.chain::<2>();
            let (q, qd, qdd) = (rng.vector(-4.0, 4.0), rng.vector(-3.0, 3.0), rng.vector(-5.0, 5.0));
            let (mass, coriolis, gravity) = double_pendulum(chain.masses, chain.lengths, chain.g, &q, &qd);
            let close = |got: &Vector2<f64>, want: &Vector2<f64>| (got - want).amax() < 1e-12;
            assert!((chain.mass_matrix(&q) - mass).amax() < 1e-12, "M at q = {q}");
            assert!(close(&chain.gravity(&q), &gravity), "g at q = {q}");
            assert!(close(&chain.bias(&q, &qd), &(coriolis + gravity)), "b at q = {q}, qd = {qd}");
            let tau = mass * qdd + coriolis + gravity;
            assert!(close(&chain.inverse_dynamics(&q, &qd, &qdd), &tau), "Q at q = {q}, qd = {qd}");
            let qdd_back = chain.forward_dynamics(&q, &qd, &tau).unwrap();
            assert!((qdd_back - qdd).amax() < 1e-9, "{qdd_back} against {qdd}");
        }
    }

    /// The k-th unit vector e_k.
    fn unit<const N: usize>(k: usize) -> SVector<f64, N> {
        SVector::from_fn(|i, _| if i == k { 1.0 } else { 0.0 })
    }

    /// Checks the suffix-sum mass matrix against its columns from N calls of the inverse dynamics.
    fn mass_matrix_is_n_rnea_calls<const N: usize>(rng: &mut SplitMix64) {
        for _ in 0..20 {
            let chain = rng.chain::<N>();
            let q = rng.vector(-4.0, 4.0);
            let m = chain.mass_matrix(&q);
            let gravity = chain.gravity(&q);
            for k in 0..N {
                let column = chain.inverse_dynamics(&q, &SVector::zeros(), &unit::<N>(k)) - gravity;
                assert!((m.column(k) - column).amax() < 1e-12, "N = {N}, column {k}: {m} against {column}");
            }
            assert_eq!(m, m.transpose(), "N = {N}");
        }
    }

    #[test]
    fn mass_matrix_equals_n_rnea_calls_for_one_to_ten_links() {
        let mut rng = SplitMix64(2);
        macro_rules! sizes {
            ($($n:literal)*) => { $(mass_matrix_is_n_rnea_calls::<$n>(&mut rng);)* };
        }
        sizes!(1 2 3 4 5 6 7 8 9 10);
    }

    #[test]
    fn kinetic_energy_is_the_quadratic_form_of_the_mass_matrix() {
        let mut rng = SplitMix64(3);
        for _ in 0..50 {
            let chain = rng.chain::<6>();
            let (q, qd): (SVector<f64, 6>, SVector<f64, 6>) = (rng.vector(-4.0, 4.0), rng.vector(-3.0, 3.0));
            let quadratic = 0.5 * qd.dot(&(chain.mass_matrix(&q) * qd));
            assert!((chain.kinetic_energy(&q, &qd) - quadratic).abs() < 1e-12 * quadratic.max(1.0));
        }
    }

    #[test]
    fn gravity_is_the_gradient_of_the_potential() {
        let mut rng = SplitMix64(4);
        let h = 1e-5;
        for _ in 0..20 {
            let chain = rng.chain::<5>();
            let q = rng.vector(-4.0, 4.0);
            let gravity = chain.gravity(&q);
            for k in 0..5 {
                let dq = unit::<5>(k) * h;
                let slope = (chain.potential_energy(&(q + dq)) - chain.potential_energy(&(q - dq))) / (2.0 * h);
                assert!((slope - gravity[k]).abs() < 1e-8, "∂V/∂q{k} = {slope}, g = {}", gravity[k]);
            }
        }
    }

    #[test]
    fn fused_and_separate_evaluations_agree() {
        let mut rng = SplitMix64(5);
        let chain = rng.chain::<7>();
        let (q, qd, qdd) = (rng.vector(-4.0, 4.0), rng.vector(-3.0, 3.0), rng.vector(-5.0, 5.0));
        let (m, bias) = chain.mass_matrix_and_bias(&q, &qd);
        assert_eq!(m, chain.mass_matrix(&q));
        assert_eq!(bias, chain.bias(&q, &qd));
        assert!((m * qdd + bias - chain.inverse_dynamics(&q, &qd, &qdd)).amax() < 1e-11);
        let tau = chain.inverse_dynamics(&q, &qd, &qdd);
        assert!((chain.forward_dynamics(&q, &qd, &tau).unwrap() - qdd).amax() < 1e-8);
    }

    #[test]
    fn joint_torques_are_suffix_sums_of_the_generalized_forces() {
        // A chain held still with every link horizontal: joint j carries the moment of every mass beyond it.
        let chain = PlanarChain::new([1.0, 2.0, 3.0], [0.5, 1.0, 1.5], 10.0);
        let q = SVector::<f64, 3>::repeat(core::f64::consts::FRAC_PI_2);
        let forces = chain.gravity(&q);
        let moment = |j: usize| -> f64 {
            (j..3).map(|i| chain.masses[i] * chain.g * chain.lengths[..=i].iter().skip(j).sum::<f64>()).sum()
        };
        for j in 0..3 {
            let torque: f64 = forces.iter().skip(j).sum();
            assert!((torque - moment(j)).abs() < 1e-12, "joint {j}: {torque} against {}", moment(j));
        }
    }

    #[test]
    fn rejects_a_singular_chain_and_non_finite_input() {
        let chain = PlanarChain::new([1.0, 0.0], [1.0, 1.0], 9.81);
        let err = chain.forward_dynamics(&Vector2::new(0.1, 0.2), &Vector2::zeros(), &Vector2::zeros()).unwrap_err();
        assert!(matches!(err, DynamicsError::MassMatrixNotPositiveDefinite { pivot: 1, .. }), "{err}");
        let chain = PlanarChain::new([1.0, 1.0], [1.0, 1.0], 9.81);
        let err = chain.forward_dynamics(&Vector2::new(0.1, f64::NAN), &Vector2::zeros(), &Vector2::zeros());
        assert!(matches!(err, Err(DynamicsError::NonFiniteInput { argument: "q", index: 1, .. })), "{err:?}");
    }
}
