//! Any text as a plan of the corpus' good instance: `plan_and_schedule_from_json` (behind
//! `plan_from_json`) returns actions and a schedule or an error, never panics; the validator
//! then accepts or rejects the actions, never panics; an accepted schedule round-trips.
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
    if let Ok((actions, schedule)) = trlb_io::plan_and_schedule_from_json(instance(), text) {
        let _ = trlb::validate(instance(), &actions);
        // An accepted schedule is written back and reads again to the same bits.
        if schedule.is_some() {
            let plan = trlb::Plan {
                actions,
                stats: trlb::Stats::default(),
                schedule,
            };
            let written = trlb_io::plan_to_json(instance(), &plan, None);
            let again = trlb_io::plan_and_schedule_from_json(instance(), &written).expect("a written plan reads back");
            assert_eq!(again, (plan.actions, plan.schedule), "{written}");
        }
    }
});
