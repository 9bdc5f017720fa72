//! Tests of the renderer and the plots: closed-form pictures (a cube seen along an axis is a
//! square of the size the camera fit predicts, a sphere's silhouette is a disc), depth order,
//! shared camera and layout of panels, determinism across thread counts, colour map end points,
//! PNG round trip and valid PNG/SVG plot files.

use crease::mesh::Mesh;
use crease::render::colormap::MISSING;
use crease::render::compose::layout;
use crease::render::{
    fig7_exact, fig7_plot, fig8_plot, render_mesh, render_panels, steps_plot, Camera, ColorMap,
    ColorMapSpec, Image, LinePlot, Panel, RenderError, RenderOptions, Rgb, Shading, UpAxis,
};
use glam::DVec3;

fn opts(w: u32, h: u32, az: f64, el: f64, ss: u32) -> RenderOptions {
    RenderOptions {
        width: w,
        height: h,
        azimuth_deg: az,
        elevation_deg: el,
        supersample: ss,
        ..Default::default()
    }
}

/// Pixels that differ from the background.
fn covered(img: &Image, bg: Rgb) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for y in 0..img.height() {
        for x in 0..img.width() {
            if img.get(x, y) != bg {
                out.push((x, y));
            }
        }
    }
    out
}

fn close(a: Rgb, b: Rgb, tol: i32) -> bool {
    (0..3).all(|k| (a.0[k] as i32 - b.0[k] as i32).abs() <= tol)
}

#[test]
fn cube_seen_along_an_axis_is_a_square_of_the_fitted_size() {
    // cube(1) is [-1, 1]³; seen along an axis its bounding box projects to a 2 × 2 square, which
    // the fit scales to (1 − 2·margin) of the viewport's smaller side, centred.
    let cube = crease::shapes::cube(1);
    let bg = Rgb::WHITE;
    for (az, el, up) in [
        (0.0, 0.0, UpAxis::Y),
        (90.0, 0.0, UpAxis::Y),
        (180.0, 0.0, UpAxis::Y),
        (0.0, 90.0, UpAxis::Y),
        (0.0, 0.0, UpAxis::Z),
        (-90.0, 0.0, UpAxis::Z),
    ] {
        for ss in [1, 3] {
            let o = RenderOptions {
                up,
                ..opts(300, 200, az, el, ss)
            };
            let img = render_mesh(&cube, None, &ColorMapSpec::default(), &o).unwrap();
            assert_eq!((img.width(), img.height()), (300, 200));
            // side = 0.9 · 200 = 180 px: x in [60, 240), y in [10, 190).
            let px = covered(&img, bg);
            let (mut x0, mut x1, mut y0, mut y1) = (u32::MAX, 0, u32::MAX, 0);
            for &(x, y) in &px {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
            assert_eq!(
                (x0, x1, y0, y1),
                (60, 239, 10, 189),
                "view {az},{el} {up:?} ss {ss}"
            );
            // Filled: every pixel of the square is covered (no pinholes along the diagonals).
            assert_eq!(px.len(), 180 * 180, "view {az},{el} {up:?} ss {ss}");
        }
    }
}

#[test]
fn sphere_silhouette_is_a_disc() {
    let sphere = crease::shapes::icosphere(4);
    let bg = Rgb::WHITE;
    let (lo, hi) = sphere.bounding_box().unwrap();
    for (az, el) in [(0.0, 0.0), (37.0, 23.0), (-120.0, -60.0)] {
        let o = opts(200, 200, az, el, 3);
        let img = render_mesh(&sphere, None, &ColorMapSpec::default(), &o).unwrap();
        // The silhouette's radius is the fitted scale times the sphere's radius (1); its centre
        // is the image centre when the view is along an axis (the box is symmetric).
        let cam = Camera::fit((lo, hi), az, el, UpAxis::Y, (200.0, 200.0), o.margin);
        let r = cam.scale;
        let c = cam.project(DVec3::ZERO);
        if az == 0.0 && el == 0.0 {
            let ext = (hi.x - lo.x).max(hi.y - lo.y);
            assert!((r - 0.9 * 200.0 / ext).abs() < 1e-9);
        }
        // A level-4 icosphere's silhouette lies between radius cos(edge angle) and 1.
        let inner = r * 0.995 - 1.0;
        let outer = r + 1.0;
        for y in 0..200 {
            for x in 0..200 {
                let d = ((x as f64 + 0.5 - c[0]).powi(2) + (y as f64 + 0.5 - c[1]).powi(2)).sqrt();
                let on = img.get(x, y) != bg;
                if d < inner {
                    assert!(on, "({x},{y}) at {d:.2} < {inner:.2} is background");
                }
                if d > outer {
                    assert!(!on, "({x},{y}) at {d:.2} > {outer:.2} is covered");
                }
            }
        }
    }
}

/// Two unit squares in the planes z = 0 (scalar 1) and z = 1 (scalar 0), overlapping in x ∈ [0.5, 1].
fn two_squares(front_first: bool) -> (Mesh, Vec<f64>) {
    let mut p = Vec::new();
    let mut f = Vec::new();
    let mut s = Vec::new();
    let order: [(f64, f64, f64); 2] = if front_first {
        [(0.5, 1.0, 0.0), (0.0, 0.0, 1.0)]
    } else {
        [(0.0, 0.0, 1.0), (0.5, 1.0, 0.0)]
    };
    for (x, z, value) in order {
        let b = p.len() as u32;
        p.extend([
            DVec3::new(x, 0.0, z),
            DVec3::new(x + 1.0, 0.0, z),
            DVec3::new(x + 1.0, 1.0, z),
            DVec3::new(x, 1.0, z),
        ]);
        f.extend([[b, b + 1, b + 2], [b, b + 2, b + 3]]);
        s.extend([value; 4]);
    }
    (Mesh::new(p, f).unwrap(), s)
}

#[test]
fn nearer_faces_hide_farther_ones_whatever_the_face_order() {
    let spec = ColorMapSpec {
        map: ColorMap::Viridis,
        range: Some([0.0, 1.0]),
        label: None,
    };
    let mut pictures = Vec::new();
    for front_first in [true, false] {
        let (mesh, s) = two_squares(front_first);
        // Looking along −Z: the square at z = 1 (x ∈ [0.5, 1.5]) is in front.
        let o = RenderOptions {
            shading: Shading::Flat,
            ..opts(300, 200, 0.0, 0.0, 1)
        };
        let img = render_mesh(&mesh, Some(&s), &spec, &o).unwrap();
        // Sample the overlap's middle (x = 1, y = 0.5), the back square alone (x = 0.25) and
        // the front alone (x = 1.4), in the viewport left of the colour bar.
        let vp = layout(1, true, false, &o).viewport;
        let (lo, hi) = mesh.bounding_box().unwrap();
        let cam = Camera::fit(
            (lo, hi),
            0.0,
            0.0,
            UpAxis::Y,
            (vp[0] as f64, vp[1] as f64),
            o.margin,
        );
        let at = |x: f64| {
            let q = cam.project(DVec3::new(x, 0.5, 0.5));
            img.get(q[0] as u32, q[1] as u32)
        };
        // Lit viridis colours: the front (value 0, purple) is dark and blue-dominant, the back
        // (value 1, yellow) is bright with little blue.
        let (overlap, back, front) = (at(1.0), at(0.25), at(1.4));
        assert_eq!(overlap, front, "front_first = {front_first}");
        assert_ne!(overlap, back);
        assert!(back.0[0] > back.0[2] && front.0[2] > front.0[1]);
        pictures.push(img);
    }
    assert_eq!(pictures[0], pictures[1]);
}

#[test]
fn panels_share_one_camera() {
    let a = crease::shapes::cube(2);
    let mut b = a.clone();
    b.transform(1.0, DVec3::new(4.0, 0.0, 0.0));
    let o = RenderOptions {
        shading: Shading::Flat,
        ..opts(400, 150, 0.0, 0.0, 2)
    };
    let img = render_panels(
        &[Panel::new(&a), Panel::new(&b)],
        &ColorMapSpec::default(),
        &o,
    )
    .unwrap();
    // Union box [-1, 5] × [-1, 1]: each 200 × 150 panel shows it at scale 0.9·200/6 = 30 px per
    // unit, so each cube is 60 px wide; the first at panel x ∈ [10, 70), the second at [130, 190).
    let cols = |x0: u32, x1: u32| -> Vec<u32> {
        let mut v: Vec<u32> = (x0..x1)
            .filter(|&x| (0..150).any(|y| img.get(x, y) != Rgb::WHITE))
            .collect();
        v.dedup();
        v
    };
    assert_eq!(cols(0, 200), (10..70).collect::<Vec<_>>());
    assert_eq!(cols(200, 400), (330..390).collect::<Vec<_>>());
    // The same mesh in both panels gives the same panel picture.
    let same = render_panels(
        &[Panel::new(&a), Panel::new(&a)],
        &ColorMapSpec::default(),
        &o,
    )
    .unwrap();
    for y in 0..150 {
        for x in 0..200 {
            assert_eq!(same.get(x, y), same.get(x + 200, y));
        }
    }
}

#[test]
fn captions_are_drawn_below_their_panels() {
    let a = crease::shapes::cube(1);
    let o = opts(300, 150, 30.0, 20.0, 1);
    let captioned = render_panels(
        &[Panel::new(&a).with_caption("left"), Panel::new(&a)],
        &ColorMapSpec::default(),
        &o,
    )
    .unwrap();
    // Below the viewports (the caption strip), dark text appears under the first panel only.
    let lay = layout(2, false, true, &o);
    let (vw, vh) = (lay.viewport[0], lay.viewport[1]);
    assert!(vh < 150 - crease::render::compose::text_size(&o) as u32);
    let ink_in = |x0: u32, x1: u32| {
        (vh..150)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| captioned.get(x, y).0.iter().all(|&v| v < 128))
            .count()
    };
    assert!(ink_in(0, vw) > 10);
    assert_eq!(ink_in(vw, 300), 0);
}

#[test]
fn wireframe_draws_the_edges_over_the_surface() {
    // cube(1) seen along −Z: the front face is one square split along a diagonal.
    let cube = crease::shapes::cube(1);
    let o = RenderOptions {
        shading: Shading::Flat,
        ..opts(200, 200, 0.0, 0.0, 3)
    };
    let plain = render_mesh(&cube, None, &ColorMapSpec::default(), &o).unwrap();
    let wired = render_mesh(
        &cube,
        None,
        &ColorMapSpec::default(),
        &RenderOptions {
            wireframe: true,
            wire_width: 2.0,
            ..o.clone()
        },
    )
    .unwrap();
    let face = plain.get(100, 100);
    // Without wireframe the face is uniformly lit (flat shading of one plane).
    for y in 12..188 {
        for x in 12..188 {
            assert_eq!(plain.get(x, y), face);
        }
    }
    // With it, the square's border and one diagonal are dark; elsewhere the face is unchanged.
    let dark = |c: Rgb| c.0.iter().all(|&v| v < face.0[0].saturating_sub(40));
    for t in 20..180 {
        assert!(
            dark(wired.get(t, 10)) || dark(wired.get(t, 11)),
            "top edge at x = {t}"
        );
        let on_diag = dark(wired.get(t, t)) || dark(wired.get(t, 199 - t));
        assert!(on_diag, "diagonal at {t}");
    }
    assert_eq!(wired.get(60, 100), face);
    // The hidden back face's edges are not drawn: the wire pixels form only the front's.
    let changed = (0..200u32)
        .flat_map(|y| (0..200u32).map(move |x| (x, y)))
        .filter(|&(x, y)| wired.get(x, y) != plain.get(x, y))
        .count();
    // Border: the inner half of a 2-pixel line, one row of 180 per side (720 pixels). Diagonal:
    // 180·√2 ≈ 255 long, 2 wide, touching about 3 pixels per row once anti-aliased (≈ 760). A
    // second diagonal (from the hidden back face) would add as many again.
    assert!(changed > 1200 && changed < 2000, "{changed}");
}

#[test]
fn same_input_same_bytes_for_any_thread_count() {
    let clean = crease::shapes::cad_part(0.12);
    let noisy = crease::shapes::add_normal_noise(&clean, 0.2 * clean.mean_edge_length(), 7);
    let s: Vec<f64> = noisy.positions().iter().map(|p| p.x - 0.3 * p.z).collect();
    let render = || {
        let o = RenderOptions {
            wireframe: true,
            ..opts(240, 120, 30.0, 25.0, 2)
        };
        let img = render_panels(
            &[
                Panel::new(&clean).with_caption("clean"),
                Panel::new(&noisy).with_scalars(&s).with_caption("noisy"),
            ],
            &ColorMapSpec::default(),
            &o,
        )
        .unwrap();
        img.encode_png().unwrap()
    };
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let one = pool(1).install(render);
    let two = pool(2).install(render);
    let three = pool(3).install(render);
    assert_eq!(one, two);
    assert_eq!(one, three);
    assert_eq!(one, render());
}

#[test]
fn colour_map_end_points_and_ranges() {
    // d3-scale-chromatic's published end colours.
    assert_eq!(ColorMap::Viridis.eval(0.0), Rgb([0x44, 0x01, 0x54]));
    assert_eq!(ColorMap::Viridis.eval(1.0), Rgb([0xfd, 0xe7, 0x25]));
    assert!(close(
        ColorMap::Diverging.eval(0.0),
        Rgb([0x05, 0x30, 0x61]),
        1
    ));
    assert!(close(
        ColorMap::Diverging.eval(1.0),
        Rgb([0x67, 0x00, 0x1f]),
        1
    ));
    // The middle is the B-spline value at the central knot of RdBu's 11 colours,
    // (#fddbc7 + 4·#f7f7f7 + #d1e5f0) / 6 ≈ (241.7, 239.3, 237.8): near-white, near-grey.
    assert!(close(
        ColorMap::Diverging.eval(0.5),
        Rgb([242, 239, 238]),
        1
    ));
    // Out of range is clamped.
    assert_eq!(ColorMap::Viridis.eval(-3.0), ColorMap::Viridis.eval(0.0));
    assert_eq!(ColorMap::Viridis.eval(7.0), ColorMap::Viridis.eval(1.0));

    let auto = ColorMapSpec::default();
    let pos = auto.resolve(&[0.5, 2.0, f64::NAN, 1.0]);
    assert_eq!((pos.map, pos.lo, pos.hi), (ColorMap::Viridis, 0.5, 2.0));
    assert_eq!(pos.colour(2.0), Rgb([0xfd, 0xe7, 0x25]));
    assert_eq!(pos.colour(f64::NAN), MISSING);
    let signed = auto.resolve(&[-0.5, 2.0]);
    assert_eq!(
        (signed.map, signed.lo, signed.hi),
        (ColorMap::Diverging, -2.0, 2.0)
    );
    assert_eq!(signed.colour(0.0), ColorMap::Diverging.eval(0.5));
    assert!(
        signed.colour(1.0).0[0] > signed.colour(1.0).0[2],
        "positive is red"
    );
    assert!(
        signed.colour(-1.0).0[0] < signed.colour(-1.0).0[2],
        "negative is blue"
    );
    let fixed = ColorMapSpec {
        range: Some([0.0, 10.0]),
        ..Default::default()
    }
    .resolve(&[3.0]);
    assert_eq!((fixed.lo, fixed.hi), (0.0, 10.0));
    assert!((fixed.position(2.5) - 0.25).abs() < 1e-15);
}

#[test]
fn colour_bar_shows_the_map_beside_the_mesh() {
    let sphere = crease::shapes::icosphere(2);
    let s: Vec<f64> = sphere.positions().iter().map(|p| p.y + 1.0).collect();
    let o = opts(400, 300, 0.0, 0.0, 1);
    let img = render_mesh(&sphere, Some(&s), &ColorMapSpec::default(), &o).unwrap();
    // The bar's rectangle holds both end colours of viridis.
    let lay = layout(1, true, false, &o);
    let [bx, by, bw, bh] = lay.bar.unwrap();
    let (bx, by, bw, bh) = (bx as u32, by as u32, bw as u32, bh as u32);
    assert_eq!(lay.viewport[0], bx);
    let strip: Vec<Rgb> = (by..by + bh)
        .flat_map(|y| (bx..bx + bw).map(move |x| (x, y)))
        .map(|(x, y)| img.get(x, y))
        .collect();
    let top = ColorMap::Viridis.eval(1.0);
    let bottom = ColorMap::Viridis.eval(0.0);
    assert!(strip.iter().any(|c| close(*c, top, 3)));
    assert!(strip.iter().any(|c| close(*c, bottom, 3)));
    // The mesh stays in its viewport, left of the bar.
    for y in 0..300 {
        for x in bx - 5..bx {
            assert_eq!(img.get(x, y), Rgb::WHITE);
        }
    }
}

#[test]
fn bad_input_is_an_error() {
    let cube = crease::shapes::cube(1);
    let few = vec![0.0; 3];
    let e = render_mesh(
        &cube,
        Some(&few),
        &ColorMapSpec::default(),
        &opts(50, 50, 0.0, 0.0, 1),
    );
    assert!(matches!(
        e,
        Err(RenderError::ScalarCount {
            expected: 8,
            got: 3,
            ..
        })
    ));
    for o in [
        opts(0, 50, 0.0, 0.0, 1),
        opts(50, 50, 0.0, 0.0, 0),
        opts(50, 50, 0.0, 0.0, 9),
        opts(20_000, 20_000, 0.0, 0.0, 1),
    ] {
        assert!(matches!(
            render_mesh(&cube, None, &ColorMapSpec::default(), &o),
            Err(RenderError::BadOptions(_))
        ));
    }
    assert!(render_panels(&[], &ColorMapSpec::default(), &RenderOptions::default()).is_err());
    // An empty mesh renders as background.
    let empty = Mesh::new(Vec::new(), Vec::new()).unwrap();
    let img = render_mesh(
        &empty,
        None,
        &ColorMapSpec::default(),
        &opts(20, 10, 0.0, 0.0, 2),
    )
    .unwrap();
    assert_eq!(img, Image::new(20, 10, Rgb::WHITE));
    // Writing into a missing folder fails with the path in the message, leaving nothing behind.
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("missing").join("x.png");
    let err = img.save_png(&bad).unwrap_err();
    assert!(err.to_string().contains("missing"));
}

#[test]
fn png_output_decodes_to_the_same_pixels() {
    let cube = crease::shapes::cube(2);
    let s: Vec<f64> = cube.positions().iter().map(|p| p.z).collect();
    let img = render_mesh(
        &cube,
        Some(&s),
        &ColorMapSpec {
            label: Some("z".into()),
            ..Default::default()
        },
        &opts(160, 120, 30.0, 20.0, 2),
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cube.png");
    img.save_png(&path).unwrap();
    let back = Image::decode_png(&std::fs::read(&path).unwrap()).unwrap();
    assert_eq!(back, img);
    // Only the picture is left in the folder (the temporary file was renamed).
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1);
}

#[test]
fn image_downsample_is_a_box_mean() {
    let mut img = Image::new(4, 2, Rgb::BLACK);
    img.set(0, 0, Rgb([255, 255, 255]));
    img.set(1, 1, Rgb([255, 0, 3]));
    img.set(2, 0, Rgb([100, 100, 100]));
    let small = img.downsample(2);
    assert_eq!((small.width(), small.height()), (2, 1));
    // (255 + 255) / 4 = 127.5 → 128; (255 + 0) / 4 = 63.75 → 64; 3 / 4 → 1; 100 / 4 = 25.
    assert_eq!(small.get(0, 0), Rgb([128, 64, 65]));
    assert_eq!(small.get(1, 0), Rgb([25, 25, 25]));
}

#[test]
fn plots_write_valid_png_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let computed: Vec<(f64, f64)> = (0..=8)
        .map(|i| {
            let h = 0.25 * i as f64;
            (h, 0.99 * fig7_exact(h))
        })
        .collect();
    let amp: Vec<f64> = (0..7).map(|i| -0.3 + 0.1 * i as f64).collect();
    let kp: Vec<(f64, f64)> = amp.iter().map(|&a| (a, a.max(0.0))).collect();
    let km: Vec<(f64, f64)> = amp.iter().map(|&a| (a, (-a).max(0.0))).collect();
    let ka: Vec<(f64, f64)> = amp.iter().map(|&a| (a, a.abs())).collect();
    let energy = [40.0, 25.0, 18.0, 14.0, 12.9, 12.6];
    let plots = [
        fig7_plot(&computed),
        fig8_plot(&kp, &km, &ka),
        steps_plot("Energy", "E20", &[("flow", &energy)], true),
        steps_plot(
            "Normal angle",
            "degrees",
            &[("a", &energy), ("b", &[1.0, 2.0])],
            false,
        ),
        LinePlot::new("empty"),
    ];
    for (i, plot) in plots.iter().enumerate() {
        let plot = plot.clone().size(400, 250);
        let png = dir.path().join(format!("p{i}.png"));
        let svg = dir.path().join(format!("p{i}.SVG"));
        plot.save(&png).unwrap();
        plot.save(&svg).unwrap();
        let img = Image::decode_png(&std::fs::read(&png).unwrap()).unwrap();
        assert_eq!((img.width(), img.height()), (400, 250));
        // Text (title, ticks) is drawn: dark pixels exist.
        let dark = (0..250)
            .flat_map(|y| (0..400).map(move |x| (x, y)))
            .filter(|&(x, y)| img.get(x, y).0.iter().all(|&v| v < 80))
            .count();
        assert!(dark > 200, "plot {i}: {dark} dark pixels");
        // The first series' colour appears when there is a series.
        let blue = (0..250)
            .flat_map(|y| (0..400).map(move |x| (x, y)))
            .filter(|&(x, y)| close(img.get(x, y), Rgb([31, 119, 180]), 30))
            .count();
        assert_eq!(
            blue > 20,
            !plot.series.is_empty(),
            "plot {i}: {blue} blue pixels"
        );
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.trim_start().starts_with("<svg") && text.trim_end().ends_with("</svg>"));
        assert!(text.contains(&plot.title));
        for s in &plot.series {
            assert!(text.contains(&s.name), "plot {i}: legend {}", s.name);
        }
    }
    // The exact curve of Fig. 7.
    assert_eq!(fig7_exact(0.0), 0.0);
    let tau = std::f64::consts::TAU;
    assert!((fig7_exact(1.0) - tau * (1.0 - 0.5f64.sqrt())).abs() < 1e-15);
    assert!((fig7_exact(1e6) - tau).abs() < 1e-5);
}

#[test]
fn embedded_font_covers_the_labels() {
    for c in "κπ⁺⁻√²|σλ−0123456789.eE".chars() {
        assert!(crease::render::text::has_glyph(c), "{c}");
    }
    let w1 = crease::render::text::text_width("k", 20.0);
    let w3 = crease::render::text::text_width("kkk", 20.0);
    assert!(w1 > 5.0 && (w3 - 3.0 * w1).abs() < 1e-3);
}

/// Columns and rows of `img` within `[x0, x1)` that hold a pixel other than white.
fn extent(img: &Image, x0: u32, x1: u32) -> (u32, u32) {
    let cols = (x0..x1)
        .filter(|&x| (0..img.height()).any(|y| img.get(x, y) != Rgb::WHITE))
        .count() as u32;
    let rows = (0..img.height())
        .filter(|&y| (x0..x1).any(|x| img.get(x, y) != Rgb::WHITE))
        .count() as u32;
    (cols, rows)
}

#[test]
fn meshes_of_very_different_sizes_are_framed_each_on_its_own() {
    use crease::render::Framing;
    let small = crease::shapes::cube(2);
    let mut large = small.clone();
    large.transform(10.0, DVec3::ZERO);
    let panels = [Panel::new(&small), Panel::new(&large)];
    let base = RenderOptions {
        shading: Shading::Flat,
        ..opts(400, 200, 30.0, 20.0, 1)
    };
    let auto = render_panels(&panels, &ColorMapSpec::default(), &base).unwrap();
    // Each framed on its own: the same picture in both panels.
    assert_eq!(extent(&auto, 0, 200), extent(&auto, 200, 400));
    let (w, h) = extent(&auto, 0, 200);
    assert!(w > 100 && h > 100, "{w}x{h}");
    // A shared camera on request: the small cube is a tenth of the large one.
    let shared = render_panels(
        &panels,
        &ColorMapSpec::default(),
        &RenderOptions {
            framing: Framing::Shared,
            ..base.clone()
        },
    )
    .unwrap();
    let (ws, _) = extent(&shared, 0, 200);
    let (wl, _) = extent(&shared, 200, 400);
    assert!(ws * 5 < wl, "{ws} vs {wl}");
    // Sizes within 2× keep the shared camera.
    let mut near = small.clone();
    near.transform(1.5, DVec3::ZERO);
    let pair = [Panel::new(&small), Panel::new(&near)];
    let a = render_panels(&pair, &ColorMapSpec::default(), &base).unwrap();
    assert!(extent(&a, 0, 200).0 < extent(&a, 200, 400).0);
}

#[test]
fn colour_bar_fits_any_picture_size() {
    let mesh = crease::shapes::icosphere(2);
    let scalars: Vec<f64> = (0..mesh.num_vertices()).map(|i| i as f64).collect();
    for (w, h) in [(900, 400), (300, 120), (200, 60), (800, 600)] {
        let spec = ColorMapSpec {
            label: Some("normal angle to the reference (°)".into()),
            ..Default::default()
        };
        let img = render_panels(
            &[Panel::new(&mesh).with_scalars(&scalars)],
            &spec,
            &opts(w, h, 30.0, 20.0, 1),
        )
        .unwrap();
        // Nothing is drawn into the last two columns or the top and bottom rows: the title and
        // the labels fit inside the picture.
        for y in 0..h {
            for x in [w - 1, w - 2] {
                assert_eq!(img.get(x, y), Rgb::WHITE, "{w}x{h}: ink at ({x}, {y})");
            }
        }
        for x in 0..w {
            assert_eq!(
                img.get(x, h - 1),
                Rgb::WHITE,
                "{w}x{h}: ink at ({x}, {})",
                h - 1
            );
        }
        // The title is drawn: ink in the bar's top rows.
        let lay = layout(1, true, false, &opts(w, h, 30.0, 20.0, 1));
        let bar = lay.bar.unwrap();
        let inked = (bar[0] as u32..w)
            .any(|x| (0..(bar[1] as u32 + 6)).any(|y| img.get(x, y) != Rgb::WHITE));
        assert!(inked, "{w}x{h}: no title");
    }
}

#[test]
fn round_off_below_zero_keeps_the_sequential_map() {
    let spec = ColorMapSpec::default();
    let r = spec.resolve(&[-1e-17, 0.5, 2.0]);
    assert_eq!(r.map, ColorMap::Viridis);
    assert_eq!(r.hi, 2.0);
    let r = spec.resolve(&[-0.1, 0.5, 2.0]);
    assert_eq!(r.map, ColorMap::Diverging);
    assert_eq!((r.lo, r.hi), (-2.0, 2.0));
}
