//! URDF loading: a small parser over `roxmltree`.
//!
//! Why not `urdf-rs`: its 0.10 release pulls in three XML crates (serde-xml-rs, RustyXML,
//! quick-xml) plus regex, and reports malformed files as message strings. We need typed errors
//! that name the element (`joint[panda_joint3]/origin`), which a direct walk over a DOM gives for
//! a few hundred lines.
//!
//! Supported: `revolute`, `continuous` (unlimited revolute), `prismatic` and `fixed` joints;
//! `origin` xyz/rpy, `axis` (default x, as the URDF spec says), `limit` lower/upper.
//! `floating` and `planar` joints are errors, and so are two links or two joints with one name.
//!
//! # Collision geometry
//! Every `<collision>` of a link becomes a [`LinkShape`] of the robot body the link belongs to,
//! at the collision's `<origin>` (xyz/rpy in the link frame): `<sphere radius>`, `<box size>`
//! (full edge lengths), `<cylinder radius length>` (axis z, centred) and, as an extension of
//! URDF, `<capsule radius length>` (axis z, `length` = the segment between the two cap centres).
//! A `mesh` is skipped with a [`UrdfWarning`]; each attached link left without any collision
//! shape is named in a warning too.
//!
//! # Which links form the robot
//! The chain runs from [`UrdfOptions::base_link`] (default: the tree's root) to
//! [`UrdfOptions::tip_link`] (default: the only leaf; in a tree with several leaves whose
//! movable joints all lie on one path from the root, that path, on to the link above the
//! leaves below its last movable joint: a hand with fixed fingers, sensor and tool frames, a
//! fixed head beside the arm). Links joined to the chain by fixed joints
//! belong to the last actuated body before them, with the fixed joints' origins composed. Side
//! branches hanging off the chain (the two fingers of a hand, a grasp-target frame) are rigidly
//! attached to the chain link they hang from: fixed joints as they are, movable joints held at
//! the value given in [`UrdfOptions::branch_joint_values`], else at 0 with a
//! [`UrdfWarning::BranchJointHeld`]. Links below the tip count as such a branch of the tip.
//! Links above the base are not part of the robot.
//! `<mimic>` is not modelled (each joint moves on its own); it is reported as a warning.

use std::collections::HashMap;
use std::path::Path;

use roxmltree::{Document, Node};

use crate::Pose;
use crate::chain::{SerialChain, pose_from_xyz_rpy};
use crate::error::{KinError, Result};
use crate::joint::{Joint, JointKind, JointLimit};
use crate::robot::Robot;
use crate::shape::{LinkShape, Primitive};

/// Options of [`parse_urdf`]; see the module docs for how they shape the robot.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct UrdfOptions {
    /// Link at which the chain ends; needed when two branches of the tree hold movable joints
    /// (two arms, two sliding fingers). Without it the chain ends at the only leaf, or, when
    /// all movable joints lie on one path, at the link above the leaves below the last one.
    pub tip_link: Option<String>,
    /// Link at which the chain starts (default: the root of the tree).
    pub base_link: Option<String>,
    /// Values (rad or m) at which movable joints off the chain are held, by joint name.
    /// Joints off the chain that are not listed are held at 0.
    pub branch_joint_values: Vec<(String, f64)>,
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
    /// A joint's `<mimic>` is not modelled: the joint moves (or is held) on its own.
    MimicIgnored {
        /// The joint carrying the `<mimic>`.
        joint: String,
        /// The joint it mimics.
        mimicked: String,
    },
    /// A movable joint off the chain had no value in [`UrdfOptions::branch_joint_values`] and
    /// is held at 0.
    BranchJointHeld {
        /// Joint name.
        joint: String,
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
            UrdfWarning::MimicIgnored { joint, mimicked } => write!(
                f,
                "joint `{joint}`: <mimic joint=\"{mimicked}\"> is ignored; the joint moves on its own"
            ),
            UrdfWarning::BranchJointHeld { joint } => write!(
                f,
                "joint `{joint}` is off the chain and is held at 0 (set its value with the branch joint values)"
            ),
        }
    }
}

/// A loaded robot and the loader's warnings.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfModel {
    /// The robot (chain from the base link to the tip, with collision shapes).
    pub robot: Robot,
    /// Every link that is part of the robot and the body it belongs to (chain links in chain
    /// order, each followed by the side branches hanging from it); see [`LinkShape::body`].
    pub link_bodies: Vec<(String, usize)>,
    /// Warnings, in document order.
    pub warnings: Vec<UrdfWarning>,
}

impl UrdfModel {
    /// The body a link belongs to, if the link is part of the robot.
    pub fn body_of(&self, link: &str) -> Option<usize> {
        self.link_bodies
            .iter()
            .find(|(l, _)| l == link)
            .map(|&(_, b)| b)
    }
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
    /// The joint named by `<mimic joint>`, if any.
    mimic: Option<String>,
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
    // A fixed joint's axis is meaningless (URDF ignores it; VAMP's Panda writes `0 0 0`).
    let axis = match child(node, "axis").filter(|_| kind != JointKind::Fixed) {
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
    let mimic = child(node, "mimic").map(|m| m.attribute("joint").unwrap_or("").to_owned());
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
        mimic,
    })
}

/// Parses URDF text into a [`Robot`] (chain from the base link to the tip link).
///
/// # Errors
/// [`KinError::UrdfXml`] for malformed XML; [`KinError::UrdfMissing`] /
/// [`KinError::UrdfBadValue`] naming the element; [`KinError::UrdfDuplicate`],
/// [`KinError::UrdfUnsupportedJoint`], [`KinError::UrdfUnknownLink`], [`KinError::UrdfNotATree`],
/// [`KinError::UrdfAmbiguousTip`], [`KinError::UrdfNoSuchLink`], [`KinError::UrdfTipNotBelowBase`],
/// [`KinError::UrdfBranchJoint`];
/// chain-building errors.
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
                if link_index.contains_key(name) {
                    return Err(KinError::UrdfDuplicate {
                        kind: "link",
                        name: name.to_owned(),
                    });
                }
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
            "joint" => {
                let j = joint(&node)?;
                if joints.iter().any(|k| k.joint.name == j.joint.name) {
                    return Err(KinError::UrdfDuplicate {
                        kind: "joint",
                        name: j.joint.name,
                    });
                }
                if let Some(mimicked) = &j.mimic {
                    warnings.push(UrdfWarning::MimicIgnored {
                        joint: j.joint.name.clone(),
                        mimicked: mimicked.clone(),
                    });
                }
                joints.push(j);
            }
            _ => {}
        }
    }
    // Tree structure.
    let mut parent_joint: HashMap<&str, usize> = HashMap::new();
    let mut child_joints: HashMap<&str, Vec<usize>> = HashMap::new();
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
        child_joints.entry(j.parent.as_str()).or_default().push(ji);
    }
    let roots: Vec<&str> = links
        .iter()
        .map(|(n, _)| n.as_str())
        .filter(|n| !parent_joint.contains_key(n))
        .collect();
    let [tree_root] = roots.as_slice() else {
        return Err(KinError::UrdfNotATree {
            link: roots.get(1).map_or_else(
                || links.first().map_or(String::new(), |l| l.0.clone()),
                |s| (*s).to_owned(),
            ),
        });
    };
    let named = |l: &Option<String>| -> Result<Option<String>> {
        match l {
            Some(t) if !link_index.contains_key(t.as_str()) => {
                Err(KinError::UrdfNoSuchLink { link: t.clone() })
            }
            other => Ok(other.clone()),
        }
    };
    let base = named(&options.base_link)?.unwrap_or_else(|| (*tree_root).to_owned());
    let tip = match named(&options.tip_link)? {
        Some(t) => t,
        None => {
            let leaves: Vec<String> = links
                .iter()
                .map(|(n, _)| n.clone())
                .filter(|n| !child_joints.contains_key(n.as_str()))
                .collect();
            match leaves.as_slice() {
                [one] => one.clone(),
                _ => rigid_end(&leaves, &parent_joint, &joints)
                    .ok_or(KinError::UrdfAmbiguousTip { leaves })?,
            }
        }
    };
    // Path from the tip up to the base.
    let mut path = Vec::new();
    let mut cur = tip.as_str();
    while cur != base {
        let Some(&ji) = parent_joint.get(cur) else {
            // Reached the root without meeting the base.
            return Err(KinError::UrdfTipNotBelowBase {
                tip: tip.clone(),
                base: base.clone(),
            });
        };
        if path.len() > joints.len() {
            return Err(KinError::UrdfNotATree {
                link: cur.to_owned(),
            });
        }
        path.push(ji);
        cur = joints[ji].parent.as_str();
    }
    path.reverse();
    let chain_joints: Vec<Joint> = path.iter().map(|&ji| joints[ji].joint.clone()).collect();
    let chain = SerialChain::from_joints(&base, &chain_joints, Pose::identity(), &tip)?;
    for (name, _) in &options.branch_joint_values {
        let on_branch = joints
            .iter()
            .position(|j| &j.joint.name == name)
            .is_some_and(|ji| !path.contains(&ji));
        if !on_branch {
            return Err(KinError::UrdfBranchJoint {
                joint: name.clone(),
                reason: "no joint of that name hangs off the chain",
            });
        }
    }
    // Shapes: each link on the path belongs to the last actuated body before it, at the offset
    // of the fixed joints in between; side branches follow the chain link they hang from.
    let mut attach = Attach {
        links: &links,
        link_index: &link_index,
        shapes: Vec::new(),
        link_bodies: Vec::new(),
        warnings: &mut warnings,
    };
    let mut chain_links = vec![(base.as_str(), 0usize, Pose::identity())];
    let mut body = 0usize;
    let mut offset = Pose::identity();
    for j in &chain_joints {
        if j.kind == JointKind::Fixed {
            offset *= j.origin;
        } else {
            body += 1;
            offset = Pose::identity();
        }
        chain_links.push((j.child_link.as_str(), body, offset));
    }
    let on_chain = |l: &str| chain_links.iter().any(|(c, _, _)| *c == l);
    for &(link, body, offset) in &chain_links {
        attach.link(link, body, &offset);
        // Depth-first over the side branches hanging from this chain link, in document order.
        let mut stack: Vec<(usize, Pose)> = child_joints
            .get(link)
            .into_iter()
            .flatten()
            .rev()
            .filter(|&&ji| !on_chain(&joints[ji].joint.child_link))
            .map(|&ji| (ji, offset))
            .collect();
        while let Some((ji, at)) = stack.pop() {
            let j = &joints[ji];
            let pose = at * held_motion(j, options, attach.warnings)?;
            attach.link(&j.joint.child_link, body, &pose);
            if let Some(children) = child_joints.get(j.joint.child_link.as_str()) {
                stack.extend(children.iter().rev().map(|&c| (c, pose)));
            }
        }
    }
    let Attach {
        shapes,
        link_bodies,
        ..
    } = attach;
    let robot = Robot::new(&robot_name, chain, shapes, Vec::new())?;
    Ok(UrdfModel {
        robot,
        link_bodies,
        warnings,
    })
}

/// Collects the shapes of the links that make up the robot.
struct Attach<'a> {
    links: &'a [(String, Vec<(Primitive, Pose)>)],
    link_index: &'a HashMap<String, usize>,
    shapes: Vec<LinkShape>,
    link_bodies: Vec<(String, usize)>,
    warnings: &'a mut Vec<UrdfWarning>,
}

impl Attach<'_> {
    /// Adds `link`'s shapes to `body`, at `offset` (link frame in the body's link frame).
    fn link(&mut self, link: &str, body: usize, offset: &Pose) {
        let Some(&li) = self.link_index.get(link) else {
            return;
        };
        let (_, ls) = &self.links[li];
        if ls.is_empty() {
            self.warnings.push(UrdfWarning::NoCollisionShape {
                link: link.to_owned(),
            });
        }
        for (p, pose) in ls {
            self.shapes.push(LinkShape {
                body,
                shape: *p,
                pose: offset * pose,
            });
        }
        self.link_bodies.push((link.to_owned(), body));
    }
}

/// The pose of an off-chain joint's child in its parent's frame, the joint held at its value
/// (fixed joints: their origin).
fn held_motion(
    j: &RawJoint,
    options: &UrdfOptions,
    warnings: &mut Vec<UrdfWarning>,
) -> Result<Pose> {
    let joint = &j.joint;
    if joint.kind == JointKind::Fixed {
        return Ok(joint.origin);
    }
    let value = match options
        .branch_joint_values
        .iter()
        .find(|(n, _)| *n == joint.name)
    {
        Some(&(_, v)) => v,
        None => {
            warnings.push(UrdfWarning::BranchJointHeld {
                joint: joint.name.clone(),
            });
            0.0
        }
    };
    if !value.is_finite() {
        return Err(KinError::UrdfBranchJoint {
            joint: joint.name.clone(),
            reason: "the value is not finite",
        });
    }
    if value < joint.limit.lo || value > joint.limit.hi {
        return Err(KinError::UrdfBranchJoint {
            joint: joint.name.clone(),
            reason: "the value is outside the joint's limits",
        });
    }
    let motion = match joint.kind {
        JointKind::Revolute => Pose::rotation(joint.axis.into_inner() * value),
        _ => Pose::translation(
            joint.axis.x * value,
            joint.axis.y * value,
            joint.axis.z * value,
        ),
    };
    Ok(joint.origin * motion)
}

/// The default tip of a tree with several leaves, when every movable joint lies on one path
/// from the root: the chain is that path, on to the deepest link above all the leaves below
/// its last movable joint (a hand with fingers, sensor and tool frames, as UR and Robotiq
/// URDFs have them), and every other branch hangs from the chain through fixed joints only (a
/// fixed head or a sensor mast, as VAMP's Fetch has them). Any tip below that link gives the
/// same collision bodies, so this refuses nothing a user could mean otherwise. `None` when two
/// branches hold movable joints (two arms, two sliding fingers), where the user must choose.
fn rigid_end(
    leaves: &[String],
    parent_joint: &HashMap<&str, usize>,
    joints: &[RawJoint],
) -> Option<String> {
    // Links from `link` up to the root, the link first (bounded: every link has one parent
    // joint and the tree one root, checked before).
    let up = |link: &str| -> Vec<String> {
        let mut chain = vec![link.to_owned()];
        while let Some(&ji) = parent_joint.get(chain[chain.len() - 1].as_str()) {
            if chain.len() > joints.len() {
                break;
            }
            chain.push(joints[ji].parent.clone());
        }
        chain
    };
    let movable: Vec<&str> = joints
        .iter()
        .filter(|j| j.joint.kind != JointKind::Fixed)
        .map(|j| j.joint.child_link.as_str())
        .collect();
    // The link after the last movable joint: the one below all the others.
    let last = movable.iter().find_map(|&link| {
        let above = up(link);
        movable
            .iter()
            .all(|m| above.iter().any(|a| a == m))
            .then_some(above)
    })?;
    let below: Vec<Vec<String>> = leaves
        .iter()
        .map(|l| up(l))
        .filter(|chain| chain.contains(&last[0]))
        .collect();
    below
        .first()?
        .iter()
        .find(|link| below.iter().all(|c| c.contains(link)))
        .cloned()
}
