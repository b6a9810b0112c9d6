//! The bench's own cases keep to what they stand for.

fn fz_error(r: &flexring::inverse::stream::Revolution, fz: f64) -> f64 {
    let e = r.estimate.as_ref().expect("an estimate");
    (e.fz_n - fz) / fz
}

/// The bench's record, 40 → 100 → 40 km/h over 6 s (acceleration, then braking at
/// 5.6 m/s²): on its first pass every revolution is within 2 % and none is flagged.
#[test]
fn up_and_down_again_every_revolution_within_2_percent() {
    let mut case = flexring_bench::StreamCase::new().unwrap();
    let mut revs = vec![];
    for c in case.record.chunks(4096) {
        case.stream.push(c, &mut |r| revs.push(r));
    }
    assert!(revs.len() >= 70, "{}", revs.len());
    for r in &revs {
        assert!(fz_error(r, 1500.0).abs() < 0.02, "{r:?}");
        assert_eq!(r.estimate.as_ref().unwrap().flags, 0, "{r:?}");
    }
}
