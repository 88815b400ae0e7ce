//! Which vehicle a kinematic model is, decided from its symbolic G(q), never from names.
//!
//! The planners of this module work in canonical coordinates and inputs:
//! - the unicycle, q_c = (x, y, θ), w = (v, ω):
//!   G_c = [[cos θ, 0], [sin θ, 0], [0, 1]];
//! - the rear-wheel-drive car, q_c = (x, y, θ, φ), w = (v, ω):
//!   G_c = [[cos θ, 0], [sin θ, 0], [tan φ / ℓ, 0], [0, 1]];
//! - the front-wheel-drive car, likewise with
//!   G_c = [[cos θ cos φ, 0], [sin θ cos φ, 0], [sin φ / ℓ, 0], [0, 1]].
//!
//! A model with coordinates q (n of them), two inputs v and G(q) (n × 2) **is** one of
//! these when there are
//! - an assignment σ of its coordinates to the canonical ones (q_σ(x) plays x, …), and
//! - a constant invertible 2 × 2 matrix T (entries free of the coordinates, made of
//!   the model's parameters and numbers) and, for a car, a wheelbase expression ℓ
//!   (free of the coordinates),
//!
//! such that row σ(k) of G(q) is identically row k of G_c(q_σ)·T. Then
//! q̇ = G(q)v is q̇_c = G_c(q_c)w with w = T v: a canonical plan w(t) is driven by the
//! model as v(t) = T⁻¹w(t). T covers a renaming and reordering of the inputs, a
//! constant scaling of each (inputs scaled by 2: T = 2I), and any constant
//! invertible change of inputs (a differential drive's wheel speeds:
//! T = [[r/2, r/2], [r/b, −r/b]]). Names of coordinates, inputs and parameters play no
//! part; a coordinate's sign or scale may not change (a heading measured clockwise is
//! not the unicycle's).
//!
//! How T and ℓ are found, for each structure of the right size and each of the n!
//! assignments σ: the row of the last canonical coordinate (θ of the unicycle, φ of a
//! car) is T's second row; cos θ·G_x + sin θ·G_y is T's first row (divided by cos φ
//! for front-wheel drive); ℓ = tan φ·T₁ⱼ / G_θⱼ (sin φ for front-wheel drive) for a
//! column j where both are nonzero. Each is brought to the normal form and must be
//! free of the coordinates; then every entry of G(q) is checked against G_c(q_σ)·T by
//! [`kinodyn_sym::equivalent`], and det T must not vanish identically. The candidates
//! may come from any route: the identity check alone decides, so a model is matched
//! only when its G is the canonical one exactly.
//!
//! ```
//! use kinodyn::model::Model;
//! use kinodyn::plan::{VehicleMatch, VehicleStructure};
//! let m = Model::from_str(r#"
//! format = 1
//! name = "robot"
//! [coordinates]
//! yaw = { kind = "angle" }
//! px = {}
//! py = {}
//! [kinematics]
//! inputs = ["speed", "turn"]
//! G = [[0, "2"], ["2*cos(yaw)", 0], ["2*sin(yaw)", 0]]
//! "#, "robot.toml").unwrap();
//! let found = VehicleMatch::of_kinematics(&m).unwrap();
//! assert_eq!(found.structure, VehicleStructure::Unicycle);
//! assert_eq!(found.coordinates, [1, 2, 0]); // x = px, y = py, θ = yaw
//! assert_eq!(found.input_map[0][0].to_string(), "2"); // T = 2I
//! assert_eq!(found.input_map[0][1].to_string(), "0");
//! ```

use super::car_plan::CarDrive;
use crate::model::Model;
use kinodyn_sym::normal::is_zero;
use kinodyn_sym::{Expr, Symbol, equivalent, normal};

/// The vehicles the planners steer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VehicleStructure {
    /// (x, y, θ), q̇ = (cos θ v, sin θ v, ω).
    Unicycle,
    /// (x, y, θ, φ), the kinematic car of the given drive.
    Car(CarDrive),
}

impl VehicleStructure {
    /// Every structure, in the order they are tried.
    pub const ALL: [VehicleStructure; 3] = [
        VehicleStructure::Unicycle,
        VehicleStructure::Car(CarDrive::Rear),
        VehicleStructure::Car(CarDrive::Front),
    ];

    /// The structure's name for a person.
    pub fn name(self) -> &'static str {
        match self {
            VehicleStructure::Unicycle => "unicycle",
            VehicleStructure::Car(CarDrive::Rear) => "rear-wheel-drive car",
            VehicleStructure::Car(CarDrive::Front) => "front-wheel-drive car",
        }
    }

    /// The structure as a key of JSON output: `unicycle`, `car_rear_drive`,
    /// `car_front_drive`.
    pub fn key(self) -> &'static str {
        match self {
            VehicleStructure::Unicycle => "unicycle",
            VehicleStructure::Car(CarDrive::Rear) => "car_rear_drive",
            VehicleStructure::Car(CarDrive::Front) => "car_front_drive",
        }
    }

    /// The canonical coordinates' names: x, y, theta (and phi for a car).
    pub fn coordinate_names(self) -> &'static [&'static str] {
        match self {
            VehicleStructure::Unicycle => &["x", "y", "theta"],
            VehicleStructure::Car(_) => &["x", "y", "theta", "phi"],
        }
    }

    /// The number of coordinates n: 3 or 4.
    pub fn dimension(self) -> usize {
        self.coordinate_names().len()
    }

    /// The canonical drive column (G_c's first column) in the heading `theta`, the
    /// steering angle `phi` (a car) and the wheelbase `wheelbase` (a car).
    fn drive_column(self, theta: &Expr, phi: &Expr, wheelbase: &Expr) -> Vec<Expr> {
        match self {
            VehicleStructure::Unicycle => vec![theta.cos(), theta.sin(), Expr::zero()],
            VehicleStructure::Car(CarDrive::Rear) => vec![
                theta.cos(),
                theta.sin(),
                phi.tan() / wheelbase,
                Expr::zero(),
            ],
            VehicleStructure::Car(CarDrive::Front) => vec![
                theta.cos() * phi.cos(),
                theta.sin() * phi.cos(),
                phi.sin() / wheelbase,
                Expr::zero(),
            ],
        }
    }
}

/// A model's kinematics recognised as a vehicle: G(q) = G_c(q_σ)·T.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleMatch {
    /// Which vehicle.
    pub structure: VehicleStructure,
    /// σ: the index of the model's coordinate that plays each canonical coordinate
    /// (x, y, θ, then φ for a car).
    pub coordinates: Vec<usize>,
    /// T (2 × 2, in the model's parameters): the canonical inputs are w = T v, v the
    /// model's inputs. Row 1 gives the drive velocity v (m/s), row 2 the turning rate
    /// (unicycle) or steering rate (car) ω (rad/s).
    pub input_map: [[Expr; 2]; 2],
    /// The car's wheelbase ℓ (m), in the model's parameters; `None` for the unicycle.
    pub wheelbase: Option<Expr>,
}

impl VehicleMatch {
    /// The vehicle whose G(q) is the model's ([`kinematics`](fn@crate::derive::kinematics): the
    /// file's `[kinematics] G`, or G derived from its constraints), if it is one.
    pub fn of_kinematics(model: &Model) -> Option<VehicleMatch> {
        let k = crate::derive::kinematics(model).ok()?;
        match_vehicle(&k.g, &model.coordinate_symbols(), &parameter_symbols(model))
    }

    /// The vehicle whose G(q) is the model's input matrix B(q) (a dynamic model's
    /// generalized forces per input), if it is one: the inputs push along the heading
    /// and turn it, as a unicycle's velocities do (a boat's thrusters).
    pub fn of_input_matrix(model: &Model) -> Option<VehicleMatch> {
        let b = model.input_matrix()?;
        match_vehicle(b, &model.coordinate_symbols(), &parameter_symbols(model))
    }
}

/// The symbols of the model's parameters.
fn parameter_symbols(model: &Model) -> Vec<Symbol> {
    model.parameters().iter().map(|p| p.symbol).collect()
}

/// The vehicle that q̇ = G(q)v is, for G (n × 2) in the coordinates `q`, with the
/// symbols `parameters` standing for constants; `None` when it is none of
/// [`VehicleStructure::ALL`] under any assignment of the coordinates and constant
/// invertible change of inputs (the module's rule).
///
/// ```
/// use kinodyn::plan::{match_vehicle, CarDrive, VehicleStructure};
/// use kinodyn_sym::{parse, Symbol};
/// let p = |s| parse(s).unwrap();
/// // A rear-wheel-drive car (a, b, h, d) with wheelbase `wb`, inputs scaled by 3.
/// let g = vec![
///     vec![p("0"), p("3")],
///     vec![p("3*cos(h)"), p("0")],
///     vec![p("3*sin(h)"), p("0")],
///     vec![p("3*tan(d)/wb"), p("0")],
/// ];
/// let q = ["d", "a", "b", "h"].map(Symbol::new);
/// let found = match_vehicle(&g, &q, &[Symbol::new("wb")]).unwrap();
/// assert_eq!(found.structure, VehicleStructure::Car(CarDrive::Rear));
/// assert_eq!(found.coordinates, [1, 2, 3, 0]);
/// assert_eq!(found.wheelbase.unwrap().to_string(), "wb");
/// // The same G with a heading-dependent steering rate is no vehicle.
/// let mut bad = g.clone();
/// bad[0][1] = p("3*cos(h)");
/// assert!(match_vehicle(&bad, &q, &[Symbol::new("wb")]).is_none());
/// ```
pub fn match_vehicle(g: &[Vec<Expr>], q: &[Symbol], parameters: &[Symbol]) -> Option<VehicleMatch> {
    let n = q.len();
    if g.len() != n || g.iter().any(|row| row.len() != 2) {
        return None;
    }
    let g: Vec<Vec<Expr>> = g
        .iter()
        .map(|row| row.iter().map(normal).collect())
        .collect();
    VehicleStructure::ALL
        .into_iter()
        .filter(|s| s.dimension() == n)
        .find_map(|s| {
            assignments(n)
                .into_iter()
                .find_map(|sigma| try_assignment(s, &g, q, parameters, &sigma))
        })
}

/// Every assignment of n coordinates (all n! orders, the identity first).
fn assignments(n: usize) -> Vec<Vec<usize>> {
    if n == 0 {
        return vec![Vec::new()];
    }
    let mut out = Vec::new();
    for rest in assignments(n - 1) {
        for at in (0..n).rev() {
            let mut a = rest.clone();
            a.insert(at, n - 1);
            out.push(a);
        }
    }
    out
}

/// The match of `g` (entries in normal form) as `structure` with coordinate k
/// played by q_{sigma\[k\]}, if it holds.
fn try_assignment(
    structure: VehicleStructure,
    g: &[Vec<Expr>],
    q: &[Symbol],
    parameters: &[Symbol],
    sigma: &[usize],
) -> Option<VehicleMatch> {
    let n = sigma.len();
    let row = |k: usize| &g[sigma[k]];
    let constant = |e: &Expr| -> Option<Expr> {
        let e = normal(e);
        e.symbols()
            .iter()
            .all(|s| parameters.contains(s))
            .then_some(e)
    };
    let theta = Expr::symbol(q[sigma[2]]);
    let phi = if n == 4 {
        Expr::symbol(q[sigma[3]])
    } else {
        Expr::zero()
    };
    // T's second row: the row of the last canonical coordinate (θ̇ = ω or φ̇ = ω).
    let t2 = [constant(&row(n - 1)[0])?, constant(&row(n - 1)[1])?];
    // T's first row: cos θ ẋ + sin θ ẏ = v (times cos φ for front-wheel drive).
    let along = |j: usize| {
        let e = theta.cos() * &row(0)[j] + theta.sin() * &row(1)[j];
        match structure {
            VehicleStructure::Car(CarDrive::Front) => e / phi.cos(),
            _ => e,
        }
    };
    let t1 = [constant(&along(0))?, constant(&along(1))?];
    if is_zero(&(&t1[0] * &t2[1] - &t1[1] * &t2[0])) {
        return None;
    }
    // ℓ from θ̇ = tan φ / ℓ · v (sin φ / ℓ · v for front-wheel drive).
    let wheelbase = match structure {
        VehicleStructure::Unicycle => None,
        VehicleStructure::Car(drive) => {
            let turn = match drive {
                CarDrive::Rear => phi.tan(),
                CarDrive::Front => phi.sin(),
            };
            let j = (0..2).find(|&j| !is_zero(&t1[j]) && !is_zero(&row(2)[j]))?;
            Some(constant(&(turn * &t1[j] / &row(2)[j]))?)
        }
    };
    let drive = structure.drive_column(&theta, &phi, wheelbase.as_ref().unwrap_or(&Expr::one()));
    let holds = (0..n).all(|k| {
        (0..2).all(|j| {
            let mut expected = &drive[k] * &t1[j];
            if k == n - 1 {
                expected = expected + &t2[j];
            }
            equivalent(&row(k)[j], &expected)
        })
    });
    holds.then(|| VehicleMatch {
        structure,
        coordinates: sigma.to_vec(),
        input_map: [t1, t2],
        wheelbase,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_order_of_n_coordinates_once() {
        for n in 0..5 {
            let mut a = assignments(n);
            let count = a.len();
            a.sort();
            a.dedup();
            assert_eq!(a.len(), count);
            assert_eq!(count, (1..=n).product::<usize>());
            assert!(a.iter().all(|s| {
                let mut s = s.clone();
                s.sort();
                s == (0..n).collect::<Vec<_>>()
            }));
        }
        assert_eq!(assignments(3)[0], [0, 1, 2]);
    }
}
