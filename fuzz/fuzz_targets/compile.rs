//! Checker and compiler: any text as a problem of the shipped domain, and as a domain with the
//! shipped toy problem. Errors are diagnostics; a checked pair always compiles.
#![no_main]
use libfuzzer_sys::fuzz_target;

const TOY: &str = include_str!("../../problems/toy.c3");

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = c3c_fuzz::check_compile(c3c_fuzz::DOMAIN, text);
    let _ = c3c_fuzz::check_compile(text, TOY);
});
