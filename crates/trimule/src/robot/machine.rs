//! The machines trimule knows, by kind: the one place where a configuration file's `kind`
//! becomes the machine it names. A new kind is its folder beside `trimule/` and one arm in
//! each match of this file.

use nalgebra::{Unit, Vector3};

use crate::robot::config::{ConfigError, WorkpieceConfig};
use crate::robot::table::{
    DEFAULT_TABLE_AC_TOML, DEFAULT_TABLE_BC_TOML, TableConfig, TableMachine,
};
use crate::robot::trimule::{DEFAULT_ROBOT_TOML, PassiveLimb, TriMule, TriMuleConfig};
use crate::robot::{
    BatchError, ForwardSolution, JointLimits, Joints, KinematicsError, MachineSpec, Pose, PoseRows,
    PoseSlices, Robot, Solution,
};

/// A machine's configuration, of any kind: what a TOML file given to `--robot` holds. Its
/// `kind` key says which (`trimule` when absent).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum MachineConfig {
    /// `kind = "trimule"`: the TriMule hybrid robot.
    TriMule(TriMuleConfig),
    /// `kind = "table-ac"` or `"table-bc"`: a five-axis mill with a tilting rotary table.
    Table(TableConfig),
}

impl Default for MachineConfig {
    /// The paper's TriMule.
    fn default() -> Self {
        Self::TriMule(TriMuleConfig::default())
    }
}

/// The kinds there are, as a configuration's `kind` names them.
pub const MACHINE_KINDS: &str = "trimule, table-ac, table-bc";

/// Just the `kind` of a configuration, every other key left to the kind's own reading.
#[derive(serde::Deserialize)]
struct KindOnly {
    kind: Option<toml::Value>,
}

impl MachineConfig {
    /// Parses and validates a configuration of the kind its `kind` key names.
    ///
    /// # Errors
    /// [`ConfigError::UnknownKind`], and the kind's own errors: [`ConfigError::Toml`] for
    /// syntax errors and unknown or missing keys (with the line and column),
    /// [`ConfigError::OutOfRange`] for a value out of its range (naming the key).
    ///
    /// ```
    /// use trimule::robot::MachineConfig;
    /// let config = MachineConfig::from_toml_str(MachineConfig::default_toml("trimule")?)?;
    /// assert_eq!(config, MachineConfig::default());
    /// let err = MachineConfig::from_toml_str("kind = \"lathe\"\n").unwrap_err();
    /// assert!(err.to_string().contains("lathe"));
    /// # Ok::<(), trimule::robot::ConfigError>(())
    /// ```
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        let probe: KindOnly = toml::from_str(text).map_err(|e| ConfigError::Toml(e.to_string()))?;
        match probe.kind {
            None => TriMuleConfig::from_toml_str(text).map(Self::TriMule),
            Some(toml::Value::String(kind)) => match kind.as_str() {
                "trimule" => TriMuleConfig::from_toml_str(text).map(Self::TriMule),
                "table-ac" | "table-bc" => TableConfig::from_toml_str(text).map(Self::Table),
                _ => Err(ConfigError::UnknownKind { kind, known: MACHINE_KINDS }),
            },
            Some(other) => {
                Err(ConfigError::UnknownKind { kind: other.to_string(), known: MACHINE_KINDS })
            }
        }
    }

    /// The annotated configuration file of a kind's default machine, to edit.
    ///
    /// # Errors
    /// [`ConfigError::UnknownKind`].
    ///
    /// ```
    /// let text = trimule::robot::MachineConfig::default_toml("trimule")?;
    /// assert!(text.contains("kind = \"trimule\""));
    /// # Ok::<(), trimule::robot::ConfigError>(())
    /// ```
    pub fn default_toml(kind: &str) -> Result<&'static str, ConfigError> {
        match kind {
            "trimule" => Ok(DEFAULT_ROBOT_TOML),
            "table-ac" => Ok(DEFAULT_TABLE_AC_TOML),
            "table-bc" => Ok(DEFAULT_TABLE_BC_TOML),
            _ => Err(ConfigError::UnknownKind { kind: kind.to_owned(), known: MACHINE_KINDS }),
        }
    }

    /// The configuration as TOML, without comments, its `kind` first.
    ///
    /// ```
    /// use trimule::robot::MachineConfig;
    /// let text = MachineConfig::default().to_toml_string();
    /// assert!(text.starts_with("kind = \"trimule\"\n"));
    /// assert_eq!(MachineConfig::from_toml_str(&text)?, MachineConfig::default());
    /// # Ok::<(), trimule::robot::ConfigError>(())
    /// ```
    #[must_use]
    pub fn to_toml_string(&self) -> String {
        match self {
            Self::TriMule(c) => c.to_toml_string(),
            Self::Table(c) => c.to_toml_string(),
        }
    }

    /// The configuration as a JSON object, keyed as its TOML file is (`kind`, then each
    /// table): what a front end hands over as a dictionary.
    ///
    /// ```
    /// let json = trimule::robot::MachineConfig::default().to_json();
    /// assert_eq!(json["kind"], "trimule");
    /// assert!(json.as_object().unwrap().len() > 3);
    /// ```
    #[must_use]
    pub fn to_json(&self) -> serde_json::Value {
        match self {
            Self::TriMule(c) => serde_json::to_value(c),
            Self::Table(c) => serde_json::to_value(c),
        }
        .expect("a machine configuration always serialises")
    }

    /// Where the part sits, when the configuration says so (its `[workpiece]`).
    ///
    /// ```
    /// assert_eq!(trimule::robot::MachineConfig::default().workpiece(), None);
    /// ```
    #[must_use]
    pub fn workpiece(&self) -> Option<&WorkpieceConfig> {
        match self {
            Self::TriMule(c) => c.workpiece.as_ref(),
            Self::Table(c) => c.workpiece.as_ref(),
        }
    }
}

/// A machine of any kind trimule knows, built from its configuration: what a front end
/// holds. It is a [`Robot`], so every job runs on it.
///
/// ```
/// use nalgebra::Vector3;
/// use trimule::{Machine, Pose, Robot};
/// let machine = Machine::default();
/// let pose = Pose::new(Vector3::new(10.0, -200.0, 1500.0), Vector3::new(0.1, 0.2, 1.0));
/// let ik = machine.inverse(&pose)?;
/// let fk = machine.forward(&ik.joints, &machine.home())?;
/// assert!((fk.pose.tip() - pose.tip()).norm() < 1e-9);
/// assert_eq!(machine.machine().kind, "trimule");
/// # Ok::<(), trimule::robot::KinematicsError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Machine {
    config: MachineConfig,
    kind: Kind,
}

/// The machine itself, by kind.
#[derive(Debug, Clone, PartialEq)]
enum Kind {
    TriMule(TriMule),
    Table(TableMachine),
}

/// The passive joints of a [`Machine`], by its kind.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum MachinePassive {
    /// The TriMule's passive limb.
    TriMule(PassiveLimb),
    /// A table machine has none.
    None,
}

impl Default for Machine {
    /// The paper's TriMule.
    fn default() -> Self {
        Self::new(MachineConfig::default())
    }
}

impl Machine {
    /// The machine a validated configuration describes.
    ///
    /// ```
    /// use trimule::Robot;
    /// use trimule::robot::{Machine, MachineConfig};
    /// assert_eq!(Machine::new(MachineConfig::default()).machine().name, "TriMule");
    /// ```
    #[must_use]
    pub fn new(config: MachineConfig) -> Self {
        let kind = match &config {
            MachineConfig::TriMule(c) => Kind::TriMule(TriMule::from_config(c)),
            MachineConfig::Table(c) => Kind::Table(TableMachine::from_config(c)),
        };
        Self { config, kind }
    }

    /// The machine of a configuration file's text ([`MachineConfig::from_toml_str`]).
    ///
    /// # Errors
    /// As [`MachineConfig::from_toml_str`].
    pub fn from_toml_str(text: &str) -> Result<Self, ConfigError> {
        MachineConfig::from_toml_str(text).map(Self::new)
    }

    /// Its configuration.
    #[must_use]
    pub fn config(&self) -> &MachineConfig {
        &self.config
    }

    /// The TriMule, when the machine is one: what its own figures (the paper's Fig. 10)
    /// need.
    ///
    /// ```
    /// assert!(trimule::Machine::default().trimule().is_some());
    /// ```
    #[must_use]
    pub fn trimule(&self) -> Option<&TriMule> {
        match &self.kind {
            Kind::TriMule(r) => Some(r),
            Kind::Table(_) => None,
        }
    }
}

impl From<PassiveLimb> for MachinePassive {
    fn from(p: PassiveLimb) -> Self {
        Self::TriMule(p)
    }
}

impl From<()> for MachinePassive {
    fn from((): ()) -> Self {
        Self::None
    }
}

/// Calls `$body` with `$robot` bound to the machine's own robot, whatever its kind.
macro_rules! on_kind {
    ($machine:expr, $robot:ident => $body:expr) => {
        match &$machine.kind {
            Kind::TriMule($robot) => $body,
            Kind::Table($robot) => $body,
        }
    };
}

impl Robot for Machine {
    type Passive = MachinePassive;

    fn inverse(&self, pose: &Pose) -> Result<Solution<MachinePassive>, KinematicsError> {
        on_kind!(self, r => r.inverse(pose).map(|s| s.map_passive(MachinePassive::from)))
    }

    fn forward(
        &self,
        joints: &Joints,
        seed: &MachinePassive,
    ) -> Result<ForwardSolution<MachinePassive>, KinematicsError> {
        match (&self.kind, seed) {
            (Kind::TriMule(r), MachinePassive::TriMule(p)) => {
                r.forward(joints, p).map(|s| s.map_passive(MachinePassive::from))
            }
            // A seed of another kind (none is made): from the robot's home.
            (Kind::TriMule(r), _) => {
                r.forward(joints, &r.home()).map(|s| s.map_passive(MachinePassive::from))
            }
            (Kind::Table(r), _) => {
                r.forward(joints, &()).map(|s| s.map_passive(MachinePassive::from))
            }
        }
    }

    fn home(&self) -> MachinePassive {
        match &self.kind {
            Kind::TriMule(r) => r.home().into(),
            Kind::Table(_) => MachinePassive::None,
        }
    }

    fn next_seed(&self, before: &MachinePassive, last: &MachinePassive) -> MachinePassive {
        match (&self.kind, before, last) {
            (Kind::TriMule(r), MachinePassive::TriMule(a), MachinePassive::TriMule(b)) => {
                r.next_seed(a, b).into()
            }
            _ => *last,
        }
    }

    fn singular_axis(&self, pose: &Pose) -> Result<Unit<Vector3<f64>>, KinematicsError> {
        on_kind!(self, r => r.singular_axis(pose))
    }

    fn mu(&self, pose: &Pose) -> f64 {
        on_kind!(self, r => r.mu(pose))
    }

    fn singular_axis_rate(
        &self,
        from: &Pose,
        to: &Pose,
        du: f64,
        tip_rate: f64,
        axis_rate: f64,
    ) -> Option<f64> {
        on_kind!(self, r => r.singular_axis_rate(from, to, du, tip_rate, axis_rate))
    }

    fn machine(&self) -> &MachineSpec {
        on_kind!(self, r => r.machine())
    }

    fn limits(&self) -> &JointLimits {
        on_kind!(self, r => r.limits())
    }

    fn check_stroke(&self, joints: &Joints) -> Result<(), KinematicsError> {
        on_kind!(self, r => r.check_stroke(joints))
    }

    fn check_workspace(&self, pose: &Pose) -> Result<(), KinematicsError> {
        on_kind!(self, r => r.check_workspace(pose))
    }

    fn placement_target(&self) -> Vector3<f64> {
        on_kind!(self, r => r.placement_target())
    }

    fn placement_axis(&self) -> Unit<Vector3<f64>> {
        on_kind!(self, r => r.placement_axis())
    }

    fn inverse_columns(&self) -> Vec<&'static str> {
        on_kind!(self, r => r.inverse_columns())
    }

    fn inverse_batch_columns(
        &self,
        poses: PoseSlices<'_>,
        out: &mut Vec<Vec<f64>>,
    ) -> Result<(), BatchError> {
        on_kind!(self, r => r.inverse_batch_columns(poses, out))
    }

    fn inverse_rows_into(
        &self,
        poses: PoseRows<'_>,
        out: &mut [&mut [f64]],
    ) -> Result<(), BatchError> {
        on_kind!(self, r => r.inverse_rows_into(poses, out))
    }

    fn passive_columns(&self) -> &'static [&'static str] {
        on_kind!(self, r => r.passive_columns())
    }

    fn figure(&self, pose: &Pose, passive: &MachinePassive) -> Vec<Vec<Vector3<f64>>> {
        match (&self.kind, passive) {
            (Kind::TriMule(r), MachinePassive::TriMule(p)) => r.figure(pose, p),
            (Kind::TriMule(r), _) => r.figure(pose, &r.home()),
            (Kind::Table(r), _) => r.figure(pose, &()),
        }
    }

    fn push_passive(&self, passive: &MachinePassive, columns: &mut [Vec<f64>]) {
        match (&self.kind, passive) {
            (Kind::TriMule(r), MachinePassive::TriMule(p)) => r.push_passive(p, columns),
            (Kind::TriMule(_) | Kind::Table(_), _) => {}
        }
    }
}
