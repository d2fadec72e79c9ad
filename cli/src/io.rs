//! Input and output shared by every command: CSV columns, JSON text (a UTF-8 BOM stripped),
//! atomic output files (a temporary file in the same folder, then a rename), and robot loading
//! (a built-in name, a URDF with `--tip`/`--base`/`--hold`, or `none`).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use splice_kinematics::urdf::{UrdfOptions, load_urdf};
use splice_kinematics::{KinError, Robot};

/// Reads the named columns of a CSV file as finite numbers; errors name the file, line and
/// column.
pub(crate) fn read_columns(path: &Path, names: &[&str]) -> Result<Vec<Vec<f64>>> {
    let mut rdr =
        csv::Reader::from_path(path).with_context(|| format!("opening {}", path.display()))?;
    let headers = rdr
        .headers()
        .with_context(|| format!("reading the header of {}", path.display()))?
        .clone();
    if headers.iter().all(|h| h.trim().is_empty()) {
        bail!(
            "{} is empty: expected a header row naming the columns {}",
            path.display(),
            names.join(", ")
        );
    }
    let mut idx = Vec::with_capacity(names.len());
    for name in names {
        match headers
            .iter()
            .position(|h| h.trim_start_matches('\u{feff}').trim() == *name)
        {
            Some(i) => idx.push(i),
            None => bail!(
                "column '{name}' not in {} (columns: {})",
                path.display(),
                headers.iter().collect::<Vec<_>>().join(", ")
            ),
        }
    }
    let mut cols = vec![Vec::new(); names.len()];
    for (row, rec) in rdr.records().enumerate() {
        let line = row + 2;
        let rec = rec.with_context(|| format!("{} line {line}", path.display()))?;
        for ((col, &i), name) in cols.iter_mut().zip(&idx).zip(names) {
            let field = rec.get(i).unwrap_or("").trim();
            let v: f64 = field.parse().with_context(|| {
                format!(
                    "{} line {line}, column '{name}': '{field}' is not a number",
                    path.display()
                )
            })?;
            if !v.is_finite() {
                bail!(
                    "{} line {line}, column '{name}': value {v} is not finite",
                    path.display()
                );
            }
            col.push(v);
        }
    }
    if cols.first().is_none_or(Vec::is_empty) {
        bail!("{} has no data rows", path.display());
    }
    Ok(cols)
}

/// Reads a text file meant to hold JSON, without a leading UTF-8 byte-order mark.
pub(crate) fn read_json_text(path: &Path) -> Result<String> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_owned(),
        None => text,
    })
}

/// Refuses an output folder `dir` (given with `option`) that exists as something else, before
/// any work: a run that would fail at its last step writes nothing and wastes no time.
pub(crate) fn check_folder(option: &str, dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        bail!("{option} {}: exists and is not a folder", dir.display());
    }
    Ok(())
}

/// Writes `out` atomically: `write` fills a temporary file in the same folder, which is renamed
/// over `out` only if it succeeded; on any error the temporary file is removed and an existing
/// `out` stays as it was.
pub(crate) fn write_atomic(out: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let dir = out
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = out
        .file_name()
        .with_context(|| format!("{} is not a file path", out.display()))?;
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = write(&tmp).and_then(|()| Ok(std::fs::rename(&tmp, out)?));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.with_context(|| format!("writing {}", out.display()))
}

/// Writes a CSV file atomically ([`write_atomic`]) from a header and rows.
pub(crate) fn write_csv_atomic(
    out: &Path,
    header: &[String],
    rows: impl IntoIterator<Item = Vec<String>>,
) -> Result<()> {
    write_atomic(out, |tmp| {
        let mut w = csv::Writer::from_path(tmp)?;
        w.write_record(header)?;
        for row in rows {
            w.write_record(&row)?;
        }
        w.flush()?;
        Ok(())
    })
}

/// How a robot is named on the command line, and the URDF options that go with a file.
#[derive(Debug, Clone, Default)]
pub(crate) struct RobotSpec {
    /// A built-in name (`katana`, `panda`, `panda_spherized`), `none`, or a URDF path.
    pub(crate) robot: Option<String>,
    /// A URDF path given on its own (`fk --urdf`).
    pub(crate) urdf: Option<PathBuf>,
    /// URDF only: the link where the chain ends.
    pub(crate) tip: Option<String>,
    /// URDF only: the link where the chain starts.
    pub(crate) base: Option<String>,
    /// URDF only: `NAME=VALUE` holds of joints off the chain.
    pub(crate) hold: Vec<String>,
}

fn parse_hold(text: &str) -> Result<(String, f64)> {
    let (name, value) = text
        .split_once('=')
        .with_context(|| format!("--hold `{text}`: expected NAME=VALUE"))?;
    let value = value
        .trim()
        .parse::<f64>()
        .with_context(|| format!("--hold `{text}`: `{}` is not a number", value.trim()))?;
    Ok((name.trim().to_owned(), value))
}

/// Whether `--robot VALUE` names a URDF file rather than a built-in robot.
fn is_urdf_path(value: &str) -> bool {
    Path::new(value)
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
}

/// Loads the robot a [`RobotSpec`] names: `Ok(None)` for `--robot none`. `--robot FILE.urdf`
/// and `--urdf FILE` load a URDF with `--tip`/`--base`/`--hold`; these are refused with a
/// built-in robot.
pub(crate) fn load_robot(spec: &RobotSpec) -> Result<Option<Robot>> {
    let urdf_extras = spec.tip.is_some() || spec.base.is_some() || !spec.hold.is_empty();
    let path = match (&spec.robot, &spec.urdf) {
        (Some(name), None) if name.eq_ignore_ascii_case("none") => {
            if urdf_extras {
                bail!("--tip, --base and --hold choose links of a URDF: not with --robot none");
            }
            return Ok(None);
        }
        (Some(name), None) if is_urdf_path(name) => PathBuf::from(name),
        (Some(name), None) => {
            if urdf_extras {
                bail!(
                    "--tip, --base and --hold choose links of a URDF: use them with a URDF (--urdf FILE, or --robot FILE.urdf)"
                );
            }
            return Ok(Some(Robot::builtin(name).with_context(|| {
                format!("--robot {name}: not a built-in robot (katana, panda) nor a .urdf file")
            })?));
        }
        (None, Some(path)) => path.clone(),
        (Some(_), Some(_)) => bail!("give one of --robot and --urdf, not both"),
        (None, None) => bail!("no robot given"),
    };
    let options = UrdfOptions {
        tip_link: spec.tip.clone(),
        base_link: spec.base.clone(),
        branch_joint_values: spec
            .hold
            .iter()
            .map(|h| parse_hold(h))
            .collect::<Result<_>>()?,
    };
    let model = load_urdf(&path, &options).map_err(|e| {
        let hint = matches!(e, KinError::UrdfAmbiguousTip { .. })
            .then_some(" (give the chain's end with --tip LINK)")
            .unwrap_or_default();
        anyhow::Error::new(e).context(format!("loading {}{hint}", path.display()))
    })?;
    for w in &model.warnings {
        eprintln!("warning: {w}");
    }
    Ok(Some(model.robot))
}

/// Parses comma-separated numbers; errors name the option and the value's index. Non-finite
/// values pass: the library that takes them names the joint.
pub(crate) fn parse_list(option: &str, text: &str) -> Result<Vec<f64>> {
    text.split(',')
        .enumerate()
        .map(|(i, s)| {
            s.trim()
                .parse::<f64>()
                .with_context(|| format!("{option}: value {i} (`{}`) is not a number", s.trim()))
        })
        .collect()
}

/// Writes to standard output for the crate's `println!`. A closed pipe (the reader has all it
/// wants, as `head` does) ends the program at once with status 0 and no message; any other write
/// error (a full disk) is one error line and status 1. Never a panic.
pub(crate) fn print_stdout(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let result = std::io::stdout().lock().write_fmt(args);
    match result {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => {
            print_stderr(format_args!("error: writing to standard output: {e}\n"));
            std::process::exit(1)
        }
    }
}

/// Writes to standard error for the crate's `eprintln!`; a write error is ignored (there is no
/// one left to tell).
pub(crate) fn print_stderr(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let _ = std::io::stderr().lock().write_fmt(args);
}

/// A command-line parser's message on one line: the usage and "for more information" lines
/// dropped, the rest (the error, the valid values, a tip) joined, so that every failure of the
/// program is one line on standard error.
pub(crate) fn one_line(message: &str) -> String {
    let mut line = String::new();
    for part in message.lines().map(str::trim).filter(|l| {
        !l.is_empty() && !l.starts_with("Usage:") && !l.starts_with("For more information")
    }) {
        if !line.is_empty() {
            line.push_str(if line.ends_with(':') { " " } else { "; " });
        }
        line.push_str(part);
    }
    line
}

/// An error and its causes on one line, `outer: inner: …`. A cause whose text the line already
/// holds is left out: library errors quote their source (`skill file: expected value at line 1
/// column 1`), and anyhow's chain would repeat it.
pub(crate) fn error_line(err: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in err.chain() {
        let text = cause.to_string();
        if line.contains(&text) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(&text);
    }
    // a multi-line message (a parser's excerpt) stays on the one line
    line.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_parser_message_is_folded_onto_one_line() {
        let clap = "error: the following required arguments were not provided:\n  --task <TASK>\n  \
                    --out <OUT>\n\nUsage: splice demos --task <TASK> --out <OUT>\n\nFor more \
                    information, try '--help'.\n";
        assert_eq!(
            one_line(clap),
            "error: the following required arguments were not provided: --task <TASK>; --out <OUT>"
        );
    }

    #[test]
    fn a_cause_the_line_already_quotes_is_left_out() {
        let inner = anyhow::anyhow!("EOF while parsing a list at line 1 column 9");
        let err = inner
            .context("skill file: EOF while parsing a list at line 1 column 9")
            .context("skill x.json");
        assert_eq!(
            error_line(&err),
            "skill x.json: skill file: EOF while parsing a list at line 1 column 9"
        );
        let multi = anyhow::anyhow!("first\n  second\n");
        assert_eq!(error_line(&multi), "first second");
    }
}
