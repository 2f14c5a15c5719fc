//! ONNX export of a deterministic actor with its observation normaliser baked in, written by a minimal
//! hand-written protobuf encoder (no ONNX or protobuf dependency).
//!
//! Graph (opset 13, IR version 8): input `obs` `[batch, obs_dim]` f32 → `Sub(obs, obs_mean)` →
//! `Mul(·, obs_scale)` with obs_scale = 1/(σ + eps) (the same f32 constants the Rust forward pass uses) →
//! `Gemm(·, W₀, b₀, transB = 1)` → `Elu(α = 1)` → … → `Gemm` → output `actions` `[batch, action_dim]`, the
//! policy mean. A disabled normaliser exports no Sub/Mul. `batch` is a symbolic dimension.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::Error;
use crate::mlp::Mlp;
use crate::normalizer::EmpiricalNormalizer;

/// ONNX IR version written.
pub const IR_VERSION: u64 = 8;
/// Default-domain opset written.
pub const OPSET: u64 = 13;

/// What the exporter needs of an actor: the mean network and the normaliser.
#[derive(Clone, Debug, PartialEq)]
pub struct ActorExport {
    pub mean: Mlp<f32>,
    pub normalizer: EmpiricalNormalizer,
}

impl ActorExport {
    /// Width of the `obs` input.
    pub fn obs_dim(&self) -> usize {
        self.mean.input_dim()
    }
    /// Width of the `actions` output.
    pub fn action_dim(&self) -> usize {
        self.mean.output_dim()
    }
}

// ---- protobuf wire format -------------------------------------------------------------------------

fn varint(out: &mut Vec<u8>, mut v: u64) {
    while v >= 0x80 {
        out.push((v as u8) | 0x80);
        v >>= 7;
    }
    out.push(v as u8);
}

fn key(out: &mut Vec<u8>, field: u32, wire: u8) {
    varint(out, ((field as u64) << 3) | wire as u64);
}

fn field_varint(out: &mut Vec<u8>, field: u32, v: u64) {
    key(out, field, 0);
    varint(out, v);
}

fn field_bytes(out: &mut Vec<u8>, field: u32, bytes: &[u8]) {
    key(out, field, 2);
    varint(out, bytes.len() as u64);
    out.extend_from_slice(bytes);
}

fn field_str(out: &mut Vec<u8>, field: u32, s: &str) {
    field_bytes(out, field, s.as_bytes());
}

fn field_f32(out: &mut Vec<u8>, field: u32, v: f32) {
    key(out, field, 5);
    out.extend_from_slice(&v.to_le_bytes());
}

// ---- ONNX messages --------------------------------------------------------------------------------

const TENSOR_FLOAT: u64 = 1;
const ATTR_FLOAT: u64 = 1;
const ATTR_INT: u64 = 2;

fn tensor(name: &str, dims: &[usize], data: &[f32]) -> Vec<u8> {
    let mut t = Vec::with_capacity(data.len() * 4 + 64);
    for &d in dims {
        field_varint(&mut t, 1, d as u64);
    }
    field_varint(&mut t, 2, TENSOR_FLOAT);
    field_str(&mut t, 8, name);
    let mut raw = Vec::with_capacity(data.len() * 4);
    for v in data {
        raw.extend_from_slice(&v.to_le_bytes());
    }
    field_bytes(&mut t, 9, &raw);
    t
}

enum Attr<'a> {
    Float(&'a str, f32),
    Int(&'a str, i64),
}

fn node(op: &str, name: &str, inputs: &[&str], output: &str, attrs: &[Attr<'_>]) -> Vec<u8> {
    let mut n = Vec::new();
    for i in inputs {
        field_str(&mut n, 1, i);
    }
    field_str(&mut n, 2, output);
    field_str(&mut n, 3, name);
    field_str(&mut n, 4, op);
    for a in attrs {
        let mut m = Vec::new();
        match a {
            Attr::Float(k, v) => {
                field_str(&mut m, 1, k);
                field_f32(&mut m, 2, *v);
                field_varint(&mut m, 20, ATTR_FLOAT);
            }
            Attr::Int(k, v) => {
                field_str(&mut m, 1, k);
                field_varint(&mut m, 3, *v as u64);
                field_varint(&mut m, 20, ATTR_INT);
            }
        }
        field_bytes(&mut n, 5, &m);
    }
    n
}

/// ValueInfoProto of a float tensor `[batch, width]` with a symbolic batch.
fn value_info(name: &str, width: usize) -> Vec<u8> {
    let mut shape = Vec::new();
    let mut d0 = Vec::new();
    field_str(&mut d0, 2, "batch");
    field_bytes(&mut shape, 1, &d0);
    let mut d1 = Vec::new();
    field_varint(&mut d1, 1, width as u64);
    field_bytes(&mut shape, 1, &d1);
    let mut tensor_type = Vec::new();
    field_varint(&mut tensor_type, 1, TENSOR_FLOAT);
    field_bytes(&mut tensor_type, 2, &shape);
    let mut type_proto = Vec::new();
    field_bytes(&mut type_proto, 1, &tensor_type);
    let mut vi = Vec::new();
    field_str(&mut vi, 1, name);
    field_bytes(&mut vi, 2, &type_proto);
    vi
}

/// The serialised ONNX model of `actor` (see the module docs for the graph).
pub fn actor_onnx_bytes(actor: &ActorExport, graph_name: &str) -> Result<Vec<u8>, Error> {
    let net = &actor.mean;
    let norm = &actor.normalizer;
    if norm.dim() != net.input_dim() {
        return Err(Error::Shape(format!("normaliser has {} features, network input {}", norm.dim(), net.input_dim())));
    }
    if net.params().iter().chain(&norm.mean).chain(&norm.std).any(|v| !v.is_finite()) {
        return Err(Error::NonFinite("actor parameters or normaliser statistics are not finite".into()));
    }
    let mut graph = Vec::new();
    let mut current = "obs".to_string();
    if norm.enabled {
        let scale: Vec<f32> = norm.std.iter().map(|s| 1.0 / (s + norm.eps)).collect();
        field_bytes(&mut graph, 1, &node("Sub", "normalize_sub", &["obs", "obs_mean"], "obs_centered", &[]));
        field_bytes(
            &mut graph,
            1,
            &node("Mul", "normalize_mul", &["obs_centered", "obs_scale"], "obs_normalized", &[]),
        );
        field_bytes(&mut graph, 5, &tensor("obs_mean", &[norm.dim()], &norm.mean));
        field_bytes(&mut graph, 5, &tensor("obs_scale", &[norm.dim()], &scale));
        current = "obs_normalized".into();
    }
    let layers = net.num_layers();
    for l in 0..layers {
        let (i, o) = (net.sizes()[l], net.sizes()[l + 1]);
        let (w, b) = net.layer(l).expect("l < num_layers");
        let (wn, bn) = (format!("layer{l}.weight"), format!("layer{l}.bias"));
        field_bytes(&mut graph, 5, &tensor(&wn, &[o, i], w));
        field_bytes(&mut graph, 5, &tensor(&bn, &[o], b));
        let last = l + 1 == layers;
        let gemm_out = if last { "actions".to_string() } else { format!("layer{l}.linear") };
        field_bytes(
            &mut graph,
            1,
            &node("Gemm", &format!("layer{l}.gemm"), &[&current, &wn, &bn], &gemm_out, &[Attr::Int("transB", 1)]),
        );
        current = gemm_out;
        if !last {
            let act = format!("layer{l}.elu");
            field_bytes(&mut graph, 1, &node("Elu", &act, &[&current], &act, &[Attr::Float("alpha", 1.0)]));
            current = act;
        }
    }
    field_str(&mut graph, 2, graph_name);
    field_bytes(&mut graph, 11, &value_info("obs", net.input_dim()));
    field_bytes(&mut graph, 12, &value_info("actions", net.output_dim()));
    let mut model = Vec::new();
    field_varint(&mut model, 1, IR_VERSION);
    field_str(&mut model, 2, "multi-agent-ppo");
    field_str(&mut model, 3, env!("CARGO_PKG_VERSION"));
    field_bytes(&mut model, 7, &graph);
    let mut opset = Vec::new();
    field_str(&mut opset, 1, "");
    field_varint(&mut opset, 2, OPSET);
    field_bytes(&mut model, 8, &opset);
    Ok(model)
}

/// A named range of a flat vector (observation or action layout).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LayoutEntry {
    pub name: String,
    pub start: usize,
    pub len: usize,
}

/// What a deployment needs next to the network, filled by the caller (units are the caller's, e.g. rad,
/// N·m/rad); `extra` carries anything else (command ranges, scales, noise, …).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PolicyMetadata {
    pub policy_name: String,
    pub observation_layout: Vec<LayoutEntry>,
    pub action_layout: Vec<LayoutEntry>,
    pub joint_order: Vec<String>,
    pub stiffness: Vec<f64>,
    pub damping: Vec<f64>,
    pub default_joint_pos: Vec<f64>,
    /// Policy period in seconds.
    pub policy_dt: Option<f64>,
    pub extra: serde_json::Value,
}

/// The sidecar as written: the caller's metadata plus the model's interface.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolicySidecar {
    pub onnx_file: String,
    pub input: String,
    pub output: String,
    pub obs_dim: usize,
    pub action_dim: usize,
    pub ir_version: u64,
    pub opset: u64,
    /// "the ONNX output is the Gaussian policy's mean; the observation normaliser is inside the graph".
    pub note: String,
    pub metadata: PolicyMetadata,
}

fn check_layout(layout: &[LayoutEntry], dim: usize, what: &str) -> Result<(), Error> {
    if layout.is_empty() {
        return Ok(());
    }
    let mut covered = vec![false; dim];
    for e in layout {
        if e.len == 0 || e.start + e.len > dim {
            return Err(Error::InvalidConfig(format!(
                "{what} entry {:?} [{}, {}) outside 0..{dim}",
                e.name,
                e.start,
                e.start + e.len
            )));
        }
        for c in &mut covered[e.start..e.start + e.len] {
            if *c {
                return Err(Error::InvalidConfig(format!("{what} entry {:?} overlaps another", e.name)));
            }
            *c = true;
        }
    }
    if let Some(gap) = covered.iter().position(|c| !c) {
        return Err(Error::InvalidConfig(format!("{what} does not cover index {gap} of 0..{dim}")));
    }
    Ok(())
}

/// Writes `<stem>.onnx` and `<stem>.json` (the sidecar) into `dir`. The layouts, if given, must tile the
/// observation and action vectors exactly; per-joint lists, if given, must have one entry per joint name.
pub fn export_actor(
    actor: &ActorExport,
    metadata: &PolicyMetadata,
    dir: &Path,
    stem: &str,
) -> Result<PolicySidecar, Error> {
    check_layout(&metadata.observation_layout, actor.obs_dim(), "observation_layout")?;
    check_layout(&metadata.action_layout, actor.action_dim(), "action_layout")?;
    let joints = metadata.joint_order.len();
    for (name, list) in [
        ("stiffness", &metadata.stiffness),
        ("damping", &metadata.damping),
        ("default_joint_pos", &metadata.default_joint_pos),
    ] {
        if !list.is_empty() && list.len() != joints {
            return Err(Error::InvalidConfig(format!("{name} has {} entries for {joints} joints", list.len())));
        }
    }
    let bytes =
        actor_onnx_bytes(actor, if metadata.policy_name.is_empty() { "policy" } else { &metadata.policy_name })?;
    let onnx_file = format!("{stem}.onnx");
    crate::checkpoint::write_atomically(&dir.join(&onnx_file), &bytes)?;
    let sidecar = PolicySidecar {
        onnx_file,
        input: "obs".into(),
        output: "actions".into(),
        obs_dim: actor.obs_dim(),
        action_dim: actor.action_dim(),
        ir_version: IR_VERSION,
        opset: OPSET,
        note: "the output is the Gaussian policy's mean (deterministic action); the observation normaliser is inside the graph".into(),
        metadata: metadata.clone(),
    };
    let json = serde_json::to_vec_pretty(&sidecar).map_err(|e| Error::Format(e.to_string()))?;
    crate::checkpoint::write_atomically(&dir.join(format!("{stem}.json")), &json)?;
    Ok(sidecar)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn varints_and_layout_checks() {
        let mut v = Vec::new();
        varint(&mut v, 300);
        assert_eq!(v, [0xAC, 0x02]);
        let e = |n: &str, s, l| LayoutEntry { name: n.into(), start: s, len: l };
        assert!(check_layout(&[e("a", 0, 2), e("b", 2, 3)], 5, "obs").is_ok());
        assert!(check_layout(&[e("a", 0, 2), e("b", 1, 3)], 5, "obs").is_err());
        assert!(check_layout(&[e("a", 0, 2)], 5, "obs").is_err());
        assert!(check_layout(&[e("a", 0, 6)], 5, "obs").is_err());
    }
}
