//! The sweep CSV: one typed [`Row`] a grid point, and the one table of its columns
//! ([`COLUMNS`]: name, how a cell is written, how it is read) from which the header, the
//! writer ([`csv`]) and the reader ([`parse_line`]) are all made.
//!
//! Numbers are written as Rust prints them (shortest round trip), a missing one as an empty
//! cell; the error (if any) in double quotes with its own double quotes turned into single
//! ones; a text cell that a spreadsheet would read as a formula with a leading `'`.

use super::grid::{MAX_GRID_POINTS, Param, is_grid_id};

/// What a run of one grid point gave.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Measured {
    /// The model's largest η.
    pub(crate) max_eta_predicted: f64,
    /// 1 − max η.
    pub(crate) margin: f64,
    /// Whether the model predicts slip.
    pub(crate) predicted_slip: bool,
    /// The model's critical speed, m/s (`None`: none found).
    pub(crate) critical_speed_predicted_mps: Option<f64>,
    /// Whether the engine's wheels slipped.
    pub(crate) engine_slip: bool,
    /// The larger wheel's largest contact-point slip speed in the engine, m/s.
    pub(crate) max_slip_speed_mps: f64,
    /// The engine's final position error, m.
    pub(crate) final_position_error_m: f64,
}

/// One row of a sweep CSV: a grid point and what its run gave.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Row {
    /// The point's index in the whole grid.
    pub(crate) index: usize,
    /// Cruise speed of the point's scenario, m/s.
    pub(crate) speed_mps: f64,
    /// μ of the point's scenario.
    pub(crate) mu: f64,
    /// Payload of the point's scenario, kg.
    pub(crate) payload_kg: f64,
    /// The results, or the error the run ended with.
    pub(crate) outcome: std::result::Result<Measured, String>,
    /// The base scenario's name.
    pub(crate) scenario: String,
    /// How many points the whole grid has.
    pub(crate) grid_points: usize,
    /// The grid ([`super::Grid::id`]).
    pub(crate) grid: String,
}

impl Row {
    /// The value of `p` at this row's point.
    pub(crate) fn value(&self, p: Param) -> f64 {
        match p {
            Param::Speed => self.speed_mps,
            Param::Mu => self.mu,
            Param::Payload => self.payload_kg,
        }
    }
}

/// A row as its cells hold it: every result optional (a row holds results or an error), so
/// that one row type is written and read cell by cell.
#[derive(Debug, Clone, Default)]
struct Cells {
    index: usize,
    speed_mps: f64,
    mu: f64,
    payload_kg: f64,
    max_eta_predicted: Option<f64>,
    margin: Option<f64>,
    predicted_slip: Option<bool>,
    critical_speed_predicted_mps: Option<f64>,
    engine_slip: Option<bool>,
    max_slip_speed_mps: Option<f64>,
    final_position_error_m: Option<f64>,
    scenario: String,
    grid_points: usize,
    grid: String,
    error: Option<String>,
}

impl Cells {
    /// The cells of `r`.
    fn of(r: &Row) -> Cells {
        let m = r.outcome.as_ref().ok();
        Cells {
            index: r.index,
            speed_mps: r.speed_mps,
            mu: r.mu,
            payload_kg: r.payload_kg,
            max_eta_predicted: m.map(|m| m.max_eta_predicted),
            margin: m.map(|m| m.margin),
            predicted_slip: m.map(|m| m.predicted_slip),
            critical_speed_predicted_mps: m.and_then(|m| m.critical_speed_predicted_mps),
            engine_slip: m.map(|m| m.engine_slip),
            max_slip_speed_mps: m.map(|m| m.max_slip_speed_mps),
            final_position_error_m: m.map(|m| m.final_position_error_m),
            scenario: r.scenario.clone(),
            grid_points: r.grid_points,
            grid: r.grid.clone(),
            error: r.outcome.as_ref().err().cloned(),
        }
    }

    /// The row these cells make, once [`parse_line`] has checked every column: the index
    /// inside the grid, and the results when there is no error.
    fn into_row(self) -> std::result::Result<Row, String> {
        if self.index >= self.grid_points {
            return Err(format!(
                "index {} is outside the grid of {} points",
                self.index, self.grid_points
            ));
        }
        let outcome = match self.error {
            Some(e) => Err(e),
            None => Ok(Measured {
                max_eta_predicted: self.max_eta_predicted.ok_or(INCOMPLETE)?,
                margin: self.margin.ok_or(INCOMPLETE)?,
                predicted_slip: self.predicted_slip.ok_or(INCOMPLETE)?,
                critical_speed_predicted_mps: self.critical_speed_predicted_mps,
                engine_slip: self.engine_slip.ok_or(INCOMPLETE)?,
                max_slip_speed_mps: self.max_slip_speed_mps.ok_or(INCOMPLETE)?,
                final_position_error_m: self.final_position_error_m.ok_or(INCOMPLETE)?,
            }),
        };
        Ok(Row {
            index: self.index,
            speed_mps: self.speed_mps,
            mu: self.mu,
            payload_kg: self.payload_kg,
            outcome,
            scenario: self.scenario,
            grid_points: self.grid_points,
            grid: self.grid,
        })
    }
}

/// What [`Cells::into_row`] says of a result missing beside no error (which [`parse_line`]
/// refuses first, naming the column).
const INCOMPLETE: &str = "a result is missing";

/// What a column holds, for the checks across columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    /// The grid point and the sweep it belongs to: always given.
    Point,
    /// A run's result: given unless the row holds an error, then empty.
    Result,
    /// A result that may be empty (none found).
    OptionalResult,
    /// The error of a run that failed: empty when the row holds results.
    Error,
}

/// One column of the sweep CSV: its header name, what it holds, its cell of a row, and how a
/// cell is read (the reason it is refused follows the column's name and the cell).
struct Column {
    name: &'static str,
    role: Role,
    format: fn(&Cells) -> String,
    parse: fn(&mut Cells, &str) -> std::result::Result<(), String>,
}

/// A [`Column`] whose cell is field `$field` of [`Cells`], written by `$format` (from a
/// reference to the field) and read by `$parse` (into the field).
macro_rules! column {
    ($name:expr, $role:ident, $field:ident, $format:expr, $parse:expr) => {
        Column {
            name: $name,
            role: Role::$role,
            format: |c| $format(&c.$field),
            parse: |c, v| {
                c.$field = $parse(v)?;
                Ok(())
            },
        }
    };
}

/// The columns of a sweep CSV, in order: name, what it holds, its field, how it is written,
/// how it is read.
#[rustfmt::skip]
static COLUMNS: [Column; 15] = [
    column!("index",                        Point,          index,                        usize::to_string, whole),
    column!(Param::Speed.column(),          Point,          speed_mps,                    f64::to_string,   number),
    column!(Param::Mu.column(),             Point,          mu,                           f64::to_string,   number),
    column!(Param::Payload.column(),        Point,          payload_kg,                   f64::to_string,   number),
    column!("max_eta_predicted",            Result,         max_eta_predicted,            optional,         optional_number),
    column!("margin",                       Result,         margin,                       optional,         optional_number),
    column!("predicted_slip",               Result,         predicted_slip,               optional,         optional_flag),
    column!("critical_speed_predicted_mps", OptionalResult, critical_speed_predicted_mps, optional,         optional_number),
    column!("engine_slip",                  Result,         engine_slip,                  optional,         optional_flag),
    column!("max_slip_speed_mps",           Result,         max_slip_speed_mps,           optional,         optional_number),
    column!("final_position_error_m",       Result,         final_position_error_m,       optional,         optional_number),
    column!("scenario",                     Point,          scenario,                     text_cell,        scenario_name),
    column!("grid_points",                  Point,          grid_points,                  usize::to_string, grid_points),
    column!("grid",                         Point,          grid,                         String::clone,    grid_id),
    column!("error",                        Error,          error,                        error_cell,       error_text),
];

/// A scenario's name cell: [`text_cell`]'s quote removed, a name cosim accepts.
fn scenario_name(v: &str) -> std::result::Result<String, String> {
    let name = untext_cell(v);
    crate::scenario::check_name(name).map_err(|m| format!("is not a scenario name: {m}"))?;
    Ok(name.to_string())
}

/// The grid-size cell: a whole number within [`MAX_GRID_POINTS`].
fn grid_points(v: &str) -> std::result::Result<usize, String> {
    let n = whole(v)?;
    if n > MAX_GRID_POINTS {
        return Err(format!(
            "is above the grid limit of {MAX_GRID_POINTS} points: not a cosim sweep"
        ));
    }
    Ok(n)
}

/// The grid cell: an id as [`super::Grid::id`] writes it.
fn grid_id(v: &str) -> std::result::Result<String, String> {
    if !is_grid_id(v) {
        return Err("is not a grid as cosim writes it (speed:0.2..1/5 mu=0.3;0.4 ...)".into());
    }
    Ok(v.to_string())
}

/// The error cell of `e`: in double quotes, its own double quotes turned into single ones,
/// spreadsheet-safe; empty for no error.
fn error_cell(e: &Option<String>) -> String {
    e.as_ref().map_or(String::new(), |e| {
        format!("\"{}\"", text_cell(&e.replace('"', "'")))
    })
}

/// The error read back from its cell (`None`: empty).
fn error_text(v: &str) -> std::result::Result<Option<String>, String> {
    let quoted = v.strip_prefix('"').unwrap_or(v);
    let text = untext_cell(quoted.strip_suffix('"').unwrap_or(quoted));
    Ok((!v.is_empty()).then(|| text.to_string()))
}

/// A whole number cell.
fn whole(v: &str) -> std::result::Result<usize, String> {
    v.parse().map_err(|_| "is not a whole number".into())
}

/// A finite number cell.
fn number(v: &str) -> std::result::Result<f64, String> {
    match v.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err("is not a finite number".into()),
    }
}

/// A finite number cell, or an empty one.
fn optional_number(v: &str) -> std::result::Result<Option<f64>, String> {
    (!v.is_empty()).then(|| number(v)).transpose()
}

/// A `true`/`false` cell, or an empty one.
fn optional_flag(v: &str) -> std::result::Result<Option<bool>, String> {
    match v {
        "" => Ok(None),
        "true" => Ok(Some(true)),
        "false" => Ok(Some(false)),
        _ => Err("is not true or false".into()),
    }
}

/// An optional value's cell: empty for `None`.
fn optional<T: ToString>(v: &Option<T>) -> String {
    v.as_ref().map_or(String::new(), T::to_string)
}

/// The CSV header of a sweep: the [`COLUMNS`]' names.
pub(crate) fn header() -> String {
    COLUMNS.iter().map(|c| c.name).collect::<Vec<_>>().join(",")
}

/// The first characters that make a spreadsheet read a cell as a formula.
const FORMULA_STARTS: [char; 6] = ['=', '+', '-', '@', '\t', '\r'];

/// A text cell as spreadsheet tools expect it: one that would read as a formula gets a
/// leading `'` (read back off by [`parse_line`]).
fn text_cell(text: &str) -> String {
    if text.starts_with(FORMULA_STARTS) {
        format!("'{text}")
    } else {
        text.to_string()
    }
}

/// A text cell read back: [`text_cell`]'s leading `'` removed.
fn untext_cell(cell: &str) -> &str {
    match cell.strip_prefix('\'') {
        Some(rest) if rest.starts_with(FORMULA_STARTS) => rest,
        _ => cell,
    }
}

/// One CSV line of `r` (no line end).
fn csv_line(r: &Row) -> String {
    let cells = Cells::of(r);
    COLUMNS
        .iter()
        .map(|c| (c.format)(&cells))
        .collect::<Vec<_>>()
        .join(",")
}

/// The sweep CSV of `rows`, in their order.
pub(crate) fn csv(rows: &[Row]) -> String {
    let lines: Vec<String> = rows.iter().map(csv_line).collect();
    format!("{}\n{}\n", header(), lines.join("\n"))
}

/// Reads one CSV line back into a row: every column read as the table says (the last, the
/// error, takes the rest of the line), then the checks across columns: results or an error
/// but not both, the index inside the grid.
pub(crate) fn parse_line(line: &str) -> std::result::Result<Row, String> {
    let cells: Vec<&str> = line.splitn(COLUMNS.len(), ',').collect();
    if cells.len() != COLUMNS.len() {
        return Err(format!(
            "has {} columns, not {}",
            cells.len(),
            COLUMNS.len()
        ));
    }
    let mut row = Cells::default();
    for (c, v) in COLUMNS.iter().zip(&cells) {
        (c.parse)(&mut row, v).map_err(|why| format!("{} '{v}' {why}", c.name))?;
    }
    let failed = row.error.is_some();
    for (c, v) in COLUMNS.iter().zip(&cells) {
        match c.role {
            Role::Result | Role::OptionalResult if failed && !v.is_empty() => {
                return Err(format!(
                    "{} '{v}' is given beside an error: a row holds results or an error",
                    c.name
                ));
            }
            Role::Result if !failed && v.is_empty() => {
                return Err(format!("{} is empty", c.name));
            }
            _ => {}
        }
    }
    row.into_row()
}

/// Rows for the tests of the sweep's modules.
#[cfg(test)]
pub(crate) mod fixtures {
    use super::{Measured, Row};

    /// Row `index` of a 2-point speed grid (0.2, 0.4 m/s) of scenario `s`.
    pub(crate) fn row(index: usize, outcome: std::result::Result<Measured, String>) -> Row {
        Row {
            index,
            speed_mps: 0.2 * (index + 1) as f64,
            mu: 0.3,
            payload_kg: 0.0,
            outcome,
            scenario: "s".into(),
            grid_points: 2,
            grid: "speed:0.2..0.4/2".into(),
        }
    }

    /// Results with the model's critical speed `critical`.
    pub(crate) fn measured(critical: Option<f64>) -> Measured {
        Measured {
            max_eta_predicted: 0.1,
            margin: 0.9,
            predicted_slip: false,
            critical_speed_predicted_mps: critical,
            engine_slip: true,
            max_slip_speed_mps: 0.001,
            final_position_error_m: 0.002,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::fixtures::{measured, row};
    use super::*;

    #[test]
    fn the_header_is_the_columns_names() {
        assert_eq!(
            header(),
            "index,speed_mps,mu,payload_kg,max_eta_predicted,margin,predicted_slip,critical_speed_predicted_mps,engine_slip,max_slip_speed_mps,final_position_error_m,scenario,grid_points,grid,error"
        );
    }

    #[test]
    fn rows_are_written_as_csv_and_read_back_unchanged() {
        let rows = [
            row(0, Ok(measured(Some(1.25)))),
            row(1, Err("engine: \"bad\", really".into())),
        ];
        let text = csv(&rows);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], header());
        assert_eq!(
            lines[1],
            "0,0.2,0.3,0,0.1,0.9,false,1.25,true,0.001,0.002,s,2,speed:0.2..0.4/2,"
        );
        assert_eq!(
            lines[2],
            "1,0.4,0.3,0,,,,,,,,s,2,speed:0.2..0.4/2,\"engine: 'bad', really\""
        );
        assert_eq!(parse_line(lines[1]).unwrap(), rows[0]);
        let back = parse_line(lines[2]).unwrap();
        assert_eq!(back.outcome, Err("engine: 'bad', really".into()));
        let none = csv_line(&row(0, Ok(measured(None))));
        assert_eq!(parse_line(&none).unwrap().outcome, Ok(measured(None)));
    }

    #[test]
    fn text_cells_that_read_as_formulas_get_a_leading_quote_and_lose_it_when_read() {
        for (text, cell) in [
            ("=1+1", "'=1+1"),
            ("-x", "'-x"),
            ("@A", "'@A"),
            ("plain", "plain"),
        ] {
            assert_eq!(text_cell(text), cell);
            assert_eq!(untext_cell(cell), text);
        }
        assert_eq!(untext_cell("'quoted"), "'quoted");
    }

    #[test]
    fn malformed_rows_are_refused() {
        let good = "0,0.2,0.3,0,0.1,0.9,false,,true,0.001,0.002,s,2,speed:0.2..0.4/2,";
        assert!(parse_line(good).is_ok());
        for (line, needle) in [
            ("0,1", "has 2 columns, not 15"),
            (
                "x,0.2,0.3,0,0.1,0.9,false,,true,0.001,0.002,s,2,speed:0.2..0.4/2,",
                "index 'x' is not a whole number",
            ),
            (
                "2,0.2,0.3,0,0.1,0.9,false,,true,0.001,0.002,s,2,speed:0.2..0.4/2,",
                "index 2 is outside the grid of 2 points",
            ),
            (
                "0,nan,0.3,0,0.1,0.9,false,,true,0.001,0.002,s,2,speed:0.2..0.4/2,",
                "speed_mps 'nan' is not a finite number",
            ),
            (
                "0,,0.3,0,0.1,0.9,false,,true,0.001,0.002,s,2,speed:0.2..0.4/2,",
                "speed_mps '' is not a finite number",
            ),
            (
                "0,0.2,0.3,0,,0.9,false,,true,0.001,0.002,s,2,speed:0.2..0.4/2,",
                "max_eta_predicted is empty",
            ),
            (
                "0,0.2,0.3,0,0.1,0.9,no,,true,0.001,0.002,s,2,speed:0.2..0.4/2,",
                "predicted_slip 'no' is not true or false",
            ),
            (
                "0,0.2,0.3,0,0.1,0.9,false,,true,0.001,0.002,.s,2,speed:0.2..0.4/2,",
                "scenario '.s' is not a scenario name",
            ),
            (
                "0,0.2,0.3,0,0.1,0.9,false,,true,0.001,0.002,s,2000000,speed:0.2..0.4/2,",
                "grid_points '2000000' is above the grid limit",
            ),
            (
                "0,0.2,0.3,0,0.1,0.9,false,,true,0.001,0.002,s,2,=1+1,",
                "grid '=1+1' is not a grid",
            ),
            (
                "0,0.2,0.3,0,0.1,,,,,,,s,2,speed:0.2..0.4/2,\"e\"",
                "max_eta_predicted '0.1' is given beside an error",
            ),
            (
                "0,0.2,0.3,0,,,,1,,,,s,2,speed:0.2..0.4/2,\"e\"",
                "critical_speed_predicted_mps '1' is given beside an error",
            ),
        ] {
            let e = parse_line(line).unwrap_err();
            assert!(e.contains(needle), "{line}: {e}");
        }
    }
}
