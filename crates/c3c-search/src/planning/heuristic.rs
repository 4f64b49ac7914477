//! Heuristics of the search, behind one trait, and the default: FF over the relaxation of
//! [`c3c_task::relaxed`], with the geometric relaxed preconditions of the providers.

use c3c_task::relaxed::Relaxation;
use c3c_task::FastMap as HashMap;
use c3c_task::{Config, ContractContext, Instance, Mode, State};

/// A goal-distance estimate for the search.
pub trait Heuristic {
    /// The estimate of `s` (whose goal conditions hold as `goal_holds` says), or `None` if the
    /// state provably cannot reach the goal. `cx` is the run's contract context.
    fn estimate(&mut self, cx: &ContractContext, s: &State, goal_holds: &[bool]) -> Option<f64>;

    /// [`Heuristic::estimate`] with the configuration of `s` given (`cfg` is
    /// `inst.config(s)`), for a caller that has it already. Default: the configuration is not
    /// used.
    fn estimate_in(
        &mut self,
        cx: &ContractContext,
        s: &State,
        _cfg: &Config,
        goal_holds: &[bool],
    ) -> Option<f64> {
        self.estimate(cx, s, goal_holds)
    }

    /// Per goal condition: the estimate of reaching it alone from `s` (0 when it holds there,
    /// `None` when it provably cannot be reached), for the explanation of an unsolved run.
    fn per_goal(
        &mut self,
        cx: &ContractContext,
        s: &State,
        goal_holds: &[bool],
    ) -> Vec<Option<f64>> {
        (0..goal_holds.len())
            .map(|i| {
                if goal_holds[i] {
                    return Some(0.0);
                }
                let alone: Vec<bool> = (0..goal_holds.len()).map(|j| j != i).collect();
                self.estimate(cx, s, &alone)
            })
            .collect()
    }
}

/// What the FF estimate of a state depends on: its discrete part, which goals hold, and the
/// geometric relaxed preconditions.
type HeuristicKey = (Vec<i64>, Vec<bool>, Vec<(usize, Vec<usize>)>);

/// The FF heuristic: the length of a relaxed plan extracted from h_add best supporters, with
/// "this body must move first" preconditions from the providers' per-state relaxations.
pub struct Ff<'i> {
    inst: &'i Instance,
    relax: Relaxation,
    cache: HashMap<HeuristicKey, Option<f64>>,
}

impl<'i> Ff<'i> {
    pub fn new(inst: &'i Instance) -> Ff<'i> {
        Ff::with_relaxation(inst, Relaxation::new(inst))
    }

    /// The FF heuristic of `inst` over its relaxation `relax` (built once, for the proofs).
    pub fn with_relaxation(inst: &'i Instance, relax: Relaxation) -> Ff<'i> {
        Ff {
            inst,
            relax,
            cache: HashMap::default(),
        }
    }

    /// An FF heuristic of `inst` from the parts of an earlier one of the same instance (and
    /// contract mode: the estimates read the mode's freespace view).
    pub fn from_parts(inst: &'i Instance, parts: FfParts) -> Ff<'i> {
        Ff {
            inst,
            relax: parts.relax,
            cache: parts.cache,
        }
    }

    /// The relaxation and the estimates made, for the next run of the same instance and mode.
    pub fn into_parts(self) -> FfParts {
        FfParts {
            relax: self.relax,
            cache: self.cache,
        }
    }
}

/// The relaxation and the estimates of an [`Ff`]: functions of the instance and the contract
/// mode alone, kept by a caller that plans one instance many times (`crate::query::World`).
pub struct FfParts {
    relax: Relaxation,
    cache: HashMap<HeuristicKey, Option<f64>>,
}

impl Heuristic for Ff<'_> {
    fn estimate(&mut self, cx: &ContractContext, s: &State, goal: &[bool]) -> Option<f64> {
        let cfg = self.inst.config(s);
        self.estimate_in(cx, s, &cfg, goal)
    }

    fn estimate_in(
        &mut self,
        cx: &ContractContext,
        s: &State,
        cfg: &Config,
        goal: &[bool],
    ) -> Option<f64> {
        // The freespace view of a goal (which movable bodies are in the way) is the global
        // contract's knowledge: the local baseline plans without it.
        let view = (cx.mode == Mode::Global).then_some(cx);
        let extra = self.relax.geometric_pre_in(self.inst, s, cfg, view);
        // Most entries are empty: the key keeps only the others.
        let sparse: Vec<(usize, Vec<usize>)> = extra
            .iter()
            .enumerate()
            .filter(|(_, e)| !e.is_empty())
            .map(|(i, e)| (i, e.clone()))
            .collect();
        let key = (s.discrete_key(), goal.to_vec(), sparse);
        if let Some(h) = self.cache.get(&key) {
            return *h;
        }
        let h = self.relax.h(s, goal, &extra);
        self.cache.insert(key, h);
        h
    }
}
