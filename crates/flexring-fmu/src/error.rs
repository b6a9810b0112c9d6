//! The crate's one error type: every failure of an FMI call, logged and returned as
//! `fmi2Error` or `fmi3Error`. The FMI functions a message names are those of the caller's
//! version ([`crate::version::FmiFunction::name`]).

/// What went wrong in an FMI call.
#[derive(Debug, thiserror::Error)]
pub enum FmuError {
    /// A null pointer where the call needs one.
    #[error("{function}: argument `{argument}` is a null pointer")]
    NullPointer {
        /// The FMI function.
        function: &'static str,
        /// The argument.
        argument: &'static str,
    },
    /// The component is not an instance of this library (or was freed).
    #[error("{function}: the component is not a live instance of this FMU")]
    UnknownInstance {
        /// The FMI function.
        function: &'static str,
    },
    /// A value reference outside the table, or of another type.
    #[error("value reference {vr} is no {expected} variable of {fmu}")]
    ValueReference {
        /// The value reference.
        vr: u32,
        /// The type asked for.
        expected: &'static str,
        /// The model identifier.
        fmu: &'static str,
    },
    /// A variable that may not be set now.
    #[error("{name}: {reason}")]
    NotSettable {
        /// The variable.
        name: &'static str,
        /// Why.
        reason: &'static str,
    },
    /// A value outside its rule.
    #[error("{name} = {value}: {reason}")]
    InvalidValue {
        /// The variable.
        name: &'static str,
        /// The value, as given.
        value: String,
        /// Why it is refused.
        reason: String,
    },
    /// A call in the wrong state of the FMU.
    #[error("{function} is not allowed {state}")]
    State {
        /// The FMI function.
        function: &'static str,
        /// The state it was called in.
        state: &'static str,
    },
    /// The instantiation does not match this library.
    #[error("{function}: {reason}")]
    Instantiate {
        /// The instantiation function.
        function: &'static str,
        /// Why.
        reason: String,
    },
    /// A communication step the FMU cannot take.
    #[error("{function} at t = {t_s} s, step {step_s} s: {reason}")]
    Step {
        /// The step function.
        function: &'static str,
        /// The communication point \[s\].
        t_s: f64,
        /// The step \[s\].
        step_s: f64,
        /// Why.
        reason: String,
    },
    /// A serialised state that does not read back.
    #[error("{function}: {reason}")]
    BadState {
        /// The deserialisation function (whose rules every state meets).
        function: &'static str,
        /// Why.
        reason: &'static str,
    },
    /// A function this FMU does not provide (declared false in its model description).
    #[error("{function} is not supported by this FMU ({why})")]
    Unsupported {
        /// The FMI function.
        function: &'static str,
        /// Why, as the model description says.
        why: &'static str,
    },
    /// The model refused the inputs or parameters.
    #[error(transparent)]
    Core(#[from] flexring::Error),
}

/// The crate's result.
pub type Result<T> = std::result::Result<T, FmuError>;
