//! Run-time CPU dispatch for the hot loops of the time step.
//!
//! The build stays baseline x86-64 (SSE2): no CPU requirement for users. Where the CPU has AVX,
//! the hot functions run a second copy of their code compiled with AVX enabled
//! (`#[target_feature(enable = "avx")]`), so that their loops use 4-wide registers. The copies
//! do the same IEEE operations in the same order: multiplies and adds stay separate (Rust never
//! contracts them into fused multiply-adds, and FMA is not enabled), and the reductions keep
//! their accumulator layout. So every path gives the same bits, which the tests check (the
//! coupled model's `avx_and_portable_paths_of_the_coupled_model_agree_to_the_bit`, the roller
//! contact law's lanes) and the cache key relies on (it does not name the CPU path). On a build
//! host without AVX (`build.rs` sets `host_has_avx` otherwise) those tests are ignored with the
//! reason, not passed.
//!
//! Kernels written with explicit vectors (the roller contact law's Newton iteration, the row
//! sums of the bearing evaluation) are written once, generic over an [`Isa`] ([`lanes`]): the
//! AVX path's vectors can only be made from an [`Avx`] token, which only [`Avx::detect`]
//! makes, so a kernel cannot run AVX instructions on a CPU without them whatever its caller
//! does.

pub mod lanes;

#[cfg(target_arch = "x86_64")]
pub use lanes::Avx4;
pub use lanes::{Avx, F64x4, Isa, Portable};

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
