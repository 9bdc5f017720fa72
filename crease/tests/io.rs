//! Mesh file formats: round trips, OBJ specifics, STL welding, every bad-input error, atomic
//! writing, and robustness against garbage and truncated files.

use crease::mesh::io::{
    read_mesh, read_mesh_from_bytes, write_atomically, write_mesh, write_mesh_to, write_mesh_with,
    Encoding, Format, IoError, LoadedMesh, WriteOptions,
};
use crease::rng::StableRng;
use crease::{shapes, Mesh};
use std::path::Path;

/// Shapes with arbitrary (noisy) coordinates, so that bit-exactness is really tested.
fn test_shapes() -> Vec<(&'static str, Mesh)> {
    vec![
        (
            "icosphere",
            shapes::add_normal_noise(&shapes::icosphere(2), 0.01, 1),
        ),
        (
            "torus",
            shapes::add_normal_noise(&shapes::torus(2.0, 0.6, 16, 9), 0.02, 2),
        ),
        ("cube", shapes::cube(2)),
        ("tetrahedron", shapes::tetrahedron()),
    ]
}

fn bytes_of(mesh: &Mesh, format: Format, options: &WriteOptions) -> Vec<u8> {
    let mut out = Vec::new();
    write_mesh_to(&mut out, mesh, format, options).unwrap();
    out
}

fn assert_same(a: &Mesh, b: &Mesh, what: &str) {
    assert_eq!(a.num_vertices(), b.num_vertices(), "{what}");
    for (i, (p, q)) in a.positions().iter().zip(b.positions()).enumerate() {
        for k in 0..3 {
            assert_eq!(p[k].to_bits(), q[k].to_bits(), "{what}: vertex {i}");
        }
    }
    assert_eq!(a.faces(), b.faces(), "{what}");
}

/// For STL: same triangles corner by corner, through each mesh's own indices, with `round`
/// applied to the original coordinates.
fn assert_same_triangles(orig: &Mesh, read: &Mesh, round: impl Fn(f64) -> f64, what: &str) {
    assert_eq!(orig.num_faces(), read.num_faces(), "{what}");
    for (f, (fa, fb)) in orig.faces().iter().zip(read.faces()).enumerate() {
        for k in 0..3 {
            let p = orig.positions()[fa[k] as usize];
            let q = read.positions()[fb[k] as usize];
            for c in 0..3 {
                assert_eq!(round(p[c]).to_bits(), q[c].to_bits(), "{what}: face {f}");
            }
        }
    }
}

#[test]
fn round_trip_exact_formats_through_files() {
    let dir = tempfile::tempdir().unwrap();
    let ply = |e| WriteOptions {
        ply: e,
        ..WriteOptions::default()
    };
    let cases = [
        ("obj", WriteOptions::default(), Encoding::Ascii),
        ("off", WriteOptions::default(), Encoding::Ascii),
        ("ply", WriteOptions::default(), Encoding::BinaryLittleEndian),
        ("PLY", ply(Encoding::Ascii), Encoding::Ascii),
        (
            "ply",
            ply(Encoding::BinaryBigEndian),
            Encoding::BinaryBigEndian,
        ),
    ];
    for (name, mesh) in test_shapes() {
        for (ext, options, encoding) in cases {
            let path = dir.path().join(format!("{name}.{ext}"));
            write_mesh_with(&path, &mesh, &options).unwrap();
            let back = read_mesh(&path).unwrap();
            let what = format!("{name}.{ext} {encoding:?}");
            assert_same(&mesh, &back.mesh, &what);
            assert_eq!(back.report.encoding, encoding, "{what}");
            assert_eq!(back.report.vertices, mesh.num_vertices());
            assert!(
                back.report.warnings().is_empty(),
                "{what}: {:?}",
                back.report
            );
            // Written again, the bytes are identical (the writers are deterministic).
            assert_eq!(
                bytes_of(&back.mesh, Format::from_path(&path).unwrap(), &options),
                std::fs::read(&path).unwrap(),
                "{what}"
            );
        }
    }
    // Only the final files are left, no temporary ones.
    let count = std::fs::read_dir(dir.path()).unwrap().count();
    assert_eq!(count, test_shapes().len() * 4);
}

#[test]
fn stl_round_trip_welds_back_to_the_shape() {
    for (name, mesh) in test_shapes() {
        for encoding in [Encoding::BinaryLittleEndian, Encoding::Ascii] {
            let options = WriteOptions {
                stl: encoding,
                ..WriteOptions::default()
            };
            let bytes = bytes_of(&mesh, Format::Stl, &options);
            let back = read_mesh_from_bytes(&bytes, Format::Stl, "t.stl").unwrap();
            let what = format!("{name} {encoding:?}");
            assert_eq!(back.report.encoding, encoding, "{what}");
            assert_eq!(back.mesh.num_vertices(), mesh.num_vertices(), "{what}");
            assert_eq!(
                back.report.welded_vertices,
                3 * mesh.num_faces() - mesh.num_vertices(),
                "{what}"
            );
            if encoding == Encoding::Ascii {
                assert_same_triangles(&mesh, &back.mesh, |x| x, &what);
            } else {
                assert_same_triangles(&mesh, &back.mesh, |x| f64::from(x as f32), &what);
            }
            // Welding restores a closed surface with the shape's Euler characteristic.
            assert_eq!(back.report.boundary_edges, 0, "{what}");
            assert_eq!(
                back.mesh.topology().euler_characteristic,
                mesh.topology().euler_characteristic
            );
        }
    }
}

#[test]
fn stl_welding_is_deterministic_first_appearance_order() {
    let mesh = shapes::icosphere(1);
    let bytes = bytes_of(&mesh, Format::Stl, &WriteOptions::default());
    let a = read_mesh_from_bytes(&bytes, Format::Stl, "a.stl").unwrap();
    let b = read_mesh_from_bytes(&bytes, Format::Stl, "b.stl").unwrap();
    assert_same(&a.mesh, &b.mesh, "two reads");
    // First-appearance order: scanning the faces, each new index is one more than the last.
    let mut next = 0;
    for f in a.mesh.faces() {
        for &v in f {
            assert!(v <= next);
            if v == next {
                next += 1;
            }
        }
    }
    assert_eq!(next as usize, a.mesh.num_vertices());
}

/// A unit cube in OBJ with per-face texture coordinates and normals: 8 positions, 24 `vt`.
fn seamed_cube_obj() -> String {
    let mut s = String::from("# cube with seams\nmtllib cube.mtl\no cube\n");
    for i in 0..8 {
        s += &format!("v {} {} {}\n", i & 1, (i >> 1) & 1, (i >> 2) & 1);
    }
    for i in 0..24 {
        s += &format!("vt {} {}\n", (i % 4) as f64 / 4.0, (i / 4) as f64 / 6.0);
    }
    for n in ["1 0 0", "-1 0 0", "0 1 0", "0 -1 0", "0 0 1", "0 0 -1"] {
        s += &format!("vn {n}\n");
    }
    s += "usemtl m\ns off\ng sides\n";
    // Quads, counter-clockwise from outside, 1-based; corners as v/vt/vn and v//vn.
    let quads = [
        [1, 3, 4, 2],
        [5, 6, 8, 7],
        [1, 2, 6, 5],
        [3, 7, 8, 4],
        [1, 5, 7, 3],
        [2, 4, 8, 6],
    ];
    for (q, quad) in quads.iter().enumerate() {
        s += "f";
        for (k, v) in quad.iter().enumerate() {
            if q % 2 == 0 {
                s += &format!(" {v}/{}/{}", 4 * q + k + 1, q + 1);
            } else {
                s += &format!(" {v}//{}", q + 1);
            }
        }
        s += "\n";
    }
    s
}

#[test]
fn obj_positions_follow_v_lines_across_seams() {
    let loaded =
        read_mesh_from_bytes(seamed_cube_obj().as_bytes(), Format::Obj, "cube.obj").unwrap();
    let m = &loaded.mesh;
    assert_eq!(m.num_vertices(), 8);
    assert_eq!(m.num_faces(), 12);
    assert!(m.topology().is_closed_manifold());
    assert_eq!(m.topology().euler_characteristic, 2);
    assert!(
        (m.signed_volume() - 1.0).abs() < 1e-12,
        "{}",
        m.signed_volume()
    );
    assert_eq!(loaded.report.polygons_triangulated, 6);
    assert_eq!(loaded.report.boundary_edges, 0);
    assert_eq!(
        loaded.report.warnings().len(),
        1,
        "{:?}",
        loaded.report.warnings()
    );
}

#[test]
fn obj_negative_indices_and_extra_vertex_values() {
    let positive =
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv 0 0 1 1.0\nv 1 1 1 0.5 0.5 0.5\nf 4 5 1\n";
    let negative = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 0 0 1 1.0\nv 1 1 1 0.5 0.5 0.5\n\
                    f -2/-1/-1 -1 -5//2\n";
    let a = read_mesh_from_bytes(positive.as_bytes(), Format::Obj, "p.obj").unwrap();
    let b = read_mesh_from_bytes(negative.as_bytes(), Format::Obj, "n.obj").unwrap();
    assert_same(&a.mesh, &b.mesh, "negative indices");
    assert_eq!(a.mesh.faces(), &[[0, 1, 2], [3, 4, 0]]);
    assert_eq!(a.mesh.positions()[4].to_array(), [1.0, 1.0, 1.0]);
}

#[test]
fn obj_lines_ending_in_a_backslash_are_continued() {
    // a face and a vertex split over lines (with blanks, CR LF and an empty continuation), a
    // comment ending in a backslash (not continued), and texture coordinates kept verbatim
    let split = "v 0 0 0\nv 1 \\\n 0 0\r\nv 0 1 0 \\ \n\nv 0 0 1\n# note \\\nvt 0 0\n\
                 f 1 2 \\\n3\nf 1 3 4\nf 1 \\\n 4 \\\n 2\nf 2 4 3\n";
    let joined = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n# note\nvt 0 0\nf 1 2 3\nf 1 3 4\nf 1 4 2\n\
                  f 2 4 3\n";
    let a = read_mesh_from_bytes(split.as_bytes(), Format::Obj, "split.obj").unwrap();
    let b = read_mesh_from_bytes(joined.as_bytes(), Format::Obj, "joined.obj").unwrap();
    assert_same(&a.mesh, &b.mesh, "continued lines");
    assert_eq!(a.mesh.faces(), b.mesh.faces());
    assert_eq!(a.mesh.num_faces(), 4);
    // the comment did not swallow the `vt` line after it, and the kept lines are written back
    let out = String::from_utf8(bytes_of(&a.mesh, Format::Obj, &WriteOptions::default())).unwrap();
    assert!(out.contains("# note \\\nvt 0 0\n"), "{out}");
    let again = read_mesh_from_bytes(out.as_bytes(), Format::Obj, "again.obj").unwrap();
    assert_same(&a.mesh, &again.mesh, "written back");
    assert_eq!(a.mesh.faces(), again.mesh.faces());
}

#[test]
fn polygons_are_fan_triangulated_and_counted() {
    let s = "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\nf 1 2 3\n";
    let m = read_mesh_from_bytes(s.as_bytes(), Format::Obj, "p.obj").unwrap();
    // the file's faces as read (the duplicate is turned round internally: it runs the same way
    // as its twin over their shared two-face edges)
    assert_eq!(
        m.mesh.faces_as_read(),
        vec![[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 1, 2]]
    );
    assert_eq!(m.report.polygons_triangulated, 1);
    assert_eq!(m.report.duplicate_faces, 1);
    let off = "OFF\n5 2 0\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n5 0 1 2 3 4\n4 0 1 2 3\n";
    let m = read_mesh_from_bytes(off.as_bytes(), Format::Off, "p.off").unwrap();
    assert_eq!(m.mesh.num_faces(), 5);
    assert_eq!(m.report.polygons_triangulated, 2);
    assert!(m.report.warnings()[0].starts_with("2 polygons"));
}

#[test]
fn defects_are_kept_and_reported() {
    // A tetrahedron missing a face (open), a duplicate face, a collinear face, a face with a
    // repeated index and an unreferenced vertex.
    let s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 2 0 0\nv 9 9 9\n\
             f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 1 4\nf 1 2 5\nf 1 1 3\n";
    let m = read_mesh_from_bytes(s.as_bytes(), Format::Obj, "d.obj").unwrap();
    assert_eq!(m.mesh.num_faces(), 6);
    assert_eq!(m.mesh.num_vertices(), 6);
    let r = &m.report;
    assert_eq!(r.degenerate_faces, 2);
    assert_eq!(r.duplicate_faces, 1);
    assert_eq!(r.unreferenced_vertices, 1);
    assert!(r.non_manifold_edges > 0);
    assert!(r.non_manifold_vertices > 0);
    let w = r.warnings();
    assert!(w
        .iter()
        .any(|s| s.contains("degenerate") && s.contains("kept")));
    assert!(w
        .iter()
        .any(|s| s.contains("non-manifold") && s.contains("fixed")));
}

/// Asserts that `result` is an error matching `check`, whose message names the file and
/// contains `position`.
fn expect_err(
    result: Result<LoadedMesh, IoError>,
    file: &str,
    position: &str,
    check: impl Fn(&IoError) -> bool,
) {
    let e = result.expect_err("an error");
    let msg = e.to_string();
    assert!(check(&e), "unexpected variant: {e:?}");
    assert!(msg.starts_with(file), "{msg}");
    assert!(msg.contains(position), "{msg} lacks {position}");
}

#[test]
fn missing_empty_and_unknown_files() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.obj");
    let name = missing.display().to_string();
    expect_err(read_mesh(&missing), &name, "no such file", |e| {
        matches!(e, IoError::NotFound { .. })
    });
    let empty = dir.path().join("empty.ply");
    std::fs::write(&empty, b"").unwrap();
    let name = empty.display().to_string();
    expect_err(read_mesh(&empty), &name, "empty", |e| {
        matches!(e, IoError::Empty { .. })
    });
    let unknown = dir.path().join("mesh.3ds");
    std::fs::write(&unknown, b"v 0 0 0\n").unwrap();
    let name = unknown.display().to_string();
    expect_err(read_mesh(&unknown), &name, "3ds", |e| {
        matches!(e, IoError::UnknownExtension { .. })
    });
    // Only comments: no vertices.
    expect_err(
        read_mesh_from_bytes(b"# nothing\n", Format::Obj, "c.obj"),
        "c.obj",
        "no vertices",
        |e| matches!(e, IoError::NoVertices { .. }),
    );
}

#[test]
fn truncated_binary_files() {
    let mesh = shapes::octahedron();
    let ply = bytes_of(&mesh, Format::Ply, &WriteOptions::default());
    let stl = bytes_of(&mesh, Format::Stl, &WriteOptions::default());
    let header = ply.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    for cut in [header, header + 1, header + 24 * 6 + 2, ply.len() - 1] {
        expect_err(
            read_mesh_from_bytes(&ply[..cut], Format::Ply, "t.ply"),
            "t.ply",
            "byte ",
            |e| matches!(e, IoError::Truncated { .. }),
        );
    }
    // A cut inside triangle 3 names that triangle's offset.
    let cut = 84 + 50 * 2 + 20;
    expect_err(
        read_mesh_from_bytes(&stl[..cut], Format::Stl, "t.stl"),
        "t.stl",
        &format!("byte {}", 84 + 50 * 2),
        |e| matches!(e, IoError::Truncated { .. }),
    );
    expect_err(
        read_mesh_from_bytes(&stl[..40], Format::Stl, "t.stl"),
        "t.stl",
        "header",
        |e| matches!(e, IoError::Truncated { .. }),
    );
}

#[test]
fn malformed_numbers() {
    expect_err(
        read_mesh_from_bytes(b"v 0 0 0\nv 1 0 x\n", Format::Obj, "m.obj"),
        "m.obj",
        "line 2",
        |e| matches!(e, IoError::MalformedNumber { .. }),
    );
    expect_err(
        read_mesh_from_bytes(
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3a\n",
            Format::Obj,
            "m.obj",
        ),
        "m.obj",
        "line 4",
        |e| matches!(e, IoError::MalformedNumber { .. }),
    );
    expect_err(
        read_mesh_from_bytes(b"OFF\n1 0 0\n0 0.5.1 0\n", Format::Off, "m.off"),
        "m.off",
        "line 3",
        |e| matches!(e, IoError::MalformedNumber { .. }),
    );
    let ply = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n\
                property float z\nend_header\n0 1e 2\n";
    expect_err(
        read_mesh_from_bytes(ply, Format::Ply, "m.ply"),
        "m.ply",
        "line 8",
        |e| matches!(e, IoError::MalformedNumber { .. }),
    );
    let stl = b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n";
    expect_err(
        read_mesh_from_bytes(stl, Format::Stl, "m.stl"),
        "m.stl",
        "line 4",
        |e| matches!(e, IoError::MalformedNumber { .. }),
    );
}

#[test]
fn face_indices_out_of_range() {
    let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (face, index) in [("f 1 2 4", 4), ("f 1 0 2", 0), ("f -4 1 2", -4)] {
        let s = format!("{tri}{face}\n");
        expect_err(
            read_mesh_from_bytes(s.as_bytes(), Format::Obj, "r.obj"),
            "r.obj",
            "line 4",
            |e| matches!(e, IoError::IndexOutOfRange { index: i, .. } if *i == index),
        );
    }
    let e = read_mesh_from_bytes(format!("{tri}f 0 1 2\n").as_bytes(), Format::Obj, "r.obj")
        .unwrap_err();
    assert!(e.to_string().contains("start at 1"), "{e}");
    expect_err(
        read_mesh_from_bytes(
            b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
            Format::Off,
            "r.off",
        ),
        "r.off",
        "line 6",
        |e| matches!(e, IoError::IndexOutOfRange { index: 3, .. }),
    );
    // Binary PLY: an index past the vertex count, at the face's byte offset.
    let mut ply = bytes_of(
        &shapes::tetrahedron(),
        Format::Ply,
        &WriteOptions::default(),
    );
    let header = ply.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let face2 = header + 4 * 24 + 13;
    ply[face2 + 1..face2 + 5].copy_from_slice(&7u32.to_le_bytes());
    expect_err(
        read_mesh_from_bytes(&ply, Format::Ply, "r.ply"),
        "r.ply",
        &format!("byte {face2}"),
        |e| matches!(e, IoError::IndexOutOfRange { index: 7, .. }),
    );
}

#[test]
fn non_finite_coordinates() {
    for v in ["nan", "inf", "-inf", "1e999"] {
        let s = format!("v 0 0 0\nv 1 {v} 0\n");
        expect_err(
            read_mesh_from_bytes(s.as_bytes(), Format::Obj, "n.obj"),
            "n.obj",
            "line 2",
            |e| matches!(e, IoError::NonFinite { vertex: 1, .. }),
        );
    }
    let mut ply = bytes_of(
        &shapes::tetrahedron(),
        Format::Ply,
        &WriteOptions::default(),
    );
    let header = ply.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let v2 = header + 2 * 24;
    ply[v2 + 8..v2 + 16].copy_from_slice(&f64::NAN.to_le_bytes());
    expect_err(
        read_mesh_from_bytes(&ply, Format::Ply, "n.ply"),
        "n.ply",
        &format!("byte {v2}"),
        |e| matches!(e, IoError::NonFinite { vertex: 2, .. }),
    );
    let mut stl = bytes_of(
        &shapes::tetrahedron(),
        Format::Stl,
        &WriteOptions::default(),
    );
    let corner = 84 + 50 + 24;
    stl[corner..corner + 4].copy_from_slice(&f32::INFINITY.to_le_bytes());
    expect_err(
        read_mesh_from_bytes(&stl, Format::Stl, "n.stl"),
        "n.stl",
        &format!("byte {corner}"),
        |e| matches!(e, IoError::NonFinite { .. }),
    );
}

#[test]
fn faces_with_fewer_than_three_vertices() {
    expect_err(
        read_mesh_from_bytes(b"v 0 0 0\nv 1 0 0\nf 1 2\n", Format::Obj, "s.obj"),
        "s.obj",
        "line 3",
        |e| matches!(e, IoError::FaceTooSmall { count: 2, .. }),
    );
    expect_err(
        read_mesh_from_bytes(b"OFF\n2 1 0\n0 0 0\n1 0 0\n2 0 1\n", Format::Off, "s.off"),
        "s.off",
        "line 5",
        |e| matches!(e, IoError::FaceTooSmall { count: 2, .. }),
    );
    let mut ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n\
                    property float y\nproperty float z\nelement face 1\n\
                    property list uchar int vertex_indices\nend_header\n"
        .to_vec();
    let header = ply.len();
    ply.extend_from_slice(&[0u8; 24]);
    ply.push(2);
    ply.extend_from_slice(&0i32.to_le_bytes());
    ply.extend_from_slice(&1i32.to_le_bytes());
    expect_err(
        read_mesh_from_bytes(&ply, Format::Ply, "s.ply"),
        "s.ply",
        &format!("byte {}", header + 24),
        |e| matches!(e, IoError::FaceTooSmall { count: 2, .. }),
    );
}

#[test]
fn header_and_count_mismatches() {
    expect_err(
        read_mesh_from_bytes(
            b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 2 1 0\n",
            Format::Off,
            "c.off",
        ),
        "c.off",
        "line 7",
        |e| matches!(e, IoError::CountMismatch { .. }),
    );
    expect_err(
        read_mesh_from_bytes(b"OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n", Format::Off, "c.off"),
        "c.off",
        "line 6",
        |e| matches!(e, IoError::Truncated { .. }),
    );
    let ply = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n\
                property float z\nend_header\n0 1 2\n3 4 5\n";
    expect_err(
        read_mesh_from_bytes(ply, Format::Ply, "c.ply"),
        "c.ply",
        "line 9",
        |e| matches!(e, IoError::CountMismatch { .. }),
    );
    let mut stl = bytes_of(
        &shapes::tetrahedron(),
        Format::Stl,
        &WriteOptions::default(),
    );
    let len = stl.len();
    stl.extend_from_slice(&[1u8; 50]);
    expect_err(
        read_mesh_from_bytes(&stl, Format::Stl, "c.stl"),
        "c.stl",
        &format!("byte {len}"),
        |e| matches!(e, IoError::CountMismatch { .. }),
    );
}

#[test]
fn failed_writes_leave_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.ply");
    let e = write_atomically(&path, |w| {
        w.write_all(b"ply\nformat ascii 1.0\n")?;
        Err(std::io::Error::other("disk full"))
    })
    .unwrap_err();
    assert!(e.to_string().contains("out.ply") && e.to_string().contains("disk full"));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    // An unknown extension is refused before anything is created.
    assert!(matches!(
        write_mesh(&dir.path().join("out.xyz"), &shapes::cube(1)),
        Err(IoError::UnknownExtension { .. })
    ));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    // A successful write replaces an existing file whole.
    std::fs::write(&path, b"old").unwrap();
    write_mesh(&path, &shapes::cube(1)).unwrap();
    assert_eq!(read_mesh(&path).unwrap().mesh.num_vertices(), 8);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

/// Reads `bytes` and checks that an error, if any, names the file (and never panics).
fn read_any(bytes: &[u8], format: Format) -> bool {
    match read_mesh_from_bytes(bytes, format, "g.bin") {
        Ok(m) => {
            assert!(m
                .mesh
                .faces()
                .iter()
                .flatten()
                .all(|&v| (v as usize) < m.mesh.num_vertices()));
            true
        }
        Err(e) => {
            assert!(e.to_string().starts_with("g.bin"), "{e}");
            false
        }
    }
}

#[test]
fn garbage_and_truncations_never_panic() {
    let mesh = shapes::add_normal_noise(&shapes::octahedron(), 0.01, 5);
    let ply = |e| WriteOptions {
        ply: e,
        ..WriteOptions::default()
    };
    let stl = |e| WriteOptions {
        stl: e,
        ..WriteOptions::default()
    };
    let files = [
        (Format::Obj, WriteOptions::default(), false),
        (Format::Off, WriteOptions::default(), false),
        (Format::Ply, ply(Encoding::Ascii), false),
        (Format::Ply, ply(Encoding::BinaryLittleEndian), true),
        (Format::Ply, ply(Encoding::BinaryBigEndian), true),
        (Format::Stl, stl(Encoding::Ascii), false),
        (Format::Stl, stl(Encoding::BinaryLittleEndian), true),
    ];
    let mut rng = StableRng::new(42);
    for (format, options, binary) in files {
        let good = bytes_of(&mesh, format, &options);
        assert!(read_any(&good, format));
        // Every strict prefix: a binary file cut anywhere is an error.
        for cut in 0..good.len() {
            let ok = read_any(&good[..cut], format);
            assert!(!(binary && ok), "{format:?} cut at {cut} read fine");
        }
        // Random byte changes, insertions of odd values, and pure garbage.
        for _ in 0..300 {
            let mut b = good.clone();
            for _ in 0..1 + rng.below(4) {
                let i = rng.below(b.len() as u64) as usize;
                let odd = [0u8, 0xff, b'-', b'9', b' ', b'\n', b'/', b'e', b'.', 0x80];
                b[i] = if rng.below(2) == 0 {
                    rng.below(256) as u8
                } else {
                    odd[rng.below(odd.len() as u64) as usize]
                };
            }
            read_any(&b, format);
        }
        for _ in 0..50 {
            let n = rng.below(600) as usize;
            let b: Vec<u8> = (0..n).map(|_| rng.below(256) as u8).collect();
            read_any(&b, format);
            // Garbage after a valid header.
            let mut h = good[..good.len().min(200)].to_vec();
            h.extend_from_slice(&b);
            read_any(&h, format);
        }
    }
    // Headers announcing absurd counts fail quickly, without huge allocations.
    let huge = b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n\
                 property float x\nproperty float y\nproperty float z\nend_header\n\0\0\0";
    assert!(!read_any(huge, Format::Ply));
    assert!(!read_any(
        b"OFF\n999999999999 999999999999 0\n0 0 0\n",
        Format::Off
    ));
    let mut list = b"ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\n\
                     property float y\nproperty float z\nelement face 1\n\
                     property list uint uint vertex_indices\nend_header\n"
        .to_vec();
    list.extend_from_slice(&[0u8; 36]);
    list.extend_from_slice(&u32::MAX.to_be_bytes());
    list.extend_from_slice(&[0u8; 12]);
    assert!(matches!(
        read_mesh_from_bytes(&list, Format::Ply, "l.ply"),
        Err(IoError::Truncated { .. })
    ));
    let mut stl = vec![0u8; 80];
    stl.extend_from_slice(&u32::MAX.to_le_bytes());
    assert!(!read_any(&stl, Format::Stl));
}

#[test]
fn format_by_extension_any_case() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = shapes::tetrahedron();
    for name in ["a.OBJ", "b.Off", "c.pLy", "d.STL"] {
        let path = dir.path().join(name);
        write_mesh(&path, &mesh).unwrap();
        let back = read_mesh(&path).unwrap();
        assert_eq!(back.mesh.num_vertices(), 4, "{name}");
        assert_eq!(
            back.report.format,
            Format::from_path(Path::new(&name.to_lowercase())).unwrap()
        );
    }
}

/// A regular tetrahedron as OBJ text, with `end` as the line end and `head` before the first line.
fn tetrahedron_obj(head: &str, end: &str) -> String {
    let t = shapes::tetrahedron();
    let mut s = head.to_string();
    for p in t.positions() {
        s += &format!("v {} {} {}{end}", p.x, p.y, p.z);
    }
    for f in t.faces() {
        s += &format!("f {} {} {}{end}", f[0] + 1, f[1] + 1, f[2] + 1);
    }
    s
}

#[test]
fn byte_order_marks_and_every_line_end_read_the_same_mesh() {
    let want = read_mesh_from_bytes(tetrahedron_obj("", "\n").as_bytes(), Format::Obj, "t.obj")
        .unwrap()
        .mesh;
    // a UTF-8 byte order mark took the place of the first `v`'s keyword and that vertex was lost
    for (head, end) in [
        ("\u{feff}", "\n"),
        ("", "\r"),
        ("\u{feff}", "\r\n"),
        ("", "\r\n"),
    ] {
        let text = tetrahedron_obj(head, end);
        let got = read_mesh_from_bytes(text.as_bytes(), Format::Obj, "t.obj").unwrap();
        assert_same(&want, &got.mesh, &format!("{head:?} {end:?}"));
    }
    // OFF and PLY headers after a byte order mark
    let off = bytes_of(&want, Format::Off, &WriteOptions::default());
    let ply = bytes_of(
        &want,
        Format::Ply,
        &WriteOptions {
            ply: Encoding::Ascii,
            ..WriteOptions::default()
        },
    );
    for (bytes, format) in [(off, Format::Off), (ply, Format::Ply)] {
        let with_bom = [b"\xEF\xBB\xBF".as_slice(), &bytes].concat();
        let got = read_mesh_from_bytes(&with_bom, format, "t").unwrap();
        assert_same(&want, &got.mesh, &format!("{format:?}"));
    }
    // an ascii STL after a byte order mark is read as ascii, not as a broken binary file
    let stl = bytes_of(
        &want,
        Format::Stl,
        &WriteOptions {
            stl: Encoding::Ascii,
            ..WriteOptions::default()
        },
    );
    let with_bom = [b"\xEF\xBB\xBF".as_slice(), &stl].concat();
    let got = read_mesh_from_bytes(&with_bom, Format::Stl, "t.stl").unwrap();
    assert_eq!(got.report.encoding, Encoding::Ascii);
    assert_same_triangles(&want, &got.mesh, |x| x, "stl");
}

/// A PLY whose coordinates have type `t` (ascii), read back with a colour property kept.
fn typed_ply(t: &str, coords: &[[f64; 3]]) -> Vec<u8> {
    let mut s = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty {t} x\nproperty {t} y\n\
         property {t} z\nproperty uchar red\nelement face 4\nproperty list uchar int \
         vertex_indices\nend_header\n",
        coords.len()
    );
    for c in coords {
        s += &format!("{} {} {} 7\n", c[0], c[1], c[2]);
    }
    s += "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    s.into_bytes()
}

#[test]
fn coordinates_the_input_type_cannot_hold_are_written_as_double() {
    let corners = [
        [0.0, 0.0, 0.0],
        [10.0, 0.0, 0.0],
        [0.0, 10.0, 0.0],
        [0.0, 0.0, 10.0],
    ];
    let ascii = WriteOptions {
        ply: Encoding::Ascii,
        ..WriteOptions::default()
    };
    // integer coordinates stay integers while they are; a result that is not is not truncated
    let read = read_mesh_from_bytes(&typed_ply("uchar", &corners), Format::Ply, "u.ply").unwrap();
    let mut mesh = read.mesh;
    assert!(crease::mesh::io::write_warnings(&mesh, Format::Ply, &ascii).is_empty());
    assert!(String::from_utf8(bytes_of(&mesh, Format::Ply, &ascii))
        .unwrap()
        .contains("property uchar x"));
    let moved: Vec<_> = mesh
        .positions()
        .iter()
        .map(|p| *p + glam::DVec3::new(0.25, -1.5, 300.0))
        .collect();
    mesh.set_positions(moved.clone());
    let warnings = crease::mesh::io::write_warnings(&mesh, Format::Ply, &ascii);
    assert!(
        warnings.iter().any(|w| w.contains("double")),
        "{warnings:?}"
    );
    let bytes = bytes_of(&mesh, Format::Ply, &ascii);
    let text = String::from_utf8(bytes.clone()).unwrap();
    assert!(text.contains("property double x") && text.contains("property uchar red"));
    let back = read_mesh_from_bytes(&bytes, Format::Ply, "u2.ply")
        .unwrap()
        .mesh;
    assert_eq!(back.positions(), &moved[..]);
    // float coordinates beyond f32's range (a result near f32::MAX) are written as double
    let big: Vec<[f64; 3]> = corners.iter().map(|c| c.map(|x| x * 3e37)).collect();
    let mut mesh = read_mesh_from_bytes(&typed_ply("float", &big), Format::Ply, "f.ply")
        .unwrap()
        .mesh;
    let far: Vec<_> = mesh.positions().iter().map(|p| *p * 20.0).collect();
    mesh.set_positions(far.clone());
    for encoding in [Encoding::Ascii, Encoding::BinaryLittleEndian] {
        let o = WriteOptions {
            ply: encoding,
            ..WriteOptions::default()
        };
        let back = read_mesh_from_bytes(&bytes_of(&mesh, Format::Ply, &o), Format::Ply, "f2")
            .unwrap()
            .mesh;
        assert_eq!(back.positions(), &far[..], "{encoding:?}");
    }
    // binary STL holds f32 only: an error, not `inf` in the file
    let mut out = Vec::new();
    let e = write_mesh_to(&mut out, &mesh, Format::Stl, &WriteOptions::default()).unwrap_err();
    assert!(e.to_string().contains("32-bit"), "{e}");
}

#[test]
fn a_result_keeps_the_encoding_of_its_input() {
    let t = shapes::add_normal_noise(&shapes::icosphere(1), 0.01, 3);
    for (format, encoding) in [
        (Format::Stl, Encoding::Ascii),
        (Format::Stl, Encoding::BinaryLittleEndian),
        (Format::Ply, Encoding::Ascii),
        (Format::Ply, Encoding::BinaryBigEndian),
    ] {
        let o = WriteOptions {
            ply: encoding,
            stl: encoding,
        };
        let read = read_mesh_from_bytes(&bytes_of(&t, format, &o), format, "in").unwrap();
        assert_eq!(read.report.encoding, encoding);
        let like = WriteOptions::like(&read.report);
        let again = read_mesh_from_bytes(&bytes_of(&read.mesh, format, &like), format, "out");
        assert_eq!(again.unwrap().report.encoding, encoding, "{format:?}");
    }
    // other formats keep the defaults
    let read = read_mesh_from_bytes(
        &bytes_of(&t, Format::Obj, &WriteOptions::default()),
        Format::Obj,
        "o",
    )
    .unwrap();
    assert_eq!(WriteOptions::like(&read.report), WriteOptions::default());
}
