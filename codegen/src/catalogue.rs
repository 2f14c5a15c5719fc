//! The functions the generator emits for a robot: each reference algorithm recorded on symbols.

use crate::algorithms::{
    aba::aba, centroidal, centroidal_derivative, com, crba, frames, kinematics, rnea::rnea, Matrix,
};
use crate::model::Model;
use crate::symbolic::{record, Function, Output, Sym};

const Q: (&str, &str) = ("q", "NQ");
const V: (&str, &str) = ("v", "NV");

/// A matrix output; `rows` and `cols` name the generated crate's size constants (`None`: a fixed size).
fn matrix_output(name: &str, m: &Matrix<Sym>, rows: Option<&'static str>, cols: Option<&'static str>) -> Output {
    Output {
        name: name.into(),
        rows: m.len(),
        cols: m[0].len(),
        is_matrix: true,
        size_names: [rows, cols],
        nodes: m.iter().flatten().map(|s| s.0).collect(),
    }
}

/// A vector output; `len` names its size constant (`None`: a fixed size).
fn vector_output(name: &str, v: &[Sym], len: Option<&'static str>) -> Output {
    Output {
        name: name.into(),
        rows: 1,
        cols: v.len(),
        is_matrix: false,
        size_names: [None, len],
        nodes: v.iter().map(|s| s.0).collect(),
    }
}

/// The size constants of the generated crate the outputs use.
const NV: Option<&str> = Some("NV");
const NUM_BODIES: Option<&str> = Some("NUM_BODIES");

/// Records `body` on symbolic inputs `args` (name, size constant) and wraps it as a [`Function`].
fn function(
    model: &Model,
    name: &str,
    doc: String,
    args: &[(&str, &str)],
    body: impl FnOnce(&[Vec<Sym>]) -> Vec<Output>,
) -> Function {
    let sizes: Vec<usize> = args.iter().map(|(_, n)| if *n == "NQ" { model.nq } else { model.nv }).collect();
    let (graph, outputs) = record(|| {
        let inputs: Vec<Vec<Sym>> = sizes.iter().enumerate().map(|(k, &len)| Sym::inputs(k as u16, len)).collect();
        body(&inputs)
    });
    Function {
        name: name.into(),
        doc,
        inputs: args.iter().zip(&sizes).map(|((a, n), &len)| (a.to_string(), len, n.to_string())).collect(),
        outputs,
        graph,
    }
}

const STATE_DOC: &str = "`q` = `[p_base (world, m), quaternion (x, y, z, w), joint positions]`; \
`v` = `[v_lin (base frame, m/s), ω (base frame, rad/s), joint rates]`.";

/// The contact frames emitted by default: marker links (no inertia, no children), e.g. toe and heel.
pub fn default_contact_frames(model: &Model) -> Vec<String> {
    choose_contact_frames(model).0
}

/// Words that name a foot in link names (`l_foot`, `right_sole`, `toe_link`, `LeftAnkle`, …).
const FOOT_WORDS: [&str; 6] = ["foot", "feet", "toe", "heel", "sole", "ankle"];

/// The default contact frames and why they were chosen, in words:
/// 1. the marker links (no inertia, no children: the toe and heel points of the humanoid), if any;
/// 2. else the links named like a foot (`foot`, `toe`, `heel`, `sole`, `ankle`), the lowest of each
///    chain (a foot below an ankle gives the foot);
/// 3. else the last link of every chain (the end effectors).
pub fn choose_contact_frames(model: &Model) -> (Vec<String>, &'static str) {
    let markers: Vec<String> = model.frames.iter().filter(|f| f.is_marker).map(|f| f.name.clone()).collect();
    if !markers.is_empty() {
        return (markers, "the marker links (no inertia, no children)");
    }
    // Bodies below each body (a body's subtree, itself excluded).
    let below = |ancestor: usize, b: usize| b != ancestor && model.ancestors(b).contains(&ancestor);
    let foot_like = |name: &str| {
        let lower = name.to_ascii_lowercase();
        FOOT_WORDS.iter().any(|w| lower.contains(w))
    };
    let feet: Vec<&crate::model::Frame> = model.frames.iter().filter(|f| foot_like(&f.name)).collect();
    let lowest: Vec<String> =
        feet.iter().filter(|f| !feet.iter().any(|g| below(f.body, g.body))).map(|f| f.name.clone()).collect();
    if !lowest.is_empty() {
        return (
            lowest,
            "the robot has no marker links; the lowest links named like a foot (foot, toe, heel, sole, ankle)",
        );
    }
    let leaves: Vec<String> = (1..model.bodies.len())
        .filter(|&b| !model.bodies.iter().any(|c| c.parent == Some(b)))
        .map(|b| model.bodies[b].name.clone())
        .collect();
    (leaves, "the robot has no marker links and no link named like a foot; the last link of every chain")
}

/// Checks contact frame names for a generated crate: each must exist, appear once, and give a Rust
/// identifier no other frame gives (`l-foot` and `l_foot` would both be `l_foot_position`).
pub fn check_contact_frames(model: &Model, frames: &[String]) -> Result<(), String> {
    let mut idents: Vec<(String, &str)> = Vec::new();
    for name in frames {
        if model.frame_index(name).is_none() {
            let known: Vec<&str> = model.frames.iter().map(|f| f.name.as_str()).collect();
            return Err(format!(
                "--frames: no frame named \"{name}\" (the robot's frames are its links: {})",
                known.join(", ")
            ));
        }
        if name.chars().any(char::is_control) {
            return Err(format!("--frames: the frame name {name:?} holds a control character"));
        }
        let ident = rust_identifier(name);
        if let Some((_, other)) = idents.iter().find(|(i, _)| *i == ident) {
            return Err(if *other == name.as_str() {
                format!("--frames: \"{name}\" is listed twice")
            } else {
                format!("--frames: \"{other}\" and \"{name}\" would both be the functions `{ident}_position`, …")
            });
        }
        idents.push((ident, name));
    }
    Ok(())
}

/// Checks a crate (package) name as cargo and rustc will: ASCII letters, digits, `-` and `_`, a
/// letter first, at most 64 characters, not a Rust keyword nor a standard library crate.
pub fn check_crate_name(name: &str) -> Result<(), String> {
    const KEYWORDS: [&str; 51] = [
        "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for", "if", "impl",
        "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return", "self", "Self", "static", "struct",
        "super", "trait", "true", "type", "unsafe", "use", "where", "while", "async", "await", "dyn", "abstract",
        "become", "box", "do", "final", "macro", "override", "priv", "typeof", "unsized", "virtual", "yield", "try",
    ];
    const STD: [&str; 5] = ["std", "core", "alloc", "proc_macro", "test"];
    let why = if name.is_empty() {
        Some("it is empty".to_string())
    } else if name.len() > 64 {
        Some(format!("it has {} characters, at most 64", name.len()))
    } else if let Some(c) = name.chars().find(|c| !(c.is_ascii_alphanumeric() || *c == '-' || *c == '_')) {
        Some(format!("{c:?} is not allowed (ASCII letters, digits, `-` and `_` only)"))
    } else if !name.starts_with(|c: char| c.is_ascii_alphabetic()) {
        Some("it must start with a letter".to_string())
    } else {
        let lib = name.replace('-', "_");
        if KEYWORDS.contains(&lib.as_str()) {
            Some(format!("`{lib}` is a Rust keyword"))
        } else if STD.contains(&lib.as_str()) {
            Some(format!("`{lib}` is a crate of Rust's standard library"))
        } else {
            None
        }
    };
    match why {
        Some(why) => Err(format!("--name \"{name}\" is not a valid crate name: {why}")),
        None => Ok(()),
    }
}

/// Every body's world placement as a row `[R (row-major, 9 values), origin (3 values)]`.
fn body_placement_rows(model: &Model, q: &[Sym]) -> Matrix<Sym> {
    kinematics::forward_kinematics(model, q)
        .world
        .iter()
        .map(|t| {
            let mut row: Vec<Sym> = t.rotation.0.iter().flatten().copied().collect();
            row.extend_from_slice(&t.translation.0);
            row
        })
        .collect()
}

/// Every function of the generated crate, for `model` and the named contact frames.
pub fn functions(model: &Model, contact_frames: &[String]) -> Result<Vec<Function>, String> {
    let mut out = vec![
        function(
            model,
            "centroidal_map",
            format!(
                "Centroidal momentum matrix `A_G(q)` (6 × NV, rows `[linear; angular]`): `h_G = A_G · v`, \
                 momentum about the whole-body centre of mass, axes aligned with the world frame \
                 (kg·m/s, kg·m²/s). {STATE_DOC}"
            ),
            &[Q],
            |i| vec![matrix_output("out", &centroidal::centroidal_map(model, &i[0]), None, NV)],
        ),
        function(
            model,
            "centroidal_map_time_variation",
            format!(
                "True time derivative `Ȧ_G(q, v)` of the centroidal momentum matrix along `q̇ = v` (6 × NV, \
                 rows `[linear; angular]`, CoM, world-aligned axes): `ḣ_G = Ȧ_G · v + A_G · v̇`, \
                 `Ȧ_G(q, 0) = 0` (Pinocchio's `dccrba`). {STATE_DOC}"
            ),
            &[Q, V],
            |i| {
                vec![matrix_output(
                    "out",
                    &centroidal_derivative::centroidal_map_time_variation(model, &i[0], &i[1]),
                    None,
                    NV,
                )]
            },
        ),
        function(
            model,
            "centroidal_map_and_time_variation",
            format!(
                "`A_G(q)` into `map` and `Ȧ_G(q, v)` into `rate`, computed together (shared kinematics and \
                 composite inertias); see `centroidal_map` and `centroidal_map_time_variation`. {STATE_DOC}"
            ),
            &[Q, V],
            |i| {
                let (map, rate) = centroidal_derivative::centroidal_map_and_time_variation(model, &i[0], &i[1]);
                vec![matrix_output("map", &map, None, NV), matrix_output("rate", &rate, None, NV)]
            },
        ),
        function(
            model,
            "centroidal_momentum",
            format!(
                "Centroidal momentum `h_G = [m·v_com (kg·m/s); k_G (kg·m²/s)]` about the whole-body centre of \
                 mass, axes aligned with the world frame. {STATE_DOC}"
            ),
            &[Q, V],
            |i| vec![vector_output("out", &centroidal::centroidal_momentum(model, &i[0], &i[1]).to_array(), None)],
        ),
        function(
            model,
            "center_of_mass",
            format!("Whole-body centre of mass in the world frame (m). {STATE_DOC}"),
            &[Q],
            |i| vec![vector_output("out", &com::center_of_mass(model, &i[0]).0, None)],
        ),
        function(
            model,
            "mass_matrix",
            format!(
                "Joint-space mass matrix `M(q)` (NV × NV, both triangles filled, armature on the joint diagonal; \
                 kg, kg·m, kg·m²). {STATE_DOC}"
            ),
            &[Q],
            |i| vec![matrix_output("out", &crba::mass_matrix(model, &i[0]), NV, NV)],
        ),
        function(
            model,
            "rnea",
            format!(
                "Inverse dynamics `τ = M(q)·a + nle(q, v)`, gravity `(0, 0, −9.81)` m/s² and armature included; \
                 `τ[0..6]` is the wrench on the base in the base frame `[force (N); moment (N·m)]`, then joint \
                 torques (N·m) or forces (N). `a = v̇` (base part: spatial acceleration in the base frame). \
                 {STATE_DOC}"
            ),
            &[Q, V, ("a", "NV")],
            |i| vec![vector_output("out", &rnea(model, &i[0], &i[1], &i[2]), NV)],
        ),
        function(
            model,
            "aba",
            format!(
                "Forward dynamics `v̇ = M(q)⁻¹ (τ − nle(q, v))` (articulated-body algorithm), gravity and armature \
                 included; `tau[0..6]` is a wrench on the base in the base frame, the first six outputs the base's \
                 spatial acceleration in the base frame. {STATE_DOC}"
            ),
            &[Q, V, ("tau", "NV")],
            |i| vec![vector_output("out", &aba(model, &i[0], &i[1], &i[2]), NV)],
        ),
        function(
            model,
            "body_placements",
            format!(
                "World placement of every body (row `b` = body `b` of `BODY_NAMES`): `[R (body → world, \
                 row-major, 9 values), origin position in the world frame (m, 3 values)]`; a point `p_b` in \
                 body `b`'s frame is at `R·p_b + origin` in the world. {STATE_DOC}"
            ),
            &[Q],
            |i| vec![matrix_output("out", &body_placement_rows(model, &i[0]), NUM_BODIES, None)],
        ),
    ];
    let frame_ids = contact_frames
        .iter()
        .map(|name| model.frame_index(name).ok_or_else(|| format!("no frame named \"{name}\"")))
        .collect::<Result<Vec<usize>, String>>()?;
    out.push(function(
        model,
        "physics_terms",
        format!(
            "What one physics step of a simulator needs at one state, computed together: the joint sines and \
             cosines once, the forward kinematics shared. `mass` = `M(q)` as `mass_matrix`; `tau` = \
             `rnea(q, v, a)` (with `a = 0` the bias `nle(q, v)`: gravity, Coriolis, centrifugal; `a` is an \
             input, not a constant zero, so that this graph is `rnea`'s own: folding the zeros in would round \
             differently); `placements` as `body_placements`; `contact_positions` = the world position (m) of \
             each frame of `CONTACT_FRAMES`, in that order, as the `*_position` functions. Without the crate \
             feature `fma` every output is bit for bit the separate function's (the same nodes). {STATE_DOC}"
        ),
        &[Q, V, ("a", "NV")],
        |i| {
            let tau = rnea(model, &i[0], &i[1], &i[2]);
            let mass = crba::mass_matrix(model, &i[0]);
            let placements = body_placement_rows(model, &i[0]);
            let mut outputs = vec![
                matrix_output("mass", &mass, NV, NV),
                vector_output("tau", &tau, NV),
                matrix_output("placements", &placements, NUM_BODIES, None),
            ];
            if !frame_ids.is_empty() {
                let positions: Matrix<Sym> = frame_ids
                    .iter()
                    .map(|&f| frames::frame_placement(model, &i[0], f).translation.0.to_vec())
                    .collect();
                outputs.push(matrix_output("contact_positions", &positions, None, None));
            }
            outputs
        },
    ));
    for (name, &f) in contact_frames.iter().zip(&frame_ids) {
        let ident = rust_identifier(name);
        out.push(function(
            model,
            &format!("{ident}_position"),
            format!("Position of frame `{name}` in the world frame (m). {STATE_DOC}"),
            &[Q],
            |i| vec![vector_output("out", &frames::frame_placement(model, &i[0], f).translation.0, None)],
        ));
        out.push(function(
            model,
            &format!("{ident}_velocity"),
            format!(
                "Velocity of frame `{name}`, LOCAL_WORLD_ALIGNED: `[velocity of its origin (m/s); angular velocity \
                 (rad/s)]`, world coordinates. {STATE_DOC}"
            ),
            &[Q, V],
            |i| vec![vector_output("out", &frames::frame_velocity(model, &i[0], &i[1], f).to_array(), None)],
        ));
        out.push(function(
            model,
            &format!("{ident}_jacobian"),
            format!(
                "Jacobian of frame `{name}` (6 × NV, LOCAL_WORLD_ALIGNED): `{ident}_velocity = J · v`. {STATE_DOC}"
            ),
            &[Q],
            |i| vec![matrix_output("out", &frames::frame_jacobian(model, &i[0], f), None, NV)],
        ));
    }
    Ok(out)
}

/// A URDF name as a Rust identifier (lower case, non-alphanumerics as `_`).
pub fn rust_identifier(name: &str) -> String {
    let mut s: String =
        name.chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' }).collect();
    if s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    s
}
