//! Any bytes as a model file: parsing ends in a model or a located error, never a panic, a
//! stack overflow or a hang (libFuzzer's `-timeout` reports a slow input).
#![no_main]

use libfuzzer_sys::fuzz_target;

mod common;

fuzz_target!(|data: &[u8]| {
    let file = common::file_name(data);
    if let Err(e) = walker_derive::model::parse_model_bytes(&file, data) {
        common::assert_located(&file, &e.to_string());
    }
});
