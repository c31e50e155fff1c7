//! The replanner's steady state on its plan allocates nothing: with thresholds, a crane
//! measured where its plan says is followed, cycle after cycle, with no allocation. A counting
//! allocator (this test binary's global allocator) counts the allocations of the thread that
//! runs each test.
//!
//! What it does not claim: a replan that plans (the crane off its plan) builds its LPs and
//! its trajectory anew, and allocates.

mod common;

use common::example;
use craneplan::planner::replan::{Measured, ReplanStatus, Replanner, Thresholds};
use craneplan::PlanSettings;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// The system allocator, counting this thread's allocations.
struct Counting;

// SAFETY: every call is passed to the system allocator unchanged; the counter is a
// const-initialized thread-local `Cell`, which needs no allocation itself.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

#[test]
fn a_crane_on_its_plan_is_followed_every_cycle_without_allocating() {
    let p = example("paper-simulation");
    let thresholds = Thresholds {
        position: 1e-6,
        velocity: 1e-6,
        swing_angle: 1e-6,
        swing_rate: 1e-6,
    };
    let mut r = Replanner::new(&p, &PlanSettings::default())
        .unwrap()
        .with_thresholds(thresholds);
    assert_eq!(r.replan(&Measured::default()).status, ReplanStatus::Planned);
    let plan = r.plan().unwrap().clone();
    // The measured states of the first 300 cycles, made before counting.
    let states: Vec<Measured> = (1..=300).map(|k| Measured::at_sample(&plan, k)).collect();
    let before = allocations();
    let mut followed = 0;
    for m in &states {
        let answer = r.replan(m);
        followed += usize::from(answer.status == ReplanStatus::Followed);
        assert!(answer.setpoint.is_some());
    }
    let during = allocations() - before;
    assert_eq!(followed, 300, "every cycle followed the plan");
    assert_eq!(during, 0, "{during} allocations in 300 cycles on the plan");
    // The counter counts: a replan off the plan allocates.
    let mut off = Measured::at_sample(&plan, 301);
    off.swing_angle += 1e-3;
    let before = allocations();
    assert_ne!(r.replan(&off).status, ReplanStatus::Followed);
    assert!(allocations() > before);
}
