//! Mutation (Sims 1994, applied stochastically as in section 8): every numeric
//! parameter of the nodes, edges and controllers may be nudged by a Gaussian step of
//! a tenth of its range, clamped to the range (Table 1's where the paper gives one);
//! and the graph itself may change: a node or an edge added or dropped, a recursion
//! limit changed, a DOF or a control point added or dropped. The ranges are the
//! run's `GenerationRanges` (Table 1's by default).
use crate::error::{check_range, InputError};
use crate::ga::graph::prune;
use crate::creature::gene_ranges::GenerationRanges;
use crate::creature::genotype::Genotype;
use crate::creature::random::{random_dof, random_edge, random_node};
use crate::creature::table1::*;
use crate::rng::Rng;
use serde::{Deserialize, Serialize};

/// How often each kind of mutation happens.
#[cfg_attr(feature = "ts", derive(ts_rs::TS))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MutationRates {
    /// Expected number of numeric parameters changed per genotype.
    pub parameters_per_genotype: f32,
    /// Step size as a fraction of a parameter's range.
    pub step: f32,
    /// Probability per genotype of each graph change.
    pub add_node: f32,
    pub drop_node: f32,
    pub add_edge: f32,
    pub drop_edge: f32,
    pub recursion: f32,
    pub dof_count: f32,
    pub point_count: f32,
}

impl Default for MutationRates {
    fn default() -> Self {
        MutationRates {
            parameters_per_genotype: 2.0,
            step: 0.1,
            add_node: 0.05,
            drop_node: 0.05,
            add_edge: 0.05,
            drop_edge: 0.05,
            recursion: 0.05,
            dof_count: 0.05,
            point_count: 0.05,
        }
    }
}

impl MutationRates {
    /// Every rate finite and in range: the graph changes are probabilities (0 to 1),
    /// the step a fraction of a range (0 to 1), the parameter count 0 to 100.
    pub fn validate(&self) -> Result<(), InputError> {
        check_range(
            "mutation.parameters_per_genotype",
            self.parameters_per_genotype,
            (0.0, 100.0),
        )?;
        for (name, x) in [
            ("step", self.step),
            ("add_node", self.add_node),
            ("drop_node", self.drop_node),
            ("add_edge", self.add_edge),
            ("drop_edge", self.drop_edge),
            ("recursion", self.recursion),
            ("dof_count", self.dof_count),
            ("point_count", self.point_count),
        ] {
            check_range(&format!("mutation.{name}"), x, (0.0, 1.0))?;
        }
        Ok(())
    }
}

fn nudge(x: &mut f32, range: (f32, f32), step: f32, rng: &mut Rng) {
    let span = range.1 - range.0;
    *x = (*x + rng.normal_f32() * step * span).clamp(range.0, range.1);
}

fn parameter_count(g: &Genotype) -> usize {
    1 + g
        .nodes
        .iter()
        .map(|n| {
            2 + n
                .dofs
                .iter()
                .map(|d| 3 + d.controller.points.len())
                .sum::<usize>()
        })
        .sum::<usize>()
        + 6 * g.edges.len()
}

/// Mutates the numeric parameters in place; `phase_shift` also lets the phase genes move.
pub fn mutate_parameters(
    g: &mut Genotype,
    rates: &MutationRates,
    r: &GenerationRanges,
    phase_shift: bool,
    rng: &mut Rng,
) {
    let p = (rates.parameters_per_genotype / parameter_count(g) as f32).min(1.0);
    let s = rates.step;
    if rng.chance(p) {
        nudge(&mut g.cycle_duration, r.cycle_duration, s, rng);
    }
    for n in g.nodes.iter_mut() {
        if rng.chance(p) {
            nudge(&mut n.length, r.length, s, rng);
        }
        if rng.chance(p) {
            nudge(&mut n.radius, r.radius, s, rng);
        }
        for d in n.dofs.iter_mut() {
            if rng.chance(p) {
                nudge(&mut d.min, (DOF_LIMIT.0, d.max), s, rng);
            }
            if rng.chance(p) {
                nudge(&mut d.max, (d.min, DOF_LIMIT.1), s, rng);
            }
            for x in d.controller.points.iter_mut() {
                if rng.chance(p) {
                    nudge(x, CONTROL_VALUE, s * 2.0, rng);
                }
            }
            if phase_shift && rng.chance(p) {
                let ph = d.controller.phase + rng.normal_f32() * s;
                d.controller.phase = ph.rem_euclid(1.0).clamp(PHASE.0, PHASE.1);
            }
        }
    }
    for e in g.edges.iter_mut() {
        if rng.chance(p) {
            nudge(&mut e.l_percent, (0.0, 1.0), s, rng);
        }
        for (a, range) in [
            (&mut e.theta, r.theta),
            (&mut e.phi, r.phi),
            (&mut e.delta, r.delta),
        ] {
            if rng.chance(p) {
                nudge(a, range, s, rng);
            }
        }
        if rng.chance(p) {
            nudge(&mut e.length_scale, r.scale, s, rng);
        }
        if rng.chance(p) {
            nudge(&mut e.radius_scale, r.scale, s, rng);
        }
    }
}

/// Mutates the graph in place; the result stays within every bound.
pub fn mutate_graph(
    g: &mut Genotype,
    rates: &MutationRates,
    r: &GenerationRanges,
    phase_shift: bool,
    rng: &mut Rng,
) {
    let n = g.nodes.len();
    if rng.chance(rates.add_node) && n < MAX_NODES && g.edges.len() < MAX_EDGES {
        let mut node = random_node(rng, r);
        if phase_shift {
            for d in node.dofs.iter_mut() {
                d.controller.phase = rng.unit_f32();
            }
        }
        g.nodes.push(node);
        let from = rng.range_usize(0, n - 1);
        g.edges.push(random_edge(rng, r, from, n));
    }
    if rng.chance(rates.drop_node) && g.nodes.len() > 1 {
        let victim = rng.range_usize(0, g.nodes.len() - 1);
        if victim != g.root {
            g.edges.retain(|e| e.from != victim && e.to != victim);
            g.nodes.remove(victim);
            for e in g.edges.iter_mut() {
                if e.from > victim {
                    e.from -= 1;
                }
                if e.to > victim {
                    e.to -= 1;
                }
            }
            if g.root > victim {
                g.root -= 1;
            }
        }
    }
    let n = g.nodes.len();
    if rng.chance(rates.add_edge) && g.edges.len() < MAX_EDGES {
        let from = rng.range_usize(0, n - 1);
        let to = rng.range_usize(0, n - 1);
        g.edges.push(random_edge(rng, r, from, to));
    }
    if rng.chance(rates.drop_edge) && !g.edges.is_empty() {
        let i = rng.range_usize(0, g.edges.len() - 1);
        g.edges.remove(i);
    }
    if rng.chance(rates.recursion) {
        let node = &mut g.nodes[rng.range_usize(0, n - 1)];
        let up = rng.chance(0.5);
        let r = node.recursion_limit as i64 + if up { 1 } else { -1 };
        node.recursion_limit = r.clamp(RECURSION_LIMIT.0 as i64, RECURSION_LIMIT.1 as i64) as u32;
    }
    if rng.chance(rates.dof_count) {
        let node = &mut g.nodes[rng.range_usize(0, n - 1)];
        if rng.chance(0.5) && node.dofs.len() < r.dofs.1 {
            node.dofs.push(random_dof(rng, r));
        } else if node.dofs.len() > r.dofs.0 {
            node.dofs.pop();
        }
    }
    if rng.chance(rates.point_count) {
        let node = &mut g.nodes[rng.range_usize(0, n - 1)];
        let k = rng.range_usize(0, node.dofs.len() - 1);
        let pts = &mut node.dofs[k].controller.points;
        if rng.chance(0.5) && pts.len() < r.control_points.1 {
            let at = rng.range_usize(0, pts.len());
            pts.insert(at, rng.range_f32(CONTROL_VALUE.0, CONTROL_VALUE.1));
        } else if pts.len() > r.control_points.0 {
            let at = rng.range_usize(0, pts.len() - 1);
            pts.remove(at);
        }
    }
    prune(g);
}

/// Both kinds of mutation, within Table 1's ranges.
pub fn mutate(g: &mut Genotype, rates: &MutationRates, phase_shift: bool, rng: &mut Rng) {
    mutate_within(g, rates, &GenerationRanges::default(), phase_shift, rng);
}

/// Both kinds of mutation, within `r`.
pub fn mutate_within(
    g: &mut Genotype,
    rates: &MutationRates,
    r: &GenerationRanges,
    phase_shift: bool,
    rng: &mut Rng,
) {
    mutate_parameters(g, rates, r, phase_shift, rng);
    mutate_graph(g, rates, r, phase_shift, rng);
}
