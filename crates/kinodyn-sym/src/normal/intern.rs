//! Interning of short sorted vectors (monomials, frequency vectors) as `u32` ids.
//!
//! An [`Interner`] maps each distinct slice to an id, 0 being the empty slice, and back.
//! Interned slices live for the whole process (they are leaked on insertion), so a
//! lookup returns `&'static [T]` without copying. The table is global behind a
//! `RwLock`; readers keep a thread-local mirror of the id → slice direction, refreshed
//! only when an id newer than the mirror is met, so the hot path takes no lock.
//!
//! Ids follow creation order and are process-local: they order terms inside the engine
//! only, never output.

use rustc_hash::{FxBuildHasher, FxHashMap};
use std::cell::RefCell;
use std::hash::Hash;
use std::sync::{PoisonError, RwLock};
use std::thread::LocalKey;

/// A thread-local mirror of an interner's id → slice table.
pub type Mirror<T> = RefCell<Vec<&'static [T]>>;

struct Table<T: 'static> {
    ids: FxHashMap<&'static [T], u32>,
    /// Slice of id i + 1 (id 0, the empty slice, is implicit).
    items: Vec<&'static [T]>,
}

/// A global slice interner (see the module docs).
pub struct Interner<T: 'static> {
    table: RwLock<Table<T>>,
}

impl<T: Eq + Hash + Clone + Send + Sync + 'static> Interner<T> {
    /// An empty interner (usable in a `static`).
    pub const fn new() -> Interner<T> {
        Interner {
            table: RwLock::new(Table {
                ids: FxHashMap::with_hasher(FxBuildHasher),
                items: Vec::new(),
            }),
        }
    }

    /// The id of `v`, created on first use; the empty slice is 0.
    pub fn intern(&self, v: &[T]) -> u32 {
        if v.is_empty() {
            return 0;
        }
        let read = self.table.read().unwrap_or_else(PoisonError::into_inner);
        if let Some(&id) = read.ids.get(v) {
            return id;
        }
        drop(read);
        let mut t = self.table.write().unwrap_or_else(PoisonError::into_inner);
        if let Some(&id) = t.ids.get(v) {
            return id;
        }
        let id = u32::try_from(t.items.len() + 1).expect("fewer than 2^32 interned vectors");
        let stored: &'static [T] = Box::leak(v.to_vec().into_boxed_slice());
        t.items.push(stored);
        t.ids.insert(stored, id);
        id
    }

    /// The slice of `id`, through the thread-local `mirror`.
    pub fn get(&self, id: u32, mirror: &'static LocalKey<Mirror<T>>) -> &'static [T] {
        if id == 0 {
            return &[];
        }
        let i = id as usize - 1;
        mirror.with(|m| {
            if let Some(&s) = m.borrow().get(i) {
                return s;
            }
            let mut m = m.borrow_mut();
            let t = self.table.read().unwrap_or_else(PoisonError::into_inner);
            let have = m.len();
            m.extend_from_slice(&t.items[have..]);
            m[i]
        })
    }
}

impl<T: Eq + Hash + Clone + Send + Sync + 'static> Default for Interner<T> {
    fn default() -> Self {
        Interner::new()
    }
}
