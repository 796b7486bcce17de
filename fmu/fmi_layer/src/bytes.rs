//! Little-endian encoding for serialized FMU states, for the layer and for
//! [`Model::serialize`](crate::Model::serialize) / `deserialize`.
//!
//! ```
//! use fmi_layer::bytes::{Reader, Writer};
//! let mut out = Vec::new();
//! let mut w = Writer(&mut out);
//! w.put_f64(1.5);
//! w.put_f64s(&[2.0, 3.0]);
//! let mut r = Reader::new(&out);
//! assert_eq!(r.get_f64().unwrap(), 1.5);
//! assert_eq!(r.get_f64s().unwrap(), vec![2.0, 3.0]);
//! r.finish().unwrap();
//! ```

/// FNV-1a 64-bit hash. Detects every single-byte change of its input.
pub fn fnv1a64(data: &[u8]) -> u64 {
    data.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// Appends values to a byte vector.
pub struct Writer<'a>(pub &'a mut Vec<u8>);

impl Writer<'_> {
    pub fn put_u32(&mut self, x: u32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    pub fn put_u64(&mut self, x: u64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    /// Bit-exact (NaN payloads and `-0.0` survive).
    pub fn put_f64(&mut self, x: f64) {
        self.put_u64(x.to_bits());
    }
    /// Length-prefixed bytes, read back by [`Reader::get_bytes`].
    pub fn put_bytes(&mut self, b: &[u8]) {
        self.put_u64(b.len() as u64);
        self.0.extend_from_slice(b);
    }
    /// Length-prefixed `f64`s, read back by [`Reader::get_f64s`].
    pub fn put_f64s(&mut self, xs: &[f64]) {
        self.put_u64(xs.len() as u64);
        xs.iter().for_each(|&x| self.put_f64(x));
    }
}

/// Reads what [`Writer`] wrote; every getter fails with a message instead of
/// reading past the end.
pub struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Reader { bytes, pos: 0 }
    }

    /// Bytes not read yet.
    pub fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if n > self.remaining() {
            return Err(format!(
                "serialized state truncated: {n} bytes needed at offset {}, {} left",
                self.pos,
                self.remaining()
            ));
        }
        let b = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(b)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        Ok(self.take(N)?.try_into().expect("take returns N bytes"))
    }

    pub fn get_u32(&mut self) -> Result<u32, String> {
        self.array().map(u32::from_le_bytes)
    }
    pub fn get_u64(&mut self) -> Result<u64, String> {
        self.array().map(u64::from_le_bytes)
    }
    pub fn get_f64(&mut self) -> Result<f64, String> {
        self.get_u64().map(f64::from_bits)
    }

    /// A length prefix followed by `item_size`-byte items, checked against
    /// the bytes left before anything is allocated.
    fn get_len(&mut self, item_size: usize) -> Result<usize, String> {
        let n = self.get_u64()?;
        match usize::try_from(n).ok().and_then(|n| n.checked_mul(item_size)) {
            Some(bytes) if bytes <= self.remaining() => Ok(n as usize),
            _ => Err(format!(
                "serialized state corrupt: length {n} at offset {} exceeds the {} bytes left",
                self.pos - 8,
                self.remaining()
            )),
        }
    }
    pub fn get_bytes(&mut self) -> Result<&'a [u8], String> {
        let n = self.get_len(1)?;
        self.take(n)
    }
    pub fn get_f64s(&mut self) -> Result<Vec<f64>, String> {
        let n = self.get_len(8)?;
        (0..n).map(|_| self.get_f64()).collect()
    }

    /// Fails unless everything was read.
    pub fn finish(self) -> Result<(), String> {
        match self.remaining() {
            0 => Ok(()),
            n => Err(format!("serialized state corrupt: {n} unexpected bytes at the end")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_truncation() {
        let mut out = Vec::new();
        let mut w = Writer(&mut out);
        w.put_u32(7);
        w.put_u64(u64::MAX);
        w.put_f64(-0.0);
        w.put_bytes(b"abc");
        w.put_f64s(&[1.0, f64::MIN_POSITIVE]);
        let read = |b: &[u8]| -> Result<(), String> {
            let mut r = Reader::new(b);
            assert_eq!(r.get_u32()?, 7);
            assert_eq!(r.get_u64()?, u64::MAX);
            assert_eq!(r.get_f64()?.to_bits(), (-0.0f64).to_bits());
            assert_eq!(r.get_bytes()?, b"abc");
            assert_eq!(r.get_f64s()?, vec![1.0, f64::MIN_POSITIVE]);
            r.finish()
        };
        read(&out).unwrap();
        for n in 0..out.len() {
            assert!(read(&out[..n]).is_err(), "prefix of {n} bytes accepted");
        }
        let mut longer = out.clone();
        longer.push(0);
        assert!(read(&longer).unwrap_err().contains("unexpected bytes"));
    }

    #[test]
    fn huge_length_is_rejected_without_allocating() {
        let mut out = Vec::new();
        Writer(&mut out).put_u64(u64::MAX / 4);
        assert!(Reader::new(&out).get_f64s().unwrap_err().contains("exceeds"));
    }

    #[test]
    fn fnv1a64_known_values() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}
