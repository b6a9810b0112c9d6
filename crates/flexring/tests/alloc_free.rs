//! The hot path does not allocate once set up: solve (with the geometric patch solve) and
//! evaluate, counted by a global allocator.

use flexring::response::GridEvaluator;
use flexring::{LoadCase, LoadModel, Model, ModelConfig, PatchSpec, Preset};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn solve_and_evaluate_do_not_allocate() {
    let params = Preset::Int2.params();
    let mut model = Model::new(&params, ModelConfig::default()).unwrap();
    let mut grid = GridEvaluator::new(360).unwrap();
    let (mut w, mut v, mut e) = (vec![0.0; 360], vec![0.0; 360], vec![0.0; 360]);
    let phi: Vec<f64> = (0..50).map(|j| j as f64 * 0.1).collect();
    let (mut w2, mut v2, mut e2) = (vec![0.0; 50], vec![0.0; 50], vec![0.0; 50]);
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for (fz, slip, load, patch) in [
        (3000.0, 0.0, LoadModel::Distributed, PatchSpec::Geometric),
        (1000.0, -0.2, LoadModel::Distributed, PatchSpec::Length(0.1)),
        (
            5000.0,
            0.1,
            LoadModel::Concentrated,
            PatchSpec::HalfAngle(0.3),
        ),
    ] {
        model
            .solve(&LoadCase {
                fz_n: fz,
                slip,
                load,
                patch,
            })
            .unwrap();
        grid.evaluate(model.response(), -0.0005, &mut w, &mut v, &mut e)
            .unwrap();
        model
            .response()
            .evaluate(&phi, 0.0, &mut w2, &mut v2, &mut e2)
            .unwrap();
    }
    assert_eq!(ALLOCATIONS.load(Ordering::SeqCst) - before, 0);
}
