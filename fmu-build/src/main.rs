//! `cargo run --release -p fmu-build -- [MODEL] [--engine FILE] [--lib PATH] [--tip-in] [--write-descriptions]`
//!
//! Builds the shared library (cargo-zigbuild for glibc 2.17 when available), then writes, in
//! `target/fmu/fmi2/` and `target/fmu/fmi3/`: `Driveline.fmu` of MODEL (default
//! `examples/compact_fwd_car.toml`), `Engine.fmu` of the engine (`--engine FILE`, else the
//! model's `engine`, else `examples/engine_inline_four.toml`), and `DrivelineEngine.fmu`, the
//! driveline with that engine inside (a model that names its engine is packed only so), and
//! `Vehicle.fmu` of the vehicle (`--vehicle FILE`, else `examples/compact_fwd_car_vehicle.toml`).
//! `--lib PATH` packages an existing library instead of building; `--tip-in` then runs the
//! car's tip-in under the engine twice through the FMI 2 FMUs, Engine.fmu coupled to
//! Driveline.fmu and DrivelineEngine.fmu, and prints both surging frequencies;
//! `--write-descriptions` only regenerates the checked-in
//! `modelDescription/<file>/<fmi2|fmi3>/modelDescription.xml` of every model and engine file
//! of `examples/`.

mod tip_in;

use clap::Parser;
use fmu_build::system::{System, write_csv};
use fmu_build::{
    EngineSource, FmiVersion, Source, VehicleSource, build_cdylib, checked_in_description,
    checked_in_path, described_files, package, package_engine, package_vehicle,
};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Packages the Driveline engine as FMI 2.0 and FMI 3.0 co-simulation FMUs.
#[derive(Parser)]
#[command(name = "fmu-build", version, about)]
struct Args {
    /// The driveline model file [default: examples/compact_fwd_car.toml].
    model: Option<PathBuf>,
    /// The engine file of Engine.fmu and DrivelineEngine.fmu [default: the model's `engine`,
    /// else examples/engine_inline_four.toml].
    #[arg(long, value_name = "FILE")]
    engine: Option<PathBuf>,
    /// The vehicle file of Vehicle.fmu [default: examples/compact_fwd_car_vehicle.toml].
    #[arg(long, value_name = "FILE")]
    vehicle: Option<PathBuf>,
    /// Package this shared library instead of building it.
    #[arg(long, value_name = "PATH")]
    lib: Option<PathBuf>,
    /// Then run the car's tip-in under the engine through the FMI 2 FMUs, Engine.fmu coupled
    /// to Driveline.fmu and DrivelineEngine.fmu, and print both surging frequencies.
    #[arg(long)]
    tip_in: bool,
    /// Run the system of FMUs this file describes (driveline-system/1) from Rust, FMI 2:
    /// packs its units' FMUs into target/fmu/system/<name>/, writes the recorded outputs as
    /// CSV (--output, default target/fmu/system/<name>.csv) and prints their last values.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["model", "engine", "vehicle", "tip_in"])]
    system: Option<PathBuf>,
    /// With --system: the CSV of the recorded outputs.
    #[arg(long, value_name = "CSV", requires = "system")]
    output: Option<PathBuf>,
    /// With --system: draw the system file's plots (SVG).
    #[arg(long, value_name = "SVG", requires = "system")]
    plot: Option<PathBuf>,
    /// Only regenerate the checked-in modelDescription.xml of every model and engine file of
    /// examples/.
    #[arg(long, conflicts_with_all = ["model", "engine", "vehicle", "lib", "tip_in"])]
    write_descriptions: bool,
}

/// Rewrites `modelDescription/<file>/<fmi2|fmi3>/modelDescription.xml` of every model and
/// engine file of `examples/`.
fn write_descriptions(workspace: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let files = described_files(&workspace.join("examples"))?;
    for f in files {
        for v in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
            let path = checked_in_path(workspace, &f, v);
            std::fs::create_dir_all(path.parent().expect("has a parent"))?;
            std::fs::write(&path, checked_in_description(&f, v)?)?;
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

fn run(args: Args) -> Result<(), Box<dyn std::error::Error>> {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu-build is a workspace member")
        .to_path_buf();
    if args.write_descriptions {
        return write_descriptions(&workspace);
    }
    if let Some(file) = &args.system {
        return run_system(&workspace, file, &args);
    }
    let Args {
        model,
        engine,
        vehicle,
        lib,
        tip_in: demo,
        ..
    } = args;
    let vehicle =
        vehicle.unwrap_or_else(|| workspace.join("examples/compact_fwd_car_vehicle.toml"));
    let vehicle_source = VehicleSource::read(&vehicle)?;
    let model = model.unwrap_or_else(|| workspace.join("examples/compact_fwd_car.toml"));
    let source = Source::read(&model, None)?;
    if demo && source.engine.is_some() {
        return Err(
            "--tip-in drives the engine_torque input of a driveline without an engine \
                    model inside; this model names its engine"
                .into(),
        );
    }
    let engine = match (engine, &source.model.engine) {
        (Some(path), _) => path,
        (None, Some(named)) => model.parent().unwrap_or(Path::new(".")).join(named),
        (None, None) => workspace.join("examples/engine_inline_four.toml"),
    };
    let lib = match lib {
        Some(l) => l,
        None => build_cdylib(&workspace)?,
    };
    let out = workspace.join("target/fmu");
    let engine_source = EngineSource::read(&engine)?;
    let fmus = package(&source, &lib, &out)?;
    let engines = package_engine(&engine_source, &lib, &out)?;
    let vehicles = package_vehicle(&vehicle_source, &lib, &out)?;
    let mut written = [fmus.clone(), engines.clone(), vehicles].concat();
    let inside = if source.engine.is_none() {
        let inside = Source::read(&model, Some(&engine))?;
        let archives = package(&inside, &lib, &out)?;
        written.extend(archives.iter().cloned());
        Some((inside, archives))
    } else {
        None
    };
    for fmu in &written {
        println!("wrote {}", fmu.display());
    }
    if demo && let Some((inside, inside_archives)) = inside {
        tip_in::run(
            &tip_in::Archives {
                driveline: &fmus[0],
                engine: &engines[0],
                inside: &inside_archives[0],
            },
            [
                source.interface().table,
                engine_source.interface().table,
                inside.interface().table,
            ],
            &workspace.join("target/fmu/run/fmi2"),
        )?;
    }
    Ok(())
}

/// `--system FILE`: packs the units, runs the system from Rust and writes its outputs.
fn run_system(
    workspace: &Path,
    file: &Path,
    args: &Args,
) -> Result<(), Box<dyn std::error::Error>> {
    let system = System::read(file)?;
    let lib = match &args.lib {
        Some(l) => l.clone(),
        None => build_cdylib(workspace)?,
    };
    let name = &system.file.name;
    let out = workspace.join("target/fmu/system").join(name);
    let archives = system.package(&lib, &out)?;
    let started = std::time::Instant::now();
    let rows = system.run(
        &archives,
        &workspace.join("target/fmu/run/system").join(name),
    )?;
    let elapsed = started.elapsed().as_secs_f64();
    let csv = args
        .output
        .clone()
        .unwrap_or_else(|| workspace.join(format!("target/fmu/system/{name}.csv")));
    let columns = system.columns();
    write_csv(&csv, &columns, &rows)?;
    let steps = (system.file.duration / system.file.step).round();
    println!(
        "system '{name}': {} units, {} s in {steps} communication steps of {} s (FMI 2, from \
         Rust, Jacobi with held inputs) in {elapsed:.2} s",
        archives.len(),
        system.file.duration,
        system.file.step
    );
    let last = rows.last().expect("the initial row at least");
    for (c, x) in columns.iter().zip(last).skip(1) {
        println!("  {c} at {} s: {x:.6}", last[0]);
    }
    println!("wrote {}", csv.display());
    if let Some(svg) = &args.plot {
        system.plot(&rows, svg)?;
        println!("wrote {}", svg.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
