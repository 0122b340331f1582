//! The fuzzing loop, run in a child process per FMU (so that a crash of the FMU kills only the
//! child). Before every FMI call it writes one byte to stdout (the parent's per-call watchdog
//! measures the time between bytes); at the end it writes one `RESULT` line with the counts.

use crate::api::*;
use crate::gen::Rng;
use model_description::{Causality, VarType};
use std::ffi::{CStr, CString};
use std::io::Write;
use std::os::raw::{c_char, c_int, c_void};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Marker that starts the result line on stdout.
pub const RESULT_MARK: u8 = 0x01;
/// Marker that starts a progress line (the counts so far) on stdout.
pub const PROGRESS_MARK: u8 = 0x02;
/// Calls between progress lines.
const PROGRESS_EVERY: u64 = 1_000;

/// CPU time of the calling thread, µs (Linux `/proc/thread-self/schedstat`; 0 elsewhere).
fn thread_cpu_us() -> u64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|x| x.parse::<u64>().ok()))
        .map_or(0, |ns| ns / 1000)
}

/// Counts of one fuzzing run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Counts {
    pub calls: u64,
    pub ok: u64,
    pub warning: u64,
    pub discard: u64,
    pub error: u64,
    pub fatal: u64,
    pub pending: u64,
    /// A status outside fmi2OK…fmi2Pending.
    pub invalid: u64,
    /// fmi2GetReal returned fmi2OK with a NaN or infinite value.
    pub nan: u64,
    /// fmi2Error or fmi2Discard with no message to the logger (logging of errors not switched off).
    pub unlogged: u64,
    /// fmi2DoStep calls that returned fmi2OK (how deep the fuzzing went).
    pub steps_ok: u64,
    /// fmi2DeSerializeFMUstate calls that refused a corrupted blob (fmi2Error).
    pub states_refused: u64,
    /// The slowest single call: wall time and CPU time of the child's thread, µs (maxima, not sums).
    pub max_call_us: u64,
    pub max_call_cpu_us: u64,
}

impl Counts {
    pub fn values(&self) -> [u64; 14] {
        [
            self.calls,
            self.ok,
            self.warning,
            self.discard,
            self.error,
            self.fatal,
            self.pending,
            self.invalid,
            self.nan,
            self.unlogged,
            self.steps_ok,
            self.states_refused,
            self.max_call_us,
            self.max_call_cpu_us,
        ]
    }

    pub fn from_values(v: &[u64]) -> Counts {
        let g = |i: usize| v.get(i).copied().unwrap_or(0);
        Counts {
            calls: g(0),
            ok: g(1),
            warning: g(2),
            discard: g(3),
            error: g(4),
            fatal: g(5),
            pending: g(6),
            invalid: g(7),
            nan: g(8),
            unlogged: g(9),
            steps_ok: g(10),
            states_refused: g(11),
            max_call_us: g(12),
            max_call_cpu_us: g(13),
        }
    }

    pub fn add(&mut self, o: &Counts) {
        let (a, b) = (self.values(), o.values());
        let s: Vec<u64> = a.iter().zip(b).map(|(x, y)| x + y).collect();
        let (wall, cpu) = (self.max_call_us.max(o.max_call_us), self.max_call_cpu_us.max(o.max_call_cpu_us));
        *self = Counts::from_values(&s);
        self.max_call_us = wall;
        self.max_call_cpu_us = cpu;
    }

    /// The line the child prints at the end (after [`RESULT_MARK`]).
    pub fn line(&self) -> String {
        let v: Vec<String> = self.values().iter().map(|x| x.to_string()).collect();
        format!("RESULT {}", v.join(" "))
    }

    pub fn parse(line: &str) -> Option<Counts> {
        let rest = line.trim().strip_prefix("RESULT ")?;
        let v: Result<Vec<u64>, _> = rest.split_whitespace().map(|x| x.parse()).collect();
        Some(Counts::from_values(&v.ok()?))
    }
}

/// What the fuzzer knows of one variable.
#[derive(Clone, Debug)]
struct Var {
    vr: Vr,
    settable: bool,
    start: Option<String>,
    min: Option<f64>,
    max: Option<f64>,
}

struct Model {
    guid: String,
    reals: Vec<Var>,
    integers: Vec<Var>,
    booleans: Vec<Var>,
    strings: Vec<Var>,
    n_vars: u32,
    categories: Vec<String>,
}

impl Model {
    fn new(xml: &str) -> anyhow::Result<Model> {
        let d = model_description::parse(xml)?;
        let mut m = Model {
            guid: d.guid.clone(),
            reals: vec![],
            integers: vec![],
            booleans: vec![],
            strings: vec![],
            n_vars: d.variables.len() as u32,
            categories: d.log_categories.clone(),
        };
        for v in &d.variables {
            let var = Var {
                vr: v.value_reference,
                settable: matches!(v.causality, Causality::Parameter | Causality::Input),
                start: v.start.clone(),
                min: v.min,
                max: v.max,
            };
            match v.var_type {
                VarType::Real => m.reals.push(var),
                VarType::Integer => m.integers.push(var),
                VarType::Boolean => m.booleans.push(var),
                VarType::String => m.strings.push(var),
            }
        }
        Ok(m)
    }
}

struct InstLog {
    messages: AtomicUsize,
}

/// Logger with the five fixed arguments, called through the variadic pointer type (ABI
/// compatible on x86-64 SysV, as ctypes-based importers do). Reads the strings it is given, so
/// that a bad pointer from the FMU shows as a crash.
unsafe extern "C" fn logger(env: *mut c_void, name: Str, _status: Status, category: Str, message: Str) {
    unsafe {
        for p in [name, category, message] {
            if !p.is_null() {
                let _ = CStr::from_ptr(p).to_bytes().len();
            }
        }
        if !env.is_null() {
            (*(env as *const InstLog)).messages.fetch_add(1, Ordering::Relaxed);
        }
    }
}

type FixedLogger = unsafe extern "C" fn(*mut c_void, Str, Status, Str, Str);

struct Inst {
    c: Component,
    log: Box<InstLog>,
    /// The FMU time as far as the fuzzer knows it.
    t: f64,
    states: Vec<State>,
    /// Error or warning categories were switched off by name.
    muted: bool,
    /// In initialization mode (as far as the fuzzer knows): every read after a write re-runs the
    /// model's initialization there, which is the most expensive call of some FMUs, so the
    /// fuzzer leaves it soon.
    in_init: bool,
}

pub struct Fuzzer<'a> {
    api: &'a Api,
    model: Model,
    rng: Rng,
    insts: Vec<Inst>,
    blobs: Vec<Vec<u8>>,
    pub counts: Counts,
    limit: u64,
    trace: bool,
    /// Report calls slower than this (ms) on stderr.
    pub slow_ms: Option<f64>,
    beat: std::mem::ManuallyDrop<std::fs::File>,
    // Boxed: the FMU keeps a pointer to its callbacks, which must not move when the Vec grows.
    #[allow(clippy::vec_box)]
    callbacks: Vec<Box<Callbacks>>,
}

const MAX_INSTANCES: usize = 3;
const MAX_STATES: usize = 6;
const MAX_BLOBS: usize = 24;

impl<'a> Fuzzer<'a> {
    pub fn new(api: &'a Api, xml: &str, seed: u64, limit: u64, trace: bool) -> anyhow::Result<Fuzzer<'a>> {
        use std::os::fd::FromRawFd;
        // SAFETY: fd 1 stays open for the life of the process; ManuallyDrop never closes it.
        let beat = std::mem::ManuallyDrop::new(unsafe { std::fs::File::from_raw_fd(1) });
        Ok(Fuzzer {
            api,
            model: Model::new(xml)?,
            rng: Rng::new(seed),
            insts: vec![],
            blobs: vec![],
            counts: Counts::default(),
            limit,
            trace,
            slow_ms: None,
            beat,
            callbacks: vec![],
        })
    }

    /// One FMI call: heartbeat, then the call, then the bookkeeping of its status.
    fn call(&mut self, inst: Option<usize>, what: impl Fn() -> String, f: impl FnOnce() -> Status) -> Status {
        let _ = self.beat.write_all(b".");
        if self.trace {
            eprintln!("{:>8} inst {:?}: {}", self.counts.calls, inst, what());
        }
        let before = inst.map(|i| self.insts[i].log.messages.load(Ordering::Relaxed));
        let t0 = std::time::Instant::now();
        let c0 = thread_cpu_us();
        let s = f();
        let cpu_us = thread_cpu_us().saturating_sub(c0);
        let wall_us = t0.elapsed().as_micros() as u64;
        if let Some(ms) = self.slow_ms {
            if wall_us as f64 > ms * 1e3 {
                eprintln!(
                    "slow call {:>8}: {:.0} ms ({:.0} ms CPU), status {s}: {}",
                    self.counts.calls,
                    wall_us as f64 * 1e-3,
                    cpu_us as f64 * 1e-3,
                    what()
                );
            }
        }
        if s == FATAL && (self.trace || self.slow_ms.is_some()) {
            eprintln!("fatal call {:>8}: status {s}: {}", self.counts.calls, what());
        }
        self.counts.max_call_us = self.counts.max_call_us.max(wall_us);
        self.counts.max_call_cpu_us = self.counts.max_call_cpu_us.max(cpu_us);
        self.counts.calls += 1;
        match s {
            OK => self.counts.ok += 1,
            WARNING => self.counts.warning += 1,
            DISCARD => self.counts.discard += 1,
            ERROR => self.counts.error += 1,
            FATAL => self.counts.fatal += 1,
            PENDING => self.counts.pending += 1,
            _ => self.counts.invalid += 1,
        }
        if let (Some(i), Some(b)) = (inst, before) {
            let logged = self.insts[i].log.messages.load(Ordering::Relaxed) > b;
            if (s == ERROR || s == DISCARD) && !logged && !self.insts[i].muted && self.counts.fatal == 0 {
                self.counts.unlogged += 1;
                if self.trace {
                    eprintln!("         ^ returned {s} without a log message");
                }
            }
        }
        s
    }

    pub fn run(&mut self) {
        let mut next_progress = PROGRESS_EVERY;
        while self.counts.calls < self.limit {
            self.action();
            if self.counts.calls >= next_progress {
                next_progress = self.counts.calls + PROGRESS_EVERY;
                let mut line = vec![PROGRESS_MARK];
                line.extend_from_slice(self.counts.line().as_bytes());
                line.push(b'\n');
                let _ = self.beat.write_all(&line);
            }
        }
        let insts: Vec<usize> = (0..self.insts.len()).rev().collect();
        for i in insts {
            self.free_instance(i);
        }
    }

    fn action(&mut self) {
        if self.insts.is_empty() {
            self.instantiate();
            return;
        }
        let w = [
            if self.insts.len() < MAX_INSTANCES { 0.3 } else { 0.0 }, // 0 instantiate
            0.05,                                                     // 1 free instance
            0.15,                                                     // 2 reset
            1.0,                                                      // 3 setup
            1.0,                                                      // 4 enter init
            1.2,                                                      // 5 exit init
            0.3,                                                      // 6 terminate
            14.0,                                                     // 7 set real
            3.0,                                                      // 8 set integer
            2.0,                                                      // 9 set boolean
            0.7,                                                      // 10 set string
            6.0,                                                      // 11 get real
            1.5,                                                      // 12 get integer
            1.5,                                                      // 13 get boolean
            0.7,                                                      // 14 get string
            18.0,                                                     // 15 do step
            0.2,                                                      // 16 cancel step
            2.5,                                                      // 17 status
            2.0,                                                      // 18 get state
            2.5,                                                      // 19 set state
            1.0,                                                      // 20 free state
            1.5,                                                      // 21 serialize
            4.0,                                                      // 22 deserialize
            0.5,                                                      // 23 debug logging
            0.3,                                                      // 24 derivatives
        ];
        let i = self.rng.below(self.insts.len());
        if self.insts[i].in_init && self.rng.chance(0.3) {
            return self.exit_init(i);
        }
        match self.rng.weighted(&w) {
            0 => self.instantiate(),
            1 => self.free_instance(i),
            2 => self.reset(i),
            3 => self.setup(i),
            4 => {
                let (api, c) = (self.api, self.insts[i].c);
                if self.call(Some(i), || "fmi2EnterInitializationMode".into(), || unsafe { (api.enter_init)(c) }) == OK
                {
                    self.insts[i].in_init = true;
                }
            }
            5 => self.exit_init(i),
            6 => {
                let (api, c) = (self.api, self.insts[i].c);
                self.call(Some(i), || "fmi2Terminate".into(), || unsafe { (api.terminate)(c) });
            }
            7 => self.set_real(i),
            8 => self.set_integer(i),
            9 => self.set_boolean(i),
            10 => self.set_string(i),
            11 => self.get_real(i),
            12 => self.get_integer(i),
            13 => self.get_boolean(i),
            14 => self.get_string(i),
            15 => self.do_step(i),
            16 => {
                let (api, c) = (self.api, self.insts[i].c);
                self.call(Some(i), || "fmi2CancelStep".into(), || unsafe { (api.cancel_step)(c) });
            }
            17 => self.status(i),
            18 => self.get_state(i),
            19 => self.set_state(i),
            20 => self.free_state(i),
            21 => self.serialize(i),
            22 => self.deserialize(i),
            23 => self.debug_logging(i),
            _ => self.derivatives(i),
        }
    }

    fn instantiate(&mut self) {
        let log = Box::new(InstLog { messages: AtomicUsize::new(0) });
        let f: FixedLogger = logger;
        // SAFETY: see `logger`.
        let lg: Logger = unsafe { std::mem::transmute::<FixedLogger, Logger>(f) };
        let cb = Box::new(Callbacks {
            logger: Some(lg),
            allocate: None,
            free: None,
            step_finished: None,
            env: &*log as *const InstLog as *mut c_void,
        });
        let variant = self.rng.below(20);
        let name = CString::new(format!("fuzz{}", self.counts.calls)).expect("no NUL");
        let guid = CString::new(if variant == 0 {
            "{00000000-0000-0000-0000-000000000000}".into()
        } else {
            self.model.guid.clone()
        })
        .expect("no NUL");
        let fmu_type: c_int = if variant == 1 {
            0
        } else if variant == 2 {
            7
        } else {
            1
        };
        let name_p = match variant {
            3 => std::ptr::null(),
            4 => c"".as_ptr(),
            _ => name.as_ptr(),
        };
        let cb_p: *const Callbacks = if variant == 5 { std::ptr::null() } else { &*cb };
        let logging_on = self.rng.chance(0.2) as c_int;
        let api = self.api;
        let guid_p = guid.as_ptr();
        let _ = self.beat.write_all(b".");
        if self.trace {
            eprintln!("{:>8} fmi2Instantiate(variant {variant})", self.counts.calls);
        }
        // SAFETY: valid strings (or NULL where NULL is being tested) and callbacks that outlive
        // the instance (kept in `self.callbacks` / the instance).
        let c = unsafe {
            (api.instantiate)(name_p, fmu_type, guid_p, c"file:///nonexistent".as_ptr(), cb_p.cast(), 0, logging_on)
        };
        self.counts.calls += 1;
        if c.is_null() {
            return;
        }
        self.counts.ok += 1;
        self.callbacks.push(cb);
        // without callbacks the FMU has no logger to report to
        self.insts.push(Inst { c, log, t: 0.0, states: vec![], muted: cb_p.is_null(), in_init: false });
    }

    fn free_instance(&mut self, i: usize) {
        let (api, c) = (self.api, self.insts[i].c);
        let states = std::mem::take(&mut self.insts[i].states);
        for mut s in states {
            self.call(Some(i), || "fmi2FreeFMUstate".into(), || unsafe { (api.free_state)(c, &mut s) });
        }
        let _ = self.beat.write_all(b".");
        if self.trace {
            eprintln!("{:>8} fmi2FreeInstance", self.counts.calls);
        }
        // SAFETY: an instance of this library, freed once and then forgotten.
        unsafe { (api.free_instance)(c) };
        self.counts.calls += 1;
        self.counts.ok += 1;
        self.insts.remove(i);
    }

    fn reset(&mut self, i: usize) {
        let (api, c) = (self.api, self.insts[i].c);
        if self.call(Some(i), || "fmi2Reset".into(), || unsafe { (api.reset)(c) }) == OK {
            self.insts[i].t = 0.0;
            self.insts[i].in_init = false;
        }
    }

    fn exit_init(&mut self, i: usize) {
        let (api, c) = (self.api, self.insts[i].c);
        self.call(Some(i), || "fmi2ExitInitializationMode".into(), || unsafe { (api.exit_init)(c) });
        self.insts[i].in_init = false;
    }

    fn setup(&mut self, i: usize) {
        let (api, c) = (self.api, self.insts[i].c);
        let start = if self.rng.chance(0.8) { 0.0 } else { self.rng.any_f64() };
        let stop_defined = self.rng.chance(0.3) as c_int;
        let stop = if self.rng.chance(0.5) { start + self.rng.step_size() * 1000.0 } else { self.rng.any_f64() };
        let tol_defined = self.rng.chance(0.2) as c_int;
        let tol = if self.rng.chance(0.5) { 1e-6 } else { self.rng.any_f64() };
        let s = self.call(
            Some(i),
            || format!("fmi2SetupExperiment(tol {tol_defined} {tol:e}, start {start:e}, stop {stop_defined} {stop:e})"),
            || unsafe { (api.setup_experiment)(c, tol_defined, tol, start, stop_defined, stop) },
        );
        if s == OK {
            self.insts[i].t = start;
        }
    }

    /// Value references for a call on variables of one type: mostly declared ones of that type,
    /// sometimes of another type or unknown.
    fn vrs(&mut self, vars: &[Var], settable: bool) -> Vec<(Vr, Option<Var>)> {
        let n = match self.rng.below(10) {
            0 => 0,
            1..=6 => 1,
            _ => 2 + self.rng.below(4),
        };
        (0..n)
            .map(|_| {
                let pool: Vec<&Var> = if settable && self.rng.chance(0.85) {
                    vars.iter().filter(|v| v.settable).collect()
                } else {
                    vars.iter().collect()
                };
                match self.rng.below(20) {
                    0 => (self.rng.below(self.model.n_vars as usize + 5) as Vr, None),
                    1 => (self.rng.next_u64() as Vr, None),
                    _ if pool.is_empty() => (self.rng.below(self.model.n_vars as usize + 1) as Vr, None),
                    _ => {
                        let v = (*self.rng.pick(&pool)).clone();
                        (v.vr, Some(v))
                    }
                }
            })
            .collect()
    }

    fn set_real(&mut self, i: usize) {
        let reals = self.model.reals.clone();
        let vrs = self.vrs(&reals, true);
        let vals: Vec<f64> = vrs
            .iter()
            .map(|(_, v)| match v {
                Some(v) => {
                    let start = v.start.as_deref().and_then(|s| s.parse().ok());
                    self.rng.real_for(start, v.min, v.max)
                }
                None => self.rng.any_f64(),
            })
            .collect();
        let vr: Vec<Vr> = vrs.iter().map(|x| x.0).collect();
        let (api, c) = (self.api, self.insts[i].c);
        let null = !vr.is_empty() && self.rng.chance(0.01);
        self.call(
            Some(i),
            || format!("fmi2SetReal({vr:?}, {vals:?}){}", if null { " NULL values" } else { "" }),
            || unsafe { (api.set_real)(c, vr.as_ptr(), vr.len(), if null { std::ptr::null() } else { vals.as_ptr() }) },
        );
    }

    fn set_integer(&mut self, i: usize) {
        let ints = self.model.integers.clone();
        let vrs = self.vrs(&ints, true);
        let vals: Vec<c_int> = vrs
            .iter()
            .map(|(_, v)| match v {
                Some(v) => {
                    let start = v.start.as_deref().and_then(|s| s.parse().ok());
                    self.rng.integer_for(start, v.min, v.max)
                }
                None => self.rng.integer_for(None, None, None),
            })
            .collect();
        let vr: Vec<Vr> = vrs.iter().map(|x| x.0).collect();
        let (api, c) = (self.api, self.insts[i].c);
        self.call(
            Some(i),
            || format!("fmi2SetInteger({vr:?}, {vals:?})"),
            || unsafe { (api.set_integer)(c, vr.as_ptr(), vr.len(), vals.as_ptr()) },
        );
    }

    fn set_boolean(&mut self, i: usize) {
        let bools = self.model.booleans.clone();
        let vrs = self.vrs(&bools, true);
        let vals: Vec<c_int> = vrs.iter().map(|_| self.rng.boolean()).collect();
        let vr: Vec<Vr> = vrs.iter().map(|x| x.0).collect();
        let (api, c) = (self.api, self.insts[i].c);
        self.call(
            Some(i),
            || format!("fmi2SetBoolean({vr:?}, {vals:?})"),
            || unsafe { (api.set_boolean)(c, vr.as_ptr(), vr.len(), vals.as_ptr()) },
        );
    }

    fn set_string(&mut self, i: usize) {
        let strs = self.model.strings.clone();
        let vrs = self.vrs(&strs, true);
        let vals: Vec<CString> = vrs.iter().map(|_| CString::new(self.rng.string()).expect("no NUL")).collect();
        let ptrs: Vec<Str> = vals.iter().map(|s| s.as_ptr()).collect();
        let vr: Vec<Vr> = vrs.iter().map(|x| x.0).collect();
        let (api, c) = (self.api, self.insts[i].c);
        self.call(
            Some(i),
            || format!("fmi2SetString({vr:?}, {} strings)", ptrs.len()),
            || unsafe { (api.set_string)(c, vr.as_ptr(), vr.len(), ptrs.as_ptr()) },
        );
    }

    fn get_real(&mut self, i: usize) {
        let reals = self.model.reals.clone();
        let vrs = self.vrs(&reals, false);
        let vr: Vec<Vr> = vrs.iter().map(|x| x.0).collect();
        let mut out = vec![0.0f64; vr.len()];
        let (api, c) = (self.api, self.insts[i].c);
        let s = self.call(
            Some(i),
            || format!("fmi2GetReal({vr:?})"),
            || unsafe { (api.get_real)(c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) },
        );
        if s == OK && out.iter().any(|x| !x.is_finite()) {
            self.counts.nan += 1;
            if self.trace {
                eprintln!("         ^ fmi2OK with {out:?}");
            }
        }
    }

    fn get_integer(&mut self, i: usize) {
        let ints = self.model.integers.clone();
        let vrs = self.vrs(&ints, false);
        let vr: Vec<Vr> = vrs.iter().map(|x| x.0).collect();
        let mut out = vec![0 as c_int; vr.len()];
        let (api, c) = (self.api, self.insts[i].c);
        self.call(
            Some(i),
            || format!("fmi2GetInteger({vr:?})"),
            || unsafe { (api.get_integer)(c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) },
        );
    }

    fn get_boolean(&mut self, i: usize) {
        let b = self.model.booleans.clone();
        let vrs = self.vrs(&b, false);
        let vr: Vec<Vr> = vrs.iter().map(|x| x.0).collect();
        let mut out = vec![0 as c_int; vr.len()];
        let (api, c) = (self.api, self.insts[i].c);
        self.call(
            Some(i),
            || format!("fmi2GetBoolean({vr:?})"),
            || unsafe { (api.get_boolean)(c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) },
        );
    }

    fn get_string(&mut self, i: usize) {
        let st = self.model.strings.clone();
        let vrs = self.vrs(&st, false);
        let vr: Vec<Vr> = vrs.iter().map(|x| x.0).collect();
        let mut out: Vec<Str> = vec![std::ptr::null(); vr.len()];
        let (api, c) = (self.api, self.insts[i].c);
        let s = self.call(
            Some(i),
            || format!("fmi2GetString({vr:?})"),
            || unsafe { (api.get_string)(c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) },
        );
        if s == OK {
            for p in out {
                if p.is_null() {
                    self.counts.invalid += 1;
                } else {
                    // SAFETY: the FMU promised C strings valid until its next call.
                    let _ = unsafe { CStr::from_ptr(p) }.to_bytes().len();
                }
            }
        }
    }

    fn do_step(&mut self, i: usize) {
        let now = self.insts[i].t;
        let t = match self.rng.below(20) {
            0 => self.rng.any_f64(),
            1 => now + self.rng.step_size() * 1e-3,
            _ => now,
        };
        let h = self.rng.step_size();
        let no_prior = self.rng.boolean();
        let (api, c) = (self.api, self.insts[i].c);
        if self.call(
            Some(i),
            || format!("fmi2DoStep(t = {t:e}, h = {h:e})"),
            || unsafe { (api.do_step)(c, t, h, no_prior) },
        ) == OK
        {
            self.insts[i].t = t + h;
            self.counts.steps_ok += 1;
        }
    }

    fn status(&mut self, i: usize) {
        let kind: c_int = if self.rng.chance(0.9) { self.rng.below(4) as c_int } else { self.rng.next_u64() as c_int };
        let (api, c) = (self.api, self.insts[i].c);
        match self.rng.below(5) {
            0 => {
                let mut v: Status = -1;
                self.call(
                    Some(i),
                    || format!("fmi2GetStatus({kind})"),
                    || unsafe { (api.get_status)(c, kind, &mut v) },
                );
            }
            1 => {
                let mut v = 0.0;
                self.call(
                    Some(i),
                    || format!("fmi2GetRealStatus({kind})"),
                    || unsafe { (api.get_real_status)(c, kind, &mut v) },
                );
            }
            2 => {
                let mut v = 0;
                self.call(
                    Some(i),
                    || format!("fmi2GetIntegerStatus({kind})"),
                    || unsafe { (api.get_integer_status)(c, kind, &mut v) },
                );
            }
            3 => {
                let mut v = 0;
                self.call(
                    Some(i),
                    || format!("fmi2GetBooleanStatus({kind})"),
                    || unsafe { (api.get_boolean_status)(c, kind, &mut v) },
                );
            }
            _ => {
                let mut v: Str = std::ptr::null();
                // fmi2Discard for "no pending step" is its documented answer: not counted as unlogged
                let s = unsafe { (api.get_string_status)(c, kind, &mut v) };
                let _ = self.beat.write_all(b".");
                self.counts.calls += 1;
                match s {
                    OK => self.counts.ok += 1,
                    DISCARD => self.counts.discard += 1,
                    ERROR => self.counts.error += 1,
                    FATAL => self.counts.fatal += 1,
                    WARNING => self.counts.warning += 1,
                    PENDING => self.counts.pending += 1,
                    _ => self.counts.invalid += 1,
                }
                if (s == OK || s == DISCARD) && !v.is_null() {
                    let _ = unsafe { CStr::from_ptr(v) }.to_bytes().len();
                }
            }
        }
    }

    /// After a state was set: learn the FMU time from fmi2LastSuccessfulTime.
    fn learn_time(&mut self, i: usize) {
        let (api, c) = (self.api, self.insts[i].c);
        let mut v = f64::NAN;
        if self.call(
            Some(i),
            || "fmi2GetRealStatus(fmi2LastSuccessfulTime)".into(),
            || unsafe { (api.get_real_status)(c, 2, &mut v) },
        ) == OK
        {
            self.insts[i].t = v;
        }
    }

    fn get_state(&mut self, i: usize) {
        let (api, c) = (self.api, self.insts[i].c);
        let overwrite =
            !self.insts[i].states.is_empty() && (self.insts[i].states.len() >= MAX_STATES || self.rng.chance(0.3));
        if overwrite {
            let k = self.rng.below(self.insts[i].states.len());
            let mut s = self.insts[i].states[k];
            self.call(Some(i), || "fmi2GetFMUstate(existing)".into(), || unsafe { (api.get_state)(c, &mut s) });
            self.insts[i].states[k] = s;
        } else {
            let mut s: State = std::ptr::null_mut();
            if self.call(Some(i), || "fmi2GetFMUstate(new)".into(), || unsafe { (api.get_state)(c, &mut s) }) == OK
                && !s.is_null()
            {
                self.insts[i].states.push(s);
            }
        }
    }

    fn set_state(&mut self, i: usize) {
        if self.insts[i].states.is_empty() {
            return self.get_state(i);
        }
        let (api, c) = (self.api, self.insts[i].c);
        let s = *self.rng.pick(&self.insts[i].states);
        if self.call(Some(i), || "fmi2SetFMUstate".into(), || unsafe { (api.set_state)(c, s) }) == OK {
            self.insts[i].in_init = false;
            self.learn_time(i);
        }
    }

    fn free_state(&mut self, i: usize) {
        let (api, c) = (self.api, self.insts[i].c);
        if self.insts[i].states.is_empty() || self.rng.chance(0.1) {
            let mut s: State = std::ptr::null_mut();
            self.call(Some(i), || "fmi2FreeFMUstate(NULL state)".into(), || unsafe { (api.free_state)(c, &mut s) });
            return;
        }
        let k = self.rng.below(self.insts[i].states.len());
        let mut s = self.insts[i].states.remove(k);
        self.call(Some(i), || "fmi2FreeFMUstate".into(), || unsafe { (api.free_state)(c, &mut s) });
    }

    fn serialize(&mut self, i: usize) {
        if self.insts[i].states.is_empty() {
            return self.get_state(i);
        }
        let (api, c) = (self.api, self.insts[i].c);
        let s = *self.rng.pick(&self.insts[i].states);
        let mut n = 0usize;
        if self.call(Some(i), || "fmi2SerializedFMUstateSize".into(), || unsafe { (api.serialized_size)(c, s, &mut n) })
            != OK
        {
            return;
        }
        if n > 1 << 28 {
            self.counts.invalid += 1;
            return;
        }
        // sometimes a buffer too small
        let len = if self.rng.chance(0.05) { n / 2 } else { n };
        let mut buf = vec![0u8; len];
        if self.call(
            Some(i),
            || format!("fmi2SerializeFMUstate({len} of {n} bytes)"),
            || unsafe { (api.serialize)(c, s, buf.as_mut_ptr() as *mut c_char, len) },
        ) == OK
            && len == n
        {
            if self.blobs.len() >= MAX_BLOBS {
                let k = self.rng.below(self.blobs.len());
                self.blobs[k] = buf;
            } else {
                self.blobs.push(buf);
            }
        }
    }

    fn deserialize(&mut self, i: usize) {
        let bytes = if self.blobs.is_empty() || self.rng.chance(0.1) {
            let n = self.rng.below(2000);
            let mut b: Vec<u8> = (0..n).map(|_| self.rng.next_u64() as u8).collect();
            if let Some(valid) = self.blobs.first() {
                // keep the tag so that the body is parsed
                for (k, &x) in valid.iter().take(8.min(b.len())).enumerate() {
                    b[k] = x;
                }
            }
            b
        } else {
            let blob = self.rng.pick(&self.blobs).clone();
            if self.rng.chance(0.3) {
                blob
            } else {
                self.rng.mutate(&blob)
            }
        };
        let (api, c) = (self.api, self.insts[i].c);
        let n = bytes.len();
        let mut s: State = std::ptr::null_mut();
        let status = self.call(
            Some(i),
            || format!("fmi2DeSerializeFMUstate({n} bytes)"),
            || unsafe { (api.deserialize)(c, bytes.as_ptr() as *const c_char, n, &mut s) },
        );
        if status == ERROR {
            self.counts.states_refused += 1;
        }
        if status == OK && !s.is_null() {
            // use it right away most of the time, to reach the steps after a restored state
            if self.rng.chance(0.4)
                && self.call(Some(i), || "fmi2SetFMUstate(deserialized)".into(), || unsafe { (api.set_state)(c, s) })
                    == OK
            {
                self.learn_time(i);
            }
            if self.insts[i].states.len() >= MAX_STATES {
                let mut old = self.insts[i].states.remove(0);
                self.call(Some(i), || "fmi2FreeFMUstate".into(), || unsafe { (api.free_state)(c, &mut old) });
            }
            self.insts[i].states.push(s);
        }
    }

    fn debug_logging(&mut self, i: usize) {
        let on = self.rng.boolean();
        let mut cats: Vec<CString> = vec![];
        for _ in 0..self.rng.below(3) {
            let name = if self.rng.chance(0.8) && !self.model.categories.is_empty() {
                self.rng.pick(&self.model.categories).clone()
            } else {
                "noSuchCategory".to_string()
            };
            cats.push(CString::new(name).expect("no NUL"));
        }
        let ptrs: Vec<Str> = cats.iter().map(|c| c.as_ptr()).collect();
        let (api, c) = (self.api, self.insts[i].c);
        let s = self.call(
            Some(i),
            || format!("fmi2SetDebugLogging({on}, {cats:?})"),
            || unsafe {
                (api.set_debug_logging)(
                    c,
                    on,
                    ptrs.len(),
                    if ptrs.is_empty() { std::ptr::null() } else { ptrs.as_ptr() },
                )
            },
        );
        if s == OK && on == 0 && cats.iter().any(|c| matches!(c.to_bytes(), b"logStatusError" | b"logStatusWarning")) {
            self.insts[i].muted = true;
        }
    }

    fn derivatives(&mut self, i: usize) {
        let (api, c) = (self.api, self.insts[i].c);
        let null_vr: *const Vr = std::ptr::null();
        match self.rng.below(3) {
            0 => {
                self.call(
                    Some(i),
                    || "fmi2GetDirectionalDerivative".into(),
                    || unsafe {
                        (api.get_directional_derivative)(
                            c,
                            null_vr,
                            0,
                            null_vr,
                            0,
                            std::ptr::null(),
                            std::ptr::null_mut(),
                        )
                    },
                );
            }
            1 => {
                self.call(
                    Some(i),
                    || "fmi2SetRealInputDerivatives".into(),
                    || unsafe { (api.set_real_input_derivatives)(c, null_vr, 0, std::ptr::null(), std::ptr::null()) },
                );
            }
            _ => {
                self.call(
                    Some(i),
                    || "fmi2GetRealOutputDerivatives".into(),
                    || unsafe {
                        (api.get_real_output_derivatives)(c, null_vr, 0, std::ptr::null(), std::ptr::null_mut())
                    },
                );
            }
        }
    }
}

/// Child entry point: loads `lib`, fuzzes `calls` calls, prints the result line.
pub fn child_main(
    lib: &std::path::Path,
    xml: Option<&std::path::Path>,
    seed: u64,
    calls: u64,
    trace: bool,
    slow_ms: Option<f64>,
) -> anyhow::Result<()> {
    // SAFETY: loading an FMU binary runs its initialisers; the FMUs under test are trusted code
    // (and a crash here is what the parent counts).
    let l = unsafe { Library::open(lib) }.map_err(anyhow::Error::msg)?;
    let api = unsafe { Api::bind(&l) }.map_err(anyhow::Error::msg)?;
    let xml = match xml {
        Some(p) => std::fs::read_to_string(p)?,
        None => l.embedded_model_description().map_err(anyhow::Error::msg)?.ok_or_else(|| {
            anyhow::anyhow!("{}: no modelDescription.xml given and no aerostat_model_description symbol", lib.display())
        })?,
    };
    let mut fz = Fuzzer::new(&api, &xml, seed, calls, trace)?;
    fz.slow_ms = slow_ms;
    fz.run();
    let mut out = std::io::stdout().lock();
    out.write_all(&[RESULT_MARK])?;
    writeln!(out, "{}", fz.counts.line())?;
    out.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn result_line_round_trips() {
        let c = Counts {
            calls: 10,
            ok: 4,
            warning: 0,
            discard: 2,
            error: 3,
            fatal: 1,
            pending: 0,
            invalid: 0,
            nan: 0,
            unlogged: 5,
            steps_ok: 6,
            states_refused: 7,
            max_call_us: 9,
            max_call_cpu_us: 8,
        };
        assert_eq!(Counts::parse(&c.line()), Some(c));
        assert_eq!(Counts::parse("garbage"), None);
        let mut s = c;
        s.add(&c);
        assert_eq!(s.calls, 20);
        assert_eq!(s.unlogged, 10);
        // the slowest call is a maximum over children, not a sum
        assert_eq!((s.max_call_us, s.max_call_cpu_us), (9, 8));
    }
}
