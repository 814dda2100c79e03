//! Hand-made genotypes shared by the integration tests.
#![allow(dead_code)]
use sim_core::creature::genotype::*;

pub fn controller(points: &[f32]) -> ControllerGene {
    ControllerGene {
        points: points.to_vec(),
        phase: 0.0,
    }
}

pub fn node(
    length: f32,
    radius: f32,
    recursion_limit: u32,
    dofs: usize,
    points: &[f32],
) -> NodeGene {
    NodeGene {
        length,
        radius,
        recursion_limit,
        dofs: (0..dofs)
            .map(|_| DofGene {
                min: -0.6,
                max: 0.6,
                controller: controller(points),
            })
            .collect(),
    }
}

pub fn edge(from: usize, to: usize, l_percent: f32, theta: f32, phi: f32, delta: f32) -> EdgeGene {
    EdgeGene {
        from,
        to,
        l_percent,
        theta,
        phi,
        delta,
        length_scale: 1.0,
        radius_scale: 1.0,
    }
}

pub fn genotype(nodes: Vec<NodeGene>, edges: Vec<EdgeGene>) -> Genotype {
    Genotype {
        format: GENOME_FORMAT.into(),
        version: GENOME_VERSION,
        cycle_duration: 0.8,
        root: 0,
        nodes,
        edges,
        brain: None,
        provenance: None,
    }
}

/// A single capsule, no joints.
pub fn lone_capsule(length: f32, radius: f32) -> Genotype {
    genotype(vec![node(length, radius, 1, 1, &[0.0, 0.0])], vec![])
}

/// A chain of `n` parts, each bending about its joint, driven by `points`.
pub fn chain(n: u32, dofs: usize, points: &[f32]) -> Genotype {
    genotype(
        vec![node(0.5, 0.12, n, dofs, points)],
        vec![edge(0, 0, 1.0, 0.0, 0.0, 0.0)],
    )
}
