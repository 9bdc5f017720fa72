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
    /// Also write per-vertex curvatures to this CSV file [default: none].
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Allow the CSV file to be the mesh file.
    #[arg(long)]
    pub overwrite: bool,
    /// Print nothing (with --csv: only write the file).
    #[arg(short, long, conflicts_with = "json")]
    pub quiet: bool,
}

/// Runs `crease curvature`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if let Some(csv) = &args.csv {
        crate::outputs::check(
            &crate::outputs::Output::new("--csv", csv, crate::outputs::CSV),
            &[args.mesh.as_path()],
            args.overwrite,
        )?;
    }
    crate::load::set_wording(if args.quiet {
        crate::load::Boundary::Quiet
    } else {
        crate::load::Boundary::NotMoved
    });
    let mesh = crate::load::load_mesh(&args.mesh)?;
    let curvatures = vertex_curvatures(&mesh);
    let report = curvature_report(&mesh, &curvatures);
    if let Some(path) = &args.csv {
        write_csv(path, &curvatures)?;
    }
    if args.quiet {
        return Ok(());
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        let outputs: Vec<&Path> = args.csv.iter().map(|p| p.as_path()).collect();
        let head = crate::report::Head::new(&[args.mesh.as_path()], &outputs);
        let json = crate::report::to_json(head, &json_body(&report)?)?;
        out.write_all(json.as_bytes())
            .context("writing JSON to stdout")?;
    } else {
        write_summary(&mut out, &args.mesh, &report)?;
        if let Some(path) = &args.csv {
            writeln!(out, "per-vertex values written to {}", path.display())?;
        }
    }
    Ok(())
}

/// The report as JSON: the library's fields, without the closed-surface bound `e20_lower_bound`
/// for a surface that is not closed (it holds only for closed ones), and with the unit.
fn json_body(r: &CurvatureReport) -> anyhow::Result<serde_json::Value> {
    let mut v = serde_json::to_value(r)?;
    if let Some(map) = v.as_object_mut() {
        if !r.closed {
            map.remove("e20_lower_bound");
        }
        map.insert(
            "unit".into(),
            "radians (curvatures integrated over vertex stars)".into(),
        );
    }
    Ok(v)
}

/// `v` with `digits` decimals, without the sign of a value that rounds to zero.
fn fixed(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// The human summary.
fn write_summary(out: &mut impl Write, path: &Path, r: &CurvatureReport) -> std::io::Result<()> {
    writeln!(out, "{}", path.display())?;
    let welded = r.welded_vertices.map_or(String::new(), |w| {
        format!(" ({w} seam copies welded to the others, as the denoisers do)")
    });
    writeln!(
        out,
        "  vertices {}{welded}, faces {}, Euler characteristic {}, components {}",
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
            "  {name} = {what} = {} rad = {} π",
            fixed(value, 12),
            fixed(value / PI, 9)
        )?;
    }
    if r.closed {
        let bound = if r.components == 1 {
            "2π(4 − χ)".to_string()
        } else {
            format!("2π(4·{} − χ), the sum over its components,", r.components)
        };
        writeln!(
            out,
            "  closed surface: E18 = 2πχ = {}; E20 ≥ {bound} = {} ({} π), equal for tight surfaces",
            fixed(2.0 * PI * r.euler_characteristic as f64, 12),
            fixed(r.e20_lower_bound, 12),
            fixed(r.e20_lower_bound / PI, 9)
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
    crease::mesh::io::write_atomically(path, |w| write_rows(w, c))?;
    Ok(())
}

/// The CSV rows (header first); `{}` prints the shortest decimal that reads back bit-identical.
fn write_rows(w: &mut dyn Write, c: &VertexCurvatures) -> std::io::Result<()> {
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
        assert_eq!(fixed(-1e-12, 9), "0.000000000");
        assert_eq!(fixed(-0.5, 1), "-0.5");
        let open = shapes::cone_patch(6, 0.3);
        let ro = curvature_report(&open, &vertex_curvatures(&open));
        assert!(json_body(&ro).unwrap().get("e20_lower_bound").is_none());
        assert!(json_body(&r).unwrap().get("e20_lower_bound").is_some());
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
