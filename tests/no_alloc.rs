//! The hot path allocates nothing: once its buffers exist, an exact sweep
//! with every parameter (the benchmarked work) makes no heap allocation.

use hpopt::kinematics::{NewtonSettings, SweepWorkspace};
use hpopt::metrics::evaluate_all;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn a_warm_sweep_allocates_nothing() {
    let path = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/five_link.toml"
    ));
    let f = hpopt::config::load_geometry(path).unwrap();
    let s = NewtonSettings::default();
    let mut ws = SweepWorkspace::new();
    let mut rows = Vec::with_capacity(f.sweep.steps);
    ws.solve(&f.geometry, &f.sweep, &s).unwrap();
    evaluate_all(&f.geometry, &ws, &mut rows);
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for _ in 0..3 {
        ws.solve(&f.geometry, &f.sweep, &s).unwrap();
        evaluate_all(&f.geometry, &ws, &mut rows);
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "heap allocations in three warm sweeps");
    assert_eq!(rows.len(), 201);
}
