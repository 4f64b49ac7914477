//! The semantics of conditions and effects on states, shared by the planner and the
//! validator: whether a condition holds, which goals hold, the state after an action, and an
//! action's cost.

use super::context::ContractContext;
use super::{same, Instance, State, Value};
use c3c_model::Cond;
use thiserror::Error;

/// Weight of the distance the robot travels in the default action cost (1 per action).
pub const DISTANCE_WEIGHT: f64 = 0.1;

/// Largest cost of one step: a `:cost` above it (or not finite, e.g. `(* 1e308 1e308)`) is an
/// error, so that the cost of any plan the search can hold stays a finite number.
pub const MAX_STEP_COST: f64 = 1e15;

/// An action's `:cost` that has no value in a state, or a value out of range.
#[derive(Clone, Debug, Error, PartialEq)]
#[error("the cost `{expr}` of `{action}` {}", match .value {
    None => "has no value in this state (it must be a real)".to_string(),
    Some(v) => format!("is {v:e} in this state: a step costs at most {MAX_STEP_COST:e}"),
})]
pub struct CostError {
    pub action: String,
    pub expr: String,
    /// The value when it is out of range (`None`: no value).
    pub value: Option<f64>,
}

impl Instance {
    /// Whether condition `c` holds in state `s` (configuration `cfg`) under `env`. A condition
    /// with a term that has no value does not hold.
    pub fn holds(
        &self,
        cx: &ContractContext,
        c: &Cond,
        env: &[Value],
        s: &State,
        cfg: &super::Config,
    ) -> bool {
        match c {
            Cond::Eq(a, b) | Cond::Neq(a, b) => {
                let eq = matches!(c, Cond::Eq(..));
                match (self.eval(a, env, s), self.eval(b, env, s)) {
                    (Some(x), Some(y)) => same(&x, &y) == eq,
                    _ => false,
                }
            }
            Cond::Contract(k, args) => {
                let vals: Option<Vec<Value>> = args.iter().map(|t| self.eval(t, env, s)).collect();
                match vals {
                    Some(v) => cx.check(self.contract_of[*k], &v, cfg),
                    None => false,
                }
            }
        }
    }

    /// Which goal conditions hold in `s`.
    pub fn goal_holds(&self, cx: &ContractContext, s: &State) -> Vec<bool> {
        self.goal_holds_in(cx, s, &self.config(s))
    }

    /// [`Instance::goal_holds`] with the configuration of `s` given (`cfg` must be
    /// `self.config(s)`).
    pub fn goal_holds_in(&self, cx: &ContractContext, s: &State, cfg: &super::Config) -> Vec<bool> {
        self.goal()
            .iter()
            .map(|g| self.holds(cx, &g.cond, &[], s, cfg))
            .collect()
    }

    /// The state after applying action `a` (a domain action index) with parameters `env` in
    /// `s` (effects are simultaneous: every value is computed in `s`); `None` if an effect has
    /// no value.
    pub fn apply(&self, a: usize, env: &[Value], s: &State) -> Option<State> {
        let mut next = s.clone();
        for e in &self.domain.actions[a].effects {
            let objs: Option<crate::VarArgs> = e
                .args
                .iter()
                .map(|t| self.eval(t, env, s).and_then(|v| v.as_obj()))
                .collect();
            let g = *self.var_index.get(&(e.var, objs?))?;
            next.0[g] = self.eval(&e.value, env, s)?;
        }
        Some(next)
    }

    /// The cost of action `a` with `env` from `s` to `next`: its `:cost` evaluated in `s`
    /// (negative counts as 0), or `1 + 0.1 × d` for the distance `d` the robot moves.
    pub fn step_cost(
        &self,
        a: usize,
        env: &[Value],
        s: &State,
        next: &State,
    ) -> Result<f64, CostError> {
        let action = &self.domain.actions[a];
        if let Some(c) = &action.cost {
            let error = |value| CostError {
                action: action.name.clone(),
                expr: self.term_text(c, env),
                value,
            };
            return match self.eval(c, env, s).and_then(|v| v.as_real()) {
                Some(v) if v.is_nan() => Err(error(None)),
                Some(v) if v > MAX_STEP_COST => Err(error(Some(v))),
                Some(v) => Ok(v.max(0.0)),
                None => Err(error(None)),
            };
        }
        let (before, after) = (self.robot_pose(s), self.robot_pose(next));
        Ok(1.0 + DISTANCE_WEIGHT * before.distance_xy(&after))
    }
}
