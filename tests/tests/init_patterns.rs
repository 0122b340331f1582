//! Every shipped system initialises and runs under each initialization pattern a conformant FMI
//! 2.0 master may follow (iterate to a fixed point, one sweep, no propagation: every input at its
//! start value), in the graph order and in its reverse (every consumer before its producers).
//! Systems without the Thermal FMU end the window on the coupled trajectory of the default run
//! (iterate, graph order) to 1e-9 relative; the Thermal-coupled ones are only required to run, as
//! Thermal's initial equilibrium follows the inputs it had at initialization (see the Thermal
//! README) and relaxes to the coupled one over hours.

use aerostat_master::{InitOrder, InitPattern, RunOptions, Simulation};
use integration_tests::{example, fmu_dir, root};

/// Window of every run (s) and base step.
const WINDOW: f64 = 60.0;
const STEP: f64 = 0.05;

fn run(ssd: &str, init: InitPattern, order: InitOrder) -> Result<(Vec<String>, Vec<f64>), String> {
    let multirate = ssd.starts_with("aerostat-") && !ssd.contains("uncoupled");
    let opts = RunOptions {
        start: Some(0.0),
        stop: Some(WINDOW),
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
        "| system | iterate, graph | iterate, reverse | once, graph | once, reverse | none, graph | none, reverse |"
            .to_string(),
        "|---|---|---|---|---|---|---|".to_string(),
    ];
    for ssd in &systems {
        let thermal = std::fs::read_to_string(example(ssd)).unwrap().contains("Thermal.fmu");
        let (cols, reference) =
            run(ssd, InitPattern::Iterate, InitOrder::Graph).unwrap_or_else(|e| panic!("{ssd}: {e}"));
        let mut cells = Vec::new();
        for init in [InitPattern::Iterate, InitPattern::Once, InitPattern::None] {
            for order in [InitOrder::Graph, InitOrder::Reverse] {
                let cell = match run(ssd, init, order) {
                    Err(e) => {
                        failures.push(format!("{ssd} {init:?} {order:?}: {e}"));
                        "fails".to_string()
                    }
                    Ok((_, row)) => {
                        let (worst, col) = cols
                            .iter()
                            .enumerate()
                            .map(|(i, c)| {
                                let (a, b) = (reference[i + 1], row[i + 1]);
                                ((a - b).abs() / a.abs().max(1.0), c.as_str())
                            })
                            .fold((0.0, ""), |w, x| if x.0 > w.0 { x } else { w });
                        if !thermal && worst > 1e-9 {
                            failures.push(format!(
                                "{ssd} {init:?} {order:?}: {col} differs by {worst:.3e} relative at t = {WINDOW} s"
                            ));
                        }
                        if worst == 0.0 {
                            "runs, equal".to_string()
                        } else {
                            format!("runs, {worst:.1e} ({col})")
                        }
                    }
                };
                cells.push(cell);
            }
        }
        table.push(format!("| {ssd} | {} |", cells.join(" | ")));
    }
    let text = table.join("\n");
    println!("{text}");
    let out = root().join("results");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("init-patterns.md"), format!("{text}\n")).unwrap();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
