//! q̈ = M(q)⁻¹(B(q)u − b(q, q̇)) from one tape that computes only what the solve
//! reads: the lower triangle of M, b, and the entries of B that are not constant.
//!
//! The constant entries of B (the common B = I, or a selection of actuated joints)
//! are taken out at construction: f_i = −b_i + Σ_l B_il u_l keeps the terms with
//! B_il ≠ 0 only, in the order of l, with u_l itself where B_il = 1 (the order and
//! the roundings of a dense loop over l, whose zero terms add nothing); where
//! B = I, f = u − b with no table. Then
//! M q̈ = f by the unrolled M = L D Lᵀ of [`super::cholesky_fixed`] for n ≤ 8, by
//! [`super::cholesky`] above.

use super::backend::compile;
use super::cholesky::{self, NotPositiveDefinite};
use super::cholesky_fixed;
use kinodyn_sym::compile::{CompileError, Workspace};
use kinodyn_sym::{Expr, Symbol, Tape};

/// B_il of one term of f_i.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Coefficient {
    /// B_il = 1: the term is u_l.
    One,
    /// A constant B_il other than 0 and 1.
    Constant(f64),
    /// B_il computed by the tape: the output of this index after b.
    Output(usize),
}

/// The tape and the layout of its outputs.
#[derive(Clone, Debug)]
pub(super) struct AccelerationTape {
    n: usize,
    m: usize,
    /// Outputs: M_ij for j ≤ i packed row by row, then b, then the B_il that are
    /// not constant.
    tape: Tape,
    /// The terms Σ_l B_il u_l of f_i: (l, B_il) for i = 0, 1, … in
    /// `terms[rows[i]..rows[i + 1]]`.
    terms: Vec<(usize, Coefficient)>,
    rows: Vec<usize>,
    /// Whether B = I (m = n): then f = u − b.
    identity: bool,
}

/// Per-call buffers of an [`AccelerationTape`].
#[derive(Clone, Debug)]
pub(super) struct Buffers {
    ws: Workspace,
    outputs: Vec<f64>,
    /// M unpacked, for the run-time sized factorisation (n > 8).
    factor: Vec<f64>,
}

impl AccelerationTape {
    /// Compiles from `exprs` = [M row-major (n × n), b (n), B row-major (n × m)]
    /// over `inputs`.
    pub fn new(
        exprs: &[Expr],
        inputs: &[Symbol],
        n: usize,
        m: usize,
    ) -> Result<AccelerationTape, CompileError> {
        let mut outputs: Vec<Expr> = (0..n)
            .flat_map(|i| (0..=i).map(move |j| i * n + j))
            .map(|k| exprs[k].clone())
            .collect();
        outputs.extend_from_slice(&exprs[n * n..n * n + n]);
        let base = outputs.len();
        let (mut terms, mut rows) = (Vec::new(), vec![0]);
        for i in 0..n {
            for l in 0..m {
                let e = &exprs[n * n + n + i * m + l];
                let c = match e.as_num() {
                    Some(r) if r.is_zero() => continue,
                    Some(r) if r.is_one() => Coefficient::One,
                    Some(r) => Coefficient::Constant(r.to_f64()),
                    None => {
                        outputs.push(e.clone());
                        Coefficient::Output(outputs.len() - 1 - base)
                    }
                };
                terms.push((l, c));
            }
            rows.push(terms.len());
        }
        let identity =
            m == n && (0..n).all(|i| terms[rows[i]..rows[i + 1]] == [(i, Coefficient::One)]);
        Ok(AccelerationTape {
            identity,
            n,
            m,
            tape: compile(&outputs, inputs)?,
            terms,
            rows,
        })
    }

    /// Buffers sized for this tape.
    pub fn buffers(&self) -> Buffers {
        let n = self.n;
        Buffers {
            ws: self.tape.workspace(),
            outputs: vec![0.0; self.tape.n_outputs()],
            factor: if n > 8 { vec![0.0; n * n] } else { Vec::new() },
        }
    }

    /// q̈ into `qddot` (n) at x = (q, q̇), with the values of the parameter inputs
    /// (if any).
    ///
    /// Fails when M(q) is not positive definite.
    pub fn eval(
        &self,
        x: &[f64],
        parameters: &[f64],
        u: &[f64],
        qddot: &mut [f64],
        buf: &mut Buffers,
    ) -> Result<(), NotPositiveDefinite> {
        let (n, m) = (self.n, self.m);
        assert_eq!(u.len(), m, "u has m = {m} entries");
        assert_eq!(qddot.len(), n, "q_ddot has n = {n} entries");
        self.tape
            .eval_split(x, parameters, &mut buf.outputs, &mut buf.ws);
        let (mass, rest) = buf.outputs.split_at(n * (n + 1) / 2);
        let (b, bm) = rest.split_at(n);
        if self.identity {
            for ((qi, bi), ui) in qddot.iter_mut().zip(b).zip(u) {
                *qi = -bi + ui;
            }
        } else {
            for (i, (qi, bi)) in qddot.iter_mut().zip(b).enumerate() {
                let mut f = -bi;
                for &(l, c) in &self.terms[self.rows[i]..self.rows[i + 1]] {
                    f += match c {
                        Coefficient::One => u[l],
                        Coefficient::Constant(k) => k * u[l],
                        Coefficient::Output(k) => bm[k] * u[l],
                    };
                }
                *qi = f;
            }
        }
        match n {
            1 => cholesky_fixed::solve::<1>(mass, qddot),
            2 => cholesky_fixed::solve::<2>(mass, qddot),
            3 => cholesky_fixed::solve::<3>(mass, qddot),
            4 => cholesky_fixed::solve::<4>(mass, qddot),
            5 => cholesky_fixed::solve::<5>(mass, qddot),
            6 => cholesky_fixed::solve::<6>(mass, qddot),
            7 => cholesky_fixed::solve::<7>(mass, qddot),
            8 => cholesky_fixed::solve::<8>(mass, qddot),
            _ => {
                for i in 0..n {
                    for j in 0..=i {
                        buf.factor[i * n + j] = mass[cholesky_fixed::packed(i, j)];
                    }
                }
                cholesky::factor(&mut buf.factor, n)?;
                cholesky::solve(&buf.factor, n, qddot);
                Ok(())
            }
        }
    }
}
