//! Shared helpers for the oracle tests: robots, random states, random URDF trees, error metrics.

use codegen::algorithms::Matrix;
use codegen::model::{JointKind, Model};
use std::path::PathBuf;

/// A small deterministic generator ([`deterministic_rng::SplitMix64`]): proptest draws the seed, this draws
/// the state, so a failing case is reproduced by its seed.
pub struct Rng(deterministic_rng::SplitMix64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Rng(deterministic_rng::SplitMix64(seed))
    }
    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }
    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = self.uniform(f64::MIN_POSITIVE, 1.0);
        let u2 = self.uniform(0.0, 1.0);
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
    /// Uniform integer in `0..n`.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// Path of a file in the repository.
pub fn repo_path(relative: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join(relative)
}

/// Our humanoid (`robots/humanoid.urdf`), armature as the file says.
pub fn humanoid() -> Model {
    codegen::urdf::load_urdf_file(&repo_path("robots/humanoid.urdf")).expect("robots/humanoid.urdf loads")
}

/// A random state `(q, v, a)`: base anywhere in [−1, 1]³ with a uniformly random orientation,
/// joints within their limits (or [−π, π]), rates and accelerations of order 1.
pub fn random_state(model: &Model, rng: &mut Rng) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut q = vec![0.0; model.nq];
    for x in &mut q[0..3] {
        *x = rng.uniform(-1.0, 1.0);
    }
    let quat: Vec<f64> = (0..4).map(|_| rng.normal()).collect();
    let n = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
    for k in 0..4 {
        q[3 + k] = quat[k] / n;
    }
    for j in model.joints() {
        let (lo, hi) = match (j.limits.lower, j.limits.upper, &j.kind) {
            (Some(lo), Some(hi), _) if hi > lo => (lo, hi),
            (_, _, JointKind::Prismatic { .. }) => (-0.5, 0.5),
            _ => (-std::f64::consts::PI, std::f64::consts::PI),
        };
        q[j.idx_q] = rng.uniform(lo, hi);
    }
    let v = (0..model.nv).map(|_| rng.uniform(-2.0, 2.0)).collect();
    let a = (0..model.nv).map(|_| rng.uniform(-5.0, 5.0)).collect();
    (q, v, a)
}

/// A random valid URDF tree: 2–9 links, each hung from a random earlier link by a revolute,
/// continuous, prismatic or fixed joint with a random origin (xyz, rpy) and axis (sometimes
/// aligned with x, y or z, sometimes arbitrary), box-shaped inertias with a random CoM and
/// rotated inertial frame, random armature. Every leaf is massive, so the model is valid.
pub fn random_urdf(rng: &mut Rng) -> String {
    let links = 2 + rng.below(8);
    let mut xml = String::from("<robot name=\"random\">\n");
    let vec3 = |rng: &mut Rng, s: f64| {
        format!("{:.6} {:.6} {:.6}", rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s))
    };
    for l in 0..links {
        let mass = rng.uniform(0.2, 5.0);
        let (x, y, z) = (rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5), rng.uniform(0.05, 0.5));
        let (ixx, iyy, izz) =
            (mass * (y * y + z * z) / 12.0, mass * (x * x + z * z) / 12.0, mass * (x * x + y * y) / 12.0);
        xml += &format!(
            "  <link name=\"l{l}\"><inertial><origin xyz=\"{}\" rpy=\"{}\"/><mass value=\"{mass:.6}\"/>\
             <inertia ixx=\"{ixx:.8}\" ixy=\"0\" ixz=\"0\" iyy=\"{iyy:.8}\" iyz=\"0\" izz=\"{izz:.8}\"/></inertial></link>\n",
            vec3(rng, 0.2),
            vec3(rng, 3.0),
        );
    }
    for l in 1..links {
        let parent = rng.below(l);
        let kind = ["revolute", "revolute", "continuous", "prismatic", "fixed"][rng.below(5)];
        let axis = match rng.below(4) {
            0 => "1 0 0".to_string(),
            1 => "0 1 0".to_string(),
            2 => "0 0 1".to_string(),
            _ => vec3(rng, 1.0),
        };
        let limit = match kind {
            "revolute" => "<limit lower=\"-2\" upper=\"2\" effort=\"10\" velocity=\"10\"/>",
            "prismatic" => "<limit lower=\"-0.3\" upper=\"0.3\" effort=\"10\" velocity=\"10\"/>",
            _ => "",
        };
        let armature = rng.uniform(0.0, 0.05);
        // Joint names in random (non-declaration) order exercise the sibling ordering.
        let name = format!("j{}_{l}", rng.below(100));
        xml += &format!(
            "  <joint name=\"{name}\" type=\"{kind}\"><parent link=\"l{parent}\"/><child link=\"l{l}\"/>\
             <origin xyz=\"{}\" rpy=\"{}\"/><axis xyz=\"{axis}\"/>{limit}<dynamics armature=\"{armature:.6}\"/></joint>\n",
            vec3(rng, 0.5),
            vec3(rng, 3.0),
        );
    }
    xml + "</robot>\n"
}

/// A random robot that loads (random URDFs whose axes come out too short are redrawn).
pub fn random_robot(rng: &mut Rng) -> Model {
    loop {
        if let Ok(m) = codegen::urdf::load_urdf_str(&random_urdf(rng), "random.urdf") {
            return m;
        }
    }
}

/// `max |a − b| / max(max |b|, floor)` over all entries.
pub fn relative_error(a: &[f64], b: &[f64], floor: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(floor, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// A matrix flattened row by row.
pub fn flat(m: &Matrix<f64>) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

/// `m · x`.
pub fn mat_vec(m: &Matrix<f64>, x: &[f64]) -> Vec<f64> {
    m.iter().map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum()).collect()
}

/// The reference value of the catalogue function `name` (flattened row-major, outputs concatenated),
/// for `cargo xtask codegen`'s function names; `a` feeds RNEA, `tau` feeds ABA; `contact_frames` are the frames
/// the crate was generated for (`physics_terms` gives their positions).
pub fn reference_output(
    model: &Model,
    contact_frames: &[String],
    name: &str,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    tau: &[f64],
) -> Vec<f64> {
    use codegen::algorithms::{aba::aba, centroidal, centroidal_derivative, com, crba, frames, rnea::rnea};
    match name {
        "centroidal_map" => flat(&centroidal::centroidal_map(model, q)),
        "centroidal_map_time_variation" => flat(&centroidal_derivative::centroidal_map_time_variation(model, q, v)),
        "centroidal_map_and_time_variation" => {
            let (m, r) = centroidal_derivative::centroidal_map_and_time_variation(model, q, v);
            [flat(&m), flat(&r)].concat()
        }
        "centroidal_momentum" => centroidal::centroidal_momentum(model, q, v).to_array().to_vec(),
        "center_of_mass" => com::center_of_mass(model, q).0.to_vec(),
        "mass_matrix" => flat(&crba::mass_matrix(model, q)),
        "rnea" => rnea(model, q, v, a),
        "aba" => aba(model, q, v, tau),
        "body_placements" => codegen::algorithms::kinematics::forward_kinematics(model, q)
            .world
            .iter()
            .flat_map(|t| {
                let mut row: Vec<f64> = t.rotation.0.iter().flatten().copied().collect();
                row.extend_from_slice(&t.translation.0);
                row
            })
            .collect(),
        "physics_terms" => {
            let mut out = flat(&crba::mass_matrix(model, q));
            out.extend(rnea(model, q, v, a));
            out.extend(reference_output(model, contact_frames, "body_placements", q, v, a, tau));
            for name in contact_frames {
                let frame = model.frame_index(name).unwrap_or_else(|| panic!("no frame named {name}"));
                out.extend_from_slice(&frames::frame_placement(model, q, frame).translation.0);
            }
            out
        }
        _ => {
            let (frame, kind) = model
                .frames
                .iter()
                .enumerate()
                .find_map(|(k, f)| {
                    let prefix = format!("{}_", codegen::catalogue::rust_identifier(&f.name));
                    let kind = name.strip_prefix(&prefix)?;
                    ["position", "velocity", "jacobian"].contains(&kind).then_some((k, kind))
                })
                .unwrap_or_else(|| panic!("no reference for function {name}"));
            match kind {
                "position" => frames::frame_placement(model, q, frame).translation.0.to_vec(),
                "velocity" => frames::frame_velocity(model, q, v, frame).to_array().to_vec(),
                _ => flat(&frames::frame_jacobian(model, q, frame)),
            }
        }
    }
}
