use super::*;

/// The instructions run one at a time, each as its documentation states: the
/// reference the executable form must equal bit for bit.
fn reference(code: &[Instr], r: &mut [f64]) {
    for ins in code {
        let v = |k: Reg| r[k as usize];
        match *ins {
            Instr::Add(d, a, b) => r[d as usize] = v(a) + v(b),
            Instr::Mul(d, a, b) => r[d as usize] = v(a) * v(b),
            Instr::MulAdd(d, a, b, c) => r[d as usize] = v(a) * v(b) + v(c),
            Instr::NegMulAdd(d, a, b, c) => r[d as usize] = v(c) - v(a) * v(b),
            Instr::SinCos2(d, a, b) => {
                let (x, y) = (v(a), v(b));
                let d = d as usize;
                (r[d], r[d + 1], r[d + 2], r[d + 3]) = (x.sin(), y.sin(), x.cos(), y.cos());
            }
            _ => unreachable!("not used by these tests"),
        }
    }
}

/// Runs `code` both ways from registers `init` (the rest 0) and compares all
/// registers bit for bit; returns the program.
fn agrees(code: &[Instr], n_registers: usize, init: &[f64]) -> Program {
    // every register an output, last first
    let outputs: Vec<Reg> = (0..n_registers as Reg).rev().collect();
    let p = Program::new(code, n_registers, &outputs);
    let mut expected = vec![0.0; n_registers];
    expected[..init.len()].copy_from_slice(init);
    let mut got = vec![0.0; p.file_len()];
    got[..init.len()].copy_from_slice(init);
    reference(code, &mut expected);
    let mut out = vec![f64::NAN; n_registers];
    p.run(&mut got, &mut out);
    for (k, (e, g)) in expected.iter().zip(&got).enumerate() {
        assert_eq!(e.to_bits(), g.to_bits(), "register {k}: {e} vs {g}");
        let o = out[n_registers - 1 - k];
        assert_eq!(
            e.to_bits(),
            o.to_bits(),
            "output of register {k}: {e} vs {o}"
        );
    }
    p
}

#[test]
fn a_chain_into_one_register_is_one_dot_product_with_the_same_roundings() {
    // r5 = r0·r1 + r4; r5 = r5 − r2·r3; r5 = r0·r3 + r5; then r6 = r5·r5.
    let code = [
        Instr::MulAdd(5, 0, 1, 4),
        Instr::NegMulAdd(5, 2, 3, 5),
        Instr::MulAdd(5, 0, 3, 5),
        Instr::Mul(6, 5, 5),
    ];
    let x = [0.1, 0.7, 1.3, -2.9, 1e-17];
    let p = agrees(&code, 7, &x);
    assert_eq!(p.len(), 2);
    let mut r = [0.0; 256];
    r[..5].copy_from_slice(&x);
    p.run(&mut r, &mut []);
    let s = ((x[0] * x[1] + x[4]) - x[2] * x[3]) + x[0] * x[3];
    assert_eq!(r[5].to_bits(), s.to_bits());
    assert_eq!(r[6].to_bits(), (s * s).to_bits());
}

#[test]
fn a_product_followed_by_multiply_adds_into_its_register_is_one_operation() {
    // r4 = r0·r1; r4 = r2·r3 + r4; r4 = r4 − r0·r3: (r0·r1 + r2·r3) − r0·r3.
    let code = [
        Instr::Mul(4, 0, 1),
        Instr::MulAdd(4, 2, 3, 4),
        Instr::NegMulAdd(4, 0, 3, 4),
    ];
    let x = [0.3, -1.1, 2.7, 1e-9];
    let p = agrees(&code, 5, &x);
    assert_eq!(p.len(), 1);
    // −0 stays −0: the chain starts from the product, not from 0 + product.
    let p = agrees(&code[..2], 5, &[-0.0, 1.0, 0.0, 1.0]);
    assert_eq!(p.len(), 1);
}

#[test]
fn a_link_reading_the_accumulator_as_a_factor_ends_the_chain() {
    // r3 = r0·r1 + r2; r3 = r3·r0 + r3 reads r3 as a factor: two operations.
    let code = [Instr::MulAdd(3, 0, 1, 2), Instr::MulAdd(3, 3, 0, 3)];
    assert_eq!(agrees(&code, 4, &[0.5, 1.5, -2.0]).len(), 2);
    // A link into another register: the intermediate may be read later.
    let code = [Instr::MulAdd(3, 0, 1, 2), Instr::MulAdd(4, 0, 1, 3)];
    assert_eq!(agrees(&code, 5, &[0.5, 1.5, -2.0]).len(), 2);
}

#[test]
fn a_chain_longer_than_one_operation_holds_continues_with_the_same_roundings() {
    // r3 = r0·r1; then 600 links r3 = r3 ± r(k%3)·r((k+1)%3).
    let mut code = vec![Instr::Mul(3, 0, 1)];
    for k in 0..600u32 {
        let (a, b) = (k % 3, (k + 1) % 3);
        code.push(if k % 4 == 1 {
            Instr::NegMulAdd(3, a, b, 3)
        } else {
            Instr::MulAdd(3, a, b, 3)
        });
    }
    let p = agrees(&code, 4, &[0.37, -1.3, 0.011]);
    assert_eq!(p.len(), 601_usize.div_ceil(MAX_TERMS));
}

#[test]
fn registers_beyond_256_run_on_checked_indices_with_the_same_values() {
    // SinCos2 into r253..r256: the last destination does not fit in a u8.
    let code = [
        Instr::SinCos2(253, 0, 1),
        Instr::Mul(300, 253, 256),
        Instr::MulAdd(300, 254, 255, 300),
        Instr::Add(2, 300, 0),
    ];
    let p = agrees(&code, 301, &[0.4, -2.2]);
    assert!(matches!(p.code, Code::Large(_)));
    assert_eq!(p.file_len(), 301);
    // Just inside: destinations r252..r255.
    let code = [Instr::SinCos2(252, 0, 1), Instr::Add(2, 252, 255)];
    let p = agrees(&code, 256, &[0.4, -2.2]);
    assert!(matches!(p.code, Code::Small(_)));
}

#[test]
fn chains_of_additions_of_every_length_held_in_the_operation_agree() {
    // r9 = r8 + r(k)·r(k+1) + … and r9 = r0·r1 + … for 2 to 8 products: up to 6
    // held in the operation, longer ones read from the table.
    let x = [0.3, -1.7, 2.9, 1e-3, -0.77, 5.5, 0.125, -3.0, 1e-12];
    for n in 2..=8u32 {
        for from_product in [false, true] {
            let mut code = vec![if from_product {
                Instr::Mul(9, 0, 1)
            } else {
                Instr::MulAdd(9, 0, 1, 8)
            }];
            for k in 1..n {
                code.push(Instr::MulAdd(9, k % 8, (3 * k + 1) % 8, 9));
            }
            code.push(Instr::Add(10, 9, 9));
            let p = agrees(&code, 11, &x);
            assert_eq!(p.len(), 2, "{n} products");
            let inline = match &p.code {
                Code::Small(o) => o.terms.is_empty(),
                Code::Large(_) => false,
            };
            assert_eq!(inline, n <= 6, "{n} products");
        }
    }
}

#[test]
fn operations_are_compact() {
    use super::super::op::Op;
    assert_eq!(std::mem::size_of::<Op<u8>>(), 16);
    assert_eq!(std::mem::size_of::<Op<u32>>(), 20);
}
