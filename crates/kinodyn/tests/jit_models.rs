//! Every built-in model's compiled system gives the same ẋ and Jacobians, bit for
//! bit, with its tapes run as machine code (the default backend) and by the tape
//! interpreter, at many random points.

use kinodyn::compiled::{self, Backend, Baumgarte, CompiledSystem, Form, SystemSpec};
use kinodyn::model::{Model, ModelKind, builtin};
use kinodyn::sim::System;

/// Deterministic pseudo-random numbers in [-2, 2).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
    }
    fn vec(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.next()).collect()
    }
}

fn same(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()))
}

fn forms(kind: ModelKind) -> Vec<Option<Form>> {
    match kind {
        ModelKind::NonholonomicDynamic => vec![
            None,
            Some(Form::Multipliers {
                baumgarte: Baumgarte::default(),
            }),
            Some(Form::PseudoAccelerations),
        ],
        _ => vec![None],
    }
}

/// ∂ẋ/∂x and ∂ẋ/∂u of the systems that have them (empty for the others).
fn jacobians(s: &CompiledSystem, x: &[f64], u: &[f64]) -> Vec<f64> {
    let (w, m) = (s.dim(), s.n_inputs());
    let (mut dfdx, mut dfdu) = (vec![0.0; w * w], vec![0.0; w * m]);
    match s {
        CompiledSystem::Unconstrained(d) => {
            if d.dynamics().jacobians(x, u, &mut dfdx, &mut dfdu).is_err() {
                return vec![f64::NAN];
            }
        }
        CompiledSystem::Kinematic(k) => k.kinematics().jacobians(x, u, &mut dfdx, &mut dfdu),
        CompiledSystem::DynamicExtension(e) => e.jacobians(x, &mut dfdx, &mut dfdu),
        CompiledSystem::Reduced(r) => {
            if r.jacobians(x, u, &mut dfdx, &mut dfdu).is_err() {
                return vec![f64::NAN];
            }
        }
        _ => return Vec::new(),
    }
    dfdx.extend(dfdu);
    dfdx
}

/// Whether the system's main tape runs as machine code.
fn native(s: &CompiledSystem) -> Option<bool> {
    match s {
        CompiledSystem::Unconstrained(d) => Some(d.dynamics().values_tape().is_native()),
        _ => None,
    }
}

#[test]
fn every_builtin_model_runs_bit_for_bit_as_machine_code() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut systems = 0;
    for b in builtin::ALL {
        let model = Model::load(b.name).unwrap();
        for form in forms(model.kind()) {
            let spec = |backend| SystemSpec { form, backend };
            let jit = compiled::system(&model, &spec(Backend::Jit)).unwrap();
            let interpreted = compiled::system(&model, &spec(Backend::Interpreter)).unwrap();
            if let Some(n) = native(&jit) {
                assert_eq!(n, kinodyn_jit::AVAILABLE, "{}", b.name);
                assert_eq!(native(&interpreted), Some(false), "{}", b.name);
            }
            systems += 1;
            let (w, m) = (jit.dim(), jit.n_inputs());
            for _ in 0..300 {
                let (x, u) = (rng.vec(w), rng.vec(m));
                let (mut a, mut c) = (vec![0.0; w], vec![0.0; w]);
                let ra = jit.rhs(0.0, &x, &u, &mut a).is_ok();
                let rc = interpreted.rhs(0.0, &x, &u, &mut c).is_ok();
                assert_eq!(ra, rc, "{} {form:?} at {x:?}", b.name);
                assert!(
                    same(&a, &c),
                    "{} {form:?} ẋ at {x:?}: {a:?} vs {c:?}",
                    b.name
                );
                let (ja, jc) = (jacobians(&jit, &x, &u), jacobians(&interpreted, &x, &u));
                assert!(same(&ja, &jc), "{} {form:?} Jacobians at {x:?}", b.name);
                assert_eq!(
                    jit.energy(&x).map(f64::to_bits),
                    interpreted.energy(&x).map(f64::to_bits)
                );
            }
        }
    }
    assert!(systems >= builtin::ALL.len());
}

#[test]
fn a_parametric_family_runs_bit_for_bit_as_machine_code() {
    let model = Model::load("planar_2link").unwrap();
    let spec = |backend| SystemSpec {
        form: None,
        backend,
    };
    let jit = compiled::family(&model, &spec(Backend::Jit)).unwrap();
    let interpreted = compiled::family(&model, &spec(Backend::Interpreter)).unwrap();
    let (a, c) = (jit.nominal(), interpreted.nominal());
    let mut rng = Rng(7);
    for _ in 0..300 {
        let (x, u) = (rng.vec(4), rng.vec(2));
        let (mut da, mut dc) = ([0.0; 4], [0.0; 4]);
        a.rhs(0.0, &x, &u, &mut da).unwrap();
        c.rhs(0.0, &x, &u, &mut dc).unwrap();
        assert!(same(&da, &dc));
        assert!(same(&jacobians(a, &x, &u), &jacobians(c, &x, &u)));
    }
}
