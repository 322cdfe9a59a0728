//! DESIGN §4: zero allocations per operator evaluation (counting global allocator).
#![allow(unsafe_code)] // a counting global allocator needs `unsafe impl GlobalAlloc`

use bks_operators::{Operator, OperatorSpec, SampleWeights};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only the test thread is counted: libtest's main thread may allocate at any time.
    static COUNT_THIS_THREAD: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        if COUNT_THIS_THREAD.with(|c| c.get()) {
            ALLOCS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static A: Counting = Counting;

#[test]
fn evaluation_paths_do_not_allocate() {
    COUNT_THIS_THREAD.with(|c| c.set(true));
    // The counter must see an allocation on this thread, or a zero below proves nothing.
    let probe = ALLOCS.load(Ordering::SeqCst);
    drop(std::hint::black_box(vec![0u8; 16]));
    assert!(
        ALLOCS.load(Ordering::SeqCst) > probe,
        "the counter missed a Vec allocation"
    );
    let specs = [
        OperatorSpec::bks_paper(),
        OperatorSpec::Bk { n: 5000 },
        // the streamed windowed kernel (n ≥ 150 000)
        OperatorSpec::Bk { n: 200_000 },
        OperatorSpec::QBk { n: 30, q: 0.7 },
        OperatorSpec::Stancu {
            n: 10,
            schurer_p: 2,
            polya: 0.1,
            node_beta: 0.0,
            node_gamma: 0.0,
        },
    ];
    for spec in specs {
        let op = Operator::new(spec).unwrap();
        let p = op.prepare_fn(f64::exp).unwrap();
        let mut ev = op.basis_evaluator();
        let mut phi = vec![0.0; op.len()];
        let sw = SampleWeights::new(&op, 64);
        let mut sw = sw.ok();
        let mut w = vec![0.0; 64];
        let before = ALLOCS.load(Ordering::SeqCst);
        let mut s = 0.0;
        for i in 0..=50 {
            let x = i as f64 / 50.0;
            s += p.eval(x).unwrap();
            ev.values_into(x, &mut phi).unwrap();
            if let Some(sw) = sw.as_mut() {
                sw.weights_into(x, &mut w).unwrap();
            }
        }
        let after = ALLOCS.load(Ordering::SeqCst);
        assert!(s.is_finite());
        assert_eq!(after, before, "{} allocated", op.spec().name());
    }
}
