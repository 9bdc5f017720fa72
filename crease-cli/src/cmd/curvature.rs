//! `crease curvature MESH [--json] [--csv FILE]`: the paper's discrete curvatures of a mesh.
//!
//! Prints a short summary (counts, E18, E19, E20 in radians and in multiples of π), or with
//! `--json` one JSON object (the library's [`crease::curvature::CurvatureReport`]). `--csv FILE`
//! writes one row per vertex in file order, `vertex,theta,phi,k_gauss,k_plus,k_minus,k_abs`
//! (radians, 0-based vertex index, floats that read back exactly; `phi`, `k_plus`, `k_minus`,
//! `k_abs` empty for vertices that are not interior), through a temporary file in the same folder
//! renamed into place, so a failed run leaves no partial file.

use anyhow::Context;
use crease::curvature::{curvature_report, vertex_curvatures, CurvatureReport, VertexCurvatures};
use std::f64::consts::PI;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Arguments of `crease curvature`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The mesh file (format by extension).
    pub mesh: PathBuf,
    /// Print one JSON object on stdout instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// Also write per-vertex curvatures to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

/// Runs `crease curvature`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let mesh = crate::load::load_mesh(&args.mesh)?;
    let curvatures = vertex_curvatures(&mesh);
    let report = curvature_report(&mesh, &curvatures);
    if let Some(path) = &args.csv {
        write_csv(path, &curvatures)?;
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        serde_json::to_writer_pretty(&mut out, &report).context("writing JSON to stdout")?;
        writeln!(out)?;
    } else {
        write_summary(&mut out, &args.mesh, &report)?;
        if let Some(path) = &args.csv {
            writeln!(out, "per-vertex values written to {}", path.display())?;
        }
    }
    Ok(())
}

/// The human summary.
fn write_summary(out: &mut impl Write, path: &Path, r: &CurvatureReport) -> std::io::Result<()> {
    writeln!(out, "{}", path.display())?;
    writeln!(
        out,
        "  vertices {}, faces {}, Euler characteristic {}, components {}",
        r.vertices, r.faces, r.euler_characteristic, r.components
    )?;
    writeln!(
        out,
        "  boundary vertices {}, non-manifold vertices {}, isolated vertices {}",
        r.boundary_vertices, r.non_manifold_vertices, r.isolated_vertices
    )?;
    for (name, what, value) in [
        ("E18", "Σ k_G  ", r.e18),
        ("E19", "Σ |k_G|", r.e19),
        ("E20", "Σ |κ|  ", r.e20),
    ] {
        writeln!(
            out,
            "  {name} = {what} = {value:.12} rad = {:.9} π",
            value / PI
        )?;
    }
    if r.closed {
        writeln!(
            out,
            "  closed surface: E18 = 2πχ = {:.12}; E20 ≥ 2π(4 − χ) = {:.12} ({:.9} π), equal for tight surfaces",
            2.0 * PI * r.euler_characteristic as f64,
            r.e20_lower_bound,
            r.e20_lower_bound / PI
        )?;
    }
    writeln!(
        out,
        "  The sums run over the {} interior vertices; boundary, non-manifold and isolated vertices are excluded.",
        r.interior_vertices
    )
}

/// Writes the per-vertex CSV atomically (temporary file in the same folder, then rename).
fn write_csv(path: &Path, c: &VertexCurvatures) -> anyhow::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let tmp = tempfile::NamedTempFile::new_in(dir)
        .with_context(|| format!("{}: cannot create a temporary file", dir.display()))?;
    {
        let mut w = std::io::BufWriter::new(tmp.as_file());
        write_rows(&mut w, c).with_context(|| format!("{}: write failed", path.display()))?;
        w.flush()
            .with_context(|| format!("{}: write failed", path.display()))?;
    }
    tmp.as_file()
        .sync_all()
        .with_context(|| format!("{}: write failed", path.display()))?;
    tmp.persist(path).map_err(|e| e.error).with_context(|| {
        format!(
            "{}: cannot move the written file into place",
            path.display()
        )
    })?;
    Ok(())
}

/// The CSV rows (header first); `{}` prints the shortest decimal that reads back bit-identical.
fn write_rows(w: &mut impl Write, c: &VertexCurvatures) -> std::io::Result<()> {
    writeln!(w, "vertex,theta,phi,k_gauss,k_plus,k_minus,k_abs")?;
    for v in 0..c.theta.len() {
        if c.interior[v] {
            writeln!(
                w,
                "{v},{},{},{},{},{},{}",
                c.theta[v], c.phi[v], c.k_gauss[v], c.k_plus[v], c.k_minus[v], c.k_abs[v]
            )?;
        } else {
            writeln!(w, "{v},{},,{},,,", c.theta[v], c.k_gauss[v])?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crease::shapes;

    fn parse(text: &str) -> Vec<Vec<Option<f64>>> {
        text.lines()
            .skip(1)
            .map(|l| {
                l.split(',')
                    .map(|f| {
                        if f.is_empty() {
                            None
                        } else {
                            Some(f.parse().unwrap())
                        }
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn csv_reads_back_exactly_and_leaves_non_interior_fields_empty() {
        let m = shapes::add_normal_noise(&shapes::cone_patch(9, 0.4), 0.2, 3);
        let c = vertex_curvatures(&m);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("k.csv");
        write_csv(&path, &c).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(
            text.lines().next(),
            Some("vertex,theta,phi,k_gauss,k_plus,k_minus,k_abs")
        );
        let rows = parse(&text);
        assert_eq!(rows.len(), m.num_vertices());
        for (v, row) in rows.iter().enumerate() {
            assert_eq!(row.len(), 7);
            assert_eq!(row[0], Some(v as f64));
            assert_eq!(row[1].unwrap().to_bits(), c.theta[v].to_bits());
            assert_eq!(row[3].unwrap().to_bits(), c.k_gauss[v].to_bits());
            if c.interior[v] {
                for (i, x) in [
                    (2, c.phi[v]),
                    (4, c.k_plus[v]),
                    (5, c.k_minus[v]),
                    (6, c.k_abs[v]),
                ] {
                    assert_eq!(row[i].unwrap().to_bits(), x.to_bits());
                }
            } else {
                assert!(
                    row[2].is_none() && row[4].is_none() && row[5].is_none() && row[6].is_none()
                );
            }
        }
        // Only the output file is left in the folder.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn csv_into_a_missing_folder_fails_cleanly() {
        let c = vertex_curvatures(&shapes::tetrahedron());
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("no/such/folder/k.csv");
        let err = write_csv(&path, &c).unwrap_err();
        assert!(format!("{err:#}").contains("no/such/folder"), "{err:#}");
        assert!(!path.exists());
    }

    #[test]
    fn summary_mentions_the_totals_and_the_exclusion_rule() {
        let m = shapes::cube(2);
        let r = curvature_report(&m, &vertex_curvatures(&m));
        let mut buf = Vec::new();
        write_summary(&mut buf, Path::new("cube.obj"), &r).unwrap();
        let s = String::from_utf8(buf).unwrap();
        assert!(s.contains("E20") && s.contains("4.000000000 π"), "{s}");
        assert!(s.contains("boundary vertices 0"));
        assert!(s.contains("excluded"));
        let json = serde_json::to_value(&r).unwrap();
        for key in [
            "vertices",
            "faces",
            "euler_characteristic",
            "boundary_vertices",
            "e18",
            "e19",
            "e20",
        ] {
            assert!(json.get(key).is_some(), "{key}");
        }
    }
}
