//! The cache-line-aligned weight buffer.

/// A weight vector whose first value starts a 64-byte cache line. The AVX-512
/// kernel splits each block at cache-line boundaries, so its summation order
/// (hence the last bits of `F̂`) would otherwise depend on where the
/// allocator happened to put the weights: with this buffer a run is
/// reproducible bit for bit in any instance. Derefs to `[f64]`.
#[derive(Clone)]
pub struct WeightBuf {
    lines: Vec<Line>,
    len: usize,
}

#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct Line([f64; 8]);

impl WeightBuf {
    /// `len` zeros.
    pub fn zeros(len: usize) -> WeightBuf {
        WeightBuf { lines: vec![Line([0.0; 8]); len.div_ceil(8)], len }
    }
}

impl std::ops::Deref for WeightBuf {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        // SAFETY: `lines` holds ≥ `len` initialised f64s, contiguous (repr(C) arrays of f64).
        unsafe { std::slice::from_raw_parts(self.lines.as_ptr() as *const f64, self.len) }
    }
}

impl std::ops::DerefMut for WeightBuf {
    fn deref_mut(&mut self) -> &mut [f64] {
        // SAFETY: as above, borrowed mutably through `self`.
        unsafe { std::slice::from_raw_parts_mut(self.lines.as_mut_ptr() as *mut f64, self.len) }
    }
}

impl std::fmt::Debug for WeightBuf {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(&**self, f)
    }
}
