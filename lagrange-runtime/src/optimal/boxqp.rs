//! The box-constrained quadratic program min ½ xᵀHx + qᵀx over lower ≤ x ≤ upper by projected Newton, the backward
//! pass of the box-constrained solvers.

use nalgebra::{SMatrix, SVector};

/// The options of [`box_qp`]: Crocoddyl's for its box-DDP (100 iterations, Armijo constant 0.1, gradient tolerance
/// 10⁻⁵, no regularisation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxQpOptions {
    /// The largest number of projected Newton iterations.
    pub max_iterations: usize,
    /// The sufficient-decrease constant of the projected line search.
    pub accept: f64,
    /// The free gradient's infinity norm below which the iteration stops.
    pub gradient_tolerance: f64,
    /// Added to the free block's diagonal before its factorisation.
    pub regularization: f64,
}

impl Default for BoxQpOptions {
    fn default() -> Self {
        Self { max_iterations: 100, accept: 0.1, gradient_tolerance: 1e-5, regularization: 0.0 }
    }
}

/// The solution of a box QP: the minimiser, which components are clamped at a bound with the gradient pushing
/// outwards, and the inverse of the free block of H embedded in an N × N matrix (zero on clamped rows and columns).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxQpSolution<const N: usize> {
    /// The minimiser.
    pub x: SVector<f64, N>,
    /// Whether component i is clamped.
    pub clamped: [bool; N],
    /// H_ff⁻¹ on the free rows and columns, zero elsewhere.
    pub free_inverse: SMatrix<f64, N, N>,
    /// The iterations done.
    pub iterations: usize,
}

/// Minimises ½ xᵀHx + qᵀx over lower ≤ x ≤ upper from `start` (projected into the box first), by projected Newton
/// (Bertsekas 1982; Tassa, Mansard and Todorov 2014): at each iterate, the components at a bound whose gradient
/// points out of the box are clamped, a Newton step is taken on the free ones, and a projected backtracking line
/// search accepts it.
///
/// Returns `None` when the free block of H is not positive definite.
#[must_use]
pub fn box_qp<const N: usize>(
    h: &SMatrix<f64, N, N>,
    q: &SVector<f64, N>,
    lower: &SVector<f64, N>,
    upper: &SVector<f64, N>,
    start: &SVector<f64, N>,
    options: &BoxQpOptions,
) -> Option<BoxQpSolution<N>> {
    let mut x = start.sup(lower).inf(upper);
    let objective = |x: &SVector<f64, N>| 0.5 * x.dot(&(h * x)) + q.dot(x);
    let mut clamped = [false; N];
    let mut free_inverse = SMatrix::<f64, N, N>::zeros();
    for iteration in 1..=options.max_iterations {
        let gradient = q + h * x;
        for j in 0..N {
            clamped[j] = (x[j] == lower[j] && gradient[j] > 0.0) || (x[j] == upper[j] && gradient[j] < 0.0);
        }
        // The free block as the full matrix with the clamped rows and columns replaced by the identity, so that
        // one fixed-size Cholesky serves every active set.
        let mut reduced = *h;
        for j in 0..N {
            if clamped[j] {
                reduced.row_mut(j).fill(0.0);
                reduced.column_mut(j).fill(0.0);
                reduced[(j, j)] = 1.0;
            } else {
                reduced[(j, j)] += options.regularization;
            }
        }
        let cholesky = reduced.cholesky()?;
        free_inverse = cholesky.inverse();
        let mut free_gradient = gradient;
        for j in 0..N {
            if clamped[j] {
                free_gradient[j] = 0.0;
                free_inverse.row_mut(j).fill(0.0);
                free_inverse.column_mut(j).fill(0.0);
            }
        }
        let step = -(free_inverse * free_gradient);
        let old = objective(&x);
        let mut alpha = 1.0;
        for _ in 0..10 {
            let trial = (x + step * alpha).sup(lower).inf(upper);
            // Crocoddyl's test, kept so that the iterates match its own: the decrease must exceed a fraction of the
            // first-order change gᵀ(x_trial − x), which is negative along a descent step, so a step is refused only
            // when the objective rises by more than that fraction.
            if old - objective(&trial) > options.accept * free_gradient.dot(&(trial - x)) {
                x = trial;
                break;
            }
            alpha *= 0.5;
        }
        if free_gradient.amax() <= options.gradient_tolerance {
            return Some(BoxQpSolution { x, clamped, free_inverse, iterations: iteration });
        }
    }
    Some(BoxQpSolution { x, clamped, free_inverse, iterations: options.max_iterations })
}
