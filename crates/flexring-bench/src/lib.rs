//! Benchmark fixtures of flexring, shared by the criterion benches (`cargo bench -p
//! flexring-bench`) and `flexring bench`, so that both time the same cases. Not part of the
//! library's API (`publish = false`).

use flexring::response::GridEvaluator;
use flexring::{LoadCase, Model, ModelConfig, PatchSpec, Preset, Result};

/// The speed reference case of BENCHMARKS.md, set up once: Table 2, 3000 N, no slip,
/// distributed load, 100 load steps, 30 modes, w/v/strain at 360 grid points on the
/// inner liner. The patch is the geometric one, solved at set-up, then held fixed, so
/// [`ReferenceCase::run_fast`] times the load build, projection and evaluation only.
#[derive(Debug)]
pub struct ReferenceCase {
    /// The model.
    pub model: Model,
    /// The load case (with the patch fixed at the geometric half-angle).
    pub case: LoadCase,
    /// The grid evaluator (360 points).
    pub grid: GridEvaluator,
    /// Output buffers: w, v, strain.
    pub w: Vec<f64>,
    /// v \[m\].
    pub v: Vec<f64>,
    /// strain \[-\].
    pub strain: Vec<f64>,
    /// Sensor offset y = −h/2 \[m\].
    pub y: f64,
}

impl ReferenceCase {
    /// Number of evaluation points.
    pub const POINTS: usize = 360;

    /// Sets the case up (allocates).
    pub fn new() -> Result<ReferenceCase> {
        let params = Preset::Table2.params();
        let mut model = Model::new(&params, ModelConfig::default())?;
        let phi_r = model.geometric_patch(3000.0)?.phi_r;
        let case = LoadCase {
            patch: PatchSpec::HalfAngle(phi_r),
            ..LoadCase::default()
        };
        Ok(ReferenceCase {
            model,
            case,
            grid: GridEvaluator::new(Self::POINTS)?,
            w: vec![0.0; Self::POINTS],
            v: vec![0.0; Self::POINTS],
            strain: vec![0.0; Self::POINTS],
            y: -params.h / 2.0,
        })
    }

    /// The fast path: solve the load case and evaluate w, v, strain on the grid.
    pub fn run_fast(&mut self) -> Result<()> {
        self.model.solve(&self.case)?;
        self.grid.evaluate(
            self.model.response(),
            self.y,
            &mut self.w,
            &mut self.v,
            &mut self.strain,
        )
    }

    /// The direct triple sum of eq. (15) for the same outputs (after one solve for the
    /// loads).
    pub fn run_direct(&mut self) {
        let phi = self.grid.phi();
        flexring::reference::direct_many(
            self.model.basis(),
            self.model.loads(),
            phi,
            self.y,
            &mut self.w,
            &mut self.v,
            &mut self.strain,
        );
    }

    /// The geometric patch solve at 3000 N.
    pub fn run_patch_solve(&mut self) -> Result<f64> {
        Ok(self.model.geometric_patch(self.case.fz_n)?.phi_r)
    }
}

/// A counting global allocator for the allocation-free tests: it counts the allocations of
/// each thread (tests run in parallel threads and must not count each other's). Install it
/// in a test binary with `#[global_allocator] static A: Counting = Counting;`, then measure
/// with [`allocations`].
pub struct Counting;

thread_local! {
    static ALLOCATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

// SAFETY: forwards to the system allocator; the count is a const-initialised thread-local
// without a destructor, which does not allocate.
unsafe impl std::alloc::GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: the caller's layout contract is passed on.
        unsafe { std::alloc::System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        // SAFETY: `ptr` came from `alloc` above, with this layout.
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }
}

/// The allocations `f` makes on this thread (0 unless [`Counting`] is the global allocator).
pub fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(std::cell::Cell::get);
    f();
    ALLOCATIONS.with(std::cell::Cell::get) - before
}

/// The unilateral reference case of BENCHMARKS.md: INT1 (its preset tread), 120 modes, free
/// rolling, loads of 4500, 5000 and 5500 N in turn (110-140 points in contact each), so that
/// every solve starts from another load's active set. The solver and its influence kernel
/// are made at set-up; [`UnilateralCase::run`] times one load case.
#[derive(Debug)]
pub struct UnilateralCase {
    /// The model.
    pub model: Model,
    next: usize,
}

impl UnilateralCase {
    /// Modes of the case.
    pub const MODES: usize = 120;
    /// The loads cycled through \[N\].
    pub const LOADS_N: [f64; 3] = [4500.0, 5000.0, 5500.0];

    /// Sets the case up and solves it once (which builds the kernel).
    pub fn new() -> Result<UnilateralCase> {
        let params = Preset::Int1.params();
        let mut model = Model::new(
            &params,
            ModelConfig {
                modes: Self::MODES,
                ..ModelConfig::default()
            },
        )?;
        model.prepare_unilateral();
        let mut case = UnilateralCase { model, next: 0 };
        case.run()?;
        Ok(case)
    }

    /// One load case (the next load of the cycle); returns the points in contact.
    pub fn run(&mut self) -> Result<usize> {
        let fz_n = Self::LOADS_N[self.next % Self::LOADS_N.len()];
        self.next += 1;
        let case = LoadCase {
            fz_n,
            load: flexring::LoadModel::Unilateral,
            ..LoadCase::default()
        };
        Ok(self.model.solve(&case)?.load_steps)
    }
}
