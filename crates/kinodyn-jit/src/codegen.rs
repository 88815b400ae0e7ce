//! Translation of a tape's instructions to Cranelift IR, one straight-line
//! function.
//!
//! The generated function is
//! `extern "C" fn(x: *const f64, nx: usize, y: *const f64, out: *mut f64)`:
//! input i is `x[i]` for i < nx and `y[i − nx]` otherwise (chosen by a `select` of
//! the two addresses, no branch), the constants are immediates, every register of
//! the tape is an SSA value (the tape's register reuse is only a naming), and
//! output k is stored to `out[k]`. Each instruction becomes the same IEEE
//! operation the interpreter performs, in the same order: `MulAdd(d, a, b, c)` is
//! `fmul` then `fadd` (two roundings, never a fused multiply-add), `Square` is
//! `fmul a a`, `Neg` and `Abs` flip or clear the sign bit, `Sqrt` is the correctly
//! rounded `sqrt`; every other function is a call of the interpreter's kernel
//! ([`crate::kernels`]). The dot products of the interpreter are these same chains
//! of multiply-adds, joined only for its dispatch (c + a·b·(−1) = c − a·b exactly),
//! so the results are the interpreter's bit for bit.

use crate::error::JitError;
use crate::kernels::{Kernel, Shape};
use cranelift_codegen::ir::condcodes::IntCC;
use cranelift_codegen::ir::{
    AbiParam, FuncRef, InstBuilder, MemFlags, Signature, StackSlotData, StackSlotKind, Type,
    UserFuncName, Value, types,
};
use cranelift_codegen::isa::OwnedTargetIsa;
use cranelift_codegen::{Context, settings, settings::Configurable};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{FuncId, Linkage, Module};
use kinodyn_sym::Tape;
use kinodyn_sym::compile::Instr;
use std::collections::HashMap;
use std::sync::OnceLock;

/// A module holding one finalized function, and that function's address.
pub(crate) struct Compiled {
    pub module: JITModule,
    pub entry: *const u8,
}

/// The host's instruction set, tuned for speed: detected and built once per
/// process (the same for every tape), then shared.
fn host_isa() -> Result<OwnedTargetIsa, JitError> {
    static ISA: OnceLock<Result<OwnedTargetIsa, JitError>> = OnceLock::new();
    ISA.get_or_init(|| {
        let mut flags = settings::builder();
        let set = |flags: &mut settings::Builder, k: &str, v: &str| {
            flags
                .set(k, v)
                .map_err(|e| JitError::Codegen(format!("setting {k}: {e}")))
        };
        set(&mut flags, "opt_level", "speed")?;
        set(&mut flags, "use_colocated_libcalls", "false")?;
        set(&mut flags, "is_pic", "false")?;
        set(
            &mut flags,
            "enable_verifier",
            if cfg!(debug_assertions) {
                "true"
            } else {
                "false"
            },
        )?;
        cranelift_native::builder()
            .map_err(|e| JitError::Codegen(format!("host not supported: {e}")))?
            .finish(settings::Flags::new(flags))
            .map_err(|e| JitError::Codegen(e.to_string()))
    })
    .clone()
}

/// A module for the host with the kernels' symbols.
fn host_module() -> Result<JITModule, JitError> {
    let mut builder = JITBuilder::with_isa(host_isa()?, cranelift_module::default_libcall_names());
    for k in Kernel::ALL {
        builder.symbol(k.symbol(), k.address());
    }
    Ok(JITModule::new(builder))
}

/// The C signature of a kernel.
fn kernel_signature(module: &JITModule, shape: Shape, ptr: Type) -> Signature {
    let mut sig = module.make_signature();
    let f = AbiParam::new(types::F64);
    match shape {
        Shape::Unary => sig.params.push(f),
        Shape::Binary => sig.params.extend([f, f]),
        Shape::Integer => sig.params.extend([f, AbiParam::new(types::I64)]),
        Shape::Pair => sig.params.extend([f, AbiParam::new(ptr)]),
        Shape::TwoPairs => sig.params.extend([f, f, AbiParam::new(ptr)]),
    }
    if matches!(shape, Shape::Unary | Shape::Binary | Shape::Integer) {
        sig.returns.push(f);
    }
    sig
}

/// Compiles `tape` to one function of a new module, finalized.
pub(crate) fn compile(tape: &Tape) -> Result<Compiled, JitError> {
    let mut module = host_module()?;
    let ptr = module.target_config().pointer_type();
    let mut sig = module.make_signature();
    sig.params.extend([
        AbiParam::new(ptr),
        AbiParam::new(ptr),
        AbiParam::new(ptr),
        AbiParam::new(ptr),
    ]);
    let id = module
        .declare_function("tape", Linkage::Local, &sig)
        .map_err(codegen_error)?;
    let mut ctx = module.make_context();
    ctx.func.signature = sig;
    ctx.func.name = UserFuncName::user(0, id.as_u32());
    let mut fctx = FunctionBuilderContext::new();
    translate(tape, &mut module, &mut ctx, &mut fctx, ptr)?;
    module
        .define_function(id, &mut ctx)
        .map_err(codegen_error)?;
    module.clear_context(&mut ctx);
    module.finalize_definitions().map_err(codegen_error)?;
    let entry = module.get_finalized_function(id);
    Ok(Compiled { module, entry })
}

fn codegen_error(e: impl std::fmt::Display) -> JitError {
    JitError::Codegen(e.to_string())
}

/// The body of the function: inputs, instructions, outputs.
fn translate(
    tape: &Tape,
    module: &mut JITModule,
    ctx: &mut Context,
    fctx: &mut FunctionBuilderContext,
    ptr: Type,
) -> Result<(), JitError> {
    let mut b = FunctionBuilder::new(&mut ctx.func, fctx);
    let block = b.create_block();
    b.append_block_params_for_function_params(block);
    b.switch_to_block(block);
    b.seal_block(block);
    let [x, nx, y, out] = b.block_params(block) else {
        return Err(JitError::Codegen("entry block parameters".into()));
    };
    let (x, nx, y, out) = (*x, *nx, *y, *out);
    let mem = MemFlags::trusted();
    let n_inputs = tape.n_inputs();
    let consts = tape.constants();
    let mut regs: Vec<Option<Value>> = vec![None; tape.n_registers().max(n_inputs + consts.len())];
    for i in 0..n_inputs {
        let offset = i64::try_from(8 * i).map_err(codegen_error)?;
        let i = i64::try_from(i).map_err(codegen_error)?;
        // i < nx
        let in_x = b.ins().icmp_imm(IntCC::UnsignedGreaterThan, nx, i);
        let from_x = b.ins().iadd_imm(x, offset);
        // y + 8(i − nx), wrapping where i < nx (then not selected)
        let nx8 = b.ins().imul_imm(nx, 8);
        let y_i = b.ins().iadd_imm(y, offset);
        let from_y = b.ins().isub(y_i, nx8);
        let addr = b.ins().select(in_x, from_x, from_y);
        regs[i as usize] = Some(b.ins().load(types::F64, mem, addr, 0));
    }
    for (k, &c) in consts.iter().enumerate() {
        regs[n_inputs + k] = Some(b.ins().f64const(c));
    }
    // 32 bytes for the results of sin_cos and sin_cos2
    let slot = b.create_sized_stack_slot(StackSlotData::new(StackSlotKind::ExplicitSlot, 32, 3));
    let mut kernels = Kernels {
        ids: HashMap::new(),
        refs: HashMap::new(),
        ptr,
    };
    let get = |regs: &[Option<Value>], r: u32| -> Result<Value, JitError> {
        regs.get(r as usize)
            .copied()
            .flatten()
            .ok_or(JitError::Codegen(format!(
                "register r{r} read before it is written"
            )))
    };
    for ins in tape.instructions() {
        let (d, v) = match *ins {
            Instr::Add(d, a, c) => {
                let (a, c) = (get(&regs, a)?, get(&regs, c)?);
                (d, b.ins().fadd(a, c))
            }
            Instr::Sub(d, a, c) => {
                let (a, c) = (get(&regs, a)?, get(&regs, c)?);
                (d, b.ins().fsub(a, c))
            }
            Instr::Mul(d, a, c) => {
                let (a, c) = (get(&regs, a)?, get(&regs, c)?);
                (d, b.ins().fmul(a, c))
            }
            Instr::Div(d, a, c) => {
                let (a, c) = (get(&regs, a)?, get(&regs, c)?);
                (d, b.ins().fdiv(a, c))
            }
            Instr::MulAdd(d, p, q, c) => {
                let (p, q, c) = (get(&regs, p)?, get(&regs, q)?, get(&regs, c)?);
                let m = b.ins().fmul(p, q);
                (d, b.ins().fadd(m, c))
            }
            Instr::MulSub(d, p, q, c) => {
                let (p, q, c) = (get(&regs, p)?, get(&regs, q)?, get(&regs, c)?);
                let m = b.ins().fmul(p, q);
                (d, b.ins().fsub(m, c))
            }
            Instr::NegMulAdd(d, p, q, c) => {
                let (p, q, c) = (get(&regs, p)?, get(&regs, q)?, get(&regs, c)?);
                let m = b.ins().fmul(p, q);
                (d, b.ins().fsub(c, m))
            }
            Instr::Neg(d, a) => {
                let a = get(&regs, a)?;
                (d, b.ins().fneg(a))
            }
            Instr::Square(d, a) => {
                let a = get(&regs, a)?;
                (d, b.ins().fmul(a, a))
            }
            Instr::Abs(d, a) => {
                let a = get(&regs, a)?;
                (d, b.ins().fabs(a))
            }
            Instr::Sqrt(d, a) => {
                let a = get(&regs, a)?;
                (d, b.ins().sqrt(a))
            }
            Instr::Powi(d, a, n) => {
                let a = get(&regs, a)?;
                let n = b.ins().iconst(types::I64, i64::from(n));
                let f = kernels.get(module, &mut b, Kernel::Powi)?;
                (d, call1(&mut b, f, &[a, n]))
            }
            Instr::Pow(d, a, e) => {
                let (a, e) = (get(&regs, a)?, get(&regs, e)?);
                let f = kernels.get(module, &mut b, Kernel::Pow)?;
                (d, call1(&mut b, f, &[a, e]))
            }
            Instr::Atan2(d, yr, xr) => {
                let (yv, xv) = (get(&regs, yr)?, get(&regs, xr)?);
                let f = kernels.get(module, &mut b, Kernel::Atan2)?;
                (d, call1(&mut b, f, &[yv, xv]))
            }
            Instr::Sin(d, a) => {
                unary(&mut b, module, &mut kernels, Kernel::Sin, d, get(&regs, a)?)?
            }
            Instr::Cos(d, a) => {
                unary(&mut b, module, &mut kernels, Kernel::Cos, d, get(&regs, a)?)?
            }
            Instr::Tan(d, a) => {
                unary(&mut b, module, &mut kernels, Kernel::Tan, d, get(&regs, a)?)?
            }
            Instr::Exp(d, a) => {
                unary(&mut b, module, &mut kernels, Kernel::Exp, d, get(&regs, a)?)?
            }
            Instr::Ln(d, a) => unary(&mut b, module, &mut kernels, Kernel::Ln, d, get(&regs, a)?)?,
            Instr::Sign(d, a) => unary(
                &mut b,
                module,
                &mut kernels,
                Kernel::Sign,
                d,
                get(&regs, a)?,
            )?,
            Instr::Tanh(d, a) => unary(
                &mut b,
                module,
                &mut kernels,
                Kernel::Tanh,
                d,
                get(&regs, a)?,
            )?,
            Instr::Asin(d, a) => unary(
                &mut b,
                module,
                &mut kernels,
                Kernel::Asin,
                d,
                get(&regs, a)?,
            )?,
            Instr::Acos(d, a) => unary(
                &mut b,
                module,
                &mut kernels,
                Kernel::Acos,
                d,
                get(&regs, a)?,
            )?,
            Instr::SinCos(s, c, a) => {
                let a = get(&regs, a)?;
                let f = kernels.get(module, &mut b, Kernel::SinCos)?;
                let p = b.ins().stack_addr(ptr, slot, 0);
                b.ins().call(f, &[a, p]);
                let sv = b.ins().stack_load(types::F64, slot, 0);
                let cv = b.ins().stack_load(types::F64, slot, 8);
                set(&mut regs, s, sv)?;
                set(&mut regs, c, cv)?;
                continue;
            }
            Instr::SinCos2(d, p, q) => {
                let (p, q) = (get(&regs, p)?, get(&regs, q)?);
                let f = kernels.get(module, &mut b, Kernel::SinCos2)?;
                let addr = b.ins().stack_addr(ptr, slot, 0);
                b.ins().call(f, &[p, q, addr]);
                for k in 0..4u32 {
                    let v = b.ins().stack_load(types::F64, slot, 8 * k as i32);
                    set(&mut regs, d + k, v)?;
                }
                continue;
            }
        };
        set(&mut regs, d, v)?;
    }
    for (k, &r) in tape.output_registers().iter().enumerate() {
        let v = get(&regs, r)?;
        let offset = i32::try_from(8 * k).map_err(codegen_error)?;
        b.ins().store(mem, v, out, offset);
    }
    b.ins().return_(&[]);
    b.finalize();
    Ok(())
}

/// r[d] = v.
fn set(regs: &mut [Option<Value>], d: u32, v: Value) -> Result<(), JitError> {
    let slot = regs
        .get_mut(d as usize)
        .ok_or(JitError::Codegen(format!("register r{d} outside the file")))?;
    *slot = Some(v);
    Ok(())
}

/// The one result of a call of `f` on `args`.
fn call1(b: &mut FunctionBuilder, f: FuncRef, args: &[Value]) -> Value {
    let call = b.ins().call(f, args);
    b.inst_results(call)[0]
}

/// (d, kernel(a)).
fn unary(
    b: &mut FunctionBuilder,
    module: &mut JITModule,
    kernels: &mut Kernels,
    k: Kernel,
    d: u32,
    a: Value,
) -> Result<(u32, Value), JitError> {
    let f = kernels.get(module, b, k)?;
    Ok((d, call1(b, f, &[a])))
}

/// The kernels declared in the module and imported into the function, on first use.
struct Kernels {
    ids: HashMap<Kernel, FuncId>,
    refs: HashMap<Kernel, FuncRef>,
    ptr: Type,
}

impl Kernels {
    fn get(
        &mut self,
        module: &mut JITModule,
        b: &mut FunctionBuilder,
        k: Kernel,
    ) -> Result<FuncRef, JitError> {
        if let Some(&f) = self.refs.get(&k) {
            return Ok(f);
        }
        let id = match self.ids.get(&k) {
            Some(&id) => id,
            None => {
                let sig = kernel_signature(module, k.shape(), self.ptr);
                let id = module
                    .declare_function(k.symbol(), Linkage::Import, &sig)
                    .map_err(codegen_error)?;
                self.ids.insert(k, id);
                id
            }
        };
        let f = module.declare_func_in_func(id, b.func);
        self.refs.insert(k, f);
        Ok(f)
    }
}
