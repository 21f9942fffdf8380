//! Which published run a scenario reproduces: the scenario file's top-level `reproduces` key
//! (`"cdc2009-section-v"`, `"lee2010-case1"`, `"lee2010-case2"`). Below the scenario, which
//! names it; the checks of each run are in the parent module.

use serde::{Deserialize, Serialize};

/// A published run that a shipped scenario reproduces, named in its file by `reproduces`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Reproduction {
    /// The paper's Section V (CDC 2009; `scenarios/paper.toml`): Figs. 2–4.
    #[serde(rename = "cdc2009-section-v")]
    Cdc2009SectionV,
    /// Lee, Leok & McClamroch (CDC 2010), case 1: tracking `x_d(t) = [0.4t, 0.4 sin πt,
    /// 0.6 cos πt]` from rest at the origin (`scenarios/lee-case1.toml`).
    #[serde(rename = "lee2010-case1")]
    Lee2010Case1,
    /// Lee, Leok & McClamroch (CDC 2010), case 2: recovery from 178° upside down to hover at
    /// the origin (`scenarios/lee-case2.toml`).
    #[serde(rename = "lee2010-case2")]
    Lee2010Case2,
}

impl Reproduction {
    /// Every reproduction, in the order of their keys.
    pub const ALL: [Reproduction; 3] = [
        Reproduction::Cdc2009SectionV,
        Reproduction::Lee2010Case1,
        Reproduction::Lee2010Case2,
    ];

    /// The value of the `reproduces` key that names it.
    pub fn key(self) -> &'static str {
        match self {
            Self::Cdc2009SectionV => "cdc2009-section-v",
            Self::Lee2010Case1 => "lee2010-case1",
            Self::Lee2010Case2 => "lee2010-case2",
        }
    }

    /// The reproduction a `reproduces` value names.
    pub fn of_key(key: &str) -> Option<Reproduction> {
        Self::ALL.into_iter().find(|r| r.key() == key)
    }

    /// The reproduction that a scenario written before the `reproduces` key existed meant by
    /// its `name`: the names the shipped files had then ("Paper, Section V" before the paper's
    /// was renamed "CDC 2009, Section V"). Share links and files written then carry no key;
    /// this is how they keep their checks. Nothing else reads a scenario's name.
    pub fn of_former_name(name: &str) -> Option<Reproduction> {
        match name {
            "CDC 2009, Section V" | "Paper, Section V" => Some(Self::Cdc2009SectionV),
            "Lee 2010, case 1 (tracking)" => Some(Self::Lee2010Case1),
            "Lee 2010, case 2 (recovery from upside down)" => Some(Self::Lee2010Case2),
            _ => None,
        }
    }

    /// A title for the checks, as a question.
    pub fn title(self) -> &'static str {
        match self {
            Self::Cdc2009SectionV => "Reproduces the paper? (Section V)",
            Self::Lee2010Case1 => "Reproduces Lee 2010? (case 1, tracking)",
            Self::Lee2010Case2 => "Reproduces Lee 2010? (case 2, upside down)",
        }
    }
}
