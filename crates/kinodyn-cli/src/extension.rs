//! The report of the dynamic extension of a kinematic model (`extension = "dynamic"`):
//! state x = (q, v), inputs the pseudo-accelerations a = v̇ (`<v>_dot`), and
//! ẋ = f(x) + g(x)a with f = (G(q)v, 0), g = (0, I): `G`, `A` (where the file has
//! constraints), `f`, `g`, `xdot` and, on request, ∂ẋ/∂x and ∂ẋ/∂a.

use crate::report::{Entry, Key, Report, Value};
use kinodyn::dynamic_extension::{NotAnExtension, extended_control_system};
use kinodyn::model::Model;
use kinodyn_sym::{Expr, jacobian, normal};

/// The symbolic report of the dynamic extension `model`.
pub fn report(model: &Model, jacobians: bool) -> Result<Report<Expr>, NotAnExtension> {
    let s = extended_control_system(model)?;
    let names = |v: &[kinodyn_sym::Symbol]| v.iter().map(|s| s.to_string()).collect();
    let mut r = Report::new(
        model.name(),
        model.kind().as_str(),
        names(&s.state),
        names(&s.inputs),
    );
    if let Some(g) = model.kinematics_g() {
        r.insert(Entry {
            key: Key::Kinematics,
            value: Value::Matrix(g.to_vec()),
        });
    }
    let n = model.coordinates().len();
    if !model.pfaffian().is_empty() {
        r.insert(Entry {
            key: Key::Pfaffian,
            value: Value::Matrix(
                (0..n)
                    .map(|i| model.pfaffian().iter().map(|row| row[i].clone()).collect())
                    .collect(),
            ),
        });
    }
    let xdot = s.rhs();
    if jacobians {
        let (dfdx, dfdu) = (jacobian(&xdot, &s.state), jacobian(&xdot, &s.inputs));
        let normalised = |m: Vec<Vec<Expr>>| {
            Value::Matrix(
                m.into_iter()
                    .map(|row| row.iter().map(normal).collect())
                    .collect(),
            )
        };
        r.insert(Entry {
            key: Key::StateJacobian,
            value: normalised(dfdx),
        });
        r.insert(Entry {
            key: Key::InputJacobian,
            value: normalised(dfdu),
        });
    }
    r.insert(Entry {
        key: Key::Drift,
        value: Value::Vector(s.f.clone()),
    });
    r.insert(Entry {
        key: Key::InputFields,
        value: Value::Matrix(s.g.clone()),
    });
    r.insert(Entry {
        key: Key::StateDerivative,
        value: Value::Vector(xdot),
    });
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinodyn_sym::eval;

    #[test]
    fn the_car_s_extension_is_g_v_then_the_accelerations() {
        let car = Model::load("car_rwd")
            .unwrap()
            .with_variant("dynamic")
            .unwrap();
        let r = report(&car, true).unwrap();
        assert_eq!(r.state, ["x", "y", "theta", "phi", "v", "omega"]);
        assert_eq!(r.inputs, ["v_dot", "omega_dot"]);
        let xdot = r
            .entries()
            .iter()
            .find(|e| e.key == Key::StateDerivative)
            .unwrap();
        let Value::Vector(xdot) = &xdot.value else {
            panic!("xdot is a vector")
        };
        let (theta, phi, v, w, a1, a2) = (0.4, 0.2, 1.5, -0.3, 0.7, -0.9);
        let at = [
            ("theta", theta),
            ("phi", phi),
            ("v", v),
            ("omega", w),
            ("v_dot", a1),
            ("omega_dot", a2),
            ("l", 2.5),
        ];
        let want = [
            v * f64::cos(theta),
            v * f64::sin(theta),
            v * f64::tan(phi) / 2.5,
            w,
            a1,
            a2,
        ];
        for (e, w) in xdot.iter().zip(want) {
            assert!((eval(e, &at).unwrap() - w).abs() < 1e-14, "{e}");
        }
    }
}
