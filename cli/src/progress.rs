//! Progress on stderr: a live bar when stderr is a terminal, a plain line per
//! generation otherwise, nothing with `--quiet`.
use std::io::{IsTerminal, Write};
use std::time::Instant;

pub struct Progress {
    total: u32,
    quiet: bool,
    tty: bool,
    start: Instant,
}

impl Progress {
    pub fn new(total: u32, quiet: bool) -> Progress {
        Progress {
            total,
            quiet,
            tty: std::io::stderr().is_terminal(),
            start: Instant::now(),
        }
    }

    /// After `done` of `total` generations.
    pub fn generation(&mut self, done: u32, best: f64, mean: f64) {
        if self.quiet {
            return;
        }
        let elapsed = self.start.elapsed().as_secs_f64();
        let left = elapsed / done as f64 * (self.total - done) as f64;
        let mut err = std::io::stderr().lock();
        if self.tty {
            let width = 30;
            let filled = (done as usize * width) / self.total.max(1) as usize;
            let _ = write!(
                err,
                "\r[{}{}] generation {done}/{} best {best:.3} mean {mean:.3} {left:.0} s left  ",
                "=".repeat(filled),
                " ".repeat(width - filled),
                self.total
            );
        } else {
            let _ = writeln!(
                err,
                "generation {done}/{} best {best:.4} mean {mean:.4} elapsed {elapsed:.1} s left {left:.1} s",
                self.total
            );
        }
    }

    pub fn finish(&mut self) {
        if !self.quiet && self.tty {
            let _ = writeln!(std::io::stderr());
        }
    }
}
