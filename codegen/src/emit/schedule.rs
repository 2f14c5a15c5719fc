//! The order in which the emitter writes a function's operations.

use super::fusion::Fusions;
use crate::symbolic::{Function, Node};

/// The emitted operations of `f` (live, not constants or inputs, not fused away), in emission order:
/// the sines and cosines of inputs first (the joint angles' `sincos` calls: every `xmm` register is
/// caller-saved on x86-64, so a call in the middle of the arithmetic spills whatever is live across
/// it), then everything else in the graph's creation order (the algorithm's order).
///
/// Measured with callgrind (x86-64-v3, humanoid, instructions per call, fused multiply-adds):
/// trigonometry first −1 % on A_G (5365 → 5323), ±0.3 % elsewhere. Rejected: a depth-first schedule
/// from the outputs (+4–12 %, A_G 7232 vs 6483, ABA 18071 vs 16428, unfused, earlier generator), and
/// a greedy list schedule that picks the ready operation ending the most live values (ties: the
/// most recently computed operand) — A_G −1 % but Ȧ_G +5 %, h_G +4 %, CRBA +5 % (4575/13130/3522/4100
/// against 4632/12505/3377/3888): LLVM reschedules and allocates registers itself, and on these
/// 2 000–7 000-statement blocks the source order mostly decides where it spills.
pub fn schedule(f: &Function, live: &[bool], fusion: &Fusions) -> Vec<usize> {
    let nodes = f.graph.nodes();
    let is_operation = |n: &Node| !matches!(n, Node::Const(_) | Node::Input { .. });
    let is_trig_of_input = |i: &usize| match nodes[*i] {
        Node::Sin(a) | Node::Cos(a) => !is_operation(&nodes[a as usize]),
        _ => false,
    };
    let (mut order, rest): (Vec<usize>, Vec<usize>) = (0..nodes.len())
        .filter(|&i| live[i] && is_operation(&nodes[i]) && !fusion.fused_away[i])
        .partition(is_trig_of_input);
    order.extend(rest);
    order
}

/// The part of each emitted operation (by position in `operations`) when the function is split into
/// `⌈len / max_per_part⌉` parts: each cut is placed, within a quarter of a part's length of the even
/// split, where the fewest values are live across it (those are what the parts hand on).
pub fn parts(f: &Function, fusion: &Fusions, operations: &[usize], max_per_part: usize) -> Vec<usize> {
    let n = operations.len();
    let parts = n.div_ceil(max_per_part.max(1)).max(1);
    if parts == 1 {
        return vec![0; n];
    }
    let mut position = vec![usize::MAX; f.graph.nodes().len()];
    for (k, &i) in operations.iter().enumerate() {
        position[i] = k;
    }
    // last_use[p]: last position reading the value defined at position p.
    let mut last_use: Vec<usize> = (0..n).collect();
    for (k, &i) in operations.iter().enumerate() {
        for a in fusion.operands(f, i) {
            let p = position[a as usize];
            if p != usize::MAX {
                last_use[p] = last_use[p].max(k);
            }
        }
    }
    // across[k]: values defined before position k and read at k or later.
    let mut diff = vec![0i64; n + 2];
    for (p, &l) in last_use.iter().enumerate() {
        if l > p {
            diff[p + 1] += 1;
            diff[l + 1] -= 1;
        }
    }
    let mut across = vec![0i64; n + 1];
    let mut running = 0;
    for k in 0..=n {
        running += diff[k];
        across[k] = running;
    }
    let window = n / parts / 4;
    let mut cuts = Vec::with_capacity(parts - 1);
    let mut previous = 0;
    for j in 1..parts {
        let ideal = j * n / parts;
        let (lo, hi) = ((ideal - window).max(previous + 1), (ideal + window).min(n - 1));
        let cut = (lo..=hi).min_by_key(|&k| (across[k], k.abs_diff(ideal))).unwrap_or(ideal);
        cuts.push(cut);
        previous = cut;
    }
    let mut part_of = Vec::with_capacity(n);
    let mut part = 0;
    for k in 0..n {
        while part < cuts.len() && k >= cuts[part] {
            part += 1;
        }
        part_of.push(part);
    }
    part_of
}
