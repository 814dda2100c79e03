//! Graph housekeeping shared by the operators: dropping nodes the root cannot reach,
//! and keeping a genotype within the graph bounds.
use crate::creature::genotype::Genotype;
use crate::creature::table1::{MAX_EDGES, MAX_NODES};

/// Nodes reachable from `start` along edges, `start` included, in index order.
pub fn reachable(g: &Genotype, start: usize) -> Vec<usize> {
    let mut seen = vec![false; g.nodes.len()];
    let mut stack = vec![start];
    seen[start] = true;
    while let Some(n) = stack.pop() {
        for e in g.edges.iter().filter(|e| e.from == n) {
            if !seen[e.to] {
                seen[e.to] = true;
                stack.push(e.to);
            }
        }
    }
    (0..g.nodes.len()).filter(|&i| seen[i]).collect()
}

/// Removes nodes unreachable from the root (and their edges), renumbering the rest,
/// then trims edges past `MAX_EDGES`. Node order is kept.
pub fn prune(g: &mut Genotype) {
    let keep = reachable(g, g.root);
    let mut map = vec![usize::MAX; g.nodes.len()];
    for (new, &old) in keep.iter().enumerate() {
        map[old] = new;
    }
    let nodes = keep.iter().map(|&i| g.nodes[i].clone()).collect();
    g.nodes = nodes;
    g.edges
        .retain(|e| map[e.from] != usize::MAX && map[e.to] != usize::MAX);
    for e in g.edges.iter_mut() {
        e.from = map[e.from];
        e.to = map[e.to];
    }
    g.root = map[g.root];
    g.edges.truncate(MAX_EDGES);
    debug_assert!(g.nodes.len() <= MAX_NODES);
}
