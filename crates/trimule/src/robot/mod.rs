//! The machine: what the path and motion layers need of a five-axis machine, a hybrid robot
//! with an A/C wrist or a mill with a tilting rotary table (the [`Robot`] trait, poses, joints and their limits, the singular axis's floating frame,
//! the part's placement), the configurations by kind and [`Machine`], the machine of any kind;
//! under [`trimule`] the TriMule, under [`table`] the five-axis mills with a tilting table.
//!
//! Uses [`crate::math`] only; every layer above may use it.

mod batch;
mod config;
mod error;
mod floating_frame;
mod joints;
mod machine;
mod pose;
mod singular_sweep;
pub mod table;
pub mod trimule;
mod workpiece;

pub use batch::{
    BatchError, PoseRows, PoseSlices, forward_columns, forward_table, inverse_rows, inverse_table,
};
pub use config::{ConfigError, WorkpieceConfig};
pub use error::KinematicsError;
pub use floating_frame::{cone_angle, floating_frame, precession_nutation};
pub use joints::{Joint, JointLimits, JointSpec, Joints, MachineSpec};
pub use machine::{MACHINE_KINDS, Machine, MachineConfig, MachinePassive};
pub use pose::Pose;
pub use singular_sweep::{NutationSample, SingularNeighbourhood};
pub use workpiece::WorkpieceFrame;

use nalgebra::{Unit, Vector3};

/// The result of inverse kinematics: the actuated joints plus what a robot needs beyond
/// them (the passive limb, for the TriMule) and the singularity measures of the pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution<P> {
    /// The five actuated joints.
    pub joints: Joints,
    /// The passive joints that go with them; they seed the next forward kinematics.
    pub passive: P,
    /// `eps = arccos(w . n)`, the angle between the tool axis and the singular axis, rad (Eq. 29).
    pub eps: f64,
    /// `mu = d_w / |r_Q|`, how far the singular axis turns per unit turn of the tool axis (Eq. 25).
    pub mu: f64,
}

impl<P> Solution<P> {
    /// The same solution with its passive joints mapped by `f`: a machine of some kind
    /// handing on its robot's solution.
    ///
    /// ```
    /// use trimule::robot::{Joints, Solution};
    /// let s = Solution { joints: Joints::default(), passive: 1, eps: 0.1, mu: 0.3 };
    /// assert_eq!(s.map_passive(|p| p * 2).passive, 2);
    /// ```
    pub fn map_passive<Q>(self, f: impl FnOnce(P) -> Q) -> Solution<Q> {
        Solution { joints: self.joints, passive: f(self.passive), eps: self.eps, mu: self.mu }
    }
}

/// The result of forward kinematics, with its convergence record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForwardSolution<P> {
    /// The tool pose.
    pub pose: Pose,
    /// The passive joints found.
    pub passive: P,
    /// Newton iterations taken (0 when the seed already satisfied the tolerance).
    pub iterations: usize,
    /// The largest leg-length residual at the solution, mm.
    pub residual_mm: f64,
}

impl<P> ForwardSolution<P> {
    /// The same solution with its passive joints mapped by `f` ([`Solution::map_passive`]).
    pub fn map_passive<Q>(self, f: impl FnOnce(P) -> Q) -> ForwardSolution<Q> {
        ForwardSolution {
            pose: self.pose,
            passive: f(self.passive),
            iterations: self.iterations,
            residual_mm: self.residual_mm,
        }
    }
}

/// A hybrid robot with an A/C wrist: what the tool path and motion code need of it.
///
/// The TriMule ([`trimule::TriMule`]) is the first implementation. Another mechanism (a
/// Tricept-like one, say) only has to provide these methods; nothing in the path or motion
/// code looks beyond them.
pub trait Robot {
    /// Passive joint state: the output of inverse kinematics that seeds forward kinematics
    /// (plain data, handed between the threads that plan a program).
    type Passive: Copy + std::fmt::Debug + PartialEq + Send + Sync;

    /// Inverse kinematics: pose to joints.
    ///
    /// # Errors
    /// A singular, unreachable or non-finite pose. The stroke is not checked here; see
    /// [`Robot::check_stroke`].
    fn inverse(&self, pose: &Pose) -> Result<Solution<Self::Passive>, KinematicsError>;

    /// Forward kinematics: joints to pose, by iteration from `seed`.
    ///
    /// # Errors
    /// [`KinematicsError::NotConverged`] and non-finite joints. The stroke is not checked
    /// here; see [`Robot::forward_within_stroke`].
    fn forward(
        &self,
        joints: &Joints,
        seed: &Self::Passive,
    ) -> Result<ForwardSolution<Self::Passive>, KinematicsError>;

    /// A documented seed for forward kinematics when no previous configuration is known.
    fn home(&self) -> Self::Passive;

    /// A seed for forward kinematics at the next of evenly spaced instants, from the passive
    /// joints at the two before it (`before`, then `last`). By default `last`; a robot whose
    /// passive joints are coordinates extrapolates them linearly, which leaves the iteration
    /// an error of the second order in the spacing to remove instead of the first.
    ///
    /// ```
    /// use trimule::robot::trimule::PassiveLimb;
    /// use trimule::{Robot, TriMule};
    /// let robot = TriMule::default();
    /// let (a, b) = (PassiveLimb { theta1: 0.1, theta2: 0.0, q4: 900.0 }, PassiveLimb { theta1: 0.2, theta2: -0.1, q4: 901.0 });
    /// let next = robot.next_seed(&a, &b);
    /// assert!((next.theta1 - 0.3).abs() < 1e-15 && (next.theta2 + 0.2).abs() < 1e-15 && next.q4 == 902.0);
    /// ```
    fn next_seed(&self, before: &Self::Passive, last: &Self::Passive) -> Self::Passive {
        let _ = before;
        *last
    }

    /// The singular axis `n` of a pose (Eq. 22): singularity occurs when the tool axis
    /// coincides with it.
    ///
    /// # Errors
    /// A pose whose singular axis is undefined.
    fn singular_axis(&self, pose: &Pose) -> Result<Unit<Vector3<f64>>, KinematicsError>;

    /// `mu`, the ratio of the singular axis's rotation to the tool axis's (Eq. 25).
    fn mu(&self, pose: &Pose) -> f64;

    /// A bound on how fast the singular axis turns, `|dn/du|` in rad per unit of path
    /// parameter, anywhere on a motion from `from` to `to` that takes `du` of the parameter
    /// with the tip moving at most `tip_rate` mm and the tool axis turning at most `axis_rate`
    /// rad per unit of it. It makes the detection of singular domains between samples a
    /// guarantee (`eps` changes at most by the sum of the two axes' rates). `None` when no
    /// bound holds: the motion might pass a pose whose singular axis is undefined.
    fn singular_axis_rate(
        &self,
        from: &Pose,
        to: &Pose,
        du: f64,
        tip_rate: f64,
        axis_rate: f64,
    ) -> Option<f64>;

    /// What the machine and its joints are called, and where each joint may go: what the
    /// joint program, the controller's configuration and every table take their words from.
    fn machine(&self) -> &MachineSpec;

    /// The joint speed and acceleration limits.
    fn limits(&self) -> &JointLimits;

    /// Checks that the legs are within their stroke.
    ///
    /// # Errors
    /// [`KinematicsError::StrokeExceeded`] naming the first leg outside its stroke.
    fn check_stroke(&self, joints: &Joints) -> Result<(), KinematicsError>;

    /// Checks that the pose's wrist centre lies in the task workspace.
    ///
    /// # Errors
    /// [`KinematicsError::OutsideWorkspace`], or the reason the pose has no wrist centre.
    fn check_workspace(&self, pose: &Pose) -> Result<(), KinematicsError>;

    /// Where the tool tip sits at the centre of the task workspace with the tool along
    /// [`Robot::placement_axis`]: the target of an automatic placement of a part.
    fn placement_target(&self) -> Vector3<f64>;

    /// The tool axis (spindle to tip) an automatic placement turns the part's mean tool axis
    /// onto: +z0 by default (the TriMule's tool hanging along its z0).
    fn placement_axis(&self) -> Unit<Vector3<f64>> {
        Vector3::z_axis()
    }

    /// Inverse kinematics followed by the stroke check.
    ///
    /// # Errors
    /// Those of [`Robot::inverse`] and [`Robot::check_stroke`].
    fn inverse_within_stroke(
        &self,
        pose: &Pose,
    ) -> Result<Solution<Self::Passive>, KinematicsError> {
        let solution = self.inverse(pose)?;
        self.check_stroke(&solution.joints)?;
        Ok(solution)
    }

    /// The stroke check followed by forward kinematics: legs the robot cannot have are
    /// refused before any iteration, as [`Robot::inverse_within_stroke`] refuses poses.
    ///
    /// # Errors
    /// Those of [`Robot::check_stroke`] and [`Robot::forward`].
    fn forward_within_stroke(
        &self,
        joints: &Joints,
        seed: &Self::Passive,
    ) -> Result<ForwardSolution<Self::Passive>, KinematicsError> {
        self.check_stroke(joints)?;
        self.forward(joints, seed)
    }

    /// The names of the columns [`Robot::inverse_batch_columns`] fills, in order: by default the
    /// joints' ([`Robot::machine`]), then `eps` and `mu`.
    fn inverse_columns(&self) -> Vec<&'static str> {
        let mut names = self.machine().names().to_vec();
        names.extend(["eps", "mu"]);
        names
    }

    /// Inverse kinematics within the stroke of every pose of `poses` into `out`, one column
    /// per name of [`Robot::inverse_columns`], each as long as the poses: the table `trimule
    /// ik` writes. Every axis must have a squared length that is a normal finite number
    /// ([`inverse_table`] sees to that). By default one pose at a time with
    /// [`Robot::inverse_within_stroke`]; a robot with a faster batch provides its own.
    ///
    /// # Errors
    /// [`BatchError`] naming the first pose without inverse kinematics within the stroke.
    fn inverse_batch_columns(
        &self,
        poses: PoseSlices<'_>,
        out: &mut Vec<Vec<f64>>,
    ) -> Result<(), BatchError> {
        batch::inverse_pose_by_pose(self, poses, out)
    }

    /// [`Robot::inverse_batch_columns`] of poses in rows, into `out`: one slice per name of
    /// [`Robot::inverse_columns`], each as long as the poses ([`inverse_rows`] sees to that),
    /// every element written. The same bits as [`Robot::inverse_batch_columns`] on the rows'
    /// columns. By default it splits the rows into columns and copies the results; a robot
    /// with a batch of its own reads the rows as they lie and writes `out` in place.
    ///
    /// # Errors
    /// [`BatchError`] naming the first pose without inverse kinematics within the stroke.
    fn inverse_rows_into(
        &self,
        poses: PoseRows<'_>,
        out: &mut [&mut [f64]],
    ) -> Result<(), BatchError> {
        batch::inverse_rows_by_columns(self, poses, out)
    }

    /// A stick figure of the machine at a pose reached with `passive`, in {R0}, mm: polylines
    /// of its bodies, the tool last (from the spindle to the tip). By default the tool alone,
    /// 100 mm of it; the TriMule draws its base, legs, platform, passive limb and wrist.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::{Pose, Robot, TriMule};
    /// let robot = TriMule::default();
    /// let pose = Pose::new(Vector3::new(0.0, -200.0, 1500.0), Vector3::new(0.1, 0.2, 1.0));
    /// let ik = robot.inverse(&pose)?;
    /// let figure = robot.figure(&pose, &ik.passive);
    /// let tool = figure.last().unwrap();
    /// assert!((tool.last().unwrap() - pose.tip()).norm() < 1e-9);
    /// # Ok::<(), trimule::robot::KinematicsError>(())
    /// ```
    fn figure(&self, pose: &Pose, passive: &Self::Passive) -> Vec<Vec<Vector3<f64>>> {
        let _ = passive;
        vec![vec![pose.tip() - 100.0 * pose.axis().into_inner(), pose.tip()]]
    }

    /// The names of the passive joints' values [`Robot::push_passive`] gives: none by
    /// default.
    fn passive_columns(&self) -> &'static [&'static str] {
        &[]
    }

    /// Appends the values of `passive`, one to each column of [`Robot::passive_columns`].
    fn push_passive(&self, passive: &Self::Passive, columns: &mut [Vec<f64>]) {
        let _ = (passive, columns);
    }
}
