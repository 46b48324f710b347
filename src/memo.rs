//! A bounded, process-wide memo of values keyed by their exact inputs, for results that are
//! pure functions of those inputs and costly to build (a bearing's tabulated crown law, a
//! condition's synthesised rail samples). The caller's key names every input exactly (`Debug`
//! forms, f64 by their bits), so a hit is the value a fresh build would give: results do not
//! depend on what the memo held. Each value has a cost (1 per entry, or its bytes); the memo
//! holds at most its budget, the oldest entries going first.

use std::collections::VecDeque;
use std::sync::{Mutex, MutexGuard};

/// A memo for `static`s: `Memo::new(budget, cost)`.
pub struct Memo<T> {
    held: Mutex<Held<T>>,
    budget: usize,
    cost: fn(&T) -> usize,
}

struct Held<T> {
    entries: VecDeque<(String, T)>,
    cost: usize,
}

impl<T: Clone> Memo<T> {
    pub const fn new(budget: usize, cost: fn(&T) -> usize) -> Self {
        Memo {
            held: Mutex::new(Held {
                entries: VecDeque::new(),
                cost: 0,
            }),
            budget,
            cost,
        }
    }

    /// The value for `key` from the memo, or made by `make` and kept (unless its cost alone
    /// exceeds the budget). Two threads missing the same key at once both make it (the same
    /// value); the memo keeps one. `make` runs without the lock held.
    pub fn get_or_make<E>(&self, key: String, make: impl FnOnce() -> Result<T, E>) -> Result<T, E> {
        if let Some((_, hit)) = self.lock().entries.iter().find(|(k, _)| *k == key) {
            return Ok(hit.clone());
        }
        let value = make()?;
        let cost = (self.cost)(&value);
        let mut held = self.lock();
        if cost <= self.budget && !held.entries.iter().any(|(k, _)| *k == key) {
            while held.cost + cost > self.budget {
                let Some((_, old)) = held.entries.pop_front() else {
                    break;
                };
                held.cost -= (self.cost)(&old);
            }
            held.cost += cost;
            held.entries.push_back((key, value.clone()));
        }
        Ok(value)
    }

    /// The cost of what the memo holds now.
    pub fn held_cost(&self) -> usize {
        self.lock().cost
    }

    fn lock(&self) -> MutexGuard<'_, Held<T>> {
        // A panic while holding the lock leaves a consistent memo (entries are pushed whole).
        self.held.lock().unwrap_or_else(|e| e.into_inner())
    }
}
