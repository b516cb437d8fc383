//! The work a job will do, estimated from the chords and feeds of the program before any
//! sampling, and checked against [`CamSettings::max_samples`]: an absurd feed or point is an
//! error naming it, not hours of work or an exhausted memory.

use crate::cam::error::CamError;
use crate::cam::feeds::StretchFeeds;
use crate::cam::segments::PathSegment;
use crate::cam::settings::CamSettings;
use crate::formats::ClProgram;
use crate::math::Sig;
use crate::motion::{FeedProfile as _, Trapezoid};
use crate::path::scan_evaluations;
use crate::robot::{Robot, cone_angle};

/// What a job on a program will sample, estimated before it starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkEstimate {
    /// Path samples the singular scan evaluates over all stretches: of each stretch's `m`
    /// (Eq. 28), those where its CL points may come near the singular direction, and one per
    /// leap of the scan elsewhere ([`crate::path::scan_evaluations`]).
    pub path_samples: f64,
    /// Control samples of the motion at the programmed feeds over all stretches (each span
    /// at its feed, each stretch at least a trapezoid at its highest feed and the path
    /// acceleration); the joint-limited schedule of `plan` can only be slower, and is bounded
    /// again when it is sampled.
    pub control_samples: f64,
}

/// Estimates the samples a job on `segments` will take and checks them against
/// `settings.max_samples`; `timed` jobs (check, plan) also sample the motion in time.
///
/// # Errors
/// [`CamError::TooMuchWork`] naming the stretch that asks the most and why: its length (and
/// the point furthest from the one before), or its feed.
///
/// ```
/// use trimule::cam::{estimate_work, path_segments};
/// use trimule::formats::read_cl_csv;
/// use trimule::robot::WorkpieceFrame;
/// let robot = trimule::TriMule::default();
/// let frame = WorkpieceFrame { rotation: nalgebra::Rotation3::identity(), offset: nalgebra::Vector3::zeros() };
/// let settings = trimule::CamSettings::default();
/// let slow = read_cl_csv(b"x,y,z,i,j,k,feed\n0,0,0,0,0,1,0.06\n1000,0,0,0,0,1,0.06\n")?;
/// let err = estimate_work(&robot, &slow, &path_segments(&slow, &frame, &settings).unwrap(), &settings, true).unwrap_err();
/// assert!(err.to_string().contains("a feed of 0.001 mm/s (0.06 mm/min)"), "{err}");
/// let far = read_cl_csv(b"x,y,z,i,j,k\n0,0,0,0,0,1\n9e5,0,0,0,0,1\n")?;
/// let err = estimate_work(&robot, &far, &path_segments(&far, &frame, &settings).unwrap(), &settings, false).unwrap_err();
/// assert!(err.to_string().contains("line 3 lies 900000 mm from the point before"), "{err}");
/// // 400 mm of path within reach and far from the singular direction: a few samples of the
/// // scan, not 10,000.
/// let far_from_singular = read_cl_csv(b"x,y,z,i,j,k\n-200,0,0,0,0.5,1\n200,0,0,0,0.5,1\n")?;
/// let placed = WorkpieceFrame { offset: nalgebra::Vector3::new(0.0, 0.0, 1350.0), ..frame };
/// let segments = path_segments(&far_from_singular, &placed, &settings).unwrap();
/// let work = estimate_work(&robot, &far_from_singular, &segments, &settings, false)?;
/// assert!(work.path_samples < 100.0, "{work:?}");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn estimate_work<R: Robot>(
    robot: &R,
    program: &ClProgram,
    segments: &[PathSegment],
    settings: &CamSettings,
    timed: bool,
) -> Result<WorkEstimate, CamError> {
    let mut tally = WorkTally::new(timed);
    for segment in segments {
        tally.add(robot, program, segment, settings);
    }
    tally.finish(program, settings, |k| Ok(std::borrow::Cow::Borrowed(&segments[k])))
}

/// [`estimate_work`] fed one segment at a time, so that a job can form its segments where it
/// works on them and drop them after.
pub(crate) struct WorkTally {
    timed: bool,
    estimate: WorkEstimate,
    /// Segments added.
    count: usize,
    /// The stretch asking the most of each kind, by its index, with its count.
    largest_path: Option<(usize, f64)>,
    largest_time: Option<(usize, f64)>,
}

impl WorkTally {
    pub(crate) fn new(timed: bool) -> Self {
        Self {
            timed,
            estimate: WorkEstimate { path_samples: 0.0, control_samples: 0.0 },
            count: 0,
            largest_path: None,
            largest_time: None,
        }
    }

    /// Segments added so far.
    pub(crate) fn count(&self) -> usize {
        self.count
    }

    /// Adds the next segment.
    pub(crate) fn add<R: Robot>(
        &mut self,
        robot: &R,
        program: &ClProgram,
        segment: &PathSegment,
        settings: &CamSettings,
    ) {
        let k = self.count;
        self.count += 1;
        if segment.poses.len() < 2 {
            self.add_time(k, dwell_samples(segment, settings));
            return;
        }
        let length = chords(segment).sum::<f64>();
        let nominal = settings.samples_estimate(segment.poses.len() - 1, length);
        let near = near_share(robot, segment, settings.correction.eps_threshold);
        let m = scan_evaluations(nominal, near);
        self.estimate.path_samples += m;
        if self.largest_path.is_none_or(|(_, n)| m > n) {
            self.largest_path = Some((k, m));
        }
        if self.timed {
            let feeds = segment.feeds(program, settings.default_feed);
            let n =
                duration(segment, length, &feeds, settings.path_accel) / settings.periods.control;
            self.add_time(k, n + dwell_samples(segment, settings));
        }
    }

    /// Adds `n` control samples of segment `k`, for a timed job.
    fn add_time(&mut self, k: usize, n: f64) {
        if self.timed && n > 0.0 {
            self.estimate.control_samples += n;
            if self.largest_time.is_none_or(|(_, most)| n > most) {
                self.largest_time = Some((k, n));
            }
        }
    }

    /// The estimate of the segments added, checked against the cap; `segment(k)` gives the
    /// `k`-th segment added again, to name it.
    pub(crate) fn finish<'s>(
        self,
        program: &ClProgram,
        settings: &CamSettings,
        segment: impl Fn(usize) -> Result<std::borrow::Cow<'s, PathSegment>, CamError>,
    ) -> Result<WorkEstimate, CamError> {
        let estimate = self.estimate;
        #[allow(clippy::cast_precision_loss)]
        let cap = settings.max_samples as f64;
        if let Some((k, m)) = self.largest_path.filter(|_| !(estimate.path_samples <= cap)) {
            let segment = segment(k)?;
            let (far, chord) = largest(chords(&segment));
            let line = program.points[segment.points[far + 1]].line;
            return Err(too_much(
                &segment,
                "path samples",
                estimate.path_samples,
                settings.max_samples,
                format!(
                    "{} mm of path (the point of line {line} lies {} mm from the point before) asks the singular scan for {} path samples",
                    Sig(chords(&segment).sum::<f64>()),
                    Sig(chord),
                    Sig(m)
                ),
            ));
        }
        if let Some((k, n)) = self.largest_time.filter(|_| !(estimate.control_samples <= cap)) {
            let segment = segment(k)?;
            return Err(too_much(
                &segment,
                "control samples",
                estimate.control_samples,
                settings.max_samples,
                time_cause(program, &segment, settings, n),
            ));
        }
        Ok(estimate)
    }
}

/// The spans between CL points whose tool axis may come within [`NEAR`] thresholds of the
/// singular direction, as a share of a stretch's samples (uniform in the parameter of Eq. 20,
/// so each span by the square root of its chord): from `eps` at both ends (Eq. 29) less the
/// most it can change along the span ([`Robot::singular_axis_rate`] for the singular axis, the
/// axis turn for the tool axis), both with the spline's rates taken [`RATE_MARGIN`] times the
/// chords'. The rest the scan leaps over.
fn near_share<R: Robot>(robot: &R, segment: &PathSegment, threshold: f64) -> f64 {
    let eps: Vec<Option<f64>> = segment
        .poses
        .iter()
        .map(|p| robot.singular_axis(p).ok().map(|n| cone_angle(&p.axis(), &n)))
        .collect();
    let (mut near, mut all) = (0.0, 0.0);
    for ((k, w), chord) in segment.poses.windows(2).enumerate().zip(chords(segment)) {
        let turn = cone_angle(&w[0].axis(), &w[1].axis()) * RATE_MARGIN;
        let far = eps[k].zip(eps[k + 1]).is_some_and(|(a, b)| {
            robot
                .singular_axis_rate(&w[0], &w[1], 1.0, chord * RATE_MARGIN, turn)
                .is_some_and(|rate| 0.5 * (a + b - turn - rate) > NEAR * threshold)
        });
        let weight = chord.sqrt();
        all += weight;
        if !far || !weight.is_finite() {
            near += weight;
        }
    }
    if all > 0.0 && all.is_finite() { near / all } else { 1.0 }
}

/// Where the tool axis may come this many thresholds near the singular direction, the scan
/// takes every sample: its leaps need twice the threshold of room.
const NEAR: f64 = 4.0;

/// The spline's rates of the tip and the tool axis between two CL points, against the chord
/// and the axis turn there, at most (what the estimate assumes).
const RATE_MARGIN: f64 = 2.0;

/// What in `segment` asks for its `n` control samples: its dwells, where they take half of
/// them or more, else the span that takes longest, with its feed.
fn time_cause(
    program: &ClProgram,
    segment: &PathSegment,
    settings: &CamSettings,
    n: f64,
) -> String {
    let period = settings.periods.control;
    let dwell = dwell_samples(segment, settings);
    if dwell >= n / 2.0 {
        return format!(
            "{} s of dwells at lines {}-{} stand still for {} control samples at {} s",
            Sig(segment.dwell_before_s + segment.dwell_after_s),
            segment.first_line,
            segment.last_line,
            Sig(dwell),
            Sig(period)
        );
    }
    let moving = n - dwell;
    let feeds = segment.feeds(program, settings.default_feed);
    // The span that takes longest names the feed to blame.
    let (slow, _) = largest(chords(segment).zip(&feeds.spans).map(|(c, f)| c / f));
    let feed = feeds.spans[slow];
    let line = program.points[segment.points[slow + 1]].line;
    format!(
        "{} mm, the span to line {line} at a feed of {} mm/s ({} mm/min), take {} s, {} control samples at {} s",
        Sig(chords(segment).sum::<f64>()),
        Sig(feed),
        Sig(feed * 60.0),
        Sig(moving * period),
        Sig(moving),
        Sig(period)
    )
}

/// The control samples of a segment's dwells, as a real number.
fn dwell_samples(segment: &PathSegment, settings: &CamSettings) -> f64 {
    let (before, after) = segment.dwell_samples(settings.periods.control);
    #[allow(clippy::cast_precision_loss)]
    let n = before.saturating_add(after) as f64;
    n
}

/// The index and value of the largest item, a NaN counting as the largest (it names the
/// corrupted number to blame).
fn largest(items: impl Iterator<Item = f64>) -> (usize, f64) {
    items
        .enumerate()
        .fold((0, 0.0), |best, (i, x)| if x > best.1 || x.is_nan() { (i, x) } else { best })
}

/// The error for a stretch whose `what` would exceed the cap, with its cause.
pub(crate) fn too_much(
    segment: &PathSegment,
    what: &'static str,
    estimate: f64,
    cap: usize,
    cause: String,
) -> CamError {
    CamError::TooMuchWork {
        first_line: segment.first_line,
        last_line: segment.last_line,
        what,
        estimate,
        cap,
        cause,
    }
}

/// The chords between a segment's consecutive tips, mm.
fn chords(segment: &PathSegment) -> impl Iterator<Item = f64> + '_ {
    segment.poses.windows(2).map(|w| {
        let d = w[1].tip() - w[0].tip();
        // Scaled, so that a chord of 1e200 mm is not infinite.
        let largest = d.amax();
        if largest > 0.0 { largest * (d / largest).norm() } else { 0.0 }
    })
}

/// The least time a stretch can take, s: no span faster than its feed, and the whole no
/// faster than a trapezoid at its highest feed. A lower bound, so that no program the cap
/// allows is refused; the schedule's own samples are counted again before they are taken.
fn duration(segment: &PathSegment, length: f64, feeds: &StretchFeeds, accel: f64) -> f64 {
    let at_feeds: f64 = chords(segment).zip(&feeds.spans).map(|(c, f)| c / f).sum();
    // A feed or acceleration the trapezoid refuses bounds nothing: the feeds' sum stands.
    let trapezoid =
        Trapezoid::try_new(length, feeds.highest(), accel).map_or(0.0, |p| p.duration());
    at_feeds.max(trapezoid)
}
