//! A file's bytes: a large file mapped, or read into memory by several threads at once.
//!
//! Reading a large input from the page cache is a memory copy (and the first touch of the
//! pages it lands in), work that one thread does at about the speed of one core. On Unix a
//! large file is mapped instead ([`Bytes::map`]: no copy at all). Where it cannot be mapped
//! and the platform can read at an offset (`pread`), a large file is read in pieces by the
//! current rayon pool, so that with `-j 2` both cores copy. The bytes are the same.

use std::fs::File;
use std::io::{self, Read};

use rayon::prelude::*;

use super::bytes::Bytes;

/// Files at least this large are mapped where the platform can (below it a read costs
/// well under a millisecond, and a mapping its own system calls).
const MAP_FROM: usize = 4 << 20;

/// Files at least this large are read in pieces.
const PARALLEL_FROM: usize = 16 << 20;
/// The piece each task reads.
const PIECE: usize = 4 << 20;

/// The first `len` bytes of `file` (read from offset 0; the caller has checked the file is
/// a regular file of at least `len` bytes). A file that turns out shorter is an
/// [`io::ErrorKind::UnexpectedEof`] error.
pub fn read_len(file: &File, len: usize) -> io::Result<Bytes> {
    #[cfg(unix)]
    if len >= MAP_FROM {
        if let Some(mapped) = Bytes::map(file, len)? {
            return Ok(mapped);
        }
    }
    read_into_memory(file, len).map(Bytes::from)
}

/// [`read_len`] without a mapping: the bytes copied into memory of their own.
fn read_into_memory(file: &File, len: usize) -> io::Result<Vec<u8>> {
    #[cfg(unix)]
    if len >= PARALLEL_FROM {
        use std::os::unix::fs::FileExt;
        let mut out = vec![0u8; len];
        out.par_chunks_mut(PIECE)
            .enumerate()
            .try_for_each(|(i, piece)| file.read_exact_at(piece, (i * PIECE) as u64))?;
        return Ok(out);
    }
    let mut out = Vec::with_capacity(len);
    let reader: &File = file;
    reader.take(len as u64).read_to_end(&mut out)?;
    if out.len() < len {
        return Err(io::Error::new(
            io::ErrorKind::UnexpectedEof,
            format!("the file has only {} of {len} bytes", out.len()),
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn file_of(len: usize) -> (tempfile::NamedTempFile, Vec<u8>) {
        let bytes: Vec<u8> = (0..len).map(|i| (i * 7 + i / 4099) as u8).collect();
        let mut f = tempfile::NamedTempFile::new().unwrap();
        f.write_all(&bytes).unwrap();
        f.flush().unwrap();
        (f, bytes)
    }

    #[test]
    fn small_and_large_files_read_whole() {
        for len in [0, 1, 4096, MAP_FROM + 5, PARALLEL_FROM + PIECE / 2 + 3] {
            let (f, bytes) = file_of(len);
            let file = File::open(f.path()).unwrap();
            let got = read_len(&file, len).unwrap();
            assert!(got == bytes, "{len}");
            // Large files are mapped on Unix, small ones read.
            assert_eq!(got.is_mapped(), cfg!(unix) && len >= MAP_FROM, "{len}");
            // The in-memory path (a file that cannot be mapped) reads the same bytes.
            let open = || File::open(f.path()).unwrap();
            assert!(read_into_memory(&open(), len).unwrap() == bytes, "{len}");
            // A prefix.
            let half = len / 2;
            assert!(read_len(&open(), half).unwrap() == bytes[..half], "{len}");
            assert!(
                read_into_memory(&open(), half).unwrap() == bytes[..half],
                "{len}"
            );
        }
    }

    #[test]
    fn a_short_file_is_an_error() {
        for len in [10, MAP_FROM + 5, PARALLEL_FROM + 5] {
            let (f, _) = file_of(len);
            let file = File::open(f.path()).unwrap();
            let e = read_len(&file, len + 1).unwrap_err();
            assert_eq!(e.kind(), io::ErrorKind::UnexpectedEof, "{len}");
            let e = read_into_memory(&File::open(f.path()).unwrap(), len + 1).unwrap_err();
            assert_eq!(e.kind(), io::ErrorKind::UnexpectedEof, "{len}");
        }
    }
}
