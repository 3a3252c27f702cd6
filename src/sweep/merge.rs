//! The shard merge: the CSVs of a sharded sweep read back into one grid's rows, checked to
//! come from one sweep, to hold each grid point once and to cover the grid.

use std::collections::BTreeMap;
use std::path::Path;

use super::table::{Row, header, parse_line};
use crate::error::{Error, Result};

/// Reads the shards' CSVs (every shard of one sweep, each once) into one grid's rows, sorted by
/// index: at least one shard must be given, and the shards must come from one sweep (one
/// scenario, one grid), hold each index exactly once, and together cover the whole grid. Each
/// row is checked as it is read, so the first bad row in the order given is the one blamed.
pub(crate) fn merge_shards(shards: &[impl AsRef<Path>]) -> Result<Vec<Row>> {
    let Some(first_file) = shards.first() else {
        return Err(Error::invalid(
            Path::new("<command line>"),
            "SHARDS",
            "give at least one shard CSV",
        ));
    };
    let mut rows: BTreeMap<usize, (Row, &Path)> = BTreeMap::new();
    // The first row read, and its file: what every other row must match.
    let mut first: Option<(Row, &Path)> = None;
    for f in shards {
        let f = f.as_ref();
        let text = read_shard(f)?;
        for row in shard_rows(f, &text) {
            let (line, r) = row?;
            match &first {
                None => first = Some((r.clone(), f)),
                Some((r0, f0)) => same_sweep(r0, f0, &r, f, line)?,
            }
            if let Some((_, f0)) = rows.get(&r.index) {
                return Err(Error::invalid(
                    f,
                    format!("row {line} index"),
                    format!(
                        "grid index {} is also in {}: a shard given twice?",
                        r.index,
                        f0.display()
                    ),
                ));
            }
            rows.insert(r.index, (r, f));
        }
    }
    let Some((r0, _)) = first else {
        return Err(Error::invalid(
            first_file.as_ref(),
            "rows",
            "the shards hold no rows",
        ));
    };
    covers_grid(r0.grid_points, |k| rows.contains_key(&k))?;
    Ok(rows.into_values().map(|(r, _)| r).collect())
}

/// The text of shard CSV `f`, refused unless its first line is a sweep's [`header`].
fn read_shard(f: &Path) -> Result<String> {
    let text = crate::error::read_text(f)?;
    if text.lines().next() != Some(header().as_str()) {
        return Err(Error::invalid(f, "header", "not a cosim sweep CSV"));
    }
    Ok(text)
}

/// The rows of shard CSV `text` (read from `f`) after its header, blank lines skipped, each
/// with its row number (the header is 1, the first row after it 2; blank lines are not
/// counted); a row that does not parse is an error blamed on its number.
fn shard_rows<'a>(f: &'a Path, text: &'a str) -> impl Iterator<Item = Result<(usize, Row)>> + 'a {
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .enumerate()
        .map(move |(k, line)| {
            let n = k + 2;
            parse_line(line)
                .map(|r| (n, r))
                .map_err(|m| Error::invalid(f, format!("row {n}"), m))
        })
}

/// Refuses row `r` (line `line` of `f`) unless it comes from the same sweep (scenario, grid
/// size, grid) as row `r0` of `f0`.
fn same_sweep(r0: &Row, f0: &Path, r: &Row, f: &Path, line: usize) -> Result<()> {
    if r0.scenario == r.scenario && r0.grid_points == r.grid_points && r0.grid == r.grid {
        return Ok(());
    }
    Err(Error::invalid(
        f,
        format!("row {line} scenario, grid_points, grid"),
        format!(
            "from scenario '{}', grid {} ({} points), but {} is from '{}', grid {} ({} points): shards of different sweeps",
            r.scenario,
            r.grid,
            r.grid_points,
            f0.display(),
            r0.scenario,
            r0.grid,
            r0.grid_points,
        ),
    ))
}

/// Refuses a grid of `n` points unless `has(k)` for every index `k`, naming how many are
/// missing and the first.
fn covers_grid(n: usize, has: impl Fn(usize) -> bool) -> Result<()> {
    let missing: Vec<usize> = (0..n).filter(|k| !has(*k)).collect();
    match missing.first() {
        None => Ok(()),
        Some(k) => Err(Error::invalid(
            Path::new("<command line>"),
            "SHARDS",
            format!(
                "{} of the {n} grid points are in no shard (the first: index {k}): a shard is missing",
                missing.len()
            ),
        )),
    }
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::*;
    use crate::sweep::table::csv;
    use crate::sweep::table::fixtures::{measured, row};

    /// A fresh folder for one test's shard files.
    fn shard_dir(test: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("cosim-sweep-{}-{test}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Writes `rows` as shard `name` in `dir`.
    fn shard(dir: &Path, name: &str, rows: &[Row]) -> PathBuf {
        let path = dir.join(name);
        std::fs::write(&path, csv(rows)).unwrap();
        path
    }

    fn merge_error(shards: &[PathBuf]) -> String {
        merge_shards(shards).unwrap_err().to_string()
    }

    #[test]
    fn no_shards_are_an_error_not_a_panic() {
        let none: [PathBuf; 0] = [];
        let e = merge_shards(&none).unwrap_err().to_string();
        assert!(e.contains("SHARDS: give at least one shard CSV"), "{e}");
    }

    #[test]
    fn shards_merge_into_one_sorted_grid() {
        let dir = shard_dir("merge");
        let r0 = row(0, Ok(measured(None)));
        let r1 = row(1, Err("failed".into()));
        let b = shard(&dir, "b.csv", std::slice::from_ref(&r1));
        let a = shard(&dir, "a.csv", std::slice::from_ref(&r0));
        assert_eq!(merge_shards(&[b, a]).unwrap(), vec![r0, r1]);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn bad_shard_sets_are_refused_with_the_reason() {
        let dir = shard_dir("refuse");
        let (r0, r1) = (row(0, Ok(measured(None))), row(1, Ok(measured(None))));
        let a = shard(&dir, "a.csv", std::slice::from_ref(&r0));
        let both = shard(&dir, "both.csv", &[r0.clone(), r1.clone()]);
        let mut other = r1.clone();
        other.scenario = "t".into();
        let other = shard(&dir, "other.csv", &[other]);
        let empty = dir.join("empty.csv");
        std::fs::write(&empty, format!("{}\n\n", header())).unwrap();
        let foreign = dir.join("foreign.csv");
        std::fs::write(&foreign, "a,b\n").unwrap();
        for (shards, needle) in [
            (
                vec![a.clone()],
                "1 of the 2 grid points are in no shard (the first: index 1)",
            ),
            (
                vec![a.clone(), both.clone()],
                "row 2 index: grid index 0 is also in",
            ),
            (
                vec![a.clone(), other],
                "row 2 scenario, grid_points, grid: from scenario 't'",
            ),
            (vec![empty.clone()], "rows: the shards hold no rows"),
            (vec![empty, foreign], "header: not a cosim sweep CSV"),
        ] {
            let e = merge_error(&shards);
            assert!(e.contains(needle), "{shards:?}: {e}");
        }
        assert_eq!(merge_shards(&[both]).unwrap(), vec![r0, r1]);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
