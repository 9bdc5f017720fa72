//! Reading speed of the mesh readers: a torus of 1000 × 1000 = 1M vertices and 2M triangles,
//! written once to a temporary folder as OBJ (about 110 MB) and binary PLY, then read back.
//!
//! Run: `cargo bench -p crease --bench io`.
//!
//! Two extra modes, for measuring peak memory with `/usr/bin/time -v` on a single read:
//! - `CREASE_IO_WRITE=<folder> cargo bench -p crease --bench io` writes `torus.obj` and
//!   `torus.ply` there and exits;
//! - `CREASE_IO_READ=<file> cargo bench -p crease --bench io` reads one file, prints its load
//!   report and the time, and exits.

use crease::mesh::io::{read_mesh, write_mesh};
use criterion::{criterion_group, Criterion};
use std::path::Path;
use std::time::Instant;

fn test_mesh() -> crease::Mesh {
    crease::shapes::torus(2.0, 0.7, 1000, 1000)
}

fn write_files(dir: &Path) -> [std::path::PathBuf; 2] {
    let mesh = test_mesh();
    let obj = dir.join("torus.obj");
    let ply = dir.join("torus.ply");
    write_mesh(&obj, &mesh).expect("write OBJ");
    write_mesh(&ply, &mesh).expect("write PLY");
    [obj, ply]
}

fn bench_read(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("temporary folder");
    let files = write_files(dir.path());
    let mut group = c.benchmark_group("read_mesh");
    group.sample_size(10);
    for path in &files {
        let mb = std::fs::metadata(path).map_or(0, |m| m.len()) / 1_000_000;
        let name = format!(
            "{} ({mb} MB, 1M vertices)",
            path.extension().unwrap_or_default().to_string_lossy()
        );
        group.bench_function(name, |b| {
            b.iter(|| read_mesh(path).expect("read back").mesh.num_vertices())
        });
    }
    group.finish();
}

criterion_group!(benches, bench_read);

fn main() {
    if let Ok(dir) = std::env::var("CREASE_IO_WRITE") {
        for p in write_files(Path::new(&dir)) {
            let size = std::fs::metadata(&p).map_or(0, |m| m.len());
            println!("{}: {size} bytes", p.display());
        }
        return;
    }
    if let Ok(file) = std::env::var("CREASE_IO_READ") {
        let t = Instant::now();
        match read_mesh(Path::new(&file)) {
            Ok(m) => {
                let secs = t.elapsed().as_secs_f64();
                let own = m.mesh.num_vertices() * 24 + m.mesh.num_faces() * 12;
                println!(
                    "{}\nread in {secs:.3} s; mesh's own size {:.1} MB",
                    serde_json::to_string_pretty(&m.report).unwrap_or_default(),
                    own as f64 / 1e6
                );
            }
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1);
            }
        }
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
