//! `check`: what a program asks of the robot, move by move.

use crate::cam::budget::estimate_work;
use crate::cam::context::Context;
use crate::cam::error::CamError;
use crate::cam::feeds::StretchFeeds;
use crate::cam::findings::{DomainFinding, domain_findings, nearest_point};
use crate::cam::holes::{SpindleCycle, spindle_cycles, spindle_notes};
use crate::cam::segments::{PathSegment, map_segments, path_segments};
use crate::cam::settings::CamSettings;
use crate::formats::ClProgram;
use crate::math::{Against, Sig};
use crate::motion::{
    ArcLength, JointPeak, check_joint_limits, joint_trajectory, programmed_feed_profile,
};
use crate::path::{Fit, FitDeviation, FitTolerance, find_singular_domains};
use crate::robot::{Joint, KinematicsError, Robot};

/// A CAM point the robot cannot reach as programmed, or reaches outside its task workspace.
#[derive(Debug, Clone, PartialEq)]
pub struct PointFinding {
    /// Its line.
    pub line: u64,
    /// Why: a singular pose, out of reach, a leg beyond its stroke, the wrist centre outside
    /// the task workspace.
    pub problem: KinematicsError,
}

/// A jump of the joint motion at the programmed feed (as at a singular crossing, Fig. 8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JumpFinding {
    /// The line of the CAM point nearest the jump.
    pub line: u64,
    /// Time from the start of the move's stretch, s.
    pub t: f64,
    /// The joint.
    pub joint: Joint,
    /// Its change in one control period (mm or rad).
    pub delta: f64,
}

/// Joint speeds and accelerations of a move at the programmed feed against the limits.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitSummary {
    /// Peak of each joint.
    pub peaks: [JointPeak; 5],
    /// Control samples over a limit.
    pub samples_in_violation: usize,
    /// Control samples in all.
    pub samples: usize,
    /// The line of the CAM point nearest the first violation.
    pub first_violation_line: Option<u64>,
}

/// What `check` found in one continuous cutting move.
#[derive(Debug, Clone, PartialEq)]
pub struct MoveCheck {
    /// Index of the move in its operation.
    pub move_index: usize,
    /// Line of its first point.
    pub first_line: u64,
    /// Line of its last point.
    pub last_line: u64,
    /// Its CAM points.
    pub points: usize,
    /// Its programmed length (the CL data's lines and arcs), mm.
    pub length_mm: f64,
    /// The largest deviation of the fitted splines from the programmed path (the fit
    /// deviation), over the move's stretches.
    pub fit_deviation: FitDeviation,
    /// The tolerance the fit must hold (the chord tolerance and the axis tolerance).
    pub tolerance: FitTolerance,
    /// Whether every stretch's fit is within the tolerance, the threshold `plan`'s verdict
    /// holds the planned tip to (the fit aims for [`crate::cam::segments::FIT_SHARE`] of it);
    /// when one is not, even inserted points could not bring the spline close enough to the
    /// programmed path.
    pub fit_within_tolerance: bool,
    /// The highest programmed feed the motion was checked at, mm/s.
    pub feed_mm_s: f64,
    /// The lowest programmed feed, mm/s (the motion keeps to the feed in force at each point).
    pub lowest_feed_mm_s: f64,
    /// Lines where the file gives no feed per minute, checked at the default feed.
    pub default_feed_lines: Vec<u64>,
    /// Singular domains.
    pub domains: Vec<DomainFinding>,
    /// Points the robot cannot reach as programmed: singular, out of reach, a leg beyond its
    /// stroke.
    pub unreachable: Vec<PointFinding>,
    /// Points the robot reaches with its wrist centre outside the task workspace (Table 2),
    /// the envelope it was designed for. A warning: the legs are within their stroke.
    pub outside_workspace: Vec<PointFinding>,
    /// Jumps of the joint motion at the programmed feed.
    pub jumps: Vec<JumpFinding>,
    /// Joint limits at the programmed feed; `None` where the motion could not be sampled.
    pub limits: Option<LimitSummary>,
    /// Anything else a user should know: splits, stretches that could not be sampled.
    pub notes: Vec<String>,
}

impl MoveCheck {
    /// Whether the robot cannot run the move as planned: singular domains, unreachable points,
    /// jumps, a fit that leaves the tolerance of the programmed path, or a stretch whose
    /// motion could not be formed. Joint limits exceeded at the
    /// programmed feed are not problems (`plan` slows the feed to keep them: see
    /// [`MoveCheck::over_limits_at_programmed_feed`]), nor are points outside the task
    /// workspace (warnings).
    ///
    /// ```
    /// use trimule::{CamJob, CamSettings, TriMule};
    /// use trimule::cam::auto_placement;
    /// use trimule::formats::read_cl_csv;
    /// let program = read_cl_csv(b"x,y,z,i,j,k\n0,0,0,0.1,0,1\n2,0,0,0.1,0,1\n")?;
    /// let robot = TriMule::default();
    /// let (frame, settings) = (auto_placement(&robot, &program), CamSettings::default());
    /// let check = CamJob::new(&robot, &program, &frame, &settings).check().unwrap();
    /// assert!(!check.operations[0].moves[0].has_problems());
    /// # Ok::<(), trimule::formats::ParseError>(())
    /// ```
    #[must_use]
    pub fn has_problems(&self) -> bool {
        !self.domains.is_empty()
            || !self.fit_within_tolerance
            || !self.unreachable.is_empty()
            || !self.jumps.is_empty()
            || self.limits.is_none()
    }

    /// Whether the motion at the programmed feed exceeds a joint's speed or acceleration limit.
    #[must_use]
    pub fn over_limits_at_programmed_feed(&self) -> bool {
        self.limits.as_ref().is_some_and(|l| l.samples_in_violation > 0)
    }
}

/// What `check` found in one operation.
#[derive(Debug, Clone, PartialEq)]
pub struct OperationCheck {
    /// The `TOOL PATH` name.
    pub name: Option<String>,
    /// Its line.
    pub line: u64,
    /// The end-mill radius from `TLDATA`, mm.
    pub tool_radius: Option<f64>,
    /// Its moves.
    pub moves: Vec<MoveCheck>,
}

/// What `check` found in a whole program.
#[derive(Debug, Clone, PartialEq)]
pub struct ProgramCheck {
    /// Per operation.
    pub operations: Vec<OperationCheck>,
    /// The tapping and boring cycles of the program, by their lines: the controller must
    /// synchronise (or stop) the spindle there ([`ProgramCheck::spindle_notes`]).
    pub spindle: Vec<SpindleCycle>,
}

impl ProgramCheck {
    /// Whether no move has a problem ([`MoveCheck::has_problems`]).
    ///
    /// ```
    /// use trimule::{CamJob, CamSettings, TriMule};
    /// use trimule::cam::auto_placement;
    /// use trimule::formats::read_cl_csv;
    /// let program = read_cl_csv(b"x,y,z,i,j,k\n0,0,0,0.1,0,1\n2,0,0,0.1,0,1\n")?;
    /// let robot = TriMule::default();
    /// let (frame, settings) = (auto_placement(&robot, &program), CamSettings::default());
    /// let check = CamJob::new(&robot, &program, &frame, &settings).check().unwrap();
    /// assert!(check.is_clean());
    /// # Ok::<(), trimule::formats::ParseError>(())
    /// ```
    #[must_use]
    pub fn is_clean(&self) -> bool {
        self.operations.iter().all(|op| op.moves.iter().all(|m| !m.has_problems()))
    }

    /// What the controller must do of the spindle to run the program ([`spindle_notes`] of
    /// [`ProgramCheck::spindle`]).
    #[must_use]
    pub fn spindle_notes(&self) -> Vec<String> {
        spindle_notes(&self.spindle)
    }
}

pub(crate) fn check_program<R: Robot + Sync>(
    job: &Context<'_, R>,
) -> Result<ProgramCheck, CamError> {
    let Context { robot, program, frame, settings, progress } = *job;
    let segments = path_segments(program, frame, settings)?;
    estimate_work(robot, program, &segments, settings, true)?;
    let parts = map_segments(&segments, progress, |segment| {
        let feeds = segment.feeds(program, settings.default_feed);
        let feed = feeds.highest();
        let mut part = MoveCheck {
            move_index: segment.move_index,
            first_line: segment.first_line,
            last_line: segment.last_line,
            points: segment.points.len(),
            length_mm: 0.0,
            fit_deviation: FitDeviation::default(),
            tolerance: segment.tolerance,
            fit_within_tolerance: true,
            feed_mm_s: feed,
            lowest_feed_mm_s: feeds.lowest(),
            default_feed_lines: feeds.defaulted_lines.clone(),
            domains: Vec::new(),
            unreachable: Vec::new(),
            outside_workspace: Vec::new(),
            jumps: Vec::new(),
            limits: Some(LimitSummary {
                peaks: JointPeak::at_rest(robot.limits()),
                samples_in_violation: 0,
                samples: 0,
                first_violation_line: None,
            }),
            notes: Vec::new(),
        };
        if let Some(reason) = &segment.break_reason {
            part.notes.push(format!("split after line {}: {reason}", segment.last_line));
        }
        check_segment(robot, program, segment, &feeds, settings, &mut part).map(|()| part)
    });
    let mut operations: Vec<OperationCheck> = program
        .operations
        .iter()
        .map(|op| OperationCheck {
            name: op.name.clone(),
            line: op.line,
            tool_radius: op.tool_radius(),
            moves: Vec::new(),
        })
        .collect();
    for (segment, part) in segments.iter().zip(parts) {
        let part = part?;
        let moves = &mut operations[segment.operation].moves;
        match moves.last_mut() {
            Some(m) if m.move_index == segment.move_index => m.absorb(part),
            _ => moves.push(part),
        }
    }
    let mut spindle = Vec::new();
    spindle_cycles(program, 0..program.points.len(), &mut spindle);
    Ok(ProgramCheck { operations, spindle })
}

pub(crate) fn singular_domains<R: Robot + Sync>(
    job: &Context<'_, R>,
) -> Result<Vec<DomainFinding>, CamError> {
    let segments = path_segments(job.program, job.frame, job.settings)?;
    estimate_work(job.robot, job.program, &segments, job.settings, false)?;
    domains_in(job, &segments)
}

/// The singular domains of `segments`.
pub(crate) fn domains_in<R: Robot + Sync>(
    job: &Context<'_, R>,
    segments: &[PathSegment],
) -> Result<Vec<DomainFinding>, CamError> {
    let Context { robot, program, settings, .. } = *job;
    let parts = map_segments(segments, &(), |segment| {
        let Some(path) = segment.tool_path()? else { return Ok(Vec::new()) };
        let (domains, _) = find_singular_domains(
            robot,
            &path,
            segment.samples(settings, &path),
            settings.correction.eps_threshold,
        )
        .map_err(|e| segment.path_error(e))?;
        Ok(domain_findings(program, segment, &path, &domains))
    });
    let mut all = Vec::new();
    for part in parts {
        all.extend(part?);
    }
    Ok(all)
}

impl MoveCheck {
    /// Takes in what a later stretch of the same move found.
    fn absorb(&mut self, part: MoveCheck) {
        // A stretch split at a corner starts on the point the last one ended on.
        let shared = usize::from(part.first_line == self.last_line);
        let before = self.points;
        self.last_line = part.last_line;
        self.points += part.points - shared;
        self.length_mm += part.length_mm;
        self.feed_mm_s = self.feed_mm_s.max(part.feed_mm_s);
        if part.points > 1 {
            // A lone point before carries no span, so no feed.
            self.lowest_feed_mm_s = if before > 1 {
                self.lowest_feed_mm_s.min(part.lowest_feed_mm_s)
            } else {
                part.lowest_feed_mm_s
            };
        }
        self.default_feed_lines.extend(part.default_feed_lines);
        self.fit_deviation = self.fit_deviation.max(part.fit_deviation);
        self.fit_within_tolerance &= part.fit_within_tolerance;
        self.domains.extend(part.domains);
        // The point both stretches hold is reported once.
        let joint = (shared == 1).then_some(part.first_line);
        extend_unshared(&mut self.unreachable, part.unreachable, joint);
        extend_unshared(&mut self.outside_workspace, part.outside_workspace, joint);
        self.jumps.extend(part.jumps);
        self.notes.extend(part.notes);
        self.limits = match (self.limits.take(), part.limits) {
            (Some(mut a), Some(b)) => {
                for (total, peak) in a.peaks.iter_mut().zip(b.peaks) {
                    total.speed = total.speed.max(peak.speed);
                    total.accel = total.accel.max(peak.accel);
                }
                a.samples_in_violation += b.samples_in_violation;
                a.samples += b.samples;
                a.first_violation_line = a.first_violation_line.or(b.first_violation_line);
                Some(a)
            }
            _ => None,
        };
    }
}

/// Appends `found` to `kept`, but for its first finding when it is at `joint`, the line of the
/// point a stretch shares with the one before, and `kept` already ends with one there.
fn extend_unshared(kept: &mut Vec<PointFinding>, found: Vec<PointFinding>, joint: Option<u64>) {
    let repeated =
        |f: &PointFinding| joint == Some(f.line) && kept.last().is_some_and(|k| k.line == f.line);
    let skip = usize::from(found.first().is_some_and(repeated));
    kept.extend(found.into_iter().skip(skip));
}

/// Each CL point of `segment` within reach and the workspace, or its finding.
fn check_points<R: Robot>(
    robot: &R,
    program: &ClProgram,
    segment: &PathSegment,
    check: &mut MoveCheck,
) {
    let line = |k: usize| program.points[segment.points[k]].line;
    for (k, pose) in segment.poses.iter().enumerate() {
        match robot.inverse_within_stroke(pose) {
            // A singular point is within reach: it lies in a singular domain, which the scan
            // finds and `fix` mends.
            Err(KinematicsError::Singular { .. }) => {}
            Err(problem) => check.unreachable.push(PointFinding { line: line(k), problem }),
            Ok(_) => {
                if let Err(problem) = robot.check_workspace(pose) {
                    check.outside_workspace.push(PointFinding { line: line(k), problem });
                }
            }
        }
    }
}

/// What a fit beyond the tolerance says, with its figures against that same number.
fn fit_note(segment: &PathSegment, fit: &Fit) -> String {
    let tolerance = &segment.tolerance;
    format!(
        "lines {}-{}: the fitted path leaves the programmed path by {} mm and {:.2e} rad, \
         beyond {} mm and {:.2e} rad, even with {} points inserted",
        segment.first_line,
        segment.last_line,
        Against(fit.deviation.tip_mm, tolerance.tip_mm),
        fit.deviation.axis_rad,
        Sig(tolerance.tip_mm),
        tolerance.axis_rad,
        fit.points_added
    )
}

fn check_segment<R: Robot>(
    robot: &R,
    program: &ClProgram,
    segment: &PathSegment,
    feeds: &StretchFeeds,
    settings: &CamSettings,
    check: &mut MoveCheck,
) -> Result<(), CamError> {
    let line = |k: usize| program.points[segment.points[k]].line;
    check_points(robot, program, segment, check);
    // A point out of reach is not sampled around: a part placed 1e20 mm away would only cost
    // time and memory to find nothing more.
    let beyond = check.unreachable.len();
    if beyond > 0 {
        check.notes.push(format!(
            "lines {}-{}: not sampled: {beyond} {} out of reach",
            segment.first_line,
            segment.last_line,
            if beyond == 1 { "point" } else { "points" }
        ));
        check.limits = None;
        return Ok(());
    }
    let path = match segment.fit() {
        Ok(Some(fit)) => {
            check.length_mm = fit.path.programmed().length();
            check.fit_deviation = fit.deviation;
            // The one verdict: the fit aims for its share, but condemns the move only beyond
            // the tolerance `plan`'s verdict holds the planned tip to (issue 27).
            check.fit_within_tolerance = fit.deviation.within(&segment.tolerance);
            if !check.fit_within_tolerance {
                check.notes.push(fit_note(segment, &fit));
            }
            fit.path
        }
        Ok(None) => return Ok(()),
        Err(e) => {
            check.notes.push(format!(
                "lines {}-{}: not interpolated: {e}",
                segment.first_line, segment.last_line
            ));
            check.limits = None;
            return Ok(());
        }
    };
    let m = segment.samples(settings, &path);
    match find_singular_domains(robot, &path, m, settings.correction.eps_threshold) {
        Ok((domains, _)) => {
            check.domains.extend(domain_findings(program, segment, &path, &domains));
        }
        Err(e) => check
            .notes
            .push(format!("lines {}-{}: not sampled: {e}", segment.first_line, segment.last_line)),
    }
    let motion = ArcLength::new(path.tip_spline())
        .map_err(crate::motion::MotionError::from)
        .and_then(|arc| {
            let steps = feeds.along(&path, &arc)?;
            let profile = programmed_feed_profile(arc.length(), &steps, settings.path_accel)?;
            joint_trajectory(robot, &path, &arc, profile.as_ref(), settings.periods.control)
        });
    let trajectory = match motion {
        Ok(t) => t,
        Err(e) => {
            check.notes.push(format!(
                "lines {}-{}: no joint motion at the programmed feed: {e}",
                segment.first_line, segment.last_line
            ));
            check.limits = None;
            return Ok(());
        }
    };
    let nearest_line = |u: f64| line(nearest_point(&path, u));
    for jump in &trajectory.jumps {
        check.jumps.push(JumpFinding {
            line: nearest_line(trajectory.samples[jump.index].u),
            t: jump.t,
            joint: jump.joint,
            delta: jump.delta,
        });
    }
    // The spline between CL points within reach can still bow beyond a leg's stroke: every
    // sample `plan` takes is checked for it, so check looks at its own (the first one of
    // each stretch of them, at its nearest CL line).
    let mut beyond_stroke = false;
    for sample in &trajectory.samples {
        match robot.check_stroke(&sample.solution.joints) {
            Err(problem) if !beyond_stroke => {
                check.unreachable.push(PointFinding { line: nearest_line(sample.u), problem });
                beyond_stroke = true;
            }
            Err(_) => {}
            Ok(()) => beyond_stroke = false,
        }
    }
    let report = check_joint_limits(&trajectory.joints(), settings.periods.control, robot.limits());
    check.limits = Some(LimitSummary {
        peaks: report.peaks,
        samples_in_violation: report.samples_in_violation,
        samples: trajectory.samples.len(),
        first_violation_line: report
            .violations
            .first()
            .map(|v| nearest_line(trajectory.samples[v.index].u)),
    });
    Ok(())
}
