//! Zero heap allocations per step of the servo plant, observer chain, ESO, Kalman filter and noise sources
//! (DESIGN §4), proven with a counting global allocator.
#![allow(unsafe_code)] // a GlobalAlloc impl is unsafe by definition; it only forwards to System.

use bks_controller::servo::{
    BandLimitedNoise, EncoderNoise, Eso, KalmanConfig, KalmanFilter, ObserverChain, TvgDob,
    TvgDobConfig, TwoMassParams, TwoMassPlant, TwoMassState,
};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only the test's own thread is counted: libtest's main thread may allocate at any time
    // (timing reports, output capture), which made a process-wide count flaky.
    static ON: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn count() {
    if ON.with(|c| c.get()) {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn servo_steps_do_not_allocate() {
    let p = TwoMassParams::harmonic_drive();
    let dt = 1e-3;
    let plant = TwoMassPlant::new(p, dt / 10.0).unwrap();
    let mut chain = ObserverChain::new(&p, 0.55, dt).unwrap();
    let mut eso = Eso::for_plant(&p, 299.0, dt).unwrap();
    let mut dob = TvgDob::new(&p, TvgDobConfig::default(), dt).unwrap();
    let mut kf = KalmanFilter::new(&p, KalmanConfig::default(), dt).unwrap();
    let vib = BandLimitedNoise::new(0.02, [80.0, 200.0], 1).unwrap();
    let mut enc = EncoderNoise::new(1e-4, 2).unwrap();
    let mut x = TwoMassState::default();
    ON.with(|c| c.set(true));
    // The counter must see an allocation on this thread, or the zero below proves nothing.
    let probe = ALLOCATIONS.load(Ordering::SeqCst);
    std::hint::black_box(vec![1.0_f64; 4]);
    assert!(
        ALLOCATIONS.load(Ordering::SeqCst) > probe,
        "the counter missed a Vec allocation"
    );
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let mut acc = 0.0;
    for k in 0..2000 {
        let t_e = 0.1 * (k as f64 * dt * 3.0).sin();
        for i in 0..10 {
            plant.step(&mut x, (10 * k + i) as f64 * dt / 10.0, t_e, |t| {
                0.1 + vib.value(t)
            });
        }
        let y = x.theta_m + enc.sample();
        chain.step(y, t_e);
        eso.step(y, t_e);
        dob.step(y, t_e);
        kf.step(y, t_e);
        let c = chain.estimate();
        acc += c.load_torque
            + c.load_position
            + eso.load_torque()
            + eso.velocity()
            + dob.load_torque()
            + kf.state()[4];
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    ON.with(|c| c.set(false));
    std::hint::black_box(acc);
    assert_eq!(after - before, 0, "a servo step allocated");
}
