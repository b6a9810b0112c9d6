//! A sweep with a `slip_angle_rad` axis (#27): its lateral columns are the single case's
//! (`LateralContact::of_solved`, as `simulate --slip-angle-rad`), a case allocates nothing
//! once its tire's brush is planned, and an error row keeps its slip angle.

use flexring::lateral::LateralContact;
use flexring::{LoadCase, LoadModel, Model, ModelConfig, PatchSpec, Preset};
use flexring_sweep::{
    Axis, Base, Cases, Column, LATERAL_COLUMNS, Sweep, SweepCase, SweepOptions, SweepWorker,
};
use flexring_testkit::{Counting, allocations};

#[global_allocator]
static ALLOC: Counting = Counting;

fn grid(specs: &[&str]) -> Cases {
    Cases::grid(specs.iter().map(|s| Axis::parse(s).unwrap()).collect()).unwrap()
}

#[test]
fn lateral_rows_equal_the_single_case() {
    let cases = grid(&[
        "preset=table2,int1",
        "fz_n=1500,4000",
        "slip=0,0.03",
        "slip_angle_rad=-0.05:0.1:4",
    ]);
    let base = Base::new(Preset::Table2.params());
    let mut worker = SweepWorker::new(SweepOptions::default()).unwrap();
    for i in 0..cases.len() {
        let case = cases.case(i, &base).unwrap();
        let row = worker.run_indexed(i, &case).unwrap();
        let mut model = Model::new(
            &case.params,
            ModelConfig::converged(&case.params, case.speed_kmh),
        )
        .unwrap();
        let s = model
            .solve(&LoadCase {
                fz_n: case.fz_n,
                slip: case.slip,
                load: LoadModel::Unilateral,
                patch: PatchSpec::Geometric,
            })
            .unwrap();
        let (_, l) = LateralContact::of_solved(&model, &s, case.slip_angle_rad.unwrap()).unwrap();
        let got = row.lateral.unwrap();
        for (name, a, b) in [
            ("fy_n", got.fy_n, l.fy_n),
            ("mz_nm", got.mz_nm, l.mz_nm),
            (
                "cornering",
                got.cornering_stiffness_n_per_rad,
                l.cornering_stiffness_n_per_rad,
            ),
        ] {
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1e-9),
                "case {i} {name}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn a_lateral_case_allocates_nothing() {
    let cases = grid(&["fz_n=1000:4000:4", "slip_angle_rad=0,0.02,0.1"]);
    let base = Base::new(Preset::Table2.params());
    let mut worker = SweepWorker::new(SweepOptions::default()).unwrap();
    let all: Vec<SweepCase> = (0..cases.len())
        .map(|i| cases.case(i, &base).unwrap())
        .collect();
    worker.run(&all[0]).unwrap();
    let n = allocations(|| {
        for (i, c) in all.iter().enumerate() {
            std::hint::black_box(worker.run_indexed(i, c).unwrap());
        }
    });
    assert_eq!(n, 0);
}

#[test]
fn the_table_has_the_lateral_columns_and_errors_keep_their_slip_angle() {
    let sweep = Sweep {
        cases: grid(&["fz_n=3000", "slip_angle_rad=0.05,2.0"]),
        base: Base::new(Preset::Table2.params()),
        options: SweepOptions::default(),
    };
    let columns = sweep.columns();
    for c in LATERAL_COLUMNS {
        assert!(columns.iter().any(|x| x == c), "{c} in {columns:?}");
    }
    let table = sweep.table_of(0..2, Some(1)).unwrap();
    let col = |name: &str| match table.columns.iter().find(|(n, _)| n == name) {
        Some((_, Column::F64(v))) => v.clone(),
        _ => panic!("{name} is not an f64 column"),
    };
    assert_eq!(col("slip_angle_rad"), vec![0.05, 2.0]);
    let fy = col("fy_n");
    assert!(fy[0] < 0.0 && fy[1].is_nan(), "{fy:?}");
    // Without the axis, no lateral column.
    let plain = Sweep {
        cases: grid(&["fz_n=3000"]),
        ..sweep
    };
    assert!(!plain.columns().iter().any(|c| c == "fy_n"));
}
