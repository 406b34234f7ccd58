//! The one table of methods by name: `--method`, `batch --methods`, the CLI's list and help,
//! and [`resolver_by_name`] all derive from [`REGISTRY`].

use super::{
    CnResolver, Mvp3dResolver, MvpResolver, NoResolution, OrcaResolver, Resolver, SenseChoice,
    TcasResolver,
};
use crate::resolve::cn::select::KeyNodeMethod;

/// A method: its name, what it is, and how to build it from a seed.
#[derive(Clone, Copy)]
pub struct MethodEntry {
    /// The name `--method` takes and output files carry.
    pub name: &'static str,
    /// One line for `--help` and docs.
    pub about: &'static str,
    /// A resolver of this method, seeded with the seed where it draws random numbers.
    pub build: fn(u64) -> Box<dyn Resolver>,
}

impl std::fmt::Debug for MethodEntry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MethodEntry")
            .field("name", &self.name)
            .field("about", &self.about)
            .finish()
    }
}

/// Every method, in the order lists show them: the paper's key-node methods first, then the
/// baselines.
pub const REGISTRY: &[MethodEntry] = &[
    MethodEntry {
        name: "contraction",
        about: "CN method, key node by node contraction (the paper's)",
        build: |s| Box::new(CnResolver::new(KeyNodeMethod::Contraction, s)),
    },
    MethodEntry {
        name: "degree",
        about: "CN method, key node by weighted degree",
        build: |s| Box::new(CnResolver::new(KeyNodeMethod::Degree, s)),
    },
    MethodEntry {
        name: "random",
        about: "CN method, key node drawn at random (seeded)",
        build: |s| Box::new(CnResolver::new(KeyNodeMethod::Random, s)),
    },
    MethodEntry {
        name: "contraction-weighted",
        about: "CN method, contraction on the weighted network",
        build: |s| Box::new(CnResolver::new(KeyNodeMethod::ContractionWeighted, s)),
    },
    MethodEntry {
        name: "random-sense",
        about: "CN method, contraction key node with a coin-flip sense",
        build: |s| {
            Box::new(CnResolver::with_sense(
                KeyNodeMethod::Contraction,
                SenseChoice::CoinFlip,
                s,
            ))
        },
    },
    MethodEntry {
        name: "none",
        about: "no resolution: the conflicts the scenario holds",
        build: |_| Box::new(NoResolution),
    },
    MethodEntry {
        name: "mvp",
        about: "Modified Voltage Potential, vertical speed only",
        build: |_| Box::new(MvpResolver::new()),
    },
    MethodEntry {
        name: "mvp3d",
        about: "Modified Voltage Potential in 3D (track and vertical speed)",
        build: |_| Box::new(Mvp3dResolver::new()),
    },
    MethodEntry {
        name: "tcas",
        about: "TCAS-like coordinated climb/descend",
        build: |_| Box::new(TcasResolver),
    },
    MethodEntry {
        name: "orca",
        about: "Optimal Reciprocal Collision Avoidance, vertical speed",
        build: |_| Box::new(OrcaResolver),
    },
];

/// The names `--method` accepts, in [`REGISTRY`] order.
pub const METHODS: &[&str] = &{
    let mut names = [""; REGISTRY.len()];
    let mut i = 0;
    while i < REGISTRY.len() {
        names[i] = REGISTRY[i].name;
        i += 1;
    }
    names
};

/// The registry entry called `name`.
pub fn method(name: &str) -> Option<&'static MethodEntry> {
    REGISTRY.iter().find(|m| m.name == name)
}

/// An unknown `--method` name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown method `{name}`; expected one of: {} (in a batch, NAME:paper runs NAME under the paper preset)", METHODS.join(", "))]
pub struct UnknownMethod {
    /// The name given.
    pub name: String,
}

/// A method as a batch names it: a `--method` name, or `NAME:paper` for that method under the
/// paper's literal reading of every CN switch ([`crate::params::CnOptions::paper`]), run beside
/// the defaults on the same scenarios. Returns the name and whether the preset applies.
///
/// # Errors
/// [`UnknownMethod`] for an unknown name or suffix.
pub fn method_variant(entry: &str) -> Result<(&str, bool), UnknownMethod> {
    let (name, paper) = match entry.split_once(':') {
        Some((name, "paper")) => (name, true),
        Some(_) => {
            return Err(UnknownMethod {
                name: entry.to_string(),
            });
        }
        None => (entry, false),
    };
    if method(name).is_none() {
        return Err(UnknownMethod {
            name: name.to_string(),
        });
    }
    Ok((name, paper))
}

/// The resolver called `name`, seeded with `seed` where it draws random numbers.
///
/// # Errors
/// [`UnknownMethod`] when no method has that name.
pub fn resolver_by_name(name: &str, seed: u64) -> Result<Box<dyn Resolver>, UnknownMethod> {
    method(name)
        .map(|m| (m.build)(seed))
        .ok_or_else(|| UnknownMethod {
            name: name.to_string(),
        })
}
