//! The tracking filter (#26, step 1) on problems whose answer is known: a linear model
//! `y = A(x) θ` with the "load" x varying converges to θ within its standard errors; with x
//! constant (a direction unseen) it says so and holds; its state round-trips; with forgetting
//! it follows a drift within its memory; and an update allocates nothing.

use flexring::inverse::track::{TrackConfig, Tracker};
use flexring_testkit::{Counting, allocations};

#[global_allocator]
static GLOBAL: Counting = Counting;

/// A revolution's rows: three "harmonics" whose sensitivity to θ depends on the load x.
fn rows(x: f64) -> [f64; 6] {
    [1.0, 0.5 * x, 0.3, -0.2 * x * x, 0.8 * x, 0.1]
}

/// A deterministic noise in [-1, 1].
fn noise(i: usize) -> f64 {
    let v = (i as f64 * 12.9898).sin() * 43_758.545;
    2.0 * (v - v.floor()) - 1.0
}

fn observe(t: &mut Tracker, x: f64, truth: &[f64; 2], i: usize, sigma: f64) -> bool {
    let j = rows(x);
    let theta = t.log_ratios().to_vec();
    let mut r = [0.0; 3];
    for (k, r) in r.iter_mut().enumerate() {
        let (a, b) = (j[2 * k], j[2 * k + 1]);
        *r = a * (truth[0] - theta[0]) + b * (truth[1] - theta[1]) + sigma * noise(3 * i + k);
    }
    t.update(&j, &r, sigma).unwrap().identifiable
}

#[test]
fn a_varying_load_converges_within_the_standard_errors() {
    let truth = [0.14, -0.16];
    let mut t = Tracker::new(2, TrackConfig::default()).unwrap();
    for i in 0..60 {
        let x = 1.0 + (i % 5) as f64 * 0.5;
        assert!(observe(&mut t, x, &truth, i, 1e-3));
    }
    let mut se = [0.0; 2];
    t.log_std_errors(&mut se);
    for k in 0..2 {
        let err = (t.log_ratios()[k] - truth[k]).abs();
        assert!(
            err < 4.0 * se[k] + 1e-9 && err < 0.01,
            "{k}: {err} ({se:?})"
        );
    }
}

#[test]
fn a_constant_load_is_unidentifiable_and_holds() {
    // With x constant every revolution gives the same rows: rank 2 of 3 rows... made rank 1
    // by a model whose two columns are proportional at this x.
    let mut t = Tracker::new(2, TrackConfig::default()).unwrap();
    let start = t.log_ratios().to_vec();
    for i in 0..40 {
        let j = [1.0, 2.0, 0.5, 1.0, -0.3, -0.6];
        let r = [0.01 + 1e-4 * noise(i), 0.005, -0.003];
        let u = t.update(&j, &r, 1e-3).unwrap();
        assert!(!u.identifiable, "revolution {i}");
    }
    assert_eq!(t.log_ratios(), &start[..], "it held");
}

#[test]
fn the_state_round_trips_and_a_drift_is_followed_within_the_memory() {
    let cfg = TrackConfig {
        memory_revs: 20.0,
        ..TrackConfig::default()
    };
    let mut t = Tracker::new(2, cfg).unwrap();
    let mut truth = [0.0, 0.0];
    for i in 0..200 {
        // A leak: the first key falls by 20 % over 200 revolutions.
        truth[0] = (1.0 - 0.2 * i as f64 / 200.0f64).ln();
        observe(&mut t, 1.0 + (i % 4) as f64 * 0.5, &truth, i, 1e-3);
        if i == 100 {
            // A restored tracker is the same filter: same state, same next step.
            let saved = t.state();
            let mut back = Tracker::restore(&saved, cfg).unwrap();
            assert_eq!(back.state(), saved);
            let mut twin = t.clone();
            observe(&mut back, 1.7, &truth, 999, 1e-3);
            observe(&mut twin, 1.7, &truth, 999, 1e-3);
            assert_eq!(back.log_ratios(), twin.log_ratios());
        }
    }
    // It lags the leak by less than what the leak does over one memory (20 revolutions: an
    // exponential forgetting's lag behind a ramp is the ramp over its memory).
    let over_memory = (0.82f64 / 0.80).ln();
    let err = (t.log_ratios()[0] - truth[0]).abs();
    assert!(err < over_memory, "{err} for {over_memory}");
}

#[test]
fn an_update_allocates_nothing_and_bad_input_is_refused() {
    let mut t = Tracker::new(2, TrackConfig::default()).unwrap();
    let j = rows(1.5);
    let r = [0.01, 0.0, -0.01];
    let n = allocations(|| {
        t.update(&j, &r, 1e-3).unwrap();
    });
    assert_eq!(n, 0);
    assert!(t.update(&j[..4], &r, 1e-3).is_err());
    assert!(t.update(&j, &[f64::NAN, 0.0, 0.0], 1e-3).is_err());
    assert!(t.update(&j, &r, 0.0).is_err());
    assert!(Tracker::new(7, TrackConfig::default()).is_err());
    assert!(
        Tracker::new(
            1,
            TrackConfig {
                memory_revs: 0.5,
                ..TrackConfig::default()
            }
        )
        .is_err()
    );
}
