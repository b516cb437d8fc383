//! The paper's Section 4 case: the 10-degree arc through the singular pose, and the figures the paper prints for it.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::path::{PathError, Piece, ProgrammedPath, ToolPath};
use crate::robot::{Pose, WorkpieceFrame};

/// The simulation case of the paper's Section 4: a circular arc of radius `R_c` and central
/// angle `theta_0`, fed downward, placed by Eq. 34 so that it passes the singular pose at
/// `theta = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperCase {
    /// `R_c`, mm.
    pub arc_radius: f64,
    /// `theta_0`, rad.
    pub central_angle: f64,
    /// `n`: the arc is given as `n + 1` CAM points evenly spaced in `theta`.
    pub segments: usize,
    /// The workpiece frame of Eq. 34.
    pub frame: WorkpieceFrame,
}

impl Default for PaperCase {
    /// `R_c = 1000 mm`, `theta_0 = 10 deg`, `n = 100`, `^wR_0 = diag(-1, 1, -1)`,
    /// `^w d = (0, 0, 1350) mm`.
    fn default() -> Self {
        Self {
            arc_radius: 1000.0,
            central_angle: 10f64.to_radians(),
            segments: 100,
            frame: WorkpieceFrame {
                rotation: Rotation3::from_matrix_unchecked(Matrix3::from_diagonal(&Vector3::new(
                    -1.0, 1.0, -1.0,
                ))),
                offset: Vector3::new(0.0, 0.0, 1350.0),
            },
        }
    }
}

impl PaperCase {
    /// `theta` of CAM point `k`: from `-theta_0/2` to `theta_0/2`.
    ///
    /// ```
    /// let case = trimule::PaperCase::default();
    /// assert!((case.theta(50)).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn theta(&self, k: usize) -> f64 {
        #[allow(clippy::cast_precision_loss)]
        let t = k as f64 / self.segments as f64;
        self.central_angle * (t - 0.5)
    }

    /// The CAM points in {R0}: `^w r_C = (0, R_c sin theta, R_c (cos theta - 1))` and
    /// `^w w = (0, sin theta, cos theta)` (tip toward spindle) mapped by Eq. 34.
    ///
    /// ```
    /// let case = trimule::PaperCase::default();
    /// let poses = case.cam_points();
    /// assert_eq!(poses.len(), 101);
    /// assert!((poses[50].tip().z - 1350.0).abs() < 1e-12);
    /// assert!((poses[50].axis().z - 1.0).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn cam_points(&self) -> Vec<Pose> {
        (0..=self.segments)
            .map(|k| {
                let (s, c) = self.theta(k).sin_cos();
                let r_w = Vector3::new(0.0, self.arc_radius * s, self.arc_radius * (c - 1.0));
                self.frame
                    .to_robot(r_w, Vector3::new(0.0, s, c))
                    .expect("the arc's poses are finite")
            })
            .collect()
    }

    /// The interpolated tool path of the CAM points, modelling the programmed arc
    /// ([`PaperCase::programmed_arc`]) rather than the chords between the points.
    ///
    /// # Errors
    /// Those of [`ToolPath::interpolate`] (none for sensible settings).
    ///
    /// ```
    /// let case = trimule::PaperCase::default();
    /// let path = case.tool_path()?;
    /// assert_eq!(path.params().len(), 101);
    /// assert!((path.programmed().length() - 1000.0 * case.central_angle).abs() < 1e-9);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    pub fn tool_path(&self) -> Result<ToolPath, PathError> {
        ToolPath::interpolate(&self.cam_points())?
            .with_programmed(ProgrammedPath::new(vec![self.programmed_arc()?])?, vec![0.0, 1.0])
    }

    /// The arc the paper programs: radius `R_c` about `^w(0, 0, -R_c)`, the tool axis turning
    /// with the radius (Eq. 34), in {R0}.
    ///
    /// # Errors
    /// [`PathError::InvalidSettings`] for a degenerate arc (zero radius or angle).
    ///
    /// ```
    /// let case = trimule::PaperCase::default();
    /// let arc = case.programmed_arc()?;
    /// let mid = arc.pose_at(0.5);
    /// assert!((mid.tip() - case.cam_points()[50].tip()).norm() < 1e-9);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    pub fn programmed_arc(&self) -> Result<Piece, PathError> {
        let points = self.cam_points();
        let (start, end) = (points[0], points[self.segments]);
        let center = self.frame.point_to_robot(Vector3::new(0.0, 0.0, -self.arc_radius));
        let normal =
            nalgebra::Unit::try_new((start.tip() - center).cross(&(end.tip() - center)), 0.0)
                .ok_or_else(|| PathError::InvalidSettings { reason: "a degenerate arc".into() })?;
        Piece::arc(start, end, center, normal)
    }

    /// The arc angle `theta` of a tool tip in {R0}, recovered through Eq. 34.
    ///
    /// ```
    /// let case = trimule::PaperCase::default();
    /// let tip = case.cam_points()[60].tip();
    /// assert!((case.theta_of_tip(&tip) - case.theta(60)).abs() < 1e-12);
    /// ```
    #[must_use]
    pub fn theta_of_tip(&self, tip: &Vector3<f64>) -> f64 {
        let r_w = self.frame.rotation * tip + self.frame.offset;
        r_w.y.atan2(self.arc_radius + r_w.z)
    }
}

/// The numbers the paper prints for its Section 4 case, to report beside ours. Several do
/// not agree with each other or with Table 1's geometry (docs/conventions.md); `trimule paper` explains
/// each difference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperFigures {
    /// Eq. 35: the singular domain in theta, `[-0.042, 0.042]` deg.
    pub theta_max_deg: f64,
    /// Eq. 35: `u_f* = 0.4978`.
    pub u_f: f64,
    /// Eq. 35: `u_g* = 0.5022`.
    pub u_g: f64,
    /// Eq. 35: `f = 4978`.
    pub f: usize,
    /// Eq. 35: `g = 5022`.
    pub g: usize,
    /// Eq. 35: `a = 51`.
    pub a: usize,
    /// Eq. 35: `b = 53`.
    pub b: usize,
    /// Eq. 35: `u_a = 0.49`.
    pub u_a: f64,
    /// Eq. 35: `u_b = 0.51`.
    pub u_b: f64,
    /// Fig. 10, case 1: `mu_max = 0.3525` at `r_P = (0, 0, 1000)`.
    pub mu_max: f64,
    /// Fig. 10, case 2: `mu_min = 0.2183` at `r_P = (0, -790, 1400)`.
    pub mu_min: f64,
    /// Fig. 10's two wrist centres, mm.
    pub mu_max_at: [f64; 3],
    /// Fig. 10's second wrist centre, mm.
    pub mu_min_at: [f64; 3],
    /// Fig. 8: jumps before the correction, legs 1, 2, 3 (mm) and theta4 (rad).
    pub jump_before: [f64; 4],
    /// Fig. 9: largest simulated deviation before the correction, mm.
    pub max_deviation_before_mm: f64,
    /// Fig. 9: largest simulated deviation after the correction, mm.
    pub max_deviation_after_mm: f64,
}

/// The paper's printed Section 4 figures.
pub const PAPER_FIGURES: PaperFigures = PaperFigures {
    theta_max_deg: 0.042,
    u_f: 0.4978,
    u_g: 0.5022,
    f: 4978,
    g: 5022,
    a: 51,
    b: 53,
    u_a: 0.49,
    u_b: 0.51,
    mu_max: 0.3525,
    mu_min: 0.2183,
    mu_max_at: [0.0, 0.0, 1000.0],
    mu_min_at: [0.0, -790.0, 1400.0],
    jump_before: [108.0, 31.0, 31.0, std::f64::consts::PI],
    max_deviation_before_mm: 118.78,
    max_deviation_after_mm: 0.05,
};

#[cfg(test)]
mod tests {
    use super::PAPER_FIGURES;
    use crate::robot::trimule::TriMule;

    #[test]
    fn the_papers_second_mu_point_lies_on_the_line_at_its_height() {
        let robot = TriMule::default();
        let [_, _, z] = PAPER_FIGURES.mu_min_at;
        let line = robot.mu_profile(z, 2);
        assert_eq!(line[0].r_p.y, PAPER_FIGURES.mu_min_at[1]);
        assert!((line[0].mu - PAPER_FIGURES.mu_min).abs() < 5e-5);
    }
}
