//! Recordings for Rerun's viewer (`.rrd`, feature `rerun`): per clip, the robot from the URDF's collision shapes
//! (static geometry on one entity per body, [`humanoid_dynamics::COLLISION_SHAPES`]), each body's world transform
//! per policy step (the generated `body_placements`), the contact forces as arrows (toe and heel points at their
//! positions; the net force on each listed body at its collision shape's centre), the world-z CAM of base / legs /
//! arms ([`cam_decomposition`](crate::task::momentum::cam_decomposition), as the trace records it), the command and
//! the base velocity as time series, and the falls as text events. Timelines: `step` (policy steps) and `sim_time`.
//!
//! Open with `rerun FILE.rrd` (the viewer is not part of this crate).

use super::scene::{body_placements, place, Limb};
use crate::env::HumanoidEnv;
use crate::evaluate::StepRecord;
use humanoid_dynamics::{CollisionGeometry, BODY_NAMES, COLLISION_SHAPES};
use humanoid_sim::{CONTACT_POINT_NAMES, ILLEGAL_CONTACT_BODY_NAMES, NUM_CONTACT_POINTS, NUM_ILLEGAL_CONTACT_BODIES};
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Arrow length per newton [m/N] of the contact forces (the robot's weight, ≈ 250 N, is 0.5 m).
pub const FORCE_SCALE: f64 = 0.002;

/// Colours of base, legs and arms (as in the GIF).
const LIMB_COLOURS: [[u8; 3]; 3] = [[70, 100, 160], [225, 115, 25], [40, 150, 60]];

/// One policy step of environment 0, with the simulator's contact reports.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedStep {
    /// The trace's record (time, command, velocity, CAM split, `q`, fall).
    pub record: StepRecord,
    /// Toe/heel contact forces [N], world frame (order [`CONTACT_POINT_NAMES`]).
    pub contact_forces: [[f64; 3]; NUM_CONTACT_POINTS],
    /// Toe/heel positions [m], world frame.
    pub contact_positions: [[f64; 3]; NUM_CONTACT_POINTS],
    /// Net contact force [N] on each body of [`ILLEGAL_CONTACT_BODY_NAMES`], world frame.
    pub body_contact_forces: [[f64; 3]; NUM_ILLEGAL_CONTACT_BODIES],
}

/// The steps of one rollout.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RecordedSteps {
    /// In order.
    pub steps: Vec<RecordedStep>,
}

impl RecordedSteps {
    /// Appends the step just taken (`record` is environment 0's trace record, `env` after the step).
    pub fn push(&mut self, env: &HumanoidEnv, record: &StepRecord) {
        let s = &env.simulator().states()[0];
        self.steps.push(RecordedStep {
            record: record.clone(),
            contact_forces: s.contact_forces,
            contact_positions: s.contact_positions,
            body_contact_forces: s.body_contact_forces,
        });
    }
}

/// `text` as one entity-path part: letters, digits and `_` (others become `_`).
pub fn entity_name(text: &str) -> String {
    let mut s = String::new();
    for c in text.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }) {
        if !(c == '_' && (s.is_empty() || s.ends_with('_'))) {
            s.push(c);
        }
    }
    let s = s.trim_end_matches('_').to_string();
    if s.is_empty() {
        "clip".into()
    } else {
        s
    }
}

fn columns(r: &[[f64; 3]; 3]) -> [[f32; 3]; 3] {
    core::array::from_fn(|c| core::array::from_fn(|i| r[i][c] as f32))
}

fn f32x3(v: [f64; 3]) -> [f32; 3] {
    v.map(|x| x as f32)
}

fn colour(limb: Limb) -> rerun::Color {
    let [r, g, b] = LIMB_COLOURS[limb.index()];
    rerun::Color::from_rgb(r, g, b)
}

/// Writes the clips (name, steps) to `path`. Entities per clip `C`: `C/robot/<body>` (transform per step),
/// `C/robot/<body>/<link>` (static shape), `C/contacts/feet`, `C/contacts/bodies` (arrows), `C/cam_z/{base,legs,arms,
/// total}`, `C/command/{vx,vy,wz}`, `C/velocity/{vx,vy,wz}` (scalars), `C/events` (falls).
pub fn write_recording(path: &Path, clips: &[(&str, &RecordedSteps)]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("writing {}: {e}", path.display());
    let rec = rerun::RecordingStreamBuilder::new("humanoid_trainer").save(path).map_err(|e| err(&e))?;
    rec.log_static("/", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP()).map_err(|e| err(&e))?;
    let mut used = BTreeSet::new();
    for (label, steps) in clips {
        let mut name = entity_name(label);
        while !used.insert(name.clone()) {
            name.push_str("_2");
        }
        log_robot(&rec, &name).map_err(|e| err(&e))?;
        rec.log_static(
            format!("{name}/description"),
            &rerun::TextDocument::new(format!("{label}: one robot, deterministic policy, one row per policy step")),
        )
        .map_err(|e| err(&e))?;
        for (k, step) in steps.steps.iter().enumerate() {
            rec.set_time_sequence("step", k as i64);
            rec.set_duration_secs("sim_time", step.record.time);
            log_step(&rec, &name, step).map_err(|e| err(&e))?;
        }
    }
    rec.flush_blocking().map_err(|e| err(&e))?;
    Ok(())
}

/// The static robot: every collision shape on its body's entity, placed in the body frame.
fn log_robot(rec: &rerun::RecordingStream, clip: &str) -> Result<(), rerun::RecordingStreamError> {
    for s in COLLISION_SHAPES.iter() {
        let entity = format!("{clip}/robot/{}/{}", BODY_NAMES[s.body], entity_name(s.link));
        let c = colour(Limb::of_body(s.body));
        rec.log_static(
            entity.as_str(),
            &rerun::Transform3D::from_translation_mat3x3(f32x3(s.translation), columns(&s.rotation)),
        )?;
        match s.geometry {
            CollisionGeometry::Box { half_extents } => rec.log_static(
                entity.as_str(),
                &rerun::Boxes3D::from_half_sizes([f32x3(half_extents)])
                    .with_colors([c])
                    .with_fill_mode(rerun::FillMode::Solid),
            )?,
            CollisionGeometry::Cylinder { radius, half_length } => rec.log_static(
                entity.as_str(),
                &rerun::Cylinders3D::from_lengths_and_radii([2.0 * half_length as f32], [radius as f32])
                    .with_colors([c]),
            )?,
            CollisionGeometry::Sphere { radius } => {
                rec.log_static(entity.as_str(), &rerun::Ellipsoids3D::from_radii([radius as f32]).with_colors([c]))?
            }
        }
    }
    Ok(())
}

fn log_step(rec: &rerun::RecordingStream, clip: &str, step: &RecordedStep) -> Result<(), rerun::RecordingStreamError> {
    let r = &step.record;
    let placements = body_placements(&r.q);
    for (b, p) in placements.iter().enumerate() {
        let rotation = [[p[0], p[1], p[2]], [p[3], p[4], p[5]], [p[6], p[7], p[8]]];
        rec.log(
            format!("{clip}/robot/{}", BODY_NAMES[b]),
            &rerun::Transform3D::from_translation_mat3x3(f32x3([p[9], p[10], p[11]]), columns(&rotation)),
        )?;
    }
    let scaled = |f: &[f64; 3]| f32x3(f.map(|x| x * FORCE_SCALE));
    rec.log(
        format!("{clip}/contacts/feet"),
        &rerun::Arrows3D::from_vectors(step.contact_forces.iter().map(scaled))
            .with_origins(step.contact_positions.iter().map(|p| f32x3(*p)))
            .with_labels(CONTACT_POINT_NAMES),
    )?;
    let centres: Vec<[f32; 3]> = ILLEGAL_CONTACT_BODY_NAMES
        .iter()
        .map(|link| {
            let s = COLLISION_SHAPES
                .iter()
                .find(|s| s.link == *link)
                .expect("every listed body has a collision shape (the simulator checks)");
            f32x3(place(s, &placements[s.body]).center)
        })
        .collect();
    rec.log(
        format!("{clip}/contacts/bodies"),
        &rerun::Arrows3D::from_vectors(step.body_contact_forces.iter().map(scaled))
            .with_origins(centres)
            .with_labels(ILLEGAL_CONTACT_BODY_NAMES),
    )?;
    let total: f64 = r.cam_z.iter().sum();
    for (name, v) in ["base", "legs", "arms", "total"].iter().zip([r.cam_z[0], r.cam_z[1], r.cam_z[2], total]) {
        rec.log(format!("{clip}/cam_z/{name}"), &rerun::Scalars::new([v]))?;
    }
    for (i, name) in ["vx", "vy", "wz"].iter().enumerate() {
        rec.log(format!("{clip}/command/{name}"), &rerun::Scalars::new([r.command[i]]))?;
        rec.log(format!("{clip}/velocity/{name}"), &rerun::Scalars::new([r.velocity[i]]))?;
    }
    if r.fell {
        rec.log(
            format!("{clip}/events"),
            &rerun::TextLog::new("fall: terminated, robot reset").with_level(rerun::TextLogLevel::WARN),
        )?;
    }
    Ok(())
}

/// What a recording holds, read back with Rerun's own decoder: per entity path, the archetypes logged on it, the
/// number of static rows and of rows on the `step` timeline.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RecordingContents {
    /// Entity path → archetype names (e.g. `rerun.archetypes.Transform3D`).
    pub archetypes: BTreeMap<String, BTreeSet<String>>,
    /// Entity path → static rows.
    pub static_rows: BTreeMap<String, usize>,
    /// Entity path → rows logged on the `step` timeline.
    pub step_rows: BTreeMap<String, usize>,
}

/// Decodes the `.rrd` at `path` (every message, every chunk).
pub fn read_recording(path: &Path) -> Result<RecordingContents, String> {
    use rerun::external::re_log_encoding::DecoderApp;
    let file = std::fs::File::open(path).map_err(|e| format!("reading {}: {e}", path.display()))?;
    let mut out = RecordingContents::default();
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        let msg = msg.map_err(|e| format!("decoding {}: {e}", path.display()))?;
        if let rerun::log::LogMsg::ArrowMsg(_, arrow) = msg {
            let chunk =
                rerun::log::Chunk::from_arrow_msg(&arrow).map_err(|e| format!("decoding {}: {e}", path.display()))?;
            let entity = chunk.entity_path().to_string();
            let entity = entity.trim_start_matches('/').to_string();
            let names = out.archetypes.entry(entity.clone()).or_default();
            for d in chunk.component_descriptors() {
                if let Some(a) = d.archetype {
                    names.insert(a.to_string());
                }
            }
            if chunk.is_static() {
                *out.static_rows.entry(entity).or_default() += chunk.num_rows();
            } else if chunk.timelines().keys().any(|t| t.as_str() == "step") {
                *out.step_rows.entry(entity).or_default() += chunk.num_rows();
            }
        }
    }
    Ok(out)
}
