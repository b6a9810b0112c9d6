//! What a sweep computes for a case: its options, its row and the row's columns.

use flexring::LoadModel;
use flexring::sensor::{Features, SensorKind};

/// What a sweep computes beyond the summary, and how.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepOptions {
    /// The contact load model.
    pub load: LoadModel,
    /// Highest mode number (default: the converged rule of each case's tire).
    pub modes: Option<usize>,
    /// Load steps (default: from the modes).
    pub load_steps: Option<usize>,
    /// Strain and sensor offset from the mid-surface \[m\] (default: the inner liner, −h/2).
    pub sensor_offset_m: Option<f64>,
    /// Sample one revolution of this sensor (as `flexring signal`: mounted at −π, no
    /// gravity, no noise); its features come with it.
    pub signal: Option<SensorKind>,
    /// The contact-patch features ([`flexring::sensor::extract_features`]) of a revolution of
    /// `signal`, or of the strain gauge when no signal is given.
    pub features: bool,
    /// Sample rate of the signal \[Hz\].
    pub sample_rate_hz: f64,
    /// Points of the w/v/strain curves on `[−π, π)` (0: none).
    pub curves_points: usize,
}

impl Default for SweepOptions {
    /// The default load model (unilateral), converged modes, the summary only; 10 kHz if a
    /// signal is asked.
    fn default() -> Self {
        SweepOptions {
            load: LoadModel::default(),
            modes: None,
            load_steps: None,
            sensor_offset_m: None,
            signal: None,
            features: false,
            sample_rate_hz: 10_000.0,
            curves_points: 0,
        }
    }
}

impl SweepOptions {
    /// The sensor sampled, if any: the signal's, or the strain gauge for the features.
    pub fn sampled(&self) -> Option<SensorKind> {
        self.signal.or(self.features.then_some(SensorKind::Strain))
    }
}

/// The outputs of one case.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SweepRow {
    /// Vertical load \[N\].
    pub fz_n: f64,
    /// Slip ratio \[-\] (solved for when the case gives `fx_n`).
    pub slip: f64,
    /// Rolling speed \[km/h\].
    pub speed_kmh: f64,
    /// Longitudinal force \[N\].
    pub fx_n: f64,
    /// Slip stiffness `∂Fx/∂s` at the case \[N\] (of the discrete brush, exact).
    pub cx_n: f64,
    /// Contact length \[m\].
    pub contact_length_m: f64,
    /// Rim lowering \[m\].
    pub rim_lowering_m: f64,
    /// Patch half-angle \[rad\].
    pub patch_half_angle_rad: f64,
    /// Leading edge \[rad\].
    pub patch_lead_rad: f64,
    /// Trailing edge \[rad\].
    pub patch_trail_rad: f64,
    /// The tensile peak of the strain at the sensor offset \[-\] (a maximum of the modal
    /// series, found to about 1e-13 rad).
    pub peak_strain: f64,
    /// Its angle \[rad\].
    pub peak_strain_rad: f64,
    /// The compressive peak before the patch centre \[-\].
    pub compressive_peak_entry: f64,
    /// Its angle \[rad\].
    pub compressive_peak_entry_rad: f64,
    /// The compressive peak after the patch centre \[-\].
    pub compressive_peak_exit: f64,
    /// Its angle \[rad\].
    pub compressive_peak_exit_rad: f64,
    /// Highest mode number of the case's model.
    pub modes: usize,
    /// Load steps of its model.
    pub load_steps: usize,
    /// The features of the sampled revolution, when asked.
    pub features: Option<Features>,
    /// The lateral brush's results, when the case has a slip angle.
    pub lateral: Option<flexring::lateral::LateralSummary>,
}

/// The names of [`SweepRow::values`], in order.
pub const ROW_COLUMNS: [&str; 18] = [
    "fz_n",
    "slip",
    "speed_kmh",
    "fx_n",
    "cx_n",
    "contact_length_m",
    "rim_lowering_m",
    "patch_half_angle_rad",
    "patch_lead_rad",
    "patch_trail_rad",
    "peak_strain",
    "peak_strain_rad",
    "compressive_peak_entry",
    "compressive_peak_entry_rad",
    "compressive_peak_exit",
    "compressive_peak_exit_rad",
    "modes",
    "load_steps",
];

/// The names of [`SweepRow::feature_values`], in order: `features_` and the key of
/// [`Features`].
pub const FEATURE_COLUMNS: [&str; 9] = [
    "features_entry_t_s",
    "features_exit_t_s",
    "features_entry_angle_rad",
    "features_exit_angle_rad",
    "features_contact_length_m",
    "features_peak_strain",
    "features_compressive_peak_entry",
    "features_compressive_peak_exit",
    "features_peak_to_peak_a_r_mps2",
];

/// The names of [`SweepRow::lateral_values`], in order: the columns a sweep with a
/// `slip_angle_rad` axis adds.
pub const LATERAL_COLUMNS: [&str; 7] = [
    "slip_angle_rad",
    "fy_n",
    "mz_nm",
    "pneumatic_trail_m",
    "cornering_stiffness_n_per_rad",
    "aligning_stiffness_nm_per_rad",
    "fx_combined_n",
];

impl SweepRow {
    /// The values of [`LATERAL_COLUMNS`] (NaN without a slip angle).
    pub fn lateral_values(&self) -> [f64; 7] {
        let Some(l) = self.lateral else {
            return [f64::NAN; 7];
        };
        [
            l.slip_angle_rad,
            l.fy_n,
            l.mz_nm,
            l.pneumatic_trail_m,
            l.cornering_stiffness_n_per_rad,
            l.aligning_stiffness_nm_per_rad,
            l.fx_combined_n,
        ]
    }

    /// The values of [`ROW_COLUMNS`] (counts as floats).
    pub fn values(&self) -> [f64; 18] {
        [
            self.fz_n,
            self.slip,
            self.speed_kmh,
            self.fx_n,
            self.cx_n,
            self.contact_length_m,
            self.rim_lowering_m,
            self.patch_half_angle_rad,
            self.patch_lead_rad,
            self.patch_trail_rad,
            self.peak_strain,
            self.peak_strain_rad,
            self.compressive_peak_entry,
            self.compressive_peak_entry_rad,
            self.compressive_peak_exit,
            self.compressive_peak_exit_rad,
            self.modes as f64,
            self.load_steps as f64,
        ]
    }

    /// The values of [`FEATURE_COLUMNS`] (`None` where the sensor has no such feature, or no
    /// features were asked).
    pub fn feature_values(&self) -> [Option<f64>; 9] {
        let Some(f) = self.features else {
            return [None; 9];
        };
        [
            Some(f.entry_t_s),
            Some(f.exit_t_s),
            Some(f.entry_angle_rad),
            Some(f.exit_angle_rad),
            Some(f.contact_length_m),
            f.peak_strain,
            f.compressive_peak_entry,
            f.compressive_peak_exit,
            f.peak_to_peak_a_r_mps2,
        ]
    }
}

/// The most list values one case may carry (8 MB), so that a block of [`crate::WARM_BLOCK`]
/// cases stays within 512 MB: every interface's sweep is refused beyond it
/// ([`crate::Sweep::run`], [`crate::SweepWorker::new`]).
pub const MAX_LIST_VALUES: usize = 1_000_000;
