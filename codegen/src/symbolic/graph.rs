//! The expression DAG: nodes in creation order (so operands always precede their users), interned.

use std::collections::HashMap;

/// Index of a node in its [`Graph`].
pub type NodeId = u32;

/// One operation. Constants are stored by their bits (`-0.0` is normalised to `0.0`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant.
    Const(u64),
    /// Element `index` of input argument `arg`.
    Input {
        /// Which argument (0 = `q`, 1 = `v`, …, in the function's order).
        arg: u16,
        /// Element.
        index: u32,
    },
    /// `−a`.
    Neg(NodeId),
    /// `sin a`.
    Sin(NodeId),
    /// `cos a`.
    Cos(NodeId),
    /// `√a`.
    Sqrt(NodeId),
    /// `a + b`.
    Add(NodeId, NodeId),
    /// `a − b`.
    Sub(NodeId, NodeId),
    /// `a · b`.
    Mul(NodeId, NodeId),
    /// `a / b`.
    Div(NodeId, NodeId),
}

impl Node {
    /// The constant's value, if this is a constant.
    pub fn constant(&self) -> Option<f64> {
        match self {
            Node::Const(bits) => Some(f64::from_bits(*bits)),
            _ => None,
        }
    }
    /// The operands.
    pub fn operands(&self) -> impl Iterator<Item = NodeId> {
        let (a, b) = match *self {
            Node::Const(_) | Node::Input { .. } => (None, None),
            Node::Neg(a) | Node::Sin(a) | Node::Cos(a) | Node::Sqrt(a) => (Some(a), None),
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => (Some(a), Some(b)),
        };
        a.into_iter().chain(b)
    }
}

/// A hash-consed expression graph.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Node, NodeId>,
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }
    /// The node with this id.
    #[inline]
    pub fn node(&self, id: NodeId) -> Node {
        self.nodes[id as usize]
    }
    /// All nodes, in creation (topological) order.
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }
    /// The id of `node`, interning it if new (no simplification: see [`super::simplify`]).
    pub fn intern(&mut self, node: Node) -> NodeId {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id = self.nodes.len() as NodeId;
        self.nodes.push(node);
        self.index.insert(node, id);
        id
    }
    /// The constant `value`.
    pub fn constant(&mut self, value: f64) -> NodeId {
        let value = if value == 0.0 { 0.0 } else { value };
        self.intern(Node::Const(value.to_bits()))
    }
    /// The constant's value, if `id` is a constant.
    #[inline]
    pub fn constant_value(&self, id: NodeId) -> Option<f64> {
        self.node(id).constant()
    }
    /// Evaluates the nodes `outputs` for the given inputs (an interpreter, used by tests).
    pub fn evaluate(&self, inputs: &[&[f64]], outputs: &[NodeId]) -> Vec<f64> {
        let mut values = vec![0.0; self.nodes.len()];
        let last = outputs.iter().copied().max().map_or(0, |m| m as usize + 1);
        for (i, node) in self.nodes[..last].iter().enumerate() {
            let v = |a: NodeId| values[a as usize];
            values[i] = match *node {
                Node::Const(bits) => f64::from_bits(bits),
                Node::Input { arg, index } => inputs[arg as usize][index as usize],
                Node::Neg(a) => -v(a),
                Node::Sin(a) => v(a).sin(),
                Node::Cos(a) => v(a).cos(),
                Node::Sqrt(a) => v(a).sqrt(),
                Node::Add(a, b) => v(a) + v(b),
                Node::Sub(a, b) => v(a) - v(b),
                Node::Mul(a, b) => v(a) * v(b),
                Node::Div(a, b) => v(a) / v(b),
            };
        }
        outputs.iter().map(|&o| values[o as usize]).collect()
    }
}
