//! Scenario events (libcosim calls them manipulators), the third seam beside coupling
//! algorithms and observers: an event changes an input or a tunable parameter of a component at
//! a time, or when a condition on the components' variables first holds.
//!
//! Events fire on communication-step boundaries only: at the start of macro step `k`, before
//! the algorithm exchanges values, in the order they are listed. A time event fires at the first
//! boundary at or after its time (integer ticks, so `at = start + k·h` is boundary `k` exactly);
//! a condition event is evaluated on the values at each boundary (the outputs of the step that
//! just ended; after initialization for `k = 0`) and fires once, at the first boundary where it
//! holds (non-zero). Each firing is logged ([`FiredEvent`]) with its step and time.
//!
//! Three actions:
//! * [`Action::Set`] writes the value once, for an unconnected input or a `tunable` parameter:
//!   nothing else writes it, so it stays until another event sets it again. A connected input is
//!   refused (the connection would overwrite it at the next exchange).
//! * [`Action::Override`] replaces a connected input's value at every exchange from this
//!   boundary on: the override wins over the connection until a [`Action::Clear`] event of the
//!   same variable, or the end of the run.
//! * [`Action::Clear`] ends an override; the connection applies again at the next exchange.
//!
//! A component stepping every `p` base steps (multirate) takes the changed input at its next
//! step, as it takes any input. After [`crate::Execution::restore_state`] to step `s`, the events
//! fired at `s` or later are armed again and the overrides are those of the events before `s`,
//! so that a run restored across an event time repeats it bit for bit.

//!
//! This module holds the events as written (plain data, below the system in the module order);
//! [`crate::manipulator`] resolves them against an instantiated system and fires them.

/// When an event fires.
#[derive(Clone, Debug, PartialEq)]
pub enum Trigger {
    /// At the first communication-step boundary at or after this time (s).
    At(f64),
    /// At the first boundary where this expression over `Component.variable` names and `time`
    /// is non-zero (e.g. `Thermal.superpressure > 1500`).
    When(String),
}

/// What an event does to its variable (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    Set,
    Override,
    Clear,
}

impl Action {
    pub fn as_str(self) -> &'static str {
        match self {
            Action::Set => "set",
            Action::Override => "override",
            Action::Clear => "clear",
        }
    }
}

impl std::str::FromStr for Action {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "set" => Ok(Action::Set),
            "override" => Ok(Action::Override),
            "clear" => Ok(Action::Clear),
            _ => Err(format!("unknown action `{s}` (set, override or clear)")),
        }
    }
}

/// One scenario event as written.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// Name in the log (default: `variable`).
    pub name: String,
    /// Where it was written (e.g. `scenario.toml [[event]] 2`), for messages.
    pub origin: String,
    pub trigger: Trigger,
    pub action: Action,
    /// `Component.variable`.
    pub variable: String,
    /// The value as text, parsed by the variable's type (none for [`Action::Clear`]).
    pub value: Option<String>,
}

/// One firing of an event: which, and at which boundary.
#[derive(Clone, Debug, PartialEq)]
pub struct FiredEvent {
    /// Index of the event in [`crate::RunOptions::events`].
    pub index: usize,
    pub name: String,
    pub action: Action,
    pub variable: String,
    pub value: Option<String>,
    /// The macro step it fired before (0 = before the first step).
    pub step: u64,
    /// The boundary's time, `start + step·h` (s).
    pub time: f64,
}
