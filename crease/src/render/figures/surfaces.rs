//! Fig. 6, 9 and 10 (paper §3.4 and §4): surfaces.
//!
//! - Fig. 6: [`crate::shapes::folded_cube`]`(0.5)`, a cube whose top face is folded in along its
//!   diagonal. Its naive energy E19 = Σ|2π − Θ_i| (eq. 19) is 4π, the minimum, although the surface
//!   is not convex; the Banchoff–Kühnel energy E20 = Σ|κ|_i (eq. 20) is larger than 4π.
//! - Fig. 9: a CAD part (the given mesh, or [`crate::shapes::cad_part`]), the same with Gaussian
//!   noise along the vertex normals (σ × mean edge length), the noisy part after mean curvature
//!   motion ([`crate::flow::mcf`], default options), and after the proposed flow
//!   ([`crate::flow::curvature_flow`], default options: E20,
//!   discrepancy rule). Numbers: E20 and the mean normal angle to the original of each, and the
//!   times.
//! - Fig. 10: a box with unequal sides ([`crate::shapes::box_mesh`]), noisy and after the proposed
//!   flow.
//!
//! Mean normal angle ([`crate::eval::metrics::mean_normal_angle`]): the mean over faces of the angle, in degrees,
//! between the unit normals of the same face in two meshes with the same faces; faces whose normal
//! is undefined (zero area) in either mesh are left out.

use super::{failed, number, save, FigureError, FigureReport, ReproduceOptions};
use crate::flow::mcf::{mean_curvature_flow, McfOptions};
use crate::flow::{curvature_flow, mesh_energy, Energy, FlowOptions, FlowReport};
use crate::mesh::Mesh;
use crate::render::{render_panels, ColorMapSpec, Panel, RenderOptions, Shading, UpAxis};
use crate::shapes;
use glam::DVec3;
use std::path::Path;
use std::time::Instant;

/// Mean normal angle in degrees of `a` to the reference `b` (see the module docs); NaN when the
/// faces differ.
fn mean_normal_angle_deg(a: &Mesh, b: &Mesh) -> f64 {
    match crate::eval::metrics::mean_normal_angle(a, b) {
        Ok((Some(angle), _)) => angle,
        _ => f64::NAN,
    }
}

/// Mean curvature motion of `mesh` with the baseline's default options (implicit steps with the
/// cotangent Laplacian, [`crate::flow::mcf`]). Returns the result and its wall-clock seconds.
fn mean_curvature_motion(mesh: &Mesh) -> Result<(Mesh, f64), String> {
    let start = Instant::now();
    let (out, _) = mean_curvature_flow(mesh, &McfOptions::default()).map_err(|e| e.to_string())?;
    Ok((out, start.elapsed().as_secs_f64()))
}

fn proposed_flow(id: &str, noisy: &Mesh, quick: bool) -> Result<(Mesh, FlowReport), FigureError> {
    let mut opts = FlowOptions::default();
    if quick {
        opts.max_steps = 40;
    }
    curvature_flow(noisy, &opts, &mut |_| true).map_err(|e| failed(id, e))
}

fn picture_options(quick: bool, width: u32, height: u32, columns: usize) -> RenderOptions {
    let scale = if quick { 3 } else { 1 };
    RenderOptions {
        width: width / scale,
        height: height / scale,
        shading: Shading::Flat,
        supersample: if quick { 2 } else { 3 },
        columns: Some(columns),
        ..Default::default()
    }
}

pub(super) fn fig6(dir: &Path, opts: &ReproduceOptions) -> Result<FigureReport, FigureError> {
    let mesh = shapes::folded_cube(0.5);
    let e19 = mesh_energy(&mesh, Energy::Naive);
    let e20 = mesh_energy(&mesh, Energy::Tagc);
    let four_pi = 4.0 * std::f64::consts::PI;
    let cap1 = format!("E19 = {e19:.4} = 4π");
    let cap2 = format!("E20 = {e20:.4} > 4π");
    let mut ro = picture_options(opts.quick, 1000, 500, 2);
    ro.up = UpAxis::Z;
    ro.wireframe = true;
    // Two views: across the fold (the valley along the lowered diagonal shows as a V) and along
    // it (the surface is symmetric under a half turn about z, so these two cover it).
    ro.elevation_deg = 40.0;
    ro.azimuth_deg = 135.0;
    let mut ro_b = ro.clone();
    ro_b.azimuth_deg = 45.0;
    // Two views of the same surface: render each and put them side by side.
    ro.width /= 2;
    ro_b.width /= 2;
    ro.columns = None;
    ro_b.columns = None;
    let cs = ColorMapSpec::default();
    let left = render_panels(&[Panel::new(&mesh).with_caption(&cap1)], &cs, &ro)
        .map_err(|e| failed("fig6", e))?;
    let right = render_panels(&[Panel::new(&mesh).with_caption(&cap2)], &cs, &ro_b)
        .map_err(|e| failed("fig6", e))?;
    let mut img = crate::render::Image::new(
        left.width() + right.width(),
        left.height().max(right.height()),
        ro.background,
    );
    img.blit(&left, 0, 0);
    img.blit(&right, left.width() as i64, 0);
    let mut rep = save(
        "fig6",
        dir,
        &img,
        "Fig. 6: the folded cube",
        "A cube with its top face folded in along a diagonal, seen from two sides. Every vertex \
         has total angle Θ < 2π, so the naive energy (eq. 19) is 4π, its minimum, although the \
         surface is not convex (it lacks the two-piece property); the Banchoff–Kühnel energy \
         (eq. 20) sees the concave fold and is larger than 4π."
            .to_string(),
    )?;
    rep.numbers = vec![
        number("E19 (eq. 19)", e19, "rad"),
        number("E20 (eq. 20)", e20, "rad"),
        number("4π", four_pi, "rad"),
    ];
    Ok(rep)
}

pub(super) fn fig9(dir: &Path, opts: &ReproduceOptions) -> Result<FigureReport, FigureError> {
    // A given mesh is shown +Y up from behind and above (the fandisk's creases face that way);
    // the generated part is +Z up.
    let (clean, up, azimuth) = match &opts.fig9_mesh {
        Some(m) => (m.clone(), UpAxis::Y, 150.0),
        None => (
            shapes::cad_part(if opts.quick { 0.25 } else { 0.05 }),
            UpAxis::Z,
            30.0,
        ),
    };
    let noisy = shapes::add_normal_noise(&clean, opts.sigma, opts.seed);
    let (denoised, report) = proposed_flow("fig9", &noisy, opts.quick)?;
    let mcf = mean_curvature_motion(&noisy).map_err(|e| failed("fig9", e))?;
    let angle = |m: &Mesh| mean_normal_angle_deg(m, &clean);
    let e20 = |m: &Mesh| mesh_energy(m, Energy::Tagc);
    let cap_clean = format!("original ({})", opts.fig9_name);
    let cap_noisy = format!("noisy, σ = {}: {:.2}°", opts.sigma, angle(&noisy));
    let cap_mcf = format!("mean curvature motion: {:.2}°", angle(&mcf.0));
    let cap_flow = format!("proposed flow: {:.2}°", angle(&denoised));
    let mut ro = picture_options(opts.quick, 1400, 1100, 2);
    ro.up = up;
    ro.azimuth_deg = azimuth;
    ro.elevation_deg = 25.0;
    let panels = [
        Panel::new(&clean).with_caption(&cap_clean),
        Panel::new(&noisy).with_caption(&cap_noisy),
        Panel::new(&mcf.0).with_caption(&cap_mcf),
        Panel::new(&denoised).with_caption(&cap_flow),
    ];
    let img =
        render_panels(&panels, &ColorMapSpec::default(), &ro).map_err(|e| failed("fig9", e))?;
    let mut rep = save(
        "fig9",
        dir,
        &img,
        "Fig. 9: denoising a CAD part",
        format!(
            "Upper left: the original ({}, {} vertices). Upper right: with Gaussian noise along \
             the normals (σ = {} × mean edge length). Lower left: mean curvature motion, which \
             rounds the creases with the noise. Lower right: the proposed flow (E20, default \
             options), which keeps ridges and corners. Captions give the mean normal angle to \
             the original.",
            opts.fig9_name,
            clean.num_vertices(),
            opts.sigma
        ),
    )?;
    rep.numbers = vec![
        number("vertices", clean.num_vertices() as f64, ""),
        number("E20, original", e20(&clean), "rad"),
        number("E20, noisy", report.energy_initial, "rad"),
        number("E20, proposed flow", report.energy_final, "rad"),
        number("mean normal angle, noisy", angle(&noisy), "°"),
        number("mean normal angle, proposed flow", angle(&denoised), "°"),
        number("proposed flow, steps", report.steps_taken as f64, ""),
        number("proposed flow, time", report.seconds, "s"),
        number("E20, mean curvature motion", e20(&mcf.0), "rad"),
        number(
            "mean normal angle, mean curvature motion",
            angle(&mcf.0),
            "°",
        ),
        number("mean curvature motion, time", mcf.1, "s"),
    ];
    Ok(rep)
}

pub(super) fn fig10(dir: &Path, opts: &ReproduceOptions) -> Result<FigureReport, FigureError> {
    let n = if opts.quick { [6, 4, 3] } else { [30, 20, 12] };
    let clean = shapes::box_mesh(DVec3::new(1.5, 1.0, 0.6), n);
    let noisy = shapes::add_normal_noise(&clean, opts.sigma, opts.seed.wrapping_add(1));
    let start = Instant::now();
    let (denoised, report) = proposed_flow("fig10", &noisy, opts.quick)?;
    let secs = start.elapsed().as_secs_f64();
    let angle = |m: &Mesh| mean_normal_angle_deg(m, &clean);
    let cap_noisy = format!(
        "noisy: {:.2}°, E20 = {:.2}",
        angle(&noisy),
        report.energy_initial
    );
    let cap_flow = format!(
        "proposed flow: {:.2}°, E20 = {:.2}",
        angle(&denoised),
        report.energy_final
    );
    let mut ro = picture_options(opts.quick, 800, 1000, 1);
    ro.elevation_deg = 30.0;
    let panels = [
        Panel::new(&noisy).with_caption(&cap_noisy),
        Panel::new(&denoised).with_caption(&cap_flow),
    ];
    let img =
        render_panels(&panels, &ColorMapSpec::default(), &ro).map_err(|e| failed("fig10", e))?;
    let mut rep = save(
        "fig10",
        dir,
        &img,
        "Fig. 10: a box",
        format!(
            "Top: a box of {} vertices with Gaussian noise along the normals (σ = {} × mean edge \
             length). Bottom: after the proposed flow; faces are flat again and the edges and \
             corners sharp. Captions give the mean normal angle to the clean box and E20 (4π = \
             12.57 for the clean box).",
            clean.num_vertices(),
            opts.sigma
        ),
    )?;
    rep.numbers = vec![
        number("E20, clean", mesh_energy(&clean, Energy::Tagc), "rad"),
        number("E20, noisy", report.energy_initial, "rad"),
        number("E20, proposed flow", report.energy_final, "rad"),
        number("mean normal angle, noisy", angle(&noisy), "°"),
        number("mean normal angle, proposed flow", angle(&denoised), "°"),
        number("proposed flow, steps", report.steps_taken as f64, ""),
        number("proposed flow, time", secs, "s"),
    ];
    Ok(rep)
}
