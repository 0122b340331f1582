//! Every shipped system initialises and runs under each initialization pattern a conformant FMI
//! 2.0 master may follow (iterate to a fixed point, one sweep, no propagation: every input at its
//! start value), in the graph order and in its reverse (every consumer before its producers).
//! Every system ends the window on the coupled trajectory of the default run (iterate, graph
//! order). FMUs whose inputs are unusable during initialisation fall back to their start values;
//! the Thermal and Tether FMUs start from the equilibrium of the inputs of their first step
//! (whatever the initialisation sequence was), so under `iterate` every order ends equal to
//! 1e-9 relative. Under `once` and `none` a master hands each FMU's first step outputs its
//! producers computed from unpropagated inputs: the coupled aerostats (`aerostat-*.ssd`) then
//! run a transient that the controller regulates away; they are checked at the end of a settling
//! window of 1800 s, within 1e-3 relative, except the columns that integrate the transient and
//! keep it (the reaction wheel's momentum, which nothing but unloading removes, and the energy
//! counters). Every other system ends its 60 s window equal to 1e-9.

use aerostat_master::{InitOrder, InitPattern, RunOptions, Simulation};
use integration_tests::{example, fmu_dir, root};

/// Window of a run (s) and base step.
const WINDOW: f64 = 60.0;
const STEP: f64 = 0.05;
/// Settling window of the coupled aerostats under `once` and `none` (s), and the tolerance the
/// regulated columns meet at its end (measured worst: 5.5e-4, `aerostat-gust.ssd`, none).
const SETTLING_WINDOW: f64 = 1800.0;
const SETTLED_TOLERANCE: f64 = 1e-3;
/// Equal: the tolerance of every other comparison.
const EQUAL_TOLERANCE: f64 = 1e-9;

/// A coupled aerostat: a transient follows an initialisation without propagation.
fn settles(ssd: &str) -> bool {
    ssd.starts_with("aerostat-") && !ssd.contains("uncoupled")
}

/// Columns that integrate the first step's transient and keep it: the wheel's momentum (and what
/// follows from it) and the energy counters.
fn keeps_the_transient(column: &str) -> bool {
    column.contains("wheel")
        || column.contains("energy")
        || column.contains("unload")
        || column == "AzimuthDrive.total_power"
}

/// The columns and the last row of a run, or why it failed.
type RunEnd = Result<(Vec<String>, Vec<f64>), String>;

fn run(ssd: &str, init: InitPattern, order: InitOrder, stop: f64) -> RunEnd {
    let multirate = ssd.starts_with("aerostat-") && !ssd.contains("uncoupled");
    let opts = RunOptions {
        start: Some(0.0),
        stop: Some(stop),
        step: STEP,
        // A coarser Thermal mesh than the scenarios' keeps 84 runs short; the patterns do not
        // depend on it.
        sets: if multirate || ssd.starts_with("thermal") { vec!["Thermal.n_elements=300".into()] } else { vec![] },
        component_steps: if multirate {
            vec![("Thermal".into(), 20.0), ("SolarArray".into(), 1.0), ("Tether".into(), 1.0)]
        } else {
            vec![]
        },
        fmu_dir: fmu_dir(),
        init,
        init_order: order,
        ..Default::default()
    };
    let mut sim = Simulation::load(&example(ssd), &opts).map_err(|e| format!("load: {e:#}"))?;
    sim.initialize().map_err(|e| format!("initialize: {e:#}"))?;
    loop {
        match sim.step() {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(format!("step at t = {}: {e:#}", sim.time)),
        }
    }
    let mut row = Vec::new();
    sim.record(&mut row).map_err(|e| e.to_string())?;
    Ok((sim.columns.clone(), row))
}

#[test]
fn every_system_runs_under_every_initialization_pattern_in_both_orders() {
    let mut systems: Vec<String> = std::fs::read_dir(root().join("examples"))
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".ssd"))
        .collect();
    systems.sort();
    assert!(systems.len() >= 14, "{systems:?}");
    let mut failures = Vec::new();
    let mut table = vec![
        "| system | window | iterate, graph | iterate, reverse | once, graph | once, reverse | none, graph | none, reverse |"
            .to_string(),
        "|---|---|---|---|---|---|---|---|".to_string(),
    ];
    let cells: Vec<(InitPattern, InitOrder)> = [InitPattern::Iterate, InitPattern::Once, InitPattern::None]
        .into_iter()
        .flat_map(|i| [InitOrder::Graph, InitOrder::Reverse].map(|o| (i, o)))
        .collect();
    for ssd in &systems {
        let window = if settles(ssd) { SETTLING_WINDOW } else { WINDOW };
        // the reference and the six cells, two at a time (the machine's cores)
        let mut runs: Vec<RunEnd> = Vec::new();
        let jobs: Vec<(InitPattern, InitOrder)> =
            std::iter::once((InitPattern::Iterate, InitOrder::Graph)).chain(cells.iter().copied()).collect();
        for pair in jobs.chunks(2) {
            let out: Vec<_> = std::thread::scope(|scope| {
                let handles: Vec<_> = pair.iter().map(|&(i, o)| scope.spawn(move || run(ssd, i, o, window))).collect();
                handles.into_iter().map(|h| h.join().expect("run thread")).collect()
            });
            runs.extend(out);
        }
        let (cols, reference) = runs.remove(0).unwrap_or_else(|e| panic!("{ssd}: {e}"));
        let mut row_cells = Vec::new();
        for (&(init, order), result) in cells.iter().zip(runs) {
            let cell = match result {
                Err(e) => {
                    failures.push(format!("{ssd} {init:?} {order:?}: {e}"));
                    "fails".to_string()
                }
                Ok((_, row)) => {
                    let transient = settles(ssd) && init != InitPattern::Iterate;
                    let worst = |keep: bool| {
                        cols.iter()
                            .enumerate()
                            .filter(|(_, c)| keeps_the_transient(c) == keep)
                            .map(|(i, c)| {
                                let (a, b) = (reference[i + 1], row[i + 1]);
                                ((a - b).abs() / a.abs().max(1.0), c.as_str())
                            })
                            .fold((0.0, ""), |w, x| if x.0 > w.0 { x } else { w })
                    };
                    let (regulated, kept) = (worst(false), worst(true));
                    let (checked, tolerance) = if transient {
                        (regulated, SETTLED_TOLERANCE)
                    } else {
                        (if kept.0 > regulated.0 { kept } else { regulated }, EQUAL_TOLERANCE)
                    };
                    if checked.0 > tolerance {
                        failures.push(format!(
                            "{ssd} {init:?} {order:?}: {} differs by {:.3e} relative at t = {window} s (tolerance {tolerance:e})",
                            checked.1, checked.0
                        ));
                    }
                    match (checked.0 == 0.0 && kept.0 == 0.0, transient) {
                        (true, _) => "equal".to_string(),
                        (false, false) => format!("{:.1e} ({})", checked.0, checked.1),
                        (_, true) => {
                            format!("{:.1e} ({}); kept: {:.1e} ({})", regulated.0, regulated.1, kept.0, kept.1)
                        }
                    }
                }
            };
            row_cells.push(cell);
        }
        table.push(format!("| {ssd} | {window} s | {} |", row_cells.join(" | ")));
    }
    let text = table.join("\n");
    println!("{text}");
    let out = root().join("results");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("init-patterns.md"), format!("{text}\n")).unwrap();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
