//! The paper's case computed once for the unit tests, coarser than `trimule paper` (fewer
//! samples, simulation every 5 ms) so that the tests stay quick.

use std::sync::OnceLock;

use trimule::motion::{MotionRun, Periods, constant_feed_motion};
use trimule::path::{Correction, CorrectionMethod, CorrectionSettings, ToolPath, correct_path};
use trimule::robot::trimule::PassiveLimb;
use trimule::{PaperCase, TriMule};

pub(crate) struct Fixture {
    pub(crate) robot: TriMule,
    pub(crate) settings: CorrectionSettings,
    pub(crate) with_mu: Correction,
    pub(crate) without_mu: Correction,
    pub(crate) before: MotionRun<PassiveLimb>,
    pub(crate) after: MotionRun<PassiveLimb>,
}

pub(crate) fn fixture() -> &'static Fixture {
    static FIXTURE: OnceLock<Fixture> = OnceLock::new();
    FIXTURE.get_or_init(|| {
        let robot = TriMule::default();
        let path = PaperCase::default().tool_path().unwrap();
        let settings = CorrectionSettings { samples: 2000, ..CorrectionSettings::default() };
        let with_mu = correct_path(&robot, &path, &settings).unwrap();
        let fixed = CorrectionSettings { method: CorrectionMethod::FixedSingularAxis, ..settings };
        let without_mu = correct_path(&robot, &path, &fixed).unwrap();
        let periods = Periods { control: 0.01, simulation: 0.005 };
        let motion = |p: &ToolPath| constant_feed_motion(&robot, p, 20.0, 200.0, periods).unwrap();
        let (before, after) = (motion(&path), motion(&with_mu.path));
        Fixture { robot, settings, with_mu, without_mu, before, after }
    })
}
