//! The TriMule (Sec. 2): its geometry, inverse kinematics (Eqs. 4-15) one pose at a time and
//! in vectorised batches, forward kinematics by Newton's method, Fig. 10's map of `mu`, and
//! its configuration file with the paper's robot embedded as the default.
//!
//! Uses [`crate::robot`] (the generic model it implements) and [`crate::math`].

mod batch;
mod config;
mod forward;
mod geometry;
mod inverse;
mod mu_map;

pub use batch::InverseBatch;
pub use config::{DEFAULT_ROBOT_TOML, LimitsConfig, PAPER_JERK_PER_S, TriMuleConfig, TriMuleKind};
pub use geometry::{ForwardSettings, Geometry, Stroke, TaskWorkspace};
pub use mu_map::MuSample;

use nalgebra::{Unit, Vector3};
use serde::{Deserialize, Serialize};

use crate::robot::{
    BatchError, ForwardSolution, JointLimits, JointSpec, Joints, KinematicsError, MachineSpec,
    Pose, PoseRows, PoseSlices, Robot, Solution,
};

/// The passive RP limb of the TriMule: its two rotations and its length (Eqs. 8-9).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PassiveLimb {
    /// Rotation about x0, rad.
    pub theta1: f64,
    /// Rotation about the limb's second axis `s_{2,4}`, rad.
    pub theta2: f64,
    /// Length `q4 = q_{3,4} = |r_P| - e`, mm.
    pub q4: f64,
}

/// The TriMule hybrid robot: a 1T2R parallel mechanism (three telescopic legs and a passive
/// RP limb) carrying an A/C wrist (Sec. 2.1).
///
/// The wrist's branch: a tool axis `w` is reached by two wrist settings, `(theta4, theta5)`
/// and `(theta4 + pi, -theta5)`, which put the wrist centre P on either side of Q. Inverse
/// kinematics takes the one of Eq. 6 (P the nearer to B4, `r_Q . v > 0`), which is
/// `sin theta5 > -d_v / |r_P|`; it returns `theta4` in `(-pi, pi]` and `theta5` in
/// `(-pi, pi]`. Over the documented joint ranges, legs within the stroke, `theta4` in
/// `(-pi, pi]` and `theta5` in `[0, pi]`, inverse kinematics undoes forward kinematics:
/// `ik(fk(q)) = q` (a property test checks it). Joints with `theta5 < 0` or `> pi` are the
/// other branch's, or this branch's with the legs of another pose: forward kinematics
/// accepts them, inverse kinematics never returns them.
///
/// ```
/// use nalgebra::Vector3;
/// use trimule::{Pose, Robot, TriMule};
/// let robot = TriMule::default();
/// let pose = Pose::new(Vector3::new(10.0, -200.0, 1500.0), Vector3::new(0.1, 0.2, 1.0));
/// let ik = robot.inverse(&pose)?;
/// let fk = robot.forward(&ik.joints, &robot.home())?;
/// assert!((fk.pose.tip() - pose.tip()).norm() < 1e-9);
/// # Ok::<(), trimule::robot::KinematicsError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TriMule {
    machine: MachineSpec,
    geometry: Geometry,
    limits: JointLimits,
    stroke: Stroke,
    workspace: TaskWorkspace,
    forward_settings: ForwardSettings,
}

impl Default for TriMule {
    /// The robot of the paper: Table 1, the joint limits of Section 4, Table 2.
    fn default() -> Self {
        Self::from_config(&TriMuleConfig::default())
    }
}

impl TriMule {
    /// Builds the robot from a validated configuration.
    ///
    /// ```
    /// let robot = trimule::TriMule::from_config(&trimule::robot::trimule::TriMuleConfig::default());
    /// assert_eq!(robot.geometry().d_w, 350.0);
    /// ```
    #[must_use]
    pub fn from_config(config: &TriMuleConfig) -> Self {
        Self {
            machine: machine_spec(&config.stroke),
            geometry: config.geometry,
            limits: config.limits.to_joint_limits(),
            stroke: config.stroke,
            workspace: config.workspace,
            forward_settings: config.forward_kinematics,
        }
    }

    /// The same robot with jerk limits where it has none: each joint's acceleration limit
    /// times [`PAPER_JERK_PER_S`] (the jerk `trimule paper` plans with,
    /// [`LimitsConfig::with_paper_jerk`]); a robot with jerk limits is returned as it is.
    ///
    /// ```
    /// use trimule::Robot;
    /// let robot = trimule::TriMule::default().with_paper_jerk();
    /// assert_eq!(robot.limits().jerk, Some([40_000.0, 40_000.0, 40_000.0, 190.0, 156.0]));
    /// ```
    #[must_use]
    pub fn with_paper_jerk(&self) -> Self {
        let l = &self.limits;
        let jerk = l.jerk.unwrap_or_else(|| l.accel.map(|a| PAPER_JERK_PER_S * a));
        Self { limits: JointLimits { jerk: Some(jerk), ..*l }, ..self.clone() }
    }

    /// The dimensional parameters.
    ///
    /// ```
    /// assert_eq!(trimule::TriMule::default().geometry().d_v, 120.0);
    /// ```
    #[must_use]
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// The leg stroke.
    ///
    /// ```
    /// let s = *trimule::TriMule::default().stroke();
    /// assert!(s.leg_min < s.leg_max);
    /// ```
    #[must_use]
    pub fn stroke(&self) -> &Stroke {
        &self.stroke
    }

    /// The task workspace of the wrist centre.
    ///
    /// ```
    /// assert_eq!(trimule::TriMule::default().workspace().radius, 600.0);
    /// ```
    #[must_use]
    pub fn workspace(&self) -> &TaskWorkspace {
        &self.workspace
    }

    /// The wrist centre `r_P` of a pose (Eqs. 4-6).
    ///
    /// # Errors
    /// [`KinematicsError::Singular`] where `v` is undefined.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::{Pose, TriMule};
    /// let pose = Pose::new(Vector3::new(0.0, 10.0, 1350.0), Vector3::z());
    /// let r_p = TriMule::default().wrist_centre(&pose)?;
    /// // Eq. 6 picks the v that brings P nearer to B4.
    /// assert!((r_p - Vector3::new(0.0, -110.0, 1000.0)).norm() < 1e-12);
    /// # Ok::<(), trimule::robot::KinematicsError>(())
    /// ```
    pub fn wrist_centre(&self, pose: &Pose) -> Result<Vector3<f64>, KinematicsError> {
        Ok(inverse::wrist_frame(&self.geometry, pose)?.r_p)
    }

    /// `mu` from the wrist-centre distance near a singularity, `d_w / sqrt(|r_P|^2 - d_v^2)`,
    /// the form Fig. 10 uses (at `eps = 0`, `|r_Q|^2 = |r_P|^2 - d_v^2`).
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// let mu = trimule::TriMule::default().mu_at_wrist_centre(&Vector3::new(0.0, 0.0, 1000.0));
    /// assert!((mu - 0.3525).abs() < 5e-5);
    /// ```
    #[must_use]
    pub fn mu_at_wrist_centre(&self, r_p: &Vector3<f64>) -> f64 {
        self.geometry.d_w / (r_p.norm_squared() - self.geometry.d_v.powi(2)).sqrt()
    }
}

impl Robot for TriMule {
    type Passive = PassiveLimb;

    fn inverse(&self, pose: &Pose) -> Result<Solution<PassiveLimb>, KinematicsError> {
        inverse::inverse(&self.geometry, pose)
    }

    fn forward(
        &self,
        joints: &Joints,
        seed: &PassiveLimb,
    ) -> Result<ForwardSolution<PassiveLimb>, KinematicsError> {
        forward::forward(&self.geometry, &self.forward_settings, joints, seed)
    }

    /// The wrist centre at the centre of the task workspace, `r_P = (0, -d, H + h/2)`, with the
    /// platform square to the passive limb (`theta2 = 0`): Eqs. 8-9 at that point.
    fn home(&self) -> PassiveLimb {
        let c = self.workspace.centre();
        PassiveLimb { theta1: (-c.y).atan2(c.z), theta2: 0.0, q4: c.norm() - self.geometry.e }
    }

    fn next_seed(&self, before: &PassiveLimb, last: &PassiveLimb) -> PassiveLimb {
        PassiveLimb {
            theta1: 2.0 * last.theta1 - before.theta1,
            theta2: 2.0 * last.theta2 - before.theta2,
            q4: 2.0 * last.q4 - before.q4,
        }
    }

    fn singular_axis(&self, pose: &Pose) -> Result<Unit<Vector3<f64>>, KinematicsError> {
        let r_q = inverse::r_q(&self.geometry, pose);
        Unit::try_new(r_q, 1e-9).ok_or_else(|| KinematicsError::Unreachable {
            reason: "Q coincides with B4, the singular axis is undefined".into(),
        })
    }

    fn mu(&self, pose: &Pose) -> f64 {
        self.geometry.d_w / inverse::r_q(&self.geometry, pose).norm()
    }

    /// `n = r_Q / |r_Q|` with `r_Q = r_C - d_w w` (Eq. 22), so `|n'| <= |r_Q'| / |r_Q|` with
    /// `|r_Q'| <= tip_rate + d_w axis_rate`, and `|r_Q|` is at least the mean of its values at
    /// the ends less half of `|r_Q'| du`.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::{Pose, Robot, TriMule};
    /// let robot = TriMule::default();
    /// let pose = Pose::new(Vector3::new(0.0, 0.0, 1350.0), Vector3::z());
    /// // Q 1000 mm from B4: the tip alone turns n by at most 10/1000 rad per unit.
    /// let rate = robot.singular_axis_rate(&pose, &pose, 0.0, 10.0, 0.0).unwrap();
    /// assert!((rate - 0.01).abs() < 1e-15);
    /// ```
    fn singular_axis_rate(
        &self,
        from: &Pose,
        to: &Pose,
        du: f64,
        tip_rate: f64,
        axis_rate: f64,
    ) -> Option<f64> {
        let q_rate = tip_rate + self.geometry.d_w * axis_rate;
        let (a, b) = (inverse::r_q(&self.geometry, from), inverse::r_q(&self.geometry, to));
        let nearest = 0.5 * (a.norm() + b.norm() - q_rate * du);
        (nearest > 0.0 && q_rate.is_finite()).then(|| q_rate / nearest)
    }

    fn machine(&self) -> &MachineSpec {
        &self.machine
    }

    fn limits(&self) -> &JointLimits {
        &self.limits
    }

    /// The legs, the passive limb, the wrist, `eps` and `mu`: `q1, q2, q3, q4, theta1,
    /// theta2, theta4, theta5, eps, mu` ([`InverseBatch::columns`]).
    fn inverse_columns(&self) -> Vec<&'static str> {
        InverseBatch::COLUMNS.to_vec()
    }

    /// [`TriMule::inverse_batch_parallel`] into the columns, each chunk's stroke checked as it
    /// is solved.
    fn inverse_batch_columns(
        &self,
        poses: PoseSlices<'_>,
        out: &mut Vec<Vec<f64>>,
    ) -> Result<(), BatchError> {
        out.resize_with(InverseBatch::COLUMNS.len(), Vec::new);
        out.truncate(InverseBatch::COLUMNS.len());
        let columns: &mut [Vec<f64>; 10] =
            out.as_mut_slice().try_into().expect("ten columns, as just sized");
        batch::solve_into(self, poses, columns.each_mut(), true)
    }

    /// [`TriMule::inverse_batch_columns`] reading the rows chunk by chunk, as they lie, and
    /// writing `out` in place.
    fn inverse_rows_into(
        &self,
        poses: PoseRows<'_>,
        out: &mut [&mut [f64]],
    ) -> Result<(), BatchError> {
        batch::solve_rows_within_stroke(self, poses, out)
    }

    fn passive_columns(&self) -> &'static [&'static str] {
        &["theta1", "theta2", "q4"]
    }

    fn push_passive(&self, passive: &PassiveLimb, columns: &mut [Vec<f64>]) {
        for (column, v) in columns.iter_mut().zip([passive.theta1, passive.theta2, passive.q4]) {
            column.push(v);
        }
    }

    /// The base triangle of the legs' joints `b_i`, the three legs to the platform's `A_i`,
    /// the platform, the passive limb from B4 to the wrist centre P, and the wrist from P by
    /// Q to the tip (Eqs. 2, 4 and 13-14).
    fn figure(&self, pose: &Pose, passive: &PassiveLimb) -> Vec<Vec<Vector3<f64>>> {
        let g = &self.geometry;
        let (s1, c1) = passive.theta1.sin_cos();
        let (s2, c2) = passive.theta2.sin_cos();
        let limb = LimbFrame::new(s1, c1, s2, c2);
        let a4 = passive.q4 * limb.s34;
        let base = [
            Vector3::new(0.0, -g.b_y, 0.0),
            Vector3::new(g.b_x, 0.0, 0.0),
            Vector3::new(-g.b_x, 0.0, 0.0),
        ];
        let platform = [a4 - g.a_y * limb.s24, a4 + g.a_x * limb.x34, a4 - g.a_x * limb.x34];
        let r_p = (passive.q4 + g.e) * limb.s34;
        let mut figure = vec![vec![base[0], base[1], base[2], base[0]]];
        figure.extend(base.iter().zip(&platform).map(|(b, a)| vec![*b, *a]));
        figure.push(vec![platform[0], platform[1], platform[2], platform[0]]);
        figure.push(vec![Vector3::zeros(), r_p]);
        figure.push(vec![r_p, inverse::r_q(g, pose), pose.tip()]);
        figure
    }

    fn check_workspace(&self, pose: &Pose) -> Result<(), KinematicsError> {
        let r_p = self.wrist_centre(pose)?;
        if self.workspace.contains(&r_p) {
            Ok(())
        } else {
            Err(KinematicsError::OutsideWorkspace { x: r_p.x, y: r_p.y, z: r_p.z })
        }
    }

    /// The workspace centre `(0, -d, H + h/2)` moved by `d_w` along z0: with the tool along
    /// z0, the tip is `d_w` beyond Q, and Q is `d_v` from P.
    fn placement_target(&self) -> Vector3<f64> {
        self.workspace.centre() + Vector3::new(0.0, 0.0, self.geometry.d_w)
    }

    fn check_stroke(&self, joints: &Joints) -> Result<(), KinematicsError> {
        for (i, &q) in joints.linear().iter().enumerate() {
            if !(self.stroke.leg_min..=self.stroke.leg_max).contains(&q) {
                return Err(KinematicsError::StrokeExceeded {
                    leg: i + 1,
                    length_mm: q,
                    min_mm: self.stroke.leg_min,
                    max_mm: self.stroke.leg_max,
                });
            }
        }
        Ok(())
    }
}

/// The TriMule's joints: the legs U V W within their stroke, the C axis (unwrapped) within
/// 100 turns either way and the A axis within half a turn either way (the configuration gives
/// no wrist range).
fn machine_spec(stroke: &Stroke) -> MachineSpec {
    let legs = (stroke.leg_min, stroke.leg_max);
    let joint =
        |name, letter, label, symbol, range| JointSpec { name, letter, label, symbol, range };
    let c = (-36_000f64.to_radians(), 36_000f64.to_radians());
    let a = (-180f64.to_radians(), 180f64.to_radians());
    MachineSpec {
        kind: "trimule",
        name: "TriMule",
        joints: [
            joint("q1", "U", "leg U", "q1", legs),
            joint("q2", "V", "leg V", "q2", legs),
            joint("q3", "W", "leg W", "q3", legs),
            joint("theta4", "C", "C axis", "θ4", c),
            joint("theta5", "A", "A axis", "θ5", a),
        ],
    }
}

/// The body frame {R_{3,4}} of the passive limb, Eq. 2: columns `s_{2,4} x s_{3,4}`,
/// `s_{2,4}`, `s_{3,4}`, from the sines and cosines of `theta1` and `theta2`.
#[derive(Debug, Clone, Copy)]
struct LimbFrame {
    x34: Vector3<f64>,
    s24: Vector3<f64>,
    s34: Vector3<f64>,
}

impl LimbFrame {
    fn new(s1: f64, c1: f64, s2: f64, c2: f64) -> Self {
        Self {
            x34: Vector3::new(c2, s1 * s2, -c1 * s2),
            s24: Vector3::new(0.0, c1, s1),
            s34: Vector3::new(s2, -s1 * c2, c1 * c2),
        }
    }

    /// The actuated leg vectors `q_{3,i} s_{3,i} = r_P - b_i - e s_{3,4} + a_i` (Eqs. 13-14),
    /// with `r_P - e s_{3,4} = q4 s_{3,4}`.
    fn leg_vectors(&self, g: &Geometry, q4: f64) -> [Vector3<f64>; 3] {
        let r_a4 = q4 * self.s34;
        [
            r_a4 - g.a_y * self.s24 + Vector3::new(0.0, g.b_y, 0.0),
            r_a4 + g.a_x * self.x34 - Vector3::new(g.b_x, 0.0, 0.0),
            r_a4 - g.a_x * self.x34 + Vector3::new(g.b_x, 0.0, 0.0),
        ]
    }
}
