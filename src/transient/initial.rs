//! The initial state: rigid-body speeds consistent with the engine speed, and the quasi-static
//! deflection under the initial torque and loads (eq. 11 without the elastic accelerations).

use super::TransientError;
use super::basis::{SmoothSource, smooth_law};
use crate::assembly::{Assembly, LawSpec};
use crate::laws::{self, ClutchSide, ClutchState, Configuration, LinearSystem, MeshState, State};
use crate::modal;

/// Iterations of the configuration fixed point before giving up.
const MAX_ITERATIONS: usize = 100;

/// Whether `a` and `b` are states of a clutch damper on either side of zero deflection: a
/// static torque inside its preload band (`-P_r < T < P_d`) puts the drive side's solution on
/// the coast side and back.
fn across_zero(a: State, b: State) -> bool {
    matches!((a, b), (State::Clutch(x), State::Clutch(y)) if x.side != y.side)
}

/// The force below which a mesh in contact counts as unloaded in the static solve, relative to
/// the force of a deflection of half its gap.
const UNLOADED: f64 = 1e-9;

/// The weight of the ports in the choice of the initial rigid-body motion, relative to the
/// kinetic energy of the driveline: the motion of least `T + PORT_INERTIA_WEIGHT sum_ports
/// (port speed)^2` (M-normalized rigid modes, so `T` is of order one per unit of modal speed).
/// What lies beyond a port (a vehicle, a test rig) outweighs the driveline by far; its
/// motions that leave the ports as they are then remain free: of a differential's two wheels
/// cut at their hubs, both turn at the carrier's speed (the spread the weight leaves is its
/// inverse relative to the driveline's inertia, 1e-9).
pub(crate) const PORT_INERTIA_WEIGHT: f64 = 1e9;

/// A clutch damper held at zero deflection ([`ClutchSide::Held`]).
const HELD: State = State::Clutch(ClutchState {
    side: ClutchSide::Held,
    stage: 0,
});

/// The initial state in reduced coordinates.
pub(super) struct Initial {
    pub configuration: Configuration,
    pub angles: Vec<f64>,
    pub speeds: Vec<f64>,
    pub warning: Option<String>,
}

/// Consistent speeds for input speed `omega` (rad/s) and the quasi-static deflection under
/// `torque` and the ports' `port_loads`: `K(x) x = F - M a_rigid`, with `a_rigid` the uniform
/// (rigid-body) acceleration of the unbalanced part of the loads, solved by a fixed point on
/// the configuration. The deflection is placed by the input's rigid-body motion so that the
/// input node's angle is `input_angle` (rad; when the input turns rigidly at all, else its
/// angle is its deflection). The speeds are the rigid-body motion of least kinetic energy with
/// the input at `omega`, the ports weighted by [`PORT_INERTIA_WEIGHT`].
pub(super) fn quasi_static(
    asm: &Assembly,
    sources: &[(SmoothSource, Vec<f64>)],
    omega: f64,
    torque: f64,
    port_loads: &[f64],
    input_angle: f64,
) -> Result<Initial, TransientError> {
    let n = asm.reduced_dim;
    let mut cfg = Configuration::default_for(asm);
    let modes = modal::solve(asm, &cfg, None)?;
    let rigid = modes.rigid_body_count();
    let mut input = vec![0.0; n];
    asm.reduce_force(asm.input, 1.0, &mut input);
    // The rigid-body motion of least kinetic energy (ports weighted) with the input at omega:
    // other free sub-systems stand still. Input speed b^T c of modal speeds c; minimum of
    // c^T G c with G = I + W sum_ports a a^T under b^T c = 1: c = G^-1 b / (b^T G^-1 b).
    let at = |v: &[f64]| -> Vec<f64> {
        (0..rigid)
            .map(|k| (0..n).map(|i| v[i] * modes.shapes[(i, k)]).sum())
            .collect()
    };
    let b = at(&input);
    let c = if asm.ports.is_empty() {
        b.clone()
    } else {
        let mut g = vec![0.0; rigid * rigid];
        for k in 0..rigid {
            g[k + k * rigid] = 1.0;
        }
        for &port in &asm.ports {
            let mut unit = vec![0.0; n];
            asm.reduce_force(port, 1.0, &mut unit);
            let a = at(&unit);
            for (k, ak) in a.iter().enumerate() {
                for (l, al) in a.iter().enumerate() {
                    g[k + l * rigid] += PORT_INERTIA_WEIGHT * ak * al;
                }
            }
        }
        // (G is the identity plus a positive semi-definite sum: its factor exists for any
        // finite modes; a mode shape that is not finite keeps the unweighted choice.)
        let mut c = b.clone();
        if super::dense::cholesky_in_place(&mut g, rigid).is_ok() {
            super::dense::forward_substitute(&g, rigid, &mut c);
            super::dense::back_substitute(&g, rigid, &mut c);
        }
        c
    };
    let norm: f64 = b.iter().zip(&c).map(|(x, y)| x * y).sum();
    // Its shape with a unit input speed (zero when the input cannot turn rigidly).
    let mut rigid_shape = vec![0.0; n];
    if norm > 0.0 {
        for (k, ck) in c.iter().enumerate() {
            for (i, s) in rigid_shape.iter_mut().enumerate() {
                *s += ck / norm * modes.shapes[(i, k)];
            }
        }
    }
    let speeds: Vec<f64> = rigid_shape.iter().map(|u| omega * u).collect();
    // Forces at those speeds: torque, element dampers and smooth forces.
    let system = LinearSystem::new(asm, &cfg);
    let mut force: Vec<f64> = input.iter().map(|x| x * torque).collect();
    for (&port, &load) in asm.ports.iter().zip(port_loads) {
        asm.reduce_force(port, load, &mut force);
    }
    for &(i, j, cij) in &system.damping {
        force[i] -= cij * speeds[j];
    }
    for (source, v) in sources {
        let w: f64 = v.iter().zip(&speeds).map(|(a, b)| a * b).sum();
        let (g, _) = smooth_law(asm, *source, &cfg).eval(w);
        for (f, a) in force.iter_mut().zip(v) {
            *f -= a * g;
        }
    }
    let mut warning = None;
    let mut angles = vec![0.0; n];
    let mut seen: Vec<Configuration> = Vec::new();
    for iteration in 0..=MAX_ITERATIONS {
        let system = LinearSystem::new(asm, &cfg);
        let modes = modal::solve_system(asm, &system, None)?;
        let rigid = modes.rigid_body_count();
        angles.iter_mut().for_each(|x| *x = 0.0);
        for (k, &l) in modes.eigenvalues.iter().enumerate().skip(rigid) {
            let amp: f64 = (0..n)
                .map(|i| modes.shapes[(i, k)] * (force[i] + system.offset_force[i]))
                .sum::<f64>()
                / l;
            for (i, x) in angles.iter_mut().enumerate() {
                *x += amp * modes.shapes[(i, k)];
            }
        }
        // A mesh in contact stays in contact on the side its force pushes (a static load
        // smaller than k b would otherwise land in the gap and alternate with the open
        // configuration, which cannot carry it). A clutch damper held at zero deflection stays held (its static torque lies in the
        // preload band; the transient leaves the band if the reaction does).
        let states: Vec<State> = asm
            .couplings
            .iter()
            .zip(&cfg.states)
            .map(|(c, &now)| {
                let d: f64 = c.reduced.iter().map(|&(r, a)| a * angles[r]).sum();
                match (now, &c.law) {
                    (HELD, _) => HELD,
                    (State::Mesh(m), LawSpec::Backlash { half_gap, .. })
                        if m != MeshState::Open =>
                    {
                        let p = laws::piece(&c.law, now);
                        let f = p.stiffness * d + p.offset;
                        // An unloaded mesh (its force the rounding of the solution's, far
                        // below that of a deflection of the gap) stays on its flank: at rest
                        // every mesh is, and noise-signed forces would alternate the flanks.
                        let unloaded = UNLOADED * p.stiffness * half_gap;
                        State::Mesh(match (m, f) {
                            (MeshState::Drive, f) if f < -unloaded => MeshState::Coast,
                            (MeshState::Coast, f) if f > unloaded => MeshState::Drive,
                            (m, _) => m,
                        })
                    }
                    _ => laws::state_at(&c.law, d),
                }
            })
            .collect();
        let next = Configuration { states };
        if next == cfg {
            break;
        }
        if let Some(first) = seen.iter().position(|c| *c == next) {
            // A clutch that goes from its drive side to its coast side and back within the
            // cycle is in its preload band: hold it at zero deflection and solve again.
            let cycle = &seen[first..];
            let mut newly = false;
            let mut held = cfg.clone();
            for (i, h) in held.states.iter_mut().enumerate() {
                if cycle
                    .iter()
                    .any(|c| across_zero(c.states[i], cfg.states[i]))
                {
                    *h = HELD;
                    newly = true;
                }
            }
            if newly && iteration < MAX_ITERATIONS {
                seen.clear();
                cfg = held;
                continue;
            }
        }
        if iteration == MAX_ITERATIONS || seen.contains(&next) {
            warning = Some(format!(
                "the quasi-static initial state did not settle on one configuration (last {}); \
                 the run starts from it",
                cfg.describe(asm)
            ));
            break;
        }
        seen.push(cfg);
        cfg = next;
    }
    // The rigid-body position that puts the input at its angle.
    if norm > 0.0 {
        let at: f64 = input.iter().zip(&angles).map(|(a, x)| a * x).sum();
        for (x, u) in angles.iter_mut().zip(&rigid_shape) {
            *x += (input_angle - at) * u;
        }
    }
    Ok(Initial {
        configuration: cfg,
        angles,
        speeds,
        warning,
    })
}
