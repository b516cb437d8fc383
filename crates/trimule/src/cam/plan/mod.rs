//! `plan`: a whole program as one joint motion, stretch by stretch, joined by joint rapids,
//! planned a window of stretches at a time and handed on window by window.

mod blocks;
mod join;
mod reach;
mod stretch;
mod summary;

pub use blocks::{block_deviation, merge_blocks};
pub use summary::{
    BlockSummary, LISTED_SAMPLES, MERGE_ROUNDS, MergedBlocks, NotPlanned, PlanSummary, PlannedMove,
    ProgramPlan, SampleFinding, SlowPoint,
};

use std::ops::ControlFlow;
use std::sync::atomic::AtomicUsize;

use crate::cam::budget::estimate_work;
use crate::cam::context::Context;
use crate::cam::error::CamError;
use crate::cam::segments::{map_segments, path_segments, side_by_side};
use crate::formats::ProgramSettings;
use crate::progress::Progress;
use crate::robot::{Joints, Robot};

use join::Joined;
use reach::reject_unreachable;
use stretch::plan_segment;

/// Stretches in a window of the program: planned side by side on every thread, then joined in
/// order, checked and handed to the sink while the next window is planned
/// ([`crate::cam::job::CamJob::plan_streamed`]). The samples held at once are those of two
/// windows. The width is the same for any number of threads, since the joint program's blocks
/// cannot span two windows: the same program is the same bytes on every machine and for any
/// `--threads`.
pub const STRETCHES_PER_WINDOW: usize = 32;

/// One window of a streamed plan ([`crate::cam::job::CamJob::plan_streamed`]): the stretches of a window of
/// the program, joined to the motion before by rapids, every sample checked for reach and
/// every joint's speed and acceleration across the joins too (the window's last sample's
/// acceleration once the next window's first is known).
#[derive(Debug, Clone, Copy)]
pub struct PlanWindow<'a> {
    /// The window's samples: the last sample of the window before, where there is one (it
    /// begins the rapid or stretch that follows), then the window's own.
    pub samples: &'a [(f64, Joints)],
    /// How many of `samples` were handed over with the window before: 0 or 1.
    pub carried: usize,
    /// The stretches finished in the window.
    pub moves: &'a [PlannedMove],
    /// The joint program's blocks of the window as (first, last) indices into `samples`,
    /// when the plan was asked for them: a block never spans two windows, and the blocks of
    /// consecutive windows meet at the carried sample.
    pub blocks: Option<&'a [(usize, usize)]>,
}

impl PlanWindow<'_> {
    /// The samples not handed over before: the whole motion is these of every window, in
    /// order.
    ///
    /// ```
    /// use trimule::cam::PlanWindow;
    /// use trimule::robot::Joints;
    /// let samples = [(0.5, Joints::default()), (0.51, Joints::default())];
    /// let window = PlanWindow { samples: &samples, carried: 1, moves: &[], blocks: None };
    /// assert_eq!(window.new_samples(), &samples[1..]);
    /// ```
    #[must_use]
    pub fn new_samples(&self) -> &[(f64, Joints)] {
        &self.samples[self.carried..]
    }
}

/// What a streamed plan hands each window to: `Break` stops the plan after it.
pub type PlanSink<'s> = dyn FnMut(&PlanWindow<'_>) -> ControlFlow<()> + Send + 's;

/// The control samples of a stretch's dwells, before and after it, in all.
fn total((before, after): (usize, usize)) -> usize {
    before.saturating_add(after)
}

/// Tells `progress` of the stretches done in a window as of the whole program.
struct Offset<'a> {
    progress: &'a dyn Progress,
    first: usize,
    total: usize,
}

impl Progress for Offset<'_> {
    fn advance(&self, done: usize, _total: usize) {
        self.progress.advance(self.first + done, self.total);
    }
}

pub(crate) fn plan_program<R: Robot + Sync>(
    job: &Context<'_, R>,
    simulate: bool,
    blocks: Option<&ProgramSettings>,
    sink: &mut PlanSink<'_>,
) -> Result<PlanSummary, CamError> {
    let Context { robot, program, frame, settings, progress } = *job;
    let segments = path_segments(program, frame, settings)?;
    reject_unreachable(robot, program, &segments)?;
    estimate_work(robot, program, &segments, settings, true)?;
    // The stretches are planned side by side a window at a time, and joined in order while
    // the next window is planned; the control samples of their schedules, slower than the
    // estimate's programmed feed, are counted as they come, after those of the dwells.
    let sampled = AtomicUsize::new(
        segments.iter().map(|s| total(s.dwell_samples(settings.periods.control))).sum(),
    );
    let (total, width) = (segments.len(), STRETCHES_PER_WINDOW);
    let plan_window = |first: usize| {
        let progress = Offset { progress, first, total };
        map_segments(&segments[first..(first + width).min(total)], &progress, |segment| {
            plan_segment(robot, program, settings, simulate, segment, &sampled)
        })
    };
    let mut joined = Joined::new(robot, program, settings, blocks);
    let mut first = 0;
    let mut pieces = (total > 0).then(|| plan_window(0));
    while let Some(window) = pieces.take() {
        let next = first + width;
        let (after, flow) = side_by_side(
            || (next < total).then(|| plan_window(next)),
            || joined.window(&segments[first..], window, sink),
        );
        if flow?.is_break() {
            break;
        }
        (pieces, first) = (after, next);
    }
    Ok(joined.finish())
}
