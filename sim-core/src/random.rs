//! Random creatures within Table 1: the first generation of stage 1, and `evoswim random`.
use crate::development::develop;
use crate::genotype::*;
use crate::ranges::*;
use crate::rng::Rng;

/// A random controller gene: 2 to 6 control points in [-1, 1].
pub fn random_controller(rng: &mut Rng) -> ControllerGene {
    let n = rng.range_usize(CONTROL_POINTS.0, CONTROL_POINTS.1);
    ControllerGene {
        points: (0..n)
            .map(|_| rng.range_f32(CONTROL_VALUE.0, CONTROL_VALUE.1))
            .collect(),
        phase: 0.0,
    }
}

/// A random DOF: limits around the neutral pose, at least 0.2 rad either way.
pub fn random_dof(rng: &mut Rng) -> DofGene {
    DofGene {
        min: rng.range_f32(DOF_LIMIT.0 * 0.8, -0.2),
        max: rng.range_f32(0.2, DOF_LIMIT.1 * 0.8),
        controller: random_controller(rng),
    }
}

/// A random node within Table 1's sizes, with 1 to 3 DOF.
pub fn random_node(rng: &mut Rng) -> NodeGene {
    let dofs = rng.range_usize(DOFS.0, DOFS.1);
    NodeGene {
        length: rng.range_f32(LENGTH.0, LENGTH.1),
        radius: rng.range_f32(RADIUS.0, RADIUS.1),
        recursion_limit: rng.range_usize(1, 3) as u32,
        dofs: (0..dofs).map(|_| random_dof(rng)).collect(),
    }
}

/// A random edge between two given nodes.
pub fn random_edge(rng: &mut Rng, from: usize, to: usize) -> EdgeGene {
    EdgeGene {
        from,
        to,
        l_percent: rng.unit_f32(),
        theta: rng.range_f32(ANGLE.0, ANGLE.1),
        phi: rng.range_f32(ANGLE.0, ANGLE.1),
        delta: rng.range_f32(ANGLE.0, ANGLE.1),
        length_scale: rng.range_f32(0.7, 1.3),
        radius_scale: rng.range_f32(0.7, 1.3),
    }
}

fn attempt(rng: &mut Rng) -> Genotype {
    let n = rng.range_usize(1, 4);
    let nodes: Vec<NodeGene> = (0..n).map(|_| random_node(rng)).collect();
    let mut edges = Vec::new();
    // Every node reachable: node i hangs from an earlier node.
    for i in 1..n {
        let from = rng.range_usize(0, i - 1);
        edges.push(random_edge(rng, from, i));
    }
    // A few more, possibly recursive.
    let extra = rng.range_usize(1, 3);
    for _ in 0..extra {
        let from = rng.range_usize(0, n - 1);
        let to = rng.range_usize(0, n - 1);
        edges.push(random_edge(rng, from, to));
    }
    Genotype {
        format: GENOME_FORMAT.to_string(),
        version: GENOME_VERSION,
        cycle_duration: rng.range_f32(CYCLE_DURATION.0, CYCLE_DURATION.1),
        root: 0,
        nodes,
        edges,
        brain: None,
        provenance: None,
    }
}

/// A random valid genotype whose body has 3 to 10 parts (Table 1).
pub fn random_genotype_with(rng: &mut Rng) -> Genotype {
    loop {
        let g = attempt(rng);
        let parts = develop(&g).parts.len();
        if (MIN_PARTS..=MAX_PARTS).contains(&parts) {
            debug_assert!(g.validate().is_ok());
            return g;
        }
    }
}

/// A random valid genotype from a seed.
pub fn random_genotype(seed: u64) -> Genotype {
    random_genotype_with(&mut Rng::new(seed))
}
