//! URDF → [`Model`]: strict parsing, validation with clear errors, fixed joints merged.
//!
//! The loader reads the XML with `roxmltree`, which keeps every element's position, so each error
//! names the file, the line, the element and the reason. (urdf-rs, the crate first chosen for this,
//! silently drops unparsable tokens — `xyz="1 abc 2 3"` reads as `[1, 2, 3]` — and keeps no positions;
//! it is used in the tests as an independent parser that must agree with this one on valid files.)
//!
//! What is accepted:
//! - joint types `revolute`, `continuous`, `prismatic` (one coordinate each) and `fixed` (merged
//!   into the parent body; the child link stays available as a named frame); `floating` and
//!   `planar` inside the tree are rejected, the root always gets the free-flyer joint;
//! - arbitrary `<origin xyz rpy>` and `<axis xyz>` (normalised; a zero axis is an error);
//! - links without `<inertial>` are massless (URDF's rule), and so are links with `mass 0` and an
//!   all-zero `<inertia>` (the usual frame-only link); a movable joint whose whole subtree
//!   is massless is rejected (its row of the mass matrix would be zero);
//! - our extension `<dynamics armature="…">` (rotor inertia reflected to the joint, kg·m²);
//! - `mimic` is ignored: mimic joints are independent coordinates (Pinocchio's default).
//!
//! Joint order is Pinocchio's (measured with `pin` 4.1): depth-first from the root, the children
//! of a link visited in the lexicographic order of their joint names (urdfdom keeps joints in a
//! name-sorted map). For URDFs whose sibling joints are declared in name order, as ours, this is
//! the declaration order.

use crate::model::{
    Body, Collision, CollisionGeometry, Frame, Joint, JointKind, JointLimits, Model, FREE_FLYER_NQ, FREE_FLYER_NV,
};
use crate::spatial::{Inertia, Symmetric3, Transform, Vector3};
use std::collections::HashMap;
use std::fmt;
use std::path::Path;

/// What went wrong, for programs that react to errors; the message is in [`LoadError`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The file could not be read.
    Io,
    /// Not well-formed XML, or the root element is not `<robot>`.
    MalformedXml,
    /// A required element or attribute is absent.
    MissingElement,
    /// A number could not be parsed, or a vector has the wrong number of components.
    InvalidNumber,
    /// A number is NaN or infinite.
    NonFiniteNumber,
    /// An `<inertial>` without `<mass>`.
    MissingMass,
    /// A mass that is zero or negative.
    NonPositiveMass,
    /// An inertia tensor that no rigid body can have (negative principal moment, triangle inequality).
    NonPhysicalInertia,
    /// A joint names a link that does not exist.
    UnknownLink,
    /// Two links or two joints share a name.
    DuplicateName,
    /// A link is the child of more than one joint.
    MultipleParents,
    /// The joints form a cycle.
    Cycle,
    /// More than one link has no parent joint.
    MultipleRoots,
    /// No link without a parent joint (or no links at all).
    NoRoot,
    /// A joint type that cannot be modelled (`floating`, `planar`, unknown).
    UnsupportedJoint,
    /// A joint axis of zero length.
    ZeroAxis,
    /// A `<limit>` with `lower > upper` or a negative velocity/effort.
    InvalidLimit,
    /// A movable joint that moves no mass.
    MasslessSubtree,
    /// A negative `armature`.
    InvalidArmature,
    /// A `<collision>` without a usable `<geometry>` (missing, unknown shape, a size that is not positive).
    InvalidGeometry,
}

/// A URDF that cannot be turned into a model: where and why.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadError {
    /// The file (or the label given to [`load_urdf_str`]).
    pub file: String,
    /// 1-based line of the offending element, when known.
    pub line: Option<u32>,
    /// The element, e.g. `joint "knee" <axis>`.
    pub element: String,
    /// What went wrong.
    pub kind: ErrorKind,
    /// Why, in words.
    pub reason: String,
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: {}: {}", self.file, line, self.element, self.reason),
            None => write!(f, "{}: {}: {}", self.file, self.element, self.reason),
        }
    }
}

impl std::error::Error for LoadError {}

/// Reads and validates a URDF file.
pub fn load_urdf_file(path: &Path) -> Result<Model, LoadError> {
    let label = path.display().to_string();
    let xml = std::fs::read_to_string(path).map_err(|e| LoadError {
        file: label.clone(),
        line: None,
        element: "file".into(),
        kind: ErrorKind::Io,
        reason: format!("cannot read: {e}"),
    })?;
    load_urdf_str(&xml, &label)
}

/// The deepest element nesting [`load_urdf_str`] accepts. URDF needs about 5 levels; the XML parser
/// (roxmltree) recurses once per level and overflows the stack at about 30,000, so deeper input is
/// refused before it is parsed.
pub const MAX_XML_DEPTH: usize = 1000;

/// The 1-based line at which element nesting first exceeds `limit`, if it does. A conservative scan
/// (comments, CDATA, processing instructions, declarations and quoted attribute values skipped): it may
/// only overestimate the depth of malformed input, which the parser then rejects anyway.
fn nesting_beyond(xml: &str, limit: usize) -> Option<u32> {
    let b = xml.as_bytes();
    let (mut i, mut depth) = (0usize, 0usize);
    let skip_to = |from: usize, end: &[u8]| -> usize {
        b[from..].windows(end.len()).position(|w| w == end).map_or(b.len(), |p| from + p + end.len())
    };
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i..];
        if rest.starts_with(b"<!--") {
            i = skip_to(i + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(i + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_to(i + 2, b"?>");
        } else if rest.starts_with(b"<!") {
            i = skip_to(i + 2, b">");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = skip_to(i + 2, b">");
        } else {
            // A start tag: up to its `>`, outside quotes; `/>` closes it at once.
            let mut j = i + 1;
            let mut quote = None;
            while j < b.len() {
                match (quote, b[j]) {
                    (None, b'"' | b'\'') => quote = Some(b[j]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                j += 1;
            }
            if !(j < b.len() && b[j - 1] == b'/') {
                depth += 1;
                if depth > limit {
                    return Some(1 + b[..i].iter().filter(|&&c| c == b'\n').count() as u32);
                }
            }
            i = j + 1;
        }
    }
    None
}

/// Parses and validates URDF text; `file_label` names it in errors.
pub fn load_urdf_str(xml: &str, file_label: &str) -> Result<Model, LoadError> {
    if let Some(line) = nesting_beyond(xml, MAX_XML_DEPTH) {
        return Err(LoadError {
            file: file_label.into(),
            line: Some(line),
            element: "xml".into(),
            kind: ErrorKind::MalformedXml,
            reason: format!(
                "elements nested more than {MAX_XML_DEPTH} deep (a URDF needs about 5 levels; deeper input is refused \
                 before parsing, since the XML parser recurses once per level)"
            ),
        });
    }
    let doc = roxmltree::Document::parse(xml).map_err(|e| LoadError {
        file: file_label.into(),
        line: Some(e.pos().row),
        element: "xml".into(),
        kind: ErrorKind::MalformedXml,
        reason: format!("malformed XML: {e}"),
    })?;
    let parser = Parser { doc: &doc, file: file_label };
    let raw = parser.read_robot()?;
    build_model(&parser, raw)
}

/// A link as read from the file.
struct RawLink<'a> {
    name: String,
    node: roxmltree::Node<'a, 'a>,
    /// Inertia about the link frame's origin, in the link frame.
    inertia: Option<Inertia<f64>>,
    /// `<collision>` elements: geometry frame in the link frame, shape.
    collisions: Vec<(Transform<f64>, CollisionGeometry)>,
}

/// The type of a joint as read from the file.
enum RawJointType {
    Movable(JointKind),
    Fixed,
}

/// A joint as read from the file.
struct RawJoint<'a> {
    name: String,
    node: roxmltree::Node<'a, 'a>,
    kind: RawJointType,
    parent: usize,
    child: usize,
    origin: Transform<f64>,
    limits: JointLimits,
    damping: f64,
    friction: f64,
    armature: f64,
}

struct RawRobot<'a> {
    name: String,
    node: roxmltree::Node<'a, 'a>,
    links: Vec<RawLink<'a>>,
    joints: Vec<RawJoint<'a>>,
}

struct Parser<'a> {
    doc: &'a roxmltree::Document<'a>,
    file: &'a str,
}

impl<'a> Parser<'a> {
    fn error(
        &self,
        node: roxmltree::Node,
        element: impl Into<String>,
        kind: ErrorKind,
        reason: impl Into<String>,
    ) -> LoadError {
        LoadError {
            file: self.file.into(),
            line: Some(self.doc.text_pos_at(node.range().start).row),
            element: element.into(),
            kind,
            reason: reason.into(),
        }
    }

    fn read_robot(&self) -> Result<RawRobot<'a>, LoadError> {
        let root = self.doc.root_element();
        if root.tag_name().name() != "robot" {
            return Err(self.error(
                root,
                format!("<{}>", root.tag_name().name()),
                ErrorKind::MalformedXml,
                "the root element must be <robot>",
            ));
        }
        let name = root.attribute("name").unwrap_or("robot").to_string();
        let mut links = Vec::new();
        let mut link_index: HashMap<String, usize> = HashMap::new();
        for node in root.children().filter(|n| n.has_tag_name("link")) {
            let link_name = self.required_attribute(node, "link", "name")?.to_string();
            let element = format!("link \"{link_name}\"");
            if link_index.insert(link_name.clone(), links.len()).is_some() {
                return Err(self.error(
                    node,
                    element,
                    ErrorKind::DuplicateName,
                    "a link with this name already exists",
                ));
            }
            let inertia = match child(node, "inertial") {
                Some(inertial) => Some(self.read_inertial(inertial, &element)?),
                None => None,
            };
            let mut collisions = Vec::new();
            for collision in node.children().filter(|n| n.has_tag_name("collision")) {
                collisions.push(self.read_collision(collision, &element)?);
            }
            links.push(RawLink { name: link_name, node, inertia, collisions });
        }
        let mut joints = Vec::new();
        let mut joint_names: HashMap<String, ()> = HashMap::new();
        for node in root.children().filter(|n| n.has_tag_name("joint")) {
            let joint_name = self.required_attribute(node, "joint", "name")?.to_string();
            let element = format!("joint \"{joint_name}\"");
            if joint_names.insert(joint_name.clone(), ()).is_some() {
                return Err(self.error(
                    node,
                    element,
                    ErrorKind::DuplicateName,
                    "a joint with this name already exists",
                ));
            }
            joints.push(self.read_joint(node, joint_name, &link_index)?);
        }
        Ok(RawRobot { name, node: root, links, joints })
    }

    fn required_attribute(
        &self,
        node: roxmltree::Node<'a, 'a>,
        element: &str,
        attr: &str,
    ) -> Result<&'a str, LoadError> {
        node.attribute(attr)
            .ok_or_else(|| self.error(node, element, ErrorKind::MissingElement, format!("missing attribute `{attr}`")))
    }

    /// A strictly parsed list of `N` finite numbers.
    fn numbers<const N: usize>(
        &self,
        node: roxmltree::Node,
        element: &str,
        attr: &str,
        text: &str,
    ) -> Result<[f64; N], LoadError> {
        let tokens: Vec<&str> = text.split_whitespace().collect();
        if tokens.len() != N {
            return Err(self.error(
                node,
                element,
                ErrorKind::InvalidNumber,
                format!("`{attr}` must hold {N} number(s), found {} in \"{text}\"", tokens.len()),
            ));
        }
        let mut out = [0.0; N];
        for (o, t) in out.iter_mut().zip(&tokens) {
            let x: f64 = t.parse().map_err(|_| {
                self.error(node, element, ErrorKind::InvalidNumber, format!("`{attr}`: \"{t}\" is not a number"))
            })?;
            if !x.is_finite() {
                return Err(self.error(
                    node,
                    element,
                    ErrorKind::NonFiniteNumber,
                    format!("`{attr}` is {t}: numbers must be finite"),
                ));
            }
            *o = x;
        }
        Ok(out)
    }

    /// An optional attribute holding `N` numbers, with a default.
    fn numbers_or<const N: usize>(
        &self,
        node: roxmltree::Node,
        element: &str,
        attr: &str,
        default: [f64; N],
    ) -> Result<[f64; N], LoadError> {
        match node.attribute(attr) {
            Some(text) => self.numbers::<N>(node, element, attr, text),
            None => Ok(default),
        }
    }

    fn number_or(&self, node: roxmltree::Node, element: &str, attr: &str, default: f64) -> Result<f64, LoadError> {
        Ok(self.numbers_or::<1>(node, element, attr, [default])?[0])
    }

    fn read_origin(&self, parent: roxmltree::Node, element: &str) -> Result<Transform<f64>, LoadError> {
        match child(parent, "origin") {
            None => Ok(Transform::identity()),
            Some(o) => {
                let element = format!("{element} <origin>");
                let xyz = self.numbers_or::<3>(o, &element, "xyz", [0.0; 3])?;
                let rpy = self.numbers_or::<3>(o, &element, "rpy", [0.0; 3])?;
                Ok(Transform::from_xyz_rpy(xyz, rpy))
            }
        }
    }

    /// `<collision>` → (geometry frame in the link frame, shape).
    fn read_collision(
        &self,
        collision: roxmltree::Node<'a, 'a>,
        link: &str,
    ) -> Result<(Transform<f64>, CollisionGeometry), LoadError> {
        let element = format!("{link} <collision>");
        let origin = self.read_origin(collision, &element)?;
        let geometry = child(collision, "geometry").ok_or_else(|| {
            self.error(collision, element.as_str(), ErrorKind::InvalidGeometry, "<collision> has no <geometry>")
        })?;
        let shape = geometry.children().find(|n| n.is_element()).ok_or_else(|| {
            self.error(geometry, element.as_str(), ErrorKind::InvalidGeometry, "<geometry> holds no shape")
        })?;
        let shape_element = format!("{element} <{}>", shape.tag_name().name());
        let positive = |attr: &str| -> Result<f64, LoadError> {
            let text = self.required_attribute(shape, &shape_element, attr)?;
            let [x] = self.numbers::<1>(shape, &shape_element, attr, text)?;
            if x > 0.0 {
                Ok(x)
            } else {
                Err(self.error(
                    shape,
                    shape_element.as_str(),
                    ErrorKind::InvalidGeometry,
                    format!("`{attr}` must be positive, found {x} m"),
                ))
            }
        };
        let geometry = match shape.tag_name().name() {
            "box" => {
                let text = self.required_attribute(shape, &shape_element, "size")?;
                let size = self.numbers::<3>(shape, &shape_element, "size", text)?;
                if let Some(x) = size.iter().find(|x| **x <= 0.0) {
                    return Err(self.error(
                        shape,
                        shape_element,
                        ErrorKind::InvalidGeometry,
                        format!("every side in `size` must be positive, found {x} m"),
                    ));
                }
                CollisionGeometry::Box { size }
            }
            "cylinder" => CollisionGeometry::Cylinder { radius: positive("radius")?, length: positive("length")? },
            "sphere" => CollisionGeometry::Sphere { radius: positive("radius")? },
            "mesh" => CollisionGeometry::Mesh {
                filename: self.required_attribute(shape, &shape_element, "filename")?.to_string(),
            },
            other => {
                return Err(self.error(
                    shape,
                    shape_element.as_str(),
                    ErrorKind::InvalidGeometry,
                    format!("unknown shape <{other}> (URDF has box, cylinder, sphere and mesh)"),
                ))
            }
        };
        Ok((origin, geometry))
    }

    /// `<inertial>` → inertia about the link frame's origin, in the link frame.
    fn read_inertial(&self, inertial: roxmltree::Node, link: &str) -> Result<Inertia<f64>, LoadError> {
        let origin = self.read_origin(inertial, &format!("{link} <inertial>"))?;
        let mass_node = child(inertial, "mass").ok_or_else(|| {
            self.error(inertial, format!("{link} <inertial>"), ErrorKind::MissingMass, "<inertial> has no <mass>")
        })?;
        let mass_element = format!("{link} <mass>");
        let mass_text = mass_node
            .attribute("value")
            .ok_or_else(|| self.error(mass_node, &mass_element, ErrorKind::MissingMass, "<mass> has no `value`"))?;
        let [mass] = self.numbers::<1>(mass_node, &mass_element, "value", mass_text)?;
        let inertia_element = format!("{link} <inertia>");
        let node = child(inertial, "inertia").ok_or_else(|| {
            self.error(inertial, format!("{link} <inertial>"), ErrorKind::MissingElement, "<inertial> has no <inertia>")
        })?;
        let mut c = [0.0; 6];
        for (k, attr) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"].iter().enumerate() {
            let text = self.required_attribute(node, &inertia_element, attr)?;
            c[k] = self.numbers::<1>(node, &inertia_element, attr, text)?[0];
        }
        // `mass 0` with an all-zero tensor is the common way of writing a frame-only link
        // (panda, ur5, …): massless, exactly like an omitted <inertial>.
        let explicitly_massless = mass == 0.0 && c.iter().all(|x| *x == 0.0);
        if mass <= 0.0 && !explicitly_massless {
            return Err(self.error(
                mass_node,
                mass_element,
                ErrorKind::NonPositiveMass,
                format!(
                    "mass must be positive, found {mass} kg (a massless link omits <inertial> or gives mass 0 with a zero <inertia>)"
                ),
            ));
        }
        let tensor = Symmetric3(c);
        check_physical_inertia(&tensor)
            .map_err(|why| self.error(node, &inertia_element, ErrorKind::NonPhysicalInertia, why))?;
        // Inertia about the CoM in the inertial frame → link frame, then about the link origin.
        let at_com = tensor.rotate(&origin.rotation);
        Ok(Inertia::from_mass_com_inertia(mass, origin.translation, at_com))
    }

    fn read_joint(
        &self,
        node: roxmltree::Node<'a, 'a>,
        name: String,
        links: &HashMap<String, usize>,
    ) -> Result<RawJoint<'a>, LoadError> {
        let element = format!("joint \"{name}\"");
        let type_name = self.required_attribute(node, &element, "type")?;
        let link_of = |tag: &str| -> Result<usize, LoadError> {
            let n = child(node, tag)
                .ok_or_else(|| self.error(node, &element, ErrorKind::MissingElement, format!("missing <{tag}>")))?;
            let link = self.required_attribute(n, &format!("{element} <{tag}>"), "link")?;
            links.get(link).copied().ok_or_else(|| {
                self.error(n, format!("{element} <{tag}>"), ErrorKind::UnknownLink, format!("no link named \"{link}\""))
            })
        };
        let parent = link_of("parent")?;
        let child_link = link_of("child")?;
        let origin = self.read_origin(node, &element)?;
        // The axis matters for movable joints only (fixed joints often carry `xyz="0 0 0"`).
        let movable = matches!(type_name, "revolute" | "continuous" | "prismatic");
        let axis = match child(node, "axis").filter(|_| movable) {
            None => Vector3([1.0, 0.0, 0.0]),
            Some(a) => {
                let axis_element = format!("{element} <axis>");
                let xyz = self.numbers_or::<3>(a, &axis_element, "xyz", [1.0, 0.0, 0.0])?;
                // Scaled by the largest component first: the squares of `1e308 1e308 0` overflow to
                // infinity, and dividing by an infinite norm would give the zero vector.
                let scale = xyz.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let unit = xyz.map(|x| if scale > 0.0 { x / scale } else { 0.0 });
                let scaled_norm = (unit[0] * unit[0] + unit[1] * unit[1] + unit[2] * unit[2]).sqrt();
                if scale * scaled_norm < 1e-12 {
                    return Err(self.error(a, axis_element, ErrorKind::ZeroAxis, "the joint axis has zero length"));
                }
                Vector3(unit.map(|x| x / scaled_norm))
            }
        };
        let kind = match type_name {
            "revolute" => RawJointType::Movable(JointKind::Revolute { axis, continuous: false }),
            "continuous" => RawJointType::Movable(JointKind::Revolute { axis, continuous: true }),
            "prismatic" => RawJointType::Movable(JointKind::Prismatic { axis }),
            "fixed" => RawJointType::Fixed,
            "floating" | "planar" => {
                return Err(self.error(
                    node,
                    element,
                    ErrorKind::UnsupportedJoint,
                    format!(
                        "`{type_name}` joints are not supported inside the tree (the root gets a free-flyer joint)"
                    ),
                ))
            }
            other => {
                return Err(self.error(
                    node,
                    element,
                    ErrorKind::UnsupportedJoint,
                    format!("unknown joint type `{other}` (expected revolute, continuous, prismatic or fixed)"),
                ))
            }
        };
        let limits = self.read_limits(node, &element, type_name)?;
        let (mut damping, mut friction, mut armature) = (0.0, 0.0, 0.0);
        if let Some(d) = child(node, "dynamics") {
            let d_element = format!("{element} <dynamics>");
            damping = self.number_or(d, &d_element, "damping", 0.0)?;
            friction = self.number_or(d, &d_element, "friction", 0.0)?;
            armature = self.number_or(d, &d_element, "armature", 0.0)?;
            if armature < 0.0 {
                return Err(self.error(
                    d,
                    d_element,
                    ErrorKind::InvalidArmature,
                    format!("`armature` must be non-negative (kg·m² or kg), found {armature}"),
                ));
            }
        }
        Ok(RawJoint { name, node, kind, parent, child: child_link, origin, limits, damping, friction, armature })
    }

    fn read_limits(&self, joint: roxmltree::Node, element: &str, type_name: &str) -> Result<JointLimits, LoadError> {
        let needs_limit = matches!(type_name, "revolute" | "prismatic");
        let Some(l) = child(joint, "limit") else {
            if needs_limit {
                return Err(self.error(
                    joint,
                    element,
                    ErrorKind::MissingElement,
                    format!("a {type_name} joint needs <limit>"),
                ));
            }
            return Ok(JointLimits::default());
        };
        let l_element = format!("{element} <limit>");
        let optional = |attr: &str| -> Result<Option<f64>, LoadError> {
            match l.attribute(attr) {
                Some(t) => Ok(Some(self.numbers::<1>(l, &l_element, attr, t)?[0])),
                None => Ok(None),
            }
        };
        let (mut lower, mut upper) = (optional("lower")?, optional("upper")?);
        let (velocity, effort) = (optional("velocity")?, optional("effort")?);
        if needs_limit {
            // URDF: lower/upper default to 0; effort and velocity are required.
            lower = Some(lower.unwrap_or(0.0));
            upper = Some(upper.unwrap_or(0.0));
            for (attr, value) in [("effort", effort), ("velocity", velocity)] {
                if value.is_none() {
                    return Err(self.error(
                        l,
                        &l_element,
                        ErrorKind::MissingElement,
                        format!("missing attribute `{attr}`"),
                    ));
                }
            }
        } else if type_name == "continuous" {
            // Position limits of a continuous joint are meaningless: drop them.
            lower = None;
            upper = None;
        }
        if let (Some(lo), Some(up)) = (lower, upper) {
            if lo > up {
                return Err(self.error(
                    l,
                    &l_element,
                    ErrorKind::InvalidLimit,
                    format!("lower limit {lo} exceeds upper limit {up}"),
                ));
            }
        }
        for (attr, value) in [("velocity", velocity), ("effort", effort)] {
            if let Some(v) = value {
                if v < 0.0 {
                    return Err(self.error(
                        l,
                        &l_element,
                        ErrorKind::InvalidLimit,
                        format!("`{attr}` must be non-negative, found {v}"),
                    ));
                }
            }
        }
        Ok(JointLimits { lower, upper, velocity, effort })
    }
}

/// The first child element with this tag.
fn child<'a>(node: roxmltree::Node<'a, 'a>, tag: &str) -> Option<roxmltree::Node<'a, 'a>> {
    node.children().find(|n| n.has_tag_name(tag))
}

/// A rotational inertia is physical when its principal moments are non-negative and satisfy the
/// triangle inequality (each at most the sum of the other two), up to a relative tolerance.
fn check_physical_inertia(i: &Symmetric3<f64>) -> Result<(), String> {
    let m = nalgebra::Matrix3::from_fn(|r, c| i.get(r, c));
    let eig = nalgebra::SymmetricEigen::new(m).eigenvalues;
    let mut l = [eig[0], eig[1], eig[2]];
    l.sort_by(|a, b| a.total_cmp(b));
    let tol = 1e-9 * l[2].abs().max(1e-300);
    if l[0] < -tol {
        return Err(format!(
            "not positive semi-definite: principal moments {:.6e}, {:.6e}, {:.6e} kg·m²",
            l[0], l[1], l[2]
        ));
    }
    if l[0] + l[1] < l[2] - tol {
        return Err(format!(
            "violates the triangle inequality: principal moments {:.6e} + {:.6e} < {:.6e} kg·m²",
            l[0], l[1], l[2]
        ));
    }
    Ok(())
}

/// Tree checks, Pinocchio's joint order, fixed-joint merging.
fn build_model(p: &Parser, raw: RawRobot) -> Result<Model, LoadError> {
    let robot_element = format!("robot \"{}\"", raw.name);
    if raw.links.is_empty() {
        return Err(p.error(raw.node, robot_element, ErrorKind::NoRoot, "the robot has no links"));
    }
    // One parent per link.
    let mut parent_joint: Vec<Option<usize>> = vec![None; raw.links.len()];
    for (k, j) in raw.joints.iter().enumerate() {
        if let Some(prev) = parent_joint[j.child] {
            return Err(p.error(
                j.node,
                format!("joint \"{}\"", j.name),
                ErrorKind::MultipleParents,
                format!(
                    "link \"{}\" is already the child of joint \"{}\"",
                    raw.links[j.child].name, raw.joints[prev].name
                ),
            ));
        }
        parent_joint[j.child] = Some(k);
    }
    let roots: Vec<usize> = (0..raw.links.len()).filter(|&l| parent_joint[l].is_none()).collect();
    let root = match roots.as_slice() {
        [] => {
            return Err(p.error(
                raw.node,
                robot_element,
                ErrorKind::NoRoot,
                "every link is the child of a joint, so the joints form a cycle and there is no root link",
            ))
        }
        [r] => *r,
        many => {
            let names: Vec<String> = many.iter().map(|&l| format!("\"{}\"", raw.links[l].name)).collect();
            return Err(p.error(
                raw.links[many[1]].node,
                format!("link \"{}\"", raw.links[many[1]].name),
                ErrorKind::MultipleRoots,
                format!("several links have no parent joint ({}); a URDF must be one tree", names.join(", ")),
            ));
        }
    };
    // Children of each link, in the lexicographic order of the joint names.
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); raw.links.len()];
    for (k, j) in raw.joints.iter().enumerate() {
        children[j.parent].push(k);
    }
    for c in &mut children {
        c.sort_by(|&a, &b| raw.joints[a].name.as_bytes().cmp(raw.joints[b].name.as_bytes()));
    }

    let mut builder = TreeBuilder {
        raw: &raw,
        children: &children,
        bodies: vec![Body {
            name: raw.links[root].name.clone(),
            parent: None,
            joint: None,
            placement: Transform::identity(),
            inertia: Inertia::zero(),
        }],
        frames: Vec::new(),
        collisions: Vec::new(),
        visited: vec![false; raw.links.len()],
    };
    builder.visit(root);
    if let Some(l) = builder.visited.iter().position(|v| !v) {
        let j = parent_joint[l].expect("a non-root link has a parent joint");
        return Err(p.error(
            raw.joints[j].node,
            format!("joint \"{}\"", raw.joints[j].name),
            ErrorKind::Cycle,
            format!(
                "link \"{}\" is not reachable from the root \"{}\": the joints form a cycle",
                raw.links[l].name, raw.links[root].name
            ),
        ));
    }
    let TreeBuilder { bodies, frames, mut collisions, .. } = builder;
    // File order of the links, then of their elements (the visit order is the tree's).
    let link_order: HashMap<&str, usize> = raw.links.iter().enumerate().map(|(k, l)| (l.name.as_str(), k)).collect();
    collisions.sort_by_key(|c| link_order[c.link.as_str()]);

    // Every movable joint must move some mass.
    let mut subtree_mass: Vec<f64> = bodies.iter().map(|b| b.inertia.mass).collect();
    for b in (1..bodies.len()).rev() {
        let parent = bodies[b].parent.expect("non-root body has a parent");
        subtree_mass[parent] += subtree_mass[b];
    }
    for (b, body) in bodies.iter().enumerate().skip(1) {
        if subtree_mass[b] <= 0.0 {
            let joint = body.joint.as_ref().expect("non-root body has a joint");
            let node = raw.joints.iter().find(|j| j.name == joint.name).expect("joint exists").node;
            return Err(p.error(
                node,
                format!("joint \"{}\"", joint.name),
                ErrorKind::MasslessSubtree,
                "this movable joint moves no mass (no <inertial> in its subtree): the mass matrix would be singular",
            ));
        }
    }
    if subtree_mass[0] <= 0.0 {
        return Err(p.error(raw.node, robot_element, ErrorKind::MasslessSubtree, "the robot has no mass"));
    }
    // Every number is finite on its own (checked when read), but products and sums of large ones
    // (a mass of 1e300 at 1e10 m, placements composed along a chain) can overflow.
    if let Some((link, what)) = first_overflow(&bodies, &frames, &collisions, &subtree_mass) {
        let node = raw.links.iter().find(|l| l.name == link).map_or(raw.node, |l| l.node);
        return Err(p.error(
            node,
            format!("link \"{link}\""),
            ErrorKind::NonFiniteNumber,
            format!("{what} overflows to a non-finite value: the numbers of this link or of the joints above it are too large"),
        ));
    }
    let n = bodies.len() - 1;
    Ok(Model {
        name: raw.name.clone(),
        bodies,
        frames,
        collisions,
        nq: FREE_FLYER_NQ + n,
        nv: FREE_FLYER_NV + n,
        gravity: Vector3(Model::GRAVITY),
    })
}

/// The first link (name) whose derived quantities are not finite, and which quantity.
fn first_overflow(
    bodies: &[Body],
    frames: &[Frame],
    collisions: &[Collision],
    subtree_mass: &[f64],
) -> Option<(String, &'static str)> {
    let finite = |xs: &[f64]| xs.iter().all(|x| x.is_finite());
    let transform = |t: &Transform<f64>| t.rotation.0.iter().all(|r| finite(r)) && finite(&t.translation.0);
    for (b, body) in bodies.iter().enumerate() {
        let i = &body.inertia;
        if !transform(&body.placement) {
            return Some((body.name.clone(), "the joint placement"));
        }
        if !(i.mass.is_finite() && finite(&i.first_moment.0) && finite(&i.rotational.0)) {
            return Some((body.name.clone(), "the body's inertia"));
        }
        if !subtree_mass[b].is_finite() {
            return Some((body.name.clone(), "the mass of the subtree"));
        }
    }
    if let Some(f) = frames.iter().find(|f| !transform(&f.placement)) {
        return Some((f.name.clone(), "the frame placement"));
    }
    if let Some(c) = collisions.iter().find(|c| !transform(&c.placement)) {
        return Some((c.link.clone(), "the collision shape's placement"));
    }
    None
}

struct TreeBuilder<'r, 'a> {
    raw: &'r RawRobot<'a>,
    children: &'r [Vec<usize>],
    bodies: Vec<Body>,
    frames: Vec<Frame>,
    collisions: Vec<Collision>,
    visited: Vec<bool>,
}

impl TreeBuilder<'_, '_> {
    /// Visits the tree from `root` depth-first, in the order a recursion would (a link, then the
    /// subtree of each child joint in turn), with an explicit stack: a chain of 100,000 joints must
    /// not overflow the thread's stack.
    fn visit(&mut self, root: usize) {
        enum Step {
            /// A link welded to `body` at `placement` (link frame in body frame).
            Link { link: usize, body: usize, placement: Transform<f64> },
            /// Joint `joint`, whose parent link sits in `body` at `placement`.
            Joint { joint: usize, body: usize, placement: Transform<f64> },
        }
        let mut stack = vec![Step::Link { link: root, body: 0, placement: Transform::identity() }];
        while let Some(step) = stack.pop() {
            match step {
                Step::Link { link, body, placement } => {
                    self.visited[link] = true;
                    let raw_link = &self.raw.links[link];
                    let is_marker = raw_link.inertia.is_none() && self.children[link].is_empty();
                    self.frames.push(Frame { name: raw_link.name.clone(), body, placement, is_marker });
                    if let Some(inertia) = &raw_link.inertia {
                        self.bodies[body].inertia += inertia.transformed(&placement);
                    }
                    for (origin, geometry) in &raw_link.collisions {
                        self.collisions.push(Collision {
                            link: raw_link.name.clone(),
                            body,
                            placement: placement.compose(origin),
                            geometry: geometry.clone(),
                        });
                    }
                    // Reversed: the first child is popped (and its whole subtree done) first.
                    for &joint in self.children[link].iter().rev() {
                        stack.push(Step::Joint { joint, body, placement });
                    }
                }
                Step::Joint { joint, body, placement } => {
                    let j = &self.raw.joints[joint];
                    let joint_placement = placement.compose(&j.origin);
                    match &j.kind {
                        RawJointType::Fixed => {
                            stack.push(Step::Link { link: j.child, body, placement: joint_placement })
                        }
                        RawJointType::Movable(kind) => {
                            let index = self.bodies.len();
                            let dof = index - 1;
                            self.bodies.push(Body {
                                name: self.raw.links[j.child].name.clone(),
                                parent: Some(body),
                                joint: Some(Joint {
                                    name: j.name.clone(),
                                    kind: *kind,
                                    idx_q: FREE_FLYER_NQ + dof,
                                    idx_v: FREE_FLYER_NV + dof,
                                    armature: j.armature,
                                    limits: j.limits,
                                    damping: j.damping,
                                    friction: j.friction,
                                }),
                                placement: joint_placement,
                                inertia: Inertia::zero(),
                            });
                            stack.push(Step::Link { link: j.child, body: index, placement: Transform::identity() });
                        }
                    }
                }
            }
        }
    }
}
