//! Element-wise loops over large batches, split across rayon's pool when they are big enough to pay for it.
//! Chunks have a fixed size, so results never depend on the thread count or scheduling.

use rayon::prelude::*;

/// Below this many elements a loop runs on the calling thread.
pub const PARALLEL_THRESHOLD: usize = 1 << 16;
/// Elements per rayon task.
pub const CHUNK: usize = 1 << 14;

/// Applies `f` to every element of `data` (in parallel for large slices).
pub fn map_in_place<T: Send, F: Fn(&mut T) + Sync>(data: &mut [T], f: F) {
    if data.len() < PARALLEL_THRESHOLD {
        data.iter_mut().for_each(f);
    } else {
        data.par_chunks_mut(CHUNK).for_each(|c| c.iter_mut().for_each(&f));
    }
}

/// Runs `f(row_index, row)` on each row of a row-major matrix with rows of `width` elements.
pub fn for_each_row<T: Send, F: Fn(usize, &mut [T]) + Sync>(data: &mut [T], width: usize, f: F) {
    if width == 0 {
        return;
    }
    if data.len() < PARALLEL_THRESHOLD {
        data.chunks_exact_mut(width).enumerate().for_each(|(i, r)| f(i, r));
    } else {
        let rows_per_task = (CHUNK / width).max(1);
        data.par_chunks_mut(rows_per_task * width).enumerate().for_each(|(t, block)| {
            block.chunks_exact_mut(width).enumerate().for_each(|(i, r)| f(t * rows_per_task + i, r))
        });
    }
}
