//! A file's bytes held as pieces: plain bytes, and runs of `f32` that become little-endian
//! bytes only as they are written.
//!
//! The baked samples are most of an output. Copying them into one contiguous buffer would
//! cost a second allocation of that size — its first-touch page faults, the copy, and for a
//! `.glb` one more move to make room for the header — for bytes that go straight to a file. [`Content`] keeps each baked sampler's own values
//! ([`Samples`]: a run of the bake's block) as a piece instead, and [`Content::write_to`]
//! hands it to the file as the little-endian bytes it already is in memory (converted
//! through a small buffer on a big-endian machine). The bytes are the same as the
//! contiguous buffer's.

use std::io::{self, Write};

use crate::samples::Samples;

/// Floats converted per write on a big-endian machine (256 KiB of bytes): large enough that
/// the system call cost vanishes, small enough to stay in the L2 cache.
#[cfg_attr(target_endian = "little", allow(dead_code))]
const CHUNK_FLOATS: usize = 1 << 16;

/// Call `f` with the little-endian bytes of `floats`, in slices, while it returns true.
///
/// Little-endian IEEE 754 is how the floats already sit in memory here: they are handed
/// over as they are, so the kernel reads them once (converting them into a buffer first
/// would read them and write the buffer too).
#[cfg(target_endian = "little")]
fn each_le_slice(floats: &[f32], f: &mut impl FnMut(&[u8]) -> bool) -> bool {
    f(bytemuck::cast_slice::<f32, u8>(floats))
}

/// [`each_le_slice`] on a big-endian machine: converted through a buffer sized once.
#[cfg(not(target_endian = "little"))]
fn each_le_slice(floats: &[f32], f: &mut impl FnMut(&[u8]) -> bool) -> bool {
    let mut buf: Vec<u8> = Vec::new();
    floats.chunks(CHUNK_FLOATS).all(|chunk| {
        buf.resize(chunk.len() * 4, 0);
        for (b, x) in buf.chunks_exact_mut(4).zip(chunk) {
            b.copy_from_slice(&x.to_le_bytes());
        }
        f(&buf)
    })
}

/// One piece of a [`Content`].
#[derive(Clone)]
enum Piece {
    Bytes(Vec<u8>),
    /// Written as little-endian IEEE 754 singles, 4 bytes each.
    Floats(Samples),
}

/// One piece of a [`Content`], as [`Content::layout`] lists them.
pub(crate) enum PieceRef<'a> {
    /// Plain bytes.
    Bytes(&'a [u8]),
    /// Floats, written little-endian.
    Floats(&'a Samples),
}

impl PieceRef<'_> {
    /// Call `f` with the piece's bytes as written, in slices, while it returns true.
    pub(crate) fn each_slice(&self, f: &mut impl FnMut(&[u8]) -> bool) -> bool {
        match self {
            PieceRef::Bytes(b) => f(b),
            PieceRef::Floats(v) => each_le_slice(v, f),
        }
    }
}

/// The bytes of one output file, as pieces (see the module documentation). Two contents
/// are equal when their bytes are, however they are split.
#[derive(Clone, Default)]
pub struct Content {
    pieces: Vec<Piece>,
    len: usize,
}

impl Content {
    /// An empty file.
    pub fn new() -> Self {
        Content::default()
    }

    /// The number of bytes.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are no bytes.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Append bytes (copied into the last byte piece when there is one).
    pub fn push_bytes(&mut self, bytes: &[u8]) {
        if bytes.is_empty() {
            return;
        }
        self.len += bytes.len();
        if let Some(Piece::Bytes(last)) = self.pieces.last_mut() {
            last.extend_from_slice(bytes);
        } else {
            self.pieces.push(Piece::Bytes(bytes.to_vec()));
        }
    }

    /// Append a whole byte vector as a piece, without copying it.
    pub fn push_vec(&mut self, bytes: Vec<u8>) {
        self.len += bytes.len();
        self.pieces.push(Piece::Bytes(bytes));
    }

    /// Append floats, written little-endian; the vector is kept, not copied.
    pub fn push_floats(&mut self, floats: impl Into<Samples>) {
        let floats = floats.into();
        self.len += floats.len() * 4;
        self.pieces.push(Piece::Floats(floats));
    }

    /// Append another content's pieces.
    pub fn append(&mut self, other: Content) {
        self.len += other.len;
        self.pieces.extend(other.pieces);
    }

    /// Append zeros until `len() % 4 == residue % 4`.
    pub fn pad_to(&mut self, residue: usize) {
        let n = (residue % 4 + 4 - self.len % 4) % 4;
        self.push_bytes(&[0; 3][..n]);
    }

    /// The pieces in order, each with the offset of its first byte.
    pub(crate) fn layout(&self) -> Vec<(usize, PieceRef<'_>)> {
        let mut at = 0;
        self.pieces
            .iter()
            .map(|p| {
                let (r, len) = match p {
                    Piece::Bytes(b) => (PieceRef::Bytes(b), b.len()),
                    Piece::Floats(v) => (PieceRef::Floats(v), v.len() * 4),
                };
                let here = at;
                at += len;
                (here, r)
            })
            .collect()
    }

    /// Call `f` with the bytes in order, in slices; stops early when `f` returns false.
    /// Returns whether every call returned true.
    fn each_slice(&self, mut f: impl FnMut(&[u8]) -> bool) -> bool {
        self.pieces.iter().all(|piece| match piece {
            Piece::Bytes(b) => f(b),
            Piece::Floats(v) => each_le_slice(v, &mut f),
        })
    }

    /// Write every byte to `w`, in order.
    pub fn write_to(&self, w: &mut impl Write) -> io::Result<()> {
        let mut result = Ok(());
        self.each_slice(|s| {
            result = w.write_all(s);
            result.is_ok()
        });
        result
    }

    /// The bytes in one vector.
    pub fn to_vec(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.len);
        self.each_slice(|s| {
            out.extend_from_slice(s);
            true
        });
        out
    }

    /// Whether the bytes are exactly `other` (compared piece by piece, without building the
    /// whole file).
    pub fn eq_bytes(&self, other: &[u8]) -> bool {
        if other.len() != self.len {
            return false;
        }
        let mut rest = other;
        self.each_slice(|s| match (rest.get(..s.len()), rest.get(s.len()..)) {
            (Some(head), Some(tail)) if head == s => {
                rest = tail;
                true
            }
            _ => false,
        })
    }
}

impl From<Vec<u8>> for Content {
    fn from(bytes: Vec<u8>) -> Self {
        let mut c = Content::new();
        c.push_vec(bytes);
        c
    }
}

impl PartialEq for Content {
    fn eq(&self, other: &Self) -> bool {
        self.len == other.len && other.eq_bytes(&self.to_vec())
    }
}

impl Eq for Content {}

impl PartialEq<Vec<u8>> for Content {
    fn eq(&self, other: &Vec<u8>) -> bool {
        self.eq_bytes(other)
    }
}

/// The length, not the (possibly huge) bytes.
impl std::fmt::Debug for Content {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Content({} bytes)", self.len)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Content {
        let mut c = Content::new();
        c.push_bytes(b"ab");
        c.pad_to(0);
        let floats: Vec<f32> = (0..CHUNK_FLOATS as u32 + 3)
            .map(|i| i as f32 * 0.5)
            .collect();
        c.push_floats(floats);
        c.push_bytes(b"z");
        c.pad_to(2);
        c
    }

    fn expected() -> Vec<u8> {
        let mut v = b"ab\0\0".to_vec();
        for i in 0..CHUNK_FLOATS as u32 + 3 {
            v.extend_from_slice(&(i as f32 * 0.5).to_le_bytes());
        }
        v.extend_from_slice(b"z\0");
        v
    }

    #[test]
    fn pieces_give_the_contiguous_bytes() {
        let c = sample();
        let want = expected();
        assert_eq!(c.len(), want.len());
        assert_eq!(c.to_vec(), want);
        let mut written = Vec::new();
        c.write_to(&mut written).unwrap();
        assert_eq!(written, want);
        assert!(c.eq_bytes(&want));
        assert_eq!(c, Content::from(want.clone()));
    }

    #[test]
    fn a_differing_byte_or_length_is_seen() {
        let c = sample();
        let mut want = expected();
        let last = want.len() - 1;
        want[last] = 1;
        assert!(!c.eq_bytes(&want));
        want[last] = 0;
        want[1000] ^= 1;
        assert!(!c.eq_bytes(&want));
        want[1000] ^= 1;
        want.push(0);
        assert!(!c.eq_bytes(&want));
        assert_ne!(c, Content::from(want));
    }

    #[test]
    fn pad_to_reaches_the_residue() {
        for start in 0..4 {
            for residue in 0..8 {
                let mut c = Content::new();
                c.push_bytes(&vec![7; start]);
                c.pad_to(residue);
                assert_eq!(c.len() % 4, residue % 4);
                assert!(c.len() - start < 4);
            }
        }
    }

    #[test]
    fn a_failing_writer_stops_the_write() {
        struct Full(usize);
        impl Write for Full {
            fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
                if self.0 == 0 {
                    return Err(io::Error::other("disk full"));
                }
                self.0 -= 1;
                Ok(buf.len())
            }
            fn flush(&mut self) -> io::Result<()> {
                Ok(())
            }
        }
        let err = sample().write_to(&mut Full(1)).unwrap_err();
        assert_eq!(err.to_string(), "disk full");
    }
}
