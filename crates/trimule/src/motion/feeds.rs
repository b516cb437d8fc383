//! The programmed feed along a path: constant between the arc lengths where the program
//! changes it, so that a schedule holds every stretch to the feed in force there.

use crate::motion::MotionError;

/// A feed that steps along the arc length: `feeds[k]` holds on `(ends[k - 1], ends[k]]`
/// (the first from the start of the path), the last beyond its end as well. Where it steps,
/// the lower of the two feeds holds, so that a motion never passes a change of feed faster
/// than either side allows.
#[derive(Debug, Clone, PartialEq)]
pub struct FeedSteps {
    ends: Vec<f64>,
    feeds: Vec<f64>,
}

impl FeedSteps {
    /// One feed along the whole path, mm/s.
    ///
    /// ```
    /// let steps = trimule::motion::FeedSteps::constant(20.0);
    /// assert_eq!((steps.at(0.0), steps.at(1e9), steps.highest()), (20.0, 20.0, 20.0));
    /// assert!(steps.changes().is_empty());
    /// ```
    #[must_use]
    pub fn constant(feed: f64) -> Self {
        Self { ends: vec![f64::INFINITY], feeds: vec![feed] }
    }

    /// Feeds by the arc length where each stops holding: `(end_s, feed)` with `end_s`
    /// increasing; neighbours with the same feed merge, and the last feed holds beyond its end.
    ///
    /// # Errors
    /// [`MotionError::InvalidSettings`] for no steps, ends that do not increase, or a feed
    /// that is not finite and positive.
    ///
    /// ```
    /// use trimule::motion::FeedSteps;
    /// // A plunge at 2 mm/s for 5 mm, then 100 mm/s, then 100 again (merged), then 50.
    /// let steps = FeedSteps::from_ends(&[(5.0, 2.0), (20.0, 100.0), (30.0, 100.0), (40.0, 50.0)])?;
    /// assert_eq!(steps.changes(), &[5.0, 30.0]);
    /// assert_eq!((steps.at(1.0), steps.at(5.0), steps.at(6.0), steps.at(30.0), steps.at(99.0)), (2.0, 2.0, 100.0, 50.0, 50.0));
    /// assert_eq!((steps.lowest(), steps.highest()), (2.0, 100.0));
    /// # Ok::<(), trimule::motion::MotionError>(())
    /// ```
    pub fn from_ends(steps: &[(f64, f64)]) -> Result<Self, MotionError> {
        let invalid = |reason: &str| MotionError::InvalidSettings { reason: reason.into() };
        if steps.is_empty() {
            return Err(invalid("a programmed feed needs at least one step"));
        }
        if steps.iter().any(|&(_, f)| !(f.is_finite() && f > 0.0)) {
            return Err(invalid("every programmed feed must be finite and positive"));
        }
        if steps.windows(2).any(|w| !(w[1].0 > w[0].0)) {
            return Err(invalid("the ends of programmed feeds must increase"));
        }
        let mut out = Self { ends: Vec::new(), feeds: Vec::new() };
        for &(end, feed) in steps {
            match (out.feeds.last(), out.ends.last_mut()) {
                (Some(&last), Some(last_end)) if last == feed => *last_end = end,
                _ => {
                    out.ends.push(end);
                    out.feeds.push(feed);
                }
            }
        }
        if let Some(last) = out.ends.last_mut() {
            *last = f64::INFINITY;
        }
        Ok(out)
    }

    /// The feed that holds at arc length `s`, mm/s: at a change, the lower of the two.
    #[must_use]
    pub fn at(&self, s: f64) -> f64 {
        let k = self.ends.partition_point(|&e| e < s).min(self.feeds.len() - 1);
        if self.ends[k] == s && k + 1 < self.feeds.len() {
            self.feeds[k].min(self.feeds[k + 1])
        } else {
            self.feeds[k]
        }
    }

    /// The arc lengths where the feed changes, increasing.
    #[must_use]
    pub fn changes(&self) -> &[f64] {
        &self.ends[..self.ends.len() - 1]
    }

    /// Every feed times `factor` (a positive share), the steps where they were.
    ///
    /// ```
    /// use trimule::motion::FeedSteps;
    /// let steps = FeedSteps::from_ends(&[(5.0, 2.0), (40.0, 50.0)])?.scaled(0.5);
    /// assert_eq!((steps.at(1.0), steps.at(6.0), steps.changes()), (1.0, 25.0, [5.0].as_slice()));
    /// # Ok::<(), trimule::motion::MotionError>(())
    /// ```
    #[must_use]
    pub fn scaled(&self, factor: f64) -> Self {
        Self { ends: self.ends.clone(), feeds: self.feeds.iter().map(|f| f * factor).collect() }
    }

    /// The highest feed, mm/s.
    #[must_use]
    pub fn highest(&self) -> f64 {
        self.feeds.iter().copied().fold(0.0, f64::max)
    }

    /// The lowest feed, mm/s.
    #[must_use]
    pub fn lowest(&self) -> f64 {
        self.feeds.iter().copied().fold(f64::INFINITY, f64::min)
    }
}
