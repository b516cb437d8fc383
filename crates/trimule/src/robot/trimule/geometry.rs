//! The TriMule's dimensions (Table 1), leg stroke, task workspace (Table 2) and
//! forward-kinematics settings.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Dimensional parameters of the TriMule, mm (Table 1 and Eq. 14).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    /// `a_x = |A4 A2| = |A4 A3|`.
    #[serde(rename = "a_x_mm")]
    pub a_x: f64,
    /// `a_y = |A4 A1|`.
    #[serde(rename = "a_y_mm")]
    pub a_y: f64,
    /// `b_x = |B4 B2| = |B4 B3|`.
    #[serde(rename = "b_x_mm")]
    pub b_x: f64,
    /// `b_y = |B4 B1|`.
    #[serde(rename = "b_y_mm")]
    pub b_y: f64,
    /// `e = |A4 P|`.
    #[serde(rename = "e_mm")]
    pub e: f64,
    /// `d_v = |P Q|`, the wrist eccentricity.
    #[serde(rename = "d_v_mm")]
    pub d_v: f64,
    /// `d_w = |Q C|`, from the A axis to the tool tip.
    #[serde(rename = "d_w_mm")]
    pub d_w: f64,
}

impl Default for Geometry {
    /// The paper's Table 1.
    fn default() -> Self {
        Self { a_x: 135.0, a_y: 135.0, b_x: 320.0, b_y: 570.0, e: 345.0, d_v: 120.0, d_w: 350.0 }
    }
}

/// The range each telescopic leg can reach, mm.
///
/// The paper gives none. The defaults, 580 to 1310 mm, cover every pose with the wrist centre
/// in the default task workspace and the tool within 40 degrees of its singular axis, with
/// about 50 mm to spare at each end (checked by a test); set the real machine's values in the
/// robot configuration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stroke {
    /// The shortest leg, mm.
    #[serde(rename = "leg_min_mm")]
    pub leg_min: f64,
    /// The longest leg, mm.
    #[serde(rename = "leg_max_mm")]
    pub leg_max: f64,
}

impl Default for Stroke {
    fn default() -> Self {
        Self { leg_min: 580.0, leg_max: 1310.0 }
    }
}

/// The cylindrical task workspace of Table 2 (H, R, h, d), for the wrist centre P.
///
/// The paper's Fig. 6 that would define it is missing, so this is our reading (docs/conventions.md): a
/// cylinder of radius `R` whose axis is parallel to z0 through `(0, -d, 0)`, from `z0 = H` to
/// `z0 = H + h`. It puts Fig. 10's first extreme point `r_P = (0, 0, 1000)` on the near face
/// and its second point's y = -790 = -(R + d) on the cylinder wall; that point's z = 1400 lies
/// 100 mm beyond `H + h` in this reading, which is why our far-corner `mu` differs from the
/// paper's 0.2183 (see `trimule paper`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskWorkspace {
    /// `H`: distance from B4 to the near face along z0.
    #[serde(rename = "distance_mm")]
    pub distance: f64,
    /// `R`: radius.
    #[serde(rename = "radius_mm")]
    pub radius: f64,
    /// `h`: height along z0.
    #[serde(rename = "height_mm")]
    pub height: f64,
    /// `d`: offset of the cylinder axis toward -y0.
    #[serde(rename = "offset_y_mm")]
    pub offset_y: f64,
}

impl Default for TaskWorkspace {
    /// The paper's Table 2.
    fn default() -> Self {
        Self { distance: 1000.0, radius: 600.0, height: 300.0, offset_y: 190.0 }
    }
}

impl TaskWorkspace {
    /// Whether a wrist centre `r_P` lies in the workspace (boundary included, to 1e-9 mm).
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// let ws = trimule::robot::trimule::TaskWorkspace::default();
    /// assert!(ws.contains(&Vector3::new(0.0, 0.0, 1000.0)));
    /// assert!(!ws.contains(&Vector3::new(0.0, 500.0, 1100.0)));
    /// ```
    #[must_use]
    pub fn contains(&self, r_p: &Vector3<f64>) -> bool {
        const TOL: f64 = 1e-9;
        let radial = r_p.x.hypot(r_p.y + self.offset_y);
        radial <= self.radius + TOL
            && r_p.z >= self.distance - TOL
            && r_p.z <= self.distance + self.height + TOL
    }

    /// The centre of the cylinder.
    ///
    /// ```
    /// let c = trimule::robot::trimule::TaskWorkspace::default().centre();
    /// assert_eq!((c.x, c.y, c.z), (0.0, -190.0, 1150.0));
    /// ```
    #[must_use]
    pub fn centre(&self) -> Vector3<f64> {
        Vector3::new(0.0, -self.offset_y, self.distance + 0.5 * self.height)
    }

    /// The workspace point nearest to B4 (the origin of {R0}).
    ///
    /// ```
    /// let p = trimule::robot::trimule::TaskWorkspace::default().nearest_to_base();
    /// assert_eq!((p.x, p.y, p.z), (0.0, 0.0, 1000.0));
    /// ```
    #[must_use]
    pub fn nearest_to_base(&self) -> Vector3<f64> {
        // The cylinder's cross-section is a disc about (0, -d): the point of the disc nearest
        // the axis x = y = 0 is the origin itself when the disc covers it.
        let y = if self.offset_y <= self.radius { 0.0 } else { self.radius - self.offset_y };
        Vector3::new(0.0, y, self.distance)
    }

    /// The workspace point farthest from B4.
    ///
    /// ```
    /// let p = trimule::robot::trimule::TaskWorkspace::default().farthest_from_base();
    /// assert_eq!((p.x, p.y, p.z), (0.0, -790.0, 1300.0));
    /// ```
    #[must_use]
    pub fn farthest_from_base(&self) -> Vector3<f64> {
        let y = if self.offset_y >= 0.0 {
            -(self.offset_y + self.radius)
        } else {
            self.radius - self.offset_y
        };
        Vector3::new(0.0, y, self.distance + self.height)
    }
}

/// Settings of the Newton iteration of forward kinematics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForwardSettings {
    /// Convergence criterion: the largest leg-length residual accepted, mm.
    #[serde(rename = "tolerance_mm")]
    pub tolerance: f64,
    /// Iteration limit.
    pub max_iterations: usize,
}

impl Default for ForwardSettings {
    fn default() -> Self {
        Self { tolerance: 1e-10, max_iterations: 30 }
    }
}
