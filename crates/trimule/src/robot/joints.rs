//! The five actuated joints (three legs, the C and A axes) and their speed and acceleration
//! limits.

use serde::{Deserialize, Serialize};

/// The five actuated joints of a hybrid robot with an A/C wrist: three telescopic legs
/// `q1..q3` (mm, the paper's `q_{3,i}`) and the wrist angles `theta4` (C) and `theta5` (A), rad.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Joints {
    /// Leg 1 length `q_{3,1}`, mm.
    pub q1: f64,
    /// Leg 2 length `q_{3,2}`, mm.
    pub q2: f64,
    /// Leg 3 length `q_{3,3}`, mm.
    pub q3: f64,
    /// C axis `theta4`, rad.
    pub theta4: f64,
    /// A axis `theta5`, rad.
    pub theta5: f64,
}

/// One of the five actuated joints, in the order of [`Joints::to_array`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Joint {
    /// Leg 1.
    Q1,
    /// Leg 2.
    Q2,
    /// Leg 3.
    Q3,
    /// C axis.
    Theta4,
    /// A axis.
    Theta5,
}

impl Joint {
    /// All joints in array order.
    pub const ALL: [Joint; 5] = [Joint::Q1, Joint::Q2, Joint::Q3, Joint::Theta4, Joint::Theta5];

    /// The joint's name as used in file headers and JSON keys.
    ///
    /// ```
    /// assert_eq!(trimule::robot::Joint::Theta4.name(), "theta4");
    /// ```
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Joint::Q1 => "q1",
            Joint::Q2 => "q2",
            Joint::Q3 => "q3",
            Joint::Theta4 => "theta4",
            Joint::Theta5 => "theta5",
        }
    }

    /// Index into [`Joints::to_array`].
    ///
    /// ```
    /// assert_eq!(trimule::robot::Joint::Q3.index(), 2);
    /// ```
    #[must_use]
    pub fn index(self) -> usize {
        self as usize
    }

    /// Whether the joint is a telescopic leg (mm) rather than a wrist axis (rad).
    ///
    /// ```
    /// assert!(trimule::robot::Joint::Q1.is_leg());
    /// assert!(!trimule::robot::Joint::Theta5.is_leg());
    /// ```
    #[must_use]
    pub fn is_leg(self) -> bool {
        matches!(self, Joint::Q1 | Joint::Q2 | Joint::Q3)
    }

    /// The unit of the joint's position: `mm` or `rad`.
    ///
    /// ```
    /// assert_eq!(trimule::robot::Joint::Q2.unit(), "mm");
    /// ```
    #[must_use]
    pub fn unit(self) -> &'static str {
        if self.is_leg() { "mm" } else { "rad" }
    }
}

impl std::fmt::Display for Joint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Joints {
    /// The joints as `[q1, q2, q3, theta4, theta5]`.
    ///
    /// ```
    /// let j = trimule::robot::Joints { q1: 1.0, q2: 2.0, q3: 3.0, theta4: 4.0, theta5: 5.0 };
    /// assert_eq!(j.to_array(), [1.0, 2.0, 3.0, 4.0, 5.0]);
    /// ```
    #[must_use]
    pub fn to_array(&self) -> [f64; 5] {
        [self.q1, self.q2, self.q3, self.theta4, self.theta5]
    }

    /// The inverse of [`Joints::to_array`].
    ///
    /// ```
    /// let j = trimule::robot::Joints::from_array([1.0, 2.0, 3.0, 4.0, 5.0]);
    /// assert_eq!(j.theta4, 4.0);
    /// ```
    #[must_use]
    pub fn from_array(a: [f64; 5]) -> Self {
        Self { q1: a[0], q2: a[1], q3: a[2], theta4: a[3], theta5: a[4] }
    }

    /// The joints a fraction `alpha` of the way from `self` to `other`, each linearly: what a
    /// controller commands between two samples or along a block.
    ///
    /// ```
    /// use trimule::robot::Joints;
    /// let (a, b) = (Joints::from_array([0.0; 5]), Joints::from_array([2.0, 4.0, 6.0, 8.0, 10.0]));
    /// assert_eq!(a.lerp(&b, 0.5).to_array(), [1.0, 2.0, 3.0, 4.0, 5.0]);
    /// ```
    #[must_use]
    pub fn lerp(&self, other: &Self, alpha: f64) -> Self {
        let (a, b) = (self.to_array(), other.to_array());
        Self::from_array(std::array::from_fn(|j| a[j] + alpha * (b[j] - a[j])))
    }

    /// One joint's value.
    ///
    /// ```
    /// use trimule::robot::{Joint, Joints};
    /// let j = Joints::from_array([1.0, 2.0, 3.0, 4.0, 5.0]);
    /// assert_eq!(j.get(Joint::Theta5), 5.0);
    /// ```
    #[must_use]
    pub fn get(&self, joint: Joint) -> f64 {
        self.to_array()[joint.index()]
    }

    /// The three leg lengths `[q1, q2, q3]`.
    ///
    /// ```
    /// let j = trimule::robot::Joints::from_array([1.0, 2.0, 3.0, 4.0, 5.0]);
    /// assert_eq!(j.legs(), [1.0, 2.0, 3.0]);
    /// ```
    #[must_use]
    pub fn legs(&self) -> [f64; 3] {
        [self.q1, self.q2, self.q3]
    }
}

/// Speed and acceleration limits of the five actuated joints (Section 4 for the TriMule).
/// Legs in mm/s and mm/s², wrist axes in rad/s and rad/s².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Speed limit per joint, in [`Joints::to_array`] order.
    pub speed: [f64; 5],
    /// Acceleration limit per joint, in [`Joints::to_array`] order.
    pub accel: [f64; 5],
}

impl JointLimits {
    /// The speed limit of one joint.
    ///
    /// ```
    /// use trimule::robot::{Joint, JointLimits};
    /// let l = JointLimits { speed: [250.0, 250.0, 250.0, 1.5, 1.3], accel: [2000.0, 2000.0, 2000.0, 9.5, 7.8] };
    /// assert_eq!(l.speed_of(Joint::Theta4), 1.5);
    /// ```
    #[must_use]
    pub fn speed_of(&self, joint: Joint) -> f64 {
        self.speed[joint.index()]
    }

    /// The acceleration limit of one joint.
    ///
    /// ```
    /// use trimule::robot::{Joint, JointLimits};
    /// let l = JointLimits { speed: [250.0, 250.0, 250.0, 1.5, 1.3], accel: [2000.0, 2000.0, 2000.0, 9.5, 7.8] };
    /// assert_eq!(l.accel_of(Joint::Theta5), 7.8);
    /// ```
    #[must_use]
    pub fn accel_of(&self, joint: Joint) -> f64 {
        self.accel[joint.index()]
    }
}
