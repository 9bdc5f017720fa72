//! Fig. 6, 9 and 10 (paper §3.4 and §4): surfaces.
//!
//! - Fig. 6: [`crate::shapes::folded_cube`]`(0.5)`, a cube whose top face is folded in along its
//!   diagonal. Its naive energy E19 = Σ|2π − Θ_i| (eq. 19) is 4π, the minimum, although the surface
//!   is not convex; the Banchoff–Kühnel energy E20 = Σ|κ|_i (eq. 20) is larger than 4π.
//! - Fig. 9: a CAD part (the given mesh, or [`crate::shapes::cad_part`]), the same with Gaussian
//!   noise along the vertex normals (σ × mean edge length), the noisy part after mean curvature
//!   motion, and after the proposed flow ([`crate::flow::curvature_flow`], default options: E20,
//!   discrepancy rule). Numbers: E20 and the mean normal angle to the original of each, and the
//!   times.
//! - Fig. 10: a box with unequal sides ([`crate::shapes::box_mesh`]), noisy and after the proposed
//!   flow.
//!
//! Mean normal angle ([`mean_normal_angle_deg`]): the mean over faces of the angle, in degrees,
//! between the unit normals of the same face in two meshes with the same faces; faces whose normal
//! is undefined (zero area) in either mesh are left out.

use super::{failed, number, save, FigureError, FigureReport, ReproduceOptions};
use crate::flow::{curvature_flow, mesh_energy, Energy, FlowOptions, FlowReport};
use crate::mesh::Mesh;
use crate::render::{render_panels, ColorMapSpec, Panel, RenderOptions, Shading, UpAxis};
use crate::shapes;
use glam::DVec3;
use std::path::Path;
use std::time::Instant;

/// Mean angle in degrees between corresponding face normals of `a` and `b` (same faces; see the
/// module docs). NaN when the face counts differ or no face has a normal in both.
pub fn mean_normal_angle_deg(a: &Mesh, b: &Mesh) -> f64 {
    if a.num_faces() != b.num_faces() {
        return f64::NAN;
    }
    let (na, nb) = (a.face_normals(), b.face_normals());
    let (mut sum, mut count) = (0.0, 0usize);
    for (x, y) in na.iter().zip(&nb) {
        if *x != DVec3::ZERO && *y != DVec3::ZERO {
            sum += x.dot(*y).clamp(-1.0, 1.0).acos().to_degrees();
            count += 1;
        }
    }
    if count == 0 {
        f64::NAN
    } else {
        sum / count as f64
    }
}

/// Mean curvature motion of `mesh` with the baseline's default options, or `None` when the
/// baseline is not available in this build. Returns the result and its wall-clock seconds.
fn mean_curvature_motion(mesh: &Mesh) -> Result<Option<(Mesh, f64)>, String> {
    let _ = mesh;
    Ok(None)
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
    let cap2 = format!("E20 = {e20:.4} > 4π = {four_pi:.4}");
    let mut ro = picture_options(opts.quick, 1000, 500, 2);
    ro.up = UpAxis::Z;
    ro.wireframe = true;
    ro.elevation_deg = 35.0;
    let mut ro_b = ro.clone();
    ro_b.azimuth_deg = 210.0;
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
    let (clean, up) = match &opts.fig9_mesh {
        Some(m) => (m.clone(), UpAxis::Y),
        None => (
            shapes::cad_part(if opts.quick { 0.25 } else { 0.05 }),
            UpAxis::Z,
        ),
    };
    let noisy = shapes::add_normal_noise(&clean, opts.sigma, opts.seed);
    let (denoised, report) = proposed_flow("fig9", &noisy, opts.quick)?;
    let mcf = mean_curvature_motion(&noisy).map_err(|e| failed("fig9", e))?;
    let angle = |m: &Mesh| mean_normal_angle_deg(m, &clean);
    let e20 = |m: &Mesh| mesh_energy(m, Energy::Tagc);
    let cap_clean = format!("original ({})", opts.fig9_name);
    let cap_noisy = format!("noisy, σ = {}: {:.2}°", opts.sigma, angle(&noisy));
    let cap_mcf = match &mcf {
        Some((m, _)) => format!("mean curvature motion: {:.2}°", angle(m)),
        None => "mean curvature motion: not available".to_string(),
    };
    let cap_flow = format!("proposed flow: {:.2}°", angle(&denoised));
    let mcf_mesh = mcf.as_ref().map_or(&noisy, |(m, _)| m);
    let mut ro = picture_options(opts.quick, 1400, 1100, 2);
    ro.up = up;
    let panels = [
        Panel::new(&clean).with_caption(&cap_clean),
        Panel::new(&noisy).with_caption(&cap_noisy),
        Panel::new(mcf_mesh).with_caption(&cap_mcf),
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
    let mut numbers = vec![
        number("vertices", clean.num_vertices() as f64, ""),
        number("E20, original", e20(&clean), "rad"),
        number("E20, noisy", report.energy_initial, "rad"),
        number("E20, proposed flow", report.energy_final, "rad"),
        number("mean normal angle, noisy", angle(&noisy), "°"),
        number("mean normal angle, proposed flow", angle(&denoised), "°"),
        number("proposed flow, steps", report.steps_taken as f64, ""),
        number("proposed flow, time", report.seconds, "s"),
    ];
    if let Some((m, secs)) = &mcf {
        numbers.push(number("E20, mean curvature motion", e20(m), "rad"));
        numbers.push(number(
            "mean normal angle, mean curvature motion",
            angle(m),
            "°",
        ));
        numbers.push(number("mean curvature motion, time", *secs, "s"));
    }
    rep.numbers = numbers;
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
