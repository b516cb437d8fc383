//! Canned cycles: what a `CYCLE/` record asks of each `GOTO` under it, as tool motion.
//!
//! Reading: `CYCLE/type,keyword,value,...` with the keywords in any order: `DEPTH,d` (required:
//! how far below the hole's top the tool goes, along the tool axis), a feed `MMPM,f`, `IPM,f`,
//! `MMPR,f` or `IPR,f` (else the `FEDRAT` in force), `CLEAR,c` or `RAPTO,c` (how far above the
//! top the feed starts; 0 if absent), `RTRCTO,r` (how far above the top the tool goes back
//! after the hole; `c` if absent) and `STEP,s` (the peck depth of `DEEP` and `BRKCHP`). Each
//! `GOTO` under the cycle gives a hole's top point `p` and the tool axis `a` (tip toward the
//! spindle). The motion, per type:
//! - `DRILL`: rapid to `p + c a`, feed to `p - d a`, rapid back to `p + r a`.
//! - `DEEP` (peck drilling): rapid to `p + c a`; feed down by `s` at a time; after each peck,
//!   rapid out to `p + c a` and rapid back in to `c` above the depth reached, then feed on;
//!   after the last, rapid back to `p + r a`.
//! - `BRKCHP` (chip breaking): as `DEEP`, but after each peck the tool only backs off by `c`
//!   (rapid) and feeds on from there.
//!
//! Other types are refused with the reason: `TAP` synchronises the feed with the spindle and
//! `BORE...` stops or orients it at the bottom, which a joint program cannot command; any
//! other name is unknown.

use crate::formats::ParseError;
use crate::formats::cl_program::Feed;

/// The kinds of cycle expanded into motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum CycleKind {
    Drill,
    Deep { step: f64 },
    ChipBreak { step: f64 },
}

/// A cycle read from its record, lengths already in mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Cycle {
    pub kind: CycleKind,
    pub depth: f64,
    pub feed: Option<Feed>,
    pub clear: f64,
    pub retract: f64,
}

/// At most this many pecks per hole: a damaged `STEP` must not exhaust memory.
const MAX_PECKS: usize = 10_000;

impl Cycle {
    /// The cycle of a `CYCLE/` record's text (`raw`); `None` for `CYCLE/OFF`. `scale` converts
    /// the file's lengths to mm.
    pub(crate) fn read(raw: &str, line: u64, scale: f64) -> Result<Option<Self>, ParseError> {
        let at = |message: String| ParseError::at_line(line, message);
        let body = raw.split_once('/').map_or("", |(_, b)| b);
        let body = body.split("$$").next().unwrap_or_default();
        let mut fields = body.split(',').map(str::trim);
        let name = fields.next().unwrap_or_default().to_ascii_uppercase();
        if name == "OFF" {
            return Ok(None);
        }
        let mut depth = None;
        let (mut feed, mut clear, mut retract, mut step) = (None, 0.0, None, None);
        let fields: Vec<&str> = fields.collect();
        let mut k = 0;
        while k < fields.len() {
            let key = fields[k].to_ascii_uppercase();
            let value = fields.get(k + 1).and_then(|v| v.parse::<f64>().ok());
            let Some(v) = value.filter(|v| v.is_finite() && *v >= 0.0) else {
                return Err(at(format!(
                    "CYCLE/{name}: {key} needs a number that is not negative after it"
                )));
            };
            match key.as_str() {
                "DEPTH" => depth = Some(v * scale),
                "MMPM" => feed = Some(Feed::PerMinute(v)),
                "IPM" => feed = Some(Feed::PerMinute(v * 25.4)),
                "MMPR" => feed = Some(Feed::PerRevolution(v)),
                "IPR" => feed = Some(Feed::PerRevolution(v * 25.4)),
                "CLEAR" | "RAPTO" => clear = v * scale,
                "RTRCTO" => retract = Some(v * scale),
                "STEP" => step = Some(v * scale),
                _ => {
                    return Err(at(format!(
                        "CYCLE/{name}: unknown parameter {key}: expected DEPTH, MMPM, IPM, MMPR, IPR, CLEAR, RAPTO, RTRCTO or STEP"
                    )));
                }
            }
            k += 2;
        }
        let peck = |what: &str| match step {
            Some(s) if s > 0.0 => Ok(s),
            _ => Err(at(format!("CYCLE/{name}: {what} needs STEP,s with s > 0, the peck depth"))),
        };
        let kind = match name.as_str() {
            "DRILL" => CycleKind::Drill,
            "DEEP" => CycleKind::Deep { step: peck("peck drilling")? },
            "BRKCHP" => CycleKind::ChipBreak { step: peck("chip breaking")? },
            "TAP" => {
                return Err(at(
                    "CYCLE/TAP is refused: tapping synchronises the feed with the spindle, which a joint program cannot command; expand it in the CAM system or drop it".into(),
                ));
            }
            n if n.starts_with("BORE") => {
                return Err(at(format!(
                    "CYCLE/{n} is refused: boring stops or orients the spindle at the bottom, which a joint program cannot command; expand it in the CAM system or drop it"
                )));
            }
            n => {
                return Err(at(format!(
                    "CYCLE/{n}: unknown cycle type: trimule expands DRILL, DEEP and BRKCHP (and refuses TAP and BORE)"
                )));
            }
        };
        let Some(depth) = depth.filter(|d| *d > 0.0) else {
            return Err(at(format!("CYCLE/{name} needs DEPTH,d with d > 0")));
        };
        let pecks = match kind {
            CycleKind::Deep { step } | CycleKind::ChipBreak { step } => (depth / step).ceil(),
            CycleKind::Drill => 1.0,
        };
        if pecks > MAX_PECKS as f64 {
            return Err(at(format!("CYCLE/{name}: {pecks} pecks per hole: at most {MAX_PECKS}")));
        }
        Ok(Some(Self { kind, depth, feed, clear, retract: retract.unwrap_or(clear) }))
    }

    /// The motion of one hole as distances above the top along the tool axis (negative below
    /// it), each with whether the tool gets there by a rapid.
    pub(crate) fn motion(&self) -> Vec<(f64, bool)> {
        let mut out = vec![(self.clear, true)];
        match self.kind {
            CycleKind::Drill => out.push((-self.depth, false)),
            CycleKind::Deep { step } | CycleKind::ChipBreak { step } => {
                let mut reached = 0.0f64;
                while reached < self.depth {
                    let next = (reached + step).min(self.depth);
                    if reached > 0.0 {
                        if let CycleKind::Deep { .. } = self.kind {
                            out.push((self.clear, true));
                        }
                        out.push((self.clear - reached, true));
                    }
                    out.push((-next, false));
                    reached = next;
                }
            }
        }
        out.push((self.retract, true));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drill_goes_to_depth_and_back() {
        let c = Cycle::read("CYCLE/DRILL,DEPTH,12,MMPM,80,CLEAR,3", 1, 1.0).unwrap().unwrap();
        assert_eq!(c.motion(), vec![(3.0, true), (-12.0, false), (3.0, true)]);
        assert_eq!(c.feed, Some(Feed::PerMinute(80.0)));
    }

    #[test]
    fn deep_pecks_retract_fully_and_chip_breaking_backs_off() {
        let deep =
            Cycle::read("CYCLE/DEEP,DEPTH,10,STEP,4,CLEAR,2,RTRCTO,5", 1, 1.0).unwrap().unwrap();
        assert_eq!(
            deep.motion(),
            vec![
                (2.0, true),
                (-4.0, false),
                (2.0, true),
                (-2.0, true),
                (-8.0, false),
                (2.0, true),
                (-6.0, true),
                (-10.0, false),
                (5.0, true)
            ]
        );
        let chip = Cycle::read("CYCLE/BRKCHP,DEPTH,6,STEP,3,CLEAR,1", 1, 1.0).unwrap().unwrap();
        assert_eq!(
            chip.motion(),
            vec![(1.0, true), (-3.0, false), (-2.0, true), (-6.0, false), (1.0, true)]
        );
    }

    #[test]
    fn refusals_say_why() {
        let e = |raw: &str| Cycle::read(raw, 7, 1.0).unwrap_err().to_string();
        assert!(e("CYCLE/TAP,DEPTH,5").contains("synchronises the feed with the spindle"));
        assert!(e("CYCLE/BORE,DEPTH,5").contains("stops or orients the spindle"));
        assert!(e("CYCLE/REAM,DEPTH,5").contains("unknown cycle type"));
        assert!(e("CYCLE/DEEP,DEPTH,5").contains("STEP"));
        assert!(e("CYCLE/DRILL,CLEAR,5").contains("DEPTH"));
        assert!(e("CYCLE/DRILL,DEPTH").contains("needs a number"));
        assert!(e("CYCLE/DRILL,DEPTH,1,SPEED,3").contains("unknown parameter SPEED"));
        assert!(e("CYCLE/TAP,DEPTH,5").starts_with("line 7"));
        assert_eq!(Cycle::read("CYCLE/OFF", 1, 1.0).unwrap(), None);
    }
}
