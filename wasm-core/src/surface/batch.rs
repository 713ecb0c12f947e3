//! Queries asked many at a time, answered in an order that follows space: on a
//! large model a query is bound by memory (in random order each one misses the
//! cache on most of its path down the BVH), while neighbours in Z-order read
//! the same nodes, leaves and corners. Answers come back in the order asked,
//! each exactly what the one-at-a-time query gives.

use super::{RayHit, Surface, SurfacePoint};
use glam::DVec3;

impl Surface {
    /// The closest surface point to each of `points`, in their order.
    pub fn closest_points(&self, points: &[DVec3]) -> Vec<SurfacePoint> {
        in_coherent_order(points, |i| {
            self.closest_point(points.get(i).copied().unwrap_or(DVec3::NAN))
        })
    }

    /// `closest_position` of each of `points`, in their order.
    pub fn closest_positions(&self, points: &[DVec3]) -> Vec<DVec3> {
        in_coherent_order(points, |i| {
            self.closest_position(points.get(i).copied().unwrap_or(DVec3::NAN))
        })
    }

    /// `ray_cast` of each (origin, direction) of `rays`, in their order. Ordered
    /// by the point one model size along each ray: rays from one camera then go
    /// by direction, rays from around the model by where they aim.
    pub fn ray_casts(&self, rays: &[(DVec3, DVec3)], max_distance: f64) -> Vec<Option<RayHit>> {
        let ahead: Vec<DVec3> = rays
            .iter()
            .map(|&(origin, direction)| origin + direction.normalize_or_zero() * self.scale())
            .collect();
        in_coherent_order(&ahead, |i| {
            let (origin, direction) = rays.get(i).copied()?;
            self.ray_cast(origin, direction, max_distance)
        })
    }
}

/// `answer(i)` for every index of `at`, computed in Z-order of the points `at`
/// and returned in index order.
pub(crate) fn in_coherent_order<T>(at: &[DVec3], mut answer: impl FnMut(usize) -> T) -> Vec<T> {
    let mut answers: Vec<Option<T>> = std::iter::repeat_with(|| None).take(at.len()).collect();
    for i in z_order(at) {
        if let Some(slot) = answers.get_mut(i) {
            *slot = Some(answer(i));
        }
    }
    answers.into_iter().flatten().collect()
}

/// The indices of `points` along a Z-order curve over their bounds (21 bits an
/// axis); points that are not finite come last.
fn z_order(points: &[DVec3]) -> Vec<usize> {
    let finite = || points.iter().filter(|p| p.is_finite());
    let min = finite().fold(DVec3::INFINITY, |m, &p| super::lower(m, p));
    let max = finite().fold(DVec3::NEG_INFINITY, |m, &p| super::upper(m, p));
    let cells = f64::from((1u32 << 21) - 1);
    let scale = cells / (max - min).max_element();
    let key = |p: &DVec3| -> u64 {
        if !p.is_finite() {
            return u64::MAX;
        }
        // NaN scale (one point, or all equal): every cell 0 (`as` takes NaN to 0).
        let cell = ((*p - min) * scale).to_array().map(|x| x as u64);
        let [x, y, z] = cell.map(spread);
        x << 2 | y << 1 | z
    };
    let mut keyed: Vec<(u64, usize)> = points.iter().map(key).zip(0..).collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

/// The low 21 bits of `x` moved to every third place.
fn spread(x: u64) -> u64 {
    let mut v = x & 0x1f_ffff;
    v = (v | v << 32) & 0x1f_0000_0000_ffff;
    v = (v | v << 16) & 0x1f_0000_ff00_00ff;
    v = (v | v << 8) & 0x100f_00f0_0f00_f00f;
    v = (v | v << 4) & 0x10c3_0c30_c30c_30c3;
    (v | v << 2) & 0x1249_2492_4924_9249
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_puts_each_bit_three_apart() {
        for i in 0..21 {
            assert_eq!(spread(1 << i), 1 << (3 * i), "bit {i}");
        }
    }

    #[test]
    fn z_order_visits_neighbours_together_and_non_finite_points_last() {
        // Two clusters, given interleaved: each is visited whole before the other.
        let near = |k: f64| DVec3::new(0.0, 0.0, k * 1e-3);
        let far = |k: f64| DVec3::new(1.0, 1.0, 1.0 + k * 1e-3);
        let points = [near(0.0), far(0.0), DVec3::NAN, near(1.0), far(1.0)];
        let order = z_order(&points);
        assert_eq!(order, vec![0, 3, 1, 4, 2]);
        assert_eq!(z_order(&[DVec3::ONE]), vec![0]);
        assert!(z_order(&[]).is_empty());
    }

    #[test]
    fn answers_come_back_in_the_order_asked() {
        let points: Vec<DVec3> = (0..50)
            .map(|i| DVec3::new(f64::from((i * 37) % 50), 0.0, 0.0))
            .collect();
        let answers = in_coherent_order(&points, |i| i * 10);
        assert_eq!(answers, (0..50).map(|i| i * 10).collect::<Vec<_>>());
    }
}
