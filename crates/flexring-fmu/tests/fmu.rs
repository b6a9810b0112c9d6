//! The FMUs from Rust: the variable tables and the XML, the state machine and the value
//! rules, serialised states (round trip and fuzzing of the reader), and the C functions'
//! guards against null and stale pointers. fmpy checks the same FMUs from outside
//! (tests/python/test_fmu.py).

use flexring_fmu::fmi2::*;
use flexring_fmu::variables::{
    Causality, index_of, tire_keys, unit_of, value_reference, variables,
};
use flexring_fmu::{FmuError, FmuKind, Instance, Phase, Value, VarType, model_description, state};
use proptest::prelude::*;
use std::ffi::CString;

fn vr(kind: FmuKind, name: &str) -> u32 {
    value_reference(kind, name).unwrap_or_else(|| panic!("{name}"))
}

fn started(kind: FmuKind, params: &[(&str, Value)]) -> Instance {
    Instance::initialised(kind, params).unwrap()
}

fn real(i: &Instance, name: &str) -> f64 {
    match i.get(vr(i.kind(), name), VarType::Real).unwrap() {
        Value::Real(x) => *x,
        v => panic!("{v:?}"),
    }
}

#[test]
fn the_tables_name_each_variable_once_and_hold_every_tire_key_but_p0() {
    for kind in FmuKind::ALL {
        let t = variables(kind);
        let mut names: Vec<_> = t.iter().map(|v| v.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), t.len(), "{kind:?}");
        for (key, _) in tire_keys() {
            let v = &t[index_of(&t, key).unwrap()];
            assert_eq!(v.causality, Causality::Parameter);
        }
        assert!(index_of(&t, "p0").is_none());
        assert_eq!(
            t[index_of(&t, "p0_pa").unwrap()].causality,
            Causality::Input
        );
        let xml = model_description(kind);
        // Each variable once, with its index as value reference, each output in the
        // model structure.
        for (i, v) in t.iter().enumerate() {
            let tag = format!("name=\"{}\" valueReference=\"{i}\"", v.name);
            assert_eq!(xml.matches(&tag).count(), 1, "{tag}");
            if v.causality == Causality::Output {
                assert!(xml.contains(&format!("<Unknown index=\"{}\"/>", i + 1)));
            }
        }
        assert!(xml.contains(&kind.guid()));
        // Every Real with an SI unit has it, and every unit used is defined.
        for v in t.iter().filter(|v| matches!(v.start, Value::Real(_))) {
            let u = unit_of(v.name).unwrap_or_else(|| panic!("{} has no unit", v.name));
            assert!(xml.contains(&format!("<Unit name=\"{u}\">")), "{u}");
        }
        assert_ne!(FmuKind::Sensor.guid(), FmuKind::Estimator.guid());
    }
}

#[test]
fn outputs_before_the_first_step_are_the_start_time_readings() {
    let i = started(FmuKind::Sensor, &[]);
    assert_eq!(i.phase(), Phase::StepComplete);
    // The sensor starts at the top (-pi) of the table2 tire at 3000 N, 60 km/h.
    assert!((real(&i, "sensor_angle_rad") + std::f64::consts::PI).abs() < 1e-12);
    assert!(real(&i, "rim_lowering_m") > 0.005 && real(&i, "rim_lowering_m") < 0.05);
    assert!(real(&i, "a_r_mps2") > 500.0);
    // The resolved parameters are readable: the preset's, and -h/2 for the offset.
    assert_eq!(real(&i, "k_w"), 6.3e5);
    assert_eq!(real(&i, "sensor_offset_m"), -0.005);
    assert_eq!(real(&i, "p0_pa"), 1.2e5);
}

#[test]
fn a_preset_sets_every_parameter_not_set_explicitly() {
    let i = started(
        FmuKind::Sensor,
        &[
            ("preset", Value::String("int1".into())),
            ("k_w", Value::Real(6e5)),
        ],
    );
    assert_eq!(real(&i, "radius"), 0.23);
    assert_eq!(real(&i, "k_w"), 6e5);
    assert_eq!(real(&i, "p0_pa"), 1.0e5);
    assert_eq!(real(&i, "sensor_offset_m"), -0.001);
}

#[test]
fn a_tire_given_by_the_papers_13_keys_takes_the_presets_tread() {
    // The paper's keys (p0 through the input p0_pa), the tread keys left unset, on every
    // load model: the preset's result.
    let p = flexring::Preset::Int1.params();
    for load in 0..3 {
        let mut given: Vec<(&str, Value)> = p
            .values()
            .iter()
            .take(13)
            .map(|&(k, v)| (if k == "p0" { "p0_pa" } else { k }, Value::Real(v)))
            .collect();
        given.push(("load_model", Value::Integer(load)));
        let i = started(FmuKind::Sensor, &given);
        let preset = started(
            FmuKind::Sensor,
            &[
                ("preset", Value::String("int1".into())),
                ("load_model", Value::Integer(load)),
            ],
        );
        assert_eq!(
            real(&i, "rim_lowering_m"),
            real(&preset, "rim_lowering_m"),
            "load model {load}"
        );
    }
}

#[test]
fn keys_whose_rules_join_them_may_be_set_in_either_order() {
    // Each pair is valid together, and one key of each alone against table2's other values
    // is not (mu_d 1.2 > table2's mu_s 1.0; h 0.4 > table2's radius 0.3).
    for pair in [
        [("mu_s", 1.5), ("mu_d", 1.2)],
        [("h", 0.4), ("radius", 0.5)],
    ] {
        for order in [[0, 1], [1, 0]] {
            for kind in FmuKind::ALL {
                let values: Vec<(&str, Value)> = order
                    .iter()
                    .map(|&k| (pair[k].0, Value::Real(pair[k].1)))
                    .collect();
                let i = Instance::initialised(kind, &values)
                    .unwrap_or_else(|e| panic!("{kind:?} {values:?}: {e}"));
                for (key, v) in pair {
                    assert_eq!(real(&i, key), v);
                }
            }
        }
    }
    // The pair (a ring too small to carry a load, but a valid tire) is taken at the
    // time of setting in either order.
    for order in [
        [("h", 0.001), ("radius", 0.002)],
        [("radius", 0.002), ("h", 0.001)],
    ] {
        let mut i = Instance::new(FmuKind::Sensor);
        i.enter_initialization().unwrap();
        for (key, v) in order {
            i.set(vr(FmuKind::Sensor, key), Value::Real(v)).unwrap();
        }
    }
    // A set that breaks a rule between keys is refused when it is used, naming the key.
    let e = Instance::initialised(
        FmuKind::Sensor,
        &[("mu_s", Value::Real(0.5)), ("mu_d", Value::Real(0.6))],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("mu_d"), "{e}");
    // The modes' limit is the core's.
    let i = Instance::initialised(FmuKind::Sensor, &[("modes", Value::Integer(5000))]);
    assert!(i.is_ok(), "{:?}", i.err());
}

#[test]
fn bad_values_are_refused_with_the_variable_named_and_the_instance_kept() {
    let mut i = Instance::new(FmuKind::Sensor);
    i.enter_initialization().unwrap();
    for (name, v) in [
        ("k_w", Value::Real(-1.0)),
        ("radius", Value::Real(f64::NAN)),
        ("ei", Value::Real(f64::INFINITY)),
        ("fz_n", Value::Real(-3.0)),
        ("speed_kmh", Value::Real(0.0)),
        ("preset", Value::String("int9".into())),
        ("load_model", Value::Integer(3)),
        ("modes", Value::Integer(-1)),
    ] {
        let e = i.set(vr(FmuKind::Sensor, name), v).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains(name) || msg.contains("int9"), "{msg}");
    }
    // Wrong type, unknown reference, an output.
    assert!(matches!(
        i.set(vr(FmuKind::Sensor, "k_w"), Value::Integer(1)),
        Err(FmuError::ValueReference { .. })
    ));
    assert!(i.set(10_000, Value::Real(1.0)).is_err());
    assert!(matches!(
        i.set(vr(FmuKind::Sensor, "fx_n"), Value::Real(1.0)),
        Err(FmuError::NotSettable { .. })
    ));
    // Nothing was changed: the instance initialises on the start values.
    i.exit_initialization().unwrap();
    assert_eq!(real(&i, "k_w"), 6.3e5);
    // After initialisation a parameter is fixed; a step off the FMU's time is refused.
    assert!(i.set(vr(FmuKind::Sensor, "k_w"), Value::Real(7e5)).is_err());
    assert!(i.do_step(1.0, 1e-4).is_err());
    assert!(i.do_step(0.0, -1e-4).is_err());
    i.reset();
    assert_eq!(i.phase(), Phase::Instantiated);
}

#[test]
fn a_failed_step_stops_the_instance_until_a_reset() {
    // The estimator samples at one rate: a second step of another size fails.
    let mut i = started(FmuKind::Estimator, &[]);
    i.do_step(0.0, 1e-4).unwrap();
    let e = i.do_step(1e-4, 2e-4).unwrap_err();
    assert!(e.to_string().contains("one rate"), "{e}");
    assert_eq!(i.phase(), Phase::Failed);
    assert!(i.do_step(1e-4, 1e-4).is_err());
    // Its outputs are still readable: no estimate yet.
    assert!(real(&i, "fz_n").is_nan());
    i.reset();
    assert_eq!(i.phase(), Phase::Instantiated);
}

fn step_ramp(i: &mut Instance, k0: usize, n: usize) -> Vec<[f64; 5]> {
    let h = 1e-4;
    (k0..k0 + n)
        .map(|k| {
            let t = k as f64 * h;
            let s = FmuKind::Sensor;
            i.set(vr(s, "fz_n"), Value::Real(2000.0 + 1e5 * t)).unwrap();
            i.set(vr(s, "speed_kmh"), Value::Real(60.0 - 50.0 * t))
                .unwrap();
            // The pressure moves too: a state restored into a new instance runs on the modes
            // the first one chose at its start pressure.
            i.set(vr(s, "p0_pa"), Value::Real(2.0e5 + 1e8 * t)).unwrap();
            // A slip angle from the 20th step: the lateral brush's state is replayed too.
            let alpha = if k >= 20 { 0.01 + 10.0 * t } else { 0.0 };
            i.set(vr(s, "slip_angle_rad"), Value::Real(alpha)).unwrap();
            i.do_step(t, h).unwrap();
            [
                real(i, "strain"),
                real(i, "a_t_mps2"),
                real(i, "sensor_angle_rad"),
                real(i, "fy_n"),
                real(i, "a_y_mps2"),
            ]
        })
        .collect()
}

#[test]
fn a_state_copy_and_a_serialised_state_reproduce_the_run() {
    let mut i = started(FmuKind::Sensor, &[("preset", Value::String("int2".into()))]);
    step_ramp(&mut i, 0, 25);
    let copy = i.clone();
    let bytes = state::serialize(&i).unwrap();
    let later = step_ramp(&mut i, 25, 15);
    assert!(later.iter().all(|r| r[3] < 0.0), "Fy under the slip angle");
    let mut back = copy;
    assert_eq!(step_ramp(&mut back, 25, 15), later);
    let mut read = state::deserialize(&bytes).unwrap();
    assert_eq!(read.time_s(), 25e-4);
    for (a, b) in step_ramp(&mut read, 25, 15).iter().zip(&later) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= 1e-12 * y.abs().max(1e-30), "{x} vs {y}");
        }
    }
}

#[test]
fn an_estimator_past_its_history_limit_cannot_be_serialised_but_can_be_copied() {
    let mut i = started(FmuKind::Estimator, &[]);
    i.limit_history(10);
    for k in 0..10 {
        i.do_step(k as f64 * 1e-4, 1e-4).unwrap();
    }
    assert!(state::serialize(&i).is_ok());
    i.do_step(10e-4, 1e-4).unwrap();
    let e = state::serialize(&i).unwrap_err();
    assert!(e.to_string().contains("too long to serialise"), "{e}");
    let mut copy = i.clone();
    copy.do_step(11e-4, 1e-4).unwrap();
}

#[test]
fn a_truncated_or_foreign_state_is_an_error() {
    let i = started(FmuKind::Estimator, &[]);
    let bytes = state::serialize(&i).unwrap();
    assert!(state::deserialize(&bytes).is_ok());
    for n in [0, 7, 8, 20, bytes.len() - 1] {
        assert!(state::deserialize(&bytes[..n]).is_err(), "{n}");
    }
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(state::deserialize(&longer).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, rng_seed: proptest::test_runner::RngSeed::Fixed(48), ..ProptestConfig::default() })]

    /// Any bytes: an error or a state, never a panic.
    #[test]
    fn the_state_reader_takes_any_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = state::deserialize(&bytes);
    }

    /// A valid state with bytes changed: an error or a state, never a panic.
    #[test]
    fn the_state_reader_takes_a_damaged_state(at in 0usize..4096, byte in any::<u8>()) {
        let i = started(FmuKind::Sensor, &[]);
        let mut bytes = state::serialize(&i).unwrap();
        let n = bytes.len();
        bytes[at % n] = byte;
        let _ = state::deserialize(&bytes);
    }
}

#[test]
fn the_c_functions_refuse_null_stale_and_foreign_pointers() {
    let guid = CString::new(FmuKind::Sensor.guid()).unwrap();
    let name = c"t";
    // SAFETY: valid strings; no callbacks (null is allowed: no logger).
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert!(!c.is_null());
    // Model exchange and a foreign GUID are refused.
    let wrong = c"{nope}";
    // SAFETY: as above.
    unsafe {
        assert!(
            fmi2Instantiate(
                name.as_ptr(),
                0,
                guid.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0
            )
            .is_null()
        );
        assert!(
            fmi2Instantiate(
                name.as_ptr(),
                1,
                wrong.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0
            )
            .is_null()
        );
        assert!(
            fmi2Instantiate(
                name.as_ptr(),
                1,
                std::ptr::null(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0
            )
            .is_null()
        );
    }
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
    assert_eq!(fmi2EnterInitializationMode(c), 0);
    let vrs = [vr(FmuKind::Sensor, "fz_n")];
    // SAFETY: null arrays with n = 1 are refused before use; valid ones are read.
    unsafe {
        assert_eq!(fmi2SetReal(c, vrs.as_ptr(), 1, std::ptr::null()), 3);
        assert_eq!(fmi2SetReal(c, std::ptr::null(), 1, [1.0].as_ptr()), 3);
        assert_eq!(fmi2SetReal(c, vrs.as_ptr(), 1, [2500.0].as_ptr()), 0);
    }
    assert_eq!(fmi2ExitInitializationMode(c), 0);
    assert_eq!(fmi2DoStep(c, 0.0, 1e-4, 1), 0);
    let mut out = [0.0];
    let rl = [vr(FmuKind::Sensor, "rim_lowering_m")];
    // SAFETY: one value reference, one output.
    unsafe { assert_eq!(fmi2GetReal(c, rl.as_ptr(), 1, out.as_mut_ptr()), 0) };
    assert!(out[0] > 0.0);
    // A garbage pointer and null are refused without being read.
    let mut junk = 0u64;
    let foreign = &mut junk as *mut u64 as fmi2Component;
    assert_eq!(fmi2DoStep(foreign, 0.0, 1e-4, 1), 3);
    assert_eq!(fmi2DoStep(std::ptr::null_mut(), 0.0, 1e-4, 1), 3);
    assert_eq!(fmi2Terminate(c), 0);
    // SAFETY: c is live; after the free it is stale and refused.
    unsafe { fmi2FreeInstance(c) };
    assert_eq!(fmi2DoStep(c, 1e-4, 1e-4, 1), 3);
    // SAFETY: freeing a stale pointer is a no-op.
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn the_fmi3_description_has_the_same_variables_and_the_independent_time() {
    use flexring_fmu::fmi3::time_value_reference;
    use flexring_fmu::model_description_fmi3;
    for kind in FmuKind::ALL {
        let t = variables(kind);
        let xml = model_description_fmi3(kind);
        assert!(xml.contains("fmiVersion=\"3.0\""));
        assert!(xml.contains(&format!("instantiationToken=\"{}\"", kind.guid())));
        for (i, v) in t.iter().enumerate() {
            let tag = format!("name=\"{}\" valueReference=\"{i}\"", v.name);
            assert_eq!(xml.matches(&tag).count(), 1, "{tag}");
            if v.causality == Causality::Output {
                assert!(xml.contains(&format!("<Output valueReference=\"{i}\"/>")));
            }
            if let Some(u) = unit_of(v.name).filter(|_| matches!(v.start, Value::Real(_))) {
                assert!(xml.contains(&format!("<Unit name=\"{u}\">")), "{u}");
            }
        }
        let time = time_value_reference(kind);
        assert_eq!(time as usize, t.len());
        assert!(xml.contains(&format!(
            "<Float64 name=\"time\" valueReference=\"{time}\" description=\"Simulation time\" causality=\"independent\""
        )));
        assert!(xml.contains("<Unit name=\"s\">"));
    }
}

#[test]
fn the_fmi3_functions_refuse_null_stale_and_fmi2_pointers() {
    use flexring_fmu::fmi3::*;
    let token = CString::new(FmuKind::Sensor.guid()).unwrap();
    // Instantiation as co-simulation, with or without event mode.
    let instantiate = |event_mode_used: bool| {
        // SAFETY: valid strings; no callbacks.
        unsafe {
            fmi3InstantiateCoSimulation(
                c"t3".as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                event_mode_used,
                false,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                None,
                None,
            )
        }
    };
    let c = instantiate(false);
    assert!(!c.is_null());
    // Event mode is refused at instantiation.
    let e = instantiate(true);
    assert!(e.is_null());
    assert_eq!(
        fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
        0
    );
    assert_eq!(fmi3ExitInitializationMode(c), 0);
    let (mut ev, mut term, mut early, mut last) = (true, true, true, 0.0);
    // SAFETY: valid flag pointers.
    let status = unsafe {
        fmi3DoStep(
            c, 0.0, 1e-4, true, &mut ev, &mut term, &mut early, &mut last,
        )
    };
    assert_eq!(status, 0);
    assert!(!ev && !term && !early && last == 1e-4);
    // A component of FMI 2 is not one of FMI 3, nor the other way round.
    let guid = CString::new(FmuKind::Sensor.guid()).unwrap();
    // SAFETY: valid strings, no callbacks.
    let c2 = unsafe {
        fmi2Instantiate(
            c"t2".as_ptr(),
            1,
            guid.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert_eq!(fmi3Terminate(c2), 3);
    assert_eq!(fmi2Terminate(c), 3);
    // SAFETY: a live FMI 2 component, freed once.
    unsafe { fmi2FreeInstance(c2) };
    assert_eq!(fmi3Terminate(c), 0);
    fmi3FreeInstance(c);
    // SAFETY: flag pointers null are allowed.
    let stale = unsafe {
        fmi3DoStep(
            c,
            1e-4,
            1e-4,
            true,
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
        )
    };
    assert_eq!(stale, 3);
    assert_eq!(fmi3Reset(std::ptr::null_mut()), 3);
}

/// The estimator's revolutions, with `revolutions` and `revolution_t_s`, after feeding `y`
/// from sample `k0` at `speed_kmh` (0: not known).
fn feed(i: &mut Instance, y: &[f64], k0: usize, speed_kmh: f64) -> Vec<(f64, f64)> {
    let e = FmuKind::Estimator;
    let mut seen = vec![];
    for (k, v) in y.iter().enumerate() {
        let t = (k0 + k) as f64 * 1e-4;
        i.set(vr(e, "strain"), Value::Real(*v)).unwrap();
        i.set(vr(e, "speed_kmh"), Value::Real(speed_kmh)).unwrap();
        i.do_step(t, 1e-4).unwrap();
        let n = match i.get(vr(e, "revolutions"), VarType::Integer).unwrap() {
            Value::Integer(n) => *n as f64,
            v => panic!("{v:?}"),
        };
        if seen.last().is_none_or(|l: &(f64, f64)| l.0 != n) {
            seen.push((n, real(i, "revolution_t_s")));
        }
    }
    seen
}

/// A rollback of the estimator FMU (a state copied, then restored and the same samples fed
/// again) gives the revolutions of the run without it, at an unknown speed too (#24, item
/// 17: no further revolution appeared, and the old outputs were held as valid).
#[test]
fn the_estimators_rollback_gives_the_same_revolutions() {
    let p = flexring::Preset::Table2.params();
    let y = flexring::sensor::record::strain_record(&p, 3000.0, |_| 60.0, 1.0, 1e4, 0.01).unwrap();
    for speed in [0.0, 60.0] {
        let mut i = started(FmuKind::Estimator, &[]);
        feed(&mut i, &y[..6000], 0, speed);
        let saved = i.clone();
        let bytes = state::serialize(&i).unwrap();
        let straight = feed(&mut i, &y[6000..], 6000, speed);
        assert!(straight.len() >= 3, "{speed}: {straight:?}");
        let mut back = saved;
        assert_eq!(
            feed(&mut back, &y[6000..], 6000, speed),
            straight,
            "{speed}: a copy"
        );
        let mut read = state::deserialize(&bytes).unwrap();
        let again = feed(&mut read, &y[6000..], 6000, speed);
        assert_eq!(again.len(), straight.len(), "{speed}: a serialised state");
        for (a, b) in again.iter().zip(&straight) {
            assert_eq!(a.0, b.0, "{speed}");
            assert!((a.1 - b.1).abs() < 1e-9, "{speed}: {a:?} vs {b:?}");
        }
    }
}

/// An importer that writes every start value (as block dialogs do) with `preset = "int1"`
/// gets int1, not a tire mixed with Table 2's start values (#25 item 2: strain max 0.0079
/// instead of 0.0024); a `p0_pa` at its start value or at 0 (an unconnected port) is the
/// tire's pressure, in both FMUs.
#[test]
fn start_values_written_back_mean_the_preset() {
    use flexring_fmu::variables::{Causality, variables};
    for kind in FmuKind::ALL {
        let table = variables(kind);
        let mut every: Vec<(&str, Value)> = table
            .iter()
            .filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input))
            .filter(|v| v.name != "preset")
            .map(|v| (v.name, v.start.clone()))
            .collect();
        every.push(("preset", Value::String("int1".into())));
        let alone = [("preset", Value::String("int1".into()))];
        let mut a = started(kind, &every);
        let mut b = started(kind, &alone);
        for (name, _) in flexring_fmu::variables::tire_keys() {
            assert_eq!(real(&a, name), real(&b, name), "{kind:?}: {name}");
        }
        assert_eq!(
            real(&a, "p0_pa"),
            flexring::Preset::Int1.params().p0,
            "{kind:?}"
        );
        if kind == FmuKind::Sensor {
            let e = FmuKind::Sensor;
            for i in [&mut a, &mut b] {
                i.set(vr(e, "fz_n"), Value::Real(1500.0)).unwrap();
                i.set(vr(e, "speed_kmh"), Value::Real(60.0)).unwrap();
            }
            for (k, p0) in [f64::NAN, 0.0, 120_000.0].into_iter().enumerate() {
                if !p0.is_nan() {
                    a.set(vr(e, "p0_pa"), Value::Real(p0)).unwrap();
                }
                let t = k as f64 * 1e-4;
                a.do_step(t, 1e-4).unwrap();
                b.do_step(t, 1e-4).unwrap();
                assert_eq!(real(&a, "strain"), real(&b, "strain"), "p0_pa = {p0}");
            }
        }
    }
}
