//! Work over many independent items, on threads when the `parallel`
//! feature is on (rayon) and in order otherwise; the results are in the
//! items' order and do not depend on the thread count either way.

/// The most threads a run may ask for.
pub const MAX_THREADS: usize = 256;

/// Why cases cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    #[error("--threads {0}: expected 0 (one per core) up to {MAX_THREADS}")]
    Threads(usize),
    #[error("cannot start {0} worker threads: {1}")]
    Pool(usize, String),
}

/// The number of threads `threads` stands for (0: one per core).
pub fn threads_used(threads: usize) -> usize {
    #[cfg(feature = "parallel")]
    {
        if threads == 0 {
            rayon::current_num_threads()
        } else {
            threads
        }
    }
    #[cfg(not(feature = "parallel"))]
    {
        let _ = threads;
        1
    }
}

/// `f(state, item)` for every item, each worker with its own state from
/// `init`, on `threads` threads (0: one per core; without the `parallel`
/// feature, in order on this thread).
pub fn map_items<I, S, T>(
    items: &[I],
    threads: usize,
    init: impl Fn() -> S + Sync + Send,
    f: impl Fn(&mut S, &I) -> T + Sync + Send,
) -> Result<Vec<T>, RunError>
where
    I: Sync,
    T: Send,
{
    if threads > MAX_THREADS {
        return Err(RunError::Threads(threads));
    }
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        let work = || items.par_iter().map_init(&init, &f).collect::<Vec<T>>();
        if threads == 0 {
            Ok(work())
        } else {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| RunError::Pool(threads, e.to_string()))
                .map(|p| p.install(work))
        }
    }
    #[cfg(not(feature = "parallel"))]
    {
        let mut state = init();
        Ok(items.iter().map(|i| f(&mut state, i)).collect())
    }
}

/// `f(item)` for every item, in the items' order: on rayon's threads with
/// the `parallel` feature, in order on this thread without it. For work
/// that cannot fail in a thread-count-dependent way (rendering, formatting).
pub fn map_ordered<I, T>(items: &[I], f: impl Fn(&I) -> T + Sync + Send) -> Vec<T>
where
    I: Sync,
    T: Send,
{
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        items.par_iter().map(f).collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        items.iter().map(f).collect()
    }
}
