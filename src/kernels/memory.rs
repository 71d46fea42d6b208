//! Memory the operating system hands out, used for speed: read-only maps of input files,
//! "map these pages now" advice, the page size, and the glibc allocator's thresholds.
//!
//! Every call here is a system interface whose contract the compiler cannot check, so the
//! `unsafe` of them is kept in this one file, each with the reason it holds; the modules that
//! use them (`io::bytes`, `samples`, the binary's start) see safe functions.
//! Each is an optimization with a plain fallback: a map that fails means reading or writing
//! the bytes instead, advice that is refused means the pages fault in when first touched.

use std::fs::File;

/// The system's page size, or `None` where it is unknown (not Linux with glibc, or `sysconf`
/// failed).
pub fn page_size() -> Option<usize> {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        // SAFETY: sysconf has no preconditions.
        let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
        usize::try_from(page).ok().filter(|&p| p > 0)
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    None
}

/// Ask the kernel to map every whole page inside `piece` for writing now
/// (`MADV_POPULATE_WRITE`), so the writes that follow take no page faults. Pages that `piece`
/// covers only in part are left alone, so no memory outside it is touched. Only advice: a
/// kernel without it (before Linux 5.14) refuses, and the pages fault in when first written,
/// as they would anyway. A no-op off Linux with glibc.
pub fn populate_write<T>(piece: &mut [T], page: usize) {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        let range = piece.as_mut_ptr_range();
        // SAFETY: the range is `piece`, which this call borrows mutably. MADV_POPULATE_WRITE
        // maps the pages as a write would, without changing a byte. An error only means the
        // pages fault in later.
        unsafe {
            advise_whole_pages(
                range.start as usize,
                range.end as usize,
                page,
                libc::MADV_POPULATE_WRITE,
            )
        };
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    let _ = (piece, page);
}

/// `madvise(advice)` on the whole pages of size `page` inside the addresses `[start, end)`
/// (none where there is no whole page); the error, if any, is only the advice refused.
///
/// # Safety
/// `[start, end)` lies within one mapping of this process, and `advice` changes no byte
/// that any reference into it can see (each caller says why).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
unsafe fn advise_whole_pages(start: usize, end: usize, page: usize, advice: libc::c_int) {
    if page == 0 {
        return;
    }
    let first = start.div_ceil(page) * page;
    let last = end / page * page;
    if last > first {
        // SAFETY: page-aligned as madvise requires, within the mapping the caller vouches
        // for, with an advice the caller has shown to keep every byte.
        let _ = unsafe { libc::madvise(first as *mut libc::c_void, last - first, advice) };
    }
}

/// The first `len` bytes of `file`, mapped read-only; `Err` where the file system cannot map
/// (FUSE, /proc): read those instead.
///
/// The caller has checked that the file holds `len` bytes. What a map cannot exclude is
/// another process changing or truncating the file while it is mapped: the bytes may then
/// change under the slice, or a touch past the new end raises SIGBUS. The tool documents it
/// (inputs must not be rewritten during a bake) rather than copy every input.
#[cfg(unix)]
pub fn map_read(file: &File, len: usize) -> std::io::Result<ReadMap> {
    // SAFETY: read-only and private to this process; the outside change the map cannot
    // exclude is documented above and in docs/bake.md ("Outputs").
    let map = unsafe { memmap2::MmapOptions::new().len(len).map(file) }?;
    Ok(ReadMap(map))
}

/// A read-only map of a file ([`map_read`]'s): its bytes are the file's page-cache pages, so
/// the pages can leave the process ([`ReadMap::release`]) and come back unchanged.
#[cfg(unix)]
pub struct ReadMap(memmap2::Mmap);

#[cfg(unix)]
impl ReadMap {
    /// Advice for the whole map (`MADV_WILLNEED` to start reading a cold file in); an
    /// error is only the advice refused.
    pub fn advise(&self, advice: memmap2::Advice) -> std::io::Result<()> {
        self.0.advise(advice)
    }

    /// Take the whole pages of `range` of the map out of this process's memory
    /// (`MADV_DONTNEED`), where they are not needed for a while: the next touch maps them
    /// again from the page cache with the same bytes (the file is only read, never written
    /// through the map). Pages the range covers in part are left alone. A no-op off Linux
    /// with glibc.
    pub fn release(&self, range: std::ops::Range<usize>, page: usize) {
        #[cfg(all(target_os = "linux", target_env = "gnu"))]
        {
            let Some(bytes) = self.0.get(range) else {
                return;
            };
            let r = bytes.as_ptr_range();
            // SAFETY: the range lies within this map, a read-only
            // shared map of a file: MADV_DONTNEED only unmaps its pages from this process,
            // and the next touch maps the file's page-cache pages again, with the same
            // bytes (the change by another process that a map cannot exclude is the one
            // `map_read` documents, not made any wider by this).
            unsafe {
                advise_whole_pages(r.start as usize, r.end as usize, page, libc::MADV_DONTNEED)
            };
        }
        #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
        let _ = (range, page);
    }
}

#[cfg(unix)]
impl std::ops::Deref for ReadMap {
    type Target = [u8];
    fn deref(&self) -> &[u8] {
        &self.0
    }
}

/// Keep freed memory for reuse instead of handing it back to the kernel (glibc only; a no-op
/// elsewhere). Call it once, at the start of the process, before other threads exist.
///
/// A bake frees and reallocates per-track buffers of a few hundred KB thousands of times.
/// glibc's defaults give such blocks back (a heap top over 128 KB is trimmed; the mmap
/// threshold moves with each free), so the next track's buffer is fresh memory and every
/// 4 KB page of it costs a page fault. Blocks up to 32 MB now come from the heaps and up to
/// 256 MB of free heap is kept; larger buffers (a whole input file) are still mapped and
/// unmapped on their own. The output does not depend on it, and peak RSS does not grow,
/// since a kept block is reused before new memory is asked for.
pub fn tune_allocator() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets allocator parameters; both values are within glibc's
    // documented ranges. The caller calls it before any other thread exists.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 256 << 20);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn populating_a_buffer_keeps_its_bytes() {
        let page = page_size().unwrap_or(4096);
        let mut v: Vec<u32> = (0..(page as u32)).collect();
        populate_write(&mut v[3..], page);
        assert!(v.iter().enumerate().all(|(i, &x)| x as usize == i));
        populate_write::<u8>(&mut [], page);
        populate_write(&mut v, 0);
    }

    #[cfg(unix)]
    #[test]
    fn released_pages_of_a_read_map_read_back_the_same() {
        let page = page_size().unwrap_or(4096);
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("r");
        let bytes: Vec<u8> = (0..5 * page + 123).map(|i| (i % 253) as u8).collect();
        std::fs::write(&path, &bytes).expect("write");
        let file = std::fs::File::open(&path).expect("open");
        let map = map_read(&file, bytes.len()).expect("map");
        assert_eq!(&map[..], &bytes[..]);
        map.release(page / 3..4 * page + 9, page);
        map.release(0..bytes.len(), page);
        map.release(bytes.len()..bytes.len() + 10, page);
        assert_eq!(&map[..], &bytes[..]);
    }
}
