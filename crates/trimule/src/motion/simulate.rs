//! The machining-error simulation (Fig. 9): joints interpolated at 1 ms, forward kinematics,
//! distance to the programmed path.

use nalgebra::{Unit, Vector3};

use crate::motion::{ArcLength, MotionError, Trajectory, TrajectorySample};
use crate::path::ToolPath;
use crate::robot::{Joints, Pose, Robot, cone_angle};
use crate::spline::BSpline;

/// The deviation of the simulated tool from the programmed path at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deviation {
    /// Time, s.
    pub t: f64,
    /// Distance from the simulated tool tip to the nearest point of the programmed path
    /// ([`ToolPath::programmed`]), mm.
    pub tip_mm: f64,
    /// Angle between the simulated tool axis and the commanded one, the path's axis at the
    /// tip spline's point nearest the tip (a corrected path's axis, where it was corrected), rad.
    pub axis_rad: f64,
    /// Angle between the simulated tool axis and the programmed axis at the programmed path's
    /// point nearest the tip: a correction's change of the axis included, rad.
    pub programmed_axis_rad: f64,
    /// The parameter of the tip spline's point nearest the tip.
    pub u: f64,
    /// The simulated tool tip, mm.
    pub tip: Vector3<f64>,
}

/// The machining-error simulation of Section 4: what the tool does between the controller's
/// samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// Simulation period, s.
    pub period: f64,
    /// The deviation at every simulated instant.
    pub deviations: Vec<Deviation>,
    /// The most Newton iterations any forward kinematics took.
    pub max_fk_iterations: usize,
}

impl Simulation {
    /// The instant of largest tip deviation.
    ///
    /// ```
    /// # use trimule::{PaperCase, TriMule};
    /// # use trimule::motion::{ArcLength, Trapezoid, joint_trajectory, simulate_machining};
    /// # let robot = TriMule::default();
    /// # let path = PaperCase::default().tool_path()?;
    /// # let arc = ArcLength::new(path.tip_spline())?;
    /// # let profile = Trapezoid::try_new(arc.length(), 20.0, 200.0)?;
    /// # let trajectory = joint_trajectory(&robot, &path, &arc, &profile, 0.01)?;
    /// let sim = simulate_machining(&robot, &path, &arc, &trajectory, 0.001)?;
    /// assert!(sim.max_tip_deviation().tip_mm > 10.0); // the uncorrected path's singular jump
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn max_tip_deviation(&self) -> Deviation {
        *self
            .deviations
            .iter()
            .max_by(|a, b| a.tip_mm.total_cmp(&b.tip_mm))
            .expect("a simulation has at least one instant")
    }

    /// The largest tool-axis deviation from the commanded axis, rad.
    ///
    /// ```
    /// # use trimule::{PaperCase, TriMule};
    /// # use trimule::motion::{ArcLength, Trapezoid, joint_trajectory, simulate_machining};
    /// # let robot = TriMule::default();
    /// # let path = PaperCase::default().tool_path()?;
    /// # let arc = ArcLength::new(path.tip_spline())?;
    /// # let profile = Trapezoid::try_new(arc.length(), 20.0, 200.0)?;
    /// # let trajectory = joint_trajectory(&robot, &path, &arc, &profile, 0.01)?;
    /// let sim = simulate_machining(&robot, &path, &arc, &trajectory, 0.001)?;
    /// assert!(sim.max_axis_deviation() > 0.0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn max_axis_deviation(&self) -> f64 {
        self.deviations.iter().map(|d| d.axis_rad).fold(0.0, f64::max)
    }

    /// The largest tool-axis deviation from the programmed axis, rad: the correction's change
    /// of the axis and the motion's error together.
    ///
    /// ```
    /// # use trimule::{PaperCase, TriMule};
    /// # use trimule::motion::{ArcLength, Trapezoid, joint_trajectory, simulate_machining};
    /// # use trimule::path::{CorrectionSettings, correct_path};
    /// # let robot = TriMule::default();
    /// let path = correct_path(&robot, &PaperCase::default().tool_path()?, &CorrectionSettings::default())?.path;
    /// # let arc = ArcLength::new(path.tip_spline())?;
    /// # let profile = Trapezoid::try_new(arc.length(), 20.0, 200.0)?;
    /// # let trajectory = joint_trajectory(&robot, &path, &arc, &profile, 0.01)?;
    /// let sim = simulate_machining(&robot, &path, &arc, &trajectory, 0.001)?;
    /// assert!(sim.max_programmed_axis_deviation() > 7e-4); // the correction turned the axis by 7.4e-4 rad
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn max_programmed_axis_deviation(&self) -> f64 {
        self.deviations.iter().map(|d| d.programmed_axis_rad).fold(0.0, f64::max)
    }

    /// The instant of largest tip deviation in each window of `window` seconds, `[0, window)`
    /// first: at the control period, the chord error of each period, which Fig. 9 draws
    /// (every instant at once swings between zero at the commanded samples and the chord
    /// error between them). A `window` that is not positive gives every instant.
    ///
    /// ```
    /// # use trimule::{PaperCase, TriMule};
    /// # use trimule::motion::{ArcLength, Trapezoid, joint_trajectory, simulate_machining};
    /// # let robot = TriMule::default();
    /// # let path = PaperCase::default().tool_path()?;
    /// # let arc = ArcLength::new(path.tip_spline())?;
    /// # let profile = Trapezoid::try_new(arc.length(), 20.0, 200.0)?;
    /// # let trajectory = joint_trajectory(&robot, &path, &arc, &profile, 0.01)?;
    /// let sim = simulate_machining(&robot, &path, &arc, &trajectory, 0.001)?;
    /// let peaks = sim.peak_deviations(0.01);
    /// assert_eq!(peaks.len(), trajectory.samples.len()); // one per period, and the last sample
    /// assert_eq!(peaks.iter().map(|d| d.tip_mm).fold(0.0, f64::max), sim.max_tip_deviation().tip_mm);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn peak_deviations(&self, window: f64) -> Vec<Deviation> {
        if !(window > 0.0) {
            return self.deviations.clone();
        }
        let mut peaks: Vec<(i64, Deviation)> = Vec::new();
        for d in &self.deviations {
            // Instants sit on multiples of the period: round off the float noise before flooring.
            #[allow(clippy::cast_possible_truncation)]
            let k = (d.t / window + 1e-9).floor() as i64;
            match peaks.last_mut() {
                Some((last, peak)) if *last == k => {
                    if d.tip_mm > peak.tip_mm {
                        *peak = *d;
                    }
                }
                _ => peaks.push((k, *d)),
            }
        }
        peaks.into_iter().map(|(_, d)| d).collect()
    }
}

/// Section 4's simulation: the joint samples are interpolated linearly at `sim_period` (1 ms
/// in the paper), each instant's pose is found by forward kinematics seeded from the
/// previous instant, and the tool tip is compared with the programmed path the spline models
/// ([`ToolPath::programmed`]: the CL data's lines and arcs) by nearest-point projection, the
/// tool axis with the programmed axis there.
///
/// The search is local: along the tip spline within twice the distance to the point the
/// profile was commanding, plus one sample's travel (the path is taken not to fold back on
/// itself within that distance), by a scan every 50 um refined by Newton's method on
/// `C'(u) . (C(u) - p) = 0`; then over the programmed pieces that this stretch of the spline
/// models, each projected exactly.
///
/// # Errors
/// [`MotionError::InvalidSettings`] for a simulation period that is not positive or longer
/// than the trajectory's; [`MotionError::Kinematics`] when forward kinematics does not converge.
///
/// ```
/// use trimule::{PaperCase, TriMule};
/// use trimule::motion::{ArcLength, Trapezoid, joint_trajectory, simulate_machining};
/// use trimule::path::{CorrectionSettings, correct_path};
/// let robot = TriMule::default();
/// let case = PaperCase::default();
/// let path = correct_path(&robot, &case.tool_path()?, &CorrectionSettings::default())?.path;
/// let arc = ArcLength::new(path.tip_spline())?;
/// let profile = Trapezoid::try_new(arc.length(), 20.0, 200.0)?;
/// let after = joint_trajectory(&robot, &path, &arc, &profile, 0.01)?;
/// let sim = simulate_machining(&robot, &path, &arc, &after, 0.001)?;
/// assert!(sim.max_tip_deviation().tip_mm < 5.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn simulate_machining<R: Robot>(
    robot: &R,
    path: &ToolPath,
    arc_length: &ArcLength,
    trajectory: &Trajectory<R::Passive>,
    sim_period: f64,
) -> Result<Simulation, MotionError> {
    let projector = Projector::new(path.tip_spline())?;
    let mut deviations = Vec::new();
    let max_fk_iterations = follow(robot, trajectory, sim_period, |at| {
        let tip = at.pose.tip();
        let s_hint = at.a.state.s + at.alpha * (at.b.state.s - at.a.state.s);
        let reach = (at.b.state.s - at.a.state.s).abs();
        let (u, (u_lo, u_hi)) = projector.nearest(arc_length, &tip, s_hint, reach);
        let (near, programmed_axis) = path.programmed_nearest(&tip, u_lo, u_hi);
        let axis = path.pose_at(u).map_err(|source| MotionError::Path { t: at.t, source })?.axis();
        deviations.push(Deviation {
            t: at.t,
            tip_mm: near.distance,
            axis_rad: cone_angle(&at.pose.axis(), &axis),
            programmed_axis_rad: cone_angle(&at.pose.axis(), &programmed_axis),
            u,
            tip,
        });
        Ok(())
    })?;
    Ok(Simulation { period: sim_period, deviations, max_fk_iterations })
}

/// The largest deviation of a planned tool from the programmed path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathDeviation {
    /// Of the tip, mm.
    pub tip_mm: f64,
    /// Of the tool axis from the programmed axis, rad.
    pub axis_rad: f64,
    /// Of the tool axis from the planned path's axis at the same instant, rad: the motion's
    /// own error, without the turn the singular correction gives the path on purpose.
    pub path_axis_rad: f64,
    /// When the tip's was largest, s.
    pub t: f64,
}

/// The tool's largest deviation from the programmed path ([`ToolPath::programmed`]), the
/// joints interpolated linearly at `period` as in [`simulate_machining`], for planning: each
/// instant is compared with the programmed pieces between the two control samples around it
/// and one more on either side only, an upper bound of its distance to the whole path (equal
/// to it unless the path comes back within that distance). No spline projection, no
/// per-instant record: about a tenth of the simulation's work.
///
/// # Errors
/// As [`simulate_machining`].
///
/// ```
/// use trimule::{PaperCase, TriMule};
/// use trimule::motion::{ArcLength, Trapezoid, joint_trajectory, programmed_deviation, simulate_machining};
/// use trimule::path::{CorrectionSettings, correct_path};
/// let robot = TriMule::default();
/// let path = correct_path(&robot, &PaperCase::default().tool_path()?, &CorrectionSettings::default())?.path;
/// let arc = ArcLength::new(path.tip_spline())?;
/// let profile = Trapezoid::try_new(arc.length(), 20.0, 200.0)?;
/// let trajectory = joint_trajectory(&robot, &path, &arc, &profile, 0.01)?;
/// let quick = programmed_deviation(&robot, &path, &trajectory, 0.001)?;
/// let sim = simulate_machining(&robot, &path, &arc, &trajectory, 0.001)?;
/// let full = sim.max_tip_deviation();
/// assert!((quick.tip_mm - full.tip_mm).abs() < 1e-9); // one programmed arc: the same nearest points
/// // The axis against the path at the interpolated parameter, and at the nearest point: this
/// // constant feed swings the C axis through the singular pass in steps the chords cannot follow.
/// assert!((quick.path_axis_rad / sim.max_axis_deviation() - 1.0).abs() < 0.05);
/// assert!(quick.path_axis_rad > 1e-3);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn programmed_deviation<R: Robot>(
    robot: &R,
    path: &ToolPath,
    trajectory: &Trajectory<R::Passive>,
    period: f64,
) -> Result<PathDeviation, MotionError> {
    let programmed = path.programmed();
    let last = programmed.pieces().len() - 1;
    let mut worst = PathDeviation { tip_mm: 0.0, axis_rad: 0.0, path_axis_rad: 0.0, t: 0.0 };
    let (mut path_axis, mut programmed_axis) = (WidestAngle::default(), WidestAngle::default());
    // The pieces around the two control samples, found once for all the instants between
    // them: two searches of the piece ends per instant were a tenth of this function.
    let mut pieces: Option<((f64, f64), std::ops::Range<usize>)> = None;
    follow(robot, trajectory, period, |at| {
        // The path parameter interpolated as the joints are: exact at the samples, and off by
        // the square of the step between them, far below an axis tolerance.
        let u = at.a.u + at.alpha * (at.b.u - at.a.u);
        let planned = path.axis_at(u).map_err(|source| MotionError::Path { t: at.t, source })?;
        path_axis.offer(&at.pose.axis(), &planned);
        let range = match &pieces {
            Some((key, range)) if *key == (at.a.u, at.b.u) => range.clone(),
            _ => {
                let (ka, kb) = (path.piece_at(at.a.u), path.piece_at(at.b.u));
                let range = ka.min(kb).saturating_sub(1)..(ka.max(kb) + 2).min(last + 1);
                pieces = Some(((at.a.u, at.b.u), range.clone()));
                range
            }
        };
        let (near, axis) = programmed.nearest_with_axis(&at.pose.tip(), range);
        if near.distance > worst.tip_mm {
            worst.tip_mm = near.distance;
            worst.t = at.t;
        }
        programmed_axis.offer(&at.pose.axis(), &axis);
        Ok(())
    })?;
    worst.path_axis_rad = path_axis.angle();
    worst.axis_rad = programmed_axis.angle();
    Ok(worst)
}

/// The widest angle between pairs of unit vectors offered one at a time: compared by their
/// chord `|a - b|`, which grows with the angle from 0 to pi, the angle itself taken once, of
/// the widest pair ([`cone_angle`]).
#[derive(Default)]
struct WidestAngle {
    chord_squared: f64,
    pair: Option<[Unit<Vector3<f64>>; 2]>,
}

impl WidestAngle {
    fn offer(&mut self, a: &Unit<Vector3<f64>>, b: &Unit<Vector3<f64>>) {
        let chord_squared = (a.as_ref() - b.as_ref()).norm_squared();
        if chord_squared > self.chord_squared {
            self.chord_squared = chord_squared;
            self.pair = Some([*a, *b]);
        }
    }

    fn angle(&self) -> f64 {
        self.pair.map_or(0.0, |[a, b]| cone_angle(&a, &b))
    }
}

/// One instant of a trajectory's joints interpolated between samples `a` and `b`.
struct Instant<'a, P> {
    t: f64,
    /// The tool's pose by forward kinematics.
    pose: Pose,
    a: &'a TrajectorySample<P>,
    b: &'a TrajectorySample<P>,
    /// Where between them, 0 to 1.
    alpha: f64,
}

/// The joints interpolated linearly at `period` from the first sample to the last, forward
/// kinematics at each instant seeded from the previous one; `at` hears of each. Returns the
/// most Newton iterations forward kinematics took.
fn follow<R: Robot>(
    robot: &R,
    trajectory: &Trajectory<R::Passive>,
    period: f64,
    mut at: impl FnMut(Instant<'_, R::Passive>) -> Result<(), MotionError>,
) -> Result<usize, MotionError> {
    let control = trajectory.period;
    if !(period.is_finite() && period > 0.0 && period <= control) {
        return Err(MotionError::InvalidSettings {
            reason: format!(
                "simulation period {period} s must be positive and at most {control} s"
            ),
        });
    }
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let steps = ((control / period).round() as usize).max(1);
    let samples = &trajectory.samples;
    let Some(first) = samples.first() else {
        return Err(MotionError::InvalidSettings { reason: "an empty trajectory".into() });
    };
    let mut max_fk_iterations = 0;
    let mut instant = |t: f64, joints: &Joints, seed: &R::Passive| {
        let fk =
            robot.forward(joints, seed).map_err(|source| MotionError::Kinematics { t, source })?;
        max_fk_iterations = max_fk_iterations.max(fk.iterations);
        Ok::<_, MotionError>((fk.pose, fk.passive))
    };
    let (pose, mut last) = instant(first.t, &first.solution.joints, &first.solution.passive)?;
    at(Instant { t: first.t, pose, a: first, b: first, alpha: 0.0 })?;
    // The passive joints an instant before `last`, once there is one.
    let mut before: Option<R::Passive> = None;
    for pair in samples.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        for step in 1..=steps {
            #[allow(clippy::cast_precision_loss)]
            let alpha = step as f64 / steps as f64;
            let joints = a.solution.joints.lerp(&b.solution.joints, alpha);
            let t = a.t + alpha * control;
            // At a sample, its own inverse kinematics is the nearest seed; between samples,
            // the last two instants carried on.
            let seed = match before {
                _ if step == steps => b.solution.passive,
                Some(before) => robot.next_seed(&before, &last),
                None => last,
            };
            let (pose, passive) = instant(t, &joints, &seed)?;
            (before, last) = (Some(last), passive);
            at(Instant { t, pose, a, b, alpha })?;
        }
    }
    Ok(max_fk_iterations)
}

/// Nearest-point projection onto a curve.
struct Projector<'a> {
    curve: &'a BSpline,
    d1: BSpline,
    /// `None` for a polyline, whose second derivative vanishes inside the spans.
    d2: Option<BSpline>,
}

impl<'a> Projector<'a> {
    fn new(curve: &'a BSpline) -> Result<Self, MotionError> {
        let d1 = curve.derivative()?;
        let d2 = if d1.degree() > 0 { Some(d1.derivative()?) } else { None };
        Ok(Self { curve, d1, d2 })
    }

    /// The parameter of the point of the curve nearest `p`, searching the arc lengths within
    /// `2 |p - C(s_hint)| + reach` of `s_hint`, and the parameters of that window's ends.
    fn nearest(
        &self,
        arc: &ArcLength,
        p: &Vector3<f64>,
        s_hint: f64,
        reach: f64,
    ) -> (f64, (f64, f64)) {
        let u_hint = arc.u_at(s_hint);
        let window = 2.0 * (self.curve.evaluate(u_hint) - p).norm() + reach;
        let (s_lo, s_hi) = ((s_hint - window).max(0.0), (s_hint + window).min(arc.length()));
        let (u_lo, u_hi) = (arc.u_at(s_lo), arc.u_at(s_hi));
        // A scan every 50 um (at most 2000 points) brackets the minimum for Newton.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let count = (((s_hi - s_lo) / 0.05).ceil() as usize).clamp(8, 2000);
        let mut best = (u_hint, (self.curve.evaluate(u_hint) - p).norm_squared());
        for k in 0..=count {
            #[allow(clippy::cast_precision_loss)]
            let u = u_lo + (u_hi - u_lo) * k as f64 / count as f64;
            let d = (self.curve.evaluate(u) - p).norm_squared();
            if d < best.1 {
                best = (u, d);
            }
        }
        let (u0, u1) = self.curve.domain();
        let mut u = best.0;
        for _ in 0..30 {
            let r = self.curve.evaluate(u) - p;
            let c1 = self.d1.evaluate(u);
            let c2 = self.d2.as_ref().map_or_else(Vector3::zeros, |d2| d2.evaluate(u));
            let f = c1.dot(&r);
            let df = c2.dot(&r) + c1.norm_squared();
            if !(df > 0.0) {
                break;
            }
            let next = (u - f / df).clamp(u0, u1);
            let done = (next - u).abs() < 1e-15;
            u = next;
            if done {
                break;
            }
        }
        // Newton may only improve on the scan.
        let u = if (self.curve.evaluate(u) - p).norm_squared() <= best.1 { u } else { best.0 };
        (u, (u_lo.min(u), u_hi.max(u)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_deviations_keep_the_largest_instant_of_each_window() {
        // 1 ms instants over three 10 ms periods, deviation 0 at the samples, largest mid-period.
        let deviations: Vec<Deviation> = (0..=30)
            .map(|k| {
                let t = f64::from(k) * 0.001;
                let phase = f64::from(k % 10);
                Deviation {
                    t,
                    tip_mm: phase * (10.0 - phase) * (1.0 + f64::from(k / 10)),
                    axis_rad: 0.0,
                    programmed_axis_rad: 0.0,
                    u: t,
                    tip: Vector3::zeros(),
                }
            })
            .collect();
        let sim = Simulation { period: 0.001, deviations, max_fk_iterations: 1 };
        let peaks = sim.peak_deviations(0.01);
        let at: Vec<(f64, f64)> = peaks.iter().map(|d| (d.t, d.tip_mm)).collect();
        assert_eq!(at.len(), 4);
        for (k, (t, tip)) in at[..3].iter().enumerate() {
            #[allow(clippy::cast_precision_loss)]
            let k = k as f64;
            assert!((t - (0.01 * k + 0.005)).abs() < 1e-12, "{t}");
            assert_eq!(*tip, 25.0 * (1.0 + k));
        }
        assert_eq!(at[3].1, 0.0, "the last sample opens a window of its own");
        assert_eq!(sim.peak_deviations(0.0).len(), sim.deviations.len());
    }
}
