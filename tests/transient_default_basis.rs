//! The default pseudo-modal basis (issue 19.3): every mode up to `1 / (10 step)` plus the
//! static-correction modes of closed contacts, without a warning; the same default for the
//! library and the scenario file (the FMU's: tests/fmu_defaults.rs); an explicit count keeps
//! its warning.

use driveline::model::Model;
use driveline::transient::{Scenario, Simulator, SolverOptions, default_max_frequency_hz};

/// The default car loaded at 2000 rpm under `torque`.
fn car(options: SolverOptions, torque: f64) -> Simulator {
    let mut sim = Simulator::new(&Model::default_model(), options).unwrap();
    sim.initialize(2000.0, torque).unwrap();
    sim
}

#[test]
fn the_default_keeps_the_modes_to_a_tenth_of_the_step_and_the_contacts_without_a_warning() {
    let options = SolverOptions::default();
    assert_eq!(options.modes, None);
    assert_eq!(options.max_frequency_hz, Some(1000.0));
    assert_eq!(default_max_frequency_hz(1e-4), 1000.0);
    for torque in [0.0, 6.2, 80.0, -50.0] {
        let sim = car(options.clone(), torque);
        assert!(sim.warnings().is_empty(), "{torque}: {:?}", sim.warnings());
        let all = driveline::modal::solve(sim.assembly(), sim.configuration(), None)
            .unwrap()
            .frequencies_hz();
        let below = all.iter().filter(|&&f| f <= 1000.0).count();
        let kept = sim.basis_frequencies_hz();
        // The lowest modes up to the limit, all of them, and static-correction modes above it
        // (the loose gears' contacts, 4.6-6.7 kHz), which do not warn.
        assert_eq!(&kept[..below], &all[..below], "{torque}");
        assert!(kept.len() > below, "{torque}: {kept:?}");
        assert!(kept[below..].iter().all(|&f| f > 1000.0), "{torque}");
        assert!(kept.len() < all.len(), "{torque}: a truncated basis");
    }
    // 20 modes, given explicitly, keep a mode above 1000 Hz: that choice warns.
    let explicit = SolverOptions::default().retaining(Some(20), None);
    assert_eq!(
        (explicit.modes, explicit.max_frequency_hz),
        (Some(20), None)
    );
    let sim = car(explicit, 80.0);
    assert!(
        sim.warnings()
            .iter()
            .any(|w| w.contains("highest retained mode")),
        "{:?}",
        sim.warnings()
    );
    // Both limits: the lower wins, no warning below the step's limit.
    let both = SolverOptions::default().retaining(Some(20), Some(900.0));
    let sim = car(both, 80.0);
    assert!(sim.warnings().is_empty(), "{:?}", sim.warnings());
}

#[test]
fn the_limit_follows_the_step_in_scenario_files() {
    let text = |step: &str, extra: &str| {
        format!(
            "format = \"driveline-scenario/1\"\nduration = 0.1\nstep = {step}\n{extra}\n\
             [excitation]\nmean_torque = 80.0\n"
        )
    };
    let at = |step: &str, extra: &str| {
        Scenario::from_toml_str(&text(step, extra), "s.toml", None)
            .unwrap()
            .solver_options()
    };
    // One default: the library's at its step, the scenario's at any.
    let default = at("1.0e-4", "");
    assert_eq!(
        (default.modes, default.max_frequency_hz),
        (
            SolverOptions::default().modes,
            SolverOptions::default().max_frequency_hz
        )
    );
    let fine = at("1.0e-5", "");
    assert_eq!((fine.modes, fine.max_frequency_hz), (None, Some(10_000.0)));
    let count = at("1.0e-4", "modes = 20");
    assert_eq!((count.modes, count.max_frequency_hz), (Some(20), None));
    let frequency = at("1.0e-4", "max_frequency = 500.0");
    assert_eq!(
        (frequency.modes, frequency.max_frequency_hz),
        (None, Some(500.0))
    );
    let both = at("1.0e-4", "modes = 8\nmax_frequency = 500.0");
    assert_eq!((both.modes, both.max_frequency_hz), (Some(8), Some(500.0)));
}

/// A torque history: its name, the torque at the start, the torque at a time, the number of
/// 1 ms communication periods.
type History<'a> = (&'a str, f64, &'a dyn Fn(f64) -> f64, usize);

/// Torque histories in which the loose 1st gear of the car once chattered with the default
/// basis (its contact carried by too little of the basis: state changes without end within one
/// step, a discarded FMU step): a jump from 30 to 60 N·m at 2000 rpm, and a tip-in 6.2 -> 80 N·m
/// over 0.05-0.10 s sampled at 1 ms communication points (as fmpy drives the FMU). Both run, and
/// their flywheel speeds agree with those of the full-coordinate solver.
#[test]
fn the_default_basis_runs_a_load_jump_and_a_sampled_tip_in() {
    let tip_in = |t: f64| 6.2 + (80.0 - 6.2) * ((t - 0.05) / 0.05).clamp(0.0, 1.0);
    let histories: [History; 2] = [
        ("30 -> 60 N·m", 30.0, &|_| 60.0, 100),
        ("sampled tip-in", 6.2, &tip_in, 1000),
    ];
    for (name, start, torque, periods) in histories {
        let full = SolverOptions {
            solver: driveline::transient::SolverKind::Full,
            ..SolverOptions::default()
        };
        let mut runs = [car(SolverOptions::default(), start), car(full, start)];
        let mut worst = 0.0f64;
        for k in 0..periods {
            let held = torque(k as f64 * 1e-3);
            for sim in &mut runs {
                for _ in 0..10 {
                    sim.step(held)
                        .unwrap_or_else(|e| panic!("{name}: {e} at period {k}"));
                }
            }
            let [a, b] = &runs;
            let input = a.assembly().input_node();
            worst = worst.max((a.speed(input) - b.speed(input)).abs());
        }
        let (switches, full_switches) = (runs[0].switches(), runs[1].switches());
        eprintln!(
            "{name}: switches {switches} (full {full_switches}), worst flywheel speed \
             difference {worst:.3e} rad/s"
        );
        // The contacts change state as often as in the full solver, give or take the
        // truncation's share of the rattle (a third).
        assert!(
            3 * switches <= 4 * full_switches && 3 * full_switches <= 4 * switches,
            "{name}: {switches} switches, full {full_switches}"
        );
        // 1e-5 of the speed (2000 rpm): the dropped modes' error on the flywheel, above 1000
        // Hz and damped, is far below the surging amplitude (tens of rad/s).
        assert!(
            worst < 1e-5 * 2000.0 * std::f64::consts::PI / 30.0,
            "{name}: {worst}"
        );
    }
}
