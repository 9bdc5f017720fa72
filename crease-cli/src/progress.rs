//! Progress reporting on stderr: a bar when stderr is a terminal, plain lines with `--verbose`,
//! nothing with `--quiet`.
//!
//! The curvature flow's progress ([`FlowProgress`]) is measured in the unit of its stopping rule:
//! per cent of the noise-level target (the discrepancy rule's RMS displacement) or of the
//! stopping time when there is one, else steps of the step limit. The ETA is the earliest of the
//! times at which a stopping rule will be met at the rates measured so far: the target (from the
//! rate of progress over the later half of the run so far, at most its last 5 s), the step limit (from the mean time per step) and
//! the wall-clock limit. It shows `?` until two measurements half a second apart exist.

use std::io::IsTerminal;
use std::time::Instant;

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Nothing.
    Quiet,
    /// Plain lines on stderr.
    Lines,
    /// An indicatif bar on stderr.
    Bar,
}

/// Chooses the mode from the flags and whether stderr is a terminal.
pub fn mode(quiet: bool, verbose: bool) -> Mode {
    if quiet {
        Mode::Quiet
    } else if std::io::stderr().is_terminal() {
        Mode::Bar
    } else if verbose {
        Mode::Lines
    } else {
        Mode::Quiet
    }
}

/// A progress bar or line printer over `len` units.
pub fn bar(mode: Mode, len: u64, template: &str) -> Option<indicatif::ProgressBar> {
    match mode {
        Mode::Bar => {
            let pb = indicatif::ProgressBar::new(len);
            pb.set_style(
                indicatif::ProgressStyle::with_template(template)
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            Some(pb)
        }
        _ => None,
    }
}

/// A duration in seconds as `42 s`, `3 min 20 s` or `1 h 05 min`.
pub fn format_duration(s: f64) -> String {
    if !s.is_finite() || s < 0.0 {
        return "?".into();
    }
    let s = s.round() as u64;
    if s < 60 {
        format!("{s} s")
    } else if s < 3600 {
        format!("{} min {:02} s", s / 60, s % 60)
    } else {
        format!("{} h {:02} min", s / 3600, (s % 3600) / 60)
    }
}

/// The unit the flow's progress is measured in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// Per cent of the discrepancy rule's target RMS displacement.
    NoiseLevel,
    /// Per cent of the stopping time.
    Time,
    /// Steps of the step limit.
    Steps,
}

impl Unit {
    /// The unit for a flow's strength.
    pub fn of(strength: &crease::flow::Strength) -> Unit {
        match strength {
            crease::flow::Strength::Discrepancy(_) => Unit::NoiseLevel,
            crease::flow::Strength::Time(_) => Unit::Time,
            crease::flow::Strength::Lambda(_) | crease::flow::Strength::Settle(_) => Unit::Steps,
        }
    }
}

/// One measurement of the run.
#[derive(Debug, Clone, Copy)]
struct Sample {
    seconds: f64,
    fraction: f64,
}

/// Progress of a curvature flow: the bar or lines, with the measured ETA.
pub struct FlowProgress {
    mode: Mode,
    unit: Unit,
    wall_clock: Option<f64>,
    bar: Option<indicatif::ProgressBar>,
    start: Instant,
    last_line: Option<Instant>,
    samples: Vec<Sample>,
}

impl FlowProgress {
    /// Progress for a run of `opts`, shown as `mode` says.
    pub fn new(mode: Mode, opts: &crease::flow::FlowOptions) -> FlowProgress {
        FlowProgress {
            mode,
            unit: Unit::of(&opts.strength),
            wall_clock: opts.wall_clock,
            bar: bar(mode, 1000, "{spinner} [{elapsed_precise}] {wide_bar} {msg}"),
            start: Instant::now(),
            last_line: None,
            samples: Vec::new(),
        }
    }

    /// The ETA in seconds from the measurements so far (see the module documentation), `None`
    /// when it cannot be told yet.
    pub fn eta(
        &self,
        now: f64,
        step: usize,
        max_steps: usize,
        fraction: Option<f64>,
    ) -> Option<f64> {
        let mut best: Option<f64> = None;
        let mut take = |x: f64| {
            if x.is_finite() && x >= 0.0 {
                best = Some(best.map_or(x, |b: f64| b.min(x)));
            }
        };
        if now >= 0.5 && step > 0 {
            take(max_steps.saturating_sub(step) as f64 * now / step as f64);
        }
        if let (Some(f), Some(last)) = (fraction, self.samples.last()) {
            // Rate over the later half of the run so far (at most its last 5 s): progress
            // towards the target slows down as the run goes on, and the first steps' fast
            // progress would make the estimate too short.
            let window = (0.5 * last.seconds).min(5.0);
            let first = self
                .samples
                .iter()
                .find(|s| last.seconds - s.seconds <= window)
                .copied()
                .unwrap_or(*last);
            let dt = last.seconds - first.seconds;
            let df = last.fraction - first.fraction;
            if dt >= 0.5 && df > 0.0 {
                take((1.0 - f) * dt / df);
            }
        }
        if let Some(w) = self.wall_clock {
            take(w - now);
        }
        best
    }

    /// The progress text: amount in its unit, step, energy, ETA.
    fn text(&self, p: &crease::flow::Progress, eta: Option<f64>) -> String {
        if p.step == 0 {
            // the initialisation (bilateral normal filtering) before the first step
            return format!(
                "initialising (bilateral normal filtering), E {:.4}",
                p.energy
            );
        }
        let amount = match (self.unit, p.fraction) {
            (Unit::NoiseLevel, Some(f)) => format!("{:.0}% of the noise-level target", 100.0 * f),
            (Unit::Time, Some(f)) => format!("{:.0}% of the stopping time", 100.0 * f),
            _ => format!("step {} of at most {}", p.step, p.max_steps),
        };
        let steps = if matches!(self.unit, Unit::Steps) || p.fraction.is_none() {
            String::new()
        } else {
            format!(", step {} (limit {})", p.step, p.max_steps)
        };
        let eta = eta.map_or_else(|| "?".into(), format_duration);
        format!("{amount}{steps}, E {:.4}, ETA {eta}", p.energy)
    }

    /// Shows one step's progress.
    pub fn update(&mut self, p: &crease::flow::Progress) {
        if self.mode == Mode::Quiet {
            return;
        }
        let now = self.start.elapsed().as_secs_f64();
        if let Some(f) = p.fraction {
            self.samples.push(Sample {
                seconds: now,
                fraction: f,
            });
            // Keep the samples of the last ~10 s.
            if self.samples.len() > 64 && now - self.samples[0].seconds > 10.0 {
                let cut = self.samples.len() / 2;
                self.samples.drain(..cut);
            }
        }
        if p.step == 0 {
            // no rate to extrapolate from yet
            if let Some(b) = &self.bar {
                b.set_message(self.text(p, None));
            } else if self.mode == Mode::Lines && self.last_line.is_none() {
                eprintln!("{}", self.text(p, None));
                self.last_line = Some(Instant::now());
            }
            return;
        }
        let eta = self.eta(now, p.step, p.max_steps, p.fraction);
        let position = match p.fraction {
            Some(f) => f,
            None => p.step as f64 / p.max_steps.max(1) as f64,
        };
        if let Some(b) = &self.bar {
            b.set_position((position.clamp(0.0, 1.0) * 1000.0) as u64);
            b.set_message(self.text(p, eta));
        } else if self.mode == Mode::Lines
            && self
                .last_line
                .is_none_or(|t| t.elapsed().as_secs_f64() >= 1.0)
        {
            eprintln!("{}", self.text(p, eta));
            self.last_line = Some(Instant::now());
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eta_is_the_earliest_stopping_rule() {
        let opts = crease::flow::FlowOptions::default();
        let mut p = FlowProgress::new(Mode::Quiet, &opts);
        // 10% per second for 2 s, 10 steps per second: target in 8 s, step limit in 98 s.
        for k in 0..=20 {
            p.samples.push(Sample {
                seconds: 0.1 * k as f64,
                fraction: 0.01 * k as f64,
            });
        }
        let eta = p.eta(2.0, 20, 1000, Some(0.2)).unwrap();
        assert!((eta - 8.0).abs() < 1e-9, "{eta}");
        // The step limit comes first.
        let eta = p.eta(2.0, 20, 30, Some(0.2)).unwrap();
        assert!((eta - 1.0).abs() < 1e-9, "{eta}");
        // Too early to tell.
        let q = FlowProgress::new(Mode::Quiet, &opts);
        assert!(q.eta(0.1, 1, 1000, Some(0.01)).is_none());
        assert_eq!(format_duration(75.0), "1 min 15 s");
        assert_eq!(format_duration(3.4), "3 s");
    }
}
