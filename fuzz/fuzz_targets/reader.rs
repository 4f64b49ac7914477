//! The reader (S-expressions and the AST): any bytes read or give diagnostics, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| c3c_fuzz::check_reader(data));
