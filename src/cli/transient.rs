//! `driveline transient`: time response to a scenario (CSV, summary, plot).

use anyhow::{Context, bail};
use driveline::model::Model;
use driveline::transient::run::RunError;
use driveline::transient::{self, Recording, Scenario, SolverKind, TransientError};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Model file (TOML or .json); default: the scenario's `model`, else the embedded compact
    /// FWD car.
    model: Option<PathBuf>,
    /// Scenario file (`driveline-scenario/1`).
    #[arg(long)]
    scenario: PathBuf,
    /// CSV file to write (default: standard output, unless --json is given).
    #[arg(long)]
    output: Option<PathBuf>,
    /// Integrator (overrides the scenario).
    #[arg(long, value_parser = ["pseudo-modal", "full"])]
    solver: Option<String>,
    /// Number of retained modes, rigid-body modes included (pseudo-modal; overrides the
    /// scenario, and alone also its frequency limit). Default: every mode up to
    /// 1/(10 step), plus the static-correction modes of closed contacts.
    #[arg(long)]
    modes: Option<usize>,
    /// Retain the modes up to this frequency, Hz (pseudo-modal; overrides the scenario; with
    /// --modes, both limits).
    #[arg(long)]
    max_frequency: Option<f64>,
    /// Print the summary as one JSON object on standard output.
    #[arg(long)]
    json: bool,
    /// Write an SVG plot of the channels given by --channels.
    #[arg(long, requires = "channels")]
    plot: Option<PathBuf>,
    /// Comma-separated CSV column names to plot, e.g. `flywheel.rpm,crown.rpm`.
    #[arg(long, value_delimiter = ',')]
    channels: Vec<String>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let scenario = Scenario::from_path(&args.scenario)?;
    let model = match (&args.model, &scenario.model) {
        (Some(p), _) | (None, Some(p)) => Model::from_path(p)?,
        (None, None) => Model::default_model(),
    };
    let model = scenario.apply_to(&model)?;
    let mut options = scenario.solver_options();
    if let Some(s) = &args.solver {
        options.solver = if s == "full" {
            SolverKind::Full
        } else {
            SolverKind::PseudoModal
        };
    }
    if args.modes.is_some() || args.max_frequency.is_some() {
        options = options.retaining(args.modes, args.max_frequency);
    }
    let columns_check = |rec: &Recording| -> anyhow::Result<()> {
        for c in &args.channels {
            if !rec.columns.contains(c) {
                bail!(
                    "--channels: no column '{c}' (columns: {})",
                    rec.columns.join(", ")
                );
            }
        }
        Ok(())
    };
    let long = scenario.duration / scenario.step >= 1e5;
    let mut progress = |f: f64| {
        if long {
            eprintln!("transient: {:.0} % done", 100.0 * f);
        }
    };
    // Errors of the assembly name the model file; the others get the files of the run.
    let out = transient::run(&model, &scenario, options, &mut progress).map_err(|e| match e {
        RunError::Engine(TransientError::Assembly(_)) => anyhow::Error::new(e),
        _ => anyhow::Error::new(e).context(format!("{}: scenario {}", model.file, scenario.file)),
    })?;
    columns_check(&out.recording)?;
    match &args.output {
        Some(path) => {
            let file = std::fs::File::create(path)
                .with_context(|| format!("creating {}", path.display()))?;
            let mut w = std::io::BufWriter::new(file);
            driveline::io::csv::write_recording(&mut w, &out.recording)?;
        }
        None if !args.json => {
            let stdout = std::io::stdout();
            let mut w = std::io::BufWriter::new(stdout.lock());
            driveline::io::csv::write_recording(&mut w, &out.recording)?;
        }
        None => {}
    }
    if let Some(path) = &args.plot {
        plot(&out.recording, &args.channels, path)?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&out.summary)?);
    } else {
        eprintln!("{}", serde_json::to_string_pretty(&out.summary)?);
    }
    Ok(())
}

/// Line plot of the chosen channels against time (SVG, plotters).
fn plot(rec: &Recording, channels: &[String], path: &PathBuf) -> anyhow::Result<()> {
    use plotters::prelude::*;
    let time = rec.column("time").expect("time column");
    let series: Vec<(String, Vec<f64>)> = channels
        .iter()
        .map(|c| (c.clone(), rec.column(c).expect("checked")))
        .collect();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, v) in &series {
        for &x in v.iter().filter(|x| x.is_finite()) {
            lo = lo.min(x);
            hi = hi.max(x);
        }
    }
    if lo.is_nan() || hi.is_nan() || lo >= hi {
        lo -= 1.0;
        hi += 1.0;
    }
    let pad = 0.05 * (hi - lo);
    let root = SVGBackend::new(path, (1000, 600)).into_drawing_area();
    root.fill(&WHITE)
        .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
    let t_end = time.last().copied().unwrap_or(1.0);
    let mut chart = ChartBuilder::on(&root)
        .margin(20)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .caption(channels.join(", "), ("sans-serif", 20))
        .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))
        .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
    chart
        .configure_mesh()
        .x_desc("time [s]")
        .draw()
        .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
    for (k, (name, v)) in series.iter().enumerate() {
        let color = Palette99::pick(k).to_rgba();
        chart
            .draw_series(LineSeries::new(
                time.iter().copied().zip(v.iter().copied()),
                color.stroke_width(1),
            ))
            .map_err(|e| anyhow::anyhow!("plot: {e}"))?
            .label(name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
    root.present().map_err(|e| anyhow::anyhow!("plot: {e}"))?;
    Ok(())
}
