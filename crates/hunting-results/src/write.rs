//! Atomic writers: every whole-file output of a run or a report is written to a temporary
//! file beside its target, synced, and renamed into place, so that a reader (or a crash)
//! never sees half a file and results already on disk are never damaged by a failed write.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use polars::prelude::*;
use serde::Serialize;

use crate::ResultsError;

/// A temporary name beside `path` for a write-and-rename: hidden, and with the process id in
/// it, so that two processes writing the same file (an array task and its re-run on another
/// node of a shared file system) never write into each other's temporary file.
fn tmp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// Writes `path` through a temporary file: `fill` writes the content.
fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut File) -> Result<(), ResultsError>,
) -> Result<(), ResultsError> {
    let tmp = tmp_path(path);
    let write_err = |p: &Path| {
        let p = p.to_path_buf();
        move |source| ResultsError::Write { path: p, source }
    };
    let mut file = File::create(&tmp).map_err(write_err(&tmp))?;
    let filled = fill(&mut file).and_then(|()| file.sync_all().map_err(write_err(&tmp)));
    if let Err(e) = filled {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    drop(file);
    std::fs::rename(&tmp, path).map_err(write_err(path))
}

/// Writes `value` as pretty JSON with a final newline.
pub fn write_json_atomic<T: Serialize + ?Sized>(
    path: &Path,
    value: &T,
) -> Result<(), ResultsError> {
    let text = serde_json::to_string_pretty(value).map_err(|source| ResultsError::Serialise {
        path: path.to_path_buf(),
        what: "JSON".into(),
        source,
    })?;
    write_atomic(path, |f| {
        f.write_all(text.as_bytes())
            .and_then(|()| f.write_all(b"\n"))
            .map_err(|source| ResultsError::Write {
                path: path.to_path_buf(),
                source,
            })
    })
}

/// Writes a text file (an HTML page, for example).
pub fn write_text_atomic(path: &Path, text: &str) -> Result<(), ResultsError> {
    write_atomic(path, |f| {
        f.write_all(text.as_bytes())
            .map_err(|source| ResultsError::Write {
                path: path.to_path_buf(),
                source,
            })
    })
}

/// Writes a frame as CSV (with a header) or Parquet, by `path`'s extension.
pub fn write_frame_atomic(path: &Path, df: &DataFrame) -> Result<(), ResultsError> {
    let mut df = df.clone();
    let parquet = path.extension().is_some_and(|e| e == "parquet");
    write_atomic(path, |f| {
        let done = if parquet {
            ParquetWriter::new(f).finish(&mut df).map(|_| ())
        } else {
            CsvWriter::new(f).include_header(true).finish(&mut df)
        };
        done.map_err(|source| ResultsError::Table {
            path: path.to_path_buf(),
            source,
        })
    })
}

/// Writes named numeric columns as one CSV file through [`write_frame_atomic`], the writer of
/// the results tables (the one-car commands' `root_locus.csv`, `bifurcation.csv`, …). Columns
/// of unequal length are cut to the shortest; a name given twice is refused by polars.
pub fn write_columns_csv_atomic(
    path: &Path,
    header: &[&str],
    columns: &[&[f64]],
) -> Result<(), ResultsError> {
    let rows = columns.iter().map(|c| c.len()).min().unwrap_or(0);
    let frame: Vec<Column> = header
        .iter()
        .zip(columns)
        .map(|(name, values)| Column::new((*name).into(), &values[..rows]))
        .collect();
    let df = DataFrame::new_infer_height(frame).map_err(|source| ResultsError::Table {
        path: path.to_path_buf(),
        source,
    })?;
    write_frame_atomic(path, &df)
}

/// Writes `dir/<stem>.csv` and `dir/<stem>.parquet`.
pub fn write_table_atomic(dir: &Path, stem: &str, df: &DataFrame) -> Result<(), ResultsError> {
    for ext in ["csv", "parquet"] {
        write_frame_atomic(&dir.join(format!("{stem}.{ext}")), df)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_the_old_file_whole_and_no_temporary_behind() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.json");
        write_json_atomic(&path, &serde_json::json!({"a": 1})).unwrap();
        let before = std::fs::read_to_string(&path).unwrap();
        // A map with a non-string key cannot be serialised: the write fails before the rename.
        let bad: std::collections::BTreeMap<Vec<u8>, u8> = [(vec![1u8], 1u8)].into();
        assert!(write_json_atomic(&path, &bad).is_err());
        assert_eq!(std::fs::read_to_string(&path).unwrap(), before);
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }
}
