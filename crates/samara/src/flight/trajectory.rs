//! Columnar simulation output.

use crate::column::{Column, MissingColumn};

/// Sampled time histories, one column per output quantity (SI units, radians).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    /// The quantities held, in order; the first is [`Column::T`].
    pub names: Vec<Column>,
    /// Column data, `columns[j][i]` is quantity j at sample i.
    pub columns: Vec<Vec<f64>>,
}

impl Trajectory {
    /// An empty trajectory with the given columns.
    pub fn new(names: &[Column]) -> Self {
        Self {
            names: names.to_vec(),
            columns: vec![Vec::new(); names.len()],
        }
    }

    /// An empty trajectory with room for `samples` rows (at most [`Trajectory::MAX_RESERVED`]
    /// are reserved; more still fit, by growing), so a flight of known length records without
    /// copying its columns as they grow.
    pub fn with_capacity(names: &[Column], samples: usize) -> Self {
        let n = samples.min(Self::MAX_RESERVED);
        Self {
            names: names.to_vec(),
            columns: (0..names.len()).map(|_| Vec::with_capacity(n)).collect(),
        }
    }

    /// The most rows [`Trajectory::with_capacity`] reserves up front (8 MiB per column).
    pub const MAX_RESERVED: usize = 1 << 20;

    /// Room for the samples of a run of `duration_s` at `output_interval_s` that runs to the
    /// end: k dt for k = 0, 1, ... up to the end and the final state, which is one more than it
    /// records when a sample falls on the end (2 with output off).
    pub fn planned_samples(duration_s: f64, output_interval_s: f64) -> usize {
        if output_interval_s > 0.0 && duration_s.is_finite() && duration_s >= 0.0 {
            let k = (duration_s / output_interval_s).floor();
            if k < Self::MAX_RESERVED as f64 {
                return k as usize + 2;
            }
            return Self::MAX_RESERVED;
        }
        2
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// True if there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Appends one row (one value per column).
    pub fn push_row(&mut self, row: &[f64]) {
        debug_assert_eq!(row.len(), self.columns.len());
        for (c, v) in self.columns.iter_mut().zip(row) {
            c.push(*v);
        }
    }

    /// True if the trajectory holds `column`.
    pub fn has(&self, column: Column) -> bool {
        self.names.contains(&column)
    }

    /// The samples of `column`.
    ///
    /// # Errors
    /// [`MissingColumn`] if this trajectory's formulation does not output it (the reduced
    /// model has no `x`, for example).
    pub fn column(&self, column: Column) -> Result<&[f64], MissingColumn> {
        self.names
            .iter()
            .position(|n| *n == column)
            .map(|j| self.columns[j].as_slice())
            .ok_or(MissingColumn(column))
    }

    /// Column names as text, in order (for file headers).
    pub fn column_names(&self) -> Vec<&'static str> {
        self.names.iter().map(|c| c.name()).collect()
    }

    /// Row i as a vector.
    pub fn row(&self, i: usize) -> Vec<f64> {
        self.columns.iter().map(|c| c[i]).collect()
    }

    /// Keeps only the samples with t <= `t_max` (plus round-off).
    pub fn truncate_after(&mut self, t_max: f64) {
        let n = self
            .column(Column::T)
            .map_or(0, |t| t.partition_point(|&x| x <= t_max + 1e-9));
        for c in &mut self.columns {
            c.truncate(n);
        }
    }
}
