//! Start and goal texts of a TRLB arrangement pair, split at the first NUL byte (without one,
//! the text is both start and goal): `trlb_pair_from_json` returns an instance or an error,
//! never panics or hangs; an accepted instance passes `common::check_instance` (round trip,
//! ids 0..n, containment, no overlaps) and every object has the same shape.
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((start, goal)) = common::split_texts(data) else {
        return;
    };
    let goal = goal.unwrap_or(start);
    if let Ok(inst) = trlb_io::trlb_pair_from_json(start, goal, None) {
        common::check_instance(&inst, true);
        let first = &inst.objects()[0].shape;
        assert!(
            inst.objects().iter().all(|o| &o.shape == first),
            "one shape for all"
        );
    }
});
