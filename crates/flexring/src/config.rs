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
