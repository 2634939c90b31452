//! `driveline engine`: the crank-angle-resolved torque of an engine at one operating point, or
//! its map of mean torque over speed and throttle.

use super::plot::{Line, write_svg};
use anyhow::{Context, bail};
use driveline::engine::{Cycle, Engine, EngineSpec, HIGHEST_ORDER, OperatingPoint};
use driveline::io::EngineFile;
use serde_json::json;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Engine file (`format = "engine-model/1"`, TOML or .json); the embedded 1.6 l inline four
    /// (examples/engine_inline_four.toml) when omitted.
    engine: Option<PathBuf>,
    /// Engine speed, rpm (constant over the cycle).
    #[arg(long, default_value_t = 2000.0)]
    rpm: f64,
    /// Throttle in [0, 1]: the intake pressure between its idle and full-load values.
    #[arg(long, default_value_t = 1.0)]
    throttle: f64,
    /// No combustion: the cylinders compress and expand their charge only.
    #[arg(long)]
    motored: bool,
    /// Crank-angle step of the cycle's samples, degrees (a divisor of 720, at most 14.4 so
    /// that order 12 is resolved).
    #[arg(long, default_value_t = 1.0)]
    resolution: f64,
    /// The mean torque over rpm (1000 to 6000 by 500) x throttle (0 to 1 by 0.25) instead of
    /// one cycle.
    #[arg(long)]
    map: bool,
    /// Print the result as one JSON object.
    #[arg(long)]
    json: bool,
    /// Write an SVG plot of the torques against the crank angle (of the map: mean torque
    /// against rpm, one line per throttle).
    #[arg(long)]
    plot: Option<PathBuf>,
}

const MAP_RPM: [f64; 11] = [
    1000.0, 1500.0, 2000.0, 2500.0, 3000.0, 3500.0, 4000.0, 4500.0, 5000.0, 5500.0, 6000.0,
];
const MAP_THROTTLE: [f64; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];

pub fn run(args: Args) -> anyhow::Result<()> {
    let spec = match &args.engine {
        Some(path) => EngineFile::from_path(path)?,
        None => EngineFile::default_engine(),
    };
    if !(args.rpm.is_finite() && (0.0..=30_000.0).contains(&args.rpm)) {
        bail!("--rpm {}: must be a speed from 0 to 30000 rpm", args.rpm);
    }
    if !(0.0..=1.0).contains(&args.throttle) {
        bail!("--throttle {}: must lie in [0, 1]", args.throttle);
    }
    let samples = 720.0 / args.resolution;
    if !(args.resolution > 0.0
        && args.resolution <= 720.0 / (4.0 * HIGHEST_ORDER + 1.0)
        && (samples - samples.round()).abs() < 1e-9 * samples)
    {
        bail!(
            "--resolution {}: must divide 720° into a whole number of steps of at most {:.1}°",
            args.resolution,
            720.0 / (4.0 * HIGHEST_ORDER + 1.0)
        );
    }
    let engine = Engine::new(spec);
    if args.map {
        return map(&engine, &args);
    }
    let point = engine.operating_point(args.throttle, !args.motored);
    let cycle = engine.cycle(&point, args.rpm * PI / 30.0, args.resolution);
    if let Some(path) = &args.plot {
        let line = |label: &str, f: fn(&driveline::engine::EngineTorque) -> f64| Line {
            label: label.into(),
            points: cycle
                .crank_angle_deg
                .iter()
                .zip(&cycle.torque)
                .map(|(a, t)| (*a, f(t)))
                .collect(),
            thin: false,
        };
        write_svg(
            path,
            &format!(
                "{}: {} rpm, throttle {}{}",
                engine.spec().name,
                args.rpm,
                point.throttle,
                if args.motored { ", motored" } else { "" }
            ),
            "crank angle [deg]",
            "torque [N·m]",
            &[
                line("total", |t| t.total),
                line("gas", |t| t.gas),
                line("inertia", |t| t.inertia),
                line("friction", |t| t.friction),
            ],
            &[],
        )?;
    }
    if args.json {
        println!("{}", cycle_json(&engine, &point, &cycle, args.rpm));
    } else {
        print!("{}", cycle_text(&engine, &point, &cycle, args.rpm));
    }
    Ok(())
}

fn cycle_text(engine: &Engine, point: &OperatingPoint, cycle: &Cycle, rpm: f64) -> String {
    let mut out = String::new();
    let spec = engine.spec();
    let _ = writeln!(
        out,
        "{}: {rpm} rpm, throttle {}{}, intake {:.0} Pa",
        spec.name,
        point.throttle,
        if point.fired { "" } else { ", motored" },
        point.intake_pressure
    );
    let _ = writeln!(out, "mean torque     {:10.3} N·m", cycle.mean_torque);
    let _ = writeln!(out, "IMEP            {:10.0} Pa", cycle.imep);
    let _ = writeln!(out, "FMEP            {:10.0} Pa", cycle.fmep);
    let _ = writeln!(out, "peak pressure   {:10.0} Pa", point.peak_pressure);
    let _ = writeln!(
        out,
        "order   amplitude [N·m]   phase [rad]  (amplitude sin(order theta + phase))"
    );
    for o in &cycle.orders {
        let _ = writeln!(out, "{:5.1} {:17.4} {:13.4}", o.order, o.amplitude, o.phase);
    }
    out
}

fn cycle_json(
    engine: &Engine,
    point: &OperatingPoint,
    cycle: &Cycle,
    rpm: f64,
) -> serde_json::Value {
    let spec: &EngineSpec = engine.spec();
    let g = &spec.geometry;
    let c = &spec.combustion;
    let column = |f: fn(&driveline::engine::EngineTorque) -> f64| -> Vec<f64> {
        cycle.torque.iter().map(f).collect()
    };
    json!({
        "engine": spec.name,
        "rpm": rpm,
        "throttle": point.throttle,
        "motored": !point.fired,
        "geometry": {
            "cylinders": g.cylinders,
            "bore": g.bore,
            "stroke": g.stroke,
            "conrod": g.conrod,
            "compression_ratio": g.compression_ratio,
            "reciprocating_mass": g.reciprocating_mass,
            "firing_order": g.firing_order,
            "firing_angles_deg": engine.firing_angles().iter().map(|a| a.to_degrees()).collect::<Vec<_>>(),
        },
        "gas": {
            "gamma": spec.gas.gamma,
            "intake_pressure_pa": point.intake_pressure,
            "exhaust_pressure_pa": spec.gas.exhaust_pressure,
            "crankcase_pressure_pa": spec.gas.crankcase_pressure,
        },
        "combustion": {
            "start_deg": c.start_deg,
            "duration_deg": c.duration_deg,
            "wiebe_a": c.wiebe_a,
            "wiebe_m": c.wiebe_m,
            "heat_per_cycle_j": point.heat_per_cycle,
        },
        "pressure_trace": spec.pressure_trace.is_some(),
        "crank_angle_deg": cycle.crank_angle_deg,
        "cylinder_pressure": cycle.cylinder_pressure,
        "gas_torque": column(|t| t.gas),
        "inertia_torque": column(|t| t.inertia),
        "friction_torque": column(|t| t.friction),
        "torque": column(|t| t.total),
        "mean_torque": cycle.mean_torque,
        "imep_pa": cycle.imep,
        "fmep_pa": cycle.fmep,
        "peak_pressure_pa": point.peak_pressure,
        "orders": cycle.orders.iter().map(|o| json!({
            "order": o.order, "amplitude": o.amplitude, "phase_rad": o.phase,
        })).collect::<Vec<_>>(),
    })
}

fn map(engine: &Engine, args: &Args) -> anyhow::Result<()> {
    let torque: Vec<Vec<f64>> = MAP_THROTTLE
        .iter()
        .map(|&x| {
            let point = engine.operating_point(x, !args.motored);
            MAP_RPM
                .iter()
                .map(|rpm| engine.mean_torque(&point, rpm * PI / 30.0, args.resolution))
                .collect()
        })
        .collect();
    if let Some(path) = &args.plot {
        let lines: Vec<Line> = MAP_THROTTLE
            .iter()
            .zip(&torque)
            .map(|(x, row)| Line {
                label: format!("throttle {x}"),
                points: MAP_RPM.iter().copied().zip(row.iter().copied()).collect(),
                thin: false,
            })
            .collect();
        write_svg(
            path,
            &format!("{}: mean torque", engine.spec().name),
            "engine speed [rpm]",
            "mean torque [N·m]",
            &lines,
            &[],
        )
        .context("the map's plot")?;
    }
    if args.json {
        println!(
            "{}",
            json!({
                "engine": engine.spec().name,
                "motored": args.motored,
                "rpm": MAP_RPM,
                "throttle": MAP_THROTTLE,
                "mean_torque": torque,
            })
        );
    } else {
        let mut out = String::from("mean torque [N·m]\nthrottle \\ rpm");
        for rpm in MAP_RPM {
            let _ = write!(out, " {rpm:8.0}");
        }
        out.push('\n');
        for (x, row) in MAP_THROTTLE.iter().zip(&torque) {
            let _ = write!(out, "{x:14.2}");
            for t in row {
                let _ = write!(out, " {t:8.2}");
            }
            out.push('\n');
        }
        print!("{out}");
    }
    Ok(())
}
