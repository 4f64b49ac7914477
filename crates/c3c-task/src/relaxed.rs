//! Relaxed reachability over the discrete part of the instance: the FF heuristic (a relaxed
//! plan over h_add best supporters) for the search, and the compile-time proof that a goal is
//! unreachable (with the reason).
//!
//! The relaxation keeps the discrete equalities of requirements and effects, drops every
//! continuous quantity, and treats a contract as satisfiable unless its provider proves it
//! impossible from static facts (heights, fixed footprints). A goal the relaxation cannot
//! reach is unreachable by any plan. Providers take part only through the
//! [`super::Contract`] trait: `impossible` (at grounding), `blockers` (per state, for
//! requirements) and `goal_blockers` (per state, for goals).

use super::context::{footprint, ContractContext};
use super::{same, Instance, State, Value};
use crate::FastMap as HashMap;
use c3c_model::{Cond, ContractId, Term};

/// One goal item: a discrete atom, or a contract test that actions can make true by writing
/// one of the variables it reads.
#[derive(Clone, Debug)]
enum GoalItem {
    Atom(usize),
    Test { writers: Vec<usize> },
}

/// Two bodies and their poses (on a 1e-9 grid).
type GapKey = (usize, usize, [i64; 3], [i64; 3]);
/// A contract call whose relaxed check depends on the current placement of bodies: the
/// contract and the index of its requirement in the action (whose arguments it reads).
type GeometricCheck = (ContractId, usize);
/// h_add cost of every atom and action (`None`: unreachable), and each atom's best supporter.
type Costs = (Vec<Option<f64>>, Vec<Option<f64>>, Vec<Option<usize>>);

pub struct Relaxation {
    atoms: HashMap<(usize, i64), usize>,
    atom_labels: Vec<String>,
    /// Per grounded action: precondition atoms, added atoms.
    pre: Vec<Vec<usize>>,
    add: Vec<Vec<usize>>,
    goal: Vec<GoalItem>,
    /// Atoms of the discrete variables, in order, for reading a state.
    var_atoms: Vec<Vec<(Value, usize)>>,
    /// Per object: the atom "this object has moved", reached by any action writing its pose.
    moved: Vec<Option<usize>>,
    /// Per grounded action: contract conditions whose relaxed check depends on where the
    /// robot and the movable bodies are (kind, arguments).
    geometric: Vec<Vec<GeometricCheck>>,
    /// Goal contract calls whose provider has a goal relaxation: (goal index, contract,
    /// arguments).
    goal_checks: Vec<(usize, ContractId, Vec<Term>)>,
    /// Distances between footprints, per pair of bodies and their poses.
    gaps: std::cell::RefCell<HashMap<GapKey, f64>>,
    /// Per grounded action: the never-set variables (unset at the start, written by no action)
    /// its effects assign from; such an effect only ever assigns "unset", no value.
    reads_unset: Vec<Vec<usize>>,
}

fn vkey(v: &Value) -> i64 {
    match v {
        Value::Obj(o) => *o as i64,
        Value::None => -1,
        _ => -2,
    }
}

impl Relaxation {
    pub fn new(inst: &Instance) -> Relaxation {
        let types = &inst.domain.types;
        let mut atoms = HashMap::default();
        let mut atom_labels = vec![];
        let mut var_atoms = vec![vec![]; inst.vars.len()];
        for (g, gv) in inst.vars.iter().enumerate() {
            let var = &inst.domain.variables[gv.var];
            let mut values: Vec<Value> = (0..inst.problem.objects.len())
                .filter(|o| types.ty_within(&inst.problem.objects[*o].1, &var.value))
                .map(Value::Obj)
                .collect();
            if var
                .value
                .0
                .iter()
                .any(|t| types.root(*t) == c3c_model::types::Builtin::None)
            {
                values.push(Value::None);
            }
            for v in values {
                let id = atom_labels.len();
                atoms.insert((g, vkey(&v)), id);
                atom_labels.push(format!("(= {} {})", gv.label, inst.value_text(&v)));
                var_atoms[g].push((v, id));
            }
        }
        let mut moved = vec![None; inst.problem.objects.len()];
        // The object whose pose each grounded variable is, if any (for "this object has moved").
        let mut pose_of = vec![None; inst.vars.len()];
        for (o, m) in moved.iter_mut().enumerate() {
            if let Some(pv) = inst.pose_var[o] {
                *m = Some(atom_labels.len());
                atom_labels.push(format!("`{}` moved", inst.problem.objects[o].0));
                if let Some(slot) = pose_of.get_mut(pv) {
                    *slot = Some(o);
                }
            }
        }
        // Variables some action writes (whatever the value).
        let mut written = vec![false; inst.vars.len()];
        for ga in &inst.actions {
            for e in &inst.domain.actions[ga.action].effects {
                let objs: Option<crate::VarArgs> = e
                    .args
                    .iter()
                    .map(|t| inst.static_value(t, &ga.binding).and_then(|v| v.as_obj()))
                    .collect();
                if let Some(g) = objs.and_then(|o| inst.var_index.get(&(e.var, o)).copied()) {
                    written[g] = true;
                }
            }
        }
        let never_set = |t: &Term, binding: &[Value]| -> Option<usize> {
            let Term::Var(v, args) = t else { return None };
            let objs: Option<crate::VarArgs> = args
                .iter()
                .map(|a| inst.static_value(a, binding).and_then(|x| x.as_obj()))
                .collect();
            let g = *inst.var_index.get(&(*v, objs?))?;
            (inst.init.0.get(g) == Some(&Value::Unset) && !written[g]).then_some(g)
        };
        let mut reads_unset = vec![];
        let mut pre = vec![];
        let mut add = vec![];
        let mut geometric = vec![];
        let mut writes: Vec<Vec<usize>> = vec![]; // grounded vars each action writes
        for ga in &inst.actions {
            let a = &inst.domain.actions[ga.action];
            pre.push(
                ga.pre
                    .iter()
                    .filter_map(|(g, v)| atoms.get(&(*g, vkey(v))).copied())
                    .collect(),
            );
            let mut adds = vec![];
            let mut w = vec![];
            let mut unset_reads = vec![];
            for e in &a.effects {
                let objs: Option<crate::VarArgs> = e
                    .args
                    .iter()
                    .map(|t| inst.static_value(t, &ga.binding).and_then(|v| v.as_obj()))
                    .collect();
                let Some(g) = objs.and_then(|o| inst.var_index.get(&(e.var, o)).copied()) else {
                    continue;
                };
                w.push(g);
                match inst.static_value(&e.value, &ga.binding) {
                    Some(v) if v.is_discrete() => adds.extend(atoms.get(&(g, vkey(&v))).copied()),
                    Some(_) => {}
                    // A never-set variable: the effect assigns "unset", which no atom is.
                    None if never_set(&e.value, &ga.binding).is_some() => {
                        unset_reads.extend(never_set(&e.value, &ga.binding));
                    }
                    // Unknown at compile time: any value of the variable.
                    None => adds.extend(var_atoms[g].iter().map(|(_, id)| *id)),
                }
            }
            reads_unset.push(unset_reads);
            // The objects whose pose the action writes, in object order, each once.
            let mut poses: Vec<usize> = w
                .iter()
                .filter_map(|g| pose_of.get(*g).copied().flatten())
                .collect();
            poses.sort_unstable();
            poses.dedup();
            adds.extend(poses.iter().filter_map(|o| moved[*o]));
            add.push(adds);
            writes.push(w);
            let mut geo = vec![];
            for ci in &ga.dynamic {
                if let Cond::Contract(k, _) = &a.requirement[*ci].cond {
                    if inst.contract_of[*k].has_blockers() {
                        geo.push((*k, *ci));
                    }
                }
            }
            geometric.push(geo);
        }
        let mut goal = vec![];
        for c in inst.goal() {
            let item = match &c.cond {
                Cond::Eq(x, y) => atom_for(inst, x, y, &atoms)
                    .or_else(|| atom_for(inst, y, x, &atoms))
                    .map(GoalItem::Atom),
                _ => None,
            };
            let item = item.unwrap_or_else(|| {
                let mut reads = vec![];
                for t in c.cond.terms() {
                    t.visit_vars(&mut |v, args| {
                        let objs: Option<crate::VarArgs> = args
                            .iter()
                            .map(|a| inst.static_value(a, &[]).and_then(|x| x.as_obj()))
                            .collect();
                        if let Some(g) = objs.and_then(|o| inst.var_index.get(&(v, o)).copied()) {
                            reads.push(g);
                        }
                    });
                }
                let writers = (0..inst.actions.len())
                    .filter(|a| writes[*a].iter().any(|g| reads.contains(g)))
                    .collect();
                GoalItem::Test { writers }
            });
            goal.push(item);
        }
        let goal_checks = inst
            .goal()
            .iter()
            .enumerate()
            .filter_map(|(gi, c)| match &c.cond {
                Cond::Contract(k, args) => Some((gi, *k, args.clone())),
                _ => None,
            })
            .collect();
        Relaxation {
            atoms,
            atom_labels,
            pre,
            add,
            goal,
            var_atoms,
            moved,
            geometric,
            goal_checks,
            gaps: Default::default(),
            reads_unset,
        }
    }

    /// Cost of every atom from a state (h_add), `None` = unreachable; plus per-action cost.
    /// Extra relaxed preconditions of each action in a state: "body b has moved" for the
    /// movable bodies whose current placement makes one of its contracts impossible.
    ///
    /// Entries past the actions belong to the goals: goal i at `actions.len() + i` (with
    /// `providers`, for goals `(in-region robot ...)`: the movable bodies in the way).
    pub fn geometric_pre(
        &self,
        inst: &Instance,
        s: &State,
        providers: Option<&ContractContext>,
    ) -> Vec<Vec<usize>> {
        self.geometric_pre_in(inst, s, &inst.config(s), providers)
    }

    /// [`Relaxation::geometric_pre`] with the configuration of `s` given (`cfg` must be
    /// `inst.config(s)`).
    pub fn geometric_pre_in(
        &self,
        inst: &Instance,
        s: &State,
        cfg: &crate::Config,
        providers: Option<&ContractContext>,
    ) -> Vec<Vec<usize>> {
        let w = &inst.problem.world;
        let key = |p: &c3c_geometry::Pose| {
            [
                (p.x * 1e9) as i64,
                (p.y * 1e9) as i64,
                (p.theta * 1e9) as i64,
            ]
        };
        let gap = |a: usize, b: usize| -> f64 {
            let k = (a, b, key(&cfg.poses[a]), key(&cfg.poses[b]));
            if let Some(g) = self.gaps.borrow().get(&k) {
                return *g;
            }
            let g = c3c_geometry::polygon_distance(&footprint(w, cfg, a), &footprint(w, cfg, b));
            self.gaps.borrow_mut().insert(k, g);
            g
        };
        let mut goal_extra = vec![vec![]; self.goal.len()];
        if let Some(cx) = providers {
            for (gi, k, terms) in &self.goal_checks {
                let args: Option<Vec<Value>> = terms.iter().map(|t| inst.eval(t, &[], s)).collect();
                let Some(args) = args else { continue };
                if let Some(objects) = inst.contract_of[*k].goal_blockers(cx, &args, cfg) {
                    goal_extra[*gi] = objects.iter().filter_map(|o| self.moved[*o]).collect();
                }
            }
        }
        let per_action: Vec<Vec<usize>> = self
            .geometric
            .iter()
            .zip(&inst.actions)
            .map(|(checks, ga)| {
                let mut extra = vec![];
                for (k, ci) in checks {
                    let requirement = &inst.domain.actions[ga.action].requirement;
                    let Some(Cond::Contract(_, terms)) = requirement.get(*ci).map(|c| &c.cond)
                    else {
                        continue;
                    };
                    let args: Vec<Option<Value>> =
                        terms.iter().map(|t| inst.eval(t, &ga.binding, s)).collect();
                    if let Some(bodies) = inst.contract_of[*k].blockers(&args, w, cfg, &gap) {
                        extra.extend(bodies.iter().filter_map(|b| self.moved[*b]));
                    }
                }
                extra
            })
            .collect();
        per_action.into_iter().chain(goal_extra).collect()
    }

    fn costs(&self, s: &State, extra: &[Vec<usize>]) -> (Vec<Option<f64>>, Vec<Option<f64>>) {
        let (cost, act, _) = self.costs_with_supporters(s, extra);
        (cost, act)
    }

    /// h_add costs of atoms and actions, and the best supporter (cheapest achiever) of each atom.
    fn costs_with_supporters(&self, s: &State, extra: &[Vec<usize>]) -> Costs {
        let mut supporter = vec![None; self.atom_labels.len()];
        let mut cost = vec![None; self.atom_labels.len()];
        for (g, list) in self.var_atoms.iter().enumerate() {
            if let Some(v) = s.0.get(g) {
                for (val, id) in list {
                    if same(val, v) {
                        cost[*id] = Some(0.0);
                    }
                }
            }
        }
        let mut act = vec![None; self.pre.len()];
        loop {
            let mut changed = false;
            for (a, act_cost) in act.iter_mut().enumerate() {
                let mut c = 1.0;
                let mut ok = true;
                for p in self.pre[a].iter().chain(extra.get(a).into_iter().flatten()) {
                    match cost[*p] {
                        Some(x) => c += x,
                        None => {
                            ok = false;
                            break;
                        }
                    }
                }
                if !ok {
                    continue;
                }
                if act_cost.is_none_or(|x| c < x) {
                    *act_cost = Some(c);
                }
                for q in &self.add[a] {
                    if cost[*q].is_none_or(|x| c < x - 1e-12) {
                        cost[*q] = Some(c);
                        supporter[*q] = Some(a);
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        (cost, act, supporter)
    }

    /// The FF heuristic of a state: the number of actions in a relaxed plan extracted from the
    /// h_add best supporters (each action counted once); `None` if the relaxation proves the
    /// goal unreachable from the state. `goal_holds[i]` says whether goal i already holds.
    pub fn h(&self, s: &State, goal_holds: &[bool], extra: &[Vec<usize>]) -> Option<f64> {
        let (cost, act, supporter) = self.costs_with_supporters(s, extra);
        let mut in_plan = vec![false; self.pre.len()];
        let mut queue: Vec<usize> = vec![];
        let mut seen = vec![false; self.atom_labels.len()];
        let mut plan_len = 0usize;
        let mut final_steps = 0usize;
        let mut take = |a: usize, queue: &mut Vec<usize>, in_plan: &mut Vec<bool>| {
            if !in_plan[a] {
                in_plan[a] = true;
                plan_len += 1;
                queue.extend(
                    self.pre[a]
                        .iter()
                        .chain(extra.get(a).into_iter().flatten())
                        .copied(),
                );
            }
        };
        for (i, g) in self.goal.iter().enumerate() {
            if goal_holds.get(i).copied().unwrap_or(false) {
                continue;
            }
            for e in extra.get(self.pre.len() + i).into_iter().flatten() {
                cost[*e]?;
                queue.push(*e);
            }
            match g {
                GoalItem::Atom(a) => {
                    cost[*a]?;
                    queue.push(*a);
                }
                GoalItem::Test { writers } => {
                    let best = writers
                        .iter()
                        .filter_map(|w| act[*w].map(|c| (c, *w)))
                        .min_by(|x, y| x.0.total_cmp(&y.0))?;
                    // The step that makes the test true comes after everything the test
                    // needs first (the bodies in the way), so it counts on its own even when
                    // the same grounded action also serves as one of those.
                    final_steps += 1;
                    queue.extend(
                        self.pre[best.1]
                            .iter()
                            .chain(extra.get(best.1).into_iter().flatten())
                            .copied(),
                    );
                }
            }
            while let Some(atom) = queue.pop() {
                if seen[atom] || cost[atom] == Some(0.0) {
                    continue;
                }
                seen[atom] = true;
                if let Some(a) = supporter[atom] {
                    take(a, &mut queue, &mut in_plan);
                }
            }
        }
        Some((plan_len + final_steps) as f64)
    }

    /// Explains each goal the relaxation cannot reach from the initial state.
    pub fn explain_unreachable(
        &self,
        inst: &Instance,
        goal_holds: &[bool],
    ) -> Vec<(usize, String)> {
        let (cost, act) = self.costs(&inst.init, &[]);
        let mut out = vec![];
        for (i, g) in self.goal.iter().enumerate() {
            if goal_holds.get(i).copied().unwrap_or(false) {
                continue;
            }
            let text = inst.cond_text(&inst.goal()[i].cond, &[]);
            match g {
                GoalItem::Atom(a) if cost[*a].is_none() => {
                    let mut why = vec![];
                    let achievers: Vec<usize> = (0..self.add.len())
                        .filter(|x| self.add[*x].contains(a))
                        .collect();
                    for x in &achievers {
                        let missing: Vec<&str> = self.pre[*x]
                            .iter()
                            .filter(|p| cost[**p].is_none())
                            .map(|p| self.atom_labels[*p].as_str())
                            .collect();
                        why.push(format!(
                            "{} needs {}, which is unreachable",
                            inst.actions[*x].label,
                            missing.join(" and ")
                        ));
                    }
                    let (var, value) = self.atom_parts(*a);
                    let pruned = self.pruned_achievers(inst, var, value);
                    why.extend(pruned);
                    why.extend(self.unset_writers(inst, var));
                    if why.is_empty() {
                        why.push("no action assigns this value".into());
                    }
                    out.push((
                        i,
                        format!("goal `{text}` is unreachable: {}", why.join("; ")),
                    ));
                }
                GoalItem::Test { writers, .. } if writers.iter().all(|w| act[*w].is_none()) => {
                    let reason = if writers.is_empty() {
                        "no action changes what it reads".to_string()
                    } else {
                        let names: Vec<&str> = writers
                            .iter()
                            .map(|w| inst.actions[*w].label.as_str())
                            .collect();
                        format!(
                            "the actions that could make it true ({}) can never apply",
                            names.join(", ")
                        )
                    };
                    out.push((i, format!("goal `{text}` is unreachable: {reason}")));
                }
                _ => {}
            }
        }
        out
    }

    /// Groundings that write variable `g` only from never-set variables, explained.
    fn unset_writers(&self, inst: &Instance, g: usize) -> Vec<String> {
        let mut out = vec![];
        for (x, ga) in inst.actions.iter().enumerate() {
            if self.reads_unset[x].is_empty() {
                continue;
            }
            let writes_g = inst.domain.actions[ga.action].effects.iter().any(|e| {
                let objs: Option<crate::VarArgs> = e
                    .args
                    .iter()
                    .map(|t| inst.static_value(t, &ga.binding).and_then(|v| v.as_obj()))
                    .collect();
                objs.and_then(|o| inst.var_index.get(&(e.var, o)).copied()) == Some(g)
            });
            if writes_g {
                let names: Vec<String> = self.reads_unset[x]
                    .iter()
                    .map(|u| format!("`{}`", inst.vars[*u].label))
                    .collect();
                out.push(format!(
                    "{} assigns `{}` from {}, which is never set (not in `:init`, written by no action), so it can only make it unset",
                    ga.label,
                    inst.vars[g].label,
                    names.join(" and ")
                ));
            }
        }
        out
    }

    fn atom_parts(&self, a: usize) -> (usize, i64) {
        self.atoms
            .iter()
            .find(|(_, id)| **id == a)
            .map(|(k, _)| *k)
            .unwrap_or((0, 0))
    }

    /// Pruned groundings whose effects would have achieved (var = value), with their reasons
    /// (built now: grounding keeps none).
    fn pruned_achievers(&self, inst: &Instance, g: usize, value: i64) -> Vec<String> {
        let gv = &inst.vars[g];
        let select = |action: usize, binding: &[Value]| {
            // Only groundings whose effects would assign exactly this variable this value.
            let writes = inst.domain.actions[action].effects.iter().any(|e| {
                e.var == gv.var
                    && e.args.len() == gv.args.len()
                    && e.args.iter().zip(&gv.args).all(|(t, o)| {
                        inst.static_value(t, binding).and_then(|v| v.as_obj()) == Some(*o)
                    })
                    && inst
                        .static_value(&e.value, binding)
                        .is_some_and(|v| vkey(&v) == value)
            });
            // ... and that do not already need it (`jump` from the goal onto the goal).
            let needs_it = || {
                inst.domain.actions[action]
                    .requirement
                    .iter()
                    .any(|c| match &c.cond {
                        Cond::Eq(Term::Var(v, args), x) | Cond::Eq(x, Term::Var(v, args)) => {
                            *v == gv.var
                                && args.len() == gv.args.len()
                                && args.iter().zip(&gv.args).all(|(t, o)| {
                                    inst.static_value(t, binding).and_then(|v| v.as_obj())
                                        == Some(*o)
                                })
                                && inst
                                    .static_value(x, binding)
                                    .is_some_and(|v| vkey(&v) == value)
                        }
                        _ => false,
                    })
            };
            writes && !needs_it()
        };
        inst.pruned_where(usize::MAX, select)
            .into_iter()
            .map(|p| format!("{} is impossible: {}", p.label, p.reason))
            .collect()
    }

    /// Whether the goal items of the relaxation are all reachable from the initial state.
    pub fn reachable_actions(&self, inst: &Instance) -> Vec<bool> {
        let (_, act) = self.costs(&inst.init, &[]);
        act.iter().map(Option::is_some).collect()
    }

    /// Per grounded action: the discrete requirements `(variable, value)` (indices into
    /// [`super::GroundAction::pre`]) that the relaxation never reaches from the initial state.
    pub fn unreachable_pre(&self, inst: &Instance) -> Vec<Vec<usize>> {
        let (cost, _) = self.costs(&inst.init, &[]);
        inst.actions
            .iter()
            .map(|ga| {
                (0..ga.pre.len())
                    .filter(|i| {
                        let (g, v) = &ga.pre[*i];
                        self.atoms
                            .get(&(*g, vkey(v)))
                            .is_none_or(|a| cost[*a].is_none())
                    })
                    .collect()
            })
            .collect()
    }
}

fn atom_for(
    inst: &Instance,
    var: &Term,
    value: &Term,
    atoms: &HashMap<(usize, i64), usize>,
) -> Option<usize> {
    let Term::Var(v, args) = var else { return None };
    let objs: Option<crate::VarArgs> = args
        .iter()
        .map(|t| inst.static_value(t, &[]).and_then(|x| x.as_obj()))
        .collect();
    let g = *inst.var_index.get(&(*v, objs?))?;
    let val = inst.static_value(value, &[])?;
    atoms.get(&(g, vkey(&val))).copied()
}
