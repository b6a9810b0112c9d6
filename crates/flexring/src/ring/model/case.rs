//! What a load case is and what it gives: the load model, the model's configuration, the
//! load case, the patch rule and the summary.

use crate::contact::PatchSpec;
use crate::{Error, Params, Result};

/// How the contact force is applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum LoadModel {
    /// The paper's model: the parabolic pressure and brush stress over the patch, in N_φ load
    /// steps (eqs. 8-14).
    Distributed,
    /// A single concentrated force at φ = 0 (eqs. 3-4): Fz and the brush Fx of the same
    /// patch, lumped.
    Concentrated,
    /// The default of every command and binding: the pressure of a patch that sits on the
    /// road through the tread ([`crate::unilateral`]), with the brush stress on it; the patch
    /// is found, not set.
    Unilateral,
}

impl Default for LoadModel {
    /// [`LoadModel::DEFAULT`].
    fn default() -> Self {
        LoadModel::DEFAULT
    }
}

/// Set-up of a [`crate::Model`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelConfig {
    /// Rolling speed \[km/h\] ≥ 0.
    pub speed_kmh: f64,
    /// Highest mode number kept (the paper's "number of modes"; mode 0 is always added).
    pub modes: usize,
    /// Number of load steps N_φ of the discrete approach (eq. 14).
    pub load_steps: usize,
}

impl ModelConfig {
    /// The converged set-up for a tire at `speed_kmh`: the modes of
    /// [`crate::modes::converged_modes`] and the load steps of
    /// [`crate::modes::load_steps_for`] (strain within 0.5 % of a 2000-mode result, peak
    /// angles within 2 mrad). The default of every command and binding; [`ModelConfig::default`]
    /// keeps the paper's 30 modes.
    pub fn converged(params: &Params, speed_kmh: f64) -> ModelConfig {
        let modes = crate::modes::converged_modes(params).0;
        ModelConfig {
            speed_kmh,
            modes,
            load_steps: crate::modes::load_steps_for(modes),
        }
    }
}

impl ModelConfig {
    /// The set-up of every command and binding: `modes` and `load_steps` if given, else the
    /// converged rule ([`ModelConfig::converged`]) and [`crate::modes::load_steps_for`] of the
    /// modes.
    pub fn converged_with(
        params: &Params,
        speed_kmh: f64,
        modes: Option<usize>,
        load_steps: Option<usize>,
    ) -> ModelConfig {
        let modes = modes.unwrap_or_else(|| crate::modes::converged_modes(params).0);
        ModelConfig {
            speed_kmh,
            modes,
            load_steps: load_steps.unwrap_or(crate::modes::load_steps_for(modes)),
        }
    }
}

impl Default for ModelConfig {
    /// At rest, 30 modes, 100 load steps: the paper's section 3 settings.
    fn default() -> Self {
        ModelConfig {
            speed_kmh: 0.0,
            modes: crate::config::PAPER_MODES,
            load_steps: crate::config::LOAD_STEPS,
        }
    }
}

/// One load case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadCase {
    /// Vertical load Fz \[N\] > 0.
    pub fz_n: f64,
    /// Slip ratio s \[-\] in \[−1, 1\], SAE/ISO sign (traction positive).
    pub slip: f64,
    /// Distributed or concentrated.
    pub load: LoadModel,
    /// How the patch is set.
    pub patch: PatchSpec,
}

impl Default for LoadCase {
    /// 3000 N, free rolling, the default load model (unilateral), the patch its own.
    fn default() -> Self {
        LoadCase {
            fz_n: crate::config::FZ_N,
            slip: 0.0,
            load: LoadModel::default(),
            patch: PatchSpec::Geometric,
        }
    }
}

/// How the patch of a solve was set (the kind of [`PatchSpec`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum PatchRule {
    /// The self-consistent geometric rule.
    Geometric,
    /// A given half-angle.
    HalfAngle,
    /// A given contact length.
    Length,
    /// Found by the unilateral contact (where the pressure is positive).
    Contact,
}

impl PatchRule {
    /// The rule of a patch specification.
    pub fn of(spec: PatchSpec) -> PatchRule {
        match spec {
            PatchSpec::Geometric => PatchRule::Geometric,
            PatchSpec::HalfAngle(_) => PatchRule::HalfAngle,
            PatchSpec::Length(_) => PatchRule::Length,
        }
    }

    /// Its name in files: `geometric`, `half_angle`, `length`.
    pub fn name(self) -> &'static str {
        match self {
            PatchRule::Geometric => "geometric",
            PatchRule::HalfAngle => "half_angle",
            PatchRule::Length => "length",
            PatchRule::Contact => "contact",
        }
    }
}

impl LoadModel {
    /// The default of every command and binding: the unilateral contact (the physical one;
    /// the paper's parabola is `Distributed`).
    pub const DEFAULT: LoadModel = LoadModel::Unilateral;

    /// The load model of a case when the caller may not name one: `given`, else the paper's
    /// parabola when a patch is given (only the paper's models take a patch; the unilateral
    /// contact finds its own), else [`LoadModel::DEFAULT`]. Every interface resolves its
    /// load keyword by this.
    pub fn of_case(given: Option<LoadModel>, patch: PatchSpec) -> LoadModel {
        match (given, patch) {
            (Some(l), _) => l,
            (None, PatchSpec::Geometric) => LoadModel::DEFAULT,
            (None, _) => LoadModel::Distributed,
        }
    }

    /// Every load model.
    pub const ALL: [LoadModel; 3] = [
        LoadModel::Distributed,
        LoadModel::Concentrated,
        LoadModel::Unilateral,
    ];

    /// The load model of a name (see [`LoadModel::name`]).
    pub fn from_name(name: &str) -> Option<LoadModel> {
        LoadModel::ALL.into_iter().find(|l| l.name() == name)
    }

    /// Its name on the command line and in files: `distributed`, `concentrated`,
    /// `unilateral`.
    pub const fn name(self) -> &'static str {
        match self {
            LoadModel::Distributed => "distributed",
            LoadModel::Concentrated => "concentrated",
            LoadModel::Unilateral => "unilateral",
        }
    }

    /// Its integer code in the C ABI and the FMUs' `load_model`: 0 unilateral (the default,
    /// so that a zero-initialised value is the default), 1 distributed, 2 concentrated.
    pub const fn code(self) -> i32 {
        match self {
            LoadModel::Unilateral => 0,
            LoadModel::Distributed => 1,
            LoadModel::Concentrated => 2,
        }
    }

    /// One line naming every code, for messages and docs: `0 unilateral, 1 distributed,
    /// 2 concentrated`.
    pub const CODES: &'static str = "0 unilateral, 1 distributed, 2 concentrated";
}

impl TryFrom<i32> for LoadModel {
    type Error = Error;

    /// The load model of a code ([`LoadModel::code`]).
    fn try_from(code: i32) -> Result<LoadModel> {
        LoadModel::ALL
            .into_iter()
            .find(|l| l.code() == code)
            .ok_or(Error::InvalidInput {
                name: "load_model",
                value: code as f64,
                reason: "the load model's code is 0 unilateral, 1 distributed or 2 concentrated",
            })
    }
}

/// What a solve reports. With the `serde` feature its field names are the JSON keys of
/// `flexring simulate --format json` (the `summary` object).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Summary {
    /// Requested vertical load Fz \[N\].
    pub fz_n: f64,
    /// Vertical resultant of the applied loads \[N\] (equals Fz: equilibrium).
    pub fz_integrated_n: f64,
    /// Longitudinal force `Fx = ∫ τ_x R dφ` \[N\], positive forward.
    pub fx_n: f64,
    /// Slip ratio \[-\].
    pub slip: f64,
    /// Patch half-angle φ_r \[rad\]: half the angle between the edges.
    pub patch_half_angle_rad: f64,
    /// Leading edge of the patch \[rad\] (< 0): `−φ_r` for the paper's models, where the
    /// pressure starts for the unilateral one.
    pub patch_lead_rad: f64,
    /// Trailing edge of the patch \[rad\] (> 0).
    pub patch_trail_rad: f64,
    /// Contact length on the road \[m\]: `2 R sin φ_r` for the paper's models (the chord of the
    /// undeformed circle), the road-plane extent of the deformed edges for the unilateral one.
    pub contact_length_m: f64,
    /// Rim lowering \[m\]: the radial deflection at the patch centre `−w(0)` for the paper's
    /// models, the road's position δ for the unilateral one (deflection plus tread
    /// compression).
    pub rim_lowering_m: f64,
    /// Iterations of the geometric patch solve (0 when the patch was given).
    pub patch_iterations: usize,
    /// Highest mode number.
    pub modes: usize,
    /// Load steps N_φ (1 for the concentrated model; for the unilateral one, the points of
    /// its grid in contact).
    pub load_steps: usize,
    /// Rolling speed \[km/h\].
    pub speed_kmh: f64,
    /// Load model used.
    pub load: LoadModel,
    /// How the patch was set.
    pub patch_rule: PatchRule,
    /// The centre of the road's vertical pressure along the road \[m\], positive forward:
    /// `x_c = Σ q_i x_i R Δφ / Fz` with `x_i = −(R_f + w) sin φ_i − (v + t'β) cos φ_i` the
    /// deformed road face's x at the grid point (radius R_f, offset t' from the belt). Zero
    /// for the paper's models (their pressure is symmetric by construction) and without
    /// damping; with damping at speed the unilateral contact's pressure moves forward.
    pub pressure_centre_m: f64,
    /// The moment of the road's vertical force about the wheel centre, `M_y = Fz·x_c`
    /// \[N m\], positive when it opposes the rolling (the pressure centre ahead of the
    /// wheel centre): the rolling-resistance moment.
    pub my_nm: f64,
    /// The rolling-resistance coefficient `M_y/(Fz R_l) = x_c/R_l` \[-\], with the loaded
    /// radius `R_l = R_f − δ` (the wheel centre's height over the road).
    pub rolling_resistance: f64,
}
