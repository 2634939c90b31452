//! `driveline study`: a parameter study's variants on every core (rayon), one CSV row each.

use super::plot::{Line, write_svg};
use anyhow::Context;
use driveline::io::study_file::write_results;
use driveline::study::{Design, Study};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use std::io::IsTerminal;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Study file (`driveline-study/1`).
    study: PathBuf,
    /// CSV file to write (default: standard output).
    #[arg(long)]
    output: Option<PathBuf>,
    /// Worker threads (default: every core).
    #[arg(long)]
    threads: Option<usize>,
    /// Write an SVG plot of one metric (--metric): against the first parameter, a line per
    /// value of the second (a grid) or a point per variant (a hypercube); with --heat-map a
    /// heat map over the two parameters of a grid.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// The metric to plot, by its column name without the unit (default: the first).
    #[arg(long, requires = "plot")]
    metric: Option<String>,
    /// Plot a heat map over the two parameters (a grid of two).
    #[arg(long, requires = "plot")]
    heat_map: bool,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let study = Study::from_path(&args.study)?;
    let variants = study.variants();
    // The plot's metric and shape are checked before any run.
    let plotted = match &args.plot {
        Some(_) => Some(plotted_metric(
            &study,
            args.metric.as_deref(),
            args.heat_map,
        )?),
        None => None,
    };
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = args.threads {
        anyhow::ensure!(n >= 1, "--threads: at least one thread, got {n}");
        pool = pool.num_threads(n);
    }
    let pool = pool.build().context("starting the worker threads")?;
    // A bar on a terminal only (none when standard error is redirected).
    let bar = ProgressBar::with_draw_target(
        Some(variants.len() as u64),
        if std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} variants, {elapsed} (eta {eta})")
            .expect("a valid template"),
    );
    // Each variant on its own simulator; collected in the variants' order, whatever thread
    // ran which.
    let results: Vec<Result<Vec<f64>, String>> = pool.install(|| {
        variants
            .par_iter()
            .map(|v| {
                let result = study.run_variant(v);
                bar.inc(1);
                result
            })
            .collect()
    });
    bar.finish_and_clear();
    let failed = results.iter().filter(|r| r.is_err()).count();
    match &args.output {
        Some(path) => {
            let mut f = std::io::BufWriter::new(
                std::fs::File::create(path).with_context(|| format!("{}", path.display()))?,
            );
            write_results(&mut f, &study, &variants, &results)
                .with_context(|| format!("{}", path.display()))?;
            eprintln!(
                "{} variants ({failed} failed) written to {}",
                variants.len(),
                path.display()
            );
        }
        None => write_results(&mut std::io::stdout().lock(), &study, &variants, &results)?,
    }
    if let (Some(path), Some(m)) = (&args.plot, plotted) {
        let value = |r: &Result<Vec<f64>, String>| r.as_ref().map_or(f64::NAN, |x| x[m]);
        let points: Vec<(&[f64], f64)> = variants
            .iter()
            .map(Vec::as_slice)
            .zip(results.iter().map(value))
            .collect();
        if args.heat_map {
            heat_map(&study, m, &points, path)?;
        } else {
            metric_plot(&study, m, &points, path)?;
        }
    }
    Ok(())
}

/// The index of the metric to plot, checked against the study's shape.
fn plotted_metric(study: &Study, name: Option<&str>, heat_map: bool) -> anyhow::Result<usize> {
    let m = match name {
        None => 0,
        Some(n) => study
            .metrics
            .iter()
            .position(|m| m.column == n)
            .ok_or_else(|| {
                let names: Vec<&str> = study.metrics.iter().map(|m| m.column.as_str()).collect();
                anyhow::anyhow!(
                    "--metric: no metric '{n}' (the study's: {})",
                    names.join(", ")
                )
            })?,
    };
    let grid = study.design == Design::Grid;
    match (study.parameters.len(), heat_map) {
        (1 | 2, false) => Ok(m),
        (2, true) if grid => Ok(m),
        (_, true) => anyhow::bail!("--heat-map draws a grid of two parameters"),
        (n, false) => anyhow::bail!(
            "--plot draws a metric against one parameter (a line per value of a second); this \
             study varies {n}"
        ),
    }
}

/// A label with its unit.
fn labelled(name: &str, unit: &str) -> String {
    if unit.is_empty() {
        name.to_string()
    } else {
        format!("{name} [{unit}]")
    }
}

/// The metric against the first parameter: a line per value of the second (a grid), a point
/// per variant (a hypercube).
fn metric_plot(
    study: &Study,
    m: usize,
    points: &[(&[f64], f64)],
    path: &std::path::Path,
) -> anyhow::Result<()> {
    let metric = &study.metrics[m];
    let first = &study.parameters[0];
    let title = format!("{} against {}", metric.column, first.name);
    let (x, y) = (
        labelled(&first.name, first.unit),
        labelled(&metric.column, &metric.unit),
    );
    if study.design != Design::Grid {
        let marks: Vec<(f64, f64)> = points.iter().map(|(v, z)| (v[0], *z)).collect();
        return write_svg(path, &title, &x, &y, &[], &marks);
    }
    let mut seconds: Vec<Option<f64>> = Vec::new();
    for (v, _) in points {
        let key = v.get(1).copied();
        if !seconds.contains(&key) {
            seconds.push(key);
        }
    }
    let lines: Vec<Line> = seconds
        .iter()
        .map(|key| Line {
            label: match (key, study.parameters.get(1)) {
                (Some(k), Some(p)) => format!("{} = {k}", p.name),
                _ => String::new(),
            },
            points: points
                .iter()
                .filter(|(v, _)| v.get(1).copied() == *key)
                .map(|(v, z)| (v[0], *z))
                .collect(),
            thin: false,
        })
        .collect();
    write_svg(path, &title, &x, &y, &lines, &[])
}

/// A heat map of the metric over the two parameters of a grid, each cell coloured from the
/// lowest value (blue) to the highest (red) and labelled with its value.
fn heat_map(
    study: &Study,
    m: usize,
    points: &[(&[f64], f64)],
    path: &std::path::Path,
) -> anyhow::Result<()> {
    use plotters::prelude::*;
    let levels = |k: usize| {
        let mut l: Vec<f64> = Vec::new();
        for (v, _) in points {
            if !l.contains(&v[k]) {
                l.push(v[k]);
            }
        }
        l
    };
    let (xs, ys) = (levels(0), levels(1));
    let finite = points.iter().map(|p| p.1).filter(|z| z.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), z| {
        (a.min(z), b.max(z))
    });
    let metric = &study.metrics[m];
    let e = |e: DrawingAreaErrorKind<_>| anyhow::anyhow!("plot {}: {e:?}", path.display());
    let root = SVGBackend::new(path, (900, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(labelled(&metric.column, &metric.unit), ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(0.0..xs.len() as f64, 0.0..ys.len() as f64)
        .map_err(e)?;
    let (p0, p1) = (&study.parameters[0], &study.parameters[1]);
    let tick = |levels: &[f64], x: f64| {
        levels
            .get(x.floor() as usize)
            .map_or(String::new(), |v| format!("{v}"))
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(labelled(&p0.name, p0.unit))
        .y_desc(labelled(&p1.name, p1.unit))
        .x_labels(xs.len() + 1)
        .y_labels(ys.len() + 1)
        .x_label_formatter(&|x| tick(&xs, *x))
        .y_label_formatter(&|y| tick(&ys, *y))
        .draw()
        .map_err(e)?;
    for (v, z) in points {
        let i = xs.iter().position(|x| *x == v[0]).expect("a level") as f64;
        let j = ys.iter().position(|y| *y == v[1]).expect("a level") as f64;
        let share = if hi > lo { (z - lo) / (hi - lo) } else { 0.5 };
        let colour = if z.is_finite() {
            HSLColor(0.66 * (1.0 - share), 0.7, 0.55).filled()
        } else {
            WHITE.filled()
        };
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(i, j), (i + 1.0, j + 1.0)],
                colour,
            )))
            .map_err(e)?;
        chart
            .draw_series(std::iter::once(Text::new(
                format!("{z:.4}"),
                (i + 0.35, j + 0.5),
                ("sans-serif", 16),
            )))
            .map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}
