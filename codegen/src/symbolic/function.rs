//! A recorded function: its graph, named inputs and shaped outputs; dead-code elimination and
//! operation counts.

use super::graph::{Graph, Node, NodeId};

/// An output argument: a vector `[T; cols]` (rows = 1 written as a vector) or a matrix `[[T; cols]; rows]`.
#[derive(Clone, Debug)]
pub struct Output {
    /// Argument name.
    pub name: String,
    /// Rows (1 for a vector).
    pub rows: usize,
    /// Columns (the vector length for a vector).
    pub cols: usize,
    /// Whether it is written as a matrix `[[T; cols]; rows]` (else a vector `[T; cols]`).
    pub is_matrix: bool,
    /// The generated crate's constant naming `rows` and `cols` (e.g. `NV`, `NUM_BODIES`); `None`: a fixed
    /// size, written as the number.
    pub size_names: [Option<&'static str>; 2],
    /// The nodes, row-major.
    pub nodes: Vec<NodeId>,
}

/// A function recorded on symbols.
#[derive(Clone, Debug)]
pub struct Function {
    /// Rust name.
    pub name: String,
    /// Documentation (Markdown), first line a summary.
    pub doc: String,
    /// Input arguments: (name, length, Rust type of the length, e.g. `NQ`).
    pub inputs: Vec<(String, usize, String)>,
    /// Output arguments.
    pub outputs: Vec<Output>,
    /// The graph (may contain dead nodes; see [`Function::live`]).
    pub graph: Graph,
}

/// Operation counts of a function's live nodes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Negations.
    pub neg: usize,
    /// Sines and cosines.
    pub trig: usize,
    /// Square roots.
    pub sqrt: usize,
}

impl OpCounts {
    /// All floating-point operations.
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div + self.neg + self.trig + self.sqrt
    }
}

impl Function {
    /// The live nodes: those the outputs depend on, as a mask over the graph.
    pub fn live(&self) -> Vec<bool> {
        let nodes = self.graph.nodes();
        let mut live = vec![false; nodes.len()];
        for o in &self.outputs {
            for &n in &o.nodes {
                live[n as usize] = true;
            }
        }
        for i in (0..nodes.len()).rev() {
            if live[i] {
                for a in nodes[i].operands() {
                    live[a as usize] = true;
                }
            }
        }
        live
    }
    /// Operation counts of the live nodes.
    pub fn op_counts(&self) -> OpCounts {
        let mut c = OpCounts::default();
        for (node, live) in self.graph.nodes().iter().zip(self.live()) {
            if !live {
                continue;
            }
            match node {
                Node::Add(..) | Node::Sub(..) => c.add += 1,
                Node::Mul(..) => c.mul += 1,
                Node::Div(..) => c.div += 1,
                Node::Neg(..) => c.neg += 1,
                Node::Sin(..) | Node::Cos(..) => c.trig += 1,
                Node::Sqrt(..) => c.sqrt += 1,
                Node::Const(..) | Node::Input { .. } => {}
            }
        }
        c
    }
    /// Evaluates the outputs on `f64` inputs with the graph interpreter (row-major, per output).
    pub fn evaluate(&self, inputs: &[&[f64]]) -> Vec<Vec<f64>> {
        self.outputs.iter().map(|o| self.graph.evaluate(inputs, &o.nodes)).collect()
    }
}
