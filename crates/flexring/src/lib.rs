//! # flexring: the real-time analytical flexible ring tire model
//!
//! This crate is the physics core of flexring. It implements the flexible ring tire model
//! (FRTM) of *"Development and experimental validation of a real-time analytical model for
//! different intelligent tire concepts"* (the paper). `docs/corrections.md` in the
//! repository says what flexring takes from it and where it departs, item by item (C1-C13),
//! each with its reason and the test that pins it. The tread band is a thin inextensible ring
//! of radius `R` on a viscoelastic foundation; its steady rolling response to the contact
//! loads is found by modal expansion in closed form.
//!
//! The crate has no I/O. It builds without `std` (`--no-default-features`, using `libm` for
//! all maths and `alloc` for the buffers made at set-up); the `std` feature (on by default)
//! adds the FFT evaluator for uniform grids, [`response::GridEvaluator`].
//!
//! ## Plan once, run many
//! 1. [`Params`] holds a tire (Table 1 of the paper, SI units) and is validated on use.
//! 2. [`Model::new`] builds the modal basis ([`modes::ModalBasis`], eq. 5) for a parameter
//!    set, a rolling speed and a number of modes, and allocates every buffer it needs.
//! 3. [`Model::solve`] takes a [`LoadCase`] (Fz, slip, load model, contact patch), builds the
//!    discrete contact loads (eqs. 8-14), projects them onto the modes and returns a
//!    [`Summary`]. It does not allocate.
//! 4. The response ([`response::ModalResponse`]) is then evaluated at any angles into
//!    buffers the caller provides: w, v and strain (eqs. 4, 15, 16), and the deformed shape.
//!
//! The slow, obviously correct triple sum of eq. 15 is kept in [`mod@reference`]; the tests check
//! the fast path against it.
//!
//! Beyond the paper: [`sensor`] turns a solved response into the time signals of a strain
//! gauge, a rim laser or an accelerometer on the inner liner (and extracts contact-patch
//! features), [`inverse::identify`] fits a tire's parameters to measured records, and
//! [`inverse::estimate`] estimates Fz, slip and Fx from one revolution of a signal, in real
//! time, and [`inverse::stream`] from a continuous stream at any speed (the revolutions cut
//! at the patch passages, each mapped to angle with its own speed, faults flagged).
//! The sweeps of the paper's last section (the many cases of a design of experiments, one
//! row each, for pre-calibration) are the std crate `flexring-sweep`, built on this one.
//!
//! ## Layout
//! The modules depend on each other one way only, in this order (each uses only those
//! above it; flexring-testkit's `tests/module_graph.rs` checks it, at every folder, and for
//! every crate of the workspace):
//!
//! | module | physics |
//! |---|---|
//! | [`error`] | the one error type |
//! | [`config`] | every default and sentinel |
//! | [`rules`] | the one table of input rules, typed constants used by every interface |
//! | [`numeric`] | numerics without physics: math, SIMD dispatch, root finders, linear algebra |
//! | [`params`] | the tire (Table 1), presets, validation |
//! | [`names`] | the unit of every name (its suffix, or a tire key's) |
//! | [`ring`] | the ring and its contact: modes, brush, loads, response, patch, tread, unilateral contact, [`Model`] |
//! | [`sensor`] | virtual sensors: [`sensor::SensorKind`], sampling, features, noise |
//! | [`inverse`] | Levenberg–Marquardt, identification, estimation, streams |
//!
//! The ring's modules keep their short paths ([`modes`], [`model`], [`response`], ...: the
//! crate root re-exports them), as do [`linalg`] and [`simd`].
//!
//! ## Frames and sign conventions
//! These hold everywhere in flexring; other docs link here.
//!
//! - **Angle φ** \[rad\] is measured in the wheel-fixed (non-rotating) frame, with φ = 0 at
//!   the centre of the contact patch. The tire rolls forward; its material moves towards
//!   increasing φ, so the tread enters the patch at the leading edge `φ_f = -φ_r < 0` and
//!   leaves it at the trailing edge `φ_r > 0` (the paper's front and rear angles). Rolling
//!   speed `V` \[m/s\] ≥ 0 and `Ω = V/R` \[rad/s\].
//! - **Wheel-fixed x/z** \[m\]: origin at the wheel centre, x forward (direction of travel),
//!   z upward. The undeformed ring point at φ is `R·(−sin φ, −cos φ)`: φ = 0 is the bottom,
//!   φ < 0 lies ahead of the centre. The outward unit vector is `e_r = (−sin φ, −cos φ)` and
//!   the unit vector towards increasing φ is `e_φ = (−cos φ, sin φ)` (rearward at the patch).
//!   The deformed point is `(R + w)·e_r + v·e_φ`.
//! - **w** \[m\], radial displacement, positive outward: the patch centre has `w < 0`.
//! - **v** \[m\], tangential displacement, positive towards increasing φ.
//! - **Loads** `q_w`, `q_v` \[N/m, per unit arc length\] and their discrete line loads
//!   `Q_w`, `Q_v` \[N/m\] (docs/corrections.md, C5) are positive along `e_r` and `e_φ`. The road
//!   pushes the ring inward, so the normal contact load is negative in this frame.
//! - **Strain** ε \[-\] is circumferential, positive in tension, at the offset `y` \[m\]
//!   measured outward from the ring's mid-surface (`y = −h/2` is the inner liner).
//! - **Slip ratio** `s` \[-\] uses the SAE/ISO sign: traction positive, braking negative.
//!   **Fx** \[N\] is the road's force on the tire along x: positive forward, so traction gives
//!   `Fx > 0`. **Fz** \[N\] > 0 is the vertical load.
//! - **τ_x** \[N/m\] is the brush model's longitudinal stress on the tire, positive forward.
//!   Eq. (10) of the paper is used with `ε_x = −s`: in adhesion
//!   `τ_x = (φ_f − φ)·k_x·ε_x = k_x·s·(φ − φ_f)`, in sliding `τ_x = −μ_d q_z sgn(ε_x) =
//!   μ_d q_z sgn(s)`. So `Fx = ∫ τ_x R dφ` has the sign of `s`.
//!
//! ## Known differences from the paper
//! Each is documented at the item that implements it; in short:
//!
//! 1. Eq. (5): the pretension term uses `σ_A = p0 b R + ρA R² Ω²` \[N\] (a force, not a
//!    stress) and the phase uses `atan2` (C1, C2).
//! 2. Mode n = 0 (rigid rotation, normalised by `1/(2π)`) is kept in v (C3).
//! 3. Eq. (16): the modal strain factor is `n³ − n`, not `n³` (C4), and, with w and the
//!    loads positive *outward* as above, the strain is `ε = −(y/R²)(w + ∂²w/∂φ²)`. This is
//!    eq. (2) with the sign that makes flattening stretch the inner liner; the paper's
//!    printed sign corresponds to loads and displacements counted positive inward (C7).
//! 4. Eq. (11): with τ_x positive forward, the loads on the ring are
//!    `q_w^TI = −τ_x sin φ` and `q_v^TI = −τ_x cos φ` (the projections of a forward force on
//!    `e_r` and `e_φ`); eq. (9) enters as `q_w^NI = −q_z / cos φ` (C8, C9).
//! 5. Eq. (14): the midpoint-rule pressure values are rescaled so that the discrete vertical
//!    load sums to Fz exactly (the unscaled sum is `Fz·(1 + 1/(2N_φ²))`; C11).
//! 6. The contact patch, which the paper takes as known, is by default the self-consistent
//!    geometric rule ([`patch::solve_geometric_patch`], C12).
//! 7. μ_s, μ_d (all presets) and INT1's k_x are not in the paper: see [`Preset`] (C13).
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

extern crate alloc;

pub mod config;
pub mod error;
pub mod inverse;
pub mod names;
pub mod numeric;
pub mod params;
pub mod ring;
pub mod rules;
pub mod sensor;

// The ring's and the numerics' modules under their short paths (`flexring::model`, ...).
pub(crate) use numeric::math;
pub use numeric::{linalg, simd};
pub use ring::{
    brush, contact, lateral, model, modes, patch, reference, response, tread, unilateral,
};

pub use contact::PatchSpec;
pub use error::Error;
pub use model::{Curves, LoadCase, LoadModel, Model, ModelConfig, PatchRule, Summary};
pub use params::{Params, Preset, Tread, TreadKind};

/// Result type of this crate.
pub type Result<T> = core::result::Result<T, Error>;

/// Converts a speed from km/h to m/s. Speeds are given in km/h at every interface (the
/// one exception to SI, see the conventions above); the physics uses m/s.
#[inline]
pub fn kmh_to_mps(kmh: f64) -> f64 {
    kmh / 3.6
}

/// Converts a speed from m/s to km/h.
#[inline]
pub fn mps_to_kmh(mps: f64) -> f64 {
    mps * 3.6
}

/// The README's Rust examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
struct ReadmeDoctests;
