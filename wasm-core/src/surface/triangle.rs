//! Point–triangle geometry in barycentric coordinates.

use glam::DVec3;

/// Barycentric coordinates (over a, b, c) of the point of triangle abc closest
/// to `p` (Ericson, Real-Time Collision Detection §5.1.5). Exact zeros where
/// the closest point is on an edge or a vertex.
pub(crate) fn closest_barycentric(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return DVec3::X;
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return DVec3::Y;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return DVec3::new(1.0 - v, v, 0.0);
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return DVec3::Z;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return DVec3::new(1.0 - w, 0.0, w);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return DVec3::new(0.0, 1.0 - w, w);
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    let bary = DVec3::new(1.0 - v - w, v, w);
    if bary.is_finite() {
        bary
    } else {
        DVec3::splat(1.0 / 3.0)
    }
}

/// Gradients of the three barycentric coordinates in the triangle's plane:
/// moving by `d` changes coordinate i by `d · grad[i]`.
pub(crate) fn barycentric_gradients(a: DVec3, b: DVec3, c: DVec3) -> [DVec3; 3] {
    let e1 = b - a;
    let e2 = c - a;
    let n = e1.cross(e2);
    let n2 = n.length_squared();
    if n2.is_nan() || n2 <= 0.0 {
        return [DVec3::ZERO; 3];
    }
    let g1 = e2.cross(n) / n2;
    let g2 = n.cross(e1) / n2;
    [-g1 - g2, g1, g2]
}

/// Barycentric coordinates of `p` projected onto the plane of abc (unclamped).
pub(crate) fn barycentric(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let [_, g1, g2] = barycentric_gradients(a, b, c);
    let v = (p - a).dot(g1);
    let w = (p - a).dot(g2);
    DVec3::new(1.0 - v - w, v, w)
}

/// Clamps to the triangle and renormalises; non-finite input gives the centroid.
pub(crate) fn clamp_barycentric(bary: DVec3) -> DVec3 {
    let b = bary.max(DVec3::ZERO);
    let sum = b.x + b.y + b.z;
    if sum > 0.0 && sum.is_finite() {
        b / sum
    } else {
        DVec3::splat(1.0 / 3.0)
    }
}
