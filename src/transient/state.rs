//! The simulator's dynamic state and its versioned byte format.
//!
//! Layout (little endian): magic `b"DLSS"`, format version `u32`, payload length `u64`, payload,
//! FNV-1a 64-bit checksum of everything before it. The payload holds the dimensions (to reject
//! a state of another model), the step count, held torque, switch count, configuration (one
//! tag byte and one stage byte per coupling), the basis coordinates, velocities, accelerations,
//! smooth forces, the energy accumulators and (from version 2) the Newton predictor of the next
//! step: empty, or (version 4) the linearization of the smooth forces `[w_a; g'(w_a); g(w_a)]`
//! and the rates of the last three steps `[w_k; w_k-1; w_k-2]`, (version 3) the linearization
//! alone, (version 2) the last rates and slopes `[w; g']`, which the simulator linearizes at
//! `w` on restore, and (from version 5) the time of shortened steps. Version 1 buffers are read
//! with an empty predictor, versions before 5 with no shortened steps.

use super::TransientError;
use crate::laws::{ClutchSide, ClutchState, MeshState, State};

const MAGIC: &[u8; 4] = b"DLSS";
const VERSION: u32 = 5;

/// A copy of a [`super::Simulator`]'s dynamic state (the cached bases are not part of it: they
/// are rebuilt identically from the configuration).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SimulatorState {
    pub(super) reduced_dim: u32,
    pub(super) couplings: u32,
    pub(super) initialized: bool,
    pub(super) steps: u64,
    /// The time of shortened steps (from version 5; 0 before).
    pub(super) partial_time: f64,
    pub(super) torque: f64,
    pub(super) switches: u64,
    pub(super) configuration: Vec<State>,
    pub(super) q: Vec<f64>,
    pub(super) v: Vec<f64>,
    pub(super) a: Vec<f64>,
    pub(super) g: Vec<f64>,
    pub(super) predictor: Vec<f64>,
    pub(super) energy: [f64; 6],
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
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

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], TransientError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| TransientError::State("the buffer is truncated".into()))?;
        let out = &self.bytes[self.at..end];
        self.at = end;
        Ok(out)
    }
    fn u8(&mut self) -> Result<u8, TransientError> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, TransientError> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    fn u64(&mut self) -> Result<u64, TransientError> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn f64(&mut self) -> Result<f64, TransientError> {
        Ok(f64::from_bits(self.u64()?))
    }
    fn vec(&mut self) -> Result<Vec<f64>, TransientError> {
        let n = self.u32()? as usize;
        if n > self.bytes.len() / 8 {
            return Err(TransientError::State(
                "a vector length is out of range".into(),
            ));
        }
        (0..n).map(|_| self.f64()).collect()
    }
}

impl SimulatorState {
    /// Serializes the state in the versioned format.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut p = Vec::new();
        p.extend_from_slice(&self.reduced_dim.to_le_bytes());
        p.extend_from_slice(&self.couplings.to_le_bytes());
        p.push(u8::from(self.initialized));
        p.extend_from_slice(&self.steps.to_le_bytes());
        p.extend_from_slice(&self.torque.to_bits().to_le_bytes());
        p.extend_from_slice(&self.switches.to_le_bytes());
        p.extend_from_slice(&(self.configuration.len() as u32).to_le_bytes());
        for s in &self.configuration {
            let (t, st) = state_tag(*s);
            p.push(t);
            p.push(st);
        }
        let put_vec = |p: &mut Vec<u8>, v: &[f64]| {
            p.extend_from_slice(&(v.len() as u32).to_le_bytes());
            for x in v {
                p.extend_from_slice(&x.to_bits().to_le_bytes());
            }
        };
        for v in [&self.q, &self.v, &self.a, &self.g] {
            put_vec(&mut p, v);
        }
        for x in self.energy {
            p.extend_from_slice(&x.to_bits().to_le_bytes());
        }
        put_vec(&mut p, &self.predictor);
        p.extend_from_slice(&self.partial_time.to_bits().to_le_bytes());
        let mut out = Vec::with_capacity(p.len() + 24);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(&(p.len() as u64).to_le_bytes());
        out.extend_from_slice(&p);
        let sum = fnv1a(&out);
        out.extend_from_slice(&sum.to_le_bytes());
        out
    }

    /// Reads a state written by [`SimulatorState::to_bytes`], rejecting a buffer with another
    /// magic, version, length or checksum.
    pub fn from_bytes(bytes: &[u8]) -> Result<SimulatorState, TransientError> {
        let bad = |m: &str| TransientError::State(m.to_string());
        if bytes.len() < 24 || &bytes[..4] != MAGIC {
            return Err(bad("not a Driveline simulator state (bad magic)"));
        }
        let version = u32::from_le_bytes(bytes[4..8].try_into().expect("4 bytes"));
        if !(1..=VERSION).contains(&version) {
            return Err(TransientError::State(format!(
                "state format version {version}, this build reads versions 1 to {VERSION}"
            )));
        }
        let len = u64::from_le_bytes(bytes[8..16].try_into().expect("8 bytes"));
        if len != (bytes.len() - 24) as u64 {
            return Err(bad("the payload length does not match the buffer"));
        }
        let body = &bytes[..bytes.len() - 8];
        let sum = u64::from_le_bytes(bytes[bytes.len() - 8..].try_into().expect("8 bytes"));
        if fnv1a(body) != sum {
            return Err(bad("checksum mismatch (corrupted buffer)"));
        }
        let mut r = Reader {
            bytes: &body[16..],
            at: 0,
        };
        let reduced_dim = r.u32()?;
        let couplings = r.u32()?;
        let initialized = r.u8()? != 0;
        let steps = r.u64()?;
        let torque = r.f64()?;
        let switches = r.u64()?;
        let nc = r.u32()? as usize;
        if nc != couplings as usize {
            return Err(bad("the configuration length does not match"));
        }
        let mut configuration = Vec::with_capacity(nc);
        for _ in 0..nc {
            let (t, st) = (r.u8()?, r.u8()?);
            configuration.push(tag_state(t, st).ok_or_else(|| bad("unknown state tag"))?);
        }
        let (q, v, a, g) = (r.vec()?, r.vec()?, r.vec()?, r.vec()?);
        let mut energy = [0.0; 6];
        for e in &mut energy {
            *e = r.f64()?;
        }
        let predictor = if version >= 2 { r.vec()? } else { Vec::new() };
        let partial_time = if version >= 5 { r.f64()? } else { 0.0 };
        if r.at != r.bytes.len() {
            return Err(bad("trailing bytes in the payload"));
        }
        Ok(SimulatorState {
            reduced_dim,
            couplings,
            initialized,
            steps,
            partial_time,
            torque,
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
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(predictor: Vec<f64>, partial_time: f64) -> SimulatorState {
        SimulatorState {
            reduced_dim: 3,
            couplings: 1,
            initialized: true,
            steps: 7,
            partial_time,
            torque: 12.5,
            switches: 2,
            configuration: vec![State::Mesh(MeshState::Open)],
            q: vec![1.0, 2.0],
            v: vec![0.5, -0.5],
            a: vec![0.0, 1.0],
            g: vec![3.0],
            predictor,
            energy: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
        }
    }

    /// A buffer of an older `version` around `payload`.
    fn framed(version: u32, payload: &[u8]) -> Vec<u8> {
        let mut b = Vec::new();
        b.extend_from_slice(MAGIC);
        b.extend_from_slice(&version.to_le_bytes());
        b.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        b.extend_from_slice(payload);
        let sum = fnv1a(&b);
        b.extend_from_slice(&sum.to_le_bytes());
        b
    }

    #[test]
    fn states_round_trip_and_older_versions_read_with_their_defaults() {
        let s = sample(vec![0.25, 4.0], 2.5e-5);
        assert_eq!(SimulatorState::from_bytes(&s.to_bytes()).unwrap(), s);
        // Version 4: the same payload without the partial time (read as 0).
        let v5 = sample(vec![0.25, 4.0], 0.0).to_bytes();
        let v4 = framed(4, &v5[16..v5.len() - 8 - 8]);
        assert_eq!(
            SimulatorState::from_bytes(&v4).unwrap(),
            sample(vec![0.25, 4.0], 0.0)
        );
        // Version 1: without the predictor vector either (read as empty).
        let v5 = sample(Vec::new(), 0.0).to_bytes();
        let v1 = framed(1, &v5[16..v5.len() - 8 - 8 - 4]);
        assert_eq!(
            SimulatorState::from_bytes(&v1).unwrap(),
            sample(Vec::new(), 0.0)
        );
    }
}
