//! Zero heap allocations per control step (DESIGN §4): a counting global allocator around
//! `Simulator::step` (plant integration + every controller's observer, estimator and law).

#![allow(unsafe_code)] // a counting global allocator needs `unsafe impl GlobalAlloc`; test-only

use bks_controller::control::ControlSettings;
use bks_controller::disturbance::DisturbanceSpec;
use bks_controller::{build_controller_with, LoopKind, Scenario, CONTROLLER_NAMES};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only this test's thread is counted (the test harness's own threads may allocate).
    static ON: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn count() {
    if ON.with(|c| c.get()) {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn control_steps_do_not_allocate() {
    let mut counts = Vec::new();
    for noise in [false, true] {
        let mut sc = Scenario {
            duration: 0.6,
            ..Scenario::default()
        };
        sc.disturbance = DisturbanceSpec {
            window: Some([0.1, 0.5]),
            ..DisturbanceSpec::case(4)
        };
        sc.noise.vibration = noise;
        sc.noise.measurement = noise;
        // Every controller (the estimators of issue 13 included) in both loops.
        for (name, lk) in CONTROLLER_NAMES
            .iter()
            .flat_map(|n| [(*n, LoopKind::Paper), (*n, LoopKind::Direct)])
        {
            let mut sim = sc.build().unwrap();
            let mut settings = ControlSettings::default();
            settings.controller.loop_kind = lk;
            let mut c =
                build_controller_with(name, sim.plant().nominal(), sc.control_dt, &settings)
                    .unwrap();
            // first step outside the count (lazy one-time setup is allowed at construction only,
            // but the count starts after step 0 to be explicit about what is measured)
            sim.step(&mut c).unwrap();
            let before = ALLOCS.load(Ordering::SeqCst);
            ON.with(|c| c.set(true));
            let mut steps = 0;
            while sim.step(&mut c).unwrap() {
                steps += 1;
            }
            ON.with(|c| c.set(false));
            let after = ALLOCS.load(Ordering::SeqCst);
            println!(
                "{name} {lk:?} noise {noise}: {} allocations in {steps} steps",
                after - before
            );
            counts.push((name, noise, after - before));
        }
    }
    assert!(counts.iter().all(|c| c.2 == 0), "{counts:?}");
}
