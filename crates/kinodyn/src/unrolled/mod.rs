//! The recursive algorithms of [`crate::spatial`] unrolled over one fixed
//! [`KinematicTree`]: straight-line programs for q̈ (ABA), τ (RNEA) and M (CRBA),
//! with the tree's numbers folded in, as RobCoGen and Pinocchio's code generation
//! produce them.
//!
//! The algorithms are written once over a number type ([`Real`]) and run on
//! recording numbers ([`graph::Var`]): the run is a trace, an expression DAG of f64
//! operations in which the joint axes, origins and inertias are constants, every
//! operation on constants is computed while recording, multiplications by 0 and 1
//! and additions of 0 are dropped, negations cancel, and an operation met twice is
//! one node ([`graph`]). What remains is the arithmetic that depends on q, q̇ and
//! τ (the bodies on fixed joints merged into their parents first): for a joint
//! about a coordinate axis, its rotation has five entries that are
//! not constants (±sin qᵢ, cos qᵢ twice) and its motion subspace one.
//!
//! An [`Unrolled`] program then becomes
//! - a [`Tape`] of `kinodyn_sym` ([`Unrolled::tape`]), for the interpreter;
//! - Rust or C source ([`crate::codegen::unrolled_function`]);
//! - its Jacobian with respect to all its inputs by forward-mode differentiation of
//!   the trace itself ([`Unrolled::with_jacobian`], [`forward_mode`]): for the ABA,
//!   ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ, as a program of the same kind.
//!
//! The values are those of [`crate::spatial`]'s algorithms up to rounding (sums are
//! associated differently, 1/Dᵢ is multiplied instead of divided, and entries of
//! the constant rotations within 1e-15 of 0 or ±1 are taken as exact: the 6.1e-17
//! that rpy = ±π/2 leaves where a zero belongs).
//!
//! ```
//! use kinodyn::spatial::{Body, Joint, KinematicTree, Pose, RigidInertia};
//! use kinodyn::unrolled::{Algorithm, unroll};
//! use nalgebra::{Matrix3, Vector3};
//! // A pendulum: m = 2 kg at 0.5 m below a revolute joint about y.
//! let bob = RigidInertia::new(2.0, Vector3::new(0.0, 0.0, -0.5), Matrix3::zeros());
//! let tree = KinematicTree::new(
//!     vec![Body::new("bob", None, Joint::revolute(Vector3::y()), Pose::identity(), bob)],
//!     Vector3::new(0.0, 0.0, -9.81),
//! )
//! .unwrap();
//! let aba = unroll(&tree, Algorithm::ForwardDynamics);
//! // q̈ = (τ − m g l sin q)/(m l²) at q = 0.3, q̇ = 0, τ = 0.
//! let qdd = aba.tape().eval_vec(&[0.3, 0.0, 0.0]);
//! assert!((qdd[0] + 9.81 / 0.5 * 0.3f64.sin()).abs() < 1e-12);
//! ```

mod aba;
mod algebra;
mod crba;
pub mod forward_mode;
pub mod graph;
mod merge;
mod real;
mod rnea;
mod tape;

pub use merge::merge_fixed_joints;
pub use real::Real;

use crate::spatial::KinematicTree;
use graph::{Graph, Op, Value};
use kinodyn_sym::Tape;

/// Which recursive algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Algorithm {
    /// ABA: q̈ (n) from q, q̇, τ.
    ForwardDynamics,
    /// RNEA: τ (n) from q, q̇, q̈.
    InverseDynamics,
    /// CRBA: M (n × n, by rows) from q.
    MassMatrix,
}

impl Algorithm {
    /// The names of the input arrays, each of n entries, in order.
    pub fn inputs(self) -> &'static [&'static str] {
        match self {
            Algorithm::ForwardDynamics => &["q", "v", "tau"],
            Algorithm::InverseDynamics => &["q", "v", "a"],
            Algorithm::MassMatrix => &["q"],
        }
    }

    /// A short name: `aba`, `rnea`, `crba`.
    pub fn short_name(self) -> &'static str {
        match self {
            Algorithm::ForwardDynamics => "aba",
            Algorithm::InverseDynamics => "rnea",
            Algorithm::MassMatrix => "crba",
        }
    }

    /// The number of outputs for n coordinates.
    pub fn n_outputs(self, n: usize) -> usize {
        match self {
            Algorithm::MassMatrix => n * n,
            _ => n,
        }
    }

    /// The algorithm run in any number type (f64 computes it): the outputs from the
    /// inputs (the arrays of [`Algorithm::inputs`], joined), `k(c)` the constant c.
    ///
    /// # Panics
    /// If `x` does not have n entries per input array (programmer misuse).
    pub fn run<S: Real>(self, tree: &KinematicTree, x: &[S], k: &dyn Fn(f64) -> S) -> Vec<S> {
        let n = tree.dof();
        assert_eq!(x.len(), self.inputs().len() * n, "inputs of {self:?}");
        let part = |i: usize| &x[i * n..(i + 1) * n];
        match self {
            Algorithm::ForwardDynamics => aba::forward_dynamics(tree, part(0), part(1), part(2), k),
            Algorithm::InverseDynamics => {
                rnea::inverse_dynamics(tree, part(0), part(1), part(2), k)
            }
            Algorithm::MassMatrix => crba::mass_matrix(tree, part(0), k),
        }
    }
}

/// A straight-line program: a recorded trace and which of its values are the
/// outputs, with the layout of its input and output arrays.
#[derive(Debug, Clone)]
pub struct Unrolled {
    /// The algorithm it computes.
    pub algorithm: Algorithm,
    /// n, the number of coordinates.
    pub dof: usize,
    /// Whether the outputs are followed by their Jacobian.
    pub with_jacobian: bool,
    graph: Graph,
    outputs: Vec<Value>,
}

/// The program of `algorithm` over `tree` (its fixed joints merged away first:
/// [`merge_fixed_joints`]).
pub fn unroll(tree: &KinematicTree, algorithm: Algorithm) -> Unrolled {
    let tree = &merge_fixed_joints(tree);
    let graph = Graph::new();
    let n = tree.dof();
    let ni = algorithm.inputs().len() * n;
    let outputs: Vec<Value> = {
        let x: Vec<graph::Var<'_>> = (0..ni)
            .map(|i| graph.var(graph.input(u32::try_from(i).expect("input index"))))
            .collect();
        let k = |c: f64| graph.var(Value::Const(c));
        algorithm
            .run(tree, &x, &k)
            .iter()
            .map(|v| v.value)
            .collect()
    };
    Unrolled {
        algorithm,
        dof: n,
        with_jacobian: false,
        graph,
        outputs,
    }
}

/// How many operations of each kind a program evaluates.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OperationCounts {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Negations.
    pub neg: usize,
    /// Arguments whose sine or cosine is taken (one `sin_cos` each).
    pub sin_cos: usize,
}

impl Unrolled {
    /// The number of inputs: n per input array.
    pub fn n_inputs(&self) -> usize {
        self.algorithm.inputs().len() * self.dof
    }

    /// The number of outputs (with the Jacobian's n_outputs × n_inputs entries, by
    /// rows, after the values, if it has one).
    pub fn n_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// The trace.
    pub fn graph(&self) -> &Graph {
        &self.graph
    }

    /// The outputs' values in the trace.
    pub fn outputs(&self) -> &[Value] {
        &self.outputs
    }

    /// The outputs at `x` (the input arrays joined), evaluated node by node.
    ///
    /// # Panics
    /// If `x` does not have [`Unrolled::n_inputs`] entries (programmer misuse).
    pub fn eval(&self, x: &[f64]) -> Vec<f64> {
        assert_eq!(x.len(), self.n_inputs(), "inputs of the unrolled program");
        self.graph.eval(&self.outputs, x)
    }

    /// The program as a tape (inputs and outputs as [`Unrolled::eval`]).
    pub fn tape(&self) -> Tape {
        tape::tape(&self.graph, &self.outputs, self.n_inputs())
    }

    /// The program computing the outputs and then their Jacobian with respect to all
    /// inputs, ∂outᵢ/∂xⱼ at output `n_out + i · n_inputs + j`.
    pub fn with_jacobian(&self) -> Unrolled {
        if self.with_jacobian {
            return self.clone();
        }
        let graph = self.graph.clone();
        let jac = forward_mode::jacobian(&graph, &self.outputs, self.n_inputs());
        let mut outputs = self.outputs.clone();
        outputs.extend(jac.into_iter().flatten());
        Unrolled {
            algorithm: self.algorithm,
            dof: self.dof,
            with_jacobian: true,
            graph,
            outputs,
        }
    }

    /// The operations the outputs need (each shared node once).
    pub fn operation_counts(&self) -> OperationCounts {
        let live = self.graph.reachable(&self.outputs);
        let mut c = OperationCounts::default();
        let mut trig: Vec<Value> = Vec::new();
        for (k, op) in self.graph.nodes().iter().enumerate() {
            if !live[k] {
                continue;
            }
            match *op {
                Op::Input(_) => {}
                Op::Add(..) | Op::Sub(..) => c.add += 1,
                Op::Mul(..) => c.mul += 1,
                Op::Div(..) => c.div += 1,
                Op::Neg(_) => c.neg += 1,
                Op::Sin(a) | Op::Cos(a) => {
                    if !trig.contains(&a) {
                        trig.push(a);
                    }
                }
            }
        }
        c.sin_cos = trig.len();
        c
    }
}
