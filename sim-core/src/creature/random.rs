//! Random creatures within Table 1 (or narrower `GenerationRanges`): the first
//! generation of stage 1, the GA's newcomers, and `evoswim random`.
use crate::creature::development::develop;
use crate::creature::gene_ranges::GenerationRanges;
use crate::creature::genotype::*;
use crate::creature::table1::*;
use crate::rng::Rng;

/// A random controller gene: 2 to 6 control points (Table 1) in [-1, 1].
pub fn random_controller(rng: &mut Rng, r: &GenerationRanges) -> ControllerGene {
    let n = rng.range_usize(r.control_points.0, r.control_points.1);
    ControllerGene {
        points: (0..n)
            .map(|_| rng.range_f32(CONTROL_VALUE.0, CONTROL_VALUE.1))
            .collect(),
        phase: 0.0,
    }
}

/// A random DOF: limits around the neutral pose, at least 0.2 rad either way.
pub fn random_dof(rng: &mut Rng, r: &GenerationRanges) -> DofGene {
    DofGene {
        min: rng.range_f32(DOF_LIMIT.0 * 0.8, -0.2),
        max: rng.range_f32(0.2, DOF_LIMIT.1 * 0.8),
        controller: random_controller(rng, r),
    }
}

/// A random node within Table 1's sizes, with 1 to 3 DOF.
pub fn random_node(rng: &mut Rng, r: &GenerationRanges) -> NodeGene {
    let dofs = rng.range_usize(r.dofs.0, r.dofs.1);
    NodeGene {
        length: rng.range_f32(r.length.0, r.length.1),
        radius: rng.range_f32(r.radius.0, r.radius.1),
        recursion_limit: rng.range_usize(1, 3) as u32,
        dofs: (0..dofs).map(|_| random_dof(rng, r)).collect(),
    }
}

/// A random edge between two given nodes.
pub fn random_edge(rng: &mut Rng, r: &GenerationRanges, from: usize, to: usize) -> EdgeGene {
    let scale = r.initial_scale();
    EdgeGene {
        from,
        to,
        l_percent: rng.unit_f32(),
        theta: rng.range_f32(r.theta.0, r.theta.1),
        phi: rng.range_f32(r.phi.0, r.phi.1),
        delta: rng.range_f32(r.delta.0, r.delta.1),
        length_scale: rng.range_f32(scale.0, scale.1),
        radius_scale: rng.range_f32(scale.0, scale.1),
    }
}

fn attempt(rng: &mut Rng, r: &GenerationRanges) -> Genotype {
    let n = rng.range_usize(1, 4);
    let nodes: Vec<NodeGene> = (0..n).map(|_| random_node(rng, r)).collect();
    let mut edges = Vec::new();
    // Every node reachable: node i hangs from an earlier node.
    for i in 1..n {
        let from = rng.range_usize(0, i - 1);
        edges.push(random_edge(rng, r, from, i));
    }
    // A few more, possibly recursive.
    let extra = rng.range_usize(1, 3);
    for _ in 0..extra {
        let from = rng.range_usize(0, n - 1);
        let to = rng.range_usize(0, n - 1);
        edges.push(random_edge(rng, r, from, to));
    }
    Genotype {
        format: GENOME_FORMAT.to_string(),
        version: GENOME_VERSION,
        cycle_duration: rng.range_f32(r.cycle_duration.0, r.cycle_duration.1),
        root: 0,
        nodes,
        edges,
        brain: None,
        provenance: None,
    }
}

/// A random valid genotype whose body has 3 to 10 parts (Table 1).
pub fn random_genotype_with(rng: &mut Rng) -> Genotype {
    random_genotype_within(rng, &GenerationRanges::default())
}

/// Draws of a random body before the least overlapping one is taken.
pub const MAX_DRAWS: usize = 10_000;

/// A random valid genotype within `r` (validated ranges): its genes drawn from
/// them, its developed body of `r.body_parts` parts with no two parts that are not
/// parent and child overlapping (drawn again until it is, as Sims discarded
/// interpenetrating creatures). Ranges that make such a body too rare (after
/// `MAX_DRAWS` draws) give the least overlapping one drawn.
pub fn random_genotype_within(rng: &mut Rng, r: &GenerationRanges) -> Genotype {
    let mut best: Option<(f32, Genotype)> = None;
    for _ in 0..MAX_DRAWS {
        let g = attempt(rng, r);
        let ph = develop(&g);
        if !r.parts_ok(ph.parts.len()) {
            continue;
        }
        debug_assert!(g.validate().is_ok());
        let overlap = ph.overlap();
        if overlap == 0.0 {
            return g;
        }
        if best.as_ref().is_none_or(|(o, _)| overlap < *o) {
            best = Some((overlap, g));
        }
    }
    match best {
        Some((_, g)) => g,
        None => loop {
            let g = attempt(rng, r);
            if r.parts_ok(develop(&g).parts.len()) {
                return g;
            }
        },
    }
}

/// A random valid genotype from a seed.
pub fn random_genotype(seed: u64) -> Genotype {
    random_genotype_with(&mut Rng::new(seed))
}
