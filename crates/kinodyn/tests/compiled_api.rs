//! The one constructor `kinodyn::compiled::system` (and `family`), through the
//! library alone: every built-in model and variant in every form it takes builds and
//! simulates to a finite state; a conservative dynamic model keeps its energy T + V;
//! a batch of parameter draws equals the same runs built one by one, bit for bit,
//! and each member equals the system compiled from the model at its draw.

use kinodyn::compiled::{self, Baumgarte, CompiledSystem, CompiledSystemError, Form, SystemSpec};
use kinodyn::constrained_dynamics::ConstrainedDynamicsError;
use kinodyn::model::{Model, ModelKind, builtin};
use kinodyn::sim::batch::{self, BatchSpec, Nominal, Vary};
use kinodyn::sim::{Dopri5Options, Input, Method, Options, Status, System, Trajectory, simulate};
use std::sync::Mutex;

fn tight(rtol: f64) -> Method {
    Method::Dopri5(Dopri5Options {
        rtol,
        atol: rtol,
        ..Default::default()
    })
}

/// Every built-in model, each of its variants, and every test model of
/// `tests/data/models` and `tests/data/constrained`.
fn all_models() -> Vec<Model> {
    let mut models = Vec::new();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");
    let mut files: Vec<String> = ["models", "constrained"]
        .iter()
        .flat_map(|sub| std::fs::read_dir(format!("{dir}/{sub}")).unwrap())
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "toml"))
        .map(|path| path.to_str().unwrap().to_string())
        .collect();
    files.sort();
    assert!(files.len() >= 6, "the test models: {files:?}");
    let names = builtin::list()
        .into_iter()
        .map(|(name, _)| name.to_string());
    for name in names.chain(files) {
        let model = Model::load(&name).unwrap();
        for (variant, _) in model.variants() {
            models.push(model.with_variant(variant).unwrap());
        }
        models.push(model);
    }
    models
}

/// The forms a model of its kind takes.
fn forms(model: &Model) -> Vec<Form> {
    let own = Form::of(model);
    if own.is_constrained() {
        vec![
            Form::Reduced,
            Form::Multipliers {
                baumgarte: Baumgarte::default(),
            },
            Form::PseudoAccelerations,
        ]
    } else {
        vec![own]
    }
}

fn label(model: &Model, form: Form) -> String {
    format!("{} {:?} in {form}", model.name(), model.variant())
}

#[test]
fn every_model_builds_and_runs_in_every_form_it_takes() {
    let mut runs = 0;
    for model in all_models() {
        for form in forms(&model) {
            let what = label(&model, form);
            let system = match compiled::system(&model, &SystemSpec::in_form(form)) {
                Ok(s) => s,
                // B = GᵀS not invertible: the pseudo-accelerations cannot be realised,
                // an outcome of the model, reported as such.
                Err(CompiledSystemError::Constrained(
                    ConstrainedDynamicsError::InputsNotInvertible { .. },
                )) if form == Form::PseudoAccelerations => continue,
                Err(e) => panic!("{what}: {e}"),
            };
            let n = system.dim();
            // A generic state: q off every symmetry, small velocities (zero where
            // they must satisfy constraints in the full coordinates).
            let x0: Vec<f64> = (0..n)
                .map(|i| match form {
                    Form::Multipliers { .. } if i >= n / 2 => 0.0,
                    _ => 0.1 + 0.05 * i as f64,
                })
                .collect();
            let u: Vec<f64> = (0..system.n_inputs())
                .map(|j| 0.2 - 0.1 * j as f64)
                .collect();
            let opts = Options::new(0.0, 0.5, tight(1e-8));
            let traj = simulate(&system, &mut Input::constant(&u), &x0, &opts).unwrap();
            assert!(traj.status.is_success(), "{what}: {}", traj.status);
            let (t, x) = traj.last().unwrap();
            assert_eq!(t, 0.5, "{what}");
            assert!(x.iter().all(|v| v.is_finite()), "{what}: {x:?}");
            assert!(
                x.iter().zip(&x0).any(|(a, b)| a != b),
                "{what}: did not move"
            );
            runs += 1;
        }
    }
    // 10 built-ins with 7 variants, 6 test models (the constrained ones in up to 3
    // forms).
    assert!(runs >= 30, "{runs} runs");
}

#[test]
fn a_form_the_model_does_not_take_is_refused_before_any_work() {
    let pendulum = Model::load("pendulum").unwrap();
    for form in [
        Form::Reduced,
        Form::PseudoAccelerations,
        Form::Kinematic,
        Form::DynamicExtension,
    ] {
        let e = compiled::system(&pendulum, &SystemSpec::in_form(form)).unwrap_err();
        assert!(
            matches!(&e, CompiledSystemError::WrongKind(w)
                if w.kind == ModelKind::Dynamic && w.needed == form.model_kinds()),
            "{e}"
        );
        let text = e.to_string();
        assert!(
            text.contains(form.name()) && text.contains("`pendulum` is dynamic"),
            "{text}"
        );
        assert!(
            !text.contains("--"),
            "a library message names no flag: {text}"
        );
        assert!(compiled::family(&pendulum, &SystemSpec::in_form(form)).is_err());
    }
}

/// The energy drift max |E(t) − E(0)| (J) of a run.
fn energy_drift(traj: &Trajectory) -> f64 {
    let e = traj.energy.as_ref().expect("the system records its energy");
    e.iter().fold(0.0f64, |d, v| d.max((v - e[0]).abs()))
}

#[test]
fn a_conservative_model_keeps_its_energy_without_inputs() {
    // No forces, no dissipation: E = T + V is a first integral of u = 0.
    let cases: &[(&str, &[f64])] = &[
        ("pendulum", &[1.0, 0.0]),
        ("planar_2link", &[0.8, -0.4, 0.0, 0.5]),
        ("acrobot", &[0.3, 0.6, 0.2, -0.1]),
        ("cart_pole", &[0.0, 0.7, 0.3, 0.0]),
        ("unicycle_dynamic", &[0.0, 0.0, 0.3, 1.0, 0.5]),
    ];
    for (name, x0) in cases {
        let model = Model::load(name).unwrap();
        let family = compiled::family(&model, &SystemSpec::default()).unwrap();
        for system in [
            compiled::system(&model, &SystemSpec::default()).unwrap(),
            family.nominal().clone(),
        ] {
            let zero = vec![0.0; system.n_inputs()];
            let opts = Options::new(0.0, 5.0, tight(1e-10));
            let traj = simulate(&system, &mut Input::constant(&zero), x0, &opts).unwrap();
            assert!(traj.status.is_success(), "{name}: {}", traj.status);
            let drift = energy_drift(&traj);
            assert!(drift < 1e-8, "{name}: energy drift {drift:e} J");
            let e0 = traj.energy.as_ref().unwrap()[0];
            assert!(e0.abs() > 1e-3, "{name}: E(0) = {e0}, a run with energy");
        }
    }
}

/// Whether two trajectories are the same bit for bit.
fn same_bits(a: &Trajectory, b: &Trajectory) -> bool {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let rows = |t: &Trajectory| -> Vec<u64> {
        (0..t.t.len())
            .flat_map(|k| bits(t.x.get(k).unwrap()))
            .collect()
    };
    a.status == b.status
        && bits(&a.t) == bits(&b.t)
        && rows(a) == rows(b)
        && a.energy.as_deref().map(bits) == b.energy.as_deref().map(bits)
        && a.constraint_residual.as_deref().map(bits) == b.constraint_residual.as_deref().map(bits)
}

/// The largest difference of the states of two runs sampled at the same times.
fn max_difference(a: &Trajectory, b: &Trajectory) -> f64 {
    assert_eq!(a.t.len(), b.t.len());
    (0..a.t.len())
        .flat_map(|k| {
            let (x, y) = (a.x.get(k).unwrap(), b.x.get(k).unwrap());
            x.iter()
                .zip(y)
                .map(|(p, q)| (p - q).abs())
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_batch_of_parameter_draws_equals_the_runs_built_one_by_one() {
    // (model, variant, form, varied parameter and range, x0, u)
    type Case = (
        &'static str,
        Option<&'static str>,
        Option<Form>,
        (&'static str, f64, f64),
        &'static [f64],
        &'static [f64],
    );
    let cases: &[Case] = &[
        // parameters as tape inputs: q̇ = G(q, p)v
        (
            "car_rwd",
            None,
            None,
            ("l", 1.5, 3.0),
            &[0.0, 0.0, 0.1, 0.2],
            &[1.0, 0.1],
        ),
        // parameters as tape inputs: M q̈ + b = B u
        ("pendulum", None, None, ("l", 0.5, 2.0), &[1.0, 0.0], &[0.0]),
        // parameters as tape inputs: the reduced model and the multiplier form,
        // derived once
        (
            "unicycle_dynamic",
            None,
            None,
            ("J", 0.05, 0.5),
            &[0.0, 0.0, 0.0, 1.0, 0.0],
            &[0.3, 0.2],
        ),
        (
            "unicycle_dynamic",
            None,
            Some(Form::Multipliers {
                baumgarte: Baumgarte::default(),
            }),
            ("m", 0.5, 2.0),
            &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
            &[0.3, 0.2],
        ),
        // parameters as tape inputs: the pseudo-acceleration form and the dynamic
        // extension q̇ = G(q, p)v, v̇ = a
        (
            "unicycle_dynamic",
            None,
            Some(Form::PseudoAccelerations),
            ("m", 0.5, 2.0),
            &[0.0, 0.0, 0.0, 1.0, 0.0],
            &[0.3, 0.2],
        ),
        (
            "car_fwd",
            Some("dynamic"),
            None,
            ("l", 1.5, 3.0),
            &[0.0, 0.0, 0.0, 0.1, 1.0, 0.0],
            &[0.2, 0.1],
        ),
    ];
    for &(name, variant, form, (param, lo, hi), x0, u) in cases {
        let mut model = Model::load(name).unwrap();
        if let Some(v) = variant {
            model = model.with_variant(v).unwrap();
        }
        let spec = SystemSpec {
            form,
            ..SystemSpec::default()
        };
        let family = compiled::family(&model, &spec).unwrap();
        let states = family.nominal().state_names();
        let nominal = Nominal {
            states: states.clone(),
            x0: x0.to_vec(),
            params: model.parameters().iter().map(|p| p.name.clone()).collect(),
        };
        let batch_spec = BatchSpec {
            runs: 6,
            seed: 7,
            vary: vec![
                Vary {
                    name: param.to_string(),
                    lo,
                    hi,
                },
                Vary {
                    name: states[0].clone(),
                    lo: -0.2,
                    hi: 0.2,
                },
            ],
        };
        let opts = Options::new(0.0, 1.0, tight(1e-9));
        let input = Input::constant(u);
        let shared = Mutex::new(family.clone());
        let make = |draw: &[(String, f64)]| shared.lock().unwrap().instance(draw);
        let result = batch::run(&batch_spec, &nominal, &opts, &input, make, &|_, _| {}).unwrap();
        assert_eq!(result.runs.len(), 6);
        for (run, draw) in result.runs.iter().zip(&result.draws) {
            let what = format!("{name} {form:?} at {draw:?}");
            assert!(run.status.is_success(), "{what}: {}", run.status);
            assert_eq!(draw.params.len(), 1);
            // one by one: the family's member, run alone
            let member = family.instance(&draw.params);
            let alone = simulate(&member, &mut input.clone(), &draw.x0, &opts).unwrap();
            assert!(same_bits(run, &alone), "{what}: the batch run differs");
            // from scratch: the model file at the draw, compiled with p folded in
            let (p, value) = (&draw.params[0].0, draw.params[0].1);
            let drawn = model.with_params(&[(p.as_str(), value)]).unwrap();
            let scratch = compiled::system(&drawn, &spec).unwrap();
            let fresh = simulate(&scratch, &mut input.clone(), &draw.x0, &opts).unwrap();
            let d = max_difference(run, &fresh);
            assert!(
                d < 1e-7,
                "{what}: {d:e} from the model compiled at the draw"
            );
        }
        // the draws differ, and so do the runs
        let ends: Vec<f64> = result.runs.iter().map(|r| r.last().unwrap().1[1]).collect();
        assert!(ends.windows(2).any(|w| w[0] != w[1]), "{name}: {ends:?}");
    }
}

#[test]
fn extension_and_pseudo_acceleration_members_set_their_parameters_as_the_folded_runs_do() {
    // rk4 at a fixed step, so that the runs take the same steps: a member of the
    // family (p a tape input) and the model compiled at the draw (p folded in)
    // differ by the rounding of their arithmetic alone
    // (model, variant, form, parameter and its value, x0, u)
    type Case = (
        &'static str,
        Option<&'static str>,
        Form,
        (&'static str, f64),
        &'static [f64],
        &'static [f64],
    );
    let cases: &[Case] = &[
        (
            "car_rwd",
            Some("dynamic"),
            Form::DynamicExtension,
            ("l", 2.3),
            &[0.0, 0.0, 0.1, 0.2, 1.0, 0.0],
            &[0.5, 0.1],
        ),
        (
            "unicycle_dynamic",
            None,
            Form::PseudoAccelerations,
            ("m", 1.7),
            &[0.0, 0.0, 0.2, 1.0, 0.3],
            &[0.3, -0.2],
        ),
    ];
    let opts = Options::new(0.0, 2.0, Method::Rk4 { dt: 1e-3 });
    for &(name, variant, form, (param, value), x0, u) in cases {
        let mut model = Model::load(name).unwrap();
        if let Some(v) = variant {
            model = model.with_variant(v).unwrap();
        }
        let spec = SystemSpec::in_form(form);
        let family = compiled::family(&model, &spec).unwrap();
        let member = family.instance(&[(param, value)]);
        let drawn = model.with_params(&[(param, value)]).unwrap();
        let folded = compiled::system(&drawn, &spec).unwrap();
        let run = |s: &CompiledSystem| simulate(s, &mut Input::constant(u), x0, &opts).unwrap();
        let (a, b) = (run(&member), run(&folded));
        assert!(a.status.is_success() && b.status.is_success(), "{name}");
        let d = max_difference(&a, &b);
        assert!(
            d < 1e-12,
            "{name}: {d:e} from the model compiled at {param} = {value}"
        );
        // the parameter matters: the car's path turns with 1/l; the unicycle's
        // motion is v̇ = a whatever m, its energy ½ m v² + ½ J ω² is not
        let nominal = run(family.nominal());
        match (&a.energy, &b.energy, &nominal.energy) {
            (Some(ea), Some(eb), Some(en)) => {
                let de = ea
                    .iter()
                    .zip(eb)
                    .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                assert!(de < 1e-12, "{name}: energy {de:e}");
                assert!(
                    (ea.last().unwrap() - en.last().unwrap()).abs() > 1e-3,
                    "{name}"
                );
            }
            _ => assert!(max_difference(&a, &nominal) > 1e-3, "{name}"),
        }
    }
    // a member is the nominal system with p set, not the file compiled at p: at the
    // wheelbase l = 0, which the file refuses (θ̇ = v tan φ / l), it is still the
    // extension, and its run ends with a failure status instead
    let car = Model::load("car_rwd")
        .unwrap()
        .with_variant("dynamic")
        .unwrap();
    assert!(car.with_params(&[("l", 0.0)]).is_err());
    let family = compiled::family(&car, &SystemSpec::default()).unwrap();
    let member = family.instance(&[("l", 0.0)]);
    assert!(
        matches!(member, CompiledSystem::DynamicExtension(_)),
        "{member:?}"
    );
    let traj = simulate(
        &member,
        &mut Input::constant(&[0.0, 0.0]),
        &[0.0, 0.0, 0.0, 0.3, 1.0, 0.0],
        &opts,
    )
    .unwrap();
    assert_eq!(traj.status, Status::NonFinite);
}

#[test]
fn a_member_at_a_singular_draw_ends_its_run_with_a_failure_status() {
    // J = 0 makes the reduced mass matrix diag(m, J) singular: the run cannot go
    // on, and says so in its status.
    let model = Model::load("unicycle_dynamic").unwrap();
    let family = compiled::family(&model, &SystemSpec::default()).unwrap();
    let member = family.instance(&[("J", 0.0)]);
    let opts = Options::new(0.0, 1.0, tight(1e-9));
    let traj = simulate(
        &member,
        &mut Input::constant(&[0.1, 0.1]),
        &[0.0, 0.0, 0.0, 1.0, 0.0],
        &opts,
    )
    .unwrap();
    assert!(!traj.status.is_success(), "{}", traj.status);
}
