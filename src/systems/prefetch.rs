//! Prefetching the components of robots a system will reach next.
//!
//! A query walks a table's rows in order, and each component of a table lies in a column of
//! its own, one value after another. In a world of 10^5 robots the robots' state does not fit
//! in cache, and the per-robot systems wait on memory more than they compute: the larger
//! components (the Q-table, the perceptrons) sit hundreds of bytes apart from one robot to the
//! next, and the hardware does not fetch them early enough. Hinting the value a few rows ahead
//! hides most of that wait. A prefetch reads nothing and never faults, whatever the address,
//! so a row past the column's end (or another thread's) is harmless.

/// Rows ahead of the current one whose values are fetched.
const AHEAD: usize = 6;

/// Hints the cache to fetch the value [`AHEAD`] rows after `item` in its column, every line
/// of it.
#[inline(always)]
pub(super) fn ahead<T>(item: &T) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        let size = std::mem::size_of::<T>();
        let next = (item as *const T).cast::<i8>().wrapping_add(AHEAD * size);
        for offset in (0..size).step_by(64) {
            // SAFETY: a prefetch is a hint that neither reads into the program nor faults, for
            // any address; `_mm_prefetch` is unsafe only for its target feature, SSE, which
            // every x86_64 has.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(next.wrapping_add(offset)) };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = item;
}
