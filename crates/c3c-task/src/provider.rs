//! The interfaces providers implement: [`Contract`] (decides a requirement on a
//! configuration) and [`Sampler`] (draws candidates for continuous parameters), and the
//! [`Registry`] that lists them. The task layer (grounding, the relaxation, the sampling
//! engine, evaluation of conditions) calls providers only through these traits; the
//! providers themselves (`c3c_providers::contracts`, `c3c_providers::samplers`) and the registry table
//! (`c3c_providers::builtins`) sit one layer up.
//!
//! Every optional method has a default that is *sound* and says so: a provider that does not
//! implement it loses precision (the heuristic is weaker, grounding prunes less), never
//! correctness.

use super::context::ContractContext;
use super::statics::Statics;
use super::{Config, Value};
use c3c_geometry::{Point, Pose};
use c3c_model::signature::{Catalogue, ContractSig, ProviderId, SamplerSig};
use c3c_model::world::World;
use c3c_model::ObjectId;
use rand::rngs::ChaCha8Rng;
use serde::Serialize;

/// How mode-dependent contracts (`motion`, `carry`) are decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Same connected component of the freespace (the paper's global reactive approach).
    Global,
    /// Collision-free straight-line sweep (the paper's local reactive baseline).
    Local,
}

impl Mode {
    pub const ALL: [Mode; 2] = [Mode::Global, Mode::Local];

    pub fn name(self) -> &'static str {
        match self {
            Mode::Global => "global",
            Mode::Local => "local",
        }
    }

    /// One line for `--help`.
    pub fn doc(self) -> &'static str {
        match self {
            Mode::Global => {
                "Same connected component of the freespace (the paper's global reactive approach)"
            }
            Mode::Local => {
                "Collision-free straight-line sweep (the paper's local reactive baseline)"
            }
        }
    }
}

impl std::str::FromStr for Mode {
    type Err = String;
    fn from_str(s: &str) -> Result<Mode, String> {
        Mode::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| format!("unknown contract mode `{s}` (expected `global` or `local`)"))
    }
}

/// The distance between the footprints of two bodies in the configuration being relaxed.
pub type GapFn<'a> = &'a dyn Fn(usize, usize) -> f64;

/// What the executive must keep true while a step runs (the contract's execution monitor):
/// the contract was decided on the configuration before the step, and this is the part of it
/// that sensing new obstacles can break.
#[derive(Clone, Debug, PartialEq)]
pub enum Monitor {
    /// A disk of `radius` moves on body `support` from `from` to `to` (world frame); the bodies
    /// in `except` (a carried object) are not obstacles. Global mode keeps both ends in one
    /// freespace component of the sensed map; local mode keeps the straight sweep clear.
    Disk {
        support: usize,
        radius: f64,
        from: Point,
        to: Point,
        except: Vec<usize>,
    },
}

/// The way a step's motion goes as its contract certifies it, for drawing (`c3c render`) and
/// inspection: a walk along a shortest route inside the certified component, a push along the
/// route of its pair, a straight sweep in local mode.
#[derive(Clone, Debug, PartialEq)]
pub struct Route {
    /// The robot's poses, in order, from where the step starts to where it ends. A held body
    /// moves rigidly with the robot.
    pub robot: Vec<Pose>,
    /// The disk the contract certifies along the way when it is not the robot's own: its centre
    /// in the robot's frame and its radius (`carry`: the pair's circumscribed disk).
    pub disk: Option<(Point, f64)>,
}

/// A contract provider: the paper's g_a for one kind of requirement.
pub trait Contract: Sync {
    /// Name, typed parameters, cost class, mode dependence, goal-test flag and doc.
    fn signature(&self) -> &'static ContractSig;

    /// Decides the contract on a configuration; arguments are evaluated and follow the
    /// signature. `None`: the arguments do not name what the signature says (a checked
    /// domain never does this); the caller counts it as not holding.
    fn decide(&self, cx: &ContractContext, args: &[Value], cfg: &Config) -> Option<bool>;

    /// Proves from static facts alone (heights, footprints of bodies that never move) that the
    /// contract can never hold for these arguments (`None` in an argument: not known at
    /// grounding time). Returns the reason; grounding prunes the action with it.
    ///
    /// `statics` holds the footprints of the bodies where they start, an R-tree over the ones
    /// that never move and a memo of per-body facts (prove a fact of one body once, not once
    /// per grounding that names it).
    ///
    /// Default: proves nothing (sound: the grounding is kept).
    fn impossible(
        &self,
        _args: &[Option<Value>],
        _world: &World,
        _statics: &Statics,
    ) -> Option<String> {
        None
    }

    /// Narrows grounding: for arguments known at grounding time except argument `slot`, a body
    /// parameter not yet bound, the bodies that never move which that argument may name
    /// without [`Contract::impossible`] proving the contract impossible: a superset, found
    /// through the R-tree of `statics` rather than by testing every body. Grounding then skips
    /// the other static bodies for that parameter (movable bodies and other objects are always
    /// tried); `impossible` still decides every grounding tried. The skipped ones are pruned,
    /// and their reason is `impossible`'s, computed only when asked for.
    ///
    /// Default: `None`, no narrowing (sound: every body is tried).
    fn static_partners(
        &self,
        _args: &[Option<Value>],
        _slot: usize,
        _world: &World,
        _statics: &Statics,
    ) -> Option<Vec<usize>> {
        None
    }

    /// Whether [`Contract::blockers`] can ever answer. The relaxation evaluates the arguments of
    /// a requirement on every state only for contracts that say yes.
    ///
    /// Default: no per-state relaxation.
    fn has_blockers(&self) -> bool {
        false
    }

    /// The objects (robot or movable bodies, as object ids) that must move before the
    /// contract can hold, judged from where they are in `cfg` (the geometric part of the
    /// relaxed heuristic): `Some(objects)` if it cannot hold with everything where it is,
    /// `None` if it may.
    ///
    /// Default: `None` (sound: the relaxation assumes the contract may hold).
    fn blockers(
        &self,
        _args: &[Option<Value>],
        _world: &World,
        _cfg: &Config,
        _gap: GapFn,
    ) -> Option<Vec<ObjectId>> {
        None
    }

    /// For a goal calling this contract: the movable bodies (object ids) that must move before
    /// the goal can be made true from `cfg`, from the contract's global view (the planner asks
    /// only in global mode). `None`: nothing to say; `Some(vec![])`: nothing in the way.
    ///
    /// Default: `None` (sound: the relaxation adds nothing).
    fn goal_blockers(
        &self,
        _cx: &ContractContext,
        _args: &[Value],
        _cfg: &Config,
    ) -> Option<Vec<ObjectId>> {
        None
    }

    /// What the executive must keep true while a step requiring this contract runs.
    ///
    /// Default: `None`, the contract concerns only the configuration the step starts from
    /// (nothing that appears while the step runs can break it).
    fn monitor(&self, _cx: &ContractContext, _args: &[Value], _cfg: &Config) -> Option<Monitor> {
        None
    }

    /// The way the motion of a step requiring this contract goes, as the contract certifies
    /// it in `cx`'s mode (drawn by `c3c render`); asked only where the contract holds.
    ///
    /// Default: `None`, the contract moves nothing (or says nothing of how).
    fn route(&self, _cx: &ContractContext, _args: &[Value], _cfg: &Config) -> Option<Route> {
        None
    }
}

/// The state of one sample stream, handed to [`Sampler::candidate`].
pub struct Draw<'a> {
    /// The stream's own seeded generator.
    pub rng: &'a mut ChaCha8Rng,
    /// How many candidates were attempted before this one (for deterministic sweeps, e.g. the
    /// midpoint of every edge first).
    pub attempt: usize,
}

/// Where a stream stores its candidates, and what else they depend on.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Candidates are stored relative to this pose (a support, a grasped object) and composed
    /// with it when returned, so they move with it.
    pub pose: Pose,
    /// The configuration the candidates depend on besides the inputs (empty for candidates in a
    /// body frame): part of the stream's key.
    pub context: Vec<i64>,
}

/// A stream of another sampler provider mixed into a sampler's samples (e.g. `placement`
/// adds samples next to edges and inside goal regions).
#[derive(Clone)]
pub struct Companion {
    /// Distinguishes the companion streams in the stream key (the sampler's own stream is 0).
    pub variant: u8,
    /// The companion's sampler provider (it must produce the same outputs).
    pub sampler: &'static dyn Sampler,
    pub inputs: Vec<Value>,
}

/// A sampler provider: where continuous action parameters come from.
pub trait Sampler: Sync {
    /// Inputs, outputs and the facts every sample satisfies, as slots.
    fn signature(&self) -> &'static SamplerSig;

    /// The frame candidates for these inputs are stored in, and the configuration they depend
    /// on; `None` if the inputs do not name what the signature says (no samples).
    fn frame(&self, world: &World, inputs: &[Value], cfg: &Config) -> Option<Frame>;

    /// One candidate, in the stream's frame: one value per output of the signature. `None`
    /// if this attempt missed. Candidates need not satisfy the certified facts: the engine
    /// checks every certified fact on every candidate before returning it.
    fn candidate(
        &self,
        world: &World,
        inputs: &[Value],
        cfg: &Config,
        draw: Draw,
    ) -> Option<Vec<Value>>;

    /// Streams of other samplers mixed into this one's samples, in order.
    ///
    /// Default: none.
    fn companions(&self, _world: &World, _inputs: &[Value], _cfg: &Config) -> Vec<Companion> {
        vec![]
    }
}

/// Every provider, in a fixed order: a domain's `provider` ids index these lists.
#[derive(Clone, Copy)]
pub struct Registry {
    pub contracts: &'static [&'static dyn Contract],
    pub samplers: &'static [&'static dyn Sampler],
}

impl Registry {
    /// The signatures, for the checker.
    pub fn catalogue(&self) -> Catalogue {
        Catalogue {
            contracts: self.contracts.iter().map(|c| c.signature()).collect(),
            samplers: self.samplers.iter().map(|s| s.signature()).collect(),
        }
    }

    pub fn contract(&self, id: ProviderId) -> Option<&'static dyn Contract> {
        self.contracts.get(id).copied()
    }

    pub fn sampler(&self, id: ProviderId) -> Option<&'static dyn Sampler> {
        self.samplers.get(id).copied()
    }

    /// The contract provider with this signature.
    pub fn contract_for(&self, sig: &ContractSig) -> Option<&'static dyn Contract> {
        // Signatures are statics: the registered one is found by address, else by name.
        let by_address = self
            .contracts
            .iter()
            .copied()
            .find(|c| std::ptr::eq(c.signature(), sig));
        by_address.or_else(|| {
            self.contracts
                .iter()
                .copied()
                .find(|c| c.signature().name == sig.name)
        })
    }

    /// The sampler provider with this signature.
    pub fn sampler_for(&self, sig: &SamplerSig) -> Option<&'static dyn Sampler> {
        self.samplers
            .iter()
            .copied()
            .find(|s| s.signature().name == sig.name)
    }
}
