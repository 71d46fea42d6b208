//! The bytes of an input file or buffer as the reader holds them: in memory, or mapped.
//!
//! Reading a large file copies every byte from the page cache into fresh memory, and each
//! fresh page costs a fault and a zeroing first; for an input of a hundred megabytes that
//! is a large part of a bake. A read-only mapping of the file shares the page cache's pages
//! instead (many pages per fault, nothing copied), so a large file is mapped where the
//! platform can ([`Bytes`] is the same slice either way) and read into memory where it
//! cannot.
//!
//! A mapping sees the file as it is when a page is touched. A file another process changes
//! while it is being baked is a race whatever the reader does; a file another process
//! truncates under the mapping ends the bake with `SIGBUS` instead of an error. Outputs are
//! written to a new file and renamed into place, so `--in-place` never changes a mapped file.

use std::fmt;
use std::ops::{Deref, Range};
#[cfg(unix)]
use std::sync::Arc;

/// An immutable run of bytes: owned, or a range of a read-only file mapping.
#[derive(Clone)]
pub struct Bytes(Repr);

#[derive(Clone)]
enum Repr {
    Owned(Vec<u8>),
    /// `map[range]`; `range` is within the mapping.
    #[cfg(unix)]
    Mapped {
        map: Arc<crate::kernels::memory::ReadMap>,
        range: Range<usize>,
    },
}

impl Bytes {
    /// No bytes.
    pub fn new() -> Self {
        Bytes(Repr::Owned(Vec::new()))
    }

    /// The bytes, as a slice.
    pub fn as_slice(&self) -> &[u8] {
        match &self.0 {
            Repr::Owned(v) => v,
            #[cfg(unix)]
            Repr::Mapped { map, range } => map.get(range.clone()).unwrap_or_default(),
        }
    }

    /// Let the pages of these bytes leave the process's memory where they are a file
    /// mapping, until they are next read (then they are mapped again from the page cache,
    /// with the same bytes); owned bytes stay as they are. A bake calls it once its checks
    /// have read every key time, so the input does not sit in memory beside the output.
    pub fn release_pages(&self) {
        #[cfg(unix)]
        if let Repr::Mapped { map, range } = &self.0 {
            if let Some(page) = crate::kernels::memory::page_size() {
                map.release(range.clone(), page);
            }
        }
    }

    /// Whether the bytes are a file mapping (rather than memory of their own).
    pub fn is_mapped(&self) -> bool {
        !matches!(self.0, Repr::Owned(_))
    }

    /// The first `len` bytes of `file` as a read-only mapping, `None` when the file cannot
    /// be mapped (the caller reads it instead). The caller has checked the file is a
    /// regular file; a file shorter than `len` is an [`std::io::ErrorKind::UnexpectedEof`]
    /// error here, before any page is touched.
    #[cfg(unix)]
    pub(crate) fn map(file: &std::fs::File, len: usize) -> std::io::Result<Option<Bytes>> {
        let have = file.metadata()?.len();
        if have < len as u64 {
            return Err(std::io::Error::new(
                std::io::ErrorKind::UnexpectedEof,
                format!("the file has only {have} of {len} bytes"),
            ));
        }
        if len == 0 {
            return Ok(Some(Bytes::new()));
        }
        // The length was checked against the file just above; what a map cannot exclude
        // (another process rewriting the file meanwhile) is in the module documentation.
        let map = match crate::kernels::memory::map_read(file, len) {
            Ok(m) => m,
            // Some file systems cannot map (FUSE, /proc): read those.
            Err(_) => return Ok(None),
        };
        // Start reading the whole file in now: a cold file arrives in large sequential
        // reads instead of one fault's read-ahead at a time. Only advice: ignore a refusal.
        let _ = map.advise(memmap2::Advice::WillNeed);
        Ok(Some(Bytes(Repr::Mapped {
            map: Arc::new(map),
            range: 0..len,
        })))
    }

    /// The bytes of `range` (clamped to the bytes there are), without a copy for a mapping
    /// and without a new allocation for owned bytes.
    pub fn slice(self, range: Range<usize>) -> Bytes {
        let end = range.end.min(self.len());
        let start = range.start.min(end);
        match self.0 {
            Repr::Owned(mut v) => {
                v.truncate(end);
                v.drain(..start);
                Bytes(Repr::Owned(v))
            }
            #[cfg(unix)]
            Repr::Mapped { map, range: r } => Bytes(Repr::Mapped {
                map,
                range: r.start + start..r.start + end,
            }),
        }
    }

    /// Keep the first `len` bytes (all of them when there are fewer).
    pub fn truncate(&mut self, len: usize) {
        match &mut self.0 {
            Repr::Owned(v) => v.truncate(len),
            #[cfg(unix)]
            Repr::Mapped { range, .. } => range.end = range.end.min(range.start + len),
        }
    }
}

impl Default for Bytes {
    fn default() -> Self {
        Bytes::new()
    }
}

impl Deref for Bytes {
    type Target = [u8];

    fn deref(&self) -> &[u8] {
        self.as_slice()
    }
}

impl AsRef<[u8]> for Bytes {
    fn as_ref(&self) -> &[u8] {
        self.as_slice()
    }
}

impl From<Vec<u8>> for Bytes {
    fn from(v: Vec<u8>) -> Self {
        Bytes(Repr::Owned(v))
    }
}

impl PartialEq for Bytes {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl Eq for Bytes {}

impl PartialEq<[u8]> for Bytes {
    fn eq(&self, other: &[u8]) -> bool {
        self.as_slice() == other
    }
}

impl PartialEq<Vec<u8>> for Bytes {
    fn eq(&self, other: &Vec<u8>) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl fmt::Debug for Bytes {
    /// The length and kind, not the bytes (a buffer can be hundreds of megabytes).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kind = if self.is_mapped() { "mapped" } else { "owned" };
        write!(f, "Bytes({} bytes, {kind})", self.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn owned(n: usize) -> Bytes {
        Bytes::from((0..n).map(|i| i as u8).collect::<Vec<u8>>())
    }

    #[test]
    fn slice_and_truncate_of_owned_bytes() {
        let b = owned(10).slice(2..7);
        assert_eq!(&*b, &[2, 3, 4, 5, 6]);
        let mut c = b.clone().slice(1..100);
        assert_eq!(&*c, &[3, 4, 5, 6]);
        c.truncate(2);
        assert_eq!(&*c, &[3, 4]);
        c.truncate(10);
        assert_eq!(&*c, &[3, 4]);
        assert!(owned(3).slice(5..9).is_empty());
        assert!(!b.is_mapped());
        assert_eq!(format!("{b:?}"), "Bytes(5 bytes, owned)");
    }

    #[cfg(unix)]
    #[test]
    fn a_mapping_is_the_file_and_slices_like_owned_bytes() {
        use std::io::Write;
        let data: Vec<u8> = (0..70_000u32).map(|i| (i * 31 + i / 251) as u8).collect();
        let mut f = tempfile::NamedTempFile::new().unwrap();
        f.write_all(&data).unwrap();
        f.flush().unwrap();
        let file = std::fs::File::open(f.path()).unwrap();
        let whole = Bytes::map(&file, data.len()).unwrap().unwrap();
        assert!(whole.is_mapped());
        assert!(whole == data);
        // A prefix of the file, then a slice of it, then a truncation: as owned bytes do.
        let prefix = Bytes::map(&file, 50_000).unwrap().unwrap();
        let (a, b) = (prefix.slice(4099..40_001), owned(0));
        assert!(a == data[4099..40_001].to_vec());
        let mut t = a.clone();
        t.truncate(17);
        assert!(t == data[4099..4116].to_vec());
        assert!(b.is_empty());
        assert!(Bytes::map(&file, 0).unwrap().unwrap().is_empty());
        // A file shorter than asked for is an error before any page is touched.
        let e = Bytes::map(&file, data.len() + 1).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::UnexpectedEof);
    }
}
