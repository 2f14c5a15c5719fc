//! `trainer export --firmware DIR`: a trained policy as a `no_std` Rust crate of `f32` constants (no heap, no
//! parsing at run time) for the control step ([`humanoid_control`]): both actors' layer sizes, normaliser
//! (`μ` and `1/(σ + ε)`, the trainer's arithmetic) and flat parameters, the default pose, the action scale and
//! the gait's step period. The firmware links it and builds its `humanoid_control::Policy` from it.

use crate::env::HumanoidEnv;
use crate::policy::Policies;
use humanoid_control::{ObsTerm, ARM_ACTOR_TERMS, ARM_ORDER, LEG_ACTOR_TERMS, LEG_ORDER};
use multi_agent_ppo::onnx::ActorExport;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The package name [`write_firmware_crate`] uses unless told otherwise.
pub const DEFAULT_CRATE_NAME: &str = "humanoid-policy";

/// The actors of `checkpoint` in the control step's layout: `(leg, arm)`, the arm `None` for a fixed-arms
/// policy. Errors for variants whose actors the control step does not run (centralised or single-agent actors).
fn control_step_actors(policies: &Policies, env: &HumanoidEnv) -> Result<(ActorExport, Option<ActorExport>), String> {
    let agents = env.agents();
    let terms = |i: usize| agents[i].actor.terms.iter().map(|t| t.term).collect::<Vec<ObsTerm>>();
    let joints = |i: usize| agents[i].action_joints.clone();
    let is_leg = |i: usize| terms(i) == LEG_ACTOR_TERMS && joints(i) == LEG_ORDER;
    let is_arm = |i: usize| terms(i) == ARM_ACTOR_TERMS && joints(i) == ARM_ORDER;
    match agents.len() {
        1 if is_leg(0) => Ok((policies.models[0].actor_export(), None)),
        2 if is_leg(0) && is_arm(1) => Ok((policies.models[0].actor_export(), Some(policies.models[1].actor_export()))),
        _ => Err(format!(
            "variant {:?}: the control step runs a leg actor (49 → 10) and an optional arm actor (41 → 8) — \
             ctde, dtde, no_cam or fixed_arms; this policy's actors are {}",
            env.variant(),
            agents
                .iter()
                .map(|a| format!("{} ({} → {})", a.name, a.actor.dim(), a.num_actions()))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    }
}

/// `[x, y, …]` with every value written so that it reads back to the same `f32` bits.
fn float_list(values: &[f32]) -> Result<String, String> {
    let mut s = String::with_capacity(values.len() * 14);
    s.push('[');
    for (i, v) in values.iter().enumerate() {
        if !v.is_finite() {
            return Err(format!("non-finite value {v} at index {i}"));
        }
        if i > 0 {
            s.push_str(if i % 8 == 0 { ",\n    " } else { ", " });
        }
        write!(s, "{v:?}").expect("writing to a String");
    }
    s.push(']');
    Ok(s)
}

/// The actor's flat parameters with every layer's weight in the control step's packed order
/// ([`humanoid_control::pack_weights`]; biases unchanged).
fn packed_params(a: &ActorExport) -> Result<Vec<f32>, String> {
    let mut out = Vec::with_capacity(a.mean.params().len());
    for l in 0..a.mean.num_layers() {
        let (w, b) = a.mean.layer(l).ok_or("layer index")?;
        let (inputs, outputs) = (a.mean.sizes()[l], a.mean.sizes()[l + 1]);
        let mut packed = vec![0.0f32; w.len()];
        humanoid_control::pack_weights(w, inputs, outputs, &mut packed).map_err(|e| format!("layer {l}: {e}"))?;
        out.extend_from_slice(&packed);
        out.extend_from_slice(b);
    }
    Ok(out)
}

/// The `mod NAME { … }` of one actor (`present == false`: empty arrays).
fn actor_module(name: &str, actor: Option<&ActorExport>) -> Result<String, String> {
    let (sizes, mean, scale, params) = match actor {
        Some(a) => {
            let n = &a.normalizer;
            let (mean, scale): (Vec<f32>, Vec<f32>) = if n.enabled {
                (n.mean.clone(), n.std.iter().map(|s| 1.0 / (s + n.eps)).collect())
            } else {
                (vec![0.0; n.dim()], vec![1.0; n.dim()])
            };
            (a.mean.sizes().to_vec(), mean, scale, packed_params(a)?)
        }
        None => (Vec::new(), Vec::new(), Vec::new(), Vec::new()),
    };
    let sizes_text = sizes.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ");
    let ctx = |what: &str, e: String| format!("{name} actor {what}: {e}");
    Ok(format!(
        "/// The {name} actor{absent}.\n#[rustfmt::skip]\npub mod {name} {{\n    /// Whether the policy has this actor.\n    pub const PRESENT: bool = {present};\n    \
         /// `[inputs, hidden…, outputs]`.\n    pub const SIZES: [usize; {ns}] = [{sizes_text}];\n    \
         /// The observation normaliser's mean `μ`.\n    pub static OBS_MEAN: [f32; {ni}] = {mean};\n    \
         /// The normaliser's `1 / (σ + ε)`.\n    pub static OBS_SCALE: [f32; {ni}] = {scale};\n    \
         /// Every layer's weight in `humanoid_control::pack_weights` order, then its bias.\n    pub static PARAMS: [f32; {np}] = {params};\n}}\n",
        absent = if actor.is_none() { " (absent: a fixed-arms policy)" } else { "" },
        present = actor.is_some(),
        ns = sizes.len(),
        ni = mean.len(),
        np = params.len(),
        mean = float_list(&mean).map_err(|e| ctx("normaliser mean", e))?,
        scale = float_list(&scale).map_err(|e| ctx("normaliser scale", e))?,
        params = float_list(&params).map_err(|e| ctx("parameters", e))?,
    ))
}

/// The crate's `src/lib.rs` for the actors of `checkpoint` (`label`: how the checkpoint is named in the header).
pub fn firmware_crate_source(checkpoint: &Path, label: &str, env: &HumanoidEnv) -> Result<String, String> {
    let policies = Policies::load(checkpoint, env)?;
    let (leg, arm) = control_step_actors(&policies, env)?;
    let sim = env.simulator().config();
    let default_pose: Vec<f32> = env.default_pose().iter().map(|&x| x as f32).collect();
    let mut s = String::new();
    writeln!(
        s,
        "//! A trained policy as constants for `humanoid-control` (no heap, no parsing at run time): written by\n\
         //! `trainer export --checkpoint {label} --firmware DIR`, do not edit. Iteration {it}, variant `{variant}`.\n\
         //!\n\
         //! ```ignore\n\
         //! let leg = humanoid_control::Actor::new(&leg::SIZES, &leg::OBS_MEAN, &leg::OBS_SCALE, &leg::PARAMS)?;\n\
         //! let arm = if arm::PRESENT {{ Some(humanoid_control::Actor::new(&arm::SIZES, &arm::OBS_MEAN, &arm::OBS_SCALE, &arm::PARAMS)?) }} else {{ None }};\n\
         //! let policy = humanoid_control::Policy::new(leg, arm, DEFAULT_JOINT_POS, ACTION_SCALE, STEP_PERIOD)?;\n\
         //! ```\n\
         #![no_std]\n\n\
         /// The training variant.\npub const VARIANT: &str = \"{variant}\";\n\
         /// Training iterations of the checkpoint.\npub const ITERATION: usize = {it};\n\
         /// Joint target = default pose + `ACTION_SCALE`·action.\npub const ACTION_SCALE: f32 = {scale:?};\n\
         /// Policy steps per footstep (the gait clock).\npub const STEP_PERIOD: u32 = {period};\n\
         /// Policy period [s].\npub const POLICY_DT: f32 = {dt:?};\n\
         /// Default joint positions (action offsets) [rad], generated crate's joint order.\n\
         #[rustfmt::skip]\npub const DEFAULT_JOINT_POS: [f32; {nj}] = {pose};\n",
        label = label,
        it = policies.iteration,
        variant = serde_json::to_value(env.variant()).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default(),
        scale = sim.action_scale as f32,
        period = env.config().task.step_period,
        dt = env.policy_dt() as f32,
        nj = default_pose.len(),
        pose = float_list(&default_pose)?,
    )
    .expect("writing to a String");
    s.push_str(&actor_module("leg", Some(&leg))?);
    s.push_str(&actor_module("arm", arm.as_ref())?);
    Ok(s)
}

/// Writes the crate (`Cargo.toml`, `src/lib.rs`) into `dir`, package `name`; returns the files written.
pub fn write_firmware_crate(
    checkpoint: &Path,
    label: &str,
    env: &HumanoidEnv,
    dir: &Path,
    name: &str,
) -> Result<Vec<PathBuf>, String> {
    let valid = !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    if !valid {
        return Err(format!("--name {name:?}: a package name is ASCII letters, digits, '-' and '_'"));
    }
    let source = firmware_crate_source(checkpoint, label, env)?;
    let manifest = format!(
        "# Written by `trainer export --firmware`: a trained policy as f32 constants for humanoid-control. Do not edit.\n\
         [package]\nname = \"{name}\"\nversion = \"0.1.0\"\nedition = \"2021\"\npublish = false\n\
         description = \"A trained policy's actors as f32 constants (no_std), for humanoid-control\"\n\n[dependencies]\n"
    );
    let src = dir.join("src");
    std::fs::create_dir_all(&src).map_err(|e| format!("creating {}: {e}", src.display()))?;
    let files = [(dir.join("Cargo.toml"), manifest), (src.join("lib.rs"), source)];
    for (path, text) in &files {
        std::fs::write(path, text).map_err(|e| format!("writing {}: {e}", path.display()))?;
    }
    Ok(files.into_iter().map(|(p, _)| p).collect())
}
