//! One stretch of a move planned on its own: fitted, corrected (Sec. 3), its feed scheduled
//! within the joint limits and slowed where the tip would leave the tolerance.

use std::sync::atomic::{AtomicUsize, Ordering};

use crate::cam::budget::too_much;
use crate::cam::error::CamError;
use crate::cam::findings::{DomainFinding, domain_findings, nearest_point};
use crate::cam::plan::{NotPlanned, PlannedMove, SlowPoint};
use crate::cam::segments::PathSegment;
use crate::cam::settings::CamSettings;
use crate::formats::ClProgram;
use crate::math::Sig;
use crate::motion::{
    ArcLength, LimitKind, MotionError, ScheduleSettings, ToleranceError, ToleranceSettings,
    plan_within_tolerance,
};
use crate::path::ToolPath;
use crate::robot::{Joints, Robot};

/// One stretch planned on its own: a lone point to go to, a motion from rest to rest, or a
/// stretch whose uncleared singular domain leaves it without a motion.
pub(super) enum Piece {
    Point(Joints),
    Stretch { joints: Vec<Joints>, times: Vec<f64>, planned: Box<PlannedMove> },
    Left(NotPlanned),
}

pub(super) fn plan_segment<R: Robot>(
    robot: &R,
    program: &ClProgram,
    settings: &CamSettings,
    simulate: bool,
    segment: &PathSegment,
    sampled: &AtomicUsize,
) -> Result<Piece, CamError> {
    let period = settings.periods.control;
    let programmed = segment.feeds(program, settings.default_feed);
    let feed = programmed.highest();
    let Some(fit) = segment.fit()? else {
        let solution = robot
            .inverse_within_stroke(&segment.poses[0])
            .map_err(|source| CamError::Point { line: segment.first_line, source })?;
        return Ok(Piece::Point(solution.joints));
    };
    let correction = segment.correct(robot, program, &fit.path, settings)?;
    let domains_left = domain_findings(program, segment, &fit.path, &correction.unresolved);
    let path = correction.path;
    let axis_change = path.fit_axis_deviation().map_err(|e| segment.path_error(e))?;
    // Where the motion cannot be planned through a domain left, the stretch is left out.
    let unplanned = |domains_left: Vec<DomainFinding>, e: MotionError| {
        if domains_left.is_empty() {
            Err(motion_failure(robot, program, segment, &path, e))
        } else {
            Ok(Piece::Left(NotPlanned {
                first_line: segment.first_line,
                last_line: segment.last_line,
                domains_left,
                reason: e.to_string(),
            }))
        }
    };
    // The path is the same at every feed scale tried: its arc length and feeds are too.
    let (arc, feeds) = match ArcLength::new(path.tip_spline())
        .map_err(MotionError::from)
        .and_then(|arc| Ok((programmed.along(&path, &arc)?, arc)))
    {
        Ok((feeds, arc)) => (arc, feeds),
        Err(e) => return unplanned(domains_left, e),
    };
    let within = ToleranceSettings {
        // Checked at the control period the program is written at.
        schedule: ScheduleSettings {
            feed,
            path_accel: settings.path_accel,
            check_period: Some(period),
            // A stretch whose check alone would pass the whole program's cap is refused
            // before it is sampled.
            max_samples: settings.max_samples,
            ..settings.schedule
        },
        simulate,
        simulation_period: settings.periods.simulation,
        tolerance: segment.tolerance,
        fit: fit.deviation,
    };
    // Every attempt's control samples count against the cap before its motion is followed
    // (the schedule's check at the control period has taken them once, a stretch at a time).
    let mut count =
        |duration: f64| count_samples(segment, settings, duration, arc.length(), sampled);
    let motion = match plan_within_tolerance(robot, &path, &arc, &feeds, &within, &mut count) {
        Ok(motion) => motion,
        Err(ToleranceError::Motion(MotionError::TooManySamples {
            duration_s,
            period_s,
            samples,
            ..
        })) => {
            let over = (duration_s, period_s, samples);
            return Err(check_over_cap(segment, settings, over, arc.length()));
        }
        Err(ToleranceError::Motion(e)) => return unplanned(domains_left, e),
        Err(ToleranceError::Refused(e)) => return Err(e),
    };
    let slowest = motion.slowest.map(|at| SlowPoint {
        line: program.points[segment.points[nearest_point(&path, arc.u_at(at.s_mm))]].line,
        s_mm: at.s_mm,
        joint: at.joint,
        kind: at.kind,
    });
    let deviation = motion.deviation;
    Ok(Piece::Stretch {
        joints: motion.trajectory.joints(),
        times: motion.trajectory.samples.iter().map(|s| s.t).collect(),
        planned: Box::new(PlannedMove {
            operation: segment.operation,
            move_index: segment.move_index,
            first_line: segment.first_line,
            last_line: segment.last_line,
            start_t: 0.0,
            end_t: 0.0,
            length_mm: path.programmed().length(),
            feed_mm_s: feed,
            feeds,
            default_feed_lines: programmed.defaulted_lines,
            min_feed_mm_s: motion.min_feed_mm_s,
            slowest,
            domains_corrected: correction.domains.len() - domains_left.len(),
            domains_left,
            tolerance: segment.tolerance,
            fit_deviation: fit.deviation,
            fit_within_tolerance: fit.within_tolerance,
            axis_change_rad: axis_change,
            feed_scale: motion.feed_scale,
            accel_only_s: motion.accel_only_s,
            deviation_period_s: settings.periods.simulation,
            max_deviation_mm: deviation.tip_mm,
            max_axis_deviation_rad: deviation.programmed_axis_rad,
            max_axis_following_rad: deviation.following_rad,
        }),
    })
}

/// A motion error of `segment` (whose path is `path`) in a CAM programmer's words, by the CL
/// line nearest: a joint that no slowing keeps within its limit, with its label and the
/// limit's unit ([`CamError::JointLimit`]), a pose the robot cannot take
/// ([`CamError::PoseAlongPath`]); any other with the stretch's lines.
fn motion_failure<R: Robot>(
    robot: &R,
    program: &ClProgram,
    segment: &PathSegment,
    path: &ToolPath,
    e: MotionError,
) -> CamError {
    let line_at = |s_mm: f64| {
        let u = ArcLength::new(path.tip_spline()).map_or(0.0, |arc| arc.u_at(s_mm));
        program.points[segment.points[nearest_point(path, u)]].line
    };
    let (first_line, last_line) = (segment.first_line, segment.last_line);
    let (s_mm, joint, kind, value, limit, min_scale) = match e {
        MotionError::LimitNotMet { s_mm, joint, kind, value, limit, min_scale, .. } => {
            (s_mm, joint, kind, value, limit, min_scale)
        }
        MotionError::KinematicsAlongPath { s_mm, source } => {
            return CamError::PoseAlongPath { first_line, last_line, line: line_at(s_mm), source };
        }
        e => return segment.motion_error(e),
    };
    let per_second = match (joint.is_linear(), kind) {
        (true, LimitKind::Speed) => "mm/s",
        (true, LimitKind::Accel) => "mm/s^2",
        (false, LimitKind::Speed) => "rad/s",
        (false, LimitKind::Accel) => "rad/s^2",
        (true, LimitKind::Jerk) => "mm/s^3",
        (false, LimitKind::Jerk) => "rad/s^3",
    };
    CamError::JointLimit {
        first_line,
        last_line,
        line: line_at(s_mm),
        joint: robot.machine().joint(joint).label,
        kind,
        value,
        limit,
        unit: per_second,
        min_scale,
    }
}

/// The error for a stretch whose schedule's check alone, a motion of `duration` s sampled
/// every `period` s over `length` mm, would pass the cap.
fn check_over_cap(
    segment: &PathSegment,
    settings: &CamSettings,
    (duration, period, samples): (f64, f64, f64),
    length: f64,
) -> CamError {
    let cause = format!(
        "the feed schedule within the joint limits takes {} s over {} mm, checked every {} s",
        Sig(duration),
        Sig(length),
        Sig(period)
    );
    too_much(segment, "control samples", samples, settings.max_samples, cause)
}

/// Counts a schedule's control samples against what is left of the cap, before the
/// stretch's motion is stitched and simulated: the joint-limited schedule can be far slower
/// than the estimate's programmed feed. (The schedule's own check has sampled the stretch
/// by then, once per round, each round's samples dropped before the next.)
fn count_samples(
    segment: &PathSegment,
    settings: &CamSettings,
    duration: f64,
    length: f64,
    sampled: &AtomicUsize,
) -> Result<(), CamError> {
    let period = settings.periods.control;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let samples = (duration / period).ceil().min(1e15) as usize + 1;
    let total = sampled.fetch_add(samples, Ordering::Relaxed).saturating_add(samples);
    if total <= settings.max_samples {
        return Ok(());
    }
    let cause = format!(
        "the feed schedule within the joint limits takes {} s over {} mm ({samples} samples at {} s)",
        Sig(duration),
        Sig(length),
        Sig(period)
    );
    #[allow(clippy::cast_precision_loss)]
    Err(too_much(segment, "control samples", total as f64, settings.max_samples, cause))
}

#[cfg(test)]
mod tests {
    use nalgebra::{Rotation3, Vector3};

    use super::motion_failure;
    use crate::cam::error::CamError;
    use crate::cam::segments::path_segments;
    use crate::cam::settings::CamSettings;
    use crate::formats::read_cl_csv;
    use crate::motion::{LimitKind, MotionError};
    use crate::robot::trimule::TriMule;
    use crate::robot::{Joint, KinematicsError, WorkpieceFrame};

    /// `motion_failure` of `e` on a 40 mm line written as five CL points, lines 2-6.
    fn failure(e: MotionError) -> CamError {
        let csv = b"x,y,z,i,j,k\n0,0,0,0.1,0,1\n10,0,0,0.1,0,1\n20,0,0,0.1,0,1\n30,0,0,0.1,0,1\n40,0,0,0.1,0,1\n";
        let program = read_cl_csv(&csv[..]).unwrap();
        let frame = WorkpieceFrame {
            rotation: Rotation3::identity(),
            offset: Vector3::new(0.0, 0.0, -1400.0),
        };
        let segment = &path_segments(&program, &frame, &CamSettings::default()).unwrap()[0];
        let path = segment.tool_path().unwrap().unwrap();
        motion_failure(&TriMule::default(), &program, segment, &path, e)
    }

    #[test]
    fn a_joint_no_slowing_keeps_within_its_limit_is_named_by_its_lines_label_and_unit() {
        let e = MotionError::LimitNotMet {
            s_mm: 21.0,
            joint: Joint::ALL[3],
            name: "c",
            kind: LimitKind::Accel,
            value: -19.0,
            limit: 9.5,
            min_scale: 0.01,
        };
        let error = failure(e);
        assert!(matches!(error, CamError::JointLimit { line: 4, .. }), "{error:?}");
        assert_eq!(
            error.to_string(),
            "lines 2-6: near line 4 the C axis would need 19 rad/s^2 of acceleration, 200 % of \
             its limit 9.5 rad/s^2, even with the motion there slowed to 1 % of the joint \
             limits; the robot cannot follow the path there (check the tool axis and the points \
             around that line)"
        );
        let leg = MotionError::LimitNotMet {
            s_mm: 39.0,
            joint: Joint::ALL[0],
            name: "u",
            kind: LimitKind::Speed,
            value: 300.0,
            limit: 200.0,
            min_scale: 0.05,
        };
        let words = failure(leg).to_string();
        assert!(words.starts_with("lines 2-6: near line 6 the leg U would need 300 mm/s of speed, 150 % of its limit 200 mm/s"), "{words}");
    }

    #[test]
    fn a_pose_between_the_points_the_robot_cannot_take_is_named_by_the_nearest_line() {
        let source = KinematicsError::Unreachable { reason: "leg V beyond its stroke".into() };
        let error = failure(MotionError::KinematicsAlongPath { s_mm: 9.0, source: source.clone() });
        assert_eq!(error, CamError::PoseAlongPath { first_line: 2, last_line: 6, line: 3, source });
        assert_eq!(
            error.to_string(),
            "lines 2-6: near line 3, between the CL points, out of reach: leg V beyond its stroke"
        );
    }
}
