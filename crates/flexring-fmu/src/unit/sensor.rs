//! The sensor FMU's unit: the model, re-solved when the inputs change, read at the sensor's
//! angle; under a slip angle, the lateral brush on the solved case (issue #27), planned at the
//! first slip angle and re-planned in place when the pressure or (with rolling damping) the
//! speed moves.

use super::Setup;
use crate::error::Result;
use flexring::lateral::{LateralContact, LateralParams, LateralSummary};
use flexring::sensor::{Placement, SensorKind, wrap_angle};
use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, PatchSpec};

/// The inputs of a solve: Fz \[N\], slip, speed \[km/h\], p0 \[Pa\], slip angle \[rad\].
pub(crate) type Inputs = [f64; 5];

/// What the sensor unit needs to be brought back to a saved point: the inputs of its last
/// solve and its angle bookkeeping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SensorReplay {
    pub solved: Inputs,
    pub angle_base_rad: f64,
    pub t_base_s: f64,
}

/// The virtual intelligent tire: the model, re-solved when the inputs change, read at the
/// sensor's angle.
#[derive(Debug, Clone)]
pub struct SensorUnit {
    setup: Setup,
    model: Model,
    /// The inputs (Fz, slip, speed, p0, slip angle) of the current solve.
    solved: Inputs,
    summary: flexring::Summary,
    /// The lateral brush and the tire and speed it is planned for: planned at the first
    /// slip angle other than 0 (a unit that never has one plans none).
    brush: Option<(LateralContact, Params, f64)>,
    /// The lateral brush's solve under the current slip angle (None at 0).
    lateral: Option<LateralSummary>,
    /// The sensor's fixed-frame angle at `t_base` \[rad\] (unwrapped).
    angle_base_rad: f64,
    t_base_s: f64,
}

impl SensorUnit {
    pub(super) fn new(
        setup: Setup,
        modes: Option<usize>,
        mount_angle_rad: f64,
        inputs: Inputs,
        t0: f64,
    ) -> Result<SensorUnit> {
        let config = ModelConfig::converged_with(&setup.params, inputs[2], modes, None);
        let mut model = Model::new(&setup.params, config)?;
        let mut params = setup.params;
        let summary = Self::solve_on(&mut model, &mut params, setup.load, inputs, None)?;
        let mut unit = SensorUnit {
            setup: Setup { params, ..setup },
            model,
            solved: inputs,
            summary,
            brush: None,
            lateral: None,
            angle_base_rad: mount_angle_rad,
            t_base_s: t0,
        };
        unit.solve_lateral()?;
        Ok(unit)
    }

    /// The lateral brush on the current solve at the slip angle `solved[4]`: re-planned in
    /// place first if the tire moved (its pressure, or its speed by more than
    /// [`flexring::config::LATERAL_REPLAN_SPEED_SHARE`] where the rolling damping `c_w` makes
    /// the ring depend on it), skipped at a slip angle of 0 (no lateral load).
    fn solve_lateral(&mut self) -> Result<()> {
        let alpha = self.solved[4];
        if alpha == 0.0 || alpha.is_nan() {
            self.lateral = None;
            return Ok(());
        }
        let (p, speed) = (self.setup.params, self.solved[2]);
        let (brush, planned, planned_kmh) = match &mut self.brush {
            Some(b) => b,
            slot => {
                // Sized by the model's load points: the points in contact are a part of them.
                let capacity = self
                    .model
                    .config()
                    .load_steps
                    .clamp(1, flexring::config::LATERAL_MAX_POINTS);
                let b = LateralContact::new(&p, &LateralParams::of(&p), speed, capacity)?;
                slot.insert((b, p, speed))
            }
        };
        let share = flexring::config::LATERAL_REPLAN_SPEED_SHARE;
        if *planned != p
            || (p.c_w != 0.0 && (speed - *planned_kmh).abs() > share * planned_kmh.max(1.0))
        {
            brush.set_tire(&p, &LateralParams::of(&p), speed)?;
            (*planned, *planned_kmh) = (p, speed);
        }
        self.lateral = Some(brush.solve(
            self.model.loads(),
            self.summary.patch_lead_rad,
            self.summary.slip,
            alpha,
        )?);
        Ok(())
    }

    /// Solves the inputs (Fz, slip, speed, p0) on `model`, whose tire and speed are changed
    /// in place when the speed or the pressure differ from `before`'s.
    fn solve_on(
        model: &mut Model,
        params: &mut Params,
        load: LoadModel,
        inputs: Inputs,
        before: Option<Inputs>,
    ) -> Result<flexring::Summary> {
        let [fz, slip, speed, p0, _] = inputs;
        if before.is_none_or(|b| speed != b[2] || p0 != b[3]) {
            let mut p = *params;
            p.set("p0", p0)?;
            model.set_params_at(&p, speed)?;
            *params = p;
        }
        let case = LoadCase {
            fz_n: fz,
            slip,
            load,
            patch: PatchSpec::Geometric,
        };
        Ok(model.solve(&case)?)
    }

    fn solve(&mut self, inputs: Inputs) -> Result<()> {
        // The in-plane case only when its inputs moved (a new slip angle alone re-solves
        // the lateral brush on the same case).
        if inputs[..4] != self.solved[..4] {
            self.summary = Self::solve_on(
                &mut self.model,
                &mut self.setup.params,
                self.setup.load,
                inputs,
                Some(self.solved),
            )?;
        }
        self.solved = inputs;
        self.solve_lateral()
    }

    /// The model's highest mode.
    pub(super) fn modes(&self) -> usize {
        self.model.config().modes
    }

    fn omega(&self) -> f64 {
        flexring::kmh_to_mps(self.solved[2]) / self.setup.params.radius
    }

    /// A step from `t`: re-solve if the inputs changed, the angle rebased at `t`.
    pub(super) fn step(&mut self, t: f64, inputs: Inputs) -> Result<()> {
        if inputs != self.solved {
            let angle = self.angle_base_rad + self.omega() * (t - self.t_base_s);
            self.solve(inputs)?;
            self.angle_base_rad = angle;
            self.t_base_s = t;
        }
        Ok(())
    }

    /// The outputs at `t`, in the table's order. Allocation-free.
    pub(super) fn outputs(&mut self, t: f64) -> Result<[(&'static str, f64); 12]> {
        let phi = self.angle_base_rad + self.omega() * (t - self.t_base_s);
        let at = Placement {
            radius_m: self.setup.params.radius,
            sensor_offset_m: self.setup.sensor_offset_m,
            omega_rad_per_s: self.omega(),
        };
        let response = self.model.response();
        let g = self.setup.gravity;
        let (strain, _) = SensorKind::Strain.read_at(response, phi, &at, g)?;
        let (dz, _) = SensorKind::Laser.read_at(response, phi, &at, g)?;
        let (ar, at_) = SensorKind::Accelerometer.read_at(response, phi, &at, g)?;
        // Under a slip angle: the pair's difference (L9) and the lateral acceleration (L10).
        let (lat, fy, mz) = match (self.lateral, self.brush.as_mut()) {
            (Some(l), Some((brush, _, _))) => (
                flexring::sensor::lateral::lateral_reading_at(
                    brush,
                    at.radius_m,
                    at.omega_rad_per_s,
                    at.sensor_offset_m,
                    self.setup.sensor_offset_lat_m,
                    phi,
                )?,
                l.fy_n,
                l.mz_nm,
            ),
            _ => (
                flexring::sensor::lateral::LateralReading::default(),
                0.0,
                0.0,
            ),
        };
        let s = &self.summary;
        Ok([
            ("strain", strain),
            ("dz_m", dz),
            ("a_r_mps2", ar),
            ("a_t_mps2", at_),
            ("sensor_angle_rad", wrap_angle(phi)),
            ("rim_lowering_m", s.rim_lowering_m),
            ("contact_length_m", s.contact_length_m),
            ("fx_n", s.fx_n),
            ("strain_diff", lat.strain_diff),
            ("a_y_mps2", lat.a_y_mps2),
            ("fy_n", fy),
            ("mz_nm", mz),
        ])
    }

    pub(super) fn replay(&self) -> SensorReplay {
        SensorReplay {
            solved: self.solved,
            angle_base_rad: self.angle_base_rad,
            t_base_s: self.t_base_s,
        }
    }

    pub(super) fn restore(&mut self, r: SensorReplay) -> Result<()> {
        self.solve(r.solved)?;
        self.angle_base_rad = r.angle_base_rad;
        self.t_base_s = r.t_base_s;
        Ok(())
    }
}
