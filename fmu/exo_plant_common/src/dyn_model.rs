//! [`DynModel`]: the instance methods of [`CoSimulationModel`] as an object-safe trait, so that an
//! FMU whose model is chosen at instantiation (the arm plant FMU's joint count N, read from its
//! `resources/`) holds one `Box<dyn DynModel>` and forwards every call to it: one virtual call per
//! FMI call, no allocation after instantiation but in [`DynModel::clone_box`] (an FMU state).

use std::fmt::Debug;

use fmi_export::{CoSimulationModel, FmuError, ModelState, StateReader, StateWriter};

/// A [`CoSimulationModel`] instance behind a pointer (every model is one, [`Box`]ed by the caller).
#[allow(missing_docs)] // each method is the CoSimulationModel method of the same name
pub trait DynModel: Debug {
    /// A boxed clone (an FMU state).
    fn clone_box(&self) -> Box<dyn DynModel>;
    fn setup_experiment(
        &mut self,
        start_time_s: f64,
        stop_time_s: Option<f64>,
        tolerance: Option<f64>,
    ) -> Result<(), FmuError>;
    fn exit_initialization_mode(&mut self) -> Result<(), FmuError>;
    fn get_real(&mut self, vr: u32) -> Result<f64, FmuError>;
    fn set_real(&mut self, state: ModelState, vr: u32, value: f64) -> Result<(), FmuError>;
    fn get_real_run(&mut self, first_vr: u32, out: &mut [f64]) -> Result<(), FmuError>;
    fn set_real_run(
        &mut self,
        state: ModelState,
        first_vr: u32,
        values: &[f64],
    ) -> Result<(), FmuError>;
    fn get_integer(&mut self, vr: u32) -> Result<i32, FmuError>;
    fn set_integer(&mut self, state: ModelState, vr: u32, value: i32) -> Result<(), FmuError>;
    fn get_boolean(&mut self, vr: u32) -> Result<bool, FmuError>;
    fn set_boolean(&mut self, state: ModelState, vr: u32, value: bool) -> Result<(), FmuError>;
    fn do_step(&mut self, current_time_s: f64, step_s: f64) -> Result<(), FmuError>;
    fn time_s(&self) -> f64;
    fn reset(&mut self) -> Result<(), FmuError>;
    fn serialize(&self, out: &mut StateWriter);
    fn deserialize(&mut self, input: &mut StateReader<'_>) -> Result<(), String>;
}

impl<M: CoSimulationModel + Debug> DynModel for M {
    fn clone_box(&self) -> Box<dyn DynModel> {
        Box::new(self.clone())
    }
    fn setup_experiment(
        &mut self,
        start_time_s: f64,
        stop_time_s: Option<f64>,
        tolerance: Option<f64>,
    ) -> Result<(), FmuError> {
        CoSimulationModel::setup_experiment(self, start_time_s, stop_time_s, tolerance)
    }
    fn exit_initialization_mode(&mut self) -> Result<(), FmuError> {
        CoSimulationModel::exit_initialization_mode(self)
    }
    fn get_real(&mut self, vr: u32) -> Result<f64, FmuError> {
        CoSimulationModel::get_real(self, vr)
    }
    fn set_real(&mut self, state: ModelState, vr: u32, value: f64) -> Result<(), FmuError> {
        CoSimulationModel::set_real(self, state, vr, value)
    }
    fn get_real_run(&mut self, first_vr: u32, out: &mut [f64]) -> Result<(), FmuError> {
        CoSimulationModel::get_real_run(self, first_vr, out)
    }
    fn set_real_run(
        &mut self,
        state: ModelState,
        first_vr: u32,
        values: &[f64],
    ) -> Result<(), FmuError> {
        CoSimulationModel::set_real_run(self, state, first_vr, values)
    }
    fn get_integer(&mut self, vr: u32) -> Result<i32, FmuError> {
        CoSimulationModel::get_integer(self, vr)
    }
    fn set_integer(&mut self, state: ModelState, vr: u32, value: i32) -> Result<(), FmuError> {
        CoSimulationModel::set_integer(self, state, vr, value)
    }
    fn get_boolean(&mut self, vr: u32) -> Result<bool, FmuError> {
        CoSimulationModel::get_boolean(self, vr)
    }
    fn set_boolean(&mut self, state: ModelState, vr: u32, value: bool) -> Result<(), FmuError> {
        CoSimulationModel::set_boolean(self, state, vr, value)
    }
    fn do_step(&mut self, current_time_s: f64, step_s: f64) -> Result<(), FmuError> {
        CoSimulationModel::do_step(self, current_time_s, step_s)
    }
    fn time_s(&self) -> f64 {
        CoSimulationModel::time_s(self)
    }
    fn reset(&mut self) -> Result<(), FmuError> {
        CoSimulationModel::reset(self)
    }
    fn serialize(&self, out: &mut StateWriter) {
        CoSimulationModel::serialize(self, out);
    }
    fn deserialize(&mut self, input: &mut StateReader<'_>) -> Result<(), String> {
        CoSimulationModel::deserialize(self, input)
    }
}
