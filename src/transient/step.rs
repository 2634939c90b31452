//! The Newmark step of the simulator: the average-acceleration scheme in velocity form on the
//! current basis, the engine torque held or given by a law at the step's end, the smooth
//! forces' equation of the step ([`super::measures`]), the crossing of a coupling's bounds
//! located inside the step (a guard that skips evaluating the measures when no measure can have
//! moved past its bounds, and a Hermite root), and the rest of the step after a switch
//! ([`super::switching`]). Dispatched once per instruction set ([`pulp::Arch`]).

use super::basis::{Coordinates, SmoothSource};
use super::dense::{dot, matvec, scaled_max, weighted_distance};
use super::{Simulator, TransientError, basis, measures};
use crate::assembly::LawSpec;
use crate::laws::{self, State};

/// One [`Simulator::step`] for [`pulp::Arch::dispatch`]: the step's kernels, all inlined into
/// it, are compiled for AVX2 where the processor has it (the same numbers: no contraction into
/// fused multiply-adds, the same order of operations).
struct Step<'a> {
    simulator: &'a mut Simulator,
    drive: Drive<'a>,
    /// The step length, `options.step` or shorter.
    length: f64,
}

/// How the engine torque acts over a step.
#[derive(Clone, Copy)]
pub enum TorqueInput<'a> {
    /// Held at this value from the step's start (a zero-order hold: an FMU's input).
    Held(f64),
    /// Given by a law of time and the crank's angle and speed, taken at the end of the step
    /// (and of each part of it), as the trapezoidal rule of the average-acceleration scheme
    /// takes every force.
    Law(&'a dyn TorqueLaw),
}

/// What drives a step: the engine torque, and the ports' loads (held when no law gives them).
#[derive(Clone, Copy)]
struct Drive<'a> {
    torque: TorqueInput<'a>,
    ports: Option<&'a dyn PortLaw>,
}

impl<'a> Drive<'a> {
    fn torque(torque: TorqueInput<'a>) -> Drive<'a> {
        Drive {
            torque,
            ports: None,
        }
    }
}

/// The loads at a model's ports as functions of time, for [`Simulator::step_loaded`]: taken
/// at the end of the step and of each part of it, as a [`TorqueLaw`]'s torque is.
pub trait PortLaw {
    /// The load of each port (N·m at a rotation node, N at a translation node, in the
    /// model's port order) at time `t` (s), into `out` (one value per port).
    fn loads(&self, t: f64, out: &mut [f64]);
}

/// An engine torque given as a function of time and of the input node's angle and speed (the
/// crank's), for [`Simulator::step_with`].
pub trait TorqueLaw {
    /// Torque at time `t` (s), crank angle `angle` (rad) and crank speed `speed` (rad/s), N·m.
    fn torque(&self, t: f64, angle: f64, speed: f64) -> f64;
    /// A bound on the torque's magnitude near time `t`, N·m: the scale of the convergence
    /// test of a step's torque (its crank angle and speed depend on it).
    fn magnitude(&self, t: f64) -> f64;
    /// Whether the torque depends on the crank's angle or speed (else one evaluation per
    /// step).
    fn depends_on_state(&self) -> bool;
}

/// Iterations allowed to the engine torque at a step's end and its crank angle and speed (the
/// fixed point contracts by about `h²/(4 J) |dT/dangle| + h/(2 J) |dT/dspeed|`, 1e-5 for an
/// engine order on a flywheel at 1e-4 s, some 1e-4 for the engine model's gas torque: two or
/// three passes suffice).
const EXCITATION_ITERATIONS: usize = 8;

/// Relative bound of the difference between the torque a step used and the torque at the
/// crank angle it reached (of [`TorqueLaw::magnitude`]).
const EXCITATION_TOLERANCE: f64 = 1e-12;

impl pulp::WithSimd for Step<'_> {
    type Output = Result<(), TransientError>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> Self::Output {
        self.simulator.step_in_place(simd, self.drive, self.length)
    }
}

/// Where the switching measures were last evaluated at the end of a committed step of the
/// current basis (`x = [q; g; torque]`), and weights `w_j = max_k |R_kj| / m_k` from the
/// measures' rows `R` and each measure's distance `m_k` from its state's bounds there, less
/// the rounding of its evaluation. A trial step with `sum_j w_j |x_j - x_ref_j| < 1` moved
/// every measure by less than its margin (`|R_k dx| <= m_k sum_j w_j |dx_j|`), so no coupling
/// can have left its state and its measures need not be evaluated. The guard changes no
/// number (a measure that the guard clears is inside its bounds also as evaluated), so it is
/// not part of the simulator's state: a switch, initialization or restore only clears it.
#[derive(Debug, Clone)]
pub(super) struct CrossingGuard {
    pub(super) valid: bool,
    /// `[q; g; torque]` of the reference (the first `d + p + 1` values in use).
    reference: Vec<f64>,
    /// The weights of `reference`'s entries.
    weights: Vec<f64>,
    /// Whether the reference cleared a step.
    cleared: bool,
    /// While measures sit near their bounds (a rattling mesh), a reference fails at the next
    /// step (or cannot be made: a measure at its bound) and costs more than the evaluation it
    /// would save: after such a reference the next `backoff` evaluations make none (`wait`
    /// counts them down; `backoff` doubles while references clear nothing, up to
    /// [`GUARD_BACKOFF`], and is reset by one that clears a step).
    backoff: u32,
    pub(super) wait: u32,
}

/// The longest wait of the crossing guard between references that clear nothing.
const GUARD_BACKOFF: u32 = 32;

impl CrossingGuard {
    /// A guard without a reference, for `[q; g; torque]` of `len` values at most.
    pub(super) fn new(len: usize) -> CrossingGuard {
        CrossingGuard {
            valid: false,
            reference: vec![0.0; len],
            weights: vec![0.0; len],
            cleared: false,
            backoff: 0,
            wait: 0,
        }
    }

    /// Waits longer before the next reference (the last one cleared nothing, or none could be
    /// made).
    fn back_off(&mut self) {
        self.backoff = (2 * self.backoff + 1).min(GUARD_BACKOFF);
        self.wait = self.backoff;
    }
}

/// Four times the relative rounding bound of a sum of `terms + 2` products (the switching
/// measures: `d` coordinates, `p` smooth forces, the static value and the torque's term).
fn rounding_factor(terms: usize) -> f64 {
    4.0 * (terms + 2) as f64 * f64::EPSILON
}

/// First root in (0, 1] of the cubic Hermite interpolant with values `f0` (inside, the sign of
/// the state's side), `f1` (outside) and end slopes `r0`, `r1` (already times the step): the
/// first sign change on a grid of eight, then Newton's iteration kept inside the bracket
/// (bisection where it would leave it). Returns the bracket's outside end once the bracket
/// is a few ulps wide, so that the crossing's partial step ends on the outside side of the
/// bound (at or past the root, never short of it).
pub(super) fn crossing(f0: f64, r0: f64, f1: f64, r1: f64) -> f64 {
    let p = |s: f64| {
        let s2 = s * s;
        let s3 = s2 * s;
        (2.0 * s3 - 3.0 * s2 + 1.0) * f0
            + (s3 - 2.0 * s2 + s) * r0
            + (-2.0 * s3 + 3.0 * s2) * f1
            + (s3 - s2) * r1
    };
    let slope = |s: f64| {
        let s2 = s * s;
        6.0 * (s2 - s) * (f0 - f1) + (3.0 * s2 - 4.0 * s + 1.0) * r0 + (3.0 * s2 - 2.0 * s) * r1
    };
    if f0 * f1 > 0.0 || f0 == 0.0 {
        // Started on the boundary (or outside after round-off): switch at once.
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    let mut prev = f0;
    for k in 1..=8 {
        let s = k as f64 / 8.0;
        let v = if k == 8 { f1 } else { p(s) };
        if v == 0.0 || (v > 0.0) != (prev > 0.0) {
            lo = (k - 1) as f64 / 8.0;
            hi = s;
            break;
        }
        prev = v;
    }
    // `inside(v)`: `v` on the state's side (the sign of `p(lo)`; a zero counts as that of
    // `f0 < 0`'s side, as the bisection this replaced classified it).
    let sign0 = p(lo) > 0.0;
    let inside = |v: f64| (v > 0.0) == sign0;
    let mut s = 0.5 * (lo + hi);
    for _ in 0..100 {
        let v = p(s);
        if inside(v) {
            lo = s;
        } else {
            hi = s;
        }
        let width = 4.0 * f64::EPSILON * hi;
        if hi - lo <= width {
            break;
        }
        let step = v / slope(s);
        let mut next = s - step;
        if step.abs() < width {
            // Converged from one side: a few ulps towards the bracket's other end, to close it.
            next = if s == lo { s + width } else { s - width };
        }
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        s = next;
    }
    hi
}

impl Simulator {
    /// Advances one internal step of `options.step` with the engine torque held at
    /// `engine_torque` over the step.
    pub fn step(&mut self, engine_torque: f64) -> Result<(), TransientError> {
        self.dispatch(
            Drive::torque(TorqueInput::Held(engine_torque)),
            self.options.step,
        )
    }

    /// Advances one internal step of `options.step` with the engine torque of `law` at the
    /// step's end (its time and crank angle; the angle depends on the torque, so the two are
    /// iterated to agreement): the trapezoidal rule of the scheme then integrates the
    /// excitation to second order in the step, where a held torque is first order. The torque
    /// at the step's start is the one the simulator holds: after [`Simulator::initialize`],
    /// set it with [`Simulator::set_torque`] to the law's value at the initial time and angle.
    pub fn step_with(&mut self, law: &dyn TorqueLaw) -> Result<(), TransientError> {
        self.dispatch(Drive::torque(TorqueInput::Law(law)), self.options.step)
    }

    /// Advances by `length` in `(0, options.step]` with the engine torque held: a step of
    /// `options.step` is [`Simulator::step`]; a shorter one (the rest of a communication step
    /// that is not a multiple of the internal step) factorizes its own Newmark operator, as the
    /// rest of a step after a switch does, and adds to [`Simulator::time`] what it took.
    pub fn step_by(&mut self, engine_torque: f64, length: f64) -> Result<(), TransientError> {
        self.step_shortened(Drive::torque(TorqueInput::Held(engine_torque)), length)
    }

    /// [`Simulator::step_by`] with the engine torque of `law` at the step's end, as
    /// [`Simulator::step_with`] takes it: the shortened rest of a communication step under an
    /// engine model.
    pub fn step_by_with(&mut self, law: &dyn TorqueLaw, length: f64) -> Result<(), TransientError> {
        self.step_shortened(Drive::torque(TorqueInput::Law(law)), length)
    }

    /// Advances by `length` in `(0, options.step]` (a step of `options.step` is a nominal
    /// one, as [`Simulator::step`] takes) with the engine torque `torque` and the ports' loads
    /// of `ports` at the end of the step and of each part of it (the loads at the step's start
    /// are the current ones: after [`Simulator::initialize`], set them with
    /// [`Simulator::set_port_loads`] to the law's values at the initial time).
    pub fn step_loaded(
        &mut self,
        torque: TorqueInput,
        ports: &dyn PortLaw,
        length: f64,
    ) -> Result<(), TransientError> {
        self.step_shortened(
            Drive {
                torque,
                ports: Some(ports),
            },
            length,
        )
    }

    /// A step of `length` in `(0, options.step]` under `drive`.
    fn step_shortened(&mut self, drive: Drive, length: f64) -> Result<(), TransientError> {
        if !(length > 0.0 && length <= self.options.step) {
            return Err(TransientError::BadStepLength {
                length,
                step: self.options.step,
            });
        }
        self.dispatch(drive, length)
    }

    /// The one call of [`Step`] through [`pulp::Arch::dispatch`]: the step is compiled once
    /// per instruction set, whichever public method takes it.
    #[inline(never)]
    fn dispatch(&mut self, drive: Drive, length: f64) -> Result<(), TransientError> {
        self.arch.dispatch(Step {
            simulator: self,
            drive,
            length,
        })
    }

    /// [`Simulator::step_by`], inlined into [`Step::with_simd`] (compiled for each instruction
    /// set that [`pulp::Arch`] dispatches to); `dt` is `options.step` or shorter.
    #[inline(always)]
    fn step_in_place<S: pulp::Simd>(
        &mut self,
        simd: S,
        drive: Drive,
        dt: f64,
    ) -> Result<(), TransientError> {
        if !self.initialized {
            return Err(TransientError::NotInitialized);
        }
        if let TorqueInput::Held(engine_torque) = drive.torque {
            self.set_torque(engine_torque)?;
        }
        let start = self.time();
        let full = dt == self.options.step;
        let mut remaining = dt;
        let mut nominal = full;
        let mut switches = 0;
        loop {
            let from = start + (dt - remaining);
            self.advance_driven(simd, remaining, nominal, drive, from)?;
            let Some((coupling, s, next)) = self.first_crossing(remaining) else {
                self.commit();
                break;
            };
            if switches == self.max_switches {
                return Err(TransientError::Chatter {
                    element: self.assembly.element_names[self.assembly.couplings[coupling].element]
                        .clone(),
                    switches,
                    time: self.time(),
                });
            }
            switches += 1;
            let h1 = s * remaining;
            if h1 > 1e-12 * dt {
                self.advance_driven(simd, h1, false, drive, from)?;
                self.commit();
            }
            if let Some(target) = self.holding_reaction(coupling, next, dt) {
                self.hold(coupling, target)?;
            } else if let Some(flank) = self.resting_contact(coupling, next, dt) {
                let loss = self.stop_measure(coupling, Some(flank));
                if self.track_energy {
                    self.energy.viscous += loss;
                }
                self.guard.valid = false;
                self.recompute_acceleration();
            } else {
                self.switch(coupling, next, None)?;
            }
            remaining -= h1;
            nominal = false;
            if remaining <= 1e-12 * dt {
                break;
            }
        }
        if full {
            self.steps += 1;
        } else {
            self.partial_time += dt;
        }
        Ok(())
    }

    /// [`Simulator::advance`] of length `h` from time `from` under `drive`: a held torque is
    /// the current one; a law's torque is the one at the end, `T(from + h, angle1)`, with the
    /// crank angle `angle1` the step reaches under it, found by fixed-point iteration from the
    /// angle extrapolated from the start (angle, speed and acceleration). The ports' loads are
    /// the current ones, or their law's at the end.
    #[inline(always)]
    fn advance_driven<S: pulp::Simd>(
        &mut self,
        simd: S,
        h: f64,
        nominal: bool,
        drive: Drive,
        from: f64,
    ) -> Result<(), TransientError> {
        let end = from + h;
        match drive.ports {
            None => self.ws.port_loads1.copy_from_slice(&self.port_loads),
            Some(ports) => {
                let mut loads = std::mem::take(&mut self.ws.port_loads1);
                ports.loads(end, &mut loads);
                let checked = self.check_port_loads(&loads);
                self.ws.port_loads1 = loads;
                checked?;
            }
        }
        let law = match drive.torque {
            TorqueInput::Held(_) => return self.advance(simd, h, nominal, self.torque),
            TorqueInput::Law(law) => law,
        };
        let input = self.assembly.input;
        if !law.depends_on_state() {
            return self.advance(simd, h, nominal, self.checked(law.torque(end, 0.0, 0.0))?);
        }
        let acceleration = self.full_value(input, &self.a, false);
        let speed = self.full_value(input, &self.v, false);
        let predicted =
            self.full_value(input, &self.q, true) + h * speed + 0.5 * h * h * acceleration;
        let tolerance = EXCITATION_TOLERANCE * law.magnitude(end);
        let mut torque = self.checked(law.torque(end, predicted, speed + h * acceleration))?;
        let mut residual = f64::NAN;
        for _ in 0..EXCITATION_ITERATIONS {
            self.advance(simd, h, nominal, torque)?;
            let reached = self.full_value(input, &self.ws.q1, true);
            let reached_speed = self.full_value(input, &self.ws.v1, false);
            let next = self.checked(law.torque(end, reached, reached_speed))?;
            residual = next - torque;
            if residual.abs() <= tolerance {
                return Ok(());
            }
            torque = next;
        }
        Err(TransientError::ExcitationNoConvergence {
            time: end,
            residual,
            iterations: EXCITATION_ITERATIONS,
        })
    }

    /// `torque` when finite, else the error naming it.
    fn checked(&self, torque: f64) -> Result<f64, TransientError> {
        if torque.is_finite() {
            Ok(torque)
        } else {
            Err(TransientError::NotFinite {
                what: "engine torque",
                value: torque,
            })
        }
    }

    /// One Newmark step of length `h` in the current configuration, from the current state
    /// into the trial state `ws.{q1, v1, a1, g1, energy1}` (the current state is untouched).
    ///
    /// Velocity form of the average-acceleration step: with `vp = v0 + h/2 a0`,
    /// `S v1 = M vp + h/2 (f - K (q0 + h/2 v0)) - h/2 B g1`, then `a1 = 2/h (v1 - vp)` and
    /// `q1 = q0 + h/2 (v0 + v1)` (algebraically the acceleration form `S a1 = f - C vp - K qp -
    /// B g1`, with one matrix-vector product fewer in modal coordinates).
    #[inline(always)]
    fn advance<S: pulp::Simd>(
        &mut self,
        simd: S,
        h: f64,
        nominal: bool,
        tau: f64,
    ) -> Result<(), TransientError> {
        if !nominal {
            let b = &self.bases[self.current];
            self.scratch_op
                .fill(self.arch, b, h, false, &mut self.ws.scratch)?;
        }
        let b = &self.bases[self.current];
        let op = if nominal { &b.op } else { &self.scratch_op };
        let d = b.dim;
        let p = b.smooth.len();
        let ws = &mut self.ws;
        let hh = 0.5 * h;
        ws.torque1 = tau;
        let (q0, v0, a0) = (&self.q[..d], &self.v[..d], &self.a[..d]);
        // r = M vp + h/2 (f - K (q0 + h/2 v0)).
        if let Coordinates::Modal { .. } = b.coordinates {
            let (load, input, stiffness) = (&b.load[..d], &b.input[..d], &b.stiffness[..d]);
            let (vp, r) = (&mut ws.vp[..d], &mut ws.r[..d]);
            for i in 0..d {
                vp[i] = v0[i] + hh * a0[i];
                r[i] =
                    vp[i] + hh * (load[i] + input[i] * tau - stiffness[i] * (q0[i] + hh * v0[i]));
            }
            add_port_loads(&b.ports, &ws.port_loads1, hh, r);
        } else {
            for i in 0..d {
                ws.vp[i] = v0[i] + hh * a0[i];
                ws.t[i] = q0[i] + hh * v0[i];
            }
            matvec(&b.stiffness, d, d, &ws.t, &mut ws.y);
            match &b.coordinates {
                Coordinates::Physical { mass, .. } => matvec(mass, d, d, &ws.vp, &mut ws.r),
                Coordinates::Modal { .. } => ws.r[..d].copy_from_slice(&ws.vp[..d]),
            }
            for i in 0..d {
                ws.r[i] += hh * (b.load[i] + b.input[i] * tau - ws.y[i]);
            }
            add_port_loads(&b.ports, &ws.port_loads1, hh, &mut ws.r[..d]);
        }
        // The linear part of the step (smooth forces of the step excluded).
        op.linear(d, p, &ws.r, &mut ws.lin);
        ws.g1.copy_from_slice(&self.g);
        // Smooth forces: solve w + E g(w) = w0 by Newton on the p measures.
        if p > 0 {
            let equation = measures::Equation {
                e: &op.e[..p * p],
                e_column_max: &op.e_column_max[..p],
                laws: &b.smooth,
                curvature: &b.curvature,
                w0: &ws.lin[d..d + p],
            };
            let unknowns = measures::Unknowns {
                predictor: if self.predicting {
                    &self.predictor
                } else {
                    &[]
                },
                g: &mut ws.g1,
                linearization: &mut ws.solution,
            };
            if !measures::solve(simd, &equation, unknowns) {
                return Err(TransientError::NoConvergence { time: self.time() });
            }
        }
        // v1 = S^-1 (r - h/2 B g1).
        ws.v1[..d].copy_from_slice(&ws.lin[..d]);
        op.finish(d, &ws.g1[..p], &mut ws.v1);
        let two_h = 2.0 / h;
        let (v1, vp) = (&ws.v1[..d], &ws.vp[..d]);
        let (a1, q1) = (&mut ws.a1[..d], &mut ws.q1[..d]);
        for i in 0..d {
            a1[i] = two_h * (v1[i] - vp[i]);
            q1[i] = q0[i] + hh * (v0[i] + v1[i]);
        }
        ws.energy1 = self.energy;
        if self.track_energy {
            // Increments: dx = h/2 (v0 + v1).
            for i in 0..d {
                ws.t[i] = 0.5 * (v0[i] + ws.v1[i]); // mean velocity
            }
            let e = &mut ws.energy1;
            matvec(&b.c_elements, d, d, &ws.t, &mut ws.r);
            e.viscous += h * dot(&ws.t[..d], &ws.r[..d]);
            matvec(&b.c_modal, d, d, &ws.t, &mut ws.r);
            e.modal += h * dot(&ws.t[..d], &ws.r[..d]);
            // The trapezoidal rule's work of the torque (mean of the step's two ends).
            let mean_torque = 0.5 * (self.torque + tau);
            e.engine_work += h * mean_torque * dot(&b.input[..d], &ws.t[..d]);
            for ((column, l0), l1) in b
                .ports
                .chunks_exact(d)
                .zip(&self.port_loads)
                .zip(&ws.port_loads1)
            {
                e.port_work += h * 0.5 * (l0 + l1) * dot(column, &ws.t[..d]);
            }
            for j in 0..p {
                let dm = h * dot(&b.nl[j * d..(j + 1) * d], &ws.t[..d]);
                let work = 0.5 * (self.g[j] + ws.g1[j]) * dm;
                match self.sources[j].0 {
                    SmoothSource::Road(_) => e.road_load += work,
                    SmoothSource::Coupling(c) => match self.assembly.couplings[c].law {
                        LawSpec::Clutch(_) => e.hysteresis += work,
                        _ => e.drag += work,
                    },
                }
            }
        }
        Ok(())
    }

    /// Makes the trial state of the last [`Simulator::advance`] the current one.
    #[inline(always)]
    fn commit(&mut self) {
        let ws = &mut self.ws;
        if !ws.solution.is_empty() {
            std::mem::swap(&mut self.predictor, &mut ws.solution);
            self.predicting = true;
        }
        std::mem::swap(&mut self.q, &mut ws.q1);
        std::mem::swap(&mut self.v, &mut ws.v1);
        std::mem::swap(&mut self.a, &mut ws.a1);
        std::mem::swap(&mut self.g, &mut ws.g1);
        self.energy = ws.energy1;
        self.torque = ws.torque1;
        std::mem::swap(&mut self.port_loads, &mut ws.port_loads1);
    }

    /// The earliest coupling leaving its state during the trial step (from the current state
    /// to the trial state), with the step fraction of the crossing and the new state.
    #[inline(always)]
    fn first_crossing(&mut self, h: f64) -> Option<(usize, f64, State)> {
        if self.guard_clears() {
            return None;
        }
        self.measured_ends += 1;
        let b = &self.bases[self.current];
        let d = b.dim;
        let p = self.ws.g1.len();
        let np = self.port_loads.len();
        let x = &mut self.ws.packed[..d + p + 2 + np];
        x[..d].copy_from_slice(&self.ws.q1[..d]);
        x[d..d + p].copy_from_slice(&self.ws.g1);
        x[d + p] = 1.0;
        x[d + p + 1] = self.ws.torque1;
        x[d + p + 2..].copy_from_slice(&self.ws.port_loads1);
        let rows = basis::padded_rows(self.switching.len());
        matvec(&b.switch_rows, rows, d + p + 2 + np, x, &mut self.ws.ends);
        let mut best: Option<(usize, f64, State)> = None;
        for (&ci, &d1) in self.switching.iter().zip(&self.ws.ends) {
            let (lo, hi) = b.bounds[ci];
            let upward = if d1 > hi {
                true
            } else if d1 < lo {
                false
            } else {
                continue;
            };
            let bound = if upward { hi } else { lo };
            let col = &b.measure[ci * d..(ci + 1) * d];
            let d0 = self.measure_at(b, ci, &self.q, &self.g);
            let r0 = h * dot(col, &self.v[..d]);
            let r1 = h * dot(col, &self.ws.v1[..d]);
            let s = crossing(d0 - bound, r0, d1 - bound, r1);
            if best.is_none_or(|(_, bs, _)| s < bs) {
                best = Some((ci, s, laws::neighbour(b.config.states[ci], upward)));
            }
        }
        if best.is_none() && b.guards_crossings() {
            if self.guard.wait > 0 {
                self.guard.wait -= 1;
            } else {
                self.reference_guard();
            }
        }
        best
    }

    /// Whether the crossing guard shows that every switching measure at the end of the trial
    /// step is inside its state's bounds (as [`Simulator::first_crossing`] would evaluate it).
    #[inline(always)]
    fn guard_clears(&mut self) -> bool {
        let guard = &self.guard;
        if !guard.valid {
            return false;
        }
        let d = self.bases[self.current].dim;
        let p = self.ws.g1.len();
        let np = self.port_loads.len();
        let len = d + p + 1 + np;
        let (weights, reference) = (&guard.weights[..len], &guard.reference[..len]);
        let mut total = weighted_distance(&weights[..d], &self.ws.q1[..d], &reference[..d])
            + weighted_distance(&weights[d..d + p], &self.ws.g1, &reference[d..d + p])
            + weights[d + p] * (self.ws.torque1 - reference[d + p]).abs();
        if np > 0 {
            total += weighted_distance(
                &weights[d + p + 1..],
                &self.ws.port_loads1,
                &reference[d + p + 1..],
            );
        }
        // The sum's own rounding (a relative (d + p + 2) epsilon, taken four times over).
        let guard = &mut self.guard;
        if total * (1.0 + rounding_factor(d + p)) < 1.0 {
            guard.cleared = true;
            return true;
        }
        guard.valid = false;
        if guard.cleared {
            guard.backoff = 0;
        } else {
            guard.back_off();
        }
        false
    }

    /// Makes the trial step's end (about to be committed, its measures in `ws.ends`) the
    /// crossing guard's reference.
    fn reference_guard(&mut self) {
        let b = &self.bases[self.current];
        let d = b.dim;
        let p = self.ws.g1.len();
        let np = self.port_loads.len();
        let rows = basis::padded_rows(self.switching.len());
        if rows == 0 {
            return;
        }
        // Each measure's rounding: at most (d + p + 2) epsilon times the sum of the magnitudes
        // of its terms (taken four times over; twice: for the measure here and the one the
        // guarded step would compute).
        let x = &mut self.ws.packed[..d + p + 2 + np];
        x.iter_mut().for_each(|v| *v = v.abs());
        let magnitudes = &mut self.ws.magnitudes[..rows];
        matvec(&b.switch_rows_abs, rows, d + p + 2 + np, x, magnitudes);
        let eps = rounding_factor(d + p + np);
        let guard = &mut self.guard;
        // The inverse margins (in place of the magnitudes; zero for padded rows and measures
        // without a bound on the near side).
        for (k, inverse) in magnitudes.iter_mut().enumerate() {
            let Some(&ci) = self.switching.get(k) else {
                *inverse = 0.0;
                continue;
            };
            let (lo, hi) = b.bounds[ci];
            let value = self.ws.ends[k];
            let (room, edge) = if value - lo < hi - value {
                (value - lo, lo)
            } else {
                (hi - value, hi)
            };
            let margin = room - eps * (2.0 * *inverse + value.abs() + edge.abs());
            *inverse = if edge.is_infinite() && room > 0.0 {
                0.0
            } else if margin > 0.0 && margin.is_finite() {
                1.0 / margin
            } else {
                // At its bound (or the measure is not a number): no reference (the guard
                // stays invalid), and one as useless as a reference that clears nothing.
                guard.back_off();
                return;
            };
        }
        // w_j = max_k |R_kj| / m_k over the columns of q, g, the torque and the port loads
        // (the constant's column is skipped).
        let weights = &mut guard.weights[..d + p + 1 + np];
        let column = |j: usize| &b.switch_rows_abs[j * rows..(j + 1) * rows];
        for (j, w) in weights[..d + p].iter_mut().enumerate() {
            *w = scaled_max(column(j), magnitudes);
        }
        for (j, w) in weights[d + p..].iter_mut().enumerate() {
            *w = scaled_max(column(d + p + 1 + j), magnitudes);
        }
        guard.reference[..d].copy_from_slice(&self.ws.q1[..d]);
        guard.reference[d..d + p].copy_from_slice(&self.ws.g1);
        guard.reference[d + p] = self.ws.torque1;
        guard.reference[d + p + 1..d + p + 1 + np].copy_from_slice(&self.ws.port_loads1);
        guard.valid = true;
        guard.cleared = false;
    }
}

/// `r += hh * sum_j column_j * load_j` over the ports' load columns (`d` values each).
#[inline(always)]
fn add_port_loads(columns: &[f64], loads: &[f64], hh: f64, r: &mut [f64]) {
    let d = r.len();
    for (column, &load) in columns.chunks_exact(d).zip(loads) {
        let scaled = hh * load;
        for (ri, c) in r.iter_mut().zip(column) {
            *ri += c * scaled;
        }
    }
}
