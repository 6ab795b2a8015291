//! The memory allocator of the programs (the binary, the benchmarks): mimalloc, taking its
//! memory from the OS in 2 MiB pages where the OS grants them.
//!
//! A world of 10^5 robots holds about half a gigabyte of per-robot state, and each stage of a
//! step walks a column of it; on 4 KiB pages nearly every robot costs a TLB miss per column.
//! On Linux with transparent huge pages in `madvise` mode, the common setting, a program gets
//! 2 MiB pages only by asking for them, which mimalloc does once allowed to. Results do not
//! depend on the allocator.

/// The global allocator to declare in a program: `#[global_allocator] static A: Allocator =
/// Allocator;`.
pub use mimalloc::MiMalloc as Allocator;

/// Allows [`Allocator`] to take 2 MiB pages from the OS (a no-op where it has none).
///
/// # Safety
/// mimalloc's options are not synchronised: call this before the program starts any other
/// thread.
pub unsafe fn allow_large_pages() {
    // SAFETY: the caller guarantees that no other thread touches mimalloc's options.
    unsafe { libmimalloc_sys::mi_option_set(libmimalloc_sys::mi_option_large_os_pages, 1) };
}
