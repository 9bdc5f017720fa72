//! `crease bench`: run denoisers over a CSV of noisy/clean pairs and tabulate their quality.

use crate::progress;
use crease::eval::bench::{read_pairs, run_bench, BenchOptions, BenchReport};
use crease::eval::denoiser::{self, Method};
use std::path::PathBuf;

/// Arguments of `crease bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The pairs file: CSV `name,noisy,clean,sigma`, paths relative to its folder.
    pub pairs: PathBuf,
    /// Comma-separated methods to run (default: all known).
    #[arg(long, value_delimiter = ',')]
    pub methods: Vec<String>,
    /// Also write the report as JSON to this file.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Also run every method over a grid of its strength and report the best point.
    #[arg(long)]
    pub sweep: bool,
    /// No progress output.
    #[arg(short, long)]
    pub quiet: bool,
    /// Progress as plain lines when stderr is not a terminal.
    #[arg(short, long)]
    pub verbose: bool,
}

/// Picks the named methods from the library's registry (all of them when `names` is empty).
fn select(names: &[String]) -> anyhow::Result<Vec<&'static dyn Method>> {
    if names.is_empty() {
        return Ok(denoiser::methods().to_vec());
    }
    let mut chosen: Vec<&'static dyn Method> = Vec::new();
    for name in names {
        let m = denoiser::find(name.trim())?;
        if chosen.iter().any(|c| c.name() == m.name()) {
            anyhow::bail!("method `{}` is given twice", m.name());
        }
        chosen.push(m);
    }
    Ok(chosen)
}

fn fmt_opt(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(|| "-".into(), |v| format!("{v:.digits$}"))
}

/// The report as a plain-text table: one line per pair and method (and the input), then the
/// averages per noise level.
pub fn table(r: &BenchReport) -> String {
    let mut lines: Vec<Vec<String>> = Vec::new();
    let mut head = vec![
        "pair",
        "noise",
        "method",
        "strength",
        "angle(deg)",
        "Ev",
        "seconds",
    ];
    if r.sweep {
        head.extend(["best strength", "best angle", "best Ev"]);
    }
    lines.push(head.iter().map(|s| s.to_string()).collect());
    for input in &r.inputs {
        let mut l = vec![
            input.pair.clone(),
            format!("{}", input.sigma),
            "input".into(),
            "-".into(),
            fmt_opt(input.comparison.mean_angle_deg, 3),
            format!("{:.3e}", input.comparison.ev),
            "-".into(),
        ];
        if r.sweep {
            l.extend(["-".into(), "-".into(), "-".into()]);
        }
        lines.push(l);
        for row in r.rows.iter().filter(|row| row.pair == input.pair) {
            let (angle, ev, secs) = match (&row.score, &row.error) {
                (Some(s), _) => (
                    fmt_opt(s.mean_angle_deg, 3),
                    format!("{:.3e}", s.ev),
                    format!("{:.2}", s.seconds),
                ),
                (None, e) => (
                    format!("failed: {}", e.as_deref().unwrap_or("?")),
                    "-".into(),
                    "-".into(),
                ),
            };
            let mut l = vec![
                row.pair.clone(),
                format!("{}", row.sigma),
                row.method.clone(),
                row.strength.clone(),
                angle,
                ev,
                secs,
            ];
            if let Some(sw) = &row.sweep {
                l.push(sw.best_strength.clone().unwrap_or_else(|| "-".into()));
                l.push(fmt_opt(sw.best.as_ref().and_then(|b| b.mean_angle_deg), 3));
                l.push(
                    sw.best
                        .as_ref()
                        .map_or_else(|| "-".into(), |b| format!("{:.3e}", b.ev)),
                );
            } else if r.sweep {
                l.extend(["-".into(), "-".into(), "-".into()]);
            }
            lines.push(l);
        }
    }
    let mut out = render(&lines);
    out.push('\n');
    out += &side_by_side(r);
    out.push('\n');
    let mut sum: Vec<Vec<String>> =
        vec![["noise", "method", "pairs", "mean angle(deg)", "mean Ev"]
            .iter()
            .map(|s| s.to_string())
            .collect()];
    if r.sweep {
        sum[0].push("mean best angle".into());
    }
    for s in &r.summary {
        let mut l = vec![
            format!("{}", s.sigma),
            s.method.clone(),
            s.pairs.to_string(),
            fmt_opt(s.mean_angle_deg, 3),
            s.ev.map_or_else(|| "-".into(), |v| format!("{v:.3e}")),
        ];
        if r.sweep {
            l.push(fmt_opt(s.best_mean_angle_deg, 3));
        }
        sum.push(l);
    }
    out += &render(&sum);
    out
}

/// One line per pair: the input's mean angle and each method's at its default and, with a sweep,
/// at its best grid point (with the point).
fn side_by_side(r: &BenchReport) -> String {
    let mut methods: Vec<&str> = Vec::new();
    for row in &r.rows {
        if !methods.contains(&row.method.as_str()) {
            methods.push(&row.method);
        }
    }
    let mut head = vec!["pair".to_string(), "noise".into(), "input".into()];
    for m in &methods {
        head.push(format!("{m} default"));
        if r.sweep {
            head.push(format!("{m} best"));
            head.push(format!("{m} best at"));
        }
    }
    let mut lines = vec![head];
    for input in &r.inputs {
        let mut l = vec![
            input.pair.clone(),
            format!("{}", input.sigma),
            fmt_opt(input.comparison.mean_angle_deg, 2),
        ];
        for m in &methods {
            let row = r
                .rows
                .iter()
                .find(|row| row.pair == input.pair && row.method == *m);
            l.push(fmt_opt(
                row.and_then(|x| x.score.as_ref())
                    .and_then(|s| s.mean_angle_deg),
                2,
            ));
            if r.sweep {
                let sw = row.and_then(|x| x.sweep.as_ref());
                l.push(fmt_opt(
                    sw.and_then(|s| s.best.as_ref())
                        .and_then(|b| b.mean_angle_deg),
                    2,
                ));
                l.push(
                    sw.and_then(|s| s.best_strength.clone())
                        .unwrap_or_else(|| "-".into()),
                );
            }
        }
        lines.push(l);
    }
    render(&lines)
}

/// Left-aligned columns separated by two spaces, with a rule under the header.
fn render(lines: &[Vec<String>]) -> String {
    let cols = lines.iter().map(|l| l.len()).max().unwrap_or(0);
    let width: Vec<usize> = (0..cols)
        .map(|c| {
            lines
                .iter()
                .filter_map(|l| l.get(c))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = String::new();
    for (i, l) in lines.iter().enumerate() {
        let cells: Vec<String> = l
            .iter()
            .enumerate()
            .map(|(c, s)| format!("{s:<w$}", w = width[c]))
            .collect();
        out += cells.join("  ").trim_end();
        out.push('\n');
        if i == 0 {
            let total = width.iter().sum::<usize>() + 2 * cols.saturating_sub(1);
            out += &"-".repeat(total);
            out.push('\n');
        }
    }
    out
}

/// Runs `crease bench`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let refs = select(&args.methods)?;
    let pairs = read_pairs(&args.pairs)?;
    let opts = BenchOptions { sweep: args.sweep };
    let total = crease::eval::bench::runs_per_pair(&refs, &opts) as u64 * pairs.len() as u64;
    let mode = progress::mode(args.quiet, args.verbose);
    let bar = progress::bar(
        mode,
        total,
        "{elapsed_precise} [{bar:40}] {pos}/{len} runs  {msg}",
    );
    let report = run_bench(&pairs, &refs, &opts, &mut |p| {
        if !p.starting {
            if let Some(b) = &bar {
                b.set_position(p.done as u64);
            }
            return;
        }
        if let Some(b) = &bar {
            b.set_position(p.done as u64);
            b.set_message(format!("{} {} {}", p.pair, p.method, p.point));
        } else if mode == progress::Mode::Lines {
            eprintln!(
                "[{}/{}] {} {} {}",
                p.done + 1,
                p.total,
                p.pair,
                p.method,
                p.point
            );
        }
    });
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let report = report?;
    print!("{}", table(&report));
    if let Some(path) = &args.json {
        crease::mesh::io::write_atomically(path, |w| {
            serde_json::to_writer_pretty(&mut *w, &report).map_err(std::io::Error::other)?;
            writeln!(w)
        })?;
    }
    Ok(())
}
