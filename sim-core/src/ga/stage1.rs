//! Stage 1's schedule (section 8), ask/tell.
//!
//! Population 100; the top 20% are kept as elites (with their fitness: evaluation is
//! deterministic, so they are not run again); each of the others comes from a couple
//! of parents drawn by roulette wheel: 30% a copy of one of them (the fitter with
//! probability 0.9), 30% a crossover, 30% a grafting, 10% a new random creature; all
//! but the random ones are then mutated. A child that develops into fewer than 3
//! parts (Table 1; `ranges.body_parts` in general), or whose parts overlap (Sims
//! discarded interpenetrating creatures), is bred again the same way from its own
//! seed stream.
//!
//! The four breeding rates are relative weights: each child's way of being made is
//! drawn with probability rate / (sum of the four), so they need not add up to 1
//! (the paper's 30/30/30/10 do). Each lies in [0, 1]; their sum must be above 0.
use crate::creature::development::develop;
use crate::physics::drag::DragForm;
use crate::error::InputError;
use crate::ga::crossover::crossover;
use crate::ga::evaluation::{cull_threshold, EvalSettings, Evaluation};
use crate::ga::grafting::graft_within;
use crate::ga::mutation::{mutate_within, MutationRates};
use crate::ga::selection::{roulette, roulette_weights, tournament};
use crate::creature::gene_ranges::GenerationRanges;
use crate::creature::genotype::Genotype;
use crate::creature::random::random_genotype_within;
use crate::rng::{derive_seed, Rng};
use crate::physics::world::PhysicsSettings;
use serde::{Deserialize, Serialize};

/// Everything that defines a run: the same settings give the same run. Fields
/// missing from JSON take the paper's values.
#[cfg_attr(feature = "ts", derive(ts_rs::TS))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EvolveSettings {
    pub seed: u64,
    pub population: usize,
    pub generations: u32,
    pub steps: u32,
    pub dt: f32,
    /// Evolve a phase shift per controller (the paper's future work).
    pub phase_shift: bool,
    /// Stop hopeless runs at a quarter of the evaluation (section 6).
    pub interim_cull: bool,
    pub elite_fraction: f32,
    pub copy_rate: f32,
    pub crossover_rate: f32,
    pub graft_rate: f32,
    pub random_rate: f32,
    /// Probability that a copy takes the fitter parent.
    pub fitter_probability: f32,
    pub mutation: MutationRates,
    /// The ranges new genes are drawn from (Table 1 by default).
    pub ranges: GenerationRanges,
    /// The hemisphere torque of equations 6 to 8 the evaluations use.
    pub drag_form: DragForm,
    /// The physics the evaluations use (`crate::physics::world::PhysicsSettings`).
    pub physics: PhysicsSettings,
    /// Equation 10's heading window (s; `crate::tasks::fitness`; 0 as printed).
    pub heading_window: f32,
}

impl Default for EvolveSettings {
    fn default() -> Self {
        EvolveSettings {
            seed: 0,
            population: 100,
            generations: 100,
            steps: 500,
            dt: crate::physics::world::DT,
            phase_shift: false,
            interim_cull: true,
            elite_fraction: 0.2,
            copy_rate: 0.3,
            crossover_rate: 0.3,
            graft_rate: 0.3,
            random_rate: 0.1,
            fitter_probability: 0.9,
            mutation: MutationRates::default(),
            ranges: GenerationRanges::default(),
            drag_form: DragForm::Consistent,
            physics: PhysicsSettings::default(),
            heading_window: crate::tasks::fitness::HEADING_WINDOW,
        }
    }
}

impl EvolveSettings {
    pub fn validate(&self) -> Result<(), InputError> {
        crate::ga::check_run(self.population, self.generations, self.steps, self.dt)?;
        for (name, x) in [
            ("elite_fraction", self.elite_fraction),
            ("copy_rate", self.copy_rate),
            ("crossover_rate", self.crossover_rate),
            ("graft_rate", self.graft_rate),
            ("random_rate", self.random_rate),
            ("fitter_probability", self.fitter_probability),
        ] {
            crate::error::check_range(name, x, (0.0, 1.0))?;
        }
        let sum = self.copy_rate + self.crossover_rate + self.graft_rate + self.random_rate;
        if sum <= 0.0 {
            return Err(InputError::new(
                "copy_rate",
                "the four breeding rates (copy, crossover, graft, random) add up to zero; at least one must be above 0",
            ));
        }
        self.mutation.validate()?;
        self.ranges.validate()?;
        self.physics.validate()?;
        crate::tasks::fitness::Heading::check(self.heading_window)?;
        Ok(())
    }

    pub fn eval(&self) -> EvalSettings {
        EvalSettings {
            steps: self.steps,
            dt: self.dt,
            drag_form: self.drag_form,
            physics: self.physics,
            heading_window: self.heading_window,
        }
    }

    pub fn elites(&self) -> usize {
        ((self.population as f32 * self.elite_fraction).round() as usize).min(self.population)
    }
}

/// One generation's figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GenerationStats {
    pub generation: u32,
    /// Best fitness (equation 10) of the generation's complete runs.
    pub best: f64,
    /// Mean fitness of its complete runs.
    pub mean: f64,
    pub complete: usize,
    pub culled: usize,
    pub blew_up: usize,
    /// Runs simulated for this generation (elites are not run again).
    pub evaluated: usize,
}

/// The best creature found so far.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Champion {
    pub genotype: Genotype,
    pub evaluation: Evaluation,
    pub generation: u32,
}

/// How a child was made, for the rates test and the curious.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Origin {
    Random,
    Elite,
    Copy,
    Crossover,
    Graft,
}

/// The whole state of a stage-1 run; serialisable, so a run can be saved and resumed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stage1 {
    pub settings: EvolveSettings,
    /// The generation being evaluated (0-based); equals `settings.generations` when done.
    pub generation: u32,
    pub population: Vec<Genotype>,
    pub origins: Vec<Origin>,
    pub evaluations: Vec<Option<Evaluation>>,
    pub history: Vec<GenerationStats>,
    pub champion: Option<Champion>,
    /// Least fitness of the previous generation's complete runs (for the cull).
    pub previous_least: Option<f64>,
    pub total_evaluations: u64,
}

impl Stage1 {
    pub fn new(settings: EvolveSettings) -> Result<Stage1, InputError> {
        settings.validate()?;
        let population = (0..settings.population)
            .map(|i| {
                let mut rng = Rng::new(derive_seed(settings.seed, 0, i as u64));
                random_with_phase(&mut rng, &settings.ranges, settings.phase_shift)
            })
            .collect();
        Ok(Stage1 {
            origins: vec![Origin::Random; settings.population],
            evaluations: vec![None; settings.population],
            settings,
            generation: 0,
            population,
            history: Vec::new(),
            champion: None,
            previous_least: None,
            total_evaluations: 0,
        })
    }

    pub fn is_done(&self) -> bool {
        self.generation >= self.settings.generations
    }

    /// The individuals still to evaluate in this generation: (index, genotype).
    pub fn ask(&self) -> Vec<(usize, &Genotype)> {
        if self.is_done() {
            return Vec::new();
        }
        self.evaluations
            .iter()
            .enumerate()
            .filter(|(_, e)| e.is_none())
            .map(|(i, _)| (i, &self.population[i]))
            .collect()
    }

    /// The interim cull's threshold for this generation's evaluations.
    pub fn cull_threshold(&self) -> Option<f64> {
        if self.settings.interim_cull {
            cull_threshold(self.previous_least)
        } else {
            None
        }
    }

    /// Takes back evaluations (in any order, in any batches). When the generation is
    /// complete, records it and breeds the next. Returns true if a generation ended.
    /// Refuses, naming the individual, an index outside the population, a fitness
    /// that is not finite, and a run of a length this run's evaluations cannot have
    /// (a complete one of other than `settings.steps` steps, or any of more).
    pub fn tell(&mut self, results: Vec<(usize, Evaluation)>) -> Result<bool, InputError> {
        let (length, done) = (u64::from(self.settings.steps), self.is_done());
        let ended = crate::ga::take_outcomes(&mut self.evaluations, &mut self.total_evaluations, results, length, done)?;
        if ended {
            self.finish_generation();
        }
        Ok(ended)
    }

    fn finish_generation(&mut self) {
        let evals: Vec<&Evaluation> = self
            .evaluations
            .iter()
            .map(|e| e.as_ref().expect("all evaluated"))
            .collect();
        let complete: Vec<f64> = evals.iter().filter_map(|e| e.complete_fitness()).collect();
        let count = |o| evals.iter().filter(|e| e.outcome == o).count();
        let evaluated = self.origins.iter().filter(|o| **o != Origin::Elite).count();
        let (best, mean) = if complete.is_empty() {
            let best = evals
                .iter()
                .map(|e| e.fitness)
                .fold(f64::NEG_INFINITY, f64::max);
            (
                best,
                evals.iter().map(|e| e.fitness).sum::<f64>() / evals.len() as f64,
            )
        } else {
            (
                complete.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                complete.iter().sum::<f64>() / complete.len() as f64,
            )
        };
        self.history.push(GenerationStats {
            generation: self.generation,
            best,
            mean,
            complete: complete.len(),
            culled: count(crate::ga::evaluation::Outcome::Culled),
            blew_up: count(crate::ga::evaluation::Outcome::BlewUp),
            evaluated: if self.generation == 0 {
                self.population.len()
            } else {
                evaluated
            },
        });
        let order = self.ranking();
        let top = order[0];
        let better = match &self.champion {
            None => true,
            Some(c) => self.evaluations[top]
                .as_ref()
                .unwrap()
                .better_than(&c.evaluation),
        };
        if better {
            self.champion = Some(Champion {
                genotype: self.population[top].clone(),
                evaluation: self.evaluations[top].clone().unwrap(),
                generation: self.generation,
            });
        }
        self.previous_least = complete.iter().copied().reduce(f64::min);
        self.generation += 1;
        if !self.is_done() {
            self.breed(&order);
        }
    }

    /// Indices best first (complete runs first, then by fitness; ties by index).
    pub fn ranking(&self) -> Vec<usize> {
        let mut order: Vec<usize> = (0..self.population.len()).collect();
        order.sort_by(|&a, &b| {
            let (ea, eb) = (
                self.evaluations[a].as_ref().unwrap(),
                self.evaluations[b].as_ref().unwrap(),
            );
            eb.complete()
                .cmp(&ea.complete())
                .then(crate::ga::cmp_fitness(eb.fitness, ea.fitness))
                .then(a.cmp(&b))
        });
        order
    }

    fn breed(&mut self, order: &[usize]) {
        let s = &self.settings;
        let n = s.population;
        let elites = s.elites();
        let fitness: Vec<Option<f64>> = self
            .evaluations
            .iter()
            .map(|e| e.as_ref().unwrap().complete_fitness())
            .collect();
        let weights = roulette_weights(&fitness);
        let scores: Vec<f64> = self
            .evaluations
            .iter()
            .map(|e| {
                let e = e.as_ref().unwrap();
                if e.complete() {
                    e.fitness
                } else {
                    f64::NEG_INFINITY
                }
            })
            .collect();
        let mut population = Vec::with_capacity(n);
        let mut origins = Vec::with_capacity(n);
        let mut evaluations = Vec::with_capacity(n);
        for &i in order.iter().take(elites) {
            population.push(self.population[i].clone());
            origins.push(Origin::Elite);
            evaluations.push(self.evaluations[i].clone());
        }
        for index in elites..n {
            let mut rng = Rng::new(derive_seed(s.seed, self.generation as u64, index as u64));
            let (child, origin) = breed_child(&self.population, &weights, &scores, s, &mut rng);
            population.push(child);
            origins.push(origin);
            evaluations.push(None);
        }
        self.population = population;
        self.origins = origins;
        self.evaluations = evaluations;
    }

    /// Restores a saved state, checking that it is consistent.
    pub fn from_json(text: &str) -> Result<Stage1, InputError> {
        let s: Stage1 = crate::error::parse_json(text)?;
        s.settings.validate()?;
        let n = s.settings.population;
        if s.population.len() != n || s.origins.len() != n || s.evaluations.len() != n {
            return Err(InputError::new(
                "population",
                "does not match settings.population",
            ));
        }
        for (i, g) in s.population.iter().enumerate() {
            g.validate()
                .map_err(|e| InputError::new(format!("population[{i}].{}", e.field), e.message))?;
        }
        Ok(s)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("state serialises")
    }
}

fn random_with_phase(rng: &mut Rng, ranges: &GenerationRanges, phase_shift: bool) -> Genotype {
    let mut g = random_genotype_within(rng, ranges);
    if phase_shift {
        for n in g.nodes.iter_mut() {
            for d in n.dofs.iter_mut() {
                d.controller.phase = rng.unit_f32();
            }
        }
    }
    g
}

/// Breeds one child from the current population. Deterministic in `rng`.
pub fn breed_child(
    population: &[Genotype],
    weights: &[f64],
    scores: &[f64],
    s: &EvolveSettings,
    rng: &mut Rng,
) -> (Genotype, Origin) {
    let total = s.copy_rate + s.crossover_rate + s.graft_rate + s.random_rate;
    // The way the child is made is drawn once: a child that comes out unfit (too
    // few parts, parts overlapping) is bred again the same way, so the schedule's
    // shares hold among the children kept.
    let x = rng.unit_f32() * total;
    for _attempt in 0..16 {
        let (mut child, origin) = if x < s.random_rate {
            return (
                random_with_phase(rng, &s.ranges, s.phase_shift),
                Origin::Random,
            );
        } else {
            let a = roulette(weights, rng);
            let b = roulette(weights, rng);
            let y = x - s.random_rate;
            if y < s.copy_rate {
                let p = tournament(a, b, scores, s.fitter_probability, rng);
                (population[p].clone(), Origin::Copy)
            } else if y < s.copy_rate + s.crossover_rate {
                (
                    crossover(&population[a], &population[b], rng),
                    Origin::Crossover,
                )
            } else {
                (
                    graft_within(&population[a], &population[b], &s.ranges, rng),
                    Origin::Graft,
                )
            }
        };
        mutate_within(&mut child, &s.mutation, &s.ranges, s.phase_shift, rng);
        if !s.phase_shift {
            for n in child.nodes.iter_mut() {
                for d in n.dofs.iter_mut() {
                    d.controller.phase = 0.0;
                }
            }
        }
        if child.validate().is_ok() {
            let ph = develop(&child);
            if s.ranges.parts_ok(ph.parts.len()) && ph.overlap() == 0.0 {
                return (child, origin);
            }
        }
    }
    (
        random_with_phase(rng, &s.ranges, s.phase_shift),
        Origin::Random,
    )
}

/// A complete evaluation went to its end; a culled one or a blow-up stopped early.
impl crate::ga::RunOutcome for Evaluation {
    fn run(&self) -> crate::ga::Run {
        crate::ga::Run { fitness: self.fitness, steps: u64::from(self.steps), to_the_end: self.complete() }
    }
}
