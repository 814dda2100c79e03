//! Crossover on directed graphs (Sims 1994): the parents' nodes are lined up as
//! stored; the child takes the first parent's nodes up to a crossover point and the
//! second parent's after it. Edges travel with the node they leave; an edge that
//! points past the child's last node is pointed at a random existing node.
use crate::ga::graph::prune;
use crate::creature::genotype::Genotype;
use crate::creature::table1::MAX_NODES;
use crate::rng::Rng;

pub fn crossover(a: &Genotype, b: &Genotype, rng: &mut Rng) -> Genotype {
    let k = rng.range_usize(1, a.nodes.len());
    let mut nodes: Vec<_> = a.nodes[..k].to_vec();
    if b.nodes.len() > k {
        nodes.extend_from_slice(&b.nodes[k..]);
    }
    nodes.truncate(MAX_NODES);
    let n = nodes.len();
    let mut edges: Vec<_> = a.edges.iter().filter(|e| e.from < k).cloned().collect();
    edges.extend(
        b.edges
            .iter()
            .filter(|e| e.from >= k && e.from < n)
            .cloned(),
    );
    for e in edges.iter_mut() {
        if e.to >= n {
            e.to = rng.range_usize(0, n - 1);
        }
    }
    let mut child = Genotype {
        cycle_duration: if rng.chance(0.5) {
            a.cycle_duration
        } else {
            b.cycle_duration
        },
        root: if a.root < n { a.root } else { 0 },
        nodes,
        edges,
        brain: None,
        provenance: None,
        ..a.clone()
    };
    prune(&mut child);
    child
}
