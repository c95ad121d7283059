//! The hot path allocates nothing: once its buffers exist, an exact sweep
//! with every metric of the catalogue (the benchmarked work) makes no heap
//! allocation, for every family.

use hpopt::kinematics::{NewtonSettings, SweepWorkspace};
use hpopt::metrics::evaluate_all;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Counting is on for this thread only: the test harness's own threads
    /// allocate whenever they like (their output, their timers).
    static COUNTING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.try_with(|c| c.get()).unwrap_or(false) {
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
fn a_warm_sweep_allocates_nothing() {
    for name in ["five_link.toml", "double_wishbone.toml", "macpherson.toml"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("configs")
            .join(name);
        let f = hpopt::config::load_geometry(&path).expect("shipped geometry loads");
        let s = NewtonSettings::default();
        let mut ws = SweepWorkspace::new();
        let mut rows = Vec::with_capacity(f.sweep.steps);
        ws.solve(&f.geometry, &f.sweep, &s).expect("solves");
        evaluate_all(&f.geometry, &ws.states, &mut rows);
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        COUNTING.with(|c| c.set(true));
        for _ in 0..3 {
            ws.solve(&f.geometry, &f.sweep, &s).expect("solves");
            evaluate_all(&f.geometry, &ws.states, &mut rows);
        }
        COUNTING.with(|c| c.set(false));
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(
            after - before,
            0,
            "{name}: heap allocations in three warm sweeps"
        );
        assert_eq!(rows.len(), f.sweep.steps);
    }
}
