//! What happens at a crossing: a clutch damper held in its preload band, a mesh resting at its
//! flank, or a switch of configuration, its state projected onto the new basis without raising
//! the kinetic + strain energy; the energy such a projection leaves out.

use super::basis::{Coordinates, SmoothSource};
use super::dense::{dot, matvec};
use super::{HELD, Simulator, TransientError};
use crate::assembly::{Assembly, Coupling, LawSpec};
use crate::laws::{self, Configuration, State};

/// A clutch damper crossing zero deflection with the torque it must pass inside its preload
/// band is held there when its excursion into the other side would last less than this many
/// internal steps: an excursion the steps do not resolve (as a mode whose period is shorter than
/// ten steps), whose motion (at most `P h² 10² / (8 J_eff)` rad, 4e-5 rad for the example car's
/// clutch) and kinetic energy (`P² h² 10² / (8 J_eff)`, 1e-4 J) the hold takes out. Shorter
/// excursions would each cost a switch of configuration and come back at a slightly smaller
/// rate, many times before the damper comes to rest.
const HELD_EXCURSION_STEPS: f64 = 10.0;

/// A coupling's measure in motion ([`Simulator::measure_motion`]).
struct MeasureMotion {
    /// The measure's rate.
    rate: f64,
    /// Its acceleration.
    acceleration: f64,
    /// `v^T M^-1 v` in the solver's coordinates (the inverse of the effective inertia of the
    /// measure's motion; in modal coordinates, of the retained modes).
    flexibility: f64,
    /// The force of the coupling's linear piece (no smooth force) in its current state.
    force: f64,
}

/// How far inside its flank a resting mesh is placed, relative to half its gap
/// ([`Simulator::resting_contact`]): a contact force of 1e-6 k b/2, beyond the rounding of the
/// measure.
const RESTING_MARGIN: f64 = 1e-6;

/// Kinetic and strain energy (piecewise characteristics, preloads included) of a state in
/// full reduced coordinates.
pub(super) fn mechanical_energy(asm: &Assembly, x: &[f64], xd: &[f64]) -> (f64, f64) {
    let mut kinetic = 0.0;
    for &(i, j, m) in &asm.mass_reduced {
        kinetic += 0.5 * xd[i] * m * xd[j];
    }
    let strain = asm.couplings.iter().map(|c| coupling_potential(c, x)).sum();
    (kinetic, strain)
}

/// Strain energy of one coupling at the full reduced coordinates `x`.
fn coupling_potential(c: &Coupling, x: &[f64]) -> f64 {
    let deflection: f64 = c.reduced.iter().map(|&(r, a)| a * x[r]).sum();
    laws::potential(&c.law, deflection)
}

/// Kinetic plus strain energy of the state `before` (full coordinates and speeds) less that
/// of its projection `after` onto a basis, computed without the cancellation of the two
/// totals (the vehicle's kinetic energy is ten decades above what a switch moves): the kinetic
/// part is that of the difference (the projection is M-orthogonal: Pythagoras), the strain
/// part the sum of each coupling's change.
pub(super) fn projection_loss(
    asm: &Assembly,
    before: (&[f64], &[f64]),
    after: (&[f64], &[f64]),
) -> f64 {
    let ((x0, xd0), (x1, xd1)) = (before, after);
    let mut kinetic = 0.0;
    for &(i, j, m) in &asm.mass_reduced {
        kinetic += 0.5 * (xd0[i] - xd1[i]) * m * (xd0[j] - xd1[j]);
    }
    let strain: f64 = asm
        .couplings
        .iter()
        .map(|c| coupling_potential(c, x0) - coupling_potential(c, x1))
        .sum();
    kinetic + strain
}

/// The largest `l` in [0, 1] with `slope l + curv l^2 <= room` (`curv >= 0`, `room >= 0`).
pub(super) fn energy_limited_step(slope: f64, curv: f64, room: f64) -> f64 {
    if slope + curv <= room {
        return 1.0;
    }
    if curv <= 0.0 {
        return if slope > 0.0 {
            (room / slope).min(1.0)
        } else {
            1.0
        };
    }
    // Positive root of curv l^2 + slope l - room = 0 (room >= 0: one root >= 0).
    let disc = (slope * slope + 4.0 * curv * room).max(0.0);
    let root = if slope >= 0.0 {
        2.0 * room / (slope + disc.sqrt())
    } else {
        (-slope + disc.sqrt()) / (2.0 * curv)
    };
    root.clamp(0.0, 1.0)
}

impl Simulator {
    /// At a crossing of zero deflection by clutch damper `coupling` into `next` (its other
    /// side), the deflection of its holding spring under the reaction torque that holds it at
    /// zero, when it stops there: when the reaction
    /// (the torque the damper must pass for its deflection's acceleration to vanish) lies in
    /// the preload band and the excursion into the other side, where the preload pushes it
    /// back (at `|gamma_dot| / (J_eff^-1 |margin|)` each way), would be back within
    /// [`HELD_EXCURSION_STEPS`] steps of the length `dt` being taken. Otherwise `None`: the
    /// damper crosses.
    pub(super) fn holding_reaction(&self, coupling: usize, next: State, dt: f64) -> Option<f64> {
        let b = &self.bases[self.current];
        let (State::Clutch(from), State::Clutch(to)) = (b.config.states[coupling], next) else {
            return None;
        };
        let sides = (from.side, to.side);
        let across = matches!(
            sides,
            (laws::ClutchSide::Drive, laws::ClutchSide::Coast)
                | (laws::ClutchSide::Coast, laws::ClutchSide::Drive)
        );
        let law = &self.assembly.couplings[coupling].law;
        let LawSpec::Clutch(clutch) = law else {
            return None;
        };
        if !across || from.stage != 0 || to.stage != 0 {
            return None;
        }
        let m = self.measure_motion(coupling);
        let friction = self
            .sources
            .iter()
            .position(|(s, _)| *s == SmoothSource::Coupling(coupling))
            .map_or(0.0, |j| self.g[j]);
        // gamma'' = v^T M^-1 (f - v T): zero under the torque T = reaction.
        let reaction = m.force + friction + m.acceleration / m.flexibility;
        let (low, high) = laws::clutch_damper::preload_band(clutch);
        if !(low < reaction && reaction < high) {
            return None;
        }
        let margin = match to.side {
            laws::ClutchSide::Coast => reaction - low,
            _ => high - reaction,
        };
        let excursion = 2.0 * m.rate.abs() / (m.flexibility * margin);
        (excursion < HELD_EXCURSION_STEPS * dt)
            .then(|| reaction / laws::clutch_damper::held_stiffness(clutch))
    }

    /// The motion of coupling `coupling`'s measure in the current state, for the decisions at
    /// its crossing ([`Simulator::holding_reaction`], [`Simulator::resting_contact`]).
    fn measure_motion(&self, coupling: usize) -> MeasureMotion {
        let b = &self.bases[self.current];
        let d = b.dim;
        let col = &b.measure[coupling * d..(coupling + 1) * d];
        let (value, rate) = self.coupling_measure(coupling);
        let piece = laws::piece(
            &self.assembly.couplings[coupling].law,
            b.config.states[coupling],
        );
        MeasureMotion {
            rate,
            acceleration: dot(col, &self.a[..d]),
            flexibility: match b.coordinates {
                Coordinates::Modal { .. } => dot(col, col),
                Coordinates::Physical { .. } => b.measure_norm[coupling],
            },
            force: piece.stiffness * value + piece.offset + piece.damping * rate,
        }
    }

    /// Holds clutch damper `coupling` at zero deflection, its holding spring deflected by
    /// `target` ([`Simulator::holding_reaction`]): its deflection rate is taken out (it
    /// sticks: an M-orthogonal, momentum-keeping change of the velocities, whose kinetic energy
    /// goes to the hysteresis account), its deflection set to `target`, and the held
    /// configuration entered.
    pub(super) fn hold(&mut self, coupling: usize, target: f64) -> Result<(), TransientError> {
        // (A pseudo-modal held basis gives the deflection by its residual flexibility.)
        let physical = matches!(
            self.bases[self.current].coordinates,
            Coordinates::Physical { .. }
        );
        let position = physical.then_some(target);
        let loss = self.stop_measure(coupling, position);
        if self.track_energy {
            self.energy.hysteresis += loss;
        }
        self.switch(coupling, HELD, Some((target, 0.0)))
    }

    /// Takes coupling `coupling`'s measure rate out of the velocities by the M-orthogonal,
    /// momentum-keeping change (a plastic impact of that measure's motion) and, with
    /// `position`, sets the measure there by the same direction; returns the kinetic energy
    /// taken out.
    pub(super) fn stop_measure(&mut self, coupling: usize, position: Option<f64>) -> f64 {
        let (value, rate) = self.coupling_measure(coupling);
        let b = &self.bases[self.current];
        let d = b.dim;
        let col = &b.measure[coupling * d..(coupling + 1) * d];
        // u = M^-1 v in the solver's coordinates.
        let u = &mut self.ws.y[..d];
        match &b.coordinates {
            Coordinates::Physical { mass_inv, .. } => matvec(mass_inv, d, d, col, u),
            Coordinates::Modal { .. } => u.copy_from_slice(col),
        }
        let flexibility = dot(col, u);
        for (v, ui) in self.v[..d].iter_mut().zip(u.iter()) {
            *v -= ui * rate / flexibility;
        }
        if let Some(target) = position {
            for (q, ui) in self.q[..d].iter_mut().zip(u.iter()) {
                *q += ui * (target - value) / flexibility;
            }
        }
        0.5 * rate * rate / flexibility
    }

    /// At a backlash mesh's crossing from contact into its gap, the measure (just inside its
    /// flank) at which it stays in contact instead: when the flight it starts would be over
    /// within the step of length `dt` being taken (`2 |delta_dot| / |delta''|` under the gap's acceleration
    /// `delta'' = v^T M^-1 (f - v F) + (v^T M^-1 v) F`, pushing it back). A gear resting on a
    /// flank under a small steady torque bounces so, each flight shorter by the contact's
    /// restitution, without end (dozens of crossings in one step): the step does not resolve
    /// such flights, and the gear rests.
    pub(super) fn resting_contact(&self, coupling: usize, next: State, dt: f64) -> Option<f64> {
        let b = &self.bases[self.current];
        let now = b.config.states[coupling];
        let (State::Mesh(side), State::Mesh(laws::MeshState::Open)) = (now, next) else {
            return None;
        };
        let m = self.measure_motion(coupling);
        let open = m.acceleration + m.flexibility * m.force;
        let pushed_back = open * m.rate < 0.0;
        if !pushed_back {
            return None;
        }
        let flight = 2.0 * m.rate.abs() / open.abs();
        let (low, high) = b.bounds[coupling];
        // Just inside the flank (the crossing's partial step ends just past it).
        let inside = match side {
            laws::MeshState::Coast => high - RESTING_MARGIN * high.abs(),
            _ => low + RESTING_MARGIN * low.abs(),
        };
        (flight < dt).then_some(inside)
    }

    /// Changes one coupling's state, carrying the state to the new basis; the coupling's
    /// measure and rate are kept there (as far as the basis allows), or set to `target`.
    pub(super) fn switch(
        &mut self,
        coupling: usize,
        next: State,
        target: Option<(f64, f64)>,
    ) -> Result<(), TransientError> {
        self.switches += 1;
        let n = self.assembly.reduced_dim;
        let mut key = std::mem::replace(&mut self.key, Configuration { states: Vec::new() });
        key.states
            .clone_from(&self.bases[self.current].config.states);
        key.states[coupling] = next;
        let physical = matches!(
            self.bases[self.current].coordinates,
            Coordinates::Physical { .. }
        );
        if physical {
            self.enter(&key)?;
        } else {
            let mut x = std::mem::take(&mut self.ws.x);
            let mut xd = std::mem::take(&mut self.ws.xd);
            let mut x1 = std::mem::take(&mut self.ws.x_projected);
            let mut xd1 = std::mem::take(&mut self.ws.xd_projected);
            self.to_full(&self.q, &mut x, true);
            self.to_full(&self.v, &mut xd, false);
            let (before, rate_before) = target.unwrap_or_else(|| self.coupling_measure(coupling));
            self.enter(&key)?;
            self.set_full_state(&x[..n], &xd[..n]);
            // Energy the plain M-orthogonal projection leaves out (in the linear pieces of
            // the new configuration it is not negative: the retained modes are M- and
            // K-orthogonal, the dropped ones only carry energy away).
            self.to_full(&self.q, &mut x1, true);
            self.to_full(&self.v, &mut xd1, false);
            let projection_loss =
                projection_loss(&self.assembly, (&x[..n], &xd[..n]), (&x1[..n], &xd1[..n]));
            self.ws.x = x;
            self.ws.xd = xd;
            self.ws.x_projected = x1;
            self.ws.xd_projected = xd1;
            // A truncated basis does not represent the old state exactly: restore the
            // switching measure and its rate by the smallest change of the coordinates,
            // so that the crossing just located is not undone by the projection (zero
            // when every mode is retained). When the measure is poorly represented in
            // the new basis (a stiff local mode dropped, |col| small) that change is
            // large and, repeated at every switch of a chattering mesh, pumps energy in:
            // only the part of it that does not raise the kinetic + strain energy above
            // the state's before the switch is applied.
            let (after, rate_after) = self.coupling_measure(coupling);
            let b = &self.bases[self.current];
            let d = b.dim;
            let col = &b.measure[coupling * d..(coupling + 1) * d];
            let norm = dot(col, col);
            // A measure (almost) orthogonal to the basis cannot be restored (the basis
            // selection keeps the modes of every closed coupling, so this is a guard).
            if norm > 1e-6 * b.measure_norm[coupling] {
                let (fq, fv) = ((before - after) / norm, (rate_before - rate_after) / norm);
                // Energy along the correction: E(l) = E(0) + l slope + l^2 curv (identity
                // mass, diagonal stiffness w^2; exact while the couplings stay in the
                // pieces of the new configuration).
                let (mut slope, mut curv) = (0.0, 0.0);
                for i in 0..d {
                    let (dq, dv) = (fq * col[i], fv * col[i]);
                    let k = b.stiffness[i];
                    slope += self.v[i] * dv + k * self.q[i] * dq;
                    curv += 0.5 * (dv * dv + k * dq * dq);
                }
                let room = projection_loss.max(0.0);
                let scale = energy_limited_step(slope, curv, room);
                for i in 0..d {
                    self.q[i] += scale * fq * col[i];
                    self.v[i] += scale * fv * col[i];
                }
            }
        }
        self.key = key;
        self.recompute_acceleration();
        self.linearize_predictor();
        Ok(())
    }

    /// Evaluates the current configuration's smooth laws at the predictor's point again (after
    /// a switch that may change them: a clutch stage's friction), so that the predictor is the
    /// linearization of the laws in force.
    fn linearize_predictor(&mut self) {
        if !self.predicting {
            return;
        }
        let laws = &self.bases[self.current].smooth;
        let p = laws.len();
        let (point, rest) = self.predictor.split_at_mut(p);
        let (slopes, rest) = rest.split_at_mut(p);
        let forces = &mut rest[..p];
        for (j, law) in laws.iter().enumerate() {
            (forces[j], slopes[j]) = law.eval(point[j]);
        }
    }
}
