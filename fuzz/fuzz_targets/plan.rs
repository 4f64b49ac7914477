//! The planner with a small budget on generated problems and domains (an extra action with an
//! arbitrary subset of requirements and effects): a plan it returns passes the validator.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|s: c3c_fuzz::Scenario| {
    if let Some(inst) = c3c_fuzz::check_compile(&s.domain(), &s.problem()) {
        c3c_fuzz::check_plan(&inst, u64::from(s.seed));
    }
});
