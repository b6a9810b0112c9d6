//! Out of the plane: the ring's lateral bending and twist, and the lateral brush that gives
//! Fy, Mz and the slip angle (issue #27, first step: the model and its contact; the
//! interfaces, sensors and estimation follow).
//!
//! ## The out-of-plane ring
//! The belt is the in-plane ring of radius `R` (the crate's
//! [frames](crate#frames-and-sign-conventions)), now also free to move along the axle and to
//! twist. `e_y = e_r × e_φ` is the axle's direction: with x forward and z up it is ISO 8855's
//! y, to the left. The unknowns, functions of φ (arc length `s = Rφ`):
//!
//! - `u` \[m\], the lateral displacement of the centreline along `e_y`;
//! - `θ` \[rad\], the twist: the section's rotation about `e_φ` (right hand), which tilts the
//!   outward normal `e_r` towards `−e_y`.
//!
//! A thin, unshearable curved beam (Love's ring) whose section rotates by `u_s` about `e_r`
//! (the slope) and by `θ` about `e_φ` has, to first order, the out-of-plane curvature and
//! the twist rate
//!
//! ```text
//! κ = u_ss − θ/R        τ = θ_s + u_s/R                                  (L1)
//! ```
//!
//! (the `1/R` terms are the ring's own curvature turning one rotation into the other). The
//! energy per unit length, with the lateral and torsional foundations of the sidewalls and
//! the inflation's pre-tension acting as a stretched string:
//!
//! ```text
//! e = ½ [EI_lat κ² + GJ τ² + T u_s² + k_y u² + k_θ θ²],   T = p0 b R         (L2)
//! ```
//!
//! - `EI_lat` \[N m²\] (`ei_lat`): bending across the belt's width;
//! - `GJ` \[N m²\] (`gj`): torsion of the belt's section;
//! - `k_y` \[N/m²\] (`k_y`): the sidewalls' lateral stiffness per unit length;
//! - `k_θ` \[N\] (`k_theta`, N m/rad per m): the sidewalls' resistance to twist;
//! - `T` \[N\]: the hoop tension of the inflated band, the in-plane model's `p0 b R`. Rolling
//!   adds the centrifugal tension `ρA V²`, and the transport of the moving material adds the
//!   inertia `−ρA V² u_ss`: they cancel, as the Ω² terms of eq. (5) do in plane, so `T` does
//!   not depend on the speed. The twist's transport inertia (`ρI_p V²`, a section's polar
//!   inertia) is left out: it is some `(h/R)²` of the terms kept.
//!
//! Rolling makes the foundations' damping act on `Ω ∂u/∂φ` (the material moves towards
//! increasing φ): `c_y = c_w k_y/k_w` and `c_θ = c_w k_θ/k_w` \[N s/m², N s\], the radial
//! foundation's relaxation time for both (a choice: flexring has no lateral damping data).
//!
//! ## Modes (closed form)
//! With `u = Re Σ U_n e^{inφ}`, `θ = Re Σ Θ_n e^{inφ}` and the loads `q_y` \[N/m\] along
//! `e_y` and `m_t` \[N m/m\] about `e_φ` expanded alike (`Q_n = (1/πR) Σ P_j e^{−inφ_j}` for
//! point loads `P_j` \[N\], half that at n = 0), each mode is a 2×2 system, from (L2):
//!
//! ```text
//! [K_uu + inΩ c_y   K_uθ          ] [U_n]   [Q_n]
//! [K_uθ             K_θθ + inΩ c_θ] [Θ_n] = [M_n]                         (L3)
//!
//! K_uu = EI_lat n⁴/R⁴ + GJ n²/R⁴ + T n²/R² + k_y
//! K_uθ = (EI_lat + GJ) n²/R³
//! K_θθ = EI_lat/R² + GJ n²/R² + k_θ
//! ```
//!
//! n = 1 with `θ = −u/R` is the ring's rigid tilt: only the foundations and `T` resist it.
//! [`LateralRing`] holds the inverse `H_n` of each mode's matrix (plan once).
//!
//! ## What couples to the in-plane solution
//! To first order, only the contact pressure `q_z(φ)`: the in-plane solve (the paper's
//! parabola or the unilateral contact) gives the patch and `q_z`, on which the lateral brush
//! works; the lateral loads do not change the in-plane ring. The longitudinal stress of
//! the in-plane solve is the pure-slip one: under combined slip the lateral brush reports
//! its own (reduced) Fx, but the in-plane ring is still loaded by the pure-slip τ_x (a
//! second-order departure, stated in docs/model.md).
//!
//! ## The lateral brush with a flexible carcass
//! See [`LateralContact`]: the bristles' base moves with the carcass's lateral deflection in
//! the patch, their tips stick to the road from the leading edge, and one friction limit
//! bounds the resultant of the longitudinal and lateral stresses.
//!
//! ## Signs (ISO 8855), once
//! The slip angle α \[rad\] is the angle from the wheel's x axis to its centre's velocity,
//! positive counter-clockwise seen from above (the wheel moving to its left). Fy \[N\] is
//! the road's force on the tire along y (left): a positive α gives `Fy < 0`. Mz \[N m\] is
//! the moment about z (up): a positive α gives `Mz > 0` (it turns the wheel towards its
//! velocity: self-aligning). The cornering stiffness `C_α = −∂Fy/∂α` at α = 0 and the
//! pneumatic trail `t_p = −Mz/Fy` (the small-α limit at α = 0) are positive.

mod contact;
mod params;
mod ring;

pub use contact::{LateralContact, LateralSummary};
pub use params::{LATERAL_KEYS, LateralParams};
pub use ring::{KernelTable, LateralRing};
