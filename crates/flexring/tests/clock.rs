//! The record clock ([`flexring::inverse::clock`]): every row of a clean record takes its
//! slot whatever the jitter, a duplicated or backward time is dropped alone, a gap becomes
//! its missing slots, and a clock coarser than the samples is read as such.

use flexring::inverse::clock::{SampleClock, Slot};
use proptest::prelude::*;

const FS: f64 = 10_000.0;

/// Times of `n` rows at 10 kHz from `t0`, with a deterministic jitter of amplitude `jitter`
/// sample periods (a hash of the row, uniform in ±jitter).
fn times(n: usize, t0: f64, jitter: f64, seed: u64) -> Vec<f64> {
    (0..n)
        .map(|k| {
            let h = (k as u64 ^ seed).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 11;
            let u = h as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
            t0 + (k as f64 + jitter * u) / FS
        })
        .collect()
}

/// Places every row, each with its follower's time.
fn places(clock: &mut SampleClock, t: &[f64]) -> Vec<Slot> {
    (0..t.len())
        .map(|k| clock.place(t[k], t.get(k + 1).copied()))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]

    #[test]
    fn a_jittered_clock_is_fitted_and_every_row_takes_its_slot(
        jitter in 0.0f64..0.4, t0 in -10.0f64..10.0, seed in any::<u64>(),
    ) {
        let t = times(20_000, t0, jitter, seed);
        let mut clock = SampleClock::fit(&t[..256], None).unwrap();
        // The rate from 256 rows of ±0.4-sample jitter: within 0.05 %.
        prop_assert!((clock.sample_rate_hz() / FS - 1.0).abs() < 5e-4, "{}", clock.sample_rate_hz());
        for (k, s) in places(&mut clock, &t).into_iter().enumerate() {
            prop_assert_eq!(s, Slot::Next, "row {}", k);
        }
    }

    #[test]
    fn a_duplicate_or_a_backward_time_is_dropped_alone(
        at in 300usize..19_000, back in 1usize..5000, jitter in 0.0f64..0.3, seed in any::<u64>(),
    ) {
        let clean = times(20_000, 0.0, jitter, seed);
        for bad in [clean[at - 1], clean[at] - back as f64 / FS] {
            let mut t = clean.clone();
            t.insert(at, bad);
            let mut clock = SampleClock::fit(&t[..256], Some(FS)).unwrap();
            let s = places(&mut clock, &t);
            for (k, s) in s.iter().enumerate() {
                if k == at {
                    prop_assert_eq!(*s, Slot::Dropped);
                } else {
                    prop_assert_eq!(*s, Slot::Next, "row {}", k);
                }
            }
        }
    }

    #[test]
    fn a_gap_is_its_missing_slots(
        at in 300usize..19_000, gap in 1usize..30_000, jitter in 0.0f64..0.3, seed in any::<u64>(),
    ) {
        let mut t = times(20_000, 0.0, jitter, seed);
        t.drain(at..(at + gap).min(t.len() - 1));
        let missing = gap.min(20_000 - 1 - at);
        let mut clock = SampleClock::fit(&t[..256], None).unwrap();
        for (k, s) in places(&mut clock, &t).into_iter().enumerate() {
            let want = if k == at { Slot::AfterGap { missing } } else { Slot::Next };
            prop_assert_eq!(s, want, "row {}", k);
        }
        prop_assert_eq!(clock.next_index(), 20_000);
    }

    #[test]
    fn times_rounded_to_a_coarser_clock_take_their_slots(
        decimals in 2u32..4, t0 in 0.0f64..5.0,
    ) {
        let q = 10f64.powi(-(decimals as i32));
        let t: Vec<f64> = times(20_000, t0, 0.0, 0)
            .iter()
            .map(|t| (t / q).round() * q)
            .collect();
        // The rate must be given: repeated times give it only roughly.
        let mut clock = SampleClock::fit(&t[..256], Some(FS)).unwrap();
        prop_assert!((clock.resolution_s() - q).abs() < 1e-9 * q);
        for (k, s) in places(&mut clock, &t).into_iter().enumerate() {
            prop_assert_eq!(s, Slot::Next, "row {}", k);
        }
    }
}

#[test]
fn rows_without_a_time_take_the_next_slot_and_a_wild_time_is_dropped_alone() {
    let mut t = times(30_000, 0.0, 0.1, 3);
    t[0] = 5.0; // a wrong first time
    t[10] = f64::NAN;
    t[20_000] = 1e9; // a wild one later
    let mut clock = SampleClock::fit(&t[..256], None).unwrap();
    assert!((clock.sample_rate_hz() / FS - 1.0).abs() < 1e-3);
    assert!(clock.t0().abs() < 1e-4, "{}", clock.t0());
    for (k, s) in places(&mut clock, &t).into_iter().enumerate() {
        // A sample whose time is wrong keeps its slot.
        let want = if k == 0 || k == 20_000 {
            Slot::Retimed
        } else {
            Slot::Next
        };
        assert_eq!(s, want, "row {k}");
    }
}
