//! Five-axis mills with a tilting rotary table, as LinuxCNC's `xyzac-trt-kins` and
//! `xyzbc-trt-kins` model them: A (about X) or B (about Y) carrying C, the spindle along Z.
//! The singular direction is C's axis, fixed in the table (the paper's `mu = 0`, its
//! reference \[8\]): where the tool axis comes near it, C must turn fast.
//!
//! Uses [`crate::robot`] (the generic model it implements) and [`crate::math`].

mod config;
mod kinematics;

pub use config::{
    DEFAULT_TABLE_AC_TOML, DEFAULT_TABLE_BC_TOML, GeometryConfig, LinearJointConfig,
    RotaryJointConfig, TableConfig, TableKind,
};
pub use kinematics::{TableGeometry, Tilt};

use nalgebra::{Rotation3, Unit, Vector3};

use crate::robot::{
    ForwardSolution, Joint, JointLimits, JointSpec, Joints, KinematicsError, MachineSpec, Pose,
    Robot, Solution, cone_angle,
};

/// A five-axis mill with a tilting rotary table.
///
/// The tilting joint keeps to one side of 0, the side where its range reaches farther: a
/// tool axis is reached by `(T, C)` and `(-T, C + pi)`, and keeping to one side is what keeps
/// a path's joints continuous away from the pole.
///
/// ```
/// use nalgebra::Vector3;
/// use trimule::{Pose, Robot};
/// use trimule::robot::table::{DEFAULT_TABLE_AC_TOML, TableConfig, TableMachine};
/// let mill = TableMachine::from_config(&TableConfig::from_toml_str(DEFAULT_TABLE_AC_TOML)?);
/// // The tool 20 degrees from the table's normal: A = 20 degrees.
/// let k = Vector3::new(0.0, 20f64.to_radians().sin(), 20f64.to_radians().cos());
/// let pose = Pose::from_cam(Vector3::new(10.0, 20.0, 30.0), k)?;
/// let ik = mill.inverse(&pose)?;
/// assert!((ik.joints[3].to_degrees() - 20.0).abs() < 1e-12 && ik.joints[4].abs() < 1e-12);
/// assert!((ik.eps - 20f64.to_radians()).abs() < 1e-12 && ik.mu == 0.0);
/// let fk = mill.forward(&ik.joints, &())?;
/// assert!((fk.pose.tip() - pose.tip()).norm() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TableMachine {
    kind: TableKind,
    geometry: TableGeometry,
    machine: MachineSpec,
    limits: JointLimits,
    /// The side of 0 the tilting joint keeps to: +1 or -1.
    side: f64,
}

impl TableMachine {
    /// The machine a validated configuration describes.
    #[must_use]
    pub fn from_config(config: &TableConfig) -> Self {
        let g = &config.geometry;
        let geometry = TableGeometry {
            rot_point: Vector3::new(g.x_rot_point_mm, g.y_rot_point_mm, g.z_rot_point_mm),
            offset: Vector3::new(
                g.x_offset_mm.unwrap_or(0.0),
                g.y_offset_mm.unwrap_or(0.0),
                g.z_offset_mm,
            ),
            tool_offset: g.tool_offset_mm,
        };
        let tilt = *config.tilt().expect("a validated configuration has its tilting joint");
        let linear = [&config.x, &config.y, &config.z];
        let rotary = [&tilt, &config.c];
        let limits = JointLimits {
            speed: std::array::from_fn(|j| match j {
                0..=2 => linear[j].max_velocity_mm_s,
                _ => rotary[j - 3].max_velocity_deg_s.to_radians(),
            }),
            accel: std::array::from_fn(|j| match j {
                0..=2 => linear[j].max_acceleration_mm_s2,
                _ => rotary[j - 3].max_acceleration_deg_s2.to_radians(),
            }),
            jerk: linear
                .iter()
                .map(|l| l.max_jerk_mm_s3)
                .chain(rotary.iter().map(|r| r.max_jerk_deg_s3.map(f64::to_radians)))
                .collect::<Option<Vec<f64>>>()
                .map(|v| std::array::from_fn(|j| v[j])),
        };
        let ranges: [(f64, f64); 5] = std::array::from_fn(|j| match j {
            0..=2 => (linear[j].min_mm, linear[j].max_mm),
            _ => (rotary[j - 3].min_deg.to_radians(), rotary[j - 3].max_deg.to_radians()),
        });
        let side = if tilt.max_deg >= -tilt.min_deg { 1.0 } else { -1.0 };
        Self {
            kind: config.kind,
            geometry,
            machine: machine_spec(config.kind, ranges),
            limits,
            side,
        }
    }

    /// The table's geometry.
    #[must_use]
    pub fn geometry(&self) -> &TableGeometry {
        &self.geometry
    }

    /// The tilting axis.
    #[must_use]
    pub fn tilt(&self) -> Tilt {
        self.kind.tilt()
    }
}

/// The joints' words: X Y Z, then A or B, then C.
fn machine_spec(kind: TableKind, ranges: [(f64, f64); 5]) -> MachineSpec {
    let joint =
        |name, letter, label, range| JointSpec { name, letter, label, symbol: letter, range };
    let (tilt, name) = match kind {
        TableKind::Ac => (joint("a", "A", "A axis", ranges[3]), "five-axis mill with an A/C table"),
        TableKind::Bc => (joint("b", "B", "B axis", ranges[3]), "five-axis mill with a B/C table"),
    };
    MachineSpec {
        kind: kind.name(),
        name,
        joints: [
            joint("x", "X", "X axis", ranges[0]),
            joint("y", "Y", "Y axis", ranges[1]),
            joint("z", "Z", "Z axis", ranges[2]),
            tilt,
            joint("c", "C", "C axis", ranges[4]),
        ],
    }
}

impl Robot for TableMachine {
    type Passive = ();

    /// The tilt and C from the CAM axis (tilt on the machine's side of 0, C in `(-pi, pi]`),
    /// then X Y Z from the tip ([`TableGeometry::linear_joints`]).
    fn inverse(&self, pose: &Pose) -> Result<Solution<()>, KinematicsError> {
        let k = -pose.axis().into_inner();
        let (t, c) = self
            .tilt()
            .angles(&k, self.side)
            .ok_or(KinematicsError::Singular { sin_eps: k.x.hypot(k.y) })?;
        let xyz = self.geometry.linear_joints(self.tilt(), &pose.tip(), t, c);
        let joints = Joints([xyz.x, xyz.y, xyz.z, t, c]);
        let eps = cone_angle(&pose.axis(), &self.singular_axis(pose)?);
        Ok(Solution { joints, passive: (), eps, mu: 0.0 })
    }

    /// In closed form: no iteration.
    fn forward(&self, joints: &Joints, (): &()) -> Result<ForwardSolution<()>, KinematicsError> {
        if !joints.0.iter().all(|v| v.is_finite()) {
            return Err(KinematicsError::NonFinite { what: "joints" });
        }
        let [x, y, z, t, c] = joints.0;
        let tip = self.geometry.tip(self.tilt(), &Vector3::new(x, y, z), t, c);
        let pose = Pose::try_new(tip, -self.tilt().tool_axis(t, c))?;
        Ok(ForwardSolution { pose, passive: (), iterations: 0, residual_mm: 0.0 })
    }

    fn home(&self) {}

    /// The machine seen from the part, in the table's frame (the path's {R0}, where the part
    /// stays put and the machine turns about it): the rotary table's rim and its C = 0 mark,
    /// which the part sits on; the tilting table under it, its axis and its two arms, turned
    /// about C's axis by C; the X, Y and Z carriage (the X and Y ways through the spindle's
    /// place over their ranges, the Z ram down to the spindle nose), turned by the tilt and C;
    /// and the tool, from the nose to the tip (a third of the table's radius long when the
    /// configured tool length is 0). The table's radius is a quarter of the smaller of X's and
    /// Y's travels.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::{Pose, Robot};
    /// use trimule::robot::table::{DEFAULT_TABLE_AC_TOML, TableConfig, TableMachine};
    /// let mill = TableMachine::from_config(&TableConfig::from_toml_str(DEFAULT_TABLE_AC_TOML)?);
    /// let at = |c: f64| {
    ///     let pose = mill.forward(&trimule::robot::Joints([10.0, 20.0, 30.0, 0.4, c]), &())?.pose;
    ///     Ok::<_, trimule::robot::KinematicsError>(mill.figure(&pose, &()))
    /// };
    /// let (a, b) = (at(0.0)?, at(1.0)?);
    /// assert_eq!(a.len(), 8);
    /// assert_eq!(a[0], b[0], "the rotary table carries the part: it stays");
    /// assert_ne!(a[2], b[2], "the tilting table turns about the part by C");
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    fn figure(&self, pose: &Pose, (): &()) -> Vec<Vec<Vector3<f64>>> {
        let Ok(solution) = self.inverse(pose) else {
            return vec![vec![pose.tip() - 100.0 * pose.axis().into_inner(), pose.tip()]];
        };
        let [x, y, z, t, c] = solution.joints.0;
        let g = &self.geometry;
        let range = |j: usize| self.machine.joints[j].range;
        let ((x_lo, x_hi), (y_lo, y_hi), (_, z_hi)) = (range(0), range(1), range(2));
        let radius = 0.25 * (x_hi - x_lo).min(y_hi - y_lo);
        // A point of the machine's frame, or of the tilting table's at the tilt 0, into the
        // table's frame; the spindle nose is at (X, Y, Z) in the machine's.
        let machine =
            |p: Vector3<f64>| g.tip(self.tilt(), &(p + Vector3::z() * g.tool_offset), t, c);
        let cradle = |p: Vector3<f64>| {
            Rotation3::from_axis_angle(&Vector3::z_axis(), -c) * (p - g.rot_point) + g.rot_point
        };
        let rim: Vec<Vector3<f64>> = (0..=24)
            .map(|k| {
                let angle = std::f64::consts::TAU * f64::from(k) / 24.0;
                g.rot_point + radius * Vector3::new(angle.cos(), angle.sin(), 0.0)
            })
            .collect();
        let mark = vec![g.rot_point, g.rot_point + radius * Vector3::x()];
        // The tilting table at the tilt 0, in the table's frame: its axis through the pivot
        // and its arms down to a floor under the rotary table.
        let along = match self.tilt() {
            Tilt::A => Vector3::x(),
            Tilt::B => Vector3::y(),
        };
        let pivot = g.rot_point + g.offset;
        let floor = (g.rot_point.z - 0.2 * radius).min(pivot.z) - pivot.z;
        let end = |side: f64| pivot + side * 1.3 * radius * along;
        let tilting = [
            end(-1.0),
            end(-1.0) + floor * Vector3::z(),
            end(1.0) + floor * Vector3::z(),
            end(1.0),
        ]
        .map(cradle)
        .to_vec();
        let axis = vec![cradle(end(-1.6)), cradle(end(1.6))];
        let top = z_hi + radius;
        let ways = [
            vec![Vector3::new(x_lo, y, top), Vector3::new(x_hi, y, top)],
            vec![Vector3::new(x, y_lo, top), Vector3::new(x, y_hi, top)],
        ];
        let length = if g.tool_offset > 0.0 { g.tool_offset } else { radius / 3.0 };
        let nose = Vector3::new(x, y, z - g.tool_offset + length);
        let ram = vec![Vector3::new(x, y, top), nose];
        let mut figure = vec![rim, mark, tilting, axis];
        figure.extend(ways.into_iter().chain([ram]).map(|l| l.into_iter().map(machine).collect()));
        figure.push(vec![machine(nose), pose.tip()]);
        figure
    }

    /// C's axis, fixed in the table: the tool axis (spindle to tip) along it points down.
    fn singular_axis(&self, _pose: &Pose) -> Result<Unit<Vector3<f64>>, KinematicsError> {
        Ok(-Vector3::z_axis())
    }

    fn mu(&self, _pose: &Pose) -> f64 {
        0.0
    }

    /// The singular axis does not turn.
    fn singular_axis_rate(&self, _: &Pose, _: &Pose, _: f64, _: f64, _: f64) -> Option<f64> {
        Some(0.0)
    }

    fn machine(&self) -> &MachineSpec {
        &self.machine
    }

    fn limits(&self) -> &JointLimits {
        &self.limits
    }

    /// Every joint within its range (its INI's `MIN_LIMIT` and `MAX_LIMIT`).
    fn check_stroke(&self, joints: &Joints) -> Result<(), KinematicsError> {
        for joint in Joint::ALL {
            let spec = self.machine.joint(joint);
            let (min, max) = spec.range;
            let value = joints.get(joint);
            if !(min..=max).contains(&value) {
                let shown = |v: f64| if joint.is_linear() { v } else { v.to_degrees() };
                return Err(KinematicsError::OutsideRange {
                    joint: spec.label,
                    value: shown(value),
                    min: shown(min),
                    max: shown(max),
                    unit: if joint.is_linear() { "mm" } else { "degrees" },
                });
            }
        }
        Ok(())
    }

    /// The reach is the joints' ranges ([`Robot::check_stroke`]): nothing else to check.
    fn check_workspace(&self, _pose: &Pose) -> Result<(), KinematicsError> {
        Ok(())
    }

    /// The C axis's centre of rotation: a part is centred on the table.
    fn placement_target(&self) -> Vector3<f64> {
        self.geometry.rot_point
    }

    /// Straight down along the machine's Z: the spindle's axis.
    fn placement_axis(&self) -> Unit<Vector3<f64>> {
        -Vector3::z_axis()
    }
}
