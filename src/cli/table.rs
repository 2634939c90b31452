//! Comma-separated tables with one header line, as the signal subcommands read and write them.

use anyhow::{Context, Result, bail};
use driveline::io::csv;
use driveline::signal::AngleHistory;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A table of numbers read from a CSV file: named columns of equal length.
pub struct Table {
    /// File it was read from, for messages.
    file: String,
    /// Column names, in file order.
    header: Vec<String>,
    /// Column values, in file order.
    columns: Vec<Vec<f64>>,
}

impl Table {
    /// Reads `path`: a header line of comma-separated names, then rows of as many numbers
    /// ([`driveline::io::csv`]).
    pub fn read(path: &Path) -> Result<Table> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("{file}: cannot read the file"))?;
        let table = csv::Table::parse(&text, csv::Header::Required)
            .with_context(|| format!("{file}: not a table of numbers"))?;
        let columns = (0..table.header.len()).map(|i| table.column(i)).collect();
        Ok(Table {
            file,
            header: table.header,
            columns,
        })
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Result<&[f64]> {
        match self.header.iter().position(|h| h == name) {
            Some(i) => Ok(&self.columns[i]),
            None => bail!(
                "{}: no column '{name}' (columns: {})",
                self.file,
                self.header.join(", ")
            ),
        }
    }

    /// The column called `name`, or when `None`, the first column other than `time_column`.
    pub fn value_column<'a>(
        &'a self,
        name: Option<&'a str>,
        time_column: &str,
    ) -> Result<(&'a str, &'a [f64])> {
        let name = match name {
            Some(name) => name,
            None => match self.header.iter().find(|h| *h != time_column) {
                Some(name) => name,
                None => bail!("{}: no column besides '{time_column}'", self.file),
            },
        };
        Ok((name, self.column(name)?))
    }
}

/// What a column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Quantity {
    /// An angle if the column name ends with "angle", else a speed.
    Auto,
    /// A speed, rad/s (integrated to the angle).
    Speed,
    /// An angle, rad.
    Angle,
}

/// The angle history of column `name` against time: a speed or an angle as `quantity` says.
pub fn history(
    time: &[f64],
    values: &[f64],
    name: &str,
    quantity: Quantity,
) -> Result<AngleHistory> {
    let is_angle = match quantity {
        Quantity::Auto => name.ends_with("angle"),
        Quantity::Speed => false,
        Quantity::Angle => true,
    };
    let history = if is_angle {
        AngleHistory::from_angle(time, values)
    } else {
        AngleHistory::from_speed(time, values)
    };
    history.with_context(|| format!("column '{name}'"))
}

/// Writes columns under `header` as CSV to `output`, or to standard output when `None`.
pub fn write(output: Option<&PathBuf>, header: &[String], columns: &[&[f64]]) -> Result<()> {
    let mut text = Vec::with_capacity(24 * columns.len() * columns.first().map_or(0, |c| c.len()));
    csv::write_columns(&mut text, header, columns)?;
    emit(output, &String::from_utf8(text)?)
}

/// Writes `text` to `output`, or to standard output when `None`.
pub fn emit(output: Option<&PathBuf>, text: &str) -> Result<()> {
    match output {
        Some(path) => std::fs::write(path, text)
            .with_context(|| format!("{}: cannot write the file", path.display())),
        None => std::io::stdout()
            .lock()
            .write_all(text.as_bytes())
            .context("cannot write to standard output"),
    }
}

/// Parses `MIN:MAX` into two numbers with MIN <= MAX.
pub fn parse_range(text: &str) -> Result<(f64, f64), String> {
    let (low, high) = text
        .split_once(':')
        .ok_or_else(|| format!("expected MIN:MAX, got '{text}'"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| format!("cannot read '{s}' as a number"))
    };
    let (low, high) = (parse(low)?, parse(high)?);
    if low > high {
        return Err(format!("MIN {low} is above MAX {high}"));
    }
    Ok((low, high))
}
