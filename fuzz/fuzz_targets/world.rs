//! The world checker, structure-aware: generated worlds (bodies, shapes, poses, supports,
//! goals with edge-case numbers) checked and compiled; never a panic or an internal error.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|s: c3c_fuzz::Scenario| {
    let _ = c3c_fuzz::check_compile(c3c_fuzz::DOMAIN, &s.problem());
});
