//! Generators of the normal form: the variables its polynomials are written in.
//!
//! A generator is a symbol, π, the unit angle (the `1` in `cos(x + 1)`), or an atom: an
//! expression outside the class (√a, exp a, ln a, |a|, atan2(a, b), …) with its arguments
//! already in normal form. Each generator gets a small process-local id so that monomials
//! are vectors of integers; ids order terms inside the engine only, never output.

use crate::expr::{Expr, Func, Node};
use crate::symbol::Symbol;
use rustc_hash::FxHashMap;
use std::sync::{OnceLock, RwLock};

/// A generator of the polynomial ring.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Gen {
    /// A named variable.
    Sym(Symbol),
    /// π, as a polynomial variable.
    Pi,
    /// The unit angle: the constant part of a trigonometric argument.
    Unit,
    /// An expression outside the class, with normalised arguments.
    Atom(Expr),
}

/// What the engine knows about a generator.
#[derive(Clone, Debug)]
pub struct GenInfo {
    /// The generator.
    pub generator: Gen,
    /// For a root atom `a^(1/q)` (√a has q = 2): q and the radicand a, so that
    /// `(a^(1/q))^q = a` can be applied.
    pub root: Option<(u32, Expr)>,
}

struct Table {
    infos: Vec<GenInfo>,
    ids: FxHashMap<Gen, u32>,
}

fn table() -> &'static RwLock<Table> {
    static T: OnceLock<RwLock<Table>> = OnceLock::new();
    T.get_or_init(|| {
        RwLock::new(Table {
            infos: Vec::new(),
            ids: FxHashMap::default(),
        })
    })
}

fn root_of(e: &Expr) -> Option<(u32, Expr)> {
    match e.node() {
        Node::Call(Func::Sqrt, a) => Some((2, a[0].clone())),
        Node::Pow(b, x) => {
            let r = x.as_num()?;
            let (n, d) = r.to_small()?;
            if n != 1 || d < 2 {
                return None;
            }
            Some((u32::try_from(d).ok()?, b.clone()))
        }
        _ => None,
    }
}

/// The id of generator `g`, created on first use.
pub fn id_of(g: Gen) -> u32 {
    if let Some(&id) = table().read().expect("generator table").ids.get(&g) {
        return id;
    }
    let mut t = table().write().expect("generator table");
    if let Some(&id) = t.ids.get(&g) {
        return id;
    }
    let id = u32::try_from(t.infos.len()).expect("more than 2^32 generators");
    let root = match &g {
        Gen::Atom(e) => root_of(e),
        _ => None,
    };
    if root.is_some() {
        ROOTS_EXIST.store(true, std::sync::atomic::Ordering::Relaxed);
    }
    t.infos.push(GenInfo {
        generator: g.clone(),
        root,
    });
    t.ids.insert(g, id);
    id
}

/// The generator with id `id`.
pub fn info(id: u32) -> GenInfo {
    table().read().expect("generator table").infos[id as usize].clone()
}

static ROOTS_EXIST: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Whether any root atom a^(1/q) has been seen in this process (a fast pre-check).
pub fn roots_exist() -> bool {
    ROOTS_EXIST.load(std::sync::atomic::Ordering::Relaxed)
}

/// For a root atom a^(1/q): (q, a).
pub fn root(id: u32) -> Option<(u32, Expr)> {
    table().read().expect("generator table").infos[id as usize]
        .root
        .clone()
}

/// The id of π as a generator (created on first use, then read without a lock).
pub fn pi_id() -> u32 {
    static PI: OnceLock<u32> = OnceLock::new();
    *PI.get_or_init(|| id_of(Gen::Pi))
}

/// The id of symbol `s` as a generator.
pub fn sym_id(s: Symbol) -> u32 {
    id_of(Gen::Sym(s))
}

/// The generator as an expression (the unit angle is the number 1).
pub fn to_expr(id: u32) -> Expr {
    match info(id).generator {
        Gen::Sym(s) => Expr::symbol(s),
        Gen::Pi => Expr::pi(),
        Gen::Unit => Expr::one(),
        Gen::Atom(e) => e,
    }
}
