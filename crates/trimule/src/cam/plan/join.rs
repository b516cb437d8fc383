//! The motion joined window by window: each window's stretches joined to the motion before
//! by joint rapids, the tool standing still where the program dwells, its samples checked for
//! reach and the joint limits (across the joins too), its joint program blocks merged, and
//! handed to the sink.

use std::f64::consts::TAU;
use std::ops::ControlFlow;

use crate::cam::budget::too_much;
use crate::cam::error::CamError;
use crate::cam::holes::{SpindleCycle, spindle_cycles};
use crate::cam::plan::blocks::merge_blocks_seeded;
use crate::cam::plan::reach::{check_reach, with_lines};
use crate::cam::plan::stretch::Piece;
use crate::cam::plan::{
    BlockSummary, LISTED_SAMPLES, NotPlanned, PlanSink, PlanSummary, PlanWindow, PlannedMove,
};
use crate::cam::segments::PathSegment;
use crate::cam::settings::CamSettings;
use crate::formats::{ClProgram, ProgramSettings};
use crate::math::Sig;
use crate::motion::{CHECK_MARGIN, LimitChecker, joint_rapid, joint_rapid_duration};
use crate::robot::{Joint, JointLimits, Joints, KinematicsError, Robot};

/// The motion joined so far, window by window: what a plan keeps of it, and the last sample,
/// where the next window starts.
pub(super) struct Joined<'a, R: Robot> {
    robot: &'a R,
    program: &'a ClProgram,
    settings: &'a CamSettings,
    period: f64,
    blocks: Option<&'a ProgramSettings>,
    last: Option<(f64, Joints)>,
    /// The joints of the sample before `last`: where the motion came from.
    before_last: Option<Joints>,
    /// The limits a rapid plans for: the robot's at the schedules' limit fraction.
    rapid_limits: JointLimits,
    limits: LimitChecker<'a>,
    moves: Vec<PlannedMove>,
    rapids: usize,
    /// The motion's duration within the speed and acceleration limits alone, s (where the
    /// machine's jerk limits make the motion's own longer).
    accel_only_s: f64,
    not_planned: Vec<NotPlanned>,
    /// The first samples out of reach, with what is wrong.
    out_of_reach: Vec<(f64, KinematicsError)>,
    samples_out_of_reach: usize,
    sample_count: usize,
    merged: Option<BlockSummary>,
    /// Where forward kinematics of the blocks' measure left off.
    seeds: (R::Passive, R::Passive),
    /// The time the tool stood still so far, s.
    dwell_s: f64,
    /// The tapping and boring cycles planned so far.
    spindle: Vec<SpindleCycle>,
}

impl<'a, R: Robot> Joined<'a, R> {
    pub(super) fn new(
        robot: &'a R,
        program: &'a ClProgram,
        settings: &'a CamSettings,
        blocks: Option<&'a ProgramSettings>,
    ) -> Self {
        let (period, limit_fraction) = (settings.periods.control, settings.schedule.limit_fraction);
        Self {
            robot,
            program,
            settings,
            period,
            blocks,
            last: None,
            before_last: None,
            rapid_limits: robot.limits().scaled(limit_fraction),
            limits: LimitChecker::new(period, robot.limits(), LISTED_SAMPLES),
            moves: Vec::new(),
            rapids: 0,
            accel_only_s: 0.0,
            not_planned: Vec::new(),
            out_of_reach: Vec::new(),
            samples_out_of_reach: 0,
            sample_count: 0,
            merged: blocks.map(|s| BlockSummary {
                count: 0,
                asked: s.merge_tolerance,
                lowest: f64::INFINITY,
                highest: f64::NEG_INFINITY,
                deviation: Vec::new(),
            }),
            seeds: (robot.home(), robot.home()),
            dwell_s: 0.0,
            spindle: Vec::new(),
        }
    }

    /// Joins a window's stretches (`pieces`, planned from the first of `segments` on) to the
    /// motion, checks its samples and hands them to `sink`.
    pub(super) fn window(
        &mut self,
        segments: &[PathSegment],
        pieces: Vec<Result<Piece, CamError>>,
        sink: &mut PlanSink<'_>,
    ) -> Result<ControlFlow<()>, CamError> {
        let (robot, period) = (self.robot, self.period);
        let rapid_limits = self.rapid_limits;
        let rapid = Rapid {
            limits: &rapid_limits,
            period,
            before: self.before_last,
            // The samples joined before this window's (the last of them is carried).
            budget: Some((self.settings, self.sample_count.saturating_sub(1))),
        };
        let mut samples: Vec<(f64, Joints)> = self.last.into_iter().collect();
        let carried = samples.len();
        let first_move = self.moves.len();
        for (segment, piece) in segments.iter().zip(pieces) {
            let (mut joints, times, planned) = match piece? {
                Piece::Point(joints) => {
                    let mut to = [joints];
                    if let Some(&(_, previous)) = samples.last() {
                        nearest_branch(&previous, &mut to);
                        self.accel_only_s += accel_only_rapid(&previous, &to[0], robot.limits());
                    }
                    rapid.append(&mut samples, &mut self.rapids, to[0], robot.limits(), segment)?;
                    let (before, after) = segment.dwell_samples(period);
                    self.stand(&mut samples, before + after);
                    self.spindle_of(segment);
                    continue;
                }
                // Its dwell goes with it: the tool never gets there.
                Piece::Left(left) => {
                    self.not_planned.push(left);
                    continue;
                }
                Piece::Stretch { joints, times, planned } => (joints, times, planned),
            };
            if let Some(&(_, previous)) = samples.last() {
                nearest_branch(&previous, &mut joints);
                self.accel_only_s += accel_only_rapid(&previous, &joints[0], robot.limits());
                rapid.append(&mut samples, &mut self.rapids, joints[0], robot.limits(), segment)?;
                if let Some(next) = joints.get(1) {
                    rapid.hold_still(&mut samples, next, robot.limits());
                }
            }
            let (before, after) = segment.dwell_samples(period);
            if before > 0 {
                if samples.is_empty() {
                    samples.push((0.0, joints[0]));
                }
                self.stand(&mut samples, before);
            }
            self.accel_only_s += planned.accel_only_s;
            // The stretch's first sample is where the rapid ended; time runs on from there.
            let (start_t, skip) = samples.last().map_or((0.0, 0), |(t, _)| (*t, 1));
            samples.extend(times.iter().zip(&joints).skip(skip).map(|(t, j)| (start_t + t, *j)));
            let end_t = samples.last().map_or(0.0, |(t, _)| *t);
            self.moves.push(PlannedMove {
                start_t,
                end_t,
                first_line: segment.first_line,
                last_line: segment.last_line,
                ..*planned
            });
            self.stand(&mut samples, after);
            self.spindle_of(segment);
        }
        let new = &samples[carried..];
        let joints: Vec<Joints> = new.iter().map(|(_, j)| *j).collect();
        self.limits.push(&joints);
        self.samples_out_of_reach += check_reach(robot, new, &mut self.out_of_reach);
        self.sample_count += new.len();
        let moves = &self.moves[first_move..];
        // A plan found unsafe writes no program: its blocks would say nothing, and forward
        // kinematics of samples beyond reach need not converge.
        let unsafe_so_far = self.samples_out_of_reach > 0 || self.limits.samples_in_violation() > 0;
        let merged = match self.blocks {
            Some(settings) if !unsafe_so_far => {
                Some(merge_blocks_seeded(robot, &samples, moves, settings, &mut self.seeds)?)
            }
            _ => None,
        };
        if let (Some(m), Some(summary)) = (&merged, &mut self.merged) {
            summary.count += m.blocks.len();
            summary.lowest = summary.lowest.min(m.merge_tolerance);
            summary.highest = summary.highest.max(m.merge_tolerance);
            summary.deviation.extend_from_slice(&m.deviation);
        }
        self.before_last = samples.len().checked_sub(2).map(|k| samples[k].1).or(self.before_last);
        self.last = samples.last().copied();
        let blocks = merged.as_ref().map(|m| m.blocks.as_slice());
        Ok(sink(&PlanWindow { samples: &samples, carried, moves, blocks }))
    }

    /// The tool stands where the last sample is for `n` control periods (a dwell).
    fn stand(&mut self, samples: &mut Vec<(f64, Joints)>, n: usize) {
        let Some(&(t0, joints)) = samples.last().filter(|_| n > 0) else { return };
        #[allow(clippy::cast_precision_loss)]
        samples.extend((1..=n).map(|k| (t0 + k as f64 * self.period, joints)));
        #[allow(clippy::cast_precision_loss)]
        let held = n as f64 * self.period;
        self.dwell_s += held;
    }

    /// `segment` is planned: its tapping and boring cycles are run.
    fn spindle_of(&mut self, segment: &PathSegment) {
        spindle_cycles(self.program, segment.points.iter().copied(), &mut self.spindle);
    }

    pub(super) fn finish(self) -> PlanSummary {
        // A plan not safe to run writes no program: its blocks say nothing.
        let safe = self.samples_out_of_reach == 0 && self.limits.samples_in_violation() == 0;
        PlanSummary {
            out_of_reach: with_lines(self.out_of_reach, &self.moves),
            moves: self.moves,
            rapids: self.rapids,
            limits: self.limits.finish(),
            not_planned: self.not_planned,
            samples_out_of_reach: self.samples_out_of_reach,
            sample_count: self.sample_count,
            duration_s: self.last.map_or(0.0, |(t, _)| t),
            // The dwells stand as long either way.
            accel_only_s: self.robot.limits().jerk.map(|_| self.accel_only_s + self.dwell_s),
            dwell_s: self.dwell_s,
            spindle: self.spindle,
            blocks: self.merged.filter(|_| safe).map(|b| {
                // No window at all: nothing was merged below what was asked.
                let none = b.lowest > b.highest;
                BlockSummary {
                    lowest: if none { b.asked } else { b.lowest },
                    highest: if none { b.asked } else { b.highest },
                    ..b
                }
            }),
        }
    }
}

/// Moves the rotary joints of `joints` by whole turns so that they start on the branch
/// nearest `previous`, where the machine is: a rapid never turns them needlessly.
fn nearest_branch(previous: &Joints, joints: &mut [Joints]) {
    let first = joints[0];
    for j in joints {
        for r in Joint::ROTARY {
            j[r] += TAU * ((previous[r] - first[r]) / TAU).round();
        }
    }
}

/// How long a rapid from `from` to `to` takes within the speed and acceleration limits alone,
/// s: a trapezoid, as on a machine without jerk limits.
fn accel_only_rapid(from: &Joints, to: &Joints, limits: &JointLimits) -> f64 {
    joint_rapid_duration(from, to, &JointLimits { jerk: None, ..*limits })
}

/// How the motion is joined: the rapids' limits, the control period, and the joints of the
/// sample before the window's first (the motion before it, for the acceleration there).
struct Rapid<'l> {
    limits: &'l JointLimits,
    period: f64,
    before: Option<Joints>,
    /// The cap the joined motion's samples, a rapid's with them, keep within before a rapid
    /// is sampled (a rapid at a small limit fraction and a short period can take millions),
    /// and the samples joined before the window's.
    budget: Option<(&'l CamSettings, usize)>,
}

impl Rapid<'_> {
    /// Appends a joint rapid from the last sample to `to` (or starts the motion at `to`),
    /// planned for the rapids' limits, after the stand of [`Rapid::hold_still`] if it needs
    /// one.
    ///
    /// # Errors
    /// [`CamError::TooMuchWork`] when its samples would pass the cap, naming `segment`, the
    /// stretch it goes to.
    fn append(
        &self,
        samples: &mut Vec<(f64, Joints)>,
        rapids: &mut usize,
        to: Joints,
        limits: &JointLimits,
        segment: &PathSegment,
    ) -> Result<(), CamError> {
        let Some(&(_, from)) = samples.last() else {
            samples.push((0.0, to));
            return Ok(());
        };
        if let Some((settings, before)) = self.budget {
            // In the order of the motion, whatever the threads planning the stretches ahead.
            let duration = joint_rapid_duration(&from, &to, self.limits);
            let n = (duration / self.period).ceil();
            #[allow(clippy::cast_precision_loss)]
            let total = (before + samples.len()) as f64 + n;
            #[allow(clippy::cast_precision_loss)]
            if !(total <= settings.max_samples as f64) {
                let cause = format!(
                    "the joint rapid to it takes {} s ({} samples at {} s, at {} of the joint limits)",
                    Sig(duration),
                    Sig(n),
                    Sig(self.period),
                    Sig(settings.schedule.limit_fraction)
                );
                return Err(too_much(
                    segment,
                    "control samples",
                    total,
                    settings.max_samples,
                    cause,
                ));
            }
        }
        let steps = joint_rapid(&from, &to, self.limits, self.period);
        let Some(first) = steps.first() else { return Ok(()) };
        self.hold_still(samples, first, limits);
        *rapids += 1;
        let t0 = samples.last().map_or(0.0, |(t, _)| *t);
        #[allow(clippy::cast_precision_loss)]
        samples.extend(
            steps.into_iter().enumerate().map(|(k, j)| (t0 + (k + 1) as f64 * self.period, j)),
        );
        Ok(())
    }

    /// Where a motion from rest starts at the last sample, at rest (a stretch's end, a
    /// rapid's), and goes on to `next`: when the acceleration there would exceed a limit
    /// less [`CHECK_MARGIN`] (a stretch braking into a corner and the next leaving it the
    /// other way add their accelerations, up to twice the limit), the robot stands for one
    /// control period first. Each motion was checked as if at rest beyond its ends, so the
    /// two accelerations around the stand are each within the limits.
    fn hold_still(&self, samples: &mut Vec<(f64, Joints)>, next: &Joints, limits: &JointLimits) {
        let Some(&(t, here)) = samples.last() else { return };
        let Some(before) = samples.len().checked_sub(2).map(|k| samples[k].1).or(self.before)
        else {
            return;
        };
        let over = Joint::ALL.iter().any(|&joint| {
            let j = joint.index();
            let accel = (next[j] - 2.0 * here[j] + before[j]) / (self.period * self.period);
            accel.abs() > limits.accel[j] * (1.0 - CHECK_MARGIN)
        });
        if over {
            samples.push((t + self.period, here));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_join_where_two_motions_add_their_accelerations_stands_one_period() {
        let limits = JointLimits { speed: [1e3; 5], accel: [100.0; 5], jerk: None };
        let rapid = Rapid { limits: &limits, period: 0.01, before: None, budget: None };
        // Braking to rest at 80 % of the limit in the last period: 8e-3 mm.
        let step = 0.8 * 100.0 * 0.01 * 0.01;
        let (q0, q1) = (Joints([0.0; 5]), Joints([step, 0.0, 0.0, 0.0, 0.0]));
        let (onward, back) = (Joints([2.0 * step, 0.0, 0.0, 0.0, 0.0]), q0);
        let mut samples = vec![(0.0, q0), (0.01, q1)];
        // Going on the same way: no stand.
        rapid.hold_still(&mut samples, &onward, &limits);
        assert_eq!(samples.len(), 2);
        // Turning back at the same rate would make 160 % of the limit: a stand at q1.
        rapid.hold_still(&mut samples, &back, &limits);
        assert_eq!(samples.last(), Some(&(0.02, q1)));
        // Across windows the sample before comes from the window before.
        let carried = Rapid { before: Some(q0), ..rapid };
        let mut window = vec![(0.01, q1)];
        carried.hold_still(&mut window, &back, &limits);
        assert_eq!(window.len(), 2);
    }
}
