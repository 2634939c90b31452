//! A system of FMUs run from Rust (`fmu-build --system FILE`): the system file
//! (`format = "driveline-system/1"`) names its units (each a driveline, engine or vehicle file,
//! packed into its FMU), their start values, the connections between their variables, the
//! external inputs as tables and the outputs to record. The master is the fixed-step Jacobi
//! scheme with held inputs (the plain loop an fmpy script writes): at every
//! communication point each connection's input takes the output it is connected to, each
//! external input its table's value there, then every unit steps. In initialization mode the
//! connections are propagated until the inputs settle, so that the initial states agree (the
//! driveline's under the engine's torque and the tyres', the engine's at the crank's speed).

use crate::import::{Fmu2, guid};
use crate::{BuildError, FmiVersion, interface_of, package_file};
use driveline::fmi::variables::{Causality, VariableTable};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The format string of a system file.
pub const FORMAT: &str = "driveline-system/1";

/// Passes of the connections in initialization mode: each propagates the outputs to the
/// inputs once; the system's initial inputs settle in a few (the engine's torque at the
/// driveline's speed, the tyres' torques at the wheels').
const INITIALIZATION_PASSES: usize = 20;

/// Relative change of every connected input below which initialization has settled.
const SETTLED: f64 = 1e-12;

/// One unit of the system file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitSpec {
    /// The unit's name, the prefix of its variables in connections and outputs.
    pub name: String,
    /// Its driveline, engine or vehicle file (relative to the system file).
    pub file: PathBuf,
    /// Start values of parameters and inputs, by variable name.
    #[serde(default)]
    pub start: toml::Table,
}

/// An external input: a table of `[time, value]` rows, linear in between, held outside.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InputSpec {
    /// `unit.variable` it sets.
    pub to: String,
    /// The rows, times increasing.
    pub table: Vec<[f64; 2]>,
}

/// A system file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemFile {
    /// `driveline-system/1`.
    pub format: String,
    /// The system's name (the folder of its FMUs and run).
    pub name: String,
    /// What it is.
    #[serde(default)]
    pub description: String,
    /// Simulated time, s.
    pub duration: f64,
    /// Communication step, s.
    pub step: f64,
    /// Spacing of the recorded rows, s (a multiple of `step`; default `step`).
    #[serde(default)]
    pub output_interval: Option<f64>,
    /// The units, in stepping order.
    pub unit: Vec<UnitSpec>,
    /// `[from, to]` pairs of `unit.variable`: an output and the input it drives.
    #[serde(default)]
    pub connections: Vec<[String; 2]>,
    /// External inputs.
    #[serde(default)]
    pub input: Vec<InputSpec>,
    /// The recorded `unit.variable`s.
    pub outputs: Vec<String>,
    /// Panels of the plot (`--plot`), each a list of recorded outputs drawn together.
    #[serde(default)]
    pub plots: Vec<Vec<String>>,
}

/// A variable of a unit: (unit index, value reference).
type Port = (usize, u32);

/// A system read and checked: every name resolves, every step count is whole.
pub struct System {
    /// The file as read.
    pub file: SystemFile,
    /// The units' files, resolved.
    pub files: Vec<PathBuf>,
    /// The units' variable tables.
    pub tables: Vec<VariableTable>,
    connections: Vec<(Port, Port)>,
    inputs: Vec<(Port, Vec<[f64; 2]>)>,
    outputs: Vec<Port>,
}

/// A system file's error, naming the file and the field.
fn invalid(file: &Path, field: &str, reason: impl std::fmt::Display) -> BuildError {
    BuildError::System {
        file: file.display().to_string(),
        reason: format!("'{field}': {reason}"),
    }
}

impl System {
    /// Reads and checks the system file at `path`.
    pub fn read(path: &Path) -> Result<System, BuildError> {
        let text = std::fs::read_to_string(path).map_err(crate::io(path))?;
        let file: SystemFile = toml::from_str(&text).map_err(|e| BuildError::System {
            file: path.display().to_string(),
            reason: e.message().trim().to_string(),
        })?;
        if file.format != FORMAT {
            return Err(invalid(
                path,
                "format",
                format!("expected \"{FORMAT}\", found \"{}\"", file.format),
            ));
        }
        let whole = |field: &str, x: f64| -> Result<(), BuildError> {
            let k = (x / file.step).round();
            if x > 0.0 && x.is_finite() && k >= 1.0 && (k * file.step - x).abs() <= 1e-9 * x {
                Ok(())
            } else {
                Err(invalid(
                    path,
                    field,
                    format!(
                        "{x} s is not a positive multiple of the step {} s",
                        file.step
                    ),
                ))
            }
        };
        if !(file.step > 0.0 && file.step.is_finite()) {
            return Err(invalid(
                path,
                "step",
                "must be a positive number of seconds",
            ));
        }
        whole("duration", file.duration)?;
        whole("output_interval", file.output_interval.unwrap_or(file.step))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let files: Vec<PathBuf> = file.unit.iter().map(|u| dir.join(&u.file)).collect();
        let mut tables = Vec::with_capacity(files.len());
        for (i, f) in files.iter().enumerate() {
            if file.unit[..i].iter().any(|u| u.name == file.unit[i].name) {
                return Err(invalid(
                    path,
                    &format!("unit[{}].name", i + 1),
                    format!("'{}' names two units", file.unit[i].name),
                ));
            }
            tables.push(interface_of(f)?.table);
        }
        let find = |field: &str, name: &str| -> Result<Port, BuildError> {
            let (unit, variable) = name
                .split_once('.')
                .ok_or_else(|| invalid(path, field, format!("'{name}' is not 'unit.variable'")))?;
            let u = file
                .unit
                .iter()
                .position(|x| x.name == unit)
                .ok_or_else(|| invalid(path, field, format!("no unit '{unit}' in '{name}'")))?;
            let v = tables[u].by_name(variable).ok_or_else(|| {
                invalid(
                    path,
                    field,
                    format!(
                        "unit '{unit}' ({}) has no variable '{variable}'",
                        files[u].display()
                    ),
                )
            })?;
            Ok((u, v.value_reference))
        };
        let causality = |(u, vr): Port| tables[u].variables[vr as usize].causality;
        let mut connections = Vec::new();
        for (i, [from, to]) in file.connections.iter().enumerate() {
            let field = format!("connections[{}]", i + 1);
            let (a, b) = (find(&field, from)?, find(&field, to)?);
            if causality(a) != Causality::Output || causality(b) != Causality::Input {
                return Err(invalid(
                    path,
                    &field,
                    format!("'{from}' -> '{to}' must go from an output to an input"),
                ));
            }
            connections.push((a, b));
        }
        let mut inputs = Vec::new();
        for (i, input) in file.input.iter().enumerate() {
            let field = format!("input[{}]", i + 1);
            let to = find(&format!("{field}.to"), &input.to)?;
            if causality(to) != Causality::Input {
                return Err(invalid(
                    path,
                    &field,
                    format!("'{}' is not an input", input.to),
                ));
            }
            let rising = input.table.windows(2).all(|w| w[1][0] > w[0][0]);
            if input.table.is_empty() || !rising {
                return Err(invalid(
                    path,
                    &format!("{field}.table"),
                    "rows [time, value] with the times increasing",
                ));
            }
            inputs.push((to, input.table.clone()));
        }
        let outputs = file
            .outputs
            .iter()
            .map(|name| find("outputs", name))
            .collect::<Result<Vec<_>, _>>()?;
        for (i, panel) in file.plots.iter().enumerate() {
            if let Some(name) = panel.iter().find(|n| !file.outputs.contains(n)) {
                return Err(invalid(
                    path,
                    &format!("plots[{}]", i + 1),
                    format!("'{name}' is not among the outputs"),
                ));
            }
        }
        for (u, spec) in file.unit.iter().enumerate() {
            for (name, value) in &spec.start {
                let field = format!("unit[{}].start", u + 1);
                if tables[u].by_name(name).is_none() {
                    return Err(invalid(
                        path,
                        &field,
                        format!("unit '{}' has no variable '{name}'", spec.name),
                    ));
                }
                if value
                    .as_float()
                    .or(value.as_integer().map(|i| i as f64))
                    .is_none()
                {
                    return Err(invalid(path, &field, format!("'{name}' must be a number")));
                }
            }
        }
        Ok(System {
            file,
            files,
            tables,
            connections,
            inputs,
            outputs,
        })
    }

    /// Packs every unit's FMUs (FMI 2 and 3) with the shared library `lib` into
    /// `<out>/<unit name>/`; returns each unit's model identifier and FMI 2 archive, in unit
    /// order.
    pub fn package(
        &self,
        lib: &Path,
        out: &Path,
    ) -> Result<Vec<(&'static str, PathBuf)>, BuildError> {
        let mut archives = Vec::new();
        for (spec, file) in self.file.unit.iter().zip(&self.files) {
            let (identifier, written) = package_file(file, lib, &out.join(&spec.name))?;
            let fmi2 = written
                .into_iter()
                .find(|p| {
                    p.parent()
                        .is_some_and(|d| d.ends_with(FmiVersion::Fmi2.dir()))
                })
                .expect("every unit is packed for FMI 2");
            archives.push((identifier, fmi2));
        }
        Ok(archives)
    }

    /// The names of the recorded columns: `time`, then the outputs.
    pub fn columns(&self) -> Vec<String> {
        std::iter::once("time".to_string())
            .chain(self.file.outputs.iter().cloned())
            .collect()
    }

    /// Runs the system with its FMI 2 `archives` (unpacked under `dir`); returns the rows
    /// of [`System::columns`] at every output interval from 0 to the duration.
    pub fn run(
        &self,
        archives: &[(&str, PathBuf)],
        dir: &Path,
    ) -> Result<Vec<Vec<f64>>, Box<dyn std::error::Error>> {
        let mut units = Vec::with_capacity(archives.len());
        for (((identifier, archive), spec), table) in
            archives.iter().zip(&self.file.unit).zip(&self.tables)
        {
            let at = dir.join(&spec.name);
            if at.exists() {
                std::fs::remove_dir_all(&at)?;
            }
            zip::ZipArchive::new(std::fs::File::open(archive)?)?.extract(&at)?;
            let mut fmu = Fmu2::instantiate(&at, identifier, &guid(&at)?)?;
            fmu.enter_initialization()?;
            for (name, value) in &spec.start {
                let vr = table.by_name(name).expect("checked").value_reference;
                let x = value
                    .as_float()
                    .or(value.as_integer().map(|i| i as f64))
                    .expect("checked");
                fmu.set_real(vr, x)?;
            }
            units.push(fmu);
        }
        let external = |t: f64, rows: &[[f64; 2]]| -> f64 {
            let i = rows.partition_point(|r| r[0] <= t);
            match (i, rows.len()) {
                (0, _) => rows[0][1],
                (i, n) if i == n => rows[n - 1][1],
                (i, _) => {
                    let (a, b) = (rows[i - 1], rows[i]);
                    a[1] + (b[1] - a[1]) * (t - a[0]) / (b[0] - a[0])
                }
            }
        };
        let mut values = vec![0.0; self.connections.len()];
        // Initialization: the external inputs at t = 0, then the connections until settled.
        for ((u, vr), rows) in &self.inputs {
            units[*u].set_real(*vr, external(0.0, rows))?;
        }
        for _ in 0..INITIALIZATION_PASSES {
            let mut change = 0.0f64;
            for (((from, vr), _), x) in self.connections.iter().zip(values.iter_mut()) {
                let next = units[*from].get_real(*vr)?;
                change = change.max((next - *x).abs() / next.abs().max(1.0));
                *x = next;
            }
            for ((_, (to, vr)), &x) in self.connections.iter().zip(&values) {
                units[*to].set_real(*vr, x)?;
            }
            if change < SETTLED {
                break;
            }
        }
        for fmu in &mut units {
            fmu.exit_initialization()?;
        }
        let step = self.file.step;
        let steps = (self.file.duration / step).round() as usize;
        let every = (self.file.output_interval.unwrap_or(step) / step).round() as usize;
        let mut rows = Vec::with_capacity(steps / every + 1);
        let record = |units: &mut [Fmu2], t: f64| -> Result<Vec<f64>, Box<dyn std::error::Error>> {
            let mut row = vec![t];
            for (u, vr) in &self.outputs {
                row.push(units[*u].get_real(*vr)?);
            }
            Ok(row)
        };
        rows.push(record(&mut units, 0.0)?);
        for k in 0..steps {
            let t = k as f64 * step;
            for (((from, vr), _), x) in self.connections.iter().zip(values.iter_mut()) {
                *x = units[*from].get_real(*vr)?;
            }
            for ((_, (to, vr)), &x) in self.connections.iter().zip(&values) {
                units[*to].set_real(*vr, x)?;
            }
            for ((u, vr), rows) in &self.inputs {
                units[*u].set_real(*vr, external(t, rows))?;
            }
            for fmu in &mut units {
                fmu.do_step(t, step)?;
            }
            if (k + 1) % every == 0 {
                rows.push(record(&mut units, (k + 1) as f64 * step)?);
            }
        }
        Ok(rows)
    }
}

/// Writes `rows` under `columns` as CSV.
pub fn write_csv(path: &Path, columns: &[String], rows: &[Vec<f64>]) -> std::io::Result<()> {
    use std::io::Write;
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(out, "{}", columns.join(","))?;
    for row in rows {
        let fields: Vec<String> = row.iter().map(|x| format!("{x:e}")).collect();
        writeln!(out, "{}", fields.join(","))?;
    }
    out.flush()
}

impl System {
    /// The unit of a recorded output (`unit.variable`), from its table.
    fn unit_of(&self, name: &str) -> &'static str {
        let (u, vr) = self.outputs[self
            .file
            .outputs
            .iter()
            .position(|o| o == name)
            .expect("a recorded output")];
        self.tables[u].variables[vr as usize].unit
    }

    /// Draws the system file's `plots`, one panel above the other, against time (SVG).
    pub fn plot(&self, rows: &[Vec<f64>], path: &Path) -> Result<(), Box<dyn std::error::Error>> {
        use plotters::prelude::*;
        let panels = &self.file.plots;
        if panels.is_empty() {
            return Err("the system file has no plots".into());
        }
        let columns = self.columns();
        let column = |name: &str| columns.iter().position(|c| c == name).expect("checked");
        let root = SVGBackend::new(path, (900, 220 * panels.len() as u32)).into_drawing_area();
        root.fill(&WHITE)?;
        let t_end = rows.last().map_or(1.0, |r| r[0]);
        for (panel, area) in panels.iter().zip(root.split_evenly((panels.len(), 1))) {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for name in panel {
                for r in rows {
                    let x = r[column(name)];
                    if x.is_finite() {
                        lo = lo.min(x);
                        hi = hi.max(x);
                    }
                }
            }
            if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
                lo -= 1.0;
                hi += 1.0;
            }
            let pad = 0.05 * (hi - lo);
            let unit = self.unit_of(&panel[0]);
            let mut chart = ChartBuilder::on(&area)
                .margin(10)
                .x_label_area_size(30)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))?;
            chart
                .configure_mesh()
                .x_desc("time [s]")
                .y_desc(if unit.is_empty() { "-" } else { unit })
                .draw()?;
            for (k, name) in panel.iter().enumerate() {
                let color = Palette99::pick(k).to_rgba();
                let c = column(name);
                chart
                    .draw_series(LineSeries::new(
                        rows.iter().map(|r| (r[0], r[c])),
                        color.stroke_width(2),
                    ))?
                    .label(name.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerRight)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()?;
        }
        root.present()?;
        Ok(())
    }
}
