//! The two FMI versions the C functions speak ([`FmiVersion`]), and the names, in each, of
//! the functions that messages name ([`FmiFunction`]): an FMI 3 caller reads `fmi3Terminate`
//! where an FMI 2 caller reads `fmi2Terminate`.

/// An FMI version of the C interface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FmiVersion {
    /// FMI 2.0: the `fmi2` functions ([`crate::fmi2`]).
    V2,
    /// FMI 3.0: the `fmi3` functions ([`crate::fmi3`]).
    V3,
}

impl FmiVersion {
    /// Both versions.
    pub const ALL: [FmiVersion; 2] = [FmiVersion::V2, FmiVersion::V3];

    /// The prefix of the version's function names: `fmi2` or `fmi3`.
    pub fn prefix(self) -> &'static str {
        match self {
            FmiVersion::V2 => "fmi2",
            FmiVersion::V3 => "fmi3",
        }
    }

    /// What the version calls the model description's identity that instantiation checks:
    /// FMI 2's `GUID`, FMI 3's `instantiation token`.
    pub fn token_name(self) -> &'static str {
        match self {
            FmiVersion::V2 => "GUID",
            FmiVersion::V3 => "instantiation token",
        }
    }
}

/// An FMI function that an error message names, whatever the version; [`FmiFunction::name`]
/// spells it for one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FmiFunction {
    /// `fmi2Instantiate`, `fmi3InstantiateCoSimulation`.
    Instantiate,
    /// `fmi2SetupExperiment`; FMI 3 sets the start time in `fmi3EnterInitializationMode`.
    SetupExperiment,
    /// `fmi2EnterInitializationMode`, `fmi3EnterInitializationMode`.
    EnterInitializationMode,
    /// `fmi2ExitInitializationMode`, `fmi3ExitInitializationMode`.
    ExitInitializationMode,
    /// `fmi2DoStep`, `fmi3DoStep`.
    DoStep,
    /// `fmi2Terminate`, `fmi3Terminate`.
    Terminate,
    /// `fmi2Reset`, `fmi3Reset`.
    Reset,
    /// `fmi2GetFMUstate`, `fmi3GetFMUState`.
    GetFmuState,
    /// `fmi2SetFMUstate`, `fmi3SetFMUState`.
    SetFmuState,
    /// `fmi2SerializeFMUstate`, `fmi3SerializeFMUState`.
    SerializeFmuState,
    /// `fmi2DeSerializeFMUstate`, `fmi3DeserializeFMUState`.
    DeserializeFmuState,
}

impl FmiFunction {
    /// Every function.
    pub const ALL: [FmiFunction; 11] = [
        FmiFunction::Instantiate,
        FmiFunction::SetupExperiment,
        FmiFunction::EnterInitializationMode,
        FmiFunction::ExitInitializationMode,
        FmiFunction::DoStep,
        FmiFunction::Terminate,
        FmiFunction::Reset,
        FmiFunction::GetFmuState,
        FmiFunction::SetFmuState,
        FmiFunction::SerializeFmuState,
        FmiFunction::DeserializeFmuState,
    ];

    /// The function's C name in `version` (it starts with [`FmiVersion::prefix`]).
    pub fn name(self, version: FmiVersion) -> &'static str {
        use FmiFunction::*;
        use FmiVersion::*;
        match (self, version) {
            (Instantiate, V2) => "fmi2Instantiate",
            (Instantiate, V3) => "fmi3InstantiateCoSimulation",
            (SetupExperiment, V2) => "fmi2SetupExperiment",
            (SetupExperiment, V3) => "fmi3EnterInitializationMode",
            (EnterInitializationMode, V2) => "fmi2EnterInitializationMode",
            (EnterInitializationMode, V3) => "fmi3EnterInitializationMode",
            (ExitInitializationMode, V2) => "fmi2ExitInitializationMode",
            (ExitInitializationMode, V3) => "fmi3ExitInitializationMode",
            (DoStep, V2) => "fmi2DoStep",
            (DoStep, V3) => "fmi3DoStep",
            (Terminate, V2) => "fmi2Terminate",
            (Terminate, V3) => "fmi3Terminate",
            (Reset, V2) => "fmi2Reset",
            (Reset, V3) => "fmi3Reset",
            (GetFmuState, V2) => "fmi2GetFMUstate",
            (GetFmuState, V3) => "fmi3GetFMUState",
            (SetFmuState, V2) => "fmi2SetFMUstate",
            (SetFmuState, V3) => "fmi3SetFMUState",
            (SerializeFmuState, V2) => "fmi2SerializeFMUstate",
            (SerializeFmuState, V3) => "fmi3SerializeFMUState",
            (DeserializeFmuState, V2) => "fmi2DeSerializeFMUstate",
            (DeserializeFmuState, V3) => "fmi3DeserializeFMUState",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_has_its_versions_prefix() {
        for v in FmiVersion::ALL {
            for f in FmiFunction::ALL {
                assert!(f.name(v).starts_with(v.prefix()), "{f:?} {v:?}");
            }
        }
    }
}
