//! The two co-simulation units in safe Rust: an [`Instance`] holds the variable values, the
//! FMI state machine and, once initialised, the model ([`SensorUnit`]) or the stream
//! estimator ([`EstimatorUnit`]). The `extern "C"` layer ([`crate::fmi2`]) only converts
//! pointers and statuses.

use crate::error::{FmuError, Result};
use crate::variables::{
    Causality, FmuKind, Value, Variable, index_of, tire_keys, value_reference, variables,
};
use flexring::inverse::estimate::{EstimatorConfig, flags};
use flexring::inverse::stream::{Revolution, StreamConfig, StreamEstimator, WheelAngle};
use flexring::sensor::{Placement, SensorKind, wrap_angle};
use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, PatchSpec, Preset};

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
    fn describe(self) -> &'static str {
        match self {
            Phase::Instantiated => "before initialisation",
            Phase::Initialization => "in initialisation mode",
            Phase::StepComplete => "while stepping",
            Phase::Terminated => "after fmi2Terminate",
            Phase::Failed => "after a failed step (call fmi2Reset)",
        }
    }
}

/// The flags after which an estimate is not to be trusted (`valid` is false): everything
/// but `sliding` (the slip alone is unknown, and is NaN) and `glitch` (a spike was repaired).
pub const INVALID_FLAGS: u32 = flags::CLIPPED
    | flags::NO_PATCH
    | flags::MISFIT
    | flags::NOT_CONVERGED
    | flags::OUT_OF_RANGE
    | flags::SPEED_CHANGE
    | flags::DROPOUT
    | flags::STANDSTILL
    | flags::PARSE_ERROR;

/// The resolved set-up common to both units.
#[derive(Debug, Clone)]
struct Setup {
    params: Params,
    sensor_offset_m: f64,
    load: LoadModel,
    gravity: bool,
}

/// One FMU instance.
#[derive(Debug, Clone)]
pub struct Instance {
    kind: FmuKind,
    table: std::sync::Arc<Vec<Variable>>,
    values: Vec<Value>,
    explicit: Vec<bool>,
    phase: Phase,
    start_time_s: f64,
    time_s: f64,
    unit: Option<Unit>,
    /// The value references of the inputs `fz_n`, `slip`, `speed_kmh`, `p0_pa` (None where
    /// the FMU has no such input), found once.
    inputs: [Option<usize>; 4],
    /// The value references of the outputs, in the table's order (the order the units give
    /// them in), found once.
    outputs: Vec<usize>,
}

#[derive(Debug, Clone)]
enum Unit {
    Sensor(Box<SensorUnit>),
    Estimator(Box<EstimatorUnit>),
}

impl Instance {
    /// A new instance of `kind` with every variable at its start value.
    pub fn new(kind: FmuKind) -> Instance {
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
        ];
        let outputs = (0..table.len())
            .filter(|&i| table[i].causality == Causality::Output)
            .collect();
        Instance {
            kind,
            table,
            values,
            explicit,
            phase: Phase::Instantiated,
            start_time_s: 0.0,
            time_s: 0.0,
            unit: None,
            inputs,
            outputs,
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

    /// The state machine's phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The current communication point \[s\].
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// `fmi2Reset`: back to the state after instantiation.
    pub fn reset(&mut self) {
        *self = Instance::new(self.kind);
    }

    fn state_error(&self, function: &'static str) -> FmuError {
        FmuError::State {
            function,
            state: self.phase.describe(),
        }
    }

    /// `fmi2SetupExperiment`'s start time.
    pub fn setup_experiment(&mut self, start_time_s: f64) -> Result<()> {
        if self.phase != Phase::Instantiated {
            return Err(self.state_error("fmi2SetupExperiment"));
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
            return Err(self.state_error("fmi2EnterInitializationMode"));
        }
        self.phase = Phase::Initialization;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: resolves the parameters, builds the unit and computes
    /// the outputs at the start time.
    pub fn exit_initialization(&mut self) -> Result<()> {
        if self.phase != Phase::Initialization {
            return Err(self.state_error("fmi2ExitInitializationMode"));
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
            _ => Err(self.state_error("fmi2Terminate")),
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

    fn was_set(&self, name: &str) -> bool {
        index_of(&self.table, name).is_some_and(|i| self.explicit[i])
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
            if self.was_set(key) {
                params.set(key, self.real(key))?;
            }
        }
        // The pressure: the input once set, else the preset's.
        if self.was_set("p0_pa") {
            params.set("p0", self.real("p0_pa"))?;
        }
        params.validate()?;
        self.set_named("p0_pa", Value::Real(params.p0));
        for (key, _) in tire_keys() {
            let v = params.get(key)?;
            self.set_named(key, Value::Real(v));
        }
        let sensor_offset_m = if self.was_set("sensor_offset_m") {
            self.real("sensor_offset_m")
        } else {
            params.inner_liner_offset()
        };
        params.check_sensor_offset(sensor_offset_m)?;
        self.set_named("sensor_offset_m", Value::Real(sensor_offset_m));
        let load = load_model(self.integer("load_model"))?;
        Ok(Setup {
            params,
            sensor_offset_m,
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
                Unit::Sensor(Box::new(SensorUnit::new(
                    setup,
                    modes,
                    mount,
                    inputs,
                    self.time_s,
                )?))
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
                Unit::Estimator(Box::new(EstimatorUnit::new(setup, kind, sample_input)))
            }
        })
    }

    /// The inputs `fz_n`, `slip`, `speed_kmh`, `p0_pa` (NaN where the FMU has none).
    fn sensor_inputs(&self) -> [f64; 4] {
        self.inputs.map(|i| match i.map(|i| &self.values[i]) {
            Some(Value::Real(x)) => *x,
            _ => f64::NAN,
        })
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
            return Err(self.state_error("fmi2DoStep"));
        }
        let fail = |reason: String| FmuError::Step {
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
                u.step(t_s, step_s, sample, inputs[2], inputs[3])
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

    fn variable(&self, vr: u32, expected: &'static str) -> Result<(usize, &Variable)> {
        let i = vr as usize;
        match self.table.get(i) {
            Some(v) if v.start.type_name() == expected => Ok((i, v)),
            _ => Err(FmuError::ValueReference {
                vr,
                expected,
                fmu: self.kind.model_identifier(),
            }),
        }
    }

    /// The value of `vr`, which must be of type `expected` (`Real`, ...).
    pub fn get(&self, vr: u32, expected: &'static str) -> Result<&Value> {
        let (i, _) = self.variable(vr, expected)?;
        Ok(&self.values[i])
    }

    /// Sets `vr` to `value` (of the variable's type), after checking that it may be set now
    /// and that the value is allowed (the model's rules: [`flexring::rules`] and
    /// [`Params::validate`]).
    pub fn set(&mut self, vr: u32, value: Value) -> Result<()> {
        let (i, v) = self.variable(vr, value.type_name())?;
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
                    reason: "a fixed parameter is set before fmi2ExitInitializationMode",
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
    pub(crate) fn from_parts(p: OwnedParts) -> Result<Instance> {
        let mut inst = Instance::new(p.kind);
        if p.values.len() != inst.values.len()
            || p.values
                .iter()
                .zip(&inst.values)
                .any(|(a, b)| a.type_name() != b.type_name())
        {
            return Err(FmuError::BadState {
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
                        u.replay(h, &history)?;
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

/// What the sensor unit needs to be brought back to a saved point: the inputs of its last
/// solve and its angle bookkeeping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SensorReplay {
    pub solved: [f64; 4],
    pub angle_base_rad: f64,
    pub t_base_s: f64,
}

/// The virtual intelligent tire: the model, re-solved when the inputs change, read at the
/// sensor's angle.
#[derive(Debug, Clone)]
pub struct SensorUnit {
    setup: Setup,
    model: Model,
    /// The inputs (Fz, slip, speed, p0) of the current solve.
    solved: [f64; 4],
    summary: flexring::Summary,
    /// The sensor's fixed-frame angle at `t_base` \[rad\] (unwrapped).
    angle_base_rad: f64,
    t_base_s: f64,
}

impl SensorUnit {
    fn new(
        setup: Setup,
        modes: Option<usize>,
        mount_angle_rad: f64,
        inputs: [f64; 4],
        t0: f64,
    ) -> Result<SensorUnit> {
        let config = ModelConfig::converged_with(&setup.params, inputs[2], modes, None);
        let mut model = Model::new(&setup.params, config)?;
        let mut params = setup.params;
        let summary = Self::solve_on(&mut model, &mut params, setup.load, inputs, None)?;
        Ok(SensorUnit {
            setup: Setup { params, ..setup },
            model,
            solved: inputs,
            summary,
            angle_base_rad: mount_angle_rad,
            t_base_s: t0,
        })
    }

    /// Solves the inputs (Fz, slip, speed, p0) on `model`, whose tire and speed are changed
    /// in place when the speed or the pressure differ from `before`'s.
    fn solve_on(
        model: &mut Model,
        params: &mut Params,
        load: LoadModel,
        inputs: [f64; 4],
        before: Option<[f64; 4]>,
    ) -> Result<flexring::Summary> {
        let [fz, slip, speed, p0] = inputs;
        if before.is_none_or(|b| speed != b[2] || p0 != b[3]) {
            let mut p = *params;
            p.set("p0", p0)?;
            model.set_params_at(&p, speed)?;
            *params = p;
        }
        let case = LoadCase {
            fz_n: fz,
            slip,
            load,
            patch: PatchSpec::Geometric,
        };
        Ok(model.solve(&case)?)
    }

    fn solve(&mut self, inputs: [f64; 4]) -> Result<()> {
        self.summary = Self::solve_on(
            &mut self.model,
            &mut self.setup.params,
            self.setup.load,
            inputs,
            Some(self.solved),
        )?;
        self.solved = inputs;
        Ok(())
    }

    fn omega(&self) -> f64 {
        flexring::kmh_to_mps(self.solved[2]) / self.setup.params.radius
    }

    /// A step from `t`: re-solve if the inputs changed, the angle rebased at `t`.
    fn step(&mut self, t: f64, inputs: [f64; 4]) -> Result<()> {
        if inputs != self.solved {
            let angle = self.angle_base_rad + self.omega() * (t - self.t_base_s);
            self.solve(inputs)?;
            self.angle_base_rad = angle;
            self.t_base_s = t;
        }
        Ok(())
    }

    /// The outputs at `t`, in the table's order. Allocation-free.
    fn outputs(&mut self, t: f64) -> Result<[(&'static str, f64); 8]> {
        let phi = self.angle_base_rad + self.omega() * (t - self.t_base_s);
        let at = Placement {
            radius_m: self.setup.params.radius,
            sensor_offset_m: self.setup.sensor_offset_m,
            omega_rad_per_s: self.omega(),
        };
        let response = self.model.response();
        let g = self.setup.gravity;
        let (strain, _) = SensorKind::Strain.read_at(response, phi, &at, g)?;
        let (dz, _) = SensorKind::Laser.read_at(response, phi, &at, g)?;
        let (ar, at_) = SensorKind::Accelerometer.read_at(response, phi, &at, g)?;
        let s = &self.summary;
        Ok([
            ("strain", strain),
            ("dz_m", dz),
            ("a_r_mps2", ar),
            ("a_t_mps2", at_),
            ("sensor_angle_rad", wrap_angle(phi)),
            ("rim_lowering_m", s.rim_lowering_m),
            ("contact_length_m", s.contact_length_m),
            ("fx_n", s.fx_n),
        ])
    }

    fn replay(&self) -> SensorReplay {
        SensorReplay {
            solved: self.solved,
            angle_base_rad: self.angle_base_rad,
            t_base_s: self.t_base_s,
        }
    }

    fn restore(&mut self, r: SensorReplay) -> Result<()> {
        self.solve(r.solved)?;
        self.angle_base_rad = r.angle_base_rad;
        self.t_base_s = r.t_base_s;
        Ok(())
    }
}

/// The most steps whose inputs the estimator keeps for a serialised state (32 MB; 105 s at
/// 10 kHz). Past them `fmi2SerializeFMUstate` fails with a message, while the in-memory
/// `fmi2GetFMUstate`/`fmi2SetFMUstate` go on working.
pub const MAX_HISTORY_STEPS: usize = 1 << 20;

/// The estimator on the sample stream: made at the first step (the sample rate is
/// 1/step), fed one sample a step, its outputs held from revolution to revolution.
#[derive(Debug, Clone)]
pub struct EstimatorUnit {
    setup: Setup,
    kind: SensorKind,
    /// The value reference of the input its samples come in (`strain`, `dz_m` or
    /// `a_r_mps2`).
    sample_input: usize,
    stream: Option<StreamEstimator>,
    step_s: f64,
    /// The time of the first sample \[s\]: the stream's times count from it.
    t_first_s: f64,
    /// The wheel angle integrated from the known speed.
    angle: WheelAngle,
    /// Every input so far (time, sample, speed, p0): what a serialised state replays
    /// (32 bytes a step), up to [`MAX_HISTORY_STEPS`].
    history: Vec<[f64; 4]>,
    /// More steps than [`MAX_HISTORY_STEPS`] were taken: the history stopped growing.
    history_full: bool,
    /// [`MAX_HISTORY_STEPS`], lower in tests.
    history_limit: usize,
    last: Option<Revolution>,
    revolutions: usize,
}

impl EstimatorUnit {
    fn new(setup: Setup, kind: SensorKind, sample_input: usize) -> EstimatorUnit {
        EstimatorUnit {
            angle: WheelAngle::new(setup.params.radius),
            setup,
            kind,
            sample_input,
            stream: None,
            step_s: f64::NAN,
            t_first_s: 0.0,
            history: Vec::new(),
            history_full: false,
            history_limit: MAX_HISTORY_STEPS,
            last: None,
            revolutions: 0,
        }
    }

    fn make_stream(&self, step_s: f64) -> Result<StreamEstimator> {
        let params = self.setup.params;
        let mut cfg = EstimatorConfig::new(self.kind);
        cfg.load = self.setup.load;
        cfg.gravity = self.setup.gravity && self.kind == SensorKind::Accelerometer;
        cfg.sensor_offset_m = Some(self.setup.sensor_offset_m);
        cfg.p0_range_pa = Some(flexring::config::pressure_range_pa(params.p0));
        let stream = StreamConfig::new(1.0 / step_s);
        Ok(StreamEstimator::new(&params, cfg, stream)?)
    }

    fn step(
        &mut self,
        t_s: f64,
        step_s: f64,
        sample: f64,
        speed_kmh: f64,
        p0_pa: f64,
    ) -> Result<()> {
        if self.stream.is_none() {
            self.stream = Some(self.make_stream(step_s)?);
            self.step_s = step_s;
            self.t_first_s = t_s;
        } else if (step_s - self.step_s).abs() > 1e-9 * self.step_s {
            return Err(FmuError::Step {
                t_s,
                step_s,
                reason: format!(
                    "the estimator samples at one rate: keep the communication step at {} s",
                    self.step_s
                ),
            });
        }
        if self.history.len() < self.history_limit {
            self.history.push([t_s, sample, speed_kmh, p0_pa]);
        } else {
            self.history_full = true;
        }
        // A speed of 0 is "not known": no angle for this sample.
        let v = if speed_kmh > 0.0 {
            flexring::kmh_to_mps(speed_kmh)
        } else {
            f64::NAN
        };
        let theta = self.angle.advance(v, step_s).unwrap_or(f64::NAN);
        let (mut last, mut count) = (None, 0);
        let stream = self.stream.as_mut().ok_or(FmuError::NotSettable {
            name: "stream",
            reason: "not made",
        })?;
        stream.push_with(
            &[sample],
            Some(&[p0_pa]),
            theta.is_finite().then_some(&[theta][..]),
            &mut |r| {
                last = Some(r);
                count += 1;
            },
        )?;
        if last.is_some() {
            self.last = last;
            self.revolutions += count;
        }
        Ok(())
    }

    /// The outputs, in the table's order. Allocation-free.
    fn outputs(&self) -> [(&'static str, Value); 10] {
        let nan = f64::NAN;
        let (fz, fz_se, fx, slip, len, low, t, valid, fl) = match &self.last {
            Some(Revolution {
                estimate: Ok(e),
                t_s,
                ..
            }) => (
                e.fz_n,
                e.fz_se_n,
                e.fx_n,
                e.slip.unwrap_or(nan),
                e.contact_length_m,
                e.rim_lowering_m,
                self.t_first_s + *t_s,
                e.flags & INVALID_FLAGS == 0,
                e.flags,
            ),
            Some(r) => (
                nan,
                nan,
                nan,
                nan,
                nan,
                nan,
                self.t_first_s + r.t_s,
                false,
                r.faults,
            ),
            // Before the first revolution: no estimate (NaN), not valid.
            None => (nan, nan, nan, nan, nan, nan, nan, false, 0),
        };
        [
            ("fz_n", Value::Real(fz)),
            ("fz_se_n", Value::Real(fz_se)),
            ("fx_n", Value::Real(fx)),
            ("slip", Value::Real(slip)),
            ("contact_length_m", Value::Real(len)),
            ("rim_lowering_m", Value::Real(low)),
            ("revolution_t_s", Value::Real(t)),
            ("valid", Value::Boolean(valid)),
            ("flags", Value::Integer(fl as i32)),
            ("revolutions", Value::Integer(self.revolutions as i32)),
        ]
    }

    fn replay(&mut self, step_s: f64, history: &[[f64; 4]]) -> Result<()> {
        for [t, x, v, p] in history {
            self.step(*t, step_s, *x, *v, *p)?;
        }
        Ok(())
    }
}
