//! Closed-form checks of the non-linear laws in time integration: free vibration through a
//! backlash dead zone, and the dissipated energy of a clutch damper hysteresis cycle.

use driveline::laws::{ClutchSide, ClutchState, State};
use driveline::model::Model;
use driveline::transient::{Simulator, SolverKind, SolverOptions};

fn options(kind: SolverKind, step: f64) -> SolverOptions {
    SolverOptions {
        solver: kind,
        step,
        modes: None,
        max_frequency_hz: None,
        modal_damping: 0.0,
    }
}

/// One inertia J = 0.01 kg·m² on a backlash spring to ground: k = 100 N·m/rad (radius 1 m), dead
/// zone half-width 0.01 rad, so omega_n = 100 rad/s.
const BACKLASH: &str = r#"
format = "driveline-model/1"
name = "backlash_oscillator"
[[node]]
name = "mass"
inertia = 0.01
[[node]]
name = "ground"
inertia = 1.0
[[element]]
type = "spring"
name = "fixed"
nodes = ["ground"]
[[element]]
type = "gear_mesh"
name = "gap"
nodes = ["mass", "ground"]
radii = [1.0, 1.0]
stiffness = 100.0
backlash = 0.02
"#;

#[test]
fn backlash_free_vibration_period_matches_the_closed_form() {
    let (k, j, half, phi0) = (100.0f64, 0.01f64, 0.01f64, 0.03f64);
    let omega = (k / j).sqrt();
    let expected = 2.0 * std::f64::consts::PI / omega + 4.0 * half / (omega * (phi0 - half));
    let model = Model::from_toml_str(BACKLASH, "backlash.toml").unwrap();
    for kind in [SolverKind::PseudoModal, SolverKind::Full] {
        let step = 1e-4;
        let mut sim = Simulator::new(&model, options(kind, step)).unwrap();
        // Static deflection under k (phi0 - half), then released at rest (torque 0).
        sim.initialize(0.0, k * (phi0 - half)).unwrap();
        let first = sim.assembly().input_node();
        assert!(
            (sim.angle(first) - phi0).abs() < 1e-12,
            "{}",
            sim.angle(first)
        );
        assert_eq!(sim.speed(first), 0.0);
        let mut crossings = Vec::new();
        let mut prev = sim.angle(first);
        for _ in 0..(0.5 / step) as usize {
            let t0 = sim.time();
            sim.step(0.0).unwrap();
            let now = sim.angle(first);
            // Upward zero crossings lie in the gap, where the motion is uniform: linear
            // interpolation is exact there.
            if prev < 0.0 && now >= 0.0 {
                crossings.push(t0 + step * (-prev) / (now - prev));
            }
            prev = now;
        }
        assert!(crossings.len() >= 5, "{crossings:?}");
        let periods: Vec<f64> = crossings.windows(2).map(|w| w[1] - w[0]).collect();
        let mean = periods.iter().sum::<f64>() / periods.len() as f64;
        let error = (mean - expected) / expected;
        eprintln!(
            "{kind:?}: period {mean:.8} s, closed form {expected:.8} s, relative error {error:.2e}, {} switches",
            sim.switches()
        );
        // Error budget: the Newmark period elongation (omega dt)^2/12 = 8.3e-6 on the contact
        // part (76 % of the period) and the crossing location on the cubic Hermite
        // interpolant (O(dt^4)); 2e-5 leaves a factor 3.
        assert!(
            error.abs() < 2e-5,
            "{kind:?}: relative period error {error}"
        );
        // Four switches a period (contact lost and regained on each flank).
        let per_period = sim.switches() as f64 / (sim.time() / expected);
        assert!((per_period - 4.0).abs() < 0.5, "{per_period}");
    }
}

/// A clutch damper between a hub (J = 1e-3) and ground, no preloads, sigma = 1e4 s/rad. The
/// viscous damper (1.5 N·m·s/rad, above critical in both stages) keeps the friction jumps at the
/// stage limits from ringing the hub: a reversal would add small friction loops that eq. 1's
/// quasi-static loop does not contain (with 0.05 the run dissipates 10 % more).
const CLUTCH: &str = r#"
format = "driveline-model/1"
name = "clutch_cycle"
input = "hub"
[[node]]
name = "hub"
inertia = 1.0e-3
[[node]]
name = "ground"
inertia = 1.0
[[element]]
type = "spring"
name = "fixed"
nodes = ["ground"]
[[element]]
type = "clutch_damper"
name = "clutch"
nodes = ["hub", "ground"]
drive = [ { until = 0.05, stiffness = 30.0, hysteresis = 2.0 },
          { until = 0.30, stiffness = 400.0, hysteresis = 10.0 } ]
coast = [ { until = 0.04, stiffness = 30.0, hysteresis = 2.0 },
          { until = 0.20, stiffness = 300.0, hysteresis = 8.0 } ]
smoothing = 1.0e4
damping = 1.5
"#;

#[test]
fn clutch_hysteresis_cycle_dissipates_the_loop_area() {
    let model = Model::from_toml_str(CLUTCH, "clutch.toml").unwrap();
    let step = 1e-4;
    let mut sim = Simulator::new(&model, options(SolverKind::Full, step)).unwrap();
    let clutch = sim.assembly().element("clutch").unwrap();
    let clutch = sim.assembly().coupling(clutch).unwrap();
    sim.track_energy(true);
    sim.initialize(0.0, 0.0).unwrap();
    let torque = |t: f64| 40.0 * (2.0 * std::f64::consts::PI * t).sin();
    // Settle the first quarter, then measure one full period from the first maximum.
    let (start, end) = (2500usize, 12500usize);
    let mut stages: Vec<State> = Vec::new();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut e0 = 0.0;
    for k in 0..end {
        sim.step(torque(sim.time())).unwrap();
        if k + 1 == start {
            e0 = sim.energy().hysteresis;
        }
        if k + 1 >= start {
            let (g, _) = sim.measure(clutch);
            lo = lo.min(g);
            hi = hi.max(g);
            let s = sim.configuration().states[0];
            if stages.last() != Some(&s) {
                stages.push(s);
            }
        }
    }
    let dissipated = sim.energy().hysteresis - e0;
    // Loop area of eq. 1 for sigma -> infinity: H_i over the deflection range covered in
    // stage i (H_i/2 on the way up and on the way down).
    let overlap = |a: f64, b: f64| (hi.min(b) - lo.max(a)).max(0.0);
    let area = 2.0 * overlap(0.0, 0.05)
        + 10.0 * overlap(0.05, 0.30)
        + 2.0 * overlap(-0.04, 0.0)
        + 8.0 * overlap(-0.20, -0.04);
    let error = (dissipated - area) / area;
    eprintln!(
        "deflection range [{lo:.5}, {hi:.5}] rad, dissipated {dissipated:.6} J, loop area {area:.6} J, relative error {error:.2e}"
    );
    // The smoothing removes friction where |gamma_dot| < ~1/sigma: near the two reversals
    // only (|gamma_ddot| ~ 1 rad/s² there, a band of ~2e-4 s), well under 0.5 %.
    assert!(error.abs() < 5e-3, "{error}");
    let st = |side, stage| State::Clutch(ClutchState { side, stage });
    use ClutchSide::{Coast, Drive};
    assert_eq!(
        stages,
        vec![
            st(Drive, 1),
            st(Drive, 0),
            st(Coast, 0),
            st(Coast, 1),
            st(Coast, 0),
            st(Drive, 0),
            st(Drive, 1)
        ]
    );
}
