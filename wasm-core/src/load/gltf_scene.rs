//! Which meshes the default glTF scene shows, and where (world matrices).

use crate::error::{Error, Result};
use glam::{DMat4, DQuat, DVec3};
use gltf::scene::Transform;

/// (mesh, world matrix) for every node with a mesh in the default scene. Linear
/// in the file: every node is checked once, and visited at most once.
/// World matrices are f64, so a model placed far from the origin keeps its shape.
pub(super) fn instances(doc: &gltf::Document) -> Result<Vec<(gltf::Mesh<'_>, DMat4)>> {
    let json = doc.as_json();
    for n in 0..json.nodes.len() {
        check_node(doc, n)?;
    }
    let roots: Vec<usize> = match (json.scene, json.scenes.first()) {
        (Some(s), _) => {
            let scene = json.scenes.get(s.value());
            let scene =
                scene.ok_or_else(|| Error::invalid(format!("glTF scene {s} does not exist")))?;
            scene.nodes.iter().map(|n| n.value()).collect()
        }
        (None, Some(first)) => first.nodes.iter().map(|n| n.value()).collect(),
        // No scenes and no nodes: show each mesh once rather than nothing.
        (None, None) if json.nodes.is_empty() => {
            return Ok(doc.meshes().map(|m| (m, DMat4::IDENTITY)).collect())
        }
        (None, None) => {
            let mut is_child = vec![false; json.nodes.len()];
            for c in json.nodes.iter().flat_map(|n| n.children.iter().flatten()) {
                if let Some(flag) = is_child.get_mut(c.value()) {
                    *flag = true;
                }
            }
            let roots = is_child.iter().enumerate().filter(|(_, &c)| !c);
            roots.map(|(n, _)| n).collect()
        }
    };
    let mut seen = vec![false; json.nodes.len()];
    let mut stack: Vec<(usize, DMat4)> =
        roots.iter().rev().map(|&r| (r, DMat4::IDENTITY)).collect();
    let mut out = Vec::new();
    while let Some((n, parent)) = stack.pop() {
        // glTF nodes form trees; a node reached twice (bad file or a cycle) is used
        // once, and its children are not listed again.
        let Some(visited) = seen.get_mut(n) else {
            return Err(Error::invalid(format!("glTF node {n} does not exist")));
        };
        if std::mem::replace(visited, true) {
            continue;
        }
        let node = doc.nodes().nth(n);
        let node = node.ok_or_else(|| Error::invalid(format!("glTF node {n} does not exist")))?;
        let world = parent * local_transform(&node)?;
        if let Some(mesh) = node.mesh() {
            out.push((mesh, world));
        }
        let unseen = |c: &usize| !seen.get(*c).copied().unwrap_or(true);
        let children: Vec<usize> = node.children().map(|c| c.index()).filter(unseen).collect();
        stack.extend(children.into_iter().rev().map(|c| (c, world)));
    }
    Ok(out)
}

/// Node `n`'s child and mesh indices exist (gltf unwraps them).
fn check_node(doc: &gltf::Document, n: usize) -> Result<()> {
    let json = doc.as_json();
    let node = json.nodes.get(n);
    let node = node.ok_or_else(|| Error::invalid(format!("glTF node {n} does not exist")))?;
    let children = node.children.iter().flatten();
    if let Some(c) = children.map(|c| c.value()).find(|&c| c >= json.nodes.len()) {
        return Err(Error::invalid(format!(
            "glTF node {n} has child {c}, which does not exist"
        )));
    }
    if let Some(m) = node.mesh.filter(|m| m.value() >= json.meshes.len()) {
        return Err(Error::invalid(format!(
            "glTF node {n} uses mesh {m}, which does not exist"
        )));
    }
    Ok(())
}

fn local_transform(node: &gltf::Node) -> Result<DMat4> {
    let m = match node.transform() {
        Transform::Matrix { matrix } => {
            DMat4::from_cols_array_2d(&matrix.map(|c| c.map(f64::from)))
        }
        // Not `Transform::matrix()`: that uses the quaternion as written, and
        // exporters write slightly non-unit ones; a zero one means no rotation.
        Transform::Decomposed {
            translation,
            rotation: [x, y, z, w],
            scale,
        } => {
            let q = DQuat::from_xyzw(x.into(), y.into(), z.into(), w.into());
            let q = if q.length_squared() > 0.0 {
                q.normalize()
            } else {
                DQuat::IDENTITY
            };
            let (scale, translation) = (scale.map(f64::from), translation.map(f64::from));
            DMat4::from_scale_rotation_translation(scale.into(), q, DVec3::from(translation))
        }
    };
    if !m.is_finite() {
        return Err(Error::invalid(format!(
            "glTF node {} has a transform that is not finite",
            node.index()
        )));
    }
    Ok(m)
}
