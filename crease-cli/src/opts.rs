//! Option values checked by the command line: each parser says the allowed range, and clap puts
//! the flag's name in front (`invalid value '5' for '--step <STEP>': must be in (0, 0.5]`).
//!
//! Every subcommand parses with negative numbers allowed as values, so `--lambda -1` reaches its
//! parser and is refused with its range, not taken for a flag.

use std::fmt::Display;

/// A usage error found after parsing (options that contradict each other or do not apply):
/// printed like a parse error and ending the command with exit status 2.
#[derive(Debug)]
pub struct Usage(pub String);

impl Display for Usage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Usage {}

/// Returns a [`Usage`] error with the formatted message.
#[macro_export]
macro_rules! usage {
    ($($t:tt)*) => {
        return Err(anyhow::Error::new($crate::opts::Usage(format!($($t)*))))
    };
}

fn number(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err("must be a finite number".into())
    }
}

/// A number `> 0`.
pub fn positive(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err("must be > 0".into())
    }
}

/// A number `>= 0`.
pub fn non_negative(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err("must be >= 0".into())
    }
}

/// A number in `[0, 1]`.
pub fn unit_interval(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err("must be in [0, 1]".into())
    }
}

/// A fraction in `(0, 1]`.
pub fn fraction(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v > 0.0 && v <= 1.0 {
        Ok(v)
    } else {
        Err("must be in (0, 1]".into())
    }
}

/// The flow's step bound, in `(0, 0.5]`.
pub fn step_bound(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v > 0.0 && v <= 0.5 {
        Ok(v)
    } else {
        Err("must be in (0, 0.5]".into())
    }
}

/// An integer `>= 1`.
pub fn count(s: &str) -> Result<usize, String> {
    match s.trim().parse::<i128>() {
        Ok(v) if v >= 1 && v <= usize::MAX as i128 => Ok(v as usize),
        Ok(_) => Err("must be an integer >= 1".into()),
        Err(_) => Err(format!("`{s}` is not an integer (expected one >= 1)")),
    }
}

/// An error chain as one line: each cause once (a cause whose text the message already holds is
/// left out), joined by `: `, line breaks folded.
pub fn one_line(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let text = cause.to_string().replace('\n', " ");
        let text = text.trim();
        if text.is_empty() || out.contains(text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(text);
    }
    out
}

/// A clap error as one line: its first line without the `error: ` prefix, and its tip if it has
/// one (the usage and `--help` lines are left out).
pub fn clap_one_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let mut parts: Vec<String> = Vec::new();
    let mut listing = false;
    for line in text.lines() {
        let l = line.trim();
        if l.is_empty() || l.starts_with("Usage:") || l.starts_with("For more information") {
            continue;
        }
        let l = l.strip_prefix("error: ").unwrap_or(l);
        // clap's advice to put `--` before a negative number does not apply: negative numbers
        // are values here.
        if l.contains("to pass '-") && l.contains("as a value, use") {
            continue;
        }
        // a line that ends in `:` introduces the indented ones after it (the missing
        // arguments): they are listed on its line
        let indented = line.starts_with(char::is_whitespace);
        match parts.last_mut() {
            Some(prev) if listing && indented => {
                if !prev.ends_with(':') {
                    prev.push(',');
                }
                prev.push(' ');
                prev.push_str(l);
                continue;
            }
            _ => {}
        }
        listing = l.ends_with(':');
        parts.push(l.to_string());
    }
    parts.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges() {
        assert_eq!(positive("2"), Ok(2.0));
        assert_eq!(positive("-1"), Err("must be > 0".into()));
        assert_eq!(positive("0"), Err("must be > 0".into()));
        assert!(positive("nan").is_err() && positive("x").is_err());
        assert_eq!(non_negative("0"), Ok(0.0));
        assert_eq!(step_bound("5"), Err("must be in (0, 0.5]".into()));
        assert_eq!(count("0"), Err("must be an integer >= 1".into()));
        assert_eq!(count("3"), Ok(3));
        assert!(fraction("0").is_err() && fraction("1").is_ok());
        assert!(unit_interval("1.5").is_err());
    }

    #[test]
    fn causes_once() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "No such file");
        let e = anyhow::Error::new(io).context("x.obj: cannot write: No such file");
        assert_eq!(one_line(&e), "x.obj: cannot write: No such file");
        let e = anyhow::anyhow!("inner").context("outer");
        assert_eq!(one_line(&e), "outer: inner");
    }

    #[test]
    fn missing_arguments_are_listed_on_the_line_that_introduces_them() {
        let cmd = || {
            clap::Command::new("t")
                .arg(clap::Arg::new("input").required(true))
                .arg(clap::Arg::new("output").long("output").required(true))
                .arg(clap::Arg::new("sigma-s").long("sigma-s"))
        };
        let e = cmd().try_get_matches_from(["t"]).unwrap_err();
        assert_eq!(
            clap_one_line(&e),
            "the following required arguments were not provided: --output <output>, <input>"
        );
        let e = cmd().try_get_matches_from(["t", "x"]).unwrap_err();
        assert_eq!(
            clap_one_line(&e),
            "the following required arguments were not provided: --output <output>"
        );
        // a tip is its own part
        let e = cmd()
            .try_get_matches_from(["t", "x", "--output", "y", "--sigma", "1"])
            .unwrap_err();
        let line = clap_one_line(&e);
        assert!(
            line.starts_with("unexpected argument '--sigma' found; tip:"),
            "{line}"
        );
    }
}
