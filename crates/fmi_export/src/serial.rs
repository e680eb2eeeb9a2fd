//! An explicit, versioned, little-endian byte format for saved FMU states.
//!
//! A blob starts with a magic number, the format version, the model identifier, the GUID and the
//! blob's total length, and ends with the SHA-256 of everything before it. So a blob from another
//! model, build or format version, a truncated one and a bit-flipped one are each refused with a
//! message naming the problem instead of being misread.

use sha2::{Digest, Sha256};

/// Appends fields to a blob.
#[derive(Debug, Default)]
pub struct StateWriter {
    bytes: Vec<u8>,
    /// Where the total length goes (patched by [`StateWriter::finish`]).
    length_at: usize,
}

/// Reads fields back, failing with the offset of the first short read.
#[derive(Debug)]
pub struct StateReader<'a> {
    bytes: &'a [u8],
    at: usize,
}

const MAGIC: &[u8; 8] = b"EXOFMI2S";
/// 2: total length after the GUID and a SHA-256 trailer (version 1 had neither).
const FORMAT_VERSION: u32 = 2;
/// Bytes of the SHA-256 trailer.
const DIGEST_BYTES: usize = 32;

impl StateWriter {
    /// A blob with the header for `model_identifier` and `guid`.
    pub fn new(model_identifier: &str, guid: &str) -> Self {
        let mut w = Self {
            bytes: Vec::with_capacity(1024),
            length_at: 0,
        };
        w.bytes.extend_from_slice(MAGIC);
        w.u32(FORMAT_VERSION);
        w.str(model_identifier);
        w.str(guid);
        w.length_at = w.bytes.len();
        w.u64(0);
        w
    }

    /// A little-endian u16.
    pub fn u16(&mut self, v: u16) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    /// A little-endian u32.
    pub fn u32(&mut self, v: u32) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    /// A little-endian u64.
    pub fn u64(&mut self, v: u64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    /// A little-endian i64.
    pub fn i64(&mut self, v: i64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    /// An IEEE-754 double, bit for bit.
    pub fn f64(&mut self, v: f64) {
        self.bytes.extend_from_slice(&v.to_bits().to_le_bytes());
    }

    /// Several doubles.
    pub fn f64s(&mut self, v: &[f64]) {
        for x in v {
            self.f64(*x);
        }
    }

    /// A bool as one byte.
    pub fn bool(&mut self, v: bool) {
        self.bytes.push(u8::from(v));
    }

    /// A length-prefixed UTF-8 string.
    pub fn str(&mut self, v: &str) {
        self.u32(v.len() as u32);
        self.bytes.extend_from_slice(v.as_bytes());
    }

    /// The finished blob: the total length patched in, the SHA-256 trailer appended.
    pub fn finish(mut self) -> Vec<u8> {
        let total = (self.bytes.len() + DIGEST_BYTES) as u64;
        self.bytes[self.length_at..self.length_at + 8].copy_from_slice(&total.to_le_bytes());
        let digest = Sha256::digest(&self.bytes);
        self.bytes.extend_from_slice(&digest);
        self.bytes
    }
}

impl<'a> StateReader<'a> {
    /// Checks the header against `model_identifier` and `guid`, then the length and the
    /// SHA-256 trailer; the fields are read from what lies between header and trailer.
    pub fn new(bytes: &'a [u8], model_identifier: &str, guid: &str) -> Result<Self, String> {
        let mut r = Self { bytes, at: 0 };
        if r.take(MAGIC.len())? != MAGIC {
            return Err("not a serialized state of this FMU (bad magic number)".into());
        }
        let version = r.u32()?;
        if version != FORMAT_VERSION {
            return Err(format!(
                "state format version {version}, this FMU reads version {FORMAT_VERSION}"
            ));
        }
        let model = r.str()?;
        if model != model_identifier {
            return Err(format!(
                "state of model `{model}`, this is `{model_identifier}`"
            ));
        }
        let their_guid = r.str()?;
        if their_guid != guid {
            return Err(format!("state of build {their_guid}, this build is {guid}"));
        }
        let declared = r.u64()?;
        let actual = bytes.len() as u64;
        if declared != actual {
            return Err(if declared > actual {
                format!("serialized state truncated: {actual} bytes, its header says {declared}")
            } else {
                format!(
                    "serialized state has {} trailing bytes after its {declared} bytes",
                    actual - declared
                )
            });
        }
        let Some(payload_end) = bytes.len().checked_sub(DIGEST_BYTES).filter(|&e| e >= r.at) else {
            return Err(format!(
                "serialized state truncated: {actual} bytes leave no room for its checksum"
            ));
        };
        let (payload, digest) = bytes.split_at(payload_end);
        if Sha256::digest(payload).as_slice() != digest {
            return Err(
                "serialized state corrupted: its SHA-256 checksum does not match its content"
                    .into(),
            );
        }
        r.bytes = payload;
        Ok(r)
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| {
                format!(
                    "serialized state truncated: needs {n} bytes at offset {}, has {}",
                    self.at,
                    self.bytes.len()
                )
            })?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let mut out = [0u8; N];
        out.copy_from_slice(self.take(N)?);
        Ok(out)
    }

    /// A little-endian u16.
    pub fn u16(&mut self) -> Result<u16, String> {
        Ok(u16::from_le_bytes(self.array()?))
    }

    /// A little-endian u32.
    pub fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.array()?))
    }

    /// A little-endian u64.
    pub fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.array()?))
    }

    /// A little-endian i64.
    pub fn i64(&mut self) -> Result<i64, String> {
        Ok(i64::from_le_bytes(self.array()?))
    }

    /// A double, bit for bit.
    pub fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_bits(self.u64()?))
    }

    /// Several doubles into `out`.
    pub fn f64s(&mut self, out: &mut [f64]) -> Result<(), String> {
        for x in out {
            *x = self.f64()?;
        }
        Ok(())
    }

    /// A bool.
    pub fn bool(&mut self) -> Result<bool, String> {
        match self.take(1)?[0] {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(format!(
                "serialized state: byte {b} at offset {} is not a bool",
                self.at - 1
            )),
        }
    }

    /// A length-prefixed string.
    pub fn str(&mut self) -> Result<String, String> {
        let n = self.u32()? as usize;
        let bytes = self.take(n)?;
        String::from_utf8(bytes.to_vec())
            .map_err(|_| "serialized state: invalid UTF-8 string".into())
    }

    /// Fails unless every byte was read.
    pub fn finish(self) -> Result<(), String> {
        if self.at == self.bytes.len() {
            Ok(())
        } else {
            Err(format!(
                "serialized state has {} unread bytes before its checksum",
                self.bytes.len() - self.at
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_round_trip_bit_exactly() {
        let mut w = StateWriter::new("m", "{g}");
        w.f64(-0.0);
        w.f64(f64::from_bits(0x7ff8_0000_0000_0001));
        w.u64(u64::MAX);
        w.bool(true);
        w.str("π");
        let blob = w.finish();
        let mut r = StateReader::new(&blob, "m", "{g}").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(r.f64().map(f64::to_bits), Ok((-0.0f64).to_bits()));
        assert_eq!(r.f64().map(f64::to_bits), Ok(0x7ff8_0000_0000_0001));
        assert_eq!(r.u64(), Ok(u64::MAX));
        assert_eq!(r.bool(), Ok(true));
        assert_eq!(r.str().as_deref(), Ok("π"));
        assert_eq!(r.finish(), Ok(()));
    }

    #[test]
    fn foreign_or_damaged_blobs_are_refused_with_a_reason() {
        let blob = StateWriter::new("m", "{g}").finish();
        assert!(StateReader::new(&blob, "other", "{g}")
            .unwrap_err()
            .contains("model `m`"));
        assert!(StateReader::new(&blob, "m", "{h}")
            .unwrap_err()
            .contains("build"));
        assert!(StateReader::new(&blob[..5], "m", "{g}")
            .unwrap_err()
            .contains("truncated"));
        assert!(StateReader::new(&blob[..blob.len() - 1], "m", "{g}")
            .unwrap_err()
            .contains("truncated"));
        let mut longer = blob.clone();
        longer.push(0);
        assert!(StateReader::new(&longer, "m", "{g}")
            .unwrap_err()
            .contains("1 trailing bytes"));
        let mut w = StateWriter::new("m", "{g}");
        w.f64(1.0);
        let good = w.finish();
        // Every single bit flip after the header is caught (the header's own fields say more).
        let header = good.len() - DIGEST_BYTES - 8;
        for bit in header * 8..good.len() * 8 {
            let mut flipped = good.clone();
            flipped[bit / 8] ^= 1 << (bit % 8);
            let e = StateReader::new(&flipped, "m", "{g}").unwrap_err();
            assert!(e.contains("corrupted"), "bit {bit}: {e}");
        }
        for bit in 0..header * 8 {
            let mut flipped = good.clone();
            flipped[bit / 8] ^= 1 << (bit % 8);
            assert!(StateReader::new(&flipped, "m", "{g}").is_err(), "bit {bit}");
        }
        assert!(StateReader::new(b"garbage!garbage!", "m", "{g}")
            .unwrap_err()
            .contains("magic"));
        let mut r = StateReader::new(&blob, "m", "{g}").unwrap_or_else(|e| panic!("{e}"));
        assert!(r.f64().unwrap_err().contains("truncated"));
    }
}
