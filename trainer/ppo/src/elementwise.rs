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

/// Applies `f(a_i, &b_i)` pairwise; `a` and `b` must have the same length (internal invariant).
pub fn zip_in_place<T: Send, U: Sync, F: Fn(&mut T, &U) + Sync>(a: &mut [T], b: &[U], f: F) {
    assert_eq!(a.len(), b.len(), "zip_in_place length mismatch");
    if a.len() < PARALLEL_THRESHOLD {
        a.iter_mut().zip(b).for_each(|(x, y)| f(x, y));
    } else {
        a.par_chunks_mut(CHUNK)
            .zip(b.par_chunks(CHUNK))
            .for_each(|(ca, cb)| ca.iter_mut().zip(cb).for_each(|(x, y)| f(x, y)));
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
            block
                .chunks_exact_mut(width)
                .enumerate()
                .for_each(|(i, r)| f(t * rows_per_task + i, r))
        });
    }
}

/// Runs `f` on consecutive chunks of `data` (in parallel for large slices); for kernels that vectorise
/// over a slice.
pub fn for_each_chunk<T: Send, F: Fn(&mut [T]) + Sync>(data: &mut [T], f: F) {
    if data.len() < PARALLEL_THRESHOLD {
        f(data);
    } else {
        data.par_chunks_mut(CHUNK).for_each(&f);
    }
}
