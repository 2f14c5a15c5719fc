//! Which products the emitter writes as multiply-adds: `a·b + c`, `a·b − c` and `c − a·b`, as
//! `mul_add(a, b, ±c)` / `mul_add(−a, b, c)` (the generated crate's `mul_add` module: a fused
//! multiply-add with its feature `fma`, else the plain `a * b + c`, bitwise the unfused graph).
//!
//! A product is fused when **every** use of it is an addition or subtraction that fuses it (as gcc's
//! `-ffp-contract=fast` decides): the multiplication then disappears and each of its users becomes one
//! multiply-add. A product that is also an output, or read by anything else (another product, a
//! division, a square root, …), stays a multiplication. Where both operands of a sum are fusable
//! products, the one created later is fused, so that the earlier one (ready sooner) is the addend.

use crate::symbolic::{Function, Node, NodeId};

/// One fused multiply-add: `sign_product · a · b + sign_addend · c`, where `product` is the node `a · b`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MulAdd {
    /// The product node `a · b` (emitted too: the unfused build adds it, the fused one leaves it dead).
    pub product: NodeId,
    /// First factor.
    pub a: NodeId,
    /// Second factor.
    pub b: NodeId,
    /// Addend.
    pub c: NodeId,
    /// Whether the product is subtracted (`c − a·b`).
    pub negate_product: bool,
    /// Whether the addend is subtracted (`a·b − c`).
    pub negate_addend: bool,
}

/// The fusions of a function's live graph.
#[derive(Clone, Debug)]
pub struct Fusions {
    /// Per node: the multiply-add it is emitted as (additions and subtractions only).
    pub mul_add: Vec<Option<MulAdd>>,
    /// Per node: whether it is a product that every user fuses and that is not emitted on its own
    /// (see [`fusions`]'s `keep_products`).
    pub fused_away: Vec<bool>,
    /// Whether the fused products are emitted as variables of their own (then read by the
    /// multiply-adds as `product`).
    pub keep_products: bool,
}

impl Fusions {
    /// The operand nodes the emitted statement of `id` reads: the multiply-add's three, else the node's own.
    pub fn operands(&self, f: &Function, id: usize) -> Vec<NodeId> {
        match self.mul_add[id] {
            Some(m) if self.keep_products => vec![m.product, m.a, m.b, m.c],
            Some(m) => vec![m.a, m.b, m.c],
            None => f.graph.node(id as NodeId).operands().collect(),
        }
    }
    /// Number of multiply-adds.
    pub fn count(&self) -> usize {
        self.mul_add.iter().filter(|m| m.is_some()).count()
    }
}

/// Decides the fusions of `f` (live nodes only; `live` is `f.live()`). With `keep_products`, every
/// fused product is still emitted where the graph computes it (the default build adds it; the fused
/// build leaves it dead); without, the products exist only inside the multiply-adds.
pub fn fusions(f: &Function, live: &[bool], keep_products: bool) -> Fusions {
    let nodes = f.graph.nodes();
    let n = nodes.len();
    let is_sum = |node: &Node| matches!(node, Node::Add(..) | Node::Sub(..));
    // A product is a candidate while every one of its uses is a sum.
    let mut candidate: Vec<bool> =
        nodes.iter().zip(live).map(|(node, &l)| l && matches!(node, Node::Mul(..))).collect();
    for o in &f.outputs {
        for &id in &o.nodes {
            candidate[id as usize] = false;
        }
    }
    let mut users: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, node) in nodes.iter().enumerate() {
        if !live[i] {
            continue;
        }
        for a in node.operands() {
            let a = a as usize;
            users[a].push(i);
            if !is_sum(node) {
                candidate[a] = false;
            }
        }
    }
    // Each sum picks one candidate operand; a candidate that some user did not pick stops being one.
    // Candidates only disappear, so this ends (in practice after two or three rounds).
    let mut choice: Vec<Option<usize>> = vec![None; n];
    loop {
        for (i, node) in nodes.iter().enumerate() {
            if !live[i] || !is_sum(node) {
                continue;
            }
            choice[i] = node.operands().map(|a| a as usize).filter(|&a| candidate[a]).max();
        }
        let mut changed = false;
        for m in 0..n {
            if candidate[m] && users[m].iter().any(|&u| choice[u] != Some(m)) {
                candidate[m] = false;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let mut mul_add = vec![None; n];
    for (i, node) in nodes.iter().enumerate() {
        let Some(m) = choice[i] else { continue };
        let Node::Mul(a, b) = nodes[m] else { unreachable!("only products are candidates") };
        let m = m as NodeId;
        mul_add[i] = Some(match *node {
            Node::Add(x, y) => {
                MulAdd { product: m, a, b, c: if x == m { y } else { x }, negate_product: false, negate_addend: false }
            }
            Node::Sub(x, y) if x == m => MulAdd { product: m, a, b, c: y, negate_product: false, negate_addend: true },
            Node::Sub(x, _) => MulAdd { product: m, a, b, c: x, negate_product: true, negate_addend: false },
            _ => unreachable!("only sums choose a product"),
        });
    }
    if keep_products {
        candidate.iter_mut().for_each(|c| *c = false);
    }
    Fusions { mul_add, fused_away: candidate, keep_products }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::{record, Output, Sym};

    fn function(body: impl FnOnce(&[Sym]) -> Vec<Sym>) -> Function {
        let (graph, outputs) = record(|| {
            let x = Sym::inputs(0, 4);
            body(&x)
        });
        Function {
            name: "t".into(),
            doc: String::new(),
            inputs: vec![("x".into(), 4, "N".into())],
            outputs: vec![Output {
                name: "out".into(),
                rows: 1,
                cols: outputs.len(),
                is_matrix: false,
                size_names: [None, None],
                nodes: outputs.iter().map(|s| s.0).collect(),
            }],
            graph,
        }
    }

    #[test]
    fn sums_of_products_fuse_and_the_product_disappears() {
        let f = function(|x| vec![x[0] * x[1] + x[2], x[2] - x[0] * x[3], x[1] * x[3] - x[0]]);
        let fu = fusions(&f, &f.live(), false);
        assert_eq!(fu.count(), 3);
        assert_eq!(fu.fused_away.iter().filter(|&&b| b).count(), 3);
        let signs: Vec<(bool, bool)> = f.outputs[0]
            .nodes
            .iter()
            .map(|&o| {
                let m = fu.mul_add[o as usize].expect("fused");
                (m.negate_product, m.negate_addend)
            })
            .collect();
        assert_eq!(signs, [(false, false), (true, false), (false, true)]);
    }

    #[test]
    fn a_product_with_another_use_stays() {
        // x0·x1 is also an output, x1·x2 also feeds a product: neither fuses.
        let f = function(|x| {
            let p = x[0] * x[1];
            let r = x[1] * x[2];
            vec![p + x[3], p, r + x[0], r * x[3]]
        });
        let fu = fusions(&f, &f.live(), false);
        assert_eq!(fu.count(), 0);
        assert!(!fu.fused_away.iter().any(|&b| b));
    }

    #[test]
    fn a_product_every_sum_uses_fuses_into_each() {
        let f = function(|x| {
            let p = x[0] * x[1];
            vec![p + x[2], x[3] - p]
        });
        let fu = fusions(&f, &f.live(), false);
        assert_eq!(fu.count(), 2);
        assert_eq!(fu.fused_away.iter().filter(|&&b| b).count(), 1);
    }

    #[test]
    fn of_two_products_the_later_is_fused() {
        let f = function(|x| {
            let p = x[0] * x[1];
            let r = x[2] * x[3];
            vec![p + r]
        });
        let fu = fusions(&f, &f.live(), false);
        let m = fu.mul_add[f.outputs[0].nodes[0] as usize].expect("fused");
        assert_eq!(m.c, f.graph.nodes().iter().position(|n| matches!(n, Node::Mul(..))).unwrap() as NodeId);
        assert_eq!(fu.fused_away.iter().filter(|&&b| b).count(), 1);
    }
}
