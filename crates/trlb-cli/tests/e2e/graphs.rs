//! Dependency-graph facts on the real shared instances.

use std::time::Duration;

use trlb::graph::{Digraph, strongly_connected_components};
use trlb::primitive::{PrimitiveKind, PrimitiveOptions, PrimitivePlanner, check_primitive_plan};
use trlb::{Budget, PlannerConfig, rng_from_seed, solve};

use crate::common::{Source, sources};

#[test]
fn components_partition_the_moving_objects_and_monotone_pairs_need_no_buffer() {
    for src in sources("components_partition_the_moving_objects_and_monotone_pairs_need_no_buffer") {
        components_and_monotone_pairs(&src);
    }
}

fn components_and_monotone_pairs(src: &Source) {
    let mut monotone_seen = 0;
    for (family, d, n) in [
        ("disks", 0.2, 10),
        ("disks", 0.2, 30),
        ("disks", 0.3, 20),
        ("disks", 0.5, 40),
        ("cuboids", 0.2, 10),
    ] {
        for k in 0..(src.files_in(family, d, n) / 2).min(5) {
            let inst = src.pair(family, d, n, 2 * k, 2 * k + 1);
            let r = trlb::inspect(&inst, &Budget::with_time_limit(Duration::from_secs(2)));
            assert_eq!(
                r.scc_sizes().iter().sum::<usize>(),
                r.moving,
                "{} {family} {d} {n} {k}",
                src.name
            );
            // Rebuild the graph and check the dependency order: no edge from an earlier
            // component into a later one.
            let ids: Vec<u64> = r.components.iter().flatten().copied().collect();
            let pos = |id: u64| ids.iter().position(|&x| x == id).unwrap();
            let comp_of = |id: u64| r.components.iter().position(|c| c.contains(&id)).unwrap();
            for &(a, b) in &r.edges {
                assert!(
                    comp_of(a) >= comp_of(b),
                    "edge {a}->{b} goes to a later component"
                );
            }
            let g = Digraph::from_edges(
                ids.len(),
                &r.edges.iter().map(|&(a, b)| (pos(a), pos(b))).collect::<Vec<_>>(),
            );
            assert_eq!(strongly_connected_components(&g).len(), r.components.len());
            let p = PrimitivePlanner::new(PrimitiveKind::Rbm, PrimitiveOptions::default()).plan(
                &g,
                &mut rng_from_seed(0),
                &Budget::unlimited(),
            );
            check_primitive_plan(&g, &p.actions).unwrap();
            assert_eq!(p.running_buffer == 0, r.monotone);
            if r.monotone {
                monotone_seen += 1;
                assert_eq!(r.lower_bound.value, r.moving);
                let config: PlannerConfig = "RBM-SP-OS".parse().unwrap();
                let out = solve(
                    &inst,
                    &config,
                    0,
                    &Budget::with_time_limit(Duration::from_secs(5)),
                )
                .unwrap();
                let plan = out.plan.unwrap();
                assert_eq!((plan.stats.buffers, plan.stats.actions), (0, r.moving));
            } else {
                assert!(r.lower_bound.value > r.moving);
            }
        }
    }
    assert!(
        monotone_seen > 0,
        "{}: no monotone instance among the sampled pairs",
        src.name
    );
}
