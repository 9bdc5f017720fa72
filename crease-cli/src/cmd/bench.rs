//! `crease bench`: run denoisers over a CSV of noisy/clean pairs and tabulate their quality.

use crate::progress;
use crease::eval::bench::{read_pairs, run_bench, BenchOptions, BenchReport};
use crease::eval::denoiser::{CurvatureFlowDenoiser, Denoiser, McfDenoiser};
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

/// Every method the benchmark knows, by name.
pub fn registry() -> Vec<Box<dyn Denoiser>> {
    vec![
        Box::new(CurvatureFlowDenoiser::default()),
        Box::new(CurvatureFlowDenoiser {
            options: crease::flow::FlowOptions {
                energy: crease::flow::Energy::Naive,
                ..Default::default()
            },
        }),
        Box::new(McfDenoiser::default()),
    ]
}

/// Picks the named methods from the registry (all of them when `names` is empty).
fn select(names: &[String]) -> anyhow::Result<Vec<Box<dyn Denoiser>>> {
    let all = registry();
    if names.is_empty() {
        return Ok(all);
    }
    let known: Vec<String> = all.iter().map(|d| d.name()).collect();
    let mut pool: Vec<Option<Box<dyn Denoiser>>> = all.into_iter().map(Some).collect();
    let mut chosen = Vec::new();
    for name in names {
        let name = name.trim();
        match known.iter().position(|k| k == name) {
            Some(i) => match pool[i].take() {
                Some(d) => chosen.push(d),
                None => anyhow::bail!("method `{name}` is given twice"),
            },
            None => anyhow::bail!(
                "unknown method `{name}`; known methods: {}",
                known.join(", ")
            ),
        }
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
                l.push(fmt_opt(sw.best_strength, 3));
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
    let methods = select(&args.methods)?;
    let pairs = read_pairs(&args.pairs)?;
    let refs: Vec<&dyn Denoiser> = methods.iter().map(|d| d.as_ref()).collect();
    let opts = BenchOptions { sweep: args.sweep };
    let total = crease::eval::bench::runs_per_pair(&refs, &opts) as u64 * pairs.len() as u64;
    let mode = progress::mode(args.quiet, args.verbose);
    let bar = progress::bar(
        mode,
        total,
        "{elapsed_precise} [{bar:40}] {pos}/{len} runs  {msg}",
    );
    let report = run_bench(&pairs, &refs, &opts, &mut |p| {
        if let Some(b) = &bar {
            b.set_position(p.done as u64);
            b.set_message(format!("{} {}", p.pair, p.method));
        } else if mode == progress::Mode::Lines {
            eprintln!("[{}/{}] {} {}", p.done, p.total, p.pair, p.method);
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
