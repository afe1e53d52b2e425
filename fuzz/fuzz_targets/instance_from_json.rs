//! Any text: `instance_from_json` returns a valid instance or an error, never panics or hangs;
//! an accepted instance survives a write/read round trip unchanged.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(inst) = trlb_io::instance_from_json(text) {
        let once = trlb_io::instance_to_json(&inst);
        let again = trlb_io::instance_from_json(&once).expect("a written instance reads back");
        assert_eq!(trlb_io::instance_to_json(&again), once);
    }
});
