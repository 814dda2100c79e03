//! Grafting on directed graphs (Sims 1994): the first parent is copied, one of its
//! edges is chosen at random and pointed at a node of the second parent; the
//! second parent's nodes reachable from there are appended, with their edges, and
//! nodes of the first parent that are no longer connected are dropped.
use crate::ga::graph::{prune, reachable};
use crate::creature::gene_ranges::GenerationRanges;
use crate::creature::genotype::Genotype;
use crate::creature::random::random_edge;
use crate::creature::table1::{MAX_EDGES, MAX_NODES};
use crate::rng::Rng;

pub fn graft(a: &Genotype, b: &Genotype, rng: &mut Rng) -> Genotype {
    graft_within(a, b, &GenerationRanges::default(), rng)
}

/// Grafting; a new edge (when the first parent has none to redirect) is drawn within `r`.
pub fn graft_within(a: &Genotype, b: &Genotype, r: &GenerationRanges, rng: &mut Rng) -> Genotype {
    let mut child = Genotype {
        brain: None,
        provenance: None,
        ..a.clone()
    };
    let start = rng.range_usize(0, b.nodes.len() - 1);
    let branch = reachable(b, start);
    if child.nodes.len() + branch.len() > MAX_NODES {
        return child;
    }
    let offset = child.nodes.len();
    let mut map = vec![usize::MAX; b.nodes.len()];
    for (k, &old) in branch.iter().enumerate() {
        map[old] = offset + k;
        child.nodes.push(b.nodes[old].clone());
    }
    for e in b.edges.iter().filter(|e| map[e.from] != usize::MAX) {
        let mut e = e.clone();
        e.from = map[e.from];
        e.to = map[e.to];
        child.edges.push(e);
    }
    if a.edges.is_empty() {
        // No edge of the first parent to redirect: a new one from a random node.
        let from = rng.range_usize(0, offset - 1);
        let e = random_edge(rng, r, from, map[start]);
        child.edges.insert(0, e);
    } else {
        let which = rng.range_usize(0, a.edges.len() - 1);
        child.edges[which].to = map[start];
    }
    // Edges past the bound are dropped (the grafted branch's last ones).
    child.edges.truncate(MAX_EDGES);
    prune(&mut child);
    child
}
