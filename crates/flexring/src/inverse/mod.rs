//! The inverse problems: from measured signals back to the tire and its loads.
//!
//! - [`dense`]: the small dense linear algebra they share (Householder QR least squares,
//!   Cholesky, the SPD inverse, the 3×3 inverse);
//! - [`lm`]: a general Levenberg–Marquardt solver for n unknowns, its step by QR of the
//!   scaled Jacobian, its workspace allocated once, its end a [`lm::StopReason`];
//! - [`identify`]: fit a tire's ring parameters to measured records (uses [`lm`]);
//! - [`estimate`]: estimate Fz, slip and Fx from one revolution in real time (a specialised
//!   three-unknown solver on [`dense`], allocation-free).

pub mod dense;
pub mod estimate;
pub mod identify;
pub mod lm;
