//! `exofmu simulate`: run any FMI 2.0 Co-Simulation FMU with inputs from CSV and outputs to CSV,
//! in the calling sequence of `fmpy simulate` (fmi.md §b), so that the two can be compared.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use fmi_import::{Causality, DataType, Fmu, Instance, ScalarVariable, Stepping};

/// What to run.
pub struct SimulateArgs {
    /// The `.fmu`.
    pub fmu: PathBuf,
    /// Start time (s).
    pub start_time_s: f64,
    /// Stop time (s).
    pub stop_time_s: f64,
    /// Communication step (s).
    pub step_s: f64,
    /// Input CSV: `time,<input names>`, zero-order hold.
    pub input: Option<PathBuf>,
    /// Output CSV (stdout when absent).
    pub output: Option<PathBuf>,
    /// Start values, set in the Instantiated state.
    pub start_values: Vec<(String, String)>,
    /// Variables to record (default: every output).
    pub outputs: Vec<String>,
    /// The limits of the run.
    pub budget: exo_sim::Budget,
}

/// Inputs as a table: times and one column per input variable.
struct Inputs {
    variables: Vec<ScalarVariable>,
    times: Vec<f64>,
    rows: Vec<Vec<String>>,
}

fn read_inputs(fmu: &Fmu, path: &Path) -> Result<Inputs> {
    let context = || format!("input file {}", path.display());
    let mut reader = csv::Reader::from_path(path).with_context(context)?;
    let header: Vec<String> = reader
        .headers()
        .with_context(context)?
        .iter()
        .map(str::to_owned)
        .collect();
    if header.first().map(String::as_str) != Some("time") {
        bail!(
            "input file {}: the first column must be `time`",
            path.display()
        );
    }
    let mut variables = Vec::new();
    for name in &header[1..] {
        let v = fmu.description().variable(name).with_context(|| {
            format!(
                "input file {}: column `{name}` is not a variable of the FMU",
                path.display()
            )
        })?;
        if v.causality != Causality::Input {
            bail!(
                "input file {}: `{name}` is not an input (causality {:?})",
                path.display(),
                v.causality
            );
        }
        variables.push(v.clone());
    }
    let (mut times, mut rows) = (Vec::new(), Vec::new());
    for (line, record) in reader.records().enumerate() {
        let record = record.with_context(context)?;
        let row_number = line + 2;
        let time: f64 = record
            .get(0)
            .unwrap_or("")
            .trim()
            .parse()
            .with_context(|| {
                format!("input file {}: row {row_number}: bad time", path.display())
            })?;
        if times.last().is_some_and(|&last| time < last) {
            bail!(
                "input file {}: row {row_number}: time {time} goes backwards",
                path.display()
            );
        }
        times.push(time);
        rows.push(record.iter().skip(1).map(|s| s.trim().to_owned()).collect());
    }
    Ok(Inputs {
        variables,
        times,
        rows,
    })
}

fn set_value(instance: &mut impl Setter, v: &ScalarVariable, text: &str) -> Result<()> {
    let bad = || format!("value `{text}` for `{}` ({})", v.name, v.data_type());
    let vr = [v.value_reference];
    match v.data_type() {
        DataType::Real => instance.real(&vr, &[text.parse::<f64>().with_context(bad)?])?,
        DataType::Integer | DataType::Enumeration => {
            instance.integer(&vr, &[text.parse::<i32>().with_context(bad)?])?
        }
        DataType::Boolean => {
            let value = match text.to_ascii_lowercase().as_str() {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => bail!("{}: expected true, false, 1 or 0", bad()),
            };
            instance.boolean(&vr, &[value])?
        }
        DataType::String => instance.string(&vr, &[text])?,
    }
    Ok(())
}

/// The setters of whichever lifecycle state allows them.
trait Setter {
    fn real(&mut self, vr: &[u32], v: &[f64]) -> Result<()>;
    fn integer(&mut self, vr: &[u32], v: &[i32]) -> Result<()>;
    fn boolean(&mut self, vr: &[u32], v: &[bool]) -> Result<()>;
    fn string(&mut self, vr: &[u32], v: &[&str]) -> Result<()>;
}

macro_rules! setter {
    ($state:ty) => {
        impl Setter for Instance<$state> {
            fn real(&mut self, vr: &[u32], v: &[f64]) -> Result<()> {
                self.set_real(vr, v)?;
                Ok(())
            }
            fn integer(&mut self, vr: &[u32], v: &[i32]) -> Result<()> {
                self.set_integer(vr, v)?;
                Ok(())
            }
            fn boolean(&mut self, vr: &[u32], v: &[bool]) -> Result<()> {
                self.set_boolean(vr, v)?;
                Ok(())
            }
            fn string(&mut self, vr: &[u32], v: &[&str]) -> Result<()> {
                self.set_string(vr, v)?;
                Ok(())
            }
        }
    };
}
setter!(fmi_import::Instantiated);
setter!(fmi_import::Initializing);
setter!(Stepping);

fn apply_inputs(instance: &mut impl Setter, inputs: &Inputs, t: f64) -> Result<()> {
    // Zero-order hold: the last row at or before t.
    let k = inputs.times.partition_point(|&x| x <= t);
    let Some(row) = k.checked_sub(1).and_then(|k| inputs.rows.get(k)) else {
        return Ok(());
    };
    for (v, text) in inputs.variables.iter().zip(row) {
        set_value(instance, v, text).with_context(|| format!("input at t = {t}"))?;
    }
    Ok(())
}

fn record(
    instance: &mut Instance<Stepping>,
    outputs: &[ScalarVariable],
    t: f64,
    row: &mut Vec<String>,
) -> Result<()> {
    row.clear();
    row.push(format!("{t:?}"));
    for v in outputs {
        let vr = [v.value_reference];
        row.push(match v.data_type() {
            DataType::Real => {
                let mut x = [0.0];
                instance.get_real(&vr, &mut x)?;
                format!("{:?}", x[0])
            }
            DataType::Integer | DataType::Enumeration => {
                let mut x = [0];
                instance.get_integer(&vr, &mut x)?;
                x[0].to_string()
            }
            DataType::Boolean => {
                let mut x = [false];
                instance.get_boolean(&vr, &mut x)?;
                u8::from(x[0]).to_string()
            }
            DataType::String => instance
                .get_string(&vr)?
                .into_iter()
                .next()
                .unwrap_or_default(),
        });
    }
    Ok(())
}

/// Runs the FMU and writes the CSV.
pub fn simulate(args: &SimulateArgs) -> Result<()> {
    let (t0, t1, h) = (args.start_time_s, args.stop_time_s, args.step_s);
    if !(h.is_finite() && h > 0.0) {
        bail!("--step must be finite and > 0, got {h}");
    }
    if !(t0.is_finite() && t1.is_finite() && t1 >= t0) {
        bail!("--stop-time {t1} must be finite and not before --start-time {t0}");
    }
    let steps_f = (t1 - t0) / h;
    let steps = steps_f.round();
    if (steps_f - steps).abs() > 1e-6 * steps.max(1.0) {
        bail!("--step {h} must divide the interval [{t0}, {t1}] into whole steps");
    }
    let fmu =
        Fmu::from_file(&args.fmu).with_context(|| format!("loading {}", args.fmu.display()))?;
    let md = fmu.description();
    let outputs: Vec<ScalarVariable> = if args.outputs.is_empty() {
        md.model_variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .cloned()
            .collect()
    } else {
        args.outputs
            .iter()
            .map(|name| {
                md.variable(name)
                    .cloned()
                    .with_context(|| format!("--outputs: `{name}` is not a variable of the FMU"))
            })
            .collect::<Result<_>>()?
    };
    let (keys, values) = (
        "--start-time, --stop-time, --step",
        format!(
            "{} s, {} s, {} s",
            exo_sim::show(t0),
            exo_sim::show(t1),
            exo_sim::show(h)
        ),
    );
    args.budget
        .check(exo_sim::Limit::Steps, steps, keys, &values)?;
    let csv_bytes = (steps + 1.0) * (outputs.len() as f64 + 1.0) * exo_sim::CSV_BYTES_PER_VALUE;
    args.budget.check(
        exo_sim::Limit::Csv,
        csv_bytes,
        &format!("{keys}, --outputs"),
        &format!("{values}, {} variables", outputs.len()),
    )?;
    let inputs = match &args.input {
        Some(path) => Some(read_inputs(&fmu, path)?),
        None => None,
    };

    // Debug logging on, so that an FMU's own explanation reaches the error (pythonfmu, for one,
    // logs nothing otherwise); the importer keeps only its last messages.
    let options = fmi_import::InstanceOptions {
        visible: false,
        logging_on: true,
    };
    let mut instance = fmu.instantiate_with(&md.co_simulation.model_identifier, options)?;
    for (name, value) in &args.start_values {
        let v = md
            .variable(name)
            .with_context(|| format!("--start: `{name}` is not a variable of the FMU"))?;
        set_value(&mut instance, v, value).with_context(|| format!("--start {name}={value}"))?;
    }
    instance.setup_experiment(None, t0, Some(t1))?;
    let mut init = instance.enter_initialization_mode()?;
    if let Some(inputs) = &inputs {
        apply_inputs(&mut init, inputs, t0)?;
    }
    let mut instance = init.exit_initialization_mode()?;

    // A file output is written under `<output>.partial` and renamed when the run is complete, so
    // a failed or interrupted run never leaves a CSV that looks finished.
    let partial = args.output.as_ref().map(|p| {
        let mut name = p.as_os_str().to_owned();
        name.push(".partial");
        PathBuf::from(name)
    });
    let sink: Box<dyn std::io::Write> = match &partial {
        Some(path) => Box::new(
            std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?,
        ),
        None => Box::new(std::io::stdout()),
    };
    let mut writer = csv::Writer::from_writer(sink);
    let mut run = || -> Result<()> {
        let header: Vec<&str> = std::iter::once("time")
            .chain(outputs.iter().map(|v| v.name.as_str()))
            .collect();
        writer.write_record(&header)?;
        let mut row = Vec::with_capacity(header.len());
        record(&mut instance, &outputs, t0, &mut row)?;
        writer.write_record(&row)?;
        for k in 0..steps as u64 {
            let t = t0 + k as f64 * h;
            if let Some(inputs) = &inputs {
                apply_inputs(&mut instance, inputs, t)?;
            }
            instance
                .do_step(t, h)
                .with_context(|| format!("fmi2DoStep at t = {t}"))?;
            record(&mut instance, &outputs, t + h, &mut row)?;
            writer.write_record(&row)?;
        }
        writer.flush()?;
        Ok(())
    };
    let result = run();
    match (result, &args.output, &partial) {
        (Ok(()), Some(output), Some(partial)) => std::fs::rename(partial, output)
            .with_context(|| format!("renaming {} to {}", partial.display(), output.display())),
        (Err(e), Some(_), Some(partial)) => Err(e.context(format!(
            "the rows up to the failure are in {} (incomplete)",
            partial.display()
        ))),
        (result, _, _) => result,
    }
}
