//! The brain of stage 2 (section 7.1): a feed-forward network with one hidden layer
//! and the bipolar sigmoid f(x) = 2 / (1 + e^-x) - 1, modulating the evolved
//! controllers.
//!
//! Inputs (n_in = 2N + 7 for N DOFs): the direction to the target point and the
//! direction of the centre of mass velocity, both unit vectors (zero when undefined)
//! in the central body's frame, then the network's previous outputs. Outputs
//! (n_out = 2N + 1): per DOF a scale output and a phase output, then one cycle
//! duration output, each in (-1, 1). They are sampled at the start of each cycle and
//! held until it ends, and map to:
//! - scale: the controller's output is multiplied by `1 + o` (0 to 2; 1 as evolved);
//! - phase: a time warp `t' = t + 0.5 o D` (up to half a cycle either way, Figure 8);
//! - duration: `D = D_gene * (1 + 0.5 o)`, clamped to Table 1's 0.3 to 1.2 s.
//!
//! So a brain of zero weights swims the creature exactly as evolved.
//!
//! Chromosome layout, all f32: first the hidden layer, H rows of n_in weights then
//! that node's bias; then the output layer, n_out rows of H weights then the bias.
//! Its length is H (n_in + 1) + n_out (H + 1) = H (4N + 9) + 2N + 1. The paper
//! prints (H + 1)(4N + 9): the same H (4N + 9), but 4N + 9 instead of 2N + 1 for
//! the output biases, as if the output layer's bias were a full row of inputs too.
//! We use the layout that the network actually has.
use serde::{Deserialize, Serialize};

/// Largest weight magnitude accepted from a file.
pub const MAX_WEIGHT: f32 = 1000.0;

/// A brain as stored in the genome.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrainGene {
    /// Number of hidden nodes H.
    pub hidden: usize,
    /// The chromosome, in the layout of the module doc.
    pub weights: Vec<f32>,
}

pub fn inputs(dofs: usize) -> usize {
    2 * dofs + 7
}

pub fn outputs(dofs: usize) -> usize {
    2 * dofs + 1
}

/// The chromosome length for `dofs` DOFs and `hidden` hidden nodes.
pub fn chromosome_length(dofs: usize, hidden: usize) -> usize {
    let (i, o) = (inputs(dofs), outputs(dofs));
    hidden * (i + 1) + o * (hidden + 1)
}

/// The bipolar sigmoid, range (-1, 1).
pub fn bipolar_sigmoid(x: f32) -> f32 {
    2.0 / (1.0 + libm::expf(-x)) - 1.0
}

/// The network, ready to run.
#[derive(Clone, Debug, PartialEq)]
pub struct Network {
    pub n_in: usize,
    pub hidden: usize,
    pub n_out: usize,
    weights: Vec<f32>,
    hidden_values: Vec<f32>,
}

impl Network {
    pub fn new(dofs: usize, gene: &BrainGene) -> Option<Network> {
        if gene.weights.len() != chromosome_length(dofs, gene.hidden) {
            return None;
        }
        Some(Network {
            n_in: inputs(dofs),
            hidden: gene.hidden,
            n_out: outputs(dofs),
            weights: gene.weights.clone(),
            hidden_values: vec![0.0; gene.hidden],
        })
    }

    /// One forward pass: `input` (n_in values) to `output` (n_out values).
    pub fn forward(&mut self, input: &[f32], output: &mut [f32]) {
        debug_assert_eq!(input.len(), self.n_in);
        let (n_in, h) = (self.n_in, self.hidden);
        let (w1, w2) = self.weights.split_at(h * (n_in + 1));
        for j in 0..h {
            let row = &w1[j * (n_in + 1)..(j + 1) * (n_in + 1)];
            let mut sum = row[n_in];
            for (w, x) in row[..n_in].iter().zip(input) {
                sum += w * x;
            }
            self.hidden_values[j] = bipolar_sigmoid(sum);
        }
        for (o, out) in output.iter_mut().enumerate() {
            let row = &w2[o * (h + 1)..(o + 1) * (h + 1)];
            let mut sum = row[h];
            for (w, x) in row[..h].iter().zip(&self.hidden_values) {
                sum += w * x;
            }
            *out = bipolar_sigmoid(sum);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chromosome_length_counts_every_weight_and_bias() {
        // N = 1: 9 inputs, 3 outputs; H = 9: 9*10 + 3*10 = 120.
        assert_eq!(chromosome_length(1, 9), 120);
        assert_eq!(chromosome_length(10, 27), 27 * 28 + 21 * 28);
    }

    #[test]
    fn forward_pass_on_known_weights() {
        // N = 0 would have no DOF; use N = 1 with H = 1: 9 inputs, 3 outputs.
        let mut w = vec![0.0; chromosome_length(1, 1)];
        // hidden: weight 1 on input 0, bias 0.5
        w[0] = 1.0;
        w[9] = 0.5;
        // outputs: o0 = f(2 h), o1 = f(-h + 1), o2 = f(0)
        let base = 10;
        w[base] = 2.0;
        w[base + 2] = -1.0;
        w[base + 3] = 1.0;
        let mut net = Network::new(
            1,
            &BrainGene {
                hidden: 1,
                weights: w,
            },
        )
        .unwrap();
        let mut input = [0.0; 9];
        input[0] = 1.0;
        let mut out = [0.0; 3];
        net.forward(&input, &mut out);
        let h = bipolar_sigmoid(1.5);
        assert!((h - 0.635_149).abs() < 1e-5);
        assert!((out[0] - bipolar_sigmoid(2.0 * h)).abs() < 1e-6);
        assert!((out[1] - bipolar_sigmoid(1.0 - h)).abs() < 1e-6);
        assert_eq!(out[2], 0.0);
        assert!((bipolar_sigmoid(0.0)).abs() < 1e-7);
        assert!(
            (bipolar_sigmoid(50.0) - 1.0).abs() < 1e-6
                && (bipolar_sigmoid(-50.0) + 1.0).abs() < 1e-6
        );
    }

    #[test]
    fn wrong_length_is_refused() {
        assert!(Network::new(
            2,
            &BrainGene {
                hidden: 3,
                weights: vec![0.0; 5]
            }
        )
        .is_none());
    }
}
