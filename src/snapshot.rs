//! The one byte format of every saved state: a simulator's ([`crate::transient::SimulatorState`])
//! and an FMU instance's ([`crate::fmi::unit::SlaveState`], which carries its unit's state,
//! the driveline's simulator state among it, in the same payload).
//!
//! Layout (little endian): magic `b"DLSTATE\0"`, format [`VERSION`] `u32`, kind `u8` (what
//! wrote it: [`Kind`]), payload length `u64`, payload, FNV-1a 64-bit checksum of everything
//! before it. The payload is written by a [`Writer`] and read back in the same order by a
//! [`Reader`], which refuses to read past its end.

use std::fmt;

const MAGIC: &[u8; 8] = b"DLSTATE\0";

/// The format version written and read.
pub const VERSION: u32 = 2;

/// Bytes before the payload: magic, version, kind, payload length.
const HEADER: usize = 8 + 4 + 1 + 8;

/// What wrote a state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A [`crate::transient::Simulator`] alone.
    Simulator,
    /// An instance of the driveline FMU.
    DrivelineFmu,
    /// An instance of the engine FMU.
    EngineFmu,
    /// An instance of the vehicle FMU.
    VehicleFmu,
}

impl Kind {
    fn byte(self) -> u8 {
        match self {
            Kind::Simulator => 0,
            Kind::DrivelineFmu => 1,
            Kind::EngineFmu => 2,
            Kind::VehicleFmu => 3,
        }
    }

    fn from_byte(b: u8) -> Option<Kind> {
        Some(match b {
            0 => Kind::Simulator,
            1 => Kind::DrivelineFmu,
            2 => Kind::EngineFmu,
            3 => Kind::VehicleFmu,
            _ => return None,
        })
    }

    /// Succeeds when a state of this kind is one of `expected`, else names both.
    pub fn expect(self, expected: Kind) -> Result<(), SnapshotError> {
        if self == expected {
            Ok(())
        } else {
            Err(SnapshotError(format!(
                "the state is of {}, not of {}",
                self.describe(),
                expected.describe()
            )))
        }
    }

    /// What a user calls a state of this kind.
    pub fn describe(self) -> &'static str {
        match self {
            Kind::Simulator => "a simulator",
            Kind::DrivelineFmu => "a driveline FMU",
            Kind::EngineFmu => "an engine FMU",
            Kind::VehicleFmu => "a vehicle FMU",
        }
    }
}

/// A state buffer that is damaged, foreign or of another kind, with the reason.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SnapshotError(pub String);

impl fmt::Display for SnapshotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SnapshotError {}

fn bad(message: &str) -> SnapshotError {
    SnapshotError(message.to_string())
}

/// FNV-1a 64-bit hash from `seed`: the checksum of states and the basis of the FMU's token.
pub fn fnv1a64(data: &[u8], seed: u64) -> u64 {
    data.iter().fold(seed, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The checksum that ends a state: FNV-1a 64 from its offset basis over everything before it.
pub fn checksum(data: &[u8]) -> u64 {
    fnv1a64(data, 0xcbf2_9ce4_8422_2325)
}

/// Writes a payload field by field.
#[derive(Debug, Default)]
pub struct Writer {
    bytes: Vec<u8>,
}

impl Writer {
    /// An empty payload.
    pub fn new() -> Writer {
        Writer::default()
    }
    /// One byte.
    pub fn u8(&mut self, x: u8) {
        self.bytes.push(x);
    }
    /// A flag, as the byte 0 or 1.
    pub fn flag(&mut self, x: bool) {
        self.bytes.push(u8::from(x));
    }
    /// A little-endian u32.
    pub fn u32(&mut self, x: u32) {
        self.bytes.extend_from_slice(&x.to_le_bytes());
    }
    /// A little-endian u64.
    pub fn u64(&mut self, x: u64) {
        self.bytes.extend_from_slice(&x.to_le_bytes());
    }
    /// An f64 by its bits.
    pub fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }
    /// A length-prefixed vector of f64.
    pub fn f64s(&mut self, x: &[f64]) {
        self.u64(x.len() as u64);
        for &v in x {
            self.f64(v);
        }
    }
    /// Raw bytes (a part written by another [`Writer`], read back with [`Reader::rest`]).
    pub fn raw(&mut self, x: &[u8]) {
        self.bytes.extend_from_slice(x);
    }
    /// The payload written so far (to nest it in another state).
    pub fn into_payload(self) -> Vec<u8> {
        self.bytes
    }
    /// The framed, checksummed state of `kind` around the payload.
    pub fn seal(self, kind: Kind) -> Vec<u8> {
        let mut out = Vec::with_capacity(HEADER + self.bytes.len() + 8);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.push(kind.byte());
        out.extend_from_slice(&(self.bytes.len() as u64).to_le_bytes());
        out.extend_from_slice(&self.bytes);
        let sum = checksum(&out);
        out.extend_from_slice(&sum.to_le_bytes());
        out
    }
}

/// Reads the fields of a payload in order, refusing to read past its end.
#[derive(Debug)]
pub struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    /// A reader of a payload (or of a part of one) from its start.
    pub fn new(bytes: &'a [u8]) -> Reader<'a> {
        Reader { bytes, at: 0 }
    }

    /// Checks a framed state (magic, version, kind, length, checksum) and returns its kind and
    /// a reader of its payload.
    pub fn open(bytes: &'a [u8]) -> Result<(Kind, Reader<'a>), SnapshotError> {
        if bytes.len() < HEADER + 8 || &bytes[..8] != MAGIC {
            return Err(bad("not a Driveline state (magic bytes differ)"));
        }
        let (body, sum) = bytes.split_at(bytes.len() - 8);
        if checksum(body) != u64::from_le_bytes(sum.try_into().expect("8 bytes")) {
            return Err(bad("checksum mismatch (corrupted buffer)"));
        }
        let mut header = Reader::new(&body[8..HEADER]);
        let version = header.u32()?;
        if version != VERSION {
            return Err(SnapshotError(format!(
                "state format version {version}, this build reads version {VERSION}"
            )));
        }
        let kind = Kind::from_byte(header.u8()?).ok_or_else(|| bad("unknown state kind"))?;
        if header.u64()? != (body.len() - HEADER) as u64 {
            return Err(bad("the payload length does not match the buffer"));
        }
        Ok((kind, Reader::new(&body[HEADER..])))
    }

    /// The next `n` bytes.
    pub fn take(&mut self, n: usize) -> Result<&'a [u8], SnapshotError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| bad("truncated buffer"))?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    /// One byte.
    pub fn u8(&mut self) -> Result<u8, SnapshotError> {
        Ok(self.take(1)?[0])
    }
    /// A flag written by [`Writer::flag`] (any byte but 0 or 1 is refused).
    pub fn flag(&mut self) -> Result<bool, SnapshotError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(bad("a flag is neither 0 nor 1")),
        }
    }
    /// A little-endian u32.
    pub fn u32(&mut self) -> Result<u32, SnapshotError> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    /// A little-endian u64.
    pub fn u64(&mut self) -> Result<u64, SnapshotError> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    /// An f64 by its bits.
    pub fn f64(&mut self) -> Result<f64, SnapshotError> {
        Ok(f64::from_bits(self.u64()?))
    }
    /// A vector written by [`Writer::f64s`].
    pub fn f64s(&mut self) -> Result<Vec<f64>, SnapshotError> {
        let n = self.u64()?;
        if n > ((self.bytes.len() - self.at) / 8) as u64 {
            return Err(bad("a vector length exceeds the buffer"));
        }
        (0..n).map(|_| self.f64()).collect()
    }
    /// The bytes not read yet (a nested part), leaving the reader at the end.
    pub fn rest(&mut self) -> &'a [u8] {
        let s = &self.bytes[self.at..];
        self.at = self.bytes.len();
        s
    }
    /// Succeeds when everything was read.
    pub fn finish(&self) -> Result<(), SnapshotError> {
        if self.at == self.bytes.len() {
            Ok(())
        } else {
            Err(bad("trailing bytes"))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<u8> {
        let mut w = Writer::new();
        w.u8(7);
        w.flag(true);
        w.u32(3);
        w.u64(1 << 40);
        w.f64(-2.5);
        w.f64s(&[1.0, f64::NAN]);
        w.raw(&[9, 9]);
        w.seal(Kind::DrivelineFmu)
    }

    #[test]
    fn a_state_reads_back_its_fields_and_refuses_damage() {
        let b = sample();
        let (kind, mut r) = Reader::open(&b).unwrap();
        assert_eq!(kind, Kind::DrivelineFmu);
        assert_eq!(r.u8().unwrap(), 7);
        assert!(r.flag().unwrap());
        assert_eq!(r.u32().unwrap(), 3);
        assert_eq!(r.u64().unwrap(), 1 << 40);
        assert_eq!(r.f64().unwrap(), -2.5);
        let v = r.f64s().unwrap();
        assert_eq!((v.len(), v[0], v[1].is_nan()), (2, 1.0, true));
        assert_eq!(r.rest(), &[9, 9]);
        r.finish().unwrap();
        // Every flipped bit is caught (magic, version, kind, length, payload, checksum).
        for i in 0..b.len() {
            let mut c = b.clone();
            c[i] ^= 0x10;
            let opened = Reader::open(&c).and_then(|(k, _)| k.expect(Kind::DrivelineFmu));
            assert!(opened.is_err(), "flip at {i}");
        }
        assert!(Reader::open(&b[..b.len() - 1]).is_err());
        let e = kind.expect(Kind::EngineFmu).unwrap_err().to_string();
        assert!(
            e.contains("of a driveline FMU, not of an engine FMU"),
            "{e}"
        );
    }

    #[test]
    fn a_reader_refuses_to_read_past_the_payload() {
        let mut w = Writer::new();
        w.u64(u64::MAX); // a vector length far beyond the payload
        w.u8(2);
        let b = w.seal(Kind::Simulator);
        let mut r = Reader::open(&b).unwrap().1;
        assert!(r.f64s().is_err());
        let mut r = Reader::open(&b).unwrap().1;
        r.u64().unwrap();
        assert!(r.flag().is_err(), "2 is not a flag");
        assert!(r.u32().is_err(), "truncated");
        let r = Reader::open(&b).unwrap().1;
        assert!(r.finish().is_err(), "trailing bytes");
    }
}
