//! `crease render`: meshes to a PNG picture, side by side from one camera, optionally coloured by
//! a per-vertex scalar with a colour bar.
//!
//! Colourings (`--color`):
//! - `k_abs`: the Banchoff–Kühnel `|κ|` per vertex (radians, integrated over the star);
//! - `k_plus`: its positive part `k⁺` (radians);
//! - `k_gauss`: the angle defect `2π − Θ` (radians; diverging map, red positive, blue negative);
//! - `error:REFERENCE`: the distance from each vertex to the reference's vertex with the same index
//!   (mesh units; the meshes must have as many vertices as the reference);
//! - `angle:REFERENCE`: the angle in degrees between each vertex normal and the reference's.
//!
//! Non-negative quantities (`k_abs`, `k_plus`, `error`, `angle`) use the sequential viridis map
//! from 0 to the 98th percentile of the values (higher values in the end colour); the signed `k_gauss` uses the diverging map, symmetric
//! about 0. Vertices without a value (curvature at boundary vertices) are grey.
//!
//! Framing (`--camera`): one camera for all panels, unless the meshes' sizes differ by more than
//! 2×, when each panel is framed on its own mesh (`auto`, the default); `shared` or `own` force
//! either.

use anyhow::bail;
use crease::render::{render_panels, ColorMapSpec, Framing, Panel, RenderOptions, Shading, UpAxis};
use crease::Mesh;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// What the surface is coloured by.
#[derive(Debug, Clone, PartialEq)]
pub enum ColorBy {
    /// Banchoff–Kühnel |κ| per vertex.
    KAbs,
    /// Its positive part k⁺ per vertex.
    KPlus,
    /// Angle defect per vertex.
    KGauss,
    /// Distance to the same-index vertex of a reference mesh.
    Error(PathBuf),
    /// Angle between vertex normals and the reference's, degrees.
    Angle(PathBuf),
}

impl FromStr for ColorBy {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "k_abs" => Ok(ColorBy::KAbs),
            "k_plus" => Ok(ColorBy::KPlus),
            "k_gauss" => Ok(ColorBy::KGauss),
            _ => {
                if let Some(p) = s.strip_prefix("error:").filter(|p| !p.is_empty()) {
                    Ok(ColorBy::Error(PathBuf::from(p)))
                } else if let Some(p) = s.strip_prefix("angle:").filter(|p| !p.is_empty()) {
                    Ok(ColorBy::Angle(PathBuf::from(p)))
                } else {
                    Err(format!(
                        "`{s}`: expected k_abs, k_plus, k_gauss, error:REFERENCE or angle:REFERENCE"
                    ))
                }
            }
        }
    }
}

/// A view direction `AZ,EL` in degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Azimuth, degrees.
    pub azimuth: f64,
    /// Elevation, degrees.
    pub elevation: f64,
}

impl FromStr for View {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("`{s}`: expected AZ,EL in degrees, e.g. 30,20");
        let (a, e) = s.split_once(',').ok_or_else(bad)?;
        let azimuth: f64 = a.trim().parse().map_err(|_| bad())?;
        let elevation: f64 = e.trim().parse().map_err(|_| bad())?;
        if !azimuth.is_finite() || !elevation.is_finite() {
            return Err(bad());
        }
        Ok(View { azimuth, elevation })
    }
}

/// A colour range `LO,HI` in the scalar's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Value at the map's start.
    pub lo: f64,
    /// Value at the map's end.
    pub hi: f64,
}

impl FromStr for Range {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("`{s}`: expected LO,HI with LO < HI, e.g. 0,0.5");
        let (a, b) = s.split_once(',').ok_or_else(bad)?;
        let lo: f64 = a.trim().parse().map_err(|_| bad())?;
        let hi: f64 = b.trim().parse().map_err(|_| bad())?;
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(bad());
        }
        Ok(Range { lo, hi })
    }
}

/// A picture size `WxH` in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Size {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
}

impl FromStr for Size {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("`{s}`: expected WIDTHxHEIGHT in pixels (1 to 16384), e.g. 800x600");
        let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
        let width: u32 = w.trim().parse().map_err(|_| bad())?;
        let height: u32 = h.trim().parse().map_err(|_| bad())?;
        if !(1..=16384).contains(&width) || !(1..=16384).contains(&height) {
            return Err(bad());
        }
        Ok(Size { width, height })
    }
}

/// The world axis shown upwards.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Up {
    /// +Y up (most mesh files).
    Y,
    /// +Z up (CAD and scientific data).
    Z,
}

/// How the panels are framed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum CameraArg {
    /// One camera, unless the meshes' sizes differ by more than 2×; then one per panel.
    Auto,
    /// One camera fitted to all meshes (same place, same scale in every panel).
    Shared,
    /// Each panel framed on its own mesh.
    Own,
}

/// Arguments of `crease render`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Mesh files; several are drawn side by side from one camera, captioned with their names.
    #[arg(required = true, value_name = "MESH")]
    pub meshes: Vec<PathBuf>,
    /// The PNG file to write.
    #[arg(short, long, value_name = "OUT.png")]
    pub output: PathBuf,
    /// Caption of a panel instead of its file name; give it once per mesh, in order [default:
    /// the file names].
    #[arg(long = "label", value_name = "TEXT")]
    pub labels: Vec<String>,
    /// Colour by k_abs, k_plus, k_gauss, error:REFERENCE (distance to the same-index vertex) or
    /// angle:REFERENCE (vertex-normal angle, degrees) [default: none, uniform grey].
    #[arg(long, value_name = "WHAT")]
    pub color: Option<ColorBy>,
    /// Colour range LO,HI; values outside are shown in the end colours [default: 0 to the 98th
    /// percentile of the values, or symmetric about 0 for k_gauss].
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "LO,HI",
        requires = "color"
    )]
    pub range: Option<Range>,
    /// View direction: azimuth,elevation in degrees.
    #[arg(
        long,
        default_value = "30,20",
        allow_hyphen_values = true,
        value_name = "AZ,EL"
    )]
    pub view: View,
    /// Size of the whole picture in pixels.
    #[arg(long, default_value = "800x600", value_name = "WxH")]
    pub size: Size,
    /// Draw the mesh edges over the surface.
    #[arg(long)]
    pub wireframe: bool,
    /// Flat shading (one normal per face) instead of smooth.
    #[arg(long)]
    pub flat: bool,
    /// The world axis shown upwards.
    #[arg(long, value_enum, default_value = "y")]
    pub up: Up,
    /// Supersampling factor per direction (anti-aliasing), 1 to 8.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=8))]
    pub supersample: u32,
    /// Panels per row [default: all in one row].
    #[arg(long, value_parser = crate::opts::count)]
    pub columns: Option<usize>,
    /// Framing of the panels.
    #[arg(long, value_enum, default_value = "auto")]
    pub camera: CameraArg,
    /// Allow the picture to be written over one of the input files.
    #[arg(long)]
    pub overwrite: bool,
    /// Print nothing on success.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Per-vertex values that may be missing, as `f64` with NaN for "missing".
trait AsScalar {
    fn as_scalar(&self) -> f64;
}

impl AsScalar for f64 {
    fn as_scalar(&self) -> f64 {
        *self
    }
}

impl AsScalar for Option<f64> {
    fn as_scalar(&self) -> f64 {
        self.unwrap_or(f64::NAN)
    }
}

fn to_scalars<T: AsScalar>(v: &[T]) -> Vec<f64> {
    v.iter().map(AsScalar::as_scalar).collect()
}

fn caption(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string())
}

/// Per-vertex comparison with a reference of the same vertex count.
fn compare(
    mesh: &Mesh,
    path: &Path,
    reference: &Mesh,
    ref_path: &Path,
    f: impl Fn(usize) -> f64,
) -> anyhow::Result<Vec<f64>> {
    if mesh.num_vertices() != reference.num_vertices() {
        bail!(
            "{}: has {} vertices but the reference {} has {}; error colouring compares vertices \
             of the same index",
            path.display(),
            mesh.num_vertices(),
            ref_path.display(),
            reference.num_vertices()
        );
    }
    Ok((0..mesh.num_vertices()).map(f).collect())
}

/// The colour map for a quantity: diverging for the signed angle defect, sequential for the
/// non-negative others.
pub fn map_for(color: &ColorBy) -> crease::render::ColorMap {
    match color {
        ColorBy::KGauss => crease::render::ColorMap::Diverging,
        _ => crease::render::ColorMap::Viridis,
    }
}

/// The automatic range of a non-negative quantity: from 0 to the 98th percentile of the values,
/// so that a few extreme vertices (corners) do not leave the rest of the surface in one colour;
/// the values above it are shown in the end colour. `None` for the signed `k_gauss`.
fn sequential_range(color: &ColorBy, values: &[Vec<f64>]) -> Option<[f64; 2]> {
    if *color == ColorBy::KGauss {
        return None;
    }
    let mut v: Vec<f64> = values
        .iter()
        .flatten()
        .copied()
        .filter(|x| x.is_finite())
        .collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let p98 = v[((v.len() - 1) as f64 * 0.98).round() as usize];
    let hi = if p98 > 0.0 { p98 } else { v[v.len() - 1] };
    (hi > 0.0).then_some([0.0, hi])
}

/// The scalars of each mesh for the colouring, and the colour bar's title.
fn colour_values(
    color: &ColorBy,
    meshes: &[Mesh],
    paths: &[PathBuf],
) -> anyhow::Result<(Vec<Vec<f64>>, String)> {
    match color {
        ColorBy::KAbs => Ok((
            meshes
                .iter()
                .map(|m| to_scalars(&crease::curvature::vertex_curvatures(m).k_abs))
                .collect(),
            "|κ| (rad)".into(),
        )),
        ColorBy::KPlus => Ok((
            meshes
                .iter()
                .map(|m| to_scalars(&crease::curvature::vertex_curvatures(m).k_plus))
                .collect(),
            "k⁺ (rad)".into(),
        )),
        ColorBy::KGauss => Ok((
            meshes
                .iter()
                .map(|m| to_scalars(&crease::curvature::vertex_curvatures(m).k_gauss))
                .collect(),
            "k_G (rad)".into(),
        )),
        ColorBy::Error(r) | ColorBy::Angle(r) => {
            let reference = crate::load::load_mesh(r)?;
            let ref_normals = reference.vertex_normals();
            let angle = matches!(color, ColorBy::Angle(_));
            let mut out = Vec::with_capacity(meshes.len());
            for (m, p) in meshes.iter().zip(paths) {
                let values = if angle {
                    let normals = m.vertex_normals();
                    compare(m, p, &reference, r, |v| {
                        let (a, b) = (normals[v], ref_normals[v]);
                        if a.length() == 0.0 || b.length() == 0.0 {
                            f64::NAN
                        } else {
                            a.angle_between(b).to_degrees()
                        }
                    })?
                } else {
                    compare(m, p, &reference, r, |v| {
                        (m.positions()[v] - reference.positions()[v]).length()
                    })?
                };
                out.push(values);
            }
            let title = if angle {
                "normal angle (°)"
            } else {
                "distance (mesh units)"
            };
            Ok((out, title.into()))
        }
    }
}

/// Checks the picture's path before any work: a .png file, not one of the meshes or references.
fn check_outputs(args: &Args) -> anyhow::Result<()> {
    let mut inputs: Vec<&Path> = args.meshes.iter().map(|p| p.as_path()).collect();
    if let Some(ColorBy::Error(r) | ColorBy::Angle(r)) = &args.color {
        inputs.push(r.as_path());
    }
    crate::outputs::check(
        &crate::outputs::Output::new("-o", &args.output, crate::outputs::PNG),
        &inputs,
        args.overwrite,
    )
}

/// Runs `crease render`.
pub fn run(args: Args) -> anyhow::Result<()> {
    check_outputs(&args)?;
    if !args.labels.is_empty() && args.labels.len() != args.meshes.len() {
        anyhow::bail!(
            "{} --label values for {} mesh file(s): give one per mesh, or none",
            args.labels.len(),
            args.meshes.len()
        );
    }
    crate::load::set_wording(if args.quiet {
        crate::load::Boundary::Quiet
    } else {
        crate::load::Boundary::NotMoved
    });
    let meshes: Vec<Mesh> = args
        .meshes
        .iter()
        .map(|p| crate::load::load_mesh(p))
        .collect::<anyhow::Result<_>>()?;
    for (m, p) in meshes.iter().zip(&args.meshes) {
        if m.num_faces() == 0 {
            anyhow::bail!(
                "{}: has no faces ({} vertices), so there is nothing to draw",
                p.display(),
                m.num_vertices()
            );
        }
    }
    let captions: Vec<String> = if args.labels.is_empty() {
        args.meshes.iter().map(|p| caption(p)).collect()
    } else {
        args.labels.clone()
    };
    let (values, title) = match &args.color {
        Some(c) => {
            let (v, t) = colour_values(c, &meshes, &args.meshes)?;
            (Some(v), Some(t))
        }
        None => (None, None),
    };
    let panels: Vec<Panel<'_>> = meshes
        .iter()
        .enumerate()
        .map(|(i, m)| Panel {
            mesh: m,
            scalars: values.as_ref().map(|v| v[i].as_slice()),
            caption: if meshes.len() > 1 { &captions[i] } else { "" },
        })
        .collect();
    let options = RenderOptions {
        width: args.size.width,
        height: args.size.height,
        azimuth_deg: args.view.azimuth,
        elevation_deg: args.view.elevation,
        up: match args.up {
            Up::Y => UpAxis::Y,
            Up::Z => UpAxis::Z,
        },
        shading: if args.flat {
            Shading::Flat
        } else {
            Shading::Smooth
        },
        wireframe: args.wireframe,
        supersample: args.supersample,
        columns: args.columns,
        framing: match args.camera {
            CameraArg::Auto => Framing::Auto,
            CameraArg::Shared => Framing::Shared,
            CameraArg::Own => Framing::PerPanel,
        },
        ..Default::default()
    };
    let spec = ColorMapSpec {
        map: args
            .color
            .as_ref()
            .map_or(crease::render::ColorMap::Auto, map_for),
        label: title,
        range: args
            .range
            .map(|r| [r.lo, r.hi])
            .or_else(|| sequential_range(args.color.as_ref()?, values.as_ref()?)),
    };
    let img = render_panels(&panels, &spec, &options)?;
    img.save_png(&args.output)?;
    if args.quiet {
        return Ok(());
    }
    let range = values.as_ref().map(|v| spec.resolve(v.iter().flatten()));
    match range {
        Some(r) => println!(
            "wrote {} ({}x{}, {} mesh{}; colour range {} to {})",
            args.output.display(),
            img.width(),
            img.height(),
            meshes.len(),
            if meshes.len() == 1 { "" } else { "es" },
            crease::render::colormap::format_value(r.lo),
            crease::render::colormap::format_value(r.hi)
        ),
        None => println!(
            "wrote {} ({}x{}, {} mesh{})",
            args.output.display(),
            img.width(),
            img.height(),
            meshes.len(),
            if meshes.len() == 1 { "" } else { "es" }
        ),
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_parse() {
        assert_eq!("k_abs".parse::<ColorBy>(), Ok(ColorBy::KAbs));
        assert_eq!("k_gauss".parse::<ColorBy>(), Ok(ColorBy::KGauss));
        assert_eq!(
            "error:a/b.obj".parse::<ColorBy>(),
            Ok(ColorBy::Error("a/b.obj".into()))
        );
        assert_eq!(
            "angle:c.off".parse::<ColorBy>(),
            Ok(ColorBy::Angle("c.off".into()))
        );
        assert!("error:".parse::<ColorBy>().is_err());
        assert!("mean".parse::<ColorBy>().is_err());
        assert_eq!(
            "-30, 12.5".parse::<View>(),
            Ok(View {
                azimuth: -30.0,
                elevation: 12.5
            })
        );
        assert!("30".parse::<View>().is_err());
        assert!("nan,0".parse::<View>().is_err());
        assert_eq!(
            "640x480".parse::<Size>(),
            Ok(Size {
                width: 640,
                height: 480
            })
        );
        assert!("0x10".parse::<Size>().is_err());
        assert!("640".parse::<Size>().is_err());
        assert_eq!("-1,2".parse::<Range>(), Ok(Range { lo: -1.0, hi: 2.0 }));
        assert!("2,1".parse::<Range>().is_err());
    }

    #[test]
    fn error_colouring_needs_equal_vertex_counts() {
        let a = crease::shapes::cube(1);
        let b = crease::shapes::cube(2);
        let e = compare(&a, Path::new("a.obj"), &b, Path::new("b.obj"), |_| 0.0).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("a.obj") && msg.contains("b.obj") && msg.contains("8 vertices"));
        let same = compare(&a, Path::new("a.obj"), &a, Path::new("a.obj"), |v| v as f64).unwrap();
        assert_eq!(same.len(), 8);
    }

    #[test]
    fn non_negative_quantities_get_a_sequential_range_from_zero() {
        let mut v: Vec<f64> = (0..100).map(|i| i as f64 / 100.0).collect();
        v.push(50.0);
        v.push(f64::NAN);
        let r = sequential_range(&ColorBy::KAbs, &[v.clone()]).unwrap();
        assert_eq!(r[0], 0.0);
        assert!(r[1] < 1.0, "{r:?}");
        assert!(sequential_range(&ColorBy::KGauss, &[v]).is_none());
        assert_eq!(map_for(&ColorBy::KAbs), crease::render::ColorMap::Viridis);
        assert_eq!(
            map_for(&ColorBy::KGauss),
            crease::render::ColorMap::Diverging
        );
    }

    #[test]
    fn missing_values_become_nan() {
        assert!(to_scalars(&[Some(1.0), None])[1].is_nan());
        assert_eq!(to_scalars(&[2.0f64]), vec![2.0]);
    }
}
