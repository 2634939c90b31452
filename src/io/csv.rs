//! Comma-separated tables of numbers: the one reader and writer of the CSV files the library
//! and the command line read and write (a scenario's torque table, an engine's pressure trace,
//! the signal commands' inputs and outputs, the recorded channels of a transient).

use std::fmt::Write as _;

/// Why CSV text could not be read as a table. Lines are numbered from 1.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CsvError {
    /// No header line where one is needed.
    #[error("the file is empty (a header line is needed)")]
    NoHeader,
    /// A row with another number of fields than the first line.
    #[error("line {line}: expected {expected} fields, found {found}")]
    Fields {
        /// Line number.
        line: usize,
        /// Fields of the first line.
        expected: usize,
        /// Fields of this line.
        found: usize,
    },
    /// A field that is not a finite number.
    #[error("line {line}: column '{column}': '{text}' is not a finite number")]
    Number {
        /// Line number.
        line: usize,
        /// The column's name (its number from 1 when there is no header).
        column: String,
        /// The field as written.
        text: String,
    },
}

/// Whether the text starts with a line of column names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Header {
    /// The first line names the columns.
    Required,
    /// The first line names the columns when it is not a row of numbers.
    Optional,
}

/// A table read from CSV text: blank lines and lines starting with `#` are skipped, every
/// row has as many fields as the first line.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names, in file order (empty when the text had none).
    pub header: Vec<String>,
    /// The rows, each with the number of the line it was read from.
    pub rows: Vec<(usize, Vec<f64>)>,
}

impl Table {
    /// Reads CSV `text`.
    pub fn parse(text: &str, header: Header) -> Result<Table, CsvError> {
        fn fields(line: &str) -> Vec<&str> {
            line.split(',').map(str::trim).collect()
        }
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'))
            .peekable();
        let names = match lines.peek() {
            None if header == Header::Required => return Err(CsvError::NoHeader),
            None => Vec::new(),
            Some(&(_, first)) => {
                let first = fields(first);
                let numeric = first.iter().all(|f| f.parse::<f64>().is_ok());
                if header == Header::Required || !numeric {
                    lines.next();
                    first.into_iter().map(str::to_string).collect()
                } else {
                    Vec::new()
                }
            }
        };
        let mut width = (!names.is_empty()).then_some(names.len());
        let mut rows = Vec::new();
        for (line, text) in lines {
            let cells = fields(text);
            let expected = *width.get_or_insert(cells.len());
            if cells.len() != expected {
                return Err(CsvError::Fields {
                    line,
                    expected,
                    found: cells.len(),
                });
            }
            let row = cells
                .iter()
                .enumerate()
                .map(|(k, cell)| {
                    cell.parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| CsvError::Number {
                            line,
                            column: names.get(k).cloned().unwrap_or_else(|| (k + 1).to_string()),
                            text: cell.to_string(),
                        })
                })
                .collect::<Result<Vec<f64>, _>>()?;
            rows.push((line, row));
        }
        Ok(Table {
            header: names,
            rows,
        })
    }

    /// The values of column `index`, in row order.
    pub fn column(&self, index: usize) -> Vec<f64> {
        self.rows.iter().map(|(_, r)| r[index]).collect()
    }

    /// The index of the column called `name`.
    pub fn position(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }
}

/// Writes `header` and the rows of `columns` (of equal length) as CSV, each number as Rust
/// prints it (the shortest text that reads back to the same `f64`).
pub fn write_columns(
    out: &mut dyn std::io::Write,
    header: &[String],
    columns: &[&[f64]],
) -> std::io::Result<()> {
    let rows = columns.first().map_or(0, |c| c.len());
    write_rows(
        out,
        header,
        (0..rows).map(|r| columns.iter().map(move |c| c[r])),
    )
}

/// Writes a transient's recorded channels as CSV (the `driveline transient --output` file).
pub fn write_recording(
    out: &mut dyn std::io::Write,
    recording: &crate::transient::Recording,
) -> std::io::Result<()> {
    write_rows(
        out,
        &recording.columns,
        recording.rows.iter().map(|r| r.iter().copied()),
    )
}

/// Writes `header` and `rows` as CSV, one line at a time.
pub fn write_rows<R: IntoIterator<Item = f64>>(
    out: &mut dyn std::io::Write,
    header: &[String],
    rows: impl IntoIterator<Item = R>,
) -> std::io::Result<()> {
    writeln!(out, "{}", header.join(","))?;
    let mut line = String::new();
    for row in rows {
        line.clear();
        for (i, v) in row.into_iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            let _ = write!(line, "{v}");
        }
        writeln!(out, "{line}")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_optional_header_is_told_from_a_row_of_numbers() {
        let named = Table::parse(
            "# torque table\ntime, torque\n0, 1\n\n0.5,2\n",
            Header::Optional,
        )
        .unwrap();
        assert_eq!(named.header, ["time", "torque"]);
        assert_eq!(named.rows, vec![(3, vec![0.0, 1.0]), (5, vec![0.5, 2.0])]);
        let bare = Table::parse("0,1\n1,3\n", Header::Optional).unwrap();
        assert!(bare.header.is_empty());
        assert_eq!(bare.column(1), [1.0, 3.0]);
    }

    #[test]
    fn bad_rows_name_their_line_and_column() {
        let e = Table::parse("a,b\n1,2\n3\n", Header::Required).unwrap_err();
        assert_eq!(e.to_string(), "line 3: expected 2 fields, found 1");
        let e = Table::parse("a,b\n1,2\n3,nan\n", Header::Required).unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 3: column 'b': 'nan' is not a finite number"
        );
        let e = Table::parse("1,2\n3,x\n", Header::Optional).unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 2: column '2': 'x' is not a finite number"
        );
        assert_eq!(
            Table::parse("\n# nothing\n", Header::Required),
            Err(CsvError::NoHeader)
        );
    }

    #[test]
    fn written_numbers_read_back_bit_for_bit() {
        let (a, b) = ([0.1, 1.0 / 3.0], [-2.5e-300, 7.0]);
        let mut bytes = Vec::new();
        write_columns(&mut bytes, &["a".into(), "b".into()], &[&a, &b]).unwrap();
        let text = String::from_utf8(bytes).unwrap();
        assert_eq!(text.lines().next(), Some("a,b"));
        let table = Table::parse(&text, Header::Required).unwrap();
        assert_eq!(table.column(0), a);
        assert_eq!(table.column(1), b);
    }
}
