//! What a plan found: the planned stretches, the whole motion's limits and reach, the
//! stretches left out, the joint program's blocks; and whether the plan is safe, complete and
//! within its tolerance.

use crate::cam::findings::DomainFinding;
use crate::cam::holes::{SpindleCycle, spindle_notes};
use crate::cam::placing::Placement;
use crate::formats::JointProgram;
use crate::math::{Against, Mm, Sig};
use crate::motion::{FeedSteps, LimitKind, LimitReport};
use crate::path::{FitDeviation, FitTolerance};
use crate::robot::{Joint, Joints, KinematicsError};

/// Where a stretch is slowest ([`crate::motion::Schedule::slowest`]), in the program.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlowPoint {
    /// The CL point nearest it: its line.
    pub line: u64,
    /// Arc length from the start of the stretch, mm.
    pub s_mm: f64,
    /// The joint nearest a limit there.
    pub joint: Joint,
    /// Which of its limits.
    pub kind: LimitKind,
}

/// One planned stretch of a cutting move.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedMove {
    /// Index of the operation.
    pub operation: usize,
    /// Index of the move in its operation.
    pub move_index: usize,
    /// First line of the stretch.
    pub first_line: u64,
    /// Last line of the stretch.
    pub last_line: u64,
    /// When it starts in the program, s.
    pub start_t: f64,
    /// When it ends, s.
    pub end_t: f64,
    /// Its programmed length (the CL data's lines and arcs), mm.
    pub length_mm: f64,
    /// The highest programmed feed of the stretch, mm/s.
    pub feed_mm_s: f64,
    /// The programmed feed along the stretch's arc length, mm/s: the schedule keeps within
    /// the feed in force at every point.
    pub feeds: FeedSteps,
    /// Lines where the file gives no feed per minute, planned at the default feed.
    pub default_feed_lines: Vec<u64>,
    /// The lowest feed of the schedule away from the start and stop ramps (of the highest
    /// programmed feed), mm/s: below the lowest programmed feed only where the joint limits
    /// slow the tool.
    pub min_feed_mm_s: f64,
    /// Where the schedule is slowest away from the ramps, and the joint limit that holds it
    /// there; `None` for a stretch too short to leave its ramps.
    pub slowest: Option<SlowPoint>,
    /// Singular domains corrected in it.
    pub domains_corrected: usize,
    /// Singular domains left in it: the correction could not clear them ([`crate::path::Correction::unresolved`]).
    pub domains_left: Vec<DomainFinding>,
    /// The tolerance the plan must hold about the programmed path.
    pub tolerance: FitTolerance,
    /// The deviation of the fitted splines from the programmed path, before the correction.
    pub fit_deviation: FitDeviation,
    /// Whether the fit holds its share ([`crate::cam::segments::FIT_SHARE`]) of the tolerance:
    /// what it aims for, leaving the rest to the joint motion. Not part of the verdict
    /// ([`PlannedMove::within_tolerance`]): a fit beyond its share whose planned tip keeps
    /// the tolerance is within it.
    pub fit_within_tolerance: bool,
    /// The largest angle between the corrected path's axis and the programmed axis, rad: the
    /// correction's change of the tool axis (with the fit's own deviation).
    pub axis_change_rad: f64,
    /// The share of the programmed feed (and of the joint limits) the plan slowed to, so that
    /// the tip keeps within the tolerance between control samples; 1 when it did not.
    pub feed_scale: f64,
    /// How long the stretch would take within the joints' speed and acceleration limits
    /// alone, s: its own duration on a machine without jerk limits; on one with them, that of
    /// the stretch planned without them (slowed for the tolerance as it needs).
    pub accel_only_s: f64,
    /// The period at which the planned tip was followed between control samples (the
    /// simulation period), s.
    pub deviation_period_s: f64,
    /// The largest distance of the planned tip (forward kinematics of the joints interpolated
    /// between control samples) from the programmed path, mm: by the full simulation when
    /// simulated, else by [`crate::motion::programmed_deviation`]'s upper bound.
    pub max_deviation_mm: f64,
    /// The largest angle of the planned tool axis from the programmed axis, rad (the
    /// correction's change included).
    pub max_axis_deviation_rad: f64,
    /// The largest angle of the planned tool axis from the corrected path's axis at the same
    /// instant, rad: the motion's own axis error, which with the fit's must keep within the
    /// axis tolerance (the correction's turn is reported, not a tolerance breach).
    pub max_axis_following_rad: f64,
}

impl PlannedMove {
    /// Whether the plan keeps to the programmed path: the planned tip within the chord
    /// tolerance, and the planned axis within the axis tolerance of the programmed axis
    /// wherever the correction leaves it (the fit's axis deviation and the motion's own,
    /// added: a bound by the triangle inequality). The one verdict: the fit's share of the
    /// tolerance ([`crate::cam::segments::FIT_SHARE`]) is what the fit aims for, not a second
    /// threshold; the planned tip's deviation includes the fit's.
    ///
    /// ```
    /// use trimule::cam::{CamJob, CamSettings, auto_placement};
    /// use trimule::formats::read_cl_csv;
    /// let program = read_cl_csv(b"x,y,z,i,j,k\n0,0,0,0.1,0,1\n50,0,0,0.1,0,1\n50,50,0,0.1,0,1\n")?;
    /// let robot = trimule::TriMule::default();
    /// let (frame, settings) = (auto_placement(&robot, &program), CamSettings::default());
    /// let plan = CamJob::new(&robot, &program, &frame, &settings).plan(true).unwrap();
    /// assert_eq!(plan.moves.len(), 2); // split at the corner
    /// assert!(plan.moves.iter().all(|m| m.within_tolerance()));
    /// assert!((plan.moves[0].length_mm - 50.0).abs() < 1e-9);
    /// # Ok::<(), trimule::formats::ParseError>(())
    /// ```
    #[must_use]
    pub fn within_tolerance(&self) -> bool {
        self.within_tolerance_with(0.0)
    }

    /// [`PlannedMove::within_tolerance`] with the tip `extra_mm` farther from the planned
    /// samples than the plan put it (what a joint program's blocks add,
    /// [`PlanSummary::block_deviation`]): the one predicate of the tolerance verdict.
    #[must_use]
    pub fn within_tolerance_with(&self, extra_mm: f64) -> bool {
        self.tip_within_tolerance(extra_mm) && self.axis_within_tolerance()
    }

    /// Whether the tip keeps its tolerance: the planned tip, `extra_mm` farther (what a joint
    /// program's blocks add, [`crate::cam::plan::block_deviation`]), within the chord tolerance
    /// (the figure [`PlanSummary::tolerance_breaches`] gives against the same number).
    ///
    /// ```
    /// # use trimule::cam::{CamJob, CamSettings, auto_placement};
    /// # use trimule::formats::read_cl_csv;
    /// # let program = read_cl_csv(b"x,y,z,i,j,k\n0,0,0,0.1,0,1\n50,0,0,0.1,0,1\n")?;
    /// # let robot = trimule::TriMule::default();
    /// # let (frame, settings) = (auto_placement(&robot, &program), CamSettings::default());
    /// let m = &CamJob::new(&robot, &program, &frame, &settings).plan(false).unwrap().moves[0];
    /// assert!(m.tip_within_tolerance(0.0) && !m.tip_within_tolerance(m.tolerance.tip_mm));
    /// # Ok::<(), trimule::formats::ParseError>(())
    /// ```
    #[must_use]
    pub fn tip_within_tolerance(&self, extra_mm: f64) -> bool {
        self.max_deviation_mm + extra_mm <= self.tolerance.tip_mm
    }

    /// Whether the tool axis keeps its tolerance: the fit's and the motion's own axis
    /// deviation together within the axis tolerance.
    #[must_use]
    pub fn axis_within_tolerance(&self) -> bool {
        self.fit_deviation.axis_rad + self.max_axis_following_rad <= self.tolerance.axis_rad
    }
}

/// A whole program as joint motion with its samples kept: what [`crate::cam::job::CamJob::plan`] collects of
/// [`crate::cam::job::CamJob::plan_streamed`]. The summary's fields read through it (`plan.moves`).
#[derive(Debug, Clone, PartialEq)]
pub struct ProgramPlan {
    /// The joint commands at the control period, from the first point to the last.
    pub samples: Vec<(f64, Joints)>,
    /// What the plan found besides.
    pub summary: PlanSummary,
}

impl std::ops::Deref for ProgramPlan {
    type Target = PlanSummary;
    fn deref(&self) -> &PlanSummary {
        &self.summary
    }
}

/// What a plan found, without its samples: all that a streamed plan keeps
/// ([`crate::cam::job::CamJob::plan_streamed`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanSummary {
    /// The cutting stretches, in order.
    pub moves: Vec<PlannedMove>,
    /// How many joint-space rapids join them.
    pub rapids: usize,
    /// The joint limits over the whole motion (across the joins of its windows): the peaks
    /// and the count of every sample, the first [`LISTED_SAMPLES`] violations.
    pub limits: LimitReport,
    /// Stretches left out of the motion: a singular domain the correction could not clear
    /// made their joint motion impossible. The rapids join the stretches around them.
    pub not_planned: Vec<NotPlanned>,
    /// The first [`LISTED_SAMPLES`] samples outside the robot's reach (a leg beyond its
    /// stroke, a joint not finite), in time order.
    pub out_of_reach: Vec<SampleFinding>,
    /// How many samples are outside the robot's reach in all.
    pub samples_out_of_reach: usize,
    /// How many samples the motion has.
    pub sample_count: usize,
    /// The time of its last sample (the cycle time), s.
    pub duration_s: f64,
    /// On a machine with jerk limits (whose motion is jerk-limited), the cycle time the same
    /// program would take within the speed and acceleration limits alone, s: every stretch
    /// planned without the jerk limits and the trapezoidal rapids between them.
    pub accel_only_s: Option<f64>,
    /// How much of it the tool stands still where the program dwells, s: each dwell held for
    /// whole control periods, rounded up.
    pub dwell_s: f64,
    /// The tapping and boring cycles planned, by their lines: the controller must synchronise
    /// (or stop) the spindle there ([`PlanSummary::spindle_notes`]).
    pub spindle: Vec<SpindleCycle>,
    /// The joint program's blocks, when the plan was asked for them.
    pub blocks: Option<BlockSummary>,
}

/// The joint program's blocks of a streamed plan, merged window by window
/// ([`crate::cam::plan::merge_blocks`] of each window's samples and moves).
#[derive(Debug, Clone, PartialEq)]
pub struct BlockSummary {
    /// How many blocks there are.
    pub count: usize,
    /// The merge tolerance asked for (mm for the legs, degrees for the wrist).
    pub asked: f64,
    /// The lowest merge tolerance a window's blocks were merged within: `asked` where no
    /// window had to merge less.
    pub lowest: f64,
    /// The highest merge tolerance a window's blocks were merged within: below `asked` where
    /// every window had to merge less.
    pub highest: f64,
    /// How far the blocks take the tip from the planned samples, per move, mm.
    pub deviation: Vec<f64>,
}

/// The joint program's blocks as [`crate::cam::plan::merge_blocks`] chose them.
#[derive(Debug, Clone, PartialEq)]
pub struct MergedBlocks {
    /// The merge tolerance they were merged within (mm for the legs, degrees for the wrist).
    pub merge_tolerance: f64,
    /// The blocks, as (first, last) sample indices.
    pub blocks: Vec<(usize, usize)>,
    /// How far they take the tip from the planned samples, per move, mm.
    pub deviation: Vec<f64>,
}

/// [`crate::cam::plan::merge_blocks`] lowers the merge tolerance in proportion this many
/// times before it merges nothing.
pub const MERGE_ROUNDS: usize = 4;

/// A stretch left out of a plan, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct NotPlanned {
    /// First line of the stretch.
    pub first_line: u64,
    /// Last line of the stretch.
    pub last_line: u64,
    /// The singular domains left in it.
    pub domains_left: Vec<DomainFinding>,
    /// Why its motion could not be planned.
    pub reason: String,
}

/// At most this many samples outside the robot's reach, and violations of the joint limits,
/// are kept in a [`PlanSummary`].
pub const LISTED_SAMPLES: usize = 10;

/// A planned sample the robot cannot take: every sample is checked before anything is written.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleFinding {
    /// Its time, s.
    pub t: f64,
    /// The lines of the stretch it belongs to, or of the stretch the rapid it belongs to leads
    /// to.
    pub lines: (u64, u64),
    /// What is wrong.
    pub problem: KinematicsError,
}

impl PlanSummary {
    /// Whether the robot can run the motion as planned: every sample within the stroke and
    /// every joint within its speed and acceleration limits. A safe plan may still be
    /// incomplete ([`PlanSummary::is_complete`]).
    ///
    /// ```
    /// use trimule::cam::{CamJob, auto_placement};
    /// use trimule::formats::read_cl_csv;
    /// let program = read_cl_csv(b"x,y,z,i,j,k\n0,0,0,0.1,0,1\n5,0,0,0.1,0,1\n")?;
    /// let (robot, settings) = (trimule::TriMule::default(), trimule::CamSettings::default());
    /// let frame = auto_placement(&robot, &program);
    /// let plan = CamJob::new(&robot, &program, &frame, &settings).plan(false).unwrap();
    /// assert!(plan.is_safe() && plan.is_complete());
    /// # Ok::<(), trimule::formats::ParseError>(())
    /// ```
    #[must_use]
    pub fn is_safe(&self) -> bool {
        self.samples_out_of_reach == 0 && self.limits.samples_in_violation == 0
    }

    /// Whether the plan carries out the whole program: no singular domain left, no stretch
    /// left out.
    #[must_use]
    pub fn is_complete(&self) -> bool {
        self.not_planned.is_empty() && self.moves.iter().all(|m| m.domains_left.is_empty())
    }

    /// Whether every stretch keeps to the programmed path as written: with what the joint
    /// program's blocks add, when the plan has them ([`PlanSummary::move_within_tolerance`]).
    #[must_use]
    pub fn within_tolerance(&self) -> bool {
        (0..self.moves.len()).all(|k| self.move_within_tolerance(k))
    }

    /// What the joint program's blocks add to move `k`'s tip deviation, mm: 0 for a plan
    /// without blocks.
    #[must_use]
    pub fn block_deviation(&self, k: usize) -> f64 {
        self.blocks.as_ref().and_then(|b| b.deviation.get(k)).copied().unwrap_or(0.0)
    }

    /// Whether move `k` keeps its tolerance as written, the blocks' deviation included
    /// ([`PlannedMove::within_tolerance_with`]).
    #[must_use]
    pub fn move_within_tolerance(&self, k: usize) -> bool {
        self.moves[k].within_tolerance_with(self.block_deviation(k))
    }

    /// Whether the plan may be run as it is and does what the program asks: safe, complete
    /// and within its tolerance (what exit status 0 promises).
    #[must_use]
    pub fn is_clean(&self) -> bool {
        self.is_safe() && self.is_complete() && self.within_tolerance()
    }

    /// How move `k` leaves its tolerance, in words: the tip, the joint program's blocks, the
    /// tool axis; empty where it keeps it.
    #[must_use]
    pub fn tolerance_breaches(&self, k: usize) -> Vec<String> {
        let m = &self.moves[k];
        let mut found = Vec::new();
        let (tolerance, fit, blocks) = (m.tolerance, m.fit_deviation, self.block_deviation(k));
        if !m.tip_within_tolerance(0.0) {
            found.push(format!(
                "the tip leaves the programmed path by {} mm (fit {} mm), beyond {} mm",
                Against(m.max_deviation_mm, tolerance.tip_mm),
                Mm(fit.tip_mm),
                tolerance.tip_mm
            ));
        } else if !m.tip_within_tolerance(blocks) {
            found.push(format!(
                "the joint program's blocks (merged within --program-tolerance) take the tip {} mm from the planned samples, {} mm from the programmed path with the plan's {} mm, beyond {} mm",
                Mm(blocks),
                Against(m.max_deviation_mm + blocks, tolerance.tip_mm),
                Mm(m.max_deviation_mm),
                tolerance.tip_mm
            ));
        }
        if !m.axis_within_tolerance() {
            found.push(format!(
                "the tool axis strays {} rad from the programmed axis (fit {} rad, motion {} rad), beyond {} rad",
                Sig(fit.axis_rad + m.max_axis_following_rad),
                Sig(fit.axis_rad),
                Sig(m.max_axis_following_rad),
                tolerance.axis_rad
            ));
        }
        found
    }

    /// What a safe plan leaves undone, a line each, for its files' headers: the singular
    /// domains left and the stretches left out (`INCOMPLETE`), the moves outside their
    /// tolerance (`OUTSIDE THE TOLERANCE`). Every sample is safe to run, but the part is not
    /// cut as programmed.
    #[must_use]
    pub fn shortfalls(&self) -> Vec<String> {
        let mut lines = Vec::new();
        for m in &self.moves {
            for d in &m.domains_left {
                lines.push(format!(
                    "INCOMPLETE: singular domain left uncorrected at lines {}-{} (moved through at the feed the joint limits allow){}",
                    d.first_line,
                    d.last_line,
                    d.hole_note().map_or_else(String::new, |note| format!(": {note}"))
                ));
            }
        }
        for n in &self.not_planned {
            lines.push(format!(
                "INCOMPLETE: lines {}-{} not planned (a singular domain could not be cleared); the rapids go around them{}",
                n.first_line,
                n.last_line,
                n.domains_left
                    .iter()
                    .find_map(DomainFinding::hole_note)
                    .map_or_else(String::new, |note| format!("; {note}"))
            ));
        }
        for (k, m) in self.moves.iter().enumerate().filter(|(k, _)| !self.move_within_tolerance(*k))
        {
            lines.push(format!(
                "OUTSIDE THE TOLERANCE: lines {}-{}: {}",
                m.first_line,
                m.last_line,
                self.tolerance_breaches(k).join("; ")
            ));
        }
        lines
    }

    /// What the controller must do of the spindle for the motion ([`spindle_notes`] of
    /// [`PlanSummary::spindle`]): the tapping and boring cycles planned, by their lines.
    #[must_use]
    pub fn spindle_notes(&self) -> Vec<String> {
        spindle_notes(&self.spindle)
    }

    /// What the joint program's header says the motion is: where it came from, its timing,
    /// the placement, what the controller must do of the spindle
    /// ([`PlanSummary::spindle_notes`]) and its [`PlanSummary::shortfalls`].
    #[must_use]
    pub fn program_about(&self, source: &str, placement: &Placement, period: f64) -> Vec<String> {
        let mut about = vec![
            format!("joint program of {source}"),
            format!("one block every {period} s; feed scheduled within the joint limits"),
            format!("placement {}", placement.describe()),
        ];
        about.extend(self.spindle_notes());
        about.extend(self.shortfalls());
        about
    }

    /// The joint program's header ([`JointProgram::header`]): [`PlanSummary::program_about`],
    /// the merge tolerance its blocks keep ([`BlockSummary::merged_within`], else the one
    /// `program`'s settings ask for) and the machine's `configuration` (its TOML).
    ///
    /// ```
    /// use trimule::Robot;
    /// use trimule::cam::{CamJob, CamOptions};
    /// use trimule::formats::{JointProgram, ProgramSettings};
    /// let machine = trimule::Machine::default();
    /// let placed = CamOptions::default().read(Some("a.csv"), b"x,y,z,i,j,k\n0,0,0,0.1,0,1\n20,0,0,0.1,0,1\n", &machine)?;
    /// let settings = CamOptions::default().settings()?;
    /// let plan = CamJob::new(&machine, &placed.program, &placed.placement.frame, &settings).plan(false).unwrap();
    /// let (blocks, config) = (ProgramSettings::default(), machine.config().to_toml_string());
    /// let program = JointProgram::new(machine.machine(), &blocks);
    /// let header = plan.program_header(&program, "a.csv", &placed.placement, 0.01, &config);
    /// assert!(header[0].ends_with(": joint program of a.csv"));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn program_header(
        &self,
        program: &JointProgram<'_>,
        source: &str,
        placement: &Placement,
        period: f64,
        configuration: &str,
    ) -> Vec<String> {
        let merged = self.blocks.as_ref().map(BlockSummary::merged_within);
        let about = self.program_about(source, placement, period);
        program.header(&about, merged.as_deref(), configuration)
    }
}

impl BlockSummary {
    /// The merge tolerance the blocks keep, for the program's header: one number where every
    /// window was merged within the same, else the range.
    ///
    /// ```
    /// use trimule::cam::BlockSummary;
    /// let b = BlockSummary { count: 3, asked: 0.001, lowest: 0.0005, highest: 0.001, deviation: vec![] };
    /// assert_eq!(b.merged_within(), "0.0005 to 0.001");
    /// ```
    #[must_use]
    pub fn merged_within(&self) -> String {
        if self.lowest == self.highest {
            self.lowest.to_string()
        } else {
            format!("{} to {}", self.lowest, self.highest)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A planned stretch whose fit strays `fit` mm and whose planned tip strays `tip` mm, of a
    /// tolerance of 0.01 mm.
    fn planned(fit: f64, tip: f64) -> PlannedMove {
        PlannedMove {
            operation: 0,
            move_index: 0,
            first_line: 4,
            last_line: 76,
            start_t: 0.0,
            end_t: 2.35,
            length_mm: 37.7,
            feed_mm_s: 16.7,
            feeds: FeedSteps::constant(16.7),
            default_feed_lines: Vec::new(),
            min_feed_mm_s: 16.7,
            slowest: None,
            domains_corrected: 0,
            domains_left: Vec::new(),
            tolerance: FitTolerance { tip_mm: 0.01, axis_rad: 1e-3 },
            fit_deviation: FitDeviation { tip_mm: fit, axis_rad: 0.0 },
            fit_within_tolerance: fit <= 0.005,
            axis_change_rad: 0.0,
            feed_scale: 1.0,
            accel_only_s: 2.35,
            deviation_period_s: 1e-3,
            max_deviation_mm: tip,
            max_axis_deviation_rad: 0.0,
            max_axis_following_rad: 0.0,
        }
    }

    fn summary(m: PlannedMove) -> PlanSummary {
        PlanSummary {
            moves: vec![m],
            rapids: 0,
            limits: crate::motion::check_joint_limits(&[], 0.01, &JOINT_LIMITS),
            not_planned: Vec::new(),
            out_of_reach: Vec::new(),
            samples_out_of_reach: 0,
            sample_count: 236,
            duration_s: 2.35,
            blocks: None,
            dwell_s: 0.0,
            spindle: Vec::new(),
            accel_only_s: None,
        }
    }

    const JOINT_LIMITS: crate::robot::JointLimits =
        crate::robot::JointLimits { speed: [1.0; 5], accel: [1.0; 5], jerk: None };

    #[test]
    fn the_verdict_is_the_planned_tip_against_the_tolerance_and_says_so() {
        // The issue's spiral ramp: a fit a hair over its share, the tip within the tolerance.
        let ramp = summary(planned(0.0053, 0.0087));
        assert!(!ramp.moves[0].fit_within_tolerance);
        assert!(ramp.within_tolerance() && ramp.shortfalls().is_empty());
        // Over it, by a little: the figure reads over the threshold it is compared with.
        let over = summary(planned(0.0053, 0.010_004));
        assert!(!over.within_tolerance());
        assert_eq!(
            over.tolerance_breaches(0),
            ["the tip leaves the programmed path by 0.010004 mm (fit 0.0053 mm), beyond 0.01 mm"]
        );
    }
}
