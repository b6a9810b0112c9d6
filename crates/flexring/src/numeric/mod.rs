//! Numerics without physics, used by the ring and the inverse solvers.
//!
//! | module | what |
//! |---|---|
//! | [`math`] | thin wrappers over `libm`: bit-identical `std` and `no_std` results |
//! | [`dft`] | harmonics of samples uniform in angle (Goertzel's recurrence) |
//! | [`simd`] | runtime CPU dispatch of the hot kernels (AVX2+FMA, SSE2 fallback) |
//! | [`roots`] | root finders: Brent on a bracket, geometric bracketing, bisection |
//! | [`linalg`] | small dense linear algebra (QR, LU, Cholesky, 3×3) in caller buffers |
//!
//! Each module uses only those above it (flexring-testkit's `tests/module_graph.rs`).

pub mod dft;
pub mod linalg;
pub mod math;
pub mod roots;
pub mod simd;
