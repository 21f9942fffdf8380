//! A per-thread counting global allocator for the tests that check "no allocation per step"
//! and for the fuzz targets' memory bound (the whole test binary's allocator; tests run on
//! parallel threads, and each reads only its own count and its own peak of live bytes).
#![allow(unsafe_code)] // Only for the allocator below, which forwards to `System`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts allocations per thread (tests run on parallel threads; each reads only its own).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
    /// Bytes allocated minus bytes freed by this thread (a block freed by another thread
    /// counts there, so this can go below zero).
    static LIVE_BYTES: Cell<i64> = const { Cell::new(0) };
    /// The largest `LIVE_BYTES` since [`reset_peak`].
    static PEAK_BYTES: Cell<i64> = const { Cell::new(0) };
}

fn grow(bytes: usize) {
    let _ = LIVE_BYTES.try_with(|live| {
        let now = live.get().saturating_add(bytes as i64);
        live.set(now);
        let _ = PEAK_BYTES.try_with(|peak| peak.set(peak.get().max(now)));
    });
}

fn shrink(bytes: usize) {
    let _ = LIVE_BYTES.try_with(|live| live.set(live.get().saturating_sub(bytes as i64)));
}

// SAFETY: every call is forwarded unchanged to the system allocator; the counter is a
// thread-local `Cell` with no destructor, so touching it never allocates or re-enters.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        grow(layout.size());
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        shrink(layout.size());
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        shrink(layout.size());
        grow(new_size);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by this thread so far.
pub fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

#[cfg(not(target_arch = "wasm32"))] // Only the native fuzz targets read it.
/// Start measuring this thread's peak of live heap bytes from now.
pub fn reset_peak() {
    let _ = PEAK_BYTES.try_with(|peak| peak.set(LIVE_BYTES.with(Cell::get)));
}

#[cfg(not(target_arch = "wasm32"))] // Only the native fuzz targets read it.
/// The most heap bytes this thread held at once since [`reset_peak`], above what it held then.
pub fn peak_bytes_since(base: i64) -> i64 {
    PEAK_BYTES.with(Cell::get) - base
}

#[cfg(not(target_arch = "wasm32"))] // Only the native fuzz targets read it.
/// This thread's live heap bytes now (the `base` of [`peak_bytes_since`]).
pub fn live_bytes() -> i64 {
    LIVE_BYTES.with(Cell::get)
}
