//! Stage 2's genetic algorithm (sections 7.2 and 8), ask/tell: it finds the brain's
//! weights so that a creature from stage 1 follows a path.
//!
//! As stage 1, but the genome is the weight vector: the top 20% are elites, the rest
//! come from two roulette-wheel parents: 30% a copy (the fitter with probability
//! 0.9), 60% a crossover at 1 to 4 points (grafting has no meaning for a vector, so
//! its share goes to crossover), 10% random; then Gaussian mutation. Individual 0 of
//! generation 0 is the zero brain: the creature as evolved.
//!
//! Every individual is evaluated in every generation, elites too: equation 13's
//! checktime changes, and with it what a run is judged on. Groups (equation 12):
//! survivors, then heading failures, then blow-ups. Checktime (equation 13):
//! `t_c(g + 1) = zeta ((1 - alpha) S_g / P + alpha)`, zeta the full run, S_g the
//! survivors of generation g, P the population; alpha is not given in the paper: 0.3.
use crate::creature::brain::{chromosome_length, inputs, BrainGene, MAX_WEIGHT};
use crate::creature::development::develop;
use crate::physics::drag::DragForm;
use crate::error::{check_range, InputError};
use crate::tasks::follow::{
    placement_in, BrainEvaluator, EvalContext, FollowReport, FollowSettings, Group, Placement,
};
use crate::ga::selection::{roulette, tournament};
use crate::ga::vector::{crossover_points, mutate_weights};
use crate::creature::genotype::Genotype;
use crate::tasks::path::Path;
use crate::rng::{derive_seed, Rng};
use crate::physics::world::PhysicsSettings;
use serde::{Deserialize, Serialize};

#[cfg_attr(feature = "ts", derive(ts_rs::TS))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrainSettings {
    pub seed: u64,
    pub population: usize,
    pub generations: u32,
    pub steps: u32,
    pub dt: f32,
    /// Hidden nodes as a multiple of the inputs (1 to 2, section 7.2).
    pub hidden_factor: f32,
    /// Equation 13's starting fraction.
    pub alpha: f32,
    /// A heading failure: the centre of mass this many body lengths from the path.
    pub heading_limit_body_lengths: f32,
    pub elite_fraction: f32,
    pub copy_rate: f32,
    pub crossover_rate: f32,
    pub random_rate: f32,
    pub fitter_probability: f32,
    pub max_crossover_points: usize,
    /// Expected weights mutated per child, and the step.
    pub mutation_count: f32,
    pub mutation_sigma: f32,
    /// Spread of random weights.
    pub init_sigma: f32,
    /// Equation 11's weights of the distance to the path, the speed along it and the
    /// acceleration towards the target (Table 1: 0.1, 2.0, 1.0).
    pub k1: f64,
    pub k2: f64,
    pub k3: f64,
    /// The hemisphere torque of equations 6 to 8 the runs use.
    pub drag_form: DragForm,
    /// The physics the runs use (`crate::physics::world::PhysicsSettings`).
    pub physics: PhysicsSettings,
}

impl Default for TrainSettings {
    fn default() -> Self {
        TrainSettings {
            seed: 0,
            population: 200,
            generations: 100,
            steps: 1000,
            dt: crate::physics::world::DT,
            hidden_factor: 1.0,
            alpha: 0.3,
            heading_limit_body_lengths: crate::tasks::follow::HEADING_LIMIT_BODY_LENGTHS,
            elite_fraction: 0.2,
            copy_rate: 0.3,
            crossover_rate: 0.6,
            random_rate: 0.1,
            fitter_probability: 0.9,
            max_crossover_points: 4,
            mutation_count: 3.0,
            mutation_sigma: 0.3,
            init_sigma: 0.3,
            k1: crate::tasks::follow::K1,
            k2: crate::tasks::follow::K2,
            k3: crate::tasks::follow::K3,
            drag_form: DragForm::Consistent,
            physics: PhysicsSettings::default(),
        }
    }
}

impl TrainSettings {
    pub fn validate(&self) -> Result<(), InputError> {
        crate::ga::check_run(self.population, self.generations, self.steps, self.dt)?;
        check_range("hidden_factor", self.hidden_factor, (1.0, 2.0))?;
        check_range("alpha", self.alpha, (0.0, 1.0))?;
        check_range(
            "heading_limit_body_lengths",
            self.heading_limit_body_lengths,
            (0.1, 1000.0),
        )?;
        for (name, x) in [
            ("elite_fraction", self.elite_fraction),
            ("copy_rate", self.copy_rate),
            ("crossover_rate", self.crossover_rate),
            ("random_rate", self.random_rate),
            ("fitter_probability", self.fitter_probability),
        ] {
            check_range(name, x, (0.0, 1.0))?;
        }
        check_range("mutation_count", self.mutation_count, (0.0, 1000.0))?;
        check_range("mutation_sigma", self.mutation_sigma, (0.0, 100.0))?;
        check_range("init_sigma", self.init_sigma, (0.0, 100.0))?;
        for (name, k) in [("k1", self.k1), ("k2", self.k2), ("k3", self.k3)] {
            if !k.is_finite() {
                return Err(InputError::new(name, format!("{k} is not a finite number")));
            }
            if !(0.0..=K_MAX).contains(&k) {
                return Err(InputError::new(
                    name,
                    format!("{k} is out of range [0, {K_MAX}]"),
                ));
            }
        }
        self.physics.validate()?;
        if self.k1 == 0.0 && self.k2 == 0.0 && self.k3 == 0.0 {
            return Err(InputError::new(
                "k1",
                "k1, k2 and k3 are all 0: equation 11 would score every brain the same",
            ));
        }
        Ok(())
    }
}

/// The largest weight equation 11 accepts (the paper's are 0.1 to 2).
pub const K_MAX: f64 = 100.0;

/// Equation 13.
pub fn checktime(full_steps: u32, alpha: f32, survivors: usize, population: usize) -> u32 {
    let frac = (1.0 - alpha as f64) * survivors as f64 / population as f64 + alpha as f64;
    ((full_steps as f64 * frac).round() as u32).min(full_steps)
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainStats {
    pub generation: u32,
    /// Best (lowest) fitness of the generation.
    pub best: f64,
    /// Mean fitness of its survivors (of all, if none survived).
    pub mean: f64,
    pub survivors: usize,
    pub heading_failures: usize,
    pub blew_up: usize,
    /// The checktime (steps) this generation was judged with.
    pub checktime: u32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BrainChampion {
    pub weights: Vec<f32>,
    pub report: FollowReport,
    pub generation: u32,
}

/// The whole state of a stage-2 run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stage2 {
    pub settings: TrainSettings,
    pub creature: Genotype,
    pub path_points: Vec<[f32; 3]>,
    pub placement: Placement,
    /// More training paths, if any (see `EvalContext`).
    #[serde(default)]
    pub extra_paths: Vec<Vec<[f32; 3]>>,
    #[serde(default)]
    pub extra_placements: Vec<Placement>,
    pub dofs: usize,
    pub hidden: usize,
    pub heading_limit: f32,
    pub generation: u32,
    pub checktime: u32,
    pub population: Vec<Vec<f32>>,
    pub evaluations: Vec<Option<FollowReport>>,
    pub history: Vec<TrainStats>,
    pub champion: Option<BrainChampion>,
    pub total_evaluations: u64,
}

/// Lower is better, and the group first.
fn key(r: &FollowReport) -> (Group, f64) {
    (r.group, r.fitness)
}

impl Stage2 {
    pub fn new(
        settings: TrainSettings,
        creature: &Genotype,
        path: &Path,
    ) -> Result<Stage2, InputError> {
        settings.validate()?;
        let mut creature = creature.clone();
        creature.brain = None;
        creature.provenance = None;
        let ph = develop(&creature);
        let dofs = ph.dofs();
        let hidden = ((inputs(dofs) as f32 * settings.hidden_factor).round() as usize).max(1);
        let len = chromosome_length(dofs, hidden);
        let placement = placement_in(
            &creature,
            path,
            settings.dt,
            settings.drag_form,
            &settings.physics,
        );
        let population = (0..settings.population)
            .map(|i| {
                if i == 0 {
                    return vec![0.0; len];
                }
                let mut rng = Rng::new(derive_seed(settings.seed, 0, i as u64));
                random_weights(len, settings.init_sigma, &mut rng)
            })
            .collect();
        Ok(Stage2 {
            checktime: checktime(settings.steps, settings.alpha, 0, settings.population),
            evaluations: vec![None; settings.population],
            heading_limit: settings.heading_limit_body_lengths * ph.body_length,
            settings,
            creature,
            path_points: path.points.iter().map(|p| p.to_array()).collect(),
            placement,
            extra_paths: Vec::new(),
            extra_placements: Vec::new(),
            dofs,
            hidden,
            generation: 0,
            population,
            history: Vec::new(),
            champion: None,
            total_evaluations: 0,
        })
    }

    pub fn path(&self) -> Path {
        Path::new(
            self.path_points
                .iter()
                .map(|p| glam::Vec3::from(*p))
                .collect(),
        )
        .expect("validated at start")
    }

    pub fn is_done(&self) -> bool {
        self.generation >= self.settings.generations
    }

    /// The settings of every run of this generation.
    pub fn follow_settings(&self) -> FollowSettings {
        FollowSettings {
            steps: self.settings.steps,
            dt: self.settings.dt,
            heading_limit: self.heading_limit,
            check_until: self.checktime,
            abort: true,
            stop_at_end: false,
            k: [self.settings.k1, self.settings.k2, self.settings.k3],
            drag_form: self.settings.drag_form,
            physics: self.settings.physics,
        }
    }

    pub fn brain(&self, weights: &[f32]) -> BrainGene {
        BrainGene {
            hidden: self.hidden,
            weights: weights.to_vec(),
        }
    }

    /// Also trains on `paths` (each brain is scored on all of them).
    pub fn with_extra_paths(mut self, paths: &[Path]) -> Stage2 {
        for p in paths {
            self.extra_placements.push(placement_in(
                &self.creature,
                p,
                self.settings.dt,
                self.settings.drag_form,
                &self.settings.physics,
            ));
            self.extra_paths
                .push(p.points.iter().map(|x| x.to_array()).collect());
        }
        self
    }

    /// What a worker needs to evaluate this generation's brains.
    pub fn context(&self) -> EvalContext {
        EvalContext {
            creature: self.creature.clone(),
            path_points: self.path_points.clone(),
            placement: self.placement,
            settings: self.follow_settings(),
            hidden: self.hidden,
            extra_paths: self.extra_paths.clone(),
            extra_placements: self.extra_placements.clone(),
        }
    }

    /// This generation's evaluation of brains, built once (one brain's report:
    /// `Strategy::evaluate`).
    pub fn brain_evaluator(&self) -> BrainEvaluator {
        BrainEvaluator::new(&self.context()).expect("a run's own context is valid")
    }

    pub fn ask(&self) -> Vec<(usize, &[f32])> {
        if self.is_done() {
            return Vec::new();
        }
        self.evaluations
            .iter()
            .enumerate()
            .filter(|(_, e)| e.is_none())
            .map(|(i, _)| (i, self.population[i].as_slice()))
            .collect()
    }

    /// Takes back reports (in any order, in any batches). When the generation is
    /// complete, records it and breeds the next. Returns true if a generation ended.
    /// Refuses, naming the individual, an index outside the population, a fitness
    /// that is not finite, and a run of a length this run's cannot have: a survivor
    /// runs every step on every path (`settings.steps` times the paths), a failure
    /// at most that many.
    pub fn tell(&mut self, results: Vec<(usize, FollowReport)>) -> Result<bool, InputError> {
        let paths = 1 + self.extra_paths.len() as u64;
        let (length, done) = (u64::from(self.settings.steps) * paths, self.is_done());
        let ended = crate::ga::take_outcomes(&mut self.evaluations, &mut self.total_evaluations, results, length, done)?;
        if ended {
            self.finish_generation();
        }
        Ok(ended)
    }

    fn finish_generation(&mut self) {
        let reports: Vec<FollowReport> = self
            .evaluations
            .iter()
            .map(|e| e.clone().unwrap())
            .collect();
        let mut order: Vec<usize> = (0..reports.len()).collect();
        order.sort_by(|&a, &b| {
            let (ra, rb) = (&reports[a], &reports[b]);
            ra.group
                .cmp(&rb.group)
                .then(crate::ga::cmp_fitness(ra.fitness, rb.fitness))
                .then(a.cmp(&b))
        });
        let count = |g| reports.iter().filter(|r| r.group == g).count();
        let survivors = count(Group::Survivor);
        let pool: Vec<f64> = reports
            .iter()
            .filter(|r| r.group == Group::Survivor || survivors == 0)
            .map(|r| r.fitness)
            .collect();
        self.history.push(TrainStats {
            generation: self.generation,
            best: reports[order[0]].fitness,
            mean: pool.iter().sum::<f64>() / pool.len().max(1) as f64,
            survivors,
            heading_failures: count(Group::HeadingFailure),
            blew_up: count(Group::BlewUp),
            checktime: self.checktime,
        });
        let top = order[0];
        let better = self
            .champion
            .as_ref()
            .is_none_or(|c| key(&reports[top]) < key(&c.report));
        if better {
            self.champion = Some(BrainChampion {
                weights: self.population[top].clone(),
                report: reports[top].clone(),
                generation: self.generation,
            });
        }
        self.checktime = checktime(
            self.settings.steps,
            self.settings.alpha,
            survivors,
            self.settings.population,
        );
        self.generation += 1;
        if !self.is_done() {
            self.breed(&order, &reports);
        }
    }

    fn breed(&mut self, order: &[usize], reports: &[FollowReport]) {
        let s = &self.settings;
        let n = s.population;
        let elites = ((n as f32 * s.elite_fraction).round() as usize).min(n);
        // Roulette on how much better than the worst survivor; failures get none
        // unless nobody survived.
        let survivors: Vec<f64> = reports
            .iter()
            .filter(|r| r.group == Group::Survivor)
            .map(|r| r.fitness)
            .collect();
        let weights: Vec<f64> = if survivors.is_empty() {
            // All failed: rank them, better groups and fitness first.
            let mut w = vec![0.0; n];
            for (rank, &i) in order.iter().enumerate() {
                w[i] = (n - rank) as f64;
            }
            w
        } else {
            let worst = survivors.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let best = survivors.iter().copied().fold(f64::INFINITY, f64::min);
            let floor = 0.01 * (worst - best) + 1e-9;
            reports
                .iter()
                .map(|r| {
                    if r.group == Group::Survivor {
                        worst - r.fitness + floor
                    } else {
                        0.0
                    }
                })
                .collect()
        };
        // Tournament scores: higher is better.
        let scores: Vec<f64> = reports
            .iter()
            .map(|r| -(r.group as u8 as f64) * 1e12 - r.fitness)
            .collect();
        let len = self.population[0].len();
        let mut population = Vec::with_capacity(n);
        for &i in order.iter().take(elites) {
            population.push(self.population[i].clone());
        }
        let total = s.copy_rate + s.crossover_rate + s.random_rate;
        for index in elites..n {
            let mut rng = Rng::new(derive_seed(s.seed, self.generation as u64, index as u64));
            let x = rng.unit_f32() * total;
            let child = if x < s.random_rate || total <= 0.0 {
                random_weights(len, s.init_sigma, &mut rng)
            } else {
                let a = roulette(&weights, &mut rng);
                let b = roulette(&weights, &mut rng);
                let mut c = if x < s.random_rate + s.copy_rate {
                    self.population[tournament(a, b, &scores, s.fitter_probability, &mut rng)]
                        .clone()
                } else {
                    crossover_points(
                        &self.population[a],
                        &self.population[b],
                        s.max_crossover_points,
                        &mut rng,
                    )
                };
                mutate_weights(
                    &mut c,
                    s.mutation_count,
                    s.mutation_sigma,
                    MAX_WEIGHT,
                    &mut rng,
                );
                c
            };
            population.push(child);
        }
        self.population = population;
        self.evaluations = vec![None; n];
    }

    /// The creature with the best brain so far, as a genome.
    pub fn champion_genotype(&self) -> Option<Genotype> {
        let c = self.champion.as_ref()?;
        let mut g = self.creature.clone();
        g.brain = Some(self.brain(&c.weights));
        Some(g)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("state serialises")
    }

    pub fn from_json(text: &str) -> Result<Stage2, InputError> {
        let s: Stage2 = crate::error::parse_json(text)?;
        s.settings.validate()?;
        s.creature.validate()?;
        let len = chromosome_length(s.dofs, s.hidden);
        if s.population.len() != s.settings.population
            || s.population.iter().any(|w| w.len() != len)
            || s.evaluations.len() != s.settings.population
        {
            return Err(InputError::new(
                "population",
                "does not fit the settings and the creature",
            ));
        }
        Path::new(s.path_points.iter().map(|p| glam::Vec3::from(*p)).collect())?;
        Ok(s)
    }
}

fn random_weights(len: usize, sigma: f32, rng: &mut Rng) -> Vec<f32> {
    (0..len)
        .map(|_| (sigma * rng.normal_f32()).clamp(-MAX_WEIGHT, MAX_WEIGHT))
        .collect()
}

/// A survivor follows every path to the end; a failure stops early.
impl crate::ga::RunOutcome for FollowReport {
    fn run(&self) -> crate::ga::Run {
        crate::ga::Run { fitness: self.fitness, steps: u64::from(self.steps), to_the_end: self.group == Group::Survivor }
    }
}
