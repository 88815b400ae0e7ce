//! An ordered parallel map with a bounded window: jobs taken in order by a few
//! threads, their results handed on in the same order, at most `window` results
//! alive at once.
//!
//! This is what lets a batch stream its runs: a run finished early waits for the
//! runs before it (so the output does not depend on the number of threads), and
//! no thread starts job i before job i − window has been handed on (so memory is
//! bounded by the window, not by the number of jobs).

use std::collections::BTreeMap;
use std::ops::ControlFlow;
use std::sync::{Condvar, Mutex, MutexGuard};

/// The shared state of the workers.
struct State<I: Iterator, T> {
    /// The jobs not yet taken.
    jobs: I,
    /// Jobs taken so far (the index of the next).
    taken: usize,
    /// Results handed on so far (the index of the next).
    handed: usize,
    /// Finished jobs waiting for their turn, by index.
    finished: BTreeMap<usize, (I::Item, T)>,
    /// Whether a thread is handing results on.
    handing: bool,
    /// Whether the map stops: a job failed, or the consumer asked.
    stop: bool,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// `work(i, job)` for the jobs in order on `threads` threads, and
/// `hand(i, job, result)` for each in the order of i (from one thread at a
/// time), job i starting only once job i − `window` has been handed on.
///
/// Stops taking jobs once `hand` returns `Break` or a job fails; fails with the
/// first error.
///
/// # Panics
/// If `threads` or `window` is 0 (programmer misuse).
pub(super) fn ordered_map<I, T, E, W, H>(
    jobs: I,
    threads: usize,
    window: usize,
    work: W,
    hand: H,
) -> Result<(), E>
where
    I: Iterator + Send,
    I::Item: Send,
    T: Send,
    E: Send,
    W: Fn(usize, &I::Item) -> Result<T, E> + Sync,
    H: FnMut(usize, I::Item, T) -> ControlFlow<()> + Send,
{
    assert!(threads > 0 && window > 0, "ordered_map: threads and window");
    let state = Mutex::new(State {
        jobs,
        taken: 0,
        handed: 0,
        finished: BTreeMap::new(),
        handing: false,
        stop: false,
    });
    let turn = Condvar::new();
    let error: Mutex<Option<E>> = Mutex::new(None);
    let hand = Mutex::new(hand);
    let worker = || {
        loop {
            let (i, job) = {
                let mut g = lock(&state);
                while !g.stop && g.taken >= g.handed + window {
                    g = turn.wait(g).unwrap_or_else(|p| p.into_inner());
                }
                if g.stop {
                    return;
                }
                let Some(job) = g.jobs.next() else { return };
                g.taken += 1;
                (g.taken - 1, job)
            };
            let result = match work(i, &job) {
                Ok(r) => r,
                Err(e) => {
                    lock(&error).get_or_insert(e);
                    lock(&state).stop = true;
                    turn.notify_all();
                    return;
                }
            };
            let mut g = lock(&state);
            g.finished.insert(i, (job, result));
            if g.handing {
                // the thread handing results on takes this one in its turn
                continue;
            }
            g.handing = true;
            while !g.stop {
                let k = g.handed;
                let Some((job, result)) = g.finished.remove(&k) else {
                    break;
                };
                drop(g);
                let flow = (lock(&hand))(k, job, result);
                g = lock(&state);
                g.handed += 1;
                if flow.is_break() {
                    g.stop = true;
                }
                turn.notify_all();
            }
            g.handing = false;
        }
    };
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(worker);
        }
    });
    match error.into_inner().unwrap_or_else(|p| p.into_inner()) {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn results_come_in_order_and_the_window_bounds_those_alive() {
        let alive = AtomicUsize::new(0);
        let most = AtomicUsize::new(0);
        let mut seen = Vec::new();
        ordered_map(
            0..200u64,
            4,
            3,
            |i, &job| {
                let now = alive.fetch_add(1, Ordering::SeqCst) + 1;
                most.fetch_max(now, Ordering::SeqCst);
                // uneven work, so that later jobs often finish first
                std::thread::sleep(std::time::Duration::from_micros((job * 7919) % 300));
                Ok::<_, ()>((i, job * job))
            },
            |i, job, (j, square)| {
                alive.fetch_sub(1, Ordering::SeqCst);
                assert_eq!((i, j), (job as usize, job as usize));
                seen.push(square);
                ControlFlow::Continue(())
            },
        )
        .unwrap();
        assert_eq!(seen, (0..200u64).map(|k| k * k).collect::<Vec<_>>());
        assert!(most.into_inner() <= 3);
    }

    #[test]
    fn a_break_stops_taking_jobs_and_an_error_is_returned() {
        let worked = AtomicUsize::new(0);
        let mut handed = 0;
        ordered_map(
            0..1000,
            2,
            2,
            |_, _| {
                worked.fetch_add(1, Ordering::SeqCst);
                Ok::<_, ()>(())
            },
            |i, _, ()| {
                handed += 1;
                if i == 9 {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            },
        )
        .unwrap();
        assert_eq!(handed, 10);
        assert!(worked.into_inner() <= 12);
        let r = ordered_map(
            0..100,
            2,
            4,
            |i, _| if i == 5 { Err("job 5") } else { Ok(()) },
            |_, _, ()| ControlFlow::Continue(()),
        );
        assert_eq!(r, Err("job 5"));
    }
}
