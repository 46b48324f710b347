//! Synthesised rail samples shared between the conditions simulated by one process.
//!
//! A condition's irregularity and rail roughness are pure functions of their inputs (the
//! spectrum, the length, the spacing, the seed and, for the roughness, the contact filter's
//! patch length), and a route's conditions repeat them: its load and polygon states and its
//! joint and curve-hand variants run on the same track sample (the reference route: 216
//! conditions on 12 roughness samples), and so do the samples of a study whose inputs leave
//! the track alone. The roughness is the expensive one (2000 m at 2.5 mm, a 2¹⁹-point FFT).
//! Each entry is keyed by the exact inputs ([`crate::memo`]), so a hit returns the very sample a
//! fresh synthesis would. Bounded by [`BUDGET_BYTES`]; the oldest entries go first.
//! [`rail_order`] orders a batch of conditions so that those sharing a sample run one after the
//! other.

use super::condition::Condition;
use crate::error::Error;
use crate::excitation::profile::RailIrregularity;
use crate::memo::Memo;
use std::sync::Arc;

/// Most bytes of samples held: five roughness samples of the reference route (25 MB each), more
/// than the two threads' current groups need in the execution order of [`rail_order`].
pub const BUDGET_BYTES: usize = 128 << 20;

static MEMO: Memo<Arc<RailIrregularity>> = Memo::new(BUDGET_BYTES, |s| s.bytes());

/// The sample for `key` from the memo, or made by `make` and kept (see [`crate::memo`]).
pub fn shared(
    key: String,
    make: impl FnOnce() -> Result<RailIrregularity, Error>,
) -> Result<Arc<RailIrregularity>, Error> {
    MEMO.get_or_make(key, || make().map(Arc::new))
}

/// Indices of `conditions` ordered so that conditions on the same track sample (the same
/// irregularity input, seed, payload and roughness) are adjacent, each group in the given order:
/// the execution order that lets [`shared`] reuse a sample. Only the order changes.
pub fn rail_order(conditions: &[&Condition]) -> Vec<usize> {
    let key = |c: &Condition| {
        serde_json::to_string(&(
            &c.irregularity,
            c.seed,
            c.payload_kg.to_bits(),
            &c.rail_roughness,
        ))
        .expect("a condition serialises")
    };
    let keys: Vec<String> = conditions.iter().map(|c| key(c)).collect();
    let mut order: Vec<usize> = (0..conditions.len()).collect();
    order.sort_by(|&a, &b| keys[a].cmp(&keys[b]).then(a.cmp(&b)));
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(points: usize) -> RailIrregularity {
        crate::excitation::profile::GridProfile {
            s0_m: 0.0,
            dx_m: 0.25,
            components: std::array::from_fn(|c| {
                (0..points).map(|j| (j * (c + 1)) as f64).collect()
            }),
            present: [true; 4],
            periodic: true,
        }
        .to_rail_irregularity()
    }

    #[test]
    fn a_key_is_made_once_and_the_budget_holds() {
        let made = std::sync::atomic::AtomicUsize::new(0);
        let get = |key: &str, points: usize| {
            shared(format!("rail_samples test {key}"), || {
                made.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                Ok(sample(points))
            })
            .unwrap()
        };
        let a = get("a", 100);
        let again = get("a", 100);
        assert!(Arc::ptr_eq(&a, &again));
        assert_eq!(*a, sample(100));
        let b = get("b", 100);
        assert!(!Arc::ptr_eq(&a, &b));
        assert_eq!(made.load(std::sync::atomic::Ordering::Relaxed), 2);
        // A sample larger than the budget is made and returned, not kept.
        let huge = BUDGET_BYTES / 32 + 1;
        get("huge", huge);
        get("huge", huge);
        assert_eq!(made.load(std::sync::atomic::Ordering::Relaxed), 4);
        assert!(MEMO.held_cost() <= BUDGET_BYTES);
    }
}
