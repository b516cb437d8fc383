//! Fig. 10: `mu` across the task workspace, line by line.

use nalgebra::Vector3;

use super::TriMule;

/// A wrist centre and `mu` there (Fig. 10).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuSample {
    /// The wrist centre `r_P` in {R0}, mm.
    pub r_p: Vector3<f64>,
    /// `mu = d_w / sqrt(|r_P|^2 - d_v^2)`.
    pub mu: f64,
}

impl TriMule {
    /// One line of Fig. 10's map: `mu` (see [`TriMule::mu_at_wrist_centre`]) at `points`
    /// wrist centres evenly spaced across the task workspace's diameter in the plane
    /// `x0 = 0` at height `z0 = z` mm, from `y0 = -(d + R)` to `y0 = R - d`.
    ///
    /// `mu` depends on `|r_P|` alone, and the workspace's points nearest to and farthest from
    /// B4 lie in that plane, so these lines over the heights `H ..= H + h` span every value
    /// `mu` takes in the workspace. `points` below 2 is taken as 2 (the two ends).
    ///
    /// ```
    /// let robot = trimule::TriMule::default();
    /// let line = robot.mu_profile(1000.0, 121); // every 10 mm
    /// assert_eq!((line[0].r_p.y, line[120].r_p.y), (-790.0, 410.0));
    /// // The largest mu is where the line passes closest to B4: Fig. 10's case 1, (0, 0, 1000).
    /// let best = line.iter().max_by(|a, b| a.mu.total_cmp(&b.mu)).unwrap();
    /// assert_eq!(best.r_p.y, 0.0);
    /// assert!((best.mu - 0.3525).abs() < 5e-5);
    /// ```
    #[must_use]
    pub fn mu_profile(&self, z: f64, points: usize) -> Vec<MuSample> {
        let ws = &self.workspace;
        let points = points.max(2);
        #[allow(clippy::cast_precision_loss)]
        let step = 2.0 * ws.radius / (points - 1) as f64;
        (0..points)
            .map(|k| {
                #[allow(clippy::cast_precision_loss)]
                let y = -(ws.offset_y + ws.radius) + step * k as f64;
                let r_p = Vector3::new(0.0, y, z);
                MuSample { r_p, mu: self.mu_at_wrist_centre(&r_p) }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use crate::robot::trimule::TriMule;

    #[test]
    fn the_profiles_over_the_heights_reach_the_workspace_extremes() {
        let robot = TriMule::default();
        let ws = *robot.workspace();
        let (near, far) = (ws.nearest_to_base(), ws.farthest_from_base());
        let heights = [ws.distance, ws.distance + ws.height / 2.0, ws.distance + ws.height];
        let all: Vec<_> = heights.iter().flat_map(|&z| robot.mu_profile(z, 121)).collect();
        assert!(all.iter().all(|s| ws.contains(&s.r_p)));
        let max = all.iter().map(|s| s.mu).fold(f64::NEG_INFINITY, f64::max);
        let min = all.iter().map(|s| s.mu).fold(f64::INFINITY, f64::min);
        assert_eq!(max, robot.mu_at_wrist_centre(&near));
        assert_eq!(min, robot.mu_at_wrist_centre(&far));
        // mu falls with the distance from B4 along every line.
        for z in heights {
            let line = robot.mu_profile(z, 61);
            for pair in line.windows(2) {
                let (a, b) = (&pair[0], &pair[1]);
                assert_eq!(a.mu < b.mu, a.r_p.norm() > b.r_p.norm());
            }
        }
    }
}
