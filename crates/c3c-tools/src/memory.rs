//! Peak memory of a benchmark run: a counting allocator that keeps, per thread, the bytes
//! allocated minus the bytes freed, and their high-water mark since [`start`].
//!
//! The `c3c` binary installs [`Counting`] as its global allocator; without it (a library user,
//! the unit tests) [`installed`] is false and runs report no peak. Runs share one process, so
//! the count is the heap the run's own thread allocated (the planner runs on one thread); a
//! block freed by another thread than the one that allocated it moves the count of both.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicBool, Ordering};

/// The system allocator, counting per thread.
pub struct Counting;

static INSTALLED: AtomicBool = AtomicBool::new(false);

thread_local! {
    static LIVE: Cell<isize> = const { Cell::new(0) };
    static PEAK: Cell<isize> = const { Cell::new(0) };
}

fn add(n: isize) {
    let _ = LIVE.try_with(|live| {
        let v = live.get().saturating_add(n);
        live.set(v);
        let _ = PEAK.try_with(|p| {
            if v > p.get() {
                p.set(v)
            }
        });
    });
}

// SAFETY: every call forwards to `System` with the same arguments; the counters are
// thread-local cells initialised by constants (no allocation, no destructor).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc(layout);
        if !p.is_null() {
            add(layout.size() as isize);
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc_zeroed(layout);
        if !p.is_null() {
            add(layout.size() as isize);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout);
        add(-(layout.size() as isize));
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = System.realloc(ptr, layout, new_size);
        if !p.is_null() {
            add(new_size as isize - layout.size() as isize);
        }
        p
    }
}

/// Marks the counting allocator as installed (the binary calls it first thing).
pub fn install() {
    INSTALLED.store(true, Ordering::Relaxed);
}

/// Whether the counting allocator is the global one.
pub fn installed() -> bool {
    INSTALLED.load(Ordering::Relaxed)
}

/// Starts a measurement on this thread: the high-water mark restarts from the live bytes.
/// Returns the baseline to give [`peak_since`].
pub fn start() -> isize {
    let live = LIVE.try_with(Cell::get).unwrap_or(0);
    let _ = PEAK.try_with(|p| p.set(live));
    live
}

/// The peak bytes above `baseline` on this thread since [`start`] (`None` without the counting
/// allocator).
pub fn peak_since(baseline: isize) -> Option<u64> {
    installed().then(|| {
        let peak = PEAK.try_with(Cell::get).unwrap_or(baseline);
        peak.saturating_sub(baseline).max(0) as u64
    })
}
