//! The system file (`driveline-system/1`) of `fmu-build --system`: names and steps checked
//! before anything is packed, and a run through the packed FMUs from Rust.

mod common;

use common::cdylib;
use fmu_build::system::System;
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap()
}

/// The small system of the Python tests with `edit` applied, written beside it.
fn edited(edit: impl Fn(String) -> String, tag: &str) -> PathBuf {
    let dir = root().join("tests/python/data");
    let text = std::fs::read_to_string(dir.join("small_vehicle.toml")).unwrap();
    let path = dir.join(format!("small_vehicle_{tag}_{}.toml", std::process::id()));
    std::fs::write(&path, edit(text)).unwrap();
    path
}

/// A bad system file: what is wrong, the edit that makes it so, what the message names.
type Case = (&'static str, fn(String) -> String, &'static [&'static str]);

#[test]
fn bad_system_files_are_refused_naming_the_field() {
    let cases: [Case; 6] = [
        (
            "unknown variable",
            |t| {
                t.replace(
                    "\"vehicle.front_left.slip\"",
                    "\"vehicle.front_left.slipp\"",
                )
            },
            &[
                "'outputs'",
                "unit 'vehicle'",
                "no variable 'front_left.slipp'",
            ],
        ),
        (
            "unknown unit",
            |t| {
                t.replace(
                    "to = \"driveline.engine_torque\"",
                    "to = \"engine.engine_torque\"",
                )
            },
            &["'input[1].to'", "no unit 'engine'"],
        ),
        (
            "backwards connection",
            |t| {
                t.replace(
                    "[\"driveline.wheel_left.speed\", \"vehicle.front_left.speed\"]",
                    "[\"vehicle.front_left.speed\", \"driveline.wheel_left.speed\"]",
                )
            },
            &["'connections[1]'", "from an output to an input"],
        ),
        (
            "duration off the grid",
            |t| t.replace("duration = 0.5", "duration = 0.50005"),
            &["'duration'", "not a positive multiple of the step"],
        ),
        (
            "start of an unknown variable",
            |t| t.replace("initial_velocity = ", "initial_speed = "),
            &["'unit[2].start'", "no variable 'initial_speed'"],
        ),
        (
            "format",
            |t| t.replace("driveline-system/1", "driveline-system/2"),
            &["'format'", "driveline-system/1"],
        ),
    ];
    for (what, edit, expected) in cases {
        let path = edited(edit, "bad");
        let e = System::read(&path).err().map(|e| e.to_string());
        std::fs::remove_file(&path).unwrap();
        let e = e.unwrap_or_else(|| panic!("{what}: accepted"));
        for part in expected {
            assert!(e.contains(part), "{what}: {e}");
        }
    }
}

/// The small system through its packed FMI 2 FMUs: the rows on the output grid, the torque
/// step at 0.1 s accelerates the wheels and the car, the tyres slip forward.
#[test]
fn a_system_runs_through_its_packed_fmus() {
    let path = root().join("tests/python/data/small_vehicle.toml");
    let system = System::read(&path).unwrap();
    let out = std::env::temp_dir().join(format!("driveline-system-{}", std::process::id()));
    let archives = system.package(&cdylib(), &out.join("fmus")).unwrap();
    assert_eq!(archives.len(), 2);
    let rows = system.run(&archives, &out.join("run")).unwrap();
    assert_eq!(rows.len(), 5001);
    let columns = system.columns();
    let at = |name: &str| columns.iter().position(|c| c == name).unwrap();
    let (first, last) = (&rows[0], &rows[5000]);
    assert!((last[0] - 0.5).abs() < 1e-12);
    let wheel = at("driveline.wheel_left.speed");
    let velocity = at("vehicle.vehicle.velocity");
    let slip = at("vehicle.front_left.slip");
    assert!(last[wheel] > first[wheel] + 1.0, "{first:?} -> {last:?}");
    assert!(
        last[velocity] > first[velocity] + 0.5,
        "{first:?} -> {last:?}"
    );
    assert!(last[slip] > 0.005 && last[slip] < 0.05, "{last:?}");
    std::fs::remove_dir_all(&out).unwrap();
}
