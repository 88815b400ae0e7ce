//! Nonholonomic reduction: from the Euler-Lagrange equations with the constraint
//! forces Aλ,
//!
//! K(q)q̈ + n(q, q̇) = A(q)λ + f_ext(q, q̇) + S(q)u,  A(q)ᵀq̇ = 0,
//!
//! to the reduced model in the pseudo-velocities v (m = n − k of them):
//!
//! q̇ = G(q)v,  M(q)v̇ + b(q, v) = B(q)u, with
//!
//! - M = GᵀKG (m × m, symmetric positive definite when K is and G has full rank),
//! - b = GᵀKĠv + Gᵀ(n − f_ext), with q̇ replaced by Gv, where
//!   Ġv = (∂(Gv)/∂q) Gv = Σᵢ vᵢ (∂gᵢ/∂q) Gv: differentiating q̇ = Gv gives
//!   q̈ = Gv̇ + Ġv, so Gᵀ times the equations reads GᵀKG v̇ + GᵀKĠv + Gᵀn =
//!   Gᵀf_ext + GᵀSu (the velocity term is GᵀKĠv, and f_ext stays in b),
//! - B = GᵀS (m × p).
//!
//! Multiplying by Gᵀ removes λ because AᵀG = 0. The multipliers themselves follow from
//! the constraint at acceleration level: differentiating Aᵀq̇ = 0 gives
//! Aᵀq̈ + Ȧᵀq̇ = 0, and with q̈ = K⁻¹(Aλ + Su + f_ext − n),
//!
//! λ = (AᵀK⁻¹A)⁻¹ [−Ȧᵀq̇ − AᵀK⁻¹(Su + f_ext − n)],  (Ȧᵀq̇)ᵢ = q̇ᵀ(∂aᵢ/∂q)q̇,
//!
//! again with q̇ = Gv: λ(q, v, u), k entries ([`multipliers`]). No inverse is formed:
//! λ is the λ block of the saddle-point system [K, −A; Aᵀ, 0], solved fraction-free
//! ([`crate::constraints::bareiss`]), whose only denominator is the saddle matrix's
//! determinant det K · det(AᵀK⁻¹A). M⁻¹ of the control form and B⁻¹ are solved the
//! same way.
//!
//! With det(GᵀS) ≠ 0 (all feasible directions actuated, [`input_condition`]) any
//! pseudo-acceleration a = v̇ is produced by u = B⁻¹(Ma + b)
//! ([`input_for_pseudo_acceleration`]), and the model becomes the pseudo-acceleration
//! form ẋ = (G(q)v, 0) + (0, Iₘ)a with x = (q, v): the dynamic extension of the
//! kinematic model q̇ = G(q)v ([`dynamic_extension`]).

use crate::constraints::bareiss;
use crate::constraints::gaussian_elimination::to_frac;
use crate::lie::generic_rank::{SamplePoints, generic_rank};
use crate::lie::linearization::ControlSystem;
use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::convert::{from_expr, to_expr};
use kinodyn_sym::{Expr, Rational, Symbol, UnboundSymbol, diff, normal, subs};
use rustc_hash::FxHashMap;

/// The constrained Euler-Lagrange system to reduce. Sizes: n coordinates, k
/// constraints, m = n − k pseudo-velocities, p inputs.
#[derive(Debug, Clone)]
pub struct ConstrainedSystem {
    /// q, n symbols.
    pub q: Vec<Symbol>,
    /// q̇, n symbols (those that `b` and `f_ext` are written in).
    pub qdot: Vec<Symbol>,
    /// v, m symbols.
    pub v: Vec<Symbol>,
    /// u, p symbols.
    pub inputs: Vec<Symbol>,
    /// The mass matrix K(q) of the unconstrained equations (the lecture's K, keeping M
    /// for the reduced GᵀKG), n × n, symmetric positive definite (kg, kg m, kg m²
    /// entries).
    pub mass_matrix: Vec<Vec<Expr>>,
    /// The velocity and gravity forces of the unconstrained equations, the lecture's
    /// n(q, q̇) = K̇q̇ − ½∇(q̇ᵀKq̇) + ∇V (the `b` of [`crate::mechanics::EquationsOfMotion`]),
    /// n entries (generalised forces: N or N m).
    pub b: Vec<Expr>,
    /// f_ext(q, q̇), n entries (zeros when there are none).
    pub f_ext: Vec<Expr>,
    /// The k constraint rows aᵢ(q)ᵀ, each of n entries.
    pub a: Vec<Vec<Expr>>,
    /// S(q), n × p.
    pub s: Vec<Vec<Expr>>,
    /// G(q), n × m, with AᵀG = 0.
    pub g: Vec<Vec<Expr>>,
}

/// The reduced model q̇ = G(q)v, M(q)v̇ + b(q, v) = B(q)u; entries in normal form.
#[derive(Debug, Clone)]
pub struct ReducedModel {
    /// q, n symbols.
    pub q: Vec<Symbol>,
    /// v, m symbols.
    pub v: Vec<Symbol>,
    /// u, p symbols.
    pub inputs: Vec<Symbol>,
    /// G(q), n × m.
    pub g: Vec<Vec<Expr>>,
    /// M(q) = GᵀKG, m × m.
    pub mass_matrix: Vec<Vec<Expr>>,
    /// b(q, v) = GᵀKĠv + Gᵀ(n − f_ext)|_{q̇ = Gv}, m entries.
    pub b: Vec<Expr>,
    /// B(q) = GᵀS, m × p.
    pub input_matrix: Vec<Vec<Expr>>,
    /// Ġv = (∂(Gv)/∂q) Gv, n entries.
    pub gdot_v: Vec<Expr>,
}

/// A mistake in the sizes, or a matrix that must be invertible and is not.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReductionError {
    /// A matrix or vector of the wrong size.
    #[error("{what} has {found} entries where {expected} are needed")]
    Shape {
        /// Which piece.
        what: &'static str,
        /// Its size.
        found: usize,
        /// The size needed.
        expected: usize,
    },
    /// A matrix is singular as a matrix of functions.
    #[error("{0} is singular")]
    Singular(&'static str),
    /// An expression has a symbol without a value.
    #[error(transparent)]
    Unbound(#[from] UnboundSymbol),
}

fn check(what: &'static str, found: usize, expected: usize) -> Result<(), ReductionError> {
    if found == expected {
        Ok(())
    } else {
        Err(ReductionError::Shape {
            what,
            found,
            expected,
        })
    }
}

impl ConstrainedSystem {
    fn check_sizes(&self) -> Result<(), ReductionError> {
        let n = self.q.len();
        let m = self.v.len();
        check("q_dot", self.qdot.len(), n)?;
        check("K (rows)", self.mass_matrix.len(), n)?;
        for r in &self.mass_matrix {
            check("a row of K", r.len(), n)?;
        }
        check("n(q, q_dot)", self.b.len(), n)?;
        check("f_ext", self.f_ext.len(), n)?;
        for r in &self.a {
            check("a constraint row", r.len(), n)?;
        }
        check("S (rows)", self.s.len(), n)?;
        for r in &self.s {
            check("a row of S", r.len(), self.inputs.len())?;
        }
        check("G (rows)", self.g.len(), n)?;
        for r in &self.g {
            check("a row of G", r.len(), m)?;
        }
        Ok(())
    }

    /// The substitution q̇ → G(q)v.
    fn qdot_to_gv(&self) -> FxHashMap<Symbol, Expr> {
        self.qdot
            .iter()
            .zip(g_times_v(&self.g, &self.v))
            .map(|(s, e)| (*s, e))
            .collect()
    }
}

/// G v, n entries.
fn g_times_v(g: &[Vec<Expr>], v: &[Symbol]) -> Vec<Expr> {
    g.iter()
        .map(|row| Expr::add_all(row.iter().zip(v).map(|(x, s)| x * Expr::symbol(*s))))
        .collect()
}

/// Mᵀ·x for a matrix of rows (n × m) and x of n entries: m entries.
fn transpose_times(m: &[Vec<Expr>], x: &[Expr]) -> Vec<Expr> {
    let cols = m.first().map_or(0, Vec::len);
    (0..cols)
        .map(|j| Expr::add_all(m.iter().zip(x).map(|(r, xi)| &r[j] * xi)))
        .collect()
}

fn times(m: &[Vec<Expr>], x: &[Expr]) -> Vec<Expr> {
    m.iter()
        .map(|r| Expr::add_all(r.iter().zip(x).map(|(a, b)| a * b)))
        .collect()
}

/// Ġv = (∂(Gv)/∂q) Gv for G (n × m) in the coordinates q and pseudo-velocities v.
pub fn g_dot_v(g: &[Vec<Expr>], q: &[Symbol], v: &[Symbol]) -> Vec<Expr> {
    let gv = g_times_v(g, v);
    gv.iter()
        .map(|gvi| {
            normal(&Expr::add_all(
                q.iter().zip(&gv).map(|(ql, qdl)| diff(gvi, *ql) * qdl),
            ))
        })
        .collect()
}

/// The reduced model of `sys` (see the module docs for the formulas).
///
/// ```
/// use kinodyn::nonholonomic_reduction::{ConstrainedSystem, reduce};
/// use kinodyn_sym::{parse, Symbol, equivalent, Expr};
/// let s = |n: &str| Symbol::new(n);
/// let p = |e: &str| parse(e).unwrap();
/// let z = || Expr::zero();
/// // The unicycle of Example 4: K = diag(m, m, J), S = G.
/// let g = vec![vec![p("cos(theta)"), z()], vec![p("sin(theta)"), z()], vec![z(), p("1")]];
/// let sys = ConstrainedSystem {
///     q: vec![s("x"), s("y"), s("theta")], qdot: vec![s("x_dot"), s("y_dot"), s("theta_dot")],
///     v: vec![s("v"), s("omega")], inputs: vec![s("u1"), s("u2")],
///     mass_matrix: vec![vec![p("m"), z(), z()], vec![z(), p("m"), z()], vec![z(), z(), p("J")]],
///     b: vec![z(), z(), z()], f_ext: vec![z(), z(), z()],
///     a: vec![vec![p("sin(theta)"), p("-cos(theta)"), z()]], s: g.clone(), g,
/// };
/// let r = reduce(&sys).unwrap();
/// assert!(equivalent(&r.mass_matrix[0][0], &p("m")) && r.mass_matrix[0][1].is_zero());
/// assert!(r.b.iter().all(|b| b.is_zero()));
/// assert!(r.input_matrix[0][0].is_one() && r.input_matrix[1][1].is_one());
/// ```
pub fn reduce(sys: &ConstrainedSystem) -> Result<ReducedModel, ReductionError> {
    sys.check_sizes()?;
    let m = sys.v.len();
    let g = &sys.g;
    let col = |j: usize| -> Vec<Expr> { g.iter().map(|r| r[j].clone()).collect() };
    let kg: Vec<Vec<Expr>> = (0..m).map(|j| times(&sys.mass_matrix, &col(j))).collect(); // columns K gⱼ
    let mass_matrix: Vec<Vec<Expr>> = (0..m)
        .map(|i| {
            (0..m)
                .map(|j| {
                    normal(&Expr::add_all(
                        col(i).iter().zip(&kg[j]).map(|(a, b)| a * b),
                    ))
                })
                .collect()
        })
        .collect();
    let gdot_v = g_dot_v(g, &sys.q, &sys.v);
    let map = sys.qdot_to_gv();
    let rest: Vec<Expr> = sys
        .b
        .iter()
        .zip(&sys.f_ext)
        .map(|(ni, fi)| subs(&(ni - fi), &map))
        .collect();
    let k_gdot_v = times(&sys.mass_matrix, &gdot_v);
    let b = transpose_times(g, &k_gdot_v)
        .into_iter()
        .zip(transpose_times(g, &rest))
        .map(|(a, b)| normal(&(a + b)))
        .collect();
    let input_matrix = (0..m)
        .map(|i| {
            (0..sys.inputs.len())
                .map(|j| {
                    normal(&Expr::add_all(
                        g.iter().zip(&sys.s).map(|(gr, sr)| &gr[i] * &sr[j]),
                    ))
                })
                .collect()
        })
        .collect();
    Ok(ReducedModel {
        q: sys.q.clone(),
        v: sys.v.clone(),
        inputs: sys.inputs.clone(),
        g: g.clone(),
        mass_matrix,
        b,
        input_matrix,
        gdot_v,
    })
}

/// λ(q, v, u), k entries (the constraint forces Aλ are in the units of the
/// generalised forces): the λ block of the saddle-point system
///
/// ⎡ K   −A ⎤ ⎡ q̈ ⎤   ⎡ Su + f_ext − n ⎤
/// ⎣ Aᵀ   0 ⎦ ⎣ λ  ⎦ = ⎣     −Ȧᵀq̇      ⎦,  (Ȧᵀq̇)ᵢ = q̇ᵀ(∂aᵢ/∂q)q̇, q̇ = Gv,
///
/// which is λ = (AᵀK⁻¹A)⁻¹[−Ȧᵀq̇ − AᵀK⁻¹(Su + f_ext − n)], solved fraction-free
/// ([`crate::constraints::bareiss`]) with no inverse of K or AᵀK⁻¹A: the only
/// denominator is the determinant det K · det(AᵀK⁻¹A) of the saddle matrix, so λ is
/// singular only where the constraints are dependent or K is singular.
/// Fails when that determinant is identically 0.
pub fn multipliers(sys: &ConstrainedSystem) -> Result<Vec<Expr>, ReductionError> {
    sys.check_sizes()?;
    let (n, k) = (sys.q.len(), sys.a.len());
    let map = sys.qdot_to_gv();
    let u: Vec<Expr> = sys.inputs.iter().map(|s| Expr::symbol(*s)).collect();
    let qd: Vec<Expr> = sys.qdot.iter().map(|s| Expr::symbol(*s)).collect();
    let mut rhs: Vec<Vec<Frac>> = times(&sys.s, &u)
        .iter()
        .zip(&sys.f_ext)
        .zip(&sys.b)
        .map(|((su, f), ni)| vec![from_expr(&subs(&(su + f - ni), &map))])
        .collect();
    rhs.extend(sys.a.iter().map(|ai| {
        let c = Expr::add_all(ai.iter().zip(&qd).map(|(x, y)| x * y));
        let adot_qdot = Expr::add_all(sys.q.iter().zip(&qd).map(|(ql, v)| diff(&c, *ql) * v));
        vec![from_expr(&subs(&-adot_qdot, &map))]
    }));
    let k_frac = to_frac(&sys.mass_matrix);
    let a_t = to_frac(&sys.a); // k × n
    let zero = Frac::constant(Rational::ZERO);
    let mut saddle: Vec<Vec<Frac>> = k_frac
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let mut r = row.clone();
            r.extend(a_t.iter().map(|aj| aj[i].neg()));
            r
        })
        .collect();
    saddle.extend(a_t.iter().map(|aj| {
        let mut r = aj.clone();
        r.extend((0..k).map(|_| zero.clone()));
        r
    }));
    let s = bareiss::solve(&saddle, &rhs).ok_or(ReductionError::Singular(
        "the saddle matrix [K, -A; A^T, 0] (K singular or dependent constraint rows)",
    ))?;
    Ok((0..k).map(|i| to_expr(&s.solution(n + i, 0))).collect())
}

/// Whether all feasible directions are actuated: B = GᵀS has full rank.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InputCondition {
    /// The generic rank of B.
    pub rank: usize,
    /// m, the number of pseudo-velocities.
    pub m: usize,
    /// Whether B is square with det B ≠ 0 at generic points.
    pub invertible: bool,
}

/// The rank of B(q) = GᵀS at `points` (det(GᵀS) ≠ 0 when square and of rank m).
pub fn input_condition(
    reduced: &ReducedModel,
    points: &SamplePoints,
) -> Result<InputCondition, UnboundSymbol> {
    let m = reduced.v.len();
    let p = reduced.inputs.len();
    let cols: Vec<Vec<Expr>> = (0..p)
        .map(|j| reduced.input_matrix.iter().map(|r| r[j].clone()).collect())
        .collect();
    let rank = generic_rank(&cols, points)?;
    Ok(InputCondition {
        rank,
        m,
        invertible: p == m && rank == m,
    })
}

/// u = B⁻¹(M a + b) for the pseudo-accelerations `a` (m symbols): the input that
/// produces v̇ = a. Fails when B is not square or is singular.
pub fn input_for_pseudo_acceleration(
    reduced: &ReducedModel,
    a: &[Symbol],
) -> Result<Vec<Expr>, ReductionError> {
    let m = reduced.v.len();
    check("pseudo-accelerations", a.len(), m)?;
    check("inputs u (B must be square)", reduced.inputs.len(), m)?;
    let av: Vec<Expr> = a.iter().map(|s| Expr::symbol(*s)).collect();
    let rhs: Vec<Vec<Frac>> = times(&reduced.mass_matrix, &av)
        .into_iter()
        .zip(&reduced.b)
        .map(|(x, b)| vec![from_expr(&(x + b))])
        .collect();
    let s = bareiss::solve(&to_frac(&reduced.input_matrix), &rhs)
        .ok_or(ReductionError::Singular("B(q) = G^T S"))?;
    Ok((0..m).map(|i| to_expr(&s.solution(i, 0))).collect())
}

/// The names of the pseudo-accelerations: `<v>_dot` for each pseudo-velocity.
pub fn pseudo_acceleration_symbols(v: &[Symbol]) -> Vec<Symbol> {
    v.iter().map(|s| Symbol::new(&format!("{s}_dot"))).collect()
}

/// The dynamic extension of q̇ = G(q)v: state x = (q, v), input a = v̇ (named
/// `<v>_dot`), ẋ = (G(q)v, 0) + (0, Iₘ)a. It is also the pseudo-acceleration form of
/// a reduced nonholonomic model.
pub fn dynamic_extension(g: &[Vec<Expr>], q: &[Symbol], v: &[Symbol]) -> ControlSystem {
    let (n, m) = (q.len(), v.len());
    let mut f: Vec<Expr> = g_times_v(g, v).iter().map(normal).collect();
    f.extend((0..m).map(|_| Expr::zero()));
    let gm: Vec<Vec<Expr>> = (0..n + m)
        .map(|i| (0..m).map(|j| Expr::int(i64::from(i == n + j))).collect())
        .collect();
    let mut state = q.to_vec();
    state.extend_from_slice(v);
    ControlSystem::new(state, pseudo_acceleration_symbols(v), f, gm)
}

/// The control form of the reduced model with the inputs u: x = (q, v),
/// ẋ = (G v, −M⁻¹b) + (0, M⁻¹B) u, with M⁻¹[b | B] solved fraction-free
/// ([`crate::constraints::bareiss`]): its only denominator is det M. Fails when M is
/// singular.
pub fn control_form(reduced: &ReducedModel) -> Result<ControlSystem, ReductionError> {
    let (n, m) = (reduced.q.len(), reduced.v.len());
    let p = reduced.inputs.len();
    let rhs: Vec<Vec<Frac>> = reduced
        .b
        .iter()
        .zip(&reduced.input_matrix)
        .map(|(b, br)| {
            std::iter::once(from_expr(&-b))
                .chain(br.iter().map(from_expr))
                .collect()
        })
        .collect();
    let s = bareiss::solve(&to_frac(&reduced.mass_matrix), &rhs)
        .ok_or(ReductionError::Singular("M(q) = G^T K G"))?;
    let mut f: Vec<Expr> = g_times_v(&reduced.g, &reduced.v)
        .iter()
        .map(normal)
        .collect();
    f.extend((0..m).map(|i| to_expr(&s.solution(i, 0))));
    let mut g: Vec<Vec<Expr>> = vec![vec![Expr::zero(); p]; n];
    g.extend((0..m).map(|i| (0..p).map(|j| to_expr(&s.solution(i, j + 1))).collect()));
    let mut state = reduced.q.clone();
    state.extend_from_slice(&reduced.v);
    debug_assert_eq!(f.len(), n + m);
    Ok(ControlSystem::new(state, reduced.inputs.clone(), f, g))
}
