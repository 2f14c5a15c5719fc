//! A [`Function`]'s graph as JSON, for building the same CasADi SX graph in Python
//! (`tests/casadi/crosscheck.py`): `{"name", "inputs": [[name, len]], "outputs": [[name, rows, cols, [ids]]],
//! "nodes": [[op, a, b] | ["const", value] | ["input", arg, index]]}`, live nodes only, ids renumbered densely.

use crate::symbolic::{Function, Node};
use serde_json::{json, Value};

/// The JSON description of a function.
pub fn function_json(f: &Function) -> Value {
    let live = f.live();
    let mut new_id = vec![u32::MAX; live.len()];
    let mut nodes = Vec::new();
    for (i, node) in f.graph.nodes().iter().enumerate() {
        if !live[i] {
            continue;
        }
        new_id[i] = nodes.len() as u32;
        let id = |a: u32| new_id[a as usize];
        nodes.push(match *node {
            Node::Const(bits) => json!(["const", f64::from_bits(bits)]),
            Node::Input { arg, index } => json!(["input", arg, index]),
            Node::Neg(a) => json!(["neg", id(a)]),
            Node::Sin(a) => json!(["sin", id(a)]),
            Node::Cos(a) => json!(["cos", id(a)]),
            Node::Sqrt(a) => json!(["sqrt", id(a)]),
            Node::Add(a, b) => json!(["add", id(a), id(b)]),
            Node::Sub(a, b) => json!(["sub", id(a), id(b)]),
            Node::Mul(a, b) => json!(["mul", id(a), id(b)]),
            Node::Div(a, b) => json!(["div", id(a), id(b)]),
        });
    }
    let c = f.op_counts();
    json!({
        "name": f.name,
        "inputs": f.inputs.iter().map(|(n, len, _)| json!([n, len])).collect::<Vec<_>>(),
        "outputs": f.outputs.iter().map(|o| json!([o.name, o.rows, o.cols, o.nodes.iter().map(|&n| new_id[n as usize]).collect::<Vec<_>>()])).collect::<Vec<_>>(),
        "nodes": nodes,
        "op_counts": {"total": c.total(), "add": c.add, "mul": c.mul, "div": c.div, "neg": c.neg, "trig": c.trig, "sqrt": c.sqrt},
    })
}
