//! Simplification rules applied as each node is built, before it is interned.
//!
//! Every rule is exact in real arithmetic; in floating point, each either is exact too
//! (`x + 0`, `x · 1`, `x + x = 2x`, sign moves, operand order) or changes a rounding by at most
//! one unit in the last place (constant folding, `c₁·(c₂·y) = (c₁c₂)·y`).

// Float comparisons are written as guards (`x if x == 0.0`) on purpose: they read as the rule they
// implement and make the treatment of −0.0 (equal to 0.0) explicit.
#![allow(clippy::redundant_guards)]

use super::graph::{Graph, Node, NodeId};

/// `−a`.
pub fn neg(g: &mut Graph, a: NodeId) -> NodeId {
    match g.node(a) {
        Node::Const(_) => {
            let c = g.constant_value(a).expect("constant");
            g.constant(-c)
        }
        Node::Neg(x) => x,
        Node::Sub(x, y) => g.intern(Node::Sub(y, x)),
        _ => g.intern(Node::Neg(a)),
    }
}

/// The operand under a negation, if `a` is `−x` or a negative constant: `(x, true)`, else `(a, false)`.
fn strip_sign(g: &mut Graph, a: NodeId) -> (NodeId, bool) {
    match g.node(a) {
        Node::Neg(x) => (x, true),
        Node::Const(_) => {
            let c = g.constant_value(a).expect("constant");
            if c < 0.0 {
                (g.constant(-c), true)
            } else {
                (a, false)
            }
        }
        _ => (a, false),
    }
}

fn ordered(a: NodeId, b: NodeId) -> (NodeId, NodeId) {
    if a <= b {
        (a, b)
    } else {
        (b, a)
    }
}

/// `a + b`.
pub fn add(g: &mut Graph, a: NodeId, b: NodeId) -> NodeId {
    match (g.constant_value(a), g.constant_value(b)) {
        (Some(x), Some(y)) => return g.constant(x + y),
        (Some(x), None) if x == 0.0 => return b,
        (None, Some(y)) if y == 0.0 => return a,
        _ => {}
    }
    let (a_abs, a_neg) = strip_sign(g, a);
    let (b_abs, b_neg) = strip_sign(g, b);
    match (a_neg, b_neg) {
        (false, false) if a == b => {
            // x + x = 2·x (exact), so that 2·x − (x + x) folds to 0.
            let two = g.constant(2.0);
            mul(g, two, a)
        }
        (false, false) => {
            let (x, y) = ordered(a, b);
            g.intern(Node::Add(x, y))
        }
        (false, true) => sub(g, a, b_abs),
        (true, false) => sub(g, b, a_abs),
        (true, true) => {
            let s = add(g, a_abs, b_abs);
            neg(g, s)
        }
    }
}

/// `a − b`.
pub fn sub(g: &mut Graph, a: NodeId, b: NodeId) -> NodeId {
    if a == b {
        return g.constant(0.0);
    }
    match (g.constant_value(a), g.constant_value(b)) {
        (Some(x), Some(y)) => return g.constant(x - y),
        (Some(x), None) if x == 0.0 => return neg(g, b),
        (None, Some(y)) if y == 0.0 => return a,
        _ => {}
    }
    let (a_abs, a_neg) = strip_sign(g, a);
    let (b_abs, b_neg) = strip_sign(g, b);
    match (a_neg, b_neg) {
        (false, false) => g.intern(Node::Sub(a, b)),
        (false, true) => add(g, a, b_abs),
        (true, false) => {
            let s = add(g, a_abs, b);
            neg(g, s)
        }
        (true, true) => sub(g, b_abs, a_abs),
    }
}

/// `a · b`.
pub fn mul(g: &mut Graph, a: NodeId, b: NodeId) -> NodeId {
    match (g.constant_value(a), g.constant_value(b)) {
        (Some(x), Some(y)) => return g.constant(x * y),
        (Some(x), _) | (_, Some(x)) if x == 0.0 => return g.constant(0.0),
        (Some(x), None) if x == 1.0 => return b,
        (None, Some(y)) if y == 1.0 => return a,
        (Some(x), None) if x == -1.0 => return neg(g, b),
        (None, Some(y)) if y == -1.0 => return neg(g, a),
        _ => {}
    }
    let (a_abs, a_neg) = strip_sign(g, a);
    let (b_abs, b_neg) = strip_sign(g, b);
    // c₁·(c₂·y) = (c₁c₂)·y.
    let folded = match (g.constant_value(a_abs), g.node(b_abs), g.constant_value(b_abs), g.node(a_abs)) {
        (Some(c1), Node::Mul(p, r), _, _) | (_, _, Some(c1), Node::Mul(p, r)) => {
            match (g.constant_value(p), g.constant_value(r)) {
                (Some(c2), None) => Some((c1 * c2, r)),
                (None, Some(c2)) => Some((c1 * c2, p)),
                _ => None,
            }
        }
        _ => None,
    };
    if let Some((c, y)) = folded {
        let c = g.constant(c);
        let product = mul(g, c, y);
        return if a_neg != b_neg { neg(g, product) } else { product };
    }
    let (x, y) = ordered(a_abs, b_abs);
    let product = g.intern(Node::Mul(x, y));
    if a_neg != b_neg {
        neg(g, product)
    } else {
        product
    }
}

/// `a / b`.
pub fn div(g: &mut Graph, a: NodeId, b: NodeId) -> NodeId {
    match (g.constant_value(a), g.constant_value(b)) {
        (Some(x), Some(y)) => return g.constant(x / y),
        (Some(x), None) if x == 0.0 => return g.constant(0.0),
        (None, Some(y)) if y == 1.0 => return a,
        (None, Some(y)) if y == -1.0 => return neg(g, a),
        _ => {}
    }
    let (a_abs, a_neg) = strip_sign(g, a);
    let (b_abs, b_neg) = strip_sign(g, b);
    let quotient = g.intern(Node::Div(a_abs, b_abs));
    if a_neg != b_neg {
        neg(g, quotient)
    } else {
        quotient
    }
}

/// `sin a`.
pub fn sin(g: &mut Graph, a: NodeId) -> NodeId {
    match g.constant_value(a) {
        Some(x) => g.constant(x.sin()),
        None => g.intern(Node::Sin(a)),
    }
}

/// `cos a`.
pub fn cos(g: &mut Graph, a: NodeId) -> NodeId {
    match g.constant_value(a) {
        Some(x) => g.constant(x.cos()),
        None => g.intern(Node::Cos(a)),
    }
}

/// `√a`.
pub fn sqrt(g: &mut Graph, a: NodeId) -> NodeId {
    match g.constant_value(a) {
        Some(x) => g.constant(x.sqrt()),
        None => g.intern(Node::Sqrt(a)),
    }
}
