//! Parameter studies (`driveline study`): the designs, the metrics against direct runs of the
//! changed model, the CSV independent of the thread count, bad files stopped before any run,
//! a failing variant reported in its row.

mod common;

use common::example;
use driveline::model::Model;
use driveline::study::{Design, Study};
use driveline::transient::{Scenario, run};

fn study(text: &str) -> Result<Study, String> {
    Study::from_toml_str(text, "s.toml", example("x").parent().unwrap()).map_err(|e| e.to_string())
}

const HEAD: &str = "format = \"driveline-study/1\"\nmodel = \"compact_fwd_car.toml\"\n";

const STIFFNESS: &str =
    "[[parameter]]\nname = \"clutch.drive[2].stiffness\"\nvalues = [400.0, 600.0, 800.0]\n";

const TIP_IN: &str = "[[analysis]]\nname = \"tip_in\"\nscenario = \"surging_tip_in.toml\"\n";

#[test]
fn a_grid_varies_the_first_parameter_slowest_and_a_hypercube_fills_every_stratum() {
    let grid = study(&format!(
        "{HEAD}{STIFFNESS}[[parameter]]\nname = \"clutch.drive[2].hysteresis\"\n\
         range = [5.0, 20.0]\ncount = 4\n[[analysis]]\nname = \"m\"\n\
         [[metric]]\nanalysis = \"m\"\nkind = \"natural_frequency\"\n"
    ))
    .unwrap();
    let v = grid.variants();
    assert_eq!(v.len(), 12);
    assert_eq!(v[0], [400.0, 5.0]);
    assert_eq!(v[1], [400.0, 10.0]);
    assert_eq!(v[3], [400.0, 20.0]);
    assert_eq!(v[4], [600.0, 5.0]);
    let text = |seed: u64| {
        format!(
            "{HEAD}design = \"latin-hypercube\"\nsamples = 10\nseed = {seed}\n\
             [[parameter]]\nname = \"flywheel.inertia\"\nrange = [0.1, 0.2]\n\
             [[parameter]]\nname = \"mesh1.backlash\"\nrange = [5e-5, 2e-4]\n\
             [[analysis]]\nname = \"m\"\n[[metric]]\nanalysis = \"m\"\nkind = \"natural_frequency\"\n"
        )
    };
    let lhs = study(&text(7)).unwrap();
    assert_eq!(
        lhs.design,
        Design::LatinHypercube {
            samples: 10,
            seed: 7
        }
    );
    let v = lhs.variants();
    assert_eq!(v, study(&text(7)).unwrap().variants(), "seeded: the same");
    assert_ne!(
        v,
        study(&text(8)).unwrap().variants(),
        "another seed, others"
    );
    for (p, (from, to)) in [(0, (0.1, 0.2)), (1, (5e-5, 2e-4))] {
        let mut strata: Vec<usize> = v
            .iter()
            .map(|x| ((x[p] - from) / (to - from) * 10.0).floor() as usize)
            .collect();
        strata.sort_unstable();
        assert_eq!(
            strata,
            (0..10).collect::<Vec<_>>(),
            "one sample per stratum"
        );
    }
}

/// The metrics of a variant are those of a direct run of the model with the value set in its
/// file: the first natural frequency of the loaded configuration, the tip-in's peak drive
/// shaft torque (of the recorded channel), the surging frequency.
#[test]
fn a_variants_metrics_are_those_of_the_changed_model() {
    let s = study(&format!(
        "{HEAD}{STIFFNESS}{TIP_IN}[[analysis]]\nname = \"loaded\"\nconfiguration = \"clutch=drive2\"\n\
         [[metric]]\nanalysis = \"loaded\"\nkind = \"natural_frequency\"\nmode = 1\n\
         [[metric]]\nanalysis = \"tip_in\"\nkind = \"peak\"\nof = \"driveshaft_left.torque\"\n\
         [[metric]]\nanalysis = \"tip_in\"\nkind = \"surging_frequency\"\n"
    ))
    .unwrap();
    let metrics = s.run_variant(&[800.0]).unwrap();
    let text = std::fs::read_to_string(example("compact_fwd_car.toml"))
        .unwrap()
        .replace(
            "{ until = 0.2793, stiffness = 600.0,  hysteresis = 12.0 }",
            "{ until = 0.2793, stiffness = 800.0,  hysteresis = 12.0 }",
        );
    let model = Model::from_toml_str(&text, "changed.toml").unwrap();
    let asm = driveline::Assembly::new(&model).unwrap();
    let cfg = driveline::Configuration::parse(&asm, "clutch=drive2").unwrap();
    let modes = driveline::modal::solve(&asm, &cfg, None).unwrap();
    let f1 = modes.frequencies_hz()[modes.rigid_body_count()];
    assert_eq!(metrics[0], f1);
    let scenario = Scenario::from_path(&example("surging_tip_in.toml")).unwrap();
    let out = run(
        &scenario.apply_to(&model).unwrap(),
        &scenario,
        scenario.solver_options(),
        &mut |_| {},
    )
    .unwrap();
    // The recorded channel's largest magnitude (at the output interval).
    let recorded = out.recording.column("driveshaft_left.torque").unwrap();
    assert_eq!(
        metrics[1],
        recorded.iter().fold(0.0f64, |m, x| m.max(x.abs()))
    );
    assert_eq!(
        metrics[2],
        out.summary.surging.unwrap().frequency_hz.unwrap()
    );
    // The stiffer main stage raises the loaded configuration's surging mode.
    assert!(metrics[0] > s.run_variant(&[400.0]).unwrap()[0]);
}

#[test]
fn bad_study_files_stop_before_any_run_naming_the_field() {
    let modal =
        "[[analysis]]\nname = \"m\"\n[[metric]]\nanalysis = \"m\"\nkind = \"natural_frequency\"\n";
    let cases = [
        (
            format!(
                "{HEAD}[[parameter]]\nname = \"clutch.drive[2].stifness\"\nvalues = [1.0]\n{modal}"
            ),
            vec![
                "'parameter[1].name'",
                "no parameter 'clutch.drive[2].stifness'",
            ],
        ),
        (
            format!("{HEAD}[[parameter]]\nname = \"solver.step\"\nvalues = [1e-4]\n{modal}"),
            vec!["'parameter[1].name'", "not a physical parameter"],
        ),
        (
            format!("{HEAD}design = \"latin-hypercube\"\nsamples = 4\n{STIFFNESS}{modal}"),
            vec!["'parameter[1].values'", "samples ranges"],
        ),
        (
            format!(
                "{HEAD}{STIFFNESS}{TIP_IN}[[metric]]\nanalysis = \"tip_in\"\nkind = \"rms\"\nof = \"flywheel.sped\"\n"
            ),
            vec!["'metric[1].of'", "'flywheel.sped' is no recorded channel"],
        ),
        (
            // The run records the rpm of the model's output nodes only.
            format!(
                "{HEAD}{STIFFNESS}{TIP_IN}[[metric]]\nanalysis = \"tip_in\"\nkind = \"peak\"\nof = \"side_left.rpm\"\n"
            ),
            vec!["'metric[1].of'", "'side_left.rpm' is no recorded channel"],
        ),
        (
            format!(
                "{HEAD}{STIFFNESS}{TIP_IN}[[metric]]\nanalysis = \"tip_in\"\nkind = \"impacts\"\nof = \"mesh1\"\n"
            ),
            vec!["'metric[1].kind'", "summary.kind = \\\"rattle\\\""],
        ),
        (
            format!(
                "{HEAD}{STIFFNESS}{TIP_IN}[[metric]]\nanalysis = \"tip_in\"\nkind = \"force_std\"\nof = \"clutch\"\n"
            ),
            vec![
                "'metric[1].of'",
                "'clutch' is not a gear mesh with backlash",
            ],
        ),
        (
            format!(
                "{HEAD}{STIFFNESS}[[analysis]]\nname = \"m\"\n[[metric]]\nanalysis = \"n\"\nkind = \"natural_frequency\"\n"
            ),
            vec!["'metric[1].analysis'", "no analysis 'n'"],
        ),
    ];
    let recorded = format!(
        "{HEAD}{STIFFNESS}{TIP_IN}[[metric]]\nanalysis = \"tip_in\"\nkind = \"peak\"\nof = \"side_left.speed\"\n"
    );
    assert!(study(&recorded).is_ok(), "every node's speed is recorded");
    for (text, expected) in cases {
        let e = study(&text)
            .err()
            .unwrap_or_else(|| panic!("accepted: {text}"));
        for part in expected {
            let part = part.replace("\\\"", "\"");
            assert!(e.contains(&part), "{e}\n(expected {part})");
        }
    }
}

/// A combination the model refuses (a main stage starting before the idle stage ends) is
/// reported in its row; the others run.
#[test]
fn an_invalid_combination_is_reported_in_its_row() {
    let s = study(&format!(
        "{HEAD}[[parameter]]\nname = \"clutch.drive[1].until\"\nvalues = [0.0524, 0.5]\n\
         [[analysis]]\nname = \"m\"\n[[metric]]\nanalysis = \"m\"\nkind = \"natural_frequency\"\n"
    ))
    .unwrap();
    let results: Vec<_> = s.variants().iter().map(|v| s.run_variant(v)).collect();
    assert!(results[0].is_ok(), "{:?}", results[0]);
    let e = results[1].as_ref().unwrap_err();
    assert!(
        e.contains("clutch.drive[1].until = 0.5") && e.contains("stage limits must increase"),
        "{e}"
    );
}

/// The example study's CSV is the same, bit for bit, on one thread and on two.
#[test]
fn the_csv_does_not_depend_on_the_thread_count() {
    let run = |threads: &str| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_driveline"))
            .args(["study", "--threads", threads])
            .arg(example("clutch_damper_study.toml"))
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(out.stderr.is_empty(), "no progress bar off a terminal");
        String::from_utf8(out.stdout).unwrap()
    };
    let one = run("1");
    assert_eq!(one, run("2"));
    let lines: Vec<&str> = one.lines().collect();
    assert_eq!(lines.len(), 10, "a header and nine variants");
    assert!(lines[0].starts_with("clutch.drive[2].stiffness [N.m/rad],"));
    assert!(
        lines[1..].iter().all(|l| l.ends_with(',')),
        "no variant failed"
    );
}

/// `--plot` draws the chosen metric (lines per value of the second parameter, or a heat map
/// over both) and a metric the study does not have is refused before any run.
#[test]
fn the_plots_name_their_metric_and_a_bad_metric_stops_the_study() {
    let dir = std::env::temp_dir().join(format!("driveline-study-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let study_file = dir.join("small.toml");
    std::fs::write(
        &study_file,
        format!(
            "{}\n[[parameter]]\nname = \"clutch.drive[2].stiffness\"\nvalues = [400.0, 800.0]\n\
             [[parameter]]\nname = \"flywheel.inertia\"\nvalues = [0.12, 0.18]\n\
             [[analysis]]\nname = \"loaded\"\nconfiguration = \"clutch=drive2\"\n\
             [[metric]]\nanalysis = \"loaded\"\nkind = \"natural_frequency\"\n",
            HEAD.replace(
                "compact_fwd_car.toml",
                &example("compact_fwd_car.toml").display().to_string()
            )
        ),
    )
    .unwrap();
    let run = |extra: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_driveline"))
            .arg("study")
            .arg(&study_file)
            .args(extra)
            .output()
            .unwrap()
    };
    for (svg, extra) in [("lines.svg", vec![]), ("heat.svg", vec!["--heat-map"])] {
        let path = dir.join(svg);
        let mut args = vec!["--plot", path.to_str().unwrap(), "--metric", "loaded.f1"];
        args.extend(extra);
        let out = run(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("loaded.f1") && text.contains("<svg"), "{svg}");
    }
    let lines = std::fs::read_to_string(dir.join("lines.svg")).unwrap();
    assert!(lines.contains("flywheel.inertia = 0.12") && lines.contains("flywheel.inertia = 0.18"));
    let out = run(&[
        "--plot",
        dir.join("x.svg").to_str().unwrap(),
        "--metric",
        "f9",
    ]);
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && e.contains("no metric 'f9'"), "{e}");
    assert!(out.stdout.is_empty(), "refused before any run");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A run-up analysis: the largest order amplitude at a node and its speed are those of the
/// run-up of the changed model, computed directly; a node the run-up does not output and an
/// order it does not excite are refused.
#[test]
fn a_runup_metric_is_the_runup_of_the_changed_model() {
    let head = "format = \"driveline-study/1\"\nmodel = \"paper_test_rig.toml\"\n\
                [[parameter]]\nname = \"flywheel.inertia\"\nvalues = [0.2]\n\
                [[analysis]]\nname = \"runup\"\nrunup = \"runup_test_rig.toml\"\n";
    let metric = |of: &str, order: f64, kind: &str| {
        format!(
            "[[metric]]\nanalysis = \"runup\"\nkind = \"{kind}\"\nof = \"{of}\"\norder = {order:?}\n"
        )
    };
    let s = study(&format!(
        "{head}{}{}",
        metric("wheel", 2.0, "order_peak"),
        metric("wheel", 2.0, "order_peak_rpm")
    ))
    .unwrap();
    let got = s.run_variant(&[0.2]).unwrap();
    let mut model = Model::from_path(&example("paper_test_rig.toml")).unwrap();
    let fly = model.node_index("flywheel").unwrap();
    model.nodes[fly].inertia = Some(0.2);
    let asm = driveline::Assembly::new(&model).unwrap();
    let spec =
        driveline::frequency::runup::RunupSpec::from_path(&example("runup_test_rig.toml")).unwrap();
    let r = driveline::frequency::runup::Runup::new(&asm, &spec)
        .unwrap()
        .sweep()
        .unwrap();
    let node = r.nodes.iter().position(|n| n == "wheel").unwrap();
    let k = r.orders.iter().position(|&o| o == 2.0).unwrap();
    let a = &r.amplitude[node][k];
    let peak = a.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let at = a.iter().position(|&x| x == peak).unwrap();
    assert_eq!(got, [peak, r.rpm[at]]);
    assert!(
        r.rpm[at] > 300.0 && r.rpm[at] < 3000.0,
        "a resonance inside the sweep"
    );
    let e = study(&format!(
        "{head}{}",
        metric("crankshaft", 2.0, "order_peak")
    ))
    .unwrap_err();
    assert!(
        e.contains("'metric[1].of'") && e.contains("not an output of the run-up"),
        "{e}"
    );
    let e = study(&format!("{head}{}", metric("wheel", 3.0, "order_peak"))).unwrap_err();
    assert!(
        e.contains("'metric[1].order'") && e.contains("no order 3"),
        "{e}"
    );
}
