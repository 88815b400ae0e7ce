//! Interned symbol names.
//!
//! A [`Symbol`] is a small copyable handle to a name held in a process-wide table, so
//! that comparing two symbols for identity is an integer comparison. Order between
//! symbols is by name, so that anything sorted by symbol prints deterministically.

use rustc_hash::FxHashMap;
use std::cmp::Ordering;
use std::fmt;
use std::sync::{Arc, OnceLock, RwLock};

/// A named variable: a coordinate, a velocity, a parameter, an input, or time.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Symbol(u32);

struct Table {
    names: Vec<Arc<str>>,
    ids: FxHashMap<Arc<str>, u32>,
}

fn table() -> &'static RwLock<Table> {
    static TABLE: OnceLock<RwLock<Table>> = OnceLock::new();
    TABLE.get_or_init(|| {
        RwLock::new(Table {
            names: Vec::new(),
            ids: FxHashMap::default(),
        })
    })
}

impl Symbol {
    /// The symbol with this name (created on first use).
    pub fn new(name: &str) -> Symbol {
        if let Some(&id) = table().read().expect("symbol table").ids.get(name) {
            return Symbol(id);
        }
        let mut t = table().write().expect("symbol table");
        if let Some(&id) = t.ids.get(name) {
            return Symbol(id);
        }
        let id = u32::try_from(t.names.len()).expect("more than 2^32 symbols");
        let name: Arc<str> = Arc::from(name);
        t.names.push(name.clone());
        t.ids.insert(name, id);
        Symbol(id)
    }

    /// The symbol's name.
    pub fn name(&self) -> Arc<str> {
        table().read().expect("symbol table").names[self.0 as usize].clone()
    }

    /// The process-local id: stable within a run, not across runs. Use it for hashing
    /// and fast maps, never for output order.
    pub fn id(&self) -> u32 {
        self.0
    }
}

impl PartialOrd for Symbol {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Symbol {
    fn cmp(&self, other: &Self) -> Ordering {
        if self.0 == other.0 {
            return Ordering::Equal;
        }
        NAMES.with(|m| {
            let (a, b) = (self.0 as usize, other.0 as usize);
            let mut names = m.borrow_mut();
            if a.max(b) >= names.len() {
                let t = table().read().expect("symbol table");
                let have = names.len();
                names.extend_from_slice(&t.names[have..]);
            }
            names[a].cmp(&names[b])
        })
    }
}

thread_local! {
    /// A thread-local copy of the names, extended when a newer symbol is met: names
    /// never change once created, so ordering takes no lock.
    static NAMES: std::cell::RefCell<Vec<Arc<str>>> = const { std::cell::RefCell::new(Vec::new()) };
}

impl fmt::Display for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}
impl fmt::Debug for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

impl From<&str> for Symbol {
    fn from(s: &str) -> Self {
        Symbol::new(s)
    }
}
