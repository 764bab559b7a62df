//! A differential-drive base that drives itself to a goal pose along a planned path.
//!
//! The base plans with [`gridmap::Costmap`] (obstacles inflated by its radius), then follows the path with a
//! pure-pursuit controller: it aims at the first path point at least `lookahead` away, turns on the spot when
//! that point is far off its heading, slows down near the goal and finally turns to the goal's heading. Its
//! pose is integrated exactly (unicycle model), so it is the simulator's ground truth. A step that would put
//! the base's centre into an occupied cell (a door closed in front of it) stops it and aborts the goal; a new
//! map replans the goal in progress.

use std::f64::consts::PI;

use gridmap::{CellClass, Costmap, OccupancyGrid, Pose2};

use crate::Error;

/// The base's physical limits and controller tolerances.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseConfig {
    /// Robot radius (m): obstacles are inflated by it.
    pub robot_radius: f64,
    /// Top forward speed (m/s).
    pub max_linear: f64,
    /// Top turning rate (rad/s).
    pub max_angular: f64,
    /// Pure-pursuit look-ahead distance (m).
    pub lookahead: f64,
    /// The goal is reached when the base is this close to it (m) ...
    pub xy_tolerance: f64,
    /// ... and its heading is within this angle of the goal's (rad).
    pub yaw_tolerance: f64,
    /// Cells at or above this occupancy (percent) are obstacles.
    pub occupied_threshold: i8,
    /// Whether unknown cells (−1) may be driven through.
    pub unknown_is_free: bool,
}

impl Default for BaseConfig {
    fn default() -> Self {
        BaseConfig {
            robot_radius: 0.2,
            max_linear: 0.5,
            max_angular: 1.5,
            lookahead: 0.3,
            xy_tolerance: 0.05,
            yaw_tolerance: 0.05,
            occupied_threshold: 65,
            unknown_is_free: false,
        }
    }
}

impl BaseConfig {
    /// Checks that every limit is finite and positive.
    pub fn validate(&self) -> Result<(), Error> {
        let positive = [
            ("max_linear", self.max_linear),
            ("max_angular", self.max_angular),
            ("lookahead", self.lookahead),
            ("xy_tolerance", self.xy_tolerance),
            ("yaw_tolerance", self.yaw_tolerance),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidConfig(format!(
                    "{name} must be finite and positive, got {v}"
                )));
            }
        }
        if !(self.robot_radius.is_finite() && self.robot_radius >= 0.0) {
            return Err(Error::InvalidConfig(format!(
                "robot_radius must be finite and ≥ 0, got {}",
                self.robot_radius
            )));
        }
        Ok(())
    }
}

/// How a goal ended.
#[derive(Clone, Debug, PartialEq)]
pub enum GoalEnd {
    /// The base stands at the goal pose.
    Reached,
    /// The goal cannot be reached (no path, or the way is blocked); the reason says why.
    Failed(String),
}

/// The goal being driven to.
#[derive(Clone, Debug)]
struct Task {
    goal: Pose2,
    path: Vec<(f64, f64)>,
    /// Index of the path point being aimed at.
    target: usize,
}

/// A simulated differential-drive base.
#[derive(Clone, Debug)]
pub struct Base {
    cfg: BaseConfig,
    costmap: Option<Costmap>,
    pose: Pose2,
    velocity: (f64, f64),
    task: Option<Task>,
}

impl Base {
    /// A base standing at `pose`, with no map yet (it cannot take goals before [`Base::set_map`]).
    pub fn new(pose: Pose2, cfg: BaseConfig) -> Result<Self, Error> {
        cfg.validate()?;
        Ok(Base {
            cfg,
            costmap: None,
            pose,
            velocity: (0.0, 0.0),
            task: None,
        })
    }

    /// The true pose.
    pub fn pose(&self) -> Pose2 {
        self.pose
    }

    /// The commanded velocity of the last step: (forward m/s, turning rad/s).
    pub fn velocity(&self) -> (f64, f64) {
        self.velocity
    }

    /// The goal being driven to, if any.
    pub fn goal(&self) -> Option<Pose2> {
        self.task.as_ref().map(|t| t.goal)
    }

    /// Whether a map has been given (goals need one).
    pub fn has_map(&self) -> bool {
        self.costmap.is_some()
    }

    /// The planned path of the goal in progress (empty when idle).
    pub fn path(&self) -> &[(f64, f64)] {
        self.task.as_ref().map_or(&[], |t| &t.path)
    }

    /// Replaces the map (doors open or close); a goal in progress is replanned, and ends as
    /// [`GoalEnd::Failed`] when the new map leaves no way to it.
    pub fn set_map(&mut self, grid: &OccupancyGrid) -> Option<GoalEnd> {
        self.costmap = Some(Costmap::new(
            grid,
            self.cfg.robot_radius,
            self.cfg.occupied_threshold,
            self.cfg.unknown_is_free,
        ));
        let goal = self.task.as_ref()?.goal;
        match self.start(goal) {
            Ok(()) => None,
            Err(why) => Some(GoalEnd::Failed(why.to_string())),
        }
    }

    /// Plans a path to `goal` and starts following it (replacing any goal in progress); on failure the base
    /// stops and the error says why.
    pub fn start(&mut self, goal: Pose2) -> Result<(), Error> {
        self.stop();
        if !(goal.x.is_finite() && goal.y.is_finite() && goal.yaw.is_finite()) {
            return Err(Error::GoalNotFinite {
                x: goal.x,
                y: goal.y,
                yaw: goal.yaw,
            });
        }
        let map = self.costmap.as_ref().ok_or(Error::NoMap)?;
        let path = map.plan((self.pose.x, self.pose.y), (goal.x, goal.y))?;
        self.task = Some(Task {
            goal,
            path,
            target: 0,
        });
        Ok(())
    }

    /// Drops the goal in progress and stands still.
    pub fn stop(&mut self) {
        self.task = None;
        self.velocity = (0.0, 0.0);
    }

    /// Advances the simulation by `dt` seconds; returns how the goal ended when it ended in this step.
    pub fn step(&mut self, dt: f64) -> Option<GoalEnd> {
        let Some(task) = self.task.as_mut() else {
            self.velocity = (0.0, 0.0);
            return None;
        };
        let cfg = &self.cfg;
        let p = self.pose;
        let (gx, gy) = (task.goal.x, task.goal.y);
        let to_goal = (gx - p.x).hypot(gy - p.y);
        let (v, w) = if to_goal <= cfg.xy_tolerance {
            let err = wrap(task.goal.yaw - p.yaw);
            if err.abs() <= cfg.yaw_tolerance {
                self.stop();
                return Some(GoalEnd::Reached);
            }
            (0.0, turn_rate(err, cfg.max_angular, dt))
        } else {
            // Aim at the first point past the look-ahead distance (the goal at the end).
            let last = task.path.len() - 1;
            while task.target < last {
                let (tx, ty) = task.path[task.target];
                if (tx - p.x).hypot(ty - p.y) >= cfg.lookahead {
                    break;
                }
                task.target += 1;
            }
            let (tx, ty) = task.path[task.target];
            let err = wrap((ty - p.y).atan2(tx - p.x) - p.yaw);
            let w = turn_rate(err, cfg.max_angular, dt);
            let v = if err.abs() > PI / 4.0 {
                0.0 // turn on the spot first
            } else {
                (cfg.max_linear * err.cos())
                    .min(to_goal / dt.max(1e-9))
                    .min(2.0 * to_goal + 0.05)
            };
            (v, w)
        };
        let next = integrate(p, v, w, dt);
        if let Some(map) = &self.costmap {
            if matches!(map.class_at(next.x, next.y), Some(CellClass::Lethal) | None) {
                self.stop();
                return Some(GoalEnd::Failed(format!(
                    "blocked by an obstacle at ({:.2}, {:.2})",
                    next.x, next.y
                )));
            }
        }
        self.pose = next;
        self.velocity = (v, w);
        None
    }
}

/// A proportional turn toward `err`, capped by the top rate and so that one step does not overshoot.
fn turn_rate(err: f64, max_angular: f64, dt: f64) -> f64 {
    (3.0 * err)
        .clamp(-max_angular, max_angular)
        .clamp(-err.abs() / dt, err.abs() / dt)
}

/// The unicycle model integrated exactly over `dt` at constant (v, w).
fn integrate(p: Pose2, v: f64, w: f64, dt: f64) -> Pose2 {
    let yaw = p.yaw + w * dt;
    let (x, y) = if w.abs() < 1e-9 {
        (p.x + v * dt * p.yaw.cos(), p.y + v * dt * p.yaw.sin())
    } else {
        (
            p.x + v / w * (yaw.sin() - p.yaw.sin()),
            p.y - v / w * (yaw.cos() - p.yaw.cos()),
        )
    };
    Pose2 {
        x,
        y,
        yaw: wrap(yaw),
    }
}

/// An angle wrapped into (−π, π].
pub fn wrap(a: f64) -> f64 {
    let a = a.rem_euclid(2.0 * PI);
    if a > PI {
        a - 2.0 * PI
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gridmap::{FREE, OCCUPIED};

    /// A 4 m × 4 m room of 0.05 m cells with walls all round and a wall across the middle from the left,
    /// leaving a 1 m passage on the right.
    fn room() -> OccupancyGrid {
        let mut g = OccupancyGrid::filled(80, 80, 0.05, FREE);
        for i in 0..80 {
            g.set(i, 0, OCCUPIED);
            g.set(i, 79, OCCUPIED);
            g.set(0, i, OCCUPIED);
            g.set(79, i, OCCUPIED);
        }
        for x in 0..60 {
            g.set(x, 40, OCCUPIED);
        }
        g
    }

    /// A base with the default limits at (1, 1) facing +x, with no map yet.
    fn base() -> Base {
        let start = Pose2 {
            x: 1.0,
            y: 1.0,
            yaw: 0.0,
        };
        Base::new(start, BaseConfig::default()).unwrap()
    }

    /// [`base`] with `grid` as its map.
    fn base_in(grid: &OccupancyGrid) -> Base {
        let mut base = base();
        base.set_map(grid);
        base
    }

    fn drive(base: &mut Base, seconds: f64) -> (Option<GoalEnd>, f64) {
        let dt = 0.05;
        let mut t = 0.0;
        while t < seconds {
            if let Some(end) = base.step(dt) {
                return (Some(end), t);
            }
            t += dt;
        }
        (None, t)
    }

    #[test]
    fn the_base_reaches_a_goal_behind_a_wall_without_touching_it() {
        let grid = room();
        let mut base = base_in(&grid);
        let goal = Pose2 {
            x: 1.0,
            y: 3.0,
            yaw: PI / 2.0,
        };
        base.start(goal).unwrap();
        let dt = 0.05;
        let map = Costmap::new(&grid, 0.0, 65, false);
        let mut t = 0.0;
        let end = loop {
            if let Some(end) = base.step(dt) {
                break end;
            }
            let p = base.pose();
            assert_eq!(map.class_at(p.x, p.y), Some(CellClass::Free), "at {p:?}");
            assert!(base.velocity().0 <= 0.5 + 1e-9);
            t += dt;
            assert!(t < 60.0, "still driving after 60 s at {p:?}");
        };
        assert_eq!(end, GoalEnd::Reached);
        let p = base.pose();
        assert!((p.x - 1.0).hypot(p.y - 3.0) <= 0.05 + 1e-9, "{p:?}");
        assert!(wrap(p.yaw - PI / 2.0).abs() <= 0.05 + 1e-9, "{p:?}");
        // Round the wall's end at x = 3 m: at least 2 × 2.1 m of travel at 0.5 m/s.
        assert!(t > 8.0, "{t}");
        assert_eq!(base.velocity(), (0.0, 0.0));
        assert!(base.goal().is_none());
    }

    #[test]
    fn unreachable_goals_and_goals_without_a_map_fail_with_a_reason() {
        let mut base = base();
        let err = base
            .start(Pose2 {
                x: 2.0,
                y: 1.0,
                yaw: 0.0,
            })
            .unwrap_err();
        assert!(matches!(err, Error::NoMap), "{err}");
        base.set_map(&room());
        let err = base
            .start(Pose2 {
                x: 1.0,
                y: 2.0,
                yaw: 0.0,
            })
            .unwrap_err();
        assert!(err.to_string().contains("obstacle"), "{err}");
        let err = base
            .start(Pose2 {
                x: 9.0,
                y: 2.0,
                yaw: 0.0,
            })
            .unwrap_err();
        assert!(err.to_string().contains("outside the map"), "{err}");
        let err = base
            .start(Pose2 {
                x: f64::NAN,
                y: 2.0,
                yaw: 0.0,
            })
            .unwrap_err();
        assert!(err.to_string().contains("not finite"), "{err}");
        assert_eq!(base.step(0.05), None);
        assert_eq!(
            base.pose(),
            Pose2 {
                x: 1.0,
                y: 1.0,
                yaw: 0.0
            }
        );
    }

    #[test]
    fn closing_the_passage_replans_and_fails_the_goal() {
        let mut grid = room();
        let mut base = base_in(&grid);
        base.start(Pose2 {
            x: 1.0,
            y: 3.0,
            yaw: 0.0,
        })
        .unwrap();
        assert_eq!(drive(&mut base, 1.0).0, None);
        for x in 60..80 {
            grid.set(x, 40, OCCUPIED); // the door closes
        }
        match base.set_map(&grid) {
            Some(GoalEnd::Failed(why)) => assert!(why.contains("no path"), "{why}"),
            other => panic!("expected a failed goal, got {other:?}"),
        }
        assert!(base.goal().is_none());
        assert_eq!(base.velocity(), (0.0, 0.0));
    }

    #[test]
    fn a_new_goal_replaces_the_old_one_and_stop_halts() {
        let mut base = base_in(&room());
        base.start(Pose2 {
            x: 1.0,
            y: 3.0,
            yaw: 0.0,
        })
        .unwrap();
        drive(&mut base, 1.0);
        base.start(Pose2 {
            x: 2.0,
            y: 1.0,
            yaw: 0.0,
        })
        .unwrap();
        let (end, _) = drive(&mut base, 30.0);
        assert_eq!(end, Some(GoalEnd::Reached));
        let p = base.pose();
        assert!((p.x - 2.0).hypot(p.y - 1.0) <= 0.05 + 1e-9, "{p:?}");
        base.start(Pose2 {
            x: 3.5,
            y: 3.5,
            yaw: 0.0,
        })
        .unwrap();
        drive(&mut base, 1.0);
        base.stop();
        let here = base.pose();
        assert_eq!(base.step(0.05), None);
        assert_eq!(base.pose(), here);
    }

    #[test]
    fn bad_limits_are_refused() {
        let cfg = BaseConfig {
            max_linear: 0.0,
            ..BaseConfig::default()
        };
        assert!(Base::new(Pose2::default(), cfg)
            .unwrap_err()
            .to_string()
            .contains("max_linear"));
        let cfg = BaseConfig {
            robot_radius: f64::NAN,
            ..BaseConfig::default()
        };
        assert!(Base::new(Pose2::default(), cfg)
            .unwrap_err()
            .to_string()
            .contains("robot_radius"));
    }

    #[test]
    fn wrap_keeps_angles_in_the_half_open_circle() {
        assert!((wrap(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap(-PI) - PI).abs() < 1e-12);
        assert!((wrap(0.5) - 0.5).abs() < 1e-12);
        assert!((wrap(-0.5 - 4.0 * PI) + 0.5).abs() < 1e-9);
    }
}
