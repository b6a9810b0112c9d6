#![allow(dead_code)]
//! Helpers shared by the integration tests.

use flexring::response::{GridEvaluator, uniform_grid};
use flexring::{LoadCase, Model, ModelConfig, Params, Preset};

/// The response of one case on a uniform grid of `points`.
pub struct Curves {
    pub phi: Vec<f64>,
    pub w: Vec<f64>,
    pub v: Vec<f64>,
    pub strain: Vec<f64>,
}

pub fn table2() -> Params {
    Params::preset(Preset::Table2)
}

pub fn model(params: &Params, speed_kmh: f64, modes: usize, steps: usize) -> Model {
    Model::new(
        params,
        ModelConfig {
            speed_kmh,
            modes,
            load_steps: steps,
        },
    )
    .expect("valid model")
}

/// Evaluates the current response of `model` at `points` uniform angles, inner liner.
pub fn curves(model: &Model, points: usize) -> Curves {
    let y = -model.params().h / 2.0;
    let mut phi = vec![0.0; points];
    uniform_grid(points, &mut phi).unwrap();
    let mut c = Curves {
        phi,
        w: vec![0.0; points],
        v: vec![0.0; points],
        strain: vec![0.0; points],
    };
    let mut grid = GridEvaluator::new(points).unwrap();
    grid.evaluate(model.response(), y, &mut c.w, &mut c.v, &mut c.strain)
        .unwrap();
    c
}

pub fn solve(model: &mut Model, case: LoadCase) -> flexring::Summary {
    model.solve(&case).expect("solvable case")
}

pub fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// The seeded configuration of the 48-case property tests (the reference test's, shared by
/// the dispatch test so that both see the same cases).
pub fn seeded_48() -> proptest::test_runner::Config {
    proptest::test_runner::Config {
        cases: 48,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5EED_F1E7),
        failure_persistence: None,
        ..proptest::test_runner::Config::default()
    }
}
