//! What `evolve` and `train` share: a stage's ask/tell run
//! ([`sim_core::ga::strategy::Strategy`]) to its end, each generation's
//! candidates evaluated in parallel in a rayon pool (which never changes a
//! result: each outcome is a function of its candidate alone, and the GA takes
//! them back by index), with the progress bar moved.

use crate::progress::Progress;
use crate::Failure;
use rayon::prelude::*;
use sim_core::ga::strategy::Strategy;

/// Runs `run` to its last generation in `pool`.
pub fn run_to_end<S>(
    run: &mut S,
    pool: &rayon::ThreadPool,
    bar: &mut Progress,
) -> Result<(), Failure>
where
    S: Strategy + Sync,
    S::Candidate: Sync,
    S::Outcome: Send,
{
    while !run.is_done() {
        let outcomes: Vec<_> = {
            let r = &*run;
            let (asked, evaluate) = (r.ask(), r.evaluator());
            pool.install(|| asked.par_iter().map(|(i, c)| (*i, evaluate(c))).collect())
        };
        run.tell(outcomes)
            .map_err(|e| Failure::Internal(e.to_string()))?;
        if let Some(s) = run.last() {
            bar.generation(s.generation + 1, s.best, s.mean);
        }
    }
    bar.finish();
    Ok(())
}
