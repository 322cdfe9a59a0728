//! DESIGN §4: a counting global allocator proves zero heap allocations per simulator step and
//! per dynamics-kernel call. (One test function so no other test thread allocates meanwhile.)
// A #[global_allocator] must implement the unsafe GlobalAlloc trait; it only forwards to System.
#![allow(unsafe_code)]

use bks_controller::disturbance::DisturbanceSpec;
use bks_controller::dynamics::*;
use bks_controller::noise::NoiseSpec;
use bks_controller::robot::presets::{puma560, PUMA560_QN};
use bks_controller::sim::IntegratorSpec;
use bks_controller::*;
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
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        if COUNT_THIS_THREAD.with(|c| c.get()) {
            ALLOCS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static A: Counting = Counting;

fn count<F: FnMut()>(mut f: F) -> usize {
    let before = ALLOCS.load(Ordering::SeqCst);
    f();
    ALLOCS.load(Ordering::SeqCst) - before
}

#[test]
fn zero_allocations_per_step_and_per_kernel_call() {
    COUNT_THIS_THREAD.with(|c| c.set(true));
    // the counter itself works (so a zero below means something)
    assert!(count(|| drop(std::hint::black_box(vec![1u8; 10]))) >= 1);
    // kernels
    let m = puma560();
    let mut d = Data::new(&m);
    let (q, qd, qdd) = (PUMA560_QN, [0.3; 6], [1.0; 6]);
    let (mut tau, mut mm, mut out) = ([0.0; 6], [0.0; 36], [0.0; 6]);
    let n = count(|| {
        rnea(&m, &mut d, &q, &qd, &qdd, &mut tau).unwrap();
        mass_matrix(&m, &mut d, &q, &mut mm).unwrap();
        forward_dynamics(&m, &mut d, &q, &qd, &tau, &mut out).unwrap();
        gravity(&m, &mut d, &q, &mut out).unwrap();
        coriolis_matrix(&m, &mut d, &q, &qd, &mut mm).unwrap();
    });
    println!("kernel allocations: {n}");
    assert_eq!(n, 0);

    // simulator steps: RK4 with case 4 + vibration + measurement noise, and Dormand–Prince
    for integrator in [
        IntegratorSpec::Rk4,
        IntegratorSpec::DormandPrince {
            rtol: 1e-8,
            atol: 1e-10,
        },
    ] {
        let s = Scenario {
            duration: 6.0,
            integrator: integrator.clone(),
            friction: Friction {
                viscous: true,
                coulomb: false,
                smoothing: None,
            },
            disturbance: DisturbanceSpec {
                window: Some([0.1, 0.5]),
                ..DisturbanceSpec::case(4)
            },
            noise: NoiseSpec {
                vibration: true,
                measurement: true,
                ..Default::default()
            },
            ..Scenario::default()
        };
        let mut sim = s.build().unwrap();
        let mut pd = ComputedTorquePd::new(sim.plant().nominal(), &[400.0; 6], &[40.0; 6]).unwrap();
        let mut oracle = OracleComputedTorque::new(sim.plant(), &[400.0; 6], &[40.0; 6]).unwrap();
        sim.step(&mut pd).unwrap(); // warm-up outside the count
        let n = count(|| {
            for k in 0..600 {
                if k % 2 == 0 {
                    sim.step(&mut pd).unwrap();
                } else {
                    sim.step(&mut oracle).unwrap();
                }
            }
        });
        println!("{integrator:?}: {n} allocations in 600 steps");
        assert_eq!(n, 0);
        // a fork (clone mid-run, as the suite's paired runs do) keeps the reserved capacity:
        // its steps do not allocate either
        let mut fork = sim.clone();
        let n = count(|| {
            for _ in 0..600 {
                fork.step(&mut pd).unwrap();
            }
        });
        println!("{integrator:?} fork: {n} allocations in 600 steps");
        assert_eq!(n, 0);
    }
}
