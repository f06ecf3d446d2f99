//! The two numbers every parallel pass of the net shares.
//!
//! - [`PARALLEL_THRESHOLD`]: below this many particles a pass runs on one thread (a rayon
//!   fork costs more than it saves).
//! - [`CHUNK`]: reductions (sums of energies, forces on the ball, dot products) add fixed
//!   chunks of this many entries, each in index order, and then the chunks in order, so a sum
//!   has the same bits whatever the thread count. Changing it changes results in the last bits
//!   (not their validity): it is fixed, never derived from the thread count.

use rayon::prelude::*;

/// Below this many particles a pass runs on one thread.
pub const PARALLEL_THRESHOLD: usize = 8192;

/// Whether a pass over `n` particles (or entries) runs in parallel: `n >= PARALLEL_THRESHOLD`.
/// Every pass gives the same bits either way (tests/determinism.rs), so this decides only how
/// fast it is: the one place that compares with the threshold.
#[inline]
#[must_use]
pub fn parallel(n: usize) -> bool {
    n >= PARALLEL_THRESHOLD
}

/// Entries per chunk of a deterministic reduction.
pub const CHUNK: usize = 4096;

/// Six arrays of the same length cut into pieces of `chunk`, one `[piece; 6]` at a time, for
/// rayon (the net's x0, x1, x2, v0, v1, v2 by band, or three outputs and three more by row).
pub(crate) fn par_chunks6<T: Send>(
    s: [&mut [T]; 6],
    chunk: usize,
) -> impl IndexedParallelIterator<Item = [&mut [T]; 6]> {
    let [a, b, c, d, e, f] = s;
    a.par_chunks_mut(chunk)
        .zip(b.par_chunks_mut(chunk))
        .zip(c.par_chunks_mut(chunk))
        .zip(d.par_chunks_mut(chunk))
        .zip(e.par_chunks_mut(chunk))
        .zip(f.par_chunks_mut(chunk))
        .map(|(((((a, b), c), d), e), f)| [a, b, c, d, e, f])
}

/// The same pieces in order, on this thread.
pub(crate) fn chunks6<T>(s: [&mut [T]; 6], chunk: usize) -> impl Iterator<Item = [&mut [T]; 6]> {
    let mut cs = s.map(|s| s.chunks_mut(chunk));
    std::iter::from_fn(move || {
        let [a, b, c, d, e, f] = cs.each_mut().map(|c| c.next());
        Some([a?, b?, c?, d?, e?, f?])
    })
}
