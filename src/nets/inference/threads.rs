//! libtorch thread-pool settings. The main crate runs inference inside rayon workers on a
//! 2-core machine, so each libtorch call must stay on its calling thread (1 intra-op thread),
//! otherwise every rayon worker would fan out into libtorch's own pool and oversubscribe.
use crate::error::{err_as, Result};

/// Sets libtorch's intra-op thread count (threads used inside one op, e.g. a GEMM).
pub fn set_intra_op_threads(n: usize) -> Result<()> {
    let n = i32::try_from(n.max(1)).map_err(|_| err_as!(Threads, "thread count {n} too large"))?;
    // tch panics on libtorch errors here; convert to an error instead.
    std::panic::catch_unwind(|| tch::set_num_threads(n))
        .map_err(|_| err_as!(Threads, "libtorch refused set_num_threads({n})"))
}

/// Sets libtorch's inter-op pool size. libtorch allows this only once and only before any
/// parallel work has run; later calls return an error rather than aborting.
pub fn set_inter_op_threads(n: usize) -> Result<()> {
    let n = i32::try_from(n.max(1)).map_err(|_| err_as!(Threads, "thread count {n} too large"))?;
    if tch::get_num_interop_threads() == n {
        return Ok(());
    }
    std::panic::catch_unwind(|| tch::set_num_interop_threads(n)).map_err(|_| {
        err_as!(Threads, "libtorch refused set_num_interop_threads({n}); it must be called before any torch work")
    })
}

/// One intra-op and (if still possible) one inter-op thread: the setting for running
/// inference from inside rayon workers. Inter-op failure is ignored because it only matters
/// for TorchScript `fork`, which these networks never use.
pub fn configure_for_rayon_workers() -> Result<()> {
    let _ = set_inter_op_threads(1);
    set_intra_op_threads(1)
}
