//! Runtime CPU dispatch of the hot kernels: the projection's load sums
//! ([`crate::response::ModalResponse::project`]) and the per-pair loads of the load fill
//! ([`crate::contact::Loads::fill_distributed`], [`crate::contact::Loads::fill_pressure`]).
//!
//! The default x86-64 target is SSE2. With `std`, both kernels also have an AVX2 build
//! (`std::arch` intrinsics, four f64 lanes per register), used when
//! `is_x86_feature_detected!` finds AVX2 and FMA; without `std`, or on other CPUs, the
//! portable code. The fill's AVX2 build does the portable operations in the same order
//! without fusing, so it gives the same loads bit for bit. The projection's sums in the
//! same order too, but its AVX2 build fuses each multiply-add, so the two differ by those
//! roundings only (~1e-15 of the coefficients' scale). tests/simd.rs checks both: the loads
//! bit for bit, the coefficients to 1e-12 on the reference test's 48 seeded cases.
//! [`set_dispatch`]`(false)` forces the portable code, for benchmarks that compare the two
//! in one run.

#[cfg(all(feature = "std", target_arch = "x86_64"))]
use core::sync::atomic::AtomicU8;
use core::sync::atomic::{AtomicBool, Ordering};

static DISPATCH: AtomicBool = AtomicBool::new(true);

/// 0: not yet detected, 1: no AVX2+FMA, 2: AVX2+FMA.
#[cfg(all(feature = "std", target_arch = "x86_64"))]
static AVX2: AtomicU8 = AtomicU8::new(0);

/// Whether the kernels may use the best build for this CPU (true unless [`set_dispatch`]
/// turned it off).
#[inline]
pub fn dispatch() -> bool {
    DISPATCH.load(Ordering::Relaxed)
}

/// Turns the dispatch on (the default) or off (the portable build, SSE2 on x86-64), for the
/// whole process.
pub fn set_dispatch(on: bool) {
    DISPATCH.store(on, Ordering::Relaxed);
}

/// Whether the AVX2 kernels run: dispatch on and the CPU has AVX2 and FMA (detected once).
#[cfg(all(feature = "std", target_arch = "x86_64"))]
#[inline]
pub(crate) fn avx2() -> bool {
    if !dispatch() {
        return false;
    }
    match AVX2.load(Ordering::Relaxed) {
        0 => {
            let has = std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma");
            AVX2.store(if has { 2 } else { 1 }, Ordering::Relaxed);
            has
        }
        v => v == 2,
    }
}

/// The build the kernels use now: `avx2+fma` or `baseline`.
pub fn level() -> &'static str {
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    if avx2() {
        return "avx2+fma";
    }
    "baseline"
}
