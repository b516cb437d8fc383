//! The joint program's blocks of a plan: merged within the merge tolerance, lowered where a
//! stretch needs it to keep its tolerance, and what they take the tip from the planned samples.

use crate::cam::error::CamError;
use crate::cam::plan::{MERGE_ROUNDS, MergedBlocks, PlannedMove};
use crate::formats::{JointProgram, ProgramSettings};
use crate::motion::MotionError;
use crate::robot::{Joints, Robot};

/// The blocks of the joint program `settings` asks for over `samples` (of the stretches
/// `moves`, in order), with the merge tolerance lowered where needed ([`MERGE_ROUNDS`] times
/// in proportion to what each move has left of its tolerance, then to zero: a block per
/// sample) so that every move keeps its tip tolerance as written: the plan's deviation and
/// the blocks' ([`block_deviation`]) add up to within it. A move already outside its tolerance
/// asks nothing of the merge.
///
/// # Errors
/// As [`block_deviation`].
///
/// ```
/// use trimule::cam::{CamJob, auto_placement, merge_blocks};
/// use trimule::formats::{ProgramSettings, read_cl_csv};
/// let program = read_cl_csv(b"x,y,z,i,j,k\n0,0,0,0.1,0,1\n20,0,0,0.1,0.2,1\n")?;
/// let (robot, settings) = (trimule::TriMule::default(), trimule::CamSettings::default());
/// let frame = auto_placement(&robot, &program);
/// let plan = CamJob::new(&robot, &program, &frame, &settings).plan(false).unwrap();
/// let loose = ProgramSettings { merge_tolerance: 0.05, ..ProgramSettings::default() };
/// let merged = merge_blocks(&robot, &plan.samples, &plan.moves, &loose).unwrap();
/// assert!(merged.merge_tolerance < 0.05);
/// let m = &plan.moves[0];
/// assert!(m.max_deviation_mm + merged.deviation[0] <= m.tolerance.tip_mm);
/// # Ok::<(), trimule::formats::ParseError>(())
/// ```
pub fn merge_blocks<R: Robot>(
    robot: &R,
    samples: &[(f64, Joints)],
    moves: &[PlannedMove],
    settings: &ProgramSettings,
) -> Result<MergedBlocks, CamError> {
    merge_blocks_seeded(robot, samples, moves, settings, &mut (robot.home(), robot.home()))
}

/// [`merge_blocks`] with forward kinematics seeded at `seeds` (on the samples, on the
/// blocks), left where the chosen blocks' measure ended: a motion merged in pieces is
/// measured as if whole.
pub(super) fn merge_blocks_seeded<R: Robot>(
    robot: &R,
    samples: &[(f64, Joints)],
    moves: &[PlannedMove],
    settings: &ProgramSettings,
    seeds: &mut (R::Passive, R::Passive),
) -> Result<MergedBlocks, CamError> {
    let mut merge_tolerance = settings.merge_tolerance;
    let mut round = 0;
    loop {
        let settings = ProgramSettings { merge_tolerance, ..settings.clone() };
        let blocks = JointProgram::new(robot.machine(), &settings).blocks(samples);
        let mut ended = *seeds;
        let deviation = block_deviation_seeded(robot, samples, moves, &blocks, &mut ended)?;
        // The share of each move's remaining tolerance its blocks take.
        let worst = moves
            .iter()
            .zip(&deviation)
            .filter(|(m, _)| m.within_tolerance())
            .map(|(m, &d)| d / (m.tolerance.tip_mm - m.max_deviation_mm))
            .fold(0.0, f64::max);
        if worst <= 1.0 || merge_tolerance == 0.0 {
            *seeds = ended;
            return Ok(MergedBlocks { merge_tolerance, blocks, deviation });
        }
        // The blocks' deviation grows with the merge tolerance about linearly, but in steps of
        // whole samples: where that does not bring it within the tolerance in as many rounds,
        // every sample is a block of its own, which the program runs exactly.
        merge_tolerance = if round == MERGE_ROUNDS { 0.0 } else { merge_tolerance * 0.9 / worst };
        round += 1;
    }
}

/// How far, per move of `moves` (the stretches `samples` carry, in order), a joint program
/// that runs the samples as `blocks` (index ranges whose joints it moves linearly in time,
/// [`JointProgram::blocks`]) takes the tip from the planned samples, mm: forward
/// kinematics of the block's joints against the sample's at every sample a block passes
/// over. The program's joints differ from the samples' own linear interpolation piecewise
/// linearly in time, so the largest joint difference is at a sample; the program keeps a
/// move's tolerance when this and the move's `max_deviation_mm` add up to within it (the
/// triangle inequality).
///
/// # Errors
/// [`CamError::Motion`] where forward kinematics fails (a block's joints the robot cannot
/// take).
///
/// ```
/// use trimule::cam::{CamJob, auto_placement, block_deviation};
/// use trimule::Robot;
/// use trimule::formats::{JointProgram, ProgramSettings, read_cl_csv};
/// let program = read_cl_csv(b"x,y,z,i,j,k\n0,0,0,0.1,0,1\n20,0,0,0.1,0.2,1\n")?;
/// let (robot, settings) = (trimule::TriMule::default(), trimule::CamSettings::default());
/// let frame = auto_placement(&robot, &program);
/// let plan = CamJob::new(&robot, &program, &frame, &settings).plan(false).unwrap();
/// let each = |tolerance| {
///     let settings = ProgramSettings { merge_tolerance: tolerance, ..ProgramSettings::default() };
///     let blocks = JointProgram::new(robot.machine(), &settings).blocks(&plan.samples);
///     block_deviation(&robot, &plan.samples, &plan.moves, &blocks).unwrap()[0]
/// };
/// assert_eq!(each(0.0), 0.0); // one block per sample
/// assert!(each(0.03) > each(0.01) && each(0.01) > 0.0); // wider blocks, farther off
/// # Ok::<(), trimule::formats::ParseError>(())
/// ```
pub fn block_deviation<R: Robot>(
    robot: &R,
    samples: &[(f64, Joints)],
    moves: &[PlannedMove],
    blocks: &[(usize, usize)],
) -> Result<Vec<f64>, CamError> {
    block_deviation_seeded(robot, samples, moves, blocks, &mut (robot.home(), robot.home()))
}

/// [`block_deviation`] with forward kinematics seeded at `seeds`, left where it ended.
fn block_deviation_seeded<R: Robot>(
    robot: &R,
    samples: &[(f64, Joints)],
    moves: &[PlannedMove],
    blocks: &[(usize, usize)],
    seeds: &mut (R::Passive, R::Passive),
) -> Result<Vec<f64>, CamError> {
    let mut worst = vec![0.0f64; moves.len()];
    let (on_samples, on_blocks) = seeds;
    let mut m = 0;
    for &(first, last) in blocks {
        let ((t0, a), (t1, b)) = (samples[first], samples[last]);
        for &(t, joints) in &samples[first + 1..last] {
            while m < moves.len() && moves[m].end_t < t {
                m += 1;
            }
            // Rapids between the moves are not cut: no tolerance there.
            let Some(cutting) = moves.get(m).filter(|mv| t >= mv.start_t) else {
                continue;
            };
            let alpha = (t - t0) / (t1 - t0);
            let line = a.lerp(&b, alpha);
            let fk = |q: &Joints, seed: &R::Passive| {
                robot.forward(q, seed).map_err(|source| CamError::Motion {
                    first_line: cutting.first_line,
                    last_line: cutting.last_line,
                    source: MotionError::Kinematics { t, source },
                })
            };
            let sample = fk(&joints, on_samples)?;
            let run = fk(&line, on_blocks)?;
            (*on_samples, *on_blocks) = (sample.passive, run.passive);
            worst[m] = worst[m].max((sample.pose.tip() - run.pose.tip()).norm());
        }
    }
    Ok(worst)
}
