//! Columnar simulation output.

/// Sampled time histories, one column per output quantity (SI units, radians).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    /// Column names, e.g. `t`, `x`, `theta`.
    pub names: Vec<&'static str>,
    /// Column data, `columns[j][i]` is quantity j at sample i.
    pub columns: Vec<Vec<f64>>,
}

impl Trajectory {
    /// An empty trajectory with the given columns.
    pub fn new(names: &[&'static str]) -> Self {
        Self {
            names: names.to_vec(),
            columns: vec![Vec::new(); names.len()],
        }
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

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| *n == name)
            .map(|j| self.columns[j].as_slice())
    }

    /// Row i as a vector.
    pub fn row(&self, i: usize) -> Vec<f64> {
        self.columns.iter().map(|c| c[i]).collect()
    }
}
