//! The dynamical system a simulation integrates: ẋ = f(t, x, u).
//!
//! [`System`] is implemented by compiled models and by hand-written Rust dynamics
//! alike; [`FnSystem`] turns a closure into one. The state has n = [`System::dim`]
//! components, the input m = [`System::n_inputs`].

use std::fmt;
use std::sync::Arc;

/// Why the right-hand side could not be evaluated at a point: a mathematical
/// outcome that ends the run with the matching [`Status`](super::Status).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SystemError {
    /// M(q) could not be factored at the state (det M ≈ 0): q̈ = M⁻¹(Bu − b) does
    /// not exist. Ends the run with status `singular_mass_matrix`.
    #[error("singular mass matrix")]
    SingularMassMatrix,
    /// A value of the right-hand side is NaN or infinite (a function evaluated off
    /// its domain). Ends the run with status `non_finite`.
    #[error("non-finite value in the right-hand side: {0}")]
    NonFinite(String),
}

/// A system ẋ = f(t, x, u), x ∈ ℝⁿ, u ∈ ℝᵐ.
///
/// Implementations hold the immutable model; an implementation that needs
/// scratch space may keep it in a `RefCell` (a system is used from one thread at
/// a time; batches build one per run).
pub trait System {
    /// n, the number of state components.
    fn dim(&self) -> usize;

    /// m, the number of inputs.
    fn n_inputs(&self) -> usize;

    /// dx = f(t, x, u): `x` has length n, `u` length m, `dx` length n.
    ///
    /// Fails with a [`SystemError`] where f does not exist at the point.
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError>;

    /// The total energy E(x) = T + V (J) where the system has one (recorded as
    /// the `energy` diagnostic); `None` by default.
    fn energy(&self, _x: &[f64]) -> Option<f64> {
        None
    }

    /// The largest constraint violation maxᵢ |hᵢ(q)| or |A(q)q̇|ᵢ at the state
    /// where the system has constraints (the `constraint_residual` diagnostic);
    /// `None` by default.
    fn constraint_residual(&self, _x: &[f64]) -> Option<f64> {
        None
    }

    /// The names of the state components, n of them (CSV columns); `x1`, `x2`, …
    /// by default.
    fn state_names(&self) -> Vec<String> {
        (1..=self.dim()).map(|i| format!("x{i}")).collect()
    }

    /// The names of the inputs, m of them; `u1`, `u2`, … by default.
    fn input_names(&self) -> Vec<String> {
        (1..=self.n_inputs()).map(|i| format!("u{i}")).collect()
    }
}

impl<S: System + ?Sized> System for &S {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn n_inputs(&self) -> usize {
        (**self).n_inputs()
    }
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        (**self).rhs(t, x, u, dx)
    }
    fn energy(&self, x: &[f64]) -> Option<f64> {
        (**self).energy(x)
    }
    fn constraint_residual(&self, x: &[f64]) -> Option<f64> {
        (**self).constraint_residual(x)
    }
    fn state_names(&self) -> Vec<String> {
        (**self).state_names()
    }
    fn input_names(&self) -> Vec<String> {
        (**self).input_names()
    }
}

type Diagnostic = Arc<dyn Fn(&[f64]) -> f64 + Send + Sync>;

/// A [`System`] made of a closure `|t, x, u, dx| -> Result<(), SystemError>`,
/// with optional names and diagnostics.
///
/// ```
/// use kinodyn::sim::{FnSystem, System};
/// // the harmonic oscillator ẍ = −x + u as ẋ₁ = x₂, ẋ₂ = −x₁ + u
/// let sys = FnSystem::new(2, 1, |_t, x: &[f64], u: &[f64], dx: &mut [f64]| {
///     dx[0] = x[1];
///     dx[1] = -x[0] + u[0];
/// })
/// .with_energy(|x| 0.5 * (x[0] * x[0] + x[1] * x[1]));
/// let mut dx = [0.0; 2];
/// sys.rhs(0.0, &[1.0, 2.0], &[0.5], &mut dx).unwrap();
/// assert_eq!(dx, [2.0, -0.5]);
/// assert_eq!(sys.energy(&[1.0, 2.0]), Some(2.5));
/// ```
#[derive(Clone)]
pub struct FnSystem<F> {
    dim: usize,
    n_inputs: usize,
    f: F,
    state_names: Option<Vec<String>>,
    input_names: Option<Vec<String>>,
    energy: Option<Diagnostic>,
    residual: Option<Diagnostic>,
}

/// A closure that cannot fail, adapted to the fallible signature.
#[derive(Clone)]
pub struct Infallible<G>(G);

impl<G: Fn(f64, &[f64], &[f64], &mut [f64])> Infallible<G> {
    fn call(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        (self.0)(t, x, u, dx);
        Ok(())
    }
}

impl<G> FnSystem<Infallible<G>>
where
    G: Fn(f64, &[f64], &[f64], &mut [f64]),
{
    /// The system ẋ = f(t, x, u) with n = `dim` states and m = `n_inputs`
    /// inputs, for a closure `f(t, x, u, dx)` that writes ẋ into `dx`.
    pub fn new(dim: usize, n_inputs: usize, f: G) -> Self {
        FnSystem::fallible(dim, n_inputs, Infallible(f))
    }
}

impl<F> FnSystem<F> {
    /// The system of a closure that may fail (returning a [`SystemError`]),
    /// for example where a mass matrix is singular.
    pub fn fallible(dim: usize, n_inputs: usize, f: F) -> Self {
        FnSystem {
            dim,
            n_inputs,
            f,
            state_names: None,
            input_names: None,
            energy: None,
            residual: None,
        }
    }

    /// The system with these state names (n of them).
    ///
    /// # Panics
    /// If the number of names is not n (programmer misuse).
    pub fn with_state_names<S: AsRef<str>>(mut self, names: &[S]) -> Self {
        assert_eq!(names.len(), self.dim, "state names: expected {}", self.dim);
        self.state_names = Some(names.iter().map(|s| s.as_ref().to_string()).collect());
        self
    }

    /// The system with these input names (m of them).
    ///
    /// # Panics
    /// If the number of names is not m (programmer misuse).
    pub fn with_input_names<S: AsRef<str>>(mut self, names: &[S]) -> Self {
        assert_eq!(
            names.len(),
            self.n_inputs,
            "input names: expected {}",
            self.n_inputs
        );
        self.input_names = Some(names.iter().map(|s| s.as_ref().to_string()).collect());
        self
    }

    /// The system with the energy diagnostic E(x) (J).
    pub fn with_energy(mut self, e: impl Fn(&[f64]) -> f64 + Send + Sync + 'static) -> Self {
        self.energy = Some(Arc::new(e));
        self
    }

    /// The system with the constraint-residual diagnostic.
    pub fn with_constraint_residual(
        mut self,
        r: impl Fn(&[f64]) -> f64 + Send + Sync + 'static,
    ) -> Self {
        self.residual = Some(Arc::new(r));
        self
    }
}

/// What [`FnSystem`] can call: a fallible closure, or an [`Infallible`] one.
pub trait RhsFn {
    /// dx = f(t, x, u).
    fn call(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError>;
}

impl<F> RhsFn for F
where
    F: Fn(f64, &[f64], &[f64], &mut [f64]) -> Result<(), SystemError>,
{
    fn call(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        self(t, x, u, dx)
    }
}

impl<G: Fn(f64, &[f64], &[f64], &mut [f64])> RhsFn for Infallible<G> {
    fn call(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        Infallible::call(self, t, x, u, dx)
    }
}

impl<F: RhsFn> System for FnSystem<F> {
    fn dim(&self) -> usize {
        self.dim
    }
    fn n_inputs(&self) -> usize {
        self.n_inputs
    }
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        self.f.call(t, x, u, dx)
    }
    fn energy(&self, x: &[f64]) -> Option<f64> {
        self.energy.as_ref().map(|e| e(x))
    }
    fn constraint_residual(&self, x: &[f64]) -> Option<f64> {
        self.residual.as_ref().map(|r| r(x))
    }
    fn state_names(&self) -> Vec<String> {
        match &self.state_names {
            Some(n) => n.clone(),
            None => (1..=self.dim).map(|i| format!("x{i}")).collect(),
        }
    }
    fn input_names(&self) -> Vec<String> {
        match &self.input_names {
            Some(n) => n.clone(),
            None => (1..=self.n_inputs).map(|i| format!("u{i}")).collect(),
        }
    }
}

impl<F> fmt::Debug for FnSystem<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FnSystem")
            .field("dim", &self.dim)
            .field("n_inputs", &self.n_inputs)
            .finish_non_exhaustive()
    }
}
