//! The execution monitors of a step: what its contracts say the executive must keep true while
//! it runs ([`Contract::monitor`](super::provider::Contract::monitor)), collected from the
//! requirement of the step's ground action. The executive monitors these; `c3c render` draws
//! them, and the routes the contracts certify ([`step_routes`]).

use super::config_ext::state_of;
use super::context::ContractContext;
use super::provider::{Contract, Mode, Monitor, Route};
use super::{Config, Instance, State, Value};
use c3c_model::Cond;

/// The monitors of ground action `action` (an index of [`Instance::actions`]) run with
/// parameter values `params` from configuration `before`: the [`Contract::monitor`] of every
/// contract of its requirement whose arguments evaluate, in requirement order.
///
/// Arguments are evaluated in the state `before` stands for (its world-bound variables; a
/// requirement whose arguments read any other variable, or that has no monitor, gives none).
/// A monitor does not depend on the contract mode (the mode decides how the executive checks
/// it), so the contracts are asked in a context of either mode.
///
/// [`Contract::monitor`]: super::provider::Contract::monitor
pub fn step_monitors(
    inst: &Instance,
    action: usize,
    params: &[Value],
    before: &Config,
) -> Vec<Monitor> {
    let cx = ContractContext::new(&inst.problem.world, Mode::Global);
    step_contracts(inst, action, params, before, |c, vals| {
        c.monitor(&cx, vals, before)
    })
}

/// The routes of ground action `action` run with `params` from `before`, as its contracts
/// certify them in `cx`'s mode ([`Contract::route`] of every contract of its requirement that
/// holds there, in requirement order; arguments evaluated as for [`step_monitors`]).
pub fn step_routes(
    inst: &Instance,
    cx: &ContractContext,
    action: usize,
    params: &[Value],
    before: &Config,
) -> Vec<Route> {
    step_contracts(inst, action, params, before, |c, vals| {
        (c.decide(cx, vals, before) == Some(true))
            .then(|| c.route(cx, vals, before))
            .flatten()
    })
}

/// `ask` of every contract of the requirement of ground action `action` whose arguments
/// evaluate in the state `before` stands for, in requirement order.
fn step_contracts<T>(
    inst: &Instance,
    action: usize,
    params: &[Value],
    before: &Config,
    ask: impl Fn(&dyn Contract, &[Value]) -> Option<T>,
) -> Vec<T> {
    let Some(ga) = inst.actions.get(action) else {
        return vec![];
    };
    let Some(a) = inst.domain.actions.get(ga.action) else {
        return vec![];
    };
    let state = state_of(inst, &State(vec![Value::Unset; inst.vars.len()]), before);
    a.requirement
        .iter()
        .filter_map(|c| match &c.cond {
            Cond::Contract(k, args) => {
                let vals: Option<Vec<Value>> =
                    args.iter().map(|t| inst.eval(t, params, &state)).collect();
                ask(*inst.contract_of.get(*k)?, &vals?)
            }
            _ => None,
        })
        .collect()
}
