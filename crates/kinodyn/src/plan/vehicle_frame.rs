//! A matched vehicle at the model's parameter values: the map between the planners'
//! canonical pose and inputs and the model's coordinates and inputs.
//!
//! With the match of [`vehicle_match`](mod@super::vehicle_match), q_σ(k) is the
//! canonical coordinate k and G(q) = G_c(q_σ)·T, so the model's q̇ = G(q)v is the
//! canonical q̇_c = G_c(q_c)w for w = T v. A canonical plan w(t) (v in m/s, ω in
//! rad/s) is therefore driven by the model as v(t) = T⁻¹w(t), and it moves the model's
//! coordinates exactly as it moves the canonical ones. The planners' bounds (v_max,
//! ω_max) are bounds on w, the vehicle's own speed and turning or steering rate,
//! whatever units the model's inputs have.

use super::segment::{Plan, Segment, SegmentInputs};
use super::vehicle_match::{VehicleMatch, VehicleStructure};
use super::{PlanError, Pose, check_positive};
use kinodyn_sym::{Bindings, eval};

/// A [`VehicleMatch`] with its parameters bound to numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleFrame {
    /// Which vehicle.
    pub structure: VehicleStructure,
    /// σ: the model's coordinate playing x, y, θ (and φ).
    pub coordinates: Vec<usize>,
    /// T: canonical inputs w = T v.
    pub input_map: [[f64; 2]; 2],
    /// T⁻¹: model inputs v = T⁻¹ w.
    pub inverse: [[f64; 2]; 2],
    /// The car's wheelbase ℓ (m), finite and > 0; `None` for the unicycle.
    pub wheelbase: Option<f64>,
}

impl VehicleMatch {
    /// The match at the parameter values `values`.
    ///
    /// Fails when a symbol of T or ℓ has no value, when T is singular there
    /// (|det T| ≤ 10⁻¹² · max|Tᵢⱼ|², or not finite), or when ℓ is not finite and > 0.
    pub fn bind<B: Bindings + ?Sized>(&self, values: &B) -> Result<VehicleFrame, PlanError> {
        let value =
            |e: &kinodyn_sym::Expr| eval(e, values).map_err(|u| PlanError::Unbound { symbol: u.0 });
        let mut t = [[0.0; 2]; 2];
        for (i, row) in self.input_map.iter().enumerate() {
            for (j, e) in row.iter().enumerate() {
                t[i][j] = value(e)?;
            }
        }
        let det = t[0][0] * t[1][1] - t[0][1] * t[1][0];
        let size = t.iter().flatten().fold(0.0_f64, |a, x| a.max(x.abs()));
        if !(det.is_finite() && det.abs() > 1e-12 * size * size) {
            return Err(PlanError::SingularInputMap { determinant: det });
        }
        let inverse = [
            [t[1][1] / det, -t[0][1] / det],
            [-t[1][0] / det, t[0][0] / det],
        ];
        let wheelbase = match &self.wheelbase {
            Some(e) => {
                let l = value(e)?;
                check_positive(l, "wheelbase")?;
                Some(l)
            }
            None => None,
        };
        Ok(VehicleFrame {
            structure: self.structure,
            coordinates: self.coordinates.clone(),
            input_map: t,
            inverse,
            wheelbase,
        })
    }
}

impl VehicleFrame {
    /// The model's state q for the canonical pose and steering angle φ (ignored for
    /// the unicycle).
    pub fn model_state(&self, pose: &Pose, phi: f64) -> Vec<f64> {
        let canonical = [pose[0], pose[1], pose[2], phi];
        let mut q = vec![0.0; self.coordinates.len()];
        for (k, &i) in self.coordinates.iter().enumerate() {
            q[i] = canonical[k];
        }
        q
    }

    /// The canonical pose [x, y, θ] of the model's state q, and φ for a car.
    pub fn pose(&self, q: &[f64]) -> (Pose, Option<f64>) {
        let c = |k: usize| q[self.coordinates[k]];
        let phi = (self.coordinates.len() > 3).then(|| c(3));
        ([c(0), c(1), c(2)], phi)
    }

    /// The canonical plan as the model's inputs, v = T⁻¹w segment by segment: numbers
    /// multiplied out, expressions as `(c₁)*(w₁) + (c₂)*(w₂)` (zero terms left out, a
    /// plan unchanged where T = I).
    pub fn model_plan(&self, plan: &Plan) -> Plan {
        let a = self.inverse;
        let identity = a == [[1.0, 0.0], [0.0, 1.0]];
        let segments = plan
            .segments
            .iter()
            .map(|seg| {
                let inputs = match &seg.inputs {
                    _ if identity => seg.inputs.clone(),
                    SegmentInputs::Constant(w) if w.len() == 2 => SegmentInputs::Constant(
                        a.iter().map(|r| r[0] * w[0] + r[1] * w[1]).collect(),
                    ),
                    SegmentInputs::Expressions(w) if w.len() == 2 => {
                        SegmentInputs::Expressions(a.iter().map(|r| combination(r, w)).collect())
                    }
                    other => other.clone(),
                };
                Segment {
                    inputs,
                    duration: seg.duration,
                }
            })
            .collect();
        Plan { segments }
    }
}

/// c₁ (w₁) + c₂ (w₂) as an expression, its zero terms left out.
fn combination(c: &[f64; 2], w: &[String]) -> String {
    let terms: Vec<String> = c
        .iter()
        .zip(w)
        .filter(|(c, _)| **c != 0.0)
        .map(|(c, w)| {
            if *c == 1.0 {
                format!("({w})")
            } else {
                let c = crate::shortest::shortest(&mut ryu::Buffer::new(), *c).to_string();
                format!("({c})*({w})")
            }
        })
        .collect();
    if terms.is_empty() {
        "0".to_string()
    } else {
        terms.join(" + ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::CarDrive;

    fn frame() -> VehicleFrame {
        VehicleFrame {
            structure: VehicleStructure::Car(CarDrive::Rear),
            coordinates: vec![2, 0, 3, 1],
            input_map: [[2.0, 0.0], [0.0, 4.0]],
            inverse: [[0.5, 0.0], [0.0, 0.25]],
            wheelbase: Some(2.0),
        }
    }

    #[test]
    fn the_state_and_the_pose_are_inverse_maps() {
        let f = frame();
        let q = f.model_state(&[1.0, 2.0, 3.0], 0.5);
        assert_eq!(q, [2.0, 0.5, 1.0, 3.0]);
        assert_eq!(f.pose(&q), ([1.0, 2.0, 3.0], Some(0.5)));
    }

    #[test]
    fn model_inputs_are_the_inverse_map_of_the_canonical() {
        let f = frame();
        let plan = Plan {
            segments: vec![
                Segment::constant(vec![1.0, -2.0], 1.5),
                Segment::expressions(vec!["sin(t)".into(), "(1)".into()], 2.0),
            ],
        };
        let m = f.model_plan(&plan);
        assert_eq!(
            m.segments[0].inputs,
            SegmentInputs::Constant(vec![0.5, -0.5])
        );
        assert_eq!(
            m.segments[1].inputs,
            SegmentInputs::Expressions(vec!["(0.5)*(sin(t))".into(), "(0.25)*((1))".into()])
        );
        assert_eq!(m.segments[1].duration, 2.0);
        assert_eq!(combination(&[0.0, 0.0], &["a".into(), "b".into()]), "0");
        assert_eq!(
            combination(&[1.0, -1.0], &["a".into(), "b".into()]),
            "(a) + (-1)*(b)"
        );
    }
}
