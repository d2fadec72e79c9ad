//! Reading and writing demonstrations in the design's CSV format.
//!
//! ```text
//! demo1.csv              t,q0,q1,…            one row per sample (seconds, radians / metres)
//! demo1.objects.json     {"objects": [{"name": "cup", "position": [x, y, z],
//!                                       "rotation_rpy": [r, p, y]}, …]}   (optional)
//! ```
//! Instead of the sidecar, objects may be columns `obj.<name>.x`, `obj.<name>.y`, `obj.<name>.z`
//! (a prefix of the three axes: 1-, 2- or 3-D positions) whose values on the first data row are
//! the object's start position; later rows of those columns are ignored (the writer repeats the
//! value so the file stays rectangular). Such columns are not channels. Giving objects both ways
//! is an error. A UTF-8 byte-order mark at the start of either file is accepted, as spreadsheet
//! programs write one. Fields are trimmed of surrounding whitespace.
//!
//! Numbers are written in Rust's shortest round-trip form, so writing and reading back gives the
//! same demonstration bit for bit.

use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{Demonstration, SceneObject};
use crate::error::{DemoError, Location, Result};

/// Where [`Demonstration::write`] puts the objects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ObjectStorage {
    /// In the sidecar `<stem>.objects.json` (any dimension, orientations kept).
    #[default]
    Sidecar,
    /// In `obj.<name>.x/.y/.z` columns (positions of dimension ≤ 3, no orientation).
    Columns,
}

/// The sidecar file's top level.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectsFile {
    objects: Vec<SceneObject>,
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// The sidecar of a demonstration CSV: `dir/demo1.csv` → `dir/demo1.objects.json`.
pub fn sidecar_path(csv: &Path) -> PathBuf {
    csv.with_extension("objects.json")
}

fn strip_bom(bytes: &[u8]) -> &[u8] {
    bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes)
}

/// What one CSV column holds.
enum Column {
    Time,
    Channel(usize),
    Object { object: usize, axis: usize },
}

impl Demonstration {
    /// Reads a demonstration CSV and, if it exists, its sidecar `<stem>.objects.json`. The path
    /// (as given) becomes the [`source`](Demonstration::source) in messages.
    ///
    /// # Errors
    /// [`DemoError::Io`] if a file cannot be read, and everything [`Demonstration::parse`] reports.
    pub fn read(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let io = |source| DemoError::Io {
            path: path.to_owned(),
            source,
        };
        let csv = fs::read(path).map_err(io)?;
        let sidecar_file = sidecar_path(path);
        let sidecar = match fs::read(&sidecar_file) {
            Ok(bytes) => Some(bytes),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(source) => {
                return Err(DemoError::Io {
                    path: sidecar_file,
                    source,
                });
            }
        };
        Self::parse(path.display().to_string(), &csv, sidecar.as_deref())
    }

    /// Parses a demonstration from the bytes of its CSV and, optionally, its objects JSON.
    ///
    /// # Errors
    /// [`DemoError::Csv`], [`DemoError::Json`], [`DemoError::MissingTimeColumn`],
    /// [`DemoError::ObjectColumn`], [`DemoError::ObjectsTwice`], and per row (at a
    /// [`Location::Line`] of the file) [`DemoError::RowLength`], [`DemoError::Parse`],
    /// [`DemoError::NonFinite`], [`DemoError::TimeNotIncreasing`]; plus the checks of
    /// [`Demonstration::new`].
    ///
    /// # Examples
    /// ```
    /// use splice_lfd::demo::Demonstration;
    /// use splice_lfd::{DemoError, Location};
    ///
    /// let csv = "t,x,obj.goal.x,obj.goal.y\n0,1.0,0,0\n0.1,0.5,,\n0.2,0.0,,\n";
    /// let demo = Demonstration::parse("in-memory", csv.as_bytes(), None)?;
    /// assert_eq!(demo.channel_names(), &["x".to_string()]);
    /// assert_eq!(demo.object("goal").unwrap().position, vec![0.0, 0.0]);
    ///
    /// let bad = "t,x\n0,1\n0,2\n";
    /// match Demonstration::parse("bad.csv", bad.as_bytes(), None) {
    ///     Err(DemoError::TimeNotIncreasing { at: Location::Line(3), .. }) => {}
    ///     other => panic!("unexpected {other:?}"),
    /// }
    /// # Ok::<(), DemoError>(())
    /// ```
    pub fn parse(source: impl Into<String>, csv: &[u8], sidecar: Option<&[u8]>) -> Result<Self> {
        let source: String = source.into();
        let csv_err = |e| DemoError::Csv {
            demo: source.clone(),
            source: e,
        };
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(strip_bom(csv));
        let header: Vec<String> = reader
            .headers()
            .map_err(csv_err)?
            .iter()
            .map(str::to_owned)
            .collect();
        let first = header.first().map(String::as_str).unwrap_or("");
        if first != "t" {
            return Err(DemoError::MissingTimeColumn {
                demo: source,
                found: first.to_owned(),
            });
        }
        let (columns, channel_names, object_names) = classify(&source, &header)?;
        if !object_names.is_empty() && sidecar.is_some() {
            return Err(DemoError::ObjectsTwice { demo: source });
        }

        let mut times = Vec::new();
        let mut lines = Vec::new();
        let mut channels = vec![Vec::new(); channel_names.len()];
        let mut positions = vec![[None::<f64>; 3]; object_names.len()];
        for record in reader.records() {
            let record = record.map_err(csv_err)?;
            let line = record.position().map_or(0, csv::Position::line);
            let at = Location::Line(line);
            if record.len() != header.len() {
                return Err(DemoError::RowLength {
                    demo: source,
                    at,
                    expected: header.len(),
                    got: record.len(),
                });
            }
            let first_row = times.is_empty();
            for (field, (column, name)) in record.iter().zip(columns.iter().zip(&header)) {
                let number = || {
                    field.parse::<f64>().map_err(|_| DemoError::Parse {
                        demo: source.clone(),
                        at,
                        column: name.clone(),
                        text: field.to_owned(),
                    })
                };
                match *column {
                    Column::Time => times.push(number()?),
                    Column::Channel(c) => channels[c].push(number()?),
                    Column::Object { object, axis } if first_row => {
                        let value = number()?;
                        if !value.is_finite() {
                            return Err(DemoError::NonFinite {
                                demo: source,
                                at,
                                column: name.clone(),
                                value,
                            });
                        }
                        positions[object][axis] = Some(value);
                    }
                    Column::Object { .. } => {}
                }
            }
            lines.push(line);
        }

        let objects = match sidecar {
            Some(bytes) => {
                let file: ObjectsFile =
                    serde_json::from_slice(strip_bom(bytes)).map_err(|e| DemoError::Json {
                        demo: source.clone(),
                        source: e,
                    })?;
                file.objects
            }
            None => object_names
                .into_iter()
                .zip(positions)
                .map(|(name, axes)| {
                    SceneObject::at(&name, &axes.into_iter().flatten().collect::<Vec<_>>())
                })
                .collect(),
        };
        let demo = Demonstration {
            source,
            times,
            channel_names,
            channels,
            objects,
        };
        demo.validate(&|k| Location::Line(lines[k]))?;
        Ok(demo)
    }

    /// The CSV text and, for [`ObjectStorage::Sidecar`] with at least one object, the sidecar
    /// JSON text of this demonstration.
    ///
    /// # Errors
    /// [`DemoError::ObjectNotColumnar`] for [`ObjectStorage::Columns`] and an object with more
    /// than 3 coordinates or an orientation; [`DemoError::Csv`] or [`DemoError::Json`] if a writer fails.
    pub fn to_csv(&self, objects: ObjectStorage) -> Result<(String, Option<String>)> {
        let csv_err = |e| DemoError::Csv {
            demo: self.source.clone(),
            source: e,
        };
        let columnar = objects == ObjectStorage::Columns;
        if columnar {
            for o in &self.objects {
                let reason = if o.position.len() > 3 {
                    Some("more than 3 coordinates")
                } else if o.orientation().is_given() {
                    Some("it has an orientation")
                } else {
                    None
                };
                if let Some(reason) = reason {
                    return Err(DemoError::ObjectNotColumnar {
                        demo: self.source.clone(),
                        object: o.name.clone(),
                        reason,
                    });
                }
            }
        }
        let mut header = vec!["t".to_owned()];
        header.extend(self.channel_names.iter().cloned());
        let mut object_values = Vec::new();
        if columnar {
            for o in &self.objects {
                for (axis, v) in AXES.iter().zip(&o.position) {
                    header.push(format!("obj.{}.{axis}", o.name));
                    object_values.push(format!("{v:?}"));
                }
            }
        }
        let mut writer = csv::Writer::from_writer(Vec::new());
        writer.write_record(&header).map_err(csv_err)?;
        let mut row = Vec::with_capacity(header.len());
        for k in 0..self.len() {
            row.clear();
            row.push(format!("{:?}", self.times[k]));
            row.extend(self.channels.iter().map(|c| format!("{:?}", c[k])));
            row.extend(object_values.iter().cloned());
            writer.write_record(&row).map_err(csv_err)?;
        }
        let bytes = writer
            .into_inner()
            .map_err(|e| csv_err(csv::Error::from(e.into_error())))?;
        let text = String::from_utf8_lossy(&bytes).into_owned();
        let sidecar = if columnar || self.objects.is_empty() {
            None
        } else {
            let file = ObjectsFile {
                objects: self.objects.clone(),
            };
            Some(
                serde_json::to_string_pretty(&file).map_err(|e| DemoError::Json {
                    demo: self.source.clone(),
                    source: e,
                })?,
            )
        };
        Ok((text, sidecar))
    }

    /// Writes the demonstration to `path` (and its sidecar next to it, or removes a stale sidecar
    /// when there is none to write, so reading back gives this demonstration). Each file is
    /// written to a temporary name first and renamed, so a failed write leaves no partial file.
    ///
    /// # Errors
    /// As [`Demonstration::to_csv`], and [`DemoError::Io`].
    pub fn write(&self, path: impl AsRef<Path>, objects: ObjectStorage) -> Result<()> {
        let path = path.as_ref();
        let (csv, sidecar) = self.to_csv(objects)?;
        let side = sidecar_path(path);
        match sidecar {
            Some(json) => write_atomically(&side, &json)?,
            None => match fs::remove_file(&side) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(DemoError::Io {
                        path: side,
                        source: e,
                    });
                }
                _ => {}
            },
        }
        write_atomically(path, &csv)
    }
}

/// Reads several demonstrations ([`Demonstration::read`]) and checks them as a set
/// ([`super::validate_set`]): the usual start of learning.
///
/// # Errors
/// The first error of any file, then the errors of [`super::validate_set`].
pub fn read_set<P: AsRef<Path>>(paths: &[P]) -> Result<Vec<Demonstration>> {
    let demos = paths
        .iter()
        .map(Demonstration::read)
        .collect::<Result<Vec<_>>>()?;
    super::validate_set(&demos)?;
    Ok(demos)
}

fn write_atomically(path: &Path, text: &str) -> Result<()> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    let io = |source| DemoError::Io {
        path: path.to_owned(),
        source,
    };
    fs::write(&tmp, text).map_err(io)?;
    fs::rename(&tmp, path).map_err(|e| {
        let _ = fs::remove_file(&tmp);
        io(e)
    })
}

/// Sorts the header into time, channels and object axes; returns the column kinds, the channel
/// names and the object names (in order of first appearance).
fn classify(source: &str, header: &[String]) -> Result<(Vec<Column>, Vec<String>, Vec<String>)> {
    let mut columns = vec![Column::Time];
    let mut channels = Vec::new();
    let mut objects: Vec<String> = Vec::new();
    let mut index: HashMap<String, usize> = HashMap::new();
    let mut axes_seen: Vec<[bool; 3]> = Vec::new();
    for name in &header[1..] {
        let bad = |reason| DemoError::ObjectColumn {
            demo: source.to_owned(),
            column: name.clone(),
            reason,
        };
        let Some(rest) = name.strip_prefix("obj.") else {
            columns.push(Column::Channel(channels.len()));
            channels.push(name.clone());
            continue;
        };
        let (object, axis) = rest
            .rsplit_once('.')
            .ok_or_else(|| bad("expected obj.<name>.x, .y or .z"))?;
        let axis = AXES
            .iter()
            .position(|a| *a == axis)
            .ok_or_else(|| bad("the axis must be x, y or z"))?;
        if object.is_empty() {
            return Err(bad("empty object name"));
        }
        let o = *index.entry(object.to_owned()).or_insert_with(|| {
            objects.push(object.to_owned());
            axes_seen.push([false; 3]);
            objects.len() - 1
        });
        if std::mem::replace(&mut axes_seen[o][axis], true) {
            return Err(bad("appears twice"));
        }
        columns.push(Column::Object { object: o, axis });
    }
    for (o, seen) in axes_seen.iter().enumerate() {
        let count = seen.iter().filter(|s| **s).count();
        if seen[..count].iter().any(|s| !s) {
            return Err(DemoError::ObjectColumn {
                demo: source.to_owned(),
                column: format!("obj.{}.*", objects[o]),
                reason: "the axes must be x, x and y, or x, y and z",
            });
        }
    }
    Ok((columns, channels, objects))
}
