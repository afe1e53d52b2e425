//! Any text as a plan of the corpus' good instance: `plan_from_json` returns actions or an
//! error, never panics; the validator then accepts or rejects the actions, never panics.
#![no_main]

use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;

fn instance() -> &'static trlb::Instance {
    static INST: OnceLock<trlb::Instance> = OnceLock::new();
    INST.get_or_init(|| {
        trlb_io::instance_from_json(include_str!("../../crates/trlb-cli/tests/bad-input/good.json"))
            .expect("the corpus' good instance")
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(actions) = trlb_io::plan_from_json(instance(), text) {
        let _ = trlb::validate(instance(), &actions);
    }
});
