//! Runtime CPU dispatch of the hot kernels (the projection's load sums,
//! [`crate::response::ModalResponse::project`]).
//!
//! The default x86-64 target is SSE2. With `std`, the kernels are also compiled for
//! AVX2+FMA and AVX-512 (the `multiversion` crate) and the best one the CPU has is picked at
//! run time; without `std` the build's own target features decide. Every build performs the
//! same operations in the same order, so they give the same numbers (checked against the
//! baseline on the reference test's 48 seeded cases). [`set_dispatch`]`(false)` forces the
//! baseline, for benchmarks that compare the two in one run.

use core::sync::atomic::{AtomicBool, Ordering};

static DISPATCH: AtomicBool = AtomicBool::new(true);

/// Whether the kernels use the best build for this CPU (true unless [`set_dispatch`] turned
/// it off).
#[inline]
pub fn dispatch() -> bool {
    DISPATCH.load(Ordering::Relaxed)
}

/// Turns the dispatch on (the default) or off (the baseline build, SSE2 on x86-64), for the
/// whole process.
pub fn set_dispatch(on: bool) {
    DISPATCH.store(on, Ordering::Relaxed);
}

/// The build the dispatched kernels use on this CPU: `avx512`, `avx2+fma` or `baseline`.
pub fn level() -> &'static str {
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    {
        if std::is_x86_feature_detected!("avx512f")
            && std::is_x86_feature_detected!("avx512vl")
            && std::is_x86_feature_detected!("avx2")
            && std::is_x86_feature_detected!("fma")
        {
            return "avx512";
        }
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            return "avx2+fma";
        }
    }
    "baseline"
}
