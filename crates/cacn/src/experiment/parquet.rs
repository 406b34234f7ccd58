//! `results.parquet`: the rows of `results.csv` as typed columns, for pandas, Polars, DuckDB
//! and Spark, written from `results.csv` in row groups of [`ROW_GROUP`] rows (bounded memory).
//!
//! The types come from the declaration of [`crate::metrics::Summary`] (traced through its
//! `Deserialize` implementation), not from the values, so that every shard and every batch of
//! a version has the same schema: counts are `int64`, real numbers `double`, flags `boolean`,
//! anything else (names, `id;id` pairs) `string`; an empty cell is a null. The key columns are
//! `size`, `run` and `seed` (`int64`: seeds are below 2⁶³) and `method` (`string`). A double
//! holds the `f64` of the CSV cell exactly (the cell is its shortest round-trip form).

use std::path::Path;
use std::sync::Arc;

use arrow_array::builder::{BooleanBuilder, Float64Builder, Int64Builder, StringBuilder};
use arrow_array::{ArrayRef, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;
use parquet::schema::types::ColumnPath;

use super::ExperimentError;
use super::stream::TableReader;
use super::table::KEYS;

/// Rows per row group: a few megabytes of column buffers at 30 columns, whatever the row
/// count (the writer holds one row group, encoded, besides the one being built).
pub const ROW_GROUP: usize = 16_384;

/// The type of a column of `results.parquet`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ColumnType {
    Int,
    Real,
    Flag,
    Text,
}

impl ColumnType {
    fn arrow(self) -> DataType {
        match self {
            Self::Int => DataType::Int64,
            Self::Real => DataType::Float64,
            Self::Flag => DataType::Boolean,
            Self::Text => DataType::Utf8,
        }
    }
}

/// The type of every field of [`crate::metrics::Summary`], by name.
fn summary_types() -> Vec<(String, ColumnType)> {
    use serde_reflection::{ContainerFormat, Format, Tracer, TracerConfig};
    fn of(f: &Format) -> ColumnType {
        match f {
            Format::Option(inner) => of(inner),
            Format::Bool => ColumnType::Flag,
            Format::I8
            | Format::I16
            | Format::I32
            | Format::I64
            | Format::U8
            | Format::U16
            | Format::U32
            | Format::U64 => ColumnType::Int,
            Format::F32 | Format::F64 => ColumnType::Real,
            _ => ColumnType::Text,
        }
    }
    let mut tracer = Tracer::new(TracerConfig::default());
    if tracer
        .trace_simple_type::<crate::metrics::Summary>()
        .is_err()
    {
        return Vec::new();
    }
    let Ok(registry) = tracer.registry() else {
        return Vec::new();
    };
    match registry.get("Summary") {
        Some(ContainerFormat::Struct(fields)) => fields
            .iter()
            .map(|f| (f.name.clone(), of(&f.value)))
            .collect(),
        _ => Vec::new(),
    }
}

/// The types of the columns of `results.csv` (`header`: keys, then metrics); a metric the
/// summary does not declare is text.
pub(crate) fn column_types(header: &[String]) -> Vec<ColumnType> {
    let declared = summary_types();
    header
        .iter()
        .enumerate()
        .map(|(i, name)| match i {
            0..=2 => ColumnType::Int,
            3 => ColumnType::Text,
            _ => declared
                .iter()
                .find(|(n, _)| n == name)
                .map_or(ColumnType::Text, |(_, t)| *t),
        })
        .collect()
}

enum Builder {
    Int(Int64Builder),
    Real(Float64Builder),
    Flag(BooleanBuilder),
    Text(StringBuilder),
}

impl Builder {
    fn new(t: ColumnType) -> Self {
        match t {
            ColumnType::Int => Self::Int(Int64Builder::with_capacity(ROW_GROUP)),
            ColumnType::Real => Self::Real(Float64Builder::with_capacity(ROW_GROUP)),
            ColumnType::Flag => Self::Flag(BooleanBuilder::with_capacity(ROW_GROUP)),
            ColumnType::Text => Self::Text(StringBuilder::new()),
        }
    }

    /// Appends a cell; `Err` if it is not of the column's type.
    fn push(&mut self, cell: &str) -> Result<(), &'static str> {
        match self {
            Self::Text(b) => b.append_value(cell),
            _ if cell.is_empty() => match self {
                Self::Int(b) => b.append_null(),
                Self::Real(b) => b.append_null(),
                Self::Flag(b) => b.append_null(),
                Self::Text(_) => {}
            },
            Self::Int(b) => b.append_value(cell.parse().map_err(|_| "not an integer")?),
            Self::Real(b) => b.append_value(cell.parse().map_err(|_| "not a number")?),
            Self::Flag(b) => b.append_value(match cell {
                "true" => true,
                "false" => false,
                _ => return Err("not true or false"),
            }),
        }
        Ok(())
    }

    fn finish(&mut self) -> ArrayRef {
        match self {
            Self::Int(b) => Arc::new(b.finish()),
            Self::Real(b) => Arc::new(b.finish()),
            Self::Flag(b) => Arc::new(b.finish()),
            Self::Text(b) => Arc::new(b.finish()),
        }
    }
}

fn parquet_error(path: &Path, e: impl std::fmt::Display) -> ExperimentError {
    ExperimentError::Output {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    }
}

/// Writes `out` from the CSV table `csv` (which must start with the key columns), a row group
/// at a time.
///
/// # Errors
/// [`ExperimentError::Input`] if `csv` cannot be read or a cell is not of its column's type
/// (naming the line and column); [`ExperimentError::Output`] if `out` cannot be written.
pub(crate) fn write_parquet(csv: &Path, out: &Path) -> Result<(), ExperimentError> {
    let mut reader = TableReader::open(csv, &KEYS)?;
    let header = reader.header.clone();
    let types = column_types(&header);
    let schema = Arc::new(Schema::new(
        header
            .iter()
            .zip(&types)
            .enumerate()
            .map(|(i, (name, t))| Field::new(name, t.arrow(), i >= KEYS.len()))
            .collect::<Vec<_>>(),
    ));
    let file = std::fs::File::create(out).map_err(|source| ExperimentError::Output {
        path: out.to_path_buf(),
        source,
    })?;
    // Dictionaries only where values repeat (the method): a dictionary is held for the whole
    // row group, and for the real-valued columns it would only be given up at 1 MB.
    let props = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_dictionary_enabled(false)
        .set_column_dictionary_enabled(ColumnPath::from("method"), true)
        .set_max_row_group_row_count(Some(ROW_GROUP))
        .set_created_by(format!("cacn {}", env!("CARGO_PKG_VERSION")))
        .build();
    let mut writer = ArrowWriter::try_new(file, schema.clone(), Some(props))
        .map_err(|e| parquet_error(out, e))?;
    let mut builders: Vec<Builder> = types.iter().map(|&t| Builder::new(t)).collect();
    let mut pending = 0usize;
    let flush = |builders: &mut Vec<Builder>, writer: &mut ArrowWriter<std::fs::File>| {
        let columns: Vec<ArrayRef> = builders.iter_mut().map(Builder::finish).collect();
        let batch =
            RecordBatch::try_new(schema.clone(), columns).map_err(|e| parquet_error(out, e))?;
        writer.write(&batch).map_err(|e| parquet_error(out, e))?;
        writer.flush().map_err(|e| parquet_error(out, e))
    };
    while let Some((line, rec)) = reader.next_record()? {
        for (c, (cell, b)) in rec.iter().zip(builders.iter_mut()).enumerate() {
            b.push(cell).map_err(|why| {
                ExperimentError::input(
                    Some(csv.to_path_buf()),
                    format!("line {line}: `{}` is `{cell}`: {why}", header[c]),
                )
            })?;
        }
        pending += 1;
        if pending == ROW_GROUP {
            flush(&mut builders, &mut writer)?;
            pending = 0;
        }
    }
    if pending > 0 {
        flush(&mut builders, &mut writer)?;
    }
    writer.close().map_err(|e| parquet_error(out, e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::PARQUET_FILE;
    use arrow_array::{Array, BooleanArray, Float64Array, Int64Array, StringArray};
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

    /// Every cell of a Parquet file as the text `results.csv` holds for it.
    fn cells(path: &Path) -> Vec<Vec<String>> {
        let file = std::fs::File::open(path).unwrap();
        let reader = ParquetRecordBatchReaderBuilder::try_new(file)
            .unwrap()
            .build()
            .unwrap();
        let mut rows = Vec::new();
        for batch in reader {
            let batch = batch.unwrap();
            for r in 0..batch.num_rows() {
                let row = batch
                    .columns()
                    .iter()
                    .map(|col| {
                        if col.is_null(r) {
                            return String::new();
                        }
                        let any = col.as_any();
                        if let Some(a) = any.downcast_ref::<Int64Array>() {
                            a.value(r).to_string()
                        } else if let Some(a) = any.downcast_ref::<Float64Array>() {
                            super::super::table::number(a.value(r))
                        } else if let Some(a) = any.downcast_ref::<BooleanArray>() {
                            a.value(r).to_string()
                        } else {
                            let a = any.downcast_ref::<StringArray>().unwrap();
                            a.value(r).to_string()
                        }
                    })
                    .collect();
                rows.push(row);
            }
        }
        rows
    }

    #[test]
    fn parquet_rows_equal_csv_rows() {
        let spec = super::super::BatchSpec {
            sizes: vec![3, 5],
            runs: 3,
            methods: vec!["degree".into(), "none".into()],
            ..super::super::BatchSpec::default()
        };
        let dir = std::env::temp_dir().join(format!("cacn-parquet-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let results = super::super::run_batch(&spec, &|_| {}).unwrap();
        super::super::write_batch(&dir, &spec, &results).unwrap();
        let text = std::fs::read_to_string(dir.join("results.csv")).unwrap();
        let mut csv = csv::Reader::from_reader(text.as_bytes());
        let want: Vec<Vec<String>> = csv
            .records()
            .map(|r| r.unwrap().iter().map(String::from).collect())
            .collect();
        let got = cells(&dir.join(PARQUET_FILE));
        assert_eq!(got.len(), 12);
        assert_eq!(got, want);
        // Written again from the same rows, the file is the same to the byte.
        let first = std::fs::read(dir.join(PARQUET_FILE)).unwrap();
        let again = dir.join("again.parquet");
        write_parquet(&dir.join("results.csv"), &again).unwrap();
        assert_eq!(std::fs::read(&again).unwrap(), first);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn columns_are_typed_from_the_summary_declaration() {
        let header: Vec<String> = KEYS
            .iter()
            .map(|s| s.to_string())
            .chain(super::super::metric_columns())
            .collect();
        let types = column_types(&header);
        let at = |name: &str| types[header.iter().position(|h| h == name).unwrap()];
        assert_eq!(at("seed"), ColumnType::Int);
        assert_eq!(at("method"), ColumnType::Text);
        assert_eq!(at("los_events"), ColumnType::Int);
        assert_eq!(at("extra_time_s"), ColumnType::Real);
        assert_eq!(at("ipr"), ColumnType::Real); // Option<f64>
        assert_eq!(at("min_separation_pair"), ColumnType::Text);
        assert_eq!(at("scenario"), ColumnType::Text);
    }
}
