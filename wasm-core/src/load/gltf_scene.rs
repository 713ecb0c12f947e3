//! Which meshes the default glTF scene shows, and where (world matrices).

use crate::error::{Error, Result};
use glam::{Mat4, Quat, Vec3};
use gltf::scene::Transform;

/// (mesh, world matrix) for every node with a mesh in the default scene.
pub(super) fn instances(doc: &gltf::Document) -> Result<Vec<(gltf::Mesh<'_>, Mat4)>> {
    let json = doc.as_json();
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
            return Ok(doc.meshes().map(|m| (m, Mat4::IDENTITY)).collect())
        }
        (None, None) => {
            let mut is_child = vec![false; json.nodes.len()];
            for c in json.nodes.iter().flat_map(|n| n.children.iter().flatten()) {
                if let Some(flag) = is_child.get_mut(c.value()) {
                    *flag = true;
                }
            }
            (0..json.nodes.len()).filter(|&n| !is_child[n]).collect()
        }
    };
    let mut seen = vec![false; json.nodes.len()];
    let mut stack: Vec<(usize, Mat4)> = roots.iter().rev().map(|&r| (r, Mat4::IDENTITY)).collect();
    let mut out = Vec::new();
    while let Some((n, parent)) = stack.pop() {
        let node = checked_node(doc, n)?;
        // glTF nodes form trees; a node reached twice (bad file or a cycle) is used once.
        if std::mem::replace(&mut seen[n], true) {
            continue;
        }
        let world = parent * local_transform(&node)?;
        if let Some(mesh) = node.mesh() {
            out.push((mesh, world));
        }
        let children: Vec<usize> = node.children().map(|c| c.index()).collect();
        stack.extend(children.into_iter().rev().map(|c| (c, world)));
    }
    Ok(out)
}

/// Node `n`, once its child and mesh indices are known to exist (gltf unwraps them).
fn checked_node(doc: &gltf::Document, n: usize) -> Result<gltf::Node<'_>> {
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
    doc.nodes()
        .nth(n)
        .ok_or_else(|| Error::invalid(format!("glTF node {n} does not exist")))
}

fn local_transform(node: &gltf::Node) -> Result<Mat4> {
    let m = match node.transform() {
        Transform::Matrix { matrix } => Mat4::from_cols_array_2d(&matrix),
        // Not `Transform::matrix()`: that uses the quaternion as written, and
        // exporters write slightly non-unit ones; a zero one means no rotation.
        Transform::Decomposed {
            translation,
            rotation: [x, y, z, w],
            scale,
        } => {
            let q = Quat::from_xyzw(x, y, z, w);
            let q = if q.length_squared() > 0.0 {
                q.normalize()
            } else {
                Quat::IDENTITY
            };
            Mat4::from_scale_rotation_translation(Vec3::from(scale), q, Vec3::from(translation))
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
