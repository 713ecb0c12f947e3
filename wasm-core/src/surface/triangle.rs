//! Point–triangle geometry in barycentric coordinates.

use glam::DVec3;

/// Barycentric coordinates (over a, b, c) of the point of triangle abc closest
/// to `p`: the projection onto the plane when it falls inside, else the nearest
/// point of the three edges. Exact zeros where the closest point is on an edge
/// or a vertex. Built from cross products and per-edge projections (not from
/// differences of dot products, which cancel on thin slivers).
pub(crate) fn closest_barycentric(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let n = (b - a).cross(c - a);
    let nn = n.length_squared();
    if nn > 0.0 && nn.is_finite() {
        let q = p - n * (n.dot(p - a) / nn);
        let u = n.dot((c - b).cross(q - b)) / nn;
        let v = n.dot((a - c).cross(q - c)) / nn;
        let w = n.dot((b - a).cross(q - a)) / nn;
        if u >= 0.0 && v >= 0.0 && w >= 0.0 {
            let sum = u + v + w;
            return DVec3::new(u, v, w) / sum;
        }
    }
    // Outside (or degenerate): the nearest of the three edges.
    let edge = |from: DVec3, to: DVec3| {
        let e = to - from;
        let ee = e.length_squared();
        let t = if ee > 0.0 {
            ((p - from).dot(e) / ee).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p.distance_squared(from + e * t), t)
    };
    let (dab, tab) = edge(a, b);
    let (dbc, tbc) = edge(b, c);
    let (dca, tca) = edge(c, a);
    let bary = if dab <= dbc && dab <= dca {
        DVec3::new(1.0 - tab, tab, 0.0)
    } else if dbc <= dca {
        DVec3::new(0.0, 1.0 - tbc, tbc)
    } else {
        DVec3::new(tca, 0.0, 1.0 - tca)
    };
    if bary.is_finite() {
        bary
    } else {
        DVec3::splat(1.0 / 3.0)
    }
}

/// The point of triangle abc closest to `p`: its barycentrics (`closest_barycentric`)
/// and where it is.
pub(crate) fn nearest_on_triangle(p: DVec3, [a, b, c]: [DVec3; 3]) -> (DVec3, DVec3) {
    let bary = closest_barycentric(p, a, b, c);
    (bary, a * bary.x + b * bary.y + c * bary.z)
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

/// Unit normal of triangle abc (counter-clockwise), zero for a degenerate one.
pub(crate) fn unit_normal([a, b, c]: [DVec3; 3]) -> DVec3 {
    (b - a).cross(c - a).normalize_or_zero()
}
