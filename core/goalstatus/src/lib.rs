//! The actionlib_msgs/GoalStatus codes: where an action server says a goal stands. The move_base client
//! (`goaldispatch`) reads them and the simulated move_base server (`basesim`) writes them, so both take them
//! from here.

#![warn(missing_docs)]

/// actionlib_msgs/GoalStatus codes: where the server says a goal stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GoalState {
    /// Received, not yet processed (0).
    Pending = 0,
    /// Being processed (1).
    Active = 1,
    /// Ended by a cancel request or a newer goal after it started (2).
    Preempted = 2,
    /// Ended at its goal (3).
    Succeeded = 3,
    /// Ended because the server could not reach it (4).
    Aborted = 4,
    /// Refused without being processed (5).
    Rejected = 5,
    /// Being cancelled after it started (6).
    Preempting = 6,
    /// Being cancelled before it started (7).
    Recalling = 7,
    /// Cancelled before it started (8).
    Recalled = 8,
    /// Unknown to the server (9; actionlib clients use it, servers do not send it).
    Lost = 9,
}

impl GoalState {
    /// The state of a GoalStatus code; `None` for a code actionlib does not define.
    pub fn from_code(code: u8) -> Option<GoalState> {
        use GoalState::*;
        [
            Pending, Active, Preempted, Succeeded, Aborted, Rejected, Preempting, Recalling,
            Recalled, Lost,
        ]
        .get(code as usize)
        .copied()
    }

    /// Whether the goal is over.
    pub fn is_terminal(self) -> bool {
        use GoalState::*;
        matches!(
            self,
            Preempted | Succeeded | Aborted | Rejected | Recalled | Lost
        )
    }
}

#[cfg(test)]
mod tests {
    use super::GoalState;

    #[test]
    fn every_code_maps_to_its_state_and_back() {
        for code in 0..=9u8 {
            assert_eq!(GoalState::from_code(code).map(|s| s as u8), Some(code));
        }
        assert_eq!(GoalState::from_code(10), None);
        assert_eq!(GoalState::from_code(255), None);
    }

    #[test]
    fn only_the_final_states_are_terminal() {
        let terminal: Vec<u8> = (0..=9u8)
            .filter(|c| GoalState::from_code(*c).unwrap().is_terminal())
            .collect();
        assert_eq!(terminal, vec![2, 3, 4, 5, 8, 9]);
    }
}
