//! Checks shared by the importer targets (`mod common;` in each).

use trlb::geometry::{self, Footprint};
use trlb::{Instance, Side};

/// Properties of every instance an importer returns, checked without the planner's
/// validator: it round-trips through `trlb-instance/1` (same objects, same bytes when written
/// again), ids are `0..n` when `sequential_ids`, every start and goal footprint lies inside the
/// workspace and no two overlap (brute force, up to 300 objects).
pub fn check_instance(inst: &Instance, sequential_ids: bool) {
    let n = inst.len();
    assert!(n >= 1, "an instance has objects");
    let once = trlb_io::instance_to_json(inst);
    let again = trlb_io::instance_from_json(&once)
        .unwrap_or_else(|e| panic!("a written instance reads back: {e}\n{once}"));
    assert_eq!(again.len(), n, "object count after the round trip");
    assert_eq!(again.objects(), inst.objects(), "objects after the round trip");
    assert_eq!(again.workspace(), inst.workspace());
    assert_eq!(
        trlb_io::instance_to_json(&again),
        once,
        "written twice, same bytes"
    );
    if sequential_ids {
        for (k, o) in inst.objects().iter().enumerate() {
            assert_eq!(o.id, k as u64, "object {k} has id {}", o.id);
        }
    }
    let ws = inst.workspace();
    let tol = ws.tolerance();
    for side in [Side::Start, Side::Goal] {
        let fps: Vec<Footprint> = inst.footprints(side);
        for (i, f) in fps.iter().enumerate() {
            let by = geometry::outside_by(f, &ws);
            assert!(
                by <= tol,
                "object {i} sticks out by {by} in the {side} arrangement"
            );
        }
        if n <= 300 {
            for i in 0..n {
                for j in i + 1..n {
                    assert!(
                        !geometry::overlaps(&fps[i], &fps[j], tol),
                        "objects {i} and {j} overlap in the {side} arrangement"
                    );
                }
            }
        }
    }
}

/// Splits fuzz bytes at the first NUL byte into two UTF-8 texts (the second is `None` without
/// a NUL); `None` when either part is not UTF-8.
pub fn split_texts(data: &[u8]) -> Option<(&str, Option<&str>)> {
    match data.iter().position(|&b| b == 0) {
        None => Some((std::str::from_utf8(data).ok()?, None)),
        Some(i) => Some((
            std::str::from_utf8(&data[..i]).ok()?,
            Some(std::str::from_utf8(&data[i + 1..]).ok()?),
        )),
    }
}
