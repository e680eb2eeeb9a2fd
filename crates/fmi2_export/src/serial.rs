//! An explicit, versioned, little-endian byte format for saved FMU states.
//!
//! A blob starts with a magic number, the format version, the model identifier and the GUID, so a
//! blob from another model or build is refused with a message instead of being misread.

/// Appends fields to a blob.
#[derive(Debug, Default)]
pub struct StateWriter {
    bytes: Vec<u8>,
}

/// Reads fields back, failing with the offset of the first short read.
#[derive(Debug)]
pub struct StateReader<'a> {
    bytes: &'a [u8],
    at: usize,
}

const MAGIC: &[u8; 8] = b"EXOFMI2S";
const FORMAT_VERSION: u32 = 1;

impl StateWriter {
    /// A blob with the header for `model_identifier` and `guid`.
    pub fn new(model_identifier: &str, guid: &str) -> Self {
        let mut w = Self {
            bytes: Vec::with_capacity(512),
        };
        w.bytes.extend_from_slice(MAGIC);
        w.u32(FORMAT_VERSION);
        w.str(model_identifier);
        w.str(guid);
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

    /// The finished blob.
    pub fn finish(self) -> Vec<u8> {
        self.bytes
    }
}

impl<'a> StateReader<'a> {
    /// Checks the header against `model_identifier` and `guid`.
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
                "serialized state has {} trailing bytes",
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
        assert!(StateReader::new(b"garbage!garbage!", "m", "{g}")
            .unwrap_err()
            .contains("magic"));
        let mut r = StateReader::new(&blob, "m", "{g}").unwrap_or_else(|e| panic!("{e}"));
        assert!(r.f64().unwrap_err().contains("truncated"));
    }
}
