//! The ask/tell shape both stages share, as evojax's `Strategy`: a run proposes
//! its generation's candidates (`ask`), something else evaluates them (a rayon
//! pool in the command line, a pool of Web Workers in the page), and the
//! outcomes come back by index, in any order and in any batches (`tell`).
//!
//! Stage 1 ([`Stage1`]) proposes genotypes and takes back [`Evaluation`]s
//! (equation 10); stage 2 ([`Stage2`]) proposes brains' weight vectors and takes
//! back [`FollowReport`]s (equation 11). Whatever drives a run, whichever stage,
//! is written once against this trait; each stage says only what differs.

use crate::error::InputError;
use crate::tasks::follow::{FollowReport, ScoredReport};
use crate::ga::evaluation::{evaluate, Evaluation, Scored};
use crate::ga::stage1::{GenerationStats, Stage1};
use crate::ga::stage2::{Stage2, TrainStats};
use crate::creature::genotype::Genotype;
use serde::de::DeserializeOwned;
use serde::Serialize;

/// One finished generation's figures, the same for both stages.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// The generation (0-based).
    pub generation: u32,
    /// Its best fitness (stage 1: the highest; stage 2: the lowest).
    pub best: f64,
    /// Its mean fitness.
    pub mean: f64,
}

/// A stage's record of one generation, of which every stage has the [`Summary`].
pub trait Figures: Serialize {
    fn summary(&self) -> Summary;
}

impl Figures for GenerationStats {
    fn summary(&self) -> Summary {
        Summary {
            generation: self.generation,
            best: self.best,
            mean: self.mean,
        }
    }
}

impl Figures for TrainStats {
    fn summary(&self) -> Summary {
        Summary {
            generation: self.generation,
            best: self.best,
            mean: self.mean,
        }
    }
}

/// A generation's evaluation of one candidate: a function of the candidate alone.
pub type Evaluator<'a, C, O> = Box<dyn Fn(&C) -> O + Sync + 'a>;

/// A stage's genetic algorithm, ask/tell.
pub trait Strategy: Serialize {
    /// What is evaluated: a genotype (stage 1) or a brain's weights (stage 2).
    type Candidate: ?Sized;
    /// What an evaluation gives back.
    type Outcome;
    /// An outcome as a worker sends it back: `{"index": i, <outcome>}`.
    type Told: DeserializeOwned + Into<(usize, Self::Outcome)>;
    /// One finished generation's record.
    type Figures: Figures;

    /// The generation being evaluated (0-based); `generations()` when done.
    fn generation(&self) -> u32;
    /// The generations the run has in all.
    fn generations(&self) -> u32;
    /// Every finished generation's record, the first first.
    fn history(&self) -> &[Self::Figures];
    /// This generation's candidates still to evaluate, by index.
    fn ask(&self) -> Vec<(usize, &Self::Candidate)>;
    /// This generation's evaluation, built once for all its candidates (stage
    /// 2's creature and paths are made once, not for every brain); pure, so any
    /// thread may run it on any candidate.
    fn evaluator(&self) -> Evaluator<'_, Self::Candidate, Self::Outcome>;
    /// Takes back outcomes by index; true when a generation ended. Refuses, in
    /// one line naming the individual, an index or an outcome the run cannot have.
    fn tell(&mut self, outcomes: Vec<(usize, Self::Outcome)>) -> Result<bool, InputError>;

    fn is_done(&self) -> bool {
        self.generation() >= self.generations()
    }
    /// One candidate's outcome under this generation's settings.
    fn evaluate(&self, candidate: &Self::Candidate) -> Self::Outcome {
        (self.evaluator())(candidate)
    }
    /// As `tell`, from the JSON a worker sends: `[{"index": i, <outcome>}]`.
    fn tell_json(&mut self, text: &str) -> Result<bool, InputError> {
        let told: Vec<Self::Told> = crate::error::parse_json(text)?;
        self.tell(told.into_iter().map(Into::into).collect())
    }
    /// The last generation finished.
    fn last(&self) -> Option<Summary> {
        self.history().last().map(Figures::summary)
    }
    /// Every finished generation's record, as JSON.
    fn history_json(&self) -> String {
        serde_json::to_string(self.history()).expect("serialises")
    }
    /// The whole state, as JSON, to save and resume from.
    fn state_json(&self) -> String {
        serde_json::to_string(self).expect("state serialises")
    }
}

impl From<Scored> for (usize, Evaluation) {
    fn from(s: Scored) -> Self {
        (s.index, s.evaluation)
    }
}

impl From<ScoredReport> for (usize, FollowReport) {
    fn from(s: ScoredReport) -> Self {
        (s.index, s.report)
    }
}

impl Strategy for Stage1 {
    type Candidate = Genotype;
    type Outcome = Evaluation;
    type Told = Scored;
    type Figures = GenerationStats;

    fn generation(&self) -> u32 {
        self.generation
    }
    fn generations(&self) -> u32 {
        self.settings.generations
    }
    fn history(&self) -> &[GenerationStats] {
        &self.history
    }
    fn ask(&self) -> Vec<(usize, &Genotype)> {
        Stage1::ask(self)
    }
    /// Equation 10's run, with this generation's interim cull.
    fn evaluator(&self) -> Evaluator<'_, Genotype, Evaluation> {
        let (settings, cull) = (self.settings.eval(), self.cull_threshold());
        Box::new(move |genotype| evaluate(genotype, &settings, cull))
    }
    fn tell(&mut self, outcomes: Vec<(usize, Evaluation)>) -> Result<bool, InputError> {
        Stage1::tell(self, outcomes)
    }
}

impl Strategy for Stage2 {
    type Candidate = [f32];
    type Outcome = FollowReport;
    type Told = ScoredReport;
    type Figures = TrainStats;

    fn generation(&self) -> u32 {
        self.generation
    }
    fn generations(&self) -> u32 {
        self.settings.generations
    }
    fn history(&self) -> &[TrainStats] {
        &self.history
    }
    fn ask(&self) -> Vec<(usize, &[f32])> {
        Stage2::ask(self)
    }
    /// Equation 11's run on every training path, up to this generation's checktime.
    fn evaluator(&self) -> Evaluator<'_, [f32], FollowReport> {
        let brains = self.brain_evaluator();
        Box::new(move |weights| {
            brains
                .evaluate(weights)
                .expect("the population fits the creature")
        })
    }
    fn tell(&mut self, outcomes: Vec<(usize, FollowReport)>) -> Result<bool, InputError> {
        Stage2::tell(self, outcomes)
    }
}
