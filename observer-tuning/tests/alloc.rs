//! Zero allocations per observer step (DESIGN §4), proven with a counting global allocator.
#![allow(unsafe_code)] // a GlobalAlloc impl is unsafe by definition; it only forwards to System.
#![allow(clippy::needless_range_loop)] // index loops over fixed 3- and 4-vectors read clearer

use bks_observer_tuning::{AbgObserver, Gains};
use std::alloc::{GlobalAlloc, Layout, System};

struct Counting;

thread_local! {
    // Only the test thread is counted: libtest's main thread (and the other tests, which run on
    // their own threads in parallel) may allocate at any time.
    static COUNT_THIS_THREAD: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    static ALLOCATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// Allocations counted so far on this thread.
fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNT_THIS_THREAD.with(|c| c.get()) {
            ALLOCATIONS.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn observer_step_does_not_allocate() {
    COUNT_THIS_THREAD.with(|c| c.set(true));
    // The counter must see an allocation on this thread, or a zero below proves nothing.
    let probe = allocations();
    drop(std::hint::black_box(vec![0u8; 16]));
    assert!(allocations() > probe, "the counter missed a Vec allocation");
    let g = Gains::from_tracking_index(0.2, 1e-3).unwrap();
    let mut obs = AbgObserver::new(g);
    obs.reset(0.0, 0.0, 0.0);
    let before = allocations();
    let mut acc = 0.0;
    for k in 0..10_000 {
        let y = (k as f64 * 1e-3).sin();
        obs.step(y, 0.5);
        acc += obs.residual_acceleration() + obs.velocity() + obs.position();
    }
    let after = allocations();
    std::hint::black_box(acc);
    assert_eq!(after - before, 0, "the observer step allocated");
}

#[test]
fn pole_verification_does_not_allocate() {
    // The full three-way verification with the 3×3 kernel (and Jury's test) runs on the stack.
    COUNT_THIS_THREAD.with(|c| c.set(true));
    let probe = allocations();
    drop(std::hint::black_box(vec![0u8; 16]));
    assert!(allocations() > probe);
    let before = allocations();
    let mut acc = 0.0;
    for &l in &[729.0 / 3410.0, 1e-6, 1e4] {
        let g = Gains::from_tracking_index(l, 1e-3).unwrap();
        let v = bks_observer_tuning::verify_poles(std::hint::black_box(&g));
        acc += v.max_discrepancy + v.spectral_radius;
    }
    let after = allocations();
    std::hint::black_box(acc);
    assert_eq!(after - before, 0, "verify_poles allocated");
}
