//! Every default and sentinel of flexring, in one place: each interface (Rust, the CLI,
//! Python, C, the FMUs) takes its defaults from here.

/// The effective Young's modulus of a passenger-car tread \[Pa\]: a rubber of about 6 MPa
/// (Shore A 60-65), with about 30 % groove void, which leaves some 4 MPa over the whole
/// footprint. The presets' `e_t`.
pub const TREAD_MODULUS_PA: f64 = 4.0e6;

/// Poisson's ratio of tread rubber \[-\]: nearly incompressible. The presets' `nu_t`.
pub const TREAD_POISSON: f64 = 0.45;

/// The non-skid depth of a new passenger-car tread \[m\]. The presets' `t_t`.
pub const TREAD_THICKNESS_M: f64 = 0.008;

/// The value of `k_t` that means "no Winkler tread: the tread is the elastic layer of `e_t`,
/// `nu_t`, `t_t`" (the presets' tread, and what a tire that does not give `k_t` gets).
pub const TREAD_FROM_LAYER: f64 = 0.0;

/// The factor of the converged mode rule `M = max(CONVERGED_MIN_MODES, ⌈8 n*⌉)`,
/// `n* = √(p0·b·R³/EI)` ([`crate::modes::converged_modes`]; BENCHMARKS.md, "Converged
/// defaults": 6 n* did not converge INT2's compressive peaks, 8 n* does with margin).
pub const CONVERGED_FACTOR: f64 = 8.0;

/// The least number of modes of the converged rule.
pub const CONVERGED_MIN_MODES: usize = 120;

/// Highest mode number a modal basis accepts: far above what a smooth contact load needs
/// (30), and enough for the point-load convergence studies (≈ 2000).
pub const MAX_MODES: usize = 20_000;

/// The most samples a planned sensor record may have (`flexring signal`, Python's `signal`,
/// a sensor plan): 10 million, some 17 minutes at 10 kHz. The CLI holds a record in memory
/// with its text (about 170 bytes a sample), so this keeps `signal` within some 1.7 GB.
pub const MAX_RECORD_SAMPLES: usize = 10_000_000;

/// The largest rim lowering a solve may report, as a share of the radius: beyond a quarter
/// of the radius the ring's deflection is far outside the small-displacement theory the
/// model is (eq. 1 linearises about the circle; a passenger tire lowers by 5-10 % of R at
/// its rated load). A solve beyond it is an error ([`crate::Error::BeyondLinearRange`]).
pub const MAX_RIM_LOWERING_OVER_RADIUS: f64 = 0.25;

/// A number of modes of 0 means "the converged rule for this tire" (the C ABI's, the FMUs'
/// `modes`, [`crate::inverse::estimate::EstimatorConfig::patch_modes`];
/// [`crate::modes::resolve_modes`]).
pub const MODES_CONVERGED: usize = 0;

/// The load steps N_φ of the paper's discrete brush (eq. 14) at the paper's 30 modes; the
/// converged rule takes more with more modes ([`crate::modes::load_steps_for`]).
pub const LOAD_STEPS: usize = 100;

/// The modes of the paper's figures (section 3), [`crate::ModelConfig::default`].
pub const PAPER_MODES: usize = 30;

/// The harmonics the estimator compares.
pub const HARMONICS: usize = 30;

/// The estimator's patch table's load range \[N\].
pub const PATCH_TABLE_FZ_N: [f64; 2] = [100.0, 10_000.0];

/// The longest revolution the one-revolution estimator takes, in samples.
pub const MAX_REVOLUTION_SAMPLES: usize = 200_000;

/// The pressures a stream with a TPMS reading may be estimated at, as fractions of the
/// tire's `p0`: its tables are made over `[0.5 p0, 1.5 p0]`.
pub const PRESSURE_RANGE: [f64; 2] = [0.5, 1.5];

/// [`PRESSURE_RANGE`] for a tire of inflation pressure `p0` \[Pa\].
pub fn pressure_range_pa(p0: f64) -> [f64; 2] {
    [PRESSURE_RANGE[0] * p0, PRESSURE_RANGE[1] * p0]
}

/// The lowest speed a stream follows \[km/h\] (it sizes the buffers).
pub const MIN_SPEED_KMH: f64 = 10.0;

/// The largest longitudinal acceleration of the wheel a stream accepts \[m/s²\] (1.5 g):
/// beyond, a revolution is flagged `speed_change`.
pub const MAX_ACCELERATION_MPS2: f64 = 15.0;

/// The vertical load of the built-in default case \[N\] (`flexring simulate` with no
/// options, [`crate::LoadCase::default`], the sweep's and Python's default `fz_n`).
pub const FZ_N: f64 = 3000.0;

/// What is said when a speed-dependent output is asked of an undamped tire
/// ([`crate::Params::is_undamped`]).
pub const UNDAMPED_NOTE: &str = "the tire is undamped (c_w = c_v = 0, as every preset): its \
     steady deformation and forces do not depend on the rolling speed (the speed terms cancel \
     in eq. 5); give it a damping (--damped, each preset's documented foundation damping, or \
     --set c_w=...,c_v=...) for a speed that matters";

/// The value of an out-of-plane key (`ei_lat`, `gj`, `k_y`, `k_theta`, `k_y_tread`) that
/// means "derived from the in-plane keys" ([`crate::Params::lateral_defaults`]): what a
/// tire file written before they existed, or a C struct that leaves them zero, gets.
pub const LATERAL_DERIVED: f64 = 0.0;

/// Poisson's ratio of the belt's section for the derived torsional stiffness
/// `gj = 2·ei/(1 + ν)` (a thin rectangle of the in-plane section's material,
/// [`crate::Params::lateral_defaults`]).
pub const BELT_POISSON: f64 = 0.3;

/// The lateral foundation's share of the radial one, `k_y = 0.5·k_w`: a passenger tire's
/// lateral stiffness is about half its vertical one
/// ([`crate::Params::lateral_defaults`]).
pub const LATERAL_FOUNDATION_SHARE: f64 = 0.5;

/// The modes of the out-of-plane ring's contact kernel ([`crate::ring::lateral`]): its
/// point compliance falls as n⁻⁴, so the series is converged to some 1e-8 here.
pub const LATERAL_MODES: usize = 256;

/// How far the speed moves, as a share of the one planned, before a damped tire's lateral
/// brush is re-planned (its ring depends on the speed through the rolling damping `c_w`
/// only; some 8 Mflop a re-plan): the stream's lateral estimator and the sensor FMU.
pub const LATERAL_REPLAN_SPEED_SHARE: f64 = 0.02;

/// The most load points of the lateral brush ([`crate::lateral::LateralContact`]): its
/// dense system is `n²` numbers, four such buffers.
pub const LATERAL_MAX_POINTS: usize = 1200;
