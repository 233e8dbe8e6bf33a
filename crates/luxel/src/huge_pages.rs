//! Large arrays the ray engine's build fills, asked to be backed by huge
//! pages (Linux's transparent huge pages, where the system leaves them to
//! each program's `madvise`, as Debian does): a million triangles' build
//! writes some 150 MB of fresh memory, and taking it 4 KiB at a time cost
//! a page fault each, a tenth of the build. Embree asks the same. A hint
//! only: elsewhere, or where the system refuses, nothing changes.

/// Advises the kernel to back `v`'s allocation with huge pages, where it
/// spans at least one. Call it before the memory is first written (pages
/// already touched stay as they are until the kernel gathers them).
#[inline]
pub(crate) fn advise<T>(v: &mut Vec<T>) {
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 << 20;
        let bytes = v.capacity() * size_of::<T>();
        if bytes < 2 * HUGE {
            return;
        }
        // The whole huge pages inside the allocation: at least one, as it
        // spans two.
        let start = v.as_mut_ptr() as usize;
        let (first, end) = (start.next_multiple_of(HUGE), start + bytes);
        let len = (end - first) / HUGE * HUGE;
        // SAFETY: `[first, first + len)` lies within `v`'s allocation,
        // which this process owns; MADV_HUGEPAGE changes how it is
        // backed, never its contents, and a refusal is harmless.
        #[allow(unsafe_code)]
        unsafe {
            libc::madvise(first as *mut libc::c_void, len, libc::MADV_HUGEPAGE);
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = v;
}
