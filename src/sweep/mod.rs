//! Parameter sweeps: a grid of cruise speeds, μ and payloads over one scenario, each point a
//! full run; the CSV of its results (one typed row a point) and the plots drawn from those
//! rows. One file a job:
//!
//! - [`grid`]: the swept parameters, their axes, the grid (a point decoded from its index),
//!   its shards (every N-th point starting at I), a point applied to the base scenario;
//! - [`run`]: a [`Sweep`] (one shard of a grid over a base scenario) and its points run on all
//!   cores, written into the output folder;
//! - [`table`]: the CSV, from one table of columns (name, how a cell is written, how it is
//!   read) that the header, the writer and the reader all use;
//! - [`merge`]: the shards' CSVs read back into one grid's rows;
//! - [`plots`] and [`critical`]: the plots and `critical.json`;
//! - [`vary`]: the command line's `--vary` read into [`grid::Axis`] values.
//!
//! The command line's `--shard` (scheduler environments included) is parsed and checked by the
//! CLI (`cli/sweep.rs`), which hands this module the [`grid::Axis`] list, a [`Grid`] and a [`Shard`].

pub(crate) mod critical;
pub(crate) mod grid;
pub(crate) mod merge;
pub(crate) mod plots;
pub(crate) mod run;
pub(crate) mod table;
pub(crate) mod vary;

pub(crate) use grid::{Grid, Param, Shard};
pub(crate) use merge::merge_shards;
pub(crate) use plots::plot;
pub(crate) use run::{MAX_SHARD_ENGINE_STEPS, Sweep, engine_slip_count};
pub(crate) use table::csv;
pub(crate) use vary::parse_axes;
