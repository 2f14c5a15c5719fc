//! Evaluate the reference algorithms on states given as JSON (`cargo xtask eval`), and describe a model
//! (`cargo xtask model`). Used by people debugging a robot and by the Pinocchio cross-check.

use crate::algorithms::{aba::aba, centroidal, centroidal_derivative, com, crba, rnea::rnea, Matrix};
use crate::model::Model;
use serde::{Deserialize, Serialize};

/// Input: one list per quantity, one entry per state. `v`, `a` and `tau` may be omitted (zeros).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct States {
    /// Configurations, each of length `nq`.
    pub q: Vec<Vec<f64>>,
    /// Velocities, each of length `nv`.
    #[serde(default)]
    pub v: Vec<Vec<f64>>,
    /// Accelerations (RNEA input), each of length `nv`.
    #[serde(default)]
    pub a: Vec<Vec<f64>>,
    /// Generalized forces (ABA input), each of length `nv`.
    #[serde(default)]
    pub tau: Vec<Vec<f64>>,
}

/// Output for one state.
#[derive(Debug, Serialize)]
pub struct Evaluation {
    /// `A_G(q)`, 6 × nv, rows `[linear; angular]`.
    pub centroidal_map: Matrix<f64>,
    /// `Ȧ_G(q, v)`, 6 × nv.
    pub centroidal_map_time_variation: Matrix<f64>,
    /// `h_G(q, v)` = `[linear; angular]`.
    pub centroidal_momentum: [f64; 6],
    /// Whole-body CoM, world frame.
    pub center_of_mass: [f64; 3],
    /// `M(q)`, nv × nv, full.
    pub mass_matrix: Matrix<f64>,
    /// `RNEA(q, v, a)`.
    pub rnea: Vec<f64>,
    /// `ABA(q, v, tau)`.
    pub aba: Vec<f64>,
}

/// The most velocity coordinates `eval` takes: the mass matrix alone is `nv²` numbers per state.
pub const MAX_NV: usize = 2048;
/// The most output numbers of one `eval` (states × nv², about 1 GiB as f64, more as JSON text).
pub const MAX_OUTPUT_NUMBERS: usize = 1 << 27;

/// Checks the shapes and values of the states; returns the number of states.
pub fn validate(model: &Model, s: &States) -> Result<usize, String> {
    let n = s.q.len();
    if model.nv > MAX_NV {
        return Err(format!(
            "the model has {} velocity coordinates, at most {MAX_NV} are evaluated (the mass matrix alone is nv² = {} numbers per state)",
            model.nv,
            model.nv * model.nv
        ));
    }
    let per_state = model.nv * (model.nv + 14) + 9;
    if n.saturating_mul(per_state) > MAX_OUTPUT_NUMBERS {
        return Err(format!(
            "{n} states × {per_state} output numbers each is more than {MAX_OUTPUT_NUMBERS}: split the states into several files"
        ));
    }
    for (name, list, len) in
        [("q", &s.q, model.nq), ("v", &s.v, model.nv), ("a", &s.a, model.nv), ("tau", &s.tau, model.nv)]
    {
        if name != "q" && !list.is_empty() && list.len() != n {
            return Err(format!("\"{name}\" has {} states but \"q\" has {n}", list.len()));
        }
        for (i, x) in list.iter().enumerate() {
            if x.len() != len {
                return Err(format!("\"{name}\"[{i}] has {} entries, the model needs {len}", x.len()));
            }
            if let Some(k) = x.iter().position(|e| !e.is_finite()) {
                return Err(format!("\"{name}\"[{i}][{k}] is not a finite number"));
            }
        }
    }
    for (i, q) in s.q.iter().enumerate() {
        let norm = (q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]).sqrt();
        if (norm - 1.0).abs() > 1e-9 {
            return Err(format!(
                "\"q\"[{i}]: the base quaternion q[3..7] has norm {norm}, it must be a unit quaternion"
            ));
        }
    }
    Ok(n)
}

/// Evaluates every reference algorithm at every state. A result that is not finite (finite inputs
/// so large that the dynamics overflow, e.g. `v = 1e300`) is an error naming the state and the
/// output, never a `null` in the JSON.
pub fn evaluate(model: &Model, s: &States) -> Result<Vec<Evaluation>, String> {
    let n = validate(model, s)?;
    let zeros = vec![0.0; model.nv];
    let pick = |list: &Vec<Vec<f64>>, i: usize| -> Vec<f64> { list.get(i).cloned().unwrap_or_else(|| zeros.clone()) };
    let out: Vec<Evaluation> = (0..n)
        .map(|i| {
            let q = &s.q[i];
            let (v, a, tau) = (pick(&s.v, i), pick(&s.a, i), pick(&s.tau, i));
            let (map, rate) = centroidal_derivative::centroidal_map_and_time_variation(model, q, &v);
            let h = centroidal::centroidal_momentum(model, q, &v);
            Evaluation {
                centroidal_map: map,
                centroidal_map_time_variation: rate,
                centroidal_momentum: h.to_array(),
                center_of_mass: com::center_of_mass(model, q).0,
                mass_matrix: crba::mass_matrix(model, q),
                rnea: rnea(model, q, &v, &a),
                aba: aba(model, q, &v, &tau),
            }
        })
        .collect();
    for (i, e) in out.iter().enumerate() {
        if let Some(name) = e.first_non_finite() {
            return Err(format!(
                "state {i}: `{name}` is not finite (the state's values are finite but so large that the dynamics overflow)"
            ));
        }
    }
    Ok(out)
}

impl Evaluation {
    /// The name of the first output holding NaN or an infinity.
    pub fn first_non_finite(&self) -> Option<&'static str> {
        let all = |xs: &[f64]| xs.iter().all(|x| x.is_finite());
        let matrix = |m: &Matrix<f64>| m.iter().all(|row| all(row));
        [
            ("centroidal_map", matrix(&self.centroidal_map)),
            ("centroidal_map_time_variation", matrix(&self.centroidal_map_time_variation)),
            ("centroidal_momentum", all(&self.centroidal_momentum)),
            ("center_of_mass", all(&self.center_of_mass)),
            ("mass_matrix", matrix(&self.mass_matrix)),
            ("rnea", all(&self.rnea)),
            ("aba", all(&self.aba)),
        ]
        .into_iter()
        .find(|(_, ok)| !ok)
        .map(|(name, _)| name)
    }
}

/// A joint as described by `cargo xtask model`.
#[derive(Debug, Serialize)]
pub struct JointSummary {
    /// URDF name.
    pub name: String,
    /// `revolute`, `continuous` or `prismatic`.
    pub kind: &'static str,
    /// Unit axis in the joint frame.
    pub axis: [f64; 3],
    /// Index in `q`.
    pub idx_q: usize,
    /// Index in `v`.
    pub idx_v: usize,
    /// Armature [kg·m²].
    pub armature: f64,
    /// Lower position limit.
    pub lower: Option<f64>,
    /// Upper position limit.
    pub upper: Option<f64>,
    /// Velocity limit.
    pub velocity: Option<f64>,
    /// Effort limit.
    pub effort: Option<f64>,
}

/// A frame as described by `cargo xtask model`.
#[derive(Debug, Serialize)]
pub struct FrameSummary {
    /// URDF link name.
    pub name: String,
    /// Name of the body (the link carrying the joint) it is attached to.
    pub body: String,
    /// Position in the body frame [m].
    pub translation: [f64; 3],
}

/// What `cargo xtask model` prints.
#[derive(Debug, Serialize)]
pub struct ModelSummary {
    /// URDF robot name.
    pub name: String,
    /// Configuration size.
    pub nq: usize,
    /// Velocity size.
    pub nv: usize,
    /// Total mass [kg].
    pub total_mass: f64,
    /// Joints in order.
    pub joints: Vec<JointSummary>,
    /// Named frames.
    pub frames: Vec<FrameSummary>,
}

/// The summary of a model.
pub fn summarize(model: &Model) -> ModelSummary {
    ModelSummary {
        name: model.name.clone(),
        nq: model.nq,
        nv: model.nv,
        total_mass: model.total_mass(),
        joints: model
            .joints()
            .map(|j| JointSummary {
                name: j.name.clone(),
                kind: j.kind.urdf_name(),
                axis: j.kind.axis().0,
                idx_q: j.idx_q,
                idx_v: j.idx_v,
                armature: j.armature,
                lower: j.limits.lower,
                upper: j.limits.upper,
                velocity: j.limits.velocity,
                effort: j.limits.effort,
            })
            .collect(),
        frames: model
            .frames
            .iter()
            .map(|f| FrameSummary {
                name: f.name.clone(),
                body: model.bodies[f.body].name.clone(),
                translation: f.placement.translation.0,
            })
            .collect(),
    }
}
