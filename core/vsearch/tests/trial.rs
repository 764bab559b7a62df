//! Paper B's single-robot trial (`vsearch::trial`): the Fig. 4 planner's first look, and trials that are
//! reproducible and scored at every budget.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use vsearch::trial::{Method, TrialSetup, FIG4_GAMMA};
use vsearch::{
    train_baseline, Belief, HotSpotParams, HotSpotPlanner, Kernel, ObservationModel, Policy,
    SearchGrid, TrainConfig,
};

/// The Fig. 4 setup with the experiment's 5×5 kernel from the 7×7 baseline (seed 1).
fn fig4_setup() -> TrialSetup {
    let model = ObservationModel::default();
    let grid7 = SearchGrid::open(7, 7).unwrap();
    let (baseline, _) = train_baseline(&grid7, &model, &TrainConfig::default()).unwrap();
    let kernel = Kernel::extract(&baseline, 5, true).unwrap();
    TrialSetup::open(15, &kernel, model).unwrap()
}

/// Seen from 8 cells away, the CC planner of Fig. 4 analyses the near flank of the prior's bump (within
/// sensor range of its core, at least one cell nearer the robot), not its core, which the γ = 1 planner
/// walks to.
#[test]
fn fig4_planner_looks_at_the_near_flank_of_a_far_bump() {
    let setup = fig4_setup();
    let grid = &setup.grid;
    let (centre, robot) = (grid.index(10, 7), grid.index(2, 7));
    let belief = Belief::uniform_plus_gaussian(grid, centre, 1.5, 0.3).unwrap();
    let mut weights = vec![0.0; grid.len()];
    setup.cc.action_weights(&belief, &mut weights);
    let gamma_one = HotSpotPlanner::new(HotSpotParams::default()).unwrap();
    let d = |c: usize| grid.cell_distance(c, centre);
    for seed in 0..5 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut look = |planner: &HotSpotPlanner| {
            let path = planner
                .plan(grid, &setup.trav, &weights, robot, &mut rng)
                .unwrap();
            path.next().unwrap()
        };
        let flank = look(&setup.planner);
        let core = look(&gamma_one);
        assert!(d(core) <= 1.0, "γ = 1 looks at {:?}", grid.coords(core));
        assert!(
            d(flank) >= d(core) + 1.0 && d(flank) <= setup.model.range,
            "γ = {FIG4_GAMMA} looks at {:?}",
            grid.coords(flank)
        );
        assert!(grid.cell_distance(flank, robot) < grid.cell_distance(core, robot));
    }
}

/// Every method scores every budget, the same seeds give the same trial, the answer's error never exceeds
/// the map's diagonal, and looks never decrease with the budget.
#[test]
fn trials_are_reproducible_and_scored_at_every_budget() {
    let setup = fig4_setup();
    let budgets = [5.0, 10.0, 20.0, 40.0];
    for method in Method::ALL {
        for t in 0..5 {
            let a = setup.run_trial(method, &budgets, 100 + t, t).unwrap();
            let b = setup.run_trial(method, &budgets, 100 + t, t).unwrap();
            assert_eq!(a, b, "{}", method.name());
            assert_eq!(a.error.len(), budgets.len());
            assert_eq!(a.weighted.len(), budgets.len());
            assert!(a
                .error
                .iter()
                .all(|&e| (0.0..=14.0 * 2f64.sqrt()).contains(&e)));
            assert!(a.looks.windows(2).all(|w| w[0] <= w[1]), "{:?}", a.looks);
            assert!(
                a.looks[budgets.len() - 1] >= 1,
                "{} never looked",
                method.name()
            );
        }
    }
}
