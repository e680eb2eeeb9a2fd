//! The controller as an FMI model: [`CoSimulationModel`] for every [`Controller`] (lifecycle,
//! get/set through `access`, doStep, FMU states and their serialization) and [`Fmi3Model`] for
//! the paper's [`ControllerFmu`].

use exo_control::ControllerData;
use exo_model::JointVectorN;
use fmi_export::description::Grid;
use fmi_export::{
    CoSimulationModel, Fmi3Model, FmuError, InstantiationContext, ModelState, StateReader,
    StateWriter,
};

use crate::description::DESCRIPTION;
use crate::model::{Controller, ControllerFmu, Nominal};
use crate::parameters::Inputs;
use crate::variables::TABLE;
use crate::MODEL_IDENTIFIER;

fn put_vector<const N: usize>(w: &mut StateWriter, v: &JointVectorN<N>) {
    w.f64s(v.as_slice());
}

fn get_vector<const N: usize>(r: &mut StateReader<'_>) -> Result<JointVectorN<N>, String> {
    let mut v = JointVectorN::<N>::zeros();
    r.f64s(v.as_mut_slice())?;
    Ok(v)
}

impl<K: Nominal<N>, const N: usize> CoSimulationModel for Controller<K, N> {
    const MODEL_IDENTIFIER: &'static str = MODEL_IDENTIFIER;

    fn guid() -> String {
        K::guid()
    }

    fn instantiate(context: &InstantiationContext) -> Result<Self, FmuError> {
        Self::fresh(K::instantiate(context)?)
    }

    fn setup_experiment(
        &mut self,
        start_time_s: f64,
        _stop: Option<f64>,
        _tol: Option<f64>,
    ) -> Result<(), FmuError> {
        self.start_time_s = start_time_s;
        self.time_s = start_time_s;
        self.grid = Grid::default();
        self.data.evaluated = false;
        Ok(())
    }

    fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        self.controller()?;
        Ok(())
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, FmuError> {
        let mut value = [0.0];
        self.read_reals(vr, &mut value)?;
        Ok(value[0])
    }

    fn set_real(&mut self, state: ModelState, vr: u32, value: f64) -> Result<(), FmuError> {
        Ok(self.write_reals(state, vr, &[value])?)
    }

    fn get_real_run(&mut self, first_vr: u32, out: &mut [f64]) -> Result<(), FmuError> {
        Ok(self.read_reals(first_vr, out)?)
    }

    fn set_real_run(&mut self, state: ModelState, vr: u32, values: &[f64]) -> Result<(), FmuError> {
        Ok(self.write_reals(state, vr, values)?)
    }

    fn get_integer(&mut self, vr: u32) -> Result<i32, FmuError> {
        Ok(self.read_integer(vr)?)
    }

    fn set_integer(&mut self, state: ModelState, vr: u32, value: i32) -> Result<(), FmuError> {
        Ok(self.write_integer(state, vr, value)?)
    }

    fn get_boolean(&mut self, vr: u32) -> Result<bool, FmuError> {
        Ok(self.read_boolean(vr)?)
    }

    fn set_boolean(&mut self, state: ModelState, vr: u32, value: bool) -> Result<(), FmuError> {
        Ok(self.write_boolean(state, vr, value)?)
    }

    fn do_step(&mut self, current_time_s: f64, step_s: f64) -> Result<(), FmuError> {
        self.evaluate()?;
        let controller = self
            .controller
            .as_ref()
            .ok_or_else(|| FmuError::error("controller not built"))?;
        controller
            .advance(&mut self.data, step_s)
            .map_err(|e| FmuError::error(e.to_string()))?;
        // The host's time (fmi.md §d.9): the grid point anchor + count·h while the host repeats h.
        self.time_s = self.grid.advance(self.time_s, current_time_s, step_s);
        Ok(())
    }

    fn time_s(&self) -> f64 {
        self.time_s
    }

    fn reset(&mut self) -> Result<(), FmuError> {
        *self = Self::with_parameters(self.kind.clone(), self.initial.clone())?;
        Ok(())
    }

    fn serialize(&self, w: &mut StateWriter) {
        let p = &self.parameters;
        w.bool(p.use_internal_reference);
        w.i64(i64::from(p.observer_kind));
        w.i64(i64::from(p.constant_set));
        for e in [p.m1, p.n1, p.m2, p.n2, p.m3, p.n3] {
            w.i64(i64::from(e));
        }
        w.f64s(&[p.a, p.b, p.eta, p.k1]);
        w.f64s(&[p.lambda1, p.lambda2, p.p, p.g, p.kf1, p.kf2, p.kf3, p.kf4]);
        w.f64(p.disturbance_rate_bound);
        w.f64s(&p.w0);
        w.f64s(&p.z0);
        w.bool(p.torque_limited);
        w.f64s(&p.tau_max);
        w.i64(i64::from(p.switching));
        w.i64(i64::from(p.phi_form));
        w.f64s(&[
            p.boundary_layer_width,
            p.super_twisting_k_sqrt,
            p.super_twisting_k_int,
            p.phi_epsilon,
            p.observer_boundary_layer,
        ]);
        let i = &self.inputs;
        let (m, r) = (&i.measured, &i.reference);
        for v in [&m.q, &m.qd, &r.q, &r.qd, &r.qdd] {
            put_vector(w, v);
        }
        let d = &self.data;
        for v in [
            &d.observer.w,
            &d.observer.z,
            &d.e1,
            &d.e2,
            &d.s,
            &d.s_o,
            &d.v_o,
            &d.u,
            &d.tau,
            &d.e2_rate_model,
            &d.twisting,
            &d.observer_z_next,
        ] {
            put_vector(w, v);
        }
        w.f64(d.period_s);
        w.u64(d.steps);
        w.bool(d.evaluated);
        w.bool(self.controller.is_some());
        w.f64(self.start_time_s);
        w.f64(self.time_s);
        self.grid.serialize(w);
    }

    fn deserialize(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        let int = |r: &mut StateReader<'_>| -> Result<i32, String> {
            let v = r.i64()?;
            i32::try_from(v).map_err(|_| format!("serialized state: integer {v} out of range"))
        };
        let mut p = self.parameters.clone();
        p.use_internal_reference = r.bool()?;
        p.observer_kind = int(r)?;
        p.constant_set = int(r)?;
        for e in [
            &mut p.m1, &mut p.n1, &mut p.m2, &mut p.n2, &mut p.m3, &mut p.n3,
        ] {
            *e = int(r)?;
        }
        for x in [
            &mut p.a,
            &mut p.b,
            &mut p.eta,
            &mut p.k1,
            &mut p.lambda1,
            &mut p.lambda2,
            &mut p.p,
            &mut p.g,
            &mut p.kf1,
            &mut p.kf2,
            &mut p.kf3,
            &mut p.kf4,
            &mut p.disturbance_rate_bound,
        ] {
            *x = r.f64()?;
        }
        r.f64s(&mut p.w0)?;
        r.f64s(&mut p.z0)?;
        p.torque_limited = r.bool()?;
        r.f64s(&mut p.tau_max)?;
        p.switching = int(r)?;
        p.phi_form = int(r)?;
        for x in [
            &mut p.boundary_layer_width,
            &mut p.super_twisting_k_sqrt,
            &mut p.super_twisting_k_int,
            &mut p.phi_epsilon,
            &mut p.observer_boundary_layer,
        ] {
            *x = r.f64()?;
        }
        let mut i = Inputs::default();
        for v in [
            &mut i.measured.q,
            &mut i.measured.qd,
            &mut i.reference.q,
            &mut i.reference.qd,
            &mut i.reference.qdd,
        ] {
            *v = get_vector(r)?;
        }
        let mut d = ControllerData::default();
        for v in [
            &mut d.observer.w,
            &mut d.observer.z,
            &mut d.e1,
            &mut d.e2,
            &mut d.s,
            &mut d.s_o,
            &mut d.v_o,
            &mut d.u,
            &mut d.tau,
            &mut d.e2_rate_model,
            &mut d.twisting,
            &mut d.observer_z_next,
        ] {
            *v = get_vector(r)?;
        }
        d.period_s = r.f64()?;
        d.steps = r.u64()?;
        d.evaluated = r.bool()?;
        let built = r.bool()?;
        let start = r.f64()?;
        let time = r.f64()?;
        let grid = Grid::deserialize(r)?;
        let controller = if built {
            Some(Self::build(&self.kind, &p).map_err(|e| e.message)?)
        } else {
            None
        };
        *self = Self {
            kind: self.kind.clone(),
            initial: self.initial.clone(),
            parameters: p,
            inputs: i,
            controller,
            internal_reference: self.internal_reference,
            data: d,
            start_time_s: start,
            time_s: time,
            grid,
        };
        Ok(())
    }
}

impl Fmi3Model for ControllerFmu {
    fn instantiation_token() -> String {
        DESCRIPTION.instantiation_token()
    }

    fn array(&self, vr: u32) -> Option<fmi_export::description::Array> {
        TABLE.array(vr)
    }
}
