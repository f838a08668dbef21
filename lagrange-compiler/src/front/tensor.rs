//! Vectors and matrices of series: the values of the expression language that are not scalars, with the linear
//! algebra a physicist writes (sums, products, transposes, dot and cross products, norms).
//!
//! Invariants: a [`Tensor`] holds `rows · cols` entries in row-major order; a scalar is the 1×1 tensor, and a
//! product whose result is 1×1 (a row times a column) is that scalar, so `v.transpose() * w` and `v.dot(w)` are
//! the same value. Every operation checks shapes first and returns the [`ShapeError`] that a message names, so a
//! mismatch never yields a value.

use std::fmt;

use crate::symbolic::{Coeff, Pool, Series, SymError};

/// The shape of a value: `rows × cols`, a scalar being 1×1 and a vector `n × 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Shape {
    /// The number of rows.
    pub(crate) rows: usize,
    /// The number of columns.
    pub(crate) cols: usize,
}

impl Shape {
    /// The shape of a scalar.
    pub(crate) const SCALAR: Shape = Shape { rows: 1, cols: 1 };

    /// The shape of a column vector of `n` entries.
    pub(crate) fn vector(n: usize) -> Shape {
        Shape { rows: n, cols: 1 }
    }

    /// Whether the shape is a scalar's.
    pub(crate) fn is_scalar(self) -> bool {
        self == Shape::SCALAR
    }

    /// The length of a column vector, `None` for other shapes (a scalar is not a vector here).
    pub(crate) fn vector_len(self) -> Option<usize> {
        (self.cols == 1 && self.rows > 1).then_some(self.rows)
    }
}

/// Names a shape for messages: "a scalar", "a 3-vector", "a 1×3 row vector", "a 3×3 matrix".
impl fmt::Display for Shape {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.rows, self.cols) {
            (1, 1) => f.write_str("a scalar"),
            (n, 1) => write!(f, "a {n}-vector"),
            (1, n) => write!(f, "a 1×{n} row vector"),
            (r, c) => write!(f, "a {r}×{c} matrix"),
        }
    }
}

/// Why an operation on tensors has no value.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum ShapeError {
    /// The shapes of the operands do not fit the operation; the message says what it needs.
    Mismatch(String),
    /// The symbolic engine failed on an entry.
    Symbolic(SymError),
}

impl From<SymError> for ShapeError {
    fn from(e: SymError) -> Self {
        ShapeError::Symbolic(e)
    }
}

impl fmt::Display for ShapeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShapeError::Mismatch(m) => f.write_str(m),
            ShapeError::Symbolic(e) => write!(f, "{e}"),
        }
    }
}

/// A scalar, vector or matrix of series, row-major.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Tensor {
    /// Its shape.
    pub(crate) shape: Shape,
    /// Its `rows · cols` entries, row by row.
    pub(crate) entries: Vec<Series>,
}

impl Tensor {
    /// A scalar.
    pub(crate) fn scalar(s: Series) -> Tensor {
        Tensor { shape: Shape::SCALAR, entries: vec![s] }
    }

    /// A column vector.
    pub(crate) fn vector(entries: Vec<Series>) -> Tensor {
        Tensor { shape: Shape::vector(entries.len()), entries }
    }

    /// A matrix from its rows, all of the same length.
    pub(crate) fn from_rows(rows: Vec<Vec<Series>>) -> Tensor {
        let shape = Shape { rows: rows.len(), cols: rows.first().map_or(0, Vec::len) };
        debug_assert!(rows.iter().all(|r| r.len() == shape.cols));
        Tensor { shape, entries: rows.into_iter().flatten().collect() }
    }

    /// The n×n identity.
    pub(crate) fn identity(n: usize) -> Tensor {
        let entries =
            (0..n * n).map(|k| if k / n == k % n { Pool::constant(Coeff::ONE) } else { Series::zero() }).collect();
        Tensor { shape: Shape { rows: n, cols: n }, entries }
    }

    /// The diagonal matrix of these entries.
    pub(crate) fn diagonal(diag: Vec<Series>) -> Tensor {
        let n = diag.len();
        let mut entries = vec![Series::zero(); n * n];
        for (i, d) in diag.into_iter().enumerate() {
            entries[i * n + i] = d;
        }
        Tensor { shape: Shape { rows: n, cols: n }, entries }
    }

    /// The scalar's series, `None` for other shapes.
    pub(crate) fn as_scalar(&self) -> Option<&Series> {
        self.shape.is_scalar().then(|| &self.entries[0])
    }

    /// The entry at row `i`, column `j`.
    pub(crate) fn at(&self, i: usize, j: usize) -> &Series {
        &self.entries[i * self.shape.cols + j]
    }

    /// Applies a fallible function to every entry.
    pub(crate) fn try_map(&self, mut f: impl FnMut(&Series) -> Result<Series, SymError>) -> Result<Tensor, SymError> {
        let entries = self.entries.iter().map(&mut f).collect::<Result<_, _>>()?;
        Ok(Tensor { shape: self.shape, entries })
    }

    /// The transpose.
    pub(crate) fn transpose(&self) -> Tensor {
        let Shape { rows, cols } = self.shape;
        let entries = (0..rows * cols).map(|k| self.at(k % rows, k / rows).clone()).collect();
        Tensor { shape: Shape { rows: cols, cols: rows }, entries }
    }

    /// The negation.
    pub(crate) fn neg(&self, pool: &Pool) -> Tensor {
        Tensor { shape: self.shape, entries: self.entries.iter().map(|e| pool.neg(e)).collect() }
    }

    /// The sum of tensors of one shape.
    ///
    /// # Errors
    /// [`ShapeError::Mismatch`] naming the first operand whose shape differs.
    pub(crate) fn sum(pool: &Pool, items: &[Tensor]) -> Result<Tensor, ShapeError> {
        let shape = items.first().map_or(Shape::SCALAR, |t| t.shape);
        if let Some(other) = items.iter().find(|t| t.shape != shape) {
            return Err(ShapeError::Mismatch(format!(
                "cannot add {shape} and {}: a sum needs operands of one shape",
                other.shape
            )));
        }
        let entries = (0..shape.rows * shape.cols).map(|k| pool.sum(items.iter().map(|t| &t.entries[k]))).collect();
        Ok(Tensor { shape, entries })
    }

    /// Every entry times a scalar series.
    ///
    /// # Errors
    /// [`SymError::TooLarge`] on expression swell.
    pub(crate) fn scale(&self, pool: &mut Pool, k: &Series) -> Result<Tensor, SymError> {
        self.try_map(|e| pool.mul(e, k))
    }

    /// The product `self · other`: a scalar times anything, or a matrix product when the inner sizes agree.
    ///
    /// # Errors
    /// [`ShapeError::Mismatch`] with both shapes when neither applies.
    pub(crate) fn mul(&self, pool: &mut Pool, other: &Tensor) -> Result<Tensor, ShapeError> {
        if let Some(k) = self.as_scalar() {
            return Ok(other.scale(pool, k)?);
        }
        if let Some(k) = other.as_scalar() {
            return Ok(self.scale(pool, k)?);
        }
        let (a, b) = (self.shape, other.shape);
        if a.cols != b.rows {
            let hint = if a.cols == 1 && b.cols == 1 && a.rows == b.rows {
                "; for the dot product write `a.dot(b)`, for the cross product `a.cross(b)`"
            } else {
                ""
            };
            return Err(ShapeError::Mismatch(format!(
                "cannot multiply {a} by {b}: a product needs the left side's columns ({}) to equal the right side's \
                 rows ({}){hint}",
                a.cols, b.rows
            )));
        }
        let mut entries = Vec::with_capacity(a.rows * b.cols);
        for i in 0..a.rows {
            for j in 0..b.cols {
                let mut terms = Vec::with_capacity(a.cols);
                for k in 0..a.cols {
                    let (x, y) = (self.at(i, k), other.at(k, j));
                    if !x.is_zero() && !y.is_zero() {
                        terms.push(pool.mul(x, y)?);
                    }
                }
                entries.push(pool.sum(&terms));
            }
        }
        Ok(Tensor { shape: Shape { rows: a.rows, cols: b.cols }, entries })
    }

    /// The dot product of two vectors of one length.
    ///
    /// # Errors
    /// [`ShapeError::Mismatch`] unless both are vectors of one length.
    pub(crate) fn dot(&self, pool: &mut Pool, other: &Tensor) -> Result<Series, ShapeError> {
        match (self.shape.vector_len(), other.shape.vector_len()) {
            (Some(n), Some(m)) if n == m => {
                let terms =
                    (0..n).map(|i| pool.mul(&self.entries[i], &other.entries[i])).collect::<Result<Vec<_>, _>>()?;
                Ok(pool.sum(&terms))
            }
            _ => Err(ShapeError::Mismatch(format!(
                "`dot` takes two vectors of one length, found {} and {}",
                self.shape, other.shape
            ))),
        }
    }

    /// The cross product of two 3-vectors.
    ///
    /// # Errors
    /// [`ShapeError::Mismatch`] unless both are 3-vectors.
    pub(crate) fn cross(&self, pool: &mut Pool, other: &Tensor) -> Result<Tensor, ShapeError> {
        if self.shape != Shape::vector(3) || other.shape != Shape::vector(3) {
            return Err(ShapeError::Mismatch(format!(
                "`cross` takes two 3-vectors, found {} and {}",
                self.shape, other.shape
            )));
        }
        let (a, b) = (&self.entries, &other.entries);
        let mut entry = |i: usize, j: usize| -> Result<Series, SymError> {
            let (x, y) = (pool.mul(&a[i], &b[j])?, pool.mul(&a[j], &b[i])?);
            Ok(pool.sub(&x, &y))
        };
        Ok(Tensor::vector(vec![entry(1, 2)?, entry(2, 0)?, entry(0, 1)?]))
    }

    /// The sum of the squares of the entries: |v|² for a vector, the squared Frobenius norm for a matrix.
    ///
    /// # Errors
    /// [`SymError::TooLarge`] on expression swell.
    pub(crate) fn norm_squared(&self, pool: &mut Pool) -> Result<Series, SymError> {
        let squares = self.entries.iter().map(|e| pool.mul(e, e)).collect::<Result<Vec<_>, _>>()?;
        Ok(pool.sum(&squares))
    }

    /// The skew-symmetric matrix [v]× of a 3-vector, with [v]× w = v × w.
    pub(crate) fn skew(&self, pool: &Pool) -> Tensor {
        let v = &self.entries;
        let z = Series::zero;
        Tensor::from_rows(vec![
            vec![z(), pool.neg(&v[2]), v[1].clone()],
            vec![v[2].clone(), z(), pool.neg(&v[0])],
            vec![pool.neg(&v[1]), v[0].clone(), z()],
        ])
    }

    /// The vector of the skew-symmetric part of a 3×3 matrix W: (W₃₂ − W₂₃, W₁₃ − W₃₁, W₂₁ − W₁₂)/2, which is w
    /// when W = [w]×.
    pub(crate) fn vee(&self, pool: &Pool) -> Tensor {
        let half = Coeff::ratio(1, 2).unwrap_or_else(|| Coeff::float(0.5));
        let part = |i: usize, j: usize| pool.scale(&pool.sub(self.at(i, j), self.at(j, i)), half);
        Tensor::vector(vec![part(2, 1), part(0, 2), part(1, 0)])
    }
}
