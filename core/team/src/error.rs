//! Why a teammate's packet was rejected, and why a team or simulation could not be set up.

/// Why a received [`TeamPacket`](crate::TeamPacket) was rejected. The receiver's state is left exactly as it
/// was; the caller logs the reason (every variant's message names the sender and the problem).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PacketError {
    /// The packet's bytes do not decode.
    #[error("packet does not decode: {0}")]
    Malformed(String),
    /// The packet claims to come from the receiver itself.
    #[error("packet from {robot}: that is this robot's own id")]
    OwnPacket {
        /// The sender id in the packet.
        robot: String,
    },
    /// The packet names a target the receiver does not search for.
    #[error("packet from {robot}: unknown target {target:?} (this robot searches for {known:?})")]
    UnknownTarget {
        /// The sender.
        robot: String,
        /// The unknown target name.
        target: String,
        /// The receiver's target list.
        known: Vec<String>,
    },
    /// The packet names the same target twice.
    #[error("packet from {robot}: target {target:?} listed twice")]
    DuplicateTarget {
        /// The sender.
        robot: String,
        /// The repeated name.
        target: String,
    },
    /// The packet's grid is not the receiver's.
    #[error(
        "packet from {robot}: grid is {got_width}x{got_height}, this robot's is {width}x{height}"
    )]
    GridSize {
        /// The sender.
        robot: String,
        /// Columns in the packet.
        got_width: u32,
        /// Rows in the packet.
        got_height: u32,
        /// The receiver's columns.
        width: usize,
        /// The receiver's rows.
        height: usize,
    },
    /// An array of the packet has the wrong length for its grid and target list.
    #[error("packet from {robot}: {what} has {got} entries, expected {expected}")]
    Length {
        /// The sender.
        robot: String,
        /// Which array.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The length the grid and target list call for.
        expected: usize,
    },
    /// A belief or action-map entry is negative, NaN or infinite.
    #[error(
        "packet from {robot}: {what} entry {index} is {value} (must be finite and non-negative)"
    )]
    BadValue {
        /// The sender.
        robot: String,
        /// `"beliefs of <target>"` or `"action_map"`.
        what: String,
        /// Index of the cell.
        index: usize,
        /// The bad value.
        value: f32,
    },
    /// A target's belief block has no mass on the receiver's free cells.
    #[error(
        "packet from {robot}: belief of target {target:?} has no mass on this robot's free cells"
    )]
    NoMass {
        /// The sender.
        robot: String,
        /// The target.
        target: String,
    },
    /// `current_target` is neither −1 nor an index into the packet's targets.
    #[error(
        "packet from {robot}: current_target {index} is not an index into its {count} targets"
    )]
    CurrentTarget {
        /// The sender.
        robot: String,
        /// The bad index.
        index: i32,
        /// Number of targets in the packet.
        count: usize,
    },
}

/// Why a team state or simulation could not be set up.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A parameter is out of range.
    #[error("{name}: {message}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// What is wrong with its value.
        message: String,
    },
    /// A packet the simulator itself made was refused (a bug, reported rather than hidden).
    #[error("simulated packet refused: {0}")]
    Packet(#[from] PacketError),
    /// An error from the visual-search crate.
    #[error(transparent)]
    Vsearch(#[from] vsearch::Error),
}

/// `Ok(())` when `ok`, else an [`Error::InvalidParameter`] naming `name`.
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
