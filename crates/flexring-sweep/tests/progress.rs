//! The sweep reports its progress within a chunk, not only after it (#25, item 6: the CLI's
//! bar moved once per 65 536-case chunk, its first update after 13 of 14 s).

use flexring::Preset;
use flexring_sweep::{Axis, Base, Cases, PROGRESS_EVERY, Sweep, SweepOptions};
use std::time::{Duration, Instant};

#[test]
fn progress_comes_within_0_2_s_during_one_chunk() {
    // One chunk of every case, long enough for several reports (the unilateral contact, a
    // few ms a case in a debug build; the core is optimised in tests).
    let sweep = Sweep {
        cases: Cases::grid(vec![
            Axis::parse("fz_n=500:5000:64").unwrap(),
            Axis::parse("slip=-0.1:0.1:1000").unwrap(),
        ])
        .unwrap(),
        base: Base::new(Preset::Table2.params()),
        options: SweepOptions::default(),
    };
    let n = sweep.cases.len();
    let started = Instant::now();
    let mut reports: Vec<(Duration, usize)> = vec![];
    let mut tables = 0;
    let done = sweep
        .run::<flexring_sweep::SweepError>(
            0..n,
            n,
            Some(1),
            None,
            |_| {
                tables += 1;
                Ok(())
            },
            |d| reports.push((started.elapsed(), d)),
        )
        .unwrap();
    let total = started.elapsed();
    assert_eq!((done, tables), (n, 1));
    assert_eq!(reports.last().map(|r| r.1), Some(n));
    assert!(
        total > 4 * PROGRESS_EVERY,
        "the chunk took {total:?}: too short to see reports within it"
    );
    // Reports before the chunk is done, counting up, and no gap longer than 0.2 s.
    assert!(reports.iter().any(|r| r.1 < n), "{reports:?}");
    assert!(reports.windows(2).all(|w| w[0].1 <= w[1].1), "{reports:?}");
    let mut last = Duration::ZERO;
    for (t, _) in &reports {
        assert!(
            *t - last <= Duration::from_millis(200),
            "{:?} without a report, in {reports:?}",
            *t - last
        );
        last = *t;
    }
}
