//! Zero allocations per observer step (DESIGN §4), proven with a counting global allocator.
#![allow(unsafe_code)] // a GlobalAlloc impl is unsafe by definition; it only forwards to System.
#![allow(clippy::needless_range_loop)] // index loops over fixed 3- and 4-vectors read clearer

use bks_observer_tuning::{AbgObserver, Gains};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only the test thread is counted: libtest's main thread may allocate at any time.
    static COUNT_THIS_THREAD: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNT_THIS_THREAD.with(|c| c.get()) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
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
    let probe = ALLOCATIONS.load(Ordering::SeqCst);
    drop(std::hint::black_box(vec![0u8; 16]));
    assert!(
        ALLOCATIONS.load(Ordering::SeqCst) > probe,
        "the counter missed a Vec allocation"
    );
    let g = Gains::from_tracking_index(0.2, 1e-3).unwrap();
    let mut obs = AbgObserver::new(g);
    obs.reset(0.0, 0.0, 0.0);
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let mut acc = 0.0;
    for k in 0..10_000 {
        let y = (k as f64 * 1e-3).sin();
        obs.step(y, 0.5);
        acc += obs.residual_acceleration() + obs.velocity() + obs.position();
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    std::hint::black_box(acc);
    assert_eq!(after - before, 0, "the observer step allocated");
}
