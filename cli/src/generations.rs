//! What `evolve` and `train` share: a stage's ask/tell GA run to its end, each
//! generation's candidates evaluated in parallel in a rayon pool (which never
//! changes a result: each outcome is a function of its candidate alone, and
//! the GA takes them back by index), with the progress bar moved.

use crate::progress::Progress;
use crate::Failure;
use rayon::prelude::*;
use sim_core::error::InputError;
use sim_core::ga::evaluation::{evaluate, EvalSettings, Evaluation};
use sim_core::ga::stage1::Stage1;
use sim_core::ga::stage2::Stage2;
use sim_core::genotype::Genotype;

/// What the loop needs of a stage's GA.
pub trait Generations: Sync {
    type Candidate: ?Sized + Sync;
    type Outcome: Send;
    fn is_done(&self) -> bool;
    /// This generation's candidates still to evaluate, by index.
    fn ask(&self) -> Vec<(usize, &Self::Candidate)>;
    /// One candidate's outcome; pure.
    fn evaluate(&self, candidate: &Self::Candidate) -> Self::Outcome;
    fn tell(&mut self, outcomes: Vec<(usize, Self::Outcome)>) -> Result<bool, InputError>;
    /// The last generation recorded: (generation, best, mean).
    fn last(&self) -> Option<(u32, f64, f64)>;
}

/// Runs `run` to its last generation in `pool`.
pub fn run_to_end<G: Generations>(
    run: &mut G,
    pool: &rayon::ThreadPool,
    bar: &mut Progress,
) -> Result<(), Failure> {
    while !run.is_done() {
        let outcomes: Vec<_> = {
            let r = &*run;
            let asked = r.ask();
            pool.install(|| asked.par_iter().map(|(i, c)| (*i, r.evaluate(c))).collect())
        };
        run.tell(outcomes)
            .map_err(|e| Failure::Internal(e.to_string()))?;
        if let Some((generation, best, mean)) = run.last() {
            bar.generation(generation + 1, best, mean);
        }
    }
    bar.finish();
    Ok(())
}

/// Stage 1 with the settings its evaluations take (each generation's interim cull included).
pub struct Evolving {
    pub run: Stage1,
    pub eval: EvalSettings,
}

impl Generations for Evolving {
    type Candidate = Genotype;
    type Outcome = Evaluation;
    fn is_done(&self) -> bool {
        self.run.is_done()
    }
    fn ask(&self) -> Vec<(usize, &Genotype)> {
        self.run.ask()
    }
    fn evaluate(&self, genotype: &Genotype) -> Evaluation {
        evaluate(genotype, &self.eval, self.run.cull_threshold())
    }
    fn tell(&mut self, outcomes: Vec<(usize, Evaluation)>) -> Result<bool, InputError> {
        self.run.tell(outcomes)
    }
    fn last(&self) -> Option<(u32, f64, f64)> {
        self.run
            .history
            .last()
            .map(|h| (h.generation, h.best, h.mean))
    }
}

impl Generations for Stage2 {
    type Candidate = [f32];
    type Outcome = sim_core::follow::FollowReport;
    fn is_done(&self) -> bool {
        Stage2::is_done(self)
    }
    fn ask(&self) -> Vec<(usize, &[f32])> {
        Stage2::ask(self)
    }
    fn evaluate(&self, weights: &[f32]) -> Self::Outcome {
        Stage2::evaluate(self, weights)
    }
    fn tell(&mut self, outcomes: Vec<(usize, Self::Outcome)>) -> Result<bool, InputError> {
        Stage2::tell(self, outcomes)
    }
    fn last(&self) -> Option<(u32, f64, f64)> {
        self.history.last().map(|h| (h.generation, h.best, h.mean))
    }
}
