//! The sensor FMU's unit: the model, re-solved when the inputs change, read at the sensor's
//! angle.

use super::Setup;
use crate::error::Result;
use flexring::sensor::{Placement, SensorKind, wrap_angle};
use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, PatchSpec};

/// What the sensor unit needs to be brought back to a saved point: the inputs of its last
/// solve and its angle bookkeeping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SensorReplay {
    pub solved: [f64; 4],
    pub angle_base_rad: f64,
    pub t_base_s: f64,
}

/// The virtual intelligent tire: the model, re-solved when the inputs change, read at the
/// sensor's angle.
#[derive(Debug, Clone)]
pub struct SensorUnit {
    setup: Setup,
    model: Model,
    /// The inputs (Fz, slip, speed, p0) of the current solve.
    solved: [f64; 4],
    summary: flexring::Summary,
    /// The sensor's fixed-frame angle at `t_base` \[rad\] (unwrapped).
    angle_base_rad: f64,
    t_base_s: f64,
}

impl SensorUnit {
    pub(super) fn new(
        setup: Setup,
        modes: Option<usize>,
        mount_angle_rad: f64,
        inputs: [f64; 4],
        t0: f64,
    ) -> Result<SensorUnit> {
        let config = ModelConfig::converged_with(&setup.params, inputs[2], modes, None);
        let mut model = Model::new(&setup.params, config)?;
        let mut params = setup.params;
        let summary = Self::solve_on(&mut model, &mut params, setup.load, inputs, None)?;
        Ok(SensorUnit {
            setup: Setup { params, ..setup },
            model,
            solved: inputs,
            summary,
            angle_base_rad: mount_angle_rad,
            t_base_s: t0,
        })
    }

    /// Solves the inputs (Fz, slip, speed, p0) on `model`, whose tire and speed are changed
    /// in place when the speed or the pressure differ from `before`'s.
    fn solve_on(
        model: &mut Model,
        params: &mut Params,
        load: LoadModel,
        inputs: [f64; 4],
        before: Option<[f64; 4]>,
    ) -> Result<flexring::Summary> {
        let [fz, slip, speed, p0] = inputs;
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

    fn solve(&mut self, inputs: [f64; 4]) -> Result<()> {
        self.summary = Self::solve_on(
            &mut self.model,
            &mut self.setup.params,
            self.setup.load,
            inputs,
            Some(self.solved),
        )?;
        self.solved = inputs;
        Ok(())
    }

    fn omega(&self) -> f64 {
        flexring::kmh_to_mps(self.solved[2]) / self.setup.params.radius
    }

    /// A step from `t`: re-solve if the inputs changed, the angle rebased at `t`.
    pub(super) fn step(&mut self, t: f64, inputs: [f64; 4]) -> Result<()> {
        if inputs != self.solved {
            let angle = self.angle_base_rad + self.omega() * (t - self.t_base_s);
            self.solve(inputs)?;
            self.angle_base_rad = angle;
            self.t_base_s = t;
        }
        Ok(())
    }

    /// The outputs at `t`, in the table's order. Allocation-free.
    pub(super) fn outputs(&mut self, t: f64) -> Result<[(&'static str, f64); 8]> {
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
