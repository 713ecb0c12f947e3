//! The BVH as flat parts (`Surface::to_parts` / `from_parts`, another WASM
//! instance): one node per box, children at `first` and `first + 1`, the form
//! that is checked on the way in; queries use the pairs built from it.

use super::{Bvh, Node, Pair};

impl Bvh {
    /// The nodes (root first, every interior node before its children) and the
    /// face order, for `Surface::to_parts`.
    pub(crate) fn raw(&self) -> (Vec<Node>, &[u32]) {
        let Some([a, b]) = self.pair(0).copied() else {
            return (Vec::new(), &self.order);
        };
        if b.first == Node::NONE.first && b.count == 0 {
            return (vec![self.exported(a)], &self.order);
        }
        let (min, max) = super::around(&[a, b]);
        let root = Node::new(min, max, 0, 0);
        let mut nodes = Vec::with_capacity(2 * self.pairs.len() + 1);
        nodes.push(root);
        // (node, pair): interior nodes written, their children not yet.
        let mut stack = vec![(0usize, 0u32)];
        while let Some((node, pair)) = stack.pop() {
            let Some(children) = self.pair(pair) else {
                continue;
            };
            let first = nodes.len();
            if let Some(n) = nodes.get_mut(node) {
                n.first = first as u32;
            }
            for (side, child) in children.iter().enumerate() {
                nodes.push(self.exported(*child));
                if child.count == 0 {
                    stack.push((first + side, child.first));
                }
            }
        }
        (nodes, &self.order)
    }

    /// `node` as the parts hold it: a leaf names the start of its run, not its id.
    fn exported(&self, node: Node) -> Node {
        if node.count == 0 {
            return node;
        }
        let start = self.runs.get(node.first as usize).map_or(0, |r| r[0]);
        Node {
            first: start,
            ..node
        }
    }

    /// A hierarchy from raw parts (its leaves still to frame: `frame_leaves`),
    /// checked so that every query ends: an interior node's children come after it
    /// (no cycles) and exist, a leaf's run lies in `order`, `order` names faces
    /// below `faces`, and no node is reached twice (a tree: pairs are built from
    /// the root down, one per interior node).
    pub(crate) fn from_raw(
        nodes: Vec<Node>,
        order: Vec<u32>,
        triangles: &[[u32; 3]],
    ) -> crate::error::Result<Bvh> {
        use crate::error::Error;
        let faces = triangles.len() as u32;
        if let Some(bad) = order.iter().find(|&&f| f >= faces) {
            return Err(Error::invalid(format!(
                "surface parts: the BVH names face {bad}, but there are {faces}"
            )));
        }
        if nodes.is_empty() != (faces == 0) {
            return Err(Error::invalid("surface parts: the BVH has no nodes"));
        }
        let malformed = |i: usize| {
            Error::invalid(format!(
                "surface parts: BVH node {i} is malformed (links out of order or range, or a non-finite box)"
            ))
        };
        for (i, node) in nodes.iter().enumerate() {
            let first = node.first as usize;
            let fits = if node.count > 0 {
                first + node.count as usize <= order.len()
            } else {
                first > i && first + 1 < nodes.len()
            };
            if !fits || !node.min().is_finite() || !node.max().is_finite() {
                return Err(malformed(i));
            }
        }
        let Some(&root) = nodes.first() else {
            return Ok(Bvh::with_corners(Vec::new(), order, triangles));
        };
        // (node, pair): interior nodes whose children are still to copy into `pair`.
        let (mut pairs, mut stack) = if root.count > 0 {
            (vec![Pair([root, Node::NONE])], Vec::new())
        } else {
            (vec![Pair::BLANK], vec![(0usize, 0usize)])
        };
        let mut reached = vec![false; nodes.len()];
        while let Some((node, pair)) = stack.pop() {
            let first = nodes.get(node).map_or(0, |n| n.first as usize);
            for side in 0..2 {
                let index = first + side;
                let mut child = *nodes.get(index).ok_or_else(|| malformed(node))?;
                match reached.get_mut(index) {
                    Some(seen) if !*seen => *seen = true,
                    _ => {
                        return Err(Error::invalid(format!(
                            "surface parts: BVH node {index} is reached twice (not a tree)"
                        )))
                    }
                }
                if child.count == 0 {
                    child.first = pairs.len() as u32;
                    stack.push((index, pairs.len()));
                    pairs.push(Pair::BLANK);
                }
                if let Some(slot) = pairs.get_mut(pair).and_then(|p| p.0.get_mut(side)) {
                    *slot = child;
                }
            }
        }
        Ok(Bvh::with_corners(pairs, order, triangles))
    }
}
