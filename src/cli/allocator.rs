//! The glibc allocator settings the binary starts with: a bake's per-track buffers are kept
//! for reuse instead of being handed back to the kernel and faulted in again.

/// Keep freed memory for reuse instead of handing it back to the kernel.
///
/// A bake frees and reallocates per-track buffers of a few hundred KB thousands of times.
/// glibc's defaults give such blocks back (a heap top over 128 KB is trimmed; the mmap
/// threshold moves with each free), so the next track's buffer is fresh memory and every
/// 4 KB page of it costs a page fault: 87 k faults and 0.34–0.51 s of system time for the
/// reference asset. Blocks up to 32 MB now come from the heaps and up to 256 MB of free heap
/// is kept; buffers larger than 32 MB (a whole input file) are still mapped and unmapped on
/// their own. The output does not depend on it; peak RSS does not grow, since a kept block is
/// reused before new memory is asked for.
pub fn tune_allocator() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets allocator parameters; it is called before any other thread
    // exists, and both values are within glibc's documented ranges.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 256 << 20);
    }
}
