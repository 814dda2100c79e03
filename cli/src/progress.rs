//! Progress on stderr: a live bar (indicatif) when stderr is a terminal, a plain
//! line per generation otherwise, nothing with `--quiet`.
use indicatif::{HumanDuration, ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

pub struct Progress {
    total: u32,
    shown: Shown,
    start: Instant,
}

enum Shown {
    Nothing,
    Lines,
    Bar(ProgressBar),
}

impl Progress {
    pub fn new(total: u32, quiet: bool) -> Progress {
        let shown = if quiet {
            Shown::Nothing
        } else if std::io::stderr().is_terminal() {
            let style =
                ProgressStyle::with_template("[{bar:30}] generation {pos}/{len} {msg} {left}")
                    .expect("a valid template")
                    .progress_chars("= ")
                    .with_key("left", time_left);
            let bar =
                ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr())
                    .with_style(style);
            // Redrawn every second, so the time left moves within a long
            // generation; besides, only `set_message` draws: once a generation.
            bar.enable_steady_tick(Duration::from_secs(1));
            Shown::Bar(bar)
        } else {
            Shown::Lines
        };
        Progress {
            total,
            shown,
            start: Instant::now(),
        }
    }

    /// After `done` of `total` generations.
    pub fn generation(&mut self, done: u32, best: f64, mean: f64) {
        match &self.shown {
            Shown::Nothing => {}
            Shown::Bar(bar) => {
                bar.update(|state| state.set_pos(done as u64));
                bar.set_message(format!("best {best:.3} mean {mean:.3}"));
            }
            Shown::Lines => {
                let elapsed = self.start.elapsed().as_secs_f64();
                let left = elapsed / done as f64 * (self.total - done) as f64;
                let _ = writeln!(
                    std::io::stderr().lock(),
                    "generation {done}/{} best {best:.4} mean {mean:.4} elapsed {elapsed:.1} s left {left:.1} s",
                    self.total
                );
            }
        }
    }

    /// Leaves the finished bar on its line, and what follows on the next.
    pub fn finish(&mut self) {
        if let Shown::Bar(bar) = &self.shown {
            bar.finish();
            let _ = writeln!(std::io::stderr());
        }
    }
}

/// The time left, estimated from the generations done; nothing before the first.
fn time_left(state: &ProgressState, w: &mut dyn std::fmt::Write) {
    if state.pos() > 0 {
        let _ = write!(w, "{:#} left", HumanDuration(state.eta()));
    }
}
