//! Several arms through the binary (issue 30; docs/formats.md "Several arms"): `trlb generate
//! --arms two-sided:o=O` makes the setting's table with every pose in some arm's reach, the
//! plans stay in the union of the reaches, `--arms` on a loaded instance of the setting's size
//! gives the same robot, and bad values are exit 2.

use std::path::PathBuf;

use crate::common::{stderr, trlb};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trlb-e2e-arms-model-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn json(path: &PathBuf) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn generate_arms_two_sided_makes_the_settings_table_and_plans_stay_in_reach() {
    for (o, width) in [(0.0, 2000.0), (0.5, 2000.0 / 1.5), (1.0, 1000.0)] {
        let inst = scratch(&format!("two-{o}.json"));
        let arms = format!("two-sided:o={o}");
        let o_ = trlb(&[
            "generate",
            "discs:n=12:density=0.3:seed=3",
            "--arms",
            &arms,
            "-o",
            inst.to_str().unwrap(),
        ]);
        assert!(o_.status.success(), "{}", stderr(&o_));
        let file = json(&inst);
        assert_eq!(file["workspace"]["width"].as_f64(), Some(width), "{file}");
        assert_eq!(file["workspace"]["height"].as_f64(), Some(1000.0));
        let arms_v = file["robot"]["arms"].as_array().unwrap();
        assert_eq!(arms_v.len(), 2);
        assert_eq!(arms_v[0]["base"], serde_json::json!([0.0, 500.0]));
        assert_eq!(arms_v[1]["base"], serde_json::json!([width, 500.0]));
        assert!(file["robot"].get("reach").is_none() && file["robot"].get("base").is_none());
        // The density is over the W x H table.
        let r = file["objects"][0]["shape"]["radius"].as_f64().unwrap();
        let density = 12.0 * std::f64::consts::PI * r * r / (width * 1000.0);
        assert!((density - 0.3).abs() < 1e-9, "{density}");
        // Every pose of the plan in the left square [0, 1000] or the right one.
        let in_some_arm = |x: f64| x <= 1000.0 + 1e-6 || x >= width - 1000.0 - 1e-6;
        let plan = scratch(&format!("plan-{o}.json"));
        let s = trlb(&[
            "solve",
            inst.to_str().unwrap(),
            "--max-expansions",
            "300",
            "-o",
            plan.to_str().unwrap(),
        ]);
        assert!(s.status.success(), "{}", stderr(&s));
        for a in json(&plan)["actions"].as_array().unwrap() {
            assert!(in_some_arm(a["to"][0].as_f64().unwrap()), "o = {o}: {a}");
        }
        // The same arms on the loaded table: the same robot (convert writes it back unchanged).
        let again = scratch(&format!("again-{o}.json"));
        let c = trlb(&["convert", inst.to_str().unwrap(), "-o", again.to_str().unwrap()]);
        assert!(c.status.success(), "{}", stderr(&c));
        assert_eq!(json(&again), file);
        let c = trlb(&[
            "check",
            inst.to_str().unwrap(),
            plan.to_str().unwrap(),
            "--arms",
            &arms,
        ]);
        assert!(c.status.success(), "{}", stderr(&c));
    }
    let inspect = trlb(&["inspect", scratch("two-0.5.json").to_str().unwrap()]);
    let text = String::from_utf8_lossy(&inspect.stdout).to_string();
    assert!(
        text.contains("arms: 2, reaching arm 0 x 0 to 1000, y 0 to 1000; arm 1 x 333.3 to 1333, y 0 to 1000; separation 66.67"),
        "{text}"
    );
}

#[test]
fn bad_arms_are_exit_2_with_the_reason() {
    let out = scratch("bad.json");
    let two = scratch("two-bad.json");
    let g = trlb(&[
        "generate",
        "discs:n=6",
        "--arms",
        "two-sided:o=0.5",
        "-o",
        two.to_str().unwrap(),
    ]);
    assert!(g.status.success(), "{}", stderr(&g));
    for (args, says) in [
        (
            vec!["generate", "discs:n=6", "--arms", "two-sided:o=1.5"],
            "o must lie in [0, 1]",
        ),
        (
            vec!["generate", "discs:n=6", "--arms", "three-sided"],
            "unknown setting",
        ),
        (
            vec!["generate", "discs:n=6", "--arms", "two-sided"],
            "the overlap o= is missing",
        ),
        (
            vec![
                "generate",
                "discs:n=6",
                "--arms",
                "two-sided:o=0.5",
                "--reach",
                "300",
            ],
            "--reach cannot go with --arms",
        ),
        (
            vec!["generate", "discs:n=6:width=700", "--arms", "two-sided:o=0.5"],
            "drop width= from the spec",
        ),
        (
            vec![
                "solve",
                two.to_str().unwrap(),
                "--arms",
                "two-sided:o=0.2",
                "-o",
                out.to_str().unwrap(),
            ],
            "but the two-sided setting of height 1000 is 1666.6666666666667 wide",
        ),
    ] {
        let o = trlb(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
    }
}
