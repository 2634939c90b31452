//! The simulator's dynamic state, written in the one state format ([`crate::snapshot`]): the
//! dimensions (to reject a state of another model), the step count, the time of shortened
//! steps, the held torque, the ports' loads, the switch count, the configuration (one tag byte and one stage
//! byte per coupling), the basis coordinates, velocities, accelerations and smooth forces, the
//! energy accumulators and the Newton predictor of the next step (empty, or the linearization
//! of the smooth forces `[w_a; g'(w_a); g(w_a)]` and the rates of the last three steps).

use super::TransientError;
use crate::laws::{ClutchSide, ClutchState, MeshState, State};
use crate::snapshot::{Kind, Reader, SnapshotError, Writer};

/// A copy of a [`super::Simulator`]'s dynamic state (the cached bases are not part of it: they
/// are rebuilt identically from the configuration).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SimulatorState {
    pub(super) reduced_dim: u32,
    pub(super) couplings: u32,
    pub(super) initialized: bool,
    pub(super) steps: u64,
    /// The time of shortened steps.
    pub(super) partial_time: f64,
    pub(super) torque: f64,
    pub(super) port_loads: Vec<f64>,
    pub(super) switches: u64,
    pub(super) configuration: Vec<State>,
    pub(super) q: Vec<f64>,
    pub(super) v: Vec<f64>,
    pub(super) a: Vec<f64>,
    pub(super) g: Vec<f64>,
    pub(super) predictor: Vec<f64>,
    pub(super) energy: [f64; 7],
}

fn state_tag(s: State) -> (u8, u8) {
    match s {
        State::Fixed => (0, 0),
        State::Clutch(ClutchState {
            side: ClutchSide::Drive,
            stage,
        }) => (1, stage as u8),
        State::Clutch(ClutchState {
            side: ClutchSide::Coast,
            stage,
        }) => (2, stage as u8),
        State::Mesh(MeshState::Drive) => (3, 0),
        State::Mesh(MeshState::Open) => (4, 0),
        State::Mesh(MeshState::Coast) => (5, 0),
        State::Clutch(ClutchState {
            side: ClutchSide::Held,
            ..
        }) => (6, 0),
    }
}

fn tag_state(tag: u8, stage: u8) -> Option<State> {
    let stage = usize::from(stage);
    Some(match tag {
        0 => State::Fixed,
        1 => State::Clutch(ClutchState {
            side: ClutchSide::Drive,
            stage,
        }),
        2 => State::Clutch(ClutchState {
            side: ClutchSide::Coast,
            stage,
        }),
        3 => State::Mesh(MeshState::Drive),
        4 => State::Mesh(MeshState::Open),
        5 => State::Mesh(MeshState::Coast),
        6 => State::Clutch(ClutchState {
            side: ClutchSide::Held,
            stage: 0,
        }),
        _ => return None,
    })
}

impl SimulatorState {
    /// Writes the state's fields into a payload (alone, or inside an FMU's state).
    pub fn write(&self, w: &mut Writer) {
        w.u32(self.reduced_dim);
        w.u32(self.couplings);
        w.flag(self.initialized);
        w.u64(self.steps);
        w.f64(self.partial_time);
        w.f64(self.torque);
        w.f64s(&self.port_loads);
        w.u64(self.switches);
        w.u32(self.configuration.len() as u32);
        for s in &self.configuration {
            let (tag, stage) = state_tag(*s);
            w.u8(tag);
            w.u8(stage);
        }
        for v in [&self.q, &self.v, &self.a, &self.g] {
            w.f64s(v);
        }
        for x in self.energy {
            w.f64(x);
        }
        w.f64s(&self.predictor);
    }

    /// Reads the fields [`SimulatorState::write`] wrote.
    pub fn read(r: &mut Reader) -> Result<SimulatorState, SnapshotError> {
        let bad = |m: &str| SnapshotError(m.to_string());
        let reduced_dim = r.u32()?;
        let couplings = r.u32()?;
        let initialized = r.flag()?;
        let steps = r.u64()?;
        let partial_time = r.f64()?;
        let torque = r.f64()?;
        let port_loads = r.f64s()?;
        let switches = r.u64()?;
        let nc = r.u32()? as usize;
        if nc != couplings as usize {
            return Err(bad("the configuration length does not match"));
        }
        let mut configuration = Vec::with_capacity(nc);
        for _ in 0..nc {
            let (tag, stage) = (r.u8()?, r.u8()?);
            configuration.push(tag_state(tag, stage).ok_or_else(|| bad("unknown state tag"))?);
        }
        let (q, v, a, g) = (r.f64s()?, r.f64s()?, r.f64s()?, r.f64s()?);
        let mut energy = [0.0; 7];
        for e in &mut energy {
            *e = r.f64()?;
        }
        let predictor = r.f64s()?;
        Ok(SimulatorState {
            reduced_dim,
            couplings,
            initialized,
            steps,
            partial_time,
            torque,
            port_loads,
            switches,
            configuration,
            q,
            v,
            a,
            g,
            predictor,
            energy,
        })
    }

    /// The state as a buffer of its own.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Writer::new();
        self.write(&mut w);
        w.seal(Kind::Simulator)
    }

    /// Reads a buffer written by [`SimulatorState::to_bytes`], rejecting one with another
    /// magic, version, kind, length or checksum.
    pub fn from_bytes(bytes: &[u8]) -> Result<SimulatorState, TransientError> {
        let (kind, mut r) = Reader::open(bytes)?;
        kind.expect(Kind::Simulator)?;
        let state = SimulatorState::read(&mut r)?;
        r.finish()?;
        Ok(state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn states_round_trip_and_damage_is_refused() {
        let s = SimulatorState {
            reduced_dim: 3,
            couplings: 1,
            initialized: true,
            steps: 7,
            partial_time: 2.5e-5,
            torque: 12.5,
            port_loads: vec![-40.0, -41.5],
            switches: 2,
            configuration: vec![State::Mesh(MeshState::Open)],
            q: vec![1.0, 2.0],
            v: vec![0.5, -0.5],
            a: vec![0.0, 1.0],
            g: vec![3.0],
            predictor: vec![0.25, 4.0],
            energy: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0],
        };
        let b = s.to_bytes();
        assert_eq!(SimulatorState::from_bytes(&b).unwrap(), s);
        let mut c = b.clone();
        c[30] ^= 1;
        let e = SimulatorState::from_bytes(&c).unwrap_err().to_string();
        assert!(e.contains("checksum"), "{e}");
    }
}
