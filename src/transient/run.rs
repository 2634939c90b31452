//! Running a scenario: the engine-torque law taken at the end of every internal step, at its
//! time and crank angle ([`Simulator::step_with`]: the trapezoidal rule, second order in the
//! step; an FMU importer holds its input over a communication step instead), the recorded
//! channels of the CSV contract and the summary measurements (surging frequency, back-out
//! speeds, rattle impacts).

use super::scenario::{ModalDamping, Scenario, SummaryKind};
use super::summary::{Backout, MeshRattle, Named, Rattle, RunSummary, SpeedPhase, Surging};
use super::{PortLaw, Simulator, SolverOptions, TorqueInput, TransientError};
use crate::assembly::{Assembly, ElementId, LawSpec, NodeId};
use crate::laws::{self, ClutchSide, MeshState, State};
use crate::modal::{self, RIGID_BODY_HZ};
use crate::model::{Model, NodeKind};

/// Why a scenario run stopped.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The engine refused the model or the options, or a step failed.
    #[error(transparent)]
    Engine(#[from] TransientError),
    /// A step left the state no longer finite: a value far out of range overflowed.
    #[error(
        "the state is no longer finite at t = {time} s ({value}) after {source_name} reached {load:e} and with the engine torque at {torque:e} N·m: a model or scenario value far out of range"
    )]
    NotFinite {
        /// Time at the end of the failed step, s.
        time: f64,
        /// The first value of the state that is not finite.
        value: f64,
        /// The element (`element 'clutch'`) or road load with the largest torque or force at
        /// the step before.
        source_name: String,
        /// Its torque (N·m) or force (N).
        load: f64,
        /// The engine torque of the failed step, N·m.
        torque: f64,
    },
}

/// Recorded channels, one row per output interval (t = 0 included).
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Column names: `time`, `<node>.speed`/`<node>.velocity`, `<element>.torque`, then the
    /// extras `<node>.rpm`, `<clutch>.stage`, `<mesh>.contact`, `engine.torque` and the input
    /// node's (the crank's) angle `<input>.angle`, and the load of each port
    /// (`<port>.load_torque` or `<port>.load_force`).
    pub columns: Vec<String>,
    /// Rows of values.
    pub rows: Vec<Vec<f64>>,
}

impl Recording {
    /// The values of one column.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// The result of a scenario run.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The channels.
    pub recording: Recording,
    /// The summary (serialized, the JSON object `driveline transient --json` prints).
    pub summary: RunSummary,
}

/// The channels a run of `model` (assembled as `asm`) records: the CSV's column names and the
/// elements, nodes, clutches and meshes its rows are taken from.
pub struct Channels {
    /// `time`, then every node's speed, the elements' torques, the output nodes' rpm, the
    /// clutches' stages, the meshes' contacts, `engine.torque`, the input's angle, the ports'
    /// loads ([`Recording::columns`]).
    pub columns: Vec<String>,
    with_law: Vec<usize>,
    rpm_nodes: Vec<usize>,
    clutches: Vec<usize>,
    meshes: Vec<usize>,
}

impl Channels {
    /// The channels of `model`.
    pub fn new(model: &Model, asm: &Assembly) -> Channels {
        let input = asm.input_node();
        let mut columns = vec!["time".to_string()];
        for d in &asm.dofs {
            columns.push(match d.kind {
                NodeKind::Rotation => format!("{}.speed", d.name),
                NodeKind::Translation => format!("{}.velocity", d.name),
            });
        }
        let with_law: Vec<usize> = (0..asm.element_names.len())
            .filter(|&e| asm.couplings.iter().any(|c| c.element == e))
            .collect();
        for &e in &with_law {
            columns.push(format!("{}.torque", asm.element_names[e]));
        }
        let rpm_nodes: Vec<usize> = model
            .outputs
            .iter()
            .copied()
            .filter(|&i| model.nodes[i].kind == NodeKind::Rotation)
            .collect();
        for &i in &rpm_nodes {
            columns.push(format!("{}.rpm", model.nodes[i].name));
        }
        let clutches: Vec<usize> = (0..asm.couplings.len())
            .filter(|&c| matches!(asm.couplings[c].law, LawSpec::Clutch(_)))
            .collect();
        let meshes: Vec<usize> = (0..asm.couplings.len())
            .filter(|&c| matches!(asm.couplings[c].law, LawSpec::Backlash { .. }))
            .collect();
        for &c in &clutches {
            columns.push(format!(
                "{}.stage",
                asm.element_names[asm.couplings[c].element]
            ));
        }
        for &c in &meshes {
            columns.push(format!(
                "{}.contact",
                asm.element_names[asm.couplings[c].element]
            ));
        }
        columns.push("engine.torque".to_string());
        columns.push(format!("{}.angle", asm.dofs[input.index()].name));
        for port in asm.ports() {
            let d = &asm.dofs[port.index()];
            columns.push(match d.kind {
                NodeKind::Rotation => format!("{}.load_torque", d.name),
                NodeKind::Translation => format!("{}.load_force", d.name),
            });
        }

        Channels {
            columns,
            with_law,
            rpm_nodes,
            clutches,
            meshes,
        }
    }
}

/// Runs `scenario` on `model` (with the scenario's excitation node already applied, see
/// [`Scenario::apply_to`]); `progress` receives the fraction done every 5 %. A model of more
/// than [`super::MAX_TRANSIENT_COORDINATES`] is refused before anything is allocated, and the run
/// stops at the first step whose state is not finite.
pub fn run(
    model: &Model,
    scenario: &Scenario,
    options: SolverOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<RunOutput, RunError> {
    let mut sim = Simulator::new(model, options.clone())?;
    if let ModalDamping::PerMode(list) = &scenario.modal_damping {
        sim.set_mode_damping(list)?;
    }
    let ex = &scenario.excitation;
    let ports = scenario.port_schedules(model);
    let mut port_loads = vec![0.0; ports.0.len()];
    ports.loads(0.0, &mut port_loads);
    sim.set_port_loads(&port_loads)?;
    sim.initialize_at(
        scenario.initial_rpm,
        ex.initial_mean(scenario.initial_rpm * std::f64::consts::PI / 30.0),
        scenario.initial_angle,
    )?;
    let asm = sim.assembly().clone();
    let input = asm.input_node();

    let Channels {
        columns,
        with_law,
        rpm_nodes,
        clutches,
        meshes,
    } = Channels::new(model, &asm);

    let record = |sim: &Simulator| -> Vec<f64> {
        let mut row = Vec::with_capacity(columns.len());
        row.push(sim.time());
        row.extend(asm.nodes().map(|d| sim.speed(d)));
        row.extend(with_law.iter().map(|&e| sim.element_output(ElementId(e))));
        row.extend(
            rpm_nodes
                .iter()
                .map(|&i| sim.speed(NodeId(i)) * 30.0 / std::f64::consts::PI),
        );
        let cfg = sim.configuration();
        for &c in &clutches {
            row.push(match cfg.states[c] {
                State::Clutch(s) => match s.side {
                    ClutchSide::Drive => (s.stage + 1) as f64,
                    ClutchSide::Coast => -((s.stage + 1) as f64),
                    ClutchSide::Held => 0.0,
                },
                _ => f64::NAN,
            });
        }
        for &c in &meshes {
            row.push(match cfg.states[c] {
                State::Mesh(MeshState::Drive) => 1.0,
                State::Mesh(MeshState::Open) => 0.0,
                State::Mesh(MeshState::Coast) => -1.0,
                _ => f64::NAN,
            });
        }
        row.push(sim.engine_torque());
        row.push(sim.angle(input));
        row.extend_from_slice(sim.port_loads());
        row
    };

    let dt = scenario.step;
    let total = (scenario.duration / dt).round() as u64;
    let every = (scenario.output_interval / dt).round() as u64;
    let from = scenario.summary.from.unwrap_or(ex.settled_after());
    sim.set_torque(ex.torque(0.0, sim.angle(input), sim.speed(input)))?;
    let mut rows = vec![record(&sim)];
    let mut peaks = vec![0.0f64; with_law.len()];
    // Rattle bookkeeping per backlash mesh: impacts, largest force, force of the episode.
    let mut impacts = vec![0u64; meshes.len()];
    let mut largest = vec![0.0f64; meshes.len()];
    let mut episode = vec![0.0f64; meshes.len()];
    let mut previous: Vec<State> = meshes
        .iter()
        .map(|&c| sim.configuration().states[c])
        .collect();
    let track_rattle = scenario.summary.kind == SummaryKind::Rattle;
    let mut last_report = 0u64;
    // The largest load of the last step (an element, else a road load, by index), named
    // should the next step overflow.
    let largest_road = |sim: &Simulator, load: (usize, f64)| {
        asm.road_loads
            .iter()
            .map(|r| {
                laws::road_load::force(r.rolling, r.aero, r.smoothing, sim.speed(NodeId(r.dof)))
                    .abs()
            })
            .enumerate()
            .fold(
                load,
                |m, (i, f)| if f > m.1 { (with_law.len() + i, f) } else { m },
            )
    };
    let initial_loads = with_law
        .iter()
        .map(|&e| sim.element_output(ElementId(e)).abs())
        .enumerate()
        .fold((0, 0.0f64), |m, (i, f)| if f > m.1 { (i, f) } else { m });
    let mut largest_load = largest_road(&sim, initial_loads);
    for k in 1..=total {
        sim.step_loaded(TorqueInput::Law(ex), &ports, dt)?;
        let torque = sim.engine_torque();
        if let Some(value) = sim.non_finite_state() {
            let (i, load) = largest_load;
            let source_name = match with_law.get(i) {
                Some(&e) => format!("element '{}'", asm.element_names[e]),
                None => match asm.road_loads.get(i - with_law.len()) {
                    Some(r) => format!("the road load on node '{}'", asm.dofs[r.dof].name),
                    None => "no element".to_string(),
                },
            };
            return Err(RunError::NotFinite {
                time: sim.time(),
                value,
                source_name,
                load,
                torque,
            });
        }
        largest_load = (0, 0.0);
        for (i, (p, &e)) in peaks.iter_mut().zip(&with_law).enumerate() {
            let v = sim.element_output(ElementId(e)).abs();
            if v > *p {
                *p = v;
            }
            if v > largest_load.1 {
                largest_load = (i, v);
            }
        }
        largest_load = largest_road(&sim, largest_load);
        if track_rattle {
            let counting = sim.time() >= from;
            for (m, &c) in meshes.iter().enumerate() {
                let now = sim.configuration().states[c];
                let open = State::Mesh(MeshState::Open);
                if now != open {
                    let (d, dd) = sim.coupling_measure(c);
                    let f = laws::force(&asm.couplings[c].law, d, dd).abs();
                    if previous[m] == open && counting {
                        impacts[m] += 1;
                        episode[m] = 0.0;
                    }
                    episode[m] = episode[m].max(f);
                    if counting && impacts[m] > 0 {
                        largest[m] = largest[m].max(episode[m]);
                    }
                }
                previous[m] = now;
            }
        }
        if k % every == 0 {
            rows.push(record(&sim));
        }
        if total >= 20 && k * 20 / total > last_report {
            last_report = k * 20 / total;
            progress(k as f64 / total as f64);
        }
    }
    let recording = Recording { columns, rows };

    let node_names: Vec<String> = if scenario.summary.nodes.is_empty() {
        vec![asm.dofs[input.index()].name.clone()]
    } else {
        scenario.summary.nodes.clone()
    };
    let speed_of = |name: &str| -> Vec<f64> {
        recording
            .column(&format!("{name}.speed"))
            .or_else(|| recording.column(&format!("{name}.velocity")))
            .unwrap_or_default()
    };
    let times = recording.column("time").unwrap_or_default();
    let mut summary = RunSummary {
        model: model.name.clone(),
        scenario: scenario.file.clone(),
        solver: options.solver,
        duration: sim.time(),
        step: dt,
        steps: sim.steps(),
        basis_dimension: sim.basis_dim(),
        configuration_switches: sim.switches(),
        basis_count: sim.basis_count(),
        final_configuration: sim.configuration().describe(&asm),
        warnings: sim.warnings().to_vec(),
        peak_torques: Named(
            with_law
                .iter()
                .zip(&peaks)
                .map(|(&e, &p)| (asm.element_names[e].clone(), p))
                .collect(),
        ),
        surging: None,
        backout: None,
        rattle: None,
    };
    match scenario.summary.kind {
        SummaryKind::None => {}
        SummaryKind::Surging => {
            let name = &node_names[0];
            let speed = speed_of(name);
            // Under the engine model the speed carries the firing pulses: the surging is
            // measured on its mean over each engine cycle (720° of crank about the sample).
            let filtered = match &scenario.excitation.engine {
                Some(_) => {
                    let angle = recording
                        .column(&format!("{}.angle", asm.dofs[input.index()].name))
                        .unwrap_or_default();
                    cycle_mean(&times, &angle, &speed, 4.0 * std::f64::consts::PI)
                }
                None => None,
            };
            let cycle_mean = filtered.is_some();
            let (times, speed) = filtered.unwrap_or((times.clone(), speed));
            let start = times.partition_point(|&t| t < from);
            let measured = oscillation(&times[start..], &speed[start..]);
            let modes =
                modal::solve(&asm, sim.configuration(), None).map_err(TransientError::from)?;
            let first = modes
                .frequencies_hz()
                .into_iter()
                .find(|&f| f >= RIGID_BODY_HZ);
            summary.surging = Some(Surging {
                node: name.clone(),
                cycle_mean,
                window_start: from,
                frequency_hz: measured.map(|m| m.frequency_hz),
                cycles: measured.map(|m| m.cycles),
                amplitude_rpm: measured.map(|m| m.amplitude * 30.0 / std::f64::consts::PI),
                loaded_configuration: sim.configuration().describe(&asm),
                first_natural_frequency_hz: first,
                relative_difference: match (measured, first) {
                    (Some(m), Some(f)) => Some((m.frequency_hz - f) / f),
                    _ => None,
                },
            });
        }
        SummaryKind::Backout => {
            let mut bounds = vec![0.0];
            bounds.extend(&scenario.summary.times);
            bounds.push(sim.time());
            let mut nodes = Vec::new();
            for name in &node_names {
                let rpm: Vec<f64> = speed_of(name)
                    .iter()
                    .map(|w| w * 30.0 / std::f64::consts::PI)
                    .collect();
                let at = |t: f64| {
                    let i = times.partition_point(|&x| x < t - 1e-12).min(rpm.len() - 1);
                    rpm[i]
                };
                let phases: Vec<SpeedPhase> = bounds
                    .windows(2)
                    .map(|w| {
                        let (a, b) = (
                            times.partition_point(|&x| x < w[0] - 1e-12),
                            times.partition_point(|&x| x <= w[1] + 1e-12),
                        );
                        let slice = &rpm[a..b];
                        SpeedPhase {
                            from: w[0],
                            to: w[1],
                            rpm_start: at(w[0]),
                            rpm_end: at(w[1]),
                            rpm_min: slice.iter().copied().fold(f64::INFINITY, f64::min),
                            rpm_max: slice.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                        }
                    })
                    .collect();
                nodes.push((name.clone(), phases));
            }
            summary.backout = Some(Backout {
                phases: Named(nodes),
            });
        }
        SummaryKind::Rattle => {
            let window = (sim.time() - from).max(f64::MIN_POSITIVE);
            let meshes = meshes
                .iter()
                .enumerate()
                .map(|(m, &c)| {
                    let name = asm.element_names[asm.couplings[c].element].clone();
                    let rattle = MeshRattle {
                        impacts: impacts[m],
                        impacts_per_second: impacts[m] as f64 / window,
                        largest_impact_force_n: largest[m],
                    };
                    (name, rattle)
                })
                .collect();
            summary.rattle = Some(Rattle {
                window_start: from,
                window,
                meshes: Named(meshes),
            });
        }
    }
    Ok(RunOutput { recording, summary })
}

/// The mean of `y(t)` over the time the crank (its angle `angle(t)`, increasing) takes to turn
/// `cycle` about each sample, from `angle - cycle/2` to `angle + cycle/2` (the trapezoidal
/// integral of the samples, interpolated linearly at the window's ends): the samples whose
/// window lies inside the record, with their times. A constant speed's engine orders (the
/// multiples of `2 pi / cycle`) average out; a slower oscillation of frequency `f` keeps its
/// frequency and `sinc(f T)` of its amplitude (`T` the cycle's time). None when the angle does
/// not increase.
pub fn cycle_mean(t: &[f64], angle: &[f64], y: &[f64], cycle: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    if t.len() < 2 || angle.len() != t.len() || angle.windows(2).any(|w| w[1] <= w[0]) {
        return None;
    }
    // The integral of y from t[0] to each sample.
    let mut integral = vec![0.0; t.len()];
    for i in 1..t.len() {
        integral[i] = integral[i - 1] + 0.5 * (y[i] + y[i - 1]) * (t[i] - t[i - 1]);
    }
    // The time and the integral where the angle reaches `a` (inside the record).
    let at = |a: f64| -> Option<(f64, f64)> {
        let i = angle.partition_point(|&x| x < a);
        if i == 0 || i == angle.len() {
            return None;
        }
        let f = (a - angle[i - 1]) / (angle[i] - angle[i - 1]);
        let time = t[i - 1] + f * (t[i] - t[i - 1]);
        let dt = time - t[i - 1];
        let y_at = y[i - 1] + f * (y[i] - y[i - 1]);
        Some((time, integral[i - 1] + 0.5 * (y[i - 1] + y_at) * dt))
    };
    let mut out = (Vec::new(), Vec::new());
    for (i, &a) in angle.iter().enumerate() {
        if let (Some((ta, ia)), Some((tb, ib))) = (at(a - 0.5 * cycle), at(a + 0.5 * cycle)) {
            out.0.push(t[i]);
            out.1.push((ib - ia) / (tb - ta));
        }
    }
    Some(out)
}

/// A measured oscillation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Oscillation {
    /// Frequency from the mean spacing of the zero crossings, Hz.
    pub frequency_hz: f64,
    /// Number of full cycles between the first and the last crossing.
    pub cycles: f64,
    /// Largest deviation from the trend.
    pub amplitude: f64,
}

/// Frequency of the oscillation of `y(t)` about its trend: a least-squares quadratic is
/// removed, and the frequency follows from the zero crossings (linearly interpolated) of what
/// remains, counted while the deviation is above a tenth of its largest value (a decayed tail
/// would only show the detrending error). None with fewer than three crossings.
pub fn oscillation(t: &[f64], y: &[f64]) -> Option<Oscillation> {
    if t.len() < 8 {
        return None;
    }
    let t0 = t[0];
    let span = t[t.len() - 1] - t0;
    // Normal equations of the quadratic fit in the scaled time s = (t - t0)/span.
    let mut a = [0.0f64; 9];
    let mut b = [0.0f64; 3];
    for (&ti, &yi) in t.iter().zip(y) {
        let s = (ti - t0) / span;
        let p = [1.0, s, s * s];
        for i in 0..3 {
            b[i] += p[i] * yi;
            for j in 0..3 {
                a[i + 3 * j] += p[i] * p[j];
            }
        }
    }
    if !super::dense::solve_in_place(&mut a, 3, &mut b) {
        return None;
    }
    let r: Vec<f64> = t
        .iter()
        .zip(y)
        .map(|(&ti, &yi)| {
            let s = (ti - t0) / span;
            yi - (b[0] + b[1] * s + b[2] * s * s)
        })
        .collect();
    let amplitude = r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    // Crossings only while the oscillation stands out of the detrending error: up to the last
    // sample above a tenth of the largest deviation.
    let end = r.iter().rposition(|x| x.abs() > 0.1 * amplitude)? + 1;
    let mut crossings = Vec::new();
    for i in 1..end.min(r.len()) {
        if (r[i - 1] < 0.0) != (r[i] < 0.0) {
            let f = r[i - 1] / (r[i - 1] - r[i]);
            crossings.push(t[i - 1] + f * (t[i] - t[i - 1]));
        }
    }
    if crossings.len() < 3 {
        return None;
    }
    let half_periods = (crossings.len() - 1) as f64;
    let elapsed = crossings[crossings.len() - 1] - crossings[0];
    Some(Oscillation {
        frequency_hz: half_periods / (2.0 * elapsed),
        cycles: half_periods / 2.0,
        amplitude,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// At a constant crank speed the cycle mean removes the half orders (to the trapezoidal
    /// rule's error on samples 1e-4 s apart) and keeps a slow oscillation at sinc(f T) of its
    /// amplitude.
    #[test]
    fn the_cycle_mean_removes_the_engine_orders_and_keeps_the_surging() {
        let omega = 2000.0 * PI / 30.0;
        let cycle_time = 4.0 * PI / omega;
        let (f, amplitude) = (4.4, 3.0);
        let t: Vec<f64> = (0..3000).map(|k| k as f64 * 1e-4).collect();
        let angle: Vec<f64> = t.iter().map(|t| omega * t).collect();
        let slow = |t: f64| amplitude * (2.0 * PI * f * t).sin();
        let y: Vec<f64> = t
            .iter()
            .zip(&angle)
            .map(|(&t, &a)| omega + 5.0 * (2.0 * a).sin() + 2.0 * (0.5 * a + 1.0).sin() + slow(t))
            .collect();
        let (times, mean) = cycle_mean(&t, &angle, &y, 4.0 * PI).unwrap();
        assert!(times[0] >= 0.5 * cycle_time - 1e-4 && times.len() > 2000);
        let x = PI * f * cycle_time;
        let kept = x.sin() / x;
        for (t, m) in times.iter().zip(&mean) {
            let expected = omega + kept * slow(*t);
            // The trapezoidal rule on samples 1e-4 s apart: h²/12 of the order 2's second
            // derivative, 5 (2 omega)² h²/12, about 7e-5 rad/s.
            assert!((m - expected).abs() < 2e-4, "{t}: {m} vs {expected}");
        }
        assert!(cycle_mean(&t, &vec![0.0; t.len()], &y, 4.0 * PI).is_none());
    }
}
