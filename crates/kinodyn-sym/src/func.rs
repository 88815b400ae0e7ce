//! The functions of the expression language: names, arities, numeric values.

/// A function of the expression language.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func {
    /// sin x
    Sin,
    /// cos x
    Cos,
    /// tan x
    Tan,
    /// exp x
    Exp,
    /// natural logarithm
    Ln,
    /// square root
    Sqrt,
    /// |x|
    Abs,
    /// sign x ∈ {−1, 0, 1}
    Sign,
    /// atan2(y, x)
    Atan2,
    /// tanh x
    Tanh,
    /// asin x
    Asin,
    /// acos x
    Acos,
}

impl Func {
    /// All functions, for lookup by name.
    pub const ALL: [Func; 12] = [
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Exp,
        Func::Ln,
        Func::Sqrt,
        Func::Abs,
        Func::Sign,
        Func::Atan2,
        Func::Tanh,
        Func::Asin,
        Func::Acos,
    ];

    /// The name in the expression language.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Sqrt => "sqrt",
            Func::Abs => "abs",
            Func::Sign => "sign",
            Func::Atan2 => "atan2",
            Func::Tanh => "tanh",
            Func::Asin => "asin",
            Func::Acos => "acos",
        }
    }

    /// Number of arguments.
    pub fn arity(self) -> usize {
        if self == Func::Atan2 { 2 } else { 1 }
    }

    /// The function with this name (`log` is accepted for `ln`).
    pub fn from_name(name: &str) -> Option<Func> {
        if name == "log" {
            return Some(Func::Ln);
        }
        Func::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Numeric value at `args` (of length [`Func::arity`]).
    pub fn apply(self, args: &[f64]) -> f64 {
        let x = args[0];
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Sqrt => x.sqrt(),
            Func::Abs => x.abs(),
            Func::Sign => {
                if x > 0.0 {
                    1.0
                } else if x < 0.0 {
                    -1.0
                } else if x == 0.0 {
                    0.0
                } else {
                    f64::NAN
                }
            }
            Func::Atan2 => x.atan2(args[1]),
            Func::Tanh => x.tanh(),
            Func::Asin => x.asin(),
            Func::Acos => x.acos(),
        }
    }
}
