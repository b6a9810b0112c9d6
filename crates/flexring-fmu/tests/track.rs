//! #26 in the estimator FMU: the parameter `track` makes it track tire keys, whose outputs
//! `track_<key>` and `track_<key>_se` follow the revolutions (NaN for keys not tracked); a
//! record of int1 at 80 % of its pressure brings `track_p0` to the truth; a bad key is
//! refused naming the parameter.

use flexring::{Params, Preset};
use flexring_fmu::variables::value_reference;
use flexring_fmu::{FmuKind, Instance, Value, VarType};

fn real(i: &Instance, name: &str) -> f64 {
    let vr = value_reference(FmuKind::Estimator, name).unwrap();
    match i.get(vr, VarType::Real).unwrap() {
        Value::Real(x) => *x,
        v => panic!("{v:?}"),
    }
}

#[test]
fn the_estimator_fmu_tracks_the_pressure() {
    let mut p = Params::preset(Preset::Int1);
    p.p0 *= 0.8;
    let loads = [1000.0, 2600.0, 1700.0, 3000.0];
    let (y, _) =
        flexring::sensor::record::varying_load_record(|_| p, &loads, 3, 24, |_| 60.0, 0.005, 2)
            .unwrap();
    let mut i = Instance::initialised(
        FmuKind::Estimator,
        &[
            ("preset", Value::String("int1".into())),
            ("track", Value::String("p0".into())),
        ],
    )
    .unwrap();
    assert!(real(&i, "track_p0").is_nan());
    let strain = value_reference(FmuKind::Estimator, "strain").unwrap();
    for (k, v) in y.iter().enumerate() {
        i.set(strain, Value::Real(*v)).unwrap();
        i.do_step(k as f64 * 1e-4, 1e-4).unwrap();
    }
    let tracked = real(&i, "track_p0");
    assert!(
        (tracked - p.p0).abs() < 0.05 * p.p0,
        "{tracked} for {}",
        p.p0
    );
    assert!(real(&i, "track_p0_se") > 0.0);
    assert!(real(&i, "track_k_w").is_nan());
    // A key that cannot be tracked is refused, naming the parameter.
    let e = Instance::initialised(
        FmuKind::Estimator,
        &[("track", Value::String("p0,radius".into()))],
    )
    .map(|_| ())
    .unwrap_err()
    .to_string();
    assert!(e.contains("track") && e.contains("radius"), "{e}");
}
