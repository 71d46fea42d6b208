//! A file's bytes into memory, a large file by several threads at once.
//!
//! Reading a 100 MB input from the page cache is a memory copy (and the first touch of the
//! pages it lands in), work that one thread does at about the speed of one core. Where the
//! platform can read at an offset (`pread`, Unix), a large file is read in pieces by the
//! current rayon pool, so with `-j 2` both cores copy (issue 6). The bytes are the same.

use std::fs::File;
use std::io::{self, Read};

use rayon::prelude::*;

/// Files at least this large are read in pieces.
const PARALLEL_FROM: usize = 16 << 20;
/// The piece each task reads.
const PIECE: usize = 4 << 20;

/// The first `len` bytes of `file` (read from offset 0; the caller has checked the file is
/// a regular file of at least `len` bytes). A file that turns out shorter is an
/// [`io::ErrorKind::UnexpectedEof`] error.
pub fn read_len(file: &File, len: usize) -> io::Result<Vec<u8>> {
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
        for len in [0, 1, 4096, PARALLEL_FROM + PIECE / 2 + 3] {
            let (f, bytes) = file_of(len);
            let file = File::open(f.path()).unwrap();
            assert!(read_len(&file, len).unwrap() == bytes, "{len}");
            // A prefix.
            let file = File::open(f.path()).unwrap();
            let half = len / 2;
            assert!(read_len(&file, half).unwrap() == bytes[..half], "{len}");
        }
    }

    #[test]
    fn a_short_file_is_an_error() {
        for len in [10, PARALLEL_FROM + 5] {
            let (f, _) = file_of(len);
            let file = File::open(f.path()).unwrap();
            let e = read_len(&file, len + 1).unwrap_err();
            assert_eq!(e.kind(), io::ErrorKind::UnexpectedEof, "{len}");
        }
    }
}
