//! The inverse problems: from measured signals back to the tire and its loads.
//!
//! | module | what |
//! |---|---|
//! | [`lm`] | a general Levenberg–Marquardt solver for n unknowns (QR of the scaled Jacobian, its workspace allocated once, its end a [`lm::StopReason`]) |
//! | [`track`] | the tracking filter of self-calibration: recursive Gauss–Newton with forgetting on a few tire parameters, its identifiability test and its saved state |
//! | `second_order` | the accelerometer's reading beyond first order, as harmonics |
//! | [`clock`] | place a record's rows on the stream's sample clock (gaps, duplicated or backward times, quantised clocks, the rate fitted to the times) |
//! | [`identify`] | fit a tire's ring parameters to measured records (uses [`lm`]) |
//! | [`estimate`] | estimate Fz, slip and Fx from one revolution in real time (a specialised three-unknown solver, allocation-free, its end an [`lm::StopReason`] too): its folder holds the estimator, its `flags`, its quality thresholds and its solve |
//! | [`lateral`] | estimate the slip angle and Fy from one revolution of a lateral channel (the lateral brush fitted to its harmonics) |
//! | [`stream`] | cut a continuous stream into revolutions at the patch passages, map each to the angle domain with its own speed, and estimate it (uses [`estimate`]); its folder holds the stream, its passage detection, angle maps, signal operations (despiking, interpolation) and revolutions |
//!
//! Each module uses only those above it (flexring-testkit's `tests/module_graph.rs`). Their dense linear algebra
//! is [`crate::linalg`].

pub mod clock;
pub mod estimate;
pub mod identify;
pub mod lateral;
pub mod lm;
mod second_order;
pub mod stream;
pub mod track;
