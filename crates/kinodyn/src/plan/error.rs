//! Why a plan could not be made or integrated.

/// A bad request to a planner or to the integrator of plans.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// A pose with a coordinate that is NaN or infinite.
    #[error("the {which} pose has a coordinate that is not a finite number")]
    NonFinitePose {
        /// "start" or "goal".
        which: &'static str,
    },
    /// A bound or parameter out of its range.
    #[error("`{name}` = {value} must be {requirement}")]
    Parameter {
        /// The parameter's name (v_max, omega_max, wheelbase, phi_max, …).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        requirement: &'static str,
    },
    /// A start state with the wrong number of coordinates for the kinematics.
    #[error("the start state has {found} coordinates, the kinematics has {expected}")]
    StateSize {
        /// The kinematics' n.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A segment with the wrong number of inputs for the kinematics.
    #[error("segment {segment} has {found} inputs, the kinematics has {expected}")]
    InputCount {
        /// Index (0-based) of the segment.
        segment: usize,
        /// The kinematics' m.
        expected: usize,
        /// The number given.
        found: usize,
    },
    /// A segment whose duration is negative or not finite.
    #[error("segment {segment} has duration {duration}; it must be finite and ≥ 0")]
    Duration {
        /// Index (0-based) of the segment.
        segment: usize,
        /// The duration given.
        duration: f64,
    },
    /// An input expression that does not parse.
    #[error("segment {segment}, input {input}: {source}")]
    Expression {
        /// Index (0-based) of the segment.
        segment: usize,
        /// Index (0-based) of the input.
        input: usize,
        /// The parser's error, with its column.
        source: kinodyn_sym::ParseError,
    },
    /// An input expression with a symbol other than the segment time `t`.
    #[error("segment {segment}: symbol `{symbol}` in input {input}; only `t` may appear")]
    Symbol {
        /// Index (0-based) of the segment.
        segment: usize,
        /// Index (0-based) of the input.
        input: usize,
        /// The offending symbol.
        symbol: String,
    },
    /// A pose where the chart to chained form is singular.
    #[error(
        "chained form of the car is singular at θ = ±π/2: the {which} heading θ = {theta} \
         (wrapped) must satisfy |θ| < π/2"
    )]
    ChainedFormSingular {
        /// "start" or "goal".
        which: &'static str,
        /// The heading, wrapped to (−π, π].
        theta: f64,
    },
    /// No candidate of a planner reached the goal (a numerical failure: the theory
    /// guarantees a path).
    #[error("the {method} planner found no path reaching the goal")]
    NoPath {
        /// The planner.
        method: &'static str,
    },
    /// The simulation of a plan could not start (its options or sizes).
    #[error("simulating the plan: {0}")]
    Simulation(crate::sim::SimError),
    /// A symbol of a matched vehicle's input map or wheelbase without a value.
    #[error("the parameter `{symbol}` has no value")]
    Unbound {
        /// The symbol's name.
        symbol: String,
    },
    /// A matched vehicle whose input map T (canonical inputs w = T v) is singular at
    /// the parameters' values: the model's inputs do not reach every canonical input.
    #[error(
        "the map from the model's inputs to the vehicle's (w = T v) has det T = {determinant} \
         at the parameters' values: it is not invertible"
    )]
    SingularInputMap {
        /// det T.
        determinant: f64,
    },
    /// A plan whose steering angle exceeds φ_max however it is split.
    #[error(
        "the sinusoids swing the steering angle to |φ| = {peak} > φ_max = {phi_max} even in \
         {pieces} pieces"
    )]
    SteeringBound {
        /// The largest |φ| of the last try (rad).
        peak: f64,
        /// φ_max (rad).
        phi_max: f64,
        /// The pieces of the last try.
        pieces: usize,
    },
}
