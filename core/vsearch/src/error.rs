//! The one error type of the crate; every variant says what is wrong and with which value.

use std::path::PathBuf;

/// What went wrong building a grid, a belief, a policy or a plan.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The map has no cell where a target could be.
    #[error("the {width}x{height} search grid has no free cell (every cell is an obstacle)")]
    NoFreeCell {
        /// Search-grid columns.
        width: usize,
        /// Search-grid rows.
        height: usize,
    },
    /// A kernel does not fit in the map it is extracted from.
    #[error("a {size}x{size} kernel is larger than the {width}x{height} map")]
    KernelTooLarge {
        /// Kernel side.
        size: usize,
        /// Map columns.
        width: usize,
        /// Map rows.
        height: usize,
    },
    /// A kernel side must be odd so that it has a centre.
    #[error("kernel side must be odd and at least 1, got {0}")]
    KernelSizeNotOdd(usize),
    /// A prior or belief does not sum to one.
    #[error("prior is not normalised: its values sum to {sum} (must be 1 within {tolerance})")]
    PriorNotNormalised {
        /// The sum of the values.
        sum: f64,
        /// The tolerance allowed.
        tolerance: f64,
    },
    /// A prior value is negative or not a finite number.
    #[error("prior value {value} at cell {cell} is negative or not finite")]
    PriorInvalidValue {
        /// The cell index.
        cell: usize,
        /// The bad value.
        value: f64,
    },
    /// A prior puts probability on a cell that cannot hold the target.
    #[error("prior puts probability {value} on obstacle cell {cell}")]
    PriorOnObstacle {
        /// The cell index.
        cell: usize,
        /// The value there.
        value: f64,
    },
    /// A vector's length does not match the grid.
    #[error("{what} has {got} entries, the {width}x{height} grid needs {}", width * height)]
    SizeMismatch {
        /// What the vector is.
        what: &'static str,
        /// Its length.
        got: usize,
        /// Grid columns.
        width: usize,
        /// Grid rows.
        height: usize,
    },
    /// A cell index or coordinate lies outside the grid.
    #[error("cell {cell} is outside the {width}x{height} grid")]
    CellOutside {
        /// The offending index.
        cell: usize,
        /// Grid columns.
        width: usize,
        /// Grid rows.
        height: usize,
    },
    /// A cell that must be free (a robot position, an action) is an obstacle.
    #[error("cell {0} is an obstacle")]
    CellBlocked(usize),
    /// A configuration value is out of range.
    #[error("invalid {name}: {message}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Why it is invalid.
        message: String,
    },
    /// A policy file could not be read, written or parsed.
    #[error("{path}: {message}")]
    PolicyFile {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

/// Shorthand for an [`Error::InvalidParameter`] unless `ok`.
pub(crate) fn check(
    ok: bool,
    name: &'static str,
    message: impl FnOnce() -> String,
) -> Result<(), Error> {
    if ok {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            name,
            message: message(),
        })
    }
}
