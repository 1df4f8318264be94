//! A global allocator that counts heap allocations per thread (so parallel tests do not
//! interfere). A test binary installs it with
//! `#[global_allocator] static GLOBAL: walker_tests::alloc_count::Counting = walker_tests::alloc_count::Counting;`
//! and reads [`on_this_thread`] before and after the code that must not allocate.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

/// The counting allocator: `System` plus a per-thread counter.
pub struct Counting;

// SAFETY: delegates every call to `System`; only adds a counter.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// Allocations made so far on this thread (0 unless [`Counting`] is the global allocator).
pub fn on_this_thread() -> usize {
    COUNT.with(|c| c.get())
}
