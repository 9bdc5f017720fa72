//! `crease compare`: quality metrics of a result against a reference mesh.

use crease::eval::metrics::{compare, Comparison};
use std::path::PathBuf;

/// Arguments of `crease compare`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The result mesh (e.g. a denoised mesh).
    pub result: PathBuf,
    /// The reference (ground-truth) mesh.
    pub reference: PathBuf,
    /// Print the metrics as JSON (keys mean_angle_deg, ev, rms, hausdorff, volume_change,
    /// same_faces, ...) instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The human-readable table of a comparison.
pub fn table(c: &Comparison) -> String {
    let mut s = String::new();
    let angle = match (c.mean_angle_deg, &c.mean_angle_note) {
        (Some(a), _) => format!("{a:.4} deg"),
        (None, Some(note)) => format!("n/a ({note})"),
        (None, None) => "n/a".into(),
    };
    let rel = |x: f64| format!("{x:.6e}  ({:.6e} in mesh units)", x * c.diagonal);
    s += &format!("mean normal angle   {angle}\n");
    s += &format!("Ev                  {}\n", rel(c.ev));
    s += &format!("RMS                 {}\n", rel(c.rms));
    s += &format!("Hausdorff           {}\n", rel(c.hausdorff));
    s += &match c.volume_change {
        Some(v) => format!("volume change       {:+.4}%\n", 100.0 * v),
        None => "volume change       n/a (both meshes must be closed)\n".into(),
    };
    s += &format!(
        "same faces          {}\n",
        if c.same_faces { "yes" } else { "no" }
    );
    if c.degenerate_faces > 0 {
        s += &format!(
            "degenerate faces    {} (left out of the angle)\n",
            c.degenerate_faces
        );
    }
    s += &format!(
        "distances are relative to the reference's bounding-box diagonal {:.6}\n",
        c.diagonal
    );
    s
}

/// Runs `crease compare`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let result = crate::load::load_mesh(&args.result)?;
    let reference = crate::load::load_mesh(&args.reference)?;
    let c = compare(&result, &reference).map_err(|e| {
        anyhow::anyhow!(
            "{} vs {}: {e}",
            args.result.display(),
            args.reference.display()
        )
    })?;
    if args.json {
        #[derive(serde::Serialize)]
        struct Absolute {
            unit: &'static str,
            ev: f64,
            rms: f64,
            hausdorff: f64,
        }
        #[derive(serde::Serialize)]
        struct Body<'a> {
            length_unit: &'static str,
            absolute: Absolute,
            #[serde(flatten)]
            comparison: &'a Comparison,
        }
        let body = Body {
            length_unit: "ev, rms and hausdorff are relative to the reference's bounding-box \
                          diagonal (`diagonal`, mesh units); `absolute` gives them in mesh units",
            absolute: Absolute {
                unit: "mesh units",
                ev: c.ev * c.diagonal,
                rms: c.rms * c.diagonal,
                hausdorff: c.hausdorff * c.diagonal,
            },
            comparison: &c,
        };
        let head = crate::report::Head::new(&[&args.result, &args.reference], &[]);
        print!("{}", crate::report::to_json(head, &body)?);
    } else {
        print!("{}", table(&c));
    }
    Ok(())
}
