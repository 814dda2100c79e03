//! The genotype: the directed graph of the paper's section 3 (after Sims 1994).
//!
//! A node is a body part: a capsule (its length and radius), the joint to its
//! parent with 1 to 3 DOF and their limits, one controller per DOF (equation 1), and
//! a recursion limit. An edge places a child node on a parent node (Figure 3's
//! Lpercent, theta, phi, delta) and scales it. Edges may be recursive; development
//! (`development.rs`) unrolls them. Serialised as the contract's genome format, version 1.
use crate::error::{check_count, check_range, parse_json, InputError};
use crate::creature::table1::*;
use serde::{Deserialize, Serialize};

pub const GENOME_FORMAT: &str = "evoswim-genome";
pub const GENOME_VERSION: u32 = 1;

/// A creature's genotype. `cycle_duration` is the one duration D shared by all
/// controllers (section 4).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Genotype {
    pub format: String,
    pub version: u32,
    /// D in equation 1, seconds, shared by every controller.
    pub cycle_duration: f32,
    /// The node the body grows from.
    pub root: usize,
    pub nodes: Vec<NodeGene>,
    pub edges: Vec<EdgeGene>,
    /// The stage-2 brain, once trained (`crate::creature::brain`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub brain: Option<crate::creature::brain::BrainGene>,
    /// Free-form record of how the creature was made (seed, settings, fitness).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<serde_json::Value>,
}

/// A body part's gene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeGene {
    /// Cylinder length L (m) between the hemisphere centres.
    pub length: f32,
    /// Radius R (m).
    pub radius: f32,
    /// How many times this node may appear on one path from the root.
    pub recursion_limit: u32,
    /// The joint to the parent: 1 to 3 DOF, rotating about the child's local x, y, z
    /// axes in that order. Unused when the node is the root part.
    pub dofs: Vec<DofGene>,
}

/// One degree of freedom of a joint and its controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DofGene {
    /// Joint limits (rad); the controller's output in [-1, 1] maps onto [min, max].
    pub min: f32,
    pub max: f32,
    pub controller: ControllerGene,
}

/// Equation 1's control points, plus the optional phase shift (paper's future work).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerGene {
    /// p_0 .. p_{N-1}, each in [-1, 1], N from 2 to 6.
    pub points: Vec<f32>,
    /// Phase shift as a fraction of the cycle, in [0, 1]; 0 unless evolved with it.
    #[serde(default)]
    pub phase: f32,
}

/// A connection: where and how a child node attaches to its parent (Figure 3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EdgeGene {
    pub from: usize,
    pub to: usize,
    /// Position on the parent (0 start, 1 end) of the child's point 0.
    pub l_percent: f32,
    /// Rotation about the parent's z axis (rad).
    pub theta: f32,
    /// Then about the child's own y axis (rad).
    pub phi: f32,
    /// Then about the child's own z axis (rad).
    pub delta: f32,
    /// Scale of the child's length and radius.
    pub length_scale: f32,
    pub radius_scale: f32,
}

impl Genotype {
    /// Parses and validates untrusted genome JSON.
    pub fn from_json(text: &str) -> Result<Genotype, InputError> {
        let value: serde_json::Value = parse_json(text)?;
        check_header(&value, GENOME_FORMAT, GENOME_VERSION)?;
        let g: Genotype = parse_json(text)?;
        g.validate()?;
        // A body whose parts sit inside one another at rest cannot be pushed
        // apart: a file of one is refused in one line naming the two parts and
        // the overlap (`Phenotype::check_solid`). Bred and random bodies are
        // never born overlapping, so they always load.
        crate::creature::development::develop(&g).check_solid()?;
        Ok(g)
    }

    /// Pretty JSON in the contract's genome format.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a genotype always serialises")
    }

    /// Checks every field against its range and every reference against the graph.
    pub fn validate(&self) -> Result<(), InputError> {
        if self.format != GENOME_FORMAT {
            return Err(InputError::new(
                "format",
                format!("is {:?}, expected {GENOME_FORMAT:?}", self.format),
            ));
        }
        if self.version != GENOME_VERSION {
            return Err(InputError::new(
                "version",
                format!(
                    "is {}, this build reads version {GENOME_VERSION}",
                    self.version
                ),
            ));
        }
        check_range("cycle_duration", self.cycle_duration, CYCLE_DURATION)?;
        check_count("nodes", self.nodes.len(), (1, MAX_NODES))?;
        check_count("edges", self.edges.len(), (0, MAX_EDGES))?;
        if self.root >= self.nodes.len() {
            return Err(InputError::new(
                "root",
                format!(
                    "refers to node {} but there are only {} nodes",
                    self.root,
                    self.nodes.len()
                ),
            ));
        }
        for (i, n) in self.nodes.iter().enumerate() {
            n.validate(&format!("nodes[{i}]"))?;
        }
        for (i, e) in self.edges.iter().enumerate() {
            e.validate(&format!("edges[{i}]"), self.nodes.len())?;
        }
        if let Some(b) = &self.brain {
            let dofs = crate::creature::development::develop(self).dofs();
            let inputs = crate::creature::brain::inputs(dofs);
            if b.hidden < 1 || b.hidden > 2 * inputs.max(1) {
                return Err(InputError::new(
                    "brain.hidden",
                    format!(
                        "{} is out of range [1, {}] for a body of {dofs} DOF",
                        b.hidden,
                        2 * inputs
                    ),
                ));
            }
            let want = crate::creature::brain::chromosome_length(dofs, b.hidden);
            if b.weights.len() != want {
                return Err(InputError::new(
                    "brain.weights",
                    format!(
                        "has {} weights; a body of {dofs} DOF with {} hidden nodes needs {want}",
                        b.weights.len(),
                        b.hidden
                    ),
                ));
            }
            for (k, w) in b.weights.iter().enumerate() {
                check_range(
                    &format!("brain.weights[{k}]"),
                    *w,
                    (-crate::creature::brain::MAX_WEIGHT, crate::creature::brain::MAX_WEIGHT),
                )?;
            }
        }
        Ok(())
    }

    /// Total DOF count over the nodes (not the developed body).
    pub fn gene_dofs(&self) -> usize {
        self.nodes.iter().map(|n| n.dofs.len()).sum()
    }
}

impl NodeGene {
    fn validate(&self, at: &str) -> Result<(), InputError> {
        check_range(&format!("{at}.length"), self.length, LENGTH)?;
        check_range(&format!("{at}.radius"), self.radius, RADIUS)?;
        let (lo, hi) = RECURSION_LIMIT;
        if self.recursion_limit < lo || self.recursion_limit > hi {
            return Err(InputError::new(
                format!("{at}.recursion_limit"),
                format!("{} is out of range [{lo}, {hi}]", self.recursion_limit),
            ));
        }
        check_count(&format!("{at}.dofs"), self.dofs.len(), DOFS)?;
        for (j, d) in self.dofs.iter().enumerate() {
            let at = format!("{at}.dofs[{j}]");
            check_range(&format!("{at}.min"), d.min, DOF_LIMIT)?;
            check_range(&format!("{at}.max"), d.max, DOF_LIMIT)?;
            if d.min > d.max {
                return Err(InputError::new(
                    format!("{at}.min"),
                    format!("{} is above max {}", d.min, d.max),
                ));
            }
            let c = &d.controller;
            check_count(
                &format!("{at}.controller.points"),
                c.points.len(),
                CONTROL_POINTS,
            )?;
            for (k, p) in c.points.iter().enumerate() {
                check_range(&format!("{at}.controller.points[{k}]"), *p, CONTROL_VALUE)?;
            }
            check_range(&format!("{at}.controller.phase"), c.phase, PHASE)?;
        }
        Ok(())
    }
}

impl EdgeGene {
    fn validate(&self, at: &str, nodes: usize) -> Result<(), InputError> {
        for (name, v) in [("from", self.from), ("to", self.to)] {
            if v >= nodes {
                return Err(InputError::new(
                    format!("{at}.{name}"),
                    format!("refers to node {v} but there are only {nodes} nodes"),
                ));
            }
        }
        check_range(&format!("{at}.l_percent"), self.l_percent, (0.0, 1.0))?;
        check_range(&format!("{at}.theta"), self.theta, ANGLE)?;
        check_range(&format!("{at}.phi"), self.phi, ANGLE)?;
        check_range(&format!("{at}.delta"), self.delta, ANGLE)?;
        check_range(&format!("{at}.length_scale"), self.length_scale, SCALE)?;
        check_range(&format!("{at}.radius_scale"), self.radius_scale, SCALE)?;
        Ok(())
    }
}

/// Checks `format` and `version` first, so that a file of another kind or a future
/// version gets that message rather than a complaint about some field.
pub fn check_header(
    value: &serde_json::Value,
    format: &str,
    version: u32,
) -> Result<(), InputError> {
    let obj = value
        .as_object()
        .ok_or_else(|| InputError::whole("expected a JSON object"))?;
    match obj.get("format").and_then(|f| f.as_str()) {
        Some(f) if f == format => {}
        Some(f) => {
            return Err(InputError::new(
                "format",
                format!("is {f:?}, expected {format:?}"),
            ))
        }
        None => {
            return Err(InputError::new(
                "format",
                format!("missing; expected {format:?}"),
            ))
        }
    }
    match obj.get("version") {
        Some(v) if v.as_u64() == Some(version as u64) => Ok(()),
        Some(v) => Err(InputError::new(
            "version",
            format!("is {v}, this build reads version {version}"),
        )),
        None => Err(InputError::new("version", "missing")),
    }
}
