//! Dense matrices of canonical expressions: products, transposes and exact linear solves.

use super::rational::Expr;

/// A `rows x cols` matrix of expressions, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Matrix {
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// The entries, row after row (`rows * cols` of them).
    pub data: Vec<Expr>,
}

impl Matrix {
    /// A `rows x cols` matrix of zeros.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Matrix {
            rows,
            cols,
            data: vec![Expr::zero(); rows * cols],
        }
    }
    /// The n x n identity.
    pub fn identity(n: usize) -> Self {
        let mut m = Matrix::zeros(n, n);
        for i in 0..n {
            m.set(i, i, Expr::one());
        }
        m
    }
    /// The matrix of these rows (all of one length); 0 x 0 for none.
    pub fn from_rows(rows: Vec<Vec<Expr>>) -> Self {
        let r = rows.len();
        let c = rows.first().map_or(0, |x| x.len());
        Matrix {
            rows: r,
            cols: c,
            data: rows.into_iter().flatten().collect(),
        }
    }
    /// A column vector of `v`.
    pub fn column(v: Vec<Expr>) -> Self {
        Matrix {
            rows: v.len(),
            cols: 1,
            data: v,
        }
    }
    /// Entry (i, j), from 0.
    pub fn get(&self, i: usize, j: usize) -> &Expr {
        &self.data[i * self.cols + j]
    }
    /// Sets entry (i, j), from 0.
    pub fn set(&mut self, i: usize, j: usize, e: Expr) {
        self.data[i * self.cols + j] = e;
    }
    /// The transpose.
    pub fn transpose(&self) -> Matrix {
        let mut t = Matrix::zeros(self.cols, self.rows);
        for i in 0..self.rows {
            for j in 0..self.cols {
                t.set(j, i, self.get(i, j).clone());
            }
        }
        t
    }
    /// The product `self * o` (`self.cols == o.rows`; panics otherwise).
    pub fn mul(&self, o: &Matrix) -> Matrix {
        assert_eq!(self.cols, o.rows, "matrix shapes");
        let mut r = Matrix::zeros(self.rows, o.cols);
        for i in 0..self.rows {
            for j in 0..o.cols {
                let mut s = Expr::zero();
                for k in 0..self.cols {
                    let (a, b) = (self.get(i, k), o.get(k, j));
                    if !a.is_zero() && !b.is_zero() {
                        s = s.add(&a.mul(b));
                    }
                }
                r.set(i, j, s);
            }
        }
        r
    }
    /// `self + o`, entry by entry (same shape; panics otherwise).
    pub fn add(&self, o: &Matrix) -> Matrix {
        self.entrywise(o, Expr::add)
    }
    /// `self - o`, entry by entry (same shape; panics otherwise).
    pub fn sub(&self, o: &Matrix) -> Matrix {
        self.entrywise(o, Expr::sub)
    }
    /// `f` applied to corresponding entries of two matrices of the same shape.
    fn entrywise(&self, o: &Matrix, f: impl Fn(&Expr, &Expr) -> Expr) -> Matrix {
        assert_eq!((self.rows, self.cols), (o.rows, o.cols), "matrix shapes");
        Matrix {
            rows: self.rows,
            cols: self.cols,
            data: self
                .data
                .iter()
                .zip(&o.data)
                .map(|(a, b)| f(a, b))
                .collect(),
        }
    }
    /// `f` applied to every entry.
    pub fn map(&self, f: impl Fn(&Expr) -> Expr) -> Matrix {
        Matrix {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().map(f).collect(),
        }
    }
    /// `f` applied to every entry, stopping at the first error.
    pub fn try_map<E>(&self, f: impl Fn(&Expr) -> Result<Expr, E>) -> Result<Matrix, E> {
        Ok(Matrix {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().map(f).collect::<Result<_, _>>()?,
        })
    }
    /// Rows `r0..r1` as a new matrix.
    pub fn rows_range(&self, r0: usize, r1: usize) -> Matrix {
        Matrix {
            rows: r1 - r0,
            cols: self.cols,
            data: self.data[r0 * self.cols..r1 * self.cols].to_vec(),
        }
    }

    /// Solves `self * X = b` exactly by Gaussian elimination. The pivot of each column is the
    /// nonzero entry with the fewest terms (zero is decided exactly by the canonical form).
    /// `None` if the matrix is singular.
    pub fn solve(&self, b: &Matrix) -> Option<Matrix> {
        assert_eq!(self.rows, self.cols, "square system");
        assert_eq!(b.rows, self.rows, "right-hand side rows");
        let n = self.rows;
        let mut a = self.clone();
        let mut x = b.clone();
        for col in 0..n {
            let piv = (col..n)
                .filter(|&r| !a.get(r, col).is_zero())
                .min_by_key(|&r| a.get(r, col).size())?;
            a.swap_rows(piv, col);
            x.swap_rows(piv, col);
            let p_inv = a.get(col, col).recip()?;
            for j in 0..n {
                let v = a.get(col, j).mul(&p_inv);
                a.set(col, j, v);
            }
            for j in 0..x.cols {
                let v = x.get(col, j).mul(&p_inv);
                x.set(col, j, v);
            }
            for r in 0..n {
                if r == col || a.get(r, col).is_zero() {
                    continue;
                }
                let f = a.get(r, col).clone();
                for j in 0..n {
                    let v = a.get(r, j).sub(&f.mul(a.get(col, j)));
                    a.set(r, j, v);
                }
                for j in 0..x.cols {
                    let v = x.get(r, j).sub(&f.mul(x.get(col, j)));
                    x.set(r, j, v);
                }
            }
        }
        Some(x)
    }

    /// Solves `self * X = b` by fraction-free Gauss-Jordan elimination (Bareiss): with
    /// polynomial entries every intermediate entry is a minor of `[A | b]`, a polynomial (the
    /// division by the previous pivot is exact), so no rational function is formed until the
    /// end: `X = Y / det A`. Returns `(Y, det A)`, or `None` if singular. For polynomial
    /// matrices this is far cheaper than [`Matrix::solve`], whose entries carry growing
    /// denominators that are normalised after every operation.
    pub fn solve_fraction_free(&self, b: &Matrix) -> Option<(Matrix, Expr)> {
        assert_eq!(self.rows, self.cols, "square system");
        assert_eq!(b.rows, self.rows, "right-hand side rows");
        let (n, w) = (self.rows, self.cols + b.cols);
        let mut a = Matrix::zeros(n, w);
        for i in 0..n {
            for j in 0..self.cols {
                a.set(i, j, self.get(i, j).clone());
            }
            for j in 0..b.cols {
                a.set(i, self.cols + j, b.get(i, j).clone());
            }
        }
        let mut prev = Expr::one();
        for k in 0..n {
            let piv = (k..n)
                .filter(|&r| !a.get(r, k).is_zero())
                .min_by_key(|&r| a.get(r, k).size())?;
            // A row swap flips det's sign and the numerators' alike: X is unchanged.
            a.swap_rows(piv, k);
            let akk = a.get(k, k).clone();
            for i in 0..n {
                if i == k {
                    continue;
                }
                let aik = a.get(i, k).clone();
                for j in 0..w {
                    if j == k {
                        continue;
                    }
                    // a_ij <- (a_kk a_ij - a_ik a_kj) / prev   (exact)
                    let mut v = akk.mul(a.get(i, j));
                    if !aik.is_zero() && !a.get(k, j).is_zero() {
                        v = v.sub(&aik.mul(a.get(k, j)));
                    }
                    a.set(i, j, v.div(&prev)?);
                }
                a.set(i, k, Expr::zero());
            }
            prev = akk;
        }
        // Every diagonal entry is now det A (up to the row swaps' sign, which cancels in X).
        let det = a.get(n - 1, n - 1).clone();
        let mut y = Matrix::zeros(n, b.cols);
        for i in 0..n {
            for j in 0..b.cols {
                y.set(i, j, a.get(i, self.cols + j).clone());
            }
        }
        Some((y, det))
    }

    /// The inverse, or `None` if singular.
    pub fn inverse(&self) -> Option<Matrix> {
        self.solve(&Matrix::identity(self.rows))
    }

    fn swap_rows(&mut self, i: usize, j: usize) {
        if i == j {
            return;
        }
        for c in 0..self.cols {
            self.data.swap(i * self.cols + c, j * self.cols + c);
        }
    }

    /// Whether every entry is identically zero.
    pub fn is_zero(&self) -> bool {
        self.data.iter().all(Expr::is_zero)
    }
}

impl Expr {
    /// Number of terms in numerator and denominator (a size measure for pivoting).
    pub fn size(&self) -> usize {
        self.num.0.len() + self.den.iter().map(|(f, _)| f.0.len()).sum::<usize>()
    }
}
