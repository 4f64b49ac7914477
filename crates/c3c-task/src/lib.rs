//! The compiled instance: a checked domain and problem grounded over the problem's objects,
//! with the world bound to the state variables that describe it.
//!
//! Invariant: search, samplers and contract providers see the task only through [`Instance`]:
//! grounded variables, grounded actions (discrete parameters fixed, continuous ones left to
//! samplers), the initial state and the goal.

pub mod config_ext;
pub mod context;
pub mod deadline;
pub mod eval;
pub mod monitors;
pub mod provider;
pub mod relaxed;
pub mod sampling;
pub mod state;
pub mod statics;
pub mod steps;

use c3c_geometry::Pose;
use c3c_model::problem::Problem;
use c3c_model::signature::Function;
use c3c_model::world::{ObjectKind, Role};
use c3c_model::{Action, Cond, CondAt, Domain, ObjectId, Term, VarId, WorldRole};
pub use context::{footprint, ContractContext};

/// A hash map with a fast, fixed-seed hash (foldhash), for the hot maps of planning: contract
/// decisions, geometric caches, sample streams, the search's closed set. Keys are never
/// adversarial, and nothing iterates these maps to produce output.
pub type FastMap<K, V> = HashMap<K, V, foldhash::fast::FixedState>;

/// The objects a grounded state variable is over (most variables take one or two).
pub type VarArgs = smallvec::SmallVec<[ObjectId; 2]>;
pub use deadline::Deadline;
pub use provider::{Contract, Mode, Registry, Sampler};
pub use state::{State, Value};
pub use statics::Statics;
use std::collections::HashMap;
use thiserror::Error;

/// At most this many groundings are examined per instance (action bindings tried, kept or
/// pruned, plus grounded state variables); an instance that needs more is refused with
/// [`CompileError::TooManyGroundings`] (diagnostic `E0206`) instead of exhausting memory.
/// Bindings that a provider's [`Contract::static_partners`] rules out are not examined and do
/// not count.
pub const MAX_GROUNDINGS: usize = 1_000_000;

/// A domain that cannot be compiled with the given registry.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
pub enum CompileError {
    #[error(
        "the domain binds {kind} provider `{name}`, which the provider registry does not have"
    )]
    MissingProvider { kind: &'static str, name: String },
    /// Grounding would examine more than [`MAX_GROUNDINGS`] groundings; `what` is the
    /// declaration (`action `jump``, `state variable `at``) whose grounding crossed the cap.
    #[error("grounding {what} exceeds the cap of {limit} groundings")]
    TooManyGroundings {
        what: String,
        span: c3c_syntax::Span,
        /// Groundings of that declaration alone, before pruning (saturating).
        groundings: usize,
        limit: usize,
    },
}

#[derive(Clone, Debug)]
pub struct GroundVar {
    pub var: VarId,
    pub args: Vec<ObjectId>,
    pub label: String,
}

#[derive(Clone, Debug)]
pub struct GroundAction {
    pub action: usize,
    /// One value per action parameter: objects for discrete ones, `Unset` for sampled ones.
    pub binding: Vec<Value>,
    pub label: String,
    /// Discrete equalities of the requirement, as (variable, value): the relaxed preconditions.
    pub pre: Vec<(usize, Value)>,
    /// Requirement conditions that can only be decided on a state, in source order.
    pub dynamic: Vec<usize>,
}

/// The geometric configuration a state stands for.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    pub robot: Pose,
    pub robot_on: usize,
    pub holding: Option<usize>,
    pub poses: Vec<Pose>,
    pub on: Vec<Option<usize>>,
}

/// An action that grounding removed, and why (for lints and infeasibility reports).
#[derive(Clone, Debug)]
pub struct Pruned {
    pub action: usize,
    /// The parameter binding, as in [`GroundAction::binding`].
    pub binding: Vec<Value>,
    pub label: String,
    pub reason: String,
}

pub struct Instance {
    /// The providers the instance is decided with.
    pub registry: Registry,
    /// Per domain contract: its provider.
    pub contract_of: Vec<&'static dyn Contract>,
    /// Per domain sampler: its provider.
    pub sampler_of: Vec<&'static dyn Sampler>,
    pub domain: Domain,
    pub problem: Problem,
    pub vars: Vec<GroundVar>,
    pub var_index: FastMap<(VarId, VarArgs), usize>,
    pub actions: Vec<GroundAction>,
    /// Per domain action: the bindings grounding decided (kept or pruned, including those a
    /// provider's [`Contract::static_partners`] ruled out without trying them). The pruned
    /// ones are not stored: [`Instance::pruned_where`] and [`Instance::why_never`] rebuild
    /// them, and their reasons, when asked for.
    settled: Vec<usize>,
    /// The static facts grounding decided with (kept for the reasons asked for later).
    statics: std::sync::Arc<Statics>,
    pub init: State,
    /// Per object: the grounded variables holding its pose and support, if any.
    pub pose_var: Vec<Option<usize>>,
    pub support_var: Vec<Option<usize>>,
    pub holding_var: Option<usize>,
    /// Groundings not made because the deadline passed while grounding. An instance with
    /// any is incomplete: it must not be searched nor proven infeasible (the planner answers
    /// `unsolved`, timeout, at once); it still describes the initial state.
    pub ungrounded_at_deadline: usize,
}

/// The number of bindings of a product of choices (saturating).
fn product_len(choices: &[Vec<Value>]) -> usize {
    choices
        .iter()
        .fold(1usize, |n, c| n.saturating_mul(c.len()))
}

/// Calls `f` on every binding of the product of `choices`, in lexicographic order (the first
/// parameter slowest), without building the product; stops when `f` says so.
fn for_each_binding(
    choices: &[Vec<Value>],
    mut f: impl FnMut(&[Value]) -> std::ops::ControlFlow<()>,
) {
    if choices.iter().any(Vec::is_empty) {
        return;
    }
    let mut at = vec![0usize; choices.len()];
    let mut binding: Vec<Value> = choices.iter().map(|c| c[0]).collect();
    loop {
        if f(&binding).is_break() {
            return;
        }
        // The odometer: the last parameter fastest.
        let mut i = choices.len();
        loop {
            if i == 0 {
                return;
            }
            i -= 1;
            at[i] += 1;
            if at[i] < choices[i].len() {
                binding[i] = choices[i][at[i]];
                break;
            }
            at[i] = 0;
            binding[i] = choices[i][0];
        }
    }
}

/// A parameter the contract call `contract` of a requirement can narrow: argument `slot` of the
/// call is the parameter.
struct Narrowing {
    contract: c3c_model::ContractId,
    args: Vec<Term>,
    slot: usize,
}

/// Why grounding stopped early.
enum Stop {
    Deadline,
    Cap,
}

/// The walk over one action's bindings, parameter by parameter.
struct Walk<'a> {
    ai: usize,
    action: &'a Action,
    /// Per parameter: its choices (objects of its type, or `Unset` for a sampled one).
    choices: Vec<Vec<Value>>,
    /// Per parameter: the choices that are not bodies that never move (always tried).
    unfixed: Vec<Vec<Value>>,
    /// Per parameter: the contract calls that can narrow it.
    narrowing: Vec<Vec<Narrowing>>,
    /// Per parameter: the number of bindings of the parameters after it (saturating).
    below: Vec<usize>,
    deadline: Deadline,
    kept: Vec<GroundAction>,
    /// Bindings decided: tried, or ruled out by a narrowing.
    settled: usize,
    /// Bindings tried, for the cap (shared by every action of the instance).
    examined: usize,
}

fn product(choices: &[Vec<Value>]) -> Vec<Vec<Value>> {
    let mut out = vec![vec![]];
    for c in choices {
        let mut next = vec![];
        for prefix in &out {
            for v in c {
                let mut p = prefix.clone();
                p.push(*v);
                next.push(p);
            }
        }
        out = next;
    }
    out
}

impl Instance {
    /// Grounds a checked domain and problem; the domain's providers are looked up in
    /// `registry` by their signatures.
    pub fn compile(
        domain: Domain,
        problem: Problem,
        registry: Registry,
    ) -> Result<Instance, CompileError> {
        Instance::compile_within(domain, problem, registry, Deadline::none())
    }

    /// [`Instance::compile`] within a time budget: once `deadline` passes, grounding stops
    /// and the groundings not made are counted in [`Instance::ungrounded_at_deadline`].
    pub fn compile_within(
        domain: Domain,
        problem: Problem,
        registry: Registry,
        deadline: Deadline,
    ) -> Result<Instance, CompileError> {
        Instance::compile_sharing(domain, problem, registry, deadline, None)
    }

    /// [`Instance::compile_within`] with the static facts of an earlier instance, `shared`, used
    /// (not recomputed) when they serve this problem's world ([`Statics::serves`]: the same
    /// world with another start or goal); a warm world compiles its queries so.
    pub fn compile_sharing(
        domain: Domain,
        problem: Problem,
        registry: Registry,
        deadline: Deadline,
        shared: Option<&std::sync::Arc<Statics>>,
    ) -> Result<Instance, CompileError> {
        let contract_of = domain
            .contracts
            .iter()
            .map(|c| {
                registry
                    .contract_for(c.sig)
                    .ok_or_else(|| CompileError::MissingProvider {
                        kind: "contract",
                        name: c.sig.name.to_string(),
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let sampler_of = domain
            .samplers
            .iter()
            .map(|s| {
                registry
                    .sampler_for(s.sig)
                    .ok_or_else(|| CompileError::MissingProvider {
                        kind: "sampler",
                        name: s.sig.name.to_string(),
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let types = &domain.types;
        let objects_of = |ty: &c3c_model::types::Ty| -> Vec<ObjectId> {
            (0..problem.objects.len())
                .filter(|o| types.ty_within(&problem.objects[*o].1, ty))
                .collect()
        };
        // Variables.
        let mut vars = vec![];
        let mut var_index = FastMap::default();
        for (vi, v) in domain.variables.iter().enumerate() {
            let choices: Vec<Vec<Value>> = v
                .params
                .iter()
                .map(|t| objects_of(t).into_iter().map(Value::Obj).collect())
                .collect();
            let groundings = product_len(&choices);
            if groundings > MAX_GROUNDINGS.saturating_sub(vars.len()) {
                return Err(CompileError::TooManyGroundings {
                    what: format!("state variable `{}`", v.name),
                    span: v.span,
                    groundings,
                    limit: MAX_GROUNDINGS,
                });
            }
            for combo in product(&choices) {
                let args: Vec<ObjectId> = combo.iter().filter_map(Value::as_obj).collect();
                let names: Vec<&str> = args
                    .iter()
                    .map(|o| problem.objects[*o].0.as_str())
                    .collect();
                let label = if names.is_empty() {
                    format!("({})", v.name)
                } else {
                    format!("({} {})", v.name, names.join(" "))
                };
                var_index.insert((vi, VarArgs::from_slice(&args)), vars.len());
                vars.push(GroundVar {
                    var: vi,
                    args,
                    label,
                });
            }
        }
        let nobj = problem.objects.len();
        let mut pose_var = vec![None; nobj];
        let mut support_var = vec![None; nobj];
        let mut holding_var = None;
        for (g, gv) in vars.iter().enumerate() {
            match domain.variables[gv.var].world {
                Some(WorldRole::Pose) => pose_var[gv.args[0]] = Some(g),
                Some(WorldRole::Support) => support_var[gv.args[0]] = Some(g),
                Some(WorldRole::Holding) => holding_var = Some(g),
                None => {}
            }
        }
        // Initial state: the world, then `:init`.
        let w = &problem.world;
        let statics = Statics::shared_or_new(w, shared);
        let mut init = vec![Value::Unset; vars.len()];
        for o in 0..nobj {
            let (pose, on) = match w.object_kind(o) {
                Some(ObjectKind::Robot) => (Some(w.robot.pose), Some(w.robot.on)),
                Some(ObjectKind::Body(b)) => (Some(w.bodies[b].pose), w.bodies[b].on),
                _ => (None, None),
            };
            if let (Some(g), Some(p)) = (pose_var[o], pose) {
                init[g] = Value::Pose(p);
            }
            if let (Some(g), Some(s)) = (support_var[o], on) {
                init[g] = Value::Obj(w.object_of_body(s));
            }
        }
        if let Some(g) = holding_var {
            init[g] = match w.robot.holding {
                Some(h) => Value::Obj(w.object_of_body(h)),
                None => Value::None,
            };
        }
        let mut inst = Instance {
            registry,
            contract_of,
            sampler_of,
            domain,
            problem,
            vars,
            var_index,
            actions: vec![],
            settled: vec![],
            statics,
            init: State(init),
            pose_var,
            support_var,
            holding_var,
            ungrounded_at_deadline: 0,
        };
        let init_values: Vec<(usize, Value)> = inst
            .problem
            .init
            .iter()
            .filter_map(|iv| {
                let g = *inst
                    .var_index
                    .get(&(iv.var, VarArgs::from_slice(&iv.args)))?;
                let v = inst.eval(&iv.value, &[], &inst.init)?;
                Some((g, v))
            })
            .collect();
        for (g, v) in init_values {
            inst.init.0[g] = v;
        }
        let examined = inst.vars.len();
        inst.ground_actions(deadline, examined)?;
        Ok(inst)
    }

    /// The choices of each parameter of action `a`: the objects of its type, or `Unset` for a
    /// sampled one.
    fn choices(&self, a: &Action) -> Vec<Vec<Value>> {
        let types = &self.domain.types;
        a.params
            .iter()
            .map(|p| {
                if p.continuous {
                    vec![Value::Unset]
                } else {
                    (0..self.problem.objects.len())
                        .filter(|o| types.ty_within(&self.problem.objects[*o].1, &p.ty))
                        .map(Value::Obj)
                        .collect()
                }
            })
            .collect()
    }

    /// The domain's actions in the order they are grounded: by name, so that declaration
    /// order does not change the order successors are generated in (and so the plan).
    fn grounding_order(&self) -> Vec<usize> {
        let mut order: Vec<usize> = (0..self.domain.actions.len()).collect();
        order.sort_by(|a, b| {
            self.domain.actions[*a]
                .name
                .cmp(&self.domain.actions[*b].name)
        });
        order
    }

    /// Grounds every action, parameter by parameter: a parameter that a contract call of the
    /// requirement can narrow ([`Contract::static_partners`]) tries only the static bodies the
    /// provider names (through the R-tree of [`Statics`]) besides every other object; each
    /// complete binding is kept or pruned by [`Instance::ground_one`]. Kept groundings come in
    /// the order of the full product, so narrowing never changes the order of successors.
    fn ground_actions(&mut self, deadline: Deadline, examined: usize) -> Result<(), CompileError> {
        let mut actions = vec![];
        let mut settled = vec![0usize; self.domain.actions.len()];
        let mut skipped = 0usize;
        let mut examined = examined;
        let order = self.grounding_order();
        for ai in order {
            let a = &self.domain.actions[ai];
            let choices = self.choices(a);
            let total = product_len(&choices);
            if skipped > 0 || deadline.passed() {
                skipped = skipped.saturating_add(total).max(1);
                continue;
            }
            let w = &self.problem.world;
            let fixed = |v: &Value| match v.as_obj().and_then(|o| w.object_kind(o)) {
                Some(ObjectKind::Body(b)) => w.bodies[b].role != Role::Movable,
                _ => false,
            };
            let unfixed = choices
                .iter()
                .map(|c| c.iter().copied().filter(|v| !fixed(v)).collect())
                .collect();
            let mut narrowing: Vec<Vec<Narrowing>> = a.params.iter().map(|_| vec![]).collect();
            for c in &a.requirement {
                let Cond::Contract(k, args) = &c.cond else {
                    continue;
                };
                for (slot, t) in args.iter().enumerate() {
                    if let Term::Param(p) = t {
                        if a.params.get(*p).is_some_and(|x| x.continuous) {
                            continue;
                        }
                        if let Some(list) = narrowing.get_mut(*p) {
                            list.push(Narrowing {
                                contract: *k,
                                args: args.clone(),
                                slot,
                            });
                        }
                    }
                }
            }
            let below = (0..choices.len())
                .map(|i| product_len(&choices[i + 1..]))
                .collect();
            let mut walk = Walk {
                ai,
                action: a,
                choices,
                unfixed,
                narrowing,
                below,
                deadline,
                kept: vec![],
                settled: 0,
                examined,
            };
            let mut binding = vec![Value::Unset; a.params.len()];
            let stop = self.walk(&mut walk, 0, &mut binding);
            examined = walk.examined;
            settled[ai] = walk.settled;
            actions.append(&mut walk.kept);
            match stop {
                Ok(()) => {}
                Err(Stop::Deadline) => skipped = total.saturating_sub(walk.settled).max(1),
                Err(Stop::Cap) => {
                    return Err(CompileError::TooManyGroundings {
                        what: format!("action `{}`", a.name),
                        span: a.span,
                        groundings: total,
                        limit: MAX_GROUNDINGS,
                    })
                }
            }
        }
        self.actions = actions;
        self.settled = settled;
        self.ungrounded_at_deadline = skipped;
        Ok(())
    }

    /// Binds parameter `i` and the ones after it (see [`Instance::ground_actions`]).
    fn walk(&self, walk: &mut Walk, i: usize, binding: &mut Vec<Value>) -> Result<(), Stop> {
        if i == binding.len() {
            if walk.deadline.passed() {
                return Err(Stop::Deadline);
            }
            walk.examined += 1;
            if walk.examined > MAX_GROUNDINGS {
                return Err(Stop::Cap);
            }
            walk.settled += 1;
            if let Ok((pre, dynamic)) = self.ground_one(walk.action, binding, false) {
                walk.kept.push(GroundAction {
                    action: walk.ai,
                    binding: binding.clone(),
                    label: self.action_label(walk.action, binding),
                    pre,
                    dynamic,
                });
            }
            return Ok(());
        }
        match self.narrowed(walk, i, binding) {
            Some(candidates) => {
                let ruled_out = walk.choices[i].len().saturating_sub(candidates.len());
                walk.settled = walk
                    .settled
                    .saturating_add(ruled_out.saturating_mul(walk.below[i]));
                for v in candidates {
                    binding[i] = v;
                    self.walk(walk, i + 1, binding)?;
                }
            }
            None => {
                for j in 0..walk.choices[i].len() {
                    binding[i] = walk.choices[i][j];
                    self.walk(walk, i + 1, binding)?;
                }
            }
        }
        binding[i] = Value::Unset;
        Ok(())
    }

    /// The choices of parameter `i` that narrowing leaves, given the parameters before it
    /// (`None`: no contract call narrows it). In the order of the choices.
    fn narrowed(&self, walk: &Walk, i: usize, binding: &[Value]) -> Option<Vec<Value>> {
        let w = &self.problem.world;
        let mut bodies: Option<Vec<usize>> = None;
        for n in &walk.narrowing[i] {
            let vals: Vec<Option<Value>> = n
                .args
                .iter()
                .map(|t| self.static_value(t, binding))
                .collect();
            let Some(mut found) =
                self.contract_of[n.contract].static_partners(&vals, n.slot, w, &self.statics)
            else {
                continue;
            };
            found.sort_unstable();
            found.dedup();
            bodies = Some(match bodies {
                None => found,
                Some(before) => before
                    .into_iter()
                    .filter(|b| found.binary_search(b).is_ok())
                    .collect(),
            });
        }
        let bodies = bodies?;
        let mut out = walk.unfixed[i].clone();
        out.extend(
            bodies
                .iter()
                .map(|b| Value::Obj(w.object_of_body(*b)))
                .filter(|v| walk.choices[i].binary_search_by(|c| cmp_obj(c, v)).is_ok()),
        );
        out.sort_by(cmp_obj);
        Some(out)
    }

    /// The number of groundings of domain action `ai` that grounding pruned (tried and found
    /// impossible, or ruled out by narrowing).
    pub fn pruned_count(&self, ai: usize) -> usize {
        let kept = self.actions.iter().filter(|g| g.action == ai).count();
        self.settled
            .get(ai)
            .copied()
            .unwrap_or(0)
            .saturating_sub(kept)
    }

    /// Why the grounding of domain action `ai` with `binding` can never apply, if grounding
    /// pruned it (`None` when it is a grounding, or not a binding of the action). The reason
    /// is built now, not at grounding.
    ///
    /// Values of sampled parameters are ignored (a grounding leaves them unset); an object of
    /// the wrong type for its parameter makes it no binding of the action.
    pub fn why_never(&self, ai: usize, binding: &[Value]) -> Option<String> {
        let a = self.domain.actions.get(ai)?;
        if binding.len() != a.params.len() {
            return None;
        }
        let types = &self.domain.types;
        let mut grounding = Vec::with_capacity(binding.len());
        for (p, v) in a.params.iter().zip(binding) {
            if p.continuous {
                grounding.push(Value::Unset);
                continue;
            }
            let (_, ty, _) = self.problem.objects.get(v.as_obj()?)?;
            if !types.ty_within(ty, &p.ty) {
                return None;
            }
            grounding.push(*v);
        }
        self.ground_one(a, &grounding, true).err()
    }

    /// The pruned groundings whose (action, binding) `select` accepts, with their reasons,
    /// in the order grounding met them; at most `limit`. Each selected binding's reason is
    /// computed now (grounding keeps no reasons), so a cheap `select` keeps this fast.
    /// Actions whose product of bindings exceeds [`MAX_GROUNDINGS`] are not listed.
    pub fn pruned_where(
        &self,
        limit: usize,
        mut select: impl FnMut(usize, &[Value]) -> bool,
    ) -> Vec<Pruned> {
        let mut out = vec![];
        for ai in self.grounding_order() {
            if out.len() >= limit || self.settled.get(ai).copied().unwrap_or(0) == 0 {
                continue;
            }
            let a = &self.domain.actions[ai];
            let choices = self.choices(a);
            if product_len(&choices) > MAX_GROUNDINGS {
                continue;
            }
            for_each_binding(&choices, |binding| {
                if select(ai, binding) {
                    if let Err(reason) = self.ground_one(a, binding, true) {
                        out.push(Pruned {
                            action: ai,
                            binding: binding.to_vec(),
                            label: self.action_label(a, binding),
                            reason,
                        });
                    }
                }
                if out.len() >= limit {
                    std::ops::ControlFlow::Break(())
                } else {
                    std::ops::ControlFlow::Continue(())
                }
            });
        }
        out
    }

    /// Every pruned grounding with its reason ([`Instance::pruned_where`] selecting all).
    pub fn pruned(&self) -> Vec<Pruned> {
        self.pruned_where(usize::MAX, |_, _| true)
    }

    /// The static facts grounding decided with.
    pub fn statics(&self) -> &Statics {
        &self.statics
    }

    /// The static facts, shared (for [`Instance::compile_sharing`]).
    pub fn shared_statics(&self) -> &std::sync::Arc<Statics> {
        &self.statics
    }

    pub fn action_label(&self, a: &Action, binding: &[Value]) -> String {
        let args: Vec<String> = a
            .params
            .iter()
            .zip(binding)
            .filter(|(p, _)| !p.continuous)
            .map(|(_, v)| match v {
                Value::Obj(o) => self.problem.objects[*o].0.clone(),
                _ => "?".into(),
            })
            .collect();
        format!("{}({})", a.name, args.join(", "))
    }

    /// Splits the requirement of one grounding into relaxed preconditions and conditions left
    /// for the search, or explains why the grounding can never apply.
    /// `explain`: word the reason (else an empty one: grounding keeps no reasons, and the
    /// false equalities, the common case, then cost no text).
    fn ground_one(
        &self,
        a: &Action,
        binding: &[Value],
        explain: bool,
    ) -> Result<SplitRequirement, String> {
        let mut pre = vec![];
        let mut dynamic = vec![];
        for (ci, c) in a.requirement.iter().enumerate() {
            match &c.cond {
                Cond::Eq(x, y) | Cond::Neq(x, y) => {
                    let eq = matches!(c.cond, Cond::Eq(..));
                    let sx = self.static_value(x, binding);
                    let sy = self.static_value(y, binding);
                    if let (Some(vx), Some(vy)) = (sx, sy) {
                        if same(&vx, &vy) != eq {
                            return Err(if explain {
                                format!("`{}` is false", self.cond_text(&c.cond, binding))
                            } else {
                                String::new()
                            });
                        }
                        continue;
                    }
                    if eq {
                        if let Some(atom) = self
                            .atom_of(x, y, binding)
                            .or_else(|| self.atom_of(y, x, binding))
                        {
                            pre.push(atom);
                        }
                    }
                    dynamic.push(ci);
                }
                Cond::Contract(k, args) => {
                    let vals: Vec<Option<Value>> =
                        args.iter().map(|t| self.static_value(t, binding)).collect();
                    if let Some(reason) =
                        self.contract_of[*k].impossible(&vals, &self.problem.world, &self.statics)
                    {
                        return Err(format!(
                            "`{}` can never hold: {reason}",
                            self.domain.contracts[*k].name
                        ));
                    }
                    dynamic.push(ci);
                }
            }
        }
        Ok((pre, dynamic))
    }

    fn atom_of(&self, var: &Term, value: &Term, binding: &[Value]) -> Option<(usize, Value)> {
        let Term::Var(v, args) = var else { return None };
        let objs: Option<VarArgs> = args
            .iter()
            .map(|t| self.static_value(t, binding).and_then(|x| x.as_obj()))
            .collect();
        let g = *self.var_index.get(&(*v, objs?))?;
        let val = self.static_value(value, binding)?;
        val.is_discrete().then_some((g, val))
    }

    /// The value of a term that does not depend on the state, if it has one.
    pub fn static_value(&self, t: &Term, binding: &[Value]) -> Option<Value> {
        match t {
            Term::Var(..) => None,
            Term::Param(i) => binding.get(*i).copied().filter(|v| *v != Value::Unset),
            _ => {
                let mut pure = true;
                t.visit_vars(&mut |_, _| pure = false);
                if !pure {
                    return None;
                }
                self.eval(t, binding, &State(vec![]))
            }
        }
    }

    /// Evaluates a term under a parameter binding in a state.
    pub fn eval(&self, t: &Term, env: &[Value], s: &State) -> Option<Value> {
        let w = &self.problem.world;
        match t {
            Term::Param(i) => env.get(*i).copied().filter(|v| *v != Value::Unset),
            Term::Object(o) => Some(Value::Obj(*o)),
            Term::None => Some(Value::None),
            Term::Number(n) => Some(Value::Real(*n)),
            Term::Pose(p) => Some(Value::Pose(*p)),
            Term::Var(v, args) => {
                let objs: Option<VarArgs> = args
                    .iter()
                    .map(|a| self.eval(a, env, s).and_then(|x| x.as_obj()))
                    .collect();
                let g = *self.var_index.get(&(*v, objs?))?;
                s.0.get(g).copied()
            }
            Term::Func(f, args) => {
                let vals: Option<Vec<Value>> = args.iter().map(|a| self.eval(a, env, s)).collect();
                let vals = vals?;
                let pose = |i: usize| vals.get(i).and_then(Value::as_pose);
                let real = |i: usize| vals.get(i).and_then(Value::as_real);
                Some(match f {
                    Function::Compose => Value::Pose(pose(0)?.compose(&pose(1)?)),
                    Function::Relative => Value::Pose(pose(0)?.relative(&pose(1)?)),
                    Function::Inverse => Value::Pose(pose(0)?.inverse()),
                    Function::MaxJumpHeight => Value::Real(w.robot.max_jump_height),
                    Function::MaxJumpDistance => Value::Real(w.robot.max_jump_distance),
                    Function::Radius => Value::Real(w.robot.radius),
                    Function::Z => match w.object_kind(vals[0].as_obj()?)? {
                        ObjectKind::Body(b) => Value::Real(w.bodies[b].z),
                        _ => return None,
                    },
                    Function::Add => Value::Real(real(0)? + real(1)?),
                    Function::Sub => Value::Real(real(0)? - real(1)?),
                    Function::Mul => Value::Real(real(0)? * real(1)?),
                    Function::Div => {
                        let d = real(1)?;
                        if d == 0.0 {
                            return None;
                        }
                        Value::Real(real(0)? / d)
                    }
                })
            }
        }
    }

    /// The robot's pose in state `s` (what [`Instance::config`] gives as `robot`, without the
    /// rest of the configuration).
    pub fn robot_pose(&self, s: &State) -> Pose {
        self.pose_var[0]
            .and_then(|g| s.0.get(g).copied())
            .and_then(|v| v.as_pose())
            .unwrap_or(self.problem.world.robot.pose)
    }

    /// The geometric configuration of a state: world-bound variables, falling back to the
    /// world's initial placement for bodies no variable describes.
    pub fn config(&self, s: &State) -> Config {
        let w = &self.problem.world;
        let body_of = |v: Value| -> Option<usize> {
            match w.object_kind(v.as_obj()?)? {
                ObjectKind::Body(b) => Some(b),
                _ => None,
            }
        };
        let get = |g: Option<usize>| g.and_then(|g| s.0.get(g).copied());
        let robot = get(self.pose_var[0])
            .and_then(|v| v.as_pose())
            .unwrap_or(w.robot.pose);
        let robot_on = get(self.support_var[0])
            .and_then(body_of)
            .unwrap_or(w.robot.on);
        let holding = match self.holding_var {
            Some(g) => s.0.get(g).copied().and_then(body_of),
            None => w.robot.holding,
        };
        let mut poses = Vec::with_capacity(w.bodies.len());
        let mut on = Vec::with_capacity(w.bodies.len());
        for (b, body) in w.bodies.iter().enumerate() {
            let o = w.object_of_body(b);
            let movable = body.role == Role::Movable;
            poses.push(if movable {
                get(self.pose_var[o])
                    .and_then(|v| v.as_pose())
                    .unwrap_or(body.pose)
            } else {
                body.pose
            });
            on.push(if movable {
                get(self.support_var[o]).and_then(body_of).or(body.on)
            } else {
                body.on
            });
        }
        Config {
            robot,
            robot_on,
            holding,
            poses,
            on,
        }
    }

    /// A readable rendering of a condition under a binding, for messages.
    pub fn cond_text(&self, c: &Cond, binding: &[Value]) -> String {
        match c {
            Cond::Eq(a, b) => format!(
                "(= {} {})",
                self.term_text(a, binding),
                self.term_text(b, binding)
            ),
            Cond::Neq(a, b) => format!(
                "(not (= {} {}))",
                self.term_text(a, binding),
                self.term_text(b, binding)
            ),
            Cond::Contract(k, args) => {
                let a: Vec<String> = args.iter().map(|t| self.term_text(t, binding)).collect();
                format!("({} {})", self.domain.contracts[*k].name, a.join(" "))
            }
        }
    }

    pub fn term_text(&self, t: &Term, binding: &[Value]) -> String {
        match t {
            Term::Param(i) => match binding.get(*i) {
                Some(Value::Obj(o)) => self.problem.objects[*o].0.clone(),
                _ => format!("?{}", "p"),
            },
            Term::Object(o) => self.problem.objects[*o].0.clone(),
            Term::None => "none".into(),
            // Very large or small numbers with an exponent (not hundreds of digits).
            Term::Number(n) if *n != 0.0 && !(1e-4..1e9).contains(&n.abs()) => format!("{n:e}"),
            Term::Number(n) => format!("{n}"),
            Term::Pose(p) => format!("({} {} {})", p.x, p.y, p.theta),
            Term::Var(v, args) => {
                let a: Vec<String> = args.iter().map(|x| self.term_text(x, binding)).collect();
                format!("({} {})", self.domain.variables[*v].name, a.join(" "))
            }
            Term::Func(f, args) => {
                let a: Vec<String> = args.iter().map(|x| self.term_text(x, binding)).collect();
                format!("({} {})", f.name(), a.join(" "))
            }
        }
    }

    pub fn value_text(&self, v: &Value) -> String {
        match v {
            Value::Unset => "unset".into(),
            Value::None => "none".into(),
            Value::Obj(o) => self.problem.objects[*o].0.clone(),
            Value::Pose(p) => format!("({:.3} {:.3} {:.3})", p.x, p.y, p.theta),
            Value::Real(r) => format!("{r:.3}"),
        }
    }

    /// The goal conditions.
    pub fn goal(&self) -> &[CondAt] {
        &self.problem.goal
    }
}

/// Relaxed preconditions (variable, value) and the indices of the conditions left for search.
type SplitRequirement = (Vec<(usize, Value)>, Vec<usize>);

/// Objects in id order (the order of a parameter's choices); other values after them.
fn cmp_obj(a: &Value, b: &Value) -> std::cmp::Ordering {
    a.as_obj()
        .unwrap_or(usize::MAX)
        .cmp(&b.as_obj().unwrap_or(usize::MAX))
}

/// Equality of values as the state compares them.
pub fn same(a: &Value, b: &Value) -> bool {
    State(vec![*a]) == State(vec![*b])
}
