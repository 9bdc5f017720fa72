//! `reproduce` in quick mode: every figure is a valid PNG of the reported size, every image link of
//! report.html resolves, and the figures' numbers obey the paper's facts.

use crease::render::figures::{reproduce, ReproduceOptions, FIGURES};
use crease::render::Image;
use std::f64::consts::PI;

/// The values of every `<img src="...">` in `html`.
fn image_links(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(i) = rest.find("<img ") {
        rest = &rest[i..];
        let end = rest.find('>').expect("unterminated <img> tag");
        let tag = &rest[..end];
        let s = tag.find("src=\"").expect("<img> without src") + 5;
        let e = tag[s..].find('"').expect("unterminated src") + s;
        out.push(tag[s..e].to_string());
        rest = &rest[end..];
    }
    out
}

#[test]
fn quick_reproduce_writes_every_figure_and_a_consistent_report() {
    let dir = tempfile::tempdir().unwrap();
    let opts = ReproduceOptions {
        quick: true,
        ..Default::default()
    };
    let mut calls = Vec::new();
    let report = reproduce(dir.path(), &opts, &mut |done, total, next| {
        calls.push((done, total, next.to_string()))
    })
    .unwrap();

    // Progress: once before each figure, once at the end.
    assert_eq!(calls.len(), FIGURES.len() + 1);
    assert_eq!(calls.last().unwrap().0, FIGURES.len());

    // Every figure is a decodable PNG of the size reported.
    assert_eq!(report.figures.len(), FIGURES.len());
    for f in &report.figures {
        let bytes = std::fs::read(dir.path().join(&f.file)).unwrap();
        let img = Image::decode_png(&bytes).unwrap();
        assert_eq!((img.width(), img.height()), (f.width, f.height), "{}", f.id);
        assert!(
            img.width() >= 100 && img.height() >= 100,
            "{} too small",
            f.id
        );
        // Not a blank picture: more than one colour.
        let px = img.as_raw();
        assert!(px.chunks(3).any(|c| c != &px[..3]), "{} is blank", f.id);
    }

    // report.html links every figure, and every link resolves to a file in the folder.
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    let links = image_links(&html);
    assert_eq!(links.len(), FIGURES.len());
    for l in &links {
        assert!(
            !l.starts_with('/') && !l.contains(".."),
            "not relative: {l}"
        );
        assert!(dir.path().join(l).is_file(), "dangling link {l}");
    }
    for f in &report.figures {
        assert!(links.contains(&f.file), "{} not linked", f.file);
    }
    // report.json holds the same report (numbers to JSON's decimal round-off).
    let json = std::fs::read_to_string(dir.path().join("report.json")).unwrap();
    let back: crease::render::figures::ReproduceReport = serde_json::from_str(&json).unwrap();
    assert_eq!(back.files, report.files);
    for (a, b) in back.figures.iter().zip(&report.figures) {
        assert_eq!(
            (&a.id, &a.file, a.numbers.len()),
            (&b.id, &b.file, b.numbers.len())
        );
        for (x, y) in a.numbers.iter().zip(&b.numbers) {
            assert!(
                (x.value - y.value).abs() <= 1e-12 * y.value.abs(),
                "{}",
                x.name
            );
        }
    }
    // No temporary files left behind.
    for e in std::fs::read_dir(dir.path()).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.starts_with('.'), "leftover {name}");
    }

    let fig = |id: &str| report.figures.iter().find(|f| f.id == id).unwrap();
    // Fig. 6: E19 is the minimum 4π, E20 sees the fold.
    let f6 = fig("fig6");
    let e19 = f6.number("E19 (eq. 19)").unwrap();
    let e20 = f6.number("E20 (eq. 20)").unwrap();
    assert!((e19 - 4.0 * PI).abs() < 1e-9, "E19 = {e19}");
    assert!(e20 > 4.0 * PI + 1e-3, "E20 = {e20}");
    // Fig. 3: the polygon flow lowers eq. 12 below the noisy value.
    let f3 = fig("fig3");
    assert!(f3.number("E eq. 12, result").unwrap() < f3.number("E eq. 12, noisy").unwrap());
    // Fig. 1: the level set lowers its energy and keeps the area of the L (3) roughly.
    let f1 = fig("fig1");
    assert!(f1.number("energy, result").unwrap() < f1.number("energy, input").unwrap());
    assert!((f1.number("area, result").unwrap() - 3.0).abs() < 0.2);
    // Fig. 9 and 10: the proposed flow brings the normals closer to the clean surface and lowers
    // E20 towards the clean value.
    for id in ["fig9", "fig10"] {
        let f = fig(id);
        let noisy = f.number("mean normal angle, noisy").unwrap();
        let flow = f.number("mean normal angle, proposed flow").unwrap();
        assert!(flow < noisy, "{id}: {flow} vs {noisy}");
        assert!(f.number("E20, proposed flow").unwrap() < f.number("E20, noisy").unwrap());
    }
    // Fig. 8: the star type changes at c(1 − 1/√2) ≈ 0.146 (k⁻ appears) and at c = 0.5 (k⁺ vanishes).
    let f8 = fig("fig8");
    let a1 = f8.number("first amplitude with k⁻ > 0").unwrap();
    let a2 = f8.number("first amplitude with k⁺ = 0").unwrap();
    assert!(a1 > 0.146 && a1 < 0.146 + 0.051, "{a1}");
    assert!((0.5..0.55).contains(&a2), "{a2}");
}
