//! flexring as FMI 2.0 co-simulation units (FMUs).
//!
//! - **`flexring_sensor`**, the virtual intelligent tire: inputs `fz_n`, `slip`, `speed_kmh`,
//!   `p0_pa`; parameters every tire key but `p0` (the input), `preset`, `load_model`,
//!   `sensor_offset_m`, `gravity`, `modes`, `mount_angle_rad`; outputs the readings of the
//!   three sensors at the sensor's current angle (`strain`, `dz_m`, `a_r_mps2`, `a_t_mps2`),
//!   `sensor_angle_rad`, `rim_lowering_m`, `contact_length_m`, `fx_n`. The angle integrates
//!   the speed input over each step (the inputs are held over a step, as FMI co-simulation
//!   says); the ring is re-solved when an input changes, and inside a step the response is
//!   the model's steady state. At constant inputs the outputs are `flexring signal`'s
//!   samples (the same series, summed directly at each angle instead of by chirp-z).
//! - **`flexring_estimator`**, the real-time estimator: the sensor sample stream at the
//!   communication step (the sample rate is 1/step, which must stay constant), with
//!   `speed_kmh` (integrated to the wheel angle) and `p0_pa` when known; outputs the latest
//!   revolution's `fz_n`, `fz_se_n`, `fx_n`, `slip`, `contact_length_m`, `rim_lowering_m`,
//!   `revolution_t_s`, `valid`, `flags`, `revolutions`, held until the next revolution.
//!
//! One library serves both, through FMI 2.0 ([`fmi2`]) and FMI 3.0 ([`fmi3`]):
//! `fmi2Instantiate` and `fmi3InstantiateCoSimulation` tell them apart by the GUID
//! (instantiation token) of the model description. The variable tables ([`variables`]) make both the XML and the value
//! references. `flexring fmu --out DIR` packs the FMUs ([`package`]).
//!
//! Layout, each module using only those before it: [`error`], [`version`] (the FMI
//! versions and the names of their functions), [`variables`] (tables,
//! `modelDescription.xml`), [`mod@unit`] (the instances in safe Rust), [`state`] (serialised
//! states), `runtime` (private: the components, their registry and guards, the getters,
//! setters and FMU states of both versions), [`fmi2`] and [`fmi3`] (only the C functions and
//! their C types, on the runtime; fmi3's many functions that the FMU does not provide come
//! from one macro, in its private submodule `unsupported`, which build.rs expands for
//! cbindgen), [`package`] (the `.fmu` archives).

pub mod error;
pub mod fmi2;
pub mod fmi3;
pub mod package;
mod runtime;
pub mod state;
pub mod unit;
pub mod variables;
pub mod version;

pub use error::{FmuError, Result};
pub use unit::{Instance, Phase};
pub use variables::{FmuKind, Value, VarType, model_description, model_description_fmi3};
