//! The assembly planner's own work grows with the parts, not with their square, for parts that
//! do not touch (issue 16: 2,000 parts took 2.6 s, 4,000 10 s, 10,000 over 120 s at 1.5 GB,
//! while their simulations are as many as the parts).
//!
//! Measured without a clock: the bytes allocated by the thread that plans. The simulations run
//! on rayon's threads and are not counted; what is counted is the search, the candidates, the
//! contact analysis, the grouping of parts for the checks and the preconditions. Listing every
//! remaining part at every step (the candidates, the set to check, its groups, a bit set of all
//! the parts per group) made that quadratic: 4 times the parts took 12.3 times the bytes.

use aerie::assembly::{self, generate};
use aerie::scene;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting the bytes each thread asks for.
struct Counting;

thread_local! {
    static ALLOCATED: Cell<u64> = const { Cell::new(0) };
}

fn count(bytes: usize) {
    let _ = ALLOCATED.try_with(|a| a.set(a.get() + bytes as u64));
}

// SAFETY: every call is passed on to the system allocator unchanged; the count is a
// thread-local `Cell` with a constant initialiser and no destructor, which never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count(layout.size());
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count(layout.size());
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count(new_size);
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Plans a random stack of `parts` boxes (columns of about 3 boxes that do not touch each
/// other); returns the bytes this thread allocated while planning.
fn planning_bytes(parts: usize) -> u64 {
    let text = generate::random_stack(1, parts);
    let scene = scene::parse(&text, "stack.toml", ".".as_ref()).unwrap();
    let before = ALLOCATED.with(Cell::get);
    let planned = assembly::plan(&scene).unwrap();
    let bytes = ALLOCATED.with(Cell::get) - before;
    assert_eq!(planned.plan.operations.len(), parts);
    // One simulation per part: each removal leaves a column that stands.
    assert_eq!(planned.stats.checks, parts);
    bytes
}

#[test]
fn the_planners_work_grows_linearly_with_parts_that_do_not_touch() {
    let (small, large) = (planning_bytes(300), planning_bytes(1200));
    let ratio = large as f64 / small as f64;
    eprintln!(
        "planning thread allocations: 300 parts {small} B, 1,200 parts {large} B ({ratio:.1}x)"
    );
    // Linear work gives 4x (a little more for sorting); quadratic work gave 12.3x.
    assert!(
        ratio < 6.0,
        "4x the parts took {ratio:.1}x the bytes ({small} -> {large})"
    );
}
