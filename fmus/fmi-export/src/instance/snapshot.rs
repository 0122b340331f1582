//! FMU states: save, restore, (de)serialise, and the checks a state must pass before it replaces
//! the instance's.

use super::*;
use bincode::Options;
use model_description::{Causality, VarType};

impl<M: FmuModel> Instance<M> {
    pub fn save(&mut self) -> Result<Snapshot<M>, Status> {
        self.save_as("fmi2GetFMUstate")
    }

    pub fn restore(&mut self, s: &Snapshot<M>) -> Status {
        self.restore_as("fmi2SetFMUstate", s)
    }

    /// [`Self::save`] for the function `fname` (the FMI 2.0 or 3.0 name, for messages).
    pub fn save_as(&mut self, fname: &str) -> Result<Snapshot<M>, Status> {
        self.check(Call::FmuState, fname)?;
        match self.snap.model.capture() {
            Ok(model) => {
                let s = &self.snap;
                Ok(Snapshot {
                    model,
                    time: s.time,
                    start_time: s.start_time,
                    stop_time: s.stop_time,
                    state: s.state,
                    outputs_stale: s.outputs_stale,
                    last_successful_time: s.last_successful_time,
                    terminated: s.terminated,
                })
            }
            Err(ModelError::Discard(m))
            | Err(ModelError::Error(m))
            | Err(ModelError::Terminated { message: m, .. }) => Err(self.error(&format!("{fname}: {m}"))),
        }
    }

    /// [`Self::restore`] for the function `fname`.
    pub fn restore_as(&mut self, fname: &str, s: &Snapshot<M>) -> Status {
        if let Err(st) = self.check(Call::FmuState, fname) {
            return st;
        }
        let mut s = s.clone();
        if let Err(why) = validate_snapshot(self.table, &mut s) {
            return self.error(&format!("{fname}: refused state: {why}"));
        }
        if let Err(ModelError::Discard(m) | ModelError::Error(m) | ModelError::Terminated { message: m, .. }) =
            s.model.reinstate(&self.snap.model)
        {
            return self.error(&format!("{fname}: {m}"));
        }
        self.snap = s;
        fmi2OK
    }

    pub fn serialize(&self, s: &Snapshot<M>) -> Vec<u8> {
        let mut out = Vec::with_capacity(64);
        out.extend_from_slice(&self.state_tag());
        bincode::serialize_into(&mut out, s).expect("serialising to memory cannot fail");
        out
    }

    /// A tag derived from the FMU's GUID, so that a state of another FMU or of another interface
    /// version is refused.
    pub(super) fn state_tag(&self) -> [u8; 8] {
        // FNV-1a, 64 bit, of the GUID
        let mut h: u64 = 0xcbf29ce484222325;
        for b in self.table.guid.bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x100000001b3);
        }
        h.to_le_bytes()
    }

    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<Snapshot<M>, Status> {
        self.check(Call::FmuState, "fmi2DeSerializeFMUstate")?;
        if bytes.len() < 8 || bytes[..8] != self.state_tag() {
            return Err(self.error(&format!(
                "fmi2DeSerializeFMUstate: {} bytes are not a serialized state of {}",
                bytes.len(),
                M::MODEL_IDENTIFIER
            )));
        }
        let body = &bytes[8..];
        // A corrupt length prefix must not make bincode allocate gigabytes: no valid state is
        // larger than the blob that holds it.
        let opts = bincode::DefaultOptions::new()
            .with_fixint_encoding()
            .allow_trailing_bytes()
            .with_limit(body.len() as u64 + 64);
        match opts.deserialize::<Snapshot<M>>(body) {
            Ok(s) if bincode::serialized_size(&s).ok() != Some(body.len() as u64) => Err(self.error(&format!(
                "fmi2DeSerializeFMUstate: {} bytes do not hold exactly one state of {}",
                bytes.len(),
                M::MODEL_IDENTIFIER
            ))),
            Ok(mut s) => match validate_snapshot(self.table, &mut s) {
                Ok(()) => Ok(s),
                Err(why) => Err(self.error(&format!("fmi2DeSerializeFMUstate: refused state: {why}"))),
            },
            Err(e) => Err(self.error(&format!("fmi2DeSerializeFMUstate: corrupt state: {e}"))),
        }
    }
}

/// Checks a state before it replaces the instance's (`fmi2SetFMUstate`, `fmi2DeSerializeFMUstate`):
/// times finite and ordered, every variable as `fmi2Set*` would accept it (parameters and inputs
/// within their type's range and min/max, every Real finite), then the model's internal state
/// ([`FmuModel::validate_state`]).
pub fn validate_snapshot<M: FmuModel>(table: &Table<M>, s: &mut Snapshot<M>) -> Result<(), String> {
    for (name, x) in [("time", s.time), ("start time", s.start_time), ("last successful time", s.last_successful_time)]
    {
        if !x.is_finite() {
            return Err(format!("{name} = {x} is not finite"));
        }
    }
    if let Some(stop) = s.stop_time {
        if !stop.is_finite() || stop < s.start_time {
            return Err(format!("stop time = {stop} is not a finite time after the start time {}", s.start_time));
        }
        if s.time > stop + TIME_TOLERANCE * stop.abs().max(1.0) {
            return Err(format!("time = {} is after the stop time {stop}", s.time));
        }
    }
    if s.time < s.start_time - TIME_TOLERANCE * s.start_time.abs().max(1.0) {
        return Err(format!("time = {} is before the start time {}", s.time, s.start_time));
    }
    if s.state == Fatal {
        return Err("it is the state of an instance that had a fatal error".into());
    }
    for v in &table.vars {
        let meta = &v.meta;
        let ranged = matches!(meta.causality, Causality::Parameter | Causality::Input);
        let why = match meta.var_type {
            VarType::Real => {
                let x = v.field.real(&mut s.model).map_or(f64::NAN, |x| *x);
                if ranged {
                    validate_real(meta, x).err().map(|w| format!("`{}` = {x}: {w}", meta.name))
                } else if !x.is_finite() {
                    Some(format!("`{}` = {x}: value is not finite", meta.name))
                } else {
                    None
                }
            }
            VarType::Integer => {
                let x = v.field.integer(&mut s.model).map_or(0, |x| *x);
                ranged.then(|| validate_integer(meta, x).err().map(|w| format!("`{}` = {x}: {w}", meta.name))).flatten()
            }
            VarType::Boolean | VarType::String => None,
        };
        if let Some(why) = why {
            return Err(why);
        }
    }
    s.model.validate_state().map_err(|e| match e {
        ModelError::Discard(m) | ModelError::Error(m) | ModelError::Terminated { message: m, .. } => m,
    })
}

/// The FMU-state functions at the C boundary, shared by the FMI 2.0 and 3.0 APIs (the pointers are
/// `void*` in both; `fname` names the calling function in messages). A state is a boxed
/// [`Snapshot`].
///
/// # Safety
/// `state` must be null or writable, and `*state` null or a state of this model.
pub unsafe fn get_state<M: FmuModel>(i: &mut Instance<M>, fname: &str, state: *mut *mut std::ffi::c_void) -> Status {
    unsafe {
        if state.is_null() {
            return i.error(&format!("{fname}: the state pointer is NULL"));
        }
        match i.save_as(fname) {
            Ok(s) => {
                if (*state).is_null() {
                    *state = Box::into_raw(Box::new(s)) as *mut std::ffi::c_void;
                } else {
                    // overwrite the state the importer passed in (FMI 2.0 §2.1.8, FMI 3.0 §2.2.6.4)
                    *(*state as *mut Snapshot<M>) = s;
                }
                fmi2OK
            }
            Err(s) => s,
        }
    }
}

/// # Safety
/// `state` must be null or a state of this model.
pub unsafe fn set_state<M: FmuModel>(i: &mut Instance<M>, fname: &str, state: *mut std::ffi::c_void) -> Status {
    unsafe {
        if state.is_null() {
            return i.error(&format!("{fname}: the state is NULL"));
        }
        let s = &*(state as *const Snapshot<M>);
        i.restore_as(fname, s)
    }
}

/// # Safety
/// `state` must be null or writable, `*state` null or a state of this model (invalid afterwards).
pub unsafe fn free_state<M: FmuModel>(i: &mut Instance<M>, fname: &str, state: *mut *mut std::ffi::c_void) -> Status {
    unsafe {
        if let Err(s) = i.check(Call::FmuState, fname) {
            return s;
        }
        if state.is_null() {
            return i.error(&format!("{fname}: the state pointer is NULL"));
        }
        if !(*state).is_null() {
            drop(Box::from_raw(*state as *mut Snapshot<M>));
            *state = std::ptr::null_mut();
        }
        fmi2OK
    }
}

/// # Safety
/// `state` a state of this model or null, `size` writable or null.
pub unsafe fn serialized_size<M: FmuModel>(
    i: &mut Instance<M>,
    fname: &str,
    state: *mut std::ffi::c_void,
    size: *mut usize,
) -> Status {
    unsafe {
        if let Err(s) = i.check(Call::FmuState, fname) {
            return s;
        }
        if state.is_null() || size.is_null() {
            return i.error(&format!("{fname}: NULL argument"));
        }
        *size = i.serialize(&*(state as *const Snapshot<M>)).len();
        fmi2OK
    }
}

/// # Safety
/// `state` a state of this model or null, `bytes` null or writable for `size` bytes.
pub unsafe fn serialize_state<M: FmuModel>(
    i: &mut Instance<M>,
    fname: &str,
    state: *mut std::ffi::c_void,
    bytes: *mut u8,
    size: usize,
) -> Status {
    unsafe {
        if let Err(s) = i.check(Call::FmuState, fname) {
            return s;
        }
        if state.is_null() || bytes.is_null() {
            return i.error(&format!("{fname}: NULL argument"));
        }
        let data = i.serialize(&*(state as *const Snapshot<M>));
        if data.len() > size {
            return i.error(&format!("{fname}: buffer of {size} bytes, {} needed", data.len()));
        }
        std::ptr::copy_nonoverlapping(data.as_ptr(), bytes, data.len());
        fmi2OK
    }
}

/// # Safety
/// `bytes` null or readable for `size` bytes, `state` null or writable, `*state` null or a state.
pub unsafe fn deserialize_state<M: FmuModel>(
    i: &mut Instance<M>,
    fname: &str,
    bytes: *const u8,
    size: usize,
    state: *mut *mut std::ffi::c_void,
) -> Status {
    unsafe {
        if state.is_null() || (bytes.is_null() && size > 0) {
            return i.error(&format!("{fname}: NULL argument"));
        }
        let data = if size == 0 { &[][..] } else { std::slice::from_raw_parts(bytes, size) };
        match i.deserialize(data) {
            Ok(s) => {
                if (*state).is_null() {
                    *state = Box::into_raw(Box::new(s)) as *mut std::ffi::c_void;
                } else {
                    *(*state as *mut Snapshot<M>) = s;
                }
                fmi2OK
            }
            Err(s) => s,
        }
    }
}
