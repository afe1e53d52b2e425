use super::*;

fn spec(s: &str) -> GeneratorSpec {
    s.parse().unwrap_or_else(|e| panic!("{s}: {e}"))
}

fn gen_ok(s: &str) -> Instance {
    generate(&spec(s)).unwrap_or_else(|e| panic!("{s}: {e}"))
}

/// Validity is by construction (Instance::new ran); density within 1 % of the target.
fn check_density(s: &str) {
    let sp = spec(s);
    let inst = gen_ok(s);
    assert_eq!(inst.len(), sp.n, "{s}");
    let d = inst.density();
    assert!((d - sp.density).abs() <= 0.01 * sp.density, "{s}: density {d}");
}

#[test]
fn discs_reach_density_0_6_from_5_to_200_objects() {
    for n in [5, 6, 7, 8, 10, 20, 50, 100, 200] {
        check_density(&format!("discs:n={n}:density=0.6:seed=1"));
    }
    check_density("discs:n=40:density=0.6:sizes=mixed:seed=2");
}

#[test]
fn other_shapes_reach_density_0_4() {
    for fam in ["rectangles", "ellipses", "polygons", "mixed"] {
        for n in [10, 40] {
            check_density(&format!("{fam}:n={n}:density=0.4:seed=3"));
        }
    }
    check_density("rectangles:n=30:density=0.4:aspect=0.3:seed=4");
    check_density("polygons:n=20:density=0.4:shapes=L+T+U:seed=5");
}

#[test]
fn polygons_use_concave_library_shapes() {
    let inst = gen_ok("polygons:n=30:density=0.4:shapes=U+E:seed=1");
    assert!((0..inst.len()).all(|i| inst.shape_geometry(i).num_parts() > 1));
    let mixed = gen_ok("mixed:n=40:seed=2");
    let kinds: std::collections::BTreeSet<&str> = mixed.objects().iter().map(|o| o.shape.kind()).collect();
    assert_eq!(kinds.len(), 4, "{kinds:?}");
}

#[test]
fn same_spec_same_instance_other_seed_other_instance() {
    let a = gen_ok("mixed:n=25:density=0.4:seed=9");
    let b = gen_ok("mixed:n=25:density=0.4:seed=9");
    let c = gen_ok("mixed:n=25:density=0.4:seed=10");
    assert_eq!(a.objects(), b.objects());
    assert_ne!(a.objects(), c.objects());
    assert_eq!(a.name(), Some("gen:mixed:n=25:density=0.4:seed=9"));
}

#[test]
fn dense_small_and_lattice_families() {
    for n in 5..=8 {
        let inst = gen_ok(&format!("dense-small:n={n}:seed=0"));
        assert!((inst.density() - 0.5).abs() < 1e-9);
    }
    for n in [3, 6, 9, 12, 20, 35] {
        gen_ok(&format!("lattice:n={n}:seed=0"));
    }
    let inst = gen_ok("lattice:n=15:seed=1");
    let r = match inst.objects()[0].shape {
        Shape::Disc { radius } => radius,
        _ => panic!("lattice objects are discs"),
    };
    // Neighbouring cells are exactly 2r + 0.01r apart.
    let mut xs: Vec<f64> = inst.objects().iter().map(|o| o.start.x).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    assert!(
        xs.windows(2).all(|w| ((w[1] - w[0]) - 2.01 * r).abs() < 1e-9),
        "{xs:?}"
    );
    assert!(inst.objects().iter().any(|o| o.start != o.goal));
}

#[test]
fn spec_text_round_trips_and_bad_specs_are_refused() {
    for s in [
        "discs:n=20:density=0.5:seed=3",
        "rectangles:n=30:density=0.4:aspect=0.3:seed=0",
        "polygons:n=12:density=0.4:shapes=L+T:seed=1",
        "lattice:n=15:density=0.5:gap=0.1:seed=0",
        "mixed:n=4:density=0.3:sizes=equal:width=600:height=900:seed=2",
    ] {
        assert_eq!(spec(s).to_string(), s);
    }
    assert_eq!(spec("disks:n=3").to_string(), "discs:n=3:density=0.4:seed=0");
    for bad in [
        "discs",
        "circles:n=3",
        "discs:n=3:density=1.5",
        "discs:n=0",
        "discs:n=3:colour=red",
        "polygons:n=3:shapes=Q",
        "rectangles:n=3:aspect=2",
        "discs:n=x",
    ] {
        assert!(
            matches!(bad.parse::<GeneratorSpec>(), Err(GenerateError::BadSpec(_))),
            "{bad}"
        );
    }
}

#[test]
fn impossible_specs_fail_with_a_reason() {
    // One disc at density 0.9 is wider than the workspace.
    assert!(matches!(
        generate(&spec("discs:n=1:density=0.9")),
        Err(GenerateError::DoesNotFit { .. })
    ));
    assert!(matches!(
        generate(&spec("lattice:n=4:density=0.95")),
        Err(GenerateError::DoesNotFit { .. })
    ));
    // Two discs at density 0.6 cannot fit in a square (the best is about 0.54).
    let e = generate(&spec("discs:n=2:density=0.6"));
    assert!(matches!(e, Err(GenerateError::PackingFailed { .. })), "{e:?}");
}

#[test]
fn repeated_and_empty_keys_are_refused_by_the_parser() {
    for (s, msg) in [
        (
            "discs:n=5:n=6",
            "invalid generator spec: n is given twice in \"discs:n=5:n=6\"",
        ),
        (
            "discs:n=5:Seed=1:seed=2",
            "invalid generator spec: seed is given twice",
        ),
        (
            "polygons:n=3:shapes=",
            "invalid generator spec: shapes= has no value in \"polygons:n=3:shapes=\"",
        ),
        (
            "discs:n=5:density= ",
            "invalid generator spec: density= has no value",
        ),
    ] {
        let e = s.parse::<GeneratorSpec>().unwrap_err().to_string();
        assert!(e.starts_with(msg), "{s}: {e}");
    }
    assert_eq!(spec("discs:n=5:seed=2").seed, 2);
}

/// Mixed shapes at 300 objects and density 0.3: the sweeps alone leave a few objects caught in
/// concave polygons' notches there (this failed before the repairs), and both arrangements
/// must still come out feasible (`Instance::new` checked them); the same spec gives the same
/// instance.
#[test]
fn mixed_shapes_pack_at_300_objects() {
    for s in ["mixed:n=300:density=0.3:seed=0", "mixed:n=300:density=0.5:seed=1"] {
        check_density(s);
    }
    let a = gen_ok("mixed:n=300:density=0.3:seed=2");
    let b = gen_ok("mixed:n=300:density=0.3:seed=2");
    assert_eq!(a.objects(), b.objects());
    let kinds: std::collections::BTreeSet<&str> = a.objects().iter().map(|o| o.shape.kind()).collect();
    assert_eq!(kinds.len(), 4, "{kinds:?}");
}

/// Rectangles and polygons at a few hundred objects and density 0.5 (the grid of the
/// relaxation and the repairs on other shapes than the mix).
#[test]
fn rectangles_and_polygons_pack_densely() {
    check_density("rectangles:n=200:density=0.5:seed=0");
    check_density("polygons:n=150:density=0.45:seed=0");
}

#[test]
fn uniform_placement_makes_valid_reproducible_tables_and_refuses_what_it_cannot_reach() {
    for s in [
        "discs:n=40:density=0.45:placement=uniform:seed=1",
        "mixed:n=30:density=0.3:placement=uniform:seed=2",
        "rectangles:n=20:density=0.3:aspect=0.3:placement=uniform:seed=3",
    ] {
        check_density(s);
        let poses = |i: &Instance| i.objects().iter().map(|o| (o.start, o.goal)).collect::<Vec<_>>();
        assert_eq!(
            poses(&gen_ok(s)),
            poses(&gen_ok(s)),
            "{s}: same spec, same instance"
        );
        assert_eq!(spec(s).to_string(), s, "the canonical form keeps the placement");
        // Not the packer's arrangement: the key changes what is made.
        let packed = s.replace(":placement=uniform", "");
        assert_ne!(
            gen_ok(s).objects()[0].start,
            gen_ok(&packed).objects()[0].start,
            "{s}"
        );
    }
    // Rejection placement jams below 0.6, where the packer still succeeds.
    let e = generate(&spec("discs:n=40:density=0.6:placement=uniform")).unwrap_err();
    assert!(matches!(e, GenerateError::PackingFailed { .. }), "{e}");
    gen_ok("discs:n=40:density=0.6");
    for bad in ["lattice:n=6:placement=uniform", "discs:n=6:placement=random"] {
        assert!(bad.parse::<GeneratorSpec>().is_err(), "{bad}");
    }
}

/// Rejection placement honours a reach as the packer does: every start and goal of a table
/// made for a robot at a corner lies inside its reach (a draw out of reach is rejected).
#[test]
fn uniform_placement_keeps_every_pose_in_reach() {
    let s = spec("discs:n=20:density=0.2:placement=uniform:seed=4");
    let mut robot = crate::types::RobotModel::default_for(&s.workspace);
    robot.base = (0.0, 0.0);
    robot.reach = crate::reach::Reach::Radius {
        min: 0.0,
        max: 0.7 * s.workspace.width.hypot(s.workspace.height),
    };
    let inst = crate::generate::generate_for(&s, &robot).unwrap();
    for o in inst.objects() {
        assert!(inst.reaches(&o.start) && inst.reaches(&o.goal), "object {}", o.id);
    }
}
