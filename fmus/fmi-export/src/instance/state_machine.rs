//! The FMI 2.0 co-simulation state machine: states, calls and the table of allowed calls.

use serde::{Deserialize, Serialize};

/// Co-simulation states of FMI 2.0 (spec 4.2.4). `StepInProgress` never occurs: steps are
/// synchronous.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FsmState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

use FsmState::*;

/// FMI functions, for the state table and for messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    Set,
    FmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

/// May `call` be made in `state`? (FMI 2.0 spec, section 4.2.4, table of allowed calls.)
pub fn allowed(call: Call, state: FsmState) -> bool {
    use Call::*;
    let after_init = matches!(state, StepComplete | StepFailed | StepCanceled | Terminated | Error);
    match call {
        SetDebugLogging | Reset | FmuState => state != Fatal,
        SetupExperiment | EnterInitializationMode => state == Instantiated,
        ExitInitializationMode => state == InitializationMode,
        Terminate => matches!(state, StepComplete | StepFailed | StepCanceled | Error),
        Get | GetDirectionalDerivative => state == InitializationMode || after_init,
        Set | SetRealInputDerivatives => {
            matches!(state, Instantiated | InitializationMode | StepComplete)
        }
        GetRealOutputDerivatives => after_init,
        DoStep => state == StepComplete,
        CancelStep => false,
        GetStatus => matches!(state, StepComplete | StepFailed | StepCanceled | Terminated),
    }
}
