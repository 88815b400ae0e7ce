//! The vehicle drawn along a model's trajectory, chosen by the structure of its G(q),
//! never by names.
//!
//! A model whose q̇ = G(q)v is a unicycle's or a car's under the rule of
//! [`crate::plan::vehicle_match`] (for a dynamic model without a G, whose input matrix
//! B(q) has that structure: inputs that push along the heading and turn it) has its
//! path drawn in the plane of the coordinates that play x and y, headed by the one
//! that plays θ: a car to scale of its wheelbase ℓ at the parameters' values, its front
//! wheels at the coordinate that plays φ, or an arrow for the unicycle (and for a car
//! whose ℓ is not finite and > 0 there). The configuration space shows (x, y, θ). A
//! model of any other structure gets its time series alone.

use super::{TrajectoryOptions, Vehicle};
use crate::model::Model;
use crate::plan::{VehicleMatch, VehicleStructure};

/// The pictures of `model`'s trajectories (columns named by its coordinates): the
/// path, the vehicle and the configuration space where its structure is a vehicle's,
/// the time series alone otherwise. Title, goal and series are left at their
/// defaults.
///
/// ```
/// use kinodyn::model::Model;
/// use kinodyn::plot::{model_trajectory_options, Vehicle};
/// let car = model_trajectory_options(&Model::load("car_rwd").unwrap());
/// assert_eq!(car.vehicle, Some(Vehicle::Car { wheelbase: 2.5 }));
/// assert_eq!(car.phi.as_deref(), Some("phi"));
/// let arm = model_trajectory_options(&Model::load("planar_2link").unwrap());
/// assert_eq!((arm.xy, arm.vehicle), (None, None));
/// ```
pub fn model_trajectory_options(model: &Model) -> TrajectoryOptions {
    let mut opts = TrajectoryOptions {
        given_columns_only: true,
        ..Default::default()
    };
    let Some(found) =
        VehicleMatch::of_kinematics(model).or_else(|| VehicleMatch::of_input_matrix(model))
    else {
        return opts;
    };
    let name = |k: usize| model.coordinates()[found.coordinates[k]].name.clone();
    opts.xy = Some([name(0), name(1)]);
    opts.config = Some([name(0), name(1), name(2)]);
    let wheelbase = match found.structure {
        VehicleStructure::Unicycle => None,
        VehicleStructure::Car(_) => found
            .bind(&model.parameter_values())
            .ok()
            .and_then(|frame| frame.wheelbase),
    };
    opts.vehicle = Some(match wheelbase {
        Some(wheelbase) => {
            opts.phi = Some(name(3));
            Vehicle::Car { wheelbase }
        }
        None => Vehicle::Arrow,
    });
    opts
}
