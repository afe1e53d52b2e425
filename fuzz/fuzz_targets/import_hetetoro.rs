//! A heteTORO instance text, optionally followed by a NUL byte and one shape-file text:
//! `hetetoro_from_json` returns an instance or an error, never panics or hangs. The shape
//! library serves the fuzzed shape text for the first name asked for, a fixed small valid
//! outline for other plain names (letters, digits, `_`, `-`) and an error for the rest. An
//! accepted instance passes `common::check_instance` (round trip, ids 0..n, containment, no
//! overlaps).
#![no_main]

mod common;

use std::cell::RefCell;

use libfuzzer_sys::fuzz_target;

/// A unit-sized concave outline (an L), valid.
const FIXED: &str = r#"{"center": [0, 0], "radius": 0.5,
  "points": [[-0.5, -0.5], [0.5, -0.5], [0.5, 0], [0, 0], [0, 0.5], [-0.5, 0.5]]}"#;

fuzz_target!(|data: &[u8]| {
    let Some((text, shape)) = common::split_texts(data) else {
        return;
    };
    let first: RefCell<Option<String>> = RefCell::new(None);
    let library = |name: &str| -> Result<String, trlb_io::IoError> {
        let mut first = first.borrow_mut();
        if let Some(shape) = shape {
            if first.as_deref().is_none_or(|f| f == name) {
                *first = Some(name.to_string());
                return Ok(shape.to_string());
            }
        }
        if !name.is_empty()
            && name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            Ok(FIXED.to_string())
        } else {
            Err(trlb_io::IoError::Format {
                file: None,
                msg: format!("no shape named {name:?}"),
            })
        }
    };
    if let Ok(inst) = trlb_io::hetetoro_from_json(text, &library, None) {
        common::check_instance(&inst, true);
    }
});
