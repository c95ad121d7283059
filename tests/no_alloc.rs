//! The hot path allocates nothing: once its buffers exist, an exact sweep
//! with every metric of the catalogue (the benchmarked work) makes no heap
//! allocation, for every family.

use hpopt::kinematics::{GridWorkspace, NewtonSettings, SweepSpec, SweepWorkspace};
use hpopt::metrics::{evaluate_all, evaluate_groups, Groups, Metric};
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
        let mut grid = GridWorkspace::new();
        let (travel, rack) = (
            SweepSpec {
                min: -60.0,
                max: 60.0,
                steps: 13,
            },
            SweepSpec {
                min: -20.0,
                max: 20.0,
                steps: 9,
            },
        );
        let steers = f.geometry.rack().is_some();
        if steers {
            grid.solve(&f.geometry, &travel, &rack, &s)
                .expect("grid solves");
        }
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        COUNTING.with(|c| c.set(true));
        let camber_toe = Groups::of(&[Metric::Camber, Metric::Toe]);
        for _ in 0..3 {
            ws.solve(&f.geometry, &f.sweep, &s).expect("solves");
            evaluate_all(&f.geometry, &ws.states, &mut rows);
            // The pose-only path of a study of camber and toe.
            ws.solve_for(&f.geometry, &f.sweep, &s, camber_toe.need())
                .expect("solves");
            evaluate_groups(&f.geometry, &ws.states, camber_toe, &mut rows);
        }
        if steers {
            grid.solve(&f.geometry, &travel, &rack, &s)
                .expect("grid solves");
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
