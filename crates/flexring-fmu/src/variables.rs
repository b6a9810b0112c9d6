//! The FMUs' variables, and the `modelDescription.xml` made from them.
//!
//! One table per FMU ([`variables`]); a variable's value reference is its index in the table,
//! so the XML and the library cannot disagree. The tire's parameters are the keys of
//! [`flexring::params::KEYS`] (the CLI's `--set` keys and the TOML keys), with the default
//! preset's values as start values; `p0` is not among them: the inflation pressure is the
//! input `p0_pa` (the name of the estimator's TPMS column), so that one concept has one name.
//! A tire key set to its start value means the chosen `preset`'s value, and `p0_pa` at its
//! start or 0 the tire's pressure (the instance's `given`): an importer that writes every
//! start value gets the preset.

use crate::version::FmiVersion;
use flexring::Preset;
use flexring::params::{KEYS, UNITS};
use std::fmt::Write;

/// Which of the two FMUs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmuKind {
    /// `flexring_sensor`: the virtual intelligent tire (what the sensors read).
    Sensor,
    /// `flexring_estimator`: the real-time estimator on the sensor's sample stream.
    Estimator,
}

/// The default preset: the start values of the tire's parameters.
pub const DEFAULT_PRESET: Preset = Preset::Table2;

impl FmuKind {
    /// Both FMUs.
    pub const ALL: [FmuKind; 2] = [FmuKind::Sensor, FmuKind::Estimator];

    /// The FMI model identifier: the FMU's file stem and its library's name.
    pub fn model_identifier(self) -> &'static str {
        match self {
            FmuKind::Sensor => "flexring_sensor",
            FmuKind::Estimator => "flexring_estimator",
        }
    }

    /// The FMU's one-line description.
    pub fn description(self) -> &'static str {
        match self {
            FmuKind::Sensor => {
                "flexring virtual intelligent tire: strain gauge, rim laser and accelerometer \
                 readings of the flexible ring tire model at the sensor's current angle"
            }
            FmuKind::Estimator => {
                "flexring real-time estimator: Fz, Fx, slip and the contact patch, revolution by \
                 revolution, from an inner-liner sensor's sample stream"
            }
        }
    }

    /// The GUID: the kind, the crate version and a hash of the variable table, so that an
    /// FMU whose XML does not match its library is refused at instantiation.
    pub fn guid(self) -> String {
        // FNV-1a over the names, types and causalities.
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut eat = |s: &str| {
            for b in s.bytes().chain([0u8]) {
                h ^= b as u64;
                h = h.wrapping_mul(0x0000_0100_0000_01b3);
            }
        };
        for v in variables(self) {
            eat(v.name);
            eat(v.start.type_name());
            eat(v.causality.name());
        }
        format!(
            "{{{}-{}-{:016x}}}",
            self.model_identifier(),
            env!("CARGO_PKG_VERSION"),
            h
        )
    }

    /// The kind whose GUID is `guid`.
    pub fn from_guid(guid: &str) -> Option<FmuKind> {
        FmuKind::ALL.into_iter().find(|k| k.guid() == guid)
    }
}

/// A variable's type and value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// fmi2Real.
    Real(f64),
    /// fmi2Integer.
    Integer(i32),
    /// fmi2Boolean.
    Boolean(bool),
    /// fmi2String.
    String(String),
}

impl Value {
    /// The value's type.
    pub fn var_type(&self) -> VarType {
        match self {
            Value::Real(_) => VarType::Real,
            Value::Integer(_) => VarType::Integer,
            Value::Boolean(_) => VarType::Boolean,
            Value::String(_) => VarType::String,
        }
    }

    /// The FMI 2 type name: `Real`, `Integer`, `Boolean`, `String`.
    pub fn type_name(&self) -> &'static str {
        self.var_type().name(FmiVersion::V2)
    }
}

/// The type of a variable, as the getters and setters ask for it: one per [`Value`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// fmi2Real, fmi3Float64.
    Real,
    /// fmi2Integer, fmi3Int32.
    Integer,
    /// fmi2Boolean, fmi3Boolean.
    Boolean,
    /// fmi2String, fmi3String.
    String,
}

impl VarType {
    /// The type's name in FMI `version` (its model description's element): FMI 2's `Real`,
    /// `Integer`, `Boolean`, `String`; FMI 3's `Float64`, `Int32`, `Boolean`, `String`.
    pub fn name(self, version: FmiVersion) -> &'static str {
        match (self, version) {
            (VarType::Real, FmiVersion::V2) => "Real",
            (VarType::Real, FmiVersion::V3) => "Float64",
            (VarType::Integer, FmiVersion::V2) => "Integer",
            (VarType::Integer, FmiVersion::V3) => "Int32",
            (VarType::Boolean, _) => "Boolean",
            (VarType::String, _) => "String",
        }
    }
}

/// FMI causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set before initialisation, fixed during the run.
    Parameter,
    /// Set by the master at every communication point.
    Input,
    /// Computed at every communication point.
    Output,
}

impl Causality {
    /// The XML name.
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

/// One variable of an FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Name (SI unit in the name where it has one, as everywhere in flexring).
    pub name: &'static str,
    /// Causality.
    pub causality: Causality,
    /// The start value (parameters and inputs) or the value before the first computation
    /// (outputs); its variant is the variable's type.
    pub start: Value,
    /// The description in the XML.
    pub description: String,
}

impl Variable {
    /// The FMI variability: parameters are fixed, Reals continuous, the rest discrete.
    fn variability(&self) -> &'static str {
        match (&self.causality, &self.start) {
            (Causality::Parameter, _) => "fixed",
            (_, Value::Real(_)) => "continuous",
            _ => "discrete",
        }
    }

    /// The `initial` attribute: exact for parameters, calculated for outputs, none for
    /// inputs.
    fn initial_attr(&self) -> &'static str {
        match self.causality {
            Causality::Parameter => " initial=\"exact\"",
            Causality::Input => "",
            Causality::Output => " initial=\"calculated\"",
        }
    }

    /// The `unit` attribute of a Real with an SI unit ([`unit_of`]), else nothing.
    fn unit_attr(&self) -> String {
        match (&self.start, unit_of(self.name)) {
            (Value::Real(_), Some(u)) => format!(" unit=\"{}\"", xml_escape(u)),
            _ => String::new(),
        }
    }
}

/// The tire parameters that are FMU parameters: [`KEYS`] less `p0` (the input `p0_pa`).
pub fn tire_keys() -> impl Iterator<Item = (&'static str, &'static str)> {
    KEYS.iter()
        .copied()
        .zip(UNITS.iter().copied())
        .filter(|(k, _)| *k != "p0")
}

/// The estimator's output of a tracked key: `track_<key>`, or its standard error
/// `track_<key>_se`.
pub fn track_output(key: &str, se: bool) -> &'static str {
    const NAMES: [[&str; 2]; 8] = [
        ["track_ei", "track_ei_se"],
        ["track_k_w", "track_k_w_se"],
        ["track_k_v", "track_k_v_se"],
        ["track_k_x", "track_k_x_se"],
        ["track_p0", "track_p0_se"],
        ["track_k_t", "track_k_t_se"],
        ["track_e_t", "track_e_t_se"],
        ["track_t_t", "track_t_t_se"],
    ];
    let i = flexring::inverse::stream::TRACKABLE
        .iter()
        .position(|k| *k == key)
        .unwrap_or(0);
    NAMES[i][usize::from(se)]
}

fn var(name: &'static str, causality: Causality, start: Value, description: &str) -> Variable {
    Variable {
        name,
        causality,
        start,
        description: description.to_string(),
    }
}

/// The variable table of `kind`, in value-reference order.
pub fn variables(kind: FmuKind) -> Vec<Variable> {
    use Causality::*;
    let p = DEFAULT_PRESET.params();
    let mut v = vec![var(
        "preset",
        Parameter,
        Value::String(DEFAULT_PRESET.name().to_string()),
        "Built-in parameter set (table2, int1, int2): the value of every tire parameter not set \
         explicitly",
    )];
    for (key, unit) in tire_keys() {
        // The table is built from KEYS: every key has a value.
        let start = p.get(key).unwrap_or(f64::NAN);
        v.push(var(
            key,
            Parameter,
            Value::Real(start),
            &format!("Tire parameter {key} [{unit}] (flexring params); start: the table2 preset"),
        ));
    }
    v.push(var(
        "sensor_offset_m",
        Parameter,
        Value::Real(p.inner_liner_offset()),
        "Sensor offset y from the ring mid-surface, outward [m]; not set: -h/2 (the inner liner)",
    ));
    v.push(var(
        "load_model",
        Parameter,
        Value::Integer(flexring::LoadModel::DEFAULT.code()),
        "Contact load model: 0 the unilateral contact (the default), 1 the paper's \
         parabola (distributed), 2 a point force (concentrated) (the C ABI's \
         FlexringLoadModel)",
    ));
    v.push(var(
        "gravity",
        Parameter,
        Value::Boolean(false),
        "The accelerometer reading includes gravity",
    ));
    match kind {
        FmuKind::Sensor => {
            v.push(var(
                "modes",
                Parameter,
                Value::Integer(0),
                "Highest mode number kept; 0: the converged rule max(120, 8 sqrt(p0 b R^3/EI)) at \
                 the initial pressure",
            ));
            v.push(var(
                "mount_angle_rad",
                Parameter,
                Value::Real(-std::f64::consts::PI),
                "Fixed-frame angle of the sensor at the start time [rad] (-pi: the top)",
            ));
            v.push(var(
                "fz_n",
                Input,
                Value::Real(3000.0),
                "Vertical load Fz [N]",
            ));
            v.push(var(
                "slip",
                Input,
                Value::Real(0.0),
                "Slip ratio [-], SAE/ISO sign: traction positive, braking negative",
            ));
            v.push(var(
                "speed_kmh",
                Input,
                Value::Real(60.0),
                "Rolling speed [km/h] > 0; the sensor angle integrates it",
            ));
            v.push(var(
                "p0_pa",
                Input,
                Value::Real(p.p0),
                "Inflation pressure [Pa]; until set: the preset's p0",
            ));
            v.push(var(
                "slip_angle_rad",
                Input,
                Value::Real(0.0),
                "Slip angle [rad], ISO 8855 (positive: Fy < 0); 0: no lateral load",
            ));
            v.push(var(
                "sensor_offset_lat_m",
                Parameter,
                Value::Real(0.0),
                "Strain gauge's offset across the width from the centreline [m], positive to \
                 the left (ISO y); strain_diff is the pair at +/- this offset",
            ));
            for (name, description) in [
                (
                    "strain",
                    "Circumferential strain at the sensor offset (and the lateral \
                  offset, under a slip angle) [-]",
                ),
                ("dz_m", "Rim laser: change of the rim-to-liner distance [m]"),
                (
                    "a_r_mps2",
                    "Accelerometer, radial axis (towards the wheel centre) [m/s^2]",
                ),
                ("a_t_mps2", "Accelerometer, tangential axis [m/s^2]"),
                (
                    "sensor_angle_rad",
                    "Fixed-frame angle of the sensor, in [-pi, pi) (0: the patch centre) [rad]",
                ),
                ("rim_lowering_m", "Rim lowering [m]"),
                ("contact_length_m", "Contact length on the road [m]"),
                ("fx_n", "Longitudinal force Fx of the brush model [N]"),
                (
                    "strain_diff",
                    "Gauge pair at +/- sensor_offset_lat_m, left minus right [-]",
                ),
                (
                    "a_y_mps2",
                    "Accelerometer, lateral axis (ISO y, to the left) [m/s^2]",
                ),
                (
                    "fy_n",
                    "Lateral force Fy of the lateral brush, ISO 8855 [N]",
                ),
                ("mz_nm", "Self-aligning moment Mz, ISO 8855 [N m]"),
            ] {
                v.push(var(name, Output, Value::Real(0.0), description));
            }
        }
        FmuKind::Estimator => {
            v.push(var(
                "sensor",
                Parameter,
                Value::Integer(0),
                "The sensor whose input is read: 0 strain, 1 laser (dz_m), 2 accelerometer \
                 (a_r_mps2) (the C ABI's FlexringSensorKind)",
            ));
            v.push(var(
                "track",
                Parameter,
                Value::String(String::new()),
                "Self-calibration: the tire keys tracked while estimating, comma-separated (of \
                 ei, k_w, k_v, k_x, p0, k_t, e_t, t_t; empty: none); their outputs track_<key>, \
                 track_<key>_se. With p0 tracked, leave the input p0_pa unset",
            ));
            v.push(var(
                "track_memory_revs",
                Parameter,
                Value::Real(flexring::inverse::track::TrackConfig::default().memory_revs),
                "The tracker's memory [revolutions] (forgetting factor 1 - 1/N)",
            ));
            for (name, description) in [
                ("strain", "Strain gauge sample [-] (sensor = 0)"),
                ("dz_m", "Rim laser sample [m] (sensor = 1)"),
                (
                    "a_r_mps2",
                    "Accelerometer radial sample [m/s^2] (sensor = 2)",
                ),
            ] {
                v.push(var(name, Input, Value::Real(0.0), description));
            }
            v.push(var(
                "speed_kmh",
                Input,
                Value::Real(0.0),
                "Rolling speed [km/h] when known (integrated to the wheel angle); 0: not known, \
                 each revolution's speed comes from its passages",
            ));
            v.push(var(
                "p0_pa",
                Input,
                Value::Real(p.p0),
                "Inflation pressure [Pa] (a TPMS reading), within 0.5-1.5 times its value at \
                 initialisation; until set: the preset's p0",
            ));
            for (name, description) in [
                (
                    "fz_n",
                    "Vertical load Fz of the latest revolution [N] (NaN until the first, or when it has no estimate)",
                ),
                ("fz_se_n", "Standard error of Fz [N]"),
                ("fx_n", "Longitudinal force Fx [N]"),
                (
                    "slip",
                    "Slip ratio [-] (NaN when the tire slides and the slip is not identifiable)",
                ),
                ("contact_length_m", "Contact length [m]"),
                ("rim_lowering_m", "Rim lowering [m]"),
                (
                    "revolution_t_s",
                    "Time of the latest estimated revolution's patch passage [s]",
                ),
            ] {
                v.push(var(name, Output, Value::Real(0.0), description));
            }
            v.push(var(
                "valid",
                Output,
                Value::Boolean(false),
                "The outputs hold an estimate without error flags",
            ));
            v.push(var(
                "flags",
                Output,
                Value::Integer(0),
                "The latest revolution's flags (bits of flexring::inverse::estimate::flags: 1 \
                 clipped, 2 no_patch, 4 misfit, 8 not_converged, 16 out_of_range, 32 sliding, 64 \
                 speed_change, and the stream's faults)",
            ));
            v.push(var(
                "revolutions",
                Output,
                Value::Integer(0),
                "Revolutions completed so far",
            ));
            for key in flexring::inverse::stream::TRACKABLE {
                v.push(var(
                    track_output(key, false),
                    Output,
                    Value::Real(0.0),
                    &format!("Tracked {key} after the latest revolution (NaN when not tracked)"),
                ));
                v.push(var(
                    track_output(key, true),
                    Output,
                    Value::Real(0.0),
                    &format!("Standard error of the tracked {key}"),
                ));
            }
        }
    }
    v
}

/// An FMI unit: its name in the XML and its SI base-unit exponents (kg, m, s, rad) and
/// factor (value in SI = factor × value).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// The name (`unit="…"` of the variables).
    pub name: &'static str,
    /// Exponents of kg, m, s, rad.
    pub base: [i32; 4],
    /// The factor to SI.
    pub factor: f64,
}

const fn unit(name: &'static str, base: [i32; 4], factor: f64) -> Unit {
    Unit { name, base, factor }
}

/// The units the FMUs' variables use.
pub const UNITS_USED: [Unit; 14] = [
    unit("N", [1, 1, -2, 0], 1.0),
    unit("N.m", [1, 2, -2, 0], 1.0),
    unit("m", [0, 1, 0, 0], 1.0),
    unit("s", [0, 0, 1, 0], 1.0),
    unit("rad", [0, 0, 0, 1], 1.0),
    unit("Pa", [1, -1, -2, 0], 1.0),
    unit("m/s2", [0, 1, -2, 0], 1.0),
    unit("km/h", [0, 1, -1, 0], 1.0 / 3.6),
    unit("N.m2", [1, 3, -2, 0], 1.0),
    unit("kg/m", [1, -1, 0, 0], 1.0),
    unit("N/m2", [1, -1, -2, 0], 1.0),
    unit("N.s/m2", [1, -1, -1, 0], 1.0),
    unit("N/m", [1, 0, -2, 0], 1.0),
    unit("1", [0, 0, 0, 0], 1.0),
];

/// The unit of a variable, as [`UNITS_USED`] names it: the unit of its name
/// ([`flexring::names::unit_of`], one rule for every interface) in FMI's spelling (`N.m2` for
/// `N m^2`); None for the rest (integers, booleans, strings).
pub fn unit_of(name: &str) -> Option<&'static str> {
    Some(match flexring::names::unit_of(name)? {
        "N m^2" => "N.m2",
        "N m" => "N.m",
        "N/m^2" => "N/m2",
        "N s/m^2" => "N.s/m2",
        "m/s^2" => "m/s2",
        u => u,
    })
}

/// The `<UnitDefinitions>` of the units `table`'s Real variables use, and `extra`.
fn unit_definitions(table: &[Variable], extra: &[&str]) -> String {
    let mut x = String::from("  <UnitDefinitions>\n");
    for u in UNITS_USED.iter().filter(|u| {
        extra.contains(&u.name)
            || table
                .iter()
                .any(|v| matches!(v.start, Value::Real(_)) && unit_of(v.name) == Some(u.name))
    }) {
        let mut attrs = String::new();
        for (e, n) in u.base.iter().zip(["kg", "m", "s", "rad"]) {
            if *e != 0 {
                let _ = write!(attrs, " {n}=\"{e}\"");
            }
        }
        if u.factor != 1.0 {
            let _ = write!(attrs, " factor=\"{:?}\"", u.factor);
        }
        let _ = writeln!(
            x,
            "    <Unit name=\"{}\"><BaseUnit{attrs}/></Unit>",
            xml_escape(u.name)
        );
    }
    x.push_str("  </UnitDefinitions>\n");
    x
}

/// The value reference of the FMI 3 independent variable `time` of `kind`: after the table's
/// (FMI 2 has none).
pub fn time_value_reference(kind: FmuKind) -> u32 {
    variables(kind).len() as u32
}

/// The value reference of the variable `name` of `kind`.
pub fn value_reference(kind: FmuKind, name: &str) -> Option<u32> {
    index_of(&variables(kind), name).map(|i| i as u32)
}

/// The value reference of `name` in `table`.
pub fn index_of(table: &[Variable], name: &str) -> Option<usize> {
    table.iter().position(|v| v.name == name)
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Formats a Real start value so that it reads back exactly (`INF` is xs:double's infinity).
fn real(x: f64) -> String {
    if x == f64::INFINITY {
        "INF".to_string()
    } else {
        format!("{x:?}")
    }
}

/// The FMI 2.0 `modelDescription.xml` of `kind`.
pub fn model_description(kind: FmuKind) -> String {
    let table = variables(kind);
    let mut x = String::new();
    // Writing to a String cannot fail.
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="{guid}" description="{d}" author="flexring" version="{ver}" generationTool="flexring-fmu {ver}" variableNamingConvention="flat" numberOfEventIndicators="0">"#,
        id = kind.model_identifier(),
        guid = kind.guid(),
        d = xml_escape(kind.description()),
        ver = env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{}" canHandleVariableCommunicationStepSize="{}" canInterpolateInputs="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#,
        kind.model_identifier(),
        kind == FmuKind::Sensor,
    );
    x.push_str(&unit_definitions(&table, &[]));
    let _ = writeln!(
        x,
        "  <DefaultExperiment startTime=\"0.0\" stopTime=\"1.0\" stepSize=\"0.0001\"/>"
    );
    let _ = writeln!(x, "  <ModelVariables>");
    for (vr, v) in table.iter().enumerate() {
        let (variability, initial) = (v.variability(), v.initial_attr());
        let _ = writeln!(
            x,
            r#"    <!-- {index} --><ScalarVariable name="{name}" valueReference="{vr}" description="{d}" causality="{c}" variability="{variability}"{initial}>"#,
            index = vr + 1,
            name = v.name,
            d = xml_escape(&v.description),
            c = v.causality.name(),
        );
        let start = if v.causality == Causality::Output {
            String::new()
        } else {
            match &v.start {
                Value::Real(s) => format!(" start=\"{}\"", real(*s)),
                Value::Integer(s) => format!(" start=\"{s}\""),
                Value::Boolean(s) => format!(" start=\"{s}\""),
                Value::String(s) => format!(" start=\"{}\"", xml_escape(s)),
            }
        };
        let _ = writeln!(
            x,
            "      <{}{start}{}/>",
            v.start.type_name(),
            v.unit_attr()
        );
        let _ = writeln!(x, "    </ScalarVariable>");
    }
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    let outputs: Vec<usize> = table
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    let _ = writeln!(x, "    <Outputs>");
    for i in &outputs {
        let _ = writeln!(x, "      <Unknown index=\"{i}\"/>");
    }
    let _ = writeln!(x, "    </Outputs>");
    let _ = writeln!(x, "    <InitialUnknowns>");
    for i in &outputs {
        let _ = writeln!(x, "      <Unknown index=\"{i}\"/>");
    }
    let _ = writeln!(x, "    </InitialUnknowns>");
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

/// The FMI 3.0 `modelDescription.xml` of `kind`: the same variables and value references
/// as FMI 2's ([`model_description`]), their FMI 3 types (`Float64`, `Int32`, `Boolean`,
/// `String`), and the independent variable `time` after them
/// ([`time_value_reference`]).
pub fn model_description_fmi3(kind: FmuKind) -> String {
    let table = variables(kind);
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{id}" instantiationToken="{guid}" description="{d}" author="flexring" version="{ver}" generationTool="flexring-fmu {ver}" variableNamingConvention="flat">"#,
        id = kind.model_identifier(),
        guid = kind.guid(),
        d = xml_escape(kind.description()),
        ver = env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{}" canHandleVariableCommunicationStepSize="{}" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" hasEventMode="false"/>"#,
        kind.model_identifier(),
        kind == FmuKind::Sensor,
    );
    x.push_str(&unit_definitions(&table, &["s"]));
    let _ = writeln!(
        x,
        "  <DefaultExperiment startTime=\"0.0\" stopTime=\"1.0\" stepSize=\"0.0001\"/>"
    );
    let _ = writeln!(x, "  <ModelVariables>");
    for (vr, v) in table.iter().enumerate() {
        let ty = v.start.var_type().name(FmiVersion::V3);
        let start = match &v.start {
            Value::Real(s) => format!(" start=\"{}\"", real(*s)),
            Value::Integer(s) => format!(" start=\"{s}\""),
            Value::Boolean(s) => format!(" start=\"{s}\""),
            Value::String(_) => String::new(),
        };
        // Outputs have no start value.
        let start = if v.causality == Causality::Output {
            String::new()
        } else {
            start
        };
        let (variability, initial, unit) = (v.variability(), v.initial_attr(), v.unit_attr());
        let head = format!(
            "    <{ty} name=\"{name}\" valueReference=\"{vr}\" description=\"{d}\" causality=\"{c}\" variability=\"{variability}\"{initial}{start}{unit}",
            name = v.name,
            d = xml_escape(&v.description),
            c = v.causality.name(),
        );
        match &v.start {
            Value::String(s) if v.causality != Causality::Output => {
                let _ = writeln!(
                    x,
                    "{head}>\n      <Start value=\"{}\"/>\n    </{ty}>",
                    xml_escape(s)
                );
            }
            _ => {
                let _ = writeln!(x, "{head}/>");
            }
        }
    }
    let _ = writeln!(
        x,
        "    <Float64 name=\"time\" valueReference=\"{}\" description=\"Simulation time\" causality=\"independent\" variability=\"continuous\" unit=\"s\"/>",
        time_value_reference(kind)
    );
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    let outputs: Vec<usize> = (0..table.len())
        .filter(|&i| table[i].causality == Causality::Output)
        .collect();
    for i in &outputs {
        let _ = writeln!(x, "    <Output valueReference=\"{i}\"/>");
    }
    for i in &outputs {
        let _ = writeln!(x, "    <InitialUnknown valueReference=\"{i}\"/>");
    }
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

#[cfg(test)]
mod tests {
    /// The tracked outputs' names are the core's keys, in its order.
    #[test]
    fn every_trackable_key_has_its_outputs() {
        for key in flexring::inverse::stream::TRACKABLE {
            assert_eq!(super::track_output(key, false), format!("track_{key}"));
            assert_eq!(super::track_output(key, true), format!("track_{key}_se"));
        }
    }
}
