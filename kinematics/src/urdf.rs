//! URDF loading: a small parser over `roxmltree`.
//!
//! Why not `urdf-rs`: its 0.10 release pulls in three XML crates (serde-xml-rs, RustyXML,
//! quick-xml) plus regex, and reports malformed files as message strings. We need typed errors
//! that name the element (`joint[panda_joint3]/origin`), which a direct walk over a DOM gives for
//! a few hundred lines.
//!
//! Supported: `revolute`, `continuous` (unlimited revolute), `prismatic` and `fixed` joints;
//! `origin` xyz/rpy, `axis` (default x, as the URDF spec says), `limit` lower/upper; collision
//! `box`, `cylinder`, `sphere` and `capsule` (length = segment length, axis z). A `mesh`
//! collision is skipped with a [`UrdfWarning`]; each link on the chain left without any
//! collision shape is named in a warning too. `floating` and `planar` joints are errors.

use std::collections::HashMap;
use std::path::Path;

use roxmltree::{Document, Node};

use crate::Pose;
use crate::chain::{SerialChain, pose_from_xyz_rpy};
use crate::error::{KinError, Result};
use crate::joint::{Joint, JointKind, JointLimit};
use crate::robot::Robot;
use crate::shape::{LinkShape, Primitive};

/// Options of [`parse_urdf`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct UrdfOptions {
    /// Link at which the chain ends; needed when the tree branches (e.g. gripper fingers).
    pub tip_link: Option<String>,
}

/// Something the loader skipped but the caller should know about.
#[derive(Debug, Clone, PartialEq)]
pub enum UrdfWarning {
    /// A mesh collision geometry was skipped.
    MeshSkipped {
        /// Link name.
        link: String,
        /// The mesh file.
        filename: String,
    },
    /// A link on the chain has no collision shape after loading: collision checks ignore it.
    NoCollisionShape {
        /// Link name.
        link: String,
    },
}

impl std::fmt::Display for UrdfWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            UrdfWarning::MeshSkipped { link, filename } => {
                write!(
                    f,
                    "link `{link}`: mesh collision `{filename}` skipped (meshes are not loaded)"
                )
            }
            UrdfWarning::NoCollisionShape { link } => {
                write!(
                    f,
                    "link `{link}` has no collision shape; it is not collision-checked"
                )
            }
        }
    }
}

/// A loaded robot and the loader's warnings.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfModel {
    /// The robot (chain from the root link to the tip, with collision shapes).
    pub robot: Robot,
    /// Warnings, in document order.
    pub warnings: Vec<UrdfWarning>,
}

/// Reads and parses a URDF file.
///
/// # Errors
/// [`KinError::Io`] when the file cannot be read, otherwise as [`parse_urdf`].
pub fn load_urdf(path: &Path, options: &UrdfOptions) -> Result<UrdfModel> {
    let text = std::fs::read_to_string(path).map_err(|e| KinError::Io {
        path: path.display().to_string(),
        kind: e.kind(),
    })?;
    parse_urdf(&text, options)
}

struct RawJoint {
    joint: Joint,
    parent: String,
}

fn attr<'a>(node: &Node<'a, '_>, element: &str, name: &'static str) -> Result<&'a str> {
    node.attribute(name).ok_or_else(|| KinError::UrdfMissing {
        element: element.to_owned(),
        missing: name,
    })
}

fn number(element: &str, attribute: &'static str, text: &str) -> Result<f64> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(KinError::UrdfBadValue {
            element: element.to_owned(),
            attribute,
            value: text.to_owned(),
        }),
    }
}

fn triple(element: &str, attribute: &'static str, text: &str) -> Result<[f64; 3]> {
    let bad = || KinError::UrdfBadValue {
        element: element.to_owned(),
        attribute,
        value: text.to_owned(),
    };
    let mut out = [0.0; 3];
    let mut it = text.split_whitespace();
    for o in &mut out {
        *o = it
            .next()
            .ok_or_else(bad)?
            .parse::<f64>()
            .map_err(|_| bad())?;
        if !o.is_finite() {
            return Err(bad());
        }
    }
    if it.next().is_some() {
        return Err(bad());
    }
    Ok(out)
}

fn child<'a, 'i>(node: &Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| c.has_tag_name(name))
}

fn origin(node: &Node<'_, '_>, element: &str) -> Result<Pose> {
    let Some(o) = child(node, "origin") else {
        return Ok(Pose::identity());
    };
    let path = format!("{element}/origin");
    let xyz = o
        .attribute("xyz")
        .map(|t| triple(&path, "xyz", t))
        .transpose()?;
    let rpy = o
        .attribute("rpy")
        .map(|t| triple(&path, "rpy", t))
        .transpose()?;
    Ok(pose_from_xyz_rpy(
        xyz.unwrap_or([0.0; 3]),
        rpy.unwrap_or([0.0; 3]),
    ))
}

/// A parsed collision element: a primitive, or the filename of a skipped mesh.
enum Collision {
    Shape(Primitive, Pose),
    Mesh(String),
}

fn collision(node: &Node<'_, '_>, element: &str) -> Result<Collision> {
    let pose = origin(node, element)?;
    let gpath = format!("{element}/geometry");
    let g = child(node, "geometry").ok_or_else(|| KinError::UrdfMissing {
        element: element.to_owned(),
        missing: "geometry",
    })?;
    let Some(shape) = g.children().find(|c| c.is_element()) else {
        return Err(KinError::UrdfMissing {
            element: gpath,
            missing: "box, cylinder, sphere, capsule or mesh",
        });
    };
    let spath = format!("{gpath}/{}", shape.tag_name().name());
    let positive = |attribute: &'static str, v: f64| {
        if v > 0.0 {
            Ok(v)
        } else {
            Err(KinError::UrdfBadValue {
                element: spath.clone(),
                attribute,
                value: v.to_string(),
            })
        }
    };
    let prim = match shape.tag_name().name() {
        "box" => {
            let s = triple(&spath, "size", attr(&shape, &spath, "size")?)?;
            for v in s {
                positive("size", v)?;
            }
            Primitive::Box {
                half_extents: [s[0] / 2.0, s[1] / 2.0, s[2] / 2.0],
            }
        }
        "sphere" => Primitive::Sphere {
            radius: positive(
                "radius",
                number(&spath, "radius", attr(&shape, &spath, "radius")?)?,
            )?,
        },
        "cylinder" | "capsule" => {
            let radius = positive(
                "radius",
                number(&spath, "radius", attr(&shape, &spath, "radius")?)?,
            )?;
            let length = number(&spath, "length", attr(&shape, &spath, "length")?)?;
            if length < 0.0 {
                return Err(KinError::UrdfBadValue {
                    element: spath,
                    attribute: "length",
                    value: length.to_string(),
                });
            }
            let half_length = length / 2.0;
            if shape.has_tag_name("cylinder") {
                Primitive::Cylinder {
                    radius,
                    half_length,
                }
            } else {
                Primitive::Capsule {
                    radius,
                    half_length,
                }
            }
        }
        "mesh" => {
            return Ok(Collision::Mesh(
                shape.attribute("filename").unwrap_or("").to_owned(),
            ));
        }
        _ => {
            return Err(KinError::UrdfBadValue {
                element: gpath,
                attribute: "(child element)",
                value: shape.tag_name().name().to_owned(),
            });
        }
    };
    Ok(Collision::Shape(prim, pose))
}

fn joint(node: &Node<'_, '_>) -> Result<RawJoint> {
    let name = node
        .attribute("name")
        .ok_or_else(|| KinError::UrdfMissing {
            element: "joint".to_owned(),
            missing: "name",
        })?;
    let el = format!("joint[{name}]");
    let kind_s = attr(node, &el, "type")?;
    let kind = match kind_s {
        "revolute" | "continuous" => JointKind::Revolute,
        "prismatic" => JointKind::Prismatic,
        "fixed" => JointKind::Fixed,
        "floating" | "planar" => {
            return Err(KinError::UrdfUnsupportedJoint {
                joint: name.to_owned(),
                kind: kind_s.to_owned(),
            });
        }
        other => {
            return Err(KinError::UrdfBadValue {
                element: el,
                attribute: "type",
                value: other.to_owned(),
            });
        }
    };
    let link_of = |tag: &'static str| -> Result<String> {
        let n = child(node, tag).ok_or_else(|| KinError::UrdfMissing {
            element: el.clone(),
            missing: tag,
        })?;
        Ok(attr(&n, &format!("{el}/{tag}"), "link")?.to_owned())
    };
    let parent = link_of("parent")?;
    let child_link = link_of("child")?;
    let origin = origin(node, &el)?;
    let axis = match child(node, "axis") {
        Some(a) => {
            let p = format!("{el}/axis");
            let v = nalgebra::Vector3::from(triple(&p, "xyz", attr(&a, &p, "xyz")?)?);
            if v.norm() < 1e-12 {
                return Err(KinError::UrdfBadValue {
                    element: p,
                    attribute: "xyz",
                    value: a.attribute("xyz").unwrap_or("").to_owned(),
                });
            }
            nalgebra::Unit::new_normalize(v)
        }
        None => nalgebra::Vector3::x_axis(),
    };
    let limit = if kind_s == "continuous" || kind == JointKind::Fixed {
        JointLimit::UNLIMITED
    } else {
        let p = format!("{el}/limit");
        let l = child(node, "limit").ok_or_else(|| KinError::UrdfMissing {
            element: el.clone(),
            missing: "limit",
        })?;
        let lo = l
            .attribute("lower")
            .map(|t| number(&p, "lower", t))
            .transpose()?
            .unwrap_or(0.0);
        let hi = l
            .attribute("upper")
            .map(|t| number(&p, "upper", t))
            .transpose()?
            .unwrap_or(0.0);
        if lo > hi {
            return Err(KinError::UrdfBadValue {
                element: p,
                attribute: "lower",
                value: lo.to_string(),
            });
        }
        JointLimit::new(lo, hi)
    };
    Ok(RawJoint {
        joint: Joint {
            name: name.to_owned(),
            kind,
            origin,
            axis,
            limit,
            child_link,
        },
        parent,
    })
}

/// Parses URDF text into a [`Robot`] (chain from the root link to the tip link).
///
/// # Errors
/// [`KinError::UrdfXml`] for malformed XML; [`KinError::UrdfMissing`] /
/// [`KinError::UrdfBadValue`] naming the element; [`KinError::UrdfUnsupportedJoint`],
/// [`KinError::UrdfUnknownLink`], [`KinError::UrdfNotATree`], [`KinError::UrdfAmbiguousTip`],
/// [`KinError::UrdfNoSuchLink`]; chain-building errors.
///
/// # Examples
/// ```
/// use splice_kinematics::urdf::{parse_urdf, UrdfOptions};
/// use splice_kinematics::Kinematics;
/// let text = r#"<robot name="r">
///   <link name="a"/> <link name="b"/>
///   <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
///     <axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint>
/// </robot>"#;
/// let m = parse_urdf(text, &UrdfOptions::default()).unwrap();
/// assert_eq!(m.robot.chain.dof(), 1);
/// assert_eq!(m.warnings.len(), 2); // neither link has a collision shape
/// ```
pub fn parse_urdf(text: &str, options: &UrdfOptions) -> Result<UrdfModel> {
    let doc = Document::parse(text).map_err(|source| KinError::UrdfXml { source })?;
    let root = doc.root_element();
    if !root.has_tag_name("robot") {
        return Err(KinError::UrdfMissing {
            element: "document".to_owned(),
            missing: "robot",
        });
    }
    let robot_name = root.attribute("name").unwrap_or("robot").to_owned();
    let mut warnings = Vec::new();
    // Links in document order with their collisions.
    let mut links: Vec<(String, Vec<(Primitive, Pose)>)> = Vec::new();
    let mut link_index: HashMap<String, usize> = HashMap::new();
    let mut joints: Vec<RawJoint> = Vec::new();
    for node in root.children().filter(|n| n.is_element()) {
        match node.tag_name().name() {
            "link" => {
                let name = node
                    .attribute("name")
                    .ok_or_else(|| KinError::UrdfMissing {
                        element: "link".to_owned(),
                        missing: "name",
                    })?;
                let mut shapes = Vec::new();
                for (i, c) in node
                    .children()
                    .filter(|c| c.has_tag_name("collision"))
                    .enumerate()
                {
                    match collision(&c, &format!("link[{name}]/collision[{i}]"))? {
                        Collision::Shape(p, pose) => shapes.push((p, pose)),
                        Collision::Mesh(filename) => warnings.push(UrdfWarning::MeshSkipped {
                            link: name.to_owned(),
                            filename,
                        }),
                    }
                }
                link_index.insert(name.to_owned(), links.len());
                links.push((name.to_owned(), shapes));
            }
            "joint" => joints.push(joint(&node)?),
            _ => {}
        }
    }
    // Tree structure.
    let mut parent_joint: HashMap<&str, usize> = HashMap::new();
    let mut has_children: HashMap<&str, bool> = HashMap::new();
    for (ji, j) in joints.iter().enumerate() {
        for l in [&j.parent, &j.joint.child_link] {
            if !link_index.contains_key(l.as_str()) {
                return Err(KinError::UrdfUnknownLink {
                    joint: j.joint.name.clone(),
                    link: l.clone(),
                });
            }
        }
        if parent_joint
            .insert(j.joint.child_link.as_str(), ji)
            .is_some()
        {
            return Err(KinError::UrdfNotATree {
                link: j.joint.child_link.clone(),
            });
        }
        has_children.insert(j.parent.as_str(), true);
    }
    let roots: Vec<&str> = links
        .iter()
        .map(|(n, _)| n.as_str())
        .filter(|n| !parent_joint.contains_key(n))
        .collect();
    let [base] = roots.as_slice() else {
        return Err(KinError::UrdfNotATree {
            link: roots.get(1).map_or_else(
                || links.first().map_or(String::new(), |l| l.0.clone()),
                |s| (*s).to_owned(),
            ),
        });
    };
    let tip = match &options.tip_link {
        Some(t) => {
            if !link_index.contains_key(t.as_str()) {
                return Err(KinError::UrdfNoSuchLink { link: t.clone() });
            }
            t.clone()
        }
        None => {
            let leaves: Vec<String> = links
                .iter()
                .map(|(n, _)| n.clone())
                .filter(|n| !has_children.contains_key(n.as_str()))
                .collect();
            match leaves.as_slice() {
                [one] => one.clone(),
                _ => return Err(KinError::UrdfAmbiguousTip { leaves }),
            }
        }
    };
    // Path from the tip up to the root.
    let mut path = Vec::new();
    let mut cur = tip.as_str();
    while let Some(&ji) = parent_joint.get(cur) {
        if path.len() > joints.len() {
            return Err(KinError::UrdfNotATree {
                link: cur.to_owned(),
            });
        }
        path.push(ji);
        cur = joints[ji].parent.as_str();
    }
    if cur != *base {
        return Err(KinError::UrdfNotATree {
            link: cur.to_owned(),
        });
    }
    path.reverse();
    let chain_joints: Vec<Joint> = path.iter().map(|&ji| joints[ji].joint.clone()).collect();
    let chain = SerialChain::from_joints(base, &chain_joints, Pose::identity(), &tip)?;
    // Shapes: each link on the path belongs to the last actuated body before it, at the offset
    // of the fixed joints in between.
    let mut shapes = Vec::new();
    let mut body = 0usize;
    let mut offset = Pose::identity();
    let mut visit = |link: &str, body: usize, offset: &Pose, warnings: &mut Vec<UrdfWarning>| {
        let li = link_index.get(link).copied().unwrap_or(0);
        let (_, ls) = &links[li];
        if ls.is_empty() {
            warnings.push(UrdfWarning::NoCollisionShape {
                link: link.to_owned(),
            });
        }
        for (p, pose) in ls {
            shapes.push(LinkShape {
                body,
                shape: *p,
                pose: offset * pose,
            });
        }
    };
    visit(base, 0, &offset, &mut warnings);
    for j in &chain_joints {
        if j.kind == JointKind::Fixed {
            offset *= j.origin;
        } else {
            body += 1;
            offset = Pose::identity();
        }
        visit(&j.child_link, body, &offset, &mut warnings);
    }
    let robot = Robot::new(&robot_name, chain, shapes, Vec::new())?;
    Ok(UrdfModel { robot, warnings })
}
