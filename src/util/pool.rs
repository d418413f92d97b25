//! The rayon pool every parallel stage runs in (`--threads`; default all cores).
use crate::error::{err_as, Error, Result};

pub fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        if t == 0 {
            return Err(Error::Invalid("--threads must be at least 1".into()));
        }
        b = b.num_threads(t);
    }
    b.build()
        .map_err(|e| err_as!(Threads, "cannot start the thread pool: {e}"))
}
