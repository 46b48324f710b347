//! Run-time CPU dispatch for the hot loops of the time step.
//!
//! The build stays baseline x86-64 (SSE2): no CPU requirement for users. Where the CPU has AVX,
//! the hot functions run a second copy of their code compiled with AVX enabled
//! (`#[target_feature(enable = "avx")]`), so that their loops use 4-wide registers. The copies
//! do the same IEEE operations in the same order: multiplies and adds stay separate (Rust never
//! contracts them into fused multiply-adds, and FMA is not enabled), and the reductions keep
//! their accumulator layout. So every path gives the same bits, which the tests check
//! (`avx_and_portable_paths_of_the_coupled_model_agree_to_the_bit`, the roller contact law's
//! lanes) and the cache key relies on (it does not name the CPU path).

/// The body of a function with an AVX copy: `avx_dispatch!(unsafe_avx_call, portable_call)`
/// returns the AVX copy's result where the CPU has AVX, else evaluates the portable call. The
/// AVX copy is a `#[target_feature(enable = "avx")] unsafe fn` (`#[cfg(target_arch =
/// "x86_64")]`) that calls the same `#[inline(always)]` body as the portable call.
macro_rules! avx_dispatch {
    ($avx:expr, $portable:expr) => {{
        #[cfg(target_arch = "x86_64")]
        if $crate::cpu::avx_available() {
            // SAFETY: the AVX copy runs only on a CPU with AVX (checked just above).
            return unsafe { $avx };
        }
        $portable
    }};
}
pub(crate) use avx_dispatch;

#[cfg(test)]
thread_local! {
    static PORTABLE_ONLY: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Run `f` on this thread with the portable path only (unit tests compare the paths).
#[cfg(test)]
pub fn with_portable_only<T>(f: impl FnOnce() -> T) -> T {
    PORTABLE_ONLY.set(true);
    let r = f();
    PORTABLE_ONLY.set(false);
    r
}

/// Whether this CPU has AVX (cached by the standard library after the first query).
#[inline]
pub fn avx_available() -> bool {
    #[cfg(test)]
    if PORTABLE_ONLY.get() {
        return false;
    }
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

#[cfg(test)]
mod tests {
    use crate::dynamics::coupled::{CoupledModel, Curve};
    use crate::dynamics::creep::WheelRailContactModel;
    use crate::dynamics::integrator::{choose_time_step, static_equilibrium, Dynamics, Zhai};

    /// The whole coupled model on both paths: its static equilibrium and 300 time steps of
    /// the paper's vehicle at 250 km/h (bearings, track windows, creep, the integrator's
    /// dampers), every state value and every roller load identical to the bit. Skipped, with a
    /// note, on a CPU without AVX.
    #[test]
    fn avx_and_portable_paths_of_the_coupled_model_agree_to_the_bit() {
        if !super::avx_available() {
            eprintln!("no AVX on this CPU: only the portable path exists here");
            return;
        }
        let run = || {
            let (mut m, v) = CoupledModel::paper_on_smooth_track(
                250.0 / 3.6,
                0.0,
                |v| Box::new(WheelRailContactModel::for_vehicle(v).unwrap()),
                Curve::STRAIGHT,
            )
            .unwrap();
            let x0 = m.initial_guess(&v);
            let n = m.dofs();
            let x = static_equilibrium(&mut m, x0, 1e-3).unwrap();
            let dt = choose_time_step(&mut m, &x, 0.25);
            let mut z = Zhai::new(&mut m, dt, x, vec![0.0; n]);
            for _ in 0..300 {
                z.step(&mut m).unwrap();
            }
            let mut bits: Vec<u64> =
                z.x.iter()
                    .chain(&z.v)
                    .chain(&z.a)
                    .map(|v| v.to_bits())
                    .collect();
            for b in &m.bearings {
                for row in &b.rollers {
                    bits.extend(row.iter().map(|r| r.outer.to_bits()));
                }
            }
            bits
        };
        let avx = run();
        let portable = super::with_portable_only(run);
        assert_eq!(avx.len(), portable.len());
        let differ = avx.iter().zip(&portable).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "{differ} of {} values differ", avx.len());
    }
}
