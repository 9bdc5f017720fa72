//! What every JSON report of the command carries besides its results: the crease version, the
//! subcommand, the input and output paths as given, the options as given on the command line,
//! and the unit of relative lengths.
//!
//! The options as given are recorded once, from the parsed command line ([`record_given`]); each
//! command adds the options as resolved (defaults filled in) from its own report.

use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::OnceLock;

static GIVEN: OnceLock<(String, BTreeMap<String, serde_json::Value>)> = OnceLock::new();

/// Records the subcommand and the options the user typed (not those left at their defaults), by
/// their long names, with their values as typed (`true` for flags).
pub fn record_given(cmd: &clap::Command, matches: &clap::ArgMatches) {
    let Some((name, sub)) = matches.subcommand() else {
        return;
    };
    let Some(sub_cmd) = cmd.find_subcommand(name) else {
        return;
    };
    let mut given = BTreeMap::new();
    for arg in sub_cmd.get_arguments() {
        let id = arg.get_id().as_str();
        if sub.value_source(id) != Some(clap::parser::ValueSource::CommandLine) {
            continue;
        }
        let key = arg
            .get_long()
            .map(|l| format!("--{l}"))
            .unwrap_or_else(|| id.to_string());
        let raw: Vec<String> = sub
            .get_raw(id)
            .map(|vals| {
                vals.map(|v| v.to_string_lossy().into_owned())
                    .collect::<Vec<_>>()
            })
            .unwrap_or_default();
        let value = if !arg.get_action().takes_values() {
            serde_json::Value::Bool(true)
        } else if raw.len() == 1 {
            serde_json::Value::String(raw[0].clone())
        } else {
            serde_json::Value::from(raw)
        };
        given.insert(key, value);
    }
    let _ = GIVEN.set((name.to_string(), given));
}

/// A length in both units: relative to the mean edge length `h`, and absolute (mesh units).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Length {
    /// In multiples of `h`.
    pub h: f64,
    /// In the mesh's units.
    pub absolute: f64,
}

impl Length {
    /// A length of `rel` times `h`.
    pub fn of(rel: f64, h: f64) -> Length {
        Length {
            h: rel,
            absolute: rel * h,
        }
    }
}

/// The common head of every report.
#[derive(Debug, Clone, Serialize)]
pub struct Head {
    /// The crease version that wrote the report.
    pub crease_version: &'static str,
    /// The subcommand.
    pub command: String,
    /// Input files, as given.
    pub inputs: Vec<String>,
    /// Output files, as given.
    pub outputs: Vec<String>,
    /// Options typed on the command line (long names, values as typed).
    pub options_given: BTreeMap<String, serde_json::Value>,
}

impl Head {
    /// The head for a run reading `inputs` and writing `outputs`.
    pub fn new(inputs: &[&Path], outputs: &[&Path]) -> Head {
        let (command, given) = GIVEN.get().cloned().unwrap_or_default();
        Head {
            crease_version: env!("CARGO_PKG_VERSION"),
            command,
            inputs: inputs.iter().map(|p| p.display().to_string()).collect(),
            outputs: outputs.iter().map(|p| p.display().to_string()).collect(),
            options_given: given,
        }
    }
}

/// A report: the [`Head`] followed by the command's own fields.
#[derive(Debug, Serialize)]
pub struct WithHead<'a, T: Serialize> {
    /// The common head.
    #[serde(flatten)]
    pub head: Head,
    /// The command's fields.
    #[serde(flatten)]
    pub body: &'a T,
}

/// Serialises `body` behind the head, pretty-printed with a final newline.
///
/// # Errors
/// Only if `body` cannot be serialised.
pub fn to_json<T: Serialize>(head: Head, body: &T) -> anyhow::Result<String> {
    let mut s = serde_json::to_string_pretty(&WithHead { head, body })?;
    s.push('\n');
    Ok(s)
}

/// Writes the report atomically to `path`.
///
/// # Errors
/// The writer's error, naming `path`.
pub fn write(path: &Path, json: &str) -> anyhow::Result<()> {
    crease::mesh::io::write_atomically(path, |w| w.write_all(json.as_bytes()))?;
    Ok(())
}
