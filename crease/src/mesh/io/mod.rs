//! Reading and writing mesh files, chosen by file extension.
//!
//! This minimal version reads OBJ (`v` and `f` records; polygons are fan-triangulated; texture and
//! normal indices are ignored, so vertices are never split at seams) and OFF, and writes OBJ and
//! OFF. Output files are written to a temporary file in the same folder and renamed, so no
//! half-written file is ever left behind.

use crate::mesh::Mesh;
use glam::DVec3;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Errors of reading and writing mesh files; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The operating system refused a read or write.
    #[error("{path}: {error}")]
    Os {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        error: std::io::Error,
    },
    /// The file's contents are malformed.
    #[error("{path}: line {line}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The extension names no supported format.
    #[error("{path}: unsupported mesh format (expected .obj or .off)")]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The data do not form a valid mesh.
    #[error("{path}: {error}")]
    Mesh {
        /// The file.
        path: PathBuf,
        /// The mesh error.
        error: crate::mesh::MeshError,
    },
}

/// What the reader noticed while loading a file.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct LoadReport {
    /// Human-readable warnings (ignored records, triangulated polygons).
    pub warnings: Vec<String>,
}

/// A mesh read from a file, with the reader's report.
#[derive(Debug, Clone)]
pub struct LoadedMesh {
    /// The mesh.
    pub mesh: Mesh,
    /// What the reader noticed.
    pub report: LoadReport,
}

fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

/// Reads an OBJ or OFF file.
///
/// # Errors
/// [`IoError`] naming the file and, for malformed contents, the line.
pub fn read_mesh(path: &Path) -> Result<LoadedMesh, IoError> {
    let os = |error| IoError::Os {
        path: path.to_path_buf(),
        error,
    };
    let file = std::fs::File::open(path).map_err(os)?;
    let lines: Vec<String> = BufReader::new(file)
        .lines()
        .collect::<Result<_, _>>()
        .map_err(os)?;
    let (positions, faces, report) = match extension(path).as_str() {
        "obj" => parse_obj(path, &lines)?,
        "off" => parse_off(path, &lines)?,
        _ => {
            return Err(IoError::UnknownFormat {
                path: path.to_path_buf(),
            })
        }
    };
    let mesh = Mesh::new(positions, faces).map_err(|error| IoError::Mesh {
        path: path.to_path_buf(),
        error,
    })?;
    Ok(LoadedMesh { mesh, report })
}

type Parsed = (Vec<DVec3>, Vec<[u32; 3]>, LoadReport);

fn parse_err(path: &Path, line: usize, message: impl Into<String>) -> IoError {
    IoError::Parse {
        path: path.to_path_buf(),
        line,
        message: message.into(),
    }
}

fn parse_f64(path: &Path, line: usize, s: Option<&str>) -> Result<f64, IoError> {
    let s = s.ok_or_else(|| parse_err(path, line, "missing coordinate"))?;
    s.parse::<f64>()
        .map_err(|_| parse_err(path, line, format!("bad number `{s}`")))
}

fn push_polygon(
    path: &Path,
    line: usize,
    poly: &[u32],
    faces: &mut Vec<[u32; 3]>,
) -> Result<(), IoError> {
    if poly.len() < 3 {
        return Err(parse_err(path, line, "a face needs at least 3 vertices"));
    }
    for k in 1..poly.len() - 1 {
        faces.push([poly[0], poly[k], poly[k + 1]]);
    }
    Ok(())
}

fn parse_obj(path: &Path, lines: &[String]) -> Result<Parsed, IoError> {
    let mut positions = Vec::new();
    let mut faces = Vec::new();
    let mut report = LoadReport::default();
    let mut polygons = 0usize;
    let mut poly = Vec::new();
    for (i, text) in lines.iter().enumerate() {
        let line = i + 1;
        let mut it = text.split_whitespace();
        match it.next() {
            Some("v") => {
                let x = parse_f64(path, line, it.next())?;
                let y = parse_f64(path, line, it.next())?;
                let z = parse_f64(path, line, it.next())?;
                positions.push(DVec3::new(x, y, z));
            }
            Some("f") => {
                poly.clear();
                for tok in it {
                    let idx = tok.split('/').next().unwrap_or("");
                    let k: i64 = idx
                        .parse()
                        .map_err(|_| parse_err(path, line, format!("bad index `{tok}`")))?;
                    let n = positions.len() as i64;
                    let v = if k > 0 { k - 1 } else { n + k };
                    if k == 0 || v < 0 || v >= n {
                        return Err(parse_err(
                            path,
                            line,
                            format!("index {k} out of range ({n} vertices so far)"),
                        ));
                    }
                    poly.push(v as u32);
                }
                if poly.len() > 3 {
                    polygons += 1;
                }
                push_polygon(path, line, &poly, &mut faces)?;
            }
            _ => {}
        }
    }
    if polygons > 0 {
        report
            .warnings
            .push(format!("{polygons} polygons were fan-triangulated"));
    }
    Ok((positions, faces, report))
}

fn parse_off(path: &Path, lines: &[String]) -> Result<Parsed, IoError> {
    // tokens with their line numbers, comments stripped
    let mut toks: Vec<(usize, &str)> = Vec::new();
    for (i, text) in lines.iter().enumerate() {
        let body = text.split('#').next().unwrap_or("");
        toks.extend(body.split_whitespace().map(|t| (i + 1, t)));
    }
    let mut it = toks.into_iter();
    let last_line = lines.len().max(1);
    match it.next() {
        Some((_, "OFF")) => {}
        Some((l, t)) => return Err(parse_err(path, l, format!("expected `OFF`, found `{t}`"))),
        None => return Err(parse_err(path, 1, "empty file")),
    }
    let mut next_usize = |what: &str| -> Result<usize, IoError> {
        let (l, t) = it.next().ok_or_else(|| {
            parse_err(path, last_line, format!("unexpected end, expected {what}"))
        })?;
        t.parse::<usize>()
            .map_err(|_| parse_err(path, l, format!("bad {what} `{t}`")))
    };
    let nv = next_usize("vertex count")?;
    let nf = next_usize("face count")?;
    next_usize("edge count")?;
    let mut coords = Vec::with_capacity(3);
    let mut positions = Vec::with_capacity(nv);
    let mut faces = Vec::with_capacity(nf);
    for _ in 0..nv {
        coords.clear();
        for _ in 0..3 {
            let (l, t) = it
                .next()
                .ok_or_else(|| parse_err(path, last_line, "unexpected end in vertices"))?;
            coords.push(parse_f64(path, l, Some(t))?);
        }
        positions.push(DVec3::new(coords[0], coords[1], coords[2]));
    }
    let mut poly = Vec::new();
    for _ in 0..nf {
        let (l, t) = it
            .next()
            .ok_or_else(|| parse_err(path, last_line, "unexpected end in faces"))?;
        let k: usize = t
            .parse()
            .map_err(|_| parse_err(path, l, format!("bad face size `{t}`")))?;
        poly.clear();
        for _ in 0..k {
            let (l2, t2) = it
                .next()
                .ok_or_else(|| parse_err(path, last_line, "unexpected end in faces"))?;
            let v: usize = t2
                .parse()
                .map_err(|_| parse_err(path, l2, format!("bad index `{t2}`")))?;
            if v >= nv {
                return Err(parse_err(path, l2, format!("index {v} out of range")));
            }
            poly.push(v as u32);
        }
        push_polygon(path, l, &poly, &mut faces)?;
    }
    Ok((positions, faces, LoadReport::default()))
}

/// Writes `f`'s output to `path` atomically: to a temporary file in the same folder, renamed
/// over `path` only when `f` and the flush succeed.
///
/// # Errors
/// [`IoError::Os`] naming `path`.
pub fn write_atomically(
    path: &Path,
    f: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), IoError> {
    let os = |error| IoError::Os {
        path: path.to_path_buf(),
        error,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| -> std::io::Result<()> {
        let file = std::fs::File::create(&tmp)?;
        let mut w = BufWriter::new(file);
        f(&mut w)?;
        w.flush()?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(os)
}

/// Writes a mesh as OBJ or OFF (by extension), atomically.
///
/// # Errors
/// [`IoError`] naming the file.
pub fn write_mesh(path: &Path, mesh: &Mesh) -> Result<(), IoError> {
    let ext = extension(path);
    if ext != "obj" && ext != "off" {
        return Err(IoError::UnknownFormat {
            path: path.to_path_buf(),
        });
    }
    write_atomically(path, |w| {
        if ext == "obj" {
            for p in mesh.positions() {
                writeln!(w, "v {:?} {:?} {:?}", p.x, p.y, p.z)?;
            }
            for f in mesh.faces() {
                writeln!(w, "f {} {} {}", f[0] + 1, f[1] + 1, f[2] + 1)?;
            }
        } else {
            writeln!(w, "OFF\n{} {} 0", mesh.num_vertices(), mesh.num_faces())?;
            for p in mesh.positions() {
                writeln!(w, "{:?} {:?} {:?}", p.x, p.y, p.z)?;
            }
            for f in mesh.faces() {
                writeln!(w, "3 {} {} {}", f[0], f[1], f[2])?;
            }
        }
        Ok(())
    })
}
