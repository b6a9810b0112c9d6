//! The high-level model: a modal basis, its load and response buffers, and the load-case
//! solve. Plan once with [`Model::new`], then [`Model::solve`] many load cases.

use crate::contact::{self, Loads, PatchSpec, check_half_angle, half_angle_from_length};
use crate::math::{cos, sin};
use crate::modes::ModalBasis;
use crate::patch::{self, GeometricPatch, PatchHint};
use crate::response::ModalResponse;
use crate::unilateral::{self, ContactCheck, UnilateralContact};
use crate::{Error, Params, Result};
use alloc::boxed::Box as ContactBox;

mod case;

pub use case::{LoadCase, LoadModel, ModelConfig, PatchRule, Summary};
/// A tire model ready to solve load cases: the modal basis for one parameter set, speed and
/// number of modes, with every buffer allocated.
#[derive(Debug, Clone)]
pub struct Model {
    basis: ModalBasis,
    config: ModelConfig,
    loads: Loads,
    response: ModalResponse,
    contact: Option<ContactBox<Unilateral>>,
    last: Option<Last>,
}

/// The unilateral contact of a model: its solver and the ring the road loads through the
/// tread ([`crate::tread::set_ring_basis`]), at the contact's modes (the kernel's) and at
/// the model's (the response's).
#[derive(Debug, Clone)]
struct Unilateral {
    solver: UnilateralContact,
    contact_basis: ModalBasis,
    /// None when the contact's modes are the model's (then `contact_basis` serves both).
    response_basis: Option<ModalBasis>,
    spread: (crate::tread::Spread, crate::tread::Spread),
}

impl Unilateral {
    fn new(params: &Params, speed_kmh: f64, modes: usize, contact_modes: usize) -> Result<Self> {
        let mut spread = (crate::tread::Spread::default(), Default::default());
        let ring = |m: usize, spread: &mut crate::tread::Spread| -> Result<ModalBasis> {
            let mut b = ModalBasis::new(&crate::tread::ring_params(params), speed_kmh, m)?;
            crate::tread::set_ring_basis(&mut b, params, speed_kmh, spread)?;
            Ok(b)
        };
        let contact_basis = ring(contact_modes, &mut spread.0)?;
        let response_basis = (contact_modes != modes)
            .then(|| ring(modes, &mut spread.1))
            .transpose()?;
        let mut solver = UnilateralContact::new();
        solver.prepare(&contact_basis)?;
        Ok(Unilateral {
            solver,
            contact_basis,
            response_basis,
            spread,
        })
    }

    fn set_params_at(&mut self, params: &Params, speed_kmh: f64) -> Result<()> {
        crate::tread::set_ring_basis(
            &mut self.contact_basis,
            params,
            speed_kmh,
            &mut self.spread.0,
        )?;
        if let Some(b) = self.response_basis.as_mut() {
            crate::tread::set_ring_basis(b, params, speed_kmh, &mut self.spread.1)?;
        }
        self.solver.invalidate();
        Ok(())
    }

    fn response_basis(&self) -> &ModalBasis {
        self.response_basis.as_ref().unwrap_or(&self.contact_basis)
    }
}

/// What [`Model::pressure_at`] and [`Model::contact_check`] need of the last solve.
#[derive(Debug, Clone, Copy)]
struct Last {
    load: LoadModel,
    fz_n: f64,
    lead: f64,
    trail: f64,
    delta: f64,
    steps: usize,
}

impl Model {
    /// Validates `params` and `config` and builds the modal basis (eq. 5) and buffers.
    pub fn new(params: &Params, config: ModelConfig) -> Result<Model> {
        let basis = ModalBasis::new(params, config.speed_kmh, config.modes)?;
        contact::check_load_steps(config.load_steps)?;
        // Room for the unilateral contact's grid too (a few kB; its solver is made on first use).
        let capacity = config.load_steps.max(2 * unilateral::CONTACT_HALF_POINTS);
        let loads = Loads::new(capacity)?;
        let response = ModalResponse::new(&basis, capacity);
        Ok(Model {
            basis,
            config,
            loads,
            response,
            contact: None,
            last: None,
        })
    }

    /// Changes the tire parameters (same speed, modes and load steps), rebuilding the modal
    /// basis in place without allocating. The radius must stay the same if a
    /// sensor plan or evaluator made for it is to be reused.
    pub fn set_params(&mut self, params: &Params) -> Result<()> {
        self.set_params_at(params, self.config.speed_kmh)
    }

    /// Changes the tire parameters and the rolling speed `speed_kmh` \[km/h\] (same modes and
    /// load steps), rebuilding the modal basis in place without allocating
    /// ([`ModalBasis::set_params_at`]): the model then solves as `Model::new` with those
    /// parameters and speed would.
    pub fn set_params_at(&mut self, params: &Params, speed_kmh: f64) -> Result<()> {
        if let Some(c) = self.contact.as_mut() {
            c.set_params_at(params, speed_kmh)?;
        }
        self.basis.set_params_at(params, speed_kmh)?;
        self.config.speed_kmh = speed_kmh;
        Ok(())
    }

    /// Makes the unilateral contact solver (about 1 MB, and the tread ring's bases) now
    /// rather than at the first unilateral solve, so that no load case allocates. Its kernel
    /// has the model's modes.
    pub fn prepare_unilateral(&mut self) -> Result<()> {
        self.prepare_unilateral_with(self.basis.modes())
    }

    /// [`Model::prepare_unilateral`] with a kernel of `contact_modes` modes: the pressure the
    /// road puts on the ring depends on every mode, so a model that keeps few modes for its
    /// response (the estimator's harmonics) still needs the converged ring to find its
    /// contact. Its response is then the projection of that pressure on the model's modes.
    pub fn prepare_unilateral_with(&mut self, contact_modes: usize) -> Result<()> {
        let fits = self
            .contact
            .as_ref()
            .is_some_and(|c| c.contact_basis.modes() == contact_modes);
        if !fits {
            let (p, v) = (*self.params(), self.config.speed_kmh);
            self.contact = Some(ContactBox::new(Unilateral::new(
                &p,
                v,
                self.basis.modes(),
                contact_modes,
            )?));
        }
        Ok(())
    }

    /// Solves every unilateral contact by the general active set rather than the fast
    /// symmetric path (the reference, for tests and benches).
    pub fn set_unilateral_general_only(&mut self, only: bool) -> Result<()> {
        self.prepare_unilateral_with(
            self.contact
                .as_ref()
                .map_or(self.basis.modes(), |c| c.contact_basis.modes()),
        )?;
        if let Some(c) = self.contact.as_mut() {
            c.solver.set_general_only(only);
        }
        Ok(())
    }

    /// The unilateral contact of the last solve with `LoadModel::Unilateral` (its grid and
    /// pressure), if one was made.
    pub fn unilateral(&self) -> Option<&UnilateralContact> {
        self.contact.as_deref().map(|c| &c.solver)
    }

    /// The modal basis.
    pub fn basis(&self) -> &ModalBasis {
        &self.basis
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        self.basis.params()
    }

    /// The set-up.
    pub fn config(&self) -> &ModelConfig {
        &self.config
    }

    /// The loads of the last solve.
    pub fn loads(&self) -> &Loads {
        &self.loads
    }

    /// The response of the last solve; evaluate it with
    /// [`ModalResponse::evaluate`] or a [`crate::response::GridEvaluator`]. Before any
    /// successful solve it is the undeformed ring (every coefficient 0): see
    /// [`Model::has_solved`].
    pub fn response(&self) -> &ModalResponse {
        &self.response
    }

    /// Whether a solve has succeeded on this model, so that [`Model::response`] is a load
    /// case's and not the undeformed ring.
    pub fn has_solved(&self) -> bool {
        self.last.is_some()
    }

    /// The self-consistent geometric patch for a vertical load `fz` \[N\]
    /// ([`patch::solve_geometric_patch`]). Leaves the model's buffers holding that normal
    /// load.
    pub fn geometric_patch(&mut self, fz: f64) -> Result<GeometricPatch> {
        check_fz(fz)?;
        patch::solve_geometric_patch(
            &self.basis,
            &mut self.loads,
            &mut self.response,
            fz,
            self.config.load_steps,
        )
    }

    /// Solves one load case: sets the patch, builds the loads, projects them onto the modes.
    /// Allocation-free. The response is then in [`Model::response`].
    pub fn solve(&mut self, case: &LoadCase) -> Result<Summary> {
        self.solve_near(case, None)
    }

    /// [`Model::solve`] with a geometric patch started from `hint`, the patch of a solve at
    /// another load on the same basis ([`patch::solve_geometric_patch_near`]; at the same
    /// load its half-angle is used as it is, since the patch does not depend on slip). The
    /// result equals the cold solve's to the root's tolerance, [`patch::PATCH_XTOL_RAD`].
    /// Given patches and the unilateral contact ignore the hint. Allocation-free.
    pub fn solve_near(&mut self, case: &LoadCase, hint: Option<PatchHint>) -> Result<Summary> {
        check_fz(case.fz_n)?;
        crate::rules::SLIP.check(case.slip)?;
        let summary = if case.load == LoadModel::Unilateral {
            self.solve_unilateral(case)
        } else {
            self.solve_paper(case, hint)
        }?;
        // No non-finite number leaves a solve with success: the summary and the modal
        // coefficients every evaluation is made from.
        let (a, b) = self.response.coefficients();
        let values = [
            summary.fz_integrated_n,
            summary.fx_n,
            summary.my_nm,
            summary.rolling_resistance,
            summary.patch_half_angle_rad,
            summary.patch_lead_rad,
            summary.patch_trail_rad,
            summary.contact_length_m,
            summary.rim_lowering_m,
        ];
        // A branch-free pass first (it vectorises), the search for the culprit only on failure.
        let finite = |x: &[f64]| x.iter().fold(true, |ok, v| ok & v.is_finite());
        if !(finite(&values) & finite(a) & finite(b)) {
            const NAMES: [&str; 9] = [
                "fz_integrated_n",
                "fx_n",
                "my_nm",
                "rolling_resistance",
                "patch_half_angle_rad",
                "patch_lead_rad",
                "patch_trail_rad",
                "contact_length_m",
                "rim_lowering_m",
            ];
            let cause = "the parameters or the load are out of the model's range";
            for (name, v) in NAMES.iter().zip(values) {
                crate::error::check_finite(name, &[v], cause)?;
            }
            crate::error::check_finite("modal coefficients a_n", a, cause)?;
            crate::error::check_finite("modal coefficients b_n", b, cause)?;
        }
        let radius = self.params().radius;
        if summary.rim_lowering_m > crate::config::MAX_RIM_LOWERING_OVER_RADIUS * radius {
            return Err(Error::BeyondLinearRange {
                rim_lowering_m: summary.rim_lowering_m,
                radius_m: radius,
                limit: crate::config::MAX_RIM_LOWERING_OVER_RADIUS,
            });
        }
        self.last = Some(Last {
            load: summary.load,
            fz_n: summary.fz_n,
            lead: summary.patch_lead_rad,
            trail: summary.patch_trail_rad,
            delta: summary.rim_lowering_m,
            steps: self.config.load_steps,
        });
        Ok(summary)
    }

    /// The power dissipated in the foundation's dampers by the last solve's steady rolling
    /// \[W\]: a material point passes the stationary deformation at the angular speed Ω, so
    /// its radial and tangential velocities against the rim are `Ω ∂w/∂φ` and `Ω ∂v/∂φ`, and
    ///
    /// ```text
    /// P = ∫ (c_w (Ω w')² + c_v (Ω v')²) R dφ = π R Ω² Σ_n (c_w n⁴ + c_v n²)(a_n² + b_n²)
    /// ```
    ///
    /// (w' = Σ n² P_n and v' = −Σ n Q_n, Parseval). In steady rolling this energy is supplied
    /// by the rolling-resistance moment: `P = M_y Ω` (the check of [`Summary::my_nm`]).
    pub fn damper_power_w(&self) -> f64 {
        let p = self.params();
        let om = self.basis.omega();
        let (a, b) = self.response.coefficients();
        let sum: f64 = a
            .iter()
            .zip(b)
            .enumerate()
            .map(|(n, (a, b))| {
                let n2 = (n * n) as f64;
                (p.c_w * n2 * n2 + p.c_v * n2) * (a * a + b * b)
            })
            .sum();
        core::f64::consts::PI * p.radius * om * om * sum
    }

    /// The road's vertical pressure q(φ) \[N/m, per unit arc length\] of the last solve at
    /// `phi` \[rad\]: the rescaled parabola of eq. (8) for the distributed load, the solved
    /// pressure for the unilateral one, zero for a concentrated force (a point load has no
    /// pressure) and before any solve.
    pub fn pressure_at(&self, phi: f64) -> f64 {
        let Some(last) = self.last else {
            return 0.0;
        };
        match last.load {
            LoadModel::Distributed => {
                let n = last.steps as f64;
                contact::pressure(last.fz_n, self.params().radius, last.trail, phi)
                    / (1.0 + 1.0 / (2.0 * n * n))
            }
            LoadModel::Concentrated => 0.0,
            LoadModel::Unilateral => self
                .contact
                .as_ref()
                .map_or(0.0, |c| c.solver.pressure_at(phi)),
        }
    }

    /// Fills `loads` with the loads of the last solve's pressure (the parabola of its patch,
    /// or the unilateral contact's pressure) under another slip `slip`: the brush model on
    /// the same normal load, which does not depend on slip (a target force's slip is a root
    /// of `loads.brush_force`). An error before any solve, and for a concentrated load (it has
    /// no pressure). Allocation-free.
    pub fn fill_brush(&self, loads: &mut Loads, slip: f64) -> Result<()> {
        let last = self.last.ok_or(Error::InvalidChoice {
            name: "slip",
            reason: "no load case was solved yet",
        })?;
        let params = self.params();
        match last.load {
            LoadModel::Distributed => {
                loads.fill_distributed(params, last.fz_n, slip, last.trail, last.steps)
            }
            LoadModel::Unilateral => {
                let c = self.unilateral().ok_or(Error::InvalidChoice {
                    name: "slip",
                    reason: "no load case was solved yet",
                })?;
                let (from, to) = c.loaded_window();
                loads.fill_pressure(
                    params,
                    slip,
                    unilateral::CONTACT_STEP_RAD,
                    last.lead,
                    &c.pressure()[from..to],
                )
            }
            LoadModel::Concentrated => Err(Error::InvalidChoice {
                name: "load",
                reason: "a concentrated force has no pressure for the brush",
            }),
        }
    }

    /// The penetration into the road `z = −R + δ` (δ the last solve's rim lowering) at `phi`
    /// \[rad\] \[m\]: of the road face of the tread layer for the unilateral contact (at the
    /// offset t' from the belt, moving with the cross-section's rotation,
    /// [`unilateral::face_offset`]), of the belt itself otherwise ([`unilateral::penetration`]).
    /// Negative is a gap; 0 before any solve. `O(modes)`, allocation-free.
    pub fn penetration_at(&self, phi: f64) -> f64 {
        let Some(last) = self.last else {
            return 0.0;
        };
        let params = self.params();
        let offset = match (last.load, &self.contact) {
            (LoadModel::Unilateral, Some(_)) => unilateral::face_offset(params),
            _ => 0.0,
        };
        let r = params.radius;
        let (mut w, mut v) = ([0.0], [0.0]);
        // w = Σ n Q_n; the face's v + t'β = Σ (1 + t'(1 − n²)/R) P_n.
        let fields = self
            .response
            .evaluate_series(&[phi], |n| (0.0, n as f64), 0.0, &mut w)
            .and_then(|()| {
                self.response.evaluate_series(
                    &[phi],
                    |n| (1.0 + offset * (1.0 - (n * n) as f64) / r, 0.0),
                    0.0,
                    &mut v,
                )
            });
        match fields {
            Ok(()) => unilateral::penetration(r + offset, last.delta, phi, w[0], v[0]),
            Err(_) => 0.0,
        }
    }

    /// How the ring of the last solve sits on the road `z = −R + δ` (δ its rim lowering):
    /// the largest gap inside the patch and the largest penetration (beyond the tread's
    /// compression `q/k_t`) around it, on 401 points over the patch and half its width on
    /// either side ([`Model::penetration_at`]). For the paper's models the gap is large:
    /// their prescribed pressure does not flatten the belt. Allocation-free.
    pub fn contact_check(&self) -> ContactCheck {
        let Some(last) = self.last else {
            return ContactCheck::default();
        };
        let (lead, trail) = (last.lead, last.trail);
        let width = trail - lead;
        let (from, to) = (lead - 0.5 * width, trail + 0.5 * width);
        let mut check = ContactCheck::default();
        let contact = self
            .contact
            .as_ref()
            .filter(|_| last.load == LoadModel::Unilateral);
        for j in 0..=400 {
            let phi = from + (to - from) * j as f64 / 400.0;
            let pen = self.penetration_at(phi);
            let tread = contact.map_or(0.0, |c| c.solver.compression_at(phi));
            if phi >= lead && phi <= trail {
                check.patch_gap_max_m = check.patch_gap_max_m.max(-pen);
            }
            check.patch_penetration_max_m = check.patch_penetration_max_m.max(pen - tread);
        }
        check
    }

    /// A distributed or concentrated load case (the paper's models).
    fn solve_paper(&mut self, case: &LoadCase, hint: Option<PatchHint>) -> Result<Summary> {
        let (phi_r, iterations) = match (case.patch, hint) {
            (PatchSpec::Geometric, Some(h)) if h.fz_n == case.fz_n => (h.phi_r, 0),
            (PatchSpec::Geometric, hint) => {
                let g = patch::solve_geometric_patch_near(
                    &self.basis,
                    &mut self.loads,
                    &mut self.response,
                    case.fz_n,
                    self.config.load_steps,
                    hint,
                )?;
                (g.phi_r, g.iterations)
            }
            (PatchSpec::HalfAngle(a), _) => (check_half_angle(a)?, 0),
            (PatchSpec::Length(l), _) => (half_angle_from_length(l, self.params().radius)?, 0),
        };
        let params = *self.params();
        let steps = self.config.load_steps;
        self.loads
            .fill_distributed(&params, case.fz_n, case.slip, phi_r, steps)?;
        let fx = self.loads.brush_force(params.radius);
        if case.load == LoadModel::Concentrated {
            self.loads.fill_concentrated(&params, case.fz_n, fx);
        }
        self.response.project(&self.basis, &self.loads)?;
        let (_, fz_integrated) = self.loads.resultant(params.radius);
        Ok(Summary {
            fz_n: case.fz_n,
            fz_integrated_n: fz_integrated,
            fx_n: fx,
            slip: case.slip,
            patch_half_angle_rad: phi_r,
            patch_lead_rad: -phi_r,
            patch_trail_rad: phi_r,
            contact_length_m: contact::contact_length(phi_r, params.radius),
            rim_lowering_m: -self.response.w_at_centre(),
            patch_iterations: iterations,
            modes: self.basis.modes(),
            load_steps: if case.load == LoadModel::Concentrated {
                1
            } else {
                steps
            },
            speed_kmh: self.basis.speed_kmh(),
            load: case.load,
            patch_rule: PatchRule::of(case.patch),
            pressure_centre_m: 0.0,
            my_nm: 0.0,
            rolling_resistance: 0.0,
        })
    }

    /// The unilateral load case: the normal contact (its pressure and the rim lowering), then
    /// the loads of that pressure with the brush stress on it, projected. Allocation-free
    /// after [`Model::prepare_unilateral`] (or the first unilateral solve).
    fn solve_unilateral(&mut self, case: &LoadCase) -> Result<Summary> {
        if case.patch != PatchSpec::Geometric {
            return Err(Error::InvalidChoice {
                name: "patch",
                reason: "the unilateral contact finds its own patch: give no patch half-angle or length",
            });
        }
        let params = *self.params();
        self.prepare_unilateral_with(
            self.contact
                .as_ref()
                .map_or(self.basis.modes(), |c| c.contact_basis.modes()),
        )?;
        let u = self.contact.as_mut().expect("prepared");
        let c = u.solver.solve(&u.contact_basis, &params, case.fz_n)?;
        // The loads of the points that carry pressure only (a centred window).
        let (from, to) = u.solver.loaded_window();
        self.loads.fill_pressure(
            &params,
            case.slip,
            unilateral::CONTACT_STEP_RAD,
            c.lead_rad,
            &u.solver.pressure()[from..to],
        )?;
        let fx = self.loads.brush_force(params.radius);
        self.response.project(u.response_basis(), &self.loads)?;
        let (_, fz_integrated) = self.loads.resultant(params.radius);
        // The pressure's centre along the road, and the moment it makes about the wheel:
        // each grid point at the deformed face's x = −(R_f + w) sin φ − (v + t'β) cos φ. The
        // problem is symmetric without damping: the centre is then 0, and not computed.
        let rf = crate::tread::face_radius(&params);
        let symmetric = params.c_w == 0.0 && params.c_v == 0.0;
        let offset = unilateral::face_offset(&params);
        let mut moment = 0.0;
        if !symmetric {
            for (q, phi) in u.solver.pressure().iter().zip(u.solver.grid()) {
                if *q == 0.0 {
                    continue;
                }
                let (mut w, mut v) = ([0.0], [0.0]);
                self.response
                    .evaluate_series(&[*phi], |n| (0.0, n as f64), 0.0, &mut w)?;
                self.response.evaluate_series(
                    &[*phi],
                    |n| (1.0 + offset * (1.0 - (n * n) as f64) / params.radius, 0.0),
                    0.0,
                    &mut v,
                )?;
                let x = -(rf + w[0]) * sin(*phi) - v[0] * cos(*phi);
                moment += q * x;
            }
            moment *= params.radius * unilateral::CONTACT_STEP_RAD;
        }
        let centre = moment / case.fz_n;
        let loaded_radius = rf - c.rim_lowering_m;
        // The road-plane extent: the wheel-fixed x of the deformed edges,
        // x = −(R + w) sin φ − v cos φ.
        let x = |phi: f64| {
            let p = self.response.at(phi, 0.0);
            -(params.radius + p.w) * sin(phi) - p.v * cos(phi)
        };
        Ok(Summary {
            fz_n: case.fz_n,
            fz_integrated_n: fz_integrated,
            fx_n: fx,
            slip: case.slip,
            patch_half_angle_rad: 0.5 * (c.trail_rad - c.lead_rad),
            patch_lead_rad: c.lead_rad,
            patch_trail_rad: c.trail_rad,
            contact_length_m: x(c.lead_rad) - x(c.trail_rad),
            rim_lowering_m: c.rim_lowering_m,
            patch_iterations: c.iterations,
            modes: self.basis.modes(),
            load_steps: c.points,
            speed_kmh: self.basis.speed_kmh(),
            load: case.load,
            patch_rule: PatchRule::Contact,
            pressure_centre_m: centre,
            my_nm: moment,
            rolling_resistance: centre / loaded_radius,
        })
    }
}

fn check_fz(fz: f64) -> Result<()> {
    crate::rules::FZ_N.check(fz).map(|_| ())
}

/// A whole simulation on the uniform grid `φ_j = −π + 2πj/N`: the response curves and the
/// deformed shape. A convenience that allocates its outputs; for repeated evaluation keep a
/// [`Model`] and a [`crate::response::GridEvaluator`] instead.
#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    /// Angles φ \[rad\].
    pub phi: alloc::vec::Vec<f64>,
    /// Radial displacement w \[m\].
    pub w: alloc::vec::Vec<f64>,
    /// Tangential displacement v \[m\].
    pub v: alloc::vec::Vec<f64>,
    /// Circumferential strain \[-\] at the sensor offset.
    pub strain: alloc::vec::Vec<f64>,
    /// Deformed shape, wheel-fixed x \[m\] (forward).
    pub x: alloc::vec::Vec<f64>,
    /// Deformed shape, wheel-fixed z \[m\] (up).
    pub z: alloc::vec::Vec<f64>,
}

impl Model {
    /// Solves `case` and evaluates w, v, strain at offset `y` \[m\] and the deformed shape on
    /// `points` uniform angles over `[−π, π)`.
    pub fn simulate(
        &mut self,
        case: &LoadCase,
        points: usize,
        y: f64,
    ) -> Result<(Summary, Curves)> {
        use alloc::vec;
        self.params().check_sensor_offset(y)?;
        if points == 0 || points > 10_000_000 {
            return Err(Error::InvalidInput {
                name: "points",
                value: points as f64,
                reason: "number of points must be between 1 and 10000000",
            });
        }
        let mut c = Curves {
            phi: vec![0.0; points],
            w: vec![0.0; points],
            v: vec![0.0; points],
            strain: vec![0.0; points],
            x: vec![0.0; points],
            z: vec![0.0; points],
        };
        #[cfg(feature = "std")]
        let summary = {
            let mut grid = crate::response::GridEvaluator::new(points)?;
            self.simulate_into(case, &mut grid, y, &mut c)?
        };
        #[cfg(not(feature = "std"))]
        let summary = {
            let summary = self.solve(case)?;
            crate::response::uniform_grid(points, &mut c.phi)?;
            self.response
                .evaluate(&c.phi, y, &mut c.w, &mut c.v, &mut c.strain)?;
            crate::response::deformed_shape(
                self.params().radius,
                &c.phi,
                &c.w,
                &c.v,
                &mut c.x,
                &mut c.z,
            )?;
            summary
        };
        Ok((summary, c))
    }

    /// [`Model::simulate`] into curves the caller keeps (each as long as the grid), with a
    /// grid evaluator the caller plans once: allocation-free.
    #[cfg(feature = "std")]
    pub fn simulate_into(
        &mut self,
        case: &LoadCase,
        grid: &mut crate::response::GridEvaluator,
        y: f64,
        c: &mut Curves,
    ) -> Result<Summary> {
        self.params().check_sensor_offset(y)?;
        if c.phi.len() != grid.len() {
            return Err(Error::BufferLength {
                name: "phi",
                expected: grid.len(),
                got: c.phi.len(),
            });
        }
        let summary = self.solve(case)?;
        c.phi.copy_from_slice(grid.phi());
        grid.evaluate(&self.response, y, &mut c.w, &mut c.v, &mut c.strain)?;
        crate::response::deformed_shape(
            self.params().radius,
            &c.phi,
            &c.w,
            &c.v,
            &mut c.x,
            &mut c.z,
        )?;
        Ok(summary)
    }
}
