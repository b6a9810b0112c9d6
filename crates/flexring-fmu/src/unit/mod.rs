//! The two co-simulation units in safe Rust: an [`Instance`] holds the variable values, the
//! FMI state machine and, once initialised, the model ([`SensorUnit`]) or the stream
//! estimator ([`EstimatorUnit`]). The `extern "C"` layer ([`crate::fmi2`], [`crate::fmi3`])
//! only converts pointers and statuses.
//!
//! | module | what |
//! |---|---|
//! | [`sensor`] | the sensor FMU's unit: the model at the sensor's angle |
//! | [`estimator`] | the estimator FMU's unit: the stream estimator |
//!
//! Each uses only this module's set-up; both are re-exported here.

pub mod estimator;
pub mod sensor;

pub use estimator::{EstimatorUnit, INVALID_FLAGS, MAX_HISTORY_STEPS};
pub(crate) use sensor::SensorReplay;
pub use sensor::SensorUnit;

use crate::error::{FmuError, Result};
use crate::variables::{
    Causality, FmuKind, Value, VarType, Variable, index_of, tire_keys, value_reference, variables,
};
use crate::version::{FmiFunction, FmiVersion};
use flexring::sensor::SensorKind;
use flexring::{LoadModel, Params, Preset};

/// Where an instance is in the co-simulation state machine (named after FMI 2.0's calls;
/// FMI 3.0's co-simulation without event mode has the same steps).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// After `fmi2Instantiate` or `fmi2Reset`: parameters and inputs may be set.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    Initialization,
    /// Stepping: inputs may be set, `fmi2DoStep` called.
    StepComplete,
    /// After `fmi2Terminate`.
    Terminated,
    /// A step failed: only getting values, `fmi2Reset` and `fmi2FreeInstance` remain.
    Failed,
}

impl Phase {
    /// When a call is refused in this phase, in the terms of FMI `version`.
    fn describe(self, version: FmiVersion) -> &'static str {
        match (self, version) {
            (Phase::Instantiated, _) => "before initialisation",
            (Phase::Initialization, _) => "in initialisation mode",
            (Phase::StepComplete, _) => "while stepping",
            (Phase::Terminated, FmiVersion::V2) => "after fmi2Terminate",
            (Phase::Terminated, FmiVersion::V3) => "after fmi3Terminate",
            (Phase::Failed, FmiVersion::V2) => "after a failed step (call fmi2Reset)",
            (Phase::Failed, FmiVersion::V3) => "after a failed step (call fmi3Reset)",
        }
    }
}

/// The resolved set-up common to both units.
#[derive(Debug, Clone)]
struct Setup {
    params: Params,
    sensor_offset_m: f64,
    /// The gauge's lateral offset \[m\] (the sensor FMU's; 0 for the estimator).
    sensor_offset_lat_m: f64,
    load: LoadModel,
    gravity: bool,
}

/// One FMU instance.
#[derive(Debug, Clone)]
pub struct Instance {
    kind: FmuKind,
    /// The FMI version whose functions the messages name.
    version: FmiVersion,
    table: std::sync::Arc<Vec<Variable>>,
    values: Vec<Value>,
    explicit: Vec<bool>,
    phase: Phase,
    start_time_s: f64,
    time_s: f64,
    unit: Option<Unit>,
    /// The value references of the inputs `fz_n`, `slip`, `speed_kmh`, `p0_pa`,
    /// `slip_angle_rad` (None where the FMU has no such input), found once.
    inputs: [Option<usize>; 5],
    /// The value references of the outputs, in the table's order (the order the units give
    /// them in), found once.
    outputs: Vec<usize>,
    /// The tire's pressure once resolved \[Pa\]: what an unset `p0_pa` input means.
    tire_p0_pa: f64,
}

#[derive(Debug, Clone)]
enum Unit {
    Sensor(Box<SensorUnit>),
    Estimator(Box<EstimatorUnit>),
}

impl Instance {
    /// A new instance of `kind` with every variable at its start value; its messages name
    /// the FMI 2 functions ([`Instance::for_version`] for another version).
    pub fn new(kind: FmuKind) -> Instance {
        Instance::for_version(kind, FmiVersion::V2)
    }

    /// A new instance of `kind` whose messages name the functions of FMI `version`.
    pub fn for_version(kind: FmuKind, version: FmiVersion) -> Instance {
        let table = std::sync::Arc::new(variables(kind));
        let values = table.iter().map(|v| v.start.clone()).collect();
        let explicit = vec![false; table.len()];
        let input =
            |name: &str| index_of(&table, name).filter(|&i| table[i].causality == Causality::Input);
        let inputs = [
            input("fz_n"),
            input("slip"),
            input("speed_kmh"),
            input("p0_pa"),
            input("slip_angle_rad"),
        ];
        let outputs = (0..table.len())
            .filter(|&i| table[i].causality == Causality::Output)
            .collect();
        Instance {
            kind,
            version,
            table,
            values,
            explicit,
            phase: Phase::Instantiated,
            start_time_s: 0.0,
            time_s: 0.0,
            unit: None,
            inputs,
            outputs,
            tire_p0_pa: f64::NAN,
        }
    }

    /// An instance of `kind` set up at time 0 and initialised with the named `values` (the
    /// FMI calls a master makes, for Rust callers, tests and benches).
    pub fn initialised(kind: FmuKind, values: &[(&str, Value)]) -> Result<Instance> {
        let mut i = Instance::new(kind);
        i.setup_experiment(0.0)?;
        i.enter_initialization()?;
        for (name, v) in values {
            let vr = value_reference(kind, name).ok_or_else(|| FmuError::InvalidValue {
                name: "variable",
                value: (*name).to_string(),
                reason: format!("no such variable of {}", kind.model_identifier()),
            })?;
            i.set(vr, v.clone())?;
        }
        i.exit_initialization()?;
        Ok(i)
    }

    /// The FMU this is an instance of.
    pub fn kind(&self) -> FmuKind {
        self.kind
    }

    /// The FMI version whose functions the messages name.
    pub fn version(&self) -> FmiVersion {
        self.version
    }

    /// Makes the messages name the functions of FMI `version` (an FMU state set into an
    /// instance of the other version speaks the instance's).
    pub(crate) fn set_version(&mut self, version: FmiVersion) {
        self.version = version;
    }

    /// The state machine's phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The current communication point \[s\].
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// `fmi2Reset`: back to the state after instantiation (of the same FMI version).
    pub fn reset(&mut self) {
        *self = Instance::for_version(self.kind, self.version);
    }

    /// The error of `function` called in the current phase.
    fn state_error(&self, function: FmiFunction) -> FmuError {
        FmuError::State {
            function: function.name(self.version),
            state: self.phase.describe(self.version),
        }
    }

    /// `fmi2SetupExperiment`'s start time.
    pub fn setup_experiment(&mut self, start_time_s: f64) -> Result<()> {
        if self.phase != Phase::Instantiated {
            return Err(self.state_error(FmiFunction::SetupExperiment));
        }
        if !start_time_s.is_finite() {
            return Err(FmuError::InvalidValue {
                name: "startTime",
                value: format!("{start_time_s}"),
                reason: "the start time must be finite".into(),
            });
        }
        self.start_time_s = start_time_s;
        self.time_s = start_time_s;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&mut self) -> Result<()> {
        if self.phase != Phase::Instantiated {
            return Err(self.state_error(FmiFunction::EnterInitializationMode));
        }
        self.phase = Phase::Initialization;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: resolves the parameters, builds the unit and computes
    /// the outputs at the start time.
    pub fn exit_initialization(&mut self) -> Result<()> {
        if self.phase != Phase::Initialization {
            return Err(self.state_error(FmiFunction::ExitInitializationMode));
        }
        let unit = self.build()?;
        self.unit = Some(unit);
        self.phase = Phase::StepComplete;
        self.refresh_outputs()?;
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<()> {
        match self.phase {
            Phase::StepComplete | Phase::Failed => {
                self.phase = Phase::Terminated;
                Ok(())
            }
            _ => Err(self.state_error(FmiFunction::Terminate)),
        }
    }

    fn real(&self, name: &str) -> f64 {
        match index_of(&self.table, name).map(|i| &self.values[i]) {
            Some(Value::Real(x)) => *x,
            _ => f64::NAN,
        }
    }

    fn integer(&self, name: &str) -> i32 {
        match index_of(&self.table, name).map(|i| &self.values[i]) {
            Some(Value::Integer(x)) => *x,
            _ => 0,
        }
    }

    fn boolean(&self, name: &str) -> bool {
        matches!(
            index_of(&self.table, name).map(|i| &self.values[i]),
            Some(Value::Boolean(true))
        )
    }

    /// Writes the value of the variable `name` (the resolved parameters, at initialisation).
    fn set_named(&mut self, name: &str, value: Value) {
        if let Some(i) = index_of(&self.table, name) {
            self.values[i] = value;
        }
    }

    /// Whether the Real `name` was given a value of its own: set, and not to its start
    /// value. A tire key at its start value (Table 2's) means "the preset's": an importer
    /// that writes every start value, as block dialogs do, with `preset = "int1"` got a
    /// mixed tire (#25 item 2).
    fn given(&self, name: &str) -> bool {
        index_of(&self.table, name)
            .is_some_and(|i| self.explicit[i] && self.values[i] != self.table[i].start)
    }

    /// The parameters: the preset's values, overridden by those set explicitly, the
    /// pressure from the input `p0_pa`. Written back, so that getting a parameter gives
    /// the value the run uses.
    fn resolve(&mut self) -> Result<Setup> {
        let preset = match index_of(&self.table, "preset").map(|i| &self.values[i]) {
            Some(Value::String(s)) => Preset::from_name(s).map_err(|_| FmuError::InvalidValue {
                name: "preset",
                value: s.clone(),
                reason: "no such preset: table2, int1 or int2".into(),
            })?,
            _ => crate::variables::DEFAULT_PRESET,
        };
        let mut params = preset.params();
        for (key, _) in tire_keys() {
            if self.given(key) {
                params.set(key, self.real(key))?;
            }
        }
        // The pressure: the input once given a pressure of its own (> 0, not its start
        // value), else the preset's.
        if self.given("p0_pa") && self.real("p0_pa") > 0.0 {
            params.set("p0", self.real("p0_pa"))?;
        }
        params.validate()?;
        self.tire_p0_pa = params.p0;
        self.set_named("p0_pa", Value::Real(params.p0));
        for (key, _) in tire_keys() {
            let v = params.get(key)?;
            self.set_named(key, Value::Real(v));
        }
        // The offset's start value is Table 2's inner liner (−h/2): at it, the preset's.
        let sensor_offset_m = if self.given("sensor_offset_m") {
            self.real("sensor_offset_m")
        } else {
            params.inner_liner_offset()
        };
        params.check_sensor_offset(sensor_offset_m)?;
        self.set_named("sensor_offset_m", Value::Real(sensor_offset_m));
        let sensor_offset_lat_m = match index_of(&self.table, "sensor_offset_lat_m") {
            Some(_) => flexring::sensor::lateral::check_pair_offset(
                &params,
                self.real("sensor_offset_lat_m"),
            )?,
            None => 0.0,
        };
        let load = load_model(self.integer("load_model"))?;
        Ok(Setup {
            params,
            sensor_offset_m,
            sensor_offset_lat_m,
            load,
            gravity: self.boolean("gravity"),
        })
    }

    fn build(&mut self) -> Result<Unit> {
        let setup = self.resolve()?;
        Ok(match self.kind {
            FmuKind::Sensor => {
                let modes = match self.integer("modes") {
                    0 => None,
                    m if m > 0 => Some(m as usize),
                    m => {
                        return Err(FmuError::InvalidValue {
                            name: "modes",
                            value: m.to_string(),
                            reason: "the number of modes is positive, or 0 for the converged rule"
                                .into(),
                        });
                    }
                };
                let inputs = self.sensor_inputs();
                let mount = flexring::rules::MOUNT_ANGLE_RAD.check(self.real("mount_angle_rad"))?;
                let unit = SensorUnit::new(setup, modes, mount, inputs, self.time_s)?;
                // The modes the rule chose, written back: a state restored elsewhere (at
                // another pressure) runs on the same modes, and getting `modes` says them.
                self.set_named("modes", Value::Integer(unit.modes() as i32));
                Unit::Sensor(Box::new(unit))
            }
            FmuKind::Estimator => {
                let kind = match SensorKind::try_from(self.integer("sensor")) {
                    Ok(kind) => kind,
                    Err(_) => {
                        let i = self.integer("sensor");
                        return Err(FmuError::InvalidValue {
                            name: "sensor",
                            value: i.to_string(),
                            reason: "0 strain, 1 laser, 2 accelerometer".into(),
                        });
                    }
                };
                let column = kind.channels()[0].column;
                let sample_input = index_of(&self.table, column).ok_or(FmuError::NotSettable {
                    name: "sensor",
                    reason: "the estimator has no input for this sensor's samples",
                })?;
                let track = self.track_spec()?;
                Unit::Estimator(Box::new(EstimatorUnit::new(
                    setup,
                    kind,
                    sample_input,
                    track,
                )))
            }
        })
    }

    /// The estimator's tracked keys (the parameters `track` and `track_memory_revs`), if any.
    fn track_spec(&self) -> Result<Option<flexring::inverse::stream::TrackSpec>> {
        let text = match index_of(&self.table, "track").map(|i| &self.values[i]) {
            Some(Value::String(s)) if !s.trim().is_empty() => s.clone(),
            _ => return Ok(None),
        };
        let keys =
            flexring::inverse::stream::track_keys(&text).map_err(|e| FmuError::InvalidValue {
                name: "track",
                value: text.clone(),
                reason: e.to_string(),
            })?;
        Ok(Some(flexring::inverse::stream::TrackSpec {
            keys,
            config: flexring::inverse::track::TrackConfig {
                memory_revs: self.real("track_memory_revs"),
                ..Default::default()
            },
            state: None,
        }))
    }

    /// The inputs `fz_n`, `slip`, `speed_kmh`, `p0_pa`, `slip_angle_rad` (NaN where the FMU
    /// has none). A `p0_pa` not given (0: an unconnected port, or its start value) is the
    /// tire's pressure.
    fn sensor_inputs(&self) -> [f64; 5] {
        let mut x = self.inputs.map(|i| match i.map(|i| &self.values[i]) {
            Some(Value::Real(x)) => *x,
            _ => f64::NAN,
        });
        if let Some(i) = self.inputs[3]
            && (x[3].is_nan() || x[3] <= 0.0 || self.values[i] == self.table[i].start)
        {
            x[3] = self.tire_p0_pa;
        }
        x
    }

    /// Recomputes the outputs at the current time from the unit.
    fn refresh_outputs(&mut self) -> Result<()> {
        let t = self.time_s;
        let mut put = |k: usize, name: &str, v: Value| {
            let i = self.outputs[k];
            debug_assert_eq!(self.table[i].name, name);
            self.values[i] = v;
        };
        match &mut self.unit {
            Some(Unit::Sensor(u)) => {
                for (k, (name, v)) in u.outputs(t)?.into_iter().enumerate() {
                    put(k, name, Value::Real(v));
                }
            }
            Some(Unit::Estimator(u)) => {
                for (k, (name, v)) in u.outputs().into_iter().enumerate() {
                    put(k, name, v);
                }
            }
            None => {}
        }
        Ok(())
    }

    /// `fmi2DoStep(t, h)`: the inputs held over `[t, t + h]`, the outputs at `t + h`.
    pub fn do_step(&mut self, t_s: f64, step_s: f64) -> Result<()> {
        if self.phase != Phase::StepComplete {
            return Err(self.state_error(FmiFunction::DoStep));
        }
        let fail = |reason: String| FmuError::Step {
            function: FmiFunction::DoStep.name(self.version),
            t_s,
            step_s,
            reason,
        };
        if !(step_s.is_finite() && step_s > 0.0) {
            return Err(fail(
                "the communication step must be positive and finite".into(),
            ));
        }
        let tol = 1e-6 * step_s + 1e-12 * self.time_s.abs();
        let off = (t_s - self.time_s).abs();
        if off.is_nan() || off > tol {
            return Err(fail(format!(
                "the communication point is not the FMU's time {} s",
                self.time_s
            )));
        }
        let inputs = self.sensor_inputs();
        let result = match &mut self.unit {
            Some(Unit::Sensor(u)) => u.step(t_s, inputs),
            Some(Unit::Estimator(u)) => {
                let sample = match &self.values[u.sample_input] {
                    Value::Real(x) => *x,
                    _ => f64::NAN,
                };
                u.step(self.version, t_s, step_s, sample, inputs[2], inputs[3])
            }
            None => Err(fail("the FMU is not initialised".into())),
        };
        if let Err(e) = result {
            self.phase = Phase::Failed;
            return Err(e);
        }
        self.time_s = t_s + step_s;
        if let Err(e) = self.refresh_outputs() {
            self.phase = Phase::Failed;
            return Err(e);
        }
        Ok(())
    }

    fn variable(&self, vr: u32, expected: VarType) -> Result<(usize, &Variable)> {
        let i = vr as usize;
        match self.table.get(i) {
            Some(v) if v.start.var_type() == expected => Ok((i, v)),
            _ => Err(FmuError::ValueReference {
                vr,
                expected: expected.name(self.version),
                fmu: self.kind.model_identifier(),
            }),
        }
    }

    /// The value of `vr`, which must be of type `expected`.
    pub fn get(&self, vr: u32, expected: VarType) -> Result<&Value> {
        let (i, _) = self.variable(vr, expected)?;
        Ok(&self.values[i])
    }

    /// Sets `vr` to `value` (of the variable's type), after checking that it may be set now
    /// and that the value is allowed (the model's rules: [`flexring::rules`] and
    /// [`Params::validate`]).
    pub fn set(&mut self, vr: u32, value: Value) -> Result<()> {
        let (i, v) = self.variable(vr, value.var_type())?;
        let name = v.name;
        match (v.causality, self.phase) {
            (Causality::Output, _) => {
                return Err(FmuError::NotSettable {
                    name,
                    reason: "an output cannot be set",
                });
            }
            (Causality::Parameter, Phase::Instantiated | Phase::Initialization) => {}
            (Causality::Parameter, _) => {
                return Err(FmuError::NotSettable {
                    name,
                    reason: match self.version {
                        FmiVersion::V2 => {
                            "a fixed parameter is set before fmi2ExitInitializationMode"
                        }
                        FmiVersion::V3 => {
                            "a fixed parameter is set before fmi3ExitInitializationMode"
                        }
                    },
                });
            }
            (Causality::Input, Phase::Terminated | Phase::Failed) => {
                return Err(FmuError::NotSettable {
                    name,
                    reason: "the FMU is terminated or failed",
                });
            }
            (Causality::Input, _) => {}
        }
        self.check(name, &value)?;
        self.values[i] = value;
        self.explicit[i] = true;
        Ok(())
    }

    /// The value rules, at the time of setting (so that the message names the variable).
    fn check(&self, name: &'static str, value: &Value) -> Result<()> {
        let invalid = |reason: String| FmuError::InvalidValue {
            name,
            value: match value {
                Value::Real(x) => format!("{x}"),
                Value::Integer(x) => x.to_string(),
                Value::Boolean(x) => x.to_string(),
                Value::String(x) => x.clone(),
            },
            reason,
        };
        match (name, value) {
            ("preset", Value::String(s)) => {
                Preset::from_name(s).map_err(|e| invalid(e.to_string()))?;
            }
            ("load_model", Value::Integer(i)) => {
                load_model(*i)?;
            }
            ("sensor", Value::Integer(i)) if !(0..=2).contains(i) => {
                return Err(invalid("0 strain, 1 laser, 2 accelerometer".into()));
            }
            ("modes", Value::Integer(i))
                if !(0..=flexring::modes::MAX_MODES as i64).contains(&i64::from(*i)) =>
            {
                return Err(invalid(format!(
                    "0 (the converged rule) to {}",
                    flexring::modes::MAX_MODES
                )));
            }
            ("fz_n", Value::Real(x)) if self.kind == FmuKind::Sensor => {
                flexring::rules::FZ_N.check(*x)?;
            }
            ("slip", Value::Real(x)) => {
                flexring::rules::SLIP.check(*x)?;
            }
            ("slip_angle_rad", Value::Real(x)) => {
                flexring::rules::SLIP_ANGLE_RAD.check(*x)?;
            }
            ("sensor_offset_lat_m", Value::Real(x)) if !x.is_finite() => {
                return Err(invalid("the offset must be finite".into()));
            }
            ("speed_kmh", Value::Real(x)) => {
                if self.kind == FmuKind::Sensor {
                    flexring::rules::ROLLING_SPEED_KMH.check(*x)?;
                } else if !x.is_finite() || *x < 0.0 {
                    return Err(invalid(
                        "a known speed is finite and > 0 (0: not known)".into(),
                    ));
                }
            }
            ("mount_angle_rad", Value::Real(x)) => {
                flexring::rules::MOUNT_ANGLE_RAD.check(*x)?;
            }
            ("sensor_offset_m", Value::Real(x)) if !x.is_finite() => {
                return Err(invalid("the offset must be finite".into()));
            }
            // A tire parameter, or the pressure (the key p0): by the rules of the key alone
            // (flexring::params::check_value); those between keys (mu_d <= mu_s, h < radius,
            // ...) are checked on the whole set when it is used, so that the keys may be set
            // in any order.
            // A pressure of 0 is an input not given (an unconnected port): the tire's.
            ("p0_pa", Value::Real(x)) if *x == 0.0 => {}
            (key, Value::Real(x)) if key == "p0_pa" || tire_keys().any(|(k, _)| k == key) => {
                flexring::params::check_value(if key == "p0_pa" { "p0" } else { key }, *x)
                    .map_err(|e| invalid(e.to_string()))?;
            }
            // The sensor samples of the estimator: a missing one is NaN, which the stream
            // takes as a dropout; infinity is no sample.
            (_, Value::Real(x)) if x.is_infinite() => {
                return Err(invalid("a sample is finite, or NaN when missing".into()));
            }
            _ => {}
        }
        Ok(())
    }

    /// Lowers the estimator's history limit ([`MAX_HISTORY_STEPS`]) to `steps`, so that a test
    /// can reach it. No effect before initialisation or on the sensor FMU.
    #[doc(hidden)]
    pub fn limit_history(&mut self, steps: usize) {
        if let Some(Unit::Estimator(u)) = &mut self.unit {
            u.history_limit = steps.min(MAX_HISTORY_STEPS);
        }
    }

    /// The unit's state for serialisation (see [`crate::state`]).
    pub(crate) fn parts(&self) -> Parts<'_> {
        Parts {
            kind: self.kind,
            values: &self.values,
            explicit: &self.explicit,
            phase: self.phase,
            start_time_s: self.start_time_s,
            time_s: self.time_s,
            sensor: match &self.unit {
                Some(Unit::Sensor(u)) => Some(u.replay()),
                _ => None,
            },
            history: match &self.unit {
                Some(Unit::Estimator(u)) => Some((u.step_s, &u.history)),
                _ => None,
            },
            history_full: matches!(&self.unit, Some(Unit::Estimator(u)) if u.history_full),
        }
    }

    /// Rebuilds an instance from serialised parts: the values, then the unit made again
    /// from them and brought to the saved time (the sensor re-solved at its last inputs,
    /// the estimator fed its inputs again).
    /// Its messages name the functions of FMI `version`.
    pub(crate) fn from_parts(p: OwnedParts, version: FmiVersion) -> Result<Instance> {
        let mut inst = Instance::for_version(p.kind, version);
        let function = FmiFunction::DeserializeFmuState.name(version);
        if p.values.len() != inst.values.len()
            || p.values
                .iter()
                .zip(&inst.values)
                .any(|(a, b)| a.var_type() != b.var_type())
        {
            return Err(FmuError::BadState {
                function,
                reason: "the state's variables are not this FMU's",
            });
        }
        // The values by the same rules as when they are set (a damaged state must not, say,
        // ask for a billion modes).
        for (v, value) in inst.table.clone().iter().zip(&p.values) {
            if v.causality != Causality::Output {
                inst.check(v.name, value)?;
            }
        }
        if p.explicit.len() != p.values.len() {
            return Err(FmuError::BadState {
                function,
                reason: "the state's flags do not match its values",
            });
        }
        inst.values = p.values;
        inst.explicit = p.explicit;
        inst.start_time_s = p.start_time_s;
        inst.time_s = p.time_s;
        inst.phase = p.phase;
        if matches!(
            p.phase,
            Phase::StepComplete | Phase::Terminated | Phase::Failed
        ) {
            let mut unit = inst.build()?;
            match &mut unit {
                Unit::Sensor(u) => {
                    if let Some(r) = p.sensor {
                        u.restore(r)?;
                    }
                }
                Unit::Estimator(u) => {
                    if let Some((h, history)) = p.history {
                        u.replay(version, h, &history)?;
                    }
                }
            }
            inst.unit = Some(unit);
            inst.refresh_outputs()?;
        }
        Ok(inst)
    }
}

/// A borrowed view of an instance for serialisation.
pub(crate) struct Parts<'a> {
    pub kind: FmuKind,
    pub values: &'a [Value],
    pub explicit: &'a [bool],
    pub phase: Phase,
    pub start_time_s: f64,
    pub time_s: f64,
    pub sensor: Option<SensorReplay>,
    pub history: Option<(f64, &'a [[f64; 4]])>,
    /// The estimator ran past [`MAX_HISTORY_STEPS`]: its state cannot be serialised.
    pub history_full: bool,
}

/// The parts read back.
pub(crate) struct OwnedParts {
    pub kind: FmuKind,
    pub values: Vec<Value>,
    pub explicit: Vec<bool>,
    pub phase: Phase,
    pub start_time_s: f64,
    pub time_s: f64,
    pub sensor: Option<SensorReplay>,
    pub history: Option<(f64, Vec<[f64; 4]>)>,
}

/// The load model of the integer parameter (the codes of `flexring::LoadModel::code`, as
/// the C ABI's).
fn load_model(i: i32) -> Result<LoadModel> {
    LoadModel::try_from(i).map_err(|_| FmuError::InvalidValue {
        name: "load_model",
        value: i.to_string(),
        reason: LoadModel::CODES.into(),
    })
}
