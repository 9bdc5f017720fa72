//! Attributes survive reading, moving the vertices and writing: per format, and through the
//! denoiser; what another format cannot hold is named in the writer's warnings.

use crease::flow::{curvature_flow, FlowOptions};
use crease::mesh::io::{
    read_mesh_from_bytes, write_mesh_to, Encoding, Format, LoadedMesh, WriteOptions,
};
use crease::mesh::Attributes;
use crease::{shapes, Mesh};
use glam::DVec3;

fn write(mesh: &Mesh, format: Format, options: &WriteOptions) -> (Vec<u8>, Vec<String>) {
    let mut out = Vec::new();
    let warnings = write_mesh_to(&mut out, mesh, format, options).unwrap();
    (out, warnings)
}

fn read(bytes: &[u8], format: Format) -> LoadedMesh {
    read_mesh_from_bytes(bytes, format, "t").unwrap()
}

/// Moves every vertex (an affine map, so that the result is a different, valid geometry).
fn moved(mesh: &Mesh) -> Mesh {
    let mut m = mesh.clone();
    let p: Vec<DVec3> = m
        .positions()
        .iter()
        .map(|p| DVec3::new(1.5 * p.x + 0.25, p.y - 0.5 * p.z, 2.0 * p.z))
        .collect();
    m.set_positions(p);
    m
}

/// A textured, coloured OBJ of a subdivided cube, generated here: every face corner has its own
/// `vt` (so every position has several: texture seams everywhere), per-vertex `vn`, a material
/// library, an object, two groups with their materials, smoothing groups, vertex colours and a
/// comment. Returns the text and the number of `vt` lines.
fn textured_obj(mesh: &Mesh) -> (String, usize) {
    let mut s = String::from("# made by a test\nmtllib cube.mtl\no cube\n");
    for (i, p) in mesh.positions().iter().enumerate() {
        let c = (i % 7) as f64 / 7.0;
        s += &format!("v {} {} {} {c} {} 0.5\n", p.x, p.y, p.z, 1.0 - c);
    }
    let n = mesh.num_faces();
    for f in 0..n {
        for k in 0..3 {
            s += &format!(
                "vt {} {}\n",
                (f as f64 + 0.1 * k as f64) / n as f64,
                k as f64 / 3.0
            );
        }
    }
    for nrm in mesh.vertex_normals() {
        s += &format!("vn {} {} {}\n", nrm.x, nrm.y, nrm.z);
    }
    for (f, face) in mesh.faces().iter().enumerate() {
        if f == 0 {
            s += "g first\nusemtl red\ns 1\n";
        }
        if f == n / 2 {
            s += "g second\nusemtl blue\ns off\n";
        }
        s += "f";
        for (k, &v) in face.iter().enumerate() {
            s += &format!(" {}/{}/{}", v + 1, 3 * f + k + 1, v + 1);
        }
        s += "\n";
    }
    (s, 3 * n)
}

fn obj(m: &Mesh) -> &crease::mesh::ObjAttributes {
    match m.attributes() {
        Some(Attributes::Obj(a)) => a,
        other => panic!("expected OBJ attributes, got {other:?}"),
    }
}

/// Lines of an OBJ text other than `v` and `vn` (which carry the geometry).
fn non_geometry_lines(text: &[u8]) -> Vec<String> {
    String::from_utf8_lossy(text)
        .lines()
        .filter(|l| !l.starts_with("v ") && !l.starts_with("vn "))
        .map(str::to_string)
        .collect()
}

/// The extra values of the `v` lines of an OBJ text.
fn vertex_tails(text: &[u8]) -> Vec<String> {
    String::from_utf8_lossy(text)
        .lines()
        .filter(|l| l.starts_with("v "))
        .map(|l| l.split_whitespace().skip(4).collect::<Vec<_>>().join(" "))
        .collect()
}

#[test]
fn obj_round_trip_keeps_every_attribute() {
    let cube = shapes::cube(2);
    let (text, vt) = textured_obj(&cube);
    let a = read(text.as_bytes(), Format::Obj);
    assert_eq!(obj(&a.mesh).texture_coordinates(), vt);
    assert_eq!(obj(&a.mesh).normals(), cube.num_vertices());
    let changed = moved(&a.mesh);
    let (bytes, warnings) = write(&changed, Format::Obj, &WriteOptions::default());
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("normals were recomputed"),
        "{warnings:?}"
    );
    // Every line but v/vn is byte for byte the input's, in the same order.
    assert_eq!(
        non_geometry_lines(&bytes),
        non_geometry_lines(text.as_bytes())
    );
    assert_eq!(vertex_tails(&bytes), vertex_tails(text.as_bytes()));
    let b = read(&bytes, Format::Obj);
    let (oa, ob) = (obj(&a.mesh), obj(&b.mesh));
    assert_eq!(ob.kept_text(), oa.kept_text());
    assert_eq!(ob.normals(), oa.normals());
    for v in 0..a.mesh.num_vertices() {
        assert_eq!(ob.vertex_tail(v), oa.vertex_tail(v));
    }
    assert_eq!(b.mesh.positions(), changed.positions());
    assert_eq!(b.mesh.faces(), a.mesh.faces());
    // The normals follow the new geometry: each is the area-weighted normal of its vertex.
    let want = changed.vertex_normals();
    let got = String::from_utf8_lossy(&bytes)
        .lines()
        .filter(|l| l.starts_with("vn "))
        .map(|l| {
            let v: Vec<f64> = l
                .split_whitespace()
                .skip(1)
                .map(|t| t.parse().unwrap())
                .collect();
            DVec3::new(v[0], v[1], v[2])
        })
        .collect::<Vec<_>>();
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        assert!((*g - *w).length() < 1e-12, "{g} vs {w}");
    }
}

#[test]
fn textured_obj_keeps_its_texture_through_denoise() {
    let noisy = shapes::add_normal_noise(&shapes::cube(4), 0.2, 3);
    let (text, vt) = textured_obj(&noisy);
    let a = read(text.as_bytes(), Format::Obj);
    let opts = FlowOptions {
        max_steps: 3,
        ..FlowOptions::default()
    };
    let (out, _) = curvature_flow(&a.mesh, &opts, &mut |_| true).unwrap();
    let (bytes, _) = write(&out, Format::Obj, &WriteOptions::default());
    let b = read(&bytes, Format::Obj);
    assert_eq!(obj(&b.mesh).texture_coordinates(), vt);
    // Same f lines (the face-texture indices), vt lines, groups and materials.
    assert_eq!(
        non_geometry_lines(&bytes),
        non_geometry_lines(text.as_bytes())
    );
    assert_ne!(b.mesh.positions(), a.mesh.positions());
}

#[test]
fn plain_obj_carries_nothing_and_writes_as_before() {
    let cube = shapes::cube(2);
    let (bytes, warnings) = write(&cube, Format::Obj, &WriteOptions::default());
    assert!(warnings.is_empty());
    let a = read(&bytes, Format::Obj);
    assert!(a.mesh.attributes().is_none());
    let (again, _) = write(&a.mesh, Format::Obj, &WriteOptions::default());
    assert_eq!(again, bytes);
}

/// A PLY with every kind of extra data: float coordinates between other vertex properties,
/// normals, colours, a quality value, a per-vertex list, a quad and triangles with flags and a
/// float per face, an extra element with a list, comments.
fn rich_ply(encoding: Encoding) -> Vec<u8> {
    let fmt = match encoding {
        Encoding::Ascii => "ascii",
        Encoding::BinaryLittleEndian => "binary_little_endian",
        Encoding::BinaryBigEndian => "binary_big_endian",
    };
    let mut s = format!(
        "ply\nformat {fmt} 1.0\ncomment scanned by a test\nobj_info units mm\n\
         element vertex 5\nproperty uchar red\nproperty float x\nproperty float y\n\
         property float z\nproperty float nx\nproperty float ny\nproperty float nz\n\
         property uchar green\nproperty uchar blue\nproperty double quality\n\
         property list uchar short tags\n\
         element face 3\nproperty uchar flags\nproperty list uchar int vertex_indices\n\
         property float q\n\
         element material 2\nproperty int id\nproperty list uchar float shine\nend_header\n"
    )
    .into_bytes();
    let pts = [
        [0.0f32, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.5, 0.5, 1.0],
    ];
    let big = encoding == Encoding::BinaryBigEndian;
    macro_rules! put {
        ($x:expr) => {
            if encoding == Encoding::Ascii {
                s.extend_from_slice(format!("{} ", $x).as_bytes());
            } else if big {
                s.extend_from_slice(&$x.to_be_bytes());
            } else {
                s.extend_from_slice(&$x.to_le_bytes());
            }
        };
    }
    let nl = |s: &mut Vec<u8>| {
        if encoding == Encoding::Ascii {
            s.push(b'\n');
        }
    };
    for (i, p) in pts.iter().enumerate() {
        put!(10u8 * i as u8);
        for c in p {
            put!(*c);
        }
        for c in [0.0f32, 0.0, 1.0] {
            put!(c);
        }
        put!(200u8 - i as u8);
        put!(7u8);
        put!(0.25f64 * i as f64);
        put!(i as u8);
        for t in 0..i as i16 {
            put!(-t);
        }
        nl(&mut s);
    }
    for (flag, face, q) in [
        (1u8, &[0i32, 1, 2, 3][..], 0.5f32),
        (2, &[0, 1, 4][..], 1.5),
        (3, &[1, 2, 4][..], -2.0),
    ] {
        put!(flag);
        put!(face.len() as u8);
        for &v in face {
            put!(v);
        }
        put!(q);
        nl(&mut s);
    }
    for (id, shine) in [(4i32, &[0.5f32][..]), (-9, &[1.0, 2.0][..])] {
        put!(id);
        put!(shine.len() as u8);
        for &x in shine {
            put!(x);
        }
        nl(&mut s);
    }
    s
}

fn ply(m: &Mesh) -> &crease::mesh::PlyAttributes {
    match m.attributes() {
        Some(Attributes::Ply(a)) => a,
        other => panic!("expected PLY attributes, got {other:?}"),
    }
}

#[test]
fn ply_round_trip_keeps_every_property_and_element() {
    for input in [
        Encoding::Ascii,
        Encoding::BinaryLittleEndian,
        Encoding::BinaryBigEndian,
    ] {
        let a = read(&rich_ply(input), Format::Ply);
        assert_eq!(a.mesh.num_faces(), 4);
        let pa = ply(&a.mesh);
        assert_eq!(pa.properties().len(), 11 + 3 + 2);
        assert_eq!(
            pa.scalar("vertex", "green").unwrap(),
            vec![200.0, 199.0, 198.0, 197.0, 196.0]
        );
        let changed = moved(&a.mesh);
        for output in [
            Encoding::Ascii,
            Encoding::BinaryLittleEndian,
            Encoding::BinaryBigEndian,
        ] {
            let options = WriteOptions {
                ply: output,
                ..WriteOptions::default()
            };
            let (bytes, warnings) = write(&changed, Format::Ply, &options);
            assert_eq!(
                warnings,
                vec!["vertex normals were recomputed from the new geometry"]
            );
            let b = read(&bytes, Format::Ply);
            let pb = ply(&b.mesh);
            let what = format!("{input:?} -> {output:?}");
            assert_eq!(pb.properties(), pa.properties(), "{what}");
            assert_eq!(pb.comments(), pa.comments(), "{what}");
            for el in ["vertex", "face", "material"] {
                assert_eq!(pb.kept_values(el), pa.kept_values(el), "{what} {el}");
            }
            // Same faces, the quad still a quad (4 triangles from 3 polygons).
            assert_eq!(b.mesh.faces_as_read(), a.mesh.faces_as_read(), "{what}");
            assert_eq!(b.report.polygons_triangulated, 1);
            // Coordinates keep their type: float.
            for (p, q) in b.mesh.positions().iter().zip(changed.positions()) {
                let f = DVec3::new(q.x as f32 as f64, q.y as f32 as f64, q.z as f32 as f64);
                assert_eq!(*p, f, "{what}");
            }
            // Normals recomputed.
            let nx = String::from_utf8_lossy(&bytes).contains("property float nx");
            assert!(nx);
        }
    }
}

#[test]
fn off_round_trip_keeps_colours_and_polygons() {
    let text = "COFF\n5 3 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255 255\n\
                0 1 0 9 9 9 255\n0.5 0.5 1 1 2 3 4\n4 0 1 2 3 10 20 30\n3 0 1 4 1 1 1\n\
                3 1 2 4 0.5 0.5 0.5\n";
    let a = read(text.as_bytes(), Format::Off);
    let changed = moved(&a.mesh);
    let (bytes, warnings) = write(&changed, Format::Off, &WriteOptions::default());
    assert!(warnings.is_empty(), "{warnings:?}");
    let lines_in: Vec<&str> = text.lines().collect();
    let out = String::from_utf8(bytes.clone()).unwrap();
    let lines_out: Vec<&str> = out.lines().collect();
    assert_eq!(lines_out.len(), lines_in.len());
    assert_eq!(lines_out[0], "COFF");
    // Face lines identical; vertex lines keep their colours.
    assert_eq!(lines_out[7..], lines_in[7..]);
    for (o, i) in lines_out[2..7].iter().zip(&lines_in[2..7]) {
        let tail = |s: &str| s.split_whitespace().skip(3).collect::<Vec<_>>().join(" ");
        assert_eq!(tail(o), tail(i));
    }
    let b = read(&bytes, Format::Off);
    assert_eq!(b.mesh.positions(), changed.positions());
    assert_eq!(b.mesh.attributes(), a.mesh.attributes());
}

/// A binary STL of the tetrahedron: an 80-byte header of `fill`, zero normals and `attribute(i)`
/// as triangle `i`'s 16-bit attribute.
fn tetrahedron_stl(fill: u8, attribute: impl Fn(usize) -> u16) -> Vec<u8> {
    let tet = shapes::tetrahedron();
    let mut b = vec![fill; 80];
    b.extend_from_slice(&(tet.num_faces() as u32).to_le_bytes());
    for (i, f) in tet.faces().iter().enumerate() {
        b.extend_from_slice(&[0u8; 12]);
        for &v in f {
            for c in tet.positions()[v as usize].to_array() {
                b.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        b.extend_from_slice(&attribute(i).to_le_bytes());
    }
    b
}

#[test]
fn stl_round_trip_keeps_triangle_attributes() {
    let b = tetrahedron_stl(b'C', |i| 0x8000u16 | (i as u16 * 31));
    let a = read(&b, Format::Stl);
    let Some(Attributes::Stl(sa)) = a.mesh.attributes() else {
        panic!("no STL attributes");
    };
    assert_eq!(sa.triangle_attributes(), &[0x8000, 0x801f, 0x803e, 0x805d]);
    let changed = moved(&a.mesh);
    let (bytes, warnings) = write(&changed, Format::Stl, &WriteOptions::default());
    assert!(warnings.is_empty());
    assert_eq!(&bytes[..80], &b[..80]);
    let c = read(&bytes, Format::Stl);
    assert_eq!(c.mesh.attributes(), a.mesh.attributes());
    // Ascii STL cannot hold them, and says so.
    let ascii = WriteOptions {
        stl: Encoding::Ascii,
        ..WriteOptions::default()
    };
    let (_, warnings) = write(&changed, Format::Stl, &ascii);
    assert!(warnings[0].contains("attribute"), "{warnings:?}");
}

#[test]
fn other_formats_keep_colours_and_name_what_they_drop() {
    let (text, _) = textured_obj(&shapes::cube(1));
    let a = read(text.as_bytes(), Format::Obj);
    let colours = a
        .mesh
        .attributes()
        .unwrap()
        .vertex_colours(a.mesh.num_vertices())
        .unwrap();
    for format in [Format::Ply, Format::Off] {
        let (bytes, warnings) = write(&a.mesh, format, &WriteOptions::default());
        assert_eq!(warnings.len(), 2, "{warnings:?}");
        assert!(
            warnings[0].contains("normals were recomputed"),
            "{warnings:?}"
        );
        for needle in [
            "texture coordinates",
            "material",
            "group",
            "vertex colours and normals kept",
        ] {
            assert!(warnings[1].contains(needle), "{needle}: {}", warnings[1]);
        }
        assert!(!warnings[1].contains("(vn)"), "{}", warnings[1]);
        let b = read(&bytes, format);
        let got = b
            .mesh
            .attributes()
            .unwrap()
            .vertex_colours(b.mesh.num_vertices())
            .unwrap();
        for (g, w) in got.iter().zip(&colours) {
            for k in 0..3 {
                assert!((g[k] - w[k]).abs() <= 0.5 / 255.0 + 1e-6, "{g:?} {w:?}");
            }
        }
        assert_eq!(b.mesh.faces(), a.mesh.faces());
    }
    let (_, warnings) = write(&a.mesh, Format::Stl, &WriteOptions::default());
    assert!(warnings[0].contains("vertex colours") && !warnings[0].contains("kept"));
    assert!(warnings[0].contains("normals (vn)"), "{}", warnings[0]);
    // And from PLY to OBJ: colours kept as `v x y z r g b`.
    let p = read(&rich_ply(Encoding::Ascii), Format::Ply);
    let (bytes, warnings) = write(&p.mesh, Format::Obj, &WriteOptions::default());
    assert!(
        warnings[1].contains("the 'material' element")
            && warnings[1].contains("vertex properties quality tags")
            && !warnings[1].contains("red")
            && !warnings[1].contains("nx"),
        "{warnings:?}"
    );
    let o = read(&bytes, Format::Obj);
    let c = o.mesh.attributes().unwrap().vertex_colours(5).unwrap();
    assert!((c[1][1] - 199.0 / 255.0).abs() < 1e-6, "{:?}", c[1]);
}

/// The unit normals written on the vertex lines of an ascii file: `vn` lines for OBJ, the three
/// values after `x y z` for OFF (`N` keyword) and PLY (`nx ny nz` right after `x y z`).
fn written_normals(bytes: &[u8], format: Format, num_vertices: usize) -> Vec<DVec3> {
    let text = std::str::from_utf8(bytes).unwrap();
    let nums = |l: &str, skip: usize| -> DVec3 {
        let v: Vec<f64> = l
            .split_whitespace()
            .skip(skip)
            .take(3)
            .map(|t| t.parse().unwrap())
            .collect();
        DVec3::new(v[0], v[1], v[2])
    };
    match format {
        Format::Obj => text
            .lines()
            .filter(|l| l.starts_with("vn "))
            .map(|l| nums(l, 1))
            .collect(),
        Format::Off => text
            .lines()
            .skip(2)
            .take(num_vertices)
            .map(|l| nums(l, 3))
            .collect(),
        _ => {
            let body = text.split("end_header\n").nth(1).unwrap();
            body.lines()
                .take(num_vertices)
                .map(|l| nums(l, 3))
                .collect()
        }
    }
}

#[test]
fn other_formats_carry_vertex_normals_recomputed_from_the_new_geometry() {
    // An OBJ with `vn` (those of the unmoved cube) and colours, then moved: the normals written
    // into OFF and PLY are the moved mesh's, not the file's, and read back as vertex normals.
    let cube = shapes::cube(2);
    let (text, _) = textured_obj(&cube);
    let a = read(text.as_bytes(), Format::Obj);
    let m = moved(&a.mesh);
    let want = m.vertex_normals();
    let n = m.num_vertices();
    let ascii = WriteOptions {
        ply: Encoding::Ascii,
        ..WriteOptions::default()
    };
    let stale = cube.vertex_normals();
    for format in [Format::Ply, Format::Off] {
        let (bytes, _) = write(&m, format, &ascii);
        let got = written_normals(&bytes, format, n);
        assert_eq!(got.len(), n);
        let mut differs = false;
        for ((g, w), s) in got.iter().zip(&want).zip(&stale) {
            assert!((*g - *w).length() < 1e-6, "{format:?}: {g} against {w}");
            differs |= (*w - *s).length() > 1e-3;
        }
        assert!(
            differs,
            "the moved normals are the stale ones: the test proves nothing"
        );
        let b = read(&bytes, format);
        let attrs = b.mesh.attributes().unwrap();
        assert!(attrs.has_vertex_normals(), "{format:?}");
        assert!(attrs.vertex_colours(n).is_some(), "{format:?}");
        if format == Format::Off {
            assert!(bytes.starts_with(b"CNOFF\n"));
        }
        // And on to OBJ: one `vn` per vertex, faces `f a//a b//b c//c`, read back as normals.
        let (obj_bytes, warnings) = write(&b.mesh, Format::Obj, &ascii);
        assert!(
            warnings
                .iter()
                .any(|w| w.contains("normals were recomputed")),
            "{warnings:?}"
        );
        let o = read(&obj_bytes, Format::Obj);
        assert_eq!(o.mesh.faces(), m.faces());
        let Some(Attributes::Obj(oa)) = o.mesh.attributes() else {
            panic!("no OBJ attributes");
        };
        assert_eq!(oa.normals(), n);
        let got = written_normals(&obj_bytes, Format::Obj, n);
        for (g, w) in got.iter().zip(&want) {
            assert!(
                (*g - *w).length() < 1e-6,
                "OBJ from {format:?}: {g} against {w}"
            );
        }
        let f0 = m.faces()[0];
        let line = format!(
            "f {0}//{0} {1}//{1} {2}//{2}\n",
            f0[0] + 1,
            f0[1] + 1,
            f0[2] + 1
        );
        assert!(std::str::from_utf8(&obj_bytes).unwrap().contains(&line));
    }
    // A file without normals gets none.
    let plain = read(
        b"v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n",
        Format::Obj,
    );
    let (bytes, warnings) = write(&plain.mesh, Format::Off, &ascii);
    assert!(bytes.starts_with(b"COFF\n"), "{warnings:?}");
    assert!(warnings.is_empty(), "{warnings:?}");
}

#[test]
fn per_vertex_texture_coordinates_carry_over_between_formats() {
    // A PLY with `texture_u texture_v` and colours: into OFF (`STCOFF`), from there into PLY and
    // into OBJ (`vt` per vertex, faces `f a/a b/b c/c`); the coordinates and colours survive.
    let n = 5;
    let mut text = format!(
        "ply\nformat ascii 1.0\nelement vertex {n}\nproperty float x\nproperty float y\n\
         property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n\
         property float texture_u\nproperty float texture_v\nelement face 4\n\
         property list uchar int vertex_indices\nend_header\n"
    );
    let uv: Vec<[f64; 2]> = (0..n)
        .map(|i| [0.125 * i as f64, 1.0 - 0.25 * i as f64])
        .collect();
    let pts = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1]];
    for (i, p) in pts.iter().enumerate() {
        text += &format!(
            "{} {} {} {} 7 200 {} {}\n",
            p[0],
            p[1],
            p[2],
            40 * i,
            uv[i][0],
            uv[i][1]
        );
    }
    text += "3 0 1 2\n3 0 2 3\n3 0 1 4\n3 1 2 4\n";
    let a = read(text.as_bytes(), Format::Ply);
    let attrs = a.mesh.attributes().unwrap();
    assert_eq!(attrs.vertex_texcoords(n).as_deref(), Some(&uv[..]));
    let colours = attrs.vertex_colours(n).unwrap();
    let ascii = WriteOptions {
        ply: Encoding::Ascii,
        ..WriteOptions::default()
    };
    let (off, warnings) = write(&a.mesh, Format::Off, &ascii);
    assert!(off.starts_with(b"STCOFF\n"), "{warnings:?}");
    assert!(warnings.is_empty(), "{warnings:?}");
    let o = read(&off, Format::Off);
    let oa = o.mesh.attributes().unwrap();
    assert_eq!(oa.vertex_texcoords(n).as_deref(), Some(&uv[..]));
    assert_eq!(oa.vertex_colours(n).unwrap(), colours);
    for (format, binary) in [(Format::Ply, WriteOptions::default()), (Format::Obj, ascii)] {
        let (bytes, warnings) = write(&o.mesh, format, &binary);
        assert!(warnings.is_empty(), "{format:?}: {warnings:?}");
        let b = read(&bytes, format);
        if format == Format::Ply {
            let got = b.mesh.attributes().unwrap().vertex_texcoords(n).unwrap();
            for (g, w) in got.iter().zip(&uv) {
                assert!((g[0] - w[0]).abs() < 1e-7 && (g[1] - w[1]).abs() < 1e-7);
            }
        } else {
            let s = std::str::from_utf8(&bytes).unwrap();
            let vt: Vec<[f64; 2]> = s
                .lines()
                .filter_map(|l| l.strip_prefix("vt "))
                .map(|l| {
                    let v: Vec<f64> = l.split(' ').map(|t| t.parse().unwrap()).collect();
                    [v[0], v[1]]
                })
                .collect();
            assert_eq!(vt, uv);
            assert!(s.contains("\nf 1/1 2/2 3/3\n"), "{s}");
            assert_eq!(b.mesh.faces(), a.mesh.faces());
        }
        let got = b.mesh.attributes().unwrap().vertex_colours(n).unwrap();
        for (g, w) in got.iter().zip(&colours) {
            for k in 0..3 {
                assert!((g[k] - w[k]).abs() < 1e-6, "{format:?}: {g:?} {w:?}");
            }
        }
    }
    // An OBJ whose `vt` are per vertex (every corner of a vertex names the same values, here
    // through relative and absolute indices and a duplicated `vt` line) carries them too.
    let seamless = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0.5 0.25\nvt 0.75 0\nvt 0 1\nvt 1 1\n\
                    vt 0.5 0.25\nf 1/1 3/3 2/2\nf 1/5 2/2 4/4\nf -4/-5 4/-2 3/3\nf 2/2 3/3 4/4\n";
    let s = read(seamless.as_bytes(), Format::Obj);
    let want = [[0.5, 0.25], [0.75, 0.0], [0.0, 1.0], [1.0, 1.0]];
    assert_eq!(
        s.mesh.attributes().unwrap().vertex_texcoords(4).as_deref(),
        Some(&want[..])
    );
    let (bytes, warnings) = write(&s.mesh, Format::Ply, &ascii);
    assert!(warnings.is_empty(), "{warnings:?}");
    let got = read(&bytes, Format::Ply)
        .mesh
        .attributes()
        .unwrap()
        .vertex_texcoords(4);
    assert_eq!(got.as_deref(), Some(&want[..]));
    // a seam (vertex 1 named with two different values), or a corner without one, is not
    let seam = seamless.replace("f 1/5 2/2 4/4", "f 1/4 2/2 4/4");
    let bare = seamless.replace("f 2/2 3/3 4/4", "f 2 3 4");
    for text in [seam, bare] {
        let m = read(text.as_bytes(), Format::Obj);
        assert!(
            m.mesh.attributes().unwrap().vertex_texcoords(4).is_none(),
            "{text}"
        );
    }
    // OBJ's `vt` belong to face corners: with seams, into PLY they are named as dropped.
    let (obj_text, _) = textured_obj(&shapes::cube(1));
    let t = read(obj_text.as_bytes(), Format::Obj);
    assert!(t.mesh.attributes().unwrap().vertex_texcoords(8).is_none());
    let (_, warnings) = write(&t.mesh, Format::Ply, &ascii);
    assert!(
        warnings[1].contains("texture coordinates (vt)"),
        "{warnings:?}"
    );
}

#[test]
fn named_scalars_are_given_per_vertex_and_per_triangle() {
    for encoding in [Encoding::Ascii, Encoding::BinaryBigEndian] {
        let a = read(&rich_ply(encoding), Format::Ply);
        let attrs = a.mesh.attributes().unwrap();
        let n = a.mesh.num_vertices();
        // Every scalar vertex property but x y z nx ny nz, in header order; the list `tags`
        // (whose lengths differ per vertex) is not a column.
        let v = attrs.vertex_scalars(n);
        let names: Vec<&str> = v.iter().map(|(s, _)| s.as_str()).collect();
        assert_eq!(names, ["red", "green", "blue", "quality"], "{encoding:?}");
        assert_eq!(v[0].1, [0.0, 10.0, 20.0, 30.0, 40.0]);
        assert_eq!(v[1].1, [200.0, 199.0, 198.0, 197.0, 196.0]);
        assert_eq!(v[2].1, [7.0; 5]);
        assert_eq!(v[3].1, [0.0, 0.25, 0.5, 0.75, 1.0]);
        // Per triangle: the quad's values on both triangles of its fan.
        let f = attrs.face_scalars(a.mesh.num_faces());
        let names: Vec<&str> = f.iter().map(|(s, _)| s.as_str()).collect();
        assert_eq!(names, ["flags", "q"]);
        assert_eq!(f[0].1, [1.0, 1.0, 2.0, 3.0]);
        assert_eq!(f[1].1, [0.5, 0.5, 1.5, -2.0]);
        // A count that is not the mesh's gives nothing rather than misaligned values.
        assert!(attrs.vertex_scalars(n + 1).is_empty());
        assert!(attrs.face_scalars(3).is_empty());
    }
    // Triangles only, the scalar after the list.
    let text = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
                property float z\nelement face 2\nproperty list uchar int vertex_indices\n\
                property int part\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 1\n3 0 1 2 5\n3 0 2 3 6\n";
    let b = read(text.as_bytes(), Format::Ply);
    let f = b
        .mesh
        .attributes()
        .unwrap()
        .face_scalars(b.mesh.num_faces());
    assert_eq!(f, vec![("part".to_string(), vec![5.0, 6.0])]);
    assert!(b
        .mesh
        .attributes()
        .unwrap()
        .vertex_scalars(b.mesh.num_vertices())
        .is_empty());
    // STL: the 16-bit attribute of every triangle.
    let s = tetrahedron_stl(b' ', |i| 100 * i as u16 + 1);
    let c = read(&s, Format::Stl);
    let f = c
        .mesh
        .attributes()
        .unwrap()
        .face_scalars(c.mesh.num_faces());
    assert_eq!(
        f,
        vec![("attribute".to_string(), vec![1.0, 101.0, 201.0, 301.0])]
    );
}

#[test]
fn columns_computed_elsewhere_are_written_and_read_back() {
    use crease::mesh::PlyAttributes;
    let mesh = shapes::icosphere(1);
    let (n, m) = (mesh.num_vertices(), mesh.num_faces());
    let colours: Vec<[f32; 4]> = (0..n)
        .map(|i| [i as f32 / n as f32, 0.5, 1.0, 1.0])
        .collect();
    let uv: Vec<[f64; 2]> = (0..n).map(|i| [i as f64 / 7.0, 1.0 / 3.0]).collect();
    let quality: Vec<f64> = (0..n).map(|i| (i as f64).sqrt()).collect();
    let label: Vec<f64> = (0..m).map(|f| (f % 5) as f64).collect();
    let vertex = vec![("quality".to_string(), quality.clone())];
    let face = vec![("label".to_string(), label.clone())];
    let pa = PlyAttributes::from_columns(n, m, Some(&colours), Some(&uv), &vertex, &face).unwrap();
    let with = mesh.clone().with_attributes(Some(Attributes::Ply(pa)));
    for encoding in [Encoding::Ascii, Encoding::BinaryLittleEndian] {
        let options = WriteOptions {
            ply: encoding,
            ..WriteOptions::default()
        };
        let (bytes, warnings) = write(&with, Format::Ply, &options);
        assert!(warnings.is_empty(), "{warnings:?}");
        let back = read(&bytes, Format::Ply);
        assert_eq!(back.mesh.positions(), mesh.positions());
        assert_eq!(back.mesh.faces(), mesh.faces());
        let a = back.mesh.attributes().unwrap();
        assert_eq!(a.vertex_texcoords(n).unwrap(), uv);
        let got = a.vertex_colours(n).unwrap();
        for (g, c) in got.iter().zip(&colours) {
            for k in 0..4 {
                assert!((g[k] - c[k]).abs() <= 0.5 / 255.0 + 1e-7, "{g:?} {c:?}");
            }
        }
        let vs = a.vertex_scalars(n);
        assert_eq!(
            vs.last().unwrap(),
            &("quality".to_string(), quality.clone())
        );
        assert_eq!(
            a.face_scalars(m),
            vec![("label".to_string(), label.clone())]
        );
    }
    // into OBJ: colours and texture coordinates carry over, the other columns are named
    let (bytes, warnings) = write(&with, Format::Obj, &WriteOptions::default());
    let text = String::from_utf8(bytes).unwrap();
    assert_eq!(text.lines().filter(|l| l.starts_with("vt ")).count(), n);
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("quality") && w.contains("label")),
        "{warnings:?}"
    );
    let back = read(text.as_bytes(), Format::Obj);
    assert!(back.mesh.attributes().unwrap().vertex_colours(n).is_some());
    // columns that do not fit are errors naming them
    let bad = |v: &[(String, Vec<f64>)], f: &[(String, Vec<f64>)]| {
        PlyAttributes::from_columns(n, m, None, None, v, f).unwrap_err()
    };
    let col = |name: &str, len: usize| vec![(name.to_string(), vec![1.0; len])];
    assert!(bad(&col("q", n - 1), &[]).contains("`q` has 41 values for 42 vertices"));
    assert!(bad(&col("red", n), &[]).contains("`red`"));
    assert!(bad(&col("a b", n), &[]).contains("not a PLY name"));
    assert!(bad(&[], &col("vertex_indices", m)).contains("`vertex_indices`"));
    let mut uv_nan = uv.clone();
    uv_nan[3][1] = f64::NAN;
    assert!(
        PlyAttributes::from_columns(n, m, None, Some(&uv_nan), &[], &[])
            .unwrap_err()
            .contains("not finite at vertex 3")
    );
    // a property may be undefined somewhere (NaN, ±∞): written and read back as such
    let mut holes = col("k", n);
    holes[0].1[3] = f64::NAN;
    holes[0].1[4] = f64::NEG_INFINITY;
    let pa = PlyAttributes::from_columns(n, m, None, None, &holes, &[]).unwrap();
    let with = mesh.clone().with_attributes(Some(Attributes::Ply(pa)));
    for encoding in [Encoding::Ascii, Encoding::BinaryBigEndian] {
        let options = WriteOptions {
            ply: encoding,
            ..WriteOptions::default()
        };
        let back = read(&write(&with, Format::Ply, &options).0, Format::Ply);
        let k = &back.mesh.attributes().unwrap().vertex_scalars(n)[0].1;
        assert!(k[3].is_nan() && k[4] == f64::NEG_INFINITY && k[5] == 1.0);
    }
    assert!(
        PlyAttributes::from_columns(n, m, Some(&colours[1..]), None, &[], &[])
            .unwrap_err()
            .contains("colours")
    );
}

/// An RGBA colour per vertex, its alpha below 255 at some vertices when `translucent`.
fn rgba(i: usize, translucent: bool) -> [u8; 4] {
    let alpha = if translucent && i % 3 == 0 { 128 } else { 255 };
    [
        (i * 37 % 256) as u8,
        (i * 91 % 256) as u8,
        (i * 13 % 256) as u8,
        alpha,
    ]
}

/// `mesh` as a COFF file with RGBA colours.
fn coff_rgba(mesh: &Mesh, translucent: bool) -> String {
    let mut s = format!("COFF\n{} {} 0\n", mesh.num_vertices(), mesh.num_faces());
    for (i, p) in mesh.positions().iter().enumerate() {
        let [r, g, b, a] = rgba(i, translucent);
        s += &format!("{} {} {} {r} {g} {b} {a}\n", p.x, p.y, p.z);
    }
    for f in mesh.faces() {
        s += &format!("3 {} {} {}\n", f[0], f[1], f[2]);
    }
    s
}

/// `mesh` as an ascii PLY with `uchar red green blue alpha` and a `float quality`.
fn ply_rgba(mesh: &Mesh, translucent: bool) -> String {
    let mut s = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\n\
         property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n\
         property uchar alpha\nproperty float quality\nelement face {}\n\
         property list uchar int vertex_indices\nend_header\n",
        mesh.num_vertices(),
        mesh.num_faces()
    );
    for (i, p) in mesh.positions().iter().enumerate() {
        let [r, g, b, a] = rgba(i, translucent);
        s += &format!(
            "{} {} {} {r} {g} {b} {a} {i}\n",
            p.x as f32, p.y as f32, p.z as f32
        );
    }
    for f in mesh.faces() {
        s += &format!("3 {} {} {}\n", f[0], f[1], f[2]);
    }
    s
}

#[test]
fn an_alpha_that_obj_cannot_hold_is_named_as_dropped() {
    let shape = moved(&shapes::icosphere(1));
    let n = shape.num_vertices();
    let ascii = WriteOptions {
        ply: Encoding::Ascii,
        ..WriteOptions::default()
    };
    for (text, format) in [
        (coff_rgba(&shape, true), Format::Off),
        (ply_rgba(&shape, true), Format::Ply),
    ] {
        let a = read(text.as_bytes(), format);
        let what = format!("{format:?}");
        // OBJ `v x y z r g b`: the colours are kept, their alpha is not, and the warning says so
        let (bytes, warnings) = write(&a.mesh, Format::Obj, &ascii);
        let w = warnings.join(" | ");
        assert!(
            w.contains("the alpha channel of the vertex colours")
                && w.contains("vertex colours kept without their alpha"),
            "{what}: {w}"
        );
        let c = read(&bytes, Format::Obj)
            .mesh
            .attributes()
            .unwrap()
            .vertex_colours(n);
        assert!(c.unwrap().iter().all(|c| c[3] == 1.0), "{what}");
        // OFF and PLY hold the alpha: nothing said about it, and it reads back
        for other in [Format::Off, Format::Ply] {
            let (bytes, warnings) = write(&a.mesh, other, &ascii);
            assert!(
                !warnings.iter().any(|w| w.contains("alpha")),
                "{what} to {other:?}: {warnings:?}"
            );
            let back = read(&bytes, other).mesh;
            let got = back.attributes().unwrap().vertex_colours(n).unwrap();
            for (i, g) in got.iter().enumerate() {
                let want = f32::from(rgba(i, true)[3]) / 255.0;
                assert!((g[3] - want).abs() < 1e-6, "{what} to {other:?} {i}: {g:?}");
            }
        }
        // STL holds no colours: named in plain words, not as the PLY properties that hold them
        let (_, warnings) = write(&a.mesh, Format::Stl, &WriteOptions::default());
        let w = warnings.join(" | ");
        assert!(
            w.contains("vertex colours") && !w.contains("kept") && !w.contains("red"),
            "{what}: {w}"
        );
    }
    // an alpha that is 255 everywhere is what OBJ colours mean: nothing is lost, nothing said
    for (text, format) in [
        (coff_rgba(&shape, false), Format::Off),
        (ply_rgba(&shape, false), Format::Ply),
    ] {
        let a = read(text.as_bytes(), format);
        let (_, warnings) = write(&a.mesh, Format::Obj, &ascii);
        assert!(
            !warnings.iter().any(|w| w.contains("alpha")),
            "{format:?}: {warnings:?}"
        );
        if format == Format::Ply {
            assert!(
                warnings.iter().any(|w| w.ends_with("; vertex colours kept")
                    && w.contains("vertex properties quality")),
                "{warnings:?}"
            );
        }
    }
}

/// The header of a PLY file, up to and including `end_header`.
fn ply_header(bytes: &[u8]) -> String {
    let end = bytes
        .windows(11)
        .position(|w| w == b"end_header\n")
        .unwrap();
    String::from_utf8(bytes[..end + 11].to_vec()).unwrap()
}

#[test]
fn a_plain_ply_is_written_back_in_its_own_layout() {
    let shape = shapes::icosphere(1);
    let (nv, nf) = (shape.num_vertices(), shape.num_faces());
    // ascii, the face element first, `vertex_index`, `float` coordinates, `list uchar int`
    let mut text = format!(
        "ply\nformat ascii 1.0\ncomment from a scanner\nelement face {nf}\n\
         property list uchar int vertex_index\nelement vertex {nv}\nproperty float x\n\
         property float y\nproperty float z\nend_header\n"
    );
    for f in shape.faces() {
        text += &format!("3 {} {} {}\n", f[0], f[1], f[2]);
    }
    for p in shape.positions() {
        text += &format!("{} {} {}\n", p.x as f32, p.y as f32, p.z as f32);
    }
    let a = read(text.as_bytes(), Format::Ply);
    let m = moved(&a.mesh);
    let options = WriteOptions::like(&a.report);
    let (bytes, warnings) = write(&m, Format::Ply, &options);
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(ply_header(&bytes), ply_header(text.as_bytes()));
    let back = read(&bytes, Format::Ply);
    assert_eq!(back.mesh.faces(), shape.faces());
    for (b, p) in back.mesh.positions().iter().zip(m.positions()) {
        assert_eq!(b.as_vec3(), p.as_vec3());
    }
    // binary little-endian, `float` and `list uchar int vertex_indices`: the same header, and
    // 12 bytes per vertex, 13 per triangle
    let header = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {nv}\nproperty float x\n\
         property float y\nproperty float z\nelement face {nf}\n\
         property list uchar int vertex_indices\nend_header\n"
    );
    let mut b = header.clone().into_bytes();
    for p in shape.positions() {
        for c in p.to_array() {
            b.extend_from_slice(&(c as f32).to_le_bytes());
        }
    }
    for f in shape.faces() {
        b.push(3);
        for &v in f {
            b.extend_from_slice(&(v as i32).to_le_bytes());
        }
    }
    let a = read(&b, Format::Ply);
    let (bytes, warnings) = write(&moved(&a.mesh), Format::Ply, &WriteOptions::like(&a.report));
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(ply_header(&bytes), header);
    assert_eq!(bytes.len(), header.len() + 12 * nv + 13 * nf);
}

#[test]
fn integer_coordinates_that_no_longer_hold_integers_are_written_as_double() {
    let shape = shapes::icosphere(1);
    let (nv, nf) = (shape.num_vertices(), shape.num_faces());
    let mut text = format!(
        "ply\nformat ascii 1.0\nelement vertex {nv}\nproperty short x\nproperty short y\n\
         property short z\nelement face {nf}\nproperty list uchar int vertex_indices\nend_header\n"
    );
    let ints: Vec<DVec3> = shape
        .positions()
        .iter()
        .map(|p| (*p * 1000.0).round())
        .collect();
    for p in &ints {
        text += &format!("{} {} {}\n", p.x, p.y, p.z);
    }
    for f in shape.faces() {
        text += &format!("3 {} {} {}\n", f[0], f[1], f[2]);
    }
    let a = read(text.as_bytes(), Format::Ply);
    assert_eq!(a.mesh.positions(), &ints[..]);
    let options = WriteOptions::like(&a.report);
    // still integers: written as they were, without a word
    let (bytes, warnings) = write(&a.mesh, Format::Ply, &options);
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(ply_header(&bytes), ply_header(text.as_bytes()));
    // no longer integers: `double` coordinates, a warning that says so, the rest as it was
    let m = moved(&a.mesh);
    let (bytes, warnings) = write(&m, Format::Ply, &options);
    assert!(
        warnings.len() == 1
            && warnings[0].contains("written as double")
            && warnings[0].contains("short"),
        "{warnings:?}"
    );
    assert_eq!(
        ply_header(&bytes),
        ply_header(text.as_bytes()).replace("property short", "property double")
    );
    assert_eq!(read(&bytes, Format::Ply).mesh.positions(), m.positions());
}

#[test]
fn off_comments_are_written_back_in_their_places() {
    let shape = shapes::tetrahedron();
    let mut text = String::from("# made by a test\nCOFF # colours follow\n# the counts\n4 4 0\n");
    for (i, p) in shape.positions().iter().enumerate() {
        let [r, g, b, a] = rgba(i, false);
        text += &format!("{} {} {} {r} {g} {b} {a}", p.x, p.y, p.z);
        text += if i == 1 { " # the second\n" } else { "\n" };
    }
    text += "# faces\n";
    for f in shape.faces() {
        text += &format!("3 {} {} {}\n", f[0], f[1], f[2]);
    }
    text += "# the end\n";
    let a = read(text.as_bytes(), Format::Off);
    let m = moved(&a.mesh);
    let (bytes, warnings) = write(&m, Format::Off, &WriteOptions::default());
    assert!(warnings.is_empty(), "{warnings:?}");
    let out = String::from_utf8(bytes.clone()).unwrap();
    // line by line, the same comments in the same places
    let comment = |l: &str| l.find('#').map(|i| l[i..].to_string());
    let (ins, outs): (Vec<&str>, Vec<&str>) = (text.lines().collect(), out.lines().collect());
    assert_eq!(ins.len(), outs.len(), "{out}");
    for (i, o) in ins.iter().zip(&outs) {
        assert_eq!(comment(i), comment(o), "{out}");
        if i.starts_with('#') {
            assert_eq!(i, o);
        }
    }
    let back = read(&bytes, Format::Off);
    assert_eq!(back.mesh.positions(), m.positions());
    assert_eq!(
        back.mesh.attributes().unwrap().vertex_colours(4),
        a.mesh.attributes().unwrap().vertex_colours(4)
    );
    // written again, the same bytes
    assert_eq!(
        write(&back.mesh, Format::Off, &WriteOptions::default()).0,
        bytes
    );
    // counts on the keyword line: its comment stays on it, the next comes after the counts
    let glued = "OFF 3 1 0 # a triangle\n# its corners\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    let (bytes, _) = write(
        &read(glued.as_bytes(), Format::Off).mesh,
        Format::Off,
        &WriteOptions::default(),
    );
    assert_eq!(
        String::from_utf8(bytes).unwrap(),
        "OFF # a triangle\n3 1 0\n# its corners\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n3 0 1 2\n"
    );
    // into another format, the comments are named as dropped
    let (_, warnings) = write(&m, Format::Ply, &WriteOptions::default());
    assert!(
        warnings.iter().any(|w| w.contains("dropped: 6 comments")),
        "{warnings:?}"
    );
}
