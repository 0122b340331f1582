//! `fuzz-fmu`: random FMI 2.0 calls against every packaged FMU of the project.
//!
//! For each FMU (the `.fmu` archives in `--fmu-dir`, unpacked, or else the `lib<Model>.so`
//! cdylibs in `--lib-dir`) a child process loads the binary and makes `--calls` random FMI calls:
//! values from the whole f64 range (subnormals, huge, NaN, infinities, arbitrary bit patterns)
//! and near the declared ranges, random call order including calls the state machine forbids,
//! FMU states taken, set, serialized, corrupted and deserialized. The parent counts
//!
//! * deaths: the child ended without its result line (signal, abort, panic across the C ABI);
//!   the fuzzing of that FMU then goes on in a new child with the next seed;
//! * hangs: no FMI call may use more than `--hang-secs` of CPU time (the child's user + system
//!   time from /proc, so that the load of a shared machine does not turn a slow call into a
//!   hang), nor take more than `--hang-wall-secs` of wall time (default 6 × `--hang-secs`: a
//!   deadlock uses no CPU); a per-call watchdog in the parent, fed by one byte the child writes
//!   before each call; the child is killed and replaced;
//! * fatals: calls returning fmi2Fatal;
//!
//! plus errors, discards, fmi2OK reads of NaN/inf, and fmi2Error/fmi2Discard returns without a
//! log message. The exit status is 1 if any FMU had a death, hang, fatal, NaN or invalid status.
//! Everything is reproducible from `--seed` (`--trace` prints each call of a child to stderr).

mod api;
mod child;
mod gen;

use anyhow::{bail, Context, Result};
use child::{Counts, PROGRESS_MARK, RESULT_MARK};
use clap::Parser;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

#[derive(Parser, Debug)]
#[command(
    name = "fuzz-fmu",
    about = "Random FMI 2.0 calls against the packaged FMUs; counts deaths, hangs and fmi2Fatal"
)]
struct Args {
    /// FMI calls per FMU.
    #[arg(long, default_value_t = 1_000_000)]
    calls: u64,
    /// Seed of the whole run (each FMU and each restarted child derives its own).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Directory of `.fmu` archives (used if it holds any).
    #[arg(long, default_value = "target/fmu")]
    fmu_dir: PathBuf,
    /// Directory of the FMU cdylibs `lib<Model>.so` (used when `--fmu-dir` has no `.fmu`).
    #[arg(long, default_value = "target/release")]
    lib_dir: PathBuf,
    /// Fuzz only these FMUs (model identifiers; repeatable).
    #[arg(long)]
    only: Vec<String>,
    /// A call that uses more CPU time than this is a hang (s; the child's CPU time, so that the
    /// load of a shared machine does not count).
    #[arg(long, default_value_t = 10.0)]
    hang_secs: f64,
    /// A call that takes longer than this wall time is a hang too, whatever CPU it used (a
    /// deadlock or a sleep uses none); default 6 × --hang-secs.
    #[arg(long)]
    hang_wall_secs: Option<f64>,
    /// FMUs fuzzed at the same time (one child process each).
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// Most child restarts per FMU after deaths or hangs.
    #[arg(long, default_value_t = 20)]
    max_restarts: u32,
    /// Print every call of the children to stderr.
    #[arg(long)]
    trace: bool,
    /// Print calls slower than this many milliseconds to stderr.
    #[arg(long)]
    slow_ms: Option<f64>,
    /// Print a progress line per FMU (calls so far, deaths, hangs, fatals, NaN reads, slowest
    /// call) to stderr this often, s (0: never).
    #[arg(long, default_value_t = 60.0)]
    progress_secs: f64,
    /// Internal: run as the child fuzzing this shared library.
    #[arg(long, hide = true)]
    child: Option<PathBuf>,
    /// Internal: the child's modelDescription.xml.
    #[arg(long, hide = true)]
    xml: Option<PathBuf>,
}

/// One FMU to fuzz.
struct Target {
    name: String,
    lib: PathBuf,
    xml: Option<PathBuf>,
}

const MODELS: [&str; 7] =
    ["Atmosphere", "SolarArray", "Thermal", "Tether", "ElevationDrive", "AzimuthDrive", "Controller"];

fn targets(args: &Args, unpack: &Path) -> Result<Vec<Target>> {
    let mut out = vec![];
    let mut fmus: Vec<PathBuf> = std::fs::read_dir(&args.fmu_dir)
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.extension().is_some_and(|x| x == "fmu")).collect()
        })
        .unwrap_or_default();
    fmus.sort();
    if !fmus.is_empty() {
        for f in fmus {
            let name = f.file_stem().unwrap_or_default().to_string_lossy().into_owned();
            let dir = unpack.join(&name);
            // The importer's bounded unpacking (declared sizes checked, escaping paths refused).
            std::fs::create_dir_all(&dir).with_context(|| format!("{}", dir.display()))?;
            let bound = fmi_import::archive::max_unpacked_bytes().map_err(anyhow::Error::msg)?;
            fmi_import::archive::unpack(&f, &dir, bound)
                .map_err(|e| anyhow::anyhow!("unpacking {}: {e}", f.display()))?;
            let xml = dir.join("modelDescription.xml");
            let d =
                model_description::parse(&std::fs::read_to_string(&xml).with_context(|| format!("{}", xml.display()))?)
                    .with_context(|| format!("{}", xml.display()))?;
            let id = d.cs_model_identifier.unwrap_or(name.clone());
            out.push(Target {
                name: id.clone(),
                lib: dir.join("binaries").join(fmi_import::PLATFORM.0).join(format!("{id}.{}", fmi_import::PLATFORM.1)),
                xml: Some(xml),
            });
        }
    } else {
        for m in MODELS {
            let lib = args.lib_dir.join(format!("lib{m}.so"));
            if lib.exists() {
                out.push(Target { name: m.to_string(), lib, xml: None });
            }
        }
    }
    if !args.only.is_empty() {
        out.retain(|t| args.only.contains(&t.name));
    }
    if out.is_empty() {
        bail!(
            "no FMUs found: no .fmu in {} and no lib<Model>.so in {} (run `cargo xtask package` or `cargo build --release` of the FMU crates)",
            args.fmu_dir.display(),
            args.lib_dir.display()
        );
    }
    Ok(out)
}

#[derive(Default)]
struct Progress {
    beats: u64,
    last: Option<Instant>,
    result: Option<Counts>,
    tail: Vec<u8>,
    /// The child's last progress line, and the one being read.
    partial: Option<Counts>,
    progress_line: Option<Vec<u8>>,
}

/// How one child ended.
enum End {
    Done(Counts),
    Died { calls: u64, status: String },
    Hung { calls: u64 },
}

/// Prints the progress of one FMU: the finished children's `row` plus the running child's counts.
fn print_progress(name: &str, row: &Row, partial: Option<Counts>, beats: u64, t0: Instant) {
    let mut c = row.counts;
    match partial {
        Some(p) => c.add(&p),
        None => c.calls += beats,
    }
    eprintln!(
        "  {name}: {} calls so far, {} deaths, {} hangs, {} fatals, {} NaN reads, {} invalid; slowest call {:.3} s ({:.3} s CPU); {:.0} s",
        c.calls.max(row.counts.calls + beats),
        row.deaths,
        row.hangs,
        c.fatal,
        c.nan,
        c.invalid,
        c.max_call_us as f64 * 1e-6,
        c.max_call_cpu_us as f64 * 1e-6,
        t0.elapsed().as_secs_f64()
    );
}

/// CPU time (user + system) of process `pid`, s, from `/proc/<pid>/stat` (in clock ticks of
/// 1/100 s, the USER_HZ of Linux on x86-64); 0 if unreadable.
fn cpu_secs(pid: u32) -> f64 {
    let Ok(stat) = std::fs::read_to_string(format!("/proc/{pid}/stat")) else { return 0.0 };
    // the fields after the command name, which is in parentheses and may hold spaces
    let Some(rest) = stat.rfind(')').map(|i| &stat[i + 1..]) else { return 0.0 };
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

fn run_child(args: &Args, exe: &Path, t: &Target, seed: u64, calls: u64, row: &Row, t0: Instant) -> Result<End> {
    let (hang_cpu, trace, slow_ms) = (args.hang_secs, args.trace, args.slow_ms);
    let hang_wall = Duration::from_secs_f64(args.hang_wall_secs.unwrap_or(6.0 * args.hang_secs));
    let mut cmd = Command::new(exe);
    cmd.arg("--child").arg(&t.lib).arg("--seed").arg(seed.to_string()).arg("--calls").arg(calls.to_string());
    if let Some(x) = &t.xml {
        cmd.arg("--xml").arg(x);
    }
    if trace {
        cmd.arg("--trace");
    }
    if let Some(ms) = slow_ms {
        cmd.arg("--slow-ms").arg(ms.to_string());
    }
    let verbose = trace || slow_ms.is_some();
    let mut child =
        cmd.stdout(Stdio::piped()).stderr(if verbose { Stdio::inherit() } else { Stdio::null() }).spawn()?;
    let mut stdout = child.stdout.take().expect("piped");
    let prog = Arc::new(Mutex::new(Progress { last: Some(Instant::now()), ..Default::default() }));
    let p2 = prog.clone();
    let reader = std::thread::spawn(move || {
        let mut buf = [0u8; 65536];
        let mut in_result = false;
        loop {
            let n = match stdout.read(&mut buf) {
                Ok(0) | Err(_) => break,
                Ok(n) => n,
            };
            let mut p = p2.lock().unwrap_or_else(|e| e.into_inner());
            for &b in &buf[..n] {
                if in_result {
                    p.tail.push(b);
                } else if let Some(line) = p.progress_line.as_mut() {
                    if b == b'\n' {
                        let line = p.progress_line.take().unwrap_or_default();
                        if let Some(c) = Counts::parse(&String::from_utf8_lossy(&line)) {
                            p.partial = Some(c);
                        }
                    } else {
                        line.push(b);
                    }
                } else if b == b'.' {
                    p.beats += 1;
                } else if b == RESULT_MARK {
                    in_result = true;
                } else if b == PROGRESS_MARK {
                    p.progress_line = Some(vec![]);
                }
            }
            p.last = Some(Instant::now());
            if in_result {
                let line = String::from_utf8_lossy(&p.tail).into_owned();
                if line.contains('\n') {
                    p.result = Counts::parse(&line);
                }
            }
        }
    });
    let mut next_report = Instant::now() + Duration::from_secs_f64(args.progress_secs.max(1.0));
    let mut cpu_mark = (0u64, 0.0f64);
    loop {
        std::thread::sleep(Duration::from_millis(20));
        if args.progress_secs > 0.0 && Instant::now() >= next_report {
            next_report += Duration::from_secs_f64(args.progress_secs);
            let (partial, beats) = {
                let p = prog.lock().unwrap_or_else(|e| e.into_inner());
                (p.partial, p.beats)
            };
            print_progress(&t.name, row, partial, beats, t0);
        }
        if let Some(st) = child.try_wait()? {
            let _ = reader.join();
            let p = prog.lock().unwrap_or_else(|e| e.into_inner());
            return Ok(match (p.result, st.success()) {
                (Some(c), true) => End::Done(c),
                _ => End::Died { calls: p.beats, status: st.to_string() },
            });
        }
        let (since, beats) = {
            let p = prog.lock().unwrap_or_else(|e| e.into_inner());
            (p.last.map(|l| l.elapsed()), p.beats)
        };
        // CPU time of the child since its last heartbeat
        if beats != cpu_mark.0 {
            cpu_mark = (beats, cpu_secs(child.id()));
        }
        let cpu = cpu_secs(child.id()) - cpu_mark.1;
        if since.is_some_and(|w| w > hang_wall) || cpu > hang_cpu {
            let _ = child.kill();
            let _ = child.wait();
            let _ = reader.join();
            return Ok(End::Hung { calls: beats });
        }
    }
}

#[derive(Default, Clone)]
struct Row {
    counts: Counts,
    deaths: u32,
    hangs: u32,
    secs: f64,
}

fn segment_seed(seed: u64, name: &str, segment: u32) -> u64 {
    let mut x = seed ^ 0x5eed_f022_u64.wrapping_mul(segment as u64 + 1);
    for b in name.bytes() {
        x = (x ^ b as u64).wrapping_mul(0x100_0000_01b3);
    }
    gen::splitmix(&mut x)
}

fn fuzz_one(args: &Args, exe: &Path, t: &Target) -> Result<Row> {
    let t0 = Instant::now();
    let mut row = Row::default();
    let mut segment = 0u32;
    while row.counts.calls < args.calls {
        let seed = segment_seed(args.seed, &t.name, segment);
        let left = args.calls - row.counts.calls;
        let end = run_child(args, exe, t, seed, left, &row, t0)?;
        let (calls, what) = match end {
            End::Done(c) => {
                row.counts.add(&c);
                break;
            }
            End::Died { calls, status } => {
                row.deaths += 1;
                (calls, format!("died ({status})"))
            }
            End::Hung { calls } => {
                row.hangs += 1;
                (
                    calls,
                    format!(
                        "hung (a call took more than {} s of CPU or {} s of wall time)",
                        args.hang_secs,
                        args.hang_wall_secs.unwrap_or(6.0 * args.hang_secs)
                    ),
                )
            }
        };
        // the calls of the lost child count as made; their statuses are unknown
        row.counts.calls += calls.max(1);
        let xml = t.xml.as_ref().map(|x| format!(" --xml {}", x.display())).unwrap_or_default();
        eprintln!(
                "  {}: child {what} at call {calls}; reproduce with: fuzz-fmu --child {}{xml} --seed {seed} --calls {} --trace",
                t.name,
                t.lib.display(),
                calls + 1
            );
        segment += 1;
        if segment > args.max_restarts {
            eprintln!("  {}: giving up after {} restarts", t.name, args.max_restarts);
            break;
        }
    }
    row.secs = t0.elapsed().as_secs_f64();
    eprintln!("  {}: {} calls in {:.1} s", t.name, row.counts.calls, row.secs);
    Ok(row)
}

fn main() -> Result<()> {
    let args = Args::parse();
    if let Some(lib) = &args.child {
        return child::child_main(lib, args.xml.as_deref(), args.seed, args.calls, args.trace, args.slow_ms);
    }
    let exe = std::env::current_exe()?;
    let unpack = tempfile::Builder::new().prefix("fuzz-fmu-").tempdir()?;
    let targets = targets(&args, unpack.path())?;
    println!(
        "fuzz-fmu: {} calls per FMU, seed {}, hang bound {} s of CPU ({} s of wall time) per call, {} FMU(s) from {}",
        args.calls,
        args.seed,
        args.hang_secs,
        args.hang_wall_secs.unwrap_or(6.0 * args.hang_secs),
        targets.len(),
        targets[0].lib.parent().map(|p| p.display().to_string()).unwrap_or_default()
    );
    let next = std::sync::atomic::AtomicUsize::new(0);
    let rows: Mutex<Vec<(usize, String, Row)>> = Mutex::new(vec![]);
    std::thread::scope(|scope| {
        for _ in 0..args.jobs.max(1) {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                let Some(t) = targets.get(k) else { break };
                match fuzz_one(&args, &exe, t) {
                    Ok(row) => rows.lock().unwrap_or_else(|e| e.into_inner()).push((k, t.name.clone(), row)),
                    Err(e) => eprintln!("  {}: {e:#}", t.name),
                }
            });
        }
    });
    let mut rows = rows.into_inner().unwrap_or_else(|e| e.into_inner());
    rows.sort_by_key(|r| r.0);
    let rows: Vec<(String, Row)> = rows.into_iter().map(|(_, n, r)| (n, r)).collect();
    println!();
    println!(
        "| {:<15} | {:>9} | {:>6} | {:>5} | {:>6} | {:>8} | {:>8} | {:>4} | {:>8} | {:>8} | {:>8} | {:>7} | {:>10} | {:>9} |",
        "FMU",
        "calls",
        "deaths",
        "hangs",
        "fatals",
        "errors",
        "discards",
        "NaN",
        "unlogged",
        "steps OK",
        "refused",
        "time s",
        "max call s",
        "(CPU s)"
    );
    println!(
        "|{:-<17}|{:->11}|{:->8}|{:->7}|{:->8}|{:->10}|{:->10}|{:->6}|{:->10}|{:->10}|{:->10}|{:->9}|{:->12}|{:->11}|",
        "", "", "", "", "", "", "", "", "", "", "", "", "", ""
    );
    let mut bad = false;
    for (name, r) in &rows {
        let c = &r.counts;
        println!(
            "| {:<15} | {:>9} | {:>6} | {:>5} | {:>6} | {:>8} | {:>8} | {:>4} | {:>8} | {:>8} | {:>8} | {:>7.1} | {:>10.3} | {:>9.3} |",
            name,
            c.calls,
            r.deaths,
            r.hangs,
            c.fatal,
            c.error,
            c.discard,
            c.nan,
            c.unlogged,
            c.steps_ok,
            c.states_refused,
            r.secs,
            c.max_call_us as f64 * 1e-6,
            c.max_call_cpu_us as f64 * 1e-6
        );
        bad |= r.deaths > 0 || r.hangs > 0 || c.fatal > 0 || c.nan > 0 || c.invalid > 0;
    }
    if bad {
        println!("\nFAILED: deaths, hangs, fmi2Fatal, NaN reads or invalid statuses above");
        std::process::exit(1);
    }
    Ok(())
}
