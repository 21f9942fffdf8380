//! The controllers rotorpath flies side by side from one start: the paper's, the paper's with
//! fixed-pitch rotor limits, and Lee's SE(3) controller with signed or non-negative thrust.
//! The CLI's `compare`, the page's second vehicle and the atlas all derive their scenarios here.

use core::fmt;
use core::str::FromStr;

use crate::control::{ControllerKind, ControllerSpec, LeeThrust};
use crate::math::GRAVITY;
use crate::scenario::Scenario;

/// One of the controllers a comparison flies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Contender {
    /// The paper's controller, thrust free to go negative (`paper`).
    Paper,
    /// The paper's controller with rotor forces clipped to `[0, F_max]` (`paper-limited`).
    PaperLimited,
    /// Lee's controller, signed thrust (`lee`).
    Lee,
    /// Lee's controller, thrust clipped at zero (`lee-nonnegative`).
    LeeNonnegative,
}

impl Contender {
    /// Every contender, in the order tables and plots list them.
    pub const ALL: [Contender; 4] = [
        Contender::Paper,
        Contender::PaperLimited,
        Contender::Lee,
        Contender::LeeNonnegative,
    ];

    /// The name used on the command line, in the page and in CSV files.
    pub fn as_str(&self) -> &'static str {
        match self {
            Contender::Paper => "paper",
            Contender::PaperLimited => "paper-limited",
            Contender::Lee => "lee",
            Contender::LeeNonnegative => "lee-nonnegative",
        }
    }

    /// `scenario` flown by this contender: same vehicle, path, start and clock.
    ///
    /// - `paper`: `[controller]` reset to the paper's (its `[gains]`, `[timing]`).
    /// - `paper-limited`: as `paper`, with the scenario's `vehicle.thrust_limits` if it sets
    ///   them, else [`default_rotor_limits`] (`[0, m g / 2]` per rotor).
    /// - `lee`, `lee-nonnegative`: Lee's controller with the scenario's `[controller]` keys if
    ///   it already is Lee's (else every key at its default: `k_x = 16 m`, `k_v = 5.6 m`,
    ///   `k_R = 8.81`, `k_Ω = 2.54`, `b1d = "tangent"`), `c = timing.cruise`, and the thrust
    ///   mode the name says. Rotor limits are removed (the thrust mode is the comparison).
    ///
    /// Every contender keeps the scenario's `[environment]` and what its controller believes
    /// (`controller.mass`, `controller.inertia`): the comparison is flown in the same world.
    ///
    /// The result is not validated here: a path the contender cannot fly is the caller's
    /// error to report ([`Scenario::validate`]).
    pub fn scenario(&self, scenario: &Scenario) -> Scenario {
        let mut s = scenario.clone();
        match self {
            Contender::Paper | Contender::PaperLimited => {
                s.controller = ControllerSpec::default();
                if *self == Contender::PaperLimited {
                    s.vehicle.thrust_limits = Some(
                        scenario
                            .vehicle
                            .thrust_limits
                            .unwrap_or_else(|| default_rotor_limits(scenario.vehicle.mass)),
                    );
                } else {
                    s.vehicle.thrust_limits = None;
                }
            }
            Contender::Lee | Contender::LeeNonnegative => {
                if s.controller.kind != ControllerKind::Lee {
                    s.controller = ControllerSpec::lee();
                }
                s.controller.thrust = Some(if *self == Contender::Lee {
                    LeeThrust::Signed
                } else {
                    LeeThrust::Nonnegative
                });
                s.vehicle.thrust_limits = None;
            }
        }
        s.controller.mass = scenario.controller.mass;
        s.controller.inertia = scenario.controller.inertia;
        s.name = format!("{} ({})", scenario.name, self.as_str());
        s
    }
}

/// Rotor limits of `paper-limited` when the scenario sets none: each rotor pushes between 0
/// and twice its share of the hover force, `[0, 2 · m g / 4]` N.
pub fn default_rotor_limits(mass: f64) -> [f64; 2] {
    [0.0, 0.5 * mass * GRAVITY]
}

impl fmt::Display for Contender {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl Contender {
    /// A comma-separated list of names (`paper,lee`): known names, each once, at least one,
    /// in the order given.
    pub fn parse_list(list: &str) -> Result<Vec<Contender>, String> {
        let mut out: Vec<Contender> = Vec::new();
        for name in list.split(',').map(str::trim) {
            let c: Contender = name.parse()?;
            if out.contains(&c) {
                return Err(format!("`{c}` is listed twice"));
            }
            out.push(c);
        }
        Ok(out)
    }
}

impl FromStr for Contender {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Contender::ALL
            .into_iter()
            .find(|c| c.as_str() == s)
            .ok_or_else(|| {
                format!(
                    "unknown controller `{s}` (expected one of {})",
                    Contender::ALL.map(|c| c.as_str()).join(", ")
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Simulation;

    #[test]
    fn names_round_trip_and_unknown_names_are_refused() {
        for c in Contender::ALL {
            assert_eq!(c.as_str().parse::<Contender>(), Ok(c));
        }
        let e = "pid".parse::<Contender>().expect_err("unknown");
        assert!(e.contains("`pid`") && e.contains("lee-nonnegative"), "{e}");
    }

    #[test]
    fn every_contender_flies_the_paper_start() {
        let base = Scenario::paper();
        for c in Contender::ALL {
            let s = c.scenario(&base);
            let sim = Simulation::new(&s)
                .unwrap_or_else(|e| panic!("{c} cannot fly the paper scenario: {e}"));
            let start = Simulation::new(&base).expect("valid").state().body;
            assert_eq!(sim.state().body, start, "{c} starts elsewhere");
        }
        let limited = Contender::PaperLimited.scenario(&base);
        assert_eq!(
            limited.vehicle.thrust_limits,
            Some([0.0, 0.5 * 4.76 * GRAVITY]),
            "paper-limited: twice the hover force per rotor"
        );
        let mut own = base.clone();
        own.vehicle.thrust_limits = Some([-1.0, 30.0]);
        assert_eq!(
            Contender::PaperLimited.scenario(&own).vehicle.thrust_limits,
            Some([-1.0, 30.0]),
            "paper-limited keeps the scenario's own limits"
        );
        assert_eq!(Contender::Paper.scenario(&own).vehicle.thrust_limits, None);
    }

    #[test]
    fn every_contender_flies_in_the_same_world_with_the_same_beliefs() {
        let mut base = Scenario::paper();
        base.environment = Some(crate::environment::EnvironmentSpec {
            wind: [1.0, 2.0, 0.0],
            drag: 0.3,
            ..Default::default()
        });
        base.controller.mass = Some(5.0);
        base.controller.inertia = Some([0.1, 0.1, 0.2]);
        for c in Contender::ALL {
            let s = c.scenario(&base);
            assert_eq!(s.environment, base.environment, "{c}");
            assert_eq!(
                (s.controller.mass, s.controller.inertia),
                (base.controller.mass, base.controller.inertia),
                "{c}"
            );
            let sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{c}: {e}"));
            assert_eq!(sim.controller().mass(), 5.0, "{c}");
        }
    }
}
